//! Every argument is checked before anything is allocated or computed, and a refused run leaves no
//! output folder behind: memory against its own estimate (a generous `--max-seconds` does not lift
//! it), the study ladders' levels, the diagram's ranges, a trajectory's start and step, and U0 = 0
//! (refused with one message on the command line and in scene files).

use super::janus;

/// `janus args` with `--out out` is refused with status 2, a message containing every one of `want`,
/// and no `out` folder.
fn refused(args: &[&str], want: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let mut args = args.to_vec();
    args.extend(["--out", "out"]);
    let o = janus(dir.path(), &args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for w in want {
        assert!(err.contains(w), "{args:?}: `{w}` not in: {err}");
    }
    assert!(
        !dir.path().join("out").exists(),
        "{args:?} left its output folder"
    );
}

#[test]
fn grids_are_checked_against_memory_whatever_the_time_limit() {
    refused(
        &[
            "dynamics",
            "portrait",
            "--beta",
            "-2",
            "--alpha",
            "5",
            "--n-r",
            "100000",
            "--n-theta",
            "100000",
            "--max-seconds",
            "1e300",
        ],
        &["--n-r 100000", "estimated", "--max-memory"],
    );
    refused(
        &[
            "dynamics",
            "diagram",
            "--n",
            "100000",
            "--max-seconds",
            "1e300",
        ],
        &["--n 100000", "estimated", "--max-memory"],
    );
}

#[test]
fn study_levels_are_checked_up_front_naming_the_option() {
    for (args, want) in [
        (
            &["study", "speed", "--max-level", "20"][..],
            "--max-level must lie in 1..=8 (the finest Janus-conforming mesh), got 20",
        ),
        (
            &["study", "mesh", "--max-level", "100"][..],
            "--max-level must lie in 1..=8 (the finest Janus-conforming mesh), got 100",
        ),
        (
            &["study", "mesh-table", "--max-level", "1000"][..],
            "--max-level must lie in 0..=8 (the finest sphere mesh), got 1000",
        ),
        (
            &["study", "refine-scan", "--max-rounds", "100000"][..],
            "--max-rounds must lie in 1..=12 (the local refinement's limit), got 100000",
        ),
        // Within the mesh range, the finest ladder's dense matrices against the memory limit.
        (
            &["study", "speed", "--max-level", "6"][..],
            "--max-level 6 (the dense BEM matrices",
        ),
    ] {
        refused(args, &[want]);
    }
}

#[test]
fn diagram_ranges_are_checked_before_computing() {
    refused(
        &["dynamics", "diagram", "--n", "3", "--alpha", "5", "-5"],
        &["range `alpha` must satisfy lo < hi, got [5, -5]"],
    );
    refused(
        &["dynamics", "diagram", "--n", "3", "--beta", "2", "2"],
        &["range `beta` must satisfy lo < hi, got [2, 2]"],
    );
    refused(
        &[
            "dynamics", "diagram", "--n", "3", "--alpha", "-1e308", "1e308",
        ],
        &["range `alpha` = [-1e308, 1e308] is too wide: its span hi - lo overflows f64"],
    );
    refused(
        &["dynamics", "diagram", "--n", "3", "--r-min", "0.5"],
        &["`r_min` = 0.5"],
    );
    refused(
        &[
            "dynamics", "portrait", "--beta", "-2", "--alpha", "5", "--r-min", "5", "--r-max", "2",
        ],
        &["range `r` must satisfy lo < hi, got [5, 2]"],
    );
}

#[test]
fn a_trajectory_start_inside_the_spheroid_and_a_step_that_does_not_advance_are_refused() {
    refused(
        &[
            "dynamics",
            "trajectory",
            "--shape",
            "spheroid",
            "--aspect",
            "2",
            "--beta",
            "-2",
            "--alpha",
            "5",
            "--r0",
            "1.5",
            "--theta0",
            "0",
        ],
        &[
            "--r0 1.5 at --theta0 0",
            "R_c = 1.587401",
            "gap R0 - R_c = -0.0874",
            "inside the particle",
        ],
    );
    refused(
        &[
            "dynamics",
            "trajectory",
            "--beta",
            "-2",
            "--alpha",
            "5",
            "--r0",
            "1.0005",
            "--theta0",
            "1",
        ],
        &[
            "the surface of the unit sphere",
            "is not above --contact-margin 0.001",
        ],
    );
    refused(
        &[
            "dynamics",
            "trajectory",
            "--method",
            "euler",
            "--dt",
            "1e-300",
            "--beta",
            "-2",
            "--alpha",
            "5",
            "--r0",
            "3",
            "--theta0",
            "1",
        ],
        &["the time step h = 1e-300 does not advance time at t = 200"],
    );
}

#[test]
fn zero_u0_is_refused_with_one_message_everywhere() {
    let why = janus_core::U0_NONZERO;
    refused(&["dynamics", "diagram", "--n", "3", "--u0", "0"], &[why]);
    refused(
        &[
            "dynamics",
            "portrait",
            "--beta",
            "-2",
            "--alpha",
            "5",
            "--u0",
            "0",
            "--n-r",
            "3",
            "--n-theta",
            "3",
        ],
        &[why],
    );
    let dir = tempfile::tempdir().unwrap();
    let o = janus(
        dir.path(),
        &[
            "series", "velocity", "--chi", "0", "--beta", "-1", "--alpha", "1", "--r", "3",
            "--theta", "1", "--u0", "0",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(why), "{err}");
    // The scene file: the same words, at the key.
    let scene = dir.path().join("s.toml");
    std::fs::write(
        &scene,
        "title = \"u0 = 0\"\n[particle]\nchi = 0.0\nbeta = -2.0\nu0 = 0.0\n\
         [singularity]\nalpha = 1.0\nr = 3.0\n[outputs]\nvelocities = true\n",
    )
    .unwrap();
    let o = janus(dir.path(), &["field", "s.toml", "--out", "fo"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("particle.u0") && err.contains(why), "{err}");
}
