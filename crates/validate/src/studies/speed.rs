//! Speed against error: what each method costs for a given accuracy of (U_R, U_phi, Omega_z).
//!
//! Scenes: chi = 0.3, beta = -2, alpha = 10, Theta = 0.3 pi at R/a = 2 (moderate) and R/a = 1.2 (close).
//! The exact value is the series at tolerance 1e-14 (verified against the independent quadrature by
//! `janus validate`). Error = max over the three components of |value - exact|, divided by the largest
//! component of the exact velocity.
//!
//! Methods, each a ladder of cost against error:
//! - **series, tolerance mode**: the certified evaluation at tolerances 1e-2 ... 1e-14 (B(chi) by its
//!   integral representation once per particle, excluded from the per-evaluation time and reported
//!   separately);
//! - **series, fixed N terms** (the paper's way: B by its B9 series and M, N, omega truncated at the
//!   same N; the paper used N = 400), N from 5 to 6400;
//! - **BEM, first configuration**: Laplace BEM on curved P2 rim-conforming meshes at levels 1 ... L
//!   (near contact refined toward the singularity as in [`crate::bem_check`]), mesh + assembly + LU +
//!   solve + reciprocal-theorem velocities;
//! - **BEM, further configurations**: on an already factored mesh, one solve and the velocities (the
//!   cost of each step of a trajectory or sweep).
//! - **axisymmetric, first and further configurations**: the adjoint route on the meridian solver
//!   ([`AxisymmetricJanus`]) at a ladder of panel cuts (Gauss order, rim layers, longest panel) ending
//!   at its default; the first configuration's time is the set-up of both cuts the route's estimate
//!   needs plus one velocity, a further one a velocity on the set-up solver.
//!
//! Times are the median of repeated runs for anything under 0.1 s.
//!
//! Tested by: `crates/validate/src/studies/speed.rs` (`cheapest_point_meeting_a_target`).

use crate::bem_check::near_spec;
use crate::cases::Case;
use janus_bem::axisymmetric::PanelOptions;
use janus_core::csv_table::{records_to_string, Exp, Shortest};
use janus_core::MarkdownTable;
use janus_particle::{AxisymmetricJanus, JanusBem, MeshSpec, ParticleError, Singularity};
use janus_series::{JanusParticle, SeriesError, SeriesOptions, Truncation};
use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

/// One point of a ladder.
#[derive(Debug, Clone, PartialEq)]
pub struct CostPoint {
    /// What was varied: "tol=1e-6", "N=400", "level 3 (2266 DOF)".
    pub setting: String,
    /// Wall time per evaluation (s).
    pub time_s: f64,
    /// Relative error (max component over the largest exact component).
    pub error: f64,
}

/// One method at one scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Ladder {
    /// Scene distance R/a.
    pub r: f64,
    /// Method name.
    pub method: &'static str,
    /// Its points, cheapest first.
    pub points: Vec<CostPoint>,
}

