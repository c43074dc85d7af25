//! The representations room: every row exact on a constant environment,
//! each closed form on a single directional light, the solvers' optimality.

use shlab_core::probe::{Layout, Probe};
use shlab_core::project::project;
use shlab_core::reference::{self, IrradianceMap};
use shlab_core::represent::{self, FitInput, GeomericsConstants, GeomericsFit, geomerics_irradiance, solve};
use shlab_core::sh::clamped_cosine;
use std::f64::consts::PI;

/// Probe and grid sizes: small, so the room's tests take well under a second.
const PROBE_WIDTH: usize = 128;
const GRID_WIDTH: usize = 64;
/// The projection order the fits read (the app projects at 16; 4 is all
/// the rows here need).
const ORDER: usize = 4;

struct Case {
    probe: Probe,
    radiance: Vec<[f64; 3]>,
    exact: IrradianceMap,
}

impl Case {
    fn new(probe: Probe) -> Case {
        let radiance = project(&probe, ORDER);
        let exact = reference::exact_irradiance(&probe, GRID_WIDTH, GRID_WIDTH / 2, &|_| {});
        Case { probe, radiance, exact }
    }

    fn input(&self) -> FitInput<'_> {
        FitInput { probe: &self.probe, radiance: &self.radiance, exact: &self.exact }
    }
}

fn constant_probe() -> Probe {
    let (w, h) = (PROBE_WIDTH, PROBE_WIDTH / 2);
    Probe::from_pixels("white", Layout::Equirect, w, h, vec![[1.0; 3]; w * h]).expect("the test's own fixture")
}

/// The largest |E(n) − π| / π over the grid.
fn furnace_error(fit: &dyn represent::Fit) -> f64 {
    let map = represent::irradiance_map(fit, GRID_WIDTH, GRID_WIDTH / 2);
    map.values.iter().flat_map(|v| v.iter()).map(|e| (e - PI).abs() / PI).fold(0.0, f64::max)
}

#[test]
fn every_row_is_exact_in_the_furnace() {
    // The SH projection of a constant is exact to round-off; the exact map
    // is π to its quadrature (tests/core/reference: 2e-4), and the rows
    // that sample or fit it inherit that.
    const FURNACE_EXACT: f64 = 5e-4;
    // Twelve SGs of sharpness 6 on Vogel's spiral cannot sum to a constant:
    // the fitted irradiance ripples by 5.4% at worst (measured; Probulator's
    // choices of lobes, not SH Lab's).
    const FURNACE_SG_FIT: f64 = 0.07;
    let case = Case::new(constant_probe());
    for rep in represent::registry() {
        let fit = rep.fit(&case.input());
        let err = furnace_error(fit.as_ref());
        let tolerance = if rep.name().starts_with("sg12") { FURNACE_SG_FIT } else { FURNACE_EXACT };
        assert!(err <= tolerance, "{}: furnace error {err:e} > {tolerance:e}", rep.name());
    }
}

/// A small bright disc: the closed forms are for a delta light of power P
/// in direction d, which it approaches as its radius shrinks.
struct Light {
    case: Case,
    power: f64,
    direction: [f64; 3],
}

/// The disc's angular radius, radians: about two texels of the probe.
const DISC_RADIUS: f64 = 0.06;
/// How far a disc of radius ρ is from a delta light, relative to P: its
/// band-l response falls like 1 − l(l+1)ρ²/4 (≈ 0.5% at l = 2), and the
/// exact irradiance near the terminator differs by O(ρ) of P (≈ 2.5%).
const DISC_VS_DELTA: f64 = 0.01;
const DISC_VS_DELTA_TERMINATOR: f64 = 0.03;

fn light() -> Light {
    let d = [0.3, -0.5, 0.81];
    let probe = Probe::sun("disc", PROBE_WIDTH, d, DISC_RADIUS, 1000.0, 0.0);
    // P and d from the texels themselves: Σ L Δω and the direction of Σ L Δω ω.
    let g = probe.geometry;
    let (mut power, mut moment) = (0.0, [0.0; 3]);
    for row in 0..g.height {
        for col in 0..g.width {
            let l = probe.texel(row, col)[0] as f64;
            if l > 0.0 {
                let w = l * g.texel_solid_angle(row, col);
                let dir = g.texel_direction(row, col).expect("the test's own fixture");
                power += w;
                for i in 0..3 {
                    moment[i] += w * dir[i];
                }
            }
        }
    }
    let direction = represent::normalized(moment).expect("the test's own fixture");
    Light { case: Case::new(probe), power, direction }
}

