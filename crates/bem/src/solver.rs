//! Linear solvers: dense LU (faer, partial pivoting), factored once and reused for every right-hand
//! side, and restarted GMRES with the final relative residual reported (non-convergence is an error).
//!
//! Operators are seen through [`LinearOperator`] (`y = A x` for one vector or a block of columns, and
//! the dimensions): the dense matrix implements it, and so does the hierarchical matrix of
//! [`crate::hmatrix`]. [`gmres_operator`] runs GMRES on any operator with an optional preconditioner
//! `M ~ A^-1`, also a [`LinearOperator`], applied on the right: GMRES minimises `|b - A M z|` over the
//! Krylov space of `A M` and returns `x = M z`, so the reported residual is that of the original system.
//!
//! GMRES(m): Arnoldi with modified Gram-Schmidt and Givens rotations (Saad and Schultz 1986); the
//! residual `|b - A x| / |b|` is recomputed explicitly at every restart and at the end.
//!
//! Tested by: this module's tests (`lu_and_gmres_agree_with_the_residual_bound`,
//! `gmres_reports_non_convergence_with_its_residual`,
//! `preconditioned_gmres_on_the_operator_trait_matches_lu_in_fewer_iterations`,
//! `the_dense_block_apply_equals_column_by_column`,
//! `gmres_operator_refuses_a_right_hand_side_of_the_wrong_length`).

use crate::error::BemError;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Accum, Mat, MatMut, MatRef, Par};

/// A linear map `A: R^ncols -> R^nrows`, applied to a vector or to a block of vectors.
///
/// Implementations may assume the lengths are right (`x.len() == ncols()`, `y.len() == nrows()`);
/// the checked entry points ([`apply_checked`], [`gmres_operator`]) verify them first.
pub trait LinearOperator: Sync {
    /// Rows of `A` (length of `y`).
    fn nrows(&self) -> usize;
    /// Columns of `A` (length of `x`).
    fn ncols(&self) -> usize;
    /// `y = A x` (`y` overwritten).
    fn apply(&self, x: &[f64], y: &mut [f64]);
    /// `Y = A X` for the columns of `x` (`y` overwritten); column by column unless overridden.
    fn apply_block(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let mut xc = vec![0.0; self.ncols()];
        let mut yc = vec![0.0; self.nrows()];
        for j in 0..x.ncols() {
            for (i, v) in xc.iter_mut().enumerate() {
                *v = x[(i, j)];
            }
            self.apply(&xc, &mut yc);
            for (i, v) in yc.iter().enumerate() {
                y[(i, j)] = *v;
            }
        }
    }
}

/// `A x` with the length of `x` checked.
pub fn apply_checked(op: &dyn LinearOperator, x: &[f64]) -> Result<Vec<f64>, BemError> {
    if x.len() != op.ncols() {
        return Err(BemError::Length {
            what: "operator argument",
            expected: op.ncols(),
            actual: x.len(),
        });
    }
    let mut y = vec![0.0; op.nrows()];
    op.apply(x, &mut y);
    Ok(y)
}

/// The dense matrix as an operator (faer's parallel matrix products).
impl LinearOperator for Mat<f64> {
    fn nrows(&self) -> usize {
        Mat::nrows(self)
    }
    fn ncols(&self) -> usize {
        Mat::ncols(self)
    }
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let xm = MatRef::from_column_major_slice(x, x.len(), 1);
        let ym = MatMut::from_column_major_slice_mut(y, Mat::nrows(self), 1);
        faer::linalg::matmul::matmul(ym, Accum::Replace, self, xm, 1.0, Par::rayon(0));
    }
    fn apply_block(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>) {
        faer::linalg::matmul::matmul(y, Accum::Replace, self, x, 1.0, Par::rayon(0));
    }
}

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
    gmres_core(&apply, None, b, opts)
}

/// Solve `A x = b` by restarted GMRES on the operator `a`, with the optional right preconditioner
/// `m ~ A^-1` (see the module doc). The residual reported is `|b - A x| / |b|`.
pub fn gmres_operator(
    a: &dyn LinearOperator,
    preconditioner: Option<&dyn LinearOperator>,
    b: &[f64],
    opts: &GmresOptions,
) -> Result<GmresSolution, BemError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(BemError::Length {
            what: "operator columns",
            expected: n,
            actual: a.ncols(),
        });
    }
    if b.len() != n {
        return Err(BemError::Length {
            what: "right-hand side",
            expected: n,
            actual: b.len(),
        });
    }
    if let Some(m) = preconditioner {
        for (what, len) in [
            ("preconditioner rows", m.nrows()),
            ("preconditioner columns", m.ncols()),
        ] {
            if len != n {
                return Err(BemError::Length {
                    what,
                    expected: n,
                    actual: len,
                });
            }
        }
    }
    if let Some(index) = b.iter().position(|v| !v.is_finite()) {
        return Err(BemError::NonFinite {
            what: "right-hand side",
            index,
            value: b[index],
        });
    }
    let apply = |x: &[f64]| {
        let mut y = vec![0.0; n];
        a.apply(x, &mut y);
        y
    };
    let precondition = preconditioner.map(|m| {
        move |x: &[f64]| {
            let mut y = vec![0.0; n];
            m.apply(x, &mut y);
            y
        }
    });
    gmres_core(
        &apply,
        precondition
            .as_ref()
            .map(|p| p as &dyn Fn(&[f64]) -> Vec<f64>),
        b,
        opts,
    )
}

