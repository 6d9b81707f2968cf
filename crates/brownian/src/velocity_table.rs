//! A certified interpolation table of the velocities `(U_R, U_phi, Omega_z)(R, Theta)` of one
//! particle `(chi, beta, alpha, u0)`, for `R >= r_min` (`r_min > 1`, default 1.01) and every Theta.
//!
//! # Structure of the velocities
//! By Eq. 7, `U_R` is an even and `U_phi`, `Omega_z` are odd functions of Theta (period 2 pi), each a
//! power series in `rho = 1/R` whose coefficients are polynomials in `cos Theta` (times `sin Theta`
//! for the odd ones): the table covers `Theta in [0, pi]` and extends by parity. The series' terms
//! behave like `rho^n cos(n (Theta -+ theta_c))` with `theta_c = arccos(chi)`, the orientation that
//! puts the rim nearest the source, so at fixed rho the velocities are analytic in Theta except at
//! `theta_c +- i ln(1/rho)` (distance about `s = 1 - rho` from the real axis), and in rho except at
//! `rho = 1` (contact).
//!
//! # The table
//! Variables `s = 1 - rho` in `(0, 1]` (all of `R in [r_min, infinity)`, no far-field cut) and Theta.
//! Radial panels are geometric toward contact: `s in [3/4, 1]`, `[1/2, 3/4]`, then `[2^-(k+1), 2^-k]`,
//! `k = 1, 2, ...`, the last one ending at `s_min = 1 - 1/r_min`. In the radial panel with smallest `s = s_lo`, Theta panels are
//! geometric on each side of `theta_c`: widths `w0, 2 w0, 4 w0, ...` with `w0 = s_lo`, the last one
//! on each side ending at 0 or pi. On every panel each component is a tensor Chebyshev series of
//! degree `degree - 1` (default 24 points) in both local variables, its coefficients from the values at the
//! `degree x degree` Chebyshev points of the first kind (the series summed to its rounding floor, `janus_series`).
//! Trailing rows and columns whose coefficients sum (in magnitude) below `2e-11` of the panel's
//! smallest row scale are dropped and their sum added to the bound (134 of the 576 coefficients of a
//! panel kept on average for the Fig. 7a particle). Evaluation: a panel look-up by `log2` in each
//! direction, the Chebyshev polynomials, and three `kept_s x kept_theta` contractions.
//!
//! # Error bound
//! Per panel and component: `2 x` the sum of the magnitudes of the coefficients in the last two rows
//! and columns (the truncation tail of a geometrically converging series, bounded by its last terms),
//! plus `Lambda^2 max |node error|` (the series' bounds at the nodes amplified by the 1D Lebesgue
//! constant `Lambda = 1 + (2/pi) ln(degree)`; the share `|1 - beta| |U0| err(B)` of B(chi)'s bound is
//! one smooth offset over the table, reproduced by the interpolant and counted once), plus rounding
//! `64 eps sum |c_ij|`. The table's accuracy
//! is reported relative to the row scale `max(|U_R|, |U_phi|, |Omega_z|, 0.01 |U0|)` (its smallest
//! value over the panel's nodes): [`VelocityTable::relative_bound`].
//!
//! Speed and size (rerun: `cargo run --release -p janus-brownian --example velocity_table_speed
//! [chi beta alpha]`): for the Fig. 7a particle, 80 panels of degree 24, 46 080 series calls, build
//! 11 s on 2 busy cores, 1.1 MB; an evaluation 0.8-1.1 us on a machine loaded 7x (load 14 on 2 cores,
//! where the series takes 185 us at R 1.01-1.1), against the series' 185 us near contact and 0.5 us
//! at R > 10; `docs/brownian.md`, "Fokker-Planck".
//!
//! Tested by: `crates/brownian/tests/fokker_planck/velocity_table.rs` (`table_agrees_with_the_series_over_the_box`:
//! the certified bound holds at every random sample, the error is below 1e-10 of the row scale;
//! `parity_extends_the_table`, `bad_input_is_refused`).

