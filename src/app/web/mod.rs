//! The browser entry point: `WebHandle` is what web/index.html drives.
//!
//! index.html asks `navigator.gpu` for an adapter first and passes the
//! result as `backend`: "webgpu" when one is there, "webgl" otherwise or
//! when the URL says `?backend=webgl`. The same `ShLabApp` runs as natively.
//!
//! A dropped or opened probe is decoded and projected off the page's
//! thread: web/worker.js loads this same module in a Web Worker and calls
//! [`decode_probe`] and [`DecodedProbe::project`]; the page hands the result
//! to [`WebHandle::load_decoded`], which only copies it in.
//!
//! The exact irradiance map runs in that worker too: when the exact or
//! error view needs it, the model asks ([`WebHandle::take_exact_request`]
//! hands the page the probe's id and full-resolution pixels), the worker
//! runs [`compute_exact_map`] (the native job's
//! [`shlab_core::model::state::compute_exact`]: row arcs on an equirect probe,
//! the tile hierarchy otherwise, on the same [`shlab_core::model::state::EXACT_GRID`]),
//! posts progress ([`WebHandle::exact_progress`], the "computing the exact
//! irradiance … N%" overlay) and the map ([`WebHandle::load_exact`]),
//! tagged with the probe's id so a map for a probe replaced meanwhile is
//! dropped. Without a module worker the page steps the map itself.
//!
//! `?bench` runs [`bench_table`] in the worker: the tables of `shlab
//! bench` ([`shlab_core::bench`]) on the browser's sizes, one thread.

use crate::ui::recovery::Host;
use crate::ui::{AppStart, ShLabApp};
use shlab_core::model::{LoadError, ProbeState};
use shlab_core::probe::{Layout, LoadReport, Probe};
use std::sync::Arc;
use wasm_bindgen::prelude::*;

mod exact;
pub use exact::{ExactMap, ExactRequest, compute_exact_map};

#[wasm_bindgen]
extern "C" {
    /// web/app.js's hook: the app's first pass has ended (its frame is
    /// painted next); the page records `window.shlabFirstFrame`.
    #[wasm_bindgen(js_name = shlabFramePainted)]
    fn frame_painted();
    /// web/worker.js's hook (a global of the worker): the exact map's
    /// progress, 0 to 1, which it posts to the page.
    #[wasm_bindgen(js_name = shlabExactProgress)]
    fn exact_progress_hook(fraction: f64);
    /// web/app.js's hook: a step of the start (window.shlabStartTimes\[step\]
    /// = performance.now(), the first time only), for web/test/first-frame.mjs.
    #[wasm_bindgen(js_name = shlabMark)]
    fn mark_hook(step: &str);
}

/// Records a step of the page's start (adapter and device ready, default
/// probe decoded and projected, each pipeline built, first pass begun) in
/// `window.shlabStartTimes`: where the time to the first frame goes. Called
/// on the page's thread only (the worker defines no hook).
fn mark(step: &str) {
    mark_hook(step);
}

#[wasm_bindgen]
pub struct WebHandle {
    runner: eframe::WebRunner,
}

impl std::fmt::Debug for WebHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("WebHandle")
    }
}

#[wasm_bindgen]
impl WebHandle {
    #[wasm_bindgen(constructor)]
    #[expect(clippy::new_without_default)]
    pub fn new() -> Self {
        eframe::WebLogger::init(log::LevelFilter::Warn).ok();
        WebHandle { runner: eframe::WebRunner::new() }
    }

    /// Starts the app on `canvas` with backend "webgpu" or "webgl".
    #[wasm_bindgen]
    pub async fn start(&self, canvas: web_sys::HtmlCanvasElement, backend: String) -> Result<(), JsValue> {
        shlab_core::platform::set_mark_hook(mark);
        let mut options = eframe::WebOptions::default();
        if let eframe::egui_wgpu::WgpuSetup::CreateNew(create) = &mut options.wgpu_options.wgpu_setup {
            create.instance_descriptor.backends =
                if backend == "webgl" { wgpu::Backends::GL } else { wgpu::Backends::BROWSER_WEBGPU };
        }
        let start = AppStart::from_hash(&web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default());
        self.runner
            .start(
                canvas,
                options,
                Box::new(|cc| {
                    mark("device");
                    // The page times its first drawn frame (the browser test
                    // reads window.shlabFirstFrame): told once, at the end of
                    // the first pass, which paints right after it.
                    let told = std::sync::atomic::AtomicBool::new(false);
                    cc.egui_ctx.on_end_pass(
                        "first frame",
                        Arc::new(move |_| {
                            if !told.swap(true, std::sync::atomic::Ordering::Relaxed) {
                                frame_painted();
                            }
                        }),
                    );
                    let began = std::sync::atomic::AtomicBool::new(false);
                    cc.egui_ctx.on_begin_pass(
                        "first pass",
                        Arc::new(move |_| {
                            if !began.swap(true, std::sync::atomic::Ordering::Relaxed) {
                                mark("pass");
                            }
                        }),
                    );
                    let app = ShLabApp::new(cc, start);
                    mark("app");
                    Ok(Box::new(Host::new(cc, app)))
                }),
            )
            .await
    }

