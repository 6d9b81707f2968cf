//! A Neumann-data jump along a closed edge loop of the mesh (a "rim"), and the subtraction of its known
//! singular part from the exterior Neumann solve.
//!
//! When the Neumann datum `g = du/dn` jumps by `jump = g_+ - g_-` across a smooth curve of a smooth
//! surface, the exterior solution is not smooth there. With `sigma` the signed surface distance from the
//! curve (positive on the `+` side) its trace is
//!
//!   `u = (jump / pi) [sigma ln|sigma| + (kappa_g / 4) sigma^2 ln|sigma|] + (piecewise smooth) +
//!   O(sigma^3 ln|sigma|)`,
//!
//! where `kappa_g` is the curve's geodesic curvature, positive when the curve bends toward the `+` side
//! (so that the parallel curves shorten toward `+`: `d ln(length) / d sigma = -kappa_g`). Derivation (on
//! the sphere, where `K = -V/2` makes `u = -2 V g - V u` exact): the single layer of a step, integrated
//! along the parallel curves, has the kernel `-(1 / 2 pi) ln|sigma - sigma'| (1 - kappa_g (sigma' -
//! sigma) / 2)` (the complete elliptic integral `K(m) ~ ln(4 / k')` of a ring, to first order in the
//! distance); `int_0 ln|sigma - s| ds` has the singular part `sigma ln|sigma|` and `int_0 s ln|sigma -
//! s| ds` the part `sigma^2 ln|sigma| / 2`, so `-2 V (jump H)` has `(jump / pi)[sigma ln|sigma| -
//! (kappa_g / 2)(sigma^2 / 2 - sigma^2) ln|sigma|]`, i.e. the two terms above. `V` of the odd term `sigma
//! ln|sigma|` is `sigma^2 sgn(sigma)` plus smooth (Fourier symbols `|k|^-1` times `sgn(k) k^-2`), piecewise
//! polynomial on a mesh that conforms to the curve, so it adds no logarithm. On a general surface the
//! normal curvatures may add further `sigma^2 ln|sigma|` terms; this module does not model them.
//!
//! [`RimSingular`] is `S = (jump / pi) [sigma ln|sigma| + (kappa_g / 4) sigma^2 ln|sigma|] c(sigma)`,
//! with `c = (1 - (sigma / radius)^2)^3` an even polynomial cutoff (0 beyond `radius`, one radius per
//! side). The exterior
//! Neumann problem is then solved for `w = u - S` ([`crate::ExteriorNeumann::solve_with_known`]): the
//! equation `(1 + K1) w - K w = -V g - [(1 + K1) S - K S]` at the nodes. With the assembled matrix `A`
//! acting on the nodal values of `S` (exact for the P2 interpolant `I_h S`), the known part's residual
//! is `A S_h - (K (S - I_h S))(x_i)`, and only `E = S - I_h S`, which vanishes at every node, needs
//! new quadrature ([`RimSubtraction`]): on the elements with an edge on the rim the reference triangle
//! is collapsed onto the vertex opposite that edge and split geometrically toward the edge (ratio
//! [`STRIP_RATIO`], [`STRIPS`] strips, Gauss-Legendre in each); elements touching the rim at a corner
//! are collapsed onto that corner and split toward it; the rest of the cutoff's support takes the 7-point
//! rule on a twice 1-to-4 subdivided element.
//!
//! The rim curve ([`RimCurve`]) is the discrete surface's own edge loop: each segment is an element
//! edge mapped by its element (so on the exact-sphere geometry the projected edge), the nearest point by
//! Newton's method, `sigma` the signed chord to it (it differs from the geodesic distance at
//! `O(sigma^3)`, beyond the expansion), `kappa_g` from the circle through each rim node and its two
//! neighbours (exact on a circle), interpolated quadratically along a segment.
//!
//! Tested by: this module's tests (the cutoff, the profile's derivative, the curve of a sphere's
//! latitude: `sigma`, conormal, `kappa_g`); `crates/bem/tests/bem/rim.rs` (the graded rule's cap
//! moments of `S` against an independent polar-angle quadrature on random Janus spheres; typed errors);
//! `crates/particle/tests/rim/mod.rs` (the subtraction on the free Janus sphere against the Legendre
//! series, with tolerances the plain mesh misses by 10 to 100 times).

