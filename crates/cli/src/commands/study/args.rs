//! The arguments of `janus study`: the output folder of every study and each study's size.

use crate::args::{MemoryLimit, OutputFolder, TimeLimit};
use anyhow::{bail, Result};
use clap::Args;
use janus_dynamics::STUDY_ASPECTS;
use janus_validate::studies::flow_rim;

/// Where a study writes: `--out DIR [--force]`.
pub type StudyArgs = OutputFolder;

/// Arguments of a study with a quick size.
#[derive(Debug, Args)]
pub struct QuickArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// The study's quick size (a smoke run: coarsest meshes, fewest repetitions; the documented tables
    /// use the default).
    #[arg(long)]
    pub quick: bool,
}

/// `speed` and `mesh` arguments.
#[derive(Debug, Args)]
pub struct LadderArgs {
    #[command(flatten)]
    pub out: StudyArgs,
    /// Finest BEM mesh level of the ladder 1..=max-level (each level halves the edge; level 4 is about
    /// 9000 DOF).
    #[arg(long, default_value_t = 3)]
    pub max_level: u32,
    #[command(flatten)]
    pub memory: MemoryLimit,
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

/// `paper-claims` arguments.
#[derive(Debug, Args)]
pub struct PaperClaimsArgs {
    #[command(flatten)]
    pub out: QuickArgs,
    /// State-diagram grid points per axis.
    #[arg(long, default_value_t = 25)]
    pub diagram_n: usize,
    /// Skip the BEM confirmation of the fixed points.
    #[arg(long)]
    pub no_bem: bool,
}

/// `spheroid-states` arguments.
#[derive(Debug, Args)]
pub struct SpheroidStatesArgs {
    #[command(flatten)]
    pub out: QuickArgs,
    /// Aspect ratios c/b of the diagram, comma-separated, each in [1/4, 4].
    #[arg(long, value_delimiter = ',', default_values_t = STUDY_ASPECTS)]
    pub aspects: Vec<f64>,
    /// The paper's cases, comma-separated (fig4a, fig4b, fig4c, fig5a, fig5b, fig5c, fig6) [default:
    /// all seven].
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<String>,
    #[command(flatten)]
    pub time: TimeLimit,
}

/// `all` arguments.
#[derive(Debug, Args)]
pub struct AllArgs {
    #[command(flatten)]
    pub out: QuickArgs,
    /// Only these studies, comma-separated (their command names).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
}

/// The study's options from `flow-rim`'s arguments.
pub(super) fn flow_rim_options(a: &FlowRimArgs) -> flow_rim::FlowRimOptions {
    use flow_rim::{FieldQuadrature, SlipSource};
    flow_rim::FlowRimOptions {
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
    }
}

/// Most refinement rounds of `refine-scan`: the local refinement's limit (`janus_mesh::refine`).
pub(super) const MAX_REFINE_ROUNDS: u32 = 12;

/// `value` of the option `name` if it lies in `lo..=hi` (`why`: what bounds it).
pub(super) fn level(name: &str, value: u32, lo: u32, hi: u32, why: &str) -> Result<u32> {
    if !(lo..=hi).contains(&value) {
        bail!("{name} must lie in {lo}..={hi} ({why}), got {value}")
    }
    Ok(value)
}

/// `--max-level` of the BEM ladders (`speed`, `mesh`): 1..=8 (the finest Janus mesh), and the finest
/// dense Laplace operator within the memory limit (its unknowns counted on the flat Janus mesh of level
/// min(level, 3), times 4 per further level).
pub(super) fn ladder_level(value: u32, memory: &MemoryLimit) -> Result<u32> {
    use janus_particle::batch::{laplace_bytes, p2_dofs};
    let why = "the finest Janus-conforming mesh";
    let value = level(
        "--max-level",
        value,
        1,
        janus_mesh::janus::MAX_RING_LEVEL,
        why,
    )?;
    let base = value.min(3);
    let dofs = p2_dofs(0.0, &janus_particle::MeshSpec::new(base))?
        .saturating_mul(1usize << (2 * (value - base)));
    let what = format!("--max-level {value} (the dense BEM matrices of about {dofs} unknowns)");
    memory.check(&what, laplace_bytes(dofs))?;
    Ok(value)
}

/// `mesh-box` arguments.
#[derive(Debug, Args)]
pub struct MeshBoxArgs {
    #[command(flatten)]
    pub out: QuickArgs,
    /// The mesh routes, comma-separated (default: eq3,resistance,full; --quick: eq3).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub routes: Option<Vec<MeshBoxRoute>>,
    /// Where the 3D mesh takes the cap flux from: `mesh` (per-cap constants in the mesh's solve) or
    /// `rim` (the rim's known singular part subtracted, the rest on the mesh); both are the 3D method
    /// alone.
    #[arg(long, value_enum, default_value = "mesh")]
    pub cap_flux: MeshBoxCapFlux,
}

/// The cap-flux source of `mesh-box` (the triangulated method alone; the meridian is not offered).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MeshBoxCapFlux {
    /// Per-cap constants solved with the singular part on the 3D mesh.
    Mesh,
    /// The rim's known singular part subtracted and added exactly, the remainder on the 3D mesh.
    Rim,
}

impl From<MeshBoxCapFlux> for janus_particle::CapFluxSource {
    fn from(c: MeshBoxCapFlux) -> Self {
        match c {
            MeshBoxCapFlux::Mesh => Self::Mesh,
            MeshBoxCapFlux::Rim => Self::Rim,
        }
    }
}

/// A 3D mesh route of `mesh-box`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MeshBoxRoute {
    /// The sphere's reciprocal-theorem formulas (paper Eq. 3) on the 3D Laplace BEM.
    Eq3,
    /// The Stokes BEM resistance route.
    Resistance,
    /// The Stokes BEM full route.
    Full,
}

impl From<MeshBoxRoute> for janus_particle::Route {
    fn from(r: MeshBoxRoute) -> Self {
        match r {
            MeshBoxRoute::Eq3 => Self::Eq3,
            MeshBoxRoute::Resistance => Self::Resistance,
            MeshBoxRoute::Full => Self::Full,
        }
    }
}
