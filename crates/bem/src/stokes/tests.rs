//! Tests of the Stokes solver against exact solutions (sphere, squirmer) and identities. Meshes are
//! small (the sphere at icosahedron level 1 has 80 curved elements); the convergence tables are in
//! `docs/bem-stokes.md` and the larger integration tests in `crates/bem/tests/stokes`. Exact answers
//! from janus-exact.

use super::kernels::Stresslet;
use super::*;
use crate::error::BemError;
use crate::integrate::{element_moments, QuadratureOptions, TargetLocation};
use crate::kernel::Target;
use crate::space::BoundarySpace;
use janus_exact::{rigid_sphere, Squirmer};
use janus_mesh::{sphere, QuadMesh, Shape, SphereKind, SphereOptions};
use nalgebra::{Point3, Vector3};

fn sphere_space(kind: SphereKind, level: u32, exact: bool) -> BoundarySpace {
    let flat = sphere(&SphereOptions { kind, level }).unwrap();
    let q = QuadMesh::from_flat(&flat, &Shape::Sphere).unwrap();
    let quad = QuadratureOptions::default();
    if exact {
        BoundarySpace::quadratic_on_sphere(&q, Point3::origin(), 1.0, &quad).unwrap()
    } else {
        BoundarySpace::quadratic(&q, &quad).unwrap()
    }
}

fn problem(kind: SphereKind, level: u32, exact: bool) -> StokesProblem {
    StokesProblem::new(
        sphere_space(kind, level, exact),
        &StokesOptions::default().fast_quadrature(),
    )
    .unwrap()
}

fn squirmer_slip(x: &Vector3<f64>, b1: f64, b2: f64) -> Vector3<f64> {
    Squirmer::two_mode(b1, b2).slip(x)
}

/// The exact-sphere problem on the icosahedron level 1 and the squirmer slip at its nodes.
fn squirmer_on_icosphere(b1: f64, b2: f64) -> (StokesProblem, Vec<Vector3<f64>>) {
    let p = problem(SphereKind::Icosahedron, 1, true);
    let nodal = p
        .space()
        .nodes()
        .iter()
        .map(|x| squirmer_slip(&x.coords, b1, b2))
        .collect();
    (p, nodal)
}

/// Blake (1971), lab frame, swimming along +z with `U = 2 B1 / 3`.
fn blake(x: &Vector3<f64>, b1: f64, b2: f64) -> Vector3<f64> {
    Squirmer::two_mode(b1, b2).velocity(x)
}

/// `(1/8pi) int_S T_ijk n_k dS = delta_ij` inside, `delta_ij / 2` on `S` (the assembled row sums at the
/// nodes), `0` outside; the single layer of the normal vanishes on `S` (incompressibility).
#[test]
fn double_layer_of_a_constant_and_single_layer_of_the_normal() {
    let space = sphere_space(SphereKind::Icosahedron, 1, false);
    let quad = QuadratureOptions::default();
    for (x, want) in [
        (Vector3::new(0.1, -0.2, 0.15), 1.0),
        (Vector3::new(0.0, 0.0, 0.9), 1.0),
        (Vector3::new(1.3, 0.4, -0.2), 0.0),
        (Vector3::new(0.0, 0.0, 1.05), 0.0),
    ] {
        let t = Target {
            x,
            n: Vector3::zeros(),
        };
        let mut s = [0.0; 9];
        for elem in space.prepared() {
            let m = element_moments(&Stresslet, &t, elem, TargetLocation::Off, &quad);
            for a in 0..6 {
                for (v, d) in s.iter_mut().zip(m[a]) {
                    *v += d;
                }
            }
        }
        for i in 0..3 {
            for j in 0..3 {
                let w = if i == j { want } else { 0.0 };
                assert!(
                    (s[i * 3 + j] - w).abs() < 1e-7,
                    "x {x:?} ({i},{j}): {}",
                    s[i * 3 + j]
                );
            }
        }
    }
    let ops = operators::assemble_stokes(&space, &Vector3::zeros(), None);
    let normals: Vec<f64> = space
        .node_normals()
        .iter()
        .flat_map(|v| [v.x, v.y, v.z])
        .collect();
    let vn = crate::solver::matvec(&ops.single, &normals);
    let worst = vn.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    // O(h^2) (the nodal normals interpolate the curved elements' normals).
    assert!(worst < 2e-3, "V n = {worst:e}");
    // At the nodes of the exact (smooth) sphere the principal value is I/2; on the P2 interpolant the
    // nodes sit on O(h^2) kinks and it is not (which is why the free term comes from the row sums).
    let smooth = sphere_space(SphereKind::Icosahedron, 1, true);
    let ops = operators::assemble_stokes(&smooth, &Vector3::zeros(), None);
    let n = smooth.n_dofs();
    for i in 0..n {
        for a in 0..3 {
            for b in 0..3 {
                let row: f64 = (0..n).map(|j| ops.double[(3 * i + a, 3 * j + b)]).sum();
                let want = if a == b { 0.5 } else { 0.0 };
                assert!(
                    (row - want).abs() < 1e-8,
                    "row sum ({a},{b}) at node {i}: {row}"
                );
            }
        }
    }
}

