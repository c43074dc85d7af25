//! Rotating lighting is arithmetic on its coefficients.
//!
//! Turn an environment by a rotation R and each band of its SH expansion
//! turns on its own: band l's 2l+1 coefficients are multiplied by one
//! (2l+1)×(2l+1) orthogonal matrix D_l(R), and no energy ever moves from
//! one band to another (a rotated cosine lobe is still as smooth as it
//! was). That is why games can rotate or blend SH lighting for the price
//! of a few small matrix products, and why the irradiance filter Â_l, which
//! only depends on l, commutes with rotation.
//!
//! # What "rotate by R" means here
//!
//! Rotating the environment by R moves a light that was at direction d to
//! R·d. The rotated radiance is L'(ω) = L(Rᵀω), and its coefficients are
//! L'_l = D_l(R) L_l per band, where D_l is defined by
//! Y_l(R·ω) = D_l(R) Y_l(ω) (Y_l the column of band l's 2l+1 functions in
//! m = −l..=l order). So a single bright texel at d, whose coefficients are
//! Y_lm(d)·L·Δω, rotates to exactly Y_lm(R·d)·L·Δω. D(A)·D(B) = D(AB).
//!
//! # How D_l is built: Ivanic–Ruedenberg
//!
//! Band 0 is the 1×1 identity. Band 1 is R itself, read in SH Lab's basis
//! order (y, z, x): Y_1 = c·(y, z, x), so D_1[i][j] = R[p(i)][p(j)] with
//! p = (1, 2, 0). SH Lab has no Condon–Shortley phase, so no signs appear
//! (google/spherical-harmonics, whose basis has −y and −x in band 1, negates
//! four of these entries; its recurrence is the same).
//!
//! Every higher band follows from band 1 and band l−1 by the recurrence of
//! Ivanic & Ruedenberg, "Rotation Matrices for Real Spherical Harmonics.
//! Direct Determination by Recursion", J. Phys. Chem. 100 (1996) 6342, with
//! the corrections of their 1998 erratum (J. Phys. Chem. A 102, 9099), as
//! google/spherical-harmonics (sh/spherical_harmonics.cc,
//! `ComputeBandRotation`) implements and documents them, including its
//! note on the m < 0 case of V. Each entry is u·U + v·V + w·W, a handful of
//! products of entries of D_1 and D_{l−1}: O(l²) per band, O(L³) for all
//! bands to order L, no trigonometry, no Euler angles (so no gimbal
//! singularity), and accurate to ~1e-14 at l = 16 (tested).
//!
//! The alternative, ZYZ Euler angles with fixed 90° rotations about x
//! between z-rotations, costs the same order but needs stored 90° blocks
//! per band and an Euler decomposition that is ill-conditioned near its
//! singular angles; the recurrence needs neither.
//!
//! # Reflections
//!
//! A change of frame can be a reflection (SH Lab's world → probe map has
//! determinant −1). Since Y_l(−ω) = (−1)^l Y_l(ω), an orthogonal M with
//! det M = −1 has D_l(M) = (−1)^l D_l(−M), and −M is a rotation; so
//! [`ShRotation::new`] accepts any orthogonal 3×3 matrix.

use super::{Real, coefficient_count, index};

/// A 3×3 matrix, row-major: `m[row][column]`, acting on column vectors.
pub type Matrix3 = [[f64; 3]; 3];

/// The 3×3 identity.
pub const IDENTITY: Matrix3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// How far from orthogonal (max |MᵀM − I|) a matrix given to
/// [`ShRotation::new`] may be: a rotation built from f64 axis-angle or
/// composed from a few of them is orthogonal to ~1e-15.
pub const ORTHOGONALITY_TOLERANCE: f64 = 1e-9;

/// The right-handed rotation by `angle` radians about `axis` (need not be
/// unit length; a zero axis gives the identity), by Rodrigues' formula.
pub fn axis_angle(axis: [f64; 3], angle: f64) -> Matrix3 {
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if n == 0.0 {
        return IDENTITY;
    }
    let [x, y, z] = axis.map(|a| a / n);
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]
}

/// The matrix product a·b (apply b first, then a).
pub fn multiply(a: &Matrix3, b: &Matrix3) -> Matrix3 {
    let mut out = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            out[r][c] = (0..3).map(|k| a[r][k] * b[k][c]).sum();
        }
    }
    out
}

/// Mᵀ (the inverse of a rotation).
pub fn transpose(m: &Matrix3) -> Matrix3 {
    let mut out = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            out[r][c] = m[c][r];
        }
    }
    out
}

