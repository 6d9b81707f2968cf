//! The figure model: a [`Figure`] (title, two [`Axis`]es, a list of [`Layer`]s), the layer types
//! ([`Layer::Line`], [`Layer::Markers`] with [`Marker`] shapes, [`Layer::Arrows`] of [`Arrow`]s,
//! [`Layer::HeatMap`], [`Layer::Text`]) and the helpers [`line_plot`] and [`scatter_plot`].
//!
//! A figure's data bounds (every layer's points through its axes' transforms) are `Figure::bounds`.
//!
//! All coordinates are data coordinates (an arrow goes from `(x, y)` to `(x + dx, y + dy)`).

use crate::axis::Axis;
use crate::color::{palette, ColorMap, Rgb};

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

impl Marker {
    /// Every shape, in the order [`scatter_plot`] assigns them to series.
    pub const ALL: [Marker; 6] = [
        Marker::Circle,
        Marker::Square,
        Marker::Triangle,
        Marker::Diamond,
        Marker::Cross,
        Marker::Star,
    ];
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
    /// Shrink the plot (centred, the ranges kept) so that one data unit has the same length on both
    /// axes (linear axes only).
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

    /// Data bounds of all layers, transformed by the axes.
    pub(crate) fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        let mut bx = (f64::INFINITY, f64::NEG_INFINITY);
        let mut by = (f64::INFINITY, f64::NEG_INFINITY);
        let mut add = |x: f64, y: f64| {
            if let (Some(x), Some(y)) = (self.x.tf(x), self.y.tf(y)) {
                bx = (bx.0.min(x), bx.1.max(x));
                by = (by.0.min(y), by.1.max(y));
            }
        };
        for layer in &self.layers {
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
    let mut f = Figure::new(title, x, y);
    for (i, (label, pts)) in series.iter().enumerate() {
        f.push(Layer::Markers {
            points: pts.clone(),
            marker: Marker::ALL[i % Marker::ALL.len()],
            color: palette(i),
            size: 5,
            filled: true,
            label: Some(label.clone()),
        });
    }
    f
}
