//! The scene file: TOML, every table and key documented in `docs/fields.md`, unknown keys rejected.
//!
//! ```toml
//! [particle]
//! chi = 0.0            # Janus balance, (-1, 1)
//! beta = -2.0          # mobility ratio b_a / b_e
//! u0 = 1.0             # velocity unit (may be negative)
//! theta_over_pi = 0.5  # orientation Theta / pi (or `theta` in radians; not both)
//! mesh_level = 2       # Laplace mesh level (1..=4)
//! stokes_level = 1     # Stokes mesh level (1..=3), only used for the flow
//!
//! [singularity]        # omit for free space
//! alpha = -10.0
//! r = 3.86             # R / a > 1
//!
//! [outputs]
//! velocities = true
//!
//! [outputs.grid]       # a plane grid in the plane of motion (R-hat, phi-hat) through the centre
//! x = [-4.0, 4.0]      # along R-hat, particle centre at 0 (the singularity sits at x = -R)
//! y = [-4.0, 4.0]      # along phi-hat
//! nx = 200
//! ny = 200
//! concentration = true
//! flow = true
//! frame = "lab"        # or "co-moving"
//! flow_style = "arrows" # or "streamlines"
//! ```

use crate::error::SceneError;
use serde::Deserialize;
use std::f64::consts::PI;
use toml::Spanned;

/// How the figure draws the flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FlowStyle {
    /// Arrows on a coarse sub-grid (length ~ sqrt |u|).
    #[default]
    Arrows,
    /// Streamlines of the in-plane flow (evenly seeded, direction arrows at their middles).
    Streamlines,
}

/// The frame the flow is reported in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FlowFrame {
    /// The fluid at rest at infinity.
    #[default]
    Lab,
    /// The particle at rest: `u - (U + Omega x r)`.
    CoMoving,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParticle {
    chi: Spanned<f64>,
    beta: Spanned<f64>,
    #[serde(default)]
    u0: Option<Spanned<f64>>,
    #[serde(default)]
    theta: Option<Spanned<f64>>,
    #[serde(default)]
    theta_over_pi: Option<Spanned<f64>>,
    #[serde(default)]
    mesh_level: Option<Spanned<i64>>,
    #[serde(default)]
    stokes_level: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSingularity {
    alpha: Spanned<f64>,
    r: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrid {
    x: Spanned<[f64; 2]>,
    y: Spanned<[f64; 2]>,
    nx: Spanned<i64>,
    ny: Spanned<i64>,
    #[serde(default)]
    concentration: Option<bool>,
    #[serde(default)]
    flow: Option<bool>,
    #[serde(default)]
    frame: Option<FlowFrame>,
    #[serde(default)]
    series_check: Option<bool>,
    #[serde(default)]
    flow_style: Option<FlowStyle>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutputs {
    #[serde(default)]
    velocities: Option<bool>,
    #[serde(default)]
    grid: Option<RawGrid>,
    #[serde(default)]
    free_space_panel: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    #[serde(default)]
    title: Option<String>,
    particle: RawParticle,
    #[serde(default)]
    singularity: Option<RawSingularity>,
    outputs: RawOutputs,
}

/// The particle.
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleSpec {
    /// Janus balance chi in (-1, 1).
    pub chi: f64,
    /// Mobility ratio beta = b_a / b_e.
    pub beta: f64,
    /// Velocity unit U0 (non-zero).
    pub u0: f64,
    /// Orientation Theta (radians): d-hat = cos Theta R-hat + sin Theta phi-hat.
    pub theta: f64,
    /// Laplace mesh level.
    pub mesh_level: u32,
    /// Stokes mesh level (flow only).
    pub stokes_level: u32,
}

/// The point singularity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularitySpec {
    /// Strength alpha (the paper's alpha-tilde).
    pub alpha: f64,
    /// Distance R / a > 1 from the particle centre.
    pub r: f64,
}

/// A plane grid in the plane of motion.
#[derive(Debug, Clone, PartialEq)]
pub struct GridSpec {
    /// x range (along R-hat, particle centre at 0).
    pub x: [f64; 2],
    /// y range (along phi-hat).
    pub y: [f64; 2],
    /// Points along x (>= 2).
    pub nx: usize,
    /// Points along y (>= 2).
    pub ny: usize,
    /// Evaluate the concentration.
    pub concentration: bool,
    /// Evaluate the flow.
    pub flow: bool,
    /// Frame of the flow.
    pub frame: FlowFrame,
    /// Also evaluate the series (Eq. A9) at every grid point and report the BEM's deviation.
    pub series_check: bool,
    /// How the figure draws the flow.
    pub flow_style: FlowStyle,
}

impl GridSpec {
    /// The grid point `(i, j)` (x index, y index).
    pub fn point(&self, i: usize, j: usize) -> (f64, f64) {
        let fx = i as f64 / (self.nx - 1) as f64;
        let fy = j as f64 / (self.ny - 1) as f64;
        (
            self.x[0] + fx * (self.x[1] - self.x[0]),
            self.y[0] + fy * (self.y[1] - self.y[0]),
        )
    }
    /// Spacing `(dx, dy)`.
    pub fn spacing(&self) -> (f64, f64) {
        (
            (self.x[1] - self.x[0]) / (self.nx - 1) as f64,
            (self.y[1] - self.y[0]) / (self.ny - 1) as f64,
        )
    }
}

/// A checked scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Title (figure caption); default empty.
    pub title: String,
    /// The particle.
    pub particle: ParticleSpec,
    /// The singularity, or `None` for free space.
    pub singularity: Option<SingularitySpec>,
    /// Report the rigid-body velocities.
    pub velocities: bool,
    /// The plane grid, if requested.
    pub grid: Option<GridSpec>,
    /// Also run the same particle without the singularity and draw it beside (the paper's Fig. 7 layout).
    pub free_space_panel: bool,
}

/// Line (1-based) of a byte offset.
fn line_of(src: &str, offset: usize) -> usize {
    src[..offset.min(src.len())].matches('\n').count() + 1
}

struct Checker<'a> {
    src: &'a str,
}

