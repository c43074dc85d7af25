//! Which probe the model shows: a probe chosen, loaded, refused, opened
//! by name (bundled, a paper preset, generated) or remembered from before,
//! and a coefficient table pasted from another engine. Every new probe gets
//! a new `ProbeId`, so what was computed for the one before is dropped.

use super::{LoadError, Model, ProbeState, ProjectionPath, REMEMBERED_PROBES, SUN_PROBE_NAME};
use super::{state, sun_probe};
use crate::scene::Effects;

impl Model {
    /// Shows `state` from now on, as the student's latest choice: probes
    /// still loading from earlier choices are dropped when they finish.
    pub fn set_probe(&mut self, state: ProbeState) {
        self.jobs.supersede_probes();
        self.show(state);
    }

    /// Shows `state`: a new id, its warnings, an exposure that suits it. A
    /// coefficient table has no exact view, so the effects that read the
    /// brute force are turned off for it and the SH irradiance shown instead.
    pub(super) fn show(&mut self, state: ProbeState) {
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
        // The previous probe's map: no longer stepped on the page; one a
        // thread or the page's worker still computes finds no job (or the
        // old probe's id) when it arrives, and is dropped.
        self.jobs.drop_exact_maps();
        self.refresh();
    }

    /// A probe that did not load: say why; the shown one stays.
    pub(super) fn refused(&mut self, e: LoadError) {
        self.errors.push(format!("{e} (kept the previous probe)"));
    }

    /// Opens a bundled probe, paper preset or generated probe by name,
    /// unless it is shown or loading already.
    pub fn open_named_probe(&mut self, name: &str) {
        if self.state.probe.name == name || self.jobs.running(&super::JobKind::Load(name.to_string())) {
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
        if let Some(bytes) = crate::assets::bundled_probe(name) {
            self.jobs.load(name.to_string(), bytes.to_vec());
            return;
        }
        if name == SUN_PROBE_NAME {
            self.set_probe(ProbeState::projected(sun_probe(), &self.jobs.projection));
        } else if name == crate::assets::DEFAULT_PROBE_NAME {
            self.set_probe(ProbeState::projected(crate::assets::default_probe(), &self.jobs.projection));
        } else if !crate::platform::NATIVE && crate::assets::BUNDLED_PROBE_NAMES.contains(&name) {
            // The page fetches it from probes/ (see `take_probe_request`).
            self.probe_request = Some(name.to_string());
        } else {
            self.messages.push(format!("{name} is not a bundled probe: open the file again"));
        }
    }

    /// Keeps a named probe (bundled, preset or generated) for when it is asked for again.
    pub(super) fn remember_probe(&mut self, state: &ProbeState) {
        let name = state.probe.name.as_str();
        let named = crate::assets::BUNDLED_PROBE_NAMES.contains(&name)
            || name == SUN_PROBE_NAME
            || crate::assets::PAPER_PRESETS.iter().any(|(n, _)| *n == name);
        if !crate::platform::NATIVE || !named {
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

    /// Whether a bundled probe is asked for and the page has not taken it yet.
    pub fn probe_requested(&self) -> bool {
        self.probe_request.is_some()
    }

    /// Decodes and projects the file `name` (its bytes read by the UI or
    /// handed over by the page) on a worker, with the layout chosen; it is
    /// shown when it arrives, as the student's latest choice.
    pub fn load_file(&mut self, name: String, bytes: Vec<u8>) {
        self.jobs.load(name, bytes);
    }

    /// The desktop's "Open probe…": `pick` (a blocking file dialog, so it
    /// runs on a thread) chooses a file, which is read and loaded like
    /// [`Model::load_file`]; nothing happens when it chooses none.
    pub fn load_chosen_file(&mut self, pick: impl FnOnce() -> Option<std::path::PathBuf> + Send + 'static) {
        self.jobs.choose(Box::new(pick));
    }

    /// Where probes opened from now on are projected (the host's device,
    /// or the CPU): set when the app starts or finds a new device.
    pub fn set_projection_path(&mut self, path: ProjectionPath) {
        self.jobs.projection = path;
    }
}
