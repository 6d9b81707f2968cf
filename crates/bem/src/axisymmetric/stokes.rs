//! Stokes flow outside a rigid body of revolution with prescribed slip, one azimuthal mode at a time:
//! the resistance problems, the resistance matrix and the force- and torque-free velocities.
//!
//! Conventions of [`crate::stokes`]: viscosity `mu`, normal out of the body, `f = sigma . n` the traction
//! the fluid exerts on the body, Stokeslet `G = I / r + r r / r^3`, stresslet `T = -6 r r r / r^5`,
//! torques about the origin (the spheroid's centre). On the surface
//!
//!   `(1/2) u + D_pv u = -V f`,  `(V f)(x) = (1/8 pi mu) int G(x - y) f(y) dS_y`,
//!
//! a FIRST-kind equation for the traction `f` given the surface velocity `u`. A field of mode `m` has
//! the cylindrical components `(u_rho cos(m phi), u_phi sin(m phi), u_z cos(m phi))` (mode 0: the
//! meridional pair and the swirl `u_phi`), so the equation reduces to the meridian with the ring kernels
//! of [`super::stokes_ring`] (3 unknowns per node, layout `3 j + c`, `c = (rho, phi, z)`). The rigid
//! motions of the two modes, unit amplitudes `e^(k)`:
//!
//! - mode 0: `k = 0` translation along the axis `e_z` (`(0, 0, 1)`), `k = 1` rotation about it
//!   `e_z x x` (`(0, rho, 0)`);
//! - mode 1: `k = 0` translation across it `e_x` (`(1, -1, 0)`), `k = 1` rotation about `e_y`,
//!   `e_y x x = (z, 0, -x)` (`(z, -z, -rho)`).
//!
//! The other parity of mode 1, `(u_rho sin, -u_phi cos, u_z sin)`, is the same field turned by `+pi/2`
//! about the axis: its velocities are `U_y = U`, `Omega_x = -Omega` of the mode-1 result.
//!
//! ## Routes (as in [`crate::stokes`])
//! - **Resistance**: `(1/2 + D) e = e` for a rigid motion, so `-V f^(k) = e^(k)`; the resistance matrix
//!   `R_lk = -int e^(l) . f^(k) dS` (`[F; L] = -R [U; Omega]`), and for a slip `u_s` the reciprocal
//!   theorem `R [U; Omega] = int u_s . f^(k) dS` ([`AxisymmetricStokes::velocity_reciprocal`]).
//! - **Full**: `-V f_s = (1/2 + D) u_s`, then `R [U; Omega] = int e^(k) . f_s dS` and
//!   `f = f_s + sum_k V_k f^(k)` ([`AxisymmetricStokes::solve_full`]).
//!
//! Surface integrals of two fields of the mode: `int u . f dS = c_m int (u . f) rho s dt` with
//! `c_0 = 2 pi`, `c_1 = pi`. `V` of mode 0 has the null vector `n` (incompressibility); the rank-one term
//! `n (int n . f dS) / |S|` removes it (the solution has `int n . f dS = 0`; no force or torque is lost).
//!
//! Discretization: Nystrom on the graded Gauss panels of [`super::panels`], collocation at the nodes,
//! the near field by product integration (bisection toward the target, as in [`super::neumann`]); dense
//! LU, factored once per mode for both routes. Two panel sets of one [`PanelOptions`]: the slip panels
//! (graded toward the breakpoints, where a slip may jump) carry the slip, the full route and the
//! pairing integrals; the resistance problems are solved without breakpoints and their smooth tractions
//! interpolated to the slip nodes. (The first-kind system's condition number grows like the inverse
//! node spacing, so on a strongly graded set rounding leaves O(1) noise in the traction of the smallest
//! panels: invisible to smooth data, but it would enter the reciprocal integral of a slip that jumps
//! there, 1e-10 at the default grading.) A slip that jumps makes the full route's traction `O(1/s)` at
//! the jump; grading ratio 0.3 over 16 layers resolves it (ratio 0.15 stops at 1e-12).
//!
//! The traction is fixed by `int n . f dS = 0`; on a body symmetric about `z = 0` (a spheroid) that is
//! the true traction (pressure zero at infinity), so the reciprocal route holds for slips with a net
//! flux too.
//!
//! Accuracy (the tests, 208 nodes per mode without breakpoints, 720 + 208 with a rim): the sphere's and
//! the spheroids' (aspect ratios 2 and 4) resistance to 1e-14, tractions to 1e-11 of their largest
//! value, the two routes and Eq. 3 on the sphere to 5e-14 for smooth and rim-jumping slips. Set-up in
//! the dev profile on 2 shared cores: 0.5 s assembly and 0.05 s LU per mode without a rim, 3 s and
//! 1.3 s with one.
//!
//! Tested by: `crates/bem/tests/bem/axisymmetric_stokes.rs`
//! (`sphere_drag_torque_and_uniform_tractions_along_and_across_the_axis`,
//! `double_layer_reproduces_rigid_motions_on_spheroids`,
//! `spheroid_drag_torque_and_translation_traction_match_jeffery`,
//! `squirmer_moves_at_two_thirds_b1_along_and_across_the_axis`,
//! `janus_sphere_slip_velocities_match_eq3_by_both_routes`,
//! `spheroid_routes_agree_by_the_reciprocal_theorem`).

