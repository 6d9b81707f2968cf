//! Local mesh improvement after red-green refinement: angle-improving edge flips and constrained
//! smoothing, both restricted to the refined region and both monotone in the minimum angle.
//!
//! - **Flips.** An interior edge `a-b` shared by `(a, b, c)` and `(b, a, d)` is replaced by `c-d` when the
//!   smaller minimum angle of the two triangles grows by more than [`FLIP_GAIN_DEG`]: the local form of
//!   the max-min-angle (Delaunay) criterion, measured on the 3-D triangles. A flip is refused when both
//!   triangles are outside the refined region, when the triangles have different cap tags, when `a-b` is a
//!   rim edge (both ends on the rim), when `c-d` already exists or would join two rim vertices, when a new
//!   triangle faces away from the shape normal, or when the new pair folds (unit normals' dot `< 0.5`).
//!   Every accepted flip increases the sorted vector of triangle minimum angles lexicographically, so
//!   the sweeps terminate.
//! - **Smoothing.** A vertex of the refined region moves toward the area-weighted centroid of its
//!   one-ring (steps 1, 1/2, 1/4 of the way), is put back on the shape ([`Shape::project`]; a rim vertex on
//!   the rim circle, `z = -chi` set exactly), and the move is kept only if every triangle of its star
//!   still faces along the shape normal, a vertex off the rim stays strictly on its side of the rim, and
//!   the minimum angle of its star grows. Vertices of triangles that refinement left untouched, apart
//!   from the one layer along the region's border, never move.
//!
//! Both steps only ever raise the local minimum angle, so the global minimum angle never decreases. The
//! sweeps visit edges and vertices in index order: the result is deterministic. The idea (red-green
//! refinement followed by flips and smoothing that improve the worst angle) is the classical one of
//! Bank, Sherman and Weiser (1983) and of Freitag and Ollivier-Gooch's optimisation-based smoothing
//! (1997); the code is our own.
//!
//! Tested by: `crates/mesh/tests/lib.rs`
//! (`min_angle_above_20_degrees_on_janus_spheres_with_and_without_grading`: the minimum angle never drops;
//! `refinement_is_deterministic_local_and_rejects_bad_options`).

use crate::quality::triangle_angles_deg;
use crate::shape::RIM_TOLERANCE;
use crate::{Cap, Shape};
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;

/// A flip must raise the pair's minimum angle by at least this many degrees.
pub(crate) const FLIP_GAIN_DEG: f64 = 1e-6;
/// A smoothing move must raise the star's minimum angle by at least this many degrees.
const SMOOTH_GAIN_DEG: f64 = 1e-9;
/// A vertex off the rim keeps at least this distance (in `z`) from the rim plane.
const RIM_CLEARANCE: f64 = 1e3 * RIM_TOLERANCE;
/// Flip-and-smooth passes.
const PASSES: usize = 6;
/// Flip sweeps per pass (each sweep visits every edge once).
const FLIP_SWEEPS: usize = 8;

/// Improve the triangles flagged `active` (and their neighbours) in place; see the module doc.
pub(crate) fn improve(
    v: &mut [Point3<f64>],
    t: &mut [[usize; 3]],
    caps: Option<&[Cap]>,
    active: &[bool],
    shape: &Shape,
) {
    let mut m = Work::new(v, t, caps, active, shape);
    for _ in 0..PASSES {
        let flips = m.flip_sweeps();
        let moves = m.smooth_sweep();
        if flips == 0 && moves == 0 {
            break;
        }
    }
    m.flip_sweeps();
}

struct Work<'a> {
    v: &'a mut [Point3<f64>],
    t: &'a mut [[usize; 3]],
    caps: Option<&'a [Cap]>,
    active: &'a [bool],
    shape: &'a Shape,
    /// Triangles around each vertex (kept current through flips).
    vt: Vec<Vec<usize>>,
    /// The triangles of each edge `(min, max)`, the second `None` on a boundary edge (kept current
    /// through flips).
    et: HashMap<(usize, usize), (usize, Option<usize>)>,
    /// Vertices that may move: those of at least one active triangle.
    movable: Vec<bool>,
}

