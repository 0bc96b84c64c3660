//! Stiff springs in the undamped problem, without losing the soft modes.
//!
//! A spring `spring k on Q` adds k s sᵀ to C̃ (Eq. 16; s the row of Q at its
//! station). When k is far above the blade's own stiffness (1e15 is what
//! users type for "rigid"), C̃ = C + k s sᵀ cannot be formed in floating
//! point without losing C along s, and a symmetric eigen solver of the
//! reduced matrix has absolute errors of order u·k: the soft modes (those
//! the spring barely moves) are lost. [`crate::constraints::assemble`](mod@crate::constraints::assemble)
//! therefore keeps such springs out of C̃ ([`StiffSpring`]) and the
//! undamped kernel solves them here, in the reduced coordinates y of
//! [`crate::modal::undamped`] (Ã-orthonormal, constraint rows removed):
//!
//! ```text
//! (H₀ + Σᵢ kᵢ tᵢ tᵢᵀ) y = μ y,    H₀ = Zᵀ Ĉ Z,  tᵢ = Zᵀ L⁻¹ sᵢ.
//! ```
//!
//! With the QR factorisation T = [t₁ … t_r] = Q [R; 0] and QᵀH₀Q =
//! [E₁₁ Bᵀ; B A₂₂], the stiff block is D(μ) = E₁₁ + R K Rᵀ − μI and
//!
//! ```text
//! soft modes:   (A₂₂ − B D(μ)⁻¹ Bᵀ) y₂ = μ y₂,      y₁ = −D(μ)⁻¹ Bᵀ y₂
//! stiff modes:  (E₁₁ + R K Rᵀ − Bᵀ (A₂₂ − ν)⁻¹ B) y₁ = ν y₁,  y₂ = −(A₂₂ − ν)⁻¹ B y₁
//! ```
//!
//! where D⁻¹ is never formed from R K Rᵀ but as
//! R⁻ᵀ K^{-1/2} (I + K^{-1/2} R⁻¹ (E₁₁ − μ) R⁻ᵀ K^{-1/2})⁻¹ K^{-1/2} R⁻¹,
//! whose entries are O(1/k): no cancellation at any k. Each soft eigenvalue
//! is the fixed point μ_j = λ_j(A₂₂ − B D(μ_j)⁻¹ Bᵀ), which contracts by
//! about ‖B‖²/(k‖t‖²)² per step, so it is used only when every kᵢ‖tᵢ‖²
//! exceeds ten times ‖H₀‖ ([`split`] returns `None` otherwise and the
//! caller adds the springs to H₀ as usual, which is accurate there). The
//! spring forces fᵢ = kᵢ tᵢᵀ y = K Rᵀ y₁ are returned for the residual
//! check; they are computed through K^{1/2} (I + …)⁻¹ K^{-1/2} and stay
//! finite as k → ∞ (where the spring becomes the constraint tᵢᵀ y = 0 and
//! fᵢ its reaction).
//!
//! The small dense algebra here (orders ≤ 40, r ≤ 3 in practice) uses
//! nalgebra; this path runs only for stiff springs.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// A spring load kept out of C̃ because it is far stiffer than the blade:
/// C̃ would hold k s sᵀ.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffSpring {
    /// The rate k (N m/rad, N/m, …), > 0.
    pub k: f64,
    /// The row s of the spring's quantity at its station (length N).
    pub s: Vec<f64>,
    /// The index of the spring's condition in the set.
    pub condition: usize,
}

/// The eigenpairs of H₀ + Σ kᵢ tᵢ tᵢᵀ: ascending values, unit vectors y
/// (length m) and the spring forces of each (length r). A stiff spring's
/// own mode above [`STIFF_MODE_MAX`] (k above about 1e250) is left out, so
/// there may be fewer than m pairs.
#[derive(Debug, Clone, Default)]
pub struct Split {
    pub values: Vec<f64>,
    pub vectors: Vec<Vec<f64>>,
    pub forces: Vec<Vec<f64>>,
    /// The largest |μ| of the soft modes: the scale their resolution is
    /// judged against (the stiff modes' own size says nothing about it).
    pub soft_scale: f64,
}

