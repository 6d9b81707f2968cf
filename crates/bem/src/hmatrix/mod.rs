//! Hierarchical matrices: a kernel matrix `A_ij = k(x_i, y_j)` between two point sets, stored as
//! dense near blocks and low-rank far blocks, applied in `O(n log n)`.
//!
//! The phases, one module each: [`cluster`] (the cluster tree of each point set by bounding-box
//! bisection), [`block`] (the block tree under strong admissibility `min(diam) <= eta dist`),
//! [`mod@aca`] (adaptive cross approximation of each admissible block to a relative tolerance, with
//! QR/SVD recompression), this module ([`HMatrix`]: assembly in parallel over blocks and the parallel
//! matrix-vector product), and [`collocation`] (the collocation operators of [`crate::space`] as
//! `K W + C`: the point kernel between collocation nodes and regular quadrature points, compressed
//! here block by block together with the sparse weight matrix `W` ([`HMatrix::new_folded`]), plus
//! the sparse near-field correction `C`) with
//! [`neumann`] (the exterior Neumann problem solved by preconditioned GMRES on them).
//!
//! Accuracy: every admissible block `B` is approximated to `|B - U V^T|_F <= tol |B|_F` (ACA's
//! estimate; tested against the full block), so `|A - H|_F <= tol |A|_F`, and the matrix-vector
//! product's relative error is of order `tol` times the ratio of `|A|_F |x|` to `|A x|`.
//!
//! Memory and time are estimated from the block tree before anything is allocated
//! ([`HStructure::estimate`]), and a size beyond [`HBudget`] is refused with [`HMatrixError::TooLarge`]
//! or [`HMatrixError::TooSlow`]; the bytes are counted again while the blocks are built, so a rank
//! the estimate underrated still stops at the limit.
//!
//! Tested by: the modules' tests and `crates/bem/tests/bem/hmatrix.rs` (the H-matrix product
//! against the dense operator on the sphere, the exterior Neumann solve against dense LU and the
//! exact solution, the budget refusal).

pub mod aca;
pub mod block;
pub mod cluster;
pub mod collocation;
pub mod neumann;

use crate::error::BemError;
use crate::solver::LinearOperator;
use aca::{aca, LowRank};
use block::{block_leaves, BlockLeaf};
use cluster::ClusterTree;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use thiserror::Error;

pub use collocation::CollocationOperator;
pub use neumann::HExteriorNeumann;

/// Errors of the H-matrix construction.
#[derive(Debug, Error)]
pub enum HMatrixError {
    /// The estimated (or, while building, the counted) memory exceeds the budget.
    #[error("{unknowns} unknowns need {bytes} bytes ({what}), above the limit of {limit} bytes")]
    TooLarge {
        /// Unknowns of the operator.
        unknowns: usize,
        /// Bytes estimated or counted.
        bytes: u64,
        /// Whether `bytes` is the estimate before allocating or the count while building.
        what: &'static str,
        /// The limit.
        limit: u64,
    },
    /// The estimated assembly time exceeds the budget.
    #[error("{unknowns} unknowns need an estimated {seconds:.1} s to assemble, above the limit of {limit:.1} s")]
    TooSlow {
        /// Unknowns of the operator.
        unknowns: usize,
        /// Estimated seconds.
        seconds: f64,
        /// The limit.
        limit: f64,
    },
    /// An invalid option.
    #[error("invalid H-matrix option {name} = {value}: {reason}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// An error of the underlying BEM (lengths, non-finite data, GMRES).
    #[error(transparent)]
    Bem(#[from] BemError),
}

/// H-matrix options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HOptions {
    /// Admissibility parameter `eta` in `min(diam) <= eta dist` (larger: fewer, larger blocks).
    pub eta: f64,
    /// Most points per leaf cluster.
    pub leaf_size: usize,
    /// Relative Frobenius tolerance of every low-rank block.
    pub tolerance: f64,
    /// The rank assumed for every admissible block in the estimate before assembly.
    pub rank_estimate: usize,
}

impl Default for HOptions {
    fn default() -> Self {
        Self {
            eta: 1.2,
            leaf_size: 48,
            tolerance: 1e-12,
            rank_estimate: 24,
        }
    }
}

