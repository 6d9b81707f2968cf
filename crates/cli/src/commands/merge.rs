//! Sharded sweeps: the record a `--shard K/N` run leaves in its output folder (`shard.json`), and
//! `janus merge PART... --out DIR`, which joins the N shard folders into the outputs of the unsharded
//! run (docs/sweeps.md).
//!
//! Rule: shard K of N runs the rows i (0-based, in input order) with `i % N == K - 1`
//! ([`crate::args::Shard`]). A row is a case of the `validate` matrix, a data line of a batch CSV (every
//! non-blank line after the header, whether it parses or not), or a cell of the `dynamics diagram` grid
//! (betas outer, alphas inner).
//!
//! `shard.json` (written last, after the shard's outputs, so that its presence marks a finished shard)
//! names the command, the build, K and N, the total rows, the input (the embedded matrix's name, or the
//! input file's FNV-1a 64-bit hash), the settings that change the outputs, the output files and the
//! shard's rows that wrote no line (they failed); the files hold the shard's other rows, in order.
//!
//! The merge checks that every folder holds a shard of the same command, build, input and settings;
//! that every K of 1..=N is present exactly once; that every file has the rows its record lists. It
//! then writes each output with the rows in the original order: a CSV is the header and the shards'
//! lines sorted by row; `results.json` (validate) is the first shard's text with its `results` array
//! replaced by every shard's elements in row order and `wall_time_s` by the shards' sum; `diagram.png`
//! is drawn again from the merged `diagram.csv`. Nothing is parsed into floating point and printed
//! again (except `wall_time_s`), so the merged files equal the unsharded run's byte for byte, except
//! the timing values (`time_s`, `series_time_s`, `ref_time_s`/`reference_time_s`, `bem_time_s`,
//! `wall_time_s`), which are the shards' own. That holds when the shards and the unsharded run use
//! the same number of threads: the BEM's dense solves sum in parallel, so BEM values (the validate BEM
//! columns, `bem velocity|concentration`) change in their last digits (about 1e-15 relative) with the
//! thread count. The record keeps each shard's thread count and the merge warns when they differ.
//!
//! The merge exits 1 when any shard exited 1 (failed rows, a disagreement), as the unsharded run would.
//!
//! Tested by: `crates/cli/tests/commands/shard.rs` (every sharded command: three shards merged against
//! the unsharded run; bad `--shard`, a missing or doubled shard, mixed inputs and settings);
//! `crates/cli/src/commands/merge.rs` (the JSON spans).

use crate::args::{CsvShard, OutputFolder, Shard};
use crate::output::{OutputDir, OutputFile};
use anyhow::{bail, Context, Result};
use clap::Args;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The record's file name in a shard folder.
pub const MANIFEST: &str = "shard.json";

/// The sharding rule, as recorded.
const RULE: &str = "row i (0-based, input order) is in shard K of N when i % N == K - 1";

/// What a shard ran on: an embedded matrix or a file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Input {
    /// `matrix` or `file`.
    pub kind: String,
    /// The matrix name, or the file's path as given (not compared: shards may run elsewhere).
    pub name: String,
    /// FNV-1a 64-bit hash of the file's bytes, hexadecimal (files only).
    pub fnv1a64: Option<String>,
}

impl Input {
    /// The embedded matrix `name`.
    pub fn matrix(name: &str) -> Self {
        Self {
            kind: "matrix".into(),
            name: name.into(),
            fnv1a64: None,
        }
    }

    /// The file `path` with content `bytes`.
    pub fn file(path: &Path, bytes: &[u8]) -> Self {
        Self {
            kind: "file".into(),
            name: path.display().to_string(),
            fnv1a64: Some(format!("{:016x}", fnv1a64(bytes))),
        }
    }

    /// Whether two shards ran on the same input (the path does not count for files).
    fn same(&self, other: &Self) -> bool {
        self.kind == other.kind
            && match self.kind.as_str() {
                "file" => self.fnv1a64 == other.fnv1a64,
                _ => self.name == other.name,
            }
    }
}

