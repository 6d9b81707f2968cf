//! Drawing one figure on a drawing area of any plotters backend (the bitmap for PNG, the SVG one for
//! SVG: one drawing code, two outputs): the frame at the data's extent (equal aspect by shrinking the
//! plot, never by widening a range), axes and mesh with tick labels of one precision, every layer in
//! order, the legend and the heat map's colour bar.
//!
//! Heat-map values are row-major, `ny` rows of `nx` cells, row `j` between `y_edges[j]` and
//! `y_edges[j + 1]`; NaN cells are left white. A heat map and the colour bar's gradient are raster
//! images ([`crate::raster`]), everything else is drawn as vector elements. The tick-label areas are
//! as wide as their widest label (plotters' text estimate of the embedded font), so no label is cut.
//!
//! Tested by: `crates/plot/src/render.rs` (`renders_png_with_all_layers`: every layer, the heat map
//! row-major; `bad_inputs_are_errors`: a heat map of the wrong shape), `crates/plot/tests/svg.rs`
//! (labels inside the canvas, the heat map as one image, the frame at the data's extent).

use crate::axis::{range_for, tick_labels, tick_values};
use crate::color::ColorMap;
use crate::error::PlotError;
use crate::figure::{Figure, Layer, Marker};
use crate::font::FAMILY;
use crate::raster::{blit, cell_index, Raster, RasterMode, Rasters};
use plotters::coord::{ReverseCoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Tick-label font size of the axes, in pixels.
const LABEL_PX: u32 = 13;
/// Axis-description font size, in pixels.
const DESC_PX: u32 = 15;
/// Tick-label font size of the colour bar, in pixels.
const BAR_LABEL_PX: u32 = 12;
/// Colour-bar description font size, in pixels.
const BAR_DESC_PX: u32 = 13;
/// Gap between the plot and the colour bar, the bar's width, and its tick length, in pixels.
const BAR_GAP: i32 = 14;
const BAR_WIDTH: i32 = 18;
const BAR_TICK: i32 = 5;
/// Fewest pixels between two tick labels of the colour bar.
const BAR_TICK_SPACING: u32 = 45;

/// The size of `text` in `px`-pixel type on `area` (plotters' estimate of the embedded font).
fn text_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    px: u32,
) -> Result<(u32, u32), PlotError> {
    let style: TextStyle = (FAMILY, px).into();
    Ok(area.estimate_text_size(text, &style)?)
}

/// The widest and the tallest of `texts`.
fn max_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    texts: &[String],
    px: u32,
) -> Result<(u32, u32), PlotError> {
    let mut m = (0, 0);
    for t in texts {
        let (w, h) = text_size(area, t, px)?;
        m = (m.0.max(w), m.1.max(h));
    }
    Ok(m)
}

/// The colour bar of a heat map: its value range, colour map and description.
struct Bar {
    lo: f64,
    hi: f64,
    cmap: ColorMap,
    label: String,
}

impl Bar {
    /// Tick values and labels for a bar `height` pixels tall.
    fn ticks(&self, height: u32) -> (Vec<f64>, Vec<String>) {
        let n = (height / BAR_TICK_SPACING).clamp(2, 11) as usize;
        let v = tick_values((self.lo, self.hi), n);
        let l = tick_labels(false, &v);
        (v, l)
    }

    /// The width reserved at the right of the panel: gap, bar, ticks, the widest label of any tick
    /// count up to the one for `height`, the rotated description and a margin.
    fn reserve<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        height: u32,
    ) -> Result<u32, PlotError> {
        let mut label_w = 0;
        let mut h = height;
        while h >= BAR_TICK_SPACING {
            label_w = label_w.max(max_size(area, &self.ticks(h).1, BAR_LABEL_PX)?.0);
            h -= BAR_TICK_SPACING;
        }
        let desc_h = if self.label.is_empty() {
            0
        } else {
            text_size(area, &self.label, BAR_DESC_PX)?.1 + 8
        };
        Ok((BAR_GAP + BAR_WIDTH + BAR_TICK + 4) as u32 + label_w + desc_h + 8)
    }
}

