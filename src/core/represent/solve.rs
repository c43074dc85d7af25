//! The small solvers the fitted rows share: weighted least squares through
//! the normal equations, and Lawson & Hanson's non-negative least squares
//! (1974, ch. 23) on the same normal equations. k is at most 12 here, so a
//! k×k Gram matrix and Gaussian elimination are all it takes.

use crate::probe::Probe;
use crate::reference::IrradianceMap;
use crate::sh;

/// Normal equations of a weighted least-squares fit with k basis
/// functions: G = Σ w b bᵀ (k×k, row-major) and B = Σ w b f per channel.
#[derive(Clone, Debug)]
pub struct Normal {
    pub k: usize,
    pub gram: Vec<f64>,
    pub rhs: Vec<[f64; 3]>,
}

impl Normal {
    pub fn new(k: usize) -> Normal {
        Normal { k, gram: vec![0.0; k * k], rhs: vec![[0.0; 3]; k] }
    }

    /// Adds one sample: basis values `b`, weight `w`, target `f`.
    pub fn add(&mut self, b: &[f64], w: f64, f: [f64; 3]) {
        let k = self.k;
        for i in 0..k {
            let wb = w * b[i];
            if wb == 0.0 {
                continue;
            }
            for j in i..k {
                self.gram[i * k + j] += wb * b[j];
            }
            for ch in 0..3 {
                self.rhs[i][ch] += wb * f[ch];
            }
        }
    }

    fn full(&self) -> Vec<f64> {
        let k = self.k;
        let mut g = self.gram.clone();
        for i in 0..k {
            for j in 0..i {
                g[i * k + j] = g[j * k + i];
            }
        }
        g
    }

    /// The unconstrained least-squares solution per channel.
    pub fn least_squares(&self) -> Vec<[f64; 3]> {
        let g = self.full();
        let mut out = vec![[0.0; 3]; self.k];
        for ch in 0..3 {
            let b: Vec<f64> = self.rhs.iter().map(|r| r[ch]).collect();
            let idx: Vec<usize> = (0..self.k).collect();
            let x = solve_subset(&g, self.k, &b, &idx);
            for i in 0..self.k {
                out[i][ch] = x[i];
            }
        }
        out
    }

    /// The non-negative least-squares solution per channel.
    pub fn non_negative(&self) -> Vec<[f64; 3]> {
        let g = self.full();
        let mut out = vec![[0.0; 3]; self.k];
        for ch in 0..3 {
            let b: Vec<f64> = self.rhs.iter().map(|r| r[ch]).collect();
            let x = nnls(&g, self.k, &b);
            for i in 0..self.k {
                out[i][ch] = x[i];
            }
        }
        out
    }
}

