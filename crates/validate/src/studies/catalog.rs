//! Every study of this crate behind one call: [`Study`] names a study with its size, [`Study::files`]
//! the files it writes (known before it runs, so the output folder is checked first) and
//! [`Study::run`] computes it into a [`StudyOutput`] (CSV, markdown, PNG bytes and the printed
//! summary). [`Study::quick`] is each study at its quick size (seconds instead of minutes: the
//! coarsest meshes, fewest rounds, fewest timing repetitions), the size `janus study all --quick`
//! runs; the documented tables use the default sizes.
//!
//! Tested by: `crates/cli/tests/commands/study.rs` (`study_all_quick_writes_every_study`: every quick
//! study writes its files and passes its checks).

use super::{
    concentration_lines, errata, flow_rim, free_rim_grading, hard_cases, janus_stokes_target,
    laplace_convergence, mesh, mesh_box, mesh_table, refine_scan, refine_spot_checks,
    rim_convergence, sections, series_tables, speed, spheroid, stokes_convergence, truncation,
};
use crate::{report, Verdict};
use janus_core::study::StudyOutput;
use thiserror::Error;

/// A study failed: which one and why.
#[derive(Debug, Error)]
#[error("study {study}: {source}")]
pub struct StudyError {
    /// The study's command name.
    pub study: &'static str,
    /// What failed.
    pub source: Box<dyn std::error::Error + Send + Sync>,
}

/// One study of this crate at one size.
#[derive(Debug, Clone, PartialEq)]
pub enum Study {
    /// Error against number of terms of every series (docs/validation.md, docs/series.md).
    Truncation,
    /// The hard cases of the series against the reference quadrature (docs/validation.md).
    HardCases,
    /// Speed against error, series and BEM, up to this mesh level (docs/validation.md).
    Speed {
        /// Finest BEM mesh level.
        max_level: u32,
    },
    /// Mesh convergence of the BEM against the series, up to this level (docs/validation.md).
    Mesh {
        /// Finest BEM mesh level.
        max_level: u32,
    },
    /// The free-space flow near the rim (docs/fields.md).
    FlowRim(flow_rim::FlowRimOptions),
    /// Area, volume and element quality of the meshes, levels 0..=max_level (docs/mesh.md).
    MeshTable {
        /// Finest level of the tables.
        max_level: u32,
    },
    /// Local refinement over a sweep, rounds 1..=max_rounds (docs/mesh.md).
    RefineScan {
        /// Most refinement rounds.
        max_rounds: u32,
    },
    /// Speed against achieved error of the series, `reps` calls per row (docs/series.md).
    SeriesTables {
        /// Timed calls per row.
        reps: usize,
    },
    /// The errata evidence (docs/errata.md).
    Errata,
    /// Convergence of the Laplace BEM (docs/bem-laplace.md).
    LaplaceConvergence {
        /// The coarsest mesh of every table only.
        quick: bool,
    },
    /// The rim singularity and the axisymmetric method (docs/bem-laplace.md).
    RimConvergence {
        /// The 3D BEM one level coarser, fewer panel variants.
        quick: bool,
    },
    /// The Janus spheroid's BEM against its references (docs/spheroids.md).
    Spheroid {
        /// Fewer aspect ratios and balances.
        quick: bool,
    },
    /// Convergence of the Stokes BEM (docs/bem-stokes.md).
    StokesConvergence(stokes_convergence::StokesConvergenceOptions),
    /// The Janus target of the Stokes resistance route (docs/bem-stokes.md).
    JanusStokesTarget(janus_stokes_target::JanusTargetOptions),
    /// The rim grading of the free chi = 0.3 particle on the 3D mesh (docs/bem-laplace.md).
    FreeRimGrading {
        /// The ring levels of the rows.
        levels: Vec<u32>,
    },
    /// The concentration on lines approaching the surface against the series (docs/fields.md).
    ConcentrationLines {
        /// The ring level of the Laplace mesh.
        level: u32,
    },
    /// The 3D mesh routes alone on a random box against the axisymmetric route (docs/bem-laplace.md).
    MeshBox(mesh_box::MeshBoxOptions),
    /// Local refinement at and near the rim outside the sweep (docs/mesh.md).
    RefineSpotChecks {
        /// The coarser base level and fewest rounds of each group only.
        quick: bool,
    },
}

