//! Independent reference solutions. Nothing here shares code with the method
//! under test (basis, assembly, eigen): they exist to check it.
pub mod fe;
pub mod torsion_exact;
