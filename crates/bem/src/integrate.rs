//! Element integrals `m_a(x) = int_e k(x, y) N_a(y) dS_y` for every basis function `N_a` of an element.
//!
//! Three regimes, chosen from the target's distance `d` to the (sub-)element's centre relative to its
//! bounding radius `rho`:
//! - **regular** (`d > far_ratio rho`): the 7-point degree-5 rule, precomputed per element;
//! - **near** (`mid_ratio rho < d <= far_ratio rho`): the `mid_points x mid_points` collapsed Gauss rule;
//! - **near-singular** (`d <= mid_ratio rho`): the element is split 1-to-4 in reference coordinates and each
//!   child treated recursively (adaptive subdivision, up to `max_depth` levels), so accuracy does not
//!   collapse as the target approaches the surface;
//! - **singular** (the target is a point of the element, e.g. a collocation node): the Duffy rule of
//!   [`crate::quadrature::singular_rule`] about that reference point, `singular_points^2` points per
//!   sub-triangle; accurate to about 1e-12 on curved quadratic elements (tested against the polar rule and
//!   against adaptive subdivision).
//!
//! Generic over [`Kernel`]: scalar, multi-scalar and tensor kernels share every rule.
//!
//! Tested by: this module's tests (`singular_rule_matches_duffy_reference_on_curved_element`,
//! `interior_singular_point_matches_duffy_reference` against [`element_moments_reference`],
//! `near_singular_accuracy_holds_as_the_target_approaches`).

use crate::element::{ElementGeometry, Order};
use crate::kernel::{Kernel, KernelValue, Source, Target};
use crate::quadrature::{collapsed_gauss, singular_rule, triangle_degree5, RefPoint};
use nalgebra::Vector3;

/// Quadrature options (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct QuadratureOptions {
    /// Gauss points per direction of each Duffy sub-square (singular integrals).
    pub singular_points: usize,
    /// Above this `d / rho` the 7-point rule is used.
    pub far_ratio: f64,
    /// Above this `d / rho` (and below `far_ratio`) the collapsed Gauss rule is used.
    pub mid_ratio: f64,
    /// Gauss points per direction of the collapsed Gauss rule.
    pub mid_points: usize,
    /// Deepest subdivision level for near-singular integrals.
    pub max_depth: usize,
}

impl Default for QuadratureOptions {
    fn default() -> Self {
        Self {
            singular_points: 14,
            far_ratio: 8.0,
            mid_ratio: 2.0,
            mid_points: 6,
            max_depth: 24,
        }
    }
}

/// One precomputed quadrature point: source point, weight times `|J|`, shape function values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadData {
    /// Source point and normal.
    pub source: Source,
    /// Reference weight times the surface Jacobian.
    pub w: f64,
    /// Shape functions at the point.
    pub n: [f64; 6],
}

/// An element with its bounding sphere and precomputed regular rules.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedElement {
    /// The geometry.
    pub geom: ElementGeometry,
    /// Centre (image of the reference centroid).
    pub centre: Vector3<f64>,
    /// Bounding radius about `centre`.
    pub radius: f64,
    far: Vec<QuadData>,
    mid: Vec<QuadData>,
}

fn map_rule(geom: &ElementGeometry, v: &[[f64; 2]; 3], rule: &[RefPoint]) -> Vec<QuadData> {
    let scale = ((v[1][0] - v[0][0]) * (v[2][1] - v[0][1])
        - (v[1][1] - v[0][1]) * (v[2][0] - v[0][0]))
        .abs();
    rule.iter()
        .map(|q| {
            let r = ElementGeometry::sub_ref(v, q.xi, q.eta);
            let m = geom.map(r[0], r[1]);
            let j = m.jacobian();
            QuadData {
                source: Source {
                    y: m.x,
                    n: m.area / j,
                },
                w: q.w * scale * j,
                n: m.shape.n,
            }
        })
        .collect()
}

const FULL: [[f64; 2]; 3] = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];

impl PreparedElement {
    /// Precompute the regular rules of `geom`.
    pub fn new(geom: ElementGeometry, opts: &QuadratureOptions) -> Self {
        let (centre, radius) = geom.centre_radius();
        Self {
            geom,
            centre,
            radius,
            far: map_rule(&geom, &FULL, &triangle_degree5()),
            mid: map_rule(&geom, &FULL, &collapsed_gauss(opts.mid_points)),
        }
    }

