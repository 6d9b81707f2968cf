//! Exterior harmonics of the unit sphere
//!
//! Outside the unit sphere, with `n` the outward normal (`d/dn = d/dr` on `r = 1`):
//!
//! - Neumann data `du/dn = P_l(cos theta)` on `r = 1`, `u -> 0` at infinity: the decaying harmonic
//!   `u = -P_l(cos theta) r^-(l+1) / (l + 1)`.
//! - Uniform flux `-dC/dn = q` on `r = 1`: `C = q / r`.
//! - The Laplace single layer `(V s)(x) = (1/4pi) int_S s(y) / |x - y| dS_y` on the unit sphere has the
//!   surface harmonics as eigenfunctions: `V P_l = P_l / (2l + 1)` on `S`.
//!
//! Source: the separation of Laplace's equation in spherical coordinates (Jackson, Classical
//! Electrodynamics, Sec. 3.1-3.3; the single-layer spectrum from the addition theorem, Sec. 3.6).
//!
//! Tested by: `crates/exact/src/laplace_sphere.rs` (`neumann_harmonic_has_its_normal_derivative`),
//! `crates/bem/tests/bem/exact.rs`
//! (`double_layer_of_one_is_minus_one_half_and_single_layer_eigenvalues_are_one_over_2l_plus_1`: the
//! single-layer spectrum; `neumann_data_p_l_gives_minus_p_l_over_l_plus_1`;
//! `uniform_flux_sphere_has_c_equal_one_over_r`).

use crate::legendre::legendre_p;

/// The exterior solution of `du/dn = P_l(cos theta)` on the unit sphere at radius `r >= 1`.
pub fn neumann_harmonic(l: usize, r: f64, cos_theta: f64) -> f64 {
    -legendre_p(l, cos_theta) * r.powi(-(l as i32 + 1)) / (l as f64 + 1.0)
}

/// The exterior solution of the uniform flux `-dC/dn = q` on the unit sphere at radius `r >= 1`.
pub fn uniform_flux(q: f64, r: f64) -> f64 {
    q / r
}

/// The eigenvalue `1 / (2l + 1)` of the single layer on the unit sphere for the harmonic `P_l`.
pub fn single_layer_eigenvalue(l: usize) -> f64 {
    1.0 / (2.0 * l as f64 + 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The radial derivative at r = 1 is the Neumann datum (central difference).
    #[test]
    fn neumann_harmonic_has_its_normal_derivative() {
        let h = 1e-5;
        for l in 0..=4 {
            for x in [-0.8, 0.1, 0.7] {
                let d =
                    (neumann_harmonic(l, 1.0 + h, x) - neumann_harmonic(l, 1.0 - h, x)) / (2.0 * h);
                assert!((d - legendre_p(l, x)).abs() < 1e-8, "l {l} x {x}: {d}");
            }
        }
        assert!((uniform_flux(2.0, 4.0) - 0.5).abs() < 1e-15);
        assert!((single_layer_eigenvalue(2) - 0.2).abs() < 1e-15);
    }
}
