//! Janus-conforming unit spheres: the rim `z = -chi` is a ring of mesh edges.
//!
//! Conventions: radius 1, Janus axis `+z`, balance `chi` in `(-1, 1)`; the rim is the circle `z = -chi`,
//! the emitting cap `z > -chi` (tagged [`Cap::Emitting`]), the absorbing cap `z < -chi` (tagged
//! [`Cap::Absorbing`]). Rim vertices have `z = -chi` exactly and `x, y` on the circle of radius
//! `sqrt(1 - chi^2)`; both caps share them. Every triangle lies in one cap (its vertices on one side or on
//! the rim). Normals point outward. Cap areas of the exact sphere: `2 pi (1 + chi)` (emitting) and
//! `2 pi (1 - chi)` (absorbing).
//!
//! Method: each cap is meshed in rings of constant polar angle (see `rings.rs`) with the rim as the
//! shared last ring, target edge length `H = 1.2 / 2^level` (about the icosphere's triangle count at the
//! same level), and optional grading: the edge length on the rim is `H / grading`, growing by
//! `grading_rate` per unit arc length away from it. On a small rim the rim edge length is further capped
//! at `2 pi sqrt(1 - chi^2) / 6`, so a small cap is at least a six-triangle fan.
//!
//! Memory: the triangle count is counted exactly before the mesh is built ([`crate::budget`]); a mesh
//! above the limit (a grading of 1e6 at level 3 asks for about 1.0e11 triangles) is refused.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`rim_is_exact_and_no_triangle_straddles_it`: rim z = -chi, caps;
//! `janus_spheres_and_caps_converge_at_the_mesh_order`: cap areas 2 pi (1 +- chi);
//! `grading_refines_the_rim_and_keeps_quality`).

use crate::rings::{ring_layout, ring_mesh, Meridian, Rim, RingLayout};
use crate::{Cap, MemoryLimit, MeshError, TriMesh};

/// The deepest level accepted by the ring generators.
pub const MAX_RING_LEVEL: u32 = 8;

/// Target edge length of the ring generators at `level`: `1.2 / 2^level`.
pub fn ring_edge_length(level: u32) -> f64 {
    1.2 / f64::from(1u32 << level.min(30))
}

/// `level` in `0..=MAX_RING_LEVEL`, else [`MeshError::InvalidOption`] naming it.
pub(crate) fn check_ring_level(level: u32) -> Result<(), MeshError> {
    if level > MAX_RING_LEVEL {
        return Err(MeshError::InvalidOption {
            name: "level",
            value: f64::from(level),
            reason: "level must be in 0..=8",
        });
    }
    Ok(())
}

/// The ring layout of a ring generator within `limit`: a layout whose rings alone (at least 6
/// triangles per interior ring) or whose exact triangle count exceed it is [`MeshError::TooLarge`] naming
/// `option = value`.
pub(crate) fn bounded_layout(
    m: &Meridian,
    h: f64,
    rim: Option<&Rim>,
    limit: &MemoryLimit,
    option: &'static str,
    value: f64,
) -> Result<RingLayout, MeshError> {
    // A segment of `n` ring steps has `n - 1` interior rings of at least 3 points each, so at least
    // `6 (n - 1)` triangles: more steps than that are above the limit.
    let max_steps = usize::try_from(limit.max_triangles() / 6)
        .unwrap_or(usize::MAX)
        .saturating_add(1);
    let layout = ring_layout(m, h, rim, max_steps)
        .map_err(|e| limit.refusal(option, value, 6.0 * (e.steps - 1) as f64, true))?;
    limit.check(option, value, layout.triangles() as f64)?;
    Ok(layout)
}

/// Options for [`janus_sphere`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JanusOptions {
    /// Janus balance `chi` in `(-1, 1)`; the rim is `z = -chi`.
    pub chi: f64,
    /// Refinement level `0..=MAX_RING_LEVEL`: target edge length `1.2 / 2^level`.
    pub level: u32,
    /// Ratio of the edge length away from the rim to the edge length on the rim, `>= 1` (1: uniform).
    pub grading: f64,
    /// Growth of the target edge length per unit arc length away from the rim, in `(0, 2]`.
    pub grading_rate: f64,
    /// Anisotropic rim layers: the grading shrinks only the ring spacing (across the rim), while every
    /// ring keeps at least the uniform azimuthal spacing `H` (capped by the rim's six-point minimum), so
    /// the rings next to the rim are thin bands of elements long along it. The rim singularity of the
    /// Janus fields (flux and mobility jump: `grad_s C ~ ln s`, the slip jumps, the traction `~ 1/s`)
    /// varies across the rim, not along it, so this resolves it at a fraction of the isotropic cost.
    pub anisotropic: bool,
}

