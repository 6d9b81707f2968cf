//! Evaluating a scene: the solves it needs and nothing more, then the grid in parallel.
//!
//! - Velocities: the series (Eq. 7) and the Laplace BEM with the reciprocal theorem (Eq. 3); with a flow
//!   request also the Stokes BEM's by-parts route and its full route.
//! - Concentration on the grid: the Laplace BEM representation formula
//!   ([`janus_particle::JanusSolution::exterior_concentration`]), optionally checked point by point
//!   against the series (Eq. A9).
//! - Flow on the grid: the Laplace slip `u_s = -2 (b/b_e) grad_s C U0`, with each cap's own recovered
//!   gradient and mobility ([`JanusSolution::slip_on_cap`]), L2-projected onto the P2 functions
//!   of a Janus Stokes mesh (exact sphere) that are continuous within each cap and doubled on the rim
//!   ([`element_slip`] with [`ElementSlip::CapProjected`]: the slip keeps its jump at the rim and each
//!   cap's moments), given the by-parts degree-2 moments (stresslet; [`moment_corrected_slip`]) and
//!   corrected by rigid-mode slips so that it drives Eq. 3's velocity ([`flow_target`],
//!   [`corrected_element_slip`]): the recovered gradient's moments are off by a few per cent next to
//!   the rim, where `C` is log-singular (2.5 % in `U`, 3.4 % in `B2` at level 2), while the by-parts
//!   moments need `C` only. Then the full Stokes route with
//!   the discontinuous slip ([`janus_bem::stokes::SlipData::PerElement`],
//!   [`janus_bem::stokes::StokesProblem::solve_full`]) and the boundary-integral representation, each
//!   element integrating its own surface velocity ([`janus_bem::stokes::FlowField`]); all of it in
//!   [`scene_flow`]. With `particle.rim_layers` the Stokes problem is solved on the layered Laplace mesh
//!   itself and the slip takes the P2 interpolant's gradient (better there than the recovered one,
//!   docs/fields.md). The former
//!   continuous route ([`projected_slip`], [`corrected_slip`]) cannot carry the jump; it is kept for
//!   comparison (`docs/fields.md`).
//!
//! Grid points are `p = x R-hat + y phi-hat` from the particle centre (global frame), the scene's points
//! `p = (x, y, z)` in the same frame; both are evaluated in one pass (the grid's first). Points with
//! `|p| < 1 + 1e-9` are inside (masked, status 1); the point at the singularity is masked (status 2).
//!
//! A mesh-file particle (`particle.mesh`, [`crate::scene::ParticleMesh`]): the Laplace problem on its
//! flat P1 mesh ([`janus_particle::JanusBem::from_mesh`]), the velocities by the Stokes resistance route
//! on the same mesh (Eq. 3 is sphere-only), the concentration by the representation formula at Cartesian
//! points, the inside mask by the mesh's winding number; no flow field.
//!
//! Surface fields ([`crate::surface`]) come from the Laplace solution's nodal values; the traction is
//! added only when the flow was solved anyway.

use crate::error::SceneError;
use crate::scene::{FlowFrame, GridSpec, PointsSpec, Scene};
use crate::squirmer::Squirmer;
use crate::surface::{inside_mesh, surface_field, traction_at_nodes, SurfaceField};
use janus_bem::stokes::adjoint::MassMatrix;
use janus_bem::stokes::{
    FlowField, FlowOptions, RigidVelocity, SlipData, StokesOptions, StokesProblem, SurfacePoint,
    TractionSolution,
};
use janus_bem::Order;
use janus_core::PlanarVelocity;
use janus_particle::frame::{angles, Frame};
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{JanusBem, JanusSolution, MeshSpec, Singularity, SlipGradient};
use janus_series::concentration::{concentration, Placement};
use janus_series::{FieldPoint, JanusBalance, JanusParticle, SeriesOptions, Truncation};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::time::Instant;

