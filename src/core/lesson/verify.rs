//! `shlab lessons --verify`: performs every step of every lesson in order,
//! as a student would, and evaluates its checks on the live measurements.
//! A sentence a lesson states and the app does not bear out fails here,
//! and so in CI.
//!
//! Each lesson opens as the app opens it for a first visit (a fresh scene,
//! then the lesson's own `[scene]`); each step moves its controls through
//! [`Model::apply`] and then measures. `changes` and its kin compare with
//! the state before the step. A step that moves a control its lesson hides
//! fails: the student could not do it.

use super::{Claim, Control, Lesson, Op, Trend};
use crate::model::measurements::Measurement;
use crate::model::{Model, Needs, Pixels, Value};
use std::collections::HashMap;
use std::fmt;

/// A pixel channel (0..255) that moved by more than this many levels makes
/// the image count as changed: lavapipe renders one scene bit-identically,
/// and a highlight a few pixels wide in the small verify image must count.
pub const IMAGE_LEVELS: f64 = 2.0;
/// Relative difference above which a number or a list of numbers counts
/// as changed (rounding in f64 stays orders of magnitude below it).
pub const NUMBER_CHANGE: f64 = 1e-9;

/// One check of one step, evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckResult {
    /// The check as written.
    pub check: String,
    /// What was measured (or why nothing could be), to six decimals.
    pub measured: String,
    /// The same as a student reads it, in the measurement's unit:
    /// "nrms 16.2% → 2.4%".
    pub shown: String,
    pub pass: bool,
}

/// One step (or question) of one lesson, performed and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct StepResult {
    pub lesson: String,
    pub file: String,
    /// 1-based; questions are numbered after the steps as "question N".
    pub label: String,
    pub line: usize,
    pub checks: Vec<CheckResult>,
    /// Controls the step moves that its lesson hides.
    pub hidden: Vec<Control>,
    /// Why the step could not be performed (a probe that did not load).
    pub error: Option<String>,
}

impl StepResult {
    pub fn passed(&self) -> bool {
        self.hidden.is_empty() && self.error.is_none() && self.checks.iter().all(|c| c.pass)
    }

    /// How many checks it evaluated.
    pub fn checked(&self) -> usize {
        self.checks.len()
    }
}

impl fmt::Display for StepResult {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.passed() { "PASS" } else { "FAIL" };
        write!(f, "{verdict} {} {} ({}:{})", self.lesson, self.label, self.file, self.line)?;
        for c in &self.checks {
            write!(f, " | {} [{}] {}", c.check, c.measured, if c.pass { "ok" } else { "FAIL" })?;
        }
        if !self.hidden.is_empty() {
            let names: Vec<&str> = self.hidden.iter().map(|c| c.name()).collect();
            write!(f, " | needs the hidden control(s) {}", names.join(", "))?;
        }
        if let Some(e) = &self.error {
            write!(f, " | {e}")?;
        }
        if self.checks.is_empty() && self.hidden.is_empty() && self.error.is_none() {
            write!(f, " | (no checks)")?;
        }
        Ok(())
    }
}

fn show(value: &Value) -> String {
    match value {
        Value::Number(v) => format!("{v:.6}"),
        Value::List(v) => format!("{} values", v.len()),
    }
}

/// How much `after` differs from `before`, and whether that counts as a change.
fn difference(measurement: Measurement, before: &Value, after: &Value) -> (f64, bool) {
    match (before, after) {
        (Value::Number(a), Value::Number(b)) => {
            let d = b - a;
            let scale = a.abs().max(b.abs()).max(1.0);
            (d, d.is_nan() || d.abs() > NUMBER_CHANGE * scale)
        }
        (Value::List(a), Value::List(b)) if measurement == Measurement::Image && a.len() == b.len() => {
            let moved = a.iter().zip(b).filter(|(x, y)| (*x - *y).abs() > IMAGE_LEVELS).count();
            (moved as f64, moved > 0)
        }
        (Value::List(a), Value::List(b)) if measurement != Measurement::Image => {
            // Coefficient lists of two orders: the shorter one's missing
            // bands are zero (order 3's band 3 of irradiance is Â_3 = 0).
            let at = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(0.0);
            let max = (0..a.len().max(b.len())).map(|k| (at(a, k) - at(b, k)).abs()).fold(0.0, f64::max);
            let scale = a.iter().chain(b).map(|x| x.abs()).fold(1.0, f64::max);
            (max, max > NUMBER_CHANGE * scale)
        }
        _ => (f64::INFINITY, true),
    }
}

