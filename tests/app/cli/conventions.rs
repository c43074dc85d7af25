//! `shlab sh` with --rotate, --preset, --list-presets, every engine
//! --format and --from, as a user runs them.

use shlab_core::probe::{Geometry, Layout, world_to_probe};
use shlab_core::sh::{ShBasis, rotation};
use std::process::Command;

/// The CLI prints JSON f64 exactly; rotation adds round-off of order
/// 1e-15 relative to the largest coefficient of a band.
const ROUND_OFF: f64 = 1e-12;
/// Filament's sh.txt has 15 decimals (cmgen's `%.15f`): after the
/// division by c_k·Â_l/π (≥ 0.02), 5e-16 becomes ≤ 3e-14.
const FILAMENT_DECIMALS: f64 = 1e-13;

fn shlab(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shlab")).args(args).output().expect("run shlab");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn scratch(name: &str) -> String {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_conventions");
    std::fs::create_dir_all(&dir).expect("tmp dir");
    dir.join(name).to_string_lossy().into_owned()
}

fn coefficients(json_text: &str) -> Vec<[f64; 3]> {
    let v: serde_json::Value = serde_json::from_str(json_text).expect("json");
    v["coefficients"]
        .as_array()
        .expect("coefficients")
        .iter()
        .map(|c| [0, 1, 2].map(|i| c[i].as_f64().expect("number")))
        .collect()
}

fn probe(name: &str) -> String {
    format!("{}/assets/probes/{name}", repo!())
}

/// A 64×32 equirect EXR, black but for one texel.
fn hot_texel_probe() -> (String, [f64; 3], f64, f32) {
    let (w, h) = (64, 32);
    let (row, col) = (7, 45);
    let radiance = 512.0f32;
    let mut pixels = vec![[0.0f32; 3]; w * h];
    pixels[row * w + col] = [radiance, radiance, radiance];
    let path = scratch("hot.exr");
    shlab_core::probe::write_image(&path, w, h, &pixels, 1.0).expect("write");
    let g = Geometry::new(Layout::Equirect, w, h);
    (path, g.texel_direction(row, col).expect("direction"), g.texel_solid_angle(row, col), radiance)
}

#[test]
fn rotating_a_hot_texel_by_y90_moves_it_to_r_d() {
    let (path, d, solid_angle, radiance) = hot_texel_probe();
    // The f64 path: round-off (the default f32 path is within 1e-6).
    let (ok, out, err) = shlab(&["sh", &path, "--order", "8", "--rotate", "Y:90", "--format", "json", "--sum", "f64"]);
    assert!(ok, "{err}");
    let got = coefficients(&out);
    // Y:90 is right-handed about world +Y: world +Z goes to world +X.
    let r_world = rotation::axis_angle([0.0, 1.0, 0.0], std::f64::consts::FRAC_PI_2);
    let z_to = rotation::apply(&r_world, [0.0, 0.0, 1.0]);
    assert!((z_to[0] - 1.0).abs() < 1e-15, "{z_to:?}");
    // The texel's probe direction, taken to world, rotated there, and back.
    let rotated = world_to_probe(rotation::apply(&r_world, shlab_core::probe::probe_to_world(d)));
    let y = ShBasis::<f64>::new(8).eval_vec(rotated);
    let scale = radiance as f64 * solid_angle;
    assert_eq!(got.len(), 81);
    for (k, c) in got.iter().enumerate() {
        assert!((c[0] - y[k] * scale).abs() < ROUND_OFF * scale, "k={k}: {} vs {}", c[0], y[k] * scale);
    }
}

#[test]
fn rotations_apply_left_to_right() {
    // X:90,Y:90 equals X:90 then, on its output, Y:90 (through --from physics).
    let p = probe("forest.exr");
    let (ok, both, err) = shlab(&["sh", &p, "--order", "3", "--rotate", "X:90,Y:90", "--format", "json"]);
    assert!(ok, "{err}");
    let (ok, first, err) = shlab(&["sh", &p, "--order", "3", "--rotate", "X:90", "--format", "physics"]);
    assert!(ok, "{err}");
    let file = scratch("first.json");
    std::fs::write(&file, first).expect("write");
    let (ok, second, err) = shlab(&["sh", "--from", "physics", &file, "--rotate", "Y:90", "--format", "json"]);
    assert!(ok, "{err}");
    let (a, b) = (coefficients(&both), coefficients(&second));
    let scale = a[0][0].abs();
    for k in 0..a.len() {
        assert!((a[k][1] - b[k][1]).abs() < ROUND_OFF * scale, "k={k}: {} vs {}", a[k][1], b[k][1]);
    }
    // And the other order differs (rotations do not commute).
    let (_, swapped, _) = shlab(&["sh", &p, "--order", "3", "--rotate", "Y:90,X:90", "--format", "json"]);
    let c = coefficients(&swapped);
    assert!((1..c.len()).any(|k| (c[k][1] - a[k][1]).abs() > 1e-3 * scale));
}

