//! What a student does to the app in a hurry, driven through the model the
//! UI draws (the same calls the panels make each frame): ten probes dropped
//! in a row while the brute force runs, a broken file and a preset among
//! them, the order and the window changed every frame. Checked: nothing
//! panics, the probe asked for last is the one shown, the exact map shown
//! belongs to it (a result for a replaced probe is dropped), the broken
//! file is named, and memory returns to its level once the jobs end.

use shlab_core::assets;
use shlab_core::model::{Model, Needs, ProbeState, Setting};
use shlab_core::scene::{Effects, Scene};
use shlab_core::sh::WindowKind;
use shlab_render::Bindings;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Jobs on a loaded 2-core machine: ten projections and a few brute forces.
const SETTLE_TIMEOUT: Duration = Duration::from_secs(300);
/// Memory after a third storm may exceed the level after the second by
/// this share: the messages and result rows it adds (a few KiB), and
/// allocator slack. A leaked probe (megabytes) or map is far more.
const MEMORY_SLACK: f64 = 0.05;

fn new_model() -> Model {
    let effects = Effects::SH_IRRADIANCE | Effects::ERROR_VIEW;
    let scene = Scene { effects, order: 2, ..Default::default() };
    let state = ProbeState::new(assets::default_probe());
    Model::new(state, scene, WindowKind::None, Arc::new(|| {}), Bindings::exact_effects())
}

/// One frame's model work, as `ShLabApp::update_model` does it.
fn frame(model: &mut Model, needs: Needs) {
    model.advance(needs, 0.002);
}

/// Waits, as every check does, until no job runs and the exact map of the
/// shown probe is there.
fn settle(model: &mut Model) {
    model.settle(Needs { exact: true }, SETTLE_TIMEOUT.as_secs_f64()).unwrap_or_else(|e| panic!("{e}"));
}

fn bytes(name: &str) -> Vec<u8> {
    assets::bundled_probe(name).unwrap_or_else(|| panic!("{name} is bundled")).to_vec()
}

/// Ten probes dropped a few frames apart while the brute force of the one
/// shown runs, a broken file and a preset among them, the order and the
/// window changed every frame; then settled. Returns the probe dropped last.
fn storm(model: &mut Model) -> String {
    frame(model, Needs { exact: true });
    let names = assets::BUNDLED_PROBE_NAMES;
    let mut dropped = Vec::new();
    for i in 0..10 {
        match i {
            3 => {
                dropped.push("broken.exr".to_string());
                model.load_file("broken.exr".to_string(), b"not an OpenEXR file".to_vec());
            }
            6 => model.open_named_probe(assets::PAPER_PRESETS[0].0),
            _ => {
                let name = names[i % names.len()];
                dropped.push(name.to_string());
                model.load_file(name.to_string(), bytes(name));
            }
        }
        for f in 0..3 {
            model.apply(&Setting::Order((i * 3 + f) % 17));
            model.apply(&Setting::Window(WindowKind::ALL[(i + f) % WindowKind::ALL.len()].0));
            frame(model, Needs { exact: true });
        }
    }
    model.apply(&Setting::Order(2));
    model.apply(&Setting::Window(WindowKind::None));
    settle(model);
    dropped.last().cloned().unwrap_or_default()
}

/// The memory level to compare: every named probe shown once more, each
/// settled with its exact map, then the default probe. The model keeps the
/// last state of each named probe it showed (bounded by name); which of
/// them a storm left with an exact map depends on the timing of its jobs
/// (a map is 0.8 MB, a tenth of the level over the six probes), so they
/// are completed first and the level depends on no timing.
fn back_to_default(model: &mut Model) -> usize {
    for name in assets::BUNDLED_PROBE_NAMES.iter().chain([&assets::PAPER_PRESETS[0].0]) {
        model.open_named_probe(name);
        settle(model);
        assert_eq!(model.probe().probe.name, *name);
    }
    model.open_named_probe(assets::DEFAULT_PROBE_NAME);
    settle(model);
    assert_eq!(model.probe().probe.name, assets::DEFAULT_PROBE_NAME);
    crate::ALLOCATOR.allocated()
}

/// The memory check reads the process-wide allocator, so the storm runs in
/// a process of its own (`isolated`): no other test's probes are counted.
#[test]
#[ignore = "heavy: three storms of ten probes with their exact maps, a minute on 2 cores"]
fn ten_probes_in_a_row_while_the_order_and_window_change_every_frame() {
    crate::isolated::isolated(
        module_path!(),
        "ten_probes_in_a_row_while_the_order_and_window_change_every_frame",
        storms,
    );
}

