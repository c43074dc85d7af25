//! Windows w_l that taper the higher bands of a truncated SH series to tame
//! its ringing (Gibbs), and the searches for windows that keep the
//! reconstructed irradiance non-negative, proved by [`super::certify`].
//!
//! # Which window does what
//!
//! | kind | weights | chosen by |
//! |---|---|---|
//! | none | 1 | — |
//! | hann, lanczos, sinc4 | a fixed shape, cutoff = order + 1 unless given | the user |
//! | auto | exp(−l(l+1)/c²), the heat kernel | the largest width c whose irradiance is proved ≥ 0 |
//! | sloan | sinc⁴(l/c) | the largest c ≤ 4(L+1)+1 whose *conservative* band-2 bound is ≥ 0 ([`super::dering`]) |
//! | optimal | one weight per band | least error against the exact irradiance, subject to E_L ≥ 0 proved ([`super::dering`]) |
//!
//! Auto optimises sharpness within one shape: the least blur of the heat
//! kernel (a Gaussian on the sphere) that leaves no negative value anywhere.
//! The heat kernel is a positive kernel, so the fully resolved blur of a
//! non-negative irradiance is non-negative at any width; only truncation at
//! the order can ring, and that shrinks as the order grows, so higher orders
//! allow a narrower blur and buy accuracy. A cutoff shape such as sinc⁴(l/c)
//! (Filament's, kept for Sloan's window) cannot do that: it is 0 for l ≥ c,
//! so once the order passes the cutoff more bands add nothing (a single hot
//! texel gets c ≈ 3.3 and nrms 0.466 at every order), and its feasible
//! cutoffs can jump (a 6° disc: c ≈ 3 up to order 4, then c ≈ 20 at order 6).
//! The optimal window has no shape to keep and does best at every order.

use super::certify::{Certifier, Sign};
use super::{clamped_cosine, irradiance_coefficients};
use std::f64::consts::PI;

/// Bands a tabulated window holds: orders 0..=16, the app's range.
pub const TABULATED_BANDS: usize = 17;

/// Windows that taper the higher bands to tame ringing (Gibbs) of a
/// truncated expansion. Each maps band l to a weight w_l in [0, 1]; w_0 = 1.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", content = "cutoff", rename_all = "lowercase")]
pub enum Window {
    /// w_l = 1: the plain truncated series.
    None,
    /// Hann: w_l = (1 + cos(π l / w)) / 2 for l < w, else 0.
    Hann(f64),
    /// Lanczos sigma factors: w_l = sinc(l / w) for l < w, else 0.
    Lanczos(f64),
    /// sinc⁴ as in Filament's cmgen: w_l = sinc(l / w)⁴ for l < w, else 0.
    Sinc4(f64),
    /// The heat kernel (a Gaussian blur on the sphere): w_l = exp(−l(l+1)/w²),
    /// e⁻¹ near band w and never exactly 0: the auto window.
    Gauss(f64),
    /// One weight per band l < [`TABULATED_BANDS`] (0 above): the optimal window.
    Tabulated([f64; TABULATED_BANDS]),
}

impl Window {
    /// The default cutoff used when a window is named without one: one band
    /// past the order, so band `order` keeps a non-zero weight.
    pub fn default_cutoff(order: usize) -> f64 {
        (order + 1) as f64
    }

    /// Weight of band l.
    pub fn weight(&self, l: usize) -> f64 {
        let w = match *self {
            Window::None => return 1.0,
            Window::Tabulated(table) => return table.get(l).copied().unwrap_or(0.0),
            Window::Gauss(w) => return (-((l * (l + 1)) as f64) / (w * w)).exp(),
            Window::Hann(w) | Window::Lanczos(w) | Window::Sinc4(w) => w,
        };
        let t = l as f64 / w;
        if l == 0 {
            return 1.0;
        }
        if t >= 1.0 {
            return 0.0;
        }
        match self {
            Window::Hann(_) => 0.5 * (1.0 + (PI * t).cos()),
            Window::Lanczos(_) => sinc(t),
            _ => sinc(t).powi(4),
        }
    }

    /// Weights of bands 0..=order.
    pub fn weights(&self, order: usize) -> Vec<f64> {
        (0..=order).map(|l| self.weight(l)).collect()
    }

    /// Short name for tables and JSON.
    pub fn name(&self) -> String {
        match self {
            Window::None => "none".into(),
            Window::Hann(w) => format!("hann({w:.3})"),
            Window::Lanczos(w) => format!("lanczos({w:.3})"),
            Window::Sinc4(w) => format!("sinc4({w:.3})"),
            Window::Gauss(w) => format!("gauss({w:.3})"),
            Window::Tabulated(table) => {
                let last = table.iter().rposition(|&w| w != 0.0).unwrap_or(0);
                let list: Vec<String> = table[..=last].iter().map(|w| format!("{w:.3}")).collect();
                format!("bands[{}]", list.join(" "))
            }
        }
    }
}

/// A window's shape, as a user or a file names it; [`WindowKind::resolve`]
/// turns it into a [`Window`] for an order (the cutoff follows the order
/// unless given; `Auto`, `Sloan` and `Optimal` search the probe's own
/// coefficients).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WindowKind {
    None,
    Hann,
    Lanczos,
    Sinc4,
    Auto,
    Sloan,
    Optimal,
}

