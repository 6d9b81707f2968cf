//! # Stokes flow outside a rigid particle with prescribed slip (paper Eqs. 2-3)
//!
//! Stokes flow in the fluid outside a closed surface `S`, `u -> 0` at infinity, with the surface velocity
//! `u = U + Omega x (x - x0) + u_s` on `S` and zero net force and torque on the particle. Unknowns: the
//! traction `f` and the six rigid-body velocities `(U, Omega)`. Viscosity `mu` (default 1); lengths,
//! velocities and tractions in the caller's units.
//!
//! ## Conventions (the public contract)
//! - The normal `n` points OUT of the body, into the fluid.
//! - `f = sigma . n` is the traction the FLUID exerts on the body: force `F = int_S f dS`, torque
//!   `L = int_S (x - x0) x f dS`. A sphere of radius `a` translating with `U` has `f = -3 mu U / (2a)`
//!   (uniform) and `F = -6 pi mu a U`; rotating with `Omega`, `f = -3 mu Omega x n` and
//!   `L = -8 pi mu a^3 Omega`.
//! - Kernels, with `r = x - y` (target minus source): Stokeslet `G_ij = delta_ij / |r| + r_i r_j / |r|^3`,
//!   stresslet `T_ijk = -6 r_i r_j r_k / |r|^5` ([`kernels`]). A point force `g` at `y` makes the flow
//!   `u_i(x) = G_ij(x - y) g_j / (8 pi mu)` with stress `sigma_ik(x) = T_ijk(x - y) g_j / (8 pi)`.
//! - Double layer `(D u)_i(x) = (1/8pi) int_S T_ijk(x - y) u_j(y) n_k(y) dS_y`. For any rigid-body
//!   motion `e(y)`, `D e = e` inside the body, `e/2` at a smooth point of `S` (principal value) and `0`
//!   outside; in particular `(1/8pi) int_S T_ijk n_k dS = delta_ij, delta_ij / 2, 0` (tested). The
//!   exterior limit on `S` is `D_ext u = D_pv u - u/2`.
//! - Single layer `(V f)_i(x) = (1/8pi mu) int_S G_ij(x - y) f_j(y) dS_y`; `V n = 0` on and outside `S`
//!   (incompressibility), so `f` is defined up to a multiple of `n` (a pressure constant), which carries
//!   no force or torque.
//!
//! ## Representation and boundary integral equation
//! The Lorentz reciprocal theorem with the point-force solution at `x` (Pozrikidis 1992, Sec. 2.3,
//! rewritten with `r = x - y` and `n` into the fluid) gives, for `x` in the fluid,
//!
//!   `u(x) = -(V f)(x) - (D u)(x)`,
//!
//! and, in the exterior limit, for `x` on `S`
//!
//!   `(1/2) u(x) + (D_pv u)(x) = -(V f)(x)`,  i.e.  `u(x) + (1/8pi) int_S T(x - y) (u(y) - u(x)) n dS_y
//!   = -(V f)(x)`,
//!
//! (the second form uses `D 1 = 0` outside; it is what is discretized, with the free term from the
//! assembled block row sums, so rigid motions are reproduced to quadrature accuracy).
//! This is a FIRST-kind equation for `f` (the velocity is known up to the six rigid unknowns). The null
//! vector `n` of `V` is removed by the rank-one term `n (int n . f dS) / |S|` (the solution then has
//! `int n . f = 0`). See `docs/bem-stokes.md` for the choice against Power-Miranda's second-kind form.
//!
//! ## Routes to `(U, Omega)`
//! - **Resistance (reciprocal theorem)**: solve the six rigid-body problems `u = e^(k)` (translations
//!   `e_k`, rotations `e_k x (x - x0)`) once per mesh on one LU factorization, giving tractions `f^(k)`
//!   and the resistance matrix `R_lk = -int e^(l) . f^(k) dS` (`[F; L] = -R [U; Omega]`). The reciprocal
//!   theorem `int u . f^(k) dS = int e^(k) . f dS = 0` (force- and torque-free) gives
//!   `R [U; Omega] = int_S u_s . f^(k) dS` (PLUS sign with this traction convention), O(N) per slip.
//!   On a sphere this is Eq. 3: `U = -(1/4pi) int u_s dS`, `Omega = -(3/8pi) int n x u_s dS`.
//!   [`StokesProblem::velocity_reciprocal`] pairs the slip with the **adjoint tractions** of
//!   [`adjoint`] (six transpose solves on the same LU): the discrete reciprocal theorem, equal to the
//!   full route for slips in the space and superconvergent for smooth slips, but not a pointwise
//!   traction; callers that integrate a rough slip their own way (e.g. by parts) use the collocation
//!   tractions [`StokesProblem::mode_traction`] and [`StokesProblem::velocity_from_generalized`].
//! - **Full**: solve for `f_s` with `u = u_s` on the same factorization, then `R [U; Omega] = F_s` (the
//!   generalized force of `f_s`), `f = f_s + sum_k V_k f^(k)`: block elimination of the bordered system
//!   with the six constraints `int f = 0`, `int (x - x0) x f = 0`. Needed for tractions and the flow field
//!   ([`field`]).
//!
//! Discretization: continuous P2 on curved 6-node triangles (or P1 on flat ones; the geometry either the
//! polynomial interpolant or the exact sphere), collocation at the nodes, 3 unknowns per node, the element
//! integrals of [`crate::integrate`] with the tensor kernels. The rigid-mode right-hand sides integrate
//! the exact rotation field ([`operators::rigid_rhs`]), so exact geometries keep their accuracy.
//! The slip may also be given per element ([`SlipData::PerElement`], [`discontinuous`]): a piecewise
//! P1/P2 density that jumps across element edges (the double layer of a smooth surface is weakly
//! singular, so it is integrable); at a collocation node on a jump the free term takes the
//! angle-weighted mean of the one-sided values, and the flow field integrates each element's own values.
//!
//! Tested by: `crates/bem/src/stokes/tests.rs` (`rigid_sphere_drag_traction_torque`: drag, traction,
//! torque of the conventions; `double_layer_of_a_constant_and_single_layer_of_the_normal`;
//! `squirmer_velocity_routes_and_field`: both routes, Eq. 3's `U`), `crates/bem/tests/stokes/rigid.rs`
//! (the exact-sphere squirmer, the prolate spheroid's resistance, a slip with a jump).

pub mod adjoint;
pub mod discontinuous;
pub mod field;
pub mod kernels;
pub mod operators;
pub mod problem;
pub mod surface;

pub use field::{FlowField, FlowOptions};
pub use kernels::{StokesPair, StokesPairRotations, Stokeslet, Stresslet};
pub use problem::{
    RigidVelocity, SlipData, SlipSample, StokesOptions, StokesProblem, StokesTimings,
    TractionSolution,
};
pub use surface::{SingularSet, SlipQuadrature, SurfacePoint};

#[cfg(test)]
mod tests;
