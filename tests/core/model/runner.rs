//! The one way work leaves the frame (`model::jobs`), for each runner: a
//! thread per job (native), the page's Web Worker (played here by calling
//! `jobs::serve`, the worker's whole part, on the bytes the model hands
//! out, as web/worker.js does), and the page itself after the frame (the
//! browser without a worker). Each must give the native functions' values;
//! an answer for what is no longer shown is dropped; a worker lost mid-job
//! gives its jobs back; bytes that do not read are messages, not panics.

use shlab_core::model::jobs::{Answer, Request, Runner, Work, serve};
use shlab_core::model::state::compute_exact;
use shlab_core::model::{Model, Needs, ProbeState, Setting, sun_probe};
use shlab_core::scene::{Bindings, Effects, Scene};
use shlab_core::sh::{TABULATED_BANDS, Window, WindowKind};
use std::sync::Arc;

/// Seconds a job may take (a thread, or the page's steps, on a loaded machine).
const JOB_TIMEOUT_SECONDS: f64 = 60.0;
/// The certified minimum is within 1e-9 of max E of the true minimum
/// (`sh::CERTIFIED_TOLERANCE`); for a constant E = π that is ~3e-9.
const CONSTANT_MINIMUM_TOLERANCE: f64 = 1e-8;
/// The page's stepped map sums ring by ring, the thread's the whole grid at
/// once: the same arcs in another order (8.8e-15 apart on the bench's probe).
const STEPPED_TOLERANCE: f64 = 1e-12;
/// The order the tests ask at (the model starts at order 2).
const ORDER: usize = 3;
/// The error view: it needs the exact map.
const EXACT: Needs = Needs { exact: true };
/// The job labels (`JobKind::label`).
const EXACT_LABEL: &str = "exact irradiance (tile hierarchy)";
const MINIMUM_LABEL: &str = "certified minimum of E_L";
const ERROR_LABEL: &str = "SH error against the exact map";

/// A model that has settled at order 2 on the generated sun, then whose
/// page offers a worker: what it asks from now on goes there.
fn model_with_worker(effects: Effects) -> Model {
    let scene = Scene { effects, order: 2, ..Default::default() };
    let mut model =
        Model::new(ProbeState::new(sun_probe()), scene, WindowKind::None, Arc::new(|| {}), Bindings::exact_effects());
    // Only what the start asked (not `advance`: it would also start the
    // exact map an error view needs, on a thread).
    let timer = shlab_core::platform::Timer::start();
    while model.busy() {
        assert!(timer.seconds() < JOB_TIMEOUT_SECONDS, "the start's jobs did not finish");
        std::thread::sleep(std::time::Duration::from_millis(5));
        model.poll_jobs(0.0);
    }
    model.use_worker();
    assert_eq!(model.jobs().runner(), Runner::Worker);
    model
}

/// Polls until `done`, failing after [`JOB_TIMEOUT_SECONDS`].
fn wait_until(model: &mut Model, done: impl Fn(&Model) -> bool) {
    let timer = shlab_core::platform::Timer::start();
    while !done(model) {
        assert!(timer.seconds() < JOB_TIMEOUT_SECONDS, "the jobs did not finish: {:?}", model.jobs());
        std::thread::sleep(std::time::Duration::from_millis(5));
        model.advance(Needs::default(), 0.05);
    }
}

/// The requests the model hands the page now, all of them.
fn requests(model: &mut Model) -> Vec<Request> {
    std::iter::from_fn(|| model.take_request()).collect()
}

/// The request labelled `label` among those handed out now.
fn take(model: &mut Model, label: &str) -> Request {
    let all = requests(model);
    let labels: Vec<_> = all.iter().map(|r| r.label.clone()).collect();
    all.into_iter().find(|r| r.label == label).unwrap_or_else(|| panic!("no {label:?} asked (saw {labels:?})"))
}

/// What web/worker.js does with a request: the worker's whole part.
fn worker(request: &Request) -> Vec<u8> {
    serve(&request.bytes, &|_| {})
}

#[test]
fn the_exact_map_is_asked_of_the_worker_once_and_its_answer_is_the_native_map() {
    let mut model = model_with_worker(Effects::SH_IRRADIANCE | Effects::ERROR_VIEW);
    model.ensure(EXACT);
    model.ensure(EXACT);
    let request = take(&mut model, EXACT_LABEL);
    model.ensure(EXACT);
    assert!(requests(&mut model).iter().all(|r| r.label != EXACT_LABEL), "asked once per probe");
    assert_eq!(model.exact_progress(), Some(0.0), "the overlay shows 0% until the worker reports");
    model.job_progress(request.id, 0.4);
    assert_eq!(model.exact_progress(), Some(0.4), "the worker's progress reaches the overlay");
    assert!(model.busy(), "measurements wait for the worker's map");
    let native = compute_exact(&model.probe().probe, &|_| {}).map;
    assert!(model.answer(request.id, &worker(&request)), "the map for the shown probe is taken");
    assert_eq!(model.probe().exact.as_ref().map(|m| &m.values), Some(&native.values), "the native map, bit for bit");
    assert_eq!(model.exact_progress(), None, "no overlay once the map is there");
    assert!(!model.answer(request.id, &worker(&request)), "a second answer to the same job finds no job");
}

