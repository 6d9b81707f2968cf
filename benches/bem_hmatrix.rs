//! Compressed (H-matrix) Laplace operators on the exact-geometry P2 icosphere at two sizes (levels 2
//! and 3: 642 and 2562 unknowns): assembly of the compressed double layer, one product with it, and
//! the exterior Neumann solve by GMRES (data P_2), beside the dense product at the same size. The
//! size (DOF) is in the benchmark id. The sizes up to 41k unknowns, with memory, are in the report
//! `cargo run -p janus-bem --example hmatrix_report -- 5` (docs/benchmarks.md).
//! Run: `cargo bench --bench bem_hmatrix`.

#![allow(clippy::expect_used)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use janus_bem::assembly::assemble;
use janus_bem::hmatrix::{CollocationOperator, HBudget, HExteriorNeumann, HOptions};
use janus_bem::solver::LinearOperator;
use janus_bem::{BoundarySpace, GmresOptions, LaplaceDoubleLayer, NeumannData, QuadratureOptions};
use janus_mesh::{sphere, QuadMesh, Shape, SphereKind, SphereOptions};
use nalgebra::Point3;
use std::hint::black_box;

fn space(level: u32) -> BoundarySpace {
    let flat = sphere(&SphereOptions {
        kind: SphereKind::Icosahedron,
        level,
    })
    .expect("mesh");
    let q = QuadMesh::from_flat(&flat, &Shape::Sphere).expect("P2 mesh");
    BoundarySpace::quadratic_on_sphere(&q, Point3::origin(), 1.0, &QuadratureOptions::default())
        .expect("space")
}

fn hmatrix(c: &mut Criterion) {
    let mut group = c.benchmark_group("bem_hmatrix");
    group.sample_size(10);
    let opts = HOptions::default();
    let budget = HBudget::default();
    for level in [2u32, 3] {
        let s = space(level);
        let dof = s.n_dofs();
        let x: Vec<f64> = s.nodes().iter().map(|p| p.z * p.z - p.x).collect();
        group.bench_with_input(
            BenchmarkId::new("assembly_k", format!("{dof}dof")),
            &s,
            |b, s| {
                b.iter(|| {
                    CollocationOperator::new(black_box(s), &LaplaceDoubleLayer, &opts, &budget)
                        .expect("operator")
                })
            },
        );
        let k =
            CollocationOperator::new(&s, &LaplaceDoubleLayer, &opts, &budget).expect("operator");
        let mut y = vec![0.0; dof];
        group.bench_with_input(
            BenchmarkId::new("matvec_h", format!("{dof}dof")),
            &x,
            |b, x| b.iter(|| k.apply(black_box(x), &mut y)),
        );
        let dense = assemble(&s, &LaplaceDoubleLayer).components.swap_remove(0);
        group.bench_with_input(
            BenchmarkId::new("matvec_dense", format!("{dof}dof")),
            &x,
            |b, x| b.iter(|| dense.apply(black_box(x), &mut y)),
        );
        let h = HExteriorNeumann::new(s.clone(), &opts, &budget, GmresOptions::default())
            .expect("operators");
        let data = NeumannData::nodal(
            s.nodes()
                .iter()
                .map(|p| janus_core::legendre::legendre_p(2, p.z)[2])
                .collect(),
        );
        group.bench_with_input(
            BenchmarkId::new("gmres_solve", format!("{dof}dof")),
            &data,
            |b, d| b.iter(|| h.solve(black_box(d)).expect("solve")),
        );
    }
    group.finish();
}

criterion_group!(benches, hmatrix);
criterion_main!(benches);
