//! Convergence and timing report of the Stokes BEM (docs/bem-stokes.md): error against DOF, observed
//! order and time for the translating and rotating sphere, the squirmer (velocity and flow field), the
//! prolate spheroid, and the Janus particle (Laplace BEM slip -> Stokes resistance route) against the
//! series; GMRES iterations of the first-kind system against mesh size.
//!
//! `cargo run --release -p janus-particle --example stokes_convergence [-- --full]`
//! (`--full` adds the finest sphere, squirmer and spheroid meshes, several minutes more).

use janus_bem::integrate::QuadratureOptions;
use janus_bem::stokes::{
    FlowField, FlowOptions, SlipData, StokesOptions, StokesProblem, SurfacePoint,
};
use janus_bem::{BoundarySpace, GmresOptions};
use janus_mesh::{sphere, spheroid, QuadMesh, Shape, SphereKind, SphereOptions, SpheroidOptions};
use janus_particle::stokes_route::{StokesMesh, StokesRoute};
use janus_particle::{observed_order, JanusBem, MeshSpec, Singularity};
use janus_series::{JanusParticle, SeriesOptions};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::time::Instant;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// Curved P2 sphere mesh: the isoparametric interpolant, or (`exact`) the exact spherical geometry.
fn sphere_space(kind: SphereKind, level: u32, exact: bool) -> Res<BoundarySpace> {
    let flat = sphere(&SphereOptions { kind, level })?;
    let q = QuadMesh::from_flat(&flat, &Shape::Sphere)?;
    let quad = QuadratureOptions::default();
    Ok(if exact {
        BoundarySpace::quadratic_on_sphere(&q, nalgebra::Point3::origin(), 1.0, &quad)?
    } else {
        BoundarySpace::quadratic(&q, &quad)?
    })
}

fn geometry_name(exact: bool) -> &'static str {
    if exact {
        "exact sphere"
    } else {
        "P2 interpolant"
    }
}

fn order(prev: Option<(f64, usize)>, e: f64, dof: usize) -> String {
    // Order in h ~ DOF^(-1/2).
    match prev {
        Some((ep, dp)) if ep > 0.0 && e > 0.0 => {
            format!("{:.2}", 2.0 * (ep / e).ln() / (dof as f64 / dp as f64).ln())
        }
        _ => "-".into(),
    }
}

