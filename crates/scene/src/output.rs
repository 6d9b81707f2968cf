//! Output of a scene's results: grid CSV, VTK legacy (ASCII STRUCTURED_POINTS), a markdown summary and a
//! PNG figure in the style of the paper's Figs. 2 and 7. Functions return bytes or text; the caller
//! writes them (the CLI atomically).

use crate::compute::{GridField, PointStatus, PointsField, SceneResult};
use crate::scene::FlowStyle;
use crate::surface::SurfaceField;
use janus_core::csv_table::{records_to_string, ExpDigits, Fixed, Shortest};
use janus_core::{MarkdownTable, PlanarVelocity};
use janus_mesh::Cap;
use janus_particle::{JanusShape, Source};
use janus_plot::{
    render_panels, Arrow, Axis, ColorMap, Figure, Layer, Marker, Picture, PlotError, Rgb,
};
use serde::Serialize;
use std::fmt::Write;

/// A field value's cell: 13 significant digits in exponent form, empty where masked or not computed.
type Value = Option<ExpDigits<12>>;

fn cell(v: f64) -> Value {
    ExpDigits::finite(v)
}

/// One row of [`grid_csv`].
#[derive(Serialize, Default)]
struct GridRow {
    x: Fixed<9>,
    y: Fixed<9>,
    r: Fixed<9>,
    status: u8,
    c: Value,
    c_series: Value,
    u_r: Value,
    u_phi: Value,
    u_z: Value,
}

/// The grid as CSV: `x,y,r,status,c,c_series,u_r,u_phi,u_z` (coordinates with 9 decimals, values as
/// `{:.12e}`); masked and not-computed values are empty.
pub fn grid_csv(g: &GridField) -> String {
    let n = g.spec.nx * g.spec.ny;
    records_to_string((0..n).map(|k| {
        let (x, y) = g.spec.point(k % g.spec.nx, k / g.spec.nx);
        let c = g.c.as_ref().map_or(f64::NAN, |c| c[k]);
        let cs = g.c_series.as_ref().map_or(f64::NAN, |c| c[k]);
        let u = g.u.as_ref().map_or([f64::NAN; 3], |u| u[k]);
        GridRow {
            x: Fixed(x),
            y: Fixed(y),
            r: Fixed((x * x + y * y).sqrt()),
            status: g.status[k].code(),
            c: cell(c),
            c_series: cell(cs),
            u_r: cell(u[0]),
            u_phi: cell(u[1]),
            u_z: cell(u[2]),
        }
    }))
}

/// The grid as VTK legacy ASCII `STRUCTURED_POINTS` (z = 0 plane, x along R-hat, y along phi-hat):
/// point data `inside` (the status: 0 fluid, 1 inside the particle, 2 at the singularity), `C` and `u`
/// where computed. Masked points carry 0 in `C` and `u`: threshold on `inside == 0` in ParaView.
pub fn grid_vtk(g: &GridField, title: &str) -> String {
    let (dx, dy) = g.spec.spacing();
    let mut s = vtk_header(title, "janus field", "STRUCTURED_POINTS");
    let _ = writeln!(s, "DIMENSIONS {} {} 1", g.spec.nx, g.spec.ny);
    let _ = writeln!(s, "ORIGIN {} {} 0", g.spec.x[0], g.spec.y[0]);
    let _ = writeln!(s, "SPACING {dx} {dy} 1");
    point_data(&mut s, &g.status, g.c.as_deref(), g.u.as_deref());
    s
}

/// The legacy-VTK `POINT_DATA` block shared by the grid and the points: the `inside` status, `C` and
/// `u` when computed (masked values written as 0; the status tells them apart).
fn point_data(s: &mut String, status: &[PointStatus], c: Option<&[f64]>, u: Option<&[[f64; 3]]>) {
    let _ = writeln!(
        s,
        "POINT_DATA {}\nSCALARS inside int 1\nLOOKUP_TABLE default",
        status.len()
    );
    for st in status {
        let _ = writeln!(s, "{st}");
    }
    if let Some(c) = c {
        vtk_scalars(s, "C", c);
    }
    if let Some(u) = u {
        vtk_vectors(s, "u", u);
    }
}

/// The legacy-VTK file header: version line, the title (newlines dropped, at most 200 characters;
/// `fallback` when empty), `ASCII` and the `DATASET` line.
fn vtk_header(title: &str, fallback: &str, dataset: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let t: String = title.chars().filter(|c| *c != '\n').take(200).collect();
    let _ = writeln!(s, "{}", if t.is_empty() { fallback } else { &t });
    let _ = writeln!(s, "ASCII\nDATASET {dataset}");
    s
}

