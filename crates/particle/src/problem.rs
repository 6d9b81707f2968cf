//! Building and solving the Janus concentration problem (paper Eqs. 5-6, SI A1-A4) with [`janus_bem`].
//!
//! Tested by: the root `tests/bem/particle.rs` (`point_source_matches_the_closed_form_neumann_image`,
//! `point_source_converges_at_order_three_in_c_and_recovered_gradient_beats_the_interpolant`,
//! `bad_scene_parameters_are_typed_errors`), `tests/bem/cases.rs`, `crates/scene/tests/surface.rs`
//! (`surface_fields_match_the_series`).

use crate::axisymmetric::CapFlux;
use crate::error::ParticleError;
use crate::frame::{angles, mesh_point, Frame};
use janus_bem::field::{
    exterior_values, locate_radial, recover_gradient, surface_gradient, surface_value,
    RecoveredGradient, RecoveryOptions,
};
use janus_bem::integrate::QuadratureOptions;
use janus_bem::rim::{RimCurve, RimSingular, RimSubtraction};
use janus_bem::{BoundarySpace, ExteriorNeumann, NeumannData, Order, SolverKind};
use janus_core::JanusParams;
pub use janus_core::Singularity;
use janus_mesh::{
    check_in_fluid, janus_sphere, refine_near_point, sphere, validate, Cap, JanusOptions, QuadMesh,
    RefineOptions, Shape, SphereKind, SphereOptions, TriMesh, ValidateOptions,
};
use nalgebra::{Point3, Vector3};
use std::collections::HashSet;
use std::sync::{Arc, OnceLock};

/// Local refinement toward a surface point (mesh frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refinement {
    /// Point to refine around (mesh frame; projected to the sphere).
    pub center: Vector3<f64>,
    /// Radius of the first round.
    pub radius: f64,
    /// Rounds (edge length near the point shrinks by `2^levels`).
    pub levels: u32,
}

/// How to mesh the particle.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSpec {
    /// Ring-generator level (target edge `1.2 / 2^level`).
    pub level: u32,
    /// Grading toward the rim (1: uniform): the rim edge is `1/grading` of the uniform one.
    pub grading: f64,
    /// Growth of the edge length per unit arc length away from the rim (default 0.3).
    pub grading_rate: f64,
    /// Anisotropic rim layers (default `false`): the grading shrinks only the spacing across the rim,
    /// the elements keep the uniform length along it ([`janus_mesh::JanusOptions::anisotropic`]).
    pub rim_layers: bool,
    /// Optional local refinement.
    pub refine: Option<Refinement>,
    /// Element order: curved P2 (default) or flat P1.
    pub order: Order,
    /// Solver.
    pub solver: SolverKind,
    /// Quadrature options.
    pub quadrature: QuadratureOptions,
    /// Gradient recovery options ([`JanusSolution::surface_gradient`]).
    pub recovery: RecoveryOptions,
    /// P2 only: exact sphere geometry (element points projected onto the unit sphere) instead of the
    /// quadratic interpolant (default `true`).
    pub exact_sphere: bool,
    /// Rim-conforming mesh (default `true`): the rim `z = -chi` is a ring of mesh edges. `false` gives
    /// the control experiment of a plain icosphere of the same level whose triangles are assigned to a
    /// cap by their centroid, so the flux and mobility jump along a zigzag of edges near the rim.
    pub conforming: bool,
    /// Rim-conforming sphere only (default `true`): the cap-flux part `C'_flux` of `C'` (the part that
    /// carries the rim's `s ln s`) is solved on the meridian ([`crate::CapFlux`], graded at the rim)
    /// and added exactly wherever `C` or `grad_s C` is evaluated; the mesh solves only the smooth
    /// singularity part. `false`: the flux enters the mesh's solve as per-cap constants (the rim
    /// singularity then limits the accuracy to order ~2 in the rim edge length).
    pub flux_on_meridian: bool,
    /// Rim-conforming mesh with the cap flux on the mesh only (default `false`): the rim's known
    /// singular part `S = (Dg/pi)[sigma ln|sigma| + (kappa_g/4) sigma^2 ln|sigma|] c(sigma)`
    /// ([`janus_bem::rim`], `Dg = g_A - g_E = 2/(1 - chi)`, `kappa_g` the rim's geodesic curvature)
    /// is subtracted from the mesh's own solve and added exactly wherever `C` is evaluated: the 3D
    /// method alone, nothing from the meridian. Ignored when [`MeshSpec::flux_on_meridian`] is set.
    pub rim_subtraction: bool,
}

