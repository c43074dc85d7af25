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

use super::ProbeId;
use super::derived::{ErrorKey, MinimumKey};
use super::projection::ProjectionPath;
use super::state::{ExactResult, LoadError, ProbeState};
use crate::reference::{ErrorMetrics, IrradianceMap};
use crate::sh::{Coefficients, Window};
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
    started: super::measure::Timer,
}

impl SteppedExact {
    pub fn new(state: &ProbeState, probe: ProbeId) -> SteppedExact {
        let (w, h) = super::state::EXACT_GRID;
        let full = &state.probe;
        SteppedExact {
            job: crate::reference::ExactIrradianceJob::new(full, w, h),
            probe,
            texels: full.width() * full.height(),
            started: super::measure::Timer::start(),
        }
    }

    /// Runs rows for about `budget_seconds`; the result once every row is summed.
    pub fn step(&mut self, budget_seconds: f64) -> bool {
        let budget = super::measure::Timer::start();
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

/// The certified minimum of E_L or the SH error against the exact map,
/// with what it is computed for: natively a thread runs it, in the browser
/// the page's Web Worker ([`Jobs::derived_worker`]; web/worker.js runs
/// [`answer_derived`] on the [`DerivedRequest`] the page hands it), and
/// without a worker the page runs it inline after the frame.
#[derive(Clone, Debug)]
pub enum DerivedWork {
    MinIrradiance { key: MinimumKey, radiance: Coefficients, order: usize, window: Window },
    Error { key: ErrorKey, radiance: Coefficients, order: usize, window: Window, exact: IrradianceMap },
}

impl DerivedWork {
    pub fn kind(&self) -> JobKind {
        match self {
            DerivedWork::MinIrradiance { .. } => JobKind::MinIrradiance,
            DerivedWork::Error { .. } => JobKind::Error,
        }
    }

    /// Computes it here (a thread natively, the page without a worker).
    pub fn run(self) -> JobResult {
        match self {
            DerivedWork::MinIrradiance { key, radiance, order, window } => {
                JobResult::MinIrradiance(key, crate::sh::min_irradiance(&radiance, order, &window))
            }
            DerivedWork::Error { key, radiance, order, window, exact } => {
                JobResult::Error(key, Some(crate::reference::sh_error(&radiance, order, &window, &exact).1))
            }
        }
    }

    /// What crosses to the worker: plain numbers, no key.
    pub fn request(&self) -> DerivedRequest {
        let flat = |c: &Coefficients| c.iter().flatten().copied().collect::<Vec<f64>>();
        match self {
            DerivedWork::MinIrradiance { radiance, order, window, .. } => DerivedRequest {
                kind: DerivedKind::MinIrradiance,
                radiance: flat(radiance),
                order: *order,
                window: encode_window(window),
                exact_width: 0,
                exact_height: 0,
                exact: Vec::new(),
            },
            DerivedWork::Error { radiance, order, window, exact, .. } => DerivedRequest {
                kind: DerivedKind::Error,
                radiance: flat(radiance),
                order: *order,
                window: encode_window(window),
                exact_width: exact.width,
                exact_height: exact.height,
                exact: exact.values.iter().flatten().copied().collect(),
            },
        }
    }

    /// The worker's numbers ([`answer_derived`]) as the job's result; the
    /// error names what does not fit.
    pub fn result(self, values: &[f64]) -> Result<JobResult, String> {
        match self {
            DerivedWork::MinIrradiance { key, .. } => match values {
                &[r, g, b] => Ok(JobResult::MinIrradiance(key, [r, g, b])),
                _ => Err(format!("the worker's certified minimum has {} values, not 3", values.len())),
            },
            DerivedWork::Error { key, .. } => {
                if values.len() != ERROR_VALUES {
                    return Err(format!("the worker's SH error has {} values, not {ERROR_VALUES}", values.len()));
                }
                let four = |at: usize| [values[at], values[at + 1], values[at + 2], values[at + 3]];
                let metrics = ErrorMetrics { nrms: four(0), max_rel: four(4), min_irradiance: four(8) };
                Ok(JobResult::Error(key, Some(metrics)))
            }
        }
    }
}

/// Which of the two the worker is asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DerivedKind {
    MinIrradiance,
    Error,
}

impl DerivedKind {
    /// The name web/app.js and web/worker.js pass around.
    pub fn name(self) -> &'static str {
        match self {
            DerivedKind::MinIrradiance => "min",
            DerivedKind::Error => "error",
        }
    }

