//! Series evaluation cost: one (U_R, U_phi, Omega_z) triple at tolerance 1e-12 and with the paper's
//! fixed 400 terms, for R/a in {1.05, 1.2, 2, 8} and chi in {0, 0.8}; and B[chi] (computed once per
//! particle). Run: `cargo bench --bench series`.

#![allow(clippy::expect_used)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use janus_series::{JanusParticle, SeriesOptions, Truncation};
use std::hint::black_box;

fn velocity(c: &mut Criterion) {
    let mut group = c.benchmark_group("series_velocity");
    for chi in [0.0, 0.8] {
        let p = JanusParticle::new(chi, -2.0, 1.0).expect("valid particle");
        for r in [1.05, 1.2, 2.0, 8.0] {
            for (label, truncation) in [
                ("tol1e-12", Truncation::Tolerance(1e-12)),
                ("terms400", Truncation::Terms(400)),
            ] {
                let o = SeriesOptions {
                    truncation,
                    ..Default::default()
                };
                group.bench_with_input(
                    BenchmarkId::new(format!("{label}/chi{chi}"), format!("R{r}")),
                    &r,
                    |b, &r| {
                        b.iter(|| p.velocity(black_box(10.0), black_box(r), black_box(0.7), &o))
                    },
                );
            }
        }
    }
    group.finish();
}

criterion_group!(benches, velocity);
criterion_main!(benches);
