//! The Janus spheroid's fields behind the field seam: [`SpheroidFields`] (the concentration and the
//! flow of an on-axis or free configuration on the axisymmetric solvers) with the velocities of
//! [`AxisymmetricStokesJanus`] (the resistance route at any Theta, the full route).
//!
//! The resistance velocity is always computed (it is cheap and holds off the axis too); the full
//! route's comes with the fields when a field point is requested, else from
//! [`AxisymmetricStokesJanus::velocity`] when the velocities are; its estimated error is its difference
//! to the resistance route (the two agree to 2e-12 on the separable references,
//! [`crate::spheroid_field`]). Field values have no pointwise error ([`PointValues::error`] `None`);
//! their accuracy is [`crate::spheroid_field`]'s. No surface fields.
//!
//! Tested by: `crates/scene/tests/spheroid.rs` (`spheroid_scene_runs_on_the_axisymmetric_solvers`:
//! the scene's fields against [`SpheroidFields`] and the velocities).

use super::field_solver::{placement, velocity_difference};
use super::{
    same_chi, Configuration, Estimate, FieldFrame, FieldInfo, FieldRequest, FieldSolver,
    FieldVelocities, PointValues,
};
use crate::error::ParticleError;
use crate::surface_field::SurfaceField;
use crate::{AxisymmetricStokesJanus, SpheroidFields};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::time::Instant;

/// One configuration of the Janus spheroid solved for what a [`FieldRequest`] asks (module doc).
#[derive(Debug)]
pub struct SpheroidFieldSolver<'a> {
    config: Configuration,
    fields: Option<SpheroidFields<'a>>,
    velocities: FieldVelocities,
    info: FieldInfo,
}

impl<'a> SpheroidFieldSolver<'a> {
    /// Solve `config` (its chi must be the solver's) on `janus`: the resistance velocity always, the
    /// fields when `request.fields` (on-axis singularity or free space), the full route's velocity
    /// with the fields or when `request.velocities`.
    pub fn new(
        janus: &'a AxisymmetricStokesJanus,
        config: &Configuration,
        request: &FieldRequest,
    ) -> Result<Self, ParticleError> {
        same_chi(janus.chi(), config)?;
        let (alpha, r) = placement(config);
        let (params, theta) = (config.params(), config.theta());
        let timings = janus.timings();
        let mut info = FieldInfo {
            laplace_dof: janus.source_nodes(),
            stokes_dof: 3 * janus.nodes(),
            laplace_setup_s: timings.laplace_s,
            stokes_setup_s: timings.stokes_s,
            ..FieldInfo::default()
        };
        let t = Instant::now();
        let by_parts = janus.resistance_velocity(params, alpha, r, theta)?;
        info.laplace_solve_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let (fields, full) = if request.fields {
            let fields = SpheroidFields::new(janus, params, alpha, r, theta)?;
            let (full, check) = (fields.velocity(), fields.resistance_velocity());
            let error = velocity_difference(&full, &check);
            (Some(fields), Some(Estimate::estimated(full, error)))
        } else if request.velocities {
            let full = janus.velocity(params, alpha, r, theta)?.full;
            let error = velocity_difference(&full, &by_parts);
            (None, Some(Estimate::estimated(full, error)))
        } else {
            (None, None)
        };
        info.stokes_solve_s = t.elapsed().as_secs_f64();
        Ok(Self {
            config: *config,
            fields,
            velocities: FieldVelocities {
                by_parts: Some(by_parts),
                full,
                ..FieldVelocities::default()
            },
            info,
        })
    }

    /// The solved fields (`None` without a field request).
    pub fn fields(&self) -> Option<&SpheroidFields<'a>> {
        self.fields.as_ref()
    }

    fn solved(&self) -> Result<&SpheroidFields<'a>, ParticleError> {
        self.fields.as_ref().ok_or(ParticleError::NotSetUp {
            what: "spheroid's fields (the solver was set up without a field request)",
        })
    }
}

impl FieldSolver for SpheroidFieldSolver<'_> {
    fn configuration(&self) -> &Configuration {
        &self.config
    }

    fn info(&self) -> FieldInfo {
        self.info
    }

    fn velocities(&self) -> FieldVelocities {
        self.velocities
    }

    fn concentration(&self, points: &[Vector3<f64>]) -> Result<PointValues<f64>, ParticleError> {
        let fields = self.solved()?;
        let t = Instant::now();
        let values = points
            .par_iter()
            .map(|x| fields.concentration(x))
            .collect::<Result<_, _>>()?;
        Ok(PointValues {
            values,
            error: None,
            time_s: t.elapsed().as_secs_f64(),
        })
    }

    fn flow(
        &self,
        points: &[Vector3<f64>],
        frame: FieldFrame,
    ) -> Result<PointValues<[f64; 3]>, ParticleError> {
        let fields = self.solved()?;
        let t = Instant::now();
        let values = points
            .par_iter()
            .map(|x| fields.flow(x, frame).map(|v| [v.x, v.y, v.z]))
            .collect::<Result<_, _>>()?;
        Ok(PointValues {
            values,
            error: None,
            time_s: t.elapsed().as_secs_f64(),
        })
    }

    fn surface(&self) -> Result<Option<SurfaceField>, ParticleError> {
        Ok(None)
    }
}
