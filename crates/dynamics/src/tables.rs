//! Text renderings of fixed points: the Markdown table printed by `janus dynamics fixed-points` and
//! `portrait` and used in the report, and the one-line description used in the claims table.
//!
//! Angles are printed as Theta / pi, velocities in U0 (U_phi / U0 keeps the sign convention of the
//! README: U_phi = U . phi-hat), eigenvalues as `re` or `re+imi` with four significant digits.

use crate::fixed_points::FixedPoint;
use janus_core::MarkdownTable;
use std::f64::consts::PI;

/// Column headings of [`fixed_point_table`].
const HEADER: [&str; 7] = [
    "kind",
    "R/a",
    "Theta/pi",
    "U_phi/U0",
    "eigenvalues",
    "type",
    "residual",
];

/// One eigenvalue `[re, im]`: `re` if real, else `re+imi`.
pub fn format_eigenvalue(e: [f64; 2]) -> String {
    if e[1] == 0.0 {
        format!("{:.4e}", e[0])
    } else {
        format!("{:.4e}{:+.4e}i", e[0], e[1])
    }
}

/// The fixed points as a Markdown table (kind, R, Theta/pi, U_phi, eigenvalues, type, largest
/// residual); a single `(none)` row if there are none.
pub fn fixed_point_table(pts: &[FixedPoint]) -> String {
    let mut t = MarkdownTable::new(HEADER);
    for p in pts {
        t.row([
            p.kind.as_str().to_string(),
            format!("{:.6}", p.r),
            format!("{:.5}", p.theta / PI),
            format!("{:.4}", p.u_phi),
            format!(
                "{}, {}",
                format_eigenvalue(p.eigenvalues[0]),
                format_eigenvalue(p.eigenvalues[1])
            ),
            p.stability.as_str().to_string(),
            format!("{:.1e}", p.residual[0].abs().max(p.residual[1].abs())),
        ]);
    }
    let mut s = t.to_string();
    if pts.is_empty() {
        // The `(none)` row keeps its one-space empty cells (the CLI's established output), which
        // `MarkdownTable`'s padding (two spaces) would change.
        s.push_str("| (none) | | | | | | |\n");
    }
    s
}

/// `type kind R=.. Theta=..pi` for each point, joined by `; ` ("none" if empty).
pub fn describe(pts: &[FixedPoint]) -> String {
    if pts.is_empty() {
        return "none".into();
    }
    pts.iter()
        .map(|p| {
            format!(
                "{} {} R={:.3} Theta={:.3}pi",
                p.stability.as_str(),
                p.kind.as_str(),
                p.r,
                p.theta / PI
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}
