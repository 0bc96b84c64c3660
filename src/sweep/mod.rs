//! Design sweeps over parameter grids: the grid and its axes ([`grid`]),
//! one point's refill and solve ([`point`]), the parallel pipeline that
//! streams points out in order ([`pipeline`]), and mode tracking between
//! neighbouring points ([`track`]).

pub mod grid;
pub mod pipeline;
pub mod point;
pub mod table;
pub mod track;

pub use grid::*;
pub use pipeline::*;
pub use point::*;
