//! Linear solvers: dense LU (faer, partial pivoting), factored once and reused for every right-hand
//! side, and restarted GMRES with the final relative residual reported (non-convergence is an error).
//!
//! GMRES(m): Arnoldi with modified Gram-Schmidt and Givens rotations (Saad and Schultz 1986); the
//! residual `|b - A x| / |b|` is recomputed explicitly at every restart and at the end.
//!
//! Tested by: this module's tests (`lu_and_gmres_agree_with_the_residual_bound`,
//! `gmres_reports_non_convergence_with_its_residual`).

use crate::error::BemError;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::Mat;

/// A dense LU factorization `P A = L U`.
#[derive(Debug)]
pub struct DenseLu {
    lu: PartialPivLu<f64>,
    n: usize,
}

impl DenseLu {
    /// Factor the square matrix `a` (checked for non-finite entries).
    pub fn new(a: &Mat<f64>) -> Result<Self, BemError> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(BemError::Length {
                what: "matrix columns",
                expected: n,
                actual: a.ncols(),
            });
        }
        for j in 0..n {
            for i in 0..n {
                let v = a[(i, j)];
                if !v.is_finite() {
                    return Err(BemError::NonFinite {
                        what: "matrix",
                        index: i + n * j,
                        value: v,
                    });
                }
            }
        }
        Ok(Self {
            lu: a.partial_piv_lu(),
            n,
        })
    }

    /// Dimension.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Solve `A x = b`.
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, BemError> {
        if b.len() != self.n {
            return Err(BemError::Length {
                what: "right-hand side",
                expected: self.n,
                actual: b.len(),
            });
        }
        let mut x = Mat::from_fn(self.n, 1, |i, _| b[i]);
        self.lu.solve_in_place(x.as_mut());
        let out: Vec<f64> = (0..self.n).map(|i| x[(i, 0)]).collect();
        if let Some(index) = out.iter().position(|v| !v.is_finite()) {
            return Err(BemError::Singular { index });
        }
        Ok(out)
    }

    /// Solve for several right-hand sides (columns of `b`) at once.
    pub fn solve_many(&self, b: &Mat<f64>) -> Result<Mat<f64>, BemError> {
        if b.nrows() != self.n {
            return Err(BemError::Length {
                what: "right-hand side rows",
                expected: self.n,
                actual: b.nrows(),
            });
        }
        let mut x = b.clone();
        self.lu.solve_in_place(x.as_mut());
        Ok(x)
    }
}

/// `y = A x` for a dense matrix (faer's parallel matrix-vector product).
pub fn matvec(a: &Mat<f64>, x: &[f64]) -> Vec<f64> {
    let xm = Mat::from_fn(x.len(), 1, |i, _| x[i]);
    let y = a * &xm;
    (0..a.nrows()).map(|i| y[(i, 0)]).collect()
}

/// GMRES options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GmresOptions {
    /// Relative residual tolerance `|b - A x| / |b|`.
    pub tolerance: f64,
    /// Krylov dimension before a restart.
    pub restart: usize,
    /// Maximum total iterations.
    pub max_iterations: usize,
}

impl Default for GmresOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-12,
            restart: 60,
            max_iterations: 600,
        }
    }
}