/// A value as VTK point data: masked (non-finite) values written as 0.
fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

/// A legacy-VTK `SCALARS {name} double 1` block (masked values written as 0).
fn vtk_scalars(s: &mut String, name: &str, values: &[f64]) {
    let _ = writeln!(s, "SCALARS {name} double 1\nLOOKUP_TABLE default");
    for v in values {
        let _ = writeln!(s, "{:.10e}", finite_or_zero(*v));
    }
}

/// A legacy-VTK `VECTORS {name} double` block (masked components written as 0).
fn vtk_vectors(s: &mut String, name: &str, values: &[[f64; 3]]) {
    let _ = writeln!(s, "VECTORS {name} double");
    for v in values {
        let _ = writeln!(
            s,
            "{:.10e} {:.10e} {:.10e}",
            finite_or_zero(v[0]),
            finite_or_zero(v[1]),
            finite_or_zero(v[2])
        );
    }
}

/// The points as CSV: `x,y,z,c,ux,uy,uz,inside,c_series` in the order of the points file (the points
/// as read, `{}`; values as `{:.12e}`; `inside` is
/// the status: 0 fluid, 1 inside the particle, 2 at the singularity; masked and not-computed values are
/// empty cells; `u` in the global frame, units `U0`, in the frame the scene asked for).
pub fn points_csv(f: &PointsField) -> String {
    records_to_string(f.spec.points.iter().enumerate().map(|(k, p)| {
        let c = f.c.as_ref().map_or(f64::NAN, |c| c[k]);
        let cs = f.c_series.as_ref().map_or(f64::NAN, |c| c[k]);
        let u = f.u.as_ref().map_or([f64::NAN; 3], |u| u[k]);
        PointRow {
            x: Shortest(p[0]),
            y: Shortest(p[1]),
            z: Shortest(p[2]),
            c: cell(c),
            ux: cell(u[0]),
            uy: cell(u[1]),
            uz: cell(u[2]),
            inside: f.status[k].code(),
            c_series: cell(cs),
        }
    }))
}

/// One row of [`points_csv`].
#[derive(Serialize, Default)]
struct PointRow {
    x: Shortest,
    y: Shortest,
    z: Shortest,
    c: Value,
    ux: Value,
    uy: Value,
    uz: Value,
    inside: u8,
    c_series: Value,
}

