//! Batches of BEM cases on shared meshes: the engine of `janus bem concentration|velocity`.
//!
//! Each case is one Janus particle (balance `chi`) and one point singularity `(alpha, R, Theta)`
//! ([`Singularity`]). A concentration case asks for `(C - C_inf) / C0` at one point (surface point
//! `(theta_s, phi_s)`, or the exterior point at radius `r_p > 1`) of the exterior Neumann problem of
//! paper Eqs. 5-6 (SI A1-A4); a velocity case for `(U_R, U_phi, Omega_z)` by the chosen
//! [`Route`]: the axisymmetric adjoint route (default: [`crate::AxisymmetricJanus`], the rim resolved on
//! the meridian, one set-up per chi, `err_est` its fine-against-coarse estimate), the sphere's
//! reciprocal-theorem formulas (Eq. 3) on the Laplace slip, the Stokes
//! resistance route ([`StokesRoute`]) or the full traction solve ([`JanusFlow`]). Units and frames are
//! those of the crate: lengths in `a`, `C` in `C0`, velocities in `U0`, `Omega` in `U0 / a`, vectors in the
//! global frame `(R-hat, phi-hat, z-hat)`.
//!
//! Meshes (curved P2, exact sphere geometry, rim grading [`BatchOptions::grading`]) are built, assembled
//! and factored once and kept for every later case that needs them, keyed by the bits of `chi` and the
//! level; a concentration mesh or a velocity solver whose set-up failed is remembered and its error
//! shared by the cases that need it ([`BatchError::Shared`]). Concentration cases of
//! [`ConcentrationMethod::Mesh`] use the plain mesh of the level. Velocity cases with
//! `R >= 1.5` use the same plain mesh; a near-contact case (`R < 1.5`) gets the mesh one level coarser
//! refined toward the surface point nearest the singularity ([`NearContact::Batch`]), cached per
//! `(chi, R, Theta)`. The Stokes routes factor their problem once per Laplace mesh, on a Janus mesh one
//! ring level coarser (at least 1) with exact sphere geometry.
//!
//! Every row is solved at `level` and (for `level > 1`) at `level - 1`; `err_est` is the Richardson
//! estimate `|fine - coarse| / (2^p - 1)` with `p = 3` ([`RICHARDSON_ORDER`]; for the velocity the largest
//! over the three components). `time_s` is the wall-clock time of the row: the solves and evaluations,
//! plus the meshes, assemblies and factorizations the row was the first to need.
//!
//! Concentration method ([`BatchOptions::method`], [`ConcentrationMethod`]): by default every
//! azimuthal mode on the meridian ([`AllModesJanus`]: the sphere or the spheroid, surface points and,
//! by the representation formula of every mode, exterior points; the cap-flux part set up once per
//! `chi` and kept, the point source's modes solved once per `(R, Theta)` and kept for the following rows
//! of that position (any chi or alpha); `err_est` the solver's estimate of the row (three times the
//! difference of two cuts, plus the mode truncation and a rounding floor of `1e-14 |C|`), `dof` the fine
//! cuts' unknowns over every mode `(M + 1) n_source + n_flux`); or, [`ConcentrationMethod::Mesh`], the
//! 3D mesh below (the sphere). On the spheroid a surface point's `theta_s` is the meridian parameter `t`
//! of `(b sin t cos phi_s, b sin t sin phi_s, c cos t)` ([`crate::all_modes`]); an exterior point
//! (`r_p != 1`) is `r_p (sin theta_s cos phi_s, sin theta_s sin phi_s, cos theta_s)` on either body
//! (mesh frame), and must lie outside it.
//!
//! Shape ([`BatchOptions::shape`]): the unit sphere, or the equal-volume Janus spheroid
//! ([`crate::SpheroidJanus`]), on the axisymmetric route only (one set-up of two cuts per
//! `(A, chi)`, `err_est` their difference plus a rounding floor, `dof` the fine cut's unknowns) and the
//! concentration's axisymmetric method.
//!
//! Velocity cases go through the solver seam ([`crate::seam`]): one [`VelocitySolver`] per chi, built
//! on first use ([`velocity_solver_with`]; the 3D mesh routes are [`crate::MeshSolver`], whose module
//! doc states the meshes and the estimate above). A free-space case (`alpha = 0`) is solved on the
//! plain mesh whatever its `R`.
//!
//! [`request`] checks a batch as `janus bem` asks for it and completes it with the defaults; [`table`]
//! runs rows of numbers into the command's CSV table.
//!
//! Memory: a factored Laplace operator of `N` unknowns holds [`LAPLACE_DENSE_MATRICES`] dense `N x N`
//! matrices of `f64`, a Stokes problem of `N` nodes [`STOKES_DENSE_MATRICES`] of `3N x 3N`;
//! [`BemBatch::row_memory_estimate`] sums them over the meshes one row holds, from the unknowns counted
//! on the flat meshes (cheap: no quadrature, no assembly), so that a caller can refuse before allocating.

