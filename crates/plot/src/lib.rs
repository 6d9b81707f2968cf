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

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;
use thiserror::Error;

/// The embedded font (DejaVu Sans 2.37).
static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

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

fn draw_err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError::Draw(format!("{e:?}"))
}

fn register_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Grey.
    pub const GREY: Rgb = Rgb(128, 128, 128);
    /// Red.
    pub const RED: Rgb = Rgb(214, 39, 40);
    /// Blue.
    pub const BLUE: Rgb = Rgb(31, 119, 180);
    /// White.
    pub const WHITE: Rgb = Rgb(255, 255, 255);

    fn color(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// The i-th of ten distinguishable categorical colours (Tableau 10), cycling.
pub fn palette(i: usize) -> Rgb {
    const P: [Rgb; 10] = [
        Rgb(31, 119, 180),
        Rgb(255, 127, 14),
        Rgb(44, 160, 44),
        Rgb(214, 39, 40),
        Rgb(148, 103, 189),
        Rgb(140, 86, 75),
        Rgb(227, 119, 194),
        Rgb(127, 127, 127),
        Rgb(188, 189, 34),
        Rgb(23, 190, 207),
    ];
    P[i % P.len()]
}

/// Marker shapes for scatter layers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Circle.
    Circle,
    /// Axis-aligned square.
    Square,
    /// Upward triangle.
    Triangle,
    /// Diamond.
    Diamond,
    /// Diagonal cross.
    Cross,
    /// Five-pointed star.
    Star,
}

/// Sequential colour maps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColorMap {
    /// Perceptually uniform dark blue -> green -> yellow.
    #[default]
    Viridis,
    /// Light grey -> dark grey (for backgrounds under coloured overlays).
    Greys,
    /// Diverging blue -> white -> red.
    BlueRed,
}

impl ColorMap {
    /// The colour at `t` in [0, 1] (clamped; NaN maps to white).
    pub fn map(self, t: f64) -> Rgb {
        if t.is_nan() {
            return Rgb::WHITE;
        }
        let t = t.clamp(0.0, 1.0);
        let stops: &[(f64, f64, f64)] = match self {
            ColorMap::Viridis => &[
                (68.0, 1.0, 84.0),
                (59.0, 82.0, 139.0),
                (33.0, 145.0, 140.0),
                (94.0, 201.0, 98.0),
                (253.0, 231.0, 37.0),
            ],
            ColorMap::Greys => &[(250.0, 250.0, 250.0), (150.0, 150.0, 150.0)],
            ColorMap::BlueRed => &[
                (33.0, 102.0, 172.0),
                (247.0, 247.0, 247.0),
                (178.0, 24.0, 43.0),
            ],
        };
        let s = t * (stops.len() - 1) as f64;
        let i = (s.floor() as usize).min(stops.len() - 2);
        let f = s - i as f64;
        let (a, b) = (stops[i], stops[i + 1]);
        let mix = |x: f64, y: f64| (x + (y - x) * f).round().clamp(0.0, 255.0) as u8;
        Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
    }
}

/// One arrow, from `(x, y)` to `(x + dx, y + dy)` in data units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrow {
    /// Tail x.
    pub x: f64,
    /// Tail y.
    pub y: f64,
    /// Extent along x.
    pub dx: f64,
    /// Extent along y.
    pub dy: f64,
}

/// One thing drawn on a figure.
#[derive(Debug, Clone, PartialEq)]
pub enum Layer {
    /// A polyline; NaN points break it.
    Line {
        /// The vertices.
        points: Vec<(f64, f64)>,
        /// Colour.
        color: Rgb,
        /// Stroke width in pixels.
        width: u32,
        /// Legend entry.
        label: Option<String>,
    },
    /// Markers at points.
    Markers {
        /// The positions.
        points: Vec<(f64, f64)>,
        /// Shape.
        marker: Marker,
        /// Colour.
        color: Rgb,
        /// Half-size in pixels.
        size: u32,
        /// Filled or outline only.
        filled: bool,
        /// Legend entry.
        label: Option<String>,
    },
    /// Arrows with heads of `head` pixels.
    Arrows {
        /// The arrows.
        arrows: Vec<Arrow>,
        /// Colour.
        color: Rgb,
        /// Stroke width in pixels.
        width: u32,
        /// Head length in pixels.
        head: u32,
    },
    /// A heat map over a rectilinear grid, with a colour bar.
    HeatMap {
        /// nx + 1 cell edges along x (increasing).
        x_edges: Vec<f64>,
        /// ny + 1 cell edges along y (increasing).
        y_edges: Vec<f64>,
        /// ny * nx values, row-major (row j lies between `y_edges[j]` and `y_edges[j + 1]`).
        values: Vec<f64>,
        /// Colour map.
        colormap: ColorMap,
        /// Value range mapped to [0, 1]; `None` = the finite values' range.
        range: Option<(f64, f64)>,
        /// Colour bar label (no bar when empty).
        label: String,
    },
    /// A text label at a data position.
    Text {
        /// x.
        x: f64,
        /// y.
        y: f64,
        /// The text.
        text: String,
        /// Font size in pixels.
        size: u32,
        /// Colour.
        color: Rgb,
    },
}

