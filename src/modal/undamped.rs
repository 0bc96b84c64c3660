//! Allocation-free kernel for the undamped constrained eigenproblem
//! (R2 = 0, B̃ = 0), the inner loop of design sweeps.
//!
//! With Ã = L Lᵀ (Cholesky), Ĉ = L⁻¹ C̃ L⁻ᵀ and R̂ = R1 L⁻ᵀ, the constraint
//! R1 q = 0 becomes R̂ p = 0 with p = Lᵀ q. A Householder QR of R̂ᵀ gives an
//! orthonormal null-space basis Z (the trailing columns of Q), and
//! (s² Ã + C̃) q = −R1ᵀλ reduces to the symmetric standard problem
//! (Zᵀ Ĉ Z) y = ω² y of order N − Nλ (s = ±iω). This is the null-space
//! reduction of [`crate::modal`], but on fixed-size workspaces.
//!
//! Written by hand rather than calling faer: at N ≈ 15 the per-call setup of
//! a general library routine (allocation, dispatch, parallelism checks)
//! costs more than the arithmetic, and design sweeps need ≈ µs per point.
//! The tridiagonalisation and implicit QL iteration follow EISPACK's
//! tred2/tql2 (as in JAMA), with `hypot` replaced by a plain square root
//! (libm's overflow-safe hypot dominated the run time; the entries here are
//! scaled by Ã and far from overflow). Tests check every result against faer.

/// Reusable work arrays for problems up to `n` coordinates.
#[derive(Debug, Clone)]
pub struct Workspace {
    n: usize,
    l: Vec<f64>,
    c: Vec<f64>,
    r: Vec<f64>,
    v: Vec<f64>,
    hv: Vec<f64>,
    tmp: Vec<f64>,
    d: Vec<f64>,
    e: Vec<f64>,
    k: Vec<f64>,
    beta: Vec<f64>,
}

/// Why the kernel could not solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum FastError {
    #[error("Ã is not positive definite")]
    MassNotDefinite,
    #[error("condition rows are linearly dependent")]
    Dependent,
    #[error("the QL iteration did not converge")]
    NoConvergence,
}

impl Workspace {
    pub fn new(n: usize) -> Workspace {
        let z = |m: usize| vec![0.0; m];
        Workspace {
            n,
            l: z(n * n),
            c: z(n * n),
            r: z(n * n),
            v: z(n * n),
            hv: z(n * n),
            tmp: z(n),
            d: z(n),
            e: z(n),
            k: z(n * n),
            beta: z(n),
        }
    }

