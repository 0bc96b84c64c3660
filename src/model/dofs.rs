//! Which generalized coordinates belong to which field: q = (q_v, q_w, q_φ)
//! in the order of Eq. (10). Every consumer of index ranges (energy
//! fractions, dominant families, diagnostics) asks a [`DofMap`] rather
//! than writing the ranges by hand.

use crate::model::basis::{Basis, Field};
use std::ops::Range;

/// The index range of every field in q.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DofMap {
    ranges: [Range<usize>; 3],
}

impl DofMap {
    /// The ranges of `basis`.
    pub fn new(basis: &Basis) -> DofMap {
        DofMap { ranges: Field::ALL.map(|f| basis.range(f)) }
    }

    /// From explicit ranges in field order (lag, flap, torsion).
    pub fn from_ranges(ranges: [Range<usize>; 3]) -> DofMap {
        DofMap { ranges }
    }

    /// The coordinates of field `f`.
    pub fn range(&self, f: Field) -> Range<usize> {
        self.ranges[f as usize].clone()
    }

    /// The three ranges in field order: lag (v), flap (w), torsion (φ).
    pub fn ranges(&self) -> &[Range<usize>; 3] {
        &self.ranges
    }

    /// How many coordinates field `f` has.
    pub fn len(&self, f: Field) -> usize {
        self.range(f).len()
    }

    /// Total number of coordinates N.
    pub fn n(&self) -> usize {
        self.ranges.iter().map(|r| r.len()).sum()
    }

    /// True when there are no coordinates.
    pub fn is_empty(&self) -> bool {
        self.n() == 0
    }
}