impl MeshSpec {
    /// Uniform curved-P2 mesh at `level`, dense LU.
    pub fn new(level: u32) -> Self {
        Self {
            level,
            grading: 1.0,
            grading_rate: 0.3,
            rim_layers: false,
            refine: None,
            order: Order::Quadratic,
            solver: SolverKind::Lu,
            quadrature: QuadratureOptions::default(),
            recovery: RecoveryOptions::default(),
            exact_sphere: true,
            conforming: true,
            flux_on_meridian: true,
            rim_subtraction: false,
        }
    }
    /// A plain icosphere with caps by element centroid instead of the rim-conforming mesh.
    pub fn non_conforming(mut self) -> Self {
        self.conforming = false;
        self
    }
    /// The cap flux in the mesh's own solve (per-cap constants) instead of on the meridian
    /// ([`MeshSpec::flux_on_meridian`]).
    pub fn flux_on_mesh(mut self) -> Self {
        self.flux_on_meridian = false;
        self.rim_subtraction = false;
        self
    }
    /// The cap flux in the mesh's own solve with the rim's singular part subtracted
    /// ([`MeshSpec::rim_subtraction`]): the triangulated method alone.
    pub fn rim_subtracted(mut self) -> Self {
        self.flux_on_meridian = false;
        self.rim_subtraction = true;
        self
    }
    /// Set the element order.
    pub fn with_order(mut self, order: Order) -> Self {
        self.order = order;
        self
    }
    /// Set local refinement toward the point of the sphere nearest a singularity at `(r, theta)`.
    pub fn refined_toward(mut self, r: f64, theta: f64, radius: f64, levels: u32) -> Self {
        let xs = Frame::new(theta).singularity(r);
        self.refine = Some(Refinement {
            center: xs / xs.norm(),
            radius,
            levels,
        });
        self
    }
    /// Set the solver.
    pub fn with_solver(mut self, solver: SolverKind) -> Self {
        self.solver = solver;
        self
    }
}

/// The two tuned policies of [`MeshSpec::for_distance`]: how a mesh is refined toward the surface point
/// nearest a close singularity (gap `R - 1`). Ring-generator edge at level `l`: `h_l = 1.2 / 2^l`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NearContact {
    /// `janus bem velocity`'s rows: for `1 < R < 1.5` and `level > 1` the mesh one level coarser,
    /// refined `ceil(log2(h_(level-1) / gap)) + 1` rounds (at least 1, at most 10) from a first radius
    /// `4 gap` clamped to `[0.05, 1]`; otherwise the plain mesh at `level`.
    Batch,
    /// The validation table's near-contact scenes: the mesh at `level`, always refined, until the edge
    /// near the point is about `gap / 4`: `ceil(log2(h_level / (gap / 4)))` rounds clamped to `[0, 8]`,
    /// from a first radius `6 gap` clamped to `[0.2, 0.8]`.
    Validation,
}

impl MeshSpec {
    /// The mesh for a singularity at distance `r` and orientation `theta` by `policy` ([`NearContact`]);
    /// uniform, curved P2, exact sphere otherwise ([`MeshSpec::new`]).
    pub fn for_distance(level: u32, r: f64, theta: f64, policy: NearContact) -> Self {
        let gap = r - 1.0;
        match policy {
            NearContact::Batch if r < 1.5 && r > 1.0 && level > 1 => {
                let h_base = 1.2 / f64::from(1u32 << (level - 1));
                let rounds = ((h_base / gap).log2().ceil().max(0.0) as u32 + 1).min(10);
                let r0 = (4.0 * gap).clamp(0.05, 1.0);
                MeshSpec::new(level - 1).refined_toward(r, theta, r0, rounds)
            }
            NearContact::Batch => MeshSpec::new(level),
            NearContact::Validation => {
                let edge = 1.2 / f64::from(1u32 << level);
                let target = 0.25 * gap;
                let levels = (edge / target).log2().ceil().clamp(0.0, 8.0) as u32;
                MeshSpec::new(level).refined_toward(r, theta, (6.0 * gap).clamp(0.2, 0.8), levels)
            }
        }
    }
}

/// The checked singularity: finite alpha, R and Theta ([`ParticleError::InvalidParameter`]) with
/// R > 1 ([`ParticleError::SingularityInside`]), by [`Singularity::check`].
fn checked(sing: Singularity) -> Result<Singularity, ParticleError> {
    sing.check().map_err(|e| match e {
        janus_core::ParamError::NonFinite { name, value } => ParticleError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        },
        other => other.into(),
    })
}

/// The meshed, assembled and factored Janus particle for one balance chi.
#[derive(Debug)]
pub struct JanusBem {
    chi: f64,
    recovery: RecoveryOptions,
    op: ExteriorNeumann,
    /// Rim edges of emitting elements.
    rim: Vec<RimEdge>,
    /// The built-in unit sphere ([`JanusBem::new`]); `false` for a general body ([`JanusBem::from_mesh`]),
    /// where normals come from the mesh and nothing is projected onto a sphere.
    sphere: bool,
    /// The cap-flux part solved on the meridian ([`MeshSpec::flux_on_meridian`]), if used.
    flux: Option<Arc<CapFlux>>,
    /// The rim's known singular part subtracted in the mesh's own solve ([`MeshSpec::rim_subtraction`]).
    rim_part: Option<Arc<RimSubtraction>>,
    /// A general body's closed surface ([`JanusBem::from_mesh`]): a singularity must lie outside it
    /// ([`janus_mesh::check_in_fluid`], its winding number), not merely at `R > 1`.
    body: Option<TriMesh>,
}

