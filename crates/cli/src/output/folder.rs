//! A folder output is one unit: the run's files are written into a staging folder beside it
//! (`.NAME.staging-PID-N`, a sibling, so on the same filesystem), and when the last of the files the
//! run declared is written the staging folder is swapped in whole, in one `renameat2(RENAME_EXCHANGE)`
//! (a `rename` when the folder does not exist yet, one that never replaces: two runs creating the same
//! folder cannot both succeed). At every instant the folder holds the old set of the run's files or the
//! new set, never a mix: an interrupt (SIGINT, SIGTERM, SIGHUP), a failed write (a full disk, a
//! file-size limit), an error or a panic before the set is complete removes the staging folder and
//! leaves the old set as it was; two runs with `--force` into one folder each swap their whole set in,
//! one after the other (an advisory lock on the parent folder orders the swaps), and the last one wins
//! whole.
//!
//! What `--force` replaces: exactly the files the run writes. Everything else in the folder (a user's
//! notes, another command's outputs, files an earlier run of another configuration wrote) is kept as
//! it is: those entries are moved into the staging folder just before the swap (a rename of each, so
//! a subfolder or a large file costs nothing), and anything that appears in the folder between that
//! move and the swap is moved across after it. Without `--force` the run refuses, before computing and
//! again at the swap, any of its files that the folder already holds. The folder keeps its permission
//! bits; it is a new folder (a new inode), so a shell whose current folder it is would be left in the
//! removed old one: a folder holding the current folder is refused as an output. A symbolic link to a
//! folder is followed (the folder it names is the one replaced). The staging folder is made in the
//! folder's parent, so the parent must be writable. A file declared and then removed by the run (a
//! scratch file) removes an old file of that name.
//!
//! Where the filesystem has no exchange (not Linux, or e.g. some network filesystems), the old folder
//! is renamed aside and the new one renamed in: the folder path is absent for the instant between the
//! two renames, and still never a mix.
//!
//! Tested by: the unit tests below (the swap keeps foreign files, refuses without `--force`, leaves
//! the old set on a failed write and nothing behind), `crates/cli/tests/commands/interrupt.rs`
//! (`an_interrupted_folder_output_is_the_old_set_or_the_new_set`: 30 signals at seeded random moments
//! across a `series velocity --shard 1/1 --force` run over an earlier run's folder holding a user's
//! file; `a_full_disk_leaves_the_old_folder_set`: a file-size limit that the first file passes) and
//! `crates/cli/tests/commands/concurrent.rs` (two concurrent `--force` runs into one folder).

use super::rename::{exchange, rename_noreplace};
use super::{check_path, live, write_atomic, OutputFile};
use anyhow::{bail, Context, Result};
use std::collections::BTreeSet;
use std::fs;
use std::io::ErrorKind;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, Weak};

/// The folder outputs of this process not yet swapped in (so that two handles on one folder share
/// one staging folder).
static STAGED: Mutex<Vec<Weak<Staged>>> = Mutex::new(Vec::new());

/// Numbers the staging folders of this process.
static SERIAL: AtomicUsize = AtomicUsize::new(0);

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // A panic while holding the lock leaves data that is still right.
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// An output folder: its files are staged beside it and swapped in together.
#[derive(Debug, Clone)]
pub struct OutputDir {
    staged: Arc<Staged>,
}

/// One folder output being written.
#[derive(Debug)]
pub(super) struct Staged {
    /// The folder as the user named it (for messages).
    shown: PathBuf,
    /// The folder, absolute, links resolved.
    target: PathBuf,
    /// The staging folder beside `target`.
    staging: PathBuf,
    force: bool,
    state: Mutex<State>,
}

#[derive(Debug, Default)]
struct State {
    /// The file names the run will write.
    declared: BTreeSet<String>,
    /// The names written (or removed again) so far.
    done: BTreeSet<String>,
    /// Swapped in.
    committed: bool,
}

impl OutputDir {
    /// Check `dir` as an output folder and create its staging folder (and the parent folders). A path
    /// that exists and is not a folder is refused, and so is a folder holding the current folder.
    pub fn create(dir: &Path, force: bool) -> Result<Self> {
        let target = resolve(dir)?;
        let mut staged = lock(&STAGED);
        staged.retain(|w| w.strong_count() > 0);
        let same = staged
            .iter()
            .filter_map(Weak::upgrade)
            .find(|s| s.target == target && s.force == force && !lock(&s.state).committed);
        if let Some(s) = same {
            return Ok(Self { staged: s });
        }
        let s = Arc::new(Staged::create(dir, target, force)?);
        staged.push(Arc::downgrade(&s));
        Ok(Self { staged: s })
    }

