//! Measurements the lessons show, taken on the device the app runs on:
//! what one SH order costs and how accurate it is, the O(S·T) brute force
//! against the exact tile hierarchy and SH as the probe grows, every window at one order, and the error
//! row of each probe measured so far. Timings are plain numbers here; the
//! figures draw them.

use super::state::ProbeState;
use crate::platform::Timer;
use crate::probe::Probe;
use crate::{project, reference, sh};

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

/// One point of the cost plot: the three ways to an irradiance map timed
/// on the same input, T normals fixed, S texels.
#[derive(Clone, Copy, Debug)]
pub struct BruteForcePoint {
    /// S: texels of the downsampled probe.
    pub texels: usize,
    /// T: normals of the map.
    pub normals: usize,
    /// The plain brute force, every texel for every normal: O(S·T).
    pub brute_seconds: f64,
    /// The tile hierarchy's one-off build over the S texels: O(S log S).
    pub hierarchy_build_seconds: f64,
    /// The hierarchy's map of T normals once built: about O(T·√S), and the
    /// same values as the brute force to round-off.
    pub hierarchy_map_seconds: f64,
    /// Projection to order 2 plus evaluation of the T normals.
    pub sh_seconds: f64,
}

impl BruteForcePoint {
    /// The hierarchy from scratch: build plus map.
    pub fn hierarchy_seconds(&self) -> f64 {
        self.hierarchy_build_seconds + self.hierarchy_map_seconds
    }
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

/// Times the brute force, the tile hierarchy and SH on `probe`
/// downsampled by `factor`.
pub fn measure_brute_force(probe: &Probe, factor: usize) -> BruteForcePoint {
    let small = probe.downsample(factor);
    let (w, h) = SCALING_GRID;
    let brute_seconds = seconds_per_call(0.05, || {
        std::hint::black_box(reference::brute_force_irradiance(&small, w, h, &|_| {}));
    });
    let hierarchy_build_seconds = seconds_per_call(0.02, || {
        std::hint::black_box(reference::IrradianceHierarchy::new(&small));
    });
    let hierarchy = reference::IrradianceHierarchy::new(&small);
    let hierarchy_map_seconds = seconds_per_call(0.02, || {
        std::hint::black_box(reference::hierarchy_irradiance(&hierarchy, w, h, &|_| {}));
    });
    let sh_seconds = seconds_per_call(0.01, || {
        let l = project::project(&small, 2);
        let e = sh::irradiance_coefficients(&l, 2, &sh::Window::None);
        std::hint::black_box(reference::sh_irradiance(&e, w, h));
    });
    BruteForcePoint {
        texels: small.width() * small.height(),
        normals: w * h,
        brute_seconds,
        hierarchy_build_seconds,
        hierarchy_map_seconds,
        sh_seconds,
    }
}

/// The measured exponent a of time ∝ S^a: the least-squares slope of
/// log(seconds) against log(S) over `points` (S, seconds). None with fewer
/// than two distinct S or a time that is not positive.
pub fn fitted_exponent(points: &[(f64, f64)]) -> Option<f64> {
    if points.iter().any(|&(s, t)| s <= 0.0 || t <= 0.0 || !t.is_finite()) {
        return None;
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|&(s, t)| (s.ln(), t.ln())).collect();
    let n = logs.len() as f64;
    let (mx, my) = (logs.iter().map(|p| p.0).sum::<f64>() / n, logs.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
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
        .map(|&(kind, _)| {
            let window = kind.resolve(&state.radiance, order, None);
            let min = sh::min_irradiance(&state.radiance, order, &window).into_iter().fold(f64::INFINITY, f64::min);
            let relative_min = if mean > 0.0 { min / (std::f64::consts::PI * mean) } else { 0.0 };
            WindowRow { kind, window, relative_min, error: state.error(order, &window) }
        })
        .collect()
}

/// Orders of the results table's columns.
pub const RESULT_ORDERS: [usize; 4] = [0, 1, 2, 4];

/// One row of the results table: a probe's error at a few orders.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultRow {
    pub probe: String,
    /// nrms (channel mean) at [`RESULT_ORDERS`].
    pub nrms: [f64; 4],
    /// Seconds the exact map took (hierarchy build and map).
    pub exact_seconds: f64,
    /// Texels the exact map summed over.
    pub texels: usize,
}

impl ResultRow {
    /// The row of `state`, once its exact map is known.
    pub fn of(state: &ProbeState) -> Option<ResultRow> {
        let nrms = RESULT_ORDERS.map(|o| state.error(o, &sh::Window::None).map_or(f64::NAN, |e| e.nrms[3]));
        state.exact.is_some().then(|| ResultRow {
            probe: state.probe.name.clone(),
            nrms,
            exact_seconds: state.exact_seconds,
            texels: state.exact_texels,
        })
    }
}

/// Adds `row` to `rows` (replacing the same probe's), kept sorted by probe.
pub fn remember(rows: &mut Vec<ResultRow>, row: ResultRow) {
    rows.retain(|r| r.probe != row.probe);
    rows.push(row);
    rows.sort_by(|a, b| a.probe.cmp(&b.probe));
}