/// Draw `fig` on `area` (the panel of one figure); rasters follow `rasters`' mode and their
/// placements are recorded there.
pub(crate) fn draw_figure<DB: DrawingBackend>(
    fig: &Figure,
    area: &DrawingArea<DB, Shift>,
    rasters: &mut Rasters,
) -> Result<(), PlotError> {
    let bar = fig.layers.iter().find_map(|l| match l {
        Layer::HeatMap {
            values,
            colormap,
            range,
            label,
            ..
        } if !label.is_empty() => {
            let (lo, hi) = heat_range(values, *range);
            Some(Bar {
                lo,
                hi,
                cmap: *colormap,
                label: label.clone(),
            })
        }
        _ => None,
    });
    let (w, h) = area.dim_in_pixel();
    let main = match &bar {
        Some(b) => {
            let reserve = b.reserve(area, h)?;
            area.split_horizontally(w.saturating_sub(reserve)).0
        }
        None => area.clone(),
    };

    let (dx, dy) = fig.bounds();
    let (xr, yr) = (range_for(&fig.x, dx, "x")?, range_for(&fig.y, dy, "y")?);
    let (mw, mh) = main.dim_in_pixel();
    let (nx, ny) = (
        (mw / 60).clamp(3, 11) as usize,
        (mh / 40).clamp(3, 11) as usize,
    );
    let (xv, yv) = (tick_values(xr, nx), tick_values(yr, ny));
    let (xl, yl) = (tick_labels(fig.x.log, &xv), tick_labels(fig.y.log, &yv));
    let y_label_w = max_size(&main, &yl, LABEL_PX)?.0;
    let y_desc_h = if fig.y.label.is_empty() {
        0
    } else {
        text_size(&main, &fig.y.label, DESC_PX)?.1
    };
    let y_area = y_label_w + y_desc_h + 22;
    let build = |on: &DrawingArea<DB, Shift>, caption: bool| {
        let mut b = ChartBuilder::on(on);
        if caption {
            b.caption(&fig.title, (FAMILY, 18));
        }
        b.margin(12)
            .x_label_area_size(42)
            .y_label_area_size(y_area)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
    };
    let mut chart = if fig.equal_aspect && !fig.x.log && !fig.y.log {
        // Shrink the plot along the axis with less data per pixel, centred; the ranges stay. The
        // trial chart has no caption (it would be drawn) and the caption's height as top margin.
        let (_, th) = text_size(&main, &fig.title, 18)?;
        let caption_h = (th + 2 * (th / 2).min(5)) as i32;
        let trial = build(&main.margin(caption_h, 0, 0, 0), false)?;
        let (pw, ph) = trial.plotting_area().dim_in_pixel();
        let (sx, sy) = ((xr.1 - xr.0) / pw as f64, (yr.1 - yr.0) / ph as f64);
        let shrunk = if sx > sy {
            let d = ph.saturating_sub(((yr.1 - yr.0) / sx).round() as u32) as i32;
            main.margin(d / 2, d - d / 2, 0, 0)
        } else {
            let d = pw.saturating_sub(((xr.1 - xr.0) / sy).round() as u32) as i32;
            main.margin(0, 0, d / 2, d - d / 2)
        };
        build(&shrunk, true)?
    } else {
        build(&main, true)?
    };
    let label_of = |values: &[f64], labels: &[String], log: bool, v: f64| -> String {
        values
            .iter()
            .position(|&t| t == v)
            .map_or_else(|| tick_labels(log, &[v]).remove(0), |i| labels[i].clone())
    };
    let xf = |v: &f64| label_of(&xv, &xl, fig.x.log, *v);
    let yf = |v: &f64| label_of(&yv, &yl, fig.y.log, *v);
    chart
        .configure_mesh()
        .x_labels(nx)
        .y_labels(ny)
        .x_desc(fig.x.label.as_str())
        .y_desc(fig.y.label.as_str())
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FAMILY, LABEL_PX))
        .axis_desc_style((FAMILY, DESC_PX))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()?;

    let t = |x: f64, y: f64| -> Option<(f64, f64)> { Some((fig.x.tf(x)?, fig.y.tf(y)?)) };
    let mut has_legend = false;
    for layer in &fig.layers {
        match layer {
            Layer::HeatMap {
                x_edges,
                y_edges,
                values,
                colormap,
                range,
                ..
            } => {
                let (cx, cy) = (
                    x_edges.len().saturating_sub(1),
                    y_edges.len().saturating_sub(1),
                );
                if values.len() != cx * cy {
                    return Err(PlotError::HeatMapShape {
                        values: values.len(),
                        nx: cx,
                        ny: cy,
                    });
                }
                let te: Option<Vec<f64>> = x_edges.iter().map(|&x| fig.x.tf(x)).collect();
                let tn: Option<Vec<f64>> = y_edges.iter().map(|&y| fig.y.tf(y)).collect();
                let (Some(te), Some(tn)) = (te, tn) else {
                    continue;
                };
                if cx == 0 || cy == 0 {
                    continue;
                }
                let (lo, hi) = heat_range(values, *range);
                let color = |i: usize, j: usize| {
                    let v = values[j * cx + i];
                    v.is_finite().then(|| colormap.map((v - lo) / (hi - lo)))
                };
                let plot = chart.plotting_area();
                let (px, py) = plot.get_pixel_range();
                let spec = chart.as_coord_spec();
                // Inside the frame to round-off (edges computed as lo + (hi - lo) k / n).
                let (ex, ey) = (1e-9 * (xr.1 - xr.0), 1e-9 * (yr.1 - yr.0));
                let inside = te[0] >= xr.0 - ex
                    && te[cx] <= xr.1 + ex
                    && tn[0] >= yr.0 - ey
                    && tn[cy] <= yr.1 + ey;
                let image = if rasters.mode == RasterMode::Cells
                    && inside
                    && uniform(&te)
                    && uniform(&tn)
                {
                    // One image pixel per cell, stretched over the cells' rectangle.
                    let a = chart.backend_coord(&(te[0], tn[cy]));
                    let b = chart.backend_coord(&(te[cx], tn[0]));
                    let cols: Vec<Option<usize>> = (0..cx).map(Some).collect();
                    let rows: Vec<Option<usize>> = (0..cy).rev().map(Some).collect();
                    Raster::sample(&cols, &rows, color).placed(a, b)
                } else {
                    // One image pixel per canvas pixel of the plot.
                    let cols: Vec<Option<usize>> = px
                        .clone()
                        .map(|x| {
                            spec.reverse_translate((x, py.start))
                                .and_then(|(v, _)| cell_index(&te, v))
                        })
                        .collect();
                    let rows: Vec<Option<usize>> = py
                        .clone()
                        .map(|y| {
                            spec.reverse_translate((px.start, y))
                                .and_then(|(_, v)| cell_index(&tn, v))
                        })
                        .collect();
                    Raster::sample(&cols, &rows, color)
                        .placed((px.start, py.start), (px.end - 1, py.end - 1))
                };
                blit(area, image, rasters)?;
            }
            Layer::Line {
                points,
                color,
                width,
                label,
            } => {
                let style = color.color().stroke_width(*width);
                let mut segs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
                for &(x, y) in points {
                    match t(x, y) {
                        Some(p) => segs.last_mut().map(|s| s.push(p)).unwrap_or(()),
                        None => segs.push(Vec::new()),
                    }
                }
                let mut first = true;
                for seg in segs.into_iter().filter(|s| s.len() > 1) {
                    let ann = chart.draw_series(std::iter::once(PathElement::new(seg, style)))?;
                    if first {
                        if let Some(l) = label {
                            let c = color.color();
                            ann.label(l.as_str()).legend(move |(x, y)| {
                                PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                            });
                            has_legend = true;
                        }
                        first = false;
                    }
                }
            }
            Layer::Markers {
                points,
                marker,
                color,
                size,
                filled,
                label,
            } => {
                let c = color.color();
                let style = if *filled {
                    c.filled()
                } else {
                    c.stroke_width(2)
                };
                let (m, s) = (*marker, *size as i32);
                let pts: Vec<(f64, f64)> = points.iter().filter_map(|&(x, y)| t(x, y)).collect();
                let ann =
                    if *filled && m != Marker::Cross {
                        chart.draw_series(pts.into_iter().map(|p| {
                            EmptyElement::at(p) + Polygon::new(marker_outline(m, s), style)
                        }))
                    } else {
                        let st = style.stroke_width(2);
                        chart.draw_series(pts.into_iter().map(|p| {
                            EmptyElement::at(p) + PathElement::new(marker_outline(m, s), st)
                        }))
                    }?;
                if let Some(l) = label {
                    let ann = ann.label(l.as_str());
                    let outline = move |x: i32, y: i32| -> Vec<(i32, i32)> {
                        marker_outline(m, s.min(6))
                            .into_iter()
                            .map(|(a, b)| (x + 9 + a, y + b))
                            .collect()
                    };
                    if *filled && m != Marker::Cross {
                        ann.legend(move |(x, y)| Polygon::new(outline(x, y), style));
                    } else {
                        ann.legend(move |(x, y)| PathElement::new(outline(x, y), style));
                    }
                    has_legend = true;
                }
            }
            Layer::Arrows {
                arrows,
                color,
                width,
                head,
            } => {
                let plot = chart.plotting_area();
                let base = plot.get_base_pixel();
                let canvas = plot.strip_coord_spec();
                let style = color.color().stroke_width(*width);
                for a in arrows {
                    let (Some(p0), Some(p1)) = (t(a.x, a.y), t(a.x + a.dx, a.y + a.dy)) else {
                        continue;
                    };
                    let b0 = chart.backend_coord(&p0);
                    let b1 = chart.backend_coord(&p1);
                    let q0 = (b0.0 - base.0, b0.1 - base.1);
                    let q1 = (b1.0 - base.0, b1.1 - base.1);
                    let (ux, uy) = ((q1.0 - q0.0) as f64, (q1.1 - q0.1) as f64);
                    let len = ux.hypot(uy);
                    if len < 1.0 {
                        continue;
                    }
                    let hl = (*head as f64).min(0.6 * len);
                    let (ex, ey) = (ux / len, uy / len);
                    let wing = |s: f64| {
                        (
                            (q1.0 as f64 - hl * ex + s * 0.45 * hl * ey).round() as i32,
                            (q1.1 as f64 - hl * ey - s * 0.45 * hl * ex).round() as i32,
                        )
                    };
                    canvas.draw(&PathElement::new(vec![q0, q1], style))?;
                    canvas.draw(&Polygon::new(
                        vec![q1, wing(1.0), wing(-1.0)],
                        color.color().filled(),
                    ))?;
                }
            }
            Layer::Text {
                x,
                y,
                text,
                size,
                color,
            } => {
                if let Some(p) = t(*x, *y) {
                    let rgb = color.color();
                    let st = TextStyle::from((FAMILY, *size as f64)).color(&rgb);
                    chart.draw_series(std::iter::once(Text::new(text.clone(), p, st)))?;
                }
            }
        }
    }
    if has_legend {
        chart
            .configure_series_labels()
            .label_font((FAMILY, LABEL_PX))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    if let Some(b) = bar {
        let (px, py) = chart.plotting_area().get_pixel_range();
        draw_colorbar(area, &b, (px.end, py.start, py.end), rasters)?;
    }
    Ok(())
}

