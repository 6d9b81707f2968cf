//! The global frame every vector output is expressed in, and the particle-attached frame.
//!
//! Global frame (the public contract): e_x = R-hat (from the singularity to the particle centre),
//! e_y = phi-hat, e_z = R-hat x phi-hat. The orientation is d-hat = cos(Theta) R-hat + sin(Theta) phi-hat.
//!
//! A surface point is n-hat = cos(theta_s) d-hat + sin(theta_s) (cos(phi_s) e1 + sin(phi_s) e2), with
//! theta_s the polar angle from d-hat and phi_s the azimuth about d-hat measured from the half-plane that
//! contains R-hat: e1 = sin(Theta) R-hat - cos(Theta) phi-hat (so R-hat . e1 = sin(Theta) >= 0) and
//! e2 = d-hat x e1 = -e_z. At Theta = 0 or pi that half-plane is degenerate and e1 = -+phi-hat.

/// A 3-vector in the global frame (R-hat, phi-hat, z-hat).
pub type Vec3 = [f64; 3];

/// Dot product.
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product.
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// a * s + b * t.
pub fn lin(a: Vec3, s: f64, b: Vec3, t: f64) -> Vec3 {
    [
        a[0] * s + b[0] * t,
        a[1] * s + b[1] * t,
        a[2] * s + b[2] * t,
    ]
}

/// (sin, cos) of an angle, exact at 0 and pi so that the symmetric configurations give exact zeros.
pub fn sin_cos_exact(angle: f64) -> (f64, f64) {
    if angle == 0.0 {
        (0.0, 1.0)
    } else if angle == std::f64::consts::PI {
        (0.0, -1.0)
    } else {
        angle.sin_cos()
    }
}

/// The particle-attached frame (d-hat, e1, e2) for an orientation Theta.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientationFrame {
    /// cos(Theta).
    pub cos_t: f64,
    /// sin(Theta).
    pub sin_t: f64,
    /// d-hat in the global frame.
    pub d: Vec3,
    /// First axis perpendicular to d-hat, in the (R-hat, d-hat) half-plane containing R-hat.
    pub e1: Vec3,
    /// Second axis, d-hat x e1 = -z-hat.
    pub e2: Vec3,
}

impl OrientationFrame {
    /// The frame for the orientation angle Theta.
    pub fn new(theta: f64) -> Self {
        let (s, c) = sin_cos_exact(theta);
        Self {
            cos_t: c,
            sin_t: s,
            d: [c, s, 0.0],
            e1: [s, -c, 0.0],
            e2: [0.0, 0.0, -1.0],
        }
    }

    /// The unit normal at (theta_s, phi_s), and the unit tangent e_theta (direction of increasing
    /// theta_s).
    pub fn normal_and_e_theta(&self, theta_s: f64, phi_s: f64) -> (Vec3, Vec3) {
        let (st, ct) = sin_cos_exact(theta_s);
        let (sp, cp) = phi_s.sin_cos();
        let perp = lin(self.e1, cp, self.e2, sp);
        (lin(self.d, ct, perp, st), lin(perp, ct, self.d, -st))
    }
}
