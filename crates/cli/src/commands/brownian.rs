//! `janus brownian trajectory|ensemble|mfpt|stationary`: the noisy particle next to the source
//! (`janus-brownian`, `docs/brownian.md`), driven by the analytic series or by its certified table.
//!
//! - `trajectory`: one path (walker 0 of `--seed`), `--out DIR` receives `trajectory.csv`
//!   (`t,r,theta,x,y,z,dx,dy,dz`, every `--every` steps);
//! - `ensemble`: `--walkers` walkers from `(--r0, --theta0)` until `--t-max` or absorption at `--r-out`;
//!   prints the mean first-passage time over the escaped walkers with its standard error, the escaped
//!   count and fraction (`--json`: keys `mfpt_mean`, `mfpt_stderr`, `escaped`, `walkers`,
//!   `escape_probability`, `escape_stderr`, `t_max`, `censored`, `drift`). The estimated cost (the
//!   walkers' steps at the drift's cost per velocity call, plus the table's build) is checked against
//!   `--max-seconds` first.
//! - `mfpt`: the mean first-passage time `tau(R0, Theta0)` to `--r-out` from the backward Kolmogorov
//!   equation `L tau = -1` of the reduced process `(R, Theta)` on `[--r-in, --r-out] x [0, pi]`
//!   (reflecting at `--r-in`, 1 = contact; absorbing at `--r-out`), with its error estimate
//!   (`janus_brownian::kolmogorov`; `--json`: `tau`, `tau_err` and the settings).
//! - `stationary`: the stationary density between reflecting spheres at `--r-in` and `--r-out`, from
//!   the Fokker-Planck equation `(1/m) div J = 0` (`janus_brownian::stationary`); `--out DIR` receives
//!   `density.csv` (`r,theta,density,density_err`) and `radial.csv` (`r,radial_density,radial_err`).
//!
//! `--drift auto|series|table` (default `auto`): the series (about 5 us per velocity call) or the
//! certified table (0.3 us per call measured, after a build of 2-12 s); `auto` takes the table when
//! the run's estimated velocity calls per thread make it the cheaper one (above about 3 10^6 calls per
//! thread), else the series. Both are frozen below R = 1.01, so every command sees one model down to
//! contact.

use crate::args::{help, OutputFolder, TimeLimit};
use anyhow::{bail, Result};
use clap::{Args, Subcommand, ValueEnum};
use janus_brownian::kolmogorov::{mean_first_passage, FokkerPlanckParams, Resolution};
use janus_brownian::stationary::stationary_density;
use janus_brownian::trajectory::MAX_POINTS;
use janus_brownian::velocity_table::TableOptions;
use janus_brownian::{
    trajectory, BrownianModel, Domain, EnsembleOptions, EnsembleRun, EnsembleStats, Integrator,
    JanusDrift, ParticleState, Planar, Scheme, Start, WalkerSet, ZeroDrift,
};
use janus_core::message::compact;
use std::f64::consts::PI;
use std::process::ExitCode;

/// Seconds per series velocity call assumed by the time limit (measured: about 3 us on 2 cores'
/// machines away from contact, up to 70 us at R / a in 1.01-1.1).
const SECONDS_PER_CALL: f64 = 5e-6;

/// Seconds per table velocity call assumed by the time limit, with the step's own cost (measured
/// 0.28 us per call and 0.2-0.3 us per step, one thread, `docs/brownian.md` "Speed").
const TABLE_SECONDS_PER_CALL: f64 = 1e-6;

/// Seconds to build the table, an upper estimate (measured 1.7-4.7 s on 2 cores under load, 11 s on
/// busier ones: 46 080 series calls).
const TABLE_BUILD_SECONDS: f64 = 12.0;

/// Flops per second assumed for the dense LU of the Fokker-Planck solves (faer, one core, pessimistic).
const LU_FLOPS_PER_SECOND: f64 = 2e9;

/// Brownian subcommands.
#[derive(Debug, Subcommand)]
pub enum BrownianCommand {
    /// One noisy path: DIR/trajectory.csv.
    Trajectory(TrajectoryArgs),
    /// N walkers: first-passage times to --r-out, the escaped fraction by --t-max.
    Ensemble(EnsembleArgs),
    /// The mean first-passage time to --r-out from the backward Kolmogorov equation.
    Mfpt(MfptArgs),
    /// The stationary density between reflecting spheres: DIR/density.csv, DIR/radial.csv.
    Stationary(StationaryArgs),
}

/// The deterministic part's scheme.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SchemeArg {
    /// Heun's predictor-corrector (two velocity calls per step).
    Heun,
    /// Euler-Maruyama (one call per step).
    Euler,
}

