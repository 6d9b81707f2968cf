//! `janus_bem._native.bem`: the Laplace BEM particle that keeps its factorization.
//!
//! `Particle(chi, level, grading)` meshes, assembles and factors once ([`JanusBem::new`] on the mesh
//! `janus bem velocity --cap-flux meridian` uses for a row with R >= 1.5: `MeshSpec::new(level)` with
//! the rim grading, the cap flux borrowed from the meridian solver, curved P2 with exact sphere
//! geometry, dense LU; the CLI's default cap flux is the rim subtraction); every configuration (alpha, R, Theta) is then one
//! right-hand side and one back substitution. `Particle.from_mesh(chi, vertices, triangles, caps)`
//! takes any closed outward-oriented triangle mesh in the particle frame (flat P1, as a scene's STL
//! particle; [`JanusBem::from_mesh`]).
//!
//! Frames: the mesh (`mesh()`, `from_mesh`) is in the particle frame, d-hat = +z, centre at the origin,
//! rim plane z = -chi; points, slips and velocities are in the global frame (R-hat, phi-hat, z-hat),
//! from the particle centre, as the CLI's and the scene's points are.
//!
//! `spec()` is what the Python wrapper pickles (chi, level, grading, or the mesh), never the
//! factorization: `janus_bem.bem._rebuild` rebuilds the particle once per process from a cache keyed by
//! the specification, so that every task of a worker that shares a mesh reuses one factorization.

