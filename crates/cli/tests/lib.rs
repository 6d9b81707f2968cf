//! janus-cli integration tests: the `janus` binary run as a process; one binary, one module per subject.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod commands;