    /// The checked output file `name` inside the folder (a plain file name).
    pub fn file(&self, name: &str) -> Result<OutputFile> {
        let s = &self.staged;
        let mut parts = Path::new(name).components();
        if !matches!(
            (parts.next(), parts.next()),
            (Some(std::path::Component::Normal(_)), None)
        ) {
            bail!("internal: output name {name:?} is not a plain file name");
        }
        let shown = s.shown.join(name);
        let mut state = lock(&s.state);
        if state.committed {
            // A file declared after the set was swapped in is written by itself.
            return OutputFile::check(&shown, s.force);
        }
        check_path(&s.target.join(name), &shown, s.force, false)?;
        state.declared.insert(name.to_owned());
        Ok(OutputFile::staged(shown, s.force, Arc::clone(s), name))
    }

    /// Check every file name before any is written; the first refusal is the error.
    pub fn files<'a, I>(&self, names: I) -> Result<Vec<OutputFile>>
    where
        I: IntoIterator<Item = &'a str>,
    {
        names.into_iter().map(|n| self.file(n)).collect()
    }
}

/// The absolute path of the folder `dir` (links resolved), its parent folders created.
fn resolve(dir: &Path) -> Result<PathBuf> {
    match fs::symlink_metadata(dir) {
        Ok(meta) => {
            if !(meta.is_dir() || meta.file_type().is_symlink() && dir.is_dir()) {
                bail!("output folder {} exists and is not a folder", dir.display());
            }
            let target = fs::canonicalize(dir)
                .with_context(|| format!("cannot resolve output folder {}", dir.display()))?;
            if let Ok(cwd) = std::env::current_dir().and_then(fs::canonicalize) {
                if cwd.starts_with(&target) {
                    bail!(
                        "output folder {} holds the current folder; a folder output is replaced \
                         whole when written: name a folder beside or inside it",
                        dir.display()
                    );
                }
            }
            if target.parent().is_none() {
                bail!("output folder {} is the root folder", dir.display());
            }
            Ok(target)
        }
        Err(e) if e.kind() == ErrorKind::NotFound => {
            let name = dir
                .file_name()
                .with_context(|| format!("output folder {} has no name", dir.display()))?;
            let parent = super::parent_dir(dir);
            fs::create_dir_all(parent)
                .with_context(|| format!("cannot create output folder {}", parent.display()))?;
            let parent = fs::canonicalize(parent)
                .with_context(|| format!("cannot resolve folder {}", parent.display()))?;
            Ok(parent.join(name))
        }
        Err(e) => Err(e).with_context(|| format!("cannot inspect output folder {}", dir.display())),
    }
}

/// A sibling of `target` named `.NAME.KIND-PID-N`.
fn sibling(target: &Path, kind: &str) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let n = SERIAL.fetch_add(1, Ordering::Relaxed);
    super::parent_dir(target).join(format!(".{name}.{kind}-{}-{n}", std::process::id()))
}

impl Staged {
    fn create(shown: &Path, target: PathBuf, force: bool) -> Result<Self> {
        let staging = sibling(&target, "staging");
        let mut list = live();
        // A leftover of an earlier process with this id goes first.
        match fs::remove_dir_all(&staging) {
            Err(e) if e.kind() != ErrorKind::NotFound => {
                return Err(e).with_context(|| {
                    format!("cannot replace staging folder {}", staging.display())
                })
            }
            _ => {}
        }
        fs::create_dir(&staging).with_context(|| {
            format!(
                "cannot create the staging folder {} of output folder {}",
                staging.display(),
                shown.display()
            )
        })?;
        list.folders.push(staging.clone());
        Ok(Self {
            shown: shown.to_path_buf(),
            target,
            staging,
            force,
            state: Mutex::new(State::default()),
        })
    }

    /// Write the declared file `name`; swap the folder in when it completes the set.
    pub(super) fn write(&self, name: &str, bytes: &[u8]) -> Result<()> {
        let mut state = lock(&self.state);
        if state.committed {
            return write_atomic(&self.shown.join(name), bytes, self.force);
        }
        write_atomic(&self.staging.join(name), bytes, self.force)
            .with_context(|| format!("cannot write {}", self.shown.join(name).display()))?;
        self.done(&mut state, name)
    }

