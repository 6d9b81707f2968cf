//! Element quality of local refinement over a sweep: `cargo run --release -p janus-mesh --example refine_scan`.
//!
//! Base meshes: icosahedron and octahedron spheres (levels 1-4), Janus-conforming spheres for chi in
//! {-0.9, -0.5, 0, 0.3, 0.9} (levels 1-4, uniform, and graded 2 and 4 at level 3). Centres: poles, a
//! generic point, a mesh vertex, and (Janus) points on the rim and 0.05 rad on either side of it.
//! Radii 0.5, 0.15 and 0.05; rounds 1-8. Prints, per number of rounds, the smallest minimum angle and
//! the largest aspect ratio R/(2r) over the sweep (and where), the growth in triangle count, and the
//! Markdown table used in docs/mesh.md. Every refined mesh is also validated (closed, oriented, outward,
//! rim vertices exact, cap tags conforming, vertices on the sphere).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]
use janus_mesh::*;
use nalgebra::Point3;
use std::sync::Mutex;

fn sph(t: f64, p: f64) -> Point3<f64> {
    Point3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

struct Case {
    name: String,
    mesh: TriMesh,
    shape: Shape,
    centres: Vec<(String, Point3<f64>)>,
}

fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for kind in [SphereKind::Icosahedron, SphereKind::Octahedron] {
        for level in 1..=4 {
            let m = sphere(&SphereOptions { kind, level }).unwrap();
            let v0 = m.vertices()[5];
            out.push(Case {
                name: format!("{kind:?} L{level}"),
                mesh: m,
                shape: Shape::Sphere,
                centres: vec![
                    ("pole".into(), sph(0.0, 0.0)),
                    ("generic".into(), sph(1.1, 0.7)),
                    ("vertex".into(), v0),
                    ("south".into(), sph(2.5, -2.0)),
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
            let m = janus_sphere(&o).unwrap();
            let tr = (-chi).acos();
            out.push(Case {
                name: format!("janus chi {chi} {tag}"),
                mesh: m,
                shape: Shape::JanusSphere { chi },
                centres: vec![
                    ("rim".into(), sph(tr, 0.3)),
                    ("rim-0.05".into(), sph(tr - 0.05, 1.3)),
                    ("rim+0.05".into(), sph(tr + 0.05, -2.2)),
                    ("north".into(), sph(0.0, 0.0)),
                    ("south".into(), sph(std::f64::consts::PI, 0.0)),
                    ("generic".into(), sph(1.1, 0.7)),
                ],
            });
        }
    }
    out
}

/// Checks that must hold for every refined mesh; panics with the case name otherwise.
fn check(name: &str, r: &TriMesh, shape: &Shape) {
    let rep = validate(r, &ValidateOptions::default());
    assert!(rep.is_valid(), "{name}: {:?}", rep.errors);
    assert_eq!(r.euler_characteristic(), 2, "{name}");
    for p in r.vertices() {
        assert!((p.coords.norm() - 1.0).abs() < 1e-14, "{name}: off sphere");
    }
    if let Shape::JanusSphere { chi } = *shape {
        for (t, tri) in r.triangles().iter().enumerate() {
            for &i in tri {
                let z = r.vertices()[i].z + chi;
                match r.cap(t).unwrap() {
                    Cap::Emitting => assert!(z >= -1e-14, "{name}: cap"),
                    Cap::Absorbing => assert!(z <= 1e-14, "{name}: cap"),
                }
            }
        }
    }
}

const ROUNDS: u32 = 8;

#[derive(Clone)]
struct Worst {
    angle: f64,
    angle_at: String,
    aspect: f64,
    aspect_at: String,
    growth: f64,
    growth_at: String,
    runs: usize,
}

fn main() {
    let t0 = std::time::Instant::now();
    let cases = cases();
    let blank = Worst {
        angle: f64::INFINITY,
        angle_at: String::new(),
        aspect: 0.0,
        aspect_at: String::new(),
        growth: 0.0,
        growth_at: String::new(),
        runs: 0,
    };
    let worst = Mutex::new(vec![blank; ROUNDS as usize + 1]);
    let jobs: Vec<(usize, usize, f64)> = cases
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            (0..c.centres.len()).flat_map(move |j| [0.5, 0.15, 0.05].map(|r| (i, j, r)))
        })
        .collect();
    let next = Mutex::new(0usize);
    let threads = std::thread::available_parallelism().map_or(4, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let job = {
                    let mut n = next.lock().unwrap();
                    let j = *n;
                    *n += 1;
                    j
                };
                let Some(&(i, j, radius)) = jobs.get(job) else {
                    break;
                };
                let c = &cases[i];
                let (cname, centre) = &c.centres[j];
                for levels in 1..=ROUNDS {
                    let opts = RefineOptions {
                        center: *centre,
                        radius,
                        levels,
                    };
                    let r = refine_near_point(&c.mesh, &c.shape, &opts).unwrap();
                    let name = format!("{} at {cname} radius {radius} rounds {levels}", c.name);
                    check(&name, &r, &c.shape);
                    let q = r.quality();
                    let g = r.num_triangles() as f64 / c.mesh.num_triangles() as f64;
                    let mut w = worst.lock().unwrap();
                    let w = &mut w[levels as usize];
                    w.runs += 1;
                    if g > w.growth {
                        w.growth = g;
                        w.growth_at.clone_from(&name);
                    }
                    if q.min_angle_deg < w.angle {
                        w.angle = q.min_angle_deg;
                        w.angle_at.clone_from(&name);
                    }
                    if q.max_aspect_ratio > w.aspect {
                        w.aspect = q.max_aspect_ratio;
                        w.aspect_at = name;
                    }
                }
            });
        }
    });
    let worst = worst.into_inner().unwrap();
    let runs: usize = worst.iter().map(|w| w.runs).sum();
    println!(
        "{} base meshes, {runs} refined meshes, all valid ({:.1} s)\n",
        cases.len(),
        t0.elapsed().as_secs_f64()
    );
    println!(
        "| rounds | meshes | min angle (deg) | max aspect ratio R/(2r) | max triangles / base |"
    );
    println!("|---|---|---|---|---|");
    for (k, w) in worst.iter().enumerate().skip(1) {
        println!(
            "| {k} | {} | {:.2} | {:.3} | {:.1} |",
            w.runs, w.angle, w.aspect, w.growth
        );
    }
    println!();
    for (k, w) in worst.iter().enumerate().skip(1) {
        println!(
            "rounds {k}: min angle at {}; max aspect at {}; max growth at {}",
            w.angle_at, w.aspect_at, w.growth_at
        );
    }
}
