//! The compressed (H-matrix) collocation operators against the dense assembly on the P2 sphere, and
//! the exterior Neumann solve by preconditioned GMRES on them against dense LU and the exact
//! solution; the memory and time budget.

use janus_bem::assembly::{assemble, DenseOperator};
use janus_bem::hmatrix::collocation::exact_entry;
use janus_bem::hmatrix::neumann::BlockJacobi;
use janus_bem::hmatrix::{CollocationOperator, HBudget, HExteriorNeumann, HMatrixError, HOptions};
use janus_bem::integrate::NodeSingularRules;
use janus_bem::solver::{apply_checked, gmres_operator, matvec, DenseLu};
use janus_bem::{
    BoundarySpace, GmresOptions, LaplaceDoubleLayer, LaplaceKernel, LaplaceSingleLayer,
    NeumannData, QuadratureOptions,
};
use janus_exact::laplace_sphere::{neumann_harmonic, uniform_flux};
use janus_mesh::{sphere, QuadMesh, Shape, SphereKind, SphereOptions};
use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::OnceLock;

/// The exact-geometry P2 sphere at icosahedron level 3 (2562 unknowns), with one element group.
fn space() -> BoundarySpace {
    let flat = sphere(&SphereOptions {
        kind: SphereKind::Icosahedron,
        level: 3,
    })
    .unwrap();
    let q = QuadMesh::from_flat(&flat, &Shape::Sphere).unwrap();
    let s = BoundarySpace::quadratic_on_sphere(
        &q,
        Point3::origin(),
        1.0,
        &QuadratureOptions::default(),
    )
    .unwrap();
    let n_el = s.elements().len();
    s.with_groups(vec![0; n_el]).unwrap()
}

/// The space and its dense `[V, K]` (assembled once for the whole binary).
fn fixture() -> &'static (BoundarySpace, DenseOperator) {
    static F: OnceLock<(BoundarySpace, DenseOperator)> = OnceLock::new();
    F.get_or_init(|| {
        let s = space();
        let op = assemble(&s, &LaplaceKernel);
        (s, op)
    })
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm(&d) / norm(b)
}

#[test]
fn h_matvec_matches_the_dense_single_and_double_layer() {
    let (s, dense) = fixture();
    let n = s.n_dofs();
    assert!(n > 2500, "{n} unknowns");
    let mut rng = ChaCha8Rng::seed_from_u64(2023);
    let xs: Vec<Vec<f64>> = (0..3)
        .map(|_| (0..n).map(|_| rng.random_range(-1.0..1.0)).collect())
        .collect();
    for (c, name) in [(0usize, "V"), (1, "K")] {
        let mut errors = Vec::new();
        let tolerances: &[f64] = if c == 0 { &[1e-12, 1e-6] } else { &[1e-12] };
        for &tol in tolerances {
            let opts = HOptions {
                tolerance: tol,
                ..HOptions::default()
            };
            let h = match c {
                0 => CollocationOperator::new(s, &LaplaceSingleLayer, &opts, &HBudget::default()),
                _ => CollocationOperator::new(s, &LaplaceDoubleLayer, &opts, &HBudget::default()),
            }
            .unwrap();
            let stats = h.stats();
            // The far part, stored folded (`K W` block by block), holds fewer entries than the
            // n x 7 n_e point matrix (measured 0.49 at this size and tolerance; 1.7 times the dense
            // n x n here, the ratio falling as n grows).
            assert!(
                stats.far.compression(n, 7 * s.elements().len()) < 0.6,
                "{name} {stats:?}"
            );
            let mut worst: f64 = 0.0;
            for x in &xs {
                let want = matvec(&dense.components[c], x);
                let got = apply_checked(&h, x).unwrap();
                worst = worst.max(relative_difference(&got, &want));
            }
            // Group column A 1_0 (every element) against the assembly's exact group column.
            let g = h.group_column(0).unwrap();
            worst = worst.max(relative_difference(&g, &dense.group_columns[c][0]));
            errors.push(worst);
        }
        // tol 1e-12: at most 1e-10; tol 1e-6: within 10 tol (random vectors, |A|_F |x| ~ |A x|
        // up to a factor of a few), and clearly coarser than 1e-12 (the tolerance is what sets it).
        assert!(errors[0] < 1e-10, "{name}: errors {errors:?}");
        if let Some(&coarse) = errors.get(1) {
            assert!(
                coarse < 1e-5 && coarse > 100.0 * errors[0],
                "{name}: errors {errors:?}"
            );
        }
    }
}

#[test]
fn exact_entries_equal_the_dense_assembly() {
    let (s, dense) = fixture();
    let rules = NodeSingularRules::new(s.order(), s.quadrature());
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let n = s.n_dofs();
    for _ in 0..200 {
        let (i, j) = (rng.random_range(0..n), rng.random_range(0..n));
        for j in [j, i] {
            let v = exact_entry(s, &LaplaceSingleLayer, &rules, i, j);
            let k = exact_entry(s, &LaplaceDoubleLayer, &rules, i, j);
            assert!((v - dense.components[0][(i, j)]).abs() < 1e-15);
            assert!((k - dense.components[1][(i, j)]).abs() < 1e-15);
        }
    }
}

