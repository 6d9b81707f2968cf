//! The deterministic velocities that drive the noisy particle: the [`Drift`] trait and its
//! implementations.
//!
//! Frame (the solver seam's): `R-hat` points from the source to the particle's centre, `Theta` in
//! `[0, pi]` is the angle from `R-hat` to the axis `d-hat`, `phi-hat` is the unit vector normal to
//! `R-hat` in the plane of `R-hat` and `d-hat` with `d-hat = cos(Theta) R-hat + sin(Theta) phi-hat`,
//! and `z-hat = R-hat x phi-hat`. A drift returns `(U_R, U_phi, Omega_z)`: the velocity
//! `U = U_R R-hat + U_phi phi-hat` and the angular velocity `Omega = Omega_z z-hat`, in units of U0
//! (Omega in U0 / a). By the symmetry about the source these three numbers at `(R, Theta)` give the
//! velocity of every position and orientation.
//!
//! - [`SolverDrift`]: any [`VelocitySolver`] of the seam (the series, a boundary-element route)
//!   through its [`VelocitySolver::velocity_value`]. Near contact it evaluates the solver at
//!   `max(R, r_min)`, `r_min = 1.01` by default ([`CERTIFIED_MIN_R`]): below it the series' error
//!   budget is not certified (and the series is not defined at `R <= 1`), so within `r_min - 1` of
//!   contact the drift is the one at `r_min` with the same Theta (a frozen-velocity layer, settable
//!   down to any `r_min > 1`).
//! - [`VelocityTable`]: the certified Chebyshev table of one particle (`velocity_table.rs`, error
//!   bound <= 1e-9 of the row scale, ~1 us per value against ~5 us for the series), frozen below its
//!   own `r_min` in the same way.
//! - [`JanusDrift`]: the model's particle by the series or by its table, chosen at run time (the
//!   command line's `--drift series|table`).
//! - [`Planar`]: any [`Drift`] as the Fokker-Planck side's [`PlanarDrift`], the same velocities
//!   (frozen below `r_min` as the drift is), so that the backward Kolmogorov and Fokker-Planck
//!   solves and the Langevin ensemble see one model down to contact.
//! - [`ZeroDrift`]: no velocity (pure diffusion).
//! - [`SelfPropulsion`]: `U = u0 d-hat`, `Omega = 0`: the free active Brownian particle.
//!
//! Tested by: `crates/brownian/tests/langevin/drift.rs` (`the_series_drift_is_the_seam_value`,
//! `the_drift_clamps_below_r_min`, `self_propulsion_points_along_the_axis`,
//! `the_table_drift_is_the_series_drift` (also through [`JanusDrift::table`] and [`Planar`]),
//! `the_janus_drift_is_its_parts`).

use crate::error::{finite, BrownianError};
use crate::kolmogorov::{DriftFailure, PlanarDrift};
use crate::model::BrownianModel;
use crate::velocity_table::{TableOptions, VelocityTable};
use janus_core::PlanarVelocity;
use janus_particle::{Configuration, SeriesSolver, VelocitySolver};
use std::ops::Deref;
use std::sync::Arc;

/// The smallest centre distance at which [`SolverDrift`] evaluates its solver by default: the
/// lower end of the range `R >= 1.01` over which the series' error budget is certified.
pub const CERTIFIED_MIN_R: f64 = 1.01;

/// The deterministic velocity `(U_R, U_phi, Omega_z)` at centre distance `r` (> 0) and orientation
/// `theta` (radians, in `[0, pi]` from the integrator), in the frame of the module doc.
pub trait Drift: Send + Sync {
    /// The velocity at `(r, theta)`.
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, BrownianError>;
}

impl<T: Drift + ?Sized> Drift for &T {
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, BrownianError> {
        (**self).velocity(r, theta)
    }
}

impl<T: Drift + ?Sized> Drift for Arc<T> {
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, BrownianError> {
        (**self).velocity(r, theta)
    }
}

/// A velocity solver of the seam as a drift: the particle of a [`BrownianModel`] next to its
/// source, the solver's value at `(max(r, r_min), theta)`.
#[derive(Debug, Clone)]
pub struct SolverDrift<S> {
    solver: S,
    particle: Configuration,
    alpha: f64,
    r_min: f64,
}

impl SolverDrift<Arc<SeriesSolver>> {
    /// The analytic series at its default truncation for the model's particle.
    pub fn series(model: &BrownianModel) -> Result<Self, BrownianError> {
        let solver = Arc::new(SeriesSolver::new(model.params().chi())?);
        Self::new(solver, model)
    }
}

