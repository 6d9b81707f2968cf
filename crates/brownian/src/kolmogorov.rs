//! The backward Kolmogorov equation of the reduced process `(R, Theta)` and the mean first-passage
//! time to an absorbing sphere `R = r_out`.
//!
//! # The generator
//! Position `x` (source at the origin) and unit axis `d-hat` obey `dx = U dt + sqrt(2 D_t) dW` and
//! `d(d-hat) = Omega x d-hat dt` plus rotational diffusion `D_r` on the unit sphere. The law of
//! `(x, d-hat)` is invariant under the rotations about the source, whose orbits are labelled by
//! `R = |x|` and `Theta = angle(d-hat, R-hat)` in `[0, pi]`: `(R, Theta)` is Markov, with generator
//!
//! ```text
//!   L f = U_R f_R + (Omega_z - U_phi / R) f_Theta
//!       + D_t (f_RR + (2/R) f_R) + (D_r + D_t / R^2) (f_ThetaTheta + cot(Theta) f_Theta).
//! ```
//!
//! Drift: `dR/dt = U . R-hat = U_R`; with `d-hat = cos(Theta) R-hat + sin(Theta) phi-hat`,
//! `d(R-hat)/dt = U_phi phi-hat / R` and `d(d-hat)/dt = Omega_z z-hat x d-hat`, so
//! `d cos(Theta)/dt = -sin(Theta) (Omega_z - U_phi / R)` (the `dTheta/dt` of
//! `janus_dynamics::fixed_points`). Translational diffusion is `D_t` times the 3D Laplacian in
//! spherical coordinates about the source with the polar axis along `d-hat` (fixed during the
//! translation step), acting on a function of the radius and the polar angle only:
//! `f_RR + (2/R) f_R + (1/R^2)(f_ThetaTheta + cot f_Theta)`. Rotational diffusion is `D_r` times the
//! Laplace-Beltrami operator of `d-hat`, in polar coordinates about `R-hat` (fixed during the
//! rotation step): `f_ThetaTheta + cot f_Theta`. The two noises are independent (no cross term), so
//! the angular coefficient is `A(R) = D_r + D_t / R^2`. The mirror `Theta -> -Theta` flips `U_phi` and
//! `Omega_z`, so `|Theta|` obeys the same law and `Theta in [0, pi]` suffices.
//!
//! In divergence form with the volume element `m = R^2 sin(Theta)` of the pair,
//! `L f = (1/m) div(m D grad f) + b . grad f` with `D = diag(D_t, A(R))` and
//! `b = (U_R, Omega_z - U_phi / R)`; the Fokker-Planck operator is its adjoint with respect to `m`
//! (`crate::stationary`).
//!
//! # The mean first-passage time
//! `tau(R, Theta)`, the mean time to reach `R = r_out` from `(R, Theta)`, solves `L tau = -1` on
//! `[r_in, r_out] x [0, pi]`, reflecting at the contact wall (`tau_R = 0` at `R = r_in`, `r_in = 1`
//! is contact), absorbing at `r_out` (`tau = 0`), regular at the poles. [`solve_backward`] solves the
//! general `L u = -g` with the same conditions ([`mean_first_passage`] is `g = 1`).
//!
//! Discretization (`kolmogorov::spectral`): `u = sum_l u_l(R) P_l(cos Theta)`, Galerkin in the
//! angle (the angular Laplacian is `-A l(l+1)`, the drift products are projected by Gauss-Legendre
//! quadrature in `cos Theta` at `n_l + 8` nodes, where the drift is sampled), Chebyshev-Lobatto
//! collocation in R with the wall conditions in the first and last rows; one dense LU (faer) of size
//! `n_r n_l`. The drift is called at `n_r (n_l + 8)` points of the fine and as many of the coarse grid.
//!
//! # Error estimate
//! The solve is repeated at the coarser resolution `(3 n_r / 4, 3 n_l / 4)`; `tau_err` is the
//! difference of the two at the requested point plus the rounding floor `10 eps n_r^2 max|tau_l|`. For a smooth
//! drift the method converges geometrically, so the difference overestimates the fine error.
//!
//! Cost: the LU is `(2/3)(n_r n_l)^3` flops: 0.3 s at the default 40 x 32 on one core.
//!
//! Tested by: `crates/brownian/tests/fokker_planck/kolmogorov.rs` (`free_diffusion_matches_the_closed_form`,
//! `radial_drift_matches_the_quadrature_formula`, `legendre_mode_matches_the_bessel_solution`,
//! `manufactured_solution_with_angular_drift`, `bad_input_is_refused`).

