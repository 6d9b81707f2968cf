//! `janus study NAME --out DIR`: every study behind a table or figure of `docs/`, each writing into DIR.
//! `truncation|hard-cases|speed|mesh` (docs/validation.md) write CSV, a markdown summary and (where
//! they have one) a PNG plot; `flow-rim` (docs/fields.md) CSV and markdown;
//! `mesh-table|refine-scan|series-tables|errata` (docs/mesh.md, docs/series.md, docs/errata.md),
//! `laplace-convergence` (docs/bem-laplace.md), `stokes-convergence|janus-stokes-target`
//! (docs/bem-stokes.md) one markdown file each; `rim-convergence` (docs/bem-laplace.md) markdown and CSV; `spheroid` (docs/spheroids.md) markdown.

use crate::args::{MemoryLimit, OutputFolder};
use crate::output::OutputFile;
use anyhow::{bail, Result};
use clap::{Args, Subcommand};
use janus_validate::report;
use janus_validate::studies::{
    errata, hard_cases, janus_stokes_target, laplace_convergence, mesh, mesh_table, refine_scan,
    rim_convergence, sections, series_batch, series_tables, speed, spheroid, stokes_convergence,
    truncation,
};
use janus_validate::Verdict;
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
    /// The rim singularity: the 3D BEM routes against the axisymmetric method over 62 configurations,
    /// the axisymmetric method's panel convergence, the 3D BEM's grading at chi = 0.8, the slip and its
    /// logarithm at the rim (docs/bem-laplace.md).
    RimConvergence(QuickArgs),
    /// The Janus spheroid's BEM against its separable references: self-propulsion over aspect ratios
    /// 1/4 to 4, near-source velocities over 1/2 to 3, estimates and times (docs/spheroids.md).
    Spheroid(QuickArgs),
    /// Convergence and timing of the Stokes BEM: rigid sphere, squirmer, spheroid, a BEMLIB-like
    /// scheme, the Janus particle's resistance route and case matrix (docs/bem-stokes.md).
    StokesConvergence(StokesConvergenceArgs),
    /// The Janus target: chi = 0, R/a = 2, 64 configurations by the Stokes resistance route against the
    /// series, with set-up and per-configuration times (docs/bem-stokes.md).
    JanusStokesTarget(JanusStokesTargetArgs),
    /// The random-box batch benchmark of `series velocity --cases`: distinct random rows over the
    /// documented box at the default tolerance, parse + compute + format and the file write timed
    /// (docs/series.md).
    SeriesBatch(SeriesBatchArgs),
}

/// `series-batch` arguments.
#[derive(Debug, Args)]
pub struct SeriesBatchArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Rows (at most 10^7: about 300 bytes of text per row are held in memory).
    #[arg(long, default_value_t = 1_000_000)]
    pub rows: usize,
    /// Seed of the random rows.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Most rows of `study series-batch`: the input and output texts are held in memory.
const MAX_BATCH_ROWS: usize = 10_000_000;

fn series_batch_study(a: &SeriesBatchArgs) -> Result<ExitCode> {
    if a.rows == 0 || a.rows > MAX_BATCH_ROWS {
        bail!(
            "--rows must lie in 1..={MAX_BATCH_ROWS} (about {} MB of text per million rows), got {}",
            300,
            a.rows
        );
    }
    let [md_file, scratch] = a
        .out
        .files(["series_batch.md", ".series_batch_output.csv"])?;
    let input = series_batch::random_box_csv(a.rows, a.seed);
    let t0 = std::time::Instant::now();
    let (text, errors) = crate::commands::series::velocity_batch_text(
        &input,
        &janus_series::SeriesOptions::default(),
    )?;
    let compute_s = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    scratch.write(text.as_bytes())?;
    let write_s = t1.elapsed().as_secs_f64();
    scratch.remove()?;
    let timing = series_batch::BatchTiming {
        rows: a.rows,
        failed: errors.len(),
        compute_s,
        write_s,
        threads: rayon::current_num_threads(),
        seed: a.seed,
    };
    for e in errors.iter().take(10) {
        eprintln!("{e}");
    }
    write_markdown(md_file, &series_batch::markdown(&timing))?;
    Ok(if timing.failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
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
    let [csv, md_file] = a.out.files(["flow_rim.csv", "flow_rim.md"])?;
    let r = flow_rim::run(&o)?;
    let md = flow_rim::markdown(&r);
    csv.write(flow_rim::csv(&r).as_bytes())?;
    write_markdown(md_file, &md)
}

/// `mesh` arguments.
#[derive(Debug, Args)]
pub struct MeshArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Finest mesh level of the ladder 1..=max-level (each level halves the edge).
    #[arg(long, default_value_t = 3)]
    pub max_level: u32,
    #[command(flatten)]
    pub memory: MemoryLimit,
}

