//! Output files: checked before anything is computed, written atomically (a temporary file in the same
//! folder, then a rename), and never over an existing file unless the user said `--force`.
//!
//! `--out` means one thing per command family, stated here once:
//! - a **file** for the single-table commands: `series velocity|concentration`,
//!   `bem velocity|concentration`, `mesh sphere|spheroid|info --out`;
//! - a **folder** for the commands that write several files: `field`, `bem flow`, `dynamics ...`,
//!   `study ...`, `validate --out`. A folder output is one unit, written beside and swapped in whole
//!   ([`folder`]: what `--force` replaces there, and what it keeps).
//!
//! The rules for every output path: its folder must exist (a folder output is created); an existing
//! path is an error unless `--force`; even with `--force` only a regular file is replaced, never a
//! device, FIFO, socket, folder or symbolic link. The check is made before any work and again at the
//! final move, which without `--force` never replaces (`renameat2(RENAME_NOREPLACE)`,
//! [`rename::rename_noreplace`]): of two runs writing one new file at once exactly one succeeds and
//! the other fails with "exists; pass --force".
//!
//! The temporary file `.NAME.tmp-PID` beside the output never stays behind, and neither does a folder
//! output's staging folder: each is created afresh (whatever stood at its path is removed first, and a
//! link there is not followed), removed when writing or the move fails, and removed on an interrupt:
//! [`install_interrupt_cleanup`] (called first thing by `main`) catches SIGINT, SIGTERM and SIGHUP,
//! removes every temporary file and staging folder and exits with status 128 + the signal's number
//! (130 for SIGINT), and catches SIGXFSZ so that a file-size limit (`ulimit -f`) fails the write with
//! an error instead of killing the process. Creating a temporary, the final move and a folder's swap
//! hold the lock the handler takes, so an interrupt finds each either not begun or complete. [`exit`]
//! does the same clean-up for an exit from inside a run (a closed standard output).
//!
//! Tested by: `crates/cli/src/output.rs` (the unit tests below: `--force`, non-regular paths, the
//! folder checked first, a failed move leaving nothing, a file that appears during the run not
//! replaced), [`folder`] and [`rename`] (their unit tests), `crates/cli/tests/commands/interrupt.rs`
//! (`an_interrupted_file_output_is_absent_or_whole`, `an_interrupted_folder_output_is_the_old_set_or_the_new_set`,
//! `a_file_size_limit_leaves_no_temporary_file`, `a_full_disk_leaves_the_old_folder_set`) and
//! `crates/cli/tests/commands/concurrent.rs`.

pub mod folder;
pub mod rename;

pub use folder::OutputDir;

use anyhow::{bail, Context, Result};
use folder::Staged;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};

/// The temporary files and staging folders that exist now (removed by the interrupt handler).
#[derive(Debug)]
struct Live {
    files: Vec<PathBuf>,
    folders: Vec<PathBuf>,
}

static LIVE: Mutex<Live> = Mutex::new(Live {
    files: Vec::new(),
    folders: Vec::new(),
});

fn live() -> MutexGuard<'static, Live> {
    // A panic while holding the lock leaves a list that is still right.
    LIVE.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl Live {
    /// Remove every temporary file and staging folder (best effort).
    fn remove_all(&self) {
        for path in &self.files {
            let _ = fs::remove_file(path);
        }
        for path in &self.folders {
            // A write finishing in another thread may add an entry meanwhile: try again.
            for _ in 0..5 {
                if fs::remove_dir_all(path).is_ok() || !path.exists() {
                    break;
                }
            }
        }
    }
}

/// End the process with `code` after removing every temporary file and staging folder (the old
/// outputs stay as they were).
pub fn exit(code: i32) -> ! {
    // The lock is held until the exit: no write creates or moves a temporary meanwhile.
    let list = live();
    list.remove_all();
    std::process::exit(code);
}

/// A temporary file registered for the interrupt handler while it exists; dropped before it was
/// moved into place, it is removed.
struct Temporary(PathBuf);

impl Temporary {
    /// Create the file `path` afresh (a leftover of an earlier process with this id, or a link planted
    /// there, goes first; the file is created new, never opened through a link).
    fn create(path: PathBuf) -> Result<(Self, fs::File)> {
        let mut list = live();
        match fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(e)
                    .with_context(|| format!("cannot replace temporary file {}", path.display()))
            }
            _ => {}
        }
        let f = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
            .with_context(|| format!("cannot create temporary file {}", path.display()))?;
        list.files.push(path.clone());
        Ok((Self(path), f))
    }

    /// Move the file with `mv(temporary, to)`, under the handler's lock.
    fn finish(
        self,
        to: &Path,
        mv: impl FnOnce(&Path, &Path) -> std::io::Result<()>,
    ) -> std::io::Result<()> {
        let mut list = live();
        mv(&self.0, to)?;
        list.files.retain(|p| *p != self.0);
        Ok(())
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        let mut list = live();
        if let Some(i) = list.files.iter().position(|p| *p == self.0) {
            // Best effort: the error being reported is the write's, not the clean-up's.
            let _ = fs::remove_file(&self.0);
            list.files.swap_remove(i);
        }
    }
}

