//! The exterior Neumann problem for Laplace's equation, second-kind direct collocation formulation.
//!
//! Find `u` harmonic outside the closed surface `S`, `u -> 0` at infinity, with `du/dn = g` on `S`
//! (normal OUT of the body, into the exterior). Green's representation in the exterior domain (whose own
//! outward normal is `-n`) gives, for `x` outside,
//!
//!   `u(x) = int_S dG/dn_y(x, y) u(y) dS_y - int_S G(x, y) g(y) dS_y = (K u)(x) - (V g)(x)`,
//!
//! and the exterior limit `K u -> K u - (K 1) u` on `S` (at a smooth point `K 1 = -1/2`, so the jump is
//! `+u/2`) gives the boundary integral equation
//!
//!   `(1 + K 1)(x) u(x) - (K u)(x) = -(V g)(x)`,   i.e. `(1/2) u - K u = -V g` at smooth points.
//!
//! Checked: on the unit sphere `K = -V/2` and `V Y_l = Y_l / (2l+1)`, so the operator has eigenvalues
//! `(l+1)/(2l+1)` and maps `u = -Y_l/(l+1)` (exterior solution with `g = Y_l`) to `-Y_l/(2l+1) = -V g`.
//! The operator `(1/2) I - K` is invertible (the exterior Neumann problem is uniquely solvable for every
//! `g`; no compatibility condition, no null space), and its spectrum on smooth surfaces is bounded away
//! from zero, so GMRES converges in a mesh-independent number of iterations.
//!
//! Discretization: continuous P1 (flat) or P2 (curved, isoparametric) collocation at the nodes. The free
//! term `1 + K 1` is computed from the assembled rows (`1 + sum_j K_ij`), so kinks of the discrete surface
//! at nodes are accounted for and the constant mode is exact. Neumann data are given as a continuous
//! nodal interpolant plus one constant per element group ([`NeumannData`]): the group constants are
//! integrated exactly (`V 1_g` columns from the assembly), so a flux that jumps across a group boundary
//! is not smeared.
//!
//! Tested by: `crates/bem/tests/bem/exact.rs` (`neumann_data_p_l_gives_minus_p_l_over_l_plus_1`: the
//! eigen-relation above; `uniform_flux_sphere_has_c_equal_one_over_r`: a group constant;
//! `gmres_matches_lu_and_reports_its_residual`); [`ExteriorNeumann::solve_with_known`] by
//! `crates/particle/tests/rim/mod.rs` (the rim's singular part on the free Janus sphere).

use crate::assembly::assemble;
use crate::error::BemError;
use crate::kernel::LaplaceKernel;
use crate::solver::{gmres, matvec, DenseLu, GmresOptions};
use crate::space::BoundarySpace;
use faer::Mat;
use std::time::Instant;

/// How the dense system is solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolverKind {
    /// Dense LU, factored once at construction and reused for every right-hand side.
    Lu,
    /// GMRES on the dense operator (no factorization; a residual is reported).
    Gmres(GmresOptions),
}

/// Neumann data `g = du/dn`: on element `e` at local node `a`, `nodal[dof(e, a)] + group[group(e)]`.
#[derive(Debug, Clone, PartialEq)]
pub struct NeumannData {
    /// Continuous part, one value per node.
    pub nodal: Vec<f64>,
    /// Constant per element group (length `n_groups`; may be empty for none).
    pub group: Vec<f64>,
}

impl NeumannData {
    /// Continuous nodal data only.
    pub fn nodal(nodal: Vec<f64>) -> Self {
        Self {
            nodal,
            group: Vec::new(),
        }
    }

    /// Local nodal values on element `e`.
    pub fn local(&self, space: &BoundarySpace, e: usize) -> [f64; 6] {
        let mut g = space.local(e, &self.nodal);
        if let Some(c) = self.group.get(space.groups()[e]) {
            for v in g.iter_mut().take(space.order().nodes()) {
                *v += c;
            }
        }
        g
    }

    fn check(&self, space: &BoundarySpace) -> Result<(), BemError> {
        if self.nodal.len() != space.n_dofs() {
            return Err(BemError::Length {
                what: "nodal Neumann data",
                expected: space.n_dofs(),
                actual: self.nodal.len(),
            });
        }
        if !self.group.is_empty() && self.group.len() != space.n_groups() {
            return Err(BemError::Length {
                what: "group Neumann data",
                expected: space.n_groups(),
                actual: self.group.len(),
            });
        }
        for (index, &value) in self.nodal.iter().chain(&self.group).enumerate() {
            if !value.is_finite() {
                return Err(BemError::NonFinite {
                    what: "Neumann data",
                    index,
                    value,
                });
            }
        }
        Ok(())
    }
}

/// Wall-clock seconds of the set-up phases.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    /// Operator assembly.
    pub assembly_s: f64,
    /// LU factorization (0 for GMRES).
    pub factor_s: f64,
}

/// A solved boundary: nodal values of `u` and how the solve went.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// `u` at the nodes.
    pub u: Vec<f64>,
    /// GMRES iterations (0 for LU).
    pub iterations: usize,
    /// Relative residual `|b - A u| / |b|` (recomputed for LU too).
    pub residual: f64,
    /// Wall-clock seconds of this solve (right-hand side and solve).
    pub solve_s: f64,
}

/// The assembled (and, for LU, factored) exterior Neumann operator of one mesh.
#[derive(Debug)]
pub struct ExteriorNeumann {
    space: BoundarySpace,
    a: Mat<f64>,
    v: Mat<f64>,
    v_groups: Vec<Vec<f64>>,
    lu: Option<DenseLu>,
    solver: SolverKind,
    timings: Timings,
}

