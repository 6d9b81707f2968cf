//! Typed errors of the contract types. Every variant carries the offending value.

use thiserror::Error;

/// A parameter of the particle or of the singularity that breaks the contract.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum ParamError {
    /// A parameter is NaN or infinite.
    #[error("parameter `{name}` must be finite, got {value}")]
    NonFinite {
        /// Name of the parameter, as in the CLI.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The Janus balance must lie strictly inside (-1, 1).
    #[error("Janus balance chi must lie in (-1, 1), got {value}")]
    JanusBalanceOutOfRange {
        /// The value given.
        value: f64,
    },
}

/// `value` if it is finite, else [`ParamError::NonFinite`] naming it.
pub fn finite(name: &'static str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::NonFinite { name, value })
    }
}

/// `chi` if it lies in (-1, 1), else the error naming it.
pub fn janus_balance(chi: f64) -> Result<f64, ParamError> {
    let chi = finite("chi", chi)?;
    if chi > -1.0 && chi < 1.0 {
        Ok(chi)
    } else {
        Err(ParamError::JanusBalanceOutOfRange { value: chi })
    }
}
