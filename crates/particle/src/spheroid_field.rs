//! The concentration and the flow around the Janus spheroid (or sphere) of
//! [`AxisymmetricStokesJanus`] when the whole problem is axisymmetric: the singularity on the symmetry
//! axis (`sin Theta = 0`) or absent (`alpha = 0`), so that every field is the azimuthal mode 0 and the
//! axisymmetric solvers give it exactly (no mode truncation).
//!
//! Conventions of [`crate::axisymmetric_stokes`]: the mesh frame has `d-hat = +z` and the particle's
//! centre at the origin; the singularity sits at `x_s = -R (0, 0, cos Theta)` in it ([`Frame`]);
//! points and vectors are given and returned in the global frame `(R-hat, phi-hat, z-hat)` from the
//! particle centre ([`Frame::to_mesh`], [`Frame::to_global`]); lengths in `a` (the equal-volume
//! sphere's radius), concentration in `C0`, velocities in `U0`.
//!
//! - **Concentration**: `C(x) = alpha (1/|x - x_s| + C'_src(x)) + C'_flux(x)`, the exterior values of
//!   the two Neumann solutions of the velocity chain (mode 0; [`janus_bem::axisymmetric::neumann`]'s
//!   representation formula).
//! - **Flow**: the slip `u_s = -2 b grad_s C` of the same chain, the full Stokes route
//!   ([`AxisymmetricStokes::solve_full`]: the traction `f` and the rigid motion `(U_z, Omega_z)`), then
//!   `u(x) = -(V f)(x) - (D u_S)(x)` with the surface velocity `u_S = u_s + U + Omega x x`
//!   ([`janus_bem::axisymmetric::stokes_field`]): the lab-frame flow (fluid at rest at infinity); the
//!   co-moving one subtracts the particle's rigid motion `U + Omega x x`.
//!
//! Off-axis singularities (`|sin Theta| > 1e-12` with `alpha != 0`) need the modes `m >= 2` of the
//! field, which the velocity chain does not carry: they are refused with
//! [`ParticleError::InvalidParameter`] naming Theta.
//!
//! Accuracy (the tests): the concentration matches the separable references (the point source's
//! spheroidal-harmonic image and the Janus spheroid's flux series) to 2.4e-14 (relative) at exterior
//! points from 0.05 off the surface to 20 (aspects 1/2, 2); the flow is the representation formula's
//! (4e-11 of the surface velocity against closed forms on the sphere,
//! [`janus_bem::axisymmetric::stokes_field`]) and tends to the surface velocity (here 2.8e-7 of its
//! largest value at `1e-6` off the surface, the normal derivative times the distance; the co-moving
//! flow to the slip alike); the velocity of the two Stokes routes agrees to 2e-12 and matches the
//! separable reference to 4e-11 (aspect 2, `R = 3`). Cost: the set-up of [`AxisymmetricStokesJanus`]
//! (6 to 7 s per aspect), then 20 ms per configuration and about 1.1 ms of one core per point for the
//! concentration (two Laplace rows) and as much for the flow (one Stokes row of the ~740 slip nodes):
//! the 200 x 200 grid of `docs/scenes/spheroid_trap.toml` in 23 s + 22 s on 2 shared cores.
//!
//! Tested by: the root `tests/spheroid/field.rs` (`concentration_matches_the_separable_references`,
//! `flow_meets_the_surface_velocity_and_the_particle_moves_with_it`,
//! `off_axis_singularities_and_interior_points_are_refused`).

use crate::axisymmetric_stokes::AxisymmetricStokesJanus;
use crate::error::ParticleError;
use crate::frame::Frame;
use crate::seam::FieldFrame;
use janus_bem::axisymmetric::{
    AxisymmetricData, AxisymmetricSolution, AxisymmetricStokes, ModeVelocity,
};
use janus_bem::BemError;
use janus_core::{JanusParams, PlanarVelocity};
use nalgebra::Vector3;
use rayon::prelude::*;

/// The largest `|sin Theta|` treated as on the axis.
pub const ON_AXIS_TOLERANCE: f64 = 1e-12;

/// The fields at one exterior point (global frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldValue {
    /// `C` (in `C0`).
    pub concentration: f64,
    /// `u` (in `U0`; lab or co-moving as asked).
    pub flow: Vector3<f64>,
}

/// One axisymmetric configuration of the Janus spheroid, solved: the Neumann solutions, the slip, the
/// traction and the rigid motion (module doc).
#[derive(Debug)]
pub struct SpheroidFields<'a> {
    janus: &'a AxisymmetricStokesJanus,
    frame: Frame,
    alpha: f64,
    u0: f64,
    /// The singularity in the mesh frame `(rho, z)` (`rho = 0`).
    source: [f64; 2],
    src: Option<AxisymmetricSolution>,
    flux: AxisymmetricSolution,
    surface_velocity: Vec<[f64; 3]>,
    traction: Vec<[f64; 3]>,
    mode_velocity: ModeVelocity,
    resistance_velocity: ModeVelocity,
}

