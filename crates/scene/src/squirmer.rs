//! The exact flow of the free particle: Lamb's solution for the series' axisymmetric slip (the squirmer
//! modes of Blake 1971), the reference of the free-space flow field.
//!
//! Slip `u_theta(theta) = sum B_n V_n(theta)`, `V_n = 2 sin(theta) P_n'(cos theta) / (n (n+1))`, `theta` from
//! d-hat; `U = 2 B1 / 3 d-hat`; lab frame, `r >= 1`:
//! `u_r = 2 B1 P1 / (3 r^3) + sum_(n>=2) B_n P_n (r^-(n+2) - r^-n)`,
//! `u_theta = B1 V1 / (3 r^3) + sum_(n>=2) B_n V_n (n r^-(n+2) / 2 - (n-2) r^-n / 2)`.
//! `B_n = (2n+1)/4 int_0^pi u_theta sin(theta)^2 P_n'(cos theta) d theta`, per cap with cubic grading toward
//! the rim (the slip jumps and is log-singular there, so `B_n` grows like `n^(1/2)` and the mode sum
//! converges only off the surface: 500 modes give about 1e-3 at r = 1.02).

use crate::error::SceneError;
use janus_bem::quadrature::gauss_legendre;
use janus_series::concentration::{surface_field, Placement};
use janus_series::{JanusBalance, Truncation};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// `P_n(x)` and `sin(theta) P_n'(x)` for n = 0..=nmax (x = cos theta, st = sin theta > 0).
fn legendre(x: f64, st: f64, nmax: usize) -> (Vec<f64>, Vec<f64>) {
    let mut p = vec![0.0; nmax + 1];
    let mut s = vec![0.0; nmax + 1];
    p[0] = 1.0;
    if nmax >= 1 {
        p[1] = x;
    }
    for n in 1..nmax {
        p[n + 1] = ((2 * n + 1) as f64 * x * p[n] - n as f64 * p[n - 1]) / (n + 1) as f64;
    }
    for n in 1..=nmax {
        s[n] = n as f64 * (p[n - 1] - x * p[n]) / st;
    }
    (p, s)
}

/// The squirmer modes of one free particle.
#[derive(Debug, Clone, PartialEq)]
pub struct Squirmer {
    /// `B_0 = 0, B_1, ..., B_nmax` in units of `U0`.
    pub modes: Vec<f64>,
}

impl Squirmer {
    /// The modes of the series slip of the free particle `(chi, beta)` times `u0`, with `nq` Gauss points
    /// per cap (1500 and 3000 give the same `B_n 1.02^-n` to 1e-9 for n <= 500).
    pub fn from_series(
        chi: f64,
        beta: f64,
        u0: f64,
        nmax: usize,
        nq: usize,
    ) -> Result<Self, SceneError> {
        let balance = JanusBalance::new(chi)?;
        let placement = Placement {
            alpha: 0.0,
            r: 10.0,
            theta: 0.0,
        };
        let rim = (-chi).acos();
        let gl = gauss_legendre(nq);
        let mut b = vec![0.0; nmax + 1];
        for (lo, hi) in [(0.0, rim), (rim, PI)] {
            let len = hi - lo;
            for &(t, w) in &gl {
                let g = (1.0 - t).powi(3);
                let jac = 3.0 * len * (1.0 - t).powi(2);
                let theta = if lo == 0.0 {
                    rim - len * g
                } else {
                    rim + len * g
                };
                if (theta - rim).abs() < 1e-12 {
                    continue; // weight below 1e-13
                }
                let f = surface_field(balance, placement, theta, 0.0, Truncation::default())?;
                let slip = f.slip(beta);
                // Global frame at Theta = 0: d = (1, 0, 0), e1 = (0, -1, 0); e_theta = -sin d + cos e1.
                let (st, ct) = theta.sin_cos();
                let ut = (-st * slip[0] - ct * slip[1]) * u0;
                let (_, s) = legendre(ct, st, nmax);
                for n in 1..=nmax {
                    b[n] += w * jac * (2 * n + 1) as f64 / 4.0 * ut * st * s[n];
                }
            }
        }
        Ok(Self { modes: b })
    }

    /// The swimming velocity `U = 2 B1 / 3` along d-hat.
    pub fn speed(&self) -> f64 {
        2.0 / 3.0 * self.modes.get(1).copied().unwrap_or(0.0)
    }

    /// The lab-frame flow at `x` (particle frame with d-hat = +z, `|x| >= 1`).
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
        let (p, s) = legendre(ct, st, nmax);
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
        x / r * ur + Vector3::new(ct * phi.cos(), ct * phi.sin(), -st) * ut
    }
}
