//! Adaptive cross approximation with partial pivoting, and recompression.
//!
//! ACA (Bebendorf, Numer. Math. 86, 2000; Bebendorf and Rjasanow, Computing 70, 2003) builds
//! `B ~ S_k = sum_l u_l v_l^T` from `k` rows and `k` columns of `B` only: at step `l` the residual
//! row `r = B[i_l, :] - S_{l-1}[i_l, :]` gives the pivot column `j_l = argmax |r_j|`,
//! `v_l = r / r[j_l]`, `u_l = B[:, j_l] - S_{l-1}[:, j_l]`, and the next pivot row is
//! `argmax |u_l[i]|` over unused rows. A row whose residual vanishes is skipped for the next unused
//! row (the ACA+ safeguard against a zero pivot). It stops when
//!
//!   `|u_l| |v_l| <= tol |S_l|_F`,
//!
//! with `|S_l|_F` updated in `O(k (m + n))` per step; a second check on the next pivot's full residual
//! row and column guards against a premature stop. The cost is `O(k (m + n))` entries and
//! `O(k^2 (m + n))` operations. Recompression: thin QR factors `U = Q_u R_u`, `V = Q_v R_v`
//! (faer), the SVD of the `k x k` core `R_u R_v^T = X Sigma Y^T`, and the smallest rank `r` with
//! `sum_{l > r} sigma_l^2 <= (tol sum_l sigma_l)^2`... in Frobenius form,
//! `sqrt(sum_{l>r} sigma_l^2) <= tol |Sigma|_F`: the block error grows by at most `tol |B|_F`.
//!
//! Tested by: this module's tests (`aca_reaches_its_tolerance_on_a_separated_kernel_block`,
//! `aca_is_exact_on_a_matrix_of_known_rank_and_gives_up_on_a_full_rank_one`).

use faer::Mat;

/// A low-rank block `B ~ U V^T` (`U` is `m x k`, `V` is `n x k`).
#[derive(Debug, Clone)]
pub struct LowRank {
    /// Left factor.
    pub u: Mat<f64>,
    /// Right factor.
    pub v: Mat<f64>,
}

