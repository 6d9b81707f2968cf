//! The exterior Neumann problem of a body of revolution for every azimuthal mode `m = 0..=M` at once,
//! and the impermeable body's response to a point source.
//!
//! Each mode is the boundary integral equation of [`super::neumann`], `(1/2) u_m - K_m u_m = f_m`, on one
//! set of panels; the kernels of every order come from one recurrence per quadrature pair
//! ([`super::ring_modes`]), so the assembly costs one kernel evaluation per pair for all modes, then
//! each mode has its own dense LU (rayon over the modes).
//!
//! Point source: the total field `u = 1/|x - x_s| + u'` with `du/dn = 0` on the surface and `u' -> 0`
//! at infinity satisfies `(1/2) u - K u = 1/|x - x_s|` on the surface (the interior Green identity of
//! the incident field turns `V d(1/|x - x_s|)/dn` into `(1/2 + K) (1/|x - x_s|)`), so no single layer
//! is assembled. With `psi` the azimuth from the source's half-plane, `1/|x - x_s| = sum_m a_m(t)
//! cos(m psi)`, `a_m = 2 eps_m G_m(x; ring of radius rho_s at z_s)` (`eps_0 = 1`, `eps_m = 2`: the
//! cosine coefficients of the ring integral), and `u(t, psi) = sum_m u_m(t) cos(m psi)`.
//!
//! Quadrature: a panel seen from a target farther than its own length is integrated with its Gauss
//! points; nearer ones (the target's own panel split at the target) by bisection toward the target
//! with 16-point Gauss on the pieces and the panel's Lagrange basis (product integration). The piece
//! touching the target ([`NearRule`]): by default bisected only until it is shorter than `rho / (M +
//! 1)` (where every kernel of order up to `M` is smooth apart from its logarithm) and an eighth of the
//! panel (where the Lagrange basis is nearly linear), then integrated by
//! the graded rule `t' = t + w u^6`, 24-point Gauss in `u`, which turns `ln |t - t'|` into the
//! integrable-to-rounding `u^5 ln u`; the reference [`NearRule::Bisection`] bisects down to `2^-44` of
//! the panel as [`super::neumann`] does for modes 0 and 1 (about 5x the kernel evaluations).
//!
//! Cost and size: `(M + 1) n^2` matrix entries (refused above [`MAX_ENTRIES`]), `M + 1` LU
//! factorizations of order `n`; the near field's `~3000 n` kernel evaluations of `O(M)` each dominate
//! the assembly.
//!
//! Tested by: `crates/bem/tests/bem/axisymmetric_modes.rs` (`sphere_harmonics_of_every_order`: data
//! `P_l^m` give `-P_l^m / (l + 1)` for m up to 12; `point_source_matches_the_neumann_image_off_the_axis`:
//! against the closed form of `janus_exact::point_source`; `graded_rule_matches_the_bisection_reference`);
//! the exterior double layer ([`AllModesNeumann::exterior`]) by `crates/particle/tests/all_modes/mod.rs`
//! (`exterior_concentration_matches_the_series`).

use super::meridian::Meridian;
use super::panels::Panels;
use super::ring::RingPair;
use super::ring_modes::{ring_kernels_all, ring_kernels_all_in, RingScratch, MAX_ORDER};
use crate::error::BemError;
use crate::quadrature::gauss_legendre_unit;
use crate::solver::DenseLu;
use faer::Mat;
use rayon::prelude::*;
use std::time::Instant;

/// Largest `(M + 1) n^2` (matrix entries over all modes) accepted: `2^28` (2 GiB of `f64`).
pub const MAX_ENTRIES: usize = 1 << 28;

/// Bisection depth limit of the near-field integration (pieces of `2^-44` of a panel).
const MAX_DEPTH: u32 = 44;

/// Exponent `p` of the graded rule `t' = t + w u^p` at the target.
const GRADING_POWER: i32 = 6;

