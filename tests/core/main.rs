//! The core crate's integration tests: one binary, a module per room.

/// The repository's root (this binary belongs to src/core): where assets/,
/// lessons/, shaders/ and tests/data/ are.
macro_rules! repo {
    () => {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../..")
    };
}

// Helpers shared with the other test binaries.
#[path = "../support/grid_extremes/mod.rs"]
mod grid_extremes;
#[path = "../support/noise/mod.rs"]
mod noise;

mod export;
mod model;
mod names;
mod probe;
mod project;
mod reference;
mod repository;
mod represent;
mod scene;
mod sh;
