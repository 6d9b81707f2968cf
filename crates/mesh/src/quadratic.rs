//! Curved 6-node triangles: building a [`QuadMesh`] from a flat mesh, the isoparametric map, and area and
//! volume by quadrature.
//!
//! Shape functions (Gmsh order, `l = 1 - xi - eta`): `N0 = l(2l-1)`, `N1 = xi(2xi-1)`, `N2 = eta(2eta-1)`,
//! `N3 = 4 xi l`, `N4 = 4 xi eta`, `N5 = 4 eta l`. The map `x(xi, eta) = sum N_i x_i`; the area element is
//! `|x_xi x x_eta| dxi deta` and `x_xi x x_eta` points outward for outward-oriented corners.
//! Area uses the degree-5 rule (the integrand is not polynomial; the rule's error is `O(h^6)`, far below
//! the geometric error); volume `1/3 int x . n dA` is a polynomial of degree 4, integrated exactly.
//!
//! Tested by: `crates/mesh/tests/lib.rs`
//! (`flat_and_quadratic_subdivided_spheres_converge_at_orders_2_and_4`: area and volume by the
//! isoparametric map; `quadratic_rim_nodes_stay_on_the_rim_and_caps_on_their_side`).

use crate::quadrature::triangle_degree5;
use crate::{MeshError, QuadMesh, Shape, TriMesh};
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;

/// Shape function values and their `xi`, `eta` derivatives at `(xi, eta)`.
pub fn shape_functions(xi: f64, eta: f64) -> ([f64; 6], [f64; 6], [f64; 6]) {
    let l = 1.0 - xi - eta;
    let n = [
        l * (2.0 * l - 1.0),
        xi * (2.0 * xi - 1.0),
        eta * (2.0 * eta - 1.0),
        4.0 * xi * l,
        4.0 * xi * eta,
        4.0 * eta * l,
    ];
    let dxi = [
        1.0 - 4.0 * l,
        4.0 * xi - 1.0,
        0.0,
        4.0 * (l - xi),
        4.0 * eta,
        -4.0 * eta,
    ];
    let deta = [
        1.0 - 4.0 * l,
        0.0,
        4.0 * eta - 1.0,
        -4.0 * xi,
        4.0 * xi,
        4.0 * (l - eta),
    ];
    (n, dxi, deta)
}

/// The point `x(xi, eta)` and the (unnormalized, outward) area vector `x_xi x x_eta` of a 6-node triangle.
pub fn map_point(nodes: &[Point3<f64>; 6], xi: f64, eta: f64) -> (Point3<f64>, Vector3<f64>) {
    let (n, dxi, deta) = shape_functions(xi, eta);
    let mut x = Vector3::zeros();
    let mut a = Vector3::zeros();
    let mut b = Vector3::zeros();
    for i in 0..6 {
        x += nodes[i].coords * n[i];
        a += nodes[i].coords * dxi[i];
        b += nodes[i].coords * deta[i];
    }
    (Point3::from(x), a.cross(&b))
}

impl QuadMesh {
    /// The quadratic mesh with the corners of `flat` (same vertex indices, `0..flat.num_vertices()`) and
    /// one mid-edge node per edge placed on `shape` by [`Shape::midpoint`] (numbered after the corners,
    /// in order of first use). Cap tags are kept.
    pub fn from_flat(flat: &TriMesh, shape: &Shape) -> Result<QuadMesh, MeshError> {
        let mut nodes: Vec<Point3<f64>> = flat.vertices().to_vec();
        let mut mids: HashMap<(usize, usize), usize> = HashMap::new();
        let mut triangles = Vec::with_capacity(flat.num_triangles());
        for tri in flat.triangles() {
            let mut out = [tri[0], tri[1], tri[2], 0, 0, 0];
            for k in 0..3 {
                let (i, j) = (tri[k], tri[(k + 1) % 3]);
                let key = (i.min(j), i.max(j));
                let idx = match mids.get(&key) {
                    Some(&m) => m,
                    None => {
                        let (Some(a), Some(b)) = (nodes.get(key.0), nodes.get(key.1)) else {
                            return Err(MeshError::IndexOutOfRange {
                                triangle: triangles.len(),
                                index: key.1,
                                vertices: nodes.len(),
                            });
                        };
                        let m = shape.midpoint(a, b);
                        nodes.push(m);
                        mids.insert(key, nodes.len() - 1);
                        nodes.len() - 1
                    }
                };
                out[3 + k] = idx;
            }
            triangles.push(out);
        }
        let q = QuadMesh::new(nodes, triangles)?;
        match flat.caps() {
            Some(c) => q.with_caps(c.to_vec()),
            None => Ok(q),
        }
    }

    /// Area of each curved triangle (isoparametric, degree-5 quadrature).
    pub fn triangle_areas(&self) -> Vec<f64> {
        let rule = triangle_degree5();
        (0..self.num_triangles())
            .map(|t| match self.triangle_nodes(t) {
                Some(nodes) => rule
                    .iter()
                    .map(|&(xi, eta, w)| w * map_point(&nodes, xi, eta).1.norm())
                    .sum(),
                None => f64::NAN,
            })
            .collect()
    }

    /// Total area.
    pub fn area(&self) -> f64 {
        self.triangle_areas().iter().sum()
    }

    /// Enclosed signed volume `1/3 int x . n dA` (exact for the quadratic surface).
    pub fn volume(&self) -> f64 {
        let rule = triangle_degree5();
        (0..self.num_triangles())
            .filter_map(|t| self.triangle_nodes(t))
            .map(|nodes| {
                rule.iter()
                    .map(|&(xi, eta, w)| {
                        let (x, n) = map_point(&nodes, xi, eta);
                        w * x.coords.dot(&n) / 3.0
                    })
                    .sum::<f64>()
            })
            .sum()
    }
}