/// The largest |fit(n) − closed(n)| / P over the grid (channel 0).
fn against(light: &Light, fit: &dyn represent::Fit, closed: impl Fn([f64; 3]) -> f64) -> f64 {
    let (w, h) = (GRID_WIDTH, GRID_WIDTH / 2);
    let mut worst: f64 = 0.0;
    for row in 0..h {
        for col in 0..w {
            let n = reference::grid_normal(w, h, row, col);
            worst = worst.max((fit.evaluate(n)[0] - closed(n)).abs() / light.power);
        }
    }
    worst
}

fn fit_named(light: &Light, name: &str) -> Box<dyn represent::Fit> {
    represent::by_name(name).expect("the test's own fixture").fit(&light.case.input())
}

/// Σ_{l ≤ L} Â_l (2l+1)/(4π) P_l(t): SH irradiance of a unit delta light.
fn sh_delta(order: usize, t: f64) -> f64 {
    (0..=order).map(|l| clamped_cosine(l) * (2 * l + 1) as f64 / (4.0 * PI) * legendre(l, t)).sum()
}

fn legendre(l: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if l == 0 {
        return 1.0;
    }
    for k in 1..l {
        let p2 = ((2 * k + 1) as f64 * x * p1 - k as f64 * p0) / (k + 1) as f64;
        (p0, p1) = (p1, p2);
    }
    p1
}

#[test]
fn linear_l1_and_l2_match_their_closed_forms_on_a_directional_light() {
    let light = light();
    let (p, d) = (light.power, light.direction);
    // sh1: P (1/4 + n·d/2).
    let e = against(&light, fit_named(&light, "sh1").as_ref(), |n| p * (0.25 + 0.5 * represent::dot(n, d)));
    assert!(e <= DISC_VS_DELTA, "sh1: {e}");
    for order in [2, 4] {
        let name = format!("sh{order}");
        let e = against(&light, fit_named(&light, &name).as_ref(), |n| p * sh_delta(order, represent::dot(n, d)));
        assert!(e <= DISC_VS_DELTA, "{name}: {e}");
    }
}

#[test]
fn non_linear_l1_points_at_the_light_and_reaches_r_1() {
    // r = 1 − O(ρ²) for a disc of radius ρ.
    const RATIO_OF_A_DISC: f64 = 0.01;
    let light = light();
    let (p, d) = (light.power, light.direction);
    let fit = GeomericsFit::new(&light.case.radiance, GeomericsConstants::Hazel);
    let r = fit.ratios()[0];
    assert!((r - 1.0).abs() <= RATIO_OF_A_DISC, "r = {r}");
    // E(n) = P ((1 + n·d)/2)³: P at the light, 0 opposite.
    let e = against(&light, &fit, |n| p * (0.5 * (1.0 + represent::dot(n, d))).powi(3));
    assert!(e <= DISC_VS_DELTA, "sh1-geomerics: {e}");
    let row = fit_named(&light, "sh1-geomerics");
    let at = |n: [f64; 3]| row.evaluate(n)[0] / p;
    assert!((at(d) - 1.0).abs() <= DISC_VS_DELTA && at(d.map(|v| -v)).abs() <= DISC_VS_DELTA);
    // Probulator's constants: r = √3/2, and ambient 2/√π too bright.
    let probulator = GeomericsFit::new(&light.case.radiance, GeomericsConstants::Probulator);
    let rp = probulator.ratios()[0];
    assert!((rp - 3f64.sqrt() / 2.0).abs() <= RATIO_OF_A_DISC, "Probulator's r = {rp}");
    let white = Case::new(constant_probe());
    let l00 = white.radiance[0][0];
    let ambient = |c| geomerics_irradiance(l00, [0.0; 3], [0.0, 0.0, 1.0], c);
    const ROUND_OFF: f64 = 1e-9;
    assert!((ambient(GeomericsConstants::Hazel) - PI).abs() <= ROUND_OFF * PI);
    let bright = ambient(GeomericsConstants::Probulator) / PI;
    assert!((bright - 2.0 / PI.sqrt()).abs() <= ROUND_OFF, "Probulator's ambient is {bright}× π");
}

