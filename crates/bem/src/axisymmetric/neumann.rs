//! The exterior Neumann problem on a body of revolution for one azimuthal mode, by a Nystrom method on
//! graded Gauss panels.
//!
//! For data `g(t) cos(m phi)` (a density on the surface, piecewise smooth in the meridian parameter `t`,
//! plus optional ring sources: line densities on circles `t = t_r`), the exterior harmonic `u(t) cos(m phi)`
//! with `du/dn = g` solves the boundary integral equation of [`crate::exterior`] reduced to the meridian:
//!
//!   `(1/2) u(t) - int_0^pi K_m(t, t') u(t') rho(t') s(t') dt'
//!      = -int_0^pi G_m(t, t') g(t') rho(t') s(t') dt' - sum_r lambda_r rho_r G_m(t, t_r)`,
//!
//! with the ring kernels `G_m`, `K_m` of [`super::ring`] (`rho s dt` the surface element without its
//! `dphi`). Off the surface the same integrals give `u(x) = (K u)(x) - (V g)(x)` at the point's azimuth 0
//! (times `cos(m phi)` elsewhere).
//!
//! Discretization: the unknowns are `u` at the Gauss points of [`super::panels::Panels`]; each row is
//! collocated at its node. A panel seen from a target farther than its own length (centre to target) is
//! integrated with its Gauss points; nearer panels (the target's own one split at the target) are
//! integrated by bisection until every piece is as far from the target as it is long, with 16-point Gauss
//! on the pieces and the panel's Lagrange basis at their points (product integration), down to pieces
//! `1e-13` of the panel: the logarithmic singularities of the ring kernels (and of the solution at ring
//! sources and data jumps) are integrated to rounding. Dense LU (faer), factored once per mode and reused
//! for every right-hand side.
//!
//! Tested by: `crates/bem/tests/bem/axisymmetric.rs` (sphere harmonics `P_l^m` for `m = 0, 1`: surface and
//! exterior values; the conducting spheroid's charge density as data gives a constant; a ring source and
//! a Janus flux jump against their Legendre series off the surface; `K 1 = -1/2` on spheroids).

use super::meridian::Meridian;
use super::modes::NearRule;
use super::panels::Panels;
use super::ring::{ring_kernels, RingPair, MAX_MODE};
use crate::error::BemError;
use crate::quadrature::gauss_legendre_unit;
use crate::solver::{matvec, DenseLu};
use faer::Mat;
use rayon::prelude::*;
use std::time::Instant;

/// A line source on the circle `t = t` of the surface: `density` per unit length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingSource {
    /// Meridian parameter of the circle (strictly inside `(0, pi)`).
    pub t: f64,
    /// Line density (flux per unit length of the circle, times `cos(m phi)`).
    pub density: f64,
}

/// Neumann data of one mode: values at the nodes of the panels (piecewise smooth: may jump between
/// panels) and ring sources.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxisymmetricData {
    /// `g` at every node of the panels.
    pub nodal: Vec<f64>,
    /// Line sources.
    pub rings: Vec<RingSource>,
}

/// Set-up times.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisymmetricTimings {
    /// Assembly of the two operators (seconds).
    pub assembly_s: f64,
    /// LU factorization (seconds).
    pub factor_s: f64,
}

/// The assembled and factored operator `(1/2) I - K_m` of one mode, with `V_m` for the data.
#[derive(Debug)]
pub struct AxisymmetricNeumann {
    meridian: Meridian,
    mode: u32,
    panels: Panels,
    /// `rho s` at the nodes.
    jacobian: Vec<f64>,
    /// `(rho, z)` at the nodes.
    points: Vec<[f64; 2]>,
    a: Mat<f64>,
    v: Mat<f64>,
    lu: DenseLu,
    timings: AxisymmetricTimings,
    leaf: Vec<(f64, f64)>,
    rule: NearRule,
}

/// Bisection depth limit of the near-field integration (pieces of `2^-44` of a panel).
const MAX_DEPTH: u32 = 44;

impl AxisymmetricNeumann {
    /// Assemble and factor mode `m` (0 or 1) on `panels` of `meridian`.
    pub fn new(meridian: Meridian, mode: u32, panels: Panels) -> Result<Self, BemError> {
        Self::with_rule(meridian, mode, panels, NearRule::Bisection)
    }

