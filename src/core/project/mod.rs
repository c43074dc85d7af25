//! Projection of a probe onto SH: L_lm = ∫ L(ω) Y_lm(ω) dω as a weighted
//! sum over texels, Σ L(texel) Y_lm(dir) Δω (docs/errata.md item 2: over the whole
//! sphere, θ ∈ [0, π]).
//!
//! Three paths compute the same sum:
//!
//! * [`project_generic`]: every texel of any layout, O(S·L²). The obviously
//!   right one, kept for every layout and as the reference for tests.
//! * [`project_separable`]: equirect maps only. Every texel of a row shares
//!   θ and Δω, and Y_lm = P̄_lm(θ)·{cos mφ, sin mφ}, so the sum splits into a
//!   DFT of each row in φ (m ≤ L) followed by a Legendre sum in θ:
//!   O(H·W·L + H·L²) instead of O(H·W·L²). Rows are folded by the φ grid's
//!   symmetries and mirrored row pairs share one Legendre evaluation
//!   ([`fast`]), all in f64.
//! * [`project_separable_f32`]: the same folded sums with f32 rows and
//!   tables (twice the SIMD width), f64 sums over rows: within 1e-6 of the
//!   f64 path, and a real FFT per row at high orders.
//!
//! All accumulate per-row results in f64 and weight each texel by its exact
//! solid angle ([`crate::probe::Geometry::texel_solid_angle`]).
//! [`project_generic_f32`] does the per-texel work in f32 with compensated
//! (Kahan) sums: what a GPU would do.

mod fast;

pub use fast::{FFT_FROM_ORDER, RowTransform, project_separable_f32, project_separable_f32_with, row_transform_for};

use crate::parallel;
use crate::probe::{Layout, Probe};
use crate::sh::{Coefficients, ShBasis, coefficient_count, index};

/// Projects with the fastest exact path for the probe's layout: the folded
/// separable sums for equirect maps (f64, exact to round-off), the
/// per-texel sum otherwise.
pub fn project(probe: &Probe, order: usize) -> Coefficients {
    match probe.layout() {
        Layout::Equirect => project_separable(probe, order),
        _ => project_generic(probe, order),
    }
}

/// Projects with the fastest exact path: the f32 SIMD separable sums with
/// f64 accumulation for equirect maps (within 1e-6 of [`project`], see
/// `tests/core/project/fast.rs`), [`project`] otherwise.
pub fn project_fast(probe: &Probe, order: usize) -> Coefficients {
    match probe.layout() {
        Layout::Equirect => project_separable_f32(probe, order),
        _ => project(probe, order),
    }
}

/// The SIMD instruction set the projection's loops run with on this CPU
/// ([`crate::platform::simd_level`]).
pub fn simd_level() -> &'static str {
    crate::platform::simd_level()
}

fn add_into(mut a: Vec<[f64; 3]>, b: Vec<[f64; 3]>) -> Vec<[f64; 3]> {
    for (x, y) in a.iter_mut().zip(b) {
        for ch in 0..3 {
            x[ch] += y[ch];
        }
    }
    a
}

/// Per-texel projection for any layout, accumulated in f64.
pub fn project_generic(probe: &Probe, order: usize) -> Coefficients {
    let n = coefficient_count(order);
    let basis = ShBasis::<f64>::new(order);
    let g = probe.geometry;
    parallel::map_reduce(
        g.height,
        || (vec![[0.0f64; 3]; n], vec![0.0f64; n]),
        |(acc, y), row| {
            for col in 0..g.width {
                let Some(d) = g.texel_direction(row, col) else {
                    continue;
                };
                let weight = g.texel_solid_angle(row, col);
                let texel = probe.texel(row, col);
                if weight == 0.0 || texel == [0.0; 3] {
                    continue;
                }
                basis.eval(d, y);
                let wl = texel.map(|v| v as f64 * weight);
                for (a, &yk) in acc.iter_mut().zip(y.iter()) {
                    a[0] += wl[0] * yk;
                    a[1] += wl[1] * yk;
                    a[2] += wl[2] * yk;
                }
            }
        },
        |(a, ya), (b, _)| (add_into(a, b), ya),
    )
    .0
}

