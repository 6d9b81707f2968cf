//! Evaluating a scene: the solves it needs and nothing more, then the grid in parallel.
//!
//! - Velocities: the series (Eq. 7) and the Laplace BEM with the reciprocal theorem (Eq. 3); with a flow
//!   request also the Stokes BEM's by-parts route and its full route.
//! - Concentration on the grid: the Laplace BEM representation formula
//!   ([`janus_particle::JanusSolution::exterior_concentration`]), optionally checked point by point
//!   against the series (Eq. A9).
//! - Flow on the grid: the Laplace slip carried to the Stokes full route by
//!   [`janus_particle::JanusFlow`] (per-cap L2 projection, by-parts degree-2 moments, rigid-mode
//!   correction to Eq. 3's velocity), then the boundary-integral representation
//!   ([`janus_bem::stokes::FlowField`]) at the fluid points. On a Janus Stokes mesh (exact sphere) the
//!   slip takes the recovered gradient; with `particle.rim_layers` (or a graded mesh) the Stokes problem
//!   is solved on the Laplace mesh itself and, with rim layers, the slip takes the P2 interpolant's
//!   gradient (better there than the recovered one, docs/fields.md).
//!
//! Grid points are `p = x R-hat + y phi-hat` from the particle centre (global frame), the scene's points
//! `p = (x, y, z)` in the same frame; both are evaluated in one pass (the grid's first). Points with
//! `|p| < 1 + 1e-9` are inside (masked, [`PointStatus::Inside`]); the point at the singularity is masked
//! ([`PointStatus::AtSingularity`]).
//!
//! A mesh-file particle (`particle.mesh`, [`crate::scene::ParticleMesh`]): the Laplace problem on its
//! flat P1 mesh ([`janus_particle::JanusBem::from_mesh`]), the velocities by the Stokes resistance route
//! on the same mesh (Eq. 3 is sphere-only), the concentration by the representation formula at Cartesian
//! points, the inside mask by the mesh's winding number (points within [`SURFACE_TOLERANCE`] times its
//! bounding-box diagonal of a triangle count as inside, [`janus_mesh::winding`]); no flow field. A
//! singularity inside or on the mesh is refused while the scene is read (`singularity.r`) and by the
//! solve ([`janus_mesh::MeshError::SingularityInside`]).
//!
//! A spheroid (`particle.shape = "spheroid"`): the axisymmetric solvers of
//! [`janus_particle::AxisymmetricStokesJanus::spheroid`], the velocities by the resistance route at any
//! Theta (and the full route), the grid and points fields by [`janus_particle::SpheroidFields`] (on the
//! axis or in free space), the inside mask by the spheroid's equation; the series row is the unit
//! sphere's, a reference only.
//!
//! Surface fields ([`crate::surface`]) come from the Laplace solution's nodal values; the traction is
//! added only when the flow was solved anyway.
//!
//! Tested by: `crates/scene/tests/scene.rs`
//! (`flow_scene_masks_inside_and_carries_the_particle_velocity_far_away`: the mask and the lab frame;
//! `concentration_field_near_the_surface_matches_the_series`: Eq. A9), `crates/scene/tests/points.rs`
//! (`points_match_the_grid_and_the_series`: grid and points in one frame), `crates/scene/tests/flow.rs`
//! (`free_space_flow_matches_the_exact_squirmer_field`), `crates/scene/tests/spheroid.rs`
//! (`spheroid_scene_runs_on_the_axisymmetric_solvers`).

use crate::error::SceneError;
use crate::scene::{FlowFrame, GridSpec, ParticleShape, PointsSpec, Scene};
use crate::squirmer::series_squirmer;
use crate::surface::{surface_field, traction_at_nodes, SurfaceField};
use janus_bem::stokes::{FlowField, FlowOptions, RigidVelocity, StokesOptions};
use janus_bem::Order;
use janus_core::{JanusParams, PlanarVelocity};
use janus_mesh::winding::{containment, Containment, SURFACE_TOLERANCE};
use janus_particle::frame::{angles, Frame};
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{
    AxisymmetricStokesJanus, FieldFrame, FlowSolution, JanusBem, JanusFlow, MeshSpec, Singularity,
    SlipGradient, SpheroidFields,
};
use janus_series::concentration::{concentration_at_position, Placement};
use janus_series::{JanusBalance, JanusParticle, SeriesOptions, Truncation};
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use std::time::Instant;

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

