//! The cost of Lamb's solution at degrees 40, 80, 160 (and 40 with the axisymmetric part to 2500):
//! projection of a Janus-like tilted rim slip (grid aligned with the rim), set-up, and the flow per point
//! (velocity and pressure; with gradients, not offered with an axisymmetric part).
//!
//!     cargo run --release -p janus-exact --example lamb_cost

#![allow(clippy::unwrap_used, missing_docs)]

use janus_exact::lamb::{LambError, LambFlow, ProjectionOptions, SurfaceExpansion};
use nalgebra::{Rotation3, Vector3};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let rot = Rotation3::from_scaled_axis(Vector3::new(0.4, -0.6, 0.3));
    let axis = rot * Vector3::z();
    let x_rim: f64 = 0.2;
    let slip = |theta: f64, phi: f64| {
        let n = Vector3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        );
        let m = rot.inverse() * n;
        let ct = m.z.clamp(-1.0, 1.0);
        let st = (1.0 - ct * ct).sqrt();
        let p = m.y.atan2(m.x);
        let et = Vector3::new(ct * p.cos(), ct * p.sin(), -st);
        Ok::<_, LambError>(rot * (et * (st * (ct - x_rim).abs().ln())))
    };
    let points: Vec<Vector3<f64>> = (0..2000)
        .map(|i| {
            let t = i as f64 * 0.618_033_988_749_895;
            let z = 1.0 - 2.0 * ((i as f64 + 0.5) / 2000.0);
            let s = (1.0 - z * z).sqrt();
            Vector3::new(
                s * (std::f64::consts::TAU * t).cos(),
                s * (std::f64::consts::TAU * t).sin(),
                z,
            ) * (1.02 + (i % 7) as f64 * 0.3)
        })
        .collect();
    println!("| L | L0 (m = 0) | slip calls | projection s | set-up s | velocity+pressure us/point | with gradients us/point |");
    println!("|---|---|---|---|---|---|---|");
    for (l, l0) in [(40usize, 40usize), (80, 80), (160, 160), (40, 2500)] {
        let mut options = ProjectionOptions::with_breaks(l, axis, &[x_rim]);
        options.axisymmetric_degree = l0;
        let fine = if l0 > l { 2 * (l0 + 2) } else { 0 };
        let calls = (options.theta_nodes + fine) * 2 * options.phi_nodes;
        let t0 = Instant::now();
        let e = SurfaceExpansion::project(slip, &options).unwrap();
        let t1 = Instant::now();
        let (flow, _) = LambFlow::swimmer(&e, 1.0).unwrap();
        let t2 = Instant::now();
        for x in &points {
            black_box(flow.velocity_and_pressure(x).unwrap());
        }
        let t3 = Instant::now();
        for x in &points {
            if l0 == l {
                black_box(flow.evaluate(x).unwrap());
            }
        }
        let t4 = Instant::now();
        let per = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e6 / points.len() as f64;
        println!(
            "| {l} | {l0} | {calls} | {:.3} | {:.3} | {:.0} | {:.0} |",
            (t1 - t0).as_secs_f64(),
            (t2 - t1).as_secs_f64(),
            per(t2, t3),
            per(t3, t4)
        );
    }
}
