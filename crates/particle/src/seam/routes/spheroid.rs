//! The Janus spheroid on the axisymmetric Laplace and Stokes solvers ([`SpheroidJanus`]: the
//! resistance route with the body's own tractions) behind the seam; the error is the fine cut against
//! a coarser one plus the rounding floor.

use crate::error::ParticleError;
use crate::seam::{
    same_chi, Configuration, JanusShape, Route, SolveInfo, Solved, Source, VelocitySolver,
};
use crate::SpheroidJanus;
use janus_core::PlanarVelocity;
use std::time::Instant;

impl VelocitySolver for SpheroidJanus {
    fn route(&self) -> Route {
        Route::Axisymmetric
    }
    fn shape(&self) -> JanusShape {
        JanusShape::Spheroid {
            aspect: self.aspect(),
        }
    }
    fn chi(&self) -> f64 {
        SpheroidJanus::chi(self)
    }
    fn setup_s(&self) -> f64 {
        SpheroidJanus::setup_s(self)
    }
    fn gap(&self, r: f64, theta: f64) -> f64 {
        SpheroidJanus::gap(self, r, theta)
    }

    fn velocity(&self, config: &Configuration) -> Result<Solved<PlanarVelocity>, ParticleError> {
        same_chi(SpheroidJanus::chi(self), config)?;
        let t0 = Instant::now();
        let (alpha, r) = singularity(config);
        let v = SpheroidJanus::velocity(self, config.params(), alpha, r, config.theta())?;
        Ok(Solved {
            estimate: v,
            info: SolveInfo {
                dof: self.unknowns(),
                terms: 0,
                time_s: t0.elapsed().as_secs_f64(),
            },
        })
    }

    /// The fine cut alone.
    fn velocity_value(&self, config: &Configuration) -> Result<PlanarVelocity, ParticleError> {
        same_chi(SpheroidJanus::chi(self), config)?;
        let (alpha, r) = singularity(config);
        self.fine()
            .resistance_velocity(config.params(), alpha, r, config.theta())
    }
}

/// The singularity's strength and distance: free space is alpha = 0, whose position then only has to
/// be outside the body.
fn singularity(config: &Configuration) -> (f64, f64) {
    match config.source() {
        Source::Free => (0.0, 1e3),
        Source::Point { alpha, r } => (alpha, r),
    }
}