impl LowRank {
    /// The rank `k`.
    pub fn rank(&self) -> usize {
        self.u.ncols()
    }
    /// Stored numbers `k (m + n)`.
    pub fn len(&self) -> usize {
        self.u.ncols() * (self.u.nrows() + self.v.nrows())
    }
    /// Whether the rank is zero (a zero block).
    pub fn is_empty(&self) -> bool {
        self.u.ncols() == 0
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn argmax_unused(v: &[f64], used: &[bool]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, (&x, &u)) in v.iter().zip(used).enumerate() {
        if !u && best.is_none_or(|(_, b)| x.abs() > b) {
            best = Some((i, x.abs()));
        }
    }
    best.map(|(i, _)| i)
}

/// ACA of the `m x n` block with entries `entry(i, j)` to relative tolerance `tol`, or `None` when
/// the rank would make the factors larger than the dense block (`k (m + n) >= m n`).
pub fn aca(m: usize, n: usize, entry: &dyn Fn(usize, usize) -> f64, tol: f64) -> Option<LowRank> {
    let max_rank = (m * n) / (m + n).max(1);
    let mut us: Vec<Vec<f64>> = Vec::new();
    let mut vs: Vec<Vec<f64>> = Vec::new();
    let mut used_rows = vec![false; m];
    let mut used_cols = vec![false; n];
    let mut norm2 = 0.0f64;
    let mut pivot_row = Some(0usize);
    let residual_row = |i: usize, us: &[Vec<f64>], vs: &[Vec<f64>]| -> Vec<f64> {
        let mut r: Vec<f64> = (0..n).map(|j| entry(i, j)).collect();
        for (u, v) in us.iter().zip(vs) {
            let a = u[i];
            for (rj, vj) in r.iter_mut().zip(v) {
                *rj -= a * vj;
            }
        }
        r
    };
    let residual_col = |j: usize, us: &[Vec<f64>], vs: &[Vec<f64>]| -> Vec<f64> {
        let mut c: Vec<f64> = (0..m).map(|i| entry(i, j)).collect();
        for (u, v) in us.iter().zip(vs) {
            let b = v[j];
            for (ci, ui) in c.iter_mut().zip(u) {
                *ci -= b * ui;
            }
        }
        c
    };
    while let Some(i) = pivot_row {
        used_rows[i] = true;
        let r = residual_row(i, &us, &vs);
        let Some(j) = argmax_unused(&r, &used_cols) else {
            break;
        };
        if r[j] == 0.0 || r[j].abs() <= 1e-300 {
            // A vanishing residual row: try the next unused row.
            pivot_row = used_rows.iter().position(|&u| !u);
            continue;
        }
        if us.len() >= max_rank {
            return None;
        }
        used_cols[j] = true;
        let v: Vec<f64> = r.iter().map(|x| x / r[j]).collect();
        let u = residual_col(j, &us, &vs);
        let (un2, vn2) = (dot(&u, &u), dot(&v, &v));
        let mut cross = 0.0;
        for (ul, vl) in us.iter().zip(&vs) {
            cross += dot(ul, &u) * dot(vl, &v);
        }
        norm2 = (norm2 + un2 * vn2 + 2.0 * cross).max(0.0);
        let step = (un2 * vn2).sqrt();
        us.push(u);
        vs.push(v);
        let next = argmax_unused(us.last().map_or(&[][..], |u| u), &used_rows);
        if step <= tol * norm2.sqrt() {
            // The stopping test holds on the last cross; confirm it on the next pivot row's full
            // residual (one extra row, the ACA+ reference check).
            match next {
                Some(i2) => {
                    let r2 = residual_row(i2, &us, &vs);
                    if dot(&r2, &r2).sqrt() * (m as f64).sqrt() <= tol * norm2.sqrt() {
                        break;
                    }
                }
                None => break,
            }
        }
        pivot_row = next;
    }
    let k = us.len();
    let u = Mat::from_fn(m, k, |i, l| us[l][i]);
    let v = Mat::from_fn(n, k, |j, l| vs[l][j]);
    Some(recompress(LowRank { u, v }, tol))
}

/// Recompress `U V^T` to the smallest rank within `tol |U V^T|_F` (see the module doc).
pub fn recompress(lr: LowRank, tol: f64) -> LowRank {
    let k = lr.rank();
    if k == 0 || k > lr.u.nrows() || k > lr.v.nrows() {
        return lr;
    }
    let qu = lr.u.qr();
    let qv = lr.v.qr();
    let ru = qu.thin_R();
    let rv = qv.thin_R();
    let core = ru * rv.transpose();
    let Ok(svd) = core.svd() else {
        return lr;
    };
    let s = svd.S().column_vector();
    let total: f64 = (0..k).map(|l| s[l] * s[l]).sum();
    let mut tail = 0.0;
    let mut r = k;
    while r > 0 && tail + s[r - 1] * s[r - 1] <= tol * tol * total {
        tail += s[r - 1] * s[r - 1];
        r -= 1;
    }
    let q_u = qu.compute_thin_Q();
    let q_v = qv.compute_thin_Q();
    let xs = Mat::from_fn(k, r, |a, l| svd.U()[(a, l)] * s[l]);
    let ys = Mat::from_fn(k, r, |a, l| svd.V()[(a, l)]);
    LowRank {
        u: &q_u * &xs,
        v: &q_v * &ys,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn frobenius_error(
        m: usize,
        n: usize,
        f: &dyn Fn(usize, usize) -> f64,
        lr: &LowRank,
    ) -> (f64, f64) {
        let approx = &lr.u * lr.v.transpose();
        let (mut e, mut b) = (0.0, 0.0);
        for i in 0..m {
            for j in 0..n {
                e += (f(i, j) - approx[(i, j)]).powi(2);
                b += f(i, j).powi(2);
            }
        }
        (e.sqrt(), b.sqrt())
    }

    #[test]
    fn aca_reaches_its_tolerance_on_a_separated_kernel_block() {
        // Two random point clouds in unit boxes 3 apart (eta = diam / dist ~ 0.6): 1 / |x - y| and the
        // double-layer kernel (x - y).n / |x - y|^3.
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let mut cloud = |shift: f64, k: usize| -> Vec<Vector3<f64>> {
            (0..k)
                .map(|_| {
                    Vector3::new(
                        shift + rng.random_range(0.0..1.0),
                        rng.random_range(0.0..1.0),
                        rng.random_range(0.0..1.0),
                    )
                })
                .collect()
        };
        let (x, y) = (cloud(0.0, 150), cloud(3.0, 230));
        let nrm = Vector3::new(0.3, -0.5, 0.8).normalize();
        let single = |i: usize, j: usize| 1.0 / (x[i] - y[j]).norm();
        let double = |i: usize, j: usize| {
            let d = x[i] - y[j];
            d.dot(&nrm) / d.norm().powi(3)
        };
        for tol in [1e-4, 1e-8, 1e-12] {
            for f in [&single as &dyn Fn(usize, usize) -> f64, &double] {
                let lr = aca(150, 230, f, tol).unwrap();
                let (e, b) = frobenius_error(150, 230, f, &lr);
                assert!(
                    e <= 3.0 * tol * b,
                    "tol {tol}: error {e:e} of {b:e}, rank {}",
                    lr.rank()
                );
                // Measured ranks 8-11, 27-36, 60-72: the rank grows like log(1 / tol).
                assert!(
                    lr.rank() < 7 * (-tol.log10()) as usize,
                    "rank {}",
                    lr.rank()
                );
            }
        }
    }

    #[test]
    fn aca_is_exact_on_a_matrix_of_known_rank_and_gives_up_on_a_full_rank_one() {
        let f = |i: usize, j: usize| {
            let (a, b) = (i as f64, j as f64);
            1.0 + a * b + (a * 0.1).sin() * (b * 0.2).cos()
        };
        let lr = aca(40, 50, &f, 1e-12).unwrap();
        assert_eq!(lr.rank(), 3);
        let (e, b) = frobenius_error(40, 50, &f, &lr);
        assert!(e <= 1e-13 * b);
        let id = |i: usize, j: usize| if i == j { 1.0 } else { 0.0 };
        assert!(aca(30, 30, &id, 1e-8).is_none());
        let zero = |_: usize, _: usize| 0.0;
        assert_eq!(aca(10, 12, &zero, 1e-8).unwrap().rank(), 0);
    }
}
