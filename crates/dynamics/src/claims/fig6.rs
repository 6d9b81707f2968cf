//! Fig. 6 (alpha = 10, beta = 0.644, U0 = -1, chi = 0): is there a continuum of orbiting states? And
//! Fig. 7b's orbit (R about 4.4, Theta about 0.086 pi) on the same branch.
//!
//! A continuum would be a curve on which F = (dR/dt, dTheta/dt) = (U_R, Omega_z - U_phi / R) vanishes
//! (paper Eq. 1). [`fig6_nullcline`] follows the nullcline U_R = 0 (R solved by Brent at each Theta)
//! and reports dTheta/dt along it; [`orbit_branch_scan`] follows the orbiting branch and the
//! Theta-eigenvalue lambda_Theta = dF_Theta/dTheta of the Theta = 0 stationary point as beta varies:
//! the orbit is born where lambda_Theta crosses zero (a pitchfork), which is why the dynamics there
//! is slow along the nullcline.
//!
//! Tested by: `crates/dynamics/tests/claims/mod.rs` (`fig6_nullcline_and_pitchfork`).

use super::{max_residual, Claim, Verdict};
use crate::error::DynamicsError;
use crate::field::{SeriesField, VelocityField};
use crate::fixed_points::{
    brent, log_grid, orbiting_points, stationary_points, FixedPoint, FixedPointKind, SearchOptions,
};
use janus_core::MarkdownTable;
use std::f64::consts::PI;

/// Fig. 6's parameters: alpha, U0 (chi = 0).
pub const FIG6_ALPHA: f64 = 10.0;
/// Fig. 6's U0.
pub const FIG6_U0: f64 = -1.0;
/// Fig. 6's beta.
pub const FIG6_BETA: f64 = 0.644;

/// One point of the nullcline U_R = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NullclinePoint {
    /// Orientation.
    pub theta: f64,
    /// The root R of U_R(R, Theta) = 0 in [2, 20] (the first sign change on a log grid).
    pub r: f64,
    /// dTheta/dt there.
    pub theta_rate: f64,
    /// U_phi / U0 there.
    pub u_phi: f64,
}

/// The nullcline U_R = 0 of Fig. 6 at Theta = 0, 0.02 pi, ..., 0.24 pi (rows without a root in
/// [2, 20] are left out).
pub fn fig6_nullcline() -> Result<Vec<NullclinePoint>, DynamicsError> {
    let f6 = SeriesField::new(0.0, FIG6_BETA, FIG6_ALPHA, FIG6_U0)?;
    let grid = log_grid(2.0, 20.0, 200);
    let mut out = Vec::new();
    for k in 0..=12 {
        let th = PI * 0.02 * k as f64;
        let f = |r: f64| -> Result<f64, DynamicsError> { Ok(f6.velocity(r, th)?.u_r) };
        let mut root = None;
        for w in grid.windows(2) {
            if (f(w[0])? > 0.0) != (f(w[1])? > 0.0) {
                root = Some(brent(f, w[0], w[1], 1e-13)?);
                break;
            }
        }
        if let Some(r) = root {
            let v = f6.velocity(r, th)?;
            out.push(NullclinePoint {
                theta: th,
                r,
                theta_rate: v.theta_rate(r),
                u_phi: v.u_phi / FIG6_U0,
            });
        }
    }
    Ok(out)
}

/// One beta of the orbit-branch scan (alpha = 10, U0 = -1, R in [2, 30]).
#[derive(Debug, Clone, PartialEq)]
pub struct BranchRow {
    /// Mobility ratio.
    pub beta: f64,
    /// The Theta = 0 stationary point, if any.
    pub aligned: Option<FixedPoint>,
    /// The orbiting points.
    pub orbits: Vec<FixedPoint>,
}

impl BranchRow {
    /// lambda_Theta = dF_Theta/dTheta of the Theta = 0 stationary point (its Jacobian is diagonal).
    pub fn lambda_theta(&self) -> Option<f64> {
        self.aligned.map(|p| p.jacobian[1][1])
    }
}

/// The orbiting branch and the Theta = 0 stationary point for beta = 0.600, 0.605, ..., 0.660.
pub fn orbit_branch_scan() -> Result<Vec<BranchRow>, DynamicsError> {
    (0..=12)
        .map(|k| {
            let beta = 0.60 + 0.005 * k as f64;
            let f = SeriesField::new(0.0, beta, FIG6_ALPHA, FIG6_U0)?;
            let so = SearchOptions {
                r_min: 2.0,
                r_max: 30.0,
                ..SearchOptions::default()
            };
            let st = stationary_points(&f, &so)?;
            let orbits = orbiting_points(&f, &so)?;
            Ok(BranchRow {
                beta,
                aligned: st.iter().find(|p| p.theta == 0.0).copied(),
                orbits,
            })
        })
        .collect()
}

