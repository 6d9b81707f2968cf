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
