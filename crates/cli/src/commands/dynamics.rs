//! `janus dynamics ...`: trajectories (paper Eq. 1), fixed points, (R, Theta) phase portraits (tops of
//! Figs. 4-6), the (alpha, beta) state diagram (Fig. 3) and the paper-claims report (docs/dynamics.md).
//!
//! Every output file goes through `write_atomic` (refuses to overwrite without `--force`).

use crate::output::write_atomic;
use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand, ValueEnum};
use janus_dynamics::diagram::{flags, OrientationClass};
use janus_dynamics::fixed_points::{self, orbiting_points, stationary_points};
use janus_dynamics::*;
use janus_plot::{Arrow, Axis, ColorMap, Figure, Layer, Marker, Rgb};
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Dynamics subcommands.
#[derive(Debug, Subcommand)]
pub enum DynamicsCommand {
    /// Integrate one trajectory (paper Eq. 1); writes DIR/trajectory.csv and DIR/trajectory.png.
    Trajectory(TrajectoryArgs),
    /// Find stationary and orbiting fixed points with their Jacobian eigenvalues and type.
    FixedPoints(FixedPointArgs),
    /// (R, Theta) phase portrait: DIR/portrait.csv and DIR/portrait.png.
    Portrait(PortraitArgs),
    /// Fixed-point state diagram over (alpha, beta): DIR/diagram.csv and DIR/diagram.png.
    Diagram(DiagramArgs),
    /// Check the paper's claims (Figs. 4-7, SI) and write DIR/report.md with its figures.
    Report(ReportArgs),
}

/// Velocity source.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum VelocityArg {
    /// Analytic series (paper Eq. 7).
    Series,
    /// Laplace BEM + reciprocal theorem on a factorized level-3 mesh (one solve per velocity).
    Bem,
}

/// Time integrator.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Adaptive Dormand-Prince 5(4).
    Rk45,
    /// Explicit Euler with fixed --dt (paper Eq. D1).
    Euler,
}

/// Particle and singularity parameters.
#[derive(Debug, Args)]
pub struct ParticleArgs {
    /// Janus balance chi in (-1, 1).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    chi: f64,
    /// Mobility ratio beta = b_a / b_e.
    #[arg(long, allow_negative_numbers = true)]
    beta: f64,
    /// Singularity strength alpha (the paper's alpha-tilde; > 0 source, < 0 sink).
    #[arg(long, allow_negative_numbers = true)]
    alpha: f64,
    /// Characteristic velocity U0 (sign allowed).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    u0: f64,
    /// Velocity source.
    #[arg(long, value_enum, default_value_t = VelocityArg::Series)]
    velocity: VelocityArg,
}

impl ParticleArgs {
    fn field(&self) -> Result<Box<dyn VelocityField>> {
        let src = match self.velocity {
            VelocityArg::Series => VelocitySource::Series,
            VelocityArg::Bem => VelocitySource::Bem,
        };
        Ok(src.build(self.chi, self.beta, self.alpha, self.u0)?)
    }
    fn title(&self) -> String {
        format!(
            "chi={} beta={} alpha={} U0={}",
            self.chi, self.beta, self.alpha, self.u0
        )
    }
}

/// `trajectory` arguments.
#[derive(Debug, Args)]
pub struct TrajectoryArgs {
    #[command(flatten)]
    p: ParticleArgs,
    /// Initial distance R0 (> 1 + contact margin).
    #[arg(long)]
    r0: f64,
    /// Initial orientation Theta0 (radians).
    #[arg(long, allow_negative_numbers = true)]
    theta0: f64,
    /// Initial polar angle phi0 (radians).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    phi0: f64,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = MethodArg::Rk45)]
    method: MethodArg,
    /// Time step (Euler).
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Relative tolerance (rk45).
    #[arg(long, default_value_t = 1e-10)]
    rtol: f64,
    /// Absolute tolerance (rk45).
    #[arg(long, default_value_t = 1e-12)]
    atol: f64,
    /// Final time (units of a / U0).
    #[arg(long, default_value_t = 200.0)]
    t_max: f64,
    /// Contact when R <= 1 + margin.
    #[arg(long, default_value_t = 1e-3)]
    contact_margin: f64,
    /// Escape when R >= this.
    #[arg(long, default_value_t = 100.0)]
    r_escape: f64,
    /// Stop at a fixed point when |dR/dt|, |dTheta/dt| < tol (0: never).
    #[arg(long, default_value_t = 1e-9)]
    fixed_point_tol: f64,
    /// Write every n-th step to the CSV.
    #[arg(long, default_value_t = 1)]
    every: usize,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Overwrite existing files.
    #[arg(long)]
    force: bool,
}

/// `fixed-points` arguments.
#[derive(Debug, Args)]
pub struct FixedPointArgs {
    #[command(flatten)]
    p: ParticleArgs,
    /// Smallest R searched.
    #[arg(long, default_value_t = 1.001)]
    r_min: f64,
    /// Largest R searched.
    #[arg(long, default_value_t = 200.0)]
    r_max: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// `portrait` arguments.
#[derive(Debug, Args)]
pub struct PortraitArgs {
    #[command(flatten)]
    p: ParticleArgs,
    /// Smallest R shown.
    #[arg(long, default_value_t = 1.05)]
    r_min: f64,
    /// Largest R shown.
    #[arg(long, default_value_t = 12.0)]
    r_max: f64,
    /// Grid points along R.
    #[arg(long, default_value_t = 36)]
    n_r: usize,
    /// Grid points along Theta (over (-pi, pi)).
    #[arg(long, default_value_t = 48)]
    n_theta: usize,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Overwrite existing files.
    #[arg(long)]
    force: bool,
}

/// `diagram` arguments.
#[derive(Debug, Args)]
pub struct DiagramArgs {
    /// Janus balance chi.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    chi: f64,
    /// Characteristic velocity U0.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    u0: f64,
    /// alpha range.
    #[arg(long, num_args = 2, default_values_t = [-20.0, 20.0], allow_negative_numbers = true)]
    alpha: Vec<f64>,
    /// beta range.
    #[arg(long, num_args = 2, default_values_t = [-20.0, 20.0], allow_negative_numbers = true)]
    beta: Vec<f64>,
    /// Grid points per axis.
    #[arg(long, default_value_t = 21)]
    n: usize,
    /// Smallest R searched.
    #[arg(long, default_value_t = 1.01)]
    r_min: f64,
    /// Largest R searched.
    #[arg(long, default_value_t = 100.0)]
    r_max: f64,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Overwrite existing files.
    #[arg(long)]
    force: bool,
}

/// `report` arguments.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Output directory (report.md and PNGs).
    #[arg(long)]
    out: PathBuf,
    /// State-diagram grid points per axis.
    #[arg(long, default_value_t = 25)]
    diagram_n: usize,
    /// Skip the BEM confirmation of the fixed points.
    #[arg(long)]
    no_bem: bool,
    /// Overwrite existing files.
    #[arg(long)]
    force: bool,
}

