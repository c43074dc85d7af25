//! The status line below the viewport: the deep link, the illumination
//! equation with the values at the cursor, the numbers, the irradiance
//! matrices, the shader the key compiled to, progress and messages.

use super::viewport::Viewport;
use crate::ui::Prefs;
use crate::ui::lecture::Lecture;
use eframe::egui;
use shlab_core::lesson::Control;
use shlab_core::model::Model;
use shlab_core::scene::Effects;

/// The status line: the details toggle, the matrices, the warnings, the
/// equation and (when the lesson lists them) the numbers; the diagnostics
/// only with "details".
pub fn panel_ui(ui: &mut egui::Ui, model: &mut Model, lecture: &Lecture, prefs: &mut Prefs, viewport: &mut Viewport) {
    // The numbers first: when the panel grows, the first rows stay in sight.
    if lecture.shows(Control::Numbers, prefs.all_controls) {
        super::controls::numbers_ui(ui, model);
    }
    ui.horizontal_wrapped(|ui| {
        ui.toggle_value(&mut prefs.details, "details");
        egui::CollapsingHeader::new("irradiance matrices M")
            .id_salt("matrices")
            .show(ui, |ui| crate::ui::figures::matrices::matrices_ui(ui, model));
        warnings_ui(ui, model);
    });
    equation_ui(ui, model);
    if prefs.details {
        let link = crate::ui::link_of(model, lecture);
        ui.horizontal_wrapped(|ui| {
            ui.add(egui::Label::new(egui::RichText::new(format!("link: #{link}")).small().monospace()).wrap());
            if ui.small_button("copy link").clicked() {
                ui.ctx().copy_text(format!("#{link}"));
            }
        });
        viewport.shader_ui(ui, model.scene().effects, &model.probe().projection.status());
        ui.label(
            egui::RichText::new(format!("frame {:.1} ms · render {:.1} ms", model.frame_ms, model.render_ms)).small(),
        );
    }
}

/// The warnings, each once (with a count), folded under one header that
/// says how many there are.
fn warnings_ui(ui: &mut egui::Ui, model: &mut Model) {
    if model.messages.is_empty() {
        return;
    }
    let unique = super::unique_warnings(&model.messages);
    let title = egui::RichText::new(format!("{} warning(s)", unique.len())).color(super::WARNING);
    let mut clear = false;
    egui::CollapsingHeader::new(title).id_salt("warnings").show(ui, |ui| {
        for (text, n) in &unique {
            let text = if *n > 1 { format!("{text} (×{n})") } else { text.to_string() };
            ui.add(egui::Label::new(egui::RichText::new(text).color(super::WARNING)).wrap());
        }
        clear = ui.button("clear warnings").clicked();
    });
    if clear {
        model.messages.clear();
    }
}

/// The lecture's illumination equation with the terms that are on.
fn equation_ui(ui: &mut egui::Ui, model: &Model) {
    let scene = model.scene();
    let e = scene.effects;
    let m = &scene.material;
    let mut terms = Vec::new();
    if e.contains(Effects::AMBIENT) {
        terms.push(format!("I_a·{:.2}", m.ka));
    }
    let spec = if e.contains(Effects::BLINN) { "(N·H)" } else { "(R·V)" };
    match (e.contains(Effects::DIFFUSE), e.contains(Effects::SPECULAR)) {
        (true, true) => terms.push(format!("Σ f_att I_i [{:.2}(N·L) + {:.2}{spec}^{:.0}]", m.kd, m.ks, m.shininess)),
        (true, false) => terms.push(format!("Σ f_att I_i {:.2}(N·L)", m.kd)),
        (false, true) => terms.push(format!("Σ f_att I_i {:.2}{spec}^{:.0}", m.ks, m.shininess)),
        _ => {}
    }
    if e.contains(Effects::SH_IRRADIANCE) {
        terms.push(format!("{:.2}·E_{}(N)/π", m.kd, scene.order));
    }
    if e.contains(Effects::EXACT_IRRADIANCE) {
        terms.push(format!("{:.2}·E(N)/π", m.kd));
    }
    if e.contains(Effects::REFLECTION) {
        terms.push(format!("{:.2}·L(R)", m.ks));
    }
    let text = if e.contains(Effects::ERROR_VIEW) {
        "colour = |E_L − E| / E (magenta: E_L < 0)".to_string()
    } else if terms.is_empty() {
        "I = 0 (no term on)".to_string()
    } else {
        format!("I = {}", terms.join(" + "))
    };
    ui.add(egui::Label::new(egui::RichText::new(text).monospace()).wrap());
}
