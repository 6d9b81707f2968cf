//! `janus field SCENE.toml --out DIR`: flow and concentration fields around the particle (issue 7).
//!
//! Writes into DIR, named after the scene file's stem: `STEM.csv` (grid), `STEM.vtk` (VTK legacy
//! structured points), `STEM.png` (the figure; beside its free-space counterpart when the scene sets
//! `outputs.free_space_panel`), `STEM.points.csv` and `STEM.points.vtk` (the scene's `[outputs.points]`)
//! and `STEM.md` (velocities by every route, the series check, timings).
//! A velocities-only scene writes only `STEM.md`. Several scenes may be given; `--combined NAME` also
//! writes `NAME.png` with their main panels side by side. Every output path of a scene is checked before
//! it is computed; existing files are kept unless `--force`. `janus bem flow` shares this code
//! ([`run_and_write`]).

use crate::output::write_atomic;
use anyhow::{bail, Context, Result};
use clap::Args;
use janus_scene::output::{
    figures_png, grid_csv, grid_vtk, points_csv, points_vtk, summary, surface_csv, surface_vtk,
};
use janus_scene::{run as run_scene, Scene, SceneResult};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `janus field`.
#[derive(Debug, Args)]
pub struct FieldArgs {
    /// The scene file(s) (TOML; see docs/fields.md), each written as its own set of outputs.
    #[arg(required = true, num_args = 1..)]
    pub scenes: Vec<PathBuf>,
    /// Also write NAME.png with the main panel of every scene side by side (e.g. Fig. 2's three betas).
    #[arg(long, value_name = "NAME")]
    pub combined: Option<String>,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
    /// Panel size of the PNG in pixels.
    #[arg(long, default_value_t = 900)]
    pub panel: u32,
}

