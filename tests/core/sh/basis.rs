//! The SH basis, Â_l, windows and the 9-term polynomial, against closed
//! forms, quadrature and committed high-precision values.

use shlab_core::sh::{self, ShBasis, Window, clamped_cosine, index};
use std::f64::consts::PI;

/// f64 recurrence vs 50-digit reference, absolute (|Y_lm| ≤ 4.1 for l ≤ 100):
/// the recurrence loses a few ulps per band.
const F64_BASIS_TOLERANCE: f64 = 1e-12;
/// f32 recurrence for l ≤ 16: f32 has 6e-8 relative precision, ~16 steps.
const F32_BASIS_TOLERANCE: f64 = 1e-5;
/// Closed forms evaluated two ways in f64.
const CLOSED_FORM_TOLERANCE: f64 = 1e-12;
/// The paper prints its constants to 6 decimals, and its c2 = 0.511664 and
/// c3 = 0.743125 are one unit high in the last place (exact: 0.5116634,
/// 0.7431239).
const PAPER_DIGITS_TOLERANCE: f64 = 2e-6;

fn reference() -> serde_json::Value {
    let text = include_str!("../../data/sh_reference.json");
    serde_json::from_str(text).expect("tests/data/sh_reference.json parses")
}

fn dir_of(v: &serde_json::Value) -> [f64; 3] {
    let a = v.as_array().expect("direction array");
    [a[0].as_f64().unwrap_or(f64::NAN), a[1].as_f64().unwrap_or(f64::NAN), a[2].as_f64().unwrap_or(f64::NAN)]
}

#[test]
fn f64_basis_matches_high_precision_reference_up_to_l100() {
    let basis = ShBasis::<f64>::new(100);
    let mut checked = 0;
    for entry in reference()["directions"].as_array().expect("directions") {
        let d = dir_of(&entry["direction"]);
        let y = basis.eval_vec(d);
        for v in entry["values"].as_array().expect("values") {
            let (l, m, want) = (
                v[0].as_u64().unwrap_or(0) as usize,
                v[1].as_i64().unwrap_or(0) as i32,
                v[2].as_f64().unwrap_or(f64::NAN),
            );
            let got = y[index(l, m)];
            assert!(
                (got - want).abs() <= F64_BASIS_TOLERANCE,
                "Y_{l},{m}({d:?}) = {got:e}, reference {want:e}, diff {:e}",
                (got - want).abs()
            );
            checked += 1;
        }
    }
    assert!(checked > 10_000, "reference has {checked} values");
}

#[test]
fn f32_basis_matches_reference_up_to_l16() {
    let basis = ShBasis::<f32>::new(16);
    for entry in reference()["directions"].as_array().expect("directions") {
        let d = dir_of(&entry["direction"]);
        let y = basis.eval_vec(d.map(|v| v as f32));
        for v in entry["values"].as_array().expect("values") {
            let (l, m, want) = (
                v[0].as_u64().unwrap_or(0) as usize,
                v[1].as_i64().unwrap_or(0) as i32,
                v[2].as_f64().unwrap_or(f64::NAN),
            );
            if l > 16 {
                continue;
            }
            let got = y[index(l, m)] as f64;
            assert!((got - want).abs() <= F32_BASIS_TOLERANCE, "f32 Y_{l},{m}: {got} vs {want}");
        }
    }
}

#[test]
fn convention_matches_the_papers_table() {
    // Ramamoorthi & Hanrahan 2001, eq. 3: no Condon–Shortley phase, z up.
    let d = sh::direction(0.7, 1.9);
    let [x, y, z] = d;
    let v = ShBasis::<f64>::new(2).eval_vec(d);
    let expected = [
        0.282095,
        0.488603 * y,
        0.488603 * z,
        0.488603 * x,
        1.092548 * x * y,
        1.092548 * y * z,
        0.315392 * (3.0 * z * z - 1.0),
        1.092548 * x * z,
        0.546274 * (x * x - y * y),
    ];
    for (k, (got, want)) in v.iter().zip(expected).enumerate() {
        assert!((got - want).abs() < 1e-6, "k = {k}: {got} vs {want}");
    }
}

