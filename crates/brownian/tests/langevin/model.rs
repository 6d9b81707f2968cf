use janus_brownian::{BrownianError, BrownianModel, Diffusion};

#[test]
fn the_model_checks_every_argument() {
    let ok = |chi, beta, alpha, u0, pe| BrownianModel::new(chi, beta, alpha, u0, pe);
    assert!(ok(0.0, 0.5, 1.0, -1.0, 10.0).is_ok());
    for (chi, beta, alpha, u0, pe, name) in [
        (1.0, 0.5, 1.0, 1.0, 10.0, "chi"),
        (0.0, f64::NAN, 1.0, 1.0, 10.0, "beta"),
        (0.0, 0.5, f64::INFINITY, 1.0, 10.0, "alpha"),
        (0.0, 0.5, 1.0, 0.0, 10.0, "u0"),
        (0.0, 0.5, 1.0, 1.0, 0.0, "pe"),
        (0.0, 0.5, 1.0, 1.0, -3.0, "pe"),
        (0.0, 0.5, 1.0, 1.0, f64::NAN, "pe"),
    ] {
        let err = ok(chi, beta, alpha, u0, pe).expect_err(name);
        assert!(err.to_string().contains(name), "{name}: {err}");
    }
    let model = ok(0.0, 0.5, 1.0, 1.0, 10.0).unwrap();
    for d_r in [-1.0, f64::NAN, f64::INFINITY] {
        match model.with_rotational_diffusion(d_r) {
            Err(BrownianError::InvalidParameter {
                name: "dr", value, ..
            }) => {
                assert!(value.is_nan() || value == d_r)
            }
            other => panic!("d_r = {d_r}: {other:?}"),
        }
    }
    assert!(Diffusion::new(-1e-300, 0.0).is_err());
}

#[test]
fn the_default_rotational_diffusion_is_stokes_einstein() {
    // D_t = |U0| a / Pe, D_r = 3 D_t / (4 a^2).
    let model = BrownianModel::new(0.2, 0.3, -1.5, -2.0, 8.0).unwrap();
    assert_eq!(model.diffusion().d_t(), 0.25);
    assert_eq!(model.diffusion().d_r(), 0.1875);
    let set = model.with_rotational_diffusion(0.0).unwrap();
    assert_eq!(set.diffusion().d_r(), 0.0);
    assert_eq!(set.diffusion().d_t(), 0.25);
}