/// Surface fields at one node of the Laplace mesh (mesh frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodalField {
    /// Node position.
    pub x: Vector3<f64>,
    /// Concentration: the nodal value of `C'` plus the exact `alpha C_sin`.
    pub c: f64,
    /// Recovered `grad_s C`, the mean over the elements containing the node.
    pub grad: Vector3<f64>,
    /// Slip `u_s / U0 = -2 (b/b_e) grad_s C`, the mean over the elements containing the node (at rim
    /// nodes the mean of the two one-sided values).
    pub slip: Vector3<f64>,
    /// The caps of the elements around the node.
    pub cap: NodeCap,
}

/// The caps of the elements around a mesh node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeCap {
    /// All emitting.
    Emitting,
    /// All absorbing.
    Absorbing,
    /// Both: a rim node.
    Rim,
}

impl NodeCap {
    /// The number output files write: 0 emitting, 1 absorbing, 2 rim.
    pub fn code(self) -> u8 {
        match self {
            NodeCap::Emitting => 0,
            NodeCap::Absorbing => 1,
            NodeCap::Rim => 2,
        }
    }
}

/// An edge of an emitting element on the rim (the rim integrals of Eq. 3's by-parts form).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct RimEdge {
    /// The element.
    pub element: usize,
    /// Its local corner nodes, in the element's counter-clockwise order.
    pub corners: [usize; 2],
    /// Its local mid-edge node (P2 only).
    pub mid: Option<usize>,
}

/// `1 / |x - x_s|` and its gradient.
pub(crate) fn c_sin(x: &Vector3<f64>, xs: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let d = x - xs;
    let r = d.norm();
    (1.0 / r, -d / (r * r * r))
}

/// `chi` if it lies in (-1, 1) (the Janus balance of both constructors of [`JanusBem`]).
fn janus_balance(chi: f64) -> Result<f64, ParticleError> {
    if chi > -1.0 && chi < 1.0 {
        Ok(chi)
    } else {
        Err(ParticleError::InvalidParameter {
            name: "chi",
            value: chi,
            reason: "must lie in (-1, 1)",
        })
    }
}

/// Cap labels by element centroid: emitting where the centroid has `z > -chi` (particle frame,
/// `d-hat = +z`), absorbing otherwise.
pub fn caps_by_centroid(mesh: &TriMesh, chi: f64) -> Vec<Cap> {
    mesh.triangles()
        .iter()
        .map(|t| {
            let z = t.iter().map(|&i| mesh.vertices()[i].z).sum::<f64>() / 3.0;
            if z > -chi {
                Cap::Emitting
            } else {
                Cap::Absorbing
            }
        })
        .collect()
}

/// Element groups of the cap labels: 0 emitting, 1 absorbing.
fn cap_groups(caps: &[Cap]) -> Vec<usize> {
    caps.iter()
        .map(|c| match c {
            Cap::Emitting => 0,
            Cap::Absorbing => 1,
        })
        .collect()
}

/// The cap of element `e` of a Janus space (its group of [`cap_groups`]: 0 emitting, 1 absorbing).
pub(crate) fn element_cap(space: &BoundarySpace, e: usize) -> Cap {
    if space.groups()[e] == 0 {
        Cap::Emitting
    } else {
        Cap::Absorbing
    }
}

/// The corner-node pairs (sorted) of every edge of an absorbing element: an emitting element's
/// edge in this set is a rim edge of a mesh whose caps meet along a zigzag.
fn absorbing_edges(space: &BoundarySpace) -> HashSet<(usize, usize)> {
    let mut out = HashSet::new();
    for (e, dofs) in space.elements().iter().enumerate() {
        if element_cap(space, e) == Cap::Absorbing {
            for (a, b) in [(0, 1), (1, 2), (2, 0)] {
                out.insert((dofs[a].min(dofs[b]), dofs[a].max(dofs[b])));
            }
        }
    }
    out
}

/// Whether the edge between local nodes `a` and `b` of an element with nodes `dofs` is in `edges`
/// (sorted corner pairs, [`absorbing_edges`]).
fn on_edge_set(edges: &HashSet<(usize, usize)>, dofs: &[usize; 6], a: usize, b: usize) -> bool {
    edges.contains(&(dofs[a].min(dofs[b]), dofs[a].max(dofs[b])))
}

/// The edges of the emitting elements for which `is_rim(element, a, b)` holds (local corners
/// `a`, `b` in the element's counter-clockwise order), with their local mid-edge node on P2.
fn rim_edges(space: &BoundarySpace, is_rim: impl Fn(usize, usize, usize) -> bool) -> Vec<RimEdge> {
    let nn = space.order().nodes();
    let mut rim = Vec::new();
    for e in 0..space.elements().len() {
        if element_cap(space, e) != Cap::Emitting {
            continue;
        }
        for (a, b, m) in [(0, 1, 3), (1, 2, 4), (2, 0, 5)] {
            if is_rim(e, a, b) {
                rim.push(RimEdge {
                    element: e,
                    corners: [a, b],
                    mid: (nn == 6).then_some(m),
                });
            }
        }
    }
    rim
}

