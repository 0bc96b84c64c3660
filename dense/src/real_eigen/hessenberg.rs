//! Reduction to upper Hessenberg form by stabilised elementary
//! similarity transformations (EISPACK `elmhes`), and the accumulated
//! transformation (`eltran`).

use super::Order;

/// Reduction to upper Hessenberg form by stabilised elementary similarity
/// transformations, Gaussian elimination with partial pivoting (EISPACK
/// `elmhes`): half the flops of a Householder reduction. The multipliers of step m
/// are left below the subdiagonal of column m − 1 and the pivot row in
/// `perm[m]`, for [`accumulate_elimination`].
pub(super) fn eliminate(n: impl Order, a: &mut [f64], perm: &mut [usize], y: &mut [f64]) {
    let n = n.get();
    for m in 1..n.saturating_sub(1) {
        // Pivot: the first entry of largest magnitude of column m − 1 on or
        // below row m (two interleaved searches, for a shorter chain).
        let (mut p0, mut p1) = (m, m + 1);
        let (mut x0, mut x1) = (a[m * n + m - 1].abs(), a[(m + 1) * n + m - 1].abs());
        let mut j = m + 2;
        while j + 1 < n {
            let (t0, t1) = (a[j * n + m - 1].abs(), a[(j + 1) * n + m - 1].abs());
            if t0 > x0 {
                (x0, p0) = (t0, j);
            }
            if t1 > x1 {
                (x1, p1) = (t1, j + 1);
            }
            j += 2;
        }
        if j < n && a[j * n + m - 1].abs() > x0 {
            (x0, p0) = (a[j * n + m - 1].abs(), j);
        }
        let piv = if x1 > x0 || (x1 == x0 && p1 < p0) { p1 } else { p0 };
        let x = a[piv * n + m - 1];
        perm[m] = piv;
        if piv != m {
            // Swap rows piv and m (columns m − 1..), then columns piv and m.
            let (top, bottom) = a.split_at_mut(piv * n);
            top[m * n + m - 1..(m + 1) * n].swap_with_slice(&mut bottom[m - 1..n]);
            for row in a.chunks_exact_mut(n) {
                row.swap(m, piv);
            }
        }
        if x == 0.0 {
            continue;
        }
        let inv = 1.0 / x;
        for i in m + 1..n {
            let t = a[i * n + m - 1] * inv;
            a[i * n + m - 1] = t;
            y[i] = t;
        }
        let ys = &y[m + 1..n];
        // A ← (L⁻¹ A) L with L = I + y e_mᵀ: row i −= yᵢ row m (i > m,
        // columns m..), then column m += Σᵢ yᵢ column i, fused row by row.
        let (top, rest) = a.split_at_mut((m + 1) * n);
        let pivot_row = &top[m * n + m..];
        // (Four rows at a time, sharing the loads of the pivot row and y.)
        let mut blocks = rest.chunks_exact_mut(4 * n);
        let mut yb = ys.chunks_exact(4);
        for (block, yb) in (&mut blocks).zip(&mut yb) {
            let mut it = block.chunks_exact_mut(n);
            let mut rows = [(); 4].map(|_| &mut it.next().unwrap()[m..]);
            for (row, &yi) in rows.iter_mut().zip(yb) {
                row[0] -= yi * pivot_row[0];
            }
            let d = axpy_dot4(&mut rows, yb, &pivot_row[1..], ys);
            for (row, d) in rows.iter_mut().zip(d) {
                row[0] += d;
            }
        }
        for (row, &yi) in blocks.into_remainder().chunks_exact_mut(n).zip(yb.remainder()) {
            let row = &mut row[m..];
            row[0] -= yi * pivot_row[0];
            row[0] += axpy_dot(&mut row[1..], yi, &pivot_row[1..], ys);
        }
        let mut blocks = top.chunks_exact_mut(4 * n);
        for block in &mut blocks {
            let mut it = block.chunks_exact_mut(n);
            let mut rows = [(); 4].map(|_| &mut it.next().unwrap()[m..]);
            let d = dot4(&rows, ys);
            for (row, d) in rows.iter_mut().zip(d) {
                row[0] += d;
            }
        }
        for row in blocks.into_remainder().chunks_exact_mut(n) {
            let (head, tail) = row.split_at_mut(m + 1);
            head[m] += dot(tail, ys);
        }
    }
}

