//! One module per top-level subcommand.

pub mod bem;
pub mod bem_flow;
pub mod brownian;
pub mod dynamics;
pub mod field;
pub mod merge;
pub mod mesh;
pub mod series;
pub mod study;
pub mod validate;