/// Run a dynamics subcommand.
pub fn run(cmd: DynamicsCommand) -> Result<ExitCode> {
    match cmd {
        DynamicsCommand::Trajectory(a) => trajectory(a),
        DynamicsCommand::FixedPoints(a) => fixed_points_cmd(a),
        DynamicsCommand::Portrait(a) => portrait(a),
        DynamicsCommand::Diagram(a) => diagram(a),
        DynamicsCommand::Report(a) => report(a),
    }
}

fn out_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))
}

fn trajectory(a: TrajectoryArgs) -> Result<ExitCode> {
    let field = a.p.field()?;
    for (name, v) in [("r0", a.r0), ("theta0", a.theta0), ("phi0", a.phi0)] {
        if !v.is_finite() {
            bail!("--{name} must be finite, got {v}");
        }
    }
    let method = match a.method {
        MethodArg::Euler => Method::Euler { dt: a.dt },
        MethodArg::Rk45 => Method::Rk45 {
            rtol: a.rtol,
            atol: a.atol,
            h_max: f64::INFINITY,
        },
    };
    if a.dt.is_nan() || a.dt <= 0.0 {
        bail!("--dt must be > 0, got {}", a.dt);
    }
    let opts = TrajectoryOptions {
        method,
        t_max: a.t_max,
        contact_margin: a.contact_margin,
        r_escape: a.r_escape,
        fixed_point_tol: a.fixed_point_tol,
        record_every: a.every,
        ..TrajectoryOptions::default()
    };
    let tr = integrate(
        field.as_ref(),
        State::from_r_phi_theta(a.r0, a.phi0, a.theta0),
        &opts,
    )?;
    out_dir(&a.out)?;
    write_atomic(
        &a.out.join("trajectory.csv"),
        tr.to_csv().as_bytes(),
        a.force,
    )?;
    let png = janus_plot::render_png(&trajectory_figure(&[&tr], &a.p.title()), 800, 800)?;
    write_atomic(&a.out.join("trajectory.png"), &png, a.force)?;
    let last = tr.last().copied();
    outln!("end: {}", tr.end);
    if let Some(s) = last {
        outln!(
            "t = {:.6}, R = {:.9}, Theta = {:.9}, steps = {}, rejected = {}, evaluations = {}",
            s.t,
            s.state.r,
            s.theta(),
            tr.steps,
            tr.rejected,
            tr.evaluations
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// JSON form of a fixed point (keys fixed by the CLI contract).
#[derive(Debug, Serialize)]
struct FixedPointJson {
    kind: &'static str,
    r: f64,
    theta: f64,
    u_phi: f64,
    eigenvalues: [[f64; 2]; 2],
    #[serde(rename = "type")]
    ty: &'static str,
}

fn fixed_points_cmd(a: FixedPointArgs) -> Result<ExitCode> {
    let field = a.p.field()?;
    let opts = SearchOptions {
        r_min: a.r_min,
        r_max: a.r_max,
        ..SearchOptions::default()
    };
    let pts = find_fixed_points(field.as_ref(), &opts)?;
    if a.json {
        let js: Vec<FixedPointJson> = pts
            .iter()
            .map(|p| FixedPointJson {
                kind: p.kind.as_str(),
                r: p.r,
                theta: p.theta,
                u_phi: p.u_phi,
                eigenvalues: p.eigenvalues,
                ty: p.stability.as_str(),
            })
            .collect();
        outln!("{}", serde_json::to_string_pretty(&js)?);
    } else {
        outln!("{}", fixed_point_table(&pts));
    }
    Ok(ExitCode::SUCCESS)
}

fn fmt_eig(e: [f64; 2]) -> String {
    if e[1] == 0.0 {
        format!("{:.4e}", e[0])
    } else {
        format!("{:.4e}{:+.4e}i", e[0], e[1])
    }
}

fn fixed_point_table(pts: &[FixedPoint]) -> String {
    let mut s = String::from(
        "| kind | R/a | Theta/pi | U_phi/U0 | eigenvalues | type | residual |\n|---|---|---|---|---|---|---|\n",
    );
    for p in pts {
        let _ = writeln!(
            s,
            "| {} | {:.6} | {:.5} | {:.4} | {}, {} | {} | {:.1e} |",
            p.kind.as_str(),
            p.r,
            p.theta / PI,
            p.u_phi,
            fmt_eig(p.eigenvalues[0]),
            fmt_eig(p.eigenvalues[1]),
            p.stability.as_str(),
            p.residual[0].abs().max(p.residual[1].abs())
        );
    }
    if pts.is_empty() {
        s.push_str("| (none) | | | | | | |\n");
    }
    s
}

// ---------------------------------------------------------------- figures

fn trajectory_figure(trs: &[&Trajectory], title: &str) -> Figure {
    let mut fig = Figure::new(title, Axis::linear("x / a"), Axis::linear("y / a"));
    fig.equal_aspect = true;
    let circle: Vec<(f64, f64)> = (0..=64)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / 64.0;
            (t.cos(), t.sin())
        })
        .collect();
    fig.push(Layer::Line {
        points: circle,
        color: Rgb::GREY,
        width: 1,
        label: Some("R = a".into()),
    });
    let mut extent: f64 = 2.0;
    for tr in trs {
        for s in &tr.samples {
            extent = extent.max(s.x().abs()).max(s.y().abs());
        }
    }
    let len = 0.05 * extent;
    for (i, tr) in trs.iter().enumerate() {
        let c = janus_plot::palette(i);
        fig.push(Layer::Line {
            points: tr.samples.iter().map(|s| (s.x(), s.y())).collect(),
            color: c,
            width: 2,
            label: None,
        });
        // Orientation arrows at ~12 points equally spaced in arc length.
        let mut arc = vec![0.0];
        for w in tr.samples.windows(2) {
            let d = (w[1].x() - w[0].x()).hypot(w[1].y() - w[0].y());
            arc.push(arc.last().copied().unwrap_or(0.0) + d);
        }
        let total = arc.last().copied().unwrap_or(0.0);
        let mut arrows = Vec::new();
        let mut next = 0.0;
        for (s, &l) in tr.samples.iter().zip(&arc) {
            if l >= next {
                arrows.push(Arrow {
                    x: s.x(),
                    y: s.y(),
                    dx: len * s.state.gamma.cos(),
                    dy: len * s.state.gamma.sin(),
                });
                next += total.max(1e-9) / 12.0;
            }
        }
        fig.push(Layer::Arrows {
            arrows,
            color: Rgb::BLACK,
            width: 1,
            head: 7,
        });
        if let Some(first) = tr.samples.first() {
            fig.push(Layer::Markers {
                points: vec![(first.x(), first.y())],
                marker: Marker::Circle,
                color: c,
                size: 4,
                filled: true,
                label: None,
            });
        }
    }
    fig.push(Layer::Markers {
        points: vec![(0.0, 0.0)],
        marker: Marker::Star,
        color: Rgb::RED,
        size: 6,
        filled: true,
        label: Some("singularity".into()),
    });
    fig
}

fn marker_of(t: StabilityType) -> (Marker, Rgb, &'static str) {
    match t {
        StabilityType::StableNode | StabilityType::StableFocus => {
            (Marker::Circle, Rgb(0, 150, 0), "stable")
        }
        StabilityType::UnstableNode | StabilityType::UnstableFocus => {
            (Marker::Square, Rgb(200, 0, 0), "unstable")
        }
        StabilityType::Saddle => (Marker::Triangle, Rgb(20, 20, 220), "saddle"),
        StabilityType::Centre | StabilityType::Degenerate => {
            (Marker::Diamond, Rgb(200, 0, 200), "degenerate/centre")
        }
    }
}

/// Phase-space curves of trajectories in (Theta/pi wrapped to [-1, 1], R), broken at wraps.
fn phase_curve(tr: &Trajectory) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<f64> = None;
    for s in &tr.samples {
        let th = (s.theta() + PI).rem_euclid(2.0 * PI) - PI;
        if let Some(p) = prev {
            if (th - p).abs() > PI {
                out.push((f64::NAN, f64::NAN));
            }
        }
        prev = Some(th);
        out.push((th / PI, s.state.r));
    }
    out
}

