//! A closed standard output (`janus ... | head`) ends the process quietly, not with a panic.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::{Command, Stdio};

#[test]
fn closed_stdout_exits_quietly() {
    let mesh = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../meshes/janus_chi0_l3.stl"
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(["mesh", "info", mesh])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the reading end before the first line is written.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    assert_eq!(out.status.code(), Some(141), "stderr: {stderr}");
}