    /// The app, unless it has been parked (or the runner panicked).
    fn app(&self) -> Option<std::cell::RefMut<'_, ShLabApp>> {
        std::cell::RefMut::filter_map(self.runner.app_mut::<Host>()?, |host| host.app_mut()).ok()
    }

    /// Why the GPU device was lost, or "" while it is fine: the page polls
    /// this and restarts the app on a new canvas (see `ui::recovery`).
    #[wasm_bindgen]
    pub fn device_lost(&self) -> String {
        if crate::ui::recovery::is_parked() {
            return "parked".to_string();
        }
        self.runner.app_mut::<Host>().and_then(|host| host.lost()).unwrap_or_default()
    }

    /// Parks the app (model, lecture, settings) for the next runner and
    /// stops this one: the page calls it when the device or the WebGL
    /// context is lost, then starts a new `WebHandle` on a new canvas.
    #[wasm_bindgen]
    pub fn park_and_stop(&self, reason: String) {
        if let Some(mut host) = self.runner.app_mut::<Host>() {
            host.park(reason);
        }
        self.runner.destroy();
    }

    /// Why the previous device was lost once the app has recovered ("" if it never was).
    #[wasm_bindgen]
    pub fn recovered_from(&self) -> String {
        self.app().and_then(|app| app.recovered_from().map(str::to_string)).unwrap_or_default()
    }

    /// Which backend and adapter the app runs on, for the page and tests.
    #[wasm_bindgen]
    pub fn backend(&self) -> String {
        self.app().map(|app| app.adapter_name().to_string()).unwrap_or_default()
    }

    /// Loads a probe from file bytes (file input, drop or fetch). A bad file
    /// shows a message and the previous probe stays.
    #[wasm_bindgen]
    pub fn load_probe(&self, name: String, bytes: Vec<u8>) {
        if let Some(mut app) = self.app() {
            app.open_probe_bytes(name, bytes);
        }
    }

    /// The probe shown now.
    #[wasm_bindgen]
    pub fn probe_name(&self) -> String {
        self.app().map(|app| app.probe_name().to_string()).unwrap_or_default()
    }

    /// A bundled probe the app asks for (a lesson names it), or "": the
    /// page fetches it from probes/ and loads it like any other file.
    #[wasm_bindgen]
    pub fn take_probe_request(&self) -> String {
        self.app().and_then(|mut app| app.take_probe_request()).unwrap_or_default()
    }

    /// Whether presenter mode (F) is on.
    #[wasm_bindgen]
    pub fn presenter(&self) -> bool {
        self.app().is_some_and(|app| app.presenter())
    }

    /// Id of the lesson shown ("" outside the lessons).
    #[wasm_bindgen]
    pub fn lesson(&self) -> String {
        self.app().and_then(|app| app.lesson_id().map(str::to_string)).unwrap_or_default()
    }

    /// Ids of every lesson, in order, one per line.
    #[wasm_bindgen]
    pub fn lessons(&self) -> String {
        self.app().map(|app| app.lesson_ids().join("\n")).unwrap_or_default()
    }

    /// The messages the app shows, newest last, one per line.
    #[wasm_bindgen]
    pub fn messages(&self) -> String {
        self.app().map(|app| app.messages().join("\n")).unwrap_or_default()
    }

    #[wasm_bindgen]
    pub fn has_panicked(&self) -> bool {
        self.runner.has_panicked()
    }

    #[wasm_bindgen]
    pub fn panic_message(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.message())
    }
}

/// The bundled probes' file names, one a line, for the page's menu and
/// its `#probe=` check: `assets::BUNDLED_PROBE_NAMES`, so the page keeps no
/// list of its own.
#[wasm_bindgen]
pub fn bundled_probe_names() -> String {
    shlab_core::assets::BUNDLED_PROBE_NAMES.join("\n")
}