fn storms() {
    let mut model = new_model();
    settle(&mut model);
    let last = storm(&mut model);

    assert_eq!(model.probe().probe.name, last, "the probe dropped last is the one shown");
    assert!(
        model.errors.iter().any(|m| m.contains("broken.exr")),
        "the broken file is named as an error: {:?}",
        model.errors
    );
    let distinct: std::collections::HashSet<&String> = model.messages.iter().collect();
    assert_eq!(distinct.len(), model.messages.len(), "a probe shown twice repeats its warnings: {:?}", model.messages);
    // The exact map shown is the one of the shown probe, not of one it replaced.
    let mut fresh = new_model();
    fresh.load_file(last.clone(), bytes(&last));
    settle(&mut fresh);
    assert_eq!(fresh.probe().probe.name, last);
    let (shown, own) = (model.probe().exact.as_ref(), fresh.probe().exact.as_ref());
    assert!(
        shown.zip(own).is_some_and(|(a, b)| a.values == b.values),
        "the exact map shown was computed for another probe"
    );
    drop(fresh);

    // Memory returns to its level: the model remembers a bounded set of
    // named probes (all of them filled by `back_to_default`), so a storm
    // of the same kind ends where the one before it did.
    let first = back_to_default(&mut model);
    storm(&mut model);
    let level = back_to_default(&mut model);
    storm(&mut model);
    let after = back_to_default(&mut model);
    println!(
        "memory: {} KiB after the first storm, {} KiB after the second, {} KiB after the third",
        first >> 10,
        level >> 10,
        after >> 10
    );
    assert!(
        after as f64 <= level as f64 * (1.0 + MEMORY_SLACK),
        "memory grew from {level} to {after} bytes over a third storm"
    );
}

#[test]
fn a_preset_chosen_while_a_file_decodes_stays() {
    let mut model = new_model();
    settle(&mut model);
    let name = assets::BUNDLED_PROBE_NAMES[0];
    model.load_file(name.to_string(), bytes(name));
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

/// A lesson folder (`--lessons DIR`) read while a probe loads and the brute
/// force runs, with one broken file among good ones, then the broken file
/// fixed: the broken one is named, the app keeps lessons to show, and the
/// fixed folder is picked up on the next check, jobs or not.
#[test]
fn a_lesson_folder_with_a_broken_file_is_reloaded_while_jobs_run() {
    let dir = std::env::temp_dir().join(format!("shlab-stress-lessons-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let bundled = std::path::Path::new(repo!()).join("lessons");
    let good: Vec<std::path::PathBuf> = std::fs::read_dir(&bundled)
        .expect("lessons/")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "md") && p.file_name().is_some_and(|n| n != "README.md"))
        .take(2)
        .collect();
    for path in &good {
        std::fs::copy(path, dir.join(path.file_name().expect("name"))).expect("copy lesson");
    }
    let broken = dir.join("99-broken.md");
    std::fs::write(&broken, "+++\nid = \"broken\"\ntitle = \n+++\nno title").expect("write");

    let mut model = new_model();
    let name = assets::BUNDLED_PROBE_NAMES[0];
    model.load_file(name.to_string(), bytes(name));
    frame(&mut model, Needs { exact: true });
    let mut lecture = shlab::ui::lecture::Lecture::new(Some(dir.clone()), &mut model);
    assert!(
        model.errors.iter().any(|m| m.contains("99-broken.md")),
        "the broken lesson file is named as an error: {:?}",
        model.errors
    );
    assert!(!lecture.lessons().is_empty(), "the app still has lessons to show");

    // Fixed while the jobs still run: picked up at the next check.
    std::thread::sleep(Duration::from_millis(1100));
    let text = std::fs::read_to_string(&good[0]).expect("lesson").replacen("id = \"", "id = \"copy-", 1);
    std::fs::write(&broken, text).expect("fix the broken file");
    let start = Instant::now();
    while lecture.lessons().len() != good.len() + 1 {
        frame(&mut model, Needs { exact: true });
        lecture.poll_folder(&mut model);
        assert!(start.elapsed() < SETTLE_TIMEOUT, "the fixed folder was never read again");
        std::thread::sleep(Duration::from_millis(50));
    }
    settle(&mut model);
    assert_eq!(model.probe().probe.name, name, "the probe loading meanwhile arrived");
    let _ = std::fs::remove_dir_all(&dir);
}
