//! Geometry and topology queries on a [`TriMesh`]: area, enclosed volume, centroids, normals, adjacency,
//! edges, Euler characteristic.
//!
//! Conventions: the normal of triangle `[a, b, c]` is `(b - a) x (c - a)` normalized; for a valid mesh it
//! points out of the body. The enclosed volume is the signed `sum (a . (b x c)) / 6`, positive for outward
//! normals. Lengths in particle radii.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`geometry_queries_are_consistent`;
//! `generated_meshes_are_closed_genus_zero_and_outward`: outward normals, positive volume).

use crate::TriMesh;
use nalgebra::{Point3, Vector3};

impl TriMesh {
    /// The area vector `(b - a) x (c - a) / 2` of each triangle (length = area, direction = normal).
    pub fn area_vectors(&self) -> Vec<Vector3<f64>> {
        (0..self.num_triangles())
            .map(|t| match self.triangle_points(t) {
                Some([a, b, c]) => (b - a).cross(&(c - a)) * 0.5,
                None => Vector3::from_element(f64::NAN),
            })
            .collect()
    }

    /// Area of each triangle.
    pub fn triangle_areas(&self) -> Vec<f64> {
        self.area_vectors().iter().map(|v| v.norm()).collect()
    }

    /// Unit normal of each triangle (NaN for a zero-area triangle).
    pub fn normals(&self) -> Vec<Vector3<f64>> {
        self.area_vectors().iter().map(|v| v / v.norm()).collect()
    }

    /// Total area.
    pub fn area(&self) -> f64 {
        self.triangle_areas().iter().sum()
    }

    /// Signed enclosed volume (positive when the normals point outward on a closed surface).
    pub fn volume(&self) -> f64 {
        self.signed_volumes().iter().sum()
    }

    /// Per-triangle signed volume of the tetrahedron (origin, a, b, c).
    pub(crate) fn signed_volumes(&self) -> Vec<f64> {
        (0..self.num_triangles())
            .map(|t| match self.triangle_points(t) {
                Some([a, b, c]) => a.coords.dot(&b.coords.cross(&c.coords)) / 6.0,
                None => f64::NAN,
            })
            .collect()
    }

    /// Centroid of the enclosed solid (sum of tetrahedron centroids weighted by signed volume).
    pub fn centroid(&self) -> Point3<f64> {
        let mut v = 0.0;
        let mut m = Vector3::zeros();
        for t in 0..self.num_triangles() {
            if let Some([a, b, c]) = self.triangle_points(t) {
                let vol = a.coords.dot(&b.coords.cross(&c.coords)) / 6.0;
                v += vol;
                m += (a.coords + b.coords + c.coords) * (vol / 4.0);
            }
        }
        Point3::from(m / v)
    }

    /// Area-weighted centroid of the surface.
    pub fn surface_centroid(&self) -> Point3<f64> {
        let mut s = 0.0;
        let mut m = Vector3::zeros();
        for t in 0..self.num_triangles() {
            if let Some([a, b, c]) = self.triangle_points(t) {
                let area = (b - a).cross(&(c - a)).norm() * 0.5;
                s += area;
                m += (a.coords + b.coords + c.coords) * (area / 3.0);
            }
        }
        Point3::from(m / s)
    }

    /// For each vertex, the triangles that use it (ascending).
    pub fn vertex_triangles(&self) -> Vec<Vec<usize>> {
        let mut adj = vec![Vec::new(); self.num_vertices()];
        for (t, tri) in self.triangles().iter().enumerate() {
            for &v in tri {
                if let Some(list) = adj.get_mut(v) {
                    if list.last() != Some(&t) {
                        list.push(t);
                    }
                }
            }
        }
        adj
    }

    /// The distinct edges `[i, j]` with `i < j`, sorted.
    pub fn edges(&self) -> Vec<[usize; 2]> {
        let mut e: Vec<[usize; 2]> = self
            .triangles()
            .iter()
            .flat_map(|t| {
                [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]
                    .into_iter()
                    .filter(|(i, j)| i != j)
                    .map(|(i, j)| [i.min(j), i.max(j)])
            })
            .collect();
        e.sort_unstable();
        e.dedup();
        e
    }

    /// Euler characteristic `V - E + F` (2 for a closed surface of genus 0). Counts only vertices used by
    /// some triangle.
    pub fn euler_characteristic(&self) -> i64 {
        let used = self
            .vertex_triangles()
            .iter()
            .filter(|l| !l.is_empty())
            .count();
        used as i64 - self.edges().len() as i64 + self.num_triangles() as i64
    }

    /// Diagonal of the axis-aligned bounding box of the finite vertices (0 for an empty mesh).
    pub fn bounding_box_diagonal(&self) -> f64 {
        bbox_diagonal(self.vertices())
    }
}

/// Diagonal of the bounding box of the finite points.
pub(crate) fn bbox_diagonal(points: &[Point3<f64>]) -> f64 {
    let mut lo = Vector3::from_element(f64::INFINITY);
    let mut hi = Vector3::from_element(f64::NEG_INFINITY);
    let mut any = false;
    for p in points
        .iter()
        .filter(|p| p.coords.iter().all(|c| c.is_finite()))
    {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
        any = true;
    }
    if any {
        (hi - lo).norm()
    } else {
        0.0
    }
}
