//! The ring generator for surfaces of revolution about `z` (used by the Janus sphere and the spheroid).
//!
//! The meridian `t -> (r(t), z(t))`, `t` in `[0, pi]` from the `+z` pole to the `-z` pole, is cut into rings
//! of constant `t`; an optional rim ring sits exactly at `t_rim` and the two sides of it are spaced
//! separately, so the rim is a ring of mesh edges. Ring positions follow a size field `h(s)` of the
//! meridian arc length `s`: `h = H` away from the rim and `h = min(H, h_rim + rate |s - s_rim|)` near it;
//! each side gets `n = max(1, round(int ds / h))` equal steps of `int ds / h`. Ring `k` carries
//! `N_k = max(3, round(2 pi r_k / h_k))` equally spaced points (`h_k` the local ring spacing, or the rim's
//! azimuthal spacing if that is larger: anisotropic rim layers), rotated half a
//! step against the previous ring (rim layers whose chords sag by more than 1.5 times their spacing copy
//! the previous ring's points instead); consecutive rings are zipped into triangles by the
//! shorter-diagonal rule
//! (monotone in azimuth, so every triangle is valid); a pole is a fan. Each band of triangles lies between
//! two rings, so no triangle crosses the rim. Triangles are counter-clockwise seen from outside.
//! Everything is a fixed sequence of floating-point operations: the same input gives the same mesh bit
//! for bit.
//!
//! The layout (ring positions and point counts, [`ring_layout`]) is made first, at a cost per ring, so
//! the exact triangle count `2 (V - 2)` is known before any point is placed; a meridian asking for
//! more rings than the caller's bound is refused before its rings are allocated.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`memory_limit::ring_mesh_counts_are_exact`;
//! `rim_is_exact_and_no_triangle_straddles_it`;
//! `anisotropic_rim_layers_are_thin_bands_along_the_rim`; `generation_is_deterministic`).

use crate::Cap;
use nalgebra::Point3;
use std::f64::consts::PI;

/// A ring whose chord sag exceeds this many times its distance to the previous ring copies that ring's
/// points (anisotropic rim layers only).
const THIN_SAG: f64 = 1.5;

/// Samples per meridian segment for the size-field integral.
const SAMPLES: usize = 4096;

/// A meridian curve: position and speed as functions of the parameter `t` in `[0, pi]`.
pub(crate) struct Meridian<'a> {
    /// `t -> (r, z)`; must give `r = 0` at `t = 0` and `t = pi`.
    pub point: &'a dyn Fn(f64) -> (f64, f64),
    /// `t -> |d(r, z)/dt|`.
    pub speed: &'a dyn Fn(f64) -> f64,
}

/// A rim ring: its parameter, its exact `(r, z)`, and the size field near it.
pub(crate) struct Rim {
    pub t: f64,
    pub r: f64,
    pub z: f64,
    /// Target edge length on the rim.
    pub h: f64,
    /// Growth of the target edge length per unit arc length away from the rim.
    pub rate: f64,
    /// Smallest azimuthal point spacing of a ring (0: isotropic, the ring spacing); above 0 the rings
    /// near the rim are thin bands, long along it.
    pub azimuthal: f64,
}

/// The generated rings: vertices, triangles and (with a rim) cap tags.
pub(crate) struct RingMesh {
    pub vertices: Vec<Point3<f64>>,
    pub triangles: Vec<[usize; 3]>,
    pub caps: Option<Vec<Cap>>,
}

/// Ring parameters of one meridian segment `[t0, t1]` and their arc lengths (offset by `s0`).
fn segment_rings(
    m: &Meridian,
    t0: f64,
    t1: f64,
    s0: f64,
    size: &dyn Fn(f64) -> f64,
    max_steps: usize,
) -> Result<Vec<(f64, f64)>, TooManyRings> {
    let dt = (t1 - t0) / SAMPLES as f64;
    let mut ts = Vec::with_capacity(SAMPLES + 1);
    let mut ss = Vec::with_capacity(SAMPLES + 1);
    let mut us = Vec::with_capacity(SAMPLES + 1);
    let (mut s, mut u) = (s0, 0.0);
    let mut prev_speed = (m.speed)(t0);
    let mut prev_inv_h = 1.0 / size(s0);
    for i in 0..=SAMPLES {
        let t = if i == SAMPLES { t1 } else { t0 + dt * i as f64 };
        if i > 0 {
            let sp = (m.speed)(t);
            let ds = 0.5 * (sp + prev_speed) * dt;
            let s_new = s + ds;
            let inv_h = 1.0 / size(s_new);
            u += 0.5 * (inv_h + prev_inv_h) * ds;
            s = s_new;
            prev_speed = sp;
            prev_inv_h = inv_h;
        }
        ts.push(t);
        ss.push(s);
        us.push(u);
    }
    let total = u;
    // `as` saturates: an unbounded integral gives usize::MAX steps, refused here.
    let n = (total.round() as usize).max(1);
    if n > max_steps {
        return Err(TooManyRings { steps: n });
    }
    let mut out = Vec::with_capacity(n + 1);
    out.push((t0, s0));
    let mut i = 0usize;
    for k in 1..n {
        let target = total * k as f64 / n as f64;
        while i + 1 < SAMPLES && us[i + 1] < target {
            i += 1;
        }
        let f = (target - us[i]) / (us[i + 1] - us[i]);
        out.push((
            ts[i] + f * (ts[i + 1] - ts[i]),
            ss[i] + f * (ss[i + 1] - ss[i]),
        ));
    }
    out.push((t1, s));
    Ok(out)
}

