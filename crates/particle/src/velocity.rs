//! Reciprocal-theorem velocities of the sphere (paper Eq. 3) without differentiating `C`.
//!
//! With `b/b_e = 1` on the emitting cap `E` and `beta` on the absorbing cap `A` (Eq. 4, units `U0`):
//!
//! `U = (1/2 pi) [ I_E + beta I_A ]`, `I_cap = int_cap grad_s C dS = int_cap 2 C n dS + oint C nu_cap dl`,
//! `Omega = (3/4 pi) [ J_E + beta J_A ]`, `J_cap = int_cap n x grad_s C dS = oint C t_cap dl`,
//!
//! (surface divergence theorem on the unit sphere, `div_s n = 2`, and Stokes' theorem). On the rim
//! `nu_A = -nu_E` and `t_A = -t_E`, with `t_E = e_phi` (counter-clockwise about `d-hat` seen from outside,
//! the orientation of the emitting elements' edges) and `nu_E = t_E x n = e_theta`. So
//! `U = (1/2 pi) [S_E + beta S_A + (1 - beta) R_nu]` and `Omega = (3/4 pi) (1 - beta) R_t` with
//! `S_cap = int_cap 2 C n dS`, `R_nu = oint C (t_E x n) dl`, `R_t = oint C t_E dl`.
//!
//! `C = alpha C_sin + C'`: `C'` is integrated from its interpolant with the 7-point rule of each element
//! (exact for the P2 interpolant times the area vector of the quadratic geometry; on the exact-sphere
//! geometry the integrand is smooth and the rule's error is far below the discretization error; the rim
//! edges are projected onto the sphere like the elements), `alpha C_sin` from its exact values with adaptive quadrature
//! (surface: the near-singular element rules of `janus-bem` with the singularity as target; rim: adaptive
//! Gauss on each rim edge).
//!
//! With the cap flux on the meridian ([`crate::MeshSpec::flux_on_meridian`]) `C'` on the mesh is the
//! smooth singularity part only, and the cap-flux part's velocity is added from its meridian solution
//! ([`crate::CapFlux::velocity`]).
//!
//! With the rim's singular part subtracted ([`crate::MeshSpec::rim_subtraction`]) `C'` on the mesh is
//! `C' - S`, and `int_cap 2 S n dS` is added by the rim-graded rule of [`janus_bem::rim`] (`S` is zero
//! on the rim, so the rim integrals take nothing from it).
//!
//! Tested by: the root `tests/bem/cases.rs` (`case_matrix_matches_the_series`,
//! `chi_zero_velocities_at_r2_and_near_contact`, `non_conforming_mesh_is_much_less_accurate`),
//! `tests/stokes/janus.rs` (the Stokes route against Eq. 3 on the same concentration).

use crate::error::ParticleError;
use crate::problem::{c_sin, JanusSolution};
use janus_bem::integrate::{element_moments, TargetLocation};
use janus_bem::kernel::{Kernel, Source, Target};
use janus_bem::quadrature::gauss_legendre_unit;
use janus_core::{JanusParams, PlanarVelocity};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// `n_y / |y - x_s|`: the kernel whose element integrals give `int C_sin n dS`.
struct SinNormal;

impl Kernel for SinNormal {
    type Value = [f64; 3];
    fn eval(&self, t: &Target, s: &Source) -> [f64; 3] {
        let ir = 1.0 / (t.x - s.y).norm();
        [s.n.x * ir, s.n.y * ir, s.n.z * ir]
    }
}

/// Edge geometry on the 1-D reference `[0, 1]`: position and derivative from 2 or 3 nodes, projected
/// radially onto the unit sphere when the elements are (exact-sphere P2 geometry).
fn edge_map(
    nodes: &[Vector3<f64>],
    s: f64,
    project: bool,
) -> (Vector3<f64>, Vector3<f64>, [f64; 3]) {
    let (x, dx, phi) = edge_map_interpolated(nodes, s);
    if project {
        let r = x.norm();
        let xh = x / r;
        (xh, (dx - xh * xh.dot(&dx)) / r, phi)
    } else {
        (x, dx, phi)
    }
}

fn edge_map_interpolated(nodes: &[Vector3<f64>], s: f64) -> (Vector3<f64>, Vector3<f64>, [f64; 3]) {
    if nodes.len() == 3 {
        let phi = [
            (1.0 - s) * (1.0 - 2.0 * s),
            4.0 * s * (1.0 - s),
            s * (2.0 * s - 1.0),
        ];
        let dphi = [4.0 * s - 3.0, 4.0 - 8.0 * s, 4.0 * s - 1.0];
        let x = nodes[0] * phi[0] + nodes[1] * phi[1] + nodes[2] * phi[2];
        let dx = nodes[0] * dphi[0] + nodes[1] * dphi[1] + nodes[2] * dphi[2];
        (x, dx, phi)
    } else {
        (
            nodes[0] * (1.0 - s) + nodes[1] * s,
            nodes[1] - nodes[0],
            [1.0 - s, s, 0.0],
        )
    }
}

