//! Rendering: figures (one panel or a grid of panels) drawn by one drawing code ([`crate::draw`]) on
//! two plotters backends: the bitmap one, encoded as PNG with the pure-Rust `png` crate, and the SVG
//! one (vector axes, text, lines and markers; heat maps and the colour bar as embedded PNG images,
//! [`crate::svg`]). [`render`] and [`render_panels`] give both as a [`Picture`]; [`write_png`] also
//! writes the PNG file.

use crate::draw::draw_figure;
use crate::error::PlotError;
use crate::figure::Figure;
use crate::font::register_font;
use crate::raster::{RasterMode, Rasters};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_svg::SVGBackend;
use std::path::Path;

/// One figure in both formats, drawn by the same code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Picture {
    /// The PNG bytes.
    pub png: Vec<u8>,
    /// The SVG document.
    pub svg: String,
}

/// Render one figure to PNG bytes.
pub fn render_png(fig: &Figure, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    render_panels_png(std::slice::from_ref(fig), 1, width, height)
}

/// Render one figure to an SVG document.
pub fn render_svg(fig: &Figure, width: u32, height: u32) -> Result<String, PlotError> {
    render_panels_svg(std::slice::from_ref(fig), 1, width, height)
}

/// Render one figure as PNG and SVG.
pub fn render(fig: &Figure, width: u32, height: u32) -> Result<Picture, PlotError> {
    render_panels(std::slice::from_ref(fig), 1, width, height)
}

/// Render several figures as PNG and SVG ([`render_panels_png`], [`render_panels_svg`]).
pub fn render_panels(
    figs: &[Figure],
    cols: usize,
    panel_width: u32,
    panel_height: u32,
) -> Result<Picture, PlotError> {
    Ok(Picture {
        png: render_panels_png(figs, cols, panel_width, panel_height)?,
        svg: render_panels_svg(figs, cols, panel_width, panel_height)?,
    })
}

/// The canvas size of `figs` on a grid of `cols` columns of `panel_width` x `panel_height` panels,
/// after checking the sizes (at least 100 pixels, at least one figure and one column).
fn canvas(
    figs: &[Figure],
    cols: usize,
    panel_width: u32,
    panel_height: u32,
) -> Result<(usize, u32, u32), PlotError> {
    if figs.is_empty() || cols == 0 || panel_width < 100 || panel_height < 100 {
        return Err(PlotError::BadSize {
            width: panel_width,
            height: panel_height,
        });
    }
    register_font()?;
    let rows = figs.len().div_ceil(cols);
    Ok((rows, panel_width * cols as u32, panel_height * rows as u32))
}

/// Draw `figs` row by row on the panels of `root`.
fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figs: &[Figure],
    (rows, cols): (usize, usize),
    rasters: &mut Rasters,
) -> Result<(), PlotError> {
    root.fill(&WHITE)?;
    let panels = root.split_evenly((rows, cols));
    for (fig, area) in figs.iter().zip(panels.iter()) {
        draw_figure(fig, area, rasters)?;
    }
    root.present()?;
    Ok(())
}

/// Render several figures on a grid of `cols` columns, each panel `panel_width` x `panel_height`.
pub fn render_panels_png(
    figs: &[Figure],
    cols: usize,
    panel_width: u32,
    panel_height: u32,
) -> Result<Vec<u8>, PlotError> {
    let (rows, w, h) = canvas(figs, cols, panel_width, panel_height)?;
    let mut buf = vec![255u8; (w as usize) * (h as usize) * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_panels(
            &root,
            figs,
            (rows, cols),
            &mut Rasters::new(RasterMode::Pixels),
        )?;
    }
    encode_png(&buf, w, h)
}

/// Render several figures on a grid as one SVG document (the layout of [`render_panels_png`]).
pub fn render_panels_svg(
    figs: &[Figure],
    cols: usize,
    panel_width: u32,
    panel_height: u32,
) -> Result<String, PlotError> {
    let (rows, w, h) = canvas(figs, cols, panel_width, panel_height)?;
    let mut doc = String::new();
    let mut rasters = Rasters::new(RasterMode::Cells);
    {
        let root = SVGBackend::with_string(&mut doc, (w, h)).into_drawing_area();
        draw_panels(&root, figs, (rows, cols), &mut rasters)?;
    }
    crate::svg::finish(&doc, &rasters.placements)
}

/// Render a figure and write it to `path` (plain write, overwrites).
pub fn write_png(fig: &Figure, path: &Path, width: u32, height: u32) -> Result<(), PlotError> {
    let bytes = render_png(fig, width, height)?;
    std::fs::write(path, bytes).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Best);
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgb)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use crate::*;

    #[test]
    fn renders_png_with_all_layers() -> Result<(), PlotError> {
        let mut f = line_plot(
            "test",
            Axis::log("x"),
            Axis::linear("y"),
            &[("a".into(), vec![(1.0, 0.0), (10.0, 1.0), (100.0, 0.5)])],
        );
        f.push(Layer::Arrows {
            arrows: vec![Arrow {
                x: 2.0,
                y: 0.2,
                dx: 3.0,
                dy: 0.2,
            }],
            color: Rgb::BLACK,
            width: 1,
            head: 6,
        });
        f.push(Layer::HeatMap {
            x_edges: vec![1.0, 10.0, 100.0],
            y_edges: vec![0.0, 0.5, 1.0],
            values: vec![0.0, 1.0, 2.0, f64::NAN],
            colormap: ColorMap::Viridis,
            range: None,
            label: "v".into(),
        });
        for m in Marker::ALL {
            f.push(Layer::Markers {
                points: vec![(5.0, 0.5)],
                marker: m,
                color: Rgb::RED,
                size: 4,
                filled: false,
                label: None,
            });
        }
        let png = render_png(&f, 400, 300)?;
        assert_eq!(&png[1..4], b"PNG");
        Ok(())
    }

    #[test]
    fn bad_inputs_are_errors() {
        let f = Figure::new("empty", Axis::linear("x"), Axis::linear("y"));
        assert!(matches!(
            render_png(&f, 400, 300),
            Err(PlotError::BadRange { .. })
        ));
        assert!(matches!(
            render_png(&f, 10, 300),
            Err(PlotError::BadSize { .. })
        ));
        let f = f.with(Layer::HeatMap {
            x_edges: vec![0.0, 1.0],
            y_edges: vec![0.0, 1.0],
            values: vec![1.0, 2.0],
            colormap: ColorMap::Greys,
            range: None,
            label: String::new(),
        });
        assert!(matches!(
            render_png(&f, 400, 300),
            Err(PlotError::HeatMapShape { .. })
        ));
    }
}
