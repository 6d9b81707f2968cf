//! The evidence table of `docs/errata.md`: `janus study errata`.
//!
//! The shape functions M, N, omega of Eq. 7 from the corrected forms, the SI's printed forms (Eqs.
//! B15a, B15b, B23) and the reference quadrature of Eq. 3, which is independent of all of them: the
//! reference velocity (beta = -2, alpha = 10, u0 = 1) is inverted through Eq. 7 for the shape functions
//! it implies, `M = (U_R / u0 - Gamma cos(Theta) + 2 alpha / R^2) / (alpha (1 - beta))`,
//! `N = (Gamma - U_phi / (u0 sin(Theta))) / (alpha (1 - beta))`,
//! `omega = -Omega_z / (3/2 alpha (1 - beta) sin(Theta) u0)`; then the leading-order check at R/a = 20.

use janus_core::MarkdownTable;
use janus_series::reference::{velocity as reference, ReferenceError, ReferenceOptions};
use janus_series::{shape_functions, Formula, JanusParticle, SeriesOptions};

use super::sections::Section;

/// The scenes `(chi, R/a, Theta)` of the table.
pub const SCENES: [(f64, f64, f64); 5] = [
    (0.0, 2.0, 0.7),
    (0.3, 2.5, 0.7),
    (-0.5, 1.5, 2.0),
    (0.9, 3.0, 1.2),
    (0.3, 20.0, 0.7),
];

/// The table and the leading-order check (as text after it).
pub fn run() -> Result<(Vec<Section>, String), ReferenceError> {
    let (beta, alpha, u0) = (-2.0, 10.0, 1.0);
    let refopt = ReferenceOptions {
        theta_level: 7,
        phi_points: 256,
    };
    let mut t = MarkdownTable::new([
        "chi",
        "R/a",
        "Theta",
        "quantity",
        "reference (Eq. 3 quadrature)",
        "corrected",
        "printed",
        "printed - reference",
    ]);
    for (chi, r, theta) in SCENES {
        let p = JanusParticle::new(chi, beta, u0)?;
        let q = reference(p.balance(), beta, alpha, r, theta, &refopt)?;
        let gamma = p.gamma().value;
        let c = 1.0 - beta;
        let (s, co) = theta.sin_cos();
        // Invert Eq. 7 for the shape functions seen by the reference.
        let m_ref = (q.u[0] / u0 - gamma * co + 2.0 * alpha / (r * r)) / (alpha * c);
        let n_ref = (gamma - q.u[1] / (u0 * s)) / (alpha * c);
        let w_ref = -q.omega[2] / (1.5 * alpha * c * s * u0);
        let o = |f| SeriesOptions {
            formula: f,
            ..Default::default()
        };
        let sc = shape_functions(p.balance(), r, theta, &o(Formula::Corrected))?;
        let sp = shape_functions(p.balance(), r, theta, &o(Formula::Printed))?;
        for (name, rv, cv, pv) in [
            ("M", m_ref, sc.m.value, sp.m.value),
            ("N", n_ref, sc.n.value, sp.n.value),
            ("omega", w_ref, sc.omega.value, sp.omega.value),
        ] {
            t.row([
                chi.to_string(),
                r.to_string(),
                theta.to_string(),
                name.to_string(),
                format!("{rv:.12e}"),
                format!("{cv:.12e}"),
                format!("{pv:.12e}"),
                format!("{:+.3e}", pv - rv),
            ]);
        }
    }
    let (chi, theta) = (0.3f64, 0.7f64);
    let lead = 0.75 * chi * (1.0 - chi * chi) * theta.cos() / 400.0;
    let check = format!(
        "\nLeading-order check (R/a = 20, where the rho^2 term dominates): for chi = 0.3, Theta = 0.7,\n\
         the corrected leading N term +(3/4) chi (1 - chi^2) cos(Theta) rho^2 = {lead:.6e};\n\
         the printed one is its negative. omega_printed / omega = sqrt(1 - chi^2) = {:.12}.\n",
        (1.0 - chi * chi).sqrt()
    );
    Ok((vec![Section::bare(t)], check))
}
