//! Exact manufactured cases: jump relations and spectra on the unit sphere, Neumann data P_l, the
//! uniform-flux sphere, the point source with its closed-form Neumann image; input validation.

use janus_bem::assembly::assemble;
use janus_bem::solver::matvec;
use janus_bem::{
    BoundarySpace, ExteriorNeumann, GmresOptions, LaplaceKernel, NeumannData, QuadratureOptions,
    SolverKind,
};
use janus_mesh::{sphere, QuadMesh, Shape, SphereKind, SphereOptions};
use janus_particle::{JanusBem, MeshSpec, ParticleError, Singularity};
use nalgebra::Point3;
use std::f64::consts::PI;

fn mesh(level: u32) -> QuadMesh {
    let flat = sphere(&SphereOptions {
        kind: SphereKind::Icosahedron,
        level,
    })
    .unwrap();
    QuadMesh::from_flat(&flat, &Shape::Sphere).unwrap()
}

fn exact_space(level: u32) -> BoundarySpace {
    BoundarySpace::quadratic_on_sphere(
        &mesh(level),
        Point3::origin(),
        1.0,
        &QuadratureOptions::default(),
    )
    .unwrap()
}

fn legendre(l: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if l == 0 {
        return 1.0;
    }
    for k in 2..=l {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    p1
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn double_layer_of_one_is_minus_one_half_and_single_layer_eigenvalues_are_one_over_2l_plus_1() {
    // On the exact sphere geometry the only errors are quadrature and (for V) the P2 interpolation of
    // P_l; K 1 involves no interpolation (the basis sums to one), so it is -1/2 to quadrature accuracy.
    let mut v_err = Vec::new();
    for level in [1u32, 2] {
        let s = exact_space(level);
        let op = assemble(&s, &LaplaceKernel);
        let n = s.n_dofs();
        let ones = vec![1.0; n];
        let k1 = matvec(&op.components[1], &ones);
        let k_err = k1.iter().map(|k| (k + 0.5).abs()).fold(0.0, f64::max);
        assert!(k_err < 2e-8, "level {level}: max |K1 + 1/2| = {k_err:e}");
        let mut e: f64 = 0.0;
        for l in 0..=4 {
            let p: Vec<f64> = s.nodes().iter().map(|x| legendre(l, x.z)).collect();
            let vp = matvec(&op.components[0], &p);
            let want: Vec<f64> = p.iter().map(|v| v / (2.0 * l as f64 + 1.0)).collect();
            e = e.max(max_abs_diff(&vp, &want));
        }
        v_err.push(e);
    }
    // Measured 1.3e-3, 9.6e-5: order ~4 in h (level ratio 2).
    assert!(
        v_err[1] < 3e-4 && v_err[0] / v_err[1] > 8.0,
        "V errors {v_err:?}"
    );
}

#[test]
fn neumann_data_p_l_gives_minus_p_l_over_l_plus_1() {
    // du/dn = P_l(cos theta) on r = 1, exact exterior solution u = -P_l r^-(l+1) / (l+1).
    let mut errs = Vec::new();
    for level in [1u32, 2] {
        let op = ExteriorNeumann::new(exact_space(level), SolverKind::Lu).unwrap();
        let mut e: f64 = 0.0;
        for l in 0..=4 {
            let nodes = op.space().nodes();
            let g: Vec<f64> = nodes.iter().map(|x| legendre(l, x.z)).collect();
            let sol = op.solve(&NeumannData::nodal(g)).unwrap();
            assert!(sol.residual < 1e-12);
            let want: Vec<f64> = nodes
                .iter()
                .map(|x| -legendre(l, x.z) / (l as f64 + 1.0))
                .collect();
            e = e.max(max_abs_diff(&sol.u, &want));
        }
        errs.push(e);
    }
    assert!(
        errs[1] < 5e-4 && errs[0] / errs[1] > 6.0,
        "P_l errors {errs:?}"
    );
}

#[test]
fn uniform_flux_sphere_has_c_equal_one_over_r() {
    // -dC/dn = 1 on the unit sphere: C = 1/r, so C = 1 on the surface. Given as one group constant,
    // the data are integrated exactly and the constant mode of the operator is exact.
    let s = exact_space(1);
    let n_el = s.elements().len();
    let s = s.with_groups(vec![0; n_el]).unwrap();
    let n = s.n_dofs();
    let op = ExteriorNeumann::new(s, SolverKind::Lu).unwrap();
    let sol = op
        .solve(&NeumannData {
            nodal: vec![0.0; n],
            group: vec![-1.0],
        })
        .unwrap();
    let e = sol.u.iter().map(|u| (u - 1.0).abs()).fold(0.0, f64::max);
    assert!(e < 1e-9, "max |C - 1| = {e:e}");
    // The representation formula off the surface: C = 1/r.
    let data = NeumannData {
        nodal: vec![0.0; n],
        group: vec![-1.0],
    };
    let pts: Vec<_> = [1.01, 1.5, 3.0]
        .iter()
        .map(|&r| nalgebra::Vector3::new(0.3, -0.4, 0.866_025_403_784_438_6).normalize() * r)
        .collect();
    let vals = janus_bem::field::exterior_values(op.space(), &sol.u, &data, &pts).unwrap();
    for (p, v) in pts.iter().zip(vals) {
        // The far-field 7-point rule on curved elements limits this to ~1e-6 (measured 4.4e-7 at r = 3).
        assert!((v - 1.0 / p.norm()).abs() < 2e-6, "C({}) = {v}", p.norm());
    }
}

/// The representation formula's fast path (u and g interpolated once at the rule points) against the
/// moment path, with nodal and group data, at points on all three rules.
#[test]
fn exterior_fast_path_equals_the_moment_path() {
    let s = exact_space(1);
    let n_el = s.elements().len();
    let s = s.with_groups((0..n_el).map(|e| e % 2).collect()).unwrap();
    let op = ExteriorNeumann::new(s, SolverKind::Lu).unwrap();
    let data = NeumannData {
        nodal: op
            .space()
            .nodes()
            .iter()
            .map(|x| legendre(2, x.z) + 0.3 * x.x)
            .collect(),
        group: vec![0.2, -0.5],
    };
    let sol = op.solve(&data).unwrap();
    let pts: Vec<_> = [1.005, 1.05, 1.3, 2.0, 9.0]
        .iter()
        .flat_map(|&r| {
            [(0.3f64, 0.2f64), (1.5, 2.0), (2.6, -1.0)].map(|(t, p)| {
                nalgebra::Vector3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos()) * r
            })
        })
        .collect();
    let a = janus_bem::field::exterior_values(op.space(), &sol.u, &data, &pts).unwrap();
    let b = janus_bem::field::exterior_values_reference(op.space(), &sol.u, &data, &pts).unwrap();
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-13 * scale, "{x} {y}");
    }
}

