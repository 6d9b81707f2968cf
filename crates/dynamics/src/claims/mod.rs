//! The paper's claims about the dynamics, checked: each claim a [`Claim`] record (the statement, the
//! paper's value, ours, a [`Verdict`]) computed by the functions of the submodules, and the report of
//! `janus study paper-claims` ([`dynamics_report`]) that collects them with their evidence.
//!
//! - [`cases`]: the fixed points and portraits of the paper's seven cases (Figs. 4-6, chi = 0) and the
//!   claims about each (Figs. 4a-c, 5a-c, 6);
//! - [`fig6`]: whether Fig. 6's "continuum of orbiting states" exists: the nullcline U_R = 0 and the
//!   orbiting branch as beta varies (and Fig. 7b's orbit on it);
//! - [`si`]: the SI's trends of stationary and orbiting states against alpha (Figs. S2, S3);
//! - [`orders`]: the observed orders of the integrators (Euler 1, Dormand-Prince 5);
//! - [`fig3`]: the claims read off the (alpha, beta) state diagram (Fig. 3 a, c);
//! - [`bem_confirmation`]: every fixed point of the paper's cases re-evaluated with the Laplace BEM.
//!
//! Fixed points follow [`crate::fixed_points`] (F = (dR/dt, dTheta/dt) = (U_R, Omega_z - U_phi / R),
//! paper Eq. 1), velocities the series of Eq. 7 with the default options (tolerance 1e-12). Angles are
//! reported as Theta / pi, lengths in the particle radius a, velocities in U0.
//!
//! Tested by: `crates/dynamics/tests/claims/mod.rs` (`claims_table_prints_the_verdict_words`;
//! `paper_cases_are_zeros_of_the_converged_series`: F = 0 at the fixed points).

pub mod bem_confirmation;
pub mod cases;
pub mod fig3;
pub mod fig6;
pub mod orders;
pub mod si;
pub mod study;

use crate::diagram::{diagram_csv, state_diagram, DiagramCell, DiagramOptions};
use crate::error::DynamicsError;
use crate::figures;
use janus_core::MarkdownTable;
use janus_plot::{Figure, Picture, PlotError};
use serde::Serialize;

/// How a claim of the paper fares against our computation (the suite's one [`janus_core::Verdict`]):
/// `Agree` (our computation confirms it), `Disagree` (it refutes it), `Partial`, `Unresolved`; the
/// report prints [`Verdict::label`].
pub use janus_core::Verdict;

/// One claim of the paper with our evidence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// Where the paper says it and what it says.
    pub claim: String,
    /// The paper's value or statement.
    pub paper: String,
    /// Our value, as the report prints it.
    pub ours: String,
    /// The largest residual |F| (U0 / a units) of the fixed points our value rests on, when it rests on
    /// computed fixed points; `None` for trends and counts.
    pub uncertainty: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
    /// The verdict cell when it says more than [`Verdict::label`] (it then starts with the label,
    /// except for [`Verdict::Unresolved`], where it says where to look).
    pub note: Option<&'static str>,
}

impl Claim {
    /// The verdict as the report prints it: the note if there is one, else the label.
    pub fn verdict_text(&self) -> &'static str {
        self.note.unwrap_or(self.verdict.label())
    }
}

/// The claims as a Markdown table (claim, paper, ours, verdict).
pub fn claims_table(claims: &[Claim]) -> MarkdownTable {
    let mut t = MarkdownTable::new(["claim", "paper", "ours", "verdict"]);
    for c in claims {
        t.row([
            c.claim.as_str(),
            c.paper.as_str(),
            c.ours.as_str(),
            c.verdict_text(),
        ]);
    }
    t
}

/// The largest residual of a set of fixed points (`None` if there are none).
pub(crate) fn max_residual(pts: &[crate::fixed_points::FixedPoint]) -> Option<f64> {
    pts.iter()
        .map(|p| p.residual[0].abs().max(p.residual[1].abs()))
        .reduce(f64::max)
}

/// The panels of a report figure and their layout (PNG and SVG).
#[derive(Debug, Clone)]
pub enum Panels {
    /// One panel of this size in pixels ([`janus_plot::render_png`]).
    One {
        /// The panel.
        figure: Figure,
        /// Width.
        width: u32,
        /// Height.
        height: u32,
    },
    /// Panels on a grid ([`janus_plot::render_panels_png`]).
    Grid {
        /// The panels, row by row.
        figures: Vec<Figure>,
        /// Panels per row.
        columns: usize,
        /// Width of one panel.
        panel_width: u32,
        /// Height of one panel.
        panel_height: u32,
    },
}

/// A figure of the report: its file name and its panels.
#[derive(Debug, Clone)]
pub struct ReportFigure {
    /// File name, relative to the report's directory (`fig4a_portrait.png`, ...).
    pub file: String,
    /// The panels.
    pub panels: Panels,
}

impl ReportFigure {
    /// One panel of `width` x `height` pixels.
    pub fn one(file: impl Into<String>, figure: Figure, width: u32, height: u32) -> Self {
        Self {
            file: file.into(),
            panels: Panels::One {
                figure,
                width,
                height,
            },
        }
    }

    /// `figures` on a grid of `columns`, each panel `panel_width` x `panel_height` pixels.
    pub fn grid(
        file: impl Into<String>,
        figures: Vec<Figure>,
        columns: usize,
        panel_width: u32,
        panel_height: u32,
    ) -> Self {
        Self {
            file: file.into(),
            panels: Panels::Grid {
                figures,
                columns,
                panel_width,
                panel_height,
            },
        }
    }

