//! `janus study NAME --out DIR`: every study behind a table or figure of `docs/`, each writing its
//! files into DIR (checked before the study runs, written together after it). The studies of
//! `janus-validate` run through [`Study::run`], those of `janus-dynamics` (`paper-claims`,
//! `spheroid-states`) through `janus_dynamics::claims::study`; `series-batch` times this binary's own
//! batch contract of `series velocity --cases` and so runs here. `study all --quick --out DIR` runs
//! every study at its quick size into DIR/NAME.

mod all;
mod args;

pub use args::*;

use crate::args::OutputFolder;
use anyhow::{bail, Result};
use args::{flow_rim_options, ladder_level, level, MAX_REFINE_ROUNDS};
use clap::Subcommand;
use janus_core::study::StudyOutput;
use janus_dynamics::claims::study as dynamics;
use janus_dynamics::ReportOptions;
use janus_validate::studies::catalog::Study;
use janus_validate::studies::{janus_stokes_target, stokes_convergence};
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
    Speed(LadderArgs),
    /// Mesh convergence of the BEM against the series: relative errors of C, grad_s C and (U, Omega)
    /// against DOF with observed orders, for curved P2 (interpolant and exact sphere), flat P1 and
    /// rim-graded P2.
    Mesh(LadderArgs),
    /// The free-space flow near the rim against the exact squirmer field, by slip source and mesh
    /// (docs/fields.md's rim-layer table).
    FlowRim(FlowRimArgs),
    /// The measured mesh tables of docs/mesh.md: area and volume errors with observed orders, element
    /// quality of plain, Janus, graded and locally refined spheres and of the spheroid.
    MeshTable(MeshTableArgs),
    /// Element quality of local refinement over a sweep of base meshes, centres and radii (docs/mesh.md);
    /// validates every refined mesh.
    RefineScan(RefineScanArgs),
    /// Speed against achieved error of the series, tolerance and fixed-term modes (docs/series.md;
    /// --quick times 200 calls per row instead of 20000).
    SeriesTables(QuickArgs),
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
    /// The rim grading of the free chi = 0.3 particle: Eq. 3 on the 3D mesh against the series at ring
    /// levels 2 and 3 (--quick: 2) and gradings 1, 2, 3 (docs/bem-laplace.md).
    FreeRimGrading(QuickArgs),
    /// Local refinement at and near the rim outside the sweep of refine-scan (docs/mesh.md).
    RefineSpotChecks(QuickArgs),
    /// The Laplace BEM's concentration on lines approaching the surface against the series, level 2
    /// (--quick: 1) (docs/fields.md).
    ConcentrationLines(QuickArgs),
    /// The 3D mesh routes alone (the cap flux in the 3D mesh's own solve, --cap-flux mesh|rim) on a
    /// random box of 200
    /// configurations (--quick: 6, Eq. 3 at level 2) against the axisymmetric route
    /// (docs/bem-laplace.md).
    MeshBox(MeshBoxArgs),
    /// The random-box batch benchmark of `series velocity --cases`: distinct random rows over the
    /// documented box at the default tolerance, parse + compute + format and the file write timed
    /// (docs/series.md).
    SeriesBatch(SeriesBatchArgs),
    /// The paper's dynamical claims checked, with their evidence: fixed points and portraits of the
    /// paper's cases, their BEM confirmation, Fig. 6 / 7b, the SI trends, the integrators' orders, the
    /// state diagram (docs/dynamics.md: report.md, diagram.csv, the figures).
    PaperClaims(PaperClaimsArgs),
    /// The paper's cases on Janus spheroids against the aspect ratio: the state diagram, what moves,
    /// appears and vanishes, every fixed point (docs/spheroids.md).
    SpheroidStates(SpheroidStatesArgs),
    /// Every study into DIR/NAME (with --quick each at its quick size; --only a subset), each timed.
    All(AllArgs),
}

/// Seconds per (case, aspect ratio) of `spheroid-states` on one core, with margin (measured: 5.5 min
/// of CPU for the 42 of the default run, set-ups included, i.e. about 8 s each).
const SECONDS_PER_SPHEROID_CASE: f64 = 15.0;

/// A study ready to run: its output folder, the files known before it runs, and the computation.
type Prepared<'a> = (
    &'a OutputFolder,
    &'static [&'static str],
    Box<dyn FnOnce() -> Result<StudyOutput> + 'a>,
);

/// Run a study.
pub fn run(cmd: StudyCommand) -> Result<ExitCode> {
    let (out, known, study) = match &cmd {
        StudyCommand::All(a) => return all::all(a),
        StudyCommand::SeriesBatch(a) => return all::series_batch_study(&a.out, a.rows, a.seed),
        StudyCommand::PaperClaims(a) => paper_claims(a),
        StudyCommand::SpheroidStates(a) => spheroid_states(a)?,
        _ => {
            let (out, study) = validate_study(&cmd)?;
            let known = study.files();
            (
                out,
                known,
                Box::new(move || Ok(study.run()?)) as Box<dyn FnOnce() -> _>,
            )
        }
    };
    Ok(exit(write_study(out, known, study)?))
}

