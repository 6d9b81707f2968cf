//! `janus mesh sphere|spheroid|info`: generate meshes, and inspect or repair STL files.
//!
//! Conventions (those of `janus-mesh`): radius 1, Janus axis `+z`, rim `z = -chi`, normals point out of
//! the body. Output files are written atomically and never over an existing file without `--force`.
//! The generators count (or, for local refinement, estimate from above) the triangles before they
//! build the mesh, and refuse one above `--max-memory` (`janus_mesh::budget`), naming the option.
//! `info --allow-components` accepts separate bodies only: a component inside another (overlapping
//! or nested) is an error, whose volume would count the shared part twice.
//! `info` exits 0 for a valid closed outward mesh, 1 when the file has problems (one line per problem
//! on stderr, or all of them in the `errors` array with `--json`), 2 on usage errors (a negative or NaN
//! `--weld-tolerance`) and unreadable files. With `--fix-orientation` the status is that of the written
//! file: 0 when the repaired mesh is valid, though the input's problems are still listed.

use crate::args::MemoryLimit;
use crate::output::OutputFile;
use anyhow::{bail, Result};
use clap::{Args, Subcommand, ValueEnum};
use janus_mesh::{
    fix_orientation, janus_sphere_within, msh_string, read_msh, read_stl, refine_near_point_within,
    sphere, spheroid_within, stl_bytes, validate, JanusOptions, MeshError, QuadMesh, RefineOptions,
    Shape, SphereKind, SphereOptions, SpheroidOptions, StlFormat, StlReadOptions, TriMesh,
    ValidateOptions,
};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Mesh subcommands.
#[derive(Debug, Subcommand)]
pub enum MeshCommand {
    /// A unit sphere: subdivided icosahedron/octahedron, or Janus-conforming with --janus-chi.
    Sphere(SphereArgs),
    /// A spheroid (default: prolate, semi-axes 1, 1, 2).
    Spheroid(SpheroidArgs),
    /// Size, geometry, quality and validity of an STL file.
    Info(InfoArgs),
}

/// Base solid of a subdivided sphere.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum KindArg {
    /// Regular icosahedron.
    Icosahedron,
    /// Regular octahedron.
    Octahedron,
}

/// Output options shared by the generators.
#[derive(Debug, Clone, Args)]
pub struct OutputArgs {
    /// Curved 6-node triangles: a .msh output gets Gmsh 4.1 (type 9), any other the STL of the corners.
    #[arg(long)]
    pub quadratic: bool,
    /// ASCII STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Output file (.stl, or .msh with --quadratic).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
    /// The memory the mesh may need (its triangle count is estimated first, about 400 bytes each).
    #[command(flatten)]
    pub memory: MemoryLimit,
}

impl OutputArgs {
    /// The library's memory limit of `--max-memory`.
    fn limit(&self) -> Result<janus_mesh::MemoryLimit> {
        Ok(janus_mesh::MemoryLimit::from_bytes(self.memory.bytes()?))
    }

    /// The checked output file, its format flags checked with it, before any mesh is generated.
    fn check(&self) -> Result<OutputFile> {
        if is_msh(&self.out) {
            if !self.quadratic {
                bail!("a .msh output holds 6-node triangles: pass --quadratic");
            }
            if self.ascii {
                bail!("--ascii applies to STL output (msh is always ASCII)");
            }
        }
        OutputFile::check(&self.out, self.force)
    }
}

/// Local refinement around a surface point, shared by the generators.
#[derive(Debug, Clone, Args)]
pub struct RefineArgs {
    /// Refine around this point, `X,Y,Z` (usually on the surface: the point nearest a singularity).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub refine_at: Option<[f64; 3]>,
    /// Radius of the first refinement round (halved every round).
    #[arg(long, default_value_t = 0.5, requires = "refine_at")]
    pub refine_radius: f64,
    /// Refinement rounds (0..=12): the edge length near the point shrinks by 2^rounds.
    #[arg(long, default_value_t = 3, requires = "refine_at")]
    pub refine_levels: u32,
}

