//! The measured mesh tables of `docs/mesh.md`: `janus study mesh-table`.
//!
//! For flat (P1) and quadratic (6-node isoparametric) meshes of the unit sphere: the area and volume
//! errors `|exact - measured|` per level (exact `4 pi`, `4 pi / 3`) with the observed order
//! `log2(e_L / e_(L+1))` (the edge halves per level), for subdivided icosahedra and octahedra and the
//! Janus-conforming ring meshes at chi in {-0.9, -0.5, 0, 0.3, 0.9} (with the emitting cap's area error
//! against `2 pi (1 + chi)`); element quality (min angle, max aspect ratio `R / (2r)`) of each, of graded
//! Janus spheres and of one local refinement per round at a rim point; the prolate spheroid a = 1, c = 2
//! against its exact area.
//!
//! Tested by: `crates/cli/tests/commands/study.rs`
//! (`table_studies_write_their_markdown_and_never_overwrite`: a smoke run).

use janus_core::MarkdownTable;
use janus_mesh::{
    janus_sphere, refine_near_point, sphere, spheroid, spheroid_area, Cap, JanusOptions, MeshError,
    QuadMesh, RefineOptions, Shape, SphereKind, SphereOptions, SpheroidOptions, TriMesh,
};
use std::f64::consts::PI;

use super::sections::Section;

/// The balances of the Janus-sphere tables.
pub const CHIS: [f64; 5] = [-0.9, -0.5, 0.0, 0.3, 0.9];

fn order(prev: Option<f64>, e: f64) -> String {
    prev.map_or("-".to_string(), |p| format!("{:.3}", (p / e).log2()))
}

fn conv_table(name: &str, meshes: &[(u32, TriMesh)], shape: Shape) -> Result<Section, MeshError> {
    let mut t = MarkdownTable::new([
        "level",
        "triangles",
        "flat area err",
        "order",
        "flat vol err",
        "order",
        "quad area err",
        "order",
        "quad vol err",
        "order",
    ]);
    let mut prev: Option<[f64; 4]> = None;
    for (level, m) in meshes {
        let q = QuadMesh::from_flat(m, &shape)?;
        let e = [
            (4.0 * PI - m.area()).abs(),
            (4.0 * PI / 3.0 - m.volume()).abs(),
            (4.0 * PI - q.area()).abs(),
            (4.0 * PI / 3.0 - q.volume()).abs(),
        ];
        let mut row = vec![level.to_string(), m.num_triangles().to_string()];
        for k in 0..4 {
            row.push(format!("{:.3e}", e[k]));
            row.push(order(prev.map(|p| p[k]), e[k]));
        }
        t.row(row);
        prev = Some(e);
    }
    Ok(Section::headed(
        format!("{name}: area and volume error (exact 4 pi, 4 pi / 3)"),
        t,
    ))
}