use crate::broadcast::{at_index, broadcast, to_array, Aligned, F64Arg};
use crate::errors::{particle as particle_err, particle_with_message, value_error};
use janus_bem_core::stokes::StokesOptions;
use janus_bem_core::Order;
use janus_core::{JanusParams, PlanarVelocity};
use janus_mesh::winding::{containment, Containment, SURFACE_TOLERANCE};
use janus_mesh::{Cap, TriMesh};
use janus_particle::frame::{angles, Frame};
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::surface_field::surface_field;
use janus_particle::{caps_by_centroid, JanusBem, MeshSpec, ParticleError, Route, Singularity};
use nalgebra::{Point3, Vector3};
use numpy::ndarray::{Axis, Ix1, Ix2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;
use std::sync::OnceLock;

/// How the particle was built (what pickling sends).
#[derive(Debug, Clone)]
enum Source {
    /// The built-in rim-graded sphere.
    Sphere { level: u32, grading: f64 },
    /// A general mesh in the particle frame, with its cap labels (0 emitting, 1 absorbing).
    Mesh {
        vertices: Vec<[f64; 3]>,
        triangles: Vec<[usize; 3]>,
        caps: Vec<u8>,
    },
}

/// The route `velocity` takes, by the CLI's name (`janus bem velocity --route`): Eq. 3 or the Stokes
/// resistance route (any body) on this particle's one mesh.
fn route(name: &str) -> PyResult<Route> {
    match name {
        "eq3" => Ok(Route::Eq3),
        "resistance" | "stokes" => Ok(Route::Resistance),
        other => Err(value_error(format!(
            "route must be \"eq3\" or \"resistance\", got {other:?}"
        ))),
    }
}

/// A Janus particle meshed, assembled and factored once (module docs).
#[pyclass(module = "janus_bem._native.bem", name = "Particle", frozen)]
pub struct Particle {
    chi: f64,
    source: Source,
    bem: JanusBem,
    /// The Stokes resistance route, built on first use.
    stokes: OnceLock<StokesRoute>,
}

fn check_chi(chi: f64) -> PyResult<f64> {
    if chi.is_finite() && chi > -1.0 && chi < 1.0 {
        Ok(chi)
    } else {
        Err(value_error(format!(
            "Janus balance chi must lie in (-1, 1), got {chi}"
        )))
    }
}

impl Particle {
    /// The Stokes resistance route (built on first use): for the sphere the CLI's Janus mesh one level
    /// coarser with exact sphere geometry; for a general mesh the scene's route on the same mesh.
    fn stokes(&self) -> Result<&StokesRoute, ParticleError> {
        if let Some(r) = self.stokes.get() {
            return Ok(r);
        }
        let built = match &self.source {
            Source::Sphere { level, .. } => StokesRoute::with_mesh(
                &self.bem,
                StokesMesh::Janus {
                    level: level.saturating_sub(1).max(1),
                    exact_sphere: true,
                },
                &StokesOptions::default(),
            )?,
            Source::Mesh { .. } => StokesRoute::with_mesh(
                &self.bem,
                StokesMesh::Same,
                &StokesOptions::default().fast_quadrature(),
            )?,
        };
        let _ = self.stokes.set(built);
        self.stokes.get().ok_or(ParticleError::InvalidParameter {
            name: "stokes route",
            value: 0.0,
            reason: "could not be stored",
        })
    }

    fn velocity_one(
        &self,
        route: Route,
        sing: Singularity,
        beta: f64,
        u0: f64,
    ) -> Result<PlanarVelocity, ParticleError> {
        let params = JanusParams::new(self.bem.chi(), beta, u0)?;
        let sol = self.bem.solve(sing)?;
        match route {
            Route::Resistance => self.stokes()?.velocity(&sol, &params),
            // `route` gives Eq3 or Resistance only.
            _ => sol.velocity(&params),
        }
    }
}

fn tri_mesh(vertices: &[[f64; 3]], triangles: &[[usize; 3]], caps: &[u8]) -> PyResult<TriMesh> {
    let pts = vertices
        .iter()
        .map(|v| Point3::new(v[0], v[1], v[2]))
        .collect();
    let mesh = TriMesh::new(pts, triangles.to_vec()).map_err(|e| value_error(e.to_string()))?;
    let labels = caps
        .iter()
        .enumerate()
        .map(|(t, &c)| match c {
            0 => Ok(Cap::Emitting),
            1 => Ok(Cap::Absorbing),
            other => Err(value_error(format!(
                "cap label of triangle {t} must be 0 (emitting) or 1 (absorbing), got {other}"
            ))),
        })
        .collect::<PyResult<Vec<Cap>>>()?;
    mesh.with_caps(labels)
        .map_err(|e| value_error(e.to_string()))
}

#[pymethods]
impl Particle {
    /// Mesh (rim-graded sphere at `level`), assemble and factor; the GIL is released meanwhile.
    #[new]
    #[pyo3(signature = (chi, level, grading))]
    fn new(py: Python<'_>, chi: f64, level: u32, grading: f64) -> PyResult<Self> {
        let chi = check_chi(chi)?;
        if !(1..=5).contains(&level) {
            return Err(value_error(format!("level must lie in 1..=5, got {level}")));
        }
        if !(grading.is_finite() && (1.0..=8.0).contains(&grading)) {
            return Err(value_error(format!(
                "grading must lie in [1, 8], got {grading}"
            )));
        }
        let mut spec = MeshSpec::new(level);
        spec.grading = grading;
        let bem = py
            .detach(|| JanusBem::new(chi, &spec))
            .map_err(|e| particle_err(&e))?;
        Ok(Self {
            chi,
            source: Source::Sphere { level, grading },
            bem,
            stokes: OnceLock::new(),
        })
    }

    /// A particle on a closed mesh (particle frame): vertices (n, 3), triangles (m, 3), caps (m,) with
    /// 0 emitting, 1 absorbing, or None for caps by triangle centroid (z > -chi emitting).
    #[staticmethod]
    #[pyo3(signature = (chi, vertices, triangles, caps))]
    fn from_mesh(
        py: Python<'_>,
        chi: f64,
        vertices: Aligned<'_, f64, Ix2>,
        triangles: Aligned<'_, i64, Ix2>,
        caps: Option<Aligned<'_, i64, Ix1>>,
    ) -> PyResult<Self> {
        let chi = check_chi(chi)?;
        let v = vertices.as_array();
        let t = triangles.as_array();
        if v.ncols() != 3 || t.ncols() != 3 {
            return Err(value_error(format!(
                "vertices must have shape (n, 3) and triangles (m, 3), got {:?} and {:?}",
                v.shape(),
                t.shape()
            )));
        }
        let vertices: Vec<[f64; 3]> = v.axis_iter(Axis(0)).map(|r| [r[0], r[1], r[2]]).collect();
        let mut tris = Vec::with_capacity(t.nrows());
        for (k, row) in t.axis_iter(Axis(0)).enumerate() {
            let mut tri = [0usize; 3];
            for (slot, &i) in tri.iter_mut().zip(row.iter()) {
                *slot = usize::try_from(i)
                    .map_err(|_| value_error(format!("triangle {k}: negative vertex index {i}")))?;
            }
            tris.push(tri);
        }
        let caps: Vec<u8> = match caps {
            Some(c) => c
                .as_array()
                .iter()
                .enumerate()
                .map(|(k, &x)| match x {
                    0 | 1 => Ok(x as u8),
                    _ => Err(value_error(format!(
                        "cap label of triangle {k} must be 0 (emitting) or 1 (absorbing), got {x}"
                    ))),
                })
                .collect::<PyResult<_>>()?,
            None => {
                let plain = tri_mesh(&vertices, &tris, &vec![0; tris.len()])?;
                caps_by_centroid(&plain, chi)
                    .iter()
                    .map(|c| u8::from(*c == Cap::Absorbing))
                    .collect()
            }
        };
        let mesh = tri_mesh(&vertices, &tris, &caps)?;
        let spec = MeshSpec::new(1).with_order(Order::Linear);
        let bem = py
            .detach(|| JanusBem::from_mesh(chi, &mesh, &spec))
            .map_err(|e| particle_err(&e))?;
        Ok(Self {
            chi,
            source: Source::Mesh {
                vertices,
                triangles: tris,
                caps,
            },
            bem,
            stokes: OnceLock::new(),
        })
    }

    /// The Janus balance chi.
    #[getter]
    fn chi(&self) -> f64 {
        self.chi
    }

    /// Degrees of freedom of the Laplace mesh.
    #[getter]
    fn dof(&self) -> usize {
        self.bem.dofs()
    }

    /// The mesh level (None for a particle from a mesh).
    #[getter]
    fn level(&self) -> Option<u32> {
        match self.source {
            Source::Sphere { level, .. } => Some(level),
            Source::Mesh { .. } => None,
        }
    }

    /// The rim grading (None for a particle from a mesh).
    #[getter]
    fn grading(&self) -> Option<f64> {
        match self.source {
            Source::Sphere { grading, .. } => Some(grading),
            Source::Mesh { .. } => None,
        }
    }

    /// Whether this is the built-in sphere (Eq. 3 applies) rather than a general mesh.
    #[getter]
    fn is_sphere(&self) -> bool {
        self.bem.is_sphere()
    }

    /// U_R, U_phi, Omega_z over the broadcast configurations (a tuple of arrays).
    #[pyo3(signature = (alpha, r, theta, beta, u0, route_name))]
    #[allow(clippy::too_many_arguments)]
    fn velocity<'py>(
        &self,
        py: Python<'py>,
        alpha: F64Arg<'py>,
        r: F64Arg<'py>,
        theta: F64Arg<'py>,
        beta: F64Arg<'py>,
        u0: F64Arg<'py>,
        route_name: &str,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let route = route(route_name)?;
        let (shape, cols) = broadcast(&[
            ("alpha", alpha.as_array()),
            ("r", r.as_array()),
            ("theta", theta.as_array()),
            ("beta", beta.as_array()),
            ("u0", u0.as_array()),
        ])?;
        let n: usize = shape.iter().product();
        let results: Vec<Result<PlanarVelocity, ParticleError>> = py.detach(|| {
            if route == Route::Resistance {
                // Build the shared route once, before the parallel loop.
                if let Err(e) = self.stokes() {
                    return vec![Err(e)];
                }
            }
            (0..n)
                .into_par_iter()
                .map(|i| {
                    let c = |k: usize| cols[k].get(i);
                    let sing = Singularity {
                        alpha: c(0),
                        r: c(1),
                        theta: c(2),
                    };
                    self.velocity_one(route, sing, c(3), c(4))
                })
                .collect()
        });
        let mut v = Vec::with_capacity(n);
        for (i, res) in results.into_iter().enumerate() {
            v.push(
                res.map_err(|e| particle_with_message(&e, format!("{e}{}", at_index(&shape, i))))?,
            );
        }
        let comp = |f: fn(&PlanarVelocity) -> f64| v.iter().map(f).collect::<Vec<f64>>();
        PyTuple::new(
            py,
            [
                to_array(py, &shape, comp(|s| s.u_r))?.into_any(),
                to_array(py, &shape, comp(|s| s.u_phi))?.into_any(),
                to_array(py, &shape, comp(|s| s.omega_z))?.into_any(),
            ],
        )
    }

    /// (C - C_inf) / C0 at exterior points (..., 3) (global frame, from the particle centre) for the
    /// configuration (alpha, r, theta).
    fn concentration<'py>(
        &self,
        py: Python<'py>,
        points: F64Arg<'py>,
        alpha: f64,
        r: f64,
        theta: f64,
    ) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let p = points.as_array();
        let shape = p.shape().to_vec();
        if shape.last() != Some(&3) {
            return Err(value_error(format!(
                "points must have shape (..., 3), got {shape:?}"
            )));
        }
        let out_shape = shape[..shape.len() - 1].to_vec();
        let flat: Vec<f64> = p.iter().copied().collect();
        let global: Vec<Vector3<f64>> = flat
            .chunks_exact(3)
            .map(|c| Vector3::new(c[0], c[1], c[2]))
            .collect();
        let frame = Frame::new(theta);
        let mesh = match &self.source {
            Source::Mesh {
                vertices,
                triangles,
                caps,
            } => Some(tri_mesh(vertices, triangles, caps)?),
            Source::Sphere { .. } => None,
        };
        for (i, q) in global.iter().enumerate() {
            if let Some(v) = q.iter().find(|v| !v.is_finite()) {
                return Err(value_error(format!(
                    "point{} must be finite, got {v}",
                    at_index(&out_shape, i)
                )));
            }
            let inside = match &mesh {
                Some(m) => {
                    let tol = SURFACE_TOLERANCE * m.bounding_box_diagonal();
                    containment(m, &Point3::from(frame.to_mesh(q)), tol) != Containment::Outside
                }
                None => q.norm() < 1.0 + 1e-9,
            };
            if inside {
                return Err(value_error(format!(
                    "point{} = [{}, {}, {}] lies inside (or on) the particle",
                    at_index(&out_shape, i),
                    q.x,
                    q.y,
                    q.z
                )));
            }
        }
        let values = py
            .detach(|| {
                let sol = self.bem.solve(Singularity { alpha, r, theta })?;
                if self.bem.is_sphere() {
                    let sph: Vec<(f64, f64, f64)> = global
                        .iter()
                        .map(|q| {
                            let m = frame.to_mesh(q);
                            let (ts, ps) = angles(&m);
                            (m.norm(), ts, ps)
                        })
                        .collect();
                    sol.exterior_concentration(&sph)
                } else {
                    let xm: Vec<Vector3<f64>> = global.iter().map(|q| frame.to_mesh(q)).collect();
                    sol.exterior_concentration_at(&xm)
                }
            })
            .map_err(|e| particle_err(&e))?;
        to_array(py, &out_shape, values)
    }

    /// The surface fields at the mesh nodes for one configuration (a dict of arrays, global frame).
    fn slip<'py>(
        &self,
        py: Python<'py>,
        alpha: f64,
        r: f64,
        theta: f64,
        beta: f64,
        u0: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let frame = Frame::new(theta);
        let field = py.detach(|| {
            let sol = self
                .bem
                .solve(Singularity { alpha, r, theta })
                .map_err(|e| crate::errors::particle(&e))?;
            surface_field(&sol, self.bem.operator().space(), &frame, beta, u0)
                .map_err(|e| crate::errors::particle(&e))
        })?;
        let d = PyDict::new(py);
        let n = field.nodes.len();
        let flat3 = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
        d.set_item("nodes", to_array(py, &[n, 3], flat3(&field.nodes))?)?;
        d.set_item("c", to_array(py, &[n], field.c.clone())?)?;
        d.set_item("grad", to_array(py, &[n, 3], flat3(&field.grad))?)?;
        d.set_item("slip", to_array(py, &[n, 3], flat3(&field.slip))?)?;
        d.set_item(
            "cap",
            to_array(py, &[n], field.node_caps.iter().map(|c| c.code()).collect())?,
        )?;
        let m = field.triangles.len();
        let tri: Vec<i64> = field
            .triangles
            .iter()
            .flatten()
            .map(|&i| i as i64)
            .collect();
        d.set_item("triangles", to_array(py, &[m, 3], tri)?)?;
        Ok(d)
    }

    /// (vertices (n, 3), triangles (m, 3)) of the Laplace mesh in the particle frame (d-hat = +z); a
    /// 6-node P2 element is split into its 4 flat corner/mid-edge triangles.
    fn mesh<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let s = self.bem.operator().space();
        let v: Vec<f64> = s.nodes().iter().flat_map(|p| [p.x, p.y, p.z]).collect();
        let mut t: Vec<i64> = Vec::new();
        for d in s.elements() {
            if s.order().nodes() == 6 {
                for tri in [[0, 3, 5], [3, 1, 4], [5, 4, 2], [3, 4, 5]] {
                    t.extend(tri.map(|a| d[a] as i64));
                }
            } else {
                t.extend([d[0] as i64, d[1] as i64, d[2] as i64]);
            }
        }
        let nv = s.nodes().len();
        let nt = t.len() / 3;
        PyTuple::new(
            py,
            [
                to_array(py, &[nv, 3], v)?.into_any(),
                to_array(py, &[nt, 3], t)?.into_any(),
            ],
        )
    }

    /// The cap of each triangle of `mesh()` (0 emitting, 1 absorbing).
    fn triangle_caps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArrayDyn<u8>>> {
        let s = self.bem.operator().space();
        let per = if s.order().nodes() == 6 { 4 } else { 1 };
        let caps: Vec<u8> = s
            .groups()
            .iter()
            .flat_map(|&g| std::iter::repeat_n(u8::from(g != 0), per))
            .collect();
        to_array(py, &[caps.len()], caps)
    }

    /// The specification pickling sends: ("sphere", chi, level, grading) or ("mesh", chi, vertices,
    /// triangles, caps).
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        match &self.source {
            Source::Sphere { level, grading } => {
                ("sphere", self.chi, *level, *grading).into_pyobject(py)
            }
            Source::Mesh {
                vertices,
                triangles,
                caps,
            } => {
                let nv = vertices.len();
                let nt = triangles.len();
                let v = to_array(py, &[nv, 3], vertices.iter().flatten().copied().collect())?;
                let t = to_array(
                    py,
                    &[nt, 3],
                    triangles.iter().flatten().map(|&i| i as i64).collect(),
                )?;
                let c = to_array(py, &[nt], caps.iter().map(|&c| i64::from(c)).collect())?;
                ("mesh", self.chi, v, t, c).into_pyobject(py)
            }
        }
    }

    fn __repr__(&self) -> String {
        match &self.source {
            Source::Sphere { level, grading } => format!(
                "Particle(chi={}, level={level}, grading={grading}, dof={})",
                self.chi,
                self.bem.dofs()
            ),
            Source::Mesh { triangles, .. } => format!(
                "Particle.from_mesh(chi={}, triangles={}, dof={})",
                self.chi,
                triangles.len(),
                self.bem.dofs()
            ),
        }
    }
}