fn fail<E: std::error::Error + Send + Sync + 'static>(
    study: &'static str,
) -> impl Fn(E) -> StudyError {
    move |e| StudyError {
        study,
        source: Box::new(e),
    }
}

impl Study {
    /// Every study at its quick size, with its command name.
    pub fn quick() -> Vec<(&'static str, Study)> {
        vec![
            ("truncation", Study::Truncation),
            ("hard-cases", Study::HardCases),
            ("speed", Study::Speed { max_level: 1 }),
            ("mesh", Study::Mesh { max_level: 1 }),
            (
                "flow-rim",
                Study::FlowRim(flow_rim::FlowRimOptions {
                    laplace_level: 1,
                    stokes_level: Some(1),
                    ..flow_rim::FlowRimOptions::default()
                }),
            ),
            ("mesh-table", Study::MeshTable { max_level: 2 }),
            ("refine-scan", Study::RefineScan { max_rounds: 1 }),
            ("series-tables", Study::SeriesTables { reps: 200 }),
            ("errata", Study::Errata),
            (
                "laplace-convergence",
                Study::LaplaceConvergence { quick: true },
            ),
            ("rim-convergence", Study::RimConvergence { quick: true }),
            ("spheroid", Study::Spheroid { quick: true }),
            (
                "stokes-convergence",
                Study::StokesConvergence(stokes_convergence::StokesConvergenceOptions {
                    full: false,
                    janus_only: false,
                    quick: true,
                }),
            ),
            (
                "janus-stokes-target",
                Study::JanusStokesTarget(janus_stokes_target::JanusTargetOptions {
                    laplace_level: 1,
                    grading: 2.0,
                    stokes_level: 1,
                    exact_sphere: true,
                }),
            ),
            (
                "free-rim-grading",
                Study::FreeRimGrading { levels: vec![2] },
            ),
            (
                "refine-spot-checks",
                Study::RefineSpotChecks { quick: true },
            ),
            (
                "concentration-lines",
                Study::ConcentrationLines { level: 1 },
            ),
            (
                "mesh-box",
                Study::MeshBox(mesh_box::MeshBoxOptions::quick()),
            ),
        ]
    }

    /// Every study at the size of the documented tables, with its command name.
    pub fn documented() -> Vec<(&'static str, Study)> {
        vec![
            ("truncation", Study::Truncation),
            ("hard-cases", Study::HardCases),
            ("speed", Study::Speed { max_level: 3 }),
            ("mesh", Study::Mesh { max_level: 3 }),
            (
                "flow-rim",
                Study::FlowRim(flow_rim::FlowRimOptions::default()),
            ),
            ("mesh-table", Study::MeshTable { max_level: 6 }),
            ("refine-scan", Study::RefineScan { max_rounds: 8 }),
            (
                "series-tables",
                Study::SeriesTables {
                    reps: series_tables::REPS,
                },
            ),
            ("errata", Study::Errata),
            (
                "laplace-convergence",
                Study::LaplaceConvergence { quick: false },
            ),
            ("rim-convergence", Study::RimConvergence { quick: false }),
            ("spheroid", Study::Spheroid { quick: false }),
            (
                "stokes-convergence",
                Study::StokesConvergence(stokes_convergence::StokesConvergenceOptions {
                    full: true,
                    janus_only: false,
                    quick: false,
                }),
            ),
            (
                "janus-stokes-target",
                Study::JanusStokesTarget(janus_stokes_target::JanusTargetOptions {
                    laplace_level: 3,
                    grading: 2.0,
                    stokes_level: 2,
                    exact_sphere: true,
                }),
            ),
            (
                "free-rim-grading",
                Study::FreeRimGrading { levels: vec![2, 3] },
            ),
            (
                "refine-spot-checks",
                Study::RefineSpotChecks { quick: false },
            ),
            (
                "concentration-lines",
                Study::ConcentrationLines { level: 2 },
            ),
            ("mesh-box", Study::MeshBox(mesh_box::MeshBoxOptions::full())),
        ]
    }

