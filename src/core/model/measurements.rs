//! Live measurements by name: what a lesson step checks (`nrms < 0.05`,
//! `image changes`) and a question's answer is held against. Each one reads
//! the model as the student sees it now: the probe, the order, the window
//! as resolved, the scene. Rendering is not the model's business, so the
//! viewport's pixels come from a [`Pixels`] callback the caller hands in
//! (the CLI renders offscreen on lavapipe).

use super::{Model, Needs, ProbeId, ProbeState};
use crate::scene::{MAX_ORDER, Scene};
use crate::sh;

/// A measured value: one number, or a list compared as a whole (pixels, matrices).
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Number(f64),
    List(Vec<f64>),
}

/// Renders the scene as the viewport shows it and returns RGBA8 pixels.
pub type Pixels<'a> = dyn FnMut(&Scene, &ProbeState, ProbeId, &[[f64; 3]]) -> Result<Vec<u8>, String> + 'a;

/// Texels of the copy the projection figure sums row by row (128×64).
pub const COPY_TEXELS: usize = 128 * 64;

/// Grid of normals on which max E and the brightest direction are sampled.
pub const SAMPLE_GRID: (usize, usize) = (64, 32);

/// Every fixed measurement: name, whether it is a list, what it measures.
pub const MEASUREMENTS: &[(&str, bool, &str)] = &[
    ("nrms", false, "RMS error of E_L against the brute force, relative (channel mean)"),
    ("max_rel", false, "largest relative error |E_L − E|/E against the brute force (channel mean)"),
    ("min_irradiance", false, "certified most negative E_L over the sphere, as a fraction of max E_L"),
    ("order", false, "the SH order L shown"),
    ("coefficient_count", false, "(L+1)² coefficients per channel"),
    ("window_cutoff", false, "the window's width as used (its cutoff band; infinity for none)"),
    ("band_energy_2", false, "share of the irradiance's energy Σ|E_lm|² in bands 0–2 (up to order 16)"),
    ("radiance_band_energy_2", false, "share of the radiance's energy Σ|L_lm|² in bands 0–2"),
    ("brightest_elevation", false, "elevation in degrees above the world horizon of the brightest E_L"),
    ("exact_brightest_elevation", false, "elevation in degrees of the brightest exact irradiance"),
    ("exact_contrast", false, "brightest over darkest exact irradiance (channel mean, brute force)"),
    ("delta_far_side", false, "E_L(−s)/Φ for one directional light of power Φ along s (this order and window)"),
    ("rotation", false, "probe rotation about world +Y, degrees"),
    ("lights", false, "number of lights switched on"),
    ("probe_texels", false, "texels of the loaded probe"),
    ("coefficients_only", false, "1 for a coefficient-only preset (no image, no exact view), else 0"),
    (
        "kernel_error",
        false,
        "largest |K_L(θ) − max(0, cos θ)| of the clamped cosine rebuilt from bands l ≤ L, windowed",
    ),
    (
        "copy_projection_gap",
        false,
        "largest |L_lm| difference (l ≤ 2) between the projection of the 128×64 copy the projection figure sums and the full probe, over |L_00|",
    ),
    (
        "radiance_nrms",
        false,
        "RMS error of the radiance rebuilt to order L, Σ_{l≤L} L_lm Y_lm, against the probe, relative (channel mean, Parseval)",
    ),
    ("irradiance_up", false, "E_L toward world up (+Y), channel mean, at this order and window"),
    ("blend", false, "the blend factor t toward the second probe (0 without one)"),
    ("split", false, "the split view's divider, as a fraction of the viewport's width"),
    ("image_mean", false, "mean of the viewport's RGB pixels, 0..1"),
    ("image", true, "the viewport's pixels"),
    ("matrices", true, "the three 4×4 irradiance matrices M (E = nᵀMn) at the window as used"),
    ("irradiance_coefficients", true, "E_lm = Â_l w_l L_lm at the order shown"),
];

