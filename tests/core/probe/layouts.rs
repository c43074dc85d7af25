//! Every layout: solid angles, direction round trips, which pixel looks
//! where, and one environment written into every layout projecting alike.

use shlab_core::probe::{Geometry, Layout, Probe, probe_to_world, world_to_probe};
use shlab_core::project;
use shlab_core::sh;
use std::f64::consts::PI;

/// Texel solid angles are exact up to round-off in a sum of ~10⁶ terms.
const SOLID_ANGLE_SUM_TOLERANCE: f64 = 1e-9;
/// direction → pixel → direction, in pixels: both ways are closed forms.
const ROUND_TRIP_TOLERANCE_PX: f64 = 1e-7;
/// Equal layouts of one band-limited environment, point-sampled at texel
/// centres: the quadrature error of ~64-texel-wide faces/rows, relative to L00.
const LAYOUT_AGREEMENT_TOLERANCE: f64 = 2e-3;
/// The mirror ball squeezes the back hemisphere into a thin rim, so its
/// rim texels span large solid angles: a coarser quadrature.
const MIRROR_BALL_AGREEMENT_TOLERANCE: f64 = 2e-2;

fn sizes(layout: Layout) -> Vec<(usize, usize)> {
    [1usize, 2, 3, 7, 16, 63, 128].iter().map(|&n| layout.image_size(n)).collect()
}

#[test]
fn solid_angles_sum_to_4pi_in_every_layout() {
    for layout in Layout::ALL {
        for (w, h) in sizes(layout) {
            let g = Geometry::new(layout, w, h);
            let mut sum = 0.0;
            for r in 0..h {
                for c in 0..w {
                    let sa = g.texel_solid_angle(r, c);
                    assert!(sa >= 0.0, "{layout:?} {w}×{h} texel ({r},{c}) has solid angle {sa}");
                    assert_eq!(
                        sa > 0.0,
                        g.texel_direction(r, c).is_some(),
                        "{layout:?} {w}×{h} ({r},{c}): solid angle {sa}"
                    );
                    sum += sa;
                }
            }
            assert!(
                (sum - 4.0 * PI).abs() < SOLID_ANGLE_SUM_TOLERANCE,
                "{layout:?} {w}×{h}: Σ dω = {sum}, 4π = {}",
                4.0 * PI
            );
        }
    }
}

#[test]
fn texel_solid_angle_is_additive_over_subtexels() {
    // A texel at resolution n covers exactly its four children at 2n.
    for layout in Layout::ALL {
        let (w, h) = layout.image_size(10);
        let g = Geometry::new(layout, w, h);
        let fine = Geometry::new(layout, 2 * w, 2 * h);
        for r in 0..h {
            for c in 0..w {
                let parent = g.texel_solid_angle(r, c);
                let children: f64 = [(0, 0), (0, 1), (1, 0), (1, 1)]
                    .iter()
                    .map(|&(a, b)| fine.texel_solid_angle(2 * r + a, 2 * c + b))
                    .sum();
                assert!((parent - children).abs() < 1e-13, "{layout:?} ({r},{c}): {parent} vs {children}");
            }
        }
    }
}

#[test]
fn direction_to_texel_round_trips_in_every_layout() {
    for layout in Layout::ALL {
        for (w, h) in sizes(layout) {
            let g = Geometry::new(layout, w, h);
            for r in 0..h {
                for c in 0..w {
                    let Some(d) = g.texel_direction(r, c) else {
                        continue;
                    };
                    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                    assert!((n - 1.0).abs() < 1e-12, "unit direction");
                    let p = g.direction_to_pixel(d);
                    let (x, y) = (c as f64 + 0.5, r as f64 + 0.5);
                    let (a, b) = (2.0 * x / w as f64 - 1.0, 1.0 - 2.0 * y / h as f64);
                    if matches!(layout, Layout::Angular | Layout::MirrorBall) && a * a + b * b > 1.0 {
                        // A rim texel with its centre outside the disc looks
                        // along the nearest rim point: it maps back onto the rim.
                        let (pa, pb) = (2.0 * p.x / w as f64 - 1.0, 1.0 - 2.0 * p.y / h as f64);
                        assert!(
                            (pa * pa + pb * pb - 1.0).abs() < 1e-6,
                            "{layout:?} rim texel ({r},{c}) → ({pa}, {pb})"
                        );
                        continue;
                    }
                    // Disc rim and poles are degenerate points (a whole
                    // circle of pixels maps to one direction): compare
                    // directions there instead.
                    let dx = if p.wrap_x {
                        (p.x - x + w as f64 / 2.0).rem_euclid(w as f64) - w as f64 / 2.0
                    } else {
                        p.x - x
                    };
                    if (dx.abs() > ROUND_TRIP_TOLERANCE_PX || (p.y - y).abs() > ROUND_TRIP_TOLERANCE_PX) && w > 1 {
                        panic!("{layout:?} {w}×{h} texel ({r},{c}) → {d:?} → pixel ({}, {})", p.x, p.y);
                    }
                }
            }
        }
    }
}

