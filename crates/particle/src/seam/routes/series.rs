//! The analytic series (paper Eq. 7, `janus-series`) behind the seam: a rigorous truncation bound.

use crate::error::ParticleError;
use crate::seam::{
    same_chi, Configuration, Estimate, JanusShape, Route, SolveInfo, Solved, Source, VelocitySolver,
};
use janus_core::PlanarVelocity;
use janus_series::{JanusParticle, SeriesOptions};
use std::time::Instant;

/// The series for the unit sphere of one balance chi, at the given truncation (default: the
/// tolerance of [`SeriesOptions::default`]). The error is the series' bound, which covers
/// truncation, B(chi) and rounding; whether the requested tolerance was met is the series' own
/// report (`janus_series::SeriesVelocity::converged`), which callers that need it ask of
/// `janus-series` directly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesSolver {
    chi: f64,
    options: SeriesOptions,
}

impl SeriesSolver {
    /// The series at its default truncation.
    pub fn new(chi: f64) -> Result<Self, ParticleError> {
        Self::with_options(chi, SeriesOptions::default())
    }

    /// The series at a chosen truncation and formula.
    pub fn with_options(chi: f64, options: SeriesOptions) -> Result<Self, ParticleError> {
        let chi = janus_core::error::janus_balance(chi)?;
        Ok(Self { chi, options })
    }
}

impl VelocitySolver for SeriesSolver {
    fn route(&self) -> Route {
        Route::Series
    }
    fn shape(&self) -> JanusShape {
        JanusShape::Sphere
    }
    fn chi(&self) -> f64 {
        self.chi
    }
    fn setup_s(&self) -> f64 {
        0.0
    }
    fn gap(&self, r: f64, _theta: f64) -> f64 {
        r - 1.0
    }

    fn velocity(&self, config: &Configuration) -> Result<Solved<PlanarVelocity>, ParticleError> {
        same_chi(self.chi, config)?;
        let t0 = Instant::now();
        let particle = JanusParticle::from_params(*config.params());
        let v = match config.source() {
            // No singularity: the series' exact zero of the singular part (any R outside).
            Source::Free => particle.velocity(0.0, 2.0, config.theta(), &self.options)?,
            Source::Point { alpha, r } => {
                particle.velocity(alpha, r, config.theta(), &self.options)?
            }
        };
        Ok(Solved {
            estimate: Estimate::bounded(v.velocity, v.err_bound),
            info: SolveInfo {
                dof: 0,
                terms: v.terms,
                time_s: t0.elapsed().as_secs_f64(),
            },
        })
    }
}