#[test]
fn gmres_matches_lu_and_reports_its_residual() {
    let s = exact_space(1);
    let lu = ExteriorNeumann::new(s.clone(), SolverKind::Lu).unwrap();
    let opts = GmresOptions {
        tolerance: 1e-12,
        ..GmresOptions::default()
    };
    let it = ExteriorNeumann::new(s, SolverKind::Gmres(opts)).unwrap();
    let g: Vec<f64> = lu
        .space()
        .nodes()
        .iter()
        .map(|x| legendre(3, x.z) + x.x)
        .collect();
    let a = lu.solve(&NeumannData::nodal(g.clone())).unwrap();
    let b = it.solve(&NeumannData::nodal(g)).unwrap();
    assert!(
        b.iterations > 0 && b.iterations < 40,
        "{} iterations",
        b.iterations
    );
    assert!(b.residual < 1e-11);
    assert!(max_abs_diff(&a.u, &b.u) < 1e-10);
}

#[test]
fn point_source_matches_the_closed_form_neumann_image() {
    // No truncation in the reference: the Kelvin image plus its line sink.
    let theta = 0.3 * PI;
    let bem = JanusBem::new(0.0, &MeshSpec::new(2)).unwrap();
    for (r, tol_c, tol_g) in [(2.0, 5e-4, 1e-2), (4.0, 5e-5, 1e-3), (1.2, 8e-2, 0.4)] {
        let sol = bem
            .solve_impermeable(Singularity {
                alpha: 1.0,
                r,
                theta,
            })
            .unwrap();
        let e = sol.surface_errors(false).unwrap();
        assert!(
            e.c_recovered < tol_c && e.c_interpolant < 2.0 * tol_c,
            "R = {r}: {e:?}"
        );
        assert!(e.grad_recovered < tol_g, "R = {r}: {e:?}");
        // Exterior points along the line to the singularity and off it.
        let pts = [(1.05, 0.4, 0.3), (1.5, 2.0, -1.0), (3.0, 1.0, 2.0)];
        let got = sol.exterior_concentration(&pts).unwrap();
        for (&(rp, ts, ps), c) in pts.iter().zip(got) {
            let n = janus_core::frame::OrientationFrame::new(theta)
                .normal_and_e_theta(ts, ps)
                .0;
            let want = janus_series::singular_field::concentration(r, rp, n[0]);
            assert!(
                (c - want).abs() < 20.0 * tol_c * want.abs().max(0.1),
                "R = {r}, r_p = {rp}: {c} vs {want}"
            );
        }
    }
}

