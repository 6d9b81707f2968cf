//! Phase 1 of the flow ([`super::JanusFlow`]): the slip `u_s = -2 (b/b_e) grad_s C U0` of each cap,
//! L2-projected onto the P2 functions continuous within the cap.
//!
//! On each cap `K` (the Stokes elements whose centre has `z > -chi` emitting, the others absorbing):
//! `M_K s_K = int_K phi_j u_s dS` over the P2 functions `phi_j` of the nodes of `K`'s elements, on the
//! Stokes surface rule, with `u_s` the slip seen from `K` ([`crate::JanusSolution::slip_on_cap`]). A rim
//! node belongs to both caps and gets one value from each, so the slip keeps its jump at the rim and
//! each cap's moments. The two caps share no unknown: each system is the mass matrix of the cap's
//! nodes alone (numbered in the space's order) on the cap's quadrature points
//! ([`MassMatrix::with_unknowns`]), solved by preconditioned conjugate gradients to `1e-13` relative
//! residual per component.
//!
//! Tested by: `crates/scene/tests/flow.rs` (`free_space_flow_matches_the_exact_squirmer_field`: the
//! stresslet `B2` of the projected slip), `crates/bem/src/stokes/tests.rs`
//! (`mass_matrix_on_own_unknowns_equals_the_space_path`: the per-cap mass matrix).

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
            let s = sol.slip_on_cap(ts, ps, &params, emitting[q.point.element], gradient)?;
            Ok(sol.frame.to_mesh(&s) * params.u0())
        })
        .collect::<Result<_, ParticleError>>()?;
    let mut out = vec![[Vector3::zeros(); 6]; space.elements().len()];
    for cap in [true, false] {
        let (cap_rule, cap_vals): (Vec<QuadPoint>, Vec<Vector3<f64>>) = rule
            .iter()
            .zip(&vals)
            .filter(|(q, _)| emitting[q.point.element] == cap)
            .map(|(q, v)| (*q, *v))
            .unzip();
        // The cap's nodes, numbered in the space's order.
        let mut on_cap = vec![false; n];
        for (e, dofs) in space.elements().iter().enumerate() {
            if emitting[e] == cap {
                for &j in dofs.iter().take(nb) {
                    on_cap[j] = true;
                }
            }
        }
        let mut unknown = vec![usize::MAX; n];
        let nodes: Vec<usize> = (0..n).filter(|&j| on_cap[j]).collect();
        for (k, &j) in nodes.iter().enumerate() {
            unknown[j] = k;
        }
        let map: Vec<Option<[usize; 6]>> = space
            .elements()
            .iter()
            .enumerate()
            .map(|(e, dofs)| {
                (emitting[e] == cap).then(|| dofs.map(|j| unknown.get(j).copied().unwrap_or(0)))
            })
            .collect();
        let mut rhs = vec![vec![0.0; nodes.len()]; 3];
        for (q, v) in cap_rule.iter().zip(&cap_vals) {
            let dofs = &space.elements()[q.point.element];
            for a in 0..nb {
                for (c, r) in rhs.iter_mut().enumerate() {
                    r[unknown[dofs[a]]] += q.w * q.shape[a] * v[c];
                }
            }
        }
        let mass = MassMatrix::with_unknowns(nodes.len(), nb, &map, &cap_rule)?;
        let mut nodal = vec![Vector3::zeros(); n];
        for (c, r) in rhs.iter().enumerate() {
            let x = mass.solve(r, PROJECTION_TOLERANCE)?;
            for (&j, v) in nodes.iter().zip(&x) {
                nodal[j][c] = *v;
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
