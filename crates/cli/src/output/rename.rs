//! The two moves the output rules need beyond `rename(2)`, which silently replaces its target:
//! - [`rename_noreplace`]: move a file or folder to a path that does not exist, atomically; when the
//!   path exists (another run got there first) the move fails with [`ErrorKind::AlreadyExists`] and
//!   nothing changes. Linux `renameat2(RENAME_NOREPLACE)`; on a filesystem or system without it, a
//!   file is moved by `link` + `unlink` (the link fails on an existing path) and a folder by a check
//!   and a `rename` (atomic only against the check's own instant).
//! - [`exchange`]: swap two folders in one step, Linux `renameat2(RENAME_EXCHANGE)`; elsewhere, or on
//!   a filesystem without it, [`ErrorKind::Unsupported`] (the caller moves the old folder aside).
//!
//! Tested by: the unit tests below (no replace of a file or a folder, the exchange both ways) and
//! `crates/cli/tests/commands/concurrent.rs` (two runs into one file: exactly one wins).

use std::io::{self, ErrorKind};
use std::path::Path;

/// Whether a `renameat2` error says that this filesystem or kernel lacks the flag.
#[cfg(target_os = "linux")]
fn flag_unsupported(e: rustix::io::Errno) -> bool {
    use rustix::io::Errno;
    e == Errno::INVAL || e == Errno::NOSYS || e == Errno::NOTSUP
}

/// Move `from` to `to`; fail with [`ErrorKind::AlreadyExists`] (changing nothing) when `to` exists.
pub fn rename_noreplace(from: &Path, to: &Path) -> io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        use rustix::fs::{renameat_with, RenameFlags, CWD};
        match renameat_with(CWD, from, CWD, to, RenameFlags::NOREPLACE) {
            Ok(()) => return Ok(()),
            Err(e) if flag_unsupported(e) => {}
            Err(e) => return Err(e.into()),
        }
    }
    if std::fs::symlink_metadata(from)?.is_file() {
        match std::fs::hard_link(from, to) {
            Ok(()) => return std::fs::remove_file(from),
            Err(e) if e.kind() == ErrorKind::AlreadyExists => return Err(e),
            // A filesystem without hard links: the checked rename below.
            Err(_) => {}
        }
    }
    match std::fs::symlink_metadata(to) {
        Ok(_) => Err(io::Error::new(
            ErrorKind::AlreadyExists,
            format!("{} exists", to.display()),
        )),
        Err(e) if e.kind() == ErrorKind::NotFound => std::fs::rename(from, to),
        Err(e) => Err(e),
    }
}

/// Swap the folders `a` and `b` atomically; [`ErrorKind::Unsupported`] where that cannot be done.
pub fn exchange(a: &Path, b: &Path) -> io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        use rustix::fs::{renameat_with, RenameFlags, CWD};
        match renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE) {
            Ok(()) => Ok(()),
            Err(e) if flag_unsupported(e) => Err(ErrorKind::Unsupported.into()),
            Err(e) => Err(e.into()),
        }
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = (a, b);
        Err(ErrorKind::Unsupported.into())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use std::fs;

    #[test]
    fn never_replaces_a_file_or_a_folder() {
        let d = tempfile::tempdir().unwrap();
        let (a, b) = (d.path().join("a"), d.path().join("b"));
        fs::write(&a, b"new").unwrap();
        fs::write(&b, b"old").unwrap();
        let e = rename_noreplace(&a, &b).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::AlreadyExists, "{e}");
        assert_eq!(fs::read(&b).unwrap(), b"old");
        assert_eq!(fs::read(&a).unwrap(), b"new");
        let (fa, fb) = (d.path().join("fa"), d.path().join("fb"));
        fs::create_dir(&fa).unwrap();
        fs::create_dir(&fb).unwrap();
        assert_eq!(
            rename_noreplace(&fa, &fb).unwrap_err().kind(),
            ErrorKind::AlreadyExists
        );
        let c = d.path().join("c");
        rename_noreplace(&a, &c).unwrap();
        assert_eq!(fs::read(&c).unwrap(), b"new");
        assert!(!a.exists());
    }

    #[test]
    fn exchange_swaps_two_folders() {
        let d = tempfile::tempdir().unwrap();
        let (a, b) = (d.path().join("a"), d.path().join("b"));
        fs::create_dir(&a).unwrap();
        fs::create_dir(&b).unwrap();
        fs::write(a.join("x"), b"in a").unwrap();
        fs::write(b.join("y"), b"in b").unwrap();
        match exchange(&a, &b) {
            Ok(()) => {
                assert_eq!(fs::read(b.join("x")).unwrap(), b"in a");
                assert_eq!(fs::read(a.join("y")).unwrap(), b"in b");
                assert!(!a.join("x").exists() && !b.join("y").exists());
            }
            Err(e) => assert_eq!(e.kind(), ErrorKind::Unsupported, "{e}"),
        }
    }
}
