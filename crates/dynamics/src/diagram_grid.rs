//! The uniform state diagram as `janus dynamics diagram` runs it: a [`DiagramGrid`] (an n x n grid
//! over alpha x beta ranges, both ends included, and the search's R range) with its options
//! ([`DiagramOptions::uniform`], every argument checked), its settings as a shard records them (every
//! float in Rust's round-trip form, so the merged record draws the same picture), any subset of its
//! cells by row index ([`diagram_cells`]: cell i is (alphas[i % n], betas[i / n]), each computed as a
//! one-cell diagram, exactly as in the whole grid) and its picture ([`diagram_png`]: the three
//! panels of Fig. 3, 560 x 520 each, the axes one unit beyond the ranges).
//!
//! Cost: a cell is one fixed-point search with the series, about 0.03 s on one core
//! ([`SECONDS_PER_DIAGRAM_CELL`]); memory per cell [`crate::diagram_memory_bytes`].
//!
//! Tested by: `crates/dynamics/tests/commands/mod.rs` (`diagram_cells_by_row_equal_the_whole_grid`,
//! `a_diagram_csv_reads_back_to_its_classes_and_draws_the_same_picture`).

use crate::diagram::{state_diagram, DiagramCell, DiagramOptions};
use crate::error::DynamicsError;
use crate::figures::diagram_figures;
use janus_plot::{Picture, PlotError};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// Seconds per state-diagram cell (a fixed-point search with the series; measured about 0.03 s).
pub const SECONDS_PER_DIAGRAM_CELL: f64 = 0.03;

/// An n x n state diagram over alpha x beta (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiagramGrid {
    /// Janus balance.
    pub chi: f64,
    /// Characteristic velocity.
    pub u0: f64,
    /// The alpha range (the diagram's first axis).
    pub alpha: (f64, f64),
    /// The beta range (the second axis).
    pub beta: (f64, f64),
    /// Grid points per axis.
    pub n: usize,
    /// The R range of the fixed-point search.
    pub r: (f64, f64),
}

impl DiagramGrid {
    /// The diagram's options ([`DiagramOptions::uniform`]: every argument checked).
    pub fn options(&self) -> Result<DiagramOptions, DynamicsError> {
        DiagramOptions::uniform(self.chi, self.u0, self.alpha, self.beta, self.n, self.r)
    }

    /// The settings of the grid as a shard records them: `chi`, `u0`, `alpha_min`, `alpha_max`,
    /// `beta_min`, `beta_max`, `n`, `r_min`, `r_max`, every float in Rust's round-trip form.
    pub fn settings(&self) -> BTreeMap<String, String> {
        [
            ("chi", self.chi.to_string()),
            ("u0", self.u0.to_string()),
            ("alpha_min", self.alpha.0.to_string()),
            ("alpha_max", self.alpha.1.to_string()),
            ("beta_min", self.beta.0.to_string()),
            ("beta_max", self.beta.1.to_string()),
            ("n", self.n.to_string()),
            ("r_min", self.r.0.to_string()),
            ("r_max", self.r.1.to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }

    /// The picture of `cells` on this grid, PNG and SVG ([`diagram_png`]).
    pub fn png(&self, cells: &[DiagramCell]) -> Result<Picture, PlotError> {
        diagram_png(cells, self.n, self.chi, self.u0, self.alpha, self.beta)
    }
}

/// The cells `rows` (indices into the grid of `opts`, betas outer, alphas inner) in that order, in
/// parallel, each the one-cell diagram of its (alpha, beta): the same numbers as in the whole grid.
/// A row beyond the grid is [`DynamicsError::OutOfRange`] naming `row`.
pub fn diagram_cells(
    opts: &DiagramOptions,
    rows: &[usize],
) -> Result<Vec<DiagramCell>, DynamicsError> {
    let n = opts.alphas.len();
    let total = n.saturating_mul(opts.betas.len());
    if let Some(&i) = rows.iter().find(|&&i| i >= total) {
        return Err(DynamicsError::OutOfRange {
            name: "row",
            value: i as f64,
            requirement: "must index a cell of the grid (below alphas x betas)",
        });
    }
    let cells: Vec<Vec<DiagramCell>> = rows
        .par_iter()
        .map(|&i| {
            state_diagram(&DiagramOptions {
                alphas: vec![opts.alphas[i % n]],
                betas: vec![opts.betas[i / n]],
                ..opts.clone()
            })
        })
        .collect::<Result<_, _>>()?;
    Ok(cells.into_iter().flatten().collect())
}

/// The picture of a state diagram: the three panels of `cells` on an `n` x `n` grid over the `alpha`
/// and `beta` ranges, titled `chi=.. U0=..`, each axis one unit beyond its range; PNG and SVG.
pub fn diagram_png(
    cells: &[DiagramCell],
    n: usize,
    chi: f64,
    u0: f64,
    alpha: (f64, f64),
    beta: (f64, f64),
) -> Result<Picture, PlotError> {
    let mut figs = diagram_figures(cells, n, &format!("chi={chi} U0={u0}"));
    for f in &mut figs {
        f.x.range = Some((alpha.0 - 1.0, alpha.1 + 1.0));
        f.y.range = Some((beta.0 - 1.0, beta.1 + 1.0));
    }
    janus_plot::render_panels(&figs, 3, 560, 520)
}
