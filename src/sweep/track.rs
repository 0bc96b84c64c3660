//! Mode tracking between neighbouring sweep points.
//!
//! Modes at point p are matched to the modes of its predecessor by solving
//! an assignment problem (Hungarian algorithm) on the cost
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
    // |s| of each mode once, not per pair (hypot was 3 % of a sweep).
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

/// Minimum-cost assignment of rows to columns (rectangular allowed):
/// returns for each row its column, or `None`. O(n³) Hungarian algorithm
/// with potentials (written out here because the available crates need
/// integer weights; the problem is at most a few dozen modes).
pub fn assign(cost: &[Vec<f64>]) -> Vec<Option<usize>> {
    let rows = cost.len();
    let cols = cost.first().map(|r| r.len()).unwrap_or(0);
    if rows == 0 || cols == 0 {
        return vec![None; rows];
    }
    // Square up with dummy entries of large cost.
    let n = rows.max(cols);
    let big = 1e6;
    let c = |i: usize, j: usize| if i < rows && j < cols { cost[i][j] } else { big };
    let inf = f64::INFINITY;
    let (mut u, mut v) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    let mut p = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    let (mut minv, mut used) = (vec![inf; n + 1], vec![false; n + 1]);
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        minv.fill(inf);
        used.fill(false);
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = c(i0 - 1, j - 1) - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![None; rows];
    for (j, &i) in p.iter().enumerate().skip(1) {
        if i >= 1 && i <= rows && j <= cols {
            out[i - 1] = Some(j - 1);
        }
    }
    out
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hungarian_finds_the_optimal_assignment() {
        // Brute force over all permutations of 5.
        let c: Vec<Vec<f64>> = vec![
            vec![4.0, 1.0, 3.0, 2.0, 9.0],
            vec![2.0, 0.0, 5.0, 3.0, 1.0],
            vec![3.0, 2.0, 2.0, 8.0, 4.0],
            vec![7.0, 6.0, 1.0, 0.5, 3.0],
            vec![1.0, 9.0, 4.0, 2.0, 2.0],
        ];
        let a = assign(&c);
        let total: f64 = a.iter().enumerate().map(|(i, j)| c[i][j.unwrap()]).sum();
        let mut best = f64::INFINITY;
        let mut perm = [0, 1, 2, 3, 4];
        fn permute(k: usize, p: &mut [usize; 5], c: &[Vec<f64>], best: &mut f64) {
            if k == 5 {
                *best = best.min((0..5).map(|i| c[i][p[i]]).sum());
                return;
            }
            for i in k..5 {
                p.swap(k, i);
                permute(k + 1, p, c, best);
                p.swap(k, i);
            }
        }
        permute(0, &mut perm, &c, &mut best);
        assert_eq!(total, best);
        // Rectangular: more rows than columns leaves one unassigned.
        let a = assign(&c[..5].iter().map(|r| r[..3].to_vec()).collect::<Vec<_>>());
        assert_eq!(a.iter().filter(|x| x.is_some()).count(), 3);
    }
}
