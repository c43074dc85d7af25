//! Two windows that remove ringing: Sloan's (2017) and an optimal one.
//!
//! # Sloan, "Deringing Spherical Harmonics" (SIGGRAPH Asia 2017)
//!
//! Sloan's criterion is *conservative*: instead of the true minimum of the
//! windowed order-2 function he minimises a univariate lower bound of it,
//! and picks the least smoothing whose bound is ≥ 0. Filament's cmgen
//! (`CubemapSH::windowSH`, which cites the paper) does it with a sinc⁴
//! window and bisection on the cutoff between the order+1 and 4(L+1)+1.
//! Written for SH Lab's basis (no Condon–Shortley phase), a band ≤ 2
//! function is a quadratic form on the sphere, f(n) = nᵀQn + b·n + c.
//! Turn the frame so that b points along z; with z = cos θ,
//!
//! ```text
//! f = c + |b| z + q_zz z² + ½(q_xx + q_yy)(1 − z²)        (zonal part)
//!   + (1 − z²)(½(q_xx − q_yy) cos 2φ + q_xy sin 2φ)        (|m| = 2)
//!   + 2 z sqrt(1 − z²) (q_xz cos φ + q_yz sin φ)           (|m| = 1)
//! ```
//!
//! and bounding each φ-dependent part by minus its amplitude leaves a
//! function of z alone, h(z) ≤ f, whose minimum over [−1, 1] is the bound.
//! It equals the true minimum when f is symmetric about the axis of b (one
//! light, a disc) and is below it otherwise, which is the price of not
//! searching the sphere. Bands above 2 (which Sloan and cmgen do not handle;
//! cmgen refuses them) are taken conservatively too: their sum is bounded by
//! Σ_{l>2} sqrt((2l+1)/4π)·‖E_l‖, the coefficient bound of
//! [`super::certify`]. So Sloan's window is always non-negative, at any
//! order, and blurs more than auto: the cost of a cheap certificate.
//!
//! # The optimal window
//!
//! By Parseval, the squared L2 error of the windowed order-L irradiance
//! against the exact irradiance E is
//!
//! ```text
//! ‖E_L,w − E‖² = Σ_{l ≤ L} (1 − w_l)² Â_l² Σ_m L_lm²  +  Σ_{l > L} Â_l² Σ_m L_lm²,
//! ```
//!
//! the second sum not depending on w. And E_L,w(ω) = Σ_l w_l E_l(ω) is
//! linear in w, so "E_L,w ≥ 0 at every direction" is an (infinite) set of
//! linear constraints: the problem is a convex quadratic program over the
//! L/2 + 1 bands that reach irradiance (band 1 and the even bands; w_0 = 1).
//! It is solved by cutting planes: start from the constraints of the
//! certifier's first grid, solve (a least-distance program, by Lawson and
//! Hanson's reduction to non-negative least squares), ask the certifier for
//! a direction where the result is negative, add it, repeat. Constraints ask
//! for E ≥ 10⁻⁵ of max E, so the exchange ends in a few rounds; if it has not
//! after [`OPTIMAL_ROUNDS`], the weights are shrunk towards band 0 alone
//! (which is feasible, and the feasible set is convex) until the certifier
//! proves them. The result is the least-error window among all windows whose
//! irradiance is proved non-negative, for the loaded lighting, summed over
//! R, G, B. Odd bands above 1 never reach irradiance (Â_l = 0); they get the
//! mean of their neighbours so the window stays a taper on radiance too.

use super::certify::{Certifier, Sign};
use super::window::{TABULATED_BANDS, irradiance_order, largest_accepted, proved_non_negative, reaches_irradiance};
use super::{Window, auto_window, band_and_m, irradiance_coefficients, order_of};
use std::f64::consts::PI;

/// Rounds of the cutting-plane exchange before the optimal window falls
/// back on shrinking its weights.
pub const OPTIMAL_ROUNDS: usize = 40;

/// Margin the optimal window's constraints ask for, as a fraction of max E.
const OPTIMAL_MARGIN: f64 = 1e-5;

/// The smallest weight of a band's error in the optimal window's objective
/// (relative to the largest): a band with no energy then still prefers
/// w = 1 and the program stays well scaled.
const MIN_BAND_WEIGHT: f64 = 1e-4;

