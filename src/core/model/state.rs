//! One loaded probe and what has been computed from it: SH radiance
//! coefficients once at the maximum order (the order slider truncates, so
//! moving it projects nothing), and the exact irradiance map only when
//! something shows it: [`EXACT_GRID`] normals over every texel of the
//! full-resolution probe, summed by [`reference::IrradianceHierarchy`]
//! (row arcs on an equirect probe, a tile hierarchy otherwise), which is
//! the brute force's sum regrouped (exact to round-off) at about O(T·√S)
//! instead of O(S·T).

use super::projection::{ProjectionPath, ProjectionRun};
use crate::platform::Timer;
use crate::probe::{Geometry, Layout, LayoutChoice, Probe};
use crate::reference::{self, IrradianceMap};
use crate::scene::MAX_ORDER;
use crate::sh::Window;
use crate::sh::{self, Coefficients};
use std::sync::Arc;

pub use crate::reference::EXACT_GRID;
/// Figures draw the probe area-averaged to at most this many texels
/// ([`ProbeState::small`]); the exact irradiance always sums the full probe.
pub const SMALL_MAX_TEXELS: usize = 512 * 256;
/// Probes above this many texels are area-averaged down when they load.
pub const MAX_PROBE_TEXELS: usize = 4096 * 2048;
/// Name of the generated hard case (a lesson may name it as its probe).
pub const SUN_PROBE_NAME: &str = "generated-sun";

/// Decodes file bytes as the app loads a probe: any layout, area-averaged
/// to [`MAX_PROBE_TEXELS`] (the report says so). The error names the file.
pub fn decode(name: &str, bytes: &[u8]) -> Result<Probe, crate::probe::ProbeError> {
    decode_as(name, bytes, LayoutChoice::Auto)
}

/// [`decode`] read as `choice` (a square mirror-ball photo is never auto-detected).
pub fn decode_as(name: &str, bytes: &[u8], choice: LayoutChoice) -> Result<Probe, crate::probe::ProbeError> {
    let probe = Probe::decode(name, bytes, choice)?;
    // Moved, not copied, when it is small enough (`downsampled_to` clones
    // then: a second 25 MB for a 2048×1024 probe).
    let factor = probe.downsample_factor_for(MAX_PROBE_TEXELS);
    Ok(if factor <= 1 { probe } else { probe.downsample(factor) })
}

/// The generated sun on black: a 3° disc, 10⁴ times brighter than the
/// faint sky, above the horizon to the front right, on a 256×128 equirect.
pub fn sun_probe() -> Probe {
    let toward = crate::probe::world_to_probe([0.5, 0.6, 0.62]);
    Probe::sun(SUN_PROBE_NAME, 256, toward, 3f64.to_radians(), 1.0e4, 1.0)
}

/// An exposure that maps the probe's mean radiance to about 0.6 of white,
/// so any probe, dim or blinding, shows detail at first sight.
pub fn auto_exposure(radiance: &[[f64; 3]]) -> f32 {
    let mean = sh::mean_value(radiance);
    if mean > 0.0 { (0.6 / mean) as f32 } else { 1.0 }
}

/// The middle grey a photographer's meter aims at (Reinhard et al. 2002's key).
const MIDDLE_GREY: f64 = 0.18;
/// A white Lambertian object's mean E/π is the probe's mean radiance:
/// [`auto_exposure`] maps that to 0.6, which leaves its lit side white;
/// half of it (mean 0.3 linear, about 150/255 in sRGB) keeps the shading.
const IRRADIANCE_PICTURE_SHARE: f32 = 0.5;

