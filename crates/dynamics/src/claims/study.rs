//! The two studies of this crate, each computed into a [`StudyOutput`] that `janus study` writes:
//! - [`paper_claims`] (`janus study paper-claims`): the claims report of [`super::dynamics_report`]
//!   (`report.md`, `diagram.csv` and the figures' PNGs; docs/dynamics.md "Generated report");
//! - [`spheroid_states`] (`janus study spheroid-states`): the fixed points of the paper's cases on
//!   Janus spheroids against the aspect ratio (`spheroid_states.md`: the state diagram, what moves,
//!   appears and vanishes, every fixed point; `spheroid_states.csv`: every fixed point to 15 digits
//!   with its residual; docs/spheroids.md "Trapped and orbiting states against elongation").
//!
//! Each has a quick size that runs in seconds ([`PAPER_CLAIMS_QUICK`], [`spheroid_states_quick`]); the
//! documented tables use the defaults.
//!
//! Tested by: `crates/cli/tests/commands/study.rs` (`study_all_quick_writes_every_study`,
//! `spheroid_states_refuses_unknown_cases_and_repeated_aspects`).

use super::cases::{PaperCase, PAPER_CASES};
use super::{dynamics_report, ReportOptions};
use crate::error::DynamicsError;
use crate::spheroid_states::{
    branches, spheroid_search, states_csv, states_diagram_table, states_points_table,
    states_summary, StatesOptions,
};
use janus_core::study::StudyOutput;
use janus_plot::PlotError;
use thiserror::Error;

/// Why a study of this crate failed.
#[derive(Debug, Error)]
pub enum ClaimsStudyError {
    /// The computation failed.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A figure could not be drawn.
    #[error("cannot draw {file}: {source}")]
    Plot {
        /// The figure's file name.
        file: String,
        /// Why.
        source: PlotError,
    },
    /// A case name that is not one of the paper's.
    #[error("unknown case `{name}`; the cases are {known}")]
    UnknownCase {
        /// The name given.
        name: String,
        /// The paper's case names, comma-separated.
        known: String,
    },
    /// No aspect ratio, or one listed twice.
    #[error("the aspect ratios must be distinct and at least one, got {aspects:?}")]
    Aspects {
        /// The aspect ratios given.
        aspects: Vec<f64>,
    },
}

/// The files of [`paper_claims`] known before it runs (the figures' PNGs, each with its SVG, follow
/// them).
pub const PAPER_CLAIMS_FILES: [&str; 2] = ["diagram.csv", "report.md"];

/// The quick size of [`paper_claims`]: a 5 x 5 state diagram and no BEM confirmation.
pub const PAPER_CLAIMS_QUICK: ReportOptions = ReportOptions {
    diagram_n: 5,
    bem: false,
};

/// The claims report: `diagram.csv`, `report.md`, then every figure's PNG and SVG; prints where the
/// report is.
pub fn paper_claims(opts: &ReportOptions) -> Result<StudyOutput, ClaimsStudyError> {
    let rep = dynamics_report(opts)?;
    let mut out = StudyOutput::new(format!(
        "{} claims, {} figures\n",
        rep.claims.len(),
        rep.figures.len()
    ))
    .with(PAPER_CLAIMS_FILES[0], rep.diagram_csv())
    .with(PAPER_CLAIMS_FILES[1], rep.markdown.as_str());
    for fig in &rep.figures {
        let pic = fig.render().map_err(|source| ClaimsStudyError::Plot {
            file: fig.file.clone(),
            source,
        })?;
        out = out.with(&fig.file, pic.png).with(&fig.svg_file(), pic.svg);
    }
    Ok(out)
}

/// The files of [`spheroid_states`].
pub const SPHEROID_STATES_FILES: [&str; 2] = ["spheroid_states.md", "spheroid_states.csv"];

/// The paper's cases named in `names` (all seven when `names` is empty).
pub fn paper_cases(names: &[String]) -> Result<Vec<PaperCase>, ClaimsStudyError> {
    if names.is_empty() {
        return Ok(PAPER_CASES.to_vec());
    }
    names
        .iter()
        .map(|name| {
            PAPER_CASES
                .iter()
                .find(|c| c.name == name.as_str())
                .copied()
                .ok_or_else(|| ClaimsStudyError::UnknownCase {
                    name: name.clone(),
                    known: PAPER_CASES
                        .iter()
                        .map(|c| c.name)
                        .collect::<Vec<_>>()
                        .join(", "),
                })
        })
        .collect()
}

/// The spheroid study over `aspects` (distinct, at least one) and `cases`, with the study's search
/// ([`spheroid_search`]).
pub fn states_options(
    aspects: &[f64],
    cases: Vec<PaperCase>,
) -> Result<StatesOptions, ClaimsStudyError> {
    let repeated = aspects
        .iter()
        .enumerate()
        .any(|(i, x)| aspects[..i].contains(x));
    if aspects.is_empty() || repeated {
        return Err(ClaimsStudyError::Aspects {
            aspects: aspects.to_vec(),
        });
    }
    Ok(StatesOptions {
        aspects: aspects.to_vec(),
        cases,
        search: spheroid_search(),
    })
}

/// The quick size of [`spheroid_states`]: Fig. 4a on the sphere and the prolate spheroid A = 2, with a
/// coarser search (50 radial points, an 12 x 6 orbiting-state grid).
pub fn spheroid_states_quick() -> StatesOptions {
    let mut o = StatesOptions {
        aspects: vec![1.0, 2.0],
        cases: PAPER_CASES[..1].to_vec(),
        search: spheroid_search(),
    };
    o.search.n_radial = 50;
    o.search.orbit_n_r = 12;
    o.search.orbit_n_theta = 6;
    o
}

/// The spheroid states: `spheroid_states.md` (the state diagram, the summary of what moves, appears
/// and vanishes, every fixed point) and `spheroid_states.csv`; prints the markdown.
pub fn spheroid_states(opts: &StatesOptions) -> Result<StudyOutput, ClaimsStudyError> {
    let states = crate::spheroid_states::spheroid_states(opts)?;
    let bs = branches(&states, &opts.aspects);
    let md = format!(
        "# Janus spheroid (b^2 c = 1, chi = 0): fixed points against aspect ratio A = c/b\n\n{}\n{}\n{}\n",
        states_diagram_table(&bs, &opts.aspects),
        states_summary(&bs, &opts.aspects),
        states_points_table(&bs, &opts.aspects)
    );
    Ok(StudyOutput::markdown(SPHEROID_STATES_FILES[0], md)
        .with(SPHEROID_STATES_FILES[1], states_csv(&states)))
}
