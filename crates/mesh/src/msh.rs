//! Gmsh `.msh` version 4.1 ASCII for quadratic meshes: 6-node triangles (Gmsh element type 9).
//!
//! Writing: all nodes in one block (classified on surface 1), node tags `1..=n` in [`QuadMesh::nodes`]
//! order; element tags `1..=m` in triangle order. A cap-tagged mesh gets two surface entities, 1 =
//! emitting and 2 = absorbing, with physical groups of the same tags named `"emitting"` and
//! `"absorbing"`; elements keep their order within each entity block (emitting block first).
//! Coordinates are written in shortest round-trip form, so a write-read round trip is exact.
//!
//! Reading: `$MeshFormat` 4.1 ASCII, `$PhysicalNames`, `$Entities`, `$Nodes` (non-parametric),
//! `$Elements`; other sections are skipped. Only type-9 elements are kept (points and lines are
//! skipped); caps are restored from the physical names `emitting` / `absorbing`. Node order follows the
//! file's node tags; every problem is a [`MeshError::Parse`] with its line.
//!
//! Tested by: `crates/mesh/tests/lib.rs` (`msh_round_trip_is_exact_and_keeps_caps`;
//! `bad_msh_is_an_error_not_a_panic`).

use crate::{Cap, MeshError, QuadMesh};
use nalgebra::Point3;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// Gmsh's element type of the 6-node triangle.
pub const GMSH_TRIANGLE6: u32 = 9;

/// Encode a quadratic mesh as Gmsh 4.1 ASCII text.
pub fn msh_string(mesh: &QuadMesh) -> String {
    let mut s = String::new();
    s.push_str("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
    let nodes = mesh.nodes();
    let (lo, hi) = bbox(nodes);
    let bb = format!(
        "{:e} {:e} {:e} {:e} {:e} {:e}",
        lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
    );
    // Blocks: (entity tag, triangle indices).
    let blocks: Vec<(usize, Vec<usize>)> = match mesh.caps() {
        Some(caps) => {
            s.push_str(
                "$PhysicalNames\n2\n2 1 \"emitting\"\n2 2 \"absorbing\"\n$EndPhysicalNames\n",
            );
            s.push_str("$Entities\n0 0 2 0\n");
            let _ = writeln!(s, "1 {bb} 1 1 0");
            let _ = writeln!(s, "2 {bb} 1 2 0");
            s.push_str("$EndEntities\n");
            let pick = |c: Cap| {
                (0..caps.len())
                    .filter(|&t| caps.get(t) == Some(&c))
                    .collect()
            };
            vec![(1, pick(Cap::Emitting)), (2, pick(Cap::Absorbing))]
        }
        None => {
            s.push_str("$Entities\n0 0 1 0\n");
            let _ = writeln!(s, "1 {bb} 0 0");
            s.push_str("$EndEntities\n");
            vec![(1, (0..mesh.num_triangles()).collect())]
        }
    };
    let n = nodes.len();
    let _ = writeln!(s, "$Nodes\n1 {n} 1 {n}\n2 1 0 {n}");
    for i in 1..=n {
        let _ = writeln!(s, "{i}");
    }
    for p in nodes {
        let _ = writeln!(s, "{:e} {:e} {:e}", p.x, p.y, p.z);
    }
    s.push_str("$EndNodes\n");
    let m = mesh.num_triangles();
    let _ = writeln!(s, "$Elements\n{} {m} 1 {m}", blocks.len());
    let mut tag = 1usize;
    for (entity, tris) in &blocks {
        let _ = writeln!(s, "2 {entity} {GMSH_TRIANGLE6} {}", tris.len());
        for &t in tris {
            if let Some(tri) = mesh.triangles().get(t) {
                let _ = write!(s, "{tag}");
                for &i in tri {
                    let _ = write!(s, " {}", i + 1);
                }
                s.push('\n');
                tag += 1;
            }
        }
    }
    s.push_str("$EndElements\n");
    s
}

/// Write a quadratic mesh as a Gmsh 4.1 ASCII file (replaces an existing file).
pub fn write_msh(path: &Path, mesh: &QuadMesh) -> Result<(), MeshError> {
    std::fs::write(path, msh_string(mesh)).map_err(|e| MeshError::io(path, &e))
}

/// Read a quadratic mesh from a Gmsh 4.1 ASCII file.
pub fn read_msh(path: &Path) -> Result<QuadMesh, MeshError> {
    let text = std::fs::read_to_string(path).map_err(|e| MeshError::io(path, &e))?;
    parse_msh(&text)
}

fn bbox(nodes: &[Point3<f64>]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in nodes {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if nodes.is_empty() {
        ([0.0; 3], [0.0; 3])
    } else {
        (lo, hi)
    }
}

/// Whitespace tokens with their 1-based line numbers.
struct Tokens<'a> {
    toks: Vec<(usize, &'a str)>,
    pos: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Self {
        let toks = text
            .lines()
            .enumerate()
            .flat_map(|(l, line)| line.split_whitespace().map(move |t| (l + 1, t)))
            .collect();
        Tokens { toks, pos: 0 }
    }
    fn line(&self) -> Option<usize> {
        self.toks
            .get(self.pos)
            .or_else(|| self.toks.last())
            .map(|t| t.0)
    }
    fn err(&self, message: impl Into<String>) -> MeshError {
        MeshError::Parse {
            line: self.line(),
            message: message.into(),
        }
    }
    fn next(&mut self) -> Result<&'a str, MeshError> {
        let t = self
            .toks
            .get(self.pos)
            .map(|t| t.1)
            .ok_or_else(|| self.err("unexpected end of file"))?;
        self.pos += 1;
        Ok(t)
    }
    fn peek(&self) -> Option<&'a str> {
        self.toks.get(self.pos).map(|t| t.1)
    }
    fn usize(&mut self) -> Result<usize, MeshError> {
        let t = self.next()?;
        t.parse::<usize>().map_err(|_| {
            self.pos -= 1;
            self.err(format!("expected a non-negative integer, found {t:?}"))
        })
    }
    fn i64(&mut self) -> Result<i64, MeshError> {
        let t = self.next()?;
        t.parse::<i64>().map_err(|_| {
            self.pos -= 1;
            self.err(format!("expected an integer, found {t:?}"))
        })
    }
    fn f64(&mut self) -> Result<f64, MeshError> {
        let t = self.next()?;
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => {
                self.pos -= 1;
                Err(self.err(format!("expected a finite number, found {t:?}")))
            }
        }
    }
    fn expect(&mut self, what: &str) -> Result<(), MeshError> {
        let t = self.next()?;
        if t == what {
            Ok(())
        } else {
            self.pos -= 1;
            Err(self.err(format!("expected {what}, found {t:?}")))
        }
    }
    fn skip(&mut self, n: usize) -> Result<(), MeshError> {
        for _ in 0..n {
            self.next()?;
        }
        Ok(())
    }
}

