//! Field evaluation: the representation formula at exterior points, and surface values and surface
//! gradients of the interpolant.
//!
//! Exterior points (normal out of the body): `u(x) = int_S dG/dn_y u dS_y - int_S G g dS_y`, evaluated
//! with the adaptive element integrals of [`crate::integrate`] so that accuracy holds as `x` approaches
//! `S` (tested down to distances of 1e-6 element sizes). Surface gradient on an element:
//! `grad_s u = sum_ij g^{ij} (du/dxi_j) t_i` from the interpolant ([`crate::element::MappedPoint`]).
//!
//! Tested by: `crates/bem/tests/bem/exact.rs` (`exterior_fast_path_equals_the_moment_path`, the
//! representation formula against the exact exterior harmonics), `crates/bem/src/element.rs` tests (the
//! surface gradient of a linear function), the root `tests/bem/particle.rs`
//! (`point_source_converges_at_order_three_in_c_and_recovered_gradient_beats_the_interpolant`: the
//! recovered gradient).

use crate::error::BemError;
use crate::exterior::NeumannData;
use crate::integrate::{element_moments, OffRule, QuadData, TargetLocation};
use crate::kernel::{LaplaceKernel, Target};
use crate::space::BoundarySpace;
use nalgebra::Vector3;
use rayon::prelude::*;

/// `u` at exterior points from its surface values `u` (nodal) and Neumann data.
/// Errors if a point is within `1e-10` of a node (on the surface).
///
/// Fast path: on elements far enough for the 7-point or the collapsed Gauss rule (the choice
/// [`element_moments`] makes), `u` and `g` are interpolated once at the rule's points and the kernel
/// contracted with them directly; [`exterior_values_reference`] forms the shape-function moments on
/// every element (the slow, obvious reference; equal to rounding, tested).
pub fn exterior_values(
    space: &BoundarySpace,
    u: &[f64],
    data: &NeumannData,
    points: &[Vector3<f64>],
) -> Result<Vec<f64>, BemError> {
    evaluate(space, u, data, points, true)
}

/// [`exterior_values`] by the shape-function moments on every element (no fast path).
pub fn exterior_values_reference(
    space: &BoundarySpace,
    u: &[f64],
    data: &NeumannData,
    points: &[Vector3<f64>],
) -> Result<Vec<f64>, BemError> {
    evaluate(space, u, data, points, false)
}

/// A rule point with `u` and `g` interpolated: position, normal, weight, `u`, `g`.
#[derive(Debug, Clone, Copy)]
struct DensityPoint {
    y: Vector3<f64>,
    n: Vector3<f64>,
    w: f64,
    u: f64,
    g: f64,
}

fn evaluate(
    space: &BoundarySpace,
    u: &[f64],
    data: &NeumannData,
    points: &[Vector3<f64>],
    fast: bool,
) -> Result<Vec<f64>, BemError> {
    if u.len() != space.n_dofs() {
        return Err(BemError::Length {
            what: "surface values",
            expected: space.n_dofs(),
            actual: u.len(),
        });
    }
    for p in points {
        let distance = space
            .nodes()
            .iter()
            .map(|n| (n.coords - p).norm())
            .fold(f64::INFINITY, f64::min);
        if distance.is_nan() || distance <= 1e-10 {
            return Err(BemError::NotExterior {
                point: [p.x, p.y, p.z],
                distance,
            });
        }
    }
    let nb = space.order().nodes();
    let quad = space.quadrature();
    let densities = |e: usize, pts: &[QuadData]| -> Vec<DensityPoint> {
        let (ul, gl) = (space.local(e, u), data.local(space, e));
        pts.iter()
            .map(|q| DensityPoint {
                y: q.source.y,
                n: q.source.n,
                w: q.w,
                u: (0..nb).map(|a| q.n[a] * ul[a]).sum(),
                g: (0..nb).map(|a| q.n[a] * gl[a]).sum(),
            })
            .collect()
    };
    let prepared = space.prepared();
    let (far, mid): (Vec<_>, Vec<_>) = if fast {
        (0..prepared.len())
            .map(|e| {
                (
                    densities(e, prepared[e].regular_points()),
                    densities(e, prepared[e].mid_points()),
                )
            })
            .unzip()
    } else {
        (Vec::new(), Vec::new())
    };
    Ok(points
        .par_iter()
        .map(|p| {
            let t = Target {
                x: *p,
                n: Vector3::zeros(),
            };
            let mut acc = 0.0;
            for (e, el) in prepared.iter().enumerate() {
                if fast {
                    let pts = match el.off_rule(p, quad) {
                        OffRule::Far => Some(&far[e]),
                        OffRule::Mid => Some(&mid[e]),
                        OffRule::Adaptive => None,
                    };
                    if let Some(pts) = pts {
                        // (dG/dn_y u - G g) w, G = 1/(4 pi |x - y|).
                        for q in pts {
                            let r = p - q.y;
                            let ir = 1.0 / r.norm();
                            let gk = INV_4PI * ir;
                            acc += q.w * gk * (r.dot(&q.n) * ir * ir * q.u - q.g);
                        }
                        continue;
                    }
                }
                let m = element_moments(&LaplaceKernel, &t, el, TargetLocation::Off, quad);
                let ul = space.local(e, u);
                let gl = data.local(space, e);
                for a in 0..nb {
                    acc += m[a][1] * ul[a] - m[a][0] * gl[a];
                }
            }
            acc
        })
        .collect())
}

