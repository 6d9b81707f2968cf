//! Bad and extreme grids are refused while parsing, with the key, its line and the value: a range of
//! three numbers, extents that are not finite or absurd, sizes beyond the limit (with the memory
//! estimate), and the series check at fluid points inside the unit sphere around a mesh particle; a
//! byte-order mark is not part of the first name.

use janus_mesh::{read_stl, write_stl, StlFormat, StlReadOptions, TriMesh};
use janus_scene::scene::{MAX_GRID_AXIS_POINTS, MAX_GRID_EXTENT};
use janus_scene::{Scene, SceneError};
use nalgebra::Point3;
use std::path::{Path, PathBuf};

fn grid_scene(grid: &str) -> String {
    format!(
        "[particle]\nchi = 0.0\nbeta = -2.0\n\n[singularity]\nalpha = 5.0\nr = 3.0\n\n[outputs.grid]\n{grid}\n"
    )
}

fn invalid(src: &str) -> (String, usize, String) {
    match Scene::parse(src) {
        Err(SceneError::Invalid { key, line, reason }) => (key, line, reason),
        other => panic!("expected SceneError::Invalid, got {other:?}"),
    }
}

#[test]
fn a_range_of_three_numbers_is_an_error_naming_the_key_and_the_values() {
    let (key, line, reason) = invalid(&grid_scene(
        "x = [-3.5, 0, 2.0]\ny = [-2.0, 2.0]\nnx = 5\nny = 5",
    ));
    assert_eq!((key.as_str(), line), ("outputs.grid.x", 10));
    assert!(
        reason.contains("3 numbers") && reason.contains("-3.5"),
        "{reason}"
    );
    let (key, _, reason) = invalid(&grid_scene("x = [-2.0, 2.0]\ny = [1.0]\nnx = 5\nny = 5"));
    assert_eq!(key, "outputs.grid.y");
    assert!(reason.contains("1 numbers"), "{reason}");
    // The file reader gives the same typed error (the command line names the file).
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("janus-scene-limits");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("three.toml");
    std::fs::write(
        &file,
        grid_scene("x = [-3.5, 0, 2.0]\ny = [-2.0, 2.0]\nnx = 5\nny = 5"),
    )
    .unwrap();
    assert!(matches!(
        Scene::from_file(&file),
        Err(SceneError::Invalid { key, .. }) if key == "outputs.grid.x"
    ));
}

#[test]
fn absurd_or_non_finite_extents_are_refused() {
    for (x, what) in [
        ("[-1e160, 1e160]", "1e6"),
        ("[0.0, 2e6]", "1e6"),
        ("[nan, 1.0]", "finite"),
        ("[-inf, 1.0]", "finite"),
        ("[-1.7e308, 1.7e308]", "1e6"),
    ] {
        let (key, _, reason) = invalid(&grid_scene(&format!(
            "x = {x}\ny = [-2.0, 2.0]\nnx = 5\nny = 5"
        )));
        assert_eq!(key, "outputs.grid.x", "{x}");
        assert!(reason.contains(what), "{x}: {reason}");
    }
    assert_eq!(MAX_GRID_EXTENT, 1e6);
    // At the limit it is accepted.
    Scene::parse(&grid_scene(
        "x = [-1e6, 1e6]\ny = [-2.0, 2.0]\nnx = 5\nny = 5",
    ))
    .unwrap();
}

#[test]
fn huge_grids_are_refused_with_the_memory_estimate_and_the_limit() {
    let (key, _, reason) = invalid(&grid_scene(
        "x = [-2.0, 2.0]\ny = [-2.0, 2.0]\nnx = 100000\nny = 100000",
    ));
    assert_eq!(key, "outputs.grid.nx");
    // 1e10 points x 6 values (coordinates, status, concentration and its series check) x 8 bytes.
    assert!(reason.contains("1.0e10 points"), "{reason}");
    assert!(reason.contains("4.8e11 bytes"), "{reason}");
    assert!(
        reason.contains(&format!("{MAX_GRID_AXIS_POINTS} x {MAX_GRID_AXIS_POINTS}")),
        "{reason}"
    );
    let (key, _, reason) = invalid(&grid_scene(
        "x = [-2.0, 2.0]\ny = [-2.0, 2.0]\nnx = 5\nny = 9223372036854775807",
    ));
    assert_eq!(key, "outputs.grid.ny");
    assert!(reason.contains("bytes"), "{reason}");
    let (_, _, reason) = invalid(&grid_scene(
        "x = [-2.0, 2.0]\ny = [-2.0, 2.0]\nnx = -5\nny = 5",
    ));
    assert!(reason.contains("got -5"), "{reason}");
}

