//! Edge uses, connected components and orientation propagation (shared by validation and
//! [`crate::fix_orientation`]).
//!
//! An edge `[i, j]` (`i < j`) is *used* by a triangle that has `i` and `j` as consecutive corners; the use is
//! *forward* when the triangle traverses `i -> j`. On a consistently oriented manifold each interior edge
//! has one forward and one backward use.
//!
//! The *fans* of a vertex `v` are the connected components of its link: the graph on `v`'s neighbours
//! whose edges are the opposite sides `[a, b]` of the triangles `(v, a, b)`. On a manifold the link is
//! one cycle (one path on an open boundary); two surfaces touching at `v` give two or more fans.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`open_surface`; `non_manifold_edge`; `one_flipped_triangle`;
//! `two_components`; `non_manifold_vertex::two_spheres_touching_at_one_vertex`).

use std::collections::BTreeMap;

/// One use of an edge: the triangle and whether it traverses the edge from the smaller index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct EdgeUse {
    pub triangle: usize,
    pub forward: bool,
}

/// Edge uses of the triangles whose `include` flag is set, keyed by sorted edge (deterministic order).
pub(crate) fn edge_uses(
    triangles: &[[usize; 3]],
    include: &[bool],
) -> BTreeMap<[usize; 2], Vec<EdgeUse>> {
    let mut map: BTreeMap<[usize; 2], Vec<EdgeUse>> = BTreeMap::new();
    for (t, tri) in triangles.iter().enumerate() {
        if !include.get(t).copied().unwrap_or(false) {
            continue;
        }
        for k in 0..3 {
            let (i, j) = (tri[k], tri[(k + 1) % 3]);
            if i == j {
                continue;
            }
            map.entry([i.min(j), i.max(j)]).or_default().push(EdgeUse {
                triangle: t,
                forward: i < j,
            });
        }
    }
    map
}

/// Union-find over vertices; returns, for each included triangle, a component id `0..count`
/// (numbered in order of the first triangle), and the count. Excluded triangles get `None`.
pub(crate) fn components(
    num_vertices: usize,
    triangles: &[[usize; 3]],
    include: &[bool],
) -> (Vec<Option<usize>>, usize) {
    let mut parent: Vec<usize> = (0..num_vertices).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for (t, tri) in triangles.iter().enumerate() {
        if !include.get(t).copied().unwrap_or(false) || tri.iter().any(|&v| v >= num_vertices) {
            continue;
        }
        let r0 = find(&mut parent, tri[0]);
        for &v in &tri[1..] {
            let r = find(&mut parent, v);
            if r != r0 {
                parent[r] = r0;
            }
        }
    }
    let mut id_of_root = vec![usize::MAX; num_vertices];
    let mut comp = vec![None; triangles.len()];
    let mut count = 0;
    for (t, tri) in triangles.iter().enumerate() {
        if !include.get(t).copied().unwrap_or(false) || tri.iter().any(|&v| v >= num_vertices) {
            continue;
        }
        let r = find(&mut parent, tri[0]);
        if id_of_root[r] == usize::MAX {
            id_of_root[r] = count;
            count += 1;
        }
        comp[t] = Some(id_of_root[r]);
    }
    (comp, count)
}

/// Result of propagating orientation across manifold edges.
pub(crate) struct Orientation {
    /// `true` where the triangle must be flipped to agree with its component's seed triangle.
    pub flip: Vec<bool>,
    /// Edges where the propagation met itself with the wrong sign (the surface is not orientable).
    pub conflicts: Vec<[usize; 2]>,
}

/// Propagate orientation from the first triangle of each edge-connected patch across edges with exactly
/// two uses (breadth first, deterministic).
pub(crate) fn propagate_orientation(
    num_triangles: usize,
    uses: &BTreeMap<[usize; 2], Vec<EdgeUse>>,
    include: &[bool],
) -> Orientation {
    // Neighbours across manifold edges: (other triangle, same_direction, edge).
    let mut nbrs: Vec<Vec<(usize, bool, [usize; 2])>> = vec![Vec::new(); num_triangles];
    for (edge, list) in uses {
        if let [u, w] = list.as_slice() {
            if u.triangle == w.triangle {
                continue;
            }
            let same = u.forward == w.forward;
            if let Some(n) = nbrs.get_mut(u.triangle) {
                n.push((w.triangle, same, *edge));
            }
            if let Some(n) = nbrs.get_mut(w.triangle) {
                n.push((u.triangle, same, *edge));
            }
        }
    }
    let mut flip = vec![false; num_triangles];
    let mut seen = vec![false; num_triangles];
    let mut conflicts = Vec::new();
    let mut queue = std::collections::VecDeque::new();
    for seed in 0..num_triangles {
        if seen[seed] || !include.get(seed).copied().unwrap_or(false) {
            continue;
        }
        seen[seed] = true;
        queue.push_back(seed);
        while let Some(t) = queue.pop_front() {
            for &(n, same, edge) in &nbrs[t] {
                // Two triangles traversing the shared edge the same way disagree in orientation.
                let want = flip[t] ^ same;
                if !seen[n] {
                    seen[n] = true;
                    flip[n] = want;
                    queue.push_back(n);
                } else if flip[n] != want && t < n {
                    conflicts.push(edge);
                }
            }
        }
    }
    Orientation { flip, conflicts }
}

/// The vertices of the included triangles with more than one fan (see the module doc), each with its
/// number of fans, in increasing vertex order.
pub(crate) fn vertex_fans(
    num_vertices: usize,
    triangles: &[[usize; 3]],
    include: &[bool],
) -> Vec<(usize, usize)> {
    // Incident triangles of each vertex.
    let mut incident: Vec<Vec<usize>> = vec![Vec::new(); num_vertices];
    for (t, tri) in triangles.iter().enumerate() {
        if !include.get(t).copied().unwrap_or(false) || tri.iter().any(|&v| v >= num_vertices) {
            continue;
        }
        for &v in tri {
            if incident[v].last() != Some(&t) {
                incident[v].push(t);
            }
        }
    }
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    let mut out = Vec::new();
    let mut local: Vec<usize> = Vec::new();
    for (v, list) in incident.iter().enumerate() {
        if list.len() < 2 {
            continue;
        }
        // The link's vertices (v's neighbours), numbered locally.
        local.clear();
        for &t in list {
            local.extend(triangles[t].iter().copied().filter(|&u| u != v));
        }
        local.sort_unstable();
        local.dedup();
        let id = |u: usize| local.binary_search(&u).unwrap_or(0);
        let mut parent: Vec<usize> = (0..local.len()).collect();
        for &t in list {
            let mut others = triangles[t].iter().copied().filter(|&u| u != v);
            if let (Some(a), Some(b)) = (others.next(), others.next()) {
                let (ra, rb) = (find(&mut parent, id(a)), find(&mut parent, id(b)));
                if ra != rb {
                    parent[ra] = rb;
                }
            }
        }
        let fans = (0..local.len())
            .filter(|&i| find(&mut parent, i) == i)
            .count();
        if fans > 1 {
            out.push((v, fans));
        }
    }
    out
}