use crate::kolmogorov::{DriftFailure, PlanarDrift};
use janus_series::{JanusParticle, SeriesError, SeriesOptions, Truncation};
use rayon::prelude::*;
use std::f64::consts::PI;
use thiserror::Error;

/// Why a table could not be built or evaluated.
#[derive(Debug, Error)]
pub enum VelocityTableError {
    /// The series refused the particle or failed at a node.
    #[error("the series failed: {0}")]
    Series(#[from] SeriesError),
    /// `r_min` must be finite and above contact.
    #[error("r_min = {value} must be finite and in (1, 100]")]
    BadInnerRadius {
        /// The value given.
        value: f64,
    },
    /// The panel degree outside its range.
    #[error("degree = {value} must lie in [4, 40]")]
    BadDegree {
        /// The value given.
        value: usize,
    },
    /// An evaluation point outside the table.
    #[error("R = {r}, Theta = {theta}: R must be finite and >= r_min = {r_min}, Theta finite")]
    Outside {
        /// R asked.
        r: f64,
        /// Theta asked.
        theta: f64,
        /// The table's smallest R.
        r_min: f64,
    },
}

/// How to build a table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableOptions {
    /// Smallest R covered (> 1).
    pub r_min: f64,
    /// Chebyshev points per direction on every panel.
    pub degree: usize,
}

impl Default for TableOptions {
    fn default() -> Self {
        Self {
            r_min: 1.01,
            degree: 24,
        }
    }
}

/// One tensor Chebyshev panel.
#[derive(Debug, Clone)]
struct Panel {
    /// Theta range.
    t_lo: f64,
    t_hi: f64,
    /// `coef[comp][i * degree + j]`: i the s-degree, j the Theta-degree.
    coef: [Vec<f64>; 3],
    /// Certified absolute bound per component.
    bound: [f64; 3],
    /// Smallest row scale at the nodes.
    scale_min: f64,
    /// The largest series bound at the nodes.
    node_err: f64,
    /// Degrees kept in s and in Theta (the rest dropped, their magnitudes added to `bound`).
    keep: (usize, usize),
}

/// The Theta panels of one radial panel.
#[derive(Debug, Clone)]
struct RadialPanel {
    s_lo: f64,
    s_hi: f64,
    /// Smallest Theta width (`w0`).
    w0: f64,
    /// Panels of geometric width `w0 2^k` on each side before the cap.
    n_geometric: usize,
    /// Distance from theta_c where the uniform (capped) panels start.
    d_uniform: f64,
    /// Panels below theta_c (nearest first), then above.
    below: Vec<Panel>,
    above: Vec<Panel>,
}

impl RadialPanel {
    /// Index of the Theta panel at distance `d` from theta_c: geometric (`0, w0, 3 w0, ...`) up to
    /// the width cap, uniform beyond.
    #[inline]
    fn theta_panel(&self, d: f64) -> usize {
        let geometric = ((d / self.w0 + 1.0).log2().floor().max(0.0)) as usize;
        if geometric < self.n_geometric {
            geometric
        } else {
            self.n_geometric + ((d - self.d_uniform) / MAX_THETA_WIDTH).floor().max(0.0) as usize
        }
    }
}

/// A velocity with its certified absolute error bound (per component).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TabulatedVelocity {
    /// `(U_R, U_phi, Omega_z)`.
    pub velocity: [f64; 3],
    /// Bound on the absolute error of each component.
    pub err_bound: [f64; 3],
}

/// The certified table of one particle.
#[derive(Debug, Clone)]
pub struct VelocityTable {
    options: TableOptions,
    theta_c: f64,
    s_min: f64,
    radial: Vec<RadialPanel>,
    u0: f64,
}

/// Chebyshev points of the first kind on `[-1, 1]`, `cos(pi (i + 1/2) / n)`.
fn cheb_points(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (PI * (i as f64 + 0.5) / n as f64).cos())
        .collect()
}