pub(crate) mod spectral;

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::Mat;
use spectral::SpectralGrid;
use std::f64::consts::PI;
use thiserror::Error;

/// The error a drift closure may return.
pub type DriftFailure = Box<dyn std::error::Error + Send + Sync>;

/// The planar velocities `(U_R, U_phi, Omega_z)` (units of U0 and U0 / a) at `(R, Theta)`, in the
/// global frame of the README's conventions.
pub trait PlanarDrift {
    /// The velocities at `(r, theta)`, `theta` in `[0, pi]`.
    fn planar_velocity(&self, r: f64, theta: f64) -> Result<[f64; 3], DriftFailure>;
}

impl<F: Fn(f64, f64) -> (f64, f64, f64)> PlanarDrift for F {
    fn planar_velocity(&self, r: f64, theta: f64) -> Result<[f64; 3], DriftFailure> {
        let (a, b, c) = self(r, theta);
        Ok([a, b, c])
    }
}

/// Why a Fokker-Planck solve was refused or failed.
#[derive(Debug, Error)]
pub enum FokkerPlanckError {
    /// A diffusivity that is not finite or not positive.
    #[error("{name} = {value} must be finite and positive")]
    NotPositive {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// Radii outside `1 <= r_in < r_out`.
    #[error("radii r_in = {r_in}, r_out = {r_out} must satisfy 1 <= r_in < r_out (finite)")]
    BadRadii {
        /// Inner (reflecting) radius.
        r_in: f64,
        /// Outer radius.
        r_out: f64,
    },
    /// A resolution outside its range.
    #[error("{name} = {value} must lie in [{min}, {max}]")]
    Resolution {
        /// Which resolution.
        name: &'static str,
        /// The value given.
        value: usize,
        /// Smallest allowed.
        min: usize,
        /// Largest allowed.
        max: usize,
    },
    /// The dense system would need more memory than allowed.
    #[error(
        "the dense system of {unknowns} unknowns needs {bytes} bytes, above the limit {limit}"
    )]
    TooLarge {
        /// Unknowns `n_r n_l`.
        unknowns: usize,
        /// Bytes of the dense matrix.
        bytes: usize,
        /// The limit.
        limit: usize,
    },
    /// The drift failed.
    #[error("the drift failed at R = {r}, Theta = {theta}: {source}")]
    Drift {
        /// Where.
        r: f64,
        /// Where.
        theta: f64,
        /// Why.
        source: DriftFailure,
    },
    /// The drift or the source returned a value that is not finite.
    #[error("{what} is not finite ({value}) at R = {r}, Theta = {theta}")]
    NotFinite {
        /// Which quantity.
        what: &'static str,
        /// The value.
        value: f64,
        /// Where.
        r: f64,
        /// Where.
        theta: f64,
    },
    /// An evaluation point outside the domain.
    #[error("the point R = {r}, Theta = {theta} lies outside [{r_in}, {r_out}] x [0, pi]")]
    Outside {
        /// R asked.
        r: f64,
        /// Theta asked.
        theta: f64,
        /// Domain.
        r_in: f64,
        /// Domain.
        r_out: f64,
    },
    /// The discrete system is singular or its solution not finite.
    #[error("the discrete {what} system is singular (solution not finite)")]
    Singular {
        /// Which problem.
        what: &'static str,
    },
}

