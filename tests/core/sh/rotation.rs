//! Rotation of real SH coefficients (`sh::rotation`): each band's block is
//! orthogonal, a representation (D(A)·D(B) = D(AB)), matches the closed
//! forms about z and in band 1, moves a hot texel exactly where the
//! rotation sends it, agrees with projecting a rotated probe, and keeps
//! every band's energy.

use shlab_core::probe::{Geometry, Layout, Probe};
use shlab_core::project;
use shlab_core::sh::rotation::{self, Matrix3, ShRotation};
use shlab_core::sh::{self, ShBasis, band_and_m, coefficient_count, index};
use std::f64::consts::PI;

/// The highest order the issue asks every test to hold at.
const MAX_ORDER: usize = 16;
/// RᵀR = I per block in f64 at l = 16: the recurrence's round-off grows
/// slowly with l (measured ~1e-14 at l = 16).
const ORTHOGONALITY_TOLERANCE: f64 = 1e-12;
/// D(A)·D(B) against D(AB), and closed forms, in f64 to l = 16: a few
/// hundred products of unit-size entries.
const IDENTITY_TOLERANCE: f64 = 1e-12;
/// f32 blocks against f64: one rounding of each entry (6e-8) and an f32
/// sum of up to 33 products.
const F32_TOLERANCE: f64 = 2e-6;
/// A hot texel rotated against Y_lm(R·d)·L·Δω, relative to its band's
/// largest coefficient: f64 round-off only.
const HOT_TEXEL_TOLERANCE: f64 = 1e-12;
/// Rotated projection against projection of the rotated probe, relative
/// to L00, for a smooth environment resampled bilinearly at 512×256: the
/// resampling error of a band-limited map at that resolution.
const RESAMPLING_TOLERANCE: f64 = 2e-3;
/// Band energy before and after, relative: round-off only.
const ENERGY_TOLERANCE: f64 = 1e-12;

/// A few rotations that are not special: generic axes and angles.
fn rotations() -> Vec<Matrix3> {
    vec![
        rotation::axis_angle([0.3, -0.5, 0.8], 1.1),
        rotation::axis_angle([1.0, 2.0, 3.0], -2.4),
        rotation::axis_angle([-0.7, 0.1, 0.2], 0.37),
        rotation::multiply(
            &rotation::axis_angle([0.0, 1.0, 0.0], PI / 2.0),
            &rotation::axis_angle([1.0, 0.0, 0.0], 0.9),
        ),
    ]
}

fn block(rot: &ShRotation, l: usize) -> Vec<Vec<f64>> {
    let n = 2 * l + 1;
    let b = rot.band(l);
    (0..n).map(|r| (0..n).map(|c| b[r * n + c]).collect()).collect()
}

#[test]
fn every_block_is_orthogonal_to_order_16() {
    for m in rotations() {
        let rot = ShRotation::<f64>::new(m, MAX_ORDER).expect("a rotation");
        for l in 0..=MAX_ORDER {
            let d = block(&rot, l);
            let n = 2 * l + 1;
            let mut worst: f64 = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let dot: f64 = (0..n).map(|k| d[k][i] * d[k][j]).sum();
                    let target = if i == j { 1.0 } else { 0.0 };
                    worst = worst.max((dot - target).abs());
                }
            }
            assert!(worst < ORTHOGONALITY_TOLERANCE, "band {l}: max |DᵀD − I| = {worst:e}");
        }
    }
}

#[test]
fn composition_is_the_product_of_the_blocks() {
    let rs = rotations();
    for (a, b) in rs.iter().zip(rs.iter().skip(1)) {
        let ra = ShRotation::<f64>::new(*a, MAX_ORDER).expect("rotation");
        let rb = ShRotation::<f64>::new(*b, MAX_ORDER).expect("rotation");
        let rab = ShRotation::<f64>::new(rotation::multiply(a, b), MAX_ORDER).expect("rotation");
        for l in 0..=MAX_ORDER {
            let (da, db, dab) = (block(&ra, l), block(&rb, l), block(&rab, l));
            let n = 2 * l + 1;
            for i in 0..n {
                for j in 0..n {
                    let product: f64 = (0..n).map(|k| da[i][k] * db[k][j]).sum();
                    assert!(
                        (product - dab[i][j]).abs() < IDENTITY_TOLERANCE,
                        "band {l} ({i}, {j}): D(A)D(B) = {product}, D(AB) = {}",
                        dab[i][j]
                    );
                }
            }
        }
    }
}

