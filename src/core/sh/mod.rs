//! Real spherical harmonics: the basis, the clamped-cosine filter Â_l,
//! windows, and the 9-term polynomial of Ramamoorthi & Hanrahan (2001).
//!
//! All of SH Lab's math lives here. Shaders evaluate what this module
//! defines, and tests hold the GPU against it.
//!
//! # Conventions (fixed once, here)
//!
//! * Real SH, orthonormal over the unit sphere (∫ Y_lm Y_l'm' dω = δ δ).
//! * No Condon–Shortley phase: Y_1,-1 = +c·y, Y_1,0 = +c·z, Y_1,1 = +c·x with
//!   c = sqrt(3/4π), exactly the paper's table.
//! * Flat index k = l(l+1)+m, so band l occupies k in [l², (l+1)²).
//! * The SH frame is the *probe frame*: z is up (θ measured from +z),
//!   φ measured from +x towards +y. [`crate::probe`] documents how each
//!   probe layout and the world axes map onto it.
//! * An *order* L means bands 0..=L, (L+1)² coefficients.
//! * Rotating the lighting is arithmetic on the coefficients, band by band:
//!   [`rotation`].
//!
//! # Why a recurrence and no factorials
//!
//! The textbook K_lm = sqrt((2l+1)(l-m)!/(4π(l+m)!)) overflows f64 near
//! l = 85 and loses all precision long before. Instead the fully normalised
//! associated Legendre functions are built by the standard stable three-term
//! recurrence, and the sin^m θ · (cos mφ, sin mφ) factor is taken as the real
//! and imaginary part of (x + iy)^m. Nothing divides by sin θ, so the poles
//! are ordinary points, and the cost is O(L²) multiply-adds per direction.

pub mod arithmetic;
mod certify;
mod dering;
pub mod rotation;
mod window;

pub use arithmetic::{blend, truncation_nrms};
pub use certify::{CERTIFIED_TOLERANCE, CertifiedMinimum, Certifier, Sign, certified_minimum, certify_non_negative};
pub use dering::{OPTIMAL_ROUNDS, band2_bound, optimal_window, sloan_lower_bound, sloan_window};
pub use rotation::{Matrix3, ShRotation};
pub use window::{TABULATED_BANDS, Window, WindowKind, auto_window, min_irradiance, min_irradiance_certified};

use std::f64::consts::PI;

/// Flat index of (l, m): k = l(l+1)+m.
#[inline]
pub const fn index(l: usize, m: i32) -> usize {
    ((l * (l + 1)) as i64 + m as i64) as usize
}

/// Inverse of [`index`]: the (l, m) of flat index k.
pub fn band_and_m(k: usize) -> (usize, i32) {
    let mut l = (k as f64).sqrt() as usize;
    // Guard against rounding of the square root for large k.
    while l * l > k {
        l -= 1;
    }
    while (l + 1) * (l + 1) <= k {
        l += 1;
    }
    (l, k as i32 - (l * (l + 1)) as i32)
}

/// Number of coefficients of an order-L expansion: (L+1)².
#[inline]
pub const fn coefficient_count(order: usize) -> usize {
    (order + 1) * (order + 1)
}

/// The floating-point types the basis can be evaluated in (f64 for truth,
/// f32 for what a GPU or a fast path sees).
pub trait Real:
    Copy
    + PartialOrd
    + std::fmt::Debug
    + Send
    + Sync
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::AddAssign
    + 'static
{
    const ZERO: Self;
    fn from_f64(v: f64) -> Self;
    fn to_f64(self) -> f64;
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    #[inline]
    fn from_f64(v: f64) -> Self {
        v
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    #[inline]
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self as f64
    }
}

/// Precomputed recurrence coefficients for evaluating all Y_lm up to one
/// order. Build once per order, evaluate many directions.
#[derive(Clone, Debug)]
pub struct ShBasis<T: Real = f64> {
    order: usize,
    /// P̄_m^m / sin^m θ for each m (the diagonal seeds), including the
    /// sqrt(2) of the real basis for m > 0.
    diagonal: Vec<T>,
    /// sqrt(2m+3): seeds P̄_{m+1}^m from P̄_m^m.
    sub_diagonal: Vec<T>,
    /// (a_lm, b_lm) in P̄_l^m = a_lm (z P̄_{l-1}^m − b_lm P̄_{l-2}^m), at index(l, m).
    recurrence: Vec<(T, T)>,
}

