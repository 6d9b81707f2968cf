//! Truncation control: bounds are honest, terms grow as tolerance shrinks, Legendre machinery is sound.

use janus_series::janus_balance::JanusBalance;
use janus_series::legendre::{legendre_p, legendre_p_dp};
use janus_series::quadrature::gauss_legendre;
use janus_series::{shape_functions, JanusParticle, SeriesOptions, Truncation};

fn tol(t: f64) -> SeriesOptions {
    SeriesOptions {
        truncation: Truncation::Tolerance(t),
        ..Default::default()
    }
}

/// The reported bound covers the actual error (measured against a 1e-14 evaluation), and tighter
/// tolerances take more terms; near contact (R = 1.01) thousands of terms are summed and still converge.
#[test]
fn error_bounds_are_honest_at_every_distance() {
    let p = JanusParticle::new(0.3, -2.0, 1.0).unwrap();
    for r in [1.01, 1.05, 1.2, 2.0, 8.0] {
        let exact = p.velocity(10.0, r, 0.8, &tol(1e-14)).unwrap();
        let mut last_terms = 0;
        for t in [1e-4, 1e-8, 1e-12] {
            let v = p.velocity(10.0, r, 0.8, &tol(t)).unwrap();
            assert!(v.converged, "R={r} tol={t}");
            for (a, b) in [
                (v.velocity.u_r, exact.velocity.u_r),
                (v.velocity.u_phi, exact.velocity.u_phi),
                (v.velocity.omega_z, exact.velocity.omega_z),
            ] {
                assert!(
                    (a - b).abs() <= v.err_bound + exact.err_bound,
                    "R={r} tol={t}: {a} vs {b}"
                );
            }
            let scale = v.velocity.max_abs();
            assert!(
                v.err_bound <= 1.01 * t * scale.max(1.0) * 10.0,
                "R={r} tol={t}: {}",
                v.err_bound
            );
            assert!(v.terms >= last_terms);
            last_terms = v.terms;
        }
        if r == 1.01 {
            assert!(
                last_terms > 2000,
                "R = 1.01 needs thousands of terms, used {last_terms}"
            );
        }
    }
}

/// The paper's fixed 400 terms: at R = 2 the geometric series are converged, and what is left is the
/// algebraic B9 tail (~1e-5 in Gamma), reported in err_bound.
#[test]
fn paper_mode_sums_400_terms() {
    let p = JanusParticle::new(0.3, -2.0, 1.0).unwrap();
    let o = SeriesOptions {
        truncation: Truncation::Terms(400),
        ..Default::default()
    };
    let v = p.velocity(10.0, 2.0, 0.8, &o).unwrap();
    let exact = p.velocity(10.0, 2.0, 0.8, &tol(1e-13)).unwrap();
    assert_eq!(v.terms, 400);
    let diff = (v.velocity.u_r - exact.velocity.u_r).abs();
    assert!(
        diff > 1e-7 && diff <= v.err_bound,
        "{diff} vs {}",
        v.err_bound
    );
    let s = shape_functions(p.balance(), 2.0, 0.8, &o).unwrap();
    let t = shape_functions(p.balance(), 2.0, 0.8, &tol(1e-13)).unwrap();
    assert!((s.m.value - t.m.value).abs() < 1e-15);
}

/// Legendre orthogonality by Gauss-Legendre quadrature: int P_m P_n = 2 delta_mn / (2n+1).
#[test]
fn legendre_orthogonality() {
    let (x, w) = gauss_legendre(64);
    let tables: Vec<Vec<f64>> = x.iter().map(|&xi| legendre_p(60, xi)).collect();
    for m in 0..=60 {
        for n in 0..=60 {
            let s: f64 = tables.iter().zip(&w).map(|(p, wi)| wi * p[m] * p[n]).sum();
            let exact = if m == n {
                2.0 / (2.0 * n as f64 + 1.0)
            } else {
                0.0
            };
            assert!((s - exact).abs() < 1e-14, "m={m} n={n}: {s}");
        }
    }
}

/// P_n' against central differences of P_n (error h^2 P''' / 6).
#[test]
fn legendre_derivative_against_finite_differences() {
    let h = 1e-5;
    for x in [-0.93, -0.2, 0.41, 0.88] {
        let (_, dp) = legendre_p_dp(30, x);
        let pp = legendre_p(30, x + h);
        let pm = legendre_p(30, x - h);
        for n in 0..=30 {
            let fd = (pp[n] - pm[n]) / (2.0 * h);
            assert!(
                (fd - dp[n]).abs() < 1e-6 * (1.0 + dp[n].abs()),
                "n={n} x={x}"
            );
        }
    }
}

/// K_n stays accurate as chi -> 1, where the printed difference (P_{n-1} - P_{n+1}) / (1 - chi) loses
/// every digit: compare with the Taylor expansion about x = -1,
/// K_n = (2n+1)(1+chi)/(n(n+1)) [P_n'(-1) + eps P_n''(-1)] + O(eps^2), eps = 1 - chi,
/// P_n'(-1) = (-1)^(n+1) n(n+1)/2, P_n''(-1) = (-1)^n (n-1) n (n+1) (n+2) / 8.
#[test]
fn k_n_accurate_near_full_coverage_and_finite_at_high_degree() {
    let chi = 0.999_999;
    let eps = 1.0 - chi;
    let b = JanusBalance::new(chi).unwrap();
    for c in b.coefficients().take(10) {
        let n = c.n as f64;
        let s = if c.n % 2 == 0 { 1.0 } else { -1.0 };
        let d1 = -s * n * (n + 1.0) / 2.0;
        let d2 = s * (n - 1.0) * n * (n + 1.0) * (n + 2.0) / 8.0;
        let taylor = (2.0 * n + 1.0) * (1.0 + chi) / (n * (n + 1.0)) * (d1 + eps * d2);
        // The next Taylor term is ~ eps^2 n^6 / 48 relative to n^2: < 1e-10 here.
        assert!(
            (c.k - taylor).abs() < 1e-9 * taylor.abs(),
            "n={}: {} vs {taylor}",
            c.n,
            c.k
        );
    }
    for chi in [-0.999_999, 0.0, 0.999_999] {
        let b = JanusBalance::new(chi).unwrap();
        let last = b.coefficients().take(10_000).last().unwrap();
        assert!(last.k.is_finite() && last.z.is_finite() && last.e.is_finite());
        assert!(last.k.abs() < 2.0 * (2.0 * 10_000.0 + 1.0));
    }
}