    /// The 7-point rule's points (for smooth integrands such as far-field or post-processing).
    pub fn regular_points(&self) -> &[QuadData] {
        &self.far
    }

    /// The collapsed Gauss rule's points (what [`element_moments`] uses for targets between
    /// `mid_ratio` and `far_ratio` bounding radii away).
    pub fn mid_points(&self) -> &[QuadData] {
        &self.mid
    }

    /// The rule [`element_moments`] uses for an off-surface target at `x`.
    pub fn off_rule(&self, x: &Vector3<f64>, opts: &QuadratureOptions) -> OffRule {
        let d = (x - self.centre).norm();
        // A distance that is not a number (a target beyond f64's range) is far, so the work stays
        // bounded; its value is then what the far rule gives.
        if d.is_nan() || d > opts.far_ratio * self.radius {
            OffRule::Far
        } else if d > opts.mid_ratio * self.radius {
            OffRule::Mid
        } else {
            OffRule::Adaptive
        }
    }
}

/// The rule for an off-surface target ([`PreparedElement::off_rule`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OffRule {
    /// The 7-point rule ([`PreparedElement::regular_points`]).
    Far,
    /// The collapsed Gauss rule ([`PreparedElement::mid_points`]).
    Mid,
    /// Adaptive subdivision (near-singular).
    Adaptive,
}

#[inline]
fn accumulate<K: Kernel>(
    kernel: &K,
    target: &Target,
    pts: &[QuadData],
    nb: usize,
    out: &mut [K::Value; 6],
) {
    for q in pts {
        let k = kernel.eval(target, &q.source);
        for a in 0..nb {
            out[a].add_scaled(&k, q.w * q.n[a]);
        }
    }
}

fn sub_centre_radius(geom: &ElementGeometry, v: &[[f64; 2]; 3]) -> (Vector3<f64>, f64) {
    let c = ElementGeometry::sub_ref(v, 1.0 / 3.0, 1.0 / 3.0);
    let xc = geom.map(c[0], c[1]).x;
    let mut r: f64 = 0.0;
    for &(a, b) in &[
        (0.0, 0.0),
        (1.0, 0.0),
        (0.0, 1.0),
        (0.5, 0.0),
        (0.5, 0.5),
        (0.0, 0.5),
    ] {
        let p = ElementGeometry::sub_ref(v, a, b);
        r = r.max((geom.map(p[0], p[1]).x - xc).norm());
    }
    (xc, r)
}

#[allow(clippy::too_many_arguments)]
fn adaptive<K: Kernel>(
    kernel: &K,
    target: &Target,
    geom: &ElementGeometry,
    v: &[[f64; 2]; 3],
    depth: usize,
    opts: &QuadratureOptions,
    nb: usize,
    out: &mut [K::Value; 6],
) {
    let (c, r) = sub_centre_radius(geom, v);
    let d = (target.x - c).norm();
    if d.is_nan() || d > opts.far_ratio * r {
        accumulate(
            kernel,
            target,
            &map_rule(geom, v, &triangle_degree5()),
            nb,
            out,
        );
    } else if d > opts.mid_ratio * r {
        let rule = collapsed_gauss(opts.mid_points);
        accumulate(kernel, target, &map_rule(geom, v, &rule), nb, out);
    } else if depth >= opts.max_depth {
        let rule = collapsed_gauss(opts.mid_points + 4);
        accumulate(kernel, target, &map_rule(geom, v, &rule), nb, out);
    } else {
        let m01 = [(v[0][0] + v[1][0]) / 2.0, (v[0][1] + v[1][1]) / 2.0];
        let m12 = [(v[1][0] + v[2][0]) / 2.0, (v[1][1] + v[2][1]) / 2.0];
        let m20 = [(v[2][0] + v[0][0]) / 2.0, (v[2][1] + v[0][1]) / 2.0];
        for child in [
            [v[0], m01, m20],
            [m01, v[1], m12],
            [m20, m12, v[2]],
            [m12, m20, m01],
        ] {
            adaptive(kernel, target, geom, &child, depth + 1, opts, nb, out);
        }
    }
}