/// rᵀy for four rows r (each `row[1..]`), two partial sums per row.
#[inline(always)]
fn dot4(rows: &[&mut [f64]; 4], y: &[f64]) -> [f64; 4] {
    let len = y.len();
    let rows = [&rows[0][1..=len], &rows[1][1..=len], &rows[2][1..=len], &rows[3][1..=len]];
    let mut acc = [[0.0; 2]; 4];
    let mut j = 0;
    while j + 2 <= len {
        for (a, row) in acc.iter_mut().zip(rows) {
            a[0] += row[j] * y[j];
            a[1] += row[j + 1] * y[j + 1];
        }
        j += 2;
    }
    if j < len {
        for (a, row) in acc.iter_mut().zip(rows) {
            a[0] += row[j] * y[j];
        }
    }
    acc.map(|a| a[0] + a[1])
}

/// For four rows r (each `row[1..]`): r ← r − aᵣ p, then rᵀy.
#[inline(always)]
fn axpy_dot4(rows: &mut [&mut [f64]; 4], a: &[f64], p: &[f64], y: &[f64]) -> [f64; 4] {
    let len = y.len();
    let p = &p[..len];
    let [r0, r1, r2, r3] = rows;
    let mut rows = [&mut r0[1..=len], &mut r1[1..=len], &mut r2[1..=len], &mut r3[1..=len]];
    let mut acc = [[0.0; 2]; 4];
    let mut j = 0;
    while j + 2 <= len {
        for ((s, row), &ar) in acc.iter_mut().zip(rows.iter_mut()).zip(a) {
            let u = row[j] - ar * p[j];
            let v = row[j + 1] - ar * p[j + 1];
            row[j] = u;
            row[j + 1] = v;
            s[0] += u * y[j];
            s[1] += v * y[j + 1];
        }
        j += 2;
    }
    if j < len {
        for ((s, row), &ar) in acc.iter_mut().zip(rows.iter_mut()).zip(a) {
            let u = row[j] - ar * p[j];
            row[j] = u;
            s[0] += u * y[j];
        }
    }
    acc.map(|s| s[0] + s[1])
}

/// x ← x − a p, then returns xᵀy (four partial sums, so that it vectorises).
fn axpy_dot(x: &mut [f64], a: f64, p: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let xc = x.chunks_exact_mut(4);
    let (pc, yc) = (p.chunks_exact(4), y.chunks_exact(4));
    let mut rest = 0.0;
    for ((x, &p), &y) in xc.into_remainder().iter_mut().zip(pc.remainder()).zip(yc.remainder()) {
        *x -= a * p;
        rest += *x * y;
    }
    for ((x, p), y) in x.chunks_exact_mut(4).zip(pc).zip(yc) {
        for k in 0..4 {
            x[k] -= a * p[k];
            acc[k] += x[k] * y[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}

/// Forms the transformation of [`eliminate`] in `v` (column-major),
/// EISPACK `eltran`.
pub(super) fn accumulate_elimination(n: impl Order, a: &[f64], perm: &[usize], v: &mut [f64]) {
    let n = n.get();
    v.fill(0.0);
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    for mp in (1..n.saturating_sub(1)).rev() {
        for i in mp + 1..n {
            v[mp * n + i] = a[i * n + mp - 1];
        }
        let i = perm[mp];
        if i != mp {
            for j in mp..n {
                v[j * n + mp] = v[j * n + i];
                v[j * n + i] = 0.0;
            }
            v[mp * n + i] = 1.0;
        }
    }
}

/// xᵀy with four independent partial sums, so that the loop vectorises.
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (xc, yc) = (x.chunks_exact(4), y.chunks_exact(4));
    let rest: f64 = xc.remainder().iter().zip(yc.remainder()).map(|(a, b)| a * b).sum();
    for (a, b) in xc.zip(yc) {
        for k in 0..4 {
            acc[k] += a[k] * b[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}