const U: f64 = f64::EPSILON / 2.0;

/// The largest stiff-spring eigenvalue ν = ω² that is reported (|s| up to
/// 1e125 rad/s); a spring's own mode above it is left out of the result.
pub const STIFF_MODE_MAX: f64 = 1e250;

/// Separation below which the fixed point is not used (see module docs).
pub const SEPARATION: f64 = 10.0;

fn sym_eig(m: &DMatrix<f64>) -> Option<(Vec<f64>, DMatrix<f64>)> {
    let n = m.nrows();
    if n == 0 {
        return Some((Vec::new(), DMatrix::zeros(0, 0)));
    }
    let s = DMatrix::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
    let e = SymmetricEigen::try_new(s, f64::EPSILON, 60 * n.max(10))?;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
    let vals = order.iter().map(|&k| e.eigenvalues[k]).collect();
    let vecs = DMatrix::from_fn(n, n, |i, j| e.eigenvectors[(i, order[j])]);
    Some((vals, vecs))
}

/// Solve the upper-triangular R X = V in place (columns of V).
fn solve_upper(r: &DMatrix<f64>, v: &mut DMatrix<f64>) {
    let n = r.nrows();
    for c in 0..v.ncols() {
        for i in (0..n).rev() {
            let mut s = v[(i, c)];
            for k in i + 1..n {
                s -= r[(i, k)] * v[(k, c)];
            }
            v[(i, c)] = s / r[(i, i)];
        }
    }
}

/// Solve Rᵀ X = V in place (R upper triangular).
fn solve_upper_t(r: &DMatrix<f64>, v: &mut DMatrix<f64>) {
    let n = r.nrows();
    for c in 0..v.ncols() {
        for i in 0..n {
            let mut s = v[(i, c)];
            for k in 0..i {
                s -= r[(k, i)] * v[(k, c)];
            }
            v[(i, c)] = s / r[(i, i)];
        }
    }
}

struct Blocks {
    r: usize,
    q: DMatrix<f64>,
    rr: DMatrix<f64>,
    e11: DMatrix<f64>,
    b: DMatrix<f64>,
    a22: DMatrix<f64>,
    /// 1/√kᵢ.
    kinv_sqrt: Vec<f64>,
    k: Vec<f64>,
}

impl Blocks {
    /// u₃ = (I + K^{-1/2} R⁻¹ (E₁₁ − μ) R⁻ᵀ K^{-1/2})⁻¹ K^{-1/2} R⁻¹ V; then
    /// D(μ)⁻¹ V = R⁻ᵀ K^{-1/2} u₃ and K Rᵀ D(μ)⁻¹ V = K^{1/2} u₃.
    fn inner(&self, mu: f64, v: &DMatrix<f64>) -> Option<DMatrix<f64>> {
        let r = self.r;
        // X = R⁻¹ (E₁₁ − μ) R⁻ᵀ.
        let mut x = self.e11.clone();
        for i in 0..r {
            x[(i, i)] -= mu;
        }
        solve_upper(&self.rr, &mut x);
        let mut xt = x.transpose();
        solve_upper(&self.rr, &mut xt);
        let mut m = DMatrix::from_fn(r, r, |i, j| xt[(i, j)] * self.kinv_sqrt[i] * self.kinv_sqrt[j]);
        for i in 0..r {
            m[(i, i)] += 1.0;
        }
        let mut y = v.clone();
        solve_upper(&self.rr, &mut y);
        for i in 0..r {
            for c in 0..y.ncols() {
                y[(i, c)] *= self.kinv_sqrt[i];
            }
        }
        m.lu().solve(&y)
    }

