//! The assembled, factored Stokes problem of one mesh: the six rigid-body solutions, the resistance
//! matrix, and the two routes to the velocities of a force- and torque-free particle with slip
//! (module doc of [`crate::stokes`]).
//!
//! Tested by: `crates/bem/src/stokes/tests.rs` (`rigid_sphere_drag_traction_torque`,
//! `squirmer_velocity_routes_and_field`, `gmres_iterations_are_moderate`,
//! `errors_carry_the_offending_value`), `crates/bem/tests/stokes/rigid.rs`.

use super::adjoint::MassMatrix;
use super::discontinuous;
use super::operators::{assemble_stokes, double_layer_operator, rigid_rhs};
use super::surface::{
    generalized_force, interpolate, nodal_weights, rigid_mode, surface_rule, QuadPoint,
    SlipQuadrature, SurfacePoint,
};
use crate::element::shape;
use crate::error::BemError;
use crate::integrate::QuadratureOptions;
use crate::solver::{gmres, matvec, GmresOptions, GmresSolution};
use crate::space::BoundarySpace;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::Mat;
use nalgebra::{Matrix6, Vector3, Vector6};
use std::time::Instant;

/// Options of [`StokesProblem::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct StokesOptions {
    /// Dynamic viscosity `mu > 0`.
    pub viscosity: f64,
    /// Reference point `x0` of rotations and torques.
    pub centre: Vector3<f64>,
    /// Surface rule of the O(N) integrals (slip against traction, forces).
    pub surface: SlipQuadrature,
    /// Element-integral options of the assembly; `None` uses the space's own (the singular rules and the
    /// precomputed regular rules always come from the space; only the regime ratios and depth of these
    /// options are read).
    pub quadrature: Option<QuadratureOptions>,
}

impl Default for StokesOptions {
    fn default() -> Self {
        Self {
            viscosity: 1.0,
            centre: Vector3::zeros(),
            surface: SlipQuadrature::default(),
            quadrature: None,
        }
    }
}

impl StokesOptions {
    /// Set the viscosity (checked: finite and positive).
    pub fn with_viscosity(mut self, mu: f64) -> Result<Self, BemError> {
        if !(mu.is_finite() && mu > 0.0) {
            return Err(BemError::InvalidOption {
                name: "viscosity",
                value: mu,
                reason: "must be finite and positive",
            });
        }
        self.viscosity = mu;
        Ok(self)
    }

    /// Set the reference point of rotations and torques.
    pub fn with_centre(mut self, x0: Vector3<f64>) -> Self {
        self.centre = x0;
        self
    }

    /// Set the surface rule.
    pub fn with_surface(mut self, surface: SlipQuadrature) -> Self {
        self.surface = surface;
        self
    }

    /// Set the element-integral regime ratios of the assembly (checked:
    /// `far_ratio >= mid_ratio >= 0.5`, finite).
    pub fn with_quadrature(mut self, q: QuadratureOptions) -> Result<Self, BemError> {
        check_quadrature(&q)?;
        self.quadrature = Some(q);
        Ok(self)
    }

    /// The assembly regime switch used for the timed Janus route: the 7-point rule beyond 4 bounding
    /// radii, 6 x 6 Gauss beyond 1.2, adaptive subdivision closer (changes the sphere's resistance by
    /// 1e-8 relative against the default 8 / 2, at 40 % of the assembly time).
    pub fn fast_quadrature(self) -> Self {
        Self {
            quadrature: Some(QuadratureOptions {
                far_ratio: 4.0,
                mid_ratio: 1.2,
                ..QuadratureOptions::default()
            }),
            ..self
        }
    }
}

fn check_quadrature(q: &QuadratureOptions) -> Result<(), BemError> {
    if !(q.mid_ratio.is_finite() && q.mid_ratio >= 0.5) {
        return Err(BemError::InvalidOption {
            name: "mid_ratio",
            value: q.mid_ratio,
            reason: "must be finite and at least 0.5",
        });
    }
    if !(q.far_ratio.is_finite() && q.far_ratio >= q.mid_ratio) {
        return Err(BemError::InvalidOption {
            name: "far_ratio",
            value: q.far_ratio,
            reason: "must be finite and at least mid_ratio",
        });
    }
    Ok(())
}

