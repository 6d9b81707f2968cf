//! Subcommands run end to end.

mod pipe;
mod study;
