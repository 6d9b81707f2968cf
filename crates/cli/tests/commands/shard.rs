//! `--shard K/N` and `janus merge`: for every sharded command, three shards merged equal the unsharded
//! run byte for byte (timing fields masked where the outputs have them); a bad `--shard`, a missing or
//! doubled shard, and shards of different inputs or settings are refused with the culprit named.

use std::path::Path;
use std::process::{Command, Output};

/// Run `janus args` in `dir`.
fn janus(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_janus"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Run `base` unsharded with `--out whole` (`whole_out`), then as shards 1..=3 with `--out part-K`,
/// then `janus merge part-3 part-1 part-2 --out merged`; the exit statuses of the unsharded run and of
/// the merge, which must agree.
fn run_sharded(dir: &Path, base: &[&str], whole_out: &str) -> (Option<i32>, Option<i32>) {
    let mut args = base.to_vec();
    args.extend(["--out", whole_out]);
    let whole = janus(dir, &args);
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let part = format!("part-{k}");
        let mut args = base.to_vec();
        args.extend(["--shard", &shard, "--out", &part]);
        let o = janus(dir, &args);
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "shard {shard}: {}",
            stderr(&o)
        );
        assert!(dir.join(&part).join("shard.json").is_file());
    }
    let merged = janus(
        dir,
        &["merge", "part-3", "part-1", "part-2", "--out", "merged"],
    );
    assert!(
        matches!(merged.status.code(), Some(0 | 1)),
        "{}",
        stderr(&merged)
    );
    (whole.status.code(), merged.status.code())
}