impl std::fmt::Display for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.fnv1a64 {
            Some(h) => write!(f, "file {} (fnv1a64 {h})", self.name),
            None => write!(f, "{} {}", self.kind, self.name),
        }
    }
}

/// FNV-1a, 64 bits.
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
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
pub struct Manifest {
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
    pub files: Vec<String>,
    /// The shard's rows (0-based, over the whole input) that wrote no line or element (they failed);
    /// the output files hold every other row of the shard, one line or element each, in order.
    pub unwritten_rows: Vec<usize>,
    /// The shard's rows that failed (reported by the shard, not in the outputs).
    pub failed_rows: usize,
    /// The shard's exit status (0 or 1).
    pub exit_status: u8,
    /// The worker threads it ran with (the BEM's dense solves sum in parallel, so their last digits
    /// depend on it).
    #[serde(default)]
    pub threads: usize,
    /// `validate` only: agree, disagree, unresolved, invalid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub counts: Option<[usize; 4]>,
}

impl ShardRun {
    /// The record of this run, done: its `files`, the rows they hold (`written`, increasing), the
    /// number of `failed` rows and whether it passed.
    pub fn manifest(&self, files: &[&str], written: &[usize], failed: usize, ok: bool) -> Manifest {
        let mut written = written.iter().peekable();
        let unwritten = self
            .shard
            .rows(self.total_rows)
            .filter(|i| {
                let hit = written.peek() == Some(&i);
                if hit {
                    written.next();
                }
                !hit
            })
            .collect();
        Manifest {
            command: self.command.into(),
            version: env!("CARGO_PKG_VERSION").into(),
            shard: self.shard.k,
            shards: self.shard.n,
            rule: RULE.into(),
            total_rows: self.total_rows,
            input: self.input.clone(),
            settings: self.settings.clone(),
            files: files.iter().map(ToString::to_string).collect(),
            unwritten_rows: unwritten,
            failed_rows: failed,
            exit_status: u8::from(!ok),
            threads: rayon::current_num_threads(),
            counts: None,
        }
    }
}

impl Manifest {
    /// Write the record (pretty JSON).
    pub fn write(&self, file: &OutputFile) -> Result<()> {
        file.write(format!("{}\n", serde_json::to_string_pretty(self)?).as_bytes())
    }
}

/// Where a batch command writes its table: the file `--out`, or with `--shard` the folder `--out`
/// holding the table `name` and `shard.json`. Both checked before any work.
#[derive(Debug)]
pub struct TableOutput {
    table: OutputFile,
    name: &'static str,
    manifest: Option<OutputFile>,
}

impl TableOutput {
    /// Check the outputs of `--out out [--force] [--shard K/N]`.
    pub fn check(
        out: &Path,
        force: bool,
        shard: Option<Shard>,
        name: &'static str,
    ) -> Result<Self> {
        match shard {
            None => Ok(Self {
                table: OutputFile::check(out, force)?,
                name,
                manifest: None,
            }),
            Some(_) => {
                let dir = OutputDir::create(out, force)?;
                Ok(Self {
                    table: dir.file(name)?,
                    name,
                    manifest: Some(dir.file(MANIFEST)?),
                })
            }
        }
    }

    /// Write the table `text`; when sharded also the record, from the input `lines` of the rows
    /// written (in order) and the errors.
    pub fn write(
        &self,
        text: &str,
        shard: Option<(&ShardRun, &CsvShard)>,
        lines: &[usize],
        errors: &[String],
    ) -> Result<()> {
        self.table.write(text.as_bytes())?;
        if let (Some(file), Some((run, csv))) = (&self.manifest, shard) {
            let rows = lines
                .iter()
                .map(|&l| {
                    csv.row_of(l)
                        .with_context(|| format!("internal: line {l} is not in the shard"))
                })
                .collect::<Result<Vec<_>>>()?;
            run.manifest(&[self.name], &rows, errors.len(), errors.is_empty())
                .write(file)?;
        }
        Ok(())
    }
}