    /// Eigenvalues μ = ω² (ascending) of the undamped constrained problem,
    /// with `a`, `c` (N×N, row-major, symmetric) and `r1` (Nλ×N row-major).
    /// With `vectors`, [`Workspace::vector`] then gives the q of each.
    pub fn solve(&mut self, n: usize, a: &[f64], c: &[f64], nl: usize, r1: &[f64], vectors: bool) -> Result<&[f64], FastError> {
        assert!(n <= self.n && nl < n, "workspace too small");
        let m = n - nl;
        // Cholesky Ã = L Lᵀ (lower, row-major).
        let l = &mut self.l;
        for i in 0..n {
            for j in 0..=i {
                let mut s = a[i * n + j];
                for k in 0..j {
                    s -= l[i * n + k] * l[j * n + k];
                }
                if i == j {
                    if s <= 0.0 || !s.is_finite() {
                        return Err(FastError::MassNotDefinite);
                    }
                    l[i * n + i] = s.sqrt();
                } else {
                    l[i * n + j] = s / l[j * n + j];
                }
            }
        }
        // Y = L⁻¹ C (columns by forward substitution), stored in tmp matrix hv.
        let (cw, hv) = (&mut self.c, &mut self.hv);
        for col in 0..n {
            for i in 0..n {
                let mut s = c[i * n + col];
                for k in 0..i {
                    s -= l[i * n + k] * hv[k * n + col];
                }
                hv[i * n + col] = s / l[i * n + i];
            }
        }
        // Ĉ = L⁻¹ Yᵀ.
        for col in 0..n {
            for i in 0..n {
                let mut s = hv[col * n + i];
                for k in 0..i {
                    s -= l[i * n + k] * cw[k * n + col];
                }
                cw[i * n + col] = s / l[i * n + i];
            }
        }
        // R̂ = R1 L⁻ᵀ: each row solves L x = r, stored as rows of `r`.
        let rw = &mut self.r;
        for row in 0..nl {
            let mut norm = 0.0;
            for i in 0..n {
                let mut s = r1[row * n + i];
                for k in 0..i {
                    s -= l[i * n + k] * rw[row * n + k];
                }
                let x = s / l[i * n + i];
                rw[row * n + i] = x;
                norm += x * x;
            }
            let norm = norm.sqrt();
            if norm == 0.0 || !norm.is_finite() {
                return Err(FastError::Dependent);
            }
            for i in 0..n {
                rw[row * n + i] /= norm;
            }
        }
        // Householder QR of R̂ᵀ; apply each reflector to Ĉ from both sides.
        // Reflector k: H = I − β v vᵀ, v stored in row k of `v`.
        let (v, beta, tmp) = (&mut self.v, &mut self.beta, &mut self.tmp);
        for k in 0..nl {
            let mut alpha = 0.0;
            for i in k..n {
                alpha += rw[k * n + i] * rw[k * n + i];
            }
            let alpha = alpha.sqrt();
            if alpha < 1e-10 {
                return Err(FastError::Dependent);
            }
            let x0 = rw[k * n + k];
            let sgn = if x0 >= 0.0 { 1.0 } else { -1.0 };
            for i in 0..n {
                v[k * n + i] = if i < k { 0.0 } else { rw[k * n + i] };
            }
            v[k * n + k] += sgn * alpha;
            let vv: f64 = (k..n).map(|i| v[k * n + i] * v[k * n + i]).sum();
            beta[k] = 2.0 / vv;
            let b = beta[k];
            // Later constraint rows (columns of R̂ᵀ): x ← H x.
            for j in k + 1..nl {
                let dot: f64 = (k..n).map(|i| v[k * n + i] * rw[j * n + i]).sum();
                for i in k..n {
                    rw[j * n + i] -= b * dot * v[k * n + i];
                }
            }
            // Ĉ ← H Ĉ H.
            for col in 0..n {
                let dot: f64 = (k..n).map(|i| v[k * n + i] * cw[i * n + col]).sum();
                tmp[col] = b * dot;
            }
            for i in k..n {
                for col in 0..n {
                    cw[i * n + col] -= v[k * n + i] * tmp[col];
                }
            }
            for row in 0..n {
                let dot: f64 = (k..n).map(|i| cw[row * n + i] * v[k * n + i]).sum();
                let t = b * dot;
                for i in k..n {
                    cw[row * n + i] -= t * v[k * n + i];
                }
            }
        }
        // Reduced K: trailing m×m block (symmetrised) into `k`.
        let kk = &mut self.k;
        for i in 0..m {
            for j in 0..m {
                kk[i * m + j] = 0.5 * (cw[(nl + i) * n + nl + j] + cw[(nl + j) * n + nl + i]);
            }
        }
        let (d, e) = (&mut self.d[..m], &mut self.e[..m]);
        tred2(m, &mut kk[..m * m], d, e, vectors);
        tql2(m, &mut kk[..m * m], d, e, vectors)?;
        Ok(&self.d[..m])
    }

    /// q (length n) of eigenvalue `j` of the last [`Workspace::solve`] with
    /// `vectors`: q = L⁻ᵀ Q [0; y_j].
    pub fn vector(&mut self, n: usize, nl: usize, j: usize, q: &mut [f64]) {
        let m = n - nl;
        let (v, beta, l, kk) = (&self.v, &self.beta, &self.l, &self.k);
        for (i, qi) in q.iter_mut().enumerate().take(n) {
            *qi = if i < nl { 0.0 } else { kk[(i - nl) * m + j] };
        }
        for k in (0..nl).rev() {
            let dot: f64 = (k..n).map(|i| v[k * n + i] * q[i]).sum();
            for i in k..n {
                q[i] -= beta[k] * dot * v[k * n + i];
            }
        }
        // Lᵀ q = p (back substitution).
        for i in (0..n).rev() {
            let mut s = q[i];
            for k in i + 1..n {
                s -= l[k * n + i] * q[k];
            }
            q[i] = s / l[i * n + i];
        }
    }
}

