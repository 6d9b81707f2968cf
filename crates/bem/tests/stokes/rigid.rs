//! Exact Stokes answers: the squirmer's field (Blake 1971) near and far, the prolate spheroid's
//! resistance (Oberbeck; Chwang and Wu 1975), and the two routes to (U, Omega). References from
//! janus-exact.

use janus_bem::integrate::QuadratureOptions;
use janus_bem::stokes::{
    FlowField, FlowOptions, SlipData, StokesOptions, StokesProblem, SurfacePoint,
};
use janus_bem::BoundarySpace;
use janus_exact::{prolate_spheroid, Squirmer};
use janus_mesh::{sphere, spheroid, QuadMesh, Shape, SphereKind, SphereOptions, SpheroidOptions};
use nalgebra::{Point3, Vector3};
use std::f64::consts::PI;

#[test]
fn squirmer_on_the_exact_sphere_velocity_and_field() {
    let flat = sphere(&SphereOptions {
        kind: SphereKind::Octahedron,
        level: 2,
    })
    .unwrap();
    let q = QuadMesh::from_flat(&flat, &Shape::Sphere).unwrap();
    let space = BoundarySpace::quadratic_on_sphere(
        &q,
        Point3::origin(),
        1.0,
        &QuadratureOptions::default(),
    )
    .unwrap();
    let p = StokesProblem::new(space, &StokesOptions::default().fast_quadrature()).unwrap();
    let squirmer = Squirmer::two_mode(-0.8, 1.3);
    let f = |s: &SurfacePoint| squirmer.slip(&s.x);
    let u = Vector3::z() * squirmer.speed();
    let rec = p.velocity_reciprocal(&SlipData::Function(&f)).unwrap();
    let full = p.solve_full(&SlipData::Function(&f)).unwrap();
    assert!((rec.u - u).norm() / u.norm() < 1e-6, "{:?}", rec.u);
    assert!(
        (full.velocity.u - u).norm() / u.norm() < 1e-5,
        "{:?}",
        full.velocity.u
    );
    let ff = FlowField::new(&p, &full, &FlowOptions::default());
    for r in [1.05, 1.1, 1.5, 3.0, 5.0] {
        for i in 0..8 {
            let ct = -0.9 + 1.8 * i as f64 / 7.0;
            let st = (1.0f64 - ct * ct).sqrt();
            let ph = 0.7 * i as f64;
            let x = Vector3::new(st * ph.cos(), st * ph.sin(), ct) * r;
            let want = squirmer.velocity(&x);
            let e = (ff.velocity(&x).unwrap() - want).norm() / want.norm();
            assert!(e < 2e-2, "r {r}, point {i}: {e:e}");
        }
    }
}

/// Chwang and Wu (1975): drag `6 pi mu c U C` with `c` the semi-major axis.
#[test]
fn prolate_spheroid_resistance_along_and_across() {
    let (a, c) = (1.0f64, 2.0f64);
    let (c_axial, c_trans) = prolate_spheroid::drag_factors(a, c);
    let flat = spheroid(&SpheroidOptions {
        equatorial: a,
        polar: c,
        level: 1,
    })
    .unwrap();
    let q = QuadMesh::from_flat(
        &flat,
        &Shape::Spheroid {
            equatorial: a,
            polar: c,
        },
    )
    .unwrap();
    let space = BoundarySpace::quadratic(&q, &QuadratureOptions::default()).unwrap();
    let p = StokesProblem::new(space, &StokesOptions::default().fast_quadrature()).unwrap();
    let r = p.resistance();
    let ea = r[(2, 2)] / (6.0 * PI * c * c_axial) - 1.0;
    let ex = r[(0, 0)] / (6.0 * PI * c * c_trans) - 1.0;
    let ey = r[(1, 1)] / (6.0 * PI * c * c_trans) - 1.0;
    assert!(
        ea.abs() < 1e-3 && ex.abs() < 1e-3 && ey.abs() < 1e-3,
        "{ea:e} {ex:e} {ey:e}"
    );
    // Symmetric (Lorentz reciprocity), to discretization accuracy.
    for i in 0..6 {
        for j in 0..i {
            assert!(
                (r[(i, j)] - r[(j, i)]).abs() < 1e-3 * r[(0, 0)],
                "R[{i},{j}]"
            );
        }
    }
    // The routes agree for a non-axisymmetric slip on a non-spherical body.
    let f = |s: &SurfacePoint| {
        let t = Vector3::new(0.3, -1.0, 0.5).cross(&s.n);
        t * (1.0 + s.x.x)
    };
    let rec = p.velocity_reciprocal(&SlipData::Function(&f)).unwrap();
    let full = p.solve_full(&SlipData::Function(&f)).unwrap();
    let scale = rec.u.norm().max(rec.omega.norm());
    assert!((rec.u - full.velocity.u).norm() < 1e-3 * scale);
    assert!((rec.omega - full.velocity.omega).norm() < 1e-3 * scale);
    assert!(full.net_force.iter().all(|v| v.abs() < 1e-8));
}
