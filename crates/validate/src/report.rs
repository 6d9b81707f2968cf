//! Tables of results: a compact text table for the terminal, CSV and JSON files.

use crate::series_check::{CaseResult, Verdict};

/// The terminal table.
pub fn text_table(results: &[CaseResult]) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "{:<16} {:>5} {:>6} {:>6} {:>5} {:>7} | {:>13} {:>13} {:>13} | {:>8} {:>6} | {:>8} {:>8} | {:>8} | {}\n",
        "case", "chi", "beta", "alpha", "R", "Theta", "U_R", "U_phi", "Omega_z", "err_bnd", "terms",
        "|s-ref|", "ref_err", "printed", "verdict"
    ));
    for r in results {
        let c = &r.case;
        s.push_str(&format!(
            "{:<16} {:>5} {:>6} {:>6} {:>5} {:>7.4} | {:>13.6e} {:>13.6e} {:>13.6e} | {:>8.1e} {:>6} | {:>8.1e} {:>8.1e} | {:>8.1e} | {:?}\n",
            c.name, c.chi, c.beta, c.alpha, c.r, c.theta, r.series.u_r, r.series.u_phi,
            r.series.omega_z, r.series.err_bound, r.series.terms, r.discrepancy, r.reference_err,
            r.printed_discrepancy, r.verdict
        ));
        if let Some(why) = &r.reason {
            s.push_str(&format!("    {}: {why}\n", c.name));
        }
    }
    let count = |v| results.iter().filter(|r| r.verdict == v).count();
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
        "name,chi,beta,alpha,u0,r,theta,u_r,u_phi,omega_z,err_bound,terms,series_time_s,ref_u_r,ref_u_phi,ref_omega_z,ref_err,ref_time_s,discrepancy,printed_discrepancy,verdict\n",
    );
    for r in results {
        let c = &r.case;
        s.push_str(&format!(
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:?}\n",
            c.name, c.chi, c.beta, c.alpha, c.u0, c.r, c.theta, r.series.u_r, r.series.u_phi,
            r.series.omega_z, r.series.err_bound, r.series.terms, r.series_time_s, r.reference[0],
            r.reference[1], r.reference[2], r.reference_err, r.reference_time_s, r.discrepancy,
            r.printed_discrepancy, r.verdict
        ));
    }
    s
}