/// The points as VTK legacy ASCII `POLYDATA` with one vertex cell per point: point data `inside` (the
/// status), `C` and the vector `u` where computed; masked points carry 0, as in [`grid_vtk`].
pub fn points_vtk(f: &PointsField, title: &str) -> String {
    let n = f.spec.points.len();
    let mut s = vtk_header(title, "janus points", "POLYDATA");
    let _ = writeln!(s, "POINTS {n} double");
    for p in &f.spec.points {
        let _ = writeln!(s, "{} {} {}", p[0], p[1], p[2]);
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for k in 0..n {
        let _ = writeln!(s, "1 {k}");
    }
    point_data(&mut s, &f.status, f.c.as_deref(), f.u.as_deref());
    s
}

/// The surface fields as CSV, one row per node: `x,y,z,cap,c,grad_x,grad_y,grad_z,slip_x,slip_y,slip_z,
/// f_x,f_y,f_z` (global frame, every number as `{:.12e}`; `cap` 0 emitting, 1 absorbing, 2 rim node; the traction `f` empty when
/// the flow was not computed).
pub fn surface_csv(f: &SurfaceField) -> String {
    records_to_string((0..f.nodes.len()).map(|k| {
        let (x, g, u) = (f.nodes[k], f.grad[k], f.slip[k]);
        let t = f.traction.as_ref().map_or([f64::NAN; 3], |t| t[k]);
        SurfaceRow {
            x: ExpDigits(x[0]),
            y: ExpDigits(x[1]),
            z: ExpDigits(x[2]),
            cap: f.node_caps[k].code(),
            c: cell(f.c[k]),
            grad_x: cell(g[0]),
            grad_y: cell(g[1]),
            grad_z: cell(g[2]),
            slip_x: cell(u[0]),
            slip_y: cell(u[1]),
            slip_z: cell(u[2]),
            f_x: cell(t[0]),
            f_y: cell(t[1]),
            f_z: cell(t[2]),
        }
    }))
}

/// One row of [`surface_csv`].
#[derive(Serialize, Default)]
struct SurfaceRow {
    x: ExpDigits<12>,
    y: ExpDigits<12>,
    z: ExpDigits<12>,
    cap: u8,
    c: Value,
    grad_x: Value,
    grad_y: Value,
    grad_z: Value,
    slip_x: Value,
    slip_y: Value,
    slip_z: Value,
    f_x: Value,
    f_y: Value,
    f_z: Value,
}

/// The surface fields as VTK legacy ASCII `POLYDATA` with triangles (global frame): point data `cap`,
/// `C`, vectors `grad_s_C`, `slip` and `traction` (if computed); cell data `cap` (0 emitting, 1
/// absorbing).
pub fn surface_vtk(f: &SurfaceField, title: &str) -> String {
    let n = f.nodes.len();
    let nt = f.triangles.len();
    let mut s = vtk_header(title, "janus surface", "POLYDATA");
    let _ = writeln!(s, "POINTS {n} double");
    for p in &f.nodes {
        let _ = writeln!(s, "{:.12e} {:.12e} {:.12e}", p[0], p[1], p[2]);
    }
    let _ = writeln!(s, "POLYGONS {nt} {}", 4 * nt);
    for t in &f.triangles {
        let _ = writeln!(s, "3 {} {} {}", t[0], t[1], t[2]);
    }
    let _ = writeln!(s, "CELL_DATA {nt}\nSCALARS cap int 1\nLOOKUP_TABLE default");
    for c in f.triangle_caps.iter().map(|&c| cap_code(c)) {
        let _ = writeln!(s, "{c}");
    }
    let _ = writeln!(s, "POINT_DATA {n}\nSCALARS cap int 1\nLOOKUP_TABLE default");
    for c in &f.node_caps {
        let _ = writeln!(s, "{}", c.code());
    }
    vtk_scalars(&mut s, "C", &f.c);
    vtk_vectors(&mut s, "grad_s_C", &f.grad);
    vtk_vectors(&mut s, "slip", &f.slip);
    if let Some(t) = &f.traction {
        vtk_vectors(&mut s, "traction", t);
    }
    s
}

/// One route's row of the velocity table: `U_R, U_phi, Omega_z` and `dTheta/dt` at `R` (`-` in free
/// space).
fn rigid_row(table: &mut MarkdownTable, name: &str, v: &PlanarVelocity, r: Option<f64>) {
    let rate = r.map_or(String::from("-"), |r| format!("{:.6e}", v.theta_rate(r)));
    table.row([
        name.to_string(),
        format!("{:.6e}", v.u_r),
        format!("{:.6e}", v.u_phi),
        format!("{:.6e}", v.omega_z),
        rate,
    ]);
}

/// A markdown summary: the scene, velocities by each route, the series check, the timings.
pub fn summary(res: &SceneResult) -> String {
    let sc = &res.scene;
    let p = &sc.particle;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# {}\n",
        if sc.title.is_empty() {
            "janus field"
        } else {
            &sc.title
        }
    );
    let spheroid = match p.shape {
        JanusShape::Spheroid { aspect } => Some(aspect),
        JanusShape::Sphere => None,
    };
    let mesh = match &p.mesh {
        _ if spheroid.is_some() => {
            let (b, c) = p.shape.semi_axes();
            format!(
                "equal-volume Janus spheroid of aspect c/b = {} (b = {b:.6}, c = {c:.6}) on the axisymmetric solvers (graded Gauss panels, {} Stokes and {} source unknowns per mode)",
                spheroid.unwrap_or(1.0),
                res.dofs.1,
                res.dofs.0
            )
        }
        Some(m) => format!(
            "particle mesh {} (flat P1, caps by element centroid; Stokes on the same mesh)",
            m.path.display()
        ),
        None if p.rim_layers => format!(
            "Laplace mesh level {} with anisotropic rim layers (first layer 1/{} of the uniform edge), Stokes on the same mesh",
            p.mesh_level, p.grading
        ),
        None if p.grading > 1.0 => format!(
            "Laplace mesh level {} graded {} toward the rim, Stokes on the same mesh",
            p.mesh_level, p.grading
        ),
        None => format!(
            "Laplace mesh level {}, Stokes mesh level {}",
            p.mesh_level, p.stokes_level
        ),
    };
    let _ = writeln!(
        s,
        "chi = {}, beta = {}, U0 = {}, Theta = {:.6} ({:.6} pi), {mesh}",
        p.chi,
        p.beta,
        p.u0,
        p.theta,
        p.theta / std::f64::consts::PI,
    );
    match sc.source {
        Source::Point { alpha, r } => {
            let _ = writeln!(s, "singularity alpha = {alpha}, R = {r}\n");
        }
        Source::Free => {
            let _ = writeln!(s, "free space (no singularity)\n");
        }
    }
    let r = sc.source.distance();
    let mut routes = MarkdownTable::new(["route", "U_R", "U_phi", "Omega_z", "dTheta/dt"]);
    let v = &res.velocities;
    let sphere = if p.mesh.is_some() || spheroid.is_some() {
        "; the unit sphere of the same chi, a reference only"
    } else {
        ""
    };
    if v.series.is_finite() {
        rigid_row(
            &mut routes,
            &format!("series (err bound {:.1e}{sphere})", v.series_err_bound),
            &v.series,
            r,
        );
    }
    if let Some(b) = &v.bem_eq3 {
        rigid_row(&mut routes, "Laplace BEM + Eq. 3", b, r);
    }
    if let Some(b) = &v.stokes_by_parts {
        let label = if spheroid.is_some() {
            "axisymmetric BEM, resistance route"
        } else {
            "Stokes BEM, by-parts route"
        };
        rigid_row(&mut routes, label, b, r);
    }
    if let Some(b) = &v.stokes_full_uncorrected {
        rigid_row(
            &mut routes,
            "Stokes BEM, full route on the rim-discontinuous slip (uncorrected)",
            b,
            r,
        );
    }
    if let Some(b) = &v.stokes_full {
        let label = if spheroid.is_some() {
            "axisymmetric BEM, full route (carried by the flow)"
        } else {
            "Stokes BEM, full route after the rigid-mode correction (carried by the flow)"
        };
        rigid_row(&mut routes, label, b, r);
    }
    s += &routes.to_string();
    if let Some(d) = &res.deviation {
        let _ = writeln!(
            s,
            "\nConcentration, BEM against the series (Eq. A9) on {} grid points: max |dC| = {:.3e} \
             (max |C| = {:.3e}); on points with r <= 1.2: {:.3e}",
            d.points, d.max_abs, d.max_series, d.max_abs_near
        );
    }
    if let Some(d) = &res.points_deviation {
        let _ = writeln!(
            s,
            "\nConcentration, BEM against the series (Eq. A9) at {} of the points ({}): max |dC| = {:.3e} \
             (max |C| = {:.3e}); on points with r <= 1.2: {:.3e}",
            d.points,
            res.points
                .as_ref()
                .map_or(String::new(), |p| p.spec.file.display().to_string()),
            d.max_abs,
            d.max_series,
            d.max_abs_near
        );
    }
    if let Some(d) = &res.flow_deviation {
        let _ = writeln!(
            s,
            "\nFlow (lab frame), BEM against the exact squirmer field of the series slip, max |du| / max_(r >= 1.2) |u_exact| \
             (= {:.3e}; points with r < 1.02 not compared): r >= 1.2 {:.2e}; 1.02 <= r < 1.2 {:.2e}; within 0.15 of the rim {:.2e}",
            d.scale, d.far, d.near, d.rim
        );
    }
    if let Some(f) = &res.surface {
        let _ = writeln!(
            s,
            "\nSurface fields at {} nodes ({} triangles): C, grad_s C, slip{}",
            f.nodes.len(),
            f.triangles.len(),
            if f.traction.is_some() {
                ", traction"
            } else {
                " (no traction: the flow was not computed)"
            }
        );
    }
    if let Some(f) = &res.points {
        let _ = writeln!(
            s,
            "\nPoints: {} from {} ({} in the fluid)",
            f.status.len(),
            f.spec.file.display(),
            f.status
                .iter()
                .filter(|s| **s == PointStatus::Fluid)
                .count()
        );
    }
    let t = &res.times;
    let _ = writeln!(s, "\nDOF: Laplace {}, Stokes {}\n", res.dofs.0, res.dofs.1);
    let mut stages = MarkdownTable::new(["stage", "s"]);
    for (stage, seconds) in [
        ("Laplace set-up", t.laplace_setup_s),
        ("Laplace solve", t.laplace_solve_s),
        ("Stokes set-up", t.stokes_setup_s),
        ("Stokes full solve", t.stokes_solve_s),
        ("concentration on grid and points (BEM)", t.concentration_s),
        ("flow on grid and points (BEM)", t.flow_s),
        ("series checks on grid (Eq. A9, squirmer)", t.series_s),
        ("**solves**", t.solve_total()),
        ("**field evaluation**", t.field_total()),
    ] {
        stages.row([stage.to_string(), format!("{seconds:.3}")]);
    }
    s += &stages.to_string();
    s
}

