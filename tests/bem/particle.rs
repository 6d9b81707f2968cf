//! The Janus particle's Laplace BEM next to a point source against the closed-form Neumann image
//! (`janus_exact::point_source`); bad scene parameters are typed errors.

use janus_exact::point_source::neumann_image_at;
use janus_particle::{JanusBem, MeshSpec, ParticleError, Singularity};
use std::f64::consts::PI;

#[test]
fn point_source_matches_the_closed_form_neumann_image() {
    // No truncation in the reference: the Kelvin image plus its line sink.
    let theta = 0.3 * PI;
    let bem = JanusBem::new(0.0, &MeshSpec::new(2)).unwrap();
    for (r, tol_c, tol_g) in [(2.0, 5e-4, 1e-2), (4.0, 5e-5, 1e-3), (1.2, 8e-2, 0.4)] {
        let sol = bem
            .solve_impermeable(Singularity {
                alpha: 1.0,
                r,
                theta,
            })
            .unwrap();
        let e = sol.surface_errors(false).unwrap();
        assert!(
            e.c_recovered < tol_c && e.c_interpolant < 2.0 * tol_c,
            "R = {r}: {e:?}"
        );
        assert!(e.grad_recovered < tol_g, "R = {r}: {e:?}");
        // Exterior points along the line to the singularity and off it.
        let pts = [(1.05, 0.4, 0.3), (1.5, 2.0, -1.0), (3.0, 1.0, 2.0)];
        let got = sol.exterior_concentration(&pts).unwrap();
        for (&(rp, ts, ps), c) in pts.iter().zip(got) {
            let n = janus_core::frame::OrientationFrame::new(theta)
                .normal_and_e_theta(ts, ps)
                .0;
            let want = neumann_image_at(r, rp, n[0]);
            assert!(
                (c - want).abs() < 20.0 * tol_c * want.abs().max(0.1),
                "R = {r}, r_p = {rp}: {c} vs {want}"
            );
        }
    }
}

#[test]
fn point_source_converges_at_order_three_in_c_and_recovered_gradient_beats_the_interpolant() {
    let sing = Singularity {
        alpha: 1.0,
        r: 2.0,
        theta: 0.9,
    };
    let e: Vec<_> = [1u32, 2]
        .iter()
        .map(|&l| {
            let bem = JanusBem::new(0.0, &MeshSpec::new(l)).unwrap();
            let e = bem
                .solve_impermeable(sing)
                .unwrap()
                .surface_errors(false)
                .unwrap();
            (bem.dofs() as f64, e)
        })
        .collect();
    let order = |a: f64, b: f64| 2.0 * (a / b).ln() / (e[1].0 / e[0].0).ln();
    assert!(
        order(e[0].1.c_interpolant, e[1].1.c_interpolant) > 2.7,
        "{e:?}"
    );
    assert!(
        order(e[0].1.grad_interpolant, e[1].1.grad_interpolant) > 1.6,
        "{e:?}"
    );
    assert!(
        e[1].1.grad_recovered < 0.5 * e[1].1.grad_interpolant,
        "{e:?}"
    );
}

#[test]
fn bad_scene_parameters_are_typed_errors() {
    assert!(matches!(
        JanusBem::new(1.0, &MeshSpec::new(1)),
        Err(ParticleError::InvalidParameter { name: "chi", .. })
    ));
    assert!(matches!(
        JanusBem::new(f64::NAN, &MeshSpec::new(1)),
        Err(ParticleError::InvalidParameter { name: "chi", .. })
    ));
    let bem = JanusBem::new(0.3, &MeshSpec::new(1)).unwrap();
    let ok = Singularity {
        alpha: 1.0,
        r: 2.0,
        theta: 0.0,
    };
    for (sing, what) in [
        (Singularity { r: 1.0, ..ok }, "on"),
        (Singularity { r: 0.5, ..ok }, "inside"),
    ] {
        assert!(
            matches!(
                bem.solve(sing),
                Err(ParticleError::SingularityInside { .. })
            ),
            "{what}"
        );
    }
    for sing in [
        Singularity {
            alpha: f64::NAN,
            ..ok
        },
        Singularity { r: f64::NAN, ..ok },
        Singularity {
            theta: f64::INFINITY,
            ..ok
        },
    ] {
        assert!(matches!(
            bem.solve(sing),
            Err(ParticleError::InvalidParameter { .. })
        ));
    }
    let sol = bem.solve(ok).unwrap();
    assert!(matches!(
        janus_core::JanusParams::new(0.3, f64::NAN, 1.0)
            .map_err(ParticleError::from)
            .and_then(|p| sol.velocity(&p)),
        Err(ParticleError::Params(janus_core::ParamError::NonFinite {
            name: "beta",
            ..
        }))
    ));
    assert!(sol.exterior_concentration(&[(0.5, 0.0, 0.0)]).is_err());
}
