//! Subcommands run end to end.

mod concurrent;
mod interrupt;
mod limits;
mod messages;
mod pipe;
mod shard;
mod study;
mod validate;