/// Percentile range of the finite values (for the colour map, so the singularity does not wash it out).
fn robust_range(v: &[f64], lo: f64, hi: f64) -> Option<(f64, f64)> {
    let mut f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.is_empty() {
        return None;
    }
    f.sort_by(f64::total_cmp);
    let at = |q: f64| f[((f.len() - 1) as f64 * q).round() as usize];
    let (a, b) = (at(lo), at(hi));
    (b > a).then_some((a, b))
}

fn edges(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let d = (hi - lo) / (n - 1) as f64;
    (0..=n).map(|i| lo + (i as f64 - 0.5) * d).collect()
}

/// The figure of one scene: concentration colour map, flow arrows (length ~ sqrt|u|, lab or co-moving
/// as the scene says), the particle with its emitting (red) and absorbing (blue) caps, a black arrow
/// along its velocity and a star at the singularity. `None` without a grid.
pub fn figure(res: &SceneResult) -> Option<Figure> {
    let v = &res.velocities;
    match res.scene.particle.shape {
        JanusShape::Sphere => {
            figure_with(res, ParticleOutline::SPHERE, (v.series.u_r, v.series.u_phi))
        }
        shape @ JanusShape::Spheroid { .. } => {
            let (b, c) = shape.semi_axes();
            let u = v.stokes_full.or(v.stokes_by_parts).unwrap_or_default();
            figure_with(res, ParticleOutline { b, c }, (u.u_r, u.u_phi))
        }
    }
}