/// Catch SIGINT, SIGTERM and SIGHUP: remove the temporary files and staging folders and exit with
/// status 128 + the signal's number (130 for SIGINT). Catch SIGXFSZ, so that writing past a file-size
/// limit fails with an error (and the temporary file is removed) instead of killing the process.
pub fn install_interrupt_cleanup() -> Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM, SIGXFSZ};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
        .context("cannot install the interrupt handler")?;
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            exit(128 + signal);
        }
    });
    signal_hook::flag::register(SIGXFSZ, std::sync::Arc::default())
        .context("cannot install the file-size-limit handler")?;
    Ok(())
}

/// An output file whose path was checked before any work was done.
#[derive(Debug, Clone)]
pub struct OutputFile {
    path: PathBuf,
    force: bool,
    /// The folder output it belongs to, and its name there.
    staged: Option<(Arc<Staged>, String)>,
}

impl PartialEq for OutputFile {
    fn eq(&self, other: &Self) -> bool {
        self.path == other.path && self.force == other.force
    }
}

impl Eq for OutputFile {}

impl OutputFile {
    /// Check `path` as an output: its folder exists, and it does not exist or (with `force`) is a
    /// regular file.
    pub fn check(path: &Path, force: bool) -> Result<Self> {
        check_path(path, path, force, true)?;
        Ok(Self {
            path: path.to_path_buf(),
            force,
            staged: None,
        })
    }

    /// The file `name` of a folder output, shown as `path`.
    fn staged(path: PathBuf, force: bool, folder: Arc<Staged>, name: &str) -> Self {
        Self {
            path,
            force,
            staged: Some((folder, name.to_owned())),
        }
    }

    /// The path (inside a folder output, where the file is once the folder's set is complete).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Write `bytes` atomically (checking the path again: it may have appeared meanwhile). In a folder
    /// output the file is staged, and the last file of the set swaps the folder in.
    pub fn write(&self, bytes: &[u8]) -> Result<()> {
        match &self.staged {
            Some((folder, name)) => folder.write(name, bytes),
            None => write_atomic(&self.path, bytes, self.force),
        }
    }

    /// Remove the file written before (a scratch file); in a folder output it counts as written.
    pub fn remove(&self) -> Result<()> {
        match &self.staged {
            Some((folder, name)) => folder.remove(name),
            None => fs::remove_file(&self.path)
                .with_context(|| format!("cannot remove {}", self.path.display())),
        }
    }
}