/// Adaptive integral over `[s0, s1]` of `alpha C_sin(x(s)) * (x'(s), x'(s) x n)`.
#[allow(clippy::too_many_arguments)]
fn rim_sin(
    nodes: &[Vector3<f64>],
    project: bool,
    xs: &Vector3<f64>,
    s0: f64,
    s1: f64,
    depth: usize,
    g: &[(f64, f64)],
) -> (Vector3<f64>, Vector3<f64>) {
    let (xm, dxm, _) = edge_map(nodes, 0.5 * (s0 + s1), project);
    let len = dxm.norm() * (s1 - s0);
    if depth < 30 && (xm - xs).norm() < 2.0 * len {
        let m = 0.5 * (s0 + s1);
        let (a1, b1) = rim_sin(nodes, project, xs, s0, m, depth + 1, g);
        let (a2, b2) = rim_sin(nodes, project, xs, m, s1, depth + 1, g);
        return (a1 + a2, b1 + b2);
    }
    let (mut rt, mut rn) = (Vector3::zeros(), Vector3::zeros());
    for &(t, w) in g {
        let s = s0 + (s1 - s0) * t;
        let (x, dx, _) = edge_map(nodes, s, project);
        let (c, _) = c_sin(&x, xs);
        let ww = w * (s1 - s0) * c;
        rt += dx * ww;
        rn += dx.cross(&x.normalize()) * ww;
    }
    (rt, rn)
}

impl JanusSolution<'_> {
    /// The reciprocal-theorem velocity of the particle `params` (mobility ratio `beta`, scaled by `u0`;
    /// its chi must be the mesh's).
    pub fn velocity(&self, params: &JanusParams) -> Result<PlanarVelocity, ParticleError> {
        self.check_chi(params)?;
        let (beta, u0) = (params.beta(), params.u0());
        let space = self.bem.operator().space();
        if !self.bem.is_sphere() {
            return Err(ParticleError::Eq3NeedsSphere {
                elements: space.elements().len(),
            });
        }
        let alpha = self.sing.alpha;
        let nb = space.order().nodes();
        // S_E, S_A.
        let mut s_cap = [Vector3::zeros(), Vector3::zeros()];
        let target = Target {
            x: self.xs,
            n: Vector3::zeros(),
        };
        for (e, el) in space.prepared().iter().enumerate() {
            let ul = space.local(e, &self.u);
            let mut acc = Vector3::zeros();
            for q in el.regular_points() {
                let c: f64 = (0..nb).map(|a| q.n[a] * ul[a]).sum();
                acc += q.source.n * (q.w * c);
            }
            if alpha != 0.0 {
                let m = element_moments(
                    &SinNormal,
                    &target,
                    el,
                    TargetLocation::Off,
                    space.quadrature(),
                );
                for ma in m.iter().take(nb) {
                    acc += Vector3::new(ma[0], ma[1], ma[2]) * alpha;
                }
            }
            s_cap[space.groups()[e].min(1)] += acc * 2.0;
        }
        if let Some(r) = self.rim {
            // S vanishes on the rim, so only the cap integrals take it (by its graded rule).
            for (g, sc) in s_cap.iter_mut().enumerate() {
                *sc += r.normal_moment(Some(g)) * 2.0;
            }
        }
        // Rim integrals R_t, R_nu along the emitting elements' rim edges.
        let g = gauss_legendre_unit(8);
        let project = matches!(
            space.prepared().first().map(|el| el.geom.surface),
            Some(janus_bem::Surface::Sphere { .. })
        );
        let (mut r_t, mut r_nu) = (Vector3::zeros(), Vector3::zeros());
        for edge in self.bem.rim() {
            let (e, [a, b]) = (edge.element, edge.corners);
            let el = &space.prepared()[e];
            let ul = space.local(e, &self.u);
            let (nodes, uvals): (Vec<Vector3<f64>>, Vec<f64>) = if let Some(m) = edge.mid {
                (
                    vec![
                        el.geom.nodes[a].coords,
                        el.geom.nodes[m].coords,
                        el.geom.nodes[b].coords,
                    ],
                    vec![ul[a], ul[m], ul[b]],
                )
            } else {
                (
                    vec![el.geom.nodes[a].coords, el.geom.nodes[b].coords],
                    vec![ul[a], ul[b]],
                )
            };
            for &(s, w) in &g {
                let (x, dx, phi) = edge_map(&nodes, s, project);
                let c: f64 = uvals.iter().zip(phi).map(|(u, p)| u * p).sum();
                r_t += dx * (w * c);
                r_nu += dx.cross(&x.normalize()) * (w * c);
            }
            if alpha != 0.0 {
                let (rt, rn) = rim_sin(&nodes, project, &self.xs, 0.0, 1.0, 0, &g);
                r_t += rt * alpha;
                r_nu += rn * alpha;
            }
        }
        let mut u_mesh = (s_cap[0] + s_cap[1] * beta + r_nu * (1.0 - beta)) / (2.0 * PI);
        if let Some(f) = self.flux {
            u_mesh += f.velocity(beta);
        }
        let w_mesh = r_t * (0.75 * (1.0 - beta) / PI);
        let u = self.frame.to_global(&u_mesh) * u0;
        let w = self.frame.to_global(&w_mesh) * u0;
        Ok(PlanarVelocity {
            u_r: u.x,
            u_phi: u.y,
            omega_z: w.z,
        })
    }
}
