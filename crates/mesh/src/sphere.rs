//! Unit spheres by recursive subdivision of a Platonic solid.
//!
//! Each level splits every triangle into four at its edge midpoints, and the new vertices are projected
//! radially onto the unit sphere (projection at every level, so the mesh at level `L + 1` refines the
//! mesh at level `L`). Icosahedron: `20 * 4^L` triangles, `10 * 4^L + 2` vertices. Octahedron:
//! `8 * 4^L` triangles, `4 * 4^L + 2` vertices; its equator `z = 0` is a ring of edges at every level.
//! Triangles are counter-clockwise seen from outside (outward normals). Radius 1, centre at the origin.
//! Deterministic: the same options give the same mesh bit for bit.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`subdivision_counts_and_quality`: the triangle and vertex counts;
//! `flat_and_quadratic_subdivided_spheres_converge_at_orders_2_and_4`).

use crate::{MeshError, TriMesh};
use nalgebra::Point3;
use std::collections::HashMap;

/// The deepest subdivision level accepted (icosahedron level 8 has 1,310,720 triangles).
pub const MAX_SPHERE_LEVEL: u32 = 8;

/// The solid that is subdivided.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SphereKind {
    /// Regular icosahedron (most uniform triangles).
    #[default]
    Icosahedron,
    /// Regular octahedron (its equator is a ring of edges).
    Octahedron,
}

/// Options for [`sphere`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SphereOptions {
    /// The base solid.
    pub kind: SphereKind,
    /// Subdivision level, `0..=MAX_SPHERE_LEVEL`.
    pub level: u32,
}

/// A unit sphere by recursive subdivision (see the module doc).
pub fn sphere(opts: &SphereOptions) -> Result<TriMesh, MeshError> {
    if opts.level > MAX_SPHERE_LEVEL {
        return Err(MeshError::InvalidOption {
            name: "level",
            value: f64::from(opts.level),
            reason: "subdivision level must be in 0..=8",
        });
    }
    let (mut v, mut t) = match opts.kind {
        SphereKind::Icosahedron => icosahedron(),
        SphereKind::Octahedron => octahedron(),
    };
    // Make every base face counter-clockwise seen from outside (subdivision keeps the orientation).
    for tri in &mut t {
        let [a, b, c] = tri.map(|i| v[i].coords);
        if (b - a).cross(&(c - a)).dot(&(a + b + c)) < 0.0 {
            tri.swap(1, 2);
        }
    }
    for _ in 0..opts.level {
        let (nv, nt) = subdivide(v, &t);
        v = nv;
        t = nt;
    }
    TriMesh::new(v, t)
}

fn icosahedron() -> (Vec<Point3<f64>>, Vec<[usize; 3]>) {
    let p = (1.0 + 5f64.sqrt()) / 2.0;
    let raw = [
        [-1.0, p, 0.0],
        [1.0, p, 0.0],
        [-1.0, -p, 0.0],
        [1.0, -p, 0.0],
        [0.0, -1.0, p],
        [0.0, 1.0, p],
        [0.0, -1.0, -p],
        [0.0, 1.0, -p],
        [p, 0.0, -1.0],
        [p, 0.0, 1.0],
        [-p, 0.0, -1.0],
        [-p, 0.0, 1.0],
    ];
    let v = raw
        .iter()
        .map(|c| Point3::from(nalgebra::Vector3::new(c[0], c[1], c[2]).normalize()))
        .collect();
    let t = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    (v, t)
}

fn octahedron() -> (Vec<Point3<f64>>, Vec<[usize; 3]>) {
    let v = vec![
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
        Point3::new(-1.0, 0.0, 0.0),
        Point3::new(0.0, -1.0, 0.0),
        Point3::new(0.0, 0.0, 1.0),
        Point3::new(0.0, 0.0, -1.0),
    ];
    let t = vec![
        [0, 1, 4],
        [1, 2, 4],
        [2, 3, 4],
        [3, 0, 4],
        [1, 0, 5],
        [2, 1, 5],
        [3, 2, 5],
        [0, 3, 5],
    ];
    (v, t)
}

/// One level of 1-to-4 subdivision with projection of the new vertices.
fn subdivide(mut v: Vec<Point3<f64>>, t: &[[usize; 3]]) -> (Vec<Point3<f64>>, Vec<[usize; 3]>) {
    let mut mids: HashMap<(usize, usize), usize> = HashMap::with_capacity(t.len() * 3 / 2);
    let mut out = Vec::with_capacity(t.len() * 4);
    let mut mid = |i: usize, j: usize, v: &mut Vec<Point3<f64>>| -> usize {
        let key = (i.min(j), i.max(j));
        if let Some(&m) = mids.get(&key) {
            return m;
        }
        let m = (v[key.0].coords + v[key.1].coords).normalize();
        v.push(Point3::from(m));
        mids.insert(key, v.len() - 1);
        v.len() - 1
    };
    for &[a, b, c] in t {
        let ab = mid(a, b, &mut v);
        let bc = mid(b, c, &mut v);
        let ca = mid(c, a, &mut v);
        out.push([a, ab, ca]);
        out.push([ab, b, bc]);
        out.push([ca, bc, c]);
        out.push([ab, bc, ca]);
    }
    (v, out)
}
