//! Validation of a triangulated surface: collects every problem found, each as a [`MeshError`] carrying
//! the offending index and value.
//!
//! Checks, in order: non-finite coordinates; degenerate triangles (repeated vertex, or area at most
//! `degenerate_area * diag^2` with `diag` the bounding-box diagonal); duplicated triangles (same vertex
//! set as an earlier one); then, on the remaining triangles: open edges (one use), non-manifold edges
//! (three or more uses), non-manifold vertices (the triangles around a vertex form more than one fan: two
//! surfaces touching at a point), orientation (propagated across two-use edges; the triangles that disagree with
//! the majority of their component are reported as flipped; a contradiction means non-orientable),
//! number of connected components, where several are allowed whether one lies inside another (a
//! vertex of one inside the other by the winding number: overlapping or nested bodies, whose volume
//! would count the shared part twice; see `winding::first_overlap` for the candidates tested), and,
//! for a closed consistently oriented surface, inward normals (negative signed volume). Normals must
//! point OUT of the body.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`every_problem_is_collected`; `degenerate_triangle`;
//! `duplicated_triangle`; `all_flipped_is_inward`: inward normals;
//! `non_manifold_vertex::two_spheres_touching_at_one_vertex`;
//! `overlapping_components::interpenetrating_or_nested_spheres_are_refused`).

use crate::geometry::bbox_diagonal;
use crate::topology::{components, edge_uses, propagate_orientation, vertex_fans};
use crate::{MeshError, TriMesh};
use std::collections::HashMap;

/// Options for [`validate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidateOptions {
    /// Report more than one connected component as an error.
    pub expect_single_component: bool,
    /// A triangle with area `<= degenerate_area * diag^2` is degenerate.
    pub degenerate_area: f64,
}

impl Default for ValidateOptions {
    fn default() -> Self {
        ValidateOptions {
            expect_single_component: true,
            degenerate_area: 1e-14,
        }
    }
}

/// What [`validate`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationReport {
    /// Every problem, in the order of the checks (empty for a valid mesh).
    pub errors: Vec<MeshError>,
    /// No open and no non-manifold edges.
    pub closed: bool,
    /// No non-manifold edge and no non-manifold vertex (every vertex has one fan of triangles).
    pub manifold: bool,
    /// Consistently oriented (no flipped triangle, orientable).
    pub oriented: bool,
    /// Closed, oriented and with positive signed volume.
    pub outward: bool,
    /// Number of connected components (through shared vertices).
    pub components: usize,
}

impl ValidationReport {
    /// `Ok(())` for a valid mesh, else the first error.
    pub fn into_result(self) -> Result<(), MeshError> {
        match self.errors.into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Whether no problem was found.
    pub fn is_valid(&self) -> bool {
        self.errors.is_empty()
    }
}

/// Check `mesh` and collect every problem (see the module doc).
pub fn validate(mesh: &TriMesh, opts: &ValidateOptions) -> ValidationReport {
    let mut errors = Vec::new();
    let v = mesh.vertices();
    let tris = mesh.triangles();
    if tris.is_empty() {
        return ValidationReport {
            errors: vec![MeshError::Empty],
            closed: false,
            manifold: false,
            oriented: false,
            outward: false,
            components: 0,
        };
    }
    let mut include = vec![true; tris.len()];

    // Non-finite coordinates, reported once per vertex.
    let mut reported = vec![false; v.len()];
    for (t, tri) in tris.iter().enumerate() {
        for &i in tri {
            let Some(p) = v.get(i) else { continue };
            if let Some(&value) = p.coords.iter().find(|c| !c.is_finite()) {
                include[t] = false;
                if let Some(r) = reported.get_mut(i) {
                    if !*r {
                        *r = true;
                        errors.push(MeshError::NonFiniteCoordinate {
                            triangle: t,
                            vertex: i,
                            value,
                        });
                    }
                }
            }
        }
    }

    // Degenerate triangles.
    let diag = bbox_diagonal(v);
    let areas = mesh.triangle_areas();
    for (t, tri) in tris.iter().enumerate() {
        if !include[t] {
            continue;
        }
        let repeated = tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0];
        let area = areas.get(t).copied().unwrap_or(f64::NAN);
        if repeated {
            include[t] = false;
            errors.push(MeshError::DegenerateTriangle { triangle: t, area });
        } else if area <= opts.degenerate_area * diag * diag {
            errors.push(MeshError::DegenerateTriangle { triangle: t, area });
        }
    }

