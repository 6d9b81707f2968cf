//! Errors of the Janus-scene layer.

use thiserror::Error;

/// What can go wrong building or solving a Janus scene.
#[derive(Debug, Error)]
pub enum ParticleError {
    /// A BEM error (mesh validation, solver non-convergence, ...).
    #[error(transparent)]
    Bem(#[from] janus_bem::BemError),
    /// A series (reference) error.
    #[error(transparent)]
    Series(#[from] janus_series::SeriesError),
    /// A mesh generation error.
    #[error(transparent)]
    Mesh(#[from] janus_mesh::MeshError),
    /// The singularity is inside or on the particle (R <= 1).
    #[error("singularity inside or on the particle: R = {r} (need R > 1)")]
    SingularityInside {
        /// The offending distance.
        r: f64,
    },
    /// A non-finite or out-of-range scene parameter.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// A requested surface point could not be located on the mesh.
    #[error("surface point (theta_s = {theta_s}, phi_s = {phi_s}) not found on the mesh")]
    NotOnMesh {
        /// Polar angle from d-hat.
        theta_s: f64,
        /// Azimuth.
        phi_s: f64,
    },
    /// Gradient recovery failed (wrapped BEM error message).
    #[error("gradient recovery: {0}")]
    Recovery(String),
}
