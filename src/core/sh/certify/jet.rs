//! Second-order jets on the sphere: the value, gradient and Hessian of an
//! SH expansion in the gnomonic chart at a point, carried through the same
//! recurrence as [`crate::sh::ShBasis`] (the [`Evaluator`]), and the small
//! vector helpers the certificate's geometry needs.

use crate::sh::{ShBasis, index};

/// A second-order jet in two variables (s, t): value, gradient and Hessian.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Jet {
    pub(super) v: f64,
    pub(super) d1: f64,
    pub(super) d2: f64,
    pub(super) d11: f64,
    pub(super) d12: f64,
    pub(super) d22: f64,
}

impl Jet {
    #[inline]
    pub(super) fn constant(v: f64) -> Jet {
        Jet { v, ..Jet::default() }
    }

    #[inline]
    pub(super) fn scale(self, a: f64) -> Jet {
        Jet { v: a * self.v, d1: a * self.d1, d2: a * self.d2, d11: a * self.d11, d12: a * self.d12, d22: a * self.d22 }
    }

    #[inline]
    pub(super) fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            d1: self.d1 * o.v + self.v * o.d1,
            d2: self.d2 * o.v + self.v * o.d2,
            d11: self.d11 * o.v + 2.0 * self.d1 * o.d1 + self.v * o.d11,
            d12: self.d12 * o.v + self.d1 * o.d2 + self.d2 * o.d1 + self.v * o.d12,
            d22: self.d22 * o.v + 2.0 * self.d2 * o.d2 + self.v * o.d22,
        }
    }

    #[inline]
    pub(super) fn sub(self, o: Jet) -> Jet {
        Jet {
            v: self.v - o.v,
            d1: self.d1 - o.d1,
            d2: self.d2 - o.d2,
            d11: self.d11 - o.d11,
            d12: self.d12 - o.d12,
            d22: self.d22 - o.d22,
        }
    }

    #[inline]
    pub(super) fn add_scaled(&mut self, o: Jet, a: f64) {
        self.v += a * o.v;
        self.d1 += a * o.d1;
        self.d2 += a * o.d2;
        self.d11 += a * o.d11;
        self.d12 += a * o.d12;
        self.d22 += a * o.d22;
    }
}

/// Two unit tangents at p, orthogonal to p and to each other.
pub(super) fn tangent_frame(p: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let a = if p[2].abs() < 0.9 { [0.0, 0.0, 1.0] } else { [1.0, 0.0, 0.0] };
    let e1 = normalize(cross(a, p));
    (e1, cross(p, e1))
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(super) fn normalize(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    if n > 0.0 { a.map(|v| v / n) } else { [0.0, 0.0, 1.0] }
}

/// Geodesic distance between unit vectors (accurate for small angles too).
pub(super) fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let c = cross(a, b);
    dot(c, c).sqrt().atan2(dot(a, b))
}

/// Jets of every band of an expansion at one point, per channel: the
/// building block both for evaluating a windowed expansion and for the
/// linear constraints of the optimal window.
#[derive(Debug)]
pub(super) struct Evaluator {
    basis: ShBasis<f64>,
}

impl Evaluator {
    pub(super) fn new(order: usize) -> Evaluator {
        Evaluator { basis: ShBasis::new(order) }
    }

    pub(super) fn order(&self) -> usize {
        self.basis.order
    }

    /// Per-band, per-channel jets of Σ_m c_lm Y_lm at p, in the gnomonic
    /// chart at p spanned by (e1, e2): `out[l][ch]`.
    pub(super) fn band_jets(&self, coefficients: &[[f64; 3]], p: [f64; 3], out: &mut [[Jet; 3]]) {
        let (e1, e2) = tangent_frame(p);
        // q(s, t) = (p + s e1 + t e2) / sqrt(1 + s² + t²) to second order.
        let coordinate = |i: usize| Jet { v: p[i], d1: e1[i], d2: e2[i], d11: -p[i], d12: 0.0, d22: -p[i] };
        let (x, y, z) = (coordinate(0), coordinate(1), coordinate(2));
        let n = self.order() + 1;
        for o in out.iter_mut().take(n) {
            *o = [Jet::default(); 3];
        }
        let coefficient = |k: usize| coefficients.get(k).copied().unwrap_or([0.0; 3]);
        let (mut c, mut s) = (Jet::constant(1.0), Jet::default());
        for m in 0..n {
            let accumulate = |l: usize, p_lm: Jet, out: &mut [[Jet; 3]]| {
                if m == 0 {
                    let k = coefficient(index(l, 0));
                    for ch in 0..3 {
                        out[l][ch].add_scaled(p_lm, k[ch]);
                    }
                } else {
                    let (pc, ps) = (p_lm.mul(c), p_lm.mul(s));
                    let (kc, ks) = (coefficient(index(l, m as i32)), coefficient(index(l, -(m as i32))));
                    for ch in 0..3 {
                        out[l][ch].add_scaled(pc, kc[ch]);
                        out[l][ch].add_scaled(ps, ks[ch]);
                    }
                }
            };
            let p_mm = Jet::constant(self.basis.diagonal[m]);
            accumulate(m, p_mm, out);
            if m + 1 < n {
                let mut prev2 = p_mm;
                let mut prev1 = z.mul(p_mm).scale(self.basis.sub_diagonal[m]);
                accumulate(m + 1, prev1, out);
                for l in (m + 2)..n {
                    let (a, b) = self.basis.recurrence[index(l, m as i32)];
                    let p_lm = z.mul(prev1).sub(prev2.scale(b)).scale(a);
                    accumulate(l, p_lm, out);
                    prev2 = prev1;
                    prev1 = p_lm;
                }
            }
            let next_c = c.mul(x).sub(s.mul(y));
            s = c.mul(y).add(s.mul(x));
            c = next_c;
        }
    }
}

impl Jet {
    #[inline]
    pub(super) fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            d1: self.d1 + o.d1,
            d2: self.d2 + o.d2,
            d11: self.d11 + o.d11,
            d12: self.d12 + o.d12,
            d22: self.d22 + o.d22,
        }
    }
}
