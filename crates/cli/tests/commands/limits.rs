//! Sizes are checked against a memory or time estimate before anything is allocated or computed: the
//! command refuses at once (status 2) with the estimate, the limit and the flag that raises it.

use std::process::Command;

/// Run `janus args` in a scratch folder; the status and stderr, and that it wrote nothing.
fn refused(args: &[&str]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let cases = dir.path().join("in.csv");
    std::fs::write(
        &cases,
        "chi,beta,alpha,u0,r,theta,theta_s,phi_s\n0,0,1,1,2,0.9,0.5,0.3\n",
    )
    .unwrap();
    let args: Vec<String> = args
        .iter()
        .map(|a| match *a {
            "IN" => cases.display().to_string(),
            "OUT" => dir.path().join("out").display().to_string(),
            a => a.to_string(),
        })
        .collect();
    let o = Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(&args)
        .output()
        .unwrap();
    assert!(
        !dir.path().join("out").exists(),
        "{args:?} wrote its output"
    );
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn oversized_runs_are_refused_at_once() {
    for (args, flag) in [
        (
            &[
                "bem", "velocity", "--route", "eq3", "--level", "5", "--cases", "IN", "--out",
                "OUT",
            ][..],
            "--max-memory",
        ),
        (
            &[
                "bem",
                "concentration",
                "--method",
                "mesh",
                "--level",
                "5",
                "--cases",
                "IN",
                "--out",
                "OUT",
            ][..],
            "--max-memory",
        ),
        (
            &[
                "validate",
                "--bem-method",
                "mesh",
                "--bem-level",
                "6",
                "--out",
                "OUT",
            ][..],
            "--max-memory",
        ),
        (
            &[
                "dynamics", "portrait", "--beta", "-2", "--alpha", "5", "--n-r", "100000",
            ][..],
            "--max-seconds",
        ),
        (
            &["dynamics", "diagram", "--n", "100000", "--out", "OUT"][..],
            "--max-seconds",
        ),
    ] {
        let mut args = args.to_vec();
        if args[1] == "portrait" {
            args.extend(["--n-theta", "100000", "--out", "OUT"]);
        }
        let (code, stderr) = refused(&args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(flag) && stderr.contains("estimated"),
            "{args:?}: {stderr}"
        );
    }
}