    // Duplicated triangles (same vertex set).
    let mut first: HashMap<[usize; 3], usize> = HashMap::new();
    for (t, tri) in tris.iter().enumerate() {
        if !include[t] {
            continue;
        }
        let mut key = *tri;
        key.sort_unstable();
        match first.get(&key) {
            Some(&f) => {
                include[t] = false;
                errors.push(MeshError::DuplicateTriangle {
                    triangle: t,
                    first: f,
                });
            }
            None => {
                first.insert(key, t);
            }
        }
    }

    // Edges.
    let uses = edge_uses(tris, &include);
    let mut closed = true;
    for (edge, list) in &uses {
        match list.len() {
            1 => {
                closed = false;
                errors.push(MeshError::OpenEdge {
                    edge: *edge,
                    triangle: list.first().map_or(0, |u| u.triangle),
                });
            }
            2 => {}
            n => {
                closed = false;
                errors.push(MeshError::NonManifoldEdge {
                    edge: *edge,
                    uses: n,
                });
            }
        }
    }

    // Vertices: one fan of triangles each.
    let pinched = vertex_fans(v.len(), tris, &include);
    let non_manifold_edges = uses.values().any(|list| list.len() > 2);
    let manifold = pinched.is_empty() && !non_manifold_edges;
    for &(vertex, fans) in &pinched {
        errors.push(MeshError::NonManifoldVertex { vertex, fans });
    }

    // Orientation.
    let orient = propagate_orientation(tris.len(), &uses, &include);
    let (comp, ncomp) = components(v.len(), tris, &include);
    let mut oriented = orient.conflicts.is_empty();
    for edge in &orient.conflicts {
        errors.push(MeshError::NonOrientable { edge: *edge });
    }
    if oriented {
        // Per component, the minority orientation is the flipped set.
        let mut counts = vec![[0usize; 2]; ncomp];
        for t in 0..tris.len() {
            if let Some(c) = comp
                .get(t)
                .copied()
                .flatten()
                .and_then(|c| counts.get_mut(c))
            {
                c[usize::from(orient.flip[t])] += 1;
            }
        }
        for (t, &inc) in include.iter().enumerate() {
            let Some(c) = comp.get(t).copied().flatten().and_then(|c| counts.get(c)) else {
                continue;
            };
            let minority = c[1] <= c[0];
            if inc && orient.flip[t] == minority && c[0].min(c[1]) > 0 {
                oriented = false;
                errors.push(MeshError::InconsistentOrientation { triangle: t });
            }
        }
    }

    if ncomp > 1 && opts.expect_single_component {
        let mut first_triangles = vec![usize::MAX; ncomp];
        for (t, c) in comp.iter().enumerate() {
            if let Some(f) = c.and_then(|c| first_triangles.get_mut(c)) {
                *f = (*f).min(t);
            }
        }
        first_triangles.sort_unstable();
        errors.push(MeshError::MultipleComponents {
            components: ncomp,
            first_triangles,
        });
    }

    // Components that are separate bodies: none inside another (allowed components only; a single
    // one expected is already an error).
    if ncomp > 1 && !opts.expect_single_component && closed && oriented {
        if let Some(o) = crate::winding::first_overlap(mesh, &comp, ncomp) {
            let first = |c: usize| comp.iter().position(|&x| x == Some(c)).unwrap_or(0);
            errors.push(MeshError::OverlappingComponents {
                inner: first(o.inner),
                outer: first(o.outer),
                vertex: o.vertex,
                winding: o.winding,
            });
        }
    }

    let mut outward = false;
    if closed && oriented {
        let vols = mesh.signed_volumes();
        let volume: f64 = (0..tris.len())
            .filter(|&t| include[t])
            .map(|t| vols.get(t).copied().unwrap_or(0.0))
            .sum();
        if volume < 0.0 {
            errors.push(MeshError::InwardNormals { volume });
        } else {
            outward = volume > 0.0;
        }
    }
    ValidationReport {
        errors,
        closed,
        manifold,
        oriented,
        outward,
        components: ncomp,
    }
}
