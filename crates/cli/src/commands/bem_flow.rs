//! `janus bem flow --scene SCENE.toml --out DIR [--points IN.csv]`: the flow and the concentration of a
//! scene on the scene's plane grid and at a set of points.
//!
//! The scene machinery of `janus field` (`janus_scene::run`) with the flow and the concentration turned
//! on for the scene's `[outputs.grid]` (if any) and its points: `--points IN.csv` (columns `x,y,z` in the
//! scene's lab frame, i.e. the global frame `(R-hat, phi-hat, z-hat)` from the particle centre; other
//! columns ignored), or the scene's `[outputs.points] file = "..."` (relative to the scene file). Writes
//! into DIR, named after the scene file's stem:
//!
//! - `STEM.points.csv`: `x,y,z,c,ux,uy,uz,inside,c_series` per point, in the input's order (`inside`: 0
//!   fluid, 1 inside the particle, 2 at the singularity; empty cells where masked);
//! - `STEM.points.vtk`: VTK legacy `POLYDATA`, one vertex per point, point data `inside`, `C`, `u`;
//! - with a grid: `STEM.csv`, `STEM.vtk`, `STEM.png` exactly as `janus field` writes them (the scene
//!   alone: no free-space panel);
//! - `STEM.md`: velocities by every route, the series checks, timings.
//!
//! All output paths are checked before anything is computed; existing files are kept unless `--force`.
//! The run and the writing are `janus field`'s ([`super::field::run_and_write`]).

use super::field::{check_panel, run_and_write, SceneFile, SceneOutputs, SceneWrite};
use crate::args::FieldOutputs;
use anyhow::{bail, Result};
use clap::Args;
use janus_scene::PointsSpec;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `janus bem flow`.
#[derive(Debug, Args)]
pub struct FlowArgs {
    /// The scene file (TOML; see docs/fields.md). Its grid, if any, gets the flow and the concentration.
    #[arg(long)]
    pub scene: PathBuf,
    /// Points CSV with columns x,y,z in the scene's lab frame (x along R-hat, y along phi-hat, z along
    /// z-hat, from the particle centre); replaces the scene's [outputs.points] file.
    #[arg(long, value_name = "IN.csv")]
    pub points: Option<PathBuf>,
    #[command(flatten)]
    pub out: FieldOutputs,
}

/// Run `janus bem flow`.
pub fn run(args: &FlowArgs) -> Result<ExitCode> {
    let path = &args.scene;
    let SceneFile {
        stem, mut scene, ..
    } = SceneFile::read(path)?;
    if let Some(pts) = &args.points {
        let mut spec = PointsSpec::from_file(pts)?;
        if let Some(old) = &scene.points {
            spec.frame = old.frame;
            spec.series_check = old.series_check;
        }
        scene.points = Some(spec);
    }
    if let Some(g) = scene.grid.as_mut() {
        g.concentration = true;
        g.flow = true;
    }
    if let Some(p) = scene.points.as_mut() {
        p.concentration = true;
        p.flow = true;
    }
    if scene.grid.is_none() && scene.points.is_none() {
        bail!(
            "{}: nothing to evaluate: give --points IN.csv, or an [outputs.grid] or [outputs.points] in the scene",
            path.display()
        );
    }
    if scene.grid.is_some() {
        check_panel(args.out.panel, 1, &args.out.memory)?;
    }
    let dir = args.out.folder.create()?;
    let files = SceneOutputs::check(&dir, &scene, &stem)?;
    let write = SceneWrite {
        panel: args.out.panel,
        free_space_panel: false,
    };
    run_and_write(&scene, &files, &write)?;
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::super::field::test_scene;
    use super::*;
    use crate::args::{MemoryLimit, OutputFolder};
    use std::sync::LazyLock;

    static SCENE: LazyLock<String> = LazyLock::new(|| {
        test_scene(
            "bem flow test",
            "stokes_level = 1\n",
            5,
            "concentration = false\n",
        )
    });

    fn args(dir: &std::path::Path, points: Option<PathBuf>, force: bool) -> FlowArgs {
        FlowArgs {
            scene: dir.join("s.toml"),
            points,
            out: FieldOutputs {
                folder: OutputFolder {
                    out: dir.join("out"),
                    force,
                },
                panel: 200,
                memory: MemoryLimit::default(),
            },
        }
    }

    #[test]
    fn writes_grid_and_points_and_refuses_to_overwrite() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.toml"), &*SCENE).unwrap();
        let pts = dir.path().join("p.csv");
        std::fs::write(&pts, "x,y,z\n2,0,0\n0,0,0.5\n1,1,1\n").unwrap();
        run(&args(dir.path(), Some(pts.clone()), false)).unwrap();
        let out = dir.path().join("out");
        for f in [
            "s.csv",
            "s.vtk",
            "s.png",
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
        let e = run(&args(dir.path(), Some(pts.clone()), false)).unwrap_err();
        assert!(e.to_string().contains("--force"), "{e}");
        run(&args(dir.path(), Some(pts), true)).unwrap();
        // No grid and no points: a clear error.
        std::fs::write(
            dir.path().join("s.toml"),
            SCENE.split("[outputs.grid]").next().unwrap(),
        )
        .unwrap();
        let e = run(&args(dir.path(), None, true)).unwrap_err();
        assert!(e.to_string().contains("--points"), "{e}");
        // A malformed points file names the file and the line.
        let bad = dir.path().join("bad.csv");
        std::fs::write(&bad, "x,y,z\n1,2,three\n").unwrap();
        let e = format!("{:#}", run(&args(dir.path(), Some(bad), true)).unwrap_err());
        assert!(e.contains("bad.csv") && e.contains("line 2"), "{e}");
    }
}
