//! The Janus spheroid at its on-axis trap next to a sink (paper Fig. 7a's parameters: chi = 0,
//! beta = 10, alpha = -10, Theta = pi, d-hat toward the sink): finds R* with U_R = 0 by bisection on
//! the axisymmetric BEM's resistance-route velocity, then draws the concentration and the lab-frame
//! streamlines of `janus_particle::SpheroidFields` in the plane of motion (the style of
//! `janus field docs/scenes/fig7a.toml`).
//!
//! ```text
//! cargo run --release -p janus-scene --example spheroid_trap -- --aspect 2 --out docs/figures [--n 160] [--force]
//! ```
//!
//! Writes `spheroid_trap_A<aspect>.png` and `.svg` (refuses to overwrite without `--force`) and prints R*, the
//! velocities at R* by both Stokes routes and the timings.

use janus_core::{JanusParams, PlanarVelocity};
use janus_particle::{AxisymmetricStokesJanus, FieldFrame, SpheroidFields};
use janus_plot::render_panels;
use janus_scene::compute::{GridField, PointStatus, SceneResult, StageTimes, VelocityReport};
use janus_scene::output::{figure_with, ParticleOutline};
use janus_scene::Scene;
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::path::PathBuf;
use std::time::Instant;

const CHI: f64 = 0.0;
const BETA: f64 = 10.0;
const ALPHA: f64 = -10.0;

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut aspect = 2.0;
    let mut n = 160usize;
    let mut out = PathBuf::from("docs/figures");
    let mut force = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--aspect" => aspect = args.next().ok_or("--aspect needs a value")?.parse()?,
            "--n" => n = args.next().ok_or("--n needs a value")?.parse()?,
            "--out" => out = PathBuf::from(args.next().ok_or("--out needs a folder")?),
            "--force" => force = true,
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    if !(16..=1000).contains(&n) {
        return Err(format!("--n must lie in 16..=1000, got {n}").into());
    }
    let file = out.join(format!("spheroid_trap_A{aspect}.png"));
    let svg_file = file.with_extension("svg");
    if let Some(f) = [&file, &svg_file]
        .into_iter()
        .find(|f| f.exists() && !force)
    {
        return Err(format!("{} exists (use --force to overwrite)", f.display()).into());
    }
    let t0 = Instant::now();
    let janus = AxisymmetricStokesJanus::spheroid(aspect, CHI)?;
    let setup = t0.elapsed().as_secs_f64();
    let params = JanusParams::new(CHI, BETA, 1.0)?;
    let theta = PI;
    let c = janus.meridian().c();
    let ur = |r: f64| -> Result<f64, Box<dyn std::error::Error>> {
        Ok(janus.resistance_velocity(&params, ALPHA, r, theta)?.u_r)
    };
    // Bracket: from a gap of 0.05 at the tip outward in steps of 0.25.
    let (mut lo, mut hi) = (c + 0.05, c + 0.3);
    let f_lo = ur(lo)?;
    while ur(hi)?.signum() == f_lo.signum() {
        lo = hi;
        hi += 0.25;
        if hi > 20.0 {
            return Err("no sign change of U_R for R up to 20".into());
        }
    }
    let s_lo = ur(lo)?.signum();
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if ur(m)?.signum() == s_lo {
            lo = m;
        } else {
            hi = m;
        }
    }
    let r_star = 0.5 * (lo + hi);
    let stable = ur(r_star - 0.01)? > 0.0 && ur(r_star + 0.01)? < 0.0;
    let t1 = Instant::now();
    let fields = SpheroidFields::new(&janus, &params, ALPHA, r_star, theta)?;
    let v = fields.velocity();
    let vr = fields.resistance_velocity();
    println!(
        "aspect {aspect} (b = {:.6}, c = {c:.6}), chi {CHI}, beta {BETA}, alpha {ALPHA}, Theta = pi: R* = {r_star:.9} (gap {:.6}; {} trap), U at R*: full ({:.3e}, {:.3e}, {:.3e}), resistance ({:.3e}, {:.3e}, {:.3e}); set-up {setup:.1} s",
        janus.meridian().b(),
        r_star - c,
        if stable { "stable" } else { "not a stable" },
        v.u_r,
        v.u_phi,
        v.omega_z,
        vr.u_r,
        vr.u_phi,
        vr.omega_z,
    );
    // The grid of fig7a.toml, widened to keep the sink 1.5 inside the left edge.
    let xlo = (-r_star - 1.5).min(-5.0);
    let half = 0.5 * (2.5 - xlo);
    let toml = format!(
        "title = \"Janus spheroid A = {aspect} at its trap: beta = 10, alpha = -10, Theta = pi, R* = {r_star:.4}\"\n\
         [particle]\nchi = 0.0\nbeta = 10.0\ntheta_over_pi = 1.0\n\
         [singularity]\nalpha = -10.0\nr = {r_star}\n\
         [outputs.grid]\nx = [{xlo}, 2.5]\ny = [{}, {half}]\nnx = {n}\nny = {n}\n\
         concentration = true\nflow = true\nseries_check = false\nflow_style = \"streamlines\"\n",
        -half
    );
    let scene = Scene::parse(&toml)?;
    let spec = scene.grid.clone().ok_or("the scene has no grid")?;
    let pts: Vec<Vector3<f64>> = (0..n * n)
        .map(|k| {
            let (x, y) = spec.point(k % n, k / n);
            Vector3::new(x, y, 0.0)
        })
        .collect();
    let sink = Vector3::new(-r_star, 0.0, 0.0);
    let status: Vec<PointStatus> = pts
        .iter()
        .map(|p| {
            if !fields.is_exterior(p) {
                PointStatus::Inside
            } else if (p - sink).norm() < 1e-9 {
                PointStatus::AtSingularity
            } else {
                PointStatus::Fluid
            }
        })
        .collect();
    let values = fields.evaluate(&pts, FieldFrame::Lab)?;
    let mut cvals = vec![f64::NAN; n * n];
    let mut uvals = vec![[f64::NAN; 3]; n * n];
    for (k, val) in values.iter().enumerate() {
        if let (Some(f), PointStatus::Fluid) = (val, status[k]) {
            cvals[k] = f.concentration;
            uvals[k] = [f.flow.x, f.flow.y, f.flow.z];
        }
    }
    let field_s = t1.elapsed().as_secs_f64();
    println!("grid {n} x {n}: {field_s:.1} s");
    let res = SceneResult {
        scene: scene.clone(),
        velocities: VelocityReport {
            series: PlanarVelocity::new(f64::NAN, f64::NAN, f64::NAN),
            series_err_bound: f64::NAN,
            bem_eq3: None,
            stokes_by_parts: Some(vr),
            stokes_full_uncorrected: None,
            stokes_full: Some(v),
        },
        grid: Some(GridField {
            spec,
            status,
            c: Some(cvals),
            c_series: None,
            u: Some(uvals),
        }),
        points: None,
        surface: None,
        deviation: None,
        points_deviation: None,
        flow_deviation: None,
        dofs: (janus.source_nodes(), 3 * janus.nodes()),
        times: StageTimes::default(),
    };
    let outline = ParticleOutline {
        b: janus.meridian().b(),
        c,
    };
    // At the trap U_R = 0: no direction-of-motion arrow.
    let fig = figure_with(&res, outline, (0.0, 0.0)).ok_or("no grid")?;
    let pic = render_panels(&[fig], 1, 900, 900)?;
    std::fs::create_dir_all(&out)?;
    std::fs::write(&file, pic.png)?;
    std::fs::write(&svg_file, pic.svg)?;
    println!("wrote {} and {}", file.display(), svg_file.display());
    Ok(())
}
