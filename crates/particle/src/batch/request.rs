//! A BEM batch as `janus bem concentration|velocity` asks for it: the quantity, the optional mesh level
//! and grading, the route and the shape, checked against each other and completed with the defaults
//! into [`BatchOptions`], before any mesh is built.
//!
//! Defaults: the 3D mesh routes' level 3, grading 2 and the cap flux by the rim subtraction
//! ([`BatchOptions::default`], the seam's [`crate::MeshRouteOptions::default`]: the 3D method alone); the concentration batch by the axisymmetric method (every
//! azimuthal mode on the meridian, [`ConcentrationMethod::Axisymmetric`]), or with
//! [`ConcentrationMethod::Mesh`] on the Eq. 3 meshes. Checks, in order: a method for the velocity is
//! refused; a level, grading or cap-flux source on the velocity's axisymmetric route or the concentration's axisymmetric
//! method (which have no mesh) is refused; an aspect without the spheroid, the spheroid without an
//! aspect, the spheroid off the velocity's axisymmetric route or the concentration's axisymmetric
//! method and an aspect outside [`ASPECT_RANGE`] are refused; then [`BemBatch::new`]'s checks of the
//! level and grading. The errors name the settings by their `janus bem` flags. The plan
//! carries the memory the batch's rows hold ([`BemBatch::row_memory_estimate`]) so that the caller
//! can refuse it before any work, and the settings that change the batch's numbers (for a shard's
//! record).
//!
//! Tested by: `crates/particle/tests/batch_table/mod.rs` (`a_request_is_checked_and_completed_before_any_work`).

use super::{BatchError, BatchOptions, BemBatch, ConcentrationMethod};
use crate::error::ParticleError;
use crate::seam::{CapFluxSource, JanusShape, Route, ASPECT_RANGE};
use thiserror::Error;

/// What a batch computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The surface or exterior concentration of each case.
    Concentration,
    /// The velocity of each case.
    Velocity,
}

/// A batch as asked for, before its defaults and checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchRequest {
    /// What the batch computes.
    pub quantity: Quantity,
    /// Ring-generator level of the 3D mesh (default 3).
    pub level: Option<u32>,
    /// Rim grading of the 3D mesh (default 2).
    pub grading: Option<f64>,
    /// Where the 3D mesh takes the cap flux from (default [`CapFluxSource::Rim`]).
    pub cap_flux: Option<CapFluxSource>,
    /// The velocity route (the concentration batch ignores it).
    pub route: Route,
    /// The concentration method (default [`ConcentrationMethod::Axisymmetric`]; `None` for the
    /// velocity).
    pub method: Option<ConcentrationMethod>,
    /// Whether the particle is the equal-volume spheroid of `aspect` (else the unit sphere).
    pub spheroid: bool,
    /// The spheroid's aspect ratio `c / b`.
    pub aspect: Option<f64>,
}

