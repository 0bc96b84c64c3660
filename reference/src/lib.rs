//! # auxblade-reference
//!
//! Independent reference solutions for auxblade: the library's tests and the
//! `paper` report compare the generalized-coordinate / Lagrange-multiplier
//! method against them. Nothing here shares code with the method under test
//! (basis, assembly, eigen): they exist to check it. They read the blade
//! through [`auxblade::Blade`] and its section properties only.
//!
//! - [`fe`]: a finite-element model of the rotating blade (Hermite cubics
//!   for flap and lag, quadratic torsion elements), root conditions built in
//!   kinematically, joints as double nodes;
//! - [`torsion_exact`]: the exact complex eigenvalues of a uniform torsion
//!   bar with a root spring and damper.
//!
//! Not part of auxblade's public API: a dev-dependency of `auxblade` and a
//! dependency of `auxblade-cli`.

pub mod fe;
pub mod torsion_exact;
