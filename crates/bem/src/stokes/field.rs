//! The flow at exterior points from a solved surface (lab frame):
//!
//!   `u(x) = -(1/8pi mu) int_S G(x - y) f(y) dS_y - (1/8pi) int_S T(x - y) (u(y) - u_c) n(y) dS_y`,
//!
//! the representation formula of [`crate::stokes`] with the constant `u_c` (the surface velocity at the
//! node nearest to `x`) subtracted from the double layer, which is allowed because the double layer of
//! a constant vanishes outside (exactly, on the closed discrete surface, up to quadrature error). The
//! subtraction removes the leading near-singular part of the double layer; the element integrals use
//! the adaptive near-singular rules of [`crate::integrate`], so the field stays accurate close to `S`.
//!
//! A solution of a [`super::SlipData::PerElement`] slip carries the surface velocity per element
//! ([`super::TractionSolution::element_velocity`]): each element integrates its own values (the density
//! may jump across element edges), and `u_c` is the value at the nearest node on the incident element
//! whose centre is nearest to `x` (the side of a jump the point faces).
//!
//! Points inside the body are detected by the same double-layer integrals (`(1/8pi) int T n = I`
//! inside, `0` outside) and rejected with [`BemError::NotExterior`].
//!
//! Fast path: on elements far enough for the 7-point or the collapsed Gauss rule (the choice
//! [`element_moments`] makes), the traction and surface velocity are interpolated once at the rule's
//! points ([`FlowField::new`]) and the kernels contracted with them directly, instead of forming the
//! six shape-function moments per point; the same sums in another order, tested against the
//! moment path ([`FlowField::velocity_reference`]) to rounding.
//!
//! Tested by: `crates/bem/src/stokes/tests.rs` (`flow_fast_path_equals_the_moment_path`,
//! `squirmer_velocity_routes_and_field`: the Blake field), `crates/bem/tests/stokes/rigid.rs`
//! (`squirmer_on_the_exact_sphere_velocity_and_field`, near and far).

use super::kernels::StokesPair;
use super::problem::{StokesProblem, TractionSolution};
use crate::error::BemError;
use crate::integrate::{element_moments, OffRule, QuadratureOptions, TargetLocation};
use crate::kernel::Target;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::f64::consts::PI;

const INV_8PI: f64 = 1.0 / (8.0 * PI);
const THREE_OVER_4PI: f64 = 3.0 / (4.0 * PI);

/// Options of the field evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowOptions {
    /// Element quadrature (default: the options the Stokes problem was assembled with, else the
    /// space's).
    pub quadrature: Option<QuadratureOptions>,
    /// Subtract the nearest nodal surface velocity from the double layer (default true).
    pub subtract: bool,
    /// Points closer than this to a node are rejected as not exterior.
    pub surface_tolerance: f64,
}

impl Default for FlowOptions {
    fn default() -> Self {
        Self {
            quadrature: None,
            subtract: true,
            surface_tolerance: 1e-10,
        }
    }
}

/// A rule point with the densities interpolated: position, normal, weight, `f / mu`, surface velocity.
#[derive(Debug, Clone, Copy)]
struct DensityPoint {
    y: Vector3<f64>,
    n: Vector3<f64>,
    w: f64,
    f: Vector3<f64>,
    u: Vector3<f64>,
}

/// Evaluates the flow of one solution.
#[derive(Debug)]
pub struct FlowField<'a> {
    problem: &'a StokesProblem,
    solution: &'a TractionSolution,
    opts: FlowOptions,
    /// Per element: the 7-point rule's and the collapsed Gauss rule's density points.
    far: Vec<Vec<DensityPoint>>,
    mid: Vec<Vec<DensityPoint>>,
}

impl<'a> FlowField<'a> {
    /// A field evaluator for `solution` on `problem`'s mesh.
    pub fn new(
        problem: &'a StokesProblem,
        solution: &'a TractionSolution,
        opts: &FlowOptions,
    ) -> Self {
        let space = problem.space();
        let nb = space.order().nodes();
        let inv_mu = 1.0 / problem.viscosity();
        let f = &solution.traction;
        let us = &solution.surface_velocity;
        let ev = solution.element_velocity.as_deref();
        let densities = |e: usize, pts: &[crate::integrate::QuadData]| -> Vec<DensityPoint> {
            let dofs = &space.elements()[e];
            pts.iter()
                .map(|q| {
                    let (mut fq, mut uq) = (Vector3::zeros(), Vector3::zeros());
                    for a in 0..nb {
                        let j = dofs[a];
                        fq += Vector3::new(f[3 * j], f[3 * j + 1], f[3 * j + 2]) * q.n[a];
                        uq += match ev {
                            Some(ev) => ev[e][a],
                            None => Vector3::new(us[3 * j], us[3 * j + 1], us[3 * j + 2]),
                        } * q.n[a];
                    }
                    DensityPoint {
                        y: q.source.y,
                        n: q.source.n,
                        w: q.w,
                        f: fq * inv_mu,
                        u: uq,
                    }
                })
                .collect()
        };
        let prepared = space.prepared();
        let far = (0..prepared.len())
            .map(|e| densities(e, prepared[e].regular_points()))
            .collect();
        let mid = (0..prepared.len())
            .map(|e| densities(e, prepared[e].mid_points()))
            .collect();
        Self {
            problem,
            solution,
            opts: opts.clone(),
            far,
            mid,
        }
    }