use crate::error::BemError;
use crate::quadrature::{gauss_legendre_unit, triangle_degree5};
use crate::space::BoundarySpace;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};
use std::f64::consts::PI;

/// Ratio of consecutive strips of the graded rule toward the rim.
pub const STRIP_RATIO: f64 = 0.2;
/// Number of strips of the graded rule (the last reaches `STRIP_RATIO^STRIPS` of the element).
pub const STRIPS: usize = 12;
/// Gauss points along the rim in each strip.
const ALONG: usize = 8;
/// Gauss points across the rim in each strip.
const ACROSS: usize = 6;

/// One segment of the rim: an element edge, mapped by the element.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    element: usize,
    /// Reference coordinates of the edge's start and end.
    ref_a: [f64; 2],
    ref_b: [f64; 2],
    /// Global nodes at the start, middle (P2; the start for P1) and end.
    dofs: [usize; 3],
    /// `+1` if `n x t` points into the `+` side.
    side: f64,
}

/// Where a point lies relative to the rim.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RimLocation {
    /// Signed distance (positive on the `+` side).
    pub sigma: f64,
    /// The nearest rim point.
    pub point: Vector3<f64>,
    /// Unit tangent of the rim there.
    pub tangent: Vector3<f64>,
    /// Unit conormal there: tangent to the surface, normal to the rim, into the `+` side.
    pub conormal: Vector3<f64>,
    /// Geodesic curvature there (positive when the rim bends toward the `+` side).
    pub kappa_g: f64,
}

/// A closed edge loop of a [`BoundarySpace`] between the elements of one group (the `+` side) and the
/// others.
#[derive(Debug, Clone)]
pub struct RimCurve {
    segments: Vec<Segment>,
    /// Per segment: `kappa_g` at its start, middle and end nodes.
    kappa: Vec<[f64; 3]>,
    /// Sample points per segment for the nearest-segment search.
    samples: Vec<[Vector3<f64>; 5]>,
    corner_dofs: HashSet<usize>,
    edges: HashSet<(usize, usize)>,
}

