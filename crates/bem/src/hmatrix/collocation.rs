//! A collocation operator of [`crate::assembly`] as `A = K W + C`, with `K` compressed as an
//! [`HMatrix`].
//!
//! The dense assembly sums, for row `i` (node `x_i`) and element `e`, the moments
//! `m_a(x_i) = int_e k(x_i, y) N_a(y) dS_y` by the rule [`crate::integrate`] picks: the 7-point
//! regular rule `m_a = sum_q k(x_i, y_q) w_q N_a(y_q)` when `e` is far (`|x_i - c_e| > far_ratio
//! rho_e`), a collapsed Gauss, adaptive or singular rule otherwise. Hence, exactly,
//!
//!   `A = K W + C`,  `K_iq = k(x_i, y_q)`,  `W_qj = sum_{a: dof(e_q, a) = j} w_q N_a(y_q)`,
//!   `C_ij = sum_{e near i} sum_{a: dof(e, a) = j} (m_a(x_i) - sum_{q in e} K_iq w_q N_a(y_q))`,
//!
//! where `q` runs over the regular points of every element (7 per element), `W` is sparse (6 entries
//! per point), and `C` is sparse (the elements within `far_ratio` bounding radii of each node). `K`
//! is a point-kernel matrix with closed-form entries, so ACA builds its far blocks from entries that
//! cost one kernel evaluation each; `C` is computed once with the crate's own near, singular and
//! adaptive rules. Each block of `K` is multiplied by its rows of `W` as soon as ACA has built it
//! ([`HMatrix::new_folded`]), so `K W` is stored block by block with node columns (about 1.5 times
//! fewer numbers than `K`) and `K` never is; the product is `y = (K W) x + C x`. Group-constant data
//! (`A 1_g`, exact) use the same split: `K (W 1_g)`, accumulated while the blocks are built, plus the
//! group sums of `C`.
//!
//! Accuracy: `A - (H W + C) = (K - H) W`, of relative size about [`HOptions::tolerance`].
//! Cost: `7 n_e` columns of `K` (about `3.5 n` for P2) enter ACA; `C` holds about 375 entries per
//! row for the default quadrature options (measured on the icosphere).
//!
//! Tested by: `crates/bem/tests/bem/hmatrix.rs` (`h_matvec_matches_the_dense_single_and_double_layer`,
//! `exact_entries_equal_the_dense_assembly`).

use super::{cluster::ClusterTree, SECONDS_PER_KERNEL_EVALUATION};
use super::{HBudget, HEstimate, HMatrix, HMatrixError, HOptions, HStats, HStructure, SparseRows};
use crate::integrate::{element_moments, NodeSingularRules, OffRule, TargetLocation};
use crate::kernel::{Kernel, Source, Target};
use crate::solver::LinearOperator;
use crate::space::BoundarySpace;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::time::Instant;

/// Bytes per stored entry of the near-field correction (a `u32` column and an `f64` value).
pub const BYTES_PER_NEAR_ENTRY: u64 = 12;

/// The cost of one collocation operator, estimated before anything large is allocated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollocationEstimate {
    /// Unknowns.
    pub unknowns: usize,
    /// The far part's blocks.
    pub far: HEstimate,
    /// Near (node, element) pairs, every one of which is integrated by a near or singular rule.
    pub near_pairs: u64,
    /// Entries of the near correction (estimated: near pairs times nodes per element).
    pub near_entries: u64,
    /// Bytes of the operator (blocks, correction, weights).
    pub bytes: u64,
    /// Seconds of the assembly on the machine's threads (estimated from the kernel evaluations).
    pub seconds: f64,
}

impl CollocationEstimate {
    /// [`HMatrixError::TooLarge`] or [`HMatrixError::TooSlow`] when the estimate exceeds `budget`.
    pub fn check(&self, budget: &HBudget) -> Result<(), HMatrixError> {
        if self.bytes > budget.max_bytes {
            return Err(HMatrixError::TooLarge {
                unknowns: self.unknowns,
                bytes: self.bytes,
                what: "estimate",
                limit: budget.max_bytes,
            });
        }
        if self.seconds > budget.max_seconds {
            return Err(HMatrixError::TooSlow {
                unknowns: self.unknowns,
                seconds: self.seconds,
                limit: budget.max_seconds,
            });
        }
        Ok(())
    }
}

