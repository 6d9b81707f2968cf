//! The free-space flow field (Laplace slip -> Stokes full route -> FlowField) against the exact squirmer
//! solution (Lamb; Blake 1971) of the series' slip of the same particle, on lines approaching the surface.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test helpers outside #[test] functions

use janus_bem::stokes::{FlowField, FlowOptions, SlipData, StokesOptions, SurfacePoint};
use janus_particle::frame::Frame;
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{JanusBem, MeshSpec, Singularity};
use janus_scene::compute::{corrected_slip, nodal_slip, projected_slip};
use janus_scene::squirmer::Squirmer;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// `FLOW_LAP` / `FLOW_STK` override the Laplace / Stokes mesh levels (default 2 / 2) for the study in
/// docs/fields.md; the tolerances hold at the defaults. `B_n` grows like `n^(1/2)` (the slip jumps and is
/// log-singular at the rim), so 500 modes give the exact field to about 1e-3 at r = 1.02 and far better
/// beyond.
#[test]
fn free_space_flow_matches_the_exact_squirmer_field() {
    let (chi, beta) = (0.0, -2.0);
    let sq = Squirmer::from_series(chi, beta, 1.0, 500, 1500).unwrap();
    let b = &sq.modes;
    // U = 2 B1 / 3 along d against the series. free-space velocity (1 + beta) / 2 = -1/2 here.
    assert!((2.0 / 3.0 * b[1] + 0.5).abs() < 1e-6, "B1 = {}", b[1]);
    let lap: u32 = std::env::var("FLOW_LAP")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2);
    let stk: u32 = std::env::var("FLOW_STK")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2);
    let bem = JanusBem::new(chi, &MeshSpec::new(lap)).unwrap();
    let sol = bem
        .solve(Singularity {
            alpha: 0.0,
            r: 10.0,
            theta: 0.0,
        })
        .unwrap();
    let route = StokesRoute::with_mesh(
        &bem,
        StokesMesh::Janus {
            level: stk,
            exact_sphere: true,
        },
        &StokesOptions::default().fast_quadrature(),
    )
    .unwrap();
    let frame = Frame::new(0.0);
    let p = route.problem();
    // The scene pipeline: projected slip, rigid-mode correction to the by-parts velocity, full route.
    let proj = projected_slip(p, &sol, &frame, beta, 1.0).unwrap();
    let first = p.solve_full(&SlipData::Nodal(&proj)).unwrap();
    let target = route.rigid_velocity(&sol, beta).unwrap();
    let corr = corrected_slip(p, &proj, &first.velocity, &target);
    let full = p.solve_full(&SlipData::Nodal(&corr)).unwrap();
    assert!(
        (full.velocity.u.z + 0.5).abs() < 2e-4,
        "{:?}",
        full.velocity.u
    );
    let field = FlowField::new(p, &full, &FlowOptions::default());
    // The plain nodal interpolant of the recovered slip, for comparison (printed only).
    let slip = |q: &SurfacePoint| nodal_slip(&sol, &frame, chi, beta, 1.0, q);
    let plain = p.solve_full(&SlipData::Function(&slip)).unwrap();
    let field_plain = FlowField::new(p, &plain, &FlowOptions::default());
    println!(
        "U: plain nodal {:.5}, projected {:.5}, corrected {:.5} (exact -0.5)",
        plain.velocity.u.z, first.velocity.u.z, full.velocity.u.z
    );
    let rs = [1.02, 1.05, 1.1, 1.2, 2.0, 5.0];
    for (name, theta, tol) in [
        ("front pole", 0.05, 0.04),
        ("theta = pi/4", 0.25 * PI, 0.07),
        ("rim", 0.5 * PI + 0.03, 0.5),
        ("theta = 3 pi/4", 0.75 * PI, 0.15),
        ("back pole", PI - 0.05, 0.05),
    ] {
        let mut errs = Vec::new();
        let mut errs_plain = Vec::new();
        for &r in &rs {
            let x = Vector3::new(theta.sin() * 0.8, theta.sin() * 0.6, theta.cos()) * r;
            let want = sq.velocity(&x);
            errs.push((field.velocity(&x).unwrap() - want).norm() / want.norm());
            errs_plain.push((field_plain.velocity(&x).unwrap() - want).norm() / want.norm());
        }
        let show = |e: &[f64]| e.iter().map(|v| format!("{v:.2e}")).collect::<Vec<_>>();
        println!(
            "{name}: {:?}   (plain nodal slip: {:?})",
            show(&errs),
            show(&errs_plain)
        );
        for (r, e) in rs.iter().zip(&errs) {
            assert!(*e < tol, "{name} r = {r}: {e:e}");
        }
    }
}
