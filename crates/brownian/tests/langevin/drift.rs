use janus_brownian::kolmogorov::PlanarDrift;
use janus_brownian::{
    BrownianError, BrownianModel, Drift, JanusDrift, Planar, SelfPropulsion, SolverDrift, ZeroDrift,
};
use janus_particle::{Configuration, SeriesSolver, VelocitySolver};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

#[test]
fn the_series_drift_is_the_seam_value() {
    // Random particles and positions over R in [1.01, 20], Theta in [0, pi]: the drift is the
    // seam's series value to the last bit.
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    for _ in 0..40 {
        let chi = rng.random_range(-0.9..0.9);
        let beta = rng.random_range(-1.0..2.0);
        let alpha = rng.random_range(-3.0..3.0);
        let u0 = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let r = rng.random_range(1.01..20.0);
        let theta = rng.random_range(0.0..std::f64::consts::PI);
        let model = BrownianModel::new(chi, beta, alpha, u0, 10.0).unwrap();
        let drift = SolverDrift::series(&model).unwrap();
        let solver = SeriesSolver::new(chi).unwrap();
        let config = Configuration::particle(chi, beta, u0)
            .unwrap()
            .at(alpha, r, theta)
            .unwrap();
        let want = solver.velocity_value(&config).unwrap();
        assert_eq!(drift.velocity(r, theta).unwrap(), want);
    }
}

#[test]
fn the_drift_clamps_below_r_min() {
    let model = BrownianModel::new(0.0, 0.5, 2.0, 1.0, 10.0).unwrap();
    let drift = SolverDrift::series(&model).unwrap();
    let at_min = drift.velocity(1.01, 0.7).unwrap();
    for r in [0.5, 1.0, 1.005, 1.01] {
        assert_eq!(drift.velocity(r, 0.7).unwrap(), at_min, "r = {r}");
    }
    assert_ne!(drift.velocity(1.02, 0.7).unwrap(), at_min);
    let low = SolverDrift::series(&model)
        .unwrap()
        .with_r_min(1.005)
        .unwrap();
    assert_ne!(low.velocity(1.0, 0.7).unwrap(), at_min);
    assert!(SolverDrift::series(&model)
        .unwrap()
        .with_r_min(1.0)
        .is_err());
    let other = Arc::new(SeriesSolver::new(0.3).unwrap());
    assert!(matches!(
        SolverDrift::new(other, &model),
        Err(BrownianError::ChiMismatch { .. })
    ));
}

#[test]
fn self_propulsion_points_along_the_axis() {
    let drift = SelfPropulsion::new(-2.0).unwrap();
    let v = drift.velocity(3.0, std::f64::consts::FRAC_PI_2).unwrap();
    assert!((v.u_r).abs() < 1e-15 && v.u_phi == -2.0 && v.omega_z == 0.0);
    let z = ZeroDrift.velocity(1.5, 1.0).unwrap();
    assert_eq!((z.u_r, z.u_phi, z.omega_z), (0.0, 0.0, 0.0));
    assert!(SelfPropulsion::new(f64::NAN).is_err());
}

#[test]
fn the_table_drift_is_the_series_drift() {
    // The certified table as a drift: within its bound of the series drift (both frozen below
    // R = 1.01) over random positions of one particle, the bound itself below 1e-9 of the scale.
    let model = BrownianModel::new(0.4, -0.5, 2.0, 1.0, 10.0).unwrap();
    let series = SolverDrift::series(&model).unwrap();
    let table = JanusDrift::table(
        &model,
        janus_brownian::velocity_table::TableOptions::default(),
    )
    .unwrap();
    assert_eq!(table.name(), "table");
    let mut rng = ChaCha8Rng::seed_from_u64(26);
    for _ in 0..200 {
        let r = 1.0 + 10f64.powf(rng.random_range(-3.0..2.0));
        let theta = rng.random_range(0.0..std::f64::consts::PI);
        let want = series.velocity(r, theta).unwrap();
        let got = table.velocity(r, theta).unwrap();
        let planar = Planar(&table).planar_velocity(r, theta).unwrap();
        assert_eq!(planar, [got.u_r, got.u_phi, got.omega_z]);
        let scale = want
            .u_r
            .abs()
            .max(want.u_phi.abs())
            .max(want.omega_z.abs())
            .max(0.01);
        for (g, w) in [
            (got.u_r, want.u_r),
            (got.u_phi, want.u_phi),
            (got.omega_z, want.omega_z),
        ] {
            assert!(
                (g - w).abs() <= 1e-9 * scale,
                "R = {r}, Theta = {theta}: {g} vs {w}"
            );
        }
    }
}

#[test]
fn the_janus_drift_is_its_parts() {
    // The series choice is the series drift to the last bit, frozen below 1.01 as it is, and the
    // planar view gives the same three numbers down to contact.
    let model = BrownianModel::new(-0.3, 1.5, -2.0, -1.0, 3.0).unwrap();
    let series = SolverDrift::series(&model).unwrap();
    let janus = JanusDrift::series(&model).unwrap();
    assert_eq!(janus.name(), "series");
    let mut rng = ChaCha8Rng::seed_from_u64(27);
    for _ in 0..40 {
        let r = rng.random_range(1.0..6.0);
        let theta = rng.random_range(0.0..std::f64::consts::PI);
        let want = series.velocity(r, theta).unwrap();
        assert_eq!(janus.velocity(r, theta).unwrap(), want);
        let planar = Planar(&janus).planar_velocity(r, theta).unwrap();
        assert_eq!(planar, [want.u_r, want.u_phi, want.omega_z]);
    }
    assert_eq!(
        janus.velocity(1.0, 2.0).unwrap(),
        series.velocity(1.01, 2.0).unwrap()
    );
}