/// `speed` arguments.
#[derive(Debug, Args)]
pub struct SpeedArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Finest BEM mesh level (each level halves the edge; level 4 is about 9000 DOF).
    #[arg(long, default_value_t = 3)]
    pub max_level: u32,
    #[command(flatten)]
    pub memory: MemoryLimit,
}

/// Most refinement rounds of `refine-scan`: the local refinement's limit (`janus_mesh::refine`).
const MAX_REFINE_ROUNDS: u32 = 12;

/// `value` of the option `name` if it lies in `lo..=hi` (`why`: what bounds it), else an error naming
/// the option and the value given.
fn level_option(name: &str, value: u32, lo: u32, hi: u32, why: &str) -> Result<u32> {
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        bail!("{name} must lie in {lo}..={hi} ({why}), got {value}")
    }
}

/// Refuse a BEM ladder up to `level` whose finest dense Laplace operator exceeds the memory limit: its
/// unknowns are counted on the flat Janus mesh of level min(level, 3) and multiplied by 4 per further
/// level (each halves the edge).
fn check_ladder_memory(level: u32, memory: &MemoryLimit) -> Result<()> {
    use janus_particle::batch::{laplace_bytes, p2_dofs};
    let base = level.min(3);
    let dofs = p2_dofs(0.0, &janus_particle::MeshSpec::new(base))?
        .saturating_mul(1usize << (2 * (level - base)));
    memory.check(
        &format!("--max-level {level} (the dense BEM matrices of about {dofs} unknowns)"),
        laplace_bytes(dofs),
    )
}

/// `--max-level` of the BEM ladders (`speed`, `mesh`): 1..=8 (the finest Janus mesh), checked against
/// the memory limit.
fn ladder_level(level: u32, memory: &MemoryLimit) -> Result<u32> {
    let level = level_option(
        "--max-level",
        level,
        1,
        janus_mesh::janus::MAX_RING_LEVEL,
        "the finest Janus-conforming mesh",
    )?;
    check_ladder_memory(level, memory)?;
    Ok(level)
}

/// Where a study writes: `--out DIR [--force]`.
pub type StudyArgs = OutputFolder;

/// Write a table-only study's markdown as `DIR/name` and print it.
fn write_markdown(file: OutputFile, md: &str) -> Result<ExitCode> {
    file.write(md.as_bytes())?;
    out!("{md}");
    Ok(ExitCode::SUCCESS)
}

