//! `janus merge PART... --out DIR`: join the N shard folders of a `--shard K/N` run into the outputs
//! of the unsharded run (docs/sweeps.md; the record, the checks and the joining are
//! [`crate::shard`]).
//!
//! Every record and every file is read and verified, and every output joined, before `--out` is
//! created: a refused merge writes nothing. The outputs are the record's files (a CSV joined by row,
//! `results.json` of `validate` by element) and, for `dynamics diagram`, `diagram.png` and `diagram.svg` drawn again
//! from the merged `diagram.csv`. The merge exits 1 when any shard exited 1 (failed rows, a
//! disagreement), as the unsharded run would.
//!
//! Tested by: `crates/cli/tests/commands/shard.rs`.

use crate::args::{MemoryLimit, OutputFolder};
use crate::shard::join::{merge_csv, merge_results_json};
use crate::shard::set::{check_set, Part};
use anyhow::{bail, Context, Result};
use clap::Args;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `janus merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard folders (each written by a `--shard K/N` run, with its shard.json), in any order.
    #[arg(required = true, value_name = "PART")]
    pub parts: Vec<PathBuf>,
    /// The merged outputs: the files of the unsharded run.
    #[command(flatten)]
    pub out: OutputFolder,
    #[command(flatten)]
    pub memory: MemoryLimit,
}

/// Run `janus merge`.
pub fn run(args: MergeArgs) -> Result<ExitCode> {
    let parts = args
        .parts
        .iter()
        .map(|d| Part::read(d))
        .collect::<Result<Vec<_>>>()?;
    let mut parts = check_set(parts, &args.memory)?;
    if let Ok(out) = args.out.out.canonicalize() {
        if let Some(p) = parts
            .iter()
            .find(|p| p.dir.canonicalize().is_ok_and(|d| d == out))
        {
            bail!(
                "--out {} is the shard folder {}; merge into another folder",
                args.out.out.display(),
                p.name()
            );
        }
    }
    for p in &mut parts {
        p.load()?;
    }
    let m0 = parts[0].record.clone();
    let mut outputs: Vec<(String, Vec<u8>)> = Vec::new();
    for f in &m0.files {
        let text = if f.name.ends_with(".csv") {
            merge_csv(&parts, &f.name)?
        } else if f.name == "results.json" {
            merge_results_json(&parts, &f.name)?
        } else {
            bail!("{}: cannot merge the file {}", parts[0].name(), f.name);
        };
        outputs.push((f.name.clone(), text.into_bytes()));
    }
    if m0.command == "dynamics diagram" {
        let csv = outputs
            .iter()
            .find(|(n, _)| n == "diagram.csv")
            .and_then(|(_, t)| std::str::from_utf8(t).ok())
            .context("the diagram shards lack diagram.csv")?;
        let pic = crate::commands::dynamics::diagram_png_from_csv(csv, &m0.settings)?;
        outputs.push(("diagram.png".into(), pic.png));
        outputs.push(("diagram.svg".into(), pic.svg.into_bytes()));
    }
    let dir = args.out.create()?;
    let files = dir.files(outputs.iter().map(|(n, _)| n.as_str()))?;
    for (file, (_, bytes)) in files.iter().zip(&outputs) {
        file.write(bytes)?;
    }
    let rows: usize = parts.iter().map(|p| p.record.rows_written()).sum();
    outln!(
        "merged {} shards of `{}` ({} rows, {rows} written) into {}",
        m0.shards,
        m0.command,
        m0.total_rows,
        args.out.out.display()
    );
    if let Some(c) = sum_counts(&parts) {
        outln!(
            "{}",
            janus_validate::report::Counts {
                agree: c[0],
                disagree: c[1],
                unresolved: c[2],
                invalid: c[3],
            }
        );
    }
    let threads: BTreeSet<usize> = parts.iter().map(|p| p.record.threads).collect();
    if threads.len() > 1 {
        eprintln!(
            "warning: the shards ran with different thread counts ({}): values from the BEM's \
             dense solves may differ from a single run in their last digits (set RAYON_NUM_THREADS)",
            threads
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let mut status = ExitCode::SUCCESS;
    for p in &parts {
        let m = &p.record;
        if m.exit_status != 0 {
            eprintln!(
                "shard {}/{} ({}) exited {} ({} failed rows; see its log)",
                m.shard,
                m.shards,
                p.name(),
                m.exit_status,
                m.failed_rows
            );
            status = ExitCode::from(1);
        }
    }
    Ok(status)
}

/// The validate counts summed over the shards, if they have them.
fn sum_counts(parts: &[Part]) -> Option<[usize; 4]> {
    parts.iter().try_fold([0; 4], |mut acc, p| {
        let c = p.record.counts?;
        for (a, b) in acc.iter_mut().zip(c) {
            *a += b;
        }
        Some(acc)
    })
}
