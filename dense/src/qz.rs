//! The generalized eigenproblem A x = λ B x of a real pencil by faer's QZ:
//! a non-generic shell over `faer::Mat::generalized_eigen` and
//! `faer::linalg::gevd::gevd_real`, so that the QZ code is instantiated in
//! this crate.
//!
//! **Unblocked.** Both calls run faer's unblocked double-shift QZ
//! (`blocking_threshold` set past any size), not the blocked one with
//! aggressive early deflation. On pencils with clusters of equal
//! eigenvalues (a rotor of identical blades: every blade root N times) the
//! blocked code's deflation windows reorder the Schur form again and again
//! (`reorder_qz`, `swap_qz`): a four-bladed rotor's pencil of order 160
//! took 61 s, against 0.2 s unblocked (measured, `cargo test --test it --
//! own_value_in_text`). At these orders (≤ a few hundred) the unblocked
//! sweep is the LAPACK choice anyway.
//!
//! Why a shell: faer 0.24.4's QZ (`qz_real::aggressive_early_deflation`)
//! keeps LAPACK's KWBOT = KWTOP − 1 at KWTOP = 0 as `wrapping_sub(1)` and
//! then computes `ihi - kwbot`, which is right in wrapping arithmetic and
//! a false "subtract with overflow" panic where overflow checks are on
//! (debug and test builds; seen on the pencil of a tower on a
//! semisubmersible). Generic code takes the overflow checks of the crate
//! that instantiates it, and the workspace's dev profile turns them off
//! for this crate (`Cargo.toml`), so tests run the arithmetic a release
//! build runs. No algorithm is hand-written here.

use faer::{c64, Mat, MatRef};

/// A QZ that did not converge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the QZ iteration did not converge")]
pub struct QzError;

/// λ_k = α_k / β_k, and the right eigenvectors as columns.
pub struct Generalized {
    pub alpha: Vec<c64>,
    pub beta: Vec<c64>,
    pub vectors: Mat<c64>,
}

/// The eigenvalues and right eigenvectors of A x = λ B x.
#[inline(never)]
pub fn generalized_eigen(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<Generalized, QzError> {
    let n = a.nrows();
    let mut u = Mat::<f64>::zeros(n, n);
    let (sre, sim, beta) = qz(a.to_owned(), b.to_owned(), &mut u)?;
    // A complex pair's vectors are the columns j, j+1 as re, im (LAPACK's
    // packing), its eigenvalues α_re ± i α_im.
    let mut alpha = Vec::with_capacity(n);
    let mut vectors = Mat::<c64>::zeros(n, n);
    let mut j = 0;
    while j < n {
        if sim[j] == 0.0 || j + 1 == n {
            alpha.push(c64::new(sre[j], 0.0));
            for i in 0..n {
                vectors[(i, j)] = c64::new(u[(i, j)], 0.0);
            }
            j += 1;
        } else {
            alpha.push(c64::new(sre[j], sim[j]));
            alpha.push(c64::new(sre[j], -sim[j]));
            for i in 0..n {
                vectors[(i, j)] = c64::new(u[(i, j)], u[(i, j + 1)]);
                vectors[(i, j + 1)] = c64::new(u[(i, j)], -u[(i, j + 1)]);
            }
            j += 2;
        }
    }
    Ok(Generalized { alpha, beta: beta.into_iter().map(|v| c64::new(v, 0.0)).collect(), vectors })
}

/// (α_re, α_im, β) of each eigenvalue λ_k = (α_re + i α_im)_k / β_k.
type Eigenvalues = (Vec<f64>, Vec<f64>, Vec<f64>);

/// faer's real QZ of (a, b), unblocked (module docs): (α_re, α_im, β), and
/// the right eigenvectors in LAPACK's packing into `vectors`. Always with
/// the vectors: faer's eigenvalue-only QZ returned wrong β on the damped
/// pencils of Eq. (28) (3 of a damped blade's 26 finite roots,
/// `tests/it/rotor.rs`).
fn qz(mut a: Mat<f64>, mut b: Mat<f64>, vectors: &mut Mat<f64>) -> Result<Eigenvalues, QzError> {
    let m = a.nrows();
    let par = faer::Par::Seq;
    let (mut sre, mut sim, mut beta) =
        (faer::diag::Diag::<f64>::zeros(m), faer::diag::Diag::<f64>::zeros(m), faer::diag::Diag::<f64>::zeros(m));
    let right = faer::linalg::evd::ComputeEigenvectors::Yes;
    let none = faer::linalg::evd::ComputeEigenvectors::No;
    let mut mem = faer::dyn_stack::MemBuffer::new(faer::linalg::gevd::gevd_scratch::<f64>(m, none, right, par, unblocked()));
    faer::linalg::gevd::gevd_real(
        a.as_mut(),
        b.as_mut(),
        sre.as_mut(),
        sim.as_mut(),
        beta.as_mut(),
        None,
        Some(vectors.as_mut()),
        par,
        faer::dyn_stack::MemStack::new(&mut mem),
        unblocked(),
    )
    .map_err(|_| QzError)?;
    let v = |d: &faer::diag::Diag<f64>| (0..m).map(|k| d.column_vector()[k]).collect::<Vec<f64>>();
    Ok((v(&sre), v(&sim), v(&beta)))
}

/// faer's QZ parameters with the unblocked sweep at every size (module
/// docs).
fn unblocked() -> faer::Spec<faer::linalg::gevd::GevdParams, f64> {
    let mut p: faer::Spec<faer::linalg::gevd::GevdParams, f64> = Default::default();
    p.schur.blocking_threshold = usize::MAX;
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    /// diag(2, 3) x = λ diag(1, 4) x: λ = 2 and 3/4, with e_1 and e_2.
    #[test]
    fn a_diagonal_pencil() {
        let a = Mat::from_fn(2, 2, |i, j| if i == j { [2.0, 3.0][i] } else { 0.0 });
        let b = Mat::from_fn(2, 2, |i, j| if i == j { [1.0, 4.0][i] } else { 0.0 });
        let g = generalized_eigen(a.as_ref(), b.as_ref()).unwrap();
        let mut l: Vec<f64> = g.alpha.iter().zip(&g.beta).map(|(a, b)| (a / b).re).collect();
        l.sort_by(f64::total_cmp);
        assert!((l[0] - 0.75).abs() < 1e-15 && (l[1] - 2.0).abs() < 1e-15, "{l:?}");
    }
}
