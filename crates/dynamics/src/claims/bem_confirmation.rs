//! The BEM confirmation of the paper's fixed points: each fixed point found with the series is
//! evaluated with the Laplace BEM (curved P2, rim-conforming sphere, reciprocal theorem, paper Eq. 3)
//! on two uniform meshes, and its rates must vanish within the BEM's own error estimate
//! ([`confirm_fixed_point`]): |fine| <= 2 |fine - coarse| + 1e-9 |U0| for dR/dt and dTheta/dt (and
//! U_phi at stationary points, where it vanishes by symmetry).
//!
//! The two meshes ([`MeshSolver`]: the uniform meshes of the fine level and the level below) are assembled and factored once
//! (they depend on chi only, 0 here); every case is a new right-hand side.
//!
//! Tested by: `crates/dynamics/tests/claims/mod.rs` (`bem_confirmation_of_fig5c`).

use super::cases::{case_field, PaperCase};
use crate::confirmation::{confirm_fixed_point, vanishing_rates, Confirmation, RATE_NAMES};
use crate::error::DynamicsError;
use crate::fixed_points::FixedPoint;
use janus_core::MarkdownTable;
use janus_particle::{MeshRouteOptions, MeshSolver, Route};
use std::f64::consts::PI;
use std::time::Instant;

/// Mesh levels of the report's confirmation (506 and 2034 DOF at chi = 0).
pub const REPORT_LEVELS: [u32; 2] = [2, 3];

/// One fixed point with its BEM evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfirmedPoint {
    /// The case it belongs to.
    pub case: PaperCase,
    /// The series' fixed point.
    pub point: FixedPoint,
    /// The BEM at that point.
    pub confirmation: Confirmation,
}

/// The confirmation of a set of fixed points.
#[derive(Debug, Clone, PartialEq)]
pub struct BemConfirmation {
    /// Mesh levels, coarse and fine.
    pub levels: [u32; 2],
    /// Degrees of freedom, coarse and fine.
    pub dofs: [usize; 2],
    /// Seconds to mesh, assemble and factor both meshes.
    pub setup_seconds: f64,
    /// Seconds in all.
    pub total_seconds: f64,
    /// Every point, in the order given.
    pub points: Vec<ConfirmedPoint>,
}

/// Confirm every fixed point of every case (chi = 0) on meshes of `levels` (coarse, fine): the coarse
/// level is the fine one minus 1 (else [`DynamicsError::OutOfRange`] naming `levels`).
pub fn confirm_cases(
    cases: &[(PaperCase, &[FixedPoint])],
    levels: [u32; 2],
) -> Result<BemConfirmation, DynamicsError> {
    if levels[0].checked_add(1) != Some(levels[1]) {
        return Err(DynamicsError::OutOfRange {
            name: "levels",
            value: f64::from(levels[0]),
            requirement: "the coarse mesh level must be the fine level minus 1",
        });
    }
    let start = Instant::now();
    let mesh = MeshSolver::new(Route::Eq3, 0.0, MeshRouteOptions::uniform(levels[1]))?;
    let [dof_fine, dof_coarse] = mesh.dofs()?;
    let setup_seconds = start.elapsed().as_secs_f64();
    let mut points = Vec::new();
    for &(case, pts) in cases {
        let params = case_field(&case)?.particle().params();
        for p in pts {
            points.push(ConfirmedPoint {
                case,
                point: *p,
                confirmation: confirm_fixed_point(&mesh, &params, case.alpha, p)?,
            });
        }
    }
    Ok(BemConfirmation {
        levels,
        dofs: [dof_coarse, dof_fine],
        setup_seconds,
        total_seconds: start.elapsed().as_secs_f64(),
        points,
    })
}

impl BemConfirmation {
    /// How many points are confirmed.
    pub fn confirmed(&self) -> usize {
        self.points
            .iter()
            .filter(|c| c.confirmation.vanishes)
            .count()
    }

    /// The report section "BEM confirmation of the fixed points".
    pub fn markdown(&self) -> String {
        let mut md = format!(
            "## BEM confirmation of the fixed points\n\n\
             Each fixed point above, found with the series, evaluated with the Laplace BEM (curved P2, \
             rim-conforming sphere, reciprocal theorem Eq. 3) on two uniform meshes (levels {} and {}: {} and \
             {} DOF; assembly and factorization {:.1} s, once for all cases). A rate *vanishes* when its \
             fine-mesh value is within twice its error estimate (the mesh change |fine - coarse|) plus \
             1e-9 |U0|. Stationary points check dR/dt, U_phi and dTheta/dt; orbiting points dR/dt and \
             dTheta/dt (U_phi is the orbit speed, listed for reference).\n\n",
            self.levels[0], self.levels[1], self.dofs[0], self.dofs[1], self.setup_seconds
        );
        let mut t = MarkdownTable::new([
            "case",
            "kind",
            "R",
            "Theta/pi",
            "dR/dt (BEM)",
            "err est",
            "U_phi (BEM)",
            "err est",
            "dTheta/dt (BEM)",
            "err est",
            "verdict",
        ]);
        for cp in &self.points {
            let (p, c) = (&cp.point, &cp.confirmation);
            let check = vanishing_rates(p.kind);
            let mut row = vec![
                cp.case.name.to_string(),
                p.kind.as_str().to_string(),
                format!("{:.4}", p.r),
                format!("{:.4}", p.theta / PI),
            ];
            for ((&checked, &value), &err) in check.iter().zip(&c.fine).zip(&c.err_est) {
                if checked {
                    row.push(format!("{value:.2e}"));
                    row.push(format!("{err:.1e}"));
                } else {
                    row.push(format!("({value:.4})"));
                    row.push("-".to_string());
                }
            }
            row.push(if c.vanishes {
                "vanishes".to_string()
            } else {
                format!("does not vanish: {}", c.failing.join(", "))
            });
            t.row(row);
        }
        md.push_str(&t.to_string());
        md.push_str(&format!(
            "\n{} of {} fixed points confirmed by the BEM ({:.1} s in all). Rates: {}.\n\n",
            self.confirmed(),
            self.points.len(),
            self.total_seconds,
            RATE_NAMES.join(", ")
        ));
        md
    }
}
