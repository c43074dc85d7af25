//! Projection cost per order and probe size, generic (per texel, O(S·L²))
//! against separable (row DFT + Legendre, O(S·L + H·L²)).
//!
//! `cargo bench --bench projection` (add `-- --quick` for a fast pass).
//! The generic path is skipped where one call would take over ~2 s
//! (S·(L+1)² above 2.5·10⁸): it is the reference, not the fast path.

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use shlab_core::project;
use std::hint::black_box;

const ORDERS: [usize; 7] = [0, 1, 2, 4, 8, 16, 32];
const SIZES: [(usize, usize); 4] = [(512, 256), (1024, 512), (2048, 1024), (4096, 2048)];
const GENERIC_WORK_LIMIT: usize = 250_000_000;

fn projection(c: &mut Criterion) {
    for (w, h) in SIZES {
        let probe = common::seeded_probe(w, h);
        let mut group = c.benchmark_group(format!("project/{w}x{h}"));
        group.sample_size(10);
        group.throughput(Throughput::Elements((w * h) as u64));
        for order in ORDERS {
            group.bench_with_input(BenchmarkId::new("separable", order), &order, |b, &order| {
                b.iter(|| project::project_separable(black_box(&probe), order))
            });
            if w * h * (order + 1) * (order + 1) <= GENERIC_WORK_LIMIT {
                group.bench_with_input(BenchmarkId::new("generic", order), &order, |b, &order| {
                    b.iter(|| project::project_generic(black_box(&probe), order))
                });
            }
        }
        group.finish();
    }
}

criterion_group!(benches, projection);
criterion_main!(benches);
