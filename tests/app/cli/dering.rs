//! `shlab error --window auto --json` reports the certified minimum of E_L:
//! never above the true minimum of the coefficients `shlab sh --irradiance`
//! exports for the same probe, order and window (fine-grid evaluation).

use crate::grid_extremes;

use shlab_core::probe::{Layout, Probe};
use shlab_core::sh;
use std::process::Command;

/// The promise: within 10⁻⁹ of max E.
const PROMISE: f64 = 1e-9;

/// JSON prints shortest round-trip decimals; the parser may land an ulp off,
/// and the coefficients are printed, not the bits the CLI used.
const JSON_ROUND_TRIP: f64 = 1e-13;

fn shlab(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_shlab")).args(args).output().expect("run shlab");
    assert!(out.status.success(), "shlab {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn tmp(name: &str) -> String {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-dering");
    std::fs::create_dir_all(&dir).expect("tmp");
    dir.join(name).to_string_lossy().into_owned()
}

fn check(path: &str, max_order: usize) {
    let report =
        shlab(&["error", path, "--max-order", &max_order.to_string(), "--window", "auto", "--grid", "16x8", "--json"]);
    let orders = report["orders"].as_array().expect("orders");
    assert_eq!(orders.len(), max_order + 1);
    for row in orders {
        let order = row["order"].as_u64().expect("order") as usize;
        let exported = shlab(&[
            "sh",
            path,
            "--order",
            &order.to_string(),
            "--window",
            "auto",
            "--irradiance",
            "--format",
            "json",
            "--sum",
            "f64",
        ]);
        assert_eq!(exported["window"], row["window"], "{path} order {order}: same window");
        let coefficients: Vec<[f64; 3]> =
            serde_json::from_value(exported["coefficients"].clone()).expect("coefficients are [r, g, b] triples");
        let (min, max) = grid_extremes::brute_force(&coefficients, 2048, 1024);
        for ch in 0..3 {
            let reported = row["min_irradiance"][ch].as_f64().expect("min_irradiance");
            let tolerance = PROMISE * max[ch] + JSON_ROUND_TRIP * max[ch].abs().max(1.0);
            assert!(
                reported <= min[ch] + tolerance,
                "{path} order {order} ch {ch}: reported {reported} above the fine grid's {}",
                min[ch]
            );
            assert!(reported >= -tolerance, "{path} order {order} ch {ch}: auto is negative ({reported})");
            let d: Vec<f64> = serde_json::from_value(row["min_irradiance_direction"][ch].clone()).expect("direction");
            let at = sh::evaluate(&coefficients, [d[0], d[1], d[2]])[ch];
            assert!((at - reported).abs() <= 1e-9 * max[ch], "{path} order {order}: value is E at its direction");
        }
    }
}

#[test]
fn error_reports_the_certified_minimum_on_bundled_and_hard_probes() {
    for name in ["sunrise.exr", "city.exr"] {
        check(&format!("{}/assets/probes/{name}", repo!()), 8);
    }
    let disc = Probe::sun("disc", 512, [0.3, 0.2, 0.9], 2f64.to_radians(), 1e4, 1.0);
    let path = tmp("disc-2deg.exr");
    shlab_core::probe::write_image(&path, disc.width(), disc.height(), &disc.pixels, 1.0).expect("write");
    check(&path, 8);
    let (w, h) = (256, 128);
    let mut pixels = vec![[0.0f32; 3]; w * h];
    pixels[41 * w + 93] = [1e4, 5e3, 2e3];
    let texel = Probe::from_pixels("texel", Layout::Equirect, w, h, pixels).expect("valid");
    let path = tmp("texel.exr");
    shlab_core::probe::write_image(&path, texel.width(), texel.height(), &texel.pixels, 1.0).expect("write");
    check(&path, 8);
}
