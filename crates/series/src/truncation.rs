//! Truncation control: how many terms a series sums, and the bound on what it leaves out.
//!
//! The velocity series M, N and omega (SI Eqs. B15, B23) are power series in rho = a / R whose
//! coefficients are bounded by explicit polynomials in n (see `velocity.rs`); for such a series
//!
//!   sum_{k >= m} (A + B k) rho^(k+1) = rho^(m+1) [ A / (1 - rho) + B (m / (1 - rho) + rho / (1 - rho)^2) ],
//!
//! which is the rigorous tail bound used here. Series that converge only algebraically (the free-space
//! Janus balance B, partial sums ~N^-2 from the limit, and the isolated-particle surface concentration
//! C_a and its gradient, whose terms decay like n^-2 and n^-1) are not summed
//! in tolerance mode: they are replaced by integral representations (see `activity_field.rs`).
//!
//! Tested by: `crates/series/src/truncation.rs` (`tail_formula_matches_direct_sum`: the tail bound),
//! `crates/series/tests/series/truncation.rs` (`error_bounds_are_honest_at_every_distance`).

use crate::error::SeriesError;
use serde::Serialize;

/// The largest number of terms any series may use (R / a = 1.001 needs about 3.5e4 for 1e-12).
pub const MAX_TERMS: usize = 200_000;

/// How a series is truncated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Truncation {
    /// Sum until the rigorous tail bound is below `tol` times the magnitude of the result; use closed
    /// forms and integral representations where the series converge slowly.
    Tolerance(f64),
    /// Sum exactly this many terms of every printed series (n = 1..=terms), as the paper does (400).
    Terms(usize),
}

impl Default for Truncation {
    fn default() -> Self {
        Truncation::Tolerance(1e-12)
    }
}

impl Truncation {
    /// Check the setting.
    pub fn validate(self) -> Result<Self, SeriesError> {
        match self {
            Truncation::Tolerance(t) if !(t > 0.0 && t < 1.0) => {
                Err(SeriesError::BadTolerance { value: t })
            }
            Truncation::Terms(n) if n == 0 || n > MAX_TERMS => Err(SeriesError::BadTermCount {
                value: n,
                max: MAX_TERMS,
            }),
            ok => Ok(ok),
        }
    }
}

/// A value with its error bound and the number of series terms it used.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Certified {
    /// The value.
    pub value: f64,
    /// Bound (or, for quadratures, estimate) of the absolute error.
    pub err_bound: f64,
    /// Series terms summed (0 where a closed form or an integral representation was used).
    pub terms: usize,
}

/// Tail of sum_{k >= m} (a + b k) rho^(k+1), for 0 <= rho < 1.
pub fn linear_geometric_tail(a: f64, b: f64, rho: f64, m: usize) -> f64 {
    linear_geometric_tail_from(a, b, rho, m, rho.powi(m as i32 + 1))
}

/// [`linear_geometric_tail`] with rho^(m+1) supplied (the summation loops carry it).
pub fn linear_geometric_tail_from(a: f64, b: f64, rho: f64, m: usize, rho_pow: f64) -> f64 {
    let q = 1.0 - rho;
    rho_pow * (a / q + b * (m as f64 / q + rho / (q * q)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tail_formula_matches_direct_sum() {
        let (a, b, rho) = (3.0, 0.7, 0.8f64);
        for m in [1usize, 5, 30] {
            let direct: f64 = (m..5000)
                .map(|k| (a + b * k as f64) * rho.powi(k as i32 + 1))
                .sum();
            let t = linear_geometric_tail(a, b, rho, m);
            assert!(
                (t - direct).abs() < 1e-12 * direct,
                "m={m}: {t} vs {direct}"
            );
        }
    }
}
