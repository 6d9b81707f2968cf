//! # janus-particle: a Janus particle near a point singularity as boundary-element problems
//!
//! The thin layer between the scene and [`janus_bem`]: it meshes the particle (Janus-conforming, optional
//! grading toward the rim and local refinement toward the singularity), splits off the singularity,
//! solves the exterior Neumann problem once per right-hand side on one factorization, and turns the
//! surface concentration into the slip and the reciprocal-theorem velocities.
//!
//! Conventions (the public contract, the same as `janus-series`): particle radius `a = 1` centred at
//! the origin of the particle frame; lengths in `a`; concentration in `C0 = a Q_e / D`; the singularity
//! has strength `alpha C0` (`C_sin = alpha / |x - x_s|`), at distance `R` along `-R-hat` from the centre;
//! the normal points OUT of the particle; emitting cap `n.d > -chi` with flux `-dC/dn = 1`, absorbing cap
//! `-dC/dn = -(1 + chi)/(1 - chi)` (paper Eq. 6); slip `u_s = -2 (b/b_e) grad_s C` in units of
//! `U0` (Eq. 4), `b/b_e = 1` emitting, `beta` absorbing; velocities in `U0`, `Omega` in `U0/a`; vectors in
//! the series' global frame `(R-hat, phi-hat, z-hat)` ([`frame`]).
//!
//! Concentration: `C = alpha C_sin + C'` where `C'` is exterior harmonic with Neumann data
//! `dC'/dn = -flux - alpha dC_sin/dn` (Eqs. 5, 6, A1-A4): the flux enters as exact per-cap constants, the
//! smooth singular part as a nodal interpolant.
//!
//! Velocities ([`velocity`]): the sphere's reciprocal-theorem formulas (Eq. 3),
//! `U = (1/2 pi) int (b/b_e) grad_s C dS`, `Omega = (3/4 pi) int (b/b_e) n x grad_s C dS`, evaluated
//! without differentiating `C` by the surface divergence and Stokes theorems on each cap of the unit
//! sphere: `int_cap grad_s C dS = int_cap 2 C n dS + oint_rim C nu dl` and
//! `int_cap n x grad_s C dS = oint_rim C t dl` (`nu` the cap's outward conormal, `t` its boundary tangent
//! with the cap on the left seen from outside). The rim is a ring of mesh edges.
//!
//! Tested by: the root `tests/bem/particle.rs` (the point source against the closed-form Neumann image,
//! orders), `tests/bem/cases.rs` (the case matrix against the series, Eq. 3), `tests/stokes/janus.rs`
//! (the Stokes route against the series), `crates/scene/tests/flow.rs` (the flow against the exact
//! squirmer field).

pub mod all_modes;
pub mod axisymmetric;
pub mod axisymmetric_stokes;
pub mod batch;
pub mod error;
pub mod flow;
pub mod frame;
pub mod problem;
pub mod reference;
pub mod seam;
pub mod sphere_fields;
pub mod spheroid;
pub mod spheroid_field;
pub mod stokes_route;
pub mod surface_field;
pub mod velocity;

pub use axisymmetric::{AxisymmetricJanus, CapFlux};
pub use axisymmetric_stokes::{AxisymmetricStokesJanus, StokesJanusOptions, StokesJanusVelocity};
pub use error::ParticleError;
pub use flow::{FlowSolution, JanusFlow};
pub use janus_core::PlanarVelocity;
pub use problem::{
    caps_by_centroid, JanusBem, JanusSolution, MeshSpec, NearContact, NodalField, NodeCap,
    Refinement, Singularity, SlipGradient, SurfaceSample,
};
pub use reference::{exact_surface, velocity_error, SurfaceErrors};
pub use seam::CapFluxSource;
pub use seam::{
    velocity_solver, velocity_solver_with, Configuration, ErrorKind, Estimate, FieldFrame,
    FieldInfo, FieldRequest, FieldSetup, FieldSolver, FieldVelocities, JanusShape,
    MeshRouteOptions, MeshSolver, PointValues, Route, SeriesSolver, SolveInfo, Solved, Source,
    SpheroidFieldSolver, VelocitySolver,
};
pub use sphere_fields::{SphereBem, SphereFieldOptions, SphereFields};
pub use spheroid::SpheroidJanus;
pub use spheroid_field::{FieldValue, SpheroidFields};
pub use surface_field::SurfaceField;

/// Richardson estimate of the error of `fine` from two levels with mesh ratio 2 and order `p`:
/// `|fine - coarse| / (2^p - 1)`.
pub fn richardson_error(fine: f64, coarse: f64, p: f64) -> f64 {
    (fine - coarse).abs() / (2f64.powf(p) - 1.0)
}

/// Observed order `log2(e_coarse / e_fine)` from errors on two levels with mesh ratio 2.
pub fn observed_order(e_coarse: f64, e_fine: f64) -> f64 {
    (e_coarse / e_fine).log2()
}
