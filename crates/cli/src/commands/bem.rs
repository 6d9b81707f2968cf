//! `janus bem concentration|velocity`: the Laplace BEM (janus-particle) on a CSV of cases;
//! `janus bem flow`: a scene's flow and concentration on its grid and at points ([`super::bem_flow`]).
//!
//! This module parses the arguments, reads the cases and writes the CSV; the defaults and the checks of
//! the settings are `janus_particle::batch::request`'s, the rows and the table
//! `janus_particle::batch::table`'s, the meshes, their cache, the near-contact policy, the timing and
//! the error estimate `janus_particle::batch::BemBatch`'s.
//!
//! Columns are those of the series commands (`janus series concentration|velocity`) plus `dof` (of the
//! mesh used), `time_s` (wall-clock seconds of the row: the solve and evaluation, plus the mesh,
//! assembly and factorization when the row is the first to need that mesh) and `err_est` (a Richardson
//! estimate from the same quantity on the mesh one level coarser, `|fine - coarse| / (2^p - 1)` with
//! p = 3; empty on level 1). The series' `err_bound` (and `terms`) columns are kept, empty: the BEM gives
//! no rigorous bound.
//!
//! - concentration: in `chi,alpha,r,theta,theta_s,phi_s` (optional `r_p` for exterior points), out adds
//!   `c,err_bound,dof,time_s,err_est`. `--method axisymmetric` (default): every azimuthal mode on the
//!   meridian (`janus_particle::all_modes::AllModesJanus`: the sphere or, with `--shape spheroid
//!   --aspect A`, the spheroid, a surface point's `theta_s` then the meridian parameter; the cap-flux
//!   part once per chi, the point source's modes once per `(r, theta)` and kept for the following rows;
//!   exterior points, `r_p (sin theta_s cos phi_s, sin theta_s sin phi_s, cos theta_s)` outside the body,
//!   by the representation formula of every mode; `err_est` the solver's estimate: three times the
//!   difference from a coarser cut plus the mode truncation; `dof` the unknowns over every mode; no
//!   `--level` or `--grading`). `--method mesh`: one mesh per chi
//!   (exact sphere geometry, P2, graded toward the rim by `--grading`, default 2), factored once for all
//!   rows with that chi; surface values from the recovered local fits, exterior points by the
//!   representation formula; the sphere only. The 3D mesh's cap flux (`--cap-flux`, velocity routes too):
//!   `rim` (default) the rim's known singular part subtracted and added exactly (`janus_bem::rim`),
//!   `mesh` per-cap constants on the mesh, `meridian` borrowed from the axisymmetric solver; the
//!   first two are the 3D method alone.
//! - velocity: in `chi,beta,alpha,u0,r,theta`, out adds `u_r,u_phi,omega_z,err_bound,terms,dof,time_s,
//!   err_est`. `--route axisymmetric` (default): the sphere's reciprocal-theorem velocities in adjoint
//!   form on the axisymmetric solver (`janus_particle::AxisymmetricJanus`: the rim resolved on the
//!   meridian; one set-up per chi, about 1 ms per row; `err_est` the difference from a coarser cut of
//!   the meridian, `dof` the unknowns of its two Fourier modes; `--level` and `--grading` do not apply);
//!   `--route eq3`: the sphere's reciprocal-theorem formulas (Eq. 3) on the 3D
//!   Laplace slip; `--route resistance` (alias `stokes`): the Stokes BEM resistance route
//!   (`janus_particle::stokes_route`: six rigid-body tractions on a Janus mesh one level coarser with
//!   exact sphere geometry, factored once per mesh, then O(N) per row), valid for any body;
//!   `--route full`: the traction solve with the rim-discontinuous slip on the same Stokes mesh
//!   (`janus_particle::JanusFlow`), about 2 s per row, accurate to the recovered slip's rim
//!   error (a few 1e-3, docs/bem-stokes.md). Rows with
//!   `r >= 1.5` share one rim-graded mesh per chi; a near-contact row (`r < 1.5`) gets a mesh one level
//!   coarser refined toward the surface point
//!   nearest the singularity (cached per `(chi, r, theta)`).
//!
//! `--shape spheroid --aspect A` (velocity, axisymmetric route): the equal-volume Janus spheroid
//! (`janus_particle::SpheroidJanus`: the concentration's azimuthal modes 0 and 1 and the Stokes
//! resistance route on the meridian, one set-up of two cuts per `(A, chi)`, a few ms per row, `err_est`
//! the cuts' difference plus a rounding floor); `theta` orients its axis d-hat as for the sphere and a
//! row whose singularity is inside or on the body fails (docs/spheroids.md).
//!
//! `--shard K/N` runs the data rows i with i % N == K - 1 and makes `--out` a folder holding
//! `concentration.csv` or `velocity.csv` and `shard.json`; `janus merge` joins the shards, the `time_s`
//! column keeping each shard's values ([`super::merge`]). A row's values do not depend on which other
//! rows ran (the mesh cache only saves time).

