//! `janus bem concentration|velocity`: the Laplace BEM (janus-particle) on a CSV of cases;
//! `janus bem flow`: a scene's flow and concentration on its grid and at points ([`super::bem_flow`]).
//!
//! Columns are those of the series commands (`janus series concentration|velocity`) plus `dof` (of the
//! mesh used), `time_s` (wall-clock seconds of the row: the solve and evaluation, plus the mesh,
//! assembly and factorization when the row is the first to need that mesh) and `err_est` (a Richardson
//! estimate from the same quantity on the mesh one level coarser, `|fine - coarse| / (2^p - 1)` with
//! p = 3; empty on level 1). The series' `err_bound` (and `terms`) columns are kept, empty: the BEM gives
//! no rigorous bound.
//!
//! - concentration: in `chi,alpha,r,theta,theta_s,phi_s` (optional `r_p` for exterior points), out adds
//!   `c,err_bound,dof,time_s,err_est`. One mesh per chi (exact sphere geometry, P2, graded toward the
//!   rim by `--grading`, default 2), factored once for all rows with that chi; surface values from the
//!   recovered local fits.
//! - velocity: in `chi,beta,alpha,u0,r,theta`, out adds `u_r,u_phi,omega_z,err_bound,terms,dof,time_s,
//!   err_est`. `--route eq3` (default): the sphere's reciprocal-theorem formulas (Eq. 3) on the
//!   Laplace slip; `--route resistance` (alias `stokes`): the Stokes BEM resistance route
//!   (`janus_particle::stokes_route`: six rigid-body tractions on a Janus mesh one level coarser with
//!   exact sphere geometry, factored once per mesh, then O(N) per row), valid for any body;
//!   `--route full`: the traction solve with the rim-discontinuous slip on the same Stokes mesh
//!   (`janus_particle::JanusFlow`), about 2 s per row, accurate to the recovered slip's rim
//!   error (a few 1e-3, docs/bem-stokes.md). Rows with
//!   `r >= 1.5` share one rim-graded mesh per chi; a near-contact row (`r < 1.5`) gets a mesh one level
//!   coarser refined toward the surface point
//!   nearest the singularity (cached per `(chi, r, theta)`).

use crate::output::write_atomic;
use crate::table::{num, read_rows, report};
use anyhow::{bail, Result};
use clap::{Args, Subcommand};
use janus_bem::stokes::StokesOptions;
use janus_core::JanusParams;
use janus_particle::frame::Frame;
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{
    richardson_error, JanusBem, JanusFlow, MeshSpec, NearContact, ParticleError, Singularity,
    SlipGradient,
};
use std::collections::HashMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

/// BEM subcommands.
#[derive(Debug, Subcommand)]
pub enum BemCommand {
    /// Surface (or exterior) concentration for a CSV of cases (Laplace BEM).
    Concentration(BatchArgs),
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
    /// Input CSV (header as for the series command).
    #[arg(long)]
    pub cases: PathBuf,
    /// Output CSV (written atomically; never overwritten without --force).
    #[arg(long)]
    pub out: PathBuf,
    /// Mesh level (ring-generator level; DOF about 2000 at level 3, 8000 at level 4).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=5))]
    pub level: u32,
    /// Rim grading of the ring mesh (edge length away from the rim over edge length on the rim; 1 is
    /// uniform). The concentration is log-singular at the rim (the flux jumps there); grading 2 cuts
    /// the velocity error of a Janus particle about 4x for 1.3x the DOF (docs/bem-stokes.md).
    #[arg(long, default_value_t = 2.0)]
    pub grading: f64,
    /// Velocity route: the sphere's Eq. 3 on the Laplace slip, or the Stokes BEM (resistance or full).
    #[arg(long, value_enum, default_value_t = Route::Eq3)]
    pub route: Route,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
}

/// How the velocities are obtained from the Laplace solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Route {
    /// The sphere's reciprocal-theorem formulas (paper Eq. 3).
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

/// Run a BEM subcommand.
pub fn run(cmd: BemCommand) -> Result<ExitCode> {
    match cmd {
        BemCommand::Concentration(a) => concentration(&a),
        BemCommand::Velocity(a) => velocity(&a),
        BemCommand::Flow(a) => crate::commands::bem_flow::run(&a),
    }
}

/// Richardson order assumed for `err_est` (the observed orders are 3 or more, docs/bem-laplace.md).
const RICHARDSON_ORDER: f64 = 3.0;

/// A mesh with its build time, or its build's error (shared by the rows that need it).
type BuiltMesh = Result<(JanusBem, f64), Arc<ParticleError>>;

