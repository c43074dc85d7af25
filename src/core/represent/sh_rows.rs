//! `sh1`, `sh2`, `sh2-optimal`, `sh4` (and any `shN`, `shN-optimal`): the
//! clamped-cosine convolution of the probe's SH projection, truncated at
//! order N, E_lm = Â_l w_l L_lm ([`crate::sh::irradiance_coefficients`]),
//! plain (w_l = 1) or with the optimal window ([`crate::sh::optimal_window`]).

use super::{Bytes, Fit, FitInput, Representation, Source};
use crate::sh::{self, Coefficients, ShBasis, Window};

/// Highest order a name `shN` may ask for: the app's projection order.
pub const MAX_ORDER: usize = 16;

/// SH irradiance at one order, plain or optimally windowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sh {
    pub order: usize,
    pub optimal: bool,
}

impl Sh {
    pub const fn plain(order: usize) -> Sh {
        Sh { order, optimal: false }
    }

    pub const fn optimal(order: usize) -> Sh {
        Sh { order, optimal: true }
    }

    /// `shN` or `shN-optimal`, N ≤ [`MAX_ORDER`].
    pub fn from_name(name: &str) -> Option<Sh> {
        let rest = name.strip_prefix("sh")?;
        let (digits, optimal) = match rest.strip_suffix("-optimal") {
            Some(d) => (d, true),
            None => (rest, false),
        };
        let order: usize = digits.parse().ok()?;
        (digits.chars().all(|c| c.is_ascii_digit()) && order <= MAX_ORDER).then_some(Sh { order, optimal })
    }
}

/// Multiply-adds to evaluate Y_lm for l ≤ L at one normal (without the
/// constants, folded into the coefficients): none for L1 (x, y, z), five
/// for L2 (xy, yz, xz, x²−y², z²), and for higher orders the recurrence of
/// [`crate::sh::ShBasis::eval`], about 3 per value.
fn basis_cost(order: usize) -> usize {
    match order {
        0 | 1 => 0,
        2 => 5,
        _ => 3 * sh::coefficient_count(order),
    }
}

#[derive(Debug)]
struct ShFit {
    e: Coefficients,
    basis: ShBasis<f64>,
}

impl Fit for ShFit {
    fn evaluate(&self, n: [f64; 3]) -> [f64; 3] {
        let mut scratch = vec![0.0; self.basis.len()];
        sh::evaluate_with(&self.basis, &self.e, n, &mut scratch)
    }

    fn coefficients(&self) -> Vec<[f64; 3]> {
        self.e.clone()
    }

    fn polynomial(&self) -> Option<Coefficients> {
        Some(self.e.clone())
    }
}

impl Representation for Sh {
    fn name(&self) -> String {
        format!("sh{}{}", self.order, if self.optimal { "-optimal" } else { "" })
    }

    fn label(&self) -> String {
        let l = if self.optimal { ", optimal window" } else { "" };
        format!("SH L{}{} ({} numbers)", self.order, l, self.coefficients_per_channel())
    }

    fn citation(&self) -> &'static str {
        if self.optimal {
            "Ramamoorthi & Hanrahan 2001, with SH Lab's optimal window (least error, proved non-negative)"
        } else {
            "Ramamoorthi & Hanrahan 2001, An Efficient Representation for Irradiance Environment Maps"
        }
    }

    fn coefficients_per_channel(&self) -> usize {
        sh::coefficient_count(self.order)
    }

    /// Unity's adaptive probe volumes pack L1 in 16 bytes and L2 in 32 (the
    /// research notes' figures, not re-verified here).
    fn bytes(&self) -> Bytes {
        let b = Bytes::floats(self.coefficients_per_channel(), 0);
        match (self.order, self.optimal) {
            (1, false) => b.with_packing(16, "Unity APV L1"),
            (2, false) => b.with_packing(32, "Unity APV L2"),
            _ => b,
        }
    }

    /// The basis, then one multiply-add per further coefficient per channel
    /// (the constant term is the first add).
    fn cost_per_pixel(&self) -> usize {
        basis_cost(self.order) + 3 * (sh::coefficient_count(self.order) - 1)
    }

    fn source(&self) -> Source {
        Source::Radiance
    }

    fn fit(&self, input: &FitInput) -> Box<dyn Fit> {
        let window = if self.optimal { sh::optimal_window(input.radiance, self.order) } else { Window::None };
        let e = sh::irradiance_coefficients(input.radiance, self.order, &window);
        Box::new(ShFit { e, basis: ShBasis::new(self.order) })
    }
}
