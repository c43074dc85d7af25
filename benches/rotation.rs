//! Rotation cost per order: building the blocks D_l (Ivanic–Ruedenberg,
//! O(L³)) and applying them to RGB coefficients (O(L³) multiply-adds),
//! beside the baseline a rotation replaces: projecting a rotated 512×256
//! probe again at the same order.
//!
//! `cargo bench --bench rotation -- --quick`. Compare ratios within one run.

mod common;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use shlab_core::project;
use shlab_core::sh::coefficient_count;
use shlab_core::sh::rotation::{self, ShRotation};
use std::hint::black_box;

const ORDERS: [usize; 6] = [1, 2, 4, 8, 16, 32];

fn rotation_cost(c: &mut Criterion) {
    let matrix = rotation::axis_angle([0.3, -0.5, 0.8], 1.1);
    let probe = common::seeded_probe(512, 256);
    let mut group = c.benchmark_group("rotation");
    group.sample_size(10);
    for order in ORDERS {
        let coefficients: Vec<[f64; 3]> =
            (0..coefficient_count(order)).map(|k| [(k as f64).sin(), (k as f64).cos(), 0.5]).collect();
        group.bench_with_input(BenchmarkId::new("build", order), &order, |b, &order| {
            b.iter(|| ShRotation::<f64>::new(black_box(matrix), order))
        });
        let rot = ShRotation::<f64>::new(matrix, order).expect("a rotation");
        group.bench_with_input(BenchmarkId::new("apply", order), &order, |b, _| {
            b.iter(|| rot.apply(black_box(&coefficients)))
        });
        let rot32 = ShRotation::<f32>::new(matrix, order).expect("a rotation");
        let coefficients32: Vec<[f32; 3]> = coefficients.iter().map(|c| c.map(|v| v as f32)).collect();
        group.bench_with_input(BenchmarkId::new("apply_f32", order), &order, |b, _| {
            b.iter(|| rot32.apply(black_box(&coefficients32)))
        });
        group.bench_with_input(BenchmarkId::new("reproject_512x256", order), &order, |b, &order| {
            b.iter(|| project::project(black_box(&probe), order))
        });
    }
    group.finish();
}

criterion_group!(benches, rotation_cost);
criterion_main!(benches);