/// On the unit sphere `(1/8pi) int_S G dS = (2/3) I` at a surface point.
#[test]
fn single_layer_of_a_constant_on_the_sphere() {
    let space = sphere_space(SphereKind::Icosahedron, 1, true);
    let ops = operators::assemble_stokes(&space, &Vector3::zeros(), None);
    let n = space.n_dofs();
    for i in [0, n / 3, n - 1] {
        for a in 0..3 {
            for b in 0..3 {
                let s: f64 = (0..n).map(|j| ops.single[(3 * i + a, 3 * j + b)]).sum();
                let want = if a == b { 2.0 / 3.0 } else { 0.0 };
                assert!((s - want).abs() < 1e-8, "{s} vs {want}");
            }
        }
    }
}

/// Rigid sphere: drag `6 pi mu a U`, uniform traction `-3 mu U / (2a)`, torque `8 pi mu a^3 Omega`, a
/// diagonal resistance matrix; with viscosity 2 and a shifted centre everything scales and shifts.
#[test]
fn rigid_sphere_drag_traction_torque() {
    let p = problem(SphereKind::Icosahedron, 1, true);
    let r = p.resistance();
    let (drag, torque) = (
        rigid_sphere::drag_coefficient(1.0, 1.0),
        rigid_sphere::torque_coefficient(1.0, 1.0),
    );
    for k in 0..3 {
        assert!((r[(k, k)] / drag - 1.0).abs() < 2e-6, "drag {}", r[(k, k)]);
        assert!(
            (r[(k + 3, k + 3)] / torque - 1.0).abs() < 5e-5,
            "torque {}",
            r[(k + 3, k + 3)]
        );
    }
    for i in 0..6 {
        for j in 0..6 {
            if i != j {
                assert!(r[(i, j)].abs() < 1e-5, "R[{i},{j}] = {}", r[(i, j)]);
            }
        }
    }
    let f = p.mode_traction(1).unwrap();
    // Mode 1 is the unit translation along y: the uniform traction -3 mu U / (2a).
    let traction = rigid_sphere::translating_traction(1.0, 1.0, &Vector3::y());
    for j in 0..p.space().n_dofs() {
        let d = (Vector3::new(f[3 * j], f[3 * j + 1], f[3 * j + 2]) - traction).norm();
        assert!(d < 2e-4, "traction at node {j}: {d:e}");
    }
    let x0 = Vector3::new(0.3, 0.0, 0.0);
    let q = StokesProblem::new(
        sphere_space(SphereKind::Octahedron, 1, true),
        &StokesOptions::default()
            .with_viscosity(2.0)
            .unwrap()
            .with_centre(x0),
    )
    .unwrap();
    let r = q.resistance();
    // About x0: the torque of a translation is x0-lever, L = (0 - x0) x F.
    let exact = rigid_sphere::resistance(2.0, 1.0, &Vector3::zeros(), &x0);
    assert!((r[(0, 0)] / exact[(0, 0)] - 1.0).abs() < 1e-5);
    let want = exact[(4, 4)];
    assert!(
        (r[(4, 4)] / want - 1.0).abs() < 1e-3,
        "{} vs {want}",
        r[(4, 4)]
    );
}