/// M·v.
pub fn apply(m: &Matrix3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

/// det M (+1 for a rotation, −1 for a reflection).
pub fn determinant(m: &Matrix3) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// The 3×3 matrix whose columns are the images of the unit axes under a
/// linear map `f` (e.g. a frame change such as `probe::world_to_probe`).
pub fn matrix_of(f: impl Fn([f64; 3]) -> [f64; 3]) -> Matrix3 {
    let columns = [f([1.0, 0.0, 0.0]), f([0.0, 1.0, 0.0]), f([0.0, 0.0, 1.0])];
    let mut m = [[0.0; 3]; 3];
    for (c, column) in columns.iter().enumerate() {
        for r in 0..3 {
            m[r][c] = column[r];
        }
    }
    m
}

/// max |MᵀM − I|: 0 for an orthogonal matrix.
pub fn orthogonality_error(m: &Matrix3) -> f64 {
    let mtm = multiply(&transpose(m), m);
    let mut worst: f64 = 0.0;
    for r in 0..3 {
        for c in 0..3 {
            let target = if r == c { 1.0 } else { 0.0 };
            worst = worst.max((mtm[r][c] - target).abs());
        }
    }
    worst
}

/// Why a matrix cannot rotate SH coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct NotOrthogonal {
    /// max |MᵀM − I| of the matrix given.
    pub error: f64,
}

impl std::fmt::Display for NotOrthogonal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "not a rotation: max |MᵀM − I| = {:.3e} (over {ORTHOGONALITY_TOLERANCE:e}); rotations of SH need an orthogonal 3×3 matrix",
            self.error
        )
    }
}

impl std::error::Error for NotOrthogonal {}

/// The per-band matrices D_l(M), l = 0..=order, of an orthogonal 3×3 M:
/// build once, apply to many coefficient vectors. `T = f32` gives the f32
/// variant (blocks computed in f64, then rounded once).
#[derive(Clone, Debug)]
pub struct ShRotation<T: Real = f64> {
    order: usize,
    matrix: Matrix3,
    /// Band l's (2l+1)×(2l+1) block, row-major, rows and columns m = −l..=l.
    bands: Vec<Vec<T>>,
}

impl<T: Real> ShRotation<T> {
    /// D_l(M) for bands 0..=order. `matrix` maps old directions to new ones
    /// (a light at d ends at M·d); it must be orthogonal (a rotation, or a
    /// rotation times −1 for a change to a mirrored frame).
    pub fn new(matrix: Matrix3, order: usize) -> Result<Self, NotOrthogonal> {
        let error = orthogonality_error(&matrix);
        if error.is_nan() || error > ORTHOGONALITY_TOLERANCE {
            return Err(NotOrthogonal { error });
        }
        let bands =
            band_matrices(&matrix, order).into_iter().map(|band| band.into_iter().map(T::from_f64).collect()).collect();
        Ok(ShRotation { order, matrix, bands })
    }

    /// Highest band rotated.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The 3×3 matrix this rotation was built from.
    pub fn matrix(&self) -> &Matrix3 {
        &self.matrix
    }

    /// Band l's block D_l, row-major, (2l+1)² entries, rows and columns in
    /// m = −l..=l order (the order of k = l(l+1)+m).
    pub fn band(&self, l: usize) -> &[T] {
        &self.bands[l]
    }

    /// Rotates one channel: out_l = D_l · c_l for each band. `coefficients`
    /// holds whole bands, and may hold fewer than the rotation, never more
    /// (that panics: build the rotation at the coefficients' order).
    pub fn apply_channel(&self, coefficients: &[T]) -> Vec<T> {
        let mut out = vec![T::ZERO; coefficients.len()];
        self.for_each_band(coefficients.len(), |l, start, block| {
            let n = 2 * l + 1;
            for row in 0..n {
                let mut sum = T::ZERO;
                for col in 0..n {
                    sum += block[row * n + col] * coefficients[start + col];
                }
                out[start + row] = sum;
            }
        });
        out
    }

    /// Rotates RGB coefficients (k order), band by band.
    pub fn apply(&self, coefficients: &[[T; 3]]) -> Vec<[T; 3]> {
        let mut out = vec![[T::ZERO; 3]; coefficients.len()];
        self.for_each_band(coefficients.len(), |l, start, block| {
            let n = 2 * l + 1;
            for row in 0..n {
                let mut sum = [T::ZERO; 3];
                for col in 0..n {
                    let d = block[row * n + col];
                    let c = coefficients[start + col];
                    for ch in 0..3 {
                        sum[ch] += d * c[ch];
                    }
                }
                out[start + row] = sum;
            }
        });
        out
    }

    fn for_each_band(&self, len: usize, mut f: impl FnMut(usize, usize, &[T])) {
        assert!(
            len <= coefficient_count(self.order),
            "{len} coefficients need a rotation of a higher order than {}",
            self.order
        );
        let mut l = 0;
        while coefficient_count(l) <= len && l <= self.order {
            f(l, index(l, -(l as i32)), &self.bands[l]);
            l += 1;
        }
    }
}