/// Solves G_SS x_S = b_S for the indices `subset` (Gaussian elimination
/// with partial pivoting); the other entries of the result are 0. A pivot
/// below 1e-14 of the diagonal's largest leaves that unknown at 0.
fn solve_subset(g: &[f64], k: usize, b: &[f64], subset: &[usize]) -> Vec<f64> {
    let n = subset.len();
    let mut a = vec![0.0; n * (n + 1)];
    for (r, &i) in subset.iter().enumerate() {
        for (c, &j) in subset.iter().enumerate() {
            a[r * (n + 1) + c] = g[i * k + j];
        }
        a[r * (n + 1) + n] = b[i];
    }
    let scale = (0..k).map(|i| g[i * k + i].abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let mut pivot_ok = vec![true; n];
    for col in 0..n {
        let p =
            (col..n).max_by(|&x, &y| a[x * (n + 1) + col].abs().total_cmp(&a[y * (n + 1) + col].abs())).unwrap_or(col);
        if a[p * (n + 1) + col].abs() < 1e-14 * scale {
            pivot_ok[col] = false;
            continue;
        }
        if p != col {
            for c in 0..=n {
                a.swap(p * (n + 1) + c, col * (n + 1) + c);
            }
        }
        for r in 0..n {
            if r == col {
                continue;
            }
            let f = a[r * (n + 1) + col] / a[col * (n + 1) + col];
            if f != 0.0 {
                for c in col..=n {
                    a[r * (n + 1) + c] -= f * a[col * (n + 1) + c];
                }
            }
        }
    }
    let mut x = vec![0.0; k];
    for (r, &i) in subset.iter().enumerate() {
        if pivot_ok[r] {
            x[i] = a[r * (n + 1) + n] / a[r * (n + 1) + r];
        }
    }
    x
}

/// Lawson & Hanson's active-set NNLS on the normal equations:
/// min ½xᵀGx − bᵀx subject to x ≥ 0.
pub fn nnls(g: &[f64], k: usize, b: &[f64]) -> Vec<f64> {
    let scale = b.iter().map(|v| v.abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let tol = 1e-12 * scale;
    let mut x = vec![0.0; k];
    let mut passive = vec![false; k];
    let gradient =
        |x: &[f64]| -> Vec<f64> { (0..k).map(|i| b[i] - (0..k).map(|j| g[i * k + j] * x[j]).sum::<f64>()).collect() };
    for _ in 0..3 * k + 3 {
        let w = gradient(&x);
        let Some(j) = (0..k).filter(|&j| !passive[j] && w[j] > tol).max_by(|&p, &q| w[p].total_cmp(&w[q])) else {
            break;
        };
        passive[j] = true;
        for _ in 0..3 * k + 3 {
            let set: Vec<usize> = (0..k).filter(|&i| passive[i]).collect();
            let z = solve_subset(g, k, b, &set);
            if set.iter().all(|&i| z[i] > 0.0) {
                x = z;
                break;
            }
            let mut alpha = 1.0f64;
            for &i in &set {
                if z[i] <= 0.0 {
                    let d = x[i] - z[i];
                    if d > 0.0 {
                        alpha = alpha.min(x[i] / d);
                    }
                }
            }
            for &i in &set {
                x[i] += alpha * (z[i] - x[i]);
                if x[i] <= tol {
                    x[i] = 0.0;
                    passive[i] = false;
                }
            }
        }
    }
    x
}

/// Normal equations of a fit to the exact map: every cell, weighted by its
/// solid angle (the weighting of the nrms the rows are measured by).
pub fn fit_to_map(map: &IrradianceMap, k: usize, basis: impl Fn([f64; 3], &mut [f64])) -> Normal {
    let g = map.geometry();
    let mut normal = Normal::new(k);
    let mut b = vec![0.0; k];
    for row in 0..map.height {
        let w = g.texel_solid_angle(row, 0);
        for col in 0..map.width {
            basis(map.normal(row, col), &mut b);
            normal.add(&b, w, map.values[row * map.width + col]);
        }
    }
    normal
}

/// Texels the radiance fits read at most: the probe is box-filtered down
/// to this (a 256×128 equirect probe's count) before its texels are summed.
pub const RADIANCE_FIT_TEXELS: usize = 256 * 128;

/// Normal equations of a fit to the probe's radiance, every texel weighted
/// by its exact solid angle, on the probe box-filtered to at most
/// [`RADIANCE_FIT_TEXELS`].
pub fn fit_to_radiance(probe: &Probe, k: usize, basis: impl Fn([f64; 3], &mut [f64])) -> Normal {
    let small = probe.downsampled_to(RADIANCE_FIT_TEXELS);
    let g = small.geometry;
    let mut normal = Normal::new(k);
    let mut b = vec![0.0; k];
    for row in 0..g.height {
        for col in 0..g.width {
            let Some(d) = g.texel_direction(row, col) else { continue };
            let w = g.texel_solid_angle(row, col);
            basis(d, &mut b);
            let p = small.texel(row, col);
            normal.add(&b, w, [p[0] as f64, p[1] as f64, p[2] as f64]);
        }
    }
    normal
}

/// Band-2 SH Y_2m(a), m = −2..=2, of a unit direction (probe frame).
pub fn band2(a: [f64; 3]) -> [f64; 5] {
    let y = sh::ShBasis::<f64>::new(2).eval_vec(a);
    [y[4], y[5], y[6], y[7], y[8]]
}