/// A probe decoded in the worker, ready to cross to the page as plain
/// arrays (pixels as RGB f32, coefficients as RGB f64 up to order 16).
/// Decoding and projecting are two calls so the worker can report progress
/// between them.
#[wasm_bindgen]
pub struct DecodedProbe(Stage);

enum Stage {
    Decoded(Probe),
    /// After [`DecodedProbe::project`]: the app's own projection.
    Projected(ProbeState),
}

impl std::fmt::Debug for DecodedProbe {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DecodedProbe").field("name", &self.probe().name).finish_non_exhaustive()
    }
}

/// Decodes file bytes as the app does ([`shlab_core::model::state::decode`]): the first
/// half of the worker's job. The error names the file.
#[wasm_bindgen]
pub fn decode_probe(name: String, bytes: Vec<u8>) -> Result<DecodedProbe, String> {
    let probe = shlab_core::model::state::decode(&name, &bytes).map_err(|e| e.to_string())?;
    Ok(DecodedProbe(Stage::Decoded(probe)))
}

impl DecodedProbe {
    fn probe(&self) -> &Probe {
        match &self.0 {
            Stage::Decoded(p) => p,
            Stage::Projected(s) => &s.probe,
        }
    }

    fn state(&self) -> Option<&ProbeState> {
        match &self.0 {
            Stage::Decoded(_) => None,
            Stage::Projected(s) => Some(s),
        }
    }
}

#[wasm_bindgen]
impl DecodedProbe {
    /// Projects onto SH up to the app's maximum order: the second half.
    /// (In JS this consumes the object: use the one it returns.)
    pub fn project(self) -> DecodedProbe {
        match self.0 {
            Stage::Decoded(probe) => DecodedProbe(Stage::Projected(ProbeState::new(probe))),
            projected => DecodedProbe(projected),
        }
    }

    pub fn name(&self) -> String {
        self.probe().name.clone()
    }

    pub fn layout(&self) -> String {
        self.probe().layout().name().to_string()
    }

    pub fn width(&self) -> usize {
        self.probe().width()
    }

    pub fn height(&self) -> usize {
        self.probe().height()
    }

    pub fn pixels(&self) -> Vec<f32> {
        self.probe().pixels.iter().flatten().copied().collect()
    }

    /// The area-averaged copy the brute force sums over (made with the
    /// projection, so the page does not downsample): width, height, pixels.
    pub fn small_width(&self) -> usize {
        self.state().map_or(0, |s| s.small.width())
    }

    pub fn small_height(&self) -> usize {
        self.state().map_or(0, |s| s.small.height())
    }

    pub fn small_pixels(&self) -> Vec<f32> {
        self.state().iter().flat_map(|s| s.small.pixels.iter().flatten().copied()).collect()
    }

    /// Empty before [`DecodedProbe::project`].
    pub fn radiance(&self) -> Vec<f64> {
        self.state().iter().flat_map(|s| s.radiance.iter().flatten().copied()).collect()
    }

    pub fn project_seconds(&self) -> f64 {
        self.state().map_or(0.0, |s| s.projection.seconds)
    }

    /// What decoding changed (bad pixels, downsampling), as JSON.
    pub fn report(&self) -> String {
        serde_json::to_string(&self.probe().report).unwrap_or_default()
    }
}

#[wasm_bindgen]
impl WebHandle {
    /// Takes a probe the worker decoded and projected ([`DecodedProbe`]'s
    /// arrays). Checks the sizes again; a mismatch is a message, not a panic.
    #[allow(clippy::too_many_arguments)]
    pub fn load_decoded(
        &self,
        name: String,
        layout: String,
        width: usize,
        height: usize,
        pixels: Vec<f32>,
        small_width: usize,
        small_height: usize,
        small_pixels: Vec<f32>,
        radiance: Vec<f64>,
        project_seconds: f64,
        report: String,
    ) {
        let Some(mut app) = self.app() else { return };
        let arrays = DecodedArrays { width, height, pixels, small_width, small_height, small_pixels, radiance };
        let state = arrays.state(&name, &layout, project_seconds, &report);
        app.open_state(state.map_err(LoadError::Handover));
    }

    /// The worker could not decode a file: show why; the probe stays.
    pub fn probe_failed(&self, message: String) {
        if let Some(mut app) = self.app() {
            app.open_state(Err(LoadError::Handover(message)));
        }
    }
}