/// A checked batch, ready to run once its memory is allowed.
#[derive(Debug)]
pub struct BatchPlan {
    /// The batch, no mesh built yet.
    pub batch: BemBatch,
    /// Estimated bytes one row holds ([`BemBatch::row_memory_estimate`] away from contact).
    pub memory_bytes: u64,
    /// What the memory is for, naming the setting that sets it.
    pub memory_what: String,
    /// The settings that change the numbers: `level`, `grading` (`-` on the axisymmetric velocity
    /// route and the concentration's axisymmetric method), `route` (`-` for the concentration), `shape`
    /// (`sphere` or `spheroid A`), `method` (`-` for the velocity) and `cap_flux` (`-` without a mesh).
    pub settings: [(&'static str, String); 6],
}

/// A request whose settings contradict each other, or a batch that cannot be set up.
#[derive(Debug, Error)]
pub enum RequestError {
    /// A mesh level or grading on the velocity's axisymmetric route.
    #[error(
        "--level, --grading and --cap-flux set the 3D mesh of --route eq3, resistance or full; the \
         default axisymmetric route has no mesh (its accuracy is in err_est)"
    )]
    MeshOptionsWithoutMesh,
    /// A mesh level or grading on the concentration's axisymmetric method.
    #[error(
        "--level, --grading and --cap-flux set the 3D mesh of --method mesh; the default \
         axisymmetric method has no mesh (its accuracy is in err_est)"
    )]
    MeshOptionsWithoutMeshMethod,
    /// A concentration method asked of the velocity.
    #[error("--method is for `bem concentration`; `bem velocity` chooses its solver with --route")]
    MethodForVelocity,
    /// An aspect ratio for the sphere.
    #[error(
        "--aspect {aspect} sets the spheroid of --shape spheroid; the default shape is the sphere"
    )]
    AspectWithoutSpheroid {
        /// The aspect ratio given.
        aspect: f64,
    },
    /// The spheroid without its aspect ratio.
    #[error("--shape spheroid needs --aspect (c/b in [1/4, 4])")]
    SpheroidWithoutAspect,
    /// The spheroid asked of a 3D mesh route or the concentration's mesh method.
    #[error(
        "--shape spheroid is for `bem velocity` on the axisymmetric route and `bem concentration` by \
         the axisymmetric method (the 3D mesh routes and --method mesh are sphere-only)"
    )]
    SpheroidRoute,
    /// An aspect ratio outside [`ASPECT_RANGE`] (or not a number).
    #[error("--aspect {aspect}: the spheroid's aspect ratio c/b must lie in [1/4, 4]")]
    Aspect {
        /// The aspect ratio given.
        aspect: f64,
    },
    /// The level or the grading is refused ([`BemBatch::new`]).
    #[error(transparent)]
    Batch(#[from] BatchError),
    /// The memory estimate's mesh is refused.
    #[error(transparent)]
    Particle(#[from] ParticleError),
}

impl BatchRequest {
    /// Check the request and complete it with the defaults (module doc); nothing is built.
    pub fn plan(&self) -> Result<BatchPlan, RequestError> {
        let velocity = self.quantity == Quantity::Velocity;
        if velocity && self.method.is_some() {
            return Err(RequestError::MethodForVelocity);
        }
        let method = self.method.unwrap_or_default();
        let mesh_options =
            self.level.is_some() || self.grading.is_some() || self.cap_flux.is_some();
        let axisymmetric = if velocity {
            if self.route == Route::Axisymmetric && mesh_options {
                return Err(RequestError::MeshOptionsWithoutMesh);
            }
            self.route == Route::Axisymmetric
        } else {
            if method == ConcentrationMethod::Axisymmetric && mesh_options {
                return Err(RequestError::MeshOptionsWithoutMeshMethod);
            }
            method == ConcentrationMethod::Axisymmetric
        };
        let shape = match (self.spheroid, self.aspect) {
            (false, None) => JanusShape::Sphere,
            (false, Some(aspect)) => return Err(RequestError::AspectWithoutSpheroid { aspect }),
            (true, None) => return Err(RequestError::SpheroidWithoutAspect),
            (true, Some(_)) if !axisymmetric => return Err(RequestError::SpheroidRoute),
            (true, Some(aspect)) => {
                let (lo, hi) = ASPECT_RANGE;
                if !(aspect >= lo && aspect <= hi) {
                    return Err(RequestError::Aspect { aspect });
                }
                JanusShape::Spheroid { aspect }
            }
        };
        let defaults = BatchOptions::default();
        let level = self.level.unwrap_or(defaults.level);
        let grading = self.grading.unwrap_or(defaults.grading);
        let batch = BemBatch::new(BatchOptions {
            level,
            grading,
            route: if velocity { self.route } else { Route::Eq3 },
            shape,
            method,
            cap_flux: self.cap_flux.unwrap_or(defaults.cap_flux),
        })?;
        let all_modes = !velocity && axisymmetric;
        let memory_bytes = if all_modes {
            BemBatch::all_modes_memory_estimate()
        } else {
            batch.row_memory_estimate(0.0)?
        };
        let memory_what = match shape {
            _ if all_modes => {
                "the axisymmetric method (its dense meridian operators of every azimuthal mode)"
                    .to_string()
            }
            JanusShape::Spheroid { .. } => {
                "the spheroid's axisymmetric route (its dense meridian Stokes operators)"
                    .to_string()
            }
            JanusShape::Sphere if axisymmetric => {
                "the axisymmetric route (its dense meridian operators)".to_string()
            }
            JanusShape::Sphere => format!(
                "--level {level} (the dense BEM matrices of levels {level} and {} of one row)",
                level.saturating_sub(1).max(1)
            ),
        };
        let (level_name, grading_name, cap_flux_name) = if axisymmetric {
            ("-".to_string(), "-".to_string(), "-")
        } else {
            let cap_flux = match batch.options().cap_flux {
                CapFluxSource::Rim => "rim",
                CapFluxSource::Mesh => "mesh",
                CapFluxSource::Meridian => "meridian",
            };
            (level.to_string(), grading.to_string(), cap_flux)
        };
        let route_name = if velocity {
            format!("{:?}", self.route)
        } else {
            "-".into()
        };
        let shape_name = match shape {
            JanusShape::Sphere => "sphere".to_string(),
            JanusShape::Spheroid { aspect } => format!("spheroid {aspect}"),
        };
        let method_name = match (velocity, method) {
            (true, _) => "-",
            (false, ConcentrationMethod::Axisymmetric) => "axisymmetric",
            (false, ConcentrationMethod::Mesh) => "mesh",
        };
        Ok(BatchPlan {
            batch,
            memory_bytes,
            memory_what,
            settings: [
                ("level", level_name),
                ("grading", grading_name),
                ("route", route_name),
                ("shape", shape_name),
                ("method", method_name.to_string()),
                ("cap_flux", cap_flux_name.to_string()),
            ],
        })
    }
}