/// Where the target sits relative to the element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TargetLocation {
    /// Not on the element (regular, near or near-singular).
    Off,
    /// On the element at the reference point `(xi, eta)` (singular).
    On([f64; 2]),
}

/// `m_a = int_e k(target, y) N_a(y) dS_y` for `a < order.nodes()` (other entries zero).
pub fn element_moments<K: Kernel>(
    kernel: &K,
    target: &Target,
    elem: &PreparedElement,
    location: TargetLocation,
    opts: &QuadratureOptions,
) -> [K::Value; 6] {
    match location {
        TargetLocation::On(p) => rule_moments(
            kernel,
            target,
            elem,
            &singular_rule(p, opts.singular_points),
        ),
        TargetLocation::Off => {
            let nb = elem.geom.order.nodes();
            let mut out = [K::Value::zero(); 6];
            match elem.off_rule(&target.x, opts) {
                OffRule::Far => accumulate(kernel, target, &elem.far, nb, &mut out),
                OffRule::Mid => accumulate(kernel, target, &elem.mid, nb, &mut out),
                OffRule::Adaptive => {
                    adaptive(kernel, target, &elem.geom, &FULL, 0, opts, nb, &mut out)
                }
            }
            out
        }
    }
}

/// The moments `m_a` of a rule on the reference triangle, mapped onto the whole element.
fn rule_moments<K: Kernel>(
    kernel: &K,
    target: &Target,
    elem: &PreparedElement,
    rule: &[RefPoint],
) -> [K::Value; 6] {
    let mut out = [K::Value::zero(); 6];
    accumulate(
        kernel,
        target,
        &map_rule(&elem.geom, &FULL, rule),
        elem.geom.order.nodes(),
        &mut out,
    );
    out
}

/// Singular rules mapped once per local node of an element order (the collocation case).
#[derive(Debug, Clone)]
pub struct NodeSingularRules {
    rules: Vec<Vec<RefPoint>>,
}

impl NodeSingularRules {
    /// Rules about each of the `order.nodes()` reference nodes.
    pub fn new(order: Order, opts: &QuadratureOptions) -> Self {
        Self {
            rules: (0..order.nodes())
                .map(|a| singular_rule(order.node_ref(a), opts.singular_points))
                .collect(),
        }
    }

    /// `element_moments` for a target at local node `a` of `elem`, reusing the reference rule.
    pub fn moments<K: Kernel>(
        &self,
        kernel: &K,
        target: &Target,
        elem: &PreparedElement,
        a: usize,
    ) -> [K::Value; 6] {
        let nb = elem.geom.order.nodes();
        let mut out = [K::Value::zero(); 6];
        for q in &self.rules[a] {
            let m = elem.geom.map(q.xi, q.eta);
            let j = m.jacobian();
            let src = Source {
                y: m.x,
                n: m.area / j,
            };
            let k = kernel.eval(target, &src);
            for b in 0..nb {
                out[b].add_scaled(&k, q.w * j * m.shape.n[b]);
            }
        }
        out
    }
}

