//! The render crate's integration tests: one binary, a module per room.

/// The repository's root (this binary belongs to src/render): where assets/,
/// lessons/, shaders/ and tests/data/ are.
macro_rules! repo {
    () => {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../..")
    };
}

// Helpers shared with the other test binaries.
#[path = "../support/noise/mod.rs"]
mod noise;

mod gpu_compute;
mod shader_reload;
mod shaders;
mod views;
