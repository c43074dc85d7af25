//! The panels around the viewport, one file each: controls (left), lesson
//! (right), status (bottom), viewport (centre).

pub mod controls;
pub mod lesson;
pub mod marks;
pub mod status;
pub mod viewport;

use eframe::egui::Color32;

/// Negative irradiance (ringing), as the error view draws it.
pub const MAGENTA: Color32 = Color32::from_rgb(230, 60, 230);
/// Negative irradiance as the shader paints it in the error view (1, 0, 1).
pub const MAGENTA_SHADER: Color32 = Color32::from_rgb(255, 0, 255);
/// Warnings (bad pixels replaced, values ignored).
pub const WARNING: Color32 = Color32::from_rgb(255, 170, 60);
/// Errors (a file that could not be read): red, unlike any warning.
pub const ERROR: Color32 = Color32::from_rgb(255, 80, 80);

/// The errors, red and wrapped to the panel's width, newest first, with
/// a button that dismisses them.
pub fn errors_ui(ui: &mut eframe::egui::Ui, model: &mut shlab_core::model::Model) {
    if model.errors.is_empty() {
        return;
    }
    for e in model.errors.iter().rev().take(3) {
        ui.add(eframe::egui::Label::new(eframe::egui::RichText::new(e).color(ERROR)).wrap());
    }
    if ui.button("dismiss errors").clicked() {
        model.errors.clear();
    }
}

/// The warnings, each once with how many times it came, newest first.
pub fn unique_warnings(messages: &[String]) -> Vec<(&str, usize)> {
    let mut out: Vec<(&str, usize)> = Vec::new();
    for m in messages.iter().rev() {
        match out.iter_mut().find(|(t, _)| *t == m.as_str()) {
            Some((_, n)) => *n += 1,
            None => out.push((m.as_str(), 1)),
        }
    }
    out
}
