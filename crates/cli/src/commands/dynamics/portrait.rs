//! `janus dynamics portrait`: the (R, Theta) phase portrait of one particle
//! ([`janus_dynamics::portrait_files`]), its grid checked against the time and memory limits before
//! the velocity field's set-up.

use super::particle::ParticleArgs;
use crate::args::{MemoryLimit, OutputFolder, TimeLimit};
use anyhow::Result;
use clap::Args;
use janus_dynamics::{portrait_files, seconds_per_velocity, PortraitGrid};
use std::process::ExitCode;

/// `portrait` arguments.
#[derive(Debug, Args)]
pub struct PortraitArgs {
    #[command(flatten)]
    p: ParticleArgs,
    /// Smallest R shown.
    #[arg(long, default_value_t = 1.05)]
    r_min: f64,
    /// Largest R shown.
    #[arg(long, default_value_t = 12.0)]
    r_max: f64,
    /// Grid points along R.
    #[arg(long, default_value_t = 36)]
    n_r: usize,
    /// Grid points along Theta (over (-pi, pi)).
    #[arg(long, default_value_t = 48)]
    n_theta: usize,
    #[command(flatten)]
    time: TimeLimit,
    #[command(flatten)]
    memory: MemoryLimit,
    #[command(flatten)]
    out: OutputFolder,
}

/// Run `janus dynamics portrait`.
pub fn run(a: PortraitArgs) -> Result<ExitCode> {
    let grid = PortraitGrid {
        r_range: (a.r_min, a.r_max),
        n_r: a.n_r,
        n_theta: a.n_theta,
        ..PortraitGrid::default()
    };
    grid.validate()?;
    let what = format!("portrait grid --n-r {} x --n-theta {}", a.n_r, a.n_theta);
    // Two independent limits: a generous time limit does not lift the memory one.
    let seconds = seconds_per_velocity(a.p.route());
    a.time.check(&what, grid.points() as f64, seconds)?;
    a.memory.check(&what, grid.memory_bytes())?;
    let spec = a.p.spec()?;
    let field = spec.field()?;
    let [csv, png, svg] = a
        .out
        .files(["portrait.csv", "portrait.png", "portrait.svg"])?;
    let run = portrait_files(field.as_ref(), &grid, &spec.title())?;
    csv.write(run.csv.as_bytes())?;
    png.write(&run.png)?;
    svg.write(run.svg.as_bytes())?;
    outln!("{}", run.table);
    Ok(ExitCode::SUCCESS)
}