/// Axis settings.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Axis {
    /// Label under / beside the axis.
    pub label: String,
    /// Logarithmic (base 10).
    pub log: bool,
    /// Fixed range in data units; `None` = from the data.
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis with a label.
    pub fn linear(label: &str) -> Self {
        Self {
            label: label.to_string(),
            ..Self::default()
        }
    }
    /// A log axis with a label.
    pub fn log(label: &str) -> Self {
        Self {
            label: label.to_string(),
            log: true,
            range: None,
        }
    }
    /// Set the range.
    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }
    fn tf(&self, v: f64) -> Option<f64> {
        let t = if self.log {
            if v > 0.0 {
                v.log10()
            } else {
                return None;
            }
        } else {
            v
        };
        t.is_finite().then_some(t)
    }
}

/// A figure: title, axes and layers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Figure {
    /// Caption above the plot.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// What to draw, in order.
    pub layers: Vec<Layer>,
    /// Widen one range so that one data unit has the same length on both axes (linear axes only).
    pub equal_aspect: bool,
}

impl Figure {
    /// An empty figure.
    pub fn new(title: &str, x: Axis, y: Axis) -> Self {
        Self {
            title: title.to_string(),
            x,
            y,
            layers: Vec::new(),
            equal_aspect: false,
        }
    }
    /// Add a layer.
    pub fn with(mut self, layer: Layer) -> Self {
        self.layers.push(layer);
        self
    }
    /// Add a layer in place.
    pub fn push(&mut self, layer: Layer) {
        self.layers.push(layer);
    }
}

/// A line plot: one coloured polyline per `(label, points)`.
pub fn line_plot(title: &str, x: Axis, y: Axis, series: &[(String, Vec<(f64, f64)>)]) -> Figure {
    let mut f = Figure::new(title, x, y);
    for (i, (label, pts)) in series.iter().enumerate() {
        f.push(Layer::Line {
            points: pts.clone(),
            color: palette(i),
            width: 2,
            label: Some(label.clone()),
        });
    }
    f
}

/// A scatter plot: one marker shape and colour per `(label, points)`.
pub fn scatter_plot(title: &str, x: Axis, y: Axis, series: &[(String, Vec<(f64, f64)>)]) -> Figure {
    const SHAPES: [Marker; 6] = [
        Marker::Circle,
        Marker::Square,
        Marker::Triangle,
        Marker::Diamond,
        Marker::Cross,
        Marker::Star,
    ];
    let mut f = Figure::new(title, x, y);
    for (i, (label, pts)) in series.iter().enumerate() {
        f.push(Layer::Markers {
            points: pts.clone(),
            marker: SHAPES[i % SHAPES.len()],
            color: palette(i),
            size: 5,
            filled: true,
            label: Some(label.clone()),
        });
    }
    f
}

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
        root.fill(&WHITE).map_err(draw_err)?;
        let panels = root.split_evenly((rows, cols));
        for (fig, area) in figs.iter().zip(panels.iter()) {
            draw_figure(fig, area)?;
        }
        root.present().map_err(draw_err)?;
    }
    encode_png(&buf, w, h)
}

/// Render a figure and write it to `path` (plain write, overwrites).
pub fn write_png(fig: &Figure, path: &Path, width: u32, height: u32) -> Result<(), PlotError> {
    let bytes = render_png(fig, width, height)?;
    std::fs::write(path, bytes).map_err(|e| PlotError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Best);
        let mut writer = enc
            .write_header()
            .map_err(|e| PlotError::Encode(e.to_string()))?;
        writer
            .write_image_data(rgb)
            .map_err(|e| PlotError::Encode(e.to_string()))?;
    }
    Ok(out)
}