impl ExteriorNeumann {
    /// Assemble `(1 + K1) I - K` and `V` on `space` and factor (for [`SolverKind::Lu`]).
    pub fn new(space: BoundarySpace, solver: SolverKind) -> Result<Self, BemError> {
        let t0 = Instant::now();
        let mut op = assemble(&space, &LaplaceKernel);
        let n = space.n_dofs();
        let mut comps = std::mem::take(&mut op.components).into_iter();
        let (Some(v), Some(mut a)) = (comps.next(), comps.next()) else {
            return Err(BemError::Length {
                what: "kernel components",
                expected: 2,
                actual: 0,
            });
        };
        // a currently holds K; turn it into (1 + K1) I - K.
        for i in 0..n {
            let mut row_sum = 0.0;
            for j in 0..n {
                row_sum += a[(i, j)];
            }
            for j in 0..n {
                a[(i, j)] = -a[(i, j)];
            }
            a[(i, i)] += 1.0 + row_sum;
        }
        let v_groups = op.group_columns.swap_remove(0);
        let assembly_s = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let lu = match solver {
            SolverKind::Lu => Some(DenseLu::new(&a)?),
            SolverKind::Gmres(_) => None,
        };
        let factor_s = if lu.is_some() {
            t1.elapsed().as_secs_f64()
        } else {
            0.0
        };
        Ok(Self {
            space,
            a,
            v,
            v_groups,
            lu,
            solver,
            timings: Timings {
                assembly_s,
                factor_s,
            },
        })
    }

    /// The space.
    pub fn space(&self) -> &BoundarySpace {
        &self.space
    }
    /// Set-up timings.
    pub fn timings(&self) -> Timings {
        self.timings
    }
    /// The system matrix `(1 + K1) I - K`.
    pub fn system_matrix(&self) -> &Mat<f64> {
        &self.a
    }
    /// The single-layer matrix `V`.
    pub fn single_layer(&self) -> &Mat<f64> {
        &self.v
    }

    /// The right-hand side `-V g`.
    pub fn rhs(&self, data: &NeumannData) -> Result<Vec<f64>, BemError> {
        data.check(&self.space)?;
        let mut b = matvec(&self.v, &data.nodal);
        negated_with_groups(&mut b, &data.group, &self.v_groups);
        Ok(b)
    }

    /// Solve for `u` on the surface.
    pub fn solve(&self, data: &NeumannData) -> Result<Solution, BemError> {
        let t0 = Instant::now();
        let b = self.rhs(data)?;
        self.solve_rhs(b, t0)
    }

    /// Solve for `w = u - S` where `S` is a known part of `u` (e.g. a rim's singular part,
    /// [`crate::rim::RimSubtraction`]) given by its nodal values `known_nodal` and the double layer of its
    /// interpolation remainder at the nodes, `known_remainder = (K (S - I_h S))(x_i)`: the right-hand side
    /// is `-V g - A S_h + known_remainder`, the known part's residual subtracted exactly. `u` is then
    /// `w` plus `S` (not its interpolant). Errors on lengths other than the number of nodes or
    /// non-finite entries.
    pub fn solve_with_known(
        &self,
        data: &NeumannData,
        known_nodal: &[f64],
        known_remainder: &[f64],
    ) -> Result<Solution, BemError> {
        let t0 = Instant::now();
        let n = self.space.n_dofs();
        for (what, v) in [
            ("known nodal values", known_nodal),
            ("known remainder", known_remainder),
        ] {
            if v.len() != n {
                return Err(BemError::Length {
                    what,
                    expected: n,
                    actual: v.len(),
                });
            }
            if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(BemError::NonFinite { what, index, value });
            }
        }
        let mut b = self.rhs(data)?;
        let a_s = matvec(&self.a, known_nodal);
        for ((bi, asi), ri) in b.iter_mut().zip(&a_s).zip(known_remainder) {
            *bi += ri - asi;
        }
        self.solve_rhs(b, t0)
    }

    fn solve_rhs(&self, b: Vec<f64>, t0: Instant) -> Result<Solution, BemError> {
        let (u, iterations) = match (&self.lu, self.solver) {
            (Some(lu), _) => (lu.solve(&b)?, 0),
            (None, SolverKind::Gmres(opts)) => {
                let s = gmres(|x| matvec(&self.a, x), &b, &opts)?;
                (s.x, s.iterations)
            }
            (None, SolverKind::Lu) => (DenseLu::new(&self.a)?.solve(&b)?, 0),
        };
        let au = matvec(&self.a, &u);
        let rn: f64 = au.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum();
        let bn: f64 = b.iter().map(|x| x * x).sum();
        let residual = if bn > 0.0 {
            (rn / bn).sqrt()
        } else {
            rn.sqrt()
        };
        Ok(Solution {
            u,
            iterations,
            residual,
            solve_s: t0.elapsed().as_secs_f64(),
        })
    }
}

/// `b <- -(b + sum_k g_k V 1_k)`: the right-hand side `-V g` from the single layer of the nodal data
/// `b` and the per-group constant fluxes `g_k` (columns `V 1_k`).
pub(crate) fn negated_with_groups(b: &mut [f64], group: &[f64], v_groups: &[Vec<f64>]) {
    for (g, col) in group.iter().zip(v_groups) {
        for (bi, ci) in b.iter_mut().zip(col) {
            *bi += g * ci;
        }
    }
    for bi in b.iter_mut() {
        *bi = -*bi;
    }
}