fn key(i: usize, j: usize) -> (usize, usize) {
    (i.min(j), i.max(j))
}

fn min_angle(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> f64 {
    let [x, y, z] = triangle_angles_deg(a, b, c);
    x.min(y).min(z)
}

fn normal(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> Vector3<f64> {
    (b - a).cross(&(c - a))
}

impl<'a> Work<'a> {
    fn new(
        v: &'a mut [Point3<f64>],
        t: &'a mut [[usize; 3]],
        caps: Option<&'a [Cap]>,
        active: &'a [bool],
        shape: &'a Shape,
    ) -> Self {
        let mut vt = vec![Vec::new(); v.len()];
        let mut et: HashMap<(usize, usize), (usize, Option<usize>)> = HashMap::new();
        let mut movable = vec![false; v.len()];
        for (k, tri) in t.iter().enumerate() {
            for e in 0..3 {
                vt[tri[e]].push(k);
                if active.get(k).copied().unwrap_or(false) {
                    movable[tri[e]] = true;
                }
                et.entry(key(tri[e], tri[(e + 1) % 3]))
                    .and_modify(|s| s.1 = Some(k))
                    .or_insert((k, None));
            }
        }
        Work {
            v,
            t,
            caps,
            active,
            shape,
            vt,
            et,
            movable,
        }
    }

    fn on_rim(&self, i: usize) -> bool {
        self.shape.on_rim(&self.v[i])
    }

    fn cap(&self, k: usize) -> Option<Cap> {
        self.caps.and_then(|c| c.get(k).copied())
    }

    fn is_active(&self, k: usize) -> bool {
        self.active.get(k).copied().unwrap_or(false)
    }

    /// Repeated flip sweeps until none applies (at most [`FLIP_SWEEPS`]); the number of flips.
    fn flip_sweeps(&mut self) -> usize {
        let mut total = 0;
        for _ in 0..FLIP_SWEEPS {
            let mut edges: Vec<(usize, usize)> = self
                .et
                .iter()
                .filter(|(_, s)| self.is_active(s.0) || s.1.is_some_and(|k| self.is_active(k)))
                .map(|(e, _)| *e)
                .collect();
            edges.sort_unstable();
            let mut n = 0;
            for e in edges {
                if self.try_flip(e) {
                    n += 1;
                }
            }
            total += n;
            if n == 0 {
                break;
            }
        }
        total
    }

    fn try_flip(&mut self, e: (usize, usize)) -> bool {
        let Some(&(k1, Some(k2))) = self.et.get(&e) else {
            return false;
        };
        if !(self.is_active(k1) || self.is_active(k2)) {
            return false;
        }
        if self.cap(k1) != self.cap(k2) || (self.on_rim(e.0) && self.on_rim(e.1)) {
            return false;
        }
        // Orient: t1 = (a, b, c) runs a -> b, t2 = (b, a, d) runs b -> a.
        let t1 = self.t[k1];
        let Some(p) = (0..3).find(|&i| key(t1[i], t1[(i + 1) % 3]) == e) else {
            return false;
        };
        let (a, b, c) = (t1[p], t1[(p + 1) % 3], t1[(p + 2) % 3]);
        let t2 = self.t[k2];
        let Some(q) = (0..3).find(|&i| t2[i] == b && t2[(i + 1) % 3] == a) else {
            return false;
        };
        let d = t2[(q + 2) % 3];
        if c == d || self.et.contains_key(&key(c, d)) || (self.on_rim(c) && self.on_rim(d)) {
            return false;
        }
        let [pa, pb, pc, pd] = [self.v[a], self.v[b], self.v[c], self.v[d]];
        let old = min_angle(&pa, &pb, &pc).min(min_angle(&pb, &pa, &pd));
        let new = min_angle(&pa, &pd, &pc).min(min_angle(&pd, &pb, &pc));
        if new <= old + FLIP_GAIN_DEG {
            return false;
        }
        let mid = Point3::from((pa.coords + pb.coords + pc.coords + pd.coords) * 0.25);
        let nrm = self.shape.normal(&self.shape.project(&mid));
        let n1 = normal(&pa, &pd, &pc);
        let n2 = normal(&pd, &pb, &pc);
        if n1.dot(&nrm) <= 0.0 || n2.dot(&nrm) <= 0.0 || n1.dot(&n2) < 0.5 * n1.norm() * n2.norm() {
            return false;
        }
        // Apply: t1 -> (a, d, c), t2 -> (d, b, c).
        self.t[k1] = [a, d, c];
        self.t[k2] = [d, b, c];
        self.et.remove(&e);
        self.et.insert(key(c, d), (k1, Some(k2)));
        for (edge, from, to) in [(key(a, d), k2, k1), (key(b, c), k1, k2)] {
            if let Some(s) = self.et.get_mut(&edge) {
                if s.0 == from {
                    s.0 = to;
                }
                if s.1 == Some(from) {
                    s.1 = Some(to);
                }
            }
        }
        self.vt[a].retain(|&x| x != k2);
        self.vt[b].retain(|&x| x != k1);
        self.vt[c].push(k2);
        self.vt[d].push(k1);
        true
    }

    /// Minimum angle of the star of `i` with `i` placed at `p`, or `None` if a triangle of the star would
    /// face away from the shape normal at `p`.
    fn star_quality(&self, i: usize, p: &Point3<f64>) -> Option<f64> {
        let nrm = self.shape.normal(p);
        let mut q = f64::INFINITY;
        for &k in &self.vt[i] {
            let [x, y, z] = self.t[k].map(|j| if j == i { *p } else { self.v[j] });
            if normal(&x, &y, &z).dot(&nrm) <= 0.0 {
                return None;
            }
            q = q.min(min_angle(&x, &y, &z));
        }
        Some(q)
    }

    /// Put a candidate position for vertex `i` back on the shape (rim vertices on the rim circle).
    fn constrain(&self, i: usize, p: &Point3<f64>) -> Option<Point3<f64>> {
        match *self.shape {
            Shape::JanusSphere { chi } => {
                let old = self.v[i];
                if self.shape.on_rim(&old) {
                    let r = p.x.hypot(p.y);
                    if r.is_nan() || r <= 0.0 {
                        return None;
                    }
                    let rho = (1.0 - chi * chi).sqrt();
                    return Some(Point3::new(rho * p.x / r, rho * p.y / r, -chi));
                }
                let q = self.shape.project(p);
                let side = (old.z + chi).signum();
                ((q.z + chi) * side > RIM_CLEARANCE).then_some(q)
            }
            _ => Some(self.shape.project(p)),
        }
    }

    /// One Gauss-Seidel sweep over the movable vertices; the number of moves kept.
    fn smooth_sweep(&mut self) -> usize {
        let mut moves = 0;
        for i in 0..self.v.len() {
            if !self.movable[i] || self.vt[i].is_empty() {
                continue;
            }
            let x = self.v[i];
            let Some(old) = self.star_quality(i, &x) else {
                continue;
            };
            let (mut num, mut den) = (Vector3::zeros(), 0.0);
            for &k in &self.vt[i] {
                let [a, b, c] = self.t[k].map(|j| self.v[j]);
                let area = normal(&a, &b, &c).norm();
                num += (a.coords + b.coords + c.coords) * (area / 3.0);
                den += area;
            }
            if den.is_nan() || den <= 0.0 {
                continue;
            }
            let target = num / den;
            for step in [1.0, 0.5, 0.25] {
                let cand = Point3::from(x.coords + (target - x.coords) * step);
                let Some(p) = self.constrain(i, &cand) else {
                    continue;
                };
                if let Some(q) = self.star_quality(i, &p) {
                    if q > old + SMOOTH_GAIN_DEG {
                        self.v[i] = p;
                        moves += 1;
                        break;
                    }
                }
            }
        }
        moves
    }
}