/// More ring steps along one meridian segment than the caller's bound: the number asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct TooManyRings {
    /// Ring steps the size field asks for (saturated at `usize::MAX`).
    pub steps: usize,
}

/// The rings of a ring mesh and their point counts, without the points: its cost is per ring, not
/// per triangle, so the exact triangle count is known before the mesh is built.
pub(crate) struct RingLayout {
    /// `(t, s)` of every ring, pole to pole.
    rings: Vec<(f64, f64)>,
    /// Index of the rim ring.
    rim_index: Option<usize>,
    /// Points of every ring (1 at the poles).
    counts: Vec<usize>,
    /// Whether the ring copies the previous ring's points (thin anisotropic rim layers).
    thin: Vec<bool>,
}

impl RingLayout {
    /// Triangles of the mesh: `2 (V - 2)` for the `V` vertices of a closed genus-0 ring mesh (every
    /// band between rings of `n_a` and `n_b` points has `n_a + n_b` triangles, a pole fan `n`).
    pub fn triangles(&self) -> u64 {
        let vertices: u64 = self.counts.iter().map(|&n| n as u64).sum();
        2 * vertices.saturating_sub(2)
    }
}

/// The ring layout with uniform target size `h` and an optional rim, or [`TooManyRings`] when a
/// meridian segment asks for more than `max_steps` ring steps (checked before the rings are
/// allocated).
pub(crate) fn ring_layout(
    m: &Meridian,
    h: f64,
    rim: Option<&Rim>,
    max_steps: usize,
) -> Result<RingLayout, TooManyRings> {
    // 1. Ring parameters from pole to pole.
    let mut rings: Vec<(f64, f64)> = Vec::new();
    let mut rim_index = None;
    match rim {
        Some(rim) => {
            let north_len = segment_rings(m, 0.0, rim.t, 0.0, &|_| 1.0, max_steps)?
                .last()
                .map_or(0.0, |r| r.1);
            let size = |s: f64| h.min(rim.h + rim.rate * (s - north_len).abs());
            let north = segment_rings(m, 0.0, rim.t, 0.0, &size, max_steps)?;
            let s_rim = north.last().map_or(0.0, |r| r.1);
            let south = segment_rings(m, rim.t, PI, s_rim, &size, max_steps)?;
            rings.extend_from_slice(&north);
            rim_index = Some(rings.len() - 1);
            rings.extend(south.into_iter().skip(1));
        }
        None => rings = segment_rings(m, 0.0, PI, 0.0, &|_| h, max_steps)?,
    }
    let nr = rings.len();

    // 2. Points per ring.
    let mut counts = Vec::with_capacity(nr);
    let mut thin_rings = Vec::with_capacity(nr);
    let mut prev_n = 1usize;
    for k in 0..nr {
        if k == 0 || k == nr - 1 {
            counts.push(1);
            thin_rings.push(false);
            prev_n = 1;
            continue;
        }
        let r = ring_point(m, rim, rim_index, &rings, k).0;
        let hloc = (0.5 * (rings[k + 1].1 - rings[k - 1].1)).max(rim.map_or(0.0, |r| r.azimuthal));
        let mut n = ((2.0 * PI * r / hloc).round() as usize).max(3);
        // Thin rim layers keep the previous ring's points (same count, same azimuths) where a
        // half-step rotation or a change of count would tilt the flat triangles too far: their chords
        // sag by r (1 - cos(pi / n)), which on a small rim exceeds the layer thickness and folds the
        // flat mesh. (Where it does not, the rotated, isosceles layers give the better fields:
        // docs/fields.md.)
        let sag = r * (1.0 - (PI / n as f64).cos());
        let thin = rim.is_some_and(|r| r.azimuthal > 0.0)
            && prev_n > 1
            && sag > THIN_SAG * (rings[k].1 - rings[k - 1].1);
        if thin {
            n = prev_n;
        }
        counts.push(n);
        thin_rings.push(thin);
        prev_n = n;
    }
    Ok(RingLayout {
        rings,
        rim_index,
        counts,
        thin: thin_rings,
    })
}