#[test]
fn point_source_converges_at_order_three_in_c_and_recovered_gradient_beats_the_interpolant() {
    let sing = Singularity {
        alpha: 1.0,
        r: 2.0,
        theta: 0.9,
    };
    let e: Vec<_> = [1u32, 2]
        .iter()
        .map(|&l| {
            let bem = JanusBem::new(0.0, &MeshSpec::new(l)).unwrap();
            let e = bem
                .solve_impermeable(sing)
                .unwrap()
                .surface_errors(false)
                .unwrap();
            (bem.dofs() as f64, e)
        })
        .collect();
    let order = |a: f64, b: f64| 2.0 * (a / b).ln() / (e[1].0 / e[0].0).ln();
    assert!(
        order(e[0].1.c_interpolant, e[1].1.c_interpolant) > 2.7,
        "{e:?}"
    );
    assert!(
        order(e[0].1.grad_interpolant, e[1].1.grad_interpolant) > 1.6,
        "{e:?}"
    );
    assert!(
        e[1].1.grad_recovered < 0.5 * e[1].1.grad_interpolant,
        "{e:?}"
    );
}

#[test]
fn bad_scene_parameters_are_typed_errors() {
    assert!(matches!(
        JanusBem::new(1.0, &MeshSpec::new(1)),
        Err(ParticleError::InvalidParameter { name: "chi", .. })
    ));
    assert!(matches!(
        JanusBem::new(f64::NAN, &MeshSpec::new(1)),
        Err(ParticleError::InvalidParameter { name: "chi", .. })
    ));
    let bem = JanusBem::new(0.3, &MeshSpec::new(1)).unwrap();
    let ok = Singularity {
        alpha: 1.0,
        r: 2.0,
        theta: 0.0,
    };
    for (sing, what) in [
        (Singularity { r: 1.0, ..ok }, "on"),
        (Singularity { r: 0.5, ..ok }, "inside"),
    ] {
        assert!(
            matches!(
                bem.solve(sing),
                Err(ParticleError::SingularityInside { .. })
            ),
            "{what}"
        );
    }
    for sing in [
        Singularity {
            alpha: f64::NAN,
            ..ok
        },
        Singularity { r: f64::NAN, ..ok },
        Singularity {
            theta: f64::INFINITY,
            ..ok
        },
    ] {
        assert!(matches!(
            bem.solve(sing),
            Err(ParticleError::InvalidParameter { .. })
        ));
    }
    let sol = bem.solve(ok).unwrap();
    assert!(matches!(
        sol.velocity(f64::NAN, 1.0),
        Err(ParticleError::InvalidParameter { name: "beta", .. })
    ));
    assert!(sol.exterior_concentration(&[(0.5, 0.0, 0.0)]).is_err());
}