use super::meridian::Meridian;
use super::panels::{PanelOptions, Panels};
use super::ring::RingPair;
use super::stokes_ring::{stokes_ring_kernels, StokesRingKernels, MAX_STOKES_MODE};
use crate::error::BemError;
use crate::quadrature::gauss_legendre_unit;
use crate::solver::{matvec, DenseLu};
use faer::Mat;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::time::Instant;

/// Set-up times (seconds).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisymmetricStokesTimings {
    /// Assembly of `V` and `1/2 + D`.
    pub assembly_s: f64,
    /// LU factorization.
    pub factor_s: f64,
    /// The two rigid-body solves and the resistance matrix.
    pub modes_s: f64,
}

/// The rigid-body velocity amplitudes of a mode: mode 0 `(U_z, Omega_z)`, mode 1 `(U_x, Omega_y)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModeVelocity {
    /// `U_z` (mode 0) or `U_x` (mode 1).
    pub translation: f64,
    /// `Omega_z` (mode 0) or `Omega_y` (mode 1).
    pub rotation: f64,
}

/// The full route's result.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisymmetricStokesSolution {
    /// `(U, Omega)` of the mode.
    pub velocity: ModeVelocity,
    /// Traction amplitudes `(f_rho, f_phi, f_z)` at the nodes.
    pub traction: Vec<[f64; 3]>,
    /// Relative residual of the traction solve.
    pub residual: f64,
    /// `(F, L)` of the traction (zero up to discretization error).
    pub net_force: [f64; 2],
}

/// One assembled and factored system: `-(1/8 pi) V_m` (+ the rank-one term for mode 0) and
/// `(1/2) I + D_m` on a panel set.
#[derive(Debug)]
struct System {
    panels: Panels,
    /// `rho s` at the nodes.
    jacobian: Vec<f64>,
    /// `(rho, z)` at the nodes.
    points: Vec<[f64; 2]>,
    a: Mat<f64>,
    l: Mat<f64>,
    lu: DenseLu,
}

/// The assembled, factored Stokes problem of one mode on a body of revolution: the slip panels' system
/// and the resistance problems' (module doc).
#[derive(Debug)]
pub struct AxisymmetricStokes {
    meridian: Meridian,
    mode: u32,
    viscosity: f64,
    slip: System,
    /// The resistance system (`None`: no breakpoints, the slip system serves).
    smooth: Option<System>,
    /// `f^(k)` at the slip nodes.
    rigid: [Vec<[f64; 3]>; 2],
    resistance: [[f64; 2]; 2],
    resistance_inv: [[f64; 2]; 2],
    timings: AxisymmetricStokesTimings,
}

/// Bisection depth limit of the near-field integration (pieces of `2^-44` of a panel).
const MAX_DEPTH: u32 = 44;

/// The accumulated `(single, double)` 3x3 blocks of one target and one source node.
type Blocks = ([[f64; 3]; 3], [[f64; 3]; 3]);

/// One target row of blocks, per source node.
type RowBlocks = Vec<Blocks>;

