//! The status line below the viewport: the deep link, the illumination
//! equation with the values at the cursor, the numbers, the irradiance
//! matrices, the shader the key compiled to, progress and messages.

use super::viewport::Viewport;
use crate::lesson::Control;
use crate::model::Model;
use crate::scene::Effects;
use crate::ui::Prefs;
use crate::ui::lecture::Lecture;
use eframe::egui;

pub fn panel_ui(ui: &mut egui::Ui, model: &mut Model, lecture: &Lecture, prefs: &Prefs, viewport: &mut Viewport) {
    let link = crate::ui::link_of(model, lecture);
    ui.horizontal(|ui| {
        ui.label(egui::RichText::new(format!("link: #{link}")).small().monospace());
        if ui.small_button("copy").clicked() {
            ui.ctx().copy_text(format!("#{link}"));
        }
    });
    equation_ui(ui, model, viewport.hover.as_ref());
    if lecture.shows(Control::Numbers, prefs.all_controls) {
        super::controls::numbers_ui(ui, model);
    }
    egui::CollapsingHeader::new("irradiance matrices M (E(n) = n^T M n, n = (x, y, z, 1))")
        .show(ui, |ui| crate::ui::figures::matrices::matrices_ui(ui, model));
    viewport.shader_ui(ui, model.scene.effects);
    for (label, fraction) in model.jobs.progress() {
        ui.add(egui::ProgressBar::new(fraction).text(label).show_percentage());
    }
    for m in model.messages.iter().rev().take(3) {
        ui.colored_label(super::WARNING, m);
    }
    if !model.messages.is_empty() && ui.small_button("clear messages").clicked() {
        model.messages.clear();
    }
}

/// The lecture's illumination equation with the terms that are on, and
/// the value of every term at the pixel under the cursor.
fn equation_ui(ui: &mut egui::Ui, model: &Model, hover: Option<&crate::scene::Hit>) {
    let scene = &model.scene;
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
    ui.label(egui::RichText::new(text).monospace());
    let Some(hit) = hover.filter(|_| !e.contains(Effects::ERROR_VIEW)) else { return };
    let terms = crate::scene::terms_at(scene, hit);
    let rgb = |c: [f32; 3]| format!("({:.3}, {:.3}, {:.3})", c[0], c[1], c[2]);
    let mut parts =
        vec![format!("at the cursor: N = ({:.2}, {:.2}, {:.2})", hit.normal[0], hit.normal[1], hit.normal[2])];
    if e.contains(Effects::AMBIENT) {
        parts.push(format!("I_a k_a = {}", rgb(terms.ambient)));
    }
    for (i, l) in terms.lights.iter().enumerate() {
        parts.push(format!(
            "light {}: f_att {:.3}, N·L {:.3}, {spec} {:.3} → diffuse {}, specular {}",
            i + 1,
            l.f_att,
            l.n_dot_l,
            l.cosine,
            rgb(l.diffuse),
            rgb(l.specular)
        ));
    }
    parts.push(format!("sum of these terms = {}", rgb(terms.total())));
    for p in parts {
        ui.label(egui::RichText::new(p).monospace().small());
    }
}
