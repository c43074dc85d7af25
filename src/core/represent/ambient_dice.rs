//! `ambient-dice-srbf`: Ambient Dice, the cosine spherical-radial-basis
//! variant (Iwanicki & Sloan 2017, "Ambient Dice", EGSR), as Probulator's
//! `AmbientDice::evaluateSRBF`: twelve colours on the vertices of an
//! icosahedron, ± six axes a_i; at a normal n each axis contributes the
//! vertex on n's side with weight w(c) = 0.7 · ½c² + 0.3 · ⅚c⁴, c = n·a_i.
//! Fitted, as Probulator does, by least squares to the irradiance map (here
//! the exact one, every cell weighted by its solid angle).
//!
//! A constant is exact: the six axes of an icosahedron form a spherical
//! 5-design, so Σ_i c_i² = 6/3 = 2 and Σ_i c_i⁴ = 6/5, and Σ_i w = 0.7 + 0.3 = 1
//! at every n.
//!
//! Cost per pixel: six dots (18), c² and c⁴ and w per axis (4 × 6 = 24), one
//! multiply-add per axis per channel (18): 60. Twelve numbers stored, six
//! read per lookup.

use super::solve::fit_to_map;
use super::{Bytes, Fit, FitInput, Representation, Source, dot};

/// The golden-ratio conjugate, (√5 − 1)/2: the icosahedron's vertices are
/// (±1, ±t, 0) and its cyclic permutations.
const T: f64 = 0.618_033_988_749_894_9;

/// The six axes, Probulator's `srbfNormalisedVertexPositions` (vertex 2i is
/// +a_i, vertex 2i + 1 is −a_i), (1, t, 0)/√(1 + t²) and so on in its
/// frame, turned into the probe frame by [`super::from_probulator`]
/// ((x, y, z) ↦ (z, −x, y)), so they sit where Probulator puts them on the
/// same equirect image.
pub const DICE_AXES: [[f64; 3]; 6] = {
    const S: f64 = 0.850_650_808_352_039_9; // 1 / √(1 + t²)
    [
        [0.0, -S, T * S],  // (1, t, 0)
        [0.0, S, T * S],   // (−1, t, 0)
        [T * S, 0.0, S],   // (0, 1, t)
        [T * S, 0.0, -S],  // (0, −1, t)
        [S, -T * S, 0.0],  // (t, 0, 1)
        [-S, -T * S, 0.0], // (t, 0, −1)
    ]
};

/// The SRBF weight of one axis at cosine c.
#[inline]
pub fn srbf_weight(c: f64) -> f64 {
    let c2 = c * c;
    0.7 * (0.5 * c2) + 0.3 * (5.0 / 6.0 * c2 * c2)
}

/// The twelve basis values at `n`.
pub fn dice_basis(n: [f64; 3], out: &mut [f64]) {
    for (i, a) in DICE_AXES.iter().enumerate() {
        let c = dot(n, *a);
        let (hit, miss) = if c > 0.0 { (2 * i, 2 * i + 1) } else { (2 * i + 1, 2 * i) };
        out[hit] = srbf_weight(c);
        out[miss] = 0.0;
    }
}

#[derive(Debug)]
struct DiceFit {
    values: Vec<[f64; 3]>,
}

impl Fit for DiceFit {
    fn evaluate(&self, n: [f64; 3]) -> [f64; 3] {
        let mut b = [0.0; 12];
        dice_basis(n, &mut b);
        let mut e = [0.0; 3];
        for (w, c) in b.iter().zip(&self.values) {
            for ch in 0..3 {
                e[ch] += w * c[ch];
            }
        }
        e
    }

    fn coefficients(&self) -> Vec<[f64; 3]> {
        self.values.clone()
    }
}

/// The row.
#[derive(Clone, Copy, Debug, Default)]
pub struct AmbientDiceSrbf;

impl Representation for AmbientDiceSrbf {
    fn name(&self) -> String {
        "ambient-dice-srbf".into()
    }

    fn label(&self) -> String {
        "Ambient Dice, cosine SRBF (12 numbers)".into()
    }

    fn citation(&self) -> &'static str {
        "Iwanicki & Sloan 2017, Ambient Dice (EGSR), cosine SRBF variant as in Probulator"
    }

    fn coefficients_per_channel(&self) -> usize {
        12
    }

    fn bytes(&self) -> Bytes {
        Bytes::floats(12, 0)
    }

    fn cost_per_pixel(&self) -> usize {
        60
    }

    fn source(&self) -> Source {
        Source::ExactMap
    }

    fn fit(&self, input: &FitInput) -> Box<dyn Fit> {
        Box::new(DiceFit { values: fit_to_map(input.exact, 12, dice_basis).least_squares() })
    }
}