    /// [`Self::new`] with a chosen rule for the piece of a panel touching its own (surface) target:
    /// [`NearRule::Graded`] stops the bisection once the piece is below an eighth of its panel and
    /// `rho / 2` long and integrates it by `t' = t + w u^6` with 24-point Gauss (about 5x fewer kernel
    /// evaluations; [`Self::new`] keeps the bisection to `2^-44`).
    pub fn with_rule(
        meridian: Meridian,
        mode: u32,
        panels: Panels,
        rule: NearRule,
    ) -> Result<Self, BemError> {
        if mode > MAX_MODE {
            return Err(BemError::InvalidOption {
                name: "mode",
                value: f64::from(mode),
                reason: "ring kernels exist for modes 0 and 1",
            });
        }
        let t0 = Instant::now();
        let points: Vec<[f64; 2]> = panels.nodes().iter().map(|&t| meridian.point(t)).collect();
        let jacobian: Vec<f64> = panels
            .nodes()
            .iter()
            .zip(&points)
            .map(|(&t, p)| p[0] * meridian.speed(t))
            .collect();
        let mut op = Self {
            meridian,
            mode,
            panels,
            jacobian,
            points,
            a: Mat::zeros(0, 0),
            v: Mat::zeros(0, 0),
            lu: DenseLu::new(&Mat::<f64>::identity(1, 1))?,
            timings: AxisymmetricTimings::default(),
            leaf: gauss_legendre_unit(16),
            rule,
        };
        let n = op.panels.len();
        let rows: Vec<(Vec<f64>, Vec<f64>)> = (0..n)
            .into_par_iter()
            .map(|i| {
                let t = op.panels.nodes()[i];
                let mut k = vec![0.0; n];
                let mut g = vec![0.0; n];
                op.row(op.points[i], Some(t), &mut k, &mut g);
                (k, g)
            })
            .collect();
        let mut a = Mat::<f64>::zeros(n, n);
        let mut v = Mat::<f64>::zeros(n, n);
        for (i, (k, g)) in rows.iter().enumerate() {
            for j in 0..n {
                a[(i, j)] = -k[j];
                v[(i, j)] = g[j];
            }
            a[(i, i)] += 0.5;
        }
        let assembly_s = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        op.lu = DenseLu::new(&a)?;
        op.a = a;
        op.v = v;
        op.timings = AxisymmetricTimings {
            assembly_s,
            factor_s: t1.elapsed().as_secs_f64(),
        };
        Ok(op)
    }

    /// The meridian.
    pub fn meridian(&self) -> &Meridian {
        &self.meridian
    }
    /// The mode.
    pub fn mode(&self) -> u32 {
        self.mode
    }
    /// The panels.
    pub fn panels(&self) -> &Panels {
        &self.panels
    }
    /// Set-up times.
    pub fn timings(&self) -> AxisymmetricTimings {
        self.timings
    }
    /// The system matrix `(1/2) I - K_m`.
    pub fn system_matrix(&self) -> &Mat<f64> {
        &self.a
    }
    /// `int f rho s dt` over the meridian for nodal values `f` (the surface integral of
    /// `f(t) cos(m phi)` is this times `2 pi` for `m = 0`, and that of `f cos^2 phi` this times `pi`).
    pub fn integrate(&self, f: &[f64]) -> f64 {
        f.iter()
            .zip(self.panels.weights())
            .zip(&self.jacobian)
            .map(|((f, w), j)| f * w * j)
            .sum()
    }

    /// The row of kernel weights of target `x` (`(rho, z)`): `k[j]`, `g[j]` such that
    /// `sum_j k[j] u_j = int K_m u rho s dt` and the same for `G_m`. `on_surface`: the target's own
    /// parameter when it is a surface point (its panel is split there).
    fn row(&self, x: [f64; 2], on_surface: Option<f64>, k: &mut [f64], g: &mut [f64]) {
        let np = self.panels.order();
        let mut val = vec![0.0; np];
        for (p, &[t0, t1]) in self.panels.bounds().iter().enumerate() {
            let split = on_surface.filter(|&t| t > t0 && t < t1);
            if split.is_none() && self.meridian.piece_is_far(x, t0, t1) {
                for j in p * np..(p + 1) * np {
                    let pair = self.pair(x, on_surface, self.panels.nodes()[j]);
                    if let Some((gv, kv)) = ring_kernels(self.mode, &pair) {
                        let w = self.panels.weights()[j] * self.jacobian[j];
                        k[j] += kv * w;
                        g[j] += gv * w;
                    }
                }
                continue;
            }
            let (kl, gl) = (&mut k[p * np..(p + 1) * np], &mut g[p * np..(p + 1) * np]);
            match split {
                Some(ts) => {
                    self.near(x, on_surface, p, t0, ts, 0, kl, gl, &mut val);
                    self.near(x, on_surface, p, ts, t1, 0, kl, gl, &mut val);
                }
                None => self.near(x, on_surface, p, t0, t1, 0, kl, gl, &mut val),
            }
        }
    }

