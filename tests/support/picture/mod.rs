//! Where things land in a rendered picture: the GPU tests that find a bright
//! spot on the sphere (tests/app/gpu/pictures.rs, tests/app/gpu/probe_rotation.rs) share these.

use shlab_core::scene::Camera;

/// Centroid of the pixels within two 8-bit steps of the brightest (RGBA8,
/// `size`×`size`): the peak of a broad, quantised highlight.
pub fn brightest(rgba: &[u8], size: u32) -> (f64, f64) {
    let lum = |p: &[u8]| p[0] as u32 + p[1] as u32 + p[2] as u32;
    let max = rgba.chunks_exact(4).map(lum).max().unwrap_or(0);
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
    for (i, p) in rgba.chunks_exact(4).enumerate() {
        if lum(p) + 6 >= max {
            sx += (i as u32 % size) as f64 + 0.5;
            sy += (i as u32 / size) as f64 + 0.5;
            n += 1.0;
        }
    }
    (sx / n, sy / n)
}

/// Where a world point lands in a square `size` picture (pixels, y down).
pub fn project(size: u32, camera: &Camera, p: [f64; 3]) -> (f64, f64) {
    let clip = camera.view_projection(1.0) * glam::Vec4::new(p[0] as f32, p[1] as f32, p[2] as f32, 1.0);
    let ndc = (clip.x / clip.w, clip.y / clip.w);
    (((ndc.0 + 1.0) * 0.5 * size as f32) as f64, ((1.0 - ndc.1) * 0.5 * size as f32) as f64)
}