/// A [`DecodedProbe`]'s arrays as the page received them.
struct DecodedArrays {
    width: usize,
    height: usize,
    pixels: Vec<f32>,
    small_width: usize,
    small_height: usize,
    small_pixels: Vec<f32>,
    radiance: Vec<f64>,
}

impl DecodedArrays {
    /// The probe state they describe; checks the sizes again (a mismatch
    /// is a message naming the probe, not a panic).
    fn state(self, name: &str, layout: &str, project_seconds: f64, report: &str) -> Result<ProbeState, String> {
        let DecodedArrays { width, height, pixels, small_width, small_height, small_pixels, radiance } = self;
        let layout = Layout::from_name(layout).ok_or_else(|| format!("{name}: unknown layout '{layout}'"))?;
        if pixels.len() != 3 * width * height
            || small_pixels.len() != 3 * small_width * small_height
            || radiance.len() != 3 * shlab_core::sh::coefficient_count(shlab_core::scene::MAX_ORDER)
        {
            return Err(format!("{name}: the decoded arrays do not match {width}×{height}"));
        }
        let rgb = |v: &[f32]| v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect::<Vec<_>>();
        let report = serde_json::from_str::<LoadReport>(report).unwrap_or_default();
        let mut probe = Probe::from_pixels(name, layout, width, height, rgb(&pixels)).map_err(|e| e.to_string())?;
        let mut small = Probe::from_pixels(name, layout, small_width, small_height, rgb(&small_pixels))
            .map_err(|e| e.to_string())?;
        small.report = report.clone();
        probe.report = report;
        let radiance = radiance.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let run = shlab_core::model::ProjectionRun::cpu(shlab_core::model::projection::cpu_label(), project_seconds);
        Ok(ProbeState::from_parts(probe, small, radiance, run))
    }
}

/// The `?bench` tables, in the order the page runs them.
#[wasm_bindgen]
pub fn bench_topics() -> String {
    shlab_core::bench::WEB_TOPICS.join("\n")
}

/// What the bench ran on, from inside the wasm.
#[wasm_bindgen]
pub fn bench_machine() -> String {
    format!("wasm32, {} thread(s), SIMD: {}", shlab_core::bench::threads(), shlab_core::project::simd_level())
}

/// One `?bench` table as Markdown ([`shlab_core::bench::Plan::web`]: the rows
/// `shlab bench --web` prints natively).
#[wasm_bindgen]
pub fn bench_table(topic: String) -> Result<String, String> {
    let plan = shlab_core::bench::Plan::web();
    let mut md = String::new();
    let mut json = serde_json::Map::new();
    match topic.as_str() {
        "projection" => shlab_core::bench::projection(&plan, 1, &mut md, &mut json)?,
        "exact" => shlab_core::bench::exact(&plan, &mut md, &mut json)?,
        "decode" => {
            let inputs =
                [(shlab_core::assets::DEFAULT_PROBE_NAME.to_string(), shlab_core::assets::DEFAULT_PROBE.to_vec())];
            shlab_core::bench::decode(&plan, "the bundled probe", &inputs, &mut md, &mut json)?
        }
        other => {
            return Err(format!("?bench: no table {other:?} (one of {})", shlab_core::bench::WEB_TOPICS.join(", ")));
        }
    }
    Ok(md)
}

/// Test hooks for the browser test (web/test/browser-test.mjs): egui draws
/// into one canvas, so the test asks where a named widget was drawn in the
/// last frame (see [`crate::ui::panels::marks`]) and drives it with the real
/// mouse and keyboard, then reads what the app said.
#[wasm_bindgen]
impl WebHandle {
    /// Where widget `name` was drawn in the last frame, as JSON in CSS pixels
    /// from the canvas' top-left: `{"rect": {"x", "y", "w", "h"}, "visible": {…} or null}`
    /// (`visible`: the part a scroll area shows); "" when it was not drawn.
    pub fn widget_rect(&self, name: String) -> String {
        let json =
            |r: eframe::egui::Rect| serde_json::json!({ "x": r.min.x, "y": r.min.y, "w": r.width(), "h": r.height() });
        crate::ui::panels::marks::place_of(&name)
            .map(|p| serde_json::json!({ "rect": json(p.rect), "visible": p.visible.map(json) }).to_string())
            .unwrap_or_default()
    }

    /// The names marked in the last frame, one a line (for a test's message).
    pub fn widget_names(&self) -> String {
        crate::ui::panels::marks::names().join("\n")
    }

