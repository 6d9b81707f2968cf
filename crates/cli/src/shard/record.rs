//! The shard record `shard.json`: what a `--shard K/N` run computed and wrote, so that `janus merge`
//! can check a set of shards before joining them.
//!
//! Format version [`RECORD_VERSION`] (the field `record_version`): the command, the `janus` version
//! that ran it, K and N, the sharding rule, the rows of the whole input, the input (an embedded
//! matrix by name, a file by the SHA-256 of its bytes), the settings that change the outputs, each
//! output file as `{name, bytes, sha256}` (its size and the SHA-256 of its bytes, hexadecimal), the
//! shard's rows that wrote no line, the failed-row count, the exit status, the thread count and
//! (validate) the verdict counts. A record without `record_version`, or of another version, is
//! refused with the versions named: it lacks what the merge verifies.
//!
//! A file name in a record must be a plain name inside the shard folder: not empty, no `/` or `\`,
//! not `.` or `..`, no NUL, not the record's own name, and not named twice.
//!
//! Tested by: the unit tests below (plain names, the version probe, SHA-256 test vectors, the row
//! count), `crates/cli/tests/commands/shard.rs`.

use crate::args::Shard;
use crate::output::OutputFile;
use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::Path;

/// The record's file name in a shard folder.
pub const RECORD_FILE: &str = "shard.json";

/// The record format this build writes and reads.
pub const RECORD_VERSION: u32 = 2;

/// The largest record read (a record holds one number per unwritten row: 256 MiB is some 25 million).
const MAX_RECORD_BYTES: u64 = 256 << 20;

/// The sharding rule, as recorded.
const RULE: &str = "row i (0-based, input order) is in shard K of N when i % N == K - 1";

/// The SHA-256 of `bytes`, 64 lowercase hexadecimal digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// What a shard ran on: an embedded matrix or a file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Input {
    /// `matrix` or `file`.
    pub kind: String,
    /// The matrix name, or the file's path as given (not compared: shards may run elsewhere).
    pub name: String,
    /// SHA-256 of the file's bytes, hexadecimal (files only).
    pub sha256: Option<String>,
}

impl Input {
    /// The embedded matrix `name`.
    pub fn matrix(name: &str) -> Self {
        Self {
            kind: "matrix".into(),
            name: name.into(),
            sha256: None,
        }
    }

    /// The file `path` with content `bytes`.
    pub fn file(path: &Path, bytes: &[u8]) -> Self {
        Self {
            kind: "file".into(),
            name: path.display().to_string(),
            sha256: Some(sha256_hex(bytes)),
        }
    }

    /// Whether two shards ran on the same input (the path does not count for files).
    pub fn same(&self, other: &Self) -> bool {
        self.kind == other.kind
            && match self.kind.as_str() {
                "file" => self.sha256 == other.sha256,
                _ => self.name == other.name,
            }
    }
}

impl std::fmt::Display for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.sha256 {
            Some(h) => write!(f, "file {} (sha256 {h})", self.name),
            None => write!(f, "{} {}", self.kind, self.name),
        }
    }
}

/// One output file of a shard, as recorded.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RecordedFile {
    /// The file name inside the shard folder (a plain name).
    pub name: String,
    /// Its size in bytes.
    pub bytes: u64,
    /// SHA-256 of its bytes, hexadecimal.
    pub sha256: String,
}

impl RecordedFile {
    /// The record of the file `name` with content `bytes`.
    pub fn of(name: &str, bytes: &[u8]) -> Self {
        Self {
            name: name.into(),
            bytes: bytes.len() as u64,
            sha256: sha256_hex(bytes),
        }
    }
}

/// What a sharded run is, known before it computes: the command, its input and settings, the rows.
#[derive(Debug, Clone)]
pub struct ShardRun {
    /// The shard.
    pub shard: Shard,
    /// The command, e.g. `series velocity`.
    pub command: &'static str,
    /// What it runs on.
    pub input: Input,
    /// The settings that change the outputs, as text (floats in Rust's round-trip form).
    pub settings: BTreeMap<String, String>,
    /// Rows of the whole input.
    pub total_rows: usize,
}

