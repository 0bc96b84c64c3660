//! Auxiliary conditions: the compiled set ([`set`]: conditions and loads as
//! linear forms over field quantities, with their parameters) and its
//! assembly against a blade model ([`assemble`](mod@assemble): the rows R1, R2, r of
//! Eq. 2 and the load updates Ã, B̃, C̃ of Eqs. 16–18).

pub mod assemble;
pub mod lint;
pub mod set;

pub use assemble::{assemble, AssembleError, System};
pub use set::*;