    pub fn from_name(name: &str) -> Option<DerivedKind> {
        [DerivedKind::MinIrradiance, DerivedKind::Error].into_iter().find(|k| k.name() == name)
    }
}

/// A [`DerivedWork`] as plain arrays for the worker: RGB radiance
/// coefficients row by row, the order, the window ([`encode_window`]) and,
/// for the error, the exact map (RGB per normal, `exact_width` ×
/// `exact_height`).
#[derive(Clone, Debug, PartialEq)]
pub struct DerivedRequest {
    pub kind: DerivedKind,
    pub radiance: Vec<f64>,
    pub order: usize,
    pub window: Vec<f64>,
    pub exact_width: usize,
    pub exact_height: usize,
    pub exact: Vec<f64>,
}

/// Numbers in the worker's answer for the SH error: nrms, max_rel and
/// min_irradiance, four each (RGB and luminance), in that order.
pub const ERROR_VALUES: usize = 12;

/// The window as numbers: its kind (0 none, 1 Hann, 2 Lanczos, 3 sinc⁴,
/// 4 Gauss, 5 tabulated), then its cutoff or its table.
pub fn encode_window(window: &Window) -> Vec<f64> {
    match window {
        Window::None => vec![0.0],
        Window::Hann(w) => vec![1.0, *w],
        Window::Lanczos(w) => vec![2.0, *w],
        Window::Sinc4(w) => vec![3.0, *w],
        Window::Gauss(w) => vec![4.0, *w],
        Window::Tabulated(t) => std::iter::once(5.0).chain(t.iter().copied()).collect(),
    }
}

/// [`encode_window`] read back; None for numbers no window encodes to.
pub fn decode_window(numbers: &[f64]) -> Option<Window> {
    match numbers {
        [k] if *k == 0.0 => Some(Window::None),
        [k, w] if *k == 1.0 => Some(Window::Hann(*w)),
        [k, w] if *k == 2.0 => Some(Window::Lanczos(*w)),
        [k, w] if *k == 3.0 => Some(Window::Sinc4(*w)),
        [k, w] if *k == 4.0 => Some(Window::Gauss(*w)),
        [k, table @ ..] if *k == 5.0 => table.try_into().ok().map(Window::Tabulated),
        _ => None,
    }
}

/// The worker's half (web/worker.js through `compute_derived` in
/// src/web.rs): the certified minimum (3 values, RGB) or the SH error
/// ([`ERROR_VALUES`] values) of what the page handed over, by the same
/// functions the native job runs. The error says what does not fit.
pub fn answer_derived(request: &DerivedRequest) -> Result<Vec<f64>, String> {
    let window = decode_window(&request.window).ok_or_else(|| format!("no window encodes to {:?}", request.window))?;
    let count = crate::sh::coefficient_count(request.order);
    if !request.radiance.len().is_multiple_of(3) || request.radiance.len() / 3 < count {
        return Err(format!("{} radiance values for order {}", request.radiance.len(), request.order));
    }
    let radiance: Coefficients = request.radiance.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    match request.kind {
        DerivedKind::MinIrradiance => Ok(crate::sh::min_irradiance(&radiance, request.order, &window).to_vec()),
        DerivedKind::Error => {
            let (width, height) = (request.exact_width, request.exact_height);
            if width == 0 || height == 0 || request.exact.len() != 3 * width * height {
                return Err(format!("{} exact values for a {width}×{height} map", request.exact.len()));
            }
            let values = request.exact.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
            let exact = IrradianceMap { width, height, values };
            let m = crate::reference::sh_error(&radiance, request.order, &window, &exact).1;
            Ok([m.nrms, m.max_rel, m.min_irradiance].concat())
        }
    }
}

/// A [`DerivedWork`] handed to the page's worker: its number (the answer
/// carries it back) and whether the page has taken it yet.
#[derive(Debug)]
pub struct WorkerDerived {
    pub id: u64,
    pub work: DerivedWork,
    pub sent: bool,
}

