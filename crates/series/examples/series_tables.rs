//! Prints the truncation and speed-against-error tables of docs/series.md (markdown).
//! Run: `cargo run --release -p janus-series --example series_tables`.

#![allow(clippy::expect_used)]

use janus_series::concentration::{surface_field, Placement};
use janus_series::{shape_functions, JanusBalance, JanusParticle, SeriesOptions, Truncation};
use std::time::Instant;

fn opts(t: Truncation) -> SeriesOptions {
    SeriesOptions {
        truncation: t,
        ..Default::default()
    }
}

/// Geometric grid of term counts 1..=n_max.
fn grid(n_max: usize) -> Vec<usize> {
    let mut v = vec![];
    let mut x = 1.0f64;
    while (x as usize) <= n_max {
        let n = x as usize;
        if v.last() != Some(&n) {
            v.push(n);
        }
        x *= 1.08;
    }
    v
}

/// First grid N from which the error stays below tol, or None.
fn needed(errors: &[(usize, f64)], tol: f64) -> Option<usize> {
    let mut ans = None;
    for &(n, e) in errors.iter().rev() {
        if e <= tol {
            ans = Some(n);
        } else {
            break;
        }
    }
    ans
}

fn fmt_needed(n: Option<usize>, cap: usize) -> String {
    n.map_or(format!("> {cap}"), |n| n.to_string())
}

fn main() {
    let chi = 0.3;
    let theta = 0.7;
    let b = JanusBalance::new(chi).expect("chi");
    let particle = JanusParticle::new(chi, -2.0, 1.0).expect("particle");
    println!("## Truncation: terms needed (chi = {chi}, Theta = {theta}; relative to the quantity's scale)\n");
    println!("Error of the N-term partial sum against the converged value (closed forms, integral");
    println!("representations, tolerance 1e-14), scanned on a grid of N growing by 8 %.\n");
    println!("| quantity | R/a | N for 1e-6 | N for 1e-9 | N for 1e-12 | error left by 400 terms | terms used at tol 1e-12 |");
    println!("|---|---|---|---|---|---|---|");
    let cap = 20_000;
    for r in [1.01, 1.05, 1.2, 2.0, 8.0] {
        let exact =
            shape_functions(b, r, theta, &opts(Truncation::Tolerance(1e-14))).expect("exact");
        let certified =
            shape_functions(b, r, theta, &opts(Truncation::Tolerance(1e-12))).expect("cert");
        let scale = 1.0 / (r * r);
        let mut errs = [vec![], vec![], vec![]];
        let mut at400 = [0.0; 3];
        for &n in grid(cap).iter().chain(std::iter::once(&400)) {
            let s = shape_functions(b, r, theta, &opts(Truncation::Terms(n))).expect("terms");
            let e = [
                (s.m.value - exact.m.value).abs() / scale,
                (s.n.value - exact.n.value).abs() / scale,
                (s.omega.value - exact.omega.value).abs() / scale,
            ];
            if n == 400 {
                at400 = e;
            } else {
                for k in 0..3 {
                    errs[k].push((n, e[k]));
                }
            }
        }
        for (k, name) in ["M", "N", "omega"].iter().enumerate() {
            println!(
                "| {name} | {r} | {} | {} | {} | {:.1e} | {} |",
                fmt_needed(needed(&errs[k], 1e-6), cap),
                fmt_needed(needed(&errs[k], 1e-9), cap),
                fmt_needed(needed(&errs[k], 1e-12), cap),
                at400[k],
                certified.m.terms
            );
        }
        // Surface concentration and slip at a point off the rim, alpha = 1.
        let pl = Placement {
            alpha: 1.0,
            r,
            theta,
        };
        let (ts, ps) = (1.0, 0.5);
        let ex = surface_field(b, pl, ts, ps, Truncation::Tolerance(1e-14)).expect("field");
        let gscale = ex.grad.iter().map(|x| x * x).sum::<f64>().sqrt();
        let cscale = ex.c.value.abs().max(1e-300);
        let mut ce = vec![];
        let mut ge = vec![];
        let (mut c400, mut g400) = (0.0, 0.0);
        let coarse: Vec<usize> = grid(cap).into_iter().step_by(3).collect();
        for &n in coarse.iter().chain(std::iter::once(&400)) {
            let f = surface_field(b, pl, ts, ps, Truncation::Terms(n)).expect("terms");
            let e_c = (f.c.value - ex.c.value).abs() / cscale;
            let e_g = (0..3)
                .map(|i| (f.grad[i] - ex.grad[i]).abs())
                .fold(0.0, f64::max)
                / gscale;
            if n == 400 {
                c400 = e_c;
                g400 = e_g;
            } else {
                ce.push((n, e_c));
                ge.push((n, e_g));
            }
        }
        for (name, e, e400) in [("surface C", &ce, c400), ("slip (grad_s C)", &ge, g400)] {
            println!(
                "| {name} | {r} | {} | {} | {} | {:.1e} | 0 (closed form + Green's function) |",
                fmt_needed(needed(e, 1e-6), cap),
                fmt_needed(needed(e, 1e-9), cap),
                fmt_needed(needed(e, 1e-12), cap),
                e400
            );
        }
    }
    // B(chi): no R dependence.
    let bx = particle.b().value;
    let mut be = vec![];
    let mut b400 = 0.0;
    for &n in grid(cap).iter().chain(std::iter::once(&400)) {
        let e = (b.b_series(n) - bx).abs() / bx.abs();
        if n == 400 {
            b400 = e;
        } else {
            be.push((n, e));
        }
    }
    println!(
        "| B (B9) | any | {} | {} | {} | {:.1e} | 0 (integral, err {:.1e}) |\n",
        fmt_needed(needed(&be, 1e-6), cap),
        fmt_needed(needed(&be, 1e-9), cap),
        fmt_needed(needed(&be, 1e-12), cap),
        b400,
        particle.b().err_bound
    );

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
        let scale = ex.u_r.abs().max(ex.u_phi.abs()).max(ex.omega_z.abs());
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
                    .map_or(0.0, |v| v.u_r);
            }
            let dt = start.elapsed().as_secs_f64() / reps as f64;
            std::hint::black_box(acc);
            let err = [
                (v.u_r - ex.u_r),
                (v.u_phi - ex.u_phi),
                (v.omega_z - ex.omega_z),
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