/// A CSV with the named columns emptied (the timing columns).
fn mask_csv(text: &str, columns: &[&str]) -> String {
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let masked: Vec<usize> = header
        .split(',')
        .enumerate()
        .filter(|(_, c)| columns.contains(c))
        .map(|(i, _)| i)
        .collect();
    assert_eq!(masked.len(), columns.len(), "{header}");
    let mut out = format!("{header}\n");
    for l in lines {
        let cells: Vec<&str> = l
            .split(',')
            .enumerate()
            .map(|(i, c)| if masked.contains(&i) { "T" } else { c })
            .collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// A pretty JSON text with the values of the named keys replaced (the timing fields).
fn mask_json(text: &str, keys: &[&str]) -> String {
    text.lines()
        .map(|l| {
            let key = l.trim_start().split(':').next().unwrap_or("");
            if keys.iter().any(|k| key == format!("\"{k}\"")) {
                format!("{key}: T")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn read(path: impl AsRef<Path>) -> String {
    std::fs::read_to_string(path).unwrap()
}

fn manifest(path: impl AsRef<Path>) -> serde_json::Value {
    serde_json::from_str(&read(path)).unwrap()
}

/// Rows of the batch inputs: valid ones, a blank line (not a row), a non-number and an invalid row
/// (failed rows write no line, so the shards' lines are not every N-th line of the output).
const VELOCITY_ROWS: &str = "chi,beta,alpha,u0,r,theta\n\
    0.3,-2,10,1,2.5,0.7\n\
    0,0,1,1,nan,0\n\
    \n\
    0.1,1,-3,1,3,0.2\n\
    0.2,1,-3,1,0.5,0.2\n\
    -0.4,2,5,-1,4,1.2\n\
    0.5,-1,2,1,6,2.5\n\
    0,3,1,1,1.2,3\n";

#[test]
fn series_velocity_shards_merge_to_the_unsharded_table() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("in.csv"), VELOCITY_ROWS).unwrap();
    let (whole, merged) = run_sharded(d, &["series", "velocity", "--cases", "in.csv"], "all.csv");
    // Two rows fail: the unsharded run and the merge both exit 1.
    assert_eq!((whole, merged), (Some(1), Some(1)));
    let all = read(d.join("all.csv"));
    assert_eq!(all.lines().count(), 1 + 5);
    assert_eq!(read(d.join("merged/velocity.csv")), all);
    // The rule: 7 data rows (the blank line is none); shard 1 of 3 has rows 0, 3, 6, of which row 3
    // (R = 0.5, inside the particle) failed.
    let m = manifest(d.join("part-1/shard.json"));
    assert_eq!(m["command"], "series velocity");
    assert_eq!(
        (m["shard"].as_u64(), m["shards"].as_u64()),
        (Some(1), Some(3))
    );
    assert_eq!(m["total_rows"], 7);
    assert_eq!(m["unwritten_rows"], serde_json::json!([3]));
    assert_eq!(m["failed_rows"], 1);
    assert_eq!(m["input"]["kind"], "file");
}

#[test]
fn series_concentration_shards_merge_to_the_unsharded_table() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("in.csv"),
        "chi,alpha,r,theta,theta_s,phi_s,r_p\n0,1,2,0.9,0.5,0.3,1\n0.3,1,2,0.9,0.5,0.3,1.5\n\
         0,2,3,0.9,2.5,0.3,1\n0.3,-1,4,0.2,0.5,1.3,2\n",
    )
    .unwrap();
    let (whole, merged) = run_sharded(
        d,
        &["series", "concentration", "--cases", "in.csv"],
        "all.csv",
    );
    assert_eq!((whole, merged), (Some(0), Some(0)));
    assert_eq!(
        read(d.join("merged/concentration.csv")),
        read(d.join("all.csv"))
    );
}

#[test]
fn bem_velocity_and_concentration_shards_merge_but_for_the_time_column() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A near-contact row (r < 1.5: its own refined mesh) and a failing row among rim-graded ones.
    std::fs::write(
        d.join("v.csv"),
        "chi,beta,alpha,u0,r,theta\n0,-2,10,1,2.5,0.9\n0.3,-2,10,1,1.3,0.7\n0,0,1,1,nan,0\n\
         0.3,1,-3,1,3,0.2\n0,1,5,-1,4,1.2\n",
    )
    .unwrap();
    let (whole, merged) = run_sharded(d, &["bem", "velocity", "--cases", "v.csv"], "all.csv");
    assert_eq!((whole, merged), (Some(1), Some(1)));
    let all = read(d.join("all.csv"));
    assert_eq!(all.lines().count(), 1 + 4);
    let got = read(d.join("merged/velocity.csv"));
    assert_eq!(mask_csv(&got, &["time_s"]), mask_csv(&all, &["time_s"]));
    // err_est is filled at level 2, so the masked comparison covers it.
    assert!(all
        .lines()
        .nth(1)
        .unwrap()
        .ends_with(|c: char| c.is_ascii_digit()));

    let c = d.join("c");
    std::fs::create_dir(&c).unwrap();
    std::fs::write(
        c.join("c.csv"),
        "chi,alpha,r,theta,theta_s,phi_s,r_p\n0,1,2,0.9,0.5,0.3,1\n0.3,1,2,0.9,0.5,0.3,1.5\n\
         0,2,1.3,0.9,0.5,0.3,1\n0.3,1,3,0.9,2.5,0.3,1\n",
    )
    .unwrap();
    let (whole, merged) = run_sharded(
        &c,
        &[
            "bem",
            "concentration",
            "--method",
            "mesh",
            "--level",
            "1",
            "--cases",
            "c.csv",
        ],
        "all.csv",
    );
    assert_eq!((whole, merged), (Some(0), Some(0)));
    let all = read(c.join("all.csv"));
    let got = read(c.join("merged/concentration.csv"));
    assert_eq!(mask_csv(&got, &["time_s"]), mask_csv(&all, &["time_s"]));
}

#[test]
fn validate_shards_merge_but_for_the_timing_fields() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // One BEM balance (chi = 0) to keep the three meshes few; one invalid case.
    std::fs::write(
        d.join("cases.csv"),
        "name,chi,beta,alpha,u0,r,theta\na,0,-2,10,1,4,0.7\nbad,1.5,-2,10,1,4,0.7\n\
         c,0,1,-5,1,3,pi/2\nd,0,-2,0,1,4,0.7\n",
    )
    .unwrap();
    let (whole, merged) = run_sharded(
        d,
        &[
            "validate",
            "--bem-method",
            "mesh",
            "--bem-level",
            "1",
            "--cases",
            "cases.csv",
        ],
        "all",
    );
    // The invalid case fails the run, and the merge.
    assert_eq!((whole, merged), (Some(1), Some(1)));
    let csv_timing = ["series_time_s", "ref_time_s", "bem_time_s"];
    let all = read(d.join("all/results.csv"));
    assert_eq!(all.lines().count(), 1 + 3);
    assert_eq!(
        mask_csv(&read(d.join("merged/results.csv")), &csv_timing),
        mask_csv(&all, &csv_timing)
    );
    let json_timing = ["series_time_s", "reference_time_s", "time_s", "wall_time_s"];
    let all = read(d.join("all/results.json"));
    let got = read(d.join("merged/results.json"));
    assert_eq!(mask_json(&got, &json_timing), mask_json(&all, &json_timing));
    // Every value but the timing ones is compared: the masks hide only those lines.
    let hidden = mask_json(&all, &json_timing)
        .lines()
        .filter(|l| l.ends_with(": T"))
        .count();
    assert_eq!(hidden, 3 * 3 + 1, "{all}");
    // The merged wall time is the shards' sum.
    let wall = |p: &Path| {
        let v: serde_json::Value = serde_json::from_str(&read(p)).unwrap();
        v["wall_time_s"].as_f64().unwrap()
    };
    let sum: f64 = (1..=3)
        .map(|k| wall(&d.join(format!("part-{k}/results.json"))))
        .sum();
    assert!((wall(&d.join("merged/results.json")) - sum).abs() <= 1e-12 * sum);
}

