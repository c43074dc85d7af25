//! SH Lab: real-time illumination and spherical-harmonic lighting, taught
//! live (Ramamoorthi & Hanrahan 2001, "An Efficient Representation for
//! Irradiance Environment Maps").
//!
//! The crate is organised as rooms with one-way doors (see README):
//! [`sh`] owns all SH math; [`probe`] reads light probes in every layout;
//! [`project`] turns a probe into SH coefficients; [`reference`] computes
//! the brute-force ground truth and error metrics. Everything here builds
//! for wasm32 too: IO sits at the edges and threads behind `cfg`.

pub mod assets;
pub mod bench;
pub mod export;
pub mod lesson;
pub mod model;
pub mod parallel;
pub mod probe;
pub mod project;
pub mod reference;
pub mod render;
pub mod scene;
pub mod sh;
pub mod ui;
#[cfg(target_arch = "wasm32")]
pub mod web;
