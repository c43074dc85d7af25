//! Exact (brute-force, O(S·T)) irradiance per grid size of normals, beside
//! evaluating the SH irradiance on the same grid: the lecture's "problem
//! with traditional irradiance maps", measured.
//!
//! `cargo bench --bench irradiance` (add `-- --quick` for a fast pass).

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use shlab_core::{project, reference, sh};
use std::hint::black_box;

const GRIDS: [(usize, usize); 3] = [(16, 8), (32, 16), (64, 32)];

fn irradiance(c: &mut Criterion) {
    let probe = common::seeded_probe(512, 256);
    let mut group = c.benchmark_group("irradiance/512x256");
    group.sample_size(10);
    for (w, h) in GRIDS {
        group.throughput(Throughput::Elements((w * h) as u64));
        group.bench_with_input(BenchmarkId::new("exact", format!("{w}x{h}")), &(w, h), |b, &(w, h)| {
            b.iter(|| reference::exact_irradiance(black_box(&probe), w, h, &|_| {}))
        });
        for order in [2usize, 8] {
            let e = sh::irradiance_coefficients(&project::project(&probe, order), order, &sh::Window::None);
            group.bench_with_input(
                BenchmarkId::new(format!("sh{order}"), format!("{w}x{h}")),
                &(w, h),
                |b, &(w, h)| b.iter(|| reference::sh_irradiance(black_box(&e), w, h)),
            );
        }
    }
    group.finish();
}

criterion_group!(benches, irradiance);
criterion_main!(benches);