    /// The PNG bytes and the SVG document, one drawing.
    pub fn render(&self) -> Result<Picture, PlotError> {
        match &self.panels {
            Panels::One {
                figure,
                width,
                height,
            } => janus_plot::render(figure, *width, *height),
            Panels::Grid {
                figures,
                columns,
                panel_width,
                panel_height,
            } => janus_plot::render_panels(figures, *columns, *panel_width, *panel_height),
        }
    }

    /// The SVG's file name: [`ReportFigure::file`] with the extension `svg`.
    pub fn svg_file(&self) -> String {
        let stem = self.file.strip_suffix(".png").unwrap_or(&self.file);
        format!("{stem}.svg")
    }
}

/// Options of [`dynamics_report`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReportOptions {
    /// Grid points per axis of the state diagram (Fig. 3) over alpha, beta in [-20, 20].
    pub diagram_n: usize,
    /// Confirm every fixed point of the paper's cases with the BEM.
    pub bem: bool,
}

impl Default for ReportOptions {
    fn default() -> Self {
        Self {
            diagram_n: 25,
            bem: true,
        }
    }
}

/// Everything `janus study paper-claims` writes.
#[derive(Debug, Clone)]
pub struct DynamicsReport {
    /// The claims, in the report's order.
    pub claims: Vec<Claim>,
    /// The figures, in the order they are made.
    pub figures: Vec<ReportFigure>,
    /// The state diagram's cells (`diagram.csv`).
    pub diagram: Vec<DiagramCell>,
    /// `report.md`: the claims table, then the evidence sections.
    pub markdown: String,
}

impl DynamicsReport {
    /// `diagram.csv` ([`diagram_csv`]).
    pub fn diagram_csv(&self) -> String {
        diagram_csv(&self.diagram)
    }
}

/// Compute every claim and its evidence: the paper's cases with portraits, the BEM confirmation (if
/// asked), Fig. 6 / 7b, the SI trends, the integrators' orders and the state diagram.
pub fn dynamics_report(opts: &ReportOptions) -> Result<DynamicsReport, DynamicsError> {
    let mut md = String::new();
    let mut claims = Vec::new();
    let mut figs = Vec::new();

    // Figs. 4-6: fixed points and portraits.
    let studies = cases::PAPER_CASES
        .iter()
        .map(cases::study_case)
        .collect::<Result<Vec<_>, _>>()?;
    md.push_str(&cases::cases_markdown(&studies));
    for s in &studies {
        figs.extend(cases::case_figures(s));
    }
    if opts.bem {
        let found: Vec<_> = studies
            .iter()
            .map(|s| (s.case, s.points.as_slice()))
            .collect();
        let conf = bem_confirmation::confirm_cases(&found, bem_confirmation::REPORT_LEVELS)?;
        md.push_str(&conf.markdown());
    }
    claims.extend(cases::case_claims(&studies));

    // Fig. 6 and Fig. 7b.
    let nullcline = fig6::fig6_nullcline()?;
    let scan = fig6::orbit_branch_scan()?;
    md.push_str(&fig6::fig6_markdown(&nullcline, &scan));
    claims.push(fig6::fig7b_claim(cases::points_of(&studies, "fig6"), &scan));

    // SI trends.
    md.push_str("## SI: fixed points against alpha\n\n");
    let st = si::stationary_trend()?;
    figs.push(ReportFigure::one(
        "si_stationary.png",
        figures::si_stationary_figure(&st.series),
        900,
        650,
    ));
    md.push_str("![stationary R vs alpha](si_stationary.png)\n\n");
    claims.extend(si::stationary_claims(&st));
    let orb = si::orbit_trend()?;
    figs.push(ReportFigure::grid(
        "si_orbiting.png",
        figures::si_orbiting_figures(&orb.radius, &orb.theta).to_vec(),
        2,
        600,
        480,
    ));
    md.push_str("![orbiting vs alpha](si_orbiting.png)\n\n");
    claims.push(si::orbit_claim(&orb));

    // Convergence orders.
    md.push_str(&orders::orders_markdown(&orders::integrator_orders()?));

    // State diagram.
    let n = opts.diagram_n;
    let cells = state_diagram(&DiagramOptions::uniform(
        0.0,
        1.0,
        (-20.0, 20.0),
        (-20.0, 20.0),
        n,
        (1.01, 100.0),
    )?)?;
    let mut panels = figures::diagram_figures(&cells, n, "Fig. 3");
    for f in &mut panels {
        f.x.range = Some((-21.0, 21.0));
        f.y.range = Some((-21.0, 21.0));
    }
    figs.push(ReportFigure::grid("diagram.png", panels, 3, 560, 520));
    claims.push(fig3::fig3c_claim(&cells, n));
    claims.push(fig3::fig3a_claim(&cells));

    // Assemble.
    let mut out = String::from(
        "# Dynamics report (generated by `janus study paper-claims`)\n\n## Claims\n\n",
    );
    out.push_str(&claims_table(&claims).to_string());
    out.push('\n');
    out.push_str(&md);
    out.push_str("## State diagram (Fig. 3)\n\n![state diagram](diagram.png)\n");
    Ok(DynamicsReport {
        claims,
        figures: figs,
        diagram: cells,
        markdown: out,
    })
}
