//! Colours: [`Rgb`], the categorical [`palette`] (Tableau 10) and the sequential and diverging
//! [`ColorMap`]s (piecewise-linear between sRGB stops).
//!
//! Tested by: `crates/plot/src/color.rs` (`colormap_ends`).

use plotters::style::RGBColor;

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

    /// The plotters colour.
    pub(crate) fn color(self) -> RGBColor {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colormap_ends() {
        assert_eq!(ColorMap::Viridis.map(0.0), Rgb(68, 1, 84));
        assert_eq!(ColorMap::Viridis.map(1.0), Rgb(253, 231, 37));
        assert_eq!(ColorMap::Greys.map(f64::NAN), Rgb::WHITE);
    }
}
