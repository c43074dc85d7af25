//! The browser's certified minimum of E_L and SH error in the page's Web
//! Worker, as the model sees it (web/app.js and web/worker.js drive these
//! calls through src/app/web/, like exact_worker.rs for the exact map):
//! the model asks with plain numbers, the worker's answer is the native
//! job's (`jobs::answer_derived` runs the same functions), the status line
//! says "computing…" (None) until it arrives, an answer for an order or
//! probe changed meanwhile is dropped, and without the worker the model
//! computes them itself.

use shlab_core::model::jobs::{
    DerivedKind, DerivedRequest, ERROR_VALUES, answer_derived, decode_window, encode_window,
};
use shlab_core::model::state::compute_exact;
use shlab_core::model::{Model, Needs, ProbeState, Setting, sun_probe};
use shlab_core::scene::Bindings;
use shlab_core::scene::{Effects, Scene};
use shlab_core::sh::{TABULATED_BANDS, Window, WindowKind};
use std::sync::Arc;

/// Seconds the native fallback job may take (a thread on a loaded machine).
const JOB_TIMEOUT_SECONDS: f64 = 60.0;
/// The certified minimum is within 1e-9 of max E of the true minimum
/// (`sh::CERTIFIED_TOLERANCE`); for a constant E = π that is ~3e-9.
const CONSTANT_MINIMUM_TOLERANCE: f64 = 1e-8;

/// The order the tests ask at (the model starts at order 2).
const ORDER: usize = 3;

/// A model whose page has the worker: what it computed at its start (on
/// a thread, before the page said so) is in, then the order moves to
/// [`ORDER`], so the next minimum is the worker's.
fn model(effects: Effects) -> Model {
    let scene = Scene { effects, order: 2, ..Default::default() };
    let mut model =
        Model::new(ProbeState::new(sun_probe()), scene, WindowKind::None, Arc::new(|| {}), Bindings::exact_effects());
    // (Not `settle`: it would also make the exact map an error view asks for.)
    wait_until(&mut model, |m| !m.busy());
    model.use_derived_worker();
    model.apply(&Setting::Order(ORDER));
    model
}

/// Polls the model's jobs until `done` (the native threads' results).
fn wait_until(model: &mut Model, done: impl Fn(&Model) -> bool) {
    let timer = shlab_core::platform::Timer::start();
    while !done(model) {
        assert!(timer.seconds() < JOB_TIMEOUT_SECONDS, "the native jobs did not finish");
        std::thread::sleep(std::time::Duration::from_millis(20));
        model.poll_jobs();
    }
}

/// The request of `kind` the model asks the worker for now, taken.
fn take(model: &mut Model, kind: DerivedKind) -> (u64, DerivedRequest) {
    let mut others = Vec::new();
    loop {
        let (id, request) =
            model.take_derived_request().unwrap_or_else(|| panic!("no {kind:?} asked (saw {others:?})"));
        if request.kind == kind {
            return (id, request);
        }
        others.push(request.kind);
    }
}

#[test]
fn the_minimum_is_asked_of_the_worker_and_its_answer_is_the_native_jobs() {
    let mut model = model(Effects::SH_IRRADIANCE);
    model.refresh();
    let (id, request) = take(&mut model, DerivedKind::MinIrradiance);
    assert_eq!(request.order, ORDER);
    assert_eq!(decode_window(&request.window), Some(model.scene().window));
    assert!(model.take_derived_request().is_none(), "asked once");
    model.refresh();
    assert!(model.take_derived_request().is_none(), "not asked again while the worker computes it");
    assert_eq!(model.min_irradiance(), None, "the status line says computing… meanwhile");
    assert!(model.busy(), "measurements wait for the worker");
    let values = answer_derived(&request).expect("the worker's half");
    let native = shlab_core::sh::min_irradiance(&model.probe().radiance, ORDER, &model.scene().window);
    assert_eq!(values, native.to_vec(), "the worker runs the native job's function on what it was handed");
    assert!(model.take_worker_derived(id, &values), "the answer for the shown state is taken");
    let shown = native.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    assert_eq!(model.min_irradiance(), Some(shown));
    assert!(!model.take_worker_derived(id, &values), "an answer is taken once");
}

#[test]
fn the_error_is_asked_with_the_exact_map_and_arrives_as_the_native_job_computes_it() {
    let mut model = model(Effects::SH_IRRADIANCE | Effects::ERROR_VIEW);
    let probe = model.probe().probe.clone();
    model.use_exact_worker();
    model.ensure(Needs { exact: true });
    let (probe_id, _) = model.take_exact_request().expect("the error view asks for the exact map");
    assert!(model.take_worker_exact(probe_id, compute_exact(&probe, &|_| {})));
    model.refresh();
    let (id, request) = take(&mut model, DerivedKind::Error);
    let exact = model.turned_exact().cloned().expect("the exact map is there");
    assert_eq!((request.exact_width, request.exact_height), (exact.width, exact.height));
    assert_eq!(request.exact, exact.values.iter().flatten().copied().collect::<Vec<_>>(), "the map as shown");
    assert!(model.error().is_none(), "computing… until the worker answers");
    let values = answer_derived(&request).expect("the worker's half");
    assert_eq!(values.len(), ERROR_VALUES);
    let native = shlab_core::reference::sh_error(model.radiance(), ORDER, &model.scene().window, &exact).1;
    assert!(model.take_worker_derived(id, &values));
    let shown = model.error().expect("the error arrived");
    assert_eq!(
        (shown.nrms, shown.max_rel, shown.min_irradiance),
        (native.nrms, native.max_rel, native.min_irradiance),
        "the native job's metrics, as handed over"
    );
}

