//! `ambient-cube-nnls`: the ambient cube ([`super::AmbientCube`]) with its six
//! colours fitted by non-negative least squares to the exact irradiance map,
//! every cell weighted by its solid angle (Probulator's
//! `solveAmbientCubeLeastSquares` runs Eigen's NNLS on its Monte Carlo map,
//! unweighted over lat-long pixels).

use super::ambient_cube::{CubeFit, SOURCE_PACKING, cube_basis};
use super::solve::fit_to_map;
use super::{Bytes, Fit, FitInput, Representation, Source};

/// The row.
#[derive(Clone, Copy, Debug, Default)]
pub struct AmbientCubeNnls;

impl Representation for AmbientCubeNnls {
    fn name(&self) -> String {
        "ambient-cube-nnls".into()
    }

    fn label(&self) -> String {
        "Ambient cube, non-negative least squares (6 numbers)".into()
    }

    fn citation(&self) -> &'static str {
        "McTaggart 2004 (Valve Source); fitted by NNLS (Lawson & Hanson 1974) as Probulator's Ambient Cube [NNLS]"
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
        let x = fit_to_map(input.exact, 6, cube_basis).non_negative();
        Box::new(CubeFit { colours: std::array::from_fn(|i| x[i]) })
    }
}