impl Default for JanusOptions {
    fn default() -> Self {
        JanusOptions {
            chi: 0.0,
            level: 3,
            grading: 1.0,
            grading_rate: 0.3,
            anisotropic: false,
        }
    }
}

impl JanusOptions {
    /// Options for balance `chi` at `level`, uniform (no grading).
    pub fn new(chi: f64, level: u32) -> Self {
        JanusOptions {
            chi,
            level,
            ..Default::default()
        }
    }

    /// Set the grading toward the rim (see [`JanusOptions::grading`]).
    pub fn with_grading(mut self, grading: f64) -> Self {
        self.grading = grading;
        self
    }

    /// Anisotropic rim layers (see [`JanusOptions::anisotropic`]) with the given grading and growth rate.
    pub fn with_rim_layers(mut self, grading: f64, rate: f64) -> Self {
        self.grading = grading;
        self.grading_rate = rate;
        self.anisotropic = true;
        self
    }

    pub(crate) fn check(&self) -> Result<(), MeshError> {
        if !(self.chi > -1.0 && self.chi < 1.0) {
            return Err(MeshError::InvalidOption {
                name: "chi",
                value: self.chi,
                reason: "Janus balance must be in (-1, 1)",
            });
        }
        check_ring_level(self.level)?;
        if !(self.grading >= 1.0 && self.grading <= 1e6) {
            return Err(MeshError::InvalidOption {
                name: "grading",
                value: self.grading,
                reason: "grading must be in [1, 1e6]",
            });
        }
        if !(self.grading_rate > 0.0 && self.grading_rate <= 2.0) {
            return Err(MeshError::InvalidOption {
                name: "grading_rate",
                value: self.grading_rate,
                reason: "grading rate must be in (0, 2]",
            });
        }
        Ok(())
    }
}

/// A Janus-conforming unit sphere with cap tags (see the module doc), within the default
/// [`MemoryLimit`].
pub fn janus_sphere(opts: &JanusOptions) -> Result<TriMesh, MeshError> {
    janus_sphere_within(opts, &MemoryLimit::default())
}

/// [`janus_sphere`] within `limit`: its exact triangle count is counted first, and a mesh above the
/// limit is [`MeshError::TooLarge`] naming the grading (or the level, for a uniform mesh).
pub fn janus_sphere_within(opts: &JanusOptions, limit: &MemoryLimit) -> Result<TriMesh, MeshError> {
    opts.check()?;
    let chi = opts.chi;
    let h = ring_edge_length(opts.level);
    let rho = (1.0 - chi * chi).sqrt();
    let six = 2.0 * std::f64::consts::PI * rho / 6.0;
    let rim = Rim {
        t: (-chi).acos(),
        r: rho,
        z: -chi,
        h: (h / opts.grading).min(six),
        rate: opts.grading_rate,
        azimuthal: if opts.anisotropic { h.min(six) } else { 0.0 },
    };
    let point = |t: f64| (t.sin(), t.cos());
    let speed = |_t: f64| 1.0;
    let m = Meridian {
        point: &point,
        speed: &speed,
    };
    let (option, value) = if opts.grading > 1.0 {
        ("grading", opts.grading)
    } else {
        ("level", f64::from(opts.level))
    };
    let layout = bounded_layout(&m, h, Some(&rim), limit, option, value)?;
    let rm = ring_mesh(&m, Some(&rim), &layout);
    let caps = rm.caps.unwrap_or_default();
    let mesh = TriMesh::new(rm.vertices, rm.triangles)?.with_caps(caps)?;
    if opts.anisotropic && !crate::validate(&mesh, &crate::ValidateOptions::default()).is_valid() {
        return Err(MeshError::InvalidOption {
            name: "grading",
            value: opts.grading,
            reason: "rim layers this thin fold the flat mesh on this small rim (the chords sag by more than the layers are thick); lower the grading or raise the level",
        });
    }
    Ok(mesh)
}

/// Exact cap area on the unit sphere: `2 pi (1 + chi)` emitting, `2 pi (1 - chi)` absorbing.
pub fn exact_cap_area(cap: Cap, chi: f64) -> f64 {
    match cap {
        Cap::Emitting => 2.0 * std::f64::consts::PI * (1.0 + chi),
        Cap::Absorbing => 2.0 * std::f64::consts::PI * (1.0 - chi),
    }
}
