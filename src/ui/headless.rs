//! A lesson's viewport as a student sees it, drawn offscreen: the app's own
//! model and lecture open the lesson (its scene, probe, exposure and
//! camera), every computation it starts is waited for, then the scene is
//! rendered headless (`shlab render --lesson`, slides, tests).

use crate::model::{Model, Needs, ProbeState};
use crate::render::bindings::Bindings;
use crate::scene::Scene;
use crate::sh::WindowKind;

/// How long a lesson may take to load its probe and run its brute force.
const WAIT_SECONDS: f64 = 600.0;

/// The model after opening lesson `id` the way the app does, with every
/// job it started (loading, the brute force) finished.
pub fn lesson_model(id: &str) -> Result<Model, String> {
    let state = ProbeState::new(crate::assets::default_probe());
    let scene = Scene {
        exposure: crate::model::auto_exposure(&state.radiance),
        material: crate::scene::Material { ka: 0.0, ..Default::default() },
        ..Default::default()
    };
    let mut model = Model::new(state, scene, WindowKind::None, std::sync::Arc::new(|| {}), Bindings::exact_effects());
    let mut lecture = super::lecture::Lecture::new(None, &mut model);
    if !lecture.open(id, &mut model) {
        let ids: Vec<&str> = lecture.lessons().iter().map(|l| l.id.as_str()).collect();
        return Err(format!("no lesson '{id}' (the lessons: {})", ids.join(", ")));
    }
    let timer = crate::model::Timer::start();
    loop {
        model.poll_jobs();
        let exact = Bindings::of(model.scene.effects).exact || lecture.needs().exact;
        model.ensure(Needs { exact });
        model.step(1.0);
        if !model.busy() {
            break;
        }
        if timer.seconds() > WAIT_SECONDS {
            return Err(format!("lesson '{id}': its computations did not finish in {WAIT_SECONDS} s"));
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    if let Some(e) = model.errors.first() {
        return Err(format!("lesson '{id}': {e}"));
    }
    model.refresh();
    Ok(model)
}

/// Lesson `id`'s viewport at `width`×`height`, RGBA8 (sRGB).
pub fn render_lesson(id: &str, width: u32, height: u32) -> Result<Vec<u8>, String> {
    let model = lesson_model(id)?;
    let mut state = model.probe().clone();
    crate::render::upload::render_offscreen(&model.scene, &mut state, width, height).map_err(|e| e.to_string())
}
