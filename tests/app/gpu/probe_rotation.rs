//! The app turns the lighting, not the normals: the probe rotation turns
//! the coefficients (so M changes, by a known answer), the error against
//! the turned brute force stays what it was, and on the GPU (lavapipe) a
//! turned probe renders like the unturned one seen from the inversely
//! turned camera, with a bright spot landing where R sends it.

use crate::picture;
use picture::{brightest, project};

use shlab_core::model::{self, Model, Needs, ProbeState, Setting, probe_frame_rotation};
use shlab_core::probe::{Geometry, Layout, Probe, world_to_probe};
use shlab_core::scene::{Effects, MeshKind, ProbeRotation, Scene};
use shlab_core::sh::rotation;
use shlab_core::sh::{self, Window, WindowKind};
use shlab_render::upload::prepare;
use shlab_render::{Bindings, Renderer, headless_device};

/// nᵀM'n against (R⁻¹n)ᵀM(R⁻¹n): both are E at a unit normal from nine
/// f64 coefficients, rotated once; round-off only.
const MATRIX_TOLERANCE: f64 = 1e-12;
/// M must move by more than this (relative to its largest entry) under a
/// generic turn: a turn that left M alone would mean the normals turn.
const MATRIX_MOVES: f64 = 1e-2;
/// |nrms turned − nrms unturned| at order 8, absolute (nrms is a ratio):
/// the turned exact map is the brute force looked up bilinearly on its
/// 64×32 grid (as the shader does), an error of about 1e-3 of E for this
/// probe; the SH error itself is rotation invariant.
const TURNED_NRMS_TOLERANCE: f64 = 2e-3;
/// 8-bit steps per channel between the turned probe and the unturned one
/// seen from the inversely turned camera: the sphere's tessellation does
/// not turn with the camera (silhouette pixels) and the bilinear lookups
/// fall at other texel positions.
const PIXEL_STEPS: u8 = 8;
/// Share of pixels allowed past PIXEL_STEPS: the silhouette.
const PIXEL_OUTLIER_SHARE: f64 = 0.02;
/// The error view, mean 8-bit steps per channel: it magnifies |E_L − E|/E
/// about 400× (0.25 at the top of the ramp), so the ~1e-3 of E that the
/// bilinear lookup of the turned exact map moves shifts the ramp's dark
/// zero lines by a pixel; measured 1.5.
const ERROR_VIEW_MEAN_STEPS: f64 = 4.0;
/// Pixels between the brightest spot and where R·d projects: a 4° spot on
/// a 96-pixel sphere, centroid of a quantised peak (as tests/app/gpu/pictures.rs).
const SPOT_PIXELS: f64 = 4.0;
const SIZE: u32 = 96;
/// A generous bound for a small probe's SH error job on a loaded shared machine.
const SETTLE_SECONDS: f64 = 120.0;

/// A turn with all three angles, none of them special.
fn generic_turn() -> ProbeRotation {
    ProbeRotation { yaw: 0.9, pitch: -0.5, roll: 0.35 }
}

/// The default probe, area-averaged small enough that its brute force is quick.
fn small_default_probe() -> ProbeState {
    let mut state = ProbeState::new(shlab_core::assets::default_probe().downsampled_to(128 * 64));
    state.ensure_exact(&|_| {});
    state
}

fn model_of(state: ProbeState, order: usize) -> Model {
    let scene = Scene { order, ..Default::default() };
    Model::new(state, scene, WindowKind::None, std::sync::Arc::new(|| {}), Bindings::exact_effects())
}

fn matrices(model: &Model) -> [[[f64; 4]; 4]; 3] {
    sh::irradiance_matrices(&sh::windowed(model.radiance(), 2, &Window::None)).expect("order 2 matrices")
}

fn quadratic_form(m: &[[f64; 4]; 4], n: [f64; 3]) -> f64 {
    let v = [n[0], n[1], n[2], 1.0];
    (0..4).map(|i| (0..4).map(|j| v[i] * m[i][j] * v[j]).sum::<f64>()).sum()
}

