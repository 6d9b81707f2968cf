//! `janus validate --cases`: an invalid case is counted in the count line and fails the run.

use std::process::Command;

#[test]
fn invalid_cases_are_counted_and_fail_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let cases = dir.path().join("cases.csv");
    std::fs::write(
        &cases,
        "name,chi,beta,alpha,u0,r,theta\n\
         good,0,-2,10,1,4,0.7\n\
         chi-out,1.5,-2,10,1,4,0.7\n\
         inside,0,-2,10,1,0.5,0.7\n",
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(["validate", "--no-bem", "--cases"])
        .arg(&cases)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("3 cases: 1 agree, 0 disagree, 0 unresolved, 2 invalid"),
        "{stdout}"
    );
}
