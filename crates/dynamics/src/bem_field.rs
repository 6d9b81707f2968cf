//! The boundary-element velocity source, and the BEM confirmation of fixed points.
//!
//! [`BemField`] gives (U_R, U_phi, Omega_z) at (R, Theta) from the Laplace BEM of `janus-particle`: the
//! surface concentration of the Janus particle next to the singularity on a curved P2, rim-conforming
//! mesh, its slip, and the sphere's reciprocal-theorem formulas (paper Eq. 3). The mesh and its LU
//! factorization are built once (they depend on chi only); every velocity is one more right-hand side
//! (the singularity moves, the mesh does not), so a trajectory of 1000 steps costs 1000 solves.
//!
//! The mesh is uniform: its accuracy degrades near contact, where the slip peaks over a width ~ R - 1
//! that a uniform mesh of edge h resolves only while R - 1 >> h (level 3: h ~ 0.15). Near-contact work
//! should use meshes refined toward the singularity (`janus validate` does this per scene).
//!
//! [`confirm_fixed_point`] evaluates the BEM at a fixed point found with the series on two meshes and
//! says whether its velocities vanish within the BEM's own error estimate.
//!
//! Tested by: `crates/dynamics/tests/lib.rs` (`bem_field_matches_series_and_confirms_a_fixed_point`).

use crate::error::{finite, DynamicsError};
use crate::field::VelocityField;
use crate::fixed_points::{FixedPoint, FixedPointKind};
use janus_core::PlanarVelocity;
use janus_particle::{JanusBem, MeshSpec, Singularity};
use serde::Serialize;

/// The BEM velocity field for one particle (chi, beta, U0) and singularity strength alpha.
#[derive(Debug)]
pub struct BemField {
    bem: JanusBem,
    level: u32,
    beta: f64,
    alpha: f64,
    u0: f64,
}

/// Mesh level used by `--velocity bem` (2034 DOF at chi = 0; about 1 s to assemble and factor).
pub const DEFAULT_BEM_LEVEL: u32 = 3;

impl BemField {
    /// Mesh, assemble and factor the particle of balance `chi` at mesh `level`.
    pub fn new(
        chi: f64,
        beta: f64,
        alpha: f64,
        u0: f64,
        level: u32,
    ) -> Result<Self, DynamicsError> {
        let (beta, alpha, u0) = (
            finite("beta", beta)?,
            finite("alpha", alpha)?,
            finite("u0", u0)?,
        );
        let bem = JanusBem::new(finite("chi", chi)?, &MeshSpec::new(level))?;
        Ok(Self {
            bem,
            level,
            beta,
            alpha,
            u0,
        })
    }

    /// Switch to another (beta, alpha, U0) on the same factorized mesh.
    pub fn set_parameters(&mut self, beta: f64, alpha: f64, u0: f64) -> Result<(), DynamicsError> {
        let (beta, alpha, u0) = (
            finite("beta", beta)?,
            finite("alpha", alpha)?,
            finite("u0", u0)?,
        );
        (self.beta, self.alpha, self.u0) = (beta, alpha, u0);
        Ok(())
    }

    /// Degrees of freedom of the mesh.
    pub fn dofs(&self) -> usize {
        self.bem.dofs()
    }
}

impl VelocityField for BemField {
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, DynamicsError> {
        let sol = self.bem.solve(Singularity {
            alpha: self.alpha,
            r,
            theta,
        })?;
        let v = sol.velocity(
            &janus_core::JanusParams::new(self.bem.chi(), self.beta, self.u0)
                .map_err(janus_particle::ParticleError::from)?,
        )?;
        if !v.is_finite() {
            return Err(DynamicsError::NonFiniteVelocity { r, theta });
        }
        Ok(v)
    }

    fn speed_scale(&self) -> f64 {
        self.u0.abs().max(1e-300)
    }

    fn describe(&self) -> String {
        format!(
            "Laplace BEM + reciprocal theorem (level {}, {} DOF): chi = {}, beta = {}, alpha = {}, U0 = {}",
            self.level,
            self.bem.dofs(),
            self.bem.chi(),
            self.beta,
            self.alpha,
            self.u0
        )
    }
}

/// The BEM at one fixed point, on a coarse and a fine mesh.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Confirmation {
    /// Degrees of freedom, coarse and fine.
    pub dof: [usize; 2],
    /// (dR/dt, U_phi, dTheta/dt) on the coarse mesh.
    pub coarse: [f64; 3],
    /// The same on the fine mesh.
    pub fine: [f64; 3],
    /// Error estimate of the fine values: the mesh change |fine - coarse|, per rate.
    pub err_est: [f64; 3],
    /// Whether every rate that vanishes at this kind of point has |fine| <= 2 err_est + 1e-9 |U0|.
    pub vanishes: bool,
    /// The rates that do not, if any.
    pub failing: Vec<&'static str>,
}

/// Names of the rates in [`Confirmation`].
pub const RATE_NAMES: [&str; 3] = ["dR/dt", "U_phi", "dTheta/dt"];

/// Which rates vanish: all three at a stationary point (U_phi by symmetry at Theta = 0, pi), dR/dt and
/// dTheta/dt at an orbiting one (U_phi is the orbit speed).
pub fn vanishing_rates(kind: FixedPointKind) -> [bool; 3] {
    match kind {
        FixedPointKind::Stationary => [true, true, true],
        FixedPointKind::Orbiting => [true, false, true],
    }
}

/// Evaluate the BEM fields `coarse` and `fine` (same particle and singularity) at the fixed point `p`.
pub fn confirm_fixed_point(
    coarse: &BemField,
    fine: &BemField,
    p: &FixedPoint,
) -> Result<Confirmation, DynamicsError> {
    let rates = |v: PlanarVelocity| [v.u_r, v.u_phi, v.theta_rate(p.r)];
    let vc = rates(coarse.velocity(p.r, p.theta)?);
    let vf = rates(fine.velocity(p.r, p.theta)?);
    let err_est = [0, 1, 2].map(|k| (vf[k] - vc[k]).abs());
    let floor = 1e-9 * fine.u0.abs();
    let check = vanishing_rates(p.kind);
    let failing: Vec<&'static str> = (0..3)
        .filter(|&k| check[k] && vf[k].abs() > 2.0 * err_est[k] + floor)
        .map(|k| RATE_NAMES[k])
        .collect();
    Ok(Confirmation {
        dof: [coarse.dofs(), fine.dofs()],
        coarse: vc,
        fine: vf,
        err_est,
        vanishes: failing.is_empty(),
        failing,
    })
}