/// The 26 directions of a 3×3×3 cube's faces, edges and corners.
fn directions() -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for x in -1..=1 {
        for y in -1..=1 {
            for z in -1..=1 {
                if (x, y, z) != (0, 0, 0) {
                    let v = [x as f64, y as f64, z as f64];
                    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                    out.push(v.map(|c| c / n));
                }
            }
        }
    }
    out
}

#[test]
fn turning_the_probe_changes_m_as_the_turned_lighting_requires() {
    let mut model = model_of(ProbeState::new(shlab_core::assets::default_probe().downsampled_to(128 * 64)), 2);
    let before = matrices(&model);
    model.apply(&Setting::Turn(generic_turn()));
    let after = matrices(&model);
    let scale = before.iter().flatten().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    let moved = before
        .iter()
        .flatten()
        .flatten()
        .zip(after.iter().flatten().flatten())
        .fold(0.0f64, |a, (b, c)| a.max((b - c).abs()));
    assert!(moved > MATRIX_MOVES * scale, "M moved by {moved:e} (largest entry {scale:e})");
    // Known answer: the turned lighting's E at n is the unturned E at R⁻¹n.
    let r = probe_frame_rotation(&generic_turn());
    for n in directions() {
        let back = rotation::apply(&rotation::transpose(&r), n);
        for ch in 0..3 {
            let (turned, expected) = (quadratic_form(&after[ch], n), quadratic_form(&before[ch], back));
            assert!(
                (turned - expected).abs() < MATRIX_TOLERANCE * expected.abs().max(1.0),
                "n {n:?} ch {ch}: nᵀM'n = {turned}, (R⁻¹n)ᵀM(R⁻¹n) = {expected}"
            );
        }
    }
    // Turning back gives the coefficients back.
    model.apply(&Setting::Turn(ProbeRotation::default()));
    assert_eq!(matrices(&model), before, "the identity turn is the probe itself");
}

/// The probe frame rotation of a world turn is the turn in the probe frame:
/// yaw about world +Y is a turn about the probe's +z (its up), by minus
/// the angle: world → probe is a reflection (det −1), and conjugating by a
/// reflection reverses a rotation's sense (world +X, +Y, +Z are probe −y,
/// +z, +x: a left-handed triple).
#[test]
fn yaw_is_a_turn_about_the_probe_up_axis() {
    let r = probe_frame_rotation(&ProbeRotation::yaw(0.7));
    let expected = rotation::axis_angle([0.0, 0.0, 1.0], -(0.7f32 as f64));
    for (a, b) in r.iter().flatten().zip(expected.iter().flatten()) {
        assert!((a - b).abs() < MATRIX_TOLERANCE, "{r:?} vs {expected:?}");
    }
    // And a light at world d ends at R·d: world up pitched forward.
    let turn = ProbeRotation { pitch: std::f32::consts::FRAC_PI_2, ..Default::default() };
    let up = rotation::apply(&turn.world_matrix(), [0.0, 1.0, 0.0]);
    for (a, b) in up.iter().zip([0.0, 0.0, 1.0]) {
        assert!((a - b).abs() < 1e-7, "pitch +90° sends up to {up:?}, expected +Z");
    }
}

#[test]
fn the_error_at_order_8_stays_as_low_after_a_turn() {
    let mut model = model_of(small_default_probe(), 8);
    // The error is a background job: wait for it, as a check does.
    model.settle(Needs::default(), SETTLE_SECONDS).unwrap_or_else(|e| panic!("{e}"));
    let unturned = model.error().expect("the exact map is known").nrms[3];
    for turn in [generic_turn(), ProbeRotation::yaw(2.0), ProbeRotation { pitch: 1.3, roll: -2.2, yaw: 0.0 }] {
        model.apply(&Setting::Turn(turn));
        model.settle(Needs::default(), SETTLE_SECONDS).unwrap_or_else(|e| panic!("{e}"));
        let turned = model.error().expect("the exact map is known").nrms[3];
        eprintln!("{turn:?}: nrms {turned:.5} (unturned {unturned:.5})");
        assert!(
            (turned - unturned).abs() < TURNED_NRMS_TOLERANCE,
            "{turn:?}: nrms {turned} against {unturned} unturned"
        );
    }
}