fn parse_point(s: &str) -> std::result::Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| format!("expected X,Y,Z: {e}"))?;
    match v.as_slice() {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok([*x, *y, *z]),
        _ => Err(format!("expected three finite numbers X,Y,Z, got {s:?}")),
    }
}

/// A mesh refused for its size, in the options' command-line names.
fn too_large(e: MeshError) -> anyhow::Error {
    match &e {
        MeshError::TooLarge { option, .. } => {
            let flag = match *option {
                "grading" => "--grading",
                "levels" => "--refine-levels (with --refine-radius)",
                "level" => "--level",
                "equatorial" => "--equatorial",
                "polar" => "--polar",
                _ => "the mesh options",
            };
            anyhow::anyhow!("{flag}: {e}; pass --max-memory GB to raise the limit")
        }
        _ => e.into(),
    }
}

impl RefineArgs {
    fn apply(
        &self,
        mesh: TriMesh,
        shape: &Shape,
        limit: &janus_mesh::MemoryLimit,
    ) -> Result<TriMesh> {
        match self.refine_at {
            None => Ok(mesh),
            Some([x, y, z]) => {
                let mut opts = RefineOptions {
                    radius: self.refine_radius,
                    levels: self.refine_levels,
                    ..RefineOptions::default()
                };
                (opts.center.x, opts.center.y, opts.center.z) = (x, y, z);
                refine_near_point_within(&mesh, shape, &opts, limit).map_err(too_large)
            }
        }
    }
}

