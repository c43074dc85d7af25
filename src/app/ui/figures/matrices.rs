//! `matrices`: the polynomial with c1..c5 and the live 4×4 irradiance
//! matrices M of the probe (E = nᵀMn), copyable as WGSL, GLSL and JSON.
//! The status line shows the same matrices, folded away.

use super::{Action, Figure};
use eframe::egui;
use shlab_core::lesson::FigureId;
use shlab_core::model::Model;
use shlab_core::sh;

#[derive(Debug)]
pub struct Matrices;

impl Figure for Matrices {
    fn id(&self) -> FigureId {
        FigureId::new("matrices")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/matrices.md")
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let c = sh::polynomial_constants();
        ui.label(format!("c1..c5 = {:.6}, {:.6}, {:.6}, {:.6}, {:.6}", c[0], c[1], c[2], c[3], c[4]));
        matrices_ui(ui, model);
        None
    }
}

/// The three matrices of the probe at the current window, with copy buttons.
pub fn matrices_ui(ui: &mut egui::Ui, model: &Model) {
    let state = model.probe();
    let window = model.window();
    // The turned probe's coefficients: M turns with the probe.
    let windowed = sh::windowed(model.radiance(), 2, &window);
    let Some(m) = sh::irradiance_matrices(&windowed) else { return };
    // Side by side where the width allows, else one under the other; in
    // figure text, monospace.
    let font = egui::FontId::monospace(crate::ui::style::small_font(ui).size);
    let rows = |mat: &[[f64; 4]; 4]| -> Vec<String> {
        mat.iter().map(|row| row.iter().map(|v| format!("{v:>7.3}")).collect::<Vec<_>>().join(" ")).collect()
    };
    let first = format!("M_R {}", rows(&m[0])[0]);
    let width = ui.painter().layout_no_wrap(first, font.clone(), egui::Color32::WHITE).size().x;
    let gap = ui.spacing().item_spacing.x;
    let across = (((ui.available_width() + gap) / (width + gap)).floor() as usize).clamp(1, 3);
    let block = |ui: &mut egui::Ui, name: &str, mat: &[[f64; 4]; 4]| {
        ui.vertical(|ui| {
            // Rows of a matrix close together, as printed.
            ui.spacing_mut().item_spacing.y = 0.0;
            // The matrix's name beside its first row: "M_R [ … ]".
            for (i, text) in rows(mat).into_iter().enumerate() {
                let prefix = if i == 0 { format!("M_{name}") } else { "   ".to_string() };
                ui.label(egui::RichText::new(format!("{prefix} {text}")).font(font.clone()));
            }
        });
    };
    let named: Vec<(&str, &[[f64; 4]; 4])> = ["R", "G", "B"].into_iter().zip(&m).collect();
    for line in named.chunks(across) {
        ui.horizontal(|ui| {
            for (name, mat) in line {
                block(ui, name, mat);
            }
        });
    }
    // One wrapped row of copy buttons: the matrices, then the nine numbers
    // in each engine's convention.
    ui.horizontal_wrapped(|ui| {
        ui.label("copy");
        let header = format!("SH Lab: radiance of {}, order 2, window {}", state.probe.name, window.name());
        for (label, language) in
            [("WGSL", shlab_core::export::Language::Wgsl), ("GLSL", shlab_core::export::Language::Glsl)]
        {
            if ui.small_button(label).on_hover_text(format!("the matrices as {label} constants")).clicked() {
                ui.ctx().copy_text(shlab_core::export::shader_constants(
                    language,
                    &header,
                    "radiance",
                    &windowed,
                    Some(&m),
                ));
            }
        }
        if ui.small_button("JSON").on_hover_text("the matrices as JSON").clicked() {
            ui.ctx().copy_text(shlab_core::export::matrices_json(&m));
        }
        super::conventions::engine_buttons(ui, model);
    });
}
