//! The fixed-point state diagram over (alpha, beta) (paper Fig. 3): for each grid point, which fixed
//! points exist in each orientation class (Theta = 0, Theta = pi, 0 < Theta < pi) and of which
//! stability. Grid points run in parallel (rayon); B(chi) is computed once per beta.

use crate::error::{finite, DynamicsError};
use crate::field::SeriesField;
use crate::fixed_points::{
    find_fixed_points, FixedPoint, FixedPointKind, SearchOptions, StabilityType,
};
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

/// The coarse stability classes present among some fixed points (paper Fig. 3's colours): a set of
/// {stable, unstable, saddle, degenerate}, stored as bits (1, 2, 4, 8 in that order; the order of
/// [`Ord`] follows the bits). Displays as the names present joined by `+`, or `none`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize)]
#[serde(transparent)]
pub struct StabilityFlags(u8);

impl StabilityFlags {
    /// No fixed point.
    pub const NONE: Self = Self(0);
    /// A stable node or focus.
    pub const STABLE: Self = Self(1);
    /// An unstable node or focus.
    pub const UNSTABLE: Self = Self(2);
    /// A saddle.
    pub const SADDLE: Self = Self(4);
    /// A centre or degenerate point.
    pub const OTHER: Self = Self(8);

    /// The single classes with their names, in bit order.
    const NAMED: [(Self, &'static str); 4] = [
        (Self::STABLE, "stable"),
        (Self::UNSTABLE, "unstable"),
        (Self::SADDLE, "saddle"),
        (Self::OTHER, "degenerate"),
    ];

    /// The class of one fixed point.
    pub fn of(p: &FixedPoint) -> Self {
        match p.stability {
            StabilityType::StableNode | StabilityType::StableFocus => Self::STABLE,
            StabilityType::UnstableNode | StabilityType::UnstableFocus => Self::UNSTABLE,
            StabilityType::Saddle => Self::SADDLE,
            StabilityType::Centre | StabilityType::Degenerate => Self::OTHER,
        }
    }

    /// The classes of `self` and `other`.
    pub const fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// Add the classes of `other`.
    pub fn insert(&mut self, other: Self) {
        self.0 |= other.0;
    }

    /// Whether every class of `other` is present.
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Whether any class of `other` is present.
    pub fn intersects(self, other: Self) -> bool {
        self.0 & other.0 != 0
    }

    /// Whether no class is present.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The bits (1 stable, 2 unstable, 4 saddle, 8 degenerate).
    pub fn bits(self) -> u8 {
        self.0
    }
}

impl std::ops::BitOr for StabilityFlags {
    type Output = Self;
    fn bitor(self, other: Self) -> Self {
        self.union(other)
    }
}

impl std::fmt::Display for StabilityFlags {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_empty() {
            return f.write_str("none");
        }
        let mut first = true;
        for (flag, name) in Self::NAMED {
            if self.contains(flag) {
                if !first {
                    f.write_str("+")?;
                }
                f.write_str(name)?;
                first = false;
            }
        }
        Ok(())
    }
}

/// One (alpha, beta) grid point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiagramCell {
    /// Singularity strength.
    pub alpha: f64,
    /// Mobility ratio.
    pub beta: f64,
    /// Per orientation class (Fig. 3 order): the stability classes of the fixed points found.
    pub classes: [StabilityFlags; 3],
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
            let mut classes = [StabilityFlags::NONE; 3];
            for p in &points {
                classes[OrientationClass::of(p) as usize].insert(StabilityFlags::of(p));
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
            c.classes[0],
            c.classes[1],
            c.classes[2],
            c.points.len(),
            pts.join(";")
        );
    }
    s
}
