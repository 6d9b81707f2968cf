//! Legendre polynomials by the three-term (Bonnet) recurrence
//!
//! `P_0 = 1`, `P_1 = x`, `(n + 1) P_(n+1) = (2n + 1) x P_n - n P_(n-1)`, and, for `x = cos(theta)`,
//! `sin(theta) P_n'(x) = n (P_(n-1) - x P_n) / sin(theta)` (from `(1 - x^2) P_n' = n (P_(n-1) - x P_n)`).
//! Abramowitz and Stegun 8.5.3 and 8.5.4 (DLMF 14.10.3, 14.10.5).
//!
//! Tested by: `crates/exact/src/legendre.rs` (`recurrence_matches_closed_forms_and_derivative_identity`).

/// `P_l(x)`.
pub fn legendre_p(l: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if l == 0 {
        return 1.0;
    }
    for k in 2..=l {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    p1
}

/// `P_n(x)` for `n = 0..=nmax`.
pub fn legendre_p_all(x: f64, nmax: usize) -> Vec<f64> {
    let mut p = vec![0.0; nmax + 1];
    p[0] = 1.0;
    if nmax >= 1 {
        p[1] = x;
    }
    for n in 1..nmax {
        p[n + 1] = ((2 * n + 1) as f64 * x * p[n] - n as f64 * p[n - 1]) / (n + 1) as f64;
    }
    p
}

/// `P_n(x)` and `sin(theta) P_n'(x)` for `n = 0..=nmax`, with `x = cos(theta)` and `st = sin(theta) > 0`.
pub fn legendre_p_and_sin_dp(x: f64, st: f64, nmax: usize) -> (Vec<f64>, Vec<f64>) {
    let p = legendre_p_all(x, nmax);
    let mut s = vec![0.0; nmax + 1];
    for n in 1..=nmax {
        s[n] = n as f64 * (p[n - 1] - x * p[n]) / st;
    }
    (p, s)
}

/// `(1 - x^2) P_n'(x)` for `n = 0..=nmax`.
pub fn sin2_dlegendre(x: f64, nmax: usize) -> Vec<f64> {
    let p = legendre_p_all(x, nmax);
    (0..=nmax)
        .map(|n| {
            if n == 0 {
                0.0
            } else {
                n as f64 * (p[n - 1] - x * p[n])
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recurrence_matches_closed_forms_and_derivative_identity() {
        for x in [-1.0, -0.4, 0.0, 0.3, 0.9, 1.0] {
            let p2 = 0.5 * (3.0 * x * x - 1.0);
            let p3 = 0.5 * (5.0 * x * x * x - 3.0 * x);
            assert!((legendre_p(2, x) - p2).abs() < 1e-15);
            assert!((legendre_p(3, x) - p3).abs() < 1e-15);
            let all = legendre_p_all(x, 3);
            assert!((all[3] - p3).abs() < 1e-15);
            // (1 - x^2) P_3' = (1 - x^2) (15 x^2 - 3) / 2.
            let want = (1.0 - x * x) * (15.0 * x * x - 3.0) / 2.0;
            assert!((sin2_dlegendre(x, 3)[3] - want).abs() < 1e-14);
        }
    }
}
