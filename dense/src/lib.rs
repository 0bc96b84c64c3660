//! # auxblade-dense
//!
//! Small dense linear algebra for the inner loops of auxblade, with no blade
//! knowledge: problems of order 12–40 solved thousands of times, on reusable
//! buffers, without allocating. Modules are named by the problem they solve,
//! as faer names its modules by decomposition:
//!
//! - [`symmetric_eigen`]: S v = μ v for symmetric S (Householder
//!   tridiagonalisation and implicit QL);
//! - [`real_eigen`]: A x = λ x for real nonsymmetric A (balancing,
//!   Hessenberg reduction, Francis double-shift QR, eigenvectors);
//! - [`assignment`]: minimum-cost one-to-one matching (Hungarian algorithm);
//! - [`qz`]: the generalized problem A x = λ B x, a shell over faer's QZ
//!   (instantiated here for its overflow checks; see the module).
//!
//! Each kernel is tested on its defining identities with faer as the
//! oracle, and each is kept by hand only where it measured faster than
//! nalgebra and faer at these sizes (docs/performance.md).

pub mod assignment;
pub mod qz;
pub mod real_eigen;
pub mod symmetric_eigen;
