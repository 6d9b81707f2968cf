//! `janus study NAME --out DIR`: every study behind a table or figure of `docs/`, each writing into DIR.
//! `truncation|hard-cases|speed|mesh` (docs/validation.md) write CSV, a markdown summary and (where
//! they have one) a PNG plot; `flow-rim` (docs/fields.md) CSV and markdown;
//! `mesh-table|refine-scan|series-tables|errata` (docs/mesh.md, docs/series.md, docs/errata.md),
//! `laplace-convergence` (docs/bem-laplace.md), `stokes-convergence|janus-stokes-target`
//! (docs/bem-stokes.md) one markdown file each.

use crate::output::write_atomic;
use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use janus_validate::report;
use janus_validate::studies::{
    errata, hard_cases, janus_stokes_target, laplace_convergence, mesh, mesh_table, refine_scan,
    sections, series_tables, speed, stokes_convergence, truncation,
};
use janus_validate::Verdict;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Study subcommands.
#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// Error against number of terms for every series (B, M, N, omega, surface C, slip).
    Truncation(StudyArgs),
    /// Near contact, |chi| = 0.99, beta near 1 and at the zero of Gamma, Theta near 0 and pi, |alpha| = 100.
    HardCases(StudyArgs),
    /// Speed against error: series (tolerance and fixed-N modes) against the BEM (first and further
    /// configurations), the Pareto fronts.
    Speed(SpeedArgs),
    /// Mesh convergence of the BEM against the series: relative errors of C, grad_s C and (U, Omega)
    /// against DOF with observed orders, for curved P2 (interpolant and exact sphere), flat P1 and
    /// rim-graded P2.
    Mesh(MeshArgs),
    /// The free-space flow near the rim against the exact squirmer field, by slip source and mesh
    /// (docs/fields.md's rim-layer table).
    FlowRim(FlowRimArgs),
    /// The measured mesh tables of docs/mesh.md: area and volume errors with observed orders, element
    /// quality of plain, Janus, graded and locally refined spheres and of the spheroid.
    MeshTable(MeshTableArgs),
    /// Element quality of local refinement over a sweep of base meshes, centres and radii (docs/mesh.md);
    /// validates every refined mesh.
    RefineScan(RefineScanArgs),
    /// Speed against achieved error of the series, tolerance and fixed-term modes (docs/series.md).
    SeriesTables(SeriesTablesArgs),
    /// The errata evidence: M, N, omega corrected, printed and from the reference quadrature
    /// (docs/errata.md).
    Errata(StudyArgs),
    /// Convergence and timing of the Laplace BEM: surface C and grad_s C against the exact Neumann image
    /// and the series, Eq. 3 velocities (docs/bem-laplace.md).
    LaplaceConvergence(QuickArgs),
    /// Convergence and timing of the Stokes BEM: rigid sphere, squirmer, spheroid, a BEMLIB-like
    /// scheme, the Janus particle's resistance route and case matrix (docs/bem-stokes.md).
    StokesConvergence(StokesConvergenceArgs),
    /// The Janus target: chi = 0, R/a = 2, 64 configurations by the Stokes resistance route against the
    /// series, with set-up and per-configuration times (docs/bem-stokes.md).
    JanusStokesTarget(JanusStokesTargetArgs),
}

/// Arguments of a study with a smoke-run switch.
#[derive(Debug, Args)]
pub struct QuickArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// The coarsest mesh of every table only (a smoke run; the documented tables use the default).
    #[arg(long)]
    pub quick: bool,
}

/// `stokes-convergence` arguments.
#[derive(Debug, Args)]
pub struct StokesConvergenceArgs {
    #[command(flatten)]
    pub out: QuickArgs,
    /// Add the finest sphere, squirmer and spheroid meshes (several minutes more).
    #[arg(long)]
    pub full: bool,
    /// Only the Janus tables (case matrix and the chi = 0 table).
    #[arg(long)]
    pub janus: bool,
}

/// `janus-stokes-target` arguments (defaults: the documented row).
#[derive(Debug, Args)]
pub struct JanusStokesTargetArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Ring level of the Laplace mesh.
    #[arg(long, default_value_t = 3)]
    pub laplace_level: u32,
    /// Rim grading of the Laplace mesh.
    #[arg(long, default_value_t = 2.0)]
    pub grading: f64,
    /// Ring level of the Stokes Janus mesh (exact sphere).
    #[arg(long, default_value_t = 2)]
    pub stokes_level: u32,
    /// Geometry of the Laplace mesh: the exact sphere or the P2 interpolant.
    #[arg(long, default_value = "exact", value_parser = ["exact", "interp"])]
    pub geometry: String,
}

/// `mesh-table` arguments.
#[derive(Debug, Args)]
pub struct MeshTableArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Finest level of the tables 0..=max-level (the documented tables use 6).
    #[arg(long, default_value_t = 6)]
    pub max_level: u32,
}

/// `refine-scan` arguments.
#[derive(Debug, Args)]
pub struct RefineScanArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Refinement rounds 1..=max-rounds (the documented table uses 8).
    #[arg(long, default_value_t = 8)]
    pub max_rounds: u32,
}