/// A batch input read once: its text, and with `--shard` this shard's part of it and the run record.
#[derive(Debug)]
pub struct BatchInput {
    /// The whole file.
    pub text: String,
    /// This shard's part and record.
    pub shard: Option<(ShardRun, CsvShard)>,
}

impl BatchInput {
    /// Read `path`; with `shard`, select its rows and describe the run as `command` with `settings`.
    pub fn read(
        path: &Path,
        shard: Option<Shard>,
        command: &'static str,
        settings: BTreeMap<String, String>,
    ) -> Result<Self> {
        let text = crate::table::read_input(path)?;
        let shard = shard.map(|s| {
            let csv = s.select_csv(&text);
            let run = ShardRun {
                shard: s,
                command,
                input: Input::file(path, text.as_bytes()),
                settings,
                total_rows: csv.total,
            };
            (run, csv)
        });
        Ok(Self { text, shard })
    }

    /// The text to compute on: this shard's part, or the whole file.
    pub fn rows_text(&self) -> &str {
        match &self.shard {
            Some((_, csv)) => &csv.text,
            None => &self.text,
        }
    }

    /// The record and the selection, for [`TableOutput::write`].
    pub fn record(&self) -> Option<(&ShardRun, &CsvShard)> {
        self.shard.as_ref().map(|(r, c)| (r, c))
    }
}

/// Arguments of `janus merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard folders (each written by a `--shard K/N` run, with its shard.json), in any order.
    #[arg(required = true, value_name = "PART")]
    pub parts: Vec<PathBuf>,
    /// The merged outputs: the files of the unsharded run.
    #[command(flatten)]
    pub out: OutputFolder,
}

/// One shard folder and its record.
#[derive(Debug)]
struct Part {
    dir: PathBuf,
    manifest: Manifest,
    /// The rows its files hold, in order (filled by [`check_parts`]).
    rows: Vec<usize>,
}

impl Part {
    fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(MANIFEST);
        let text = std::fs::read_to_string(&path).with_context(|| {
            format!(
                "{} is not a finished shard folder: cannot read {}",
                dir.display(),
                path.display()
            )
        })?;
        let manifest: Manifest = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a shard record", path.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            manifest,
            rows: Vec::new(),
        })
    }

    fn name(&self) -> String {
        self.dir.display().to_string()
    }

    fn read_file(&self, name: &str) -> Result<String> {
        let path = self.dir.join(name);
        std::fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))
    }
}

