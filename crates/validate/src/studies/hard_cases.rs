//! Hard cases: near contact, |chi| = 0.99, beta near 1 and near the zero of Gamma, Theta within 1e-8 of
//! 0 and pi, |alpha| = 100. Every result must be finite and within its stated error of the reference
//! quadrature, or be reported "unresolved" with the reason.

use crate::cases::Case;
use crate::series_check::{check_case, CaseResult};
use crate::ValidateError;
use janus_series::JanusParticle;
use std::f64::consts::PI;

/// The hard-case matrix.
pub fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    let mut add = |name: &str, chi: f64, beta: f64, alpha: f64, r: f64, theta: f64| {
        v.push(Case {
            name: name.to_string(),
            chi,
            beta,
            alpha,
            u0: 1.0,
            r,
            theta,
        })
    };
    add("contact-1.01", 0.0, -2.0, 10.0, 1.01, 0.3 * PI);
    add("contact-1.01-chi", 0.3, 5.0, -10.0, 1.01, PI / 2.0);
    add("contact-1.05", -0.5, -15.0, 1.0, 1.05, 0.1);
    add("chi+0.99", 0.99, -2.0, 10.0, 2.0, 0.7);
    add("chi-0.99", -0.99, 5.0, -10.0, 2.0, 2.0);
    add("beta-near-1", 0.3, 1.0 + 1e-9, 10.0, 1.5, 1.0);
    add("theta-1e-8", 0.3, -2.0, 10.0, 2.0, 1e-8);
    add("theta-pi-1e-8", -0.5, 5.0, -10.0, 2.0, PI - 1e-8);
    add("alpha+100", 0.0, 10.0, 100.0, 3.0, 1.2);
    add("alpha-100", 0.5, -2.0, -100.0, 1.2, 2.5);
    // beta at the zero of Gamma: Gamma = 1 + chi - (1 - beta) B = 0.
    if let Ok(p) = JanusParticle::new(0.3, 0.0, 1.0) {
        let b = p.b().value;
        add("gamma-zero", 0.3, 1.0 - 1.3 / b, 10.0, 2.0, 0.8);
        add("gamma-zero-free", 0.3, 1.0 - 1.3 / b, 0.0, 2.0, 0.8);
    }
    v
}

/// Run the hard cases.
pub fn run() -> Vec<Result<CaseResult, ValidateError>> {
    crate::series_check::run_cases(&cases(), || ())
}

/// Run one (exposed for tests).
pub fn run_one(case: &Case) -> Result<CaseResult, ValidateError> {
    check_case(case)
}