/// The slow, obvious reference for singular element integrals: the Duffy rule with 64 x 64 points per
/// sub-triangle (independent of the polar rule used by the fast path).
pub fn element_moments_reference<K: Kernel>(
    kernel: &K,
    target: &Target,
    elem: &PreparedElement,
    p: [f64; 2],
) -> [K::Value; 6] {
    rule_moments(kernel, target, elem, &crate::quadrature::duffy_rule(p, 64))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{LaplaceDoubleLayer, LaplaceKernel, LaplaceSingleLayer};
    use nalgebra::Point3;

    /// A curved element on the unit sphere (nodes projected), about h = 0.4 wide.
    fn sphere_element() -> ElementGeometry {
        let p = |x: f64, y: f64| {
            let v = Vector3::new(x, y, 1.0).normalize();
            Point3::from(v)
        };
        let (a, b, c) = ((0.0, 0.0), (0.4, 0.05), (0.1, 0.35));
        let mid = |u: (f64, f64), v: (f64, f64)| ((u.0 + v.0) / 2.0, (u.1 + v.1) / 2.0);
        let (m01, m12, m20) = (mid(a, b), mid(b, c), mid(c, a));
        ElementGeometry::quadratic([
            p(a.0, a.1),
            p(b.0, b.1),
            p(c.0, c.1),
            p(m01.0, m01.1),
            p(m12.0, m12.1),
            p(m20.0, m20.1),
        ])
    }

    /// A target whose distance is not a number (beyond f64's range, or NaN) takes the far rule: the
    /// adaptive subdivision must not run to its full depth (4^24 children) for it.
    #[test]
    fn a_target_beyond_range_takes_the_far_rule() {
        let opts = QuadratureOptions::default();
        let e = PreparedElement::new(sphere_element(), &opts);
        for x in [
            Vector3::new(1e160, 0.0, 0.0),
            Vector3::new(f64::MAX, f64::MAX, 0.0),
            Vector3::new(f64::NAN, 0.0, 0.0),
        ] {
            assert_eq!(e.off_rule(&x, &opts), OffRule::Far, "{x:?}");
        }
        assert_eq!(
            e.off_rule(&Vector3::new(0.0, 0.0, 1.01), &opts),
            OffRule::Adaptive
        );
    }

    #[test]
    fn singular_rule_matches_duffy_reference_on_curved_element() {
        let opts = QuadratureOptions::default();
        let e = PreparedElement::new(sphere_element(), &opts);
        let rules = NodeSingularRules::new(Order::Quadratic, &opts);
        for a in 0..6 {
            let x = e.geom.nodes[a].coords;
            let t = Target {
                x,
                n: x.normalize(),
            };
            let fast = rules.moments(&LaplaceKernel, &t, &e, a);
            let slow =
                element_moments_reference(&LaplaceKernel, &t, &e, Order::Quadratic.node_ref(a));
            for b in 0..6 {
                for c in 0..2 {
                    let scale = fast.iter().map(|m| m[0].abs()).sum::<f64>();
                    assert!(
                        (fast[b][c] - slow[b][c]).abs() < 1e-11 * scale,
                        "node {a} basis {b} comp {c}: {} vs {}",
                        fast[b][c],
                        slow[b][c]
                    );
                }
            }
        }
    }

    #[test]
    fn interior_singular_point_matches_duffy_reference() {
        let opts = QuadratureOptions::default();
        let e = PreparedElement::new(sphere_element(), &opts);
        let p = [0.3, 0.33];
        let x = e.geom.map(p[0], p[1]).x;
        let t = Target {
            x,
            n: x.normalize(),
        };
        let fast = element_moments(&LaplaceSingleLayer, &t, &e, TargetLocation::On(p), &opts);
        let slow = element_moments_reference(&LaplaceSingleLayer, &t, &e, p);
        for b in 0..6 {
            let scale = fast.iter().map(|m| m.abs()).sum::<f64>();
            assert!(
                (fast[b] - slow[b]).abs() < 1e-11 * scale,
                "{b}: {} vs {}",
                fast[b],
                slow[b]
            );
        }
    }

    #[test]
    fn near_singular_accuracy_holds_as_the_target_approaches() {
        // Target above an interior point at heights down to 1e-6 h: adaptive vs a very deep reference.
        let opts = QuadratureOptions::default();
        let deep = QuadratureOptions {
            far_ratio: 30.0,
            mid_ratio: 6.0,
            mid_points: 10,
            max_depth: 30,
            ..QuadratureOptions::default()
        };
        let e = PreparedElement::new(sphere_element(), &opts);
        let m = e.geom.map(0.3, 0.3);
        for h in [1e-1, 1e-2, 1e-4, 1e-6] {
            let t = Target {
                x: m.x + m.normal() * h,
                n: Vector3::zeros(),
            };
            let fast = element_moments(&LaplaceDoubleLayer, &t, &e, TargetLocation::Off, &opts);
            let slow = element_moments(&LaplaceDoubleLayer, &t, &e, TargetLocation::Off, &deep);
            let sum: f64 = slow.iter().sum();
            for b in 0..6 {
                assert!(
                    (fast[b] - slow[b]).abs() < 1e-8 * sum.abs().max(1e-2),
                    "h={h} b={b}: {} vs {}",
                    fast[b],
                    slow[b]
                );
            }
        }
    }
}
