//! Typed errors of the Brownian-motion crate. Every variant carries the offending value.

use janus_core::ParamError;
use janus_particle::ParticleError;
use thiserror::Error;

/// What can go wrong setting up or running a noisy particle.
#[derive(Debug, Error)]
pub enum BrownianError {
    /// A numeric argument outside its documented range.
    #[error("parameter `{name}` {reason}, got {value}")]
    InvalidParameter {
        /// Name of the parameter, as in the CLI.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The range it must lie in.
        reason: &'static str,
    },
    /// A count (walkers, bins, samples, steps) outside its documented range.
    #[error("count `{name}` {reason}, got {value}")]
    InvalidCount {
        /// Name of the count.
        name: &'static str,
        /// The value given.
        value: u64,
        /// The range it must lie in.
        reason: &'static str,
    },
    /// The particle's parameters break the contract ([`janus_core::JanusParams`]).
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The velocity solver refused a configuration.
    #[error(transparent)]
    Particle(#[from] ParticleError),
    /// A velocity solver was set up for another Janus balance than the model's.
    #[error("the velocity solver is set up for chi = {solver}, the model has chi = {model}")]
    ChiMismatch {
        /// The model's chi.
        model: f64,
        /// The solver's chi.
        solver: f64,
    },
    /// The certified velocity table refused a point.
    #[error(transparent)]
    VelocityTable(#[from] crate::velocity_table::VelocityTableError),
    /// The drift returned a non-finite velocity.
    #[error("the drift is not finite at R = {r}, Theta = {theta}")]
    NonFiniteDrift {
        /// Centre distance.
        r: f64,
        /// Orientation.
        theta: f64,
    },
    /// The records an ensemble would keep exceed the memory limit.
    #[error("the ensemble would keep {bytes} bytes of records, more than the limit of {limit} bytes (fewer walkers or samples)")]
    TooLarge {
        /// Estimated bytes.
        bytes: u64,
        /// The limit.
        limit: u64,
    },
    /// Shards that do not make one ensemble: a walker missing or twice, or other settings.
    #[error("the shards do not make one ensemble: {reason} (walker {walker})")]
    ShardMismatch {
        /// The first walker index at fault.
        walker: u64,
        /// What is wrong.
        reason: &'static str,
    },
    /// A `K/N` shard that is not one.
    #[error("shard `{text}` must be K/N with 1 <= K <= N")]
    BadShard {
        /// The text given.
        text: String,
    },
}

/// `value` if it is finite, else the error naming it.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, BrownianError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BrownianError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// `value` if it is finite and > 0, else the error naming it.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, BrownianError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(BrownianError::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// `value` if it is finite and >= 0, else the error naming it.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, BrownianError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(BrownianError::InvalidParameter {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}
