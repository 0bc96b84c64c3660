//! # auxblade
//!
//! Auxiliary conditions for rotor-blade dynamics, after "Unified Treatment
//! for Dealing with Auxiliary Conditions in Blade Dynamics": conditions
//! written as text compile to constraint rows R1 q + R2 q' = r (Eq. 2) and
//! root loads (Eq. 16) over a blade's generalized coordinates, imposed with
//! Lagrange multipliers and solved as the augmented pencil of Eq. (28).

// Lets code emitted by `constraint!` (which names `::auxblade::...`) work
// inside this crate too.
extern crate self as auxblade;

pub mod assemble;
pub mod basis;
pub mod blade;
#[cfg(feature = "text")]
pub mod cli;
pub mod conditions;
pub mod damped;
#[cfg(feature = "text")]
pub mod diagnostics;
pub mod eigen;
pub mod fast;
#[cfg(feature = "text")]
pub mod output;
pub mod plot;
pub mod recovery;
pub mod reference;
#[cfg(feature = "text")]
pub mod report;
pub mod schur;
pub mod shapes;
pub mod structural;
pub mod sweep;
#[cfg(feature = "text")]
pub mod sweep_cli;
#[cfg(feature = "text")]
pub mod sweep_plot;
pub mod track;

pub use auxblade_macros::{constraint, include_constraints};
pub use blade::Blade;
pub use conditions::ConstraintSet;
