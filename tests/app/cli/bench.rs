//! `shlab bench --quick`: the benchmark runs end to end in seconds and its
//! figures are consistent (each path agrees with its baseline); `shlab sh`
//! takes the fast path by default and `--sum f64` the f64 one.

use std::process::Command;

/// The f32 SIMD path against separable f64, relative to the largest
/// coefficient (the bar).
const F32_VS_F64: f64 = 1e-6;
/// The hierarchy against the brute force at the timed normals (round-off).
const HIERARCHY_VS_BRUTE: f64 = 1e-9;

#[test]
fn bench_quick_prints_every_table_with_consistent_figures() {
    let xdg = std::env::temp_dir().join("shlab-bench-xdg");
    std::fs::create_dir_all(&xdg).expect("temp dir");
    let out = Command::new(env!("CARGO_BIN_EXE_shlab"))
        .args(["bench", "--quick", "--json"])
        .env("XDG_RUNTIME_DIR", &xdg)
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .expect("run shlab bench");
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let machine = json["machine"].as_str().expect("machine line");
    assert!(machine.contains("; 2 threads (rayon)"), "RAYON_NUM_THREADS is honoured: {machine}");
    let projection = json["projection"].as_array().expect("projection rows");
    assert!(!projection.is_empty());
    for row in projection {
        let diff = row["f32_max_relative_difference"].as_f64().expect("difference");
        assert!(diff < F32_VS_F64, "{row}");
        assert!(row["separable_f32_seconds"].as_f64().expect("time") > 0.0);
    }
    let exact = &json["exact"];
    assert!(exact["max_relative_difference"].as_f64().expect("difference") < HIERARCHY_VS_BRUTE, "{exact}");
    assert!(exact["speedup"].as_f64().expect("speed-up") > 0.0);
    assert_eq!(json["decode"].as_array().expect("decode rows").len(), 3);
    assert!(json["frames"].is_object());
    assert!(json["row_transform"].as_array().is_some_and(|r| !r.is_empty()));

    let md = Command::new(env!("CARGO_BIN_EXE_shlab"))
        .args(["bench", "--quick"])
        .env("XDG_RUNTIME_DIR", &xdg)
        .output()
        .expect("run shlab bench");
    let text = String::from_utf8_lossy(&md.stdout);
    for heading in ["## Projection", "## Row transform", "## Exact irradiance", "## Frame time", "## Decode"] {
        assert!(text.contains(heading), "missing {heading} in:\n{text}");
    }
}

/// Runs `shlab sh` on a bundled probe at order 8 as JSON.
fn sh_json(extra: &[&str]) -> serde_json::Value {
    let probe = concat!(repo!(), "/assets/probes/sunrise.exr");
    let out = Command::new(env!("CARGO_BIN_EXE_shlab"))
        .args(["sh", probe, "--order", "8", "--format", "json"])
        .args(extra)
        .output()
        .expect("run shlab sh");
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn sh_defaults_to_the_fast_path_and_sum_f64_forces_the_f64_one() {
    let coefficients = |v: &serde_json::Value| -> Vec<f64> {
        let rows = v["coefficients"].as_array().expect("coefficients");
        rows.iter().flat_map(|c| c.as_array().expect("rgb").iter().map(|x| x.as_f64().expect("number"))).collect()
    };
    let fast = sh_json(&[]);
    let f64_path = sh_json(&["--sum", "f64"]);
    let (a, b) = (coefficients(&fast), coefficients(&f64_path));
    assert_eq!(a.len(), 81 * 3);
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale;
    assert!(worst < F32_VS_F64, "fast vs f64: {worst:e}");
    // Not bit-identical: the default really is the f32 path.
    assert!(a != b, "the default took the f64 path");
    for v in [&fast, &f64_path] {
        assert!(v["seconds"].as_f64().expect("seconds") > 0.0, "the projection is timed");
    }
}