impl Checker<'_> {
    fn err<T>(
        &self,
        key: &str,
        span: std::ops::Range<usize>,
        reason: String,
    ) -> Result<T, SceneError> {
        Err(SceneError::Invalid {
            key: key.to_string(),
            line: line_of(self.src, span.start),
            reason,
        })
    }
    fn finite(&self, key: &str, v: &Spanned<f64>) -> Result<f64, SceneError> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            self.err(key, v.span(), format!("must be finite, got {x}"))
        }
    }
    fn level(&self, key: &str, v: &Spanned<i64>, lo: i64, hi: i64) -> Result<u32, SceneError> {
        let x = *v.get_ref();
        if (lo..=hi).contains(&x) {
            Ok(x as u32)
        } else {
            self.err(key, v.span(), format!("must lie in {lo}..={hi}, got {x}"))
        }
    }
}

impl Scene {
    /// Parse and check a scene. Syntax errors and unknown keys come from the TOML parser (with the line);
    /// out-of-range values name the key and its line.
    pub fn parse(src: &str) -> Result<Self, SceneError> {
        let raw: RawScene = toml::from_str(src).map_err(|e| SceneError::Toml {
            message: e.to_string(),
        })?;
        let c = Checker { src };
        let p = &raw.particle;
        let chi = c.finite("particle.chi", &p.chi)?;
        if !(chi > -1.0 && chi < 1.0) {
            return c.err(
                "particle.chi",
                p.chi.span(),
                format!("must lie in (-1, 1), got {chi}"),
            );
        }
        let beta = c.finite("particle.beta", &p.beta)?;
        let u0 = match &p.u0 {
            Some(v) => {
                let u = c.finite("particle.u0", v)?;
                if u == 0.0 {
                    return c.err("particle.u0", v.span(), "must be non-zero".into());
                }
                u
            }
            None => 1.0,
        };
        let theta = match (&p.theta, &p.theta_over_pi) {
            (Some(_), Some(b)) => {
                return c.err(
                    "particle.theta_over_pi",
                    b.span(),
                    "give either theta or theta_over_pi, not both".into(),
                )
            }
            (Some(a), None) => c.finite("particle.theta", a)?,
            (None, Some(b)) => c.finite("particle.theta_over_pi", b)? * PI,
            (None, None) => 0.0,
        };
        let mesh_level = match &p.mesh_level {
            Some(v) => c.level("particle.mesh_level", v, 1, 4)?,
            None => 2,
        };
        let stokes_level = match &p.stokes_level {
            Some(v) => c.level("particle.stokes_level", v, 1, 3)?,
            None => 1,
        };
        let singularity = match &raw.singularity {
            Some(s) => {
                let alpha = c.finite("singularity.alpha", &s.alpha)?;
                let r = c.finite("singularity.r", &s.r)?;
                if r <= 1.0 {
                    return c.err(
                        "singularity.r",
                        s.r.span(),
                        format!("must exceed 1 (the particle radius), got {r}"),
                    );
                }
                Some(SingularitySpec { alpha, r })
            }
            None => None,
        };
        let grid = match &raw.outputs.grid {
            Some(g) => {
                for (key, v) in [("outputs.grid.x", &g.x), ("outputs.grid.y", &g.y)] {
                    let [a, b] = *v.get_ref();
                    if !(a.is_finite() && b.is_finite() && a < b) {
                        return c.err(
                            key,
                            v.span(),
                            format!("must be [lo, hi] with finite lo < hi, got [{a}, {b}]"),
                        );
                    }
                }
                let nx = c.level("outputs.grid.nx", &g.nx, 2, 2000)? as usize;
                let ny = c.level("outputs.grid.ny", &g.ny, 2, 2000)? as usize;
                Some(GridSpec {
                    x: *g.x.get_ref(),
                    y: *g.y.get_ref(),
                    nx,
                    ny,
                    concentration: g.concentration.unwrap_or(true),
                    flow: g.flow.unwrap_or(false),
                    frame: g.frame.unwrap_or_default(),
                    series_check: g.series_check.unwrap_or(true),
                    flow_style: g.flow_style.unwrap_or_default(),
                })
            }
            None => None,
        };
        let velocities = raw.outputs.velocities.unwrap_or(false);
        if !velocities && !matches!(&grid, Some(g) if g.concentration || g.flow) {
            return Err(SceneError::NothingRequested);
        }
        Ok(Scene {
            title: raw.title.unwrap_or_default(),
            particle: ParticleSpec {
                chi,
                beta,
                u0,
                theta,
                mesh_level,
                stokes_level,
            },
            singularity,
            velocities,
            grid,
            free_space_panel: raw.outputs.free_space_panel.unwrap_or(false),
        })
    }

    /// The same scene in free space (no singularity, no further counterpart).
    pub fn free_space_counterpart(&self) -> Self {
        let mut s = self.clone();
        s.singularity = None;
        s.free_space_panel = false;
        s.title = format!("{} (free space)", self.title);
        s
    }

    /// The singularity as the solvers take it: free space is `alpha = 0` at a far dummy distance.
    pub fn placement(&self) -> (f64, f64) {
        match self.singularity {
            Some(s) => (s.alpha, s.r),
            None => (0.0, 10.0),
        }
    }
}