/// The cylindrical amplitudes of rigid motion `k` of mode `m` (module doc) at `(rho, z)`.
fn rigid_amplitudes(m: u32, k: usize, [rho, z]: [f64; 2]) -> [f64; 3] {
    match (m, k) {
        (0, 0) => [0.0, 0.0, 1.0],
        (0, 1) => [0.0, rho, 0.0],
        (_, 0) => [1.0, -1.0, 0.0],
        (_, 1) => [z, -z, -rho],
        _ => [0.0; 3],
    }
}

/// `c_m w_j rho_j s_j` per node (module doc).
fn weights_of(m: u32, panels: &Panels, jacobian: &[f64]) -> Vec<f64> {
    let cm = if m == 0 { 2.0 * PI } else { PI };
    panels
        .weights()
        .iter()
        .zip(jacobian)
        .map(|(w, j)| cm * w * j)
        .collect()
}

impl AxisymmetricStokes {
    /// Assemble and factor mode `m` (0 or 1) of the body `meridian` for viscosity `mu`: the slip
    /// panels `Panels::new(breaks, opts)`, the resistance problems on `Panels::new(&[], opts)` (one
    /// system when `breaks` is empty), the two rigid-body tractions and the resistance matrix.
    pub fn new(
        meridian: Meridian,
        mode: u32,
        breaks: &[f64],
        opts: &PanelOptions,
        viscosity: f64,
    ) -> Result<Self, BemError> {
        if mode > MAX_STOKES_MODE {
            return Err(BemError::InvalidOption {
                name: "mode",
                value: f64::from(mode),
                reason: "Stokes ring kernels exist for modes 0 and 1",
            });
        }
        if !(viscosity.is_finite() && viscosity > 0.0) {
            return Err(BemError::InvalidOption {
                name: "viscosity",
                value: viscosity,
                reason: "must be finite and positive",
            });
        }
        let slip_panels = Panels::new(breaks, opts)?;
        let mut timings = AxisymmetricStokesTimings::default();
        let slip = System::new(&meridian, mode, slip_panels, &mut timings)?;
        let smooth = if breaks.is_empty() {
            None
        } else {
            Some(System::new(
                &meridian,
                mode,
                Panels::new(&[], opts)?,
                &mut timings,
            )?)
        };
        let t2 = Instant::now();
        let sys = smooth.as_ref().unwrap_or(&slip);
        let n = sys.panels.len();
        let weights = weights_of(mode, &sys.panels, &sys.jacobian);
        let mut nodal: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
        for (k, f) in nodal.iter_mut().enumerate() {
            let e: Vec<f64> = sys
                .points
                .iter()
                .flat_map(|&x| rigid_amplitudes(mode, k, x))
                .map(|v| v * viscosity)
                .collect();
            *f = sys.lu.solve(&e)?;
        }
        let mut resistance = [[0.0; 2]; 2];
        for (l, row) in resistance.iter_mut().enumerate() {
            for (k, r) in row.iter_mut().enumerate() {
                *r = -(0..n)
                    .map(|j| {
                        let e = rigid_amplitudes(mode, l, sys.points[j]);
                        weights[j] * (0..3).map(|c| e[c] * nodal[k][3 * j + c]).sum::<f64>()
                    })
                    .sum::<f64>();
            }
        }
        let rigid = [0, 1].map(|k| {
            if smooth.is_none() {
                nodal[k]
                    .chunks_exact(3)
                    .map(|c| [c[0], c[1], c[2]])
                    .collect()
            } else {
                sys.interpolate(&nodal[k], slip.panels.nodes())
            }
        });
        let r = resistance;
        let det = r[0][0] * r[1][1] - r[0][1] * r[1][0];
        if !(det.is_finite() && det.abs() > 1e-300) {
            return Err(BemError::SingularResistance { determinant: det });
        }
        let resistance_inv = [
            [r[1][1] / det, -r[0][1] / det],
            [-r[1][0] / det, r[0][0] / det],
        ];
        timings.modes_s = t2.elapsed().as_secs_f64();
        Ok(Self {
            meridian,
            mode,
            viscosity,
            slip,
            smooth,
            rigid,
            resistance,
            resistance_inv,
            timings,
        })
    }

