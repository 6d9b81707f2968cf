//! The Neumann image of a point source outside the unit sphere
//!
//! A unit source `1 / |x - s|` at `s`, `|s| = R > 1`, outside the impermeable unit sphere (`dC/dn = 0` on
//! `|x| = 1`, `C -> 0` at infinity). With `s* = s / R^2` (the Kelvin point) and `L = |s*| = 1 / R`:
//!
//!   `C(x) = 1 / |x - s|  +  (1/R) / |x - s*|  -  int_0^L dl / |x - l s-hat|`,
//!
//! the Kelvin image of strength `1/R` at `s*` plus a uniform line sink of unit density from the centre to
//! `s*`; the line integral is `ln((L - q + |x - L s-hat|) / (|x| - q))` with `q = x . s-hat`, evaluated here
//! in whichever of its two equal forms has no cancellation (the other is
//! `ln((|x| + q) / (|x - L s-hat| - L + q))`).
//!
//! Source: the Neumann function of the sphere (Hobson 1931; Weiss 1944 for the image system). In the
//! series' coordinates (singularity at distance `R` from the centre, `x = R-hat . n`) this is
//! `C_sin + C_d` of the paper's SI Eqs. A5, A8; it is derived here from the image geometry, not from the
//! series, so the two can check each other.
//!
//! Tested by: `crates/exact/src/point_source.rs` (`image_is_impermeable_and_decays_to_the_source`: dC/dn =
//! 0 on the sphere), `tests/bem/particle.rs` (`point_source_matches_the_closed_form_neumann_image`: against
//! the Laplace BEM).

use nalgebra::Vector3;

/// `C(x)` for a unit-strength source at `source` (`|source| > 1`) and a field point `x` (`|x| >= 1`).
pub fn neumann_image(source: &Vector3<f64>, x: &Vector3<f64>) -> f64 {
    let r = source.norm();
    let s_hat = source / r;
    let len = 1.0 / r;
    let kelvin = s_hat * len;
    let q = x.dot(&s_hat);
    let d_end = (x - s_hat * len).norm();
    let line = if len - q >= 0.0 {
        ((len - q + d_end) / (x.norm() - q)).ln()
    } else {
        ((x.norm() + q) / (d_end - len + q)).ln()
    };
    1.0 / (x - source).norm() + len / (x - kelvin).norm() - line
}

/// [`neumann_image`] in the series' coordinates: a source at distance `r` from the sphere's centre and
/// the field point `r_p n` with `x = R-hat . n` (R-hat from the source to the centre).
pub fn neumann_image_at(r: f64, r_p: f64, x: f64) -> f64 {
    let st = (1.0 - x * x).max(0.0).sqrt();
    neumann_image(
        &Vector3::new(-r, 0.0, 0.0),
        &(Vector3::new(x, st, 0.0) * r_p),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No flux through the sphere (central difference of the radial derivative), and the direct term
    /// dominates far away.
    #[test]
    fn image_is_impermeable_and_decays_to_the_source() {
        let h = 1e-5;
        for r in [1.2, 2.0, 5.0] {
            let s = Vector3::new(0.3, -0.5, 0.8).normalize() * r;
            for n in [
                Vector3::new(1.0, 0.0, 0.0),
                Vector3::new(0.3, -0.5, 0.8).normalize(),
                -Vector3::new(0.3, -0.5, 0.8).normalize(),
                Vector3::new(-0.2, 0.9, 0.1).normalize(),
            ] {
                let d = (neumann_image(&s, &(n * (1.0 + h))) - neumann_image(&s, &(n * (1.0 - h))))
                    / (2.0 * h);
                assert!(d.abs() < 1e-6 * (1.0 / (r - 1.0)).powi(2), "R {r}: {d:e}");
            }
        }
        let s = Vector3::new(3.0, 0.0, 0.0);
        let x = Vector3::new(0.0, 1e6, 0.0);
        let direct = 1.0 / (x - s).norm();
        // The image (1/R) and the line sink (-1/R) cancel at leading order.
        assert!((neumann_image(&s, &x) - direct).abs() < 1e-12 * direct * 1e6);
        assert!(
            (neumann_image_at(3.0, 1.0, -1.0) - neumann_image(&s, &Vector3::x())).abs() < 1e-15
        );
    }
}
