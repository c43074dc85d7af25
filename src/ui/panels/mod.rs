//! The panels around the viewport, one file each: controls (left), lesson
//! (right), status (bottom), viewport (centre).

pub mod controls;
pub mod lesson;
pub mod status;
pub mod viewport;

use eframe::egui::Color32;

/// Negative irradiance (ringing), as the error view draws it.
pub const MAGENTA: Color32 = Color32::from_rgb(230, 60, 230);
/// Messages and warnings.
pub const WARNING: Color32 = Color32::from_rgb(255, 170, 60);
