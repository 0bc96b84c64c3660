//! Minimum-cost assignment (the linear assignment problem): given
//! cost_ij for rows i and columns j, find the one-to-one matching of rows to
//! columns that minimises Σ cost_i,σ(i). Used to track modes between
//! neighbouring sweep points.
//!
//! The O(n³) Hungarian algorithm with row and column potentials u, v (the
//! dual of the assignment LP: u_i + v_j ≤ cost_ij, tight on the matching).
//! Written out rather than taken from a crate: the crates on the registry
//! (e.g. `pathfinding`'s Kuhn–Munkres) need integer or `Ord` weights, and
//! these costs are floats; the problems have at most a few dozen rows.

/// Minimum-cost assignment of rows to columns (rectangular allowed):
/// returns for each row its column, or `None`. O(n³) Hungarian algorithm
/// with potentials (written out here because the available crates need
/// integer weights; the problem is at most a few dozen modes).
pub fn assign(cost: &[Vec<f64>]) -> Vec<Option<usize>> {
    let rows = cost.len();
    let cols = cost.first().map(Vec::len).unwrap_or(0);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_optimal_assignment_against_brute_force() {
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

    #[test]
    fn random_square_and_rectangular_problems_match_brute_force() {
        // Defining property: no permutation costs less.
        let mut seed = 3u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / ((1u64 << 53) as f64)
        };
        fn best(k: usize, cols: usize, used: &mut Vec<bool>, c: &[Vec<f64>]) -> f64 {
            if k == c.len() {
                return 0.0;
            }
            let mut b = f64::INFINITY;
            for j in 0..cols {
                if !used[j] {
                    used[j] = true;
                    b = b.min(c[k][j] + best(k + 1, cols, used, c));
                    used[j] = false;
                }
            }
            b
        }
        for (rows, cols) in [(1, 1), (3, 3), (4, 6), (6, 6), (7, 7)] {
            for _ in 0..20 {
                let c: Vec<Vec<f64>> = (0..rows).map(|_| (0..cols).map(|_| rnd()).collect()).collect();
                let a = assign(&c);
                let mut seen = vec![false; cols];
                for j in a.iter().map(|j| j.expect("every row assigned when rows <= cols")) {
                    assert!(!seen[j], "column {j} assigned twice");
                    seen[j] = true;
                }
                let total: f64 = a.iter().enumerate().map(|(i, j)| c[i][j.unwrap()]).sum();
                let want = best(0, cols, &mut vec![false; cols], &c);
                assert!((total - want).abs() < 1e-12, "{rows}x{cols}: {total} vs optimum {want}");
            }
        }
        assert!(assign(&[]).is_empty());
        assert_eq!(assign(&[vec![], vec![]]), vec![None, None]);
    }
}
