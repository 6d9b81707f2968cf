//! Element quality of local refinement over a sweep (`docs/mesh.md`, "Local refinement over a sweep"):
//! `janus study refine-scan`.
//!
//! Base meshes: icosahedron and octahedron spheres (levels 1-4), Janus-conforming spheres for chi in
//! {-0.9, -0.5, 0, 0.3, 0.9} (levels 1-4, uniform, and graded 2 and 4 at level 3). Centres: poles, a
//! generic point, a mesh vertex, and (Janus) points on the rim and 0.05 rad on either side of it.
//! Radii 0.5, 0.15 and 0.05; rounds `1..=max_rounds` (8 in the documented table). Per number of rounds:
//! the smallest minimum angle and the largest aspect ratio `R / (2r)` over the sweep (and where), and
//! the largest growth in triangle count. Every refined mesh is validated (closed, oriented, outward,
//! Euler characteristic 2, vertices on the sphere to 1e-14, cap tags conforming to the rim); a mesh that
//! is not is an error naming it.

use janus_core::MarkdownTable;
use janus_mesh::{
    janus_sphere, refine_near_point, sphere, validate, Cap, JanusOptions, MeshError, RefineOptions,
    Shape, SphereKind, SphereOptions, TriMesh, ValidateOptions,
};
use nalgebra::Point3;
use rayon::prelude::*;

use super::sections::Section;

/// Why the sweep failed.
#[derive(Debug, thiserror::Error)]
pub enum RefineScanError {
    /// Meshing or refinement failed.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A refined mesh broke an invariant.
    #[error("{case}: {what}")]
    Invalid {
        /// The base mesh, centre, radius and rounds.
        case: String,
        /// The invariant broken.
        what: String,
    },
}

