//! The translational resistance of a prolate spheroid
//!
//! A prolate spheroid with equatorial semi-axis `a` and polar (semi-major) semi-axis `c > a`,
//! eccentricity `e = sqrt(1 - a^2 / c^2)`, `L = ln((1 + e) / (1 - e))`, translating with `U` in fluid of
//! viscosity `mu` has the drag `F = -6 pi mu c U C` with
//!
//!   `C_axial = (8/3) e^3 / (-2e + (1 + e^2) L)`  (along the axis),
//!   `C_transverse = (16/3) e^3 / (2e + (3e^2 - 1) L)`  (across it).
//!
//! Both tend to 1 as `e -> 0` (the sphere). Source: Oberbeck (1876); Chwang and Wu (1975), J. Fluid
//! Mech. 67, 787, Eqs. 49-50.
//!
//! Tested by: `crates/exact/src/prolate_spheroid.rs` (`nearly_spherical_spheroid_has_the_sphere_drag`: e ->
//! 0), `crates/bem/tests/stokes/rigid.rs` (`prolate_spheroid_resistance_along_and_across`: against the
//! Stokes BEM).

/// `(C_axial, C_transverse)` for the semi-axes `a` (equatorial) and `c` (polar), `c > a > 0`.
pub fn drag_factors(a: f64, c: f64) -> (f64, f64) {
    let e = (1.0 - a * a / (c * c)).sqrt();
    let l = ((1.0 + e) / (1.0 - e)).ln();
    let c_axial = 8.0 / 3.0 * e.powi(3) / (-2.0 * e + (1.0 + e * e) * l);
    let c_trans = 16.0 / 3.0 * e.powi(3) / (2.0 * e + (3.0 * e * e - 1.0) * l);
    (c_axial, c_trans)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearly_spherical_spheroid_has_the_sphere_drag() {
        let (ca, ct) = drag_factors(1.0, 1.001);
        assert!(
            (ca - 1.0).abs() < 1e-3 && (ct - 1.0).abs() < 1e-3,
            "{ca} {ct}"
        );
        let (ca, ct) = drag_factors(1.0, 2.0);
        // Moving broadside costs more than along the axis.
        assert!(ct > ca && ca < 1.0);
    }
}
