//! Figures of the dynamics (built on `janus-plot`, which knows nothing of this crate): trajectories in
//! the plane, (R, Theta) phase portraits (tops of paper Figs. 4-6), the (alpha, beta) state diagram
//! (Fig. 3) and the SI's fixed points against alpha (Figs. S2, S3).
//!
//! Every function returns [`Figure`]s; rendering to PNG and writing are the caller's. Conventions:
//! lengths in a (x = R cos phi, y = R sin phi with the singularity at the origin), angles as Theta / pi
//! wrapped to [-1, 1]; marker shapes by stability: circle = stable, square = unstable, triangle =
//! saddle, diamond = degenerate/centre.

use crate::diagram::{DiagramCell, OrientationClass, StabilityFlags};
use crate::fixed_points::StabilityType;
use crate::integrate::Trajectory;
use crate::portrait::{Portrait, PortraitGrid};
use janus_plot::{Arrow, Axis, ColorMap, Figure, Layer, Marker, Rgb};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Trajectories in the (x, y) plane with orientation arrows, the particle's contact circle R = a and
/// the singularity at the origin.
pub fn trajectory_figure(trs: &[&Trajectory], title: &str) -> Figure {
    let mut fig = Figure::new(title, Axis::linear("x / a"), Axis::linear("y / a"));
    fig.equal_aspect = true;
    let circle: Vec<(f64, f64)> = (0..=64)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / 64.0;
            (t.cos(), t.sin())
        })
        .collect();
    fig.push(Layer::Line {
        points: circle,
        color: Rgb::GREY,
        width: 1,
        label: Some("R = a".into()),
    });
    let mut extent: f64 = 2.0;
    for tr in trs {
        for s in &tr.samples {
            extent = extent.max(s.x().abs()).max(s.y().abs());
        }
    }
    let len = 0.05 * extent;
    for (i, tr) in trs.iter().enumerate() {
        let c = janus_plot::palette(i);
        fig.push(Layer::Line {
            points: tr.samples.iter().map(|s| (s.x(), s.y())).collect(),
            color: c,
            width: 2,
            label: None,
        });
        // Orientation arrows at ~12 points equally spaced in arc length.
        let mut arc = vec![0.0];
        for w in tr.samples.windows(2) {
            let d = (w[1].x() - w[0].x()).hypot(w[1].y() - w[0].y());
            arc.push(arc.last().copied().unwrap_or(0.0) + d);
        }
        let total = arc.last().copied().unwrap_or(0.0);
        let mut arrows = Vec::new();
        let mut next = 0.0;
        for (s, &l) in tr.samples.iter().zip(&arc) {
            if l >= next {
                arrows.push(Arrow {
                    x: s.x(),
                    y: s.y(),
                    dx: len * s.state.gamma.cos(),
                    dy: len * s.state.gamma.sin(),
                });
                next += total.max(1e-9) / 12.0;
            }
        }
        fig.push(Layer::Arrows {
            arrows,
            color: Rgb::BLACK,
            width: 1,
            head: 7,
        });
        if let Some(first) = tr.samples.first() {
            fig.push(Layer::Markers {
                points: vec![(first.x(), first.y())],
                marker: Marker::Circle,
                color: c,
                size: 4,
                filled: true,
                label: None,
            });
        }
    }
    fig.push(Layer::Markers {
        points: vec![(0.0, 0.0)],
        marker: Marker::Star,
        color: Rgb::RED,
        size: 6,
        filled: true,
        label: Some("singularity".into()),
    });
    fig
}

/// Marker shape, colour and legend name of a stability type.
pub fn marker_of(t: StabilityType) -> (Marker, Rgb, &'static str) {
    match t {
        StabilityType::StableNode | StabilityType::StableFocus => {
            (Marker::Circle, Rgb(0, 150, 0), "stable")
        }
        StabilityType::UnstableNode | StabilityType::UnstableFocus => {
            (Marker::Square, Rgb(200, 0, 0), "unstable")
        }
        StabilityType::Saddle => (Marker::Triangle, Rgb(20, 20, 220), "saddle"),
        StabilityType::Centre | StabilityType::Degenerate => {
            (Marker::Diamond, Rgb(200, 0, 200), "degenerate/centre")
        }
    }
}

