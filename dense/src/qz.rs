//! The generalized eigenproblem A x = λ B x of a real pencil by faer's QZ:
//! a non-generic shell over `faer::Mat::generalized_eigen` and
//! `faer::linalg::gevd::gevd_real`, so that the QZ code is instantiated in
//! this crate.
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
    let ge = a.generalized_eigen(b).map_err(|_| QzError)?;
    let (sa, sb) = (ge.S_a().column_vector(), ge.S_b().column_vector());
    let n = a.nrows();
    Ok(Generalized { alpha: (0..n).map(|k| sa[k]).collect(), beta: (0..n).map(|k| sb[k]).collect(), vectors: ge.U().to_owned() })
}

/// λ_k = (α_re + i α_im)_k / β_k of a real pencil.
pub type Eigenvalues = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The eigenvalues of A x = λ B x, (α_re, α_im, β) with λ = α/β, without
/// eigenvectors. `a` and `b` are overwritten.
#[inline(never)]
pub fn generalized_eigenvalues(mut a: Mat<f64>, mut b: Mat<f64>) -> Result<Eigenvalues, QzError> {
    let m = a.nrows();
    let par = faer::Par::Seq;
    let (mut sre, mut sim, mut beta) =
        (faer::diag::Diag::<f64>::zeros(m), faer::diag::Diag::<f64>::zeros(m), faer::diag::Diag::<f64>::zeros(m));
    let none = faer::linalg::evd::ComputeEigenvectors::No;
    let mut mem = faer::dyn_stack::MemBuffer::new(faer::linalg::gevd::gevd_scratch::<f64>(m, none, none, par, Default::default()));
    faer::linalg::gevd::gevd_real(
        a.as_mut(),
        b.as_mut(),
        sre.as_mut(),
        sim.as_mut(),
        beta.as_mut(),
        None,
        None,
        par,
        faer::dyn_stack::MemStack::new(&mut mem),
        Default::default(),
    )
    .map_err(|_| QzError)?;
    let v = |d: &faer::diag::Diag<f64>| (0..m).map(|k| d.column_vector()[k]).collect::<Vec<f64>>();
    Ok((v(&sre), v(&sim), v(&beta)))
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
        let (re, im, beta) = generalized_eigenvalues(a, b).unwrap();
        let mut l: Vec<f64> = re.iter().zip(&beta).map(|(a, b)| a / b).collect();
        l.sort_by(f64::total_cmp);
        assert!((l[0] - 0.75).abs() < 1e-15 && (l[1] - 2.0).abs() < 1e-15 && im.iter().all(|&x| x == 0.0), "{l:?}");
    }
}
