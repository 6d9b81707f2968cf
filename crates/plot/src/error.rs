//! Typed errors of the plotting crate.

use plotters::drawing::DrawingAreaErrorKind;
use thiserror::Error;

/// What can go wrong when plotting.
#[derive(Debug, Error)]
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
    /// The plotters backend (bitmap or SVG) failed; its message.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The SVG backend wrote another number of `<image>` elements than rasters were drawn.
    #[error("the SVG holds {found} images but {drawn} rasters were drawn")]
    SvgImages {
        /// `<image>` elements in the document.
        found: usize,
        /// Rasters drawn.
        drawn: usize,
    },
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(#[from] png::EncodingError),
    /// Writing the file failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The path.
        path: std::path::PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Draw(e.to_string())
    }
}
