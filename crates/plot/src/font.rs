//! The embedded font: DejaVu Sans (in `fonts/`, with its licence beside it), registered once with
//! plotters' `ab_glyph` renderer under [`FAMILY`], so nothing is read from the system's font
//! directories.

use crate::error::PlotError;
use plotters::style::FontStyle;
use std::sync::OnceLock;

/// The embedded font (DejaVu Sans 2.37).
static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
pub(crate) const FAMILY: &str = "sans-serif";

/// Register [`FONT`] under [`FAMILY`] (once per process).
pub(crate) fn register_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}
