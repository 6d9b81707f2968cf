//! The Janus particle next to a point singularity: the Laplace BEM concentration, the Stokes BEM
//! resistance route (integration by parts, no derivative of C) against the series.

use janus_bem::stokes::StokesOptions;
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{JanusBem, MeshSpec, ParticleError, Singularity};
use janus_series::{JanusParticle, SeriesOptions};
use std::f64::consts::PI;

fn max_rel(a: [f64; 3], b: [f64; 3]) -> f64 {
    let s = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / s
}

#[test]
fn janus_velocities_through_the_stokes_solver_match_the_series() {
    let chi = 0.0;
    let bem = JanusBem::new(chi, &MeshSpec::new(2)).unwrap();
    let opts = StokesOptions::default().fast_quadrature();
    let same = StokesRoute::new(&bem, &opts).unwrap();
    let coarse = StokesRoute::with_mesh(
        &bem,
        StokesMesh::Janus {
            level: 1,
            exact_sphere: true,
        },
        &opts,
    )
    .unwrap();
    for (beta, alpha, theta) in [
        (-2.0, 10.0, 0.3 * PI),
        (0.0, 1.0, PI),
        (5.0, -10.0, 0.5 * PI),
    ] {
        let r = 2.0;
        let s = JanusParticle::new(chi, beta, 1.0)
            .unwrap()
            .velocity(alpha, r, theta, &SeriesOptions::default())
            .unwrap();
        let want = s.velocity.components();
        let sol = bem.solve(Singularity { alpha, r, theta }).unwrap();
        for (name, route, tol) in [("same", &same, 1e-3), ("coarse exact", &coarse, 1e-3)] {
            let v = route
                .velocity(&sol, &janus_core::JanusParams::new(chi, beta, 1.0).unwrap())
                .unwrap();
            let e = max_rel([v.u_r, v.u_phi, v.omega_z], want);
            assert!(e < tol, "{name} beta {beta} alpha {alpha}: {e:e}");
        }
        // u0 scales every velocity.
        let v1 = same
            .velocity(&sol, &janus_core::JanusParams::new(chi, beta, 1.0).unwrap())
            .unwrap();
        let v2 = same
            .velocity(
                &sol,
                &janus_core::JanusParams::new(chi, beta, -2.0).unwrap(),
            )
            .unwrap();
        assert!((v2.u_r + 2.0 * v1.u_r).abs() < 1e-12 * v1.u_r.abs().max(1.0));
        // The Stokes route and Eq. 3 see the same concentration: they agree closely.
        let e3 = sol
            .velocity(&janus_core::JanusParams::new(chi, beta, 1.0).unwrap())
            .unwrap();
        let d = max_rel(
            [v1.u_r, v1.u_phi, v1.omega_z],
            [e3.u_r, e3.u_phi, e3.omega_z],
        );
        assert!(d < 2e-4, "Stokes route vs Eq. 3: {d:e}");
    }
    let sol = bem
        .solve(Singularity {
            alpha: 1.0,
            r: 2.0,
            theta: 0.0,
        })
        .unwrap();
    assert!(matches!(
        janus_core::JanusParams::new(chi, f64::NAN, 1.0)
            .map_err(ParticleError::from)
            .and_then(|p| same.velocity(&sol, &p)),
        Err(ParticleError::Params(janus_core::ParamError::NonFinite {
            name: "beta",
            ..
        }))
    ));
    assert!(matches!(
        janus_core::JanusParams::new(chi, 0.0, f64::INFINITY)
            .map_err(ParticleError::from)
            .and_then(|p| same.velocity(&sol, &p)),
        Err(ParticleError::Params(janus_core::ParamError::NonFinite {
            name: "u0",
            ..
        }))
    ));
    assert!(coarse
        .velocity_sampled(&sol, &janus_core::JanusParams::new(chi, 0.0, 1.0).unwrap())
        .is_err());
}

/// Other balances of the case matrix (chi = 0.3, -0.5): the rim is off the equator, the caps unequal.
#[test]
fn janus_velocities_for_unequal_caps() {
    for chi in [0.3, -0.5] {
        let bem = JanusBem::new(chi, &MeshSpec::new(2)).unwrap();
        let route = StokesRoute::new(&bem, &StokesOptions::default().fast_quadrature()).unwrap();
        for (beta, alpha, r, theta) in [(-2.0, 10.0, 2.0, 0.3 * PI), (5.0, -10.0, 4.0, PI)] {
            let s = JanusParticle::new(chi, beta, 1.0)
                .unwrap()
                .velocity(alpha, r, theta, &SeriesOptions::default())
                .unwrap();
            let sol = bem.solve(Singularity { alpha, r, theta }).unwrap();
            let v = route
                .velocity(&sol, &janus_core::JanusParams::new(chi, beta, 1.0).unwrap())
                .unwrap();
            let want = s.velocity.components();
            let e = max_rel([v.u_r, v.u_phi, v.omega_z], want);
            assert!(e < 5e-3, "chi {chi} beta {beta} alpha {alpha} R {r}: {e:e}");
            // Against Eq. 3 on the same concentration: the error the Stokes side adds.
            let q = sol
                .velocity(&janus_core::JanusParams::new(chi, beta, 1.0).unwrap())
                .unwrap();
            let d = (v.u_r - q.u_r)
                .abs()
                .max((v.u_phi - q.u_phi).abs())
                .max((v.omega_z - q.omega_z).abs())
                / want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(
                d < 1e-3,
                "chi {chi} beta {beta}: Stokes route vs Eq. 3 {d:e}"
            );
        }
    }
}