/// Status of a point `p` (global frame, from the particle centre) with the singularity at `-R R-hat`:
/// [`PointStatus::Inside`] for `|p| < 1 + 1e-9`, [`PointStatus::AtSingularity`] within `1e-9` of it,
/// else [`PointStatus::Fluid`].
pub fn point_status(p: &Vector3<f64>, sing_r: Option<f64>) -> PointStatus {
    if p.norm() < 1.0 + 1e-9 {
        PointStatus::Inside
    } else if sing_r.is_some_and(|r| (p - Vector3::new(-r, 0.0, 0.0)).norm() < 1e-9) {
        PointStatus::AtSingularity
    } else {
        PointStatus::Fluid
    }
}

/// Status of every grid point (row-major, [`point_status`] in the plane z = 0).
pub fn grid_status(g: &GridSpec, sing_r: Option<f64>) -> Vec<PointStatus> {
    (0..g.nx * g.ny)
        .map(|k| {
            let (x, y) = g.point(k % g.nx, k / g.nx);
            point_status(&Vector3::new(x, y, 0.0), sing_r)
        })
        .collect()
}

/// Growth of the ring spacing per unit arc length away from the rim with `particle.rim_layers`
/// (consecutive layers about 1.5 times wider).
pub const RIM_LAYER_RATE: f64 = 0.5;