/// The report section "Fig. 6: is there a continuum of orbiting states?": the nullcline table and the
/// branch-scan table.
pub fn fig6_markdown(nullcline: &[NullclinePoint], scan: &[BranchRow]) -> String {
    let mut md = String::from("## Fig. 6: is there a continuum of orbiting states?\n\n");
    md.push_str(
        "Along the nullcline U_R = 0 (solved for R at each Theta), dTheta/dt and U_phi:\n\n",
    );
    let mut t = MarkdownTable::new(["Theta/pi", "R on U_R = 0", "dTheta/dt", "U_phi/U0"]);
    for p in nullcline {
        t.row([
            format!("{:.2}", p.theta / PI),
            format!("{:.5}", p.r),
            format!("{:.3e}", p.theta_rate),
            format!("{:.4}", p.u_phi),
        ]);
    }
    md.push_str(&t.to_string());
    md.push('\n');
    md.push_str("Orbit branch near Fig. 6 / Fig. 7b (alpha = 10, U0 = -1) as beta varies; lambda_Theta is the Theta-direction eigenvalue of the Theta = 0 stationary point:\n\n");
    let mut t = MarkdownTable::new([
        "beta",
        "stationary Theta=0: R, lambda_Theta",
        "orbiting: R, Theta/pi, U_phi/U0, type",
    ]);
    for row in scan {
        let s_txt = row.aligned.map_or("-".into(), |p| {
            format!("{:.4}, {:.4e}", p.r, p.jacobian[1][1])
        });
        let o_txt = row
            .orbits
            .iter()
            .map(|p| {
                format!(
                    "{:.4}, {:.4}, {:.4}, {}",
                    p.r,
                    p.theta / PI,
                    p.u_phi / FIG6_U0,
                    p.stability.as_str()
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        t.row([
            format!("{:.3}", row.beta),
            s_txt,
            if o_txt.is_empty() {
                "none".into()
            } else {
                o_txt
            },
        ]);
    }
    md.push_str(&t.to_string());
    md.push('\n');
    md
}

/// The first orbit of each scan row as (beta, R, Theta, U_phi / U0).
fn branch(scan: &[BranchRow]) -> Vec<(f64, f64, f64, f64)> {
    scan.iter()
        .filter_map(|row| {
            row.orbits
                .first()
                .map(|o| (row.beta, o.r, o.theta, o.u_phi / FIG6_U0))
        })
        .collect()
}

/// The orbit of the scan whose Theta is nearest Fig. 7b's 0.086 pi, as (beta, R, Theta, U_phi / U0).
pub fn nearest_to_fig7b(scan: &[BranchRow]) -> Option<(f64, f64, f64, f64)> {
    branch(scan).into_iter().min_by(|a, b| {
        (a.2 / PI - 0.086)
            .abs()
            .total_cmp(&(b.2 / PI - 0.086).abs())
    })
}

/// Fig. 7b: an orbiting state at R about 4.4, Theta about 0.086 pi, U_phi = -0.22 U0 for beta about
/// 0.6; `fig6` are the fixed points at beta = 0.644. Partial: the branch passes through the paper's
/// (R, Theta), at a slightly different beta.
pub fn fig7b_claim(fig6: &[FixedPoint], scan: &[BranchRow]) -> Claim {
    let o644 = fig6.iter().find(|p| p.kind == FixedPointKind::Orbiting);
    let best = nearest_to_fig7b(scan);
    Claim {
        claim: "Fig. 7b (beta about 0.6, alpha=10, U0=-1): orbiting state at R/a about 4.4, Theta about 0.086 pi, U_phi = -0.22 U0".into(),
        paper: "R=4.4, Theta=0.086pi, U_phi=-0.22U0".into(),
        ours: format!(
            "beta=0.644: {}; nearest on the beta scan: {}",
            o644.map_or("none".into(), |o| format!(
                "R={:.3}, Theta={:.3}pi, U_phi/U0={:.3}",
                o.r,
                o.theta / PI,
                o.u_phi / FIG6_U0
            )),
            best.map_or("none".into(), |b| format!(
                "beta={:.3}: R={:.3}, Theta={:.3}pi, U_phi/U0={:.3}",
                b.0,
                b.1,
                b.2 / PI,
                b.3
            ))
        ),
        uncertainty: max_residual(o644.map_or(&[][..], std::slice::from_ref)),
        verdict: Verdict::Partial,
        note: Some("partial: same branch, the paper's (R, Theta) occurs at a slightly different beta; sign of U_phi is convention-dependent"),
    }
}
