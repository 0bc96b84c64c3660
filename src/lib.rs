//! # auxblade
//!
//! Auxiliary conditions for rotor-blade dynamics, after "Unified Treatment
//! for Dealing with Auxiliary Conditions in Blade Dynamics": conditions
//! written as text compile to constraint rows R1 q + R2 q' = r (Eq. 2) and
//! root loads (Eq. 16) over a blade's generalized coordinates, imposed with
//! Lagrange multipliers and solved as the augmented pencil of Eq. (28).
//!
//! The data flow, one module per stage (docs/architecture.md):
//!
//! ```text
//! text ──grammar──▶ IR ──constraints──▶ rows [R1 R2 r], loads ──▶ System
//!                                   model: A, B, C (Eq. 1) ─────┘   │
//!                         modal: pencil (Eq. 28) → modes ◀──────────┘
//!                         sweep: grid → points → tracks
//! ```
//!
//! - [`model`]: the blade, its basis (Eq. 19), A, B, C and the recovery of
//!   resultants, and the [`model::DofMap`] of coordinate ranges;
//! - [`constraints`]: the compiled condition set and its assembly into a
//!   [`constraints::System`] (Eqs. 2, 16–18);
//! - [`modal`]: the eigen solution and the description of every mode;
//! - [`sweep`]: design sweeps over parameter grids and mode tracking;
//! - [`response`]: time response (generalized-α), frequency and periodic
//!   response, and probes;
//! - [`front`]: the front-end layer: a problem description and requests
//!   → reports and typed notices, one [`Error`] (what every caller solves
//!   and reports);
//! - [`rotor`]: N copies of a blade on a hub with declared coordinates,
//!   joined by rotor conditions and solved as one system;
//! - [`study`]: a whole problem, blade + conditions + overrides → modes,
//!   with warnings returned as values.
//!
//! The library never prints: warnings are values, errors are typed.
#![deny(clippy::print_stdout, clippy::print_stderr)]

// Lets code emitted by `constraint!` (which names `::auxblade::...`) work
// inside this crate too.
extern crate self as auxblade;

pub mod constraints;
pub mod elastodyn;
pub mod error;
pub mod front;
pub mod modal;
pub mod model;
pub mod response;
pub mod rotor;
pub mod study;
pub mod sweep;

pub use auxblade_macros::{constraint, include_constraints};
pub use constraints::ConstraintSet;
pub use error::Error;
pub use model::Blade;
pub use study::Study;