#[test]
fn rotation_about_z_is_cos_and_sin_of_m_alpha() {
    // L'(ω) = L(Rᵀω) with R about +z by α: φ → φ − α, so for m > 0
    // L'_m = cos(mα) L_m − sin(mα) L_−m and L'_−m = sin(mα) L_m + cos(mα) L_−m.
    for alpha in [0.3, 1.7, -2.9, PI] {
        let rot = ShRotation::<f64>::new(rotation::axis_angle([0.0, 0.0, 1.0], alpha), MAX_ORDER).expect("rotation");
        for l in 0..=MAX_ORDER {
            let d = block(&rot, l);
            let li = l as i32;
            for m in -li..=li {
                for n in -li..=li {
                    let expected = if m == 0 && n == 0 {
                        1.0
                    } else if m == n {
                        (m.abs() as f64 * alpha).cos()
                    } else if m == -n && m > 0 {
                        -(m as f64 * alpha).sin()
                    } else if m == -n && m < 0 {
                        (n as f64 * alpha).sin()
                    } else {
                        0.0
                    };
                    let got = d[(m + li) as usize][(n + li) as usize];
                    assert!(
                        (got - expected).abs() < IDENTITY_TOLERANCE,
                        "l={l} m={m} n={n} α={alpha}: {got} vs {expected}"
                    );
                }
            }
        }
    }
}

#[test]
fn band_one_is_the_rotation_in_y_z_x_order() {
    const P: [usize; 3] = [1, 2, 0];
    for m in rotations() {
        let rot = ShRotation::<f64>::new(m, 1).expect("rotation");
        let d = block(&rot, 1);
        for i in 0..3 {
            for j in 0..3 {
                assert_eq!(d[i][j], m[P[i]][P[j]], "band 1 ({i}, {j})");
            }
        }
    }
}

#[test]
fn a_reflection_is_accepted_and_acts_with_parity() {
    // D_l(−I) = (−1)^l: the antipodal map, det −1.
    let minus = [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    let rot = ShRotation::<f64>::new(minus, 6).expect("orthogonal");
    for l in 0..=6 {
        let d = block(&rot, l);
        let sign = if l % 2 == 0 { 1.0 } else { -1.0 };
        for (i, row) in d.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert_eq!(*v, if i == j { sign } else { 0.0 });
            }
        }
    }
    // And a non-orthogonal matrix is refused with a reason.
    let skew = [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let e = ShRotation::<f64>::new(skew, 2).expect_err("not orthogonal");
    assert!(e.to_string().contains("not a rotation"), "{e}");
}