use super::series::{by_line, values};
use crate::args::{BatchFiles, MemoryLimit, ShapeOptions, ShardArg};
use crate::shard::{settings, BatchInput};
use crate::table::{has_column, parse_rows, report};
use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use janus_particle::batch::request::{BatchRequest, Quantity};
use janus_particle::batch::table::{concentration_table, velocity_table};
use janus_particle::batch::ConcentrationMethod;
use janus_series::batch::{concentration_columns, EXTERIOR_COLUMN, VELOCITY_COLUMNS};
use std::process::ExitCode;

/// BEM subcommands.
#[derive(Debug, Subcommand)]
pub enum BemCommand {
    /// Surface (or exterior) concentration for a CSV of cases (Laplace BEM): by default every azimuthal
    /// mode on the meridian (sphere or spheroid), or `--method mesh` (the 3D mesh, sphere only).
    Concentration(ConcentrationArgs),
    /// U_R, U_phi, Omega_z from the BEM slip (Eq. 3, or the Stokes BEM with --route), for a CSV of cases.
    Velocity(BatchArgs),
    /// Flow and concentration of a scene on its plane grid and at points (CSV with columns x,y,z in the
    /// scene's lab frame): writes STEM.points.csv (x,y,z,c,ux,uy,uz,inside,c_series), STEM.points.vtk
    /// (POLYDATA vertices), the grid's STEM.csv/.vtk/.png as `janus field` does, and STEM.md.
    Flow(crate::commands::bem_flow::FlowArgs),
}

/// Arguments of the batch commands.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// Header as for the series command; the output adds dof, time_s, err_est.
    #[command(flatten)]
    pub files: BatchFiles,
    /// Mesh level of the 3D BEM (ring-generator level; DOF about 2000 at level 3, 8000 at level 4;
    /// default 3). Not for the axisymmetric velocity route or concentration method, which have no mesh.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=5))]
    pub level: Option<u32>,
    /// Rim grading of the ring mesh (edge length away from the rim over edge length on the rim; 1 is
    /// uniform). The concentration is log-singular at the rim (the flux jumps there); grading 2 cuts
    /// the velocity error of a Janus particle about 4x for 1.3x the DOF (docs/bem-stokes.md). Default 2;
    /// not for the axisymmetric velocity route or concentration method.
    #[arg(long)]
    pub grading: Option<f64>,
    /// Where the 3D mesh takes the cap flux (the rim's log-singular part of the concentration) from:
    /// `rim` (default: its known singular part subtracted and added exactly, the rest on the mesh),
    /// `mesh` (per-cap constants solved on the mesh) or `meridian` (borrowed from the axisymmetric
    /// solver: the sphere only). `rim` and `mesh` are the 3D method alone (docs/bem-laplace.md, "The 3D
    /// routes on a random box"). Not for the axisymmetric route or method.
    #[arg(long, value_enum)]
    pub cap_flux: Option<CapFlux>,
    #[command(flatten)]
    pub memory: MemoryLimit,
    /// Velocity route: the axisymmetric adjoint route (default; the rim resolved on the meridian, no mesh
    /// level), the sphere's Eq. 3 on the 3D Laplace slip, or the 3D Stokes BEM (resistance or full).
    #[arg(long, value_enum, default_value_t = Route::Axisymmetric)]
    pub route: Route,
    /// `--shape` and `--aspect` (the spheroid is for `bem velocity` on the axisymmetric route).
    #[command(flatten)]
    pub shape: ShapeOptions,
    #[command(flatten)]
    pub shard: ShardArg,
}

/// The cap-flux source of the 3D mesh (`--cap-flux`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CapFlux {
    /// The rim's known singular part subtracted and added exactly, the rest on the 3D mesh.
    Rim,
    /// Per-cap constants solved on the 3D mesh.
    Mesh,
    /// Borrowed from the axisymmetric solver on the meridian (the sphere only).
    Meridian,
}

impl From<CapFlux> for janus_particle::CapFluxSource {
    fn from(c: CapFlux) -> Self {
        match c {
            CapFlux::Rim => Self::Rim,
            CapFlux::Mesh => Self::Mesh,
            CapFlux::Meridian => Self::Meridian,
        }
    }
}

/// Arguments of `bem concentration`: the batch's and the method.
#[derive(Debug, Args)]
pub struct ConcentrationArgs {
    #[command(flatten)]
    pub batch: BatchArgs,
    /// How the concentration is solved: `axisymmetric` (default; the sphere and the spheroid) or
    /// `mesh` (the sphere).
    #[arg(long, value_enum)]
    pub method: Option<Method>,
}

