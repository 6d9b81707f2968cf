//! # janus-bem: boundary-element building blocks and the Laplace exterior Neumann problem
//!
//! Knows nothing about Janus particles. One concern per module, dependencies running one way:
//! [`quadrature`] (reference-cell rules) -> [`element`] (flat P1 / curved P2 geometry and interpolation)
//! -> [`kernel`] ([`Kernel`] trait, Laplace kernels) -> [`integrate`] (regular, near-singular, singular
//! element integrals) -> [`space`] (continuous Lagrange spaces on a mesh) -> [`assembly`] (dense
//! collocation operators, parallel over rows) -> [`solver`] (dense LU, GMRES) -> [`exterior`] (the
//! second-kind formulation of the exterior Neumann problem) -> [`field`] (representation formula, surface
//! values and gradients).
//!
//! Conventions (the public contract):
//! - The surface normal points OUT of the body into the exterior domain (the fluid).
//! - `G(x, y) = 1 / (4 pi |x - y|)`, `dG/dn_y = (x - y) . n_y / (4 pi |x - y|^3)`.
//! - Single layer `(V q)(x) = int_S G q dS_y`; double layer `(K u)(x) = int_S dG/dn_y u dS_y`;
//!   `K 1 = -1/2` at smooth points of `S`, `-1` inside, `0` outside (tested).
//! - Exterior harmonic `u` (decaying at infinity) with Neumann data `g = du/dn`:
//!   `u(x) = (K u)(x) - (V g)(x)` for `x` outside, and on `S` (jump relation `K u -> K u + u/2` from outside)
//!   `(1/2) u - K u = -V g`.
//! - Lengths and values are whatever the caller's are: the crate has no units of its own.
//!
//! Tested by: `crates/bem/tests/bem/exact.rs` (K 1 = -1/2, single-layer eigenvalues, Neumann data P_l,
//! uniform flux), `crates/bem/src/assembly.rs` tests (the same on the P2 interpolant and at smooth
//! points of the discrete surface); the Stokes conventions in [`stokes`].

// Numerical loops index several parallel arrays by basis-function number; iterators would obscure them.
#![allow(clippy::needless_range_loop)]

pub mod assembly;
pub mod element;
pub mod error;
pub mod exterior;
pub mod field;
pub mod hmatrix;
pub mod integrate;
pub mod kernel;
pub mod quadrature;
pub mod rim;
pub mod solver;
pub mod space;

pub use element::{ElementGeometry, Order, Surface};
pub use error::BemError;
pub use exterior::{ExteriorNeumann, NeumannData, Solution, SolverKind, Timings};
pub use integrate::{element_moments, PreparedElement, QuadratureOptions, TargetLocation};
pub use kernel::{
    Kernel, KernelValue, LaplaceDoubleLayer, LaplaceKernel, LaplaceSingleLayer, Source, Target,
};
pub use solver::{DenseLu, GmresOptions, LinearOperator};
pub use space::BoundarySpace;
pub mod axisymmetric;
pub mod stokes;
