//! The particle's surface fields (`outputs.surface`): [`janus_particle::SurfaceField`], per node of the
//! Laplace mesh the concentration, the recovered `grad_s C`, the slip and, when the flow was computed,
//! the traction of the Stokes full solution ([`janus_particle::surface_field`]).
//!
//! Tested by: `crates/scene/tests/surface.rs` (`surface_fields_match_the_series`;
//! `surface_traction_comes_with_the_flow`).

use crate::error::SceneError;
use janus_bem::BoundarySpace;
use janus_particle::frame::Frame;
use janus_particle::JanusSolution;

pub use janus_particle::SurfaceField;

/// The surface fields of `sol` on its Laplace mesh's `space`, for mobility ratio `beta` and velocity unit `u0`
/// ([`janus_particle::surface_field::surface_field`]).
pub fn surface_field(
    sol: &JanusSolution<'_>,
    space: &BoundarySpace,
    frame: &Frame,
    beta: f64,
    u0: f64,
) -> Result<SurfaceField, SceneError> {
    Ok(janus_particle::surface_field::surface_field(
        sol, space, frame, beta, u0,
    )?)
}
