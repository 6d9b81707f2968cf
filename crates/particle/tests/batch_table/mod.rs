//! The BEM batch's request and table (`janus_particle::batch::{request, table}`): every route's rows
//! against the series at converged truncation (the spheroid's against the separable reference of
//! `janus-exact`), the concentration by both methods, failing rows reported by index, the request's
//! checks before any work.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use janus_core::csv_table::BatchTable;
use janus_particle::batch::request::{BatchPlan, BatchRequest, Quantity, RequestError};
use janus_particle::batch::table::{concentration_table, velocity_table, RowIssue};
use janus_particle::batch::{BatchError, ConcentrationMethod};
use janus_particle::{ParticleError, Route};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// The series velocity of particle `[chi, beta, u0]` for the singularity `(alpha, r, theta)`.
fn series_velocity(p: [f64; 3], alpha: f64, r: f64, theta: f64) -> janus_series::SeriesVelocity {
    janus_series::JanusParticle::new(p[0], p[1], p[2])
        .unwrap()
        .velocity(alpha, r, theta, &janus_series::SeriesOptions::default())
        .unwrap()
}

fn request(
    quantity: Quantity,
    route: Route,
    level: Option<u32>,
    aspect: Option<f64>,
) -> BatchRequest {
    BatchRequest {
        quantity,
        level,
        grading: None,
        cap_flux: None,
        route,
        method: None,
        spheroid: aspect.is_some(),
        aspect,
    }
}

/// A concentration request by `method` (the sphere, or the spheroid of `aspect`).
fn concentration_request(
    method: ConcentrationMethod,
    level: Option<u32>,
    aspect: Option<f64>,
) -> BatchRequest {
    BatchRequest {
        method: Some(method),
        ..request(Quantity::Concentration, Route::Axisymmetric, level, aspect)
    }
}

fn plan(route: Route, level: Option<u32>, aspect: Option<f64>) -> BatchPlan {
    request(Quantity::Velocity, route, level, aspect)
        .plan()
        .unwrap()
}

/// The velocity table of `rows` and its data lines split into cells.
fn velocities(plan: BatchPlan, rows: &[[f64; 6]]) -> (BatchTable<RowIssue>, Vec<Vec<String>>) {
    let mut batch = plan.batch;
    let t = velocity_table(&mut batch, rows).unwrap();
    let mut lines = t.csv.lines();
    assert_eq!(
        lines.next(),
        Some("chi,beta,alpha,u0,r,theta,u_r,u_phi,omega_z,err_bound,terms,dof,time_s,err_est")
    );
    let cells = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (t, cells)
}

fn number(cell: &str) -> f64 {
    cell.parse().unwrap()
}

#[test]
fn eq3_velocity_rows_match_the_series_and_bad_rows_are_reported() {
    let rows = [
        [0.0, 0.0, 1.0, 1.0, 2.0, 0.9],
        [0.0, 0.0, 1.0, 1.0, f64::NAN, 0.0],
        [0.0, 0.0, 1.0, 1.0, 0.9, 0.0],
    ];
    let (t, lines) = velocities(plan(Route::Eq3, Some(2), None), &rows);
    assert_eq!(t.written, [0]);
    assert_eq!(t.issues.iter().map(|(i, _)| *i).collect::<Vec<_>>(), [1, 2]);
    assert!(
        matches!(
            t.issues[1].1,
            RowIssue::Batch(BatchError::Particle(ParticleError::SingularityInside { r })) if r == 0.9
        ),
        "{:?}",
        t.issues[1]
    );
    let cells = &lines[0];
    let v = series_velocity([0.0, 0.0, 1.0], 1.0, 2.0, 0.9);
    let u_r = number(&cells[6]);
    let est = number(&cells[13]);
    assert!(
        (u_r - v.velocity.u_r).abs() < 1e-3,
        "{u_r} vs {}",
        v.velocity.u_r
    );
    assert!(est > 0.0 && est < 1e-2);
    assert_eq!((&*cells[9], &*cells[10]), ("", ""));
}