/// Sloan's conservative lower bound of an expansion, per channel: his
/// band-2 bound (module docs) less the coefficient bound of bands above 2.
pub fn sloan_lower_bound(coefficients: &[[f64; 3]]) -> [f64; 3] {
    let order = order_of(coefficients).unwrap_or(0);
    let mut energy = vec![[0.0; 3]; order + 1];
    for (k, v) in coefficients.iter().enumerate() {
        let (l, _) = band_and_m(k);
        if l <= order {
            for ch in 0..3 {
                energy[l][ch] += v[ch] * v[ch];
            }
        }
    }
    std::array::from_fn(|ch| {
        let tail: f64 = (3..=order).map(|l| (energy[l][ch] * (2 * l + 1) as f64 / (4.0 * PI)).sqrt()).sum();
        band2_bound(std::array::from_fn(|k| coefficients.get(k).map_or(0.0, |v| v[ch]))) - tail
    })
}

/// Sloan's univariate lower bound of a band ≤ 2 expansion (9 coefficients
/// of one channel, k order).
pub fn band2_bound(c: [f64; 9]) -> f64 {
    // f(n) = nᵀQn + b·n + k0 with the real basis of SH Lab (no Condon–Shortley phase).
    let y00 = (1.0 / (4.0 * PI)).sqrt();
    let y1 = (3.0 / (4.0 * PI)).sqrt();
    let y2 = (15.0 / (4.0 * PI)).sqrt(); // Y2-2 = y2·xy, Y2-1 = y2·yz, Y21 = y2·xz
    let y20 = (5.0 / (16.0 * PI)).sqrt(); // Y20 = y20·(3z² − 1)
    let y22 = (15.0 / (16.0 * PI)).sqrt(); // Y22 = y22·(x² − y²)
    let b = [y1 * c[3], y1 * c[1], y1 * c[2]];
    let k0 = y00 * c[0] - y20 * c[6];
    let q = [
        [y22 * c[8], 0.5 * y2 * c[4], 0.5 * y2 * c[7]],
        [0.5 * y2 * c[4], -y22 * c[8], 0.5 * y2 * c[5]],
        [0.5 * y2 * c[7], 0.5 * y2 * c[5], 3.0 * y20 * c[6]],
    ];
    // Frame (e1, e2, e3) with e3 along b (any frame gives a valid bound).
    let nb = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    let e3 = if nb > 0.0 { b.map(|v| v / nb) } else { [0.0, 0.0, 1.0] };
    let a = if e3[2].abs() < 0.9 { [0.0, 0.0, 1.0] } else { [1.0, 0.0, 0.0] };
    let e1 = unit(cross(a, e3));
    let e2 = cross(e3, e1);
    let frame = [e1, e2, e3];
    let qf = |i: usize, j: usize| -> f64 {
        let mut s = 0.0;
        for r in 0..3 {
            for t in 0..3 {
                s += frame[i][r] * q[r][t] * frame[j][t];
            }
        }
        s
    };
    let (q11, q22, q33, q12, q13, q23) = (qf(0, 0), qf(1, 1), qf(2, 2), qf(0, 1), qf(0, 2), qf(1, 2));
    let m2 = (0.25 * (q11 - q22) * (q11 - q22) + q12 * q12).sqrt();
    let m1 = 2.0 * (q13 * q13 + q23 * q23).sqrt();
    let side = 0.5 * (q11 + q22) - m2;
    let h = |t: f64| {
        let (s, z) = t.sin_cos();
        k0 + nb * z + q33 * z * z + side * s * s - m1 * z.abs() * s
    };
    minimise_on_half_turn(h)
}

/// The minimum of a smooth function of t ∈ [0, π] (a trigonometric
/// polynomial of degree 2, with a kink at π/2): dense samples, then golden
/// section around the best one.
fn minimise_on_half_turn(h: impl Fn(f64) -> f64) -> f64 {
    const SAMPLES: usize = 1024;
    let step = PI / SAMPLES as f64;
    let (mut best_t, mut best) = (0.0, h(0.0));
    for i in 1..=SAMPLES {
        let t = i as f64 * step;
        let v = h(t);
        if v < best {
            best = v;
            best_t = t;
        }
    }
    let (mut lo, mut hi) = ((best_t - step).max(0.0), (best_t + step).min(PI));
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let a = hi - ratio * (hi - lo);
        let b = lo + ratio * (hi - lo);
        if h(a) < h(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    best.min(h(0.5 * (lo + hi)))
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|v| v / n)
}

