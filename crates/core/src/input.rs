//! Text inputs read from files (CSV tables, case matrices, points, scenes), bounded.
//!
//! [`read_text`] reads a regular file or a pipe (a FIFO, `<(...)`, a redirected standard input) and
//! refuses everything else (a directory, a character device such as `/dev/zero` or a terminal, a
//! block device, a socket) before reading a byte. It reads line by line and stops at the first line
//! longer than [`InputLimits::max_line_bytes`] or once the text exceeds [`InputLimits::max_bytes`], so
//! an endless input costs at most the limit in memory. A line that is not UTF-8 is named by its number.
//!
//! Limits ([`InputLimits::default`]): [`MAX_INPUT_BYTES`] = 1 GiB of text, [`MAX_LINE_BYTES`] = 1 MiB
//! per line (a row of numbers takes under 1 KiB).
//!
//! Tested by: `crates/core/src/input.rs` (`devices_and_directories_are_refused_and_a_fifo_is_read`,
//! `a_line_or_a_text_over_its_limit_is_refused`, `text_is_read_whole_and_invalid_utf8_is_named`).

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Most bytes of one input text: 1 GiB.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;
/// Most bytes of one line of an input text (its newline included): 1 MiB.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// The bounds of [`read_text`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InputLimits {
    /// Most bytes of the whole text.
    pub max_bytes: u64,
    /// Most bytes of one line, its newline included.
    pub max_line_bytes: usize,
}

impl Default for InputLimits {
    fn default() -> Self {
        Self {
            max_bytes: MAX_INPUT_BYTES,
            max_line_bytes: MAX_LINE_BYTES,
        }
    }
}

/// Why an input text was refused. Every variant names the file.
#[derive(Debug, Error)]
pub enum InputError {
    /// The system refused to open or read the file.
    #[error("cannot read {}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
    /// Not a regular file nor a pipe.
    #[error("cannot read {}: it is {kind}, not a regular file or a pipe", path.display())]
    NotAFile {
        /// The file.
        path: PathBuf,
        /// What it is ("a directory", "a character device", ...).
        kind: &'static str,
    },
    /// A line longer than the limit.
    #[error("{}: line {line} is longer than {limit} bytes (the limit of one line)", path.display())]
    LineTooLong {
        /// The file.
        path: PathBuf,
        /// The line's number (1-based).
        line: usize,
        /// The limit in bytes.
        limit: usize,
    },
    /// A text longer than the limit.
    #[error("{}: the input exceeds {limit} bytes (the limit of an input text)", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit in bytes.
        limit: u64,
    },
    /// A line that is not UTF-8.
    #[error("{}: line {line} is not UTF-8 text", path.display())]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// The line's number (1-based).
        line: usize,
    },
}