/// Which velocities drive the particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DriftArg {
    /// The table when its build is amortised by the run's velocity calls, else the series.
    Auto,
    /// The analytic series (about 5 us per call).
    Series,
    /// The certified Chebyshev table (0.3 us per call measured, built first in 2-12 s).
    Table,
}

impl DriftArg {
    /// The choice for `calls` velocity calls per thread: `auto` takes the cheaper estimate.
    fn resolve(self, calls: f64) -> Self {
        match self {
            Self::Auto if table_seconds(calls) < calls * SECONDS_PER_CALL => Self::Table,
            Self::Auto => Self::Series,
            other => other,
        }
    }

    /// Estimated seconds of `calls` velocity calls per thread with this (resolved) choice.
    fn seconds(self, calls: f64) -> f64 {
        match self.resolve(calls) {
            Self::Table => table_seconds(calls),
            _ => calls * SECONDS_PER_CALL,
        }
    }
}

fn table_seconds(calls: f64) -> f64 {
    TABLE_BUILD_SECONDS + calls * TABLE_SECONDS_PER_CALL
}

/// The particle, its source and its noise.
#[derive(Debug, Args)]
pub struct ParticleArgs {
    #[arg(long, allow_negative_numbers = true, help = help::CHI)]
    chi: f64,
    #[arg(long, allow_negative_numbers = true, help = help::BETA)]
    beta: f64,
    #[arg(long, allow_negative_numbers = true, help = help::ALPHA)]
    alpha: f64,
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true, help = help::U0)]
    u0: f64,
    /// Peclet number |U0| a / D_t (> 0).
    #[arg(long)]
    pe: f64,
    /// Rotational diffusion coefficient (default 3 D_t / (4 a^2)).
    #[arg(long)]
    dr: Option<f64>,
    /// The velocities: the series, the certified table, or the cheaper of the two for this run.
    #[arg(long, value_enum, default_value_t = DriftArg::Auto)]
    drift: DriftArg,
}

impl ParticleArgs {
    fn model(&self) -> Result<BrownianModel> {
        let mut model = BrownianModel::new(self.chi, self.beta, self.alpha, self.u0, self.pe)?;
        if let Some(dr) = self.dr {
            model = model.with_rotational_diffusion(dr)?;
        }
        Ok(model)
    }

    /// The drift for a run of `calls` velocity calls per thread.
    fn drift(&self, model: &BrownianModel, calls: f64) -> Result<JanusDrift> {
        Ok(match self.drift.resolve(calls) {
            DriftArg::Table => JanusDrift::table(model, TableOptions::default())?,
            _ => JanusDrift::series(model)?,
        })
    }
}

/// `--r0`, `--theta0`, `--r-out`: finite, `r_in <= r0 < r_out`, `theta0` in `[0, pi]`.
fn check_start(r0: f64, theta0: f64, r_in: f64, r_out: Option<f64>) -> Result<()> {
    if !(r_in.is_finite() && r_in >= 1.0) {
        bail!(
            "--r-in must be finite and >= 1 (contact), got {}",
            compact(r_in)
        );
    }
    if !(r0.is_finite() && r0 >= r_in) {
        bail!(
            "--r0 must be finite and >= {} (the reflecting wall), got {}",
            compact(r_in),
            compact(r0)
        );
    }
    if let Some(r_out) = r_out {
        if !(r_out.is_finite() && r_out > r0) {
            bail!(
                "--r-out must be finite and > --r0 = {}, got {}",
                compact(r0),
                compact(r_out)
            );
        }
    }
    if !(0.0..=PI).contains(&theta0) {
        bail!("--theta0 must lie in [0, pi], got {}", compact(theta0));
    }
    Ok(())
}

/// The particle, its noise and its start.
#[derive(Debug, Args)]
pub struct NoisyParticle {
    #[command(flatten)]
    particle: ParticleArgs,
    /// Initial distance R0 (>= 1).
    #[arg(long)]
    r0: f64,
    /// Initial orientation Theta0 in [0, pi] (radians).
    #[arg(long)]
    theta0: f64,
    /// Absorbing radius (> R0).
    #[arg(long)]
    r_out: Option<f64>,
    /// Time step (units of a / |U0|).
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Time limit (units of a / |U0|).
    #[arg(long, default_value_t = 100.0)]
    t_max: f64,
    /// Seed of the walkers' streams.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Scheme of the deterministic part.
    #[arg(long, value_enum, default_value_t = SchemeArg::Heun)]
    scheme: SchemeArg,
}