    fn dinv(&self, mu: f64, v: &DMatrix<f64>) -> Option<DMatrix<f64>> {
        let mut u = self.inner(mu, v)?;
        for i in 0..self.r {
            for c in 0..u.ncols() {
                u[(i, c)] *= self.kinv_sqrt[i];
            }
        }
        solve_upper_t(&self.rr, &mut u);
        Some(u)
    }

    /// A₂₂ − B D(μ)⁻¹ Bᵀ.
    fn schur(&self, mu: f64) -> Option<DMatrix<f64>> {
        let dbt = self.dinv(mu, &self.b.transpose())?;
        Some(&self.a22 - &self.b * dbt)
    }
}

/// The eigenpairs of H₀ + Σ kᵢ tᵢ tᵢᵀ (H₀ symmetric m × m, `t` the r
/// columns tᵢ, `k` their rates), or `None` when the springs are not stiff
/// enough for the fixed point (separation below [`SEPARATION`]), when two
/// of them act along nearly the same direction, or when it does not
/// converge: the caller then adds them to H₀.
pub fn split(h0: &DMatrix<f64>, t: &[Vec<f64>], k: &[f64]) -> Option<Split> {
    let (m, r) = (h0.nrows(), t.len());
    if r == 0 || r >= m || k.iter().any(|&k| k.is_nan() || k <= 0.0 || !k.is_finite()) {
        return None;
    }
    let h_norm = h0.norm().max(f64::MIN_POSITIVE);
    // Householder QR of T: Q = P₁ ⋯ P_r, R upper triangular.
    let mut w = DMatrix::from_fn(m, r, |i, j| t[j][i]);
    let mut q = DMatrix::<f64>::identity(m, m);
    for j in 0..r {
        let x = w.view((j, j), (m - j, 1)).into_owned();
        let alpha = x.norm();
        if alpha == 0.0 {
            return None;
        }
        let mut v = x.clone();
        v[0] += if x[0] >= 0.0 { alpha } else { -alpha };
        let vn2 = v.norm_squared();
        let beta = 2.0 / vn2;
        // W ← P W, Q ← Q P.
        for c in 0..r {
            let d: f64 = (0..m - j).map(|i| v[i] * w[(j + i, c)]).sum();
            for i in 0..m - j {
                w[(j + i, c)] -= beta * d * v[i];
            }
        }
        for row in 0..m {
            let d: f64 = (0..m - j).map(|i| q[(row, j + i)] * v[i]).sum();
            for i in 0..m - j {
                q[(row, j + i)] -= beta * d * v[i];
            }
        }
    }
    let rr = DMatrix::from_fn(r, r, |i, j| if i <= j { w[(i, j)] } else { 0.0 });
    for (j, tj) in t.iter().enumerate() {
        let tn = tj.iter().map(|v| v * v).sum::<f64>().sqrt();
        // Nearly parallel springs, or a stiff spring too weak for the split.
        if rr[(j, j)].abs() <= 1e-8 * tn || k[j] * rr[(j, j)] * rr[(j, j)] <= SEPARATION * h_norm {
            return None;
        }
    }
    let hq = q.transpose() * h0 * &q;
    let blocks = Blocks {
        r,
        e11: hq.view((0, 0), (r, r)).into_owned(),
        b: hq.view((r, 0), (m - r, r)).into_owned(),
        a22: hq.view((r, r), (m - r, m - r)).into_owned(),
        q,
        rr,
        kinv_sqrt: k.iter().map(|k| 1.0 / k.sqrt()).collect(),
        k: k.to_vec(),
    };
    let mut out = Split::default();
    // Soft modes: μ_j = λ_j(S(μ_j)), S(μ) = A₂₂ − B D(μ)⁻¹ Bᵀ.
    let (start, _) = sym_eig(&blocks.schur(0.0)?)?;
    for (j, &mu0) in start.iter().enumerate() {
        let mut mu = mu0;
        let mut done = false;
        for _ in 0..60 {
            let (vals, _) = sym_eig(&blocks.schur(mu)?)?;
            let new = vals[j];
            let tol = 4.0 * U * new.abs().max(U * h_norm);
            let step = (new - mu).abs();
            mu = new;
            if step <= tol {
                done = true;
                break;
            }
        }
        if !done {
            return None;
        }
        let (vals, vecs) = sym_eig(&blocks.schur(mu)?)?;
        let mu = vals[j];
        let y2 = vecs.column(j).into_owned();
        // y₁ = −D⁻¹ Bᵀ y₂ and f = K Rᵀ y₁, both from u₃.
        let bty = -(blocks.b.transpose() * &y2);
        let u3 = blocks.inner(mu, &DMatrix::from_column_slice(r, 1, bty.as_slice()))?;
        let mut y1 = u3.clone();
        for i in 0..r {
            y1[(i, 0)] *= blocks.kinv_sqrt[i];
        }
        solve_upper_t(&blocks.rr, &mut y1);
        let f: Vec<f64> = (0..r).map(|i| blocks.k[i].sqrt() * u3[(i, 0)]).collect();
        push(&mut out, &blocks, mu, y1.as_slice(), y2.as_slice(), f);
    }
    // Stiff modes: ν = λ_i(E₁₁ + R K Rᵀ − Bᵀ (A₂₂ − ν)⁻¹ B).
    let rkr = DMatrix::from_fn(r, r, |i, j| (0..r).map(|l| blocks.rr[(i, l)] * blocks.k[l] * blocks.rr[(j, l)]).sum::<f64>());
    let g0 = &blocks.e11 + &rkr;
    if g0.iter().all(|v| v.is_finite()) {
        let (start, _) = sym_eig(&g0)?;
        for (i, &nu0) in start.iter().enumerate() {
            let mut nu = nu0;
            let mut x = DVector::zeros(r);
            for _ in 0..8 {
                let mut shifted = blocks.a22.clone();
                for d in 0..m - r {
                    shifted[(d, d)] -= nu;
                }
                let corr = blocks.b.transpose() * shifted.lu().solve(&blocks.b)?;
                let (vals, vecs) = sym_eig(&(&g0 - corr))?;
                let step = (vals[i] - nu).abs();
                nu = vals[i];
                x = vecs.column(i).into_owned();
                if step <= 4.0 * U * nu.abs() {
                    break;
                }
            }
            let mut shifted = blocks.a22.clone();
            for d in 0..m - r {
                shifted[(d, d)] -= nu;
            }
            let y2 = -shifted.lu().solve(&(&blocks.b * &x))?;
            let f: Vec<f64> = (0..r).map(|l| blocks.k[l] * (0..r).map(|i| blocks.rr[(i, l)] * x[i]).sum::<f64>()).collect();
            // Beyond what the rest of a solve can carry (s²Ã q and the
            // multipliers overflow near ν ~ 1e300): left out.
            if nu.is_finite() && nu.abs() <= STIFF_MODE_MAX && f.iter().all(|v| v.is_finite()) {
                push(&mut out, &blocks, nu, x.as_slice(), y2.as_slice(), f);
            }
        }
    }
    let soft_scale = out.values[..m - r].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    // Ascending, as the kernel reports.
    let mut order: Vec<usize> = (0..out.values.len()).collect();
    order.sort_by(|&a, &b| out.values[a].total_cmp(&out.values[b]));
    Some(Split {
        values: order.iter().map(|&i| out.values[i]).collect(),
        vectors: order.iter().map(|&i| out.vectors[i].clone()).collect(),
        forces: order.iter().map(|&i| out.forces[i].clone()).collect(),
        soft_scale,
    })
}