/// Gauss points of the graded rule.
const GRADED_POINTS: usize = 24;

/// How the piece of a panel next to its own target is integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NearRule {
    /// Bisection toward the target down to `2^-44` of the panel (16-point Gauss on every piece): the
    /// slow reference.
    Bisection,
    /// Bisection only until the piece touching the target is short against the highest mode's
    /// length scale (`w (M + 1) <= rho`) and an eighth of its panel, then the graded rule `t' = t + w u^6` with 24-point Gauss in
    /// `u` (the kernels' `ln |t - t'|` becomes `u^5 ln u` times a smooth function).
    #[default]
    Graded,
}

/// Set-up times of [`AllModesNeumann`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModesTimings {
    /// Assembly of every mode's operator (seconds).
    pub assembly_s: f64,
    /// The LU factorizations (seconds).
    pub factor_s: f64,
}

/// The factored operators `(1/2) I - K_m`, `m = 0..=M`, on one set of panels (module doc).
#[derive(Debug)]
pub struct AllModesNeumann {
    meridian: Meridian,
    panels: Panels,
    max_mode: usize,
    points: Vec<[f64; 2]>,
    lu: Vec<DenseLu>,
    timings: ModesTimings,
    rule: NearRule,
}

/// Solutions of every mode: `u_m` at the nodes of the panels.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSolutions {
    /// `u_m` at the nodes, `m = 0..=M`.
    pub u: Vec<Vec<f64>>,
}

/// A field `sum_m u_m(t) cos(m psi)` and its derivatives at one surface point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeSum {
    /// The value.
    pub value: f64,
    /// `d/dt`.
    pub d_t: f64,
    /// `d/dpsi`.
    pub d_psi: f64,
    /// `|u_M(t)| + |u_(M-1)(t)|`: the amplitudes of the last two modes at `t`.
    pub last_terms: f64,
}

/// Scratch of one target row.
struct Row {
    /// `k[m n + j]`.
    k: Vec<f64>,
    g: Vec<f64>,
    gk: Vec<f64>,
    val: Vec<f64>,
    scratch: RingScratch,
}

impl AllModesNeumann {
    /// Assemble and factor modes `0..=max_mode` on `panels` of `meridian`.
    pub fn new(meridian: Meridian, panels: Panels, max_mode: usize) -> Result<Self, BemError> {
        Self::with_rule(meridian, panels, max_mode, NearRule::default())
    }

    /// [`Self::new`] with a chosen near-field rule.
    pub fn with_rule(
        meridian: Meridian,
        panels: Panels,
        max_mode: usize,
        rule: NearRule,
    ) -> Result<Self, BemError> {
        let n = panels.len();
        let entries = (max_mode + 1).saturating_mul(n).saturating_mul(n);
        if max_mode > MAX_ORDER || entries > MAX_ENTRIES {
            return Err(BemError::InvalidOption {
                name: "max_mode",
                value: max_mode as f64,
                reason:
                    "the operators of every mode exceed 2^28 matrix entries (or the order 20000)",
            });
        }
        let t0 = Instant::now();
        let points: Vec<[f64; 2]> = panels.nodes().iter().map(|&t| meridian.point(t)).collect();
        let mut op = Self {
            meridian,
            panels,
            max_mode,
            points,
            lu: Vec::new(),
            timings: ModesTimings::default(),
            rule,
        };
        let leaf = gauss_legendre_unit(16);
        let modes = max_mode + 1;
        let mut mats: Vec<Mat<f64>> = (0..modes).map(|_| Mat::zeros(n, n)).collect();
        let chunk = 64;
        for start in (0..n).step_by(chunk) {
            let end = (start + chunk).min(n);
            let rows: Vec<Vec<f64>> = (start..end)
                .into_par_iter()
                .map(|i| op.row(i, &leaf))
                .collect();
            mats.par_iter_mut().enumerate().for_each(|(m, a)| {
                for (r, row) in rows.iter().enumerate() {
                    let i = start + r;
                    for j in 0..n {
                        a[(i, j)] = -row[m * n + j];
                    }
                    a[(i, i)] += 0.5;
                }
            });
        }
        let assembly_s = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        op.lu = mats
            .into_par_iter()
            .map(|a| DenseLu::new(&a))
            .collect::<Result<_, _>>()?;
        op.timings = ModesTimings {
            assembly_s,
            factor_s: t1.elapsed().as_secs_f64(),
        };
        Ok(op)
    }

