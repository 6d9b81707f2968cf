//! The worst triangles of one local refinement of a Janus sphere, for diagnosis:
//! `cargo run --release -p janus-mesh --example refine_worst -- CHI LEVEL DTHETA PHI RADIUS ROUNDS`
//! (the centre is at polar angle `acos(-chi) + DTHETA`, azimuth `PHI`).
#![allow(missing_docs, clippy::unwrap_used)]
use janus_mesh::*;
use nalgebra::Point3;

fn sph(t: f64, p: f64) -> Point3<f64> {
    Point3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    if a.len() < 6 {
        eprintln!("usage: refine_worst CHI LEVEL DTHETA PHI RADIUS ROUNDS");
        std::process::exit(2);
    }
    let (chi, level, dt, phi, radius, levels) = (a[0], a[1] as u32, a[2], a[3], a[4], a[5] as u32);
    let m = janus_sphere(&JanusOptions::new(chi, level)).unwrap();
    let c = sph((-chi).acos() + dt, phi);
    let shape = Shape::JanusSphere { chi };
    let opts = RefineOptions {
        center: c,
        radius,
        levels,
    };
    let r = refine_near_point(&m, &shape, &opts).unwrap();
    let vt = r.vertex_triangles();
    let mut worst: Vec<(f64, usize)> = (0..r.num_triangles())
        .map(|t| {
            let [p, q, s] = r.triangle_points(t).unwrap();
            let an = quality::triangle_angles_deg(&p, &q, &s);
            (an[0].min(an[1]).min(an[2]), t)
        })
        .collect();
    worst.sort_by(|x, y| x.0.total_cmp(&y.0));
    println!(
        "triangles {} min angle {:.2}",
        r.num_triangles(),
        worst[0].0
    );
    for &(ang, t) in worst.iter().take(4) {
        let tri = r.triangles()[t];
        let pts = r.triangle_points(t).unwrap();
        let an = quality::triangle_angles_deg(&pts[0], &pts[1], &pts[2]);
        println!(
            "  t{t} {tri:?} {:?} angles {:.1} {:.1} {:.1} min {ang:.2}",
            r.cap(t),
            an[0],
            an[1],
            an[2]
        );
        for (i, p) in tri.iter().zip(pts) {
            println!(
                "     v{i} z+chi {:+.4} dist {:.4} valence {} {}",
                p.z + chi,
                (p - c).norm(),
                vt[*i].len(),
                if *i < m.num_vertices() {
                    "input"
                } else {
                    "new"
                }
            );
        }
    }
}
