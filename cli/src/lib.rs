//! # auxblade-cli
//!
//! The `auxblade` command line over the library's [`auxblade::Study`]:
//! arguments ([`args`]), commands ([`cli`]), the one error type and its
//! exit codes ([`error`]), output formats
//! ([`formats`]: table, JSON, CSV), the one way output is written
//! ([`output`]), sweeps with streamed output ([`sweep`]) and their shards
//! ([`shard`]: `--shard I/N`, `merge`), time and
//! frequency response ([`respond`]),
//! plots ([`plot`], [`sweep_plot`]), the paper's Sec. IV report
//! ([`paper`]) and diagnostics rendered once with miette
//! ([`diagnostics`]). `main` is thin: it parses, calls [`cli::run`] and
//! maps [`cli::CliError`] to an exit code.

pub mod args;
pub mod cli;
pub mod diagnostics;
pub mod error;
pub mod formats;
pub mod load;
pub mod output;
pub mod paper;
pub mod plot;
pub mod respond;
pub mod shard;
pub mod sweep;
pub mod sweep_plot;