    /// Remove the declared file `name` again (a scratch file); it counts as written.
    pub(super) fn remove(&self, name: &str) -> Result<()> {
        let mut state = lock(&self.state);
        let path = if state.committed {
            self.target.join(name)
        } else {
            self.staging.join(name)
        };
        match fs::remove_file(&path) {
            Err(e) if e.kind() != ErrorKind::NotFound => {
                return Err(e).with_context(|| format!("cannot remove {}", path.display()))
            }
            _ => {}
        }
        if state.committed {
            return Ok(());
        }
        self.done(&mut state, name)
    }

    fn done(&self, state: &mut State, name: &str) -> Result<()> {
        state.done.insert(name.to_owned());
        if state.declared.is_subset(&state.done) {
            self.commit(state)?;
        }
        Ok(())
    }

    /// Swap the staging folder in (see the module doc).
    fn commit(&self, state: &mut State) -> Result<()> {
        let parent = super::parent_dir(&self.target);
        // Orders the swaps of concurrent runs; best effort (some filesystems refuse the lock).
        let order = fs::File::open(parent).ok().filter(|f| f.lock().is_ok());
        // The interrupt handler waits until the swap is over.
        let mut list = live();
        let old = self.swap(&state.declared, exchange)?;
        state.committed = true;
        list.folders.retain(|p| *p != self.staging);
        if let Some(old) = old {
            self.clear_old(&old, &state.declared);
        }
        drop(list);
        drop(order);
        Ok(())
    }

    /// Put the staging folder at the target; returns where the old folder went, if there was one.
    /// `exchange` swaps two folders ([`exchange`]; the tests make it unsupported or fail).
    fn swap(
        &self,
        declared: &BTreeSet<String>,
        exchange: impl FnOnce(&Path, &Path) -> std::io::Result<()>,
    ) -> Result<Option<PathBuf>> {
        let shown = self.shown.display();
        match rename_noreplace(&self.staging, &self.target) {
            Ok(()) => return Ok(None),
            // The folder exists (from the start, or another run made it meanwhile): the swap below.
            Err(_) if fs::symlink_metadata(&self.target).is_ok() => {}
            Err(e) => return Err(e).with_context(|| format!("cannot move output folder {shown}")),
        }
        if !fs::symlink_metadata(&self.target).is_ok_and(|m| m.is_dir()) {
            bail!("output folder {shown} exists and is not a folder");
        }
        for name in declared {
            check_path(
                &self.target.join(name),
                &self.shown.join(name),
                self.force,
                false,
            )?;
        }
        let mut moved: Vec<PathBuf> = Vec::new();
        let back = |moved: &[PathBuf]| {
            for name in moved {
                let _ = rename_noreplace(&self.staging.join(name), &self.target.join(name));
            }
        };
        let entries = fs::read_dir(&self.target)
            .with_context(|| format!("cannot list output folder {shown}"))?;
        for entry in entries {
            let name = match entry {
                Ok(e) => PathBuf::from(e.file_name()),
                Err(e) => {
                    back(&moved);
                    return Err(e).with_context(|| format!("cannot list output folder {shown}"));
                }
            };
            if name.to_str().is_some_and(|n| declared.contains(n)) {
                continue;
            }
            if let Err(e) = rename_noreplace(&self.target.join(&name), &self.staging.join(&name)) {
                back(&moved);
                return Err(e).with_context(|| {
                    format!(
                        "cannot keep {} in the new output folder",
                        self.shown.join(&name).display()
                    )
                });
            }
            moved.push(name);
        }
        if let Ok(meta) = fs::metadata(&self.target) {
            let _ = fs::set_permissions(&self.staging, meta.permissions());
        }
        match exchange(&self.staging, &self.target) {
            Ok(()) => Ok(Some(self.staging.clone())),
            Err(e) if e.kind() == ErrorKind::Unsupported => {
                let aside = sibling(&self.target, "old");
                if let Err(e) = fs::rename(&self.target, &aside) {
                    back(&moved);
                    return Err(e).with_context(|| format!("cannot move output folder {shown}"));
                }
                if let Err(e) = rename_noreplace(&self.staging, &self.target) {
                    let _ = fs::rename(&aside, &self.target);
                    back(&moved);
                    return Err(e).with_context(|| format!("cannot move output folder {shown}"));
                }
                Ok(Some(aside))
            }
            Err(e) => {
                back(&moved);
                Err(e).with_context(|| format!("cannot swap in output folder {shown}"))
            }
        }
    }