impl NoisyParticle {
    /// The model, checked with the start, the time step and the domain before any work (the
    /// table's build included).
    fn model(&self) -> Result<BrownianModel> {
        check_start(self.r0, self.theta0, 1.0, self.r_out)?;
        let model = self.particle.model()?;
        Integrator::new(
            ZeroDrift,
            model.diffusion(),
            self.dt,
            self.scheme(),
            Domain::source(self.r_out)?,
        )?;
        Ok(model)
    }

    fn scheme(&self) -> Scheme {
        match self.scheme {
            SchemeArg::Heun => Scheme::Heun,
            SchemeArg::Euler => Scheme::Euler,
        }
    }

    /// The integrator with the drift chosen for `calls` velocity calls per thread.
    fn integrator(&self, model: &BrownianModel, calls: f64) -> Result<Integrator<JanusDrift>> {
        let drift = self.particle.drift(model, calls)?;
        Ok(Integrator::new(
            drift,
            model.diffusion(),
            self.dt,
            self.scheme(),
            Domain::source(self.r_out)?,
        )?)
    }

    /// The steps to `--t-max` (at least 1).
    fn steps(&self) -> Result<u64> {
        let n = self.t_max / self.dt;
        if !(1.0..1e15).contains(&n) {
            bail!(
                "--t-max / --dt must be a step count in [1, 1e15), got {}",
                compact(n)
            );
        }
        Ok(n.round() as u64)
    }

    fn calls_per_step(&self) -> f64 {
        match self.scheme {
            SchemeArg::Heun => 2.0,
            SchemeArg::Euler => 1.0,
        }
    }
}

/// `trajectory` arguments.
#[derive(Debug, Args)]
pub struct TrajectoryArgs {
    #[command(flatten)]
    p: NoisyParticle,
    /// Write every n-th step.
    #[arg(long, default_value_t = 10)]
    every: u64,
    #[command(flatten)]
    time: TimeLimit,
    #[command(flatten)]
    out: OutputFolder,
}

/// `ensemble` arguments.
#[derive(Debug, Args)]
pub struct EnsembleArgs {
    #[command(flatten)]
    p: NoisyParticle,
    /// Number of walkers.
    #[arg(long, default_value_t = 1000)]
    walkers: u64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    time: TimeLimit,
}

/// `mfpt` arguments.
#[derive(Debug, Args)]
pub struct MfptArgs {
    #[command(flatten)]
    particle: ParticleArgs,
    /// Initial distance R0 (>= --r-in).
    #[arg(long)]
    r0: f64,
    /// Initial orientation Theta0 in [0, pi] (radians).
    #[arg(long)]
    theta0: f64,
    /// Absorbing radius (> R0).
    #[arg(long)]
    r_out: f64,
    #[command(flatten)]
    grid: FokkerPlanckGrid,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    time: TimeLimit,
}

/// The reflecting wall and the spectral resolution of a Fokker-Planck solve.
#[derive(Debug, Args)]
pub struct FokkerPlanckGrid {
    /// Reflecting inner radius (1 = contact; the drift is frozen below 1.01).
    #[arg(long, default_value_t = 1.0)]
    r_in: f64,
    /// Chebyshev nodes in R.
    #[arg(long, default_value_t = 48)]
    n_r: usize,
    /// Legendre degrees in Theta.
    #[arg(long, default_value_t = 32)]
    n_l: usize,
}

impl FokkerPlanckGrid {
    fn resolution(&self) -> Result<Resolution> {
        let res = Resolution {
            n_r: self.n_r,
            n_l: self.n_l,
        };
        res.check()?;
        Ok(res)
    }

    /// The drift calls of the solve and its coarser companion, and the flops of their LUs.
    fn work(&self, res: Resolution) -> (f64, f64) {
        let coarse = res.coarser();
        let calls = (res.n_r * (res.n_l + 8) + coarse.n_r * (coarse.n_l + 8)) as f64;
        let n = |r: Resolution| (r.n_r * r.n_l) as f64;
        (calls, (2.0 / 3.0) * (n(res).powi(3) + n(coarse).powi(3)))
    }
}

/// `stationary` arguments.
#[derive(Debug, Args)]
pub struct StationaryArgs {
    #[command(flatten)]
    particle: ParticleArgs,
    /// Reflecting outer radius (> --r-in).
    #[arg(long)]
    r_out: f64,
    #[command(flatten)]
    grid: FokkerPlanckGrid,
    /// Points in R of the written grid (both walls included).
    #[arg(long, default_value_t = 64)]
    points_r: usize,
    /// Points in Theta of the written grid (0 and pi included).
    #[arg(long, default_value_t = 37)]
    points_theta: usize,
    #[command(flatten)]
    time: TimeLimit,
    #[command(flatten)]
    out: OutputFolder,
}

