//! Errors of the harness.

use thiserror::Error;

/// What can go wrong reading a case matrix or running it.
#[derive(Debug, Clone, PartialEq, Error)]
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
    /// The BEM failed on a scene (mesh, assembly or solve).
    #[error("BEM: {0}")]
    Bem(String),
}