/// Rotates RGB coefficients of any order by an orthogonal matrix (builds
/// the blocks for this one use; keep an [`ShRotation`] for many).
pub fn rotate(coefficients: &[[f64; 3]], matrix: &Matrix3) -> Result<Vec<[f64; 3]>, NotOrthogonal> {
    let order = super::order_of(coefficients).unwrap_or(0);
    Ok(ShRotation::<f64>::new(*matrix, order)?.apply(coefficients))
}

/// D_l(M) for l = 0..=order in f64, by the Ivanic–Ruedenberg recurrence.
fn band_matrices(matrix: &Matrix3, order: usize) -> Vec<Vec<f64>> {
    // A reflection: build the rotation −M, then D_l(M) = (−1)^l D_l(−M).
    let mirrored = determinant(matrix) < 0.0;
    let r = if mirrored { matrix.map(|row| row.map(|v| -v)) } else { *matrix };
    let mut bands: Vec<Vec<f64>> = Vec::with_capacity(order + 1);
    bands.push(vec![1.0]);
    if order >= 1 {
        // Basis order (y, z, x): entry (i, j) of band 1 is R[p(i)][p(j)].
        const P: [usize; 3] = [1, 2, 0];
        let mut band1 = vec![0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                band1[i * 3 + j] = r[P[i]][P[j]];
            }
        }
        bands.push(band1);
    }
    for l in 2..=order {
        let next = next_band(l, &bands[1], &bands[l - 1]);
        bands.push(next);
    }
    if mirrored {
        for (l, band) in bands.iter_mut().enumerate() {
            if l % 2 == 1 {
                band.iter_mut().for_each(|v| *v = -*v);
            }
        }
    }
    bands
}

/// Band l from band 1 and band l−1 (Ivanic & Ruedenberg 1996, Tables 1–2,
/// with the 1998 corrections; names as in the paper: u, v, w and U, V, W,
/// and the helper P). Indices are centred: m, n ∈ −l..=l.
fn next_band(l: usize, band1: &[f64], previous: &[f64]) -> Vec<f64> {
    let li = l as i32;
    let size = 2 * l + 1;
    let prev_size = 2 * l - 1;
    let r1 = |i: i32, j: i32| band1[((i + 1) * 3 + (j + 1)) as usize];
    let rp = |i: i32, j: i32| previous[((i + li - 1) as usize) * prev_size + (j + li - 1) as usize];
    let p = |i: i32, a: i32, b: i32| -> f64 {
        if b == li {
            r1(i, 1) * rp(a, li - 1) - r1(i, -1) * rp(a, -li + 1)
        } else if b == -li {
            r1(i, 1) * rp(a, -li + 1) + r1(i, -1) * rp(a, li - 1)
        } else {
            r1(i, 0) * rp(a, b)
        }
    };
    let delta = |a: i32, b: i32| if a == b { 1.0 } else { 0.0 };
    let mut out = vec![0.0; size * size];
    for m in -li..=li {
        for n in -li..=li {
            let d0 = delta(m, 0);
            let denominator = if n.abs() == li { (2 * li * (2 * li - 1)) as f64 } else { ((li + n) * (li - n)) as f64 };
            let am = m.abs();
            let mut value = 0.0;
            // u = 0 exactly when |m| = l (and U would index outside band l−1).
            if am < li {
                let u = (((li + m) * (li - m)) as f64 / denominator).sqrt();
                value += u * p(0, m, n);
            }
            let v = 0.5 * ((1.0 + d0) * ((li + am - 1) * (li + am)) as f64 / denominator).sqrt() * (1.0 - 2.0 * d0);
            let big_v = if m == 0 {
                p(1, 1, n) + p(-1, -1, n)
            } else if m > 0 {
                p(1, m - 1, n) * (1.0 + delta(m, 1)).sqrt() - p(-1, -m + 1, n) * (1.0 - delta(m, 1))
            } else {
                // The erratum: (1 − δ) on the first term, √(1 + δ) on the
                // second (google/spherical-harmonics derives the same).
                p(1, m + 1, n) * (1.0 - delta(m, -1)) + p(-1, -m - 1, n) * (1.0 + delta(m, -1)).sqrt()
            };
            value += v * big_v;
            // w = 0 exactly when m = 0 or |m| ≥ l − 1.
            if m != 0 && am < li - 1 {
                let w = -0.5 * (((li - am - 1) * (li - am)) as f64 / denominator).sqrt();
                let big_w = if m > 0 { p(1, m + 1, n) + p(-1, -m - 1, n) } else { p(1, m - 1, n) - p(-1, -m + 1, n) };
                value += w * big_w;
            }
            out[((m + li) as usize) * size + (n + li) as usize] = value;
        }
    }
    out
}
