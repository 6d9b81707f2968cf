//! The cluster tree of a point set: recursive bisection of axis-aligned bounding boxes.
//!
//! The root holds every point; a cluster with more than `leaf_size` points is split at the median
//! of its box's longest side into two children of sizes `floor(n/2)` and `ceil(n/2)`. The points are
//! permuted so that every cluster is a contiguous range `start..end` of [`ClusterTree::order`], whose
//! entry `k` is the original index of the `k`-th point in tree order. Depth `ceil(log2(n / leaf))`,
//! built in `O(n log n)`.
//!
//! Tested by: this module's tests (`every_cluster_is_a_range_inside_its_box_and_the_order_is_a_permutation`,
//! `the_ball_query_finds_exactly_the_points_within_the_radius`).

use nalgebra::Vector3;

/// One cluster: a contiguous range of the tree order and its bounding box.
#[derive(Debug, Clone, PartialEq)]
pub struct Cluster {
    /// First position in the tree order.
    pub start: usize,
    /// One past the last position.
    pub end: usize,
    /// Lower corner of the bounding box.
    pub lo: Vector3<f64>,
    /// Upper corner of the bounding box.
    pub hi: Vector3<f64>,
    /// The two children (cluster indices), or none for a leaf.
    pub children: Option<[usize; 2]>,
}

impl Cluster {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.end - self.start
    }
    /// Whether the cluster has no points (never, in a built tree).
    pub fn is_empty(&self) -> bool {
        self.end == self.start
    }
    /// The box's diagonal length.
    pub fn diameter(&self) -> f64 {
        (self.hi - self.lo).norm()
    }
    /// The Euclidean distance between two boxes (0 when they overlap).
    pub fn distance(&self, other: &Cluster) -> f64 {
        let mut d2 = 0.0;
        for k in 0..3 {
            let gap = (other.lo[k] - self.hi[k])
                .max(self.lo[k] - other.hi[k])
                .max(0.0);
            d2 += gap * gap;
        }
        d2.sqrt()
    }
    /// The distance from a point to the box (0 inside).
    pub fn distance_to_point(&self, x: &Vector3<f64>) -> f64 {
        let mut d2 = 0.0;
        for k in 0..3 {
            let gap = (self.lo[k] - x[k]).max(x[k] - self.hi[k]).max(0.0);
            d2 += gap * gap;
        }
        d2.sqrt()
    }
}

/// The cluster tree (see the module doc). Cluster 0 is the root.
#[derive(Debug, Clone, PartialEq)]
pub struct ClusterTree {
    clusters: Vec<Cluster>,
    order: Vec<usize>,
    points: Vec<Vector3<f64>>,
}

fn bounding_box(points: &[Vector3<f64>], idx: &[usize]) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for &i in idx {
        lo = lo.inf(&points[i]);
        hi = hi.sup(&points[i]);
    }
    (lo, hi)
}

impl ClusterTree {
    /// Build the tree of `points` with at most `leaf_size` (at least 1) points per leaf.
    pub fn new(points: &[Vector3<f64>], leaf_size: usize) -> Self {
        let leaf_size = leaf_size.max(1);
        let mut order: Vec<usize> = (0..points.len()).collect();
        let mut clusters = Vec::new();
        let (lo, hi) = bounding_box(points, &order);
        clusters.push(Cluster {
            start: 0,
            end: points.len(),
            lo,
            hi,
            children: None,
        });
        let mut stack = vec![0usize];
        while let Some(c) = stack.pop() {
            let (start, end, lo, hi) = {
                let cl = &clusters[c];
                (cl.start, cl.end, cl.lo, cl.hi)
            };
            if end - start <= leaf_size {
                continue;
            }
            let ext = hi - lo;
            let axis = ext.imax();
            let mid = (end - start) / 2;
            order[start..end]
                .select_nth_unstable_by(mid, |&a, &b| points[a][axis].total_cmp(&points[b][axis]));
            let mut kids = [0usize; 2];
            for (k, (s, e)) in [(start, start + mid), (start + mid, end)]
                .into_iter()
                .enumerate()
            {
                let (lo, hi) = bounding_box(points, &order[s..e]);
                kids[k] = clusters.len();
                clusters.push(Cluster {
                    start: s,
                    end: e,
                    lo,
                    hi,
                    children: None,
                });
                stack.push(kids[k]);
            }
            clusters[c].children = Some(kids);
        }
        Self {
            clusters,
            order,
            points: points.to_vec(),
        }
    }

