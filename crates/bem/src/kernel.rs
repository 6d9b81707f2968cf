//! Integral kernels: the [`Kernel`] trait and the Laplace kernels.
//!
//! A kernel maps a target (point `x`, unit normal `n_x`, zero off the surface) and a source (point `y`,
//! unit outward normal `n_y`) to a value of type [`Kernel::Value`]: `f64` for a scalar kernel, `[f64; N]`
//! for several kernels evaluated together (the Laplace pair below), `[f64; 9]` for a row-major 3x3 tensor
//! (Stokeslet, stresslet). The quadrature ([`crate::integrate`]) and the dense assembly
//! ([`crate::assembly`]) only need [`KernelValue`]'s linear operations, so they serve every kernel whose
//! singularity is at most `O(1/r)` on a smooth surface.
//!
//! Laplace (normals point OUT of the body, into the fluid):
//! - `G(x, y) = 1 / (4 pi |x - y|)`,
//! - `dG/dn_y(x, y) = (x - y) . n_y / (4 pi |x - y|^3)`.
//!
//! With this sign the double layer of the constant 1, `K1(x) = int_S dG/dn_y dS_y`, is `-1` inside the
//! body, `0` outside, and `-1/2` at a smooth point of `S` (Gauss's solid-angle identity; tested). On the
//! unit sphere `(x - y) . n_y = -|x - y|^2 / 2`, so `dG/dn_y = -G/2` there and `K = -V/2` exactly.
//!
//! Tested by: this module's tests (`pair_equals_the_two_scalar_kernels_and_dg_is_a_derivative`); `K1 =
//! -1/2` and `K = -V/2` on the sphere: `crates/bem/tests/bem/exact.rs`, `crates/bem/src/assembly.rs`
//! tests.

use nalgebra::Vector3;
use std::f64::consts::PI;

/// The linear structure quadrature needs from a kernel value.
pub trait KernelValue: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// Number of scalar components (1 for `f64`, `N` for `[f64; N]`).
    const LEN: usize;
    /// The zero value.
    fn zero() -> Self;
    /// `self += w * other`.
    fn add_scaled(&mut self, other: &Self, w: f64);
    /// Scalar component `i < LEN`.
    fn component(&self, i: usize) -> f64;
}

impl KernelValue for f64 {
    const LEN: usize = 1;
    fn zero() -> Self {
        0.0
    }
    fn add_scaled(&mut self, other: &Self, w: f64) {
        *self += w * other;
    }
    fn component(&self, _i: usize) -> f64 {
        *self
    }
}

impl<const N: usize> KernelValue for [f64; N] {
    const LEN: usize = N;
    fn zero() -> Self {
        [0.0; N]
    }
    fn add_scaled(&mut self, other: &Self, w: f64) {
        for (a, b) in self.iter_mut().zip(other) {
            *a += w * b;
        }
    }
    fn component(&self, i: usize) -> f64 {
        self[i]
    }
}

/// A point where a boundary integral is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Position.
    pub x: Vector3<f64>,
    /// Unit normal (outward) when the target is on the surface; zero otherwise.
    pub n: Vector3<f64>,
}

/// A source (quadrature) point on the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    /// Position.
    pub y: Vector3<f64>,
    /// Unit outward normal.
    pub n: Vector3<f64>,
}

/// An integral kernel `k(x, y)`, weakly singular (`O(1/r)`) at `x = y` on a smooth surface.
pub trait Kernel: Sync {
    /// Value type: scalar, several scalars, or a tensor.
    type Value: KernelValue;
    /// `k(target, source)`; never called with coincident points.
    fn eval(&self, target: &Target, source: &Source) -> Self::Value;
}

/// Laplace single layer `G = 1/(4 pi r)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LaplaceSingleLayer;

/// Laplace double layer `dG/dn_y = (x - y) . n_y / (4 pi r^3)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LaplaceDoubleLayer;

/// Both Laplace kernels at once: value `[G, dG/dn_y]` (one geometry evaluation for both operators).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LaplaceKernel;

const INV_4PI: f64 = 1.0 / (4.0 * PI);

impl Kernel for LaplaceSingleLayer {
    type Value = f64;
    #[inline]
    fn eval(&self, t: &Target, s: &Source) -> f64 {
        INV_4PI / (t.x - s.y).norm()
    }
}

impl Kernel for LaplaceDoubleLayer {
    type Value = f64;
    #[inline]
    fn eval(&self, t: &Target, s: &Source) -> f64 {
        let d = t.x - s.y;
        let r2 = d.norm_squared();
        INV_4PI * d.dot(&s.n) / (r2 * r2.sqrt())
    }
}

impl Kernel for LaplaceKernel {
    type Value = [f64; 2];
    #[inline]
    fn eval(&self, t: &Target, s: &Source) -> [f64; 2] {
        let d = t.x - s.y;
        let r2 = d.norm_squared();
        let ir = 1.0 / r2.sqrt();
        let g = INV_4PI * ir;
        [g, g * d.dot(&s.n) * ir * ir]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_equals_the_two_scalar_kernels_and_dg_is_a_derivative() {
        let t = Target {
            x: Vector3::new(0.3, -0.2, 1.4),
            n: Vector3::zeros(),
        };
        let s = Source {
            y: Vector3::new(-0.1, 0.5, 0.9),
            n: Vector3::new(0.6, 0.0, 0.8),
        };
        let [g, dg] = LaplaceKernel.eval(&t, &s);
        assert_eq!(g, LaplaceSingleLayer.eval(&t, &s));
        assert!((dg - LaplaceDoubleLayer.eval(&t, &s)).abs() < 1e-16);
        let h = 1e-6;
        let sp = Source {
            y: s.y + s.n * h,
            n: s.n,
        };
        let sm = Source {
            y: s.y - s.n * h,
            n: s.n,
        };
        let fd = (LaplaceSingleLayer.eval(&t, &sp) - LaplaceSingleLayer.eval(&t, &sm)) / (2.0 * h);
        assert!((fd - dg).abs() < 1e-9);
    }
}
