//! `janus dynamics ...` (placeholder: issue 8 fills this module).

use anyhow::{bail, Result};
use clap::Subcommand;
use std::process::ExitCode;

/// Dynamics subcommands.
#[derive(Debug, Subcommand)]
pub enum DynamicsCommand {
    /// Not yet available.
    Trajectory,
}

/// Run a dynamics subcommand.
pub fn run(cmd: DynamicsCommand) -> Result<ExitCode> {
    match cmd {
        DynamicsCommand::Trajectory => bail!("janus dynamics is not implemented yet"),
    }
}