/// Nodes per element for the Gmsh element types this reader can skip or keep.
fn nodes_per_element(kind: u32) -> Option<usize> {
    match kind {
        1 => Some(2),
        2 => Some(3),
        3 | 4 => Some(4),
        8 => Some(3),
        9 => Some(6),
        11 => Some(10),
        15 => Some(1),
        _ => None,
    }
}

/// Parse Gmsh 4.1 ASCII text into a quadratic mesh.
pub fn parse_msh(text: &str) -> Result<QuadMesh, MeshError> {
    let mut tk = Tokens::new(text);
    let mut version_ok = false;
    let mut names: HashMap<i64, String> = HashMap::new();
    let mut surface_phys: HashMap<i64, Vec<i64>> = HashMap::new();
    let mut node_index: HashMap<usize, usize> = HashMap::new();
    let mut nodes: Vec<Point3<f64>> = Vec::new();
    let mut elems: Vec<([usize; 6], i64)> = Vec::new();
    while let Some(section) = tk.peek() {
        tk.next()?;
        match section {
            "$MeshFormat" => {
                let v = tk.next()?;
                if v != "4.1" {
                    return Err(tk.err(format!("unsupported msh version {v}, expected 4.1")));
                }
                if tk.usize()? != 0 {
                    return Err(tk.err("binary msh files are not supported"));
                }
                tk.usize()?;
                tk.expect("$EndMeshFormat")?;
                version_ok = true;
            }
            "$PhysicalNames" => {
                let n = tk.usize()?;
                for _ in 0..n {
                    let _dim = tk.usize()?;
                    let tag = tk.i64()?;
                    // Names are quoted and may contain spaces.
                    let mut name = tk.next()?.to_string();
                    while !(name.len() >= 2 && name.ends_with('"')) {
                        name.push(' ');
                        name.push_str(tk.next()?);
                    }
                    names.insert(tag, name.trim_matches('"').to_string());
                }
                tk.expect("$EndPhysicalNames")?;
            }
            "$Entities" => {
                let (np, nc, ns, nv) = (tk.usize()?, tk.usize()?, tk.usize()?, tk.usize()?);
                for _ in 0..np {
                    tk.skip(4)?;
                    let k = tk.usize()?;
                    tk.skip(k)?;
                }
                for dim in [1, 2, 3] {
                    let count = [nc, ns, nv][dim - 1];
                    for _ in 0..count {
                        let tag = tk.i64()?;
                        tk.skip(6)?;
                        let k = tk.usize()?;
                        let mut phys = Vec::new();
                        for _ in 0..k {
                            phys.push(tk.i64()?);
                        }
                        let b = tk.usize()?;
                        tk.skip(b)?;
                        if dim == 2 {
                            surface_phys.insert(tag, phys);
                        }
                    }
                }
                tk.expect("$EndEntities")?;
            }
            "$Nodes" => {
                let blocks = tk.usize()?;
                let _total = tk.usize()?;
                tk.skip(2)?;
                for _ in 0..blocks {
                    let _dim = tk.usize()?;
                    let _tag = tk.i64()?;
                    if tk.usize()? != 0 {
                        return Err(tk.err("parametric nodes are not supported"));
                    }
                    let n = tk.usize()?;
                    let mut tags = Vec::with_capacity(n.min(1 << 20));
                    for _ in 0..n {
                        tags.push(tk.usize()?);
                    }
                    for tag in tags {
                        let p = Point3::new(tk.f64()?, tk.f64()?, tk.f64()?);
                        if node_index.insert(tag, nodes.len()).is_some() {
                            return Err(tk.err(format!("node tag {tag} appears twice")));
                        }
                        nodes.push(p);
                    }
                }
                tk.expect("$EndNodes")?;
            }
            "$Elements" => {
                let blocks = tk.usize()?;
                tk.skip(3)?;
                for _ in 0..blocks {
                    let _dim = tk.usize()?;
                    let entity = tk.i64()?;
                    let kind = tk.usize()?;
                    let n = tk.usize()?;
                    let kind32 = u32::try_from(kind).unwrap_or(u32::MAX);
                    let Some(per) = nodes_per_element(kind32) else {
                        return Err(tk.err(format!("unsupported element type {kind}")));
                    };
                    for _ in 0..n {
                        let _tag = tk.usize()?;
                        if kind32 == GMSH_TRIANGLE6 {
                            let mut e = [0usize; 6];
                            for slot in &mut e {
                                let tag = tk.usize()?;
                                *slot = *node_index.get(&tag).ok_or_else(|| {
                                    tk.err(format!("element refers to unknown node tag {tag}"))
                                })?;
                            }
                            elems.push((e, entity));
                        } else {
                            tk.skip(per)?;
                        }
                    }
                }
                tk.expect("$EndElements")?;
            }
            other if other.starts_with('$') => {
                let end = format!("$End{}", &other[1..]);
                while tk.next()? != end {}
            }
            other => return Err(tk.err(format!("expected a section header, found {other:?}"))),
        }
    }
    if !version_ok {
        return Err(MeshError::Parse {
            line: Some(1),
            message: "missing $MeshFormat".into(),
        });
    }
    if elems.is_empty() {
        return Err(MeshError::Empty);
    }
    let cap_of = |entity: i64| -> Option<Cap> {
        surface_phys
            .get(&entity)?
            .iter()
            .find_map(|p| match names.get(p)?.as_str() {
                "emitting" => Some(Cap::Emitting),
                "absorbing" => Some(Cap::Absorbing),
                _ => None,
            })
    };
    let caps: Option<Vec<Cap>> = elems.iter().map(|(_, ent)| cap_of(*ent)).collect();
    let mesh = QuadMesh::new(nodes, elems.into_iter().map(|(e, _)| e).collect())?;
    match caps {
        Some(c) => mesh.with_caps(c),
        None => Ok(mesh),
    }
}
