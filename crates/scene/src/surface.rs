//! The particle's surface fields (`outputs.surface`), re-exported from janus-particle:
//! [`janus_particle::SurfaceField`], per node of the Laplace mesh the concentration, the recovered
//! `grad_s C`, the slip and, when the flow was computed, the traction of the Stokes full solution
//! ([`janus_particle::surface_field`]).
//!
//! Tested by: `crates/scene/tests/surface.rs` (`surface_fields_match_the_series`;
//! `surface_traction_comes_with_the_flow`).

pub use janus_particle::surface_field::surface_field;
pub use janus_particle::SurfaceField;
