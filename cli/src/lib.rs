//! # auxblade-cli
//!
//! The `auxblade` command line over the library's front-end layer
//! ([`auxblade::front`]): arguments and value parsers ([`args`]), one file
//! per command ([`commands`]), the loader that turns arguments into the
//! library's problem and renders its errors and notices once ([`load`],
//! with [`diagnostics`] through miette), the one error type and its exit
//! codes ([`error`]), output formats ([`formats`]: table, JSON, CSV; a
//! sweep's rows in [`sweep`]), the one way output is written and the
//! inputs it never overwrites ([`output`]), shards' sidecars ([`shard`]),
//! plots ([`plot`], [`sweep_plot`]) and the paper's Sec. IV report
//! ([`paper`]). `main` is thin: it parses, calls [`commands::run`] and
//! maps [`error::CliError`] to an exit code.

pub mod args;
pub mod commands;
pub mod diagnostics;
pub mod error;
pub mod formats;
pub mod load;
pub mod output;
pub mod paper;
pub mod plot;
pub mod shard;
pub mod sweep;
pub mod sweep_plot;
