//! Spherical harmonics: closed forms, orthonormality, the addition theorem, the ladder gradients against
//! finite differences, and the two routes to the vector harmonics.

use janus_exact::gauss::gauss_legendre;
use janus_exact::spherical_harmonics::{
    full, normalized_legendre, normalized_legendre_with_derivatives, packed, spherical_harmonic,
    vector_harmonics, ExteriorHarmonic, HarmonicSums, LegendreRecurrence,
};
use nalgebra::{Complex, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn random_point(rng: &mut ChaCha8Rng, rmin: f64, rmax: f64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n * rng.random_range(rmin..rmax);
        }
    }
}

#[test]
fn legendre_matches_closed_forms() {
    for theta in [0.0, 0.3, 1.2, PI / 2.0, 2.5, PI] {
        let (s, c) = f64::sin_cos(theta);
        let p = normalized_legendre(3, theta);
        let k = |v: f64| v / (4.0 * PI).sqrt();
        let want = [
            (0, 0, k(1.0)),
            (1, 0, k(3f64.sqrt() * c)),
            (1, 1, -k((1.5f64).sqrt() * s)),
            (2, 0, k(5f64.sqrt() * 0.5 * (3.0 * c * c - 1.0))),
            (2, 1, -k((7.5f64).sqrt() * s * c)),
            (2, 2, k((15.0f64 / 8.0).sqrt() * s * s)),
            (3, 0, k(7f64.sqrt() * 0.5 * (5.0 * c * c * c - 3.0 * c))),
            (3, 3, -k((35.0f64 / 16.0).sqrt() * s * s * s)),
        ];
        for (l, m, v) in want {
            assert!(
                (p[packed(l, m)] - v).abs() < 1e-15,
                "l {l} m {m} theta {theta}"
            );
        }
        // The derivative and m P / sin(theta) against the closed forms of degree 2.
        let d = normalized_legendre_with_derivatives(&LegendreRecurrence::new(3), theta);
        let d21 = -k((7.5f64).sqrt() * (c * c - s * s));
        assert!((d.dtheta[packed(2, 1)] - d21).abs() < 1e-14);
        assert!((d.dtheta[packed(2, 0)] + k(5f64.sqrt() * 3.0 * c * s)).abs() < 1e-14);
        assert!((d.m_over_sin[packed(2, 2)] - 2.0 * k((15.0f64 / 8.0).sqrt() * s)).abs() < 1e-15);
        assert!((d.m_over_sin[packed(1, 1)] + k((1.5f64).sqrt())).abs() < 1e-15);
    }
}

#[test]
fn theta_derivative_matches_finite_differences_to_degree_80() {
    let rec = LegendreRecurrence::new(80);
    let h = 1e-6;
    for theta in [0.05, 0.7, 1.9, 3.0] {
        let d = normalized_legendre_with_derivatives(&rec, theta);
        let (p1, p0) = (
            normalized_legendre(80, theta + h),
            normalized_legendre(80, theta - h),
        );
        for l in 0..=80 {
            for m in 0..=l {
                let i = packed(l, m);
                let fd = (p1[i] - p0[i]) / (2.0 * h);
                // FD error h^2 |P'''| / 6 with |P'''| <= 4 (l+1)^3, and rounding 1e-14 (l+1) / h.
                let lf = l as f64 + 1.0;
                let tol = 1e-14 * lf / h + h * h * 4.0 * lf.powi(3) / 6.0;
                assert!(
                    (d.dtheta[i] - fd).abs() < tol,
                    "l {l} m {m}: {} {fd}",
                    d.dtheta[i]
                );
            }
        }
    }
}

#[test]
fn harmonics_are_orthonormal_to_degree_100() {
    let lmax = 100;
    let (x, w) = gauss_legendre(lmax + 1);
    let rec = LegendreRecurrence::new(lmax);
    let mut p = Vec::new();
    // int Y_lm conj(Y_l'm) = 2 pi int Pbar_lm Pbar_l'm dx = delta_ll'; exact with lmax + 1 nodes.
    let mut gram = vec![0.0; (lmax + 1) * (lmax + 1)];
    for m in [0usize, 1, 7, 50, 99, 100] {
        gram.iter_mut().for_each(|g| *g = 0.0);
        for (&xj, &wj) in x.iter().zip(&w) {
            rec.reduced(xj, &mut p);
            let s = (1.0 - xj * xj).sqrt().powi(m as i32);
            for l in m..=lmax {
                for k in m..=lmax {
                    gram[l * (lmax + 1) + k] +=
                        2.0 * PI * wj * p[packed(l, m)] * p[packed(k, m)] * s * s;
                }
            }
        }
        for l in m..=lmax {
            for k in m..=lmax {
                let want = if l == k { 1.0 } else { 0.0 };
                let g = gram[l * (lmax + 1) + k];
                assert!((g - want).abs() < 1e-13, "m {m} l {l} k {k}: {g}");
            }
        }
    }
}

#[test]
fn addition_theorem_to_degree_100() {
    // sum_m |Y_lm|^2 = (2l + 1) / (4 pi) at any point.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20 {
        let theta = rng.random_range(0.0..PI);
        let p = normalized_legendre(100, theta);
        for l in [0usize, 1, 10, 60, 100] {
            let s: f64 = (0..=l)
                .map(|m| p[packed(l, m)].powi(2) * if m == 0 { 1.0 } else { 2.0 })
                .sum();
            let want = (2 * l + 1) as f64 / (4.0 * PI);
            assert!(
                (s - want).abs() < 1e-14 * (l + 1) as f64 * want,
                "l {l}: {s} {want}"
            );
        }
    }
    // Negative orders: Y_l^(-m) = (-1)^m conj(Y_l^m).
    let (y, ym) = (
        spherical_harmonic(5, 3, 0.7, 1.1),
        spherical_harmonic(5, -3, 0.7, 1.1),
    );
    assert!((ym + y.conj()).norm() < 1e-15);
}