fn exit(passed: bool) -> ExitCode {
    if passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn paper_claims(a: &PaperClaimsArgs) -> Prepared<'_> {
    let o = if a.out.quick {
        dynamics::PAPER_CLAIMS_QUICK
    } else {
        ReportOptions {
            diagram_n: a.diagram_n,
            bem: !a.no_bem,
        }
    };
    let run = move || Ok(dynamics::paper_claims(&o)?);
    (&a.out.out, &dynamics::PAPER_CLAIMS_FILES, Box::new(run))
}

fn spheroid_states(a: &SpheroidStatesArgs) -> Result<Prepared<'_>> {
    let o = if a.out.quick {
        dynamics::spheroid_states_quick()
    } else {
        dynamics::states_options(&a.aspects, dynamics::paper_cases(&a.cases)?)?
    };
    let n = o.cases.len() * o.aspects.len();
    a.time.check(
        &format!("spheroid states: {n} (case, aspect ratio) pairs"),
        n as f64,
        SECONDS_PER_SPHEROID_CASE,
    )?;
    let run = move || Ok(dynamics::spheroid_states(&o)?);
    Ok((&a.out.out, &dynamics::SPHEROID_STATES_FILES, Box::new(run)))
}

/// The study of `janus-validate` that `cmd` names, its arguments checked.
fn validate_study(cmd: &StudyCommand) -> Result<(&OutputFolder, Study)> {
    use StudyCommand as C;
    Ok(match cmd {
        C::Truncation(out) => (out, Study::Truncation),
        C::HardCases(out) => (out, Study::HardCases),
        C::Errata(out) => (out, Study::Errata),
        C::Speed(a) => (
            &a.out,
            Study::Speed {
                max_level: ladder_level(a.max_level, &a.memory)?,
            },
        ),
        C::Mesh(a) => (
            &a.out,
            Study::Mesh {
                max_level: ladder_level(a.max_level, &a.memory)?,
            },
        ),
        C::FlowRim(a) => (&a.out, Study::FlowRim(flow_rim_options(a))),
        C::MeshTable(a) => {
            let top = janus_mesh::sphere::MAX_SPHERE_LEVEL.min(janus_mesh::janus::MAX_RING_LEVEL);
            let max_level = level("--max-level", a.max_level, 0, top, "the finest sphere mesh")?;
            (&a.out, Study::MeshTable { max_level })
        }
        C::RefineScan(a) => {
            let why = "the local refinement's limit";
            let max_rounds = level("--max-rounds", a.max_rounds, 1, MAX_REFINE_ROUNDS, why)?;
            (&a.out, Study::RefineScan { max_rounds })
        }
        C::SeriesTables(a) => {
            let reps = if a.quick {
                200
            } else {
                janus_validate::studies::series_tables::REPS
            };
            (&a.out, Study::SeriesTables { reps })
        }
        C::LaplaceConvergence(a) => (&a.out, Study::LaplaceConvergence { quick: a.quick }),
        C::RimConvergence(a) => (&a.out, Study::RimConvergence { quick: a.quick }),
        C::Spheroid(a) => (&a.out, Study::Spheroid { quick: a.quick }),
        C::RefineSpotChecks(a) => (&a.out, Study::RefineSpotChecks { quick: a.quick }),
        C::ConcentrationLines(a) => (
            &a.out,
            Study::ConcentrationLines {
                level: 2 - u32::from(a.quick),
            },
        ),
        C::MeshBox(a) => {
            use janus_validate::studies::mesh_box::MeshBoxOptions;
            let mut opts = if a.out.quick {
                MeshBoxOptions::quick()
            } else {
                MeshBoxOptions::full()
            };
            if let Some(routes) = &a.routes {
                opts.routes = routes.iter().map(|&r| r.into()).collect();
            }
            opts.cap_flux = a.cap_flux.into();
            (&a.out.out, Study::MeshBox(opts))
        }
        C::FreeRimGrading(a) => {
            let levels = if a.quick { vec![2] } else { vec![2, 3] };
            (&a.out, Study::FreeRimGrading { levels })
        }
        C::StokesConvergence(a) => (
            &a.out.out,
            Study::StokesConvergence(stokes_convergence::StokesConvergenceOptions {
                full: a.full,
                janus_only: a.janus,
                quick: a.out.quick,
            }),
        ),
        C::JanusStokesTarget(t) => (
            &t.out,
            Study::JanusStokesTarget(janus_stokes_target::JanusTargetOptions {
                laplace_level: t.laplace_level,
                grading: t.grading,
                stokes_level: t.stokes_level,
                exact_sphere: t.geometry == "exact",
            }),
        ),
        C::SeriesBatch(_) | C::PaperClaims(_) | C::SpheroidStates(_) | C::All(_) => {
            bail!("internal: not a janus-validate study")
        }
    })
}

/// Check the folder and the files `known` before the study runs, then write every file of its output
/// (declared together, so the folder's set is swapped in whole) and print its summary; false when a
/// check of the study failed.
fn write_study(
    out: &OutputFolder,
    known: &[&str],
    study: impl FnOnce() -> Result<StudyOutput>,
) -> Result<bool> {
    let dir = out.create()?;
    dir.files(known.iter().copied())?;
    let o = study()?;
    if let Some(name) = known.iter().find(|k| !o.names().any(|n| n == **k)) {
        bail!("internal: the study wrote no {name}");
    }
    for (f, s) in dir.files(o.names())?.into_iter().zip(&o.files) {
        f.write(&s.bytes)?;
    }
    out!("{}", o.summary);
    Ok(!o.failed)
}