/// Append the mode with Q-coordinates [y₁; y₂], unit 2-norm, and forces f.
fn push(out: &mut Split, b: &Blocks, value: f64, y1: &[f64], y2: &[f64], mut f: Vec<f64>) {
    let norm = y1.iter().chain(y2).map(|v| v * v).sum::<f64>().sqrt().max(f64::MIN_POSITIVE);
    let z: Vec<f64> = y1.iter().chain(y2).map(|v| v / norm).collect();
    let y: Vec<f64> = (0..b.q.nrows()).map(|i| (0..z.len()).map(|j| b.q[(i, j)] * z[j]).sum()).collect();
    f.iter_mut().for_each(|v| *v /= norm);
    out.values.push(value);
    out.vectors.push(y);
    out.forces.push(f);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    }

    /// Eigenvalues of H₀ + k t tᵀ against an exact reference: the same
    /// matrix in exact rational-free form is not available, so the
    /// reference is the defining identity (H₀ y + t f = μ y, f = k tᵀy) and,
    /// as k → ∞, the eigenvalues of H₀ restricted to t⊥.
    #[test]
    fn soft_modes_satisfy_the_identity_and_tend_to_the_constrained_limit() {
        let mut seed = 3;
        let m = 8;
        let g = DMatrix::from_fn(m, m, |_, _| lcg(&mut seed));
        let h0 = &g * g.transpose() + DMatrix::identity(m, m);
        let t: Vec<f64> = (0..m).map(|_| lcg(&mut seed)).collect();
        // The limit: H₀ on the orthogonal complement of t.
        let tv = DVector::from_column_slice(&t);
        let p = DMatrix::identity(m, m) - &tv * tv.transpose() / tv.norm_squared();
        let (lim, _) = sym_eig(&(&p * &h0 * &p)).unwrap();
        let lim: Vec<f64> = lim.into_iter().filter(|v| v.abs() > 1e-9).collect();
        let mut prev_gap = f64::INFINITY;
        for k in [1e4, 1e8, 1e15, 1e100, 1e300] {
            let s = split(&h0, std::slice::from_ref(&t), &[k]).expect("stiff enough");
            // The spring's own mode is left out above STIFF_MODE_MAX.
            assert_eq!(s.values.len(), if k * tv.norm_squared() > STIFF_MODE_MAX { m - 1 } else { m }, "k={k:e}");
            for (j, mu) in s.values.iter().enumerate() {
                let y = DVector::from_column_slice(&s.vectors[j]);
                let f = s.forces[j][0];
                // Scaled before the norm: at k = 1e300 the stiff mode's μ and f
                // are 1e300, and their squares would overflow.
                let scale = h0.norm() + mu.abs() + (f * tv.norm()).abs();
                let res = (&h0 * &y) / scale + &tv * (f / scale) - &y * (*mu / scale);
                assert!(res.norm() <= 1e-12, "k={k:e} mode {j}: relative residual {:e}", res.norm());
                // The force is k tᵀy (the compliance relation).
                let ty = tv.dot(&y);
                assert!((ty - f / k).abs() <= 1e-12 * (ty.abs() + (f / k).abs() + 1e-300) + 1e-15 * y.norm(), "k={k:e}: tᵀy");
            }
            // Soft modes approach the limit as 1/k.
            let gap = s.values[..m - 1].iter().zip(&lim).map(|(a, b)| ((a - b) / b).abs()).fold(0.0, f64::max);
            assert!(gap <= prev_gap.max(1e-14), "k={k:e}: gap {gap:e} after {prev_gap:e}");
            assert!(gap <= 1e3 / k + 1e-13, "k={k:e}: gap {gap:e}");
            prev_gap = gap;
        }
    }

    #[test]
    fn springs_too_soft_for_the_split_are_declined() {
        let h0 = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 2.0, 3.0, 4.0]));
        let t = vec![1.0, 0.0, 0.0, 1.0];
        assert!(split(&h0, &[t], &[1.0]).is_none());
    }
}