    /// The meridian.
    pub fn meridian(&self) -> &Meridian {
        &self.meridian
    }
    /// The panels.
    pub fn panels(&self) -> &Panels {
        &self.panels
    }
    /// The highest mode.
    pub fn max_mode(&self) -> usize {
        self.max_mode
    }
    /// Set-up times.
    pub fn timings(&self) -> ModesTimings {
        self.timings
    }

    /// The row of target node `i`: `k[m n + j]` with `sum_j k[m n + j] u_j = int K_m u rho s dt`.
    fn row(&self, i: usize, leaf: &[(f64, f64)]) -> Vec<f64> {
        let n = self.panels.len();
        let modes = self.max_mode + 1;
        let np = self.panels.order();
        let mut row = Row {
            k: vec![0.0; modes * n],
            g: vec![0.0; modes],
            gk: vec![0.0; modes],
            val: vec![0.0; np],
            scratch: RingScratch::default(),
        };
        let t = self.panels.nodes()[i];
        let x = self.points[i];
        for (p, &[t0, t1]) in self.panels.bounds().iter().enumerate() {
            let split = (t > t0 && t < t1).then_some(t);
            if split.is_none() && self.meridian.piece_is_far(x, t0, t1) {
                for j in p * np..(p + 1) * np {
                    let tj = self.panels.nodes()[j];
                    ring_kernels_all_in(
                        self.max_mode,
                        &self.pair(t, tj),
                        &mut row.g,
                        &mut row.gk,
                        &mut row.scratch,
                    );
                    let y = self.points[j];
                    let w = self.panels.weights()[j] * y[0] * self.meridian.speed(tj);
                    for m in 0..modes {
                        row.k[m * n + j] += row.gk[m] * w;
                    }
                }
                continue;
            }
            match split {
                Some(ts) => {
                    self.near(t, p, t0, ts, 0, leaf, &mut row);
                    self.near(t, p, ts, t1, 0, leaf, &mut row);
                }
                None => self.near(t, p, t0, t1, 0, leaf, &mut row),
            }
        }
        row.k
    }

    /// The kernel pair of the surface target at `tx` and the ring at `t` (curve product formulas).
    fn pair(&self, tx: f64, t: f64) -> RingPair {
        RingPair {
            rho: self.meridian.point(tx)[0],
            rho_s: self.meridian.point(t)[0],
            diff: self.meridian.difference(tx, t),
            normal: self.meridian.normal(t),
            offset: self.meridian.normal_offset(tx, t),
        }
    }

    /// Product integration over the piece `[t0, t1]` of panel `p` (bisection toward the target).
    #[allow(clippy::too_many_arguments)]
    fn near(
        &self,
        tx: f64,
        p: usize,
        t0: f64,
        t1: f64,
        depth: u32,
        leaf: &[(f64, f64)],
        row: &mut Row,
    ) {
        let x = self.meridian.point(tx);
        let touching = t0 == tx || t1 == tx;
        let [p0, p1] = self.panels.bounds()[p];
        if touching
            && self.rule == NearRule::Graded
            && 8.0 * (t1 - t0) <= p1 - p0
            && (t1 - t0) * self.meridian.speed(tx) * (self.max_mode + 1) as f64 <= x[0]
        {
            self.graded(tx, p, if t0 == tx { t1 } else { t0 }, row);
            return;
        }
        if depth < MAX_DEPTH && !self.meridian.piece_is_far(x, t0, t1) {
            let tm = 0.5 * (t0 + t1);
            self.near(tx, p, t0, tm, depth + 1, leaf, row);
            self.near(tx, p, tm, t1, depth + 1, leaf, row);
            return;
        }
        for &(s, w) in leaf {
            self.add_point(tx, p, t0 + (t1 - t0) * s, w * (t1 - t0), row);
        }
    }

