//! Errors of the BEM crate.

use thiserror::Error;

/// Everything that can go wrong building or solving a boundary-element problem.
#[derive(Debug, Error)]
pub enum BemError {
    /// The surface mesh failed validation (open, non-manifold, inverted, ...).
    #[error("invalid mesh: {0}")]
    Mesh(#[from] janus_mesh::MeshError),
    /// A per-element group label list of the wrong length.
    #[error("{len} group labels for {elements} elements")]
    GroupCount {
        /// Labels given.
        len: usize,
        /// Elements in the mesh.
        elements: usize,
    },
    /// A vector of the wrong length.
    #[error("{what}: expected length {expected}, got {actual}")]
    Length {
        /// Which vector.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        actual: usize,
    },
    /// A non-finite value in the input or in an assembled matrix.
    #[error("non-finite value in {what} at index {index}: {value}")]
    NonFinite {
        /// Where.
        what: &'static str,
        /// Index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// GMRES did not reach the tolerance.
    #[error("GMRES did not converge: relative residual {residual:e} after {iterations} iterations (tolerance {tolerance:e})")]
    NotConverged {
        /// Final relative residual.
        residual: f64,
        /// Iterations done.
        iterations: usize,
        /// Requested tolerance.
        tolerance: f64,
    },
    /// The dense LU factorization produced a non-finite solution (singular matrix).
    #[error("singular system: LU solution has non-finite entry at index {index}")]
    Singular {
        /// First non-finite index.
        index: usize,
    },
    /// The 6x6 resistance matrix of the body has no inverse (a degenerate surface: some rigid-body
    /// motion meets no resistance), so the force- and torque-free velocity is undefined.
    #[error("resistance matrix is not invertible (determinant {determinant:e})")]
    SingularResistance {
        /// Its determinant.
        determinant: f64,
    },
    /// Conjugate gradients met a direction of non-positive curvature `p . M p`: the matrix (the
    /// surface mass matrix) is not positive definite.
    #[error(
        "{what} is not positive definite: p . M p = {curvature:e} at CG iteration {iteration}"
    )]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// The iteration.
        iteration: usize,
        /// The curvature `p . M p` found.
        curvature: f64,
    },
    /// A node that belongs to no element (so no surface point to evaluate a slip function at).
    #[error("node {index} belongs to no element")]
    OrphanNode {
        /// Node index.
        index: usize,
    },
    /// An evaluation point on or inside the surface where an exterior point is required.
    #[error("point {point:?} is not in the exterior (distance {distance:e} below the surface tolerance)")]
    NotExterior {
        /// The point.
        point: [f64; 3],
        /// Its distance to the nearest node.
        distance: f64,
    },
    /// An invalid option.
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// A node that should lie on an exact surface does not.
    #[error("node {index} lies {distance:e} off the exact sphere")]
    NodeOffSphere {
        /// Node index.
        index: usize,
        /// Its distance from the sphere.
        distance: f64,
    },
}
