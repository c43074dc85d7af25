//! The app's state without a screen: the scene, the loaded probe with an
//! id, the window as resolved for it, what is derived from them, the
//! background jobs and the messages for the user. No egui, no wgpu: the
//! UI draws a [`Model`] and the renderer uploads from it, so everything a
//! student sees is computed here, where a test can run it.
//!
//! A probe gets a new [`ProbeId`] whenever it is replaced. Every memoised
//! value ([`derived`]) and every background result carries the id it was
//! made for: an exact map that finishes for a probe replaced meanwhile is
//! dropped, and at most one runs per probe.

pub mod derived;
pub mod edit;
pub mod jobs;
pub mod measure;
pub mod measurements;
pub mod projection;
pub mod settings;
pub mod state;

pub use derived::{Derived, Memo, probe_frame_rotation, rotate_radiance, turned_equirect};
pub use edit::{BlendProbe, EDITABLE_ORDER};
pub use jobs::{JobKind, JobResult, Jobs, Waker};
pub use measure::ResultRow;
pub use measurements::{Pixels, Value};
pub use projection::{Projection, ProjectionPath, ProjectionRun, Projector};
pub use settings::{LightChange, Setting};
pub use state::{LoadError, ProbeState, SUN_PROBE_NAME, auto_exposure, picture_exposure, sun_probe};

use crate::platform::Timer;
use crate::reference::{ErrorMetrics, IrradianceMap};
use crate::scene::{Effects, Scene};
use crate::sh::{Window, WindowKind};

/// Which probe a value was made from: a new one for every probe loaded.
pub type ProbeId = u64;

/// What the scene and the lesson figure need computed this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Needs {
    /// The exact irradiance map (exact and error views, figures that
    /// compare with it).
    pub exact: bool,
}

/// The state a frame draws.
///
/// Every scene change goes through [`Model::apply`] with a [`Setting`]:
/// the controls panel, the viewport's drags, the lecture and a lesson's
/// steps share that one path, and the compiler holds them to it, since the
/// scene, the window choice, the spin, the blend, the jobs and what is
/// derived are private (read them through [`Model::scene`],
/// [`Model::window_choice`], [`Model::jobs`] and their neighbours). Four
/// fields stay public, none of them a scene change:
/// - `messages` and `errors`, the user's messages: the UI adds its own (a
///   file it could not read, a lesson file that does not parse) and clears
///   them when the student dismisses them;
/// - `frame_ms` and `render_ms`, the frame timings the UI measures.
pub struct Model {
    scene: Scene,
    /// The window shape chosen (the cutoff follows the order).
    window_choice: WindowKind,
    /// Turn the probe about the up axis (a lesson can ask for it).
    spin: bool,
    /// An exposure the shown lesson fixes (its `[scene] exposure`): kept
    /// when its probe arrives, instead of the one chosen for the picture.
    lesson_exposure: Option<f32>,
    state: ProbeState,
    probe_id: ProbeId,
    derived: Derived,
    jobs: Jobs,
    /// Warnings for the user (bad pixels replaced, ignored values), oldest first.
    pub messages: Vec<String>,
    /// Errors for the user (a file that could not be read or decoded), oldest first.
    pub errors: Vec<String>,
    /// The error row of every probe whose exact map has been computed, by name.
    results: Vec<ResultRow>,
    /// A bundled probe the page should fetch (the browser embeds only the default).
    probe_request: Option<String>,
    /// Milliseconds of the last frame and of its render pass.
    pub frame_ms: f32,
    pub render_ms: f32,
    /// The effects that read the exact map (the renderer's
    /// `Bindings` decide which): off for a coefficient-only preset.
    exact_effects: Effects,
    /// Probes opened by name before, with what was computed for them
    /// (natively, at most [`REMEMBERED_PROBES`]): returning to a lesson's
    /// probe decodes and projects nothing again.
    remembered: Vec<ProbeState>,
    /// The blend's second probe ([`Setting::Blend`] moves toward it).
    blend: Option<BlendProbe>,
    /// The blend factor t: the lighting is (1 − t)·L_A + t·L_B.
    blend_t: f32,
    /// Blend probes chosen so far (each gets the next id).
    blend_ids: u64,
    /// The coefficient table (name, L_lm) before the first slider moved.
    edited: Option<(String, crate::sh::Coefficients)>,
}

/// Named probes kept after they are replaced (about 7 MB each).
pub const REMEMBERED_PROBES: usize = 8;

