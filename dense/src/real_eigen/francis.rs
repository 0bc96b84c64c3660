//! Francis double-shift QR iteration on a Hessenberg matrix (EISPACK
//! `hqr` / `hqr2`): the eigenvalues, and with vectors the real Schur form
//! and its accumulated transformations.

use super::{Order, SchurError};

/// Range of p² + q² + r² in which the reflector of a QR step needs no
/// scaling: its largest component squared is then a normal number.
const SAFE_MIN: f64 = 1e-280;
const SAFE_MAX: f64 = 1e280;

/// Francis double-shift QR iteration on the Hessenberg `h` (EISPACK
/// `hqr` / `hqr2`, as in JAMA). With `VECTORS` the whole matrix is updated
/// (leaving the real Schur form, with the eigenvalue shifts added back on
/// the diagonal) and the transformations accumulate into `v`; without, each
/// sweep touches only the active unreduced block.
pub(super) fn francis<const VECTORS: bool>(
    n: impl Order,
    h: &mut [f64],
    wr: &mut [f64],
    wi: &mut [f64],
    v: &mut [f64],
    norm: f64,
) -> Result<(), SchurError> {
    let n = n.get();
    let eps = f64::EPSILON;
    let max_sweeps = 30 * n.max(10);
    let mut sweeps = 0;
    let mut exshift = 0.0;
    let mut iter = 0;
    // Rows/columns top.. have converged; `en` is the last active index.
    let mut top = n;
    while top > 0 {
        let en = top - 1;
        // Look for a single small subdiagonal element.
        let mut l = en;
        while l > 0 {
            let mut s = h[(l - 1) * n + l - 1].abs() + h[l * n + l].abs();
            if s == 0.0 {
                s = norm;
            }
            // (≤ so that an all-zero block, s = norm = 0, deflates.)
            if h[l * n + l - 1].abs() <= eps * s {
                break;
            }
            l -= 1;
        }
        if l == en {
            // One root found.
            h[en * n + en] += exshift;
            wr[en] = h[en * n + en];
            wi[en] = 0.0;
            top -= 1;
            iter = 0;
            continue;
        }
        let na = en - 1;
        if l == na {
            // Two roots found.
            let w = h[en * n + na] * h[na * n + en];
            let p = (h[na * n + na] - h[en * n + en]) / 2.0;
            let q = p * p + w;
            let mut z = q.abs().sqrt();
            h[en * n + en] += exshift;
            h[na * n + na] += exshift;
            let x = h[en * n + en];
            if q >= 0.0 {
                // Real pair.
                z = if p >= 0.0 { p + z } else { p - z };
                wr[na] = x + z;
                wr[en] = if z != 0.0 { x - w / z } else { x + z };
                wi[na] = 0.0;
                wi[en] = 0.0;
                if VECTORS {
                    // Rotate the 2×2 block to upper triangular.
                    let x = h[en * n + na];
                    let s = x.abs() + z.abs();
                    let (p, q) = (x / s, z / s);
                    let r = (p * p + q * q).sqrt();
                    let (p, q) = (p / r, q / r);
                    for j in na..n {
                        let z = h[na * n + j];
                        h[na * n + j] = q * z + p * h[en * n + j];
                        h[en * n + j] = q * h[en * n + j] - p * z;
                    }
                    for i in 0..=en {
                        let z = h[i * n + na];
                        h[i * n + na] = q * z + p * h[i * n + en];
                        h[i * n + en] = q * h[i * n + en] - p * z;
                    }
                    let (c0, c1) = v[na * n..(en + 1) * n].split_at_mut(n);
                    for (a, b) in c0.iter_mut().zip(c1.iter_mut()) {
                        let z = *a;
                        *a = q * z + p * *b;
                        *b = q * *b - p * z;
                    }
                }
            } else {
                // Complex pair, positive imaginary part first.
                wr[na] = x + p;
                wr[en] = x + p;
                wi[na] = z;
                wi[en] = -z;
            }
            top -= 2;
            iter = 0;
            continue;
        }

        // No convergence yet: one double-shift sweep on rows/columns l..=en.
        sweeps += 1;
        if sweeps > max_sweeps {
            return Err(SchurError::NoConvergence);
        }
        let mut x = h[en * n + en];
        let mut y = h[na * n + na];
        let mut w = h[en * n + na] * h[na * n + en];
        // Exceptional shifts every ten sweeps without a deflation.
        let exceptional = iter > 0 && iter % 10 == 0;
        if exceptional && iter % 30 != 0 {
            // Wilkinson's ad hoc shift.
            exshift += x;
            for i in 0..=en {
                h[i * n + i] -= x;
            }
            let s = h[en * n + na].abs() + h[na * n + en - 2].abs();
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        }
        if exceptional && iter % 30 == 0 {
            // MATLAB's ad hoc shift.
            let s = (y - x) / 2.0;
            let s = s * s + w;
            if s > 0.0 {
                let mut s = s.sqrt();
                if y < x {
                    s = -s;
                }
                let s = x - w / ((y - x) / 2.0 + s);
                for i in 0..=en {
                    h[i * n + i] -= s;
                }
                exshift += s;
                x = 0.964;
                y = x;
                w = x;
            }
        }
        iter += 1;

        // Look for two consecutive small subdiagonal elements. The test is
        // homogeneous in the first column (p, q, r) of the step, so it is
        // made on h₂₁ (p, q, r), without a division.
        let mut m = en - 2;
        while m > l {
            let z = h[m * n + m];
            let h21 = h[(m + 1) * n + m];
            let rr = x - z;
            let ss = y - z;
            let p = (rr * ss - w) + h[m * n + m + 1] * h21;
            let q = (h[(m + 1) * n + m + 1] - z - rr - ss) * h21;
            let r = h[(m + 2) * n + m + 1] * h21;
            let lhs = h[m * n + m - 1].abs() * (q.abs() + r.abs());
            let rhs = eps * (p.abs() * (h[(m - 1) * n + m - 1].abs() + z.abs() + h[(m + 1) * n + m + 1].abs()));
            if lhs < rhs {
                break;
            }
            m -= 1;
        }
        let z = h[m * n + m];
        let rr = x - z;
        let ss = y - z;
        let (p, q, r) =
            ((rr * ss - w) / h[(m + 1) * n + m] + h[m * n + m + 1], h[(m + 1) * n + m + 1] - z - rr - ss, h[(m + 2) * n + m + 1]);
        for i in m + 2..en + 1 {
            h[i * n + i - 2] = 0.0;
            if i > m + 2 {
                h[i * n + i - 3] = 0.0;
            }
        }

        // Double QR step on rows l..=en and columns m..=en, software
        // pipelined: each step first updates the entries that the next
        // reflector depends on, then computes that reflector (a square root
        // and two divisions of long latency), then does the rest of its
        // updates, which overlap with it.
        let jend = if VECTORS { n } else { en + 1 };
        let istart = if VECTORS { 0 } else { l };
        let mut next = Reflector::new(p, q, r);
        for k in m..en {
            let Some(t) = next else {
                next = if k + 1 < en { Reflector::at(h, n, k + 1, en) } else { None };
                continue;
            };
            if k != m {
                h[k * n + k - 1] = t.beta;
            } else if l != m {
                h[k * n + k - 1] = -h[k * n + k - 1];
            }
            let Reflector { x, y, z, q, r, .. } = t;
            let iend = en.min(k + 3) + 1;
            if k + 1 < en {
                // The 3×4 block of rows k..=k+2 from the left, then rows
                // k+1..=k+3 of columns k..=k+2 from the right, with one
                // scalar load and store per entry (see `scalar_fence`).
                let split = (k + 4).min(jend);
                {
                    let (r0, rest) = h[k * n..(k + 3) * n].split_at_mut(n);
                    let (r1, r2) = rest.split_at_mut(n);
                    for j in k..split {
                        let (a, b, c) = (r0[j], r1[j], r2[j]);
                        let p = a + q * b + r * c;
                        r0[j] = a - p * x;
                        r1[j] = b - p * y;
                        r2[j] = c - p * z;
                        scalar_fence();
                    }
                }
                for i in (k + 1..iend).rev() {
                    let e = &mut h[i * n + k..i * n + k + 3];
                    let e0 = e[0];
                    scalar_fence();
                    let e1 = e[1];
                    scalar_fence();
                    let e2 = e[2];
                    let p = x * e0 + y * e1 + z * e2;
                    e[0] = e0 - p;
                    scalar_fence();
                    e[1] = e1 - p * q;
                    scalar_fence();
                    e[2] = e2 - p * r;
                }
                next = Reflector::at(h, n, k + 1, en);
                // The rest: rows k..=k+2 right of column k+3, rows above
                // k+1 of columns k..=k+2, and the transformations.
                let (r0, rest) = h[k * n..(k + 3) * n].split_at_mut(n);
                let (r1, r2) = rest.split_at_mut(n);
                // (From an even column, so that the vector loads of the next
                // step match the stores of this one; see `scalar_fence`.)
                let mut j0 = split;
                if j0 % 2 == 1 && j0 < jend {
                    let (a, b, c) = (r0[j0], r1[j0], r2[j0]);
                    let p = a + q * b + r * c;
                    r0[j0] = a - p * x;
                    r1[j0] = b - p * y;
                    r2[j0] = c - p * z;
                    scalar_fence();
                    j0 += 1;
                }
                reflect3(&mut r0[j0..jend], &mut r1[j0..jend], &mut r2[j0..jend], [1.0, q, r, x, y, z]);
                for i in (istart..k + 1).rev() {
                    let e = &mut h[i * n + k..i * n + k + 3];
                    let p = x * e[0] + y * e[1] + z * e[2];
                    e[0] -= p;
                    e[1] -= p * q;
                    e[2] -= p * r;
                }
                if VECTORS {
                    let (c0, rest) = v[k * n..(k + 3) * n].split_at_mut(n);
                    let (c1, c2) = rest.split_at_mut(n);
                    reflect3(c0, c1, c2, [x, y, z, 1.0, q, r]);
                }
            } else {
                let (r0, r1) = h[k * n..(k + 2) * n].split_at_mut(n);
                reflect2(&mut r0[k..jend], &mut r1[k..jend], [1.0, q, x, y]);
                for i in (istart..iend).rev() {
                    let e = &mut h[i * n + k..i * n + k + 2];
                    let p = x * e[0] + y * e[1];
                    e[0] -= p;
                    e[1] -= p * q;
                }
                if VECTORS {
                    let (c0, c1) = v[k * n..(k + 2) * n].split_at_mut(n);
                    reflect2(c0, c1, [x, y, 1.0, q]);
                }
                next = None;
            }
        }
    }
    Ok(())
}