/// Chebyshev coefficients of the values at [`cheb_points`] (one direction, `stride` apart).
fn dct(values: &[f64], n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| {
            let s: f64 = (0..n)
                .map(|i| values[i] * (PI * k as f64 * (i as f64 + 0.5) / n as f64).cos())
                .sum();
            if k == 0 {
                s / n as f64
            } else {
                2.0 * s / n as f64
            }
        })
        .collect()
}

/// `T_0(t), ..., T_{n-1}(t)` into `out`.
#[inline]
fn cheb_basis(t: f64, out: &mut [f64]) {
    out[0] = 1.0;
    if out.len() > 1 {
        out[1] = t;
    }
    let t2 = 2.0 * t;
    for k in 2..out.len() {
        out[k] = t2 * out[k - 1] - out[k - 2];
    }
}

/// Map `x` in `[lo, hi]` to `[-1, 1]`.
#[inline]
fn local(x: f64, lo: f64, hi: f64) -> f64 {
    ((2.0 * x - lo - hi) / (hi - lo)).clamp(-1.0, 1.0)
}

/// The widest Theta panel (radians).
const MAX_THETA_WIDTH: f64 = 0.5;

/// Theta panel edges on one side of theta_c, as distances from it: `0, w0, 3 w0, 7 w0, ...` up to
/// `length`, no panel wider than [`MAX_THETA_WIDTH`] (the last panel at least half as wide as its
/// neighbour).
fn side_edges(w0: f64, length: f64) -> Vec<f64> {
    let mut edges = vec![0.0];
    let mut w = w0.min(MAX_THETA_WIDTH);
    while edges[edges.len() - 1] + w < length {
        edges.push(edges[edges.len() - 1] + w);
        w = (2.0 * w).min(MAX_THETA_WIDTH);
    }
    let last = edges.len() - 1;
    if last >= 1 && length - edges[last] < 0.5 * (edges[last] - edges[last - 1]) {
        edges[last] = length;
    } else {
        edges.push(length);
    }
    edges
}

/// The number of geometric panels (those with `w0 2^k < MAX_THETA_WIDTH`) and the distance from
/// theta_c where the capped ones start, as [`side_edges`] lays them out.
fn geometric_part(w0: f64) -> (usize, f64) {
    let (mut k, mut d, mut w) = (0, 0.0, w0);
    while w < MAX_THETA_WIDTH {
        d += w;
        w *= 2.0;
        k += 1;
    }
    (k, d)
}