/// The equal-volume Janus spheroid on the axisymmetric BEM, set up once per `(aspect, chi)`
/// ([`janus_particle::SpheroidJanus`]: two cuts of the meridian, the error estimate their difference).
#[pyclass(module = "janus_bem._native.bem", name = "Spheroid", frozen)]
pub struct Spheroid {
    inner: janus_particle::SpheroidJanus,
}

#[pymethods]
impl Spheroid {
    #[new]
    fn new(py: Python<'_>, aspect: f64, chi: f64) -> PyResult<Self> {
        let chi = check_chi(chi)?;
        let inner = py
            .detach(|| janus_particle::SpheroidJanus::new(aspect, chi))
            .map_err(|e| particle_err(&e))?;
        Ok(Self { inner })
    }

    /// The aspect ratio `c / b`.
    #[getter]
    fn aspect(&self) -> f64 {
        self.inner.aspect()
    }

    /// The Janus balance.
    #[getter]
    fn chi(&self) -> f64 {
        self.inner.chi()
    }

    /// Unknowns of the fine cut.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.unknowns()
    }

    /// The distance from the singularity at `(r, theta)` to the surface (negative inside).
    fn gap(&self, r: f64, theta: f64) -> f64 {
        self.inner.gap(r, theta)
    }

    /// U_R, U_phi, Omega_z and the error estimate over the broadcast configurations.
    #[pyo3(signature = (alpha, r, theta, beta, u0))]
    fn velocity<'py>(
        &self,
        py: Python<'py>,
        alpha: F64Arg<'py>,
        r: F64Arg<'py>,
        theta: F64Arg<'py>,
        beta: F64Arg<'py>,
        u0: F64Arg<'py>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let (shape, cols) = broadcast(&[
            ("alpha", alpha.as_array()),
            ("r", r.as_array()),
            ("theta", theta.as_array()),
            ("beta", beta.as_array()),
            ("u0", u0.as_array()),
        ])?;
        let n: usize = shape.iter().product();
        let chi = self.inner.chi();
        let results: Vec<Result<janus_particle::Estimate<PlanarVelocity>, ParticleError>> = py
            .detach(|| {
                (0..n)
                    .into_par_iter()
                    .map(|i| {
                        let c = |k: usize| cols[k].get(i);
                        let params = JanusParams::new(chi, c(3), c(4))?;
                        self.inner.velocity(&params, c(0), c(1), c(2))
                    })
                    .collect()
            });
        let mut v = Vec::with_capacity(n);
        for (i, res) in results.into_iter().enumerate() {
            v.push(
                res.map_err(|e| particle_with_message(&e, format!("{e}{}", at_index(&shape, i))))?,
            );
        }
        let comp = |f: fn(&janus_particle::Estimate<PlanarVelocity>) -> f64| {
            v.iter().map(f).collect::<Vec<f64>>()
        };
        PyTuple::new(
            py,
            [
                to_array(py, &shape, comp(|s| s.value.u_r))?.into_any(),
                to_array(py, &shape, comp(|s| s.value.u_phi))?.into_any(),
                to_array(py, &shape, comp(|s| s.value.omega_z))?.into_any(),
                to_array(py, &shape, comp(|s| s.error))?.into_any(),
            ],
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "Spheroid(aspect={}, chi={}, dof={})",
            self.inner.aspect(),
            self.inner.chi(),
            self.inner.unknowns()
        )
    }
}

/// Add the classes to the `bem` submodule.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Particle>()?;
    m.add_class::<Spheroid>()?;
    Ok(())
}
