//! STL input and output (ASCII and binary) through `stl_io`, with vertex welding.
//!
//! Reading never panics: the bytes are classified first (a file that is valid UTF-8 and starts with
//! `solid` is ASCII, unless it fails to parse as ASCII and is a well-formed binary file; anything else
//! binary); a binary file's header count is checked against its length
//! (`84 + 50 n` bytes) before `stl_io` sees it; non-finite ASCII coordinates, which `stl_io` refuses, are
//! carried through so that [`crate::validate()`] can report them with their triangle. The normals stored
//! in the file are ignored: orientation is taken from the vertex order (counter-clockwise seen from
//! outside = outward normal). Vertices closer than `weld_tolerance * diag` (bounding-box diagonal) are
//! merged, the first one kept, in file order. STL stores `f32`: coordinates round to about `6e-8`
//! relative, so rim vertices read back from STL satisfy `z = -chi` to `f32` precision only.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`binary_file_with_a_solid_header_is_read_as_binary`;
//! `welding_merges_within_tolerance_only`; `nan_and_inf_coordinates`;
//! `stl_write_read_round_trip_binary_and_ascii`; `non_manifold_vertex::weld_tolerance_must_be_finite_and_non_negative`).

use crate::geometry::bbox_diagonal;
use crate::{MeshError, TriMesh};
use nalgebra::Point3;
use std::collections::HashMap;
use std::io::Cursor;
use std::path::Path;

/// STL encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StlFormat {
    /// Binary STL (80-byte header, count, 50 bytes per triangle).
    #[default]
    Binary,
    /// ASCII STL (`solid ... endsolid`).
    Ascii,
}

/// Options for [`read_stl`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StlReadOptions {
    /// Weld vertices closer than this times the bounding-box diagonal (0: weld bit-identical only).
    pub weld_tolerance: f64,
}

impl StlReadOptions {
    /// The weld tolerance must be a finite number `>= 0` ([`MeshError::InvalidOption`] otherwise: a
    /// negative or NaN tolerance is never read as 0).
    pub fn check(&self) -> Result<(), MeshError> {
        let w = self.weld_tolerance;
        if w.is_finite() && w >= 0.0 {
            Ok(())
        } else {
            Err(MeshError::InvalidOption {
                name: "weld_tolerance",
                value: w,
                reason: "the relative weld tolerance must be a finite number >= 0",
            })
        }
    }
}

impl Default for StlReadOptions {
    fn default() -> Self {
        StlReadOptions {
            weld_tolerance: 1e-6,
        }
    }
}

/// Read an STL file (see the module doc).
pub fn read_stl(path: &Path, opts: &StlReadOptions) -> Result<TriMesh, MeshError> {
    opts.check()?;
    let bytes = std::fs::read(path).map_err(|e| MeshError::io(path, &e))?;
    read_stl_bytes(&bytes, opts)
}

/// Read STL from bytes (see the module doc).
pub fn read_stl_bytes(bytes: &[u8], opts: &StlReadOptions) -> Result<TriMesh, MeshError> {
    opts.check()?;
    if bytes.is_empty() {
        return Err(MeshError::Empty);
    }
    // A binary file whose header happens to start with `solid` (common) and whose bytes happen to be
    // valid UTF-8 is read as binary when ASCII parsing fails and its length matches its count.
    let corners = match ascii_text(bytes) {
        Some(text) => match read_ascii(text) {
            Ok(c) => c,
            Err(e) => match read_binary(bytes) {
                Ok(c) => c,
                Err(_) => return Err(e),
            },
        },
        None => read_binary(bytes)?,
    };
    if corners.is_empty() {
        return Err(MeshError::Empty);
    }
    Ok(weld(&corners, opts.weld_tolerance))
}

/// The text of an ASCII STL, or `None` if the bytes are binary.
fn ascii_text(bytes: &[u8]) -> Option<&str> {
    let text = std::str::from_utf8(bytes).ok()?;
    text.trim_start().starts_with("solid").then_some(text)
}

