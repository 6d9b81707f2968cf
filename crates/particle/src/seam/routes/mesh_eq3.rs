//! The sphere's reciprocal-theorem formulas (paper Eq. 3) on the 3D curved-P2 Laplace BEM
//! ([`JanusBem`]) behind the seam: a fine mesh and the mesh one level coarser, each assembled and
//! factored once, so that every configuration is one right-hand side per mesh.
//!
//! Meshes: [`MeshSpec::new`] of the level (uniform, rim-conforming, exact sphere geometry, dense LU;
//! the cap flux solved on the meridian and added exactly, [`MeshSpec::flux_on_meridian`], its
//! default). A uniform mesh of edge h resolves the slip peak of width ~ R - 1 near contact only while
//! R - 1 >> h (level 3: h ~ 0.15), so the route is for gaps of order 1 and more.
//!
//! Error estimate: the Richardson estimate `|fine - coarse| / (2^p - 1)` with `p` =
//! [`RICHARDSON_ORDER`] (the batch engine's, docs/bem-laplace.md), the largest over the three
//! components. [`VelocitySolver::velocity_value`] solves the fine mesh alone.
//!
//! Accuracy (measured, `crates/particle/tests/seam.rs`, random box R/a in [1.2, 8]): level 2 against
//! the converged series within 2.2e-3 of max(|U|, |U0|) (the worst at R = 1.33, near contact), the
//! error at most 0.78 times the estimate.
//!
//! Cost (dev profile, 2 shared cores): level 3 (2034 DOF at chi = 0) about 1 s to mesh, assemble and
//! factor, level 2 (506 DOF) a tenth of that; one velocity about 1 ms on level 3.
//!
//! Tested by: `crates/particle/tests/seam.rs` (`the_mesh_route_is_the_janus_bem_and_its_estimate`).

use crate::batch::RICHARDSON_ORDER;
use crate::error::ParticleError;
use crate::seam::{
    same_chi, Configuration, Estimate, JanusShape, Route, SolveInfo, Solved, Source, VelocitySolver,
};
use crate::{richardson_error, JanusBem, MeshSpec, Singularity};
use janus_core::PlanarVelocity;
use std::time::Instant;

/// The fine level of [`velocity_solver`](super::velocity_solver)'s Eq. 3 route.
pub const DEFAULT_MESH_LEVEL: u32 = 3;

/// Paper Eq. 3 on the meshes of one level and the level below, for one balance chi (module doc).
#[derive(Debug)]
pub struct MeshEq3 {
    fine: JanusBem,
    coarse: JanusBem,
    level: u32,
    setup_s: f64,
}

impl MeshEq3 {
    /// Mesh, assemble and factor the particle of balance `chi` at `level` (at least 2) and at
    /// `level - 1`.
    pub fn new(chi: f64, level: u32) -> Result<Self, ParticleError> {
        if level < 2 {
            return Err(ParticleError::InvalidParameter {
                name: "level",
                value: f64::from(level),
                reason:
                    "the Eq. 3 route needs a level of at least 2 (its estimate solves level - 1)",
            });
        }
        let t0 = Instant::now();
        let fine = JanusBem::new(chi, &MeshSpec::new(level))?;
        let coarse = JanusBem::new(chi, &MeshSpec::new(level - 1))?;
        Ok(Self {
            fine,
            coarse,
            level,
            setup_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// The levels (fine, coarse).
    pub fn levels(&self) -> [u32; 2] {
        [self.level, self.level - 1]
    }

    /// Degrees of freedom (fine, coarse).
    pub fn dofs(&self) -> [usize; 2] {
        [self.fine.dofs(), self.coarse.dofs()]
    }

    /// The velocities on the fine and on the coarse mesh.
    pub fn level_velocities(
        &self,
        config: &Configuration,
    ) -> Result<[PlanarVelocity; 2], ParticleError> {
        same_chi(self.fine.chi(), config)?;
        Ok([solve(&self.fine, config)?, solve(&self.coarse, config)?])
    }
}

/// Eq. 3 on one mesh; free space is alpha = 0 (the singular part's exact zero), whose position then
/// only has to be outside.
fn solve(bem: &JanusBem, config: &Configuration) -> Result<PlanarVelocity, ParticleError> {
    let (alpha, r) = match config.source() {
        Source::Free => (0.0, 2.0),
        Source::Point { alpha, r } => (alpha, r),
    };
    bem.solve(Singularity {
        alpha,
        r,
        theta: config.theta(),
    })?
    .velocity(config.params())
}

impl VelocitySolver for MeshEq3 {
    fn route(&self) -> Route {
        Route::Eq3
    }
    fn shape(&self) -> JanusShape {
        JanusShape::Sphere
    }
    fn chi(&self) -> f64 {
        self.fine.chi()
    }
    fn setup_s(&self) -> f64 {
        self.setup_s
    }
    fn gap(&self, r: f64, _theta: f64) -> f64 {
        r - 1.0
    }

    fn velocity(&self, config: &Configuration) -> Result<Solved<PlanarVelocity>, ParticleError> {
        let t0 = Instant::now();
        let [fine, coarse] = self.level_velocities(config)?;
        let error = fine
            .components()
            .iter()
            .zip(coarse.components())
            .map(|(&f, c)| richardson_error(f, c, RICHARDSON_ORDER))
            .fold(0.0, f64::max);
        Ok(Solved {
            estimate: Estimate::estimated(fine, error),
            info: SolveInfo {
                dof: self.fine.dofs(),
                terms: 0,
                time_s: t0.elapsed().as_secs_f64(),
            },
        })
    }

    /// The fine mesh alone.
    fn velocity_value(&self, config: &Configuration) -> Result<PlanarVelocity, ParticleError> {
        same_chi(self.fine.chi(), config)?;
        solve(&self.fine, config)
    }
}