#[test]
fn presets_list_print_and_rotate() {
    let (ok, out, err) = shlab(&["sh", "--list-presets"]);
    assert!(ok, "{err}");
    for id in ["grace-cathedral", "eucalyptus-grove", "st-peters"] {
        assert!(out.contains(id), "{out}");
        let (ok, json, err) = shlab(&["sh", "--preset", id, "--format", "json"]);
        assert!(ok, "{id}: {err}");
        let c = coefficients(&json);
        let table = shlab_core::assets::preset(id).expect("preset").coefficients;
        assert_eq!(c.len(), 9);
        for k in 0..9 {
            for ch in 0..3 {
                // serde_json's default float parser may be one ulp off.
                assert!((c[k][ch] - table[k][ch]).abs() < ROUND_OFF, "{id} k={k}: the probe-frame table");
            }
        }
        // Every format and --irradiance, --order and --rotate work on presets.
        for format in ["text", "json", "wgsl", "glsl", "three", "filament", "babylon", "unity", "physics"] {
            let (ok, out, err) = shlab(&["sh", "--preset", id, "--format", format, "--rotate", "Z:30"]);
            assert!(ok && !out.is_empty(), "{id} {format}: {err}");
        }
        let (ok, e, err) = shlab(&["sh", "--preset", id, "--irradiance", "--order", "4", "--format", "json"]);
        assert!(ok, "{err}");
        let e = coefficients(&e);
        assert_eq!(e.len(), 25, "order 4 pads with zeros");
        assert!((e[0][0] - std::f64::consts::PI * table[0][0]).abs() < ROUND_OFF);
        assert!(e[9..].iter().all(|c| *c == [0.0; 3]));
    }
    let (ok, _, err) = shlab(&["sh", "--preset", "uffizi"]);
    assert!(!ok && err.contains("unknown preset 'uffizi'") && err.contains("grace-cathedral"), "{err}");
}

#[test]
fn every_engine_format_round_trips_through_from() {
    let p = probe("city.exr");
    let (ok, reference, err) = shlab(&["sh", &p, "--order", "2", "--format", "json"]);
    assert!(ok, "{err}");
    let reference = coefficients(&reference);
    for format in ["three", "filament", "babylon", "unity", "physics"] {
        let (ok, text, err) = shlab(&["sh", &p, "--order", "2", "--format", format]);
        assert!(ok, "{format}: {err}");
        let file = scratch(&format!("city.{format}"));
        std::fs::write(&file, &text).expect("write");
        let (ok, back, err) = shlab(&["sh", "--from", format, &file, "--format", "json"]);
        assert!(ok, "{format}: {err}");
        // It says which frame it took the numbers to be in.
        let engine = shlab_core::export::Engine::from_name(format).expect("an engine");
        assert!(err.contains(engine.frame_note()), "{format}: --from names its frame: {err}");
        let back = coefficients(&back);
        let tolerance = if format == "filament" { FILAMENT_DECIMALS } else { ROUND_OFF };
        for k in 0..9 {
            for ch in 0..3 {
                let scale = reference[k][ch].abs().max(1.0);
                assert!(
                    (back[k][ch] - reference[k][ch]).abs() < tolerance * scale,
                    "{format} k={k}: {} vs {}",
                    back[k][ch],
                    reference[k][ch]
                );
            }
        }
        // Read and written again: the same text.
        let (ok, again, err) = shlab(&["sh", "--from", format, &file, "--format", format]);
        assert!(ok, "{err}");
        if format == "filament" {
            assert_eq!(again, text, "{format}");
        } else {
            let numbers = |t: &str| -> Vec<f64> {
                t.split(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | 'e' | 'E' | '+')))
                    .filter_map(|s| s.parse().ok())
                    .collect()
            };
            let (a, b) = (numbers(&text), numbers(&again));
            assert_eq!(a.len(), b.len(), "{format}");
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= ROUND_OFF * x.abs().max(1.0), "{format}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn bad_conventions_input_names_the_file_and_the_problem() {
    let file = scratch("garbage.json");
    std::fs::write(&file, "this is not an SH file").expect("write");
    for format in ["three", "filament", "babylon", "unity", "physics"] {
        let (ok, out, err) = shlab(&["sh", "--from", format, &file]);
        assert!(!ok && out.is_empty(), "{format}");
        assert!(err.contains(&file) && err.contains(format), "{format}: {err}");
    }
    let (ok, _, err) = shlab(&["sh", "--from", "unreal", &file]);
    assert!(!ok && err.contains("unknown format 'unreal'"), "{err}");
    let (ok, _, err) = shlab(&["sh", "--from", "three", &scratch("missing.json")]);
    assert!(!ok && err.contains("missing.json"), "{err}");
    let p = probe("city.exr");
    for bad in ["Q:10", "Y", "Y:ninety", "Y:inf", ""] {
        let (ok, _, err) = shlab(&["sh", &p, "--order", "2", "--rotate", bad]);
        assert!(!ok && err.contains("--rotate"), "{bad}: {err}");
    }
    let (ok, _, err) = shlab(&["sh", &p, "--order", "2", "--format", "three", "--irradiance"]);
    assert!(!ok && err.contains("--irradiance"), "{err}");
    let (ok, _, err) = shlab(&["sh", &p]);
    assert!(!ok && err.contains("--order"), "{err}");
    let (ok, _, err) = shlab(&["sh"]);
    assert!(!ok && err.contains("--preset"), "{err}");
}
