//! The Janus spheroid's BEM field in the dynamics: the sphere limit against the series (velocities and
//! fixed points), the contact geometry of a spheroid, contact in trajectories, typed errors, and the
//! following of states across aspect ratios.

use janus_dynamics::claims::cases::PAPER_CASES;
use janus_dynamics::spheroid_states::case_states;
use janus_dynamics::*;
use janus_particle::{JanusShape, ParticleError, Route};
use std::f64::consts::PI;

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// The axisymmetric field of the equal-volume spheroid of aspect ratio `aspect` (chi = 0).
fn spheroid_field(
    aspect: f64,
    beta: f64,
    alpha: f64,
    u0: f64,
) -> Result<SolverField, Box<dyn std::error::Error>> {
    Ok(SolverField::new(
        Route::Axisymmetric,
        JanusShape::spheroid(aspect)?,
        0.0,
        beta,
        alpha,
        u0,
    )?)
}

/// |a - b| relative to the larger of b's largest component and `floor` (the particle's own speed: near a
/// fixed point every component of b is small).
fn rel_diff(a: &janus_core::PlanarVelocity, b: &janus_core::PlanarVelocity, floor: f64) -> f64 {
    let scale = b
        .u_r
        .abs()
        .max(b.u_phi.abs())
        .max(b.omega_z.abs())
        .max(floor);
    a.max_abs_diff(b) / scale
}

#[test]
fn sphere_limit_matches_the_series() -> TestResult {
    let mut worst: f64 = 0.0;
    for c in [PAPER_CASES[1], PAPER_CASES[5], PAPER_CASES[6]] {
        let sph = spheroid_field(1.0, c.beta, c.alpha, c.u0)?;
        let ser = SeriesField::new(0.0, c.beta, c.alpha, c.u0)?;
        assert!((sph.speed_scale() - ser.speed_scale()).abs() < 1e-10 * ser.speed_scale());
        for (r, th) in [(1.3, 0.0), (2.0, 0.7), (3.86, PI), (4.6, 0.45), (20.0, 1.6)] {
            let d = rel_diff(
                &sph.velocity(r, th)?,
                &ser.velocity(r, th)?,
                ser.speed_scale(),
            );
            worst = worst.max(d);
        }
    }
    println!("sphere limit: worst relative velocity difference {worst:.2e}");
    // Measured 3.7e-11 (the axisymmetric BEM against the series at tolerance 1e-12).
    assert!(worst < 1e-9, "{worst:e}");
    Ok(())
}

#[test]
fn sphere_limit_fixed_points_match_the_series() -> TestResult {
    // fig5c (Fig. 7a's trap and an orbit), fig6 (Fig. 7b: a slow stationary node next to an orbit) and
    // fig4a (two saddles): the spheroid study's search (coarser than the series' default) on the A = 1
    // BEM field against the series' default search.
    let (mut worst_r, mut worst_t, mut worst_eig): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for c in [PAPER_CASES[5], PAPER_CASES[6], PAPER_CASES[0]] {
        let series = find_fixed_points(
            &SeriesField::new(0.0, c.beta, c.alpha, c.u0)?,
            &SearchOptions::default(),
        )?;
        let bem = case_states(&c, 1.0, &spheroid_search())?.points;
        assert_eq!(bem.len(), series.len(), "{}: {bem:?} vs {series:?}", c.name);
        for (p, q) in bem.iter().zip(&series) {
            assert_eq!((p.kind, p.stability), (q.kind, q.stability), "{}", c.name);
            worst_r = worst_r.max((p.r - q.r).abs() / q.r);
            worst_t = worst_t.max((p.theta - q.theta).abs());
            for k in 0..2 {
                let (e, f) = (p.eigenvalues[k], q.eigenvalues[k]);
                let scale = f[0].hypot(f[1]);
                worst_eig = worst_eig.max((e[0] - f[0]).hypot(e[1] - f[1]) / scale);
            }
        }
    }
    println!("sphere limit fixed points: R {worst_r:.2e} (relative), Theta {worst_t:.2e}, eigenvalues {worst_eig:.2e}");
    // Measured: R 5.7e-11 relative, Theta 1.2e-10, eigenvalues 8.1e-10 relative.
    assert!(worst_r < 1e-9, "{worst_r:e}");
    assert!(worst_t < 1e-9, "{worst_t:e}");
    assert!(worst_eig < 1e-7, "{worst_eig:e}");
    Ok(())
}

