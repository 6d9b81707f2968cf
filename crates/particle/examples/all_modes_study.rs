//! The every-mode surface concentration of the Janus sphere against the series (SI Eq. A9): the mode
//! count and cost against R/a at Theta = pi/2 (the foot on the equator, where the modes decay slowest),
//! and the accuracy over a random box of (chi, alpha, R, Theta, theta_s, phi_s), 0.01 from the rim
//! included. docs/fields.md, "Every azimuthal mode", quotes its output.
//!
//! Run: `cargo run -p janus-particle --example all_modes_study` (about a minute on 2 idle cores).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use janus_core::Singularity;
use janus_particle::all_modes::{AllModesJanus, AllModesOptions};
use janus_series::{JanusBalance, Truncation};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn series(chi: f64, alpha: f64, r: f64, theta: f64, ts: f64, ps: f64) -> (f64, [f64; 3]) {
    let f = janus_series::concentration::surface_field(
        JanusBalance::new(chi).unwrap(),
        Singularity { alpha, r, theta },
        ts,
        ps,
        Truncation::default(),
    )
    .unwrap();
    (f.c.value, f.grad)
}

/// Worst relative C error (to max(|C|, 1)), worst relative grad error (to the largest |grad| of the
/// points), worst estimate / error ratio's minimum over the points.
fn errors(
    janus: &AllModesJanus,
    alpha: f64,
    r: f64,
    theta: f64,
    points: &[(f64, f64)],
) -> (f64, f64, f64, usize, usize, f64) {
    let field = janus
        .solve(alpha, r, theta, &AllModesOptions::default())
        .unwrap();
    let (mut ec, mut eg, mut gscale, mut cover) = (0.0f64, 0.0f64, 0.0f64, f64::INFINITY);
    for &(ts, ps) in points {
        let got = field.surface(ts, ps).unwrap();
        let (c, g) = series(janus.chi(), alpha, r, theta, ts, ps);
        let err = (got.c.value - c).abs();
        ec = ec.max(err / c.abs().max(1.0));
        cover = cover.min(got.c.error / err.max(1e-300));
        let dg = (0..3)
            .map(|i| (got.grad.value[i] - g[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        eg = eg.max(dg);
        gscale = gscale.max((0..3).map(|i| g[i] * g[i]).sum::<f64>().sqrt());
    }
    (
        ec,
        eg / gscale,
        cover,
        field.modes(),
        field.unknowns(),
        field.solve_s(),
    )
}

fn main() {
    let mut rng = ChaCha8Rng::seed_from_u64(2424);
    let chi = -0.5;
    let janus = AllModesJanus::sphere(chi).unwrap();
    println!(
        "set-up of chi = {chi} (cap flux, mode 0, two cuts): {:.2} s wall",
        janus.setup_s()
    );
    println!(
        "| R/a | M | unknowns per mode | solve, both cuts (wall) | C error | grad_s C error |"
    );
    println!("|---|---|---|---|---|---|");
    for r in [1.05, 1.1, 1.2, 1.5, 2.0, 4.0, 8.0] {
        let theta = PI / 2.0;
        // The foot (theta_s = pi/2, phi_s = 0), its neighbourhood, the rim +- 0.01 and random points.
        let rim = janus.rim();
        let mut pts = vec![
            (PI / 2.0, 0.0),
            (PI / 2.0 + 0.03, 0.05),
            (rim - 0.01, 0.2),
            (rim + 0.01, 3.0),
        ];
        for _ in 0..8 {
            pts.push((PI * rng.random::<f64>(), 2.0 * PI * rng.random::<f64>()));
        }
        let (ec, eg, _, m, n, s) = errors(&janus, 1.0, r, theta, &pts);
        println!("| {r} | {m} | {n} | {s:.2} s | {ec:.1e} | {eg:.1e} |");
    }
    let cases = 24;
    let (mut worst, mut worst_g, mut cover) = (0.0f64, 0.0f64, f64::INFINITY);
    let mut js: Vec<AllModesJanus> = Vec::new();
    for case in 0..cases {
        if case % 6 == 0 {
            js.push(AllModesJanus::sphere(-0.9 + 1.8 * rng.random::<f64>()).unwrap());
        }
        let j = js.last().unwrap();
        let alpha = -2.0 + 4.0 * rng.random::<f64>();
        let r = 1.05 * (8.0f64 / 1.05).powf(rng.random::<f64>());
        let theta = PI * rng.random::<f64>();
        let rim = j.rim();
        let mut pts = vec![
            (rim - 0.01, 2.0 * PI * rng.random::<f64>()),
            (rim + 0.01, 2.0 * PI * rng.random::<f64>()),
        ];
        for _ in 0..6 {
            pts.push((PI * rng.random::<f64>(), 2.0 * PI * rng.random::<f64>()));
        }
        let (ec, eg, cv, _, _, _) = errors(j, alpha, r, theta, &pts);
        worst = worst.max(ec);
        worst_g = worst_g.max(eg);
        cover = cover.min(cv);
    }
    println!(
        "random box ({cases} configurations x 8 points, chi in (-0.9, 0.9), alpha in [-2, 2], R/a in [1.05, 8], Theta in [0, pi]): C {worst:.1e}, grad_s C {worst_g:.1e}; smallest estimate / error {cover:.2}"
    );
}
