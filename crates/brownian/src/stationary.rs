//! The stationary density of the reduced process `(R, Theta)` between two reflecting spheres.
//!
//! With the generator `L` of `crate::kolmogorov` in divergence form (volume element
//! `m = R^2 sin(Theta)`, diffusion `D = diag(D_t, A(R))`, `A = D_r + D_t / R^2`, drift
//! `b = (U_R, Omega_z - U_phi / R)`), the density `rho` with respect to `m dR dTheta` obeys the
//! Fokker-Planck equation `(1/m) div J = 0`, `J = m (D grad rho - b rho)`:
//!
//! ```text
//!   (1/R^2) d/dR [R^2 (D_t rho_R - U_R rho)]
//!     + (1/sin) d/dTheta [sin (A rho_Theta - b_Theta rho)] = 0,
//! ```
//!
//! zero radial flux `D_t rho_R - U_R rho = 0` at `R = r_in` (contact) and at the reflecting outer
//! sphere `R = r_out`, regular at the poles, normalized to `int int rho R^2 sin(Theta) dR dTheta = 1`.
//! For pure diffusion `rho` is the constant `3 / (2 (r_out^3 - r_in^3))`; for a gradient drift
//! `b = -D grad V` it is the Boltzmann density `exp(-V) / Z`.
//!
//! Discretization (the grid of `crate::kolmogorov`): `rho = sum_l rho_l(R) P_l(cos Theta)`. In
//! `c = cos Theta` the angular part is `d/dc [A (1 - c^2) rho_c + sin(Theta) b_Theta rho]`; projected on
//! `P_l` and integrated by parts (the bracket vanishes at `c = +-1`) it is
//! `-A l(l+1) rho_l - (2l+1)/2 int P_l' sin(Theta) b_Theta rho dc`, so the `l = 0` row conserves
//! probability exactly in the angle. The radial flux is collocated at the Chebyshev-Lobatto nodes and
//! differentiated by the collocation matrix; its zero at both walls is imposed in the first and last
//! rows. The continuous problem has a one-dimensional kernel: the zero-flux row of `l = 0` at
//! `r_out` (implied by the interior rows and the zero flux at `r_in`, by conservation) is replaced by
//! the normalization (Clenshaw-Curtis in R, `int rho dc = 2 rho_0`), and the square system is solved by
//! one dense LU (faer). (Appending the normalization and solving the `(n + 1) x n` system by least
//! squares instead leaves a floor near 1e-10 relative; the replaced row reaches 1e-13.)
//!
//! Error estimate: the difference to the coarser resolution `(3 n_r / 4, 3 n_l / 4)` plus the rounding
//! floor `10 eps n_r^2 max |rho_l|`.
//!
//! Tested by: `crates/brownian/tests/fokker_planck/stationary.rs` (`pure_diffusion_is_uniform_in_the_volume`,
//! `gradient_drift_gives_the_boltzmann_density`, `bad_input_is_refused`).

use crate::kolmogorov::spectral::SpectralGrid;
use crate::kolmogorov::{
    check_point, sample_drift, FokkerPlanckError, FokkerPlanckParams, GridSolution, PlanarDrift,
    Resolution,
};
use faer::linalg::solvers::Solve;
use faer::Mat;

/// The stationary density at two resolutions.
#[derive(Debug, Clone)]
pub struct StationaryDensity {
    params: FokkerPlanckParams,
    fine: GridSolution,
    coarse: GridSolution,
}

/// A density value with its error estimate.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DensityValue {
    /// The density.
    pub density: f64,
    /// Its error estimate.
    pub density_err: f64,
}

impl StationaryDensity {
    /// `rho(R, Theta)`, the density with respect to `R^2 sin(Theta) dR dTheta`.
    pub fn density(&self, r: f64, theta: f64) -> Result<DensityValue, FokkerPlanckError> {
        check_point(&self.params, r, theta)?;
        let (f, c) = (self.fine.at(r, theta), self.coarse.at(r, theta));
        Ok(DensityValue {
            density: f,
            density_err: (f - c).abs() + self.fine.rounding(),
        })
    }

