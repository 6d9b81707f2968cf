//! Study: the free-space flow near the rim against the exact squirmer field, by slip source and mesh.
//!
//!     cargo run --release -p janus-scene --example flow_rim_study -- LAP GRADING STK SOURCE
//!
//! LAP, GRADING: the Laplace mesh; STK: a Janus Stokes level, or 0 for the Laplace mesh itself;
//! SOURCE: `exact` (the series slip L2-projected element by element, one-sided) or `bem` (the
//! scene pipeline); a fifth argument sets beta (default -2). Prints line errors and the meridian
//! far / near / rim maxima. Environment: `STUDY_LAYERS=RATE` anisotropic rim layers (GRADING is then
//! the first layer's 1/width, RATE the growth), `STUDY_SLIP=recovered|interpolant` the gradient,
//! `STUDY_ACC` / `STUDY_FAST` finer / coarser field quadrature, `STUDY_ASM` the default (not fast)
//! assembly quadrature, `STUDY_MODES` the reference's 500 against 2000 modes.

use janus_bem::stokes::{FlowField, FlowOptions, SlipData, StokesOptions};
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{JanusBem, MeshSpec, Singularity, SlipGradient};
use janus_scene::squirmer::Squirmer;
use janus_series::concentration::{surface_field, Placement};
use janus_series::{JanusBalance, Truncation};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::time::Instant;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// A meridian-grid sample: `(r, distance to the rim, |u - u_exact|, |u_exact|)`.
type Sample = (f64, f64, f64, f64);