impl WindowKind {
    /// Each kind with its label (UI); its name (CLI, lesson files, deep
    /// links) is serde's, [`WindowKind::name`].
    pub const ALL: [(WindowKind, &'static str); 7] = [
        (WindowKind::None, "none"),
        (WindowKind::Hann, "Hann"),
        (WindowKind::Lanczos, "Lanczos σ"),
        (WindowKind::Sinc4, "sinc⁴"),
        (WindowKind::Auto, "auto (≥ 0; may worsen as L rises)"),
        (WindowKind::Sloan, "Sloan 2017 (conservative)"),
        (WindowKind::Optimal, "optimal (least error, ≥ 0)"),
    ];

    /// "none", "hann", "lanczos", "sinc4", "auto", "sloan", "optimal".
    pub fn name(self) -> &'static str {
        crate::names::name(&self)
    }

    pub fn label(self) -> &'static str {
        WindowKind::ALL.iter().find(|(k, _)| *k == self).map_or("none", |(_, l)| l)
    }

    pub fn from_name(name: &str) -> Option<WindowKind> {
        crate::names::parse(name)
    }

    /// The names, for messages: "none, hann, lanczos, sinc4, auto, sloan, optimal".
    pub fn names() -> String {
        WindowKind::ALL.map(|(k, _)| k.name()).join(", ")
    }
}

/// Normalised sinc: sin(πt)/(πt).
fn sinc(t: f64) -> f64 {
    if t.abs() < 1e-12 { 1.0 } else { (PI * t).sin() / (PI * t) }
}

/// The certified minimum of the irradiance E_lm = Â_l w_l L_lm over the
/// whole sphere, per channel (see [`super::certify`]): never above the true
/// minimum by more than [`super::CERTIFIED_TOLERANCE`] of max E.
pub fn min_irradiance(radiance: &[[f64; 3]], order: usize, window: &Window) -> [f64; 3] {
    min_irradiance_certified(radiance, order, window).value
}

/// [`min_irradiance`] with its directions and proved lower bound.
pub fn min_irradiance_certified(
    radiance: &[[f64; 3]],
    order: usize,
    window: &Window,
) -> super::certify::CertifiedMinimum {
    super::certify::certified_minimum(&irradiance_coefficients(radiance, order, window))
}

/// Whether band weights keep the prepared irradiance non-negative, by proof
/// (an undecided case counts as no).
pub(super) fn proved_non_negative(certifier: &Certifier, weights: &[f64]) -> bool {
    matches!(certifier.sign(weights), Sign::NonNegative { .. })
}

/// The largest parameter c in [`c_min`, `c_max`] that `ok` accepts,
/// searched so that a minimum that is not monotone in c cannot send it far
/// off: first a ladder from `c_max` down by a factor 0.75 to the first
/// accepted rung, then bisection between that rung (accepted) and the one
/// above it (refused) to 3·10⁻³ of c. Between two rungs the answer is a
/// boundary of the accepted set, so a feasible island narrower than one rung
/// can be missed, but the value returned is always one `ok` accepted. None
/// if not even `c_min` is accepted.
pub(super) fn largest_accepted(c_min: f64, c_max: f64, ok: impl Fn(f64) -> bool) -> Option<f64> {
    let mut refused: Option<f64> = None;
    let mut c = c_max;
    let accepted = loop {
        if ok(c) {
            break c;
        }
        if c <= c_min {
            return None;
        }
        refused = Some(c);
        c = (c * 0.75).max(c_min);
    };
    let Some(mut hi) = refused else { return Some(accepted) };
    let mut lo = accepted;
    while hi - lo > 3e-3 * lo {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

/// Widths of the auto window: from nearly no blur (w_L ≈ e^(−1/64) at
/// 8(L+1)) down to band 0 alone in all but round-off (w_1 = e⁻³² at ¼).
const AUTO_WIDTH_MIN: f64 = 0.25;

/// The automatic window: [`Window::None`] when the plain series is proved
/// non-negative, else the heat kernel [`Window::Gauss`] of the largest width
/// (least blur) whose irradiance is proved non-negative in every channel on
/// the whole sphere ([`largest_accepted`] from 8(L+1) down; see the module
/// docs for why this shape). A probe with a negative mean cannot be helped:
/// the narrowest width is returned.
pub fn auto_window(radiance: &[[f64; 3]], order: usize) -> Window {
    let order = irradiance_order(order);
    let e = irradiance_coefficients(radiance, order, &Window::None);
    let certifier = Certifier::new(&e);
    if proved_non_negative(&certifier, &Window::None.weights(order)) {
        return Window::None;
    }
    let c_max = 8.0 * (order + 1) as f64;
    let ok = |c: f64| proved_non_negative(&certifier, &Window::Gauss(c).weights(order));
    Window::Gauss(largest_accepted(AUTO_WIDTH_MIN, c_max, ok).unwrap_or(AUTO_WIDTH_MIN))
}

/// Â_l for l ≤ order: which bands reach irradiance at all.
pub(super) fn reaches_irradiance(l: usize) -> bool {
    clamped_cosine(l) != 0.0
}

/// The highest band of order `order` that reaches irradiance: odd orders
/// above 1 add a band with Â_l = 0, so the searches see the order below
/// and give it the same window.
pub(super) fn irradiance_order(order: usize) -> usize {
    (0..=order).rev().find(|&l| reaches_irradiance(l)).unwrap_or(0)
}
