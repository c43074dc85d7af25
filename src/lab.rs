//! The derived state of one loaded probe, computed only as far as the
//! scene asks: SH radiance coefficients once at the maximum order (the
//! order slider truncates, so moving it projects nothing), and the
//! brute-force irradiance map only when the exact or error view is on.

use crate::probe::Probe;
use crate::reference::{self, IrradianceMap};
use crate::render::Renderer;
use crate::scene::{Effects, MAX_ORDER, Scene};
use crate::sh::Coefficients;
use crate::{project, sh};

/// Grid of normals of the exact irradiance map the renderer looks up.
pub const EXACT_GRID: (usize, usize) = (64, 32);
/// The brute force runs on the probe area-downsampled to at most this many
/// texels (stated in the UI): 512×256 keeps it near a second on 2 cores.
pub const EXACT_MAX_TEXELS: usize = 512 * 256;

/// Probes above this many texels are area-averaged down when they load.
pub const MAX_PROBE_TEXELS: usize = 4096 * 2048;

/// Decodes file bytes as the app loads a probe: any layout, area-averaged
/// to [`MAX_PROBE_TEXELS`] (the report says so). The error names the file.
pub fn decode(name: &str, bytes: &[u8]) -> Result<Probe, String> {
    let probe = Probe::decode(name, bytes, crate::probe::LayoutChoice::Auto).map_err(|e| e.to_string())?;
    Ok(probe.downsampled_to(MAX_PROBE_TEXELS))
}

/// A finished brute force: the map on [`EXACT_GRID`], its time, and the
/// texel count of the (downsampled) probe it summed over.
#[derive(Debug)]
pub struct ExactResult {
    pub map: IrradianceMap,
    pub seconds: f64,
    pub texels: usize,
}

/// The brute force as every caller runs it (parallel natively), over
/// `small`: a state's [`ProbeState::small`] copy.
pub fn compute_exact(small: &Probe, progress: &(dyn Fn(f64) + Sync)) -> ExactResult {
    let timer = Timer::start();
    let map = reference::exact_irradiance(small, EXACT_GRID.0, EXACT_GRID.1, progress);
    ExactResult { map, seconds: timer.seconds(), texels: small.width() * small.height() }
}

/// A probe and what has been computed from it.
#[derive(Clone, Debug)]
pub struct ProbeState {
    /// Shared, not copied, with worker threads and measurements.
    pub probe: std::sync::Arc<Probe>,
    /// The probe area-averaged to at most [`EXACT_MAX_TEXELS`], made once
    /// when it loads: what the brute force sums over and figures draw.
    pub small: std::sync::Arc<Probe>,
    /// L_lm up to [`MAX_ORDER`].
    pub radiance: Coefficients,
    pub project_seconds: f64,
    pub exact: Option<IrradianceMap>,
    pub exact_seconds: f64,
    /// Texels the brute force summed over (after downsampling).
    pub exact_texels: usize,
    /// A published coefficient table with no probe image: `probe` is the
    /// reconstruction from those coefficients, and there is no exact view.
    pub coefficients_only: bool,
}

impl ProbeState {
    /// Projects once at the maximum order.
    pub fn new(probe: Probe) -> ProbeState {
        let timer = Timer::start();
        let radiance = project::project(&probe, MAX_ORDER);
        let project_seconds = timer.seconds();
        ProbeState::from_projection(probe, radiance, project_seconds)
    }

    /// A probe whose projection was done elsewhere.
    pub fn from_projection(probe: Probe, radiance: Coefficients, project_seconds: f64) -> ProbeState {
        let small = probe.downsampled_to(EXACT_MAX_TEXELS);
        ProbeState::from_parts(probe, small, radiance, project_seconds)
    }

