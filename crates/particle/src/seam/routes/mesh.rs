//! The 3D triangulated routes behind the seam: paper Eq. 3 on the Laplace slip ([`Route::Eq3`]), the
//! Stokes resistance route ([`Route::Resistance`]) and the full traction solve ([`Route::Full`]) on
//! curved-P2, rim-graded Janus sphere meshes ([`JanusBem`], [`StokesRoute`]).
//!
//! Meshes ([`MeshRouteOptions`]): by default (`refine_near_contact`, the batch's policy) a
//! configuration with `R >= 1.5` uses the plain rim-graded mesh of its level and a near-contact one
//! (`R < 1.5`) the mesh one level coarser refined toward the surface point nearest the singularity
//! ([`velocity_spec`], [`crate::NearContact::Batch`]), kept per `(R, Theta)`;
//! [`MeshRouteOptions::uniform`] uses the plain mesh of the level for every `R` ([`MeshSpec::new`]:
//! uniform, for gaps of order 1 and more: a mesh of edge h resolves the slip peak of width ~ R - 1 only
//! while R - 1 >> h, level 3: h ~ 0.15). The Stokes routes factor
//! their problem once per Laplace mesh, on a Janus mesh one ring level coarser (at least 1) with exact
//! sphere geometry. Every mesh is built, assembled and factored on first use and kept for the life of
//! the solver (a failed build is not kept: the next configuration that needs it tries again).
//!
//! The cap-flux part of the concentration ([`CapFluxSource`]) is an explicit setting. By default the 3D
//! method stands alone: [`CapFluxSource::Rim`] solves it on the 3D mesh with the rim's known singular
//! part subtracted and added exactly ([`janus_bem::rim`]); [`CapFluxSource::Mesh`] solves it on the 3D
//! mesh as per-cap constants; [`CapFluxSource::Meridian`] borrows it from the meridian solver
//! ([`crate::MeshSpec::flux_on_meridian`]: the rim's `s ln s` resolved there; bodies of revolution only),
//! the explicit option. Over the seed-23 box of 200 configurations (`janus study mesh-box`,
//! docs/bem-laplace.md) the rim subtraction's Eq. 3 has median 7.2e-6 and worst 1.1e-3 (near contact)
//! against the plain mesh's 1.0e-4 and 2.0e-2, at 2.5 times the plain mesh's set-up.
//!
//! Error: every configuration is solved at `level` and (for `level > 1`) at `level - 1`; the error is the
//! Richardson estimate `|fine - coarse| / (2^p - 1)` with `p` = [`RICHARDSON_ORDER`], the largest over
//! the three components; at level 1 there is no coarser mesh and the error is `+inf` (not estimated).
//! [`VelocitySolver::velocity_value`] solves (and builds) the fine level alone, bit-identical to the
//! value of `velocity`.
//!
//! Accuracy (measured, `crates/particle/tests/seam/mod.rs`, random box R/a in [1.2, 8]): the uniform
//! level 2 within 2.2e-3 of max(|U|, |U0|) of the converged series (the worst at R = 1.33), the error
//! at most 0.78 times the estimate. Cost (2 shared cores): level 3 (2034 DOF at chi = 0) about 1 s to
//! mesh, assemble and factor, level 2 (506 DOF) a tenth of that; one velocity about 1 ms on level 3.
//!
//! Tested by: `crates/particle/tests/seam/mod.rs` (`mesh_routes_match_the_batch_engine`), and through
//! `BemBatch` by `crates/cli/tests/` (`janus bem velocity` byte-identical rows).

use crate::batch::{full_route_velocity, velocity_spec, RICHARDSON_ORDER};
use crate::error::ParticleError;
use crate::seam::{
    same_chi, Configuration, Estimate, JanusShape, Route, SolveInfo, Solved, Source, VelocitySolver,
};
use crate::stokes_route::{StokesMesh, StokesRoute};
use crate::{richardson_error, JanusBem, MeshSpec, Singularity};
use janus_bem::stokes::StokesOptions;
use janus_core::keyed_cache::{F64Key, SharedCache};
use janus_core::PlanarVelocity;
use std::sync::Arc;
use std::time::Instant;

/// Where a 3D mesh solver takes the cap-flux part of the concentration from. Each user states its
/// default: [`MeshRouteOptions::default`] the rim subtraction (as `janus bem velocity` runs its mesh
/// routes), [`MeshRouteOptions::uniform`] the meridian (the quick field of `janus dynamics --velocity
/// bem`), [`crate::SphereFieldOptions::new`] the mesh (the flow pipeline is tuned to it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CapFluxSource {
    /// Solved on the meridian of the sphere, graded at the rim, and added exactly
    /// ([`crate::MeshSpec::flux_on_meridian`]).
    Meridian,
    /// Solved on the 3D mesh with the singular part, as per-cap constants: the triangulated method
    /// alone.
    Mesh,
    /// Solved on the 3D mesh with the rim's known singular part subtracted and added exactly
    /// ([`crate::MeshSpec::rim_subtraction`], [`janus_bem::rim`]): the triangulated method alone.
    Rim,
}

