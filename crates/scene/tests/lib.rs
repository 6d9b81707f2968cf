//! janus-scene's integration tests, one binary: the flow against the exact squirmer field, points
//! output, scene files and the concentration field, STL particles, surface fields.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test helpers outside #[test] functions

mod flow;
mod hostile;
mod limits;
mod points;
mod scene;
mod stl;
mod surface;