/// The squirmer: `U = 2 B1 / 3` by both routes (which agree), zero rotation, the Blake field.
#[test]
fn squirmer_velocity_routes_and_field() {
    let (b1, b2) = (1.0, 0.7);
    let p = problem(SphereKind::Icosahedron, 1, true);
    let slip = move |q: &SurfacePoint| squirmer_slip(&q.x, b1, b2);
    let rec = p.velocity_reciprocal(&SlipData::Function(&slip)).unwrap();
    let full = p.solve_full(&SlipData::Function(&slip)).unwrap();
    let u = Vector3::z() * (2.0 * b1 / 3.0);
    assert!((rec.u - u).norm() < 1e-5, "reciprocal {:?}", rec.u);
    assert!(
        (full.velocity.u - u).norm() < 2e-5,
        "full {:?}",
        full.velocity.u
    );
    assert!(rec.omega.norm() < 1e-8 && full.velocity.omega.norm() < 1e-8);
    assert!((rec.u - full.velocity.u).norm() < 2e-5);
    assert!(full.residual < 1e-10);
    assert!(
        full.net_force.iter().all(|v| v.abs() < 1e-8),
        "{:?}",
        full.net_force
    );
    // The same slip as nodal values.
    let nodal: Vec<Vector3<f64>> = p
        .space()
        .nodes()
        .iter()
        .map(|x| squirmer_slip(&x.coords, b1, b2))
        .collect();
    let rn = p.velocity_reciprocal(&SlipData::Nodal(&nodal)).unwrap();
    assert!((rn.u - u).norm() < 1e-4, "nodal {:?}", rn.u);
    let ff = FlowField::new(&p, &full, &FlowOptions::default());
    for r in [1.05, 1.1, 2.0, 5.0] {
        for (th, ph) in [(0.3f64, 0.2f64), (1.4, 2.0), (2.6, -1.0)] {
            let x = Vector3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()) * r;
            let got = ff.velocity(&x).unwrap();
            let want = blake(&x, b1, b2);
            let e = (got - want).norm() / want.norm();
            assert!(e < 3e-2, "r {r} theta {th}: {e:e}");
        }
    }
}

/// Bad input: typed errors carrying the offending value, never NaN.
#[test]
fn errors_carry_the_offending_value() {
    assert!(matches!(
        StokesOptions::default().with_viscosity(-1.0),
        Err(BemError::InvalidOption { value, .. }) if value == -1.0
    ));
    assert!(StokesOptions::default().with_viscosity(f64::NAN).is_err());
    let q = QuadratureOptions {
        far_ratio: 0.1,
        ..QuadratureOptions::default()
    };
    assert!(matches!(
        StokesOptions::default().with_quadrature(q),
        Err(BemError::InvalidOption {
            name: "far_ratio",
            ..
        })
    ));
    let p = problem(SphereKind::Octahedron, 1, false);
    let short = vec![Vector3::zeros(); 3];
    assert!(matches!(
        p.velocity_reciprocal(&SlipData::Nodal(&short)),
        Err(BemError::Length { actual: 3, .. })
    ));
    let nan = |_: &SurfacePoint| Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        p.velocity_reciprocal(&SlipData::Function(&nan)),
        Err(BemError::NonFinite { .. })
    ));
    assert!(matches!(
        p.solve_full(&SlipData::Function(&nan)),
        Err(BemError::NonFinite { .. })
    ));
    let bad = [SlipSample {
        element: 10_000,
        xi: [0.2, 0.2],
        w: 1.0,
        slip: Vector3::x(),
    }];
    assert!(matches!(
        p.velocity_from_samples(&bad),
        Err(BemError::InvalidOption { value, .. }) if value == 10_000.0
    ));
    let zero = |_: &SurfacePoint| Vector3::zeros();
    let full = p.solve_full(&SlipData::Function(&zero)).unwrap();
    let ff = FlowField::new(&p, &full, &FlowOptions::default());
    assert!(matches!(
        ff.velocity(&Vector3::new(0.1, 0.0, 0.2)),
        Err(BemError::NotExterior { .. })
    ));
    let node = p.space().nodes()[0].coords;
    assert!(matches!(
        ff.velocity(&node),
        Err(BemError::NotExterior { .. })
    ));
    assert!(matches!(
        ff.velocity(&Vector3::new(f64::NAN, 0.0, 2.0)),
        Err(BemError::NonFinite { .. })
    ));
}