/// What a file that is neither regular nor a pipe is, for [`InputError::NotAFile`]; `None` for a
/// regular file or a pipe.
fn refused_kind(meta: &std::fs::Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return None;
        }
        if t.is_char_device() {
            return Some("a character device");
        }
        if t.is_block_device() {
            return Some("a block device");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

/// The text of the file `path` (a regular file or a pipe), within `limits`.
pub fn read_text(path: &Path, limits: &InputLimits) -> Result<String, InputError> {
    let io = |e: std::io::Error| InputError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if let Some(kind) = refused_kind(&meta) {
        return Err(InputError::NotAFile {
            path: path.to_path_buf(),
            kind,
        });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    read_text_from(file, path, limits)
}

/// The text read from `reader` (named `path` in errors), within `limits`.
pub fn read_text_from(
    reader: impl Read,
    path: &Path,
    limits: &InputLimits,
) -> Result<String, InputError> {
    let mut reader = BufReader::new(reader);
    let mut text = String::new();
    let mut line = Vec::new();
    let mut number = 0usize;
    loop {
        line.clear();
        let cap = limits.max_line_bytes as u64 + 1;
        let n = reader
            .by_ref()
            .take(cap)
            .read_until(b'\n', &mut line)
            .map_err(|e| InputError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
        if n == 0 {
            return Ok(text);
        }
        number += 1;
        if n > limits.max_line_bytes {
            return Err(InputError::LineTooLong {
                path: path.to_path_buf(),
                line: number,
                limit: limits.max_line_bytes,
            });
        }
        if text.len() as u64 + n as u64 > limits.max_bytes {
            return Err(InputError::TooLarge {
                path: path.to_path_buf(),
                limit: limits.max_bytes,
            });
        }
        let s = std::str::from_utf8(&line).map_err(|_| InputError::NotUtf8 {
            path: path.to_path_buf(),
            line: number,
        })?;
        text.push_str(s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small(max_bytes: u64, max_line_bytes: usize) -> InputLimits {
        InputLimits {
            max_bytes,
            max_line_bytes,
        }
    }

    #[test]
    fn text_is_read_whole_and_invalid_utf8_is_named() {
        let p = Path::new("t.csv");
        for text in ["", "a", "a,b\n1,2\n", "a\r\n\n\u{feff}x\n3", "é,ü\n"] {
            let got = read_text_from(text.as_bytes(), p, &InputLimits::default()).unwrap();
            assert_eq!(got, text);
        }
        let e = read_text_from(&b"a\nb\n\xff\n"[..], p, &InputLimits::default()).unwrap_err();
        assert!(matches!(e, InputError::NotUtf8 { line: 3, .. }), "{e}");
    }

    #[test]
    fn a_line_or_a_text_over_its_limit_is_refused() {
        let p = Path::new("t.csv");
        // Exactly at the line limit (newline included) is read; one byte more is refused.
        assert_eq!(
            read_text_from(&b"abc\n"[..], p, &small(100, 4)).unwrap(),
            "abc\n"
        );
        let e = read_text_from(&b"ab\nabcd\n"[..], p, &small(100, 4)).unwrap_err();
        assert!(
            matches!(
                e,
                InputError::LineTooLong {
                    line: 2,
                    limit: 4,
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            e.to_string().contains("line 2 is longer than 4 bytes"),
            "{e}"
        );
        // An endless line without a newline is cut at the limit, not read to its end.
        let endless = std::io::repeat(0u8);
        let e = read_text_from(endless, p, &small(u64::MAX, 1000)).unwrap_err();
        assert!(matches!(e, InputError::LineTooLong { line: 1, .. }), "{e}");
        // Endless short lines stop at the total limit.
        let lines = std::io::repeat(b'\n');
        let e = read_text_from(lines, p, &small(10_000, 1000)).unwrap_err();
        assert!(
            matches!(e, InputError::TooLarge { limit: 10_000, .. }),
            "{e}"
        );
        assert_eq!(
            read_text_from(&b"12\n34\n"[..], p, &small(6, 3)).unwrap(),
            "12\n34\n"
        );
        assert!(read_text_from(&b"12\n34\n5"[..], p, &small(6, 3)).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn devices_and_directories_are_refused_and_a_fifo_is_read() {
        let limits = InputLimits::default();
        let e = read_text(Path::new("/dev/zero"), &limits).unwrap_err();
        assert!(
            matches!(
                e,
                InputError::NotAFile {
                    kind: "a character device",
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("/dev/zero"), "{e}");
        let dir = std::env::temp_dir();
        let e = read_text(&dir, &limits).unwrap_err();
        assert!(
            matches!(
                e,
                InputError::NotAFile {
                    kind: "a directory",
                    ..
                }
            ),
            "{e}"
        );
        let missing = dir.join("janus-core-input-test-no-such-file.csv");
        assert!(matches!(
            read_text(&missing, &limits),
            Err(InputError::Io { .. })
        ));
        // A named pipe is read to its end.
        let fifo = dir.join(format!("janus-core-input-test-{}.fifo", std::process::id()));
        let _ = std::fs::remove_file(&fifo);
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let path = fifo.clone();
            let writer = std::thread::spawn(move || std::fs::write(&path, "a,b\n1,2\n"));
            let got = read_text(&fifo, &limits);
            writer.join().unwrap().unwrap();
            std::fs::remove_file(&fifo).unwrap();
            assert_eq!(got.unwrap(), "a,b\n1,2\n");
        }
    }
}
