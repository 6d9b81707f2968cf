//! The stationary Fokker-Planck solver against exact densities: uniform for pure diffusion, the
//! Boltzmann density for a gradient drift.

use super::integrate;
use janus_brownian::kolmogorov::{FokkerPlanckError, FokkerPlanckParams, Resolution};
use janus_brownian::stationary::stationary_density;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

#[test]
fn pure_diffusion_is_uniform_in_the_volume() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let zero = |_: f64, _: f64| (0.0, 0.0, 0.0);
    for _ in 0..3 {
        let (d_t, d_r) = (rng.random_range(0.05..2.0), rng.random_range(0.05..2.0));
        let r_in = rng.random_range(1.0..2.0);
        let r_out = r_in + rng.random_range(0.5..8.0);
        let p = FokkerPlanckParams::new(d_t, d_r, r_in, r_out).unwrap();
        let s = stationary_density(&p, Resolution { n_r: 24, n_l: 6 }, &zero).unwrap();
        let exact = 3.0 / (2.0 * (r_out.powi(3) - r_in.powi(3)));
        for _ in 0..10 {
            let (r, th) = (rng.random_range(r_in..r_out), rng.random_range(0.0..PI));
            let v = s.density(r, th).unwrap();
            assert!(
                (v.density - exact).abs() <= 1e-10 * exact,
                "{} vs {exact}",
                v.density
            );
            let m = s.radial_density(r).unwrap();
            let m_exact = 3.0 * r * r / (r_out.powi(3) - r_in.powi(3));
            assert!((m.density - m_exact).abs() <= 1e-10 * m_exact);
        }
    }
}

#[test]
fn gradient_drift_gives_the_boltzmann_density() {
    // V = k1 / R + k2 cos(Theta) / R; b = -D grad V: U_R = -D_t V_R, U_phi = 0,
    // Omega_z = dTheta/dt = -A(R) V_Theta = A(R) k2 sin(Theta) / R.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..3 {
        let (d_t, d_r) = (rng.random_range(0.2..1.0), rng.random_range(0.2..1.0));
        let (k1, k2) = (rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0));
        let (r_in, r_out) = (1.0, rng.random_range(2.0..5.0));
        let v = move |r: f64, th: f64| (k1 + k2 * th.cos()) / r;
        let drift = move |r: f64, th: f64| {
            let dv_dr = -(k1 + k2 * th.cos()) / (r * r);
            let a = d_r + d_t / (r * r);
            (-d_t * dv_dr, 0.0, a * k2 * th.sin() / r)
        };
        // Z = int R^2 e^{-k1/R} int_{-1}^{1} e^{-k2 c / R} dc dR.
        let z = integrate(r_in, r_out, |r| {
            let h = k2 / r;
            let ang = if h.abs() < 1e-12 {
                2.0
            } else {
                2.0 * h.sinh() / h
            };
            r * r * (-k1 / r).exp() * ang
        });
        let p = FokkerPlanckParams::new(d_t, d_r, r_in, r_out).unwrap();
        let s = stationary_density(&p, Resolution { n_r: 36, n_l: 24 }, &drift).unwrap();
        let scale = (k1.abs() + k2.abs()).exp() / z;
        for _ in 0..20 {
            let (r, th) = (rng.random_range(r_in..r_out), rng.random_range(0.0..PI));
            let exact = (-v(r, th)).exp() / z;
            let got = s.density(r, th).unwrap();
            assert!(
                (got.density - exact).abs() <= 1e-10 * scale,
                "k {k1} {k2} r {r} th {th}: {} vs {exact}",
                got.density
            );
            assert!(got.density_err <= 1e-8 * scale);
        }
    }
}

#[test]
fn bad_input_is_refused() {
    let p = FokkerPlanckParams::new(1.0, 1.0, 1.0, 2.0).unwrap();
    let zero = |_: f64, _: f64| (0.0, 0.0, 0.0);
    assert!(matches!(
        stationary_density(&p, Resolution { n_r: 8, n_l: 1 }, &zero),
        Err(FokkerPlanckError::Resolution { name: "n_l", .. })
    ));
    let inf = |_: f64, _: f64| (0.0, f64::INFINITY, 0.0);
    assert!(matches!(
        stationary_density(&p, Resolution { n_r: 8, n_l: 4 }, &inf),
        Err(FokkerPlanckError::NotFinite { .. })
    ));
    let s = stationary_density(&p, Resolution { n_r: 8, n_l: 4 }, &zero).unwrap();
    assert!(matches!(
        s.density(0.9, 0.0),
        Err(FokkerPlanckError::Outside { .. })
    ));
    assert!(matches!(
        s.radial_density(f64::NAN),
        Err(FokkerPlanckError::Outside { .. })
    ));
}