#[test]
fn zh3_stores_a_directional_lights_band_2_and_the_hallucination_guesses_it_short() {
    let light = light();
    let (p, d) = (light.power, light.direction);
    // A delta light's band 2 is zonal about d, which is its L1 axis: ZH3
    // with the projected coefficient is L2 exactly.
    let e = against(&light, fit_named(&light, "zh3").as_ref(), |n| p * sh_delta(2, represent::dot(n, d)));
    assert!(e <= DISC_VS_DELTA, "zh3: {e}");
    // Hallucinated: r = √3, z = L00 (0.08√3 + 0.6·3), L00 = P/√(4π).
    let r = 3f64.sqrt();
    let z = p / (4.0 * PI).sqrt() * (0.08 * r + 0.6 * r * r);
    let y20 = |t: f64| (5.0 / (16.0 * PI)).sqrt() * (3.0 * t * t - 1.0);
    let closed = |n: [f64; 3]| {
        let t = represent::dot(n, d);
        p * (0.25 + 0.5 * t) + clamped_cosine(2) * z * y20(t)
    };
    let e = against(&light, fit_named(&light, "zh3-hallucinated").as_ref(), closed);
    assert!(e <= DISC_VS_DELTA, "zh3-hallucinated: {e}");
    // Both are quadratic polynomials: their certified minimum exists.
    assert!(fit_named(&light, "zh3").polynomial().is_some());
}

#[test]
fn the_ambient_cube_holds_the_exact_irradiance_on_its_axes() {
    let light = light();
    let (p, d) = (light.power, light.direction);
    // E = Σ n_i² C[side], C on axis a = P max(0, a·d) for a delta light.
    let closed = |n: [f64; 3]| {
        (0..3)
            .map(|i| {
                let mut a = [0.0; 3];
                a[i] = n[i].signum();
                n[i] * n[i] * p * represent::dot(a, d).max(0.0)
            })
            .sum::<f64>()
    };
    let e = against(&light, fit_named(&light, "ambient-cube").as_ref(), closed);
    assert!(e <= DISC_VS_DELTA_TERMINATOR, "ambient-cube: {e}");
}

#[test]
fn nnls_meets_the_optimality_conditions() {
    // Karush–Kuhn–Tucker at the solution: x ≥ 0; the gradient b − Gx is 0
    // where x > 0 and ≤ 0 where x = 0, to round-off of the largest |b|.
    const KKT: f64 = 1e-9;
    let light = light();
    let normal = solve::fit_to_map(&light.case.exact, 12, |n, out| {
        for (i, o) in out.iter_mut().enumerate() {
            let a = represent::vogel_direction(i, 12);
            *o = (3.0 * (represent::dot(a, n) - 1.0)).exp();
        }
    });
    let x = normal.non_negative();
    let k = normal.k;
    let full = |i: usize, j: usize| if i <= j { normal.gram[i * k + j] } else { normal.gram[j * k + i] };
    let scale = normal.rhs.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
    let mut active = 0;
    for i in 0..k {
        assert!(x[i][0] >= 0.0);
        let w = normal.rhs[i][0] - (0..k).map(|j| full(i, j) * x[j][0]).sum::<f64>();
        if x[i][0] > 0.0 {
            assert!(w.abs() <= KKT * scale, "lobe {i}: gradient {w} where x > 0");
        } else {
            active += 1;
            assert!(w <= KKT * scale, "lobe {i}: gradient {w} > 0 where x = 0");
        }
    }
    // A light on one side leaves lobes facing away unused: the bounds bite.
    assert!(active > 0, "no bound active: the test would not see a wrong NNLS");
}

#[test]
fn the_rows_are_the_issues_table() {
    let names = represent::names();
    let expected = [
        "sh1",
        "sh1-geomerics",
        "zh3-hallucinated",
        "zh3",
        "ambient-cube",
        "ambient-cube-nnls",
        "sh2",
        "sh2-optimal",
        "ambient-dice-srbf",
        "sg12-ls",
        "sg12-nnls",
        "sh4",
    ];
    assert_eq!(names, expected);
    let k: Vec<usize> = represent::registry().iter().map(|r| r.coefficients_per_channel()).collect();
    assert_eq!(k, [4, 4, 4, 5, 6, 6, 9, 9, 12, 12, 12, 25]);
    for name in names {
        assert_eq!(represent::by_name(&name).expect("the test's own fixture").name(), name);
    }
    assert_eq!(represent::by_name("sh6-optimal").expect("the test's own fixture").coefficients_per_channel(), 49);
    assert!(represent::by_name("sh17").is_none() && represent::by_name("sh").is_none());
    // Unity APV's packing of L1 and L2; Source's six RGBE colours.
    let packed = |n: &str| represent::by_name(n).expect("the test's own fixture").bytes().packed.map(|p| p.0);
    assert_eq!((packed("sh1"), packed("sh2"), packed("ambient-cube")), (Some(16), Some(32), Some(24)));
}