/// GMRES on the first-kind system converges in a few tens of iterations at these sizes.
#[test]
fn gmres_iterations_are_moderate() {
    let p = problem(SphereKind::Octahedron, 1, true);
    let g = p
        .gmres_diagnostic(
            3,
            &crate::solver::GmresOptions {
                tolerance: 1e-10,
                restart: 100,
                max_iterations: 500,
            },
        )
        .unwrap();
    assert!(g.iterations < 60, "{}", g.iterations);
    let f = p.mode_traction(3).unwrap();
    let d: f64 =
        g.x.iter()
            .zip(f)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
    assert!(d < 1e-7, "GMRES vs LU {d:e}");
}

/// A per-element density that is actually continuous (the squirmer slip at every element's nodes) gives
/// the nodal path's traction, velocity and flow to round-off (no jump part; the angle weights of the
/// nodal mean sum to one).
#[test]
fn per_element_continuous_slip_equals_the_nodal_path() {
    let (b1, b2) = (1.0, 0.7);
    let (p, nodal) = squirmer_on_icosphere(b1, b2);
    let s = p.space();
    let per: Vec<[Vector3<f64>; 6]> = s.elements().iter().map(|d| d.map(|j| nodal[j])).collect();
    let a = p.solve_full(&SlipData::Nodal(&nodal)).unwrap();
    let b = p.solve_full(&SlipData::PerElement(&per)).unwrap();
    assert!(a.element_velocity.is_none() && b.element_velocity.is_some());
    let fmax = a.traction.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (x, y) in a.traction.iter().zip(&b.traction) {
        assert!((x - y).abs() < 1e-12 * fmax, "{x} {y}");
    }
    assert!((a.velocity.u - b.velocity.u).norm() < 1e-13);
    let ra = p.velocity_reciprocal(&SlipData::Nodal(&nodal)).unwrap();
    let rb = p.velocity_reciprocal(&SlipData::PerElement(&per)).unwrap();
    assert!((ra.u - rb.u).norm() < 1e-14 && (ra.omega - rb.omega).norm() < 1e-14);
    let (fa, fb) = (
        FlowField::new(&p, &a, &FlowOptions::default()),
        FlowField::new(&p, &b, &FlowOptions::default()),
    );
    for x in [
        Vector3::new(0.3, 0.2, 1.0),
        Vector3::new(-1.5, 0.4, 0.2),
        Vector3::new(0.0, 0.1, -4.0),
    ] {
        let (ua, ub) = (fa.velocity(&x).unwrap(), fb.velocity(&x).unwrap());
        assert!((ua - ub).norm() < 1e-12 * ua.norm(), "{ua:?} {ub:?}");
        // and the field is the squirmer's (the existing accuracy, as in the nodal test).
        let want = blake(&x, b1, b2);
        assert!((ub - want).norm() < 3e-2 * want.norm());
    }
}

/// The field's fast path (densities interpolated once at the rule points) against the moment path, for
/// nodal and per-element solutions, at points that use the far, the mid and the adaptive rules.
#[test]
fn flow_fast_path_equals_the_moment_path() {
    let (b1, b2) = (1.0, 0.7);
    let (p, nodal) = squirmer_on_icosphere(b1, b2);
    let s = p.space();
    // A per-element slip that jumps across every edge (each element's own constant added).
    let per: Vec<[Vector3<f64>; 6]> = s
        .elements()
        .iter()
        .enumerate()
        .map(|(e, d)| d.map(|j| nodal[j] + Vector3::new(0.01 * e as f64, 0.0, -0.02)))
        .collect();
    for sol in [
        p.solve_full(&SlipData::Nodal(&nodal)).unwrap(),
        p.solve_full(&SlipData::PerElement(&per)).unwrap(),
    ] {
        let ff = FlowField::new(&p, &sol, &FlowOptions::default());
        for r in [1.01, 1.05, 1.3, 2.0, 8.0] {
            for (th, ph) in [(0.3f64, 0.2f64), (1.5, 2.0), (2.6, -1.0)] {
                let x = Vector3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()) * r;
                let (a, b) = (ff.velocity(&x).unwrap(), ff.velocity_reference(&x).unwrap());
                assert!(
                    (a - b).norm() < 1e-12 * b.norm().max(1e-3),
                    "r {r}: {a:?} {b:?}"
                );
            }
        }
        assert!(ff.velocity(&Vector3::new(0.1, 0.2, 0.3)).is_err());
    }
}

