//! The table-only studies write their markdown into `--out` (smoke runs of the cheap ones).

use std::process::Command;

fn janus(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_janus"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn table_studies_write_their_markdown_and_never_overwrite() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (args, file, first_line) in [
        (
            vec!["study", "mesh-table", "--max-level", "1"],
            "mesh_table.md",
            "### Icosahedron sphere: area and volume error (exact 4 pi, 4 pi / 3)",
        ),
        (
            vec!["study", "series-tables", "--quick"],
            "series_tables.md",
            "## Speed against achieved error: one (U_R, U_phi, Omega_z) triple",
        ),
    ] {
        let run = |extra: &[&str]| {
            let mut a = args.clone();
            a.extend(["--out", out]);
            a.extend(extra);
            janus(&a)
        };
        let o = run(&[]);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let md = std::fs::read_to_string(dir.path().join(file)).unwrap();
        assert_eq!(md.lines().nth(1), Some(first_line), "{md}");
        assert!(md.contains("|---|"), "{md}");
        // An existing file is kept unless --force.
        assert!(!run(&[]).status.success(), "{args:?} overwrote");
        assert!(run(&["--force"]).status.success());
    }
}

#[test]
fn bem_convergence_studies_write_their_markdown_on_the_coarsest_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (args, file, line, text) in [
        (
            vec!["study", "laplace-convergence", "--quick"],
            "laplace_convergence.md",
            1,
            "### Point source alpha = 1 at R/a = 2 (Theta = 0.3 pi) outside an impermeable sphere: curved P2, exact sphere geometry",
        ),
        (
            vec!["study", "stokes-convergence", "--quick"],
            "stokes_convergence.md",
            2,
            "### Rigid sphere (a = 1, mu = 1), P2 interpolant: drag 6 pi, traction -3/2 U, torque 8 pi",
        ),
        (
            vec!["study", "spheroid", "--quick"],
            "spheroid.md",
            1,
            "### Self-propulsion (alpha = 0): BEM against the separable reference",
        ),
        (
            vec![
                "study",
                "janus-stokes-target",
                "--laplace-level",
                "1",
                "--stokes-level",
                "1",
            ],
            "janus_stokes_target.md",
            3,
            "| beta | alpha | Theta/pi | u_r | u_phi | omega_z | err Stokes route | err Eq. 3 (same C) | per config s |",
        ),
    ] {
        let mut a = args.clone();
        a.extend(["--out", out]);
        let o = janus(&a);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let md = std::fs::read_to_string(dir.path().join(file)).unwrap();
        assert_eq!(md.lines().nth(line), Some(text), "{md}");
        assert!(md.contains("|---|"), "{md}");
    }
}

/// The batch benchmark at a small size: every random-box row converges at the default tolerance (the
/// contract the benchmark times at 10^6 rows), and the scratch output is removed.
#[test]
fn series_batch_rows_all_converge() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = janus(&[
        "study",
        "series-batch",
        "--rows",
        "20000",
        "--seed",
        "3",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(dir.path().join("series_batch.md")).unwrap();
    let row = md
        .lines()
        .find(|l| l.starts_with("| 20000 |"))
        .unwrap_or_else(|| panic!("no result row in\n{md}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    assert_eq!(cells[3], "0", "failed rows: {row}");
    assert!(!dir.path().join(".series_batch_output.csv").exists());
    let o = janus(&["study", "series-batch", "--rows", "0", "--out", out]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn study_all_quick_writes_each_study_into_its_folder() {
    // The cheap studies through `all` (the whole `all --quick` takes minutes: docs/README.md).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("all");
    let only = "truncation,mesh-table,series-tables,laplace-convergence,series-batch,free-rim-grading,refine-spot-checks,concentration-lines,mesh-box";
    let args = ["study", "all", "--quick", "--only", only, "--out"];
    let o = janus(&[&args[..], &[out.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for (study, files) in [
        (
            "truncation",
            &[
                "truncation.csv",
                "truncation.md",
                "truncation.png",
                "truncation.svg",
            ][..],
        ),
        ("mesh-table", &["mesh_table.md"]),
        ("series-tables", &["series_tables.md"]),
        ("laplace-convergence", &["laplace_convergence.md"]),
        ("series-batch", &["series_batch.md"]),
        ("free-rim-grading", &["free_rim_grading.md"]),
        ("refine-spot-checks", &["refine_spot_checks.md"]),
        ("concentration-lines", &["concentration_lines.md"]),
        ("mesh-box", &["mesh_box.csv", "mesh_box.md"]),
    ] {
        for f in files {
            let bytes = std::fs::read(out.join(study).join(f)).unwrap();
            assert!(!bytes.is_empty(), "{study}/{f} is empty");
            if f.ends_with(".md") {
                let md = String::from_utf8(bytes).unwrap();
                assert!(md.contains("|---|"), "{study}/{f} has no table: {md}");
            }
        }
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("study {study}: ")), "{err}");
    }
    // Only the studies asked for; the scratch file of series-batch never stays.
    assert!(!out.join("speed").exists());
    assert!(!out.join("series-batch/.series_batch_output.csv").exists());
    // A second run refuses the existing files unless --force (one cheap study suffices).
    let again = ["study", "all", "--quick", "--only", "mesh-table", "--out"];
    let again = [&again[..], &[out.to_str().unwrap()]].concat();
    assert!(!janus(&again).status.success());
    assert!(janus(&[&again[..], &["--force"]].concat()).status.success());
}

#[test]
fn study_arguments_are_checked_before_computing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (args, says) in [
        (
            vec!["study", "all", "--only", "truncation,nope"],
            "no study `nope`",
        ),
        (
            vec!["study", "spheroid-states", "--cases", "fig9"],
            "unknown case `fig9`",
        ),
        (
            vec!["study", "spheroid-states", "--aspects", "1,2,1"],
            "must be distinct",
        ),
        (
            vec!["study", "spheroid-states", "--max-seconds", "10"],
            "spheroid states",
        ),
    ] {
        let o = janus(&[&args[..], &["--out", out]].concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} ran");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
