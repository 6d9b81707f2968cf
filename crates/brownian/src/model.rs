//! The parameters of the noisy particle: the Janus particle (chi, beta, U0), the source strength
//! alpha, and the diffusion coefficients from the Peclet number.
//!
//! Units: lengths in the radius a = 1; velocities in the unit the solver reports them in (U0, so
//! `|u0| = 1` is the usual choice); time in a / |U0|. The Peclet number is `Pe = |U0| a / D_t`, so
//! `D_t = |u0| / Pe` (`1 / Pe` at `|u0| = 1`); the rotational diffusion coefficient is the
//! Stokes-Einstein sphere's `D_r = 3 D_t / (4 a^2)` unless set apart (any finite `D_r >= 0`).
//!
//! Tested by: `crates/brownian/tests/langevin/model.rs` (`the_model_checks_every_argument`,
//! `the_default_rotational_diffusion_is_stokes_einstein`).

use crate::error::{finite, non_negative, positive, BrownianError};
use janus_core::JanusParams;
use janus_particle::Configuration;

/// The translational and rotational diffusion coefficients, `D_t` in a^2 per time unit and `D_r`
/// in rad^2 per time unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diffusion {
    d_t: f64,
    d_r: f64,
}

impl Diffusion {
    /// Any finite `d_t >= 0`, `d_r >= 0` (0 switches that noise off).
    pub fn new(d_t: f64, d_r: f64) -> Result<Self, BrownianError> {
        Ok(Self {
            d_t: non_negative("d_t", d_t)?,
            d_r: non_negative("dr", d_r)?,
        })
    }

    /// The Stokes-Einstein sphere: `D_r = 3 D_t / 4` (radius 1).
    pub fn stokes_einstein(d_t: f64) -> Result<Self, BrownianError> {
        let d_t = non_negative("d_t", d_t)?;
        Self::new(d_t, 0.75 * d_t)
    }

    /// No noise at all (the deterministic limit).
    pub fn none() -> Self {
        Self { d_t: 0.0, d_r: 0.0 }
    }

    /// The translational diffusion coefficient `D_t`.
    pub fn d_t(&self) -> f64 {
        self.d_t
    }

    /// The rotational diffusion coefficient `D_r`.
    pub fn d_r(&self) -> f64 {
        self.d_r
    }
}

/// The particle, its source and its noise: everything the Langevin and the Fokker-Planck sides
/// need. Built by [`BrownianModel::new`], every argument checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrownianModel {
    params: JanusParams,
    alpha: f64,
    pe: f64,
    diffusion: Diffusion,
}

impl BrownianModel {
    /// The particle (`chi` in (-1, 1), finite `beta`, finite non-zero `u0`), the source strength
    /// `alpha` (the paper's alpha-tilde, finite, 0 for free space) and the Peclet number `pe`
    /// (finite, > 0), with the Stokes-Einstein `D_r`.
    pub fn new(chi: f64, beta: f64, alpha: f64, u0: f64, pe: f64) -> Result<Self, BrownianError> {
        let params = JanusParams::new(chi, beta, u0)?;
        let alpha = finite("alpha", alpha)?;
        let pe = positive("pe", pe)?;
        let diffusion = Diffusion::stokes_einstein(u0.abs() / pe)?;
        Ok(Self {
            params,
            alpha,
            pe,
            diffusion,
        })
    }

    /// The same model with the rotational diffusion coefficient set apart (finite, >= 0).
    pub fn with_rotational_diffusion(self, d_r: f64) -> Result<Self, BrownianError> {
        Ok(Self {
            diffusion: Diffusion::new(self.diffusion.d_t, d_r)?,
            ..self
        })
    }

    /// The particle's parameters (chi, beta, U0).
    pub fn params(&self) -> &JanusParams {
        &self.params
    }

    /// The source strength alpha (0: free space).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The Peclet number `|U0| a / D_t`.
    pub fn pe(&self) -> f64 {
        self.pe
    }

    /// The diffusion coefficients.
    pub fn diffusion(&self) -> Diffusion {
        self.diffusion
    }

    /// The seam's configuration of the particle in free space at Theta = 0 (placed by
    /// [`Configuration::at`]).
    pub fn configuration(&self) -> Result<Configuration, BrownianError> {
        Ok(Configuration::free(self.params, 0.0)?)
    }
}