impl JanusBem {
    /// Mesh the particle with balance `chi`, assemble and (for LU) factor.
    pub fn new(chi: f64, spec: &MeshSpec) -> Result<Self, ParticleError> {
        let chi = janus_balance(chi)?;
        let (mut flat, shape) = if spec.conforming {
            let mut opts = JanusOptions::new(chi, spec.level).with_grading(spec.grading);
            opts.grading_rate = spec.grading_rate;
            opts.anisotropic = spec.rim_layers;
            let flat = janus_sphere(&opts)?;
            (flat, Shape::JanusSphere { chi })
        } else {
            let flat = sphere(&SphereOptions {
                kind: SphereKind::Icosahedron,
                level: spec.level,
            })?;
            let caps = caps_by_centroid(&flat, chi);
            (flat.with_caps(caps)?, Shape::Sphere)
        };
        if let Some(r) = spec.refine {
            flat = refine_near_point(
                &flat,
                &shape,
                &RefineOptions {
                    center: Point3::from(r.center),
                    radius: r.radius,
                    levels: r.levels,
                },
            )?;
        }
        let (space, caps) = match spec.order {
            Order::Quadratic => {
                let q = QuadMesh::from_flat(&flat, &shape)?;
                let caps = q.caps().map(<[Cap]>::to_vec);
                let space = if spec.exact_sphere {
                    BoundarySpace::quadratic_on_sphere(&q, Point3::origin(), 1.0, &spec.quadrature)?
                } else {
                    BoundarySpace::quadratic(&q, &spec.quadrature)?
                };
                (space, caps)
            }
            Order::Linear => {
                let caps = flat.caps().map(<[Cap]>::to_vec);
                (BoundarySpace::linear(&flat, &spec.quadrature)?, caps)
            }
        };
        let caps = caps.unwrap_or_default();
        let groups = cap_groups(&caps);
        let space = space.with_groups(groups)?;
        // Rim edges of the emitting cap: both corners on the rim z = -chi (conforming), or every edge
        // an emitting element shares with an absorbing one (non-conforming).
        let on_rim = |p: &Point3<f64>| (p.z + chi).abs() < 1e-10;
        let absorbing_edges = if spec.conforming {
            HashSet::new()
        } else {
            absorbing_edges(&space)
        };
        let rim = rim_edges(&space, |e, a, b| {
            if spec.conforming {
                let nodes = &space.prepared()[e].geom.nodes;
                on_rim(&nodes[a]) && on_rim(&nodes[b])
            } else {
                on_edge_set(&absorbing_edges, &space.elements()[e], a, b)
            }
        });
        let mut bem = Self::assemble(chi, space, rim, spec, None)?;
        if spec.conforming && spec.flux_on_meridian {
            bem.flux = Some(CapFlux::for_balance(chi)?);
        } else if spec.conforming && spec.rim_subtraction {
            bem.rim_part = Some(Arc::new(rim_subtraction(bem.op.space(), chi)?));
        }
        Ok(bem)
    }

    /// A Janus particle on a general closed mesh (e.g. read from STL), in the particle frame
    /// (`d-hat = +z`, centre at the origin, rim plane `z = -chi`), flat P1 elements on the mesh's
    /// triangles. The mesh must be watertight, consistently oriented with outward normals and carry cap
    /// labels (e.g. by element centroid, [`caps_by_centroid`]); the rim is then the zigzag of edges between
    /// the caps, as for [`MeshSpec::non_conforming`]. Normals are the mesh's own (nodal: area-weighted
    /// means); nothing is projected onto a sphere. Only `spec.solver`, `spec.quadrature` and
    /// `spec.recovery` are used. Eq. 3 (sphere only) is refused for such a particle
    /// ([`JanusSolution::velocity`]); use [`crate::stokes_route::StokesRoute`]. A singularity inside the
    /// mesh or on it is refused by [`JanusBem::solve`] ([`janus_mesh::MeshError::SingularityInside`], by
    /// the mesh's winding number), whatever its `R` (unless `alpha = 0`: no singularity).
    pub fn from_mesh(chi: f64, mesh: &TriMesh, spec: &MeshSpec) -> Result<Self, ParticleError> {
        let chi = janus_balance(chi)?;
        validate(mesh, &ValidateOptions::default()).into_result()?;
        let caps = mesh.caps().ok_or(ParticleError::NoCapLabels)?;
        for cap in [Cap::Emitting, Cap::Absorbing] {
            if !caps.contains(&cap) {
                return Err(ParticleError::EmptyCap { cap });
            }
        }
        let groups = cap_groups(caps);
        let space = BoundarySpace::linear(mesh, &spec.quadrature)?.with_groups(groups)?;
        let absorbing_edges = absorbing_edges(&space);
        let rim = rim_edges(&space, |e, a, b| {
            on_edge_set(&absorbing_edges, &space.elements()[e], a, b)
        });
        Self::assemble(chi, space, rim, spec, Some(mesh.clone()))
    }

    /// Assemble and factor the exterior Neumann operator on `space` (both constructors' last step);
    /// `body` is the general body's surface, `None` for the built-in sphere.
    fn assemble(
        chi: f64,
        space: BoundarySpace,
        rim: Vec<RimEdge>,
        spec: &MeshSpec,
        body: Option<TriMesh>,
    ) -> Result<Self, ParticleError> {
        Ok(Self {
            chi,
            recovery: spec.recovery,
            op: ExteriorNeumann::new(space, spec.solver)?,
            rim,
            sphere: body.is_none(),
            body,
            flux: None,
            rim_part: None,
        })
    }

