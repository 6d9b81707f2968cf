//! The block tree of a row and a column cluster tree under strong admissibility.
//!
//! A pair of clusters `(tau, sigma)` is admissible when
//!
//!   `min(diam tau, diam sigma) <= eta * dist(tau, sigma)`
//!
//! (diameters and distance of the bounding boxes). Starting from the pair of roots, an admissible
//! pair becomes a low-rank leaf; an inadmissible pair of two leaves a dense leaf; otherwise every
//! cluster of the pair that has children is split and the child pairs are visited. For an
//! asymptotically smooth kernel (`|d^k K(x, y)| <= C k! |x - y|^(-1-k)`) the admissible blocks have
//! numerical rank `O(|log eps|^3)` at accuracy `eps` (Hackbusch, *Hierarchical Matrices*, 2015,
//! ch. 4), and each cluster meets a bounded number of blocks, so the leaves hold
//! `O(n log n |log eps|^3)` numbers.
//!
//! Tested by: this module's tests (`the_leaves_tile_the_matrix_exactly_once`,
//! `low_rank_leaves_are_admissible_and_dense_leaves_are_pairs_of_leaves`).

use super::cluster::ClusterTree;

/// One leaf of the block tree: a row cluster, a column cluster, and whether it is admissible.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BlockLeaf {
    /// Row cluster index.
    pub row: usize,
    /// Column cluster index.
    pub col: usize,
    /// Admissible (stored low rank) or not (stored dense).
    pub admissible: bool,
}

/// The leaves of the block tree of `rows x cols` with admissibility parameter `eta`.
pub fn block_leaves(rows: &ClusterTree, cols: &ClusterTree, eta: f64) -> Vec<BlockLeaf> {
    let mut out = Vec::new();
    if rows.is_empty() || cols.is_empty() {
        return out;
    }
    let mut stack = vec![(0usize, 0usize)];
    while let Some((r, c)) = stack.pop() {
        let (tau, sigma) = (rows.cluster(r), cols.cluster(c));
        if tau.diameter().min(sigma.diameter()) <= eta * tau.distance(sigma) {
            out.push(BlockLeaf {
                row: r,
                col: c,
                admissible: true,
            });
            continue;
        }
        match (tau.children, sigma.children) {
            (None, None) => out.push(BlockLeaf {
                row: r,
                col: c,
                admissible: false,
            }),
            (Some(rk), None) => stack.extend(rk.iter().map(|&k| (k, c))),
            (None, Some(ck)) => stack.extend(ck.iter().map(|&k| (r, k))),
            (Some(rk), Some(ck)) => {
                for &a in &rk {
                    for &b in &ck {
                        stack.push((a, b));
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn sphere_points(n: usize) -> Vec<Vector3<f64>> {
        // A Fibonacci lattice on the unit sphere.
        let g = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|k| {
                let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                Vector3::new(r * (g * k as f64).cos(), r * (g * k as f64).sin(), z)
            })
            .collect()
    }

    #[test]
    fn the_leaves_tile_the_matrix_exactly_once() {
        let (p, q) = (sphere_points(700), sphere_points(1500));
        let (r, c) = (ClusterTree::new(&p, 20), ClusterTree::new(&q, 30));
        let leaves = block_leaves(&r, &c, 1.0);
        let mut hits = vec![0u8; 700 * 1500];
        for b in &leaves {
            let (t, s) = (r.cluster(b.row), c.cluster(b.col));
            for i in t.start..t.end {
                for j in s.start..s.end {
                    hits[i * 1500 + j] += 1;
                }
            }
        }
        assert!(hits.iter().all(|&h| h == 1));
        // The dense leaves hold a minority of the matrix (at these small sizes most of it is in
        // leaves close to the diagonal).
        let dense: usize = leaves
            .iter()
            .filter(|b| !b.admissible)
            .map(|b| r.cluster(b.row).len() * c.cluster(b.col).len())
            .sum();
        assert!(dense * 2 < 700 * 1500, "dense part {dense}");
    }

    #[test]
    fn low_rank_leaves_are_admissible_and_dense_leaves_are_pairs_of_leaves() {
        let p = sphere_points(900);
        let t = ClusterTree::new(&p, 16);
        for eta in [0.5, 1.0, 1.5] {
            for b in block_leaves(&t, &t, eta) {
                let (x, y) = (t.cluster(b.row), t.cluster(b.col));
                if b.admissible {
                    assert!(x.diameter().min(y.diameter()) <= eta * x.distance(y));
                } else {
                    assert!(x.children.is_none() && y.children.is_none());
                }
            }
        }
    }
}