fn main() -> Res<()> {
    let a: Vec<String> = std::env::args().collect();
    let lap: u32 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(2);
    let grading: f64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let stk: u32 = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(2);
    let source = a.get(4).cloned().unwrap_or_else(|| "bem".into());
    let beta: f64 = a.get(5).and_then(|s| s.parse().ok()).unwrap_or(-2.0);
    let chi = 0.0;
    let t0 = Instant::now();
    let sq = Squirmer::from_series(chi, beta, 1.0, 500, 1500)?;
    let mut spec = MeshSpec::new(lap);
    spec.grading = grading;
    if let Ok(rate) = std::env::var("STUDY_LAYERS") {
        spec.rim_layers = true;
        spec.grading_rate = rate.parse::<f64>()?;
    }
    let bem = JanusBem::new(chi, &spec)?;
    let sol = bem.solve(Singularity {
        alpha: 0.0,
        r: 10.0,
        theta: 0.0,
    })?;
    let mesh = if stk == 0 {
        StokesMesh::Same
    } else {
        StokesMesh::Janus {
            level: stk,
            exact_sphere: true,
        }
    };
    let sopts = if std::env::var("STUDY_ASM").is_ok() {
        StokesOptions::default()
    } else {
        StokesOptions::default().fast_quadrature()
    };
    let route = StokesRoute::with_mesh(&bem, mesh, &sopts)?;
    let p = route.problem();
    let space = p.space();
    let nb = space.order().nodes();
    let emitting: Vec<bool> = space.prepared().iter().map(|q| q.centre.z > -chi).collect();
    let t_setup = t0.elapsed().as_secs_f64();
    let balance = JanusBalance::new(chi)?;
    let placement = Placement {
        alpha: 0.0,
        r: 10.0,
        theta: 0.0,
    };
    let rim = (-chi).acos();
    let exact_slip = |x: &Vector3<f64>, em: bool| -> Res<Vector3<f64>> {
        let n = x.normalize();
        let mut theta = n.z.clamp(-1.0, 1.0).acos();
        let phi = n.y.atan2(n.x);
        theta = if em {
            theta.min(rim - 1e-9)
        } else {
            theta.max(rim + 1e-9)
        };
        let f = surface_field(balance, placement, theta, 0.0, Truncation::default())?;
        let s = f.slip(beta);
        let (st, ct) = theta.sin_cos();
        let ut = -st * s[0] - ct * s[1];
        Ok(Vector3::new(ct * phi.cos(), ct * phi.sin(), -st) * ut)
    };
    let es: Vec<[Vector3<f64>; 6]> = if source == "exact" {
        // Element-wise L2 projection of the exact slip on the Stokes surface rule.
        let ne = space.elements().len();
        let mut m = vec![nalgebra::DMatrix::<f64>::zeros(nb, nb); ne];
        let mut b = vec![nalgebra::DMatrix::<f64>::zeros(nb, 3); ne];
        for q in p.surface_rule() {
            let e = q.point.element;
            let v = exact_slip(&q.point.x, emitting[e])?;
            for i in 0..nb {
                for j in 0..nb {
                    m[e][(i, j)] += q.w * q.shape[i] * q.shape[j];
                }
                for c in 0..3 {
                    b[e][(i, c)] += q.w * q.shape[i] * v[c];
                }
            }
        }
        (0..ne)
            .map(|e| {
                let x = m[e]
                    .clone()
                    .lu()
                    .solve(&b[e])
                    .ok_or("singular mass matrix")?;
                let mut out = [Vector3::zeros(); 6];
                for (k, o) in out.iter_mut().enumerate().take(nb) {
                    *o = Vector3::new(x[(k, 0)], x[(k, 1)], x[(k, 2)]);
                }
                Ok(out)
            })
            .collect::<Res<Vec<_>>>()?
    } else {
        Vec::new()
    };
    let full = if source == "exact" {
        p.solve_full(&SlipData::PerElement(&es))?
    } else {
        // The scenes' choice: the P2 interpolant's gradient on the Laplace mesh itself (rim layers),
        // each cap's recovered gradient on a Janus Stokes mesh; STUDY_SLIP=recovered|interpolant
        // overrides (the interpolant needs STK = 0).
        let gradient = match std::env::var("STUDY_SLIP").as_deref() {
            Ok("recovered") => SlipGradient::Recovered,
            Ok("interpolant") => SlipGradient::Interpolant,
            _ if stk == 0 => SlipGradient::Interpolant,
            _ => SlipGradient::Recovered,
        };
        let params = janus_core::JanusParams::new(chi, beta, 1.0)?;
        let flow = janus_particle::JanusFlow::new(&route, &sol, params, gradient)?;
        flow.solve(&flow.target()?)?.corrected
    };
    let t_solve = t0.elapsed().as_secs_f64() - t_setup;
    let mut fopts = FlowOptions::default();
    if std::env::var("STUDY_ACC").is_ok() {
        fopts.quadrature = Some(janus_bem::integrate::QuadratureOptions {
            far_ratio: 16.0,
            mid_ratio: 4.0,
            mid_points: 12,
            ..Default::default()
        });
    }
    if std::env::var("STUDY_FAST").is_ok() {
        fopts.quadrature = Some(janus_bem::integrate::QuadratureOptions {
            far_ratio: 4.0,
            mid_ratio: 1.2,
            ..Default::default()
        });
    }
    let field = FlowField::new(p, &full, &fopts);
    println!(
        "lap {lap} grading {grading} stk {stk} source {source}: Stokes DOF {} elements {}, U = {:.7} (exact {:.7}), setup {t_setup:.1} s solve {t_solve:.1} s",
        3 * space.n_dofs(),
        space.elements().len(),
        full.velocity.u.z,
        sq.speed()
    );
    let rs = [1.02, 1.05, 1.1, 1.2, 2.0, 5.0];
    if std::env::var("STUDY_MODES").is_ok() {
        let sq2 = Squirmer::from_series(chi, beta, 1.0, 2000, 4000)?;
        for theta in [0.5 * PI + 0.03, 0.5 * PI - 0.03] {
            for &r in &rs {
                let x = Vector3::new(theta.sin(), 0.0, theta.cos()) * r;
                let (u1, u2) = (sq.velocity(&x), sq2.velocity(&x));
                println!(
                    "  modes check theta {theta:.4} r {r}: |u| {:.5} rel diff {:.1e}",
                    u2.norm(),
                    (u1 - u2).norm() / u2.norm()
                );
            }
        }
    }
    for (name, theta) in [
        ("front", 0.05),
        ("pi/4", 0.25 * PI),
        ("rim+0.03", 0.5 * PI + 0.03),
        ("rim-0.03", 0.5 * PI - 0.03),
        ("3pi/4", 0.75 * PI),
        ("back", PI - 0.05),
    ] {
        let e: Vec<String> = rs
            .iter()
            .map(|&r| {
                let x = Vector3::new(theta.sin() * 0.8, theta.sin() * 0.6, theta.cos()) * r;
                let want = sq.velocity(&x);
                Ok(format!(
                    "{:.1e}",
                    (field.velocity(&x)? - want).norm() / want.norm()
                ))
            })
            .collect::<Res<Vec<_>>>()?;
        println!("  {name:9} {}", e.join(" "));
    }
    // Meridian grid: r in [1.02, 3] (120), theta in (0, pi) (60); errors relative to max |u_exact| at r >= 1.2.
    let t1 = Instant::now();
    let pts: Vec<(f64, f64)> = (0..120)
        .flat_map(|i| {
            (0..60).map(move |j| (1.02 + 1.98 * i as f64 / 119.0, PI * (j as f64 + 0.5) / 60.0))
        })
        .collect();
    let res: Vec<Sample> = pts
        .iter()
        .map(|&(r, t)| {
            let x = Vector3::new(t.sin(), 0.0, t.cos()) * r;
            let want = sq.velocity(&x);
            let err = (field.velocity(&x)? - want).norm();
            let d = ((x.x - rim.sin()).powi(2) + (x.z + chi).powi(2)).sqrt();
            Ok((r, d, err, want.norm()))
        })
        .collect::<Res<Vec<_>>>()?;
    let scale = res
        .iter()
        .filter(|v| v.0 >= 1.2)
        .map(|v| v.3)
        .fold(0.0, f64::max);
    let mx = |f: &dyn Fn(&Sample) -> bool| {
        res.iter().filter(|v| f(v)).map(|v| v.2).fold(0.0, f64::max) / scale
    };
    println!(
        "  meridian (scale {scale:.3}): r>=2 {:.2e}  r>=1.2 {:.2e}  1.02<=r<1.2 {:.2e}  rim<0.15 {:.2e}  rim-zone excl. {:.2e}  [{:.1} s]",
        mx(&|v| v.0 >= 2.0),
        mx(&|v| v.0 >= 1.2),
        mx(&|v| v.0 < 1.2),
        mx(&|v| v.1 < 0.15),
        mx(&|v| v.0 < 1.2 && v.1 >= 0.15),
        t1.elapsed().as_secs_f64()
    );
    let worst = pts
        .iter()
        .zip(&res)
        .filter(|(_, v)| v.0 < 1.2 && v.1 >= 0.15)
        .max_by(|a, b| a.1 .2.total_cmp(&b.1 .2));
    if let Some(((r, t), v)) = worst {
        println!(
            "  worst off the rim zone at r = {r:.3}, theta = {t:.3}: {:.2e} (|u_exact| {:.3})",
            v.2 / scale,
            v.3
        );
    }
    println!(
        "  rim bands: d<0.04 {:.2e}  0.04-0.08 {:.2e}  0.08-0.15 {:.2e}; r=1.02 ring {:.2e}, r>=1.04 {:.2e}",
        mx(&|v| v.1 < 0.04),
        mx(&|v| v.1 >= 0.04 && v.1 < 0.08),
        mx(&|v| v.1 >= 0.08 && v.1 < 0.15),
        mx(&|v| v.0 < 1.025),
        mx(&|v| v.0 >= 1.04 && v.0 < 1.2),
    );
    Ok(())
}