/// The Householder reflector I − (x, y, z)ᵀ (1, q, r) of one QR step,
/// which maps its first column (p, q, r) to (β, 0, 0).
#[derive(Clone, Copy)]
struct Reflector {
    beta: f64,
    x: f64,
    y: f64,
    z: f64,
    q: f64,
    r: f64,
}

impl Reflector {
    /// None for a zero column (the step is skipped).
    #[inline(always)]
    fn new(mut p: f64, mut q: f64, mut r: f64) -> Option<Reflector> {
        // The column is used unscaled when its squared norm is safely
        // representable (the reflector is scale invariant), saving three
        // divisions on the critical path; otherwise it is scaled as in
        // EISPACK.
        let mut scale = 1.0;
        let mut ss = p * p + q * q + r * r;
        if !(ss > SAFE_MIN && ss < SAFE_MAX) {
            scale = p.abs() + q.abs() + r.abs();
            if scale == 0.0 {
                return None;
            }
            p /= scale;
            q /= scale;
            r /= scale;
            ss = p * p + q * q + r * r;
        }
        let mut s = ss.sqrt();
        if p < 0.0 {
            s = -s;
        }
        p += s;
        let (inv_s, inv_p) = (1.0 / s, 1.0 / p);
        Some(Reflector { beta: -s * scale, x: p * inv_s, y: q * inv_s, z: r * inv_s, q: q * inv_p, r: r * inv_p })
    }