fn sorted(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

/// Curvature vector of the circle through `a`, `b`, `c`, at `b` (zero for collinear points).
fn circle_curvature(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>) -> Vector3<f64> {
    let u = a - b;
    let v = c - b;
    let w = u.cross(&v);
    let w2 = w.norm_squared();
    if w2 == 0.0 {
        return Vector3::zeros();
    }
    let off = (v * u.norm_squared() - u * v.norm_squared()).cross(&w) / (2.0 * w2);
    off / off.norm_squared()
}

impl RimCurve {
    /// The loop of element edges shared by an element of group `plus` and an element of another group.
    /// Errors ([`BemError::InvalidOption`]) when there is no such edge or the edges do not form one
    /// closed loop.
    pub fn between_groups(space: &BoundarySpace, plus: usize) -> Result<Self, BemError> {
        let nn = space.order().nodes();
        let local: [(usize, usize, usize); 3] = [(0, 1, 3), (1, 2, 4), (2, 0, 5)];
        // Every corner pair of the other groups' elements.
        let mut other = HashSet::new();
        for (e, el) in space.elements().iter().enumerate() {
            if space.groups()[e] != plus {
                for &(a, b, _) in &local {
                    other.insert(sorted(el[a], el[b]));
                }
            }
        }
        let mut segs = Vec::new();
        for (e, el) in space.elements().iter().enumerate() {
            if space.groups()[e] != plus {
                continue;
            }
            for &(a, b, m) in &local {
                if other.contains(&sorted(el[a], el[b])) {
                    let mid = if nn == 6 { el[m] } else { el[a] };
                    let ra = space.order().node_ref(a);
                    let rb = space.order().node_ref(b);
                    segs.push(Segment {
                        element: e,
                        ref_a: ra,
                        ref_b: rb,
                        dofs: [el[a], mid, el[b]],
                        side: 1.0,
                    });
                }
            }
        }
        if segs.len() < 3 {
            return Err(BemError::InvalidOption {
                name: "rim edges",
                value: segs.len() as f64,
                reason: "the group boundary needs at least 3 element edges",
            });
        }
        // Chain into one loop (each corner on exactly two segments).
        let mut by_start: HashMap<usize, usize> = HashMap::new();
        for (i, s) in segs.iter().enumerate() {
            if by_start.insert(s.dofs[0], i).is_some() {
                return Err(BemError::InvalidOption {
                    name: "rim corner",
                    value: s.dofs[0] as f64,
                    reason: "the group boundary is not a simple closed loop",
                });
            }
        }
        let mut order = Vec::with_capacity(segs.len());
        let mut cur = 0usize;
        for _ in 0..segs.len() {
            order.push(cur);
            let end = segs[cur].dofs[2];
            match by_start.get(&end) {
                Some(&next) => cur = next,
                None => {
                    return Err(BemError::InvalidOption {
                        name: "rim corner",
                        value: end as f64,
                        reason: "the group boundary is not closed",
                    })
                }
            }
        }
        if cur != 0 || order.iter().collect::<HashSet<_>>().len() != segs.len() {
            return Err(BemError::InvalidOption {
                name: "rim loops",
                value: segs.len() as f64,
                reason: "the group boundary is not one closed loop",
            });
        }
        let mut segments: Vec<Segment> = order.iter().map(|&i| segs[i]).collect();
        let mut curve = Self {
            segments: Vec::new(),
            kappa: Vec::new(),
            samples: Vec::new(),
            corner_dofs: segments.iter().map(|s| s.dofs[0]).collect(),
            edges: segments
                .iter()
                .map(|s| sorted(s.dofs[0], s.dofs[2]))
                .collect(),
        };
        // Side: the element's third corner relative to the edge.
        for s in &mut segments {
            let el = &space.prepared()[s.element];
            let apex_ref = [1.0 - s.ref_a[0] - s.ref_b[0], 1.0 - s.ref_a[1] - s.ref_b[1]];
            let apex = el.geom.map(apex_ref[0], apex_ref[1]).x;
            let (p, t, n) = Self::eval_segment(space, s, 0.5);
            s.side = if (apex - p).dot(&n.cross(&t)) >= 0.0 {
                1.0
            } else {
                -1.0
            };
        }
        // kappa_g at the nodes: circle through the neighbouring nodes (P2: half-edge spacing).
        let nodes = space.nodes();
        let seq: Vec<usize> = if nn == 6 {
            segments
                .iter()
                .flat_map(|s| [s.dofs[0], s.dofs[1]])
                .collect()
        } else {
            segments.iter().map(|s| s.dofs[0]).collect()
        };
        let m = seq.len();
        let mut kseq = vec![0.0; m];
        let normals = space.node_normals();
        for k in 0..m {
            let (a, b, c) = (seq[(k + m - 1) % m], seq[k], seq[(k + 1) % m]);
            let kv = circle_curvature(&nodes[a].coords, &nodes[b].coords, &nodes[c].coords);
            let t = (nodes[c] - nodes[a]).normalize();
            let seg = if nn == 6 { k / 2 } else { k };
            let conormal = normals[b].cross(&t) * segments[seg].side;
            kseq[k] = kv.dot(&conormal);
        }
        for (i, _) in segments.iter().enumerate() {
            let kv = if nn == 6 {
                [kseq[2 * i], kseq[2 * i + 1], kseq[(2 * i + 2) % m]]
            } else {
                let (a, b) = (kseq[i], kseq[(i + 1) % m]);
                [a, 0.5 * (a + b), b]
            };
            curve.kappa.push(kv);
        }
        for s in &segments {
            let mut smp = [Vector3::zeros(); 5];
            for (j, p) in smp.iter_mut().enumerate() {
                *p = Self::eval_segment(space, s, j as f64 / 4.0).0;
            }
            curve.samples.push(smp);
        }
        curve.segments = segments;
        Ok(curve)
    }

    /// Point, derivative (in the segment parameter) and unit surface normal at `s` in `[0, 1]`.
    fn eval_segment(
        space: &BoundarySpace,
        seg: &Segment,
        s: f64,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let r = [
            seg.ref_a[0] + s * (seg.ref_b[0] - seg.ref_a[0]),
            seg.ref_a[1] + s * (seg.ref_b[1] - seg.ref_a[1]),
        ];
        let m = space.prepared()[seg.element].geom.map(r[0], r[1]);
        let d = m.t_xi * (seg.ref_b[0] - seg.ref_a[0]) + m.t_eta * (seg.ref_b[1] - seg.ref_a[1]);
        (m.x, d, m.normal())
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.segments.len()
    }
    /// Whether the loop has no segments (never, for a constructed curve).
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }
    /// Whether global node `dof` is a corner of the loop.
    pub fn has_corner(&self, dof: usize) -> bool {
        self.corner_dofs.contains(&dof)
    }
    /// Whether the corners `a`, `b` span a segment of the loop.
    pub fn has_edge(&self, a: usize, b: usize) -> bool {
        self.edges.contains(&sorted(a, b))
    }

    /// The nearest rim point to `x` and the signed distance (module doc).
    pub fn locate(&self, space: &BoundarySpace, x: &Vector3<f64>) -> RimLocation {
        // The two segments with the nearest samples, then Newton on each.
        let mut best = [(f64::INFINITY, 0usize, 0.0f64); 2];
        for (i, smp) in self.samples.iter().enumerate() {
            for (j, p) in smp.iter().enumerate() {
                let d = (p - x).norm_squared();
                if d < best[0].0 {
                    if best[0].1 != i {
                        best[1] = best[0];
                    }
                    best[0] = (d, i, j as f64 / 4.0);
                } else if d < best[1].0 && best[0].1 != i {
                    best[1] = (d, i, j as f64 / 4.0);
                }
            }
        }
        let mut out: Option<(f64, usize, f64)> = None;
        for &(d0, i, s0) in &best {
            if !d0.is_finite() {
                continue;
            }
            let seg = &self.segments[i];
            let mut s = s0;
            let h = 1e-5;
            for _ in 0..12 {
                let (p, d, _) = Self::eval_segment(space, seg, s);
                let (_, dp, _) = Self::eval_segment(space, seg, (s + h).min(1.0));
                let (_, dm, _) = Self::eval_segment(space, seg, (s - h).max(0.0));
                let dd = (dp - dm) / ((s + h).min(1.0) - (s - h).max(0.0));
                let f = (p - x).dot(&d);
                let fp = d.norm_squared() + (p - x).dot(&dd);
                let step = if fp > 0.0 {
                    f / fp
                } else {
                    f / d.norm_squared()
                };
                let sn = (s - step).clamp(0.0, 1.0);
                let done = (sn - s).abs() < 1e-14;
                s = sn;
                if done {
                    break;
                }
            }
            let dist = (Self::eval_segment(space, seg, s).0 - x).norm_squared();
            if out.is_none_or(|o| dist < o.0) {
                out = Some((dist, i, s));
            }
        }
        let (_, i, s) = out.unwrap_or((0.0, 0, 0.0));
        let seg = &self.segments[i];
        let (p, d, n) = Self::eval_segment(space, seg, s);
        let t = d.normalize();
        let conormal = n.cross(&t) * seg.side;
        let off = x - p;
        let sign = if off.dot(&conormal) >= 0.0 { 1.0 } else { -1.0 };
        let k = self.kappa[i];
        // Quadratic interpolation through s = 0, 1/2, 1.
        let kappa_g = k[0] * (1.0 - s) * (1.0 - 2.0 * s)
            + k[1] * 4.0 * s * (1.0 - s)
            + k[2] * s * (2.0 * s - 1.0);
        RimLocation {
            sigma: sign * off.norm(),
            point: p,
            tangent: t,
            conormal,
            kappa_g,
        }
    }
}