/// Householder tridiagonalisation of the symmetric `a` (n×n row-major, in
/// place; EISPACK tred2). On exit `d` is the diagonal, `e[1..]` the
/// subdiagonal and, with `vectors`, `a` holds the orthogonal transformation.
fn tred2(n: usize, a: &mut [f64], d: &mut [f64], e: &mut [f64], vectors: bool) {
    let idx = |i: usize, j: usize| i * n + j;
    for j in 0..n {
        d[j] = a[idx(n - 1, j)];
    }
    for i in (1..n).rev() {
        let mut scale = 0.0;
        let mut h = 0.0;
        for dk in d.iter().take(i) {
            scale += dk.abs();
        }
        if scale == 0.0 {
            e[i] = d[i - 1];
            for j in 0..i {
                d[j] = a[idx(i - 1, j)];
                a[idx(i, j)] = 0.0;
                a[idx(j, i)] = 0.0;
            }
        } else {
            for dk in d.iter_mut().take(i) {
                *dk /= scale;
                h += *dk * *dk;
            }
            let mut f = d[i - 1];
            let mut g = h.sqrt();
            if f > 0.0 {
                g = -g;
            }
            e[i] = scale * g;
            h -= f * g;
            d[i - 1] = f - g;
            for ej in e.iter_mut().take(i) {
                *ej = 0.0;
            }
            for j in 0..i {
                f = d[j];
                a[idx(j, i)] = f;
                g = e[j] + a[idx(j, j)] * f;
                for k in j + 1..i {
                    g += a[idx(k, j)] * d[k];
                    e[k] += a[idx(k, j)] * f;
                }
                e[j] = g;
            }
            f = 0.0;
            for j in 0..i {
                e[j] /= h;
                f += e[j] * d[j];
            }
            let hh = f / (h + h);
            for j in 0..i {
                e[j] -= hh * d[j];
            }
            for j in 0..i {
                f = d[j];
                g = e[j];
                for k in j..i {
                    a[idx(k, j)] -= f * e[k] + g * d[k];
                }
                d[j] = a[idx(i - 1, j)];
                a[idx(i, j)] = 0.0;
            }
        }
        d[i] = h;
    }
    if vectors {
        for i in 0..n.saturating_sub(1) {
            a[idx(n - 1, i)] = a[idx(i, i)];
            a[idx(i, i)] = 1.0;
            let h = d[i + 1];
            if h != 0.0 {
                for k in 0..=i {
                    d[k] = a[idx(k, i + 1)] / h;
                }
                for j in 0..=i {
                    let mut g = 0.0;
                    for k in 0..=i {
                        g += a[idx(k, i + 1)] * a[idx(k, j)];
                    }
                    for k in 0..=i {
                        a[idx(k, j)] -= g * d[k];
                    }
                }
            }
            for k in 0..=i {
                a[idx(k, i + 1)] = 0.0;
            }
        }
        for j in 0..n {
            d[j] = a[idx(n - 1, j)];
            a[idx(n - 1, j)] = 0.0;
        }
        a[idx(n - 1, n - 1)] = 1.0;
    } else {
        // Without accumulation d[j] must still be the diagonal: tred2 keeps
        // it in a[i][i] before the accumulation pass.
        for (j, dj) in d.iter_mut().enumerate() {
            *dj = a[idx(j, j)];
        }
    }
    e[0] = 0.0;
}

