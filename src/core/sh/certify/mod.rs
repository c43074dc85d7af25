//! The certified minimum of an SH expansion over the whole sphere.
//!
//! "Is the irradiance ever negative?" cannot be answered by looking at
//! samples: a narrow negative lobe of E_L slips between any fixed set of
//! directions (a 2° disc over a faint sky rings to −3·10⁻⁴ of its peak
//! between the directions of a 68×136 grid). This module answers it with a
//! proof instead: a value that E_L reaches, a direction where it reaches it,
//! and a lower bound that E_L provably never goes below.
//!
//! # Why a bound exists: E_L is a polynomial of degree L
//!
//! Restrict an expansion f = Σ_{l ≤ L} f_l to any great circle,
//! c(σ) = p cos σ + u sin σ. Each band f_l is a homogeneous polynomial of
//! degree l in (x, y, z), and x, y, z are linear in (cos σ, sin σ), so
//! f_l(c(σ)) is a trigonometric polynomial of degree ≤ l. Bernstein's
//! inequality for trigonometric polynomials gives |d^k/dσ^k f_l(c(σ))| ≤
//! l^k · max |f_l|, and by Cauchy–Schwarz with the addition theorem
//! (Σ_m Y_lm(ω)² = (2l+1)/4π), max |f_l| ≤ sqrt((2l+1)/4π) · ‖c_l‖, where
//! ‖c_l‖² = Σ_m c_lm². So along every great circle
//!
//! ```text
//! |g'''(σ)| ≤ K₃ = Σ_l l³ · sqrt((2l+1)/4π) · ‖c_l‖,
//! ```
//!
//! a per-band form of the classical ‖∇_S f‖ ≤ L‖f‖ (Bernstein's inequality
//! for spherical polynomials) that is far tighter for irradiance, whose bands
//! fall like Â_l ∝ l^(−5/2).
//!
//! # The certificate: Taylor on every cell, branch and bound
//!
//! The sphere is cut into latitude–longitude cells. At a cell's centre p the
//! value, the gradient g and the Hessian H of f in the gnomonic chart at p
//! (whose straight lines through p are the great circles through p, so g and
//! H are the first and second derivatives along them) are computed exactly
//! with second-order jets carried through the same recurrence as
//! [`super::ShBasis`]. Every point q of a cell of geodesic radius δ lies on a
//! great circle through p at arc σ ≤ δ, and Taylor's theorem with the bound
//! above gives
//!
//! ```text
//! f(q) ≥ f(p) + min_{|v|≤δ} (g·v + ½ vᵀHv) − K₃ δ³ / 6,
//! ```
//!
//! the quadratic part bounded on the square around the disc aligned with
//! H's eigenvectors (exact across a valley, which matters: a sun's ring of
//! negative irradiance is a valley along a whole circle). A cell whose bound is not above the best value found (less the
//! tolerance) is split in four, and so on. The lowest samples are refined by
//! Newton's method on the sphere first, so the best value is the true local
//! minimum to round-off and most cells are discarded at once. When no cell is
//! left, every point of the sphere is covered by a cell whose bound is at
//! least `lower_bound`, so min f ≥ `lower_bound`, and min f ≤ `value`
//! because f(`direction`) = `value`. [`CERTIFIED_TOLERANCE`] states how close
//! the two are. Round-off in the evaluation (≈ 10⁻¹⁵ of the coefficients'
//! size) is subtracted from every bound as well.
//!
//! The cost is small for an isolated minimum (a few cells per level) and
//! largest for a minimum on a whole circle (a sun's ring of negative
//! irradiance is one), where cells line the ring at the size that makes
//! K₃ δ³/6 smaller than the tolerance.

mod jet;

use super::{band_and_m, coefficient_count, direction, order_of};
use jet::{Evaluator, Jet, angle, normalize, tangent_frame};
use std::f64::consts::PI;