    /// The kernel pair of target `x` and the ring at `t`: for a surface target (its parameter given) the
    /// differences and the offset from the curve's product formulas, else from coordinates.
    fn pair(&self, x: [f64; 2], on_surface: Option<f64>, t: f64) -> RingPair {
        let y = self.meridian.point(t);
        let normal = self.meridian.normal(t);
        match on_surface {
            Some(tx) => RingPair {
                rho: x[0],
                rho_s: y[0],
                diff: self.meridian.difference(tx, t),
                normal,
                offset: self.meridian.normal_offset(tx, t),
            },
            None => RingPair::new(x, y, normal),
        }
    }

    /// Product integration over the piece `[t0, t1]` of panel `p` (bisection toward the target).
    #[allow(clippy::too_many_arguments)]
    fn near(
        &self,
        x: [f64; 2],
        on_surface: Option<f64>,
        p: usize,
        t0: f64,
        t1: f64,
        depth: u32,
        k: &mut [f64],
        g: &mut [f64],
        val: &mut [f64],
    ) {
        if let Some(tx) = on_surface.filter(|&tx| tx == t0 || tx == t1) {
            let [p0, p1] = self.panels.bounds()[p];
            if self.rule == NearRule::Graded
                && 8.0 * (t1 - t0) <= p1 - p0
                && 2.0 * (t1 - t0) * self.meridian.speed(tx) <= x[0]
            {
                let end = if tx == t0 { t1 } else { t0 };
                self.graded(x, tx, p, end, k, g, val);
                return;
            }
        }
        if depth < MAX_DEPTH && !self.meridian.piece_is_far(x, t0, t1) {
            let tm = 0.5 * (t0 + t1);
            self.near(x, on_surface, p, t0, tm, depth + 1, k, g, val);
            self.near(x, on_surface, p, tm, t1, depth + 1, k, g, val);
            return;
        }
        for &(s, w) in &self.leaf {
            let t = t0 + (t1 - t0) * s;
            let pair = self.pair(x, on_surface, t);
            if pair.diff == [0.0, 0.0] {
                continue;
            }
            let Some((gv, kv)) = ring_kernels(self.mode, &pair) else {
                continue;
            };
            let y = [pair.rho_s, 0.0];
            let jw = w * (t1 - t0) * y[0] * self.meridian.speed(t);
            self.panels.basis_values(p, t, val);
            for (j, l) in val.iter().enumerate() {
                k[j] += kv * jw * l;
                g[j] += gv * jw * l;
            }
        }
    }

    /// The graded rule `t' = tx + (end - tx) u^6` (24-point Gauss) on the piece of panel `p` from the
    /// surface target `tx` to `end` ([`NearRule::Graded`]).
    #[allow(clippy::too_many_arguments)]
    fn graded(
        &self,
        x: [f64; 2],
        tx: f64,
        p: usize,
        end: f64,
        k: &mut [f64],
        g: &mut [f64],
        val: &mut [f64],
    ) {
        let w = end - tx;
        for (u, wu) in gauss_legendre_unit(24) {
            let t = tx + w * u.powi(6);
            let pair = self.pair(x, Some(tx), t);
            if pair.diff == [0.0, 0.0] {
                continue;
            }
            let Some((gv, kv)) = ring_kernels(self.mode, &pair) else {
                continue;
            };
            let jw = wu * (6.0 * w * u.powi(5)).abs() * pair.rho_s * self.meridian.speed(t);
            self.panels.basis_values(p, t, val);
            for (j, l) in val.iter().enumerate() {
                k[j] += kv * jw * l;
                g[j] += gv * jw * l;
            }
        }
    }

    /// Check data: lengths and finiteness.
    fn check(&self, data: &AxisymmetricData) -> Result<(), BemError> {
        if data.nodal.len() != self.panels.len() {
            return Err(BemError::Length {
                what: "axisymmetric Neumann data",
                expected: self.panels.len(),
                actual: data.nodal.len(),
            });
        }
        let rings = data.rings.iter().flat_map(|r| [r.t, r.density]);
        for (index, value) in data.nodal.iter().copied().chain(rings).enumerate() {
            if !value.is_finite() {
                return Err(BemError::NonFinite {
                    what: "axisymmetric Neumann data",
                    index,
                    value,
                });
            }
        }
        for r in &data.rings {
            if !(r.t > 0.0 && r.t < std::f64::consts::PI) {
                return Err(BemError::InvalidOption {
                    name: "ring parameter",
                    value: r.t,
                    reason: "must lie inside (0, pi)",
                });
            }
        }
        Ok(())
    }

    /// `sum_r lambda_r rho_r G_m(x, ring_r)`: the rings' single layer at `x`.
    fn rings_single_layer(&self, x: [f64; 2], rings: &[RingSource]) -> f64 {
        rings
            .iter()
            .map(|r| {
                let y = self.meridian.point(r.t);
                let n = self.meridian.normal(r.t);
                let (gv, _) =
                    ring_kernels(self.mode, &RingPair::new(x, y, n)).unwrap_or((0.0, 0.0));
                r.density * y[0] * gv
            })
            .sum()
    }

