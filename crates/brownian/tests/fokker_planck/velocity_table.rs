//! The velocity table against the series (janus_series at tolerance 1e-14) over a random box: the
//! certified bound holds at every sample, the error is below 1e-10 of the row scale at every sample.

use janus_brownian::velocity_table::{TableOptions, VelocityTable, VelocityTableError};
use janus_series::{JanusParticle, SeriesOptions, Truncation};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

const SAMPLES: usize = 2000;

fn check_particle(chi: f64, beta: f64, alpha: f64, u0: f64, rng: &mut ChaCha8Rng) {
    let table = VelocityTable::build(chi, beta, alpha, u0, TableOptions::default()).unwrap();
    let rel = table.relative_bound();
    assert!(
        rel <= 1e-10,
        "chi {chi} beta {beta} alpha {alpha}: certified {rel:.3e}"
    );
    let particle = JanusParticle::new(chi, beta, u0).unwrap();
    let options = SeriesOptions {
        truncation: Truncation::Tolerance(1e-14),
        ..SeriesOptions::default()
    };
    let mut worst: f64 = 0.0;
    for _ in 0..SAMPLES {
        // R log-uniform in R - 1 over [0.01, 100], Theta uniform.
        let r = 1.0 + 10f64.powf(rng.random_range(-2.0..2.0));
        let theta = rng.random_range(0.0..PI);
        let got = table.velocity(r, theta).unwrap();
        let v = particle.velocity(alpha, r, theta, &options).unwrap();
        let exact = v.velocity.components();
        let scale = exact
            .iter()
            .fold(0.01 * u0.abs(), |m: f64, x: &f64| m.max(x.abs()));
        for (c, &exact_c) in exact.iter().enumerate() {
            let err = (got.velocity[c] - exact_c).abs();
            assert!(
                err <= got.err_bound[c] + v.err_bound,
                "chi {chi} R {r} Theta {theta} comp {c}: err {err:.3e} bound {:.3e}",
                got.err_bound[c]
            );
            assert!(got.err_bound[c] <= 1e-9 * scale);
            worst = worst.max(err / scale);
        }
    }
    assert!(worst <= 1e-10, "worst relative error {worst:.3e}");
}

#[test]
fn table_agrees_with_the_series_over_the_box() {
    let mut rng = ChaCha8Rng::seed_from_u64(2025);
    // The Fig. 5c/7a trap (chi = 0, beta = 10, alpha = -10) and a random particle.
    check_particle(0.0, 10.0, -10.0, 1.0, &mut rng);
    for _ in 0..1 {
        let chi = rng.random_range(-0.8..0.8);
        let beta = rng.random_range(-3.0..3.0);
        let alpha = rng.random_range(-20.0..20.0);
        let u0 = if rng.random_bool(0.5) { 1.0 } else { -0.5 };
        check_particle(chi, beta, alpha, u0, &mut rng);
    }
}

#[test]
fn parity_extends_the_table() {
    let table = VelocityTable::build(0.3, -1.0, 5.0, 1.0, TableOptions::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..200 {
        let r = rng.random_range(1.01..6.0);
        let th = rng.random_range(0.0..PI);
        let a = table.velocity(r, th).unwrap().velocity;
        let b = table.velocity(r, -th).unwrap().velocity;
        let c = table.velocity(r, th + 2.0 * PI).unwrap().velocity;
        assert_eq!(a[0], b[0]);
        assert_eq!(a[1], -b[1]);
        assert_eq!(a[2], -b[2]);
        for k in 0..3 {
            assert!((a[k] - c[k]).abs() <= 1e-12 * (1.0 + a[k].abs()));
        }
    }
}

#[test]
fn bad_input_is_refused() {
    assert!(matches!(
        VelocityTable::build(1.5, 0.0, 1.0, 1.0, TableOptions::default()),
        Err(VelocityTableError::Series(_))
    ));
    assert!(matches!(
        VelocityTable::build(0.0, 0.0, f64::NAN, 1.0, TableOptions::default()),
        Err(VelocityTableError::Series(_))
    ));
    let bad_r = TableOptions {
        r_min: 1.0,
        ..TableOptions::default()
    };
    assert!(matches!(
        VelocityTable::build(0.0, 0.0, 1.0, 1.0, bad_r),
        Err(VelocityTableError::BadInnerRadius { .. })
    ));
    let bad_degree = TableOptions {
        degree: 2,
        ..TableOptions::default()
    };
    assert!(matches!(
        VelocityTable::build(0.0, 0.0, 1.0, 1.0, bad_degree),
        Err(VelocityTableError::BadDegree { value: 2 })
    ));
    let coarse = TableOptions {
        r_min: 2.0,
        degree: 8,
    };
    let table = VelocityTable::build(0.0, 0.0, 1.0, 1.0, coarse).unwrap();
    assert!(matches!(
        table.velocity(1.5, 0.0),
        Err(VelocityTableError::Outside { .. })
    ));
    assert!(matches!(
        table.velocity(3.0, f64::INFINITY),
        Err(VelocityTableError::Outside { .. })
    ));
}
