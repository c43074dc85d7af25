//! Background work with a typed kind: loading a probe, choosing a file,
//! the exact irradiance map, and measurements split into steps.
//!
//! Natively each job runs on its own thread and reports progress through
//! an atomic; the UI keeps drawing meanwhile and polls for the result. The
//! browser has no threads here: a job runs inline, the exact map runs a
//! few rows per frame ([`SteppedExact`]), and a [`Stepped`] measurement
//! runs one step per frame. Where the page has a module Web Worker, the
//! exact map runs there instead ([`WorkerExact`]: web/worker.js calls the
//! same [`super::state::compute_exact`] as the native job) and the page
//! hands the result back; the stepped map is the fallback. The status
//! line's certified minimum of E_L and SH error go to that worker too
//! ([`DerivedWork`]: the page takes a [`DerivedRequest`] of plain numbers,
//! the worker runs [`answer_derived`], the same functions as the native
//! job, and an answer for a state changed meanwhile is dropped); without
//! a worker they run inline after the frame. A [`Waker`] (the UI's repaint request) is
//! called when there is something new to show; this module knows no UI.

mod derived;

pub use derived::{
    DerivedKind, DerivedRequest, DerivedWork, ERROR_VALUES, WorkerDerived, answer_derived, decode_window, encode_window,
};

use super::ProbeId;
use super::derived::{ErrorKey, MinimumKey};
use super::projection::ProjectionPath;
use super::state::{ExactResult, LoadError, ProbeState};
use crate::reference::ErrorMetrics;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::sync::{Arc, Mutex};

/// Asks the UI for a new frame (egui's `request_repaint`, or nothing in tests).
pub type Waker = Arc<dyn Fn() + Send + Sync>;

/// A progress callback from 0 to 1.
pub type Progress<'a> = &'a (dyn Fn(f64) + Sync);

/// What a job is doing, for its progress bar and for deduplication.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum JobKind {
    /// Decoding and projecting the named file.
    Load(String),
    /// The desktop's file dialog is open (it blocks, so it runs on the worker).
    Choose,
    /// The exact irradiance map (tile hierarchy) for one probe.
    Exact(ProbeId),
    /// The certified minimum of the SH irradiance (the status line's min E_L).
    MinIrradiance,
    /// The SH irradiance's error against the exact map (nrms, max).
    Error,
}

impl JobKind {
    /// The progress bar's text.
    pub fn label(&self) -> String {
        match self {
            JobKind::Load(name) => format!("loading {name}"),
            JobKind::Choose => "choosing a probe".to_string(),
            JobKind::Exact(_) => "exact irradiance (tile hierarchy)".to_string(),
            JobKind::MinIrradiance => "certified minimum of E_L".to_string(),
            JobKind::Error => "SH error against the exact map".to_string(),
        }
    }
}

/// What a finished job hands back.
#[derive(Debug)]
pub enum JobResult {
    Probe(Result<ProbeState, LoadError>),
    /// The file dialog was closed without a choice.
    Cancelled,
    /// The exact irradiance map, and the probe it belongs to.
    Exact(ExactResult, ProbeId),
    /// The certified minimum of E_L per channel, and what it was computed for.
    MinIrradiance(MinimumKey, [f64; 3]),
    /// The SH error against the exact map, and what it was computed for.
    Error(ErrorKey, Option<ErrorMetrics>),
}

/// One running job.
#[derive(Debug)]
pub struct Job {
    pub kind: JobKind,
    /// When it was started, in [`Jobs`]'s order (the latest probe asked for wins).
    started: u64,
    progress: Arc<AtomicU32>,
    result: Receiver<JobResult>,
}

impl Job {
    /// How far it is, 0 to 1.
    pub fn fraction(&self) -> f32 {
        self.progress.load(Ordering::Relaxed) as f32 / 1000.0
    }
}

/// Decodes bytes into a probe and projects it: the loading job's work.
pub fn load(name: &str, bytes: &[u8], progress: Progress) -> Result<ProbeState, LoadError> {
    load_as(name, bytes, crate::probe::LayoutChoice::Auto, progress)
}

