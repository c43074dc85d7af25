//! The app's state without a screen: the scene, the loaded probe with an
//! id, the window as resolved for it, what is derived from them, the
//! background jobs and the messages for the user. No egui, no wgpu: the
//! UI draws a [`Model`] and the renderer uploads from it, so everything a
//! student sees is computed here, where a test can run it.
//!
//! A probe gets a new [`ProbeId`] whenever it is replaced. Every memoised
//! value ([`derived`]) and every background result carries the id it was
//! made for: a brute force that finishes for a probe replaced meanwhile is
//! dropped, and at most one runs per probe.

pub mod derived;
pub mod jobs;
pub mod measure;
pub mod state;

pub use derived::{Derived, Memo};
pub use jobs::{JobKind, JobResult, Jobs, Waker};
pub use measure::{ResultRow, Timer};
pub use state::{LoadError, ProbeState, SUN_PROBE_NAME, auto_exposure, picture_exposure, sun_probe};

use crate::reference::ErrorMetrics;
use crate::scene::{Effects, Scene};
use crate::sh::{Window, WindowKind};

/// Which probe a value was made from: a new one for every probe loaded.
pub type ProbeId = u64;

/// What the scene and the lesson figure need computed this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Needs {
    /// The brute-force irradiance map (exact and error views, figures that
    /// compare with it).
    pub exact: bool,
}