fn sph(t: f64, p: f64) -> Point3<f64> {
    Point3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

struct Base {
    name: String,
    mesh: TriMesh,
    shape: Shape,
    centres: Vec<(&'static str, Point3<f64>)>,
}

fn bases() -> Result<Vec<Base>, MeshError> {
    let mut out = Vec::new();
    for kind in [SphereKind::Icosahedron, SphereKind::Octahedron] {
        for level in 1..=4 {
            let m = sphere(&SphereOptions { kind, level })?;
            let v0 = m.vertices()[5];
            out.push(Base {
                name: format!("{kind:?} L{level}"),
                mesh: m,
                shape: Shape::Sphere,
                centres: vec![
                    ("pole", sph(0.0, 0.0)),
                    ("generic", sph(1.1, 0.7)),
                    ("vertex", v0),
                    ("south", sph(2.5, -2.0)),
                ],
            });
        }
    }
    for chi in [-0.9, -0.5, 0.0, 0.3, 0.9f64] {
        let mut opts: Vec<(String, JanusOptions)> = (1..=4)
            .map(|l| (format!("L{l}"), JanusOptions::new(chi, l)))
            .collect();
        opts.push(("L3 g2".into(), JanusOptions::new(chi, 3).with_grading(2.0)));
        opts.push(("L3 g4".into(), JanusOptions::new(chi, 3).with_grading(4.0)));
        for (tag, o) in opts {
            let m = janus_sphere(&o)?;
            let tr = (-chi).acos();
            out.push(Base {
                name: format!("janus chi {chi} {tag}"),
                mesh: m,
                shape: Shape::JanusSphere { chi },
                centres: vec![
                    ("rim", sph(tr, 0.3)),
                    ("rim-0.05", sph(tr - 0.05, 1.3)),
                    ("rim+0.05", sph(tr + 0.05, -2.2)),
                    ("north", sph(0.0, 0.0)),
                    ("south", sph(std::f64::consts::PI, 0.0)),
                    ("generic", sph(1.1, 0.7)),
                ],
            });
        }
    }
    Ok(out)
}

/// The invariants every refined mesh keeps.
fn check(name: &str, r: &TriMesh, shape: &Shape) -> Result<(), RefineScanError> {
    let invalid = |what: String| RefineScanError::Invalid {
        case: name.to_string(),
        what,
    };
    let rep = validate(r, &ValidateOptions::default());
    if !rep.is_valid() {
        return Err(invalid(format!("{:?}", rep.errors)));
    }
    if r.euler_characteristic() != 2 {
        return Err(invalid(format!(
            "Euler characteristic {}",
            r.euler_characteristic()
        )));
    }
    if r.vertices()
        .iter()
        .any(|p| (p.coords.norm() - 1.0).abs() >= 1e-14)
    {
        return Err(invalid("vertex off the sphere".into()));
    }
    if let Shape::JanusSphere { chi } = *shape {
        for (t, tri) in r.triangles().iter().enumerate() {
            for &i in tri {
                let z = r.vertices()[i].z + chi;
                let ok = match r.cap(t) {
                    Some(Cap::Emitting) => z >= -1e-14,
                    Some(Cap::Absorbing) => z <= 1e-14,
                    None => false,
                };
                if !ok {
                    return Err(invalid(format!("cap tag of triangle {t}")));
                }
            }
        }
    }
    Ok(())
}

/// The worst refinement over the sweep at one number of rounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Worst {
    /// Smallest minimum angle (degrees) and where.
    pub angle: (f64, String),
    /// Largest aspect ratio `R / (2r)` and where.
    pub aspect: (f64, String),
    /// Largest triangles / base triangles and where.
    pub growth: (f64, String),
    /// Refined meshes at this number of rounds.
    pub runs: usize,
}

/// The sweep's result.
#[derive(Debug, Clone, PartialEq)]
pub struct RefineScan {
    /// Base meshes.
    pub bases: usize,
    /// `worst[k - 1]` for `k` rounds.
    pub worst: Vec<Worst>,
    /// Wall time (s).
    pub time_s: f64,
}

/// Run the sweep for rounds `1..=max_rounds` (the documented table uses 8), in parallel over the
/// (base, centre, radius) jobs; the worst cases are collected in job order (deterministic).
pub fn run(max_rounds: u32) -> Result<RefineScan, RefineScanError> {
    let t0 = std::time::Instant::now();
    let bases = bases()?;
    let jobs: Vec<(usize, usize, f64)> = bases
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            (0..c.centres.len()).flat_map(move |j| [0.5, 0.15, 0.05].map(|r| (i, j, r)))
        })
        .collect();
    // Per job, per round count: (name, min angle, max aspect, growth).
    let per_job: Vec<Vec<(String, f64, f64, f64)>> = jobs
        .par_iter()
        .map(|&(i, j, radius)| {
            let c = &bases[i];
            let (cname, centre) = &c.centres[j];
            (1..=max_rounds)
                .map(|levels| {
                    let opts = RefineOptions {
                        center: *centre,
                        radius,
                        levels,
                    };
                    let r = refine_near_point(&c.mesh, &c.shape, &opts)?;
                    let name = format!("{} at {cname} radius {radius} rounds {levels}", c.name);
                    check(&name, &r, &c.shape)?;
                    let q = r.quality();
                    let g = r.num_triangles() as f64 / c.mesh.num_triangles() as f64;
                    Ok((name, q.min_angle_deg, q.max_aspect_ratio, g))
                })
                .collect::<Result<Vec<_>, RefineScanError>>()
        })
        .collect::<Result<_, _>>()?;
    let blank = Worst {
        angle: (f64::INFINITY, String::new()),
        aspect: (0.0, String::new()),
        growth: (0.0, String::new()),
        runs: 0,
    };
    let mut worst = vec![blank; max_rounds as usize];
    for job in &per_job {
        for (w, (name, angle, aspect, growth)) in worst.iter_mut().zip(job) {
            w.runs += 1;
            if *growth > w.growth.0 {
                w.growth = (*growth, name.clone());
            }
            if *angle < w.angle.0 {
                w.angle = (*angle, name.clone());
            }
            if *aspect > w.aspect.0 {
                w.aspect = (*aspect, name.clone());
            }
        }
    }
    Ok(RefineScan {
        bases: bases.len(),
        worst,
        time_s: t0.elapsed().as_secs_f64(),
    })
}

/// The table of `docs/mesh.md`, preceded by the sweep's size and followed by where each worst case is.
pub fn sections(scan: &RefineScan) -> Vec<Section> {
    let runs: usize = scan.worst.iter().map(|w| w.runs).sum();
    let mut t = MarkdownTable::new([
        "rounds",
        "meshes",
        "min angle (deg)",
        "max aspect ratio R/(2r)",
        "max triangles / base",
    ]);
    for (k, w) in scan.worst.iter().enumerate() {
        t.row([
            (k + 1).to_string(),
            w.runs.to_string(),
            format!("{:.2}", w.angle.0),
            format!("{:.3}", w.aspect.0),
            format!("{:.1}", w.growth.0),
        ]);
    }
    vec![Section {
        heading: None,
        text: vec![
            format!(
                "{} base meshes, {runs} refined meshes, all valid ({:.1} s)",
                scan.bases, scan.time_s
            ),
            String::new(),
        ],
        table: t,
    }]
}

/// Where each round count's worst cases are, one line per round count.
pub fn worst_cases(scan: &RefineScan) -> String {
    let mut s = String::new();
    for (k, w) in scan.worst.iter().enumerate() {
        s.push_str(&format!(
            "rounds {}: min angle at {}; max aspect at {}; max growth at {}\n",
            k + 1,
            w.angle.1,
            w.aspect.1,
            w.growth.1
        ));
    }
    s
}
