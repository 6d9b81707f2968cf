#![allow(missing_docs)]
use janus_mesh::*;
fn main() {
    for chi in [-0.9, -0.5, 0.0, 0.3, 0.9] {
        for level in 0..=6 {
            let m = janus_sphere(&JanusOptions::new(chi, level)).unwrap();
            let q = m.quality();
            let a = m.area();
            let qm = QuadMesh::from_flat(&m, &Shape::JanusSphere { chi }).unwrap();
            println!("chi {chi} L{level} nt {} minang {:.2} asp {:.3} area err {:.3e} quad err {:.3e} euler {}", m.num_triangles(), q.min_angle_deg, q.max_aspect_ratio, (a-4.0*std::f64::consts::PI).abs(), (qm.area()-4.0*std::f64::consts::PI).abs(), m.euler_characteristic());
        }
    }
}
