//! # janus-exact: the analytic references every test checks against
//!
//! One place for the closed-form solutions the suite's tests (and studies) compare numerical results
//! with, in the spirit of argmin's `argmin-testfunctions`: each module opens with its formula and its
//! source. Nothing here depends on the rest of the workspace, so a reference can never share a bug with
//! the code it checks.
//!
//! For that reason this crate keeps its own copies of the numerical primitives the library crates share
//! from `janus-core` (Gauss-Legendre rules in [`gauss`], Legendre polynomials in [`legendre`]), written
//! independently: a test that checks the solvers against this crate checks them against a second
//! implementation, not against the same code twice.
//!
//! Conventions (as in the README): the sphere has radius 1 and its centre at the origin unless a function
//! takes a radius; the normal points out of the body into the fluid; polar angles `theta` are measured
//! from `+z` and azimuths `phi` about it, `e_theta = (cos(theta) cos(phi), cos(theta) sin(phi),
//! -sin(theta))`; Stokes flows are in the lab frame (fluid at rest at infinity), viscosity `mu`.
//!
//! - [`legendre`]: `P_n(x)` and `sin(theta) P_n'(cos theta)` by the three-term recurrence.
//! - [`laplace_sphere`]: exterior harmonics of the unit sphere (Neumann data `P_l`, uniform flux) and the
//!   single-layer spectrum `1 / (2l + 1)`.
//! - [`point_source`]: the Neumann image of a point source outside the sphere (Kelvin image plus a line
//!   sink).
//! - [`rigid_sphere`]: the translating and the rotating sphere (Stokes 1851): flow, traction, drag,
//!   torque, the resistance matrix about any reference point.
//! - [`squirmer`]: Lamb's solution for an axisymmetric tangential slip (the squirmer of Lighthill 1952 and
//!   Blake 1971), its modes from a given slip, and the two-mode Blake field.
//! - [`spherical_harmonics`]: orthonormal complex spherical harmonics by the stable normalized
//!   recurrences, irregular solid harmonics with their Cartesian gradients and Hessians by ladder
//!   relations, vector spherical harmonics (stable to degree several hundred).
//! - [`lamb`]: Lamb's general solution for the exterior Stokes flow of the unit sphere with any surface
//!   velocity (normal and tangential, every azimuthal mode): the projection onto vector harmonics with its
//!   truncation reported, flow, pressure and their gradients, force and torque, and the force- and
//!   torque-free swimmer with a given slip.
//! - [`prolate_spheroid`]: the translational resistance of a prolate spheroid (Oberbeck 1876; Chwang and
//!   Wu 1975).
//! - [`spheroidal`]: the equal-volume spheroid (axis `+z`, `b^2 c = 1`, aspect `A = c / b`), prolate and
//!   oblate spheroidal coordinates, and the Legendre functions of both kinds they need.
//! - [`gauss`]: Gauss-Legendre rules.
//! - [`janus_spheroid`]: the isolated Janus spheroid's concentration (separated in spheroidal
//!   coordinates) and self-propulsion velocity (reciprocal theorem with the translating spheroid's
//!   traction).
//! - [`janus_spheroid_near_source`]: the Janus spheroid's `(U_R, U_phi, Omega_z)` near a point singularity
//!   (the two above superposed, in the suite's global frame).
//! - [`point_source_spheroid`]: a point source outside an insulating spheroid (the Neumann image in
//!   spheroidal harmonics of all orders): `C` and `grad_s C` on the surface.
//! - [`spheroid_resistance`]: drag and torque of prolate and oblate spheroids along and across the axis
//!   (Oberbeck 1876; Jeffery 1922), and the translating spheroid's traction.
//!
//! Tested by: `crates/exact/src/squirmer.rs` (`general_field_is_blakes_for_two_modes_and_meets_the_slip`:
//! e_theta and the lab frame), `crates/exact/src/rigid_sphere.rs`
//! (`flows_meet_the_rigid_motion_on_the_surface_and_decay`: outward normal, traction sign).

// Series and recurrences index several arrays by the same degree n: index loops read as the formulas.
#![allow(clippy::needless_range_loop)]

pub mod gauss;
pub mod janus_spheroid;
pub mod janus_spheroid_near_source;
pub mod lamb;
pub mod laplace_sphere;
pub mod legendre;
pub mod point_source;
pub mod point_source_spheroid;
pub mod prolate_spheroid;
pub mod rigid_sphere;
pub mod spherical_harmonics;
pub mod spheroid_resistance;
pub mod spheroidal;
pub mod squirmer;

pub use squirmer::Squirmer;
