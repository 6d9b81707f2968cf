//! The routes behind [`VelocitySolver`]: one file per route, and [`velocity_solver`], which builds the
//! one a [`Route`] and a [`JanusShape`] name.

mod axisymmetric;
mod mesh_eq3;
mod series;
mod spheroid;

pub use mesh_eq3::{MeshEq3, DEFAULT_MESH_LEVEL};
pub use series::SeriesSolver;

use super::{JanusShape, Route, VelocitySolver};
use crate::error::ParticleError;
use crate::{AxisymmetricJanus, SpheroidJanus};

/// The solver of `route` for the particle of `shape` and balance `chi`, at the route's default
/// discretization (set up here: the axisymmetric sphere about 2 s, the spheroid 5-11 s, the Eq. 3
/// meshes about 1 s).
///
/// Routes and shapes: [`Route::Series`] and the 3D mesh routes take the sphere only;
/// [`Route::Axisymmetric`] takes both ([`AxisymmetricJanus`] for the sphere, [`SpheroidJanus`] for the
/// spheroid, aspect 1 included); [`Route::Eq3`] is [`MeshEq3`] at [`DEFAULT_MESH_LEVEL`]. Any other
/// pair is [`ParticleError::RouteShape`].
pub fn velocity_solver(
    route: Route,
    shape: JanusShape,
    chi: f64,
) -> Result<Box<dyn VelocitySolver>, ParticleError> {
    match (route, shape) {
        (Route::Series, JanusShape::Sphere) => Ok(Box::new(SeriesSolver::new(chi)?)),
        (Route::Axisymmetric, JanusShape::Sphere) => Ok(Box::new(AxisymmetricJanus::new(chi)?)),
        (Route::Axisymmetric, JanusShape::Spheroid { aspect }) => {
            Ok(Box::new(SpheroidJanus::new(aspect, chi)?))
        }
        (Route::Eq3, JanusShape::Sphere) => Ok(Box::new(MeshEq3::new(chi, DEFAULT_MESH_LEVEL)?)),
        (route, shape) => Err(ParticleError::RouteShape {
            route: route.name(),
            aspect: shape.aspect(),
        }),
    }
}
