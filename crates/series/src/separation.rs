//! Where a field point lies relative to the singularity, from differences rather than from x = R-hat . n.
//!
//! The singularity sits at the origin, the particle centre at R R-hat, the field point at R R-hat + r_p n.
//! Its distance from the singularity and the image terms (`singular_field`) depend on u = 1 + x, where
//! x = R-hat . n: next to the singularity (r_p ~ R, n ~ -R-hat) and next to contact (R ~ 1, n ~ -R-hat)
//! u is small, and 1 + x formed from a rounded x keeps only |x| eps ~ 1e-16 of it, which is the distance
//! 1e-8 (and the gap of 1e-7 seen from the surface point under the singularity to 1 %). Here u is computed
//! from the differences:
//!
//! - From angles: n . R-hat = cos(theta_s) cos(Theta) + sin(theta_s) |sin(Theta)| cos(phi_s) (`frame.rs`),
//!   so with Theta' = |Theta mod 2 pi| in [0, pi] (cos Theta' = cos Theta, sin Theta' = |sin Theta|),
//!
//!   u = 2 cos^2((theta_s + Theta') / 2) + 2 sin(theta_s) |sin(Theta)| cos^2(phi_s / 2)    (haversine),
//!
//!   both terms non-negative. theta_s + Theta' is carried as an exact sum s + e (TwoSum, and Theta mod
//!   2 pi in double-double when Theta lies outside [-pi, pi]), and cos((s + e)/2) = cos(s/2) - sin(s/2) e/2
//!   to O(e^2); libm's cos and sin reduce their arguments exactly, so cos(s/2) near pi/2 and cos(phi_s/2)
//!   near +-pi/2 keep their relative accuracy.
//! - From a position p (global frame, from the particle centre): u = |p_perp|^2 / (r_p (r_p - p_x)) when
//!   p_x < 0 (else 1 + p_x / r_p), and the distance is |p + R R-hat| with p_x + R formed directly.
//!
//! The distance is then |x - x_s| = hypot(r_p - R, sqrt(2 R r_p u)). Each quantity carries a bound on its
//! absolute error (one eps per rounding, 1 ulp for libm's functions): first-order, with every relative
//! error below 1e-14 wherever the point is accepted.
//!
//! Tested by: `crates/series/src/separation.rs` (`folded_angle_is_the_same_direction`,
//! `angles_and_position_give_the_same_point`), `crates/series/tests/series/near_singularity.rs`
//! (`distance_from_angles_matches_hand_made_differences`, `field_point_next_to_the_singularity_is_bounded`,
//! `surface_next_to_contact_is_bounded`, `random_points_near_the_singularity_are_within_their_bound`).

use janus_core::frame::{dot, OrientationFrame, Vec3};
use std::f64::consts::PI;

const EPS: f64 = f64::EPSILON;
/// 2 pi rounded to f64, and the rest: 2 pi = TWO_PI_HI + TWO_PI_LO + O(6e-33).
const TWO_PI_HI: f64 = 2.0 * PI;
const TWO_PI_LO: f64 = 2.449_293_598_294_706_4e-16;

/// A field point relative to the particle and the singularity, with error bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Separation {
    /// r_p, the distance from the particle centre.
    pub r_p: f64,
    /// Polar angle of the point from d-hat.
    pub theta_s: f64,
    /// Azimuth about d-hat from the half-plane containing R-hat.
    pub phi_s: f64,
    /// u = 1 + R-hat . n in [0, 2].
    pub u: f64,
    /// Bound on the absolute error of `u`.
    pub u_err: f64,
    /// |x - x_s| / a, the distance from the singularity.
    pub dist: f64,
    /// Bound on the absolute error of `dist`.
    pub dist_err: f64,
}

/// a + b = s + e exactly (Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Theta' = |Theta mod 2 pi| in [0, pi] as hi + lo, and a bound on |hi + lo - Theta'|.
fn fold_angle(theta: f64) -> (f64, f64, f64) {
    if (0.0..=PI).contains(&theta) {
        return (theta, 0.0, 0.0);
    }
    if (-PI..0.0).contains(&theta) {
        return (-theta, 0.0, 0.0);
    }
    let k = (theta / TWO_PI_HI).round();
    let p = k * TWO_PI_HI;
    let p_err = k.mul_add(TWO_PI_HI, -p); // k TWO_PI_HI = p + p_err exactly
    let d = theta - p; // exact (Sterbenz): theta / p lies in [1/2, 3/2] for |k| >= 1
    let (hi, lo) = two_sum(d, -p_err - k * TWO_PI_LO);
    // TWO_PI_LO's own 6e-33 and the rounding of -p_err - k TWO_PI_LO (<= eps (1.4e-15 + 2.5e-16) |k|).
    let err = k.abs() * 1e-30;
    if hi < 0.0 {
        (-hi, -lo, err)
    } else {
        (hi, lo, err)
    }
}

