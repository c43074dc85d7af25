//! Type and colour for a lecture hall: text that reads from the back row
//! and body text with at least 7:1 contrast (WCAG's AAA level).
//!
//! Sizes are in points at text size 1.0 (the "text size" slider scales
//! them all, as a zoom). Presenter mode (F) enlarges the type itself, so
//! the panels keep their share of the window while the letters grow.

use eframe::egui;
use eframe::egui::Color32;

/// Negative irradiance (ringing), as the error view draws it.
pub const MAGENTA: Color32 = Color32::from_rgb(230, 60, 230);
/// Negative irradiance as the shader paints it in the error view (1, 0, 1).
pub const MAGENTA_SHADER: Color32 = Color32::from_rgb(255, 0, 255);
/// Warnings (bad pixels replaced, values ignored).
pub const WARNING: Color32 = Color32::from_rgb(255, 170, 60);
/// Errors (a file that could not be read): red, unlike any warning.
pub const ERROR: Color32 = Color32::from_rgb(255, 80, 80);

/// Point sizes of the text styles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TypeScale {
    /// Lesson text, labels, buttons, plot axes and legends.
    pub body: f32,
    /// Captions, legends painted on figures, table notes: the smallest figure text.
    pub small: f32,
    /// Numbers and matrices.
    pub monospace: f32,
    pub heading: f32,
}

/// The desk (a laptop in the front row): body 16 pt, figure text 14 pt.
pub const NORMAL: TypeScale = TypeScale { body: 16.0, small: 14.0, monospace: 15.0, heading: 22.0 };
/// Presenter mode: body 24 pt, figure text 18 pt.
pub const PRESENTER: TypeScale = TypeScale { body: 24.0, small: 18.0, monospace: 19.0, heading: 30.0 };

/// The scale for presenter mode on or off.
pub fn scale(presenter: bool) -> TypeScale {
    if presenter { PRESENTER } else { NORMAL }
}

/// Body text on the panel background: near-white on dark, near-black on light.
pub fn text_color(dark: bool) -> egui::Color32 {
    if dark { egui::Color32::from_gray(235) } else { egui::Color32::from_gray(15) }
}

/// Sets the text styles and the theme on every style of `ctx`.
pub fn apply(ctx: &egui::Context, dark: bool, presenter: bool) {
    let s = scale(presenter);
    ctx.set_theme(if dark { egui::Theme::Dark } else { egui::Theme::Light });
    ctx.all_styles_mut(|style| {
        use egui::{FontFamily, FontId, TextStyle};
        style.text_styles = [
            (TextStyle::Small, FontId::new(s.small, FontFamily::Proportional)),
            (TextStyle::Body, FontId::new(s.body, FontFamily::Proportional)),
            (TextStyle::Button, FontId::new(s.body, FontFamily::Proportional)),
            (TextStyle::Heading, FontId::new(s.heading, FontFamily::Proportional)),
            (TextStyle::Monospace, FontId::new(s.monospace, FontFamily::Monospace)),
        ]
        .into();
        style.visuals.override_text_color = Some(text_color(style.visuals.dark_mode));
    });
}

/// WCAG 2 relative luminance of an sRGB colour.
pub fn relative_luminance(c: egui::Color32) -> f32 {
    let channel = |v: u8| {
        let v = v as f32 / 255.0;
        if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
    };
    0.2126 * channel(c.r()) + 0.7152 * channel(c.g()) + 0.0722 * channel(c.b())
}

/// WCAG 2 contrast ratio of two colours (1 to 21).
pub fn contrast(a: egui::Color32, b: egui::Color32) -> f32 {
    let (la, lb) = (relative_luminance(a), relative_luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// A font of the `Small` style: what figures paint their own labels with.
pub fn small_font(ui: &egui::Ui) -> egui::FontId {
    egui::TextStyle::Small.resolve(ui.style())
}