/// The state a frame draws.
pub struct Model {
    pub scene: Scene,
    /// The window shape chosen (the cutoff follows the order).
    pub window_choice: WindowKind,
    /// Turn the probe about the up axis (a lesson can ask for it).
    pub spin: bool,
    state: ProbeState,
    probe_id: ProbeId,
    pub derived: Derived,
    pub jobs: Jobs,
    /// Warnings for the user (bad pixels replaced, ignored values), oldest first.
    pub messages: Vec<String>,
    /// Errors for the user (a file that could not be read or decoded), oldest first.
    pub errors: Vec<String>,
    /// The error row of every probe whose brute force has run, by name.
    pub results: Vec<ResultRow>,
    /// A bundled probe the page should fetch (the browser embeds only the default).
    probe_request: Option<String>,
    /// Milliseconds of the last frame and of its render pass.
    pub frame_ms: f32,
    pub render_ms: f32,
    /// The effects that read the brute-force map (the renderer's
    /// `Bindings` decide which): off for a coefficient-only preset.
    exact_effects: Effects,
}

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
    /// `exact_effects` read the brute force (none exists for a coefficient table).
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
        };
        model.refresh();
        model
    }

    /// The probe shown and what has been computed from it.
    pub fn probe(&self) -> &ProbeState {
        &self.state
    }

    /// The id of the probe shown.
    pub fn probe_id(&self) -> ProbeId {
        self.probe_id
    }

    /// Shows `state` from now on: a new id, its warnings, an exposure that
    /// suits it. A coefficient table has no exact view, so the effects that
    /// read the brute force are turned off for it.
    pub fn set_probe(&mut self, state: ProbeState) {
        self.messages.extend(state.probe.report.warnings(&state.probe.name));
        self.scene.exposure = state::picture_exposure(self.scene.effects, &state);
        if state.coefficients_only {
            self.scene.effects.set(self.exact_effects, false);
        }
        self.state = state;
        self.probe_id += 1;
        self.jobs.stepping = None;
        self.refresh();
    }

    /// A probe loaded elsewhere, or why it failed (the previous one stays).
    pub fn open(&mut self, state: Result<ProbeState, LoadError>) {
        match state {
            Ok(s) => self.set_probe(s),
            Err(e) => self.errors.push(format!("{e} (kept the previous probe)")),
        }
    }

    /// Takes the results of finished jobs: a probe replaces the shown one,
    /// a brute force is kept only for the probe it was computed for.
    pub fn poll_jobs(&mut self) {
        for result in self.jobs.poll() {
            match result {
                JobResult::Probe(state) => self.open(state),
                JobResult::Cancelled => {}
                JobResult::Exact(result, id) if id == self.probe_id => self.take_exact(result),
                // A map for a probe replaced meanwhile is dropped.
                JobResult::Exact(..) => {}
            }
        }
    }

    fn take_exact(&mut self, result: state::ExactResult) {
        self.state.set_exact(result);
        if let Some(row) = ResultRow::of(&self.state) {
            measure::remember(&mut self.results, row);
        }
        self.refresh();
    }

    /// Starts the brute force when `needs` asks for it and it is not there:
    /// on a worker thread natively (one per probe), a few rows per frame in
    /// the browser ([`Model::step`]).
    pub fn ensure(&mut self, needs: Needs) {
        if !needs.exact || self.state.exact.is_some() || self.state.coefficients_only {
            return;
        }
        let id = self.probe_id;
        if cfg!(target_arch = "wasm32") {
            if self.jobs.stepping.as_ref().is_none_or(|s| s.probe != id) {
                self.jobs.stepping = Some(jobs::SteppedExact::new(&self.state, id));
                (self.jobs.waker())();
            }
        } else if !self.jobs.running(&JobKind::Exact(id)) {
            let small = self.state.small.clone();
            self.jobs.spawn(JobKind::Exact(id), move |progress| {
                JobResult::Exact(state::compute_exact(&small, progress), id)
            });
        }
    }

    /// Advances the browser's brute force by about `budget_seconds` of rows.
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

    /// Resolves the window and the numbers the status line shows, each
    /// only when what it depends on changed.
    pub fn refresh(&mut self) {
        let (order, choice, id) = (self.scene.order, self.window_choice, self.probe_id);
        let radiance = &self.state.radiance;
        let window = *self.derived.window.get((order, choice, id), || choice.resolve(radiance, order, None));
        self.scene.window = window;
        let state = &self.state;
        self.derived.error.get((id, order, window, state.exact.is_some()), || state.error(order, &window));
        self.derived
            .min_irradiance
            .get((id, order, window), || crate::sh::min_irradiance(&state.radiance, order, &window));
    }

    /// The window as used for the shown order (resolved by [`Model::refresh`]).
    pub fn window(&self) -> Window {
        self.scene.window
    }

    /// Error of the shown order against the brute force, once it is known.
    pub fn error(&self) -> Option<&ErrorMetrics> {
        self.derived.error.last().and_then(Option::as_ref)
    }

    /// The lowest SH irradiance over the sphere at the shown order (all channels).
    pub fn min_irradiance(&self) -> f64 {
        self.derived.min_irradiance.last().map_or(0.0, |m| m.iter().fold(f64::INFINITY, |a, &b| a.min(b)))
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
            self.set_probe(ProbeState::new(sun_probe()));
        } else if name == crate::assets::DEFAULT_PROBE_NAME {
            self.set_probe(ProbeState::new(crate::assets::default_probe()));
        } else if cfg!(target_arch = "wasm32") && crate::assets::BUNDLED_PROBE_NAMES.contains(&name) {
            // The page fetches it from probes/ (see `take_probe_request`).
            self.probe_request = Some(name.to_string());
        } else {
            self.messages.push(format!("{name} is not a bundled probe: open the file again"));
        }
    }

    /// The bundled probe the page should fetch, taken once.
    pub fn take_probe_request(&mut self) -> Option<String> {
        self.probe_request.take()
    }

    /// The effects a coefficient-only preset cannot show.
    pub fn exact_effects(&self) -> Effects {
        self.exact_effects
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

    /// The model is the app without a screen: no file under src/model/
    /// may name egui, eframe or wgpu (in code or in a `use`).
    #[test]
    fn the_model_imports_no_ui_and_no_gpu() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/model");
        let mut files = 0;
        for entry in std::fs::read_dir(&dir).expect("src/model").flatten() {
            let text = std::fs::read_to_string(entry.path()).expect("readable source");
            files += 1;
            // Code up to the tests (which name what they look for).
            for (n, line) in text.lines().take_while(|l| !l.starts_with("#[cfg(test)]")).enumerate() {
                let code = line.split("//").next().unwrap_or("");
                for crate_name in ["egui::", "eframe::", "wgpu::", "crate::render", "crate::ui"] {
                    let named = code.match_indices(crate_name).any(|(i, _)| {
                        let before = code[..i].chars().next_back();
                        !before.is_some_and(|c| c.is_alphanumeric() || c == '_')
                    });
                    assert!(!named, "{}:{}: names {crate_name}: {line}", entry.path().display(), n + 1);
                }
            }
        }
        assert!(files >= 4, "found {files} files in {}", dir.display());
    }
}
