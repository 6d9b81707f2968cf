//! The 3D mesh routes alone over a random box, judged by the axisymmetric route: `janus study mesh-box`,
//! the acceptance table of the triangulated BEM in `docs/bem-laplace.md` ("The 3D routes on a random
//! box").
//!
//! Regenerate: `cargo run --release -p janus-cli -- study mesh-box --out DIR` (200 configurations, the
//! three mesh routes; `--quick`: 6 configurations, Eq. 3 at level 2).
//!
//! Configurations ([`configurations`]): `balances` Janus balances chi uniform in `[-0.9, 0.9]`, each with
//! `per_balance` configurations: beta uniform in `[-15, 10]`, alpha in `[-10, 10]`, R/a log-uniform in
//! `[1.05, 8]` (the first of each balance at R/a = 1.05 exactly, the near-contact target), Theta uniform
//! in `[0, pi]`, `U0 = 1`; drawn from a seeded ChaCha8 stream, so a seed names the box.
//!
//! Each route ([`MeshSolver`], `janus bem velocity --route eq3|resistance|full` with the cap flux of
//! [`MeshBoxOptions::cap_flux`], default the 3D mesh's own solve) against [`AxisymmetricJanus`] at its
//! default cut (1e-11 against the series: `docs/bem-laplace.md`). Row error
//! `max_i |v_i - a_i| / max(max_i |a_i|, 0.01 |U0|)` over `(U_R, U_phi, Omega_z)` ([`row_error`]); the
//! targets are 1e-6 for R/a >= 1.2 and 1e-5 below ([`target`]). The route's `err_est` is reported and
//! counted where it lies below the error.
//!
//! Tested by: this module's tests (the box, the row error, the summary counts) and
//! `crates/cli/tests/commands/study.rs` (the quick study through the CLI).

use super::rim_convergence::median;
use janus_core::csv_table::{records_to_string, Exp, Shortest};
use janus_core::study::StudyOutput;
use janus_core::{MarkdownTable, PlanarVelocity};
use janus_particle::{
    AxisymmetricJanus, CapFluxSource, Configuration, MeshRouteOptions, MeshSolver, ParticleError,
    Route, VelocitySolver,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

/// The size and the routes of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshBoxOptions {
    /// Janus balances drawn.
    pub balances: usize,
    /// Configurations per balance.
    pub per_balance: usize,
    /// Ring level of the fine mesh (the estimate uses one level coarser).
    pub level: u32,
    /// Rim grading.
    pub grading: f64,
    /// The mesh routes, in column order.
    pub routes: Vec<Route>,
    /// Where the mesh routes take the cap flux from.
    pub cap_flux: CapFluxSource,
    /// Seed of the box.
    pub seed: u64,
}

impl MeshBoxOptions {
    /// The documented size: 10 balances x 20 configurations, level 3, grading 2, the three routes.
    pub fn full() -> Self {
        Self {
            balances: 10,
            per_balance: 20,
            level: 3,
            grading: 2.0,
            routes: vec![Route::Eq3, Route::Resistance, Route::Full],
            cap_flux: CapFluxSource::Mesh,
            seed: 23,
        }
    }

    /// The smoke size: 2 balances x 3 configurations, Eq. 3 at level 2.
    pub fn quick() -> Self {
        Self {
            balances: 2,
            per_balance: 3,
            level: 2,
            routes: vec![Route::Eq3],
            ..Self::full()
        }
    }
}

/// One configuration of the box (`U0 = 1`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxConfig {
    /// Janus balance.
    pub chi: f64,
    /// Mobility ratio.
    pub beta: f64,
    /// Singularity strength.
    pub alpha: f64,
    /// Distance R/a.
    pub r: f64,
    /// Orientation Theta.
    pub theta: f64,
}

impl BoxConfig {
    fn configuration(&self) -> Result<Configuration, ParticleError> {
        Configuration::particle(self.chi, self.beta, 1.0)?.at(self.alpha, self.r, self.theta)
    }
}