    /// Whether this is the built-in unit sphere ([`JanusBem::new`]) rather than a general mesh.
    pub fn is_sphere(&self) -> bool {
        self.sphere
    }

    /// The balance chi.
    pub fn chi(&self) -> f64 {
        self.chi
    }
    /// The assembled operator (space, timings, matrices).
    pub fn operator(&self) -> &ExteriorNeumann {
        &self.op
    }
    /// Degrees of freedom.
    pub fn dofs(&self) -> usize {
        self.op.space().n_dofs()
    }
    pub(crate) fn rim(&self) -> &[RimEdge] {
        &self.rim
    }

    /// Neumann data of `C'` for a singularity at `xs` (mesh frame) of strength `alpha`.
    pub fn neumann_data(&self, alpha: f64, xs: &Vector3<f64>) -> NeumannData {
        let s = self.op.space();
        let nodal = s
            .nodes()
            .iter()
            .zip(s.node_normals())
            .map(|(p, nn)| {
                let n = if self.sphere {
                    p.coords.normalize()
                } else {
                    *nn
                };
                let (_, g) = c_sin(&p.coords, xs);
                -alpha * g.dot(&n)
            })
            .collect();
        NeumannData {
            nodal,
            group: if self.flux.is_some() {
                vec![0.0, 0.0]
            } else {
                vec![-1.0, (1.0 + self.chi) / (1.0 - self.chi)]
            },
        }
    }

    /// Solve for one singularity with the Janus flux (the factorization is reused).
    pub fn solve(&self, sing: Singularity) -> Result<JanusSolution<'_>, ParticleError> {
        self.solve_with_flux(sing, true)
    }

    /// Solve for the singularity alone outside the impermeable sphere (no Janus flux): the classical
    /// Neumann problem whose exact solution is `janus_series::singular_field`.
    pub fn solve_impermeable(&self, sing: Singularity) -> Result<JanusSolution<'_>, ParticleError> {
        self.solve_with_flux(sing, false)
    }

    fn solve_with_flux(
        &self,
        sing: Singularity,
        flux: bool,
    ) -> Result<JanusSolution<'_>, ParticleError> {
        let sing = checked(sing)?;
        let frame = Frame::new(sing.theta);
        let xs = frame.singularity(sing.r);
        // alpha = 0 is no singularity (free space takes a dummy R).
        if let (Some(body), true) = (&self.body, sing.alpha != 0.0) {
            check_in_fluid(body, &Point3::from(xs))?;
        }
        let mut data = self.neumann_data(sing.alpha, &xs);
        if !flux {
            data.group = vec![0.0, 0.0];
        }
        let rim = if flux { self.rim_part.as_deref() } else { None };
        let sol = match rim {
            Some(r) => self.op.solve_with_known(&data, r.nodal(), r.remainder())?,
            None => self.op.solve(&data)?,
        };
        Ok(JanusSolution {
            bem: self,
            sing,
            frame,
            xs,
            data,
            u: sol.u,
            residual: sol.residual,
            solve_s: sol.solve_s,
            recovered: OnceLock::new(),
            flux: if flux { self.flux.as_deref() } else { None },
            rim,
        })
    }

    /// The cap-flux part solved on the meridian, if this mesh uses it ([`MeshSpec::flux_on_meridian`]).
    pub fn cap_flux(&self) -> Option<&CapFlux> {
        self.flux.as_deref()
    }

    /// The rim's subtracted singular part, if this mesh uses it ([`MeshSpec::rim_subtraction`]).
    pub fn rim_subtraction(&self) -> Option<&RimSubtraction> {
        self.rim_part.as_deref()
    }
}

/// The cutoff radii (emitting side, absorbing side) of the rim's singular part on the Janus sphere of
/// balance `chi`: 0.8 of the chord from the rim to each cap's pole, at most 1.2.
pub fn rim_cutoff_radius(chi: f64) -> [f64; 2] {
    let t = (-chi).acos();
    let chord = |w: f64| (1.6 * (0.5 * w).sin()).min(1.2);
    [chord(t), chord(std::f64::consts::PI - t)]
}

/// The rim subtraction of a Janus space (groups 0 emitting, 1 absorbing): the `+` side is the
/// absorbing cap, `Dg = g_A - g_E = (1 + chi)/(1 - chi) + 1 = 2/(1 - chi)`.
fn rim_subtraction(space: &BoundarySpace, chi: f64) -> Result<RimSubtraction, ParticleError> {
    let curve = RimCurve::between_groups(space, 1)?;
    let singular = RimSingular::new(curve, 2.0 / (1.0 - chi), rim_cutoff_radius(chi))?;
    Ok(RimSubtraction::new(space, singular)?)
}