    /// A probe, its area-averaged [`ProbeState::small`] copy and its
    /// projection, all made elsewhere (the browser's worker).
    pub fn from_parts(probe: Probe, small: Probe, radiance: Coefficients, project_seconds: f64) -> ProbeState {
        ProbeState {
            small: std::sync::Arc::new(small),
            probe: std::sync::Arc::new(probe),
            radiance,
            project_seconds,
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
        let g = crate::probe::Geometry::new(crate::probe::Layout::Equirect, 128, 64);
        let pixels = (0..64)
            .flat_map(|r| (0..128).map(move |c| (r, c)))
            .map(|(r, c)| {
                let d = g.texel_direction(r, c).unwrap_or([0.0, 0.0, 1.0]);
                sh::evaluate_with(&basis, radiance, d, &mut scratch).map(|v| v.max(0.0) as f32)
            })
            .collect();
        let probe = Probe::from_pixels(name, crate::probe::Layout::Equirect, 128, 64, pixels)
            .expect("a 128×64 equirect grid is valid");
        let probe = std::sync::Arc::new(probe);
        ProbeState {
            small: probe.clone(),
            probe,
            radiance: sh::windowed(radiance, MAX_ORDER, &sh::Window::None),
            project_seconds: 0.0,
            exact: None,
            exact_seconds: 0.0,
            exact_texels: 0,
            coefficients_only: true,
        }
    }

    /// The brute-force irradiance map, computed on first need.
    pub fn ensure_exact(&mut self, progress: &(dyn Fn(f64) + Sync)) -> &IrradianceMap {
        if self.exact.is_none() {
            self.set_exact(compute_exact(&self.small, progress));
        }
        self.exact.as_ref().expect("just computed")
    }

    /// Takes a finished brute force (from [`compute_exact`] or a stepped job).
    pub fn set_exact(&mut self, result: ExactResult) {
        self.exact = Some(result.map);
        self.exact_seconds = result.seconds;
        self.exact_texels = result.texels;
    }

    /// Error of the SH irradiance at `order` with `window` against the exact
    /// map, if it has been computed.
    pub fn error(&self, order: usize, window: &sh::Window) -> Option<reference::ErrorMetrics> {
        self.exact.as_ref().map(|exact| reference::sh_error(&self.radiance, order, window, exact).1)
    }
}

/// Name of the generated hard case (a lesson may name it as its probe).
pub const SUN_PROBE_NAME: &str = "generated-sun";

/// The generated sun on black: a 3° disc, 10⁴ times brighter than the
/// faint sky, above the horizon to the front right, on a 256×128 equirect.
pub fn sun_probe() -> Probe {
    let toward = crate::probe::world_to_probe([0.5, 0.6, 0.62]);
    Probe::sun(SUN_PROBE_NAME, 256, toward, 3f64.to_radians(), 1.0e4, 1.0)
}

/// Seconds per call of `f`, calling it until `min_seconds` have passed
/// (browsers round their clock to 0.1 ms or coarser).
pub fn seconds_per_call(min_seconds: f64, mut f: impl FnMut()) -> f64 {
    let timer = Timer::start();
    let mut calls = 0u32;
    loop {
        f();
        calls += 1;
        let t = timer.seconds();
        if t >= min_seconds || calls >= 1_000_000 {
            return t / calls as f64;
        }
    }
}

/// Normals of the grid on which per-order evaluation cost is timed.
pub const EVAL_GRID: (usize, usize) = (64, 32);

/// What one SH order costs on this device and how accurate it is.
#[derive(Clone, Debug)]
pub struct OrderCost {
    pub order: usize,
    /// Projecting the whole probe to this order (CPU).
    pub project_seconds: f64,
    /// Evaluating E_L at one normal (CPU, one thread), timed over [`EVAL_GRID`].
    pub eval_seconds: f64,
    /// Against the brute force, when it has been computed.
    pub error: Option<reference::ErrorMetrics>,
}

/// Measures one order on `state` (the window resolved for that order).
pub fn measure_order(state: &ProbeState, order: usize, window: sh::WindowKind) -> OrderCost {
    let w = window.resolve(&state.radiance, order, None);
    let project_seconds = if state.coefficients_only {
        0.0
    } else {
        seconds_per_call(0.02, || {
            std::hint::black_box(project::project(&state.probe, order));
        })
    };
    // One thread, one normal after another: the per-pixel work of a shader.
    let e = sh::irradiance_coefficients(&state.radiance, order, &w);
    let basis = sh::ShBasis::<f64>::new(order);
    let mut scratch = vec![0.0; basis.len()];
    let (gw, gh) = EVAL_GRID;
    let normals: Vec<[f64; 3]> = (0..gw * gh).map(|k| reference::grid_normal(gw, gh, k / gw, k % gw)).collect();
    let grid = seconds_per_call(0.01, || {
        for n in &normals {
            std::hint::black_box(sh::evaluate_with(&basis, &e, *n, &mut scratch));
        }
    });
    OrderCost {
        order,
        project_seconds,
        eval_seconds: grid / (EVAL_GRID.0 * EVAL_GRID.1) as f64,
        error: state.error(order, &w),
    }
}

/// Normals of the O(S·T) measurement: T stays fixed while S grows.
pub const SCALING_GRID: (usize, usize) = (32, 16);
/// Largest probe the O(S·T) measurement sums over (a fraction of a second
/// per point even in a browser).
pub const SCALING_MAX_TEXELS: usize = 256 * 128;

/// One point of the O(S·T) plot: brute force against SH on the same input.
#[derive(Clone, Copy, Debug)]
pub struct BruteForcePoint {
    /// S: texels of the downsampled probe.
    pub texels: usize,
    /// T: normals of the map.
    pub normals: usize,
    pub brute_seconds: f64,
    /// Projection to order 2 plus evaluation of the T normals.
    pub sh_seconds: f64,
}

/// Downsampling factors of the O(S·T) plot, largest S last: S from about
/// 512 texels up to [`SCALING_MAX_TEXELS`].
pub fn scaling_factors(probe: &Probe) -> Vec<usize> {
    let mut factors = Vec::new();
    let mut f = probe.downsample_factor_for(SCALING_MAX_TEXELS);
    while probe.width() / f * (probe.height() / f) >= 512 && factors.len() < 8 {
        factors.push(f);
        if !(probe.width().is_multiple_of(2 * f) && probe.height().is_multiple_of(2 * f)) {
            break;
        }
        f *= 2;
    }
    factors.reverse();
    factors
}

/// Times the brute force and SH on `probe` downsampled by `factor`.
pub fn measure_brute_force(probe: &Probe, factor: usize) -> BruteForcePoint {
    let small = probe.downsample(factor);
    let (w, h) = SCALING_GRID;
    let brute_seconds = seconds_per_call(0.05, || {
        std::hint::black_box(reference::exact_irradiance(&small, w, h, &|_| {}));
    });
    let sh_seconds = seconds_per_call(0.01, || {
        let l = project::project(&small, 2);
        let e = sh::irradiance_coefficients(&l, 2, &sh::Window::None);
        std::hint::black_box(reference::sh_irradiance(&e, w, h));
    });
    BruteForcePoint { texels: small.width() * small.height(), normals: w * h, brute_seconds, sh_seconds }
}

/// One row of the hard-cases table: a window at an order and what it does.
#[derive(Clone, Debug)]
pub struct WindowRow {
    pub kind: sh::WindowKind,
    pub window: sh::Window,
    /// Lowest E_L over the sphere (all channels), as a fraction of the
    /// irradiance π·L̄ a uniform environment of the same mean would give.
    pub relative_min: f64,
    pub error: Option<reference::ErrorMetrics>,
}

/// Every window at `order` on `state`.
pub fn window_table(state: &ProbeState, order: usize) -> Vec<WindowRow> {
    let mean = sh::mean_value(&state.radiance);
    sh::WindowKind::ALL
        .iter()
        .map(|&(kind, _, _)| {
            let window = kind.resolve(&state.radiance, order, None);
            let min = sh::min_irradiance(&state.radiance, order, &window).into_iter().fold(f64::INFINITY, f64::min);
            let relative_min = if mean > 0.0 { min / (std::f64::consts::PI * mean) } else { 0.0 };
            WindowRow { kind, window, relative_min, error: state.error(order, &window) }
        })
        .collect()
}

/// Wall-clock timer (web-time's `Instant` is `performance.now()` on wasm,
/// where `std::time::Instant` panics).
#[derive(Debug, Clone, Copy)]
pub struct Timer(web_time::Instant);

impl Timer {
    pub fn start() -> Timer {
        Timer(web_time::Instant::now())
    }

