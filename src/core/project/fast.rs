//! The separable projection at memory speed: f32 rows, SIMD, f64 sums.
//!
//! The same sum as [`super::project_separable`] (a DFT of each row in φ,
//! then Legendre sums in θ), arranged so that the CPU streams the probe
//! once:
//!
//! * **Folded rows.** Every row shares the φ grid φ_j = 2π(j+½)/W, which is
//!   symmetric about φ = π (φ_{W−1−j} = 2π − φ_j) and about φ = π/2
//!   (φ_{W/2−1−j} = π − φ_j). cos mφ is even and sin mφ odd about π, and
//!   about π/2 both pick up (−1)^m, so the four texels j, W−1−j, W/2−1−j and
//!   W/2+j fold into four sums and differences that each feed a quarter of
//!   the coefficients: A_m = Σ x_j cos mφ_j and B_m = Σ x_j sin mφ_j cost W/4
//!   products each instead of W.
//! * **Channel-planar f32, SIMD.** The folded quarter rows are stored one
//!   channel after another, padded to [`LANES`], and the per-m dot products
//!   run on pulp's SIMD vectors: [`pulp::Arch`] picks AVX2/FMA (or AVX-512)
//!   at run time, so one binary runs on any x86-64 and uses what the CPU
//!   has; the wasm build uses simd128 (`.cargo/config.toml`).
//! * **A real FFT per row for high orders.** The direct DFT costs
//!   (L+1)·W/2 products per channel and row; a real FFT costs about
//!   (W/2)·log₂W whatever L is, so above [`FFT_FROM_ORDER`] each row goes
//!   through `realfft` instead (natively; the crossover is measured by
//!   `shlab bench`).
//! * **Mirrored row pairs.** Rows i and H−1−i have θ and π−θ, and
//!   P̄_lm(−z) = (−1)^(l+m) P̄_lm(z): one Legendre evaluation serves both
//!   rows, applied to the sum (l+m even) or difference (odd) of their
//!   weighted Fourier coefficients.
//! * **f64 where it matters.** Each row's Fourier coefficients are f32 dot
//!   products over W/4 terms split over the SIMD lanes; they are converted to f64
//!   before the Legendre sums and every per-row result is accumulated in
//!   f64, so the total stays within 1e-6 of the f64 path.

use crate::parallel;
use crate::probe::{Layout, Probe};
use crate::sh::{Coefficients, ShBasis, coefficient_count, grid_phi, grid_theta, index};

/// The element type of the folded rows and tables: f32 (twice the SIMD
/// width) or f64 (the reference accuracy).
pub trait Sample: crate::platform::FftNum + Default + std::ops::AddAssign {
    fn of_f32(v: f32) -> Self;
    fn of_f64(v: f64) -> Self;
    fn widened(self) -> f64;
    /// The six dot products of [`dot6`] in this type's SIMD vectors.
    fn dot6<S: pulp::Simd>(simd: S, cos: &[Self], sin: &[Self], a: [&[Self]; 3], b: [&[Self]; 3]) -> [f64; 6];
}

