//! Quadrature on the reference triangle `xi, eta >= 0, xi + eta <= 1` (area 1/2).
//!
//! The 7-point rule of degree 5 (Radon 1948; as tabulated by Dunavant 1985, rule 5). Weights here sum to
//! 1/2, the reference area.
//!
//! Tested by: `crates/mesh/src/quadrature.rs` (`degree_five_is_exact_for_all_monomials_up_to_five`).

/// One quadrature point: `(xi, eta, weight)`.
pub type QuadPoint = (f64, f64, f64);

/// The 7-point, degree-5 rule on the reference triangle (weights sum to 1/2).
pub fn triangle_degree5() -> [QuadPoint; 7] {
    const A1: f64 = 0.059_715_871_789_769_82;
    const B1: f64 = 0.470_142_064_105_115_1;
    const W1: f64 = 0.132_394_152_788_506_2;
    const A2: f64 = 0.797_426_985_353_087_3;
    const B2: f64 = 0.101_286_507_323_456_3;
    const W2: f64 = 0.125_939_180_544_827_2;
    const W0: f64 = 0.225;
    let third = 1.0 / 3.0;
    [
        (third, third, 0.5 * W0),
        (A1, B1, 0.5 * W1),
        (B1, A1, 0.5 * W1),
        (B1, B1, 0.5 * W1),
        (A2, B2, 0.5 * W2),
        (B2, A2, 0.5 * W2),
        (B2, B2, 0.5 * W2),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact monomial integrals: int xi^p eta^q = p! q! / (p + q + 2)!.
    fn exact(p: i32, q: i32) -> f64 {
        let f = |n: i32| (1..=n).map(f64::from).product::<f64>();
        f(p) * f(q) / f(p + q + 2)
    }

    #[test]
    fn degree_five_is_exact_for_all_monomials_up_to_five() {
        for p in 0..=5 {
            for q in 0..=(5 - p) {
                let s: f64 = triangle_degree5()
                    .iter()
                    .map(|&(x, y, w)| w * x.powi(p) * y.powi(q))
                    .sum();
                assert!((s - exact(p, q)).abs() < 1e-15, "p={p} q={q}: {s}");
            }
        }
    }
}