#[test]
fn h_neumann_solve_matches_dense_lu_and_the_exact_sphere() {
    let (s, dense) = fixture();
    let n = s.n_dofs();
    // The dense reference: (1 + K1) I - K, factored by LU.
    let (v, k) = (&dense.components[0], &dense.components[1]);
    let k1 = matvec(k, &vec![1.0; n]);
    let a = faer::Mat::from_fn(
        n,
        n,
        |i, j| if i == j { 1.0 + k1[i] } else { 0.0 } - k[(i, j)],
    );
    let lu = DenseLu::new(&a).unwrap();
    let gm = GmresOptions {
        tolerance: 1e-12,
        restart: 60,
        max_iterations: 300,
    };
    let h =
        HExteriorNeumann::new(s.clone(), &HOptions::default(), &HBudget::default(), gm).unwrap();
    // Neumann data P_2 (exact u = -P_2 / 3) and the uniform flux as a group constant (u = 1).
    let p2: Vec<f64> = s
        .nodes()
        .iter()
        .map(|x| janus_exact::legendre::legendre_p(2, x.z))
        .collect();
    let cases = [
        (
            NeumannData::nodal(p2),
            s.nodes()
                .iter()
                .map(|x| neumann_harmonic(2, 1.0, x.z))
                .collect::<Vec<f64>>(),
        ),
        (
            NeumannData {
                nodal: vec![0.0; n],
                group: vec![-1.0],
            },
            vec![uniform_flux(1.0, 1.0); n],
        ),
    ];
    for (data, exact) in &cases {
        let mut b = matvec(v, &data.nodal);
        for (bi, ci) in b.iter_mut().zip(&dense.group_columns[0][0]) {
            *bi += data.group.first().copied().unwrap_or(0.0) * ci;
        }
        let b: Vec<f64> = b.iter().map(|x| -x).collect();
        let u_lu = lu.solve(&b).unwrap();
        let sol = h.solve(data).unwrap();
        let pre = h.solve_preconditioned(data).unwrap();
        // The second-kind system converges in a few iterations (measured 6), preconditioned or not.
        for s in [&sol, &pre] {
            assert!(s.residual <= 1e-12 && s.iterations <= 15, "{s:?}");
            assert!(relative_difference(&s.u, &u_lu) < 1e-9);
        }
        // H against LU: the compression (1e-12) and GMRES (1e-12) errors, times the condition number.
        let d = relative_difference(&sol.u, &u_lu);
        assert!(d < 1e-9, "H against LU: {d:e}");
        // Both at the same discretization error against the exact solution.
        let e_lu = u_lu
            .iter()
            .zip(exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let e_h = sol
            .u
            .iter()
            .zip(exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(e_lu < 1e-3, "LU error {e_lu:e}");
        assert!(
            (e_h - e_lu).abs() < 1e-3 * e_lu.max(1e-7),
            "{e_h:e} vs {e_lu:e}"
        );
    }
}

#[test]
fn the_budget_refuses_an_operator_before_assembly() {
    let s = space();
    let opts = HOptions::default();
    let est = CollocationOperator::estimate(&s, &opts).unwrap();
    let tight = HBudget {
        max_bytes: est.bytes / 2,
        ..HBudget::default()
    };
    match CollocationOperator::new(&s, &LaplaceSingleLayer, &opts, &tight) {
        Err(HMatrixError::TooLarge {
            bytes,
            limit,
            unknowns,
            ..
        }) => {
            assert_eq!(
                (bytes, limit, unknowns),
                (est.bytes, est.bytes / 2, s.n_dofs())
            );
        }
        other => panic!("expected TooLarge, got {other:?}"),
    }
    let quick = HBudget {
        max_seconds: est.seconds / 2.0,
        ..HBudget::default()
    };
    assert!(matches!(
        HExteriorNeumann::new(s.clone(), &opts, &quick, GmresOptions::default()),
        Err(HMatrixError::TooSlow { .. })
    ));
    // The estimate is within a factor 2 of the built operator's bytes.
    let built =
        CollocationOperator::new(&s, &LaplaceSingleLayer, &opts, &HBudget::default()).unwrap();
    let ratio = est.bytes as f64 / built.stats().bytes as f64;
    assert!(
        (0.5..2.0).contains(&ratio),
        "estimate {} bytes, built {:?}",
        est.bytes,
        built.stats()
    );
    assert!(matches!(
        CollocationOperator::estimate(&s, &HOptions { eta: 0.0, ..opts }),
        Err(HMatrixError::InvalidOption { name: "eta", .. })
    ));
}

#[test]
fn block_jacobi_cuts_the_iterations_of_the_first_kind_single_layer_system() {
    // V q = V q0 for a random q0: the single layer is of the first kind (condition number ~ 1 / h),
    // so GMRES needs many iterations; the block-Jacobi preconditioner on the node leaves removes some
    // (measured 39 against 48 at 2562 unknowns, tolerance 1e-10).
    let (s, dense) = fixture();
    let n = s.n_dofs();
    let v = CollocationOperator::new(
        s,
        &LaplaceSingleLayer,
        &HOptions::default(),
        &HBudget::default(),
    )
    .unwrap();
    let rules = NodeSingularRules::new(s.order(), s.quadrature());
    let entry = |i: usize, j: usize| exact_entry(s, &LaplaceSingleLayer, &rules, i, j);
    let m = BlockJacobi::new(n, v.leaf_clusters(), &entry);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let q0: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let b = matvec(&dense.components[0], &q0);
    let opts = GmresOptions {
        tolerance: 1e-10,
        restart: 200,
        max_iterations: 600,
    };
    let plain = gmres_operator(&v, None, &b, &opts).unwrap();
    let pre = gmres_operator(&v, Some(&m), &b, &opts).unwrap();
    for s in [&plain, &pre] {
        // The compression error (1e-12) and the residual (1e-10) times the condition number.
        let e = relative_difference(&s.x, &q0);
        assert!(e < 1e-6, "q - q0: {e:e} after {} iterations", s.iterations);
    }
    assert!(
        pre.iterations + 5 < plain.iterations,
        "{} preconditioned against {} plain",
        pre.iterations,
        plain.iterations
    );
}
