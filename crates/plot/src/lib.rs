//! # janus-plot: small plotting helpers, PNG and SVG, with no system libraries
//!
//! A thin layer over [`plotters`]: one drawing code for two backends, the bitmap one (PNG, encoded
//! with the pure-Rust `png` crate) and the SVG one (axes, text, lines, arrows and markers as vector
//! elements; heat maps and the colour bar's gradient as embedded PNG images stretched over their
//! rectangle, one image pixel per cell, so a 200 x 200 field is one image and about 60 kB of SVG).
//! Text is drawn with DejaVu Sans (in `fonts/`, with its Bitstream Vera / public-domain licence
//! beside it), embedded with `include_bytes!` and registered with plotters' `ab_glyph` renderer, so
//! nothing is read from the system's font directories; the SVG names the family `sans-serif`.
//!
//! The model is one [`Figure`] (title, axis labels, linear or log axes, a list of [`Layer`]s) rendered
//! in memory:
//!
//! - [`render`]`(&Figure, width, height) -> Result<Picture, PlotError>`: one panel as PNG bytes and an
//!   SVG document ([`Picture`]); [`render_png`] and [`render_svg`] give one of them;
//! - [`render_panels`]`(&[Figure], cols, panel_width, panel_height)`: several panels on a grid (and
//!   [`render_panels_png`], [`render_panels_svg`]);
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
//! Ranges default to the data's bounding box exactly (the frame never runs past the data); with
//! [`Figure::equal_aspect`] the plot is shrunk, centred, until one data unit has the same length on
//! both axes. The labels of a linear axis share the precision its tick step needs; the tick-label
//! areas and the colour bar are as wide as their widest label, so no label is cut. Heat-map values
//! are row-major, `ny` rows of `nx` cells, row `j` between `y_edges[j]` and `y_edges[j + 1]`; NaN cells
//! are left white.
//!
//! Source layout (private modules, everything public is re-exported here): `figure` (the model),
//! `axis` (axes, ranges, ticks), `color` (colours and colour maps), `render` (PNG and SVG output),
//! `draw` (one figure on a drawing area of either backend), `raster` (heat-map and colour-bar
//! images), `svg` (finishing the SVG document), `font` (the embedded font), `error`.
//!
//! Tested by: `crates/plot/src/render.rs` (`renders_png_with_all_layers`; `bad_inputs_are_errors`),
//! `crates/plot/tests/svg.rs` (`a_heat_map_is_one_image_with_vector_axes`,
//! `every_label_is_complete_and_inside_the_canvas`, `the_frame_is_the_data_extent`).

mod axis;
mod color;
mod draw;
mod error;
mod figure;
mod font;
mod raster;
mod render;
mod svg;

pub use axis::Axis;
pub use color::{palette, ColorMap, Rgb};
pub use error::PlotError;
pub use figure::{line_plot, scatter_plot, Arrow, Figure, Layer, Marker};
pub use render::{
    render, render_panels, render_panels_png, render_panels_svg, render_png, render_svg, write_png,
    Picture,
};