/// Seconds of the browser's stepped exact map per [`Model::settle`] round.
const SETTLE_STEP_SECONDS: f64 = 1.0;

/// How long [`Model::measure`] may wait: a big exact map takes seconds, minutes mean it is stuck.
pub const MEASURE_LIMIT_SECONDS: f64 = 600.0;

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("scene", &self.scene)
            .field("probe", &self.state.probe.name)
            .field("probe_id", &self.probe_id)
            .finish_non_exhaustive()
    }
}

impl Model {
    /// A model showing `state` in `scene`; `waker` asks the UI for a frame;
    /// `exact_effects` read the exact map (none exists for a coefficient table).
    pub fn new(
        state: ProbeState,
        scene: Scene,
        window_choice: WindowKind,
        waker: Waker,
        exact_effects: Effects,
    ) -> Model {
        let mut model = Model {
            scene,
            window_choice,
            spin: false,
            lesson_exposure: None,
            state,
            probe_id: 0,
            derived: Derived::default(),
            jobs: Jobs::new(waker),
            messages: Vec::new(),
            errors: Vec::new(),
            results: Vec::new(),
            probe_request: None,
            frame_ms: 0.0,
            render_ms: 0.0,
            exact_effects,
            remembered: Vec::new(),
            blend: None,
            blend_t: 0.0,
            blend_ids: 0,
            edited: None,
        };
        model.refresh();
        model
    }

    /// Shows `message` to the user, once: a message that repeats every frame
    /// (a failing render, a GPU error) is not added again.
    pub fn note(&mut self, message: String) {
        if !self.messages.contains(&message) {
            self.messages.push(message);
        }
    }

    /// The probe shown and what has been computed from it.
    pub fn probe(&self) -> &ProbeState {
        &self.state
    }

    /// The id of the probe shown.
    pub fn probe_id(&self) -> ProbeId {
        self.probe_id
    }

    /// Shows `state` from now on, as the student's latest choice: probes
    /// still loading from earlier choices are dropped when they finish.
    pub fn set_probe(&mut self, state: ProbeState) {
        self.jobs.supersede_probes();
        self.show(state);
    }

    /// Shows `state`: a new id, its warnings, an exposure that suits it. A
    /// coefficient table has no exact view, so the effects that read the
    /// brute force are turned off for it and the SH irradiance shown instead.
    fn show(&mut self, state: ProbeState) {
        for warning in state.probe.report.warnings(&state.probe.name) {
            self.note(warning);
        }
        if let Some(warning) = &state.projection.warning {
            self.note(warning.clone());
        }
        if state.coefficients_only && self.scene.effects.intersects(self.exact_effects) {
            // What the student looked at becomes the SH irradiance, not an
            // unlit object.
            self.scene.effects.set(self.exact_effects, false);
            self.scene.effects.set(Effects::SH_IRRADIANCE, true);
        }
        self.scene.exposure =
            self.lesson_exposure.unwrap_or_else(|| state::picture_exposure(self.scene.effects, &state));
        self.remember_probe(&state);
        self.state = state;
        self.edited = None;
        self.probe_id += 1;
        self.jobs.stepping = None;
        // A map the worker still computes for the previous probe arrives
        // with that probe's id and is dropped.
        self.jobs.worker_exact = None;
        self.refresh();
    }

    /// A probe loaded elsewhere (the browser's worker), or why it failed
    /// (the previous one stays).
    pub fn open(&mut self, state: Result<ProbeState, LoadError>) {
        match state {
            Ok(s) => self.set_probe(s),
            Err(e) => self.refused(e),
        }
    }

    /// A probe that did not load: say why; the shown one stays.
    fn refused(&mut self, e: LoadError) {
        self.errors.push(format!("{e} (kept the previous probe)"));
    }

    /// Takes the results of finished jobs: a probe replaces the shown one,
    /// an exact map is kept only for the probe it was computed for.
    pub fn poll_jobs(&mut self) {
        for result in self.jobs.poll() {
            match result {
                // `Jobs::poll` dropped the probes a newer choice replaced.
                JobResult::Probe(Ok(state)) => self.show(state),
                JobResult::Probe(Err(e)) => self.refused(e),
                JobResult::Cancelled => {}
                JobResult::Exact(result, id) if id == self.probe_id => self.take_exact(result),
                // A map for a probe replaced meanwhile is dropped.
                JobResult::Exact(..) => {}
                // Kept whatever their key: `refresh` starts the job for the
                // key wanted now if the state moved on meanwhile.
                JobResult::MinIrradiance(key, value) => {
                    self.derived.min_irradiance.finish(key, value);
                    self.refresh();
                }
                JobResult::Error(key, value) => {
                    self.derived.error.finish(key, value);
                    self.refresh();
                }
            }
        }
    }