fn texel_at(g: &Geometry, d_world: [f64; 3]) -> (usize, usize) {
    let p = g.direction_to_pixel(world_to_probe(d_world));
    (p.y.floor() as usize, p.x.floor() as usize)
}

#[test]
fn world_axes_land_where_the_readme_says() {
    // World: +Y up, −Z forward, +X right.
    let fwd = [0.0, 0.0, -1.0];
    let right = [1.0, 0.0, 0.0];
    let up = [0.0, 1.0, 0.0];
    let back = [0.0, 0.0, 1.0];

    // Equirect 2n×n: forward at the centre, right at ¾ width, up on row 0.
    let g = Geometry::new(Layout::Equirect, 64, 32);
    assert_eq!(texel_at(&g, fwd), (16, 32));
    assert_eq!(texel_at(&g, right), (16, 48));
    assert_eq!(texel_at(&g, back).1, 0);
    assert_eq!(texel_at(&g, up).0, 0);
    // The probe frame is the SH frame of the CLI: z up, φ from +x.
    assert_eq!(world_to_probe(up), [0.0, 0.0, 1.0]);
    assert_eq!(probe_to_world(world_to_probe([0.3, -0.2, 0.9])), [0.3, -0.2, 0.9]);

    // Angular map: forward at the centre, right to the right, up at the top.
    let g = Geometry::new(Layout::Angular, 64, 64);
    assert_eq!(texel_at(&g, fwd), (32, 32));
    let (r, c) = texel_at(&g, right);
    assert!(c > 40 && (r as i64 - 32).abs() <= 1, "right at ({r},{c})");
    let (r, c) = texel_at(&g, up);
    assert!(r < 24 && (c as i64 - 32).abs() <= 1, "up at ({r},{c})");

    // Mirror ball seen from +Z: the centre reflects back at the camera (+Z),
    // right is still to the right, forward is at the rim.
    let g = Geometry::new(Layout::MirrorBall, 64, 64);
    assert_eq!(texel_at(&g, back), (32, 32));
    let (r, c) = texel_at(&g, right);
    assert!(c > 48 && (r as i64 - 32).abs() <= 1, "right at ({r},{c})");

    // Horizontal cross: −X −Z +X +Z across the middle, +Y above −Z.
    let g = Geometry::new(Layout::HCross, 64, 48);
    assert_eq!(texel_at(&g, fwd), (24, 24));
    assert_eq!(texel_at(&g, right), (24, 40));
    assert_eq!(texel_at(&g, back), (24, 56));
    assert_eq!(texel_at(&g, up), (8, 24));
    assert_eq!(texel_at(&g, [0.0, -1.0, 0.0]), (40, 24));
    // Vertical cross: +Z at the bottom.
    let g = Geometry::new(Layout::VCross, 48, 64);
    assert_eq!(texel_at(&g, fwd), (24, 24));
    assert_eq!(texel_at(&g, back), (56, 24));
    // Seam continuity: just above the top edge of −Z is +Y's bottom edge.
    let just_up = [0.0, 0.99, -1.0];
    let (r, c) = texel_at(&g, just_up);
    assert!((c as i64 - 24).abs() <= 1 && (14..=16).contains(&r), "above front at ({r},{c})");
    // Continuing down from −Y reaches the turned +Z face.
    let (r, _) = texel_at(&g, [0.0, -1.0, 0.99]);
    assert!((46..=49).contains(&r), "below −Y at row {r}");
}

/// A smooth, band-limited (order 2) environment in the probe frame.
fn analytic(d: [f64; 3]) -> [f32; 3] {
    let [x, y, z] = d;
    let v = 1.0 + 0.5 * x - 0.3 * y + 0.8 * z * z + 0.2 * x * y;
    [v as f32, (0.5 * v + 0.2 * z) as f32, (1.2 - 0.4 * x) as f32]
}

fn write_analytic(layout: Layout, n: usize) -> Probe {
    let (w, h) = layout.image_size(n);
    let g = Geometry::new(layout, w, h);
    let mut pixels = vec![[0.0f32; 3]; w * h];
    for r in 0..h {
        for c in 0..w {
            if let Some(d) = g.texel_direction(r, c) {
                pixels[r * w + c] = analytic(d);
            }
        }
    }
    Probe::from_pixels("analytic", layout, w, h, pixels).expect("valid probe")
}