/// Sloan's window: sinc⁴ with the largest cutoff in [1, 4(L+1)+1] (cmgen's
/// range) whose conservative bound ([`sloan_lower_bound`]) is ≥ 0 in every
/// channel. Order 0 needs no window.
pub fn sloan_window(radiance: &[[f64; 3]], order: usize) -> Window {
    if order == 0 {
        return Window::None;
    }
    let c_max = 4.0 * (irradiance_order(order) + 1) as f64 + 1.0;
    let ok = |c: f64| {
        let e = irradiance_coefficients(radiance, order, &Window::Sinc4(c));
        sloan_lower_bound(&e).iter().all(|&v| v >= 0.0)
    };
    Window::Sinc4(largest_accepted(1.0, c_max, ok).unwrap_or(1.0))
}

/// The optimal window for `radiance` at `order` (module docs): the least
/// L2 error against the exact irradiance among windows whose irradiance is
/// proved non-negative. [`Window::None`] when the plain series already is;
/// above order 16 (the table's size) it is the auto window.
pub fn optimal_window(radiance: &[[f64; 3]], order: usize) -> Window {
    if order >= TABULATED_BANDS {
        return auto_window(radiance, order);
    }
    // Odd orders above 1 add a band that never reaches irradiance: solve at
    // the order below (the same problem) and fill the odd band at the end.
    let full_order = order;
    let order = irradiance_order(order);
    let e = irradiance_coefficients(radiance, order, &Window::None);
    let certifier = Certifier::new(&e);
    let ones = Window::None.weights(order);
    if order == 0 || proved_non_negative(&certifier, &ones) {
        return Window::None;
    }
    // The free bands and the weight of their error, Â_l² Σ_m L_lm² over R, G, B.
    let free: Vec<usize> = (1..=order).filter(|&l| reaches_irradiance(l)).collect();
    let mut energy = vec![0.0; order + 1];
    for (k, c) in e.iter().enumerate() {
        let (l, _) = band_and_m(k);
        energy[l] += c.iter().map(|v| v * v).sum::<f64>();
    }
    let top = free.iter().map(|&l| energy[l]).fold(0.0, f64::max);
    if top <= 0.0 {
        return Window::None;
    }
    let d: Vec<f64> = free.iter().map(|&l| (energy[l] / top).sqrt().max(MIN_BAND_WEIGHT)).collect();
    let mut scale: f64 = 0.0;
    let mut points: Vec<Vec<[f64; 3]>> = Vec::new();
    for (_, bands) in certifier.grid_band_values() {
        for ch in 0..3 {
            scale = scale.max(bands.iter().map(|b| b[ch]).sum::<f64>());
        }
        points.push(bands);
    }
    if scale <= 0.0 {
        return Window::None;
    }
    let to_weights = |x: &[f64]| -> Vec<f64> {
        let mut w = vec![0.0; order + 1];
        w[0] = 1.0;
        for (i, &l) in free.iter().enumerate() {
            w[l] = (1.0 - x[i] / d[i]).clamp(0.0, 1.0);
        }
        fill_odd_bands(&mut w);
        w
    };
    let mut weights = None;
    for _ in 0..OPTIMAL_ROUNDS {
        let Some(x) = solve_window_program(&points, &free, &d, scale) else { break };
        let w = to_weights(&x);
        match certifier.sign(&w) {
            Sign::NonNegative { .. } => {
                weights = Some(w);
                break;
            }
            Sign::Negative { direction, .. } => {
                points.push(certifier.band_values(direction));
                weights = Some(w);
            }
            Sign::Undecided { .. } => {
                // Within about 10⁻⁶ of zero somewhere: a little shrinking proves it.
                weights = Some(w);
                break;
            }
        }
    }
    let w = weights.unwrap_or_else(|| vec![0.0; order + 1]);
    let w = if proved_non_negative(&certifier, &w) { w } else { shrink_until_proved(&certifier, &w) };
    let mut table = [0.0; TABULATED_BANDS];
    table[..=order].copy_from_slice(&w);
    table[0] = 1.0;
    if full_order > order {
        table[full_order] = table[order];
    }
    Window::Tabulated(table)
}

