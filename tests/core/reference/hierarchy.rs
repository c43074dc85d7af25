//! The exact irradiance by the tile hierarchy against the plain brute force
//! (f64, every texel for every normal): random maps, a 0.5° sun at 10⁵, a
//! single hot texel, every layout, and the stepping job.

use crate::noise;
use noise::noise;

use shlab_core::probe::{Layout, Probe};
use shlab_core::reference::{self, IrradianceHierarchy, IrradianceMap, TileHierarchy};

/// The hierarchy regroups the brute force's f64 sum (tile moments instead
/// of texel terms): only round-off separates them, ~1e-15 relative.
const HIERARCHY_VS_BRUTE_RELATIVE: f64 = 1e-9;
/// Normals whose irradiance is below this fraction of the map's brightest
/// are measured against that floor: a tile moment's round-off is
/// ε·Σ L Δω of the tile, which a normal that barely sees the tile (n·ω ≈ 0)
/// cannot resolve relative to its own tiny E.
const RELATIVE_FLOOR: f64 = 1e-6;

/// Largest relative difference between two maps (see [`RELATIVE_FLOOR`]).
fn max_relative_difference(a: &IrradianceMap, b: &IrradianceMap) -> f64 {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let peak = b.values.iter().flat_map(|v| v.iter().copied()).fold(0.0f64, f64::max);
    let floor = RELATIVE_FLOOR * peak;
    let mut worst = 0.0f64;
    for (x, y) in a.values.iter().zip(&b.values) {
        for ch in 0..3 {
            let denom = y[ch].max(floor);
            if denom > 0.0 {
                worst = worst.max((x[ch] - y[ch]).abs() / denom);
            } else {
                assert_eq!(x[ch], 0.0, "a black probe gives exactly 0");
            }
        }
    }
    worst
}

fn assert_matches_brute_force(probe: &Probe, width: usize, height: usize, what: &str) {
    let brute = reference::brute_force_irradiance(probe, width, height, &|_| {});
    let fast = reference::exact_irradiance(probe, width, height, &|_| {});
    let diff = max_relative_difference(&fast, &brute);
    assert!(diff < HIERARCHY_VS_BRUTE_RELATIVE, "{what}: max relative difference {diff:e}");
    assert!(brute.values.iter().any(|v| v[0] > 0.0), "{what}: the probe lights something");
}

fn random_probe(layout: Layout, n: usize, seed: u64) -> Probe {
    let (w, h) = layout.image_size(n);
    let mut rand = noise(seed);
    // Heavy-tailed values with some black texels: HDR-like, not smooth.
    let pixels = (0..w * h)
        .map(|_| {
            let u = rand();
            let scale = if u < 0.1 {
                0.0
            } else if u > 0.995 {
                1000.0
            } else {
                1.0
            };
            [rand() * scale, rand() * scale, rand() * scale]
        })
        .collect();
    Probe::from_pixels("random", layout, w, h, pixels).expect("valid probe")
}

#[test]
fn random_maps_in_every_layout_match_the_brute_force() {
    for (i, layout) in
        [Layout::Equirect, Layout::Angular, Layout::MirrorBall, Layout::HCross, Layout::VCross].into_iter().enumerate()
    {
        let probe = random_probe(layout, 96, 7 + i as u64);
        assert_matches_brute_force(&probe, 48, 24, &format!("random {layout:?}"));
    }
}

#[test]
fn odd_sizes_and_non_square_tiles_match_the_brute_force() {
    // 2×1, 3×? and sizes that split unevenly exercise the tile boundaries.
    for (w, h) in [(2, 1), (6, 3), (38, 19), (202, 101)] {
        let mut rand = noise(w as u64);
        let pixels = (0..w * h).map(|_| [rand(), rand(), rand()]).collect();
        let probe = Probe::from_pixels("odd", Layout::Equirect, w, h, pixels).expect("valid probe");
        assert_matches_brute_force(&probe, 17, 9, &format!("{w}×{h}"));
    }
}