/// The particle's outline in the figure: a spheroid with semi-axes `c` along d-hat and `b` across it
/// (the unit sphere: both 1), emitting cap where the point's d-hat coordinate exceeds `-chi c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleOutline {
    /// Semi-axis across d-hat.
    pub b: f64,
    /// Semi-axis along d-hat.
    pub c: f64,
}

impl ParticleOutline {
    /// The unit sphere.
    pub const SPHERE: Self = Self { b: 1.0, c: 1.0 };
}

/// [`figure`] with the particle drawn as `outline` and the direction-of-motion arrow along
/// `(u_R, u_phi)` (none when it vanishes).
pub fn figure_with(
    res: &SceneResult,
    outline: ParticleOutline,
    motion: (f64, f64),
) -> Option<Figure> {
    let g = res.grid.as_ref()?;
    let sp = &g.spec;
    let p = &res.scene.particle;
    let mut fig = Figure::new(
        &res.scene.title,
        Axis::linear("x / a (along R-hat)").with_range(sp.x[0], sp.x[1]),
        Axis::linear("y / a (along phi-hat)").with_range(sp.y[0], sp.y[1]),
    );
    fig.equal_aspect = true;
    if let Some(c) = &g.c {
        fig.push(Layer::HeatMap {
            x_edges: edges(sp.x[0], sp.x[1], sp.nx),
            y_edges: edges(sp.y[0], sp.y[1], sp.ny),
            values: c.clone(),
            colormap: ColorMap::Viridis,
            range: robust_range(c, 0.02, 0.98),
            label: "(C - C_inf) / C0".into(),
        });
    }
    if let (Some(u), FlowStyle::Streamlines) = (&g.u, sp.flow_style) {
        let (lines, heads) = streamlines(g, u);
        for points in lines {
            fig.push(Layer::Line {
                points,
                color: Rgb::WHITE,
                width: 1,
                label: None,
            });
        }
        fig.push(Layer::Arrows {
            arrows: heads,
            color: Rgb::WHITE,
            width: 1,
            head: 6,
        });
    } else if let Some(u) = &g.u {
        let target = 24usize;
        let (si, sj) = ((sp.nx / target).max(1), (sp.ny / target).max(1));
        let (dx, dy) = sp.spacing();
        let step = (dx * si as f64).min(dy * sj as f64);
        let umax = u
            .iter()
            .zip(&g.status)
            .filter(|(_, s)| **s == PointStatus::Fluid)
            .map(|(v, _)| v[0].hypot(v[1]))
            .filter(|m| m.is_finite())
            .fold(0.0f64, f64::max);
        let mut arrows = Vec::new();
        if umax > 0.0 {
            for j in (sj / 2..sp.ny).step_by(sj) {
                for i in (si / 2..sp.nx).step_by(si) {
                    let k = j * sp.nx + i;
                    let v = u[k];
                    let m = v[0].hypot(v[1]);
                    if g.status[k] != PointStatus::Fluid || !m.is_finite() || m == 0.0 {
                        continue;
                    }
                    let len = 0.85 * step * (m / umax).sqrt();
                    let (x, y) = sp.point(i, j);
                    let (ax, ay) = (v[0] / m * len, v[1] / m * len);
                    arrows.push(Arrow {
                        x: x - 0.5 * ax,
                        y: y - 0.5 * ay,
                        dx: ax,
                        dy: ay,
                    });
                }
            }
        }
        fig.push(Layer::Arrows {
            arrows,
            color: Rgb::WHITE,
            width: 1,
            head: 4,
        });
    }
    // The particle: concentric arcs fill the disc, emitting cap (n.d > -chi) red, absorbing blue.
    let (dth_c, dth_s) = (p.theta.cos(), p.theta.sin());
    let n = 240;
    for (emitting, color) in [(true, Rgb::RED), (false, Rgb::BLUE)] {
        for ring in 1..=60 {
            let rad = ring as f64 / 60.0;
            let mut pts = Vec::new();
            for a in 0..=n {
                let phi = a as f64 / n as f64 * std::f64::consts::TAU;
                // The point c cos(psi) d-hat + b sin(psi) e-perp, e-perp = (-sin, cos) Theta.
                let (along, across) = (outline.c * phi.cos(), outline.b * phi.sin());
                let (x, y) = (
                    along * dth_c - across * dth_s,
                    along * dth_s + across * dth_c,
                );
                if (phi.cos() > -p.chi) == emitting {
                    pts.push((rad * x, rad * y));
                } else {
                    pts.push((f64::NAN, f64::NAN));
                }
            }
            fig.push(Layer::Line {
                points: pts,
                color,
                width: 3,
                label: None,
            });
        }
    }
    let (ur, up) = motion;
    let m = ur.hypot(up);
    if m > 1e-9 {
        fig.push(Layer::Arrows {
            arrows: vec![Arrow {
                x: 0.0,
                y: 0.0,
                dx: 0.9 * ur / m,
                dy: 0.9 * up / m,
            }],
            color: Rgb::BLACK,
            width: 3,
            head: 10,
        });
    }
    if let Source::Point { alpha, r } = res.scene.source {
        if -r >= sp.x[0] && -r <= sp.x[1] {
            fig.push(Layer::Markers {
                points: vec![(-r, 0.0)],
                marker: Marker::Star,
                color: if alpha > 0.0 { Rgb::RED } else { Rgb::BLUE },
                size: 9,
                filled: true,
                label: Some(format!(
                    "{} alpha = {}",
                    if alpha > 0.0 { "source" } else { "sink" },
                    alpha
                )),
            });
        }
    }
    Some(fig)
}