impl Jobs {
    /// Starts the certified minimum or the SH error: on the page's worker
    /// when there is one (the page takes it with [`Jobs::take_derived_request`]),
    /// else as [`Jobs::spawn_after_frame`] (a thread natively, inline after
    /// the frame in the browser).
    ///
    /// In the browser a job waits for the next [`Jobs::poll`] either way:
    /// the page says it has a worker right after the app starts, so even
    /// the first frame's minimum goes there; [`Jobs::poll`] runs a job
    /// inline only while there is no worker.
    pub fn spawn_derived(&mut self, work: DerivedWork) {
        if !self.derived_worker && cfg!(not(target_arch = "wasm32")) {
            self.spawn(work.kind(), move |_| work.run());
            return;
        }
        self.derived_sent += 1;
        self.worker_derived.push(WorkerDerived { id: self.derived_sent, work, sent: false });
        (self.waker)();
    }

    /// Without a worker (the browser's fallback): the first waiting
    /// minimum or error, computed here.
    fn run_derived_inline(&mut self) -> Option<JobResult> {
        if self.derived_worker {
            return None;
        }
        let at = self.worker_derived.iter().position(|j| !j.sent)?;
        let result = self.worker_derived.remove(at).work.run();
        (self.waker)();
        Some(result)
    }

    /// The next job for the worker, taken once: its number and its numbers.
    pub fn take_derived_request(&mut self) -> Option<(u64, DerivedRequest)> {
        if !self.derived_worker {
            return None;
        }
        let job = self.worker_derived.iter_mut().find(|j| !j.sent)?;
        job.sent = true;
        Some((job.id, job.work.request()))
    }

    /// The worker's answer to job `id` as its result; None for a job not
    /// asked (or already answered). A malformed answer is an error.
    pub fn take_derived_answer(&mut self, id: u64, values: &[f64]) -> Option<Result<JobResult, String>> {
        let at = self.worker_derived.iter().position(|j| j.id == id)?;
        Some(self.worker_derived.remove(at).work.result(values))
    }

    /// The worker is gone (or failed a job): what it was asked runs here.
    pub fn derived_worker_lost(&mut self) {
        self.derived_worker = false;
        if cfg!(target_arch = "wasm32") {
            // Run inline by [`Jobs::poll`], one per frame.
            self.worker_derived.iter_mut().for_each(|j| j.sent = false);
        } else {
            for job in std::mem::take(&mut self.worker_derived) {
                let work = job.work;
                self.spawn(work.kind(), move |_| work.run());
            }
        }
    }
}

impl Jobs {
    /// Every minimum and error waiting for the worker or asked of it and
    /// not answered, computed here instead (inline in the browser, on
    /// threads natively), for a blocking wait ([`super::Model::settle`]),
    /// which cannot receive the worker's answers; the worker stays in use
    /// for later jobs. A late answer then finds no job and is dropped.
    pub fn take_back_derived(&mut self) {
        for job in std::mem::take(&mut self.worker_derived) {
            let work = job.work;
            self.spawn(work.kind(), move |_| work.run());
        }
    }
}

impl super::Model {
    /// The next certified minimum or SH error for the page's worker
    /// (web/app.js polls this), or None.
    pub fn take_derived_request(&mut self) -> Option<(u64, DerivedRequest)> {
        self.jobs.take_derived_request()
    }

    /// The worker's answer to job `id`: taken when it is for what the
    /// status line shows now, dropped when the order, window or probe
    /// changed meanwhile (the job for the new state is asked next). Says
    /// whether it was taken. A malformed answer is a message, and the
    /// page computes from then on.
    pub fn take_worker_derived(&mut self, id: u64, values: &[f64]) -> bool {
        let taken = match self.jobs.take_derived_answer(id, values) {
            None => false,
            Some(Err(e)) => {
                self.errors.push(e);
                self.jobs.derived_worker_lost();
                false
            }
            Some(Ok(JobResult::MinIrradiance(key, value))) if self.derived.min_irradiance.wants(&key) => {
                self.derived.min_irradiance.finish(key, value);
                true
            }
            Some(Ok(JobResult::Error(key, value))) if self.derived.error.wants(&key) => {
                self.derived.error.finish(key, value);
                true
            }
            Some(Ok(_)) => false,
        };
        self.refresh();
        (self.jobs.waker())();
        taken
    }

    /// The worker failed a job or is gone: the page computes them (the
    /// pending ones too) from now on.
    pub fn derived_worker_lost(&mut self) {
        self.jobs.derived_worker_lost();
        (self.jobs.waker())();
    }
}