#[test]
#[ignore = "heavy: a brute force next to a half-degree sun, about 8 s"]
fn a_half_degree_sun_at_1e5_matches_the_brute_force() {
    let sun = [0.3, -0.5, 0.6];
    let probe = Probe::sun("sun", 1024, sun, 0.5f64.to_radians(), 1e5, 1.0);
    let sun_texels = probe.pixels.iter().filter(|p| p[0] > 1.0).count();
    assert!(sun_texels >= 3, "the sun covers {sun_texels} texels");
    assert_matches_brute_force(&probe, 64, 32, "0.5° sun at 1e5");
}

#[test]
fn a_single_hot_texel_gives_its_cosine_lobe() {
    let (w, h) = (64, 32);
    let (row, col) = (9, 41);
    let mut pixels = vec![[0.0f32; 3]; w * h];
    pixels[row * w + col] = [5.0, 2.0, 1.0];
    let probe = Probe::from_pixels("hot texel", Layout::Equirect, w, h, pixels).expect("valid probe");
    assert_matches_brute_force(&probe, 40, 20, "single hot texel");
    // And E(n) = L Δω max(0, n·ω) exactly in closed form.
    let g = probe.geometry;
    let d = g.texel_direction(row, col).expect("equirect");
    let power = 5.0 * g.texel_solid_angle(row, col);
    let hierarchy = IrradianceHierarchy::new(&probe);
    assert_eq!(hierarchy.texel_count(), 1, "black texels are left out");
    for n in [d, [0.0, 0.0, 1.0], [d[1], -d[0], 0.0], [-d[0], -d[1], -d[2]]] {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let n = n.map(|v| v / len);
        let expected = power * (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]).max(0.0);
        let got = hierarchy.irradiance(n)[0];
        assert!((got - expected).abs() <= HIERARCHY_VS_BRUTE_RELATIVE * power, "n {n:?}: {got} vs {expected}");
    }
}

#[test]
fn a_unit_white_environment_gives_pi_everywhere() {
    // Known answer: ∫ max(0, n·ω) dω = π for every n (texel point sampling
    // adds a residue of order (π/H)², 1e-4 at H = 256).
    const FURNACE_QUADRATURE: f64 = 2e-4;
    let probe = Probe::from_pixels("white", Layout::Equirect, 512, 256, vec![[1.0; 3]; 512 * 256]).expect("valid");
    let map = reference::exact_irradiance(&probe, 32, 16, &|_| {});
    for v in &map.values {
        assert!((v[0] - std::f64::consts::PI).abs() < FURNACE_QUADRATURE * std::f64::consts::PI, "E = {}", v[0]);
    }
}

#[test]
fn the_hierarchy_visits_far_fewer_texels_than_the_brute_force() {
    // O(√S) per normal, not O(S): on a 1024×512 probe the tile hierarchy
    // touches a few percent of the texels one by one (measured 5.4% for
    // n = +x, whose terminator runs through both poles and their thin
    // tiles; less elsewhere), the row arcs of an equirect probe a few
    // texels at each end of each row's arc (measured 0.3%), the brute
    // force 100%.
    const MAX_FRACTION_VISITED_TILES: f64 = 0.1;
    const MAX_FRACTION_VISITED_ROWS: f64 = 0.01;
    let probe = random_probe(Layout::Equirect, 512, 3);
    let tiles = TileHierarchy::new(&probe);
    let rows = IrradianceHierarchy::new(&probe);
    assert!(matches!(rows, IrradianceHierarchy::Rows(_)), "an equirect probe gets the row arcs");
    let s = tiles.texel_count() as f64;
    assert_eq!(rows.texel_count(), tiles.texel_count(), "the same texels");
    for n in [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.6, 0.0, 0.8], [0.0, -0.8, -0.6]] {
        let (_tiles, texels) = tiles.work(n);
        assert!(
            (texels as f64) < MAX_FRACTION_VISITED_TILES * s,
            "n {n:?}: tiles sum {texels} of {s} texels one by one"
        );
        let (visited, texels) = rows.work(n);
        assert!(visited <= probe.height(), "{visited} rows");
        assert!((texels as f64) < MAX_FRACTION_VISITED_ROWS * s, "n {n:?}: arcs sum {texels} of {s} texels one by one");
    }
}

