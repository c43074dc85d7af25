//! SH Lab, the app: the egui window over the core's [`Model`] and the
//! renderer (`ui`), and the browser's entry point (`web`, wasm32 only).
//! The math, the probes, the model and the lessons live in `shlab_core`;
//! the wgpu renderer in `shlab_render` (ARCHITECTURE.md).
//!
//! [`Model`]: shlab_core::model::Model

pub mod ui;
#[cfg(target_arch = "wasm32")]
pub mod web;