/// One surface sample for L2 norms: weight, point (global frame, on the unit sphere), cap, BEM values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSample {
    /// Quadrature weight (area element of the discrete surface).
    pub w: f64,
    /// Polar angle from d-hat.
    pub theta_s: f64,
    /// Azimuth about d-hat.
    pub phi_s: f64,
    /// True on the emitting cap.
    pub emitting: bool,
    /// BEM concentration (interpolant of `C'` plus the exact singular part).
    pub c: f64,
    /// BEM concentration from the local least-squares fits of `C'` (see [`JanusSolution::surface_gradient`]).
    pub c_recovered: f64,
    /// BEM surface gradient (global frame), recovered ([`JanusSolution::surface_gradient`]).
    pub grad: Vector3<f64>,
    /// Surface gradient of the P2 (or P1) interpolant of `C'` plus the exact singular part.
    pub grad_interpolant: Vector3<f64>,
}

/// Values on an element point.
pub(crate) struct AtElement {
    c: f64,
    c_rec: f64,
    grad: Vector3<f64>,
    grad_raw: Vector3<f64>,
    n: Vector3<f64>,
}

/// The solved concentration for one singularity.
#[derive(Debug)]
pub struct JanusSolution<'a> {
    pub(crate) bem: &'a JanusBem,
    pub(crate) sing: Singularity,
    pub(crate) frame: Frame,
    pub(crate) xs: Vector3<f64>,
    pub(crate) data: NeumannData,
    /// Nodal values of `C'` (the part without `alpha C_sin`).
    pub u: Vec<f64>,
    /// Relative residual of the solve.
    pub residual: f64,
    /// Seconds for right-hand side and solve.
    pub solve_s: f64,
    pub(crate) recovered: OnceLock<Result<RecoveredGradient, Arc<janus_bem::BemError>>>,
    /// The cap-flux part added exactly (`None`: in `u` already, or no flux).
    pub(crate) flux: Option<&'a CapFlux>,
    /// The rim's singular part added exactly (`None`: not subtracted, or no flux).
    pub(crate) rim: Option<&'a RimSubtraction>,
}

/// Which surface gradient of the Laplace solution a slip uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlipGradient {
    /// The recovered (per-cap least-squares) gradient: superconvergent inside the caps, but its moments
    /// are off by a few per cent next to the rim, where `C` is log-singular.
    Recovered,
    /// The gradient of the P2 interpolant on its own element (discontinuous across element edges): less
    /// accurate pointwise, but its element integrals are those of `C` on the element boundary, so its
    /// moments stay right next to the rim.
    Interpolant,
}

