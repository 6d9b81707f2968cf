use janus_series::reference::{velocity as refvel, ReferenceOptions};
use janus_series::*;
use std::time::Instant;
fn main() {
    for &(chi, beta, alpha, r, theta) in &[
        (0.0, -2.0, 10.0, 2.0, 0.7),
        (0.3, -2.0, 10.0, 2.5, 0.7),
        (-0.5, 5.0, -10.0, 1.5, 2.0),
        (0.3, 0.0, 1.0, 4.0, 1.2),
        (0.6, 3.0, 0.0, 4.0, 1.2),
    ] {
        let t0 = Instant::now();
        let p = JanusParticle::new(chi, beta, 1.0).unwrap();
        let tb = t0.elapsed();
        let o = SeriesOptions::default();
        let c = p.velocity(alpha, r, theta, &o).unwrap();
        let pr = p
            .velocity(
                alpha,
                r,
                theta,
                &SeriesOptions {
                    formula: Formula::Printed,
                    ..o
                },
            )
            .unwrap();
        let t1 = Instant::now();
        let rf = refvel(
            p.balance(),
            beta,
            alpha,
            r,
            theta,
            &ReferenceOptions::default(),
        )
        .unwrap();
        let tr = t1.elapsed();
        println!("chi={chi} beta={beta} alpha={alpha} R={r} Th={theta}  B={:?} (t_B={tb:?}, t_ref={tr:?})", p.b());
        println!(
            "  corrected: {:.15} {:.15} {:.15} err {:.2e} terms {}",
            c.u_r, c.u_phi, c.omega_z, c.err_bound, c.terms
        );
        println!(
            "  printed:   {:.15} {:.15} {:.15}",
            pr.u_r, pr.u_phi, pr.omega_z
        );
        println!(
            "  reference: {:.15} {:.15} {:.15}  err_est {:.2e}; zeros {:.1e} {:.1e} {:.1e}",
            rf.u[0],
            rf.u[1],
            -rf.omega[1] * 0.0 + rf.omega[2],
            rf.err_estimate,
            rf.u[2],
            rf.omega[0],
            rf.omega[1]
        );
    }
}