impl CapFluxSource {
    /// `spec` with its cap flux taken from this source.
    pub fn apply(self, spec: crate::MeshSpec) -> crate::MeshSpec {
        match self {
            Self::Mesh => spec.flux_on_mesh(),
            Self::Rim => spec.rim_subtracted(),
            Self::Meridian => spec,
        }
    }
}

/// The discretization of the 3D mesh routes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshRouteOptions {
    /// Ring-generator level of the fine mesh (at least 1; the error needs at least 2).
    pub level: u32,
    /// Rim grading, in `[1, 8]` (1: uniform).
    pub grading: f64,
    /// Where the cap flux is solved.
    pub cap_flux: CapFluxSource,
    /// Whether a near-contact configuration (`R < 1.5`) gets its own mesh refined toward the
    /// singularity (module doc); `false`: the plain mesh of the level for every `R`.
    pub refine_near_contact: bool,
}

impl Default for MeshRouteOptions {
    /// Level 3, grading 2, the cap flux by the rim subtraction (the 3D method alone), near-contact
    /// meshes refined: `janus bem velocity`'s defaults.
    fn default() -> Self {
        Self {
            level: 3,
            grading: 2.0,
            cap_flux: CapFluxSource::Rim,
            refine_near_contact: true,
        }
    }
}

impl MeshRouteOptions {
    /// The uniform rim-conforming mesh of `level` ([`MeshSpec::new`]: grading 1) for every `R`, the cap
    /// flux on the meridian: the field of `janus dynamics --velocity bem` (level 3).
    pub const fn uniform(level: u32) -> Self {
        Self {
            level,
            grading: 1.0,
            cap_flux: CapFluxSource::Meridian,
            refine_near_contact: false,
        }
    }

    /// Check the level (at least 1) and the grading (in `[1, 8]`).
    pub fn validated(self) -> Result<Self, ParticleError> {
        if self.level < 1 {
            return Err(ParticleError::InvalidParameter {
                name: "level",
                value: f64::from(self.level),
                reason: "the mesh level must be at least 1",
            });
        }
        if !(self.grading.is_finite() && (1.0..=8.0).contains(&self.grading)) {
            return Err(ParticleError::InvalidParameter {
                name: "grading",
                value: self.grading,
                reason: "the rim grading must lie in [1, 8]",
            });
        }
        Ok(self)
    }
}

/// The key of a cached mesh: level, and `(R, Theta)` bits for a near-contact mesh.
type MeshKey = (u32, Option<(F64Key, F64Key)>);

/// One factored Laplace mesh and (Stokes routes) its factored Stokes problem.
#[derive(Debug)]
struct MeshLevel {
    bem: JanusBem,
    stokes: Option<StokesRoute>,
}

/// A 3D mesh route for the Janus sphere of one balance chi (module doc).
#[derive(Debug)]
pub struct MeshSolver {
    route: Route,
    chi: f64,
    options: MeshRouteOptions,
    meshes: SharedCache<MeshKey, Arc<MeshLevel>>,
}

impl MeshSolver {
    /// The route `route` (Eq3, Resistance or Full) for balance `chi`; no mesh is built yet.
    pub fn new(route: Route, chi: f64, options: MeshRouteOptions) -> Result<Self, ParticleError> {
        if !matches!(route, Route::Eq3 | Route::Resistance | Route::Full) {
            return Err(ParticleError::RouteShape {
                route: route.name(),
                aspect: 1.0,
            });
        }
        let chi = janus_core::error::janus_balance(chi)?;
        Ok(Self {
            route,
            chi,
            options: options.validated()?,
            meshes: SharedCache::new(),
        })
    }

    /// The discretization.
    pub fn options(&self) -> MeshRouteOptions {
        self.options
    }

    /// The factored mesh of `level` for a singularity at `(r, theta)`, built now if it is new (keyed by
    /// `(r, theta)` only where the mesh is refined toward the singularity; `-0.0` is `+0.0`).
    fn mesh(&self, level: u32, r: f64, theta: f64) -> Result<Arc<MeshLevel>, ParticleError> {
        let (r, theta) = (F64Key::new(r).value(), F64Key::new(theta).value());
        let (spec, local) = if self.options.refine_near_contact {
            velocity_spec(level, self.options.grading, r, theta)
        } else {
            let mut spec = MeshSpec::new(level);
            spec.grading = self.options.grading;
            (spec, false)
        };
        let spec = self.options.cap_flux.apply(spec);
        let key = (level, local.then(|| (F64Key::new(r), F64Key::new(theta))));
        self.meshes
            .get_or_try_insert_with(key, || self.build_level(level, &spec))
    }

