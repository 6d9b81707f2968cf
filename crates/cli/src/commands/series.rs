//! `janus series ...` (placeholder).

use anyhow::Result;
use clap::Subcommand;
use std::process::ExitCode;

/// Series subcommands.
#[derive(Debug, Subcommand)]
pub enum SeriesCommand {
    /// Not yet available.
    Velocity,
}

/// Run a series subcommand.
pub fn run(_cmd: SeriesCommand) -> Result<ExitCode> {
    Ok(ExitCode::SUCCESS)
}
