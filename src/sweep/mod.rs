//! Design sweeps over parameter grids ([`run`]) with mode tracking between
//! neighbouring points ([`track`]).

pub mod run;
pub mod track;

pub use run::*;
