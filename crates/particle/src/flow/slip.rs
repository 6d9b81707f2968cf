//! Phase 1 of the flow ([`super::JanusFlow`]): the slip `u_s = -2 (b/b_e) grad_s C U0` of each cap,
//! L2-projected onto the P2 functions continuous within the cap.
//!
//! On each cap `K` (the Stokes elements whose centre has `z > -chi` emitting, the others absorbing):
//! `M_K s_K = int_K phi_j u_s dS` over the P2 functions `phi_j` of the nodes of `K`'s elements, on the
//! Stokes surface rule, with `u_s` the slip seen from `K` ([`crate::JanusSolution::slip_on_cap`]). A rim
//! node belongs to both caps and gets one value from each, so the slip keeps its jump at the rim and
//! each cap's moments. The two caps share no unknown: each system is the space's mass matrix on its
//! cap's quadrature points alone ([`MassMatrix`]; the rows of nodes off the cap are made diagonal, with
//! a zero right-hand side, so they stay zero),
//! solved by preconditioned conjugate gradients to `1e-13` relative residual per component.

use super::ElementSlip;
use crate::error::ParticleError;
use crate::frame::angles;
use crate::problem::{JanusSolution, SlipGradient};
use janus_bem::stokes::adjoint::MassMatrix;
use janus_bem::stokes::surface::QuadPoint;
use janus_bem::stokes::StokesProblem;
use janus_core::JanusParams;
use nalgebra::Vector3;
use rayon::prelude::*;

/// Relative residual of the per-cap mass-matrix solves.
pub const PROJECTION_TOLERANCE: f64 = 1e-13;

/// Whether each Stokes element lies on the emitting cap (its centre has `z > -chi`).
pub fn emitting_elements(problem: &StokesProblem, chi: f64) -> Vec<bool> {
    problem
        .space()
        .prepared()
        .iter()
        .map(|p| p.centre.z > -chi)
        .collect()
}

/// Unit points on the nodes off the cap (one per element of the other cap and local node not on this
/// cap): they make those rows of the cap's mass matrix diagonal and positive, so the Jacobi-preconditioned
/// solver sees a symmetric positive definite matrix. Their right-hand side is zero and they are
/// decoupled from the cap's nodes, so the iterates there stay exactly zero and the cap's own iteration is
/// that of its system alone.
fn off_cap_identity(
    problem: &StokesProblem,
    emitting: &[bool],
    cap: bool,
    on_cap: &[bool],
) -> Vec<QuadPoint> {
    let space = problem.space();
    let nb = space.order().nodes();
    let mut seen = vec![false; space.elements().len()];
    let mut out = Vec::new();
    for q in problem.surface_rule() {
        let e = q.point.element;
        if emitting[e] == cap || seen[e] {
            continue;
        }
        seen[e] = true;
        for (a, &j) in space.elements()[e].iter().enumerate().take(nb) {
            if !on_cap[j] {
                let mut shape = [0.0; 6];
                shape[a] = 1.0;
                out.push(QuadPoint {
                    point: q.point,
                    w: 1.0,
                    shape,
                });
            }
        }
    }
    out
}

/// The per-cap L2 projection of the slip (module doc) at each Stokes element's own nodes.
pub fn cap_projected(
    problem: &StokesProblem,
    sol: &JanusSolution<'_>,
    params: JanusParams,
    gradient: SlipGradient,
) -> Result<ElementSlip, ParticleError> {
    let space = problem.space();
    let nb = space.order().nodes();
    let n = space.n_dofs();
    let emitting = emitting_elements(problem, params.chi());
    let rule = problem.surface_rule();
    let vals: Vec<Vector3<f64>> = rule
        .par_iter()
        .map(|q| {
            let (ts, ps) = angles(&q.point.x);
            let s = sol.slip_on_cap(ts, ps, params.beta(), emitting[q.point.element], gradient)?;
            Ok(sol.frame.to_mesh(&s) * params.u0())
        })
        .collect::<Result<_, ParticleError>>()?;
    let mut out = vec![[Vector3::zeros(); 6]; space.elements().len()];
    for cap in [true, false] {
        let (mut cap_rule, cap_vals): (Vec<QuadPoint>, Vec<Vector3<f64>>) = rule
            .iter()
            .zip(&vals)
            .filter(|(q, _)| emitting[q.point.element] == cap)
            .map(|(q, v)| (*q, *v))
            .unzip();
        let mut rhs = vec![vec![0.0; n]; 3];
        let mut on_cap = vec![false; n];
        for (q, v) in cap_rule.iter().zip(&cap_vals) {
            let dofs = &space.elements()[q.point.element];
            for a in 0..nb {
                on_cap[dofs[a]] = true;
                for (c, r) in rhs.iter_mut().enumerate() {
                    r[dofs[a]] += q.w * q.shape[a] * v[c];
                }
            }
        }
        cap_rule.extend(off_cap_identity(problem, &emitting, cap, &on_cap));
        let mass = MassMatrix::new(space, &cap_rule);
        let mut nodal = vec![Vector3::zeros(); n];
        for (c, r) in rhs.iter().enumerate() {
            let x = mass.solve(r, PROJECTION_TOLERANCE)?;
            for (o, v) in nodal.iter_mut().zip(&x) {
                o[c] = *v;
            }
        }
        for (e, o) in out.iter_mut().enumerate() {
            if emitting[e] == cap {
                for (a, s) in o.iter_mut().enumerate().take(nb) {
                    *s = nodal[space.elements()[e][a]];
                }
            }
        }
    }
    Ok(out)
}
