//! The browser's exact irradiance map in the page's Web Worker, as the
//! model sees it (web/app.js and web/worker.js drive these calls through
//! src/app/web/mod.rs): the model asks once per probe, the worker's map is the
//! native job's (`state::compute_exact`), progress reaches the overlay, a
//! map for a probe replaced meanwhile is dropped, and without the worker
//! the model falls back to computing it itself.

use shlab_core::model::state::compute_exact;
use shlab_core::model::{Model, Needs, ProbeState, sun_probe};
use shlab_core::scene::Bindings;
use shlab_core::scene::{Effects, Scene};
use shlab_core::sh::WindowKind;
use std::sync::Arc;

/// The error view: it needs the exact map.
const NEEDS: Needs = Needs { exact: true };
/// Seconds the native fallback job may take for the 256×128 sun probe.
const JOB_TIMEOUT_SECONDS: f64 = 60.0;

fn model_with_worker() -> Model {
    let scene = Scene { effects: Effects::SH_IRRADIANCE | Effects::ERROR_VIEW, order: 2, ..Default::default() };
    let mut model =
        Model::new(ProbeState::new(sun_probe()), scene, WindowKind::None, Arc::new(|| {}), Bindings::exact_effects());
    model.use_exact_worker();
    model
}

#[test]
fn the_worker_is_asked_once_and_its_map_goes_in_like_the_native_jobs() {
    let mut model = model_with_worker();
    assert!(model.take_exact_request().is_none(), "nothing is asked before a view needs the map");
    model.ensure(NEEDS);
    model.ensure(NEEDS);
    let (id, probe) = model.take_exact_request().expect("the error view asks the worker for the map");
    assert_eq!(id, model.probe_id());
    assert!(Arc::ptr_eq(&probe, &model.probe().probe), "the full-resolution probe, not the figures' copy");
    model.ensure(NEEDS);
    assert!(model.take_exact_request().is_none(), "asked once per probe");
    assert_eq!(model.exact_progress(), Some(0.0), "the overlay shows 0% until the worker reports");
    model.worker_exact_progress(id, 0.4);
    assert_eq!(model.exact_progress(), Some(0.4), "the worker's progress reaches the overlay");
    assert!(model.busy(), "measurements wait for the worker's map");
    // What the worker runs (web.rs's compute_exact_map) on what it was handed.
    let result = compute_exact(&probe, &|_| {});
    let expected = result.map.clone();
    assert!(model.take_worker_exact(id, result), "the map for the shown probe is kept");
    assert_eq!(
        model.probe().exact.as_ref().map(|m| &m.values),
        Some(&expected.values),
        "the worker's map, as handed over"
    );
    assert_eq!(model.exact_progress(), None, "no overlay once the map is there");
    // The error numbers against it are a job of their own (natively a thread).
    model.settle(Needs::default(), JOB_TIMEOUT_SECONDS).unwrap_or_else(|e| panic!("{e}"));
    assert!(!model.busy());
    assert!(model.error().is_some(), "the error view's numbers are measured against it");
    assert_eq!(model.results().len(), 1, "a results row, as for the native job");
}

#[test]
fn a_map_for_a_replaced_probe_is_dropped_and_the_new_probe_asks_again() {
    let mut model = model_with_worker();
    model.ensure(NEEDS);
    let (old, probe) = model.take_exact_request().expect("asked");
    model.set_probe(ProbeState::new(sun_probe()));
    assert_ne!(model.probe_id(), old);
    model.worker_exact_progress(old, 0.9);
    assert_eq!(model.exact_progress(), None, "the old probe's progress is not the new probe's");
    assert!(!model.take_worker_exact(old, compute_exact(&probe, &|_| {})), "the stale map is dropped");
    assert!(model.probe().exact.is_none());
    model.ensure(NEEDS);
    let (new, _) = model.take_exact_request().expect("the new probe asks for its own map");
    assert_eq!(new, model.probe_id());
}

#[test]
fn without_the_worker_the_model_computes_the_map_itself() {
    let mut model = model_with_worker();
    model.ensure(NEEDS);
    let _ = model.take_exact_request().expect("asked");
    // The worker failed: the request is withdrawn and the model's own job
    // (a thread natively, the stepped map in the browser) takes over.
    model.exact_worker_lost();
    assert!(model.take_exact_request().is_none());
    model.ensure(NEEDS);
    let timer = shlab_core::platform::Timer::start();
    while model.probe().exact.is_none() {
        assert!(timer.seconds() < JOB_TIMEOUT_SECONDS, "the fallback job did not finish");
        std::thread::sleep(std::time::Duration::from_millis(20));
        model.poll_jobs();
        model.step(1.0);
    }
    assert!(model.take_exact_request().is_none(), "the worker is not asked again");
}
