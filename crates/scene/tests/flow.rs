//! The free-space flow field (Laplace slip -> Stokes full route -> FlowField) against the exact squirmer
//! solution (Lamb; Blake 1971) of the series' slip of the same particle, on lines approaching the surface.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test helpers outside #[test] functions

use janus_bem::quadrature::gauss_legendre;
use janus_bem::stokes::{FlowField, FlowOptions, SlipData, StokesOptions, SurfacePoint};
use janus_particle::frame::Frame;
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{JanusBem, MeshSpec, Singularity};
use janus_scene::compute::{corrected_slip, nodal_slip, projected_slip};
use janus_series::concentration::{surface_field, Placement};
use janus_series::{JanusBalance, Truncation};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// `P_n(x)` and `sin(theta) P_n'(x)` for n = 0..=nmax (x = cos theta, st = sin theta > 0).
fn legendre(x: f64, st: f64, nmax: usize) -> (Vec<f64>, Vec<f64>) {
    let mut p = vec![0.0; nmax + 1];
    let mut s = vec![0.0; nmax + 1];
    p[0] = 1.0;
    if nmax >= 1 {
        p[1] = x;
    }
    for n in 1..nmax {
        p[n + 1] = ((2 * n + 1) as f64 * x * p[n] - n as f64 * p[n - 1]) / (n + 1) as f64;
    }
    for n in 1..=nmax {
        s[n] = n as f64 * (p[n - 1] - x * p[n]) / st;
    }
    (p, s)
}

/// Squirmer modes `B_n` (n <= nmax, `nq` Gauss points per cap; 1500 and 3000 points give the same
/// `B_n 1.02^-n` to 1e-9) of the series slip `u_theta(theta)` of the free particle (mesh frame: d = +z):
/// `B_n = (2n+1)/4 int_0^pi u_theta sin(theta)^2 P_n'(cos theta) d theta`, per cap with cubic grading
/// toward the rim (the slip is log-singular there).
fn modes(chi: f64, beta: f64, nmax: usize, nq: usize) -> Vec<f64> {
    let balance = JanusBalance::new(chi).unwrap();
    let placement = Placement {
        alpha: 0.0,
        r: 10.0,
        theta: 0.0,
    };
    let rim = (-chi).acos();
    let gl = gauss_legendre(nq);
    let mut b = vec![0.0; nmax + 1];
    for (lo, hi) in [(0.0, rim), (rim, PI)] {
        let len = hi - lo;
        for &(t, w) in &gl {
            // theta = rim -+ len (1 - t)^3 ... graded toward the rim end.
            let g = (1.0 - t).powi(3);
            let (theta, jac) = if lo == 0.0 {
                (rim - len * g, 3.0 * len * (1.0 - t).powi(2))
            } else {
                (rim + len * g, 3.0 * len * (1.0 - t).powi(2))
            };
            if (theta - rim).abs() < 1e-12 {
                continue; // weight ~ 1e-13: negligible
            }
            let f = surface_field(balance, placement, theta, 0.0, Truncation::default()).unwrap();
            let slip = f.slip(beta);
            // Global frame with Theta = 0: d = (1, 0, 0), e1 = (0, -1, 0); e_theta = -sin d + cos e1.
            let (st, ct) = theta.sin_cos();
            let ut = -st * slip[0] - ct * slip[1];
            let (_, s) = legendre(ct, st, nmax);
            for n in 1..=nmax {
                b[n] += w * jac * (2 * n + 1) as f64 / 4.0 * ut * st * s[n];
            }
        }
    }
    b
}

/// The exact lab-frame field at `x` (mesh frame, d = +z).
fn squirmer(b: &[f64], x: &Vector3<f64>) -> Vector3<f64> {
    let r = x.norm();
    let ct = x.z / r;
    let st = (1.0 - ct * ct).max(1e-300).sqrt();
    let phi = x.y.atan2(x.x);
    let nmax = b.len() - 1;
    let (p, s) = legendre(ct, st, nmax);
    let (mut ur, mut ut) = (
        2.0 / 3.0 * b[1] * p[1] / r.powi(3),
        b[1] / 3.0 * st / r.powi(3),
    );
    for n in 2..=nmax {
        let nf = n as f64;
        let (a, c) = (r.powi(-(n as i32) - 2), r.powi(-(n as i32)));
        let vn = 2.0 * s[n] / (nf * (nf + 1.0));
        ur += b[n] * p[n] * (a - c);
        ut += b[n] * vn * (0.5 * nf * a - 0.5 * (nf - 2.0) * c);
    }
    x / r * ur + Vector3::new(ct * phi.cos(), ct * phi.sin(), -st) * ut
}

/// `FLOW_LAP` / `FLOW_STK` override the Laplace / Stokes mesh levels (default 2 / 2) for the study in
/// docs/fields.md; the tolerances hold at the defaults. `B_n` grows like `n^(1/2)` (the slip jumps and is
/// log-singular at the rim), so 500 modes give the exact field to about 1e-3 at r = 1.02 and far better
/// beyond.
#[test]
fn free_space_flow_matches_the_exact_squirmer_field() {
    let (chi, beta) = (0.0, -2.0);
    let b = modes(chi, beta, 500, 1500);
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
            let want = squirmer(&b, &x);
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
