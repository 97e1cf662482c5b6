//! Subcommands of the `orphanfree` binary beyond the walk.

pub mod certify;
