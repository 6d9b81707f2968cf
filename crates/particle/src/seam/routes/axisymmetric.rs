//! The sphere on the axisymmetric solver ([`AxisymmetricJanus`]: Eq. 3 in adjoint form, the rim on
//! graded meridian panels) behind the seam; the error is the fine cut against a coarser one.

use crate::error::ParticleError;
use crate::seam::{Configuration, JanusShape, Route, SolveInfo, Solved, Source, VelocitySolver};
use crate::AxisymmetricJanus;
use janus_core::PlanarVelocity;
use std::time::Instant;

impl VelocitySolver for AxisymmetricJanus {
    fn route(&self) -> Route {
        Route::Axisymmetric
    }
    fn shape(&self) -> JanusShape {
        JanusShape::Sphere
    }
    fn chi(&self) -> f64 {
        AxisymmetricJanus::chi(self)
    }
    fn setup_s(&self) -> f64 {
        AxisymmetricJanus::setup_s(self)
    }
    fn gap(&self, r: f64, _theta: f64) -> f64 {
        r - 1.0
    }

    fn velocity(&self, config: &Configuration) -> Result<Solved<PlanarVelocity>, ParticleError> {
        let t0 = Instant::now();
        // Free space: alpha = 0 skips the singular functionals; the distance only has to be outside.
        let (alpha, r) = match config.source() {
            Source::Free => (0.0, 2.0),
            Source::Point { alpha, r } => (alpha, r),
        };
        let v = AxisymmetricJanus::velocity(self, config.params(), alpha, r, config.theta())?;
        Ok(Solved {
            estimate: v,
            info: SolveInfo {
                dof: 2 * self.unknowns(),
                terms: 0,
                time_s: t0.elapsed().as_secs_f64(),
            },
        })
    }
}
