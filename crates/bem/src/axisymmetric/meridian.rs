//! The generating curve of a spheroid: `x(t, phi) = (b sin t cos phi, b sin t sin phi, c cos t)`,
//! `t in [0, pi]` from the north pole (`z = c`) to the south pole; `b` the semi-axis across the symmetry
//! axis `z`, `c` the one along it (`b = c = 1`: the unit sphere, `t` the polar angle).
//!
//! The unit normal points out of the body: `n = (c sin t, b cos t) / s(t)` in `(rho, z)`, with the speed
//! `s(t) = |dx/dt| = sqrt(b^2 cos^2 t + c^2 sin^2 t)`; the unit tangent `(b cos t, -c sin t) / s(t)`
//! points toward increasing `t`. The plane `z = z0` meets the curve at `t = acos(z0 / c)`.
//!
//! Tested by: `crates/bem/tests/bem/axisymmetric.rs` (the sphere's harmonics and the spheroid's
//! uniform-flux solution use these maps).

use crate::error::BemError;

/// A spheroid's generating curve (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Meridian {
    b: f64,
    c: f64,
}

impl Meridian {
    /// The unit sphere.
    pub fn sphere() -> Self {
        Self { b: 1.0, c: 1.0 }
    }

    /// A spheroid with semi-axes `b` (across the axis) and `c` (along it), both finite and positive.
    pub fn spheroid(b: f64, c: f64) -> Result<Self, BemError> {
        for (name, value) in [("b", b), ("c", c)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(BemError::InvalidOption {
                    name,
                    value,
                    reason: "a spheroid's semi-axis must be finite and positive",
                });
            }
        }
        Ok(Self { b, c })
    }

    /// Semi-axis across the symmetry axis.
    pub fn b(&self) -> f64 {
        self.b
    }
    /// Semi-axis along the symmetry axis.
    pub fn c(&self) -> f64 {
        self.c
    }
    /// `true` for the sphere `b = c`.
    pub fn is_sphere(&self) -> bool {
        self.b == self.c
    }

    /// Whether the piece `[t0, t1]` is far from the meridian point `x`: its midpoint at least its
    /// chord length away (the switch from adaptive to plain quadrature of every meridian operator).
    pub fn piece_is_far(&self, x: [f64; 2], t0: f64, t1: f64) -> bool {
        let m = self.point(0.5 * (t0 + t1));
        let a = self.point(t0);
        let b = self.point(t1);
        let len = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        let d = ((x[0] - m[0]).powi(2) + (x[1] - m[1]).powi(2)).sqrt();
        d >= len
    }

    /// `(rho, z)` at `t`.
    pub fn point(&self, t: f64) -> [f64; 2] {
        let (s, c) = t.sin_cos();
        [self.b * s, self.c * c]
    }
    /// `|dx/dt|`.
    pub fn speed(&self, t: f64) -> f64 {
        let (s, c) = t.sin_cos();
        (self.b * self.b * c * c + self.c * self.c * s * s).sqrt()
    }
    /// Outward unit normal `(n_rho, n_z)` at `t`.
    pub fn normal(&self, t: f64) -> [f64; 2] {
        let (s, c) = t.sin_cos();
        let v = self.speed(t);
        [self.c * s / v, self.b * c / v]
    }
    /// Unit tangent `(t_rho, t_z)` toward increasing `t`.
    pub fn tangent(&self, t: f64) -> [f64; 2] {
        let (s, c) = t.sin_cos();
        let v = self.speed(t);
        [self.b * c / v, -self.c * s / v]
    }
    /// `x(t) - x(t')` in `(rho, z)` without cancellation (product formulas of the sine and cosine
    /// differences).
    pub fn difference(&self, t: f64, tp: f64) -> [f64; 2] {
        let h = (0.5 * (t - tp)).sin();
        let (sm, cm) = (0.5 * (t + tp)).sin_cos();
        [2.0 * self.b * cm * h, -2.0 * self.c * sm * h]
    }
    /// `(x(t) - x(t')) . n(t')`, the offset of a curve point from the tangent line at another:
    /// `-2 b c sin^2((t - t') / 2) / s(t')` (exact for the ellipse, no cancellation).
    pub fn normal_offset(&self, t: f64, tp: f64) -> f64 {
        let h = (0.5 * (t - tp)).sin();
        -2.0 * self.b * self.c * h * h / self.speed(tp)
    }
    /// The parameter where the plane `z = z0` (`|z0| < c`) meets the curve.
    pub fn parameter_at_height(&self, z0: f64) -> f64 {
        (z0 / self.c).clamp(-1.0, 1.0).acos()
    }
    /// The surface area `2 pi int_t0^t1 rho s dt` of the zone `t0 <= t <= t1` (closed form).
    pub fn zone_area(&self, t0: f64, t1: f64) -> f64 {
        // With u = cos t: area = 2 pi b int_{u1}^{u0} sqrt(b^2 u^2 + c^2 (1 - u^2)) du.
        let prim = |u: f64| -> f64 {
            let (b, c) = (self.b, self.c);
            let e2 = b * b - c * c; // coefficient of u^2 under the root: c^2 + e2 u^2
            if e2.abs() < 1e-14 * c * c {
                c * u
            } else if e2 > 0.0 {
                // int sqrt(c^2 + e2 u^2) du, e2 > 0.
                let e = e2.sqrt();
                let r = (c * c + e2 * u * u).sqrt();
                0.5 * u * r + 0.5 * c * c / e * (e * u + r).ln()
            } else {
                // int sqrt(c^2 - f u^2) du, f = -e2 > 0.
                let f = (-e2).sqrt();
                let r = (c * c + e2 * u * u).max(0.0).sqrt();
                0.5 * u * r + 0.5 * c * c / f * (f * u / c).clamp(-1.0, 1.0).asin()
            }
        };
        2.0 * std::f64::consts::PI * self.b * (prim(t0.cos()) - prim(t1.cos()))
    }
}