    /// The velocity at one exterior point.
    pub fn velocity(&self, x: &Vector3<f64>) -> Result<Vector3<f64>, BemError> {
        self.evaluate(x, true)
    }

    /// [`FlowField::velocity`] by the shape-function moments on every element (no fast path): the
    /// slow, obvious reference of the fast path.
    pub fn velocity_reference(&self, x: &Vector3<f64>) -> Result<Vector3<f64>, BemError> {
        self.evaluate(x, false)
    }

    fn evaluate(&self, x: &Vector3<f64>, fast: bool) -> Result<Vector3<f64>, BemError> {
        if let Some(c) = (0..3).find(|&c| !x[c].is_finite()) {
            return Err(BemError::NonFinite {
                what: "field point",
                index: c,
                value: x[c],
            });
        }
        let space = self.problem.space();
        let quad = self
            .opts
            .quadrature
            .as_ref()
            .or(self.problem.options().quadrature.as_ref())
            .unwrap_or(space.quadrature());
        let (mut nearest, mut dmin) = (0, f64::INFINITY);
        for (j, p) in space.nodes().iter().enumerate() {
            let d = (p.coords - x).norm();
            if d < dmin {
                dmin = d;
                nearest = j;
            }
        }
        if dmin < self.opts.surface_tolerance {
            return Err(BemError::NotExterior {
                point: [x.x, x.y, x.z],
                distance: dmin,
            });
        }
        let us = &self.solution.surface_velocity;
        let f = &self.solution.traction;
        let ev = self.solution.element_velocity.as_deref();
        let nodal = |j: usize| Vector3::new(us[3 * j], us[3 * j + 1], us[3 * j + 2]);
        let uc = match (self.opts.subtract, ev) {
            (false, _) => Vector3::zeros(),
            (true, None) => nodal(nearest),
            // Per-element velocity: the value at the nearest node of the incident element whose centre
            // is nearest to x (the side of a jump that x faces).
            (true, Some(ev)) => space.incidence()[nearest]
                .iter()
                .min_by(|p, q| {
                    let d = |e: usize| (space.prepared()[e].centre - x).norm();
                    d(p.0).total_cmp(&d(q.0))
                })
                .map_or_else(|| nodal(nearest), |&(e, a)| ev[e][a]),
        };
        let inv_mu = 1.0 / self.problem.viscosity();
        let target = Target {
            x: *x,
            n: Vector3::zeros(),
        };
        let nb = space.order().nodes();
        let mut u = Vector3::zeros();
        let mut trace = 0.0;
        for (e, elem) in space.prepared().iter().enumerate() {
            if fast {
                let pts = match elem.off_rule(x, quad) {
                    OffRule::Far => Some(&self.far[e]),
                    OffRule::Mid => Some(&self.mid[e]),
                    OffRule::Adaptive => None,
                };
                if let Some(pts) = pts {
                    // -(G f + T n (u - u_c)) w, G = (I/r + r r^T/r^3)/(8 pi),
                    // T n = -(3/(4 pi)) (r.n) r r^T / r^5, r = x - y.
                    for q in pts {
                        let r = x - q.y;
                        let ir = 1.0 / r.norm();
                        let ir2 = ir * ir;
                        let c = -THREE_OVER_4PI * r.dot(&q.n) * ir2 * ir2 * ir;
                        let du = q.u - uc;
                        u -= (q.f * ir + r * (r.dot(&q.f) * ir2 * ir)) * (INV_8PI * q.w)
                            + r * (c * r.dot(&du) * q.w);
                        trace += c * q.w / ir2;
                    }
                    continue;
                }
            }
            let m = element_moments(&StokesPair, &target, elem, TargetLocation::Off, quad);
            let dofs = &space.elements()[e];
            for a in 0..nb {
                let j = dofs[a];
                let fj = Vector3::new(f[3 * j], f[3 * j + 1], f[3 * j + 2]) * inv_mu;
                let uj = match ev {
                    Some(ev) => ev[e][a],
                    None => nodal(j),
                } - uc;
                for r in 0..3 {
                    let mut s = 0.0;
                    for c in 0..3 {
                        s += m[a][r * 3 + c] * fj[c] + m[a][9 + r * 3 + c] * uj[c];
                    }
                    u[r] -= s;
                }
                trace += m[a][9] + m[a][13] + m[a][17];
            }
        }
        if trace > 1.5 {
            return Err(BemError::NotExterior {
                point: [x.x, x.y, x.z],
                distance: dmin,
            });
        }
        Ok(u)
    }

    /// The velocity at many exterior points (parallel).
    pub fn velocities(&self, xs: &[Vector3<f64>]) -> Result<Vec<Vector3<f64>>, BemError> {
        xs.par_iter().map(|x| self.velocity(x)).collect()
    }
}
