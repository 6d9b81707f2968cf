//! The issue-5 target, rerunnable: U and Omega of a chi = 0 Janus particle at R/a = 2 from the Laplace
//! BEM slip -> Stokes BEM resistance route, against the series, with the set-up and per-configuration
//! times (docs/bem-stokes.md, "Janus target").
//!
//! `cargo run --release -p janus-particle --example janus_stokes_target [-- LAPLACE_LEVEL GRADING STOKES_LEVEL GEOMETRY]`
//! (default 3, 2, 2, exact: Laplace ring level 3 graded 2x toward the rim, Stokes Janus level 2, both
//! on the exact sphere; GEOMETRY `interp` puts the Laplace mesh on the P2 interpolant instead).
//!
//! Error of one configuration: max over (u_r, u_phi, omega_z) of |bem - series| / max |series|; the
//! series at its default tolerance (1e-12). Cases: Theta over [0, pi] (the singularity facing the
//! absorbing pole, the rim, the emitting pole), alpha = 1, 10, -10 and 0 (no singularity), beta = 0,
//! -2, 5, 1.

use janus_bem::stokes::StokesOptions;
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{velocity_error, JanusBem, MeshSpec, Singularity};
use std::f64::consts::PI;
use std::time::Instant;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

fn arg<T: std::str::FromStr>(i: usize, default: T) -> Res<T> {
    match std::env::args().nth(i) {
        Some(s) => s
            .parse()
            .map_err(|_| format!("argument {i}: cannot parse {s:?}").into()),
        None => Ok(default),
    }
}

fn main() -> Res<()> {
    let laplace_level: u32 = arg(1, 3)?;
    let grading: f64 = arg(2, 2.0)?;
    let stokes_level: u32 = arg(3, 2)?;
    let geometry: String = arg(4, "exact".to_string())?;
    let (chi, r) = (0.0, 2.0);
    let t0 = Instant::now();
    let mut spec = MeshSpec::new(laplace_level);
    spec.grading = grading;
    spec.exact_sphere = match geometry.as_str() {
        "exact" => true,
        "interp" => false,
        other => return Err(format!("GEOMETRY must be exact or interp, got {other:?}").into()),
    };
    let bem = JanusBem::new(chi, &spec)?;
    let t_laplace = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let route = StokesRoute::with_mesh(
        &bem,
        StokesMesh::Janus {
            level: stokes_level,
            exact_sphere: true,
        },
        &StokesOptions::default().fast_quadrature(),
    )?;
    let t_stokes = t1.elapsed().as_secs_f64();
    println!(
        "Laplace: ring level {laplace_level}, rim grading {grading}, {geometry} geometry, {} DOF, set-up {t_laplace:.2} s; \
         Stokes: Janus level {stokes_level} exact sphere, {} DOF, set-up {t_stokes:.2} s\n",
        bem.dofs(),
        3 * route.problem().space().n_dofs()
    );
    println!("| beta | alpha | Theta/pi | u_r | u_phi | omega_z | err Stokes route | err Eq. 3 (same C) | per config s |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut worst: f64 = 0.0;
    let mut worst_eq3: f64 = 0.0;
    let mut per_config: Vec<f64> = Vec::new();
    for beta in [0.0, -2.0, 5.0, 1.0] {
        for alpha in [1.0, 10.0, -10.0, 0.0] {
            for theta in [0.0, 0.3 * PI, 0.5 * PI, 0.75 * PI, PI] {
                if alpha == 0.0 && theta != 0.0 {
                    continue;
                }
                let t2 = Instant::now();
                let sol = bem.solve(Singularity { alpha, r, theta })?;
                let v = route.velocity(&sol, beta, 1.0)?;
                let tc = t2.elapsed().as_secs_f64();
                per_config.push(tc);
                let e3 = sol.velocity(beta, 1.0)?;
                let (series, e) = velocity_error(chi, beta, alpha, r, theta, &v)?;
                let (_, e_eq3) = velocity_error(chi, beta, alpha, r, theta, &e3)?;
                worst = worst.max(e);
                worst_eq3 = worst_eq3.max(e_eq3);
                println!(
                    "| {beta} | {alpha} | {:.2} | {:.6} | {:.6} | {:.6} | {e:.2e} | {e_eq3:.2e} | {tc:.3} |",
                    theta / PI,
                    series.velocity.u_r,
                    series.velocity.u_phi,
                    series.velocity.omega_z
                );
            }
        }
    }
    per_config.sort_by(f64::total_cmp);
    println!(
        "\n{} configurations: worst error {worst:.2e} (Stokes route), {worst_eq3:.2e} (Eq. 3 on the same C); \
         set-up {:.2} s (Laplace {t_laplace:.2} + Stokes {t_stokes:.2}); per further configuration median {:.3} s, max {:.3} s",
        per_config.len(),
        t_laplace + t_stokes,
        per_config[per_config.len() / 2],
        per_config[per_config.len() - 1]
    );
    Ok(())
}
