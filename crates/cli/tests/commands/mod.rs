//! Subcommands run end to end.

mod limits;
mod pipe;
mod study;
mod validate;
