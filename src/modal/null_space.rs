//! The null-space reduction (R2 = 0): q = Z y with Z an orthonormal basis
//! of the null space of R1, so (s² ZᵀÃZ + s ZᵀB̃Z + ZᵀC̃Z) y = 0, a
//! symmetric-definite problem of order N − Nλ when B̃ = 0 (by the kernel of
//! [`crate::modal::undamped`] under `Method::Auto`, by faer otherwise) and
//! its companion form when not. No infinite eigenvalues arise; λ follows
//! from R1ᵀλ = −(s²Ã + sB̃ + C̃)q.

use super::common::{dominant_family, fro, scaled_rows, Raw};
use super::error::EigenError;
use crate::constraints::assemble::System;
use crate::modal::describe::roots_of;
use crate::model::DofMap;
use faer::linalg::solvers::{Solve, SolveLstsq};
use faer::{c64, Mat, Side};

/// The undamped case through the allocation-free kernel of
/// [`crate::modal::undamped`]: the roots, and per root the scale its
/// resolution is judged against (that of its own uncoupled block,
/// [`crate::modal::undamped::Workspace::resolution_scale_of`]).
pub(crate) fn fast_undamped(sys: &System) -> Result<(Raw, Vec<f64>), EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let mut ws = crate::modal::undamped::Workspace::new(n);
    let rm = sys.row_major();
    let mu = ws.solve(&rm.view(), true).map_err(|e| EigenError::from_kernel(e, nl))?.to_vec();
    let mut out = Vec::new();
    let mut scales = Vec::new();
    let mut q = vec![0.0; n];
    for (j, &m) in mu.iter().enumerate() {
        ws.vector(n, nl, j, &mut q);
        let forces: Vec<c64> = ws.forces(j).iter().map(|&f| c64::new(f, 0.0)).collect();
        for s in roots_of(m, ws.scale_of(j)).into_iter().flatten() {
            let qc: Vec<c64> = q.iter().map(|&v| c64::new(v, 0.0)).collect();
            // λ, then the stiff springs' forces (see solve::residual).
            let mut l = multipliers_with(sys, s, &qc, &forces);
            l.extend_from_slice(&forces);
            out.push((s, qc, l));
            scales.push(ws.resolution_scale_of(j));
        }
    }
    Ok((out, scales))
}

/// Z, an orthonormal basis of the null space of R1 (N × (N − Nλ)): the
/// last N − Nλ right singular vectors of the scaled R1 (the rows' rank was
/// checked), or I when there are no rows.
fn null_basis(sys: &System) -> Result<Mat<f64>, EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    if nl == 0 {
        return Ok(Mat::<f64>::identity(n, n));
    }
    let (r1, _, _, _) = scaled_rows(sys);
    let svd = r1.svd().map_err(|_| EigenError::NoConvergence)?;
    let v = svd.V();
    Ok(Mat::from_fn(n, n - nl, |i, j| v[(i, nl + j)]))
}

