//! The spectral discretization shared by the backward (mean first-passage) and forward (stationary)
//! equations of the reduced process: Chebyshev-Gauss-Lobatto collocation in R on `[r_in, r_out]`
//! and a Legendre-Galerkin expansion `f(R, Theta) = sum_l f_l(R) P_l(cos Theta)` in the angle.
//!
//! - R: nodes `R_j = r_in + (r_out - r_in)(1 - cos(j pi / N)) / 2`, `j = 0..=N` (ascending, both walls
//!   included), the first-derivative matrix of Trefethen's *Spectral Methods in MATLAB* (ch. 6, with
//!   the negative-sum diagonal), barycentric weights `(-1)^j` halved at the ends, and Clenshaw-Curtis
//!   weights for integrals in R.
//! - Theta: degrees `l = 0..L-1`; the angular Laplace-Beltrami operator is diagonal,
//!   `(1/sin) d/dTheta (sin d/dTheta) P_l = -l(l+1) P_l`; products with the drift are projected by
//!   Gauss-Legendre quadrature in `c = cos Theta` at `L + 8` interior nodes (never at the poles, where
//!   the regularity of the expansion is built in).
//!
//! Tested by: `crates/brownian/tests/fokker_planck/kolmogorov.rs` (every solver test runs through these matrices).

use janus_core::quadrature::gauss_legendre;
use std::f64::consts::PI;

/// The collocation grid in R and the quadrature in cos(Theta).
#[derive(Debug, Clone)]
pub(crate) struct SpectralGrid {
    /// Chebyshev-Lobatto nodes in R, ascending (`r[0] = r_in`, last = `r_out`).
    pub r: Vec<f64>,
    /// d/dR at the nodes, row-major `n_r x n_r`.
    pub d1: Vec<f64>,
    /// d^2/dR^2 at the nodes (`d1 * d1`), row-major.
    pub d2: Vec<f64>,
    /// Barycentric weights of the R nodes.
    pub bary: Vec<f64>,
    /// Clenshaw-Curtis weights on `[r_in, r_out]`.
    pub cc: Vec<f64>,
    /// Legendre degrees kept: `0..n_l`.
    pub n_l: usize,
    /// Gauss-Legendre nodes in c = cos(Theta) and their weights.
    pub c: Vec<f64>,
    /// Weights of `c`.
    pub w: Vec<f64>,
    /// `p[l][q] = P_l(c_q)`.
    pub p: Vec<Vec<f64>>,
    /// `dp[l][q] = P_l'(c_q)`.
    pub dp: Vec<Vec<f64>>,
}

impl SpectralGrid {
    /// The grid with `n_r` R nodes and `n_l` Legendre degrees on `[r_in, r_out]`.
    pub(crate) fn new(r_in: f64, r_out: f64, n_r: usize, n_l: usize) -> Self {
        let n = n_r - 1;
        let half = 0.5 * (r_out - r_in);
        // t_j = -cos(j pi / n), ascending in [-1, 1].
        let t: Vec<f64> = (0..=n).map(|j| -(PI * j as f64 / n as f64).cos()).collect();
        let r: Vec<f64> = t.iter().map(|&t| r_in + half * (1.0 + t)).collect();
        let cw = |j: usize| if j == 0 || j == n { 2.0 } else { 1.0 };
        let sign = |j: usize| if j.is_multiple_of(2) { 1.0 } else { -1.0 };
        let mut d1 = vec![0.0; n_r * n_r];
        for i in 0..n_r {
            let mut sum = 0.0;
            for j in 0..n_r {
                if i != j {
                    // Ascending nodes t = -x of the standard descending ones: the matrix changes sign.
                    let v = -(cw(i) / cw(j)) * sign(i + j) / ((-t[i]) - (-t[j]));
                    d1[i * n_r + j] = v / half;
                    sum += d1[i * n_r + j];
                }
            }
            d1[i * n_r + i] = -sum;
        }
        let mut d2 = vec![0.0; n_r * n_r];
        for i in 0..n_r {
            for k in 0..n_r {
                let a = d1[i * n_r + k];
                if a != 0.0 {
                    for j in 0..n_r {
                        d2[i * n_r + j] += a * d1[k * n_r + j];
                    }
                }
            }
        }
        let bary: Vec<f64> = (0..=n)
            .map(|j| sign(j) / if j == 0 || j == n { 2.0 } else { 1.0 })
            .collect();
        let cc = clenshaw_curtis(n).into_iter().map(|w| w * half).collect();
        let (c, w) = gauss_legendre(n_l + 8);
        let mut p = vec![vec![0.0; c.len()]; n_l];
        let mut dp = vec![vec![0.0; c.len()]; n_l];
        for (q, &cq) in c.iter().enumerate() {
            let (pv, dv) = janus_core::legendre::legendre_p_dp(n_l, cq);
            for l in 0..n_l {
                p[l][q] = pv[l];
                dp[l][q] = dv[l];
            }
        }
        Self {
            r,
            d1,
            d2,
            bary,
            cc,
            n_l,
            c,
            w,
            p,
            dp,
        }
    }