/// The cutoff `c = (1 - (sigma/radius)^2)^3` for `|sigma| < radius`, 0 beyond: a polynomial in
/// `sigma^2` (so `S c` adds only `sigma^3 ln|sigma|` and higher to the expansion), C2 at `radius`, with
/// derivatives `O(radius^-k)` and no steeper; value and derivative in `sigma`.
pub fn cutoff(sigma: f64, radius: f64) -> (f64, f64) {
    let t = sigma / radius;
    let q = 1.0 - t * t;
    if q <= 0.0 {
        return (0.0, 0.0);
    }
    (q * q * q, -6.0 * t * q * q / radius)
}

/// The profile `f = (jump/pi) [sigma ln|sigma| + (kappa/4) sigma^2 ln|sigma|]` and `df/dsigma`
/// (`f = 0` at `sigma = 0`, where the derivative's `ln|sigma|` diverges: it is evaluated at `|sigma| =
/// 1e-12` there, so it stays finite).
pub fn profile(sigma: f64, kappa: f64, jump: f64) -> (f64, f64) {
    let l = sigma.abs().max(1e-12).ln();
    let f = sigma * l + 0.25 * kappa * sigma * sigma * l;
    let df = l + 1.0 + 0.25 * kappa * (2.0 * sigma * l + sigma);
    (jump / PI * f, jump / PI * df)
}

