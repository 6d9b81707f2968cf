//! The particle's parameters: Janus balance chi, mobility ratio beta and velocity scale U0.

use crate::error::{finite, janus_balance, velocity_unit, ParamError};

/// A Janus particle's physical parameters, validated once.
///
/// - `chi` in (-1, 1): the emitting cap is n.d > -chi (chi = 0 is the half-and-half particle);
///   the absorbing cap's flux is Q_a = Q_e (1 + chi) / (1 - chi), so the net flux vanishes.
/// - `beta = b_a / b_e`: the absorbing cap's phoretic mobility in units of the emitting cap's;
///   beta = 1 gives Omega = 0 exactly.
/// - `u0 = Q_e b_e / (2 D)`: the velocity unit, which may be negative but not zero
///   ([`crate::error::U0_NONZERO`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct JanusParams {
    chi: f64,
    beta: f64,
    u0: f64,
}

impl JanusParams {
    /// Validate chi in (-1, 1), finite beta and finite non-zero u0.
    pub fn new(chi: f64, beta: f64, u0: f64) -> Result<Self, ParamError> {
        Ok(Self {
            chi: janus_balance(chi)?,
            beta: finite("beta", beta)?,
            u0: velocity_unit(u0)?,
        })
    }
    /// The Janus balance chi.
    pub fn chi(&self) -> f64 {
        self.chi
    }
    /// The mobility ratio beta = b_a / b_e.
    pub fn beta(&self) -> f64 {
        self.beta
    }
    /// The velocity unit U0.
    pub fn u0(&self) -> f64 {
        self.u0
    }
    /// The polar angle of the rim from d-hat: arccos(-chi).
    pub fn rim_angle(&self) -> f64 {
        (-self.chi).acos()
    }
}
