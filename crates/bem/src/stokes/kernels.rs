//! The Stokes kernels as [`Kernel`]s with 3x3 tensor values (row-major, `[i * 3 + j]`).
//!
//! With `r = x - y` (target minus source) and the source normal `n = n_y` pointing into the fluid:
//! - [`Stokeslet`]: `G_ij / (8 pi) = (delta_ij / |r| + r_i r_j / |r|^3) / (8 pi)`;
//! - [`Stresslet`]: `T_ijk n_k / (8 pi) = -(3 / (4 pi)) r_i r_j (r . n) / |r|^5`, the double-layer kernel;
//! - [`StokesPair`]: both at once (`[G (9), T n (9)]`, one geometry evaluation for both operators).
//!
//! Both are `O(1/|r|)` at `r -> 0` on a smooth surface (`r . n_y = O(|r|^2)`), so the weakly singular
//! rules of [`crate::integrate`] apply. The viscosity is not in the kernels: the single layer of a
//! traction `f` is `(1/mu)` times the Stokeslet integral.
//!
//! Identities (tested): `(1/8pi) int_S T_ijk n_k dS_y = delta_ij` for `x` inside, `delta_ij / 2` at a
//! smooth point of `S`, `0` outside; `int_S G_ij n_j dS_y = 0` on and outside `S`; on the unit sphere
//! `(1/8pi) int_S G dS = (2/3) I` on `S`.
//!
//! Tested by: this module's test (`stresslet_is_the_stress_of_the_stokeslet_flow`); the identities:
//! `crates/bem/src/stokes/tests.rs` (`double_layer_of_a_constant_and_single_layer_of_the_normal`,
//! `single_layer_of_a_constant_on_the_sphere`).

use crate::kernel::{Kernel, Source, Target};
use std::f64::consts::PI;

/// `G_ij / (8 pi)`, the Stokeslet (row-major 3x3).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stokeslet;

/// `T_ijk n_k(y) / (8 pi)`, the stresslet contracted with the source normal (row-major 3x3).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stresslet;

/// `[G_ij / (8 pi); T_ijk n_k / (8 pi)]`: Stokeslet then stresslet, 18 values.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StokesPair;

/// [`StokesPair`] plus the double layer of the three unit rotations about `x0` evaluated at the source
/// point: `[G (9); T n (9); (T n) (e_l x (y - x0)) for l = 0, 1, 2 (3 x 3)]`, 27 values. Summed over an
/// element's shape functions the last block is the double layer of the exact rotation field (not of its
/// interpolant), which the rigid-mode right-hand sides use on exact (non-polynomial) geometries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StokesPairRotations {
    /// Centre of the rotations.
    pub x0: nalgebra::Vector3<f64>,
}

const INV_8PI: f64 = 1.0 / (8.0 * PI);
const THREE_OVER_4PI: f64 = 3.0 / (4.0 * PI);

#[inline]
fn stokeslet(r: &[f64; 3], ir: f64) -> [f64; 9] {
    let ir3 = ir * ir * ir;
    let mut g = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            let d = if i == j { ir } else { 0.0 };
            g[i * 3 + j] = INV_8PI * (d + r[i] * r[j] * ir3);
        }
    }
    g
}

#[inline]
fn stresslet(r: &[f64; 3], ir: f64, rn: f64) -> [f64; 9] {
    let ir2 = ir * ir;
    let c = -THREE_OVER_4PI * rn * ir2 * ir2 * ir;
    let mut t = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            t[i * 3 + j] = c * r[i] * r[j];
        }
    }
    t
}

#[inline]
fn geometry(t: &Target, s: &Source) -> ([f64; 3], f64, f64) {
    let d = t.x - s.y;
    let ir = 1.0 / d.norm();
    ([d.x, d.y, d.z], ir, d.dot(&s.n))
}

impl Kernel for Stokeslet {
    type Value = [f64; 9];
    #[inline]
    fn eval(&self, t: &Target, s: &Source) -> [f64; 9] {
        let (r, ir, _) = geometry(t, s);
        stokeslet(&r, ir)
    }
}