/// Settings as the record's map.
pub fn settings<const N: usize>(pairs: [(&str, String); N]) -> BTreeMap<String, String> {
    pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

/// The record of one finished shard (`shard.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// The record format, [`RECORD_VERSION`].
    pub record_version: u32,
    /// The command, e.g. `validate`.
    pub command: String,
    /// The `janus` version that ran it.
    pub version: String,
    /// K.
    pub shard: usize,
    /// N.
    pub shards: usize,
    /// The sharding rule (for the reader).
    pub rule: String,
    /// Rows of the whole input.
    pub total_rows: usize,
    /// What the shard ran on.
    pub input: Input,
    /// The settings that change the outputs.
    pub settings: BTreeMap<String, String>,
    /// The output files in the folder, merged one by one.
    pub files: Vec<RecordedFile>,
    /// The shard's rows (0-based, over the whole input) that wrote no line or element (they failed);
    /// the output files hold every other row of the shard, one line or element each, in order.
    pub unwritten_rows: Vec<usize>,
    /// The shard's rows that failed (reported by the shard, not in the outputs).
    pub failed_rows: usize,
    /// The shard's exit status (0 or 1).
    pub exit_status: u8,
    /// The worker threads it ran with (the BEM's dense solves sum in parallel, so their last digits
    /// depend on it).
    pub threads: usize,
    /// `validate` only: agree, disagree, unresolved, invalid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub counts: Option<[usize; 4]>,
}

impl ShardRun {
    /// The record of this run, done: its `files` (name and the bytes written), the rows they hold
    /// (`written`, increasing), the number of `failed` rows and whether it passed.
    pub fn record(
        &self,
        files: &[(&str, &[u8])],
        written: &[usize],
        failed: usize,
        ok: bool,
    ) -> ShardRecord {
        let mut written = written.iter().peekable();
        let unwritten = self
            .shard
            .rows(self.total_rows)
            .filter(|i| written.next_if_eq(&i).is_none())
            .collect();
        ShardRecord {
            record_version: RECORD_VERSION,
            command: self.command.into(),
            version: env!("CARGO_PKG_VERSION").into(),
            shard: self.shard.k,
            shards: self.shard.n,
            rule: RULE.into(),
            total_rows: self.total_rows,
            input: self.input.clone(),
            settings: self.settings.clone(),
            files: files
                .iter()
                .map(|(name, bytes)| RecordedFile::of(name, bytes))
                .collect(),
            unwritten_rows: unwritten,
            failed_rows: failed,
            exit_status: u8::from(!ok),
            threads: rayon::current_num_threads(),
            counts: None,
        }
    }
}

/// Why `name` is not a plain file name inside a folder, if it is not.
pub fn plain_name_problem(name: &str) -> Option<&'static str> {
    if name.is_empty() {
        Some("it is empty")
    } else if name.contains(['/', '\\']) {
        Some("it contains a path separator")
    } else if name == "." || name == ".." {
        Some("it names a folder")
    } else if name.contains('\0') {
        Some("it contains a NUL byte")
    } else if Path::new(name).is_absolute() {
        Some("it is an absolute path")
    } else {
        None
    }
}

/// The bytes of the regular file `path`, refused when it is not a regular file or when its size is
/// not `expected` (if given) or above `limit` (before reading).
pub fn read_regular(path: &Path, expected: Option<u64>, limit: u64) -> Result<Vec<u8>> {
    let meta =
        std::fs::metadata(path).with_context(|| format!("cannot read {}", path.display()))?;
    if !meta.is_file() {
        bail!("{} is not a regular file", path.display());
    }
    match expected {
        Some(want) if meta.len() != want => bail!(
            "{} has {} bytes, its {RECORD_FILE} says {want}",
            path.display(),
            meta.len()
        ),
        _ if meta.len() > limit => bail!(
            "{} has {} bytes, above the {limit} bytes read",
            path.display(),
            meta.len()
        ),
        _ => {}
    }
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    if let Some(want) = expected.filter(|&w| w != bytes.len() as u64) {
        bail!(
            "{} has {} bytes, its {RECORD_FILE} says {want}",
            path.display(),
            bytes.len()
        );
    }
    Ok(bytes)
}

