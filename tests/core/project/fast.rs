//! The folded separable projection (f64 and f32 SIMD, direct DFT and real
//! FFT per row) against the plain row-by-row sum and known answers.

use crate::noise;
use noise::noise;

use shlab_core::probe::{Layout, Probe};
use shlab_core::project::{self, RowTransform};
use shlab_core::sh::{self, ShBasis};

/// f64 folded vs unfolded: the same sum regrouped (pairs of texels, pairs of
/// rows), only round-off apart.
const F64_PATHS_AGREE: f64 = 1e-12;
/// f32 rows and tables with f64 sums over rows, relative to the largest
/// coefficient: the bar for the fast path.
const F32_VS_F64: f64 = 1e-6;

/// A sky, a 5000× sun and noise (what the benchmark projects).
fn seeded_probe(width: usize, height: usize) -> Probe {
    Probe::seeded_sky(width, height)
}

fn max_relative(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().flat_map(|v| v.iter()).fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).flat_map(|(x, y)| (0..3).map(move |ch| (x[ch] - y[ch]).abs())).fold(0.0, f64::max) / scale
}

#[test]
fn folded_f64_equals_the_row_by_row_sum_at_every_width_and_order() {
    // Widths 4..: the smallest foldable; 12 and 36 are not multiples of the
    // SIMD padding; orders above W/2 alias in φ and must still agree.
    for (w, h) in [(4, 2), (12, 6), (36, 18), (64, 32), (256, 128)] {
        let mut rand = noise(w as u64);
        let pixels = (0..w * h).map(|_| [rand(), rand() * 3.0, rand() * 0.1]).collect();
        let probe = Probe::from_pixels("noise", Layout::Equirect, w, h, pixels).expect("valid probe");
        for order in [0, 1, 2, 3, 8, 17, 40] {
            let reference = project::project_separable_rows(&probe, order);
            let folded = project::project_separable(&probe, order);
            let d = max_relative(&folded, &reference);
            assert!(d < F64_PATHS_AGREE, "{w}×{h} L={order}: {d:e}");
        }
    }
}

#[test]
fn widths_not_divisible_by_4_take_the_row_by_row_path() {
    let mut rand = noise(5);
    let pixels = (0..6 * 3).map(|_| [rand(), rand(), rand()]).collect();
    let probe = Probe::from_pixels("6×3", Layout::Equirect, 6, 3, pixels).expect("valid probe");
    let generic = project::project_generic(&probe, 4);
    for c in [project::project_separable(&probe, 4), project::project_separable_f32(&probe, 4)] {
        assert!(max_relative(&c, &generic) < F64_PATHS_AGREE);
    }
}

#[test]
fn f32_simd_agrees_with_f64_on_a_2048x1024_probe_with_a_sun() {
    let probe = seeded_probe(2048, 1024);
    for order in [0, 2, 8, 16, 32] {
        let reference = project::project_separable(&probe, order);
        for transform in [RowTransform::Dft, RowTransform::Fft] {
            let fast = project::project_separable_f32_with(&probe, order, transform);
            let d = max_relative(&fast, &reference);
            assert!(d < F32_VS_F64, "L={order} {transform:?}: {d:e}");
        }
    }
}

#[test]
fn f32_sums_over_many_simd_blocks_stay_within_1e6() {
    // 4096 columns: W/4 = 1024 terms per row, several f32 blocks per lane.
    let probe = seeded_probe(4096, 2048);
    let reference = project::project_separable(&probe, 4);
    let fast = project::project_separable_f32(&probe, 4);
    let d = max_relative(&fast, &reference);
    assert!(d < F32_VS_F64, "{d:e}");
}

#[test]
fn one_bright_texel_projects_to_y_lm_times_its_power() {
    // Known answer: L_lm = Y_lm(ω)·L·Δω for a single texel, in every quadrant
    // of the fold (the four texels that share one folded entry).
    let (w, h) = (64, 32);
    let order = 6;
    let basis = ShBasis::<f64>::new(order);
    for (row, col) in [(3, 5), (3, 58), (20, 27), (20, 36), (31, 0), (0, 63)] {
        let mut pixels = vec![[0.0f32; 3]; w * h];
        pixels[row * w + col] = [2.0, 1.0, 0.5];
        let probe = Probe::from_pixels("texel", Layout::Equirect, w, h, pixels).expect("valid probe");
        let power = probe.geometry.texel_solid_angle(row, col);
        let y = basis.eval_vec(sh::grid_direction(row, col, w, h));
        let expected: Vec<[f64; 3]> = y.iter().map(|&v| [2.0 * v * power, v * power, 0.5 * v * power]).collect();
        let f64_path = project::project_separable(&probe, order);
        assert!(max_relative(&f64_path, &expected) < F64_PATHS_AGREE, "texel ({row}, {col}) f64");
        for transform in [RowTransform::Dft, RowTransform::Fft] {
            let f32_path = project::project_separable_f32_with(&probe, order, transform);
            assert!(max_relative(&f32_path, &expected) < F32_VS_F64, "texel ({row}, {col}) f32 {transform:?}");
        }
    }
}

#[test]
fn the_fft_is_chosen_only_above_the_measured_crossover() {
    assert_eq!(project::row_transform_for(2, 2048), RowTransform::Dft);
    assert_eq!(project::row_transform_for(project::FFT_FROM_ORDER, 2048), RowTransform::Fft);
    // An order at or above W/2 aliases in φ: the DFT handles it, the FFT's
    // W/2+1 bins do not.
    assert_eq!(project::row_transform_for(project::FFT_FROM_ORDER, 64), RowTransform::Dft);
}
