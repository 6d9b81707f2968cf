//! `janus validate`: the main job. Runs the case matrix (the embedded default, or `--cases FILE`),
//! prints the comparison table, optionally writes CSV and JSON, and exits 1 on any disagreement.

use crate::output::write_atomic;
use anyhow::{Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use janus_validate::{default_cases, parse_cases, report, run_cases, Verdict};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of the validation run.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// A case matrix (CSV: name,chi,beta,alpha,u0,r,theta); default: the embedded matrix.
    #[arg(long)]
    pub cases: Option<PathBuf>,
    /// Write results.csv and results.json into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
}

/// Run the validation.
pub fn run(args: ValidateArgs) -> Result<ExitCode> {
    let cases = match &args.cases {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            parse_cases(&text).with_context(|| format!("in {}", path.display()))?
        }
        None => default_cases(),
    };
    let start = Instant::now();
    let bar = ProgressBar::new(cases.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases  {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let results = run_cases(&cases, || bar.inc(1));
    bar.finish_and_clear();
    let mut ok = Vec::new();
    let mut failed = 0usize;
    for r in results {
        match r {
            Ok(r) => ok.push(r),
            Err(e) => {
                eprintln!("error: {e}");
                failed += 1;
            }
        }
    }
    print!("{}", report::text_table(&ok));
    let elapsed = start.elapsed().as_secs_f64();
    println!("wall time {elapsed:.1} s");
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        write_atomic(
            &dir.join("results.csv"),
            report::csv(&ok).as_bytes(),
            args.force,
        )?;
        let json = serde_json::json!({
            "version": env!("CARGO_PKG_VERSION"),
            "matrix": args.cases.as_ref().map(|p| p.display().to_string()).unwrap_or_else(|| "default (embedded, version 1)".into()),
            "series": {"formula": "corrected", "tolerance": 1e-12},
            "wall_time_s": elapsed,
            "results": ok,
        });
        write_atomic(
            &dir.join("results.json"),
            serde_json::to_string_pretty(&json)?.as_bytes(),
            args.force,
        )?;
    }
    let disagree = ok.iter().filter(|r| r.verdict == Verdict::Disagree).count();
    Ok(if disagree == 0 && failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