/// Run a brownian subcommand.
pub fn run(cmd: BrownianCommand) -> Result<ExitCode> {
    match cmd {
        BrownianCommand::Trajectory(a) => run_trajectory(a),
        BrownianCommand::Ensemble(a) => run_ensemble(a),
        BrownianCommand::Mfpt(a) => run_mfpt(a),
        BrownianCommand::Stationary(a) => run_stationary(a),
    }
}

fn run_trajectory(a: TrajectoryArgs) -> Result<ExitCode> {
    let model = a.p.model()?;
    let steps = a.p.steps()?;
    let start = ParticleState::from_polar(a.p.r0, a.p.theta0)?;
    if a.every == 0 || a.every > steps || steps / a.every >= MAX_POINTS {
        bail!(
            "--every must lie in 1..={steps} and keep at most {MAX_POINTS} points, got {}",
            a.every
        );
    }
    let calls = steps as f64 * a.p.calls_per_step();
    let seconds = a.p.particle.drift.seconds(calls);
    a.time.check(
        "brownian trajectory (velocity calls)",
        calls,
        seconds / calls,
    )?;
    let [csv] = a.out.files(["trajectory.csv"])?;
    let integ = a.p.integrator(&model, calls)?;
    let path = trajectory(&integ, start, a.p.seed, steps, a.every)?;
    csv.write(path.csv().as_bytes())?;
    let last = path.points.last().map_or((0.0, a.p.r0), |p| (p.t, p.r));
    match path.exit_step {
        Some(_) => outln!(
            "reached R_out at t = {:.6e} ({} points, {} drift)",
            last.0,
            path.points.len(),
            integ.drift().name()
        ),
        None => outln!(
            "t = {:.6e}: R = {:.6} ({} points, {} drift)",
            last.0,
            last.1,
            path.points.len(),
            integ.drift().name()
        ),
    }
    Ok(ExitCode::SUCCESS)
}

