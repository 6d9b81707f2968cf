//! `janus brownian trajectory|ensemble`: the noisy particle next to the source (`janus-brownian`,
//! `docs/brownian.md`), driven by the analytic series.
//!
//! - `trajectory`: one path (walker 0 of `--seed`), `--out DIR` receives `trajectory.csv`
//!   (`t,r,theta,x,y,z,dx,dy,dz`, every `--every` steps);
//! - `ensemble`: `--walkers` walkers from `(--r0, --theta0)` until `--t-max` or absorption at `--r-out`;
//!   prints the mean first-passage time over the escaped walkers with its standard error, the escaped
//!   count and fraction (`--json`: keys `mfpt_mean`, `mfpt_stderr`, `escaped`, `walkers`,
//!   `escape_probability`, `escape_stderr`, `t_max`, `censored`). The estimated cost (the walkers'
//!   steps at the series' measured cost per velocity call) is checked against `--max-seconds` first.

use crate::args::{help, OutputFolder, TimeLimit};
use anyhow::{bail, Result};
use clap::{Args, Subcommand, ValueEnum};
use janus_brownian::trajectory::MAX_POINTS;
use janus_brownian::{
    trajectory, BrownianModel, Domain, EnsembleOptions, EnsembleRun, EnsembleStats, Integrator,
    ParticleState, Scheme, SolverDrift, Start, WalkerSet,
};
use janus_core::message::compact;
use std::process::ExitCode;

/// Seconds per series velocity call assumed by the time limit (measured: about 3 us on 2 cores'
/// machines away from contact, up to 70 us at R / a in 1.01-1.1).
const SECONDS_PER_CALL: f64 = 5e-6;

/// Brownian subcommands.
#[derive(Debug, Subcommand)]
pub enum BrownianCommand {
    /// One noisy path: DIR/trajectory.csv.
    Trajectory(TrajectoryArgs),
    /// N walkers: first-passage times to --r-out, the escaped fraction by --t-max.
    Ensemble(EnsembleArgs),
}

/// The deterministic part's scheme.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SchemeArg {
    /// Heun's predictor-corrector (two velocity calls per step).
    Heun,
    /// Euler-Maruyama (one call per step).
    Euler,
}

/// The particle, its noise and its start.
#[derive(Debug, Args)]
pub struct NoisyParticle {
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
    fn integrator(
        &self,
    ) -> Result<Integrator<SolverDrift<std::sync::Arc<janus_particle::SeriesSolver>>>> {
        if !(0.0..=std::f64::consts::PI).contains(&self.theta0) {
            bail!("--theta0 must lie in [0, pi], got {}", compact(self.theta0));
        }
        let mut model = BrownianModel::new(self.chi, self.beta, self.alpha, self.u0, self.pe)?;
        if let Some(dr) = self.dr {
            model = model.with_rotational_diffusion(dr)?;
        }
        let scheme = match self.scheme {
            SchemeArg::Heun => Scheme::Heun,
            SchemeArg::Euler => Scheme::Euler,
        };
        let domain = Domain::source(self.r_out)?;
        let integ = Integrator::new(
            SolverDrift::series(&model)?,
            model.diffusion(),
            self.dt,
            scheme,
            domain,
        )?;
        Ok(integ)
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

/// Run a brownian subcommand.
pub fn run(cmd: BrownianCommand) -> Result<ExitCode> {
    match cmd {
        BrownianCommand::Trajectory(a) => run_trajectory(a),
        BrownianCommand::Ensemble(a) => run_ensemble(a),
    }
}

fn run_trajectory(a: TrajectoryArgs) -> Result<ExitCode> {
    let integ = a.p.integrator()?;
    let steps = a.p.steps()?;
    a.time.check(
        "brownian trajectory",
        steps as f64 * a.p.calls_per_step(),
        SECONDS_PER_CALL,
    )?;
    if a.p.r0 < 1.0 || a.p.r_out.is_some_and(|r| a.p.r0 >= r) {
        bail!("--r0 must lie in [1, --r-out), got {}", compact(a.p.r0));
    }
    let start = ParticleState::from_polar(a.p.r0, a.p.theta0)?;
    if a.every == 0 || a.every > steps || steps / a.every >= MAX_POINTS {
        bail!(
            "--every must lie in 1..={steps} and keep at most {MAX_POINTS} points, got {}",
            a.every
        );
    }
    let [csv] = a.out.files(["trajectory.csv"])?;
    let path = trajectory(&integ, start, a.p.seed, steps, a.every)?;
    csv.write(path.csv().as_bytes())?;
    let last = path.points.last().map_or((0.0, a.p.r0), |p| (p.t, p.r));
    match path.exit_step {
        Some(_) => outln!(
            "reached R_out at t = {:.6e} ({} points)",
            last.0,
            path.points.len()
        ),
        None => outln!(
            "t = {:.6e}: R = {:.6} ({} points)",
            last.0,
            last.1,
            path.points.len()
        ),
    }
    Ok(ExitCode::SUCCESS)
}

fn run_ensemble(a: EnsembleArgs) -> Result<ExitCode> {
    let Some(_) = a.p.r_out else {
        bail!("give --r-out: the ensemble's first-passage times are to R_out");
    };
    let integ = a.p.integrator()?;
    let steps = a.p.steps()?;
    let start = Start::Point {
        r0: a.p.r0,
        theta0: a.p.theta0,
    };
    let options = EnsembleOptions::new(a.walkers, a.p.seed, steps, steps, start)?;
    let threads = rayon::current_num_threads().max(1) as f64;
    a.time.check(
        "brownian ensemble",
        options.total_steps() as f64 * a.p.calls_per_step() / threads,
        SECONDS_PER_CALL,
    )?;
    let run = EnsembleRun::run(&integ, &options, &WalkerSet::All)?;
    let s = EnsembleStats::new(&run)?;
    let (mean, stderr) = s.mfpt.map_or((f64::NAN, f64::NAN), |m| (m.mean, m.stderr));
    let censored = s.escaped < s.walkers;
    if a.json {
        outln!(
            "{}",
            serde_json::json!({
                "mfpt_mean": s.mfpt.map(|m| m.mean), "mfpt_stderr": s.mfpt.map(|m| m.stderr),
                "escaped": s.escaped, "walkers": s.walkers,
                "escape_probability": s.escape_probability.mean,
                "escape_stderr": s.escape_probability.stderr, "t_max": s.t_max, "censored": censored,
            })
        );
    } else {
        outln!(
            "MFPT = {mean:.6e} +- {stderr:.2e} over {} of {} walkers escaped by t = {}{}",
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
