//! Raster images inside a figure: a heat map's cells and the colour bar's gradient, sampled into an
//! RGB image and put on the canvas with the backend's `blit_bitmap`.
//!
//! Two sampling modes ([`RasterMode`]): one image pixel per canvas pixel (the PNG, and any heat map
//! the SVG cannot stretch: uneven edges, or cells outside the axis range), or one image pixel per cell
//! (the SVG: the image is stretched over the cells' rectangle, so a 200 x 200 field is one 200 x 200
//! image, not 40 000 rectangles). Every image's rectangle on the canvas is recorded in order
//! ([`Rasters::placements`]) for the SVG writer ([`crate::svg`]), which sets it on the `<image>`
//! element. Pixels of cells that are NaN or outside the cells are white.
//!
//! Tested by: `crates/plot/src/raster.rs` (`cell_index_finds_the_cell_of_a_value`),
//! `crates/plot/tests/svg.rs` (`a_heat_map_is_one_image_with_vector_axes`).

use crate::color::Rgb;
use crate::error::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;

/// How a raster is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RasterMode {
    /// One image pixel per canvas pixel.
    Pixels,
    /// One image pixel per heat-map cell (256 levels for the colour bar), stretched.
    Cells,
}

/// A rectangle on the canvas, in pixels: top-left corner and size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Placement {
    /// Left edge.
    pub x: i32,
    /// Top edge.
    pub y: i32,
    /// Width.
    pub w: u32,
    /// Height.
    pub h: u32,
}

/// The sampling mode of one rendering and the canvas rectangles of its images, in drawing order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Rasters {
    /// The mode.
    pub mode: RasterMode,
    /// Where every image drawn so far lies on the canvas.
    pub placements: Vec<Placement>,
}

impl Rasters {
    /// No image drawn yet.
    pub fn new(mode: RasterMode) -> Self {
        Self {
            mode,
            placements: Vec::new(),
        }
    }
}

/// An RGB image (rows top to bottom) and the canvas rectangle it covers.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Raster {
    w: u32,
    h: u32,
    rgb: Vec<u8>,
    at: Placement,
}

impl Raster {
    /// The image whose pixel (c, r) is `color(cols[c], rows[r])`, white where either index is `None`
    /// or the colour is `None`; placed at its own size at the origin until [`Raster::placed`].
    pub fn sample(
        cols: &[Option<usize>],
        rows: &[Option<usize>],
        color: impl Fn(usize, usize) -> Option<Rgb>,
    ) -> Self {
        let mut rgb = Vec::with_capacity(cols.len() * rows.len() * 3);
        for r in rows {
            for c in cols {
                let p = match (c, r) {
                    (Some(i), Some(j)) => color(*i, *j).unwrap_or(Rgb::WHITE),
                    _ => Rgb::WHITE,
                };
                rgb.extend_from_slice(&[p.0, p.1, p.2]);
            }
        }
        let (w, h) = (cols.len() as u32, rows.len() as u32);
        Self {
            w,
            h,
            rgb,
            at: Placement { x: 0, y: 0, w, h },
        }
    }

    /// Cover the canvas pixels from `a` (top-left) to `b` (bottom-right), both included.
    pub fn placed(mut self, a: (i32, i32), b: (i32, i32)) -> Self {
        self.at = Placement {
            x: a.0.min(b.0),
            y: a.1.min(b.1),
            w: (b.0 - a.0).unsigned_abs() + 1,
            h: (b.1 - a.1).unsigned_abs() + 1,
        };
        self
    }
}

/// The cell `k` with `edges[k] <= v < edges[k + 1]` of increasing `edges` (`v` at the last edge
/// belongs to the last cell); `None` outside.
pub(crate) fn cell_index(edges: &[f64], v: f64) -> Option<usize> {
    let n = edges.len().checked_sub(1)?;
    if n == 0 || !(v >= edges[0] && v <= edges[n]) {
        return None;
    }
    Some(
        edges
            .partition_point(|&e| e <= v)
            .saturating_sub(1)
            .min(n - 1),
    )
}

/// Draw `image` on `area` (whose canvas origin is `area.get_base_pixel()`) and record its placement.
/// In [`RasterMode::Pixels`] the image is drawn at its own size; in [`RasterMode::Cells`] the SVG
/// writer stretches it to the placement.
pub(crate) fn blit<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    image: Raster,
    rasters: &mut Rasters,
) -> Result<(), PlotError> {
    if image.w == 0 || image.h == 0 {
        return Ok(());
    }
    let base = area.get_base_pixel();
    let pos = (image.at.x - base.0, image.at.y - base.1);
    let (w, h) = (image.w, image.h);
    let element =
        BitMapElement::with_owned_buffer(pos, (w, h), image.rgb).ok_or(PlotError::BadSize {
            width: w,
            height: h,
        })?;
    area.draw(&element)?;
    rasters.placements.push(image.at);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_index_finds_the_cell_of_a_value() {
        let e = [0.0, 1.0, 3.0, 4.0];
        assert_eq!(cell_index(&e, 0.0), Some(0));
        assert_eq!(cell_index(&e, 0.999), Some(0));
        assert_eq!(cell_index(&e, 1.0), Some(1));
        assert_eq!(cell_index(&e, 3.5), Some(2));
        assert_eq!(cell_index(&e, 4.0), Some(2));
        assert_eq!(cell_index(&e, -0.1), None);
        assert_eq!(cell_index(&e, 4.1), None);
        assert_eq!(cell_index(&e, f64::NAN), None);
        assert_eq!(cell_index(&[1.0], 1.0), None);
    }
}
