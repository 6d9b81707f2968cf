//! `janus bem concentration|velocity`: the command's checks before any work (contradicting settings,
//! the memory limit, an existing output) and its exit codes; the concentration's default method (every
//! azimuthal mode on the meridian) against the series end to end, and what each method refuses. The
//! other rows' numbers are the library's (`crates/particle/tests/batch_table/mod.rs`).

use super::janus;
use std::path::Path;

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const VELOCITY: &str = "chi,beta,alpha,u0,r,theta\n0,0,1,1,2,0.9\n";

/// `janus bem KIND --cases in.csv --out OUT extra`, in `dir` (which holds in.csv).
fn bem(dir: &Path, kind: &str, out: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["bem", kind, "--cases", "in.csv", "--out", out];
    args.extend_from_slice(extra);
    janus(dir, &args)
}

#[test]
fn contradicting_settings_are_refused_before_any_output() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.csv"), VELOCITY).unwrap();
    for (kind, extra, want) in [
        (
            "velocity",
            &["--level", "2"][..],
            "--level, --grading and --cap-flux",
        ),
        (
            "velocity",
            &["--grading", "2"][..],
            "--level, --grading and --cap-flux",
        ),
        (
            "velocity",
            &["--shape", "spheroid"][..],
            "--shape spheroid needs --aspect",
        ),
        (
            "velocity",
            &["--aspect", "2"][..],
            "--aspect 2 sets the spheroid",
        ),
        (
            "velocity",
            &["--shape", "spheroid", "--aspect", "5"][..],
            "[1/4, 4]",
        ),
        (
            "velocity",
            &["--shape", "spheroid", "--aspect", "nan"][..],
            "[1/4, 4]",
        ),
        (
            "velocity",
            &["--shape", "spheroid", "--aspect", "2", "--route", "eq3"][..],
            "axisymmetric route",
        ),
        (
            "concentration",
            &["--method", "mesh", "--shape", "spheroid", "--aspect", "2"][..],
            "--method mesh are sphere-only",
        ),
        (
            "concentration",
            &["--level", "2"][..],
            "--level, --grading and --cap-flux set the 3D mesh of --method mesh",
        ),
        (
            "concentration",
            &["--grading", "3"][..],
            "--level, --grading and --cap-flux set the 3D mesh of --method mesh",
        ),
        (
            "velocity",
            &["--cap-flux", "rim"][..],
            "--cap-flux set the 3D mesh of --route eq3",
        ),
        (
            "concentration",
            &["--cap-flux", "meridian"][..],
            "--cap-flux set the 3D mesh of --method mesh",
        ),
        (
            "velocity",
            &["--route", "eq3", "--cap-flux", "exact"][..],
            "invalid value 'exact'",
        ),
        (
            "concentration",
            &["--method", "stl"][..],
            "invalid value 'stl'",
        ),
        (
            "velocity",
            &["--route", "eq3", "--grading", "9"][..],
            "invalid rim grading 9",
        ),
    ] {
        let o = bem(dir.path(), kind, "bad.csv", extra);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{extra:?}: {}", stderr(&o));
        assert!(!dir.path().join("bad.csv").exists());
    }
}