/// Point status: in the fluid.
pub const FLUID: u8 = 0;
/// Point status: inside (or on) the particle.
pub const INSIDE: u8 = 1;
/// Point status: at the singularity.
pub const AT_SINGULARITY: u8 = 2;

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
    /// Status per point ([`FLUID`], [`INSIDE`], [`AT_SINGULARITY`]).
    pub status: Vec<u8>,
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
    /// Status per point ([`FLUID`], [`INSIDE`], [`AT_SINGULARITY`]).
    pub status: Vec<u8>,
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
/// [`INSIDE`] for `|p| < 1 + 1e-9`, [`AT_SINGULARITY`] within `1e-9` of it, else [`FLUID`].
pub fn point_status(p: &Vector3<f64>, sing_r: Option<f64>) -> u8 {
    if p.norm() < 1.0 + 1e-9 {
        INSIDE
    } else if sing_r.is_some_and(|r| (p - Vector3::new(-r, 0.0, 0.0)).norm() < 1e-9) {
        AT_SINGULARITY
    } else {
        FLUID
    }
}

/// Status of every grid point (row-major, [`point_status`] in the plane z = 0).
pub fn grid_status(g: &GridSpec, sing_r: Option<f64>) -> Vec<u8> {
    (0..g.nx * g.ny)
        .map(|k| {
            let (x, y) = g.point(k % g.nx, k / g.nx);
            point_status(&Vector3::new(x, y, 0.0), sing_r)
        })
        .collect()
}

/// The nodal slip (mesh frame, units of `U0`) at Stokes node `q` for the full route: the Laplace BEM's
/// recovered `-2 (b/b_e) grad_s C u0`; at rim nodes the mean of the two one-sided values.
pub fn nodal_slip(
    sol: &JanusSolution<'_>,
    frame: &Frame,
    chi: f64,
    beta: f64,
    u0: f64,
    q: &SurfacePoint,
) -> Vector3<f64> {
    let (ts, ps) = angles(&q.x);
    let one = |t: f64| {
        sol.slip(t, ps, beta)
            .map(|s| frame.to_mesh(&s) * u0)
            .unwrap_or_else(|_| Vector3::repeat(f64::NAN))
    };
    if (ts.cos() + chi).abs() < 1e-9 {
        (one(ts - 1e-7) + one(ts + 1e-7)) * 0.5
    } else {
        one(ts)
    }
}

/// The L2 projection of the Laplace BEM slip `-2 (b/b_e) grad_s C u0` onto the Stokes space's continuous
/// nodal functions (mesh frame): `M s = int phi_j u_s dS` on the Stokes surface rule. Keeps the slip's
/// moments (hence `U`, `Omega` and the stresslet) that the nodal interpolant of a slip jumping at the rim
/// misses.
pub fn projected_slip(
    problem: &StokesProblem,
    sol: &JanusSolution<'_>,
    frame: &Frame,
    beta: f64,
    u0: f64,
) -> Result<Vec<Vector3<f64>>, SceneError> {
    let space = problem.space();
    let rule = problem.surface_rule();
    let vals: Vec<Vector3<f64>> = rule
        .par_iter()
        .map(|q| {
            let (ts, ps) = angles(&q.point.x);
            sol.slip(ts, ps, beta).map(|s| frame.to_mesh(&s) * u0)
        })
        .collect::<Result<_, _>>()?;
    let n = space.n_dofs();
    let nb = space.order().nodes();
    let mut b = vec![vec![0.0; n]; 3];
    for (q, v) in rule.iter().zip(&vals) {
        let dofs = &space.elements()[q.point.element];
        for a in 0..nb {
            for (c, bc) in b.iter_mut().enumerate() {
                bc[dofs[a]] += q.w * q.shape[a] * v[c];
            }
        }
    }
    let m = MassMatrix::new(space, rule);
    let mut out = vec![Vector3::zeros(); n];
    for (c, bc) in b.iter().enumerate() {
        let x = m.solve(bc, 1e-13)?;
        for (o, xv) in out.iter_mut().zip(&x) {
            o[c] = *xv;
        }
    }
    Ok(out)
}