/// Relative tolerance of [`certified_minimum`]: the reported minimum is at
/// most this fraction of the largest value the expansion takes above its
/// true minimum (for irradiance: 10⁻⁹ of max E).
pub const CERTIFIED_TOLERANCE: f64 = 1e-9;

/// Most cells one minimum search evaluates before it stops and reports the
/// lower bound it has proved so far (`lower_bound` then says how far that is).
const MAX_CELLS: usize = 4_000_000;

/// Most cells one sign decision evaluates before it answers
/// [`Sign::Undecided`] (a minimum within about 10⁻⁶ of zero on a whole
/// circle): the window searches treat that as negative and move on.
const MAX_SIGN_CELLS: usize = 20_000;

/// Where a minimum is and how sure we are of it, per channel (R, G, B).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CertifiedMinimum {
    /// The smallest value found: f(`direction`) = `value`, so the true
    /// minimum is at most this.
    pub value: [f64; 3],
    /// Where each channel's `value` is reached (unit vector, probe frame).
    pub direction: [[f64; 3]; 3],
    /// Proved: f ≥ `lower_bound` everywhere on the sphere.
    pub lower_bound: [f64; 3],
    /// The largest value sampled, the scale of the tolerance.
    pub max_sampled: [f64; 3],
    /// How many cells the search evaluated (its cost).
    pub cells: usize,
}

impl CertifiedMinimum {
    /// The smallest `value` over the channels.
    pub fn min(&self) -> f64 {
        self.value.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// `value − lower_bound` per channel: the width of the certificate.
    pub fn gap(&self) -> [f64; 3] {
        std::array::from_fn(|ch| self.value[ch] - self.lower_bound[ch])
    }
}

/// The outcome of [`certify_non_negative`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sign {
    /// Proved: every channel is ≥ 0 everywhere (with the smallest bound proved).
    NonNegative { lower_bound: f64 },
    /// Found: channel `channel` is `value` < 0 at `direction`.
    Negative { channel: usize, value: f64, direction: [f64; 3] },
    /// Neither could be shown within the cell budget (the minimum is within
    /// about 10⁻⁶ of zero); callers treat it as negative. The lowest value
    /// seen, channel `channel` = `value` at `direction`, is where to look.
    Undecided { channel: usize, value: f64, direction: [f64; 3] },
}

/// The certified minimum of Σ_k c_k Y_k over the sphere, per channel
/// (coefficients in k order; any order).
pub fn certified_minimum(coefficients: &[[f64; 3]]) -> CertifiedMinimum {
    let order = order_of(coefficients).unwrap_or(0);
    let unit = vec![1.0; order + 1];
    Certifier::new(coefficients).minimum(&unit)
}

/// Proves that every channel of Σ_k c_k Y_k is non-negative on the whole
/// sphere, or finds a direction where one is negative.
pub fn certify_non_negative(coefficients: &[[f64; 3]]) -> Sign {
    let order = order_of(coefficients).unwrap_or(0);
    let unit = vec![1.0; order + 1];
    Certifier::new(coefficients).sign(&unit)
}

/// A latitude–longitude cell.
#[derive(Clone, Copy, Debug)]
struct Cell {
    theta: [f64; 2],
    phi: [f64; 2],
}

impl Cell {
    fn centre(&self) -> [f64; 3] {
        direction(0.5 * (self.theta[0] + self.theta[1]), 0.5 * (self.phi[0] + self.phi[1]))
    }

    /// Geodesic radius about the centre: the farthest corner (for cells
    /// narrower than a half-turn the distance to the centre grows along
    /// every edge towards its ends), with a margin for round-off.
    fn radius(&self, centre: [f64; 3]) -> f64 {
        let mut r: f64 = 0.0;
        for &t in &self.theta {
            for &f in &self.phi {
                r = r.max(angle(centre, direction(t, f)));
            }
        }
        r * (1.0 + 1e-9) + 1e-15
    }

