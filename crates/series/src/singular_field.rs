//! The concentration of the point singularity, C_sin + C_d (SI Eqs. A5, A7, A8), in closed form.
//!
//! The singularity sits at the origin, the particle centre at R R-hat. For a field point r_p n from the
//! particle centre (r_p >= 1) with x = R-hat . n, tau = a^2 / (R r_p) and rho(tau) = sqrt(1 + 2 x tau + tau^2):
//!
//!   C_sin = alpha / |r|,                 |r| = sqrt(R^2 + r_p^2 + 2 R r_p x)           (Eq. A5)
//!   C_d   = alpha sum_n (-1)^n n/(n+1) tau^(n+1) P_n(x)                                   (Eq. A8)
//!         = alpha [ tau / rho - ln((tau + x + rho) / (1 + x)) ],
//!
//! i.e. the Kelvin image of strength a/R at a^2/R from the centre plus a uniform line sink from the
//! image to the centre: the classical Neumann image of a sphere. On the surface (r_p = 1, tau = a/R = t):
//!
//!   C_s = alpha sum_n (-1)^n (2n+1)/(n+1) t^(n+1) P_n(x) = alpha [ 2 t / rho - ln((t + x + rho) / (1 + x)) ],
//!   dC_s/dx = alpha t^2 [ 1 / (rho (rho + 1 + x t)) - 2 / rho^3 ],
//!
//! and the surface gradient is dC_s/dx (R-hat - x n).
//!
//! Evaluation without cancellation: with u = 1 + x and 1 - tau formed from differences (`separation.rs`
//! gives u; 1 - tau = (R - 1 + r_p - 1 + (R - 1)(r_p - 1)) / (R r_p) for R r_p <= 2),
//!
//!   rho = hypot(1 - tau, sqrt(2 tau u)),
//!   (tau + x + rho) / (1 + x) = 1 + 2 tau / (rho + 1 - tau)     (as rho - (1 - tau) = 2 tau u / (rho + 1 - tau)),
//!
//! so the logarithm is ln_1p of a positive quantity, accurate for every x including the surface point
//! under a singularity in near contact (rho -> R - 1) and far from the sphere (tau -> 0). Every term is
//! a product and quotient of non-negative factors, so its relative error is a few eps plus what the error
//! of u brings; the bounded forms return that bound (first order, one eps per rounding).
//!
//! Tested by: `crates/series/src/singular_field.rs` (`closed_form_equals_series`: A8 against its closed
//! form; `exterior_form_reduces_to_surface_form_and_to_the_point_source_far_away`),
//! `crates/series/tests/series/near_singularity.rs` (the bounded forms next to the singularity and next to
//! contact, against the image system of `janus-exact` evaluated from hand-made differences).

use crate::legendre::LegendreIter;
use crate::separation::Separation;

const EPS: f64 = f64::EPSILON;

/// tau = 1 / (R r_p) and 1 - tau, with bounds on their relative errors.
fn contact_terms(r: f64, r_p: f64) -> (f64, f64, f64, f64) {
    let tau = 1.0 / r / r_p;
    let one_minus_tau = if r <= 2.0 && r_p <= 2.0 && r * r_p <= 2.0 {
        // R - 1 and r_p - 1 are exact (Sterbenz).
        let (a, b) = (r - 1.0, r_p - 1.0);
        (a + b + a * b) / r / r_p
    } else {
        1.0 - tau // tau <= 1/2: no cancellation
    };
    (tau, one_minus_tau, 2.0 * EPS, 5.0 * EPS)
}

/// Relative error delta of a value, as the factor delta / (1 - delta) for its reciprocal; infinite when
/// delta >= 1/2 (the value is not known to a bound).
fn inverse_rel(delta: f64) -> f64 {
    if delta < 0.5 {
        delta / (1.0 - delta)
    } else {
        f64::INFINITY
    }
}

/// The image terms at (r_p, u): rho with its absolute error, and the image part
/// tau / rho - ln_1p(2 tau / (rho + 1 - tau)) with its absolute error bound.
struct Image {
    tau: f64,
    tau_rel: f64,
    one_minus_tau: f64,
    omt_rel: f64,
    rho: f64,
    rho_err: f64,
    value: f64,
    err: f64,
    /// tau / rho, for the surface form.
    kelvin: f64,
    kelvin_err: f64,
}

fn image(r: f64, r_p: f64, u: f64, u_err: f64) -> Image {
    // u = 1 + cos(gamma) >= 0; a caller's x = R-hat . n may pass -1 by rounding.
    let u = u.max(0.0);
    let (tau, omt, tau_rel, omt_rel) = contact_terms(r, r_p);
    let scale = (2.0 * tau).sqrt();
    let p = scale * u.sqrt();
    let p_err = scale * sqrt_err(u, u_err) + p * (0.5 * tau_rel + 3.0 * EPS);
    let rho = omt.hypot(p);
    let rho_err = omt * omt_rel + p_err + EPS * rho;
    let kelvin = tau / rho;
    let kelvin_err = kelvin * (tau_rel + inverse_rel(rho_err / rho) + EPS);
    let denom = rho + omt;
    let y = 2.0 * tau / denom;
    let y_rel = tau_rel + inverse_rel((rho_err + omt * omt_rel) / denom + EPS) + EPS;
    let log = y.ln_1p();
    // ln_1p(y (1 + d)) - ln_1p(y) <= d y / (1 + y) <= d ln_1p(y).
    let log_err = (y_rel + EPS) * log;
    Image {
        tau,
        tau_rel,
        one_minus_tau: omt,
        omt_rel,
        rho,
        rho_err,
        value: kelvin - log,
        err: kelvin_err + log_err + EPS * (kelvin + log),
        kelvin,
        kelvin_err,
    }
}