    /// The meridian.
    pub fn meridian(&self) -> &Meridian {
        &self.meridian
    }
    /// The mode.
    pub fn mode(&self) -> u32 {
        self.mode
    }
    /// The viscosity.
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }
    /// The slip panels (graded toward the breakpoints): the nodes of slips and tractions.
    pub fn panels(&self) -> &Panels {
        &self.slip.panels
    }
    /// The panels of the resistance problems (no breakpoints; the slip panels when there are none).
    pub fn resistance_panels(&self) -> &Panels {
        &self.smooth.as_ref().unwrap_or(&self.slip).panels
    }
    /// Set-up times.
    pub fn timings(&self) -> AxisymmetricStokesTimings {
        self.timings
    }
    /// The system matrix `-(1/8 pi) V_m` (with the rank-one term for mode 0) on the slip panels,
    /// layout `3 j + c`.
    pub fn single_layer_matrix(&self) -> &Mat<f64> {
        &self.slip.a
    }
    /// The matrix of `(1/2) I + D_m` on the slip panels, layout `3 j + c`.
    pub fn double_layer_matrix(&self) -> &Mat<f64> {
        &self.slip.l
    }
    /// The resistance matrix `R_lk = -int e^(l) . f^(k) dS` of the mode (module doc).
    pub fn resistance(&self) -> [[f64; 2]; 2] {
        self.resistance
    }
    /// The traction amplitudes `f^(k)` of rigid motion `k < 2` of the mode at unit amplitude, at the
    /// slip nodes.
    pub fn rigid_traction(&self, k: usize) -> Option<&[[f64; 3]]> {
        self.rigid.get(k).map(|v| v.as_slice())
    }

    /// The cylindrical amplitudes of rigid motion `k` (module doc) at slip node `j` (`k > 1`: zero).
    pub fn rigid_field(&self, k: usize, j: usize) -> [f64; 3] {
        rigid_amplitudes(self.mode, k, self.slip.points[j])
    }

    /// The surface weight of each slip node: `c_m w_j rho_j s_j` (module doc).
    pub fn surface_weights(&self) -> Vec<f64> {
        weights_of(self.mode, &self.slip.panels, &self.slip.jacobian)
    }

    /// `int u . f dS` of two nodal fields of the mode (amplitudes; the nodal Gauss rule).
    pub fn pairing(&self, u: &[[f64; 3]], f: &[[f64; 3]]) -> f64 {
        self.surface_weights()
            .iter()
            .zip(u.iter().zip(f))
            .map(|(w, (a, b))| w * (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]))
            .sum()
    }

    /// The generalized force `[int e^(0) . f dS, int e^(1) . f dS]` (mode 0: `(F_z, L_z)`; mode 1:
    /// `(F_x, L_y)`).
    pub fn generalized_force(&self, f: &[[f64; 3]]) -> [f64; 2] {
        let w = self.surface_weights();
        let mut out = [0.0; 2];
        for (k, o) in out.iter_mut().enumerate() {
            *o = (0..self.slip.panels.len())
                .map(|j| {
                    let e = self.rigid_field(k, j);
                    w[j] * (e[0] * f[j][0] + e[1] * f[j][1] + e[2] * f[j][2])
                })
                .sum();
        }
        out
    }

    /// The velocity `[U; Omega] = R^-1 b` of the generalized force pairing `b_k = int u_s . f^(k) dS`
    /// (the resistance route's last step, for callers that form the pairing themselves, e.g. by an
    /// adjoint).
    pub fn velocity_of_pairing(&self, b: [f64; 2]) -> ModeVelocity {
        self.velocity_from(b)
    }

    fn velocity_from(&self, b: [f64; 2]) -> ModeVelocity {
        let r = &self.resistance_inv;
        ModeVelocity {
            translation: r[0][0] * b[0] + r[0][1] * b[1],
            rotation: r[1][0] * b[0] + r[1][1] * b[1],
        }
    }

    fn check_slip(&self, slip: &[[f64; 3]]) -> Result<(), BemError> {
        if slip.len() != self.slip.panels.len() {
            return Err(BemError::Length {
                what: "axisymmetric slip",
                expected: self.slip.panels.len(),
                actual: slip.len(),
            });
        }
        for (index, value) in slip.iter().flatten().copied().enumerate() {
            if !value.is_finite() {
                return Err(BemError::NonFinite {
                    what: "axisymmetric slip",
                    index,
                    value,
                });
            }
        }
        Ok(())
    }

    /// Resistance route: `R [U; Omega] = int u_s . f^(k) dS` for the slip amplitudes `u_s` at the nodes
    /// (piecewise smooth: may jump between panels), O(N).
    pub fn velocity_reciprocal(&self, slip: &[[f64; 3]]) -> Result<ModeVelocity, BemError> {
        self.check_slip(slip)?;
        Ok(self.velocity_from([
            self.pairing(slip, &self.rigid[0]),
            self.pairing(slip, &self.rigid[1]),
        ]))
    }

    /// Full route: the traction of the slip on the factorization, `R [U; Omega] = int e^(k) . f_s dS`,
    /// and the traction `f = f_s + sum_k V_k f^(k)` of the free body.
    pub fn solve_full(&self, slip: &[[f64; 3]]) -> Result<AxisymmetricStokesSolution, BemError> {
        self.check_slip(slip)?;
        let us: Vec<f64> = slip.iter().flatten().copied().collect();
        let b: Vec<f64> = matvec(&self.slip.l, &us)
            .iter()
            .map(|v| v * self.viscosity)
            .collect();
        let fs = self.slip.lu.solve(&b)?;
        let res: f64 = matvec(&self.slip.a, &fs)
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt();
        let bn = b.iter().map(|x| x * x).sum::<f64>().sqrt();
        let residual = if bn > 0.0 { res / bn } else { res };
        let fs: Vec<[f64; 3]> = fs.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let velocity = self.velocity_from(self.generalized_force(&fs));
        let traction: Vec<[f64; 3]> = fs
            .iter()
            .zip(self.rigid[0].iter().zip(&self.rigid[1]))
            .map(|(f, (f0, f1))| {
                let mut out = *f;
                for c in 0..3 {
                    out[c] += velocity.translation * f0[c] + velocity.rotation * f1[c];
                }
                out
            })
            .collect();
        let net_force = self.generalized_force(&traction);
        Ok(AxisymmetricStokesSolution {
            velocity,
            traction,
            residual,
            net_force,
        })
    }
}

