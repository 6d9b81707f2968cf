//! # janus-plot: small PNG plotting helpers with no system libraries
//!
//! A thin layer over [`plotters`]' bitmap backend. Text is drawn with DejaVu Sans (in `fonts/`, with its
//! Bitstream Vera / public-domain licence beside it), embedded with `include_bytes!` and registered with
//! plotters' `ab_glyph` renderer, so nothing is read from the system's font directories; PNG bytes are
//! encoded with the pure-Rust `png` crate.
//!
//! The model is one [`Figure`] (title, axis labels, linear or log axes, a list of [`Layer`]s) rendered to
//! PNG bytes in memory:
//!
//! - [`render_png`]`(&Figure, width, height) -> Result<Vec<u8>, PlotError>`: one panel;
//! - [`render_panels_png`]`(&[Figure], cols, panel_width, panel_height)`: several panels on a grid;
//! - [`write_png`]`(&Figure, path, width, height)`: render and write (no atomic rename, no overwrite
//!   check: the CLI uses its own `write_atomic` on the bytes instead);
//! - layers: [`Layer::Line`] (polyline), [`Layer::Markers`] (scatter with [`Marker`] shapes),
//!   [`Layer::Arrows`] (direction fields, orientation arrows), [`Layer::HeatMap`] (cells coloured by a
//!   [`ColorMap`], with a colour bar), [`Layer::Text`];
//! - helpers: [`line_plot`] and [`scatter_plot`] build a [`Figure`] from `(label, points)` pairs;
//!   [`palette`] gives distinguishable categorical colours; [`ColorMap::map`] maps a value in [0, 1].
//!
//! Conventions: data coordinates everywhere (arrows too: an arrow goes from `(x, y)` to
//! `(x + dx, y + dy)` in data units, transformed with the axes, so on a log axis a data-space offset is
//! drawn as the corresponding log-space offset). A log axis ([`Axis::log`]) is drawn by plotting
//! log10 of the data on a linear axis with labels `10^v`; non-positive values on a log axis are dropped.
//! Ranges default to the data's bounding box with 3 % padding. Heat-map values are row-major, `ny` rows
//! of `nx` cells, row `j` between `y_edges[j]` and `y_edges[j + 1]`; NaN cells are left blank.
//!
//! Source layout (private modules, everything public is re-exported here): `figure` (the model),
//! `axis` (axes, ranges, ticks), `color` (colours and colour maps), `render` (PNG output), `draw`
//! (one figure on a drawing area), `font` (the embedded font), `error`.
//!
//! Tested by: `crates/plot/src/render.rs` (`renders_png_with_all_layers`; `bad_inputs_are_errors`).

mod axis;
mod color;
mod draw;
mod error;
mod figure;
mod font;
mod render;

pub use axis::Axis;
pub use color::{palette, ColorMap, Rgb};
pub use error::PlotError;
pub use figure::{line_plot, scatter_plot, Arrow, Figure, Layer, Marker};
pub use render::{render_panels_png, render_png, write_png};