    fn take_exact(&mut self, result: state::ExactResult) {
        self.state.set_exact(result);
        let state = self.state.clone();
        self.remember_probe(&state);
        if let Some(row) = ResultRow::of(&self.state) {
            measure::remember(&mut self.results, row);
        }
        self.refresh();
    }

    /// Starts the exact map when `needs` asks for it and it is not there:
    /// on a worker thread natively (one per probe); in the browser, asked of
    /// the page's Web Worker ([`Model::take_exact_request`]) or, without
    /// one, a few rows per frame on the page ([`Model::step`]).
    pub fn ensure(&mut self, needs: Needs) {
        if !needs.exact || self.state.exact.is_some() || self.state.coefficients_only {
            return;
        }
        let id = self.probe_id;
        if self.jobs.exact_worker {
            if self.jobs.worker_exact.as_ref().is_none_or(|w| w.probe != id) {
                self.jobs.worker_exact = Some(jobs::WorkerExact { probe: id, fraction: 0.0, sent: false });
                (self.jobs.waker())();
            }
        } else if cfg!(target_arch = "wasm32") {
            if self.jobs.stepping.as_ref().is_none_or(|s| s.probe != id) {
                self.jobs.stepping = Some(jobs::SteppedExact::new(&self.state, id));
                (self.jobs.waker())();
            }
        } else if !self.jobs.running(&JobKind::Exact(id)) {
            let probe = self.state.probe.clone();
            self.jobs.spawn(JobKind::Exact(id), move |progress| {
                JobResult::Exact(state::compute_exact(&probe, progress), id)
            });
        }
    }

    /// The exact map the page's Web Worker should compute now, taken once:
    /// the shown probe's id and its full-resolution probe (the worker runs
    /// [`state::compute_exact`] on it, the native job's function).
    pub fn take_exact_request(&mut self) -> Option<(ProbeId, std::sync::Arc<crate::probe::Probe>)> {
        let id = self.probe_id;
        let request = self.jobs.worker_exact.as_mut().filter(|w| w.probe == id && !w.sent)?;
        request.sent = true;
        Some((id, self.state.probe.clone()))
    }

    /// The worker's progress on the exact map of `probe` (0 to 1).
    pub fn worker_exact_progress(&mut self, probe: ProbeId, fraction: f32) {
        if let Some(w) = self.jobs.worker_exact.as_mut().filter(|w| w.probe == probe) {
            w.fraction = fraction.clamp(0.0, 1.0);
            (self.jobs.waker())();
        }
    }

    /// An exact map the worker finished for `probe`: taken like the native
    /// job's result when that probe is still shown, dropped when it was
    /// replaced meanwhile. Says whether it was taken.
    pub fn take_worker_exact(&mut self, probe: ProbeId, result: state::ExactResult) -> bool {
        if self.jobs.worker_exact.as_ref().is_some_and(|w| w.probe == probe) {
            self.jobs.worker_exact = None;
        }
        if probe != self.probe_id || self.state.exact.is_some() || self.state.coefficients_only {
            return false;
        }
        self.take_exact(result);
        (self.jobs.waker())();
        true
    }

    /// The page's worker cannot compute exact maps (it did not start, or
    /// it failed): from now on they are stepped on the page, starting with
    /// the one it was asked for.
    pub fn exact_worker_lost(&mut self) {
        self.jobs.exact_worker = false;
        self.jobs.worker_exact = None;
        (self.jobs.waker())();
    }

    /// How far the exact irradiance map of the shown probe is (0 to 1) while
    /// it is being computed; None when it is there, not needed, or cannot
    /// exist (a coefficient table). The exact and error views read it to say
    /// "computing…" instead of drawing a map that is not there yet.
    pub fn exact_progress(&self) -> Option<f32> {
        if self.state.exact.is_some() {
            return None;
        }
        self.jobs.fraction(&JobKind::Exact(self.probe_id))
    }