/// `out += w * k` for both blocks.
fn add(out: &mut Blocks, k: &StokesRingKernels, w: f64) {
    for r in 0..3 {
        for c in 0..3 {
            out.0[r][c] += w * k.single[r][c];
            out.1[r][c] += w * k.double[r][c];
        }
    }
}

impl System {
    /// Assemble and factor mode `m` on `panels`, adding the times to `timings`.
    fn new(
        mer: &Meridian,
        m: u32,
        panels: Panels,
        timings: &mut AxisymmetricStokesTimings,
    ) -> Result<Self, BemError> {
        let t0 = Instant::now();
        let points: Vec<[f64; 2]> = panels.nodes().iter().map(|&t| mer.point(t)).collect();
        let jacobian: Vec<f64> = panels
            .nodes()
            .iter()
            .zip(&points)
            .map(|(&t, p)| p[0] * mer.speed(t))
            .collect();
        let n = panels.len();
        let quad = Quadrature {
            mer,
            m,
            panels: &panels,
            jacobian: &jacobian,
            leaf: gauss_legendre_unit(16),
        };
        let rows: Vec<RowBlocks> = (0..n)
            .into_par_iter()
            .map(|i| {
                let mut out = vec![([[0.0; 3]; 3], [[0.0; 3]; 3]); n];
                quad.row(points[i], panels.nodes()[i], &mut out);
                out
            })
            .collect();
        let size = 3 * n;
        let mut a = Mat::<f64>::zeros(size, size);
        let mut l = Mat::<f64>::zeros(size, size);
        for (i, row) in rows.iter().enumerate() {
            for (j, (s, d)) in row.iter().enumerate() {
                for r in 0..3 {
                    for c in 0..3 {
                        a[(3 * i + r, 3 * j + c)] = -s[r][c];
                        l[(3 * i + r, 3 * j + c)] = d[r][c];
                    }
                }
            }
            for r in 0..3 {
                l[(3 * i + r, 3 * i + r)] += 0.5;
            }
        }
        if m == 0 {
            // n (int n . f dS) / |S| on the meridional components.
            let weights = weights_of(m, &panels, &jacobian);
            let area: f64 = weights.iter().sum();
            let normals: Vec<[f64; 2]> = panels.nodes().iter().map(|&t| mer.normal(t)).collect();
            for i in 0..n {
                for j in 0..n {
                    for (r, ni) in [(0, normals[i][0]), (2, normals[i][1])] {
                        for (c, nj) in [(0, normals[j][0]), (2, normals[j][1])] {
                            a[(3 * i + r, 3 * j + c)] += ni * weights[j] * nj / area;
                        }
                    }
                }
            }
        }
        timings.assembly_s += t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let lu = DenseLu::new(&a)?;
        timings.factor_s += t1.elapsed().as_secs_f64();
        Ok(Self {
            panels,
            jacobian,
            points,
            a,
            l,
            lu,
        })
    }