impl<T: Real> ShBasis<T> {
    /// Tables for bands 0..=order.
    pub fn new(order: usize) -> Self {
        let n = order + 1;
        let mut diagonal = Vec::with_capacity(n);
        // P̄_0^0 = 1/sqrt(4π); P̄_m^m = sqrt((2m+1)/(2m)) P̄_{m-1}^{m-1} (sin θ factored out).
        let mut p_mm = (1.0 / (4.0 * PI)).sqrt();
        for m in 0..n {
            if m > 0 {
                p_mm *= ((2 * m + 1) as f64 / (2 * m) as f64).sqrt();
            }
            let real_factor = if m == 0 { 1.0 } else { 2f64.sqrt() };
            diagonal.push(T::from_f64(p_mm * real_factor));
        }
        let sub_diagonal = (0..n).map(|m| T::from_f64(((2 * m + 3) as f64).sqrt())).collect();
        let mut recurrence = vec![(T::ZERO, T::ZERO); coefficient_count(order)];
        for l in 2..n {
            for m in 0..l.saturating_sub(1) {
                let (lf, mf) = (l as f64, m as f64);
                let a = ((4.0 * lf * lf - 1.0) / (lf * lf - mf * mf)).sqrt();
                let b = (((lf - 1.0) * (lf - 1.0) - mf * mf) / (4.0 * (lf - 1.0) * (lf - 1.0) - 1.0)).sqrt();
                recurrence[index(l, m as i32)] = (T::from_f64(a), T::from_f64(b));
            }
        }
        ShBasis { order, diagonal, sub_diagonal, recurrence }
    }

    pub fn order(&self) -> usize {
        self.order
    }