#[test]
fn the_minimum_and_the_error_from_the_worker_are_the_native_values() {
    let mut model = model_with_worker(Effects::SH_IRRADIANCE | Effects::ERROR_VIEW);
    model.ensure(EXACT);
    let exact = take(&mut model, EXACT_LABEL);
    assert!(model.answer(exact.id, &worker(&exact)));
    model.apply(&Setting::Order(ORDER));
    model.refresh();
    // The worker answers whatever is asked until nothing is (an answer for
    // order 2, asked before the change, is dropped and order 3's asked next).
    let mut taken = Vec::new();
    for _ in 0..10 {
        let asked = requests(&mut model);
        if asked.is_empty() {
            break;
        }
        for r in asked {
            if model.answer(r.id, &worker(&r)) {
                taken.push(r.label);
            }
        }
    }
    assert!(taken.iter().any(|l| l == MINIMUM_LABEL) && taken.iter().any(|l| l == ERROR_LABEL), "{taken:?}");
    let window = model.window();
    let native_min = shlab_core::sh::min_irradiance(&model.probe().radiance, ORDER, &window);
    assert_eq!(model.min_irradiance(), Some(native_min.iter().fold(f64::INFINITY, |a, &b| a.min(b))));
    let map = model.probe().exact.clone().expect("the map is in");
    let native = shlab_core::reference::sh_error(&model.probe().radiance, ORDER, &window, &map).1;
    let got = model.error().expect("the error is in");
    assert_eq!((got.nrms, got.max_rel, got.min_irradiance), (native.nrms, native.max_rel, native.min_irradiance));
    assert!(!model.busy(), "nothing is left with the worker");
}

#[test]
fn a_probe_loaded_through_the_worker_is_the_one_a_thread_loads() {
    let mut model = model_with_worker(Effects::SH_IRRADIANCE);
    let bytes = shlab_core::assets::DEFAULT_PROBE.to_vec();
    let name = shlab_core::assets::DEFAULT_PROBE_NAME;
    model.load_file(name.to_string(), bytes.clone());
    let request = take(&mut model, &format!("loading {name}"));
    assert!(model.answer(request.id, &worker(&request)), "the loaded probe is shown");
    let native = shlab_core::model::jobs::load(name, &bytes, &|_| {}).expect("decodes");
    let shown = model.probe();
    assert_eq!(shown.probe.name, name);
    assert_eq!(shown.probe.pixels, native.probe.pixels, "the same pixels");
    assert_eq!(shown.small.pixels, native.small.pixels, "the same small copy");
    assert_eq!(shown.radiance, native.radiance, "the same coefficients");
    assert_eq!(shown.probe.report, native.probe.report, "the same report");
}

#[test]
fn a_corrupt_probe_through_the_worker_is_a_message_naming_it_and_the_probe_stays() {
    let mut model = model_with_worker(Effects::SH_IRRADIANCE);
    let before = model.probe().probe.name.clone();
    model.load_file("broken.exr".to_string(), b"v/1\x01 not an exr".to_vec());
    let request = take(&mut model, "loading broken.exr");
    assert!(model.answer(request.id, &worker(&request)), "the refusal is taken (it is what the student asked)");
    assert_eq!(model.probe().probe.name, before, "the previous probe stays");
    assert!(model.errors.iter().any(|e| e.contains("broken.exr")), "{:?}", model.errors);
}

#[test]
fn an_answer_for_an_order_or_a_probe_changed_meanwhile_is_dropped_and_the_new_one_is_asked() {
    let mut model = model_with_worker(Effects::SH_IRRADIANCE | Effects::ERROR_VIEW);
    model.apply(&Setting::Order(ORDER));
    model.refresh();
    let stale = take(&mut model, MINIMUM_LABEL);
    // One minimum at a time: the new order is asked once this one is answered.
    model.apply(&Setting::Order(ORDER + 2));
    model.refresh();
    assert!(!model.answer(stale.id, &worker(&stale)), "order 3's minimum is not order 5's");
    assert_eq!(model.min_irradiance(), None, "nothing stale is shown");
    let fresh = take(&mut model, MINIMUM_LABEL);
    assert!(model.answer(fresh.id, &worker(&fresh)));
    let native = shlab_core::sh::min_irradiance(&model.probe().radiance, ORDER + 2, &model.window());
    assert_eq!(model.min_irradiance(), Some(native.iter().fold(f64::INFINITY, |a, &b| a.min(b))));

    model.ensure(EXACT);
    let old = take(&mut model, EXACT_LABEL);
    model.set_probe(ProbeState::new(sun_probe()));
    assert!(!model.answer(old.id, &worker(&old)), "the replaced probe's map is dropped");
    assert!(model.probe().exact.is_none());
    model.ensure(EXACT);
    let new = take(&mut model, EXACT_LABEL);
    assert_ne!(new.id, old.id, "the new probe asks for its own map");
}

