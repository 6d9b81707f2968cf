//! The fields around the Janus sphere (or a mesh-file body) on the 3D boundary-element solvers, behind
//! the field seam ([`FieldSolver`]): the set-up of one chi ([`SphereBem`]) and the solved
//! configuration ([`SphereFields`]).
//!
//! - **Concentration**: the Laplace BEM's representation formula
//!   ([`JanusSolution::exterior_concentration`]; a mesh-file body at Cartesian points,
//!   [`JanusSolution::exterior_concentration_at`]).
//! - **Velocities**: the sphere's Eq. 3 on the Laplace solution; a mesh-file body by the Stokes
//!   resistance route on its own mesh (Eq. 3 is sphere-only); with the flow also the resistance route
//!   on the Stokes mesh and the full route before and after the rigid-mode correction.
//! - **Flow**: the Laplace slip carried to the Stokes full route by [`JanusFlow`] (per-cap L2
//!   projection, by-parts degree-2 moments, rigid-mode correction to Eq. 3's velocity), then the
//!   boundary-integral representation ([`janus_bem::stokes::FlowField`]). On the uniform sphere the
//!   Stokes problem is a Janus mesh of [`SphereFieldOptions::stokes_level`] on the exact sphere with the
//!   recovered slip gradient; on a graded mesh or rim layers it is the Laplace mesh itself and, with rim
//!   layers, the slip takes the P2 interpolant's gradient (better there than the recovered one,
//!   docs/fields.md: near field 1.3e-2 against 2.4e-2 at beta = -2, 1.1e-2 against 4.3e-2 at
//!   beta = 1). A point the field evaluation rejects (inside the discrete surface) gets NaN.
//! - **Surface**: per node of the Laplace mesh the concentration, gradient and slip
//!   ([`crate::surface_field`]), with the Stokes traction when the flow was solved.
//!
//! The cap flux is an explicit setting ([`SphereFieldOptions::cap_flux`], default
//! [`CapFluxSource::Mesh`]): the flow pipeline is tuned to the mesh-solved cap flux; with the exact
//! meridian flux its per-cap P2 projection of the log-singular slip moves the higher moments (the
//! free-space field at r = 2 is 8e-3 off instead of 1e-3).
//!
//! No pointwise error: the values are those of one discretization ([`PointValues::error`] is `None`);
//! the full route's velocity carries its difference to the uncorrected full route as its estimate.
//!
//! Tested by: `crates/scene/tests/scene.rs` (the mask, the lab frame, Eq. A9 near the surface),
//! `crates/scene/tests/flow.rs` (`free_space_flow_matches_the_exact_squirmer_field`),
//! `crates/scene/tests/points.rs`, `crates/scene/tests/surface.rs`, `crates/scene/tests/stl.rs`.

use crate::error::ParticleError;
use crate::frame::{angles, Frame};
use crate::seam::field_solver::{placement, velocity_difference};
use crate::seam::CapFluxSource;
use crate::seam::{
    same_chi, Configuration, Estimate, FieldFrame, FieldInfo, FieldRequest, FieldSolver,
    FieldVelocities, PointValues,
};
use crate::stokes_route::{StokesMesh, StokesRoute};
use crate::surface_field::{surface_field, traction_at_nodes, SurfaceField};
use crate::{
    FlowSolution, JanusBem, JanusFlow, JanusSolution, MeshSpec, Singularity, SlipGradient,
};
use janus_bem::stokes::{FlowField, FlowOptions, RigidVelocity, StokesOptions};
use janus_bem::Order;
use janus_core::PlanarVelocity;
use janus_mesh::TriMesh;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::time::Instant;

/// Growth of the ring spacing per unit arc length away from the rim with rim layers (consecutive
/// layers about 1.5 times wider).
pub const RIM_LAYER_RATE: f64 = 0.5;

/// The meshes of the sphere's field solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereFieldOptions {
    /// Laplace mesh level (target edge `1.2 / 2^level`).
    pub level: u32,
    /// Level of the Stokes Janus mesh of the flow on the uniform sphere.
    pub stokes_level: u32,
    /// Grading toward the rim (1: uniform); above 1 the flow is solved on the Laplace mesh.
    pub grading: f64,
    /// Anisotropic rim layers at [`RIM_LAYER_RATE`] (the flow then on the Laplace mesh with the P2
    /// interpolant's slip gradient).
    pub rim_layers: bool,
    /// Where the cap flux is solved (default [`CapFluxSource::Mesh`]).
    pub cap_flux: CapFluxSource,
}

