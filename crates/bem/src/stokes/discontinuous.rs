//! Surface velocities given per element ([`super::SlipData::PerElement`]): values at each element's own
//! nodes, so the density may jump across element edges (e.g. the rim of a Janus particle, where the
//! mobility jumps). The double layer `(1/8pi) int_S T(x - y) u(y) n(y) dS_y` on a smooth surface has an
//! `O(1/|x - y|)` kernel, so a piecewise-smooth density is integrable and each element integrates its
//! own polynomial.
//!
//! ## Collocation with a jump
//! At a collocation node `x_i` the exterior limit along the normal is
//! `D_ext u(x_i) = D u(x_i) - u*(x_i) / 2`, where `u*` is the mean of the one-sided values weighted by
//! the angles the incident elements subtend at `x_i` (the limit of the double layer's delta-like part:
//! each sector of the tangent plane contributes its angle over `2 pi`; on a smooth surface the angles sum
//! to `2 pi`). The row-sum form of the boundary operator ([`super::operators`]) becomes
//!
//!   `(L u)_i = u*_i + sum_e sum_a D^e_ia (u^e_a - u*_i)`,
//!
//! (`D^e_ia` the 3x3 double-layer moment of local node `a` of element `e` at `x_i`), which equals the
//! assembled `L` applied to the nodal means `u*` plus the jump part
//! `sum_e sum_a D^e_ia (u^e_a - u*_(j(e,a)))`; the latter is non-zero only on elements whose values
//! differ from the nodal means, and is assembled on the fly for those elements only (the same singular
//! and near-singular rules as the assembly). For continuous data it vanishes and the nodal path is
//! recovered exactly.
//!
//! Tested by: `crates/bem/src/stokes/tests.rs` (`per_element_continuous_slip_equals_the_nodal_path`:
//! the jump part vanishes for continuous data;
//! `per_element_double_layer_of_a_rigid_motion_vanishes_outside`), `crates/bem/tests/stokes/rigid.rs`
//! (`per_element_slip_with_a_jump_matches_lamb`: a slip that jumps at the equator against Lamb's
//! solution).

use super::kernels::StokesPair;
use crate::element::Order;
use crate::error::BemError;
use crate::integrate::{element_moments, NodeSingularRules, QuadratureOptions, TargetLocation};
use crate::kernel::Target;
use crate::space::BoundarySpace;
use nalgebra::Vector3;
use rayon::prelude::*;

/// Per element and local node, the weight of that element's value in the node's mean: the angle the
/// element subtends at the node divided by the sum over the incident elements (`pi` at mid-edge nodes).
pub fn node_weights(space: &BoundarySpace) -> Vec<[f64; 6]> {
    let order = space.order();
    let nb = order.nodes();
    let mut w: Vec<[f64; 6]> = space
        .prepared()
        .iter()
        .map(|el| {
            let mut out = [0.0; 6];
            for (a, o) in out.iter_mut().enumerate().take(nb) {
                *o = corner_angle(order, a, el);
            }
            out
        })
        .collect();
    for inc in space.incidence() {
        let total: f64 = inc.iter().map(|&(e, a)| w[e][a]).sum();
        for &(e, a) in inc {
            w[e][a] = if total > 0.0 {
                w[e][a] / total
            } else {
                1.0 / inc.len() as f64
            };
        }
    }
    w
}

fn corner_angle(order: Order, a: usize, el: &crate::integrate::PreparedElement) -> f64 {
    let p = order.node_ref(a);
    let m = el.geom.map(p[0], p[1]);
    let (u, v) = match a {
        0 => (m.t_xi, m.t_eta),
        1 => (-m.t_xi, m.t_eta - m.t_xi),
        2 => (-m.t_eta, m.t_xi - m.t_eta),
        _ => return std::f64::consts::PI,
    };
    let c = u.dot(&v) / (u.norm() * v.norm());
    if c.is_finite() {
        c.clamp(-1.0, 1.0).acos()
    } else {
        0.0
    }
}

/// Check per-element data (one entry per element, finite values at the element's nodes).
pub fn check(space: &BoundarySpace, v: &[[Vector3<f64>; 6]]) -> Result<(), BemError> {
    let ne = space.elements().len();
    if v.len() != ne {
        return Err(BemError::Length {
            what: "per-element slip",
            expected: ne,
            actual: v.len(),
        });
    }
    let nb = space.order().nodes();
    for (e, ve) in v.iter().enumerate() {
        for (a, x) in ve.iter().enumerate().take(nb) {
            if let Some(c) = (0..3).find(|&c| !x[c].is_finite()) {
                return Err(BemError::NonFinite {
                    what: "per-element slip",
                    index: 3 * (6 * e + a) + c,
                    value: x[c],
                });
            }
        }
    }
    Ok(())
}

/// The angle-weighted nodal means `u*` (layout `3 j + c`) of checked per-element data.
pub fn nodal_mean(
    space: &BoundarySpace,
    weights: &[[f64; 6]],
    v: &[[Vector3<f64>; 6]],
) -> Vec<f64> {
    let mut out = vec![0.0; 3 * space.n_dofs()];
    for (j, inc) in space.incidence().iter().enumerate() {
        let mut s = Vector3::zeros();
        for &(e, a) in inc {
            s += v[e][a] * weights[e][a];
        }
        for c in 0..3 {
            out[3 * j + c] = s[c];
        }
    }
    out
}

/// The jump part `sum_e sum_a D^e_ia (u^e_a - u*_(j(e,a)))` at every collocation node (layout `3 i + c`),
/// over the elements whose values differ from the nodal means by more than `1e-12` of the largest value.
pub fn jump_rhs(
    space: &BoundarySpace,
    quad: &QuadratureOptions,
    v: &[[Vector3<f64>; 6]],
    mean: &[f64],
) -> Vec<f64> {
    let nb = space.order().nodes();
    let scale = v
        .iter()
        .flat_map(|ve| ve.iter().take(nb).map(|x| x.amax()))
        .fold(0.0f64, f64::max);
    let jumps: Vec<(usize, [Vector3<f64>; 6])> = v
        .iter()
        .enumerate()
        .filter_map(|(e, ve)| {
            let dofs = &space.elements()[e];
            let mut d = [Vector3::zeros(); 6];
            let mut big = false;
            for a in 0..nb {
                let j = dofs[a];
                d[a] = ve[a] - Vector3::new(mean[3 * j], mean[3 * j + 1], mean[3 * j + 2]);
                big |= d[a].amax() > 1e-12 * scale;
            }
            big.then_some((e, d))
        })
        .collect();
    let mut out = vec![0.0; 3 * space.n_dofs()];
    if jumps.is_empty() {
        return out;
    }
    let rules = NodeSingularRules::new(space.order(), space.quadrature());
    out.par_chunks_mut(3).enumerate().for_each(|(i, row)| {
        let target = Target {
            x: space.nodes()[i].coords,
            n: space.node_normals()[i],
        };
        let inc = &space.incidence()[i];
        for (e, d) in &jumps {
            let elem = &space.prepared()[*e];
            let mom = match inc.iter().find(|(ei, _)| ei == e) {
                Some(&(_, a)) => rules.moments(&StokesPair, &target, elem, a),
                None => element_moments(&StokesPair, &target, elem, TargetLocation::Off, quad),
            };
            for (a, da) in d.iter().enumerate().take(nb) {
                for (r, o) in row.iter_mut().enumerate() {
                    for c in 0..3 {
                        *o += mom[a][9 + r * 3 + c] * da[c];
                    }
                }
            }
        }
    });
    out
}
