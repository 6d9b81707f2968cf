//! The BEM confirmation of fixed points: a fixed point found with the series, evaluated with paper
//! Eq. 3 on the 3D Laplace BEM on two meshes ([`MeshSolver`] on the uniform meshes of a level and the level below), says whether
//! its rates vanish within the BEM's own error estimate (the mesh change |fine - coarse|).
//!
//! The rule ([`confirm_fixed_point`]): every rate that vanishes at the point's kind
//! ([`vanishing_rates`]) has |fine| <= 2 |fine - coarse| + 1e-9 |U0|.
//!
//! Tested by: `crates/dynamics/tests/lib.rs` (`bem_field_matches_series_and_confirms_a_fixed_point`),
//! `crates/dynamics/tests/claims/mod.rs` (`bem_confirmation_of_fig5c`).

use crate::error::DynamicsError;
use crate::fixed_points::{FixedPoint, FixedPointKind};
use janus_core::{JanusParams, PlanarVelocity};
use janus_particle::{Configuration, MeshSolver};
use serde::Serialize;

/// The BEM at one fixed point, on a coarse and a fine mesh.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Confirmation {
    /// Degrees of freedom, coarse and fine.
    pub dof: [usize; 2],
    /// (dR/dt, U_phi, dTheta/dt) on the coarse mesh.
    pub coarse: [f64; 3],
    /// The same on the fine mesh.
    pub fine: [f64; 3],
    /// Error estimate of the fine values: the mesh change |fine - coarse|, per rate.
    pub err_est: [f64; 3],
    /// Whether every rate that vanishes at this kind of point has |fine| <= 2 err_est + 1e-9 |U0|.
    pub vanishes: bool,
    /// The rates that do not, if any.
    pub failing: Vec<&'static str>,
}

/// Names of the rates in [`Confirmation`].
pub const RATE_NAMES: [&str; 3] = ["dR/dt", "U_phi", "dTheta/dt"];

/// Which rates vanish: all three at a stationary point (U_phi by symmetry at Theta = 0, pi), dR/dt and
/// dTheta/dt at an orbiting one (U_phi is the orbit speed).
pub fn vanishing_rates(kind: FixedPointKind) -> [bool; 3] {
    match kind {
        FixedPointKind::Stationary => [true, true, true],
        FixedPointKind::Orbiting => [true, false, true],
    }
}

/// Evaluate Eq. 3 on both meshes of `mesh` for the particle `params` (its chi must be the mesh's) and
/// the singularity of strength `alpha` at the fixed point `p`.
pub fn confirm_fixed_point(
    mesh: &MeshSolver,
    params: &JanusParams,
    alpha: f64,
    p: &FixedPoint,
) -> Result<Confirmation, DynamicsError> {
    let config = Configuration::point(*params, alpha, p.r, p.theta)?;
    let [(fine, dof_fine), (coarse, dof_coarse)] = mesh.level_velocities(&config)?;
    for v in [fine, coarse] {
        if !v.is_finite() {
            return Err(DynamicsError::NonFiniteVelocity {
                r: p.r,
                theta: p.theta,
            });
        }
    }
    let rates = |v: PlanarVelocity| [v.u_r, v.u_phi, v.theta_rate(p.r)];
    let (vc, vf) = (rates(coarse), rates(fine));
    let err_est = [0, 1, 2].map(|k| (vf[k] - vc[k]).abs());
    let floor = 1e-9 * params.u0().abs();
    let check = vanishing_rates(p.kind);
    let failing: Vec<&'static str> = (0..3)
        .filter(|&k| check[k] && vf[k].abs() > 2.0 * err_est[k] + floor)
        .map(|k| RATE_NAMES[k])
        .collect();
    Ok(Confirmation {
        dof: [dof_coarse, dof_fine],
        coarse: vc,
        fine: vf,
        err_est,
        vanishes: failing.is_empty(),
        failing,
    })
}
