//! Elements: flat 3-node (P1) and curved 6-node (P2, isoparametric) triangles.
//!
//! Reference triangle `T = {xi, eta >= 0, xi + eta <= 1}`, barycentrics `L0 = 1 - xi - eta`, `L1 = xi`,
//! `L2 = eta`. Node order is Gmsh's: corners `0, 1, 2` at `(0,0), (1,0), (0,1)`, then the mid-edge nodes
//! of `0-1`, `1-2`, `2-0`.
//!
//! - P1: `N_a = L_a`.
//! - P2: `N_a = L_a (2 L_a - 1)` at the corners, `4 L0 L1`, `4 L1 L2`, `4 L2 L0` at the mid-edge nodes.
//!
//! The geometry map is `x(xi, eta) = sum_a N_a(xi, eta) x_a` with the same basis as the unknown
//! (isoparametric). The area vector `x_xi x x_eta` has length `|J|` (so `dS = |J| dxi deta`) and points
//! OUT of the body for counter-clockwise (seen from outside) node order, the mesh crate's convention.
//!
//! Tested by: this module's tests (`shape_functions_interpolate_and_sum_to_one`,
//! `derivatives_match_central_differences`,
//! `surface_gradient_of_a_linear_function_is_its_tangential_projection`).

use nalgebra::{Point3, Vector3};

/// Polynomial order of an element's geometry and of the continuous interpolation on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Order {
    /// Flat triangle, linear (P1) interpolation: 3 nodes.
    Linear,
    /// Curved 6-node triangle, quadratic (P2) interpolation.
    Quadratic,
}

impl Order {
    /// Number of nodes per element (3 or 6).
    pub fn nodes(self) -> usize {
        match self {
            Order::Linear => 3,
            Order::Quadratic => 6,
        }
    }

    /// Reference coordinates of local node `a`.
    pub fn node_ref(self, a: usize) -> [f64; 2] {
        const R: [[f64; 2]; 6] = [
            [0.0, 0.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [0.5, 0.0],
            [0.5, 0.5],
            [0.0, 0.5],
        ];
        R[a.min(5)]
    }
}

/// Shape functions and their reference derivatives at one point (unused entries zero for P1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// N_a.
    pub n: [f64; 6],
    /// dN_a / dxi.
    pub dxi: [f64; 6],
    /// dN_a / deta.
    pub deta: [f64; 6],
}

/// Shape functions of `order` at `(xi, eta)`.
pub fn shape(order: Order, xi: f64, eta: f64) -> Shape {
    let l0 = 1.0 - xi - eta;
    match order {
        Order::Linear => Shape {
            n: [l0, xi, eta, 0.0, 0.0, 0.0],
            dxi: [-1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            deta: [-1.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        },
        Order::Quadratic => {
            // mesh's 6-node functions (Gmsh order): the geometry and the unknowns share them.
            let (n, dxi, deta) = janus_mesh::quadratic::shape_functions(xi, eta);
            Shape { n, dxi, deta }
        }
    }
}

/// Where the geometry map's points lie: on the interpolating polynomial surface, or projected radially
/// onto an exact sphere.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Surface {
    /// The isoparametric (flat or quadratic) interpolant of the nodes.
    #[default]
    Interpolated,
    /// The interpolant's points projected radially onto the sphere `|x - centre| = radius`: an exact
    /// geometry for spheres (the nodes must lie on the sphere), so the geometry error vanishes and only
    /// the interpolation error of the unknown remains.
    Sphere {
        /// Centre of the sphere.
        centre: Point3<f64>,
        /// Its radius.
        radius: f64,
    },
}

/// One element's geometry: its order and node coordinates (first `order.nodes()` entries used).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementGeometry {
    /// Geometry (and interpolation) order.
    pub order: Order,
    /// Node coordinates in Gmsh order.
    pub nodes: [Point3<f64>; 6],
    /// Interpolated or exact-sphere geometry.
    pub surface: Surface,
}

/// The image of a reference point: position, tangents, area vector and shape functions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MappedPoint {
    /// x(xi, eta).
    pub x: Vector3<f64>,
    /// dx/dxi.
    pub t_xi: Vector3<f64>,
    /// dx/deta.
    pub t_eta: Vector3<f64>,
    /// Area vector x_xi x x_eta (outward; length |J|).
    pub area: Vector3<f64>,
    /// Shape functions at the point.
    pub shape: Shape,
}

impl MappedPoint {
    /// |J| = |x_xi x x_eta|.
    pub fn jacobian(&self) -> f64 {
        self.area.norm()
    }

    /// Unit outward normal.
    pub fn normal(&self) -> Vector3<f64> {
        self.area / self.area.norm()
    }

    /// Surface gradient of the interpolant with local nodal values `u`:
    /// grad_s u = sum_ij g^{ij} (du/dxi_j) t_i with the metric g_ij = t_i . t_j.
    pub fn surface_gradient(&self, u: &[f64; 6]) -> Vector3<f64> {
        let (mut ux, mut ue) = (0.0, 0.0);
        for a in 0..6 {
            ux += self.shape.dxi[a] * u[a];
            ue += self.shape.deta[a] * u[a];
        }
        let g11 = self.t_xi.dot(&self.t_xi);
        let g12 = self.t_xi.dot(&self.t_eta);
        let g22 = self.t_eta.dot(&self.t_eta);
        let det = g11 * g22 - g12 * g12;
        let a = (g22 * ux - g12 * ue) / det;
        let b = (-g12 * ux + g11 * ue) / det;
        self.t_xi * a + self.t_eta * b
    }
}

