//! Lamb's solution for an axisymmetric tangential slip on the unit sphere: the squirmer
//!
//! A force- and torque-free unit sphere with the tangential surface slip
//! `u_theta(theta) = sum_(n>=1) B_n V_n(theta)`, `V_n(theta) = 2 sin(theta) P_n'(cos theta) / (n (n+1))`,
//! swims along `+z` with `U = 2 B_1 / 3` (and does not rotate). The lab-frame flow for `r >= 1` is
//!
//!   `u_r = 2 B_1 P_1 / (3 r^3) + sum_(n>=2) B_n P_n (r^-(n+2) - r^-n)`,
//!   `u_theta = B_1 V_1 / (3 r^3) + sum_(n>=2) B_n V_n (n r^-(n+2) / 2 - (n-2) r^-n / 2)`.
//!
//! The two-mode squirmer (`B_1`, `B_2` only; `V_1 = sin(theta)`, `V_2 = sin(theta) cos(theta)`) is Blake's
//! field. The modes of a given slip follow from the orthogonality of the `V_n`:
//! `B_n = (2n+1)/4 int_0^pi u_theta sin(theta)^2 P_n'(cos theta) d theta
//!      = (2n+1)/4 int_-1^1 u_theta(x) sqrt(1 - x^2) P_n'(x) dx`.
//!
//! Source: Lamb, Hydrodynamics (1932), Art. 335-337; Lighthill (1952), Comm. Pure Appl. Math. 5, 109;
//! Blake (1971), J. Fluid Mech. 46, 199, Eqs. 2.15-2.17 (the form above, with `A_n = 0`).
//!
//! Tested by: `crates/exact/src/squirmer.rs` (`general_field_is_blakes_for_two_modes_and_meets_the_slip`:
//! the mode sum against Blake's closed form; `modes_of_a_slip_are_recovered_by_both_quadratures`: B_n by
//! both rules), `crates/bem/tests/stokes/rigid.rs` (`squirmer_on_the_exact_sphere_velocity_and_field`:
//! against the Stokes BEM).

use crate::legendre::{legendre_p_and_sin_dp, sin2_dlegendre};
use nalgebra::Vector3;

/// The unit vector `e_theta` at `x` (polar angle from `+z`): `(cos(theta) cos(phi), cos(theta) sin(phi),
/// -sin(theta))`.
fn e_theta(ct: f64, st: f64, phi: f64) -> Vector3<f64> {
    Vector3::new(ct * phi.cos(), ct * phi.sin(), -st)
}

/// The squirmer modes of one sphere.
#[derive(Debug, Clone, PartialEq)]
pub struct Squirmer {
    /// `B_0 = 0, B_1, ..., B_nmax` (velocity units of the slip).
    pub modes: Vec<f64>,
}

impl Squirmer {
    /// The two-mode squirmer of Blake (1971): `u_theta = B1 sin(theta) + B2 sin(theta) cos(theta)`.
    pub fn two_mode(b1: f64, b2: f64) -> Self {
        Self {
            modes: vec![0.0, b1, b2],
        }
    }

    /// The modes of the slip `u_theta(x)`, `x = cos(theta)`, by Gauss quadrature in `x` on each of the
    /// intervals `pieces` (which should cover `[-1, 1]` and break where the slip is not smooth); `rule`
    /// is a Gauss-Legendre rule on `[0, 1]` (nodes, weights summing to one). A slip `s(x) sqrt(1 - x^2)`
    /// with `s` polynomial on each piece is integrated exactly by a rule of high enough degree.
    pub fn from_slip_in_cos_theta(
        u_theta: impl Fn(f64) -> f64,
        pieces: &[(f64, f64)],
        nmax: usize,
        rule: &[(f64, f64)],
    ) -> Self {
        let mut b = vec![0.0; nmax + 1];
        for &(lo, hi) in pieces {
            let len = hi - lo;
            for &(t, w) in rule {
                let x = lo + len * t;
                let st = (1.0 - x * x).max(0.0).sqrt();
                // u_theta sqrt(1 - x^2) P_n' = (u_theta / sin(theta)) (1 - x^2) P_n'.
                let u_over_st = if st > 0.0 { u_theta(x) / st } else { 0.0 };
                let v = sin2_dlegendre(x, nmax);
                for n in 1..=nmax {
                    b[n] += w * len * (2 * n + 1) as f64 / 4.0 * u_over_st * v[n];
                }
            }
        }
        Self { modes: b }
    }