/// Exposure for the picture the effects make, not for the probe alone: a
/// diffuse object lit by the probe (SH or exact irradiance) gets
/// [`auto_exposure`] (its mean E/π is about the mean radiance); a picture of
/// the radiance itself (mirror reflection, background) is metered on the
/// log-average luminance of the probe's texels (Reinhard et al. 2002,
/// "Photographic tone reproduction", eq. 1), which a few bright lamps do not
/// drag down to black; anything else (lights only) is left at 1.
pub fn picture_exposure(effects: crate::scene::Effects, state: &ProbeState) -> f32 {
    use crate::scene::Effects;
    if effects.intersects(Effects::SH_IRRADIANCE | Effects::EXACT_IRRADIANCE) || state.coefficients_only {
        return IRRADIANCE_PICTURE_SHARE * auto_exposure(&state.radiance);
    }
    if !effects.intersects(Effects::REFLECTION | Effects::BACKGROUND) {
        return 1.0;
    }
    let probe = &state.small;
    let g = probe.geometry;
    let (mut sum, mut n) = (0.0f64, 0usize);
    for row in 0..g.height {
        for col in 0..g.width {
            if g.texel_direction(row, col).is_none() {
                continue;
            }
            let t = probe.texel(row, col);
            let y = 0.2126 * t[0] as f64 + 0.7152 * t[1] as f64 + 0.0722 * t[2] as f64;
            sum += (1e-6 + y.max(0.0)).ln();
            n += 1;
        }
    }
    if n == 0 {
        return auto_exposure(&state.radiance);
    }
    (MIDDLE_GREY / (sum / n as f64).exp()) as f32
}

/// A finished exact irradiance map on [`EXACT_GRID`], its time (hierarchy
/// build and map), and the texel count of the probe it summed over.
#[derive(Debug)]
pub struct ExactResult {
    pub map: IrradianceMap,
    pub seconds: f64,
    pub texels: usize,
}

/// Share of the exact job's progress bar given to building the hierarchy
/// (measured: about a sixth of the time on the bundled probes).
const BUILD_SHARE: f64 = 0.15;

/// The exact irradiance as every caller runs it (rows in parallel
/// natively), over every texel of `probe` (a state's full-resolution
/// [`ProbeState::probe`], not the figures' small copy).
pub fn compute_exact(probe: &Probe, progress: &(dyn Fn(f64) + Sync)) -> ExactResult {
    let timer = Timer::start();
    progress(0.0);
    let hierarchy = reference::IrradianceHierarchy::new(probe);
    progress(BUILD_SHARE);
    let map = reference::hierarchy_irradiance(&hierarchy, EXACT_GRID.0, EXACT_GRID.1, &|f| {
        progress(BUILD_SHARE + (1.0 - BUILD_SHARE) * f)
    });
    ExactResult { map, seconds: timer.seconds(), texels: probe.width() * probe.height() }
}

/// A probe and what has been computed from it.
#[derive(Clone, Debug)]
pub struct ProbeState {
    /// Shared, not copied, with worker threads and measurements.
    pub probe: Arc<Probe>,
    /// The probe area-averaged to at most [`SMALL_MAX_TEXELS`], made once
    /// when it loads: what figures draw (the exact map sums `probe`).
    pub small: Arc<Probe>,
    /// L_lm up to [`MAX_ORDER`].
    pub radiance: Coefficients,
    /// What projected it (GPU or CPU, and why) and how long it took, as it
    /// ran: the status line's text.
    pub projection: ProjectionRun,
    /// The exact irradiance on [`EXACT_GRID`], once computed.
    pub exact: Option<IrradianceMap>,
    pub exact_seconds: f64,
    /// Texels the exact map summed over (the full probe).
    pub exact_texels: usize,
    /// A published coefficient table with no probe image: `probe` is the
    /// reconstruction from those coefficients, and there is no exact view.
    pub coefficients_only: bool,
}

impl ProbeState {
    /// Projects once at the maximum order, on the CPU.
    pub fn new(probe: Probe) -> ProbeState {
        ProbeState::projected(probe, &ProjectionPath::default())
    }

    /// Projects once at the maximum order on `path` (the GPU the app
    /// chose, the CPU when there is none or it failed), recording what ran.
    pub fn projected(probe: Probe, path: &ProjectionPath) -> ProbeState {
        let (radiance, run) = path.project(&probe, MAX_ORDER);
        ProbeState::from_projection(probe, radiance, run)
    }