/// `series-tables` arguments.
#[derive(Debug, Args)]
pub struct SeriesTablesArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Time 200 calls per row instead of 20000 (a smoke run; the times are noisier).
    #[arg(long)]
    pub quick: bool,
}

/// `flow-rim` arguments (defaults: the scenes' uniform level-2 pipeline, beta = -2).
#[derive(Debug, Args)]
pub struct FlowRimArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Laplace mesh level.
    #[arg(long, default_value_t = 2)]
    pub laplace_level: u32,
    /// Rim grading of the Laplace mesh (with --rim-layers: the first layer's 1/width).
    #[arg(long, default_value_t = 1.0)]
    pub grading: f64,
    /// Janus Stokes mesh level; 0 solves the Stokes problem on the Laplace mesh itself.
    #[arg(long, default_value_t = 2)]
    pub stokes_level: u32,
    /// The series' exact slip (projected element by element) instead of the BEM pipeline's.
    #[arg(long)]
    pub exact_slip: bool,
    /// Mobility ratio.
    #[arg(long, default_value_t = -2.0, allow_negative_numbers = true)]
    pub beta: f64,
    /// Anisotropic rim layers with this growth rate.
    #[arg(long, value_name = "RATE")]
    pub rim_layers: Option<f64>,
    /// The slip's gradient (default: interpolant on the Laplace mesh itself, else recovered).
    #[arg(long, value_parser = ["recovered", "interpolant"])]
    pub gradient: Option<String>,
    /// Field quadrature.
    #[arg(long, default_value = "default", value_parser = ["default", "accurate", "fast"])]
    pub field_quadrature: String,
    /// The default (not fast) Stokes assembly quadrature.
    #[arg(long)]
    pub default_assembly: bool,
    /// Also compare the 500-mode reference with 2000 modes next to the rim.
    #[arg(long)]
    pub modes_check: bool,
}

fn flow_rim_study(a: &FlowRimArgs) -> Result<ExitCode> {
    use janus_validate::studies::flow_rim::{self, FieldQuadrature, FlowRimOptions, SlipSource};
    let o = FlowRimOptions {
        laplace_level: a.laplace_level,
        grading: a.grading,
        stokes_level: (a.stokes_level > 0).then_some(a.stokes_level),
        source: if a.exact_slip {
            SlipSource::Exact
        } else {
            SlipSource::Bem
        },
        beta: a.beta,
        rim_layers: a.rim_layers,
        gradient: a.gradient.as_deref().map(|g| match g {
            "interpolant" => janus_particle::SlipGradient::Interpolant,
            _ => janus_particle::SlipGradient::Recovered,
        }),
        field_quadrature: match a.field_quadrature.as_str() {
            "accurate" => FieldQuadrature::Accurate,
            "fast" => FieldQuadrature::Fast,
            _ => FieldQuadrature::Default,
        },
        default_assembly: a.default_assembly,
        modes_check: a.modes_check,
    };
    prepare(&a.out.out)?;
    let r = flow_rim::run(&o)?;
    let md = flow_rim::markdown(&r);
    write_atomic(
        &a.out.out.join("flow_rim.csv"),
        flow_rim::csv(&r).as_bytes(),
        a.out.force,
    )?;
    write_atomic(&a.out.out.join("flow_rim.md"), md.as_bytes(), a.out.force)?;
    out!("{md}");
    Ok(ExitCode::SUCCESS)
}

/// `mesh` arguments.
#[derive(Debug, Args)]
pub struct MeshArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Finest mesh level of the ladder 1..=max-level (each level halves the edge).
    #[arg(long, default_value_t = 3)]
    pub max_level: u32,
}

/// `speed` arguments.
#[derive(Debug, Args)]
pub struct SpeedArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Finest BEM mesh level (each level halves the edge; level 4 is about 9000 DOF).
    #[arg(long, default_value_t = 3)]
    pub max_level: u32,
}

/// Where to write.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite existing files.
    #[arg(long)]
    pub force: bool,
}

fn prepare(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))
}

/// Write a table-only study's markdown as `DIR/name` and print it.
fn write_markdown(a: &StudyArgs, name: &str, md: &str) -> Result<ExitCode> {
    write_atomic(&a.out.join(name), md.as_bytes(), a.force)?;
    out!("{md}");
    Ok(ExitCode::SUCCESS)
}