    /// The reflector of step k, from column k − 1 below the diagonal.
    #[inline(always)]
    fn at(h: &[f64], n: usize, k: usize, en: usize) -> Option<Reflector> {
        let r = if k != en - 1 { h[(k + 2) * n + k - 1] } else { 0.0 };
        Reflector::new(h[k * n + k - 1], h[(k + 1) * n + k - 1], r)
    }
}

/// Keeps the compiler from merging the neighbouring loads and stores on
/// either side into 16-byte vector ones (it emits no instruction). On the
/// critical path of a QR step each entry is written by one step and read by
/// the next with the window shifted by one column, so merged accesses
/// straddle earlier stores, store-to-load forwarding fails, and every step
/// waits for the previous one to retire; with scalar accesses the steps
/// overlap (≈ 10 % faster sweeps, and the reason for the even start of the
/// vectorised rest of each row update).
#[inline(always)]
fn scalar_fence() {
    std::sync::atomic::compiler_fence(std::sync::atomic::Ordering::SeqCst);
}

/// (a, b, c) ← (a, b, c) − (w₃, w₄, w₅) (w₀ a + w₁ b + w₂ c), elementwise
/// (a reflector applied to three rows or columns). As a function of its
/// own, so that the compiler knows the slices do not overlap.
#[inline(always)]
fn reflect3(a: &mut [f64], b: &mut [f64], c: &mut [f64], w: [f64; 6]) {
    let len = a.len();
    let (b, c) = (&mut b[..len], &mut c[..len]);
    for j in 0..len {
        let p = w[0] * a[j] + w[1] * b[j] + w[2] * c[j];
        a[j] -= p * w[3];
        b[j] -= p * w[4];
        c[j] -= p * w[5];
    }
}

/// As [`reflect3`] for two rows or columns.
#[inline(always)]
fn reflect2(a: &mut [f64], b: &mut [f64], w: [f64; 4]) {
    let len = a.len();
    let b = &mut b[..len];
    for j in 0..len {
        let p = w[0] * a[j] + w[1] * b[j];
        a[j] -= p * w[2];
        b[j] -= p * w[3];
    }
}
