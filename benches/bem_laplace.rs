//! Laplace BEM cost on the Janus sphere (curved P2, exact sphere geometry) at three sizes: dense
//! assembly of the exterior Neumann operator, its LU factorization, and one solve (right-hand side,
//! triangular solves, residual) for a point source at R/a = 2, and the field evaluation: the
//! concentration at 1000 exterior points (r from 1.02 to 4, near-singular rules close to the surface)
//! by the representation formula. The size (DOF) is in the benchmark id.
//! Run: `cargo bench --bench bem_laplace`.

#![allow(clippy::expect_used)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use janus_bem::solver::DenseLu;
use janus_bem::{BoundarySpace, ExteriorNeumann, QuadratureOptions, SolverKind};
use janus_mesh::{janus_sphere, JanusOptions, QuadMesh, Shape};
use janus_particle::{JanusBem, MeshSpec, Singularity};
use nalgebra::Point3;
use std::hint::black_box;

fn space(level: u32) -> BoundarySpace {
    let flat = janus_sphere(&JanusOptions::new(0.0, level)).expect("mesh");
    let q = QuadMesh::from_flat(&flat, &Shape::JanusSphere { chi: 0.0 }).expect("P2 mesh");
    BoundarySpace::quadratic_on_sphere(&q, Point3::origin(), 1.0, &QuadratureOptions::default())
        .expect("space")
}

fn laplace(c: &mut Criterion) {
    let mut group = c.benchmark_group("bem_laplace");
    group.sample_size(10);
    for level in [1u32, 2, 3] {
        let s = space(level);
        let dof = s.n_dofs();
        group.bench_with_input(
            BenchmarkId::new("assembly", format!("{dof}dof")),
            &s,
            |b, s| {
                b.iter(|| {
                    ExteriorNeumann::new(
                        black_box(s.clone()),
                        SolverKind::Gmres(Default::default()),
                    )
                })
            },
        );
        let op =
            ExteriorNeumann::new(s.clone(), SolverKind::Gmres(Default::default())).expect("op");
        group.bench_with_input(
            BenchmarkId::new("factorization", format!("{dof}dof")),
            op.system_matrix(),
            |b, a| b.iter(|| DenseLu::new(black_box(a))),
        );
        let bem = JanusBem::new(0.0, &MeshSpec::new(level)).expect("bem");
        let sing = Singularity {
            alpha: 1.0,
            r: 2.0,
            theta: 0.9,
        };
        group.bench_with_input(
            BenchmarkId::new("solve", format!("{dof}dof")),
            &sing,
            |b, &s| b.iter(|| bem.solve(black_box(s))),
        );
        let sol = bem.solve(sing).expect("solve");
        let points: Vec<(f64, f64, f64)> = (0..1000)
            .map(|i| {
                let t = f64::from(i) / 999.0;
                (1.02 + 2.98 * t * t, 0.1 + 3.0 * t, 6.0 * t)
            })
            .collect();
        group.bench_with_input(
            BenchmarkId::new("field_1000_points", format!("{dof}dof")),
            &points,
            |b, p| b.iter(|| sol.exterior_concentration(black_box(p))),
        );
    }
    group.finish();
}

criterion_group!(benches, laplace);
criterion_main!(benches);