    /// Advances the browser's exact map by about `budget_seconds` of rows.
    pub fn step(&mut self, budget_seconds: f64) {
        let Some(stepping) = self.jobs.stepping.as_mut() else { return };
        if stepping.probe != self.probe_id {
            self.jobs.stepping = None;
        } else if stepping.step(budget_seconds) {
            if let Some(done) = self.jobs.stepping.take() {
                self.take_exact(done.finish());
            }
        } else {
            (self.jobs.waker())();
        }
    }

    /// One frame's work on the model, the same for the app's frame, the
    /// headless figure and [`Model::settle`]: takes the finished jobs,
    /// starts what `needs` and the scene's effects call for (the exact map
    /// for an exact view), advances the browser's stepped work by about
    /// `budget_seconds`, and resolves the numbers the frame shows.
    pub fn advance(&mut self, needs: Needs, budget_seconds: f64) {
        self.poll_jobs();
        let exact = needs.exact || self.scene.effects.intersects(self.exact_effects);
        self.ensure(Needs { exact });
        self.step(budget_seconds);
        self.refresh();
    }

    /// The one way to wait on the model: [`Model::advance`] until nothing
    /// is being computed, so every number `needs` and the scene call for is
    /// final (exact map, SH error, certified minimum, a loading probe). Work
    /// handed to the page's Web Worker, whose answer this blocking wait
    /// cannot receive, is done here with the same functions. For checks and
    /// headless pictures, never frames. Fails after `limit_seconds`.
    pub fn settle(&mut self, needs: Needs, limit_seconds: f64) -> Result<(), String> {
        let timer = Timer::start();
        loop {
            self.advance(needs, SETTLE_STEP_SECONDS);
            if !self.busy() {
                return Ok(());
            }
            self.do_workers_work_here();
            if timer.seconds() > limit_seconds {
                return Err(format!("still computing after {limit_seconds} s: {:?}", self.jobs));
            }
            #[cfg(not(target_arch = "wasm32"))]
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
    }

    /// What the page's Web Worker was asked, done here with the worker's
    /// functions, since a blocking wait cannot receive its answers: the
    /// exact map ([`state::compute_exact`]) and the certified minimum and
    /// SH error ([`Jobs::take_back_derived`]). A late answer from the
    /// worker is then dropped.
    fn do_workers_work_here(&mut self) {
        self.jobs.take_back_derived();
        let id = self.probe_id;
        if self.jobs.worker_exact.take().is_some_and(|w| w.probe == id) && self.state.exact.is_none() {
            let result = state::compute_exact(&self.state.probe, &|_| {});
            self.take_exact(result);
        }
    }

    /// Resolves the window and the numbers the status line shows, each
    /// only when what it depends on changed. The SH error and the certified
    /// minimum (up to seconds at high orders) are left to background jobs:
    /// this returns at once, and [`Model::error`] and
    /// [`Model::min_irradiance`] are None until they arrive
    /// ([`Model::settle`] waits for them).
    pub fn refresh(&mut self) {
        let (order, choice, id) = (self.scene.order, self.window_choice, self.probe_id);
        let radiance = &self.state.radiance;
        let window = *self.derived.window.get((order, choice, id), || choice.resolve(radiance, order, None));
        self.scene.window = window;
        let turn = self.scene.probe_rotation;
        let blend = self.blend_key();
        let blended = blend.map(|_| self.blended_radiance());
        let state = &self.state;
        let unturned = blended.as_ref().unwrap_or(&state.radiance);
        let turned = self.derived.radiance.get((id, turn, blend), || derived::rotate_radiance(unturned, &turn));
        let known = state.exact.is_some();
        let exact = self.derived.exact.get((id, known, turn), || {
            let exact = state.exact.as_ref()?;
            Some(if turn.is_identity() { exact.clone() } else { exact.turned(&derived::probe_frame_rotation(&turn)) })
        });
        // The turned SH against the turned brute force: the two agree as
        // well as unturned, up to the bilinear lookup of the exact map.
        let error_key = (id, order, window, known, turn);
        if self.derived.error.want(error_key) {
            match exact {
                None => self.derived.error.finish(error_key, None),
                // One at a time: a slider sweeping 2 → 16 starts the order
                // wanted when the running one finishes, not fifteen jobs.
                Some(exact) if !self.jobs.running(&JobKind::Error) => {
                    let (radiance, exact) = (turned.clone(), exact.clone());
                    self.jobs.spawn_derived(jobs::DerivedWork::Error {
                        key: error_key,
                        radiance,
                        order,
                        window,
                        exact,
                    });
                }
                Some(_) => {}
            }
        }
        let minimum_key = (id, order, window, blend);
        if self.derived.min_irradiance.want(minimum_key) && !self.jobs.running(&JobKind::MinIrradiance) {
            let radiance = unturned.clone();
            self.jobs.spawn_derived(jobs::DerivedWork::MinIrradiance { key: minimum_key, radiance, order, window });
        }
    }

    /// Radiance coefficients L_lm of the probe (blended toward the blend
    /// probe, if one is chosen) as turned by the scene's probe rotation, at
    /// the maximum order: M, the renderer and the exports read these (as of
    /// the last [`Model::refresh`]).
    pub fn radiance(&self) -> &crate::sh::Coefficients {
        self.derived.radiance.last().unwrap_or(&self.state.radiance)
    }

    /// The exact irradiance map as turned by the probe rotation (what the
    /// viewport shows), once computed (as of the last [`Model::refresh`]).
    pub fn turned_exact(&self) -> Option<&IrradianceMap> {
        self.derived.exact.last().and_then(Option::as_ref).or(self.state.exact.as_ref())
    }

    /// The window as used for the shown order (resolved by [`Model::refresh`]).
    pub fn window(&self) -> Window {
        self.scene.window
    }

    /// Error of the shown order against the exact map, once it is known
    /// (None without an exact map and while it is being computed:
    /// [`Model::error_pending`]).
    pub fn error(&self) -> Option<&ErrorMetrics> {
        self.derived.error.current().and_then(Option::as_ref)
    }

    /// Whether the error of the shown order is being computed.
    pub fn error_pending(&self) -> bool {
        self.derived.error.pending()
    }

    /// The certified lowest SH irradiance over the sphere at the shown
    /// order (all channels); None while it is being computed.
    pub fn min_irradiance(&self) -> Option<f64> {
        self.derived.min_irradiance.current().map(|m| m.iter().fold(f64::INFINITY, |a, &b| a.min(b)))
    }

    /// Whether a job is running: timings taken now would measure it.
    pub fn busy(&self) -> bool {
        self.jobs.busy()
    }

    /// Opens a bundled probe, paper preset or generated probe by name,
    /// unless it is shown or loading already.
    pub fn open_named_probe(&mut self, name: &str) {
        if self.state.probe.name == name || self.jobs.running(&JobKind::Load(name.to_string())) {
            return;
        }
        if let Some(state) = self.remembered.iter().find(|s| s.probe.name == name) {
            self.set_probe(state.clone());
            return;
        }
        if let Some((n, c)) = crate::assets::PAPER_PRESETS.iter().find(|(n, _)| *n == name) {
            self.set_probe(ProbeState::from_coefficients(n, c));
            return;
        }
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(bytes) = crate::assets::bundled_probe(name) {
            self.jobs.load(name.to_string(), bytes.to_vec());
            return;
        }
        if name == SUN_PROBE_NAME {
            self.set_probe(ProbeState::projected(sun_probe(), &self.jobs.projection));
        } else if name == crate::assets::DEFAULT_PROBE_NAME {
            self.set_probe(ProbeState::projected(crate::assets::default_probe(), &self.jobs.projection));
        } else if cfg!(target_arch = "wasm32") && crate::assets::BUNDLED_PROBE_NAMES.contains(&name) {
            // The page fetches it from probes/ (see `take_probe_request`).
            self.probe_request = Some(name.to_string());
        } else {
            self.messages.push(format!("{name} is not a bundled probe: open the file again"));
        }
    }

    /// Keeps a named probe (bundled, preset or generated) for when it is asked for again.
    fn remember_probe(&mut self, state: &ProbeState) {
        let name = state.probe.name.as_str();
        let named = crate::assets::BUNDLED_PROBE_NAMES.contains(&name)
            || name == SUN_PROBE_NAME
            || crate::assets::PAPER_PRESETS.iter().any(|(n, _)| *n == name);
        if cfg!(target_arch = "wasm32") || !named {
            return;
        }
        self.remembered.retain(|s| s.probe.name != name);
        self.remembered.push(state.clone());
        if self.remembered.len() > REMEMBERED_PROBES {
            self.remembered.remove(0);
        }
    }

    /// Shows a coefficient table read from another engine's format (the
    /// paste box): a coefficient-only probe named `name`.
    pub fn open_coefficients(&mut self, name: &str, radiance: &[[f64; 3]]) {
        self.set_probe(ProbeState::from_coefficients(name, radiance));
    }

    /// The bundled probe the page should fetch, taken once.
    pub fn take_probe_request(&mut self) -> Option<String> {
        self.probe_request.take()
    }

    /// The effects a coefficient-only preset cannot show.
    pub fn exact_effects(&self) -> Effects {
        self.exact_effects
    }

    /// The scene drawn (changed only by [`Model::apply`]).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The window shape chosen ([`Model::window`] is it resolved for the order).
    pub fn window_choice(&self) -> WindowKind {
        self.window_choice
    }

    /// Whether the probe turns about the up axis ([`Setting::Spin`]).
    pub fn spin(&self) -> bool {
        self.spin
    }

    /// The exposure the shown lesson fixes ([`Setting::LessonExposure`]).
    pub fn lesson_exposure(&self) -> Option<f32> {
        self.lesson_exposure
    }

    /// The blend factor t ([`Setting::Blend`]).
    pub fn blend_t(&self) -> f32 {
        self.blend_t
    }

    /// The error row of every probe whose exact map has been computed.
    pub fn results(&self) -> &[ResultRow] {
        &self.results
    }

    /// The background jobs: what runs, its progress, the layout and
    /// projection path files are read with.
    pub fn jobs(&self) -> &Jobs {
        &self.jobs
    }

    /// The memoised values (their counters say what was computed).
    pub fn derived(&self) -> &Derived {
        &self.derived
    }

    /// Decodes and projects the file `name` (its bytes read by the UI or
    /// handed over by the page) on a worker, with the layout chosen; it is
    /// shown when it arrives, as the student's latest choice.
    pub fn load_file(&mut self, name: String, bytes: Vec<u8>) {
        self.jobs.load(name, bytes);
    }

    /// The desktop's "Open probe…": `pick` (a blocking file dialog, so it
    /// runs on the worker) chooses a file, which is read and loaded like
    /// [`Model::load_file`]; nothing happens when it chooses none.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn load_chosen_file(&mut self, pick: impl FnOnce() -> Option<std::path::PathBuf> + Send + 'static) {
        let (choice, projection) = (self.jobs.layout, self.jobs.projection.clone());
        self.jobs.spawn(JobKind::Choose, move |progress| match pick() {
            None => JobResult::Cancelled,
            Some(path) => {
                let name = path.display().to_string();
                JobResult::Probe(match std::fs::read(&path) {
                    Ok(bytes) => jobs::load_projected(&name, &bytes, choice, &projection, progress),
                    Err(e) => Err(LoadError::Read { path: name, reason: e.to_string() }),
                })
            }
        });
    }

