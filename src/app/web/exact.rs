//! The exact irradiance map in the page's Web Worker: the model's request
//! ([`ExactRequest`], taken with [`WebHandle::take_exact_request`]), the
//! worker's [`compute_exact_map`] (the native job's function) and its map
//! handed back ([`ExactMap`], [`WebHandle::load_exact`]).

use super::WebHandle;
use super::exact_progress_hook;
use shlab_core::model::state::ExactResult;
use shlab_core::probe::{Layout, Probe};
use shlab_core::reference::IrradianceMap;
use std::sync::Arc;
use wasm_bindgen::prelude::*;

/// The exact map the model asks the worker for: the probe's id (a number
/// for JavaScript) and its full-resolution probe.
#[wasm_bindgen]
pub struct ExactRequest {
    probe_id: u64,
    probe: Arc<Probe>,
}

impl std::fmt::Debug for ExactRequest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactRequest").field("probe_id", &self.probe_id).finish_non_exhaustive()
    }
}

#[wasm_bindgen]
impl ExactRequest {
    /// The id of the probe the map is for (pass it back with the map).
    pub fn probe_id(&self) -> f64 {
        self.probe_id as f64
    }

    pub fn name(&self) -> String {
        self.probe.name.clone()
    }

    pub fn layout(&self) -> String {
        self.probe.layout().name().to_string()
    }

    pub fn width(&self) -> usize {
        self.probe.width()
    }

    pub fn height(&self) -> usize {
        self.probe.height()
    }

    /// RGB f32, row by row (a copy, transferred to the worker).
    pub fn pixels(&self) -> Vec<f32> {
        self.probe.pixels.iter().flatten().copied().collect()
    }
}

/// A finished exact map in the worker, ready to cross to the page.
#[wasm_bindgen]
pub struct ExactMap(ExactResult);

impl std::fmt::Debug for ExactMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactMap").field("seconds", &self.0.seconds).finish_non_exhaustive()
    }
}

#[wasm_bindgen]
impl ExactMap {
    pub fn width(&self) -> usize {
        self.0.map.width
    }

    pub fn height(&self) -> usize {
        self.0.map.height
    }

    /// E per normal, RGB f64, row by row.
    pub fn values(&self) -> Vec<f64> {
        self.0.map.values.iter().flatten().copied().collect()
    }

    /// Hierarchy build and map, in the worker.
    pub fn seconds(&self) -> f64 {
        self.0.seconds
    }

    /// Texels summed over (the full probe).
    pub fn texels(&self) -> usize {
        self.0.texels
    }
}

/// The worker's half of the exact map: the probe's pixels as the page
/// handed them over, summed by the native job's function
/// ([`shlab_core::model::state::compute_exact`]); progress goes to the worker's
/// `shlabExactProgress`. The error names the probe.
#[wasm_bindgen]
pub fn compute_exact_map(
    name: String,
    layout: String,
    width: usize,
    height: usize,
    pixels: Vec<f32>,
) -> Result<ExactMap, String> {
    let layout = Layout::from_name(&layout).ok_or_else(|| format!("{name}: unknown layout '{layout}'"))?;
    if pixels.len() != 3 * width * height {
        return Err(format!("{name}: {} values for a {width}×{height} probe", pixels.len()));
    }
    let rgb = pixels.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    drop(pixels);
    let probe = Probe::from_pixels(&name, layout, width, height, rgb).map_err(|e| e.to_string())?;
    Ok(ExactMap(shlab_core::model::state::compute_exact(&probe, &exact_progress_hook)))
}

#[wasm_bindgen]
impl WebHandle {
    /// The page has a module worker that computes exact maps (on), or it
    /// has lost it (off: the page steps them from then on).
    pub fn set_exact_worker(&self, on: bool) {
        if let Some(mut app) = self.app() {
            let model = app.model_mut();
            if on {
                model.use_exact_worker();
            } else {
                model.exact_worker_lost();
            }
        }
    }

    /// The exact map the app needs now, taken once (the page polls this and
    /// posts it to the worker), or undefined.
    pub fn take_exact_request(&self) -> Option<ExactRequest> {
        let mut app = self.app()?;
        let (probe_id, probe) = app.model_mut().take_exact_request()?;
        Some(ExactRequest { probe_id, probe })
    }

    /// The worker's progress on the map for `probe_id`.
    pub fn exact_progress(&self, probe_id: f64, fraction: f64) {
        if let Some(mut app) = self.app() {
            app.model_mut().worker_exact_progress(probe_id as u64, fraction as f32);
        }
    }

    /// The map the worker finished for `probe_id`; false when it was
    /// dropped (that probe was replaced meanwhile) or does not fit.
    pub fn load_exact(
        &self,
        probe_id: f64,
        width: usize,
        height: usize,
        values: Vec<f64>,
        seconds: f64,
        texels: usize,
    ) -> bool {
        let Some(mut app) = self.app() else { return false };
        let model = app.model_mut();
        if values.len() != 3 * width * height || (width, height) != shlab_core::model::state::EXACT_GRID {
            model.errors.push(format!(
                "the exact irradiance map from the worker is {width}×{height} with {} values",
                values.len()
            ));
            model.exact_worker_lost();
            return false;
        }
        let values = values.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let map = IrradianceMap { width, height, values };
        model.take_worker_exact(probe_id as u64, ExactResult { map, seconds, texels })
    }

    /// The worker failed on an exact map: say why; the page steps it instead.
    pub fn exact_failed(&self, message: String) {
        if let Some(mut app) = self.app() {
            let model = app.model_mut();
            model.note(format!("{message} (the exact irradiance is computed on the page instead)"));
            model.exact_worker_lost();
        }
    }

    /// The shown probe's exact map: 1 once it is there, its progress (0 to
    /// 1) while it is computed, −1 when it is neither (not needed yet, or
    /// a coefficient table).
    pub fn exact_fraction(&self) -> f64 {
        let Some(app) = self.app() else { return -1.0 };
        let model = app.model();
        if model.probe().exact.is_some() { 1.0 } else { model.exact_progress().map_or(-1.0, f64::from) }
    }
}
