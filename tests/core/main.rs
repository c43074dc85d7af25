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

mod conventions;
mod deringing;
mod derived_worker;
mod docs;
mod exact_hierarchy;
mod exact_worker;
mod fast_projection;
mod figures;
mod meshes;
mod model_jobs;
mod probe_input;
mod probe_layouts;
mod projection;
mod rotation;
mod sh_basis;
mod web_page;