impl<S> SolverDrift<S>
where
    S: Deref + Send + Sync,
    S::Target: VelocitySolver,
{
    /// The solver (set up for the model's chi, else [`BrownianError::ChiMismatch`]) driving the
    /// model's particle, with `r_min` = [`CERTIFIED_MIN_R`].
    pub fn new(solver: S, model: &BrownianModel) -> Result<Self, BrownianError> {
        let chi = model.params().chi();
        if solver.chi() != chi {
            return Err(BrownianError::ChiMismatch {
                model: chi,
                solver: solver.chi(),
            });
        }
        Ok(Self {
            solver,
            particle: model.configuration()?,
            alpha: model.alpha(),
            r_min: CERTIFIED_MIN_R,
        })
    }

    /// The same drift frozen below another `r_min` (finite, > 1).
    pub fn with_r_min(self, r_min: f64) -> Result<Self, BrownianError> {
        let r_min = finite("r_min", r_min)?;
        if r_min <= 1.0 {
            return Err(BrownianError::InvalidParameter {
                name: "r_min",
                value: r_min,
                reason: "must be > 1 (the series is not defined at contact)",
            });
        }
        Ok(Self { r_min, ..self })
    }

    /// The distance below which the drift is frozen.
    pub fn r_min(&self) -> f64 {
        self.r_min
    }
}

impl<S> Drift for SolverDrift<S>
where
    S: Deref + Send + Sync,
    S::Target: VelocitySolver,
{
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, BrownianError> {
        let config = self.particle.at(self.alpha, r.max(self.r_min), theta)?;
        let v = self.solver.velocity_value(&config)?;
        checked(v, r, theta)
    }
}

impl Drift for VelocityTable {
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, BrownianError> {
        let r_min = self.options().r_min;
        let [u_r, u_phi, omega_z] = VelocityTable::velocity(self, r.max(r_min), theta)?.velocity;
        checked(PlanarVelocity::new(u_r, u_phi, omega_z), r, theta)
    }
}

/// The model's particle driven by the analytic series or by its certified table (both frozen below
/// their `r_min`, 1.01 by default): the choice of the command line's `--drift`.
#[derive(Debug, Clone)]
pub enum JanusDrift {
    /// The series at its default truncation ([`SolverDrift::series`]).
    Series(SolverDrift<Arc<SeriesSolver>>),
    /// The certified Chebyshev table ([`VelocityTable`]).
    Table(Arc<VelocityTable>),
}

impl JanusDrift {
    /// The series drift of the model's particle.
    pub fn series(model: &BrownianModel) -> Result<Self, BrownianError> {
        Ok(Self::Series(SolverDrift::series(model)?))
    }

    /// The table of the model's particle, built with `options` (about 11 s at the default on 2
    /// cores: 46 080 series calls).
    pub fn table(model: &BrownianModel, options: TableOptions) -> Result<Self, BrownianError> {
        let p = model.params();
        let table = VelocityTable::build(p.chi(), p.beta(), model.alpha(), p.u0(), options)?;
        Ok(Self::Table(Arc::new(table)))
    }

    /// `"series"` or `"table"`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Series(_) => "series",
            Self::Table(_) => "table",
        }
    }
}

impl Drift for JanusDrift {
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, BrownianError> {
        match self {
            Self::Series(d) => d.velocity(r, theta),
            Self::Table(t) => Drift::velocity(&**t, r, theta),
        }
    }
}

/// A Langevin [`Drift`] as the Fokker-Planck side's [`PlanarDrift`]: `(U_R, U_phi, Omega_z)` at
/// `(R, Theta)`, the same numbers (frozen below the drift's `r_min`, so defined down to contact).
#[derive(Debug, Clone, Copy)]
pub struct Planar<D>(pub D);

impl<D: Drift> PlanarDrift for Planar<D> {
    fn planar_velocity(&self, r: f64, theta: f64) -> Result<[f64; 3], DriftFailure> {
        let v = self.0.velocity(r, theta)?;
        Ok([v.u_r, v.u_phi, v.omega_z])
    }
}

/// No velocity: pure diffusion.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ZeroDrift;

impl Drift for ZeroDrift {
    fn velocity(&self, _r: f64, _theta: f64) -> Result<PlanarVelocity, BrownianError> {
        Ok(PlanarVelocity::new(0.0, 0.0, 0.0))
    }
}

/// Self-propulsion `U = u0 d-hat` without rotation: `(u0 cos(Theta), u0 sin(Theta), 0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfPropulsion {
    u0: f64,
}

impl SelfPropulsion {
    /// Swimming speed `u0` (finite, any sign).
    pub fn new(u0: f64) -> Result<Self, BrownianError> {
        Ok(Self {
            u0: finite("u0", u0)?,
        })
    }
}

impl Drift for SelfPropulsion {
    fn velocity(&self, _r: f64, theta: f64) -> Result<PlanarVelocity, BrownianError> {
        let (s, c) = theta.sin_cos();
        Ok(PlanarVelocity::new(self.u0 * c, self.u0 * s, 0.0))
    }
}

fn checked(v: PlanarVelocity, r: f64, theta: f64) -> Result<PlanarVelocity, BrownianError> {
    if v.u_r.is_finite() && v.u_phi.is_finite() && v.omega_z.is_finite() {
        Ok(v)
    } else {
        Err(BrownianError::NonFiniteDrift { r, theta })
    }
}