    /// Where probes opened from now on are projected (the host's device,
    /// or the CPU): set when the app starts or finds a new device.
    pub fn set_projection_path(&mut self, path: ProjectionPath) {
        self.jobs.projection = path;
    }

    /// The page has a module worker for the certified minimum and the SH
    /// error: they are asked of it from now on ([`Model::derived_worker_lost`] undoes it).
    pub fn use_derived_worker(&mut self) {
        self.jobs.derived_worker = true;
    }

    /// The page has a module worker for exact maps: they are asked of it
    /// from now on ([`Model::exact_worker_lost`] undoes it).
    pub fn use_exact_worker(&mut self) {
        self.jobs.exact_worker = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_file_is_an_error_naming_it_and_a_good_one_loads() {
        let noop = |_: f64| {};
        let message = jobs::load("broken.exr", b"garbage", &noop).expect_err("garbage must not load").to_string();
        assert!(message.contains("broken.exr"), "{message}");
        let message = jobs::load("empty.hdr", &[], &noop).expect_err("an empty file must not load").to_string();
        assert!(message.contains("empty.hdr") && message.contains("empty"), "{message}");
        let state = jobs::load(crate::assets::DEFAULT_PROBE_NAME, crate::assets::DEFAULT_PROBE, &noop)
            .expect("the default probe loads");
        assert_eq!(state.radiance.len(), crate::sh::coefficient_count(crate::scene::MAX_ORDER));
    }

    #[test]
    fn windows_follow_the_order() {
        let radiance = vec![[1.0; 3]; 9];
        assert_eq!(WindowKind::Hann.resolve(&radiance, 4, None), Window::Hann(5.0));
        assert_eq!(WindowKind::None.resolve(&radiance, 4, None), Window::None);
    }
}