/// [`load`] read as the layout chosen.
pub fn load_as(
    name: &str,
    bytes: &[u8],
    choice: crate::probe::LayoutChoice,
    progress: Progress,
) -> Result<ProbeState, LoadError> {
    load_projected(name, bytes, choice, &ProjectionPath::default(), progress)
}

/// [`load_as`] projected on `path` (the app's GPU when it has one: what
/// the Load job runs), recording what ran with the probe.
pub fn load_projected(
    name: &str,
    bytes: &[u8],
    choice: crate::probe::LayoutChoice,
    path: &ProjectionPath,
    progress: Progress,
) -> Result<ProbeState, LoadError> {
    let probe = super::state::decode_as(name, bytes, choice)?;
    progress(0.5);
    Ok(ProbeState::projected(probe, path))
}

/// The exact map one frame at a time (the browser's way), for one probe:
/// the hierarchy over the full probe is built when it starts (one long
/// frame), then rows are summed a few per frame.
#[derive(Debug)]
pub struct SteppedExact {
    job: crate::reference::ExactIrradianceJob,
    pub probe: ProbeId,
    texels: usize,
    started: crate::platform::Timer,
}

impl SteppedExact {
    pub fn new(state: &ProbeState, probe: ProbeId) -> SteppedExact {
        let (w, h) = super::state::EXACT_GRID;
        let full = &state.probe;
        SteppedExact {
            job: crate::reference::ExactIrradianceJob::new(full, w, h),
            probe,
            texels: full.width() * full.height(),
            started: crate::platform::Timer::start(),
        }
    }

    /// Runs rows for about `budget_seconds`; the result once every row is summed.
    pub fn step(&mut self, budget_seconds: f64) -> bool {
        let budget = crate::platform::Timer::start();
        while !self.job.done() && budget.seconds() < budget_seconds {
            self.job.step(1);
        }
        self.job.done()
    }

    pub fn progress(&self) -> f64 {
        self.job.progress()
    }

    pub fn finish(self) -> ExactResult {
        let seconds = self.started.seconds();
        ExactResult { map: self.job.finish(), seconds, texels: self.texels }
    }
}

/// The browser's exact map while the page's Web Worker computes it: the
/// probe it is for, how far it is (the worker's progress messages), and
/// whether the page has taken the request yet ([`super::Model::take_exact_request`]).
#[derive(Clone, Debug, PartialEq)]
pub struct WorkerExact {
    pub probe: ProbeId,
    pub fraction: f32,
    pub sent: bool,
}

/// The jobs of the app, and how to wake its UI.
///
/// Probes asked for in a row (ten files dropped one after another, a preset
/// clicked while a file still decodes) finish in any order; the one asked
/// for last wins: a probe from a job started before the probe shown now is
/// dropped, so the picture never goes back to an older choice. A failed
/// older load still says why.
pub struct Jobs {
    running: Vec<Job>,
    waker: Waker,
    /// The browser's exact map, a few rows per frame (without a worker).
    pub stepping: Option<SteppedExact>,
    /// The page has a Web Worker that computes exact maps (web/app.js says
    /// so through `WebHandle::set_exact_worker`); off natively.
    pub exact_worker: bool,
    /// The exact map the worker is asked for or computing.
    pub worker_exact: Option<WorkerExact>,
    /// The page's Web Worker computes the certified minimum and the SH
    /// error (web/app.js says so through `WebHandle::set_derived_worker`); off natively.
    pub derived_worker: bool,
    /// The minima and errors asked of the worker and not answered yet.
    pub worker_derived: Vec<WorkerDerived>,
    /// Jobs handed to the worker so far (each gets the next number).
    derived_sent: u64,
    /// Jobs started so far (each gets the next number).
    started: u64,
    /// Probes from jobs started at or before this one are stale.
    superseded: u64,
    /// The layout probe files are read as (the probe panel's menu).
    pub layout: crate::probe::LayoutChoice,
    /// What projects loaded probes (the host sets the app's GPU here; the
    /// CPU by default).
    pub projection: ProjectionPath,
    /// The browser's jobs queued for the next [`Jobs::poll`] ([`Jobs::spawn_after_frame`]).
    #[cfg(target_arch = "wasm32")]
    queued: std::collections::VecDeque<Box<dyn FnOnce()>>,
}

