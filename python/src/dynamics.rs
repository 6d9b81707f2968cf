//! `janus_bem._native.dynamics`: trajectories (paper Eq. 1) and fixed points, as `janus dynamics
//! trajectory` and `janus dynamics fixed-points` compute them.
//!
//! Trajectory: arrays `t` (a / U0), `r` (a), `phi`, `gamma`, `theta` (radians), `x`, `y` (a; the
//! singularity at the origin), the end reason and the step counts. Fixed points: one dict per point
//! with the CLI's JSON keys (`kind`, `r`, `theta`, `u_phi`, `eigenvalues`, `type`) plus `residual`
//! and `jacobian`.

use crate::broadcast::to_array;
use crate::errors::{dynamics as dyn_err, value_error};
use janus_dynamics::{
    find_fixed_points, integrate, EndReason, Method, SearchOptions, SeriesField, SolverField,
    State, TrajectoryOptions, VelocityField,
};
use janus_particle::{JanusShape, Route};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn field(
    chi: f64,
    beta: f64,
    alpha: f64,
    u0: f64,
    velocity: &str,
) -> PyResult<Box<dyn VelocityField>> {
    let field: Result<Box<dyn VelocityField>, _> = match velocity {
        "series" => SeriesField::new(chi, beta, alpha, u0).map(|f| Box::new(f) as _),
        // Eq. 3 on the level-3 mesh, as `janus dynamics --velocity bem`.
        "bem" => SolverField::new(Route::Eq3, JanusShape::Sphere, chi, beta, alpha, u0)
            .map(|f| Box::new(f) as _),
        other => {
            return Err(value_error(format!(
                "velocity must be \"series\" or \"bem\", got {other:?}"
            )))
        }
    };
    field.map_err(|e| dyn_err(&e))
}

/// One trajectory (a dict of arrays and the end reason).
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (chi, beta, alpha, u0, r0, theta0, phi0, method, dt, rtol, atol, t_max,
    contact_margin, r_escape, fixed_point_tol, every, velocity))]
fn trajectory<'py>(
    py: Python<'py>,
    chi: f64,
    beta: f64,
    alpha: f64,
    u0: f64,
    r0: f64,
    theta0: f64,
    phi0: f64,
    method: &str,
    dt: f64,
    rtol: f64,
    atol: f64,
    t_max: f64,
    contact_margin: f64,
    r_escape: f64,
    fixed_point_tol: f64,
    every: usize,
    velocity: &str,
) -> PyResult<Bound<'py, PyDict>> {
    for (name, v) in [("r0", r0), ("theta0", theta0), ("phi0", phi0)] {
        if !v.is_finite() {
            return Err(value_error(format!("{name} must be finite, got {v}")));
        }
    }
    let method = match method {
        "euler" => Method::Euler { dt },
        "rk45" => Method::Rk45 {
            rtol,
            atol,
            h_max: f64::INFINITY,
        },
        other => {
            return Err(value_error(format!(
                "method must be \"rk45\" or \"euler\", got {other:?}"
            )))
        }
    };
    if dt.is_nan() || dt <= 0.0 {
        return Err(value_error(format!("dt must be > 0, got {dt}")));
    }
    let opts = TrajectoryOptions {
        method,
        t_max,
        contact_margin,
        r_escape,
        fixed_point_tol,
        record_every: every,
        ..TrajectoryOptions::default()
    };
    // The field is built and used inside one GIL-free section: `Box<dyn VelocityField>` is not `Send`.
    let tr = py.detach(|| {
        let f = field(chi, beta, alpha, u0, velocity)?;
        integrate(f.as_ref(), State::from_r_phi_theta(r0, phi0, theta0), &opts)
            .map_err(|e| dyn_err(&e))
    })?;
    let n = tr.samples.len();
    let col = |g: fn(&janus_dynamics::Sample) -> f64| tr.samples.iter().map(g).collect::<Vec<_>>();
    let d = PyDict::new(py);
    d.set_item("t", to_array(py, &[n], col(|s| s.t))?)?;
    d.set_item("r", to_array(py, &[n], col(|s| s.state.r))?)?;
    d.set_item("phi", to_array(py, &[n], col(|s| s.state.phi))?)?;
    d.set_item("gamma", to_array(py, &[n], col(|s| s.state.gamma))?)?;
    d.set_item("theta", to_array(py, &[n], col(|s| s.theta()))?)?;
    d.set_item("x", to_array(py, &[n], col(|s| s.x()))?)?;
    d.set_item("y", to_array(py, &[n], col(|s| s.y()))?)?;
    let end = PyDict::new(py);
    match tr.end {
        EndReason::Contact { r } => {
            end.set_item("reason", "contact")?;
            end.set_item("r", r)?;
        }
        EndReason::Escape { r } => {
            end.set_item("reason", "escape")?;
            end.set_item("r", r)?;
        }
        EndReason::FixedPoint { kind } => {
            end.set_item("reason", "fixed_point")?;
            end.set_item("kind", kind.as_str())?;
        }
        EndReason::MaxTime => end.set_item("reason", "max_time")?,
        EndReason::MaxSteps => end.set_item("reason", "max_steps")?,
    }
    end.set_item("message", tr.end.to_string())?;
    d.set_item("end", end)?;
    d.set_item("steps", tr.steps)?;
    d.set_item("rejected", tr.rejected)?;
    d.set_item("evaluations", tr.evaluations)?;
    Ok(d)
}

/// Stationary then orbiting fixed points (a list of dicts).
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (chi, beta, alpha, u0, r_min, r_max, orbiting, velocity))]
fn fixed_points<'py>(
    py: Python<'py>,
    chi: f64,
    beta: f64,
    alpha: f64,
    u0: f64,
    r_min: f64,
    r_max: f64,
    orbiting: bool,
    velocity: &str,
) -> PyResult<Bound<'py, PyList>> {
    let opts = SearchOptions {
        r_min,
        r_max,
        orbiting,
        ..SearchOptions::default()
    };
    let pts = py.detach(|| {
        let f = field(chi, beta, alpha, u0, velocity)?;
        find_fixed_points(f.as_ref(), &opts).map_err(|e| dyn_err(&e))
    })?;
    let out = PyList::empty(py);
    for p in &pts {
        let d = PyDict::new(py);
        d.set_item("kind", p.kind.as_str())?;
        d.set_item("r", p.r)?;
        d.set_item("theta", p.theta)?;
        d.set_item("u_phi", p.u_phi)?;
        d.set_item("eigenvalues", p.eigenvalues.map(|e| (e[0], e[1])).to_vec())?;
        d.set_item("type", p.stability.as_str())?;
        d.set_item("residual", (p.residual[0], p.residual[1]))?;
        d.set_item("jacobian", p.jacobian.map(|r| (r[0], r[1])).to_vec())?;
        out.append(d)?;
    }
    Ok(out)
}

/// Add the functions to the `dynamics` submodule.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(fixed_points, m)?)?;
    Ok(())
}
