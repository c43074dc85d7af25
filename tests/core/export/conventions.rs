//! Every exported convention, pinned by a known answer: one directional
//! light along each world axis (and a few general directions) is exported,
//! then evaluated with that engine's own evaluation formula, re-implemented
//! here from the engine's source (linked at each), and must give SH Lab's
//! irradiance E(n) (or E(n)/π where the engine's shader returns the diffuse
//! colour) at 26 world normals.

use shlab_core::export::{self, Engine};
use shlab_core::probe::{Geometry, Layout, world_to_probe};
use shlab_core::sh::{self, rotation};
use std::f64::consts::PI;

/// Engine evaluation against SH Lab's E(n) for a light of unit power:
/// E is at most ~1.06, and every export is printed with ≥ 15 significant
/// digits, so only round-off separates them.
const KNOWN_ANSWER_TOLERANCE: f64 = 1e-6;
/// three.js's `getIrradianceAt` hard-codes the paper's six-decimal
/// constants (2·0.511664 is 1.3e-6 above 2·Â_1·sqrt(3/4π), 0.743125 is
/// 1.2e-6 above 3·Â_2·sqrt(5/16π)); with them, E differs from the exact
/// E by up to ~1.5e-6 for a unit-power light.
const THREE_PRINTED_CONSTANTS_TOLERANCE: f64 = 3e-6;
/// write → read must give the coefficients back: JSON prints f64 exactly;
/// the frame maps and scales add a few ulps.
const ROUND_TRIP_TOLERANCE: f64 = 1e-13;
/// Filament's sh.txt prints fixed 15 decimals (cmgen's `%.15f`).
const FILAMENT_PRINT_TOLERANCE: f64 = 1e-14;

/// The 26 directions of a 3×3×3 grid around the origin, normalised.
fn normals() -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for x in -1..=1 {
        for y in -1..=1 {
            for z in -1..=1 {
                if (x, y, z) != (0, 0, 0) {
                    out.push(unit([x as f64, y as f64, z as f64]));
                }
            }
        }
    }
    assert_eq!(out.len(), 26);
    out
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|c| c / n)
}

/// World directions of the test lights: each axis, both ways, and three
/// general ones.
fn lights() -> Vec<[f64; 3]> {
    let mut out =
        vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
    out.extend([unit([1.0, 2.0, 3.0]), unit([-0.3, 0.5, -0.8]), unit([0.9, -0.7, 0.2])]);
    out
}

/// SH Lab's radiance coefficients (probe frame, order 2) of a directional
/// light of unit power from world direction `s`, with colour (1, ½, ¼).
fn light_coefficients(s: [f64; 3]) -> Vec<[f64; 3]> {
    let y = sh::ShBasis::<f64>::new(2).eval_vec(world_to_probe(s));
    y.iter().map(|v| [*v, 0.5 * v, 0.25 * v]).collect()
}

/// SH Lab's irradiance E(n) at world normal n, order 2, no window.
fn shlab_irradiance(radiance: &[[f64; 3]], n_world: [f64; 3]) -> [f64; 3] {
    let e = sh::irradiance_coefficients(radiance, 2, &sh::Window::None);
    sh::evaluate(&e, world_to_probe(n_world))
}

fn assert_close(engine: &str, light: [f64; 3], n: [f64; 3], got: [f64; 3], want: [f64; 3], tolerance: f64) {
    for ch in 0..3 {
        assert!(
            (got[ch] - want[ch]).abs() < tolerance,
            "{engine}: light {light:?}, normal {n:?}, channel {ch}: engine {} vs SH Lab {}",
            got[ch],
            want[ch]
        );
    }
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).expect("valid JSON")
}

fn vec3(v: &serde_json::Value) -> [f64; 3] {
    [0, 1, 2].map(|i| v[i].as_f64().expect("number"))
}

