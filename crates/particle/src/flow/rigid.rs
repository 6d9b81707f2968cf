//! Phase 3 of the flow ([`super::JanusFlow`]): the rigid motion the flow carries and the rigid-mode
//! correction of the slip.
//!
//! On the unit sphere the slip `-(3/2) (I - n n) dU - dOmega x n` changes the full route's `U` by `dU`
//! and `Omega` by `dOmega` and nothing else at first order. The target is Eq. 3's reciprocal-theorem
//! velocity of the same Laplace solution on the sphere ([`crate::JanusSolution::velocity`]), otherwise
//! the Stokes by-parts route's ([`StokesRoute::rigid_velocity`]); both need `C` only, not its gradient.
//! On the sphere Eq. 3 is the more accurate (with rim layers at level 2: 2e-5 against the by-parts
//! route's 2.6e-4 for the free particle, docs/fields.md).
//!
//! Tested by: `crates/scene/tests/flow.rs` (`rim_layers_resolve_the_near_field`: the corrected flow's
//! `U`; `free_space_flow_matches_the_exact_squirmer_field`).

use super::ElementSlip;
use crate::error::ParticleError;
use crate::problem::JanusSolution;
use crate::stokes_route::StokesRoute;
use janus_bem::stokes::{RigidVelocity, StokesProblem};
use janus_core::JanusParams;
use nalgebra::Vector3;

/// The rigid motion the flow carries (mesh frame, times `u0`; module doc).
pub fn target(
    route: &StokesRoute,
    sol: &JanusSolution<'_>,
    params: JanusParams,
) -> Result<RigidVelocity, ParticleError> {
    if sol.bem.is_sphere() {
        // In the plane of motion: U_z = Omega_x = Omega_y = 0 by the mirror symmetry z -> -z.
        let v = sol.velocity(&params)?;
        Ok(RigidVelocity {
            u: sol.frame.to_mesh(&Vector3::new(v.u_r, v.u_phi, 0.0)),
            omega: sol.frame.to_mesh(&Vector3::new(0.0, 0.0, v.omega_z)),
        })
    } else {
        let by_parts = route.rigid_velocity(sol, &params)?;
        Ok(RigidVelocity {
            u: by_parts.u * params.u0(),
            omega: by_parts.omega * params.u0(),
        })
    }
}

/// `slip` (per element) plus the rigid-mode slips (module doc) that move the velocity it drives from
/// `current` to `target`, at every element node (normals about the problem's centre).
pub fn corrected(
    problem: &StokesProblem,
    slip: &[[Vector3<f64>; 6]],
    current: &RigidVelocity,
    target: &RigidVelocity,
) -> ElementSlip {
    let du = target.u - current.u;
    let dw = target.omega - current.omega;
    let x0 = problem.options().centre;
    let space = problem.space();
    slip.iter()
        .zip(space.elements())
        .map(|(ve, dofs)| {
            let mut out = *ve;
            for (o, &j) in out.iter_mut().zip(dofs).take(space.order().nodes()) {
                let n = (space.nodes()[j].coords - x0).normalize();
                *o -= (du - n * n.dot(&du)) * 1.5 + dw.cross(&n);
            }
            out
        })
        .collect()
}