/// Measured facts of a built operator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollocationStats {
    /// The far part.
    pub far: HStats,
    /// Stored entries of the near correction.
    pub near_entries: u64,
    /// Bytes of the operator (blocks, correction, weights).
    pub bytes: u64,
    /// Seconds of the assembly.
    pub assembly_s: f64,
}

/// The compressed collocation operator `A = H W + C` of one scalar kernel (see the module doc).
#[derive(Debug, Clone)]
pub struct CollocationOperator {
    n: usize,
    far: HMatrix,
    n_groups: usize,
    /// `group_far[g]`: `H W 1_g`, the far part of the group column.
    group_far: Vec<Vec<f64>>,
    row_start: Vec<usize>,
    near_cols: Vec<u32>,
    near_vals: Vec<f64>,
    /// `group_near[g][i]`: the correction's sum over the near elements of group `g` and their nodes.
    group_near: Vec<Vec<f64>>,
    leaves: Vec<Vec<usize>>,
    stats: CollocationStats,
}

struct Points {
    nodes: Vec<Vector3<f64>>,
    quad: Vec<Vector3<f64>>,
    centres: Vec<Vector3<f64>>,
    max_radius: f64,
}

fn points(space: &BoundarySpace) -> Points {
    let nodes = space.nodes().iter().map(|p| p.coords).collect();
    let quad = space
        .prepared()
        .iter()
        .flat_map(|e| e.regular_points().iter().map(|q| q.source.y))
        .collect();
    let centres = space.prepared().iter().map(|e| e.centre).collect();
    let max_radius = space
        .prepared()
        .iter()
        .map(|e| e.radius)
        .fold(0.0, f64::max);
    Points {
        nodes,
        quad,
        centres,
        max_radius,
    }
}

/// `W`: row `q` (a regular point of element `e`) holds `w_q N_a(y_q)` in column `dof(e, a)`.
fn weights(space: &BoundarySpace) -> SparseRows {
    let nb = space.order().nodes();
    let mut w = SparseRows {
        ncols: space.n_dofs(),
        row_start: vec![0],
        cols: Vec::new(),
        vals: Vec::new(),
    };
    for (e, elem) in space.prepared().iter().enumerate() {
        let dofs = &space.elements()[e];
        for q in elem.regular_points() {
            for a in 0..nb {
                w.cols.push(dofs[a] as u32);
                w.vals.push(q.w * q.n[a]);
            }
            w.row_start.push(w.cols.len());
        }
    }
    w
}

/// Call `near(e)` for every element whose rule for node `x` is not the regular one.
fn near_elements(
    space: &BoundarySpace,
    tree: &ClusterTree,
    max_radius: f64,
    x: &Vector3<f64>,
    mut near: impl FnMut(usize),
) {
    let far_ratio = space.quadrature().far_ratio;
    tree.within(x, far_ratio * max_radius, |e| {
        if space.prepared()[e].off_rule(x, space.quadrature()) != OffRule::Far {
            near(e);
        }
    });
}

impl CollocationOperator {
    /// The estimate of the operator on `space` with `opts`, computed from the cluster and block trees
    /// and a count of the near pairs (no kernel evaluated, nothing of the operator's size allocated).
    pub fn estimate(
        space: &BoundarySpace,
        opts: &HOptions,
    ) -> Result<CollocationEstimate, HMatrixError> {
        let p = points(space);
        let structure = HStructure::new(&p.nodes, &p.quad, opts)?;
        let w = weights(space);
        Ok(Self::estimate_with(space, &p, &structure, &w, opts))
    }