    /// The verdict shown under question `number` (from 1) of the lesson, or "".
    pub fn question_verdict(&self, number: usize) -> String {
        crate::ui::panels::marks::text_of(&format!("question {number} verdict")).unwrap_or_default()
    }
}

/// A certified minimum or SH error the model asks the worker for
/// ([`shlab_core::model::jobs::DerivedRequest`]): its number, to pass back with
/// the answer, and the plain arrays the worker's [`compute_derived`] takes.
#[wasm_bindgen]
pub struct DerivedJob {
    id: u64,
    request: shlab_core::model::jobs::DerivedRequest,
}

impl std::fmt::Debug for DerivedJob {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DerivedJob").field("id", &self.id).field("kind", &self.request.kind).finish_non_exhaustive()
    }
}

#[wasm_bindgen]
impl DerivedJob {
    pub fn id(&self) -> f64 {
        self.id as f64
    }

    /// "min" or "error".
    pub fn kind(&self) -> String {
        self.request.kind.name().to_string()
    }

    /// RGB radiance coefficients, row by row.
    pub fn radiance(&self) -> Vec<f64> {
        self.request.radiance.clone()
    }

    pub fn order(&self) -> usize {
        self.request.order
    }

    /// The window as numbers (`jobs::encode_window`).
    pub fn window(&self) -> Vec<f64> {
        self.request.window.clone()
    }

    /// The exact map for the error (0×0 and empty for the minimum).
    pub fn exact_width(&self) -> usize {
        self.request.exact_width
    }

    pub fn exact_height(&self) -> usize {
        self.request.exact_height
    }

    /// RGB per normal, row by row (a copy, transferred to the worker).
    pub fn exact(&self) -> Vec<f64> {
        self.request.exact.clone()
    }
}

/// The worker's half of a [`DerivedJob`]: `jobs::answer_derived`, the
/// native job's functions, on the arrays the page handed over. The error
/// says what does not fit.
#[wasm_bindgen]
#[allow(clippy::too_many_arguments)]
pub fn compute_derived(
    kind: String,
    radiance: Vec<f64>,
    order: usize,
    window: Vec<f64>,
    exact_width: usize,
    exact_height: usize,
    exact: Vec<f64>,
) -> Result<Vec<f64>, String> {
    use shlab_core::model::jobs::{DerivedKind, DerivedRequest, answer_derived};
    let kind = DerivedKind::from_name(&kind).ok_or_else(|| format!("no derived job {kind:?}"))?;
    answer_derived(&DerivedRequest { kind, radiance, order, window, exact_width, exact_height, exact })
}

#[wasm_bindgen]
impl WebHandle {
    /// The page has a module worker for the certified minimum and the SH
    /// error (on), or has lost it (off: the page computes them, the ones
    /// asked and not answered too).
    pub fn set_derived_worker(&self, on: bool) {
        if let Some(mut app) = self.app() {
            let model = app.model_mut();
            if on {
                model.use_derived_worker();
            } else {
                model.derived_worker_lost();
            }
        }
    }

    /// The next certified minimum or SH error for the worker, taken once
    /// (the page polls this), or undefined.
    pub fn take_derived_request(&self) -> Option<DerivedJob> {
        let (id, request) = self.app()?.model_mut().take_derived_request()?;
        Some(DerivedJob { id, request })
    }

    /// The worker's answer to job `id`; false when it was dropped (the
    /// order, window or probe changed meanwhile) or does not fit.
    pub fn load_derived(&self, id: f64, values: Vec<f64>) -> bool {
        self.app().is_some_and(|mut app| app.model_mut().take_worker_derived(id as u64, &values))
    }

    /// The worker failed job `id`: say why; the page computes them from now on.
    pub fn derived_failed(&self, message: String) {
        if let Some(mut app) = self.app() {
            let model = app.model_mut();
            model.note(format!("{message} (computed on the page instead)"));
            model.derived_worker_lost();
        }
    }

    /// The status line's numbers as JSON, null while computing: `{"min_irradiance",
    /// "nrms", "max_rel"}` (luminance), for the browser test.
    pub fn status_numbers(&self) -> String {
        let Some(app) = self.app() else { return String::new() };
        let model = app.model();
        let error = model.error();
        serde_json::json!({
            "min_irradiance": model.min_irradiance(),
            "nrms": error.map(|e| e.nrms[3]),
            "max_rel": error.map(|e| e.max_rel[3]),
        })
        .to_string()
    }
}