impl<'a> SpheroidFields<'a> {
    /// Solve the configuration `params` (its chi must be the particle's), singularity of strength
    /// `alpha` at distance `r` and orientation `theta`, on the axis or `alpha = 0`.
    pub fn new(
        janus: &'a AxisymmetricStokesJanus,
        params: &JanusParams,
        alpha: f64,
        r: f64,
        theta: f64,
    ) -> Result<Self, ParticleError> {
        if params.chi() != janus.chi() {
            return Err(ParticleError::ChiMismatch {
                params: params.chi(),
                mesh: janus.chi(),
            });
        }
        if !theta.is_finite() {
            return Err(ParticleError::InvalidParameter {
                name: "theta",
                value: theta,
                reason: "must be finite",
            });
        }
        if alpha != 0.0 && theta.sin().abs() > ON_AXIS_TOLERANCE {
            return Err(ParticleError::InvalidParameter {
                name: "theta",
                value: theta,
                reason: "the spheroid's fields need the singularity on the symmetry axis (sin Theta = 0, to 1e-12) or alpha = 0: off the axis the field has azimuthal modes beyond 0 and 1",
            });
        }
        // Checks alpha, r, theta and the gap.
        let modes = janus.concentration_modes(alpha, r, theta, true)?;
        let frame = Frame::new(theta);
        let xs = frame.singularity(r);
        let source = [0.0, xs.z];
        let mer = *janus.meridian();
        let stokes = stokes0(janus)?;
        let src_op = janus.source_operator(0).ok_or(missing("source operator"))?;
        let src = if alpha != 0.0 {
            let nodal = src_op
                .panels()
                .nodes()
                .iter()
                .map(|&t| {
                    -crate::axisymmetric_stokes::point_source_modes(&mer, source, t).normal[0]
                })
                .collect();
            Some(src_op.solve(&AxisymmetricData {
                nodal,
                rings: vec![],
            })?)
        } else {
            None
        };
        let flux_op = janus.flux_operator();
        let t_rim = janus.rim_angle();
        let flux = flux_op.solve(&AxisymmetricData {
            nodal: flux_op
                .panels()
                .nodes()
                .iter()
                .map(|&t| {
                    if t < t_rim {
                        -1.0
                    } else {
                        janus.absorbing_flux()
                    }
                })
                .collect(),
            rings: vec![],
        })?;
        let beta = params.beta();
        let slip: Vec<[f64; 3]> = modes
            .t
            .iter()
            .enumerate()
            .map(|(j, &t)| {
                let b = if t < t_rim { 1.0 } else { beta };
                let [tr, tz] = mer.tangent(t);
                let ds = -2.0 * b * modes.derivative[0][j] / mer.speed(t);
                [ds * tr, 0.0, ds * tz]
            })
            .collect();
        let sol = stokes.solve_full(&slip)?;
        let resistance_velocity = stokes.velocity_reciprocal(&slip)?;
        let surface_velocity = stokes.surface_velocity(&slip, sol.velocity)?;
        Ok(Self {
            janus,
            frame,
            alpha,
            u0: params.u0(),
            source,
            src,
            flux,
            surface_velocity,
            traction: sol.traction,
            mode_velocity: sol.velocity,
            resistance_velocity,
        })
    }

    fn planar(&self, v: ModeVelocity) -> PlanarVelocity {
        let u = self.frame.to_global(&Vector3::new(0.0, 0.0, v.translation)) * self.u0;
        let w = self.frame.to_global(&Vector3::new(0.0, 0.0, v.rotation)) * self.u0;
        PlanarVelocity::new(u.x, u.y, w.z)
    }

    /// The particle's rigid motion by the full route (global frame, `U0` units; on the axis `U_phi`
    /// and `Omega_z` vanish).
    pub fn velocity(&self) -> PlanarVelocity {
        self.planar(self.mode_velocity)
    }

    /// The same by the resistance route (a check: agrees with [`Self::velocity`] to 1e-11).
    pub fn resistance_velocity(&self) -> PlanarVelocity {
        self.planar(self.resistance_velocity)
    }

    /// The particle's translation and rotation vectors (global frame, `U0` units).
    fn rigid_global(&self) -> (Vector3<f64>, Vector3<f64>) {
        let v = self.mode_velocity;
        (
            self.frame.to_global(&Vector3::new(0.0, 0.0, v.translation)) * self.u0,
            self.frame.to_global(&Vector3::new(0.0, 0.0, v.rotation)) * self.u0,
        )
    }

    /// The surface velocity amplitudes `(u_rho, u_phi, u_z)` at the slip nodes (mesh frame, slip plus
    /// rigid motion, `U0` factored out).
    pub fn surface_velocity(&self) -> &[[f64; 3]] {
        &self.surface_velocity
    }

