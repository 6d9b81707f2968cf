//! `janus validate` (placeholder).

use anyhow::Result;
use clap::Args;
use std::process::ExitCode;

/// Arguments of the validation run.
#[derive(Debug, Args)]
pub struct ValidateArgs {}

/// Run the default validation.
pub fn run(_args: ValidateArgs) -> Result<ExitCode> {
    Ok(ExitCode::SUCCESS)
}