/// Normals anywhere, not only at grid centres: ±z (no azimuth), normals
/// whose terminator passes through a hot texel or grazes a row (the arc's
/// ends where acos is ill-conditioned), and random ones; the row arcs
/// against the brute force at each.
#[test]
fn row_arcs_match_the_brute_force_at_any_normal() {
    let (w, h) = (96, 48);
    let mut rand = noise(21);
    let mut pixels: Vec<[f32; 3]> = (0..w * h).map(|_| [rand(), rand(), rand()]).collect();
    let (hot_row, hot_col) = (13, 70);
    pixels[hot_row * w + hot_col] = [1e5, 3e4, 1e4];
    let probe = Probe::from_pixels("arcs", Layout::Equirect, w, h, pixels).expect("valid probe");
    let arcs = IrradianceHierarchy::new(&probe);
    assert!(matches!(arcs, IrradianceHierarchy::Rows(_)));
    let hot = probe.geometry.texel_direction(hot_row, hot_col).expect("equirect");
    let unit = |v: [f64; 3]| {
        let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|x| x / len)
    };
    let mut normals = vec![[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]];
    // Perpendicular to the hot texel: it lies on the terminator.
    normals.push(unit([hot[1], -hot[0], 0.0]));
    normals.push(unit([-hot[2] * hot[0], -hot[2] * hot[1], hot[0] * hot[0] + hot[1] * hot[1]]));
    // Tangent to a row: n at θ_n = π/2 − θ_row grazes row `hot_row`.
    let theta = shlab_core::sh::grid_theta(hot_row, h);
    normals.push(shlab_core::sh::direction(std::f64::consts::FRAC_PI_2 - theta, 1.0));
    normals.push(shlab_core::sh::direction(std::f64::consts::FRAC_PI_2 + theta, 2.0));
    for _ in 0..40 {
        let (u, v) = (rand() as f64, rand() as f64);
        normals.push(shlab_core::sh::direction((1.0 - 2.0 * u).clamp(-1.0, 1.0).acos(), std::f64::consts::TAU * v));
    }
    let brute = reference::brute_force_at(&probe, &normals);
    let peak = brute.iter().flat_map(|v| v.iter().copied()).fold(0.0f64, f64::max);
    for (n, b) in normals.iter().zip(&brute) {
        let got = arcs.irradiance(*n);
        for ch in 0..3 {
            let denom = b[ch].max(RELATIVE_FLOOR * peak);
            let diff = (got[ch] - b[ch]).abs() / denom;
            assert!(diff < HIERARCHY_VS_BRUTE_RELATIVE, "n {n:?} ch {ch}: {} vs {} ({diff:e})", got[ch], b[ch]);
        }
    }
}

#[test]
fn the_stepping_job_equals_the_parallel_map() {
    let probe = random_probe(Layout::HCross, 64, 11);
    let all = reference::exact_irradiance(&probe, 16, 8, &|_| {});
    let mut job = reference::ExactIrradianceJob::new(&probe, 16, 8);
    let mut steps = 0;
    while !job.step(3) {
        steps += 1;
        assert!(job.progress() < 1.0);
    }
    assert_eq!(steps, 2, "8 rows in steps of 3");
    assert_eq!(job.finish().values, all.values, "same sums in the same order");
    let mut brute = reference::BruteForceJob::new(&probe, 16, 8);
    while !brute.step(5) {}
    let parallel = reference::brute_force_irradiance(&probe, 16, 8, &|_| {});
    assert_eq!(brute.finish().values, parallel.values);
}

