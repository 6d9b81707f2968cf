//! The shard folders given to `janus merge`, checked to be one whole run before anything is joined:
//! every record of the same command, build, input, settings, N, total rows and file names; N equal to
//! the number of distinct shards given, every K of 1..=N once (the missing ones listed, at most
//! [`SHOWN`] of them); every output file a regular file of the size and SHA-256 its record states
//! (the size compared before reading, so a record cannot make the merge read or allocate more than the
//! files hold).
//!
//! Tested by: the unit tests below (the short lists), `crates/cli/tests/commands/shard.rs`.

use super::record::{read_regular, sha256_hex, RecordedFile, ShardRecord};
use crate::args::MemoryLimit;
use anyhow::{anyhow, bail, Result};
use std::collections::BTreeMap;
use std::fmt::Display;
use std::path::{Path, PathBuf};

/// How many items a message lists before "and K more".
pub const SHOWN: usize = 5;

/// At most [`SHOWN`] of `items` (of `count` in all), comma-separated, then "and K more".
pub fn few<T: Display>(items: impl Iterator<Item = T>, count: usize) -> String {
    let shown: Vec<String> = items.take(SHOWN).map(|i| i.to_string()).collect();
    let rest = count.saturating_sub(shown.len());
    if rest == 0 {
        shown.join(", ")
    } else {
        format!("{} and {rest} more", shown.join(", "))
    }
}

/// One shard folder, its record and (after [`Part::load`]) its verified files.
#[derive(Debug)]
pub struct Part {
    /// The folder as given.
    pub dir: PathBuf,
    /// Its record.
    pub record: ShardRecord,
    /// The bytes of the record's files, in its order (empty until loaded).
    pub contents: Vec<Vec<u8>>,
}

impl Part {
    /// Read the record of the folder `dir` ([`ShardRecord::read`]).
    pub fn read(dir: &Path) -> Result<Self> {
        Ok(Self {
            dir: dir.to_path_buf(),
            record: ShardRecord::read(dir)?,
            contents: Vec::new(),
        })
    }

    /// The folder's name in messages.
    pub fn name(&self) -> String {
        self.dir.display().to_string()
    }

    /// Read every recorded file, refusing one whose size or SHA-256 is not the record's.
    pub fn load(&mut self) -> Result<()> {
        self.contents = self
            .record
            .files
            .iter()
            .map(|f| self.read_verified(f))
            .collect::<Result<_>>()?;
        Ok(())
    }

    fn read_verified(&self, f: &RecordedFile) -> Result<Vec<u8>> {
        let path = self.dir.join(&f.name);
        let bytes = read_regular(&path, Some(f.bytes), u64::MAX)?;
        let got = sha256_hex(&bytes);
        if got != f.sha256 {
            bail!(
                "{}: its SHA-256 is {got}, its shard.json says {} (the file changed after the shard \
                 wrote it)",
                path.display(),
                f.sha256
            );
        }
        Ok(bytes)
    }

    /// The loaded text of the file `name`.
    pub fn text(&self, name: &str) -> Result<&str> {
        let i = self
            .record
            .files
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| anyhow!("{}: the record lists no file {name}", self.name()))?;
        let bytes = self
            .contents
            .get(i)
            .ok_or_else(|| anyhow!("internal: {}/{name} not loaded", self.name()))?;
        std::str::from_utf8(bytes)
            .map_err(|e| anyhow!("{}/{name} is not UTF-8 text: {e}", self.name()))
    }
}

/// The parts in K order, after checking that they are the N shards of one run, each once, and that
/// their files fit in `memory` (three times their bytes: read, joined, written).
pub fn check_set(mut parts: Vec<Part>, memory: &MemoryLimit) -> Result<Vec<Part>> {
    let Some(first) = parts.first() else {
        bail!("no shard folders given");
    };
    let m0 = first.record.clone();
    let name0 = first.name();
    for p in &parts[1..] {
        let m = &p.record;
        let differs = |what: &str, a: &dyn Display, b: &dyn Display| {
            anyhow!(
                "{} and {name0} are not shards of the same run: {what} `{a}` against `{b}`",
                p.name()
            )
        };
        if m.command != m0.command {
            return Err(differs("command", &m.command, &m0.command));
        }
        if m.version != m0.version {
            return Err(differs("janus version", &m.version, &m0.version));
        }
        if !m.input.same(&m0.input) {
            return Err(differs("input", &m.input, &m0.input));
        }
        if m.settings != m0.settings {
            let keys = m.settings.keys().chain(m0.settings.keys());
            let (k, a, b) = keys
                .map(|k| (k, m.settings.get(k), m0.settings.get(k)))
                .find(|(_, a, b)| a != b)
                .unwrap_or((&m0.command, None, None));
            let show = |v: Option<&String>| v.cloned().unwrap_or_else(|| "(none)".into());
            return Err(differs(&format!("setting {k}"), &show(a), &show(b)));
        }
        if m.shards != m0.shards {
            return Err(differs("shard count N", &m.shards, &m0.shards));
        }
        if m.total_rows != m0.total_rows {
            return Err(differs("total rows", &m.total_rows, &m0.total_rows));
        }
        let names = |r: &ShardRecord| {
            r.files
                .iter()
                .map(|f| f.name.as_str())
                .collect::<Vec<_>>()
                .join(",")
        };
        if names(m) != names(&m0) {
            return Err(differs("files", &names(m), &names(&m0)));
        }
    }
    let n = m0.shards;
    let mut by_k: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for p in &parts {
        by_k.entry(p.record.shard).or_default().push(p.name());
    }
    if let Some((k, dirs)) = by_k.iter().find(|(_, d)| d.len() > 1) {
        bail!("shard {k}/{n} is given more than once: {}", dirs.join(", "));
    }
    // Every K is in 1..=N (checked on reading) and given once, so N >= the distinct Ks given; the
    // missing ones are found among the first (given + SHOWN) Ks, whatever N is.
    if by_k.len() != n {
        let missing = n - by_k.len();
        bail!(
            "missing {missing} of {n} shards: {} (given: {}); every K of 1..={n} is needed exactly \
             once",
            few((1..=n).filter(|k| !by_k.contains_key(k)), missing),
            few(by_k.keys(), by_k.len())
        );
    }
    let bytes = parts
        .iter()
        .flat_map(|p| p.record.files.iter().map(|f| f.bytes))
        .fold(0u64, u64::saturating_add);
    memory.check(
        &format!("merging {} shards of {bytes} bytes", parts.len()),
        bytes.saturating_mul(3),
    )?;
    parts.sort_by_key(|p| p.record.shard);
    Ok(parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn few_lists_at_most_five_and_counts_the_rest() {
        assert_eq!(few([2, 5, 9].iter(), 3), "2, 5, 9");
        assert_eq!(few(1..=7, 7), "1, 2, 3, 4, 5 and 2 more");
        assert_eq!(
            few(1..=usize::MAX, usize::MAX),
            format!("1, 2, 3, 4, 5 and {} more", usize::MAX - 5)
        );
        assert_eq!(few(std::iter::empty::<u8>(), 0), "");
    }
}