/// The known singular part `S` of a Neumann jump along a rim (module doc).
#[derive(Debug, Clone)]
pub struct RimSingular {
    curve: RimCurve,
    jump: f64,
    /// Cutoff radius on the `-` and on the `+` side.
    radius: [f64; 2],
}

impl RimSingular {
    /// `S` for the jump `jump = g_+ - g_-` across `curve`, cut off beyond `radius = [minus, plus]`
    /// from it on each side (each below the distance at which the nearest rim point stops being
    /// unique, e.g. below that side's width; the wider the cutoff the gentler `w = u - S`). Errors on a
    /// non-finite jump or a radius not positive and finite.
    pub fn new(curve: RimCurve, jump: f64, radius: [f64; 2]) -> Result<Self, BemError> {
        if !jump.is_finite() {
            return Err(BemError::InvalidOption {
                name: "jump",
                value: jump,
                reason: "the Neumann jump must be finite",
            });
        }
        if let Some(&r) = radius.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
            return Err(BemError::InvalidOption {
                name: "radius",
                value: r,
                reason: "the cutoff radius must be positive and finite",
            });
        }
        Ok(Self {
            curve,
            jump,
            radius,
        })
    }

    /// The rim curve.
    pub fn curve(&self) -> &RimCurve {
        &self.curve
    }
    /// The jump `g_+ - g_-`.
    pub fn jump(&self) -> f64 {
        self.jump
    }
    /// The cutoff radii on the `-` and `+` sides.
    pub fn radius(&self) -> [f64; 2] {
        self.radius
    }

    fn side_radius(&self, sigma: f64) -> f64 {
        self.radius[usize::from(sigma > 0.0)]
    }

    /// `S(x)` at a surface point.
    pub fn value(&self, space: &BoundarySpace, x: &Vector3<f64>) -> f64 {
        self.value_and_gradient(space, x, &Vector3::zeros()).0
    }

    /// `S(x)` and its surface gradient at a surface point `x` with unit normal `n` (the conormal is
    /// projected onto the tangent plane of `n`; zero `n`: unprojected). At the rim the gradient is
    /// infinite along the conormal.
    pub fn value_and_gradient(
        &self,
        space: &BoundarySpace,
        x: &Vector3<f64>,
        n: &Vector3<f64>,
    ) -> (f64, Vector3<f64>) {
        let loc = self.curve.locate(space, x);
        let radius = self.side_radius(loc.sigma);
        if loc.sigma.abs() >= radius {
            return (0.0, Vector3::zeros());
        }
        let (f, df) = profile(loc.sigma, loc.kappa_g, self.jump);
        let (c, dc) = cutoff(loc.sigma, radius);
        let mut dir = loc.conormal - n * n.dot(&loc.conormal);
        let l = dir.norm();
        if l > 0.0 {
            dir /= l;
        }
        (f * c, dir * (df * c + f * dc))
    }
}

