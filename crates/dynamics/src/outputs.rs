//! The outputs of the dynamics commands, built from their data (the CLI writes and prints them): a
//! trajectory's CSV ([`crate::Trajectory::to_csv`]), picture (800 x 800, PNG and SVG) and end summary;
//! a phase portrait's CSV ([`crate::Portrait::to_csv`]), picture (900 x 700, PNG and SVG) and
//! fixed-point table; the
//! fixed points as JSON records ([`FixedPointRecord`]).
//!
//! Tested by: `crates/dynamics/tests/commands/mod.rs` (`a_trajectory_run_writes_its_samples_and_summary`,
//! `fixed_point_records_carry_the_contract_keys`).

use crate::error::DynamicsError;
use crate::field::VelocityField;
use crate::figures::{portrait_figure, trajectory_figure};
use crate::fixed_points::FixedPoint;
use crate::integrate::{integrate, State, Trajectory, TrajectoryOptions};
use crate::portrait::{phase_portrait, Portrait, PortraitGrid};
use crate::tables::fixed_point_table;
use serde::Serialize;
use std::fmt::Write as _;

/// A computed trajectory and its files.
#[derive(Debug, Clone)]
pub struct TrajectoryFiles {
    /// The trajectory.
    pub trajectory: Trajectory,
    /// `trajectory.csv`.
    pub csv: String,
    /// `trajectory.png`.
    pub png: Vec<u8>,
    /// `trajectory.svg` (the same drawing).
    pub svg: String,
}

impl TrajectoryFiles {
    /// `end: ..` and, if any point was recorded, the last one with the step counts: `t` to 6
    /// decimals, R and Theta to 9. Lines end in `\n`.
    pub fn summary(&self) -> String {
        let tr = &self.trajectory;
        let mut s = format!("end: {}\n", tr.end);
        if let Some(p) = tr.last() {
            let _ = writeln!(
                s,
                "t = {:.6}, R = {:.9}, Theta = {:.9}, steps = {}, rejected = {}, evaluations = {}",
                p.t,
                p.state.r,
                p.theta(),
                tr.steps,
                tr.rejected,
                tr.evaluations
            );
        }
        s
    }
}

/// Integrate `field` from (`r0`, `phi0`, `theta0`) with `opts` and draw the trajectory titled
/// `title`.
pub fn trajectory_files(
    field: &dyn VelocityField,
    (r0, phi0, theta0): (f64, f64, f64),
    opts: &TrajectoryOptions,
    title: &str,
) -> Result<TrajectoryFiles, DynamicsError> {
    let trajectory = integrate(field, State::from_r_phi_theta(r0, phi0, theta0), opts)?;
    let csv = trajectory.to_csv();
    let pic = janus_plot::render(&trajectory_figure(&[&trajectory], title), 800, 800)?;
    Ok(TrajectoryFiles {
        trajectory,
        csv,
        png: pic.png,
        svg: pic.svg,
    })
}

/// A phase portrait and its files.
#[derive(Debug, Clone)]
pub struct PortraitFiles {
    /// The portrait.
    pub portrait: Portrait,
    /// `portrait.csv`.
    pub csv: String,
    /// `portrait.png`.
    pub png: Vec<u8>,
    /// `portrait.svg` (the same drawing).
    pub svg: String,
    /// The fixed points as a table ([`fixed_point_table`]).
    pub table: String,
}

/// The phase portrait of `field` on `grid` ([`phase_portrait`]), drawn titled `title`.
pub fn portrait_files(
    field: &dyn VelocityField,
    grid: &PortraitGrid,
    title: &str,
) -> Result<PortraitFiles, DynamicsError> {
    let portrait = phase_portrait(field, grid)?;
    let csv = portrait.to_csv();
    let pic = janus_plot::render(&portrait_figure(&portrait, grid, title), 900, 700)?;
    let table = fixed_point_table(&portrait.points);
    Ok(PortraitFiles {
        portrait,
        csv,
        png: pic.png,
        svg: pic.svg,
        table,
    })
}

/// A fixed point as `janus dynamics fixed-points --json` prints it (keys fixed by the CLI contract:
/// `kind`, `r`, `theta`, `u_phi`, `eigenvalues` as [re, im] pairs, `type`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FixedPointRecord {
    /// `stationary` or `orbiting`.
    pub kind: &'static str,
    /// Distance.
    pub r: f64,
    /// Orientation.
    pub theta: f64,
    /// The azimuthal speed.
    pub u_phi: f64,
    /// The Jacobian's eigenvalues, [re, im] each.
    pub eigenvalues: [[f64; 2]; 2],
    /// The stability type's name.
    #[serde(rename = "type")]
    pub ty: &'static str,
}

impl From<&FixedPoint> for FixedPointRecord {
    fn from(p: &FixedPoint) -> Self {
        Self {
            kind: p.kind.as_str(),
            r: p.r,
            theta: p.theta,
            u_phi: p.u_phi,
            eigenvalues: p.eigenvalues,
            ty: p.stability.as_str(),
        }
    }
}