impl ElementGeometry {
    /// A flat triangle.
    pub fn linear(nodes: [Point3<f64>; 3]) -> Self {
        let mut all = [Point3::origin(); 6];
        all[..3].copy_from_slice(&nodes);
        Self {
            order: Order::Linear,
            nodes: all,
            surface: Surface::Interpolated,
        }
    }

    /// A curved 6-node triangle (Gmsh order).
    pub fn quadratic(nodes: [Point3<f64>; 6]) -> Self {
        Self {
            order: Order::Quadratic,
            nodes,
            surface: Surface::Interpolated,
        }
    }

    /// The same element with its points projected onto the given exact surface.
    pub fn with_surface(mut self, surface: Surface) -> Self {
        self.surface = surface;
        self
    }

    /// Map the reference point `(xi, eta)`.
    pub fn map(&self, xi: f64, eta: f64) -> MappedPoint {
        let s = shape(self.order, xi, eta);
        let mut x = Vector3::zeros();
        let mut t_xi = Vector3::zeros();
        let mut t_eta = Vector3::zeros();
        for a in 0..self.order.nodes() {
            let p = self.nodes[a].coords;
            x += p * s.n[a];
            t_xi += p * s.dxi[a];
            t_eta += p * s.deta[a];
        }
        if let Surface::Sphere { centre, radius } = self.surface {
            // x = c + R q / |q|, dx = (R / |q|) (I - q^ q^T) dq.
            let q = x - centre.coords;
            let rho = q.norm();
            if rho > 0.0 {
                let qh = q / rho;
                let f = radius / rho;
                x = centre.coords + qh * radius;
                t_xi = (t_xi - qh * qh.dot(&t_xi)) * f;
                t_eta = (t_eta - qh * qh.dot(&t_eta)) * f;
            }
        }
        MappedPoint {
            x,
            t_xi,
            t_eta,
            area: t_xi.cross(&t_eta),
            shape: s,
        }
    }

    /// Centre (image of the reference centroid) and a bounding radius: the largest distance from it to a
    /// node or to the image of an edge quarter point (a safe upper bound for well-shaped elements).
    pub fn centre_radius(&self) -> (Vector3<f64>, f64) {
        let c = self.map(1.0 / 3.0, 1.0 / 3.0).x;
        let mut r: f64 = 0.0;
        for &(xi, eta) in &[
            (0.0, 0.0),
            (1.0, 0.0),
            (0.0, 1.0),
            (0.25, 0.0),
            (0.75, 0.0),
            (0.75, 0.25),
            (0.25, 0.75),
            (0.0, 0.75),
            (0.0, 0.25),
        ] {
            r = r.max((self.map(xi, eta).x - c).norm());
        }
        (c, r)
    }

    /// The sub-element on the reference sub-triangle with corners `v` (reference coordinates); used by
    /// adaptive subdivision. Returns the map from the sub-triangle's own reference coordinates.
    pub fn sub_ref(v: &[[f64; 2]; 3], xi: f64, eta: f64) -> [f64; 2] {
        let l0 = 1.0 - xi - eta;
        [
            l0 * v[0][0] + xi * v[1][0] + eta * v[2][0],
            l0 * v[0][1] + xi * v[1][1] + eta * v[2][1],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_functions_interpolate_and_sum_to_one() {
        for order in [Order::Linear, Order::Quadratic] {
            for a in 0..order.nodes() {
                let p = order.node_ref(a);
                let s = shape(order, p[0], p[1]);
                for b in 0..order.nodes() {
                    let want = if a == b { 1.0 } else { 0.0 };
                    assert!((s.n[b] - want).abs() < 1e-15);
                }
            }
            let s = shape(order, 0.21, 0.37);
            assert!((s.n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!(s.dxi.iter().sum::<f64>().abs() < 1e-14);
            assert!(s.deta.iter().sum::<f64>().abs() < 1e-14);
        }
    }

    #[test]
    fn derivatives_match_central_differences() {
        let h = 1e-6;
        let (xi, eta) = (0.23, 0.41);
        let s = shape(Order::Quadratic, xi, eta);
        let sp = shape(Order::Quadratic, xi + h, eta);
        let sm = shape(Order::Quadratic, xi - h, eta);
        let tp = shape(Order::Quadratic, xi, eta + h);
        let tm = shape(Order::Quadratic, xi, eta - h);
        for a in 0..6 {
            assert!((s.dxi[a] - (sp.n[a] - sm.n[a]) / (2.0 * h)).abs() < 1e-9);
            assert!((s.deta[a] - (tp.n[a] - tm.n[a]) / (2.0 * h)).abs() < 1e-9);
        }
    }

    #[test]
    fn surface_gradient_of_a_linear_function_is_its_tangential_projection() {
        let e = ElementGeometry::quadratic([
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.1),
            Point3::new(0.0, 1.0, 0.2),
            Point3::new(0.5, 0.0, 0.07),
            Point3::new(0.5, 0.5, 0.2),
            Point3::new(0.0, 0.5, 0.09),
        ]);
        let g = Vector3::new(0.3, -1.2, 0.7);
        // A linear function of x restricted to the surface: nodal values g . x_a. Its interpolant equals
        // g . x(xi, eta) exactly (isoparametric), so grad_s = (I - n n) g.
        let mut u = [0.0; 6];
        for (a, ua) in u.iter_mut().enumerate() {
            *ua = g.dot(&e.nodes[a].coords);
        }
        let m = e.map(0.2, 0.3);
        let n = m.normal();
        let want = g - n * n.dot(&g);
        assert!((m.surface_gradient(&u) - want).norm() < 1e-14);
    }
}
