//! The `shlab` command line, run as a user runs it.

use std::process::Command;

fn shlab(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shlab")).args(args).output().expect("run shlab");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn probe(name: &str) -> String {
    format!("{}/assets/probes/{name}", repo!())
}

fn tmp(name: &str) -> String {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).expect("tmp");
    dir.join(name).to_string_lossy().into_owned()
}

/// `shlab convert` of a bundled probe; the test fails if it does.
fn convert(name: &str, to: &str, size: &str, out: &str) {
    let (ok, _, err) = shlab(&["convert", &probe(name), "--to", to, "--size", size, "--out", out]);
    assert!(ok, "convert {name} --to {to}: {err}");
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("not JSON ({e}):\n{text}"))
}

/// JSON prints shortest round-trip decimals; serde_json's default parser
/// may land one ulp off.
const JSON_ROUND_TRIP: f64 = 4.0 * f64::EPSILON;

#[test]
fn sh_json_has_the_documented_fields_and_matches_the_library() {
    // The f64 path, so the library's f64 projection is the answer to round-off
    // (the default f32 path is within 1e-6 of it: tests/app/cli/bench.rs).
    let (ok, out, err) = shlab(&["sh", &probe("night.exr"), "--order", "8", "--format", "json", "--sum", "f64"]);
    assert!(ok, "{err}");
    let v = json(&out);
    assert_eq!(v["layout"], "equirect");
    assert_eq!((v["width"].as_u64(), v["height"].as_u64(), v["order"].as_u64()), (Some(1024), Some(512), Some(8)));
    assert_eq!(v["kind"], "radiance");
    assert_eq!(v["window"], "none");
    assert!(v["seconds"].as_f64().is_some_and(|s| s >= 0.0));
    let coeffs = v["coefficients"].as_array().expect("coefficients");
    assert_eq!(coeffs.len(), 81);
    let bytes = std::fs::read(probe("night.exr")).expect("probe");
    let p =
        shlab_core::probe::Probe::decode("night.exr", &bytes, shlab_core::probe::LayoutChoice::Auto).expect("decode");
    let lib = shlab_core::project::project(&p, 8);
    for (k, c) in coeffs.iter().enumerate() {
        for ch in 0..3 {
            let got = c[ch].as_f64().unwrap_or(f64::NAN);
            assert!(
                (got - lib[k][ch]).abs() <= JSON_ROUND_TRIP * lib[k][ch].abs(),
                "k={k} ch={ch}: {got} vs {}",
                lib[k][ch]
            );
        }
    }
    assert_eq!(v["matrices"].as_array().map(|m| m.len()), Some(3));
}

#[test]
fn sh_irradiance_applies_the_clamped_cosine() {
    let (_, radiance, _) = shlab(&["sh", &probe("city.exr"), "--order", "2", "--format", "json"]);
    let (_, irradiance, _) = shlab(&["sh", &probe("city.exr"), "--order", "2", "--format", "json", "--irradiance"]);
    let (l, e) = (json(&radiance), json(&irradiance));
    assert_eq!(e["kind"], "irradiance");
    for k in 0..9 {
        let band = shlab_core::sh::band_and_m(k).0;
        let want = shlab_core::sh::clamped_cosine(band) * l["coefficients"][k][1].as_f64().unwrap_or(f64::NAN);
        let got = e["coefficients"][k][1].as_f64().unwrap_or(f64::NAN);
        assert!((got - want).abs() <= 1e-12 * want.abs().max(1.0), "k={k}: {got} vs {want}");
    }
}

#[test]
fn sh_shader_formats_are_code() {
    let (ok, wgsl, _) = shlab(&["sh", &probe("forest.exr"), "--order", "2", "--format", "wgsl"]);
    assert!(ok);
    assert!(wgsl.contains("array<vec3<f32>, 9>") && wgsl.contains("const SH_M_R: mat4x4<f32>"), "{wgsl}");
    let (ok, glsl, _) = shlab(&["sh", &probe("forest.exr"), "--order", "1", "--format", "glsl", "--irradiance"]);
    assert!(ok);
    assert!(glsl.contains("const vec3 SH_IRRADIANCE[4]") && !glsl.contains("mat4"), "{glsl}");
    let (ok, text, _) = shlab(&["sh", &probe("forest.exr"), "--order", "2", "--window", "hann"]);
    assert!(ok && text.contains("hann(3.000)") && text.contains("M_B"), "{text}");
}

