//! Where a few named widgets were drawn in the last frame, and what a few
//! of them said: the hooks a test drives the real UI by. egui draws the
//! whole window into one canvas, so a browser test cannot find a slider in
//! the page's DOM; the panels record its place here under a stable name
//! (`coefficient L_1,0`, `channel G`, `question 1`, …), the browser test
//! reads it through `WebHandle::widget_rect`, and then clicks, drags and
//! types with the real mouse and keyboard, as a student would.
//!
//! Rects are in CSS pixels from the canvas' top-left corner (egui points
//! times the zoom factor, which is what a page's mouse events measure).
//! Marks are kept per thread (the one that draws the UI: the page's in the
//! browser) and only those of the newest frame are answered.

use eframe::egui;
use std::cell::RefCell;
use std::collections::HashMap;

/// A widget's place: all of it, and the part inside its clip rect (None
/// when a scroll area hides it entirely).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Place {
    pub rect: egui::Rect,
    pub visible: Option<egui::Rect>,
}

#[derive(Debug, Default)]
struct Marks {
    /// egui's pass number of the newest mark.
    pass: u64,
    places: HashMap<String, (u64, Place)>,
    texts: HashMap<String, (u64, String)>,
}

thread_local! {
    static MARKS: RefCell<Marks> = RefCell::new(Marks::default());
}

/// Records where `name` was drawn this frame (its `rect` as laid out, in
/// points; what of it shows is cut by the ui's clip rect).
pub fn place(ui: &egui::Ui, name: &str, rect: egui::Rect) {
    let ctx = ui.ctx();
    let zoom = ctx.zoom_factor();
    let scale = |r: egui::Rect| {
        egui::Rect::from_min_max((r.min.to_vec2() * zoom).to_pos2(), (r.max.to_vec2() * zoom).to_pos2())
    };
    let clipped = rect.intersect(ui.clip_rect());
    let visible = (clipped.is_positive()).then(|| scale(clipped));
    let pass = ctx.cumulative_pass_nr();
    MARKS.with_borrow_mut(|m| {
        m.pass = m.pass.max(pass);
        m.places.insert(name.to_string(), (pass, Place { rect: scale(rect), visible }));
    });
}

/// Records what `name` says this frame (a verdict, a progress line).
pub fn text(ui: &egui::Ui, name: &str, text: &str) {
    let pass = ui.ctx().cumulative_pass_nr();
    MARKS.with_borrow_mut(|m| {
        m.pass = m.pass.max(pass);
        m.texts.insert(name.to_string(), (pass, text.to_string()));
    });
}

/// Where `name` was drawn in the newest frame, if it was.
pub fn place_of(name: &str) -> Option<Place> {
    MARKS.with_borrow(|m| m.places.get(name).filter(|(pass, _)| *pass == m.pass).map(|(_, p)| *p))
}

/// What `name` said in the newest frame, if it was drawn.
pub fn text_of(name: &str) -> Option<String> {
    MARKS.with_borrow(|m| m.texts.get(name).filter(|(pass, _)| *pass == m.pass).map(|(_, t)| t.clone()))
}

/// The names marked in the newest frame, sorted (for a test's message).
pub fn names() -> Vec<String> {
    MARKS.with_borrow(|m| {
        let mut names: Vec<String> = m
            .places
            .iter()
            .filter(|(_, (pass, _))| *pass == m.pass)
            .map(|(n, _)| n.clone())
            .chain(m.texts.iter().filter(|(_, (pass, _))| *pass == m.pass).map(|(n, _)| n.clone()))
            .collect();
        names.sort();
        names.dedup();
        names
    })
}
