//! The certified minimum of E_L and the SH error as work for the page's
//! Web Worker ([`DerivedWork`], [`DerivedRequest`], [`answer_derived`]):
//! natively a thread runs it, in the browser the worker, and without a
//! worker the page after the frame.

use super::super::derived::{ErrorKey, MinimumKey};
use super::{JobKind, JobResult, Jobs};
use crate::reference::{ErrorMetrics, IrradianceMap};
use crate::sh::{Coefficients, Window};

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
/// src/app/web/mod.rs): the certified minimum (3 values, RGB) or the SH error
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
    pub(super) fn run_derived_inline(&mut self) -> Option<JobResult> {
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
    /// threads natively), for a blocking wait ([`crate::model::Model::settle`]),
    /// which cannot receive the worker's answers; the worker stays in use
    /// for later jobs. A late answer then finds no job and is dropped.
    pub fn take_back_derived(&mut self) {
        for job in std::mem::take(&mut self.worker_derived) {
            let work = job.work;
            self.spawn(work.kind(), move |_| work.run());
        }
    }
}

impl crate::model::Model {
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
