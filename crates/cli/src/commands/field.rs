//! `janus field SCENE.toml --out DIR`: flow and concentration fields around the particle.
//!
//! Writes into DIR, named after the scene file's stem: `STEM.csv` (grid), `STEM.vtk` (VTK legacy
//! structured points), `STEM.png` and `STEM.svg` (the figure, one drawing in both formats; beside its
//! free-space counterpart when the scene sets `outputs.free_space_panel`), `STEM.points.csv` and
//! `STEM.points.vtk` (the scene's `[outputs.points]`) and `STEM.md` (velocities by every route, the
//! series check, timings).
//! A velocities-only scene writes only `STEM.md`. Several scenes may be given; `--combined NAME` also
//! writes `NAME.png` and `NAME.svg` with their main panels side by side. Every output path of a scene is checked before
//! it is computed; existing files are kept unless `--force`. `janus bem flow` shares this code
//! ([`run_and_write`]). The run, the files' contents and the figures' panel count and memory are
//! `janus_scene::rendered`'s; this module parses, checks the paths and writes.

use crate::args::{FieldOutputs, MemoryLimit};
use crate::output::{OutputDir, OutputFile};
use anyhow::{bail, Context, Result};
use clap::Args;
use janus_scene::output::figures_png;
use janus_scene::rendered::{figure_memory_bytes, figure_panels, render, RenderOptions, TablePair};
use janus_scene::{Scene, SceneResult};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `janus field`.
#[derive(Debug, Args)]
pub struct FieldArgs {
    /// The scene file(s) (TOML; see docs/fields.md), each written as its own set of outputs; their file
    /// stems must differ.
    #[arg(required = true, num_args = 1..)]
    pub scenes: Vec<PathBuf>,
    /// Also write NAME.png and NAME.svg with the main panel of every scene side by side (e.g. Fig. 2's
    /// three betas).
    #[arg(long, value_name = "NAME")]
    pub combined: Option<String>,
    #[command(flatten)]
    pub out: FieldOutputs,
}

