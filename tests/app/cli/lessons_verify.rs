//! `shlab lessons --verify`: every step of every bundled lesson is performed
//! headlessly (lavapipe for `image`) and its checks hold; a lesson file that
//! states something false fails, naming lesson, step and the measured value;
//! a step that needs a control its lesson hides fails too.

use std::process::Command;

fn shlab(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shlab")).args(args).output().expect("run shlab");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A folder holding one lesson file with `front` as its front matter.
fn lesson_dir(name: &str, front: &str) -> String {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("lessons-verify").join(name);
    std::fs::create_dir_all(&dir).expect("tmp");
    std::fs::write(dir.join("01-claim.md"), format!("+++\n{front}\n+++\nText.\n")).expect("write lesson");
    dir.to_string_lossy().into_owned()
}

/// The issue asks for at least this many checked steps over the bundled lessons.
const MIN_CHECKED_STEPS: usize = 60;

/// Steps that hold only once another branch has landed, each with why.
/// When one of them passes, the test fails and asks for its removal, so the
/// list cannot hide a regression for long.
const PENDING: &[(&str, &str, &str)] = &[];

#[test]
fn every_step_of_every_bundled_lesson_holds() {
    let (ok, out, err) = shlab(&["lessons", "--verify"]);
    let lines: Vec<&str> = out.lines().filter(|l| l.starts_with("PASS ") || l.starts_with("FAIL ")).collect();
    let checked = lines.iter().filter(|l| l.contains(" step ") && l.contains(" [")).count();
    assert!(checked >= MIN_CHECKED_STEPS, "{checked} checked steps, want ≥ {MIN_CHECKED_STEPS}:\n{out}");
    let mut unexpected = Vec::new();
    for (lesson, step, why) in PENDING {
        let prefix = format!(" {lesson} {step} (");
        let line = lines.iter().find(|l| l.contains(&prefix)).unwrap_or_else(|| panic!("no {lesson} {step}:\n{out}"));
        assert!(line.starts_with("FAIL"), "{lesson} {step} passes now ({why}): remove it from PENDING\n{line}");
    }
    for line in lines.iter().filter(|l| l.starts_with("FAIL")) {
        if !PENDING.iter().any(|(lesson, step, _)| line.contains(&format!(" {lesson} {step} ("))) {
            unexpected.push(*line);
        }
    }
    assert!(unexpected.is_empty(), "failing steps:\n{}\n\nstderr:\n{err}", unexpected.join("\n"));
    assert_eq!(ok, PENDING.is_empty(), "exit status follows the failures: {err}");
}

#[test]
fn a_false_claim_fails_naming_lesson_step_and_value() {
    // The generated sun rings at order 2 without a window: min E_L < 0.
    let front = r#"id = "false-claim"
title = "F"
slide = "S"
[scene]
effects = ["sh"]
probe = "generated-sun"
order = 2
window = "none"

[[step]]
say = "Nothing rings here."
expect = ["min_irradiance >= 0"]"#;
    let dir = lesson_dir("false", front);
    let (ok, out, err) = shlab(&["lessons", "--verify", &dir]);
    assert!(!ok, "a false claim must fail: {out}");
    let line = out.lines().find(|l| l.starts_with("FAIL")).unwrap_or_else(|| panic!("no FAIL line:\n{out}\n{err}"));
    assert!(line.contains("false-claim step 1") && line.contains("01-claim.md:11"), "{line}");
    let value = line.split("min_irradiance >= 0 [").nth(1).and_then(|r| r.split(']').next()).expect("value shown");
    let value: f64 = value.parse().unwrap_or_else(|e| panic!("'{value}' ({e}) in {line}"));
    assert!(value < 0.0, "{line}");
    assert!(err.contains("1 failed"), "{err}");
    // The same lesson, true: passes.
    let dir = lesson_dir("true", &front.replace("min_irradiance >= 0", "min_irradiance < 0"));
    let (ok, out, err) = shlab(&["lessons", "--verify", &dir]);
    assert!(ok && out.starts_with("PASS false-claim step 1"), "{out}\n{err}");
}

#[test]
fn a_step_that_needs_a_hidden_control_fails() {
    let front = r#"id = "hidden"
title = "H"
slide = "S"
controls = ["sh"]
[scene]
effects = ["diffuse"]

[[step]]
say = "Switch to the teapot."
set = { mesh = "teapot" }
expect = ["image changes"]"#;
    let dir = lesson_dir("hidden", front);
    let (ok, out, _) = shlab(&["lessons", "--verify", &dir]);
    assert!(!ok, "{out}");
    assert!(out.starts_with("FAIL hidden step 1") && out.contains("hidden control(s) mesh"), "{out}");
}

/// Most steps `--skip-sets` may find passing without their own `set`
/// (the look steps, each explained in its lesson).
const SKIP_SET_PASSES: usize = 3;
/// Lessons other issues are rewriting, not yet held to it: the engines'
/// conventions (issue 25) and the representations (issue 27).
const SKIP_SET_NOT_YET: &[&str] = &["conventions", "beyond-nine-numbers"];

#[test]
fn few_steps_pass_with_their_own_set_left_out() {
    let (_, out, err) = shlab(&["lessons", "--verify", "--skip-sets"]);
    let last = out.lines().last().unwrap_or_default();
    let all: usize = last
        .strip_suffix(" steps still pass")
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("last line '{last}':\n{out}\n{err}"));
    let passing: Vec<&str> = out.lines().filter(|l| l.starts_with("still passes")).collect();
    assert_eq!(passing.len(), all, "{out}");
    let held: Vec<&&str> =
        passing.iter().filter(|l| !SKIP_SET_NOT_YET.iter().any(|id| l.contains(&format!("PASS {id} step")))).collect();
    assert!(held.len() <= SKIP_SET_PASSES, "{} steps pass without their set:\n{out}", held.len());
}
