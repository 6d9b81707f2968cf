//! Argument groups shared by the subcommands, so that a flag means the same everywhere.
//!
//! - [`BatchFiles`]: `--cases IN.csv --out OUT.csv [--force]`, the CSV-in, CSV-out pair of every batch
//!   command (`series`, `bem concentration|velocity`); `--out` is a file.
//! - [`OutputFolder`]: `--out DIR [--force]` of every command that writes several files (`field`,
//!   `bem flow`, `dynamics`, `study`); `--out` is a folder, created if missing.
//!
//! Both check their outputs before any work is done ([`crate::output`]).

use crate::output::{OutputDir, OutputFile};
use anyhow::{bail, Result};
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
    /// Create the folder and check the named files in it, before any computing.
    pub fn files<const N: usize>(&self, names: [&str; N]) -> Result<[OutputFile; N]> {
        let checked = self.create()?.files(names)?;
        checked
            .try_into()
            .map_err(|_| anyhow::anyhow!("internal: output file count"))
    }

    /// Create the folder; its file names are checked with [`OutputDir::files`] before any work.
    pub fn create(&self) -> Result<OutputDir> {
        OutputDir::create(&self.out, self.force)
    }
}

/// The outputs of the field commands (`field`, `bem flow`): the folder, the PNG panel size and the
/// memory limit the images are checked against.
#[derive(Debug, Clone, Args)]
pub struct FieldOutputs {
    #[command(flatten)]
    pub folder: OutputFolder,
    /// Panel size of the PNG in pixels (grid scenes; at least 100).
    #[arg(long, default_value_t = 900)]
    pub panel: u32,
    #[command(flatten)]
    pub memory: MemoryLimit,
}

/// The memory limit of a command that allocates by its arguments (dense BEM matrices, image buffers):
/// the estimate is checked against it before anything is allocated.
#[derive(Debug, Clone, Copy, Args)]
pub struct MemoryLimit {
    /// Refuse to start when the estimated memory exceeds this many GB (10^9 bytes).
    #[arg(long = "max-memory", value_name = "GB", default_value_t = DEFAULT_MAX_MEMORY_GB)]
    pub max_memory_gb: f64,
}

/// Default of `--max-memory`, in GB.
pub const DEFAULT_MAX_MEMORY_GB: f64 = 8.0;

impl Default for MemoryLimit {
    fn default() -> Self {
        Self {
            max_memory_gb: DEFAULT_MAX_MEMORY_GB,
        }
    }
}

impl MemoryLimit {
    /// The limit in bytes (a limit that is not a positive number is refused).
    pub fn bytes(&self) -> Result<u64> {
        let gb = self.max_memory_gb;
        if !(gb.is_finite() && gb > 0.0) {
            bail!("--max-memory must be a positive number of GB, got {gb}");
        }
        Ok((gb * 1e9) as u64)
    }

    /// Refuse `estimate` bytes of `what` above the limit.
    pub fn check(&self, what: &str, estimate: u64) -> Result<()> {
        let limit = self.bytes()?;
        if estimate > limit {
            bail!(
                "{what} needs an estimated {} GB, above the limit of {} GB; pass --max-memory GB to \
                 raise it",
                gb(estimate),
                gb(limit)
            );
        }
        Ok(())
    }
}

/// The time limit of a command whose work grows with its grid arguments: an estimate (from a
/// per-item cost) is checked against it before anything is computed.
#[derive(Debug, Clone, Copy, Args)]
pub struct TimeLimit {
    /// Refuse to start when the estimated run time exceeds this many seconds.
    #[arg(long = "max-seconds", value_name = "S", default_value_t = DEFAULT_MAX_SECONDS)]
    pub max_seconds: f64,
}

/// Default of `--max-seconds`.
pub const DEFAULT_MAX_SECONDS: f64 = 3600.0;

impl TimeLimit {
    /// Refuse `items` items of `what` at `seconds_per_item` each above the limit.
    pub fn check(&self, what: &str, items: f64, seconds_per_item: f64) -> Result<()> {
        let limit = self.max_seconds;
        if !(limit.is_finite() && limit > 0.0) {
            bail!("--max-seconds must be a positive number, got {limit}");
        }
        let estimate = items * seconds_per_item;
        if estimate.is_nan() || estimate > limit {
            bail!(
                "{what}: {items:.3e} items at about {seconds_per_item:.1e} s each need an estimated \
                 {estimate:.3e} s, above the limit of {limit} s; pass --max-seconds S to raise it"
            );
        }
        Ok(())
    }
}

/// Bytes as GB with three significant digits.
pub fn gb(bytes: u64) -> String {
    format!("{:.3}", bytes as f64 / 1e9)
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