/// One quadrature point of the cutoff's support.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SupportPoint {
    y: Vector3<f64>,
    n: Vector3<f64>,
    /// Weight times `|J|`.
    w: f64,
    /// `S(y)`.
    s: f64,
    /// `S(y) - (I_h S)(y)`.
    e: f64,
    group: usize,
}

/// The known part on one space: nodal values of `S`, the quadrature of its support, and the
/// collocation residual `(K (S - I_h S))(x_i)` (module doc).
#[derive(Debug, Clone)]
pub struct RimSubtraction {
    singular: RimSingular,
    nodal: Vec<f64>,
    points: Vec<SupportPoint>,
    remainder: Vec<f64>,
}

/// Reference points and weights of the graded rule of a reference triangle collapsed onto `apex`, with
/// `base = (b0, b1)` the opposite edge; strips toward the base (`toward_base`) or toward the apex.
fn graded_rule(
    apex: [f64; 2],
    b0: [f64; 2],
    b1: [f64; 2],
    toward_base: bool,
) -> Vec<([f64; 2], f64)> {
    let ga = gauss_legendre_unit(ALONG);
    let gc = gauss_legendre_unit(ACROSS);
    // Reference area of the triangle (apex, b0, b1) times 2 is the map's constant Jacobian factor.
    let det = ((b0[0] - apex[0]) * (b1[1] - apex[1]) - (b0[1] - apex[1]) * (b1[0] - apex[0])).abs();
    let mut out = Vec::with_capacity(ALONG * ACROSS * (STRIPS + 1));
    // Strips in d = distance parameter from the refined side: [r^(k+1), r^k], last [0, r^STRIPS].
    let mut edges: Vec<(f64, f64)> = (0..STRIPS)
        .map(|k| (STRIP_RATIO.powi(k as i32 + 1), STRIP_RATIO.powi(k as i32)))
        .collect();
    edges.push((0.0, STRIP_RATIO.powi(STRIPS as i32)));
    for (d0, d1) in edges {
        for &(tc, wc) in &gc {
            let d = d0 + (d1 - d0) * tc;
            // t: collapsed coordinate from the apex (t = 1 on the base).
            let t = if toward_base { 1.0 - d } else { d };
            for &(ta, wa) in &ga {
                let q = [b0[0] + ta * (b1[0] - b0[0]), b0[1] + ta * (b1[1] - b0[1])];
                let p = [
                    apex[0] + t * (q[0] - apex[0]),
                    apex[1] + t * (q[1] - apex[1]),
                ];
                out.push((p, wa * wc * (d1 - d0) * t * det));
            }
        }
    }
    out
}