    fn estimate_with(
        space: &BoundarySpace,
        p: &Points,
        structure: &HStructure,
        w: &SparseRows,
        opts: &HOptions,
    ) -> CollocationEstimate {
        let far = structure.estimate_folded(opts, w);
        let etree = ClusterTree::new(&p.centres, 16);
        let near_pairs: u64 = p
            .nodes
            .par_iter()
            .map(|x| {
                let mut k = 0u64;
                near_elements(space, &etree, p.max_radius, x, |_| k += 1);
                k
            })
            .sum();
        let n = space.n_dofs() as u64;
        let ne = space.prepared().len().max(1) as u64;
        let nb = space.order().nodes() as u64;
        // Each near element brings `nb` columns; neighbouring elements share nodes, n / ne per element.
        let near_entries = (near_pairs * n / ne).min(near_pairs * nb);
        let incident: u64 = space.incidence().iter().map(|v| v.len() as u64).sum();
        let q = space.quadrature();
        let sing = 3 * (q.singular_points * q.singular_points) as u64;
        let mid = (q.mid_points * q.mid_points) as u64 + 7;
        let evaluations = far.kernel_evaluations + near_pairs * mid + incident * sing;
        let threads = rayon::current_num_threads().max(1) as f64;
        let quad_points = p.quad.len() as u64;
        let bytes = far.bytes()
            + near_entries * BYTES_PER_NEAR_ENTRY
            + quad_points * (2 * 24)
            + n * (8 * (1 + 2 * space.n_groups() as u64) + 24);
        CollocationEstimate {
            unknowns: space.n_dofs(),
            far,
            near_pairs,
            near_entries,
            bytes,
            seconds: evaluations as f64 * SECONDS_PER_KERNEL_EVALUATION / threads,
        }
    }

    /// Build the operator of the scalar `kernel` on `space`, refused before assembly when its
    /// estimate exceeds `budget`.
    pub fn new<K: Kernel<Value = f64>>(
        space: &BoundarySpace,
        kernel: &K,
        opts: &HOptions,
        budget: &HBudget,
    ) -> Result<Self, HMatrixError> {
        let t0 = Instant::now();
        let p = points(space);
        let structure = HStructure::new(&p.nodes, &p.quad, opts)?;
        let w = weights(space);
        let est = Self::estimate_with(space, &p, &structure, &w, opts);
        est.check(budget)?;
        let n = space.n_dofs();
        let targets: Vec<Target> = (0..n)
            .map(|i| Target {
                x: p.nodes[i],
                n: space.node_normals()[i],
            })
            .collect();
        let sources: Vec<Source> = space
            .prepared()
            .iter()
            .flat_map(|e| e.regular_points().iter().map(|q| q.source))
            .collect();
        let entry = |i: usize, q: usize| kernel.eval(&targets[i], &sources[q]);
        let near_budget = est.bytes - est.far.bytes();
        // W 1_g over the regular points: the probes whose products give the exact group columns.
        let probes: Vec<Vec<f64>> = (0..space.n_groups())
            .map(|g| {
                space
                    .prepared()
                    .iter()
                    .enumerate()
                    .flat_map(|(e, elem)| {
                        let on = space.groups()[e] == g;
                        elem.regular_points()
                            .iter()
                            .map(move |q| if on { q.w } else { 0.0 })
                    })
                    .collect()
            })
            .collect();
        let (far, group_far) = HMatrix::new_folded(
            &structure,
            &entry,
            opts,
            budget.max_bytes.saturating_sub(near_budget),
            &w,
            &probes,
        )?;
        drop(w);
        let nb = space.order().nodes();
        // The near correction, row by row.
        let etree = ClusterTree::new(&p.centres, 16);
        let rules = NodeSingularRules::new(space.order(), space.quadrature());
        let ng = space.n_groups();
        let rows: Vec<(Vec<u32>, Vec<f64>, Vec<f64>)> = (0..n)
            .into_par_iter()
            .map(|i| {
                let t = &targets[i];
                let mut entries: Vec<(u32, f64)> = Vec::new();
                let mut gsum = vec![0.0; ng];
                near_elements(space, &etree, p.max_radius, &t.x, |e| {
                    let elem = &space.prepared()[e];
                    let exact = match space.incidence()[i].iter().find(|(ei, _)| *ei == e) {
                        Some(&(_, a)) => rules.moments(kernel, t, elem, a),
                        None => element_moments(
                            kernel,
                            t,
                            elem,
                            TargetLocation::Off,
                            space.quadrature(),
                        ),
                    };
                    let mut point = [0.0; 6];
                    for q in elem.regular_points() {
                        let k = kernel.eval(t, &q.source);
                        for a in 0..nb {
                            point[a] += k * q.w * q.n[a];
                        }
                    }
                    let dofs = &space.elements()[e];
                    let g = space.groups()[e];
                    for a in 0..nb {
                        let c = exact[a] - point[a];
                        entries.push((dofs[a] as u32, c));
                        gsum[g] += c;
                    }
                });
                entries.sort_unstable_by_key(|&(j, _)| j);
                let mut cols: Vec<u32> = Vec::with_capacity(entries.len() / 2);
                let mut vals: Vec<f64> = Vec::with_capacity(entries.len() / 2);
                for (j, v) in entries {
                    match cols.last() {
                        Some(&last) if last == j => {
                            if let Some(x) = vals.last_mut() {
                                *x += v;
                            }
                        }
                        _ => {
                            cols.push(j);
                            vals.push(v);
                        }
                    }
                }
                (cols, vals, gsum)
            })
            .collect();
        let mut row_start = Vec::with_capacity(n + 1);
        row_start.push(0);
        let total: usize = rows.iter().map(|r| r.0.len()).sum();
        let mut near_cols = Vec::with_capacity(total);
        let mut near_vals = Vec::with_capacity(total);
        let mut group_near = vec![vec![0.0; n]; ng];
        for (i, (c, v, g)) in rows.into_iter().enumerate() {
            near_cols.extend_from_slice(&c);
            near_vals.extend_from_slice(&v);
            row_start.push(near_cols.len());
            for (k, s) in g.into_iter().enumerate() {
                group_near[k][i] = s;
            }
        }
        let leaves = structure
            .rows
            .leaves()
            .into_iter()
            .map(|c| {
                let cl = structure.rows.cluster(c);
                structure.rows.order()[cl.start..cl.end].to_vec()
            })
            .collect();
        let far_stats = far.stats();
        let bytes = far_stats.bytes()
            + near_cols.len() as u64 * BYTES_PER_NEAR_ENTRY
            + (n as u64) * 8 * (1 + 2 * ng as u64);
        Ok(Self {
            n,
            far,
            n_groups: ng,
            group_far,
            row_start,
            near_cols,
            near_vals,
            group_near,
            leaves,
            stats: CollocationStats {
                far: far_stats,
                near_entries: total as u64,
                bytes,
                assembly_s: t0.elapsed().as_secs_f64(),
            },
        })
    }