impl Sample for f32 {
    #[inline(always)]
    fn of_f32(v: f32) -> Self {
        v
    }
    #[inline(always)]
    fn of_f64(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn widened(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn dot6<S: pulp::Simd>(simd: S, cos: &[f32], sin: &[f32], a: [&[f32]; 3], b: [&[f32]; 3]) -> [f64; 6] {
        dot6_with(
            [cos, sin],
            a,
            b,
            S::as_simd_f32s,
            || simd.splat_f32s(0.0),
            |x, y, acc| simd.mul_add_e_f32s(x, y, acc),
            |v| simd.reduce_sum_f32s(v) as f64,
        )
    }
}

impl Sample for f64 {
    #[inline(always)]
    fn of_f32(v: f32) -> Self {
        v as f64
    }
    #[inline(always)]
    fn of_f64(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn widened(self) -> f64 {
        self
    }
    #[inline(always)]
    fn dot6<S: pulp::Simd>(simd: S, cos: &[f64], sin: &[f64], a: [&[f64]; 3], b: [&[f64]; 3]) -> [f64; 6] {
        dot6_with(
            [cos, sin],
            a,
            b,
            S::as_simd_f64s,
            || simd.splat_f64s(0.0),
            |x, y, acc| simd.mul_add_e_f64s(x, y, acc),
            |v| simd.reduce_sum_f64s(v),
        )
    }
}

/// Rows and tables are padded to a multiple of this many elements: one
/// AVX-512 register of f32 (two AVX, four SSE/NEON/simd128), so the SIMD
/// loops never need a tail.
const LANES: usize = 16;

/// From this order on, rows go through a real FFT instead of the direct
/// (folded) DFT: measured with `shlab bench` (the folded DFT costs
/// (L+1)·W/2 products per channel, the FFT about 2.5·W·log₂W flops).
pub const FFT_FROM_ORDER: usize = 64;

/// Which per-row transform [`project_separable_f32_with`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowTransform {
    /// The folded direct DFT for m ≤ L (best at low orders).
    Dft,
    /// A real FFT of each row (natively; falls back to the DFT in wasm).
    Fft,
}

/// The transform [`project_separable_f32`] picks for `order` on rows of
/// `width` texels.
pub fn row_transform_for(order: usize, width: usize) -> RowTransform {
    if order >= FFT_FROM_ORDER && order < width / 2 && crate::platform::HAS_FFT {
        RowTransform::Fft
    } else {
        RowTransform::Dft
    }
}

/// Separable projection of an equirect probe with f32 rows and SIMD (see
/// the module docs); other layouts, and widths not divisible by 4, take
/// the f64 path.
pub fn project_separable_f32(probe: &Probe, order: usize) -> Coefficients {
    project_separable_f32_with(probe, order, row_transform_for(order, probe.width()))
}

/// [`project_separable_f32`] with the per-row transform chosen by the caller
/// (the benchmark measures both).
pub fn project_separable_f32_with(probe: &Probe, order: usize, transform: RowTransform) -> Coefficients {
    let g = probe.geometry;
    if g.layout != Layout::Equirect || !g.width.is_multiple_of(4) {
        return super::project_separable_rows(probe, order);
    }
    project_folded::<f32>(probe, order, transform)
}

/// The folded separable projection with rows and tables in `T` (f32 or
/// f64) and f64 sums over rows. Equirect probes with W divisible by 4 only.
pub(super) fn project_folded<T: Sample>(probe: &Probe, order: usize, transform: RowTransform) -> Coefficients {
    let g = probe.geometry;
    let (w, h) = (g.width, g.height);
    let plan = RowPlan::<T>::new(w, order, transform);
    let basis = ShBasis::<f64>::new(order);
    let n = coefficient_count(order);
    let pairs = h.div_ceil(2);
    // The web build compiles this crate with simd128 (.cargo/config.toml),
    // so the module already requires it: let pulp's wasm path use it too.
    crate::platform::enable_simd();
    let arch = pulp::Arch::new();
    parallel::map_reduce(
        pairs,
        || Scratch::new(&plan, n),
        |s, pair| {
            let top = pair;
            let bottom = h - 1 - pair;
            let rows = if bottom == top { 1 } else { 2 };
            for (slot, row) in [top, bottom].into_iter().take(rows).enumerate() {
                let pixels = &probe.pixels[row * w..(row + 1) * w];
                let weight = g.texel_solid_angle(row, 0);
                arch.dispatch(RowFourier { plan: &plan, pixels, buffers: &mut s.rows, out: &mut s.fourier[slot] });
                for v in s.fourier[slot].iter_mut() {
                    *v = v.map(|x| x * weight);
                }
            }
            if rows == 1 {
                s.fourier[1].iter_mut().for_each(|v| *v = [0.0; 3]);
            }
            // The top row's Legendre factors; the bottom row's are the
            // same with the sign (−1)^(l+m).
            let theta = grid_theta(top, h);
            basis.eval([theta.sin(), 0.0, theta.cos()], &mut s.legendre);
            s.accumulate(order);
        },
        |mut a, b| {
            for (x, y) in a.acc.iter_mut().zip(&b.acc) {
                for ch in 0..3 {
                    x[ch] += y[ch];
                }
            }
            a
        },
    )
    .acc
}

/// One row's Fourier coefficients as a pulp operation: pulp detects the
/// CPU's instruction set once ([`pulp::Arch::new`]) and runs
/// [`pulp::WithSimd::with_simd`] inside a function compiled for it (AVX2/FMA
/// or AVX-512 on x86-64, NEON on aarch64, simd128 in wasm when the module is
/// built with it), with SIMD vectors of that width: one binary, the best
/// code path of each CPU, and no unsafe code here.
struct RowFourier<'a, T: Sample> {
    plan: &'a RowPlan<T>,
    pixels: &'a [[f32; 3]],
    buffers: &'a mut RowBuffers<T>,
    out: &'a mut [[f64; 3]],
}

impl<T: Sample> pulp::WithSimd for RowFourier<'_, T> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        self.plan.fourier(simd, self.pixels, self.buffers, self.out);
    }
}

