//! Axes: [`Axis`] (label, linear or log10, optional fixed range), the range of an axis (when not fixed,
//! exactly the data's extent, `Figure::bounds`: the frame never runs past the data), the tick positions
//! (plotters' 1-2-5 key points inside the range) and their labels.
//!
//! A log axis is drawn by plotting log10 of the data on a linear axis with labels `10^v`; non-positive
//! values on a log axis are dropped ([`Axis::tf`] returns `None`). The labels of a linear axis share one
//! precision, the one the tick step needs ([`tick_labels`]: step 0.2 gives `-0.8`, `0.0`, `0.2`; step
//! 2.5 gives `2.5`, `5.0`; magnitudes outside [1e-2, 1e4) in scientific notation, `1.5e-5`).
//!
//! Tested by: `crates/plot/src/axis.rs` (`tick_labels_never_round_to_zero_or_show_round_off`,
//! `linear_tick_labels_share_the_precision_of_the_step`, `ranges_are_the_data_extent`),
//! `crates/plot/src/render.rs` (`bad_inputs_are_errors`: ranges).

use crate::error::PlotError;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;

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
    /// The plotted coordinate of `v`: `v`, or log10 `v` on a log axis (`None` if not finite or, on a
    /// log axis, not positive).
    pub(crate) fn tf(&self, v: f64) -> Option<f64> {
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

/// The plotted range of `axis`: its fixed range, or the data range (a single value `v` widened to
/// `v -+ max(|v|, 1) / 2`).
pub(crate) fn range_for(
    axis: &Axis,
    data: (f64, f64),
    name: &'static str,
) -> Result<(f64, f64), PlotError> {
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
            if hi > lo {
                (lo, hi)
            } else {
                let pad = 0.5 * lo.abs().max(1.0);
                (lo - pad, hi + pad)
            }
        }
    };
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Err(PlotError::BadRange { axis: name, lo, hi });
    }
    Ok((lo, hi))
}

/// The label of a tick at plotted coordinate `v` (`10^v` on a log axis).
pub(crate) fn tick_label(log: bool, v: f64) -> String {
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

/// The tick positions plotters draws on `range` with at most `max` labels (its 1-2-5 key points).
pub(crate) fn tick_values(range: (f64, f64), max: usize) -> Vec<f64> {
    RangedCoordf64::from(range.0..range.1).key_points(max)
}

/// The labels of the ticks `values` (increasing, as [`tick_values`] gives them) on a linear axis
/// (`log == false`: one precision for all, from the step) or a log axis ([`tick_label`] each).
pub(crate) fn tick_labels(log: bool, values: &[f64]) -> Vec<String> {
    if log || values.len() < 2 {
        return values.iter().map(|&v| tick_label(log, v)).collect();
    }
    let step = values
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(f64::INFINITY, f64::min);
    let top = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(step.is_finite() && step > 0.0 && top.is_finite()) {
        return values.iter().map(|&v| tick_label(log, v)).collect();
    }
    // The fewest decimals that write the step (in units of `scale`) exactly: 0.2 and 2.5 need one.
    let decimals = |scale: f64| -> usize {
        let m = step / scale;
        (0..12)
            .find(|&d| {
                let v = m * 10f64.powi(d);
                (v - v.round()).abs() <= 1e-6 * v.max(1.0)
            })
            .unwrap_or(12) as usize
    };
    if (1e-2..1e4).contains(&top) {
        let d = decimals(1.0);
        values
            .iter()
            .map(|&v| {
                let v = if v.abs() < 1e-9 * step { 0.0 } else { v };
                format!("{v:.d$}")
            })
            .collect()
    } else {
        let d = decimals(10f64.powi((top.log10() + 1e-9).floor() as i32));
        values
            .iter()
            .map(|&v| {
                if v.abs() < 1e-9 * step {
                    "0".to_string()
                } else {
                    format!("{v:.d$e}")
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_tick_labels_share_the_precision_of_the_step() {
        let l = |v: &[f64]| tick_labels(false, v);
        assert_eq!(
            l(&[-0.8, -0.6, -0.4, 0.0, 0.2]),
            ["-0.8", "-0.6", "-0.4", "0.0", "0.2"]
        );
        assert_eq!(l(&[-16.0, -14.0, -2.0]), ["-16", "-14", "-2"]);
        assert_eq!(l(&[2.5, 5.0, 7.5]), ["2.5", "5.0", "7.5"]);
        assert_eq!(l(&[0.25, 0.5]), ["0.25", "0.50"]);
        assert_eq!(l(&[1.0e-5, 1.5e-5, 2.0e-5]), ["1.0e-5", "1.5e-5", "2.0e-5"]);
        assert_eq!(l(&[-2e-5, 6e-22, 2e-5]), ["-2e-5", "0", "2e-5"]);
        assert_eq!(l(&[10000.0, 20000.0]), ["1e4", "2e4"]);
        // Round-off in plotters' key points (0.30000000000000004) does not reach the label.
        assert_eq!(l(&[0.1, 0.2, 0.1 + 0.2]), ["0.1", "0.2", "0.3"]);
        assert_eq!(tick_labels(true, &[-17.0, 0.0]), ["1e-17", "1"]);
    }

    #[test]
    fn ranges_are_the_data_extent() -> Result<(), PlotError> {
        let free = Axis::linear("x");
        assert_eq!(range_for(&free, (-5.0, 2.5), "x")?, (-5.0, 2.5));
        assert_eq!(range_for(&free, (2.0, 2.0), "x")?, (1.0, 3.0));
        let fixed = Axis::log("x").with_range(1e-3, 10.0);
        let (lo, hi) = range_for(&fixed, (0.0, 9.0), "x")?;
        assert!((lo + 3.0).abs() < 1e-15 && (hi - 1.0).abs() < 1e-15);
        for (lo, hi) in [(-5.0, 2.5), (-17.2, -1.6), (0.013, 0.77), (1.0, 12.0)] {
            let ticks = tick_values((lo, hi), 11);
            assert!(ticks.len() >= 3, "{ticks:?}");
            assert!(ticks.iter().all(|t| (lo..=hi).contains(t)), "{ticks:?}");
        }
        Ok(())
    }

    #[test]
    fn tick_labels_never_round_to_zero_or_show_round_off() {
        assert_eq!(tick_label(false, 0.004), "4e-3");
        assert_eq!(tick_label(false, 0.25), "0.25");
        assert_eq!(tick_label(false, -6e-17), "0");
        assert_eq!(tick_label(true, -17.0), "1e-17");
        assert_eq!(tick_label(false, 2.5), "2.5");
    }
}