#[test]
fn error_table_covers_every_order_and_falls() {
    let (ok, out, err) = shlab(&["error", &probe("interior.exr"), "--max-order", "4", "--grid", "32x16", "--json"]);
    assert!(ok, "{err}");
    let v = json(&out);
    assert!(v["exact_seconds"].as_f64().is_some_and(|s| s > 0.0));
    let orders = v["orders"].as_array().expect("orders");
    assert_eq!(orders.len(), 5);
    let nrms: Vec<f64> = orders.iter().map(|o| o["nrms"][3].as_f64().unwrap_or(f64::NAN)).collect();
    assert!(nrms[0] > nrms[1] && nrms[1] > nrms[2] && nrms[2] >= nrms[4], "{nrms:?}");
    for o in orders {
        for key in ["nrms", "max_rel", "min_irradiance"] {
            assert_eq!(o[key].as_array().map(|a| a.len()), Some(4), "{key}: R, G, B, mean");
        }
        assert!(o["project_seconds"].as_f64().is_some() && o["eval_seconds"].as_f64().is_some());
    }
    let (ok, table, _) =
        shlab(&["error", &probe("interior.exr"), "--max-order", "2", "--grid", "16x8", "--window", "auto"]);
    assert!(ok && table.contains("nrms %") && table.lines().count() >= 6, "{table}");
}

#[test]
fn irradiance_and_convert_write_files_that_load_back() {
    let out = tmp("irr.exr");
    let (ok, _, err) = shlab(&["irradiance", &probe("sunrise.exr"), "--order", "2", "--size", "32x16", "--out", &out]);
    assert!(ok, "{err}");
    let p = shlab_core::probe::Probe::load(&out, shlab_core::probe::LayoutChoice::Auto).expect("irradiance map loads");
    assert_eq!((p.width(), p.height()), (32, 16));
    let png = tmp("irr-exact.png");
    let (ok, _, err) = shlab(&["irradiance", &probe("sunrise.exr"), "--exact", "--size", "16x8", "--out", &png]);
    assert!(ok, "{err}");
    assert!(image::open(&png).is_ok_and(|i| i.width() == 16));

    for (to, size, dims) in [("angular", "64", (64, 64)), ("vcross", "16", (48, 64)), ("equirect", "32", (64, 32))] {
        let out = tmp(&format!("conv-{to}.exr"));
        convert("night.exr", to, size, &out);
        let p =
            shlab_core::probe::Probe::load(&out, shlab_core::probe::LayoutChoice::Auto).expect("converted probe loads");
        assert_eq!((p.width(), p.height()), dims, "{to}");
    }
}

#[test]
fn bad_input_fails_cleanly_and_names_the_file() {
    let missing = tmp("does-not-exist.exr");
    let (ok, out, err) = shlab(&["sh", &missing, "--order", "2"]);
    assert!(!ok && out.is_empty() && err.contains("does-not-exist.exr"), "{err}");
    let corrupt = tmp("corrupt.exr");
    let bytes = std::fs::read(probe("night.exr")).expect("probe");
    std::fs::write(&corrupt, &bytes[..bytes.len() / 3]).expect("write");
    let (ok, _, err) = shlab(&["error", &corrupt, "--max-order", "2"]);
    assert!(!ok && err.contains("corrupt.exr") && !err.contains("panicked"), "{err}");
    let empty = tmp("empty.hdr");
    std::fs::write(&empty, b"").expect("write");
    let (ok, _, err) = shlab(&["sh", &empty, "--order", "1"]);
    assert!(!ok && err.contains("empty.hdr") && err.contains("empty"), "{err}");
    let (ok, _, err) = shlab(&["sh", &probe("night.exr"), "--order", "2", "--layout", "vcross"]);
    assert!(!ok && err.contains("vcross"), "{err}");
    let (ok, _, err) = shlab(&["error", &probe("night.exr"), "--max-order", "2", "--grid", "0x5"]);
    assert!(!ok && err.contains("0x5"), "{err}");
    let (ok, _, err) = shlab(&["irradiance", &probe("night.exr"), "--order", "2", "--out", &tmp("x.tiff")]);
    assert!(!ok && err.contains("x.tiff"), "{err}");
}

#[test]
fn band_energies_agree_across_layouts_through_the_cli() {
    // The same probe given as equirect, angular map and cross: per-band
    // energies (rotation invariant) agree within resampling error.
    let energies = |path: &str| -> Vec<f64> {
        let (ok, out, err) = shlab(&["sh", path, "--order", "4", "--format", "json"]);
        assert!(ok, "{err}");
        let v = json(&out);
        let c: Vec<[f64; 3]> = v["coefficients"]
            .as_array()
            .expect("coefficients")
            .iter()
            .map(|c| [0, 1, 2].map(|i| c[i].as_f64().unwrap_or(f64::NAN)))
            .collect();
        shlab_core::sh::band_energies(&c).iter().map(|b| b[0] + b[1] + b[2]).collect()
    };
    let base = energies(&probe("city.exr"));
    for (to, size) in [("angular", "1024"), ("vcross", "256")] {
        let out = tmp(&format!("city-{to}.exr"));
        convert("city.exr", to, size, &out);
        let other = energies(&out);
        for l in 0..base.len() {
            let rel = (other[l] - base[l]).abs() / base[0];
            assert!(rel < CLI_ENERGY_TOLERANCE, "{to} band {l}: {} vs {} ({rel:e})", other[l], base[l]);
        }
    }
}

/// Bilinear resampling of a real probe blurs its sun a little: band
/// energies relative to band 0.
const CLI_ENERGY_TOLERANCE: f64 = 1e-2;
