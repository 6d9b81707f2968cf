//! The mean first-passage time out of the Fig. 5c/7a trap (chi = 0, beta = 10, alpha = -10, U0 = 1;
//! stable node at R = 3.861, Theta = pi) to R_out, reflecting at R = 1.01, from the backward
//! Kolmogorov solver with the certified velocity table as the drift:
//! `cargo run --release -p janus-brownian --example mfpt_report [r_out]`.

use janus_brownian::kolmogorov::{mean_first_passage, FokkerPlanckParams, Resolution};
use janus_brownian::stationary::stationary_density;
use janus_brownian::velocity_table::{TableOptions, VelocityTable};
use std::f64::consts::PI;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let r_out: f64 = match std::env::args().nth(1) {
        Some(a) => a.parse()?,
        None => 8.0,
    };
    let t = Instant::now();
    let table = VelocityTable::build(0.0, 10.0, -10.0, 1.0, TableOptions::default())?;
    println!(
        "table: {:.1} s, certified {:.2e} of the row scale",
        t.elapsed().as_secs_f64(),
        table.relative_bound()
    );
    println!("| Pe | n_r x n_l | tau(3.861, pi) | tau_err | rho(3.861, pi) | rho_err | time (s) |");
    println!("|---|---|---|---|---|---|---|");
    for pe in [1.0, 2.0, 5.0, 10.0] {
        for res in [
            Resolution { n_r: 32, n_l: 24 },
            Resolution { n_r: 48, n_l: 32 },
        ] {
            let p = FokkerPlanckParams::from_peclet(pe, 1.01, r_out)?;
            let t = Instant::now();
            let m = mean_first_passage(&p, res, &table)?.at(3.861, PI)?;
            let s = stationary_density(&p, res, &table)?.density(3.861, PI)?;
            println!(
                "| {pe} | {} x {} | {:.6e} | {:.1e} | {:.6e} | {:.1e} | {:.1} |",
                res.n_r,
                res.n_l,
                m.tau,
                m.tau_err,
                s.density,
                s.density_err,
                t.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}
