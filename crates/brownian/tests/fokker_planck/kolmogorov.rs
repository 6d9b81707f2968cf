//! The backward Kolmogorov solver against exact solutions: free diffusion (closed form), a radial
//! drift (the 1D quadrature formula), a Legendre mode (modified spherical Bessel functions) and a
//! manufactured solution with every drift term.

use super::integrate;
use janus_brownian::kolmogorov::{
    mean_first_passage, solve_backward, FokkerPlanckError, FokkerPlanckParams, Resolution,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn zero(_: f64, _: f64) -> (f64, f64, f64) {
    (0.0, 0.0, 0.0)
}

#[test]
fn free_diffusion_matches_the_closed_form() {
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    for _ in 0..6 {
        let d_t = rng.random_range(0.02..2.0);
        let d_r = rng.random_range(0.02..2.0);
        let r_out = rng.random_range(1.5..12.0);
        let p = FokkerPlanckParams::new(d_t, d_r, 1.0, r_out).unwrap();
        let sol = mean_first_passage(&p, Resolution { n_r: 40, n_l: 4 }, &zero).unwrap();
        for _ in 0..8 {
            let r0 = rng.random_range(1.0..r_out);
            let th = rng.random_range(0.0..PI);
            let exact =
                (r_out * r_out - r0 * r0) / (6.0 * d_t) + (1.0 / r_out - 1.0 / r0) / (3.0 * d_t);
            let v = sol.at(r0, th).unwrap();
            let scale = (r_out * r_out - 1.0) / (6.0 * d_t);
            assert!(
                (v.tau - exact).abs() <= 1e-10 * scale,
                "r_out {r_out} r0 {r0}: {} vs {exact}",
                v.tau
            );
            assert!(v.tau_err <= 1e-9 * scale, "tau_err {}", v.tau_err);
        }
    }
}

#[test]
fn radial_drift_matches_the_quadrature_formula() {
    // U_R = v / R^2 + w: phi(R) = int U / D = (w R - v / R) / D, and
    // tau(r0) = int_{r0}^{R_out} e^{-phi(y)} / (D y^2) int_1^y x^2 e^{phi(x)} dx dy.
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..4 {
        let d_t = rng.random_range(0.2..1.0);
        let v = rng.random_range(-1.5..1.5);
        let w = rng.random_range(-0.5..0.5);
        let r_out = rng.random_range(2.0..6.0);
        let p = FokkerPlanckParams::new(d_t, 0.75 * d_t, 1.0, r_out).unwrap();
        let drift = move |r: f64, _: f64| (v / (r * r) + w, 0.0, 0.0);
        let sol = mean_first_passage(&p, Resolution { n_r: 48, n_l: 4 }, &drift).unwrap();
        let phi = |r: f64| (w * r - v / r) / d_t;
        for _ in 0..4 {
            let r0 = rng.random_range(1.0..r_out);
            let exact = integrate(r0, r_out, |y| {
                (-phi(y)).exp() / (d_t * y * y) * integrate(1.0, y, |x| x * x * phi(x).exp())
            });
            let got = sol.at(r0, 1.0).unwrap();
            assert!(
                (got.tau - exact).abs() <= 1e-10 * exact.abs().max(1.0),
                "v {v} w {w} r0 {r0}: {} vs {exact}",
                got.tau
            );
            assert!(
                (got.tau - exact).abs() <= got.tau_err.max(1e-12 * exact),
                "err {} tau_err {} tau {}",
                (got.tau - exact).abs(),
                got.tau_err,
                got.tau
            );
        }
    }
}

/// Modified spherical Bessel functions of order 1 and their derivatives.
fn i1(x: f64) -> (f64, f64) {
    let v = (x * x.cosh() - x.sinh()) / (x * x);
    let i0 = x.sinh() / x;
    (v, i0 - 2.0 * v / x)
}
fn k1(x: f64) -> (f64, f64) {
    let e = (-x).exp();
    (
        e * (1.0 / x + 1.0 / (x * x)),
        -e * (1.0 / x + 2.0 / (x * x) + 2.0 / (x * x * x)),
    )
}

#[test]
fn legendre_mode_matches_the_bessel_solution() {
    // L (cos Theta) = -2 (D_r + D_t / R^2) cos Theta for zero drift, so with the source
    // g = 2 (D_r + D_t / R^2) cos Theta the solution is u = T(R) cos Theta, T = 1 + A i_1(kR) +
    // B k_1(kR), k^2 = 2 D_r / D_t, with T'(r_in) = 0 and T(r_out) = 0.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..4 {
        let d_t = rng.random_range(0.1..1.0);
        let d_r = rng.random_range(0.1..1.0);
        let r_in = rng.random_range(1.0..1.5);
        let r_out = r_in + rng.random_range(0.5..4.0);
        let p = FokkerPlanckParams::new(d_t, d_r, r_in, r_out).unwrap();
        let source = |r: f64, th: f64| 2.0 * (d_r + d_t / (r * r)) * th.cos();
        let sol = solve_backward(&p, Resolution { n_r: 40, n_l: 6 }, &zero, source).unwrap();
        let k = (2.0 * d_r / d_t).sqrt();
        let (ia, ib) = (i1(k * r_in).1, k1(k * r_in).1);
        let (oa, ob) = (i1(k * r_out).0, k1(k * r_out).0);
        // A ia + B ib = 0, A oa + B ob = -1.
        let det = ia * ob - ib * oa;
        let (a, b) = (ib / det, -ia / det);
        for _ in 0..6 {
            let r = rng.random_range(r_in..r_out);
            let th = rng.random_range(0.0..PI);
            let exact = (1.0 + a * i1(k * r).0 + b * k1(k * r).0) * th.cos();
            let got = sol.at(r, th).unwrap();
            assert!(
                (got.tau - exact).abs() <= 1e-10,
                "r {r} th {th}: {} vs {exact}",
                got.tau
            );
        }
    }
}

