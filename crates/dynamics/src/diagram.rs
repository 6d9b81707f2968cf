//! The fixed-point state diagram over (alpha, beta) (paper Fig. 3): for each grid point, which fixed
//! points exist in each orientation class (Theta = 0, Theta = pi, 0 < Theta < pi) and of which
//! stability. Grid points run in parallel (rayon); B(chi) is computed once per beta.

use crate::error::{finite, DynamicsError};
use crate::field::SeriesField;
use crate::fixed_points::{find_fixed_points, FixedPoint, FixedPointKind, SearchOptions};
use janus_series::{JanusParticle, SeriesOptions};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;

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

/// `n` equally spaced values from `lo` to `hi` inclusive (`lo` alone if `n` is 1).
pub fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1).max(1) as f64)
        .collect()
}

impl DiagramOptions {
    /// An `n` x `n` grid over `alpha` x `beta` (both ends included) with the search used by
    /// `janus dynamics diagram`: R in `r`, 200 radial points, a 60 x 36 orbiting-state grid.
    pub fn uniform(
        chi: f64,
        u0: f64,
        alpha: (f64, f64),
        beta: (f64, f64),
        n: usize,
        r: (f64, f64),
    ) -> Result<Self, DynamicsError> {
        if n < 2 {
            return Err(DynamicsError::GridTooSmall {
                name: "n",
                value: n,
                min: 2,
            });
        }
        Ok(Self {
            chi,
            u0,
            alphas: linspace(alpha.0, alpha.1, n),
            betas: linspace(beta.0, beta.1, n),
            search: SearchOptions {
                r_min: r.0,
                r_max: r.1,
                n_radial: 200,
                orbit_n_r: 60,
                orbit_n_theta: 36,
                orbiting: true,
            },
        })
    }
}

/// Names of the coarse classes in `flags` joined by `+` ("none" if empty), e.g. `stable+saddle`.
pub fn flag_name(f: u8) -> String {
    let mut v = Vec::new();
    for (b, n) in [
        (flags::STABLE, "stable"),
        (flags::UNSTABLE, "unstable"),
        (flags::SADDLE, "saddle"),
        (flags::OTHER, "degenerate"),
    ] {
        if f & b != 0 {
            v.push(n);
        }
    }
    if v.is_empty() {
        "none".into()
    } else {
        v.join("+")
    }
}

/// CSV of a diagram with header `alpha,beta,theta_0,theta_pi,theta_between,n_points,points`; the
/// points column lists `kind:R=..:Theta=..:type` separated by `;`.
pub fn diagram_csv(cells: &[DiagramCell]) -> String {
    let mut s = String::from("alpha,beta,theta_0,theta_pi,theta_between,n_points,points\n");
    for c in cells {
        let pts: Vec<String> = c
            .points
            .iter()
            .map(|p| {
                format!(
                    "{}:R={:.5}:Theta={:.5}:{}",
                    p.kind.as_str(),
                    p.r,
                    p.theta,
                    p.stability.as_str()
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            c.alpha,
            c.beta,
            flag_name(c.classes[0]),
            flag_name(c.classes[1]),
            flag_name(c.classes[2]),
            c.points.len(),
            pts.join(";")
        );
    }
    s
}