impl std::fmt::Debug for Jobs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Jobs").field("running", &self.running).finish_non_exhaustive()
    }
}

impl Jobs {
    pub fn new(waker: Waker) -> Jobs {
        Jobs {
            running: Vec::new(),
            waker,
            stepping: None,
            exact_worker: false,
            worker_exact: None,
            derived_worker: false,
            worker_derived: Vec::new(),
            derived_sent: 0,
            started: 0,
            superseded: 0,
            layout: crate::probe::LayoutChoice::Auto,
            projection: ProjectionPath::default(),
            #[cfg(target_arch = "wasm32")]
            queued: std::collections::VecDeque::new(),
        }
    }

    /// The UI's repaint request, for measurements that run on their own.
    pub fn waker(&self) -> Waker {
        self.waker.clone()
    }

    /// Runs `work` off the UI thread natively (inline on wasm) and wakes
    /// the UI when it is done.
    pub fn spawn(&mut self, kind: JobKind, work: impl FnOnce(Progress) -> JobResult + Send + 'static) {
        let (sender, result) = channel();
        let progress = Arc::new(AtomicU32::new(0));
        let p = progress.clone();
        let waker = self.waker.clone();
        let run = move || {
            let report = |f: f64| p.store((f.clamp(0.0, 1.0) * 1000.0) as u32, Ordering::Relaxed);
            let _ = sender.send(work(&report));
            waker();
        };
        #[cfg(not(target_arch = "wasm32"))]
        std::thread::spawn(run);
        #[cfg(target_arch = "wasm32")]
        run();
        self.started += 1;
        self.running.push(Job { kind, started: self.started, progress, result });
    }

    /// Runs `work` off the UI thread natively, like [`Jobs::spawn`]; the
    /// browser (no threads here) runs it inline at the next [`Jobs::poll`],
    /// one per poll, so the frame that asked for it is drawn first and can
    /// say "computing…" before the page stalls on it.
    pub fn spawn_after_frame(&mut self, kind: JobKind, work: impl FnOnce(Progress) -> JobResult + Send + 'static) {
        #[cfg(not(target_arch = "wasm32"))]
        self.spawn(kind, work);
        #[cfg(target_arch = "wasm32")]
        {
            let (sender, result) = channel();
            let progress = Arc::new(AtomicU32::new(0));
            let p = progress.clone();
            let waker = self.waker.clone();
            self.queued.push_back(Box::new(move || {
                let report = |f: f64| p.store((f.clamp(0.0, 1.0) * 1000.0) as u32, Ordering::Relaxed);
                let _ = sender.send(work(&report));
                waker();
            }));
            (self.waker)();
            self.started += 1;
            self.running.push(Job { kind, started: self.started, progress, result });
        }
    }

    /// A probe was shown that no job made (a preset, the generated sun, a
    /// probe handed over by the browser's worker): probes from the jobs
    /// running now are older than it.
    pub fn supersede_probes(&mut self) {
        self.superseded = self.started;
    }

    /// Loads a probe from file bytes in the background.
    pub fn load(&mut self, name: String, bytes: Vec<u8>) {
        let (choice, path) = (self.layout, self.projection.clone());
        self.spawn(JobKind::Load(name.clone()), move |progress| {
            JobResult::Probe(load_projected(&name, &bytes, choice, &path, progress))
        });
    }

    /// The results of the jobs that finished since the last call, in the
    /// order they were started, without the probes that a newer one has
    /// replaced already.
    pub fn poll(&mut self) -> Vec<JobResult> {
        #[cfg(target_arch = "wasm32")]
        if let Some(run) = self.queued.pop_front() {
            run();
        }
        let mut finished = Vec::new();
        self.running.retain(|job| match job.result.try_recv() {
            Ok(result) => {
                finished.push((job.started, result));
                false
            }
            Err(std::sync::mpsc::TryRecvError::Empty) => true,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => false,
        });
        finished.sort_by_key(|(started, _)| *started);
        let mut fresh = Vec::with_capacity(finished.len() + 1);
        fresh.extend(self.run_derived_inline());
        for (started, result) in finished {
            match result {
                JobResult::Probe(Ok(_)) if started <= self.superseded => {}
                JobResult::Probe(Ok(state)) => {
                    self.superseded = started;
                    fresh.push(JobResult::Probe(Ok(state)));
                }
                other => fresh.push(other),
            }
        }
        fresh
    }

