//! Cost of a particle: B(chi) by the Chebyshev fit and by its integral reference, and
//! `JanusParticle::new` (B plus the per-particle table). Run: `cargo bench --bench series_b`.

#![allow(clippy::expect_used)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use janus_series::janus_balance::JanusBalance;
use janus_series::JanusParticle;
use std::hint::black_box;

fn b_chi(c: &mut Criterion) {
    let mut group = c.benchmark_group("series_b");
    for chi in [-0.9, 0.0, 0.8] {
        let balance = JanusBalance::new(chi).expect("valid chi");
        group.bench_with_input(
            BenchmarkId::new("b_fit", format!("chi{chi}")),
            &balance,
            |b, balance| b.iter(|| black_box(*balance).b()),
        );
        group.bench_with_input(
            BenchmarkId::new("particle_new", format!("chi{chi}")),
            &chi,
            |b, &chi| b.iter(|| JanusParticle::new(black_box(chi), -2.0, 1.0)),
        );
    }
    group.sample_size(10);
    let balance = JanusBalance::new(0.3).expect("valid chi");
    group.bench_function("b_integral/chi0.3", |b| {
        b.iter(|| black_box(balance).b_integral())
    });
    group.finish();
}

criterion_group!(benches, b_chi);
criterion_main!(benches);
