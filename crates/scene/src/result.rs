//! What a scene run produces: the velocities by every route, the grid and points fields with each
//! point's status, the surface fields, the checks against the series and the exact squirmer field,
//! the unknowns and the stage timings ([`crate::compute::run`] fills them, [`crate::output`] writes
//! them).
//!
//! Tested by: `crates/scene/tests/` (every test reads a [`SceneResult`]).

use crate::scene::{GridSpec, PointsSpec, Scene};
use crate::surface::SurfaceField;
use janus_core::PlanarVelocity;

/// Where an evaluation point lies; output files write [`PointStatus::code`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointStatus {
    /// In the fluid (code 0).
    Fluid,
    /// Inside (or on) the particle (code 1).
    Inside,
    /// At the singularity (code 2).
    AtSingularity,
}

impl PointStatus {
    /// The number output files write: 0 fluid, 1 inside, 2 at the singularity.
    pub fn code(self) -> u8 {
        match self {
            PointStatus::Fluid => 0,
            PointStatus::Inside => 1,
            PointStatus::AtSingularity => 2,
        }
    }
}

/// Writes [`PointStatus::code`].
impl std::fmt::Display for PointStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.code())
    }
}

/// The velocities by every route the scene computed.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityReport {
    /// The series (Eq. 7).
    pub series: PlanarVelocity,
    /// Bound on the series' absolute error.
    pub series_err_bound: f64,
    /// The Laplace BEM with Eq. 3, if the Laplace problem was solved.
    pub bem_eq3: Option<PlanarVelocity>,
    /// The Stokes BEM by-parts (resistance) route, if the flow was requested.
    pub stokes_by_parts: Option<PlanarVelocity>,
    /// The Stokes BEM full route on the L2-projected slip before the rigid-mode correction (a
    /// diagnostic of the recovered slip near the rim), if the flow was requested.
    pub stokes_full_uncorrected: Option<PlanarVelocity>,
    /// The Stokes BEM full route after the correction (the velocity the flow field carries), if the flow
    /// was requested.
    pub stokes_full: Option<PlanarVelocity>,
}

/// Fields on the grid (row-major: index `j * nx + i`, `j` along y).
#[derive(Debug, Clone, PartialEq)]
pub struct GridField {
    /// The grid.
    pub spec: GridSpec,
    /// Status per point.
    pub status: Vec<PointStatus>,
    /// BEM concentration `(C - C_inf) / C0` (NaN where masked or not requested).
    pub c: Option<Vec<f64>>,
    /// Series concentration (Eq. A9), if the check was requested.
    pub c_series: Option<Vec<f64>>,
    /// Flow `(u_R, u_phi, u_z)` in units of `U0` in the scene's frame (NaN where masked).
    pub u: Option<Vec<[f64; 3]>>,
}

/// Fields at the scene's points (in the order of the points file).
#[derive(Debug, Clone, PartialEq)]
pub struct PointsField {
    /// The points and what was asked.
    pub spec: PointsSpec,
    /// Status per point.
    pub status: Vec<PointStatus>,
    /// BEM concentration (NaN where masked), if requested.
    pub c: Option<Vec<f64>>,
    /// Series concentration (Eq. A9), if the check was requested.
    pub c_series: Option<Vec<f64>>,
    /// Flow `(u_x, u_y, u_z)` (global frame, units `U0`) in the requested frame (NaN where masked).
    pub u: Option<Vec<[f64; 3]>>,
}

/// Wall-clock seconds of each stage (0 for stages not run).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Laplace mesh, assembly and factorization.
    pub laplace_setup_s: f64,
    /// Laplace solve for the singularity.
    pub laplace_solve_s: f64,
    /// Stokes mesh, assembly, factorization and rigid modes.
    pub stokes_setup_s: f64,
    /// Stokes full solve for the slip.
    pub stokes_solve_s: f64,
    /// Concentration on the grid (BEM).
    pub concentration_s: f64,
    /// Concentration on the grid (series check).
    pub series_s: f64,
    /// Flow on the grid.
    pub flow_s: f64,
}

impl StageTimes {
    /// Seconds spent in solves (set-up included).
    pub fn solve_total(&self) -> f64 {
        self.laplace_setup_s + self.laplace_solve_s + self.stokes_setup_s + self.stokes_solve_s
    }
    /// Seconds spent evaluating fields on the grid (BEM only; the series check apart).
    pub fn field_total(&self) -> f64 {
        self.concentration_s + self.flow_s
    }
}

/// Deviation of the BEM concentration from the series over the fluid points of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesDeviation {
    /// max |C_bem - C_series|.
    pub max_abs: f64,
    /// max |C_bem - C_series| over points with `r_p <= 1.2`.
    pub max_abs_near: f64,
    /// max |C_series| over the compared points (scale).
    pub max_series: f64,
    /// Points compared.
    pub points: usize,
}

/// Deviation of the BEM flow (lab frame) from the exact squirmer field of the series slip, free space
/// only, relative to the largest exact speed at r >= 1.2 on the grid.
/// Points with r < 1.02 are not compared (the 500-mode sum is not converged there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowDeviation {
    /// max |u - u_exact| / max |u_exact| over points with r >= 1.2 farther than 0.15 from the rim.
    pub far: f64,
    /// The same over 1.02 <= r < 1.2, farther than 0.15 from the rim.
    pub near: f64,
    /// The same within 0.15 of the rim (r >= 1.02).
    pub rim: f64,
    /// The scale: max |u_exact| over grid points with r >= 1.2.
    pub scale: f64,
}

/// Everything a scene produced.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneResult {
    /// The scene.
    pub scene: Scene,
    /// The velocities (always: the series one is cheap and draws the direction-of-motion arrow).
    pub velocities: VelocityReport,
    /// The grid fields, if requested.
    pub grid: Option<GridField>,
    /// The fields at the scene's points, if requested.
    pub points: Option<PointsField>,
    /// The particle's surface fields, if requested.
    pub surface: Option<SurfaceField>,
    /// The BEM concentration's deviation from the series on the grid, if checked.
    pub deviation: Option<SeriesDeviation>,
    /// The same over the scene's points, if checked.
    pub points_deviation: Option<SeriesDeviation>,
    /// The BEM flow's deviation from the exact squirmer field (free space with flow and the check on).
    pub flow_deviation: Option<FlowDeviation>,
    /// Laplace and Stokes degrees of freedom (0 when not built).
    pub dofs: (usize, usize),
    /// Stage timings.
    pub times: StageTimes,
}