// ---- On the GPU (lavapipe) -------------------------------------------------

fn renderer() -> Renderer {
    let (device, queue, info) = headless_device().unwrap_or_else(|e| panic!("{e}"));
    eprintln!("adapter: {} ({:?})", info.name, info.backend);
    Renderer::new(device, queue)
}

fn render(r: &mut Renderer, state: &mut ProbeState, scene: &Scene) -> Vec<u8> {
    prepare(r, scene, state, &|_| {});
    r.render_to_rgba8(scene, SIZE, SIZE).expect("render")
}

fn scene(effects: &str, order: usize, exposure: f32) -> Scene {
    Scene {
        mesh: MeshKind::Sphere,
        effects: Effects::parse(effects).expect("effects"),
        order,
        exposure,
        ..Default::default()
    }
}

#[test]
fn a_turned_probe_looks_like_the_unturned_one_from_the_inversely_turned_camera() {
    let mut r = renderer();
    // Area-averaged to 128×64: the mirror shows no detail finer than the
    // sphere's facets, which do not turn with the camera.
    let mut state = ProbeState::new(shlab_core::assets::default_probe().downsampled_to(128 * 64));
    let exposure = model::auto_exposure(&state.radiance);
    for effects in ["sh,background", "reflection,background", "exact", "error"] {
        let mut turned = scene(effects, 8, exposure);
        turned.camera.yaw = 0.4;
        turned.probe_rotation = ProbeRotation::yaw(1.1);
        let mut reference = turned.clone();
        reference.probe_rotation = ProbeRotation::default();
        reference.camera.yaw = 0.4 - 1.1;
        let a = render(&mut r, &mut state, &turned);
        let b = render(&mut r, &mut state, &reference);
        let off =
            a.chunks_exact(4).zip(b.chunks_exact(4)).filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > PIXEL_STEPS));
        let share = off.count() as f64 / (SIZE * SIZE) as f64;
        let worst = a.iter().zip(&b).map(|(p, q)| p.abs_diff(*q)).max().unwrap_or(0);
        eprintln!("{effects}: {share:.4} of the pixels past {PIXEL_STEPS} steps, worst {worst}");
        if std::env::var_os("SHLAB_WRITE").is_some() {
            for (name, img) in [("turned", &a), ("reference", &b)] {
                let path = format!("{}/{name}-{effects}.png", env!("CARGO_TARGET_TMPDIR"));
                image::RgbaImage::from_raw(SIZE, SIZE, img.clone()).expect("size").save(path).expect("png");
            }
        }
        let mean = a.iter().zip(&b).map(|(p, q)| p.abs_diff(*q) as f64).sum::<f64>() / a.len() as f64 * 4.0 / 3.0;
        eprintln!("{effects}: mean {mean:.2} steps");
        if effects == "error" {
            assert!(mean < ERROR_VIEW_MEAN_STEPS, "{effects}: {mean:.2} steps off on average");
        } else {
            assert!(
                share < PIXEL_OUTLIER_SHARE,
                "{effects}: {share:.3} of the pixels differ by more than {PIXEL_STEPS}"
            );
        }
        // Not a test that cannot fail: the turn must show.
        let still = render(&mut r, &mut state, &Scene { probe_rotation: ProbeRotation::default(), ..turned.clone() });
        let changed = a.chunks_exact(4).zip(still.chunks_exact(4)).filter(|(p, q)| p != q).count();
        assert!(changed > (SIZE * SIZE / 10) as usize, "{effects}: turning the probe changed {changed} pixels");
    }
}