    /// Remove the run's old files from the old folder, move what else is there (entries that appeared
    /// during the swap) into the new folder, and remove the old folder. Best effort: a failure is
    /// reported and leaves the old folder in place, never removes a foreign entry.
    fn clear_old(&self, old: &Path, declared: &BTreeSet<String>) {
        for name in declared {
            let _ = fs::remove_file(old.join(name));
        }
        if let Ok(entries) = fs::read_dir(old) {
            for e in entries.flatten() {
                let name = e.file_name();
                let _ = rename_noreplace(&old.join(&name), &self.target.join(&name));
            }
        }
        if let Err(e) = fs::remove_dir(old) {
            eprintln!(
                "warning: output folder {} written; its earlier contents could not all be \
                 removed and are left in {}: {e}",
                self.shown.display(),
                old.display()
            );
        }
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        let committed = lock(&self.state).committed;
        if !committed {
            // The set was not completed: the old folder stays as it was.
            let mut list = live();
            let _ = fs::remove_dir_all(&self.staging);
            list.folders.retain(|p| *p != self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn listing(dir: &Path) -> Vec<(String, String)> {
        let mut v: Vec<_> = fs::read_dir(dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                let text = fs::read_to_string(e.path()).unwrap_or_else(|_| "<folder>".into());
                (e.file_name().to_string_lossy().into_owned(), text)
            })
            .collect();
        v.sort();
        v
    }

    fn pairs(v: &[(&str, &str)]) -> Vec<(String, String)> {
        v.iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    }

    /// Nothing but the folder itself is left in `parent` (no staging or old folder).
    fn only(parent: &Path, name: &str) {
        let names: Vec<_> = fs::read_dir(parent)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, [name], "{names:?}");
    }

    #[test]
    fn the_set_appears_whole_when_its_last_file_is_written() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("out");
        let dir = OutputDir::create(&out, false).unwrap();
        let [a, b] = <[OutputFile; 2]>::try_from(dir.files(["a.csv", "b.md"]).unwrap()).unwrap();
        a.write(b"a1").unwrap();
        assert!(!out.exists(), "a partial set is visible");
        b.write(b"b1").unwrap();
        assert_eq!(listing(&out), pairs(&[("a.csv", "a1"), ("b.md", "b1")]));
        only(d.path(), "out");
        // Without --force, every name is refused up front when it exists.
        assert!(OutputDir::create(&out, false)
            .unwrap()
            .file("b.md")
            .is_err());
        only(d.path(), "out");
    }

