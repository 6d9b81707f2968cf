//! Exact manufactured cases on the unit sphere: jump relations and spectra, Neumann data P_l, the
//! uniform-flux sphere (references from `janus_exact::laplace_sphere`); the representation formula's
//! fast path against its reference; GMRES against LU.

use janus_bem::assembly::assemble;
use janus_bem::solver::matvec;
use janus_bem::{
    BoundarySpace, ExteriorNeumann, GmresOptions, LaplaceKernel, NeumannData, QuadratureOptions,
    SolverKind,
};
use janus_exact::laplace_sphere::{neumann_harmonic, single_layer_eigenvalue, uniform_flux};
use janus_exact::legendre::legendre_p;
use janus_mesh::{sphere, QuadMesh, Shape, SphereKind, SphereOptions};
use nalgebra::Point3;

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

/// `P_l(cos theta)` at every node of `s`.
fn legendre_at_nodes(s: &BoundarySpace, l: usize) -> Vec<f64> {
    s.nodes().iter().map(|x| legendre_p(l, x.z)).collect()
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
            let p = legendre_at_nodes(&s, l);
            let vp = matvec(&op.components[0], &p);
            let want: Vec<f64> = p.iter().map(|v| v * single_layer_eigenvalue(l)).collect();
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
            let g = legendre_at_nodes(op.space(), l);
            let sol = op.solve(&NeumannData::nodal(g)).unwrap();
            assert!(sol.residual < 1e-12);
            let want: Vec<f64> = nodes
                .iter()
                .map(|x| neumann_harmonic(l, 1.0, x.z))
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
        assert!(
            (v - uniform_flux(1.0, p.norm())).abs() < 2e-6,
            "C({}) = {v}",
            p.norm()
        );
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
            .map(|x| legendre_p(2, x.z) + 0.3 * x.x)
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
        .map(|x| legendre_p(3, x.z) + x.x)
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