    /// Solve for `u` at the nodes.
    pub fn solve(&self, data: &AxisymmetricData) -> Result<AxisymmetricSolution, BemError> {
        self.check(data)?;
        let mut b = matvec(&self.v, &data.nodal);
        for (bi, x) in b.iter_mut().zip(&self.points) {
            *bi = -(*bi + self.rings_single_layer(*x, &data.rings));
        }
        let u = self.lu.solve(&b)?;
        let au = matvec(&self.a, &u);
        let rn: f64 = au.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum();
        let bn: f64 = b.iter().map(|x| x * x).sum();
        let residual = if bn > 0.0 {
            (rn / bn).sqrt()
        } else {
            rn.sqrt()
        };
        Ok(AxisymmetricSolution {
            u,
            data: data.clone(),
            residual,
        })
    }
}

/// A solved mode: `u` at the nodes, with its data for the representation formula (evaluated with the
/// operator that solved it: [`AxisymmetricNeumann::surface`], [`AxisymmetricNeumann::exterior`]).
#[derive(Debug, Clone, PartialEq)]
pub struct AxisymmetricSolution {
    /// `u` at the nodes.
    pub u: Vec<f64>,
    data: AxisymmetricData,
    /// Relative residual of the solve.
    pub residual: f64,
}

impl AxisymmetricSolution {
    /// The data solved for.
    pub fn data(&self) -> &AxisymmetricData {
        &self.data
    }
}

/// The representation formula's weights at one exterior point, shared by every solution of the operator
/// (several data sets evaluated at one point cost one row).
#[derive(Debug, Clone, PartialEq)]
pub struct ExteriorRow {
    x: [f64; 2],
    k: Vec<f64>,
    g: Vec<f64>,
}

impl AxisymmetricNeumann {
    /// `u` and `du/dt` of `sol` at `t` from the panel containing it (at a panel end: the panel on the
    /// side `from_above` picks, `true` for the one at larger `t`).
    pub fn surface(&self, sol: &AxisymmetricSolution, t: f64, from_above: bool) -> (f64, f64) {
        let mut p = self.panels.panel_of(t);
        if from_above && self.panels.bounds()[p][1] == t && p + 1 < self.panels.bounds().len() {
            p += 1;
        }
        self.panels.interpolate(p, &sol.u, t)
    }

    /// `u` of `sol` at the surface point `t` by the integral equation itself (Nystrom interpolation):
    /// `u(t) = 2 [(K u)(t) - (V g)(t) - rings]`, as accurate as the nodal values anywhere on a panel
    /// (the panel interpolant of [`Self::surface`] loses digits inside panels next to a data jump).
    pub fn surface_nystrom(&self, sol: &AxisymmetricSolution, t: f64) -> f64 {
        let t = t.clamp(0.0, std::f64::consts::PI);
        let x = self.meridian.point(t);
        let n = self.panels.len();
        let mut k = vec![0.0; n];
        let mut g = vec![0.0; n];
        self.row(x, Some(t), &mut k, &mut g);
        let ku: f64 = k.iter().zip(&sol.u).map(|(a, b)| a * b).sum();
        let vg: f64 = g.iter().zip(&sol.data.nodal).map(|(a, b)| a * b).sum();
        2.0 * (ku - vg - self.rings_single_layer(x, &sol.data.rings))
    }

    /// The representation formula's weights at the exterior point `x = (rho, z)` (azimuth 0). Points on
    /// or inside the surface are not checked here: the caller knows its geometry (for a spheroid,
    /// `(rho / b)^2 + (z / c)^2 > 1`).
    pub fn exterior_row(&self, x: [f64; 2]) -> ExteriorRow {
        let n = self.panels.len();
        let mut k = vec![0.0; n];
        let mut g = vec![0.0; n];
        self.row(x, None, &mut k, &mut g);
        ExteriorRow { x, k, g }
    }

    /// `u(x) = (K u)(x) - (V g)(x)` of `sol` at the row's point (azimuth 0; times `cos(m phi)`
    /// elsewhere).
    pub fn exterior_from(&self, sol: &AxisymmetricSolution, row: &ExteriorRow) -> f64 {
        let ku: f64 = row.k.iter().zip(&sol.u).map(|(a, b)| a * b).sum();
        let vg: f64 = row.g.iter().zip(&sol.data.nodal).map(|(a, b)| a * b).sum();
        ku - vg - self.rings_single_layer(row.x, &sol.data.rings)
    }

    /// [`Self::exterior_from`] at one point.
    pub fn exterior(&self, sol: &AxisymmetricSolution, x: [f64; 2]) -> f64 {
        self.exterior_from(sol, &self.exterior_row(x))
    }
}
