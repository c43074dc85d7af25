//! Physics and mathematics: spherical harmonics with the Condon–Shortley
//! phase (−1)^m, complex and real, l-major (k = l(l+1)+m, m = −l..=l), any
//! order, in the probe frame (z up, φ from +x toward +y).
//!
//! * Complex (Jackson; `scipy.special.sph_harm`, SHTOOLS `csphase=-1`):
//!   Y_l^m = (−1)^m N_lm P_l^m(cos θ) e^{imφ}, orthonormal, with
//!   Y_l^{−m} = (−1)^m conj(Y_l^m). In SH Lab's real basis Y_lm (no phase),
//!   Y_l^m = (−1)^m (Y_l,m + i Y_l,−m)/√2 for m > 0, so radiance L has
//!   f_l^m = ∫ L conj(Y_l^m) = (−1)^m (L_l,m − i L_l,−m)/√2,
//!   f_l^{−m} = (L_l,m + i L_l,−m)/√2, f_l^0 = L_l0.
//! * Real with the phase (Wikipedia's table "with Condon–Shortley phase",
//!   google/spherical-harmonics, Filament's `computeSH`): Y^CS_lm =
//!   (−1)^m Y_lm, so L^CS_lm = (−1)^m L_lm: L1−1, L11, L2−1, L21 flip sign.
//!
//! SH Lab writes both; it reads `real` when present, else `complex`.

use super::{condon_shortley, count, json, rgb};
use crate::sh::{self, band_and_m, index};
use std::f64::consts::SQRT_2;

pub(super) fn write(radiance: &[[f64; 3]]) -> String {
    let order = sh::order_of(radiance).unwrap_or(0);
    let real: Vec<[f64; 3]> = radiance.iter().enumerate().map(|(k, c)| c.map(|v| v * condon_shortley(k))).collect();
    let mut complex = Vec::new();
    for k in 0..radiance.len() {
        let (l, m) = band_and_m(k);
        let (re, im) = complex_coefficient(radiance, l, m);
        complex.push(serde_json::json!({ "l": l, "m": m, "re": re, "im": im }));
    }
    let value = serde_json::json!({
        "convention": "Condon-Shortley phase; real: Y_lm^CS = (-1)^m Y_lm (SH Lab's real basis); complex: Y_l^m = (-1)^m N P_l^m e^{i m phi}; f_lm = integral of L conj(Y_l^m)",
        "frame": "probe frame: z up, phi from +x toward +y; world (x, y, z) = (-y, z, x) of this frame",
        "order": order,
        "real": real,
        "complex": complex,
    });
    serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
}

/// f_l^m (real and imaginary parts, per channel) of SH Lab coefficients.
fn complex_coefficient(radiance: &[[f64; 3]], l: usize, m: i32) -> ([f64; 3], [f64; 3]) {
    let a = radiance[index(l, m.abs())];
    let b = radiance[index(l, -m.abs())];
    if m == 0 {
        return (a, [0.0; 3]);
    }
    let sign = if m.rem_euclid(2) == 1 { -1.0 } else { 1.0 };
    if m > 0 {
        (a.map(|v| sign * v / SQRT_2), b.map(|v| -sign * v / SQRT_2))
    } else {
        (a.map(|v| v / SQRT_2), b.map(|v| v / SQRT_2))
    }
}

pub(super) fn read(text: &str) -> Result<Vec<[f64; 3]>, String> {
    let value = json("physics", text)?;
    if let Some(real) = value.get("real") {
        let items = real.as_array().ok_or("physics: 'real' must be an array of [r, g, b]")?;
        check_square(items.len())?;
        return items
            .iter()
            .enumerate()
            .map(|(k, v)| rgb("physics", &format!("real[{k}]"), Some(v)).map(|c| c.map(|x| x * condon_shortley(k))))
            .collect();
    }
    let items =
        value.get("complex").and_then(|v| v.as_array()).ok_or("physics: neither 'real' nor 'complex' is present")?;
    check_square(items.len())?;
    let mut out = vec![[0.0; 3]; items.len()];
    for item in items {
        let l = item.get("l").and_then(|v| v.as_u64()).ok_or("physics: each complex entry needs 'l'")? as usize;
        let m = item.get("m").and_then(|v| v.as_i64()).ok_or("physics: each complex entry needs 'm'")? as i32;
        if m.unsigned_abs() as usize > l || index(l, m) >= out.len() {
            return Err(format!("physics: (l, m) = ({l}, {m}) is outside the listed order"));
        }
        let re = rgb("physics", "re", item.get("re"))?;
        let im = rgb("physics", "im", item.get("im"))?;
        // Invert complex_coefficient from the m ≥ 0 entries.
        if m == 0 {
            out[index(l, 0)] = re;
        } else if m > 0 {
            let sign = if m.rem_euclid(2) == 1 { -1.0 } else { 1.0 };
            out[index(l, m)] = re.map(|v| sign * v * SQRT_2);
            out[index(l, -m)] = im.map(|v| -sign * v * SQRT_2);
        }
    }
    Ok(out)
}

fn check_square(n: usize) -> Result<(), String> {
    let order = (n as f64).sqrt().round() as usize;
    if n == 0 || count(order.saturating_sub(1)) != n {
        return Err(format!("physics: {n} coefficients is not (L+1)² for any order L"));
    }
    Ok(())
}
