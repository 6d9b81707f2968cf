//! Observed orders of the integrators: alpha = 10, beta = 0, chi = 0, U0 = 1, from R0 = 6, Theta0 = 1,
//! phi0 = 0 to t = 2. The error is max(|dR|, |dphi|, |dgamma|) at t = 2 against adaptive
//! Dormand-Prince at rtol 1e-13 (atol 1e-14, h_max 0.05); halving dt, the observed order is
//! log2(e(dt) / e(dt / 2)): 1 for explicit Euler (Methods Eq. D1), 5 for fixed-step Dormand-Prince.
//!
//! Tested by: `crates/dynamics/tests/claims/mod.rs` (`integrator_orders_are_one_and_five`).

use crate::error::DynamicsError;
use crate::field::SeriesField;
use crate::integrate::{integrate, Method, State, TrajectoryOptions};
use janus_core::MarkdownTable;

/// One run of the order study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderRow {
    /// "euler" or "dp45 fixed".
    pub method: &'static str,
    /// Step size.
    pub dt: f64,
    /// Final-time error against the reference.
    pub error: f64,
    /// log2 of the error ratio to the previous (twice larger) dt of the same method.
    pub order: Option<f64>,
}

/// Euler at dt = 0.04 ... 0.005 and fixed-step Dormand-Prince at dt = 0.4 ... 0.05, halving.
pub fn integrator_orders() -> Result<Vec<OrderRow>, DynamicsError> {
    let field = SeriesField::new(0.0, 0.0, 10.0, 1.0)?;
    let y0 = State::from_r_phi_theta(6.0, 0.0, 1.0);
    let run = |m: Method| -> Result<State, DynamicsError> {
        let o = TrajectoryOptions {
            method: m,
            t_max: 2.0,
            fixed_point_tol: 0.0,
            ..TrajectoryOptions::default()
        };
        // `integrate` records the initial state, so there is a last sample.
        Ok(integrate(&field, y0, &o)?.last().map_or(y0, |s| s.state))
    };
    let reference = run(Method::Rk45 {
        rtol: 1e-13,
        atol: 1e-14,
        h_max: 0.05,
    })?;
    let err = |s: State| {
        (s.r - reference.r)
            .abs()
            .max((s.phi - reference.phi).abs())
            .max((s.gamma - reference.gamma).abs())
    };
    let mut rows = Vec::new();
    for (method, dts, mk) in [
        (
            "euler",
            [0.04, 0.02, 0.01, 0.005],
            (|dt| Method::Euler { dt }) as fn(f64) -> Method,
        ),
        ("dp45 fixed", [0.4, 0.2, 0.1, 0.05], |dt| {
            Method::Rk45Fixed { dt }
        }),
    ] {
        let mut prev: Option<f64> = None;
        for dt in dts {
            let error = err(run(mk(dt))?);
            rows.push(OrderRow {
                method,
                dt,
                error,
                order: prev.map(|p| (p / error).log2()),
            });
            prev = Some(error);
        }
    }
    Ok(rows)
}

/// The report section "Observed orders of the integrators".
pub fn orders_markdown(rows: &[OrderRow]) -> String {
    let mut md = String::from("## Observed orders of the integrators\n\nalpha = 10, beta = 0, chi = 0, R0 = 6, Theta0 = 1, t = 2; error of (R, phi, gamma) against DP45 at rtol 1e-13.\n\n");
    let mut t = MarkdownTable::new(["method", "dt", "max error", "observed order"]);
    for r in rows {
        t.row([
            r.method.to_string(),
            r.dt.to_string(),
            format!("{:.3e}", r.error),
            r.order.map_or(String::new(), |p| format!("{p:.3}")),
        ]);
    }
    md.push_str(&t.to_string());
    md.push('\n');
    md
}