/// A converged GMRES solve.
#[derive(Debug, Clone, PartialEq)]
pub struct GmresSolution {
    /// The solution.
    pub x: Vec<f64>,
    /// Iterations used.
    pub iterations: usize,
    /// Final relative residual (recomputed explicitly).
    pub residual: f64,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Solve `A x = b` by restarted GMRES; `apply(x)` returns `A x`.
pub fn gmres(
    apply: impl Fn(&[f64]) -> Vec<f64>,
    b: &[f64],
    opts: &GmresOptions,
) -> Result<GmresSolution, BemError> {
    let n = b.len();
    let bnorm = norm(b);
    let mut x = vec![0.0; n];
    if bnorm == 0.0 {
        return Ok(GmresSolution {
            x,
            iterations: 0,
            residual: 0.0,
        });
    }
    let m = opts.restart.max(1);
    let mut iterations = 0;
    let mut residual;
    loop {
        let ax = apply(&x);
        let r: Vec<f64> = b.iter().zip(&ax).map(|(b, a)| b - a).collect();
        let beta = norm(&r);
        residual = beta / bnorm;
        if residual <= opts.tolerance || iterations >= opts.max_iterations {
            break;
        }
        let mut v: Vec<Vec<f64>> = vec![r.iter().map(|a| a / beta).collect()];
        let mut h = vec![vec![0.0; m]; m + 1];
        let (mut cs, mut sn) = (vec![0.0; m], vec![0.0; m]);
        let mut g = vec![0.0; m + 1];
        g[0] = beta;
        let mut k_used = 0;
        for k in 0..m {
            let mut w = apply(&v[k]);
            for (j, vj) in v.iter().enumerate() {
                let hjk: f64 = w.iter().zip(vj).map(|(a, b)| a * b).sum();
                h[j][k] = hjk;
                for (wi, vi) in w.iter_mut().zip(vj) {
                    *wi -= hjk * vi;
                }
            }
            let wn = norm(&w);
            h[k + 1][k] = wn;
            for j in 0..k {
                let t = cs[j] * h[j][k] + sn[j] * h[j + 1][k];
                h[j + 1][k] = -sn[j] * h[j][k] + cs[j] * h[j + 1][k];
                h[j][k] = t;
            }
            let d = (h[k][k] * h[k][k] + h[k + 1][k] * h[k + 1][k]).sqrt();
            cs[k] = h[k][k] / d;
            sn[k] = h[k + 1][k] / d;
            h[k][k] = d;
            h[k + 1][k] = 0.0;
            g[k + 1] = -sn[k] * g[k];
            g[k] *= cs[k];
            iterations += 1;
            k_used = k + 1;
            if (g[k + 1] / bnorm).abs() <= 0.1 * opts.tolerance
                || iterations >= opts.max_iterations
                || wn == 0.0
            {
                break;
            }
            v.push(w.iter().map(|a| a / wn).collect());
        }
        let mut y = vec![0.0; k_used];
        for i in (0..k_used).rev() {
            let s: f64 = ((i + 1)..k_used).map(|j| h[i][j] * y[j]).sum();
            y[i] = (g[i] - s) / h[i][i];
        }
        for (j, yj) in y.iter().enumerate() {
            for (xi, vi) in x.iter_mut().zip(&v[j]) {
                *xi += yj * vi;
            }
        }
    }
    if residual > opts.tolerance {
        return Err(BemError::NotConverged {
            residual,
            iterations,
            tolerance: opts.tolerance,
        });
    }
    Ok(GmresSolution {
        x,
        iterations,
        residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test_matrix(n: usize) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| {
            if i == j {
                2.0 + i as f64 * 0.01
            } else {
                0.3 / (1.0 + (i as f64 - j as f64).abs())
            }
        })
    }

    #[test]
    fn lu_and_gmres_agree_with_the_residual_bound() {
        let n = 80;
        let a = test_matrix(n);
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let lu = DenseLu::new(&a).unwrap();
        let x = lu.solve(&b).unwrap();
        let r: Vec<f64> = matvec(&a, &x).iter().zip(&b).map(|(a, b)| a - b).collect();
        assert!(norm(&r) < 8.0 * n as f64 * f64::EPSILON * norm(&b));
        let g = gmres(|v| matvec(&a, v), &b, &GmresOptions::default()).unwrap();
        assert!(g.residual <= 1e-12);
        let diff: Vec<f64> = g.x.iter().zip(&x).map(|(a, b)| a - b).collect();
        assert!(norm(&diff) < 1e-11 * norm(&x));
    }

    #[test]
    fn gmres_reports_non_convergence_with_its_residual() {
        let a = test_matrix(50);
        let b = vec![1.0; 50];
        let opts = GmresOptions {
            tolerance: 1e-14,
            restart: 2,
            max_iterations: 3,
        };
        match gmres(|v| matvec(&a, v), &b, &opts) {
            Err(BemError::NotConverged { residual, .. }) => assert!(residual > 1e-14),
            other => panic!("expected NotConverged, got {other:?}"),
        }
    }
}
