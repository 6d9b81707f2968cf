//! Root package of the Janus validation suite.
//!
//! It holds no code of its own: it exists so that the workspace-wide integration tests (`tests/`) and the
//! criterion benchmarks (`benches/`) have a package to live in. The crates are re-exported for them.

pub use janus_mesh as mesh;
pub use janus_series as series;
