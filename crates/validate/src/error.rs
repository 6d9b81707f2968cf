//! Errors of the harness.

use janus_particle::ParticleError;
use std::sync::Arc;
use thiserror::Error;

/// What can go wrong reading a case matrix or running it. `Clone`: a failed mesh is shared by the
/// scenes that use it, and each gets the same error (the BEM's behind an `Arc`).
#[derive(Debug, Clone, Error)]
pub enum ValidateError {
    /// A case file line is malformed.
    #[error("line {line}: {reason}")]
    BadLine {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// The case file has no header or no cases.
    #[error("case file has no cases (expected header name,chi,beta,alpha,u0,r,theta)")]
    Empty,
    /// A scene's parameters are rejected by the series.
    #[error("case `{name}`: {source}")]
    Series {
        /// The case name.
        name: String,
        /// The series error.
        source: janus_series::SeriesError,
    },
    /// The reference quadrature rejected a scene's parameters.
    #[error("case `{name}`: {source}")]
    Reference {
        /// The case name.
        name: String,
        /// The reference's error.
        source: janus_series::reference::ReferenceError,
    },
    /// The BEM failed on a scene (mesh, assembly or solve).
    #[error("BEM: {source}")]
    Bem {
        /// The BEM's error.
        source: Arc<ParticleError>,
    },
    /// The BEM column produced no result for a scene (every scene is assigned to a mesh group or to
    /// the near-contact pass, so this is a bookkeeping failure of the harness).
    #[error("BEM: scene {index} skipped")]
    BemSkipped {
        /// The scene's index in the case list.
        index: usize,
    },
}

impl From<ParticleError> for ValidateError {
    fn from(source: ParticleError) -> Self {
        Self::Bem {
            source: Arc::new(source),
        }
    }
}