pub mod request;
pub mod table;

use crate::all_modes::{AllModesJanus, AllModesOptions, AllModesSource};
use crate::error::ParticleError;
use crate::frame::Frame;
use crate::seam::{
    velocity_solver_with, CapFluxSource, Configuration, JanusShape, MeshRouteOptions, Route,
    VelocitySolver,
};
use crate::stokes_route::StokesRoute;
use crate::{
    richardson_error, JanusBem, JanusFlow, JanusSolution, MeshSpec, NearContact, Singularity,
    SlipGradient,
};
use janus_core::keyed_cache::{F64Key, KeyedCache};
use janus_core::{JanusParams, ParamError, PlanarVelocity};
use janus_mesh::{janus_sphere, refine_near_point, JanusOptions, RefineOptions, Shape, TriMesh};
use nalgebra::Point3;
use std::sync::Arc;
use std::time::Instant;
use thiserror::Error;

/// Richardson order assumed for `err_est` (the observed orders are 3 or more, docs/bem-laplace.md).
pub const RICHARDSON_ORDER: f64 = 3.0;

/// Dense `N x N` matrices of `f64` held by one factored Laplace operator of `N` unknowns: the system
/// matrix `(1 + K1) I - K`, the single layer `V` and the LU factor.
pub const LAPLACE_DENSE_MATRICES: u64 = 3;

/// Dense `3N x 3N` matrices of `f64` held by one factored Stokes problem on a mesh of `N` nodes: the
/// single and double layers and the LU factor.
pub const STOKES_DENSE_MATRICES: u64 = 3;

/// The options of a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchOptions {
    /// Ring-generator level of the fine mesh (at least 1).
    pub level: u32,
    /// Rim grading of the ring mesh, in `[1, 8]` (1: uniform).
    pub grading: f64,
    /// How velocity cases are solved.
    pub route: Route,
    /// The particle's shape (the spheroid: velocity cases on the axisymmetric route only).
    pub shape: JanusShape,
    /// Where the 3D mesh routes and the mesh method take the cap flux from (default: the rim
    /// subtraction, the 3D method alone).
    pub cap_flux: CapFluxSource,
    /// How concentration cases are solved (default: every azimuthal mode on the meridian).
    pub method: ConcentrationMethod,
}

/// How the concentration cases of a batch are solved (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ConcentrationMethod {
    /// Every azimuthal mode on the meridian ([`AllModesJanus`]): the sphere or the spheroid, surface and
    /// exterior points, about 1e-12 against the series.
    #[default]
    Axisymmetric,
    /// The 3D curved-P2 mesh at `level` and `level - 1`: the sphere, surface and exterior points.
    Mesh,
}