/// `slip` (nodal, mesh frame) plus the rigid-mode correction that moves the velocities it drives from
/// `current` to `target` (on the unit sphere: `-(3/2) (I - n n) dU - dOmega x n`, which changes `U` by `dU`
/// and `Omega` by `dOmega` and nothing else at first order). `target` comes from the by-parts route,
/// which does not differentiate `C`; the recovered slip's moments are off near the rim.
pub fn corrected_slip(
    problem: &StokesProblem,
    slip: &[Vector3<f64>],
    current: &RigidVelocity,
    target: &RigidVelocity,
) -> Vec<Vector3<f64>> {
    let du = target.u - current.u;
    let dw = target.omega - current.omega;
    let x0 = problem.options().centre;
    problem
        .space()
        .nodes()
        .iter()
        .zip(slip)
        .map(|(p, s)| {
            let n = (p.coords - x0).normalize();
            s - (du - n * n.dot(&du)) * 1.5 - dw.cross(&n)
        })
        .collect()
}

/// How [`element_slip`] represents the slip on each element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementSlip {
    /// The one-sided Laplace slip at the element's own nodes.
    Interpolated,
    /// The element-wise L2 projection onto the element's P2 functions (on the Stokes surface rule):
    /// keeps every element's moments of the slip; discontinuous at every element edge.
    Projected,
    /// The L2 projection onto the P2 functions continuous within each cap and doubled on the rim
    /// (on the Stokes surface rule): keeps each cap's moments, jumps only at the rim.
    CapProjected,
}

/// The Laplace BEM slip `-2 (b/b_e) grad_s C u0` at `x` (mesh frame) seen from one cap
/// ([`JanusSolution::slip_on_cap`]), in the mesh frame.
fn one_sided_slip(
    sol: &JanusSolution<'_>,
    frame: &Frame,
    beta: f64,
    u0: f64,
    x: &Vector3<f64>,
    emitting: bool,
    gradient: SlipGradient,
) -> Result<Vector3<f64>, SceneError> {
    let (ts, ps) = angles(x);
    Ok(frame.to_mesh(&sol.slip_on_cap(ts, ps, beta, emitting, gradient)?) * u0)
}

/// The slip (mesh frame, units of `U0`) at each Stokes element's own nodes, discontinuous at the rim
/// (input of [`SlipData::PerElement`]): every element takes the Laplace slip of its own cap (the cap of
/// its centre, `z > -chi` emitting), so the mobility jump and the one-sided gradients are kept.
/// [`SlipGradient::Interpolant`] needs a projection ([`ElementSlip::Projected`] or
/// [`ElementSlip::CapProjected`]): their points are inside the elements, so on a Stokes mesh equal to the
/// Laplace mesh each element sees its own Laplace element's gradient.
#[allow(clippy::too_many_arguments)]
pub fn element_slip(
    problem: &StokesProblem,
    sol: &JanusSolution<'_>,
    frame: &Frame,
    chi: f64,
    beta: f64,
    u0: f64,
    kind: ElementSlip,
    gradient: SlipGradient,
) -> Result<Vec<[Vector3<f64>; 6]>, SceneError> {
    let space = problem.space();
    let nb = space.order().nodes();
    let ne = space.elements().len();
    let emitting: Vec<bool> = space.prepared().iter().map(|p| p.centre.z > -chi).collect();
    match kind {
        ElementSlip::CapProjected => {
            cap_projected(problem, sol, frame, beta, u0, &emitting, gradient)
        }
        ElementSlip::Interpolated => (0..ne)
            .into_par_iter()
            .map(|e| {
                let mut out = [Vector3::zeros(); 6];
                for (a, o) in out.iter_mut().enumerate().take(nb) {
                    let x = space.nodes()[space.elements()[e][a]].coords;
                    *o = one_sided_slip(sol, frame, beta, u0, &x, emitting[e], gradient)?;
                }
                Ok(out)
            })
            .collect(),
        ElementSlip::Projected => {
            let mut by_element = vec![Vec::new(); ne];
            for q in problem.surface_rule() {
                by_element[q.point.element].push(q);
            }
            by_element
                .par_iter()
                .enumerate()
                .map(|(e, qs)| {
                    let mut m = nalgebra::DMatrix::<f64>::zeros(nb, nb);
                    let mut b = nalgebra::DMatrix::<f64>::zeros(nb, 3);
                    for q in qs {
                        let v = one_sided_slip(
                            sol,
                            frame,
                            beta,
                            u0,
                            &q.point.x,
                            emitting[e],
                            gradient,
                        )?;
                        for i in 0..nb {
                            for j in 0..nb {
                                m[(i, j)] += q.w * q.shape[i] * q.shape[j];
                            }
                            for c in 0..3 {
                                b[(i, c)] += q.w * q.shape[i] * v[c];
                            }
                        }
                    }
                    let x = m
                        .lu()
                        .solve(&b)
                        .ok_or(SceneError::Bem(janus_bem::BemError::Singular { index: e }))?;
                    let mut out = [Vector3::zeros(); 6];
                    for (a, o) in out.iter_mut().enumerate().take(nb) {
                        *o = Vector3::new(x[(a, 0)], x[(a, 1)], x[(a, 2)]);
                    }
                    Ok(out)
                })
                .collect()
        }
    }
}