/// A slip value at a point of an element, with its quadrature weight (weight times surface Jacobian):
/// the input of [`StokesProblem::velocity_from_samples`] when the slip is only known at given points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipSample {
    /// Element index.
    pub element: usize,
    /// Reference coordinates in the element.
    pub xi: [f64; 2],
    /// Quadrature weight times the surface Jacobian.
    pub w: f64,
    /// The slip there.
    pub slip: Vector3<f64>,
}

/// A slip (or any surface velocity) given to the solver.
#[derive(Clone, Copy)]
pub enum SlipData<'a> {
    /// Values at the nodes of the space (continuous P1/P2 interpolant).
    Nodal(&'a [Vector3<f64>]),
    /// A function of the surface point, evaluated at the quadrature points of the surface rule
    /// (reciprocal route) or at the nodes (full route). Must return finite values there.
    Function(&'a (dyn Fn(&SurfacePoint) -> Vector3<f64> + Sync)),
    /// Values at each element's own nodes (entry `e`, local node `a` in the order of
    /// [`BoundarySpace::elements`]; unused entries of P1 elements ignored): a piecewise P1/P2 density that
    /// may jump across element edges ([`super::discontinuous`]).
    PerElement(&'a [[Vector3<f64>; 6]]),
}

impl std::fmt::Debug for SlipData<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SlipData::Nodal(v) => write!(f, "SlipData::Nodal({} nodes)", v.len()),
            SlipData::Function(_) => write!(f, "SlipData::Function"),
            SlipData::PerElement(v) => write!(f, "SlipData::PerElement({} elements)", v.len()),
        }
    }
}

/// Rigid-body velocities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidVelocity {
    /// Translational velocity `U`.
    pub u: Vector3<f64>,
    /// Angular velocity `Omega` about the centre `x0`.
    pub omega: Vector3<f64>,
}

impl RigidVelocity {
    fn from6(v: &Vector6<f64>) -> Self {
        Self {
            u: Vector3::new(v[0], v[1], v[2]),
            omega: Vector3::new(v[3], v[4], v[5]),
        }
    }
    fn to6(self) -> Vector6<f64> {
        Vector6::new(
            self.u.x,
            self.u.y,
            self.u.z,
            self.omega.x,
            self.omega.y,
            self.omega.z,
        )
    }
}

/// The full solution: velocities, traction and the surface velocity (lab frame).
#[derive(Debug, Clone, PartialEq)]
pub struct TractionSolution {
    /// `U`, `Omega`.
    pub velocity: RigidVelocity,
    /// Traction `f = sigma . n` (fluid on body) at the nodes, layout `3 j + c`.
    pub traction: Vec<f64>,
    /// Surface velocity `U + Omega x (x - x0) + u_s` at the nodes, layout `3 j + c` (for a
    /// [`SlipData::PerElement`] slip with the angle-weighted nodal means of the slip).
    pub surface_velocity: Vec<f64>,
    /// For a [`SlipData::PerElement`] slip: the surface velocity at each element's own nodes (what the
    /// double layer of the flow field integrates); `None` otherwise.
    pub element_velocity: Option<Vec<[Vector3<f64>; 6]>>,
    /// Relative residual of the traction solve `|b - A f| / |b|`.
    pub residual: f64,
    /// Net force and torque of the traction (zero up to discretization error).
    pub net_force: [f64; 6],
}

/// Wall-clock seconds of the set-up.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StokesTimings {
    /// Assembly of both operators.
    pub assembly_s: f64,
    /// LU factorization.
    pub factor_s: f64,
    /// The six rigid-body solves and the resistance matrix.
    pub modes_s: f64,
}

/// The assembled, factored problem of one mesh with its six rigid-body solutions.
#[derive(Debug)]
pub struct StokesProblem {
    space: BoundarySpace,
    opts: StokesOptions,
    a: Mat<f64>,
    l: Mat<f64>,
    lu: PartialPivLu<f64>,
    rule: Vec<QuadPoint>,
    weights: Vec<f64>,
    modes: Vec<Vec<f64>>,
    rigid_rhs: Mat<f64>,
    adjoint: Vec<Vec<f64>>,
    modes_at_q: Vec<[Vector3<f64>; 6]>,
    resistance: Matrix6<f64>,
    resistance_inv: Matrix6<f64>,
    element_weights: Vec<[f64; 6]>,
    timings: StokesTimings,
}

