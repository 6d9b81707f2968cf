//! Ring kernels of every azimuthal order: `G_m` and `K_m` of [`super::ring`] for `m = 0..=M` at once,
//! by the toroidal functions `Q_(m-1/2)`.
//!
//! With [`super::ring`]'s notation (`A = d^2 + B`, `B = 2 rho rho'`, `zeta = A / B = 1 + x`,
//! `x = d^2 / B`), `int_0^(2 pi) cos(m phi) (zeta - cos phi)^(-1/2) dphi = 2 sqrt(2) Q_(m-1/2)(zeta)`, so
//!
//! - `S1_m = 2 sqrt(2) q_m / sqrt(B)`, `q_m = Q_(m-1/2)(zeta)`,
//! - `S3_m = -4 sqrt(2) Q'_(m-1/2)(zeta) / B^(3/2) = -4 sqrt(2) (m - 1/2) e_m / (B^(3/2) x (2 + x))`,
//!   `e_m = zeta q_m - q_(m-1)` (`(zeta^2 - 1) Q'_nu = nu (zeta Q_nu - Q_(nu-1))`, `q_(-1) = q_1`), and
//!   `d^2 S3_m = -4 sqrt(2) (m - 1/2) e_m / (sqrt(B) (2 + x))` without the `1/d^2`,
//!
//! and `G_m = S1_m / 4 pi`, `K_m = (offset S3_m - rho n_rho T_m) / 4 pi`, `T_m = (S1_m - d^2 S3_m) / B`
//! (no cancellation next to the ring, as for modes 0 and 1). The start: `q_0 = k K(k)`,
//! `q_1 = zeta k K - 2 E / k` (`k^2 = 2 B / D^2`, `k'^2 = d^2 / D^2` from `d`: [`super::ring::elliptic_ke`]).
//!
//! The recurrence `(m + 1/2) q_(m+1) = 2 m zeta q_m - (m - 1/2) q_(m-1)` has `Q` as its minimal solution
//! (`q_m ~ e^(-m eta)`, `zeta = cosh eta`; the dominant `P_(m-1/2) ~ e^(m eta)`), so it runs
//!
//! - **forward** when `(M + 1) eta <= 1.5` (near the ring: error growth at most `e^3`), in the
//!   differences `r_m = q_m - q_(m-1)`: `(m + 1/2) r_(m+1) = (m - 1/2) r_m + 2 m x q_m`, `r_1 = x k K -
//!   2 E / k`, `e_m = r_m + x q_m`, `e_0 = x q_0 - r_1` (no cancellation as `x -> 0`, where every `q_m`
//!   has the same logarithm);
//! - **backward** otherwise, in the ratios `h_m = q_m / q_(m-1) = (m - 1/2) / (2 m zeta - (m + 1/2)
//!   h_(m+1))` from `h = e^(-eta)` at `m = M + 1 + ceil(20 / eta)` (the start's error is damped by
//!   `e^(-2 eta)` per step: `e^(-40)` at `M`), normalized by `q_0`: `q_m = q_(m-1) h_m`, `e_m =
//!   q_(m-1) (zeta h_m - 1)`. No overflow (ratios below 1), underflow to zero only below `1e-308` of
//!   `q_0`.
//!
//! Cost: `M + 20 / eta` steps per pair, at most `15 M`.
//!
//! A target on the axis (`B = 0`) has only `m = 0`: `S1_0 = 2 pi / sqrt(A)`, `S3_0 = T_0 = 2 pi /
//! A^(3/2)`.
//!
//! Tested by: this module's tests (`all_modes_match_direct_quadrature_at_separated_rings`,
//! `all_modes_match_graded_quadrature_next_to_the_ring`, `modes_zero_and_one_agree_with_the_elliptic_
//! kernels`).

use super::ring::{elliptic_ke, RingPair};
use std::f64::consts::PI;

/// Largest order [`ring_kernels_all`] evaluates.
pub const MAX_ORDER: usize = 20_000;

/// `(M + 1) eta` below which the recurrence runs forward.
const FORWARD_LIMIT: f64 = 1.5;