/// Opens `lesson` as a first visit does ([`Lesson::open`]) and waits for
/// its probe and what its scene computes.
pub fn open(lesson: &Lesson, model: &mut Model) -> Result<(), String> {
    lesson.open_settled(model, Needs::default())
}

/// How `--verify` performs a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// As a student does: its `set`, then its checks.
    Normal,
    /// Its checks with its own `set` left out (the steps before it done
    /// normally, and the step done after its checks, for the next one): a
    /// step that still passes checks nothing about its action.
    SkipSets,
}

/// Performs every step of `lesson` from its opening state, then measures
/// each question's answer.
pub fn run_lesson(lesson: &Lesson, model: &mut Model, pixels: &mut Pixels<'_>) -> Vec<StepResult> {
    run_lesson_as(lesson, model, pixels, Mode::Normal)
}

/// [`run_lesson`] in the given [`Mode`].
pub fn run_lesson_as(lesson: &Lesson, model: &mut Model, pixels: &mut Pixels<'_>, mode: Mode) -> Vec<StepResult> {
    let result = |label: String, line: usize| StepResult {
        lesson: lesson.id.clone(),
        file: lesson.file.clone(),
        label,
        line,
        checks: Vec::new(),
        hidden: Vec::new(),
        error: None,
    };
    if let Err(e) = open(lesson, model) {
        let mut r = result("opening".into(), 1);
        r.error = Some(e);
        return vec![r];
    }
    let mut results = Vec::new();
    // Values measured in the state as it is now (cleared when a step acts).
    let mut now: HashMap<Measurement, Value> = HashMap::new();
    for (i, step) in lesson.steps.iter().enumerate() {
        let mut r = result(format!("step {}", i + 1), step.line);
        r.hidden = step.needs.iter().copied().filter(|c| !lesson.shows(*c)).collect();
        let mut before = HashMap::new();
        for check in step.expect.iter().filter(|c| matches!(c.claim, Claim::Relative(_))) {
            if before.contains_key(&check.measurement) {
                continue;
            }
            let value = match now.get(&check.measurement) {
                Some(v) => Ok(v.clone()),
                None => model.measure(check.measurement, pixels),
            };
            before.insert(check.measurement, value);
        }
        if mode == Mode::Normal {
            if let Err(e) = step.perform(model, Needs::default()) {
                r.error = Some(e);
            }
            now.clear();
        }
        for check in &step.expect {
            let after = match now.get(&check.measurement) {
                Some(v) => Ok(v.clone()),
                None => model.measure(check.measurement, pixels),
            };
            if let Ok(v) = &after {
                now.insert(check.measurement, v.clone());
            }
            r.checks.push(evaluate(check, before.get(&check.measurement), after));
        }
        if mode == Mode::SkipSets {
            if let Err(e) = step.perform(model, Needs::default()) {
                r.error = Some(e);
            }
            now.clear();
        }
        results.push(r);
    }
    for (i, q) in lesson.questions.iter().enumerate() {
        let mut r = result(format!("question {}", i + 1), q.line);
        let (measured, pass) = match model.measure(q.answer, pixels) {
            Ok(Value::Number(v)) if v.is_finite() => (format!("{v:.6}, accepted ±{}", q.tolerance), true),
            Ok(v) => (format!("{} is not a finite number", show(&v)), false),
            Err(e) => (e, false),
        };
        let shown = measured.clone();
        r.checks.push(CheckResult { check: format!("{} is measurable", q.answer), measured, shown, pass });
        results.push(r);
    }
    results
}

