//! `zh3`: linear SH plus one zonal band-2 coefficient per channel about the
//! luminance L1 axis (Roughton, Sloan, Silvennoinen, Iwanicki & Shirley,
//! "ZH3: Quadratic Zonal Harmonics", i3D 2024).
//!
//! # The fifth number
//!
//! The zonal harmonic Y_20 turned to the unit axis a is, by the addition
//! theorem, Y_20^a(n) = √(4π/5) Σ_m Y_2m(a) Y_2m(n), a unit vector of band 2.
//! Projecting the radiance on it gives the stored number
//! z = √(4π/5) Σ_m Y_2m(a) L_2m, the least-squares fit of band 2 by a
//! multiple of Y_20^a (Activision's solver's `zh3Coefficient` returns
//! z / √(5/4π), the multiplier of the vector Y_2m(a)). Irradiance is then
//! the L1 irradiance plus Â_2 z Y_20^a(n), i.e. band-2 coefficients
//! E_2m = Â_2 z √(4π/5) Y_2m(a): a quadratic polynomial, so its minimum is
//! certified like SH's.
//!
//! a is the unit luminance L1 vector, Σ_c w_c (L_11, L_1−1, L_10)_c with
//! Rec. 709 weights ([`super::LUMINANCE`]), derived from the stored L1 so it
//! costs nothing to store. This is a projection, not Activision's solver
//! (which also moves L1 to lower the total error: not ported).
//!
//! Cost per pixel: the axis normalised per pixel as the paper's shader does
//! (luminance L1: 9, normalise: 7), t = a·n (3), 3t² − 1 (2), linear L1 (9),
//! the zonal term per channel (3): 33.

use super::{Bytes, Fit, FitInput, Representation, Source, luminance_axis, solve::band2};
use crate::sh::{self, Coefficients, ShBasis, clamped_cosine};
use std::f64::consts::PI;

/// The row.
#[derive(Clone, Copy, Debug, Default)]
pub struct Zh3;

/// L1 plus a zonal band-2 term about `axis`: evaluated through its 9 SH
/// irradiance coefficients.
#[derive(Debug)]
pub struct ZonalFit {
    pub axis: [f64; 3],
    /// L_00, L_1−1, L_10, L_11 per channel (radiance), then z.
    pub stored: Vec<[f64; 3]>,
    e: Coefficients,
    basis: ShBasis<f64>,
}

impl ZonalFit {
    /// From radiance L0/L1 (k order), the zonal radiance coefficient z per
    /// channel and the axis.
    pub fn new(radiance: &[[f64; 3]], zonal: [f64; 3], axis: [f64; 3]) -> ZonalFit {
        let mut e = sh::irradiance_coefficients(&radiance[..4], 2, &sh::Window::None);
        let y2 = band2(axis);
        let a2 = clamped_cosine(2);
        let s = (4.0 * PI / 5.0).sqrt();
        for (m, y) in y2.iter().enumerate() {
            e[4 + m] = zonal.map(|z| a2 * z * s * y);
        }
        let mut stored = radiance[..4].to_vec();
        stored.push(zonal);
        ZonalFit { axis, stored, e, basis: ShBasis::new(2) }
    }

    /// The 9 irradiance coefficients E_lm.
    pub fn irradiance(&self) -> &[[f64; 3]] {
        &self.e
    }
}

impl Fit for ZonalFit {
    fn evaluate(&self, n: [f64; 3]) -> [f64; 3] {
        let mut scratch = [0.0; 9];
        sh::evaluate_with(&self.basis, &self.e, n, &mut scratch)
    }

    fn coefficients(&self) -> Vec<[f64; 3]> {
        self.stored.clone()
    }

    fn shared(&self) -> Vec<f64> {
        self.axis.to_vec()
    }

    fn polynomial(&self) -> Option<Coefficients> {
        Some(self.e.clone())
    }
}

/// z = √(4π/5) Σ_m Y_2m(a) L_2m per channel.
pub fn projected_zonal(radiance: &[[f64; 3]], axis: [f64; 3]) -> [f64; 3] {
    let y2 = band2(axis);
    let s = (4.0 * PI / 5.0).sqrt();
    [0, 1, 2].map(|ch| s * (0..5).map(|m| y2[m] * radiance.get(4 + m).map_or(0.0, |c| c[ch])).sum::<f64>())
}

impl Representation for Zh3 {
    fn name(&self) -> String {
        "zh3".into()
    }

    fn label(&self) -> String {
        "ZH3, stored (L1 + 1 zonal, 5 numbers)".into()
    }

    fn citation(&self) -> &'static str {
        "Roughton, Sloan, Silvennoinen, Iwanicki & Shirley 2024, ZH3: Quadratic Zonal Harmonics (i3D)"
    }

    fn coefficients_per_channel(&self) -> usize {
        5
    }

    fn bytes(&self) -> Bytes {
        Bytes::floats(5, 0)
    }

    fn cost_per_pixel(&self) -> usize {
        33
    }

    fn source(&self) -> Source {
        Source::Radiance
    }

    fn fit(&self, input: &FitInput) -> Box<dyn Fit> {
        let axis = luminance_axis(input.radiance);
        Box::new(ZonalFit::new(input.radiance, projected_zonal(input.radiance, axis), axis))
    }
}
