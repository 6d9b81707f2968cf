//! The Stokes BEM against exact answers (squirmer, prolate spheroid) and the two routes to
//! (U, Omega). Meshes are moderate; the convergence tables are in `docs/bem-stokes.md`.

mod rigid;

use janus_bem::integrate::QuadratureOptions;
use janus_bem::stokes::{StokesOptions, StokesProblem};
use janus_bem::BoundarySpace;
use janus_mesh::QuadMesh;
use nalgebra::Point3;

/// The Stokes problem (fast quadrature) on the curved P2 space of `q` with the exact geometry of the
/// unit sphere.
fn exact_sphere_problem(q: &QuadMesh) -> StokesProblem {
    let space =
        BoundarySpace::quadratic_on_sphere(q, Point3::origin(), 1.0, &QuadratureOptions::default())
            .unwrap();
    StokesProblem::new(space, &StokesOptions::default().fast_quadrature()).unwrap()
}
