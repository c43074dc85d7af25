//! What a student sees when one convention is read as another: the four
//! classic SH lighting bugs, each as the radiance (SH Lab's, probe frame)
//! that the misreading engine ends up showing.
//!
//! * **y-flip** (a shader or exporter with y down, e.g. a flipped cubemap
//!   face or image row order): the light comes from below; the sky lights
//!   the floor side of every object.
//! * **missing π**: E(n) handed to a shader that multiplies by the diffuse
//!   colour as if it were E(n)/π (Filament's convention) makes every
//!   surface π ≈ 3.14× too bright; the other way round, π× too dark.
//! * **pre-scaled read as raw**: Filament's pre-scaled numbers c_k·(Â_l/π)·L_k
//!   pasted where raw radiance is expected (three.js `fromArray`) are scaled
//!   per band: band 0 by 0.28·1, band 1 by 0.49·2/3, band 2 by about
//!   0.3..1.1·1/4, so the light is dim and flatter than it should be (and,
//!   as the two engines put a panorama a quarter turn apart, turned too).
//! * **Condon–Shortley signs**: the (−1)^m of physics' basis functions
//!   applied or dropped flips L1−1, L11, L2−1, L21. Since
//!   cos(m(φ+π)) = (−1)^m cos mφ, that is exactly the lighting turned 180°
//!   about the up axis: the bright side of every object swaps front and
//!   back, which is why the bug looks like "my light is on the wrong side".
//! * **another engine's frame**: every engine puts the same panorama in its
//!   own frame (three.js its centre at +X, Filament at +Z, a quarter turn
//!   apart), so numbers made for three.js and pasted into Filament light
//!   the scene from a quarter turn away from where the background shows
//!   the light.

use super::{Engine, condon_shortley, numbers, to_frame};
use crate::sh::Coefficients;
use std::f64::consts::PI;

/// A convention read as another.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mistake {
    /// World y negated (probe frame: z negated).
    YFlip,
    /// E where E/π is expected: π× too bright.
    MissingPi,
    /// Filament's pre-scaled numbers read as three.js's raw radiance.
    PreScaledAsRaw,
    /// The Condon–Shortley sign (−1)^m dropped (or added).
    CondonShortley,
    /// three.js's numbers (its frame) used as Filament's (its frame).
    WrongEngine,
}

impl Mistake {
    pub const ALL: [Mistake; 5] =
        [Mistake::YFlip, Mistake::MissingPi, Mistake::PreScaledAsRaw, Mistake::CondonShortley, Mistake::WrongEngine];