/// [`ElementSlip::CapProjected`]: `M s = int phi_k u_s dS` over the functions `phi_k` continuous within a
/// cap (one per node and cap it touches), by conjugate gradients on the element mass blocks.
fn cap_projected(
    problem: &StokesProblem,
    sol: &JanusSolution<'_>,
    frame: &Frame,
    beta: f64,
    u0: f64,
    emitting: &[bool],
    gradient: SlipGradient,
) -> Result<Vec<[Vector3<f64>; 6]>, SceneError> {
    let space = problem.space();
    let nb = space.order().nodes();
    let ne = space.elements().len();
    // Unknown of (element, local node): the node's index, or a second index on the absorbing side of a
    // node shared by both caps.
    let n = space.n_dofs();
    let mut twin = vec![usize::MAX; n];
    let mut m = n;
    for (j, inc) in space.incidence().iter().enumerate() {
        let em = inc.iter().any(|&(e, _)| emitting[e]);
        let ab = inc.iter().any(|&(e, _)| !emitting[e]);
        if em && ab {
            twin[j] = m;
            m += 1;
        }
    }
    let dof = |e: usize, a: usize| {
        let j = space.elements()[e][a];
        if !emitting[e] && twin[j] != usize::MAX {
            twin[j]
        } else {
            j
        }
    };
    let mut blocks = vec![[[0.0; 6]; 6]; ne];
    let mut rhs = vec![Vector3::zeros(); m];
    let vals: Vec<Vector3<f64>> = problem
        .surface_rule()
        .par_iter()
        .map(|q| {
            let e = q.point.element;
            one_sided_slip(sol, frame, beta, u0, &q.point.x, emitting[e], gradient)
        })
        .collect::<Result<_, _>>()?;
    for (q, v) in problem.surface_rule().iter().zip(&vals) {
        let e = q.point.element;
        for (i, row) in blocks[e].iter_mut().enumerate().take(nb) {
            for (j, m) in row.iter_mut().enumerate().take(nb) {
                *m += q.w * q.shape[i] * q.shape[j];
            }
            rhs[dof(e, i)] += v * (q.w * q.shape[i]);
        }
    }
    let apply = |x: &[Vector3<f64>]| {
        let mut y = vec![Vector3::zeros(); m];
        for (e, blk) in blocks.iter().enumerate() {
            for i in 0..nb {
                let mut s = Vector3::zeros();
                for j in 0..nb {
                    s += x[dof(e, j)] * blk[i][j];
                }
                y[dof(e, i)] += s;
            }
        }
        y
    };
    // Conjugate gradients, three right-hand sides at once (the mass matrix is well conditioned).
    let dot = |a: &[Vector3<f64>], b: &[Vector3<f64>]| {
        a.iter()
            .zip(b)
            .fold(Vector3::zeros(), |s, (x, y)| s + x.component_mul(y))
    };
    let mut x = vec![Vector3::zeros(); m];
    let mut r = rhs.clone();
    let mut p = r.clone();
    let mut rr = dot(&r, &r);
    let r0 = rr.map(f64::sqrt);
    for _ in 0..10 * m {
        if (0..3).all(|c| rr[c].sqrt() <= 1e-13 * r0[c].max(1e-300)) {
            break;
        }
        let ap = apply(&p);
        let pap = dot(&p, &ap);
        let alpha = rr.zip_map(&pap, |a, b| if b > 0.0 { a / b } else { 0.0 });
        for k in 0..m {
            x[k] += p[k].component_mul(&alpha);
            r[k] -= ap[k].component_mul(&alpha);
        }
        let rr_new = dot(&r, &r);
        let beta_cg = rr_new.zip_map(&rr, |a, b| if b > 0.0 { a / b } else { 0.0 });
        for k in 0..m {
            p[k] = r[k] + p[k].component_mul(&beta_cg);
        }
        rr = rr_new;
    }
    Ok((0..ne)
        .map(|e| {
            let mut out = [Vector3::zeros(); 6];
            for (a, o) in out.iter_mut().enumerate().take(nb) {
                *o = x[dof(e, a)];
            }
            out
        })
        .collect())
}