#[test]
fn contact_radius_and_gap_of_a_prolate_spheroid() -> TestResult {
    let f = spheroid_field(2.0, 1.0, 0.0, 1.0)?;
    let (b, c) = f.semi_axes();
    // Equal volume: b^2 c = 1, c / b = 2.
    assert!((b * b * c - 1.0).abs() < 1e-14 && (c / b - 2.0).abs() < 1e-14);
    assert!((f.contact_radius(0.0) - c).abs() < 1e-15);
    assert!((f.contact_radius(PI) - c).abs() < 1e-15);
    assert!((f.contact_radius(0.5 * PI) - b).abs() < 1e-15);
    // On the axis and across it the nearest surface point is the pole or the equator: gap = R - c or
    // R - b (measured to 1e-15).
    for r in [1.8, 3.0, 10.0] {
        assert!((f.gap(r, 0.0) - (r - c)).abs() < 1e-12, "{}", f.gap(r, 0.0));
        assert!((f.gap(r, PI) - (r - c)).abs() < 1e-12);
        assert!((f.gap(r, 0.5 * PI) - (r - b)).abs() < 1e-12);
    }
    // Off the axes: the surface point on the ray is R_c(Theta) (the solver's gap, a golden-section
    // search, vanishes there: measured 1.2e-15 at most), the gap is below the distance along the ray
    // and positive outside, negative inside.
    let mut worst: f64 = 0.0;
    for th in [0.3, 0.8, 1.2, 2.0, 2.7] {
        let rc = f.contact_radius(th);
        worst = worst.max(f.gap(rc, th).abs());
        let g = f.gap(rc + 0.3, th);
        assert!(g > 0.0 && g <= 0.3 + 1e-12, "Theta = {th}: gap {g}");
        assert!(f.gap(rc - 0.05, th) < 0.0);
    }
    println!("gap at the contact radius: {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
    Ok(())
}

#[test]
fn spheroid_field_mirror_symmetry() -> TestResult {
    // Theta -> -Theta maps (U_R, U_phi, Omega_z) to (U_R, -U_phi, -Omega_z).
    let f = spheroid_field(2.0, 10.0, -10.0, 1.0)?;
    let mut worst: f64 = 0.0;
    for (r, th) in [(2.5, 0.4), (4.0, 2.2), (1.2, 1.5)] {
        let (p, m) = (f.velocity(r, th)?, f.velocity(r, -th)?);
        let s = p.u_r.abs().max(p.u_phi.abs()).max(p.omega_z.abs());
        let d = (p.u_r - m.u_r)
            .abs()
            .max((p.u_phi + m.u_phi).abs())
            .max((p.omega_z + m.omega_z).abs());
        worst = worst.max(d / s);
    }
    println!("mirror symmetry: {worst:.2e}");
    // Measured 0 (the solver's frame is exactly mirror-symmetric); rounding would be ~1e-15.
    assert!(worst <= 1e-13, "{worst:e}");
    Ok(())
}

#[test]
fn trajectory_contact_on_a_spheroid_is_at_the_gap_margin() -> TestResult {
    // A free particle (alpha = 0) on the axis moving toward the singularity: straight in at its own
    // speed until the gap R - c reaches the margin. For the oblate A = 1/2, c = 0.63: contact at R < 1,
    // which the sphere's R > 1 would forbid.
    let margin = 1e-2;
    for aspect in [2.0, 0.5] {
        let f = spheroid_field(aspect, 1.0, 0.0, 1.0)?;
        let (_, c) = f.semi_axes();
        let theta = if f.velocity(4.0, 0.0)?.u_r < 0.0 {
            0.0
        } else {
            PI
        };
        let speed = f.velocity(4.0, theta)?.u_r.abs();
        for method in [Method::default(), Method::Euler { dt: 0.037 }] {
            let opts = TrajectoryOptions {
                method,
                contact_margin: margin,
                ..TrajectoryOptions::default()
            };
            let tr = integrate(&f, State::from_r_phi_theta(4.0, 0.3, theta), &opts)?;
            let EndReason::Contact { r } = tr.end else {
                return Err(format!("A = {aspect}: expected contact, got {:?}", tr.end).into());
            };
            let t = tr.last().map_or(f64::NAN, |s| s.t);
            let t_exact = (4.0 - c - margin) / speed;
            println!(
                "contact A = {aspect} {method:?}: R {:.2e}, t {:.2e}",
                (r - c - margin).abs(),
                (t - t_exact).abs()
            );
            // Measured: R to 2.1e-16, t to 1.3e-15 (both methods, both shapes).
            assert!(
                (r - c - margin).abs() < 1e-12,
                "A = {aspect}, {method:?}: R = {r}"
            );
            assert!(
                (t - t_exact).abs() < 1e-12,
                "A = {aspect}: t = {t} vs {t_exact}"
            );
        }
    }
    Ok(())
}

#[test]
fn bad_inputs_are_typed_errors() -> TestResult {
    let field = |aspect: f64, alpha: f64| {
        SolverField::new(
            Route::Axisymmetric,
            JanusShape::Spheroid { aspect },
            0.0,
            1.0,
            alpha,
            1.0,
        )
    };
    assert!(matches!(
        field(5.0, 1.0),
        Err(DynamicsError::Bem(ParticleError::InvalidParameter {
            name: "aspect",
            ..
        }))
    ));
    assert!(matches!(
        JanusShape::spheroid(f64::NAN),
        Err(ParticleError::InvalidParameter { name: "aspect", .. })
    ));
    assert!(matches!(
        field(f64::NAN, 1.0),
        Err(DynamicsError::Bem(ParticleError::InvalidParameter {
            name: "aspect",
            ..
        }))
    ));
    assert!(matches!(
        field(2.0, f64::INFINITY),
        Err(DynamicsError::NonFinite { name: "alpha", .. })
    ));
    let f = spheroid_field(2.0, 1.0, 1.0, 1.0)?;
    // R = 1.2 < c = 1.59 on the axis: inside the spheroid.
    assert!(matches!(
        f.velocity(1.2, 0.0),
        Err(DynamicsError::Bem(
            ParticleError::SingularityInsideSpheroid { .. }
        ))
    ));
    assert!(matches!(
        f.velocity(f64::NAN, 0.0),
        Err(DynamicsError::NonFinite { name: "r", .. })
    ));
    // Across the axis R = 1.2 > b = 0.79 is outside: the velocity exists and a trajectory may start.
    assert!(f.velocity(1.2, 0.5 * PI)?.is_finite());
    let opts = TrajectoryOptions {
        t_max: 0.1,
        ..TrajectoryOptions::default()
    };
    integrate(&f, State::from_r_phi_theta(1.2, 0.0, 0.5 * PI), &opts)?;
    assert!(matches!(
        integrate(&f, State::from_r_phi_theta(1.2, 0.0, 0.0), &opts),
        Err(DynamicsError::OutOfRange { name: "r0", .. })
    ));
    Ok(())
}

fn point(kind: FixedPointKind, r: f64, theta: f64, stability: StabilityType) -> FixedPoint {
    FixedPoint {
        kind,
        r,
        theta,
        u_phi: 0.0,
        residual: [0.0; 2],
        jacobian: [[0.0; 2]; 2],
        eigenvalues: [[0.0; 2]; 2],
        stability,
    }
}

#[test]
fn branches_pair_moved_states_and_mark_appearances() {
    use FixedPointKind::*;
    use StabilityType::*;
    let case = PAPER_CASES[5];
    let aspects = [0.5, 1.0, 2.0];
    let at = |aspect: f64, points: Vec<FixedPoint>| CaseStates {
        case,
        aspect,
        self_propulsion: 0.25,
        points,
    };
    // The trap moves out (3.5 -> 3.9 -> 4.4), an orbit vanishes after A = 1, a second trap appears at
    // A = 2 far from the first.
    let states = vec![
        at(
            0.5,
            vec![
                point(Stationary, 3.5, PI, StableNode),
                point(Orbiting, 18.0, 1.6, Saddle),
            ],
        ),
        at(
            1.0,
            vec![
                point(Stationary, 3.9, PI, StableNode),
                point(Orbiting, 18.5, 1.63, Saddle),
            ],
        ),
        at(
            2.0,
            vec![
                point(Stationary, 1.8, PI, Saddle),
                point(Stationary, 4.4, PI, StableFocus),
            ],
        ),
    ];
    let bs = branches(&states, &aspects);
    assert_eq!(bs.len(), 3, "{bs:?}");
    let trap = &bs[0];
    assert_eq!(trap.label(), "theta_pi #1");
    let rs: Vec<Option<f64>> = trap.points.iter().map(|p| p.map(|p| p.r)).collect();
    assert_eq!(rs, vec![Some(3.5), Some(3.9), Some(4.4)]);
    assert!(trap
        .summary(&aspects)
        .contains("stable_node -> stable_focus"));
    let new = &bs[1];
    assert_eq!(new.label(), "theta_pi #2");
    assert!(new.points[0].is_none() && new.points[2].map(|p| p.r) == Some(1.8));
    assert!(new
        .summary(&aspects)
        .contains("appears between A = 1 and 2"));
    let orbit = &bs[2];
    assert_eq!(orbit.label(), "theta_between #1");
    assert!(orbit
        .summary(&aspects)
        .contains("vanishes between A = 1 and 2"));
    let table = states_diagram_table(&bs, &aspects);
    assert!(table.contains("| fig5c") && table.contains("18.5000 (0.519pi) saddle"));
    assert!(states_csv(&states).lines().count() == 7);
}