/// The flow of a per-element rigid-body surface velocity without traction is minus its double layer,
/// which vanishes outside: also with the per-element constant subtraction.
#[test]
fn per_element_double_layer_of_a_rigid_motion_vanishes_outside() {
    let p = problem(SphereKind::Icosahedron, 1, true);
    let s = p.space();
    let (u, w) = (Vector3::new(0.3, -0.5, 0.8), Vector3::new(-0.2, 0.6, 0.1));
    let rigid = |x: &Vector3<f64>| u + w.cross(x);
    let n = s.n_dofs();
    let sol = TractionSolution {
        velocity: RigidVelocity { u, omega: w },
        traction: vec![0.0; 3 * n],
        surface_velocity: s
            .nodes()
            .iter()
            .flat_map(|x| {
                let v = rigid(&x.coords);
                [v.x, v.y, v.z]
            })
            .collect(),
        element_velocity: Some(
            s.elements()
                .iter()
                .map(|d| d.map(|j| rigid(&s.nodes()[j].coords)))
                .collect(),
        ),
        residual: 0.0,
        net_force: [0.0; 6],
    };
    let ff = FlowField::new(&p, &sol, &FlowOptions::default());
    for x in [
        Vector3::new(0.0, 0.0, 1.03),
        Vector3::new(0.8, -0.7, 0.3),
        Vector3::new(2.0, 1.0, -1.0),
    ] {
        let v = ff.velocity(&x).unwrap();
        // 7.7e-5 at r = 1.03 (the rotation is not constant, so its double layer keeps a
        // near-singular part there), round-off far away.
        assert!(v.norm() < 2e-4, "{x:?}: {v:?}");
    }
}

/// The mass matrix on unknowns of one's own numbering ([`adjoint::MassMatrix::with_unknowns`]) against
/// the space's own ([`adjoint::MassMatrix::new`]): the same operator under a renumbering of the whole
/// space, and on one cap (elements with centre `z > 0.3`) the same projection as the space's matrix on
/// the cap's points with unit points on the off-cap nodes (which keep those rows diagonal and zero).
#[test]
fn mass_matrix_on_own_unknowns_equals_the_space_path() {
    use super::adjoint::MassMatrix;
    use super::surface::QuadPoint;
    let p = problem(SphereKind::Icosahedron, 1, true);
    let s = p.space();
    let (n, nb) = (s.n_dofs(), s.order().nodes());
    let rule = p.surface_rule();
    let full = MassMatrix::new(s, rule);
    // A reversed numbering of all nodes.
    let map: Vec<Option<[usize; 6]>> = s
        .elements()
        .iter()
        .map(|d| Some(d.map(|j| n - 1 - j)))
        .collect();
    let rev = MassMatrix::with_unknowns(n, nb, &map, rule).unwrap();
    let x: Vec<f64> = (0..n).map(|j| (0.37 * j as f64).sin()).collect();
    let xr: Vec<f64> = (0..n).map(|j| x[n - 1 - j]).collect();
    let (y, yr) = (full.apply(&x), rev.apply(&xr));
    let ymax = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for j in 0..n {
        assert!((y[j] - yr[n - 1 - j]).abs() < 1e-13 * ymax, "row {j}");
    }
    // One cap.
    let cap: Vec<bool> = s.prepared().iter().map(|el| el.centre.z > 0.3).collect();
    let cap_rule: Vec<QuadPoint> = rule
        .iter()
        .filter(|q| cap[q.point.element])
        .copied()
        .collect();
    let mut unknown = vec![None; n];
    let mut m = 0;
    for (e, d) in s.elements().iter().enumerate() {
        if cap[e] {
            for &j in d.iter().take(nb) {
                if unknown[j].is_none() {
                    unknown[j] = Some(m);
                    m += 1;
                }
            }
        }
    }
    let map: Vec<Option<[usize; 6]>> = s
        .elements()
        .iter()
        .enumerate()
        .map(|(e, d)| cap[e].then(|| d.map(|j| unknown[j].unwrap_or(0))))
        .collect();
    let own = MassMatrix::with_unknowns(m, nb, &map, &cap_rule).unwrap();
    let mut padded = cap_rule.clone();
    for q in rule {
        let e = q.point.element;
        if !cap[e] {
            for (a, &j) in s.elements()[e].iter().enumerate().take(nb) {
                if unknown[j].is_none() {
                    let mut shape = [0.0; 6];
                    shape[a] = 1.0;
                    padded.push(QuadPoint {
                        point: q.point,
                        w: 1.0,
                        shape,
                    });
                }
            }
        }
    }
    let padded = MassMatrix::new(s, &padded);
    // Right-hand side int phi_j f dS of a smooth f on the cap.
    let (mut b, mut b_own) = (vec![0.0; n], vec![0.0; m]);
    for q in &cap_rule {
        let f = q.point.x.x + 2.0 * q.point.x.y * q.point.x.z;
        for (a, &j) in s.elements()[q.point.element].iter().enumerate().take(nb) {
            b[j] += q.w * q.shape[a] * f;
            if let Some(k) = unknown[j] {
                b_own[k] += q.w * q.shape[a] * f;
            }
        }
    }
    let (x, x_own) = (
        padded.solve(&b, 1e-14).unwrap(),
        own.solve(&b_own, 1e-14).unwrap(),
    );
    let xmax = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for j in 0..n {
        match unknown[j] {
            Some(k) => assert!((x[j] - x_own[k]).abs() < 1e-13 * xmax, "node {j}"),
            None => assert_eq!(x[j], 0.0),
        }
    }
    // The map is checked.
    assert!(MassMatrix::with_unknowns(m - 1, nb, &map, &cap_rule).is_err());
    assert!(MassMatrix::with_unknowns(m, nb, &map, rule).is_err());
    assert!(MassMatrix::with_unknowns(m + 1, nb, &map, &cap_rule).is_err());
}

