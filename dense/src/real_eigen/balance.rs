//! Balancing, EISPACK `balanc` without permutations.

use super::{sum_abs, Order};

/// EISPACK `balanc` without permutations: A ← D⁻¹ A D with D = diag(d) of
/// powers of two, until no row/column pair's off-diagonal 1-norm sum drops
/// by 5 % or more. The off-diagonal column and row norms (`c`, `r`) are
/// computed in one row-wise pass and then updated as rows and columns are
/// scaled; convergence is only accepted on freshly computed norms.
pub(super) fn balance(n: impl Order, a: &mut [f64], d: &mut [f64], c: &mut [f64], r: &mut [f64]) {
    let n = n.get();
    const RADIX: f64 = 2.0;
    d.fill(1.0);
    if n == 0 {
        return;
    }
    let mut fresh = false;
    let mut stale = true;
    // Every accepted step lowers the off-diagonal 1-norm by ≥ 5 % of a
    // row+column sum, so this terminates; the cap is only a safeguard.
    for _sweep in 0..100 {
        if stale {
            c.fill(0.0);
            for (i, row) in a.chunks_exact_mut(n).enumerate() {
                let diag = std::mem::replace(&mut row[i], 0.0);
                for (cj, x) in c.iter_mut().zip(row.iter()) {
                    *cj += x.abs();
                }
                r[i] = sum_abs(row);
                row[i] = diag;
            }
            fresh = true;
            stale = false;
        }
        let mut converged = true;
        for i in 0..n {
            let (c0, r0) = (c[i], r[i]);
            // (Updated norms may have drifted to ≤ 0 by cancellation.)
            if !(c0 > 0.0 && r0 > 0.0) {
                continue;
            }
            let s = c0 + r0;
            if !s.is_finite() {
                continue;
            }
            let mut cc = c0;
            let mut f = 1.0;
            let g = r0 / RADIX;
            while cc < g {
                f *= RADIX;
                cc *= RADIX * RADIX;
            }
            let g = r0 * RADIX;
            while cc >= g {
                f /= RADIX;
                cc /= RADIX * RADIX;
            }
            if (cc + r0) / f < 0.95 * s {
                converged = false;
                fresh = false;
                d[i] *= f;
                let g = 1.0 / f;
                let (gm1, fm1) = (g - 1.0, f - 1.0);
                for (x, cj) in a[i * n..(i + 1) * n].iter_mut().zip(c.iter_mut()) {
                    *cj += x.abs() * gm1;
                    *x *= g;
                }
                for (row, rj) in a.chunks_exact_mut(n).zip(r.iter_mut()) {
                    *rj += row[i].abs() * fm1;
                    row[i] *= f;
                }
                // (Exact: the diagonal entry is unchanged.)
                c[i] = c0 * f;
                r[i] = r0 * g;
            }
        }
        if converged {
            if fresh {
                break;
            }
            // Check on exact norms before stopping.
            stale = true;
        }
    }
}
