//! `janus dynamics ...`: trajectories (paper Eq. 1), fixed points, (R, Theta) phase portraits (tops of
//! Figs. 4-6) and the (alpha, beta) state diagram (Fig. 3). The paper-claims report and the Janus
//! spheroid's states against aspect ratio are studies (`janus study paper-claims|spheroid-states`).
//!
//! One module per subcommand: [`trajectory`], [`fixed_points`], [`portrait`] (their particle arguments,
//! `--shape sphere|spheroid --aspect A --velocity series|bem`, in [`particle`]) and [`diagram`]
//! (`--shard K/N` and the picture `janus merge` draws, [`diagram_png_from_csv`]); each parses its
//! arguments and calls `janus-dynamics`.
//!
//! Every output file is checked before computing and written atomically ([`crate::output`]).

mod diagram;
mod fixed_points;
mod particle;
mod portrait;
mod trajectory;

pub use diagram::diagram_png_from_csv;

use anyhow::Result;
use clap::Subcommand;
use std::process::ExitCode;

/// Dynamics subcommands.
#[derive(Debug, Subcommand)]
pub enum DynamicsCommand {
    /// Integrate one trajectory (paper Eq. 1); writes DIR/trajectory.csv, DIR/trajectory.png and
    /// DIR/trajectory.svg.
    Trajectory(trajectory::TrajectoryArgs),
    /// Find stationary and orbiting fixed points with their Jacobian eigenvalues and type.
    FixedPoints(fixed_points::FixedPointArgs),
    /// (R, Theta) phase portrait: DIR/portrait.csv, DIR/portrait.png and DIR/portrait.svg.
    Portrait(portrait::PortraitArgs),
    /// Fixed-point state diagram over (alpha, beta): DIR/diagram.csv, DIR/diagram.png and
    /// DIR/diagram.svg.
    Diagram(diagram::DiagramArgs),
}

/// Run a dynamics subcommand.
pub fn run(cmd: DynamicsCommand) -> Result<ExitCode> {
    match cmd {
        DynamicsCommand::Trajectory(a) => trajectory::run(a),
        DynamicsCommand::FixedPoints(a) => fixed_points::run(a),
        DynamicsCommand::Portrait(a) => portrait::run(a),
        DynamicsCommand::Diagram(a) => diagram::run(a),
    }
}