/// The ten tangent fields of degree 2 on the unit sphere: `w = (I - n n) E n` (the surface gradient of
/// `phi = n.E.n / 2`, `div_s w = -3 n.E.n`) and `n x w` (divergence-free), for the five symmetric
/// traceless `E`. Returns `(w, div_s w)` at the unit vector `n`.
fn quadrupole_fields(n: &Vector3<f64>) -> [(Vector3<f64>, f64); 10] {
    let e: [[f64; 6]; 5] = [
        // (xx, yy, zz, xy, xz, yz)
        [1.0, -1.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, -2.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    ];
    let mut out = [(Vector3::zeros(), 0.0); 10];
    for (k, c) in e.iter().enumerate() {
        let en = Vector3::new(
            c[0] * n.x + c[3] * n.y + c[4] * n.z,
            c[3] * n.x + c[1] * n.y + c[5] * n.z,
            c[4] * n.x + c[5] * n.y + c[2] * n.z,
        );
        let w = en - n * n.dot(&en);
        out[k] = (w, -3.0 * n.dot(&en));
        out[5 + k] = (n.cross(&w), 0.0);
    }
    out
}

/// `slip` (per element, mesh frame) plus the degree-2 tangent fields `(I - n n) E n` and `n x (I - n n) E n`
/// (the five symmetric traceless `E`) that give
/// it the by-parts moments `int u_s . w dS`: on each cap `K` (mobility `b_K`, outward conormal `nu_K`),
/// `int_K grad_s C . w dS = oint C w . nu_K dl - int_K C div_s w dS`, which needs `C` only (not its
/// gradient, whose moments are off next to the rim). These moments carry the stresslet (and the
/// rotlet dipole); the fields are orthogonal to the rigid-mode slips of [`corrected_element_slip`], so
/// `U` and `Omega` are unchanged. Unit sphere about the origin (the Janus Stokes mesh).
pub fn moment_corrected_slip(
    problem: &StokesProblem,
    sol: &JanusSolution<'_>,
    chi: f64,
    beta: f64,
    u0: f64,
    slip: &[[Vector3<f64>; 6]],
) -> Result<Vec<[Vector3<f64>; 6]>, SceneError> {
    let space = problem.space();
    let nb = space.order().nodes();
    let rule = problem.surface_rule();
    let emitting: Vec<bool> = space.prepared().iter().map(|p| p.centre.z > -chi).collect();
    let cs: Vec<f64> = rule
        .par_iter()
        .map(|q| {
            let (ts, ps) = angles(&q.point.x);
            sol.surface_concentration(ts, ps)
        })
        .collect::<Result<_, _>>()?;
    let mut target = nalgebra::SVector::<f64, 10>::zeros();
    let mut current = nalgebra::SVector::<f64, 10>::zeros();
    let mut gram = nalgebra::SMatrix::<f64, 10, 10>::zeros();
    for (q, c) in rule.iter().zip(&cs) {
        let e = q.point.element;
        let n = q.point.x.normalize();
        let b = if emitting[e] { 1.0 } else { beta };
        let v: Vector3<f64> = slip[e]
            .iter()
            .zip(&q.shape)
            .take(nb)
            .map(|(s, w)| s * *w)
            .sum();
        let f = quadrupole_fields(&n);
        for k in 0..10 {
            target[k] += -2.0 * u0 * b * (-c * f[k].1) * q.w;
            current[k] += v.dot(&f[k].0) * q.w;
            for l in 0..10 {
                gram[(k, l)] += f[k].0.dot(&f[l].0) * q.w;
            }
        }
    }
    // The rim term (b_e - b_a) oint C w . e_theta dl (e_theta points out of the emitting cap).
    let rim = (-chi).acos();
    let rho = rim.sin();
    let m = 720;
    let rim_c: Vec<f64> = (0..m)
        .into_par_iter()
        .map(|i| sol.surface_concentration(rim, 2.0 * PI * i as f64 / m as f64))
        .collect::<Result<_, _>>()?;
    for (i, c) in rim_c.iter().enumerate() {
        let ph = 2.0 * PI * i as f64 / m as f64;
        let n = Vector3::new(rho * ph.cos(), rho * ph.sin(), -chi);
        let et = Vector3::new(-chi * ph.cos(), -chi * ph.sin(), -rho);
        let f = quadrupole_fields(&n);
        for k in 0..10 {
            target[k] += -2.0 * u0 * (1.0 - beta) * c * f[k].0.dot(&et) * rho * 2.0 * PI / m as f64;
        }
    }
    let coef = gram
        .lu()
        .solve(&(target - current))
        .ok_or(SceneError::Bem(janus_bem::BemError::Singular { index: 0 }))?;
    Ok(slip
        .iter()
        .zip(space.elements())
        .map(|(ve, dofs)| {
            let mut out = *ve;
            for (o, &j) in out.iter_mut().zip(dofs).take(nb) {
                let f = quadrupole_fields(&space.nodes()[j].coords.normalize());
                for k in 0..10 {
                    *o += f[k].0 * coef[k];
                }
            }
            out
        })
        .collect())
}

/// [`corrected_slip`] for per-element slips: the same smooth rigid-mode correction at every element node.
pub fn corrected_element_slip(
    problem: &StokesProblem,
    slip: &[[Vector3<f64>; 6]],
    current: &RigidVelocity,
    target: &RigidVelocity,
) -> Vec<[Vector3<f64>; 6]> {
    let du = target.u - current.u;
    let dw = target.omega - current.omega;
    let x0 = problem.options().centre;
    let space = problem.space();
    slip.iter()
        .zip(space.elements())
        .map(|(ve, dofs)| {
            let mut out = *ve;
            for (o, &j) in out.iter_mut().zip(dofs).take(space.order().nodes()) {
                let n = (space.nodes()[j].coords - x0).normalize();
                *o -= (du - n * n.dot(&du)) * 1.5 + dw.cross(&n);
            }
            out
        })
        .collect()
}

/// The rigid motion the scene's flow carries (mesh frame, times `u0`): on the sphere Eq. 3's
/// reciprocal-theorem velocity of the Laplace solution ([`JanusSolution::velocity`]), otherwise the
/// Stokes by-parts route's ([`StokesRoute::rigid_velocity`]). Both need `C` only, not its gradient; on
/// the sphere Eq. 3 is the more accurate (with rim layers at level 2: 2e-5 against the by-parts
/// route's 2.6e-4 for the free particle, docs/fields.md).
pub fn flow_target(
    bem: &JanusBem,
    route: &StokesRoute,
    sol: &JanusSolution<'_>,
    frame: &Frame,
    beta: f64,
    u0: f64,
) -> Result<RigidVelocity, SceneError> {
    if bem.is_sphere() {
        // In the plane of motion: U_z = Omega_x = Omega_y = 0 by the mirror symmetry z -> -z.
        let v = sol.velocity(beta, u0)?;
        Ok(RigidVelocity {
            u: frame.to_mesh(&Vector3::new(v.u_r, v.u_phi, 0.0)),
            omega: frame.to_mesh(&Vector3::new(0.0, 0.0, v.omega_z)),
        })
    } else {
        let by_parts = route.rigid_velocity(sol, beta)?;
        Ok(RigidVelocity {
            u: by_parts.u * u0,
            omega: by_parts.omega * u0,
        })
    }
}

/// The slip the scenes' flow starts from, for `slip = (chi, beta, u0)` on `problem`'s mesh: discontinuous
/// at the rim, from each cap's `gradient` ([`SlipGradient::Recovered`], or [`SlipGradient::Interpolant`]
/// for a Stokes mesh equal to the Laplace mesh), L2-projected per cap ([`element_slip`] with
/// [`ElementSlip::CapProjected`]), with the by-parts degree-2 moments ([`moment_corrected_slip`]).
pub fn rim_slip(
    problem: &StokesProblem,
    sol: &JanusSolution<'_>,
    frame: &Frame,
    slip: (f64, f64, f64),
    gradient: SlipGradient,
) -> Result<Vec<[Vector3<f64>; 6]>, SceneError> {
    let (chi, beta, u0) = slip;
    let kind = ElementSlip::CapProjected;
    let es = element_slip(problem, sol, frame, chi, beta, u0, kind, gradient)?;
    moment_corrected_slip(problem, sol, chi, beta, u0, &es)
}

/// The scene's flow on `route`'s Stokes mesh: [`rim_slip`], the full route, the rigid-mode correction
/// to `target` ([`flow_target`]; [`corrected_element_slip`]) and the full route again. Returns the
/// first solve's velocity (uncorrected) and the corrected solution, which carries the flow.
pub fn scene_flow(
    route: &StokesRoute,
    sol: &JanusSolution<'_>,
    frame: &Frame,
    slip: (f64, f64, f64),
    gradient: SlipGradient,
    target: &RigidVelocity,
) -> Result<(RigidVelocity, TractionSolution), SceneError> {
    let problem = route.problem();
    let es = rim_slip(problem, sol, frame, slip, gradient)?;
    let first = problem.solve_full(&SlipData::PerElement(&es))?;
    let slip = corrected_element_slip(problem, &es, &first.velocity, target);
    let full = problem.solve_full(&SlipData::PerElement(&slip))?;
    Ok((first.velocity, full))
}

/// Growth of the ring spacing per unit arc length away from the rim with `particle.rim_layers`
/// (consecutive layers about 1.5 times wider).
pub const RIM_LAYER_RATE: f64 = 0.5;

/// Run a scene: only the solves and evaluations it requests.
pub fn run(scene: &Scene) -> Result<SceneResult, SceneError> {
    let p = &scene.particle;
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
            let mut spec = MeshSpec::new(p.mesh_level);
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
            velocities.bem_eq3 = Some(sol.velocity(p.beta, p.u0)?);
        } else {
            // A general body: the Stokes resistance route on the particle's own mesh (Eq. 3 is
            // sphere-only).
            let t = Instant::now();
            let opts = StokesOptions::default().fast_quadrature();
            let route = StokesRoute::with_mesh(&bem, StokesMesh::Same, &opts)?;
            times.stokes_setup_s = t.elapsed().as_secs_f64();
            dofs.1 = route.problem().space().n_dofs();
            velocities.stokes_by_parts = Some(route.velocity(&sol, p.beta, p.u0)?);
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
    let status: Vec<u8> = match &p.mesh {
        Some(m) => pts
            .par_iter()
            .map(|q| {
                if inside_mesh(&m.mesh, &frame.to_mesh(q), 1e-9) {
                    INSIDE
                } else {
                    match point_status(q, sing_r) {
                        INSIDE => FLUID,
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
    let fluid = |k: &usize| status[*k] == FLUID;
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
            let sv: Vec<f64> = s_idx
                .par_iter()
                .map(|&i| {
                    let (r_p, theta_s, phi_s) = sph[i];
                    concentration(
                        balance,
                        placement,
                        FieldPoint {
                            r_p,
                            theta_s,
                            phi_s,
                        },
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
            velocities.stokes_by_parts = Some(route.velocity(&sol, p.beta, p.u0)?);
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
        let target = flow_target(&bem, &route, &sol, &frame, p.beta, p.u0)?;
        let (first, full) = scene_flow(
            &route,
            &sol,
            &frame,
            (p.chi, p.beta, p.u0),
            gradient,
            &target,
        )?;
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
            let sq = Squirmer::from_series(p.chi, p.beta, p.u0, 500, 1500)?;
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
