//! The command line's options are parsed by clap value parsers: a bad
//! `--size`, `--grid`, `--mesh` or `--effects` is a usage error (exit
//! status 2, clap's "invalid value") before any file is opened, and the
//! JSON printouts are the documented `Serialize` structs.

use std::process::Command;

/// clap's exit status for a usage error; SH Lab's own errors exit with 1.
const USAGE_ERROR: i32 = 2;

fn shlab(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shlab")).args(args).output().expect("run shlab");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A probe path that does not exist: if an option were checked after
/// loading, the error would be about this file instead.
const MISSING: &str = "no-such-probe.exr";

#[test]
fn bad_option_values_are_usage_errors_before_any_file_is_read() {
    let cases: [(&[&str], &str); 7] = [
        (&["irradiance", MISSING, "--order", "2", "--size", "0x5", "--out", "x.exr"], "--size"),
        (&["irradiance", MISSING, "--order", "2", "--size", "64", "--out", "x.exr"], "--size"),
        (&["error", MISSING, "--max-order", "2", "--grid", "64x0"], "--grid"),
        (&["convert", MISSING, "--to", "equirect", "--size", "0", "--out", "x.exr"], "--size"),
        (&["render", "--size", "5000x10", "--out", "x.png"], "--size"),
        (&["render", "--mesh", "cube", "--out", "x.png"], "--mesh"),
        (&["render", "--effects", "diffuse,glow", "--out", "x.png"], "--effects"),
    ];
    for (args, option) in cases {
        let (code, out, err) = shlab(args);
        assert_eq!(code, Some(USAGE_ERROR), "{args:?}: {err}");
        assert!(out.is_empty() && err.contains("invalid value") && err.contains(option), "{args:?}: {err}");
        assert!(!err.contains(MISSING), "{args:?} read the probe before checking {option}: {err}");
    }
    // The same values well-formed get past the parser to the missing file (SH Lab's error, status 1).
    let (code, _, err) = shlab(&["irradiance", MISSING, "--order", "2", "--size", "8x4", "--out", "x.exr"]);
    assert!(code == Some(1) && err.contains(MISSING), "{err}");
}

#[test]
fn json_of_a_preset_leaves_out_the_image_fields() {
    let (code, out, err) = shlab(&["sh", "--preset", "grace-cathedral", "--format", "json"]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}):\n{out}"));
    for field in ["probe", "order", "window", "kind", "frame", "coefficients", "seconds", "matrices"] {
        assert!(v.get(field).is_some(), "{field} missing:\n{out}");
    }
    for field in ["layout", "width", "height", "weights", "rotate"] {
        assert!(v.get(field).is_none(), "{field} present for a preset:\n{out}");
    }
    assert_eq!(v["coefficients"].as_array().map(Vec::len), Some(9), "{out}");
    let (_, rotated, err) = shlab(&["sh", "--preset", "grace-cathedral", "--format", "json", "--rotate", "Y:90"]);
    let v: serde_json::Value = serde_json::from_str(&rotated).unwrap_or_else(|e| panic!("not JSON ({e}): {err}"));
    assert_eq!(v["rotate"], "Y:90", "{rotated}");
}
