//! [`fix_orientation`]: reorient a consistently orientable surface so its normals point outward.
//!
//! Orientation is propagated across edges used by exactly two triangles from the first triangle of each
//! edge-connected patch; triangles that disagree are flipped (two corners swapped). Then each closed
//! patch with negative signed volume is flipped as a whole, so normals point OUT of the body. Nothing
//! else changes: vertices, vertex order within agreeing triangles, triangle order and cap tags are kept.
//! Non-manifold edges and non-orientable surfaces are errors; open patches are made consistent but their
//! outward direction is undefined and left as found.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`one_flipped_triangle`; `all_flipped_is_inward`).

use crate::topology::{edge_uses, propagate_orientation};
use crate::{MeshError, TriMesh};

/// The outcome of [`fix_orientation`].
#[derive(Debug, Clone, PartialEq)]
pub struct OrientationFix {
    /// The reoriented mesh.
    pub mesh: TriMesh,
    /// Indices of the triangles whose orientation was reversed.
    pub flipped: Vec<usize>,
}

/// Reorient `mesh` consistently and outward (see the module doc).
pub fn fix_orientation(mesh: &TriMesh) -> Result<OrientationFix, MeshError> {
    let tris = mesh.triangles();
    let include = vec![true; tris.len()];
    let uses = edge_uses(tris, &include);
    if let Some((edge, list)) = uses.iter().find(|(_, l)| l.len() > 2) {
        return Err(MeshError::NonManifoldEdge {
            edge: *edge,
            uses: list.len(),
        });
    }
    let orient = propagate_orientation(tris.len(), &uses, &include);
    if let Some(edge) = orient.conflicts.first() {
        return Err(MeshError::NonOrientable { edge: *edge });
    }
    let mut flip = orient.flip;

    // Edge-connected patches (through two-use edges) and whether each is closed.
    let n = tris.len();
    let mut patch = vec![usize::MAX; n];
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for list in uses.values() {
        if let [u, w] = list.as_slice() {
            if let Some(a) = adj.get_mut(u.triangle) {
                a.push(w.triangle);
            }
            if let Some(a) = adj.get_mut(w.triangle) {
                a.push(u.triangle);
            }
        }
    }
    let mut npatch = 0;
    for seed in 0..n {
        if patch[seed] != usize::MAX {
            continue;
        }
        patch[seed] = npatch;
        let mut stack = vec![seed];
        while let Some(t) = stack.pop() {
            for &m in &adj[t] {
                if patch[m] == usize::MAX {
                    patch[m] = npatch;
                    stack.push(m);
                }
            }
        }
        npatch += 1;
    }
    let mut closed = vec![true; npatch];
    for list in uses.values() {
        if let [u] = list.as_slice() {
            if let Some(c) = patch.get(u.triangle).and_then(|&p| closed.get_mut(p)) {
                *c = false;
            }
        }
    }
    // Signed volume per patch after the consistency flips.
    let vols = mesh.signed_volumes();
    let mut pv = vec![0.0f64; npatch];
    for t in 0..n {
        let v = vols.get(t).copied().unwrap_or(0.0);
        pv[patch[t]] += if flip[t] { -v } else { v };
    }
    for t in 0..n {
        if closed[patch[t]] && pv[patch[t]] < 0.0 {
            flip[t] = !flip[t];
        }
    }
    let (vertices, mut triangles, caps) = mesh.clone().into_parts();
    let mut flipped = Vec::new();
    for (t, tri) in triangles.iter_mut().enumerate() {
        if flip[t] {
            tri.swap(1, 2);
            flipped.push(t);
        }
    }
    Ok(OrientationFix {
        mesh: TriMesh::from_parts_unchecked(vertices, triangles, caps),
        flipped,
    })
}