#[test]
fn the_apps_exact_map_sums_the_full_probe_on_at_least_256_by_128_normals() {
    use shlab_core::model::state::{self, EXACT_GRID, SMALL_MAX_TEXELS};
    let probe = random_probe(Layout::Equirect, 512, 5);
    assert!(probe.width() * probe.height() > SMALL_MAX_TEXELS, "bigger than the figures' copy");
    let (w, h) = EXACT_GRID;
    assert!(w >= 256 && h >= 128, "{w}×{h} normals");
    let fractions = std::sync::Mutex::new(Vec::new());
    let result = state::compute_exact(&probe, &|f| fractions.lock().expect("lock").push(f));
    assert_eq!((result.map.width, result.map.height), EXACT_GRID);
    assert_eq!(result.texels, 1024 * 512, "every texel of the full probe, none downsampled");
    let fractions = fractions.into_inner().expect("lock");
    assert!(fractions.iter().all(|f| (0.0..=1.0).contains(f)), "progress within 0..1");
    assert_eq!(fractions.iter().copied().fold(0.0f64, f64::max), 1.0, "progress ends at 1");
    // The values are the full-resolution brute force's, at a spread of normals.
    let cells: Vec<usize> = (0..w * h).step_by(w * h / 61).collect();
    let normals: Vec<[f64; 3]> = cells.iter().map(|&k| reference::grid_normal(w, h, k / w, k % w)).collect();
    let brute = reference::brute_force_at(&probe, &normals);
    for (&k, b) in cells.iter().zip(&brute) {
        for ch in 0..3 {
            let got = result.map.values[k][ch];
            assert!((got - b[ch]).abs() <= HIERARCHY_VS_BRUTE_RELATIVE * b[ch], "cell {k} ch {ch}: {got} vs {}", b[ch]);
        }
    }
}

#[test]
fn the_model_exposes_the_exact_jobs_progress_until_the_map_arrives() {
    use shlab_core::model::{Model, Needs, ProbeState};
    let state = ProbeState::new(random_probe(Layout::Equirect, 128, 9));
    let effects = shlab_core::scene::Bindings::exact_effects();
    let mut model = Model::new(
        state,
        shlab_core::scene::Scene::default(),
        shlab_core::sh::WindowKind::None,
        std::sync::Arc::new(|| {}),
        effects,
    );
    assert_eq!(model.exact_progress(), None, "nothing asked for it yet");
    model.ensure(Needs { exact: true });
    let first = model.exact_progress().expect("computing: the overlay can say so");
    assert!((0.0..=1.0).contains(&first), "{first}");
    let start = std::time::Instant::now();
    while model.probe().exact.is_none() {
        assert!(start.elapsed().as_secs_f64() < EXACT_JOB_TIMEOUT_SECONDS, "the exact job did not finish");
        let p = model.exact_progress().expect("still computing");
        assert!((0.0..=1.0).contains(&p), "{p}");
        std::thread::sleep(std::time::Duration::from_millis(5));
        model.poll_jobs(0.0);
    }
    assert_eq!(model.exact_progress(), None, "the map is there");
    assert_eq!((model.probe().exact.as_ref().map(|m| (m.width, m.height))), Some(shlab_core::model::state::EXACT_GRID));
}

/// A 256×128 probe's exact map takes well under a second; a loaded shared
/// machine gets a wide margin.
const EXACT_JOB_TIMEOUT_SECONDS: f64 = 60.0;

