//! GPU compute on lavapipe, held against the CPU: the projection onto SH
//! (`render::compute::GpuProjector`) against `project::project_generic`
//! (f64), and the exact irradiance at a list of normals
//! (`render::compute::GpuExactIrradiance`) against the plain brute force
//! `reference::brute_force_at` (f64). Small probes (≤ 256×128): lavapipe
//! is a CPU.

use crate::noise;

use shlab_core::probe::{Layout, Probe};
use shlab_core::sh::{Coefficients, band_and_m};
use shlab_render::compute::{GpuExactIrradiance, GpuProjector, compute_device};

/// GPU f32 sums (per-texel products, 64-way trees, a compensated pass over
/// the workgroups) against the f64 CPU sum, relative to the largest
/// coefficient of each band per channel: f32 rounding of ~10⁴-term sums.
const PROJECTION_RELATIVE: f64 = 1e-4;
/// Order of the projection tests: the app projects at 16.
const ORDER: usize = 16;

fn projector() -> GpuProjector {
    let (device, queue, info) = compute_device().unwrap_or_else(|e| panic!("{e}"));
    eprintln!("adapter: {} ({:?})", info.name, info.backend);
    GpuProjector::new(device, queue).unwrap_or_else(|e| panic!("{e}"))
}

fn random_map(width: usize, height: usize, seed: u64) -> Probe {
    let mut next = noise::noise(seed);
    let pixels = (0..width * height).map(|_| [next() * 2.0, next(), next() * 0.5]).collect();
    Probe::from_pixels("random", Layout::Equirect, width, height, pixels).expect("valid map")
}

/// A dark map with one texel 10⁴ times brighter: every band carries it.
fn hot_texel(width: usize, height: usize) -> Probe {
    let mut pixels = vec![[0.01f32; 3]; width * height];
    pixels[(height / 3) * width + width / 5] = [1e4, 5e3, 2e3];
    Probe::from_pixels("hot texel", Layout::Equirect, width, height, pixels).expect("valid map")
}

/// max over (k, channel) of |gpu − cpu| / (largest |cpu| of k's band, that channel).
fn worst_band_relative(gpu: &Coefficients, cpu: &Coefficients) -> f64 {
    assert_eq!(gpu.len(), cpu.len());
    let order = (cpu.len() as f64).sqrt() as usize - 1;
    let mut scale = vec![[0.0f64; 3]; order + 1];
    for (k, c) in cpu.iter().enumerate() {
        let (l, _) = band_and_m(k);
        for ch in 0..3 {
            scale[l][ch] = scale[l][ch].max(c[ch].abs());
        }
    }
    let mut worst = 0.0f64;
    for (k, (g, c)) in gpu.iter().zip(cpu).enumerate() {
        let (l, _) = band_and_m(k);
        for ch in 0..3 {
            worst = worst.max((g[ch] - c[ch]).abs() / scale[l][ch].max(1e-300));
        }
    }
    worst
}

#[test]
fn gpu_projection_matches_the_cpu_on_a_random_map() {
    let mut gpu = projector();
    let probe = random_map(256, 128, 7);
    let cpu = shlab_core::project::project_generic(&probe, ORDER);
    let got = gpu.project(&probe, ORDER).expect("GPU projection");
    let worst = worst_band_relative(&got, &cpu);
    eprintln!("random 256×128, order {ORDER}: worst relative {worst:.2e}");
    assert!(worst < PROJECTION_RELATIVE, "GPU vs CPU {worst:e} ≥ {PROJECTION_RELATIVE:e}");
}

#[test]
fn gpu_projection_matches_the_cpu_on_a_hot_texel() {
    let mut gpu = projector();
    let probe = hot_texel(128, 64);
    let cpu = shlab_core::project::project_generic(&probe, ORDER);
    let got = gpu.project(&probe, ORDER).expect("GPU projection");
    let worst = worst_band_relative(&got, &cpu);
    eprintln!("hot texel 128×64, order {ORDER}: worst relative {worst:.2e}");
    assert!(worst < PROJECTION_RELATIVE, "GPU vs CPU {worst:e} ≥ {PROJECTION_RELATIVE:e}");
}