impl RimSubtraction {
    /// Build the known part of `singular` on `space` (the space `singular`'s curve was taken from):
    /// the nodal values, the support quadrature and the collocation residual (parallel over nodes).
    pub fn new(space: &BoundarySpace, singular: RimSingular) -> Result<Self, BemError> {
        let nn = space.order().nodes();
        let nodal: Vec<f64> = space
            .nodes()
            .iter()
            .map(|p| singular.value(space, &p.coords))
            .collect();
        let curve = &singular.curve;
        let tri7 = triangle_degree5();
        let corners = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let element_points = |(e, el): (usize, &[usize; 6])| -> Vec<SupportPoint> {
            let mut points = Vec::new();
            let prep = &space.prepared()[e];
            let (_, rad) = prep.geom.centre_radius();
            let near = (0..nn)
                .map(|a| nodal_sigma(space, curve, el[a]))
                .fold(f64::INFINITY, f64::min);
            if near > singular.radius[0].max(singular.radius[1]) + 2.0 * rad {
                return points;
            }
            let on_rim: Vec<usize> = (0..3).filter(|&a| curve.has_corner(el[a])).collect();
            let rim_edge = (0..3).find(|&a| {
                let b = (a + 1) % 3;
                curve.has_edge(el[a], el[b])
            });
            let rule: Vec<([f64; 2], f64)> = if let Some(a) = rim_edge {
                let b = (a + 1) % 3;
                let c = (a + 2) % 3;
                graded_rule(corners[c], corners[a], corners[b], true)
            } else if let Some(&a) = on_rim.first() {
                graded_rule(
                    corners[a],
                    corners[(a + 1) % 3],
                    corners[(a + 2) % 3],
                    false,
                )
            } else {
                // Twice 1-to-4 subdivided 7-point rule.
                let mut tris = vec![corners];
                for _ in 0..2 {
                    tris = tris
                        .iter()
                        .flat_map(|t| {
                            let m = |i: usize, j: usize| {
                                [0.5 * (t[i][0] + t[j][0]), 0.5 * (t[i][1] + t[j][1])]
                            };
                            let (m01, m12, m20) = (m(0, 1), m(1, 2), m(2, 0));
                            [
                                [t[0], m01, m20],
                                [m01, t[1], m12],
                                [m20, m12, t[2]],
                                [m12, m20, m01],
                            ]
                        })
                        .collect();
                }
                tris.iter()
                    .flat_map(|t| {
                        tri7.iter().map(move |q| {
                            let l0 = 1.0 - q.xi - q.eta;
                            (
                                [
                                    l0 * t[0][0] + q.xi * t[1][0] + q.eta * t[2][0],
                                    l0 * t[0][1] + q.xi * t[1][1] + q.eta * t[2][1],
                                ],
                                q.w / 16.0,
                            )
                        })
                    })
                    .collect()
            };
            let local: Vec<f64> = (0..nn).map(|a| nodal[el[a]]).collect();
            for (r, w) in rule {
                let m = prep.geom.map(r[0], r[1]);
                let s = singular.value(space, &m.x);
                let ih: f64 = (0..nn).map(|a| m.shape.n[a] * local[a]).sum();
                points.push(SupportPoint {
                    y: m.x,
                    n: m.normal(),
                    w: w * m.jacobian(),
                    s,
                    e: s - ih,
                    group: space.groups()[e],
                });
            }
            points
        };
        let points: Vec<SupportPoint> = space
            .elements()
            .par_iter()
            .enumerate()
            .flat_map_iter(element_points)
            .collect();
        let remainder: Vec<f64> = space
            .nodes()
            .par_iter()
            .map(|x| double_layer(&points, &x.coords, |p| p.e))
            .collect();
        if let Some((index, &value)) = remainder
            .iter()
            .chain(&nodal)
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(BemError::NonFinite {
                what: "rim subtraction",
                index,
                value,
            });
        }
        Ok(Self {
            singular,
            nodal,
            points,
            remainder,
        })
    }

    /// The singular part.
    pub fn singular(&self) -> &RimSingular {
        &self.singular
    }
    /// `S` at the nodes.
    pub fn nodal(&self) -> &[f64] {
        &self.nodal
    }
    /// `(K (S - I_h S))(x_i)` at the nodes.
    pub fn remainder(&self) -> &[f64] {
        &self.remainder
    }
    /// Number of quadrature points of the support.
    pub fn support_points(&self) -> usize {
        self.points.len()
    }

    /// `int S f(y, n_y) dS` over the elements of `group` (all groups: `None`) by the support rule.
    pub fn integrate<F: Fn(&Vector3<f64>, &Vector3<f64>) -> f64>(
        &self,
        group: Option<usize>,
        f: F,
    ) -> f64 {
        self.points
            .iter()
            .filter(|p| group.is_none_or(|g| g == p.group))
            .map(|p| p.w * p.s * f(&p.y, &p.n))
            .sum()
    }

    /// `int_group S n dS` (all groups: `None`).
    pub fn normal_moment(&self, group: Option<usize>) -> Vector3<f64> {
        Vector3::new(
            self.integrate(group, |_, n| n.x),
            self.integrate(group, |_, n| n.y),
            self.integrate(group, |_, n| n.z),
        )
    }

    /// `(K (S - I_h S))(x)` at a point off the surface: with the representation formula of the nodal
    /// values `S_h` it gives the exterior field of `S` (the caller adds `K (I_h S)`).
    pub fn remainder_at(&self, x: &Vector3<f64>) -> f64 {
        double_layer(&self.points, x, |p| p.e)
    }
}

