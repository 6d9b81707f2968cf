//! The Janus particle's rigid-body velocities through the Stokes BEM: the Laplace BEM slip
//! `u_s = -2 (b/b_e) grad_s C` fed to the resistance (reciprocal-theorem) route of
//! [`janus_bem::stokes::StokesProblem`] on the particle's own Janus-conforming mesh.
//!
//! The Stokes problem is assembled, factored and its six rigid-body tractions `f^(k)` solved once per
//! mesh; each configuration (singularity position, `beta`, `u0`) then costs one Laplace solve and the
//! O(N) integral `R [U; Omega] = int_S u_s . f^(k) dS`.
//!
//! **Without differentiating C** ([`StokesRoute::velocity`]): the slip `-2 b grad_s C` has a log
//! singularity at the rim (the flux jumps there), so its samples (a recovered gradient) are poor near
//! it. Instead each element is integrated by parts on its own curved geometry,
//!
//!   `int_e grad_s C . f dS = oint_(d e) C f . nu_e dl - int_e C div_s(P_e f) dS`,
//!
//! with `P_e = I - n n^T` the element's tangential projector and `nu_e` its outward conormal; summed
//! with the weights `b_e` this is exact on the piecewise-smooth discrete surface (the edge terms keep
//! the normal kinks between elements and the jump of `b` at the rim). `f^(k)` and `div_s(P_e f^(k))`
//! (central differences in reference coordinates) are precomputed per mesh; a configuration needs only
//! `C` at fixed points: `alpha / |x - x_s|` (exact) plus the interpolant of `C'`. Nothing here assumes a
//! sphere; on the sphere the route reduces to Eq. 3 (compare [`JanusSolution::velocity`]).
//!
//! [`StokesRoute::velocity_sampled`] is the naive alternative (the recovered slip at the 7-point rule
//! of every element), kept as a diagnostic.
//!
//! Tested by: the root `tests/stokes/janus.rs`
//! (`janus_velocities_through_the_stokes_solver_match_the_series`: by-parts route against the series
//! and against Eq. 3, `u0` scaling; `janus_velocities_for_unequal_caps`), `crates/scene/tests/stl.rs`
//! (a general mesh).

use crate::error::ParticleError;
use crate::frame::Frame;
use crate::problem::{JanusBem, JanusSolution};
use janus_bem::element::{shape, MappedPoint};
use janus_bem::field::locate_radial;
use janus_bem::quadrature::{collapsed_gauss, gauss_legendre_unit, triangle_degree5};
use janus_bem::stokes::{RigidVelocity, SlipSample, StokesOptions, StokesProblem};
use janus_bem::BoundarySpace;
use janus_core::{JanusParams, PlanarVelocity};
use janus_mesh::{janus_sphere, Cap, JanusOptions, QuadMesh, Shape};
use nalgebra::{Point3, Vector3, Vector6};
use rayon::prelude::*;

/// Gauss points per element edge of the by-parts rule.
const EDGE_POINTS: usize = 10;
/// Collapsed-Gauss points per direction of the by-parts interior rule.
const INTERIOR_POINTS: usize = 10;
/// Reference-coordinate step of the central differences.
const FD_STEP: f64 = 1e-4;

/// One point of the by-parts rule: where `C` is needed and what it is multiplied by per mode.
#[derive(Debug, Clone, Copy)]
struct ByPartsPoint {
    /// Stokes element.
    element: usize,
    /// Position (mesh frame).
    x: Vector3<f64>,
    /// `w f^(k) . nu` (edge points) or `-w div_s(P f^(k))` (interior points).
    weight: [f64; 6],
    /// Laplace element containing the point's radial projection, and its shape functions there.
    c_element: usize,
    c_shape: [f64; 6],
}

impl ByPartsPoint {
    /// The point `m` of Stokes element `e` with `C` from the same element (the Laplace mesh is the Stokes
    /// mesh; [`by_parts_rule`] relocates the points otherwise).
    fn on_own_element(e: usize, m: &MappedPoint, weight: [f64; 6]) -> Self {
        Self {
            element: e,
            x: m.x,
            weight,
            c_element: e,
            c_shape: m.shape.n,
        }
    }
}