    /// One quadrature point `t` of panel `p` with weight `weight` (in `t`) added to the row of the
    /// target `tx`: `K_m(x; y(t)) rho ds/dt` times each basis function, every mode.
    fn add_point(&self, tx: f64, p: usize, t: f64, weight: f64, row: &mut Row) {
        let pair = self.pair(tx, t);
        if pair.diff == [0.0, 0.0] {
            return;
        }
        ring_kernels_all_in(
            self.max_mode,
            &pair,
            &mut row.g,
            &mut row.gk,
            &mut row.scratch,
        );
        let (n, np) = (self.panels.len(), self.panels.order());
        let jw = weight * pair.rho_s * self.meridian.speed(t);
        self.panels.basis_values(p, t, &mut row.val);
        for (jl, l) in row.val.iter().enumerate() {
            let j = p * np + jl;
            let f = jw * l;
            for m in 0..=self.max_mode {
                row.k[m * n + j] += row.gk[m] * f;
            }
        }
    }

    /// The graded rule on the piece from the target `tx` to `end` of panel `p` (`t' = tx + (end - tx)
    /// u^6`, [`NearRule::Graded`]).
    fn graded(&self, tx: f64, p: usize, end: f64, row: &mut Row) {
        let w = end - tx;
        let pw = GRADING_POWER;
        for (u, wu) in gauss_legendre_unit(GRADED_POINTS) {
            let dt = (w * f64::from(pw) * u.powi(pw - 1)).abs();
            self.add_point(tx, p, tx + w * u.powi(pw), wu * dt, row);
        }
    }

    /// Solve every mode for the right-hand sides `rhs[m]` (nodal values, `m = 0..=M`).
    pub fn solve(&self, rhs: &[Vec<f64>]) -> Result<ModeSolutions, BemError> {
        if rhs.len() != self.max_mode + 1 {
            return Err(BemError::Length {
                what: "right-hand sides (one per mode)",
                expected: self.max_mode + 1,
                actual: rhs.len(),
            });
        }
        let u = self
            .lu
            .par_iter()
            .zip(rhs)
            .map(|(lu, b)| lu.solve(b))
            .collect::<Result<_, _>>()?;
        Ok(ModeSolutions { u })
    }

    /// The cosine coefficients `a_m(t_i)` of the unit point source `1/|x - x_s|` at the nodes, about
    /// the source's half-plane (module doc); `source = (rho_s, z_s)`.
    pub fn point_source_data(&self, source: [f64; 2]) -> Result<Vec<Vec<f64>>, BemError> {
        for (index, value) in source.into_iter().enumerate() {
            if !value.is_finite() {
                return Err(BemError::NonFinite {
                    what: "point source position",
                    index,
                    value,
                });
            }
        }
        let modes = self.max_mode + 1;
        let mut data = vec![vec![0.0; self.panels.len()]; modes];
        let columns: Vec<Vec<f64>> = self
            .points
            .par_iter()
            .map(|x| {
                let mut g = vec![0.0; modes];
                let mut k = vec![0.0; modes];
                ring_kernels_all(
                    self.max_mode,
                    &RingPair::new(*x, [source[0].abs(), source[1]], [1.0, 0.0]),
                    &mut g,
                    &mut k,
                );
                g
            })
            .collect();
        for (i, g) in columns.iter().enumerate() {
            for m in 0..modes {
                data[m][i] = if m == 0 { 2.0 } else { 4.0 } * g[m];
            }
        }
        Ok(data)
    }

