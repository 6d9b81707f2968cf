//! Every azimuthal mode on the meridian: the surface concentration of the Janus sphere with the
//! singularity anywhere against the series (SI Eq. A9), the spheroid's point source against its
//! separable image, and the refusals.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use janus_core::Singularity;
use janus_exact::point_source_spheroid::PointSourceSpheroid;
use janus_particle::all_modes::{AllModesJanus, AllModesOptions};
use janus_series::{JanusBalance, Truncation};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// The series' surface concentration and gradient (tolerance mode: closed forms, error below 1e-13 of
/// |C|).
fn series_c(chi: f64, alpha: f64, r: f64, theta: f64, ts: f64, ps: f64) -> (f64, [f64; 3]) {
    let f = janus_series::concentration::surface_field(
        JanusBalance::new(chi).unwrap(),
        Singularity { alpha, r, theta },
        ts,
        ps,
        Truncation::default(),
    )
    .unwrap();
    (f.c.value, f.grad)
}

/// One configuration: the worst relative error over its surface points (relative to `max(|C|, 1)`),
/// whether every estimate covered its error (plus the series' 1e-13), the mode count, the solve time
/// and the worst gradient error relative to the largest gradient.
fn worst_error(
    janus: &AllModesJanus,
    alpha: f64,
    r: f64,
    theta: f64,
    opts: &AllModesOptions,
    points: &[(f64, f64)],
) -> (f64, bool, usize, f64, f64) {
    let field = janus.solve(alpha, r, theta, opts).unwrap();
    let mut worst = 0.0f64;
    let mut covered = true;
    let (mut gerr, mut gscale) = (0.0f64, 0.0f64);
    for &(ts, ps) in points {
        let got = field.surface(ts, ps).unwrap();
        let (exact, grad) = series_c(janus.chi(), alpha, r, theta, ts, ps);
        let g = Vector3::from(grad);
        gerr = gerr.max((got.grad.value - g).norm());
        gscale = gscale.max(g.norm());
        let err = (got.c.value - exact).abs();
        worst = worst.max(err / exact.abs().max(1.0));
        let ok = err <= got.c.error + 1e-13 * exact.abs().max(1.0);
        if !ok {
            println!(
                "  not covered at ({ts:.4}, {ps:.4}): C {exact:.6} error {err:.2e} estimate {:.2e} (truncation {:.1e}, discretization {:.1e})",
                got.c.error, got.truncation, got.discretization
            );
        }
        covered &= ok;
    }
    (
        worst,
        covered,
        field.modes(),
        field.solve_s(),
        gerr / gscale,
    )
}

#[test]
fn surface_concentration_matches_the_series_over_a_random_box() {
    // Random chi in (-0.9, 0.9), alpha in [-2, 2], R/a in [1.05, 8] (two cases at 1.05, two at 1.2,
    // the rest log-uniform), Theta in [0, pi]; per case six random surface points and two 0.01 from the rim. Target
    // 1e-10 relative (to max(|C|, 1)), the surface gradient 1e-7 of its largest value (the rim's
    // logarithm); the same cases with the modes cut at tolerance 1e-3 miss the target.
    let mut rng = ChaCha8Rng::seed_from_u64(24_2024);
    let mut janus: Option<AllModesJanus> = None;
    let mut worst_all = 0.0f64;
    let mut worst_cut = 0.0f64;
    for case in 0..8 {
        let chi = if case % 4 == 0 {
            -0.9 + 1.8 * rng.random::<f64>()
        } else {
            janus.as_ref().unwrap().chi()
        };
        if case % 4 == 0 {
            janus = Some(AllModesJanus::sphere(chi).unwrap());
        }
        let j = janus.as_ref().unwrap();
        let alpha = -2.0 + 4.0 * rng.random::<f64>();
        let r = match case {
            0 | 4 => 1.05,
            1 | 5 => 1.2,
            _ => 1.05 * (8.0f64 / 1.05).powf(rng.random::<f64>()),
        };
        let theta = PI * rng.random::<f64>();
        let rim = j.rim();
        let mut points: Vec<(f64, f64)> = (0..6)
            .map(|_| (PI * rng.random::<f64>(), 2.0 * PI * rng.random::<f64>()))
            .collect();
        points.push((rim - 0.01, 2.0 * PI * rng.random::<f64>()));
        points.push((rim + 0.01, 2.0 * PI * rng.random::<f64>()));
        let (worst, covered, modes, time, grad) =
            worst_error(j, alpha, r, theta, &AllModesOptions::default(), &points);
        let cut = AllModesOptions {
            tolerance: 1e-3,
            ..AllModesOptions::default()
        };
        let (worst_few, _, few, _, _) = worst_error(j, alpha, r, theta, &cut, &points);
        println!(
            "chi {chi:+.3} alpha {alpha:+.3} R {r:.4} Theta {theta:.3}: M = {modes} ({time:.2} s) \
             error {worst:.2e} (estimate covers: {covered}), gradient {grad:.2e}; M = {few}: \
             {worst_few:.2e}"
        );
        assert!(grad < 1e-7, "R = {r}, Theta = {theta}: gradient {grad:e}");
        assert!(worst < 1e-10, "R = {r}, Theta = {theta}: {worst:e}");
        assert!(
            covered,
            "R = {r}, Theta = {theta}: estimate below the error"
        );
        worst_all = worst_all.max(worst);
        worst_cut = worst_cut.max(worst_few);
    }
    println!("worst {worst_all:.2e}; with the modes cut at 1e-3: {worst_cut:.2e}");
    assert!(
        worst_cut > 1e-8,
        "too few modes should miss the target: {worst_cut:e}"
    );
}