/// Run the scenes and write their outputs.
pub fn run(args: FieldArgs) -> Result<ExitCode> {
    let mut mains = Vec::new();
    for scene in &args.scenes {
        mains.push(run_one(&args, scene)?);
    }
    if let Some(name) = &args.combined {
        let panels: Vec<&SceneResult> = mains.iter().filter(|r| r.grid.is_some()).collect();
        if !panels.is_empty() {
            let png = figures_png(&panels, args.panel)?;
            let path = args.out.join(format!("{name}.png"));
            write_atomic(&path, &png, args.force)?;
            outln!("wrote {}", path.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Where and how a scene's outputs are written ([`run_and_write`]).
pub(crate) struct SceneWrite<'a> {
    /// Output folder (created if missing).
    pub out: &'a Path,
    /// Overwrite existing files.
    pub force: bool,
    /// PNG panel size in pixels.
    pub panel: u32,
    /// Honour the scene's `outputs.free_space_panel` (`janus field`); `janus bem flow` draws the scene
    /// alone.
    pub free_space_panel: bool,
}

/// Run `scene` and write its outputs into `w.out`, named after `stem`: `STEM.csv/.vtk/.png` (grid; the
/// PNG beside the free-space counterpart if asked), `STEM.points.csv/.vtk`, `STEM.surface.csv/.vtk` and
/// `STEM.md`. Every output path is checked before anything is computed; existing files are kept unless
/// `w.force`. Prints the summary.
pub(crate) fn run_and_write(scene: &Scene, stem: &str, w: &SceneWrite<'_>) -> Result<SceneResult> {
    let path = |ext: &str| w.out.join(format!("{stem}.{ext}"));
    let mut files = vec![path("md")];
    if scene.grid.is_some() {
        files.extend([path("csv"), path("vtk"), path("png")]);
    }
    if scene.points.is_some() {
        files.extend([path("points.csv"), path("points.vtk")]);
    }
    if scene.surface {
        files.extend([path("surface.csv"), path("surface.vtk")]);
    }
    if !w.force {
        if let Some(f) = files.iter().find(|f| f.exists()) {
            bail!(
                "output file {} exists; pass --force to overwrite it",
                f.display()
            );
        }
    }
    std::fs::create_dir_all(w.out).with_context(|| format!("cannot create {}", w.out.display()))?;
    let res = run_scene(scene)?;
    let mut md = summary(&res);
    let free = if w.free_space_panel
        && scene.free_space_panel
        && scene.singularity.is_some()
        && scene.grid.is_some()
    {
        let f = run_scene(&scene.free_space_counterpart())?;
        md.push_str("\n\n## Free-space counterpart\n\n");
        md.push_str(&summary(&f));
        Some(f)
    } else {
        None
    };
    if let Some(g) = &res.grid {
        write_atomic(&path("csv"), grid_csv(g).as_bytes(), w.force)?;
        write_atomic(&path("vtk"), grid_vtk(g, &scene.title).as_bytes(), w.force)?;
        let mut panels = vec![&res];
        if let Some(f) = &free {
            panels.push(f);
        }
        let png = figures_png(&panels, w.panel)?;
        write_atomic(&path("png"), &png, w.force)?;
    }
    if let Some(sf) = &res.surface {
        write_atomic(&path("surface.csv"), surface_csv(sf).as_bytes(), w.force)?;
        write_atomic(
            &path("surface.vtk"),
            surface_vtk(sf, &scene.title).as_bytes(),
            w.force,
        )?;
    }
    if let Some(p) = &res.points {
        write_atomic(&path("points.csv"), points_csv(p).as_bytes(), w.force)?;
        write_atomic(
            &path("points.vtk"),
            points_vtk(p, &scene.title).as_bytes(),
            w.force,
        )?;
    }
    write_atomic(&path("md"), md.as_bytes(), w.force)?;
    out!("{md}");
    outln!("\nwrote {}/{stem}.*", w.out.display());
    Ok(res)
}

/// The file stem of a scene path (`scene` if it has none).
pub(crate) fn scene_stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into())
}

/// Run one scene, write its outputs and return its result.
fn run_one(args: &FieldArgs, scene_path: &Path) -> Result<SceneResult> {
    let scene =
        Scene::from_file(scene_path).with_context(|| format!("in {}", scene_path.display()))?;
    let write = SceneWrite {
        out: &args.out,
        force: args.force,
        panel: args.panel,
        free_space_panel: true,
    };
    run_and_write(&scene, &scene_stem(scene_path), &write)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = r#"
title = "cli test"
[particle]
chi = 0.0
beta = 1.0
mesh_level = 1
[singularity]
alpha = 2.0
r = 3.0
[outputs]
velocities = true
[outputs.grid]
x = [-2.0, 2.0]
y = [-2.0, 2.0]
nx = 9
ny = 9
"#;

    fn args(dir: &std::path::Path, scene: &std::path::Path, force: bool) -> FieldArgs {
        FieldArgs {
            scenes: vec![scene.to_path_buf()],
            combined: None,
            out: dir.join("out"),
            force,
            panel: 300,
        }
    }

    #[test]
    fn writes_the_outputs_and_refuses_to_overwrite() {
        let dir = tempfile::tempdir().unwrap();
        let scene = dir.path().join("s.toml");
        std::fs::write(&scene, SCENE).unwrap();
        run(args(dir.path(), &scene, false)).unwrap();
        for ext in ["csv", "vtk", "png", "md"] {
            assert!(
                dir.path().join("out").join(format!("s.{ext}")).exists(),
                "{ext}"
            );
        }
        let again = run(args(dir.path(), &scene, false)).unwrap_err();
        assert!(again.to_string().contains("--force"), "{again}");
        let mut both = args(dir.path(), &scene, true);
        both.scenes.push(scene.clone());
        both.combined = Some("both".into());
        run(both).unwrap();
        assert!(dir.path().join("out/both.png").exists());
        // A velocities-only scene writes only the summary.
        let vel = dir.path().join("v.toml");
        std::fs::write(&vel, SCENE.split("[outputs.grid]").next().unwrap()).unwrap();
        run(args(dir.path(), &vel, false)).unwrap();
        assert!(dir.path().join("out/v.md").exists());
        assert!(!dir.path().join("out/v.csv").exists());
        // Errors name the key and the line.
        std::fs::write(
            &scene,
            SCENE.replace("beta = 1.0", "beta = 1.0\ncolour = 2"),
        )
        .unwrap();
        let e = format!("{:#}", run(args(dir.path(), &scene, true)).unwrap_err());
        assert!(e.contains("colour") && e.contains("line 6"), "{e}");
    }
}