#[test]
fn manufactured_solution_with_angular_drift() {
    // u = cos(kappa (R - r_in)) exp(a cos Theta), kappa = pi / (2 (r_out - r_in)); g = -L u with the
    // drift (U_R, U_phi, Omega_z) = (0.7 cos - 0.4 / R^2, 0.5 sin, -0.9 sin cos / R).
    let (d_t, d_r, r_in, r_out, amp) = (0.4, 0.3, 1.0, 4.0, 0.8);
    let kappa = PI / (2.0 * (r_out - r_in));
    let drift = |r: f64, th: f64| {
        (
            0.7 * th.cos() - 0.4 / (r * r),
            0.5 * th.sin(),
            -0.9 * th.sin() * th.cos() / r,
        )
    };
    let u = |r: f64, th: f64| (kappa * (r - r_in)).cos() * (amp * th.cos()).exp();
    let source = |r: f64, th: f64| {
        let (s, ds, d2s) = (
            (kappa * (r - r_in)).cos(),
            -kappa * (kappa * (r - r_in)).sin(),
            -kappa * kappa * (kappa * (r - r_in)).cos(),
        );
        let f = (amp * th.cos()).exp();
        let df = -amp * th.sin() * f;
        let lap = (amp * amp * th.sin().powi(2) - 2.0 * amp * th.cos()) * f;
        let (ur, uphi, om) = drift(r, th);
        let lu = ur * ds * f
            + (om - uphi / r) * s * df
            + d_t * (d2s + 2.0 * ds / r) * f
            + (d_r + d_t / (r * r)) * s * lap;
        -lu
    };
    let p = FokkerPlanckParams::new(d_t, d_r, r_in, r_out).unwrap();
    let sol = solve_backward(&p, Resolution { n_r: 36, n_l: 24 }, &drift, source).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..40 {
        let r = rng.random_range(r_in..r_out);
        let th = rng.random_range(0.0..PI);
        let got = sol.at(r, th).unwrap();
        let exact = u(r, th);
        assert!(
            (got.tau - exact).abs() <= 1e-11,
            "{r} {th}: {} vs {exact}",
            got.tau
        );
        assert!(got.tau_err <= 1e-8);
    }
}

#[test]
fn bad_input_is_refused() {
    assert!(matches!(
        FokkerPlanckParams::new(-1.0, 1.0, 1.0, 2.0),
        Err(FokkerPlanckError::NotPositive { name: "d_t", .. })
    ));
    assert!(matches!(
        FokkerPlanckParams::new(1.0, f64::NAN, 1.0, 2.0),
        Err(FokkerPlanckError::NotPositive { name: "d_r", .. })
    ));
    assert!(matches!(
        FokkerPlanckParams::new(1.0, 1.0, 0.5, 2.0),
        Err(FokkerPlanckError::BadRadii { .. })
    ));
    assert!(matches!(
        FokkerPlanckParams::new(1.0, 1.0, 3.0, 2.0),
        Err(FokkerPlanckError::BadRadii { .. })
    ));
    let p = FokkerPlanckParams::new(1.0, 1.0, 1.0, 2.0).unwrap();
    assert!(matches!(
        mean_first_passage(&p, Resolution { n_r: 2, n_l: 4 }, &zero),
        Err(FokkerPlanckError::Resolution { name: "n_r", .. })
    ));
    assert!(matches!(
        mean_first_passage(&p, Resolution { n_r: 400, n_l: 400 }, &zero),
        Err(FokkerPlanckError::TooLarge { .. })
    ));
    let nan = |_: f64, _: f64| (f64::NAN, 0.0, 0.0);
    assert!(matches!(
        mean_first_passage(&p, Resolution { n_r: 8, n_l: 4 }, &nan),
        Err(FokkerPlanckError::NotFinite { .. })
    ));
    let sol = mean_first_passage(&p, Resolution { n_r: 8, n_l: 4 }, &zero).unwrap();
    assert!(matches!(
        sol.at(2.5, 0.1),
        Err(FokkerPlanckError::Outside { .. })
    ));
    assert!(matches!(
        sol.at(1.5, -0.1),
        Err(FokkerPlanckError::Outside { .. })
    ));
}