#[test]
fn gpu_projection_pins_the_conventions_on_a_known_answer() {
    // A unit white sphere: L_00 = √(4π), every other coefficient is the
    // quadrature residue the CPU has too; and a map lit only where x > 0
    // has L_11 > 0 = L_1,-1 by symmetry (Y_1,1 ∝ x, no Condon–Shortley sign).
    let mut gpu = projector();
    let white = Probe::from_pixels("white", Layout::Equirect, 64, 32, vec![[1.0; 3]; 64 * 32]).expect("map");
    let got = gpu.project(&white, 2).expect("GPU projection");
    let l00 = (4.0 * std::f64::consts::PI).sqrt();
    assert!((got[0][0] - l00).abs() < PROJECTION_RELATIVE * l00, "L00 = {} ≠ √(4π)", got[0][0]);
    let (w, h) = (64, 32);
    let pixels = (0..w * h)
        .map(|i| {
            let d = shlab_core::sh::grid_direction(i / w, i % w, w, h);
            if d[0] > 0.0 { [1.0; 3] } else { [0.0; 3] }
        })
        .collect();
    let half = Probe::from_pixels("x>0", Layout::Equirect, w, h, pixels).expect("map");
    let got = gpu.project(&half, 1).expect("GPU projection");
    assert!(got[3][0] > 0.5, "L_11 = {} should be positive (Y_11 ∝ +x)", got[3][0]);
    assert!(got[1][0].abs() < PROJECTION_RELATIVE, "L_1,-1 = {} should vanish", got[1][0]);
}

#[test]
fn gpu_projection_gives_the_same_bits_twice() {
    let mut gpu = projector();
    let probe = random_map(256, 128, 11);
    let first = gpu.project(&probe, ORDER).expect("first run");
    let second = gpu.project(&probe, ORDER).expect("second run");
    let bits = |c: &Coefficients| c.iter().flat_map(|v| v.map(f64::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&first), bits(&second), "two runs differ");
}

#[test]
fn gpu_projection_of_other_layouts_matches_the_cpu() {
    // The texel records carry each layout's own centres and solid angles.
    let mut gpu = projector();
    let equirect = random_map(128, 64, 3);
    for layout in [Layout::Angular, Layout::HCross] {
        let probe = equirect.resample(layout, 48);
        let cpu = shlab_core::project::project_generic(&probe, 8);
        let got = gpu.project(&probe, 8).expect("GPU projection");
        let worst = worst_band_relative(&got, &cpu);
        eprintln!("{layout:?}: worst relative {worst:.2e}");
        assert!(worst < PROJECTION_RELATIVE, "{layout:?}: GPU vs CPU {worst:e}");
    }
}

/// GPU exact irradiance (f32 arithmetic over f64 prefix sums split in two
/// f32 halves) against the f64 brute force, relative to each normal's E:
/// f32 rounding of H row terms and of the arc ends.
const EXACT_RELATIVE: f64 = 1e-4;

fn exact_on_gpu(probe: &Probe) -> GpuExactIrradiance {
    let (device, queue, _) = compute_device().unwrap_or_else(|e| panic!("{e}"));
    GpuExactIrradiance::new(device, queue, probe).unwrap_or_else(|e| panic!("{e}"))
}