/// Odd bands above 1 get the mean of their neighbours (they never reach irradiance).
fn fill_odd_bands(w: &mut [f64]) {
    let n = w.len();
    for l in (3..n).step_by(2) {
        w[l] = if l + 1 < n { 0.5 * (w[l - 1] + w[l + 1]) } else { w[l - 1] };
    }
}

/// (1 − β)·w for the first β of 10⁻⁴, 10⁻³, …, 1 that the certifier
/// proves (β = 1 is band 0 alone, always non-negative for a non-negative
/// probe; the feasible set is convex, so the error grows with β).
fn shrink_until_proved(certifier: &Certifier, w: &[f64]) -> Vec<f64> {
    let scaled = |beta: f64| -> Vec<f64> {
        w.iter().enumerate().map(|(l, &v)| if l == 0 { 1.0 } else { (1.0 - beta) * v }).collect()
    };
    for beta in [1e-4, 1e-3, 1e-2, 0.1, 0.3] {
        let candidate = scaled(beta);
        if proved_non_negative(certifier, &candidate) {
            return candidate;
        }
    }
    scaled(1.0)
}

/// The window program in the variables x_i = d_i (1 − w_i) of the free
/// bands: minimise ‖x‖² subject to E_w(ω) ≥ margin at every point and
/// 0 ≤ w ≤ 1. Values are divided by `scale` (max E).
fn solve_window_program(points: &[Vec<[f64; 3]>], free: &[usize], d: &[f64], scale: f64) -> Option<Vec<f64>> {
    let n = free.len();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut bounds: Vec<f64> = Vec::new();
    for bands in points {
        for ch in 0..3 {
            let full: f64 = bands.iter().map(|b| b[ch]).sum::<f64>() / scale;
            // Σ_i (1 − x_i/d_i) e_i + e_0 ≥ m  ⇔  −Σ_i (e_i/d_i) x_i ≥ m − E(ω).
            rows.push(free.iter().zip(d).map(|(&l, &di)| -bands[l][ch] / scale / di).collect());
            bounds.push(OPTIMAL_MARGIN - full);
        }
    }
    for i in 0..n {
        // w_i ≤ 1 ⇔ x_i ≥ 0; w_i ≥ 0 ⇔ −x_i ≥ −d_i.
        let mut up = vec![0.0; n];
        up[i] = 1.0;
        rows.push(up);
        bounds.push(0.0);
        let mut down = vec![0.0; n];
        down[i] = -1.0;
        rows.push(down);
        bounds.push(-d[i]);
    }
    least_distance(&rows, &bounds, n)
}

/// min ‖x‖ subject to G x ≥ h (rows of G), by Lawson & Hanson's reduction
/// to non-negative least squares ("Solving Least Squares Problems", ch. 23):
/// with E = [Gᵀ; hᵀ] and f = (0, …, 0, 1), solve min ‖E u − f‖ for u ≥ 0;
/// r = E u − f; x = −r_{1..n} / r_{n+1}. None when infeasible (r = 0).
fn least_distance(g: &[Vec<f64>], h: &[f64], n: usize) -> Option<Vec<f64>> {
    let columns: Vec<Vec<f64>> = g
        .iter()
        .zip(h)
        .map(|(row, &hj)| {
            let mut c = row.clone();
            c.push(hj);
            c
        })
        .collect();
    let mut f = vec![0.0; n + 1];
    f[n] = 1.0;
    let u = non_negative_least_squares(&columns, &f);
    let mut r: Vec<f64> = f.iter().map(|v| -v).collect();
    for (c, &uj) in columns.iter().zip(&u) {
        if uj != 0.0 {
            for i in 0..=n {
                r[i] += c[i] * uj;
            }
        }
    }
    let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm < 1e-12 || r[n].abs() < 1e-14 {
        return None;
    }
    Some((0..n).map(|i| -r[i] / r[n]).collect())
}

