//! The planar rigid-body velocity of a particle whose axis d-hat lies in the plane of R-hat and phi-hat.
//!
//! By symmetry the motion stays in that plane: the translation has components U_R = U . R-hat and
//! U_phi = U . phi-hat, the rotation only Omega_z = Omega . z-hat with z-hat = R-hat x phi-hat. The
//! orientation Theta (the angle from R-hat to d-hat) then turns at dTheta/dt = Omega_z - U_phi / R
//! (paper, text after Eq. 1), because R-hat itself turns at U_phi / R.
//!
//! Tested by: `crates/core/src/velocity.rs` (`theta_rate_components_and_scaling_are_the_documented_ones`);
//! dTheta/dt along trajectories by `crates/dynamics/tests/lib.rs` (`straight_line_free_particle`).

use serde::Serialize;

/// (U_R, U_phi, Omega_z): velocities in units of U0, Omega_z in U0 / a.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PlanarVelocity {
    /// U . R-hat, in units of U0.
    pub u_r: f64,
    /// U . phi-hat, in units of U0.
    pub u_phi: f64,
    /// Omega . z-hat, in units of U0 / a.
    pub omega_z: f64,
}

impl PlanarVelocity {
    /// The velocity with these components.
    pub fn new(u_r: f64, u_phi: f64, omega_z: f64) -> Self {
        Self {
            u_r,
            u_phi,
            omega_z,
        }
    }
    /// dTheta/dt = Omega_z - U_phi / R at distance `r` from the singularity.
    pub fn theta_rate(&self, r: f64) -> f64 {
        self.omega_z - self.u_phi / r
    }
    /// The components as `[u_r, u_phi, omega_z]`.
    pub fn components(&self) -> [f64; 3] {
        [self.u_r, self.u_phi, self.omega_z]
    }
    /// Every component multiplied by `s` (a change of U0).
    pub fn scaled(&self, s: f64) -> Self {
        Self::new(self.u_r * s, self.u_phi * s, self.omega_z * s)
    }
    /// The largest componentwise absolute difference from `other`.
    pub fn max_abs_diff(&self, other: &Self) -> f64 {
        (self.u_r - other.u_r)
            .abs()
            .max((self.u_phi - other.u_phi).abs())
            .max((self.omega_z - other.omega_z).abs())
    }
    /// The largest absolute component.
    pub fn max_abs(&self) -> f64 {
        self.u_r.abs().max(self.u_phi.abs()).max(self.omega_z.abs())
    }
    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.u_r.is_finite() && self.u_phi.is_finite() && self.omega_z.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::PlanarVelocity;

    /// dTheta/dt = Omega_z - U_phi / R, the components in the order (U_R, U_phi, Omega_z), and a change
    /// of U0 scales all three.
    #[test]
    fn theta_rate_components_and_scaling_are_the_documented_ones() {
        let v = PlanarVelocity::new(0.5, -0.75, 0.25);
        assert_eq!(v.theta_rate(3.0), 0.25 + 0.75 / 3.0);
        assert_eq!(v.components(), [0.5, -0.75, 0.25]);
        assert_eq!(v.scaled(-2.0).components(), [-1.0, 1.5, -0.5]);
        assert_eq!(v.max_abs(), 0.75);
        assert_eq!(v.max_abs_diff(&PlanarVelocity::default()), 0.75);
    }
}