const INV_4PI: f64 = 1.0 / (4.0 * std::f64::consts::PI);

/// The interpolant of nodal `u` on element `e` at `(xi, eta)`.
pub fn surface_value(space: &BoundarySpace, u: &[f64], e: usize, xi: f64, eta: f64) -> f64 {
    let m = space.prepared()[e].geom.map(xi, eta);
    let ul = space.local(e, u);
    (0..space.order().nodes())
        .map(|a| m.shape.n[a] * ul[a])
        .sum()
}

/// The surface gradient of the interpolant of nodal `u` on element `e` at `(xi, eta)`.
pub fn surface_gradient(
    space: &BoundarySpace,
    u: &[f64],
    e: usize,
    xi: f64,
    eta: f64,
) -> Vector3<f64> {
    let m = space.prepared()[e].geom.map(xi, eta);
    m.surface_gradient(&space.local(e, u))
}

/// For a surface star-shaped about the origin: the element and reference point where the ray from the
/// origin in direction `dir` meets the surface (flat-triangle hit, then Newton on the element map).
pub fn locate_radial(space: &BoundarySpace, dir: Vector3<f64>) -> Option<(usize, [f64; 2])> {
    let d = dir.try_normalize(0.0)?;
    let helper = if d.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = d.cross(&helper).normalize();
    let e2 = d.cross(&e1);
    let mut best: Option<(usize, [f64; 2], f64)> = None;
    for (e, el) in space.prepared().iter().enumerate() {
        let [p0, p1, p2] = [el.geom.nodes[0], el.geom.nodes[1], el.geom.nodes[2]];
        let (a, b) = (p1 - p0, p2 - p0);
        let h = d.cross(&b);
        let det = a.dot(&h);
        if det.abs() < 1e-300 {
            continue;
        }
        let s = -p0.coords;
        let xi = s.dot(&h) / det;
        let q = s.cross(&a);
        let eta = d.dot(&q) / det;
        let t = b.dot(&q) / det;
        let slack = -1e-6;
        if t <= 0.0 || xi < slack || eta < slack || xi + eta > 1.0 - slack {
            continue;
        }
        // Newton: x(xi, eta) . e1 = x . e2 = 0.
        let (mut xi, mut eta) = (xi.clamp(0.0, 1.0), eta.clamp(0.0, 1.0));
        for _ in 0..20 {
            let m = el.geom.map(xi, eta);
            let f = [m.x.dot(&e1), m.x.dot(&e2)];
            let j = [
                [m.t_xi.dot(&e1), m.t_eta.dot(&e1)],
                [m.t_xi.dot(&e2), m.t_eta.dot(&e2)],
            ];
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let dxi = (f[0] * j[1][1] - f[1] * j[0][1]) / det;
            let deta = (j[0][0] * f[1] - j[1][0] * f[0]) / det;
            xi -= dxi;
            eta -= deta;
            if dxi.abs() + deta.abs() < 1e-15 {
                break;
            }
        }
        let outside = (-xi).max(-eta).max(xi + eta - 1.0);
        if best.as_ref().is_none_or(|b| outside < b.2) {
            best = Some((e, [xi, eta], outside));
        }
        if outside <= 1e-12 {
            break;
        }
    }
    best.map(|(e, p, _)| (e, p))
}

/// Options of [`recover_gradient`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecoveryOptions {
    /// Degree of the local polynomial fitted to the nodal values (1 to 6).
    pub degree: usize,
    /// Minimum number of element rings around the element in a patch.
    pub rings: usize,
    /// Nodes used per fit, as a multiple of the number of polynomial coefficients (the nearest ones).
    pub oversampling: f64,
}