/// Lawson & Hanson's active-set NNLS: min ‖A u − f‖ with u ≥ 0, A given by
/// its columns.
fn non_negative_least_squares(columns: &[Vec<f64>], f: &[f64]) -> Vec<f64> {
    let m = columns.len();
    let rows = f.len();
    let mut u = vec![0.0; m];
    let mut passive = vec![false; m];
    let mut excluded = vec![false; m];
    let residual = |u: &[f64]| -> Vec<f64> {
        let mut r = f.to_vec();
        for (c, &uj) in columns.iter().zip(u) {
            if uj != 0.0 {
                for i in 0..rows {
                    r[i] -= c[i] * uj;
                }
            }
        }
        r
    };
    for _ in 0..(3 * m + 30) {
        let r = residual(&u);
        let mut best = (usize::MAX, 1e-13);
        for j in 0..m {
            if !passive[j] && !excluded[j] {
                let w: f64 = columns[j].iter().zip(&r).map(|(a, b)| a * b).sum();
                if w > best.1 {
                    best = (j, w);
                }
            }
        }
        if best.0 == usize::MAX {
            break;
        }
        passive[best.0] = true;
        let mut first = true;
        loop {
            let set: Vec<usize> = (0..m).filter(|&j| passive[j]).collect();
            let z = least_squares(&set.iter().map(|&j| columns[j].as_slice()).collect::<Vec<_>>(), f);
            if set.iter().zip(&z).all(|(_, &zj)| zj > 0.0) {
                for j in 0..m {
                    u[j] = 0.0;
                }
                for (&j, &zj) in set.iter().zip(&z) {
                    u[j] = zj;
                }
                excluded.iter_mut().for_each(|e| *e = false);
                break;
            }
            if first && z[set.iter().position(|&j| j == best.0).unwrap_or(0)] <= 0.0 {
                // Round-off made the entering column useless: leave it out for now.
                passive[best.0] = false;
                excluded[best.0] = true;
                break;
            }
            first = false;
            let mut alpha = f64::INFINITY;
            for (&j, &zj) in set.iter().zip(&z) {
                if zj <= 0.0 {
                    alpha = alpha.min(u[j] / (u[j] - zj));
                }
            }
            for (&j, &zj) in set.iter().zip(&z) {
                u[j] += alpha * (zj - u[j]);
                if u[j] <= 1e-15 {
                    u[j] = 0.0;
                    passive[j] = false;
                }
            }
            if !passive.iter().any(|&p| p) {
                break;
            }
        }
    }
    u
}

/// Least squares min ‖A z − b‖ by Householder QR (A by columns; columns
/// beyond the row count are dropped).
fn least_squares(columns: &[&[f64]], b: &[f64]) -> Vec<f64> {
    let rows = b.len();
    let n = columns.len().min(rows);
    let mut a: Vec<Vec<f64>> = columns.iter().take(n).map(|c| c.to_vec()).collect();
    let mut y = b.to_vec();
    for k in 0..n {
        let norm = (k..rows).map(|i| a[k][i] * a[k][i]).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let alpha = if a[k][k] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = a[k][k..].to_vec();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        for col in a.iter_mut().skip(k) {
            let s = 2.0 * v.iter().zip(&col[k..]).map(|(p, q)| p * q).sum::<f64>() / vv;
            for (i, vi) in v.iter().enumerate() {
                col[k + i] -= s * vi;
            }
        }
        let s = 2.0 * v.iter().zip(&y[k..]).map(|(p, q)| p * q).sum::<f64>() / vv;
        for (i, vi) in v.iter().enumerate() {
            y[k + i] -= s * vi;
        }
    }
    let mut z = vec![0.0; columns.len()];
    for k in (0..n).rev() {
        let mut s = y[k];
        for j in (k + 1)..n {
            s -= a[j][k] * z[j];
        }
        z[k] = if a[k][k].abs() > 1e-300 { s / a[k][k] } else { 0.0 };
    }
    z
}

impl super::WindowKind {
    /// The window for `order`, with `cutoff` (bands) or the default one
    /// band past the order; the searching kinds ignore the cutoff. (Here,
    /// above both: the fixed shapes are window.rs's, the searches this
    /// file's.)
    pub fn resolve(self, radiance: &[[f64; 3]], order: usize, cutoff: Option<f64>) -> Window {
        use super::WindowKind;
        let cutoff = cutoff.unwrap_or_else(|| Window::default_cutoff(order));
        match self {
            WindowKind::None => Window::None,
            WindowKind::Hann => Window::Hann(cutoff),
            WindowKind::Lanczos => Window::Lanczos(cutoff),
            WindowKind::Sinc4 => Window::Sinc4(cutoff),
            WindowKind::Auto => auto_window(radiance, order),
            WindowKind::Sloan => sloan_window(radiance, order),
            WindowKind::Optimal => optimal_window(radiance, order),
        }
    }
}
