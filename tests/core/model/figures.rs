//! What the lesson figures show is computed, not drawn from constants: the
//! projection's weights and running sum, the generated sun, the window
//! table, and the per-order and O(S·T) measurements.

use shlab_core::model::measure;
use shlab_core::model::{ProbeState, sun_probe};
use shlab_core::probe::{Layout, Probe};
use shlab_core::{project, sh};

/// The running sum and the projection add the same terms in another order.
const SUM_ORDER_RELATIVE: f64 = 1e-9;
/// The generated sun's power: a 3° disc drawn with 1.4° texels.
const DISC_OF_TEXELS: f64 = 0.3;
/// Its centre: within the disc's radius.
const SUN_RADIUS_COS: f64 = 0.998_629; // cos 3°

fn smooth_probe(layout: Layout, n: usize) -> Probe {
    let (w, h) = layout.image_size(n);
    let g = shlab_core::probe::Geometry::new(layout, w, h);
    let pixels = (0..h)
        .flat_map(|r| (0..w).map(move |c| (r, c)))
        .map(|(r, c)| match g.texel_direction(r, c) {
            Some(d) => [(1.0 + d[2]) as f32, (1.2 + 0.5 * d[0]) as f32, (0.8 - 0.3 * d[1] * d[2]) as f32],
            None => [0.0; 3],
        })
        .collect();
    Probe::from_pixels("smooth", layout, w, h, pixels).expect("valid probe")
}

#[test]
fn the_running_sum_ends_on_the_projected_coefficient() {
    for layout in [Layout::Equirect, Layout::Angular, Layout::HCross] {
        let probe = smooth_probe(layout, 32);
        let coefficients = project::project_generic(&probe, 4);
        for (l, m) in [(0usize, 0i32), (1, -1), (2, 0), (3, 2), (4, -4)] {
            let weights = project::weight_image(&probe, l, m);
            let partial = project::row_partial_sums(&probe, &weights);
            assert_eq!(partial.len(), probe.height());
            let last = partial[partial.len() - 1];
            let want = coefficients[sh::index(l, m)];
            let scale = coefficients[0][0].abs();
            for ch in 0..3 {
                assert!(
                    (last[ch] - want[ch]).abs() <= SUM_ORDER_RELATIVE * scale,
                    "{layout:?} l={l} m={m} ch={ch}: {} vs {}",
                    last[ch],
                    want[ch]
                );
            }
        }
        // Y_00 Δω sums to √(4π): the weights cover the whole sphere once.
        let w0: f64 = project::weight_image(&probe, 0, 0).iter().sum();
        assert!((w0 - (4.0 * std::f64::consts::PI).sqrt()).abs() < 1e-9, "{layout:?}: Σ Y00 Δω = {w0}");
    }
}

#[test]
fn the_generated_sun_is_where_it_was_put_and_rings_unless_windowed() {
    let probe = sun_probe();
    assert_eq!((probe.width(), probe.height(), probe.layout()), (256, 128, Layout::Equirect));
    // Its power is the sun's disc (3°, 10⁴) plus the sky (1 over 4π), to the
    // discretisation of a disc a few texels across.
    let power: f64 = (0..probe.height())
        .flat_map(|r| (0..probe.width()).map(move |c| (r, c)))
        .map(|(r, c)| probe.geometry.texel_solid_angle(r, c) * probe.texel(r, c)[0] as f64)
        .sum();
    let disc = 2.0 * std::f64::consts::PI * (1.0 - 3f64.to_radians().cos());
    let expected = 1.0e4 * disc + (4.0 * std::f64::consts::PI - disc);
    assert!((power / expected - 1.0).abs() < DISC_OF_TEXELS, "power {power} vs {expected}");
    let put = shlab_core::probe::world_to_probe([0.5, 0.6, 0.62]);
    let norm = (put[0] * put[0] + put[1] * put[1] + put[2] * put[2]).sqrt();
    for r in 0..probe.height() {
        for c in 0..probe.width() {
            if probe.texel(r, c)[0] > 1.0 {
                let d = probe.geometry.texel_direction(r, c).expect("equirect texels have directions");
                let cos = (d[0] * put[0] + d[1] * put[1] + d[2] * put[2]) / norm;
                assert!(
                    cos >= SUN_RADIUS_COS,
                    "a sun texel {:.2}° from where the sun was put",
                    cos.acos().to_degrees()
                );
            }
        }
    }

    let mut state = ProbeState::new(probe);
    state.ensure_exact(&|_| {});
    let rows = measure::window_table(&state, 2);
    assert_eq!(rows.len(), sh::WindowKind::ALL.len());
    let of = |k: sh::WindowKind| rows.iter().find(|r| r.kind == k).expect("every window has a row");
    assert!(of(sh::WindowKind::None).relative_min < 0.0, "an unwindowed sun rings at order 2");
    // Auto is the sharpest window with E_L ≥ 0 at the check directions.
    assert!(of(sh::WindowKind::Auto).relative_min > -1e-9, "{:?}", of(sh::WindowKind::Auto));
    assert!(rows.iter().all(|r| r.error.as_ref().is_some_and(|e| e.nrms[3].is_finite())));
}

#[test]
fn measured_costs_fall_in_error_and_grow_in_size() {
    let mut state = ProbeState::new(smooth_probe(Layout::Equirect, 64));
    assert!(measure::measure_order(&state, 2, sh::WindowKind::None).error.is_none(), "no truth, no error");
    state.ensure_exact(&|_| {});
    let costs: Vec<_> = (0..=2).map(|o| measure::measure_order(&state, o, sh::WindowKind::None)).collect();
    let nrms: Vec<f64> = costs.iter().map(|c| c.error.as_ref().expect("exact is known").nrms[3]).collect();
    assert!(nrms[0] > nrms[1] && nrms[1] > nrms[2], "error falls with order: {nrms:?}");
    assert!(costs.iter().all(|c| c.project_seconds > 0.0 && c.eval_seconds > 0.0));

    let big = smooth_probe(Layout::Equirect, 512);
    let factors = measure::scaling_factors(&big);
    let texels: Vec<usize> = factors.iter().map(|&f| (big.width() / f) * (big.height() / f)).collect();
    assert!(texels.len() >= 3 && texels.windows(2).all(|w| w[0] < w[1]), "{texels:?}");
    assert!(texels[0] >= 512 && *texels.last().expect("points") <= measure::SCALING_MAX_TEXELS, "{texels:?}");
    let point = measure::measure_brute_force(&big, factors[0]);
    assert_eq!((point.texels, point.normals), (texels[0], measure::SCALING_GRID.0 * measure::SCALING_GRID.1));
    assert!(point.brute_seconds > 0.0 && point.sh_seconds > 0.0);
}
