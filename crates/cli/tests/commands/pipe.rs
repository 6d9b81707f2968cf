//! A closed standard output (`janus ... | head`) ends the process quietly, not with a panic.

use std::process::{Command, Stdio};

#[test]
fn closed_stdout_exits_quietly() {
    let mesh = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../meshes/janus_chi0_l3.stl"
    );
    // A pipe whose reading end is closed before the child starts: its first write fails.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(["mesh", "info", mesh])
        .stdout(Stdio::from(writer))
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    assert_eq!(out.status.code(), Some(141), "stderr: {stderr}");
}
