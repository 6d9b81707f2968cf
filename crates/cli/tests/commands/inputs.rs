//! CSV inputs (`--cases`, `--points`): a device or a directory is refused before a byte is read, a
//! pipe is read, a line over the limit is refused without reading the rest; quoted fields are read; a
//! number beyond f64 is named as overflowing; errors name the column.

use super::{janus, janus_within};
use std::process::{Command, Output};
use std::time::Duration;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn devices_and_directories_are_refused_and_long_lines_are_cut() {
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("long.csv");
    // A header, then one line of 2 MiB (above the 1 MiB line limit).
    let mut text = String::from("chi,beta,alpha,u0,r,theta\n");
    text.push_str(&"1".repeat(2 << 20));
    text.push('\n');
    std::fs::write(&long, text).unwrap();
    let tmp = dir.path().display().to_string();
    for (input, want) in [
        (
            "/dev/zero",
            "it is a character device, not a regular file or a pipe",
        ),
        (
            tmp.as_str(),
            "it is a directory, not a regular file or a pipe",
        ),
        ("long.csv", "line 2 is longer than 1048576 bytes"),
    ] {
        for cmd in [
            &["bem", "velocity", "--cases", input, "--out", "out.csv"][..],
            &["series", "velocity", "--cases", input, "--out", "out.csv"][..],
            &["validate", "--no-bem", "--cases", input, "--out", "vout"][..],
        ] {
            let o = janus_within(dir.path(), cmd, Duration::from_secs(60));
            assert_eq!(o.status.code(), Some(2), "{cmd:?}: {}", stderr(&o));
            assert!(stderr(&o).contains(want), "{cmd:?}: {}", stderr(&o));
            assert!(!dir.path().join("out.csv").exists(), "{cmd:?}");
            assert!(!dir.path().join("vout").exists(), "{cmd:?}");
        }
    }
}

#[cfg(unix)]
#[test]
fn a_named_pipe_is_read_as_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("cases.fifo");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let path = fifo.clone();
    let writer = std::thread::spawn(move || {
        std::fs::write(&path, "chi,beta,alpha,u0,r,theta\n0.3,-2,1,1,3,0.5\n")
    });
    let o = janus(
        dir.path(),
        &[
            "series",
            "velocity",
            "--cases",
            "cases.fifo",
            "--out",
            "out.csv",
        ],
    );
    writer.join().unwrap().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = std::fs::read_to_string(dir.path().join("out.csv")).unwrap();
    assert_eq!(out.lines().count(), 2, "{out}");
}

#[test]
fn quoted_fields_are_read_and_an_overflowing_number_is_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("q.csv"),
        "\"chi\",\"beta\",\"alpha\",\"u0\",\"r\",\"theta\"\n\
         \"0.3\",-2,1,1,3,0.5\n\
         0.3,-2,1,1,1e400,0.5\n",
    )
    .unwrap();
    let o = janus(
        dir.path(),
        &["series", "velocity", "--cases", "q.csv", "--out", "out.csv"],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("line 3: column `r` overflows f64") && err.contains("`1e400`"),
        "{err}"
    );
    assert!(!err.contains("inf"), "{err}");
    let out = std::fs::read_to_string(dir.path().join("out.csv")).unwrap();
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows.len(), 2, "{out}");
    assert!(rows[1].starts_with("3e-1,-2e0,1e0,1e0,3e0,5e-1,"), "{out}");
}

#[test]
fn validate_cases_errors_name_the_column() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("c.csv"),
        "name,chi,beta,alpha,u0,r,theta\ngood,0,-2,x,1,4,0.7\n",
    )
    .unwrap();
    let o = janus(dir.path(), &["validate", "--no-bem", "--cases", "c.csv"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("line 2") && err.contains("column `alpha` is not a number: `x`"),
        "{err}"
    );
}