/// sqrt(v) - sqrt(v +- e) bounded for v >= 0.
fn sqrt_err(v: f64, e: f64) -> f64 {
    if e == 0.0 {
        0.0
    } else if v > 0.0 {
        (e / v.sqrt()).min(e.sqrt())
    } else {
        e.sqrt()
    }
}

/// C_sin + C_d at the point r_p n (r_p >= 1) for a unit-strength singularity at distance `r` from the
/// particle centre; `x` = R-hat . n. [`concentration_bounded`] is the form accurate next to the
/// singularity and next to contact.
pub fn concentration(r: f64, r_p: f64, x: f64) -> f64 {
    let u = (1.0 + x).max(0.0);
    let dist = (r_p - r).hypot((2.0 * r * r_p * u).sqrt());
    1.0 / dist + image(r, r_p, u, 0.0).value
}

/// C_sin + C_d for a unit-strength singularity at distance `r` from the particle centre, at the point
/// `sep`, and a bound on its absolute error (infinite where the distance is not known to a bound).
pub fn concentration_bounded(r: f64, sep: &Separation) -> (f64, f64) {
    let im = image(r, sep.r_p, sep.u, sep.u_err);
    let direct = 1.0 / sep.dist;
    let direct_err = direct * (inverse_rel(sep.dist_err / sep.dist) + EPS);
    let value = direct + im.value;
    (
        value,
        direct_err + im.err + EPS * (direct + im.kelvin + im.value.abs()),
    )
}

/// C_s on the surface and dC_s/dx, for a unit-strength singularity at distance `r`; `x` = R-hat . n.
pub fn surface(r: f64, x: f64) -> (f64, f64) {
    let s = surface_bounded(r, 1.0 + x, 0.0);
    (s.0, s.2)
}

/// C_s on the surface and dC_s/dx at u = 1 + x (with the bound `u_err` on its error), for a
/// unit-strength singularity at distance `r`: (C_s, its error bound, dC_s/dx, its error bound).
pub fn surface_bounded(r: f64, u: f64, u_err: f64) -> (f64, f64, f64, f64) {
    let im = image(r, 1.0, u, u_err);
    // On the surface the direct term 1 / (R rho) equals the Kelvin term tau / rho.
    let c = im.kelvin + im.value;
    let c_err = im.kelvin_err + im.err + EPS * (2.0 * im.kelvin + im.value.abs());
    // dC_s/dx = t^2 [1 / (rho (rho + 1 - t + u t)) - 2 / rho^3].
    let (t, rho) = (im.tau, im.rho);
    let rho_rel = inverse_rel(im.rho_err / rho);
    let sum = rho + im.one_minus_tau + u * t;
    let sum_rel =
        (im.rho_err + im.one_minus_tau * im.omt_rel + u_err * t + u * t * (im.tau_rel + EPS)) / sum
            + 2.0 * EPS;
    let t2 = t * t;
    let first = t2 / (rho * sum);
    let second = 2.0 * t2 / (rho * rho * rho);
    let first_err = first * (2.0 * im.tau_rel + rho_rel + inverse_rel(sum_rel) + 4.0 * EPS);
    let second_err = second * (2.0 * im.tau_rel + 3.0 * rho_rel + 5.0 * EPS);
    let dc = first - second;
    (
        c,
        c_err,
        dc,
        first_err + second_err + EPS * (first + second),
    )
}

/// The A9 series of the surface value and its x-derivative with `terms` terms (n = 0..terms), for the
/// paper's fixed-term mode and for tests: sum (-1)^n (2n+1)/(n+1) t^(n+1) P_n(x).
pub fn surface_series(r: f64, x: f64, terms: usize) -> (f64, f64) {
    let t = 1.0 / r;
    let mut leg = LegendreIter::new(x);
    let mut c = 0.0;
    let mut dc = 0.0;
    let mut tp = t; // (-1)^n t^(n+1)
    for n in 0..terms {
        let nf = n as f64;
        let w = (2.0 * nf + 1.0) / (nf + 1.0) * tp;
        c += w * leg.p();
        dc += w * leg.dp();
        leg.advance();
        tp *= -t;
    }
    (c, dc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_equals_series() {
        for &r in &[1.2, 2.0, 5.0] {
            for &x in &[-1.0, -0.999, -0.5, 0.0, 0.7, 1.0] {
                let (c, dc) = surface(r, x);
                let (cs, dcs) = surface_series(r, x, 400);
                assert!(
                    (c - cs).abs() < 4e-15 * c.abs().max(1.0),
                    "r={r} x={x}: {c} vs {cs}"
                );
                assert!(
                    (dc - dcs).abs() < 1e-14 * dc.abs().max(1.0),
                    "r={r} x={x}: {dc} vs {dcs}"
                );
            }
        }
    }

    #[test]
    fn exterior_form_reduces_to_surface_form_and_to_the_point_source_far_away() {
        for &x in &[-1.0, -0.3, 0.4, 1.0] {
            let (c, _) = surface(1.7, x);
            assert!((concentration(1.7, 1.0, x) - c).abs() < 1e-15);
        }
        // Far from the particle the image terms decay: C -> 1 / |r|.
        let r = 3.0;
        let rp = 1e6;
        let c = concentration(r, rp, 0.2);
        let direct = 1.0 / (r * r + rp * rp + 2.0 * r * rp * 0.2).sqrt();
        assert!((c - direct).abs() < 1e-12 * direct * 1e6);
    }
}
