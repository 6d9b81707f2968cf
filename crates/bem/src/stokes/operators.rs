//! Dense collocation assembly of the Stokes single- and double-layer operators (3N x 3N), parallel
//! over collocation nodes (rayon).
//!
//! Unknown layout: component `c` of node `j` is index `3 j + c`. Row `3 i + a` holds
//! `G[(3i+a, 3j+b)] = (1/8pi) int_S G_ab(x_i - y) phi_j(y) dS_y` and
//! `D[(3i+a, 3j+b)] = (1/8pi) int_S T_abk(x_i - y) n_k(y) phi_j(y) dS_y`, assembled element by element
//! with [`StokesPair`] (the singular rule on the elements containing `x_i`, the regular / near /
//! near-singular rules on all others), the same rules as the Laplace operators ([`crate::assembly`]).
//!
//! The boundary operator of the BIE `u + (1/8pi) int T (u(y) - u(x)) n dS = -(V f)` is
//! `L = D + blockdiag(I - sum_j D_ij)` ([`double_layer_operator`]): the free term comes from the
//! assembled 3x3 block row sums, so `L e = e` holds for every constant `e` exactly and for rotations to
//! quadrature accuracy.
//!
//! Tested by: `crates/bem/src/stokes/tests.rs`
//! (`double_layer_of_a_constant_and_single_layer_of_the_normal`: `L e = e` and the row sums;
//! `rigid_sphere_drag_traction_torque`).

use super::kernels::{StokesPair, StokesPairRotations};
use crate::element::Surface;
use crate::integrate::{element_moments, NodeSingularRules, QuadratureOptions, TargetLocation};
use crate::kernel::Kernel;
use crate::kernel::Target;
use crate::space::BoundarySpace;
use faer::Mat;
use nalgebra::Vector3;
use rayon::prelude::*;

/// The two assembled Stokes operators of one mesh.
#[derive(Debug, Clone)]
pub struct StokesOperators {
    /// `(1/8pi) int G phi_j`, 3N x 3N.
    pub single: Mat<f64>,
    /// `(1/8pi) int T n phi_j`, 3N x 3N.
    pub double: Mat<f64>,
    /// Per node `i` and rotation `l`: `(1/8pi) int T(x_i - y) n (e_l x (y - x0)) dS_y`, the double layer
    /// of the exact unit rotation (row-sum form of the right-hand side: [`rigid_rhs`]).
    pub rotations: Vec<[Vector3<f64>; 3]>,
}

/// Assemble both operators on `space` (rotations about `x0`); `quadrature` overrides the regime ratios of
/// the space's options.
pub fn assemble_stokes(
    space: &BoundarySpace,
    x0: &Vector3<f64>,
    quadrature: Option<&QuadratureOptions>,
) -> StokesOperators {
    // The exact-rotation block is needed only where the geometry is not the polynomial interpolant
    // (there the interpolant of a rotation is exact and `L e` is the same).
    let exact = space
        .prepared()
        .iter()
        .any(|p| p.geom.surface != Surface::Interpolated);
    if exact {
        assemble_with(space, &StokesPairRotations { x0: *x0 }, quadrature)
    } else {
        let mut ops = assemble_with(space, &StokesPair, quadrature);
        // Interpolated geometry: the rotation's double layer is the operator applied to its nodal values.
        for (i, rot) in ops.rotations.iter_mut().enumerate() {
            for (l, r) in rot.iter_mut().enumerate() {
                let mut e = Vector3::zeros();
                e[l] = 1.0;
                for (j, p) in space.nodes().iter().enumerate() {
                    let ex = e.cross(&(p.coords - x0));
                    for a in 0..3 {
                        for b in 0..3 {
                            r[a] += ops.double[(3 * i + a, 3 * j + b)] * ex[b];
                        }
                    }
                }
            }
        }
        ops
    }
}