impl SphereFieldOptions {
    /// Uniform meshes at `level` (Laplace) and `stokes_level`, the cap flux in the mesh's solve.
    pub fn new(level: u32, stokes_level: u32) -> Self {
        Self {
            level,
            stokes_level,
            grading: 1.0,
            rim_layers: false,
            cap_flux: CapFluxSource::Mesh,
        }
    }

    /// The Laplace mesh these options describe.
    pub fn mesh_spec(&self) -> MeshSpec {
        let mut spec = MeshSpec::new(self.level);
        spec.flux_on_meridian = self.cap_flux == CapFluxSource::Meridian;
        spec.grading = self.grading;
        if self.rim_layers {
            spec.rim_layers = true;
            spec.grading_rate = RIM_LAYER_RATE;
        }
        spec
    }
}

/// The Laplace problem of one chi, assembled and factored: the built-in sphere or a mesh-file body.
#[derive(Debug)]
pub struct SphereBem {
    bem: JanusBem,
    /// `None` for a mesh-file body.
    options: Option<SphereFieldOptions>,
    setup_s: f64,
}

impl SphereBem {
    /// The unit sphere of balance `chi` meshed by `options`.
    pub fn new(chi: f64, options: &SphereFieldOptions) -> Result<Self, ParticleError> {
        let t = Instant::now();
        let bem = JanusBem::new(chi, &options.mesh_spec())?;
        Ok(Self {
            bem,
            options: Some(*options),
            setup_s: t.elapsed().as_secs_f64(),
        })
    }

    /// A body given by its flat mesh (caps labelled), solved with flat P1 elements; no flow.
    pub fn from_mesh(chi: f64, mesh: &TriMesh) -> Result<Self, ParticleError> {
        let t = Instant::now();
        let bem = JanusBem::from_mesh(chi, mesh, &MeshSpec::new(1).with_order(Order::Linear))?;
        Ok(Self {
            bem,
            options: None,
            setup_s: t.elapsed().as_secs_f64(),
        })
    }

    /// The Laplace problem.
    pub fn bem(&self) -> &JanusBem {
        &self.bem
    }
}

/// One configuration solved on a [`SphereBem`] (module doc).
#[derive(Debug)]
pub struct SphereFields<'a> {
    setup: &'a SphereBem,
    config: Configuration,
    frame: Frame,
    sol: JanusSolution<'a>,
    /// The Stokes problem and its full-route solution, when the flow was requested.
    flow: Option<(StokesRoute, FlowSolution)>,
    velocities: FieldVelocities,
    info: FieldInfo,
}

impl<'a> SphereFields<'a> {
    /// Solve `config` (its chi must be the set-up's) for what `request` asks: the Laplace problem
    /// always, the Stokes problem for the flow (the sphere only) or for a mesh-file body's velocity.
    pub fn new(
        setup: &'a SphereBem,
        config: &Configuration,
        request: &FieldRequest,
    ) -> Result<Self, ParticleError> {
        let bem = &setup.bem;
        same_chi(bem.chi(), config)?;
        let params = *config.params();
        let frame = Frame::new(config.theta());
        let (alpha, r) = placement(config);
        let mut info = FieldInfo {
            laplace_dof: bem.dofs(),
            laplace_setup_s: setup.setup_s,
            ..FieldInfo::default()
        };
        let t = Instant::now();
        let sol = bem.solve(Singularity {
            alpha,
            r,
            theta: config.theta(),
        })?;
        info.laplace_solve_s = t.elapsed().as_secs_f64();
        let opts = StokesOptions::default().fast_quadrature();
        let mut velocities = FieldVelocities::default();
        let Some(options) = setup.options else {
            if request.flow {
                return Err(ParticleError::NotSetUp {
                    what: "flow of a mesh-file body (the slip pipeline assumes the sphere)",
                });
            }
            if request.velocities {
                let t = Instant::now();
                let route = StokesRoute::with_mesh(bem, StokesMesh::Same, &opts)?;
                info.stokes_setup_s = t.elapsed().as_secs_f64();
                info.stokes_dof = route.problem().space().n_dofs();
                velocities.by_parts = Some(route.velocity(&sol, &params)?);
            }
            return Ok(Self {
                setup,
                config: *config,
                frame,
                sol,
                flow: None,
                velocities,
                info,
            });
        };
        if request.velocities {
            velocities.eq3 = Some(sol.velocity(&params)?);
        }
        let mut flow = None;
        if request.flow {
            let t = Instant::now();
            let mesh = if options.grading > 1.0 || options.rim_layers {
                StokesMesh::Same
            } else {
                StokesMesh::Janus {
                    level: options.stokes_level,
                    exact_sphere: true,
                }
            };
            let route = StokesRoute::with_mesh(bem, mesh, &opts)?;
            info.stokes_setup_s = t.elapsed().as_secs_f64();
            info.stokes_dof = route.problem().space().n_dofs();
            if request.velocities {
                velocities.by_parts = Some(route.velocity(&sol, &params)?);
            }
            let t = Instant::now();
            let gradient = if options.rim_layers {
                SlipGradient::Interpolant
            } else {
                SlipGradient::Recovered
            };
            let pipeline = JanusFlow::new(&route, &sol, params, gradient)?;
            let solution = pipeline.solve(&pipeline.target()?)?;
            info.stokes_solve_s = t.elapsed().as_secs_f64();
            let global = |v: &RigidVelocity| {
                let (ug, wg) = (frame.to_global(&v.u), frame.to_global(&v.omega));
                PlanarVelocity {
                    u_r: ug.x,
                    u_phi: ug.y,
                    omega_z: wg.z,
                }
            };
            let uncorrected = global(&solution.uncorrected);
            let full = global(&solution.corrected.velocity);
            velocities.full_uncorrected = Some(uncorrected);
            velocities.full = Some(Estimate::estimated(
                full,
                velocity_difference(&full, &uncorrected),
            ));
            flow = Some((route, solution));
        }
        Ok(Self {
            setup,
            config: *config,
            frame,
            sol,
            flow,
            velocities,
            info,
        })
    }

