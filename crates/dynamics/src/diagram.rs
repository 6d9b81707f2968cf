//! The fixed-point state diagram over (alpha, beta) (paper Fig. 3): for each grid point, which fixed
//! points exist in each orientation class (Theta = 0, Theta = pi, 0 < Theta < pi) and of which
//! stability. Grid points run in parallel (rayon); B(chi) is computed once per beta.

use crate::error::{finite, DynamicsError};
use crate::field::SeriesField;
use crate::fixed_points::{find_fixed_points, FixedPoint, FixedPointKind, SearchOptions};
use janus_series::{JanusParticle, SeriesOptions};
use rayon::prelude::*;
use serde::Serialize;

/// Orientation classes of Fig. 3 (a), (b), (c).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OrientationClass {
    /// Theta = 0 (emitting side away from the singularity).
    Aligned,
    /// Theta = pi.
    AntiAligned,
    /// 0 < Theta < pi.
    Intermediate,
}

impl OrientationClass {
    /// All three, in Fig. 3's order.
    pub const ALL: [OrientationClass; 3] = [
        OrientationClass::Aligned,
        OrientationClass::AntiAligned,
        OrientationClass::Intermediate,
    ];
    /// The class of a fixed point.
    pub fn of(p: &FixedPoint) -> Self {
        match p.kind {
            FixedPointKind::Orbiting => OrientationClass::Intermediate,
            FixedPointKind::Stationary if p.theta.cos() > 0.0 => OrientationClass::Aligned,
            FixedPointKind::Stationary => OrientationClass::AntiAligned,
        }
    }
    /// Short name.
    pub fn as_str(self) -> &'static str {
        match self {
            OrientationClass::Aligned => "theta_0",
            OrientationClass::AntiAligned => "theta_pi",
            OrientationClass::Intermediate => "theta_between",
        }
    }
}

/// Bit flags of the coarse stability classes present.
pub mod flags {
    /// A stable node or focus.
    pub const STABLE: u8 = 1;
    /// An unstable node or focus.
    pub const UNSTABLE: u8 = 2;
    /// A saddle.
    pub const SADDLE: u8 = 4;
    /// A centre or degenerate point.
    pub const OTHER: u8 = 8;
}

/// One (alpha, beta) grid point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiagramCell {
    /// Singularity strength.
    pub alpha: f64,
    /// Mobility ratio.
    pub beta: f64,
    /// Per orientation class (Fig. 3 order): OR of [`flags`] of the fixed points found.
    pub classes: [u8; 3],
    /// The fixed points found.
    pub points: Vec<FixedPoint>,
}

/// Options of [`state_diagram`].
#[derive(Debug, Clone, PartialEq)]
pub struct DiagramOptions {
    /// Janus balance.
    pub chi: f64,
    /// Characteristic velocity.
    pub u0: f64,
    /// alpha values.
    pub alphas: Vec<f64>,
    /// beta values.
    pub betas: Vec<f64>,
    /// Fixed-point search per grid point.
    pub search: SearchOptions,
}

/// Coarse flag of one fixed point.
pub fn flag_of(p: &FixedPoint) -> u8 {
    match p.stability.coarse() {
        "stable" => flags::STABLE,
        "unstable" => flags::UNSTABLE,
        "saddle" => flags::SADDLE,
        _ => flags::OTHER,
    }
}

/// Compute the diagram (row-major: betas outer, alphas inner).
pub fn state_diagram(opts: &DiagramOptions) -> Result<Vec<DiagramCell>, DynamicsError> {
    opts.search.validate()?;
    for &a in &opts.alphas {
        finite("alpha", a)?;
    }
    let particles: Vec<JanusParticle> = opts
        .betas
        .par_iter()
        .map(|&b| JanusParticle::new(opts.chi, b, opts.u0).map_err(DynamicsError::from))
        .collect::<Result<_, _>>()?;
    let jobs: Vec<(usize, f64)> = (0..particles.len())
        .flat_map(|i| opts.alphas.iter().map(move |&a| (i, a)))
        .collect();
    jobs.par_iter()
        .map(|&(i, alpha)| {
            let field = SeriesField::from_particle(particles[i], alpha, SeriesOptions::default())?;
            let points = find_fixed_points(&field, &opts.search)?;
            let mut classes = [0u8; 3];
            for p in &points {
                let c = OrientationClass::of(p) as usize;
                classes[c] |= flag_of(p);
            }
            Ok(DiagramCell {
                alpha,
                beta: opts.betas[i],
                classes,
                points,
            })
        })
        .collect()
}