/// The graded surface rule toward a singular set (the equator of a Janus level-1 exact-sphere mesh):
/// smooth integrands as well as the regular rule, no point on the singular curve, and the log-singular
/// `int_S ln|z| dS = 2 pi int_-1^1 ln|x| dx = -4 pi`.
#[test]
fn graded_surface_rule_integrates_a_log_singularity_at_the_rim() {
    use super::surface::{surface_rule, SingularSet, SlipQuadrature};
    let flat = janus_mesh::janus_sphere(&janus_mesh::JanusOptions::new(0.0, 1)).unwrap();
    let q = QuadMesh::from_flat(&flat, &Shape::JanusSphere { chi: 0.0 }).unwrap();
    let s = BoundarySpace::quadratic_on_sphere(
        &q,
        Point3::origin(),
        1.0,
        &QuadratureOptions::default(),
    )
    .unwrap();
    let rim: Vec<bool> = s.nodes().iter().map(|x| x.z.abs() < 1e-12).collect();
    assert!(rim.iter().any(|&r| r));
    let regular = surface_rule(&s, &SlipQuadrature::default());
    let graded = surface_rule(
        &s,
        &SlipQuadrature {
            singular: SingularSet { nodes: rim },
            ..SlipQuadrature::default()
        },
    );
    let integral = |rule: &[surface::QuadPoint], f: &dyn Fn(&Vector3<f64>) -> f64| -> f64 {
        rule.iter().map(|q| q.w * f(&q.point.x)).sum()
    };
    let smooth = |x: &Vector3<f64>| 1.0 + x.x * x.z * x.z + x.y.powi(3);
    // int_S smooth dS = 4 pi (the odd terms vanish); both rules measured within 1.4e-10.
    let area = 4.0 * std::f64::consts::PI;
    for rule in [&regular, &graded] {
        let a = integral(rule, &smooth);
        assert!((a - area).abs() < 1e-9, "{a}");
    }
    assert!(graded.iter().all(|q| q.point.x.z != 0.0));
    let log = |x: &Vector3<f64>| x.z.abs().ln();
    let exact = -4.0 * std::f64::consts::PI;
    let (lr, lg) = (integral(&regular, &log), integral(&graded, &log));
    // Measured: graded 1.0e-6, regular 7.8e-2.
    assert!((lg - exact).abs() < 3e-6, "graded {lg}");
    assert!((lr - exact).abs() > 1e-2, "regular {lr}");
}
