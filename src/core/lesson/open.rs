//! Opening a lesson: the one way the app's lecture, `lessons --verify`
//! and `shlab render --lesson` set a lesson up, so what the checks see is
//! what a student sees.

use super::Lesson;

/// How long opening a lesson or performing a step may take to load its
/// probe and finish what it computes (a big probe's exact map on a slow
/// machine takes seconds; minutes mean something is stuck).
pub const SETTLE_SECONDS: f64 = 600.0;

impl Lesson {
    /// Sets `model` up as a first visit to this lesson does: a fresh scene
    /// ([`crate::scene::Scene::fresh`]) with the lesson's `[scene]` on top,
    /// its exposure (or one chosen for its picture), then [`Lesson::enter`].
    /// The app's lecture, `lessons --verify` and `shlab render --lesson`
    /// all open lessons here, so what the checks see is what a student who
    /// opens the lesson sees, whatever was on screen before.
    pub fn open(&self, model: &mut crate::model::Model) {
        let mut scene = crate::scene::Scene::fresh();
        let window = self.apply(&mut scene);
        scene.exposure =
            self.scene.exposure.unwrap_or_else(|| crate::model::picture_exposure(scene.effects, model.probe()));
        model.apply(&crate::model::Setting::Scene(Box::new(scene), window));
        self.enter(model);
    }

    /// What every visit to this lesson does, the first ([`Lesson::open`])
    /// or a return to the scene the student left: the lesson's exposure
    /// rule (a fixed exposure is kept when its probe arrives), its spin, no
    /// blend (a blend belongs to the step that chose it), and its probe
    /// asked for (it loads as the model's jobs run: [`crate::model::Model::settle`]).
    pub fn enter(&self, model: &mut crate::model::Model) {
        model.apply(&crate::model::Setting::LessonExposure(self.scene.exposure));
        model.apply(&crate::model::Setting::Spin(self.scene.spin));
        model.apply(&crate::model::Setting::BlendProbe(None));
        model.apply(&crate::model::Setting::Blend(0.0));
        if let Some(probe) = &self.scene.probe {
            model.open_named_probe(probe);
        }
    }

    /// [`Lesson::open`], then waits for its probe and every computation the
    /// scene and `needs` ask for. Fails when the lesson's probe did not load.
    pub fn open_settled(&self, model: &mut crate::model::Model, needs: crate::model::Needs) -> Result<(), String> {
        let seen = model.messages.len();
        self.open(model);
        model.settle(needs, SETTLE_SECONDS)?;
        match &self.scene.probe {
            Some(probe) if model.probe().probe.name != *probe => {
                let why = model.messages.get(seen..).map(|m| m.join("; ")).unwrap_or_default();
                Err(format!("probe '{probe}' did not load: {why}"))
            }
            _ => Ok(()),
        }
    }
}