/// Run a scene: only the solves and evaluations it requests.
pub fn run(scene: &Scene) -> Result<SceneResult, SceneError> {
    let p = &scene.particle;
    if let ParticleShape::Spheroid { aspect } = p.shape {
        return run_spheroid(scene, aspect);
    }
    let (alpha, r) = scene.placement();
    let mut times = StageTimes::default();
    let series_v = JanusParticle::new(p.chi, p.beta, p.u0)?.velocity(
        alpha,
        r,
        p.theta,
        &SeriesOptions::default(),
    )?;
    let mut velocities = VelocityReport {
        series: PlanarVelocity {
            u_r: series_v.velocity.u_r,
            u_phi: series_v.velocity.u_phi,
            omega_z: series_v.velocity.omega_z,
        },
        series_err_bound: series_v.err_bound,
        bem_eq3: None,
        stokes_by_parts: None,
        stokes_full_uncorrected: None,
        stokes_full: None,
    };
    let grid = scene.grid.as_ref();
    let frame = Frame::new(p.theta);

    let flow_asked = grid.is_some_and(|g| g.flow) || scene.points.as_ref().is_some_and(|q| q.flow);
    if let (Some(m), true) = (&p.mesh, flow_asked) {
        return Err(SceneError::Unsupported(format!(
            "particle mesh {}: the flow field is available for the built-in sphere only (the slip pipeline assumes it); for a mesh-file particle ask for the concentration, the velocities (Stokes resistance route) or the surface fields (`janus field`)",
            m.path.display()
        )));
    }
    let t = Instant::now();
    let bem = match &p.mesh {
        Some(m) => {
            JanusBem::from_mesh(p.chi, &m.mesh, &MeshSpec::new(1).with_order(Order::Linear))?
        }
        None => {
            // The flow pipeline (slip projection, by-parts moments, rigid-mode correction) is tuned to
            // the mesh-solved cap flux: with the exact meridian flux its per-cap P2 projection of the
            // log-singular slip moves the higher moments (the free-space field at r = 2 is 8e-3 off
            // instead of 1e-3), so scenes keep the flux in the mesh's solve.
            let mut spec = MeshSpec::new(p.mesh_level).flux_on_mesh();
            spec.grading = p.grading;
            if p.rim_layers {
                spec.rim_layers = true;
                spec.grading_rate = RIM_LAYER_RATE;
            }
            JanusBem::new(p.chi, &spec)?
        }
    };
    times.laplace_setup_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let sol = bem.solve(Singularity {
        alpha,
        r,
        theta: p.theta,
    })?;
    times.laplace_solve_s = t.elapsed().as_secs_f64();
    let mut dofs = (bem.dofs(), 0);
    if scene.velocities {
        if p.mesh.is_none() {
            velocities.bem_eq3 = Some(sol.velocity(&JanusParams::new(p.chi, p.beta, p.u0)?)?);
        } else {
            // A general body: the Stokes resistance route on the particle's own mesh (Eq. 3 is
            // sphere-only).
            let t = Instant::now();
            let opts = StokesOptions::default().fast_quadrature();
            let route = StokesRoute::with_mesh(&bem, StokesMesh::Same, &opts)?;
            times.stokes_setup_s = t.elapsed().as_secs_f64();
            dofs.1 = route.problem().space().n_dofs();
            velocities.stokes_by_parts =
                Some(route.velocity(&sol, &JanusParams::new(p.chi, p.beta, p.u0)?)?);
        }
    }
    let mut surface = if scene.surface {
        Some(surface_field(
            &sol,
            bem.operator().space(),
            &frame,
            p.beta,
            p.u0,
        )?)
    } else {
        None
    };

    // Evaluation points (global frame): the grid's (z = 0, row-major), then the points set's.
    let sing_r = scene.singularity.map(|s| s.r);
    let n_grid = grid.map_or(0, |g| g.nx * g.ny);
    let mut pts: Vec<Vector3<f64>> = Vec::with_capacity(n_grid);
    if let Some(g) = grid {
        pts.extend((0..n_grid).map(|k| {
            let (x, y) = g.point(k % g.nx, k / g.nx);
            Vector3::new(x, y, 0.0)
        }));
    }
    if let Some(ps) = &scene.points {
        pts.extend(ps.points.iter().map(|q| Vector3::new(q[0], q[1], q[2])));
    }
    let status: Vec<PointStatus> = match &p.mesh {
        Some(m) => pts
            .par_iter()
            .map(|q| {
                let tol = SURFACE_TOLERANCE * m.mesh.bounding_box_diagonal();
                if containment(&m.mesh, &Point3::from(frame.to_mesh(q)), tol)
                    != Containment::Outside
                {
                    PointStatus::Inside
                } else {
                    match point_status(q, sing_r) {
                        PointStatus::Inside => PointStatus::Fluid,
                        st => st,
                    }
                }
            })
            .collect(),
        None => pts.iter().map(|q| point_status(q, sing_r)).collect(),
    };
    // What each point asks for: (concentration, flow, series check, co-moving frame).
    let ask: Vec<(bool, bool, bool, bool)> = (0..pts.len())
        .map(|k| {
            let f = if k < n_grid {
                grid.map(|g| (g.concentration, g.flow, g.series_check, g.frame))
            } else {
                scene
                    .points
                    .as_ref()
                    .map(|p| (p.concentration, p.flow, p.series_check, p.frame))
            };
            f.map_or((false, false, false, false), |(c, u, s, fr)| {
                (c, u, s, fr == FlowFrame::CoMoving)
            })
        })
        .collect();
    let fluid = |k: &usize| status[*k] == PointStatus::Fluid;
    let c_idx: Vec<usize> = (0..pts.len()).filter(fluid).filter(|&k| ask[k].0).collect();
    let u_idx: Vec<usize> = (0..pts.len()).filter(fluid).filter(|&k| ask[k].1).collect();
    let mut c_all = vec![f64::NAN; pts.len()];
    let mut cs_all = vec![f64::NAN; pts.len()];
    if !c_idx.is_empty() {
        let sph: Vec<(f64, f64, f64)> = c_idx
            .iter()
            .map(|&k| {
                let m = frame.to_mesh(&pts[k]);
                let (ts, ps) = angles(&m);
                (m.norm(), ts, ps)
            })
            .collect();
        let t = Instant::now();
        let cv = if p.mesh.is_some() {
            let xm: Vec<Vector3<f64>> = c_idx.iter().map(|&k| frame.to_mesh(&pts[k])).collect();
            sol.exterior_concentration_at(&xm)?
        } else {
            sol.exterior_concentration(&sph)?
        };
        times.concentration_s = t.elapsed().as_secs_f64();
        for (&k, v) in c_idx.iter().zip(&cv) {
            c_all[k] = *v;
        }
        let s_idx: Vec<usize> = (0..c_idx.len()).filter(|&i| ask[c_idx[i]].2).collect();
        if !s_idx.is_empty() {
            let balance = JanusBalance::new(p.chi)?;
            let placement = Placement {
                alpha,
                r,
                theta: p.theta,
            };
            let t = Instant::now();
            // From the global-frame position itself (particle centre at the origin, singularity at
            // -R R-hat): its distance from the singularity and 1 + R-hat . n keep their digits next to
            // the singularity and next to contact, which the mesh-frame angles would not.
            let sv: Vec<f64> = s_idx
                .par_iter()
                .map(|&i| {
                    let q = pts[c_idx[i]];
                    concentration_at_position(
                        balance,
                        placement,
                        [q.x, q.y, q.z],
                        Truncation::default(),
                    )
                    .map(|c| c.value)
                })
                .collect::<Result<_, _>>()?;
            times.series_s = t.elapsed().as_secs_f64();
            for (&i, v) in s_idx.iter().zip(&sv) {
                cs_all[c_idx[i]] = *v;
            }
        }
    }
    let deviation_over = |range: std::ops::Range<usize>| {
        let mut d = SeriesDeviation {
            max_abs: 0.0,
            max_abs_near: 0.0,
            max_series: 0.0,
            points: 0,
        };
        for k in range {
            let (b, s) = (c_all[k], cs_all[k]);
            if !(b.is_finite() && s.is_finite()) {
                continue;
            }
            let e = (b - s).abs();
            d.points += 1;
            d.max_abs = d.max_abs.max(e);
            if pts[k].norm() <= 1.2 {
                d.max_abs_near = d.max_abs_near.max(e);
            }
            d.max_series = d.max_series.max(s.abs());
        }
        (d.points > 0).then_some(d)
    };
    let deviation = deviation_over(0..n_grid);
    let points_deviation = deviation_over(n_grid..pts.len());

    let mut u_all = vec![[f64::NAN; 3]; pts.len()];
    let mut flow_deviation = None;
    if !u_idx.is_empty() {
        let t = Instant::now();
        let opts = StokesOptions::default().fast_quadrature();
        let mesh = if p.grading > 1.0 || p.rim_layers {
            StokesMesh::Same
        } else {
            StokesMesh::Janus {
                level: p.stokes_level,
                exact_sphere: true,
            }
        };
        let route = StokesRoute::with_mesh(&bem, mesh, &opts)?;
        times.stokes_setup_s = t.elapsed().as_secs_f64();
        let problem = route.problem();
        dofs.1 = problem.space().n_dofs();
        if scene.velocities {
            velocities.stokes_by_parts =
                Some(route.velocity(&sol, &JanusParams::new(p.chi, p.beta, p.u0)?)?);
        }
        let t = Instant::now();
        // On rim layers (the Laplace mesh carries the flow) the P2 interpolant's gradient beats the
        // recovered one (docs/fields.md: near field 1.3e-2 against 2.4e-2 at beta = -2, 1.1e-2
        // against 4.3e-2 at beta = 1).
        let gradient = if p.rim_layers {
            SlipGradient::Interpolant
        } else {
            SlipGradient::Recovered
        };
        let params = JanusParams::new(p.chi, p.beta, p.u0)?;
        let flow = JanusFlow::new(&route, &sol, params, gradient)?;
        let FlowSolution {
            uncorrected: first,
            corrected: full,
        } = flow.solve(&flow.target()?)?;
        times.stokes_solve_s = t.elapsed().as_secs_f64();
        if let Some(sf) = surface.as_mut() {
            let lap = bem.operator().space();
            sf.traction = Some(traction_at_nodes(
                problem.space(),
                &full.traction,
                lap,
                &frame,
            )?);
        }
        let global = |v: &RigidVelocity| {
            let (ug, wg) = (frame.to_global(&v.u), frame.to_global(&v.omega));
            PlanarVelocity {
                u_r: ug.x,
                u_phi: ug.y,
                omega_z: wg.z,
            }
        };
        velocities.stokes_full_uncorrected = Some(global(&first));
        velocities.stokes_full = Some(global(&full.velocity));
        let (um, wm) = (full.velocity.u, full.velocity.omega);
        let field = FlowField::new(problem, &full, &FlowOptions::default());
        let t = Instant::now();
        // Lab-frame flow, mesh frame, at the requested fluid points.
        let lab: Vec<Option<Vector3<f64>>> = u_idx
            .par_iter()
            .map(|&k| field.velocity(&frame.to_mesh(&pts[k])).ok())
            .collect();
        times.flow_s = t.elapsed().as_secs_f64();
        for (&k, v) in u_idx.iter().zip(&lab) {
            if let Some(v) = v {
                let m = frame.to_mesh(&pts[k]);
                let v = if ask[k].3 {
                    v - (um + wm.cross(&m))
                } else {
                    *v
                };
                let v = frame.to_global(&v);
                u_all[k] = [v.x, v.y, v.z];
            }
        }
        let grid_u: Vec<(usize, &Option<Vector3<f64>>)> = u_idx
            .iter()
            .zip(&lab)
            .filter(|(&k, _)| k < n_grid && ask[k].2)
            .map(|(&k, v)| (k, v))
            .collect();
        if scene.singularity.is_none() && !grid_u.is_empty() {
            let t = Instant::now();
            let sq = series_squirmer(p.chi, p.beta, p.u0, 500, 1500)?;
            let exact: Vec<Vector3<f64>> = grid_u
                .par_iter()
                .map(|&(k, _)| sq.velocity(&frame.to_mesh(&pts[k])))
                .collect();
            let rim_angle = (-p.chi).acos();
            let rims = [p.theta + rim_angle, p.theta - rim_angle].map(|a| (a.cos(), a.sin()));
            let xy = |k: usize| (pts[k].x, pts[k].y);
            let far_max = grid_u
                .iter()
                .zip(&exact)
                .filter(|((k, _), _)| {
                    let (x, y) = xy(*k);
                    x.hypot(y) >= 1.2
                })
                .map(|(_, v)| v.norm())
                .fold(0.0f64, f64::max);
            let scale = far_max;
            let mut d = FlowDeviation {
                far: 0.0,
                near: 0.0,
                rim: 0.0,
                scale,
            };
            for (&(k, v), e) in grid_u.iter().zip(&exact) {
                let Some(v) = v else { continue };
                let (x, y) = xy(k);
                if x.hypot(y) < 1.02 {
                    continue;
                }
                let err = (v - e).norm() / scale;
                let by_rim = rims.iter().any(|&(rx, ry)| (x - rx).hypot(y - ry) < 0.15);
                let slot = if by_rim {
                    &mut d.rim
                } else if x.hypot(y) < 1.2 {
                    &mut d.near
                } else {
                    &mut d.far
                };
                *slot = slot.max(err);
            }
            flow_deviation = Some(d);
            times.series_s += t.elapsed().as_secs_f64();
        }
    }
    let out_grid = grid.map(|g| GridField {
        spec: g.clone(),
        status: status[..n_grid].to_vec(),
        c: g.concentration.then(|| c_all[..n_grid].to_vec()),
        c_series: (g.concentration && g.series_check).then(|| cs_all[..n_grid].to_vec()),
        u: g.flow.then(|| u_all[..n_grid].to_vec()),
    });
    let out_points = scene.points.as_ref().map(|ps| PointsField {
        spec: ps.clone(),
        status: status[n_grid..].to_vec(),
        c: ps.concentration.then(|| c_all[n_grid..].to_vec()),
        c_series: (ps.concentration && ps.series_check).then(|| cs_all[n_grid..].to_vec()),
        u: ps.flow.then(|| u_all[n_grid..].to_vec()),
    });
    Ok(SceneResult {
        scene: scene.clone(),
        velocities,
        grid: out_grid,
        points: out_points,
        surface,
        deviation,
        points_deviation,
        flow_deviation,
        dofs,
        times,
    })
}