fn check_finite(x: &Mat<f64>, what: &'static str) -> Result<(), BemError> {
    for j in 0..x.ncols() {
        for i in 0..x.nrows() {
            if !x[(i, j)].is_finite() {
                return Err(BemError::NonFinite {
                    what,
                    index: i + x.nrows() * j,
                    value: x[(i, j)],
                });
            }
        }
    }
    Ok(())
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

impl StokesProblem {
    /// Assemble `A = -(1/8pi) int G + n (int n . f) / |S|` and `L = (1/2) I + D_pv`, factor `A`, solve
    /// the six rigid-body problems and form the resistance matrix.
    pub fn new(space: BoundarySpace, opts: &StokesOptions) -> Result<Self, BemError> {
        let opts = opts.clone().with_viscosity(opts.viscosity)?;
        let n = space.n_dofs();
        let m = 3 * n;
        let t0 = Instant::now();
        if let Some(q) = &opts.quadrature {
            check_quadrature(q)?;
        }
        let ops = assemble_stokes(&space, &opts.centre, opts.quadrature.as_ref());
        let rigid = rigid_rhs(&space, &ops.double, &ops.rotations, &opts.centre);
        let l = double_layer_operator(ops.double);
        let rule = surface_rule(&space, &opts.surface);
        let weights = nodal_weights(&space, &rule);
        let area: f64 = weights.iter().sum();
        let normals = space.node_normals();
        let mut a = ops.single;
        for i in 0..n {
            for j in 0..n {
                for r in 0..3 {
                    for c in 0..3 {
                        a[(3 * i + r, 3 * j + c)] = -a[(3 * i + r, 3 * j + c)]
                            + normals[i][r] * weights[j] * normals[j][c] / area;
                    }
                }
            }
        }
        let assembly_s = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        if let Some(index) = (0..m * m).find(|&k| !a[(k % m, k / m)].is_finite()) {
            return Err(BemError::NonFinite {
                what: "single-layer matrix",
                index,
                value: a[(index % m, index / m)],
            });
        }
        let lu = a.partial_piv_lu();
        let factor_s = t1.elapsed().as_secs_f64();
        let t2 = Instant::now();
        let x0 = opts.centre;
        let mut rhs = rigid.clone();
        for k in 0..6 {
            for i in 0..m {
                rhs[(i, k)] *= opts.viscosity;
            }
        }
        let mut sol = rhs;
        lu.solve_in_place(sol.as_mut());
        check_finite(&sol, "rigid-mode traction")?;
        let modes: Vec<Vec<f64>> = (0..6)
            .map(|k| (0..m).map(|i| sol[(i, k)]).collect())
            .collect();
        let mut resistance = Matrix6::zeros();
        for (k, f) in modes.iter().enumerate() {
            let g = generalized_force(&space, &rule, f, &x0);
            for l in 0..6 {
                resistance[(l, k)] = -g[l];
            }
        }
        let resistance_inv =
            resistance
                .try_inverse()
                .ok_or_else(|| BemError::SingularResistance {
                    determinant: resistance.determinant(),
                })?;
        // Adjoint: Y = A^-T W^T, Z = L^T Y, g = M^-1 Z (module doc of [`super::adjoint`]).
        let mut wt = Mat::zeros(m, 6);
        for q in &rule {
            let dofs = &space.elements()[q.point.element];
            for k in 0..6 {
                let e = rigid_mode(k, &q.point.x, &x0);
                for a in 0..space.order().nodes() {
                    for c in 0..3 {
                        wt[(3 * dofs[a] + c, k)] += q.w * q.shape[a] * e[c];
                    }
                }
            }
        }
        lu.solve_transpose_in_place(wt.as_mut());
        check_finite(&wt, "adjoint solution")?;
        let z = l.transpose() * &wt;
        let mass = MassMatrix::new(&space, &rule);
        let mut adjoint = Vec::with_capacity(6);
        for k in 0..6 {
            let mut g = vec![0.0; m];
            for c in 0..3 {
                let b: Vec<f64> = (0..n).map(|j| z[(3 * j + c, k)]).collect();
                let x = mass.solve(&b, 1e-14)?;
                for j in 0..n {
                    g[3 * j + c] = x[j];
                }
            }
            adjoint.push(g);
        }
        let modes_at_q = rule
            .iter()
            .map(|q| {
                let mut v = [Vector3::zeros(); 6];
                for (k, g) in adjoint.iter().enumerate() {
                    v[k] = interpolate(&space, q, g);
                }
                v
            })
            .collect();
        let modes_s = t2.elapsed().as_secs_f64();
        let element_weights = discontinuous::node_weights(&space);
        Ok(Self {
            space,
            opts,
            a,
            l,
            lu,
            rule,
            weights,
            modes,
            rigid_rhs: rigid,
            adjoint,
            modes_at_q,
            resistance,
            resistance_inv,
            element_weights,
            timings: StokesTimings {
                assembly_s,
                factor_s,
                modes_s,
            },
        })
    }

    /// The boundary space.
    pub fn space(&self) -> &BoundarySpace {
        &self.space
    }
    /// The options.
    pub fn options(&self) -> &StokesOptions {
        &self.opts
    }
    /// Set-up timings.
    pub fn timings(&self) -> StokesTimings {
        self.timings
    }
    /// The resistance matrix `R`: `[F; L] = -R [U; Omega]` for a rigid motion without slip.
    pub fn resistance(&self) -> &Matrix6<f64> {
        &self.resistance
    }
    /// Traction of rigid-body mode `k < 6` (unit velocity), layout `3 j + c`.
    pub fn mode_traction(&self, k: usize) -> Option<&[f64]> {
        self.modes.get(k).map(|v| v.as_slice())
    }
    /// Adjoint traction `g^(k)` of mode `k < 6` ([`super::adjoint`]), layout `3 j + c`: the traction
    /// paired with slips in the resistance route.
    pub fn adjoint_traction(&self, k: usize) -> Option<&[f64]> {
        self.adjoint.get(k).map(|v| v.as_slice())
    }
    /// `int phi_j dS` per node.
    pub fn nodal_weights(&self) -> &[f64] {
        &self.weights
    }
    /// The mapped surface rule.
    pub fn surface_rule(&self) -> &[QuadPoint] {
        &self.rule
    }

    /// Traction of a prescribed rigid-body motion (no slip): `sum_k V_k f^(k)`.
    pub fn rigid_traction(&self, v: &RigidVelocity) -> Vec<f64> {
        let v6 = v.to6();
        let m = 3 * self.space.n_dofs();
        (0..m)
            .map(|i| (0..6).map(|k| v6[k] * self.modes[k][i]).sum())
            .collect()
    }

    /// Generalized force `[F; L]` of a nodal traction.
    pub fn generalized_force(&self, f: &[f64]) -> [f64; 6] {
        generalized_force(&self.space, &self.rule, f, &self.opts.centre)
    }

    /// Resistance route: `R [U; Omega] = int u_s . g^(k) dS` (reciprocal theorem) with the adjoint
    /// tractions `g^(k)` ([`StokesProblem::adjoint_traction`]) on the surface rule of the options (graded
    /// toward [`super::SingularSet`] nodes), O(N). Equals the full route for nodal slips; for smooth
    /// slips far more accurate than pairing with the collocation tractions.
    pub fn velocity_reciprocal(&self, slip: &SlipData) -> Result<RigidVelocity, BemError> {
        match slip {
            SlipData::Nodal(v) => self.check_nodal(v)?,
            SlipData::PerElement(v) => discontinuous::check(&self.space, v)?,
            SlipData::Function(_) => {}
        }
        let mut b = Vector6::zeros();
        for (qi, q) in self.rule.iter().enumerate() {
            let us = match slip {
                SlipData::Nodal(v) => {
                    let dofs = &self.space.elements()[q.point.element];
                    let mut s = Vector3::zeros();
                    for a in 0..self.space.order().nodes() {
                        s += v[dofs[a]] * q.shape[a];
                    }
                    s
                }
                SlipData::Function(f) => f(&q.point),
                SlipData::PerElement(v) => {
                    let mut s = Vector3::zeros();
                    for a in 0..self.space.order().nodes() {
                        s += v[q.point.element][a] * q.shape[a];
                    }
                    s
                }
            };
            if let Some(c) = (0..3).find(|&c| !us[c].is_finite()) {
                return Err(BemError::NonFinite {
                    what: "slip at a quadrature point",
                    index: 3 * qi + c,
                    value: us[c],
                });
            }
            for k in 0..6 {
                b[k] += q.w * us.dot(&self.modes_at_q[qi][k]);
            }
        }
        Ok(RigidVelocity::from6(&(self.resistance_inv * b)))
    }

    /// `[U; Omega] = R^-1 b` for precomputed reciprocal integrals `b_k = int u_s . f^(k) dS` (a caller
    /// that integrates against [`StokesProblem::mode_traction`] its own way).
    pub fn velocity_from_generalized(&self, b: &Vector6<f64>) -> RigidVelocity {
        RigidVelocity::from6(&(self.resistance_inv * b))
    }

    /// Resistance route for a slip known at sample points (e.g. a recovered gradient at a rule of the
    /// caller's): `R [U; Omega] = sum_s w_s u_s . g^(k)(x_s)`, with the adjoint tractions interpolated
    /// at the samples (suited to smooth slips; for a rough slip integrate against
    /// [`StokesProblem::mode_traction`] and use [`StokesProblem::velocity_from_generalized`]). O(samples).
    pub fn velocity_from_samples(&self, samples: &[SlipSample]) -> Result<RigidVelocity, BemError> {
        let ne = self.space.elements().len();
        let nb = self.space.order().nodes();
        let mut b = Vector6::zeros();
        for (i, s) in samples.iter().enumerate() {
            if s.element >= ne {
                return Err(BemError::InvalidOption {
                    name: "sample element",
                    value: s.element as f64,
                    reason: "element index out of range",
                });
            }
            for (what, v) in [
                ("sample weight", s.w),
                ("sample xi", s.xi[0]),
                ("sample eta", s.xi[1]),
            ] {
                if !v.is_finite() {
                    return Err(BemError::NonFinite {
                        what,
                        index: i,
                        value: v,
                    });
                }
            }
            if let Some(c) = (0..3).find(|&c| !s.slip[c].is_finite()) {
                return Err(BemError::NonFinite {
                    what: "sample slip",
                    index: 3 * i + c,
                    value: s.slip[c],
                });
            }
            let sh = shape(self.space.order(), s.xi[0], s.xi[1]);
            let dofs = &self.space.elements()[s.element];
            for (k, f) in self.adjoint.iter().enumerate() {
                let mut fk = Vector3::zeros();
                for a in 0..nb {
                    let j = dofs[a];
                    fk += Vector3::new(f[3 * j], f[3 * j + 1], f[3 * j + 2]) * sh.n[a];
                }
                b[k] += s.w * s.slip.dot(&fk);
            }
        }
        Ok(RigidVelocity::from6(&(self.resistance_inv * b)))
    }

    fn check_nodal(&self, v: &[Vector3<f64>]) -> Result<(), BemError> {
        if v.len() != self.space.n_dofs() {
            return Err(BemError::Length {
                what: "nodal slip",
                expected: self.space.n_dofs(),
                actual: v.len(),
            });
        }
        Ok(())
    }

    /// The slip at the nodes (layout `3 j + c`); for [`SlipData::PerElement`] the angle-weighted means of
    /// the one-sided values ([`super::discontinuous`]).
    pub fn nodal_slip(&self, slip: &SlipData) -> Result<Vec<f64>, BemError> {
        if let SlipData::PerElement(v) = slip {
            discontinuous::check(&self.space, v)?;
            return Ok(discontinuous::nodal_mean(
                &self.space,
                &self.element_weights,
                v,
            ));
        }
        let n = self.space.n_dofs();
        let mut out = vec![0.0; 3 * n];
        for j in 0..n {
            let v = match slip {
                SlipData::Nodal(v) => {
                    self.check_nodal(v)?;
                    v[j]
                }
                SlipData::PerElement(_) => unreachable!("handled above"),
                SlipData::Function(f) => {
                    let (e, a) = self.space.incidence()[j]
                        .first()
                        .copied()
                        .ok_or(BemError::OrphanNode { index: j })?;
                    f(&SurfacePoint {
                        x: self.space.nodes()[j].coords,
                        n: self.space.node_normals()[j],
                        element: e,
                        xi: self.space.order().node_ref(a),
                    })
                }
            };
            for c in 0..3 {
                if !v[c].is_finite() {
                    return Err(BemError::NonFinite {
                        what: "nodal slip",
                        index: 3 * j + c,
                        value: v[c],
                    });
                }
                out[3 * j + c] = v[c];
            }
        }
        Ok(out)
    }

    /// Full route: the traction solve for the slip on the factorization, then the six constraints by
    /// block elimination: `R [U; Omega] = F_s`, `f = f_s + sum_k V_k f^(k)`. A [`SlipData::PerElement`]
    /// slip enters the right-hand side with its jumps ([`super::discontinuous`]).
    pub fn solve_full(&self, slip: &SlipData) -> Result<TractionSolution, BemError> {
        let us = self.nodal_slip(slip)?;
        let mut lu_s = matvec(&self.l, &us);
        if let SlipData::PerElement(v) = slip {
            let quad = self
                .opts
                .quadrature
                .as_ref()
                .unwrap_or(self.space.quadrature());
            let jump = discontinuous::jump_rhs(&self.space, quad, v, &us);
            for (b, j) in lu_s.iter_mut().zip(&jump) {
                *b += j;
            }
        }
        let b: Vec<f64> = lu_s.iter().map(|v| v * self.opts.viscosity).collect();
        let mut fm = Mat::from_fn(b.len(), 1, |i, _| b[i]);
        self.lu.solve_in_place(fm.as_mut());
        check_finite(&fm, "traction")?;
        let fs: Vec<f64> = (0..b.len()).map(|i| fm[(i, 0)]).collect();
        let res: Vec<f64> = matvec(&self.a, &fs)
            .iter()
            .zip(&b)
            .map(|(a, b)| a - b)
            .collect();
        let bn = norm(&b);
        let residual = if bn > 0.0 { norm(&res) / bn } else { 0.0 };
        let gs = generalized_force(&self.space, &self.rule, &fs, &self.opts.centre);
        let v6 = self.resistance_inv * Vector6::from_column_slice(&gs);
        let velocity = RigidVelocity::from6(&v6);
        let mut traction = fs;
        for k in 0..6 {
            for (t, m) in traction.iter_mut().zip(&self.modes[k]) {
                *t += v6[k] * m;
            }
        }
        let x0 = self.opts.centre;
        let mut surface_velocity = us;
        for (j, p) in self.space.nodes().iter().enumerate() {
            let r = velocity.u + velocity.omega.cross(&(p.coords - x0));
            for c in 0..3 {
                surface_velocity[3 * j + c] += r[c];
            }
        }
        let net_force = generalized_force(&self.space, &self.rule, &traction, &x0);
        let element_velocity = match slip {
            SlipData::PerElement(v) => Some(
                v.iter()
                    .zip(self.space.elements())
                    .map(|(ve, dofs)| {
                        let mut out = *ve;
                        for (o, &j) in out.iter_mut().zip(dofs).take(self.space.order().nodes()) {
                            let p = self.space.nodes()[j].coords;
                            *o += velocity.u + velocity.omega.cross(&(p - x0));
                        }
                        out
                    })
                    .collect(),
            ),
            _ => None,
        };
        Ok(TractionSolution {
            velocity,
            traction,
            surface_velocity,
            element_velocity,
            residual,
            net_force,
        })
    }

    /// GMRES on the same dense operator for rigid mode `k`'s right-hand side (a conditioning diagnostic:
    /// iterations versus mesh size).
    pub fn gmres_diagnostic(
        &self,
        k: usize,
        opts: &GmresOptions,
    ) -> Result<GmresSolution, BemError> {
        let m = self.rigid_rhs.nrows();
        let b: Vec<f64> = (0..m).map(|i| self.rigid_rhs[(i, k % 6)]).collect();
        gmres(|v| matvec(&self.a, v), &b, opts)
    }

    /// Internal access for the field evaluation.
    pub(crate) fn viscosity(&self) -> f64 {
        self.opts.viscosity
    }
}
