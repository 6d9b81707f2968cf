//! The solute concentration (SI Eq. A9), its surface gradient and the slip velocity (Eqs. 4, B6).
//!
//! C - C_inf = C_a + alpha (C_sin + C_d): the isolated particle's field (`activity_field`) plus the
//! singularity and its image (`singular_field`). In tolerance mode C_s is evaluated in closed form (exact
//! to rounding) and C_a from the Neumann Green's function (quadrature error below 1e-13); in fixed-term
//! mode both are the A9 partial sums, and the error reported is their measured distance from the
//! tolerance-mode value.
//!
//! Points: `FieldPoint { r_p, theta_s, phi_s }` with r_p the distance from the particle centre
//! (r_p = 1 on the surface) and (theta_s, phi_s) the polar angle from d-hat and the azimuth about d-hat
//! from the half-plane containing R-hat (`geometry.rs`). Gradients and slips are vectors in the global
//! frame (R-hat, phi-hat, z-hat). The slip is u_s = -2 (b / b_e) grad_s C in units of U0, b / b_e = 1
//! on the emitting cap and beta on the absorbing cap.
//!
//! Tested by: `crates/series/tests/series/concentration.rs` (`series_and_closed_forms_agree_in_the_fluid`:
//! Eq. A9; `neumann_condition_holds_on_the_surface`: Eq. 6;
//! `surface_gradient_is_the_derivative_of_the_surface_concentration`: grad_s C and its frame;
//! `slip_scales_with_the_cap_mobility`: u_s = -2 (b / b_e) grad_s C).

use crate::activity_field;
use crate::error::SeriesError;
use crate::janus_balance::JanusBalance;
use crate::legendre::LegendreIter;
use crate::singular_field;
use crate::truncation::{Certified, Truncation};
use crate::velocity::check_position;
use janus_core::error::finite;
use janus_core::frame::{dot, lin, OrientationFrame, Vec3};
use serde::Serialize;

/// A point in the fluid or on the surface, in the particle's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldPoint {
    /// Distance from the particle centre, >= 1.
    pub r_p: f64,
    /// Polar angle from d-hat.
    pub theta_s: f64,
    /// Azimuth about d-hat, from the half-plane containing R-hat.
    pub phi_s: f64,
}

/// Which cap a surface point lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Cap {
    /// n.d > -chi.
    Emitting,
    /// n.d < -chi.
    Absorbing,
}

/// Concentration, surface gradient and cap at one surface point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SurfaceField {
    /// (C - C_inf) / C0.
    pub c: Certified,
    /// grad_s C in the global frame (R-hat, phi-hat, z-hat), in C0 / a.
    pub grad: Vec3,
    /// Bound on the absolute error of each gradient component.
    pub grad_err: f64,
    /// The cap the point lies on.
    pub cap: Cap,
}

impl SurfaceField {
    /// The slip velocity u_s / U0 = -2 (b / b_e) grad_s C for the mobility ratio beta.
    pub fn slip(&self, beta: f64) -> Vec3 {
        let b = match self.cap {
            Cap::Emitting => 1.0,
            Cap::Absorbing => beta,
        };
        lin(self.grad, -2.0 * b, self.grad, 0.0)
    }
}

/// The singularity seen from the particle: strength alpha, distance R, orientation Theta.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// alpha (the paper's alpha-tilde); 0 means no singularity.
    pub alpha: f64,
    /// R / a > 1.
    pub r: f64,
    /// Theta, the angle from R-hat to d-hat.
    pub theta: f64,
}

impl Placement {
    fn check(self) -> Result<Self, SeriesError> {
        let alpha = finite("alpha", self.alpha)?;
        let (r, theta) = check_position(self.r, self.theta)?;
        Ok(Self { alpha, r, theta })
    }
}

fn check_point(p: FieldPoint) -> Result<FieldPoint, SeriesError> {
    let r_p = finite("r_p", p.r_p)?;
    let theta_s = finite("theta_s", p.theta_s)?;
    let phi_s = finite("phi_s", p.phi_s)?;
    if r_p < 1.0 {
        return Err(SeriesError::PointInsideParticle { value: r_p });
    }
    if !(0.0..=std::f64::consts::PI).contains(&theta_s) {
        return Err(SeriesError::PolarAngleOutOfRange { value: theta_s });
    }
    Ok(FieldPoint {
        r_p,
        theta_s,
        phi_s,
    })
}

/// The A9 series of the singular part at an exterior point with n = 0..=terms.
fn singular_series_exterior(r: f64, r_p: f64, x: f64, terms: usize) -> f64 {
    let (small, large) = if r_p < r { (r_p, r) } else { (r, r_p) };
    let tau = 1.0 / (r * r_p);
    let mut leg = LegendreIter::new(x);
    let mut sum = 0.0;
    let mut direct = 1.0 / large; // r_<^n / r_>^(n+1)
    let mut image = tau; // tau^(n+1)
    let mut sign = 1.0;
    for n in 0..=terms {
        let nf = n as f64;
        sum += sign * (direct + nf / (nf + 1.0) * image) * leg.p();
        leg.advance();
        direct *= small / large;
        image *= tau;
        sign = -sign;
    }
    sum
}

