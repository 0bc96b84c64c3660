//! The description of a mode, shared by single solves and sweeps: from an
//! eigenvalue s and its eigenvector q, the frequency |Im s|, the damping
//! ratio −Re s/|s|, the kinetic-energy fractions qᴴÃ_ff q / qᴴÃq over the
//! field blocks of Ã, and the dominant family.

use serde::Serialize;

/// Families for energy fractions and labels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Family {
    Lag,
    Flap,
    Torsion,
}

impl Family {
    /// The family with the largest of `e` = [lag, flap, torsion] (the last
    /// of equal ones, as `Iterator::max_by` picks).
    pub fn dominant(e: &[f64; 3]) -> Family {
        [Family::Lag, Family::Flap, Family::Torsion][(0..3).max_by(|&a, &b| e[a].total_cmp(&e[b])).unwrap_or(0)]
    }

    pub fn name(self) -> &'static str {
        match self {
            Family::Lag => "lag",
            Family::Flap => "flap",
            Family::Torsion => "torsion",
        }
    }
}
