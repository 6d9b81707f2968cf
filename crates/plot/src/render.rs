//! Rendering: figures to PNG bytes in memory (one panel or a grid of panels) on plotters' bitmap
//! backend, encoded with the pure-Rust `png` crate; [`write_png`] also writes the file.

use crate::draw::draw_figure;
use crate::error::PlotError;
use crate::figure::Figure;
use crate::font::register_font;
use plotters::prelude::*;
use std::path::Path;

/// Render one figure to PNG bytes.
pub fn render_png(fig: &Figure, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    render_panels_png(std::slice::from_ref(fig), 1, width, height)
}

/// Render several figures on a grid of `cols` columns, each panel `panel_width` x `panel_height`.
pub fn render_panels_png(
    figs: &[Figure],
    cols: usize,
    panel_width: u32,
    panel_height: u32,
) -> Result<Vec<u8>, PlotError> {
    if figs.is_empty() || cols == 0 || panel_width < 100 || panel_height < 100 {
        return Err(PlotError::BadSize {
            width: panel_width,
            height: panel_height,
        });
    }
    register_font()?;
    let rows = figs.len().div_ceil(cols);
    let (w, h) = (panel_width * cols as u32, panel_height * rows as u32);
    let mut buf = vec![255u8; (w as usize) * (h as usize) * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let panels = root.split_evenly((rows, cols));
        for (fig, area) in figs.iter().zip(panels.iter()) {
            draw_figure(fig, area)?;
        }
        root.present()?;
    }
    encode_png(&buf, w, h)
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
