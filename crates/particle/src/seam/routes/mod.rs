//! The routes behind [`VelocitySolver`]: one file per route, and [`velocity_solver`], which builds the
//! one a [`Route`] and a [`JanusShape`] name.

mod axisymmetric;
mod mesh;
mod series;
mod spheroid;

pub use mesh::{CapFluxSource, MeshRouteOptions, MeshSolver};
pub use series::SeriesSolver;

use super::{JanusShape, Route, VelocitySolver};
use crate::error::ParticleError;
use crate::{AxisymmetricJanus, SpheroidJanus};

/// The solver of `route` for the particle of `shape` and balance `chi`, at the route's default
/// discretization ([`velocity_solver_with`] and [`MeshRouteOptions::default`]).
pub fn velocity_solver(
    route: Route,
    shape: JanusShape,
    chi: f64,
) -> Result<Box<dyn VelocitySolver>, ParticleError> {
    velocity_solver_with(route, shape, chi, &MeshRouteOptions::default())
}

/// The solver of `route` for the particle of `shape` and balance `chi`; the 3D mesh routes at `mesh`.
/// The axisymmetric routes are set up now (the sphere about 2 s, the spheroid 5-11 s); the mesh
/// routes build their meshes on first use.
///
/// Routes and shapes: [`Route::Series`] and the 3D mesh routes ([`MeshSolver`]) take the sphere only;
/// [`Route::Axisymmetric`] takes both ([`AxisymmetricJanus`] for the sphere, [`SpheroidJanus`] for the
/// spheroid, aspect 1 included). Any other pair is [`ParticleError::RouteShape`].
pub fn velocity_solver_with(
    route: Route,
    shape: JanusShape,
    chi: f64,
    mesh: &MeshRouteOptions,
) -> Result<Box<dyn VelocitySolver>, ParticleError> {
    match (route, shape) {
        (Route::Series, JanusShape::Sphere) => Ok(Box::new(SeriesSolver::new(chi)?)),
        (Route::Axisymmetric, JanusShape::Sphere) => Ok(Box::new(AxisymmetricJanus::new(chi)?)),
        (Route::Axisymmetric, JanusShape::Spheroid { aspect }) => {
            Ok(Box::new(SpheroidJanus::new(aspect, chi)?))
        }
        (Route::Eq3 | Route::Resistance | Route::Full, JanusShape::Sphere) => {
            Ok(Box::new(MeshSolver::new(route, chi, *mesh)?))
        }
        (route, shape) => Err(ParticleError::RouteShape {
            route: route.name(),
            aspect: shape.aspect(),
        }),
    }
}
