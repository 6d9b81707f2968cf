//! Typed errors of the plotting crate.

use thiserror::Error;

/// What can go wrong when plotting.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlotError {
    /// The embedded font could not be parsed or registered.
    #[error("the embedded font could not be registered")]
    Font,
    /// Nothing to draw, or a range is empty or not finite.
    #[error("bad range on the {axis} axis: [{lo}, {hi}]")]
    BadRange {
        /// "x" or "y".
        axis: &'static str,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// Width, height or column count of zero.
    #[error("bad image size {width} x {height}")]
    BadSize {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// A heat map whose values do not match its edges.
    #[error("heat map has {values} values but {nx} x {ny} cells")]
    HeatMapShape {
        /// Number of values given.
        values: usize,
        /// Cells along x.
        nx: usize,
        /// Cells along y.
        ny: usize,
    },
    /// The plotters backend failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
    /// Writing the file failed.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        message: String,
    },
}

/// A plotters backend error as [`PlotError::Draw`].
pub(crate) fn draw_err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError::Draw(format!("{e:?}"))
}