    /// A short name for a caption.
    pub fn name(self) -> &'static str {
        match self {
            Mistake::YFlip => "y-flip",
            Mistake::MissingPi => "missing π",
            Mistake::PreScaledAsRaw => "pre-scaled read as raw",
            Mistake::CondonShortley => "Condon–Shortley signs",
            Mistake::WrongEngine => "three.js's numbers in Filament",
        }
    }

    /// What the student sees, in one line.
    pub fn symptom(self) -> &'static str {
        match self {
            Mistake::YFlip => "lit from below",
            Mistake::MissingPi => "π× too bright",
            Mistake::PreScaledAsRaw => "dim, flat",
            Mistake::CondonShortley => "turned 180° about up",
            Mistake::WrongEngine => "turned 90° about up",
        }
    }

    /// The radiance (SH Lab's convention, probe frame, order 2) that the
    /// misreading shows, from the correct `radiance`.
    pub fn misread(self, radiance: &[[f64; 3]]) -> Coefficients {
        let nine = super::nine(radiance);
        match self {
            // World (X, −Y, Z) is probe (x, y, −z): a reflection.
            Mistake::YFlip => to_frame(&nine, &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]),
            Mistake::MissingPi => nine.iter().map(|c| c.map(|v| v * PI)).collect(),
            Mistake::PreScaledAsRaw => {
                // The real round trip: Filament's text, its 27 numbers in
                // order pasted into three.js's array.
                let text = Engine::Filament.write(&nine);
                let values: Vec<f64> =
                    text.lines().flat_map(|line| numbers(line.split("//").next().unwrap_or(""))).collect();
                let array = format!("[{}]", values.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(", "));
                Engine::Three.read(&array).unwrap_or(nine)
            }
            Mistake::CondonShortley => {
                nine.iter().enumerate().map(|(k, c)| c.map(|v| v * condon_shortley(k))).collect()
            }
            Mistake::WrongEngine => {
                // The coefficients in three's frame, taken as Filament's.
                let three = to_frame(&nine, &Engine::Three.probe_to_frame());
                to_frame(&three, &crate::sh::rotation::transpose(&Engine::Filament.probe_to_frame()))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::{basis_constant, lambert_factor};
    use crate::sh::{self, rotation};

    /// Round-off of a 9-coefficient rotation or of a print at `{:e}` (17
    /// significant digits) and `%.15f` (Filament's text).
    const TOLERANCE: f64 = 1e-12;

    fn light() -> Coefficients {
        (0..9).map(|k| [0.8 - 0.1 * k as f64, 0.3 + 0.05 * k as f64, -0.2 + 0.07 * k as f64]).collect()
    }

    fn close(a: &[[f64; 3]], b: &[[f64; 3]]) -> bool {
        a.iter().flatten().zip(b.iter().flatten()).all(|(x, y)| (x - y).abs() < TOLERANCE)
    }

    #[test]
    fn condon_shortley_is_a_half_turn_about_up() {
        let half_turn = rotation::axis_angle([0.0, 0.0, 1.0], PI);
        let turned = rotation::rotate(&light(), &half_turn).expect("a rotation");
        assert!(close(&Mistake::CondonShortley.misread(&light()), &turned));
    }

    #[test]
    fn another_engines_numbers_are_a_quarter_turn_about_up() {
        // Read in Filament's frame, three's numbers show the light turned by
        // Fᵀ·T (F, T: probe → each frame): a quarter turn about up (probe z).
        let m = rotation::multiply(
            &rotation::transpose(&Engine::Filament.probe_to_frame()),
            &Engine::Three.probe_to_frame(),
        );
        let quarter = [PI / 2.0, -PI / 2.0].map(|a| rotation::axis_angle([0.0, 0.0, 1.0], a));
        let is = |q: &rotation::Matrix3| (0..3).all(|i| (0..3).all(|j| (q[i][j] - m[i][j]).abs() < TOLERANCE));
        assert!(quarter.iter().any(is), "a quarter turn about up: {m:?}");
        let turned = rotation::rotate(&light(), &m).expect("a rotation");
        let wrong = Mistake::WrongEngine.misread(&light());
        assert!(close(&wrong, &turned), "{wrong:?} vs {turned:?}");
        assert!(!close(&wrong, &light()), "and not the light itself");
    }

    #[test]
    fn the_y_flip_lights_from_below() {
        let flipped = Mistake::YFlip.misread(&light());
        let basis = sh::ShBasis::<f64>::new(2);
        let mut scratch = vec![0.0; basis.len()];
        for d in [[0.0, 0.0, 1.0], [0.6, 0.0, 0.8], [0.0, -0.6, 0.8], [0.48, 0.6, -0.64]] {
            let below = [d[0], d[1], -d[2]];
            let a = sh::evaluate_with(&basis, &flipped, d, &mut scratch);
            let b = sh::evaluate_with(&basis, &light(), below, &mut scratch);
            assert!(close(&[a], &[b]), "{d:?}: {a:?} vs {b:?}");
        }
    }

    #[test]
    fn missing_pi_and_pre_scaled_scale_by_their_factors() {
        let l = light();
        let bright = Mistake::MissingPi.misread(&l);
        let pre = Mistake::PreScaledAsRaw.misread(&l);
        // The scaling c_k·Â_l/π acts on Filament's frame's coefficients,
        // which three.js then reads in its own frame (a half turn and a
        // quarter turn about y apart: the misreading turns the light too).
        let filament = to_frame(&l, &Engine::Filament.probe_to_frame());
        let scaled: Coefficients =
            filament.iter().enumerate().map(|(k, c)| c.map(|v| v * basis_constant(k) * lambert_factor(k))).collect();
        let expected = to_frame(&scaled, &rotation::transpose(&Engine::Three.probe_to_frame()));
        for k in 0..9 {
            for ch in 0..3 {
                assert!((bright[k][ch] - PI * l[k][ch]).abs() < TOLERANCE);
                let e = expected[k][ch];
                assert!((pre[k][ch] - e).abs() < TOLERANCE, "k {k}: {} vs {e}", pre[k][ch]);
            }
        }
    }
}