fn random_real_harmonic(rng: &mut ChaCha8Rng, lmax: usize) -> ExteriorHarmonic {
    let mut f = ExteriorHarmonic::zeros(lmax);
    for l in 0..=lmax {
        f.coef[full(l, 0)] = Complex::new(rng.random_range(-1.0..1.0), 0.0);
        for m in 1..=l as i64 {
            let c = Complex::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            f.coef[full(l, m)] = c;
            f.coef[full(l, -m)] = if m % 2 == 0 { c.conj() } else { -c.conj() };
        }
    }
    f
}

#[test]
fn ladder_gradients_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let f = random_real_harmonic(&mut rng, 12);
    let [gx, gy, gz] = f.gradient();
    let sums = HarmonicSums::new(&[&f, &gx, &gy, &gz]);
    let h = 1e-5;
    for _ in 0..30 {
        let x = random_point(&mut rng, 1.0, 3.0);
        let v = sums.values(&x, 4);
        // The fast path equals the direct sum.
        assert!((v[0] - f.value(&x).re).abs() < 1e-13 * (1.0 + v[0].abs()));
        assert!(f.value(&x).im.abs() < 1e-13);
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let fd = (f.value(&(x + e)).re - f.value(&(x - e)).re) / (2.0 * h);
            // FD error h^2 f''' / 6 (f''' ~ 12^3 |f|) plus rounding 1e-16 |f| / h.
            assert!(
                (v[1 + k] - fd).abs() < 1e-6,
                "component {k}: {} {fd}",
                v[1 + k]
            );
        }
    }
}

#[test]
fn solid_harmonics_are_harmonic() {
    // The trace of the ladder Hessian vanishes, and each solid harmonic's Hessian trace for l up to 40.
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let f = random_real_harmonic(&mut rng, 40);
    let h = f.hessian();
    let sums = HarmonicSums::new(&[&f, &h[0], &h[3], &h[5]]);
    for _ in 0..20 {
        let x = random_point(&mut rng, 1.0, 2.0);
        let v = sums.values(&x, 4);
        let scale = v[1].abs() + v[2].abs() + v[3].abs();
        assert!(
            (v[1] + v[2] + v[3]).abs() < 1e-12 * scale,
            "{} of {scale}",
            v[1] + v[2] + v[3]
        );
    }
    // A single I_lm against r^(-l-1) Y_lm.
    let x: Vector3<f64> = Vector3::new(0.3, -1.1, 0.8);
    let (r, theta, phi) = (x.norm(), (x.z / x.norm()).acos(), x.y.atan2(x.x));
    for (l, m) in [(0usize, 0i64), (3, 2), (7, -5), (30, 17)] {
        let mut g = ExteriorHarmonic::zeros(l);
        g.coef[full(l, m)] = Complex::new(1.0, 0.0);
        let want = spherical_harmonic(l, m, theta, phi) * r.powi(-(l as i32) - 1);
        assert!((g.value(&x) - want).norm() < 1e-14 * (1.0 + want.norm()));
    }
}

#[test]
fn vector_harmonics_by_both_routes_agree() {
    // Psi = d_theta Y e_theta + (i m / sin) Y e_phi from the theta derivative, against the solid
    // harmonics' gradient route; Phi = n x Psi; poles included on the gradient route.
    let lmax = 30;
    let rec = LegendreRecurrence::new(lmax);
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    for _ in 0..10 {
        let theta = rng.random_range(0.01..PI - 0.01);
        let phi = rng.random_range(0.0..2.0 * PI);
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let n = Vector3::new(st * cp, st * sp, ct);
        let et = Vector3::new(ct * cp, ct * sp, -st).map(|v| Complex::new(v, 0.0));
        let ep = Vector3::new(-sp, cp, 0.0).map(|v| Complex::new(v, 0.0));
        let d = normalized_legendre_with_derivatives(&rec, theta);
        let vh = vector_harmonics(lmax, &n);
        for l in 0..=lmax {
            for m in 0..=l {
                let i = packed(l, m);
                let e = Complex::from_polar(1.0, m as f64 * phi);
                let psi = et * (e * d.dtheta[i]) + ep * (e * Complex::new(0.0, d.m_over_sin[i]));
                let (y, psi2, phi2) = (vh[i].y, vh[i].psi, vh[i].phi);
                assert!((y - e * d.value[i]).norm() < 1e-13);
                assert!(
                    (psi - psi2).norm() < 1e-12 * (1.0 + l as f64),
                    "l {l} m {m}"
                );
                let nc = n.map(|v| Complex::new(v, 0.0));
                assert!((nc.cross(&psi) - phi2).norm() < 1e-12 * (1.0 + l as f64));
            }
        }
    }
    // At the pole Psi_11 is finite and tangential: n . Psi = 0.
    let vh = vector_harmonics(3, &Vector3::z());
    for l in 1..=3 {
        for m in 0..=l {
            let psi = vh[packed(l, m)].psi;
            assert!(psi.z.norm() < 1e-15 && psi.iter().all(|c| c.re.is_finite()));
        }
    }
}