/// Signed distance of a node from the rim (0 on a corner of the loop).
fn nodal_sigma(space: &BoundarySpace, curve: &RimCurve, dof: usize) -> f64 {
    if curve.has_corner(dof) {
        0.0
    } else {
        curve.locate(space, &space.nodes()[dof].coords).sigma.abs()
    }
}

/// `sum_p dG/dn_y(x, y_p) w_p f(p)`.
fn double_layer(
    points: &[SupportPoint],
    x: &Vector3<f64>,
    f: impl Fn(&SupportPoint) -> f64,
) -> f64 {
    let mut acc = 0.0;
    for p in points {
        let d = x - p.y;
        let r2 = d.norm_squared();
        if r2 == 0.0 {
            continue;
        }
        acc += d.dot(&p.n) / (4.0 * PI * r2 * r2.sqrt()) * p.w * f(p);
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::QuadratureOptions;
    use janus_mesh::{janus_sphere, JanusOptions, QuadMesh, Shape};
    use nalgebra::Point3;

    #[test]
    fn cutoff_is_one_at_zero_and_smooth() {
        assert_eq!(cutoff(0.0, 0.3), (1.0, 0.0));
        assert_eq!(cutoff(-0.31, 0.3), (0.0, 0.0));
        let (h, s) = (1e-6, 0.2);
        let (c, dc) = cutoff(s, 0.3);
        assert!(c > 0.0 && c < 1.0);
        let fd = (cutoff(s + h, 0.3).0 - cutoff(s - h, 0.3).0) / (2.0 * h);
        assert!((dc - fd).abs() < 1e-7, "{dc} {fd}");
        assert!((cutoff(-s, 0.3).1 + dc).abs() < 1e-15);
    }

    #[test]
    fn profile_derivative_matches_differences() {
        for &(s, k) in &[(0.03, 0.7), (-0.1, -1.3), (0.2, 0.0)] {
            let h = 1e-7;
            let (_, df) = profile(s, k, 2.5);
            let fd = (profile(s + h, k, 2.5).0 - profile(s - h, k, 2.5).0) / (2.0 * h);
            assert!((df - fd).abs() < 1e-6, "{df} {fd}");
        }
    }

    #[test]
    fn latitude_of_a_sphere_gives_distance_conormal_and_geodesic_curvature() {
        let chi = 0.6;
        let flat = janus_sphere(&JanusOptions::new(chi, 2)).unwrap();
        let q = QuadMesh::from_flat(&flat, &Shape::JanusSphere { chi }).unwrap();
        let groups: Vec<usize> = q
            .caps()
            .unwrap()
            .iter()
            .map(|c| usize::from(*c == janus_mesh::Cap::Absorbing))
            .collect();
        let space = BoundarySpace::quadratic_on_sphere(
            &q,
            Point3::origin(),
            1.0,
            &QuadratureOptions::default(),
        )
        .unwrap()
        .with_groups(groups)
        .unwrap();
        let curve = RimCurve::between_groups(&space, 1).unwrap();
        let theta_r = (-chi).acos();
        for &(dt, phi) in &[(0.05f64, 0.3f64), (-0.1, 2.0), (0.2, -1.0), (0.0, 4.0)] {
            let th: f64 = theta_r + dt;
            let x = Vector3::new(th.sin() * phi.cos(), th.sin() * phi.sin(), th.cos());
            let loc = curve.locate(&space, &x);
            // Chord to the nearest rim point: 2 sin(dt/2) (P2 rim edges within ~1e-4 of the circle).
            let want = 2.0 * (0.5 * dt).sin();
            assert!((loc.sigma - want).abs() < 3e-4, "{} {want}", loc.sigma);
            let e_theta = Vector3::new(
                theta_r.cos() * phi.cos(),
                theta_r.cos() * phi.sin(),
                -theta_r.sin(),
            );
            assert!((loc.conormal - e_theta).norm() < 2e-2, "{:?}", loc.conormal);
            let kg = chi / (1.0 - chi * chi).sqrt();
            assert!((loc.kappa_g - kg).abs() < 1e-3 * kg, "{} {kg}", loc.kappa_g);
        }
    }
}