#[test]
fn axisymmetric_velocity_rows_match_the_series() {
    // The default route: 1e-11 against the series (measured 1e-13 for these rows).
    let cases = [
        ([0.8, -5.0, 1.0], -2.0, 1.05, 2.9),
        ([-0.5, 3.0, -1.0], 7.0, 4.0, 0.4),
    ];
    let rows = cases.map(|(p, alpha, r, theta)| [p[0], p[1], alpha, p[2], r, theta]);
    let (t, lines) = velocities(plan(Route::Axisymmetric, None, None), &rows);
    assert!(t.issues.is_empty());
    for (cells, (p, alpha, r, theta)) in lines.iter().zip(cases) {
        let v = series_velocity(p, alpha, r, theta);
        let scale = v.velocity.max_abs();
        for (g, w) in cells[6..9].iter().zip(v.velocity.components()) {
            let g = number(g);
            assert!((g - w).abs() < 1e-10 * scale, "{g} vs {w}");
        }
        let est = number(&cells[13]);
        assert!(est > 0.0 && est < 1e-7 * scale, "err_est {est}");
    }
}

#[test]
fn spheroid_velocity_rows_match_the_separable_reference() {
    let rows = [
        [0.3, -2.0, 5.0, 1.0, 1.8, 0.6],
        [0.3, 4.0, 0.0, -1.0, 3.0, 2.0],
        [0.3, 1.0, 1.0, 1.0, 1.2, 0.0],
    ];
    let (t, lines) = velocities(plan(Route::Axisymmetric, None, Some(2.0)), &rows);
    // The third row's singularity is inside the prolate spheroid (c = 2^(2/3) = 1.59 along d-hat).
    assert_eq!(t.written, [0, 1]);
    assert_eq!(t.issues.len(), 1);
    assert_eq!(t.issues[0].0, 2);
    for (cells, [_, beta, alpha, u0, r, theta]) in lines.iter().zip(rows) {
        let want = janus_exact::janus_spheroid_near_source::planar_velocity(
            2.0, 0.3, beta, alpha, r, theta, 1e-12,
        )
        .unwrap();
        let scale = want.velocity.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (g, w) in cells[6..9].iter().zip(want.velocity) {
            // Measured 1e-11 of the scale.
            let g = number(g);
            assert!((g - u0 * w).abs() < 1e-8 * scale, "{g} vs {}", u0 * w);
        }
        let est = number(&cells[13]);
        assert!(est > 0.0 && est < 1e-6 * scale, "err_est {est}");
    }
}

