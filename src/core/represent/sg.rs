//! `sg12-ls` and `sg12-nnls`: twelve spherical Gaussians G_i(ω) =
//! μ_i exp(λ(p_i·ω − 1)) fitted to the radiance (Neubelt & Pettineo 2015,
//! "Crafting a Next-Gen Material Pipeline for The Order: 1886"; Pettineo's
//! SG series, 2016), by least squares or non-negative least squares.
//!
//! Probulator's free choices, kept: 12 lobes on Vogel's spiral
//! (`sampleVogelsSphere`, in its frame: [`super::from_probulator`]),
//! λ = 0.5 · 12 = 6 (`Experiments.cpp`), fitted to
//! the radiance (`sgFitLeastSquares`, `sgFitNNLeastSquares`; here every
//! texel weighted by its solid angle, on the probe box-filtered to
//! [`super::solve::RADIANCE_FIT_TEXELS`]). Irradiance, as Probulator's LS and
//! NNLS experiments do (`setBrdfLambda(3.0)`): the clamped cosine replaced by
//! an SG about n of sharpness 3 scaled to integrate to π, and
//! E(n) = Σ_i ∫ G_i · G_brdf dω, the SG inner product
//! 4π μ_a μ_b sinh(d) / (e^(λ_a+λ_b) d), d = |λ_a p_a + λ_b p_b|
//! (Probulator's `sgDot`). The lobe directions are shared by every probe:
//! no bytes per probe.
//!
//! Cost per pixel, per lobe: d² from p_i·n (5), √, sinh, ÷ and the constant
//! (4), one multiply-add per channel (3): 12, so 144 for 12 lobes.

use super::solve::fit_to_radiance;
use super::{Bytes, Fit, FitInput, Representation, Source, dot};
use std::f64::consts::PI;

/// Lobes.
pub const SG_LOBES: usize = 12;
/// Sharpness of every lobe: Probulator's 0.5 × lobe count.
pub const SG_LAMBDA: f64 = 0.5 * SG_LOBES as f64;
/// Sharpness of the SG standing in for the clamped cosine (Probulator's
/// LS and NNLS experiments).
pub const SG_BRDF_LAMBDA: f64 = 3.0;

/// Direction i of n on Vogel's spiral (Probulator's `sampleVogelsSphere`,
/// after marmakoide.org): golden-angle steps in φ, z evenly from 1 − 1/n
/// to 1/n − 1, in Probulator's frame (turn it with
/// [`super::from_probulator`]).
pub fn vogel_direction(i: usize, n: usize) -> [f64; 3] {
    let golden = PI * (3.0 - 5f64.sqrt());
    let theta = golden * i as f64;
    let t = if n > 1 { i as f64 / (n - 1) as f64 } else { 0.5 };
    let (z0, z1) = (1.0 - 1.0 / n as f64, 1.0 / n as f64 - 1.0);
    let z = z0 + (z1 - z0) * t;
    let r = (1.0 - z * z).max(0.0).sqrt();
    [r * theta.cos(), r * theta.sin(), z]
}

/// ∫ exp(λ(p·ω − 1)) dω = 2π (1 − e^(−2λ)) / λ.
pub fn sg_integral(lambda: f64) -> f64 {
    2.0 * PI * (1.0 - (-2.0 * lambda).exp()) / lambda
}

/// ∫ G_a G_b dω for unit amplitudes (Probulator's `sgDot`).
pub fn sg_inner(pa: [f64; 3], la: f64, pb: [f64; 3], lb: f64) -> f64 {
    let d2 = la * la + lb * lb + 2.0 * la * lb * dot(pa, pb);
    let d = d2.max(0.0).sqrt();
    let ratio = if d < 1e-9 { 1.0 } else { d.sinh() / d };
    4.0 * PI * ratio * (-(la + lb)).exp()
}

/// A fitted set of lobes.
#[derive(Debug)]
pub struct SgFit {
    pub directions: Vec<[f64; 3]>,
    pub amplitudes: Vec<[f64; 3]>,
    pub lambda: f64,
}

impl SgFit {
    /// The fitted radiance at direction `d`.
    pub fn radiance(&self, d: [f64; 3]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (p, mu) in self.directions.iter().zip(&self.amplitudes) {
            let g = (self.lambda * (dot(*p, d) - 1.0)).exp();
            for ch in 0..3 {
                out[ch] += mu[ch] * g;
            }
        }
        out
    }
}

impl Fit for SgFit {
    fn evaluate(&self, n: [f64; 3]) -> [f64; 3] {
        let brdf_mu = PI / sg_integral(SG_BRDF_LAMBDA);
        let mut out = [0.0; 3];
        for (p, mu) in self.directions.iter().zip(&self.amplitudes) {
            let w = brdf_mu * sg_inner(*p, self.lambda, n, SG_BRDF_LAMBDA);
            for ch in 0..3 {
                out[ch] += mu[ch] * w;
            }
        }
        out
    }

    fn coefficients(&self) -> Vec<[f64; 3]> {
        self.amplitudes.clone()
    }
}

/// The rows: least squares or non-negative.
#[derive(Clone, Copy, Debug)]
pub struct SphericalGaussians {
    pub non_negative: bool,
}

impl SphericalGaussians {
    pub const fn least_squares() -> SphericalGaussians {
        SphericalGaussians { non_negative: false }
    }

    pub const fn non_negative() -> SphericalGaussians {
        SphericalGaussians { non_negative: true }
    }
}

impl Representation for SphericalGaussians {
    fn name(&self) -> String {
        if self.non_negative { "sg12-nnls".into() } else { "sg12-ls".into() }
    }

    fn label(&self) -> String {
        let how = if self.non_negative { "non-negative" } else { "least squares" };
        format!("12 spherical Gaussians, {how} (12 numbers)")
    }

    fn citation(&self) -> &'static str {
        "Neubelt & Pettineo 2015, Crafting a Next-Gen Material Pipeline for The Order: 1886; Pettineo 2016, SG series"
    }

    fn coefficients_per_channel(&self) -> usize {
        SG_LOBES
    }

    fn bytes(&self) -> Bytes {
        Bytes::floats(SG_LOBES, 0)
    }

    fn cost_per_pixel(&self) -> usize {
        12 * SG_LOBES
    }

    fn source(&self) -> Source {
        Source::Radiance
    }

    fn fit(&self, input: &FitInput) -> Box<dyn Fit> {
        // Where Probulator puts the lobes on the same image.
        let directions: Vec<[f64; 3]> =
            (0..SG_LOBES).map(|i| super::from_probulator(vogel_direction(i, SG_LOBES))).collect();
        let normal = fit_to_radiance(input.probe, SG_LOBES, |d, out| {
            for (o, p) in out.iter_mut().zip(&directions) {
                *o = (SG_LAMBDA * (dot(*p, d) - 1.0)).exp();
            }
        });
        let amplitudes = if self.non_negative { normal.non_negative() } else { normal.least_squares() };
        Box::new(SgFit { directions, amplitudes, lambda: SG_LAMBDA })
    }
}
