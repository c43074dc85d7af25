//! The panels around the viewport, one file each: controls (left), lesson
//! (right), status (bottom), viewport (centre).

pub mod controls;
pub mod lesson;
pub mod status;
pub mod viewport;

pub use crate::ui::style::{ERROR, MAGENTA, MAGENTA_SHADER, WARNING};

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
