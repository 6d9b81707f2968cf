//! The Janus spheroid's velocity field: (U_R, U_phi, Omega_z) at (R, Theta) from the axisymmetric
//! Laplace and Stokes boundary-element solver of `janus-particle`
//! ([`AxisymmetricStokesJanus::spheroid`], resistance route).
//!
//! The particle is the equal-volume spheroid b^2 c = 1 (lengths in the radius a of the sphere of the
//! same volume), aspect ratio A = c / b in [1/4, 4], symmetry axis d-hat (semi-axis c along it), the
//! emitting cap above the plane at -chi c along d-hat, the absorbing cap's flux minus the area ratio
//! (zero net flux). The axis lies in the plane of R-hat and phi-hat, so the motion is planar and the
//! equations of motion are those of the sphere (paper Eq. 1, [`mod@crate::integrate`]): the field depends
//! on (R, Theta) only, with the conventions of [`crate::field`]. A = 1 is the unit sphere and
//! reproduces the series (paper Eq. 7).
//!
//! The solver (meridian panels, the two Laplace and two Stokes operators, the cap flux) depends on
//! (A, chi) only: it is built once per (A, chi) and kept in a process-wide cache ([`spheroid_solver`];
//! about 2.5 s release, 3 to 9 s on the dev profile on two shared cores), so every (beta, alpha, U0)
//! and every configuration reuses it; one velocity is two mode solves of the point source's
//! concentration and two reciprocal-theorem quadratures (about 4 ms).
//!
//! Domain: the singularity must be outside the particle. On the ray at orientation Theta the surface
//! is at the centre distance R_c(Theta) = (sin^2 Theta / b^2 + cos^2 Theta / c^2)^(-1/2) (the polar
//! radius of the meridian ellipse; 1 for the sphere), so the field is defined for R > R_c(Theta)
//! ([`VelocityField::contact_radius`]); contact in trajectories is the singularity-to-surface distance
//! ([`VelocityField::gap`], the solver's [`AxisymmetricStokesJanus::gap`]) falling to the margin, which
//! for a spheroid depends on Theta (R - 1 for the sphere). A singularity inside or on the surface is
//! [`DynamicsError::Bem`] carrying `ParticleError::SingularityInsideSpheroid` (or `SingularityInside`
//! for the sphere).
//!
//! Accuracy now: the solver matches the separable references to about 1e-10 relative at gaps of at
//! least 0.2 (`docs/spheroids.md`); at A = 1 the field matches the converged series to 3.7e-11
//! relative to the particle's speed (measured at R/a in [1.3, 20]), and the fixed points found on it
//! agree with the series' to 6e-11 relative in R, 1.2e-10 in Theta, 8e-10 in the eigenvalues
//! (measured, three of the paper's cases).
//!
//! Tested by: `crates/dynamics/tests/spheroid/mod.rs` (`sphere_limit_matches_the_series`,
//! `sphere_limit_fixed_points_match_the_series`, `contact_radius_and_gap_of_a_prolate_spheroid`,
//! `spheroid_field_mirror_symmetry`, `trajectory_contact_on_a_spheroid_is_at_the_gap_margin`,
//! `bad_inputs_are_typed_errors`), `crates/dynamics/src/spheroid_field.rs`
//! (`contact_radius_without_the_solver_is_on_the_ellipse`).

use crate::error::{finite, DynamicsError};
use crate::field::VelocityField;
use janus_core::{JanusParams, PlanarVelocity};
use janus_particle::{AxisymmetricStokesJanus, ParticleError};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// One solver per (aspect, chi) bits, each behind its own lock so that different shapes build in
/// parallel and the same shape is built once.
type Slot = Arc<Mutex<Option<Arc<AxisymmetricStokesJanus>>>>;

fn cache() -> &'static Mutex<HashMap<(u64, u64), Slot>> {
    static CACHE: OnceLock<Mutex<HashMap<(u64, u64), Slot>>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

