//! `shlab compare`: its JSON is the library's numbers, its table has a row
//! per representation and probe.

use shlab_core::probe::{LayoutChoice, Probe};
use shlab_core::represent::{self, FitInput};
use shlab_core::{project, reference};
use std::process::Command;

/// JSON prints shortest round-trip decimals; serde_json's parser may land
/// an ulp or two off.
const JSON_ROUND_TRIP: f64 = 4.0 * f64::EPSILON;
/// A small grid keeps the test to a second.
const GRID: (usize, usize) = (64, 32);

fn probe_path() -> String {
    format!("{}/assets/probes/night.exr", repo!())
}

fn shlab(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_shlab")).args(args).output().expect("run shlab");
    assert!(out.status.success(), "shlab {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn compare_json_equals_the_librarys_numbers() {
    let grid = format!("{}x{}", GRID.0, GRID.1);
    let out = shlab(&["compare", &probe_path(), "--grid", &grid, "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let rows = v["rows"].as_array().expect("rows");
    // The library, on the same inputs: the exact map on the grid, an order-4
    // projection (the highest SH row is sh4).
    let bytes = std::fs::read(probe_path()).expect("probe");
    let p = Probe::decode("night.exr", &bytes, LayoutChoice::Auto).expect("decode");
    let exact = reference::exact_irradiance(&p, GRID.0, GRID.1, &|_| {});
    let radiance = project::project(&p, 4);
    let input = FitInput { probe: &p, radiance: &radiance, exact: &exact };
    let lib = represent::measure_all(&represent::registry(), &input, &mut |_, _, _| {});
    assert_eq!(rows.len(), lib.len());
    let close = |got: &serde_json::Value, want: f64, what: &str, name: &str| {
        let got = got.as_f64().unwrap_or_else(|| panic!("{name}: {what} is not a number"));
        assert!(
            (got - want).abs() <= JSON_ROUND_TRIP * want.abs().max(f64::MIN_POSITIVE),
            "{name}: {what} {got} vs {want}"
        );
    };
    for (row, want) in rows.iter().zip(&lib) {
        let name = &want.representation;
        assert_eq!(row["representation"].as_str(), Some(name.as_str()));
        assert_eq!(row["coefficients_per_channel"].as_u64(), Some(want.coefficients_per_channel as u64));
        assert_eq!(row["bytes"].as_u64(), Some(want.bytes as u64));
        assert_eq!(row["cost_per_pixel"].as_u64(), Some(want.cost_per_pixel as u64));
        close(&row["nrms"], want.nrms, "nrms", name);
        close(&row["max_rel"], want.max_rel, "max_rel", name);
        close(&row["negative_share"], want.negative_share, "negative_share", name);
        close(&row["mse_ratio_to_sh2"], want.mse_ratio_to_sh2, "mse_ratio_to_sh2", name);
        assert!(row["fit_seconds"].as_f64().is_some_and(|s| s >= 0.0));
        match want.certified_min {
            Some(m) => close(&row["certified_min"], m, "certified_min", name),
            None => assert!(row["certified_min"].is_null(), "{name}: a certified minimum for a non-polynomial row"),
        }
    }
}

#[test]
fn compare_md_has_a_row_per_representation_and_probe() {
    let out = shlab(&["compare", &probe_path(), &probe_path(), "--grid", "32x16", "--rows", "sh1,zh3,sh6", "--md"]);
    let table: Vec<&str> = out.lines().filter(|l| l.starts_with("| night |")).collect();
    assert_eq!(table.len(), 6, "{out}");
    assert!(table.iter().any(|l| l.contains("| sh6 | 49 |")), "{out}");
    let bad = Command::new(env!("CARGO_BIN_EXE_shlab"))
        .args(["compare", &probe_path(), "--rows", "sh1,nope"])
        .output()
        .expect("run shlab");
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown representation 'nope'"));
}
