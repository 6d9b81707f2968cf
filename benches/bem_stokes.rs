//! Stokes BEM cost at two mesh sizes (exact-sphere curved P2, octahedron levels 1 and 2; the size is
//! in the id): dense assembly of both operators, LU factorization, the six rigid-body solves, and one
//! resistance-route velocity per slip (squirmer slip by function; the Janus particle's by-parts route
//! on a solved concentration). Run: `cargo bench --bench bem_stokes`.

#![allow(clippy::expect_used)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use janus_bem::integrate::QuadratureOptions;
use janus_bem::stokes::operators::assemble_stokes;
use janus_bem::stokes::{SlipData, StokesOptions, StokesProblem, SurfacePoint};
use janus_bem::{BoundarySpace, DenseLu};
use janus_core::JanusParams;
use janus_exact::Squirmer;
use janus_mesh::{sphere, QuadMesh, Shape, SphereKind, SphereOptions};
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{JanusBem, MeshSpec, Singularity};
use nalgebra::{Point3, Vector3};
use std::hint::black_box;

fn space(level: u32) -> BoundarySpace {
    let flat = sphere(&SphereOptions {
        kind: SphereKind::Octahedron,
        level,
    })
    .expect("sphere");
    let q = QuadMesh::from_flat(&flat, &Shape::Sphere).expect("quadratic");
    let quad = QuadratureOptions {
        far_ratio: 4.0,
        mid_ratio: 1.2,
        ..QuadratureOptions::default()
    };
    BoundarySpace::quadratic_on_sphere(&q, Point3::origin(), 1.0, &quad).expect("space")
}

fn stokes(c: &mut Criterion) {
    // The two-mode squirmer slip B1 = 1, B2 = 0.7 (janus_exact).
    let squirmer = Squirmer::two_mode(1.0, 0.7);
    let slip = |s: &SurfacePoint| squirmer.slip(&s.x);
    let mut group = c.benchmark_group("bem_stokes");
    group.sample_size(10);
    for level in [1u32, 2] {
        let s = space(level);
        let id = format!("dof{}", 3 * s.n_dofs());
        group.bench_with_input(BenchmarkId::new("assembly", &id), &s, |b, s| {
            b.iter(|| assemble_stokes(black_box(s), &Vector3::zeros(), None))
        });
        let ops = assemble_stokes(&s, &Vector3::zeros(), None);
        let rhs = ops.double.as_ref().subcols(0, 6).to_owned();
        let a = ops.single;
        group.bench_with_input(BenchmarkId::new("factorization", &id), &a, |b, a| {
            b.iter(|| DenseLu::new(black_box(a)).expect("lu"))
        });
        let lu = DenseLu::new(&a).expect("lu");
        group.bench_with_input(BenchmarkId::new("six_rigid_solves", &id), &rhs, |b, rhs| {
            b.iter(|| lu.solve_many(black_box(rhs)).expect("solve"))
        });
        let p = StokesProblem::new(s.clone(), &StokesOptions::default().fast_quadrature())
            .expect("problem");
        group.bench_function(BenchmarkId::new("reciprocal_velocity_per_slip", &id), |b| {
            b.iter(|| {
                p.velocity_reciprocal(&SlipData::Function(&slip))
                    .expect("velocity")
            })
        });
    }
    // The Janus particle: Laplace level 3, Stokes on a coarse exact-sphere Janus mesh; per
    // configuration = Laplace solve + by-parts reciprocal integral.
    let bem = JanusBem::new(0.0, &MeshSpec::new(3)).expect("laplace");
    let params = JanusParams::new(0.0, -2.0, 1.0).expect("params");
    for level in [1u32, 2] {
        let route = StokesRoute::with_mesh(
            &bem,
            StokesMesh::Janus {
                level,
                exact_sphere: true,
            },
            &StokesOptions::default().fast_quadrature(),
        )
        .expect("route");
        let id = format!("dof{}", 3 * route.problem().space().n_dofs());
        let sol = bem
            .solve(Singularity {
                alpha: 10.0,
                r: 2.0,
                theta: 0.9,
            })
            .expect("solve");
        group.bench_function(BenchmarkId::new("janus_reciprocal_per_config", &id), |b| {
            b.iter(|| route.velocity(black_box(&sol), &params).expect("velocity"))
        });
        group.bench_function(
            BenchmarkId::new("janus_laplace_solve_plus_velocity", &id),
            |b| {
                b.iter(|| {
                    let sol = bem
                        .solve(Singularity {
                            alpha: 10.0,
                            r: 2.0,
                            theta: black_box(0.9),
                        })
                        .expect("solve");
                    route.velocity(&sol, &params).expect("velocity")
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, stokes);
criterion_main!(benches);