    /// A probe whose projection was done elsewhere, by what `projection` names.
    pub fn from_projection(probe: Probe, radiance: Coefficients, projection: ProjectionRun) -> ProbeState {
        let small = probe.downsampled_to(SMALL_MAX_TEXELS);
        ProbeState::from_parts(probe, small, radiance, projection)
    }

    /// A probe, its area-averaged [`ProbeState::small`] copy and its
    /// projection, all made elsewhere (the browser's worker).
    pub fn from_parts(probe: Probe, small: Probe, radiance: Coefficients, projection: ProjectionRun) -> ProbeState {
        ProbeState {
            small: Arc::new(small),
            probe: Arc::new(probe),
            radiance,
            projection,
            exact: None,
            exact_seconds: 0.0,
            exact_texels: 0,
            coefficients_only: false,
        }
    }

    /// A coefficient-only preset: the radiance is the table itself; the
    /// probe image (for background and reflection) is its reconstruction
    /// Σ L_lm Y_lm on a 128×64 equirect grid, clamped at 0.
    pub fn from_coefficients(name: &str, radiance: &[[f64; 3]]) -> ProbeState {
        let order = sh::order_of(radiance).unwrap_or(0);
        let basis = sh::ShBasis::<f64>::new(order);
        let mut scratch = vec![0.0; basis.len()];
        let g = Geometry::new(Layout::Equirect, 128, 64);
        let pixels = (0..64)
            .flat_map(|r| (0..128).map(move |c| (r, c)))
            .map(|(r, c)| {
                let d = g.texel_direction(r, c).unwrap_or([0.0, 0.0, 1.0]);
                sh::evaluate_with(&basis, radiance, d, &mut scratch).map(|v| v.max(0.0) as f32)
            })
            .collect();
        let probe =
            Probe::from_pixels(name, Layout::Equirect, 128, 64, pixels).expect("a 128×64 equirect grid is valid");
        let probe = Arc::new(probe);
        ProbeState {
            small: probe.clone(),
            probe,
            radiance: sh::windowed(radiance, MAX_ORDER, &Window::None),
            projection: ProjectionRun::cpu("the coefficient table (nothing projected)".to_string(), 0.0),
            exact: None,
            exact_seconds: 0.0,
            exact_texels: 0,
            coefficients_only: true,
        }
    }

    /// The exact irradiance map, computed on first need.
    pub fn ensure_exact(&mut self, progress: &(dyn Fn(f64) + Sync)) -> &IrradianceMap {
        if self.exact.is_none() {
            self.set_exact(compute_exact(&self.probe, progress));
        }
        self.exact.as_ref().expect("just computed")
    }

    /// Takes a finished exact map (from [`compute_exact`] or a stepped job).
    pub fn set_exact(&mut self, result: ExactResult) {
        self.exact = Some(result.map);
        self.exact_seconds = result.seconds;
        self.exact_texels = result.texels;
    }

    /// Error of the SH irradiance at `order` with `window` against the exact
    /// map, if it has been computed.
    pub fn error(&self, order: usize, window: &Window) -> Option<reference::ErrorMetrics> {
        self.exact.as_ref().map(|exact| reference::sh_error(&self.radiance, order, window, exact).1)
    }
}

/// Why a probe did not load; every variant names the file. The previous
/// probe stays when one of these is shown.
#[derive(Debug)]
pub enum LoadError {
    /// The bytes are not a probe SH Lab reads.
    Decode(crate::probe::ProbeError),
    /// The file could not be read.
    Read { path: String, reason: String },
    /// The browser's worker failed, or handed over arrays that disagree.
    Handover(String),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Decode(e) => write!(f, "{e}"),
            LoadError::Read { path, reason } => write!(f, "{path}: cannot read: {reason}"),
            LoadError::Handover(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for LoadError {}

impl From<crate::probe::ProbeError> for LoadError {
    fn from(e: crate::probe::ProbeError) -> Self {
        LoadError::Decode(e)
    }
}
