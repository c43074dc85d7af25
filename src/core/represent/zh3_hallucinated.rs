//! `zh3-hallucinated`: ZH3 from L1 alone (Roughton et al. 2024, §3.4.3): the
//! zonal coefficient is guessed from how directional L1 is, so it stores
//! the same 4 numbers as `sh1`.
//!
//! With the luminance axis a ([`super::luminance_axis`]) and, per channel,
//! r = |L_1 · a| / L_00 (orthonormal coefficients, L_1 = (L_11, L_1−1, L_10)),
//! the zonal radiance coefficient about a is z = L_00 (0.08 r + 0.6 r²): the
//! paper's quadratic fit to production probes, as Probulator's
//! `shEvaluateDiffuseL1ZH3Hallucinate` and Activision's solver
//! (`ZH3HallucinateSolver::zh3Coefficient`, which returns z / √(5/4π))
//! write it. z enters irradiance as in [`super::Zh3`].
//!
//! A directional light (L_lm = P Y_lm(d)) has r = √3 and z = L_00 (0.08√3 + 1.8),
//! where the true zonal coefficient is √5 L_00: the guess is 13% short.
//!
//! Cost per pixel: [`super::Zh3`]'s 33, plus r per channel (dot 3, ÷ 1) and
//! z (3): 54.

use super::zh3::ZonalFit;
use super::{Bytes, Fit, FitInput, Representation, Source, dot, l1_vector, luminance_axis};

/// The row.
#[derive(Clone, Copy, Debug, Default)]
pub struct Zh3Hallucinated;

/// The hallucinated zonal coefficient per channel about `axis`.
pub fn hallucinated_zonal(radiance: &[[f64; 3]], axis: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|ch| {
        let l0 = radiance[0][ch];
        if l0 <= 0.0 {
            return 0.0;
        }
        let r = dot(l1_vector(radiance, ch), axis).abs() / l0;
        l0 * (0.08 * r + 0.6 * r * r)
    })
}

impl Representation for Zh3Hallucinated {
    fn name(&self) -> String {
        "zh3-hallucinated".into()
    }

    fn label(&self) -> String {
        "ZH3 from L1 alone (4 numbers)".into()
    }

    fn citation(&self) -> &'static str {
        "Roughton et al. 2024, ZH3: Quadratic Zonal Harmonics, the hallucinated zonal coefficient (§3.4.3)"
    }

    fn coefficients_per_channel(&self) -> usize {
        4
    }

    fn bytes(&self) -> Bytes {
        Bytes::floats(4, 0)
    }

    fn cost_per_pixel(&self) -> usize {
        54
    }

    fn source(&self) -> Source {
        Source::Radiance
    }

    fn fit(&self, input: &FitInput) -> Box<dyn Fit> {
        let axis = luminance_axis(input.radiance);
        let mut fit = ZonalFit::new(input.radiance, hallucinated_zonal(input.radiance, axis), axis);
        fit.stored.truncate(4);
        Box::new(fit)
    }
}