#[test]
fn a_worker_lost_mid_job_gives_its_jobs_back_and_they_finish_here() {
    let mut model = model_with_worker(Effects::SH_IRRADIANCE | Effects::ERROR_VIEW);
    model.ensure(EXACT);
    let exact = take(&mut model, EXACT_LABEL);
    model.apply(&Setting::Order(ORDER));
    model.refresh();
    let _minimum = take(&mut model, MINIMUM_LABEL);
    // The worker's wasm traps while it sums the map.
    model.worker_lost("RuntimeError: unreachable", Some(exact.id));
    assert_eq!(model.jobs().runner(), Runner::local(), "the jobs run here from now on");
    wait_until(&mut model, |m| !m.busy());
    assert!(model.probe().exact.is_some(), "the map was computed here");
    assert!(model.min_irradiance().is_some(), "the minimum was computed here");
    // A fresh worker gets the jobs to come, but not the one that trapped.
    model.use_worker();
    model.set_probe(ProbeState::new(sun_probe()));
    model.ensure(EXACT);
    assert!(requests(&mut model).iter().any(|r| r.label == EXACT_LABEL), "a new probe's map goes to the new worker");
    assert!(!model.answer(exact.id, &worker(&exact)), "the lost worker's late answer finds no job");
}

#[test]
fn a_probe_that_traps_the_worker_says_so_and_is_not_tried_again() {
    let mut model = model_with_worker(Effects::SH_IRRADIANCE);
    let before = model.probe().probe.name.clone();
    model.load_file("huge.exr".to_string(), vec![0; 16]);
    let request = take(&mut model, "loading huge.exr");
    model.worker_lost("RangeError: out of memory", Some(request.id));
    model.use_worker();
    model.advance(Needs::default(), 0.0);
    assert!(requests(&mut model).is_empty(), "the culprit is not asked of the new worker");
    assert_eq!(model.probe().probe.name, before, "the previous probe stays");
    let message = model.errors.iter().find(|e| e.contains("huge.exr")).expect("a message names the probe");
    assert!(message.contains("out of memory") && message.contains("memory"), "{message}");
}

#[test]
fn an_answer_that_does_not_read_is_a_message_and_the_job_is_done_here() {
    let mut model = model_with_worker(Effects::SH_IRRADIANCE);
    model.apply(&Setting::Order(ORDER));
    model.refresh();
    let request = take(&mut model, MINIMUM_LABEL);
    let mut answer = worker(&request);
    answer.truncate(answer.len() - 3);
    assert!(!model.answer(request.id, &answer), "a cut answer is not taken");
    assert!(model.errors.iter().any(|e| e.contains("does not read")), "{:?}", model.errors);
    assert!(requests(&mut model).is_empty(), "it is not asked of the worker again");
    wait_until(&mut model, |m| m.min_irradiance().is_some());
    let native = shlab_core::sh::min_irradiance(&model.probe().radiance, ORDER, &model.window());
    assert_eq!(model.min_irradiance(), Some(native.iter().fold(f64::INFINITY, |a, &b| a.min(b))));
}

/// A check that waits (`Model::settle`: a lesson check, a question's
/// verdict) cannot receive the worker's answer, so it does what the worker
/// was asked itself, with the same function; the late answer is dropped.
#[test]
fn a_check_that_waits_does_the_workers_jobs_itself() {
    let mut model = model_with_worker(Effects::SH_IRRADIANCE);
    model.apply(&Setting::Order(ORDER));
    model.refresh();
    let request = take(&mut model, MINIMUM_LABEL);
    model.settle(Needs::default(), JOB_TIMEOUT_SECONDS).unwrap_or_else(|e| panic!("{e}"));
    let native = shlab_core::sh::min_irradiance(&model.probe().radiance, ORDER, &model.scene().window);
    assert_eq!(model.min_irradiance(), Some(native.iter().fold(f64::INFINITY, |a, &b| a.min(b))));
    assert!(!model.answer(request.id, &worker(&request)), "the late answer is dropped");
    assert_eq!(model.jobs().runner(), Runner::Worker, "the worker stays in use for later jobs");
}

