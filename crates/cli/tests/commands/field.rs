//! `janus field` and `janus bem flow`: the files of a scene, every scene parsed and every output path
//! checked before the first is computed, nothing overwritten without `--force`, figures checked
//! against the memory limit.

use super::janus;
use std::path::Path;
use std::process::Output;
use std::sync::LazyLock;

/// The scene-file text of these tests: a level-1 particle (chi 0, beta 1) with the `particle` lines
/// after its mesh level, a source (alpha 2 at R 3), the velocities, and a grid of `n x n` points over
/// `[-2, 2]^2` with the `grid` lines after its size.
fn test_scene(title: &str, particle: &str, n: usize, grid: &str) -> String {
    format!(
        "\ntitle = \"{title}\"\n[particle]\nchi = 0.0\nbeta = 1.0\nmesh_level = 1\n{particle}\
         [singularity]\nalpha = 2.0\nr = 3.0\n[outputs]\nvelocities = true\n[outputs.grid]\n\
         x = [-2.0, 2.0]\ny = [-2.0, 2.0]\nnx = {n}\nny = {n}\n{grid}"
    )
}

static SCENE: LazyLock<String> = LazyLock::new(|| test_scene("cli test", "", 9, ""));

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `janus field SCENES --out out extra` in `dir` (with `--panel 300` unless `extra` sets it): its exit
/// code and stderr.
fn field(dir: &Path, scenes: &[&str], extra: &[&str]) -> (Option<i32>, String) {
    let mut args = vec!["field"];
    args.extend_from_slice(scenes);
    args.extend_from_slice(&["--out", "out"]);
    if !extra.contains(&"--panel") {
        args.extend_from_slice(&["--panel", "300"]);
    }
    args.extend_from_slice(extra);
    let o = janus(dir, &args);
    (o.status.code(), stderr(&o))
}

#[test]
fn field_writes_the_outputs_and_refuses_to_overwrite() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("s.toml"), &*SCENE).unwrap();
    assert_eq!(field(d, &["s.toml"], &[]).0, Some(0));
    for ext in ["csv", "vtk", "png", "svg", "md"] {
        assert!(d.join("out").join(format!("s.{ext}")).exists(), "{ext}");
    }
    let (code, e) = field(d, &["s.toml"], &[]);
    assert_eq!(code, Some(2));
    assert!(e.contains("--force"), "{e}");
    std::fs::write(d.join("s2.toml"), &*SCENE).unwrap();
    let (code, e) = field(
        d,
        &["s.toml", "s2.toml"],
        &["--force", "--combined", "both"],
    );
    assert_eq!(code, Some(0), "{e}");
    assert!(d.join("out/both.png").exists() && d.join("out/both.svg").exists());
    // A velocities-only scene writes only the summary.
    std::fs::write(
        d.join("v.toml"),
        SCENE.split("[outputs.grid]").next().unwrap(),
    )
    .unwrap();
    assert_eq!(field(d, &["v.toml"], &[]).0, Some(0));
    assert!(d.join("out/v.md").exists());
    assert!(!d.join("out/v.csv").exists());
    // Errors name the key and the line.
    std::fs::write(
        d.join("s.toml"),
        SCENE.replace("beta = 1.0", "beta = 1.0\ncolour = 2"),
    )
    .unwrap();
    let (code, e) = field(d, &["s.toml"], &["--force"]);
    assert_eq!(code, Some(2));
    assert!(e.contains("colour") && e.contains("line 6"), "{e}");
}

#[test]
fn field_refuses_two_scenes_with_one_stem_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    for sub in ["a", "b"] {
        std::fs::create_dir(dir.path().join(sub)).unwrap();
        std::fs::write(dir.path().join(sub).join("s.toml"), &*SCENE).unwrap();
    }
    let (code, e) = field(dir.path(), &["a/s.toml", "b/s.toml"], &[]);
    assert_eq!(code, Some(2));
    assert!(e.contains("same file stem `s`"), "{e}");
    assert!(!dir.path().join("out").exists());
}

#[test]
fn field_parses_every_scene_before_writing_anything() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("good.toml"), &*SCENE).unwrap();
    std::fs::write(dir.path().join("malformed.toml"), "[particle\nchi = ").unwrap();
    let (code, e) = field(dir.path(), &["good.toml", "malformed.toml"], &[]);
    assert_eq!(code, Some(2));
    assert!(e.contains("malformed.toml"), "{e}");
    assert!(!dir.path().join("out").exists());
}