/// The toroidal functions and the derivative combinations `(q_m, e_m)`, `m = 0..=max_mode`, of the
/// module doc for `x = zeta - 1 > 0` and the elliptic integrals `K(k)`, `E(k)` with `k^2 = 2 / (2 + x)`.
fn toroidal(
    max_mode: usize,
    x: f64,
    kk: f64,
    ee: f64,
    q: &mut [f64],
    e: &mut [f64],
    ratios: &mut Vec<f64>,
) {
    let zeta = 1.0 + x;
    let k = (2.0 / (2.0 + x)).sqrt();
    let q0 = k * kk;
    // eta = acosh(zeta) without cancellation: ln(1 + x + sqrt(x (2 + x))).
    let root = (x * (2.0 + x)).sqrt();
    let eta = (x + root).ln_1p();
    q[0] = q0;
    if max_mode == 0 {
        let r1 = x * k * kk - 2.0 * ee / k;
        e[0] = x * q0 - r1;
        return;
    }
    if (max_mode as f64 + 1.0) * eta <= FORWARD_LIMIT {
        let mut r = x * k * kk - 2.0 * ee / k; // r_1
        e[0] = x * q0 - r;
        for m in 1..=max_mode {
            let mf = m as f64;
            q[m] = q[m - 1] + r;
            e[m] = r + x * q[m];
            r = ((mf - 0.5) * r + 2.0 * mf * x * q[m]) / (mf + 0.5);
        }
    } else {
        let top = max_mode + 1 + (20.0 / eta).ceil().min(1e7) as usize;
        let mut h = (-eta).exp();
        // h_m for m = top..=1, keeping those up to max_mode + 1 (e_0 needs h_1).
        ratios.clear();
        ratios.resize(max_mode + 2, 0.0);
        for m in (1..=top).rev() {
            let mf = m as f64;
            h = (mf - 0.5) / (2.0 * mf * zeta - (mf + 0.5) * h);
            if m <= max_mode + 1 {
                ratios[m] = h;
            }
        }
        e[0] = q0 * (zeta - ratios[1]);
        for m in 1..=max_mode {
            q[m] = q[m - 1] * ratios[m];
            e[m] = q[m - 1] * (zeta * ratios[m] - 1.0);
        }
    }
}

/// The ring kernels `(G_m, K_m)`, `m = 0..=max_mode` (module doc), of a target and a source ring into
/// `g` and `k` (each of length at least `max_mode + 1`). The target must not lie on the ring (`d > 0`);
/// `max_mode` at most [`MAX_ORDER`] (larger orders are clamped; the slices' extra entries are left
/// untouched).
pub fn ring_kernels_all(max_mode: usize, pair: &RingPair, g: &mut [f64], k: &mut [f64]) {
    ring_kernels_all_in(max_mode, pair, g, k, &mut RingScratch::default());
}

/// Work space of [`ring_kernels_all_in`] (reused across calls to avoid allocation).
#[derive(Debug, Clone, Default)]
pub struct RingScratch {
    q: Vec<f64>,
    e: Vec<f64>,
    ratios: Vec<f64>,
}