/// `(r, z)` of ring `k`: the rim's exact values on the rim ring, else the meridian's.
fn ring_point(
    m: &Meridian,
    rim: Option<&Rim>,
    rim_index: Option<usize>,
    rings: &[(f64, f64)],
    k: usize,
) -> (f64, f64) {
    match (rim, rim_index) {
        (Some(rim), Some(ri)) if ri == k => (rim.r, rim.z),
        _ => (m.point)(rings[k].0),
    }
}

/// Generate the ring mesh of `layout` (made by [`ring_layout`] with the same meridian and rim).
pub(crate) fn ring_mesh(m: &Meridian, rim: Option<&Rim>, layout: &RingLayout) -> RingMesh {
    let RingLayout {
        rings,
        rim_index,
        counts,
        thin,
    } = layout;
    let (rim_index, nr) = (*rim_index, rings.len());

    // 2. Vertex positions.
    let mut vertices = Vec::with_capacity(counts.iter().sum());
    let mut ring_start = Vec::with_capacity(nr);
    let mut ring_count = Vec::with_capacity(nr);
    let mut phase = 0.0f64;
    let mut prev_n = 1usize;
    for k in 0..nr {
        let (r, z) = ring_point(m, rim, rim_index, rings, k);
        ring_start.push(vertices.len());
        if k == 0 || k == nr - 1 {
            vertices.push(Point3::new(0.0, 0.0, z));
            ring_count.push(1);
            prev_n = 1;
            continue;
        }
        let n = counts[k];
        if !thin[k] {
            phase += PI / n.max(prev_n) as f64;
        }
        for j in 0..n {
            let phi = phase + 2.0 * PI * j as f64 / n as f64;
            vertices.push(Point3::new(r * phi.cos(), r * phi.sin(), z));
        }
        ring_count.push(n);
        prev_n = n;
    }

    // 3. Zip consecutive rings.
    let mut triangles = Vec::with_capacity(usize::try_from(layout.triangles()).unwrap_or(0));
    let mut caps = Vec::new();
    for k in 0..nr - 1 {
        let cap = match rim_index {
            Some(ri) if k < ri => Cap::Emitting,
            _ => Cap::Absorbing,
        };
        let before = triangles.len();
        zip(
            &vertices,
            (ring_start[k], ring_count[k]),
            (ring_start[k + 1], ring_count[k + 1]),
            &mut triangles,
        );
        caps.resize(caps.len() + triangles.len() - before, cap);
    }
    // 4. Outward orientation (the surface is star-shaped about the origin).
    for tri in &mut triangles {
        let [a, b, c] = tri.map(|i| vertices[i].coords);
        if (b - a).cross(&(c - a)).dot(&(a + b + c)) < 0.0 {
            tri.swap(1, 2);
        }
    }
    RingMesh {
        vertices,
        triangles,
        caps: rim_index.map(|_| caps),
    }
}

/// Triangulate the band between ring A and ring B (`(start, count)` each; a count of 1 is a pole).
fn zip(v: &[Point3<f64>], a: (usize, usize), b: (usize, usize), out: &mut Vec<[usize; 3]>) {
    let (sa, na) = a;
    let (sb, nb) = b;
    if na == 1 {
        for j in 0..nb {
            out.push([sa, sb + j, sb + (j + 1) % nb]);
        }
        return;
    }
    if nb == 1 {
        for i in 0..na {
            out.push([sa + i, sa + (i + 1) % na, sb]);
        }
        return;
    }
    // Start B at the point nearest to A's first point.
    let pa0 = v[sa];
    let j0 = (0..nb)
        .min_by(|&x, &y| {
            let dx = (v[sb + x] - pa0).norm();
            let dy = (v[sb + y] - pa0).norm();
            dx.total_cmp(&dy)
        })
        .unwrap_or(0);
    let ia = |i: usize| sa + i % na;
    let ib = |j: usize| sb + (j0 + j) % nb;
    let (mut i, mut j) = (0usize, 0usize);
    while i < na || j < nb {
        let advance_a = if i == na {
            false
        } else if j == nb {
            true
        } else {
            let d_a = (v[ia(i + 1)] - v[ib(j)]).norm();
            let d_b = (v[ia(i)] - v[ib(j + 1)]).norm();
            d_a <= d_b
        };
        if advance_a {
            out.push([ia(i), ia(i + 1), ib(j)]);
            i += 1;
        } else {
            out.push([ia(i), ib(j + 1), ib(j)]);
            j += 1;
        }
    }
}