    /// The traction amplitudes at the slip nodes (mesh frame, viscosity 1, `U0` factored out).
    pub fn traction(&self) -> &[[f64; 3]] {
        &self.traction
    }

    /// `true` if the global point `x` (from the particle centre) lies strictly outside the particle.
    pub fn is_exterior(&self, x: &Vector3<f64>) -> bool {
        let m = self.frame.to_mesh(x);
        let mer = self.janus.meridian();
        (m.x.hypot(m.y) / mer.b()).powi(2) + (m.z / mer.c()).powi(2) > 1.0
    }

    /// The mesh-frame cylindrical coordinates `(rho, z)` and azimuth of a global point, checked.
    fn cylindrical(&self, x: &Vector3<f64>) -> Result<([f64; 2], f64), ParticleError> {
        for (name, value) in [("x", x.x), ("y", x.y), ("z", x.z)] {
            if !value.is_finite() {
                return Err(ParticleError::InvalidParameter {
                    name,
                    value,
                    reason: "a field point must be finite",
                });
            }
        }
        if !self.is_exterior(x) {
            let mer = self.janus.meridian();
            let m = self.frame.to_mesh(x);
            return Err(ParticleError::Bem(BemError::NotExterior {
                point: [x.x, x.y, x.z],
                distance: (m.x.hypot(m.y) / mer.b()).powi(2) + (m.z / mer.c()).powi(2) - 1.0,
            }));
        }
        let m = self.frame.to_mesh(x);
        let rho = m.x.hypot(m.y);
        let phi = if rho > 0.0 { m.y.atan2(m.x) } else { 0.0 };
        Ok(([rho, m.z], phi))
    }

    /// `C` at the global point `x` outside the particle (in `C0`). The singularity itself gives an
    /// infinite value.
    pub fn concentration(&self, x: &Vector3<f64>) -> Result<f64, ParticleError> {
        let (p, _) = self.cylindrical(x)?;
        Ok(self.concentration_at(p))
    }

    fn concentration_at(&self, p: [f64; 2]) -> f64 {
        let mut c = self.janus.flux_operator().exterior(&self.flux, p);
        if let (Some(sol), Some(op)) = (&self.src, self.janus.source_operator(0)) {
            let d = (p[0] - self.source[0]).hypot(p[1] - self.source[1]);
            c += self.alpha * (1.0 / d + op.exterior(sol, p));
        }
        c
    }

    /// `u` at the global point `x` outside the particle (in `U0`, global frame).
    pub fn flow(&self, x: &Vector3<f64>, frame: FieldFrame) -> Result<Vector3<f64>, ParticleError> {
        let (p, phi) = self.cylindrical(x)?;
        self.flow_at(x, p, phi, frame)
    }

    fn flow_at(
        &self,
        x: &Vector3<f64>,
        p: [f64; 2],
        phi: f64,
        frame: FieldFrame,
    ) -> Result<Vector3<f64>, ParticleError> {
        let stokes = stokes0(self.janus)?;
        let row = stokes.exterior_row(p)?;
        let [ur, up, uz] =
            stokes.exterior_velocity_from(&row, &self.surface_velocity, &self.traction)?;
        let (s, c) = phi.sin_cos();
        let mesh = Vector3::new(ur * c - up * s, ur * s + up * c, uz);
        let lab = self.frame.to_global(&mesh) * self.u0;
        Ok(match frame {
            FieldFrame::Lab => lab,
            FieldFrame::CoMoving => {
                let (u, w) = self.rigid_global();
                lab - u - w.cross(x)
            }
        })
    }

    /// Both fields at the global point `x` outside the particle.
    pub fn at(&self, x: &Vector3<f64>, frame: FieldFrame) -> Result<FieldValue, ParticleError> {
        let (p, phi) = self.cylindrical(x)?;
        Ok(FieldValue {
            concentration: self.concentration_at(p),
            flow: self.flow_at(x, p, phi, frame)?,
        })
    }

    /// [`Self::at`] at many points in parallel: `None` for a point on or inside the particle (or not
    /// finite); other errors are returned.
    pub fn evaluate(
        &self,
        points: &[Vector3<f64>],
        frame: FieldFrame,
    ) -> Result<Vec<Option<FieldValue>>, ParticleError> {
        points
            .par_iter()
            .map(|x| {
                if !(x.iter().all(|v| v.is_finite()) && self.is_exterior(x)) {
                    return Ok(None);
                }
                self.at(x, frame).map(Some)
            })
            .collect()
    }
}

fn missing(what: &'static str) -> ParticleError {
    ParticleError::InvalidParameter {
        name: what,
        value: 0.0,
        reason: "the particle has no mode-0 operator",
    }
}

fn stokes0(janus: &AxisymmetricStokesJanus) -> Result<&AxisymmetricStokes, ParticleError> {
    janus.stokes_operator(0).ok_or(missing("Stokes operator"))
}
