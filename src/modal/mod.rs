//! Modes of the constrained blade: the finite eigenvalues of the augmented
//! pencil of Eq. (28) ([`solve`](mod@solve)), by the null-space reduction
//! ([`null_space`], with [`undamped`] the kernel of sweeps), the damped
//! reduction ([`damped`]) or QZ on the whole pencil ([`pencil`]), with
//! springs far stiffer than the blade split off ([`stiff`]), each mode described
//! once ([`describe`]: frequency, damping, energy fractions, family) and
//! its shape recovered along the span ([`shapes`]). The errors of every
//! path are in [`error`]; the pieces the solve paths share (the scaled
//! condition rows, the norm, the dominant family) in `common`; both
//! depend on no other module here.

pub mod blocks;
mod common;
pub mod damped;
pub mod describe;
pub mod error;
pub mod null_space;
pub mod pencil;
pub mod shapes;
pub mod solve;
pub mod stiff;
pub mod undamped;
pub mod warning;

pub use describe::{Family, FamilyRef, PerFamily};
pub use error::EigenError;
pub use solve::*;
pub use warning::SolveWarning;