impl Kernel for Stresslet {
    type Value = [f64; 9];
    #[inline]
    fn eval(&self, t: &Target, s: &Source) -> [f64; 9] {
        let (r, ir, rn) = geometry(t, s);
        stresslet(&r, ir, rn)
    }
}

impl Kernel for StokesPair {
    type Value = [f64; 18];
    #[inline]
    fn eval(&self, t: &Target, s: &Source) -> [f64; 18] {
        let (r, ir, rn) = geometry(t, s);
        let g = stokeslet(&r, ir);
        let d = stresslet(&r, ir, rn);
        let mut out = [0.0; 18];
        out[..9].copy_from_slice(&g);
        out[9..].copy_from_slice(&d);
        out
    }
}

impl Kernel for StokesPairRotations {
    type Value = [f64; 27];
    #[inline]
    fn eval(&self, t: &Target, s: &Source) -> [f64; 27] {
        let (r, ir, rn) = geometry(t, s);
        let g = stokeslet(&r, ir);
        let d = stresslet(&r, ir, rn);
        let mut out = [0.0; 27];
        out[..9].copy_from_slice(&g);
        out[9..18].copy_from_slice(&d);
        let y = s.y - self.x0;
        // e_l x y for l = x, y, z.
        let rot = [[0.0, -y.z, y.y], [y.z, 0.0, -y.x], [-y.y, y.x, 0.0]];
        for (l, e) in rot.iter().enumerate() {
            for i in 0..3 {
                out[18 + 3 * l + i] = d[i * 3] * e[0] + d[i * 3 + 1] * e[1] + d[i * 3 + 2] * e[2];
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    /// The stress of the Stokeslet flow, by central differences of `u = G g / (8 pi mu)` and the
    /// pressure `p = r . g / (4 pi |r|^3)`, equals `T(r) g / (8 pi)`: the kernel's sign convention.
    #[test]
    fn stresslet_is_the_stress_of_the_stokeslet_flow() {
        let y = Vector3::new(0.1, -0.3, 0.2);
        let x = Vector3::new(0.7, 0.4, -0.5);
        let g = Vector3::new(0.3, -1.1, 0.6);
        let vel = |p: Vector3<f64>| {
            let t = Target {
                x: p,
                n: Vector3::zeros(),
            };
            let s = Source {
                y,
                n: Vector3::zeros(),
            };
            let m = Stokeslet.eval(&t, &s);
            Vector3::new(
                m[0] * g.x + m[1] * g.y + m[2] * g.z,
                m[3] * g.x + m[4] * g.y + m[5] * g.z,
                m[6] * g.x + m[7] * g.y + m[8] * g.z,
            )
        };
        let r = x - y;
        let p = r.dot(&g) / (4.0 * PI * r.norm().powi(3));
        let h = 1e-5;
        let mut grad = [[0.0; 3]; 3]; // grad[i][k] = du_i / dx_k
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let du = (vel(x + e) - vel(x - e)) / (2.0 * h);
            for i in 0..3 {
                grad[i][k] = du[i];
            }
        }
        for nvec in [Vector3::x(), Vector3::new(0.6, 0.0, 0.8), Vector3::z()] {
            let t = Target {
                x,
                n: Vector3::zeros(),
            };
            let s = Source { y, n: nvec };
            // (T_ijk n_k / 8pi) g_j versus sigma_ik n_k with mu = 1.
            let tn = Stresslet.eval(&t, &s);
            for i in 0..3 {
                let mut want = -p * nvec[i];
                for k in 0..3 {
                    want += (grad[i][k] + grad[k][i]) * nvec[k];
                }
                let got: f64 = (0..3).map(|j| tn[i * 3 + j] * g[j]).sum();
                assert!((got - want).abs() < 1e-8, "{i}: {got} vs {want}");
            }
        }
        let pair = StokesPair.eval(
            &Target {
                x,
                n: Vector3::zeros(),
            },
            &Source { y, n: Vector3::z() },
        );
        let t = Target {
            x,
            n: Vector3::zeros(),
        };
        let s = Source { y, n: Vector3::z() };
        assert_eq!(&pair[..9], &Stokeslet.eval(&t, &s)[..]);
        assert_eq!(&pair[9..], &Stresslet.eval(&t, &s)[..]);
    }
}
