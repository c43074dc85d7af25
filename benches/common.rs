//! Seeded, reproducible bench inputs shared by the benches.

use shlab::probe::{Layout, Probe};

/// A deterministic HDR-ish equirect probe of `width`×`height`: a smooth sky,
/// a bright sun and per-texel noise from a fixed seed.
pub fn seeded_probe(width: usize, height: usize) -> Probe {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut noise = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut pixels = Vec::with_capacity(width * height);
    for row in 0..height {
        for col in 0..width {
            let sky = 1.0 - row as f32 / height as f32;
            let sun = if row * 8 / height == 2 && col * 64 / width == 10 { 5000.0 } else { 0.0 };
            let n = noise();
            pixels.push([sky + sun + 0.1 * n, 0.8 * sky + sun, 0.5 + sun * 0.9 + 0.05 * n]);
        }
    }
    Probe::from_pixels("seeded", Layout::Equirect, width, height, pixels).expect("valid probe")
}