    /// Number of values [`Self::eval`] writes.
    pub fn len(&self) -> usize {
        coefficient_count(self.order)
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// Writes Y_k(d) for k < (order+1)² into `out`. `d` must be a unit
    /// vector in the SH frame.
    pub fn eval(&self, d: [T; 3], out: &mut [T]) {
        let [x, y, z] = d;
        let n = self.order + 1;
        debug_assert!(out.len() >= self.len());
        // (c_m, s_m) = Re, Im of (x + iy)^m = sin^m θ (cos mφ, sin mφ).
        let (mut c, mut s) = (T::from_f64(1.0), T::ZERO);
        for m in 0..n {
            // Column m: P̄_l^m / sin^m θ for l = m, m+1, ... by recurrence in l.
            let p_mm = self.diagonal[m];
            let mut prev2 = p_mm; // l = m
            self.write(m, m, p_mm, c, s, out);
            if m + 1 < n {
                let mut prev1 = self.sub_diagonal[m] * z * p_mm; // l = m+1
                self.write(m + 1, m, prev1, c, s, out);
                for l in (m + 2)..n {
                    let (a, b) = self.recurrence[index(l, m as i32)];
                    let p = a * (z * prev1 - b * prev2);
                    self.write(l, m, p, c, s, out);
                    prev2 = prev1;
                    prev1 = p;
                }
            }
            // Advance (x + iy)^m to (x + iy)^(m+1).
            let next_c = c * x - s * y;
            s = c * y + s * x;
            c = next_c;
        }
    }

    #[inline]
    fn write(&self, l: usize, m: usize, p: T, c: T, s: T, out: &mut [T]) {
        if m == 0 {
            out[index(l, 0)] = p;
        } else {
            out[index(l, m as i32)] = p * c;
            out[index(l, -(m as i32))] = p * s;
        }
    }

    /// The tables in one array by k, as a shader reads them: at
    /// k = index(l, m), m ≥ 0, `[a_lm, b_lm, 0, 0]`; at k = index(m, m)
    /// also the seed P̄_m^m (√2 included for m > 0) and √(2m+3) in the
    /// last two slots. The values depend on (l, m) only, not on the order.
    pub fn packed(&self) -> Vec<[T; 4]> {
        let mut out = vec![[T::ZERO; 4]; self.len()];
        for m in 0..=self.order {
            for l in m..=self.order {
                let (a, b) = self.recurrence[index(l, m as i32)];
                out[index(l, m as i32)] = [a, b, T::ZERO, T::ZERO];
            }
            let k = index(m, m as i32);
            out[k][2] = self.diagonal[m];
            out[k][3] = self.sub_diagonal[m];
        }
        out
    }

    /// Convenience: all values at one direction in a fresh vector.
    pub fn eval_vec(&self, d: [T; 3]) -> Vec<T> {
        let mut out = vec![T::ZERO; self.len()];
        self.eval(d, &mut out);
        out
    }
}

/// Y_lm at one direction (f64). Builds tables each call: for many
/// directions use [`ShBasis`].
pub fn y_lm(l: usize, m: i32, d: [f64; 3]) -> f64 {
    ShBasis::<f64>::new(l).eval_vec(d)[index(l, m)]
}

/// Direction of spherical angles in the SH frame: (sinθ cosφ, sinθ sinφ, cosθ).
#[inline]
pub fn direction(theta: f64, phi: f64) -> [f64; 3] {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    [st * cp, st * sp, ct]
}

/// θ of the centre of row `row` of a latitude–longitude grid `height` rows
/// high: π(row+½)/H, row 0 at the top (+z). With [`grid_phi`] this is the
/// one cell-centre convention of every equirect grid in SH Lab: probes,
/// irradiance maps, grids of normals, the shaders' irradiance-map pass.
#[inline]
pub fn grid_theta(row: usize, height: usize) -> f64 {
    PI * (row as f64 + 0.5) / height as f64
}

/// φ of the centre of column `col` of a latitude–longitude grid `width`
/// wide: 2π(col+½)/W, from +x towards +y (see [`grid_theta`]).
#[inline]
pub fn grid_phi(col: usize, width: usize) -> f64 {
    2.0 * PI * (col as f64 + 0.5) / width as f64
}

/// Direction of the centre of cell (row, col) of a `width`×`height`
/// latitude–longitude grid ([`grid_theta`], [`grid_phi`]).
#[inline]
pub fn grid_direction(row: usize, col: usize, width: usize, height: usize) -> [f64; 3] {
    direction(grid_theta(row, height), grid_phi(col, width))
}

/// Â_l: the SH coefficients of the clamped cosine max(cos θ, 0), scaled so
/// that irradiance E_lm = Â_l L_lm (Ramamoorthi & Hanrahan 2001, eq. 8–9,
/// corrected per docs/errata.md item 1).
///
/// Â_0 = π, Â_1 = 2π/3, Â_l = 0 for odd l > 1, and for even l ≥ 2
/// Â_l = 2π (−1)^(l/2−1) / ((l+2)(l−1)) · l! / (2^l ((l/2)!)²).
/// The last factor is C(l, l/2) / 2^l, built as a running product of
/// (2k−1)/(2k), so no factorial is ever formed and any l is safe.
pub fn clamped_cosine(l: usize) -> f64 {
    match l {
        0 => PI,
        1 => 2.0 * PI / 3.0,
        _ if l % 2 == 1 => 0.0,
        _ => {
            let mut central = 1.0; // C(l, l/2) / 2^l
            for k in 1..=l / 2 {
                central *= (2 * k - 1) as f64 / (2 * k) as f64;
            }
            let sign = if (l / 2 - 1).is_multiple_of(2) { 1.0 } else { -1.0 };
            2.0 * PI * sign / (((l + 2) * (l - 1)) as f64) * central
        }
    }
}

/// Legendre P_l(x) by the three-term recurrence.
pub fn legendre(l: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if l == 0 {
        return p0;
    }
    for k in 1..l {
        let p2 = ((2 * k + 1) as f64 * x * p1 - k as f64 * p0) / (k + 1) as f64;
        (p0, p1) = (p1, p2);
    }
    p1
}

/// Steps of the midpoint rule [`phong_lobe`] integrates θ ∈ [0, π/2] with.
pub const PHONG_LOBE_STEPS: usize = 4096;

/// Λ_l of a Phong lobe max(0, cos θ)^s about the reflected direction:
/// its band-l response normalised to band 0,
/// Λ_l = ∫ cos^s θ P_l(cos θ) dω / ∫ cos^s θ dω (by quadrature). The
/// clamped cosine is s = 1 (and then Λ_l = Â_l / π). A glossy lobe (large
/// s) keeps many bands where the diffuse one keeps three.
pub fn phong_lobe(l: usize, s: f64) -> f64 {
    let h = std::f64::consts::FRAC_PI_2 / PHONG_LOBE_STEPS as f64;
    let (mut top, mut bottom) = (0.0, 0.0);
    for i in 0..PHONG_LOBE_STEPS {
        let t = (i as f64 + 0.5) * h;
        let w = t.cos().powf(s) * t.sin();
        top += w * legendre(l, t.cos());
        bottom += w;
    }
    top / bottom
}

/// Ramamoorthi & Hanrahan 2002's approximation of [`phong_lobe`] for
/// large s: Λ_l ≈ exp(−l²/2s). Derivation: cos^s θ ≈ exp(−sθ²/2) and
/// P_l(cos θ) ≈ J_0(lθ) near θ = 0, and the Hankel transform of a Gaussian,
/// ∫ e^{−sθ²/2} J_0(lθ) θ dθ / ∫ e^{−sθ²/2} θ dθ = e^{−l²/2s}.
pub fn phong_lobe_approx(l: usize, s: f64) -> f64 {
    (-((l * l) as f64) / (2.0 * s)).exp()
}

/// RGB SH coefficients in k order.
pub type Coefficients = Vec<[f64; 3]>;

/// Order of a coefficient vector, or None if its length is not a square.
pub fn order_of(coefficients: &[[f64; 3]]) -> Option<usize> {
    let n = coefficients.len();
    let order = (n as f64).sqrt().round() as usize;
    (order >= 1 && order * order == n).then(|| order - 1)
}

/// Truncates (or zero-pads) radiance coefficients to `order` and applies a
/// window: L_lm · w_l.
pub fn windowed(radiance: &[[f64; 3]], order: usize, window: &Window) -> Coefficients {
    (0..coefficient_count(order))
        .map(|k| {
            let (l, _) = band_and_m(k);
            let w = window.weight(l);
            radiance.get(k).map_or([0.0; 3], |c| c.map(|v| v * w))
        })
        .collect()
}

/// Irradiance coefficients E_lm = Â_l w_l L_lm up to `order`.
pub fn irradiance_coefficients(radiance: &[[f64; 3]], order: usize, window: &Window) -> Coefficients {
    let mut e = windowed(radiance, order, window);
    for (k, c) in e.iter_mut().enumerate() {
        let a = clamped_cosine(band_and_m(k).0);
        *c = c.map(|v| v * a);
    }
    e
}

/// Evaluates Σ_k c_k Y_k(d) per channel using a prepared basis and scratch.
pub fn evaluate_with(basis: &ShBasis<f64>, coefficients: &[[f64; 3]], d: [f64; 3], scratch: &mut [f64]) -> [f64; 3] {
    basis.eval(d, scratch);
    let mut sum = [0.0; 3];
    for (c, y) in coefficients.iter().zip(scratch.iter()) {
        for ch in 0..3 {
            sum[ch] += c[ch] * y;
        }
    }
    sum
}

/// Evaluates an SH expansion per channel at one direction.
pub fn evaluate(coefficients: &[[f64; 3]], d: [f64; 3]) -> [f64; 3] {
    let order = order_of(coefficients).unwrap_or(0);
    let basis = ShBasis::new(order);
    let mut scratch = vec![0.0; basis.len()];
    evaluate_with(&basis, &coefficients[..basis.len().min(coefficients.len())], d, &mut scratch)
}

/// The mean of a function over the sphere, L_00 Y_00 = L_00 / √(4π),
/// averaged over the three channels.
pub fn mean_value(coefficients: &[[f64; 3]]) -> f64 {
    coefficients.first().map_or(0.0, |c| (c[0] + c[1] + c[2]) / 3.0) / (4.0 * PI).sqrt()
}

/// Per-band energy Σ_m L_lm² per channel: invariant under rotation of the
/// environment, so it compares probes given in different layouts.
pub fn band_energies(coefficients: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let order = order_of(coefficients).unwrap_or(0);
    let mut out = vec![[0.0; 3]; order + 1];
    for (k, c) in coefficients.iter().enumerate() {
        let (l, _) = band_and_m(k);
        if l <= order {
            for ch in 0..3 {
                out[l][ch] += c[ch] * c[ch];
            }
        }
    }
    out
}

/// The five constants of the 9-term irradiance polynomial, derived from Â_l
/// and the basis normalisation (not typed in):
/// c1 = Â_2 · sqrt(15/16π), c2 = Â_1 · sqrt(3/4π) / 2, c3 = 3 Â_2 · sqrt(5/16π),
/// c4 = Â_0 · sqrt(1/4π), c5 = Â_2 · sqrt(5/16π).
/// They evaluate to 0.429043, 0.5116634, 0.7431239, 0.886227, 0.247708: the
/// paper prints c2 = 0.511664 and c3 = 0.743125, one unit high in the sixth decimal.
pub fn polynomial_constants() -> [f64; 5] {
    let y22 = (15.0 / (16.0 * PI)).sqrt();
    let y1 = (3.0 / (4.0 * PI)).sqrt();
    let y20 = (5.0 / (16.0 * PI)).sqrt();
    let y00 = (1.0 / (4.0 * PI)).sqrt();
    let (a0, a1, a2) = (clamped_cosine(0), clamped_cosine(1), clamped_cosine(2));
    [a2 * y22, a1 * y1 / 2.0, 3.0 * a2 * y20, a0 * y00, a2 * y20]
}

/// The 9-term polynomial (docs/errata.md item 3), from radiance L_lm of one
/// channel (at least 9 coefficients, k order):
/// E(n) = c1 L22 (x²−y²) + c3 L20 z² + c4 L00 − c5 L20
///      + 2c1 (L2−2 xy + L21 xz + L2−1 yz) + 2c2 (L11 x + L1−1 y + L10 z).
pub fn irradiance_polynomial(l: &[f64], n: [f64; 3]) -> f64 {
    let [c1, c2, c3, c4, c5] = polynomial_constants();
    let [x, y, z] = n;
    c1 * l[8] * (x * x - y * y) + c3 * l[6] * z * z + c4 * l[0] - c5 * l[6]
        + 2.0 * c1 * (l[4] * x * y + l[7] * x * z + l[5] * y * z)
        + 2.0 * c2 * (l[3] * x + l[1] * y + l[2] * z)
}

/// The symmetric 4×4 matrix M of one channel, E(n) = n^T M n with
/// n = (x, y, z, 1) (docs/errata.md item 4). Row-major.
pub fn irradiance_matrix(l: &[f64]) -> [[f64; 4]; 4] {
    let [c1, c2, c3, c4, c5] = polynomial_constants();
    let (l00, l1m1, l10, l11) = (l[0], l[1], l[2], l[3]);
    let (l2m2, l2m1, l20, l21, l22) = (l[4], l[5], l[6], l[7], l[8]);
    [
        [c1 * l22, c1 * l2m2, c1 * l21, c2 * l11],
        [c1 * l2m2, -c1 * l22, c1 * l2m1, c2 * l1m1],
        [c1 * l21, c1 * l2m1, c3 * l20, c2 * l10],
        [c2 * l11, c2 * l1m1, c2 * l10, c4 * l00 - c5 * l20],
    ]
}

/// The three matrices (R, G, B) of an RGB radiance expansion of order ≥ 2.
pub fn irradiance_matrices(radiance: &[[f64; 3]]) -> Option<[[[f64; 4]; 4]; 3]> {
    if radiance.len() < 9 {
        return None;
    }
    let channel = |ch: usize| -> Vec<f64> { radiance[..9].iter().map(|c| c[ch]).collect() };
    Some([irradiance_matrix(&channel(0)), irradiance_matrix(&channel(1)), irradiance_matrix(&channel(2))])
}

/// n^T M n with n = (x, y, z, 1).
pub fn apply_matrix(m: &[[f64; 4]; 4], n: [f64; 3]) -> f64 {
    let v = [n[0], n[1], n[2], 1.0];
    let mut sum = 0.0;
    for i in 0..4 {
        for j in 0..4 {
            sum += v[i] * m[i][j] * v[j];
        }
    }
    sum
}