/// Meshes built on demand, keyed by a bit pattern; a failed build is remembered.
#[derive(Default)]
struct MeshCache {
    meshes: HashMap<Vec<u64>, BuiltMesh>,
}

impl MeshCache {
    /// Ensure the mesh `key` exists; returns the build time if it was built now.
    fn ensure(&mut self, key: Vec<u64>, chi: f64, spec: &MeshSpec) -> f64 {
        if self.meshes.contains_key(&key) {
            return 0.0;
        }
        let t0 = Instant::now();
        let built = JanusBem::new(chi, spec).map_err(Arc::new);
        let t = t0.elapsed().as_secs_f64();
        self.meshes.insert(key, built.map(|b| (b, t)));
        t
    }
    fn get(&self, key: &[u64]) -> Result<&JanusBem> {
        match self.meshes.get(key) {
            Some(Ok((b, _))) => Ok(b),
            Some(Err(e)) => Err(Arc::clone(e).into()),
            None => bail!("mesh not built"),
        }
    }
}

fn check_output(args: &BatchArgs) -> Result<()> {
    if !(args.grading.is_finite() && (1.0..=8.0).contains(&args.grading)) {
        bail!("--grading must lie in [1, 8], got {}", args.grading);
    }
    if args.out.exists() && !args.force {
        bail!(
            "output file {} exists; pass --force to overwrite it",
            args.out.display()
        );
    }
    Ok(())
}

fn concentration_spec(level: u32, grading: f64) -> MeshSpec {
    let mut spec = MeshSpec::new(level);
    spec.grading = grading;
    spec
}