/// Each engine's frame from SH Lab's world, written out here once more
/// (the documented table, docs/conventions.md), so the known-answer tests
/// do not read the map they test from the code under test.
fn three_frame(n: [f64; 3]) -> [f64; 3] {
    [-n[2], n[1], n[0]]
}
fn filament_frame(n: [f64; 3]) -> [f64; 3] {
    [-n[0], n[1], -n[2]]
}
/// Babylon: left-handed, (x, y, z) = (X, Y, −Z)_world.
fn left_handed(n: [f64; 3]) -> [f64; 3] {
    [n[0], n[1], -n[2]]
}
/// Unity: left-handed, (x, y, z) = (−Z, Y, −X)_world.
fn unity_frame(n: [f64; 3]) -> [f64; 3] {
    [-n[2], n[1], -n[0]]
}

/// Where a direction in an engine's frame is in the panorama, as a
/// fraction of its width, by that engine's own lookup (re-implemented from
/// its source): what its background shows there.
fn engine_column(e: Engine, d: [f64; 3]) -> f64 {
    let [x, _, z] = d;
    let wrap = |u: f64| u.rem_euclid(1.0);
    match e {
        // three.js common.glsl.js `equirectUv`: u = atan(dir.z, dir.x)·(1/2π) + 0.5.
        Engine::Three => wrap(z.atan2(x) / (2.0 * PI) + 0.5),
        // libs/ibl CubemapUtils.cpp `equirectangularToCubemap`: xf =
        // atan2(s.x, s.z)/π, column (xf + 1)/2·(W−1), read at the texel
        // that cmgen's default `mirrorCubemap` moved here from (−x, y, z).
        Engine::Filament => wrap(((-x).atan2(z) / PI + 1.0) / 2.0),
        // Skybox-Panoramic.shader `ToRadialCoords`: u = 0.5 − atan2(z, x)/2π.
        Engine::Unity => wrap(0.5 - z.atan2(x) / (2.0 * PI)),
        // Babylon's PanoramaToCubeMapTools + CubeMapToSphericalPolynomialTools
        // face table are run by web/test/engines-test.mjs; the table says
        // centre → +Z, ¾ → +X, i.e. u = atan2(x, z)/2π + 0.5.
        Engine::Babylon => wrap(x.atan2(z) / (2.0 * PI) + 0.5),
        Engine::Physics => unreachable!("no panorama lookup"),
    }
}