/// The box of `opts`, grouped by balance (module doc).
pub fn configurations(opts: &MeshBoxOptions) -> Vec<Vec<BoxConfig>> {
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    (0..opts.balances)
        .map(|_| {
            let chi = rng.random_range(-0.9..=0.9);
            (0..opts.per_balance)
                .map(|k| {
                    let beta = rng.random_range(-15.0..=10.0);
                    let alpha = rng.random_range(-10.0..=10.0);
                    let log_r = rng.random_range(1.05f64.ln()..=8f64.ln());
                    let theta = rng.random_range(0.0..=PI);
                    BoxConfig {
                        chi,
                        beta,
                        alpha,
                        r: if k == 0 { 1.05 } else { log_r.exp() },
                        theta,
                    }
                })
                .collect()
        })
        .collect()
}

/// The target of a row at distance `r`: 1e-6 for R/a >= 1.2, 1e-5 below.
pub fn target(r: f64) -> f64 {
    if r >= 1.2 {
        1e-6
    } else {
        1e-5
    }
}

/// `max_i |v_i - a_i| / max(max_i |a_i|, 0.01)` (U0 = 1).
pub fn row_error(v: &PlanarVelocity, reference: &PlanarVelocity) -> f64 {
    v.max_abs_diff(reference) / reference.max_abs().max(0.01)
}

/// One route's result on one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RouteRow {
    /// The configuration.
    pub config: BoxConfig,
    /// The route.
    pub route: Route,
    /// Its velocity.
    pub value: PlanarVelocity,
    /// The axisymmetric reference.
    pub reference: PlanarVelocity,
    /// [`row_error`].
    pub error: f64,
    /// The route's own estimate, scaled like the error.
    pub err_est: f64,
    /// Unknowns of the fine discretization.
    pub dof: usize,
    /// Seconds of the call (the plain meshes' set-up excluded; a near-contact row's own meshes
    /// included).
    pub time_s: f64,
    /// Seconds of the route's plain meshes for this balance (same on every row of the balance).
    pub setup_s: f64,
}

/// Run the study (the plain meshes' set-up of every route and balance timed apart).
pub fn run(opts: &MeshBoxOptions) -> Result<Vec<RouteRow>, ParticleError> {
    let options = MeshRouteOptions {
        level: opts.level,
        grading: opts.grading,
        cap_flux: opts.cap_flux,
        refine_near_contact: true,
    }
    .validated()?;
    let mut rows = Vec::new();
    for group in configurations(opts) {
        let Some(chi) = group.first().map(|c| c.chi) else {
            continue;
        };
        let reference = AxisymmetricJanus::new(chi)?;
        let refs = group
            .iter()
            .map(|c| {
                let config = c.configuration()?;
                reference.velocity(config.params(), c.alpha, c.r, c.theta)
            })
            .collect::<Result<Vec<_>, _>>()?;
        for &route in &opts.routes {
            let solver = MeshSolver::new(route, chi, options)?;
            // The plain meshes of both levels (every R >= 1.5); a near-contact row builds its own
            // refined ones inside its call.
            let t0 = Instant::now();
            solver.dofs()?;
            let setup_s = t0.elapsed().as_secs_f64();
            for (c, a) in group.iter().zip(&refs) {
                let solved = solver.velocity(&c.configuration()?)?;
                let scale = a.value.max_abs().max(0.01);
                rows.push(RouteRow {
                    config: *c,
                    route,
                    value: solved.estimate.value,
                    reference: a.value,
                    error: row_error(&solved.estimate.value, &a.value),
                    err_est: solved.estimate.error / scale,
                    dof: solved.info.dof,
                    time_s: solved.info.time_s,
                    setup_s,
                });
            }
        }
    }
    Ok(rows)
}

/// One route's summary.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteSummary {
    /// The route.
    pub route: Route,
    /// Rows.
    pub rows: usize,
    /// Median row error.
    pub median: f64,
    /// Worst row error and its configuration.
    pub worst: Option<(f64, BoxConfig)>,
    /// Rows above their [`target`].
    pub above_target: usize,
    /// Rows whose `err_est` lies below the error.
    pub estimate_below: usize,
    /// Median set-up seconds per balance.
    pub setup_s: f64,
    /// Median seconds of a further configuration on the plain meshes (R/a >= 1.5).
    pub further_s: f64,
    /// Median seconds of a near-contact configuration (R/a < 1.5: its own refined meshes).
    pub near_s: f64,
}