fn read_binary(bytes: &[u8]) -> Result<Vec<[Point3<f64>; 3]>, MeshError> {
    let Some(count_bytes) = bytes.get(80..84) else {
        return Err(MeshError::TruncatedHeader { len: bytes.len() });
    };
    let declared = u32::from_le_bytes([
        count_bytes[0],
        count_bytes[1],
        count_bytes[2],
        count_bytes[3],
    ]);
    let expected_len = 84 + 50 * u64::from(declared);
    let actual_len = bytes.len() as u64;
    if expected_len != actual_len {
        return Err(MeshError::BinaryCountMismatch {
            declared,
            expected_len,
            actual_len,
        });
    }
    if declared == 0 {
        return Err(MeshError::Empty);
    }
    // Decoded here rather than by `stl_io`, whose reader sniffs a `solid` header as ASCII. Each record:
    // normal (3 f32, ignored), three vertices (3 f32 each), attribute byte count (u16, ignored).
    let f = |b: &[u8]| f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    let mut out = Vec::with_capacity(declared as usize);
    for rec in bytes.get(84..).unwrap_or(&[]).chunks_exact(50) {
        let v = |k: usize| {
            let o = 12 + 12 * k;
            Point3::new(
                f64::from(f(&rec[o..])),
                f64::from(f(&rec[o + 4..])),
                f64::from(f(&rec[o + 8..])),
            )
        };
        out.push([v(0), v(1), v(2)]);
    }
    Ok(out)
}

/// Check the structure of an ASCII STL line by line, so that a malformed file is reported with its
/// line number (1-based, in the original text): `solid [name]`, then per facet `facet normal nx ny nz`,
/// `outer loop`, three `vertex x y z`, `endloop`, `endfacet`, and finally `endsolid [name]`.
fn check_ascii(text: &str) -> Result<(), MeshError> {
    #[derive(Clone, Copy, PartialEq)]
    enum Want {
        Facet,
        Loop,
        Vertex(u8),
        EndLoop,
        EndFacet,
        Done,
    }
    let numbers = |t: &[&str]| t.iter().all(|x| x.parse::<f32>().is_ok());
    let skipped = text.len() - text.trim_start().len();
    let offset = text.get(..skipped).map_or(0, |p| p.matches('\n').count());
    let mut want = Want::Facet;
    let mut last = offset + 1;
    for (i, line) in text.trim_start().lines().enumerate().skip(1) {
        let lineno = offset + i + 1;
        let tokens: Vec<&str> = line.split_whitespace().collect();
        if tokens.is_empty() {
            continue;
        }
        last = lineno;
        let bad = |expected: &str| MeshError::Parse {
            line: Some(lineno),
            message: format!("expected {expected}, found {:?}", line.trim()),
        };
        want = match (want, tokens.as_slice()) {
            (Want::Facet, ["facet", "normal", rest @ ..]) if rest.len() == 3 && numbers(rest) => {
                Want::Loop
            }
            (Want::Facet, ["endsolid", ..]) => Want::Done,
            (Want::Facet, _) => return Err(bad("`facet normal nx ny nz` or `endsolid`")),
            (Want::Loop, ["outer", "loop"]) => Want::Vertex(0),
            (Want::Loop, _) => return Err(bad("`outer loop`")),
            (Want::Vertex(k), ["vertex", rest @ ..]) if rest.len() == 3 && numbers(rest) => {
                if k == 2 {
                    Want::EndLoop
                } else {
                    Want::Vertex(k + 1)
                }
            }
            (Want::Vertex(_), _) => return Err(bad("`vertex x y z` (three per facet)")),
            (Want::EndLoop, ["endloop"]) => Want::EndFacet,
            (Want::EndLoop, _) => return Err(bad("`endloop`")),
            (Want::EndFacet, ["endfacet"]) => Want::Facet,
            (Want::EndFacet, _) => return Err(bad("`endfacet`")),
            (Want::Done, _) => return Err(bad("nothing after `endsolid`")),
        };
    }
    if want == Want::Done {
        Ok(())
    } else {
        Err(MeshError::Parse {
            line: Some(last),
            message: "unexpected end of file before `endsolid`".to_string(),
        })
    }
}