/// Null-space reduction (R2 = 0).
pub(crate) fn null_space(sys: &System) -> Result<Raw, EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let z = null_basis(sys)?;
    let nr = n - nl;
    let mr = z.transpose() * &sys.a * &z;
    let kr = z.transpose() * &sys.c * &z;
    let dr = z.transpose() * &sys.b * &z;
    let sym = |m: &Mat<f64>| {
        let s = fro(m).max(1e-300);
        (0..nr).all(|i| (0..nr).all(|j| (m[(i, j)] - m[(j, i)]).abs() <= 1e-12 * s))
    };
    let undamped = fro(&dr) == 0.0 && sym(&kr) && sym(&mr);
    let mut out = Vec::new();
    if undamped {
        let mr = Mat::from_fn(nr, nr, |i, j| 0.5 * (mr[(i, j)] + mr[(j, i)]));
        let kr = Mat::from_fn(nr, nr, |i, j| 0.5 * (kr[(i, j)] + kr[(j, i)]));
        let llt = mr.llt(Side::Lower).map_err(|_| EigenError::MassNotDefinite)?;
        let l = llt.L();
        // K̂ = L⁻¹ K L⁻ᵀ, solved with triangular solves.
        let mut t = kr.clone();
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, t.as_mut(), faer::Par::Seq);
        let mut t2 = t.transpose().to_owned();
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, t2.as_mut(), faer::Par::Seq);
        let kh = Mat::from_fn(nr, nr, |i, j| 0.5 * (t2[(i, j)] + t2[(j, i)]));
        let ev = kh.self_adjoint_eigen(Side::Lower).map_err(|_| EigenError::NoConvergence)?;
        let (mu, y) = (ev.S().column_vector(), ev.U());
        let mu_max = (0..nr).map(|i| mu[i].abs()).fold(0.0, f64::max);
        for k in 0..nr {
            // y = L⁻ᵀ ŷ.
            let mut yk = Mat::from_fn(nr, 1, |i, _| y[(i, k)]);
            faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.transpose(), yk.as_mut(), faer::Par::Seq);
            let q = &z * &yk;
            let qv: Vec<f64> = (0..n).map(|i| q[(i, 0)]).collect();
            for s in roots_of(mu[k], mu_max).into_iter().flatten() {
                let qc: Vec<c64> = qv.iter().map(|&v| c64::new(v, 0.0)).collect();
                let l = multipliers(sys, s, &qc);
                out.push((s, qc, l));
            }
        }
    } else {
        // Companion form of (s²M + sD + K)y = 0: [y; s y].
        let llt = mr.llt(Side::Lower).map_err(|_| EigenError::MassNotDefinite)?;
        let minv_k = llt.solve(&kr);
        let minv_d = llt.solve(&dr);
        let m2 = 2 * nr;
        let comp = Mat::from_fn(m2, m2, |i, j| match (i < nr, j < nr) {
            (true, true) => 0.0,
            (true, false) => f64::from(u8::from(i == j - nr)),
            (false, true) => -minv_k[(i - nr, j)],
            (false, false) => -minv_d[(i - nr, j - nr)],
        });
        let ev = comp.eigen().map_err(|_| EigenError::NoConvergence)?;
        let (s_all, u) = (ev.S().column_vector(), ev.U());
        for k in 0..m2 {
            let s = s_all[k];
            let mut q = vec![c64::new(0.0, 0.0); n];
            for (i, qi) in q.iter_mut().enumerate() {
                for j in 0..nr {
                    *qi += u[(j, k)] * z[(i, j)];
                }
            }
            let l = multipliers(sys, s, &q);
            out.push((s, q, l));
        }
    }
    Ok(out)
}

/// For a reduced mass matrix that is not positive definite: the family of
/// its lowest eigenvector (mapped back to q).
pub(crate) fn massless_motion(sys: &System, dofs: &DofMap) -> Option<EigenError> {
    let z = null_basis(sys).ok()?;
    let mr = z.transpose() * &sys.a * &z;
    let nr = mr.nrows();
    let mr = Mat::from_fn(nr, nr, |i, j| 0.5 * (mr[(i, j)] + mr[(j, i)]));
    let ev = mr.self_adjoint_eigen(Side::Lower).ok()?;
    let (mu, y) = (ev.S().column_vector(), ev.U());
    let mu_max = (0..nr).map(|i| mu[i].abs()).fold(0.0, f64::max).max(1e-300);
    // Eigenvalues ascend: the first is the least massive motion.
    let q = &z * y.col(0);
    let family = dominant_family(dofs, |i| q[i] * q[i])?;
    Some(EigenError::MasslessMotion { family, min_eig: mu[0] / mu_max })
}

/// `MassNotDefinite` with the family of the least massive motion, when it
/// can be found.
pub(crate) fn named_mass_error(sys: &System, dofs: &DofMap, e: EigenError) -> EigenError {
    match e {
        EigenError::MassNotDefinite => massless_motion(sys, dofs).unwrap_or(e),
        e => e,
    }
}

/// λ from R1ᵀλ = −(s²Ã + sB̃ + C̃)q (least squares; R1 has full row rank).
pub(crate) fn multipliers(sys: &System, s: c64, q: &[c64]) -> Vec<c64> {
    multipliers_with(sys, s, q, &[])
}

/// λ from R1ᵀλ = −((s²Ã + sB̃ + C̃) q + Σ sᵢ fᵢ) in the least-squares sense,
/// fᵢ the forces of the stiff springs kept out of C̃ (`sys.stiff`).
pub(crate) fn multipliers_with(sys: &System, s: c64, q: &[c64], forces: &[c64]) -> Vec<c64> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    if nl == 0 {
        return Vec::new();
    }
    let mut rhs_re = Mat::<f64>::zeros(n, 2);
    for i in 0..n {
        let mut acc = c64::new(0.0, 0.0);
        for (j, qj) in q.iter().enumerate() {
            acc += (s * s * sys.a[(i, j)] + s * sys.b[(i, j)] + c64::new(sys.c[(i, j)], 0.0)) * qj;
        }
        for (sp, f) in sys.stiff.iter().zip(forces) {
            acc += sp.s[i] * f;
        }
        rhs_re[(i, 0)] = -acc.re;
        rhs_re[(i, 1)] = -acc.im;
    }
    let r1t = sys.r1.transpose().to_owned();
    let qr = r1t.qr();
    let sol = qr.solve_lstsq(&rhs_re);
    (0..nl).map(|i| c64::new(sol[(i, 0)], sol[(i, 1)])).collect()
}