    fn split(&self) -> [Cell; 4] {
        let tm = 0.5 * (self.theta[0] + self.theta[1]);
        let fm = 0.5 * (self.phi[0] + self.phi[1]);
        [
            Cell { theta: [self.theta[0], tm], phi: [self.phi[0], fm] },
            Cell { theta: [self.theta[0], tm], phi: [fm, self.phi[1]] },
            Cell { theta: [tm, self.theta[1]], phi: [self.phi[0], fm] },
            Cell { theta: [tm, self.theta[1]], phi: [fm, self.phi[1]] },
        ]
    }
}

/// The lowest value of `jet` over a cell of radius δ (see the module docs):
/// the quadratic model g·v + ½vᵀHv is bounded below on the disc |v| ≤ δ by
/// its minimum on the enclosing square aligned with H's eigenvectors, where
/// it separates into two one-dimensional quadratics; then the cubic
/// remainder.
fn cell_bound(jet: &Jet, delta: f64, k3: f64) -> f64 {
    let mean = 0.5 * (jet.d11 + jet.d22);
    let half_diff = 0.5 * (jet.d11 - jet.d22);
    let radius = (half_diff * half_diff + jet.d12 * jet.d12).sqrt();
    let psi = 0.5 * jet.d12.atan2(half_diff);
    let (s, c) = psi.sin_cos();
    let along_big = jet.d1 * c + jet.d2 * s;
    let along_small = -jet.d1 * s + jet.d2 * c;
    let quadratic =
        segment_minimum(along_big, mean + radius, delta) + segment_minimum(along_small, mean - radius, delta);
    jet.v + quadratic - k3 * delta * delta * delta / 6.0
}

/// min of g·x + ½λx² over |x| ≤ δ.
fn segment_minimum(g: f64, lambda: f64, delta: f64) -> f64 {
    if lambda > 0.0 && g.abs() < lambda * delta {
        -g * g / (2.0 * lambda)
    } else {
        -g.abs() * delta + 0.5 * lambda * delta * delta
    }
}

/// Rows of the first grid of cells: fine enough that the cubic term of the
/// bound is small on it, coarse enough to be cheap.
fn initial_rows(order: usize) -> usize {
    (2 * order + 4).max(8)
}

/// A banded expansion f_w = Σ_l w_l f_l, prepared once (its band jets at
/// the cells of the first grid) and certified for any band weights w:
/// the auto, Sloan and optimal windows search over w with it.
#[derive(Debug)]
pub struct Certifier {
    coefficients: Vec<[f64; 3]>,
    evaluator: Evaluator,
    cells: Vec<(Cell, [f64; 3], f64)>,
    /// `band_jets[cell][l][ch]`.
    band_jets: Vec<Vec<[Jet; 3]>>,
    /// sqrt((2l+1)/4π) · ‖c_l‖ per band and channel: the bound on |f_l|.
    band_bound: Vec<[f64; 3]>,
}

/// What one search is asked to decide.
#[derive(Clone, Copy, PartialEq)]
enum Goal {
    Minimum,
    Sign,
}