/// Data bounds of all layers, transformed by the axes.
fn bounds(fig: &Figure) -> ((f64, f64), (f64, f64)) {
    let mut bx = (f64::INFINITY, f64::NEG_INFINITY);
    let mut by = (f64::INFINITY, f64::NEG_INFINITY);
    let mut add = |x: f64, y: f64| {
        if let (Some(x), Some(y)) = (fig.x.tf(x), fig.y.tf(y)) {
            bx = (bx.0.min(x), bx.1.max(x));
            by = (by.0.min(y), by.1.max(y));
        }
    };
    for layer in &fig.layers {
        match layer {
            Layer::Line { points, .. } | Layer::Markers { points, .. } => {
                points.iter().for_each(|&(x, y)| add(x, y))
            }
            Layer::Arrows { arrows, .. } => arrows.iter().for_each(|a| {
                add(a.x, a.y);
                add(a.x + a.dx, a.y + a.dy);
            }),
            Layer::HeatMap {
                x_edges, y_edges, ..
            } => {
                if let (Some(x0), Some(x1), Some(y0), Some(y1)) = (
                    x_edges.first(),
                    x_edges.last(),
                    y_edges.first(),
                    y_edges.last(),
                ) {
                    add(*x0, *y0);
                    add(*x1, *y1);
                }
            }
            Layer::Text { x, y, .. } => add(*x, *y),
        }
    }
    (bx, by)
}

fn range_for(axis: &Axis, data: (f64, f64), name: &'static str) -> Result<(f64, f64), PlotError> {
    let (lo, hi) = match axis.range {
        Some((lo, hi)) => match (axis.tf(lo), axis.tf(hi)) {
            (Some(a), Some(b)) => (a, b),
            _ => return Err(PlotError::BadRange { axis: name, lo, hi }),
        },
        None => {
            let (lo, hi) = data;
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(PlotError::BadRange { axis: name, lo, hi });
            }
            let pad = if hi > lo {
                0.03 * (hi - lo)
            } else {
                0.5 * lo.abs().max(1.0)
            };
            (lo - pad, hi + pad)
        }
    };
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Err(PlotError::BadRange { axis: name, lo, hi });
    }
    Ok((lo, hi))
}

