//! Bad input gives a typed error naming the value, never a panic or a NaN.

use janus_core::ParamError;
use janus_series::concentration::{concentration, FieldPoint, Placement};
use janus_series::{JanusBalance, JanusParticle, SeriesError, SeriesOptions, Truncation};

#[test]
fn janus_balance_outside_the_open_interval_is_rejected() {
    for chi in [-1.0, 1.0, 1.5, -7.0] {
        assert_eq!(
            JanusParticle::new(chi, 0.0, 1.0).unwrap_err(),
            SeriesError::Param(ParamError::JanusBalanceOutOfRange { value: chi })
        );
    }
    assert!(matches!(
        JanusBalance::new(f64::NAN),
        Err(SeriesError::Param(ParamError::NonFinite {
            name: "chi",
            ..
        }))
    ));
}

#[test]
fn non_finite_parameters_are_named() {
    let inf = f64::INFINITY;
    assert!(matches!(
        JanusParticle::new(0.0, inf, 1.0),
        Err(SeriesError::Param(ParamError::NonFinite {
            name: "beta",
            ..
        }))
    ));
    assert!(matches!(
        JanusParticle::new(0.0, 1.0, f64::NAN),
        Err(SeriesError::Param(ParamError::NonFinite { name: "u0", .. }))
    ));
    let p = JanusParticle::new(0.0, 2.0, 1.0).unwrap();
    let o = SeriesOptions::default();
    assert!(matches!(
        p.velocity(inf, 2.0, 0.1, &o),
        Err(SeriesError::Param(ParamError::NonFinite {
            name: "alpha",
            ..
        }))
    ));
    assert!(matches!(
        p.velocity(1.0, f64::NAN, 0.1, &o),
        Err(SeriesError::Param(ParamError::NonFinite { name: "r", .. }))
    ));
    assert!(matches!(
        p.velocity(1.0, 2.0, -inf, &o),
        Err(SeriesError::Param(ParamError::NonFinite {
            name: "theta",
            ..
        }))
    ));
}

#[test]
fn singularity_inside_or_on_the_particle_is_rejected() {
    let p = JanusParticle::new(0.0, 2.0, 1.0).unwrap();
    for r in [1.0, 0.5, 0.0, -3.0] {
        assert_eq!(
            p.velocity(1.0, r, 0.1, &SeriesOptions::default())
                .unwrap_err(),
            SeriesError::SingularityNotOutside { value: r }
        );
    }
}

#[test]
fn bad_truncation_settings_are_rejected() {
    let p = JanusParticle::new(0.0, 2.0, 1.0).unwrap();
    for t in [
        Truncation::Tolerance(0.0),
        Truncation::Tolerance(1.0),
        Truncation::Tolerance(f64::NAN),
        Truncation::Terms(0),
    ] {
        let o = SeriesOptions {
            truncation: t,
            ..Default::default()
        };
        assert!(p.velocity(1.0, 2.0, 0.1, &o).is_err(), "{t:?}");
    }
}

#[test]
fn field_points_inside_the_particle_or_at_the_singularity_are_rejected() {
    let b = JanusBalance::new(0.0).unwrap();
    let pl = Placement {
        alpha: 1.0,
        r: 3.0,
        theta: 0.0,
    };
    let inside = FieldPoint {
        r_p: 0.9,
        theta_s: 0.0,
        phi_s: 0.0,
    };
    assert_eq!(
        concentration(b, pl, inside, Truncation::default()).unwrap_err(),
        SeriesError::PointInsideParticle { value: 0.9 }
    );
    // The singularity is at -R R-hat from the centre: with Theta = 0 that is theta_s = pi.
    let at = FieldPoint {
        r_p: 3.0,
        theta_s: std::f64::consts::PI,
        phi_s: 0.0,
    };
    assert!(matches!(
        concentration(b, pl, at, Truncation::default()),
        Err(SeriesError::PointAtSingularity { .. })
    ));
}
