//! Velocity sources: anything that gives (U_R, U_phi, Omega_z) at (R, Theta).
//!
//! The particle's rigid-body motion depends only on its distance R from the singularity and its
//! orientation Theta (the angle from R-hat to d-hat), paper Eq. 7:
//!
//!   U_R / U0     = Gamma cos(Theta) - alpha (2 a^2/R^2 - (1 - beta) M(chi, R, Theta))   (7a)
//!   U_phi / U0   = sin(Theta) (Gamma - alpha (1 - beta) N(chi, R, Theta))              (7b)
//!   Omega_z a/U0 = -(3/2) alpha (1 - beta) sin(Theta) omega(chi, R, Theta)             (7c)
//!
//! [`VelocityField`] is what trajectories, fixed points, portraits and diagrams evaluate:
//! [`SeriesField`] wraps the analytic series of `janus-series` directly; [`crate::SolverField`]
//! implements the same trait over any route of `janus-particle`'s solver seam (the series, the
//! axisymmetric sphere and spheroid, the 3D Eq. 3 mesh), and everything in this crate works with it
//! unchanged.
//!
//! Units: lengths in a (the particle radius, a = 1), velocities in U0 (which may be negative), rates
//! in U0 / a. The mirror symmetry Theta -> -Theta maps (U_R, U_phi, Omega_z) to (U_R, -U_phi, -Omega_z).
//!
//! Tested by: `crates/dynamics/tests/lib.rs` (`mirror_symmetry`: Theta -> -Theta;
//! `time_reversal_under_u0_sign`: the sign of U0).

use crate::error::{finite, DynamicsError};
use janus_core::PlanarVelocity;
use janus_series::{JanusParticle, SeriesOptions};

/// A source of rigid-body velocities at (R, Theta). Must be usable from several threads.
pub trait VelocityField: Sync {
    /// (U_R, U_phi, Omega_z) at distance `r` > 1 and orientation `theta` (radians, any real value).
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, DynamicsError>;

    /// A typical speed (units of U0), used to make tolerances relative. Default 1.
    fn speed_scale(&self) -> f64 {
        1.0
    }

    /// A short description for logs and file headers.
    fn describe(&self) -> String {
        "velocity field".to_string()
    }

    /// The centre distance R_c(Theta) at which the singularity, on the ray at orientation `theta`, lies
    /// on the particle's surface: the field is defined for R > R_c(Theta) only. Default 1 (the unit
    /// sphere); a spheroid's depends on Theta ([`crate::SolverField`]).
    fn contact_radius(&self, _theta: f64) -> f64 {
        1.0
    }

    /// The distance from the singularity to the particle's surface (> 0 in the fluid): contact is
    /// gap -> 0. Default R - 1 (the unit sphere).
    fn gap(&self, r: f64, _theta: f64) -> f64 {
        r - 1.0
    }
}

/// The analytic series (paper Eq. 7 via `janus-series`) for one particle and singularity strength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesField {
    particle: JanusParticle,
    alpha: f64,
    options: SeriesOptions,
}

impl SeriesField {
    /// Janus balance `chi` in (-1, 1), mobility ratio `beta`, singularity strength `alpha` (the paper's
    /// alpha-tilde; > 0 source, < 0 sink) and characteristic velocity `u0`; default series options
    /// (tolerance 1e-12, corrected formulas).
    pub fn new(chi: f64, beta: f64, alpha: f64, u0: f64) -> Result<Self, DynamicsError> {
        let particle = JanusParticle::new(chi, beta, u0)?;
        Self::from_particle(particle, alpha, SeriesOptions::default())
    }

    /// Reuse an existing particle (B(chi) is computed once per particle).
    pub fn from_particle(
        particle: JanusParticle,
        alpha: f64,
        options: SeriesOptions,
    ) -> Result<Self, DynamicsError> {
        let alpha = finite("alpha", alpha)?;
        options.truncation.validate()?;
        Ok(Self {
            particle,
            alpha,
            options,
        })
    }

    /// The particle.
    pub fn particle(&self) -> &JanusParticle {
        &self.particle
    }

    /// The singularity strength alpha.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
}

impl VelocityField for SeriesField {
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, DynamicsError> {
        let v = self
            .particle
            .velocity(self.alpha, r, theta, &self.options)?
            .velocity;
        if !v.is_finite() {
            return Err(DynamicsError::NonFiniteVelocity { r, theta });
        }
        Ok(v)
    }

    fn speed_scale(&self) -> f64 {
        let g = self.particle.gamma().value.abs();
        self.particle.u0().abs() * g.max(1e-3)
    }

    fn describe(&self) -> String {
        format!(
            "series: chi = {}, beta = {}, alpha = {}, U0 = {}",
            self.particle.balance().chi(),
            self.particle.beta(),
            self.alpha,
            self.particle.u0()
        )
    }
}