/// The summary of every route of `rows`, in `routes` order.
pub fn summaries(rows: &[RouteRow], routes: &[Route]) -> Vec<RouteSummary> {
    routes
        .iter()
        .map(|&route| {
            let mine: Vec<&RouteRow> = rows.iter().filter(|r| r.route == route).collect();
            let errors: Vec<f64> = mine.iter().map(|r| r.error).collect();
            let mut setups: Vec<f64> = mine.iter().map(|r| r.setup_s).collect();
            setups.dedup();
            RouteSummary {
                route,
                rows: mine.len(),
                median: median(&errors).unwrap_or(f64::NAN),
                worst: mine
                    .iter()
                    .max_by(|a, b| a.error.total_cmp(&b.error))
                    .map(|r| (r.error, r.config)),
                above_target: mine
                    .iter()
                    .filter(|r| r.error.is_nan() || r.error > target(r.config.r))
                    .count(),
                estimate_below: mine
                    .iter()
                    .filter(|r| r.err_est.is_nan() || r.err_est < r.error)
                    .count(),
                setup_s: median(&setups).unwrap_or(f64::NAN),
                further_s: median_time(&mine, |r| r >= NEAR_CONTACT),
                near_s: median_time(&mine, |r| r < NEAR_CONTACT),
            }
        })
        .collect()
}

/// Below this distance a mesh route refines its own meshes toward the singularity.
const NEAR_CONTACT: f64 = 1.5;

fn median_time(rows: &[&RouteRow], keep: impl Fn(f64) -> bool) -> f64 {
    let t: Vec<f64> = rows
        .iter()
        .filter(|r| keep(r.config.r))
        .map(|r| r.time_s)
        .collect();
    median(&t).unwrap_or(f64::NAN)
}

/// One line of the CSV.
#[derive(Serialize, Default)]
struct CsvRow {
    chi: Shortest,
    beta: Shortest,
    alpha: Shortest,
    r: Shortest,
    theta: Shortest,
    route: &'static str,
    u_r: Exp,
    u_phi: Exp,
    omega_z: Exp,
    ref_u_r: Exp,
    ref_u_phi: Exp,
    ref_omega_z: Exp,
    error: Exp,
    err_est: Exp,
    dof: usize,
    time_s: Exp,
    setup_s: Exp,
}

