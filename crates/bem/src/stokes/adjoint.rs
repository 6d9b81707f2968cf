//! The adjoint (dual-consistent) mode tractions of the resistance route.
//!
//! The full route's generalized force of a slip is `F_s = W A^-1 L u_s` with `W` (6 x 3N) the rows
//! `W_k = int e^(k) phi_j dS` (the generalized-force functional of a nodal traction), `A` the first-kind
//! matrix and `L` the double-layer operator. With the six adjoint solves `Y = A^-T W^T` and `Z = L^T Y`,
//! `F_s = Z^T u_s` for any nodal slip: the discrete reciprocal theorem, exact to round-off. The
//! **adjoint traction** `g^(k) = M^-1 Z_k` (`M` the P2/P1 mass matrix, block diagonal over components)
//! is the traction field whose `L2` pairing with any slip in the space reproduces `Z_k^T u_s`; for a slip
//! outside the space (singular at a rim, or a function) `int u_s . g^(k) dS` is the natural extension.
//!
//! Why: the collocation tractions `f^(k) = A^-1 L e^(k)` converge at the nodal rate (about `h^3` on
//! curved P2), and `int u_s . f^(k)` inherits it, while the output functional computed consistently
//! with the adjoint converges at about twice the rate (measured in `docs/bem-stokes.md`: the squirmer's
//! `U` to 5e-7 at 1926 DOF against 1e-4 with `f^(k)`).
//!
//! Tested by: `crates/bem/src/stokes/tests.rs` (`squirmer_velocity_routes_and_field`: the reciprocal
//! route with the adjoint tractions against the full route and `U = 2 B1 / 3`;
//! `mass_matrix_on_own_unknowns_equals_the_space_path`: [`MassMatrix::with_unknowns`] against
//! [`MassMatrix::new`], 1e-13).

use super::surface::QuadPoint;
use crate::error::BemError;
use crate::space::BoundarySpace;

/// The scalar mass matrix `M_ij = int phi_i phi_j dS` in compressed rows.
///
/// Built on a space's own nodes ([`MassMatrix::new`]) or on unknowns of the caller's numbering
/// ([`MassMatrix::with_unknowns`]: e.g. the nodes of one part of the surface, whose system then shares
/// nothing with the rest).
#[derive(Debug, Clone)]
pub struct MassMatrix {
    rows: Vec<Vec<(usize, f64)>>,
}

impl MassMatrix {
    /// Assemble on `space` with the surface rule `rule` (unknown `j` is the space's node `j`).
    pub fn new(space: &BoundarySpace, rule: &[QuadPoint]) -> Self {
        let map: Vec<Option<[usize; 6]>> = space.elements().iter().copied().map(Some).collect();
        Self::assemble(space.n_dofs(), space.order().nodes(), &map, rule)
    }

    /// Assemble on `n_unknowns` unknowns with the surface rule `rule`: local node `a < nodes` of
    /// element `e` is unknown `element_unknowns[e][a]`; `None` leaves element `e` out of the system.
    ///
    /// Errors ([`BemError::InvalidOption`]) when `nodes` exceeds 6, an unknown is out of range, a rule
    /// point lies on an element outside the map, or an unknown belongs to no element of the map (its
    /// row would be empty).
    pub fn with_unknowns(
        n_unknowns: usize,
        nodes: usize,
        element_unknowns: &[Option<[usize; 6]>],
        rule: &[QuadPoint],
    ) -> Result<Self, BemError> {
        let invalid = |name, value: usize, reason| BemError::InvalidOption {
            name,
            value: value as f64,
            reason,
        };
        if nodes > 6 {
            return Err(invalid("nodes", nodes, "at most 6 nodes per element"));
        }
        let mut used = vec![false; n_unknowns];
        for dofs in element_unknowns.iter().flatten() {
            for &j in dofs.iter().take(nodes) {
                *used
                    .get_mut(j)
                    .ok_or(invalid("unknown", j, "out of range of the unknowns"))? = true;
            }
        }
        if let Some(j) = used.iter().position(|u| !u) {
            return Err(invalid("unknown", j, "belongs to no element of the map"));
        }
        if let Some(q) = rule
            .iter()
            .find(|q| !matches!(element_unknowns.get(q.point.element), Some(Some(_))))
        {
            return Err(invalid(
                "rule element",
                q.point.element,
                "a rule point lies on an element outside the map",
            ));
        }
        Ok(Self::assemble(n_unknowns, nodes, element_unknowns, rule))
    }

