//! `janus validate`: the main job. Runs the case matrix (the embedded default, or `--cases FILE`),
//! prints the comparison table, optionally writes CSV and JSON, and exits 1 on any disagreement.
//!
//! `--shard K/N` runs the cases i (0-based, matrix order) with i % N == K - 1 and writes
//! `results.csv`, `results.json` and `shard.json` into `--out`; `janus merge` joins the shards
//! ([`super::merge`]). A case's results do not depend on which other cases ran, except the timing
//! fields.

use crate::args::{MemoryLimit, ShardArg};
use crate::output::{OutputDir, OutputFile};
use crate::shard::{settings, Input, ShardRun, RECORD_FILE};
use anyhow::{Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use janus_particle::batch::{laplace_bytes, p2_dofs};
use janus_particle::MeshSpec;
use janus_validate::{
    default_cases, full_cases, parse_cases, report, run_bem, run_cases, BemMethod, BemPlan, Verdict,
};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of the validation run.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// A case matrix (CSV: name,chi,beta,alpha,u0,r,theta); default: the embedded matrix.
    #[arg(long, conflicts_with = "full")]
    pub cases: Option<PathBuf>,
    /// Run the long embedded matrix (540 scenes) instead of the default one.
    #[arg(long)]
    pub full: bool,
    /// Skip the BEM column (series against the reference quadrature only).
    #[arg(long)]
    pub no_bem: bool,
    /// The BEM that judges the series: `axisymmetric` (default: the adjoint route on three cuts of the
    /// meridian, the rim resolved; 1e-11) or `mesh` (the 3D curved-P2 Laplace BEM with Eq. 3 on three
    /// mesh levels).
    #[arg(long, value_enum, default_value_t = BemMethodArg::Axisymmetric)]
    pub bem_method: BemMethodArg,
    /// `--bem-method mesh`: coarsest BEM mesh level of the three (each further level halves the edge;
    /// default 1).
    #[arg(long)]
    pub bem_level: Option<u32>,
    #[command(flatten)]
    pub memory: MemoryLimit,
    /// Write results.csv and results.json into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub shard: ShardArg,
}

/// The BEM of the validation's BEM column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BemMethodArg {
    /// The axisymmetric adjoint route (the rim resolved on the meridian).
    Axisymmetric,
    /// The 3D curved-P2 Laplace BEM on three mesh levels.
    Mesh,
}

/// `DIR/results.csv`, `DIR/results.json` and with a shard `DIR/shard.json`, the folder created and
/// the paths checked before any work.
fn output_files(
    dir: &std::path::Path,
    force: bool,
    shard: bool,
) -> Result<([OutputFile; 2], Option<OutputFile>)> {
    let dir = OutputDir::create(dir, force)?;
    let [csv, json] = ["results.csv", "results.json"].map(|n| dir.file(n));
    let manifest = shard.then(|| dir.file(RECORD_FILE)).transpose()?;
    Ok(([csv?, json?], manifest))
}

/// Refuse a BEM ladder whose three factored meshes (held at once per balance) exceed the memory
/// limit: the unknowns are counted on the flat mesh of the coarsest level and multiplied by 4 per
/// further level (each halves the edge).
fn check_bem_memory(level: u32, memory: &MemoryLimit) -> Result<()> {
    let coarse = p2_dofs(0.0, &MeshSpec::new(level))?;
    let estimate = (0..3)
        .map(|k| laplace_bytes(coarse.saturating_mul(1 << (2 * k))))
        .fold(0u64, u64::saturating_add);
    memory.check(
        &format!(
            "--bem-level {level} (the dense BEM matrices of levels {level}, {}, {})",
            level + 1,
            level + 2
        ),
        estimate,
    )
}