#[test]
fn a_level_beyond_the_memory_limit_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.csv"), VELOCITY).unwrap();
    let t0 = std::time::Instant::now();
    for (kind, method) in [("velocity", "--route"), ("concentration", "--method")] {
        let value = if kind == "velocity" { "eq3" } else { "mesh" };
        let o = bem(
            dir.path(),
            kind,
            "out.csv",
            &[method, value, "--level", "5"],
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(e.contains("--max-memory") && e.contains("8.000 GB"), "{e}");
    }
    assert!(t0.elapsed().as_secs_f64() < 30.0);
    assert!(!dir.path().join("out.csv").exists());
    // The limit is the user's: a level-1 run under a tiny limit is refused too, and passes above it.
    let level1 = ["--route", "eq3", "--level", "1", "--max-memory"];
    let o = bem(
        dir.path(),
        "velocity",
        "out.csv",
        &[&level1[..], &["1e-4"]].concat(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = bem(
        dir.path(),
        "velocity",
        "out.csv",
        &[&level1[..], &["1"]].concat(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Never overwritten without --force.
    let o = bem(
        dir.path(),
        "velocity",
        "out.csv",
        &[&level1[..], &["1"]].concat(),
    );
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
}

#[test]
fn bad_rows_are_reported_by_line_and_the_good_ones_written() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("in.csv"),
        "chi,beta,alpha,u0,r,theta\n0,0,1,1,2,0.9\n0,0,1,1,nan,0\n0,0,1,1,0.9,0\n0,x,1,1,2,0\n",
    )
    .unwrap();
    let o = bem(
        dir.path(),
        "velocity",
        "out.csv",
        &["--route", "eq3", "--level", "1"],
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    let text = std::fs::read_to_string(dir.path().join("out.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2, "{text}");
    assert!(lines[1].starts_with("0e0,0e0,1e0,1e0,2e0,9e-1,"), "{text}");
    // Parse errors first, then the rows that failed, each by its line.
    let reported: Vec<&str> = e.lines().map(|l| &l[..7]).collect();
    assert_eq!(
        reported,
        ["line 5:", "line 3:", "line 4:", "3 row(s"],
        "{e}"
    );
}

/// `chi,alpha,r,theta,theta_s,phi_s` rows at random off-axis configurations: R/a = 1.2 with points 0.01
/// either side of the rim, and a random R/a in [1.2, 6] with a random point and the poles.
fn off_axis_rows() -> Vec<[f64; 6]> {
    use rand::{Rng, SeedableRng};
    use std::f64::consts::PI;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2400);
    let mut rows = Vec::new();
    for case in 0..2 {
        let chi = -0.8 + 1.6 * rng.random::<f64>();
        let alpha = -2.0 + 4.0 * rng.random::<f64>();
        let r = if case == 0 {
            1.2
        } else {
            1.2 * 5f64.powf(rng.random::<f64>())
        };
        let theta = 0.2 + (PI - 0.4) * rng.random::<f64>();
        let rim = (-chi).acos();
        let points = if case == 0 {
            vec![rim - 0.01, rim + 0.01]
        } else {
            vec![PI * rng.random::<f64>(), 0.0, PI]
        };
        for theta_s in points {
            rows.push([
                chi,
                alpha,
                r,
                theta,
                theta_s,
                2.0 * PI * rng.random::<f64>(),
            ]);
        }
    }
    rows
}

/// The series' surface concentration (SI Eq. A9, closed forms: below 1e-13 of |C|).
fn series_surface_c([chi, alpha, r, theta, theta_s, phi_s]: [f64; 6]) -> f64 {
    janus_series::concentration::surface_field(
        janus_series::JanusBalance::new(chi).unwrap(),
        janus_core::Singularity { alpha, r, theta },
        theta_s,
        phi_s,
        janus_series::Truncation::default(),
    )
    .unwrap()
    .c
    .value
}

/// The data lines of a CSV, split into cells.
fn cells(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn concentration_by_default_matches_the_series_off_the_axis() {
    let dir = tempfile::tempdir().unwrap();
    let rows = off_axis_rows();
    let mut input = String::from("chi,alpha,r,theta,theta_s,phi_s\n");
    for r in &rows {
        let line: Vec<String> = r.iter().map(|v| format!("{v:e}")).collect();
        input.push_str(&line.join(","));
        input.push('\n');
    }
    std::fs::write(dir.path().join("in.csv"), &input).unwrap();
    let o = bem(dir.path(), "concentration", "out.csv", &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("out.csv")).unwrap();
    assert!(text.starts_with("chi,alpha,r,theta,theta_s,phi_s,c,err_bound,dof,time_s,err_est\n"));
    let got = cells(&text);
    assert_eq!(got.len(), rows.len(), "{text}");
    for (c, row) in got.iter().zip(&rows) {
        let want = series_surface_c(*row);
        let value: f64 = c[6].parse().unwrap();
        let est: f64 = c[10].parse().unwrap();
        let err = (value - want).abs();
        println!(
            "{row:?}: C {want:.12} error {err:.1e} err_est {est:.1e} time {} s",
            c[9]
        );
        // 1e-10 relative: the mesh method's error (~1e-3 at level 1) and a wrong mode sum miss it.
        assert!(want.abs() > 1e-2, "{row:?}: C = {want} too small to test");
        assert!(err < 1e-10 * want.abs(), "{row:?}: {value} vs {want}");
        assert!(
            est >= err && est < 1e-7 * want.abs(),
            "{row:?}: err_est {est}"
        );
    }
    // `--method mesh` is the 3D mesh as before: Richardson err_est (empty at level 1), percent-level
    // error, and never overwrites the output without --force.
    let o = bem(
        dir.path(),
        "concentration",
        "out.csv",
        &["--method", "mesh"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let o = bem(
        dir.path(),
        "concentration",
        "mesh.csv",
        &["--method", "mesh", "--level", "1"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mesh = cells(&std::fs::read_to_string(dir.path().join("mesh.csv")).unwrap());
    for (c, row) in mesh.iter().zip(&rows) {
        let want = series_surface_c(*row);
        let value: f64 = c[6].parse().unwrap();
        assert!(
            (value - want).abs() < 5e-2 * want.abs(),
            "{row:?}: {value} vs {want}"
        );
        assert_eq!(c[10], "");
    }
}

#[test]
fn each_concentration_method_refuses_what_it_cannot_do() {
    let dir = tempfile::tempdir().unwrap();
    // The default method: an exterior point against the series, a NaN and a point inside the particle
    // reported by line, the good rows written.
    std::fs::write(
        dir.path().join("in.csv"),
        "chi,alpha,r,theta,theta_s,phi_s,r_p\n0.2,1,2,0.9,0.5,0.3,1.5\n0.2,1,NaN,0.9,0.5,0.3,1\n\
         0.2,1,2,0.9,0.5,0.3,1\n0.2,1,2,0.9,0.5,0.3,0.8\n",
    )
    .unwrap();
    let o = bem(dir.path(), "concentration", "out.csv", &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("line 3") && e.contains("r = NaN"), "{e}");
    assert!(
        e.contains("line 5") && e.contains("outside the particle"),
        "{e}"
    );
    let text = std::fs::read_to_string(dir.path().join("out.csv")).unwrap();
    let got = cells(&text);
    assert_eq!(got.len(), 2, "{text}");
    let want = janus_series::concentration::concentration(
        janus_series::JanusBalance::new(0.2).unwrap(),
        janus_core::Singularity {
            alpha: 1.0,
            r: 2.0,
            theta: 0.9,
        },
        janus_series::FieldPoint {
            r_p: 1.5,
            theta_s: 0.5,
            phi_s: 0.3,
        },
        janus_series::Truncation::default(),
    )
    .unwrap()
    .value;
    let c: f64 = got[0][7].parse().unwrap();
    assert!((c - want).abs() < 1e-10 * want.abs(), "{c} vs {want}");
    // The mesh method takes the same rows (sphere only).
    let o = bem(
        dir.path(),
        "concentration",
        "mesh.csv",
        &["--method", "mesh", "--level", "1"],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("mesh.csv")).unwrap();
    assert_eq!(cells(&text).len(), 2, "{text}");
    // The spheroid by the default method; a singularity inside it is a row error naming r.
    std::fs::write(
        dir.path().join("in.csv"),
        "chi,alpha,r,theta,theta_s,phi_s\n0.2,1,2.5,0.9,0.5,0.3\n0.2,1,1.5,0,0.5,0.3\n",
    )
    .unwrap();
    let o = bem(
        dir.path(),
        "concentration",
        "spheroid.csv",
        &["--shape", "spheroid", "--aspect", "2"],
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("line 3") && e.contains("r = 1.5"), "{e}");
}
