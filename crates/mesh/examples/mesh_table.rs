//! Prints the measured tables of `docs/mesh.md` (markdown): area and volume errors per level with the
//! observed order, for flat and quadratic spheres, and min angle / max aspect ratio of plain and
//! Janus-conforming spheres, graded spheres, and one local refinement per round. Run:
//! `cargo run --release -p janus-mesh --example mesh_table`.

use janus_mesh::{
    janus_sphere, refine_near_point, sphere, spheroid, spheroid_area, Cap, JanusOptions, MeshError,
    QuadMesh, RefineOptions, Shape, SphereKind, SphereOptions, SpheroidOptions, TriMesh,
};
use std::f64::consts::PI;

fn order(prev: Option<f64>, e: f64) -> String {
    prev.map_or("-".to_string(), |p| format!("{:.3}", (p / e).log2()))
}

fn conv_table(name: &str, meshes: &[(u32, TriMesh)], shape: Shape) -> Result<(), MeshError> {
    println!("\n### {name}: area and volume error (exact 4 pi, 4 pi / 3)\n");
    println!("| level | triangles | flat area err | order | flat vol err | order | quad area err | order | quad vol err | order |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut prev: Option<[f64; 4]> = None;
    for (level, m) in meshes {
        let q = QuadMesh::from_flat(m, &shape)?;
        let e = [
            (4.0 * PI - m.area()).abs(),
            (4.0 * PI / 3.0 - m.volume()).abs(),
            (4.0 * PI - q.area()).abs(),
            (4.0 * PI / 3.0 - q.volume()).abs(),
        ];
        print!("| {level} | {} ", m.num_triangles());
        for k in 0..4 {
            print!("| {:.3e} | {} ", e[k], order(prev.map(|p| p[k]), e[k]));
        }
        println!("|");
        prev = Some(e);
    }
    Ok(())
}

fn main() -> Result<(), MeshError> {
    for kind in [SphereKind::Icosahedron, SphereKind::Octahedron] {
        let meshes: Vec<(u32, TriMesh)> = (0..=6)
            .map(|level| sphere(&SphereOptions { kind, level }).map(|m| (level, m)))
            .collect::<Result<_, _>>()?;
        conv_table(&format!("{kind:?} sphere"), &meshes, Shape::Sphere)?;
        println!("\n| level | min angle (deg) | max aspect ratio R/(2r) |\n|---|---|---|");
        for (level, m) in &meshes {
            let q = m.quality();
            println!(
                "| {level} | {:.2} | {:.3} |",
                q.min_angle_deg, q.max_aspect_ratio
            );
        }
    }
    for chi in [-0.9, -0.5, 0.0, 0.3, 0.9] {
        let meshes: Vec<(u32, TriMesh)> = (0..=6)
            .map(|level| janus_sphere(&JanusOptions::new(chi, level)).map(|m| (level, m)))
            .collect::<Result<_, _>>()?;
        conv_table(
            &format!("Janus sphere chi = {chi}"),
            &meshes,
            Shape::JanusSphere { chi },
        )?;
        println!("\n| level | triangles | min angle (deg) | max aspect ratio | emitting cap area err (flat) | order | (quadratic) | order |");
        println!("|---|---|---|---|---|---|---|---|");
        let mut prev: Option<[f64; 2]> = None;
        for (level, m) in &meshes {
            let q = m.quality();
            let qm = QuadMesh::from_flat(m, &Shape::JanusSphere { chi })?;
            let fa = m.triangle_areas();
            let qa = qm.triangle_areas();
            let cap_sum = |a: &[f64]| -> f64 {
                a.iter()
                    .enumerate()
                    .filter(|(t, _)| m.cap(*t) == Some(Cap::Emitting))
                    .map(|(_, x)| x)
                    .sum()
            };
            let exact = 2.0 * PI * (1.0 + chi);
            let e = [(exact - cap_sum(&fa)).abs(), (exact - cap_sum(&qa)).abs()];
            println!(
                "| {level} | {} | {:.2} | {:.3} | {:.3e} | {} | {:.3e} | {} |",
                m.num_triangles(),
                q.min_angle_deg,
                q.max_aspect_ratio,
                e[0],
                order(prev.map(|p| p[0]), e[0]),
                e[1],
                order(prev.map(|p| p[1]), e[1])
            );
            prev = Some(e);
        }
    }
    println!("\n### Graded Janus sphere (chi = 0.3, level 3)\n\n| grading | triangles | min angle | max aspect |\n|---|---|---|---|");
    for g in [1.0, 2.0, 4.0] {
        let m = janus_sphere(&JanusOptions::new(0.3, 3).with_grading(g))?;
        let q = m.quality();
        println!(
            "| {g} | {} | {:.2} | {:.3} |",
            m.num_triangles(),
            q.min_angle_deg,
            q.max_aspect_ratio
        );
    }
    println!("\n### Graded Janus spheres, worst over chi in {{-0.9, -0.5, 0, 0.3, 0.9}}\n\n| grading | level | max triangles | min angle | max aspect |\n|---|---|---|---|---|");
    for g in [2.0, 4.0, 8.0] {
        for level in 1..=6 {
            let (mut n, mut a, mut r) = (0usize, f64::INFINITY, 0.0f64);
            for chi in [-0.9, -0.5, 0.0, 0.3, 0.9] {
                let m = janus_sphere(&JanusOptions::new(chi, level).with_grading(g))?;
                let q = m.quality();
                n = n.max(m.num_triangles());
                a = a.min(q.min_angle_deg);
                r = r.max(q.max_aspect_ratio);
            }
            println!("| {g} | {level} | {n} | {a:.2} | {r:.3} |");
        }
    }
    let chi = 0.3f64;
    let t = (-chi).acos();
    println!("\n### Local refinement at a rim point (chi = 0.3, level 3, radius 0.15)\n\n| rounds | triangles | min angle | max aspect | min edge |\n|---|---|---|---|---|");
    let base = janus_sphere(&JanusOptions::new(chi, 3))?;
    for levels in 0..=8 {
        let opts = RefineOptions {
            center: nalgebra::Point3::new(t.sin() * 0.3f64.cos(), t.sin() * 0.3f64.sin(), t.cos()),
            radius: 0.15,
            levels,
        };
        let m = refine_near_point(&base, &Shape::JanusSphere { chi }, &opts)?;
        let q = m.quality();
        println!(
            "| {levels} | {} | {:.2} | {:.3} | {:.2e} |",
            m.num_triangles(),
            q.min_angle_deg,
            q.max_aspect_ratio,
            q.min_edge
        );
    }
    println!("\n### Spheroid a = 1, c = 2 (exact area {:.6})\n\n| level | triangles | area err | order | min angle | max aspect |\n|---|---|---|---|---|---|", spheroid_area(1.0, 2.0));
    let mut prev = None;
    for level in 0..=6 {
        let m = spheroid(&SpheroidOptions {
            level,
            ..Default::default()
        })?;
        let q = m.quality();
        let e = (spheroid_area(1.0, 2.0) - m.area()).abs();
        println!(
            "| {level} | {} | {:.3e} | {} | {:.2} | {:.3} |",
            m.num_triangles(),
            e,
            order(prev, e),
            q.min_angle_deg,
            q.max_aspect_ratio
        );
        prev = Some(e);
    }
    Ok(())
}