#[test]
fn basis_is_finite_and_bounded_at_the_poles_for_high_orders() {
    let order = 256;
    let basis = ShBasis::<f64>::new(order);
    for d in [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], sh::direction(1e-12, 0.3), sh::direction(PI - 1e-300, 5.0)] {
        let y = basis.eval_vec(d);
        for l in 0..=order {
            // |Y_lm| ≤ sqrt((2l+1)/4π) for every m (addition theorem).
            let bound = ((2 * l + 1) as f64 / (4.0 * PI)).sqrt() * (1.0 + 1e-9);
            for m in -(l as i32)..=(l as i32) {
                let v = y[index(l, m)];
                assert!(v.is_finite() && v.abs() <= bound, "Y_{l},{m}({d:?}) = {v}");
            }
        }
        // At the pole only m = 0 survives: Y_l0(±z) = (±1)^l sqrt((2l+1)/4π).
        if d[2].abs() == 1.0 {
            for l in 0..=order {
                let want = d[2].powi(l as i32) * ((2 * l + 1) as f64 / (4.0 * PI)).sqrt();
                assert!((y[index(l, 0)] - want).abs() < 1e-9 * want.abs().max(1.0), "Y_{l},0 at pole");
            }
        }
    }
}

#[test]
fn addition_theorem_holds_at_order_100() {
    // Σ_m Y_lm(d)² = (2l+1)/4π for every l and d: a check of every m at once.
    let basis = ShBasis::<f64>::new(100);
    for d in [sh::direction(0.123, 4.5), sh::direction(2.9, -1.0), sh::direction(1e-8, 0.0)] {
        let y = basis.eval_vec(d);
        for l in 0..=100usize {
            let s: f64 = (-(l as i32)..=(l as i32)).map(|m| y[index(l, m)].powi(2)).sum();
            let want = (2 * l + 1) as f64 / (4.0 * PI);
            assert!((s - want).abs() < 1e-11 * want, "band {l}: {s} vs {want}");
        }
    }
}

#[test]
fn index_round_trips() {
    for k in 0..sh::coefficient_count(300) {
        let (l, m) = sh::band_and_m(k);
        assert_eq!(index(l, m), k);
        assert!(m.unsigned_abs() as usize <= l);
    }
}

/// Gauss–Legendre nodes and weights on [a, b] by Newton iteration.
fn gauss_legendre(n: usize, a: f64, b: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (b - a) * x + 0.5 * (a + b), 0.5 * (b - a) * w));
    }
    out
}