/// Y(R·d) = D(R)·Y(d), for rotations and for a mirrored frame change.
#[test]
fn the_basis_at_a_rotated_direction_is_the_rotated_basis() {
    let basis = ShBasis::<f64>::new(MAX_ORDER);
    let mirror = [[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]; // world → probe, det −1
    let mut matrices = rotations();
    matrices.push(mirror);
    for m in matrices {
        let rot = ShRotation::<f64>::new(m, MAX_ORDER).expect("orthogonal");
        for d in [[0.48, -0.6, 0.64], [0.0, 0.0, 1.0], [-0.8, 0.0, -0.6]] {
            let y = basis.eval_vec(d);
            let y_rotated = basis.eval_vec(rotation::apply(&m, d));
            let dy = rot.apply_channel(&y);
            for k in 0..y.len() {
                assert!((dy[k] - y_rotated[k]).abs() < IDENTITY_TOLERANCE, "k={k}: {} vs {}", dy[k], y_rotated[k]);
            }
        }
    }
}

#[test]
fn a_hot_texel_lands_exactly_where_the_rotation_sends_it() {
    let (w, h) = (64, 32);
    let g = Geometry::new(Layout::Equirect, w, h);
    let (row, col) = (9, 41);
    let d = g.texel_direction(row, col).expect("direction");
    let radiance = 250.0f32;
    let mut pixels = vec![[0.0f32; 3]; w * h];
    pixels[row * w + col] = [radiance, radiance * 0.5, radiance * 0.25];
    let p = Probe::from_pixels("hot", Layout::Equirect, w, h, pixels).expect("valid");
    let coefficients = project::project(&p, MAX_ORDER);
    let basis = ShBasis::<f64>::new(MAX_ORDER);
    for m in rotations() {
        let rotated = rotation::rotate(&coefficients, &m).expect("rotation");
        let scale = radiance as f64 * g.texel_solid_angle(row, col);
        let expected = basis.eval_vec(rotation::apply(&m, d));
        for l in 0..=MAX_ORDER {
            let range = index(l, -(l as i32))..coefficient_count(l);
            let peak = range.clone().map(|k| expected[k].abs()).fold(0.0, f64::max) * scale;
            for k in range {
                let want = expected[k] * scale;
                assert!(
                    (rotated[k][0] - want).abs() <= HOT_TEXEL_TOLERANCE * peak.max(1.0),
                    "k={k}: {} vs {want}",
                    rotated[k][0]
                );
                assert!((rotated[k][2] - want * 0.25).abs() <= HOT_TEXEL_TOLERANCE * peak.max(1.0));
            }
        }
    }
}

/// A smooth environment given by its own low-order expansion, so that
/// resampling it is nearly exact.
fn smooth_environment(d: [f64; 3]) -> f64 {
    let [x, y, z] = d;
    2.0 + 0.8 * x - 0.5 * y + 0.6 * z + 0.7 * x * y - 0.4 * (3.0 * z * z - 1.0) + 0.3 * x * z * y
}

#[test]
fn rotated_projection_equals_projection_of_the_rotated_probe() {
    let (w, h) = (512, 256);
    let g = Geometry::new(Layout::Equirect, w, h);
    let m = rotation::axis_angle([0.4, 0.9, -0.2], 0.8);
    let inverse = rotation::transpose(&m);
    let mut original = Vec::with_capacity(w * h);
    let mut turned = Vec::with_capacity(w * h);
    for row in 0..h {
        for col in 0..w {
            let d = g.texel_direction(row, col).expect("direction");
            original.push([smooth_environment(d) as f32; 3]);
            // L'(ω) = L(Rᵀω).
            turned.push([smooth_environment(rotation::apply(&inverse, d)) as f32; 3]);
        }
    }
    let order = 4;
    let a = project::project(&Probe::from_pixels("a", Layout::Equirect, w, h, original).expect("valid"), order);
    let b = project::project(&Probe::from_pixels("b", Layout::Equirect, w, h, turned).expect("valid"), order);
    let rotated = rotation::rotate(&a, &m).expect("rotation");
    let scale = a[0][0].abs();
    for k in 0..a.len() {
        assert!(
            (rotated[k][0] - b[k][0]).abs() < RESAMPLING_TOLERANCE * scale,
            "k={k} {:?}: rotated {} vs projected {}",
            band_and_m(k),
            rotated[k][0],
            b[k][0]
        );
    }
    // The same through a bilinear resample of the probe itself (what the
    // app's background does): still within resampling error.
    let p = Probe::from_pixels(
        "a",
        Layout::Equirect,
        w,
        h,
        (0..w * h)
            .map(|i| {
                let d = g.texel_direction(i / w, i % w).expect("direction");
                [smooth_environment(d) as f32; 3]
            })
            .collect(),
    )
    .expect("valid");
    let resampled: Vec<[f32; 3]> = (0..w * h)
        .map(|i| p.sample(rotation::apply(&inverse, g.texel_direction(i / w, i % w).expect("direction"))))
        .collect();
    let c = project::project(&Probe::from_pixels("c", Layout::Equirect, w, h, resampled).expect("valid"), order);
    for k in 0..a.len() {
        assert!((rotated[k][0] - c[k][0]).abs() < RESAMPLING_TOLERANCE * scale, "resampled k={k}");
    }
}

#[test]
fn rotation_keeps_every_band_energy() {
    let coefficients: Vec<[f64; 3]> = (0..coefficient_count(MAX_ORDER))
        .map(|k| {
            let v = ((k as f64) * 0.7319).sin() / (1.0 + band_and_m(k).0 as f64);
            [v, 0.5 * v + 0.01, -v]
        })
        .collect();
    let before = sh::band_energies(&coefficients);
    for m in rotations() {
        let after = sh::band_energies(&rotation::rotate(&coefficients, &m).expect("rotation"));
        for l in 0..=MAX_ORDER {
            for ch in 0..3 {
                let scale = before[l][ch].max(1e-300);
                assert!((after[l][ch] - before[l][ch]).abs() <= ENERGY_TOLERANCE * scale, "band {l} ch {ch}");
            }
        }
    }
}

#[test]
fn the_f32_variant_matches_f64() {
    let coefficients64: Vec<[f64; 3]> =
        (0..coefficient_count(MAX_ORDER)).map(|k| [((k as f64) * 1.3).cos(), 0.2, (k as f64 * 0.1).sin()]).collect();
    let coefficients32: Vec<[f32; 3]> = coefficients64.iter().map(|c| c.map(|v| v as f32)).collect();
    for m in rotations() {
        let r64 = ShRotation::<f64>::new(m, MAX_ORDER).expect("rotation");
        let r32 = ShRotation::<f32>::new(m, MAX_ORDER).expect("rotation");
        let a = r64.apply(&coefficients64);
        let b = r32.apply(&coefficients32);
        for k in 0..a.len() {
            for ch in 0..3 {
                assert!((a[k][ch] - b[k][ch] as f64).abs() < F32_TOLERANCE, "k={k}");
            }
        }
    }
}

#[test]
fn irradiance_commutes_with_rotation() {
    // Â_l depends only on l, so rotating radiance then filtering equals
    // filtering then rotating: the reason rotation can happen on L_lm.
    let coefficients: Vec<[f64; 3]> = (0..coefficient_count(8)).map(|k| [((k as f64) * 0.61).sin(); 3]).collect();
    let m = rotations()[1];
    let w = sh::Window::None;
    let a = sh::irradiance_coefficients(&rotation::rotate(&coefficients, &m).expect("rotation"), 8, &w);
    let b = rotation::rotate(&sh::irradiance_coefficients(&coefficients, 8, &w), &m).expect("rotation");
    for k in 0..a.len() {
        assert!((a[k][0] - b[k][0]).abs() < IDENTITY_TOLERANCE, "k={k}");
    }
}

/// Presets: the published tables come from the authors' prefilter program,
/// whose angular-map frame is x right, y up, z toward the map's centre
/// (prefilter.c: u, v on the disc, θ = π·r, (sinθ cosφ, sinθ sinφ, cosθ)).
#[test]
fn the_prefilter_frame_maps_to_the_probe_frame_by_a_proper_rotation() {
    const FRAME_TOLERANCE: f64 = 1e-12; // trigonometry of a texel centre, f64
    let q = shlab_core::assets::PREFILTER_TO_PROBE;
    assert_eq!(rotation::determinant(&q), 1.0, "a proper rotation");
    assert_eq!(rotation::orthogonality_error(&q), 0.0);
    // Derived from the frames: prefilter x = world +X (right), y = world +Y
    // (up), z = the map's centre = world −Z; then world → probe.
    let derived = rotation::matrix_of(|v| shlab_core::probe::world_to_probe([v[0], v[1], -v[2]]));
    assert_eq!(derived, q);
    // And checked pixel by pixel against SH Lab's angular layout.
    let n = 33;
    let g = Geometry::new(Layout::Angular, n, n);
    for (row, col) in [(16, 16), (16, 25), (5, 16), (9, 27), (24, 8), (16, 1)] {
        let a = 2.0 * (col as f64 + 0.5) / n as f64 - 1.0;
        let b = 1.0 - 2.0 * (row as f64 + 0.5) / n as f64;
        let r = (a * a + b * b).sqrt();
        let (theta, phi) = (PI * r, b.atan2(a));
        let prefilter = [theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()];
        let expected = rotation::apply(&q, prefilter);
        let got = g.texel_direction(row, col).expect("inside the disc");
        for i in 0..3 {
            assert!((got[i] - expected[i]).abs() < FRAME_TOLERANCE, "texel ({row}, {col}): {got:?} vs {expected:?}");
        }
    }
}

#[test]
fn the_presets_are_the_published_tables_rotated_exactly() {
    const CONVERSION_TOLERANCE: f64 = 1e-15; // one rotation of two-to-seven-digit values
    let presets = shlab_core::assets::presets();
    assert_eq!(presets.len(), shlab_core::assets::PUBLISHED_TABLES.len());
    for (preset, (name, table)) in presets.iter().zip(shlab_core::assets::PUBLISHED_TABLES) {
        assert_eq!(preset.name, name);
        let rotated = rotation::rotate(&table, &shlab_core::assets::PREFILTER_TO_PROBE).expect("rotation");
        for k in 0..9 {
            for ch in 0..3 {
                assert!(
                    (preset.coefficients[k][ch] - rotated[k][ch]).abs() <= CONVERSION_TOLERANCE,
                    "{name} k={k}: {} vs {}",
                    preset.coefficients[k][ch],
                    rotated[k][ch]
                );
            }
        }
        // Band 0 is untouched; band 1's z term is the table's y term (up).
        assert_eq!(preset.coefficients[0], table[0]);
        assert_eq!(preset.coefficients[index(1, 0)], table[index(1, -1)]);
        assert_eq!(shlab_core::assets::preset(preset.id).map(|p| p.name), Some(name));
    }
}

#[test]
fn each_preset_is_brightest_toward_world_up() {
    // E over a fine grid of normals; the brightest (channel mean) must lie
    // near world up (+Y, probe +z), and the top must beat the bottom.
    const NEAR_UP: f64 = 0.7; // cos 45.6°: the brightest normal lies in the cone around up (unrotated, Grace is 123° off)
    let (w, h) = (256, 128);
    for preset in shlab_core::assets::presets() {
        let e = sh::irradiance_coefficients(&preset.coefficients, 2, &sh::Window::None);
        let basis = ShBasis::<f64>::new(2);
        let mut scratch = vec![0.0; basis.len()];
        let mut best = (f64::MIN, [0.0; 3]);
        for row in 0..h {
            for col in 0..w {
                let d = sh::grid_direction(row, col, w, h);
                let v = sh::evaluate_with(&basis, &e, d, &mut scratch);
                let mean = (v[0] + v[1] + v[2]) / 3.0;
                if mean > best.0 {
                    best = (mean, d);
                }
            }
        }
        let up = shlab_core::probe::world_to_probe([0.0, 1.0, 0.0]);
        let cos = best.1[0] * up[0] + best.1[1] * up[1] + best.1[2] * up[2];
        assert!(
            cos > NEAR_UP,
            "{}: brightest normal {:?} is {:.1}° from world up",
            preset.name,
            best.1,
            cos.acos().to_degrees()
        );
        let at = |d: [f64; 3]| {
            let v = sh::evaluate_with(&basis, &e, d, &mut scratch.clone());
            (v[0] + v[1] + v[2]) / 3.0
        };
        assert!(at(up) > at(up.map(|c| -c)), "{}: brighter above than below", preset.name);
    }
}