impl HOptions {
    /// Check every option.
    pub fn check(&self) -> Result<(), HMatrixError> {
        let bad = |name, value, reason| {
            Err(HMatrixError::InvalidOption {
                name,
                value,
                reason,
            })
        };
        if !(self.eta.is_finite() && self.eta > 0.0) {
            return bad("eta", self.eta, "must be finite and positive");
        }
        if self.leaf_size < 2 || self.leaf_size > 4096 {
            return bad("leaf_size", self.leaf_size as f64, "must be in 2..=4096");
        }
        if !(self.tolerance > 1e-15 && self.tolerance < 1.0) {
            return bad("tolerance", self.tolerance, "must be in (1e-15, 1)");
        }
        if self.rank_estimate == 0 {
            return bad("rank_estimate", 0.0, "must be positive");
        }
        Ok(())
    }
}

/// The memory and time an assembly may use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HBudget {
    /// Bytes.
    pub max_bytes: u64,
    /// Seconds of assembly (estimated).
    pub max_seconds: f64,
}

impl Default for HBudget {
    /// 8 GB (`8 * 10^9` bytes, the workspace's memory default) and one hour.
    fn default() -> Self {
        Self {
            max_bytes: 8_000_000_000,
            max_seconds: 3600.0,
        }
    }
}

/// Seconds per kernel evaluation on one core (a measured upper value for the Laplace kernels of
/// [`crate::kernel`], including the bookkeeping of ACA and of the quadrature loops).
pub const SECONDS_PER_KERNEL_EVALUATION: f64 = 2.5e-8;

/// What a block tree will cost, before the blocks are built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HEstimate {
    /// Entries of the dense blocks.
    pub dense_entries: u64,
    /// Entries of the low-rank factors at [`HOptions::rank_estimate`].
    pub low_rank_entries: u64,
    /// Kernel evaluations of the assembly (dense entries plus ACA's rows and columns).
    pub kernel_evaluations: u64,
}

impl HEstimate {
    /// Bytes of the blocks (8 per entry).
    pub fn bytes(&self) -> u64 {
        8 * (self.dense_entries + self.low_rank_entries)
    }
}

/// A sparse matrix by rows (CSR): row `r` holds `vals[k]` in column `cols[k]` for
/// `k in row_start[r]..row_start[r + 1]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SparseRows {
    /// Columns of the matrix.
    pub ncols: usize,
    /// Row offsets (length rows + 1).
    pub row_start: Vec<usize>,
    /// Column of each entry.
    pub cols: Vec<u32>,
    /// Value of each entry.
    pub vals: Vec<f64>,
}

impl SparseRows {
    /// Rows.
    pub fn nrows(&self) -> usize {
        self.row_start.len().saturating_sub(1)
    }
    /// The entries `(column, value)` of row `r`.
    pub fn row(&self, r: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (a, b) = (self.row_start[r], self.row_start[r + 1]);
        self.cols[a..b]
            .iter()
            .zip(&self.vals[a..b])
            .map(|(&c, &v)| (c as usize, v))
    }
}

/// The columns of `fold` that the rows `order[start..end]` reach, sorted.
fn folded_columns(fold: &SparseRows, rows: &[usize]) -> Vec<u32> {
    let mut c: Vec<u32> = rows
        .iter()
        .flat_map(|&q| fold.row(q).map(|(j, _)| j as u32))
        .collect();
    c.sort_unstable();
    c.dedup();
    c
}

/// Measured facts of a built H-matrix.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HStats {
    /// Dense blocks.
    pub dense_blocks: usize,
    /// Low-rank blocks.
    pub low_rank_blocks: usize,
    /// Entries of the dense blocks.
    pub dense_entries: u64,
    /// Entries of the low-rank factors.
    pub low_rank_entries: u64,
    /// Largest rank.
    pub max_rank: usize,
    /// Mean rank of the low-rank blocks.
    pub mean_rank: f64,
}

impl HStats {
    /// Bytes of the blocks.
    pub fn bytes(&self) -> u64 {
        8 * (self.dense_entries + self.low_rank_entries)
    }
    /// Stored entries over `nrows * ncols`.
    pub fn compression(&self, nrows: usize, ncols: usize) -> f64 {
        (self.dense_entries + self.low_rank_entries) as f64 / (nrows as f64 * ncols as f64)
    }
}