#[test]
fn validate_shards_the_embedded_matrices() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The last shard of as many as cases holds one case: the last of the matrix.
    for (flag, total, last) in [
        (None, 27, "theta-near-pi"),
        (Some("--full"), 540, "full-540"),
    ] {
        let shard = format!("{total}/{total}");
        let mut args = vec!["validate", "--no-bem", "--shard", &shard, "--out", "p"];
        args.extend(flag);
        let o = janus(d, &args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let m = manifest(d.join("p/shard.json"));
        assert_eq!(m["input"]["kind"], "matrix");
        assert_eq!(
            m["input"]["name"],
            if flag.is_some() { "full" } else { "default" }
        );
        assert_eq!(m["total_rows"], total);
        assert_eq!(m["unwritten_rows"], serde_json::json!([]));
        let csv = read(d.join("p/results.csv"));
        assert_eq!(csv.lines().count(), 2);
        assert!(
            csv.lines().nth(1).unwrap().starts_with(&format!("{last},")),
            "{csv}"
        );
        std::fs::remove_dir_all(d.join("p")).unwrap();
    }
}

#[test]
fn dynamics_diagram_shards_merge_to_the_same_csv_and_picture() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = [
        "dynamics", "diagram", "--n", "4", "--alpha", "-5", "5", "--beta", "-4", "4",
    ];
    let (whole, merged) = run_sharded(d, &base, "all");
    assert_eq!((whole, merged), (Some(0), Some(0)));
    for f in ["diagram.csv", "diagram.png", "diagram.svg"] {
        assert_eq!(
            std::fs::read(d.join("merged").join(f)).unwrap(),
            std::fs::read(d.join("all").join(f)).unwrap(),
            "{f}"
        );
    }
    // A shard writes no picture; 16 cells, shard 2 of 3 has cells 1, 4, 7, 10, 13: (alpha, beta)
    // = (alphas[i % 4], betas[i / 4]) on the grids -5..5 and -4..4.
    assert!(!d.join("part-2/diagram.png").exists());
    let cells: Vec<(f64, f64)> = read(d.join("part-2/diagram.csv"))
        .lines()
        .skip(1)
        .map(|l| {
            let mut c = l.split(',').map(|x| x.parse::<f64>().unwrap());
            (c.next().unwrap(), c.next().unwrap())
        })
        .collect();
    let grid = |lo: f64, hi: f64, k: usize| lo + (hi - lo) * k as f64 / 3.0;
    let want: Vec<(f64, f64)> = [1, 4, 7, 10, 13]
        .iter()
        .map(|&i| (grid(-5.0, 5.0, i % 4), grid(-4.0, 4.0, i / 4)))
        .collect();
    assert_eq!(cells.len(), want.len());
    for (c, w) in cells.iter().zip(&want) {
        assert!(
            (c.0 - w.0).abs() < 1e-12 && (c.1 - w.1).abs() < 1e-12,
            "{c:?} vs {w:?}"
        );
    }
    let m = manifest(d.join("part-2/shard.json"));
    assert_eq!(m["unwritten_rows"], serde_json::json!([]));
}

