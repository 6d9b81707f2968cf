//! The mesh types: [`TriMesh`] (flat 3-node triangles) and [`QuadMesh`] (curved 6-node triangles), and
//! the cap tag [`Cap`].
//!
//! Conventions: lengths in particle radii (radius 1). Triangles are counter-clockwise seen from outside,
//! so the right-hand normal `(b - a) x (c - a)` points OUT of the body. The Janus axis is `+z`; the rim is
//! the circle `z = -chi`; a triangle tagged [`Cap::Emitting`] lies in `z >= -chi`, one tagged
//! [`Cap::Absorbing`] in `z <= -chi` (vertices on the rim belong to both caps).
//!
//! 6-node triangles use Gmsh's node order (element type 9): corners `0, 1, 2`, then the mid-edge nodes of
//! edges `0-1`, `1-2`, `2-0`.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`generated_meshes_are_closed_genus_zero_and_outward`: outward
//! normals; `rim_is_exact_and_no_triangle_straddles_it`: cap tags).

use crate::MeshError;
use nalgebra::Point3;

/// Which cap of a Janus particle a triangle belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Cap {
    /// The emitting cap, `z > -chi` (contains the `+z` pole).
    Emitting,
    /// The absorbing cap, `z < -chi` (contains the `-z` pole).
    Absorbing,
}

/// Vertices, triangles and cap tags of a [`TriMesh`].
pub(crate) type Parts = (Vec<Point3<f64>>, Vec<[usize; 3]>, Option<Vec<Cap>>);

/// Every node index of every `N`-node triangle is below `nodes`, else [`MeshError::IndexOutOfRange`]
/// naming the first offending triangle and index.
fn check_indices<const N: usize>(triangles: &[[usize; N]], nodes: usize) -> Result<(), MeshError> {
    for (t, tri) in triangles.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&i| i >= nodes) {
            return Err(MeshError::IndexOutOfRange {
                triangle: t,
                index,
                vertices: nodes,
            });
        }
    }
    Ok(())
}

/// One cap tag per triangle, else [`MeshError::CapCountMismatch`].
fn check_cap_count(caps: &[Cap], triangles: usize) -> Result<(), MeshError> {
    if caps.len() == triangles {
        Ok(())
    } else {
        Err(MeshError::CapCountMismatch {
            tags: caps.len(),
            triangles,
        })
    }
}

/// The cap-tag methods of [`TriMesh`] and [`QuadMesh`] (one tag per triangle, checked on entry).
macro_rules! cap_tag_methods {
    () => {
        /// The same mesh with one cap tag per triangle.
        pub fn with_caps(mut self, caps: Vec<Cap>) -> Result<Self, MeshError> {
            check_cap_count(&caps, self.triangles.len())?;
            self.caps = Some(caps);
            Ok(self)
        }

        /// Cap tags, one per triangle, for Janus-conforming meshes.
        pub fn caps(&self) -> Option<&[Cap]> {
            self.caps.as_deref()
        }

        /// The cap of triangle `t`, if the mesh is tagged and `t` is in range.
        pub fn cap(&self, t: usize) -> Option<Cap> {
            self.caps.as_ref().and_then(|c| c.get(t).copied())
        }
    };
}

/// A surface of flat 3-node triangles.
///
/// Invariants (checked by [`TriMesh::new`]): every vertex index is in range, and cap tags, when present,
/// number one per triangle. Geometric validity (closed, oriented, ...) is *not* an invariant: see
/// [`crate::validate()`].
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[usize; 3]>,
    caps: Option<Vec<Cap>>,
}

impl TriMesh {
    /// A mesh from vertices and triangles (vertex indices, counter-clockwise seen from outside).
    pub fn new(vertices: Vec<Point3<f64>>, triangles: Vec<[usize; 3]>) -> Result<Self, MeshError> {
        check_indices(&triangles, vertices.len())?;
        Ok(TriMesh {
            vertices,
            triangles,
            caps: None,
        })
    }

    cap_tag_methods!();

    /// The same mesh without cap tags.
    pub fn without_caps(mut self) -> Self {
        self.caps = None;
        self
    }

