//! The generic field over the solver seam: the series and the axisymmetric routes agree on a random
//! box, the field's value is its estimate's, and fields of one (route, shape, chi) share one set-up.

use janus_dynamics::*;
use janus_particle::seam::shared_velocity_solver;
use janus_particle::{ErrorKind, JanusShape, Route};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::sync::Arc;

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// Over the box chi in [-0.9, 0.9], beta in [-3, 10], alpha in [-10, 10], U0 = 1 or -0.7, R/a
/// log-uniform in [1.2, 8], Theta in (-pi, pi]: the field on the series route and on the axisymmetric
/// sphere agree within the two routes' errors (the series' bound plus the BEM's estimate) and to 1e-9
/// of max(|U|, |U0|) (the accuracy the seam states for the axisymmetric sphere: measured 1.2e-12 in
/// docs/bem-laplace.md), and each agrees with `SeriesField` (the series through `janus-series`
/// directly) to rounding.
#[test]
fn series_and_axisymmetric_routes_agree_on_a_random_box() -> TestResult {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut worst: f64 = 0.0;
    for _ in 0..2 {
        let chi = rng.random_range(-0.9..0.9);
        for _ in 0..3 {
            let beta = rng.random_range(-3.0..10.0);
            let alpha = rng.random_range(-10.0..10.0);
            let u0 = if rng.random_bool(0.5) { 1.0 } else { -0.7 };
            let series = SolverField::new(Route::Series, JanusShape::Sphere, chi, beta, alpha, u0)?;
            let bem = SolverField::new(
                Route::Axisymmetric,
                JanusShape::Sphere,
                chi,
                beta,
                alpha,
                u0,
            )?;
            let direct = SeriesField::new(chi, beta, alpha, u0)?;
            assert!(
                (series.speed_scale() - direct.speed_scale()).abs() <= 1e-12 * direct.speed_scale()
            );
            assert!((bem.speed_scale() - direct.speed_scale()).abs() <= 1e-9 * u0.abs());
            for _ in 0..8 {
                let r = rng.random_range(1.2f64.ln()..8f64.ln()).exp();
                let theta = rng.random_range(-PI..PI);
                let (s, b) = (series.estimate(r, theta)?, bem.estimate(r, theta)?);
                assert_eq!(
                    (s.estimate.kind, b.estimate.kind),
                    (ErrorKind::Bound, ErrorKind::Estimate)
                );
                assert_eq!(series.velocity(r, theta)?, *s.value());
                assert_eq!(bem.velocity(r, theta)?, *b.value());
                let diff = s.value().max_abs_diff(b.value());
                let scale = s.value().max_abs().max(u0.abs());
                assert!(
                    diff <= s.error() + b.error(),
                    "chi {chi} beta {beta} alpha {alpha} R {r} Theta {theta}: {diff:e} beyond {:e} + {:e}",
                    s.error(),
                    b.error()
                );
                assert!(
                    diff <= 1e-9 * scale,
                    "R {r} Theta {theta}: {diff:e} of {scale}"
                );
                let d = direct.velocity(r, theta)?;
                assert!(d.max_abs_diff(s.value()) <= 1e-14 * scale);
                worst = worst.max(diff / scale);
            }
        }
    }
    println!("series against the axisymmetric sphere: worst {worst:.2e} of max(|U|, |U0|)");
    Ok(())
}

/// Fields of one (route, shape, chi) share the cached solver whatever (beta, alpha, U0), chi = -0.0
/// included; another chi or another shape is another set-up. The spheroid's field (its fine cut) is
/// its estimate's value to the last bit.
#[test]
fn fields_share_the_cached_set_up() -> TestResult {
    let sphere = JanusShape::Sphere;
    let a = SolverField::new(Route::Series, sphere, 0.0, 1.0, 2.0, 1.0)?;
    let b = SolverField::new(Route::Series, sphere, -0.0, 10.0, -10.0, -0.7)?;
    assert!(Arc::ptr_eq(a.solver(), b.solver()));
    assert_eq!(a.solver().chi().to_bits(), 0.0f64.to_bits());
    let c = SolverField::new(Route::Series, sphere, 0.25, 1.0, 2.0, 1.0)?;
    assert!(!Arc::ptr_eq(a.solver(), c.solver()));
    assert!(Arc::ptr_eq(
        c.solver(),
        &shared_velocity_solver(Route::Series, sphere, 0.25)?
    ));

    // The spheroid of the spheroid tests (A = 2, chi = 0): one set-up for the whole process.
    let prolate = JanusShape::spheroid(2.0)?;
    let f = SolverField::new(Route::Axisymmetric, prolate, 0.0, 10.0, -10.0, 1.0)?;
    let g = SolverField::new(Route::Axisymmetric, prolate, -0.0, 1.0, 1.0, 1.0)?;
    assert!(Arc::ptr_eq(f.solver(), g.solver()));
    assert!(!Arc::ptr_eq(
        f.solver(),
        &shared_velocity_solver(Route::Axisymmetric, JanusShape::spheroid(1.0)?, 0.0)?
    ));
    for (r, theta) in [(2.5, 0.4), (4.0, 2.2), (1.2, 1.5)] {
        let e = f.estimate(r, theta)?;
        assert_eq!(f.velocity(r, theta)?, *e.value());
        assert!(e.error() > 0.0 && e.error() < 1e-6, "{e:?}");
    }
    assert!(f
        .describe()
        .starts_with("axisymmetric route, Janus spheroid (aspect c/b = 2"));
    Ok(())
}
