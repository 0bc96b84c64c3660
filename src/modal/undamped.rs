//! Kernel for the undamped constrained eigenproblem (R2 = 0, B̃ = 0), the
//! inner loop of design sweeps, on reusable workspaces.
//!
//! With Ã = L Lᵀ (Cholesky), Ĉ = L⁻¹ C̃ L⁻ᵀ and R̂ = R1 L⁻ᵀ, the constraint
//! R1 q = 0 becomes R̂ p = 0 with p = Lᵀ q. A Householder QR of R̂ᵀ gives an
//! orthonormal null-space basis Z (the trailing columns of Q), and
//! (s² Ã + C̃) q = −R1ᵀλ reduces to the symmetric standard problem
//! (Zᵀ Ĉ Z) y = ω² y of order N − Nλ (s = ±iω). This is the null-space
//! reduction of [`crate::modal`], but on fixed-size workspaces.
//!
//! The Cholesky factor, the triangular solves and the Householder QR are
//! written out on fixed workspaces: at N ≈ 15 the per-call setup of a
//! general library routine (allocation, dispatch, parallelism checks) costs
//! more than their arithmetic. The reduced symmetric eigenproblem is solved
//! by nalgebra through [`auxblade_dense::symmetric_eigen`] (a hand-written
//! tred2/tql2 was not 1.5× faster with eigenvectors; see that module). Its
//! matrices are the only allocations of a solve. Tests check every result
//! against faer.

use crate::constraints::assemble::SystemView;
use auxblade_dense::symmetric_eigen::SymmetricEigen;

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
    sym: SymmetricEigen,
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
            sym: SymmetricEigen::new(),
            k: z(n * n),
            beta: z(n),
        }
    }

    /// Eigenvalues μ = ω² (ascending) of the undamped constrained problem of
    /// `sys` (Ã, C̃ symmetric; R2 and B̃ are not read).
    /// With `vectors`, [`Workspace::vector`] then gives the q of each.
    pub fn solve(&mut self, sys: &SystemView<'_>, vectors: bool) -> Result<&[f64], FastError> {
        let (n, nl, a, c) = (sys.n, sys.n_lambda, sys.a, sys.c);
        let r1 = &sys.r1[..nl * n];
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
        self.sym.solve(m, &kk[..m * m], vectors).map_err(|_| FastError::NoConvergence)
    }

    /// q (length n) of eigenvalue `j` of the last [`Workspace::solve`] with
    /// `vectors`: q = L⁻ᵀ Q [0; y_j].
    pub fn vector(&mut self, n: usize, nl: usize, j: usize, q: &mut [f64]) {
        let (v, beta, l, y) = (&self.v, &self.beta, &self.l, self.sym.vector(j));
        for (i, qi) in q.iter_mut().enumerate().take(n) {
            *qi = if i < nl { 0.0 } else { y[i - nl] };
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

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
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
        let flat = crate::constraints::assemble::row_major;
        let mut ws = Workspace::new(n);
        let (fa, fc, fr1, zero) = (flat(&a), flat(&c), flat(&r1), vec![0.0; n * n]);
        let sys = SystemView { n, n_lambda: nl, a: &fa, b: &zero, c: &fc, r1: &fr1, r2: &zero };
        let mu: Vec<f64> = ws.solve(&sys, true).unwrap().to_vec();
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