struct PortraitData {
    samples: Vec<FieldSample>,
    points: Vec<FixedPoint>,
    trajectories: Vec<Trajectory>,
}

fn portrait_data(field: &dyn VelocityField, grid: &PortraitGrid) -> Result<PortraitData> {
    let samples = direction_field(field, grid)?;
    let search = SearchOptions {
        r_min: grid.r_range.0.max(1.001),
        r_max: (grid.r_range.1 * 4.0).max(50.0),
        ..SearchOptions::default()
    };
    let points = find_fixed_points(field, &search)?;
    let mut trajectories = Vec::new();
    let opts = TrajectoryOptions {
        t_max: 60.0,
        r_escape: grid.r_range.1 * 1.3,
        contact_margin: (grid.r_range.0 - 1.0).max(1e-3),
        record_every: 1,
        ..TrajectoryOptions::default()
    };
    let (r0, r1) = grid.r_range;
    for &(fr, th) in &[
        (0.25, 0.1),
        (0.5, 0.5),
        (0.75, 0.9),
        (0.35, -0.3),
        (0.6, -0.75),
        (0.9, 0.25),
    ] {
        let r = r0 + fr * (r1 - r0);
        let tr = integrate(field, State::from_r_phi_theta(r, 0.0, th * PI), &opts)?;
        trajectories.push(tr);
    }
    Ok(PortraitData {
        samples,
        points,
        trajectories,
    })
}

fn portrait_figure(d: &PortraitData, grid: &PortraitGrid, title: &str) -> Figure {
    let (nr, nt) = (grid.n_r, grid.n_theta);
    let (r0, r1) = grid.r_range;
    let (t0, t1) = grid.theta_range;
    let x_edges: Vec<f64> = (0..=nt)
        .map(|k| (t0 + (t1 - t0) * k as f64 / nt as f64) / PI)
        .collect();
    let y_edges: Vec<f64> = (0..=nr)
        .map(|i| r0 + (r1 - r0) * i as f64 / nr as f64)
        .collect();
    // Speed in the plotted units: dR/dt and (dTheta/dt)/pi scaled by the axes' extents.
    let (sx, sy) = ((t1 - t0) / PI, r1 - r0);
    let values: Vec<f64> = d
        .samples
        .iter()
        .map(|s| (s.dr_dt.hypot(s.dtheta_dt)).max(1e-12).log10())
        .collect();
    let mut fig = Figure::new(title, Axis::linear("Theta / pi"), Axis::linear("R / a"));
    fig.x.range = Some((t0 / PI, t1 / PI));
    fig.y.range = Some((r0, r1));
    fig.push(Layer::HeatMap {
        x_edges,
        y_edges,
        values,
        colormap: ColorMap::Greys,
        range: None,
        label: "log10 |(dR/dt, dTheta/dt)|".into(),
    });
    let cell = 0.4 * (sx / nt as f64).min(sy / nr as f64);
    let arrows: Vec<Arrow> = d
        .samples
        .iter()
        .map(|s| {
            let (ux, uy) = (s.dtheta_dt / PI / sx, s.dr_dt / sy);
            let n = ux.hypot(uy).max(1e-300);
            Arrow {
                x: s.theta / PI,
                y: s.r,
                dx: cell * sx * ux / n,
                dy: cell * sy * uy / n,
            }
        })
        .collect();
    let arrows = rescale_arrows(arrows, sx / nt as f64, sy / nr as f64);
    fig.push(Layer::Arrows {
        arrows,
        color: Rgb(60, 60, 60),
        width: 1,
        head: 4,
    });
    for (i, tr) in d.trajectories.iter().enumerate() {
        fig.push(Layer::Line {
            points: phase_curve(tr),
            color: janus_plot::palette(i + 1),
            width: 2,
            label: None,
        });
    }
    let mut seen: Vec<&str> = Vec::new();
    for p in d.points.iter().filter(|p| p.r >= r0 && p.r <= r1) {
        let (m, c, name) = marker_of(p.stability);
        let label = if seen.contains(&name) {
            None
        } else {
            seen.push(name);
            Some(name.to_string())
        };
        let th = p.theta / PI;
        let mut pts = vec![(th, p.r)];
        if th > 0.0 {
            pts.push((-th, p.r));
        }
        if (th - 1.0).abs() < 1e-12 {
            pts.push((-1.0, p.r));
        }
        fig.push(Layer::Markers {
            points: pts,
            marker: m,
            color: c,
            size: 6,
            filled: true,
            label,
        });
    }
    fig
}