/// The solver of the Janus spheroid of aspect ratio `aspect` and balance `chi`, built on first use and
/// cached for the life of the process (one set-up per (aspect, chi)).
pub fn spheroid_solver(
    aspect: f64,
    chi: f64,
) -> Result<Arc<AxisymmetricStokesJanus>, DynamicsError> {
    let (aspect, chi) = (finite("aspect", aspect)?, finite("chi", chi)?);
    // +0.0 and -0.0 are one shape.
    let key = ((aspect + 0.0).to_bits(), (chi + 0.0).to_bits());
    let slot = {
        let mut map = cache().lock().unwrap_or_else(|e| e.into_inner());
        map.entry(key).or_default().clone()
    };
    let mut guard = slot.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(s) = guard.as_ref() {
        return Ok(s.clone());
    }
    let solver = Arc::new(AxisymmetricStokesJanus::spheroid(aspect, chi)?);
    *guard = Some(solver.clone());
    Ok(solver)
}

/// R_c(Theta) of the equal-volume spheroid of aspect ratio `aspect` (semi-axes b = A^(-1/3) across,
/// c = A^(2/3) along d-hat, so b^2 c = 1): the centre distance at which a singularity on the ray at
/// orientation `theta` lies on the surface, (sin^2 Theta / b^2 + cos^2 Theta / c^2)^(-1/2). Geometry
/// only, without the solver's set-up (seconds), so that a start inside the particle is refused first.
pub fn spheroid_contact_radius(aspect: f64, theta: f64) -> Result<f64, DynamicsError> {
    let a = finite("aspect", aspect)?;
    if a <= 0.0 {
        return Err(DynamicsError::OutOfRange {
            name: "aspect",
            value: a,
            requirement: "must be > 0",
        });
    }
    let theta = finite("theta", theta)?;
    if a == 1.0 {
        return Ok(1.0);
    }
    let (b, c) = (a.powf(-1.0 / 3.0), a.powf(2.0 / 3.0));
    let (s, co) = theta.sin_cos();
    Ok(1.0 / ((s / b).powi(2) + (co / c).powi(2)).sqrt())
}

/// The BEM velocity field of one Janus spheroid (aspect, chi, beta, U0) and singularity strength
/// alpha.
#[derive(Debug, Clone)]
pub struct SpheroidField {
    solver: Arc<AxisymmetricStokesJanus>,
    params: JanusParams,
    alpha: f64,
    /// Semi-axes (b across, c along d-hat).
    b: f64,
    c: f64,
    /// |U_R| of the isolated particle (alpha = 0), in U0 units times |U0|.
    self_propulsion: f64,
}

impl SpheroidField {
    /// The spheroid of aspect ratio `aspect` (c / b in [1/4, 4]; 1 is the unit sphere), balance `chi` in
    /// (-1, 1), mobility ratio `beta`, singularity strength `alpha` and velocity `u0`, on the cached
    /// solver of (aspect, chi) ([`spheroid_solver`]).
    pub fn new(
        aspect: f64,
        chi: f64,
        beta: f64,
        alpha: f64,
        u0: f64,
    ) -> Result<Self, DynamicsError> {
        let params = JanusParams::new(
            finite("chi", chi)?,
            finite("beta", beta)?,
            finite("u0", u0)?,
        )
        .map_err(ParticleError::from)?;
        let solver = spheroid_solver(aspect, chi)?;
        Self::from_solver(solver, params, alpha)
    }

    /// A field on an existing solver; `params.chi()` must be the solver's chi.
    pub fn from_solver(
        solver: Arc<AxisymmetricStokesJanus>,
        params: JanusParams,
        alpha: f64,
    ) -> Result<Self, DynamicsError> {
        let alpha = finite("alpha", alpha)?;
        let (b, c) = (solver.meridian().b(), solver.meridian().c());
        // The isolated particle's velocity (alpha = 0; the singularity's position is then irrelevant,
        // it only has to be outside): U_R = Gamma_A U0 at Theta = 0.
        let free = solver.resistance_velocity(&params, 0.0, 1e3, 0.0)?;
        if !free.is_finite() {
            return Err(DynamicsError::NonFiniteVelocity { r: 1e3, theta: 0.0 });
        }
        Ok(Self {
            solver,
            params,
            alpha,
            b,
            c,
            self_propulsion: free.u_r.abs(),
        })
    }