/// Normals of a 24×12 grid plus the poles, the axes and the sun's terminator.
fn test_normals(extra: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let mut normals: Vec<[f64; 3]> =
        (0..12).flat_map(|i| (0..24).map(move |j| shlab_core::sh::grid_direction(i, j, 24, 12))).collect();
    normals.extend([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    normals.extend_from_slice(extra);
    normals
}

fn worst_relative(gpu: &[[f64; 3]], cpu: &[[f64; 3]]) -> f64 {
    gpu.iter()
        .zip(cpu)
        .flat_map(|(g, c)| (0..3).map(move |ch| (g[ch] - c[ch]).abs() / c[ch].abs().max(1e-300)))
        .fold(0.0, f64::max)
}

#[test]
fn gpu_exact_irradiance_matches_the_brute_force_on_a_random_map() {
    let probe = random_map(256, 128, 5);
    let normals = test_normals(&[]);
    let cpu = shlab_core::reference::brute_force_at(&probe, &normals);
    let gpu = exact_on_gpu(&probe).irradiance_at(&normals).expect("GPU exact irradiance");
    let worst = worst_relative(&gpu, &cpu);
    eprintln!("random 256×128, {} normals: worst relative {worst:.2e}", normals.len());
    assert!(worst < EXACT_RELATIVE, "GPU vs brute force {worst:e} ≥ {EXACT_RELATIVE:e}");
}

#[test]
fn gpu_exact_irradiance_matches_the_brute_force_next_to_a_bright_sun() {
    // A 0.5° sun at 10⁵ over a unit sky, centred on a texel centre so that
    // it lights at least that texel of the 256×128 map, and normals whose
    // horizon runs through the sun: the f32 prefix alone would lose the sky.
    let (theta, phi) = (shlab_core::sh::grid_theta(45, 128), shlab_core::sh::grid_phi(93, 256));
    let s = shlab_core::sh::direction(theta, phi);
    let probe = Probe::sun("sun", 256, s, 0.25f64.to_radians(), 1e5, 1.0);
    assert_eq!(probe.layout(), Layout::Equirect);
    assert!(probe.pixels.iter().any(|p| p[0] > 1.0), "the sun lights a texel");
    // Perpendicular to the sun (terminator through it) and tilted ±0.2°.
    let mut extra = Vec::new();
    for tilt in [-0.2f64, 0.0, 0.2] {
        let t = tilt.to_radians();
        extra.push(shlab_core::sh::direction(theta + std::f64::consts::FRAC_PI_2 + t, phi));
        extra.push(shlab_core::sh::direction(theta - std::f64::consts::FRAC_PI_2 - t, phi));
    }
    extra.push(s);
    let normals = test_normals(&extra);
    let cpu = shlab_core::reference::brute_force_at(&probe, &normals);
    let gpu = exact_on_gpu(&probe).irradiance_at(&normals).expect("GPU exact irradiance");
    let worst = worst_relative(&gpu, &cpu);
    eprintln!("sun 256×128, {} normals: worst relative {worst:.2e}", normals.len());
    assert!(worst < EXACT_RELATIVE, "GPU vs brute force {worst:e} ≥ {EXACT_RELATIVE:e}");
    // The sun's own normal sees it: E there is far above the sky's π.
    let at_sun = gpu[normals.len() - 1][0];
    assert!(at_sun > 10.0 * std::f64::consts::PI, "E toward the sun = {at_sun}");
}

#[test]
fn gpu_exact_irradiance_of_a_white_sphere_is_pi() {
    // The white furnace: E = π for every normal (the solid angles sum to 4π).
    let white = Probe::from_pixels("white", Layout::Equirect, 64, 32, vec![[1.0; 3]; 64 * 32]).expect("map");
    let normals = test_normals(&[]);
    let gpu = exact_on_gpu(&white).irradiance_at(&normals).expect("GPU exact irradiance");
    let cpu = shlab_core::reference::brute_force_at(&white, &normals);
    for (g, c) in gpu.iter().zip(&cpu) {
        assert!((g[0] - std::f64::consts::PI).abs() < 1e-2, "E = {} far from π", g[0]);
        assert!((g[0] - c[0]).abs() < EXACT_RELATIVE * c[0], "GPU {} vs brute force {}", g[0], c[0]);
    }
}

#[test]
fn gpu_exact_irradiance_refuses_other_layouts_with_a_message() {
    let angular = random_map(64, 32, 1).resample(Layout::Angular, 32);
    let (device, queue, _) = compute_device().unwrap_or_else(|e| panic!("{e}"));
    let e = GpuExactIrradiance::new(device, queue, &angular).expect_err("angular is not equirect");
    assert!(e.to_string().contains("equirect"), "{e}");
}

#[test]
fn error_view_reads_the_exact_irradiance_of_each_pixel() {
    // The app's hook: with the error view on, a renderer on a compute
    // device draws each pixel's normal (probe turned), computes E there and
    // the scene pass reads it. Held against the brute force at the normals
    // the pass drew, and the turned probe must move E.
    use shlab_core::model::ProbeState;
    use shlab_core::scene::{Effects, Scene};
    use shlab_render::upload::prepare;
    let (device, queue, _) = compute_device().unwrap_or_else(|e| panic!("{e}"));
    let mut renderer = shlab_render::Renderer::new(device, queue);
    // lavapipe is a CPU adapter: the app would keep the map there.
    renderer.set_exact_per_pixel(Some(true));
    let probe = random_map(128, 64, 9);
    let mut state = ProbeState::new(probe.clone());
    let mut scene = Scene { effects: Effects::ERROR_VIEW, order: 4, ..Default::default() };
    prepare(&mut renderer, &scene, &mut state, &|_| {});
    let image = renderer.render_to_rgba8(&scene, 48, 48).expect("renders");
    assert_eq!(image.len(), 48 * 48 * 4);
    assert!(renderer.exact_path().starts_with("exact E per pixel"), "{}", renderer.exact_path());
    let read = renderer.read_exact_pixels().expect("readback").expect("the per-pixel pass ran");
    let covered: Vec<usize> = (0..read.normals.len()).filter(|&i| read.normals[i][3] == 1.0).collect();
    assert!(covered.len() > 48 * 48 / 4, "the sphere covers {} pixels", covered.len());
    let normals: Vec<[f64; 3]> = covered
        .iter()
        .step_by(7)
        .map(|&i| {
            let n = read.normals[i];
            let len = ((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) as f64).sqrt();
            [n[0] as f64 / len, n[1] as f64 / len, n[2] as f64 / len]
        })
        .collect();
    let gpu: Vec<[f64; 3]> = covered
        .iter()
        .step_by(7)
        .map(|&i| {
            let e = read.irradiance[i];
            [e[0] as f64, e[1] as f64, e[2] as f64]
        })
        .collect();
    let cpu = shlab_core::reference::brute_force_at(&probe, &normals);
    let worst = worst_relative(&gpu, &cpu);
    eprintln!("{} pixels checked: worst relative {worst:.2e}", normals.len());
    assert!(worst < EXACT_RELATIVE, "per-pixel E vs brute force {worst:e}");
    // Turning the probe turns the normals the pass evaluates E at.
    let before = read.irradiance.clone();
    scene.probe_rotation.yaw = 1.0;
    renderer.render_to_rgba8(&scene, 48, 48).expect("renders");
    let after = renderer.read_exact_pixels().expect("readback").expect("ran").irradiance;
    assert_ne!(before, after, "E per pixel did not follow the probe rotation");
}

/// Mean |per-pixel − map| error-view colour, in 8-bit steps per channel:
/// the 128×64 map's bilinear lookup is off by about 0.1% of E, a small
/// shift of colour on a ±25% scale, so the pictures agree but for that.
const PICTURE_MEAN_STEPS: f64 = 4.0;

#[test]
fn error_view_per_pixel_looks_like_the_map_but_is_not_it() {
    use shlab_core::model::ProbeState;
    use shlab_core::probe::LayoutChoice;
    use shlab_core::scene::{Effects, Scene};
    use shlab_render::upload::prepare;
    let bytes = std::fs::read(format!("{}/assets/probes/sunrise.exr", repo!())).expect("probe");
    let probe = Probe::decode("sunrise.exr", &bytes, LayoutChoice::Auto).expect("decodes");
    let size = 160;
    let scene = Scene { effects: Effects::ERROR_VIEW, order: 2, error_range: 0.25, ..Default::default() };
    let mut state = ProbeState::new(probe);
    // The map path: the headless device has no compute (WebGL2 limits).
    let (device, queue, _) = shlab_render::headless_device().unwrap_or_else(|e| panic!("{e}"));
    let mut map_renderer = shlab_render::Renderer::new(device, queue);
    prepare(&mut map_renderer, &scene, &mut state, &|_| {});
    let map = map_renderer.render_to_rgba8(&scene, size, size).expect("renders");
    assert!(!map_renderer.exact_path().starts_with("exact E per pixel"), "{}", map_renderer.exact_path());
    let (device, queue, _) = compute_device().unwrap_or_else(|e| panic!("{e}"));
    let mut pixel_renderer = shlab_render::Renderer::new(device, queue);
    pixel_renderer.set_exact_per_pixel(Some(true));
    prepare(&mut pixel_renderer, &scene, &mut state, &|_| {});
    let per_pixel = pixel_renderer.render_to_rgba8(&scene, size, size).expect("renders");
    assert!(pixel_renderer.exact_path().starts_with("exact E per pixel"), "{}", pixel_renderer.exact_path());
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("gpu-compute");
    std::fs::create_dir_all(&out).expect("tmp dir");
    for (name, rgba) in [("error-map", &map), ("error-per-pixel", &per_pixel)] {
        image::save_buffer(out.join(format!("{name}.png")), rgba, size, size, image::ExtendedColorType::Rgba8)
            .expect("write");
    }
    let mean = map.iter().zip(&per_pixel).map(|(a, b)| a.abs_diff(*b) as f64).sum::<f64>() / map.len() as f64;
    eprintln!("mean |per pixel − map| = {mean:.3} steps; pictures in {}", out.display());
    assert!(mean > 0.0, "the per-pixel picture is the map's");
    assert!(mean < PICTURE_MEAN_STEPS, "per pixel and map differ by {mean} steps on average");
}