#[test]
fn the_cost_figures_exponent_is_the_slope_of_a_power_law() {
    use shlab_core::model::measure::fitted_exponent;
    // Known answers: t = c·S^a gives a, whatever c; noise-free, so only
    // round-off of the logarithms separates them.
    const SLOPE_ROUND_OFF: f64 = 1e-12;
    for a in [0.5, 1.0, 1.25] {
        let points: Vec<(f64, f64)> =
            [512.0, 2048.0, 8192.0, 32768.0].iter().map(|&s: &f64| (s, 3e-7 * s.powf(a))).collect();
        let fitted = fitted_exponent(&points).expect("four points");
        assert!((fitted - a).abs() < SLOPE_ROUND_OFF, "{fitted} vs {a}");
    }
    assert_eq!(fitted_exponent(&[(512.0, 1.0)]), None, "one point has no slope");
    assert_eq!(fitted_exponent(&[(512.0, 1.0), (1024.0, 0.0)]), None, "a zero time has no logarithm");
}

/// The whole-grid row arcs (texel rows outside, each ring's arcs shifted by
/// t = W/width columns per normal column) against the brute force and the
/// ring-by-ring arcs, on a faint sky with hot texels at 1e5, for t = 1, 4
/// and 16; a grid whose width does not divide the probe's falls back.
#[test]
fn the_whole_grid_row_arcs_match_the_brute_force_and_the_ring_by_ring_arcs() {
    /// Both regroup the same f64 sum; the whole grid sums a ring's moments
    /// over the rows before the dot product with n, the ring path after:
    /// round-off apart, far below the brute-force tolerance.
    const GRID_VS_RINGS_RELATIVE: f64 = 1e-11;
    let (w, h) = (256, 128);
    let mut rand = noise(33);
    let mut pixels: Vec<[f32; 3]> = (0..w * h).map(|_| [1e-3 * rand(), 1e-3 * rand(), 1e-3 * rand()]).collect();
    for (row, col) in [(3, 200), (40, 17), (64, 128), (100, 255), (127, 0)] {
        pixels[row * w + col] = [1e5, 3e4, 1e4];
    }
    let probe = Probe::from_pixels("grid arcs", Layout::Equirect, w, h, pixels).expect("valid probe");
    let IrradianceHierarchy::Rows(arcs) = IrradianceHierarchy::new(&probe) else {
        panic!("an equirect probe gets the row arcs")
    };
    for (gw, gh) in [(256, 16), (64, 32), (16, 9)] {
        let fractions = std::sync::Mutex::new(Vec::new());
        let grid = arcs
            .irradiance_grid(gw, gh, &|f| fractions.lock().expect("lock").push(f))
            .expect("the grid's width divides the probe's");
        let fractions = fractions.into_inner().expect("lock");
        assert_eq!(fractions.iter().copied().fold(0.0f64, f64::max), 1.0, "progress ends at 1");
        let grid = IrradianceMap { width: gw, height: gh, values: grid };
        let rings: Vec<[f64; 3]> = (0..gh).flat_map(|r| arcs.irradiance_grid_row(gw, gh, r)).collect();
        let rings = IrradianceMap { width: gw, height: gh, values: rings };
        let brute = reference::brute_force_irradiance(&probe, gw, gh, &|_| {});
        let diff = max_relative_difference(&grid, &brute);
        assert!(diff < HIERARCHY_VS_BRUTE_RELATIVE, "{gw}×{gh}: {diff:e} from the brute force");
        let diff = max_relative_difference(&grid, &rings);
        assert!(diff < GRID_VS_RINGS_RELATIVE, "{gw}×{gh}: {diff:e} from the ring-by-ring arcs");
    }
    assert!(arcs.irradiance_grid(17, 9, &|_| {}).is_none(), "17 does not divide 256");
    assert!(arcs.irradiance_grid(512, 8, &|_| {}).is_none(), "a grid wider than the probe");
    // exact_irradiance falls back to the rings there and still matches.
    let fallback = reference::exact_irradiance(&probe, 17, 9, &|_| {});
    let brute = reference::brute_force_irradiance(&probe, 17, 9, &|_| {});
    assert!(max_relative_difference(&fallback, &brute) < HIERARCHY_VS_BRUTE_RELATIVE);
}