/// Evaluates one check on what was measured before and after its step
/// (the lesson panel shows the same verdicts live).
pub fn evaluate(
    check: &super::Check,
    before: Option<&Result<Value, String>>,
    after: Result<Value, String>,
) -> CheckResult {
    let name = check.measurement.name();
    let unit = check.measurement.unit();
    let fail = |measured: String| CheckResult {
        check: check.text.clone(),
        shown: format!("{name}: {measured}"),
        measured,
        pass: false,
    };
    let after = match after {
        Ok(v) => v,
        Err(e) => return fail(e),
    };
    let (measured, shown, pass) = match check.claim {
        Claim::Compare(op, target) => {
            let Value::Number(v) = after else { return fail("a list, not a number".into()) };
            let pass = match op {
                Op::Less => v < target,
                Op::LessOrEqual => v <= target,
                Op::Greater => v > target,
                Op::GreaterOrEqual => v >= target,
                Op::About(tol) => (v - target).abs() <= tol,
            };
            let goal = match op {
                Op::Less => format!("< {}", unit.show(target)),
                Op::LessOrEqual => format!("≤ {}", unit.show(target)),
                Op::Greater => format!("> {}", unit.show(target)),
                Op::GreaterOrEqual => format!("≥ {}", unit.show(target)),
                Op::About(0.0) => format!("= {}", unit.show(target)),
                Op::About(_) => format!("≈ {}", unit.show(target)),
            };
            (format!("{v:.6}"), format!("{name} {} (want {goal})", unit.show(v)), pass)
        }
        Claim::Relative(trend) => {
            let before = match before {
                Some(Ok(b)) => b,
                Some(Err(e)) => return fail(format!("before the step: {e}")),
                None => return fail("nothing measured before the step".into()),
            };
            let (d, changed) = difference(check.measurement, before, &after);
            let least = |l: super::Least| match before {
                Value::Number(b) => l.of(*b),
                Value::List(_) => 0.0,
            };
            let pass = match trend {
                Trend::Changes => changed,
                Trend::Unchanged => !changed,
                Trend::Increases(l) => changed && d > least(l),
                Trend::Decreases(l) => changed && -d > least(l),
            };
            let want = match trend {
                Trend::Changes => "changes".to_string(),
                Trend::Unchanged => "unchanged".to_string(),
                Trend::Increases(super::Least::By(x)) => format!("up by ≥ {}", unit.show(x)),
                Trend::Decreases(super::Least::By(x)) => format!("down by ≥ {}", unit.show(x)),
                Trend::Increases(super::Least::Percent(p)) => format!("up by ≥ {p}%"),
                Trend::Decreases(super::Least::Percent(p)) => format!("down by ≥ {p}%"),
            };
            let (measured, shown) = match (&before, &after) {
                (Value::Number(a), Value::Number(b)) => {
                    (format!("{a:.6} → {b:.6}"), format!("{name} {} → {} ({want})", unit.show(*a), unit.show(*b)))
                }
                _ if check.measurement == Measurement::Image => {
                    let m = format!("{d} channel values moved > {IMAGE_LEVELS} levels");
                    (m.clone(), format!("image: {m} ({want})"))
                }
                _ => (format!("max |Δ| {d:.3e}"), format!("{name}: largest change {d:.3e} ({want})")),
            };
            (measured, shown, pass)
        }
    };
    CheckResult { check: check.text.clone(), measured, shown, pass }
}

/// Every step of every lesson, in order.
pub fn run(lessons: &[Lesson], model: &mut Model, pixels: &mut Pixels<'_>) -> Vec<StepResult> {
    run_as(lessons, model, pixels, Mode::Normal)
}

/// [`run`] in the given [`Mode`].
pub fn run_as(lessons: &[Lesson], model: &mut Model, pixels: &mut Pixels<'_>, mode: Mode) -> Vec<StepResult> {
    lessons.iter().flat_map(|l| run_lesson_as(l, model, pixels, mode)).collect()
}
