//! Eigenvectors from the real Schur form: back-substitution on the
//! triangle (the second half of EISPACK `hqr2`), then back-transformation
//! by the accumulated similarity transformations.

use super::Order;

/// Complex division (xr + i xi) / (yr + i yi) without needless overflow.
fn cdiv(xr: f64, xi: f64, yr: f64, yi: f64) -> (f64, f64) {
    if yr.abs() > yi.abs() {
        let r = yi / yr;
        let d = yr + r * yi;
        ((xr + r * xi) / d, (xi - r * xr) / d)
    } else {
        let r = yr / yi;
        let d = yi + r * yr;
        ((r * xr + xi) / d, (r * xi - xr) / d)
    }
}

/// Σⱼ h[i, j] h[j, c] over j = l..=en for each column c of `cols`, with
/// four partial sums each (the sums of back-substitution are otherwise
/// bound by the latency of their additions).
#[inline(always)]
fn dot_columns<const C: usize>(h: &[f64], n: usize, i: usize, l: usize, en: usize, cols: [usize; C]) -> [f64; C] {
    let row = &h[i * n + l..=i * n + en];
    let mut acc = [[0.0; 4]; C];
    let mut chunks = row.chunks_exact(4);
    let mut j = l;
    for ch in &mut chunks {
        for (a, &c) in acc.iter_mut().zip(&cols) {
            for t in 0..4 {
                a[t] += ch[t] * h[(j + t) * n + c];
            }
        }
        j += 4;
    }
    let mut out = [0.0; C];
    for ((o, a), &c) in out.iter_mut().zip(&acc).zip(&cols) {
        let mut rest = 0.0;
        for (t, &x) in chunks.remainder().iter().enumerate() {
            rest += x * h[(j + t) * n + c];
        }
        *o = (a[0] + a[1]) + (a[2] + a[3]) + rest;
    }
    out
}

