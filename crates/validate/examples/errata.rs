//! Prints the evidence tables of docs/errata.md: the shape functions M, N, omega from the corrected
//! forms, the printed forms (SI Eqs. B15a, B15b, B23) and the reference quadrature of Eq. 3, which is
//! independent of all of them. Run: `cargo run --release -p janus-validate --example errata`.

#![allow(clippy::expect_used)]

use janus_series::reference::{velocity as reference, ReferenceOptions};
use janus_series::{shape_functions, Formula, JanusParticle, SeriesOptions};

fn main() {
    let (beta, alpha, u0) = (-2.0, 10.0, 1.0);
    let refopt = ReferenceOptions {
        theta_level: 7,
        phi_points: 256,
    };
    println!("| chi | R/a | Theta | quantity | reference (Eq. 3 quadrature) | corrected | printed | printed - reference |");
    println!("|---|---|---|---|---|---|---|---|");
    for (chi, r, theta) in [
        (0.0, 2.0, 0.7),
        (0.3, 2.5, 0.7),
        (-0.5, 1.5, 2.0),
        (0.9, 3.0, 1.2),
        (0.3, 20.0, 0.7),
    ] {
        let p = JanusParticle::new(chi, beta, u0).expect("particle");
        let q = reference(p.balance(), beta, alpha, r, theta, &refopt).expect("reference");
        let gamma = p.gamma().value;
        let c = 1.0 - beta;
        let (s, co) = theta.sin_cos();
        // Invert Eq. 7 for the shape functions seen by the reference.
        let m_ref = (q.u[0] / u0 - gamma * co + 2.0 * alpha / (r * r)) / (alpha * c);
        let n_ref = (gamma - q.u[1] / (u0 * s)) / (alpha * c);
        let w_ref = -q.omega[2] / (1.5 * alpha * c * s * u0);
        let o = |f| SeriesOptions {
            formula: f,
            ..Default::default()
        };
        let sc = shape_functions(p.balance(), r, theta, &o(Formula::Corrected)).expect("corrected");
        let sp = shape_functions(p.balance(), r, theta, &o(Formula::Printed)).expect("printed");
        for (name, rv, cv, pv) in [
            ("M", m_ref, sc.m.value, sp.m.value),
            ("N", n_ref, sc.n.value, sp.n.value),
            ("omega", w_ref, sc.omega.value, sp.omega.value),
        ] {
            println!(
                "| {chi} | {r} | {theta} | {name} | {rv:.12e} | {cv:.12e} | {pv:.12e} | {:+.3e} |",
                pv - rv
            );
        }
    }
    println!();
    println!("Leading-order check (R/a = 20, where the rho^2 term dominates): for chi = 0.3, Theta = 0.7,");
    let (chi, theta) = (0.3f64, 0.7f64);
    let lead = 0.75 * chi * (1.0 - chi * chi) * theta.cos() / 400.0;
    println!("the corrected leading N term +(3/4) chi (1 - chi^2) cos(Theta) rho^2 = {lead:.6e};");
    println!(
        "the printed one is its negative. omega_printed / omega = sqrt(1 - chi^2) = {:.12}.",
        (1.0 - chi * chi).sqrt()
    );
}