    /// The panel interpolant of the nodal field `f` (layout `3 j + c`) at the parameters `ts`.
    fn interpolate(&self, f: &[f64], ts: &[f64]) -> Vec<[f64; 3]> {
        let n = self.panels.len();
        let comps: [Vec<f64>; 3] = [0, 1, 2].map(|c| (0..n).map(|j| f[3 * j + c]).collect());
        ts.iter()
            .map(|&t| {
                let p = self.panels.panel_of(t);
                [0, 1, 2].map(|c| self.panels.interpolate(p, &comps[c], t).0)
            })
            .collect()
    }
}

/// The product integration of one panel set (borrowed while assembling).
struct Quadrature<'a> {
    mer: &'a Meridian,
    m: u32,
    panels: &'a Panels,
    jacobian: &'a [f64],
    leaf: Vec<(f64, f64)>,
}

impl Quadrature<'_> {
    /// The kernel pair of the surface target at parameter `tx` and the ring at `t` (differences and
    /// offset from the curve's product formulas).
    fn pair(&self, x: [f64; 2], tx: f64, t: f64) -> RingPair {
        let y = self.mer.point(t);
        RingPair {
            rho: x[0],
            rho_s: y[0],
            diff: self.mer.difference(tx, t),
            normal: self.mer.normal(t),
            offset: self.mer.normal_offset(tx, t),
        }
    }

    /// The row of 3x3 kernel blocks of the surface target `x` (parameter `tx`): per source node `j`,
    /// `sum_j S_j f_j = int S^m f rho s dt` and the same for `T^m`.
    fn row(&self, x: [f64; 2], tx: f64, out: &mut [Blocks]) {
        let np = self.panels.order();
        let mut val = vec![0.0; np];
        for (p, &[t0, t1]) in self.panels.bounds().iter().enumerate() {
            let inside = tx > t0 && tx < t1;
            if !inside && self.mer.piece_is_far(x, t0, t1) {
                for j in p * np..(p + 1) * np {
                    if let Some(k) =
                        stokes_ring_kernels(self.m, &self.pair(x, tx, self.panels.nodes()[j]))
                    {
                        add(&mut out[j], &k, self.panels.weights()[j] * self.jacobian[j]);
                    }
                }
                continue;
            }
            let local = &mut out[p * np..(p + 1) * np];
            if inside {
                self.near(x, tx, p, t0, tx, 0, local, &mut val);
                self.near(x, tx, p, tx, t1, 0, local, &mut val);
            } else {
                self.near(x, tx, p, t0, t1, 0, local, &mut val);
            }
        }
    }

    /// Product integration over the piece `[t0, t1]` of panel `p` (bisection toward the target).
    #[allow(clippy::too_many_arguments)]
    fn near(
        &self,
        x: [f64; 2],
        tx: f64,
        p: usize,
        t0: f64,
        t1: f64,
        depth: u32,
        out: &mut [Blocks],
        val: &mut [f64],
    ) {
        if depth < MAX_DEPTH && !self.mer.piece_is_far(x, t0, t1) {
            let tm = 0.5 * (t0 + t1);
            self.near(x, tx, p, t0, tm, depth + 1, out, val);
            self.near(x, tx, p, tm, t1, depth + 1, out, val);
            return;
        }
        for &(s, w) in &self.leaf {
            let t = t0 + (t1 - t0) * s;
            let pair = self.pair(x, tx, t);
            if pair.diff == [0.0, 0.0] {
                continue;
            }
            let Some(k) = stokes_ring_kernels(self.m, &pair) else {
                continue;
            };
            let jw = w * (t1 - t0) * pair.rho_s * self.mer.speed(t);
            self.panels.basis_values(p, t, val);
            for (o, l) in out.iter_mut().zip(val.iter()) {
                add(o, &k, jw * l);
            }
        }
    }
}