/// Which mesh the Stokes problem lives on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StokesMesh {
    /// The Laplace solve's own mesh and geometry.
    Same,
    /// A Janus-conforming curved P2 mesh of its own ring level (usually coarser than the Laplace
    /// mesh: the reciprocal integral needs less resolution than the concentration), optionally with the
    /// exact spherical geometry ([`BoundarySpace::quadratic_on_sphere`]). `C` is interpolated from the
    /// Laplace mesh at the points of the by-parts rule (located once per mesh pair).
    Janus {
        /// Ring-generator level of `janus_mesh::janus_sphere`.
        level: u32,
        /// Exact spherical geometry instead of the P2 interpolant.
        exact_sphere: bool,
    },
}

/// The factored Stokes problem on a Janus particle's mesh.
#[derive(Debug)]
pub struct StokesRoute {
    problem: StokesProblem,
    chi: f64,
    points: Vec<ByPartsPoint>,
    /// Nodes of the Laplace space (to check a solution's length).
    laplace_dofs: usize,
    /// Laplace element connectivity (first `laplace_nb` entries).
    laplace_elements: Vec<[usize; 6]>,
    laplace_nb: usize,
    same: bool,
    /// `C_sin` at the radial projection onto the unit sphere (built-in sphere) or at the point itself.
    project: bool,
}

fn traction_at(space: &BoundarySpace, f: &[f64], e: usize, shape: &[f64; 6]) -> Vector3<f64> {
    let dofs = &space.elements()[e];
    let mut v = Vector3::zeros();
    for a in 0..space.order().nodes() {
        let j = dofs[a];
        v += Vector3::new(f[3 * j], f[3 * j + 1], f[3 * j + 2]) * shape[a];
    }
    v
}

/// `P_e f` at reference point `(xi, eta)` of element `e`.
fn projected(space: &BoundarySpace, f: &[f64], e: usize, xi: f64, eta: f64) -> Vector3<f64> {
    let m = space.prepared()[e].geom.map(xi, eta);
    let n = m.normal();
    let v = traction_at(space, f, e, &m.shape.n);
    v - n * n.dot(&v)
}

fn by_parts_rule(
    problem: &StokesProblem,
    laplace: Option<&BoundarySpace>,
) -> Result<Vec<ByPartsPoint>, ParticleError> {
    let space = problem.space();
    let modes: Vec<&[f64]> = (0..6)
        .map(|k| problem.mode_traction(k))
        .collect::<Option<Vec<_>>>()
        .ok_or(ParticleError::InvalidParameter {
            name: "mode",
            value: 6.0,
            reason: "the Stokes problem has fewer than six rigid modes",
        })?;
    let interior = collapsed_gauss(INTERIOR_POINTS);
    let edge = gauss_legendre_unit(EDGE_POINTS);
    let corners = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    let h = FD_STEP;
    let mut out = Vec::new();
    for (e, el) in space.prepared().iter().enumerate() {
        let g = &el.geom;
        for q in &interior {
            let m = g.map(q.xi, q.eta);
            let (g11, g12, g22) = (
                m.t_xi.dot(&m.t_xi),
                m.t_xi.dot(&m.t_eta),
                m.t_eta.dot(&m.t_eta),
            );
            let det = g11 * g22 - g12 * g12;
            let a_xi = (m.t_xi * g22 - m.t_eta * g12) / det;
            let a_eta = (m.t_eta * g11 - m.t_xi * g12) / det;
            let w = q.w * m.jacobian();
            let mut weight = [0.0; 6];
            for (k, f) in modes.iter().enumerate() {
                let d_xi = (projected(space, f, e, q.xi + h, q.eta)
                    - projected(space, f, e, q.xi - h, q.eta))
                    / (2.0 * h);
                let d_eta = (projected(space, f, e, q.xi, q.eta + h)
                    - projected(space, f, e, q.xi, q.eta - h))
                    / (2.0 * h);
                weight[k] = -w * (a_xi.dot(&d_xi) + a_eta.dot(&d_eta));
            }
            out.push(ByPartsPoint::on_own_element(e, &m, weight));
        }
        for (ia, ib) in [(0, 1), (1, 2), (2, 0)] {
            let (pa, pb): ([f64; 2], [f64; 2]) = (corners[ia], corners[ib]);
            for &(s, ws) in &edge {
                let xi = pa[0] + s * (pb[0] - pa[0]);
                let eta = pa[1] + s * (pb[1] - pa[1]);
                let m = g.map(xi, eta);
                let t = m.t_xi * (pb[0] - pa[0]) + m.t_eta * (pb[1] - pa[1]);
                let nu = t.cross(&m.normal()).normalize();
                let w = ws * t.norm();
                let mut weight = [0.0; 6];
                for (k, f) in modes.iter().enumerate() {
                    weight[k] = w * traction_at(space, f, e, &m.shape.n).dot(&nu);
                }
                out.push(ByPartsPoint::on_own_element(e, &m, weight));
            }
        }
    }
    if let Some(lap) = laplace {
        let located: Vec<Option<(usize, [f64; 2])>> =
            out.par_iter().map(|p| locate_radial(lap, p.x)).collect();
        for (p, loc) in out.iter_mut().zip(located) {
            let (e, xi) = loc.ok_or(ParticleError::InvalidParameter {
                name: "by-parts point",
                value: p.x.norm(),
                reason: "not located on the Laplace mesh",
            })?;
            p.c_element = e;
            p.c_shape = shape(lap.order(), xi[0], xi[1]).n;
        }
    }
    Ok(out)
}