#[test]
fn a_bad_shard_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("in.csv"), VELOCITY_ROWS).unwrap();
    for (shard, why) in [
        ("0/3", "K must be in 1..=3, got 0"),
        ("4/3", "K must be in 1..=3, got 4"),
        ("1/0", "N must be at least 1, got 0"),
        ("x/3", "K must be a whole number, got `x`"),
        ("1/-2", "N must be a whole number, got `-2`"),
        ("3", "expected K/N"),
    ] {
        let o = janus(
            d,
            &[
                "series", "velocity", "--cases", "in.csv", "--out", "p", "--shard", shard,
            ],
        );
        assert_eq!(o.status.code(), Some(2), "{shard}");
        assert!(stderr(&o).contains(why), "{shard}: {}", stderr(&o));
        assert!(!d.join("p").exists(), "{shard}");
    }
    // A shard needs an output folder for its record.
    let o = janus(d, &["validate", "--no-bem", "--shard", "1/2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--out"), "{}", stderr(&o));
}

#[test]
fn merge_refuses_missing_doubled_and_mixed_shards() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("in.csv"), VELOCITY_ROWS).unwrap();
    let other = VELOCITY_ROWS.replace("0.3,-2,10", "0.3,-2,11");
    std::fs::write(d.join("other.csv"), other).unwrap();
    let shard = |cases: &str, k: usize, out: &str, extra: &[&str]| {
        let s = format!("{k}/3");
        let mut args = vec![
            "series", "velocity", "--cases", cases, "--shard", &s, "--out", out,
        ];
        args.extend(extra);
        assert!(janus(d, &args).status.code().is_some());
    };
    for k in 1..=3 {
        shard("in.csv", k, &format!("p{k}"), &[]);
    }
    shard("other.csv", 3, "q3", &[]);
    shard("in.csv", 3, "t3", &["--terms", "40"]);
    let refused = |parts: &[&str], why: &str| {
        let mut args = vec!["merge"];
        args.extend(parts);
        args.extend(["--out", "m"]);
        let o = janus(d, &args);
        assert_eq!(o.status.code(), Some(2), "{parts:?}");
        assert!(stderr(&o).contains(why), "{parts:?}: {}", stderr(&o));
        assert!(!d.join("m").exists(), "{parts:?}");
    };
    refused(&["p1", "p3"], "missing 1 of 3 shards: 2 (given: 1, 3)");
    refused(
        &["p1", "p2", "p3", "p2"],
        "shard 2/3 is given more than once: p2, p2",
    );
    refused(
        &["p1", "p2", "q3"],
        "q3 and p1 are not shards of the same run: input",
    );
    refused(&["p1", "p2", "t3"], "setting truncation `Terms(40)`");
    refused(&["p1", "p2", "in.csv"], "not a finished shard folder");
    // A shard of another command.
    let o = janus(
        d,
        &[
            "dynamics", "diagram", "--n", "2", "--shard", "3/3", "--out", "g3",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    refused(&["p1", "p2", "g3"], "command `dynamics diagram`");
    // The complete set merges once, and not over its own output without --force.
    assert_eq!(
        janus(d, &["merge", "p1", "p2", "p3", "--out", "m"])
            .status
            .code(),
        Some(1)
    );
    let again = janus(d, &["merge", "p1", "p2", "p3", "--out", "m"]);
    assert_eq!(again.status.code(), Some(2));
    assert!(stderr(&again).contains("--force"), "{}", stderr(&again));
    // A record whose rows break the rule is refused.
    let path = d.join("p1/shard.json");
    let text = read(&path);
    let bad = text.replace(
        "\"unwritten_rows\": [\n    3\n  ]",
        "\"unwritten_rows\": [\n    4\n  ]",
    );
    assert_ne!(bad, text);
    std::fs::write(&path, bad).unwrap();
    let o = janus(d, &["merge", "p1", "p2", "p3", "--out", "m2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("p1: the record lists the unwritten row 4"),
        "{}",
        stderr(&o)
    );
}

/// Rows of a batch input that all succeed (so a record lists no unwritten row, whatever N says).
const VALID_ROWS: &str = "chi,beta,alpha,u0,r,theta\n\
    0.3,-2,10,1,2.5,0.7\n\
    0.1,1,-3,1,3,0.2\n\
    -0.4,2,5,-1,4,1.2\n\
    0.5,-1,2,1,6,2.5\n\
    0,3,1,1,1.2,3\n";

/// Shards 1..=n of `series velocity --cases in.csv` in `d/p1..pn`.
fn velocity_shards(d: &Path, n: usize) {
    for k in 1..=n {
        let s = format!("{k}/{n}");
        let out = format!("p{k}");
        let o = janus(
            d,
            &[
                "series", "velocity", "--cases", "in.csv", "--shard", &s, "--out", &out,
            ],
        );
        assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    }
}

/// `janus merge parts --out out` in `d`, which must be refused (status 2, nothing at `out`) with a
/// message containing `why`.
fn merge_refused(d: &Path, parts: &[&str], out: &str, why: &str) {
    let mut args = vec!["merge"];
    args.extend(parts);
    args.extend(["--out", out]);
    let o = janus(d, &args);
    assert_eq!(o.status.code(), Some(2), "{parts:?}: {}", stderr(&o));
    assert!(stderr(&o).contains(why), "{parts:?}: {}", stderr(&o));
    assert!(!d.join(out).exists(), "{parts:?}");
}

#[test]
fn merge_refuses_a_truncated_or_edited_shard() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("in.csv"), VALID_ROWS).unwrap();
    velocity_shards(d, 2);
    let path = d.join("p2/velocity.csv");
    let whole = std::fs::read(&path).unwrap();
    // The last 30 bytes cut: the last row keeps 9 of its 11 cells.
    std::fs::write(&path, &whole[..whole.len() - 30]).unwrap();
    let cut = format!(
        "p2/velocity.csv has {} bytes, its shard.json says {}",
        whole.len() - 30,
        whole.len()
    );
    merge_refused(d, &["p1", "p2"], "m", &cut);
    // A value edited in place (same length): a digit of the last row's first velocity.
    let text = String::from_utf8(whole.clone()).unwrap();
    let last = text.trim_end().rsplit('\n').next().unwrap();
    let at = text.len() - 1 - last.len() + last.find(|c: char| c.is_ascii_digit()).unwrap();
    let mut edited = whole.clone();
    edited[at] = if edited[at] == b'1' { b'2' } else { b'1' };
    std::fs::write(&path, &edited).unwrap();
    merge_refused(d, &["p1", "p2"], "m", "p2/velocity.csv: its SHA-256 is");
    std::fs::write(&path, &whole).unwrap();
    let o = janus(d, &["merge", "p1", "p2", "--out", "m"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn merge_refuses_a_file_name_outside_the_shard_folder() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let s = d.join("s");
    std::fs::create_dir_all(s.join("o")).unwrap();
    // Four rows: each of two shards writes two, so that one file fits both records.
    let four: String = VALID_ROWS
        .lines()
        .take(5)
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(s.join("in.csv"), four).unwrap();
    velocity_shards(&s, 2);
    // Every record names `../escaped.csv`, which exists beside the shard folders with the rows a
    // record lists: without the check the merge reads it from outside each shard and writes
    // `o/m/../escaped.csv`, outside --out.
    for name in [
        "../escaped.csv",
        "/tmp/escaped.csv",
        "..",
        "",
        "sub/velocity.csv",
    ] {
        for k in 1..=2 {
            let path = s.join(format!("p{k}/shard.json"));
            let text = read(&path).replace("\"velocity.csv\"", &format!("{name:?}"));
            std::fs::write(path, text).unwrap();
            std::fs::copy(s.join(format!("p{k}/velocity.csv")), s.join("escaped.csv")).unwrap();
        }
        merge_refused(
            &s,
            &["p1", "p2"],
            "o/m",
            &format!("the file name {name:?} is not a plain name inside the shard folder"),
        );
        assert!(!s.join("o/escaped.csv").exists());
        for k in 1..=2 {
            let path = s.join(format!("p{k}/shard.json"));
            let text = read(&path).replace(&format!("{name:?}"), "\"velocity.csv\"");
            std::fs::write(path, text).unwrap();
        }
    }
}

#[test]
fn merge_bounds_n_by_the_shards_given() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("in.csv"), VALID_ROWS).unwrap();
    velocity_shards(d, 3);
    let mut before = "3".to_string();
    for n in [100_000u64, 100_000_000, u64::MAX] {
        for k in 1..=3 {
            let path = d.join(format!("p{k}/shard.json"));
            let text = read(&path).replace(
                &format!("\"shards\": {before},"),
                &format!("\"shards\": {n},"),
            );
            std::fs::write(path, text).unwrap();
        }
        before = n.to_string();
        let t0 = std::time::Instant::now();
        let o = janus(d, &["merge", "p1", "p2", "p3", "--out", "m"]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        let want = format!(
            "missing {} of {n} shards: 4, 5, 6, 7, 8 and {} more (given: 1, 2, 3)",
            n - 3,
            n - 8
        );
        assert!(e.contains(&want), "{n}: {}", &e[..e.len().min(500)]);
        assert!(e.len() < 400, "{n}: a message of {} bytes", e.len());
        assert!(t0.elapsed().as_secs_f64() < 30.0);
        assert!(!d.join("m").exists());
    }
}

/// What the random test damages in a shard set.
#[derive(Debug, Clone, Copy)]
enum Damage {
    /// An output file cut at a random byte.
    Truncate,
    /// The record cut at a random byte before its closing brace.
    TruncateRecord,
    /// One digit of an output file changed (a cell of a CSV row, a value of a JSON document).
    Edit,
    /// A shard left out.
    Drop,
    /// A shard given twice (a copy of its folder).
    Duplicate,
}

/// Copy the folder `from` to `to` (flat: a shard folder has no subfolders).
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

#[test]
fn merge_refuses_random_damage_and_merges_the_intact_set_unchanged() {
    use rand::seq::SliceRandom;
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed_2022);
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("in.csv"), VELOCITY_ROWS).unwrap();
    std::fs::write(
        d.join("cases.csv"),
        "name,chi,beta,alpha,u0,r,theta\na,0,-2,10,1,4,0.7\nbad,1.5,-2,10,1,4,0.7\n\
         c,0.3,1,-5,1,3,pi/2\nd,0,-2,0,1,4,0.7\ne,-0.2,1,3,1,2,0.3\n",
    )
    .unwrap();
    // (the command, N, its unsharded --out, the files of a shard)
    let velocity: Vec<&str> = vec!["series", "velocity", "--cases", "in.csv"];
    let validate: Vec<&str> = vec!["validate", "--no-bem", "--cases", "cases.csv"];
    let sets = [
        (velocity.clone(), 2, "all.csv", vec!["velocity.csv"]),
        (velocity, 4, "all.csv", vec!["velocity.csv"]),
        (validate, 3, "all", vec!["results.csv", "results.json"]),
    ];
    for (set, (base, n, whole_out, files)) in sets.iter().enumerate() {
        let root = d.join(format!("set{set}"));
        std::fs::create_dir(&root).unwrap();
        for f in ["in.csv", "cases.csv"] {
            std::fs::copy(d.join(f), root.join(f)).unwrap();
        }
        let mut args = base.clone();
        args.extend(["--out", whole_out]);
        let whole = janus(&root, &args);
        assert!(
            matches!(whole.status.code(), Some(0 | 1)),
            "{}",
            stderr(&whole)
        );
        for k in 1..=*n {
            let shard = format!("{k}/{n}");
            let part = format!("pristine/p{k}");
            let mut args = base.clone();
            args.extend(["--shard", &shard, "--out", &part]);
            let o = janus(&root, &args);
            assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
        }
        for trial in 0..20 {
            let damage = [
                Damage::Truncate,
                Damage::TruncateRecord,
                Damage::Edit,
                Damage::Drop,
                Damage::Duplicate,
            ][trial % 5];
            let t = root.join(format!("t{trial}"));
            let mut parts: Vec<String> = (1..=*n).map(|k| format!("p{k}")).collect();
            for p in &parts {
                copy_dir(&root.join("pristine").join(p), &t.join(p));
            }
            // The digits after a file's header line (cells of data rows, JSON values).
            let digits = |bytes: &[u8]| -> Vec<usize> {
                let start = bytes.iter().position(|&b| b == b'\n').unwrap();
                (start..bytes.len())
                    .filter(|&i| bytes[i].is_ascii_digit())
                    .collect()
            };
            // A shard and file to damage (to edit: one with data rows).
            let (k, file, bytes) = loop {
                let k = rng.random_range(1..=*n);
                let file = match damage {
                    Damage::TruncateRecord => "shard.json",
                    _ => files[rng.random_range(0..files.len())],
                };
                let bytes = std::fs::read(t.join(format!("p{k}/{file}"))).unwrap();
                if !matches!(damage, Damage::Edit) || !digits(&bytes).is_empty() {
                    break (k, file, bytes);
                }
            };
            let path = t.join(format!("p{k}/{file}"));
            let why = match damage {
                Damage::Truncate => {
                    let cut = rng.random_range(0..bytes.len());
                    std::fs::write(&path, &bytes[..cut]).unwrap();
                    format!(
                        "p{k}/{file} has {cut} bytes, its shard.json says {}",
                        bytes.len()
                    )
                }
                Damage::TruncateRecord => {
                    // The record ends in "}\n": any cut below its last byte loses the brace.
                    let cut = rng.random_range(0..bytes.len() - 1);
                    std::fs::write(&path, &bytes[..cut]).unwrap();
                    format!("p{k}/shard.json is not a shard record")
                }
                Damage::Edit => {
                    let digits = digits(&bytes);
                    let mut edited = bytes.clone();
                    let at = digits[rng.random_range(0..digits.len())];
                    edited[at] = b'0' + (edited[at] - b'0' + rng.random_range(1..10)) % 10;
                    std::fs::write(&path, &edited).unwrap();
                    format!("p{k}/{file}: its SHA-256 is")
                }
                Damage::Drop => {
                    parts.retain(|p| *p != format!("p{k}"));
                    format!("missing 1 of {n} shards: {k} (given: ")
                }
                Damage::Duplicate => {
                    copy_dir(&t.join(format!("p{k}")), &t.join("again"));
                    parts.push("again".into());
                    format!("shard {k}/{n} is given more than once: ")
                }
            };
            parts.shuffle(&mut rng);
            let parts: Vec<&str> = parts.iter().map(String::as_str).collect();
            merge_refused(&t, &parts, "m", &why);
        }
        // The intact set, in a random order, merges to the unsharded outputs.
        let mut parts: Vec<String> = (1..=*n).map(|k| format!("pristine/p{k}")).collect();
        parts.shuffle(&mut rng);
        let mut args = vec!["merge"];
        args.extend(parts.iter().map(String::as_str));
        args.extend(["--out", "merged"]);
        let merged = janus(&root, &args);
        assert_eq!(
            merged.status.code(),
            whole.status.code(),
            "{}",
            stderr(&merged)
        );
        if files.len() == 1 {
            assert_eq!(
                std::fs::read(root.join("merged").join(files[0])).unwrap(),
                std::fs::read(root.join(whole_out)).unwrap()
            );
        } else {
            let csv_timing = ["series_time_s", "ref_time_s", "bem_time_s"];
            assert_eq!(
                mask_csv(&read(root.join("merged/results.csv")), &csv_timing),
                mask_csv(&read(root.join("all/results.csv")), &csv_timing)
            );
            let json_timing = ["series_time_s", "reference_time_s", "time_s", "wall_time_s"];
            assert_eq!(
                mask_json(&read(root.join("merged/results.json")), &json_timing),
                mask_json(&read(root.join("all/results.json")), &json_timing)
            );
        }
    }
}
