//! `janus mesh ...` (placeholder: issue 3 fills this module).

use anyhow::{bail, Result};
use clap::Subcommand;
use std::process::ExitCode;

/// Mesh subcommands.
#[derive(Debug, Subcommand)]
pub enum MeshCommand {
    /// Not yet available.
    Info,
}

/// Run a mesh subcommand.
pub fn run(cmd: MeshCommand) -> Result<ExitCode> {
    match cmd {
        MeshCommand::Info => bail!("janus mesh is not implemented yet"),
    }
}