fn concentration(args: &BatchArgs) -> Result<ExitCode> {
    check_output(args)?;
    let header = std::fs::read_to_string(&args.cases).unwrap_or_default();
    let has_rp = header
        .lines()
        .find(|l| !l.trim().is_empty())
        .is_some_and(|h| h.split(',').any(|c| c.trim() == "r_p"));
    let mut cols = vec!["chi", "alpha", "r", "theta", "theta_s", "phi_s"];
    if has_rp {
        cols.push("r_p");
    }
    let (rows, mut errors) = read_rows(&args.cases, &cols)?;
    let mut text = format!("{},c,err_bound,dof,time_s,err_est\n", cols.join(","));
    let mut cache = MeshCache::default();
    let levels: Vec<u32> = if args.level > 1 {
        vec![args.level, args.level - 1]
    } else {
        vec![args.level]
    };
    for row in &rows {
        let v = &row.values;
        let t0 = Instant::now();
        let chi = v[0];
        let sing = Singularity {
            alpha: v[1],
            r: v[2],
            theta: v[3],
        };
        let (ts, ps) = (v[4], v[5]);
        let rp = if has_rp { v[6] } else { 1.0 };
        let mut values = Vec::new();
        let mut dof = 0;
        let mut failure = None;
        for &level in &levels {
            let key = vec![chi.to_bits(), u64::from(level)];
            cache.ensure(key.clone(), chi, &concentration_spec(level, args.grading));
            let result = cache.get(&key).and_then(|bem| {
                let sol = bem.solve(sing)?;
                let c = if rp == 1.0 {
                    sol.surface_concentration(ts, ps)?
                } else {
                    sol.exterior_concentration(&[(rp, ts, ps)])?[0]
                };
                Ok((c, bem.dofs()))
            });
            match result {
                Ok((c, n)) => {
                    if values.is_empty() {
                        dof = n;
                    }
                    values.push(c);
                }
                Err(e) => {
                    failure = Some(e);
                    break;
                }
            }
        }
        if let Some(e) = failure {
            errors.push(format!("line {}: {e}", row.line));
            continue;
        }
        let time_s = t0.elapsed().as_secs_f64();
        let est = match values[..] {
            [f, c] => num(richardson_error(f, c, RICHARDSON_ORDER)),
            _ => String::new(),
        };
        let mut cells: Vec<String> = v.iter().map(|&x| num(x)).collect();
        cells.extend([
            num(values[0]),
            String::new(),
            dof.to_string(),
            num(time_s),
            est,
        ]);
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    write_atomic(&args.out, text.as_bytes(), args.force)?;
    report(text.lines().count() - 1, &errors)
}

/// Mesh for a velocity row: rim-graded per chi, or (near contact) also refined toward the
/// singularity ([`NearContact::Batch`]); exact sphere geometry. The flag says whether it was refined.
fn velocity_spec(level: u32, grading: f64, r: f64, theta: f64) -> (MeshSpec, bool) {
    let mut spec = MeshSpec::for_distance(level, r, theta, NearContact::Batch);
    spec.grading = grading;
    let local = spec.refine.is_some();
    (spec, local)
}

/// `U`, `Omega` (global frame, units of `u0`) from the full route on `route`'s mesh, without the
/// rigid-mode correction ([`JanusFlow::solve_uncorrected`]).
fn full_route_velocity(
    route: &StokesRoute,
    sol: &janus_particle::JanusSolution<'_>,
    params: JanusParams,
) -> Result<janus_core::PlanarVelocity> {
    let full = JanusFlow::new(route, sol, params, SlipGradient::Recovered)?.solve_uncorrected()?;
    let frame = Frame::new(sol.singularity().theta);
    let (u, w) = (
        frame.to_global(&full.velocity.u),
        frame.to_global(&full.velocity.omega),
    );
    Ok(janus_core::PlanarVelocity {
        u_r: u.x,
        u_phi: u.y,
        omega_z: w.z,
    })
}

fn velocity(args: &BatchArgs) -> Result<ExitCode> {
    check_output(args)?;
    let (rows, mut errors) = read_rows(&args.cases, &["chi", "beta", "alpha", "u0", "r", "theta"])?;
    let mut text = String::from(
        "chi,beta,alpha,u0,r,theta,u_r,u_phi,omega_z,err_bound,terms,dof,time_s,err_est\n",
    );
    let mut cache = MeshCache::default();
    let mut routes: HashMap<Vec<u64>, Result<StokesRoute, Arc<ParticleError>>> = HashMap::new();
    for row in &rows {
        let [chi, beta, alpha, u0, r, theta] = row.values[..] else {
            continue;
        };
        let t0 = Instant::now();
        let sing = Singularity { alpha, r, theta };
        let mut values = Vec::new();
        let mut dof = 0;
        let mut failure = None;
        let levels: Vec<u32> = if args.level > 1 {
            vec![args.level, args.level - 1]
        } else {
            vec![args.level]
        };
        for &level in &levels {
            let (spec, local) = velocity_spec(level, args.grading, r, theta);
            let mut key = vec![chi.to_bits(), u64::from(level)];
            if local {
                key.extend([r.to_bits(), theta.to_bits()]);
            }
            cache.ensure(key.clone(), chi, &spec);
            let result = cache.get(&key).and_then(|bem| {
                let sol = bem.solve(sing)?;
                let v = match args.route {
                    Route::Eq3 => sol.velocity(&JanusParams::new(chi, beta, u0)?)?,
                    Route::Resistance | Route::Full => {
                        let route = routes.entry(key.clone()).or_insert_with(|| {
                            let mesh = StokesMesh::Janus {
                                level: level.saturating_sub(1).max(1),
                                exact_sphere: true,
                            };
                            StokesRoute::with_mesh(bem, mesh, &StokesOptions::default())
                                .map_err(Arc::new)
                        });
                        let route = route.as_ref().map_err(Arc::clone)?;
                        if args.route == Route::Full {
                            full_route_velocity(route, &sol, JanusParams::new(chi, beta, u0)?)?
                        } else {
                            route.velocity(&sol, &JanusParams::new(chi, beta, u0)?)?
                        }
                    }
                };
                Ok((v, bem.dofs()))
            });
            match result {
                Ok((v, n)) => {
                    if values.is_empty() {
                        dof = n;
                    }
                    values.push([v.u_r, v.u_phi, v.omega_z]);
                }
                Err(e) => {
                    failure = Some(e);
                    break;
                }
            }
        }
        if let Some(e) = failure {
            errors.push(format!("line {}: {e}", row.line));
            continue;
        }
        let time_s = t0.elapsed().as_secs_f64();
        let est = match values[..] {
            [f, c] => num((0..3)
                .map(|k| richardson_error(f[k], c[k], RICHARDSON_ORDER))
                .fold(0.0, f64::max)),
            _ => String::new(),
        };
        let mut cells: Vec<String> = [chi, beta, alpha, u0, r, theta]
            .iter()
            .chain(values[0].iter())
            .map(|&x| num(x))
            .collect();
        cells.extend([
            String::new(),
            String::new(),
            dof.to_string(),
            num(time_s),
            est,
        ]);
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    write_atomic(&args.out, text.as_bytes(), args.force)?;
    report(text.lines().count() - 1, &errors)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_batch(kind: &str, input: &str, level: u32) -> (ExitCode, String) {
        run_batch_route(kind, input, level, Route::Eq3)
    }

    fn run_batch_route(kind: &str, input: &str, level: u32, route: Route) -> (ExitCode, String) {
        let dir = tempfile::tempdir().unwrap();
        let cases = dir.path().join("in.csv");
        let out = dir.path().join("out.csv");
        std::fs::write(&cases, input).unwrap();
        let args = BatchArgs {
            cases,
            out: out.clone(),
            level,
            grading: 2.0,
            route,
            force: false,
        };
        let code = match kind {
            "velocity" => velocity(&args).unwrap(),
            _ => concentration(&args).unwrap(),
        };
        let text = std::fs::read_to_string(&out).unwrap();
        // Never overwritten without --force.
        assert!(velocity(&args).is_err());
        (code, text)
    }

    #[test]
    fn velocity_batch_matches_the_series_and_reports_bad_rows() {
        let input = "chi,beta,alpha,u0,r,theta\n0,0,1,1,2,0.9\n0,0,1,1,nan,0\n0,0,1,1,0.9,0\n";
        let (code, text) = run_batch("velocity", input, 2);
        assert_eq!(code, ExitCode::from(1));
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "chi,beta,alpha,u0,r,theta,u_r,u_phi,omega_z,err_bound,terms,dof,time_s,err_est"
        );
        assert_eq!(lines.len(), 2, "{text}");
        let cells: Vec<&str> = lines[1].split(',').collect();
        let v = janus_series::JanusParticle::new(0.0, 0.0, 1.0)
            .unwrap()
            .velocity(1.0, 2.0, 0.9, &janus_series::SeriesOptions::default())
            .unwrap();
        let u_r: f64 = cells[6].parse().unwrap();
        let est: f64 = cells[13].parse().unwrap();
        assert!(
            (u_r - v.velocity.u_r).abs() < 1e-3,
            "{u_r} vs {}",
            v.velocity.u_r
        );
        assert!(est > 0.0 && est < 1e-2);
        assert_eq!(cells[9], "");
    }

    #[test]
    fn stokes_route_matches_the_series() {
        // Measured at level 2 for this row: resistance route 5.9e-5 (the Laplace error), full route
        // 6.0e-3 (the recovered slip's moment error at the rim).
        for (route, tol) in [(Route::Resistance, 2e-3), (Route::Full, 2e-2)] {
            let input = "chi,beta,alpha,u0,r,theta\n0,-2,10,1,2.5,0.9\n";
            let (code, text) = run_batch_route("velocity", input, 2, route);
            assert_eq!(code, ExitCode::SUCCESS);
            let cells: Vec<f64> = text
                .lines()
                .nth(1)
                .unwrap()
                .split(',')
                .take(9)
                .map(|c| c.parse().unwrap())
                .collect();
            let v = janus_series::JanusParticle::new(0.0, -2.0, 1.0)
                .unwrap()
                .velocity(10.0, 2.5, 0.9, &janus_series::SeriesOptions::default())
                .unwrap();
            let scale = v
                .velocity
                .u_r
                .abs()
                .max(v.velocity.u_phi.abs())
                .max(v.velocity.omega_z.abs());
            for (got, want) in cells[6..9].iter().zip(v.velocity.components()) {
                assert!(
                    (got - want).abs() < tol * scale,
                    "{route:?}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn concentration_batch_surface_and_exterior_points() {
        let input =
            "chi,alpha,r,theta,theta_s,phi_s,r_p\n0,1,2,0.9,0.5,0.3,1\n0,1,2,0.9,0.5,0.3,1.5\n";
        let (code, text) = run_batch("concentration", input, 2);
        assert_eq!(code, ExitCode::SUCCESS);
        let b = janus_series::JanusBalance::new(0.0).unwrap();
        for (line, rp) in text.lines().skip(1).zip([1.0, 1.5]) {
            let cells: Vec<&str> = line.split(',').collect();
            let c: f64 = cells[7].parse().unwrap();
            let want = janus_series::concentration::concentration(
                b,
                janus_series::concentration::Placement {
                    alpha: 1.0,
                    r: 2.0,
                    theta: 0.9,
                },
                janus_series::FieldPoint {
                    r_p: rp,
                    theta_s: 0.5,
                    phi_s: 0.3,
                },
                janus_series::Truncation::default(),
            )
            .unwrap()
            .value;
            assert!(
                (c - want).abs() < 1e-2 * want.abs(),
                "r_p {rp}: {c} vs {want}"
            );
        }
    }

    #[test]
    fn near_contact_rows_get_a_refined_mesh() {
        let (spec, local) = velocity_spec(3, 2.0, 1.05, 0.3);
        assert!(local && spec.exact_sphere && spec.grading == 2.0);
        let r = spec.refine.unwrap();
        assert_eq!((spec.level, r.levels), (2, 4));
        assert!((r.radius - 0.2).abs() < 1e-12);
        let (spec, local) = velocity_spec(3, 2.0, 2.0, 0.3);
        assert!(!local && spec.refine.is_none() && spec.level == 3 && spec.grading == 2.0);
    }
}
