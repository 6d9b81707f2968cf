//! `janus dynamics diagram`: the fixed-point state diagram over (alpha, beta)
//! ([`janus_dynamics::DiagramGrid`]). `--shard K/N` computes the grid cells i (0-based, betas outer,
//! alphas inner) with i % N == K - 1 ([`janus_dynamics::diagram_cells`]) and writes `diagram.csv` and
//! `shard.json` (no picture: `janus merge` draws `diagram.png` and `diagram.svg` from the merged cells,
//! [`diagram_png_from_csv`]). Each cell is the same computation as in the whole grid, so the merged
//! files equal the unsharded ones byte for byte.

use crate::args::{help, MemoryLimit, OutputFolder, ShardArg, TimeLimit};
use crate::shard::{Input, ShardRun, RECORD_FILE};
use anyhow::{bail, Result};
use clap::Args;
use janus_dynamics::{
    diagram_cells, diagram_csv, diagram_memory_bytes, state_diagram, DiagramGrid,
    SECONDS_PER_DIAGRAM_CELL,
};
use std::collections::BTreeMap;
use std::process::ExitCode;

/// `diagram` arguments.
#[derive(Debug, Args)]
pub struct DiagramArgs {
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, help = help::CHI)]
    chi: f64,
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true, help = help::U0)]
    u0: f64,
    /// alpha range (two values: the diagram's first axis; alpha as for the other commands).
    #[arg(long, num_args = 2, default_values_t = [-20.0, 20.0], allow_negative_numbers = true)]
    alpha: Vec<f64>,
    /// beta range (two values: the diagram's second axis).
    #[arg(long, num_args = 2, default_values_t = [-20.0, 20.0], allow_negative_numbers = true)]
    beta: Vec<f64>,
    /// Grid points per axis.
    #[arg(long, default_value_t = 21)]
    n: usize,
    /// Smallest R searched.
    #[arg(long, default_value_t = 1.01)]
    r_min: f64,
    /// Largest R searched.
    #[arg(long, default_value_t = 100.0)]
    r_max: f64,
    #[command(flatten)]
    time: TimeLimit,
    #[command(flatten)]
    memory: MemoryLimit,
    #[command(flatten)]
    out: OutputFolder,
    #[command(flatten)]
    shard: ShardArg,
}

/// The picture (PNG and SVG) of a merged diagram, from its `diagram.csv` and the shards' settings
/// ([`janus_dynamics::diagram_png_from_csv`]).
pub fn diagram_png_from_csv(
    csv: &str,
    s: &BTreeMap<String, String>,
) -> Result<janus_plot::Picture> {
    Ok(janus_dynamics::diagram_png_from_csv(csv, s)?)
}

/// Run `janus dynamics diagram`.
pub fn run(a: DiagramArgs) -> Result<ExitCode> {
    if a.n < 2 {
        bail!("--n must be at least 2, got {}", a.n);
    }
    let total = a.n.saturating_mul(a.n);
    let shard = a.shard.shard;
    // This shard's cells, counted without listing them.
    let count = shard.map_or(total, |s| total / s.n + usize::from(total % s.n >= s.k));
    let what = format!(
        "state diagram --n {}: {} x {}{}",
        a.n,
        a.n,
        a.n,
        shard.map_or(String::new(), |s| format!(" (shard {s}: {count} cells)"))
    );
    // Two independent limits: a generous time limit does not lift the memory one.
    a.time
        .check(&what, count as f64, SECONDS_PER_DIAGRAM_CELL)?;
    a.memory.check(&what, diagram_memory_bytes(count as u64))?;
    let grid = DiagramGrid {
        chi: a.chi,
        u0: a.u0,
        alpha: (a.alpha[0], a.alpha[1]),
        beta: (a.beta[0], a.beta[1]),
        n: a.n,
        r: (a.r_min, a.r_max),
    };
    let opts = grid.options()?;
    let Some(shard) = shard else {
        let [csv, png, svg] = a.out.files(["diagram.csv", "diagram.png", "diagram.svg"])?;
        let cells = state_diagram(&opts)?;
        csv.write(diagram_csv(&cells).as_bytes())?;
        let pic = grid.png(&cells)?;
        png.write(&pic.png)?;
        svg.write(pic.svg.as_bytes())?;
        let dir = a.out.out.display();
        outln!("{} grid points written to {dir}", cells.len());
        return Ok(ExitCode::SUCCESS);
    };
    let [csv, manifest] = a.out.files(["diagram.csv", RECORD_FILE])?;
    let run = ShardRun {
        shard,
        command: "dynamics diagram",
        input: Input::matrix("uniform alpha x beta grid"),
        settings: grid.settings(),
        total_rows: total,
    };
    let rows: Vec<usize> = shard.rows(total).collect();
    let cells = diagram_cells(&opts, &rows)?;
    let table = diagram_csv(&cells);
    csv.write(table.as_bytes())?;
    run.record(&[("diagram.csv", table.as_bytes())], &rows, 0, true)
        .write(&manifest)?;
    outln!(
        "{} of {total} grid points (shard {shard}) written to {}",
        cells.len(),
        a.out.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
