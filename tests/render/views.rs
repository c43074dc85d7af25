//! The radiance and split views on a real (software) GPU, lavapipe in CI:
//! what each side of the picture shows, against the views it is made of and
//! against the reconstruction's known value. Small pictures.

use shlab_core::model::{ProbeState, sun_probe};
use shlab_core::probe::linear_to_srgb;
use shlab_core::scene::{Effects, MeshKind, Scene};
use shlab_render::upload::prepare;
use shlab_render::{Renderer, headless_device};

const SIZE: u32 = 48;
/// 8-bit steps allowed between a pixel and its expected value: sRGB
/// encoding of an f32 sum rounds to the nearest step, ±1 either way.
const LEVEL_TOLERANCE: i32 = 1;
/// Columns either side of the divider left out: multisampled pixels that
/// straddle it mix both sides.
const DIVIDER_MARGIN: u32 = 1;

fn renderer() -> Renderer {
    let (device, queue, _) = headless_device().unwrap_or_else(|e| panic!("{e}"));
    Renderer::new(device, queue)
}

fn render(r: &mut Renderer, state: &mut ProbeState, scene: &Scene) -> Vec<u8> {
    prepare(r, scene, state, &|_| {});
    r.render_to_rgba8(scene, SIZE, SIZE).expect("render")
}

fn scene(effects: &str, order: usize) -> Scene {
    Scene {
        mesh: MeshKind::Sphere,
        effects: Effects::parse(effects).expect("effects"),
        order,
        exposure: 0.02,
        ..Default::default()
    }
}

fn pixel(rgba: &[u8], x: u32, y: u32) -> [i32; 3] {
    let i = 4 * (y * SIZE + x) as usize;
    [rgba[i] as i32, rgba[i + 1] as i32, rgba[i + 2] as i32]
}

/// At order 0 the radiance view's background is the probe's mean radiance
/// L_00·Y_00 everywhere (Y_00 = 1/√(4π)); at order 4 it is not uniform any
/// more, and differs from the probe itself.
#[test]
fn the_radiance_view_shows_the_reconstruction_behind_the_object() {
    let mut r = renderer();
    let mut state = ProbeState::new(sun_probe());
    let flat = render(&mut r, &mut state, &scene("background,radiance", 0));
    let exposure = 0.02f64;
    let expected: Vec<i32> = state.radiance[0]
        .iter()
        .map(|l| {
            let v = (l / (4.0 * std::f64::consts::PI).sqrt() * exposure).clamp(0.0, 1.0) as f32;
            (linear_to_srgb(v) * 255.0).round() as i32
        })
        .collect();
    for (x, y) in [(1, 1), (SIZE - 2, 1), (1, SIZE - 2), (SIZE - 2, SIZE - 2), (SIZE / 2, 2)] {
        let p = pixel(&flat, x, y);
        for ch in 0..3 {
            assert!((p[ch] - expected[ch]).abs() <= LEVEL_TOLERANCE, "({x}, {y}): {p:?} vs L_00·Y_00 {expected:?}");
        }
    }
    let banded = render(&mut r, &mut state, &scene("background,radiance", 4));
    let probe = render(&mut r, &mut state, &scene("background", 4));
    let corners: Vec<[i32; 3]> = [(1, 1), (SIZE - 2, 1), (1, SIZE - 2), (SIZE - 2, SIZE - 2)]
        .into_iter()
        .map(|(x, y)| pixel(&banded, x, y))
        .collect();
    assert!(corners.windows(2).any(|w| w[0] != w[1]), "order 4 is not flat: {corners:?}");
    assert_ne!(banded, probe, "the reconstruction is not the probe");
}

/// The split view is the exact view left of the divider and the SH view
/// right of it, pixel for pixel; with the radiance view, the background
/// is the probe on the left and its reconstruction on the right.
#[test]
fn the_split_view_is_exact_on_the_left_and_sh_on_the_right() {
    let mut r = renderer();
    let mut state = ProbeState::new(sun_probe());
    for split in [0.5f32, 0.3] {
        let mut s = scene("exact,split,background,radiance", 0);
        s.split = split;
        let both = render(&mut r, &mut state, &s);
        let exact = render(&mut r, &mut state, &scene("exact,background", 0));
        let sh = render(&mut r, &mut state, &scene("sh,background,radiance", 0));
        let divider = (split * SIZE as f32) as u32;
        let mut compared = [0, 0];
        for y in 0..SIZE {
            for x in 0..SIZE {
                if x + DIVIDER_MARGIN >= divider && x <= divider + DIVIDER_MARGIN {
                    continue;
                }
                let left = x < divider;
                let want = pixel(if left { &exact } else { &sh }, x, y);
                let got = pixel(&both, x, y);
                for ch in 0..3 {
                    assert!(
                        (got[ch] - want[ch]).abs() <= LEVEL_TOLERANCE,
                        "split {split}, ({x}, {y}) on the {} side: {got:?} vs {want:?}",
                        if left { "exact" } else { "SH" }
                    );
                }
                compared[left as usize] += 1;
            }
        }
        assert!(compared[0] > 0 && compared[1] > 0, "{compared:?}");
        assert_ne!(exact, sh, "the two sides differ at order 0, so the test can fail");
    }
}