impl Default for RecoveryOptions {
    fn default() -> Self {
        Self {
            degree: 6,
            rings: 1,
            oversampling: 3.0,
        }
    }
}

/// A recovered surface gradient: on every element a polynomial fitted by least squares to the nodal
/// values of the element's group around it, in the coordinates of the tangent plane at the element
/// centre ([`recover_gradient`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RecoveredGradient {
    fits: Vec<LocalFit>,
}

#[derive(Debug, Clone, PartialEq)]
struct LocalFit {
    x0: Vector3<f64>,
    t1: Vector3<f64>,
    t2: Vector3<f64>,
    h: f64,
    degree: usize,
    coef: Vec<f64>,
}

impl LocalFit {
    /// Value of the fitted polynomial at `x` (projected onto the centre's tangent plane).
    fn value(&self, x: &Vector3<f64>) -> f64 {
        let d = x - self.x0;
        let (s, t) = (d.dot(&self.t1) / self.h, d.dot(&self.t2) / self.h);
        let mut v = 0.0;
        let mut k = 0;
        for total in 0..=self.degree {
            for j in 0..=total {
                v += self.coef[k] * s.powi((total - j) as i32) * t.powi(j as i32);
                k += 1;
            }
        }
        v
    }

    /// Gradient of the fitted polynomial, extended constant along the centre normal, at `x`.
    fn gradient(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let d = x - self.x0;
        let (s, t) = (d.dot(&self.t1) / self.h, d.dot(&self.t2) / self.h);
        let (mut fs, mut ft) = (0.0, 0.0);
        let mut k = 0;
        for total in 0..=self.degree {
            for j in 0..=total {
                let i = total - j;
                let c = self.coef[k];
                if i > 0 {
                    fs += c * i as f64 * s.powi(i as i32 - 1) * t.powi(j as i32);
                }
                if j > 0 {
                    ft += c * j as f64 * s.powi(i as i32) * t.powi(j as i32 - 1);
                }
                k += 1;
            }
        }
        (self.t1 * fs + self.t2 * ft) / self.h
    }
}

impl RecoveredGradient {
    /// The recovered gradient on element `e` at `(xi, eta)`, projected onto the tangent plane of unit
    /// normal `n` (the surface normal at the point).
    pub fn at(
        &self,
        space: &BoundarySpace,
        e: usize,
        xi: f64,
        eta: f64,
        n: &Vector3<f64>,
    ) -> Vector3<f64> {
        let x = space.prepared()[e].geom.map(xi, eta).x;
        let g = self.fits[e].gradient(&x);
        g - n * n.dot(&g)
    }

    /// The value of element `e`'s local fit at `(xi, eta)`: a higher-order reconstruction of `u` than
    /// the interpolant when the nodal values are more accurate than the interpolation.
    pub fn value(&self, space: &BoundarySpace, e: usize, xi: f64, eta: f64) -> f64 {
        let x = space.prepared()[e].geom.map(xi, eta).x;
        self.fits[e].value(&x)
    }

    /// The value of element `e`'s local fit at the point `x` (of or near the element).
    pub fn value_at(&self, e: usize, x: &Vector3<f64>) -> f64 {
        self.fits[e].value(x)
    }

    /// The recovered gradient at local node `a` of element `e`, projected with the node normal of
    /// `space`.
    pub fn node(&self, space: &BoundarySpace, e: usize, a: usize) -> Vector3<f64> {
        let i = space.elements()[e][a];
        let g = self.fits[e].gradient(&space.nodes()[i].coords);
        let n = space.node_normals()[i];
        g - n * n.dot(&g)
    }
}

fn monomials(degree: usize, s: f64, t: f64, out: &mut Vec<f64>) {
    out.clear();
    for total in 0..=degree {
        for j in 0..=total {
            out.push(s.powi((total - j) as i32) * t.powi(j as i32));
        }
    }
}