/// Whether the edges are evenly spaced (to 1e-6 of the extent).
fn uniform(edges: &[f64]) -> bool {
    let n = edges.len() - 1;
    let (a, b) = (edges[0], edges[n]);
    let tol = 1e-6 * (b - a).abs();
    edges
        .iter()
        .enumerate()
        .all(|(k, &e)| (e - (a + (b - a) * k as f64 / n as f64)).abs() <= tol)
}

fn heat_range(values: &[f64], range: Option<(f64, f64)>) -> (f64, f64) {
    let (lo, hi) = range.unwrap_or_else(|| {
        values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            })
    });
    if lo.is_finite() && hi.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() {
        (lo - 0.5, lo + 0.5)
    } else {
        (0.0, 1.0)
    }
}

/// The colour bar right of the plot whose right edge is at canvas x `right` and which spans canvas
/// rows `top..bottom`: the gradient, its frame, ticks, labels (left-aligned right of the ticks) and
/// the description (rotated) right of the labels.
fn draw_colorbar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    bar: &Bar,
    (right, top, bottom): (i32, i32, i32),
    rasters: &mut Rasters,
) -> Result<(), PlotError> {
    let base = area.get_base_pixel();
    let (x0, x1) = (
        right - base.0 + BAR_GAP,
        right - base.0 + BAR_GAP + BAR_WIDTH,
    );
    let (y0, y1) = (top - base.1, bottom - base.1 - 1);
    if y1 <= y0 {
        return Ok(());
    }
    let n = (y1 - y0 + 1) as usize;
    let levels = if rasters.mode == RasterMode::Cells {
        256
    } else {
        n
    };
    let rows: Vec<Option<usize>> = (0..levels).rev().map(Some).collect();
    let cols: Vec<Option<usize>> = if rasters.mode == RasterMode::Cells {
        vec![Some(0)]
    } else {
        vec![Some(0); (x1 - x0 + 1) as usize]
    };
    let color = |_: usize, j: usize| Some(bar.cmap.map((j as f64 + 0.5) / levels as f64));
    let image = Raster::sample(&cols, &rows, color)
        .placed((x0 + base.0, y0 + base.1), (x1 + base.0, y1 + base.1));
    blit(area, image, rasters)?;
    let frame = RGBColor(90, 90, 90);
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], frame.stroke_width(1)))?;
    let (values, labels) = bar.ticks((y1 - y0) as u32);
    let style = TextStyle::from((FAMILY, BAR_LABEL_PX)).pos(Pos::new(HPos::Left, VPos::Center));
    let mut label_w = 0;
    for (v, l) in values.iter().zip(&labels) {
        let y = y1 - ((v - bar.lo) / (bar.hi - bar.lo) * (y1 - y0) as f64).round() as i32;
        area.draw(&PathElement::new(
            vec![(x1, y), (x1 + BAR_TICK, y)],
            frame.stroke_width(1),
        ))?;
        area.draw_text(l, &style, (x1 + BAR_TICK + 4, y))?;
        label_w = label_w.max(text_size(area, l, BAR_LABEL_PX)?.0 as i32);
    }
    if !bar.label.is_empty() {
        let desc = TextStyle::from((FAMILY, BAR_DESC_PX))
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Top));
        area.draw_text(
            &bar.label,
            &desc,
            (x1 + BAR_TICK + 4 + label_w + 8, (y0 + y1) / 2),
        )?;
    }
    Ok(())
}

/// A closed outline of a marker in pixel offsets (for legends).
fn marker_outline(m: Marker, s: i32) -> Vec<(i32, i32)> {
    let poly = |n: usize, r: f64, inner: f64, phase: f64| -> Vec<(i32, i32)> {
        (0..=n)
            .map(|k| {
                let rr = if k % 2 == 1 { inner * r } else { r };
                let a = phase + 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                ((rr * a.cos()).round() as i32, (rr * a.sin()).round() as i32)
            })
            .collect()
    };
    let r = s as f64;
    match m {
        Marker::Circle => poly(16, r, 1.0, 0.0),
        Marker::Square => vec![(-s, -s), (s, -s), (s, s), (-s, s), (-s, -s)],
        Marker::Triangle => vec![(0, -s - 1), (s + 1, s), (-s - 1, s), (0, -s - 1)],
        Marker::Diamond => vec![
            (0, -s - 2),
            (s + 1, 0),
            (0, s + 2),
            (-s - 1, 0),
            (0, -s - 2),
        ],
        Marker::Cross => vec![(-s, -s), (s, s), (0, 0), (-s, s), (s, -s)],
        Marker::Star => poly(10, r + 2.0, 0.45, -0.5 * std::f64::consts::PI),
    }
}
