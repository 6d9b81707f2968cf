//! Local refinement around a surface point (near-contact scenes), by red-green refinement.
//!
//! Round `r = 0, 1, ..., levels - 1` splits every triangle with a vertex or centroid within
//! `radius / 2^r` of `center` (and the triangle nearest to it) into four at its edge midpoints ("red");
//! a neighbour with one split edge is bisected ("green"), one with two or more is split red. Green
//! triangles and their descendants are always split red, never bisected again, so angles are at worst
//! halved once. New vertices are placed on the exact [`Shape`] by [`Shape::midpoint`] (on a Janus sphere a
//! node between two rim vertices stays on the rim, and no node crosses to the other cap). Orientation
//! (outward) and cap tags are inherited. Deterministic.

use crate::{MeshError, Shape, TriMesh};
use nalgebra::Point3;
use std::collections::HashMap;

/// Options for [`refine_near_point`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineOptions {
    /// The point to refine around (usually on the surface).
    pub center: Point3<f64>,
    /// Radius of the first round; halved every round.
    pub radius: f64,
    /// Number of rounds: the edge length near `center` shrinks by `2^levels`.
    pub levels: u32,
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            center: Point3::new(0.0, 0.0, 1.0),
            radius: 0.5,
            levels: 2,
        }
    }
}

/// Refine `mesh` around `opts.center` (see the module doc).
pub fn refine_near_point(
    mesh: &TriMesh,
    shape: &Shape,
    opts: &RefineOptions,
) -> Result<TriMesh, MeshError> {
    if !(opts.radius.is_finite() && opts.radius > 0.0) {
        return Err(MeshError::InvalidOption {
            name: "radius",
            value: opts.radius,
            reason: "refinement radius must be positive and finite",
        });
    }
    if opts.levels > 12 || opts.center.coords.iter().any(|c| !c.is_finite()) {
        return Err(MeshError::InvalidOption {
            name: "levels",
            value: f64::from(opts.levels),
            reason: "at most 12 rounds, around a finite centre",
        });
    }
    let (mut v, mut t, caps) = mesh.clone().into_parts();
    let mut caps = caps;
    let mut green = vec![false; t.len()];
    for round in 0..opts.levels {
        let radius = opts.radius / f64::from(1u32 << round);
        let (nv, nt, ncaps, ngreen) =
            refine_round(&v, &t, caps.as_deref(), &green, shape, opts, radius)?;
        v = nv;
        t = nt;
        caps = ncaps;
        green = ngreen;
    }
    let m = TriMesh::new(v, t)?;
    match caps {
        Some(c) => m.with_caps(c),
        None => Ok(m),
    }
}

type Round = (
    Vec<Point3<f64>>,
    Vec<[usize; 3]>,
    Option<Vec<crate::Cap>>,
    Vec<bool>,
);

fn refine_round(
    v: &[Point3<f64>],
    t: &[[usize; 3]],
    caps: Option<&[crate::Cap]>,
    green: &[bool],
    shape: &Shape,
    opts: &RefineOptions,
    radius: f64,
) -> Result<Round, MeshError> {
    let pt = |i: usize| -> Result<Point3<f64>, MeshError> {
        v.get(i).copied().ok_or(MeshError::IndexOutOfRange {
            triangle: 0,
            index: i,
            vertices: v.len(),
        })
    };
    let key = |i: usize, j: usize| (i.min(j), i.max(j));
    let mut split: HashMap<(usize, usize), usize> = HashMap::new();
    // Mark.
    let mut nearest = (f64::INFINITY, usize::MAX);
    for (k, tri) in t.iter().enumerate() {
        let p = [pt(tri[0])?, pt(tri[1])?, pt(tri[2])?];
        let c = Point3::from((p[0].coords + p[1].coords + p[2].coords) / 3.0);
        let dc = (c - opts.center).norm();
        if dc < nearest.0 {
            nearest = (dc, k);
        }
        let hit = dc <= radius || p.iter().any(|q| (q - opts.center).norm() <= radius);
        if hit {
            for e in 0..3 {
                split.insert(key(tri[e], tri[(e + 1) % 3]), usize::MAX);
            }
        }
    }
    if let Some(tri) = t.get(nearest.1) {
        for e in 0..3 {
            split.insert(key(tri[e], tri[(e + 1) % 3]), usize::MAX);
        }
    }
    // Closure.
    loop {
        let mut changed = false;
        for (k, tri) in t.iter().enumerate() {
            let n = (0..3)
                .filter(|&e| split.contains_key(&key(tri[e], tri[(e + 1) % 3])))
                .count();
            let is_green = green.get(k).copied().unwrap_or(false);
            if n == 3 || n == 0 || (n == 1 && !is_green) {
                continue;
            }
            for e in 0..3 {
                split.insert(key(tri[e], tri[(e + 1) % 3]), usize::MAX);
            }
            changed = true;
        }
        if !changed {
            break;
        }
    }
    // Build.
    let mut nv = v.to_vec();
    let mut nt = Vec::with_capacity(t.len() * 2);
    let mut ncaps = caps.map(|_| Vec::with_capacity(t.len() * 2));
    let mut ngreen = Vec::with_capacity(t.len() * 2);
    for (k, tri) in t.iter().enumerate() {
        let mut mids = [usize::MAX; 3];
        for e in 0..3 {
            let kk = key(tri[e], tri[(e + 1) % 3]);
            if let Some(slot) = split.get_mut(&kk) {
                if *slot == usize::MAX {
                    nv.push(shape.midpoint(&pt(kk.0)?, &pt(kk.1)?));
                    *slot = nv.len() - 1;
                }
                mids[e] = *slot;
            }
        }
        let n = mids.iter().filter(|&&m| m != usize::MAX).count();
        let is_green = green.get(k).copied().unwrap_or(false);
        let children: Vec<([usize; 3], bool)> = match n {
            3 => {
                let [a, b, c] = *tri;
                let [ab, bc, ca] = mids;
                vec![
                    ([a, ab, ca], is_green),
                    ([ab, b, bc], is_green),
                    ([ca, bc, c], is_green),
                    ([ab, bc, ca], is_green),
                ]
            }
            1 => {
                let e = mids.iter().position(|&m| m != usize::MAX).unwrap_or(0);
                let (a, b, c) = (tri[e], tri[(e + 1) % 3], tri[(e + 2) % 3]);
                let m = mids[e];
                vec![([a, m, c], true), ([m, b, c], true)]
            }
            _ => vec![(*tri, is_green)],
        };
        for (child, g) in children {
            nt.push(child);
            ngreen.push(g);
            if let (Some(nc), Some(c)) = (ncaps.as_mut(), caps.and_then(|c| c.get(k))) {
                nc.push(*c);
            }
        }
    }
    Ok((nv, nt, ncaps, ngreen))
}
