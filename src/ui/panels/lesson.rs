//! The lesson panel: step through the lecture (buttons, the list, or the
//! clicker keys), presenter mode, and the shown lesson's text and steps.

use crate::model::Model;
use crate::ui::lecture::Lecture;
use eframe::egui;

/// The lesson column; in presenter mode (no controls panel) it also shows
/// the errors that would sit beside the probe controls.
pub fn panel_ui(ui: &mut egui::Ui, lecture: &mut Lecture, model: &mut Model, presenter: bool) {
    let n = lecture.lessons().len();
    let at = lecture.index();
    ui.horizontal(|ui| {
        if ui.add_enabled(at.is_some_and(|i| i > 0), egui::Button::new("< prev")).clicked() {
            lecture.go_to(at.map_or(0, |i| i - 1), model);
        }
        ui.label(match at {
            Some(i) => format!("lesson {} of {n}", i + 1),
            None => format!("{n} lessons"),
        });
        if ui.add_enabled(at.is_none_or(|i| i + 1 < n), egui::Button::new("next >")).clicked() {
            lecture.go_to(at.map_or(0, |i| i + 1), model);
        }
        if ui.selectable_label(lecture.presenter, "presenter (F)").clicked() {
            lecture.set_presenter(!lecture.presenter);
        }
    });
    if presenter {
        super::errors_ui(ui, model);
    }
    let mut pick = None;
    egui::ComboBox::from_id_salt("lesson list")
        .selected_text(lecture.current().map_or("choose a lesson", |l| l.title.as_str()))
        .show_ui(ui, |ui| {
            for (i, l) in lecture.lessons().iter().enumerate() {
                if ui.selectable_label(at == Some(i), format!("{}. {}", i + 1, l.title)).clicked() {
                    pick = Some(i);
                }
            }
        });
    if let Some(i) = pick {
        lecture.go_to(i, model);
    }
    ui.separator();
    if !lecture.body_ui(ui) {
        ui.label("Step through the lecture with the Left and Right arrow keys (or PgUp/PgDn); F for presenter mode.");
    }
}
