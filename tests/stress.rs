//! What a student does to the app in a hurry, driven through the model the
//! UI draws (the same calls the panels make each frame): ten probes dropped
//! in a row while the brute force runs, a broken file and a preset among
//! them, the order and the window changed every frame. Checked: nothing
//! panics, the probe asked for last is the one shown, the exact map shown
//! belongs to it (a result for a replaced probe is dropped), the broken
//! file is named, and memory returns to its level once the jobs end.

use shlab::assets;
use shlab::model::{Model, Needs, ProbeState};
use shlab::render::Bindings;
use shlab::scene::{Effects, Scene};
use shlab::sh::WindowKind;
use std::sync::Arc;
use std::time::{Duration, Instant};

#[global_allocator]
static ALLOCATOR: cap::Cap<std::alloc::System> = cap::Cap::new(std::alloc::System, usize::MAX);

/// Jobs on a loaded 2-core machine: ten projections and a few brute forces.
const SETTLE_TIMEOUT: Duration = Duration::from_secs(300);
/// Memory after the storm may exceed the level before it by this share:
/// the result rows and messages of the probes seen meanwhile (a few KiB),
/// and allocator slack. A leaked probe (megabytes) or map is far more.
const MEMORY_SLACK: f64 = 0.05;

fn new_model() -> Model {
    let effects = Effects::SH_IRRADIANCE | Effects::ERROR_VIEW;
    let scene = Scene { effects, order: 2, ..Default::default() };
    let state = ProbeState::new(assets::default_probe());
    Model::new(state, scene, WindowKind::None, Arc::new(|| {}), Bindings::exact_effects())
}

/// One frame's model work, as `ShLabApp::update_model` does it.
fn frame(model: &mut Model, needs: Needs) {
    model.poll_jobs();
    model.ensure(needs);
    model.step(0.002);
    model.refresh();
}

/// Frames until no job runs and the exact map of the shown probe is there.
fn settle(model: &mut Model) {
    let start = Instant::now();
    let needs = Needs { exact: true };
    loop {
        frame(model, needs);
        if !model.busy() && model.probe().exact.is_some() {
            return;
        }
        assert!(start.elapsed() < SETTLE_TIMEOUT, "jobs still running after {SETTLE_TIMEOUT:?}: {:?}", model.jobs);
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn bytes(name: &str) -> Vec<u8> {
    assets::bundled_probe(name).unwrap_or_else(|| panic!("{name} is bundled")).to_vec()
}

#[test]
fn ten_probes_in_a_row_while_the_order_and_window_change_every_frame() {
    let mut model = new_model();
    settle(&mut model);
    let level = ALLOCATOR.allocated();

    // The storm: the brute force of the first probe starts, then ten files
    // are dropped a few frames apart, a broken one and a preset among them.
    frame(&mut model, Needs { exact: true });
    let names = assets::BUNDLED_PROBE_NAMES;
    let mut dropped = Vec::new();
    for i in 0..10 {
        match i {
            3 => {
                dropped.push("broken.exr".to_string());
                model.jobs.load("broken.exr".to_string(), b"not an OpenEXR file".to_vec());
            }
            6 => model.open_named_probe(assets::PAPER_PRESETS[0].0),
            _ => {
                let name = names[i % names.len()];
                dropped.push(name.to_string());
                model.jobs.load(name.to_string(), bytes(name));
            }
        }
        for f in 0..3 {
            model.scene.order = (i * 3 + f) % 17;
            model.window_choice = WindowKind::ALL[(i + f) % WindowKind::ALL.len()].0;
            frame(&mut model, Needs { exact: true });
        }
    }
    let last = dropped.last().cloned().unwrap_or_default();
    model.scene.order = 2;
    model.window_choice = WindowKind::None;
    settle(&mut model);

    assert_eq!(model.probe().probe.name, last, "the probe dropped last is the one shown");
    assert!(model.messages.iter().any(|m| m.contains("broken.exr")), "the broken file is named: {:?}", model.messages);
    // The exact map shown is the one of the shown probe, not of one it replaced.
    let mut fresh = new_model();
    fresh.jobs.load(last.clone(), bytes(&last));
    settle(&mut fresh);
    assert_eq!(fresh.probe().probe.name, last);
    let (shown, own) = (model.probe().exact.as_ref(), fresh.probe().exact.as_ref());
    assert!(
        shown.zip(own).is_some_and(|(a, b)| a.values == b.values),
        "the exact map shown was computed for another probe"
    );
    drop(fresh);

    // Back to the first probe: memory returns to its level.
    model.jobs.load(assets::DEFAULT_PROBE_NAME.to_string(), assets::DEFAULT_PROBE.to_vec());
    settle(&mut model);
    assert_eq!(model.probe().probe.name, assets::DEFAULT_PROBE_NAME);
    let after = ALLOCATOR.allocated();
    println!("memory: {} KiB before the storm, {} KiB after it", level >> 10, after >> 10);
    assert!(
        after as f64 <= level as f64 * (1.0 + MEMORY_SLACK),
        "memory grew from {level} to {after} bytes over the storm"
    );
}

#[test]
fn a_preset_chosen_while_a_file_decodes_stays() {
    let mut model = new_model();
    settle(&mut model);
    let name = assets::BUNDLED_PROBE_NAMES[0];
    model.jobs.load(name.to_string(), bytes(name));
    // Chosen after the drop, so it wins even though the file finishes later.
    let preset = assets::PAPER_PRESETS[1].0;
    model.open_named_probe(preset);
    let start = Instant::now();
    while model.busy() {
        frame(&mut model, Needs::default());
        assert!(start.elapsed() < SETTLE_TIMEOUT, "the load never finished");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(model.probe().probe.name, preset, "the file that finished after the preset replaced it");
}
