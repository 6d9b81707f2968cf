//! Convergence and timing report of the Laplace BEM against the analytic series: the tables of
//! `docs/bem-laplace.md`.
//!
//! `cargo run --release -p janus-particle --example laplace_convergence`
//!
//! Orders are observed orders in the mesh size, `h ~ DOF^(-1/2)`: `2 ln(e1/e2) / ln(N2/N1)` between
//! consecutive rows. Times are wall-clock seconds of mesh + assembly + factorization + solve (+ the
//! gradient recovery, or for velocities the cap and rim integrals), on whatever machine runs it.

use janus_bem::Order;
use janus_particle::{velocity_error, JanusBem, MeshSpec, Singularity};
use std::f64::consts::PI;
use std::time::Instant;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

fn order(prev: Option<(usize, f64)>, n: usize, e: f64) -> String {
    match prev {
        Some((n0, e0)) if n0 != n => {
            format!("{:.2}", 2.0 * (e0 / e).ln() / (n as f64 / n0 as f64).ln())
        }
        _ => "-".into(),
    }
}

fn surface_table(
    title: &str,
    chi: f64,
    sing: Singularity,
    flux: bool,
    specs: &[(String, MeshSpec)],
) -> Res<()> {
    println!("\n### {title}\n");
    println!("| mesh | DOF | C interp. | order | C recovered | order | grad_s C interp. | order | grad_s C recovered | order | assembly s | factor s | total s |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut prev: Option<(usize, [f64; 4])> = None;
    for (name, spec) in specs {
        let t0 = Instant::now();
        let bem = JanusBem::new(chi, spec)?;
        let sol = if flux {
            bem.solve(sing)?
        } else {
            bem.solve_impermeable(sing)?
        };
        let e = sol.surface_errors(flux)?;
        // The recovery happens inside surface_errors (once); it is counted in the time, the
        // reference evaluation is too (a small part).
        let total = t0.elapsed().as_secs_f64();
        let t = bem.operator().timings();
        let n = bem.dofs();
        let es = [
            e.c_interpolant,
            e.c_recovered,
            e.grad_interpolant,
            e.grad_recovered,
        ];
        let o: Vec<String> = (0..4)
            .map(|k| order(prev.map(|(n0, p)| (n0, p[k])), n, es[k]))
            .collect();
        println!(
            "| {name} | {n} | {:.2e} | {} | {:.2e} | {} | {:.2e} | {} | {:.2e} | {} | {:.2} | {:.2} | {total:.2} |",
            es[0], o[0], es[1], o[1], es[2], o[2], es[3], o[3], t.assembly_s, t.factor_s
        );
        prev = Some((n, es));
    }
    Ok(())
}

fn velocity_table(
    chi: f64,
    beta: f64,
    r: f64,
    theta: f64,
    specs: &[(String, MeshSpec)],
) -> Res<()> {
    let sing = Singularity {
        alpha: 1.0,
        r,
        theta,
    };
    println!(
        "\n### Velocities, chi = {chi}, beta = {beta}, alpha = 1, R/a = {r}, Theta = {theta:.4}\n"
    );
    println!("| mesh | DOF | u_r | u_phi | omega_z | max rel err | order | total s |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut prev = None;
    let mut series = None;
    for (name, spec) in specs {
        let t0 = Instant::now();
        let bem = JanusBem::new(chi, spec)?;
        let b = bem.solve(sing)?.velocity(beta, 1.0)?;
        let total = t0.elapsed().as_secs_f64();
        let (v, err) = velocity_error(chi, beta, 1.0, r, theta, &b)?;
        series = Some(v);
        let n = bem.dofs();
        println!(
            "| {name} | {n} | {:.10} | {:.10} | {:.10} | {err:.2e} | {} | {total:.2} |",
            b.u_r,
            b.u_phi,
            b.omega_z,
            order(prev, n, err)
        );
        prev = Some((n, err));
    }
    if let Some(v) = series {
        println!(
            "| series | - | {:.10} | {:.10} | {:.10} | - | - | - |",
            v.velocity.u_r, v.velocity.u_phi, v.velocity.omega_z
        );
    }
    Ok(())
}

fn uniform(levels: &[u32], f: impl Fn(MeshSpec) -> MeshSpec) -> Vec<(String, MeshSpec)> {
    levels
        .iter()
        .map(|&l| (format!("level {l}"), f(MeshSpec::new(l))))
        .collect()
}

fn interp(mut s: MeshSpec) -> MeshSpec {
    s.exact_sphere = false;
    s
}

fn main() -> Res<()> {
    let theta = 0.3 * PI;
    let point = Singularity {
        alpha: 1.0,
        r: 2.0,
        theta,
    };
    let mut p2 = uniform(&[1, 2, 3], |s| s);
    for r0 in [0.5, 0.6] {
        p2.push((
            format!("level 3 + 1 refinement r0 = {r0}"),
            MeshSpec::new(3).refined_toward(2.0, theta, r0, 1),
        ));
    }
    surface_table(
        "Point source alpha = 1 at R/a = 2 (Theta = 0.3 pi) outside an impermeable sphere: curved P2, exact sphere geometry",
        0.0,
        point,
        false,
        &p2,
    )?;
    surface_table(
        "The same, P2 on the quadratic interpolant of the sphere",
        0.0,
        point,
        false,
        &uniform(&[1, 2, 3], interp),
    )?;
    surface_table(
        "The same, flat P1 (the peer's discretization)",
        0.0,
        point,
        false,
        &uniform(&[2, 3, 4], |s| s.with_order(Order::Linear)),
    )?;
    surface_table(
        "Hemispherical Janus particle (chi = 0), no singularity: the rim is a flux discontinuity",
        0.0,
        Singularity {
            alpha: 0.0,
            r: 2.0,
            theta,
        },
        true,
        &uniform(&[1, 2, 3], |s| s),
    )?;
    // Velocities on the quadratic-interpolant geometry (what `janus bem velocity` uses), and for
    // comparison on the exact sphere geometry.
    let mut r2 = uniform(&[1, 2, 3], interp);
    r2.push(("level 3, exact sphere geometry".into(), MeshSpec::new(3)));
    velocity_table(0.0, 0.0, 2.0, theta, &r2)?;
    let near = |level: u32, r0: f64, k: u32| {
        (
            format!("level {level} + {k} refinements r0 = {r0}"),
            interp(MeshSpec::new(level).refined_toward(1.05, theta, r0, k)),
        )
    };
    velocity_table(
        0.0,
        0.0,
        1.05,
        theta,
        &[
            ("level 3 (uniform)".into(), interp(MeshSpec::new(3))),
            near(2, 0.3, 3),
            near(2, 0.2, 4),
            near(2, 0.2, 5),
            near(3, 0.2, 3),
            near(3, 0.2, 4),
        ],
    )?;
    Ok(())
}