/// Per-thread buffers: folded rows, Fourier coefficients of a row pair,
/// Legendre factors and the f64 accumulator.
struct Scratch<T: Sample> {
    rows: RowBuffers<T>,
    /// Fourier coefficients, weighted by the row's solid angle, per row of
    /// the pair: entry 2m is A_m, 2m+1 is B_m, per channel.
    fourier: [Vec<[f64; 3]>; 2],
    legendre: Vec<f64>,
    acc: Vec<[f64; 3]>,
}

impl<T: Sample> Scratch<T> {
    fn new(plan: &RowPlan<T>, n: usize) -> Self {
        let f = vec![[0.0; 3]; 2 * (plan.order + 1)];
        Scratch { rows: plan.buffers(), fourier: [f.clone(), f], legendre: vec![0.0; n], acc: vec![[0.0; 3]; n] }
    }

    /// Adds the row pair's contribution: L_lm += P̄_lm(θ)·(Â_top ± Â_bottom).
    fn accumulate(&mut self, order: usize) {
        let [top, bottom] = &self.fourier;
        for m in 0..=order {
            let (a_t, b_t, a_b, b_b) = (top[2 * m], top[2 * m + 1], bottom[2 * m], bottom[2 * m + 1]);
            let a_sum: [f64; 3] = std::array::from_fn(|ch| a_t[ch] + a_b[ch]);
            let a_diff: [f64; 3] = std::array::from_fn(|ch| a_t[ch] - a_b[ch]);
            let b_sum: [f64; 3] = std::array::from_fn(|ch| b_t[ch] + b_b[ch]);
            let b_diff: [f64; 3] = std::array::from_fn(|ch| b_t[ch] - b_b[ch]);
            for l in m..=order {
                let p = self.legendre[index(l, m as i32)];
                let (a, b) = if (l + m) % 2 == 0 { (&a_sum, &b_sum) } else { (&a_diff, &b_diff) };
                let k = index(l, m as i32);
                for ch in 0..3 {
                    self.acc[k][ch] += p * a[ch];
                }
                if m > 0 {
                    let k = index(l, -(m as i32));
                    for ch in 0..3 {
                        self.acc[k][ch] += p * b[ch];
                    }
                }
            }
        }
    }
}

/// What every row shares: the width, the order, cos mφ_j and sin mφ_j on
/// the first quarter of the φ grid (f32, padded to [`LANES`]), and the FFT
/// plan when rows go through one.
struct RowPlan<T: Sample> {
    width: usize,
    order: usize,
    /// W/4 rounded up to a multiple of [`LANES`].
    quarter: usize,
    cos: Vec<T>,
    sin: Vec<T>,
    fft: Option<crate::platform::RealFft<T>>,
    /// e^{−iπm/W} (the half-texel shift of φ_j), for the FFT path.
    shift: Vec<(f64, f64)>,
}

/// A row folded into four channel-planar quarter rows (ep, em, op, om for
/// R, G, B), and the FFT's buffers.
struct RowBuffers<T: Sample> {
    folded: Vec<T>,
    fft: Option<crate::platform::FftBuffers<T>>,
}

impl<T: Sample> RowPlan<T> {
    fn new(width: usize, order: usize, transform: RowTransform) -> Self {
        let quarter = (width / 4).div_ceil(LANES) * LANES;
        let mut cos = vec![T::default(); (order + 1) * quarter];
        let mut sin = vec![T::default(); (order + 1) * quarter];
        let use_fft = transform == RowTransform::Fft && order < width / 2;
        if !use_fft {
            for m in 0..=order {
                for j in 0..width / 4 {
                    let (s, c) = (m as f64 * grid_phi(j, width)).sin_cos();
                    cos[m * quarter + j] = T::of_f64(c);
                    sin[m * quarter + j] = T::of_f64(s);
                }
            }
        }
        let shift = (0..=order)
            .map(|m| {
                let (s, c) = (-std::f64::consts::PI * m as f64 / width as f64).sin_cos();
                (c, s)
            })
            .collect();
        let fft = if use_fft { crate::platform::RealFft::new(width) } else { None };
        RowPlan { width, order, quarter, cos, sin, fft, shift }
    }

