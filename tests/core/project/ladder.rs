//! The analytic ladder: white furnace, a single direction, a hemisphere,
//! both projection paths, brute force vs SH, suns and windows, f32 sums.

use shlab_core::probe::{Geometry, Layout, Probe};
use shlab_core::project;
use shlab_core::reference::{self, IrradianceMap};
use shlab_core::sh::{self, ShBasis, Window};
use std::f64::consts::PI;

/// Exact solid angles summed over ~10⁵ texels in f64.
const FURNACE_TOLERANCE: f64 = 1e-12;
/// A single texel is one term of the sum: only rounding.
const SINGLE_TEXEL_TOLERANCE: f64 = 1e-12;
/// Generic and separable paths: the same sum in a different order (f64).
const PATHS_AGREE_RELATIVE: f64 = 1e-9;
/// Brute force over a 512×256 map: the hemisphere edge falls between rows,
/// and texel directions are point samples: ~1e-5 relative.
const BRUTE_FORCE_HEMISPHERE_TOLERANCE: f64 = 1e-4;
/// Brute force (512×256 map) vs SH at order 12 for a smooth environment:
/// the SH tail beyond band 12 is below 1e-5 there, the quadrature ~1e-5.
const BRUTE_VS_SH_TOLERANCE: f64 = 2e-4;
/// f32 per-texel work with compensated sums vs f64, relative to |L00|.
const F32_VS_F64_TOLERANCE: f64 = 1e-6;

fn constant_probe(layout: Layout, n: usize, value: f32) -> Probe {
    let (w, h) = layout.image_size(n);
    Probe::from_pixels("constant", layout, w, h, vec![[value; 3]; w * h]).expect("valid")
}

fn probe_from_fn(w: usize, h: usize, f: impl Fn([f64; 3]) -> [f32; 3]) -> Probe {
    let g = Geometry::new(Layout::Equirect, w, h);
    let mut pixels = Vec::with_capacity(w * h);
    for r in 0..h {
        for c in 0..w {
            pixels.push(f(g.texel_direction(r, c).expect("equirect covers the sphere")));
        }
    }
    Probe::from_pixels("analytic", Layout::Equirect, w, h, pixels).expect("valid")
}

/// Largest |L_lm| (l ≥ 1, up to band 8) of a unit environment at
/// resolution n = 128, per layout. Texels are point-sampled at their centres
/// (the convention the CLI reports in), so bands l > 0 keep a quadrature
/// residue of order (l·π/n)²: zonal terms only in equirect (φ sums cancel
/// exactly), all terms in the others. The mirror ball's rim squeezes a
/// hemisphere into a few texels and converges slowest.
const FURNACE_RESIDUE: [(Layout, f64); 5] = [
    (Layout::Equirect, 4e-4),
    (Layout::Angular, 6e-4),
    (Layout::MirrorBall, 1.2e-2),
    (Layout::HCross, 1.2e-4),
    (Layout::VCross, 1.2e-4),
];

fn furnace_residue(layout: Layout, n: usize) -> (f64, f64) {
    let c = project::project(&constant_probe(layout, n, 1.0), 8);
    let worst = c.iter().skip(1).fold(0.0f64, |m, v| m.max(v[0].abs()));
    let non_zonal =
        c.iter().enumerate().filter(|(k, _)| sh::band_and_m(*k).1 != 0).fold(0.0f64, |m, (_, v)| m.max(v[0].abs()));
    (worst, non_zonal)
}

