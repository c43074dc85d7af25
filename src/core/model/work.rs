//! The model's background work, frame by frame: taking the results of
//! finished jobs, starting what the frame needs (the exact map on a thread
//! natively; in the browser asked of the page's Web Worker, or stepped a
//! few rows per frame without one), and the one way to wait on all of it
//! ([`Model::settle`]).

use super::{JobKind, JobResult, Model, Needs, ProbeId, ResultRow, jobs, measure, state};
use crate::platform::Timer;

/// Seconds of the browser's stepped exact map per [`Model::settle`] round.
const SETTLE_STEP_SECONDS: f64 = 1.0;

impl Model {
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

    pub(super) fn take_exact(&mut self, result: state::ExactResult) {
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

    /// Whether a job is running: timings taken now would measure it.
    pub fn busy(&self) -> bool {
        self.jobs.busy()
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