    fn buffers(&self) -> RowBuffers<T> {
        RowBuffers { folded: vec![T::default(); 12 * self.quarter], fft: self.fft.as_ref().map(|f| f.buffers()) }
    }

    /// A_m, B_m (m ≤ L, per channel) of one row of interleaved RGB pixels.
    #[inline(always)]
    fn fourier<S: pulp::Simd>(&self, simd: S, pixels: &[[f32; 3]], buffers: &mut RowBuffers<T>, out: &mut [[f64; 3]]) {
        if let (Some(fft), Some(fft_buffers)) = (&self.fft, &mut buffers.fft) {
            self.fourier_fft(fft, pixels, fft_buffers, out);
            return;
        }
        self.fold(pixels, &mut buffers.folded);
        self.fourier_dft(simd, &buffers.folded, out);
    }

    /// Folds a row into ep, em, op, om per channel (see the module docs):
    /// with a = x_j, b = x_{W−1−j}, c = x_{W/2−1−j}, d = x_{W/2+j},
    /// ep = a+b+c+d, em = a+b−c−d, op = a−b+c−d, om = a−b−c+d.
    ///
    /// Written with zipped forward and reversed slices, no indices: the
    /// release profile's overflow and bounds checks stay out of the loop
    /// (measured about 1.3× faster at L = 2 than indexing the 12 planes).
    #[inline(always)]
    fn fold(&self, pixels: &[[f32; 3]], folded: &mut [T]) {
        let q = self.width / 4;
        let half = 2 * q;
        let (first, second) = pixels.split_at(half);
        // a = x_j, c = x_{W/2−1−j}, d = x_{W/2+j}, b = x_{W−1−j}: two
        // forward and two reversed quarter rows, no index arithmetic.
        let quads = first[..q]
            .iter()
            .zip(first[q..half].iter().rev())
            .zip(second[..q].iter().zip(second[q..half].iter().rev()));
        let mut planes = folded.chunks_exact_mut(self.quarter).map(|p| &mut p[..q]);
        let mut plane = || planes.next().expect("12 planes");
        let [ep_r, ep_g, ep_b, em_r, em_g, em_b] = std::array::from_fn(|_| plane());
        let [op_r, op_g, op_b, om_r, om_g, om_b] = std::array::from_fn(|_| plane());
        let outs = ep_r.iter_mut().zip(ep_g.iter_mut().zip(ep_b)).zip(em_r.iter_mut().zip(em_g.iter_mut().zip(em_b)));
        let outs = outs.zip(op_r.iter_mut().zip(op_g.iter_mut().zip(op_b)));
        let outs = outs.zip(om_r.iter_mut().zip(om_g.iter_mut().zip(om_b)));
        for (((&a, &c), (&d, &b)), ((((ep0, (ep1, ep2)), (em0, (em1, em2))), (op0, (op1, op2))), (om0, (om1, om2)))) in
            quads.zip(outs)
        {
            let ep = [ep0, ep1, ep2];
            let em = [em0, em1, em2];
            let op = [op0, op1, op2];
            let om = [om0, om1, om2];
            for ch in 0..3 {
                let (pa, pb) = (T::of_f32(a[ch]), T::of_f32(b[ch]));
                let (pc, pd) = (T::of_f32(c[ch]), T::of_f32(d[ch]));
                let (e, e2) = (pa + pb, pc + pd);
                let (o, o2) = (pa - pb, pc - pd);
                *ep[ch] = e + e2;
                *em[ch] = e - e2;
                *op[ch] = o + o2;
                *om[ch] = o - o2;
            }
        }
    }

    /// The folded DFT: for each m, 6 dot products (A and B, three
    /// channels) of W/4 terms against one cos and one sin table row.
    #[inline(always)]
    fn fourier_dft<S: pulp::Simd>(&self, simd: S, folded: &[T], out: &mut [[f64; 3]]) {
        let q = self.quarter;
        let planes: Vec<&[T]> = folded.chunks_exact(q).collect();
        let tables = self.cos.chunks_exact(q).zip(self.sin.chunks_exact(q));
        for ((m, (cos, sin)), pair) in tables.enumerate().zip(out.chunks_exact_mut(2)) {
            let (a_kind, b_kind) = if m % 2 == 0 { (0, 3) } else { (1, 2) };
            let a = [planes[3 * a_kind], planes[3 * a_kind + 1], planes[3 * a_kind + 2]];
            let b = [planes[3 * b_kind], planes[3 * b_kind + 1], planes[3 * b_kind + 2]];
            let sums = T::dot6(simd, cos, sin, a, b);
            pair[0] = [sums[0], sums[1], sums[2]];
            pair[1] = [sums[3], sums[4], sums[5]];
        }
    }

