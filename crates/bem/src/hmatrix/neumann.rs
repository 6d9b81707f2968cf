//! The exterior Neumann problem of [`crate::exterior`] on compressed operators, solved by GMRES
//! with a block-Jacobi preconditioner.
//!
//! The equation and its discretization are those of [`crate::exterior::ExteriorNeumann`]:
//! `(1 + K 1)_i u_i - (K u)_i = -(V g)_i` at the collocation nodes, with `K` and `V` the
//! [`CollocationOperator`]s of the double and single layer, the free term `1 + K 1` from one product
//! with the vector of ones, and group-constant Neumann data through the exact columns `V 1_g`. The
//! system is applied as `y = (1 + K 1) x - K x` and never stored.
//!
//! The second-kind operator needs no preconditioner: its spectrum lies in a bounded interval away
//! from zero, and GMRES reaches `1e-12` in 6 iterations on the level-3 sphere (2562 unknowns),
//! flat in the mesh (the iteration counts of docs/benchmarks.md). [`BlockJacobi`] on the leaf
//! clusters of the nodes (each diagonal block `S_tt` computed exactly, the dense assembly's entries,
//! and factored by LU) is the hook for first-kind systems, where it pays (39 against 48 iterations
//! for the single layer at 2562 unknowns): it is offered here
//! ([`HExteriorNeumann::solve_preconditioned`], built on first use) and measured against the plain
//! solve, and it takes more iterations (11 against 6 at 2562 unknowns) on this well-conditioned
//! system.
//!
//! Cost: two operators of [`CollocationOperator`]'s size; each GMRES iteration one product with `K`.
//!
//! Tested by: `crates/bem/tests/bem/hmatrix.rs` (`h_neumann_solve_matches_dense_lu_and_the_exact_sphere`,
//! `block_jacobi_cuts_the_iterations_of_the_first_kind_single_layer_system`,
//! `the_budget_refuses_an_operator_before_assembly`).

use super::collocation::{exact_entry, CollocationEstimate, CollocationOperator};
use super::{HBudget, HMatrixError, HOptions};
use crate::error::BemError;
use crate::exterior::{negated_with_groups, NeumannData, Solution};
use crate::integrate::NodeSingularRules;
use crate::kernel::{LaplaceDoubleLayer, LaplaceSingleLayer};
use crate::solver::{gmres_operator, GmresOptions, LinearOperator};
use crate::space::BoundarySpace;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::Mat;
use rayon::prelude::*;
use std::sync::OnceLock;
use std::time::Instant;

/// Block Jacobi: the LU factors of diagonal blocks on disjoint index sets covering `0..n`.
#[derive(Debug)]
pub struct BlockJacobi {
    n: usize,
    blocks: Vec<(Vec<usize>, PartialPivLu<f64>)>,
}

impl BlockJacobi {
    /// Factor the blocks `entry(i, j)` for `i, j` in each index set.
    pub fn new(
        n: usize,
        sets: &[Vec<usize>],
        entry: &(dyn Fn(usize, usize) -> f64 + Sync),
    ) -> Self {
        let blocks = sets
            .par_iter()
            .map(|idx| {
                let m = Mat::from_fn(idx.len(), idx.len(), |a, b| entry(idx[a], idx[b]));
                (idx.clone(), m.partial_piv_lu())
            })
            .collect();
        Self { n, blocks }
    }
}

impl LinearOperator for BlockJacobi {
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let parts: Vec<Vec<f64>> = self
            .blocks
            .par_iter()
            .map(|(idx, lu)| {
                let mut r = Mat::from_fn(idx.len(), 1, |a, _| x[idx[a]]);
                lu.solve_in_place(r.as_mut());
                (0..idx.len()).map(|a| r[(a, 0)]).collect()
            })
            .collect();
        for ((idx, _), part) in self.blocks.iter().zip(parts) {
            for (a, v) in idx.iter().zip(part) {
                y[*a] = v;
            }
        }
    }
}

/// The system operator `x -> (1 + K 1) x - K x`.
#[derive(Debug)]
pub struct NeumannSystem<'a> {
    free: &'a [f64],
    double: &'a CollocationOperator,
}

impl LinearOperator for NeumannSystem<'_> {
    fn nrows(&self) -> usize {
        self.free.len()
    }
    fn ncols(&self) -> usize {
        self.free.len()
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        self.double.apply(x, y);
        for ((yi, xi), f) in y.iter_mut().zip(x).zip(self.free) {
            *yi = f * xi - *yi;
        }
    }
}

/// Wall-clock seconds and sizes of the set-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HNeumannTimings {
    /// Both operators' assembly.
    pub assembly_s: f64,
    /// Bytes of both operators.
    pub bytes: u64,
}

/// The compressed exterior Neumann operator of one mesh (see the module doc).
#[derive(Debug)]
pub struct HExteriorNeumann {
    space: BoundarySpace,
    single: CollocationOperator,
    double: CollocationOperator,
    free: Vec<f64>,
    v_groups: Vec<Vec<f64>>,
    preconditioner: OnceLock<BlockJacobi>,
    gmres: GmresOptions,
    timings: HNeumannTimings,
}

