//! Prints the speed-against-error table of docs/series.md (markdown); the truncation table comes from
//! `janus study truncation`.
//! Run: `cargo run --release -p janus-series --example series_tables`.

#![allow(clippy::expect_used)]

use janus_series::{JanusParticle, SeriesOptions, Truncation};
use std::time::Instant;

fn opts(t: Truncation) -> SeriesOptions {
    SeriesOptions {
        truncation: t,
        ..Default::default()
    }
}

fn main() {
    let chi = 0.3;
    let theta = 0.7;
    let particle = JanusParticle::new(chi, -2.0, 1.0).expect("particle");
    println!("## Speed against achieved error: one (U_R, U_phi, Omega_z) triple\n");
    println!("chi = {chi}, beta = -2, alpha = 10, Theta = {theta}; error = largest component error against the");
    println!(
        "tolerance-1e-14 value, relative to the largest component; time per call, one core.\n"
    );
    println!("| R/a | mode | terms | achieved error | reported bound | time per call |");
    println!("|---|---|---|---|---|---|");
    for r in [1.05, 1.2, 2.0, 8.0] {
        let ex = particle
            .velocity(10.0, r, theta, &opts(Truncation::Tolerance(1e-14)))
            .expect("exact");
        let scale = ex
            .velocity
            .u_r
            .abs()
            .max(ex.velocity.u_phi.abs())
            .max(ex.velocity.omega_z.abs());
        for (label, t) in [
            ("tol 1e-3", Truncation::Tolerance(1e-3)),
            ("tol 1e-6", Truncation::Tolerance(1e-6)),
            ("tol 1e-9", Truncation::Tolerance(1e-9)),
            ("tol 1e-12", Truncation::Tolerance(1e-12)),
            ("400 terms (paper)", Truncation::Terms(400)),
        ] {
            let o = opts(t);
            let v = particle.velocity(10.0, r, theta, &o).expect("v");
            let reps = 20_000;
            let start = Instant::now();
            let mut acc = 0.0;
            for _ in 0..reps {
                acc += particle
                    .velocity(10.0, std::hint::black_box(r), theta, &o)
                    .map_or(0.0, |v| v.velocity.u_r);
            }
            let dt = start.elapsed().as_secs_f64() / reps as f64;
            std::hint::black_box(acc);
            let err = [
                (v.velocity.u_r - ex.velocity.u_r),
                (v.velocity.u_phi - ex.velocity.u_phi),
                (v.velocity.omega_z - ex.velocity.omega_z),
            ]
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()))
                / scale;
            println!(
                "| {r} | {label} | {} | {:.1e} | {:.1e} | {:.2} us |",
                v.terms,
                err,
                v.err_bound / scale,
                dt * 1e6
            );
        }
    }
}
