//! A lesson's checks as the student sees them: under each step, its checks
//! with the live value ("nrms 16.2% → 2.4%"), turning true as the student
//! does the step by hand. A step is measured against the state when it was
//! shown (when the step before it came true, or the lesson opened); a step
//! done by its button out of order says what differs. Checks of the
//! rendered picture (`image`, `image_mean`, `coverage`) stay in
//! `lessons --verify`, which renders; the panel says so.
//!
//! It never waits: a value is read only once every number it reads is final
//! ([`Model::measure_ready`]), so a frame never blocks on the exact map.

use super::verify::{CheckResult, evaluate};
use super::{Claim, Lesson};
use crate::model::measurements::Measurement;
use crate::model::{Model, Value};
use crate::platform::Timer;
use std::collections::HashMap;

/// Least time between two evaluations: the checks read the model, some
/// (the self-occlusion rays, the delta light's minimum) cost milliseconds.
pub const EVALUATE_EVERY_SECONDS: f64 = 0.25;

/// One check under a step, as last evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum LiveCheck {
    /// Not measured yet (a value it reads is still being computed).
    Waiting(String),
    /// Measured: the verdict, with the value as the student reads it.
    Measured(CheckResult),
    /// A check of the rendered picture: `lessons --verify` holds it.
    InVerify(String),
}

impl LiveCheck {
    pub fn passed(&self) -> bool {
        matches!(self, LiveCheck::Measured(r) if r.pass)
    }
}

/// The live state of one lesson's steps.
#[derive(Debug)]
pub struct Live {
    /// The step being worked on: the first one not done.
    pub current: usize,
    /// The current step's measurements when it was shown.
    baseline: Option<HashMap<Measurement, Value>>,
    /// Each step's checks, as last evaluated.
    pub checks: Vec<Vec<LiveCheck>>,
    /// Whether each step's checks have all come true.
    pub done: Vec<bool>,
    /// What differed when a step was done out of order.
    pub notes: Vec<Option<String>>,
    since: Option<Timer>,
    fingerprint: String,
}

fn waiting(lesson: &Lesson, i: usize) -> Vec<LiveCheck> {
    lesson.steps[i]
        .expect
        .iter()
        .map(|c| {
            if c.measurement.reads_pixels() {
                LiveCheck::InVerify(c.text.clone())
            } else {
                LiveCheck::Waiting(c.text.clone())
            }
        })
        .collect()
}

/// Whether step `i` has a check the panel can measure.
fn watchable(lesson: &Lesson, i: usize) -> bool {
    lesson.steps[i].expect.iter().any(|c| !c.measurement.reads_pixels())
}

impl Live {
    pub fn new(lesson: &Lesson) -> Live {
        let n = lesson.steps.len();
        let mut live = Live {
            current: 0,
            baseline: None,
            checks: (0..n).map(|i| waiting(lesson, i)).collect(),
            done: vec![false; n],
            notes: vec![None; n],
            since: None,
            fingerprint: String::new(),
        };
        live.skip_unwatchable(lesson);
        live
    }

    /// Steps with nothing the panel can measure (a look step, a picture)
    /// are passed over: the next step is the one to watch.
    fn skip_unwatchable(&mut self, lesson: &Lesson) {
        while self.current < lesson.steps.len() && !watchable(lesson, self.current) {
            self.current += 1;
        }
    }

    /// The measurements the current step's trends compare with the state
    /// when it was shown; None while one of them is still being computed.
    fn take_baseline(&self, lesson: &Lesson, model: &mut Model, wait: bool) -> Option<HashMap<Measurement, Value>> {
        let mut baseline = HashMap::new();
        let step = lesson.steps.get(self.current)?;
        for c in step.expect.iter().filter(|c| matches!(c.claim, Claim::Relative(_)) && !c.measurement.reads_pixels()) {
            let value = if wait {
                Some(model.measure(c.measurement, &mut |_, _, _, _| Err("the panel renders no pixels".to_string())))
            } else {
                model.measure_ready(c.measurement)
            };
            match value? {
                Ok(v) => {
                    baseline.insert(c.measurement, v);
                }
                Err(_) => continue,
            }
        }
        Some(baseline)
    }

    /// One frame: takes the current step's baseline once its values are
    /// final, evaluates its checks (at most every [`EVALUATE_EVERY_SECONDS`],
    /// and only when the scene changed), and moves on when they all hold.
    pub fn update(&mut self, lesson: &Lesson, model: &mut Model) {
        if self.current >= lesson.steps.len() || self.done.len() != lesson.steps.len() {
            return;
        }
        if self.baseline.is_none() {
            self.baseline = self.take_baseline(lesson, model, false);
            if self.baseline.is_none() {
                return;
            }
            self.fingerprint.clear();
        }
        let fingerprint = format!("{:?} {:?} {} {:?}", model.scene(), model.probe_id(), model.blend_t(), model.busy());
        if fingerprint == self.fingerprint || self.since.as_ref().is_some_and(|t| t.seconds() < EVALUATE_EVERY_SECONDS)
        {
            return;
        }
        let i = self.current;
        let baseline = self.baseline.clone().unwrap_or_default();
        let mut all_final = true;
        for (k, check) in lesson.steps[i].expect.iter().enumerate() {
            if check.measurement.reads_pixels() {
                continue;
            }
            match model.measure_ready(check.measurement) {
                None => all_final = false,
                Some(after) => {
                    let before = baseline.get(&check.measurement).cloned().map(Ok);
                    self.checks[i][k] = LiveCheck::Measured(evaluate(check, before.as_ref(), after));
                }
            }
        }
        self.since = Some(Timer::start());
        if !all_final {
            return;
        }
        self.fingerprint = fingerprint;
        let measurable = self.checks[i].iter().filter(|c| !matches!(c, LiveCheck::InVerify(_)));
        if measurable.clone().count() > 0 && measurable.into_iter().all(LiveCheck::passed) {
            self.done[i] = true;
            self.current += 1;
            self.baseline = None;
            self.skip_unwatchable(lesson);
        }
    }

    /// Before step `i`'s button does it: it becomes the current step,
    /// measured against the state now (waiting for final values, as a
    /// click may); out of order, its note says what differs.
    pub fn before_button(&mut self, lesson: &Lesson, i: usize, model: &mut Model) {
        if i >= lesson.steps.len() || self.done.len() != lesson.steps.len() {
            return;
        }
        let skipped: Vec<String> = (0..i)
            .filter(|&j| !self.done[j] && !lesson.steps[j].set.is_empty() && watchable(lesson, j))
            .map(|j| {
                let set: Vec<String> = lesson.steps[j].set.iter().map(|s| format!("{s:?}")).collect();
                format!("step {} ({})", j + 1, set.join(", "))
            })
            .collect();
        self.notes[i] = if !skipped.is_empty() {
            Some(format!(
                "done out of order: {} not done first, so the state differs from the lesson's; compared with the state when you pressed it",
                skipped.join("; ")
            ))
        } else if self.done[i] || i < self.current {
            Some("done again: compared with the state when you pressed it".to_string())
        } else {
            None
        };
        self.current = i;
        self.done[i] = false;
        self.checks[i] = waiting(lesson, i);
        self.baseline = self.take_baseline(lesson, model, true);
        self.fingerprint.clear();
        self.since = None;
    }
}
