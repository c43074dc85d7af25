//! Reproducible noise for random test maps, without a dependency
//! (tests/core/reference/hierarchy.rs, tests/core/project/fast.rs, tests/render/gpu_compute.rs).

/// xorshift64*: values in [0, 1), the same sequence for the same seed.
pub fn noise(seed: u64) -> impl FnMut() -> f32 {
    let mut state = seed | 1;
    move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
    }
}