fn tick_label(log: bool, v: f64) -> String {
    let v = if log { 10f64.powf(v) } else { v };
    let a = v.abs();
    // On a linear axis a tick at round-off distance from zero is zero (e.g. -6e-17 on a colour bar).
    if a == 0.0 || (!log && a < 1e-12) {
        "0".to_string()
    } else if !(1e-2..1e4).contains(&a) {
        format!("{v:.0e}")
    } else if a >= 100.0 || (v - v.round()).abs() < 1e-9 * a.max(1.0) {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

fn draw_figure(fig: &Figure, area: &DrawingArea<BitMapBackend, Shift>) -> Result<(), PlotError> {
    let colorbar = fig.layers.iter().find_map(|l| match l {
        Layer::HeatMap {
            values,
            colormap,
            range,
            label,
            ..
        } if !label.is_empty() => Some((heat_range(values, *range), *colormap, label.clone())),
        _ => None,
    });
    let (main, bar) = if colorbar.is_some() {
        let (w, _) = area.dim_in_pixel();
        let (a, b) = area.split_horizontally(w.saturating_sub(110));
        (a, Some(b))
    } else {
        (area.clone(), None)
    };

    let (dx, dy) = bounds(fig);
    let (mut xr, mut yr) = (range_for(&fig.x, dx, "x")?, range_for(&fig.y, dy, "y")?);
    let mut chart = ChartBuilder::on(&main)
        .caption(&fig.title, (FAMILY, 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(62)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(draw_err)?;
    if fig.equal_aspect && !fig.x.log && !fig.y.log {
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let (sx, sy) = ((xr.1 - xr.0) / pw as f64, (yr.1 - yr.0) / ph as f64);
        if sx > sy {
            let c = 0.5 * (yr.0 + yr.1);
            let half = 0.5 * sx * ph as f64;
            yr = (c - half, c + half);
        } else {
            let c = 0.5 * (xr.0 + xr.1);
            let half = 0.5 * sy * pw as f64;
            xr = (c - half, c + half);
        }
        chart = ChartBuilder::on(&main)
            .caption(&fig.title, (FAMILY, 18))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(62)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(draw_err)?;
    }
    let (xlog, ylog) = (fig.x.log, fig.y.log);
    let xf = move |v: &f64| tick_label(xlog, *v);
    let yf = move |v: &f64| tick_label(ylog, *v);
    chart
        .configure_mesh()
        .x_desc(fig.x.label.as_str())
        .y_desc(fig.y.label.as_str())
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(draw_err)?;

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
                let (nx, ny) = (
                    x_edges.len().saturating_sub(1),
                    y_edges.len().saturating_sub(1),
                );
                if values.len() != nx * ny {
                    return Err(PlotError::HeatMapShape {
                        values: values.len(),
                        nx,
                        ny,
                    });
                }
                let (lo, hi) = heat_range(values, *range);
                let mut cells = Vec::with_capacity(nx * ny);
                for j in 0..ny {
                    for i in 0..nx {
                        let v = values[j * nx + i];
                        if !v.is_finite() {
                            continue;
                        }
                        if let (Some(a), Some(b)) =
                            (t(x_edges[i], y_edges[j]), t(x_edges[i + 1], y_edges[j + 1]))
                        {
                            let c = colormap.map((v - lo) / (hi - lo)).color();
                            cells.push(Rectangle::new([a, b], c.filled()));
                        }
                    }
                }
                chart.draw_series(cells).map_err(draw_err)?;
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
                    let ann = chart
                        .draw_series(std::iter::once(PathElement::new(seg, style)))
                        .map_err(draw_err)?;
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
                    }
                    .map_err(draw_err)?;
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
                    canvas
                        .draw(&PathElement::new(vec![q0, q1], style))
                        .map_err(draw_err)?;
                    canvas
                        .draw(&Polygon::new(
                            vec![q1, wing(1.0), wing(-1.0)],
                            color.color().filled(),
                        ))
                        .map_err(draw_err)?;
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
                    chart
                        .draw_series(std::iter::once(Text::new(text.clone(), p, st)))
                        .map_err(draw_err)?;
                }
            }
        }
    }
    if has_legend {
        chart
            .configure_series_labels()
            .label_font((FAMILY, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(draw_err)?;
    }
    if let (Some(bar), Some(((lo, hi), cmap, label))) = (bar, colorbar) {
        draw_colorbar(&bar, lo, hi, cmap, &label)?;
    }
    Ok(())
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

fn draw_colorbar(
    area: &DrawingArea<BitMapBackend, Shift>,
    lo: f64,
    hi: f64,
    cmap: ColorMap,
    label: &str,
) -> Result<(), PlotError> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(54)
        .margin_right(4)
        .y_label_area_size(62)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_desc(label)
        .label_style((FAMILY, 12))
        .axis_desc_style((FAMILY, 13))
        .y_label_formatter(&|v| tick_label(false, *v))
        .draw()
        .map_err(draw_err)?;
    let n = 100;
    chart
        .draw_series((0..n).map(|k| {
            let a = lo + (hi - lo) * k as f64 / n as f64;
            let b = lo + (hi - lo) * (k + 1) as f64 / n as f64;
            let c = cmap.map((k as f64 + 0.5) / n as f64).color();
            Rectangle::new([(0.0, a), (1.0, b)], c.filled())
        }))
        .map_err(draw_err)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_never_round_to_zero_or_show_round_off() {
        assert_eq!(tick_label(false, 0.004), "4e-3");
        assert_eq!(tick_label(false, 0.25), "0.25");
        assert_eq!(tick_label(false, -6e-17), "0");
        assert_eq!(tick_label(true, -17.0), "1e-17");
        assert_eq!(tick_label(false, 2.5), "2.5");
    }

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
        for m in [
            Marker::Circle,
            Marker::Square,
            Marker::Triangle,
            Marker::Diamond,
            Marker::Cross,
            Marker::Star,
        ] {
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

    #[test]
    fn colormap_ends() {
        assert_eq!(ColorMap::Viridis.map(0.0), Rgb(68, 1, 84));
        assert_eq!(ColorMap::Viridis.map(1.0), Rgb(253, 231, 37));
        assert_eq!(ColorMap::Greys.map(f64::NAN), Rgb::WHITE);
    }
}
