//! Argument groups shared by the subcommands, so that a flag means the same everywhere.
//!
//! - [`BatchFiles`]: `--cases IN.csv --out OUT.csv [--force]`, the CSV-in, CSV-out pair of every batch
//!   command (`series`, `bem concentration|velocity`); `--out` is a file.
//! - [`OutputFolder`]: `--out DIR [--force]` of every command that writes several files (`field`,
//!   `bem flow`, `dynamics`, `study`); `--out` is a folder, created if missing.
//!
//! Both check their outputs before any work is done ([`crate::output`]).

use crate::output::{OutputDir, OutputFile};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

/// The input and output CSV of a batch command.
#[derive(Debug, Clone, Args)]
pub struct BatchFiles {
    /// Input CSV, one case per row (the header names the columns; any order, extra columns ignored).
    #[arg(long)]
    pub cases: PathBuf,
    /// Output CSV file (written atomically; never overwritten without --force).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
}

impl BatchFiles {
    /// The checked output file.
    pub fn output(&self) -> Result<OutputFile> {
        OutputFile::check(&self.out, self.force)
    }
}

/// The output folder of a command that writes several files.
#[derive(Debug, Clone, Args)]
pub struct OutputFolder {
    /// Output folder (created if missing; existing files are never overwritten without --force).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
}

impl OutputFolder {
    /// Create the folder; its file names are checked with [`OutputDir::files`] before any work.
    pub fn create(&self) -> Result<OutputDir> {
        OutputDir::create(&self.out, self.force)
    }
}

/// The help text of each particle and singularity parameter, defined once for every command that takes
/// it (`series velocity`, `dynamics ...`): the flag has the same name, this help, and
/// `allow_negative_numbers` (so `--beta -2` parses) everywhere. Defaults differ by command and are
/// stated by clap beside the help.
pub mod help {
    /// `--chi`.
    pub const CHI: &str = "Janus balance chi in (-1, 1)";
    /// `--beta`.
    pub const BETA: &str = "Mobility ratio beta = b_a / b_e";
    /// `--alpha`.
    pub const ALPHA: &str =
        "Singularity strength alpha (the paper's alpha-tilde; > 0 source, < 0 sink, 0 free space)";
    /// `--u0`.
    pub const U0: &str = "Characteristic velocity U0 (may be negative)";
    /// `--r`.
    pub const R: &str = "Distance R / a from the singularity to the particle centre (> 1)";
    /// `--theta`.
    pub const THETA: &str = "Orientation Theta (radians) from R-hat to d-hat";
}