/// How `bem concentration` solves the Laplace problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// Every azimuthal mode m = 0..M of the point source on the meridian (graded Gauss panels toward
    /// the singularity's foot and the rim) plus the cap flux's mode 0: the sphere or the spheroid
    /// (on the spheroid a surface point's theta_s is the meridian parameter t of (b sin t cos phi_s,
    /// b sin t sin phi_s, c cos t)), surface and exterior points, about 1e-12 against the series; one
    /// solve per (r, theta), kept for the following rows; no --level or --grading; err_est three times
    /// the difference from a coarser cut plus the mode truncation, dof the unknowns over every mode
    /// (docs/fields.md, "Every azimuthal mode").
    Axisymmetric,
    /// The 3D curved-P2 Laplace BEM at --level and --level - 1 (the sphere; surface and exterior
    /// points); err_est the Richardson estimate.
    Mesh,
}

impl Method {
    fn concentration_method(self) -> ConcentrationMethod {
        match self {
            Method::Axisymmetric => ConcentrationMethod::Axisymmetric,
            Method::Mesh => ConcentrationMethod::Mesh,
        }
    }
}

/// How the velocities are obtained from the Laplace solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Route {
    /// The sphere's reciprocal-theorem formulas in adjoint form on the axisymmetric solver: the rim
    /// singularity resolved on the meridian by graded Gauss panels; one set-up per chi (about 2.5 s),
    /// about 1 ms per row, 1e-11 against the series; `--level` and `--grading` do not apply, `dof` is
    /// the unknowns of both Fourier modes, `err_est` the difference from a coarser cut
    /// (docs/bem-laplace.md).
    Axisymmetric,
    /// The sphere's reciprocal-theorem formulas (paper Eq. 3) on the 3D curved-P2 Laplace BEM.
    Eq3,
    /// The Stokes BEM resistance route: six rigid-body problems once per mesh, reciprocal theorem per
    /// row (`stokes` is accepted as an alias).
    #[value(alias = "stokes")]
    Resistance,
    /// The Stokes BEM full route: the traction solve with the six force- and torque-free constraints
    /// for the Laplace slip, discontinuous at the rim (each cap's recovered slip, its stresslet moments
    /// from the by-parts rule), on the same mesh as the resistance route. No rigid-mode correction, so
    /// it is an independent check of the resistance route, limited by the recovered slip's moments.
    Full,
}

impl Route {
    fn velocity_route(self) -> janus_particle::Route {
        match self {
            Route::Axisymmetric => janus_particle::Route::Axisymmetric,
            Route::Eq3 => janus_particle::Route::Eq3,
            Route::Resistance => janus_particle::Route::Resistance,
            Route::Full => janus_particle::Route::Full,
        }
    }
}

/// Run a BEM subcommand.
pub fn run(cmd: BemCommand) -> Result<ExitCode> {
    match cmd {
        BemCommand::Concentration(a) => batch(
            &a.batch,
            Quantity::Concentration,
            Some(
                a.method
                    .unwrap_or(Method::Axisymmetric)
                    .concentration_method(),
            ),
        ),
        BemCommand::Velocity(a) => batch(&a, Quantity::Velocity, None),
        BemCommand::Flow(a) => crate::commands::bem_flow::run(&a),
    }
}

/// Run a batch: the request checked and its memory allowed, then the output checked and the input
/// read, before any work; then the library's table written.
fn batch(
    args: &BatchArgs,
    quantity: Quantity,
    method: Option<ConcentrationMethod>,
) -> Result<ExitCode> {
    let velocity = quantity == Quantity::Velocity;
    let plan = BatchRequest {
        quantity,
        level: args.level,
        grading: args.grading,
        cap_flux: args.cap_flux.map(Into::into),
        route: args.route.velocity_route(),
        method,
        spheroid: args.shape.is_spheroid(),
        aspect: args.shape.aspect,
    }
    .plan()?;
    args.memory.check(&plan.memory_what, plan.memory_bytes)?;
    let (command, name) = if velocity {
        ("bem velocity", "velocity.csv")
    } else {
        ("bem concentration", "concentration.csv")
    };
    let files = &args.files;
    let out = files.output(args.shard.shard, name)?;
    let input = BatchInput::read(
        &files.cases,
        args.shard.shard,
        command,
        settings(plan.settings),
    )?;
    let exterior = !velocity && has_column(&input.text, EXTERIOR_COLUMN);
    let cols = if velocity {
        VELOCITY_COLUMNS.to_vec()
    } else {
        concentration_columns(exterior)
    };
    let (rows, errors) = parse_rows(input.rows_text(), &cols)
        .with_context(|| format!("in {}", files.cases.display()))?;
    let mut bem = plan.batch;
    let table = if velocity {
        velocity_table(&mut bem, &values(&rows))?
    } else {
        concentration_table(&mut bem, &values(&rows), exterior)?
    };
    let (text, lines, errors) = by_line(table, &rows, errors);
    out.write(&text, input.record(), &lines, &errors)?;
    report(lines.len(), &errors)
}