/// (C - C_inf) / C0 at a point of the fluid or the surface (Eq. A9); a value or bound that is not
/// finite for finite parameters is [`SeriesError::Overflow`].
pub fn concentration(
    balance: JanusBalance,
    placement: Placement,
    point: FieldPoint,
    truncation: Truncation,
) -> Result<Certified, SeriesError> {
    let c = concentration_sum(balance, placement, point, truncation)?;
    if c.value.is_finite() && c.err_bound.is_finite() {
        Ok(c)
    } else {
        Err(SeriesError::Overflow {
            quantity: "the concentration",
            parameter: "alpha",
            value: placement.alpha,
        })
    }
}

/// [`concentration`] before its overflow check.
fn concentration_sum(
    balance: JanusBalance,
    placement: Placement,
    point: FieldPoint,
    truncation: Truncation,
) -> Result<Certified, SeriesError> {
    let placement = placement.check()?;
    let point = check_point(point)?;
    let truncation = truncation.validate()?;
    let frame = OrientationFrame::new(placement.theta);
    let (n, _) = frame.normal_and_e_theta(point.theta_s, point.phi_s);
    let x = n[0].clamp(-1.0, 1.0); // R-hat . n
    let (r, r_p) = (placement.r, point.r_p);
    let dist2 = r * r + r_p * r_p + 2.0 * r * r_p * x;
    if placement.alpha != 0.0 && dist2 <= (1e-12 * r).powi(2) {
        return Err(SeriesError::PointAtSingularity {
            distance: dist2.max(0.0).sqrt(),
        });
    }
    let tau = 1.0 / r_p;
    let ca = activity_field::concentration(balance, point.theta_s, tau);
    let cs = if placement.alpha == 0.0 {
        0.0
    } else {
        placement.alpha * singular_field::concentration(r, r_p, x)
    };
    let accurate = ca.value + cs;
    let err = ca.error + 8.0 * f64::EPSILON * (cs.abs() + ca.value.abs());
    match truncation {
        Truncation::Tolerance(_) => Ok(Certified {
            value: accurate,
            err_bound: err,
            terms: 0,
        }),
        Truncation::Terms(terms) => {
            let (sa, _) = activity_field::series(balance, point.theta_s, tau, terms);
            let ss = if placement.alpha == 0.0 {
                0.0
            } else {
                placement.alpha * singular_series_exterior(r, r_p, x, terms)
            };
            let value = sa + ss;
            Ok(Certified {
                value,
                err_bound: (value - accurate).abs() + err,
                terms,
            })
        }
    }
}

/// Concentration, surface gradient and cap at the surface point (theta_s, phi_s).
pub fn surface_field(
    balance: JanusBalance,
    placement: Placement,
    theta_s: f64,
    phi_s: f64,
    truncation: Truncation,
) -> Result<SurfaceField, SeriesError> {
    let placement = placement.check()?;
    let point = check_point(FieldPoint {
        r_p: 1.0,
        theta_s,
        phi_s,
    })?;
    let truncation = truncation.validate()?;
    let mu = point.theta_s.cos();
    let rim_gap =
        (point.theta_s.rem_euclid(2.0 * std::f64::consts::PI) - balance.rim_angle()).abs();
    if rim_gap < 1e-13 {
        return Err(SeriesError::OnRim { theta_s });
    }
    let cap = if mu > -balance.chi() {
        Cap::Emitting
    } else {
        Cap::Absorbing
    };
    let frame = OrientationFrame::new(placement.theta);
    let (n, e_theta) = frame.normal_and_e_theta(point.theta_s, point.phi_s);
    let x = n[0].clamp(-1.0, 1.0);
    let r = placement.r;
    let (cs, dcs) = if placement.alpha == 0.0 {
        (0.0, 0.0)
    } else {
        let (c, dc) = singular_field::surface(r, x);
        (placement.alpha * c, placement.alpha * dc)
    };
    let ca = activity_field::surface_concentration(balance, point.theta_s);
    let dca = activity_field::surface_dtheta(balance, point.theta_s);
    let r_hat = [1.0, 0.0, 0.0];
    let tangential_r = lin(r_hat, 1.0, n, -dot(r_hat, n)); // R-hat - x n
    let accurate_grad = lin(e_theta, dca.value, tangential_r, dcs);
    let accurate_c = ca.value + cs;
    let c_err = ca.error + 8.0 * f64::EPSILON * (cs.abs() + ca.value.abs());
    let g_err = dca.error + 8.0 * f64::EPSILON * (dca.value.abs() + dcs.abs());
    match truncation {
        Truncation::Tolerance(_) => Ok(SurfaceField {
            c: Certified {
                value: accurate_c,
                err_bound: c_err,
                terms: 0,
            },
            grad: accurate_grad,
            grad_err: g_err,
            cap,
        }),
        Truncation::Terms(terms) => {
            let (sa, dsa) = activity_field::series(balance, point.theta_s, 1.0, terms);
            let (ss, dss) = if placement.alpha == 0.0 {
                (0.0, 0.0)
            } else {
                let (c, dc) = singular_field::surface_series(r, x, terms + 1);
                (placement.alpha * c, placement.alpha * dc)
            };
            let grad = lin(e_theta, dsa, tangential_r, dss);
            let gdiff = (0..3)
                .map(|i| (grad[i] - accurate_grad[i]).abs())
                .fold(0.0, f64::max);
            Ok(SurfaceField {
                c: Certified {
                    value: sa + ss,
                    err_bound: (sa + ss - accurate_c).abs() + c_err,
                    terms,
                },
                grad,
                grad_err: gdiff + g_err,
                cap,
            })
        }
    }
}