/// The diffusivities and the radii of the reduced problem (units: lengths in a, time in a / |U0|).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FokkerPlanckParams {
    /// Translational diffusivity `D_t = 1 / Pe`.
    pub d_t: f64,
    /// Rotational diffusivity `D_r`.
    pub d_r: f64,
    /// Inner radius, a reflecting wall (`1` is contact).
    pub r_in: f64,
    /// Outer radius (absorbing for the first passage, reflecting for the stationary density).
    pub r_out: f64,
}

impl FokkerPlanckParams {
    /// Checked parameters.
    pub fn new(d_t: f64, d_r: f64, r_in: f64, r_out: f64) -> Result<Self, FokkerPlanckError> {
        for (name, value) in [("d_t", d_t), ("d_r", d_r)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(FokkerPlanckError::NotPositive { name, value });
            }
        }
        if !(r_in.is_finite() && r_out.is_finite() && r_in >= 1.0 && r_out > r_in) {
            return Err(FokkerPlanckError::BadRadii { r_in, r_out });
        }
        Ok(Self {
            d_t,
            d_r,
            r_in,
            r_out,
        })
    }

    /// `D_t = 1 / Pe` and the Stokes-Einstein `D_r = 3 D_t / 4` (radius 1).
    pub fn from_peclet(pe: f64, r_in: f64, r_out: f64) -> Result<Self, FokkerPlanckError> {
        if !(pe.is_finite() && pe > 0.0) {
            return Err(FokkerPlanckError::NotPositive {
                name: "pe",
                value: pe,
            });
        }
        Self::new(1.0 / pe, 0.75 / pe, r_in, r_out)
    }

    fn angular(&self, r: f64) -> f64 {
        self.d_r + self.d_t / (r * r)
    }
}

/// The spectral resolution: Chebyshev nodes in R and Legendre degrees in Theta.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resolution {
    /// Chebyshev-Lobatto nodes in R (both walls included).
    pub n_r: usize,
    /// Legendre degrees `0..n_l`.
    pub n_l: usize,
}

impl Default for Resolution {
    fn default() -> Self {
        Self { n_r: 40, n_l: 32 }
    }
}

/// Largest dense matrix allowed (bytes): 1 GiB.
pub const MAX_MATRIX_BYTES: usize = 1 << 30;

impl Resolution {
    /// Check the ranges and the memory of the dense matrix (with one more row for the stationary
    /// normalization).
    pub fn check(&self) -> Result<(), FokkerPlanckError> {
        for (name, value, min) in [("n_r", self.n_r, 6), ("n_l", self.n_l, 2)] {
            if !(min..=512).contains(&value) {
                return Err(FokkerPlanckError::Resolution {
                    name,
                    value,
                    min,
                    max: 512,
                });
            }
        }
        let unknowns = self.n_r * self.n_l;
        let bytes = (unknowns + 1) * unknowns * 8;
        if bytes > MAX_MATRIX_BYTES {
            return Err(FokkerPlanckError::TooLarge {
                unknowns,
                bytes,
                limit: MAX_MATRIX_BYTES,
            });
        }
        Ok(())
    }

    /// The coarser resolution the error estimate compares with: three quarters in each direction.
    pub fn coarser(&self) -> Self {
        Self {
            n_r: (3 * self.n_r / 4).max(6),
            n_l: (3 * self.n_l / 4).max(2),
        }
    }
}

/// The drift sampled at the quadrature points of a grid.
#[derive(Debug, Clone)]
pub(crate) struct DriftSamples {
    /// `u_r[j * n_q + q]`.
    pub u_r: Vec<f64>,
    /// `sin(Theta) (Omega_z - U_phi / R)` at the same points.
    pub sin_b_theta: Vec<f64>,
}