/// Measurements with a band or order in the name: `a_hat_4`, `nrms_order_1`, `c2`.
pub const PATTERNS: &[(&str, &str)] = &[
    ("a_hat_N", "Â_N, the clamped cosine's convolution factor (Â_0 = π)"),
    ("cosine_lobe_N", "A_N, the SH coefficient of max(0, cos θ) (A_0 = √π/2)"),
    ("nrms_order_N", "nrms at order N with the window kind chosen"),
    ("cN", "the polynomial constant c1..c5 of the 9-term formula"),
];

/// Whether `name` is a list measurement (`Some(true)`), a number (`Some(false)`) or unknown.
pub fn kind(name: &str) -> Option<bool> {
    if let Some((_, list, _)) = MEASUREMENTS.iter().find(|(n, _, _)| *n == name) {
        return Some(*list);
    }
    parse_pattern(name).map(|_| false)
}

/// Names of every measurement, for messages.
pub fn names() -> String {
    let fixed = MEASUREMENTS.iter().map(|(n, _, _)| *n);
    fixed.chain(PATTERNS.iter().map(|(n, _)| *n)).collect::<Vec<_>>().join(", ")
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Pattern {
    AHat(usize),
    CosineLobe(usize),
    NrmsAt(usize),
    Constant(usize),
}

fn parse_pattern(name: &str) -> Option<Pattern> {
    let number = |rest: &str| rest.parse::<usize>().ok().filter(|n| *n <= MAX_ORDER);
    if let Some(rest) = name.strip_prefix("a_hat_") {
        return number(rest).map(Pattern::AHat);
    }
    if let Some(rest) = name.strip_prefix("cosine_lobe_") {
        return number(rest).map(Pattern::CosineLobe);
    }
    if let Some(rest) = name.strip_prefix("nrms_order_") {
        return number(rest).map(Pattern::NrmsAt);
    }
    let c = name.strip_prefix('c')?.parse::<usize>().ok()?;
    (1..=5).contains(&c).then_some(Pattern::Constant(c))
}

/// Angles from 0 to π at which the kernel's reconstruction is compared.
pub const KERNEL_SAMPLES: usize = 360;

/// A_l, the SH coefficient (m = 0) of max(0, cos θ) about the normal:
/// Â_l = √(4π/(2l+1))·A_l, so A_0 = √π/2.
pub fn cosine_lobe(l: usize) -> f64 {
    sh::clamped_cosine(l) / (4.0 * std::f64::consts::PI / (2 * l + 1) as f64).sqrt()
}

/// The clamped cosine rebuilt from its bands up to `order`, each weighted by
/// the window: K_L(θ) = Σ_l w_l A_l Y_l0(θ), the kernel SH irradiance uses.
pub fn cosine_kernel(order: usize, window: &sh::Window, theta: f64) -> f64 {
    let d = sh::direction(theta, 0.0);
    (0..=order).map(|l| window.weight(l) * cosine_lobe(l) * sh::y_lm(l, 0, d)).sum()
}

fn channel_mean(v: [f64; 3]) -> f64 {
    (v[0] + v[1] + v[2]) / 3.0
}

/// Share of Σ|c_lm|² (all channels) in bands 0–2.
fn low_band_share(coefficients: &[[f64; 3]]) -> f64 {
    let bands = sh::band_energies(coefficients);
    let total: f64 = bands.iter().map(|b| b.iter().sum::<f64>()).sum();
    let low: f64 = bands.iter().take(3).map(|b| b.iter().sum::<f64>()).sum();
    if total > 0.0 { low / total } else { 1.0 }
}

/// E_L (channel mean) on [`SAMPLE_GRID`]: (max value, its direction).
fn brightest(irradiance: &[[f64; 3]]) -> (f64, [f64; 3]) {
    let order = sh::order_of(irradiance).unwrap_or(0);
    let basis = sh::ShBasis::<f64>::new(order);
    let mut scratch = vec![0.0; basis.len()];
    let (w, h) = SAMPLE_GRID;
    let mut best = (f64::NEG_INFINITY, [0.0, 0.0, 1.0]);
    for row in 0..h {
        for col in 0..w {
            let d = sh::grid_direction(row, col, w, h);
            let e = channel_mean(sh::evaluate_with(&basis, irradiance, d, &mut scratch));
            if e > best.0 {
                best = (e, d);
            }
        }
    }
    best
}

/// Elevation in degrees of a probe-frame direction above the world horizon
/// (probe z is world +Y).
fn elevation(d: [f64; 3]) -> f64 {
    d[2].clamp(-1.0, 1.0).asin().to_degrees()
}

impl Model {
    /// Measures `name` now, after [`Model::settle`] (with the exact map
    /// when the measurement reads it): every number it reads is final.
    /// For checks and a question's verdict, not for frames.
    pub fn measure(&mut self, name: &str, pixels: &mut Pixels<'_>) -> Result<Value, String> {
        use Value::Number;
        self.settle(Needs::default(), super::MEASURE_LIMIT_SECONDS)?;
        let order = self.scene.order;
        let window = self.window();
        // The coefficients as the probe rotation turned them: what the viewport shows.
        let radiance = self.radiance().clone();
        let irradiance = || sh::irradiance_coefficients(&radiance, order, &window);
        if let Some(p) = parse_pattern(name) {
            return Ok(Number(match p {
                Pattern::AHat(l) => sh::clamped_cosine(l),
                Pattern::CosineLobe(l) => cosine_lobe(l),
                Pattern::NrmsAt(l) => {
                    let w = self.window_choice.resolve(&radiance, l, None);
                    self.settle_exact()?;
                    self.state.error(l, &w).map(|e| e.nrms[3]).ok_or("no exact irradiance for this probe")?
                }
                Pattern::Constant(c) => sh::polynomial_constants()[c - 1],
            }));
        }
        Ok(match name {
            "nrms" | "max_rel" => {
                self.settle_exact()?;
                let e = self.error().ok_or("no exact irradiance for this probe")?;
                Number(if name == "nrms" { e.nrms[3] } else { e.max_rel[3] })
            }
            "min_irradiance" => {
                let (max, _) = brightest(&irradiance());
                let min = self.min_irradiance().ok_or("the certified minimum is not computed")?;
                Number(if max > 0.0 { min / max } else { min })
            }
            "order" => Number(order as f64),
            "coefficient_count" => Number(sh::coefficient_count(order) as f64),
            "window_cutoff" => Number(match window {
                sh::Window::None => f64::INFINITY,
                sh::Window::Hann(c) | sh::Window::Lanczos(c) | sh::Window::Sinc4(c) | sh::Window::Gauss(c) => c,
                sh::Window::Tabulated(w) => w.iter().rposition(|&x| x > 0.0).map_or(0.0, |l| (l + 1) as f64),
            }),
            "band_energy_2" => {
                Number(low_band_share(&sh::irradiance_coefficients(&radiance, MAX_ORDER, &sh::Window::None)))
            }
            "radiance_band_energy_2" => Number(low_band_share(&radiance)),
            "brightest_elevation" => Number(elevation(brightest(&irradiance()).1)),
            "exact_brightest_elevation" | "exact_contrast" => {
                self.settle_exact()?;
                let map = self.state.exact.as_ref().ok_or("no exact irradiance for this probe")?;
                let geometry = map.geometry();
                let mut best = (f64::NEG_INFINITY, [0.0, 0.0, 1.0]);
                let mut darkest = f64::INFINITY;
                for (k, v) in map.values.iter().enumerate() {
                    let e = channel_mean(*v);
                    darkest = darkest.min(e);
                    if e > best.0 {
                        best = (e, geometry.texel_direction(k / map.width, k % map.width).unwrap_or([0.0, 0.0, 1.0]));
                    }
                }
                Number(if name == "exact_contrast" { best.0 / darkest.max(1e-300) } else { elevation(best.1) })
            }
            "delta_far_side" => {
                // L_lm = Y_lm(s) for a unit-power light along s; E_L(−s).
                let s = [0.0, 0.0, 1.0];
                let basis = sh::ShBasis::<f64>::new(order);
                let single: Vec<[f64; 3]> = basis.eval_vec(s).into_iter().map(|y| [y; 3]).collect();
                let e = sh::irradiance_coefficients(&single, order, &window);
                Number(sh::evaluate(&e, [0.0, 0.0, -1.0])[0])
            }
            "kernel_error" => Number(
                (0..=KERNEL_SAMPLES)
                    .map(|i| std::f64::consts::PI * i as f64 / KERNEL_SAMPLES as f64)
                    .map(|t| (cosine_kernel(order, &window, t) - t.cos().max(0.0)).abs())
                    .fold(0.0, f64::max),
            ),
            "copy_projection_gap" => {
                let copy = self.state.small.downsampled_to(COPY_TEXELS);
                let from_copy = crate::project::project(&copy, 2);
                let mean = |c: &[f64; 3]| channel_mean(*c);
                let l00 = mean(&radiance[0]).abs().max(1e-300);
                let gap = from_copy.iter().zip(&radiance).map(|(a, b)| (mean(a) - mean(b)).abs()).fold(0.0, f64::max);
                Number(gap / l00)
            }
            "radiance_nrms" => {
                // The probe's own radiance (blended, if a blend is chosen):
                // truncation error by Parseval, rotation-invariant.
                let mean: Vec<f64> = self.blended_radiance().iter().map(|c| channel_mean(*c)).collect();
                let energy = self.radiance_energy();
                Number(sh::truncation_nrms(&mean, energy, order))
            }
            "irradiance_up" => Number(channel_mean(sh::evaluate(&irradiance(), [0.0, 0.0, 1.0]))),
            "blend" => Number(if self.blend_probe().is_some() { f64::from(self.blend_t) } else { 0.0 }),
            "split" => Number(f64::from(self.scene.split)),
            "rotation" => Number(f64::from(self.scene.probe_rotation.yaw).to_degrees()),
            "lights" => Number(self.scene.lights.iter().filter(|l| l.enabled).count() as f64),
            "probe_texels" => Number((self.state.probe.width() * self.state.probe.height()) as f64),
            "coefficients_only" => Number(if self.state.coefficients_only { 1.0 } else { 0.0 }),
            "image" | "image_mean" => {
                let rgba = pixels(&self.scene, &self.state, self.probe_id, self.radiance())?;
                if name == "image" {
                    Value::List(rgba.iter().map(|&b| f64::from(b)).collect())
                } else {
                    let rgb: Vec<f64> =
                        rgba.chunks_exact(4).flat_map(|p| p[..3].iter().map(|&b| f64::from(b) / 255.0)).collect();
                    Number(rgb.iter().sum::<f64>() / rgb.len().max(1) as f64)
                }
            }
            "matrices" => {
                let windowed = sh::windowed(&radiance, 2, &window);
                let m = sh::irradiance_matrices(&windowed).ok_or("no matrices below order 2")?;
                Value::List(m.iter().flatten().flatten().copied().collect())
            }
            "irradiance_coefficients" => Value::List(irradiance().iter().flatten().copied().collect()),
            _ => return Err(format!("unknown measurement '{name}' ({})", names())),
        })
    }

    /// ∫ L̄(ω)² dω of the lighting's channel mean: over the probe's texels
    /// (each by its exact solid angle), or for a coefficient table (whose
    /// picture is only its clamped reconstruction) Σ L̄_lm², the table being
    /// the function. With a blend, the two probes' pixels are not at hand,
    /// so the blended coefficients at order 16 stand for the function.
    fn radiance_energy(&self) -> f64 {
        if self.state.coefficients_only || self.blend_probe().is_some() {
            return self.blended_radiance().iter().map(|c| channel_mean(*c).powi(2)).sum();
        }
        let probe = &self.state.probe;
        let g = probe.geometry;
        let mut energy = 0.0;
        for row in 0..g.height {
            for col in 0..g.width {
                let t = probe.texel(row, col);
                let mean = (f64::from(t[0]) + f64::from(t[1]) + f64::from(t[2])) / 3.0;
                energy += mean * mean * g.texel_solid_angle(row, col);
            }
        }
        energy
    }

    /// [`Model::settle`] with the exact map asked for (none exists for a
    /// coefficient-only preset: that is the error): the same map over the
    /// full-resolution probe that the app's job makes, so checks measure
    /// against the truth the viewport shows.
    fn settle_exact(&mut self) -> Result<(), String> {
        if self.state.coefficients_only {
            return Err(format!("{} is a coefficient table: it has no exact irradiance", self.state.probe.name));
        }
        self.settle(Needs { exact: true }, super::MEASURE_LIMIT_SECONDS)
    }
}