impl StokesRoute {
    /// Assemble and factor the Stokes problem on `bem`'s own mesh ([`StokesMesh::Same`]).
    pub fn new(bem: &JanusBem, opts: &StokesOptions) -> Result<Self, ParticleError> {
        Self::with_mesh(bem, StokesMesh::Same, opts)
    }

    /// Assemble and factor the Stokes problem on the chosen mesh.
    pub fn with_mesh(
        bem: &JanusBem,
        mesh: StokesMesh,
        opts: &StokesOptions,
    ) -> Result<Self, ParticleError> {
        let lap = bem.operator().space();
        let space = match mesh {
            StokesMesh::Same => lap.clone(),
            StokesMesh::Janus { level, .. } if !bem.is_sphere() => {
                return Err(ParticleError::StokesMeshNeedsSphere { level })
            }
            StokesMesh::Janus {
                level,
                exact_sphere,
            } => {
                let chi = bem.chi();
                let flat = janus_sphere(&JanusOptions::new(chi, level))?;
                let q = QuadMesh::from_flat(&flat, &Shape::JanusSphere { chi })?;
                let groups: Vec<usize> = q
                    .caps()
                    .map(|c| {
                        c.iter()
                            .map(|c| match c {
                                Cap::Emitting => 0,
                                Cap::Absorbing => 1,
                            })
                            .collect()
                    })
                    .unwrap_or_default();
                let quad = lap.quadrature();
                let s = if exact_sphere {
                    BoundarySpace::quadratic_on_sphere(&q, Point3::origin(), 1.0, quad)?
                } else {
                    BoundarySpace::quadratic(&q, quad)?
                };
                s.with_groups(groups)?
            }
        };
        if space.groups().len() != space.elements().len() {
            return Err(ParticleError::NoCapLabels);
        }
        let problem = StokesProblem::new(space, opts)?;
        let same = mesh == StokesMesh::Same;
        let points = by_parts_rule(&problem, if same { None } else { Some(lap) })?;
        Ok(Self {
            problem,
            chi: bem.chi(),
            points,
            laplace_dofs: lap.n_dofs(),
            laplace_elements: lap.elements().to_vec(),
            laplace_nb: lap.order().nodes(),
            same,
            project: bem.is_sphere(),
        })
    }

    /// The Stokes problem (resistance matrix, timings, mode tractions).
    pub fn problem(&self) -> &StokesProblem {
        &self.problem
    }