/// Why the study failed.
#[derive(Debug, thiserror::Error)]
pub enum SpeedError {
    /// The series rejected a scene.
    #[error(transparent)]
    Series(#[from] SeriesError),
    /// The BEM failed.
    #[error("BEM: {0}")]
    Bem(#[from] ParticleError),
}

/// The scene distances.
pub const DISTANCES: [f64; 2] = [2.0, 1.2];
const CHI: f64 = 0.3;
const BETA: f64 = -2.0;
const ALPHA: f64 = 10.0;
const THETA: f64 = 0.3 * PI;

/// The axisymmetric route's ladder of panel cuts: (Gauss order, rim layers, longest panel), coarsest
/// first, the last the route's default.
const AXISYMMETRIC_CUTS: [(usize, usize, f64); 6] = [
    (4, 3, 0.5),
    (6, 4, 0.5),
    (8, 6, 0.35),
    (10, 8, 0.3),
    (12, 9, 0.25),
    (16, 11, 0.25),
];

/// Median wall time of `f`, repeated until about 0.2 s have passed (at least 3 runs).
fn timed<T, F: FnMut() -> T>(mut f: F) -> (T, f64) {
    let t = Instant::now();
    let mut out = f();
    let first = t.elapsed().as_secs_f64();
    if first > 0.1 {
        return (out, first);
    }
    let reps = ((0.2 / first.max(1e-9)) as usize).clamp(3, 100_000);
    let mut times = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t = Instant::now();
        out = f();
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    (out, times[reps / 2])
}

fn rel_err(v: [f64; 3], exact: [f64; 3]) -> f64 {
    let scale = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (0..3).map(|k| (v[k] - exact[k]).abs()).fold(0.0, f64::max) / scale
}

/// Run the study with BEM levels `1..=max_level`.
pub fn run(max_level: u32) -> Result<(Vec<Ladder>, f64), SpeedError> {
    let particle = JanusParticle::new(CHI, BETA, 1.0)?;
    let (_, b_time) = timed(|| JanusParticle::new(CHI, BETA, 1.0));
    let mut out = Vec::new();
    for r in DISTANCES {
        let opts = |t| SeriesOptions {
            truncation: t,
            ..Default::default()
        };
        let ex = particle.velocity(ALPHA, r, THETA, &opts(Truncation::Tolerance(1e-14)))?;
        let exact = ex.velocity.components();
        let mut tol_pts = Vec::new();
        for k in (2..=14).step_by(2) {
            let tol = 10f64.powi(-k);
            let (v, t) =
                timed(|| particle.velocity(ALPHA, r, THETA, &opts(Truncation::Tolerance(tol))));
            let v = v?;
            tol_pts.push(CostPoint {
                setting: format!("tol=1e-{k} ({} terms)", v.terms),
                time_s: t,
                error: rel_err(v.velocity.components(), exact),
            });
        }
        out.push(Ladder {
            r,
            method: "series (tolerance)",
            points: tol_pts,
        });
        let mut n_pts = Vec::new();
        let mut n = 5;
        while n <= 6400 {
            let (v, t) = timed(|| particle.velocity(ALPHA, r, THETA, &opts(Truncation::Terms(n))));
            let v = v?;
            n_pts.push(CostPoint {
                setting: format!("N={n}"),
                time_s: t,
                error: rel_err(v.velocity.components(), exact),
            });
            n *= 2;
        }
        out.push(Ladder {
            r,
            method: "series (N terms, B9)",
            points: n_pts,
        });
        let case = Case {
            name: "speed".into(),
            chi: CHI,
            beta: BETA,
            alpha: ALPHA,
            u0: 1.0,
            r,
            theta: THETA,
        };
        let sing = Singularity {
            alpha: ALPHA,
            r,
            theta: THETA,
        };
        let (mut first, mut further) = (Vec::new(), Vec::new());
        for level in 1..=max_level {
            let spec = if r < crate::bem_check::NEAR_CONTACT {
                near_spec(&case, level)
            } else {
                MeshSpec::new(level)
            };
            let t = Instant::now();
            let bem = JanusBem::new(CHI, &spec)?;
            let solve = || -> Result<[f64; 3], SpeedError> {
                let v = bem
                    .solve(sing)
                    .and_then(|s| s.velocity(case.configuration()?.params()))?;
                Ok([v.u_r, v.u_phi, v.omega_z])
            };
            let v = solve()?;
            let total = t.elapsed().as_secs_f64();
            let (_, per) = timed(solve);
            let error = rel_err(v, exact);
            let setting = format!("level {level} ({} DOF)", bem.dofs());
            first.push(CostPoint {
                setting: setting.clone(),
                time_s: total,
                error,
            });
            further.push(CostPoint {
                setting,
                time_s: per,
                error,
            });
        }
        out.push(Ladder {
            r,
            method: "BEM (first configuration)",
            points: first,
        });
        out.push(Ladder {
            r,
            method: "BEM (further configuration)",
            points: further,
        });
        let params = *case.configuration()?.params();
        let (mut first, mut further) = (Vec::new(), Vec::new());
        for (order, layers, max_length) in AXISYMMETRIC_CUTS {
            let opts = PanelOptions {
                order,
                layers,
                max_length,
                ..PanelOptions::default()
            };
            let t = Instant::now();
            let solver = AxisymmetricJanus::with_options(CHI, &opts)?;
            let solve = || -> Result<[f64; 3], SpeedError> {
                let v = solver.velocity(&params, ALPHA, r, THETA)?.value;
                Ok([v.u_r, v.u_phi, v.omega_z])
            };
            let v = solve()?;
            let total = t.elapsed().as_secs_f64();
            let (_, per) = timed(solve);
            let error = rel_err(v, exact);
            let setting = format!(
                "order {order}, {layers} layers ({} unknowns per mode)",
                solver.unknowns()
            );
            first.push(CostPoint {
                setting: setting.clone(),
                time_s: total,
                error,
            });
            further.push(CostPoint {
                setting,
                time_s: per,
                error,
            });
        }
        out.push(Ladder {
            r,
            method: "axisymmetric (first configuration)",
            points: first,
        });
        out.push(Ladder {
            r,
            method: "axisymmetric (further configuration)",
            points: further,
        });
    }
    Ok((out, b_time))
}

/// CSV: r, method, setting, time_s, relative_error.
pub fn csv(ladders: &[Ladder]) -> String {
    records_to_string(ladders.iter().flat_map(|l| {
        l.points.iter().map(|p| SpeedCsvRow {
            r: Shortest(l.r),
            method: l.method,
            setting: &p.setting,
            time_s: Exp(p.time_s),
            relative_error: Exp(p.error),
        })
    }))
}

/// One line of [`csv`]: the time and the error as Rust's `{:e}` (round-trip).
#[derive(Serialize, Default)]
struct SpeedCsvRow<'a> {
    r: Shortest,
    method: &'static str,
    setting: &'a str,
    time_s: Exp,
    relative_error: Exp,
}

/// The cheapest point of a ladder reaching `tol`.
pub fn cheapest(l: &Ladder, tol: f64) -> Option<&CostPoint> {
    l.points
        .iter()
        .filter(|p| p.error <= tol)
        .min_by(|a, b| a.time_s.total_cmp(&b.time_s))
}

/// Markdown: every ladder, then the cheapest method per target error.
pub fn markdown(ladders: &[Ladder], b_time: f64) -> String {
    let mut s = format!(
        "B(chi) by its integral representation (once per particle, shared by every evaluation): {:.2} ms.\n\n",
        1e3 * b_time
    );
    for r in DISTANCES {
        s.push_str(&format!("#### R/a = {r}\n\n"));
        let mut t =
            MarkdownTable::new(["method", "setting", "time per evaluation", "relative error"]);
        for l in ladders.iter().filter(|l| l.r == r) {
            for p in &l.points {
                t.row([
                    l.method.to_string(),
                    p.setting.clone(),
                    fmt_time(p.time_s),
                    format!("{:.1e}", p.error),
                ]);
            }
        }
        s.push_str(&t.to_string());
        s.push('\n');
        let mut t = MarkdownTable::new([
            "target error",
            "cheapest series",
            "cheapest BEM (first)",
            "cheapest BEM (further)",
            "cheapest axisymmetric (first)",
            "cheapest axisymmetric (further)",
        ]);
        for tol in [1e-3, 1e-5, 1e-8, 1e-12] {
            let best = |pred: &dyn Fn(&str) -> bool| {
                ladders
                    .iter()
                    .filter(|l| l.r == r && pred(l.method))
                    .filter_map(|l| cheapest(l, tol).map(|p| (l.method, p)))
                    .min_by(|a, b| a.1.time_s.total_cmp(&b.1.time_s))
                    .map_or("not reached".to_string(), |(m, p)| {
                        format!("{} ({m}, {})", fmt_time(p.time_s), p.setting)
                    })
            };
            t.row([
                format!("{tol:.0e}"),
                best(&|m| m.starts_with("series")),
                best(&|m| m == "BEM (first configuration)"),
                best(&|m| m == "BEM (further configuration)"),
                best(&|m| m == "axisymmetric (first configuration)"),
                best(&|m| m == "axisymmetric (further configuration)"),
            ]);
        }
        s.push_str(&t.to_string());
        s.push('\n');
    }
    s
}

fn fmt_time(t: f64) -> String {
    if t < 1e-3 {
        format!("{:.2} us", 1e6 * t)
    } else if t < 1.0 {
        format!("{:.2} ms", 1e3 * t)
    } else {
        format!("{t:.2} s")
    }
}

/// One log-log panel per distance: error against time, one line per method (the Pareto fronts).
pub fn figures(ladders: &[Ladder]) -> Vec<janus_plot::Figure> {
    DISTANCES
        .iter()
        .map(|&r| {
            let series: Vec<(String, Vec<(f64, f64)>)> = ladders
                .iter()
                .filter(|l| l.r == r)
                .map(|l| {
                    (
                        l.method.to_string(),
                        l.points
                            .iter()
                            .map(|p| (p.time_s.max(1e-9), p.error.max(1e-17)))
                            .collect(),
                    )
                })
                .collect();
            janus_plot::line_plot(
                &format!("(U_R, U_phi, Omega_z) at R/a = {r}: error against cost"),
                janus_plot::Axis::log("wall time per evaluation (s)"),
                janus_plot::Axis::log("relative error").with_range(1e-16, 1.0),
                &series,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cheapest_point_meeting_a_target() {
        let p = |t: f64, e: f64| CostPoint {
            setting: String::new(),
            time_s: t,
            error: e,
        };
        let l = Ladder {
            r: 2.0,
            method: "m",
            points: vec![p(1.0, 1e-2), p(2.0, 1e-4), p(3.0, 1e-6), p(0.5, 1e-5)],
        };
        assert_eq!(cheapest(&l, 1e-4).map(|c| c.time_s), Some(0.5));
        assert_eq!(cheapest(&l, 1e-6).map(|c| c.time_s), Some(3.0));
        assert!(cheapest(&l, 1e-9).is_none());
        assert_eq!(rel_err([1.0, 2.0, -4.0], [1.0, 2.5, -4.0]), 0.125);
    }
}