    /// The marginal density of R, `int rho R^2 sin(Theta) dTheta = 2 R^2 rho_0(R)` (integrates to 1
    /// over `[r_in, r_out]`).
    pub fn radial_density(&self, r: f64) -> Result<DensityValue, FokkerPlanckError> {
        check_point(&self.params, r, 0.0)?;
        let marginal = |s: &GridSolution| {
            let e = s.grid.interpolation_row(r);
            let n_l = s.grid.n_l;
            2.0 * r
                * r
                * e.iter()
                    .enumerate()
                    .map(|(j, ej)| ej * s.coef[j * n_l])
                    .sum::<f64>()
        };
        let (f, c) = (marginal(&self.fine), marginal(&self.coarse));
        Ok(DensityValue {
            density: f,
            density_err: (f - c).abs() + r * r * self.fine.rounding(),
        })
    }

    /// The parameters solved for.
    pub fn params(&self) -> &FokkerPlanckParams {
        &self.params
    }
}

/// The stationary density between reflecting walls at `r_in` and `r_out`.
pub fn stationary_density<D: PlanarDrift + ?Sized>(
    params: &FokkerPlanckParams,
    resolution: Resolution,
    drift: &D,
) -> Result<StationaryDensity, FokkerPlanckError> {
    resolution.check()?;
    let fine = solve_forward_on(params, resolution, drift)?;
    let coarse = solve_forward_on(params, resolution.coarser(), drift)?;
    Ok(StationaryDensity {
        params: *params,
        fine,
        coarse,
    })
}

fn solve_forward_on<D: PlanarDrift + ?Sized>(
    params: &FokkerPlanckParams,
    resolution: Resolution,
    drift: &D,
) -> Result<GridSolution, FokkerPlanckError> {
    let grid = SpectralGrid::new(params.r_in, params.r_out, resolution.n_r, resolution.n_l);
    let samples = sample_drift(&grid, drift)?;
    let (n_r, n_l, n_q) = (grid.n_r(), grid.n_l, grid.n_q());
    let n = n_r * n_l;
    let idx = |j: usize, l: usize| j * n_l + l;
    // The radial-flux Galerkin matrices at every node.
    let m_r: Vec<Vec<f64>> = (0..n_r)
        .map(|j| grid.galerkin(&samples.u_r[j * n_q..(j + 1) * n_q], false, false))
        .collect();
    // Adds `coef * J_l(R_j)` to `row` of `a`.
    let add_flux = |a: &mut Mat<f64>, row: usize, j: usize, l: usize, coef: f64| {
        for m in 0..n_r {
            a[(row, idx(m, l))] += coef * params.d_t * grid.d1[j * n_r + m];
        }
        for k in 0..n_l {
            a[(row, idx(j, k))] -= coef * m_r[j][l * n_l + k];
        }
    };
    let mut a = Mat::<f64>::zeros(n, n);
    for l in 0..n_l {
        add_flux(&mut a, idx(0, l), 0, l, 1.0);
        add_flux(&mut a, idx(n_r - 1, l), n_r - 1, l, 1.0);
    }
    for i in 1..n_r - 1 {
        let r = grid.r[i];
        let ang = params.d_r + params.d_t / (r * r);
        let m_f = grid.galerkin(&samples.sin_b_theta[i * n_q..(i + 1) * n_q], true, false);
        for l in 0..n_l {
            let row = idx(i, l);
            for j in 0..n_r {
                let mut coef = grid.d1[i * n_r + j];
                if j == i {
                    coef += 2.0 / r;
                }
                if coef != 0.0 {
                    add_flux(&mut a, row, j, l, coef);
                }
            }
            a[(row, idx(i, l))] -= ang * (l * (l + 1)) as f64;
            for k in 0..n_l {
                a[(row, idx(i, k))] -= m_f[l * n_l + k];
            }
        }
    }
    // The normalization replaces the l = 0 zero-flux row at r_out, which the interior rows and the
    // zero flux at r_in imply (conservation of probability).
    let norm_row = idx(n_r - 1, 0);
    for col in 0..n {
        a[(norm_row, col)] = 0.0;
    }
    for j in 0..n_r {
        a[(norm_row, idx(j, 0))] = 2.0 * grid.cc[j] * grid.r[j] * grid.r[j];
    }
    let mut b = Mat::<f64>::zeros(n, 1);
    b[(norm_row, 0)] = 1.0;
    let x = a.partial_piv_lu().solve(&b);
    let coef: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
    if coef.iter().any(|v| !v.is_finite()) {
        return Err(FokkerPlanckError::Singular { what: "stationary" });
    }
    Ok(GridSolution { grid, coef })
}