impl Default for BatchOptions {
    /// Level 3, grading 2, the axisymmetric route, the sphere, the mesh routes' cap flux by the rim
    /// subtraction, the concentration's axisymmetric method: `janus bem`'s defaults.
    fn default() -> Self {
        Self {
            level: 3,
            grading: 2.0,
            route: Route::Axisymmetric,
            shape: JanusShape::Sphere,
            cap_flux: CapFluxSource::Rim,
            method: ConcentrationMethod::Axisymmetric,
        }
    }
}

/// A concentration case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConcentrationCase {
    /// Janus balance.
    pub chi: f64,
    /// The singularity.
    pub singularity: Singularity,
    /// Polar angle of the point from `d-hat`.
    pub theta_s: f64,
    /// Azimuth of the point.
    pub phi_s: f64,
    /// Radius of the point: exactly 1 on the surface (the recovered local fits), else exterior.
    pub r_p: f64,
}

/// A velocity case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityCase {
    /// Janus balance.
    pub chi: f64,
    /// Mobility ratio `b_a / b_e`.
    pub beta: f64,
    /// Characteristic velocity `U0`.
    pub u0: f64,
    /// The singularity.
    pub singularity: Singularity,
}

impl VelocityCase {
    /// The case's configuration, checked once (the particle's contract, then finite alpha, R and
    /// Theta; alpha = 0 is free space, solved on the plain mesh whatever `R`).
    pub fn configuration(&self) -> Result<Configuration, BatchError> {
        let Singularity { alpha, r, theta } = self.singularity;
        let particle =
            Configuration::particle(self.chi, self.beta, self.u0).map_err(|e| match e {
                ParticleError::Params(e) => BatchError::Params(e),
                e => BatchError::Particle(e),
            })?;
        Ok(particle.at(alpha, r, theta)?)
    }
}

/// The result of one case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchRow<T> {
    /// The value on the fine mesh.
    pub value: T,
    /// Unknowns of the fine mesh.
    pub dof: usize,
    /// Wall-clock seconds of the case, including the meshes it was the first to need.
    pub time_s: f64,
    /// Richardson error estimate against the mesh one level coarser; `None` at level 1.
    pub err_est: Option<f64>,
}

impl<T: Copy> BatchRow<T> {
    /// The row of the values (and unknowns) on the fine and (if any) the coarse mesh, timed from `t0`;
    /// `err_est` is `estimate(fine, coarse)`.
    fn from_levels(values: &[(T, usize)], t0: Instant, estimate: impl Fn(T, T) -> f64) -> Self {
        let (value, dof) = values[0];
        Self {
            value,
            dof,
            time_s: t0.elapsed().as_secs_f64(),
            err_est: match values {
                [(f, _), (c, _)] => Some(estimate(*f, *c)),
                _ => None,
            },
        }
    }
}