    /// The modes of a slip that jumps at the polar angle `rim`: `B_n` integrated in `theta` over each cap,
    /// `[0, rim]` and `[rim, pi]`, with the points graded cubically toward the rim
    /// (`theta = rim -+ len (1 - t)^3`, `rule` a Gauss-Legendre rule on `[0, 1]`; points within 1e-12 of
    /// the rim, of weight below 1e-13, are skipped). `u_theta(theta)` may fail; its error is returned.
    pub fn from_slip_graded_to_rim<E>(
        mut u_theta: impl FnMut(f64) -> Result<f64, E>,
        rim: f64,
        nmax: usize,
        rule: &[(f64, f64)],
    ) -> Result<Self, E> {
        let mut b = vec![0.0; nmax + 1];
        for (lo, hi) in [(0.0, rim), (rim, std::f64::consts::PI)] {
            let len = hi - lo;
            for &(t, w) in rule {
                let g = (1.0 - t).powi(3);
                let jac = 3.0 * len * (1.0 - t).powi(2);
                let theta = if lo == 0.0 {
                    rim - len * g
                } else {
                    rim + len * g
                };
                if (theta - rim).abs() < 1e-12 {
                    continue;
                }
                let ut = u_theta(theta)?;
                let (st, ct) = theta.sin_cos();
                let (_, s) = legendre_p_and_sin_dp(ct, st, nmax);
                for n in 1..=nmax {
                    b[n] += w * jac * (2 * n + 1) as f64 / 4.0 * ut * st * s[n];
                }
            }
        }
        Ok(Self { modes: b })
    }

    /// The swimming speed `U = 2 B_1 / 3` along `+z`.
    pub fn speed(&self) -> f64 {
        2.0 / 3.0 * self.modes.get(1).copied().unwrap_or(0.0)
    }

    /// The surface slip `u_theta e_theta` at the direction of `x` (any `x != 0`; evaluated at `x / |x|`).
    pub fn slip(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let xn = x.normalize();
        let ct = xn.z;
        let st = (1.0 - ct * ct).max(0.0).sqrt();
        let phi = xn.y.atan2(xn.x);
        let nmax = self.modes.len().saturating_sub(1);
        // V_n = 2 (1 - x^2) P_n' / (n (n+1) sin(theta)); written out for the first two modes
        // (V_1 = sin(theta), V_2 = sin(theta) cos(theta)) so that Blake's slip is evaluated as printed.
        let mut ut = 0.0;
        let sp = sin2_dlegendre(ct, nmax.max(2));
        for (n, &bn) in self.modes.iter().enumerate().skip(1) {
            ut += bn
                * match n {
                    1 => st,
                    2 => st * ct,
                    _ if st > 0.0 => 2.0 * sp[n] / ((n * (n + 1)) as f64 * st),
                    _ => 0.0,
                };
        }
        e_theta(ct, st, phi) * ut
    }

