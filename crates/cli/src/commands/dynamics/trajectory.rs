//! `janus dynamics trajectory`: one trajectory of Eq. 1 ([`janus_dynamics::trajectory_files`]). The
//! start is checked against the surface before the velocity field's set-up and against the field's
//! gap and the escape radius before the output folder is made ([`janus_dynamics::start`]); the
//! library's refusals are worded here in the command's options.

use super::particle::ParticleArgs;
use crate::args::OutputFolder;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use janus_core::message::compact;
use janus_dynamics::{
    check_start_clear_of, check_start_in, trajectory_files, DynamicsError, Method,
    TrajectoryOptions,
};
use janus_particle::JanusShape;
use std::process::ExitCode;

/// Time integrator.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Adaptive Dormand-Prince 5(4).
    Rk45,
    /// Explicit Euler with fixed --dt (paper Eq. D1).
    Euler,
}

/// `trajectory` arguments.
#[derive(Debug, Args)]
pub struct TrajectoryArgs {
    #[command(flatten)]
    p: ParticleArgs,
    /// Initial distance R0 (> 1 + contact margin).
    #[arg(long)]
    r0: f64,
    /// Initial orientation Theta0 (radians).
    #[arg(long, allow_negative_numbers = true)]
    theta0: f64,
    /// Initial polar angle phi0 (radians).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    phi0: f64,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = MethodArg::Rk45)]
    method: MethodArg,
    /// Time step (Euler).
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Relative tolerance (rk45).
    #[arg(long, default_value_t = 1e-10)]
    rtol: f64,
    /// Absolute tolerance (rk45).
    #[arg(long, default_value_t = 1e-12)]
    atol: f64,
    /// Final time (units of a / U0).
    #[arg(long, default_value_t = 200.0)]
    t_max: f64,
    /// Contact when the gap from the singularity to the surface (R - 1 for the sphere) <= margin.
    #[arg(long, default_value_t = 1e-3)]
    contact_margin: f64,
    /// Escape when R >= this.
    #[arg(long, default_value_t = 100.0)]
    r_escape: f64,
    /// Stop at a fixed point when |dR/dt|, |dTheta/dt| < tol (0: never).
    #[arg(long, default_value_t = 1e-9)]
    fixed_point_tol: f64,
    /// Write every n-th step to the CSV.
    #[arg(long, default_value_t = 1)]
    every: usize,
    #[command(flatten)]
    out: OutputFolder,
}

/// Run `janus dynamics trajectory`.
pub fn run(a: TrajectoryArgs) -> Result<ExitCode> {
    for (name, v) in [("r0", a.r0), ("theta0", a.theta0), ("phi0", a.phi0)] {
        if !v.is_finite() {
            bail!("--{name} must be finite, got {}", compact(v));
        }
    }
    let method = match a.method {
        MethodArg::Euler => Method::Euler { dt: a.dt },
        MethodArg::Rk45 => Method::Rk45 {
            rtol: a.rtol,
            atol: a.atol,
            h_max: f64::INFINITY,
        },
    };
    if a.dt.is_nan() || a.dt <= 0.0 {
        bail!("--dt must be > 0, got {}", compact(a.dt));
    }
    let opts = TrajectoryOptions {
        method,
        t_max: a.t_max,
        contact_margin: a.contact_margin,
        r_escape: a.r_escape,
        fixed_point_tol: a.fixed_point_tol,
        record_every: a.every,
        ..TrajectoryOptions::default()
    };
    opts.validate()?;
    let spec = a.p.spec()?;
    check_start_clear_of(spec.shape, a.r0, a.theta0, a.contact_margin).map_err(in_options)?;
    let field = spec.field()?;
    check_start_in(field.as_ref(), a.r0, a.theta0, &opts).map_err(in_options)?;
    let [csv, png, svg] = a
        .out
        .files(["trajectory.csv", "trajectory.png", "trajectory.svg"])?;
    let start = (a.r0, a.phi0, a.theta0);
    let run = trajectory_files(field.as_ref(), start, &opts, &spec.title())?;
    csv.write(run.csv.as_bytes())?;
    png.write(&run.png)?;
    svg.write(run.svg.as_bytes())?;
    outln!("{}", run.summary().trim_end_matches('\n'));
    Ok(ExitCode::SUCCESS)
}

/// A refused start in the command's options.
fn in_options(e: DynamicsError) -> anyhow::Error {
    match e {
        DynamicsError::StartAtSurface {
            r0,
            theta0,
            shape,
            contact_radius,
            gap,
            contact_margin,
        } => {
            let shape = match shape {
                JanusShape::Spheroid { aspect } => {
                    format!("the spheroid of aspect {}", compact(aspect))
                }
                JanusShape::Sphere => "the unit sphere".to_string(),
            };
            let why = if gap <= 0.0 {
                "puts the start inside the particle".to_string()
            } else {
                format!("is not above --contact-margin {}", compact(contact_margin))
            };
            anyhow::anyhow!(
                "--r0 {} at --theta0 {}: the surface of {shape} is at R_c = {contact_radius:.6} on \
                 that ray, so the gap R0 - R_c = {} {why}; give R0 > R_c + --contact-margin = {:.6}",
                compact(r0),
                compact(theta0),
                compact(gap),
                contact_radius + contact_margin
            )
        }
        DynamicsError::StartGap {
            r0,
            theta0,
            gap,
            contact_margin,
        } => anyhow::anyhow!(
            "--r0 {} at --theta0 {}: the gap from the singularity to the surface is {}, not above \
             --contact-margin {}",
            compact(r0),
            compact(theta0),
            compact(gap),
            compact(contact_margin)
        ),
        DynamicsError::StartBeyondEscape { r0, r_escape } => anyhow::anyhow!(
            "--r0 {} must be below --r-escape {}",
            compact(r0),
            compact(r_escape)
        ),
        e => e.into(),
    }
}