/// Gradient recovery by local least squares: for every element, a polynomial of degree `opts.degree` in
/// the coordinates of the tangent plane at the element centre (unit normal `normals[e]`, e.g. the exact
/// surface normal there) is fitted to the nodal values `u` of the nodes of the element's group nearest
/// to its centre (`opts.oversampling` times as many nodes as coefficients). The surface
/// gradient at a point of the element is the gradient of the fit (extended constant along the centre
/// normal) projected onto the tangent plane there. The fit uses one group's elements only, so a
/// function whose normal derivative jumps across group boundaries (a Janus rim) is recovered one-sided.
///
/// For smooth `u` with accurate nodal values the recovered gradient converges at order about `degree`
/// (measured in `docs/bem-laplace.md`), against 2 for the gradient of the P2 interpolant.
pub fn recover_gradient(
    space: &BoundarySpace,
    u: &[f64],
    normals: &[Vector3<f64>],
    opts: &RecoveryOptions,
) -> Result<RecoveredGradient, BemError> {
    let n = space.n_dofs();
    if u.len() != n {
        return Err(BemError::Length {
            what: "surface values",
            expected: n,
            actual: u.len(),
        });
    }
    let n_el = space.elements().len();
    if normals.len() != n_el {
        return Err(BemError::Length {
            what: "recovery normals (one per element)",
            expected: n_el,
            actual: normals.len(),
        });
    }
    if !(1..=6).contains(&opts.degree) {
        return Err(BemError::InvalidOption {
            name: "degree",
            value: opts.degree as f64,
            reason: "recovery degree must lie in 1..=6",
        });
    }
    if let Some(index) = u.iter().position(|v| !v.is_finite()) {
        return Err(BemError::NonFinite {
            what: "surface values",
            index,
            value: u[index],
        });
    }
    let nb = space.order().nodes();
    let groups = space.groups();
    let elements = space.elements();
    let incidence = space.incidence();
    let fits = (0..n_el)
        .into_par_iter()
        .map(|e| {
            let g = groups[e];
            let x0 = space.prepared()[e].geom.map(1.0 / 3.0, 1.0 / 3.0).x;
            let nrm = normals[e];
            let helper = if nrm.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            let t1 = nrm.cross(&helper).normalize();
            let t2 = nrm.cross(&t1);
            let ncoef = (opts.degree + 1) * (opts.degree + 2) / 2;
            let need = ((ncoef as f64) * opts.oversampling.max(1.0)).ceil() as usize;
            // Candidate nodes: grow element rings (within the group) until enough are found, then one
            // ring more, and keep the nearest `need` (all of the first `opts.rings` rings at least).
            let mut seen = std::collections::HashSet::new();
            let mut cand: Vec<usize> = Vec::new();
            let mut frontier: Vec<usize> = Vec::new();
            for &q in &elements[e][..nb] {
                if seen.insert(q) {
                    cand.push(q);
                    frontier.push(q);
                }
            }
            let mut rings = 0;
            let mut extra = 0;
            while rings < 10 && !frontier.is_empty() && extra < 1 {
                if rings >= opts.rings && cand.len() >= need {
                    extra += 1;
                }
                let mut next = Vec::new();
                for &p in &frontier {
                    for &(f, _) in &incidence[p] {
                        if groups[f] != g {
                            continue;
                        }
                        for &q in &elements[f][..nb] {
                            if seen.insert(q) {
                                cand.push(q);
                                next.push(q);
                            }
                        }
                    }
                }
                frontier = next;
                rings += 1;
            }
            let mut by_dist: Vec<(f64, usize)> = cand
                .iter()
                .map(|&q| ((space.nodes()[q].coords - x0).norm(), q))
                .collect();
            by_dist.sort_by(|a, b| a.0.total_cmp(&b.0));
            by_dist.truncate(need);
            let h = by_dist.last().map_or(1.0, |d| d.0).max(f64::MIN_POSITIVE);
            let degree = (1..=opts.degree)
                .rev()
                .find(|d| by_dist.len() > (d + 1) * (d + 2) / 2)
                .unwrap_or(1);
            let nc = (degree + 1) * (degree + 2) / 2;
            let mut a = nalgebra::DMatrix::<f64>::zeros(by_dist.len(), nc);
            let mut b = nalgebra::DVector::<f64>::zeros(by_dist.len());
            let mut row = Vec::with_capacity(nc);
            for (k, &(_, q)) in by_dist.iter().enumerate() {
                let d = space.nodes()[q].coords - x0;
                monomials(degree, d.dot(&t1) / h, d.dot(&t2) / h, &mut row);
                for (c, v) in row.iter().enumerate() {
                    a[(k, c)] = *v;
                }
                b[k] = u[q];
            }
            let coef = match a.svd(true, true).solve(&b, 1e-13) {
                Ok(c) if c.iter().all(|v| v.is_finite()) => c.iter().copied().collect(),
                _ => vec![0.0; nc],
            };
            LocalFit {
                x0,
                t1,
                t2,
                h,
                degree,
                coef,
            }
        })
        .collect();
    Ok(RecoveredGradient { fits })
}
