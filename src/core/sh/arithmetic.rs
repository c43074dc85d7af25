//! Arithmetic on coefficients, the games slide's point: lighting held as
//! SH coefficients is blended, and its truncation measured, without a
//! pass over any image.
//!
//! * **Blending** two probes. Projection is linear, so the coefficients of
//!   (1 − t)·L_A + t·L_B are (1 − t)·L_A,lm + t·L_B,lm, and so is every
//!   quantity linear in them: the irradiance E_lm = Â_l w_l L_lm and
//!   E(n) = Σ E_lm Y_lm(n). A game moves an object between two probes by
//!   interpolating 27 numbers.
//! * **Truncation error of the radiance**. By Parseval, ∫ (f − f_L)² dω =
//!   ∫ f² dω − Σ_{l≤L} Σ_m f_lm², so the relative RMS error of the order-L
//!   reconstruction f_L = Σ_{l≤L} f_lm Y_lm needs only the function's energy
//!   and its coefficients.

use super::{Coefficients, band_and_m};

/// (1 − t)·a + t·b coefficient by coefficient, at the longer of the two
/// expansions (the shorter one is zero above its order). t is not clamped:
/// t = 0 gives a, t = 1 gives b.
pub fn blend(a: &[[f64; 3]], b: &[[f64; 3]], t: f64) -> Coefficients {
    let n = a.len().max(b.len());
    let at = |c: &[[f64; 3]], k: usize| c.get(k).copied().unwrap_or([0.0; 3]);
    (0..n)
        .map(|k| {
            let (x, y) = (at(a, k), at(b, k));
            [0, 1, 2].map(|ch| (1.0 - t) * x[ch] + t * y[ch])
        })
        .collect()
}

/// Relative RMS error sqrt(∫(f − f_L)² dω / ∫f² dω) of the order-`order`
/// reconstruction of a function f whose energy ∫f² dω is `energy` and whose
/// coefficients (one channel, k = l(l+1)+m, at least up to `order`) are
/// `coefficients`, by Parseval. Clamped at 0 where the coefficients hold
/// more energy than `energy` (round-off of a quadrature); 0 for f = 0.
pub fn truncation_nrms(coefficients: &[f64], energy: f64, order: usize) -> f64 {
    if energy <= 0.0 {
        return 0.0;
    }
    let kept: f64 =
        coefficients.iter().enumerate().filter(|(k, _)| band_and_m(*k).0 <= order).map(|(_, c)| c * c).sum();
    ((energy - kept).max(0.0) / energy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sh::{Window, evaluate, grid_direction, irradiance_coefficients};

    /// Blending is a handful of multiply-adds: round-off only.
    const BLEND_TOLERANCE: f64 = 1e-15;

    fn two_probes() -> (Coefficients, Coefficients) {
        let a: Coefficients = (0..9).map(|k| [1.0 + k as f64, 0.5 - k as f64, 0.25 * k as f64]).collect();
        let b: Coefficients = (0..16).map(|k| [-(k as f64), 2.0, 0.1 * (k * k) as f64]).collect();
        (a, b)
    }

    #[test]
    fn blending_at_0_1_and_one_half_gives_a_b_and_their_mean() {
        let (a, b) = two_probes();
        let at0 = blend(&a, &b, 0.0);
        let at1 = blend(&a, &b, 1.0);
        let half = blend(&a, &b, 0.5);
        assert_eq!(at0.len(), 16, "the longer expansion's length");
        for k in 0..16 {
            let ak = a.get(k).copied().unwrap_or([0.0; 3]);
            for ch in 0..3 {
                assert!((at0[k][ch] - ak[ch]).abs() <= BLEND_TOLERANCE, "t = 0 is a at k = {k}");
                assert!((at1[k][ch] - b[k][ch]).abs() <= BLEND_TOLERANCE, "t = 1 is b at k = {k}");
                let mean = 0.5 * (ak[ch] + b[k][ch]);
                assert!((half[k][ch] - mean).abs() <= BLEND_TOLERANCE, "t = ½ is the mean at k = {k}");
            }
        }
    }

    /// E(n) at the blend is (1 − t)·E_A(n) + t·E_B(n) for every t and n:
    /// the irradiance is linear in t (f64 evaluation of order 3).
    #[test]
    fn the_irradiance_is_linear_in_t() {
        const LINEARITY_TOLERANCE: f64 = 1e-12;
        let (a, b) = two_probes();
        let window = Window::None;
        let e = |c: &[[f64; 3]], d| evaluate(&irradiance_coefficients(c, 3, &window), d);
        for t in [0.0, 0.2, 0.5, 0.9, 1.0] {
            let blended = blend(&a, &b, t);
            for (row, col) in [(0, 0), (3, 5), (7, 15), (4, 9)] {
                let d = grid_direction(row, col, 16, 8);
                let (ea, eb, et) = (e(&a, d), e(&b, d), e(&blended, d));
                for ch in 0..3 {
                    let line = (1.0 - t) * ea[ch] + t * eb[ch];
                    assert!((et[ch] - line).abs() <= LINEARITY_TOLERANCE * (1.0 + line.abs()), "t = {t}, ch {ch}");
                }
            }
        }
    }

    /// f = Y_00 + Y_10 + 2·Y_22 has energy 1 + 1 + 4 = 6: order 0 keeps 1
    /// (nrms √(5/6)), order 1 keeps 2 (√(4/6)), order 2 keeps it all.
    #[test]
    fn truncation_nrms_is_parseval() {
        const PARSEVAL_TOLERANCE: f64 = 1e-15;
        let mut f = vec![0.0; 9];
        f[0] = 1.0;
        f[2] = 1.0;
        f[8] = 2.0;
        for (order, expected) in [(0, (5.0f64 / 6.0).sqrt()), (1, (4.0f64 / 6.0).sqrt()), (2, 0.0), (5, 0.0)] {
            let got = truncation_nrms(&f, 6.0, order);
            assert!((got - expected).abs() <= PARSEVAL_TOLERANCE, "order {order}: {got} vs {expected}");
        }
        assert_eq!(truncation_nrms(&f, 0.0, 0), 0.0, "a black probe has nothing to miss");
        assert_eq!(truncation_nrms(&f, 5.0, 2), 0.0, "more energy in the coefficients than measured: clamped");
    }
}