    /// The lab-frame flow at `x` (`|x| >= 1`).
    pub fn velocity(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let b = &self.modes;
        let r = x.norm();
        let ct = (x.z / r).clamp(-1.0, 1.0);
        let st = (1.0 - ct * ct).max(1e-300).sqrt();
        let phi = x.y.atan2(x.x);
        let nmax = b.len().saturating_sub(1);
        if nmax == 0 {
            return Vector3::zeros();
        }
        let (p, s) = legendre_p_and_sin_dp(ct, st, nmax);
        let (mut ur, mut ut) = (
            2.0 / 3.0 * b[1] * p[1] / r.powi(3),
            b[1] / 3.0 * st / r.powi(3),
        );
        for n in 2..=nmax {
            let nf = n as f64;
            let (a, c) = (r.powi(-(n as i32) - 2), r.powi(-(n as i32)));
            let vn = 2.0 * s[n] / (nf * (nf + 1.0));
            ur += b[n] * p[n] * (a - c);
            ut += b[n] * vn * (0.5 * nf * a - 0.5 * (nf - 2.0) * c);
        }
        x / r * ur + e_theta(ct, st, phi) * ut
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Blake's two-mode field in closed form, as printed.
    fn blake(x: &Vector3<f64>, b1: f64, b2: f64) -> Vector3<f64> {
        let r = x.norm();
        let ct = x.z / r;
        let st = (1.0 - ct * ct).max(0.0).sqrt();
        let phi = x.y.atan2(x.x);
        let p2 = 0.5 * (3.0 * ct * ct - 1.0);
        let ur = 2.0 / 3.0 * b1 * ct / r.powi(3) + b2 * p2 * (r.powi(-4) - r.powi(-2));
        let ut = b1 / 3.0 * st / r.powi(3) + b2 * st * ct / r.powi(4);
        x / r * ur + e_theta(ct, st, phi) * ut
    }

    /// Gauss-Legendre on [0, 1] by Newton on P_n (enough for these tests).
    fn gauss(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                let mut dp = 1.0;
                for _ in 0..100 {
                    let p = crate::legendre::legendre_p_all(x, n);
                    dp = n as f64 * (p[n - 1] - x * p[n]) / (1.0 - x * x);
                    let dx = p[n] / dp;
                    x -= dx;
                    if dx.abs() < 1e-16 {
                        break;
                    }
                }
                (0.5 * (1.0 - x), 1.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    }

    #[test]
    fn general_field_is_blakes_for_two_modes_and_meets_the_slip() {
        let s = Squirmer::two_mode(-0.8, 1.3);
        assert!((s.speed() + 1.6 / 3.0).abs() < 1e-15);
        for x in [
            Vector3::new(0.3, -0.4, 0.5) * 3.0,
            Vector3::new(1.0, 0.2, -0.1),
            Vector3::new(0.0, 0.3, 1.2),
        ] {
            assert!((s.velocity(&x) - blake(&x, -0.8, 1.3)).norm() < 1e-15);
        }
        // On r = 1 the lab-frame flow is U z-hat plus the slip.
        let x = Vector3::new(0.3, -0.4, 0.5).normalize();
        let want = Vector3::z() * s.speed() + s.slip(&x);
        assert!((s.velocity(&x) - want).norm() < 1e-15);
    }

    #[test]
    fn modes_of_a_slip_are_recovered_by_both_quadratures() {
        let s = Squirmer {
            modes: vec![0.0, 0.7, -0.3, 0.2],
        };
        let slip_theta = |theta: f64| {
            let (st, ct) = theta.sin_cos();
            s.slip(&Vector3::new(st, 0.0, ct))
                .dot(&e_theta(ct, st, 0.0))
        };
        let rule = gauss(20);
        let a = Squirmer::from_slip_in_cos_theta(
            |x: f64| slip_theta(x.clamp(-1.0, 1.0).acos()),
            &[(-1.0, 0.0), (0.0, 1.0)],
            5,
            &rule,
        );
        let b = Squirmer::from_slip_graded_to_rim(
            |theta| Ok::<f64, ()>(slip_theta(theta)),
            1.2,
            5,
            &gauss(40),
        )
        .unwrap();
        for n in 1..=5 {
            let want = s.modes.get(n).copied().unwrap_or(0.0);
            assert!((a.modes[n] - want).abs() < 1e-12, "x: B{n} {}", a.modes[n]);
            assert!(
                (b.modes[n] - want).abs() < 1e-10,
                "graded: B{n} {}",
                b.modes[n]
            );
        }
    }
}