    /// The factored mesh `spec` of `level` (and its Stokes problem on the routes that need one).
    fn build_level(&self, level: u32, spec: &MeshSpec) -> Result<Arc<MeshLevel>, ParticleError> {
        let bem = JanusBem::new(self.chi, spec)?;
        let stokes = match self.route {
            Route::Resistance | Route::Full => {
                let mesh = StokesMesh::Janus {
                    level: level.saturating_sub(1).max(1),
                    exact_sphere: true,
                };
                Some(StokesRoute::with_mesh(
                    &bem,
                    mesh,
                    &StokesOptions::default(),
                )?)
            }
            _ => None,
        };
        Ok(Arc::new(MeshLevel { bem, stokes }))
    }

    /// The levels of the estimate: the fine one and the one below (`level >= 2`).
    pub fn levels(&self) -> Result<[u32; 2], ParticleError> {
        let level = self.options.level;
        if level < 2 {
            return Err(ParticleError::InvalidParameter {
                name: "level",
                value: f64::from(level),
                reason: "two levels need a fine level of at least 2",
            });
        }
        Ok([level, level - 1])
    }

    /// The unknowns of the plain meshes of the two levels ([`Self::levels`]: fine, coarse), built now
    /// if they are new (a set-up ahead of the first configuration).
    pub fn dofs(&self) -> Result<[usize; 2], ParticleError> {
        let [fine, coarse] = self.levels()?;
        Ok([self.plain_dofs(fine)?, self.plain_dofs(coarse)?])
    }

    /// The unknowns of the plain mesh of `level` (the one of every `R >= 1.5`), built now if it is new.
    pub fn plain_dofs(&self, level: u32) -> Result<usize, ParticleError> {
        Ok(self.mesh(level, 10.0, 0.0)?.bem.dofs())
    }

    /// The velocity and the unknowns on the fine and on the coarse mesh ([`Self::levels`]), for callers
    /// that judge the mesh change themselves.
    pub fn level_velocities(
        &self,
        config: &Configuration,
    ) -> Result<[(PlanarVelocity, usize); 2], ParticleError> {
        same_chi(self.chi, config)?;
        let [fine, coarse] = self.levels()?;
        let sing = singularity(config);
        Ok([
            self.on_level(config, sing, fine)?,
            self.on_level(config, sing, coarse)?,
        ])
    }

    /// The velocity and the unknowns on the mesh of `level`.
    fn on_level(
        &self,
        config: &Configuration,
        sing: Singularity,
        level: u32,
    ) -> Result<(PlanarVelocity, usize), ParticleError> {
        let m = self.mesh(level, sing.r, sing.theta)?;
        let sol = m.bem.solve(sing)?;
        let v = match (&m.stokes, self.route) {
            (Some(route), Route::Full) => full_route_velocity(route, &sol, *config.params())?,
            (Some(route), _) => route.velocity(&sol, config.params())?,
            (None, _) => sol.velocity(config.params())?,
        };
        Ok((v, m.bem.dofs()))
    }
}

impl VelocitySolver for MeshSolver {
    fn route(&self) -> Route {
        self.route
    }
    fn shape(&self) -> JanusShape {
        JanusShape::Sphere
    }
    fn chi(&self) -> f64 {
        self.chi
    }
    /// Meshes are built on first use, inside the first configuration's time.
    fn setup_s(&self) -> f64 {
        0.0
    }
    fn gap(&self, r: f64, _theta: f64) -> f64 {
        r - 1.0
    }

    fn velocity(&self, config: &Configuration) -> Result<Solved<PlanarVelocity>, ParticleError> {
        same_chi(self.chi, config)?;
        let t0 = Instant::now();
        let sing = singularity(config);
        let level = self.options.level;
        let (fine, dof) = self.on_level(config, sing, level)?;
        let error = if level > 1 {
            let (coarse, _) = self.on_level(config, sing, level - 1)?;
            fine.components()
                .iter()
                .zip(coarse.components())
                .map(|(&f, c)| richardson_error(f, c, RICHARDSON_ORDER))
                .fold(0.0, f64::max)
        } else {
            f64::INFINITY
        };
        Ok(Solved {
            estimate: Estimate::estimated(fine, error),
            info: SolveInfo {
                dof,
                terms: 0,
                time_s: t0.elapsed().as_secs_f64(),
            },
        })
    }

    /// The fine level alone.
    fn velocity_value(&self, config: &Configuration) -> Result<PlanarVelocity, ParticleError> {
        same_chi(self.chi, config)?;
        Ok(self
            .on_level(config, singularity(config), self.options.level)?
            .0)
    }
}

/// The singularity of `config`; free space is alpha = 0 (the singular part's exact zero) at R = 10,
/// where the plain mesh is used.
fn singularity(config: &Configuration) -> Singularity {
    let (alpha, r) = match config.source() {
        Source::Free => (0.0, 10.0),
        Source::Point { alpha, r } => (alpha, r),
    };
    Singularity {
        alpha,
        r,
        theta: config.theta(),
    }
}