fn assemble_with<K: Kernel<Value = [f64; V]>, const V: usize>(
    space: &BoundarySpace,
    kernel: &K,
    quadrature: Option<&QuadratureOptions>,
) -> StokesOperators {
    let quad = quadrature.unwrap_or(space.quadrature());
    let n = space.n_dofs();
    let m = 3 * n;
    let nb = space.order().nodes();
    let rules = NodeSingularRules::new(space.order(), space.quadrature());
    // Row-major buffers: three rows (one node) per chunk.
    let mut g = vec![0.0; m * m];
    let mut d = vec![0.0; m * m];
    let mut rotations = vec![[Vector3::zeros(); 3]; n];
    g.par_chunks_mut(3 * m)
        .zip(d.par_chunks_mut(3 * m))
        .zip(rotations.par_iter_mut())
        .enumerate()
        .for_each(|(i, ((grow, drow), rot))| {
            let target = Target {
                x: space.nodes()[i].coords,
                n: space.node_normals()[i],
            };
            let inc = &space.incidence()[i];
            for (e, elem) in space.prepared().iter().enumerate() {
                let mom = match inc.iter().find(|(ei, _)| *ei == e) {
                    Some(&(_, a)) => rules.moments(kernel, &target, elem, a),
                    None => element_moments(kernel, &target, elem, TargetLocation::Off, quad),
                };
                let dofs = &space.elements()[e];
                for b in 0..nb {
                    if V >= 27 {
                        for (l, r) in rot.iter_mut().enumerate() {
                            for c in 0..3 {
                                r[c] += mom[b][18 + 3 * l + c];
                            }
                        }
                    }
                    let col = 3 * dofs[b];
                    for r in 0..3 {
                        for c in 0..3 {
                            grow[r * m + col + c] += mom[b][r * 3 + c];
                            drow[r * m + col + c] += mom[b][9 + r * 3 + c];
                        }
                    }
                }
            }
        });
    StokesOperators {
        single: Mat::from_fn(m, m, |i, j| g[i * m + j]),
        double: Mat::from_fn(m, m, |i, j| d[i * m + j]),
        rotations,
    }
}

/// The six rigid-mode right-hand sides `L e^(k)` (3N x 6) in the row-sum form
/// `e(x_i) + (1/8pi) int T (e(y) - e(x_i)) n dS`, with the exact rotation field in the integral:
/// `(L e)_i = e(x_i) + rot_i - S_i e(x_i)`, `S_i = sum_j D_ij` (translations: exactly `e`).
pub fn rigid_rhs(
    space: &BoundarySpace,
    double: &Mat<f64>,
    rotations: &[[Vector3<f64>; 3]],
    x0: &Vector3<f64>,
) -> Mat<f64> {
    let n = space.n_dofs();
    let mut out = Mat::zeros(3 * n, 6);
    for i in 0..n {
        let mut s = [[0.0; 3]; 3];
        for j in 0..n {
            for (a, row) in s.iter_mut().enumerate() {
                for (b, v) in row.iter_mut().enumerate() {
                    *v += double[(3 * i + a, 3 * j + b)];
                }
            }
        }
        let x = space.nodes()[i].coords - x0;
        for c in 0..3 {
            out[(3 * i + c, c)] = 1.0;
        }
        for l in 0..3 {
            let mut e = Vector3::zeros();
            e[l] = 1.0;
            let ex = e.cross(&x);
            for a in 0..3 {
                let se: f64 = (0..3).map(|b| s[a][b] * ex[b]).sum();
                out[(3 * i + a, 3 + l)] = ex[a] + rotations[i][l][a] - se;
            }
        }
    }
    out
}

/// `L = D + blockdiag(I - sum_j D_ij)` in place of `D` (see the module doc).
pub fn double_layer_operator(mut double: Mat<f64>) -> Mat<f64> {
    let m = double.nrows();
    let n = m / 3;
    for i in 0..n {
        let mut sum = [[0.0; 3]; 3];
        for j in 0..n {
            for (a, row) in sum.iter_mut().enumerate() {
                for (b, s) in row.iter_mut().enumerate() {
                    *s += double[(3 * i + a, 3 * j + b)];
                }
            }
        }
        for (a, row) in sum.iter().enumerate() {
            for (b, s) in row.iter().enumerate() {
                let id = if a == b { 1.0 } else { 0.0 };
                double[(3 * i + a, 3 * i + b)] += id - s;
            }
        }
    }
    double
}
