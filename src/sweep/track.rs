//! Mode tracking between neighbouring sweep points.
//!
//! Modes at point p are matched to the modes of its predecessor by solving
//! an assignment problem ([`auxblade_dense::assignment`], the Hungarian
//! algorithm) on the cost
//!
//! cost_ij = (1 − MAC_ij) + 4·|s_i − s_j| / (|s_i| + |s_j| + s_ref),
//!
//! with MAC_ij = |q_iᴴ q_j|² / (q_iᴴq_i · q_jᴴq_j) and s_ref = 2 % of the
//! largest |s| at the two points, so that matches follow both the shape and
//! the continuity of the eigenvalue; a match costing more than
//! [`MAX_COST`] starts a new track instead. Track ids are stable along the
//! sweep: each curve of a Campbell diagram or Fig. 2 keeps one id through
//! crossings and veerings.

use crate::sweep::{PointMode, PointResult};
use auxblade_dense::assignment::assign;

/// Above this a pair is not the same mode.
pub const MAX_COST: f64 = 2.5;

/// MAC(a, b) = |aᴴb|² / (aᴴa · bᴴb), 0 for a zero vector.
pub fn mac(a: &[faer::c64], b: &[faer::c64]) -> f64 {
    let mut ab = faer::c64::new(0.0, 0.0);
    let (mut aa, mut bb) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += x.conj() * y;
        aa += x.norm_sqr();
        bb += y.norm_sqr();
    }
    if aa == 0.0 || bb == 0.0 {
        0.0
    } else {
        ab.norm_sqr() / (aa * bb)
    }
}

/// Cost matrix between the modes of two points.
pub fn cost(prev: &PointResult, next: &PointResult) -> Vec<Vec<f64>> {
    let sref = prev.modes.iter().chain(&next.modes).map(|m| m.s.norm()).fold(0.0, f64::max) * 0.02 + 1e-12;
    // MAC as in [`mac`], with each vector's norm computed once, not per pair.
    let norm2 = |q: &[faer::c64]| q.iter().map(|x| x.norm_sqr()).sum::<f64>();
    let nb: Vec<f64> = (0..next.modes.len()).map(|j| norm2(next.q(j))).collect();
    // |s| of each mode once, not per pair (hypot per pair is 3 % of a sweep).
    let sb: Vec<f64> = next.modes.iter().map(|b| b.s.norm()).collect();
    prev.modes
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let (qa, aa, sa) = (prev.q(i), norm2(prev.q(i)), a.s.norm());
            next.modes
                .iter()
                .enumerate()
                .zip(nb.iter().zip(&sb))
                .map(|((j, b), (&bb, &sbj))| {
                    let ds = (a.s - b.s).norm() / (sa + sbj + sref);
                    let mut ab = faer::c64::new(0.0, 0.0);
                    for (x, y) in qa.iter().zip(next.q(j)) {
                        ab += x.conj() * y;
                    }
                    let m = if aa == 0.0 || bb == 0.0 { 0.0 } else { ab.norm_sqr() / (aa * bb) };
                    (1.0 - m) + 4.0 * ds
                })
                .collect()
        })
        .collect()
}

/// For each mode of `next`, the index of the mode of `prev` it continues,
/// or `None` (no match below [`MAX_COST`]). Independent of track ids, so the
/// matches of many points can be computed in parallel.
pub fn matches(prev: &PointResult, next: &PointResult) -> Vec<Option<usize>> {
    let c = cost(prev, next);
    let mut out = vec![None; next.modes.len()];
    for (i, j) in assign(&c).iter().enumerate() {
        if let Some(j) = *j {
            if c[i][j] <= MAX_COST {
                out[j] = Some(i);
            }
        }
    }
    out
}

/// Give the modes of `next` the track ids of the `prev` modes they continue
/// (`m` from [`matches`](fn@matches)); the others get fresh ids from `next_id`.
pub fn apply(prev: &[PointMode], next: &mut [PointMode], m: &[Option<usize>], next_id: &mut usize) {
    for (mode, src) in next.iter_mut().zip(m) {
        mode.track = match src {
            Some(i) => prev[*i].track,
            None => {
                *next_id += 1;
                Some(*next_id - 1)
            }
        };
    }
}

/// Give the modes of `next` track ids from `prev` (already tracked).
pub fn link(prev: &PointResult, next: &mut PointResult, next_id: &mut usize) {
    let m = matches(prev, next);
    apply(&prev.modes, &mut next.modes, &m, next_id);
}

/// Fresh ids for the first point.
pub fn start(modes: &mut [PointMode], next_id: &mut usize) {
    for m in modes {
        m.track = Some(*next_id);
        *next_id += 1;
    }
}