fn legendre(l: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if l == 0 {
        return 1.0;
    }
    for k in 2..=l {
        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    p1
}

#[test]
fn clamped_cosine_matches_quadrature_up_to_l32() {
    // Â_l = 2π ∫₀¹ P_l(t) t dt; the integrand is a polynomial of degree l+1,
    // so 40 Gauss points are exact.
    let nodes = gauss_legendre(40, 0.0, 1.0);
    for l in 0..=32 {
        let q: f64 = 2.0 * PI * nodes.iter().map(|&(t, w)| w * legendre(l, t) * t).sum::<f64>();
        let a = clamped_cosine(l);
        assert!((a - q).abs() < CLOSED_FORM_TOLERANCE, "Â_{l} = {a}, quadrature {q}");
    }
}

#[test]
fn clamped_cosine_known_values_and_no_overflow() {
    let known = [(0, PI), (1, 2.0 * PI / 3.0), (2, PI / 4.0), (3, 0.0), (4, -PI / 24.0), (5, 0.0), (6, PI / 64.0)];
    for (l, want) in known {
        assert!((clamped_cosine(l) - want).abs() < CLOSED_FORM_TOLERANCE, "Â_{l}");
    }
    // Even bands decay like l^(-5/2) and alternate in sign; nothing overflows.
    let mut previous = f64::INFINITY;
    for l in (2..=256).step_by(2) {
        let a = clamped_cosine(l);
        assert!(a.is_finite() && a != 0.0, "Â_{l} = {a}");
        assert!(a.abs() < previous, "|Â_{l}| must decrease");
        assert_eq!(a > 0.0, (l / 2) % 2 == 1, "sign of Â_{l}");
        previous = a.abs();
    }
}

#[test]
fn polynomial_constants_are_the_papers() {
    let c = sh::polynomial_constants();
    let paper = [0.429043, 0.511664, 0.743125, 0.886227, 0.247708];
    for (i, (got, want)) in c.iter().zip(paper).enumerate() {
        assert!((got - want).abs() < PAPER_DIGITS_TOLERANCE, "c{} = {got}", i + 1);
    }
}

#[test]
fn polynomial_and_matrix_equal_the_order_2_sh_irradiance() {
    // Random-ish radiance coefficients; E from the series, the polynomial and nᵀMn.
    let radiance: Vec<[f64; 3]> =
        (0..9).map(|k| [0.3 + 0.1 * k as f64, (k as f64 * 0.7).sin(), -0.2 * k as f64]).collect();
    let e = sh::irradiance_coefficients(&radiance, 2, &Window::None);
    let m = sh::irradiance_matrices(&radiance).expect("9 coefficients");
    for i in 0..50 {
        let d = sh::direction(0.1 + 0.06 * i as f64, 0.37 * i as f64);
        let series = sh::evaluate(&e, d);
        for ch in 0..3 {
            let channel: Vec<f64> = radiance.iter().map(|c| c[ch]).collect();
            let poly = sh::irradiance_polynomial(&channel, d);
            let mat = sh::apply_matrix(&m[ch], d);
            // The paper's constants are exact here (derived, not typed in).
            assert!((series[ch] - poly).abs() < CLOSED_FORM_TOLERANCE, "series {} vs polynomial {poly}", series[ch]);
            assert!((poly - mat).abs() < CLOSED_FORM_TOLERANCE, "polynomial {poly} vs matrix {mat}");
        }
        // M is symmetric.
        for mat in &m {
            for r in 0..4 {
                for c in 0..4 {
                    assert_eq!(mat[r][c], mat[c][r]);
                }
            }
        }
    }
}

#[test]
fn windows_start_at_one_fall_and_end_at_the_cutoff() {
    for w in [Window::Hann(5.0), Window::Lanczos(5.0), Window::Sinc4(5.0)] {
        assert_eq!(w.weight(0), 1.0);
        let mut previous = 1.0;
        for l in 1..5 {
            let v = w.weight(l);
            assert!(v > 0.0 && v < previous, "{w:?} at {l}: {v}");
            previous = v;
        }
        assert_eq!(w.weight(5), 0.0);
        assert_eq!(w.weight(50), 0.0);
    }
    assert!((Window::Hann(4.0).weight(2) - 0.5).abs() < CLOSED_FORM_TOLERANCE);
    assert!((Window::Lanczos(2.0).weight(1) - 2.0 / PI).abs() < CLOSED_FORM_TOLERANCE);
    assert!((Window::Sinc4(2.0).weight(1) - (2.0 / PI).powi(4)).abs() < CLOSED_FORM_TOLERANCE);
    assert_eq!(Window::None.weight(1000), 1.0);
}

#[test]
fn the_heat_kernel_and_tabulated_windows_weigh_what_they_say() {
    // exp(−l(l+1)/w²): e⁻¹ where l(l+1) = w², never 0, falling.
    assert!((Window::Gauss(2.0f64.sqrt()).weight(1) - (-1.0f64).exp()).abs() < CLOSED_FORM_TOLERANCE);
    assert_eq!(Window::Gauss(3.0).weight(0), 1.0);
    let w = Window::Gauss(3.0);
    assert!((1..40).all(|l| w.weight(l) > 0.0 && w.weight(l) < w.weight(l - 1)));
    let mut table = [0.0; sh::TABULATED_BANDS];
    table[..3].copy_from_slice(&[1.0, 0.7, 0.2]);
    let t = Window::Tabulated(table);
    assert_eq!((t.weight(1), t.weight(2), t.weight(3), t.weight(100)), (0.7, 0.2, 0.0, 0.0));
    assert_eq!(t.name(), "bands[1.000 0.700 0.200]");
}

#[test]
fn every_window_kind_has_one_name_and_resolves() {
    let radiance: Vec<[f64; 3]> = (0..9).map(|k| if k == 0 { [3.0; 3] } else { [0.1; 3] }).collect();
    let names: Vec<_> = sh::WindowKind::ALL.iter().map(|(k, _)| k.name()).collect();
    assert_eq!(
        names,
        ["none", "hann", "lanczos", "sinc4", "auto", "sloan", "optimal"],
        "serde's names, as files spell them"
    );
    for (kind, _) in sh::WindowKind::ALL {
        let name = kind.name();
        assert_eq!(sh::WindowKind::from_name(name), Some(kind));
        let _ = kind.resolve(&radiance, 2, None).weight(2);
    }
    assert!(sh::WindowKind::names().contains("sloan") && sh::WindowKind::names().contains("optimal"));
}

#[test]
fn grace_cathedral_gives_the_papers_red_matrix() {
    // Ramamoorthi & Hanrahan 2001, eq. 13: M for the red channel of the
    // Grace Cathedral coefficients, printed to two decimals.
    const PRINTED_DECIMALS: f64 = 0.0051;
    let (_, table) = shlab_core::assets::PUBLISHED_TABLES[0]; // the paper's frame (prefilter, y up)
    let m = sh::irradiance_matrices(&table).expect("9 coefficients");
    let paper = [
        [0.09, -0.05, 0.24, -0.15],
        [-0.05, -0.09, -0.11, 0.20],
        [0.24, -0.11, -0.12, -0.17],
        [-0.15, 0.20, -0.17, 0.74],
    ];
    for r in 0..4 {
        for c in 0..4 {
            assert!(
                (m[0][r][c] - paper[r][c]).abs() < PRINTED_DECIMALS,
                "M_red[{r}][{c}] = {:.4}, paper {}",
                m[0][r][c],
                paper[r][c]
            );
        }
    }
}