    /// Number of R nodes.
    pub(crate) fn n_r(&self) -> usize {
        self.r.len()
    }

    /// Number of quadrature nodes in c.
    pub(crate) fn n_q(&self) -> usize {
        self.c.len()
    }

    /// Barycentric interpolation weights at `x` (a row `e` with `f(x) = sum_j e_j f_j`).
    pub(crate) fn interpolation_row(&self, x: f64) -> Vec<f64> {
        let n_r = self.n_r();
        let mut e = vec![0.0; n_r];
        if let Some(j) = self.r.iter().position(|&rj| rj == x) {
            e[j] = 1.0;
            return e;
        }
        let mut total = 0.0;
        for ((ej, bj), rj) in e.iter_mut().zip(&self.bary).zip(&self.r) {
            *ej = bj / (x - rj);
            total += *ej;
        }
        e.iter_mut().for_each(|v| *v /= total);
        e
    }

    /// `sum_l f_l(R) P_l(c)` for the coefficient layout `f[j * n_l + l]`.
    pub(crate) fn evaluate(&self, f: &[f64], r: f64, c: f64) -> f64 {
        let e = self.interpolation_row(r);
        let p = janus_core::legendre::legendre_p(self.n_l - 1, c);
        let mut sum = 0.0;
        for (j, ej) in e.iter().enumerate() {
            if *ej == 0.0 {
                continue;
            }
            let row = &f[j * self.n_l..(j + 1) * self.n_l];
            sum += ej * row.iter().zip(&p).map(|(a, b)| a * b).sum::<f64>();
        }
        sum
    }

    /// The Galerkin matrix `M[l][k] = (2l+1)/2 sum_q w_q a(c_q) P_l(c_q) B_k(c_q)` with `B_k = P_k`
    /// (`derivative = false`) or `P_k'`, and the test function `P_l` or `P_l'` (`test_derivative`).
    pub(crate) fn galerkin(&self, a: &[f64], test_derivative: bool, derivative: bool) -> Vec<f64> {
        let n_l = self.n_l;
        let mut m = vec![0.0; n_l * n_l];
        for l in 0..n_l {
            let test = if test_derivative {
                &self.dp[l]
            } else {
                &self.p[l]
            };
            let scale = 0.5 * (2 * l + 1) as f64;
            for k in 0..n_l {
                let basis = if derivative { &self.dp[k] } else { &self.p[k] };
                let mut s = 0.0;
                for q in 0..self.n_q() {
                    s += self.w[q] * a[q] * test[q] * basis[q];
                }
                m[l * n_l + k] = scale * s;
            }
        }
        m
    }
}

/// Clenshaw-Curtis weights on `[-1, 1]` at the `n + 1` nodes `-cos(j pi / n)` (Trefethen's `clencurt`;
/// symmetric, so the order of the nodes does not matter).
fn clenshaw_curtis(n: usize) -> Vec<f64> {
    let nf = n as f64;
    let mut w = vec![0.0; n + 1];
    for (j, wj) in w.iter_mut().enumerate() {
        let th = PI * j as f64 / nf;
        let mut v = 1.0;
        let kmax = n / 2;
        for k in 1..=kmax {
            let b = if 2 * k == n { 1.0 } else { 2.0 };
            v -= b * (2.0 * k as f64 * th).cos() / (4.0 * (k * k) as f64 - 1.0);
        }
        let cj = if j == 0 || j == n { 1.0 } else { 2.0 };
        *wj = cj * v / nf;
    }
    w
}