    /// The total field of the unit point source at `source = (rho_s, z_s)` outside the impermeable
    /// body, every mode (module doc).
    pub fn point_source(&self, source: [f64; 2]) -> Result<ModeSolutions, BemError> {
        self.solve(&self.point_source_data(source)?)
    }

    /// The double layer of every mode of `sol` at the exterior point `x = (rho, z)`:
    /// `D_m = int K_m(x; y) u_m(y) rho_y ds_y`, the kernel of the integral equation (module doc) at a
    /// target off the surface, so that the total field of [`Self::point_source`] there is
    /// `1/|x - x_s| + sum_m D_m cos(m psi)`. Each panel is bisected toward `x` until every piece is
    /// at least its chord-length from it (at most `2^-40` of the panel), then 16-point Gauss on the
    /// pieces with the panel's Lagrange interpolant of `u_m`. The caller checks that `x` is outside.
    pub fn exterior(&self, sol: &ModeSolutions, x: [f64; 2]) -> Vec<f64> {
        let modes = sol.u.len().min(self.max_mode + 1);
        let mut out = vec![0.0; modes];
        let np = self.panels.order();
        let leaf = gauss_legendre_unit(16);
        let mut g = vec![0.0; self.max_mode + 1];
        let mut k = vec![0.0; self.max_mode + 1];
        let mut val = vec![0.0; np];
        let mut scratch = RingScratch::default();
        let mut stack = Vec::new();
        for (p, &[t0, t1]) in self.panels.bounds().iter().enumerate() {
            stack.push((t0, t1, 0u32));
            while let Some((a, b, depth)) = stack.pop() {
                if depth < 40 && !self.meridian.piece_is_far(x, a, b) {
                    let m = 0.5 * (a + b);
                    stack.push((a, m, depth + 1));
                    stack.push((m, b, depth + 1));
                    continue;
                }
                for &(s, w) in &leaf {
                    let t = a + (b - a) * s;
                    let y = self.meridian.point(t);
                    let pair = RingPair::new(x, y, self.meridian.normal(t));
                    ring_kernels_all_in(self.max_mode, &pair, &mut g, &mut k, &mut scratch);
                    let jw = w * (b - a) * y[0] * self.meridian.speed(t);
                    self.panels.basis_values(p, t, &mut val);
                    for (m, o) in out.iter_mut().enumerate() {
                        let local = &sol.u[m][p * np..(p + 1) * np];
                        let um: f64 = local.iter().zip(&val).map(|(a, b)| a * b).sum();
                        *o += k[m] * jw * um;
                    }
                }
            }
        }
        out
    }

    /// `sum_m u_m(t) cos(m psi)` with its `t` and `psi` derivatives, from the panel containing `t`
    /// (modes above `max_mode` of the solution dropped).
    pub fn sum(&self, sol: &ModeSolutions, t: f64, psi: f64) -> ModeSum {
        let t = t.clamp(0.0, std::f64::consts::PI);
        let p = self.panels.panel_of(t);
        let np = self.panels.order();
        let mut val = vec![0.0; np];
        let mut der = vec![0.0; np];
        self.panels.basis(p, t, &mut val, &mut der);
        let mut out = ModeSum {
            value: 0.0,
            d_t: 0.0,
            d_psi: 0.0,
            last_terms: 0.0,
        };
        let last = sol.u.len().saturating_sub(2);
        for (m, u) in sol.u.iter().enumerate() {
            let local = &u[p * np..(p + 1) * np];
            let v: f64 = local.iter().zip(&val).map(|(a, b)| a * b).sum();
            let d: f64 = local.iter().zip(&der).map(|(a, b)| a * b).sum();
            let (s, c) = (m as f64 * psi).sin_cos();
            out.value += v * c;
            out.d_t += d * c;
            out.d_psi -= m as f64 * v * s;
            if m >= last && m > 0 {
                out.last_terms += v.abs();
            }
        }
        out
    }
}