fn small_sphere_stl() -> PathBuf {
    let mesh_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../meshes/icosphere_l2.stl");
    let sphere = read_stl(&mesh_file, &StlReadOptions::default()).unwrap();
    let small: Vec<Point3<f64>> = sphere.vertices().iter().map(|p| p * 0.6).collect();
    let mesh = TriMesh::new(small, sphere.triangles().to_vec()).unwrap();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("janus-scene-limits");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("small-sphere.stl");
    write_stl(&path, &mesh, StlFormat::Binary).unwrap();
    path
}

/// A particle smaller than the unit sphere: grid points between it and the unit sphere are in the
/// fluid, where the series (the unit sphere's) is undefined. The default series check must not fail
/// in the run with the series' message twice and no key or file.
#[test]
fn series_check_inside_the_unit_sphere_around_a_mesh_particle_names_the_key_and_the_file() {
    let stl = small_sphere_stl();
    let src = |check: &str| {
        format!(
            "[particle]\nchi = 0.0\nbeta = -2.0\ntheta_over_pi = 0.3\nmesh = \"{}\"\n\n[singularity]\nalpha = 5.0\nr = 3.0\n\n[outputs.grid]\nx = [-1.0, 1.0]\ny = [-1.0, 1.0]\nnx = 11\nny = 11\n{check}",
            stl.display()
        )
    };
    let (key, line, reason) = invalid(&src(""));
    assert_eq!((key.as_str(), line), ("outputs.grid.series_check", 12));
    assert!(reason.contains(&stl.display().to_string()), "{reason}");
    assert!(reason.contains("series_check = false"), "{reason}");
    let e = Scene::parse(&src("")).unwrap_err().to_string();
    assert_eq!(e.matches("undefined").count(), 1, "{e}");
    let (key, line, _) = invalid(&src("series_check = true\n"));
    assert_eq!((key.as_str(), line), ("outputs.grid.series_check", 16));
    let scene = Scene::parse(&src("series_check = false\n")).unwrap();
    assert!(!scene.grid.unwrap().series_check);
}

/// A point at 1e160 sent the BEM field evaluation into 4^24 adaptive subdivisions: points beyond the
/// largest extent are refused while reading, with the line and the value.
#[test]
fn points_beyond_the_largest_extent_are_refused_while_reading() {
    let text = "x,y,z\n3,0,0\n1e160,0,0\n";
    match janus_scene::scene::parse_points_csv(text, Path::new("p.csv")) {
        Err(SceneError::Points { line, reason, .. }) => {
            assert_eq!(line, 3);
            assert!(
                reason.contains("1e160") && reason.contains("1e6"),
                "{reason}"
            );
        }
        other => panic!("expected SceneError::Points, got {other:?}"),
    }
    let edge = format!("x,y,z\n{MAX_GRID_EXTENT},0,0\n");
    assert!(janus_scene::scene::parse_points_csv(&edge, Path::new("p.csv")).is_ok());
}

/// A UTF-8 byte-order mark (as some editors write) at the start of a scene file or a points CSV is
/// not part of the first key or column name: both read as without it, with the same line numbers.
#[test]
fn a_byte_order_mark_is_not_part_of_the_first_name() {
    let src = grid_scene("x = [-2.0, 2.0]\ny = [-2.0, 2.0]\nnx = 5\nny = 5");
    let plain = Scene::parse(&src).unwrap();
    assert_eq!(Scene::parse(&format!("\u{feff}{src}")).unwrap(), plain);
    let (key, line, _) = invalid(&format!("\u{feff}{}", src.replace("nx = 5", "nx = 1")));
    assert_eq!((key.as_str(), line), ("outputs.grid.nx", 12));
    let points = janus_scene::scene::parse_points_csv("\u{feff}x,y,z\n3,0,0\n", Path::new("p.csv"));
    assert_eq!(points.unwrap(), vec![[3.0, 0.0, 0.0]]);
}