pub(crate) fn sample_drift<D: PlanarDrift + ?Sized>(
    grid: &SpectralGrid,
    drift: &D,
) -> Result<DriftSamples, FokkerPlanckError> {
    let n_q = grid.n_q();
    let mut u_r = Vec::with_capacity(grid.n_r() * n_q);
    let mut sin_b_theta = Vec::with_capacity(grid.n_r() * n_q);
    for &r in &grid.r {
        for &c in &grid.c {
            let theta = c.acos();
            let v = drift
                .planar_velocity(r, theta)
                .map_err(|source| FokkerPlanckError::Drift { r, theta, source })?;
            for value in v {
                if !value.is_finite() {
                    return Err(FokkerPlanckError::NotFinite {
                        what: "the drift",
                        value,
                        r,
                        theta,
                    });
                }
            }
            let s = (1.0 - c * c).sqrt();
            u_r.push(v[0]);
            sin_b_theta.push(s * (v[2] - v[1] / r));
        }
    }
    Ok(DriftSamples { u_r, sin_b_theta })
}

/// A solution `u(R, Theta) = sum_l u_l(R) P_l(cos Theta)` on one grid.
#[derive(Debug, Clone)]
pub(crate) struct GridSolution {
    pub grid: SpectralGrid,
    /// `coef[j * n_l + l] = u_l(R_j)`.
    pub coef: Vec<f64>,
}

impl GridSolution {
    pub(crate) fn at(&self, r: f64, theta: f64) -> f64 {
        self.grid.evaluate(&self.coef, r, theta.cos())
    }

    /// The rounding floor of the collocation solve: `10 eps n_r^2 max |u_l(R_j)|` (the second-derivative
    /// matrix has norm of order `n_r^4`, its solve loses about `n_r^2` digits' worth of eps).
    pub(crate) fn rounding(&self) -> f64 {
        let n_r = self.grid.n_r() as f64;
        let max = self.coef.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        10.0 * f64::EPSILON * n_r * n_r * max
    }
}

/// The solution of `L u = -g` at two resolutions.
#[derive(Debug, Clone)]
pub struct BackwardSolution {
    params: FokkerPlanckParams,
    fine: GridSolution,
    coarse: GridSolution,
}

/// A value with its error estimate.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MfptValue {
    /// The mean first-passage time (units of a / |U0|) or the solution value.
    pub tau: f64,
    /// Its error estimate (the difference to the coarser resolution plus rounding).
    pub tau_err: f64,
}

pub(crate) fn check_point(
    params: &FokkerPlanckParams,
    r: f64,
    theta: f64,
) -> Result<(), FokkerPlanckError> {
    if !(r.is_finite()
        && theta.is_finite()
        && r >= params.r_in
        && r <= params.r_out
        && (0.0..=PI).contains(&theta))
    {
        return Err(FokkerPlanckError::Outside {
            r,
            theta,
            r_in: params.r_in,
            r_out: params.r_out,
        });
    }
    Ok(())
}

impl BackwardSolution {
    /// `u(R, Theta)` with its error estimate.
    pub fn at(&self, r: f64, theta: f64) -> Result<MfptValue, FokkerPlanckError> {
        check_point(&self.params, r, theta)?;
        let (f, c) = (self.fine.at(r, theta), self.coarse.at(r, theta));
        Ok(MfptValue {
            tau: f,
            tau_err: (f - c).abs() + self.fine.rounding(),
        })
    }

    /// The parameters solved for.
    pub fn params(&self) -> &FokkerPlanckParams {
        &self.params
    }
}

/// Solve `L u = -g` (reflecting at `r_in`, `u = 0` at `r_out`) at `resolution` and its coarser
/// companion; `source(R, Theta)` is `g`.
pub fn solve_backward<D, G>(
    params: &FokkerPlanckParams,
    resolution: Resolution,
    drift: &D,
    source: G,
) -> Result<BackwardSolution, FokkerPlanckError>
where
    D: PlanarDrift + ?Sized,
    G: Fn(f64, f64) -> f64,
{
    resolution.check()?;
    let fine = solve_backward_on(params, resolution, drift, &source)?;
    let coarse = solve_backward_on(params, resolution.coarser(), drift, &source)?;
    Ok(BackwardSolution {
        params: *params,
        fine,
        coarse,
    })
}

