//! The `c_series` column next to the singularity: the series at the points' own Cartesian positions,
//! against the exact Neumann image of the point source (`janus-exact`, whose difference from the source
//! is exact for such points) plus the isolated particle's field by the A6 series at converged truncation.

use janus_exact::point_source::neumann_image;
use janus_scene::{run, PointStatus, Scene};
use janus_series::activity_field;
use janus_series::JanusBalance;
use nalgebra::Vector3;
use std::path::Path;

const SCENE: &str = janus_scene_toml!(
    "",
    ["theta_over_pi = 0.3", "mesh_level = 1", "stokes_level = 1"],
    r#"[outputs.points]
file = "POINTS"
flow = false
"#
);

/// Points at 1e-3..1e-8 from the singularity (-3, 0, 0), in several directions (c_series was off by
/// 2e-3 relative at 1e-7 when the distance came from 1 + x with x = R-hat . n rounded).
#[test]
fn c_series_next_to_the_singularity_is_the_exact_image() {
    let mut text = String::from("x,y,z\n");
    let mut points = Vec::new();
    for k in 3..=8 {
        let d = 10f64.powi(-k);
        for w in [
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(0.6, -0.48, 0.64),
            Vector3::new(-0.36, 0.0, -0.8),
        ] {
            let p = Vector3::new(-3.0, 0.0, 0.0) + w * d;
            text += &format!("{:e},{:e},{:e}\n", p.x, p.y, p.z);
            points.push(p);
        }
    }
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("janus-scene-c-series");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("near.csv"), &text).unwrap();
    let file = dir.join("near.toml");
    std::fs::write(&file, SCENE.replace("POINTS", "near.csv")).unwrap();
    let scene = Scene::from_file(&file).unwrap();
    let res = run(&scene).unwrap();
    let p = res.points.as_ref().unwrap();
    let cs = p.c_series.as_ref().unwrap();
    let pa = &scene.particle;
    let balance = JanusBalance::new(pa.chi).unwrap();
    let source = Vector3::new(-3.0, 0.0, 0.0);
    let d_hat = Vector3::new(pa.theta.cos(), pa.theta.sin(), 0.0);
    for (k, q) in p.spec.points.iter().enumerate() {
        assert_eq!(p.status[k], PointStatus::Fluid, "point {k}");
        let x = Vector3::new(q[0], q[1], q[2]);
        // r_p = 3: the A6 series converges like 3^-n; 60 terms leave below 1e-28.
        let theta_s = x.cross(&d_hat).norm().atan2(x.dot(&d_hat));
        let (ca, _) = activity_field::series(balance, theta_s, 1.0 / x.norm(), 60);
        let direct = 5.0 / (x - source).norm();
        let want = 5.0 * neumann_image(&source, &x) + ca;
        assert!(
            (cs[k] - want).abs() <= 1e-14 * direct,
            "point {k} at {:e} from the singularity: {} against {want}",
            (x - source).norm(),
            cs[k]
        );
    }
}