/// Kahan–compensated f32 accumulator.
#[derive(Clone, Copy, Default)]
struct Compensated {
    sum: f32,
    carry: f32,
}

impl Compensated {
    #[inline]
    fn add(&mut self, v: f32) {
        let y = v - self.carry;
        let t = self.sum + y;
        self.carry = (t - self.sum) - y;
        self.sum = t;
    }
}

/// Per-texel projection in f32 arithmetic (f32 basis, f32 products) with
/// compensated f32 sums per chunk of rows. Chunk results are combined in
/// f64 (64 of them, so that step adds no measurable error).
pub fn project_generic_f32(probe: &Probe, order: usize) -> Coefficients {
    let n = coefficient_count(order);
    let basis = ShBasis::<f32>::new(order);
    let g = probe.geometry;
    let partial = parallel::map_reduce(
        g.height,
        || (vec![[Compensated::default(); 3]; n], vec![0.0f32; n]),
        |(acc, y), row| {
            for col in 0..g.width {
                let Some(d) = g.texel_direction(row, col) else {
                    continue;
                };
                let weight = g.texel_solid_angle(row, col) as f32;
                let texel = probe.texel(row, col);
                if weight == 0.0 || texel == [0.0; 3] {
                    continue;
                }
                basis.eval(d.map(|v| v as f32), y);
                let wl = texel.map(|v| v * weight);
                for (a, &yk) in acc.iter_mut().zip(y.iter()) {
                    a[0].add(wl[0] * yk);
                    a[1].add(wl[1] * yk);
                    a[2].add(wl[2] * yk);
                }
            }
        },
        |(a, ya), (b, _)| {
            // Keep the partial sums exact: fold b into a in f64 by storing
            // the f64 sum back as a (sum, carry) pair of f32.
            let merged = a
                .iter()
                .zip(b.iter())
                .map(|(x, y)| {
                    std::array::from_fn(|ch| {
                        let v = x[ch].sum as f64 - x[ch].carry as f64 + y[ch].sum as f64 - y[ch].carry as f64;
                        let hi = v as f32;
                        Compensated { sum: hi, carry: -((v - hi as f64) as f32) }
                    })
                })
                .collect();
            (merged, ya)
        },
    );
    partial.0.iter().map(|c| c.map(|a| a.sum as f64 - a.carry as f64)).collect()
}

/// Separable projection of an equirect probe: per-row DFT in φ for m ≤ L,
/// then the normalised Legendre sums in θ, in f64 (rows folded and paired,
/// see [`fast`]; widths not divisible by 4 take [`project_separable_rows`]).
/// Falls back to [`project_generic`] for other layouts.
pub fn project_separable(probe: &Probe, order: usize) -> Coefficients {
    let g = probe.geometry;
    if g.layout != Layout::Equirect {
        return project_generic(probe, order);
    }
    if !g.width.is_multiple_of(4) {
        return project_separable_rows(probe, order);
    }
    fast::project_folded::<f64>(probe, order, RowTransform::Dft)
}