    /// `--force` replaces the run's files as one set and keeps everything else in the folder.
    #[test]
    fn force_replaces_the_set_and_keeps_foreign_entries() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("out");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("a.csv"), b"a0").unwrap();
        fs::write(out.join("b.md"), b"b0").unwrap();
        fs::write(out.join("notes.txt"), b"mine").unwrap();
        fs::create_dir(out.join("sub")).unwrap();
        fs::write(out.join("sub").join("x"), b"x").unwrap();
        let dir = OutputDir::create(&out, true).unwrap();
        let files = dir.files(["a.csv", "b.md"]).unwrap();
        files[0].write(b"a1").unwrap();
        assert_eq!(fs::read(out.join("a.csv")).unwrap(), b"a0");
        files[1].write(b"b1").unwrap();
        assert_eq!(
            listing(&out),
            pairs(&[
                ("a.csv", "a1"),
                ("b.md", "b1"),
                ("notes.txt", "mine"),
                ("sub", "<folder>")
            ])
        );
        assert_eq!(fs::read(out.join("sub").join("x")).unwrap(), b"x");
        only(d.path(), "out");
    }

    /// A run that stops before its set is complete (a failed write, an error) leaves the old set and
    /// no staging folder; two handles on one folder share one set.
    #[test]
    fn an_incomplete_set_leaves_the_old_folder() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("out");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("a.csv"), b"a0").unwrap();
        fs::write(out.join("b.md"), b"b0").unwrap();
        {
            let first = OutputDir::create(&out, true).unwrap();
            let a = first.file("a.csv").unwrap();
            let second = OutputDir::create(&out, true).unwrap();
            let _b = second.file("b.md").unwrap();
            drop(first);
            a.write(b"a1").unwrap();
            assert_eq!(listing(&out), pairs(&[("a.csv", "a0"), ("b.md", "b0")]));
        }
        assert_eq!(listing(&out), pairs(&[("a.csv", "a0"), ("b.md", "b0")]));
        only(d.path(), "out");
        // A run refused before any write leaves no folder behind.
        let fresh = d.path().join("fresh");
        drop(
            OutputDir::create(&fresh, false)
                .unwrap()
                .file("a.csv")
                .unwrap(),
        );
        assert!(!fresh.exists());
        only(d.path(), "out");
    }

    /// Without `--force`, a file of the set that appeared in the folder during the run is refused at
    /// the swap, and the folder keeps it.
    #[test]
    fn a_file_that_appears_during_the_run_is_not_replaced() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("out");
        let dir = OutputDir::create(&out, false).unwrap();
        let [a, b] = <[OutputFile; 2]>::try_from(dir.files(["a.csv", "b.md"]).unwrap()).unwrap();
        a.write(b"a1").unwrap();
        fs::create_dir(&out).unwrap();
        fs::write(out.join("b.md"), b"another run").unwrap();
        let e = format!("{:#}", b.write(b"b1").unwrap_err());
        assert!(e.contains("exists; pass --force"), "{e}");
        assert_eq!(listing(&out), pairs(&[("b.md", "another run")]));
        drop((a, b, dir));
        only(d.path(), "out");
    }

    /// Without an exchange the old folder is moved aside and the result is the same; an exchange that
    /// fails puts every moved entry back, and the old folder is as it was.
    #[test]
    fn the_swap_without_an_exchange_and_after_a_failed_one() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("out");
        let declared: BTreeSet<String> = ["a.csv".to_string()].into();
        let old = pairs(&[("a.csv", "a0"), ("notes.txt", "mine")]);
        for unsupported in [true, false] {
            fs::create_dir_all(&out).unwrap();
            fs::write(out.join("a.csv"), b"a0").unwrap();
            fs::write(out.join("notes.txt"), b"mine").unwrap();
            let s = Staged::create(&out, resolve(&out).unwrap(), true).unwrap();
            fs::write(s.staging.join("a.csv"), b"a1").unwrap();
            let got = s.swap(&declared, |_, _| {
                Err(if unsupported {
                    ErrorKind::Unsupported.into()
                } else {
                    std::io::Error::other("exchange refused")
                })
            });
            if unsupported {
                let aside = got.unwrap().unwrap();
                lock(&s.state).committed = true;
                s.clear_old(&aside, &declared);
                assert_eq!(
                    listing(&out),
                    pairs(&[("a.csv", "a1"), ("notes.txt", "mine")])
                );
            } else {
                let e = format!("{:#}", got.unwrap_err());
                assert!(e.contains("exchange refused"), "{e}");
                assert_eq!(listing(&out), old);
            }
            drop(s);
            only(d.path(), "out");
            fs::remove_dir_all(&out).unwrap();
        }
    }

    /// A link to a folder stays a link; the folder it names receives the set, keeping its mode.
    #[cfg(unix)]
    #[test]
    fn a_link_to_a_folder_is_followed() {
        use std::os::unix::fs::PermissionsExt;
        let d = tempfile::tempdir().unwrap();
        let (real, link) = (d.path().join("real"), d.path().join("link"));
        fs::create_dir(&real).unwrap();
        fs::set_permissions(&real, fs::Permissions::from_mode(0o750)).unwrap();
        fs::write(real.join("notes.txt"), b"mine").unwrap();
        std::os::unix::fs::symlink(&real, &link).unwrap();
        let dir = OutputDir::create(&link, false).unwrap();
        dir.file("a.csv").unwrap().write(b"a1").unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(
            listing(&real),
            pairs(&[("a.csv", "a1"), ("notes.txt", "mine")])
        );
        let mode = fs::metadata(&real).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o750);
        let mut names = fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect::<Vec<_>>();
        names.sort();
        assert_eq!(names, ["link", "real"]);
    }

    #[test]
    fn refuses_a_folder_holding_the_current_folder_and_bad_names() {
        let d = tempfile::tempdir().unwrap();
        let cwd = std::env::current_dir().unwrap();
        let e = OutputDir::create(&cwd, true).unwrap_err();
        assert!(format!("{e}").contains("holds the current folder"), "{e}");
        let dir = OutputDir::create(&d.path().join("o"), false).unwrap();
        assert!(dir.file("../x.csv").is_err());
        assert!(dir.file("sub/x.csv").is_err());
    }
}