/// Implicit QL on the tridiagonal (d, e) from [`tred2`] (EISPACK tql2);
/// eigenvalues ascending in `d`, eigenvectors in the columns of `a`.
fn tql2(n: usize, a: &mut [f64], d: &mut [f64], e: &mut [f64], vectors: bool) -> Result<(), FastError> {
    for i in 1..n {
        e[i - 1] = e[i];
    }
    e[n - 1] = 0.0;
    let mut f = 0.0;
    let mut tst1: f64 = 0.0;
    let eps = f64::EPSILON;
    for l in 0..n {
        tst1 = tst1.max(d[l].abs() + e[l].abs());
        let mut m = l;
        while m < n {
            if e[m].abs() <= eps * tst1 {
                break;
            }
            m += 1;
        }
        if m > l {
            let mut iter = 0;
            loop {
                iter += 1;
                if iter > 60 {
                    return Err(FastError::NoConvergence);
                }
                let mut g = d[l];
                let mut p = (d[l + 1] - g) / (2.0 * e[l]);
                let mut r = (p * p + 1.0).sqrt();
                if p < 0.0 {
                    r = -r;
                }
                d[l] = e[l] / (p + r);
                d[l + 1] = e[l] * (p + r);
                let dl1 = d[l + 1];
                let mut h = g - d[l];
                for di in d.iter_mut().take(n).skip(l + 2) {
                    *di -= h;
                }
                f += h;
                p = d[m];
                let (mut c, mut c2, mut c3) = (1.0, 1.0, 1.0);
                let el1 = e[l + 1];
                let (mut s, mut s2) = (0.0, 0.0);
                for i in (l..m).rev() {
                    c3 = c2;
                    c2 = c;
                    s2 = s;
                    g = c * e[i];
                    h = c * p;
                    r = (p * p + e[i] * e[i]).sqrt();
                    e[i + 1] = s * r;
                    s = e[i] / r;
                    c = p / r;
                    p = c * d[i] - s * g;
                    d[i + 1] = h + s * (c * g + s * d[i]);
                    if vectors {
                        for k in 0..n {
                            h = a[k * n + i + 1];
                            a[k * n + i + 1] = s * a[k * n + i] + c * h;
                            a[k * n + i] = c * a[k * n + i] - s * h;
                        }
                    }
                }
                p = -s * s2 * c3 * el1 * e[l] / dl1;
                e[l] = s * p;
                d[l] = c * p;
                if e[l].abs() <= eps * tst1 {
                    break;
                }
            }
        }
        d[l] += f;
        e[l] = 0.0;
    }
    // Selection sort, ascending, with the vectors.
    for i in 0..n.saturating_sub(1) {
        let mut k = i;
        let mut p = d[i];
        for (j, &dj) in d.iter().enumerate().take(n).skip(i + 1) {
            if dj < p {
                k = j;
                p = dj;
            }
        }
        if k != i {
            d[k] = d[i];
            d[i] = p;
            if vectors {
                for j in 0..n {
                    a.swap(j * n + i, j * n + k);
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Mat, Side};

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    }

    #[test]
    fn tridiagonal_ql_matches_faer_on_random_symmetric_matrices() {
        let mut seed = 7;
        for n in [1usize, 2, 3, 7, 12, 25] {
            let m = Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
            let s = Mat::from_fn(n, n, |i, j| m[(i, j)] + m[(j, i)]);
            let want = s.self_adjoint_eigenvalues(Side::Lower).unwrap();
            for vectors in [false, true] {
                let mut a: Vec<f64> = (0..n * n).map(|k| s[(k / n, k % n)]).collect();
                let (mut d, mut e) = (vec![0.0; n], vec![0.0; n]);
                tred2(n, &mut a, &mut d, &mut e, vectors);
                tql2(n, &mut a, &mut d, &mut e, vectors).unwrap();
                for i in 0..n {
                    assert!((d[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()), "n={n} i={i}: {} vs {}", d[i], want[i]);
                }
                if vectors {
                    // Defining identity: S v = μ v for every column.
                    for j in 0..n {
                        for i in 0..n {
                            let sv: f64 = (0..n).map(|k| s[(i, k)] * a[k * n + j]).sum();
                            assert!((sv - d[j] * a[i * n + j]).abs() < 1e-11, "n={n} vector {j}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn constrained_kernel_satisfies_the_defining_identity() {
        // (C − μ A) q ∈ range(R1ᵀ) and R1 q = 0, for random SPD A and rows.
        let mut seed = 11;
        let (n, nl) = (15usize, 4usize);
        let g = Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
        let a = &g * g.transpose() + Mat::<f64>::identity(n, n) * 0.5;
        let h = Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
        let c = &h + h.transpose();
        let r1 = Mat::<f64>::from_fn(nl, n, |_, _| lcg(&mut seed));
        let flat = |m: &Mat<f64>| -> Vec<f64> { (0..m.nrows() * m.ncols()).map(|k| m[(k / m.ncols(), k % m.ncols())]).collect() };
        let mut ws = Workspace::new(n);
        let mu: Vec<f64> = ws.solve(n, &flat(&a), &flat(&c), nl, &flat(&r1), true).unwrap().to_vec();
        assert_eq!(mu.len(), n - nl);
        let qr = r1.transpose().to_owned().qr();
        let qfull = qr.compute_Q();
        for (j, &m) in mu.iter().enumerate() {
            let mut q = vec![0.0; n];
            ws.vector(n, nl, j, &mut q);
            let qm = Mat::from_fn(n, 1, |i, _| q[i]);
            let res = &c * &qm - &a * &qm * m;
            // Project out range(R1ᵀ): the remainder must vanish.
            let proj = qfull.transpose() * &res;
            for i in nl..n {
                assert!(proj[(i, 0)].abs() < 1e-9 * (1.0 + m.abs()), "mode {j}: residual {}", proj[(i, 0)]);
            }
            let rq = &r1 * &qm;
            for i in 0..nl {
                assert!(rq[(i, 0)].abs() < 1e-10, "constraint {i} violated");
            }
        }
    }
}