    /// The slip of `sol` for the particle `params` (its mobility ratio; units of its `U0`) at the
    /// 7-point rule of every element, mesh frame.
    pub fn slip_samples(
        &self,
        sol: &JanusSolution<'_>,
        params: &JanusParams,
    ) -> Result<Vec<SlipSample>, ParticleError> {
        self.check_chi(params)?;
        let beta = params.beta();
        if !self.same {
            return Err(ParticleError::SampledSlipNeedsSameMesh {
                stokes_elements: self.problem.space().elements().len(),
            });
        }
        let rule = triangle_degree5();
        let ne = self.problem.space().elements().len();
        let samples = sol.surface_samples()?;
        if samples.len() != ne * rule.len() {
            return Err(ParticleError::InvalidParameter {
                name: "surface samples",
                value: samples.len() as f64,
                reason: "the solution is not on this route's mesh (7 samples per element expected)",
            });
        }
        let frame = Frame::new(sol.singularity().theta);
        Ok(samples
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let q = &rule[i % rule.len()];
                let b = if s.emitting { 1.0 } else { beta };
                SlipSample {
                    element: i / rule.len(),
                    xi: [q.xi, q.eta],
                    w: s.w,
                    slip: frame.to_mesh(&(s.grad * (-2.0 * b))),
                }
            })
            .collect())
    }

    /// `U` and `Omega` (mesh frame, units `U0` and `U0/a`) of the particle `params` (its mobility ratio)
    /// by the by-parts rule (module doc).
    pub fn rigid_velocity(
        &self,
        sol: &JanusSolution<'_>,
        params: &JanusParams,
    ) -> Result<RigidVelocity, ParticleError> {
        self.check_chi(params)?;
        let beta = params.beta();
        let space = self.problem.space();
        if sol.u.len() != self.laplace_dofs {
            return Err(ParticleError::InvalidParameter {
                name: "solution length",
                value: sol.u.len() as f64,
                reason: "the solution is not on this route's mesh",
            });
        }
        let sing = sol.singularity();
        let xs = Frame::new(sing.theta).singularity(sing.r);
        let groups = space.groups();
        let nb = self.laplace_nb;
        let mut rhs = Vector6::<f64>::zeros();
        for p in &self.points {
            let dofs = &self.laplace_elements[p.c_element];
            let at = if self.project { p.x.normalize() } else { p.x };
            let mut c = sing.alpha / (at - xs).norm();
            for (&j, &phi) in dofs.iter().zip(&p.c_shape).take(nb) {
                c += sol.u[j] * phi;
            }
            c += sol
                .known_part(&at, &at.normalize(), groups[p.element] == 0)
                .0;
            let b = if groups[p.element] == 0 { 1.0 } else { beta };
            for k in 0..6 {
                rhs[k] += -2.0 * b * c * p.weight[k];
            }
        }
        if let Some(k) = (0..6).find(|&k| !rhs[k].is_finite()) {
            return Err(ParticleError::InvalidParameter {
                name: "reciprocal integral",
                value: rhs[k],
                reason: "non-finite (check the concentration)",
            });
        }
        Ok(self.problem.velocity_from_generalized(&rhs))
    }

    /// The naive route: the recovered slip sampled at the 7-point rule of every element (diagnostic).
    pub fn rigid_velocity_sampled(
        &self,
        sol: &JanusSolution<'_>,
        params: &JanusParams,
    ) -> Result<RigidVelocity, ParticleError> {
        let samples = self.slip_samples(sol, params)?;
        Ok(self.problem.velocity_from_samples(&samples)?)
    }

    /// The velocities of the particle `params` in the series' global frame, scaled by its `u0`
    /// (by-parts rule).
    pub fn velocity(
        &self,
        sol: &JanusSolution<'_>,
        params: &JanusParams,
    ) -> Result<PlanarVelocity, ParticleError> {
        Ok(planar(sol, &self.rigid_velocity(sol, params)?, params))
    }

    /// [`StokesRoute::velocity`] with the sampled slip (diagnostic).
    pub fn velocity_sampled(
        &self,
        sol: &JanusSolution<'_>,
        params: &JanusParams,
    ) -> Result<PlanarVelocity, ParticleError> {
        Ok(planar(
            sol,
            &self.rigid_velocity_sampled(sol, params)?,
            params,
        ))
    }

    /// The balance chi of `params` is this route's, else [`ParticleError::ChiMismatch`].
    fn check_chi(&self, params: &JanusParams) -> Result<(), ParticleError> {
        if params.chi() == self.chi {
            Ok(())
        } else {
            Err(ParticleError::ChiMismatch {
                params: params.chi(),
                mesh: self.chi,
            })
        }
    }

    /// The balance chi of the mesh.
    pub fn chi(&self) -> f64 {
        self.chi
    }
}

/// A mesh-frame rigid velocity `v` (units of `U0`) as the planar velocity of the series' global frame,
/// times `params.u0()`.
fn planar(sol: &JanusSolution<'_>, v: &RigidVelocity, params: &JanusParams) -> PlanarVelocity {
    let frame = Frame::new(sol.singularity().theta);
    let u = frame.to_global(&v.u) * params.u0();
    let w = frame.to_global(&v.omega) * params.u0();
    PlanarVelocity {
        u_r: u.x,
        u_phi: u.y,
        omega_z: w.z,
    }
}