/// What can go wrong in a batch.
#[derive(Debug, Error)]
pub enum BatchError {
    /// The level is 0.
    #[error("invalid mesh level {level}: must be at least 1")]
    Level {
        /// The level given.
        level: u32,
    },
    /// The rim grading is not a number in `[1, 8]`.
    #[error("invalid rim grading {grading}: must lie in [1, 8]")]
    Grading {
        /// The grading given.
        grading: f64,
    },
    /// Building or solving on a mesh failed for this case.
    #[error(transparent)]
    Particle(#[from] ParticleError),
    /// A mesh or Stokes problem this case needs failed to build (for an earlier case too: the error is
    /// shared by every case that needs it).
    #[error(transparent)]
    Shared(Arc<ParticleError>),
    /// A spheroid asked of a route or a quantity that handles only the sphere.
    #[error("the spheroid (aspect ratio {aspect}) has {what}: only velocities on the axisymmetric route")]
    SpheroidUnsupported {
        /// The aspect ratio given.
        aspect: f64,
        /// What was asked.
        what: &'static str,
    },
    /// The particle parameters of a full-route case break the contract.
    #[error(transparent)]
    Params(#[from] ParamError),
}

/// The key of a cached mesh: `chi` and level, and `(R, Theta)` for a near-contact mesh (bit patterns).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct MeshKey {
    chi: F64Key,
    level: u32,
    near: Option<(F64Key, F64Key)>,
}

/// A batch: the options and the meshes (and Stokes problems) built so far.
#[derive(Debug)]
pub struct BemBatch {
    options: BatchOptions,
    meshes: KeyedCache<MeshKey, Result<JanusBem, Arc<ParticleError>>>,
    solvers: KeyedCache<F64Key, Result<Box<dyn VelocitySolver>, Arc<ParticleError>>>,
    /// The concentration's all-modes solvers, per chi.
    modes: KeyedCache<F64Key, Result<AllModesJanus, Arc<ParticleError>>>,
    /// The last point source solved for every mode, keyed by `(R, Theta)` (the same for every chi and
    /// alpha).
    last_source: Option<((F64Key, F64Key), AllModesSource)>,
}

/// The levels of a case: the fine one, and the coarse one for the Richardson estimate.
fn levels(level: u32) -> Vec<u32> {
    if level > 1 {
        vec![level, level - 1]
    } else {
        vec![level]
    }
}

/// The Janus mesh level of the Stokes problem for a Laplace mesh of `level`.
fn stokes_level(level: u32) -> u32 {
    level.saturating_sub(1).max(1)
}

/// Mesh for a velocity case: rim-graded per chi, or (near contact) also refined toward the
/// singularity ([`NearContact::Batch`]); exact sphere geometry. The flag says whether it was refined.
pub fn velocity_spec(level: u32, grading: f64, r: f64, theta: f64) -> (MeshSpec, bool) {
    let mut spec = MeshSpec::for_distance(level, r, theta, NearContact::Batch);
    spec.grading = grading;
    let local = spec.refine.is_some();
    (spec, local)
}

/// Mesh for a concentration case: the plain rim-graded mesh of `level`, the cap flux from `cap_flux`.
pub fn concentration_spec(level: u32, grading: f64, cap_flux: CapFluxSource) -> MeshSpec {
    let mut spec = MeshSpec::new(level);
    spec.grading = grading;
    cap_flux.apply(spec)
}

/// The cached mesh `key`, built now if it is new.
fn mesh<'a>(
    meshes: &'a mut KeyedCache<MeshKey, Result<JanusBem, Arc<ParticleError>>>,
    key: MeshKey,
    spec: &MeshSpec,
) -> Result<&'a JanusBem, BatchError> {
    meshes
        .get_or_insert_with(key, || {
            JanusBem::new(key.chi.value(), spec).map_err(Arc::new)
        })
        .as_ref()
        .map_err(|e| BatchError::Shared(Arc::clone(e)))
}

/// `U`, `Omega` (global frame, units of `u0`) from the full route on `route`'s mesh, without the
/// rigid-mode correction ([`JanusFlow::solve_uncorrected`]).
pub fn full_route_velocity(
    route: &StokesRoute,
    sol: &JanusSolution<'_>,
    params: JanusParams,
) -> Result<PlanarVelocity, ParticleError> {
    let full = JanusFlow::new(route, sol, params, SlipGradient::Recovered)?.solve_uncorrected()?;
    let frame = Frame::new(sol.singularity().theta);
    let (u, w) = (
        frame.to_global(&full.velocity.u),
        frame.to_global(&full.velocity.omega),
    );
    Ok(PlanarVelocity {
        u_r: u.x,
        u_phi: u.y,
        omega_z: w.z,
    })
}

impl BemBatch {
    /// A batch with no mesh built yet; the options are checked.
    pub fn new(options: BatchOptions) -> Result<Self, BatchError> {
        if options.level < 1 {
            return Err(BatchError::Level {
                level: options.level,
            });
        }
        if !(options.grading.is_finite() && (1.0..=8.0).contains(&options.grading)) {
            return Err(BatchError::Grading {
                grading: options.grading,
            });
        }
        Ok(Self {
            options,
            meshes: KeyedCache::new(),
            solvers: KeyedCache::new(),
            modes: KeyedCache::new(),
            last_source: None,
        })
    }