/// In-plane velocity at `(x, y)` by bilinear interpolation; `None` outside the grid or next to a masked
/// point.
fn sample(g: &GridField, u: &[[f64; 3]], x: f64, y: f64) -> Option<(f64, f64)> {
    let sp = &g.spec;
    let (dx, dy) = sp.spacing();
    let fx = (x - sp.x[0]) / dx;
    let fy = (y - sp.y[0]) / dy;
    if !(fx >= 0.0 && fy >= 0.0 && fx <= (sp.nx - 1) as f64 && fy <= (sp.ny - 1) as f64) {
        return None;
    }
    let (i, j) = ((fx as usize).min(sp.nx - 2), (fy as usize).min(sp.ny - 2));
    let (tx, ty) = (fx - i as f64, fy - j as f64);
    let mut v = (0.0, 0.0);
    for (di, dj, w) in [
        (0, 0, (1.0 - tx) * (1.0 - ty)),
        (1, 0, tx * (1.0 - ty)),
        (0, 1, (1.0 - tx) * ty),
        (1, 1, tx * ty),
    ] {
        let k = (j + dj) * sp.nx + i + di;
        let (a, b) = (u[k][0], u[k][1]);
        if g.status[k] != PointStatus::Fluid || !a.is_finite() || !b.is_finite() {
            return None;
        }
        v.0 += w * a;
        v.1 += w * b;
    }
    Some(v)
}

