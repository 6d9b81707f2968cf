//! `janus bem ...` (placeholder: issues 4 and 5 fill this module).

use anyhow::{bail, Result};
use clap::Subcommand;
use std::process::ExitCode;

/// BEM subcommands.
#[derive(Debug, Subcommand)]
pub enum BemCommand {
    /// Not yet available.
    Concentration,
}

/// Run a BEM subcommand.
pub fn run(cmd: BemCommand) -> Result<ExitCode> {
    match cmd {
        BemCommand::Concentration => bail!("janus bem is not implemented yet"),
    }
}
