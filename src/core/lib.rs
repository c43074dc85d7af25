//! SH Lab's core: real-time illumination and spherical-harmonic lighting
//! without a screen (Ramamoorthi & Hanrahan 2001, "An Efficient
//! Representation for Irradiance Environment Maps").
//!
//! Rooms with one-way doors (ARCHITECTURE.md): [`sh`] owns all SH math;
//! [`probe`] reads light probes in every layout; [`project`] turns a probe
//! into SH coefficients; [`reference`] computes the brute-force ground
//! truth and error metrics; [`scene`] says what is drawn and which effects
//! are on; [`model`] is the app's state and its background jobs;
//! [`lesson`] reads and verifies the lessons; [`export`] writes engine
//! formats. This crate names no UI or GPU crate (egui, eframe, winit,
//! wgpu, naga): its Cargo.toml is the wall. Everything here builds for
//! wasm32 too: IO sits at the edges and threads behind `cfg`.

pub mod assets;
pub mod bench;
pub mod export;
pub mod lesson;
pub mod model;
pub mod names;
pub mod parallel;
pub mod platform;
pub mod probe;
pub mod project;
pub mod reference;
pub mod represent;
pub mod scene;
pub mod sh;
