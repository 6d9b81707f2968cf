//! janus-bem integration tests: one binary, one module per subject; the exact answers come from
//! janus-exact.

#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod bem;
mod stokes;