    pub fn seconds(&self) -> f64 {
        self.0.elapsed().as_secs_f64()
    }
}

/// An exposure that maps the probe's mean radiance to about 0.6 of white,
/// so any probe, dim or blinding, shows detail at first sight.
pub fn auto_exposure(radiance: &[[f64; 3]]) -> f32 {
    let mean = sh::mean_value(radiance);
    if mean > 0.0 { (0.6 / mean) as f32 } else { 1.0 }
}

/// Which probe generation each renderer resource was uploaded from: every
/// resource goes up once per probe, and only when a key reads it (the
/// environment for reflection/background, the exact map for exact/error).
#[derive(Debug, Default)]
pub struct Uploaded {
    radiance: Option<usize>,
    environment: Option<usize>,
    exact: Option<usize>,
}

impl Uploaded {
    /// Uploads what `effects` reads from `state` (generation `generation`)
    /// and the renderer does not hold yet.
    pub fn sync(&mut self, renderer: &mut Renderer, effects: Effects, state: &ProbeState, generation: usize) {
        if self.radiance != Some(generation) {
            renderer.set_radiance(&state.radiance);
            self.radiance = Some(generation);
        }
        if effects.intersects(Effects::ENVIRONMENT) && self.environment != Some(generation) {
            renderer.set_environment(&state.probe);
            self.environment = Some(generation);
        }
        let exact = state.exact.is_some().then_some(generation);
        if effects.intersects(Effects::EXACT_MAP) && self.exact != exact {
            renderer.set_exact_irradiance(state.exact.as_ref());
            self.exact = exact;
        }
    }
}

/// Hands a fresh renderer what `scene.effects` reads from `state`, as the
/// app does ([`Uploaded::sync`]), computing the exact map first if a view
/// needs it.
pub fn prepare(renderer: &mut Renderer, scene: &Scene, state: &mut ProbeState, progress: &(dyn Fn(f64) + Sync)) {
    if scene.effects.intersects(Effects::EXACT_MAP) && !state.coefficients_only {
        state.ensure_exact(progress);
    }
    Uploaded::default().sync(renderer, scene.effects, state, 0);
}

/// Renders a scene offscreen on a headless device: `shlab render` and tests.
#[cfg(not(target_arch = "wasm32"))]
pub fn render_offscreen(scene: &Scene, probe: Probe, width: u32, height: u32) -> Result<Vec<u8>, String> {
    let (device, queue, _) = crate::render::headless_device()?;
    let mut renderer = Renderer::new(device, queue);
    let mut state = ProbeState::new(probe);
    prepare(&mut renderer, scene, &mut state, &|_| {});
    renderer.render_to_rgba8(scene, width, height)
}
