//! The (R, Theta) phase portrait: the direction field of F = (dR/dt, dTheta/dt) (paper Eq. 1 with
//! Theta = gamma - phi; tops of Figs. 4-6) on a regular grid.

use crate::error::{finite, DynamicsError};
use crate::field::VelocityField;
use rayon::prelude::*;
use serde::Serialize;

/// A regular grid in (R, Theta).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PortraitGrid {
    /// R range (R > 1).
    pub r_range: (f64, f64),
    /// Theta range (radians).
    pub theta_range: (f64, f64),
    /// Points along R.
    pub n_r: usize,
    /// Points along Theta.
    pub n_theta: usize,
}

impl Default for PortraitGrid {
    fn default() -> Self {
        Self {
            r_range: (1.05, 12.0),
            theta_range: (-std::f64::consts::PI, std::f64::consts::PI),
            n_r: 40,
            n_theta: 48,
        }
    }
}

/// One grid point of the direction field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FieldSample {
    /// R.
    pub r: f64,
    /// Theta.
    pub theta: f64,
    /// dR/dt.
    pub dr_dt: f64,
    /// dTheta/dt.
    pub dtheta_dt: f64,
    /// U_phi.
    pub u_phi: f64,
}

/// F on the grid (cell-centred: point k of n lies at lo + (k + 1/2)(hi - lo)/n), Theta fastest.
pub fn direction_field(
    field: &dyn VelocityField,
    grid: &PortraitGrid,
) -> Result<Vec<FieldSample>, DynamicsError> {
    let (r0, r1) = (
        finite("r_min", grid.r_range.0)?,
        finite("r_max", grid.r_range.1)?,
    );
    let (t0, t1) = (
        finite("theta_min", grid.theta_range.0)?,
        finite("theta_max", grid.theta_range.1)?,
    );
    if r0 <= 1.0 {
        return Err(DynamicsError::OutOfRange {
            name: "r_min",
            value: r0,
            requirement: "must exceed 1",
        });
    }
    if r0 >= r1 {
        return Err(DynamicsError::EmptyRange {
            name: "r",
            lo: r0,
            hi: r1,
        });
    }
    if t0 >= t1 {
        return Err(DynamicsError::EmptyRange {
            name: "theta",
            lo: t0,
            hi: t1,
        });
    }
    for (name, v) in [("n_r", grid.n_r), ("n_theta", grid.n_theta)] {
        if v < 2 {
            return Err(DynamicsError::GridTooSmall {
                name,
                value: v,
                min: 2,
            });
        }
    }
    let pts: Vec<(f64, f64)> = (0..grid.n_r)
        .flat_map(|i| {
            let r = r0 + (r1 - r0) * (i as f64 + 0.5) / grid.n_r as f64;
            (0..grid.n_theta)
                .map(move |k| (r, t0 + (t1 - t0) * (k as f64 + 0.5) / grid.n_theta as f64))
        })
        .collect();
    pts.par_iter()
        .map(|&(r, theta)| {
            let v = field.velocity(r, theta)?;
            Ok(FieldSample {
                r,
                theta,
                dr_dt: v.u_r,
                dtheta_dt: v.theta_rate(r),
                u_phi: v.u_phi,
            })
        })
        .collect()
}
