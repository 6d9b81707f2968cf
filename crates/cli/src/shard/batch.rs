//! The input and the table output of a batch command (`series`, `bem velocity|concentration`) with
//! or without `--shard`: the input read once and, when sharded, cut to the shard's rows
//! ([`crate::args::Shard::select_csv`]); the table written to the file `--out`, or when sharded to the
//! folder `--out` beside its [`RECORD_FILE`].
//!
//! Tested by: `crates/cli/tests/commands/shard.rs` (the batch commands' shards merged against the
//! unsharded run).

use super::record::{Input, ShardRun, RECORD_FILE};
use crate::args::{CsvShard, Shard};
use crate::output::{OutputDir, OutputFile};
use anyhow::{Context, Result};
use std::collections::BTreeMap;
use std::path::Path;

/// Where a batch command writes its table: the file `--out`, or with `--shard` the folder `--out`
/// holding the table `name` and `shard.json`. Both checked before any work.
#[derive(Debug)]
pub struct TableOutput {
    table: OutputFile,
    name: &'static str,
    record: Option<OutputFile>,
}

impl TableOutput {
    /// Check the outputs of `--out out [--force] [--shard K/N]`.
    pub fn check(
        out: &Path,
        force: bool,
        shard: Option<Shard>,
        name: &'static str,
    ) -> Result<Self> {
        match shard {
            None => Ok(Self {
                table: OutputFile::check(out, force)?,
                name,
                record: None,
            }),
            Some(_) => {
                let dir = OutputDir::create(out, force)?;
                Ok(Self {
                    table: dir.file(name)?,
                    name,
                    record: Some(dir.file(RECORD_FILE)?),
                })
            }
        }
    }

    /// Write the table `text`; when sharded also the record, from the input `lines` of the rows
    /// written (in order) and the errors.
    pub fn write(
        &self,
        text: &str,
        shard: Option<(&ShardRun, &CsvShard)>,
        lines: &[usize],
        errors: &[String],
    ) -> Result<()> {
        self.table.write(text.as_bytes())?;
        if let (Some(file), Some((run, csv))) = (&self.record, shard) {
            let rows = lines
                .iter()
                .map(|&l| {
                    csv.row_of(l)
                        .with_context(|| format!("internal: line {l} is not in the shard"))
                })
                .collect::<Result<Vec<_>>>()?;
            run.record(
                &[(self.name, text.as_bytes())],
                &rows,
                errors.len(),
                errors.is_empty(),
            )
            .write(file)?;
        }
        Ok(())
    }
}

/// A batch input read once: its text, and with `--shard` this shard's part of it and the run record.
#[derive(Debug)]
pub struct BatchInput {
    /// The whole file.
    pub text: String,
    /// This shard's part and record.
    pub shard: Option<(ShardRun, CsvShard)>,
}

impl BatchInput {
    /// Read `path`; with `shard`, select its rows and describe the run as `command` with `settings`.
    pub fn read(
        path: &Path,
        shard: Option<Shard>,
        command: &'static str,
        settings: BTreeMap<String, String>,
    ) -> Result<Self> {
        let text = crate::table::read_input(path)?;
        let shard = shard.map(|s| {
            let csv = s.select_csv(&text);
            let run = ShardRun {
                shard: s,
                command,
                input: Input::file(path, text.as_bytes()),
                settings,
                total_rows: csv.total,
            };
            (run, csv)
        });
        Ok(Self { text, shard })
    }

    /// The text to compute on: this shard's part, or the whole file.
    pub fn rows_text(&self) -> &str {
        match &self.shard {
            Some((_, csv)) => &csv.text,
            None => &self.text,
        }
    }

    /// The record and the selection, for [`TableOutput::write`].
    pub fn record(&self) -> Option<(&ShardRun, &CsvShard)> {
        self.shard.as_ref().map(|(r, c)| (r, c))
    }
}