#[test]
fn stokes_route_rows_match_the_series() {
    // Measured at level 2 for this row: resistance route 5.9e-5 (the Laplace error), full route
    // 6.0e-3 (the recovered slip's moment error at the rim).
    for (route, tol) in [(Route::Resistance, 2e-3), (Route::Full, 2e-2)] {
        let (t, lines) = velocities(
            plan(route, Some(2), None),
            &[[0.0, -2.0, 10.0, 1.0, 2.5, 0.9]],
        );
        assert!(t.issues.is_empty());
        let v = series_velocity([0.0, -2.0, 1.0], 10.0, 2.5, 0.9);
        let scale = v.velocity.max_abs();
        for (got, want) in lines[0][6..9].iter().zip(v.velocity.components()) {
            let got = number(got);
            assert!(
                (got - want).abs() < tol * scale,
                "{route:?}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn concentration_rows_at_surface_and_exterior_points_match_the_series() {
    let p = concentration_request(ConcentrationMethod::Mesh, Some(2), None)
        .plan()
        .unwrap();
    let mut batch = p.batch;
    let rows = [
        [0.0, 1.0, 2.0, 0.9, 0.5, 0.3, 1.0],
        [0.0, 1.0, 2.0, 0.9, 0.5, 0.3, 1.5],
    ];
    let t = concentration_table(&mut batch, &rows, true).unwrap();
    assert!(t.issues.is_empty());
    let mut lines = t.csv.lines();
    assert_eq!(
        lines.next(),
        Some("chi,alpha,r,theta,theta_s,phi_s,r_p,c,err_bound,dof,time_s,err_est")
    );
    let b = janus_series::JanusBalance::new(0.0).unwrap();
    for (line, rp) in lines.zip([1.0, 1.5]) {
        let cells: Vec<&str> = line.split(',').collect();
        let c = number(cells[7]);
        let want = janus_series::concentration::concentration(
            b,
            janus_core::Singularity {
                alpha: 1.0,
                r: 2.0,
                theta: 0.9,
            },
            janus_series::FieldPoint {
                r_p: rp,
                theta_s: 0.5,
                phi_s: 0.3,
            },
            janus_series::Truncation::default(),
        )
        .unwrap()
        .value;
        assert!(
            (c - want).abs() < 1e-2 * want.abs(),
            "r_p {rp}: {c} vs {want}"
        );
        assert_eq!(cells[8], "");
    }
    // A row of the wrong length is reported, not read.
    let t = concentration_table(&mut batch, &[&rows[0][..6]], true).unwrap();
    assert!(matches!(
        t.issues[..],
        [(
            0,
            RowIssue::Values {
                expected: 7,
                found: 6
            }
        )]
    ));
}

#[test]
fn a_request_is_checked_and_completed_before_any_work() {
    let p = plan(Route::Eq3, None, None);
    let o = p.batch.options();
    assert_eq!((o.level, o.grading, o.route), (3, 2.0, Route::Eq3));
    assert_eq!(p.settings[0], ("level", "3".to_string()));
    assert_eq!(p.settings[1], ("grading", "2".to_string()));
    assert_eq!(p.settings[2], ("route", "Eq3".to_string()));
    assert_eq!(p.settings[3], ("shape", "sphere".to_string()));
    assert_eq!(p.settings[4], ("method", "-".to_string()));
    let p = plan(Route::Axisymmetric, None, Some(2.0));
    assert_eq!(p.settings[0].1, "-");
    assert_eq!(p.settings[3].1, "spheroid 2");
    // The concentration's mesh method solves on the Eq. 3 meshes whatever the route.
    let c = concentration_request(ConcentrationMethod::Mesh, Some(1), None)
        .plan()
        .unwrap();
    assert_eq!(c.batch.options().route, Route::Eq3);
    assert_eq!(c.batch.options().method, ConcentrationMethod::Mesh);
    assert_eq!(c.settings[2].1, "-");
    assert_eq!(c.settings[4].1, "mesh");
    // Its default is the axisymmetric method, for the sphere and the spheroid, without a mesh level.
    for aspect in [None, Some(0.5)] {
        let c = request(Quantity::Concentration, Route::Eq3, None, aspect)
            .plan()
            .unwrap();
        assert_eq!(c.batch.options().method, ConcentrationMethod::Axisymmetric);
        assert_eq!(
            (&*c.settings[0].1, &*c.settings[1].1, &*c.settings[4].1),
            ("-", "-", "axisymmetric")
        );
        assert!(c.memory_what.contains("axisymmetric method"));
    }
    let e = request(Quantity::Concentration, Route::Eq3, Some(2), None)
        .plan()
        .unwrap_err();
    assert!(
        matches!(e, RequestError::MeshOptionsWithoutMeshMethod),
        "{e}"
    );
    assert!(e.to_string().contains("--method mesh"), "{e}");
    let e = BatchRequest {
        method: Some(ConcentrationMethod::Mesh),
        ..request(Quantity::Velocity, Route::Axisymmetric, None, None)
    }
    .plan()
    .unwrap_err();
    assert!(matches!(e, RequestError::MethodForVelocity), "{e}");
    // Level 5: the dense matrices of levels 5 and 4 are counted, not built.
    let t0 = std::time::Instant::now();
    let big = plan(Route::Eq3, Some(5), None);
    assert!(big.memory_bytes > 8_000_000_000, "{}", big.memory_bytes);
    assert!(
        big.memory_what.starts_with("--level 5"),
        "{}",
        big.memory_what
    );
    assert!(t0.elapsed().as_secs_f64() < 30.0);
    let bad = |quantity, route, level, spheroid, aspect| {
        BatchRequest {
            quantity,
            level,
            grading: None,
            cap_flux: None,
            route,
            method: None,
            spheroid,
            aspect,
        }
        .plan()
        .unwrap_err()
    };
    let v = Quantity::Velocity;
    assert!(matches!(
        bad(v, Route::Axisymmetric, Some(2), false, None),
        RequestError::MeshOptionsWithoutMesh
    ));
    let e = BatchRequest {
        cap_flux: Some(janus_particle::CapFluxSource::Meridian),
        ..request(v, Route::Axisymmetric, None, None)
    }
    .plan()
    .unwrap_err();
    assert!(matches!(e, RequestError::MeshOptionsWithoutMesh), "{e}");
    assert!(e.to_string().contains("--cap-flux"), "{e}");
    // The mesh routes' default cap flux is the rim subtraction (the 3D method alone), in the settings.
    let p = plan(Route::Eq3, None, None);
    assert_eq!(
        p.batch.options().cap_flux,
        janus_particle::CapFluxSource::Rim
    );
    assert!(p.settings.contains(&("cap_flux", "rim".to_string())));
    assert!(matches!(
        bad(v, Route::Axisymmetric, None, false, Some(2.0)),
        RequestError::AspectWithoutSpheroid { aspect } if aspect == 2.0
    ));
    assert!(matches!(
        bad(v, Route::Axisymmetric, None, true, None),
        RequestError::SpheroidWithoutAspect
    ));
    for aspect in [5.0, 0.2, f64::NAN] {
        let e = bad(v, Route::Axisymmetric, None, true, Some(aspect));
        assert!(matches!(e, RequestError::Aspect { .. }), "{e}");
        assert!(e.to_string().contains("[1/4, 4]"), "{e}");
    }
    let e = bad(v, Route::Eq3, None, true, Some(2.0));
    assert!(matches!(e, RequestError::SpheroidRoute), "{e}");
    assert!(e.to_string().contains("bem velocity"), "{e}");
    let e = concentration_request(ConcentrationMethod::Mesh, None, Some(2.0))
        .plan()
        .unwrap_err();
    assert!(matches!(e, RequestError::SpheroidRoute), "{e}");
    assert!(e.to_string().contains("--method mesh"), "{e}");
    let e = BatchRequest {
        grading: Some(9.0),
        ..request(v, Route::Eq3, Some(1), None)
    }
    .plan()
    .unwrap_err();
    assert!(matches!(e, RequestError::Batch(BatchError::Grading { grading }) if grading == 9.0));
}

/// The concentration table of `rows` (surface points, no `r_p` column) and its data lines' cells.
fn concentrations(plan: BatchPlan, rows: &[[f64; 6]]) -> (BatchTable<RowIssue>, Vec<Vec<String>>) {
    let mut batch = plan.batch;
    let t = concentration_table(&mut batch, rows, false).unwrap();
    let mut lines = t.csv.lines();
    assert_eq!(
        lines.next(),
        Some("chi,alpha,r,theta,theta_s,phi_s,c,err_bound,dof,time_s,err_est")
    );
    let cells = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (t, cells)
}

/// The series' surface concentration (SI Eq. A9, closed forms: error below 1e-13 of |C|).
fn series_surface_c(row: [f64; 6]) -> f64 {
    let [chi, alpha, r, theta, theta_s, phi_s] = row;
    janus_series::concentration::surface_field(
        janus_series::JanusBalance::new(chi).unwrap(),
        janus_core::Singularity { alpha, r, theta },
        theta_s,
        phi_s,
        janus_series::Truncation::default(),
    )
    .unwrap()
    .c
    .value
}

#[test]
fn axisymmetric_concentration_rows_match_the_series_off_the_axis() {
    // The default method on the sphere: random chi, alpha, off-axis Theta, R/a = 1.2 and random in
    // [1.2, 6], surface points at random, 0.01 either side of the rim and at a pole. 1e-10 relative (the mesh
    // method's error at level 3 is ~1e-4), and err_est covers the error.
    let mut rng = ChaCha8Rng::seed_from_u64(24);
    let mut rows = Vec::new();
    for case in 0..4 {
        let chi = -0.8 + 1.6 * rng.random::<f64>();
        let alpha = -2.0 + 4.0 * rng.random::<f64>();
        let r = if case < 2 {
            1.2
        } else {
            1.2 * 5f64.powf(rng.random::<f64>())
        };
        let theta = 0.2 + (PI - 0.4) * rng.random::<f64>();
        let rim = (-chi).acos();
        // The poles too (where the sums are taken 1e-9 off the axis).
        let pole = if case % 2 == 0 { 0.0 } else { PI };
        for theta_s in [rim - 0.01, rim + 0.01, PI * rng.random::<f64>(), pole] {
            rows.push([
                chi,
                alpha,
                r,
                theta,
                theta_s,
                2.0 * PI * rng.random::<f64>(),
            ]);
        }
    }
    let p = request(Quantity::Concentration, Route::Axisymmetric, None, None)
        .plan()
        .unwrap();
    let (t, lines) = concentrations(p, &rows);
    assert!(t.issues.is_empty(), "{:?}", t.issues);
    let mut worst = 0.0f64;
    for (cells, row) in lines.iter().zip(&rows) {
        let want = series_surface_c(*row);
        let got = number(&cells[6]);
        let est = number(&cells[10]);
        let err = (got - want).abs();
        assert!(want.abs() > 1e-2, "{row:?}: C = {want} too small to test");
        println!(
            "{row:?}: C {want:.12} error {:.1e} err_est {est:.1e} dof {} time {} s",
            err / want.abs(),
            cells[8],
            cells[9]
        );
        assert!(err < 1e-10 * want.abs(), "{row:?}: {got} vs {want}");
        assert!(
            err <= est + 1e-13 * want.abs(),
            "{row:?}: err_est {est} < {err}"
        );
        // Not absurd either (largest between the pole and a foot near it, the coarse cut's error
        // there: measured 1.3e-8 of |C| at 5e-12 of error).
        assert!(est < 1e-7 * want.abs(), "{row:?}: err_est {est}");
        assert_eq!(cells[7], "");
        assert!(number(&cells[8]) > 0.0);
        worst = worst.max(err / want.abs());
    }
    println!("worst relative error {worst:.2e}");
}

#[test]
fn axisymmetric_concentration_rows_on_the_spheroid_match_the_separable_reference() {
    // The equal-volume spheroids of aspect 1/2 and 2: alpha times the source's separable Neumann image
    // plus the cap flux's separable series (janus-exact), theta_s the meridian parameter t.
    let mut rng = ChaCha8Rng::seed_from_u64(2424);
    for aspect in [0.5f64, 2.0] {
        let chi = -0.5 + rng.random::<f64>();
        let (b, c) = (aspect.powf(-1.0 / 3.0), aspect.powf(2.0 / 3.0));
        let r = 1.3 * b.max(c);
        let theta = 0.3 + 2.5 * rng.random::<f64>();
        let alpha = 1.0 + rng.random::<f64>();
        let rows: Vec<[f64; 6]> = (0..3)
            .map(|_| {
                [
                    chi,
                    alpha,
                    r,
                    theta,
                    PI * rng.random::<f64>(),
                    2.0 * PI * rng.random::<f64>(),
                ]
            })
            .collect();
        let p = request(
            Quantity::Concentration,
            Route::Axisymmetric,
            None,
            Some(aspect),
        )
        .plan()
        .unwrap();
        let (t, lines) = concentrations(p, &rows);
        assert!(t.issues.is_empty(), "{:?}", t.issues);
        let source = nalgebra::Vector3::new(-r * theta.sin().abs(), 0.0, -r * theta.cos());
        let image =
            janus_exact::point_source_spheroid::PointSourceSpheroid::new(aspect, source).unwrap();
        let flux = janus_exact::janus_spheroid::JanusSpheroid::new(aspect, chi).unwrap();
        for (cells, row) in lines.iter().zip(&rows) {
            let (ts, ps) = (row[4], row[5]);
            let cap = flux.surface_concentration(ts.cos()).unwrap();
            let want = alpha * image.surface(ts.cos(), ps).unwrap().c + cap.value;
            let got = number(&cells[6]);
            let err = (got - want).abs();
            println!(
                "aspect {aspect} {row:?}: C {want:.12} error {err:.1e} (reference {:.1e}) err_est {}",
                cap.error, cells[10]
            );
            assert!(
                err < 1e-9 * want.abs() + 2.0 * cap.error,
                "aspect {aspect} {row:?}: {got} vs {want}"
            );
        }
        // Exterior points r_p (sin theta_s cos phi_s, sin theta_s sin phi_s, cos theta_s), outside
        // the body: the exterior series of both references.
        let r_p = 1.1 * b.max(c);
        let ext: Vec<[f64; 7]> = rows
            .iter()
            .map(|&[chi, alpha, r, theta, ts, ps]| [chi, alpha, r, theta, ts, ps, r_p])
            .collect();
        let mut batch = request(
            Quantity::Concentration,
            Route::Axisymmetric,
            None,
            Some(aspect),
        )
        .plan()
        .unwrap()
        .batch;
        let t = concentration_table(&mut batch, &ext, true).unwrap();
        assert!(t.issues.is_empty(), "{:?}", t.issues);
        for (line, row) in t.csv.lines().skip(1).zip(&ext) {
            let cells: Vec<&str> = line.split(',').collect();
            let (ts, ps) = (row[4], row[5]);
            let x =
                r_p * nalgebra::Vector3::new(ts.sin() * ps.cos(), ts.sin() * ps.sin(), ts.cos());
            let want =
                alpha * image.concentration(&x).unwrap().value + flux.concentration(&x).unwrap();
            let got = number(cells[7]);
            let err = (got - want).abs();
            println!(
                "aspect {aspect} exterior {row:?}: C {want:.12} error {err:.1e} err_est {}",
                cells[11]
            );
            assert!(
                err < 1e-10 * want.abs(),
                "aspect {aspect} {row:?}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn axisymmetric_concentration_rows_at_exterior_points_and_bad_rows() {
    // Exterior points (r_p != 1) by the representation formula of every mode, against the series to
    // 1e-10 relative (measured 1e-14); the surface row of the same file alike; bad rows named.
    let p = request(Quantity::Concentration, Route::Axisymmetric, None, None)
        .plan()
        .unwrap();
    let mut batch = p.batch;
    let rows = [
        [0.2, 1.0, 2.0, 0.9, 0.5, 0.3, 1.5],
        [0.2, 1.0, 2.0, 0.9, 2.5, 4.0, 1.02],
        [0.2, 1.0, 2.0, 0.9, 0.5, 0.3, 1.0],
        [0.2, 1.0, f64::NAN, 0.9, 0.5, 0.3, 1.0],
        [0.2, 1.0, 0.9, 0.9, 0.5, 0.3, 1.0],
        [0.2, 1.0, 2.0, 0.9, 4.0, 0.3, 1.0],
        [1.5, 1.0, 2.0, 0.9, 0.5, 0.3, 1.0],
        [0.2, 1.0, 2.0, 0.9, 0.5, 0.3, 0.9],
        [0.2, 1.0, 2.0, 0.9, f64::NAN, 0.3, 1.5],
    ];
    let t = concentration_table(&mut batch, &rows, true).unwrap();
    assert_eq!(t.written, [0, 1, 2]);
    let b = janus_series::JanusBalance::new(0.2).unwrap();
    for (line, row) in t.csv.lines().skip(1).zip(&rows) {
        let cells: Vec<&str> = line.split(',').collect();
        let c = number(cells[7]);
        let est = number(cells[11]);
        let want = janus_series::concentration::concentration(
            b,
            janus_core::Singularity {
                alpha: row[1],
                r: row[2],
                theta: row[3],
            },
            janus_series::FieldPoint {
                r_p: row[6],
                theta_s: row[4],
                phi_s: row[5],
            },
            janus_series::Truncation::default(),
        )
        .unwrap()
        .value;
        let err = (c - want).abs();
        println!("{row:?}: C {want:.12} error {err:.1e} err_est {est:.1e}");
        assert!(err < 1e-10 * want.abs(), "{row:?}: {c} vs {want}");
        assert!(err <= est + 1e-13 * want.abs(), "{row:?}: err_est {est}");
    }
    let issue = |i: usize| {
        let (_, e) = t.issues.iter().find(|(k, _)| *k == i).unwrap();
        e.to_string()
    };
    for (i, want) in [
        (3, "r = NaN"),
        (4, "r = 0.9"),
        (5, "theta_s = 4"),
        (6, "chi = 1.5"),
        (7, "outside the particle"),
        (8, "theta_s = NaN"),
    ] {
        let e = issue(i);
        assert!(e.contains(want), "row {i}: {e}");
    }
}
