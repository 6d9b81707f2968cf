//! Typed errors of the dynamics crate. Every variant carries the offending value.

use janus_particle::ParticleError;
use janus_series::SeriesError;
use thiserror::Error;

/// What can go wrong when integrating trajectories or searching for fixed points.
#[derive(Debug, Error)]
pub enum DynamicsError {
    /// The velocity source rejected its input.
    #[error(transparent)]
    Series(#[from] SeriesError),
    /// A parameter or initial value is NaN or infinite.
    #[error("`{name}` must be finite, got {value}")]
    NonFinite {
        /// Name of the parameter, as in the CLI.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter is outside its allowed range.
    #[error("`{name}` = {value} is not allowed: {requirement}")]
    OutOfRange {
        /// Name of the parameter, as in the CLI.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// A range whose lower end is not below its upper end.
    #[error("range `{name}` must satisfy lo < hi, got [{lo}, {hi}]")]
    EmptyRange {
        /// Name of the range.
        name: &'static str,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// A grid needs more points.
    #[error("grid `{name}` needs at least {min} points, got {value}")]
    GridTooSmall {
        /// Name of the grid.
        name: &'static str,
        /// Points given.
        value: usize,
        /// Minimum.
        min: usize,
    },
    /// A velocity solver of `janus-particle` failed (set-up, input or solve: the boundary-element
    /// routes and the series behind the seam); the detail is the solver's error.
    #[error("velocity solver")]
    Bem(#[from] ParticleError),
    /// The velocity source returned a non-finite velocity.
    #[error("non-finite velocity at R = {r}, Theta = {theta}")]
    NonFiniteVelocity {
        /// Distance.
        r: f64,
        /// Orientation.
        theta: f64,
    },
    /// The adaptive step size fell below the resolvable limit.
    #[error("step size underflow at t = {t} (h = {h}, R = {r})")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// Step size tried.
        h: f64,
        /// Distance reached.
        r: f64,
    },
}

/// Check that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, DynamicsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(DynamicsError::NonFinite { name, value })
    }
}

/// Check a radial range in the fluid, `1 < lo < hi` (ends already checked finite): else
/// [`DynamicsError::OutOfRange`] naming `r_min` with `requirement`, or [`DynamicsError::EmptyRange`]
/// naming `range`.
pub(crate) fn radial_range(
    lo: f64,
    hi: f64,
    range: &'static str,
    requirement: &'static str,
) -> Result<(), DynamicsError> {
    if lo <= 1.0 {
        return Err(DynamicsError::OutOfRange {
            name: "r_min",
            value: lo,
            requirement,
        });
    }
    if lo >= hi {
        return Err(DynamicsError::EmptyRange {
            name: range,
            lo,
            hi,
        });
    }
    Ok(())
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, DynamicsError> {
    let v = finite(name, value)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(DynamicsError::OutOfRange {
            name,
            value,
            requirement: "must be > 0",
        })
    }
}
