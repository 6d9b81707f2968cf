//! The Janus spheroid's velocities near a point singularity, with an error estimate: the axisymmetric
//! chain of [`crate::axisymmetric_stokes`] on two cuts of the meridian.
//!
//! The particle (`docs/spheroids.md`): the equal-volume spheroid `b^2 c = 1` of aspect ratio
//! `A = c / b` in `[1/4, 4]` (`A = 1` the unit sphere), symmetry axis d-hat, emitting cap above the
//! plane at `-chi c` along d-hat with flux `-dC/dn = 1`, absorbing cap with `-dC/dn = -A_e / A_a` (zero
//! net flux), slip `u_s = -2 b grad_s C` (`b = 1` emitting, `beta` absorbing). The axis lies in the plane
//! of R-hat and phi-hat (`d-hat = cos(Theta) R-hat + sin(Theta) phi-hat`), so the motion is planar and
//! `(U_R, U_phi, Omega_z)` keep the sphere's conventions; `R` is the distance from the singularity to the
//! particle's centre, and the singularity must lie outside the body (`gap > 0`, the distance to the
//! surface).
//!
//! Method: the Stokes resistance route with the body's own rigid-body tractions (the BEM's, not a
//! closed form) in adjoint form: the cap flux's slip paired with the tractions, and the point source's
//! part as the adjoint potentials at the singularity, whose near-singular integrals are bisected toward
//! the singularity's foot, so the velocity is resolved at any gap down to
//! [`crate::axisymmetric_stokes::MIN_GAP`] (nearer: `ParticleError::SingularityInsideSpheroid` naming
//! the gap and the limit): [`AxisymmetricStokesJanus::resistance_velocity`]. Nothing from the
//! separable references of `janus-exact` enters.
//!
//! Error estimate: the same velocity on a second, coarser cut (order 14 instead of 16, panels 1.2x
//! longer, 12 rim layers instead of 16); the coarse error dominates the difference, which therefore
//! bounds the fine one's (by 10 to 20 times, measured), plus a rounding floor `1e-10 (1 + |alpha|)
//! |U0|`. A velocity whose estimate exceeds [`TOLERANCE`] of its scale `max(|U_R|, |U_phi|, |Omega_z|,
//! |U0|)` is refused (`ParticleError::SpheroidUnresolved`), never returned.
//!
//! Accuracy and cost (docs/spheroids.md): against the separable references, self-propulsion to about
//! 1e-10 relative for aspect ratios 1/4 to 4; near a source 1e-11 to 2e-9 relative at gaps 0.01 to 2
//! and at most 3e-8 down to gaps of 1e-10 (against the order-20 cut; the sphere at R = 1.0001
//! against the series: 2e-11). Set-up 7 to 34 s per `(A, chi)` for both cuts on two cores under a
//! load of about 15, 0.6 to 1 ms per configuration.
//!
//! Tested by: the root `tests/spheroid/bem.rs` (`random_box_matches_the_references_and_the_estimate_
//! bounds_the_error`, `near_contact_random_box_matches_the_references_and_the_estimate_bounds_the_
//! error`, `near_contact_rows_match_the_series_and_the_refined_cut`, `sphere_limit_matches_the_series`,
//! `bad_inputs_are_typed_errors`).

use crate::axisymmetric_stokes::{AxisymmetricStokesJanus, StokesJanusOptions};
use crate::error::ParticleError;
use crate::seam::Estimate;
use janus_bem::axisymmetric::PanelOptions;
use janus_core::{JanusParams, PlanarVelocity};
use std::time::Instant;

/// Relative rounding floor of [`SpheroidJanus::velocity`]'s estimate (module doc).
pub const ROUNDING_FLOOR: f64 = 1e-10;

/// The accuracy target of [`SpheroidJanus::velocity`]: a velocity whose estimate exceeds this fraction
/// of its scale `max(|U_R|, |U_phi|, |Omega_z|, |U0|)` is refused ([`ParticleError::SpheroidUnresolved`]).
pub const TOLERANCE: f64 = 1e-6;

/// The coarse cut of the error estimate (module doc).
pub fn coarse_options() -> StokesJanusOptions {
    let fine = StokesJanusOptions::default();
    StokesJanusOptions {
        slip: PanelOptions {
            order: 14,
            max_length: 1.2 * fine.slip.max_length,
            layers: 12,
            ..fine.slip
        },
        source: PanelOptions {
            order: 12,
            max_length: 1.5 * fine.source.max_length,
            ..fine.source
        },
    }
}

/// The Janus spheroid of one `(aspect, chi)` on two cuts (module doc).
#[derive(Debug)]
pub struct SpheroidJanus {
    fine: AxisymmetricStokesJanus,
    coarse: AxisymmetricStokesJanus,
    setup_s: f64,
}

impl SpheroidJanus {
    /// Set up both cuts for the aspect ratio `c / b` and the balance chi.
    pub fn new(aspect: f64, chi: f64) -> Result<Self, ParticleError> {
        let t0 = Instant::now();
        let fine = AxisymmetricStokesJanus::spheroid(aspect, chi)?;
        let coarse =
            AxisymmetricStokesJanus::spheroid_with_options(aspect, chi, &coarse_options())?;
        Ok(Self {
            fine,
            coarse,
            setup_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// The fine cut.
    pub fn fine(&self) -> &AxisymmetricStokesJanus {
        &self.fine
    }
    /// The aspect ratio.
    pub fn aspect(&self) -> f64 {
        self.fine.aspect()
    }
    /// The balance chi.
    pub fn chi(&self) -> f64 {
        self.fine.chi()
    }
    /// Set-up time of both cuts (seconds).
    pub fn setup_s(&self) -> f64 {
        self.setup_s
    }
    /// Unknowns of the fine cut: per mode, the slip nodes' three traction components and the source
    /// nodes' concentration, for the two modes.
    pub fn unknowns(&self) -> usize {
        2 * (3 * self.fine.nodes() + self.fine.source_nodes())
    }
    /// The distance from the singularity at `(r, theta)` to the surface (negative inside).
    pub fn gap(&self, r: f64, theta: f64) -> f64 {
        self.fine.gap(r, theta)
    }
    /// The centre distance `R` of the singularity at `gap` from the surface along `theta`
    /// ([`AxisymmetricStokesJanus::distance_for_gap`]).
    pub fn distance_for_gap(&self, gap: f64, theta: f64) -> Result<f64, ParticleError> {
        self.fine.distance_for_gap(gap, theta)
    }

    /// The velocity of `params` (its chi must be this one's) for the singularity `(alpha, r, theta)`,
    /// with the two-cut estimate.
    pub fn velocity(
        &self,
        params: &JanusParams,
        alpha: f64,
        r: f64,
        theta: f64,
    ) -> Result<Estimate<PlanarVelocity>, ParticleError> {
        let fine = self.fine.resistance_velocity(params, alpha, r, theta)?;
        let coarse = self.coarse.resistance_velocity(params, alpha, r, theta)?;
        let u0 = params.u0().abs();
        let floor = ROUNDING_FLOOR * (1.0 + alpha.abs()) * u0;
        let err_est = fine.max_abs_diff(&coarse) + floor;
        let scale = fine.max_abs().max(u0);
        if err_est.is_nan() || err_est > TOLERANCE * scale {
            return Err(ParticleError::SpheroidUnresolved {
                aspect: self.aspect(),
                gap: self.fine.gap(r, theta),
                err_est: err_est / scale,
                tolerance: TOLERANCE,
            });
        }
        Ok(Estimate::estimated(fine, err_est))
    }
}