    /// All clusters; index 0 is the root.
    pub fn clusters(&self) -> &[Cluster] {
        &self.clusters
    }
    /// Cluster `c`.
    pub fn cluster(&self, c: usize) -> &Cluster {
        &self.clusters[c]
    }
    /// `order()[k]`: the original index of the point at tree position `k`.
    pub fn order(&self) -> &[usize] {
        &self.order
    }
    /// Number of points.
    pub fn len(&self) -> usize {
        self.order.len()
    }
    /// Whether the tree has no points.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }
    /// The leaves, in tree order.
    pub fn leaves(&self) -> Vec<usize> {
        let mut out: Vec<usize> = (0..self.clusters.len())
            .filter(|&c| self.clusters[c].children.is_none())
            .collect();
        out.sort_by_key(|&c| self.clusters[c].start);
        out
    }

    /// Call `found(i)` for the original index `i` of every point within `radius` of `x`.
    pub fn within(&self, x: &Vector3<f64>, radius: f64, mut found: impl FnMut(usize)) {
        if self.is_empty() {
            return;
        }
        let mut stack = vec![0usize];
        while let Some(c) = stack.pop() {
            let cl = &self.clusters[c];
            if cl.distance_to_point(x) > radius {
                continue;
            }
            match cl.children {
                Some(kids) => stack.extend(kids),
                None => {
                    for &i in &self.order[cl.start..cl.end] {
                        if (self.points[i] - x).norm() <= radius {
                            found(i);
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_points(n: usize, seed: u64) -> Vec<Vector3<f64>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-0.3..0.3),
                )
            })
            .collect()
    }

    #[test]
    fn every_cluster_is_a_range_inside_its_box_and_the_order_is_a_permutation() {
        let pts = random_points(1000, 7);
        let t = ClusterTree::new(&pts, 16);
        let mut seen = t.order().to_vec();
        seen.sort_unstable();
        assert_eq!(seen, (0..1000).collect::<Vec<_>>());
        for c in t.clusters() {
            for &i in &t.order()[c.start..c.end] {
                assert!(c.distance_to_point(&pts[i]) == 0.0);
            }
            match c.children {
                Some([a, b]) => {
                    let (a, b) = (t.cluster(a), t.cluster(b));
                    assert_eq!((a.start, a.end, b.end), (c.start, b.start, c.end));
                    assert!(a.len().abs_diff(b.len()) <= 1);
                }
                None => assert!(c.len() <= 16 && !c.is_empty()),
            }
        }
        let leaves = t.leaves();
        assert_eq!(
            leaves.iter().map(|&c| t.cluster(c).len()).sum::<usize>(),
            1000
        );
    }

    #[test]
    fn the_ball_query_finds_exactly_the_points_within_the_radius() {
        let pts = random_points(800, 11);
        let t = ClusterTree::new(&pts, 8);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..20 {
            let x = Vector3::new(
                rng.random_range(-1.2..1.2),
                rng.random_range(-1.2..1.2),
                0.0,
            );
            let r = rng.random_range(0.05..0.6);
            let mut got = Vec::new();
            t.within(&x, r, |i| got.push(i));
            got.sort_unstable();
            let want: Vec<usize> = (0..pts.len())
                .filter(|&i| (pts[i] - x).norm() <= r)
                .collect();
            assert_eq!(got, want);
        }
    }
}