    /// Measured sizes and time.
    pub fn stats(&self) -> CollocationStats {
        self.stats
    }

    /// The leaf clusters of the nodes (original indices), the blocks of a block-Jacobi preconditioner.
    pub fn leaf_clusters(&self) -> &[Vec<usize>] {
        &self.leaves
    }

    /// `A 1_g`: the operator applied to the indicator of element group `g` (exact for data constant on
    /// the group), or `None` for a group the space does not have.
    pub fn group_column(&self, g: usize) -> Option<Vec<f64>> {
        if g >= self.n_groups {
            return None;
        }
        let mut y = self.group_far[g].clone();
        for (yi, c) in y.iter_mut().zip(&self.group_near[g]) {
            *yi += c;
        }
        Some(y)
    }
}

impl LinearOperator for CollocationOperator {
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        self.far.apply(x, y);
        y.par_iter_mut().enumerate().for_each(|(i, yi)| {
            let (s, e) = (self.row_start[i], self.row_start[i + 1]);
            let mut acc = 0.0;
            for (c, v) in self.near_cols[s..e].iter().zip(&self.near_vals[s..e]) {
                acc += v * x[*c as usize];
            }
            *yi += acc;
        });
    }
}

/// The dense entry `A_ij` exactly as [`crate::assembly::assemble`] computes it (the elements of
/// node `j`, each by the rule the assembly uses for target `i`).
pub fn exact_entry<K: Kernel<Value = f64>>(
    space: &BoundarySpace,
    kernel: &K,
    rules: &NodeSingularRules,
    i: usize,
    j: usize,
) -> f64 {
    let t = Target {
        x: space.nodes()[i].coords,
        n: space.node_normals()[i],
    };
    let mut acc = 0.0;
    for &(e, b) in &space.incidence()[j] {
        let elem = &space.prepared()[e];
        let m = match space.incidence()[i].iter().find(|(ei, _)| *ei == e) {
            Some(&(_, a)) => rules.moments(kernel, &t, elem, a),
            None => element_moments(kernel, &t, elem, TargetLocation::Off, space.quadrature()),
        };
        acc += m[b];
    }
    acc
}
