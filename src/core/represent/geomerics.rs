//! `sh1-geomerics`: Hazel & Doran's non-linear reconstruction of L1
//! (Geomerics / Enlighten; grahamhazel.com, "Converting SH radiance to
//! irradiance", 2017), with its constants derived here for SH Lab's
//! orthonormal coefficients.
//!
//! # The formula and its constants
//!
//! From R0 (a scalar) and R1 (a vector), with r = |R1|/R0, p = 1 + 2r,
//! a = (1 − r)/(1 + r) and q = (1 + n·R1/|R1|)/2:
//!
//! E(n) = R0 (a + (1 − a)(p + 1) q^p).
//!
//! q is uniform on [0, 1] over the sphere, and (p + 1) q^p has mean 1, so
//! the mean of E over the sphere is R0; E(R̂1) − E(−R̂1) = R0 (1 − a)(p + 1)
//! = 4 |R1|. The linear L1 irradiance E₁(n) = Â_0 Y_00 L_00 + Â_1 Σ L_1m Y_1m(n)
//! has mean Â_0 Y_00 L_00 and E₁(d) − E₁(−d) = 2 |∇E₁|, so matching both:
//!
//! * R0 = Â_0 Y_00 L_00 = (√π / 2) L_00,
//! * R1 = ½ Â_1 √(3/4π) (L_11, L_1−1, L_10) = √(π/12) (L_11, L_1−1, L_10).
//!
//! A directional light of power P (L_lm = P Y_lm(d)) then gives R0 = P/4,
//! |R1| = P/4, r = 1 and E(n) = P ((1 + n·d)/2)³: it points at the light,
//! is P there and 0 opposite.
//!
//! Probulator's `shEvaluateDiffuseL1Geomerics` feeds the orthonormal
//! coefficients straight in (R0 = L_00, R1 = ½ L_1): ambient light comes out
//! 1/(√π/2) = 1.128× too bright and a directional light reaches r = √3/2 =
//! 0.866, not 1. [`GeomericsConstants::Probulator`] keeps that for the
//! lesson to show beside the corrected one; it is not a row.
//!
//! Cost per pixel, per channel as Enlighten's shader does it: |R1| (3 + √),
//! r (÷), n·R1/|R1| (3 + ÷), q (1), p (1), a (2 + ÷), (1 − a)(p + 1) (3),
//! q^p (pow, 1), the last multiply-add and the scale by R0 (2): 22, so 66.

use super::{Bytes, Fit, FitInput, Representation, Source, dot, l1_vector};
use crate::sh::clamped_cosine;
use std::f64::consts::PI;

/// Which constants turn orthonormal L1 into Hazel's R0 and R1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GeomericsConstants {
    /// Derived for orthonormal SH (module docs): the row.
    Hazel,
    /// Probulator's (R0 = L_00, R1 = ½ L_1): mis-scaled.
    Probulator,
}

impl GeomericsConstants {
    /// (R0 per L_00, R1 per L_1).
    pub fn scales(self) -> (f64, f64) {
        match self {
            GeomericsConstants::Hazel => {
                (clamped_cosine(0) / (4.0 * PI).sqrt(), 0.5 * clamped_cosine(1) * (3.0 / (4.0 * PI)).sqrt())
            }
            GeomericsConstants::Probulator => (1.0, 0.5),
        }
    }
}

/// Hazel's non-linear L1 irradiance of one channel at unit normal `n`,
/// from radiance L_00 and the L1 vector (L_11, L_1−1, L_10). r is clamped
/// to 1 (a non-negative radiance never exceeds it with Hazel's constants).
pub fn geomerics_irradiance(l00: f64, l1: [f64; 3], n: [f64; 3], constants: GeomericsConstants) -> f64 {
    let (s0, s1) = constants.scales();
    let r0 = s0 * l00;
    let r1 = l1.map(|v| s1 * v);
    let len = dot(r1, r1).sqrt();
    if r0 <= 0.0 || len == 0.0 {
        return r0;
    }
    let r = (len / r0).min(1.0);
    let q = 0.5 * (1.0 + dot(r1, n) / len);
    let p = 1.0 + 2.0 * r;
    let a = (1.0 - r) / (1.0 + r);
    r0 * (a + (1.0 - a) * (p + 1.0) * q.max(0.0).powf(p))
}

/// The ratio r = |R1|/R0 of one channel (1 for a directional light).
pub fn geomerics_ratio(l00: f64, l1: [f64; 3], constants: GeomericsConstants) -> f64 {
    let (s0, s1) = constants.scales();
    s1 * dot(l1, l1).sqrt() / (s0 * l00)
}

/// The row.
#[derive(Clone, Copy, Debug, Default)]
pub struct Geomerics;

/// A fitted non-linear L1: the four radiance numbers per channel.
#[derive(Debug)]
pub struct GeomericsFit {
    pub l0: [f64; 3],
    pub l1: [[f64; 3]; 3],
    pub constants: GeomericsConstants,
}

impl GeomericsFit {
    /// From radiance SH coefficients (order ≥ 1).
    pub fn new(radiance: &[[f64; 3]], constants: GeomericsConstants) -> GeomericsFit {
        GeomericsFit { l0: radiance[0], l1: [0, 1, 2].map(|ch| l1_vector(radiance, ch)), constants }
    }

    /// r per channel.
    pub fn ratios(&self) -> [f64; 3] {
        [0, 1, 2].map(|ch| geomerics_ratio(self.l0[ch], self.l1[ch], self.constants))
    }
}

impl Fit for GeomericsFit {
    fn evaluate(&self, n: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|ch| geomerics_irradiance(self.l0[ch], self.l1[ch], n, self.constants))
    }

    fn coefficients(&self) -> Vec<[f64; 3]> {
        let c = |i: usize| [self.l1[0][i], self.l1[1][i], self.l1[2][i]];
        // k order: L_00, L_1−1 (y), L_10 (z), L_11 (x).
        vec![self.l0, c(1), c(2), c(0)]
    }
}

impl Representation for Geomerics {
    fn name(&self) -> String {
        "sh1-geomerics".into()
    }

    fn label(&self) -> String {
        "SH L1, non-linear (Geomerics, 4 numbers)".into()
    }

    fn citation(&self) -> &'static str {
        "Hazel & Doran (Geomerics), non-linear L1 reconstruction; G. Hazel 2017, Converting SH radiance to irradiance"
    }

    fn coefficients_per_channel(&self) -> usize {
        4
    }

    fn bytes(&self) -> Bytes {
        Bytes::floats(4, 0)
    }

    fn cost_per_pixel(&self) -> usize {
        66
    }

    fn source(&self) -> Source {
        Source::Radiance
    }

    fn fit(&self, input: &FitInput) -> Box<dyn Fit> {
        Box::new(GeomericsFit::new(input.radiance, GeomericsConstants::Hazel))
    }
}
