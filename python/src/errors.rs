//! The map from the crates' typed errors to Python exceptions.
//!
//! An error about the input (out of range, non-finite, a point inside the particle, a malformed mesh
//! or scene) raises `ValueError` with the Rust message; any other failure (a solver, an assembly, a
//! plot) raises `janus_bem.JanusError`, a `RuntimeError`.

use janus_bem_core::BemError;
use janus_core::message::compact_long_numbers;
use janus_dynamics::DynamicsError;
use janus_particle::ParticleError;
use janus_scene::SceneError;
use janus_series::SeriesError;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

pyo3::create_exception!(
    janus_bem,
    JanusError,
    PyRuntimeError,
    "A failure of the janus-bem library that is not about its input (solver, assembly, plot)."
);

/// `ValueError(message)`, its long numbers in exponent form
/// ([`janus_core::message::compact_long_numbers`]: alpha = 1e308 reads `1e308`, not 309 digits).
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(compact_long_numbers(&message.into()))
}

/// `JanusError(message)`, its long numbers in exponent form.
pub fn janus_error(message: impl Into<String>) -> PyErr {
    JanusError::new_err(compact_long_numbers(&message.into()))
}

/// Every series error is about the input (parameters, points, tolerance, overflow of the result for
/// parameters too large): `ValueError`.
pub fn series(e: &SeriesError) -> PyErr {
    value_error(e.to_string())
}

/// Whether a BEM error is about the input (the mesh given).
fn bem_is_input(e: &BemError) -> bool {
    matches!(e, BemError::Mesh(_) | BemError::GroupCount { .. })
}

/// Whether a particle-layer error is about the input.
fn particle_is_input(e: &ParticleError) -> bool {
    match e {
        ParticleError::Bem(b) => bem_is_input(b),
        ParticleError::Params(_)
        | ParticleError::Series(_)
        | ParticleError::Mesh(_)
        | ParticleError::SingularityInside { .. }
        | ParticleError::SingularityInsideSpheroid { .. }
        | ParticleError::InvalidParameter { .. }
        | ParticleError::NotOnMesh { .. }
        | ParticleError::NoCapLabels
        | ParticleError::EmptyCap { .. }
        | ParticleError::ChiMismatch { .. }
        | ParticleError::Eq3NeedsSphere { .. }
        | ParticleError::StokesMeshNeedsSphere { .. }
        | ParticleError::RouteShape { .. }
        | ParticleError::NotSetUp { .. }
        | ParticleError::SampledSlipNeedsSameMesh { .. } => true,
        // Numerical failures, not the input's fault (every variant named: a new one must be placed).
        ParticleError::Recovery { .. }
        | ParticleError::SingularMomentGram { .. }
        | ParticleError::SpheroidUnresolved { .. }
        | ParticleError::NodeNotOnStokesMesh { .. } => false,
    }
}

/// `ValueError` if `input`, else `JanusError`.
fn by_kind(input: bool, message: String) -> PyErr {
    if input {
        value_error(message)
    } else {
        janus_error(message)
    }
}

/// The particle layer's error: its input variants are `ValueError`, the solver's are `JanusError`.
pub fn particle(e: &ParticleError) -> PyErr {
    by_kind(particle_is_input(e), e.to_string())
}

/// [`particle`]'s exception class with another message (e.g. the element's index appended).
pub fn particle_with_message(e: &ParticleError, message: String) -> PyErr {
    by_kind(particle_is_input(e), message)
}

/// A scene's error: parse and range errors are `ValueError`, an unreadable file `OSError`, the
/// solvers' failures `JanusError`.
pub fn scene(e: &SceneError) -> PyErr {
    match e {
        SceneError::Io { .. } => PyOSError::new_err(e.to_string()),
        SceneError::Particle(p) => by_kind(particle_is_input(p), e.to_string()),
        SceneError::Bem(b) if bem_is_input(b) => value_error(e.to_string()),
        SceneError::Bem(_) | SceneError::Plot(_) => janus_error(e.to_string()),
        _ => value_error(e.to_string()),
    }
}

/// The dynamics crate's error: parameter errors are `ValueError`; a non-finite velocity, a step-size
/// underflow or an unavailable source `JanusError`; a BEM source's error as [`particle`] maps it,
/// with its detail.
pub fn dynamics(e: &DynamicsError) -> PyErr {
    match e {
        DynamicsError::Series(_)
        | DynamicsError::NonFinite { .. }
        | DynamicsError::OutOfRange { .. }
        | DynamicsError::EmptyRange { .. }
        | DynamicsError::SpanOverflow { .. }
        | DynamicsError::StepDoesNotAdvance { .. }
        | DynamicsError::GridTooSmall { .. } => value_error(e.to_string()),
        DynamicsError::Bem(p) => by_kind(particle_is_input(p), format!("{e}: {p}")),
        _ => janus_error(e.to_string()),
    }
}