#[derive(Debug, Clone)]
enum BlockData {
    Dense(Mat<f64>),
    LowRank(LowRank),
}

#[derive(Debug, Clone)]
struct Block {
    rows: (usize, usize),
    /// A range of the column tree order, or (folded) the original column indices.
    cols: (usize, usize),
    col_index: Option<Vec<u32>>,
    data: BlockData,
}

/// A hierarchical matrix `H ~ A`, `A_ij = entry(i, j)` (see the module doc).
#[derive(Debug, Clone)]
pub struct HMatrix {
    nrows: usize,
    ncols: usize,
    row_order: Vec<usize>,
    col_order: Vec<usize>,
    blocks: Vec<Block>,
    folded: bool,
    stats: HStats,
}

/// The row and column trees and the block leaves, the structure an [`HMatrix`] is built on.
#[derive(Debug, Clone)]
pub struct HStructure {
    /// Row cluster tree.
    pub rows: ClusterTree,
    /// Column cluster tree.
    pub cols: ClusterTree,
    /// Leaves of the block tree.
    pub leaves: Vec<BlockLeaf>,
}

impl HStructure {
    /// Cluster both point sets and build the block tree.
    pub fn new(
        rows: &[nalgebra::Vector3<f64>],
        cols: &[nalgebra::Vector3<f64>],
        opts: &HOptions,
    ) -> Result<Self, HMatrixError> {
        opts.check()?;
        let rows = ClusterTree::new(rows, opts.leaf_size);
        let cols = ClusterTree::new(cols, opts.leaf_size);
        let leaves = block_leaves(&rows, &cols, opts.eta);
        Ok(Self { rows, cols, leaves })
    }

    /// The estimate of [`HEstimate`] for this structure.
    pub fn estimate(&self, opts: &HOptions) -> HEstimate {
        self.estimate_with(opts, None)
    }

    /// The estimate for the product `H W` stored folded ([`HMatrix::new_folded`]): the column side of
    /// every block counts the columns of `W` its points reach.
    pub fn estimate_folded(&self, opts: &HOptions, fold: &SparseRows) -> HEstimate {
        self.estimate_with(opts, Some(fold))
    }

    fn estimate_with(&self, opts: &HOptions, fold: Option<&SparseRows>) -> HEstimate {
        let reach: Vec<u64> = match fold {
            Some(w) => self
                .cols
                .clusters()
                .par_iter()
                .map(|c| folded_columns(w, &self.cols.order()[c.start..c.end]).len() as u64)
                .collect(),
            None => self
                .cols
                .clusters()
                .iter()
                .map(|c| c.len() as u64)
                .collect(),
        };
        let mut e = HEstimate {
            dense_entries: 0,
            low_rank_entries: 0,
            kernel_evaluations: 0,
        };
        for b in &self.leaves {
            let (m, n) = (
                self.rows.cluster(b.row).len() as u64,
                self.cols.cluster(b.col).len() as u64,
            );
            let stored = reach[b.col];
            if b.admissible {
                let k = (opts.rank_estimate as u64).min(m.min(n));
                e.low_rank_entries += k * (m + stored);
                e.kernel_evaluations += (k + 1) * (m + n);
            } else {
                e.dense_entries += m * stored;
                e.kernel_evaluations += m * n;
            }
        }
        e
    }
}

impl HMatrix {
    /// Build the H-matrix on `structure` with entries `entry(i, j)` (original indices), refusing
    /// before the first block when the estimate exceeds `max_bytes`, and while building when the
    /// blocks built so far do.
    pub fn new(
        structure: &HStructure,
        entry: &(dyn Fn(usize, usize) -> f64 + Sync),
        opts: &HOptions,
        max_bytes: u64,
    ) -> Result<Self, HMatrixError> {
        Self::build(structure, entry, opts, max_bytes, None, &[]).map(|(h, _)| h)
    }

