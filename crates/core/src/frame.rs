//! The global frame every vector output is expressed in, and the particle-attached frame.
//!
//! Global frame (the public contract): e_x = R-hat (from the singularity to the particle centre),
//! e_y = phi-hat, e_z = R-hat x phi-hat. The orientation is d-hat = cos(Theta) R-hat + sin(Theta) phi-hat.
//!
//! A surface point is n-hat = cos(theta_s) d-hat + sin(theta_s) (cos(phi_s) e1 + sin(phi_s) e2), with
//! theta_s the polar angle from d-hat and phi_s the azimuth about d-hat measured from the half-plane that
//! contains R-hat: e1 = sin(Theta) R-hat - cos(Theta) phi-hat (so R-hat . e1 = sin(Theta) >= 0) and
//! e2 = d-hat x e1 = -e_z. At Theta = 0 or pi that half-plane is degenerate and e1 = -+phi-hat.
//!
//! Tested by: `crates/core/src/frame.rs` (`frame_is_the_documented_one`: d-hat, e1, e2 and n-hat, e_theta
//! as stated here); the series' use of it by `crates/series/tests/series/concentration.rs`
//! (`surface_gradient_is_the_derivative_of_the_surface_concentration`).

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

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-15)
    }

    /// The contract of the module doc: d-hat = cos(Theta) R-hat + sin(Theta) phi-hat,
    /// e1 = sin(Theta) R-hat - cos(Theta) phi-hat with R-hat . e1 = sin(Theta), e2 = d-hat x e1 = -e_z, and
    /// n-hat = cos(theta_s) d-hat + sin(theta_s) (cos(phi_s) e1 + sin(phi_s) e2) with e_theta = dn/dtheta_s.
    #[test]
    fn frame_is_the_documented_one() {
        for theta in [0.0, 0.4, 1.3, std::f64::consts::PI, -2.0] {
            let f = OrientationFrame::new(theta);
            let (s, c) = theta.sin_cos();
            assert!(close(f.d, [c, s, 0.0]));
            assert!(close(f.e1, [s, -c, 0.0]));
            assert!((f.e1[0] - s).abs() < 1e-15);
            assert!(close(f.e2, cross(f.d, f.e1)));
            assert!(close(f.e2, [0.0, 0.0, -1.0]));
            for (ts, ps) in [(0.0, 0.3), (0.7, 2.0), (2.5, -1.0)] {
                let (n, et) = f.normal_and_e_theta(ts, ps);
                let perp = lin(f.e1, ps.cos(), f.e2, ps.sin());
                assert!(close(n, lin(f.d, ts.cos(), perp, ts.sin())));
                let h = 1e-6;
                let (np, _) = f.normal_and_e_theta(ts + h, ps);
                let (nm, _) = f.normal_and_e_theta(ts - h, ps);
                for i in 0..3 {
                    assert!(((np[i] - nm[i]) / (2.0 * h) - et[i]).abs() < 1e-9);
                }
            }
        }
    }
}
