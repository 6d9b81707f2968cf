//! Spheroids `(x^2 + y^2)/a^2 + z^2/c^2 = 1` about the `z` axis (prolate for `c > a`).
//!
//! Meshed in rings of constant parametric angle `t` (`r = a sin t`, `z = c cos t`) spaced uniformly in
//! meridian arc length, with the target edge length `1.2 / 2^level` of the other ring generators (see
//! `rings.rs`). Normals point outward; lengths in particle radii. The shipped `meshes/spheroid_a1_c2_l3.stl`
//! has `a = 1`, `c = 2` (aspect ratio 2).
//!
//! Memory: the triangle count (which grows as the area, `a` and `c` up to 1e6) is counted exactly
//! before the mesh is built, and a mesh above the limit is refused ([`crate::budget`]).
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`spheroid_area_converges_at_order_2`).

use crate::janus::{bounded_layout, check_ring_level, ring_edge_length};
use crate::rings::{ring_mesh, Meridian};
use crate::{MemoryLimit, MeshError, TriMesh};

/// Options for [`spheroid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpheroidOptions {
    /// Equatorial semi-axis `a` (in `x` and `y`).
    pub equatorial: f64,
    /// Polar semi-axis `c` (along `z`).
    pub polar: f64,
    /// Refinement level `0..=MAX_RING_LEVEL`: target edge length `1.2 / 2^level`.
    pub level: u32,
}

impl Default for SpheroidOptions {
    /// The prolate spheroid of aspect ratio 2: `a = 1`, `c = 2`, level 3.
    fn default() -> Self {
        SpheroidOptions {
            equatorial: 1.0,
            polar: 2.0,
            level: 3,
        }
    }
}

/// A spheroid mesh (see the module doc), within the default [`MemoryLimit`].
pub fn spheroid(opts: &SpheroidOptions) -> Result<TriMesh, MeshError> {
    spheroid_within(opts, &MemoryLimit::default())
}

/// [`spheroid()`] within `limit`: its exact triangle count is counted first, and a mesh above the
/// limit is [`MeshError::TooLarge`] naming the larger semi-axis.
pub fn spheroid_within(opts: &SpheroidOptions, limit: &MemoryLimit) -> Result<TriMesh, MeshError> {
    let (a, c) = (opts.equatorial, opts.polar);
    for (name, v) in [("equatorial", a), ("polar", c)] {
        if !(v.is_finite() && v > 0.0 && v <= 1e6) {
            return Err(MeshError::InvalidOption {
                name,
                value: v,
                reason: "semi-axes must be positive and finite",
            });
        }
    }
    check_ring_level(opts.level)?;
    let point = |t: f64| (a * t.sin(), c * t.cos());
    let speed = |t: f64| (a * t.cos()).hypot(c * t.sin());
    let m = Meridian {
        point: &point,
        speed: &speed,
    };
    let (option, value) = if a >= c {
        ("equatorial", a)
    } else {
        ("polar", c)
    };
    let layout = bounded_layout(&m, ring_edge_length(opts.level), None, limit, option, value)?;
    let rm = ring_mesh(&m, None, &layout);
    TriMesh::new(rm.vertices, rm.triangles)
}

/// Exact area of the spheroid `(a, a, c)`.
pub fn spheroid_area(a: f64, c: f64) -> f64 {
    use std::f64::consts::PI;
    if (c - a).abs() < 1e-14 * a {
        return 4.0 * PI * a * a;
    }
    if c > a {
        let e = (1.0 - a * a / (c * c)).sqrt();
        2.0 * PI * a * a * (1.0 + c / (a * e) * e.asin())
    } else {
        let e = (1.0 - c * c / (a * a)).sqrt();
        2.0 * PI * a * a * (1.0 + (1.0 - e * e) / e * e.atanh())
    }
}
