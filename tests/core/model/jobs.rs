//! The certified minimum of E_L and the SH error run as the model's
//! background jobs: an order change returns from `refresh` without having
//! computed them (the status line says "computing…"), and once the jobs
//! are polled the values are exactly the direct computations'.

use shlab_core::model::{Model, Needs, ProbeState, Setting};
use shlab_core::probe::Probe;
use shlab_core::scene::Scene;
use shlab_core::sh::{self, WindowKind};

/// A generous bound for a small probe's jobs on a loaded shared machine.
const JOB_TIMEOUT_SECONDS: f64 = 120.0;

/// Waits the way every check does ([`Model::settle`]).
fn wait_for_jobs(model: &mut Model) {
    model.settle(Needs::default(), JOB_TIMEOUT_SECONDS).unwrap_or_else(|e| panic!("{e}"));
}

fn sky_with_a_sun() -> Probe {
    // A bright small source over a faint sky: SH rings, so the minimum is
    // negative at high order and differs from order to order.
    Probe::sun("sun", 128, [0.3, -0.5, 0.6], 3f64.to_radians(), 1e3, 0.1)
}

#[test]
fn an_order_change_leaves_the_minimum_and_the_error_to_jobs_that_give_the_direct_values() {
    let scene = Scene { order: 2, ..Default::default() };
    let effects = shlab_core::scene::Bindings::exact_effects();
    let mut model =
        Model::new(ProbeState::new(sky_with_a_sun()), scene, WindowKind::None, std::sync::Arc::new(|| {}), effects);
    model.ensure(Needs { exact: true });
    wait_for_jobs(&mut model);
    assert!(model.probe().exact.is_some(), "the exact map arrived");
    let before = model.min_irradiance().expect("order 2's minimum arrived");
    assert!(model.error().is_some(), "order 2's error arrived");

    model.apply(&Setting::Order(16));
    model.refresh();
    // Nothing polled the jobs yet: refresh returned without the values.
    assert_eq!(model.min_irradiance(), None, "the minimum is pending, not order 2's {before}");
    assert!(model.error().is_none() && model.error_pending(), "the error is pending");
    assert!(model.busy(), "jobs compute them");

    wait_for_jobs(&mut model);
    let window = model.window();
    let direct = sh::min_irradiance(&model.probe().radiance, 16, &window);
    let direct = direct.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    assert_eq!(model.min_irradiance(), Some(direct), "the job's value is sh::min_irradiance's");
    let exact = model.probe().exact.clone().expect("known");
    let metrics = shlab_core::reference::sh_error(&model.probe().radiance, 16, &window, &exact).1;
    let got = model.error().expect("the error arrived");
    assert_eq!((got.nrms, got.max_rel), (metrics.nrms, metrics.max_rel), "the job's error is sh_error's");
}

#[test]
fn a_sweep_of_the_order_runs_one_job_at_a_time_and_ends_on_the_last_order() {
    let scene = Scene { order: 2, ..Default::default() };
    let effects = shlab_core::scene::Bindings::exact_effects();
    let mut model =
        Model::new(ProbeState::new(sky_with_a_sun()), scene, WindowKind::None, std::sync::Arc::new(|| {}), effects);
    wait_for_jobs(&mut model);
    for order in 3..=12 {
        model.apply(&Setting::Order(order));
        model.refresh();
        model.poll_jobs(0.0);
        let running = model.jobs().progress().iter().filter(|(label, _)| label.contains("minimum")).count();
        assert!(running <= 1, "order {order}: {running} minimum jobs at once");
    }
    wait_for_jobs(&mut model);
    let direct = sh::min_irradiance(&model.probe().radiance, 12, &model.window());
    assert_eq!(model.min_irradiance(), Some(direct.iter().fold(f64::INFINITY, |a, &b| a.min(b))));
    // And a measurement (a lesson check) reads the final value.
    model.apply(&Setting::Order(8));
    let measured = model.measure("min_irradiance", &mut |_, _, _, _| Err("no pixels here".to_string()));
    assert!(matches!(measured, Ok(shlab_core::model::Value::Number(_))), "{measured:?}");
    let direct = sh::min_irradiance(&model.probe().radiance, 8, &model.window());
    assert_eq!(model.min_irradiance(), Some(direct.iter().fold(f64::INFINITY, |a, &b| a.min(b))));
}
