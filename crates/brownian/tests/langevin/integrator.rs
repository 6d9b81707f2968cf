use janus_brownian::{
    BrownianError, Diffusion, Domain, Drift, EnsembleOptions, EnsembleRun, EnsembleStats,
    Integrator, ParticleState, Scheme, SelfPropulsion, Start, StepOutcome, WalkerSet, ZeroDrift,
};
use janus_core::PlanarVelocity;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn stats<D: Drift>(integ: &Integrator<D>, options: &EnsembleOptions) -> EnsembleStats {
    let run = EnsembleRun::run(integ, options, &WalkerSet::All).unwrap();
    EnsembleStats::new(&run).unwrap()
}

#[test]
fn rotation_alone_decorrelates_as_exp_minus_2_dr_t() {
    // <d(t) . d(0)> = exp(-2 D_r t) for rotational diffusion on the sphere. At D_r dt = 0.1 the
    // corrected step's error is O((D_r dt)^3) per step (0.09% low at t = 1); the plain geodesic
    // walk is 0.7% low per step (a (2/3)(D_r dt)^2 error), 4.3% at t = 0.6: 5 standard errors.
    for (dt, steps, every, walkers) in [(0.01, 200, 20, 20_000), (0.1, 20, 2, 40_000)] {
        let integ = Integrator::new(
            ZeroDrift,
            Diffusion::new(0.0, 1.0).unwrap(),
            dt,
            Scheme::Heun,
            Domain::free(),
        )
        .unwrap();
        let start = Start::Point {
            r0: 5.0,
            theta0: 0.3,
        };
        let options = EnsembleOptions::new(walkers, 7, steps, every, start).unwrap();
        let s = stats(&integ, &options);
        assert_eq!(s.axis_correlation.len(), (steps / every) as usize);
        for sample in &s.axis_correlation {
            let exact = (-2.0 * sample.t).exp();
            let v = sample.value;
            assert!(
                (v.mean - exact).abs() < 4.0 * v.stderr,
                "dt = {dt}, t = {}: {} +- {} against {exact}",
                sample.t,
                v.mean,
                v.stderr
            );
        }
        // Without translational noise or drift the position never moves.
        assert!(s.msd.iter().all(|m| m.value.mean == 0.0));
    }
}

#[test]
fn the_free_active_particle_has_the_exact_msd() {
    // <|x(t) - x(0)|^2> = 6 D_t t + (2 U0^2 / (2 D_r)) [t - (1 - exp(-2 D_r t)) / (2 D_r)]:
    // the axis correlation exp(-2 D_r |s - s'|) integrated twice, plus the free diffusion.
    let (u0, d_t, d_r) = (1.0, 0.1, 0.5);
    let exact = |t: f64| {
        let k = 2.0 * d_r;
        6.0 * d_t * t + 2.0 * u0 * u0 / k * (t - (1.0 - (-k * t).exp()) / k)
    };
    for (scheme, dt) in [
        (Scheme::Heun, 0.01),
        (Scheme::Euler, 0.01),
        (Scheme::Heun, 0.05),
    ] {
        let integ = Integrator::new(
            SelfPropulsion::new(u0).unwrap(),
            Diffusion::new(d_t, d_r).unwrap(),
            dt,
            scheme,
            Domain::free(),
        )
        .unwrap();
        let steps = (4.0 / dt).round() as u64;
        let start = Start::Point {
            r0: 2.0,
            theta0: 1.0,
        };
        let options = EnsembleOptions::new(8000, 11, steps, steps / 10, start).unwrap();
        let s = stats(&integ, &options);
        assert_eq!(s.msd.len(), 10);
        for m in &s.msd {
            let want = exact(m.t);
            assert!(
                (m.value.mean - want).abs() < 4.0 * m.value.stderr,
                "{scheme:?} dt = {dt}, t = {}: {} +- {} against {want}",
                m.t,
                m.value.mean,
                m.value.stderr
            );
        }
    }
}

/// A constant inward velocity `U_R = -1`.
struct Inward;

impl Drift for Inward {
    fn velocity(&self, _r: f64, _theta: f64) -> Result<PlanarVelocity, BrownianError> {
        Ok(PlanarVelocity::new(-1.0, 0.0, 0.0))
    }
}

#[test]
fn a_step_preserves_the_norm_and_reflects_at_contact() {
    // Deterministic: from R = 1.2 an Euler step of -0.5 lands at R = 0.7, mirrored to 1.3.
    let integ = Integrator::new(
        Inward,
        Diffusion::none(),
        0.5,
        Scheme::Euler,
        Domain::source(None).unwrap(),
    )
    .unwrap();
    let mut state = ParticleState::from_polar(1.2, 0.4).unwrap();
    let d = state.d;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    assert_eq!(
        integ.step(&mut state, &mut rng).unwrap(),
        StepOutcome::Inside
    );
    assert!((state.x[0] - 1.3).abs() < 1e-15 && state.x[1] == 0.0 && state.x[2] == 0.0);
    assert!((state.theta() - 0.4).abs() < 1e-15);
    assert_eq!(state.d, d);
    // Noisy: R >= 1 after every step and |d| = 1 to rounding, with drift into the wall.
    let integ = Integrator::new(
        Inward,
        Diffusion::new(0.5, 2.0).unwrap(),
        0.01,
        Scheme::Heun,
        Domain::source(None).unwrap(),
    )
    .unwrap();
    let mut state = ParticleState::from_polar(1.05, 2.0).unwrap();
    let mut touched = 0;
    for _ in 0..20_000 {
        integ.step(&mut state, &mut rng).unwrap();
        assert!(state.r() >= 1.0, "R = {}", state.r());
        let n = state.d.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((n - 1.0).abs() < 4.0 * f64::EPSILON, "|d| = {n}");
        touched += usize::from(state.r() < 1.05);
    }
    assert!(touched > 100, "the walker stays at the wall: {touched}");
}

#[test]
fn the_integrator_checks_its_arguments() {
    let diff = Diffusion::new(1.0, 1.0).unwrap();
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY, 0.3] {
        match Integrator::new(ZeroDrift, diff, dt, Scheme::Heun, Domain::free()) {
            Err(BrownianError::InvalidParameter { name: "dt", .. }) => {}
            other => panic!("dt = {dt}: {other:?}"),
        }
    }
    for r_out in [1.0, 0.5, f64::NAN, f64::INFINITY] {
        assert!(Domain::source(Some(r_out)).is_err(), "r_out = {r_out}");
    }
    assert!(ParticleState::from_polar(0.0, 0.0).is_err());
    assert!(ParticleState::from_polar(2.0, f64::NAN).is_err());
}
