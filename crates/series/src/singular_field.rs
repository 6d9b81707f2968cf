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
//! and the surface gradient is dC_s/dx (R-hat - x n). Both logarithms are evaluated in the form that
//! does not cancel: (t + x + rho)/(1 + x) = (1 - x)/(rho - t - x).
//!
//! Tested by: `crates/series/src/singular_field.rs` (`closed_form_equals_series`: A8 against its closed
//! form; `exterior_form_reduces_to_surface_form_and_to_the_point_source_far_away`).

use crate::legendre::LegendreIter;

/// ln[(t + x + rho) / (1 + x)] for t in (0, 1], x in [-1, 1], without cancellation.
fn log_term(t: f64, x: f64, rho: f64) -> f64 {
    if t + x >= 0.0 {
        ((t + x + rho) / (1.0 + x)).ln()
    } else {
        ((1.0 - x) / (rho - t - x)).ln()
    }
}

/// C_sin + C_d at the point r_p n (r_p >= 1) for a unit-strength singularity at distance `r` from the
/// particle centre; `x` = R-hat . n.
pub fn concentration(r: f64, r_p: f64, x: f64) -> f64 {
    let tau = 1.0 / (r * r_p);
    let rho = (1.0 + 2.0 * x * tau + tau * tau).sqrt();
    let direct = 1.0 / (r * r + r_p * r_p + 2.0 * r * r_p * x).sqrt();
    direct + tau / rho - log_term(tau, x, rho)
}

/// C_s on the surface and dC_s/dx, for a unit-strength singularity at distance `r`; `x` = R-hat . n.
pub fn surface(r: f64, x: f64) -> (f64, f64) {
    let t = 1.0 / r;
    let rho = (1.0 + 2.0 * x * t + t * t).sqrt();
    let c = 2.0 * t / rho - log_term(t, x, rho);
    let dc = t * t * (1.0 / (rho * (rho + 1.0 + x * t)) - 2.0 / (rho * rho * rho));
    (c, dc)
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
