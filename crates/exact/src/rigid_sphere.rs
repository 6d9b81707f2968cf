//! The translating and the rotating sphere in Stokes flow
//!
//! A rigid sphere of radius `a` centred at the origin in fluid of viscosity `mu` at rest at infinity,
//! moving with velocity `U` and angular velocity `Omega` (about its centre). With `r = |x|`,
//! `x-hat = x / r`:
//!
//! - translating: `u(x) = (3a / 4r) (U + (U . x-hat) x-hat) + (a^3 / 4r^3) (U - 3 (U . x-hat) x-hat)`;
//!   on the surface the traction the fluid exerts is uniform, `f = -3 mu U / (2a)`, and the drag is
//!   `F = -6 pi mu a U`;
//! - rotating: `u(x) = (a / r)^3 Omega x x`; `f = -3 mu Omega x n`, torque `L = -8 pi mu a^3 Omega`.
//!
//! The resistance matrix `R` maps `(U, Omega)`, the rigid motion `U + Omega x (x - x0)` about a reference
//! point `x0`, to minus the force and the torque about `x0`. With `c = centre - x0`:
//! `R_UU = 6 pi mu a I`, `R_UO = -6 pi mu a [c x]`, `R_OU = 6 pi mu a [c x]`,
//! `R_OO = 8 pi mu a^3 I + 6 pi mu a (|c|^2 I - c c^T)` (the sphere's centre moves with
//! `U + Omega x c`).
//!
//! Source: Stokes (1851); Happel and Brenner, Low Reynolds Number Hydrodynamics (1965), Secs. 4.9 and
//! 5.2; Kim and Karrila, Microhydrodynamics (1991), Ch. 2 and 5.
//!
//! Tested by: `crates/exact/src/rigid_sphere.rs` (`flows_meet_the_rigid_motion_on_the_surface_and_decay`;
//! `resistance_about_a_shifted_point`).

use nalgebra::{Matrix3, Matrix6, Vector3};
use std::f64::consts::PI;

/// The drag coefficient `6 pi mu a`: `F = -6 pi mu a U`.
pub fn drag_coefficient(mu: f64, a: f64) -> f64 {
    6.0 * PI * mu * a
}

/// The rotational coefficient `8 pi mu a^3`: `L = -8 pi mu a^3 Omega`.
pub fn torque_coefficient(mu: f64, a: f64) -> f64 {
    8.0 * PI * mu * a.powi(3)
}

/// The uniform surface traction `-3 mu U / (2a)` of the translating sphere.
pub fn translating_traction(mu: f64, a: f64, u: &Vector3<f64>) -> Vector3<f64> {
    -u * (1.5 * mu / a)
}

/// The flow of the translating sphere at `x` (`|x| >= a`).
pub fn translating_flow(a: f64, u: &Vector3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    let r = x.norm();
    let xh = x / r;
    let un = u.dot(&xh);
    (u + xh * un) * (0.75 * a / r) + (u - xh * (3.0 * un)) * (0.25 * (a / r).powi(3))
}

/// The flow of the rotating sphere at `x` (`|x| >= a`).
pub fn rotating_flow(a: f64, omega: &Vector3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    omega.cross(x) * (a / x.norm()).powi(3)
}

/// The 6x6 resistance matrix of the sphere (viscosity `mu`, radius `a`) about the reference point `x0`,
/// for the sphere centred at `centre`.
pub fn resistance(mu: f64, a: f64, centre: &Vector3<f64>, x0: &Vector3<f64>) -> Matrix6<f64> {
    let c = centre - x0;
    let k = drag_coefficient(mu, a);
    let cx = c.cross_matrix();
    let uu = Matrix3::identity() * k;
    let oo = Matrix3::identity() * torque_coefficient(mu, a)
        + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * k;
    let mut r = Matrix6::zeros();
    r.fixed_view_mut::<3, 3>(0, 0).copy_from(&uu);
    r.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-cx * k));
    r.fixed_view_mut::<3, 3>(3, 0).copy_from(&(cx * k));
    r.fixed_view_mut::<3, 3>(3, 3).copy_from(&oo);
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flows_meet_the_rigid_motion_on_the_surface_and_decay() {
        let (a, u, w) = (
            1.5,
            Vector3::new(0.3, -1.0, 0.4),
            Vector3::new(-0.2, 0.5, 1.0),
        );
        for n in [Vector3::x(), Vector3::new(0.3, 0.4, -0.5).normalize()] {
            let x = n * a;
            assert!((translating_flow(a, &u, &x) - u).norm() < 1e-15);
            assert!((rotating_flow(a, &w, &x) - w.cross(&x)).norm() < 1e-15);
        }
        let far = Vector3::new(1e4, 0.0, 0.0);
        assert!(translating_flow(a, &u, &far).norm() < 1e-3);
        // The traction integrates to the drag: 4 pi a^2 f = -6 pi mu a U.
        let f = translating_traction(2.0, a, &u) * (4.0 * PI * a * a);
        assert!((f + u * drag_coefficient(2.0, a)).norm() < 1e-12);
    }

    /// The resistance about the centre is diagonal; about `x0` it is the rigid shift, and symmetric.
    #[test]
    fn resistance_about_a_shifted_point() {
        let r0 = resistance(1.0, 1.0, &Vector3::zeros(), &Vector3::zeros());
        assert!((r0[(0, 0)] - 6.0 * PI).abs() < 1e-14 && (r0[(4, 4)] - 8.0 * PI).abs() < 1e-14);
        let x0 = Vector3::new(0.3, 0.0, 0.0);
        let r = resistance(2.0, 1.0, &Vector3::zeros(), &x0);
        assert!((r[(4, 4)] - (16.0 * PI + 12.0 * PI * 0.09)).abs() < 1e-13);
        assert!((r - r.transpose()).norm() < 1e-13);
    }
}