fn read_ascii(text: &str) -> Result<Vec<[Point3<f64>; 3]>, MeshError> {
    check_ascii(text)?;
    // Rewrite the text so stl_io accepts it: a bare `solid` first line gets a name, and non-finite
    // coordinates are replaced by 0 and remembered as (facet, corner, axis, value).
    let mut clean = String::with_capacity(text.len() + 16);
    let mut nonfinite: Vec<(usize, usize, usize, f32)> = Vec::new();
    let mut facet: Option<usize> = None;
    let mut corner = 0usize;
    for (lineno, line) in text.trim_start().lines().enumerate() {
        let tokens: Vec<&str> = line.split_whitespace().collect();
        if lineno == 0 {
            clean.push_str("solid ");
            clean.push_str(
                tokens
                    .get(1..)
                    .map(|t| t.join(" "))
                    .as_deref()
                    .unwrap_or(""),
            );
            clean.push_str(" x\n");
            continue;
        }
        match tokens.first() {
            Some(&"facet") => {
                facet = Some(facet.map_or(0, |f| f + 1));
                corner = 0;
                // File normals are ignored: write a finite one.
                if tokens.len() == 5 && tokens.get(1) == Some(&"normal") {
                    clean.push_str("facet normal 0 0 0\n");
                    continue;
                }
            }
            Some(&"vertex") if tokens.len() == 4 => {
                let mut fixed = String::from("vertex");
                for (axis, tok) in tokens.iter().skip(1).enumerate() {
                    match tok.parse::<f32>() {
                        Ok(v) if !v.is_finite() => {
                            nonfinite.push((facet.unwrap_or(0), corner, axis, v));
                            fixed.push_str(" 0");
                        }
                        _ => {
                            fixed.push(' ');
                            fixed.push_str(tok);
                        }
                    }
                }
                corner += 1;
                clean.push_str(&fixed);
                clean.push('\n');
                continue;
            }
            _ => {}
        }
        clean.push_str(line);
        clean.push('\n');
    }
    let mut cursor = Cursor::new(clean.as_bytes());
    let reader = stl_io::create_stl_reader(&mut cursor).map_err(parse_error)?;
    let mut out = Vec::new();
    for tri in reader {
        let tri = tri.map_err(parse_error)?;
        out.push(tri.vertices.map(to_point));
    }
    for (f, c, axis, v) in nonfinite {
        if let Some(p) = out.get_mut(f).and_then(|t| t.get_mut(c)) {
            p.coords[axis.min(2)] = f64::from(v);
        }
    }
    Ok(out)
}

fn parse_error(e: std::io::Error) -> MeshError {
    MeshError::Parse {
        line: None,
        message: e.to_string(),
    }
}

fn to_point(v: stl_io::Vertex) -> Point3<f64> {
    Point3::new(f64::from(v.0[0]), f64::from(v.0[1]), f64::from(v.0[2]))
}

fn bits(p: &Point3<f64>) -> [u64; 3] {
    [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]
}