    /// Build `H W` for the sparse `W` (`H`'s columns are `W`'s rows), each block multiplied by `W`
    /// as soon as it is built, so that `H` itself is never stored: a dense block `D` becomes `D W_s`,
    /// a low-rank block `U V^T` becomes `U (W_s^T V)^T`, with `W_s` the rows of `W` of the block's
    /// column cluster (restricted to the columns they reach). The products `H p` of the `probes`
    /// (vectors over `H`'s columns) are accumulated on the way and returned beside the matrix.
    pub fn new_folded(
        structure: &HStructure,
        entry: &(dyn Fn(usize, usize) -> f64 + Sync),
        opts: &HOptions,
        max_bytes: u64,
        fold: &SparseRows,
        probes: &[Vec<f64>],
    ) -> Result<(Self, Vec<Vec<f64>>), HMatrixError> {
        if fold.nrows() != structure.cols.len() {
            return Err(BemError::Length {
                what: "rows of the folded sparse matrix",
                expected: structure.cols.len(),
                actual: fold.nrows(),
            }
            .into());
        }
        for p in probes {
            if p.len() != structure.cols.len() {
                return Err(BemError::Length {
                    what: "probe vector",
                    expected: structure.cols.len(),
                    actual: p.len(),
                }
                .into());
            }
        }
        Self::build(structure, entry, opts, max_bytes, Some(fold), probes)
    }

    fn build(
        structure: &HStructure,
        entry: &(dyn Fn(usize, usize) -> f64 + Sync),
        opts: &HOptions,
        max_bytes: u64,
        fold: Option<&SparseRows>,
        probes: &[Vec<f64>],
    ) -> Result<(Self, Vec<Vec<f64>>), HMatrixError> {
        opts.check()?;
        let (nrows, ncols) = (
            structure.rows.len(),
            fold.map_or(structure.cols.len(), |w| w.ncols),
        );
        let est = structure.estimate_with(opts, fold);
        if est.bytes() > max_bytes {
            return Err(HMatrixError::TooLarge {
                unknowns: nrows,
                bytes: est.bytes(),
                what: "estimate",
                limit: max_bytes,
            });
        }
        let row_order = structure.rows.order().to_vec();
        let col_order = structure.cols.order().to_vec();
        let counted = AtomicU64::new(0);
        let over = AtomicBool::new(false);
        let built: Vec<Option<(Block, Vec<Vec<f64>>)>> = structure
            .leaves
            .par_iter()
            .map(|b| {
                if over.load(Ordering::Relaxed) {
                    return None;
                }
                let (t, s) = (structure.rows.cluster(b.row), structure.cols.cluster(b.col));
                let (m, n) = (t.len(), s.len());
                let local =
                    |a: usize, c: usize| entry(row_order[t.start + a], col_order[s.start + c]);
                let low = if b.admissible {
                    aca(m, n, &local, opts.tolerance)
                } else {
                    None
                };
                let mut data = match low {
                    Some(lr) => BlockData::LowRank(lr),
                    None => BlockData::Dense(Mat::from_fn(m, n, local)),
                };
                // Probe products on the unfolded block.
                let probe_out: Vec<Vec<f64>> = probes
                    .iter()
                    .map(|p| {
                        let x = Mat::from_fn(n, 1, |c, _| p[col_order[s.start + c]]);
                        let y = match &data {
                            BlockData::Dense(d) => d * &x,
                            BlockData::LowRank(lr) => &lr.u * (lr.v.transpose() * &x),
                        };
                        (0..m).map(|a| y[(a, 0)]).collect()
                    })
                    .collect();
                let mut col_index = None;
                if let Some(w) = fold {
                    let pts = &col_order[s.start..s.end];
                    let reach = folded_columns(w, pts);
                    let mut ws = Mat::<f64>::zeros(n, reach.len());
                    for (c, &q) in pts.iter().enumerate() {
                        for (j, v) in w.row(q) {
                            if let Ok(k) = reach.binary_search(&(j as u32)) {
                                ws[(c, k)] += v;
                            }
                        }
                    }
                    data = match data {
                        BlockData::Dense(d) => BlockData::Dense(&d * &ws),
                        BlockData::LowRank(lr) => BlockData::LowRank(LowRank {
                            v: ws.transpose() * &lr.v,
                            u: lr.u,
                        }),
                    };
                    col_index = Some(reach);
                }
                let len = match &data {
                    BlockData::Dense(d) => d.nrows() * d.ncols(),
                    BlockData::LowRank(lr) => lr.len(),
                } as u64;
                if counted.fetch_add(8 * len, Ordering::Relaxed) + 8 * len > max_bytes {
                    over.store(true, Ordering::Relaxed);
                }
                Some((
                    Block {
                        rows: (t.start, t.end),
                        cols: (s.start, s.end),
                        col_index,
                        data,
                    },
                    probe_out,
                ))
            })
            .collect();
        if over.load(Ordering::Relaxed) {
            return Err(HMatrixError::TooLarge {
                unknowns: nrows,
                bytes: counted.load(Ordering::Relaxed),
                what: "counted while building",
                limit: max_bytes,
            });
        }
        let mut probe_results = vec![vec![0.0; nrows]; probes.len()];
        let mut blocks = Vec::with_capacity(built.len());
        for (block, outs) in built.into_iter().flatten() {
            for (res, out) in probe_results.iter_mut().zip(outs) {
                for (a, v) in out.into_iter().enumerate() {
                    res[row_order[block.rows.0 + a]] += v;
                }
            }
            blocks.push(block);
        }
        let mut stats = HStats::default();
        let mut rank_sum = 0usize;
        for b in &blocks {
            match &b.data {
                BlockData::Dense(d) => {
                    stats.dense_blocks += 1;
                    stats.dense_entries += (d.nrows() * d.ncols()) as u64;
                }
                BlockData::LowRank(lr) => {
                    stats.low_rank_blocks += 1;
                    stats.low_rank_entries += lr.len() as u64;
                    stats.max_rank = stats.max_rank.max(lr.rank());
                    rank_sum += lr.rank();
                }
            }
        }
        stats.mean_rank = rank_sum as f64 / stats.low_rank_blocks.max(1) as f64;
        Ok((
            Self {
                nrows,
                ncols,
                row_order,
                col_order,
                blocks,
                folded: fold.is_some(),
                stats,
            },
            probe_results,
        ))
    }

