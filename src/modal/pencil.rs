//! The full pencil of Eq. (28) by QZ, and its scaling.
//!
//! With X = (q̇, q, λ), (s E + F) X = 0 with
//! E = [Ã 0 R2ᵀ; 0 I 0; 0 0 0] and F = [B̃ C̃ R1ᵀ; −I 0 0; R2 R1 0]. In
//! scaled variables (u = q̇/ω_ref, λ = ‖C̃‖·diag(1/ρ)·λ′, σ = s/ω_ref, block
//! rows divided by ‖C̃‖, ω_ref = √(‖C̃‖/‖Ã‖)) every block is O(1), so very
//! large or very small spring and damper rates do not blur finite and
//! infinite eigenvalues; infinite ones are filtered by |α/β|. A pencil that
//! is singular for every s is detected at three sample σ. The rows' scaling
//! ρ and ω_ref is shared with the other paths (`modal::common`).

use super::common::{dominant_family, fro, scaled_rows, Raw};
use super::error::EigenError;
use crate::constraints::assemble::System;
use crate::model::dofs::FamilyRef;
use crate::model::DofMap;
use faer::{c64, Mat};

/// The scaled pencil: (E', F') with u = q̇/ω_ref, λ = ‖C̃‖·diag(1/ρ)·λ',
/// σ = s/ω_ref, block rows divided by ‖C̃‖ and the condition rows those of
/// [`scaled_rows`]; also returns ρ, ω_ref, ‖C̃‖.
pub(crate) fn scaled_pencil(sys: &System) -> (Mat<f64>, Mat<f64>, Vec<f64>, f64, f64) {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let (r1, r2, rho, w) = scaled_rows(sys);
    let cn = fro(&sys.c).max(1e-300);
    let an = fro(&sys.a).max(1e-300);
    let m = 2 * n + nl;
    let mut e = Mat::<f64>::zeros(m, m);
    let mut f = Mat::<f64>::zeros(m, m);
    for i in 0..n {
        for j in 0..n {
            e[(i, j)] = sys.a[(i, j)] / an;
            f[(i, j)] = w * sys.b[(i, j)] / cn;
            f[(i, n + j)] = sys.c[(i, j)] / cn;
        }
        e[(n + i, n + i)] = 1.0;
        f[(n + i, i)] = -1.0;
        for k in 0..nl {
            e[(i, 2 * n + k)] = r2[(k, i)];
            f[(i, 2 * n + k)] = r1[(k, i)];
            f[(2 * n + k, i)] = r2[(k, i)];
            f[(2 * n + k, n + i)] = r1[(k, i)];
        }
    }
    (e, f, rho, w, cn)
}

/// Finite eigenvalues s of the full pencil (Eq. 28) by QZ, both of each
/// conjugate pair (no eigenvectors returned).
pub fn pencil_eigenvalues(sys: &System) -> Result<Vec<c64>, EigenError> {
    // The QZ that forms the vectors, as `pencil` (faer's eigenvalue-only
    // QZ returned wrong β on these pencils: 3 of a damped blade's 26 finite
    // roots, `tests/it/rotor.rs`); the vectors are dropped.
    let (e, f, _, w, _) = scaled_pencil(sys);
    let m = e.nrows();
    let neg_f = Mat::from_fn(m, m, |i, j| -f[(i, j)]);
    let ge = auxblade_dense::qz::generalized_eigen(neg_f.as_ref(), e.as_ref()).map_err(|_| EigenError::NoConvergence)?;
    let (en, fnm) = (e.norm_l2(), f.norm_l2());
    if (0..m).any(|k| ge.alpha[k].norm() <= 1e-10 * fnm && ge.beta[k].norm() <= 1e-10 * en) {
        if let Some(sigma_min) = singular_pencil(&e, &f)? {
            return Err(EigenError::SingularPencil { sigma_min, family: None });
        }
    }
    Ok(ge.alpha.iter().zip(&ge.beta).filter(|(a, b)| b.norm() > 1e-9 * a.norm()).map(|(a, b)| a / b * w).collect())
}