/// Merge corners closer than `rel_tol * diag` (first occurrence kept, file order).
fn weld(corners: &[[Point3<f64>; 3]], rel_tol: f64) -> TriMesh {
    let all: Vec<Point3<f64>> = corners.iter().flatten().copied().collect();
    let tol = rel_tol.max(0.0) * bbox_diagonal(&all);
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    let mut triangles = Vec::with_capacity(corners.len());
    let mut exact: HashMap<[u64; 3], usize> = HashMap::new();
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    let cell = |p: &Point3<f64>| -> [i64; 3] {
        // `as` saturates: no overflow on huge coordinates.
        [
            (p.x / tol).floor() as i64,
            (p.y / tol).floor() as i64,
            (p.z / tol).floor() as i64,
        ]
    };
    for tri in corners {
        let mut idx = [0usize; 3];
        for (k, p) in tri.iter().enumerate() {
            let finite = p.coords.iter().all(|c| c.is_finite());
            let found = if !finite {
                None
            } else if tol > 0.0 && tol.is_finite() {
                let c = cell(p);
                let mut best: Option<usize> = None;
                for dx in -1..=1i64 {
                    for dy in -1..=1i64 {
                        for dz in -1..=1i64 {
                            let key = [
                                c[0].saturating_add(dx),
                                c[1].saturating_add(dy),
                                c[2].saturating_add(dz),
                            ];
                            for &i in grid.get(&key).map_or(&[][..], |v| v.as_slice()) {
                                let close = vertices.get(i).is_some_and(|q| (q - p).norm() <= tol);
                                if close {
                                    best = Some(best.map_or(i, |b: usize| b.min(i)));
                                }
                            }
                        }
                    }
                }
                best
            } else {
                exact.get(&bits(p)).copied()
            };
            idx[k] = match found {
                Some(i) => i,
                None => {
                    let i = vertices.len();
                    vertices.push(*p);
                    if finite {
                        if tol > 0.0 && tol.is_finite() {
                            grid.entry(cell(p)).or_default().push(i);
                        } else {
                            exact.insert(bits(p), i);
                        }
                    }
                    i
                }
            };
        }
        triangles.push(idx);
    }
    TriMesh::from_parts_unchecked(vertices, triangles, None)
}

/// Encode `mesh` as STL (flat triangles; normals computed from the vertex order).
pub fn stl_bytes(mesh: &TriMesh, format: StlFormat) -> Result<Vec<u8>, MeshError> {
    let normals = mesh.normals();
    let tris: Vec<stl_io::Triangle> = (0..mesh.num_triangles())
        .filter_map(|t| {
            let pts = mesh.triangle_points(t)?;
            let n = normals.get(t)?;
            let nn = if n.iter().all(|c| c.is_finite()) {
                [n.x as f32, n.y as f32, n.z as f32]
            } else {
                [0.0; 3]
            };
            Some(stl_io::Triangle {
                normal: stl_io::Normal::new(nn),
                vertices: pts.map(|p| stl_io::Vertex::new([p.x as f32, p.y as f32, p.z as f32])),
            })
        })
        .collect();
    let mut out = Vec::new();
    match format {
        StlFormat::Binary => {
            stl_io::write_stl(&mut out, tris.iter()).map_err(|e| MeshError::io("<memory>", &e))?;
        }
        StlFormat::Ascii => {
            use std::fmt::Write;
            let mut s = String::from("solid janus\n");
            for t in &tris {
                let n = t.normal.0;
                // `{}` on f32 prints the shortest text that reads back to the same f32.
                let _ = writeln!(s, "  facet normal {} {} {}", n[0], n[1], n[2]);
                s.push_str("    outer loop\n");
                for v in &t.vertices {
                    let _ = writeln!(s, "      vertex {} {} {}", v.0[0], v.0[1], v.0[2]);
                }
                s.push_str("    endloop\n  endfacet\n");
            }
            s.push_str("endsolid janus\n");
            out = s.into_bytes();
        }
    }
    Ok(out)
}

/// Write `mesh` to an STL file (replaces an existing file; the CLI adds the no-overwrite rule).
pub fn write_stl(path: &Path, mesh: &TriMesh, format: StlFormat) -> Result<(), MeshError> {
    let bytes = stl_bytes(mesh, format)?;
    std::fs::write(path, bytes).map_err(|e| MeshError::io(path, &e))
}