    /// Measured sizes and ranks.
    pub fn stats(&self) -> HStats {
        self.stats
    }

    /// `H x` with the rows in tree order, for `ncol` columns stored column-major; `xp` is in the
    /// column tree order, or for a folded matrix in the original order.
    fn apply_permuted(&self, xp: &[f64], ncol: usize) -> Vec<f64> {
        let (nr, nc) = (self.nrows, self.ncols);
        self.blocks
            .par_iter()
            .fold(
                || vec![0.0; nr * ncol],
                |mut acc, b| {
                    let (r0, r1) = b.rows;
                    let (c0, c1) = b.cols;
                    let gathered;
                    let x = match &b.col_index {
                        Some(idx) => {
                            gathered =
                                Mat::from_fn(idx.len(), ncol, |k, c| xp[c * nc + idx[k] as usize]);
                            gathered.as_ref()
                        }
                        None => MatRef::from_column_major_slice_with_stride(
                            &xp[c0..],
                            c1 - c0,
                            ncol,
                            nc,
                        ),
                    };
                    let y = MatMut::from_column_major_slice_with_stride_mut(
                        &mut acc[r0..],
                        r1 - r0,
                        ncol,
                        nr,
                    );
                    match &b.data {
                        BlockData::Dense(d) => {
                            faer::linalg::matmul::matmul(y, Accum::Add, d, x, 1.0, Par::Seq)
                        }
                        BlockData::LowRank(lr) => {
                            if lr.rank() > 0 {
                                let t = lr.v.transpose() * x;
                                faer::linalg::matmul::matmul(
                                    y,
                                    Accum::Add,
                                    &lr.u,
                                    &t,
                                    1.0,
                                    Par::Seq,
                                )
                            }
                        }
                    }
                    acc
                },
            )
            .reduce(
                || vec![0.0; nr * ncol],
                |mut a, b| {
                    for (x, y) in a.iter_mut().zip(&b) {
                        *x += y;
                    }
                    a
                },
            )
    }
}