    /// The aspect ratio c / b.
    pub fn aspect(&self) -> f64 {
        self.solver.aspect()
    }

    /// The semi-axes (b, c).
    pub fn semi_axes(&self) -> (f64, f64) {
        (self.b, self.c)
    }

    /// The particle's parameters (chi, beta, U0).
    pub fn params(&self) -> &JanusParams {
        &self.params
    }

    /// The singularity strength alpha.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The solver (shared by every field of the same (aspect, chi)).
    pub fn solver(&self) -> &Arc<AxisymmetricStokesJanus> {
        &self.solver
    }

    /// U_R of the isolated particle along d-hat (alpha = 0), in the units of U0 times U0's sign
    /// convention: Gamma(A, chi, beta) U0.
    pub fn self_propulsion(&self) -> f64 {
        self.self_propulsion
    }
}

impl VelocityField for SpheroidField {
    fn velocity(&self, r: f64, theta: f64) -> Result<PlanarVelocity, DynamicsError> {
        let (r, theta) = (finite("r", r)?, finite("theta", theta)?);
        let v = self
            .solver
            .resistance_velocity(&self.params, self.alpha, r, theta)?;
        if !v.is_finite() {
            return Err(DynamicsError::NonFiniteVelocity { r, theta });
        }
        Ok(v)
    }

    /// |Gamma_A U0| of the isolated particle, at least 1e-3 |U0| (as for the series).
    fn speed_scale(&self) -> f64 {
        self.self_propulsion
            .max(1e-3 * self.params.u0().abs())
            .max(1e-300)
    }

    fn describe(&self) -> String {
        format!(
            "axisymmetric BEM, Janus spheroid (aspect c/b = {}, b = {:.6}, c = {:.6}): chi = {}, beta = {}, alpha = {}, U0 = {}",
            self.aspect(),
            self.b,
            self.c,
            self.params.chi(),
            self.params.beta(),
            self.alpha,
            self.params.u0()
        )
    }

    fn contact_radius(&self, theta: f64) -> f64 {
        if self.aspect() == 1.0 {
            return 1.0;
        }
        let (s, c) = theta.sin_cos();
        1.0 / ((s / self.b).powi(2) + (c / self.c).powi(2)).sqrt()
    }

    fn gap(&self, r: f64, theta: f64) -> f64 {
        if self.aspect() == 1.0 {
            r - 1.0
        } else {
            self.solver.gap(r, theta)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_radius_without_the_solver_is_on_the_ellipse() {
        for aspect in [0.25f64, 0.5, 1.0, 2.0, 3.7, 4.0] {
            let (b, c) = (aspect.powf(-1.0 / 3.0), aspect.powf(2.0 / 3.0));
            assert!((b * b * c - 1.0).abs() < 1e-15);
            assert!((spheroid_contact_radius(aspect, 0.0).unwrap() - c).abs() < 1e-15 * c);
            let side = spheroid_contact_radius(aspect, std::f64::consts::FRAC_PI_2).unwrap();
            assert!((side - b).abs() < 1e-15 * b);
            for k in 0..32 {
                let theta = -3.0 + 0.2 * f64::from(k);
                let r = spheroid_contact_radius(aspect, theta).unwrap();
                // The point at R_c along the ray is on the meridian ellipse (z/c)^2 + (x/b)^2 = 1.
                let (z, x) = (r * theta.cos(), r * theta.sin());
                assert!(
                    ((z / c).powi(2) + (x / b).powi(2) - 1.0).abs() < 1e-14,
                    "{aspect} {theta}"
                );
            }
        }
        assert!(spheroid_contact_radius(0.0, 0.0).is_err());
        assert!(spheroid_contact_radius(f64::NAN, 0.0).is_err());
        assert!(spheroid_contact_radius(2.0, f64::INFINITY).is_err());
    }
}
