//! The free Janus sphere's Eq. 3 velocity and surface concentration near the rim on the 3D mesh,
//! against the Legendre series: the cap flux in the mesh's own solve with and without the rim's
//! singular part subtracted ([`janus_particle::MeshSpec::rim_subtraction`]). Rim grading 2, levels
//! given on the command line (default 1 2 3); `order` is the observed order in the rim edge length.
//!
//! `near` instead of levels: Eq. 3 at R/a = 1.2 through the seam (level 3, grading 2, near-contact
//! mesh), the rim subtraction against the meridian's cap flux.
//!
//! Run: `cargo run -p janus-particle --example rim_study -- 1 2 3` (or `-- near`) (2 shared cores: about a minute
//! per level-3 column).

use janus_core::{JanusParams, Singularity};
use janus_particle::{
    velocity_error, CapFluxSource, Configuration, JanusBem, MeshRouteOptions, MeshSolver, MeshSpec,
    Route, VelocitySolver,
};
use janus_series::concentration::surface_field;
use janus_series::{JanusBalance, Truncation};
use std::time::Instant;

const CHIS: [f64; 5] = [-0.9, -0.5, 0.0, 0.3, 0.8];

/// `near`: Eq. 3 through the seam at R/a = 1.2 (level 3, grading 2, near-contact mesh), the rim
/// subtraction against the meridian's cap flux, both against the series.
fn near() -> Result<(), Box<dyn std::error::Error>> {
    println!("| chi | Theta | alpha | beta | rim error | meridian error |");
    println!("|---|---|---|---|---|---|");
    for &(chi, theta, alpha, beta) in &[(0.8, 1.0, 1.5, -2.0), (-0.9, 2.2, -3.0, 4.0)] {
        let params = JanusParams::new(chi, beta, 1.0)?;
        let config = Configuration::particle(chi, beta, 1.0)?.at(alpha, 1.2, theta)?;
        let sing = Singularity {
            alpha,
            r: 1.2,
            theta,
        };
        let mut errs = Vec::new();
        for cap_flux in [CapFluxSource::Rim, CapFluxSource::Meridian] {
            let options = MeshRouteOptions {
                cap_flux,
                ..MeshRouteOptions::default()
            };
            let v = MeshSolver::new(Route::Eq3, chi, options)?.velocity_value(&config)?;
            errs.push(velocity_error(&params, sing, &v)?.1);
        }
        println!(
            "| {chi} | {theta} | {alpha} | {beta} | {:.2e} | {:.2e} |",
            errs[0], errs[1]
        );
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    if std::env::args().nth(1).as_deref() == Some("near") {
        return near();
    }
    let levels: Vec<u32> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let levels = if levels.is_empty() {
        vec![1, 2, 3]
    } else {
        levels
    };
    let free = Singularity {
        alpha: 0.0,
        r: 4.0,
        theta: 0.0,
    };
    let beta = 0.5;
    println!("| chi | method | level | DOF | Eq. 3 error | order | C err 0.01 E | C err 0.01 A | C err 0.05 E | C err 0.05 A | s |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for &chi in &CHIS {
        let params = JanusParams::new(chi, beta, 1.0)?;
        let balance = JanusBalance::new(chi)?;
        let theta_r = (-chi).acos();
        for method in ["mesh", "rim"] {
            let mut prev: Option<(f64, f64)> = None;
            for &level in &levels {
                let mut spec = MeshSpec::new(level);
                spec.grading = 2.0;
                spec = match method {
                    "mesh" => spec.flux_on_mesh(),
                    "rim" => spec.rim_subtracted(),
                    _ => spec,
                };
                let t0 = Instant::now();
                let bem = JanusBem::new(chi, &spec)?;
                let sol = bem.solve(free)?;
                let v = sol.velocity(&params)?;
                let secs = t0.elapsed().as_secs_f64();
                let (_, err) = velocity_error(&params, free, &v)?;
                let h = 1.2 / f64::from(1u32 << level) / 2.0;
                let order = prev.map_or(f64::NAN, |(e0, h0)| (e0 / err).ln() / (h0 / h).ln());
                prev = Some((err, h));
                let mut cerr = Vec::new();
                for d in [0.01, 0.05] {
                    for side in [-1.0, 1.0] {
                        let t = theta_r + side * d;
                        let c = sol.surface_concentration(t, 0.3)?;
                        let s = surface_field(balance, free, t, 0.3, Truncation::default())?;
                        cerr.push((c - s.c.value).abs());
                    }
                }
                println!(
                    "| {chi} | {method} | {level} | {} | {err:.2e} | {order:.2} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {secs:.1} |",
                    bem.dofs(),
                    cerr[0],
                    cerr[1],
                    cerr[2],
                    cerr[3]
                );
            }
        }
    }
    Ok(())
}