#[test]
fn white_furnace_in_every_layout() {
    for (layout, residue) in FURNACE_RESIDUE {
        let p = constant_probe(layout, 128, 1.0);
        let c = project::project(&p, 8);
        // Σ dω = 4π exactly, so L00 is exact in every layout.
        assert!((c[0][0] - (4.0 * PI).sqrt()).abs() < FURNACE_TOLERANCE, "{layout:?}: L00 = {}", c[0][0]);
        let (worst, non_zonal) = furnace_residue(layout, 128);
        assert!(worst < residue, "{layout:?}: residue {worst:e}");
        if layout == Layout::Equirect {
            assert!(non_zonal < FURNACE_TOLERANCE, "equirect m ≠ 0 terms cancel exactly: {non_zonal:e}");
        }
        // Irradiance is π everywhere, up to Â_l times that residue.
        let e = sh::irradiance_coefficients(&c, 8, &Window::None);
        let sh_map = reference::sh_irradiance(&e, 16, 8);
        assert!(sh_map.values.iter().all(|v| (v[0] - PI).abs() < 10.0 * residue), "{layout:?}: SH irradiance");
    }
    let exact = reference::exact_irradiance(&constant_probe(Layout::Equirect, 256, 1.0), 16, 8, &|_| {});
    for v in &exact.values {
        assert!((v[0] - PI).abs() < BRUTE_FORCE_HEMISPHERE_TOLERANCE * PI, "brute-force furnace: {}", v[0]);
    }
}

#[test]
fn furnace_residue_is_second_order_in_the_texel_size() {
    // Doubling the resolution divides the residue by ~4: it is quadrature
    // error, not a bias in the basis or the weights.
    for layout in [Layout::Equirect, Layout::Angular, Layout::HCross, Layout::VCross] {
        let (coarse, _) = furnace_residue(layout, 64);
        let (fine, _) = furnace_residue(layout, 128);
        let ratio = coarse / fine;
        assert!((3.5..4.5).contains(&ratio), "{layout:?}: residue {coarse:e} → {fine:e}, ratio {ratio}");
    }
}

#[test]
fn one_bright_texel_projects_to_the_basis_at_its_direction() {
    for layout in Layout::ALL {
        let (w, h) = layout.image_size(16);
        let g = Geometry::new(layout, w, h);
        // A texel somewhere off-axis that is inside the domain.
        let (r, c) = (0..h)
            .flat_map(|r| (0..w).map(move |c| (r, c)))
            .filter(|&(r, c)| g.texel_solid_angle(r, c) > 0.0)
            .nth(37)
            .expect("texel");
        let d = g.texel_direction(r, c).expect("direction");
        let power = 5.0;
        let mut pixels = vec![[0.0f32; 3]; w * h];
        let radiance = power / g.texel_solid_angle(r, c);
        pixels[r * w + c] = [radiance as f32; 3];
        let p = Probe::from_pixels("spot", layout, w, h, pixels).expect("valid");
        let coeffs = project::project(&p, 10);
        let y = ShBasis::<f64>::new(10).eval_vec(d);
        // The f32 pixel rounds radiance·dω by up to 6e-8 relative.
        let scale = (radiance as f32) as f64 * g.texel_solid_angle(r, c);
        for (k, v) in coeffs.iter().enumerate() {
            assert!(
                (v[0] - y[k] * scale).abs() < SINGLE_TEXEL_TOLERANCE * 10.0,
                "{layout:?} k={k}: {} vs {}",
                v[0],
                y[k] * scale
            );
        }
        assert!((scale - power).abs() < 1e-6 * power);
    }
}

#[test]
fn hemisphere_light_gives_pi_at_the_zenith() {
    let p = probe_from_fn(512, 256, |d| if d[2] > 0.0 { [1.0; 3] } else { [0.0; 3] });
    let exact = reference::exact_irradiance(&p, 8, 4, &|_| {});
    // Rows of the normal grid closest to +z: E → π·(1+cos θ)/2 ≈ π near the top.
    let n = exact.normal(0, 0);
    let want = PI * (1.0 + n[2]) / 2.0;
    assert!(
        (exact.values[0][0] - want).abs() < BRUTE_FORCE_HEMISPHERE_TOLERANCE * PI,
        "E = {}, want {want}",
        exact.values[0][0]
    );
    // And exactly at +z by SH of high order (E_L converges fast: Â_l ~ l^-2.5).
    let c = project::project(&p, 32);
    let e = sh::irradiance_coefficients(&c, 32, &Window::None);
    let zenith = sh::evaluate(&e, [0.0, 0.0, 1.0])[0];
    assert!((zenith - PI).abs() < 1e-3, "SH E(+z) = {zenith}");
    // The bottom gets nothing.
    let nadir = sh::evaluate(&e, [0.0, 0.0, -1.0])[0];
    assert!(nadir.abs() < 1e-3, "SH E(−z) = {nadir}");
}