/// Every table, levels `0..=max_level` (the documented tables use 6).
pub fn run(max_level: u32) -> Result<Vec<Section>, MeshError> {
    let mut out = Vec::new();
    for kind in [SphereKind::Icosahedron, SphereKind::Octahedron] {
        let meshes: Vec<(u32, TriMesh)> = (0..=max_level)
            .map(|level| sphere(&SphereOptions { kind, level }).map(|m| (level, m)))
            .collect::<Result<_, _>>()?;
        out.push(conv_table(
            &format!("{kind:?} sphere"),
            &meshes,
            Shape::Sphere,
        )?);
        let mut t = MarkdownTable::new(["level", "min angle (deg)", "max aspect ratio R/(2r)"]);
        for (level, m) in &meshes {
            let q = m.quality();
            t.row([
                level.to_string(),
                format!("{:.2}", q.min_angle_deg),
                format!("{:.3}", q.max_aspect_ratio),
            ]);
        }
        out.push(Section::bare(t));
    }
    for chi in CHIS {
        let meshes: Vec<(u32, TriMesh)> = (0..=max_level)
            .map(|level| janus_sphere(&JanusOptions::new(chi, level)).map(|m| (level, m)))
            .collect::<Result<_, _>>()?;
        out.push(conv_table(
            &format!("Janus sphere chi = {chi}"),
            &meshes,
            Shape::JanusSphere { chi },
        )?);
        let mut t = MarkdownTable::new([
            "level",
            "triangles",
            "min angle (deg)",
            "max aspect ratio",
            "emitting cap area err (flat)",
            "order",
            "(quadratic)",
            "order",
        ]);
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
            t.row([
                level.to_string(),
                m.num_triangles().to_string(),
                format!("{:.2}", q.min_angle_deg),
                format!("{:.3}", q.max_aspect_ratio),
                format!("{:.3e}", e[0]),
                order(prev.map(|p| p[0]), e[0]),
                format!("{:.3e}", e[1]),
                order(prev.map(|p| p[1]), e[1]),
            ]);
            prev = Some(e);
        }
        out.push(Section::bare(t));
    }
    let mut t = MarkdownTable::new(["grading", "triangles", "min angle", "max aspect"]);
    for g in [1.0, 2.0, 4.0] {
        let m = janus_sphere(&JanusOptions::new(0.3, 3).with_grading(g))?;
        let q = m.quality();
        t.row([
            g.to_string(),
            m.num_triangles().to_string(),
            format!("{:.2}", q.min_angle_deg),
            format!("{:.3}", q.max_aspect_ratio),
        ]);
    }
    out.push(Section::headed(
        "Graded Janus sphere (chi = 0.3, level 3)",
        t,
    ));
    let mut t = MarkdownTable::new([
        "grading",
        "level",
        "max triangles",
        "min angle",
        "max aspect",
    ]);
    for g in [2.0, 4.0, 8.0] {
        for level in 1..=max_level {
            let (mut n, mut a, mut r) = (0usize, f64::INFINITY, 0.0f64);
            for chi in CHIS {
                let m = janus_sphere(&JanusOptions::new(chi, level).with_grading(g))?;
                let q = m.quality();
                n = n.max(m.num_triangles());
                a = a.min(q.min_angle_deg);
                r = r.max(q.max_aspect_ratio);
            }
            t.row([
                g.to_string(),
                level.to_string(),
                n.to_string(),
                format!("{a:.2}"),
                format!("{r:.3}"),
            ]);
        }
    }
    out.push(Section::headed(
        "Graded Janus spheres, worst over chi in {-0.9, -0.5, 0, 0.3, 0.9}",
        t,
    ));
    let chi = 0.3f64;
    let rim = (-chi).acos();
    let mut t = MarkdownTable::new(["rounds", "triangles", "min angle", "max aspect", "min edge"]);
    let base = janus_sphere(&JanusOptions::new(chi, 3))?;
    for levels in 0..=8 {
        let opts = RefineOptions {
            center: nalgebra::Point3::new(
                rim.sin() * 0.3f64.cos(),
                rim.sin() * 0.3f64.sin(),
                rim.cos(),
            ),
            radius: 0.15,
            levels,
        };
        let m = refine_near_point(&base, &Shape::JanusSphere { chi }, &opts)?;
        let q = m.quality();
        t.row([
            levels.to_string(),
            m.num_triangles().to_string(),
            format!("{:.2}", q.min_angle_deg),
            format!("{:.3}", q.max_aspect_ratio),
            format!("{:.2e}", q.min_edge),
        ]);
    }
    out.push(Section::headed(
        "Local refinement at a rim point (chi = 0.3, level 3, radius 0.15)",
        t,
    ));
    let mut t = MarkdownTable::new([
        "level",
        "triangles",
        "area err",
        "order",
        "min angle",
        "max aspect",
    ]);
    let mut prev = None;
    for level in 0..=max_level {
        let m = spheroid(&SpheroidOptions {
            level,
            ..Default::default()
        })?;
        let q = m.quality();
        let e = (spheroid_area(1.0, 2.0) - m.area()).abs();
        t.row([
            level.to_string(),
            m.num_triangles().to_string(),
            format!("{e:.3e}"),
            order(prev, e),
            format!("{:.2}", q.min_angle_deg),
            format!("{:.3}", q.max_aspect_ratio),
        ]);
        prev = Some(e);
    }
    out.push(Section::headed(
        format!(
            "Spheroid a = 1, c = 2 (exact area {:.6})",
            spheroid_area(1.0, 2.0)
        ),
        t,
    ));
    Ok(out)
}