/// The parts in K order, after checking that they are the N shards of one run, each once, and that
/// every record is consistent with the rule.
fn check_parts(mut parts: Vec<Part>) -> Result<Vec<Part>> {
    let Some(first) = parts.first() else {
        bail!("no shard folders given");
    };
    let m0 = first.manifest.clone();
    let name0 = first.name();
    for p in &parts[1..] {
        let m = &p.manifest;
        let differs = |what: &str, a: &dyn std::fmt::Display, b: &dyn std::fmt::Display| {
            anyhow::anyhow!(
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
        if m.files != m0.files {
            return Err(differs("files", &m.files.join(","), &m0.files.join(",")));
        }
    }
    let n = m0.shards;
    let mut by_k: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for p in &mut parts {
        let m = &p.manifest;
        let shard = Shard::new(m.shard, m.shards)
            .with_context(|| format!("{}: the record's shard {}/{}", p.name(), m.shard, n))?;
        let mut last = None;
        for &i in &m.unwritten_rows {
            if i >= m.total_rows || !shard.takes(i) || last.is_some_and(|l| l >= i) {
                bail!(
                    "{}: the record lists the unwritten row {i}, not a row of shard {shard} of {} \
                     rows in order",
                    p.name(),
                    m.total_rows
                );
            }
            last = Some(i);
        }
        let mut unwritten = m.unwritten_rows.iter().peekable();
        p.rows = shard
            .rows(m.total_rows)
            .filter(|i| unwritten.next_if_eq(&i).is_none())
            .collect();
        by_k.entry(m.shard).or_default().push(p.name());
    }
    if let Some((k, dirs)) = by_k.iter().find(|(_, d)| d.len() > 1) {
        bail!("shard {k}/{n} is given more than once: {}", dirs.join(", "));
    }
    let missing: Vec<String> = (1..=n)
        .filter(|k| !by_k.contains_key(k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        let have: Vec<String> = by_k.keys().map(|k| format!("{k}/{n}")).collect();
        bail!(
            "shard {} missing (given: {}); every K of 1..={n} is needed exactly once",
            missing.join(", "),
            have.join(", ")
        );
    }
    parts.sort_by_key(|p| p.manifest.shard);
    Ok(parts)
}

/// Run `janus merge`.
pub fn run(args: MergeArgs) -> Result<ExitCode> {
    let parts = args
        .parts
        .iter()
        .map(|d| Part::read(d))
        .collect::<Result<Vec<_>>>()?;
    let parts = check_parts(parts)?;
    if let Ok(out) = args.out.out.canonicalize() {
        if let Some(p) = parts
            .iter()
            .find(|p| p.dir.canonicalize().is_ok_and(|d| d == out))
        {
            bail!(
                "--out {} is the shard folder {}; merge into another folder",
                args.out.out.display(),
                p.name()
            );
        }
    }
    let m0 = parts[0].manifest.clone();
    let mut names: Vec<&str> = m0.files.iter().map(String::as_str).collect();
    let diagram = m0.command == "dynamics diagram";
    if diagram {
        names.push("diagram.png");
    }
    let dir = args.out.create()?;
    let outputs = dir.files(names.iter().copied())?;
    let mut merged_csv = BTreeMap::new();
    for (name, out) in names.iter().zip(&outputs) {
        let text = if name.ends_with(".csv") {
            let t = merge_csv(&parts, name)?;
            merged_csv.insert(*name, t.clone());
            t
        } else if *name == "results.json" {
            merge_results_json(&parts, name)?
        } else if diagram && *name == "diagram.png" {
            continue;
        } else {
            bail!("{}: cannot merge the file {name}", parts[0].name());
        };
        out.write(text.as_bytes())?;
    }
    if diagram {
        let csv = merged_csv
            .get("diagram.csv")
            .context("the diagram shards lack diagram.csv")?;
        let png = crate::commands::dynamics::diagram_png_from_csv(csv, &m0.settings)?;
        if let Some(out) = outputs.last() {
            out.write(&png)?;
        }
    }
    let rows: usize = parts.iter().map(|p| p.rows.len()).sum();
    outln!(
        "merged {} shards of `{}` ({} rows, {rows} written) into {}",
        m0.shards,
        m0.command,
        m0.total_rows,
        args.out.out.display()
    );
    if let Some(c) = sum_counts(&parts) {
        outln!(
            "{}",
            janus_validate::report::Counts {
                agree: c[0],
                disagree: c[1],
                unresolved: c[2],
                invalid: c[3],
            }
        );
    }
    let threads: std::collections::BTreeSet<usize> =
        parts.iter().map(|p| p.manifest.threads).collect();
    if threads.len() > 1 {
        eprintln!(
            "warning: the shards ran with different thread counts ({}): values from the BEM's \
             dense solves may differ from a single run in their last digits (set RAYON_NUM_THREADS)",
            threads
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let mut status = ExitCode::SUCCESS;
    for p in &parts {
        let m = &p.manifest;
        if m.exit_status != 0 {
            eprintln!(
                "shard {}/{} ({}) exited {} ({} failed rows; see its log)",
                m.shard,
                m.shards,
                p.name(),
                m.exit_status,
                m.failed_rows
            );
            status = ExitCode::from(1);
        }
    }
    Ok(status)
}

/// The validate counts summed over the shards, if they have them.
fn sum_counts(parts: &[Part]) -> Option<[usize; 4]> {
    parts.iter().try_fold([0; 4], |mut acc, p| {
        let c = p.manifest.counts?;
        for (a, b) in acc.iter_mut().zip(c) {
            *a += b;
        }
        Some(acc)
    })
}

/// The CSV `name` of every shard, its lines in row order under the (common) header.
fn merge_csv(parts: &[Part], name: &str) -> Result<String> {
    let texts = parts
        .iter()
        .map(|p| p.read_file(name))
        .collect::<Result<Vec<_>>>()?;
    let mut header: Option<(&str, String)> = None;
    let mut lines: Vec<(usize, &str)> = Vec::new();
    for (p, text) in parts.iter().zip(&texts) {
        let mut it = text.split_inclusive('\n');
        let h = it.next().unwrap_or_default();
        match &header {
            None => header = Some((h, p.name())),
            Some((h0, d0)) if *h0 != h => {
                bail!("{}/{name} and {d0}/{name} have different headers", p.name())
            }
            Some(_) => {}
        }
        let before = lines.len();
        lines.extend(p.rows.iter().copied().zip(it.by_ref()));
        let got = lines.len() - before + it.count();
        if got != p.rows.len() {
            bail!(
                "{}/{name} has {got} rows, its shard.json says {}",
                p.name(),
                p.rows.len()
            );
        }
    }
    lines.sort_unstable_by_key(|(i, _)| *i);
    let mut out = String::with_capacity(texts.iter().map(String::len).sum());
    out.push_str(header.map_or("", |(h, _)| h));
    for (_, l) in lines {
        out.push_str(l);
    }
    Ok(out)
}

/// `results.json` of `validate`: the first shard's document with `results` holding every shard's
/// elements in row order and `wall_time_s` the shards' sum.
fn merge_results_json(parts: &[Part], name: &str) -> Result<String> {
    let mut base: Option<(String, Range<usize>, Range<usize>)> = None;
    let mut elements: Vec<(usize, String)> = Vec::new();
    let mut wall = 0.0;
    for p in parts {
        let text = p.read_file(name)?;
        let ctx = || format!("in {}/{name}", p.name());
        let results = top_level_value(&text, "results").with_context(ctx)?;
        let time = top_level_value(&text, "wall_time_s").with_context(ctx)?;
        let items = array_elements(&text, results.clone()).with_context(ctx)?;
        if items.len() != p.rows.len() {
            bail!(
                "{}/{name} has {} results, its shard.json says {}",
                p.name(),
                items.len(),
                p.rows.len()
            );
        }
        wall += text[time.clone()]
            .parse::<f64>()
            .with_context(|| format!("wall_time_s is not a number {}", ctx()))?;
        elements.extend(
            p.rows
                .iter()
                .zip(items)
                .map(|(&i, r)| (i, text[r].to_string())),
        );
        if base.is_none() {
            base = Some((text, results, time));
        }
    }
    let Some((text, results, time)) = base else {
        bail!("no shards");
    };
    elements.sort_by_key(|(i, _)| *i);
    // serde_json's pretty form of an array at depth 1: one element per line, indented by four.
    let array = if elements.is_empty() {
        "[]".to_string()
    } else {
        let items: Vec<String> = elements.into_iter().map(|(_, e)| e).collect();
        format!("[\n    {}\n  ]", items.join(",\n    "))
    };
    let wall = serde_json::to_string(&wall)?;
    let mut spans = [(results, array), (time, wall)];
    spans.sort_by_key(|(r, _)| std::cmp::Reverse(r.start));
    let mut out = text;
    for (r, s) in spans {
        out.replace_range(r, &s);
    }
    Ok(out)
}

/// The end of the JSON string starting at `i` (a `"`), after its closing quote.
fn skip_string(b: &[u8], mut i: usize) -> Result<usize> {
    i += 1;
    while i < b.len() {
        match b[i] {
            b'\\' => i += 2,
            b'"' => return Ok(i + 1),
            _ => i += 1,
        }
    }
    bail!("unterminated string")
}

/// The end of the JSON value starting at `i`.
fn skip_value(b: &[u8], i: usize) -> Result<usize> {
    match b.get(i) {
        Some(b'"') => skip_string(b, i),
        Some(b'{' | b'[') => {
            let mut depth = 0usize;
            let mut j = i;
            while j < b.len() {
                match b[j] {
                    b'"' => {
                        j = skip_string(b, j)?;
                        continue;
                    }
                    b'{' | b'[' => depth += 1,
                    b'}' | b']' => {
                        depth -= 1;
                        if depth == 0 {
                            return Ok(j + 1);
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
            bail!("unterminated object or array")
        }
        Some(_) => Ok(b[i..]
            .iter()
            .position(|c| matches!(c, b',' | b'}' | b']') || c.is_ascii_whitespace())
            .map_or(b.len(), |p| i + p)),
        None => bail!("a value is missing at the end"),
    }
}

fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while b.get(i).is_some_and(u8::is_ascii_whitespace) {
        i += 1;
    }
    i
}

/// The byte span of the value of the key `key` of the JSON object `text` (keys without escapes).
fn top_level_value(text: &str, key: &str) -> Result<Range<usize>> {
    let b = text.as_bytes();
    let mut i = skip_ws(b, 0);
    if b.get(i) != Some(&b'{') {
        bail!("not a JSON object");
    }
    i = skip_ws(b, i + 1);
    while b.get(i) == Some(&b'"') {
        let end = skip_string(b, i)?;
        let name = &text[i + 1..end - 1];
        i = skip_ws(b, end);
        if b.get(i) != Some(&b':') {
            bail!("expected `:` after the key `{name}`");
        }
        let start = skip_ws(b, i + 1);
        let stop = skip_value(b, start)?;
        if name == key {
            return Ok(start..stop);
        }
        i = skip_ws(b, stop);
        if b.get(i) == Some(&b',') {
            i = skip_ws(b, i + 1);
        }
    }
    bail!("no key `{key}`")
}

/// The byte spans of the elements of the JSON array at `span` of `text`.
fn array_elements(text: &str, span: Range<usize>) -> Result<Vec<Range<usize>>> {
    let b = &text.as_bytes()[..span.end];
    if b.get(span.start) != Some(&b'[') {
        bail!("not a JSON array");
    }
    let mut out = Vec::new();
    let mut i = skip_ws(b, span.start + 1);
    while i < b.len() && b[i] != b']' {
        let end = skip_value(b, i)?;
        out.push(i..end);
        i = skip_ws(b, end);
        if b.get(i) == Some(&b',') {
            i = skip_ws(b, i + 1);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_spans_of_serde_json_pretty_output() {
        let doc = serde_json::json!({
            "a": 1.5e-7,
            "results": [{"name": "x,]\"y", "v": [1, 2]}, {"name": "z", "v": null}],
            "wall_time_s": 2.25,
        });
        let text = serde_json::to_string_pretty(&doc).unwrap();
        let r = top_level_value(&text, "results").unwrap();
        let items = array_elements(&text, r.clone()).unwrap();
        assert_eq!(items.len(), 2);
        let first: serde_json::Value = serde_json::from_str(&text[items[0].clone()]).unwrap();
        assert_eq!(first, doc["results"][0]);
        assert_eq!(
            &text[top_level_value(&text, "wall_time_s").unwrap()],
            "2.25"
        );
        assert_eq!(&text[top_level_value(&text, "a").unwrap()], "1.5e-7");
        assert!(top_level_value(&text, "v").is_err());
        // The pretty array form the merge writes is serde_json's own.
        let rebuilt = format!(
            "[\n    {}\n  ]",
            items
                .iter()
                .map(|s| &text[s.clone()])
                .collect::<Vec<_>>()
                .join(",\n    ")
        );
        assert_eq!(rebuilt, text[r].to_string());
        let empty = serde_json::to_string_pretty(&serde_json::json!({"results": []})).unwrap();
        let r = top_level_value(&empty, "results").unwrap();
        assert_eq!(&empty[r.clone()], "[]");
        assert!(array_elements(&empty, r).unwrap().is_empty());
    }

    #[test]
    fn fnv1a64_of_known_strings() {
        // The published FNV-1a 64-bit test values.
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