/// [`ring_kernels_all`] with caller-held work space.
pub fn ring_kernels_all_in(
    max_mode: usize,
    pair: &RingPair,
    g: &mut [f64],
    k: &mut [f64],
    scratch: &mut RingScratch,
) {
    let max_mode = max_mode
        .min(MAX_ORDER)
        .min(g.len().max(1) - 1)
        .min(k.len().max(1) - 1);
    let d2 = pair.diff[0] * pair.diff[0] + pair.diff[1] * pair.diff[1];
    let b = 2.0 * pair.rho * pair.rho_s;
    let a = d2 + b;
    let quarter = 1.0 / (4.0 * PI);
    let rn = pair.rho * pair.normal[0];
    if b <= 0.0 {
        let s1 = 2.0 * PI / a.sqrt();
        let s3 = s1 / a;
        g[0] = quarter * s1;
        k[0] = quarter * (pair.offset * s3 - rn * s3);
        for m in 1..=max_mode {
            g[m] = 0.0;
            k[m] = 0.0;
        }
        return;
    }
    let x = d2 / b;
    let dd2 = a + b;
    let (kk, ee) = elliptic_ke(d2 / dd2);
    let RingScratch { q, e, ratios } = scratch;
    q.clear();
    q.resize(max_mode + 1, 0.0);
    e.clear();
    e.resize(max_mode + 1, 0.0);
    toroidal(max_mode, x, kk, ee, q, e, ratios);
    let sb = b.sqrt();
    let c1 = 2.0 * 2f64.sqrt() / sb;
    let c3 = -4.0 * 2f64.sqrt() / (sb * (2.0 + x)); // d^2 S3_m = c3 (m - 1/2) e_m
    for m in 0..=max_mode {
        let s1 = c1 * q[m];
        let d2s3 = c3 * (m as f64 - 0.5) * e[m];
        let t = (s1 - d2s3) / b;
        g[m] = quarter * s1;
        k[m] = quarter * (pair.offset * (d2s3 / d2) - rn * t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::axisymmetric::ring::ring_kernels;
    use crate::quadrature::gauss_legendre_unit;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The 3D kernels at azimuth `phi` (target at azimuth 0): `(1/|x - y|, (x - y) . n_y / |x - y|^3)`.
    fn integrand(t: [f64; 2], s: [f64; 2], n: [f64; 2], phi: f64) -> (f64, f64) {
        let (sp, cp) = phi.sin_cos();
        let y = [s[0] * cp, s[0] * sp, s[1]];
        let ny = [n[0] * cp, n[0] * sp, n[1]];
        let d = [t[0] - y[0], -y[1], t[1] - y[2]];
        let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let r = r2.sqrt();
        (
            1.0 / r,
            (d[0] * ny[0] + d[1] * ny[1] + d[2] * ny[2]) / (r2 * r),
        )
    }

    /// Direct `phi`-quadrature of the 3D kernels against `cos(m phi)`, `m = 0..=max`: the periodic
    /// trapezoid with `n` points (exponentially convergent for separated rings).
    fn trapezoid(max: usize, t: [f64; 2], s: [f64; 2], n: [f64; 2], np: usize) -> Vec<(f64, f64)> {
        let h = 2.0 * PI / np as f64;
        let mut out = vec![(0.0, 0.0); max + 1];
        for j in 0..np {
            let phi = h * j as f64;
            let (gi, ki) = integrand(t, s, n, phi);
            for (m, o) in out.iter_mut().enumerate() {
                let c = (m as f64 * phi).cos();
                o.0 += gi * c;
                o.1 += ki * c;
            }
        }
        out.iter()
            .map(|(g, k)| (g * h / (4.0 * PI), k * h / (4.0 * PI)))
            .collect()
    }

    /// The same by composite Gauss (24 points) on `[0, pi]` graded geometrically toward `phi = 0`
    /// (ratio 1/2 down to `phi = 1e-9 min(d, 1)`, then uniform panels of `1 / max` (at most 0.05) up to `pi`), twice
    /// for the symmetric integrand: resolves the `1/phi`-scale peak of a near-coincident ring and the
    /// oscillation of high orders.
    fn graded(max: usize, t: [f64; 2], s: [f64; 2], n: [f64; 2]) -> Vec<(f64, f64)> {
        let rule = gauss_legendre_unit(24);
        let d = ((t[0] - s[0]).powi(2) + (t[1] - s[1]).powi(2)).sqrt();
        let mut cuts = vec![0.0];
        let mut c = 1e-9 * d.min(1.0);
        let step = (1.0 / max.max(1) as f64).min(0.05);
        while c < step {
            cuts.push(c);
            c *= 2.0;
        }
        let mut c = step;
        while c < PI {
            cuts.push(c);
            c += step;
        }
        cuts.push(PI);
        let mut out = vec![(0.0, 0.0); max + 1];
        for w in cuts.windows(2) {
            for &(u, wt) in &rule {
                let phi = w[0] + (w[1] - w[0]) * u;
                let jw = wt * (w[1] - w[0]);
                let (gi, ki) = integrand(t, s, n, phi);
                for (m, o) in out.iter_mut().enumerate() {
                    let c = (m as f64 * phi).cos() * jw;
                    o.0 += gi * c;
                    o.1 += ki * c;
                }
            }
        }
        out.iter()
            .map(|(g, k)| (2.0 * g / (4.0 * PI), 2.0 * k / (4.0 * PI)))
            .collect()
    }

    fn all(max: usize, t: [f64; 2], s: [f64; 2], n: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
        let mut g = vec![0.0; max + 1];
        let mut k = vec![0.0; max + 1];
        ring_kernels_all(max, &RingPair::new(t, s, n), &mut g, &mut k);
        (g, k)
    }

    fn random_normal(rng: &mut ChaCha8Rng) -> [f64; 2] {
        let a = 2.0 * PI * rng.random::<f64>();
        [a.cos(), a.sin()]
    }

    #[test]
    fn all_modes_match_direct_quadrature_at_separated_rings() {
        // Random rings at meridian distance 0.3..2 (both recurrence directions), m up to 200:
        // agreement to 1e-13 of the mode-0 magnitudes (G_0 and G_0 / min(d, 1) for K).
        let mut rng = ChaCha8Rng::seed_from_u64(24);
        for case in 0..30 {
            let t = [
                0.05 + 1.5 * rng.random::<f64>(),
                2.0 * rng.random::<f64>() - 1.0,
            ];
            let s = [
                0.05 + 1.5 * rng.random::<f64>(),
                2.0 * rng.random::<f64>() - 1.0,
            ];
            let d = ((t[0] - s[0]).powi(2) + (t[1] - s[1]).powi(2)).sqrt();
            if d < 0.3 {
                continue;
            }
            let n = random_normal(&mut rng);
            let max = [2, 20, 200][case % 3];
            let (g, k) = all(max, t, s, n);
            let refs = trapezoid(max, t, s, n, 4096);
            let g0 = refs[0].0;
            let kscale = g0 / d.min(1.0);
            for m in 0..=max {
                let (gb, kb) = refs[m];
                assert!(
                    (g[m] - gb).abs() <= 1e-13 * g0,
                    "G_{m} at {t:?} {s:?}: {} vs {gb}",
                    g[m]
                );
                assert!(
                    (k[m] - kb).abs() <= 1e-13 * kscale,
                    "K_{m} at {t:?} {s:?}: {} vs {kb}",
                    k[m]
                );
            }
        }
    }

    #[test]
    fn all_modes_match_graded_quadrature_next_to_the_ring() {
        // Targets at meridian distance 1e-6..0.3 from the ring (the forward recurrence, the switch and
        // the backward one), m up to 200, against graded Gauss quadrature in phi: 1e-12 of the mode-0
        // magnitudes (G_0, and G_0 / d for K, whose scale is 1/d next to the ring).
        let mut rng = ChaCha8Rng::seed_from_u64(2424);
        for case in 0..24 {
            let s = [
                0.2 + 1.3 * rng.random::<f64>(),
                2.0 * rng.random::<f64>() - 1.0,
            ];
            let d = 10f64.powf(-6.0 + 5.5 * rng.random::<f64>());
            let a = 2.0 * PI * rng.random::<f64>();
            let t = [s[0] + d * a.cos(), s[1] + d * a.sin()];
            let n = random_normal(&mut rng);
            let max = [3, 50, 200][case % 3];
            let (g, k) = all(max, t, s, n);
            let refs = graded(max, t, s, n);
            let g0 = refs[0].0;
            let kscale = g0 / d.min(1.0);
            for m in 0..=max {
                let (gb, kb) = refs[m];
                assert!(
                    (g[m] - gb).abs() <= 1e-12 * g0,
                    "G_{m} at d = {d:e}: {} vs {gb}",
                    g[m]
                );
                assert!(
                    (k[m] - kb).abs() <= 1e-12 * kscale,
                    "K_{m} at d = {d:e}: {} vs {kb} (scale {kscale:e})",
                    k[m]
                );
            }
        }
    }

    #[test]
    fn modes_zero_and_one_agree_with_the_elliptic_kernels() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200 {
            let s = [
                0.05 + 1.5 * rng.random::<f64>(),
                2.0 * rng.random::<f64>() - 1.0,
            ];
            let d = 10f64.powf(-8.0 + 8.0 * rng.random::<f64>());
            let a = 2.0 * PI * rng.random::<f64>();
            let t = [(s[0] + d * a.cos()).abs(), s[1] + d * a.sin()];
            let n = random_normal(&mut rng);
            let pair = RingPair::new(t, s, n);
            for max in [1, 40] {
                let (g, k) = all(max, t, s, n);
                for m in 0..=1 {
                    let (ge, ke) = ring_kernels(m as u32, &pair).unwrap_or((f64::NAN, f64::NAN));
                    let (g0, _) = ring_kernels(0, &pair).unwrap_or((f64::NAN, f64::NAN));
                    let kscale = g0 / d.min(1.0);
                    assert!((g[m] - ge).abs() <= 1e-13 * g0, "G_{m} d = {d:e}");
                    assert!((k[m] - ke).abs() <= 1e-12 * kscale, "K_{m} d = {d:e}");
                }
            }
        }
        // On the axis: only mode 0.
        let (g, k) = all(3, [0.0, 2.0], [1.0, 0.0], [1.0, 0.0]);
        let (ge, ke) = ring_kernels(0, &RingPair::new([0.0, 2.0], [1.0, 0.0], [1.0, 0.0]))
            .unwrap_or((f64::NAN, f64::NAN));
        assert!((g[0] - ge).abs() < 1e-15 && (k[0] - ke).abs() < 1e-15);
        assert!(g[1..].iter().chain(&k[1..]).all(|&v| v == 0.0));
    }
}