/// Run the scenes and write their outputs: every scene is parsed and every output path checked before
/// the first scene is computed.
pub fn run(args: FieldArgs) -> Result<ExitCode> {
    let mut scenes = Vec::with_capacity(args.scenes.len());
    for path in &args.scenes {
        scenes.push(SceneFile::read(path)?);
    }
    let mut by_stem: HashMap<&str, &Path> = HashMap::new();
    for s in &scenes {
        if let Some(first) = by_stem.insert(&s.stem, &s.path) {
            bail!(
                "scenes {} and {} have the same file stem `{}`: their outputs would overwrite each \
                 other (rename one)",
                first.display(),
                s.path.display(),
                s.stem
            );
        }
    }
    let parsed: Vec<&Scene> = scenes.iter().map(|s| &s.scene).collect();
    let panels = figure_panels(&parsed, args.combined.is_some());
    check_panel(args.out.panel, panels, &args.out.memory)?;
    let dir = args.out.folder.create()?;
    let write = RenderOptions {
        panel: args.out.panel,
        free_space_panel: true,
    };
    let mut planned = Vec::with_capacity(scenes.len());
    for s in &scenes {
        planned.push(SceneOutputs::check(&dir, &s.scene, &s.stem)?);
    }
    let combined = match &args.combined {
        Some(name) if scenes.iter().any(|s| s.scene.grid.is_some()) => {
            if let Some(s) = scenes
                .iter()
                .find(|s| s.scene.grid.is_some() && s.stem == *name)
            {
                bail!(
                    "--combined {name} would overwrite the figure of scene {}",
                    s.path.display()
                );
            }
            Some([
                dir.file(&format!("{name}.png"))?,
                dir.file(&format!("{name}.svg"))?,
            ])
        }
        _ => None,
    };
    let mut mains = Vec::with_capacity(scenes.len());
    for (s, files) in scenes.iter().zip(&planned) {
        mains.push(run_and_write(&s.scene, files, &write)?);
    }
    if let Some([png, svg]) = combined {
        let panels: Vec<&SceneResult> = mains.iter().filter(|r| r.grid.is_some()).collect();
        let pic = figures_png(&panels, args.out.panel)?;
        png.write(&pic.png)?;
        svg.write(pic.svg.as_bytes())?;
        outln!(
            "wrote {} and {}",
            png.path().display(),
            svg.path().display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Refuse a panel size the plotter refuses (below 100 pixels), or whose largest figure of `panels`
/// panels exceeds the memory limit, before anything is computed.
pub(crate) fn check_panel(panel: u32, panels: usize, memory: &MemoryLimit) -> Result<()> {
    if panel < 100 {
        bail!("--panel must be at least 100 pixels, got {panel}");
    }
    memory.check(
        &format!("--panel {panel} ({panels} panel(s) of {panel} x {panel} pixels)"),
        figure_memory_bytes(panel, panels),
    )
}

/// A parsed scene file and the stem its outputs are named after.
pub(crate) struct SceneFile {
    /// The file.
    pub path: PathBuf,
    /// Its stem (`scene` if it has none).
    pub stem: String,
    /// The parsed scene.
    pub scene: Scene,
}

impl SceneFile {
    /// Read and parse `path`; errors name the file.
    pub fn read(path: &Path) -> Result<Self> {
        let scene = Scene::from_file(path).with_context(|| format!("in {}", path.display()))?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene".into());
        Ok(Self {
            path: path.to_path_buf(),
            stem,
            scene,
        })
    }
}

/// The checked output files of one scene, named after its stem: `STEM.csv/.vtk/.png/.svg` (grid),
/// `STEM.points.csv/.vtk`, `STEM.surface.csv/.vtk` and `STEM.md`.
pub(crate) struct SceneOutputs {
    md: OutputFile,
    /// The grid's CSV and VTK, and its PNG and SVG.
    grid: Option<([OutputFile; 2], [OutputFile; 2])>,
    points: Option<[OutputFile; 2]>,
    surface: Option<[OutputFile; 2]>,
}

impl SceneOutputs {
    /// Check every output path of `scene` in `dir`, before anything is computed.
    pub fn check(dir: &OutputDir, scene: &Scene, stem: &str) -> Result<Self> {
        let file = |ext: &str| dir.file(&format!("{stem}.{ext}"));
        let pair = |kind: &str| -> Result<[OutputFile; 2]> {
            Ok([file(&format!("{kind}.csv"))?, file(&format!("{kind}.vtk"))?])
        };
        Ok(Self {
            md: file("md")?,
            grid: match scene.grid {
                Some(_) => Some(([file("csv")?, file("vtk")?], [file("png")?, file("svg")?])),
                None => None,
            },
            points: scene.points.as_ref().map(|_| pair("points")).transpose()?,
            surface: scene.surface.then(|| pair("surface")).transpose()?,
        })
    }

    /// The folder and stem of the files, for the closing message.
    fn pattern(&self) -> String {
        let p = self.md.path();
        p.with_extension("*").display().to_string()
    }
}

/// A CSV and a VTK file, written in that order.
fn write_pair(files: &[OutputFile; 2], pair: &TablePair) -> Result<()> {
    files[0].write(pair.csv.as_bytes())?;
    files[1].write(pair.vtk.as_bytes())
}

/// Run `scene` and write its outputs ([`janus_scene::rendered`]) into the checked `files`. Prints the
/// summary.
pub(crate) fn run_and_write(
    scene: &Scene,
    files: &SceneOutputs,
    options: &RenderOptions,
) -> Result<SceneResult> {
    let r = render(scene, *options)?;
    if let (Some((pair, pic)), Some((pair_files, [png, svg]))) = (&r.grid, &files.grid) {
        write_pair(pair_files, pair)?;
        png.write(&pic.png)?;
        svg.write(pic.svg.as_bytes())?;
    }
    if let (Some(pair), Some(pair_files)) = (&r.surface, &files.surface) {
        write_pair(pair_files, pair)?;
    }
    if let (Some(pair), Some(pair_files)) = (&r.points, &files.points) {
        write_pair(pair_files, pair)?;
    }
    files.md.write(r.summary.as_bytes())?;
    out!("{}", r.summary);
    outln!("\nwrote {}", files.pattern());
    Ok(r.result)
}