#[test]
fn spheroid_point_source_matches_the_separable_image() {
    // The source part (alpha = 1 minus alpha = 0) on the equal-volume spheroids of aspect 1/2 and 2,
    // off the axis, against the spheroidal-harmonic Neumann image of janus-exact: 1e-11 relative.
    let mut rng = ChaCha8Rng::seed_from_u64(2402);
    for aspect in [0.5, 2.0] {
        let janus = AllModesJanus::spheroid(aspect, 0.3 - 0.6 * rng.random::<f64>()).unwrap();
        let (b, c) = (janus.meridian().b(), janus.meridian().c());
        let r = (1.2 + 0.5 * rng.random::<f64>()) * b.max(c);
        let theta = 0.2 + 2.7 * rng.random::<f64>();
        let opts = AllModesOptions::default();
        let with = janus.solve(1.0, r, theta, &opts).unwrap();
        let without = janus.solve(0.0, r, theta, &opts).unwrap();
        let source = Vector3::new(-r * theta.sin().abs(), 0.0, -r * theta.cos());
        let exact = PointSourceSpheroid::new(aspect, source).unwrap();
        let mut worst = 0.0f64;
        for _ in 0..12 {
            let t = PI * rng.random::<f64>();
            let phi = 2.0 * PI * rng.random::<f64>();
            let got =
                with.surface(t, phi).unwrap().c.value - without.surface(t, phi).unwrap().c.value;
            let want = exact.surface(t.cos(), phi).unwrap().c;
            worst = worst.max(((got - want) / want).abs());
        }
        println!(
            "aspect {aspect}: R {r:.3} Theta {theta:.3} gap {:.3}: M = {}, worst {worst:.2e}",
            with.gap(),
            with.modes()
        );
        assert!(worst < 1e-11, "aspect {aspect}: {worst:e}");
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    use janus_particle::ParticleError;
    let invalid = |e: ParticleError| matches!(e, ParticleError::InvalidParameter { .. });
    assert!(invalid(AllModesJanus::sphere(1.0).unwrap_err()));
    assert!(invalid(AllModesJanus::sphere(f64::NAN).unwrap_err()));
    assert!(invalid(AllModesJanus::spheroid(5.0, 0.0).unwrap_err()));
    let janus = AllModesJanus::sphere(0.2).unwrap();
    let opts = AllModesOptions::default();
    assert!(invalid(janus.solve(1.0, 0.9, 1.0, &opts).unwrap_err()));
    assert!(invalid(janus.solve(1.0, 2.0, f64::NAN, &opts).unwrap_err()));
    assert!(invalid(
        janus.solve(f64::INFINITY, 2.0, 1.0, &opts).unwrap_err()
    ));
    let bad_tol = AllModesOptions {
        tolerance: 0.0,
        ..opts
    };
    assert!(invalid(janus.solve(1.0, 2.0, 1.0, &bad_tol).unwrap_err()));
    // Near contact off the axis needs hundreds of modes: a cap of 50 refuses it.
    let few = AllModesOptions {
        max_modes: 50,
        ..opts
    };
    assert!(invalid(janus.solve(1.0, 1.05, 1.5, &few).unwrap_err()));
    let field = janus.solve(1.0, 3.0, 1.0, &opts).unwrap();
    assert!(invalid(field.surface(4.0, 0.0).unwrap_err()));
    assert!(invalid(field.surface(1.0, f64::NAN).unwrap_err()));
    assert!(field.surface(0.0, 0.3).unwrap().c.value.is_finite());
    assert!(field
        .surface(PI, 0.3)
        .unwrap()
        .grad
        .value
        .iter()
        .all(|v| v.is_finite()));
}

#[test]
fn a_shared_source_gives_the_solved_field() {
    // One source solve serves every chi and alpha: the field of `solve` (the same operations, to
    // rounding); a source of another shape is refused.
    let opts = AllModesOptions::default();
    let a = AllModesJanus::sphere(0.3).unwrap();
    let b = AllModesJanus::sphere(-0.4).unwrap();
    let source = a.source(2.5, 1.1, &opts).unwrap();
    for (janus, alpha) in [(&a, 1.5), (&b, -0.7)] {
        let shared = janus.field(alpha, &source).unwrap();
        let own = janus.solve(alpha, 2.5, 1.1, &opts).unwrap();
        assert_eq!(shared.modes(), own.modes());
        for (t, phi) in [(0.4, 0.2), (1.9, 4.0), (janus.rim() + 0.01, 2.0)] {
            let (x, y) = (
                shared.surface(t, phi).unwrap(),
                own.surface(t, phi).unwrap(),
            );
            assert!(
                (x.c.value - y.c.value).abs() <= 1e-14 * y.c.value.abs(),
                "{x:?} {y:?}"
            );
            assert!(
                (x.c.error - y.c.error).abs() <= 1e-6 * y.c.error,
                "{x:?} {y:?}"
            );
        }
    }
    let spheroid = AllModesJanus::spheroid(2.0, 0.3).unwrap();
    let e = spheroid.field(1.0, &source).unwrap_err();
    assert!(
        matches!(e, janus_particle::ParticleError::InvalidParameter { .. }),
        "{e}"
    );
    assert!(a.field(f64::NAN, &source).is_err());
}

#[test]
fn exterior_concentration_matches_the_series() {
    // Exterior points at r_p from 1.01 to 5 (random directions, a pole among them), off-axis
    // singularities at R/a = 1.2 and 3: against SI Eq. A9 to 1e-10 relative, the estimate covering
    // the error; a point inside is refused.
    let mut rng = ChaCha8Rng::seed_from_u64(2425);
    let opts = AllModesOptions::default();
    let mut worst = 0.0f64;
    for r in [1.2, 3.0] {
        let chi = -0.6 + 1.2 * rng.random::<f64>();
        let janus = AllModesJanus::sphere(chi).unwrap();
        let (alpha, theta) = (
            -2.0 + 4.0 * rng.random::<f64>(),
            0.3 + 2.5 * rng.random::<f64>(),
        );
        let field = janus.solve(alpha, r, theta, &opts).unwrap();
        for (k, r_p) in [1.01, 1.05, 1.2, 2.0, 5.0].into_iter().enumerate() {
            let ts = if k == 2 {
                0.0
            } else {
                PI * rng.random::<f64>()
            };
            let ps = 2.0 * PI * rng.random::<f64>();
            let got = field.exterior(r_p * ts.sin(), r_p * ts.cos(), ps).unwrap();
            let want = janus_series::concentration::concentration(
                JanusBalance::new(chi).unwrap(),
                Singularity { alpha, r, theta },
                janus_series::FieldPoint {
                    r_p,
                    theta_s: ts,
                    phi_s: ps,
                },
                Truncation::default(),
            )
            .unwrap()
            .value;
            let err = (got.value - want).abs();
            println!(
                "R {r} r_p {r_p} theta_s {ts:.3}: C {want:.12} error {:.1e} estimate {:.1e}",
                err / want.abs(),
                got.error
            );
            assert!(
                err < 1e-10 * want.abs(),
                "R {r} r_p {r_p}: {} vs {want}",
                got.value
            );
            assert!(
                err <= got.error + 1e-13 * want.abs(),
                "R {r} r_p {r_p}: estimate {}",
                got.error
            );
            worst = worst.max(err / want.abs());
        }
        assert!(field.exterior(0.5, 0.5, 0.0).is_err());
        assert!(field.exterior(1.5, f64::NAN, 0.0).is_err());
    }
    println!("worst {worst:.2e}");
}
