//! The one error type of the crate, [`MeshError`].
//!
//! Every variant carries the data a user needs to find the problem: the triangle, edge or vertex index
//! (0-based, in the order of the file or of [`crate::TriMesh::triangles`]) and the offending value.
//! Validation ([`crate::validate()`]) collects many of these at once; readers and generators return the
//! first one they meet.

use janus_core::message::compact;
use std::path::PathBuf;
use thiserror::Error;

/// Everything that can go wrong when generating, reading, validating or writing a mesh.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshError {
    /// The file could not be opened, read or written.
    #[error("{path}: cannot access file: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The file (or byte buffer) holds no triangles at all.
    #[error("empty mesh: the input holds no triangles")]
    Empty,
    /// A binary STL shorter than its 84-byte header.
    #[error("truncated binary STL: {len} bytes, shorter than the 84-byte header")]
    TruncatedHeader {
        /// File length in bytes.
        len: usize,
    },
    /// A binary STL whose triangle count in the header does not match the file length.
    #[error(
        "inconsistent binary STL: header declares {declared} triangles ({expected_len} bytes) but the file has {actual_len} bytes"
    )]
    BinaryCountMismatch {
        /// Triangle count in the header.
        declared: u32,
        /// Length implied by the header: 84 + 50 * declared.
        expected_len: u64,
        /// Actual length.
        actual_len: u64,
    },
    /// An ASCII STL (or a Gmsh file) that cannot be parsed.
    #[error("parse error{}: {message}", line.map(|l| format!(" at line {l}")).unwrap_or_default())]
    Parse {
        /// 1-based line, where known.
        line: Option<usize>,
        /// What was wrong.
        message: String,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "triangle {triangle}: vertex index {index} out of range (mesh has {vertices} vertices)"
    )]
    IndexOutOfRange {
        /// Triangle index.
        triangle: usize,
        /// The bad vertex index.
        index: usize,
        /// Number of vertices.
        vertices: usize,
    },
    /// The per-triangle cap tags do not match the triangle count.
    #[error("cap tags: {tags} tags for {triangles} triangles")]
    CapCountMismatch {
        /// Number of tags.
        tags: usize,
        /// Number of triangles.
        triangles: usize,
    },
    /// A NaN or infinite coordinate.
    #[error("triangle {triangle}: vertex {vertex} has a non-finite coordinate {value}")]
    NonFiniteCoordinate {
        /// First triangle that uses the vertex.
        triangle: usize,
        /// Vertex index.
        vertex: usize,
        /// The coordinate value (NaN or +-inf).
        value: f64,
    },
    /// A triangle of (numerically) zero area, or with a repeated vertex.
    #[error("triangle {triangle}: degenerate, area {area:e}")]
    DegenerateTriangle {
        /// Triangle index.
        triangle: usize,
        /// Its area.
        area: f64,
    },
    /// A triangle with the same three vertices as an earlier one.
    #[error("triangle {triangle}: duplicate of triangle {first}")]
    DuplicateTriangle {
        /// The later triangle.
        triangle: usize,
        /// The earlier one with the same vertices.
        first: usize,
    },
    /// An edge used by one triangle only: the surface has a hole.
    #[error("edge ({}, {}): open boundary, used only by triangle {triangle}", edge[0], edge[1])]
    OpenEdge {
        /// The edge's vertex indices, smaller first.
        edge: [usize; 2],
        /// The one triangle that uses it.
        triangle: usize,
    },
    /// An edge used by three or more triangles.
    #[error("edge ({}, {}): non-manifold, used by {uses} triangles", edge[0], edge[1])]
    NonManifoldEdge {
        /// The edge's vertex indices, smaller first.
        edge: [usize; 2],
        /// How many triangles use it.
        uses: usize,
    },
    /// A vertex whose triangles do not form one fan: two surfaces touch at it (a pinch point), so the
    /// surface is not a manifold there even though every edge has two uses.
    #[error(
        "vertex {vertex}: non-manifold, its triangles form {fans} separate fans (surfaces touching at a point)"
    )]
    NonManifoldVertex {
        /// The vertex index.
        vertex: usize,
        /// Number of separate fans of triangles around it (2 or more).
        fans: usize,
    },
    /// A triangle whose orientation disagrees with its neighbours (it is flipped).
    #[error("triangle {triangle}: orientation inconsistent with its neighbours (flipped)")]
    InconsistentOrientation {
        /// Triangle index.
        triangle: usize,
    },
    /// No consistent orientation exists (a Moebius-like surface).
    #[error("edge ({}, {}): the surface is not orientable", edge[0], edge[1])]
    NonOrientable {
        /// An edge where the orientation propagation met itself with the wrong sign.
        edge: [usize; 2],
    },
    /// A consistently oriented closed surface whose normals point inward.
    #[error("normals point inward: signed volume {volume:e} < 0")]
    InwardNormals {
        /// The signed enclosed volume.
        volume: f64,
    },
    /// More connected components than expected.
    #[error(
        "{components} connected components, expected 1 (the components start at triangles {})",
        first_triangles.iter().map(ToString::to_string).collect::<Vec<_>>().join(", ")
    )]
    MultipleComponents {
        /// Number of components.
        components: usize,
        /// The lowest-numbered triangle of each component, in increasing order.
        first_triangles: Vec<usize>,
    },
    /// A point singularity inside the closed surface of a particle, or on it
    /// ([`crate::winding::check_in_fluid`]).
    #[error(
        "the singularity at ({}, {}, {}) (particle frame) lies {} the particle's surface (winding number {winding:.3}, distance {distance:.2e} from the surface): it must lie in the fluid",
        compact(point[0]), compact(point[1]), compact(point[2]),
        if *on_surface { "on" } else { "inside" },
    )]
    SingularityInside {
        /// The singularity, in the mesh's (particle) frame.
        point: [f64; 3],
        /// The mesh's winding number about it (1 inside, 0 outside, in between on the surface).
        winding: f64,
        /// Its distance from the nearest triangle.
        distance: f64,
        /// Within the surface tolerance of a triangle.
        on_surface: bool,
    },
    /// A mesh whose estimated size needs more memory than the limit ([`crate::budget`]): refused
    /// before it is built.
    #[error(
        "{option} = {}: the mesh would have {} {triangles} triangles needing an estimated {:.3} GB, above the memory limit of {:.3} GB",
        compact(*value), if *lower_bound { "at least" } else { "about" }, *bytes as f64 / 1e9, *limit as f64 / 1e9
    )]
    TooLarge {
        /// The option that makes the mesh large.
        option: &'static str,
        /// Its value.
        value: f64,
        /// The estimated (or counted) triangles.
        triangles: u64,
        /// Whether `triangles` is only a lower bound (more rings than the limit allows were refused
        /// before they were counted).
        lower_bound: bool,
        /// The estimated bytes.
        bytes: u64,
        /// The limit in bytes.
        limit: u64,
    },
    /// Two closed components of the mesh overlap: a vertex of one lies inside the other (winding
    /// number, [`crate::winding_number`]), so the mesh is no union of separate bodies and its volume
    /// counts the overlap twice.
    #[error(
        "components overlap: vertex {vertex} of the component starting at triangle {inner} lies inside the component starting at triangle {outer} (winding number {winding:.3})"
    )]
    OverlappingComponents {
        /// The lowest-numbered triangle of the component with the vertex inside the other.
        inner: usize,
        /// The lowest-numbered triangle of the component it lies in.
        outer: usize,
        /// The vertex.
        vertex: usize,
        /// The winding number of the outer component about it (1 inside an outward surface).
        winding: f64,
    },
    /// A generator or operation option out of range.
    #[error("invalid option {name} = {}: {reason}", compact(*value))]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range.
        reason: &'static str,
    },
}

impl MeshError {
    /// An [`MeshError::Io`] from a path and an I/O error.
    pub fn io(path: impl Into<PathBuf>, err: &std::io::Error) -> Self {
        MeshError::Io {
            path: path.into(),
            message: err.to_string(),
        }
    }
}
