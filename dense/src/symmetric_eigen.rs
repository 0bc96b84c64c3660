//! Symmetric eigenproblem S v = μ v for small dense matrices (n ≲ 40), in
//! two steps on caller-owned buffers (no allocation):
//!
//! 1. [`tridiagonalize`]: Householder reduction S = Q T Qᵀ to a symmetric
//!    tridiagonal T (EISPACK `tred2`), Q accumulated when vectors are wanted;
//! 2. [`tridiagonal_ql`]: implicit QL iteration with Wilkinson shifts on T
//!    (EISPACK `tql2`), giving T = Y Λ Yᵀ and, accumulated, V = Q Y,
//!    eigenvalues ascending.
//!
//! The iteration follows JAMA's `EigenvalueDecomposition`, with libm's
//! overflow-safe `hypot` replaced by a plain square root: at these sizes
//! `hypot` dominated the run time, and callers pass matrices already scaled
//! by a Cholesky factor, far from overflow.
//!
//! Kept by hand rather than calling a library because it is measurably
//! faster at the sizes this project solves (n = 12–40): see
//! docs/performance.md, "Hand-written kernels against nalgebra and faer".
//! Tests check the defining identities (S V = V Λ, VᵀV = I, S = V Λ Vᵀ)
//! with faer as the oracle for the eigenvalues.

/// The QL iteration did not converge in 30 iterations for some eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NoConvergence;

impl std::fmt::Display for NoConvergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the QL iteration did not converge")
    }
}

impl std::error::Error for NoConvergence {}

/// Householder tridiagonalisation of the symmetric `a` (n×n row-major, in
/// place; EISPACK tred2). On exit `d` is the diagonal, `e[1..]` the
/// subdiagonal and, with `vectors`, `a` holds the orthogonal transformation.
pub fn tridiagonalize(n: usize, a: &mut [f64], d: &mut [f64], e: &mut [f64], vectors: bool) {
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

/// Implicit QL on the tridiagonal (d, e) from [`tridiagonalize`] (EISPACK tql2);
/// eigenvalues ascending in `d`, eigenvectors in the columns of `a`.
pub fn tridiagonal_ql(n: usize, a: &mut [f64], d: &mut [f64], e: &mut [f64], vectors: bool) -> Result<(), NoConvergence> {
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
                    return Err(NoConvergence);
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

    fn random_symmetric(n: usize, seed: &mut u64) -> Mat<f64> {
        let m = Mat::<f64>::from_fn(n, n, |_, _| lcg(seed));
        Mat::from_fn(n, n, |i, j| m[(i, j)] + m[(j, i)])
    }

    fn solve(s: &Mat<f64>, vectors: bool) -> (Vec<f64>, Vec<f64>) {
        let n = s.nrows();
        let mut a: Vec<f64> = (0..n * n).map(|k| s[(k / n, k % n)]).collect();
        let (mut d, mut e) = (vec![0.0; n], vec![0.0; n]);
        tridiagonalize(n, &mut a, &mut d, &mut e, vectors);
        tridiagonal_ql(n, &mut a, &mut d, &mut e, vectors).unwrap();
        (d, a)
    }

    #[test]
    fn eigenvalues_match_faer_on_random_symmetric_matrices() {
        let mut seed = 7;
        for n in [1usize, 2, 3, 7, 12, 25, 40] {
            let s = random_symmetric(n, &mut seed);
            let want = s.self_adjoint_eigenvalues(Side::Lower).unwrap();
            for vectors in [false, true] {
                let (d, _) = solve(&s, vectors);
                for i in 0..n {
                    assert!((d[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()), "n={n} i={i}: {} vs {}", d[i], want[i]);
                }
                assert!(d.windows(2).all(|w| w[0] <= w[1]), "n={n}: not ascending");
            }
        }
    }

    #[test]
    fn eigenpairs_satisfy_the_defining_identities() {
        // S V = V Λ, VᵀV = I and S = V Λ Vᵀ (reconstruction).
        let mut seed = 19;
        for n in [2usize, 5, 12, 24, 40] {
            let s = random_symmetric(n, &mut seed);
            let (d, v) = solve(&s, true);
            let vm = Mat::<f64>::from_fn(n, n, |i, j| v[i * n + j]);
            let lam = Mat::<f64>::from_fn(n, n, |i, j| if i == j { d[i] } else { 0.0 });
            let scale = s.norm_l2();
            let av = &s * &vm - &vm * &lam;
            assert!(av.norm_l2() <= 1e-13 * scale * n as f64, "n={n}: ‖SV − VΛ‖ = {:e}", av.norm_l2());
            let orth = vm.transpose() * &vm - Mat::<f64>::identity(n, n);
            assert!(orth.norm_l2() <= 1e-13 * n as f64, "n={n}: ‖VᵀV − I‖ = {:e}", orth.norm_l2());
            let rec = &vm * &lam * vm.transpose() - &s;
            assert!(rec.norm_l2() <= 1e-13 * scale * n as f64, "n={n}: ‖VΛVᵀ − S‖ = {:e}", rec.norm_l2());
        }
    }

    #[test]
    fn known_spectra() {
        // Diagonal: itself, ascending. The 1-D Laplacian tridiag(-1, 2, -1):
        // μ_k = 2 − 2 cos(kπ/(n+1)).
        let n = 9;
        let diag = Mat::<f64>::from_fn(n, n, |i, j| if i == j { (n - i) as f64 } else { 0.0 });
        let (d, _) = solve(&diag, true);
        for (i, di) in d.iter().enumerate() {
            assert_eq!(*di, (i + 1) as f64);
        }
        let lap = Mat::<f64>::from_fn(n, n, |i, j| match i.abs_diff(j) {
            0 => 2.0,
            1 => -1.0,
            _ => 0.0,
        });
        let (d, _) = solve(&lap, false);
        for (k, dk) in d.iter().enumerate() {
            let want = 2.0 - 2.0 * (((k + 1) as f64) * std::f64::consts::PI / (n + 1) as f64).cos();
            assert!((dk - want).abs() < 1e-14, "k={k}: {dk} vs {want}");
        }
    }
}