impl LinearOperator for HMatrix {
    fn nrows(&self) -> usize {
        self.nrows
    }
    fn ncols(&self) -> usize {
        self.ncols
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let yp = if self.folded {
            self.apply_permuted(x, 1)
        } else {
            let xp: Vec<f64> = self.col_order.iter().map(|&j| x[j]).collect();
            self.apply_permuted(&xp, 1)
        };
        for (k, &i) in self.row_order.iter().enumerate() {
            y[i] = yp[k];
        }
    }
    fn apply_block(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let ncol = x.ncols();
        let mut xp = vec![0.0; self.ncols * ncol];
        for c in 0..ncol {
            if self.folded {
                for k in 0..self.ncols {
                    xp[c * self.ncols + k] = x[(k, c)];
                }
            } else {
                for (k, &j) in self.col_order.iter().enumerate() {
                    xp[c * self.ncols + k] = x[(j, c)];
                }
            }
        }
        let yp = self.apply_permuted(&xp, ncol);
        for c in 0..ncol {
            for (k, &i) in self.row_order.iter().enumerate() {
                y[(i, c)] = yp[c * self.nrows + k];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn cloud(n: usize, seed: u64) -> Vec<Vector3<f64>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let v: Vector3<f64> = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                v / v.norm().max(1e-3)
            })
            .collect()
    }

    #[test]
    fn the_product_matches_the_dense_kernel_matrix_for_one_and_several_vectors() {
        let (x, y) = (cloud(900, 1), cloud(1300, 2));
        let f = |i: usize, j: usize| 1.0 / (1e-3 + (x[i] - y[j]).norm());
        let opts = HOptions {
            tolerance: 1e-10,
            leaf_size: 24,
            ..HOptions::default()
        };
        let s = HStructure::new(&x, &y, &opts).unwrap();
        let h = HMatrix::new(&s, &f, &opts, u64::MAX).unwrap();
        // At this size and tolerance most admissible blocks are cheaper dense (ACA gives up when the
        // factors would be larger), so the product's accuracy, not the compression, is tested here.
        assert!(h.stats().compression(900, 1300) <= 1.0, "{:?}", h.stats());
        let dense = Mat::from_fn(900, 1300, f);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let xs = Mat::from_fn(1300, 3, |_, _| rng.random_range(-1.0..1.0));
        let mut yh = Mat::zeros(900, 3);
        h.apply_block(xs.as_ref(), yh.as_mut());
        let yd = &dense * &xs;
        for c in 0..3 {
            let xc: Vec<f64> = (0..1300).map(|i| xs[(i, c)]).collect();
            let y1 = crate::solver::apply_checked(&h, &xc).unwrap();
            let (mut e, mut e1, mut nrm) = (0.0, 0.0, 0.0);
            for i in 0..900 {
                e += (yh[(i, c)] - yd[(i, c)]).powi(2);
                e1 += (y1[i] - yd[(i, c)]).powi(2);
                nrm += yd[(i, c)].powi(2);
            }
            assert!(
                e.sqrt() < 1e-9 * nrm.sqrt() && e1.sqrt() < 1e-9 * nrm.sqrt(),
                "{e} {e1} {nrm}"
            );
        }
    }

    #[test]
    fn bad_options_and_budgets_are_refused() {
        let x = cloud(200, 3);
        let f = |i: usize, j: usize| 1.0 / (1.0 + (x[i] - x[j]).norm());
        for bad in [
            HOptions {
                eta: -1.0,
                ..HOptions::default()
            },
            HOptions {
                leaf_size: 0,
                ..HOptions::default()
            },
            HOptions {
                tolerance: 0.0,
                ..HOptions::default()
            },
            HOptions {
                tolerance: f64::NAN,
                ..HOptions::default()
            },
        ] {
            assert!(matches!(
                HStructure::new(&x, &x, &bad),
                Err(HMatrixError::InvalidOption { .. })
            ));
        }
        let opts = HOptions::default();
        let s = HStructure::new(&x, &x, &opts).unwrap();
        let est = s.estimate(&opts).bytes();
        assert!(est >= 8 * 200 * 24);
        match HMatrix::new(&s, &f, &opts, est - 1) {
            Err(HMatrixError::TooLarge { bytes, limit, .. }) => assert!(bytes > limit),
            other => panic!("expected TooLarge, got {other:?}"),
        }
    }
}