fn sphere_table(levels: &[(SphereKind, u32)], exact: bool) -> Res<()> {
    println!(
        "\n### Rigid sphere (a = 1, mu = 1), {}: drag 6 pi, traction -3/2 U, torque 8 pi\n",
        geometry_name(exact)
    );
    println!("| mesh | elements | DOF | drag rel err | order | traction max err | adjoint traction tangential max err | torque rel err | order | GMRES its (1e-10) | assembly s | factor s | six solves s |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let (mut pd, mut pt) = (None, None);
    for &(kind, level) in levels {
        let space = sphere_space(kind, level, exact)?;
        let ne = space.elements().len();
        let p = StokesProblem::new(space, &StokesOptions::default().fast_quadrature())?;
        let dof = 3 * p.space().n_dofs();
        let r = p.resistance();
        let ed = (r[(0, 0)] / (6.0 * PI) - 1.0).abs();
        let et = (r[(3, 3)] / (8.0 * PI) - 1.0).abs();
        let f = p.mode_traction(0).ok_or("mode 0")?;
        let mut ef: f64 = 0.0;
        for j in 0..p.space().n_dofs() {
            ef = ef.max((Vector3::new(f[3 * j] + 1.5, f[3 * j + 1], f[3 * j + 2])).norm() / 1.5);
        }
        let fa = p.adjoint_traction(0).ok_or("mode 0")?;
        let mut ea: f64 = 0.0;
        for j in 0..p.space().n_dofs() {
            let d = Vector3::new(fa[3 * j] + 1.5, fa[3 * j + 1], fa[3 * j + 2]);
            let nn = p.space().node_normals()[j];
            ea = ea.max((d - nn * nn.dot(&d)).norm() / 1.5);
        }
        let g = p.gmres_diagnostic(
            0,
            &GmresOptions {
                tolerance: 1e-10,
                restart: 200,
                max_iterations: 2000,
            },
        )?;
        let t = p.timings();
        println!(
            "| {kind:?} L{level} | {ne} | {dof} | {ed:.2e} | {} | {ef:.2e} | {ea:.2e} | {et:.2e} | {} | {} | {:.2} | {:.2} | {:.3} |",
            order(pd, ed, dof),
            order(pt, et, dof),
            g.iterations,
            t.assembly_s,
            t.factor_s,
            t.modes_s
        );
        pd = Some((ed, dof));
        pt = Some((et, dof));
    }
    Ok(())
}

fn blake(x: &Vector3<f64>, b1: f64, b2: f64) -> Vector3<f64> {
    let r = x.norm();
    let ct = x.z / r;
    let st = (1.0 - ct * ct).max(0.0).sqrt();
    let phi = x.y.atan2(x.x);
    let p2 = 0.5 * (3.0 * ct * ct - 1.0);
    let ur = 2.0 / 3.0 * b1 * ct / r.powi(3) + b2 * p2 * (r.powi(-4) - r.powi(-2));
    let ut = b1 / 3.0 * st / r.powi(3) + b2 * st * ct / r.powi(4);
    let er = x / r;
    let et = Vector3::new(ct * phi.cos(), ct * phi.sin(), -st);
    er * ur + et * ut
}

fn squirmer_slip(x: &Vector3<f64>, b1: f64, b2: f64) -> Vector3<f64> {
    let xn = x.normalize();
    let ct = xn.z;
    let st = (1.0 - ct * ct).max(0.0).sqrt();
    let phi = xn.y.atan2(xn.x);
    Vector3::new(ct * phi.cos(), ct * phi.sin(), -st) * (b1 * st + b2 * st * ct)
}

fn squirmer_table(levels: &[(SphereKind, u32)], exact: bool) -> Res<()> {
    let (b1, b2) = (1.0, 0.7);
    let radii = [1.05, 1.1, 1.5, 2.0, 5.0];
    println!(
        "\n### Squirmer B1 = {b1}, B2 = {b2}, {}: U = 2 B1 / 3 and the Blake (1971) field\n",
        geometry_name(exact)
    );
    println!("Field error: max over 40 directions of |u - u_exact| / |u_exact| (lab frame).\n");
    print!("| mesh | DOF | U err (reciprocal) | U err (full) | routes differ |");
    for r in radii {
        print!(" field r={r} |");
    }
    println!(" full solve s | field s / point |");
    println!(
        "|---|---|---|---|---|{}---|---|",
        "---|".repeat(radii.len())
    );
    let dirs: Vec<Vector3<f64>> = (0..40)
        .map(|i| {
            let ct = -0.95 + 1.9 * (i as f64 + 0.5) / 40.0;
            let st = (1.0 - ct * ct).sqrt();
            let ph = 2.399963 * i as f64;
            Vector3::new(st * ph.cos(), st * ph.sin(), ct)
        })
        .collect();
    for &(kind, level) in levels {
        let p = StokesProblem::new(
            sphere_space(kind, level, exact)?,
            &StokesOptions::default().fast_quadrature(),
        )?;
        let slip = move |q: &SurfacePoint| squirmer_slip(&q.x, b1, b2);
        let rec = p.velocity_reciprocal(&SlipData::Function(&slip))?;
        let t0 = Instant::now();
        let full = p.solve_full(&SlipData::Function(&slip))?;
        let ts = t0.elapsed().as_secs_f64();
        let u = 2.0 * b1 / 3.0;
        let er = (rec.u - Vector3::z() * u).norm() / u;
        let ef = (full.velocity.u - Vector3::z() * u).norm() / u;
        let diff = (rec.u - full.velocity.u).norm() / u;
        print!(
            "| {kind:?} L{level} | {} | {er:.2e} | {ef:.2e} | {diff:.2e} |",
            3 * p.space().n_dofs()
        );
        let ff = FlowField::new(&p, &full, &FlowOptions::default());
        let t1 = Instant::now();
        for r in radii {
            let xs: Vec<Vector3<f64>> = dirs.iter().map(|d| d * r).collect();
            let us = ff.velocities(&xs)?;
            let e = xs
                .iter()
                .zip(&us)
                .map(|(x, u)| {
                    let ue = blake(x, b1, b2);
                    (u - ue).norm() / ue.norm()
                })
                .fold(0.0f64, f64::max);
            print!(" {e:.2e} |");
        }
        let tf = t1.elapsed().as_secs_f64() / (dirs.len() * radii.len()) as f64;
        println!(" {ts:.3} | {tf:.2e} |");
    }
    Ok(())
}

/// Chwang and Wu (1975) / Oberbeck: drag `6 pi mu c U C` of a prolate spheroid with semi-major axis
/// `c` and eccentricity `e`, along (`C_1`) and across (`C_2`) its axis.
fn spheroid_coefficients(e: f64) -> (f64, f64) {
    let l = ((1.0 + e) / (1.0 - e)).ln();
    let c1 = 8.0 / 3.0 * e.powi(3) / (-2.0 * e + (1.0 + e * e) * l);
    let c2 = 16.0 / 3.0 * e.powi(3) / (2.0 * e + (3.0 * e * e - 1.0) * l);
    (c1, c2)
}

fn spheroid_table(levels: &[u32]) -> Res<()> {
    let (a, c) = (1.0f64, 2.0f64);
    let e = (1.0 - a * a / (c * c)).sqrt();
    let (c1, c2) = spheroid_coefficients(e);
    println!("\n### Prolate spheroid a = {a}, c = {c} (aspect 2): Chwang-Wu drag 6 pi c C, C_axial = {c1:.10}, C_transverse = {c2:.10}\n");
    println!(
        "| level | elements | DOF | axial rel err | order | transverse rel err | order | total s |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let (mut pa, mut pt) = (None, None);
    for &level in levels {
        let t0 = Instant::now();
        let shape = Shape::Spheroid {
            equatorial: a,
            polar: c,
        };
        let flat = spheroid(&SpheroidOptions {
            equatorial: a,
            polar: c,
            level,
        })?;
        let q = QuadMesh::from_flat(&flat, &shape)?;
        let space = BoundarySpace::quadratic(&q, &QuadratureOptions::default())?;
        let ne = space.elements().len();
        let p = StokesProblem::new(space, &StokesOptions::default().fast_quadrature())?;
        let dof = 3 * p.space().n_dofs();
        let r = p.resistance();
        let ea = (r[(2, 2)] / (6.0 * PI * c * c1) - 1.0).abs();
        let et = (r[(0, 0)] / (6.0 * PI * c * c2) - 1.0).abs();
        println!(
            "| {level} | {ne} | {dof} | {ea:.2e} | {} | {et:.2e} | {} | {:.2} |",
            order(pa, ea, dof),
            order(pt, et, dof),
            t0.elapsed().as_secs_f64()
        );
        pa = Some((ea, dof));
        pt = Some((et, dof));
    }
    Ok(())
}

fn janus_table(levels: &[(u32, StokesMesh)]) -> Res<()> {
    let (chi, r) = (0.0, 2.0);
    let cases = [
        (0.0, 1.0, 0.3 * PI),
        (-2.0, 10.0, 0.3 * PI),
        (5.0, -10.0, 0.5 * PI),
        (0.0, 1.0, PI),
    ];
    println!("\n### Janus particle chi = {chi}, R/a = {r}: Laplace BEM slip (rim grading {LAPLACE_GRADING}) -> Stokes resistance route vs the series\n");
    println!("Error: max over (u_r, u_phi, omega_z) of |bem - series| / max|series|. Eq. 3 is the Laplace side's own");
    println!("sphere formula (no Stokes solve) for comparison. Set-up: Laplace assembly+LU, Stokes assembly+LU+six");
    println!("solves. Per configuration: new singularity position, Laplace solve, the by-parts O(N) sum.\n");
    println!("| Laplace level | Stokes mesh | Stokes DOF | beta | alpha | Theta | err Stokes route | err sampled slip | err Eq. 3 | Stokes route - Eq. 3 | Laplace set-up s | Stokes set-up s | per config s |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for &(level, mesh) in levels {
        let t0 = Instant::now();
        let bem = JanusBem::new(chi, &laplace_spec(level))?;
        let tl = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let route =
            StokesRoute::with_mesh(&bem, mesh, &StokesOptions::default().fast_quadrature())?;
        let tsk = t1.elapsed().as_secs_f64();
        for &(beta, alpha, theta) in &cases {
            let series = JanusParticle::new(chi, beta, 1.0)?.velocity(
                alpha,
                r,
                theta,
                &SeriesOptions::default(),
            )?;
            let t2 = Instant::now();
            let sol = bem.solve(Singularity { alpha, r, theta })?;
            let v = route.velocity(&sol, beta, 1.0)?;
            let tc = t2.elapsed().as_secs_f64();
            let e3 = sol.velocity(beta, 1.0)?;
            let vs = if mesh == StokesMesh::Same {
                Some(route.velocity_sampled(&sol, beta, 1.0)?)
            } else {
                None
            };
            let scale = series
                .velocity
                .u_r
                .abs()
                .max(series.velocity.u_phi.abs())
                .max(series.velocity.omega_z.abs());
            let err = |u_r: f64, u_phi: f64, om: f64| {
                [
                    (u_r - series.velocity.u_r),
                    (u_phi - series.velocity.u_phi),
                    (om - series.velocity.omega_z),
                ]
                .iter()
                .fold(0.0f64, |a, x| a.max(x.abs()))
                    / scale
            };
            println!(
                "| {level} | {} | {} | {beta} | {alpha} | {theta:.4} | {:.2e} | {} | {:.2e} | {:.2e} | {tl:.2} | {tsk:.2} | {tc:.3} |",
                mesh_name(mesh),
                3 * route.problem().space().n_dofs(),
                err(v.u_r, v.u_phi, v.omega_z),
                vs.map_or("-".to_string(), |vs| format!("{:.2e}", err(vs.u_r, vs.u_phi, vs.omega_z))),
                err(e3.u_r, e3.u_phi, e3.omega_z),
                [v.u_r - e3.u_r, v.u_phi - e3.u_phi, v.omega_z - e3.omega_z]
                    .iter()
                    .fold(0.0f64, |a, x| a.max(x.abs()))
                    / scale,
            );
        }
    }
    Ok(())
}

/// A BEMLIB-like discretization on the same curved 6-node elements: piecewise-constant traction,
/// collocation at the element centroids (BEMLIB `prtcl_3d`), the same first-kind equation with the
/// rank-one normal fix; drag, torque and the squirmer's U by the reciprocal route.
fn p0_errors(space: &BoundarySpace) -> Res<(f64, f64, f64)> {
    use janus_bem::integrate::{element_moments, TargetLocation};
    use janus_bem::kernel::Target;
    use janus_bem::stokes::StokesPair;
    let quad = space.quadrature();
    let ne = space.elements().len();
    let m = 3 * ne;
    let rule = janus_bem::quadrature::collapsed_gauss(8);
    // Centroid, centroid normal, area and the slip moments of each element.
    let mut cen = Vec::with_capacity(ne);
    let mut area = Vec::with_capacity(ne);
    let mut slip_int = Vec::with_capacity(ne);
    let (b1, b2) = (1.0, 0.7);
    for el in space.prepared() {
        let c = el.geom.map(1.0 / 3.0, 1.0 / 3.0);
        cen.push((c.x, c.normal()));
        let (mut a, mut si) = (0.0, [Vector3::zeros(); 1]);
        for q in &rule {
            let mp = el.geom.map(q.xi, q.eta);
            let w = q.w * mp.jacobian();
            a += w;
            si[0] += squirmer_slip(&mp.x, b1, b2) * w;
        }
        area.push(a);
        slip_int.push(si[0]);
    }
    let total: f64 = area.iter().sum();
    let mut a = nalgebra::DMatrix::<f64>::zeros(m, m);
    for i in 0..ne {
        let t = Target {
            x: cen[i].0,
            n: cen[i].1,
        };
        for (e, el) in space.prepared().iter().enumerate() {
            let loc = if e == i {
                TargetLocation::On([1.0 / 3.0, 1.0 / 3.0])
            } else {
                TargetLocation::Off
            };
            let mom = element_moments(&StokesPair, &t, el, loc, quad);
            for r in 0..3 {
                for c in 0..3 {
                    let g: f64 = mom.iter().map(|v| v[r * 3 + c]).sum();
                    a[(3 * i + r, 3 * e + c)] = -g + cen[i].1[r] * area[e] * cen[e].1[c] / total;
                }
            }
        }
    }
    let mut rhs = nalgebra::DMatrix::<f64>::zeros(m, 6);
    for i in 0..ne {
        let x = cen[i].0;
        for k in 0..6 {
            let mut e = Vector3::zeros();
            e[k % 3] = 1.0;
            let v = if k < 3 { e } else { e.cross(&x) };
            for c in 0..3 {
                rhs[(3 * i + c, k)] = v[c];
            }
        }
    }
    let f = a.lu().solve(&rhs).ok_or("singular P0 system")?;
    let mut res = nalgebra::Matrix6::<f64>::zeros();
    let mut b = nalgebra::Vector6::<f64>::zeros();
    for k in 0..6 {
        for e in 0..ne {
            let fe = Vector3::new(f[(3 * e, k)], f[(3 * e + 1, k)], f[(3 * e + 2, k)]);
            let fo = fe * area[e];
            let x = cen[e].0;
            let g = [
                fo.x,
                fo.y,
                fo.z,
                x.cross(&fo).x,
                x.cross(&fo).y,
                x.cross(&fo).z,
            ];
            for l in 0..6 {
                res[(l, k)] -= g[l];
            }
            b[k] += slip_int[e].dot(&fe);
        }
    }
    let v = res.try_inverse().ok_or("singular P0 resistance")? * b;
    let ed = (res[(0, 0)] / (6.0 * PI) - 1.0).abs();
    let et = (res[(3, 3)] / (8.0 * PI) - 1.0).abs();
    let eu = (v[2] / (2.0 * b1 / 3.0) - 1.0).abs();
    Ok((ed, et, eu))
}

fn bemlib_table() -> Res<()> {
    println!("\n### Against a BEMLIB-like discretization at 512 curved 6-node elements (octahedron level 3)\n");
    println!(
        "| method | unknowns | drag rel err | torque rel err | squirmer U rel err | set-up s |"
    );
    println!("|---|---|---|---|---|---|");
    let space = sphere_space(SphereKind::Octahedron, 3, false)?;
    let t0 = Instant::now();
    let (ed, et, eu) = p0_errors(&space)?;
    println!(
        "| P0 traction, centroid collocation (BEMLIB prtcl_3d scheme), P2 geometry | {} | {ed:.2e} | {et:.2e} | {eu:.2e} | {:.2} |",
        3 * space.elements().len(),
        t0.elapsed().as_secs_f64()
    );
    for exact in [false, true] {
        let t0 = Instant::now();
        let p = StokesProblem::new(
            sphere_space(SphereKind::Octahedron, 3, exact)?,
            &StokesOptions::default().fast_quadrature(),
        )?;
        let r = p.resistance();
        let (b1, b2) = (1.0, 0.7);
        let slip = move |q: &SurfacePoint| squirmer_slip(&q.x, b1, b2);
        let v = p.velocity_reciprocal(&SlipData::Function(&slip))?;
        println!(
            "| this solver, P2 traction, node collocation, {} | {} | {:.2e} | {:.2e} | {:.2e} | {:.2} |",
            geometry_name(exact),
            3 * p.space().n_dofs(),
            (r[(0, 0)] / (6.0 * PI) - 1.0).abs(),
            (r[(3, 3)] / (8.0 * PI) - 1.0).abs(),
            (v.u.z / (2.0 * b1 / 3.0) - 1.0).abs(),
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// The Laplace issue's case matrix: chi in {0, 0.3, -0.5}, beta in {-2, 0, 5}, alpha in {-10, 10},
/// R/a in {1.2, 2, 4}, Theta in {0, 0.3 pi, pi/2, pi}; max error per (chi, R) over the rest.
fn case_matrix(laplace_level: u32, mesh: StokesMesh) -> Res<()> {
    println!(
        "\n### Case matrix of the Laplace issue: Laplace level {laplace_level} (rim grading {LAPLACE_GRADING}), Stokes mesh {}\n",
        mesh_name(mesh)
    );
    println!(
        "Max over beta, alpha, Theta (24 cases) of max_component |bem - series| / max|series|.\n"
    );
    println!("Absolute: max_component |bem - series| (units U0, U0/a).\n");
    println!("| chi | R/a | Stokes route | Eq. 3 | Stokes route - Eq. 3 | abs Stokes route | abs Stokes - Eq. 3 | set-up s (Laplace + Stokes) | per config s (mean) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for chi in [0.0, 0.3, -0.5] {
        let t0 = Instant::now();
        let bem = JanusBem::new(chi, &laplace_spec(laplace_level))?;
        let route =
            StokesRoute::with_mesh(&bem, mesh, &StokesOptions::default().fast_quadrature())?;
        let setup = t0.elapsed().as_secs_f64();
        for r in [1.2, 2.0, 4.0] {
            let (mut es, mut e3, mut ed, mut tsum, mut count) = (0.0f64, 0.0f64, 0.0f64, 0.0, 0);
            let (mut abs_s, mut abs_d) = (0.0f64, 0.0f64);
            for beta in [-2.0, 0.0, 5.0] {
                let p = JanusParticle::new(chi, beta, 1.0)?;
                for alpha in [-10.0, 10.0] {
                    for theta in [0.0, 0.3 * PI, 0.5 * PI, PI] {
                        let s = p.velocity(alpha, r, theta, &SeriesOptions::default())?;
                        let t1 = Instant::now();
                        let sol = bem.solve(Singularity { alpha, r, theta })?;
                        let v = route.velocity(&sol, beta, 1.0)?;
                        tsum += t1.elapsed().as_secs_f64();
                        count += 1;
                        let q = sol.velocity(beta, 1.0)?;
                        let scale = s
                            .velocity
                            .u_r
                            .abs()
                            .max(s.velocity.u_phi.abs())
                            .max(s.velocity.omega_z.abs());
                        let d = |a: [f64; 3], b: [f64; 3]| {
                            a.iter()
                                .zip(&b)
                                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
                                / scale
                        };
                        let sv = s.velocity.components();
                        let vv = [v.u_r, v.u_phi, v.omega_z];
                        let qv = [q.u_r, q.u_phi, q.omega_z];
                        es = es.max(d(vv, sv));
                        abs_s = abs_s.max(d(vv, sv) * scale);
                        abs_d = abs_d.max(d(vv, qv) * scale);
                        e3 = e3.max(d(qv, sv));
                        ed = ed.max(d(vv, qv));
                    }
                }
            }
            println!(
                "| {chi} | {r} | {es:.2e} | {e3:.2e} | {ed:.2e} | {abs_s:.2e} | {abs_d:.2e} | {setup:.2} | {:.3} |",
                tsum / count as f64
            );
        }
    }
    Ok(())
}

/// Rim grading of the Laplace meshes of the Janus tables (as `janus bem velocity` uses by default).
const LAPLACE_GRADING: f64 = 2.0;

/// The Laplace mesh of the Janus tables: ring level `level`, graded toward the rim, exact sphere.
fn laplace_spec(level: u32) -> MeshSpec {
    let mut spec = MeshSpec::new(level);
    spec.grading = LAPLACE_GRADING;
    spec
}

fn mesh_name(m: StokesMesh) -> String {
    match m {
        StokesMesh::Same => "same".into(),
        StokesMesh::Janus {
            level,
            exact_sphere,
        } => {
            format!("Janus L{level}{}", if exact_sphere { " exact" } else { "" })
        }
    }
}

fn main() -> Res<()> {
    let full = std::env::args().any(|a| a == "--full");
    let threads = rayon::current_num_threads();
    println!(
        "Stokes BEM convergence report ({threads} threads){}",
        if full { ", --full" } else { "" }
    );
    let mut spheres = vec![
        (SphereKind::Octahedron, 1),
        (SphereKind::Icosahedron, 1),
        (SphereKind::Octahedron, 2),
        (SphereKind::Icosahedron, 2),
        (SphereKind::Octahedron, 3),
    ];
    if full {
        spheres.push((SphereKind::Icosahedron, 3));
    }
    let only_janus = std::env::args().any(|a| a == "--janus");
    for exact in [false, true] {
        if only_janus {
            break;
        }
        sphere_table(&spheres, exact)?;
        squirmer_table(&spheres, exact)?;
    }
    if !only_janus {
        spheroid_table(if full { &[1, 2, 3] } else { &[1, 2] })?;
    }
    if !only_janus {
        bemlib_table()?;
    }
    case_matrix(
        3,
        StokesMesh::Janus {
            level: 2,
            exact_sphere: true,
        },
    )?;
    let j = |level, exact_sphere| StokesMesh::Janus {
        level,
        exact_sphere,
    };
    janus_table(&[
        (1, StokesMesh::Same),
        (2, StokesMesh::Same),
        (3, StokesMesh::Same),
        (3, j(1, false)),
        (3, j(2, false)),
        (3, j(1, true)),
        (3, j(2, true)),
    ])?;
    let _ = observed_order;
    Ok(())
}