/// The separable sum row by row, unfolded (one DFT over the full width of
/// each row, one Legendre evaluation per row): the plain version of
/// [`project_separable`], for any width, and its reference in tests.
pub fn project_separable_rows(probe: &Probe, order: usize) -> Coefficients {
    let g = probe.geometry;
    if g.layout != Layout::Equirect {
        return project_generic(probe, order);
    }
    let (w, h) = (g.width, g.height);
    let n = coefficient_count(order);
    let m_count = order + 1;
    // cos(mφ_j), sin(mφ_j) for every column, computed once.
    let mut cos_table = vec![0.0f64; m_count * w];
    let mut sin_table = vec![0.0f64; m_count * w];
    for j in 0..w {
        let phi = crate::sh::grid_phi(j, w);
        for m in 0..m_count {
            let (s, c) = (m as f64 * phi).sin_cos();
            cos_table[m * w + j] = c;
            sin_table[m * w + j] = s;
        }
    }
    let basis = ShBasis::<f64>::new(order);
    parallel::map_reduce(
        h,
        || (vec![[0.0f64; 3]; n], vec![0.0f64; n], vec![[0.0f64; 3]; w]),
        |(acc, legendre, row_pixels), row| {
            let weight = g.texel_solid_angle(row, 0);
            let mut any = false;
            for (dst, src) in row_pixels.iter_mut().zip(&probe.pixels[row * w..(row + 1) * w]) {
                *dst = src.map(|v| v as f64);
                any |= *src != [0.0; 3];
            }
            if !any {
                return;
            }
            // Fourier coefficients of this row.
            let mut a = vec![[0.0f64; 3]; m_count];
            let mut b = vec![[0.0f64; 3]; m_count];
            for m in 0..m_count {
                let (ct, st) = (&cos_table[m * w..(m + 1) * w], &sin_table[m * w..(m + 1) * w]);
                let (mut ar, mut ag, mut ab, mut br, mut bg, mut bb) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
                for ((p, &c), &s) in row_pixels.iter().zip(ct).zip(st) {
                    ar += p[0] * c;
                    ag += p[1] * c;
                    ab += p[2] * c;
                    br += p[0] * s;
                    bg += p[1] * s;
                    bb += p[2] * s;
                }
                a[m] = [ar, ag, ab];
                b[m] = [br, bg, bb];
            }
            // Y_lm(θ, 0) at φ = 0 is the Legendre factor (with sin^m θ and
            // the real-basis √2) for m ≥ 0: reuse the one basis evaluator.
            let theta = crate::sh::grid_theta(row, h);
            basis.eval([theta.sin(), 0.0, theta.cos()], legendre);
            for l in 0..=order {
                for m in 0..=l {
                    let p = legendre[index(l, m as i32)] * weight;
                    let k = index(l, m as i32);
                    for ch in 0..3 {
                        acc[k][ch] += p * a[m][ch];
                    }
                    if m > 0 {
                        let k = index(l, -(m as i32));
                        for ch in 0..3 {
                            acc[k][ch] += p * b[m][ch];
                        }
                    }
                }
            }
        },
        |(a, l, r), (b, _, _)| (add_into(a, b), l, r),
    )
    .0
}

/// The projection's weights for one basis function, Y_lm(texel)·Δω per
/// texel (0 outside a disc or cross), row-major like the probe: the
/// "basisfunc_lm[pixel]" of the lecture's weighted sum.
pub fn weight_image(probe: &Probe, l: usize, m: i32) -> Vec<f64> {
    let g = probe.geometry;
    let basis = ShBasis::<f64>::new(l);
    let mut y = vec![0.0; basis.len()];
    let k = index(l, m);
    let mut out = vec![0.0; g.width * g.height];
    for row in 0..g.height {
        for col in 0..g.width {
            if let Some(d) = g.texel_direction(row, col) {
                basis.eval(d, &mut y);
                out[row * g.width + col] = y[k] * g.texel_solid_angle(row, col);
            }
        }
    }
    out
}

/// The weighted sum L_lm = Σ L(texel)·Y_lm·Δω built up row by row: entry r
/// is the sum over rows 0..=r, so the last entry is the coefficient.
pub fn row_partial_sums(probe: &Probe, weights: &[f64]) -> Vec<[f64; 3]> {
    let g = probe.geometry;
    let mut sum = [0.0f64; 3];
    (0..g.height)
        .map(|row| {
            for col in 0..g.width {
                let w = weights[row * g.width + col];
                let t = probe.texel(row, col);
                for ch in 0..3 {
                    sum[ch] += w * t[ch] as f64;
                }
            }
            sum
        })
        .collect()
}