/// sqrt(v) - sqrt(v +- e) bounded for v >= 0.
fn sqrt_err(v: f64, e: f64) -> f64 {
    if e == 0.0 {
        0.0
    } else if v > 0.0 {
        (e / v.sqrt()).min(e.sqrt())
    } else {
        e.sqrt()
    }
}

/// hypot(r_p - R, sqrt(2 R r_p u)) and its error bound.
fn distance(r: f64, r_p: f64, u: f64, u_err: f64) -> (f64, f64) {
    let dr = r_p - r;
    let scale = r.sqrt() * r_p.sqrt() * std::f64::consts::SQRT_2;
    let q = scale * u.sqrt();
    let q_err = scale * sqrt_err(u, u_err) + 4.0 * EPS * q;
    let dist = dr.hypot(q);
    (dist, EPS * dr.abs() + q_err + EPS * dist)
}

impl Separation {
    /// The point (r_p, theta_s, phi_s) of the particle frame, for a singularity at distance `r` and the
    /// orientation `theta` (Theta).
    pub fn from_angles(r: f64, theta: f64, r_p: f64, theta_s: f64, phi_s: f64) -> Self {
        let (hi, lo, fold_err) = fold_angle(theta);
        let (s, e0) = two_sum(theta_s, hi);
        let e = e0 + lo;
        let (sh, ch) = (0.5 * s).sin_cos();
        let c1 = ch - sh * (0.5 * e); // cos((theta_s + Theta') / 2)
        let c1_err = EPS * (ch.abs() + (sh * 0.5 * e).abs() + c1.abs())
            + 0.125 * e * e
            + 0.5 * (fold_err + EPS * lo.abs());
        let w = theta_s.sin() * theta.sin().abs();
        let c2 = (0.5 * phi_s).cos();
        let v = w * c2 * c2;
        let u = 2.0 * (c1 * c1 + v);
        let u_err = 4.0 * c1.abs() * c1_err + 2.0 * c1_err * c1_err + 8.0 * EPS * u;
        let (dist, dist_err) = distance(r, r_p, u, u_err);
        Self {
            r_p,
            theta_s,
            phi_s,
            u,
            u_err,
            dist,
            dist_err,
        }
    }

    /// The point at `position` from the particle centre in the global frame (R-hat, phi-hat, z-hat), for
    /// a singularity at distance `r` and the orientation `theta` (Theta). `position` must not be the
    /// centre.
    pub fn from_position(r: f64, theta: f64, position: Vec3) -> Self {
        let [px, py, pz] = position;
        let r_p = px.hypot(py).hypot(pz);
        let (a, b) = (py / r_p, pz / r_p);
        let u = if px >= 0.0 {
            1.0 + px / r_p
        } else {
            (a * a + b * b) / (1.0 - px / r_p)
        };
        let u_err = 16.0 * EPS * u;
        let dist = (px + r).hypot(py).hypot(pz);
        let frame = OrientationFrame::new(theta);
        let along = dot(position, frame.d);
        let across = pz.hypot(px * frame.sin_t - py * frame.cos_t);
        let theta_s = across.atan2(along);
        let phi_s = dot(position, frame.e2).atan2(dot(position, frame.e1));
        Self {
            r_p,
            theta_s,
            phi_s,
            u,
            u_err,
            dist,
            dist_err: 4.0 * EPS * dist,
        }
    }

    /// x = R-hat . n.
    pub fn x(&self) -> f64 {
        self.u - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folded_angle_is_the_same_direction() {
        for theta in [0.3, -0.3, 4.0, -4.0, 7.0, 2.0 * PI + 0.1, -9.5, 100.0, 1e6] {
            let (hi, lo, err) = fold_angle(theta);
            assert!((0.0..=PI).contains(&hi), "{theta}: {hi}");
            assert!((hi.cos() - theta.cos()).abs() < 1e-15 * theta.abs().max(1.0));
            assert!((hi.sin() - theta.sin().abs()).abs() < 1e-15 * theta.abs().max(1.0));
            assert!(lo.abs() <= 1e-15 && err < 1e-23, "{theta}: {lo} {err}");
        }
    }

    #[test]
    fn angles_and_position_give_the_same_point() {
        for (r, theta, r_p, ts, ps) in [
            (2.5, 0.0, 3.0, 1.0, 0.3),
            (1.5, 1.2, 1.1, 2.0, -2.0),
            (4.0, -2.0, 5.0, 0.4, 3.0),
        ] {
            let a = Separation::from_angles(r, theta, r_p, ts, ps);
            let (n, _) = OrientationFrame::new(theta).normal_and_e_theta(ts, ps);
            let b = Separation::from_position(r, theta, [r_p * n[0], r_p * n[1], r_p * n[2]]);
            assert!((a.u - b.u).abs() < 1e-14 && (a.u - 1.0 - n[0]).abs() < 1e-15);
            assert!((a.dist - b.dist).abs() < 1e-14 * a.dist);
            assert!((a.theta_s - b.theta_s).abs() < 1e-14, "{a:?} {b:?}");
            assert!((a.phi_s - b.phi_s).abs() < 1e-14, "{a:?} {b:?}");
        }
    }
}