    /// Vertex coordinates.
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// Triangles as vertex indices, counter-clockwise seen from outside for a valid mesh.
    pub fn triangles(&self) -> &[[usize; 3]] {
        &self.triangles
    }

    /// Number of vertices.
    pub fn num_vertices(&self) -> usize {
        self.vertices.len()
    }

    /// Number of triangles.
    pub fn num_triangles(&self) -> usize {
        self.triangles.len()
    }

    /// The three corner points of triangle `t` (`None` if out of range).
    pub fn triangle_points(&self, t: usize) -> Option<[Point3<f64>; 3]> {
        let tri = self.triangles.get(t)?;
        Some([
            *self.vertices.get(tri[0])?,
            *self.vertices.get(tri[1])?,
            *self.vertices.get(tri[2])?,
        ])
    }

    /// Split into parts (crate use: orientation fixing rewrites triangles).
    pub(crate) fn into_parts(self) -> Parts {
        (self.vertices, self.triangles, self.caps)
    }

    /// Build from parts already known to be consistent (crate use only).
    pub(crate) fn from_parts_unchecked(
        vertices: Vec<Point3<f64>>,
        triangles: Vec<[usize; 3]>,
        caps: Option<Vec<Cap>>,
    ) -> Self {
        TriMesh {
            vertices,
            triangles,
            caps,
        }
    }
}

/// A surface of curved 6-node (quadratic, isoparametric) triangles.
///
/// Node order per triangle is Gmsh's: corners `0, 1, 2`, mid-edge nodes of `0-1`, `1-2`, `2-0`. The
/// reference map is `x(xi, eta) = sum_i N_i(xi, eta) x_i` on the triangle `xi, eta >= 0, xi + eta <= 1`
/// with corner 0 at `(0,0)`, corner 1 at `(1,0)`, corner 2 at `(0,1)`; `x_xi x x_eta` points outward.
#[derive(Debug, Clone, PartialEq)]
pub struct QuadMesh {
    nodes: Vec<Point3<f64>>,
    triangles: Vec<[usize; 6]>,
    caps: Option<Vec<Cap>>,
}

impl QuadMesh {
    /// A quadratic mesh from nodes and 6-node triangles.
    pub fn new(nodes: Vec<Point3<f64>>, triangles: Vec<[usize; 6]>) -> Result<Self, MeshError> {
        check_indices(&triangles, nodes.len())?;
        Ok(QuadMesh {
            nodes,
            triangles,
            caps: None,
        })
    }

    cap_tag_methods!();

    /// All nodes (corners and mid-edge nodes).
    pub fn nodes(&self) -> &[Point3<f64>] {
        &self.nodes
    }

    /// 6-node triangles (Gmsh order).
    pub fn triangles(&self) -> &[[usize; 6]] {
        &self.triangles
    }

    /// Number of triangles.
    pub fn num_triangles(&self) -> usize {
        self.triangles.len()
    }

    /// The six nodes of triangle `t` (`None` if out of range).
    pub fn triangle_nodes(&self, t: usize) -> Option<[Point3<f64>; 6]> {
        let tri = self.triangles.get(t)?;
        let mut out = [Point3::origin(); 6];
        for (o, &i) in out.iter_mut().zip(tri.iter()) {
            *o = *self.nodes.get(i)?;
        }
        Some(out)
    }

    /// The flat mesh of the corner nodes. Corner nodes are renumbered `0..` in order of first use, and
    /// the cap tags are kept.
    pub fn flat(&self) -> TriMesh {
        let mut map = vec![usize::MAX; self.nodes.len()];
        let mut vertices = Vec::new();
        let mut triangles = Vec::with_capacity(self.triangles.len());
        for tri in &self.triangles {
            let mut out = [0usize; 3];
            for (o, &i) in out.iter_mut().zip(tri.iter().take(3)) {
                // Indices are in range by the constructor's check.
                if let (Some(slot), Some(p)) = (map.get_mut(i), self.nodes.get(i)) {
                    if *slot == usize::MAX {
                        *slot = vertices.len();
                        vertices.push(*p);
                    }
                    *o = *slot;
                }
            }
            triangles.push(out);
        }
        TriMesh::from_parts_unchecked(vertices, triangles, self.caps.clone())
    }
}