#[test]
fn field_checks_every_output_of_every_scene_before_computing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("one.toml"), &*SCENE).unwrap();
    std::fs::write(d.join("two.toml"), &*SCENE).unwrap();
    std::fs::create_dir(d.join("out")).unwrap();
    std::fs::write(d.join("out/two.vtk"), "keep").unwrap();
    let (code, e) = field(d, &["one.toml", "two.toml"], &[]);
    assert_eq!(code, Some(2));
    assert!(e.contains("two.vtk") && e.contains("--force"), "{e}");
    // The first scene was not computed: nothing of it was written.
    assert!(!d.join("out/one.md").exists());
    // --combined may not name a scene's own figure.
    let (code, e) = field(d, &["one.toml"], &["--force", "--combined", "one"]);
    assert_eq!(code, Some(2));
    assert!(e.contains("--combined one"), "{e}");
}

#[test]
fn field_refuses_a_panel_beyond_the_memory_limit_before_computing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), &*SCENE).unwrap();
    for (panel, what) in [("100000", "--max-memory"), ("50", "at least 100")] {
        let (code, e) = field(dir.path(), &["s.toml"], &["--panel", panel]);
        assert_eq!(code, Some(2));
        assert!(e.contains(what), "{e}");
        assert!(!dir.path().join("out").exists());
    }
}

#[test]
fn bem_flow_writes_grid_and_points_and_refuses_to_overwrite() {
    let scene = test_scene(
        "bem flow test",
        "stokes_level = 1\n",
        5,
        "concentration = false\n",
    );
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("s.toml"), &scene).unwrap();
    std::fs::write(d.join("p.csv"), "x,y,z\n2,0,0\n0,0,0.5\n1,1,1\n").unwrap();
    let flow = |points: Option<&str>, force: bool| {
        let mut args = vec![
            "bem", "flow", "--scene", "s.toml", "--out", "out", "--panel", "200",
        ];
        if let Some(p) = points {
            args.extend(["--points", p]);
        }
        if force {
            args.push("--force");
        }
        let o = janus(d, &args);
        (o.status.code(), stderr(&o))
    };
    assert_eq!(flow(Some("p.csv"), false).0, Some(0));
    let out = d.join("out");
    for f in [
        "s.csv",
        "s.vtk",
        "s.png",
        "s.svg",
        "s.md",
        "s.points.csv",
        "s.points.vtk",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("s.points.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        ["x", "y", "z", "c", "ux", "uy", "uz", "inside", "c_series"]
    );
    // The grid's concentration and flow are on although the scene had concentration = false.
    let grid = std::fs::read_to_string(out.join("s.csv")).unwrap();
    let g = grid.lines().nth(1 + 2 * 5 + 4).unwrap(); // (x, y) = (2, 0)
    let gc: Vec<&str> = g.split(',').collect();
    assert!(g.starts_with("2.000000000,0.000000000,"), "{g}");
    // Point 1 is grid point (2, 0): the same c and u (the CSVs print the same digits).
    assert_eq!((rows[1][3], rows[1][7]), (gc[4], "0"));
    assert_eq!(&rows[1][4..7], &gc[6..9]);
    // Point 2 is inside: status 1, empty cells.
    assert_eq!(&rows[2][3..8], ["", "", "", "", "1"]);
    // Nothing is overwritten without --force, and nothing is computed before the check.
    let (code, e) = flow(Some("p.csv"), false);
    assert_eq!(code, Some(2));
    assert!(e.contains("--force"), "{e}");
    assert_eq!(flow(Some("p.csv"), true).0, Some(0));
    // No grid and no points: a clear error.
    std::fs::write(
        d.join("s.toml"),
        scene.split("[outputs.grid]").next().unwrap(),
    )
    .unwrap();
    let (code, e) = flow(None, true);
    assert_eq!(code, Some(2));
    assert!(e.contains("--points"), "{e}");
    // A malformed points file names the file and the line.
    std::fs::write(d.join("bad.csv"), "x,y,z\n1,2,three\n").unwrap();
    let (code, e) = flow(Some("bad.csv"), true);
    assert_eq!(code, Some(2));
    assert!(e.contains("bad.csv") && e.contains("line 2"), "{e}");
}