impl HExteriorNeumann {
    /// The estimate of both operators (the single layer's; the double layer's is the same size).
    pub fn estimate(
        space: &BoundarySpace,
        opts: &HOptions,
    ) -> Result<CollocationEstimate, HMatrixError> {
        let one = CollocationOperator::estimate(space, opts)?;
        Ok(CollocationEstimate {
            far: super::HEstimate {
                dense_entries: 2 * one.far.dense_entries,
                low_rank_entries: 2 * one.far.low_rank_entries,
                kernel_evaluations: 2 * one.far.kernel_evaluations,
            },
            near_pairs: 2 * one.near_pairs,
            near_entries: 2 * one.near_entries,
            bytes: 2 * one.bytes + (one.unknowns * opts.leaf_size * 8) as u64,
            seconds: 2.0 * one.seconds,
            ..one
        })
    }

    /// Assemble `V` and `K` compressed and the preconditioner, refused before assembly when the
    /// estimate of both exceeds `budget`.
    pub fn new(
        space: BoundarySpace,
        opts: &HOptions,
        budget: &HBudget,
        gmres: GmresOptions,
    ) -> Result<Self, HMatrixError> {
        Self::estimate(&space, opts)?.check(budget)?;
        let t0 = Instant::now();
        let half = HBudget {
            max_bytes: budget.max_bytes / 2,
            max_seconds: budget.max_seconds / 2.0,
        };
        let single = CollocationOperator::new(&space, &LaplaceSingleLayer, opts, &half)?;
        let double = CollocationOperator::new(&space, &LaplaceDoubleLayer, opts, &half)?;
        let n = space.n_dofs();
        let mut k1 = vec![0.0; n];
        double.apply(&vec![1.0; n], &mut k1);
        let free: Vec<f64> = k1.iter().map(|k| 1.0 + k).collect();
        let v_groups = (0..space.n_groups())
            .filter_map(|g| single.group_column(g))
            .collect();
        let assembly_s = t0.elapsed().as_secs_f64();
        let bytes = single.stats().bytes + double.stats().bytes;
        Ok(Self {
            space,
            single,
            double,
            free,
            v_groups,
            preconditioner: OnceLock::new(),
            gmres,
            timings: HNeumannTimings { assembly_s, bytes },
        })
    }

    /// The space.
    pub fn space(&self) -> &BoundarySpace {
        &self.space
    }
    /// The compressed single layer `V`.
    pub fn single_layer(&self) -> &CollocationOperator {
        &self.single
    }
    /// The compressed double layer `K`.
    pub fn double_layer(&self) -> &CollocationOperator {
        &self.double
    }
    /// The system operator `(1 + K 1) I - K`.
    pub fn system(&self) -> NeumannSystem<'_> {
        NeumannSystem {
            free: &self.free,
            double: &self.double,
        }
    }
    /// The block-Jacobi preconditioner of the system (built on first use).
    pub fn preconditioner(&self) -> &BlockJacobi {
        self.preconditioner.get_or_init(|| {
            let rules = NodeSingularRules::new(self.space.order(), self.space.quadrature());
            let entry = |i: usize, j: usize| {
                let k = exact_entry(&self.space, &LaplaceDoubleLayer, &rules, i, j);
                if i == j {
                    self.free[i] - k
                } else {
                    -k
                }
            };
            BlockJacobi::new(self.space.n_dofs(), self.double.leaf_clusters(), &entry)
        })
    }
    /// Set-up timings and bytes.
    pub fn timings(&self) -> HNeumannTimings {
        self.timings
    }

    /// The right-hand side `-V g` (the nodal part through `V`, the group constants through `V 1_g`).
    pub fn rhs(&self, data: &NeumannData) -> Result<Vec<f64>, BemError> {
        let n = self.space.n_dofs();
        if data.nodal.len() != n {
            return Err(BemError::Length {
                what: "nodal Neumann data",
                expected: n,
                actual: data.nodal.len(),
            });
        }
        if !data.group.is_empty() && data.group.len() != self.space.n_groups() {
            return Err(BemError::Length {
                what: "group Neumann data",
                expected: self.space.n_groups(),
                actual: data.group.len(),
            });
        }
        for (index, &value) in data.nodal.iter().chain(&data.group).enumerate() {
            if !value.is_finite() {
                return Err(BemError::NonFinite {
                    what: "Neumann data",
                    index,
                    value,
                });
            }
        }
        let mut b = vec![0.0; n];
        self.single.apply(&data.nodal, &mut b);
        negated_with_groups(&mut b, &data.group, &self.v_groups);
        Ok(b)
    }

    /// Solve for `u` on the surface by GMRES (the iterations and the residual of the compressed
    /// system in the [`Solution`]).
    pub fn solve(&self, data: &NeumannData) -> Result<Solution, BemError> {
        let t0 = Instant::now();
        let b = self.rhs(data)?;
        let s = gmres_operator(&self.system(), None, &b, &self.gmres)?;
        Ok(Solution {
            u: s.x,
            iterations: s.iterations,
            residual: s.residual,
            solve_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// The same solve with the block-Jacobi preconditioner on the right (see the module doc).
    pub fn solve_preconditioned(&self, data: &NeumannData) -> Result<Solution, BemError> {
        let t0 = Instant::now();
        let b = self.rhs(data)?;
        let s = gmres_operator(&self.system(), Some(self.preconditioner()), &b, &self.gmres)?;
        Ok(Solution {
            u: s.x,
            iterations: s.iterations,
            residual: s.residual,
            solve_s: t0.elapsed().as_secs_f64(),
        })
    }
}