    /// The assembly behind both constructors (the map and the rule already checked).
    fn assemble(
        n: usize,
        nb: usize,
        element_unknowns: &[Option<[usize; 6]>],
        rule: &[QuadPoint],
    ) -> Self {
        let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        let mut local = vec![[[0.0; 6]; 6]; element_unknowns.len()];
        for q in rule {
            let m = &mut local[q.point.element];
            for a in 0..nb {
                for b in 0..nb {
                    m[a][b] += q.w * q.shape[a] * q.shape[b];
                }
            }
        }
        for (m, dofs) in local.iter().zip(element_unknowns) {
            let Some(dofs) = dofs else { continue };
            for a in 0..nb {
                for b in 0..nb {
                    rows[dofs[a]].push((dofs[b], m[a][b]));
                }
            }
        }
        for r in &mut rows {
            r.sort_by_key(|&(j, _)| j);
            let mut merged: Vec<(usize, f64)> = Vec::with_capacity(r.len());
            for &(j, v) in r.iter() {
                match merged.last_mut() {
                    Some(last) if last.0 == j => last.1 += v,
                    _ => merged.push((j, v)),
                }
            }
            *r = merged;
        }
        Self { rows }
    }

    /// The number of unknowns.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the matrix has no unknowns.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// `M x` (`x` of length [`Self::len`]).
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        self.rows
            .iter()
            .map(|r| r.iter().map(|&(j, v)| v * x[j]).sum())
            .collect()
    }

    /// Solve `M x = b` by Jacobi-preconditioned conjugate gradients to `tol` (relative residual).
    pub fn solve(&self, b: &[f64], tol: f64) -> Result<Vec<f64>, BemError> {
        let n = self.rows.len();
        if b.len() != n {
            return Err(BemError::Length {
                what: "mass-matrix right-hand side",
                expected: n,
                actual: b.len(),
            });
        }
        let diag: Vec<f64> = self
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| r.iter().find(|&&(j, _)| j == i).map_or(1.0, |&(_, v)| v))
            .collect();
        let bn = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut x = vec![0.0; n];
        if bn == 0.0 {
            return Ok(x);
        }
        let mut r = b.to_vec();
        let mut z: Vec<f64> = r.iter().zip(&diag).map(|(r, d)| r / d).collect();
        let mut p = z.clone();
        let mut rz: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
        let max_it = 10 * n + 100;
        for it in 0..max_it {
            let ap = self.apply(&p);
            let pap: f64 = p.iter().zip(&ap).map(|(a, b)| a * b).sum();
            if pap.is_nan() || pap <= 0.0 {
                return Err(BemError::NotPositiveDefinite {
                    what: "surface mass matrix",
                    iteration: it,
                    curvature: pap,
                });
            }
            let alpha = rz / pap;
            for i in 0..n {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            let rn = r.iter().map(|v| v * v).sum::<f64>().sqrt();
            if rn <= tol * bn {
                return Ok(x);
            }
            for i in 0..n {
                z[i] = r[i] / diag[i];
            }
            let rz_new: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..n {
                p[i] = z[i] + beta * p[i];
            }
        }
        let rn = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        Err(BemError::NotConverged {
            residual: rn / bn,
            iterations: max_it,
            tolerance: tol,
        })
    }
}