/// A spheroid scene (`particle.shape = "spheroid"`): the axisymmetric solvers of
/// [`janus_particle::AxisymmetricStokesJanus::spheroid`]. Velocities by the resistance route at any
/// Theta (and the full route when the fields are solved or the velocities asked); the grid and points
/// fields through [`janus_particle::SpheroidFields`] (on-axis singularity or free space, checked when
/// the scene is read). The series row is the unit sphere's of the same chi, a reference only (NaN when
/// the singularity lies inside the unit sphere).
fn run_spheroid(scene: &Scene, aspect: f64) -> Result<SceneResult, SceneError> {
    let p = &scene.particle;
    let (alpha, r) = scene.placement();
    let mut times = StageTimes::default();
    let params = JanusParams::new(p.chi, p.beta, p.u0)?;
    let janus = AxisymmetricStokesJanus::spheroid(aspect, p.chi)?;
    times.laplace_setup_s = janus.timings().laplace_s;
    times.stokes_setup_s = janus.timings().stokes_s;
    let nan = PlanarVelocity::new(f64::NAN, f64::NAN, f64::NAN);
    let (series, series_err_bound) = if r > 1.0 {
        let v = JanusParticle::new(p.chi, p.beta, p.u0)?.velocity(
            alpha,
            r,
            p.theta,
            &SeriesOptions::default(),
        )?;
        (
            PlanarVelocity::new(v.velocity.u_r, v.velocity.u_phi, v.velocity.omega_z),
            v.err_bound,
        )
    } else {
        (nan, f64::NAN)
    };
    let t = Instant::now();
    let by_parts = janus.resistance_velocity(&params, alpha, r, p.theta)?;
    times.laplace_solve_s = t.elapsed().as_secs_f64();
    let grid = scene.grid.as_ref();
    let n_grid = grid.map_or(0, |g| g.nx * g.ny);
    let mut pts: Vec<Vector3<f64>> = Vec::with_capacity(n_grid);
    if let Some(g) = grid {
        pts.extend((0..n_grid).map(|k| {
            let (x, y) = g.point(k % g.nx, k / g.nx);
            Vector3::new(x, y, 0.0)
        }));
    }
    if let Some(ps) = &scene.points {
        pts.extend(ps.points.iter().map(|q| Vector3::new(q[0], q[1], q[2])));
    }
    let sing_r = scene.singularity.map(|s| s.r);
    let status: Vec<PointStatus> = pts
        .iter()
        .map(|q| {
            if p.shape.contains(p.theta, [q.x, q.y, q.z]) {
                PointStatus::Inside
            } else {
                match point_status(q, sing_r) {
                    PointStatus::Inside => PointStatus::Fluid,
                    st => st,
                }
            }
        })
        .collect();
    // What each point asks for: (concentration, flow, frame).
    let ask: Vec<(bool, bool, FieldFrame)> = (0..pts.len())
        .map(|k| {
            let f = if k < n_grid {
                grid.map(|g| (g.concentration, g.flow, g.frame))
            } else {
                scene
                    .points
                    .as_ref()
                    .map(|q| (q.concentration, q.flow, q.frame))
            };
            f.map_or((false, false, FieldFrame::Lab), |(c, u, fr)| {
                let frame = match fr {
                    FlowFrame::Lab => FieldFrame::Lab,
                    FlowFrame::CoMoving => FieldFrame::CoMoving,
                };
                (c, u, frame)
            })
        })
        .collect();
    let any_field = ask.iter().any(|a| a.0 || a.1);
    let mut c_all = vec![f64::NAN; pts.len()];
    let mut u_all = vec![[f64::NAN; 3]; pts.len()];
    let mut full = None;
    if any_field {
        let t = Instant::now();
        let fields = SpheroidFields::new(&janus, &params, alpha, r, p.theta)?;
        times.stokes_solve_s = t.elapsed().as_secs_f64();
        full = Some(fields.velocity());
        let fluid = |k: &usize| status[*k] == PointStatus::Fluid;
        let c_idx: Vec<usize> = (0..pts.len()).filter(fluid).filter(|&k| ask[k].0).collect();
        let u_idx: Vec<usize> = (0..pts.len()).filter(fluid).filter(|&k| ask[k].1).collect();
        let t = Instant::now();
        let cv: Vec<f64> = c_idx
            .par_iter()
            .map(|&k| fields.concentration(&pts[k]))
            .collect::<Result<_, _>>()?;
        times.concentration_s = t.elapsed().as_secs_f64();
        for (&k, v) in c_idx.iter().zip(&cv) {
            c_all[k] = *v;
        }
        let t = Instant::now();
        let uv: Vec<Vector3<f64>> = u_idx
            .par_iter()
            .map(|&k| fields.flow(&pts[k], ask[k].2))
            .collect::<Result<_, _>>()?;
        times.flow_s = t.elapsed().as_secs_f64();
        for (&k, v) in u_idx.iter().zip(&uv) {
            u_all[k] = [v.x, v.y, v.z];
        }
    } else if scene.velocities {
        let t = Instant::now();
        full = Some(janus.velocity(&params, alpha, r, p.theta)?.full);
        times.stokes_solve_s = t.elapsed().as_secs_f64();
    }
    let out_grid = grid.map(|g| GridField {
        spec: g.clone(),
        status: status[..n_grid].to_vec(),
        c: g.concentration.then(|| c_all[..n_grid].to_vec()),
        c_series: None,
        u: g.flow.then(|| u_all[..n_grid].to_vec()),
    });
    let out_points = scene.points.as_ref().map(|ps| PointsField {
        spec: ps.clone(),
        status: status[n_grid..].to_vec(),
        c: ps.concentration.then(|| c_all[n_grid..].to_vec()),
        c_series: None,
        u: ps.flow.then(|| u_all[n_grid..].to_vec()),
    });
    Ok(SceneResult {
        scene: scene.clone(),
        velocities: VelocityReport {
            series,
            series_err_bound,
            bem_eq3: None,
            stokes_by_parts: Some(by_parts),
            stokes_full_uncorrected: None,
            stokes_full: full,
        },
        grid: out_grid,
        points: out_points,
        surface: None,
        deviation: None,
        points_deviation: None,
        flow_deviation: None,
        dofs: (janus.source_nodes(), 3 * janus.nodes()),
        times,
    })
}