#[test]
fn an_answer_for_an_order_changed_meanwhile_is_dropped_and_the_new_order_is_asked() {
    let mut model = model(Effects::SH_IRRADIANCE);
    model.refresh();
    let (old, request) = take(&mut model, DerivedKind::MinIrradiance);
    model.apply(&Setting::Order(ORDER + 1));
    model.refresh();
    let values = answer_derived(&request).expect("the worker's half");
    assert!(!model.take_worker_derived(old, &values), "the old order's minimum is not the new order's");
    assert_eq!(model.min_irradiance(), None, "never the old number: computing… until the new order's arrives");
    let (new, request) = take(&mut model, DerivedKind::MinIrradiance);
    assert_eq!(request.order, ORDER + 1);
    assert!(model.take_worker_derived(new, &answer_derived(&request).expect("answered")));
    assert!(model.min_irradiance().is_some());
}

#[test]
fn without_the_worker_the_model_computes_what_it_had_asked() {
    let mut model = model(Effects::SH_IRRADIANCE);
    model.refresh();
    let _ = take(&mut model, DerivedKind::MinIrradiance);
    model.derived_worker_lost();
    assert!(model.take_derived_request().is_none(), "nothing more is asked of a lost worker");
    wait_until(&mut model, |m| m.min_irradiance().is_some());
}

#[test]
fn a_malformed_answer_is_a_message_and_the_model_computes_it_itself() {
    let mut model = model(Effects::SH_IRRADIANCE);
    model.refresh();
    let (id, _) = take(&mut model, DerivedKind::MinIrradiance);
    assert!(!model.take_worker_derived(id, &[1.0, 2.0]));
    assert!(model.errors.iter().any(|e| e.contains("2 values")), "says what was wrong: {:?}", model.errors);
    assert!(!model.jobs().derived_worker, "the page computes them from now on");
    wait_until(&mut model, |m| m.min_irradiance().is_some());
}

#[test]
fn a_constant_environment_has_minimum_irradiance_pi_through_the_worker() {
    // L = 1 everywhere: L_00 = ∫ Y_00 = 4π · 1/(2√π) = 2√π, E = Â_0 L_00 Y_00 = π.
    let count = shlab_core::sh::coefficient_count(2);
    let mut radiance = vec![0.0; 3 * count];
    radiance[..3].fill(2.0 * std::f64::consts::PI.sqrt());
    let request = DerivedRequest {
        kind: DerivedKind::MinIrradiance,
        radiance,
        order: 2,
        window: encode_window(&Window::None),
        exact_width: 0,
        exact_height: 0,
        exact: Vec::new(),
    };
    for value in answer_derived(&request).expect("answered") {
        assert!((value - std::f64::consts::PI).abs() < CONSTANT_MINIMUM_TOLERANCE, "min E_L {value}, not π");
    }
}

#[test]
fn every_window_crosses_to_the_worker_unchanged() {
    let mut table = [0.0; TABULATED_BANDS];
    table.iter_mut().enumerate().for_each(|(l, w)| *w = 1.0 / (1.0 + l as f64));
    let windows = [
        Window::None,
        Window::Hann(5.5),
        Window::Lanczos(3.0),
        Window::Sinc4(7.25),
        Window::Gauss(4.0),
        Window::Tabulated(table),
    ];
    for window in windows {
        assert_eq!(decode_window(&encode_window(&window)), Some(window));
    }
    assert_eq!(encode_window(&Window::Hann(5.5)), vec![1.0, 5.5], "kind 1 is Hann, then its cutoff");
    for bad in [&[][..], &[9.0], &[1.0], &[5.0, 1.0, 2.0]] {
        assert_eq!(decode_window(bad), None, "{bad:?} is no window");
    }
}

#[test]
fn a_request_that_does_not_fit_is_an_error_not_a_panic() {
    let base = DerivedRequest {
        kind: DerivedKind::Error,
        radiance: vec![0.0; 27],
        order: 2,
        window: vec![0.0],
        exact_width: 4,
        exact_height: 2,
        exact: vec![1.0; 24],
    };
    assert!(answer_derived(&base).is_ok());
    let short = DerivedRequest { radiance: vec![0.0; 12], ..base.clone() };
    assert!(answer_derived(&short).expect_err("short radiance").contains("radiance"));
    let map = DerivedRequest { exact: vec![1.0; 5], ..base.clone() };
    assert!(answer_derived(&map).expect_err("short map").contains("4×2"));
    let window = DerivedRequest { window: vec![7.0], ..base };
    assert!(answer_derived(&window).expect_err("no window").contains("window"));
}

/// A check that waits (`Model::settle`: a lesson check, a question's
/// verdict) cannot receive the worker's answer, so it computes what the
/// worker was asked itself, with the same function; the worker's late
/// answer is then dropped.
#[test]
fn a_check_that_waits_computes_the_workers_minimum_itself() {
    let mut model = model(Effects::SH_IRRADIANCE);
    model.refresh();
    let (id, request) = take(&mut model, DerivedKind::MinIrradiance);
    model.settle(Needs::default(), JOB_TIMEOUT_SECONDS).unwrap_or_else(|e| panic!("{e}"));
    let native = shlab_core::sh::min_irradiance(&model.probe().radiance, ORDER, &model.scene().window);
    assert_eq!(model.min_irradiance(), Some(native.iter().fold(f64::INFINITY, |a, &b| a.min(b))));
    let late = answer_derived(&request).expect("the worker's half");
    assert!(!model.take_worker_derived(id, &late), "the late answer is dropped");
    assert!(model.jobs().derived_worker, "the worker stays in use for later jobs");
}
