//! The brute-force reference both deringing test files hold the certified
//! minimum against: an SH expansion evaluated on a fine grid of cell centres.

use shlab_core::sh::{self, ShBasis};

/// Brute force on a `width`×`height` grid of cell centres (`sh::grid_direction`):
/// (min, max) per channel. Separable: per row the Legendre part, per column
/// Σ_m A_m cos mφ + B_m sin mφ.
pub fn brute_force(coefficients: &[[f64; 3]], width: usize, height: usize) -> ([f64; 3], [f64; 3]) {
    let order = sh::order_of(coefficients).expect("square length");
    let basis = ShBasis::<f64>::new(order);
    let mut n = vec![0.0; basis.len()];
    let trig: Vec<(f64, f64)> = (0..width)
        .flat_map(|j| {
            let phi = sh::grid_phi(j, width);
            (0..=order).map(move |m| ((m as f64 * phi).cos(), (m as f64 * phi).sin()))
        })
        .collect();
    let (mut min, mut max) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for i in 0..height {
        let theta = sh::grid_theta(i, height);
        // At φ = 0, Y_lm (m > 0) is the θ part of both Y_l±m.
        basis.eval([theta.sin(), 0.0, theta.cos()], &mut n);
        let mut a = vec![[0.0; 3]; order + 1];
        let mut b = vec![[0.0; 3]; order + 1];
        for l in 0..=order {
            for m in 0..=l {
                let k = sh::index(l, m as i32);
                for ch in 0..3 {
                    a[m][ch] += coefficients[k][ch] * n[k];
                    if m > 0 {
                        b[m][ch] += coefficients[sh::index(l, -(m as i32))][ch] * n[k];
                    }
                }
            }
        }
        for j in 0..width {
            let mut v = [0.0; 3];
            for m in 0..=order {
                let (c, s) = trig[j * (order + 1) + m];
                for ch in 0..3 {
                    v[ch] += a[m][ch] * c + b[m][ch] * s;
                }
            }
            for ch in 0..3 {
                min[ch] = min[ch].min(v[ch]);
                max[ch] = max[ch].max(v[ch]);
            }
        }
    }
    (min, max)
}