#[test]
fn the_frame_maps_are_the_documented_ones() {
    let m = rotation::matrix_of(world_to_probe);
    assert_eq!(m, export::WORLD_TO_PROBE, "export's world → probe is probe::world_to_probe");
    // Up in every engine's frame is world +Y (probe +z); physics keeps the probe frame.
    let up_probe = [0.0, 0.0, 1.0];
    for e in [Engine::Three, Engine::Filament, Engine::Babylon, Engine::Unity] {
        assert_eq!(rotation::apply(&e.probe_to_frame(), up_probe), [0.0, 1.0, 0.0], "{e:?}: up is +y");
    }
    assert_eq!(Engine::Physics.probe_to_frame(), rotation::IDENTITY);
    // The panorama's centre column (world −Z) and ¾ column (world +X) in
    // each engine's frame: the table of docs/conventions.md.
    let centre = world_to_probe([0.0, 0.0, -1.0]);
    let three_quarter = world_to_probe([1.0, 0.0, 0.0]);
    let table = [
        (Engine::Three, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        (Engine::Filament, [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]),
        (Engine::Babylon, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        (Engine::Unity, [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
    ];
    for (e, c, q) in table {
        assert_eq!(rotation::apply(&e.probe_to_frame(), centre), c, "{e:?}: the panorama's centre");
        assert_eq!(rotation::apply(&e.probe_to_frame(), three_quarter), q, "{e:?}: its ¾ column");
    }
    type ToFrame = fn([f64; 3]) -> [f64; 3];
    let frames: [(Engine, ToFrame); 4] = [
        (Engine::Three, three_frame),
        (Engine::Filament, filament_frame),
        (Engine::Babylon, left_handed),
        (Engine::Unity, unity_frame),
    ];
    for (e, f) in frames {
        assert_eq!(rotation::apply(&e.probe_to_frame(), world_to_probe([0.6, 0.0, 0.8])), f([0.6, 0.0, 0.8]), "{e:?}");
        assert_eq!(
            rotation::apply(&e.probe_to_frame(), world_to_probe([0.0, 0.8, -0.6])),
            f([0.0, 0.8, -0.6]),
            "{e:?}"
        );
    }
}

/// Every texel column of SH Lab's equirect panorama, taken into an engine's
/// frame, is the column that engine's own panorama lookup reads there: the
/// engine shows the picture where the exported light says it is.
#[test]
fn each_engine_reads_the_panorama_where_its_frame_says() {
    /// The engines' lookups differ from SH Lab's texel centres by at most
    /// half a texel (Filament scales columns by W−1, not W): 1.5/W covers it.
    const COLUMN_TOLERANCE: f64 = 1.5 / 64.0;
    let g = Geometry::new(Layout::Equirect, 64, 32);
    for e in [Engine::Three, Engine::Filament, Engine::Babylon, Engine::Unity] {
        for col in 0..64 {
            let d = g.texel_direction(10, col).expect("every equirect texel looks somewhere");
            let u = engine_column(e, rotation::apply(&e.probe_to_frame(), d));
            let want = (col as f64 + 0.5) / 64.0;
            let off = (u - want).abs().min(1.0 - (u - want).abs());
            assert!(off < COLUMN_TOLERANCE, "{e:?}: column {col} is read at {u} of the width, not {want}");
        }
    }
}

/// three.js `SphericalHarmonics3.getIrradianceAt`, as in
/// https://github.com/mrdoob/three.js/blob/dev/src/math/SphericalHarmonics3.js
/// with its constants given (exact: derived as the source's comments say).
fn three_irradiance(coeff: &[[f64; 3]; 9], n: [f64; 3], constants: [f64; 5]) -> [f64; 3] {
    let [x, y, z] = n;
    let [c0, c1, c2, c3, c4] = constants; // 0.886227, 0.511664, 0.429043, 0.743125, 0.247708
    let terms = [
        c0,
        2.0 * c1 * y,
        2.0 * c1 * z,
        2.0 * c1 * x,
        2.0 * c2 * x * y,
        2.0 * c2 * y * z,
        c3 * z * z - c4,
        2.0 * c2 * x * z,
        c2 * (x * x - y * y),
    ];
    let mut out = [0.0; 3];
    for k in 0..9 {
        for ch in 0..3 {
            out[ch] += coeff[k][ch] * terms[k];
        }
    }
    out
}

#[test]
fn three_get_irradiance_at_gives_shlab_irradiance() {
    // The source's comments: π·0.282095, (2π/3)·0.488603, (π/4)·1.092548,
    // (π/4)·0.315392·3, (π/4)·0.315392: Â_l times SH Lab's basis constants.
    // three writes 2·c1·y, so c1 = (2π/3)·0.488603/2.
    let exact = [
        PI * export::basis_constant(0),
        PI / 3.0 * export::basis_constant(1),
        PI / 4.0 * export::basis_constant(4) / 2.0,
        PI / 4.0 * export::basis_constant(6) * 3.0,
        PI / 4.0 * export::basis_constant(6),
    ];
    // 2·c2·xy = (π/4)·1.092548·xy, so c2 = (π/4)·1.092548/2 = 0.429043.
    let printed = [0.886227, 0.511664, 0.429043, 0.743125, 0.247708];
    for s in lights() {
        let text = Engine::Three.write(&light_coefficients(s));
        let array = json(&text);
        let a: Vec<f64> = array.as_array().expect("an array").iter().map(|v| v.as_f64().expect("number")).collect();
        assert_eq!(a.len(), 27, "fromArray reads 27 numbers");
        // fromArray: coefficient i is a[3i..3i+3].
        let coeff: [[f64; 3]; 9] = std::array::from_fn(|i| [a[3 * i], a[3 * i + 1], a[3 * i + 2]]);
        for n in normals() {
            let want = shlab_irradiance(&light_coefficients(s), n);
            // three's frame: SH Lab's world turned −90° about y.
            let t = three_frame(n);
            assert_close("three", s, n, three_irradiance(&coeff, t, exact), want, KNOWN_ANSWER_TOLERANCE);
            assert_close(
                "three (printed constants)",
                s,
                n,
                three_irradiance(&coeff, t, printed),
                want,
                THREE_PRINTED_CONSTANTS_TOLERANCE,
            );
        }
    }
}

/// Filament's `Irradiance_SphericalHarmonics(n)` on cmgen's pre-scaled
/// sh.txt: https://github.com/google/filament/blob/main/shaders/src/light_indirect.fs
/// (sh from libs/ibl/src/CubemapSH.cpp `computeIrradianceSH3Bands`,
/// printed by tools/cmgen/src/cmgen.cpp `outputSh`).
#[test]
fn filament_shader_gives_irradiance_over_pi() {
    for s in lights() {
        let text = Engine::Filament.write(&light_coefficients(s));
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 9);
        assert!(lines[0].ends_with("// L00, irradiance, pre-scaled base"), "{}", lines[0]);
        assert!(lines[1].contains("// L1-1,"), "{}", lines[1]);
        let sh: Vec<[f64; 3]> = lines
            .iter()
            .map(|l| {
                let inner = l.split(')').next().expect("(").trim_start_matches('(');
                let v: Vec<f64> = inner.split(',').map(|x| x.trim().parse().expect("number")).collect();
                [v[0], v[1], v[2]]
            })
            .collect();
        for n in normals() {
            // Filament's frame: SH Lab's world turned 180° about y.
            let [x, y, z] = filament_frame(n);
            let p = [1.0, y, z, x, y * x, y * z, 3.0 * z * z - 1.0, z * x, x * x - y * y];
            let mut got = [0.0; 3];
            for k in 0..9 {
                for ch in 0..3 {
                    got[ch] += sh[k][ch] * p[k];
                }
            }
            let got = got.map(|v: f64| v.max(0.0));
            let want = shlab_irradiance(&light_coefficients(s), n).map(|e| (e / PI).max(0.0));
            assert_close("filament", s, n, got, want, KNOWN_ANSWER_TOLERANCE);
        }
    }
}

/// Babylon: raw fields → `convertIncidentRadianceToIrradiance`,
/// `convertIrradianceToLambertianRadiance`, `preScaleForRendering`
/// (packages/dev/core/src/Maths/sphericalPolynomial.pure.ts), then
/// `computeEnvironmentIrradiance` (Shaders/ShadersInclude/harmonicsFunctions.fx):
/// https://github.com/BabylonJS/Babylon.js
#[test]
fn babylon_environment_irradiance_gives_irradiance_over_pi() {
    const FIELDS: [&str; 9] = ["l00", "l1_1", "l10", "l11", "l2_2", "l2_1", "l20", "l21", "l22"];
    let ylm = [
        (1.0 / (4.0 * PI)).sqrt(),
        -(3.0 / (4.0 * PI)).sqrt(),
        (3.0 / (4.0 * PI)).sqrt(),
        -(3.0 / (4.0 * PI)).sqrt(),
        (15.0 / (4.0 * PI)).sqrt(),
        -(15.0 / (4.0 * PI)).sqrt(),
        (5.0 / (16.0 * PI)).sqrt(),
        -(15.0 / (4.0 * PI)).sqrt(),
        (15.0 / (16.0 * PI)).sqrt(),
    ];
    let kernel = [PI, 2.0 * PI / 3.0, 2.0 * PI / 3.0, 2.0 * PI / 3.0, PI / 4.0, PI / 4.0, PI / 4.0, PI / 4.0, PI / 4.0];
    for s in lights() {
        let v = json(&Engine::Babylon.write(&light_coefficients(s)));
        assert_eq!(v["preScaled"], false);
        let pre: Vec<[f64; 3]> =
            FIELDS.iter().enumerate().map(|(k, f)| vec3(&v[*f]).map(|c| c * kernel[k] / PI * ylm[k])).collect();
        for n in normals() {
            let [x, y, z] = left_handed(n);
            let p = [1.0, y, z, x, y * x, y * z, 3.0 * z * z - 1.0, z * x, x * x - y * y];
            let mut got = [0.0; 3];
            for k in 0..9 {
                for ch in 0..3 {
                    got[ch] += pre[k][ch] * p[k];
                }
            }
            let want = shlab_irradiance(&light_coefficients(s), n).map(|e| e / PI);
            assert_close("babylon", s, n, got, want, KNOWN_ANSWER_TOLERANCE);
        }
        // Babylon's own projection, `addLight(direction, color, 1)` with its
        // signed basis in its frame, gives the raw fields directly.
        let d = left_handed(s);
        let p = [
            1.0,
            d[1],
            d[2],
            d[0],
            d[0] * d[1],
            d[1] * d[2],
            3.0 * d[2] * d[2] - 1.0,
            d[0] * d[2],
            d[0] * d[0] - d[1] * d[1],
        ];
        for (k, f) in FIELDS.iter().enumerate() {
            let want = ylm[k] * p[k];
            assert!(
                (vec3(&v[*f])[0] - want).abs() < KNOWN_ANSWER_TOLERANCE,
                "babylon addLight {f}: {} vs {want}",
                vec3(&v[*f])[0]
            );
        }
    }
}

/// Unity's `ShadeSH9(n)` = `SHEvalLinearL0L1` + `SHEvalLinearL2` from the
/// built-in shaders' UnityCG.cginc, on the unity_SH* vectors, packed from
/// the [3][9] array as Unity does (see src/export/unity.rs for sources).
#[test]
fn unity_shade_sh9_gives_irradiance_over_pi() {
    for s in lights() {
        let v = json(&Engine::Unity.write(&light_coefficients(s)));
        let get4 = |name: &str| -> [f64; 4] { [0, 1, 2, 3].map(|i| v[name][i].as_f64().expect("number")) };
        let (a, b) = (
            [get4("unity_SHAr"), get4("unity_SHAg"), get4("unity_SHAb")],
            [get4("unity_SHBr"), get4("unity_SHBg"), get4("unity_SHBb")],
        );
        let c = get4("unity_SHC");
        // The packing from SphericalHarmonicsL2 sh[channel][k].
        let sh = &v["SphericalHarmonicsL2"];
        for ch in 0..3 {
            let s_ = |k: usize| sh[ch][k].as_f64().expect("number");
            // serde_json's default float parser may be one ulp off.
            let same = |p: [f64; 4], q: [f64; 4]| (0..4).all(|i| (p[i] - q[i]).abs() < ROUND_TRIP_TOLERANCE);
            assert!(same(a[ch], [s_(3), s_(1), s_(2), s_(0) - s_(6)]), "unity_SHA packing");
            assert!(same(b[ch], [s_(4), s_(5), 3.0 * s_(6), s_(7)]), "unity_SHB packing");
            assert!((c[ch] - s_(8)).abs() < ROUND_TRIP_TOLERANCE, "unity_SHC packing");
        }
        for n in normals() {
            let [x, y, z] = unity_frame(n);
            let n4 = [x, y, z, 1.0];
            let vb = [x * y, y * z, z * z, z * x]; // normal.xyzz * normal.yzzx
            let vc = x * x - y * y;
            let dot = |p: [f64; 4], q: [f64; 4]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3];
            let got: [f64; 3] = std::array::from_fn(|ch| dot(a[ch], n4) + dot(b[ch], vb) + c[ch] * vc);
            let want = shlab_irradiance(&light_coefficients(s), n).map(|e| e / PI);
            assert_close("unity", s, n, got, want, KNOWN_ANSWER_TOLERANCE);
        }
    }
}

/// Complex Y_l^m with the Condon–Shortley phase for l ≤ 2, from the
/// textbook table (e.g. Jackson, Classical Electrodynamics, §3.6), as
/// (re, im) at probe-frame direction d.
fn complex_y(l: usize, m: i32, d: [f64; 3]) -> (f64, f64) {
    let [x, y, z] = d;
    let positive = |m: i32| -> (f64, f64) {
        match (l, m) {
            (0, 0) => (0.5 / PI.sqrt(), 0.0),
            (1, 0) => ((3.0 / (4.0 * PI)).sqrt() * z, 0.0),
            // −sqrt(3/8π) sinθ e^{iφ} = −sqrt(3/8π) (x + iy)
            (1, 1) => (-(3.0 / (8.0 * PI)).sqrt() * x, -(3.0 / (8.0 * PI)).sqrt() * y),
            (2, 0) => ((5.0 / (16.0 * PI)).sqrt() * (3.0 * z * z - 1.0), 0.0),
            // −sqrt(15/8π) sinθ cosθ e^{iφ} = −sqrt(15/8π) z (x + iy)
            (2, 1) => (-(15.0 / (8.0 * PI)).sqrt() * z * x, -(15.0 / (8.0 * PI)).sqrt() * z * y),
            // ¼ sqrt(15/2π) sin²θ e^{2iφ} = ¼ sqrt(15/2π) (x + iy)²
            (2, 2) => {
                (0.25 * (15.0 / (2.0 * PI)).sqrt() * (x * x - y * y), 0.25 * (15.0 / (2.0 * PI)).sqrt() * 2.0 * x * y)
            }
            _ => unreachable!("l ≤ 2"),
        }
    };
    if m >= 0 {
        positive(m)
    } else {
        // Y_l^{−m} = (−1)^m conj(Y_l^m)
        let (re, im) = positive(-m);
        let sign = if m.rem_euclid(2) == 1 { -1.0 } else { 1.0 };
        (sign * re, -sign * im)
    }
}

#[test]
fn physics_complex_and_real_condon_shortley_give_shlab_irradiance() {
    for s in lights() {
        let v = json(&Engine::Physics.write(&light_coefficients(s)));
        let complex = v["complex"].as_array().expect("complex");
        let real = v["real"].as_array().expect("real");
        assert_eq!(complex.len(), 9);
        for n in normals() {
            let d = world_to_probe(n);
            let mut got_complex = [0.0; 3];
            let mut imaginary = [0.0f64; 3];
            let mut got_real = [0.0; 3];
            // Real SH with the Condon–Shortley phase (google/spherical-harmonics'
            // hard-coded table): −y, z, −x; xy, −yz, 3z²−1, −xz, x²−y².
            let [x, y, z] = d;
            let cs = [1.0, -y, z, -x, x * y, -y * z, 3.0 * z * z - 1.0, -x * z, x * x - y * y];
            for (k, entry) in complex.iter().enumerate() {
                let l = entry["l"].as_u64().expect("l") as usize;
                let m = entry["m"].as_i64().expect("m") as i32;
                assert_eq!(sh::index(l, m), k, "l-major order");
                let a = sh::clamped_cosine(l);
                let (yr, yi) = complex_y(l, m, d);
                let (re, im) = (vec3(&entry["re"]), vec3(&entry["im"]));
                let r = vec3(&real[k]);
                for ch in 0..3 {
                    got_complex[ch] += a * (re[ch] * yr - im[ch] * yi);
                    imaginary[ch] += a * (re[ch] * yi + im[ch] * yr);
                    got_real[ch] += a * r[ch] * export::basis_constant(k) * cs[k];
                }
            }
            let want = shlab_irradiance(&light_coefficients(s), n);
            assert_close("physics (complex)", s, n, got_complex, want, KNOWN_ANSWER_TOLERANCE);
            assert!(imaginary.iter().all(|i| i.abs() < KNOWN_ANSWER_TOLERANCE), "a real function: {imaginary:?}");
            assert_close("physics (real, Condon–Shortley)", s, n, got_real, want, KNOWN_ANSWER_TOLERANCE);
        }
    }
}

#[test]
fn every_engine_reads_back_what_it_writes() {
    let coefficients: Vec<[f64; 3]> =
        (0..9).map(|k| [0.3 + 0.1 * k as f64, -0.2 * (k as f64).sin(), 0.05 * k as f64 - 0.2]).collect();
    for e in Engine::ALL {
        let text = e.write(&coefficients);
        let back = e.read(&text).unwrap_or_else(|err| panic!("{e:?}: {err}"));
        assert_eq!(back.len(), 9, "{e:?}");
        let tolerance = if e == Engine::Filament { FILAMENT_PRINT_TOLERANCE * 1e3 } else { ROUND_TRIP_TOLERANCE };
        for k in 0..9 {
            for ch in 0..3 {
                assert!(
                    (back[k][ch] - coefficients[k][ch]).abs() < tolerance,
                    "{e:?} k={k}: {} vs {}",
                    back[k][ch],
                    coefficients[k][ch]
                );
            }
        }
        // And writing what was read gives the same numbers again.
        let again = e.write(&back);
        if e == Engine::Filament {
            assert_eq!(again, text, "filament's fixed 15 decimals are stable");
        }
    }
    // Physics keeps any order.
    let high: Vec<[f64; 3]> = (0..sh::coefficient_count(6)).map(|k| [(k as f64 * 0.37).cos(), 0.1, -0.3]).collect();
    let back = Engine::Physics.read(&Engine::Physics.write(&high)).expect("physics");
    assert_eq!(back.len(), high.len());
    for k in 0..high.len() {
        assert!((back[k][0] - high[k][0]).abs() < ROUND_TRIP_TOLERANCE);
    }
}

#[test]
fn babylon_pre_scaled_and_physics_complex_only_are_read_too() {
    let coefficients = light_coefficients(unit([0.2, 0.9, -0.4]));
    // Babylon pre-scaled: the fields times kernel/π × signed constant.
    let raw = json(&Engine::Babylon.write(&coefficients));
    const FIELDS: [&str; 9] = ["l00", "l1_1", "l10", "l11", "l2_2", "l2_1", "l20", "l21", "l22"];
    let mut pre = serde_json::Map::new();
    pre.insert("preScaled".into(), serde_json::Value::Bool(true));
    for (k, f) in FIELDS.iter().enumerate() {
        let scale = export::condon_shortley(k) * export::basis_constant(k) * export::lambert_factor(k);
        pre.insert((*f).into(), serde_json::json!(vec3(&raw[*f]).map(|v| v * scale)));
    }
    let back = Engine::Babylon.read(&serde_json::Value::Object(pre).to_string()).expect("pre-scaled");
    for k in 0..9 {
        assert!((back[k][0] - coefficients[k][0]).abs() < ROUND_TRIP_TOLERANCE, "k={k}");
    }
    // Physics from its complex list alone.
    let mut v = json(&Engine::Physics.write(&coefficients));
    v.as_object_mut().expect("object").remove("real");
    let back = Engine::Physics.read(&v.to_string()).expect("complex only");
    for k in 0..9 {
        assert!((back[k][1] - coefficients[k][1]).abs() < ROUND_TRIP_TOLERANCE, "k={k}");
    }
}

#[test]
fn bad_engine_input_is_an_error_not_a_panic() {
    for e in Engine::ALL {
        for text in ["", "not json", "[1, 2, 3]", "{\"l00\": 1}", "{}"] {
            assert!(e.read(text).is_err(), "{e:?} accepted {text:?}");
        }
    }
    let e = Engine::Three.read("[1, 2]").expect_err("short");
    assert!(e.contains("27"), "{e}");
}