    /// Whether a job of this kind is running (on the page's worker too).
    pub fn running(&self, kind: &JobKind) -> bool {
        self.running.iter().any(|j| j.kind == *kind) || self.worker_derived.iter().any(|j| j.work.kind() == *kind)
    }

    /// How far the job of this kind is (0 to 1), the browser's stepped
    /// and worker exact maps included; None when none is running.
    pub fn fraction(&self, kind: &JobKind) -> Option<f32> {
        let stepped = self.stepping.as_ref().filter(|s| JobKind::Exact(s.probe) == *kind);
        let worker = self.worker_exact.as_ref().filter(|w| JobKind::Exact(w.probe) == *kind);
        stepped
            .map(|s| s.progress() as f32)
            .or_else(|| worker.map(|w| w.fraction))
            .or_else(|| self.running.iter().find(|j| j.kind == *kind).map(Job::fraction))
    }

    /// Whether any job is running or stepping: timings taken now would
    /// measure the contention, so measurements wait.
    pub fn busy(&self) -> bool {
        !self.running.is_empty()
            || self.stepping.is_some()
            || self.worker_exact.is_some()
            || !self.worker_derived.is_empty()
    }

    /// Every running job's label and progress, for the progress bars.
    pub fn progress(&self) -> Vec<(String, f32)> {
        let mut bars: Vec<(String, f32)> = self.running.iter().map(|j| (j.kind.label(), j.fraction())).collect();
        if let Some(s) = &self.stepping {
            bars.push((JobKind::Exact(s.probe).label(), s.progress() as f32));
        }
        if let Some(w) = &self.worker_exact {
            bars.push((JobKind::Exact(w.probe).label(), w.fraction));
        }
        bars.extend(self.worker_derived.iter().map(|j| (j.work.kind().label(), 0.0)));
        bars
    }
}

/// One step of a [`Stepped`] measurement.
pub type Step<R> = Box<dyn FnOnce() -> R + Send>;

/// Work split into steps: natively all run in order on a worker thread; in
/// the browser (no threads) one step runs per [`Stepped::poll`].
pub struct Stepped<R> {
    results: Arc<Mutex<Vec<R>>>,
    total: usize,
    #[cfg(target_arch = "wasm32")]
    steps: std::collections::VecDeque<Step<R>>,
    #[cfg(target_arch = "wasm32")]
    waker: Waker,
}

impl<R> std::fmt::Debug for Stepped<R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Stepped").field("total", &self.total).finish_non_exhaustive()
    }
}

impl<R: Clone + Send + 'static> Stepped<R> {
    pub fn start(waker: Waker, steps: Vec<Step<R>>) -> Self {
        let results = Arc::new(Mutex::new(Vec::new()));
        let total = steps.len();
        #[cfg(not(target_arch = "wasm32"))]
        {
            let out = results.clone();
            std::thread::spawn(move || {
                for step in steps {
                    let r = step();
                    out.lock().unwrap_or_else(|e| e.into_inner()).push(r);
                    waker();
                }
            });
            Stepped { results, total }
        }
        #[cfg(target_arch = "wasm32")]
        {
            waker();
            Stepped { results, total, steps: steps.into(), waker }
        }
    }

    /// In the browser, runs the next step; natively the thread does.
    pub fn poll(&mut self) {
        #[cfg(target_arch = "wasm32")]
        if let Some(step) = self.steps.pop_front() {
            let r = step();
            self.results.lock().unwrap_or_else(|e| e.into_inner()).push(r);
            (self.waker)();
        }
    }

    pub fn results(&self) -> Vec<R> {
        self.results.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    pub fn fraction(&self) -> f32 {
        self.results().len() as f32 / self.total.max(1) as f32
    }

    pub fn done(&self) -> bool {
        self.results().len() >= self.total
    }
}