    /// The options.
    pub fn options(&self) -> BatchOptions {
        self.options
    }

    /// The concentration of one case, by the batch's [`ConcentrationMethod`].
    pub fn concentration(&mut self, case: &ConcentrationCase) -> Result<BatchRow<f64>, BatchError> {
        if self.options.method == ConcentrationMethod::Axisymmetric {
            return self.concentration_all_modes(case);
        }
        if let JanusShape::Spheroid { aspect } = self.options.shape {
            return Err(BatchError::SpheroidUnsupported {
                aspect,
                what: "no concentration batch",
            });
        }
        let t0 = Instant::now();
        let mut values = Vec::with_capacity(2);
        for level in levels(self.options.level) {
            let key = MeshKey {
                chi: F64Key::new(case.chi),
                level,
                near: None,
            };
            let spec = concentration_spec(level, self.options.grading, self.options.cap_flux);
            let bem = mesh(&mut self.meshes, key, &spec)?;
            let sol = bem.solve(case.singularity)?;
            let c = if case.r_p == 1.0 {
                sol.surface_concentration(case.theta_s, case.phi_s)?
            } else {
                sol.exterior_concentration(&[(case.r_p, case.theta_s, case.phi_s)])?[0]
            };
            values.push((c, bem.dofs()));
        }
        Ok(BatchRow::from_levels(&values, t0, |f, c| {
            richardson_error(f, c, RICHARDSON_ORDER)
        }))
    }

    /// The concentration of one case on the all-modes solver of its chi (set up on first use and
    /// kept); `err_est` the solver's estimate (module doc).
    fn concentration_all_modes(
        &mut self,
        case: &ConcentrationCase,
    ) -> Result<BatchRow<f64>, BatchError> {
        let t0 = Instant::now();
        let shape = self.options.shape;
        let chi = F64Key::new(case.chi);
        let janus = self
            .modes
            .get_or_insert_with(chi, || {
                match shape {
                    JanusShape::Sphere => AllModesJanus::sphere(chi.value()),
                    JanusShape::Spheroid { aspect } => AllModesJanus::spheroid(aspect, chi.value()),
                }
                .map_err(Arc::new)
            })
            .as_ref()
            .map_err(|e| BatchError::Shared(Arc::clone(e)))?;
        let Singularity { alpha, r, theta } = case.singularity;
        let opts = AllModesOptions::default();
        let key = (F64Key::new(r), F64Key::new(theta));
        let field = if alpha == 0.0 {
            janus.solve(alpha, r, theta, &opts)?
        } else {
            let source = match &mut self.last_source {
                Some((k, source)) if *k == key => source,
                slot => {
                    // The old source is dropped before the new one is solved.
                    *slot = None;
                    &mut slot.insert((key, janus.source(r, theta, &opts)?)).1
                }
            };
            janus.field(alpha, source)?
        };
        let c = if case.r_p == 1.0 {
            field.surface(case.theta_s, case.phi_s)?.c
        } else {
            for (name, value) in [("r_p", case.r_p), ("theta_s", case.theta_s)] {
                if !value.is_finite() {
                    return Err(ParticleError::InvalidParameter {
                        name,
                        value,
                        reason: "must be finite",
                    }
                    .into());
                }
            }
            let (s, z) = case.theta_s.sin_cos();
            field.exterior(case.r_p * s, case.r_p * z, case.phi_s)?
        };
        Ok(BatchRow {
            value: c.value,
            dof: (field.modes() + 1) * field.unknowns() + janus.flux_unknowns(),
            time_s: t0.elapsed().as_secs_f64(),
            err_est: Some(c.error),
        })
    }