impl VelocityTable {
    /// Build the table of the particle `(chi, beta, u0)` next to a source of strength `alpha`.
    pub fn build(
        chi: f64,
        beta: f64,
        alpha: f64,
        u0: f64,
        options: TableOptions,
    ) -> Result<Self, VelocityTableError> {
        let particle = JanusParticle::new(chi, beta, u0)?;
        if !(options.r_min.is_finite() && options.r_min > 1.0 && options.r_min <= 100.0) {
            return Err(VelocityTableError::BadInnerRadius {
                value: options.r_min,
            });
        }
        if !(4..=40).contains(&options.degree) {
            return Err(VelocityTableError::BadDegree {
                value: options.degree,
            });
        }
        // Check alpha once (the series refuses a non-finite one).
        particle.velocity(alpha, 2.0, 0.5, &SeriesOptions::default())?;
        let theta_c = chi.acos();
        let s_min = 1.0 - 1.0 / options.r_min;
        // The far band [1/2, 1] is split at 3/4: the series' rounding floor (relative to its own
        // scale, which grows like alpha rho^2) stays below the row scale's 1e-10 there.
        let mut bands = vec![(0.75, 1.0)];
        let mut s_hi: f64 = 0.75;
        while s_hi > s_min * (1.0 + 1e-12) {
            let mut s_lo = if s_hi == 0.75 { 0.5 } else { 0.5 * s_hi };
            if s_lo < 1.5 * s_min {
                s_lo = s_min;
            }
            bands.push((s_lo, s_hi));
            s_hi = s_lo;
        }
        // Summed to the rounding floor (the tolerance cannot be met, the sum stops where the tail
        // falls below the rounding already committed): the truncation error is then below rounding at
        // every node instead of varying from node to node at the tolerance, which the Chebyshev
        // coefficients would see as noise.
        let series = SeriesOptions {
            truncation: Truncation::Tolerance(1e-16),
            ..SeriesOptions::default()
        };
        let n = options.degree;
        let lebesgue = 1.0 + 2.0 / PI * (n as f64).ln();
        // Every (band, side, panel) is independent: build them in parallel.
        let mut jobs = Vec::new();
        for (b, &(s_lo, _)) in bands.iter().enumerate() {
            let w0 = s_lo;
            for (side, length) in [(0usize, theta_c), (1, PI - theta_c)] {
                let edges = side_edges(w0, length);
                for k in 0..edges.len() - 1 {
                    let (t_lo, t_hi) = if side == 0 {
                        (theta_c - edges[k + 1], theta_c - edges[k])
                    } else {
                        (theta_c + edges[k], theta_c + edges[k + 1])
                    };
                    jobs.push((b, side, k, t_lo.max(0.0), t_hi.min(PI)));
                }
            }
        }
        let nodes = cheb_points(n);
        // B(chi)'s share of every node's bound: |1 - beta| |U0| err(B).
        let err_b = (1.0 - beta).abs() * u0.abs() * particle.b().err_bound;
        let u0_abs = u0.abs();
        let panels: Vec<Result<(usize, usize, usize, Panel), VelocityTableError>> = jobs
            .par_iter()
            .map(|&(b, side, k, t_lo, t_hi)| {
                let (s_lo, s_hi) = bands[b];
                let mut values = [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]];
                let mut node_err: f64 = 0.0;
                let mut scale_min = f64::INFINITY;
                for (i, &xs) in nodes.iter().enumerate() {
                    let s = s_lo + 0.5 * (s_hi - s_lo) * (1.0 + xs);
                    let r = 1.0 / (1.0 - s);
                    for (j, &xt) in nodes.iter().enumerate() {
                        let theta = t_lo + 0.5 * (t_hi - t_lo) * (1.0 + xt);
                        let v = particle.velocity(alpha, r, theta, &series)?;
                        let c = v.velocity.components();
                        for comp in 0..3 {
                            values[comp][i * n + j] = c[comp];
                        }
                        node_err = node_err.max(v.err_bound);
                        let row = c
                            .iter()
                            .fold(0.01 * u0_abs, |m: f64, x: &f64| m.max(x.abs()));
                        scale_min = scale_min.min(row);
                    }
                }
                let mut coef = [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]];
                let mut bound = [0.0; 3];
                for comp in 0..3 {
                    // Transform along Theta (rows), then along s (columns).
                    let mut tmp = vec![0.0; n * n];
                    for i in 0..n {
                        let row = dct(&values[comp][i * n..(i + 1) * n], n);
                        tmp[i * n..(i + 1) * n].copy_from_slice(&row);
                    }
                    for j in 0..n {
                        let col: Vec<f64> = (0..n).map(|i| tmp[i * n + j]).collect();
                        let c = dct(&col, n);
                        for i in 0..n {
                            coef[comp][i * n + j] = c[i];
                        }
                    }
                    let mut tail = 0.0;
                    let mut total = 0.0;
                    for i in 0..n {
                        for j in 0..n {
                            let a = coef[comp][i * n + j].abs();
                            total += a;
                            if i + 2 >= n || j + 2 >= n {
                                tail += a;
                            }
                        }
                    }
                    // B's bound is the same offset at every node (a smooth function the
                    // interpolant reproduces), the rest of the series' bound is amplified by the
                    // Lebesgue constant.
                    bound[comp] = 2.0 * tail
                        + err_b
                        + lebesgue * lebesgue * (node_err - err_b).max(0.0)
                        + 64.0 * f64::EPSILON * total;
                }
                // Drop the trailing rows and columns whose coefficients (all components) sum to
                // at most 2e-11 of the smallest row scale, and add what is dropped to the bound.
                let budget = 2e-11 * scale_min;
                let dropped = |ms: usize, mt: usize| -> [f64; 3] {
                    let mut d = [0.0; 3];
                    for (comp, dc) in d.iter_mut().enumerate() {
                        for i in 0..n {
                            for j in 0..n {
                                if i >= ms || j >= mt {
                                    *dc += coef[comp][i * n + j].abs();
                                }
                            }
                        }
                    }
                    d
                };
                let worst = |d: [f64; 3]| d.iter().fold(0.0_f64, |m, x| m.max(*x));
                let (mut ms, mut mt) = (n, n);
                loop {
                    let shrink_s = (ms > 2).then(|| worst(dropped(ms - 1, mt)));
                    let shrink_t = (mt > 2).then(|| worst(dropped(ms, mt - 1)));
                    match (shrink_s, shrink_t) {
                        (Some(a), Some(b)) if a <= b && a <= budget => ms -= 1,
                        (_, Some(b)) if b <= budget => mt -= 1,
                        (Some(a), _) if a <= budget => ms -= 1,
                        _ => break,
                    }
                }
                let d = dropped(ms, mt);
                for comp in 0..3 {
                    bound[comp] += d[comp];
                }
                Ok((
                    b,
                    side,
                    k,
                    Panel {
                        keep: (ms, mt),
                        t_lo,
                        t_hi,
                        coef,
                        bound,
                        scale_min,
                        node_err,
                    },
                ))
            })
            .collect();
        let mut radial: Vec<RadialPanel> = bands
            .iter()
            .map(|&(s_lo, s_hi)| {
                let (n_geometric, d_uniform) = geometric_part(s_lo);
                RadialPanel {
                    s_lo,
                    s_hi,
                    w0: s_lo,
                    n_geometric,
                    d_uniform,
                    below: Vec::new(),
                    above: Vec::new(),
                }
            })
            .collect();
        for p in panels {
            let (b, side, _, panel) = p?;
            if side == 0 {
                radial[b].below.push(panel);
            } else {
                radial[b].above.push(panel);
            }
        }
        Ok(Self {
            options,
            theta_c,
            s_min,
            radial,
            u0,
        })
    }

    /// The velocities at `(r, theta)` (any finite theta: parity and period extend `[0, pi]`) with
    /// their certified bounds.
    pub fn velocity(&self, r: f64, theta: f64) -> Result<TabulatedVelocity, VelocityTableError> {
        if !(r.is_finite() && theta.is_finite() && r >= self.options.r_min) {
            return Err(VelocityTableError::Outside {
                r,
                theta,
                r_min: self.options.r_min,
            });
        }
        // Reduce theta to [0, pi]; the odd components change sign on the mirrored half.
        let wrapped = if theta.abs() <= PI {
            theta
        } else {
            (theta + PI).rem_euclid(2.0 * PI) - PI
        };
        let (t, sign) = (wrapped.abs(), if wrapped < 0.0 { -1.0 } else { 1.0 });
        let s = (1.0 - 1.0 / r).max(self.s_min);
        // Band 0 is [3/4, 1], band k >= 1 is [2^-k, 2^-(k-1)] (the last one ends at s_min).
        let band = if s >= 0.75 {
            0
        } else {
            (((-s.log2()).floor() as usize) + 1).min(self.radial.len() - 1)
        };
        let rp = &self.radial[band];
        let d = t - self.theta_c;
        let side = if d < 0.0 { &rp.below } else { &rp.above };
        let k = rp.theta_panel(d.abs()).min(side.len() - 1);
        let panel = &side[k];
        let n = self.options.degree;
        let mut ts = [0.0; 40];
        let mut tt = [0.0; 40];
        cheb_basis(local(s, rp.s_lo, rp.s_hi), &mut ts[..panel.keep.0]);
        cheb_basis(local(t, panel.t_lo, panel.t_hi), &mut tt[..panel.keep.1]);
        // v_j = sum_i T_i(s) c_ij for every j at once (independent lanes, vectorized), then one
        // short dot product with T_j(Theta) in four partial sums.
        let (ms, mt) = panel.keep;
        let mut v = [[0.0_f64; 40]; 3];
        for (i, &a) in ts[..ms].iter().enumerate() {
            for (vc, c) in v.iter_mut().zip(&panel.coef) {
                let row = &c[i * n..i * n + mt];
                for (x, y) in vc[..mt].iter_mut().zip(row) {
                    *x += a * y;
                }
            }
        }
        let mut out = [0.0; 3];
        for (o, vc) in out.iter_mut().zip(&v) {
            let mut part = [0.0_f64; 4];
            for (k, (x, y)) in vc[..mt].iter().zip(&tt[..mt]).enumerate() {
                part[k % 4] += x * y;
            }
            *o = (part[0] + part[1]) + (part[2] + part[3]);
        }
        Ok(TabulatedVelocity {
            velocity: [out[0], sign * out[1], sign * out[2]],
            err_bound: panel.bound,
        })
    }

    /// The largest certified bound relative to the row scale `max(|U|, 0.01 |U0|)` over all panels.
    pub fn relative_bound(&self) -> f64 {
        self.panels()
            .map(|p| p.bound.iter().fold(0.0_f64, |m, b| m.max(*b)) / p.scale_min)
            .fold(0.0, f64::max)
    }

    fn panels(&self) -> impl Iterator<Item = &Panel> {
        self.radial
            .iter()
            .flat_map(|r| r.below.iter().chain(r.above.iter()))
    }

    /// Per panel: `(s_lo, s_hi, theta_lo, theta_hi, largest bound / smallest row scale, smallest
    /// row scale, largest series bound at the nodes)`.
    pub fn panel_report(&self) -> Vec<[f64; 7]> {
        self.radial
            .iter()
            .flat_map(|r| {
                r.below.iter().chain(r.above.iter()).map(move |p| {
                    let b = p.bound.iter().fold(0.0_f64, |m, b| m.max(*b));
                    [
                        r.s_lo,
                        r.s_hi,
                        p.t_lo,
                        p.t_hi,
                        b / p.scale_min,
                        p.scale_min,
                        p.node_err,
                    ]
                })
            })
            .collect()
    }

    /// The mean number of coefficients an evaluation multiplies (per component).
    pub fn mean_kept(&self) -> f64 {
        let (sum, count) = self.panels().fold((0usize, 0usize), |(s, c), p| {
            (s + p.keep.0 * p.keep.1, c + 1)
        });
        sum as f64 / count.max(1) as f64
    }

    /// Number of panels.
    pub fn panel_count(&self) -> usize {
        self.panels().count()
    }

    /// Bytes held by the coefficients.
    pub fn memory_bytes(&self) -> usize {
        let n = self.options.degree;
        self.panel_count() * 3 * n * n * std::mem::size_of::<f64>()
    }

    /// Series evaluations the build made.
    pub fn series_calls(&self) -> usize {
        let n = self.options.degree;
        self.panel_count() * n * n
    }

    /// The velocity unit the table was built with.
    pub fn u0(&self) -> f64 {
        self.u0
    }

    /// The options it was built with.
    pub fn options(&self) -> &TableOptions {
        &self.options
    }
}

impl PlanarDrift for VelocityTable {
    fn planar_velocity(&self, r: f64, theta: f64) -> Result<[f64; 3], DriftFailure> {
        Ok(self.velocity(r, theta)?.velocity)
    }
}