/// The field that tells a record's format, read before the rest.
#[derive(Deserialize)]
struct VersionProbe {
    record_version: Option<u32>,
}

impl ShardRecord {
    /// Write the record (pretty JSON).
    pub fn write(&self, file: &OutputFile) -> Result<()> {
        file.write(format!("{}\n", serde_json::to_string_pretty(self)?).as_bytes())
    }

    /// Read the record of the shard folder `dir`, checked on its own: its format version, K in
    /// 1..=N, plain and distinct file names, unwritten rows that are rows of the shard in order.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(RECORD_FILE);
        let text = read_regular(&path, None, MAX_RECORD_BYTES)
            .with_context(|| format!("{} is not a finished shard folder", dir.display()))?;
        let not_a_record = || format!("{} is not a shard record", path.display());
        let probe: VersionProbe = serde_json::from_slice(&text).with_context(not_a_record)?;
        match probe.record_version {
            Some(RECORD_VERSION) => {}
            Some(v) => bail!(
                "{}: shard record version {v}; this janus reads version {RECORD_VERSION} (rerun \
                 the shard with this janus)",
                path.display()
            ),
            None => bail!(
                "{}: a shard record without `record_version` (format 1, without file sizes and \
                 hashes); this janus reads version {RECORD_VERSION} (rerun the shard with this \
                 janus)",
                path.display()
            ),
        }
        let record: Self = serde_json::from_slice(&text).with_context(not_a_record)?;
        record.check().with_context(|| dir.display().to_string())?;
        Ok(record)
    }

    /// The checks of [`ShardRecord::read`] after parsing.
    fn check(&self) -> Result<()> {
        let shard = self.shard_of()?;
        let mut seen = std::collections::BTreeSet::new();
        for f in &self.files {
            if let Some(why) = plain_name_problem(&f.name) {
                bail!(
                    "the file name {:?} is not a plain name inside the shard folder ({why})",
                    f.name
                );
            }
            if f.name == RECORD_FILE {
                bail!("the record lists itself ({RECORD_FILE}) as an output file");
            }
            if !seen.insert(f.name.as_str()) {
                bail!("the file {} is listed twice", f.name);
            }
        }
        let mut last = None;
        for &i in &self.unwritten_rows {
            if i >= self.total_rows || !shard.takes(i) || last.is_some_and(|l| l >= i) {
                bail!(
                    "the record lists the unwritten row {i}, not a row of shard {shard} of {} rows \
                     in order",
                    self.total_rows
                );
            }
            last = Some(i);
        }
        Ok(())
    }

    /// K of N, checked.
    pub fn shard_of(&self) -> Result<Shard> {
        Shard::new(self.shard, self.shards)
            .with_context(|| format!("the record's shard {}/{}", self.shard, self.shards))
    }

    /// The number of rows the files hold: the shard's rows of the whole input less the unwritten ones
    /// (counted, not listed: the rows may be many).
    pub fn rows_written(&self) -> usize {
        let k = self.shard.saturating_sub(1);
        let in_shard = if k < self.total_rows && self.shards > 0 {
            (self.total_rows - 1 - k) / self.shards + 1
        } else {
            0
        };
        in_shard.saturating_sub(self.unwritten_rows.len())
    }

    /// The rows the files hold, in order.
    pub fn written_rows(&self) -> impl Iterator<Item = usize> + '_ {
        let mut unwritten = self.unwritten_rows.iter().peekable();
        let k = self.shard.max(1);
        let n = self.shards.max(1);
        (k - 1..self.total_rows)
            .step_by(n)
            .filter(move |i| unwritten.next_if_eq(&i).is_none())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_names_and_the_others() {
        for ok in ["velocity.csv", "results.json", "a..b", ".hidden", "x y"] {
            assert_eq!(plain_name_problem(ok), None, "{ok}");
        }
        for (bad, why) in [
            ("", "it is empty"),
            ("../escaped.csv", "it contains a path separator"),
            ("sub/x.csv", "it contains a path separator"),
            ("/tmp/x.csv", "it contains a path separator"),
            ("..\\x.csv", "it contains a path separator"),
            ("..", "it names a folder"),
            (".", "it names a folder"),
            ("a\0b", "it contains a NUL byte"),
        ] {
            assert_eq!(plain_name_problem(bad), Some(why), "{bad:?}");
        }
    }

    #[test]
    fn sha256_of_the_published_test_vectors() {
        // FIPS 180-2 examples.
        assert_eq!(
            sha256_hex(b""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    fn record(k: usize, n: usize, total: usize, unwritten: Vec<usize>) -> ShardRecord {
        let run = ShardRun {
            shard: Shard::new(k, n).unwrap(),
            command: "series velocity",
            input: Input::matrix("m"),
            settings: BTreeMap::new(),
            total_rows: total,
        };
        let written: Vec<usize> = run
            .shard
            .rows(total)
            .filter(|i| !unwritten.contains(i))
            .collect();
        run.record(&[("velocity.csv", b"x\n")], &written, unwritten.len(), true)
    }

    #[test]
    fn the_written_row_count_is_the_listed_rows() {
        // Every K of N up to 6 over 0..20 rows, with and without an unwritten row: the count without
        // listing equals the listed rows' count, and the rows are the rule's.
        for n in 1..=6 {
            for k in 1..=n {
                for total in 0..20 {
                    let rows: Vec<usize> = (0..total).filter(|i| i % n == k - 1).collect();
                    let unwritten: Vec<usize> = rows.first().copied().into_iter().collect();
                    let r = record(k, n, total, unwritten.clone());
                    assert_eq!(r.unwritten_rows, unwritten);
                    let want: Vec<usize> = rows[unwritten.len()..].to_vec();
                    assert_eq!(
                        r.written_rows().collect::<Vec<_>>(),
                        want,
                        "{k}/{n} {total}"
                    );
                    assert_eq!(r.rows_written(), want.len(), "{k}/{n} {total}");
                    r.check().unwrap();
                }
            }
        }
        // The count of a huge input is arithmetic.
        let mut r = record(2, 3, 7, vec![]);
        r.total_rows = usize::MAX;
        assert_eq!(r.rows_written(), (usize::MAX - 2) / 3 + 1);
    }

    #[test]
    fn a_record_naming_an_escaping_or_doubled_file_is_refused() {
        let mut r = record(1, 2, 4, vec![]);
        r.files[0].name = "../escaped.csv".into();
        let e = r.check().unwrap_err().to_string();
        assert!(e.contains("\"../escaped.csv\" is not a plain name"), "{e}");
        let mut r = record(1, 2, 4, vec![]);
        r.files.push(r.files[0].clone());
        let e = r.check().unwrap_err().to_string();
        assert!(e.contains("velocity.csv is listed twice"), "{e}");
        let mut r = record(1, 2, 4, vec![]);
        r.files[0].name = RECORD_FILE.into();
        assert!(r.check().is_err());
    }

    #[test]
    fn a_record_of_another_version_is_refused_with_both_versions() {
        let dir = tempfile::tempdir().unwrap();
        let r = record(1, 1, 2, vec![]);
        let mut v = serde_json::to_value(&r).unwrap();
        v["record_version"] = serde_json::json!(1);
        std::fs::write(dir.path().join(RECORD_FILE), v.to_string()).unwrap();
        let e = ShardRecord::read(dir.path()).unwrap_err().to_string();
        assert!(e.contains("version 1; this janus reads version 2"), "{e}");
        v.as_object_mut().unwrap().remove("record_version");
        std::fs::write(dir.path().join(RECORD_FILE), v.to_string()).unwrap();
        let e = ShardRecord::read(dir.path()).unwrap_err().to_string();
        assert!(e.contains("without `record_version`"), "{e}");
        std::fs::write(
            dir.path().join(RECORD_FILE),
            serde_json::to_string(&r).unwrap(),
        )
        .unwrap();
        assert_eq!(ShardRecord::read(dir.path()).unwrap(), r);
    }
}
