//! `ambient-cube`: six colours on the axes (Valve's Source engine, McTaggart
//! 2004, "Half-Life 2 / Source Shading"), E(n) = Σ_axes n_i² C[sign n_i].
//! Projected as Probulator's `solveAmbientCubeProjection` does: each colour
//! is the exact irradiance at its axis (Probulator samples its Monte Carlo
//! map nearest; here the exact map, bilinear).
//!
//! Bytes: Source stores a `CompressedLightCube`, six `ColorRGBExp32` (RGBE,
//! 4 bytes each): 24. Cost per pixel: n² (3), one multiply-add per axis per
//! channel (9): 12.

use super::{Bytes, Fit, FitInput, Representation, Source};

/// The axes in the order the six numbers are stored: −x, +x, −y, +y, −z, +z
/// (probe frame), as Probulator's `AmbientCube`.
pub const CUBE_AXES: [[f64; 3]; 6] =
    [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [0.0, 0.0, 1.0]];

/// The six basis values at `n`: n_i² on the side n points to, 0 on the other.
pub fn cube_basis(n: [f64; 3], out: &mut [f64]) {
    for i in 0..3 {
        let sq = n[i] * n[i];
        let (neg, pos) = if n[i] < 0.0 { (sq, 0.0) } else { (0.0, sq) };
        out[2 * i] = neg;
        out[2 * i + 1] = pos;
    }
}

/// Six colours and the cube's evaluation.
#[derive(Debug)]
pub struct CubeFit {
    pub colours: [[f64; 3]; 6],
}

impl Fit for CubeFit {
    fn evaluate(&self, n: [f64; 3]) -> [f64; 3] {
        let mut b = [0.0; 6];
        cube_basis(n, &mut b);
        let mut e = [0.0; 3];
        for (w, c) in b.iter().zip(&self.colours) {
            for ch in 0..3 {
                e[ch] += w * c[ch];
            }
        }
        e
    }

    fn coefficients(&self) -> Vec<[f64; 3]> {
        self.colours.to_vec()
    }
}

/// The row.
#[derive(Clone, Copy, Debug, Default)]
pub struct AmbientCube;

/// Source's packing of six colours.
pub const SOURCE_PACKING: (usize, &str) = (24, "Source CompressedLightCube (6 × RGBE)");

impl Representation for AmbientCube {
    fn name(&self) -> String {
        "ambient-cube".into()
    }

    fn label(&self) -> String {
        "Ambient cube, projected (6 numbers)".into()
    }

    fn citation(&self) -> &'static str {
        "McTaggart 2004, Half-Life 2 / Valve Source Shading (GDC); projection as Probulator's"
    }

    fn coefficients_per_channel(&self) -> usize {
        6
    }

    fn bytes(&self) -> Bytes {
        Bytes::floats(6, 0).with_packing(SOURCE_PACKING.0, SOURCE_PACKING.1)
    }

    fn cost_per_pixel(&self) -> usize {
        12
    }

    fn source(&self) -> Source {
        Source::ExactMap
    }

    fn fit(&self, input: &FitInput) -> Box<dyn Fit> {
        Box::new(CubeFit { colours: CUBE_AXES.map(|a| input.exact.sample(a)) })
    }
}