#[test]
fn one_environment_in_every_layout_projects_to_the_same_coefficients() {
    let order = 4;
    let truth = project::project(&write_analytic(Layout::Equirect, 1024), order);
    let scale = truth[0][0].abs();
    for (layout, n, tolerance) in [
        (Layout::Equirect, 64, LAYOUT_AGREEMENT_TOLERANCE),
        (Layout::Angular, 128, LAYOUT_AGREEMENT_TOLERANCE),
        (Layout::MirrorBall, 128, MIRROR_BALL_AGREEMENT_TOLERANCE),
        (Layout::HCross, 64, LAYOUT_AGREEMENT_TOLERANCE),
        (Layout::VCross, 64, LAYOUT_AGREEMENT_TOLERANCE),
    ] {
        let c = project::project(&write_analytic(layout, n), order);
        for (k, (a, b)) in c.iter().zip(&truth).enumerate() {
            for ch in 0..3 {
                let err = (a[ch] - b[ch]).abs() / scale;
                assert!(err < tolerance, "{layout:?} k={k} ch={ch}: {} vs {} (rel {err:e})", a[ch], b[ch]);
            }
        }
        // Above band 2 the environment has nothing.
        for a in &c[sh::coefficient_count(2)..] {
            assert!(a.iter().all(|v| v.abs() / scale < tolerance), "{layout:?}: energy above band 2");
        }
    }
}

#[test]
#[ignore = "heavy: probes resampled through every layout at full size, about 8 s"]
fn resampling_between_layouts_keeps_band_energies() {
    // A shipped probe, resampled to angular and vcross: rotation-invariant
    // band energies agree within resampling error.
    let bytes = std::fs::read(concat!(repo!(), "/assets/probes/forest.exr")).expect("shipped probe");
    let probe = Probe::decode("forest.exr", &bytes, shlab_core::probe::LayoutChoice::Auto).expect("decodes");
    let order = 6;
    let base = sh::band_energies(&project::project(&probe, order));
    for (layout, n) in [(Layout::Angular, 1024), (Layout::VCross, 256), (Layout::HCross, 256), (Layout::Equirect, 512)]
    {
        let other = sh::band_energies(&project::project(&probe.resample(layout, n), order));
        for l in 0..=order {
            for ch in 0..3 {
                let rel = (other[l][ch] - base[l][ch]).abs() / base[0][ch];
                assert!(
                    rel < RESAMPLED_ENERGY_TOLERANCE,
                    "{layout:?} band {l} ch {ch}: {} vs {} ({rel:e})",
                    other[l][ch],
                    base[l][ch]
                );
            }
        }
    }
}

/// Band energies of a real probe after bilinear resampling, relative to the
/// band-0 energy: bilinear filtering blurs the sun and sky edges a little.
const RESAMPLED_ENERGY_TOLERANCE: f64 = 1e-2;

#[test]
fn bilinear_sample_at_a_texel_centre_returns_the_texel() {
    for layout in Layout::ALL {
        let (w, h) = layout.image_size(8);
        let g = Geometry::new(layout, w, h);
        let pixels: Vec<[f32; 3]> = (0..w * h).map(|i| [i as f32, (i % 7) as f32, 1.0]).collect();
        let probe = Probe::from_pixels("ramp", layout, w, h, pixels.clone()).expect("valid");
        for r in 0..h {
            for c in 0..w {
                let (a, b) = (2.0 * (c as f64 + 0.5) / w as f64 - 1.0, 1.0 - 2.0 * (r as f64 + 0.5) / h as f64);
                if matches!(layout, Layout::Angular | Layout::MirrorBall) && a * a + b * b > 1.0 {
                    continue; // rim texel: looks along the rim point, not its centre
                }
                if let Some(d) = g.texel_direction(r, c) {
                    let s = probe.sample(d);
                    let want = pixels[r * w + c];
                    assert!(
                        (0..3).all(|ch| (s[ch] - want[ch]).abs() < 1e-3),
                        "{layout:?} ({r},{c}): {s:?} vs {want:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn downsampling_preserves_the_integral() {
    let p = write_analytic(Layout::Equirect, 64);
    let d = p.downsample(4);
    assert_eq!((d.width(), d.height()), (32, 16));
    assert_eq!(d.report.downsampled_from, Some((128, 64)));
    let a = project::project(&p, 0)[0];
    let b = project::project(&d, 0)[0];
    for ch in 0..3 {
        assert!((a[ch] - b[ch]).abs() < 1e-6 * a[ch].abs(), "L00 {a:?} vs {b:?}");
    }
    assert_eq!(p.downsample_factor_for(128 * 64), 1);
    assert_eq!(p.downsample_factor_for(32 * 16), 4);
}