/// The study's files: `mesh_box.csv` (every row) and `mesh_box.md` (the summary table).
pub fn output(opts: &MeshBoxOptions, rows: &[RouteRow]) -> StudyOutput {
    let csv = records_to_string(rows.iter().map(|r| CsvRow {
        chi: Shortest(r.config.chi),
        beta: Shortest(r.config.beta),
        alpha: Shortest(r.config.alpha),
        r: Shortest(r.config.r),
        theta: Shortest(r.config.theta),
        route: r.route.name(),
        u_r: Exp(r.value.u_r),
        u_phi: Exp(r.value.u_phi),
        omega_z: Exp(r.value.omega_z),
        ref_u_r: Exp(r.reference.u_r),
        ref_u_phi: Exp(r.reference.u_phi),
        ref_omega_z: Exp(r.reference.omega_z),
        error: Exp(r.error),
        err_est: Exp(r.err_est),
        dof: r.dof,
        time_s: Exp(r.time_s),
        setup_s: Exp(r.setup_s),
    }));
    let mut t = MarkdownTable::new([
        "route",
        "rows",
        "median",
        "worst",
        "above target",
        "err_est below error",
        "set-up per chi (s)",
        "further configuration (ms)",
        "near-contact configuration (s)",
    ]);
    let sums = summaries(rows, &opts.routes);
    for s in &sums {
        let worst = s.worst.map_or("-".to_string(), |(e, c)| {
            format!(
                "{e:.1e} (chi {:.3}, R {:.3}, Theta/pi {:.3})",
                c.chi,
                c.r,
                c.theta / PI
            )
        });
        t.row([
            s.route.name().to_string(),
            s.rows.to_string(),
            format!("{:.1e}", s.median),
            worst,
            s.above_target.to_string(),
            s.estimate_below.to_string(),
            format!("{:.2}", s.setup_s),
            format!("{:.1}", 1e3 * s.further_s),
            format!("{:.2}", s.near_s),
        ]);
    }
    let md = format!(
        "{} balances x {} configurations (seed {}), level {}, grading {}, cap flux {:?}; reference: \
         the axisymmetric route; row error over max(|U|, 0.01 U0); targets 1e-6 for R/a >= 1.2, 1e-5 \
         below.\n\n{t}",
        opts.balances, opts.per_balance, opts.seed, opts.level, opts.grading, opts.cap_flux
    );
    let summary = sums
        .iter()
        .map(|s| {
            format!(
                "mesh-box {}: {} rows, median {:.1e}, {} above target, err_est below error on {}",
                s.route.name(),
                s.rows,
                s.median,
                s.above_target,
                s.estimate_below
            )
        })
        .collect::<Vec<_>>()
        .join("\n");
    StudyOutput::new(summary)
        .with("mesh_box.csv", csv)
        .with("mesh_box.md", md)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_box_covers_its_ranges_and_starts_each_balance_at_contact() {
        let opts = MeshBoxOptions {
            balances: 40,
            per_balance: 25,
            ..MeshBoxOptions::full()
        };
        let groups = configurations(&opts);
        assert_eq!(groups.len(), 40);
        let all: Vec<BoxConfig> = groups.iter().flatten().copied().collect();
        assert_eq!(all.len(), 1000);
        for g in &groups {
            assert_eq!(g[0].r, 1.05);
            assert!(g.iter().all(|c| c.chi == g[0].chi));
        }
        let within = |f: fn(&BoxConfig) -> f64, lo: f64, hi: f64| {
            let v: Vec<f64> = all.iter().map(f).collect();
            assert!(v.iter().all(|x| (lo..=hi).contains(x)), "{lo} {hi}");
            let (min, max) = v
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
            // 1000 uniform draws come within 2 % of each end of the range.
            assert!(min < lo + 0.02 * (hi - lo) && max > hi - 0.02 * (hi - lo));
        };
        within(|c| c.beta, -15.0, 10.0);
        within(|c| c.alpha, -10.0, 10.0);
        within(|c| c.r.ln(), 1.05f64.ln(), 8f64.ln());
        within(|c| c.theta, 0.0, PI);
        let chis: Vec<f64> = groups.iter().map(|g| g[0].chi).collect();
        assert!(chis.iter().all(|c| (-0.9..=0.9).contains(c)));
        // The seed names the box.
        assert_eq!(configurations(&opts), groups);
        assert_ne!(configurations(&MeshBoxOptions { seed: 24, ..opts }), groups);
    }

    #[test]
    fn the_row_error_is_relative_to_the_row_scale_with_a_floor() {
        let a = PlanarVelocity {
            u_r: 2.0,
            u_phi: -1.0,
            omega_z: 0.5,
        };
        let v = PlanarVelocity {
            u_r: 2.0,
            u_phi: -1.002,
            omega_z: 0.5,
        };
        assert!((row_error(&v, &a) - 1e-3).abs() < 1e-15);
        let tiny = PlanarVelocity {
            u_r: 1e-4,
            u_phi: 0.0,
            omega_z: 0.0,
        };
        let off = PlanarVelocity { u_r: 2e-4, ..tiny };
        assert!((row_error(&off, &tiny) - 1e-2).abs() < 1e-15);
        assert_eq!(target(1.2), 1e-6);
        assert_eq!(target(1.05), 1e-5);
    }

    #[test]
    fn the_summary_counts_targets_and_optimistic_estimates() {
        let c = |r| BoxConfig {
            chi: 0.1,
            beta: 1.0,
            alpha: 1.0,
            r,
            theta: 0.0,
        };
        let v = PlanarVelocity {
            u_r: 1.0,
            u_phi: 0.0,
            omega_z: 0.0,
        };
        let row = |r, error, err_est| RouteRow {
            config: c(r),
            route: Route::Eq3,
            value: v,
            reference: v,
            error,
            err_est,
            dof: 10,
            time_s: 0.01,
            setup_s: 2.0,
        };
        let rows = [
            row(2.0, 5e-7, 1e-6),
            row(2.0, 2e-6, 1e-6),
            row(1.05, 5e-6, 1e-5),
            row(1.05, 2e-5, 1e-4),
        ];
        let s = &summaries(&rows, &[Route::Eq3])[0];
        assert_eq!(s.rows, 4);
        assert_eq!(s.above_target, 2);
        assert_eq!(s.estimate_below, 1);
        assert_eq!(s.worst.map(|w| w.0), Some(2e-5));
        assert_eq!(s.setup_s, 2.0);
        assert_eq!((s.further_s, s.near_s), (0.01, 0.01));
    }
}