fn pseudo_random_probe(w: usize, h: usize, seed: u64) -> Probe {
    let mut state = seed;
    let mut next = move || {
        // xorshift64*: reproducible, no dependency.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
    };
    let pixels = (0..w * h).map(|_| [next() * 3.0, next(), next() * next() * 100.0]).collect();
    Probe::from_pixels("random", Layout::Equirect, w, h, pixels).expect("valid")
}

#[test]
fn separable_and_generic_paths_agree() {
    for (w, h, seed) in [(64, 32, 1), (256, 128, 2), (2, 1, 3), (130, 65, 4)] {
        let p = pseudo_random_probe(w, h, seed);
        for order in [0, 1, 2, 5, 16, 32] {
            let a = project::project_generic(&p, order);
            let b = project::project_separable(&p, order);
            let scale = a.iter().flat_map(|c| c.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
            for (k, (x, y)) in a.iter().zip(&b).enumerate() {
                for ch in 0..3 {
                    assert!(
                        (x[ch] - y[ch]).abs() <= PATHS_AGREE_RELATIVE * scale,
                        "{w}×{h} order {order} k={k}: {} vs {}",
                        x[ch],
                        y[ch]
                    );
                }
            }
        }
    }
}

/// A smooth, not band-limited environment: a soft lobe plus a gradient.
fn smooth(d: [f64; 3]) -> [f32; 3] {
    let lobe = (4.0 * (0.3 * d[0] + 0.5 * d[1] + 0.812 * d[2] - 1.0)).exp();
    [(2.0 * lobe + 0.2) as f32, (lobe + 0.1 * (1.0 + d[0])) as f32, (0.5 + 0.4 * d[2]) as f32]
}

#[test]
fn brute_force_matches_sh_at_high_order_on_a_smooth_map() {
    let p = probe_from_fn(512, 256, smooth);
    let exact = reference::exact_irradiance(&p, 32, 16, &|_| {});
    let c = project::project(&p, 12);
    let (_, m) = reference::sh_error(&c, 12, &Window::None, &exact);
    for ch in 0..4 {
        assert!(m.nrms[ch] < BRUTE_VS_SH_TOLERANCE, "channel {ch}: nrms {:e}", m.nrms[ch]);
        assert!(m.max_rel[ch] < 5.0 * BRUTE_VS_SH_TOLERANCE, "channel {ch}: max rel {:e}", m.max_rel[ch]);
    }
    // Error falls with order (the lecture's ladder: 0 → 1 → 2).
    let nrms: Vec<f64> =
        (0..=4).map(|o| reference::sh_error(&project::project(&p, o), o, &Window::None, &exact).1.nrms[3]).collect();
    assert!(nrms[0] > nrms[1] && nrms[1] > nrms[2] && nrms[2] > nrms[4], "{nrms:?}");
}

#[test]
fn progress_reaches_one() {
    let p = constant_probe(Layout::Equirect, 16, 1.0);
    let last = std::sync::Mutex::new(0.0f64);
    let calls = std::sync::atomic::AtomicUsize::new(0);
    reference::exact_irradiance(&p, 8, 6, &|f| {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut l = last.lock().expect("lock");
        *l = l.max(f);
    });
    // Per row of normals ring by ring, per texel row on the whole grid.
    assert!(calls.into_inner() > 0, "progress is reported");
    assert_eq!(*last.lock().expect("lock"), 1.0);
}

fn sun_on_black(w: usize, h: usize) -> Probe {
    // A sun of radiance 1e5 covering ~0.5° near (θ, φ) = (0.6, 2.0).
    let sun = sh::direction(0.6, 2.0);
    probe_from_fn(w, h, |d| {
        let c = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
        if c > (0.6f64.to_radians()).cos() { [1e5; 3] } else { [0.0; 3] }
    })
}

#[test]
fn a_sun_rings_negative_at_order_2_and_the_auto_window_fixes_it() {
    let p = sun_on_black(1024, 512);
    let c = project::project(&p, 8);
    let peak = sh::min_irradiance(&c, 2, &Window::None);
    let e0 = sh::clamped_cosine(0) * c[0][0] / (4.0 * PI).sqrt(); // mean irradiance
    assert!(peak[0] < -0.03 * e0, "order-2 ringing of a sun: min E = {} (mean {e0})", peak[0]);
    for order in [2, 3, 4, 8] {
        let w = sh::auto_window(&c, order);
        assert!(matches!(w, Window::Gauss(_)), "order {order}: {w:?}");
        // Proved, not sampled: the certified lower bound itself is ≥ 0.
        let m = sh::min_irradiance_certified(&c, order, &w);
        assert!(m.lower_bound.iter().all(|&v| v >= 0.0), "order {order} {w:?}: min {:?}", m.value);
    }
    // A probe that does not ring keeps the plain series.
    let smooth_c = project::project(&probe_from_fn(128, 64, smooth), 4);
    assert_eq!(sh::auto_window(&smooth_c, 2), Window::None);
}

#[test]
fn error_metrics_measure_what_they_say() {
    let exact = IrradianceMap { width: 4, height: 2, values: vec![[1.0, 2.0, 4.0]; 8] };
    let approx = IrradianceMap { width: 4, height: 2, values: vec![[1.1, 1.8, 4.0]; 8] };
    let m = reference::error_metrics(&approx, &exact);
    assert!((m.nrms[0] - 0.1).abs() < 1e-12 && (m.nrms[1] - 0.1).abs() < 1e-12 && m.nrms[2] == 0.0);
    assert!((m.max_rel[0] - 0.1).abs() < 1e-12);
    assert_eq!(m.min_irradiance[1], 1.8);
    // The mean channel: (1.1+1.8+4)/3 vs 7/3.
    assert!((m.nrms[3] - (0.1 / 7.0)).abs() < 1e-12, "{}", m.nrms[3]);
}

#[test]
#[ignore = "heavy: an 8192×4096 probe, about 15 s"]
fn f32_accumulation_over_8192x4096_stays_within_1e6_of_f64() {
    let p = probe_from_fn(8192, 4096, smooth);
    let order = 2;
    let f64_sum = project::project_separable(&p, order);
    let f32_sum = project::project_generic_f32(&p, order);
    let scale = f64_sum[0][0].abs();
    for (k, (a, b)) in f64_sum.iter().zip(&f32_sum).enumerate() {
        for ch in 0..3 {
            let err = (a[ch] - b[ch]).abs() / scale;
            assert!(err < F32_VS_F64_TOLERANCE, "k={k} ch={ch}: f64 {} f32 {} ({err:e})", a[ch], b[ch]);
        }
    }
}

#[test]
fn the_stepwise_brute_force_equals_the_parallel_one() {
    let p = probe_from_fn(128, 64, smooth);
    let all = reference::exact_irradiance(&p, 16, 8, &|_| {});
    let mut job = reference::ExactIrradianceJob::new(&p, 16, 8);
    let mut steps = 0;
    while !job.step(3) {
        steps += 1;
        assert!(job.progress() < 1.0);
    }
    assert_eq!(steps, 2, "8 rows in steps of 3");
    // The stepped job sums ring by ring, the parallel map over the whole
    // grid: the same terms in another order, so equal to round-off.
    const RINGS_VS_GRID_RELATIVE: f64 = 1e-11;
    for (a, b) in job.finish().values.iter().zip(&all.values) {
        for ch in 0..3 {
            let rel = (a[ch] - b[ch]).abs() / b[ch].abs().max(f64::MIN_POSITIVE);
            assert!(rel < RINGS_VS_GRID_RELATIVE, "{a:?} vs {b:?}: {rel:e}");
        }
    }
}
