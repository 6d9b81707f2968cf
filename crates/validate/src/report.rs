//! Tables of results: a compact text table for the terminal, CSV and JSON files.

use crate::series_check::{CaseResult, Verdict};

/// The terminal table.
pub fn text_table(results: &[CaseResult]) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "{:<16} {:>5} {:>6} {:>6} {:>5} {:>7} | {:>13} {:>13} {:>13} | {:>8} {:>6} | {:>8} {:>8} | {:>8} | {:>8} {:>8} {:>5} {:>5} | {}\n",
        "case", "chi", "beta", "alpha", "R", "Theta", "U_R", "U_phi", "Omega_z", "err_bnd", "terms",
        "|s-ref|", "ref_err", "printed", "|s-bem|", "bem_err", "order", "dof", "verdict"
    ));
    for r in results {
        let c = &r.case;
        let (bd, be, bo, bn) = match &r.bem {
            Some(b) => (
                format!("{:.1e}", b.discrepancy),
                format!("{:.1e}", b.err_est),
                b.order.map_or("-".into(), |o| format!("{o:.1}")),
                b.dof[2].to_string(),
            ),
            None => ("-".into(), "-".into(), "-".into(), "-".into()),
        };
        s.push_str(&format!(
            "{:<16} {:>5} {:>6} {:>6} {:>5} {:>7.4} | {:>13.6e} {:>13.6e} {:>13.6e} | {:>8.1e} {:>6} | {:>8.1e} {:>8.1e} | {:>8.1e} | {:>8} {:>8} {:>5} {:>5} | {:?}\n",
            c.name, c.chi, c.beta, c.alpha, c.r, c.theta, r.series.velocity.u_r, r.series.velocity.u_phi,
            r.series.velocity.omega_z, r.series.err_bound, r.series.terms, r.discrepancy, r.reference_err,
            r.printed_discrepancy, bd, be, bo, bn, r.overall()
        ));
        if let Some(why) = &r.reason {
            s.push_str(&format!("    {}: {why}\n", c.name));
        }
        if let Some(why) = r.bem.as_ref().and_then(|b| b.reason.as_ref()) {
            s.push_str(&format!("    {} (BEM): {why}\n", c.name));
        }
    }
    let count = |v| results.iter().filter(|r| r.overall() == v).count();
    s.push_str(&format!(
        "{} cases: {} agree, {} disagree, {} unresolved\n",
        results.len(),
        count(Verdict::Agree),
        count(Verdict::Disagree),
        count(Verdict::Unresolved)
    ));
    s
}

/// CSV with one row per case.
pub fn csv(results: &[CaseResult]) -> String {
    let mut s = String::from(
        "name,chi,beta,alpha,u0,r,theta,u_r,u_phi,omega_z,err_bound,terms,series_time_s,ref_u_r,ref_u_phi,ref_omega_z,ref_err,ref_time_s,discrepancy,printed_discrepancy,verdict,bem_u_r,bem_u_phi,bem_omega_z,bem_dof,bem_dof_coarse,bem_order,bem_err_est,bem_mesh_change,bem_discrepancy,bem_time_s,bem_verdict\n",
    );
    for r in results {
        let c = &r.case;
        s.push_str(&format!(
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:?}\n",
            c.name, c.chi, c.beta, c.alpha, c.u0, c.r, c.theta, r.series.velocity.u_r, r.series.velocity.u_phi,
            r.series.velocity.omega_z, r.series.err_bound, r.series.terms, r.series_time_s, r.reference[0],
            r.reference[1], r.reference[2], r.reference_err, r.reference_time_s, r.discrepancy,
            r.printed_discrepancy, r.verdict
        ));
        s.pop();
        match &r.bem {
            Some(b) => s.push_str(&format!(
                ",{:e},{:e},{:e},{},{},{},{:e},{:e},{:e},{:e},{:?}\n",
                b.values[2][0],
                b.values[2][1],
                b.values[2][2],
                b.dof[2],
                b.dof[0],
                b.order.map_or(String::new(), |o| format!("{o:e}")),
                b.err_est,
                b.mesh_change,
                b.discrepancy,
                b.time_s,
                b.verdict
            )),
            None => s.push_str(",,,,,,,,,,,\n"),
        }
    }
    s
}
