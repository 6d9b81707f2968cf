//! Boundary function spaces: continuous P1 on flat triangles or continuous P2 on curved 6-node triangles.
//!
//! The degrees of freedom are the mesh nodes (vertices for P1; vertices and mid-edge nodes for P2); the
//! collocation points are the same nodes. Each element may carry a group label (e.g. a region of piecewise
//! constant data); group-constant data is handled exactly by the operators ([`crate::exterior`]).

use crate::element::{ElementGeometry, Order, Surface};
use crate::error::BemError;
use crate::integrate::{PreparedElement, QuadratureOptions};
use janus_mesh::{validate, QuadMesh, TriMesh, ValidateOptions};
use nalgebra::{Point3, Vector3};

/// A continuous Lagrange space on a closed surface.
#[derive(Debug, Clone)]
pub struct BoundarySpace {
    order: Order,
    nodes: Vec<Point3<f64>>,
    elements: Vec<[usize; 6]>,
    groups: Vec<usize>,
    n_groups: usize,
    prepared: Vec<PreparedElement>,
    node_normals: Vec<Vector3<f64>>,
    incidence: Vec<Vec<(usize, usize)>>,
    quadrature: QuadratureOptions,
}

impl BoundarySpace {
    /// Continuous P1 on the flat triangles of `mesh` (validated: closed, manifold, outward).
    pub fn linear(mesh: &TriMesh, quadrature: &QuadratureOptions) -> Result<Self, BemError> {
        validate(mesh, &ValidateOptions::default()).into_result()?;
        let elements = mesh
            .triangles()
            .iter()
            .map(|t| [t[0], t[1], t[2], 0, 0, 0])
            .collect();
        Ok(Self::build(
            Order::Linear,
            mesh.vertices().to_vec(),
            elements,
            quadrature,
        ))
    }

    /// Continuous P2 on the curved 6-node triangles of `mesh` (its corner mesh is validated).
    pub fn quadratic(mesh: &QuadMesh, quadrature: &QuadratureOptions) -> Result<Self, BemError> {
        validate(&mesh.flat(), &ValidateOptions::default()).into_result()?;
        Ok(Self::build(
            Order::Quadratic,
            mesh.nodes().to_vec(),
            mesh.triangles().to_vec(),
            quadrature,
        ))
    }

    /// Continuous P2 on the 6-node triangles of `mesh` with the exact geometry of the sphere
    /// `|x - centre| = radius` (element points projected radially onto it; see [`Surface::Sphere`]).
    /// The nodes must lie on the sphere to within `1e-9 radius`.
    pub fn quadratic_on_sphere(
        mesh: &QuadMesh,
        centre: Point3<f64>,
        radius: f64,
        quadrature: &QuadratureOptions,
    ) -> Result<Self, BemError> {
        if !(radius.is_finite() && radius > 0.0) || centre.coords.iter().any(|c| !c.is_finite()) {
            return Err(BemError::InvalidOption {
                name: "radius",
                value: radius,
                reason: "sphere radius must be positive and the centre finite",
            });
        }
        for (index, p) in mesh.nodes().iter().enumerate() {
            let off = ((p - centre).norm() - radius).abs();
            if off.is_nan() || off > 1e-9 * radius {
                return Err(BemError::NodeOffSphere {
                    index,
                    distance: off,
                });
            }
        }
        validate(&mesh.flat(), &ValidateOptions::default()).into_result()?;
        Ok(Self::build_on(
            Order::Quadratic,
            mesh.nodes().to_vec(),
            mesh.triangles().to_vec(),
            quadrature,
            Surface::Sphere { centre, radius },
        ))
    }

    fn build(
        order: Order,
        nodes: Vec<Point3<f64>>,
        elements: Vec<[usize; 6]>,
        quadrature: &QuadratureOptions,
    ) -> Self {
        Self::build_on(order, nodes, elements, quadrature, Surface::Interpolated)
    }

    fn build_on(
        order: Order,
        nodes: Vec<Point3<f64>>,
        elements: Vec<[usize; 6]>,
        quadrature: &QuadratureOptions,
        surface: Surface,
    ) -> Self {
        let nn = order.nodes();
        let prepared: Vec<PreparedElement> = elements
            .iter()
            .map(|e| {
                let mut p = [Point3::origin(); 6];
                for a in 0..nn {
                    p[a] = nodes[e[a]];
                }
                let g = match order {
                    Order::Linear => ElementGeometry::linear([p[0], p[1], p[2]]),
                    Order::Quadratic => ElementGeometry::quadratic(p),
                }
                .with_surface(surface);
                PreparedElement::new(g, quadrature)
            })
            .collect();
        let mut incidence = vec![Vec::new(); nodes.len()];
        let mut node_normals = vec![Vector3::zeros(); nodes.len()];
        for (ei, e) in elements.iter().enumerate() {
            for a in 0..nn {
                incidence[e[a]].push((ei, a));
                let r = order.node_ref(a);
                node_normals[e[a]] += prepared[ei].geom.map(r[0], r[1]).normal();
            }
        }
        for n in &mut node_normals {
            let l = n.norm();
            if l > 0.0 {
                *n /= l;
            }
        }
        let n_el = elements.len();
        Self {
            order,
            nodes,
            elements,
            groups: vec![0; n_el],
            n_groups: 1,
            prepared,
            node_normals,
            incidence,
            quadrature: quadrature.clone(),
        }
    }

    /// Attach group labels `0..n_groups` to the elements.
    pub fn with_groups(mut self, groups: Vec<usize>) -> Result<Self, BemError> {
        if groups.len() != self.elements.len() {
            return Err(BemError::GroupCount {
                len: groups.len(),
                elements: self.elements.len(),
            });
        }
        self.n_groups = groups.iter().copied().max().map_or(1, |m| m + 1);
        self.groups = groups;
        Ok(self)
    }

    /// Element order.
    pub fn order(&self) -> Order {
        self.order
    }
    /// Number of degrees of freedom (= nodes).
    pub fn n_dofs(&self) -> usize {
        self.nodes.len()
    }
    /// Node (= DOF = collocation point) coordinates.
    pub fn nodes(&self) -> &[Point3<f64>] {
        &self.nodes
    }
    /// Element connectivity (first `order().nodes()` entries used).
    pub fn elements(&self) -> &[[usize; 6]] {
        &self.elements
    }
    /// Element group labels.
    pub fn groups(&self) -> &[usize] {
        &self.groups
    }
    /// Number of groups.
    pub fn n_groups(&self) -> usize {
        self.n_groups
    }
    /// Prepared element geometries.
    pub fn prepared(&self) -> &[PreparedElement] {
        &self.prepared
    }
    /// Averaged unit normals at the nodes.
    pub fn node_normals(&self) -> &[Vector3<f64>] {
        &self.node_normals
    }
    /// For each node, the `(element, local index)` pairs that contain it.
    pub fn incidence(&self) -> &[Vec<(usize, usize)>] {
        &self.incidence
    }
    /// Quadrature options the elements were prepared with.
    pub fn quadrature(&self) -> &QuadratureOptions {
        &self.quadrature
    }

    /// Local nodal values of element `e` from global nodal values `u`.
    pub fn local(&self, e: usize, u: &[f64]) -> [f64; 6] {
        let mut out = [0.0; 6];
        for (a, o) in out.iter_mut().enumerate().take(self.order.nodes()) {
            *o = u[self.elements[e][a]];
        }
        out
    }
}