    /// The velocity of one case, by the batch's route on the solver of the case's chi (set up on
    /// first use and kept: [`velocity_solver_with`]).
    pub fn velocity(
        &mut self,
        case: &VelocityCase,
    ) -> Result<BatchRow<PlanarVelocity>, BatchError> {
        let t0 = Instant::now();
        let config = case.configuration()?;
        let BatchOptions {
            level,
            grading,
            route,
            shape,
            cap_flux,
            ..
        } = self.options;
        if let JanusShape::Spheroid { aspect } = shape {
            if route != Route::Axisymmetric {
                return Err(BatchError::SpheroidUnsupported {
                    aspect,
                    what: "no 3D mesh route",
                });
            }
        }
        let mesh = MeshRouteOptions {
            level,
            grading,
            cap_flux,
            refine_near_contact: true,
        };
        let chi = F64Key::new(case.chi);
        let solver = self
            .solvers
            .get_or_insert_with(chi, || {
                velocity_solver_with(route, shape, chi.value(), &mesh).map_err(Arc::new)
            })
            .as_ref()
            .map_err(|e| BatchError::Shared(Arc::clone(e)))?;
        let solved = solver.velocity(&config)?;
        let error = solved.error();
        Ok(BatchRow {
            value: solved.estimate.value,
            dof: solved.info.dof,
            time_s: t0.elapsed().as_secs_f64(),
            err_est: error.is_finite().then_some(error),
        })
    }

    /// Estimated bytes of the dense matrices one concentration case of the axisymmetric method holds
    /// at `R >= 1.5`: the cap-flux part's two cuts (three matrices each, at most 1000 unknowns) and
    /// the point source's two cuts, a matrix and its LU for each of the 65 modes of 256 unknowns
    /// (docs/fields.md: `R/a = 1.5` off the axis; nearer contact takes more, up to 2 GiB a cut).
    pub fn all_modes_memory_estimate() -> u64 {
        let (modes, n) = (65u64, 256u64);
        2 * laplace_bytes(1000) + 2 * 2 * modes * 8 * n * n
    }

    /// Estimated bytes of the dense matrices one case of balance `chi` holds away from contact: the
    /// factored Laplace operators of its levels, and (Stokes routes) their Stokes problems. Counted on
    /// the flat meshes; refused levels or balances are the mesh generator's errors.
    pub fn row_memory_estimate(&self, chi: f64) -> Result<u64, ParticleError> {
        if matches!(self.options.shape, JanusShape::Spheroid { .. }) {
            // Two cuts, two modes: the Stokes operators of at most 1000 slip nodes (the default cut:
            // about 800) and the Laplace ones of the slip and source nodes.
            return Ok(4 * (stokes_bytes(1000) + 2 * laplace_bytes(1000)));
        }
        if self.options.route == Route::Axisymmetric {
            // Two cuts, two modes, three dense matrices of at most 2000 unknowns (the default cut: 560).
            return Ok(4 * laplace_bytes(2000));
        }
        let mut bytes = 0u64;
        for level in levels(self.options.level) {
            let spec = concentration_spec(level, self.options.grading, self.options.cap_flux);
            bytes = bytes.saturating_add(laplace_bytes(p2_dofs(chi, &spec)?));
            if self.options.route != Route::Eq3 {
                let nodes = p2_dofs(chi, &MeshSpec::new(stokes_level(level)))?;
                bytes = bytes.saturating_add(stokes_bytes(nodes));
            }
        }
        Ok(bytes)
    }
}

/// The flat Janus-conforming mesh of `spec` (its grading, rate, rim layers and refinement), as
/// [`JanusBem::new`] meshes the built-in sphere before the curved elements are made.
fn flat_janus_mesh(chi: f64, spec: &MeshSpec) -> Result<TriMesh, ParticleError> {
    let mut opts = JanusOptions::new(chi, spec.level).with_grading(spec.grading);
    opts.grading_rate = spec.grading_rate;
    opts.anisotropic = spec.rim_layers;
    let mut flat = janus_sphere(&opts)?;
    if let Some(r) = spec.refine {
        flat = refine_near_point(
            &flat,
            &Shape::JanusSphere { chi },
            &RefineOptions {
                center: Point3::from(r.center),
                radius: r.radius,
                levels: r.levels,
            },
        )?;
    }
    Ok(flat)
}

