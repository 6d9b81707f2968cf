//! The BEM velocity against the series along a mesh ladder for a few scenes (diagnostic).
//!
//! `cargo run --release -p janus-validate --example bem_ladder -- chi beta alpha r theta [levels]`

use janus_particle::{JanusBem, MeshSpec, Singularity};
use janus_series::{JanusParticle, SeriesOptions};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse::<f64>())
        .collect::<Result<_, _>>()?;
    let (chi, beta, alpha, r, theta) = (a[0], a[1], a[2], a[3], a[4]);
    let top = a.get(5).copied().unwrap_or(4.0) as u32;
    let p = JanusParticle::new(chi, beta, 1.0)?;
    let s = p.velocity(alpha, r, theta, &SeriesOptions::default())?;
    println!(
        "series {:.12e} {:.12e} {:.12e} (bound {:.1e})",
        s.velocity.u_r, s.velocity.u_phi, s.velocity.omega_z, s.err_bound
    );
    for level in 1..=top {
        let t = Instant::now();
        let bem = JanusBem::new(chi, &MeshSpec::new(level))?;
        let v = bem
            .solve(Singularity { alpha, r, theta })?
            .velocity(beta, 1.0)?;
        println!(
            "level {level} dof {:6} err {:9.2e} {:9.2e} {:9.2e}  {:.2} s",
            bem.dofs(),
            v.u_r - s.velocity.u_r,
            v.u_phi - s.velocity.u_phi,
            v.omega_z - s.velocity.omega_z,
            t.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