/// The output-path rules of this module for `path` (named `shown` in messages); `need_folder`: its
/// folder must exist.
fn check_path(path: &Path, shown: &Path, force: bool, need_folder: bool) -> Result<()> {
    if path.file_name().is_none() {
        bail!("output path {} has no file name", shown.display());
    }
    match fs::symlink_metadata(path) {
        Ok(meta) => {
            if !force {
                bail!(
                    "output file {} exists; pass --force to overwrite it",
                    shown.display()
                );
            }
            if !meta.file_type().is_file() {
                bail!(
                    "output path {} exists and is not a regular file (a folder, link, device or \
                     pipe); it is never replaced, even with --force",
                    shown.display()
                );
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) if !need_folder && e.kind() == std::io::ErrorKind::NotADirectory => {}
        Err(e) => {
            return Err(e)
                .with_context(|| format!("cannot inspect output path {}", shown.display()))
        }
    }
    let dir = parent_dir(path);
    if need_folder && !dir.is_dir() {
        bail!(
            "the folder {} of output file {} does not exist",
            dir.display(),
            shown.display()
        );
    }
    Ok(())
}

fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The final move of a written temporary file: with `force` a `rename` (which replaces), without it
/// one that fails when `path` exists.
fn move_into(tmp: &Path, path: &Path, force: bool) -> std::io::Result<()> {
    if force {
        fs::rename(tmp, path)
    } else {
        rename::rename_noreplace(tmp, path)
    }
}

/// Write `bytes` to `path` atomically under the rules of this module.
pub fn write_atomic(path: &Path, bytes: &[u8], force: bool) -> Result<()> {
    write_atomic_with(path, bytes, force, |from, to| move_into(from, to, force))
}

/// [`write_atomic`] with the final move `mv(temporary, path)` given (the tests make it fail or race).
fn write_atomic_with(
    path: &Path,
    bytes: &[u8],
    force: bool,
    mv: impl FnOnce(&Path, &Path) -> std::io::Result<()>,
) -> Result<()> {
    check_path(path, path, force, true)?;
    let file_name = path
        .file_name()
        .with_context(|| format!("output path {} has no file name", path.display()))?;
    let tmp = parent_dir(path).join(format!(
        ".{}.tmp-{}",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let (temporary, mut f) = Temporary::create(tmp.clone())?;
    f.write_all(bytes)
        .with_context(|| format!("cannot write {}", tmp.display()))?;
    f.sync_all().ok();
    drop(f);
    temporary.finish(path, mv).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists && !force {
            anyhow::anyhow!(
                "output file {} exists; pass --force to overwrite it (another run wrote it meanwhile)",
                path.display()
            )
        } else {
            anyhow::Error::new(e).context(format!("cannot move output into {}", path.display()))
        }
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("janus-output-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn refuses_existing_without_force_and_replaces_with_it() {
        let d = scratch("force");
        let p = d.join("a.csv");
        write_atomic(&p, b"one", false).unwrap();
        assert!(write_atomic(&p, b"two", false).is_err());
        assert_eq!(fs::read(&p).unwrap(), b"one");
        write_atomic(&p, b"two", true).unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn never_replaces_a_folder_or_a_link_even_with_force() {
        let d = scratch("nonregular");
        let sub = d.join("sub");
        fs::create_dir(&sub).unwrap();
        assert!(write_atomic(&sub, b"x", true).is_err());
        assert!(sub.is_dir());
        #[cfg(unix)]
        {
            let target = d.join("target.csv");
            fs::write(&target, b"keep").unwrap();
            let link = d.join("link.csv");
            std::os::unix::fs::symlink(&target, &link).unwrap();
            assert!(write_atomic(&link, b"x", true).is_err());
            assert!(fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink());
            assert_eq!(fs::read(&target).unwrap(), b"keep");
        }
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn checks_the_folder_before_writing_and_leaves_no_temporary_file() {
        let d = scratch("missing");
        let p = d.join("no-such-folder").join("a.csv");
        assert!(OutputFile::check(&p, false).is_err());
        assert!(write_atomic(&p, b"x", false).is_err());
        let left: Vec<_> = fs::read_dir(&d).unwrap().collect();
        assert!(left.is_empty());
        fs::remove_dir_all(&d).unwrap();
    }

    /// A rename that fails leaves neither the output nor the temporary file, and unregisters it; a
    /// leftover temporary file of the same name (an earlier process with this id) is replaced.
    #[test]
    fn a_failed_rename_leaves_no_temporary_file() {
        let d = scratch("rename");
        let p = d.join("a.csv");
        let e = write_atomic_with(&p, b"x", false, |_, _| {
            Err(std::io::Error::other("rename refused"))
        })
        .unwrap_err();
        assert!(format!("{e:#}").contains("rename refused"), "{e:#}");
        let left: Vec<_> = fs::read_dir(&d).unwrap().collect();
        assert!(left.is_empty(), "{left:?}");
        assert!(live().files.iter().all(|t| !t.starts_with(&d)));
        let stale = d.join(format!(".a.csv.tmp-{}", std::process::id()));
        fs::write(&stale, b"old partial output").unwrap();
        write_atomic(&p, b"new", false).unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"new");
        assert!(!stale.exists());
        fs::remove_dir_all(&d).unwrap();
    }

    /// Two runs writing one new file: the one that moves second fails (without `--force`) and leaves
    /// the first one's file.
    #[test]
    fn a_file_that_appears_during_the_run_is_not_replaced() {
        let d = scratch("race");
        let p = d.join("a.csv");
        let e = write_atomic_with(&p, b"second run", false, |from, to| {
            fs::write(to, b"first run")?;
            move_into(from, to, false)
        })
        .unwrap_err();
        assert!(format!("{e:#}").contains("exists; pass --force"), "{e:#}");
        assert_eq!(fs::read(&p).unwrap(), b"first run");
        let left: Vec<_> = fs::read_dir(&d).unwrap().collect();
        assert_eq!(left.len(), 1, "{left:?}");
        // With --force the later run replaces it.
        write_atomic_with(&p, b"forced", true, |from, to| move_into(from, to, true)).unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"forced");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn output_dir_checks_every_name_up_front() {
        let d = scratch("dir");
        fs::create_dir(d.join("out")).unwrap();
        let out = OutputDir::create(&d.join("out"), false).unwrap();
        fs::write(d.join("out").join("b.md"), b"old").unwrap();
        assert!(out.files(["a.csv", "b.md"]).is_err());
        assert!(!d.join("out").join("a.csv").exists());
        let file = d.join("plain");
        fs::write(&file, b"x").unwrap();
        assert!(OutputDir::create(&file, true).is_err());
        fs::remove_dir_all(&d).unwrap();
    }
}