/// Run the validation.
pub fn run(args: ValidateArgs) -> Result<ExitCode> {
    let method = match args.bem_method {
        BemMethodArg::Axisymmetric => BemMethod::Axisymmetric,
        BemMethodArg::Mesh => BemMethod::Mesh,
    };
    if method == BemMethod::Axisymmetric && args.bem_level.is_some() {
        anyhow::bail!("--bem-level sets the meshes of --bem-method mesh; the default axisymmetric method has none");
    }
    let bem_level = args.bem_level.unwrap_or(1);
    if !args.no_bem && method == BemMethod::Mesh {
        check_bem_memory(bem_level, &args.memory)?;
    }
    let (cases, input) = match &args.cases {
        Some(path) => {
            let text = crate::table::read_input(path)?;
            let cases = parse_cases(&text).with_context(|| format!("in {}", path.display()))?;
            (cases, Input::file(path, text.as_bytes()))
        }
        None if args.full => (full_cases(), Input::matrix("full")),
        None => (default_cases(), Input::matrix("default")),
    };
    // The folder is made once every argument and the input are checked.
    let outputs = args
        .out
        .as_deref()
        .map(|dir| output_files(dir, args.force, args.shard.shard.is_some()))
        .transpose()?;
    let shard = args.shard.shard.map(|shard| ShardRun {
        shard,
        command: "validate",
        input,
        settings: settings([
            ("no_bem", args.no_bem.to_string()),
            ("bem_method", format!("{:?}", args.bem_method)),
            ("bem_level", bem_level.to_string()),
        ]),
        total_rows: cases.len(),
    });
    // The matrix rows this run computes: all, or the shard's.
    let (rows, cases): (Vec<usize>, Vec<_>) = match &shard {
        Some(run) => run.shard.select(cases).into_iter().unzip(),
        None => cases.into_iter().enumerate().unzip(),
    };
    let rows_run = cases.len();
    let start = Instant::now();
    let bar = ProgressBar::new(cases.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases  {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let results = run_cases(&cases, || bar.inc(1));
    bar.finish_and_clear();
    let series_s = start.elapsed().as_secs_f64();
    let mut ok = Vec::new();
    let mut ok_rows = Vec::new();
    let mut failed = 0usize;
    for (r, row) in results.into_iter().zip(rows) {
        match r {
            Ok(r) => {
                ok.push(r);
                ok_rows.push(row);
            }
            Err(e) => {
                eprintln!("error: {e}");
                failed += 1;
            }
        }
    }
    // Cases rejected before any comparison: counted as invalid in the table's count line.
    let invalid = failed;
    let plan = BemPlan {
        method,
        level: bem_level,
        near_level: bem_level,
    };
    if !args.no_bem {
        let bem_cases: Vec<_> = ok.iter().map(|r| r.case.clone()).collect();
        let sides: Vec<_> = ok.iter().map(|r| r.series_side()).collect();
        let bar = ProgressBar::new(bem_cases.len() as u64);
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} BEM scenes  {elapsed}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        let bem = run_bem(&bem_cases, &sides, plan, || bar.inc(1));
        bar.finish_and_clear();
        for (r, b) in ok.iter_mut().zip(bem) {
            match b {
                Ok(b) => r.bem = Some(b),
                Err(e) => {
                    eprintln!("error: case `{}`: {e}", r.case.name);
                    failed += 1;
                }
            }
        }
    }
    out!("{}", report::text_table_with_invalid(&ok, invalid));
    let elapsed = start.elapsed().as_secs_f64();
    outln!(
        "wall time {elapsed:.1} s (series and reference {series_s:.1} s, BEM {:.1} s)",
        elapsed - series_s
    );
    if let Some(run) = &shard {
        outln!(
            "shard {}: {} of the matrix's {} cases (janus merge joins the shards)",
            run.shard,
            rows_run,
            run.total_rows
        );
    }
    let disagree = ok
        .iter()
        .filter(|r| r.overall() == Verdict::Disagree)
        .count();
    let passed = disagree == 0 && failed == 0;
    if let Some(([csv, json_file], manifest)) = &outputs {
        let table = report::csv(&ok);
        csv.write(table.as_bytes())?;
        let json = serde_json::json!({
            "version": env!("CARGO_PKG_VERSION"),
            "matrix": args.cases.as_ref().map(|p| p.display().to_string()).unwrap_or_else(|| {
                if args.full { "full (embedded, version 1)" } else { "default (embedded, version 1)" }.into()
            }),
            "series": {"formula": "corrected", "tolerance": 1e-12},
            "bem": if args.no_bem { serde_json::Value::Null } else if method == BemMethod::Axisymmetric { serde_json::json!({
                "method": "axisymmetric Laplace BEM (graded Gauss panels on the meridian, modes 0 and 1) + reciprocal theorem (Eq. 3) in adjoint form",
                "cuts": ["order 8, 5 rim layers", "order 12, 8 rim layers", "order 16, 11 rim layers"],
            })} else { serde_json::json!({
                "method": "Laplace BEM (curved P2, collocation, Janus-conforming sphere) + reciprocal theorem (Eq. 3)",
                "levels": [plan.level, plan.level + 1, plan.level + 2],
                "near_contact_below": janus_validate::bem_check::NEAR_CONTACT,
            })},
            "wall_time_s": elapsed,
            "results": ok,
        });
        let json = serde_json::to_string_pretty(&json)?;
        json_file.write(json.as_bytes())?;
        if let (Some(file), Some(run)) = (manifest, &shard) {
            let c = report::Counts::of(&ok, invalid);
            let files = [
                ("results.csv", table.as_bytes()),
                ("results.json", json.as_bytes()),
            ];
            let mut m = run.record(&files, &ok_rows, failed, passed);
            m.counts = Some([c.agree, c.disagree, c.unresolved, c.invalid]);
            m.write(file)?;
        }
    }
    Ok(if passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bem_ladder_beyond_the_memory_limit_is_refused() {
        let t0 = std::time::Instant::now();
        let e = check_bem_memory(6, &MemoryLimit::default()).unwrap_err();
        assert!(e.to_string().contains("--max-memory"), "{e}");
        assert!(t0.elapsed().as_secs_f64() < 30.0);
        check_bem_memory(1, &MemoryLimit::default()).unwrap();
    }
}