/// Make every arrow 0.8 of a cell long in axis-normalised units.
fn rescale_arrows(arrows: Vec<Arrow>, cx: f64, cy: f64) -> Vec<Arrow> {
    arrows
        .into_iter()
        .map(|a| {
            let (ux, uy) = (a.dx / cx, a.dy / cy);
            let n = ux.hypot(uy);
            if n.is_nan() || n <= 0.0 {
                return Arrow {
                    dx: 0.0,
                    dy: 0.0,
                    ..a
                };
            }
            let (ux, uy) = (0.8 * ux / n, 0.8 * uy / n);
            Arrow {
                x: a.x - 0.5 * ux * cx,
                y: a.y - 0.5 * uy * cy,
                dx: ux * cx,
                dy: uy * cy,
            }
        })
        .collect()
}

fn portrait_csv(d: &PortraitData) -> String {
    let mut s = String::from("R,Theta,dR_dt,dTheta_dt,U_phi\n");
    for p in &d.samples {
        let _ = writeln!(
            s,
            "{:.10e},{:.10e},{:.10e},{:.10e},{:.10e}",
            p.r, p.theta, p.dr_dt, p.dtheta_dt, p.u_phi
        );
    }
    s
}

fn portrait(a: PortraitArgs) -> Result<ExitCode> {
    let field = a.p.field()?;
    let grid = PortraitGrid {
        r_range: (a.r_min, a.r_max),
        n_r: a.n_r,
        n_theta: a.n_theta,
        ..PortraitGrid::default()
    };
    let d = portrait_data(field.as_ref(), &grid)?;
    out_dir(&a.out)?;
    write_atomic(
        &a.out.join("portrait.csv"),
        portrait_csv(&d).as_bytes(),
        a.force,
    )?;
    let png = janus_plot::render_png(&portrait_figure(&d, &grid, &a.p.title()), 900, 700)?;
    write_atomic(&a.out.join("portrait.png"), &png, a.force)?;
    outln!("{}", fixed_point_table(&d.points));
    Ok(ExitCode::SUCCESS)
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1).max(1) as f64)
        .collect()
}

fn flag_name(f: u8) -> String {
    let mut v = Vec::new();
    for (b, n) in [
        (flags::STABLE, "stable"),
        (flags::UNSTABLE, "unstable"),
        (flags::SADDLE, "saddle"),
        (flags::OTHER, "degenerate"),
    ] {
        if f & b != 0 {
            v.push(n);
        }
    }
    if v.is_empty() {
        "none".into()
    } else {
        v.join("+")
    }
}

fn diagram_data(
    chi: f64,
    u0: f64,
    alpha: (f64, f64),
    beta: (f64, f64),
    n: usize,
    r: (f64, f64),
) -> Result<Vec<DiagramCell>> {
    if n < 2 {
        bail!("--n must be at least 2, got {n}");
    }
    let opts = DiagramOptions {
        chi,
        u0,
        alphas: linspace(alpha.0, alpha.1, n),
        betas: linspace(beta.0, beta.1, n),
        search: SearchOptions {
            r_min: r.0,
            r_max: r.1,
            n_radial: 200,
            orbit_n_r: 60,
            orbit_n_theta: 36,
            orbiting: true,
        },
    };
    Ok(state_diagram(&opts)?)
}