/// A trajectory in (Theta/pi wrapped to [-1, 1], R), broken (a NaN point) where Theta wraps.
pub fn phase_curve(tr: &Trajectory) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<f64> = None;
    for s in &tr.samples {
        let th = (s.theta() + PI).rem_euclid(2.0 * PI) - PI;
        if let Some(p) = prev {
            if (th - p).abs() > PI {
                out.push((f64::NAN, f64::NAN));
            }
        }
        prev = Some(th);
        out.push((th / PI, s.state.r));
    }
    out
}

/// The (R, Theta) phase portrait: grey heat map of log10 of the rate magnitude, arrows of the direction
/// of (dTheta/dt, dR/dt) normalised per cell, the trajectories, and the fixed points in range (mirror
/// images at -Theta included).
pub fn portrait_figure(d: &Portrait, grid: &PortraitGrid, title: &str) -> Figure {
    let (nr, nt) = (grid.n_r, grid.n_theta);
    let (r0, r1) = grid.r_range;
    let (t0, t1) = grid.theta_range;
    let x_edges: Vec<f64> = (0..=nt)
        .map(|k| (t0 + (t1 - t0) * k as f64 / nt as f64) / PI)
        .collect();
    let y_edges: Vec<f64> = (0..=nr)
        .map(|i| r0 + (r1 - r0) * i as f64 / nr as f64)
        .collect();
    // Speed in the plotted units: dR/dt and (dTheta/dt)/pi scaled by the axes' extents.
    let (sx, sy) = ((t1 - t0) / PI, r1 - r0);
    let values: Vec<f64> = d
        .samples
        .iter()
        .map(|s| (s.dr_dt.hypot(s.dtheta_dt)).max(1e-12).log10())
        .collect();
    let mut fig = Figure::new(title, Axis::linear("Theta / pi"), Axis::linear("R / a"));
    fig.x.range = Some((t0 / PI, t1 / PI));
    fig.y.range = Some((r0, r1));
    fig.push(Layer::HeatMap {
        x_edges,
        y_edges,
        values,
        colormap: ColorMap::Greys,
        range: None,
        label: "log10 |(dR/dt, dTheta/dt)|".into(),
    });
    let cell = 0.4 * (sx / nt as f64).min(sy / nr as f64);
    let arrows: Vec<Arrow> = d
        .samples
        .iter()
        .map(|s| {
            let (ux, uy) = (s.dtheta_dt / PI / sx, s.dr_dt / sy);
            let n = ux.hypot(uy).max(1e-300);
            Arrow {
                x: s.theta / PI,
                y: s.r,
                dx: cell * sx * ux / n,
                dy: cell * sy * uy / n,
            }
        })
        .collect();
    let arrows = rescale_arrows(arrows, sx / nt as f64, sy / nr as f64);
    fig.push(Layer::Arrows {
        arrows,
        color: Rgb(60, 60, 60),
        width: 1,
        head: 4,
    });
    for (i, tr) in d.trajectories.iter().enumerate() {
        fig.push(Layer::Line {
            points: phase_curve(tr),
            color: janus_plot::palette(i + 1),
            width: 2,
            label: None,
        });
    }
    let mut seen: Vec<&str> = Vec::new();
    for p in d.points.iter().filter(|p| p.r >= r0 && p.r <= r1) {
        let (m, c, name) = marker_of(p.stability);
        let label = if seen.contains(&name) {
            None
        } else {
            seen.push(name);
            Some(name.to_string())
        };
        let th = p.theta / PI;
        let mut pts = vec![(th, p.r)];
        if th > 0.0 {
            pts.push((-th, p.r));
        }
        if (th - 1.0).abs() < 1e-12 {
            pts.push((-1.0, p.r));
        }
        fig.push(Layer::Markers {
            points: pts,
            marker: m,
            color: c,
            size: 6,
            filled: true,
            label,
        });
    }
    fig
}

