//! `matrices`: the polynomial with c1..c5 and the live 4×4 irradiance
//! matrices M of the probe (E = nᵀMn), copyable as WGSL, GLSL and JSON.
//! The status line shows the same matrices, folded away.

use super::{Action, Figure};
use crate::lesson::FigureId;
use crate::model::Model;
use crate::sh;
use eframe::egui;

#[derive(Debug)]
pub struct Matrices;

impl Figure for Matrices {
    fn id(&self) -> FigureId {
        FigureId::new("matrices")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../lessons/figures/matrices.md")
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
    ui.horizontal(|ui| {
        for (name, mat) in ["R", "G", "B"].iter().zip(&m) {
            ui.vertical(|ui| {
                ui.label(format!("M_{name}"));
                for row in mat {
                    let text = row.iter().map(|v| format!("{v:>8.4}")).collect::<Vec<_>>().join(" ");
                    ui.label(egui::RichText::new(text).monospace().small());
                }
            });
        }
    });
    ui.horizontal(|ui| {
        let header = format!("SH Lab: radiance of {}, order 2, window {}", state.probe.name, window.name());
        for (label, language) in
            [("copy WGSL", crate::export::Language::Wgsl), ("copy GLSL", crate::export::Language::Glsl)]
        {
            if ui.small_button(label).clicked() {
                ui.ctx().copy_text(crate::export::shader_constants(language, &header, "radiance", &windowed, Some(&m)));
            }
        }
        if ui.small_button("copy JSON").clicked() {
            ui.ctx().copy_text(crate::export::matrices_json(&m));
        }
    });
    super::conventions::copy_buttons_ui(ui, model);
}