/// Evenly seeded streamlines (a 30 x 30 occupancy grid keeps them apart), traced both ways from each
/// seed by midpoint steps along the unit direction; one arrow head at the middle of each line.
fn streamlines(g: &GridField, u: &[[f64; 3]]) -> (Vec<Vec<(f64, f64)>>, Vec<Arrow>) {
    let sp = &g.spec;
    let (wx, wy) = (sp.x[1] - sp.x[0], sp.y[1] - sp.y[0]);
    let cells = 30usize;
    let mut occupied = vec![false; cells * cells];
    let cell = |x: f64, y: f64| {
        let i = (((x - sp.x[0]) / wx * cells as f64) as usize).min(cells - 1);
        let j = (((y - sp.y[0]) / wy * cells as f64) as usize).min(cells - 1);
        j * cells + i
    };
    let h = 0.25 * wx.min(wy) / cells as f64;
    let max_steps = 4 * cells * 4;
    let mut lines = Vec::new();
    let mut heads = Vec::new();
    let seeds = 15usize;
    for sj in 0..seeds {
        for si in 0..seeds {
            let x0 = sp.x[0] + (si as f64 + 0.5) / seeds as f64 * wx;
            let y0 = sp.y[0] + (sj as f64 + 0.5) / seeds as f64 * wy;
            if occupied[cell(x0, y0)] || sample(g, u, x0, y0).is_none() {
                continue;
            }
            let mut halves: Vec<Vec<(f64, f64)>> = Vec::new();
            let mut mine = Vec::new();
            for dir in [1.0, -1.0] {
                let mut pts = Vec::new();
                let (mut x, mut y) = (x0, y0);
                for _ in 0..max_steps {
                    let Some(v) = sample(g, u, x, y) else { break };
                    let m = v.0.hypot(v.1);
                    if m.is_nan() || m <= 1e-12 {
                        break;
                    }
                    let (xm, ym) = (x + 0.5 * h * dir * v.0 / m, y + 0.5 * h * dir * v.1 / m);
                    let Some(w) = sample(g, u, xm, ym) else { break };
                    let mw = w.0.hypot(w.1);
                    if mw.is_nan() || mw <= 1e-12 {
                        break;
                    }
                    x += h * dir * w.0 / mw;
                    y += h * dir * w.1 / mw;
                    let c = cell(x, y);
                    if occupied[c] && c != cell(x0, y0) && !mine.contains(&c) {
                        break;
                    }
                    // Re-entering one of its own earlier cells: a closed orbit, stop.
                    if mine.contains(&c) && mine.last() != Some(&c) {
                        break;
                    }
                    if !mine.contains(&c) {
                        mine.push(c);
                    }
                    pts.push((x, y));
                }
                halves.push(pts);
            }
            for &c in &mine {
                occupied[c] = true;
            }
            occupied[cell(x0, y0)] = true;
            let mut line: Vec<(f64, f64)> = halves[1].iter().rev().copied().collect();
            line.push((x0, y0));
            line.extend(halves[0].iter().copied());
            if line.len() < 8 {
                continue;
            }
            let mid = line.len() / 2;
            let (a, b) = (line[mid - 1], line[mid + 1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let n = dx.hypot(dy);
            if n > 0.0 {
                heads.push(Arrow {
                    x: a.0,
                    y: a.1,
                    dx: dx / n * 0.02 * wx,
                    dy: dy / n * 0.02 * wx,
                });
            }
            lines.push(line);
        }
    }
    (lines, heads)
}

/// Render one or more scene figures side by side (one row) to PNG and SVG (one drawing).
pub fn figures_png(results: &[&SceneResult], panel: u32) -> Result<Picture, PlotError> {
    let figs: Vec<Figure> = results.iter().filter_map(|r| figure(r)).collect();
    if figs.is_empty() {
        return Err(PlotError::BadSize {
            width: 0,
            height: 0,
        });
    }
    let cols = figs.len();
    render_panels(&figs, cols, panel, panel)
}

/// The number output files write for an element's cap: 0 emitting, 1 absorbing.
fn cap_code(cap: Cap) -> u8 {
    match cap {
        Cap::Emitting => 0,
        Cap::Absorbing => 1,
    }
}
