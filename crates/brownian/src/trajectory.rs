//! One noisy path: the state every `every` steps until the time limit or absorption at `R_out`.
//!
//! The path is walker 0 of the ensemble with the same seed ([`crate::ensemble::walker_rng`]), so a
//! trajectory started at an ensemble's [`crate::Start::Point`] is that ensemble's first walker.
//!
//! Tested by: `crates/brownian/tests/langevin/trajectory.rs` (`a_trajectory_is_walker_zero`,
//! `the_trajectory_checks_its_arguments`).

use crate::drift::Drift;
use crate::ensemble::walker_rng;
use crate::error::BrownianError;
use crate::integrator::{Integrator, ParticleState, StepOutcome, Vec3};

/// The most points a trajectory keeps.
pub const MAX_POINTS: u64 = 10_000_000;

/// The state at one recorded time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryPoint {
    /// Time.
    pub t: f64,
    /// Centre distance R.
    pub r: f64,
    /// Orientation Theta in [0, pi].
    pub theta: f64,
    /// The centre (source at the origin).
    pub x: Vec3,
    /// The axis d-hat.
    pub d: Vec3,
}

/// A recorded path.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The start and the state every `every` steps (the last point is the state at absorption).
    pub points: Vec<TrajectoryPoint>,
    /// The step at which the path reached `R_out`, if it did.
    pub exit_step: Option<u64>,
}

/// One CSV row of a trajectory: `t,r,theta,x,y,z,dx,dy,dz`.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
struct TrajectoryRow {
    t: f64,
    r: f64,
    theta: f64,
    x: f64,
    y: f64,
    z: f64,
    dx: f64,
    dy: f64,
    dz: f64,
}

impl Trajectory {
    /// The points as a CSV table with the header `t,r,theta,x,y,z,dx,dy,dz`.
    pub fn csv(&self) -> String {
        janus_core::csv_table::records_to_string(self.points.iter().map(|p| TrajectoryRow {
            t: p.t,
            r: p.r,
            theta: p.theta,
            x: p.x[0],
            y: p.x[1],
            z: p.x[2],
            dx: p.d[0],
            dy: p.d[1],
            dz: p.d[2],
        }))
    }
}

/// Integrate `steps` steps (>= 1) from `start`, keeping every `every`-th state (`1 <= every <=
/// steps`, at most [`MAX_POINTS`] points), drawing from stream 0 of `seed`.
pub fn trajectory<D: Drift>(
    integrator: &Integrator<D>,
    start: ParticleState,
    seed: u64,
    steps: u64,
    every: u64,
) -> Result<Trajectory, BrownianError> {
    if steps == 0 || every == 0 || every > steps {
        return Err(BrownianError::InvalidCount {
            name: if steps == 0 { "steps" } else { "every" },
            value: if steps == 0 { 0 } else { every },
            reason: "must satisfy 1 <= every <= steps",
        });
    }
    let points = (steps / every).saturating_add(1);
    if points > MAX_POINTS {
        return Err(BrownianError::InvalidCount {
            name: "steps / every",
            value: points,
            reason: "must be at most 10^7 points",
        });
    }
    let mut rng = walker_rng(seed, 0);
    let mut state = start;
    let point = |n: u64, s: &ParticleState| TrajectoryPoint {
        t: n as f64 * integrator.dt(),
        r: s.r(),
        theta: s.theta(),
        x: s.x,
        d: s.d,
    };
    let mut out = Trajectory {
        points: Vec::with_capacity(points as usize),
        exit_step: None,
    };
    out.points.push(point(0, &state));
    for n in 1..=steps {
        let outcome = integrator.step(&mut state, &mut rng)?;
        if outcome == StepOutcome::Absorbed {
            out.points.push(point(n, &state));
            out.exit_step = Some(n);
            break;
        }
        if n % every == 0 {
            out.points.push(point(n, &state));
        }
    }
    Ok(out)
}