fn run_ensemble(a: EnsembleArgs) -> Result<ExitCode> {
    let Some(_) = a.p.r_out else {
        bail!("give --r-out: the ensemble's first-passage times are to R_out");
    };
    let model = a.p.model()?;
    let steps = a.p.steps()?;
    let start = Start::Point {
        r0: a.p.r0,
        theta0: a.p.theta0,
    };
    let options = EnsembleOptions::new(a.walkers, a.p.seed, steps, steps, start)?;
    let threads = rayon::current_num_threads().max(1) as f64;
    let calls = options.total_steps() as f64 * a.p.calls_per_step() / threads;
    let seconds = a.p.particle.drift.seconds(calls);
    a.time.check(
        "brownian ensemble (velocity calls per thread)",
        calls,
        seconds / calls,
    )?;
    let integ = a.p.integrator(&model, calls)?;
    let run = EnsembleRun::run(&integ, &options, &WalkerSet::All)?;
    let s = EnsembleStats::new(&run)?;
    let (mean, stderr) = s.mfpt.map_or((f64::NAN, f64::NAN), |m| (m.mean, m.stderr));
    let censored = s.escaped < s.walkers;
    let drift = integ.drift().name();
    if a.json {
        outln!(
            "{}",
            serde_json::json!({
                "mfpt_mean": s.mfpt.map(|m| m.mean), "mfpt_stderr": s.mfpt.map(|m| m.stderr),
                "escaped": s.escaped, "walkers": s.walkers,
                "escape_probability": s.escape_probability.mean,
                "escape_stderr": s.escape_probability.stderr, "t_max": s.t_max, "censored": censored,
                "drift": drift,
            })
        );
    } else {
        outln!(
            "MFPT = {mean:.6e} +- {stderr:.2e} over {} of {} walkers escaped by t = {}{} ({drift} drift)",
            s.escaped,
            s.walkers,
            compact(s.t_max),
            if censored {
                " (censored: a lower bound)"
            } else {
                ""
            }
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The model, the Fokker-Planck parameters, the resolution and the drift calls of an `mfpt` or
/// `stationary` run, checked against the time limit before any work.
fn fokker_planck_setup(
    particle: &ParticleArgs,
    grid: &FokkerPlanckGrid,
    r_out: f64,
    time: &TimeLimit,
    what: &str,
) -> Result<(BrownianModel, FokkerPlanckParams, Resolution, f64)> {
    let model = particle.model()?;
    let d = model.diffusion();
    let params = FokkerPlanckParams::new(d.d_t(), d.d_r(), grid.r_in, r_out)?;
    let res = grid.resolution()?;
    let (calls, flops) = grid.work(res);
    let seconds = particle.drift.seconds(calls) + flops / LU_FLOPS_PER_SECOND;
    time.check(what, calls, seconds / calls)?;
    Ok((model, params, res, calls))
}

fn run_mfpt(a: MfptArgs) -> Result<ExitCode> {
    check_start(a.r0, a.theta0, a.grid.r_in, Some(a.r_out))?;
    let (model, params, res, calls) = fokker_planck_setup(
        &a.particle,
        &a.grid,
        a.r_out,
        &a.time,
        "brownian mfpt (velocity calls and LU)",
    )?;
    let drift = a.particle.drift(&model, calls)?;
    let value = mean_first_passage(&params, res, &Planar(&drift))?.at(a.r0, a.theta0)?;
    if a.json {
        outln!(
            "{}",
            serde_json::json!({
                "tau": value.tau, "tau_err": value.tau_err,
                "r0": a.r0, "theta0": a.theta0, "r_in": params.r_in, "r_out": params.r_out,
                "d_t": params.d_t, "d_r": params.d_r, "n_r": res.n_r, "n_l": res.n_l,
                "drift": drift.name(),
            })
        );
    } else {
        outln!(
            "tau(R0 = {}, Theta0 = {}) = {:.9e} +- {:.2e} (to R_out = {}, reflecting at {}, {} x {}, {} drift)",
            compact(a.r0),
            compact(a.theta0),
            value.tau,
            value.tau_err,
            compact(params.r_out),
            compact(params.r_in),
            res.n_r,
            res.n_l,
            drift.name()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// One row of `density.csv`.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
struct DensityRow {
    r: f64,
    theta: f64,
    density: f64,
    density_err: f64,
}

/// One row of `radial.csv`.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
struct RadialRow {
    r: f64,
    radial_density: f64,
    radial_err: f64,
}

/// `n >= 2` equally spaced points from `lo` to `hi`, both included (`hi` exactly).
fn points(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if i + 1 == n {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

fn run_stationary(a: StationaryArgs) -> Result<ExitCode> {
    if !(a.grid.r_in.is_finite() && a.grid.r_in >= 1.0) {
        bail!(
            "--r-in must be finite and >= 1 (contact), got {}",
            compact(a.grid.r_in)
        );
    }
    if !(a.r_out.is_finite() && a.r_out > a.grid.r_in) {
        bail!(
            "--r-out must be finite and > --r-in = {}, got {}",
            compact(a.grid.r_in),
            compact(a.r_out)
        );
    }
    for (name, n) in [
        ("--points-r", a.points_r),
        ("--points-theta", a.points_theta),
    ] {
        if !(2..=100_000).contains(&n) || a.points_r.saturating_mul(a.points_theta) > 10_000_000 {
            bail!("{name} must lie in 2..=100000 (at most 10^7 points in all), got {n}");
        }
    }
    let (model, params, res, calls) = fokker_planck_setup(
        &a.particle,
        &a.grid,
        a.r_out,
        &a.time,
        "brownian stationary (velocity calls and LU)",
    )?;
    let [density_csv, radial_csv] = a.out.files(["density.csv", "radial.csv"])?;
    let drift = a.particle.drift(&model, calls)?;
    let rho = stationary_density(&params, res, &Planar(&drift))?;
    let rs = points(params.r_in, params.r_out, a.points_r);
    let thetas = points(0.0, PI, a.points_theta);
    let mut rows = Vec::with_capacity(rs.len() * thetas.len());
    let mut radial = Vec::with_capacity(rs.len());
    let mut max_err = 0.0_f64;
    for &r in &rs {
        for &theta in &thetas {
            let v = rho.density(r, theta)?;
            max_err = max_err.max(v.density_err);
            rows.push(DensityRow {
                r,
                theta,
                density: v.density,
                density_err: v.density_err,
            });
        }
        let m = rho.radial_density(r)?;
        radial.push(RadialRow {
            r,
            radial_density: m.density,
            radial_err: m.density_err,
        });
    }
    density_csv.write(janus_core::csv_table::records_to_string(rows).as_bytes())?;
    radial_csv.write(janus_core::csv_table::records_to_string(radial).as_bytes())?;
    outln!(
        "stationary density between reflecting walls at {} and {} ({} x {}, {} drift): {} x {} points, \
         largest density_err {:.2e}",
        compact(params.r_in),
        compact(params.r_out),
        res.n_r,
        res.n_l,
        drift.name(),
        rs.len(),
        thetas.len(),
        max_err
    );
    Ok(ExitCode::SUCCESS)
}