#[test]
fn on_the_page_without_a_worker_one_job_runs_per_frame_and_the_map_is_stepped() {
    let scene = Scene { effects: Effects::SH_IRRADIANCE | Effects::ERROR_VIEW, order: 2, ..Default::default() };
    let mut model =
        Model::new(ProbeState::new(sun_probe()), scene, WindowKind::None, Arc::new(|| {}), Bindings::exact_effects());
    model.set_runner(Runner::Inline);
    model.ensure(EXACT);
    assert!(model.busy() && model.exact_progress() == Some(0.0), "asked, not yet started");
    model.advance(EXACT, 0.0);
    let stepped = model.exact_progress().expect("the map is being stepped");
    assert!(stepped < 1.0, "a zero budget sums almost no rows ({stepped})");
    wait_until(&mut model, |m| m.probe().exact.is_some() && !m.busy());
    let native = compute_exact(&model.probe().probe, &|_| {}).map;
    let stepped = model.probe().exact.as_ref().expect("the map is in");
    let scale = native.values.iter().flatten().fold(0.0f64, |a, &b| a.max(b.abs()));
    for (a, b) in stepped.values.iter().flatten().zip(native.values.iter().flatten()) {
        assert!((a - b).abs() <= STEPPED_TOLERANCE * scale, "stepped {a} against the thread's {b}");
    }
    assert!(model.min_irradiance().is_some() && model.error().is_some(), "and the numbers that need it follow");
}

#[test]
fn a_constant_environment_has_minimum_irradiance_pi_through_the_worker() {
    // L = 1 everywhere: L_00 = ∫ Y_00 = 4π · 1/(2√π) = 2√π, E = Â_0 L_00 Y_00 = π.
    let mut radiance = vec![[0.0; 3]; shlab_core::sh::coefficient_count(2)];
    radiance[0] = [2.0 * std::f64::consts::PI.sqrt(); 3];
    let work = Work::MinIrradiance { radiance, order: 2, window: Window::None };
    let Answer::MinIrradiance(values) = Answer::decode(&serve(&work.encode().expect("crosses"), &|_| {})) else {
        panic!("not a minimum")
    };
    for value in values {
        assert!((value - std::f64::consts::PI).abs() < CONSTANT_MINIMUM_TOLERANCE, "min E_L {value}, not π");
    }
}

#[test]
fn every_window_crosses_to_the_worker_unchanged() {
    let mut table = [0.0; TABULATED_BANDS];
    table.iter_mut().enumerate().for_each(|(l, w)| *w = 1.0 / (1.0 + l as f64));
    let radiance = shlab_core::model::ProbeState::new(sun_probe()).radiance;
    for window in [
        Window::None,
        Window::Hann(5.5),
        Window::Lanczos(3.0),
        Window::Sinc4(7.25),
        Window::Gauss(4.0),
        Window::Tabulated(table),
    ] {
        let work = Work::MinIrradiance { radiance: radiance.clone(), order: 8, window };
        let crossed = Work::decode(&work.encode().expect("crosses")).expect("reads back");
        let Work::MinIrradiance { window: back, .. } = crossed else { panic!("not a minimum") };
        assert_eq!(back, window);
    }
}

#[test]
fn bytes_that_do_not_read_are_answered_with_a_message_not_a_panic() {
    let radiance = vec![[0.0; 3]; 9];
    let exact = shlab_core::reference::IrradianceMap { width: 4, height: 2, values: vec![[1.0; 3]; 8] };
    let good = Work::Error { radiance, order: 2, window: Window::None, exact }.encode().expect("crosses");
    assert!(matches!(Answer::decode(&serve(&good, &|_| {})), Answer::Error(_)));
    let failed = |bytes: &[u8]| match Answer::decode(&serve(bytes, &|_| {})) {
        Answer::Failed(e) => e,
        other => panic!("{other:?} for bad bytes"),
    };
    assert!(failed(&[]).contains("kind"), "empty");
    assert!(failed(&[42]).contains("kind 42"), "an unknown kind");
    let cut = failed(&good[..good.len() - 1]);
    assert!(cut.contains("the exact map") && cut.contains("bytes left"), "cut short: {cut}");
    let mut longer = good.clone();
    longer.push(0);
    assert!(failed(&longer).contains("after the end"), "too long");
    // A length far beyond the message fails before allocating it.
    let mut huge = vec![4u8];
    huge.extend_from_slice(&u64::MAX.to_le_bytes());
    assert!(failed(&huge).contains("radiance"), "a huge count");
    let short = Work::MinIrradiance { radiance: vec![[0.0; 3]; 4], order: 2, window: Window::None };
    assert!(failed(&short.encode().expect("crosses")).contains("4 radiance coefficients for order 2"));
    let choose = Work::Choose {
        pick: Box::new(|| None),
        layout: shlab_core::probe::LayoutChoice::Auto,
        projection: Default::default(),
    };
    assert!(choose.encode().is_none(), "the file dialog never leaves the process");
}