#[test]
fn measured_rows_rank_as_the_orders_do_and_sh2_is_its_own_unit() {
    // sh2's MSE ratio to itself is 1 to round-off.
    const ROUND_OFF: f64 = 1e-12;
    let light = light();
    let reps = represent::registry();
    let rows = represent::measure_all(&reps, &light.case.input(), &mut |_, _, _| {});
    let get = |n: &str| rows.iter().find(|r| r.representation == n).expect("the test's own fixture");
    assert!((get("sh2").mse_ratio_to_sh2 - 1.0).abs() <= ROUND_OFF);
    assert!(get("sh4").nrms < get("sh2").nrms && get("sh2").nrms < get("sh1").nrms);
    // Linear L1 goes negative opposite a single light; non-linear L1 never does.
    assert!(get("sh1").negative_share > 0.0 && get("sh1-geomerics").negative_share == 0.0);
    // Certified minimum for the polynomial rows only.
    assert!(get("sh2").certified_min.is_some() && get("zh3").certified_min.is_some());
    assert!(get("sg12-ls").certified_min.is_none());
    assert!(get("sh1").certified_min.expect("the test's own fixture") < 0.0);
}

#[test]
fn probulators_frame_turns_onto_the_same_texels() {
    // Probulator's latLongTexcoordToCartesian at texel centres, turned,
    // is SH Lab's direction of the same texel.
    const ROUND_OFF: f64 = 1e-12;
    let (w, h) = (16, 8);
    for row in 0..h {
        for col in 0..w {
            let (u, v) = ((col as f64 + 0.5) / w as f64, (row as f64 + 0.5) / h as f64);
            let (theta, phi) = (PI * (2.0 * u - 1.0), PI * v);
            let p = [phi.sin() * theta.sin(), phi.cos(), -phi.sin() * theta.cos()];
            let s = represent::from_probulator(p);
            let want = reference::grid_normal(w, h, row, col);
            assert!((0..3).all(|i| (s[i] - want[i]).abs() <= ROUND_OFF), "texel ({row}, {col}): {s:?} vs {want:?}");
        }
    }
}

#[test]
fn fitting_every_row_costs_less_than_one_exact_map() {
    // The issue's bar, on `shlab bench`'s own row: a 1024×512 probe, the
    // app's 256×128 normals, same run. Measured 0.41× on 2 shared threads.
    const FITS_OVER_EXACT: f64 = 1.0;
    // Other tests share the cores and can land on either timing: both run
    // on one thread (cost, not parallel speed-up), and the best of a few
    // runs of each is the cost without them (measured 0.39× on one thread).
    const RUNS: usize = 5;
    let (mut exact, mut fits) = (f64::INFINITY, f64::INFINITY);
    let mut md = String::new();
    for _ in 0..RUNS {
        md.clear();
        let mut json = serde_json::Map::new();
        shlab_core::bench::on_threads(Some(1), || {
            shlab_core::bench::representations(&shlab_core::bench::Plan::new(false), &mut md, &mut json)
        })
        .expect("the test's own fixture")
        .expect("the test's own fixture");
        let row = &json["representations"];
        assert_eq!(row["probe"], serde_json::json!([1024, 512]));
        assert_eq!(row["rows"].as_array().expect("the test's own fixture").len(), represent::registry().len());
        exact = exact.min(row["exact_seconds"].as_f64().expect("the test's own fixture"));
        fits = fits.min(row["fits_seconds"].as_f64().expect("the test's own fixture"));
    }
    let ratio = fits / exact;
    assert!(ratio < FITS_OVER_EXACT, "every fit took {ratio:.2}× the exact map (best of {RUNS}):\n{md}");
}