impl Certifier {
    /// Prepares `coefficients` (k order).
    pub fn new(coefficients: &[[f64; 3]]) -> Certifier {
        let order = order_of(coefficients).unwrap_or(0);
        let coefficients: Vec<[f64; 3]> =
            (0..coefficient_count(order)).map(|k| coefficients.get(k).copied().unwrap_or([0.0; 3])).collect();
        let evaluator = Evaluator::new(order);
        let rows = initial_rows(order);
        let cols = 2 * rows;
        let mut cells = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                let cell = Cell {
                    theta: [PI * i as f64 / rows as f64, PI * (i + 1) as f64 / rows as f64],
                    phi: [2.0 * PI * j as f64 / cols as f64, 2.0 * PI * (j + 1) as f64 / cols as f64],
                };
                let p = cell.centre();
                cells.push((cell, p, cell.radius(p)));
            }
        }
        let band_jets = cells
            .iter()
            .map(|(_, p, _)| {
                let mut out = vec![[Jet::default(); 3]; order + 1];
                evaluator.band_jets(&coefficients, *p, &mut out);
                out
            })
            .collect();
        let mut band_bound = vec![[0.0; 3]; order + 1];
        for (k, c) in coefficients.iter().enumerate() {
            let (l, _) = band_and_m(k);
            for ch in 0..3 {
                band_bound[l][ch] += c[ch] * c[ch];
            }
        }
        for (l, b) in band_bound.iter_mut().enumerate() {
            let norm = ((2 * l + 1) as f64 / (4.0 * PI)).sqrt();
            *b = b.map(|v| v.sqrt() * norm);
        }
        Certifier { coefficients, evaluator, cells, band_jets, band_bound }
    }

    /// The order of the prepared expansion.
    pub fn order(&self) -> usize {
        self.evaluator.order()
    }

    /// Per band l and channel: a bound on max |f_l| over the sphere.
    pub fn band_bound(&self) -> &[[f64; 3]] {
        &self.band_bound
    }

    /// Values of each band at one direction, `out[l][ch]` (the linear
    /// constraint a direction puts on band weights).
    pub fn band_values(&self, d: [f64; 3]) -> Vec<[f64; 3]> {
        let mut out = vec![[Jet::default(); 3]; self.order() + 1];
        self.evaluator.band_jets(&self.coefficients, d, &mut out);
        out.iter().map(|b| b.map(|j| j.v)).collect()
    }

    /// The values of each band at the centres of the first grid of cells
    /// (directions, band values): a good first set of constraints.
    pub fn grid_band_values(&self) -> impl Iterator<Item = ([f64; 3], Vec<[f64; 3]>)> + '_ {
        self.cells.iter().zip(&self.band_jets).map(|((_, p, _), b)| (*p, b.iter().map(|c| c.map(|j| j.v)).collect()))
    }

    /// The certified minimum of f_w per channel ([`CERTIFIED_TOLERANCE`]).
    pub fn minimum(&self, weights: &[f64]) -> CertifiedMinimum {
        self.search(weights, Goal::Minimum).0
    }

    /// Proves f_w ≥ 0 in every channel, or finds where it is not.
    pub fn sign(&self, weights: &[f64]) -> Sign {
        self.search(weights, Goal::Sign).1
    }

    fn weighted_coefficients(&self, weights: &[f64]) -> Vec<[f64; 3]> {
        self.coefficients
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let w = weights.get(band_and_m(k).0).copied().unwrap_or(0.0);
                c.map(|v| v * w)
            })
            .collect()
    }

    fn combine(&self, bands: &[[Jet; 3]], weights: &[f64]) -> [Jet; 3] {
        let mut out = [Jet::default(); 3];
        for (l, b) in bands.iter().enumerate() {
            let w = weights.get(l).copied().unwrap_or(0.0);
            if w != 0.0 {
                for ch in 0..3 {
                    out[ch].add_scaled(b[ch], w);
                }
            }
        }
        out
    }

    fn search(&self, weights: &[f64], goal: Goal) -> (CertifiedMinimum, Sign) {
        let order = self.order();
        let mut k3 = [0.0; 3];
        let mut size = [0.0; 3];
        for (l, b) in self.band_bound.iter().enumerate() {
            let w = weights.get(l).copied().unwrap_or(0.0).abs();
            for ch in 0..3 {
                k3[ch] += w * (l as f64).powi(3) * b[ch];
                size[ch] += w * b[ch];
            }
        }
        // Round-off of one evaluation: far below the tolerance, but a bound
        // is only a proof if it covers it.
        let roundoff = size.map(|s| 64.0 * f64::EPSILON * s * (order + 1) as f64);
        let mut best = [f64::INFINITY; 3];
        let mut best_dir = [[0.0, 0.0, 1.0]; 3];
        let mut max_sampled = [f64::NEG_INFINITY; 3];
        let first: Vec<[Jet; 3]> = self.band_jets.iter().map(|b| self.combine(b, weights)).collect();
        for (jets, (_, p, _)) in first.iter().zip(&self.cells) {
            for ch in 0..3 {
                if jets[ch].v < best[ch] {
                    best[ch] = jets[ch].v;
                    best_dir[ch] = *p;
                }
                max_sampled[ch] = max_sampled[ch].max(jets[ch].v);
            }
        }
        let windowed = self.weighted_coefficients(weights);
        // Newton from the lowest few samples of each channel.
        for ch in 0..3 {
            let mut order_of_cells: Vec<usize> = (0..first.len()).collect();
            order_of_cells.sort_by(|&a, &b| first[a][ch].v.total_cmp(&first[b][ch].v));
            for &i in order_of_cells.iter().take(4) {
                let (v, d) = self.refine(&windowed, self.cells[i].1, ch);
                if v < best[ch] {
                    best[ch] = v;
                    best_dir[ch] = d;
                }
            }
        }
        let scale = std::array::from_fn::<f64, 3, _>(|ch| {
            if max_sampled[ch] > 0.0 { max_sampled[ch] } else { best[ch].abs().max(max_sampled[ch].abs()) }
        });
        let tolerance = scale.map(|s| CERTIFIED_TOLERANCE * s);
        let negative = |best: &[f64; 3], best_dir: &[[f64; 3]; 3]| {
            (0..3).filter(|&ch| best[ch] < 0.0).min_by(|&a, &b| best[a].total_cmp(&best[b])).map(|ch| Sign::Negative {
                channel: ch,
                value: best[ch],
                direction: best_dir[ch],
            })
        };
        let result = |best: [f64; 3], best_dir, lower: [f64; 3], cells| CertifiedMinimum {
            value: best,
            direction: best_dir,
            lower_bound: std::array::from_fn(|ch| lower[ch].min(best[ch])),
            max_sampled,
            cells,
        };
        if goal == Goal::Sign
            && let Some(sign) = negative(&best, &best_dir)
        {
            return (result(best, best_dir, [f64::NEG_INFINITY; 3], first.len()), sign);
        }
        let prune = |ch: usize, bound: f64, best: &[f64; 3]| match goal {
            Goal::Minimum => bound >= best[ch] - tolerance[ch],
            Goal::Sign => bound >= 0.0,
        };
        let mut lower = [f64::INFINITY; 3];
        let mut stack: Vec<(Cell, [bool; 3])> = Vec::new();
        for (jets, (cell, _, delta)) in first.iter().zip(&self.cells) {
            let mut active = [false; 3];
            for ch in 0..3 {
                let bound = cell_bound(&jets[ch], *delta, k3[ch]) - roundoff[ch];
                if prune(ch, bound, &best) {
                    lower[ch] = lower[ch].min(bound);
                } else {
                    active[ch] = true;
                }
            }
            if active.iter().any(|&a| a) {
                stack.push((*cell, active));
            }
        }
        let mut cells = first.len();
        let mut bands = vec![[Jet::default(); 3]; order + 1];
        let unit: Vec<f64> = vec![1.0; order + 1];
        while let Some((cell, active)) = stack.pop() {
            if cells >= if goal == Goal::Sign { MAX_SIGN_CELLS } else { MAX_CELLS } {
                // Out of budget: what is left is only bounded, not resolved.
                let p = cell.centre();
                self.evaluator.band_jets(&windowed, p, &mut bands);
                let jets = self.combine(&bands, &unit);
                let delta = cell.radius(p);
                for ch in (0..3).filter(|&ch| active[ch]) {
                    lower[ch] = lower[ch].min(cell_bound(&jets[ch], delta, k3[ch]) - roundoff[ch]);
                }
                if goal == Goal::Sign {
                    let ch = (0..3).min_by(|&a, &b| best[a].total_cmp(&best[b])).unwrap_or(0);
                    let sign = Sign::Undecided { channel: ch, value: best[ch], direction: best_dir[ch] };
                    return (result(best, best_dir, lower, cells), sign);
                }
                continue;
            }
            for child in cell.split() {
                let p = child.centre();
                self.evaluator.band_jets(&windowed, p, &mut bands);
                let jets = self.combine(&bands, &unit);
                cells += 1;
                let delta = child.radius(p);
                let mut next = [false; 3];
                for ch in (0..3).filter(|&ch| active[ch]) {
                    if jets[ch].v < best[ch] {
                        best[ch] = jets[ch].v;
                        best_dir[ch] = p;
                        if goal == Goal::Sign && best[ch] < 0.0 {
                            let (v, d) = self.refine(&windowed, p, ch);
                            if v < best[ch] {
                                best[ch] = v;
                                best_dir[ch] = d;
                            }
                            let sign = negative(&best, &best_dir).unwrap_or(Sign::Undecided {
                                channel: ch,
                                value: best[ch],
                                direction: best_dir[ch],
                            });
                            return (result(best, best_dir, [f64::NEG_INFINITY; 3], cells), sign);
                        }
                    }
                    let bound = cell_bound(&jets[ch], delta, k3[ch]) - roundoff[ch];
                    if prune(ch, bound, &best) {
                        lower[ch] = lower[ch].min(bound);
                    } else if delta < 1e-12 {
                        // Below round-off in position: nothing finer to learn.
                        lower[ch] = lower[ch].min(bound);
                    } else {
                        next[ch] = true;
                    }
                }
                if next.iter().any(|&a| a) {
                    stack.push((child, next));
                }
            }
        }
        let found = result(best, best_dir, lower, cells);
        let sign = negative(&best, &best_dir).unwrap_or(Sign::NonNegative {
            lower_bound: found.lower_bound.iter().copied().fold(f64::INFINITY, f64::min),
        });
        (found, sign)
    }

    /// Newton's method on the sphere for channel `ch` from `p`: the local
    /// minimum's value and direction (never worse than the start).
    fn refine(&self, coefficients: &[[f64; 3]], start: [f64; 3], ch: usize) -> (f64, [f64; 3]) {
        let order = self.order();
        let mut bands = vec![[Jet::default(); 3]; order + 1];
        let unit = vec![1.0; order + 1];
        let mut jet_at = |p: [f64; 3]| {
            self.evaluator.band_jets(coefficients, p, &mut bands);
            self.combine(&bands, &unit)[ch]
        };
        let mut p = start;
        let mut jet = jet_at(p);
        for _ in 0..40 {
            let (e1, e2) = tangent_frame(p);
            let det = jet.d11 * jet.d22 - jet.d12 * jet.d12;
            let (mut s, mut t) = if jet.d11 > 0.0 && det > 0.0 {
                (-(jet.d22 * jet.d1 - jet.d12 * jet.d2) / det, -(jet.d11 * jet.d2 - jet.d12 * jet.d1) / det)
            } else {
                // Not convex here: a gradient step of a tenth of a radian at most.
                let g = (jet.d1 * jet.d1 + jet.d2 * jet.d2).sqrt();
                if g == 0.0 {
                    break;
                }
                let h = 0.1 / g;
                (-jet.d1 * h, -jet.d2 * h)
            };
            let step = (s * s + t * t).sqrt();
            if step > 0.25 {
                s *= 0.25 / step;
                t *= 0.25 / step;
            }
            let mut accepted = false;
            for _ in 0..30 {
                let q = normalize([
                    p[0] + s * e1[0] + t * e2[0],
                    p[1] + s * e1[1] + t * e2[1],
                    p[2] + s * e1[2] + t * e2[2],
                ]);
                let next = jet_at(q);
                if next.v <= jet.v {
                    accepted = next.v < jet.v || step < 1e-15;
                    p = q;
                    jet = next;
                    break;
                }
                s *= 0.5;
                t *= 0.5;
            }
            if !accepted || step < 1e-13 {
                break;
            }
        }
        (jet.v, p)
    }
}