/// Run a study.
pub fn run(cmd: StudyCommand) -> Result<ExitCode> {
    match cmd {
        StudyCommand::Truncation(a) => {
            prepare(&a.out)?;
            let curves = truncation::run()?;
            let md = truncation::markdown(&curves);
            write_atomic(
                &a.out.join("truncation.csv"),
                truncation::csv(&curves).as_bytes(),
                a.force,
            )?;
            write_atomic(&a.out.join("truncation.md"), md.as_bytes(), a.force)?;
            let png = janus_plot::render_panels_png(&truncation::figures(&curves), 3, 560, 420)?;
            write_atomic(&a.out.join("truncation.png"), &png, a.force)?;
            out!("{md}");
            Ok(ExitCode::SUCCESS)
        }
        StudyCommand::Speed(SpeedArgs { out: a, max_level }) => {
            prepare(&a.out)?;
            let (ladders, b_time) = speed::run(max_level)?;
            let md = speed::markdown(&ladders, b_time);
            write_atomic(
                &a.out.join("speed.csv"),
                speed::csv(&ladders).as_bytes(),
                a.force,
            )?;
            write_atomic(&a.out.join("speed.md"), md.as_bytes(), a.force)?;
            let png = janus_plot::render_panels_png(&speed::figures(&ladders), 2, 640, 480)?;
            write_atomic(&a.out.join("speed.png"), &png, a.force)?;
            out!("{md}");
            Ok(ExitCode::SUCCESS)
        }
        StudyCommand::Mesh(MeshArgs { out: a, max_level }) => {
            prepare(&a.out)?;
            let rows = mesh::run(max_level)?;
            let md = mesh::markdown(&rows);
            write_atomic(
                &a.out.join("mesh.csv"),
                mesh::csv(&rows).as_bytes(),
                a.force,
            )?;
            write_atomic(&a.out.join("mesh.md"), md.as_bytes(), a.force)?;
            let png = janus_plot::render_panels_png(&mesh::figures(&rows), 2, 640, 480)?;
            write_atomic(&a.out.join("mesh.png"), &png, a.force)?;
            out!("{md}");
            Ok(ExitCode::SUCCESS)
        }
        StudyCommand::FlowRim(a) => flow_rim_study(&a),
        StudyCommand::MeshTable(MeshTableArgs { out: a, max_level }) => {
            prepare(&a.out)?;
            let md = sections::markdown(&mesh_table::run(max_level)?);
            write_markdown(&a, "mesh_table.md", &md)
        }
        StudyCommand::RefineScan(RefineScanArgs { out: a, max_rounds }) => {
            prepare(&a.out)?;
            let scan = refine_scan::run(max_rounds)?;
            let md = format!(
                "{}\n{}",
                sections::markdown(&refine_scan::sections(&scan)),
                refine_scan::worst_cases(&scan)
            );
            write_markdown(&a, "refine_scan.md", &md)
        }
        StudyCommand::SeriesTables(SeriesTablesArgs { out: a, quick }) => {
            prepare(&a.out)?;
            let reps = if quick { 200 } else { series_tables::REPS };
            let md = sections::markdown(&series_tables::run(reps)?);
            write_markdown(&a, "series_tables.md", &md)
        }
        StudyCommand::Errata(a) => {
            prepare(&a.out)?;
            let (tables, check) = errata::run()?;
            let md = format!("{}{check}", sections::markdown(&tables));
            write_markdown(&a, "errata.md", &md)
        }
        StudyCommand::LaplaceConvergence(QuickArgs { out: a, quick }) => {
            prepare(&a.out)?;
            let md = sections::markdown(&laplace_convergence::run(quick)?);
            write_markdown(&a, "laplace_convergence.md", &md)
        }
        StudyCommand::StokesConvergence(StokesConvergenceArgs {
            out: QuickArgs { out: a, quick },
            full,
            janus,
        }) => {
            prepare(&a.out)?;
            let (title, tables) =
                stokes_convergence::run(&stokes_convergence::StokesConvergenceOptions {
                    full,
                    janus_only: janus,
                    quick,
                })?;
            let md = format!("{title}\n{}", sections::markdown(&tables));
            write_markdown(&a, "stokes_convergence.md", &md)
        }
        StudyCommand::JanusStokesTarget(t) => {
            prepare(&t.out.out)?;
            let (table, summary) =
                janus_stokes_target::run(&janus_stokes_target::JanusTargetOptions {
                    laplace_level: t.laplace_level,
                    grading: t.grading,
                    stokes_level: t.stokes_level,
                    exact_sphere: t.geometry == "exact",
                })?;
            let md = format!("{}\n{summary}\n", sections::markdown(&[table]));
            write_markdown(&t.out, "janus_stokes_target.md", &md)
        }
        StudyCommand::HardCases(a) => {
            prepare(&a.out)?;
            let mut ok = Vec::new();
            let mut text = String::new();
            for r in hard_cases::run() {
                match r {
                    Ok(r) => ok.push(r),
                    Err(e) => text.push_str(&format!("error: {e}\n")),
                }
            }
            text.push_str(&report::text_table(&ok));
            write_atomic(
                &a.out.join("hard_cases.csv"),
                report::csv(&ok).as_bytes(),
                a.force,
            )?;
            write_atomic(&a.out.join("hard_cases.txt"), text.as_bytes(), a.force)?;
            out!("{text}");
            let bad = ok.iter().any(|r| r.verdict == Verdict::Disagree)
                || ok.iter().any(|r| {
                    !(r.series.velocity.u_r.is_finite()
                        && r.series.velocity.u_phi.is_finite()
                        && r.series.velocity.omega_z.is_finite())
                });
            Ok(if bad {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            })
        }
    }
}
