//! The blade and its unconstrained equations \[A\] q̈ + \[B\] q̇ + \[C\] q = f
//! (Eq. 1) over rigid plus cantilever generalized coordinates (Eq. 19),
//! computed once per blade: [`blade`] (properties), [`io`] (blade files:
//! format detection, the TOML, BModes and ElastoDyn readers with their
//! shared geometry checks, and TOML written back), [`quadrature`]
//! (Gauss–Legendre per smoothness interval),
//! [`basis`] (the shape functions), [`structural`] (A, B, C0, C2 by
//! quadrature), [`axial`] (the axial field of a blade that stretches),
//! [`axial_flex`] (its series in the compliance coordinate where EA varies),
//! [`bending_flex`] (the series weighted by the flexibility where the stiffness kinks or steps),
//! [`damping`] (structural damping as ElastoDyn applies it), [`recovery`] (resultants from q, Eqs. 11–14) and
//! [`DofMap`] (which coordinates belong to which field).

pub mod axial;
pub mod axial_flex;
pub mod basis;
pub mod bending_flex;
pub mod blade;
pub mod damping;
pub mod dofs;
pub mod io;
pub mod quadrature;
pub mod recovery;
pub mod structural;

pub use basis::Field;
pub use blade::Blade;
pub use dofs::{ComponentKind, DofMap};
pub use structural::StructuralModel;