/// `janus mesh sphere`.
#[derive(Debug, Clone, Args)]
pub struct SphereArgs {
    /// Refinement level (0..=8).
    #[arg(long, default_value_t = 3)]
    pub level: u32,
    /// Base solid of a plain (non-Janus) sphere [default: icosahedron].
    #[arg(long, value_enum)]
    pub kind: Option<KindArg>,
    /// Janus balance chi in (-1, 1): a Janus-conforming mesh with its rim at z = -chi.
    #[arg(long, allow_negative_numbers = true)]
    pub janus_chi: Option<f64>,
    /// Grading toward the rim (>= 1): edge length away from the rim over that on the rim.
    #[arg(long)]
    pub grading: Option<f64>,
    #[command(flatten)]
    pub refine: RefineArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// `janus mesh spheroid`.
#[derive(Debug, Clone, Args)]
pub struct SpheroidArgs {
    /// Refinement level (0..=8).
    #[arg(long, default_value_t = 3)]
    pub level: u32,
    /// Equatorial semi-axis a (x and y).
    #[arg(long, default_value_t = 1.0)]
    pub equatorial: f64,
    /// Polar semi-axis c (z).
    #[arg(long, default_value_t = 2.0)]
    pub polar: f64,
    #[command(flatten)]
    pub refine: RefineArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// `janus mesh info`.
#[derive(Debug, Clone, Args)]
pub struct InfoArgs {
    /// The STL file (ASCII or binary), or a Gmsh .msh file of 6-node triangles (its corner triangles
    /// are inspected).
    pub file: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Reorient the surface consistently and outward, and write it to --out.
    #[arg(long, requires = "out")]
    pub fix_orientation: bool,
    /// Output of --fix-orientation (binary STL, or ASCII with --ascii).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// ASCII STL for --out.
    #[arg(long)]
    pub ascii: bool,
    /// Overwrite an existing --out file.
    #[arg(long)]
    pub force: bool,
    /// Relative weld tolerance (times the bounding-box diagonal; finite, >= 0).
    #[arg(long, default_value_t = 1e-6)]
    pub weld_tolerance: f64,
    /// Accept more than one connected component.
    #[arg(long)]
    pub allow_components: bool,
}

/// Run a mesh subcommand.
pub fn run(cmd: MeshCommand) -> Result<ExitCode> {
    match cmd {
        MeshCommand::Sphere(a) => run_sphere(&a),
        MeshCommand::Spheroid(a) => run_spheroid(&a),
        MeshCommand::Info(a) => run_info(&a),
    }
}

fn run_sphere(a: &SphereArgs) -> Result<ExitCode> {
    let file = a.output.check()?;
    let limit = a.output.limit()?;
    let (mesh, shape) = match a.janus_chi {
        Some(chi) => {
            if a.kind.is_some() {
                bail!(
                    "--kind applies to plain spheres; a Janus-conforming sphere is meshed in rings"
                );
            }
            let mut opts = JanusOptions::new(chi, a.level);
            if let Some(g) = a.grading {
                opts = opts.with_grading(g);
            }
            (
                janus_sphere_within(&opts, &limit).map_err(too_large)?,
                Shape::JanusSphere { chi },
            )
        }
        None => {
            if a.grading.is_some() {
                bail!("--grading needs --janus-chi (grading is toward the rim)");
            }
            let kind = match a.kind.unwrap_or(KindArg::Icosahedron) {
                KindArg::Icosahedron => SphereKind::Icosahedron,
                KindArg::Octahedron => SphereKind::Octahedron,
            };
            (
                sphere(&SphereOptions {
                    kind,
                    level: a.level,
                })?,
                Shape::Sphere,
            )
        }
    };
    let mesh = a.refine.apply(mesh, &shape, &limit)?;
    write_mesh(&mesh, &shape, &a.output, &file)
}

fn run_spheroid(a: &SpheroidArgs) -> Result<ExitCode> {
    let file = a.output.check()?;
    let limit = a.output.limit()?;
    let mesh = spheroid_within(
        &SpheroidOptions {
            equatorial: a.equatorial,
            polar: a.polar,
            level: a.level,
        },
        &limit,
    )
    .map_err(too_large)?;
    let shape = Shape::Spheroid {
        equatorial: a.equatorial,
        polar: a.polar,
    };
    let mesh = a.refine.apply(mesh, &shape, &limit)?;
    write_mesh(&mesh, &shape, &a.output, &file)
}

fn is_msh(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("msh"))
}

fn write_mesh(
    mesh: &TriMesh,
    shape: &Shape,
    out: &OutputArgs,
    file: &OutputFile,
) -> Result<ExitCode> {
    let bytes = if is_msh(&out.out) {
        msh_string(&QuadMesh::from_flat(mesh, shape)?).into_bytes()
    } else if out.ascii {
        stl_bytes(mesh, StlFormat::Ascii)?
    } else {
        stl_bytes(mesh, StlFormat::Binary)?
    };
    file.write(&bytes)?;
    let q = mesh.quality();
    outln!(
        "wrote {}: {} vertices, {} triangles, min angle {:.2} deg, max aspect ratio {:.3}",
        out.out.display(),
        mesh.num_vertices(),
        mesh.num_triangles(),
        q.min_angle_deg,
        q.max_aspect_ratio
    );
    Ok(ExitCode::SUCCESS)
}

/// The JSON printed by `janus mesh info --json`.
#[derive(Debug, Serialize)]
struct InfoJson {
    file: String,
    vertices: usize,
    triangles: usize,
    area: Option<f64>,
    volume: Option<f64>,
    min_angle_deg: Option<f64>,
    max_aspect_ratio: Option<f64>,
    euler_characteristic: Option<i64>,
    closed: bool,
    oriented: bool,
    outward: bool,
    components: usize,
    errors: Vec<String>,
    fixed: Option<FixedJson>,
}

#[derive(Debug, Serialize)]
struct FixedJson {
    out: String,
    flipped: usize,
    errors: Vec<String>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn run_info(a: &InfoArgs) -> Result<ExitCode> {
    if !(a.weld_tolerance.is_finite() && a.weld_tolerance >= 0.0) {
        bail!(
            "--weld-tolerance must be a finite number >= 0, got {}",
            a.weld_tolerance
        );
    }
    let fixed_out = match (&a.out, a.fix_orientation) {
        (Some(out), true) => Some(OutputFile::check(out, a.force)?),
        (None, true) => bail!("--fix-orientation needs --out"),
        _ => None,
    };
    let vopts = ValidateOptions {
        expect_single_component: !a.allow_components,
        ..Default::default()
    };
    let ropts = StlReadOptions {
        weld_tolerance: a.weld_tolerance,
    };
    let mut info = InfoJson {
        file: a.file.display().to_string(),
        vertices: 0,
        triangles: 0,
        area: None,
        volume: None,
        min_angle_deg: None,
        max_aspect_ratio: None,
        euler_characteristic: None,
        closed: false,
        oriented: false,
        outward: false,
        components: 0,
        errors: Vec::new(),
        fixed: None,
    };
    let read = if is_msh(&a.file) {
        read_msh(&a.file).map(|q| q.flat())
    } else {
        read_stl(&a.file, &ropts)
    };
    let mesh = match read {
        Ok(m) => Some(m),
        Err(e @ MeshError::Io { .. }) if !a.json => return Err(e.into()),
        Err(e) => {
            info.errors.push(e.to_string());
            None
        }
    };
    if let Some(mesh) = &mesh {
        let report = validate(mesh, &vopts);
        let q = mesh.quality();
        info.vertices = mesh.num_vertices();
        info.triangles = mesh.num_triangles();
        info.area = finite(mesh.area());
        info.volume = finite(mesh.volume());
        info.min_angle_deg = finite(q.min_angle_deg);
        info.max_aspect_ratio = finite(q.max_aspect_ratio);
        info.euler_characteristic = Some(mesh.euler_characteristic());
        info.closed = report.closed;
        info.oriented = report.oriented;
        info.outward = report.outward;
        info.components = report.components;
        info.errors = report.errors.iter().map(ToString::to_string).collect();
        if let Some(out) = &fixed_out {
            let fix = fix_orientation(mesh)?;
            let format = if a.ascii {
                StlFormat::Ascii
            } else {
                StlFormat::Binary
            };
            out.write(&stl_bytes(&fix.mesh, format)?)?;
            let after = validate(&fix.mesh, &vopts);
            info.fixed = Some(FixedJson {
                out: out.path().display().to_string(),
                flipped: fix.flipped.len(),
                errors: after.errors.iter().map(ToString::to_string).collect(),
            });
        }
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&info)?);
    } else {
        print_text(&info);
    }
    // With --fix-orientation the status describes the written file (the input's problems are still
    // reported); otherwise the input file.
    let clean = match &info.fixed {
        Some(fixed) => fixed.errors.is_empty(),
        None => info.errors.is_empty(),
    };
    Ok(if clean {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn print_text(info: &InfoJson) {
    let f = |x: Option<f64>, p: usize| x.map_or("n/a".to_string(), |v| format!("{v:.p$}"));
    outln!("file:             {}", info.file);
    outln!("vertices:         {}", info.vertices);
    outln!("triangles:        {}", info.triangles);
    outln!("area:             {}", f(info.area, 9));
    outln!("volume:           {}", f(info.volume, 9));
    outln!("min angle (deg):  {}", f(info.min_angle_deg, 3));
    outln!("max aspect ratio: {}", f(info.max_aspect_ratio, 4));
    outln!(
        "euler:            {}",
        info.euler_characteristic
            .map_or("n/a".to_string(), |e| e.to_string())
    );
    outln!("closed:           {}", info.closed);
    outln!("oriented:         {}", info.oriented);
    outln!("outward:          {}", info.outward);
    outln!("components:       {}", info.components);
    if let Some(fx) = &info.fixed {
        outln!(
            "fixed:            {} ({} triangles flipped)",
            fx.out,
            fx.flipped
        );
        for e in &fx.errors {
            eprintln!("error (after fix): {e}");
        }
    }
    for e in &info.errors {
        eprintln!("error: {e}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use janus_mesh::{janus_sphere, read_stl_bytes};

    fn output(out: PathBuf) -> OutputArgs {
        OutputArgs {
            quadratic: false,
            ascii: false,
            out,
            force: false,
            memory: MemoryLimit::default(),
        }
    }

    fn info(file: PathBuf) -> InfoArgs {
        InfoArgs {
            file,
            json: true,
            fix_orientation: false,
            out: None,
            ascii: false,
            force: false,
            weld_tolerance: 1e-6,
            allow_components: false,
        }
    }

    #[test]
    fn refine_point_parses_three_finite_numbers_only() {
        assert_eq!(parse_point("1,-0.5, 2e-1"), Ok([1.0, -0.5, 0.2]));
        for bad in ["1,2", "1,2,3,4", "a,b,c", "1,inf,0", "NaN,0,0", ""] {
            assert!(parse_point(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn refined_janus_sphere_is_written_and_passes_info() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("near.stl");
        let args = SphereArgs {
            level: 2,
            kind: None,
            janus_chi: Some(0.3),
            grading: None,
            refine: RefineArgs {
                refine_at: Some([0.9539, 0.0, -0.3]),
                refine_radius: 0.15,
                refine_levels: 5,
            },
            output: output(out.clone()),
        };
        assert_eq!(run_sphere(&args).unwrap(), ExitCode::SUCCESS);
        let m = read_stl_bytes(&std::fs::read(&out).unwrap(), &StlReadOptions::default()).unwrap();
        let plain = janus_sphere(&JanusOptions::new(0.3, 2)).unwrap();
        assert!(m.num_triangles() > plain.num_triangles());
        assert!(m.min_angle_deg() > 20.0);
        assert_eq!(run_info(&info(out.clone())).unwrap(), ExitCode::SUCCESS);
        // Never overwritten without --force.
        assert!(run_sphere(&args).is_err());
        // Quadratic msh output, read back by info.
        let msh = dir.path().join("near.msh");
        let mut q = args.clone();
        q.output = OutputArgs {
            quadratic: true,
            ..output(msh.clone())
        };
        assert_eq!(run_sphere(&q).unwrap(), ExitCode::SUCCESS);
        assert_eq!(run_info(&info(msh)).unwrap(), ExitCode::SUCCESS);
    }

    #[test]
    fn info_flags_a_flipped_file_and_fix_orientation_repairs_it() {
        let dir = tempfile::tempdir().unwrap();
        let mut m = sphere(&SphereOptions::default()).unwrap();
        let (v, mut t) = (m.vertices().to_vec(), m.triangles().to_vec());
        t[7].swap(1, 2);
        m = TriMesh::new(v, t).unwrap();
        let bad = dir.path().join("bad.stl");
        std::fs::write(&bad, stl_bytes(&m, StlFormat::Binary).unwrap()).unwrap();
        assert_eq!(run_info(&info(bad.clone())).unwrap(), ExitCode::from(1));
        let fixed = dir.path().join("fixed.stl");
        let mut a = info(bad);
        a.fix_orientation = true;
        a.out = Some(fixed.clone());
        // The repaired file is valid, so the status is success (the input's errors are still listed).
        assert_eq!(run_info(&a).unwrap(), ExitCode::SUCCESS);
        assert_eq!(run_info(&info(fixed)).unwrap(), ExitCode::SUCCESS);
        // An unreadable file is an error (exit 2 from main) in text mode.
        let mut missing = info(dir.path().join("missing.stl"));
        missing.json = false;
        assert!(run_info(&missing).is_err());
    }

    #[test]
    fn weld_tolerance_must_be_finite_and_not_negative() {
        let mesh = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../meshes/janus_chi0_l3.stl"
        );
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let mut a = info(PathBuf::from(mesh));
            a.weld_tolerance = bad;
            let e = run_info(&a).unwrap_err().to_string();
            assert!(e.contains("--weld-tolerance"), "{bad}: {e}");
        }
        let mut a = info(PathBuf::from(mesh));
        a.weld_tolerance = 0.0;
        assert_eq!(run_info(&a).unwrap(), ExitCode::SUCCESS);
    }

    /// Two level-3 icospheres, the second shifted by `d` along x.
    fn two_spheres(d: f64) -> TriMesh {
        let s = sphere(&SphereOptions {
            kind: SphereKind::Icosahedron,
            level: 3,
        })
        .unwrap();
        let n = s.num_vertices();
        let mut v = s.vertices().to_vec();
        v.extend(s.vertices().iter().map(|p| {
            let mut q = *p;
            q.x += d;
            q
        }));
        let mut t = s.triangles().to_vec();
        t.extend(s.triangles().iter().map(|tri| tri.map(|i| i + n)));
        TriMesh::new(v, t).unwrap()
    }

    #[test]
    fn info_refuses_overlapping_components_even_when_components_are_allowed() {
        let dir = tempfile::tempdir().unwrap();
        for (d, status) in [
            (0.93, ExitCode::from(1)),
            (0.37, ExitCode::from(1)),
            (2.5, ExitCode::SUCCESS),
        ] {
            let file = dir.path().join(format!("two_{d}.stl"));
            std::fs::write(
                &file,
                stl_bytes(&two_spheres(d), StlFormat::Binary).unwrap(),
            )
            .unwrap();
            let mut a = info(file);
            a.allow_components = true;
            assert_eq!(run_info(&a).unwrap(), status, "d = {d}");
            let mesh = read_stl(&a.file, &StlReadOptions::default()).unwrap();
            let report = validate(
                &mesh,
                &ValidateOptions {
                    expect_single_component: false,
                    ..Default::default()
                },
            );
            let overlaps = report
                .errors
                .iter()
                .filter(|e| matches!(e, MeshError::OverlappingComponents { .. }))
                .count();
            assert_eq!(
                overlaps,
                usize::from(status != ExitCode::SUCCESS),
                "d = {d}"
            );
        }
    }

    #[test]
    fn a_mesh_beyond_the_memory_limit_is_refused_naming_the_option() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("big.stl");
        let janus = |grading: f64| SphereArgs {
            level: 3,
            kind: None,
            janus_chi: Some(0.3),
            grading: Some(grading),
            refine: RefineArgs {
                refine_at: None,
                refine_radius: 0.5,
                refine_levels: 3,
            },
            output: output(out.clone()),
        };
        // A grading inside its documented range [1, 1e6].
        let e = run_sphere(&janus(1e6)).unwrap_err().to_string();
        assert!(
            e.contains("--grading")
                && e.contains("grading = 1000000")
                && e.contains("--max-memory"),
            "{e}"
        );
        // The whole level-8 sphere refined twelve times.
        let mut refined = janus(1.0);
        refined.janus_chi = None;
        refined.grading = None;
        refined.level = 8;
        refined.refine = RefineArgs {
            refine_at: Some([0.0, 0.0, 1.0]),
            refine_radius: 100.0,
            refine_levels: 12,
        };
        let e = run_sphere(&refined).unwrap_err().to_string();
        assert!(
            e.contains("--refine-levels") && e.contains("levels = 12"),
            "{e}"
        );
        // A spheroid of semi-axes 1e6 (inside their range).
        let big = SpheroidArgs {
            level: 8,
            equatorial: 1e6,
            polar: 2.0,
            refine: refined.refine.clone(),
            output: output(out.clone()),
        };
        let e = run_spheroid(&big).unwrap_err().to_string();
        assert!(e.contains("--equatorial") && e.contains("1000000"), "{e}");
        // --max-memory lowers the limit: the default level-3 Janus sphere (1,000 triangles) needs
        // 0.4 MB.
        let mut small = janus(1.0);
        small.output.memory.max_memory_gb = 1e-4;
        let e = run_sphere(&small).unwrap_err().to_string();
        assert!(e.contains("--level") && e.contains("0.000 GB"), "{e}");
        assert!(!out.exists());
        small.output.memory.max_memory_gb = 1e-2;
        assert_eq!(run_sphere(&small).unwrap(), ExitCode::SUCCESS);
    }
}
