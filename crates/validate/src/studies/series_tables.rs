//! Speed against achieved error of the series (`docs/series.md`, "Speed against achieved error"):
//! `janus study series-tables`.
//!
//! One velocity triple `(U_R, U_phi, Omega_z)` at chi = 0.3, beta = -2, alpha = 10, Theta = 0.7 for
//! R/a in {1.05, 1.2, 2, 8}, in tolerance mode (1e-3 to 1e-12) and with the paper's fixed 400 terms:
//! terms used, the achieved error (largest component error against the tolerance-1e-14 value, relative
//! to the largest component), the reported bound on the same scale, and the mean time per call over
//! `reps` calls on one core (`B[chi]` is computed once per particle and excluded). The truncation
//! table of the same document comes from `janus study truncation`.
//!
//! Tested by: `crates/cli/tests/commands/study.rs`
//! (`table_studies_write_their_markdown_and_never_overwrite`: a smoke run).

use janus_core::MarkdownTable;
use janus_series::{JanusParticle, SeriesError, SeriesOptions, Truncation};
use std::time::Instant;

use super::sections::Section;

/// Calls timed per table row in the documented table.
pub const REPS: usize = 20_000;

fn opts(t: Truncation) -> SeriesOptions {
    SeriesOptions {
        truncation: t,
        ..Default::default()
    }
}

/// The table, each row's time the mean of `reps` calls.
pub fn run(reps: usize) -> Result<Vec<Section>, SeriesError> {
    let chi = 0.3;
    let theta = 0.7;
    let particle = JanusParticle::new(chi, -2.0, 1.0)?;
    let mut t = MarkdownTable::new([
        "R/a",
        "mode",
        "terms",
        "achieved error",
        "reported bound",
        "time per call",
    ]);
    for r in [1.05, 1.2, 2.0, 8.0] {
        let ex = particle.velocity(10.0, r, theta, &opts(Truncation::Tolerance(1e-14)))?;
        let scale = ex.velocity.max_abs();
        for (label, tr) in [
            ("tol 1e-3", Truncation::Tolerance(1e-3)),
            ("tol 1e-6", Truncation::Tolerance(1e-6)),
            ("tol 1e-9", Truncation::Tolerance(1e-9)),
            ("tol 1e-12", Truncation::Tolerance(1e-12)),
            ("400 terms (paper)", Truncation::Terms(400)),
        ] {
            let o = opts(tr);
            let v = particle.velocity(10.0, r, theta, &o)?;
            let start = Instant::now();
            let mut acc = 0.0;
            for _ in 0..reps {
                acc += particle
                    .velocity(10.0, std::hint::black_box(r), theta, &o)
                    .map_or(0.0, |v| v.velocity.u_r);
            }
            let dt = start.elapsed().as_secs_f64() / reps.max(1) as f64;
            std::hint::black_box(acc);
            let err = v.velocity.max_abs_diff(&ex.velocity) / scale;
            t.row([
                r.to_string(),
                label.to_string(),
                v.terms.to_string(),
                format!("{err:.1e}"),
                format!("{:.1e}", v.err_bound / scale),
                format!("{:.2} us", dt * 1e6),
            ]);
        }
    }
    Ok(vec![Section {
        heading: None,
        text: vec![
            "## Speed against achieved error: one (U_R, U_phi, Omega_z) triple".into(),
            String::new(),
            format!("chi = {chi}, beta = -2, alpha = 10, Theta = {theta}; error = largest component error against the"),
            "tolerance-1e-14 value, relative to the largest component; time per call, one core.".into(),
            String::new(),
        ],
        table: t,
    }])
}