/// A vector map `x -> A x`.
type VectorMap<'a> = &'a dyn Fn(&[f64]) -> Vec<f64>;

/// Right-preconditioned restarted GMRES: minimise `|b - A (x0 + M z)|` over each cycle's Krylov space.
fn gmres_core(
    apply: VectorMap<'_>,
    precondition: Option<VectorMap<'_>>,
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
            let mut w = match precondition {
                Some(p) => apply(&p(&v[k])),
                None => apply(&v[k]),
            };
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
        let mut dz = vec![0.0; n];
        for (j, yj) in y.iter().enumerate() {
            for (zi, vi) in dz.iter_mut().zip(&v[j]) {
                *zi += yj * vi;
            }
        }
        let dx = match precondition {
            Some(p) => p(&dz),
            None => dz,
        };
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += di;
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

    /// Jacobi (the inverse diagonal) as an operator, for the preconditioner hook.
    struct InverseDiagonal(Vec<f64>);
    impl LinearOperator for InverseDiagonal {
        fn nrows(&self) -> usize {
            self.0.len()
        }
        fn ncols(&self) -> usize {
            self.0.len()
        }
        fn apply(&self, x: &[f64], y: &mut [f64]) {
            for ((yi, xi), di) in y.iter_mut().zip(x).zip(&self.0) {
                *yi = xi / di;
            }
        }
    }

    #[test]
    fn preconditioned_gmres_on_the_operator_trait_matches_lu_in_fewer_iterations() {
        // A badly scaled diagonal (1 to 1e4) with a small smooth coupling: Jacobi removes the scaling.
        let n = 120;
        let a = Mat::from_fn(n, n, |i, j| {
            let d = 10f64.powf(4.0 * i as f64 / n as f64);
            if i == j {
                d
            } else {
                0.2 * d / (1.0 + (i as f64 - j as f64).powi(2))
            }
        });
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.71).cos()).collect();
        let x = DenseLu::new(&a).unwrap().solve(&b).unwrap();
        let opts = GmresOptions {
            tolerance: 1e-12,
            restart: 200,
            max_iterations: 400,
        };
        let plain = gmres_operator(&a, None, &b, &opts).unwrap();
        let jacobi = InverseDiagonal((0..n).map(|i| a[(i, i)]).collect());
        let pre = gmres_operator(&a, Some(&jacobi), &b, &opts).unwrap();
        for s in [&plain, &pre] {
            let r: Vec<f64> = matvec(&a, &s.x)
                .iter()
                .zip(&b)
                .map(|(a, b)| a - b)
                .collect();
            assert!(norm(&r) <= 1e-12 * norm(&b) * 1.0001, "{}", s.residual);
            let diff: Vec<f64> = s.x.iter().zip(&x).map(|(a, b)| a - b).collect();
            // Condition number about 1e4: the solution error is at most cond * residual.
            assert!(norm(&diff) < 1e-8 * norm(&x));
        }
        assert!(
            pre.iterations * 2 < plain.iterations,
            "{} vs {}",
            pre.iterations,
            plain.iterations
        );
    }

    #[test]
    fn the_dense_block_apply_equals_column_by_column() {
        let a = test_matrix(37);
        let x = Mat::from_fn(37, 3, |i, j| ((i * 7 + j * 3) as f64).sin());
        let mut y = Mat::zeros(37, 3);
        a.apply_block(x.as_ref(), y.as_mut());
        for j in 0..3 {
            let xc: Vec<f64> = (0..37).map(|i| x[(i, j)]).collect();
            let yc = apply_checked(&a, &xc).unwrap();
            for i in 0..37 {
                assert!((y[(i, j)] - yc[i]).abs() < 1e-14 * (1.0 + yc[i].abs()));
            }
        }
        assert!(apply_checked(&a, &[1.0; 5]).is_err());
    }

    #[test]
    fn gmres_operator_refuses_a_right_hand_side_of_the_wrong_length() {
        let a = test_matrix(10);
        match gmres_operator(&a, None, &[1.0; 9], &GmresOptions::default()) {
            Err(BemError::Length {
                expected: 10,
                actual: 9,
                ..
            }) => {}
            other => panic!("expected a length error, got {other:?}"),
        }
        let mut b = vec![1.0; 10];
        b[3] = f64::NAN;
        assert!(matches!(
            gmres_operator(&a, None, &b, &GmresOptions::default()),
            Err(BemError::NonFinite { index: 3, .. })
        ));
    }
}