/// The mean first-passage time to `r_out`: [`solve_backward`] with `g = 1`.
pub fn mean_first_passage<D: PlanarDrift + ?Sized>(
    params: &FokkerPlanckParams,
    resolution: Resolution,
    drift: &D,
) -> Result<BackwardSolution, FokkerPlanckError> {
    solve_backward(params, resolution, drift, |_, _| 1.0)
}

fn solve_backward_on<D, G>(
    params: &FokkerPlanckParams,
    resolution: Resolution,
    drift: &D,
    source: &G,
) -> Result<GridSolution, FokkerPlanckError>
where
    D: PlanarDrift + ?Sized,
    G: Fn(f64, f64) -> f64,
{
    let grid = SpectralGrid::new(params.r_in, params.r_out, resolution.n_r, resolution.n_l);
    let samples = sample_drift(&grid, drift)?;
    let (n_r, n_l, n_q) = (grid.n_r(), grid.n_l, grid.n_q());
    let n = n_r * n_l;
    let mut a = Mat::<f64>::zeros(n, n);
    let mut b = Mat::<f64>::zeros(n, 1);
    let idx = |j: usize, l: usize| j * n_l + l;
    // Wall rows.
    for l in 0..n_l {
        for j in 0..n_r {
            a[(idx(0, l), idx(j, l))] = grid.d1[j];
        }
        a[(idx(n_r - 1, l), idx(n_r - 1, l))] = 1.0;
    }
    let mut g = vec![0.0; n_q];
    for i in 1..n_r - 1 {
        let r = grid.r[i];
        let ang = params.angular(r);
        let u_r = &samples.u_r[i * n_q..(i + 1) * n_q];
        let sb: Vec<f64> = samples.sin_b_theta[i * n_q..(i + 1) * n_q].to_vec();
        // f_Theta = -sin(Theta) f_c: the angular drift term is -sin(Theta) b_Theta P_k'.
        let neg_sb: Vec<f64> = sb.iter().map(|v| -v).collect();
        let m_r = grid.galerkin(u_r, false, false);
        let m_t = grid.galerkin(&neg_sb, false, true);
        for (q, gq) in g.iter_mut().enumerate() {
            let c = grid.c[q];
            let value = source(r, c.acos());
            if !value.is_finite() {
                return Err(FokkerPlanckError::NotFinite {
                    what: "the source",
                    value,
                    r,
                    theta: c.acos(),
                });
            }
            *gq = value;
        }
        for l in 0..n_l {
            let row = idx(i, l);
            for j in 0..n_r {
                let diffusion =
                    params.d_t * (grid.d2[i * n_r + j] + 2.0 / r * grid.d1[i * n_r + j]);
                a[(row, idx(j, l))] += diffusion;
            }
            a[(row, idx(i, l))] -= ang * (l * (l + 1)) as f64;
            for k in 0..n_l {
                let mr = m_r[l * n_l + k];
                if mr != 0.0 {
                    for j in 0..n_r {
                        a[(row, idx(j, k))] += grid.d1[i * n_r + j] * mr;
                    }
                }
                a[(row, idx(i, k))] += m_t[l * n_l + k];
            }
            let scale = 0.5 * (2 * l + 1) as f64;
            let proj: f64 = (0..n_q).map(|q| grid.w[q] * g[q] * grid.p[l][q]).sum();
            b[(row, 0)] = -scale * proj;
        }
    }
    let lu: PartialPivLu<f64> = a.partial_piv_lu();
    let x = lu.solve(&b);
    let coef: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
    if coef.iter().any(|v| !v.is_finite()) {
        return Err(FokkerPlanckError::Singular { what: "backward" });
    }
    Ok(GridSolution { grid, coef })
}