/// Make every arrow 0.8 of a cell (`cx` by `cy` in data units) long in axis-normalised units, centred
/// on its grid point; a zero or NaN arrow becomes a zero-length one.
pub fn rescale_arrows(arrows: Vec<Arrow>, cx: f64, cy: f64) -> Vec<Arrow> {
    arrows
        .into_iter()
        .map(|a| {
            let (ux, uy) = (a.dx / cx, a.dy / cy);
            let n = ux.hypot(uy);
            if n.is_nan() || n <= 0.0 {
                return Arrow {
                    dx: 0.0,
                    dy: 0.0,
                    ..a
                };
            }
            let (ux, uy) = (0.8 * ux / n, 0.8 * uy / n);
            Arrow {
                x: a.x - 0.5 * ux * cx,
                y: a.y - 0.5 * uy * cy,
                dx: ux * cx,
                dy: uy * cy,
            }
        })
        .collect()
}

/// The state diagram's three panels (Fig. 3 a-c: Theta = 0, Theta = pi, 0 < Theta < pi) over
/// (alpha, beta), one square per grid point coloured by the coarse classes present; `n` is the grid
/// size per axis (sets the square size). The line beta = -1 is drawn in grey.
pub fn diagram_figures(cells: &[DiagramCell], n: usize, title: &str) -> Vec<Figure> {
    let names = ["(a) Theta = 0", "(b) Theta = pi", "(c) 0 < Theta < pi"];
    OrientationClass::ALL
        .iter()
        .enumerate()
        .map(|(k, _)| {
            let mut fig = Figure::new(
                &format!("{title} {}", names[k]),
                Axis::linear("alpha"),
                Axis::linear("beta"),
            );
            let mut by: BTreeMap<StabilityFlags, Vec<(f64, f64)>> = Default::default();
            for c in cells {
                by.entry(c.classes[k]).or_default().push((c.alpha, c.beta));
            }
            for (f, pts) in by {
                if f.is_empty() {
                    continue;
                }
                let color = match f {
                    StabilityFlags::STABLE => Rgb(0, 160, 0),
                    StabilityFlags::UNSTABLE => Rgb(210, 0, 0),
                    StabilityFlags::SADDLE => Rgb(40, 80, 230),
                    _ => janus_plot::palette(usize::from(f.bits()) + 3),
                };
                fig.push(Layer::Markers {
                    points: pts,
                    marker: Marker::Square,
                    color,
                    size: (170 / n as u32).clamp(2, 12),
                    filled: true,
                    label: Some(f.to_string()),
                });
            }
            fig.push(Layer::Line {
                points: vec![(-1e3, -1.0), (1e3, -1.0)],
                color: Rgb::GREY,
                width: 1,
                label: None,
            });
            fig
        })
        .collect()
}

/// SI Fig. S2: the outermost stationary state R_st against alpha, one curve per (beta, Theta) branch.
pub fn si_stationary_figure(series: &[(String, Vec<(f64, f64)>)]) -> Figure {
    janus_plot::line_plot(
        "stationary states R_st vs alpha (chi=0, U0=1)",
        Axis::linear("alpha"),
        Axis::log("R_st / a"),
        series,
    )
}

/// SI Fig. S3: the outermost orbit's R_orb and Theta_orb against |alpha|, one curve per beta.
pub fn si_orbiting_figures(
    radius: &[(String, Vec<(f64, f64)>)],
    theta: &[(String, Vec<(f64, f64)>)],
) -> [Figure; 2] {
    [
        janus_plot::line_plot(
            "orbiting R_orb vs |alpha|",
            Axis::log("|alpha|"),
            Axis::log("R_orb / a"),
            radius,
        ),
        janus_plot::line_plot(
            "orbiting Theta_orb vs |alpha|",
            Axis::log("|alpha|"),
            Axis::linear("Theta_orb / pi"),
            theta,
        ),
    ]
}
