//! Phase 2 of the flow ([`super::JanusFlow`]): the slip's degree-2 moments from the by-parts rule.
//!
//! The ten tangent fields of degree 2 on the unit sphere are `w = (I - n n) E n` (the surface gradient
//! of `n.E.n / 2`, `div_s w = -3 n.E.n`) and `n x w` (divergence-free), for the five symmetric
//! traceless `E`. On each cap `K` (mobility `b_K`, outward conormal `nu_K`),
//!
//!   `int_K grad_s C . w dS = oint_(d K) C w . nu_K dl - int_K C div_s w dS`,
//!
//! so the moments `int u_s . w dS` of Eq. 4's slip `-2 b grad_s C U0` need `C` only: the surface
//! integrals on the Stokes surface rule, the rim term `-2 U0 (1 - beta) oint C w . e_theta dl`
//! (`e_theta` points out of the emitting cap) on 720 points of the rim. The slip gets the combination
//! of the ten fields (nodal, by the Gram matrix on the same rule) that gives it these moments. The
//! moments carry the stresslet (and the rotlet dipole); the fields are orthogonal to the rigid-mode
//! slips of [`super::rigid`], so `U` and `Omega` are unchanged. Unit sphere about the origin.
//!
//! Tested by: `crates/scene/tests/flow.rs` (`free_space_flow_matches_the_exact_squirmer_field`: `B2`
//! after the moment correction).

use super::slip::emitting_elements;
use super::ElementSlip;
use crate::error::ParticleError;
use crate::frame::angles;
use crate::problem::JanusSolution;
use janus_bem::stokes::StokesProblem;
use janus_core::JanusParams;
use nalgebra::{SMatrix, SVector, Vector3};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Points of the rim rule.
pub const RIM_POINTS: usize = 720;

/// The ten degree-2 tangent fields at the unit vector `n` (module doc) with their surface
/// divergences: `(w, div_s w)` for the five `E` (`xx - yy`, `xx + yy - 2 zz`, `xy`, `xz`, `yz`), then
/// `(n x w, 0)` for the same five.
pub fn quadrupole_fields(n: &Vector3<f64>) -> [(Vector3<f64>, f64); 10] {
    let e: [[f64; 6]; 5] = [
        // (xx, yy, zz, xy, xz, yz)
        [1.0, -1.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, -2.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    ];
    let mut out = [(Vector3::zeros(), 0.0); 10];
    for (k, c) in e.iter().enumerate() {
        let en = Vector3::new(
            c[0] * n.x + c[3] * n.y + c[4] * n.z,
            c[3] * n.x + c[1] * n.y + c[5] * n.z,
            c[4] * n.x + c[5] * n.y + c[2] * n.z,
        );
        let w = en - n * n.dot(&en);
        out[k] = (w, -3.0 * n.dot(&en));
        out[5 + k] = (n.cross(&w), 0.0);
    }
    out
}

/// `slip` (per element, mesh frame) plus the degree-2 tangent fields that give it the by-parts
/// moments (module doc).
pub fn moment_corrected(
    problem: &StokesProblem,
    sol: &JanusSolution<'_>,
    params: JanusParams,
    slip: &[[Vector3<f64>; 6]],
) -> Result<ElementSlip, ParticleError> {
    let (chi, beta, u0) = (params.chi(), params.beta(), params.u0());
    let space = problem.space();
    let nb = space.order().nodes();
    let rule = problem.surface_rule();
    let emitting = emitting_elements(problem, chi);
    let cs: Vec<f64> = rule
        .par_iter()
        .map(|q| {
            let (ts, ps) = angles(&q.point.x);
            sol.surface_concentration(ts, ps)
        })
        .collect::<Result<_, _>>()?;
    let mut target = SVector::<f64, 10>::zeros();
    let mut current = SVector::<f64, 10>::zeros();
    let mut gram = SMatrix::<f64, 10, 10>::zeros();
    for (q, c) in rule.iter().zip(&cs) {
        let e = q.point.element;
        let n = q.point.x.normalize();
        let b = if emitting[e] { 1.0 } else { beta };
        let v: Vector3<f64> = slip[e]
            .iter()
            .zip(&q.shape)
            .take(nb)
            .map(|(s, w)| s * *w)
            .sum();
        let f = quadrupole_fields(&n);
        for k in 0..10 {
            target[k] += -2.0 * u0 * b * (-c * f[k].1) * q.w;
            current[k] += v.dot(&f[k].0) * q.w;
            for l in 0..10 {
                gram[(k, l)] += f[k].0.dot(&f[l].0) * q.w;
            }
        }
    }
    // The rim term (b_e - b_a) oint C w . e_theta dl (e_theta points out of the emitting cap).
    let rim = (-chi).acos();
    let rho = rim.sin();
    let m = RIM_POINTS;
    let rim_c: Vec<f64> = (0..m)
        .into_par_iter()
        .map(|i| sol.surface_concentration(rim, 2.0 * PI * i as f64 / m as f64))
        .collect::<Result<_, _>>()?;
    for (i, c) in rim_c.iter().enumerate() {
        let ph = 2.0 * PI * i as f64 / m as f64;
        let n = Vector3::new(rho * ph.cos(), rho * ph.sin(), -chi);
        let et = Vector3::new(-chi * ph.cos(), -chi * ph.sin(), -rho);
        let f = quadrupole_fields(&n);
        for k in 0..10 {
            target[k] += -2.0 * u0 * (1.0 - beta) * c * f[k].0.dot(&et) * rho * 2.0 * PI / m as f64;
        }
    }
    let coef = gram
        .lu()
        .solve(&(target - current))
        .ok_or(ParticleError::SingularMomentGram {
            elements: space.elements().len(),
        })?;
    Ok(slip
        .iter()
        .zip(space.elements())
        .map(|(ve, dofs)| {
            let mut out = *ve;
            for (o, &j) in out.iter_mut().zip(dofs).take(nb) {
                let f = quadrupole_fields(&space.nodes()[j].coords.normalize());
                for k in 0..10 {
                    *o += f[k].0 * coef[k];
                }
            }
            out
        })
        .collect())
}