    /// The command name.
    pub fn name(&self) -> &'static str {
        match self {
            Study::Truncation => "truncation",
            Study::HardCases => "hard-cases",
            Study::Speed { .. } => "speed",
            Study::Mesh { .. } => "mesh",
            Study::FlowRim(_) => "flow-rim",
            Study::MeshTable { .. } => "mesh-table",
            Study::RefineScan { .. } => "refine-scan",
            Study::SeriesTables { .. } => "series-tables",
            Study::Errata => "errata",
            Study::LaplaceConvergence { .. } => "laplace-convergence",
            Study::RimConvergence { .. } => "rim-convergence",
            Study::Spheroid { .. } => "spheroid",
            Study::StokesConvergence(_) => "stokes-convergence",
            Study::JanusStokesTarget(_) => "janus-stokes-target",
            Study::FreeRimGrading { .. } => "free-rim-grading",
            Study::RefineSpotChecks { .. } => "refine-spot-checks",
            Study::ConcentrationLines { .. } => "concentration-lines",
            Study::MeshBox(_) => "mesh-box",
        }
    }

    /// The files the study writes, in order.
    pub fn files(&self) -> &'static [&'static str] {
        match self {
            Study::Truncation => &[
                "truncation.csv",
                "truncation.md",
                "truncation.png",
                "truncation.svg",
            ],
            Study::HardCases => &["hard_cases.csv", "hard_cases.txt"],
            Study::Speed { .. } => &["speed.csv", "speed.md", "speed.png", "speed.svg"],
            Study::Mesh { .. } => &["mesh.csv", "mesh.md", "mesh.png", "mesh.svg"],
            Study::FlowRim(_) => &["flow_rim.csv", "flow_rim.md"],
            Study::MeshTable { .. } => &["mesh_table.md"],
            Study::RefineScan { .. } => &["refine_scan.md"],
            Study::SeriesTables { .. } => &["series_tables.md"],
            Study::Errata => &["errata.md"],
            Study::LaplaceConvergence { .. } => &["laplace_convergence.md"],
            Study::RimConvergence { .. } => &["rim_convergence.csv", "rim_convergence.md"],
            Study::Spheroid { .. } => &["spheroid.md"],
            Study::StokesConvergence(_) => &["stokes_convergence.md"],
            Study::JanusStokesTarget(_) => &["janus_stokes_target.md"],
            Study::FreeRimGrading { .. } => &["free_rim_grading.md"],
            Study::RefineSpotChecks { .. } => &["refine_spot_checks.md"],
            Study::ConcentrationLines { .. } => &["concentration_lines.md"],
            Study::MeshBox(_) => &["mesh_box.csv", "mesh_box.md"],
        }
    }

    /// Compute the study; its files are [`Study::files`], in that order.
    pub fn run(&self) -> Result<StudyOutput, StudyError> {
        let name = self.name();
        let files = self.files();
        let md = |md: String| StudyOutput::markdown(files[0], md);
        let plot = |figs: &[janus_plot::Figure], cols: usize, w: u32, h: u32| {
            janus_plot::render_panels(figs, cols, w, h).map_err(fail(name))
        };
        let plotted = |csv: String, text: String, pic: janus_plot::Picture| {
            StudyOutput::new(text.clone())
                .with(files[0], csv)
                .with(files[1], text)
                .with(files[2], pic.png)
                .with(files[3], pic.svg)
        };
        Ok(match self {
            Study::Truncation => {
                let c = truncation::run().map_err(fail(name))?;
                let png = plot(&truncation::figures(&c), 3, 560, 420)?;
                plotted(truncation::csv(&c), truncation::markdown(&c), png)
            }
            Study::Speed { max_level } => {
                let (ladders, b_time) = speed::run(*max_level).map_err(fail(name))?;
                let png = plot(&speed::figures(&ladders), 2, 640, 480)?;
                plotted(speed::csv(&ladders), speed::markdown(&ladders, b_time), png)
            }
            Study::Mesh { max_level } => {
                let rows = mesh::run(*max_level).map_err(fail(name))?;
                let png = plot(&mesh::figures(&rows), 2, 640, 480)?;
                plotted(mesh::csv(&rows), mesh::markdown(&rows), png)
            }
            Study::FlowRim(o) => {
                let r = flow_rim::run(o).map_err(fail(name))?;
                let text = flow_rim::markdown(&r);
                StudyOutput::new(text.clone())
                    .with(files[0], flow_rim::csv(&r))
                    .with(files[1], text)
            }
            Study::MeshTable { max_level } => md(sections::markdown(
                &mesh_table::run(*max_level).map_err(fail(name))?,
            )),
            Study::RefineScan { max_rounds } => {
                let scan = refine_scan::run(*max_rounds).map_err(fail(name))?;
                md(format!(
                    "{}\n{}",
                    sections::markdown(&refine_scan::sections(&scan)),
                    refine_scan::worst_cases(&scan)
                ))
            }
            Study::SeriesTables { reps } => md(sections::markdown(
                &series_tables::run(*reps).map_err(fail(name))?,
            )),
            Study::Errata => {
                let (tables, check) = errata::run().map_err(fail(name))?;
                md(format!("{}{check}", sections::markdown(&tables)))
            }
            Study::LaplaceConvergence { quick } => md(sections::markdown(
                &laplace_convergence::run(*quick).map_err(fail(name))?,
            )),
            Study::RimConvergence { quick } => {
                let r =
                    rim_convergence::run(&rim_convergence::RimConvergenceOptions { quick: *quick })
                        .map_err(fail(name))?;
                let text = sections::markdown(&r.sections);
                StudyOutput::new(text.clone())
                    .with(files[0], r.csv)
                    .with(files[1], text)
            }
            Study::Spheroid { quick } => md(sections::markdown(
                &spheroid::run(&spheroid::SpheroidStudyOptions { quick: *quick })
                    .map_err(fail(name))?,
            )),
            Study::StokesConvergence(o) => {
                let (title, tables) = stokes_convergence::run(o).map_err(fail(name))?;
                md(format!("{title}\n{}", sections::markdown(&tables)))
            }
            Study::JanusStokesTarget(o) => {
                let (table, summary) = janus_stokes_target::run(o).map_err(fail(name))?;
                md(format!("{}\n{summary}\n", sections::markdown(&[table])))
            }
            Study::FreeRimGrading { levels } => md(sections::markdown(
                &free_rim_grading::run(levels).map_err(fail(name))?,
            )),
            Study::RefineSpotChecks { quick } => md(sections::markdown(
                &refine_spot_checks::run(*quick).map_err(fail(name))?,
            )),
            Study::ConcentrationLines { level } => md(sections::markdown(
                &concentration_lines::run(*level).map_err(fail(name))?,
            )),
            Study::MeshBox(opts) => {
                mesh_box::output(opts, &mesh_box::run(opts).map_err(fail(name))?)
            }
            Study::HardCases => hard_cases_output(files),
        })
    }
}

/// The hard cases: the table of those that ran, an error line for each that did not; failed when a
/// case disagrees with the reference or a series velocity is not finite.
fn hard_cases_output(files: &[&str]) -> StudyOutput {
    let mut ok = Vec::new();
    let mut text = String::new();
    for r in hard_cases::run() {
        match r {
            Ok(r) => ok.push(r),
            Err(e) => text.push_str(&format!("error: {e}\n")),
        }
    }
    text.push_str(&report::text_table(&ok));
    let failed = ok.iter().any(|r| {
        let v = &r.series.velocity;
        r.verdict == Verdict::Disagree
            || !(v.u_r.is_finite() && v.u_phi.is_finite() && v.omega_z.is_finite())
    });
    let mut out = StudyOutput::new(text.clone())
        .with(files[0], report::csv(&ok))
        .with(files[1], text);
    out.failed = failed;
    out
}