/// A black probe with a 4° spot of radiance 1000 around world direction d.
fn spot_probe(d: [f64; 3]) -> Probe {
    let p = world_to_probe(d);
    let (w, h) = (256, 128);
    let g = Geometry::new(Layout::Equirect, w, h);
    let cos_radius = 4f64.to_radians().cos();
    let pixels = (0..h)
        .flat_map(|r| (0..w).map(move |c| (r, c)))
        .map(|(r, c)| {
            let t = g.texel_direction(r, c).expect("direction");
            let inside = t[0] * p[0] + t[1] * p[1] + t[2] * p[2] >= cos_radius;
            [if inside { 1000.0 } else { 0.0 }; 3]
        })
        .collect();
    Probe::from_pixels("spot", Layout::Equirect, w, h, pixels).expect("valid")
}

#[test]
fn a_turned_spot_lights_the_sphere_where_the_turn_sends_it() {
    let mut r = renderer();
    // A spot behind, below and left: the turn brings it to the front.
    let d = [-0.3f64, -0.4, -0.866];
    let d = d.map(|c| c / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
    let mut state = ProbeState::new(spot_probe(d));
    let turn = ProbeRotation { yaw: 2.6, pitch: 0.5, roll: 0.3 };
    let sent = rotation::apply(&turn.world_matrix(), d);
    assert!(sent[2] > 0.5, "the turned spot {sent:?} faces the camera on +Z");
    for (effects, exposure) in [("sh", 0.15), ("exact", 0.15)] {
        let mut s = scene(effects, 8, exposure);
        s.probe_rotation = turn;
        let (x, y) = brightest(&render(&mut r, &mut state, &s), SIZE);
        let (px, py) = project(SIZE, &s.camera, sent);
        assert!(
            (x - px).abs() < SPOT_PIXELS && (y - py).abs() < SPOT_PIXELS,
            "{effects}: brightest at ({x}, {y}), R·d projects to ({px}, {py})"
        );
    }
    // The background: a camera looking along R·d sees the spot in the middle.
    let mut s = scene("background", 2, 0.01);
    s.probe_rotation = turn;
    s.camera.distance = 40.0;
    s.camera.yaw = (-sent[0]).atan2(-sent[2]) as f32;
    s.camera.pitch = (-sent[1]).asin() as f32;
    let (x, y) = brightest(&render(&mut r, &mut state, &s), SIZE);
    let c = SIZE as f64 / 2.0;
    assert!((x - c).abs() < 3.0 && (y - c).abs() < 3.0, "background spot at ({x}, {y}), expected the centre");
}

/// Shift+drag turns the probe (yaw, pitch), Alt+drag rolls it, a plain drag
/// leaves it to the camera; angles stay in the sliders' −π..π.
#[test]
fn a_drag_with_a_modifier_turns_the_probe() {
    use eframe::egui::{Modifiers, vec2};
    use shlab::ui::panels::viewport::turn_probe_by_drag;
    let mut turn = ProbeRotation::default();
    assert!(!turn_probe_by_drag(&mut turn, Modifiers::NONE, vec2(30.0, 10.0)));
    assert!(turn.is_identity(), "a plain drag orbits the camera");
    assert!(turn_probe_by_drag(&mut turn, Modifiers::SHIFT, vec2(30.0, 10.0)));
    assert!((turn.yaw - 0.3).abs() < 1e-6 && (turn.pitch - 0.1).abs() < 1e-6 && turn.roll == 0.0, "{turn:?}");
    assert!(turn_probe_by_drag(&mut turn, Modifiers::ALT, vec2(-50.0, 99.0)));
    assert!((turn.roll + 0.5).abs() < 1e-6 && (turn.pitch - 0.1).abs() < 1e-6, "{turn:?}");
    assert!(turn_probe_by_drag(&mut turn, Modifiers::SHIFT, vec2(400.0, 0.0)));
    assert!(turn.yaw.abs() <= std::f32::consts::PI, "wrapped: {turn:?}");
}