fn diagram_csv(cells: &[DiagramCell]) -> String {
    let mut s = String::from("alpha,beta,theta_0,theta_pi,theta_between,n_points,points\n");
    for c in cells {
        let pts: Vec<String> = c
            .points
            .iter()
            .map(|p| {
                format!(
                    "{}:R={:.5}:Theta={:.5}:{}",
                    p.kind.as_str(),
                    p.r,
                    p.theta,
                    p.stability.as_str()
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            c.alpha,
            c.beta,
            flag_name(c.classes[0]),
            flag_name(c.classes[1]),
            flag_name(c.classes[2]),
            c.points.len(),
            pts.join(";")
        );
    }
    s
}

fn diagram_figure(cells: &[DiagramCell], n: usize, title: &str) -> Vec<Figure> {
    let names = ["(a) Theta = 0", "(b) Theta = pi", "(c) 0 < Theta < pi"];
    OrientationClass::ALL
        .iter()
        .enumerate()
        .map(|(k, _)| {
            let mut fig = Figure::new(
                &format!("{title} {}", names[k]),
                Axis::linear("alpha"),
                Axis::linear("beta"),
            );
            let mut by: std::collections::BTreeMap<u8, Vec<(f64, f64)>> = Default::default();
            for c in cells {
                by.entry(c.classes[k]).or_default().push((c.alpha, c.beta));
            }
            for (f, pts) in by {
                if f == 0 {
                    continue;
                }
                let color = match f {
                    1 => Rgb(0, 160, 0),
                    2 => Rgb(210, 0, 0),
                    4 => Rgb(40, 80, 230),
                    _ => janus_plot::palette(f as usize + 3),
                };
                fig.push(Layer::Markers {
                    points: pts,
                    marker: Marker::Square,
                    color,
                    size: (170 / n as u32).clamp(2, 12),
                    filled: true,
                    label: Some(flag_name(f)),
                });
            }
            fig.push(Layer::Line {
                points: vec![(-1e3, -1.0), (1e3, -1.0)],
                color: Rgb::GREY,
                width: 1,
                label: None,
            });
            fig
        })
        .collect()
}

fn diagram(a: DiagramArgs) -> Result<ExitCode> {
    let cells = diagram_data(
        a.chi,
        a.u0,
        (a.alpha[0], a.alpha[1]),
        (a.beta[0], a.beta[1]),
        a.n,
        (a.r_min, a.r_max),
    )?;
    out_dir(&a.out)?;
    write_atomic(
        &a.out.join("diagram.csv"),
        diagram_csv(&cells).as_bytes(),
        a.force,
    )?;
    let mut figs = diagram_figure(&cells, a.n, &format!("chi={} U0={}", a.chi, a.u0));
    for f in &mut figs {
        f.x.range = Some((a.alpha[0] - 1.0, a.alpha[1] + 1.0));
        f.y.range = Some((a.beta[0] - 1.0, a.beta[1] + 1.0));
    }
    let png = janus_plot::render_panels_png(&figs, 3, 560, 520)?;
    write_atomic(&a.out.join("diagram.png"), &png, a.force)?;
    outln!("{} grid points written to {}", cells.len(), a.out.display());
    Ok(ExitCode::SUCCESS)
}

// ---------------------------------------------------------------- report

struct Claim {
    claim: String,
    paper: String,
    ours: String,
    verdict: &'static str,
}

fn pts_for(chi: f64, beta: f64, alpha: f64, u0: f64) -> Result<(SeriesField, Vec<FixedPoint>)> {
    let f = SeriesField::new(chi, beta, alpha, u0)?;
    let pts = find_fixed_points(&f, &SearchOptions::default())?;
    Ok((f, pts))
}

fn describe(pts: &[FixedPoint]) -> String {
    if pts.is_empty() {
        return "none".into();
    }
    pts.iter()
        .map(|p| {
            format!(
                "{} {} R={:.3} Theta={:.3}pi",
                p.stability.as_str(),
                p.kind.as_str(),
                p.r,
                p.theta / PI
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The BEM confirmation section: every fixed point of the paper's cases on two meshes.
fn bem_confirmation(
    cases: &[(&str, f64, f64, f64)],
    found: &std::collections::HashMap<&str, Vec<FixedPoint>>,
) -> Result<String> {
    use janus_dynamics::bem_field::{vanishing_rates, RATE_NAMES};
    let levels = [2, 3];
    let start = std::time::Instant::now();
    let mut coarse = BemField::new(0.0, 0.0, 1.0, 1.0, levels[0])?;
    let mut fine = BemField::new(0.0, 0.0, 1.0, 1.0, levels[1])?;
    let setup = start.elapsed().as_secs_f64();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "## BEM confirmation of the fixed points\n\n\
         Each fixed point above, found with the series, evaluated with the Laplace BEM (curved P2, \
         rim-conforming sphere, reciprocal theorem Eq. 3) on two uniform meshes (levels {} and {}: {} and \
         {} DOF; assembly and factorization {setup:.1} s, once for all cases). A rate *vanishes* when its \
         fine-mesh value is within twice its error estimate (the mesh change |fine - coarse|) plus \
         1e-9 |U0|. Stationary points check dR/dt, U_phi and dTheta/dt; orbiting points dR/dt and \
         dTheta/dt (U_phi is the orbit speed, listed for reference).\n",
        levels[0],
        levels[1],
        coarse.dofs(),
        fine.dofs()
    );
    md.push_str("| case | kind | R | Theta/pi | dR/dt (BEM) | err est | U_phi (BEM) | err est | dTheta/dt (BEM) | err est | verdict |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    let (mut total, mut ok) = (0, 0);
    for &(name, alpha, beta, u0) in cases {
        coarse.set_parameters(beta, alpha, u0)?;
        fine.set_parameters(beta, alpha, u0)?;
        for p in found.get(name).map(Vec::as_slice).unwrap_or_default() {
            let c = confirm_fixed_point(&coarse, &fine, p)?;
            let check = vanishing_rates(p.kind);
            let cell = |k: usize| {
                let v = format!("{:.2e} | {:.1e}", c.fine[k], c.err_est[k]);
                if check[k] {
                    v
                } else {
                    format!("({:.4}) | -", c.fine[k])
                }
            };
            total += 1;
            ok += usize::from(c.vanishes);
            let _ = writeln!(
                md,
                "| {name} | {} | {:.4} | {:.4} | {} | {} | {} | {} |",
                p.kind.as_str(),
                p.r,
                p.theta / PI,
                cell(0),
                cell(1),
                cell(2),
                if c.vanishes {
                    "vanishes".to_string()
                } else {
                    format!("does not vanish: {}", c.failing.join(", "))
                }
            );
        }
    }
    let _ = writeln!(
        md,
        "\n{ok} of {total} fixed points confirmed by the BEM ({:.1} s in all). Rates: {}.\n",
        start.elapsed().as_secs_f64(),
        RATE_NAMES.join(", ")
    );
    Ok(md)
}

fn report(a: ReportArgs) -> Result<ExitCode> {
    out_dir(&a.out)?;
    let mut md = String::new();
    let mut claims: Vec<Claim> = Vec::new();
    let write_png = |name: &str, bytes: Vec<u8>| write_atomic(&a.out.join(name), &bytes, a.force);

    // Figs. 4-6: fixed points and portraits.
    let cases: [(&str, f64, f64, f64); 7] = [
        ("fig4a", 10.0, -2.0, 1.0),
        ("fig4b", 10.0, 0.0, 1.0),
        ("fig4c", 10.0, 5.0, 1.0),
        ("fig5a", -10.0, -15.0, 1.0),
        ("fig5b", -10.0, -2.0, 1.0),
        ("fig5c", -10.0, 10.0, 1.0),
        ("fig6", 10.0, 0.644, -1.0),
    ];
    let _ = writeln!(
        md,
        "## Fixed points of the paper's cases (chi = 0, search R in [1.001, 200])\n"
    );
    let mut found = std::collections::HashMap::new();
    for (name, alpha, beta, u0) in cases {
        let (field, pts) = pts_for(0.0, beta, alpha, u0)?;
        let _ = writeln!(
            md,
            "### {name}: alpha = {alpha}, beta = {beta}, U0 = {u0}\n"
        );
        md.push_str(&fixed_point_table(&pts));
        md.push('\n');
        let grid = PortraitGrid {
            r_range: (1.05, 12.0),
            n_r: 36,
            n_theta: 48,
            ..PortraitGrid::default()
        };
        let d = portrait_data(&field, &grid)?;
        let title = format!("{name}: alpha={alpha} beta={beta} U0={u0}");
        write_png(
            &format!("{name}_portrait.png"),
            janus_plot::render_png(&portrait_figure(&d, &grid, &title), 900, 700)?,
        )?;
        let trs: Vec<&Trajectory> = d.trajectories.iter().collect();
        write_png(
            &format!("{name}_trajectories.png"),
            janus_plot::render_png(&trajectory_figure(&trs, &title), 700, 700)?,
        )?;
        let _ = writeln!(md, "![{name} portrait]({name}_portrait.png)\n");
        found.insert(name, pts);
    }
    if !a.no_bem {
        md.push_str(&bem_confirmation(&cases, &found)?);
    }
    let get = |n: &str| found.get(n).cloned().unwrap_or_default();
    let count = |pts: &[FixedPoint], k: FixedPointKind, t: Option<&str>| {
        pts.iter()
            .filter(|p| p.kind == k && t.map(|t| p.stability.coarse() == t).unwrap_or(true))
            .count()
    };
    let p4a = get("fig4a");
    claims.push(Claim {
        claim: "Fig. 4a (alpha=10, beta=-2): all fixed points are stationary saddles".into(),
        paper: "stationary saddles".into(),
        ours: describe(&p4a),
        verdict: if !p4a.is_empty()
            && p4a.iter().all(|p| {
                p.kind == FixedPointKind::Stationary && p.stability == StabilityType::Saddle
            }) {
            "agree"
        } else {
            "disagree"
        },
    });
    let p4b = get("fig4b");
    let ok4b = count(&p4b, FixedPointKind::Orbiting, Some("saddle")) >= 1
        && count(&p4b, FixedPointKind::Stationary, Some("unstable")) >= 1
        && p4b
            .iter()
            .filter(|p| p.kind == FixedPointKind::Orbiting)
            .all(|o| {
                p4b.iter()
                    .filter(|p| p.kind == FixedPointKind::Stationary)
                    .all(|s| o.r > s.r)
            });
    claims.push(Claim {
        claim: "Fig. 4b (beta=0): farther point an orbiting saddle, closer one an unstable stationary point".into(),
        paper: "orbiting saddle (far) + unstable stationary (near)".into(),
        ours: describe(&p4b),
        verdict: if ok4b { "agree" } else { "disagree" },
    });
    let p4c = get("fig4c");
    claims.push(Claim {
        claim: "Fig. 4c (beta=5): stationary saddle(s), one at Theta=0".into(),
        paper: "stationary saddle at Theta=0".into(),
        ours: describe(&p4c),
        verdict: if p4c
            .iter()
            .any(|p| p.theta == 0.0 && p.stability == StabilityType::Saddle)
            && p4c.iter().all(|p| p.stability == StabilityType::Saddle)
        {
            "agree"
        } else {
            "disagree"
        },
    });
    let p5a = get("fig5a");
    claims.push(Claim {
        claim: "Fig. 5a (alpha=-10, beta=-15): an orbiting saddle and an unstable stationary point"
            .into(),
        paper: "orbiting saddle + unstable stationary".into(),
        ours: describe(&p5a),
        verdict: if p5a.len() == 2
            && count(&p5a, FixedPointKind::Orbiting, Some("saddle")) == 1
            && count(&p5a, FixedPointKind::Stationary, Some("unstable")) == 1
        {
            "agree"
        } else {
            "disagree"
        },
    });
    let p5b = get("fig5b");
    claims.push(Claim {
        claim: "Fig. 5b (beta=-2): no fixed points".into(),
        paper: "none".into(),
        ours: describe(&p5b),
        verdict: if p5b.is_empty() {
            "agree"
        } else if p5b.iter().all(|p| p.r > 20.0) {
            "disagree (only far outside the plotted range)"
        } else {
            "disagree"
        },
    });
    let p5c = get("fig5c");
    let st5c: Vec<&FixedPoint> = p5c
        .iter()
        .filter(|p| p.kind == FixedPointKind::Stationary)
        .collect();
    claims.push(Claim {
        claim: "Fig. 5c / 7a (beta=10): a stable stationary state at Theta=pi, R/a about 4".into(),
        paper: "stable, Theta=pi, R~4".into(),
        ours: describe(&p5c),
        verdict: if st5c.len() == 1
            && st5c[0].stability == StabilityType::StableNode
            && (st5c[0].theta - PI).abs() < 1e-12
            && (st5c[0].r - 4.0).abs() < 0.5
        {
            "agree"
        } else {
            "disagree"
        },
    });
    let p6 = get("fig6");
    let degenerate = p6
        .iter()
        .filter(|p| p.stability == StabilityType::Degenerate)
        .count();
    claims.push(Claim {
        claim: "Fig. 6 (alpha=10, beta=0.644, U0=-1): a continuum (line) of orbiting states, stable in R, neutral in Theta".into(),
        paper: "infinitely many orbiting states".into(),
        ours: format!("{} ({} degenerate)", describe(&p6), degenerate),
        verdict: if degenerate > 1 { "agree" } else { "disagree: isolated points, see Fig. 6 section" },
    });

    // Fig. 6 investigation: nullcline of U_R and dTheta/dt along it; pitchfork.
    let _ = writeln!(md, "## Fig. 6: is there a continuum of orbiting states?\n");
    let f6 = SeriesField::new(0.0, 0.644, 10.0, -1.0)?;
    let _ = writeln!(
        md,
        "Along the nullcline U_R = 0 (solved for R at each Theta), dTheta/dt and U_phi:\n"
    );
    md.push_str("| Theta/pi | R on U_R = 0 | dTheta/dt | U_phi/U0 |\n|---|---|---|---|\n");
    for k in 0..=12 {
        let th = PI * 0.02 * k as f64;
        let f = |r: f64| -> std::result::Result<f64, DynamicsError> { Ok(f6.velocity(r, th)?.u_r) };
        let grid = fixed_points::log_grid(2.0, 20.0, 200);
        let mut root = None;
        for w in grid.windows(2) {
            if (f(w[0])? > 0.0) != (f(w[1])? > 0.0) {
                root = Some(fixed_points::brent(f, w[0], w[1], 1e-13)?);
                break;
            }
        }
        if let Some(r) = root {
            let v = f6.velocity(r, th)?;
            let _ = writeln!(
                md,
                "| {:.2} | {:.5} | {:.3e} | {:.4} |",
                th / PI,
                r,
                v.theta_rate(r),
                v.u_phi / -1.0
            );
        }
    }
    md.push('\n');
    // Orbit branch and Theta = 0 eigenvalue vs beta.
    md.push_str("Orbit branch near Fig. 6 / Fig. 7b (alpha = 10, U0 = -1) as beta varies; lambda_Theta is the Theta-direction eigenvalue of the Theta = 0 stationary point:\n\n| beta | stationary Theta=0: R, lambda_Theta | orbiting: R, Theta/pi, U_phi/U0, type |\n|---|---|---|\n");
    let mut branch: Vec<(f64, f64, f64, f64)> = Vec::new();
    for k in 0..=12 {
        let beta = 0.60 + 0.005 * k as f64;
        let f = SeriesField::new(0.0, beta, 10.0, -1.0)?;
        let so = SearchOptions {
            r_min: 2.0,
            r_max: 30.0,
            ..SearchOptions::default()
        };
        let st = stationary_points(&f, &so)?;
        let orb = orbiting_points(&f, &so)?;
        let s0 = st.iter().find(|p| p.theta == 0.0);
        let s_txt = s0.map_or("-".into(), |p| {
            format!("{:.4}, {:.4e}", p.r, p.jacobian[1][1])
        });
        let o_txt = orb
            .iter()
            .map(|p| {
                format!(
                    "{:.4}, {:.4}, {:.4}, {}",
                    p.r,
                    p.theta / PI,
                    p.u_phi / -1.0,
                    p.stability.as_str()
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        if let Some(o) = orb.first() {
            branch.push((beta, o.r, o.theta, o.u_phi / -1.0));
        }
        let _ = writeln!(
            md,
            "| {beta:.3} | {s_txt} | {} |",
            if o_txt.is_empty() {
                "none".into()
            } else {
                o_txt
            }
        );
    }
    md.push('\n');
    // Fig. 7b: the orbit of the branch closest to Theta = 0.086 pi.
    let best = branch.iter().min_by(|a, b| {
        (a.2 / PI - 0.086)
            .abs()
            .total_cmp(&(b.2 / PI - 0.086).abs())
    });
    let o644 = p6.iter().find(|p| p.kind == FixedPointKind::Orbiting);
    claims.push(Claim {
        claim: "Fig. 7b (beta about 0.6, alpha=10, U0=-1): orbiting state at R/a about 4.4, Theta about 0.086 pi, U_phi = -0.22 U0".into(),
        paper: "R=4.4, Theta=0.086pi, U_phi=-0.22U0".into(),
        ours: format!(
            "beta=0.644: {}; nearest on the beta scan: {}",
            o644.map_or("none".into(), |o| format!("R={:.3}, Theta={:.3}pi, U_phi/U0={:.3}", o.r, o.theta / PI, o.u_phi / -1.0)),
            best.map_or("none".into(), |b| format!("beta={:.3}: R={:.3}, Theta={:.3}pi, U_phi/U0={:.3}", b.0, b.1, b.2 / PI, b.3))
        ),
        verdict: "partial: same branch, the paper's (R, Theta) occurs at a slightly different beta; sign of U_phi is convention-dependent",
    });

    // SI trends.
    md.push_str("## SI: fixed points against alpha\n\n");
    let alphas: Vec<f64> = (1..=40).map(|k| 0.5 * k as f64).collect();
    let mut st_series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut mono_ok = true;
    let mut theta0_sink = 0usize;
    let mut two_branches = Vec::new();
    for &beta in &[-10.1, -5.1, -0.5, 2.0, 10.0] {
        let p = janus_series::JanusParticle::new(0.0, beta, 1.0)?;
        for sign in [1.0, -1.0] {
            let mut pts0 = Vec::new();
            let mut ptspi = Vec::new();
            let mut maxcount_pi = 0;
            for &am in &alphas {
                let f = SeriesField::from_particle(p, sign * am, Default::default())?;
                let st = stationary_points(
                    &f,
                    &SearchOptions {
                        orbiting: false,
                        ..SearchOptions::default()
                    },
                )?;
                let z: Vec<&FixedPoint> = st.iter().filter(|q| q.theta == 0.0).collect();
                let pi: Vec<&FixedPoint> = st.iter().filter(|q| q.theta != 0.0).collect();
                if sign < 0.0 && !z.is_empty() {
                    theta0_sink += 1;
                }
                maxcount_pi = maxcount_pi.max(pi.len());
                if let Some(q) = z.last() {
                    pts0.push((sign * am, q.r));
                }
                if let Some(q) = pi.last() {
                    ptspi.push((sign * am, q.r));
                }
            }
            for s in [&pts0, &ptspi] {
                let mut sorted = s.clone();
                sorted.sort_by(|a, b| a.0.abs().total_cmp(&b.0.abs()));
                if sorted.windows(2).any(|w| w[1].1 < w[0].1 - 1e-9) {
                    mono_ok = false;
                }
            }
            if sign < 0.0 && maxcount_pi >= 2 {
                two_branches.push(beta);
            }
            if !pts0.is_empty() {
                st_series.push((format!("beta={beta} Theta=0"), pts0));
            }
            if !ptspi.is_empty() {
                st_series.push((format!("beta={beta} Theta=pi"), ptspi));
            }
        }
    }
    let fig = janus_plot::line_plot(
        "stationary states R_st vs alpha (chi=0, U0=1)",
        Axis::linear("alpha"),
        Axis::log("R_st / a"),
        &st_series,
    );
    write_png("si_stationary.png", janus_plot::render_png(&fig, 900, 650)?)?;
    md.push_str("![stationary R vs alpha](si_stationary.png)\n\n");
    claims.push(Claim {
        claim: "SI Fig. S2: stationary states move away from the singularity as |alpha| grows".into(),
        paper: "R_st increases with |alpha|".into(),
        ours: format!("outermost branch monotone in |alpha| for beta in {{-10.1, -5.1, -0.5, 2, 10}}: {mono_ok}"),
        verdict: if mono_ok { "agree" } else { "disagree (some branch not monotone)" },
    });
    claims.push(Claim {
        claim: "SI Fig. S2: beta=-10.1 and -5.1 have two Theta=pi stationary states over a broad alpha range".into(),
        paper: "two branches merging as the sink weakens".into(),
        ours: format!("betas with >= 2 Theta=pi states for some alpha<0: {two_branches:?}"),
        verdict: if two_branches.contains(&-10.1) && two_branches.contains(&-5.1) { "agree" } else { "disagree" },
    });
    claims.push(Claim {
        claim: "SI Fig. S2: Theta=0 stationary states occur (outside -1<beta<0) only for sources"
            .into(),
        paper: "alpha > 0 only".into(),
        ours: format!(
            "(beta, alpha<0) pairs with a Theta=0 state, over all betas sampled: {theta0_sink}"
        ),
        verdict: "see table above (the SI sentence is self-contradictory as printed)",
    });
    // Orbits vs alpha.
    let mut orb_r: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut orb_t: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut last_theta = Vec::new();
    for &beta in &[-15.0, 0.0, 10.0] {
        let p = janus_series::JanusParticle::new(0.0, beta, 1.0)?;
        let (mut rr, mut tt) = (Vec::new(), Vec::new());
        for &am in &[2.0, 5.0, 10.0, 20.0, 40.0] {
            let alpha = if !(-5.0..=5.0).contains(&beta) {
                -am
            } else {
                am
            };
            let f = SeriesField::from_particle(p, alpha, Default::default())?;
            let o = orbiting_points(
                &f,
                &SearchOptions {
                    r_max: 400.0,
                    orbit_n_r: 100,
                    orbit_n_theta: 60,
                    ..SearchOptions::default()
                },
            )?;
            if let Some(q) = o.last() {
                rr.push((am, q.r));
                tt.push((am, q.theta / PI));
            }
        }
        if let Some(l) = tt.last() {
            last_theta.push((beta, l.1));
        }
        orb_r.push((format!("beta={beta}"), rr));
        orb_t.push((format!("beta={beta}"), tt));
    }
    let figs = [
        janus_plot::line_plot(
            "orbiting R_orb vs |alpha|",
            Axis::log("|alpha|"),
            Axis::log("R_orb / a"),
            &orb_r,
        ),
        janus_plot::line_plot(
            "orbiting Theta_orb vs |alpha|",
            Axis::log("|alpha|"),
            Axis::linear("Theta_orb / pi"),
            &orb_t,
        ),
    ];
    write_png(
        "si_orbiting.png",
        janus_plot::render_panels_png(&figs, 2, 600, 480)?,
    )?;
    md.push_str("![orbiting vs alpha](si_orbiting.png)\n\n");
    claims.push(Claim {
        claim: "SI Fig. S3: orbits move outwards and Theta_orb tends to pi/2 as |alpha| grows"
            .into(),
        paper: "Theta_orb -> 0.5 pi".into(),
        ours: format!("Theta_orb/pi at |alpha|=40: {last_theta:?}"),
        verdict: if last_theta.iter().all(|(_, t)| (t - 0.5).abs() < 0.05) {
            "agree"
        } else {
            "disagree"
        },
    });

    // Convergence orders.
    md.push_str("## Observed orders of the integrators\n\nalpha = 10, beta = 0, chi = 0, R0 = 6, Theta0 = 1, t = 2; error of (R, phi, gamma) against DP45 at rtol 1e-13.\n\n| method | dt | max error | observed order |\n|---|---|---|---|\n");
    let field = SeriesField::new(0.0, 0.0, 10.0, 1.0)?;
    let y0 = State::from_r_phi_theta(6.0, 0.0, 1.0);
    let run = |m: Method| -> Result<State> {
        let o = TrajectoryOptions {
            method: m,
            t_max: 2.0,
            fixed_point_tol: 0.0,
            ..TrajectoryOptions::default()
        };
        integrate(&field, y0, &o)?
            .last()
            .map(|s| s.state)
            .context("empty trajectory")
    };
    let reference = run(Method::Rk45 {
        rtol: 1e-13,
        atol: 1e-14,
        h_max: 0.05,
    })?;
    let err = |s: State| {
        (s.r - reference.r)
            .abs()
            .max((s.phi - reference.phi).abs())
            .max((s.gamma - reference.gamma).abs())
    };
    for (name, dts, mk) in [
        (
            "euler",
            [0.04, 0.02, 0.01, 0.005],
            (|dt| Method::Euler { dt }) as fn(f64) -> Method,
        ),
        ("dp45 fixed", [0.4, 0.2, 0.1, 0.05], |dt| {
            Method::Rk45Fixed { dt }
        }),
    ] {
        let mut prev: Option<f64> = None;
        for dt in dts {
            let e = err(run(mk(dt))?);
            let order = prev.map_or("".into(), |p| format!("{:.3}", (p / e).log2()));
            let _ = writeln!(md, "| {name} | {dt} | {e:.3e} | {order} |");
            prev = Some(e);
        }
    }
    md.push('\n');

    // State diagram.
    let n = a.diagram_n;
    let cells = diagram_data(0.0, 1.0, (-20.0, 20.0), (-20.0, 20.0), n, (1.01, 100.0))?;
    write_atomic(
        &a.out.join("diagram.csv"),
        diagram_csv(&cells).as_bytes(),
        a.force,
    )?;
    let mut figs = diagram_figure(&cells, n, "Fig. 3");
    for f in &mut figs {
        f.x.range = Some((-21.0, 21.0));
        f.y.range = Some((-21.0, 21.0));
    }
    write_png(
        "diagram.png",
        janus_plot::render_panels_png(&figs, 3, 560, 520)?,
    )?;
    let orbit_types: std::collections::BTreeSet<&str> = cells
        .iter()
        .flat_map(|c| {
            c.points
                .iter()
                .filter(|p| p.kind == FixedPointKind::Orbiting)
                .map(|p| p.stability.as_str())
        })
        .collect();
    let nonsaddle_between: std::collections::BTreeSet<&str> = cells
        .iter()
        .flat_map(|c| {
            c.points
                .iter()
                .filter(|p| {
                    p.kind == FixedPointKind::Orbiting && p.stability != StabilityType::Saddle
                })
                .map(|p| p.stability.as_str())
        })
        .collect();
    claims.push(Claim {
        claim: "Fig. 3c: all fixed points with 0<Theta<pi are orbiting saddles".into(),
        paper: "saddles only".into(),
        ours: format!("types found on the {n}x{n} grid: {orbit_types:?}"),
        verdict: if nonsaddle_between.is_empty() {
            "agree"
        } else {
            "disagree"
        },
    });
    let theta0_nonsaddle: Vec<String> = cells
        .iter()
        .filter(|c| c.classes[0] & (flags::STABLE | flags::UNSTABLE) != 0)
        .map(|c| format!("({}, {})", c.alpha, c.beta))
        .collect();
    claims.push(Claim {
        claim: "Fig. 3a: at Theta=0 mostly stationary saddles for alpha>0, plus a narrow band of unstable points near beta about 1".into(),
        paper: "saddles; unstable band near beta~1".into(),
        ours: format!("(alpha, beta) with a non-saddle Theta=0 point: {} of {} cells; first few: {}", theta0_nonsaddle.len(), cells.len(), theta0_nonsaddle.iter().take(6).cloned().collect::<Vec<_>>().join(" ")),
        verdict: "see diagram.png",
    });

    // Assemble.
    let mut out = String::from("# Dynamics report (generated by `janus dynamics report`)\n\n## Claims\n\n| claim | paper | ours | verdict |\n|---|---|---|---|\n");
    for c in &claims {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} |",
            c.claim, c.paper, c.ours, c.verdict
        );
    }
    out.push('\n');
    out.push_str(&md);
    out.push_str("## State diagram (Fig. 3)\n\n![state diagram](diagram.png)\n");
    write_atomic(&a.out.join("report.md"), out.as_bytes(), a.force)?;
    outln!("report written to {}", a.out.join("report.md").display());
    Ok(ExitCode::SUCCESS)
}