/// Run a study.
pub fn run(cmd: StudyCommand) -> Result<ExitCode> {
    match cmd {
        StudyCommand::Truncation(a) => {
            let [csv, md_file, png_file] =
                a.files(["truncation.csv", "truncation.md", "truncation.png"])?;
            let curves = truncation::run()?;
            let md = truncation::markdown(&curves);
            csv.write(truncation::csv(&curves).as_bytes())?;
            md_file.write(md.as_bytes())?;
            let png = janus_plot::render_panels_png(&truncation::figures(&curves), 3, 560, 420)?;
            png_file.write(&png)?;
            out!("{md}");
            Ok(ExitCode::SUCCESS)
        }
        StudyCommand::Speed(SpeedArgs {
            out: a,
            max_level,
            memory,
        }) => {
            let max_level = ladder_level(max_level, &memory)?;
            let [csv, md_file, png_file] = a.files(["speed.csv", "speed.md", "speed.png"])?;
            let (ladders, b_time) = speed::run(max_level)?;
            let md = speed::markdown(&ladders, b_time);
            csv.write(speed::csv(&ladders).as_bytes())?;
            md_file.write(md.as_bytes())?;
            let png = janus_plot::render_panels_png(&speed::figures(&ladders), 2, 640, 480)?;
            png_file.write(&png)?;
            out!("{md}");
            Ok(ExitCode::SUCCESS)
        }
        StudyCommand::Mesh(MeshArgs {
            out: a,
            max_level,
            memory,
        }) => {
            let max_level = ladder_level(max_level, &memory)?;
            let [csv, md_file, png_file] = a.files(["mesh.csv", "mesh.md", "mesh.png"])?;
            let rows = mesh::run(max_level)?;
            let md = mesh::markdown(&rows);
            csv.write(mesh::csv(&rows).as_bytes())?;
            md_file.write(md.as_bytes())?;
            let png = janus_plot::render_panels_png(&mesh::figures(&rows), 2, 640, 480)?;
            png_file.write(&png)?;
            out!("{md}");
            Ok(ExitCode::SUCCESS)
        }
        StudyCommand::FlowRim(a) => flow_rim_study(&a),
        StudyCommand::SeriesBatch(a) => series_batch_study(&a),
        StudyCommand::MeshTable(MeshTableArgs { out: a, max_level }) => {
            let max_level = level_option(
                "--max-level",
                max_level,
                0,
                janus_mesh::sphere::MAX_SPHERE_LEVEL.min(janus_mesh::janus::MAX_RING_LEVEL),
                "the finest sphere mesh",
            )?;
            let [md_file] = a.files(["mesh_table.md"])?;
            let md = sections::markdown(&mesh_table::run(max_level)?);
            write_markdown(md_file, &md)
        }
        StudyCommand::RefineScan(RefineScanArgs { out: a, max_rounds }) => {
            let max_rounds = level_option(
                "--max-rounds",
                max_rounds,
                1,
                MAX_REFINE_ROUNDS,
                "the local refinement's limit",
            )?;
            let [md_file] = a.files(["refine_scan.md"])?;
            let scan = refine_scan::run(max_rounds)?;
            let md = format!(
                "{}\n{}",
                sections::markdown(&refine_scan::sections(&scan)),
                refine_scan::worst_cases(&scan)
            );
            write_markdown(md_file, &md)
        }
        StudyCommand::SeriesTables(SeriesTablesArgs { out: a, quick }) => {
            let [md_file] = a.files(["series_tables.md"])?;
            let reps = if quick { 200 } else { series_tables::REPS };
            let md = sections::markdown(&series_tables::run(reps)?);
            write_markdown(md_file, &md)
        }
        StudyCommand::Errata(a) => {
            let [md_file] = a.files(["errata.md"])?;
            let (tables, check) = errata::run()?;
            let md = format!("{}{check}", sections::markdown(&tables));
            write_markdown(md_file, &md)
        }
        StudyCommand::LaplaceConvergence(QuickArgs { out: a, quick }) => {
            let [md_file] = a.files(["laplace_convergence.md"])?;
            let md = sections::markdown(&laplace_convergence::run(quick)?);
            write_markdown(md_file, &md)
        }
        StudyCommand::RimConvergence(QuickArgs { out: a, quick }) => {
            let [csv, md_file] = a.files(["rim_convergence.csv", "rim_convergence.md"])?;
            let r = rim_convergence::run(&rim_convergence::RimConvergenceOptions { quick })?;
            csv.write(r.csv.as_bytes())?;
            write_markdown(md_file, &sections::markdown(&r.sections))
        }
        StudyCommand::Spheroid(QuickArgs { out: a, quick }) => {
            let [md_file] = a.files(["spheroid.md"])?;
            let md = sections::markdown(&spheroid::run(&spheroid::SpheroidStudyOptions { quick })?);
            write_markdown(md_file, &md)
        }
        StudyCommand::StokesConvergence(StokesConvergenceArgs {
            out: QuickArgs { out: a, quick },
            full,
            janus,
        }) => {
            let [md_file] = a.files(["stokes_convergence.md"])?;
            let (title, tables) =
                stokes_convergence::run(&stokes_convergence::StokesConvergenceOptions {
                    full,
                    janus_only: janus,
                    quick,
                })?;
            let md = format!("{title}\n{}", sections::markdown(&tables));
            write_markdown(md_file, &md)
        }
        StudyCommand::JanusStokesTarget(t) => {
            let [md_file] = t.out.files(["janus_stokes_target.md"])?;
            let (table, summary) =
                janus_stokes_target::run(&janus_stokes_target::JanusTargetOptions {
                    laplace_level: t.laplace_level,
                    grading: t.grading,
                    stokes_level: t.stokes_level,
                    exact_sphere: t.geometry == "exact",
                })?;
            let md = format!("{}\n{summary}\n", sections::markdown(&[table]));
            write_markdown(md_file, &md)
        }
        StudyCommand::HardCases(a) => {
            let [csv, txt] = a.files(["hard_cases.csv", "hard_cases.txt"])?;
            let mut ok = Vec::new();
            let mut text = String::new();
            for r in hard_cases::run() {
                match r {
                    Ok(r) => ok.push(r),
                    Err(e) => text.push_str(&format!("error: {e}\n")),
                }
            }
            text.push_str(&report::text_table(&ok));
            csv.write(report::csv(&ok).as_bytes())?;
            txt.write(text.as_bytes())?;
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