    /// The Laplace solution.
    pub fn solution(&self) -> &JanusSolution<'a> {
        &self.sol
    }
}

impl FieldSolver for SphereFields<'_> {
    fn configuration(&self) -> &Configuration {
        &self.config
    }

    fn info(&self) -> FieldInfo {
        self.info
    }

    fn velocities(&self) -> FieldVelocities {
        self.velocities
    }

    fn concentration(&self, points: &[Vector3<f64>]) -> Result<PointValues<f64>, ParticleError> {
        let t = Instant::now();
        let values = if self.setup.options.is_some() {
            let sph: Vec<(f64, f64, f64)> = points
                .iter()
                .map(|x| {
                    let m = self.frame.to_mesh(x);
                    let (ts, ps) = angles(&m);
                    (m.norm(), ts, ps)
                })
                .collect();
            self.sol.exterior_concentration(&sph)?
        } else {
            let xm: Vec<Vector3<f64>> = points.iter().map(|x| self.frame.to_mesh(x)).collect();
            self.sol.exterior_concentration_at(&xm)?
        };
        Ok(PointValues {
            values,
            error: None,
            time_s: t.elapsed().as_secs_f64(),
        })
    }

    fn flow(
        &self,
        points: &[Vector3<f64>],
        frame: FieldFrame,
    ) -> Result<PointValues<[f64; 3]>, ParticleError> {
        let Some((route, solution)) = &self.flow else {
            return Err(ParticleError::NotSetUp {
                what: "flow (the field solver was set up without it)",
            });
        };
        let full = &solution.corrected;
        let (um, wm) = (full.velocity.u, full.velocity.omega);
        let field = FlowField::new(route.problem(), full, &FlowOptions::default());
        let t = Instant::now();
        let lab: Vec<Option<Vector3<f64>>> = points
            .par_iter()
            .map(|x| field.velocity(&self.frame.to_mesh(x)).ok())
            .collect();
        let time_s = t.elapsed().as_secs_f64();
        let values = points
            .iter()
            .zip(&lab)
            .map(|(x, v)| match v {
                Some(v) => {
                    let v = match frame {
                        FieldFrame::Lab => *v,
                        FieldFrame::CoMoving => v - (um + wm.cross(&self.frame.to_mesh(x))),
                    };
                    let v = self.frame.to_global(&v);
                    [v.x, v.y, v.z]
                }
                None => [f64::NAN; 3],
            })
            .collect();
        Ok(PointValues {
            values,
            error: None,
            time_s,
        })
    }

    fn surface(&self) -> Result<Option<SurfaceField>, ParticleError> {
        let params = self.config.params();
        let lap = self.setup.bem.operator().space();
        let mut field = surface_field(&self.sol, lap, &self.frame, params.beta(), params.u0())?;
        if let Some((route, solution)) = &self.flow {
            field.traction = Some(traction_at_nodes(
                route.problem().space(),
                &solution.corrected.traction,
                lap,
                &self.frame,
            )?);
        }
        Ok(Some(field))
    }
}
