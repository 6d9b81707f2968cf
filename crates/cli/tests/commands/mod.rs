//! Subcommands run end to end.

mod checks_first;
mod concurrent;
mod inputs;
mod interrupt;
mod limits;
mod messages;
mod pipe;
mod shard;
mod study;
mod validate;