impl JanusSolution<'_> {
    /// The singularity.
    pub fn singularity(&self) -> Singularity {
        self.sing
    }

    /// The balance chi of the mesh the solution lives on.
    pub fn chi(&self) -> f64 {
        self.bem.chi
    }

    /// The balance chi of `params` is the mesh's, else [`ParticleError::ChiMismatch`].
    pub(crate) fn check_chi(&self, params: &JanusParams) -> Result<(), ParticleError> {
        if params.chi() == self.bem.chi {
            Ok(())
        } else {
            Err(ParticleError::ChiMismatch {
                params: params.chi(),
                mesh: self.bem.chi,
            })
        }
    }

    /// The parts of `C` added exactly beside `u` and `alpha C_sin` (the meridian's cap flux or the rim's
    /// singular part) at the surface point `at` with unit normal `n` on the cap `emitting` picks: value
    /// and surface gradient (at the rim itself evaluated `1e-12` from it).
    pub(crate) fn known_part(
        &self,
        at: &Vector3<f64>,
        n: &Vector3<f64>,
        emitting: bool,
    ) -> (f64, Vector3<f64>) {
        if let Some(f) = self.flux {
            return f.at(&at.normalize(), emitting);
        }
        if let Some(r) = self.rim {
            return r.singular().value_and_gradient(self.bem.op.space(), at, n);
        }
        (0.0, Vector3::zeros())
    }

    /// The known parts of `C` at exterior points (see [`Self::known_part`]).
    fn known_exterior(&self, points: &[Vector3<f64>]) -> Result<Vec<f64>, ParticleError> {
        if let Some(f) = self.flux {
            return Ok(points.iter().map(|x| f.exterior(x)).collect());
        }
        if let Some(r) = self.rim {
            let s = self.bem.op.space();
            let zero = NeumannData::nodal(vec![0.0; s.n_dofs()]);
            let interp = exterior_values(s, r.nodal(), &zero, points)?;
            return Ok(interp
                .iter()
                .zip(points)
                .map(|(c, x)| c + r.remainder_at(x))
                .collect());
        }
        Ok(vec![0.0; points.len()])
    }

    fn alpha_c_sin(&self, x: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let (c, g) = c_sin(x, &self.xs);
        (self.sing.alpha * c, g * self.sing.alpha)
    }

    /// The recovered nodal gradients of `C'` (computed once, on first use): degree-4 local least-squares
    /// fits per cap in the exact tangent planes of the unit sphere ([`recover_gradient`]).
    pub(crate) fn recovered(&self) -> Result<&RecoveredGradient, ParticleError> {
        let r = self.recovered.get_or_init(|| {
            let s = self.bem.op.space();
            let normals: Vec<Vector3<f64>> = s
                .prepared()
                .iter()
                .map(|el| {
                    let m = el.geom.map(1.0 / 3.0, 1.0 / 3.0);
                    if self.bem.sphere {
                        m.x.normalize()
                    } else {
                        m.normal()
                    }
                })
                .collect();
            recover_gradient(s, &self.u, &normals, &self.bem.recovery).map_err(Arc::new)
        });
        r.as_ref().map_err(|e| ParticleError::Recovery {
            source: Arc::clone(e),
        })
    }

    /// `C`, the recovered `grad_s C`, the interpolant's `grad_s C` (mesh frame) and the unit normal on
    /// element `e` at `(xi, eta)`; the exact parts at the radial projection of the point onto the sphere.
    pub(crate) fn at_element(
        &self,
        e: usize,
        xi: f64,
        eta: f64,
    ) -> Result<AtElement, ParticleError> {
        let s = self.bem.op.space();
        let m = s.prepared()[e].geom.map(xi, eta);
        let (n, at) = if self.bem.sphere {
            (m.x.normalize(), m.x.normalize())
        } else {
            (m.normal(), m.x)
        };
        let (mut cs, mut gs) = self.alpha_c_sin(&at);
        let (cf, gf) = self.known_part(&at, &n, element_cap(s, e) == Cap::Emitting);
        cs += cf;
        gs += gf;
        let c = cs + surface_value(s, &self.u, e, xi, eta);
        let gs_t = gs - n * n.dot(&gs);
        let raw = surface_gradient(s, &self.u, e, xi, eta);
        let rec = self.recovered()?;
        let g = gs_t + rec.at(s, e, xi, eta, &n);
        let c_rec = cs + rec.value(s, e, xi, eta);
        Ok(AtElement {
            c,
            c_rec,
            grad: g,
            grad_raw: gs_t + raw - n * n.dot(&raw),
            n,
        })
    }

    /// Surface concentration at `(theta_s, phi_s)`.
    pub fn surface_concentration(&self, theta_s: f64, phi_s: f64) -> Result<f64, ParticleError> {
        let (e, p) = locate_radial(self.bem.op.space(), mesh_point(theta_s, phi_s))
            .ok_or(ParticleError::NotOnMesh { theta_s, phi_s })?;
        Ok(self.at_element(e, p[0], p[1])?.c)
    }

    /// Surface gradient `grad_s C` at `(theta_s, phi_s)`, global frame.
    pub fn surface_gradient(
        &self,
        theta_s: f64,
        phi_s: f64,
    ) -> Result<Vector3<f64>, ParticleError> {
        let (e, p) = locate_radial(self.bem.op.space(), mesh_point(theta_s, phi_s))
            .ok_or(ParticleError::NotOnMesh { theta_s, phi_s })?;
        Ok(self.frame.to_global(&self.at_element(e, p[0], p[1])?.grad))
    }

    /// Slip `u_s / U0 = -2 (b/b_e) grad_s C` at `(theta_s, phi_s)` (global frame) of the particle
    /// `params` (its mobility ratio; in units of its `U0`).
    pub fn slip(
        &self,
        theta_s: f64,
        phi_s: f64,
        params: &JanusParams,
    ) -> Result<Vector3<f64>, ParticleError> {
        self.check_chi(params)?;
        let g = self.surface_gradient(theta_s, phi_s)?;
        let b = if theta_s.cos() > -self.bem.chi {
            1.0
        } else {
            params.beta()
        };
        Ok(g * (-2.0 * b))
    }

    /// Slip `u_s / U0 = -2 (b/b_e) grad_s C` at `(theta_s, phi_s)` (global frame) seen from one cap: the
    /// polar angle is clamped `1e-7` inside the chosen cap, so the gradient and the mobility are that
    /// cap's even at (or across) the rim. `gradient` picks the recovered gradient (as [`Self::slip`]) or
    /// the P2 interpolant's own element-wise gradient ([`SlipGradient`]). `params`: its mobility ratio
    /// (in units of its `U0`).
    pub fn slip_on_cap(
        &self,
        theta_s: f64,
        phi_s: f64,
        params: &JanusParams,
        emitting: bool,
        gradient: SlipGradient,
    ) -> Result<Vector3<f64>, ParticleError> {
        self.check_chi(params)?;
        let rim = (-self.bem.chi).acos();
        let t = if emitting {
            theta_s.min(rim - 1e-7)
        } else {
            theta_s.max(rim + 1e-7)
        };
        let (e, p) = locate_radial(self.bem.op.space(), mesh_point(t, phi_s))
            .ok_or(ParticleError::NotOnMesh { theta_s: t, phi_s })?;
        let at = self.at_element(e, p[0], p[1])?;
        let g = match gradient {
            SlipGradient::Recovered => at.grad,
            SlipGradient::Interpolant => at.grad_raw,
        };
        let b = if emitting { 1.0 } else { params.beta() };
        Ok(self.frame.to_global(&g) * (-2.0 * b))
    }

    /// `C` at exterior points `(r_p, theta_s, phi_s)`, `r_p > 1` (representation formula for `C'`).
    pub fn exterior_concentration(
        &self,
        points: &[(f64, f64, f64)],
    ) -> Result<Vec<f64>, ParticleError> {
        let xs: Vec<Vector3<f64>> = points
            .iter()
            .map(|&(r, t, p)| mesh_point(t, p) * r)
            .collect();
        for (x, &(r, t, p)) in xs.iter().zip(points) {
            if r.is_nan() || r < 1.0 {
                return Err(ParticleError::InvalidParameter {
                    name: "r_p",
                    value: r,
                    reason: "exterior points need r_p >= 1",
                });
            }
            if (x - self.xs).norm() < 1e-12 {
                return Err(ParticleError::InvalidParameter {
                    name: "theta_s",
                    value: t + 0.0 * p,
                    reason: "point at the singularity",
                });
            }
        }
        let cp = exterior_values(self.bem.op.space(), &self.u, &self.data, &xs)?;
        let known = self.known_exterior(&xs)?;
        Ok(cp
            .iter()
            .zip(&xs)
            .zip(&known)
            .map(|((c, x), k)| c + self.alpha_c_sin(x).0 + k)
            .collect())
    }

    /// `C` at exterior points given in the mesh frame (any body; the caller makes sure they lie in the
    /// fluid: the representation formula does not know inside from outside). Errors on non-finite
    /// points, points at the singularity and points on the surface (within `1e-10` of a node).
    pub fn exterior_concentration_at(
        &self,
        points: &[Vector3<f64>],
    ) -> Result<Vec<f64>, ParticleError> {
        for x in points {
            if let Some(v) = x.iter().find(|v| !v.is_finite()) {
                return Err(ParticleError::InvalidParameter {
                    name: "field point",
                    value: *v,
                    reason: "must be finite",
                });
            }
            if (x - self.xs).norm() < 1e-12 {
                return Err(ParticleError::InvalidParameter {
                    name: "field point",
                    value: x.norm(),
                    reason: "point at the singularity",
                });
            }
        }
        let cp = exterior_values(self.bem.op.space(), &self.u, &self.data, points)?;
        let known = self.known_exterior(points)?;
        Ok(cp
            .iter()
            .zip(points)
            .zip(&known)
            .map(|((c, x), k)| c + self.alpha_c_sin(x).0 + k)
            .collect())
    }

    /// The surface fields at every node of the Laplace mesh (mesh frame; [`NodalField`]) of the particle
    /// `params` (its mobility ratio; the slip in units of its `U0`).
    pub fn nodal_fields(&self, params: &JanusParams) -> Result<Vec<NodalField>, ParticleError> {
        self.check_chi(params)?;
        let beta = params.beta();
        let s = self.bem.op.space();
        let order = s.order();
        let mut out = Vec::with_capacity(s.n_dofs());
        for (j, inc) in s.incidence().iter().enumerate() {
            let x = s.nodes()[j].coords;
            let at = if self.bem.sphere { x.normalize() } else { x };
            let emitting = inc
                .first()
                .is_none_or(|&(e, _)| element_cap(s, e) == Cap::Emitting);
            let flux = self.known_part(&at, &Vector3::zeros(), emitting).0;
            let c = self.u[j] + self.alpha_c_sin(&at).0 + flux;
            let (mut grad, mut slip) = (Vector3::zeros(), Vector3::zeros());
            let mut caps = [false; 2];
            for &(e, a) in inc {
                let [xi, eta] = order.node_ref(a);
                let g = self.at_element(e, xi, eta)?.grad;
                let b = match element_cap(s, e) {
                    Cap::Emitting => {
                        caps[0] = true;
                        1.0
                    }
                    Cap::Absorbing => {
                        caps[1] = true;
                        beta
                    }
                };
                grad += g;
                slip += g * (-2.0 * b);
            }
            let k = inc.len().max(1) as f64;
            out.push(NodalField {
                x,
                c,
                grad: grad / k,
                slip: slip / k,
                cap: match caps {
                    [true, false] => NodeCap::Emitting,
                    [false, true] => NodeCap::Absorbing,
                    _ => NodeCap::Rim,
                },
            });
        }
        Ok(out)
    }

    /// Samples at the 7-point rule of every element, for L2 norms against a reference.
    pub fn surface_samples(&self) -> Result<Vec<SurfaceSample>, ParticleError> {
        let s = self.bem.op.space();
        let rule = janus_bem::quadrature::triangle_degree5();
        let mut out = Vec::with_capacity(rule.len() * s.elements().len());
        for e in 0..s.elements().len() {
            for q in &rule {
                let m = s.prepared()[e].geom.map(q.xi, q.eta);
                let AtElement {
                    c,
                    c_rec,
                    grad: g,
                    grad_raw: raw,
                    n,
                } = self.at_element(e, q.xi, q.eta)?;
                let (theta_s, phi_s) = angles(&n);
                out.push(SurfaceSample {
                    w: q.w * m.jacobian(),
                    theta_s,
                    phi_s,
                    emitting: element_cap(s, e) == Cap::Emitting,
                    c,
                    c_recovered: c_rec,
                    grad: self.frame.to_global(&g),
                    grad_interpolant: self.frame.to_global(&raw),
                });
            }
        }
        Ok(out)
    }
}