    /// One real FFT per channel; A_m − iB_m = e^{−iπm/W}·X_m.
    fn fourier_fft(
        &self,
        fft: &crate::platform::RealFft<T>,
        pixels: &[[f32; 3]],
        buffers: &mut crate::platform::FftBuffers<T>,
        out: &mut [[f64; 3]],
    ) {
        for ch in 0..3 {
            let fill = |input: &mut [T]| {
                for (dst, p) in input.iter_mut().zip(pixels) {
                    *dst = T::of_f32(p[ch]);
                }
            };
            fft.forward(buffers, fill, self.order, |m, xr, xi| {
                let (c, s) = self.shift[m];
                let (xr, xi) = (xr.widened(), xi.widened());
                let (re, im) = (xr * c - xi * s, xr * s + xi * c);
                out[2 * m][ch] = re;
                out[2 * m + 1][ch] = -im;
            });
        }
    }
}

/// SIMD vectors summed in their own precision before the lanes are added
/// to the f64 totals: 64 terms per lane keep the f32 round-off near 1e-7
/// of the row's magnitude whatever the width.
const BLOCK_CHUNKS: usize = 64;

/// Six dot products against two table rows (A_m: three channels against
/// cos mφ; B_m: three against sin mφ) in SIMD vectors `V`, in blocks of
/// [`BLOCK_CHUNKS`] vectors whose lanes are then added in f64; the tail
/// that does not fill a vector (none with the tables' padding) in scalars.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn dot6_with<'a, T: Sample, V: Copy + 'a>(
    [cos, sin]: [&'a [T]; 2],
    a: [&'a [T]; 3],
    b: [&'a [T]; 3],
    split: impl Fn(&'a [T]) -> (&'a [V], &'a [T]),
    zero: impl Fn() -> V,
    multiply_add: impl Fn(V, V, V) -> V,
    sum: impl Fn(V) -> f64,
) -> [f64; 6] {
    let (c, c_tail) = split(cos);
    let (s, s_tail) = split(sin);
    let [(a0, a0_tail), (a1, a1_tail), (a2, a2_tail)] = a.map(&split);
    let [(b0, b0_tail), (b1, b1_tail), (b2, b2_tail)] = b.map(&split);
    let n = c.len();
    let mut total = [0.0f64; 6];
    let mut start = 0;
    while start < n {
        let end = n.min(start.wrapping_add(BLOCK_CHUNKS));
        let r = start..end;
        let mut acc = [zero(), zero(), zero(), zero(), zero(), zero()];
        let rows = c[r.clone()].iter().zip(&s[r.clone()]).zip(&a0[r.clone()]).zip(&a1[r.clone()]).zip(&a2[r.clone()]);
        for ((((((&c, &s), &x0), &x1), &x2), &y0), (&y1, &y2)) in
            rows.zip(&b0[r.clone()]).zip(b1[r.clone()].iter().zip(&b2[r]))
        {
            acc[0] = multiply_add(x0, c, acc[0]);
            acc[1] = multiply_add(x1, c, acc[1]);
            acc[2] = multiply_add(x2, c, acc[2]);
            acc[3] = multiply_add(y0, s, acc[3]);
            acc[4] = multiply_add(y1, s, acc[4]);
            acc[5] = multiply_add(y2, s, acc[5]);
        }
        for (t, v) in total.iter_mut().zip(acc) {
            *t += sum(v);
        }
        start = end;
    }
    let tails = [
        (a0_tail, c_tail),
        (a1_tail, c_tail),
        (a2_tail, c_tail),
        (b0_tail, s_tail),
        (b1_tail, s_tail),
        (b2_tail, s_tail),
    ];
    for (t, (x, y)) in total.iter_mut().zip(tails) {
        *t += x.iter().zip(y).map(|(&x, &y)| (x * y).widened()).sum::<f64>();
    }
    total
}
