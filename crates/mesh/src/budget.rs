//! The memory limit of mesh generation: the triangle count of a mesh is estimated before it is built,
//! and a mesh whose estimate needs more memory than the limit is refused with
//! [`MeshError::TooLarge`], naming the option that makes it large, its value, the count and the bytes.
//!
//! The bytes are `BYTES_PER_TRIANGLE` times the triangle count: the measured peak resident memory of
//! `janus mesh` per triangle of the mesh it writes, with room to spare (generation, refinement, and
//! the largest output format; the measurements are in docs/mesh.md):
//!
//! | run | triangles | peak RSS | bytes per triangle |
//! | --- | --- | --- | --- |
//! | Janus sphere, grading 3000, binary STL | 1,989,090 | 315 MB | 158 |
//! | the same, ASCII STL | 1,989,090 | 657 MB | 330 |
//! | the same, 6-node `.msh` | 1,989,090 | 679 MB | 341 |
//! | icosphere level 8 refined everywhere once, binary STL | 5,242,880 | 1,504 MB | 287 |
//!
//! The counts:
//! - ring meshes ([`crate::janus_sphere`], [`crate::spheroid()`]): exact, by a layout pass that places
//!   the rings and counts their points without making any (its memory is per ring, and the number of
//!   rings is bounded by the limit before the rings are allocated: a closed ring mesh has at least 6
//!   triangles per interior ring);
//! - subdivided spheres ([`crate::sphere()`]): exact, `20 * 4^L` or `8 * 4^L`, at most 1,310,720;
//! - local refinement ([`crate::refine_near_point`]): an upper estimate before the first round
//!   ([`crate::refined_triangle_estimate`]: the input triangles within each round's reach of the
//!   centre, at most `4^r` descendants each and at most those in the reach's disc), and the actual
//!   count after every round, so that a mesh the estimate misjudged still stops within a factor 4 of
//!   the limit.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`memory_limit::ring_mesh_counts_are_exact`,
//! `memory_limit::the_refinement_estimate_bounds_the_refined_count`,
//! `memory_limit::meshes_above_the_limit_are_refused_before_they_are_built`).

use crate::MeshError;

/// Peak memory per triangle of generating, refining and writing a mesh (bytes; see the module doc).
pub const BYTES_PER_TRIANGLE: u64 = 400;

/// The default limit: 8 GB (`10^9` bytes), the CLI's `--max-memory` default.
pub const DEFAULT_MAX_BYTES: u64 = 8_000_000_000;

/// The memory a generator may use, checked against its estimate before it allocates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MemoryLimit {
    /// The limit in bytes.
    pub max_bytes: u64,
}

impl Default for MemoryLimit {
    fn default() -> Self {
        MemoryLimit {
            max_bytes: DEFAULT_MAX_BYTES,
        }
    }
}

impl MemoryLimit {
    /// A limit of `max_bytes` bytes.
    pub fn from_bytes(max_bytes: u64) -> Self {
        MemoryLimit { max_bytes }
    }

    /// The most triangles the limit allows.
    pub fn max_triangles(&self) -> u64 {
        self.max_bytes / BYTES_PER_TRIANGLE
    }

    /// [`MeshError::TooLarge`] when `triangles` (an estimate or a count; saturating) need more than
    /// the limit; `option = value` is what makes the mesh large.
    pub(crate) fn check(
        &self,
        option: &'static str,
        value: f64,
        triangles: f64,
    ) -> Result<(), MeshError> {
        if triangles.is_nan() || triangles > self.max_triangles() as f64 {
            return Err(self.refusal(option, value, triangles, false));
        }
        Ok(())
    }

    /// The [`MeshError::TooLarge`] of `triangles` (saturating at `u64::MAX`; a lower bound or an
    /// estimate) made by `option = value`.
    pub(crate) fn refusal(
        &self,
        option: &'static str,
        value: f64,
        triangles: f64,
        lower_bound: bool,
    ) -> MeshError {
        // `as` saturates: an estimate beyond u64 reports u64::MAX (NaN reports 0).
        let count = triangles as u64;
        MeshError::TooLarge {
            option,
            value,
            triangles: count,
            lower_bound,
            bytes: count.saturating_mul(BYTES_PER_TRIANGLE),
            limit: self.max_bytes,
        }
    }
}