/// Unknowns of the curved P2 space on the Janus-conforming mesh of `spec`: its vertices plus its edge
/// midpoints, `V + 3T / 2` on a closed triangulation of `V` vertices and `T` triangles.
pub fn p2_dofs(chi: f64, spec: &MeshSpec) -> Result<usize, ParticleError> {
    let flat = flat_janus_mesh(chi, spec)?;
    Ok(flat.num_vertices() + 3 * flat.num_triangles() / 2)
}

/// Bytes of the dense matrices of a factored Laplace operator of `dofs` unknowns.
pub fn laplace_bytes(dofs: usize) -> u64 {
    let n = dofs as u64;
    LAPLACE_DENSE_MATRICES
        .saturating_mul(8)
        .saturating_mul(n.saturating_mul(n))
}

/// Bytes of the dense matrices of a factored Stokes problem on a mesh of `nodes` nodes.
pub fn stokes_bytes(nodes: usize) -> u64 {
    let n = 3 * nodes as u64;
    STOKES_DENSE_MATRICES
        .saturating_mul(8)
        .saturating_mul(n.saturating_mul(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_contact_rows_get_a_refined_mesh() {
        let (spec, local) = velocity_spec(3, 2.0, 1.05, 0.3);
        assert!(local && spec.exact_sphere && spec.grading == 2.0);
        let r = spec.refine.unwrap();
        assert_eq!((spec.level, r.levels), (2, 4));
        assert!((r.radius - 0.2).abs() < 1e-12);
        let (spec, local) = velocity_spec(3, 2.0, 2.0, 0.3);
        assert!(!local && spec.refine.is_none() && spec.level == 3 && spec.grading == 2.0);
    }

    #[test]
    fn the_dof_count_of_the_flat_mesh_is_the_assembled_one() {
        for (chi, spec) in [
            (0.0, concentration_spec(1, 2.0, CapFluxSource::Meridian)),
            (0.3, concentration_spec(2, 1.0, CapFluxSource::Rim)),
            (0.2, velocity_spec(2, 2.0, 1.2, 0.4).0),
        ] {
            let bem = JanusBem::new(chi, &spec).unwrap();
            assert_eq!(p2_dofs(chi, &spec).unwrap(), bem.dofs(), "{spec:?}");
        }
    }

    #[test]
    fn options_and_failing_rows_are_typed_errors() {
        let bad = |grading, level| {
            BemBatch::new(BatchOptions {
                level,
                grading,
                route: Route::Eq3,
                ..BatchOptions::default()
            })
            .unwrap_err()
        };
        assert!(matches!(bad(f64::NAN, 1), BatchError::Grading { .. }));
        assert!(matches!(bad(9.0, 1), BatchError::Grading { grading } if grading == 9.0));
        assert!(matches!(bad(2.0, 0), BatchError::Level { level: 0 }));
        let mut batch = BemBatch::new(BatchOptions {
            level: 1,
            route: Route::Eq3,
            ..BatchOptions::default()
        })
        .unwrap();
        let case = |chi, r| VelocityCase {
            chi,
            beta: 0.0,
            u0: 1.0,
            singularity: Singularity {
                alpha: 1.0,
                r,
                theta: 0.0,
            },
        };
        let inside = batch.velocity(&case(0.0, 0.9)).unwrap_err();
        assert!(matches!(
            inside,
            BatchError::Particle(ParticleError::SingularityInside { r }) if r == 0.9
        ));
        // A balance outside (-1, 1) is refused before any mesh is built.
        let e = batch.velocity(&case(1.5, 2.0)).unwrap_err();
        assert!(matches!(e, BatchError::Params(_)), "{e}");
        let row = batch.velocity(&case(0.0, 2.0)).unwrap();
        assert_eq!((row.dof, row.err_est), (218, None));
    }
}