/// Eigenvectors of the real Schur form `h` by back-substitution (the second
/// half of EISPACK `hqr2`), overwriting its upper triangle: column j holds
/// the vector of a real eigenvalue j, columns j, j+1 the real and imaginary
/// parts of the vector of the pair member with positive imaginary part.
pub(super) fn back_substitute(n: impl Order, h: &mut [f64], wr: &[f64], wi: &[f64], norm: f64) {
    let n = n.get();
    let eps = f64::EPSILON;
    let (mut z, mut s, mut r) = (0.0, 0.0, 0.0);
    for en in (0..n).rev() {
        let p = wr[en];
        let q = wi[en];
        if q == 0.0 {
            // Real vector.
            let mut l = en;
            h[en * n + en] = 1.0;
            for i in (0..en).rev() {
                let w = h[i * n + i] - p;
                let ra = dot_columns::<1>(h, n, i, l, en, [en])[0];
                if wi[i] < 0.0 {
                    z = w;
                    s = ra;
                    continue;
                }
                l = i;
                if wi[i] == 0.0 {
                    h[i * n + en] = if w != 0.0 { -ra / w } else { -ra / (eps * norm) };
                } else {
                    // Solve the real 2×2 system of a pair block.
                    let x = h[i * n + i + 1];
                    let y = h[(i + 1) * n + i];
                    let q = (wr[i] - p) * (wr[i] - p) + wi[i] * wi[i];
                    let t = (x * s - z * ra) / q;
                    h[i * n + en] = t;
                    h[(i + 1) * n + en] = if x.abs() > z.abs() { (-ra - w * t) / x } else { (-s - y * t) / z };
                }
                // Overflow control.
                let t = h[i * n + en].abs();
                if (eps * t) * t > 1.0 {
                    for j in i..=en {
                        h[j * n + en] /= t;
                    }
                }
            }
        } else if q < 0.0 {
            // Complex vector of the pair (na, en); its last component is
            // imaginary, so the block is triangular.
            let na = en - 1;
            let mut l = na;
            if h[en * n + na].abs() > h[na * n + en].abs() {
                h[na * n + na] = q / h[en * n + na];
                h[na * n + en] = -(h[en * n + en] - p) / h[en * n + na];
            } else {
                let (cr, ci) = cdiv(0.0, -h[na * n + en], h[na * n + na] - p, q);
                h[na * n + na] = cr;
                h[na * n + en] = ci;
            }
            h[en * n + na] = 0.0;
            h[en * n + en] = 1.0;
            for i in (0..na).rev() {
                let [ra, sa] = dot_columns::<2>(h, n, i, l, en, [na, en]);
                let w = h[i * n + i] - p;
                if wi[i] < 0.0 {
                    z = w;
                    r = ra;
                    s = sa;
                    continue;
                }
                l = i;
                if wi[i] == 0.0 {
                    let (cr, ci) = cdiv(-ra, -sa, w, q);
                    h[i * n + na] = cr;
                    h[i * n + en] = ci;
                } else {
                    // Solve the complex 2×2 system of a pair block.
                    let x = h[i * n + i + 1];
                    let y = h[(i + 1) * n + i];
                    let mut vr = (wr[i] - p) * (wr[i] - p) + wi[i] * wi[i] - q * q;
                    let vi = (wr[i] - p) * 2.0 * q;
                    if vr == 0.0 && vi == 0.0 {
                        vr = eps * norm * (w.abs() + q.abs() + x.abs() + y.abs() + z.abs());
                    }
                    let (cr, ci) = cdiv(x * r - z * ra + q * sa, x * s - z * sa - q * ra, vr, vi);
                    h[i * n + na] = cr;
                    h[i * n + en] = ci;
                    if x.abs() > z.abs() + q.abs() {
                        h[(i + 1) * n + na] = (-ra - w * cr + q * ci) / x;
                        h[(i + 1) * n + en] = (-sa - w * ci - q * cr) / x;
                    } else {
                        let (cr, ci) = cdiv(-r - y * cr, -s - y * ci, z, q);
                        h[(i + 1) * n + na] = cr;
                        h[(i + 1) * n + en] = ci;
                    }
                }
                // Overflow control.
                let t = h[i * n + na].abs().max(h[i * n + en].abs());
                if (eps * t) * t > 1.0 {
                    for j in i..=en {
                        h[j * n + na] /= t;
                        h[j * n + en] /= t;
                    }
                }
            }
        }
    }
}

/// V ← V X with X the upper triangle of `h` left by [`back_substitute`]
/// (`v` column-major; columns are done last to first so each reads only
/// columns not yet overwritten).
pub(super) fn back_transform(n: impl Order, h: &[f64], v: &mut [f64]) {
    let n = n.get();
    for j in (0..n).rev() {
        let (left, right) = v.split_at_mut(j * n);
        let col = &mut right[..n];
        let d = h[j * n + j];
        col.iter_mut().for_each(|x| *x *= d);
        // Four columns at a time (one load and store of `col` for four
        // updates; the sums are still formed in order).
        let mut blocks = left.chunks_exact(4 * n);
        for (b, block) in (&mut blocks).enumerate() {
            let k = 4 * b;
            let t = [h[k * n + j], h[(k + 1) * n + j], h[(k + 2) * n + j], h[(k + 3) * n + j]];
            let (c0, rest) = block.split_at(n);
            let (c1, rest) = rest.split_at(n);
            let (c2, c3) = rest.split_at(n);
            for ((((x, &a), &b), &c), &e) in col.iter_mut().zip(c0).zip(c1).zip(c2).zip(c3) {
                *x = *x + t[0] * a + t[1] * b + t[2] * c + t[3] * e;
            }
        }
        let k0 = j - j % 4;
        for (k, y) in blocks.remainder().chunks_exact(n).enumerate().map(|(i, y)| (k0 + i, y)) {
            let t = h[k * n + j];
            if t != 0.0 {
                for (x, &y) in col.iter_mut().zip(y) {
                    *x += t * y;
                }
            }
        }
    }
}
