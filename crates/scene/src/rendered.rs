//! A scene's outputs as data: the run ([`crate::run`]) and every file it writes, as text or bytes, for
//! the caller to put where it checked they may go.
//!
//! For a scene named `STEM`: `STEM.md` (the [`summary`], and with the free-space panel the summary of
//! the free-space counterpart under `## Free-space counterpart`), `STEM.csv`/`.vtk`/`.png`/`.svg` with a
//! grid (the figure, PNG and SVG from one drawing, beside the free-space counterpart when asked and the
//! scene has a singularity),
//! `STEM.surface.csv/.vtk` and `STEM.points.csv/.vtk` when the scene asks for them. A figure of `n`
//! panels of `p x p` pixels holds [`FIGURE_BYTES_PER_PIXEL`]` * n * p^2` bytes while it is drawn and
//! encoded ([`figure_memory_bytes`]).
//!
//! Tested by: `crates/cli/tests/commands/field.rs` (the files of `janus field` and `janus bem flow`).

use crate::output::{
    figures_png, grid_csv, grid_vtk, points_csv, points_vtk, summary, surface_csv, surface_vtk,
};
use crate::{run, Scene, SceneError, SceneResult};
use janus_plot::{Picture, PlotError};
use thiserror::Error;

/// Bytes per pixel of a figure while it is drawn and encoded, at most: for the PNG the RGB buffer
/// and the encoder's copy (3 + 3); for the SVG the PNG held (3), a heat map's image if sampled per
/// canvas pixel (3), its PNG (3), that PNG in base64 in the document (4) and the finished copy (4).
pub const FIGURE_BYTES_PER_PIXEL: u64 = 17;

/// Bytes of the largest figure of `panels` panels of `panel x panel` pixels.
pub fn figure_memory_bytes(panel: u32, panels: usize) -> u64 {
    let pixels = u64::from(panel) * u64::from(panel) * panels as u64;
    pixels.saturating_mul(FIGURE_BYTES_PER_PIXEL)
}

/// The panels of the widest figure of `scenes`: one per scene with a grid, two with the free-space
/// panel; with `combined`, the figure of every grid scene side by side.
pub fn figure_panels(scenes: &[&Scene], combined: bool) -> usize {
    let grids = scenes.iter().filter(|s| s.grid.is_some());
    let widest = grids
        .clone()
        .map(|s| 1 + usize::from(s.free_space_panel && s.source.distance().is_some()))
        .max()
        .unwrap_or(0);
    widest.max(if combined { grids.count() } else { 0 })
}

/// How a scene's outputs are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    /// PNG panel size in pixels.
    pub panel: u32,
    /// Honour the scene's `outputs.free_space_panel` (false: the scene alone).
    pub free_space_panel: bool,
}

/// A CSV and a VTK file.
#[derive(Debug, Clone, PartialEq)]
pub struct TablePair {
    /// The CSV text.
    pub csv: String,
    /// The VTK legacy text.
    pub vtk: String,
}

/// Every output of one scene.
#[derive(Debug)]
pub struct RenderedScene {
    /// The scene's result.
    pub result: SceneResult,
    /// `STEM.md`.
    pub summary: String,
    /// The grid's CSV and VTK, and its figure (PNG and SVG).
    pub grid: Option<(TablePair, Picture)>,
    /// The surface fields.
    pub surface: Option<TablePair>,
    /// The points.
    pub points: Option<TablePair>,
}

/// A scene that failed to run or to draw.
#[derive(Debug, Error)]
pub enum RenderError {
    /// The run failed.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The figure failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// Run `scene` (and its free-space counterpart if drawn beside it) and make its outputs.
pub fn render(scene: &Scene, options: RenderOptions) -> Result<RenderedScene, RenderError> {
    let result = run(scene)?;
    let mut md = summary(&result);
    let free = if options.free_space_panel
        && scene.free_space_panel
        && scene.source.distance().is_some()
        && scene.grid.is_some()
    {
        let f = run(&scene.free_space_counterpart())?;
        md.push_str("\n\n## Free-space counterpart\n\n");
        md.push_str(&summary(&f));
        Some(f)
    } else {
        None
    };
    let grid = match &result.grid {
        Some(g) => {
            let mut panels = vec![&result];
            panels.extend(&free);
            let png = figures_png(&panels, options.panel)?;
            Some((
                TablePair {
                    csv: grid_csv(g),
                    vtk: grid_vtk(g, &scene.title),
                },
                png,
            ))
        }
        None => None,
    };
    let surface = result.surface.as_ref().map(|s| TablePair {
        csv: surface_csv(s),
        vtk: surface_vtk(s, &scene.title),
    });
    let points = result.points.as_ref().map(|p| TablePair {
        csv: points_csv(p),
        vtk: points_vtk(p, &scene.title),
    });
    Ok(RenderedScene {
        result,
        summary: md,
        grid,
        surface,
        points,
    })
}