pub(crate) fn pencil(sys: &System) -> Result<Raw, EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let (e, f, rho, w, cn) = scaled_pencil(sys);
    let m = 2 * n + nl;
    // (σE + F)X = 0  ⇔  (−F) X = σ E X.
    let neg_f = Mat::from_fn(m, m, |i, j| -f[(i, j)]);
    let ge = auxblade_dense::qz::generalized_eigen(neg_f.as_ref(), e.as_ref()).map_err(|_| EigenError::NoConvergence)?;
    let (sa, sb, u) = (&ge.alpha, &ge.beta, &ge.vectors);
    // A singular pencil shows as a pair with α ≈ β ≈ 0; confirm it by the
    // smallest singular value of σE + F at three sample σ (on this O(1)
    // pencil a regular one is far from singular at a generic σ).
    let (en, fnm) = (e.norm_l2(), f.norm_l2());
    if (0..m).any(|k| sa[k].norm() <= 1e-10 * fnm && sb[k].norm() <= 1e-10 * en) {
        if let Some(sigma_min) = singular_pencil(&e, &f)? {
            return Err(EigenError::SingularPencil { sigma_min, family: None });
        }
    }
    let mut out = Vec::new();
    for k in 0..m {
        let (alpha, beta) = (sa[k], sb[k]);
        // Infinite eigenvalues: |β| negligible against |α| on the O(1) pencil.
        if beta.norm() <= 1e-9 * alpha.norm() || beta.norm() == 0.0 {
            continue;
        }
        let sigma = alpha / beta;
        if !sigma.re.is_finite() || !sigma.im.is_finite() {
            continue;
        }
        let s = sigma * w;
        let mut x: Vec<c64> = (0..m).map(|i| u[(i, k)]).collect();
        let xn: f64 = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        if !xn.is_finite() || xn == 0.0 {
            // QZ's back-substitution breaks down on defective eigenvalues
            // (e.g. the double s = 0 of a free rigid mode at Ω = 0): take the
            // null vector of σE + F from a complex SVD instead.
            x = null_vector(&e, &f, sigma)?;
        }
        let q: Vec<c64> = (0..n).map(|i| x[n + i]).collect();
        let l: Vec<c64> = (0..nl).map(|i| x[2 * n + i] * (cn / rho[i])).collect();
        out.push((s, q, l));
    }
    Ok(out)
}

/// Sample points for the singular-pencil test (scaled σ, O(1), generic).
pub(crate) const SIGMA_SAMPLES: [(f64, f64); 3] = [(0.618_034, 0.681_292), (-0.414_214, 1.324_718), (1.732_051, -0.267_949)];

/// `Some(largest relative smallest singular value)` when σE + F is
/// numerically singular (≤ 1e-12 relative) at every sample σ.
pub(crate) fn singular_pencil(e: &Mat<f64>, f: &Mat<f64>) -> Result<Option<f64>, EigenError> {
    let m = e.nrows();
    let mut worst = 0.0f64;
    for (re, im) in SIGMA_SAMPLES {
        let sigma = c64::new(re, im);
        let p = Mat::<c64>::from_fn(m, m, |i, j| sigma * e[(i, j)] + c64::new(f[(i, j)], 0.0));
        let sv = p.singular_values().map_err(|_| EigenError::NoConvergence)?;
        let smax = sv.iter().copied().fold(0.0, f64::max);
        let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
        let rel = smin / smax.max(1e-300);
        if rel > 1e-12 {
            return Ok(None);
        }
        worst = worst.max(rel);
    }
    Ok(Some(worst))
}

/// Family of the indeterminate motion of a singular pencil, from the null
/// vector of the scaled σE + F at a sample σ (as built in [`pencil`]);
/// `None` when the null vector lies mostly in the multipliers λ (the
/// constraint reactions are what is indeterminate).
pub(crate) fn singular_family(sys: &System, dofs: &DofMap) -> Option<FamilyRef> {
    let n = sys.n();
    let (e, f, _, _, _) = scaled_pencil(sys);
    let (re, im) = SIGMA_SAMPLES[0];
    let x = null_vector(&e, &f, c64::new(re, im)).ok()?;
    let motion: f64 = x[..2 * n].iter().map(|v| v.norm_sqr()).sum();
    let total: f64 = x.iter().map(|v| v.norm_sqr()).sum();
    if motion < 0.5 * total {
        return None;
    }
    dominant_family(dofs, |i| x[i].norm_sqr() + x[n + i].norm_sqr())
}

/// Right singular vector of the smallest singular value of σE + F.
pub(crate) fn null_vector(e: &Mat<f64>, f: &Mat<f64>, sigma: c64) -> Result<Vec<c64>, EigenError> {
    let m = e.nrows();
    let p = Mat::<c64>::from_fn(m, m, |i, j| sigma * e[(i, j)] + c64::new(f[(i, j)], 0.0));
    let svd = p.svd().map_err(|_| EigenError::NoConvergence)?;
    let v = svd.V();
    Ok((0..m).map(|i| v[(i, m - 1)]).collect())
}
