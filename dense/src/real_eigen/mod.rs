//! Allocation-free dense eigen-solver for small real nonsymmetric matrices
//! (n ≲ 40), for inner loops that solve thousands of such problems.
//!
//! A x = λ x is solved in three steps, all on buffers of a reusable
//! [`SchurWorkspace`] (EISPACK's path for a general real matrix, `rg`:
//! balanc, elmhes, eltran, hqr/hqr2):
//!
//! 1. Balancing (EISPACK `balanc`, scaling only, no permutations): a diagonal
//!    D of powers of two makes each row and column of A_b = D⁻¹ A D have
//!    comparable 1-norms. Powers of two are exact, so the spectrum is
//!    unchanged, but the rounding errors of the later steps (∝ ‖A_b‖ rather
//!    than ‖A‖) shrink by orders of magnitude when the entries span many
//!    decades. An eigenvector y of A_b gives x = D y for A.
//! 2. Reduction to upper Hessenberg form H = L⁻¹ A_b L by stabilised
//!    elementary similarity transformations (EISPACK `elmhes`: Gaussian
//!    elimination with partial pivoting, half the flops of Householder
//!    `orthes`); L is formed (`eltran`) only when vectors are wanted. On
//!    random and graded matrices up to 40×40 its eigenvalue errors and
//!    eigenpair residuals stay at the 1e-15 level, on average within a
//!    factor 2–3 of those of `orthes`/`ortran`.
//! 3. Francis double-shift QR on H, with Wilkinson's and MATLAB's
//!    exceptional shifts and a cap of 30·max(n, 10) sweeps in total. For
//!    eigenvalues only (`hqr`) each sweep updates just the active unreduced
//!    block. With vectors (`hqr2`) it updates the whole matrix and
//!    accumulates the transformations, giving the real Schur form
//!    T = Zᵀ H Z; back-substitution then finds the eigenvectors of T (a
//!    complex pair as adjacent real/imaginary columns, as in JAMA), and
//!    x = D L Z y.
//!
//! Kept by hand because it is measured to be at least 1.5× faster than the
//! best library at this project's sizes (`cargo bench -p auxblade-dense
//! --bench kernels`, docs/performance.md): 1.55× nalgebra's
//! `complex_eigenvalues` at n = 12 and 24 and 1.8× at 40, and 3.4–4.3×
//! faer, the only library with eigenvectors of a general real matrix.
//! Measured with both in one process, alternating (paired medians
//! over five random matrices per order): 1.54–1.80× `complex_eigenvalues`
//! at n = 8 to 40, and with vectors 1.47–1.60× nalgebra's `Schur`, which
//! stops short of the eigenvectors.
//!
//! Written by hand rather than calling faer: at n ≈ 25 the per-call setup
//! of a general library routine (allocation, dispatch, parallelism checks)
//! costs more than the arithmetic. Measured in release mode on random
//! matrices, faer takes ≈ 135 µs (eigenvalues) / ≈ 165 µs (with vectors) at
//! 24×24 and ≈ 270 / ≈ 350 µs at 33×33; this kernel ≈ 27 / ≈ 44 µs and
//! ≈ 58 / ≈ 97 µs (≈ 35 / 60 and 75 / 140 with Householder reduction and a
//! plain bulge chase). The 28×28 damped matrix of the `solve` benchmark
//! takes 36 QR sweeps (1.3 per eigenvalue) and ≈ 28 µs: balancing 1.6,
//! elimination 4.2, QR 22.
//!
//! At these sizes a QR sweep is bound by latency, not by the flops of its
//! short row and column updates. Each step's reflector waits for a square
//! root and two divisions, and for the entries the previous step has just
//! written; those are rewritten with the window shifted by one column, so
//! the 16-byte loads the compiler forms for neighbouring entries straddle
//! the previous step's stores, store-to-load forwarding fails and the steps
//! serialise. So each step updates the few entries the next reflector
//! needs first, with scalar accesses (`scalar_fence`), computes that
//! reflector, and only then does the rest of its updates, whose row part
//! starts at an even column (QR of the benchmark matrix 25 → 22 µs). The
//! other loops are written so that they vectorise: independent partial
//! sums, and four rows at a time in the elimination. The iteration follows
//! JAMA's `EigenvalueDecomposition` (itself EISPACK's hqr2). Its square
//! roots are of sums of squares that are either in a safe range or
//! pre-scaled to ≤ 3, so no overflow-safe `hypot` is needed. Tests check
//! every result against faer and against A x = λ x.
//!
//! One file per stage: `balance`, `hessenberg` (reduction and the
//! accumulated transformation), `francis` (the QR iteration, to the real
//! Schur form) and `vectors` (back-substitution and back-transformation);
//! this file holds the workspace, the entry points and the `Order` machinery.

mod balance;
mod francis;
mod hessenberg;
#[cfg(test)]
mod tests;
mod vectors;

use balance::balance;
use francis::francis;
use hessenberg::{accumulate_elimination, eliminate};
use vectors::{back_substitute, back_transform};

/// Reusable work arrays for matrices up to `nmax`×`nmax`.
#[derive(Debug, Clone)]
pub struct SchurWorkspace {
    nmax: usize,
    /// Order of the last solve.
    n: usize,
    /// Whether `v` holds the eigenvectors of the last solve.
    vectors: bool,
    wr: Vec<f64>,
    wi: Vec<f64>,
    /// Balancing scale factors d (A_b = D⁻¹ A D).
    scale: Vec<f64>,
    /// Off-diagonal column and row 1-norms, for the balancing.
    norms: Vec<f64>,
    /// Multipliers of one elimination step.
    work: Vec<f64>,
    /// Pivot rows of the elimination.
    perm: Vec<usize>,
    /// Transformations, then eigenvectors, column-major with stride `n`
    /// (`v[j * n + i]` is component i of column j).
    v: Vec<f64>,
}

/// Why the solver failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SchurError {
    #[error("the QR iteration did not converge")]
    NoConvergence,
    #[error("non-finite matrix entry")]
    NonFinite,
}

impl SchurWorkspace {
    pub fn new(nmax: usize) -> SchurWorkspace {
        let z = |m: usize| vec![0.0; m];
        SchurWorkspace {
            nmax,
            n: 0,
            vectors: false,
            wr: z(nmax),
            wi: z(nmax),
            scale: z(nmax),
            norms: z(2 * nmax),
            work: z(nmax),
            perm: vec![0; nmax],
            v: z(nmax * nmax),
        }
    }

    /// Eigenvalues of the n×n row-major `a` (overwritten). Returns (wr, wi) slices of length n
    /// (conjugate pairs adjacent, positive imaginary part first, as hqr produces).
    pub fn eigenvalues(&mut self, n: usize, a: &mut [f64]) -> Result<(&[f64], &[f64]), SchurError> {
        self.solve(n, a, false)?;
        Ok((&self.wr[..n], &self.wi[..n]))
    }

    /// Eigenvalues and right eigenvectors. After this, `vector(j, re, im)` writes eigenvector j
    /// (length n, real part into re, imaginary into im; for a real eigenvalue im = 0; for a pair
    /// j/j+1 the vector of j is re + i·im and of j+1 its conjugate).
    pub fn eigen(&mut self, n: usize, a: &mut [f64]) -> Result<(&[f64], &[f64]), SchurError> {
        self.solve(n, a, true)?;
        Ok((&self.wr[..n], &self.wi[..n]))
    }

    /// Eigenvector `j` of the last [`SchurWorkspace::eigen`], scaled to unit
    /// Euclidean norm, into `re` + i·`im` (each at least n long).
    pub fn vector(&self, j: usize, re: &mut [f64], im: &mut [f64]) {
        let n = self.n;
        assert!(self.vectors && j < n, "no eigenvector {j} from the last solve");
        let col = |k: usize| &self.v[k * n..(k + 1) * n];
        let (re, im) = (&mut re[..n], &mut im[..n]);
        if self.wi[j] == 0.0 {
            re.copy_from_slice(col(j));
            im.fill(0.0);
        } else if self.wi[j] > 0.0 {
            re.copy_from_slice(col(j));
            im.copy_from_slice(col(j + 1));
        } else {
            re.copy_from_slice(col(j - 1));
            for (x, &y) in im.iter_mut().zip(col(j)) {
                *x = -y;
            }
        }
        let norm = re.iter().chain(im.iter()).map(|x| x * x).sum::<f64>().sqrt();
        if norm > 0.0 {
            let s = 1.0 / norm;
            re.iter_mut().chain(im.iter_mut()).for_each(|x| *x *= s);
        }
    }

    /// The even orders up to 16 (a damped block's state order
    /// 2(n − N_g), e.g. 10 for the paper blade's flap block) run code
    /// compiled for that order; the others the general code. The same
    /// operations in the same order, so the same bits (tested); see
    /// [`Order`].
    fn solve(&mut self, n: usize, a: &mut [f64], vectors: bool) -> Result<(), SchurError> {
        macro_rules! fixed {
            ($($k:literal)*) => {
                match n {
                    $($k => self.solve_at(Fixed::<$k>, a, vectors),)*
                    _ => self.solve_at(n, a, vectors),
                }
            };
        }
        fixed!(2 4 6 8 10 12 14 16)
    }

    fn solve_at(&mut self, o: impl Order, a: &mut [f64], vectors: bool) -> Result<(), SchurError> {
        let n = o.get();
        assert!(n <= self.nmax, "workspace too small");
        assert!(a.len() >= n * n, "matrix slice shorter than n²");
        self.n = n;
        self.vectors = false;
        let a = &mut a[..n * n];
        // (A finite sum of |aᵢⱼ| proves every entry finite, and is cheaper to
        // evaluate than a test per entry.)
        if !sum_abs(a).is_finite() && a.iter().any(|x| !x.is_finite()) {
            return Err(SchurError::NonFinite);
        }
        let (wr, wi) = (&mut self.wr[..n], &mut self.wi[..n]);
        let (scale, work, perm) = (&mut self.scale[..n], &mut self.work[..n], &mut self.perm[..n]);
        let (c, r) = self.norms[..2 * n].split_at_mut(n);
        balance(o, a, scale, c, r);
        eliminate(o, a, perm, work);
        let mut norm = 0.0;
        for i in 0..n {
            norm += sum_abs(&a[i * n + i.saturating_sub(1)..(i + 1) * n]);
        }
        if vectors {
            let v = &mut self.v[..n * n];
            accumulate_elimination(o, a, perm, v);
            francis::<true>(o, a, wr, wi, v, norm)?;
            if norm > 0.0 {
                back_substitute(o, a, wr, wi, norm);
                back_transform(o, a, v);
            }
            for j in 0..n {
                for (x, &d) in v[j * n..(j + 1) * n].iter_mut().zip(scale.iter()) {
                    *x *= d;
                }
            }
        } else {
            francis::<false>(o, a, wr, wi, &mut [], norm)?;
        }
        if wr.iter().chain(wi.iter()).any(|x| !x.is_finite()) {
            return Err(SchurError::NoConvergence);
        }
        self.vectors = vectors;
        Ok(())
    }
}

/// A matrix order: a run-time `usize`, or [`Fixed`], a compile-time one.
///
/// Each step takes its order as `impl Order`, so a fixed order gets its own
/// copy of the step with n a constant: loops of known trip count, index
/// arithmetic folded, bounds checks proven away. Rust never reassociates
/// or contracts floating-point operations, so every copy performs the same
/// operations in the same order as the general code and gives the same
/// bits (`fixed_orders_give_the_bits_of_the_general_code`). Measured on
/// random matrices with vectors, against the general code in the same
/// binary (paired medians): 0.82× the time at n = 4, 0.87–0.89× at 6 to
/// 10, 0.86–0.93× at 12 to 16; at 18 (general code) 0.96–0.99×, noise.
/// The damped k_β sweep (flap block of order 10) takes 6–9 % less per
/// point (docs/performance.md).
trait Order: Copy {
    fn get(self) -> usize;
}

impl Order for usize {
    #[inline(always)]
    fn get(self) -> usize {
        self
    }
}

/// The order `N`, known at compile time.
#[derive(Clone, Copy)]
struct Fixed<const N: usize>;

impl<const N: usize> Order for Fixed<N> {
    #[inline(always)]
    fn get(self) -> usize {
        N
    }
}

/// Σ |xᵢ| with four independent partial sums, so that the loop vectorises.
/// (Used by `balance` too: inlinable across modules.)
#[inline]
fn sum_abs(x: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let chunks = x.chunks_exact(4);
    let rest: f64 = chunks.remainder().iter().map(|v| v.abs()).sum();
    for c in chunks {
        for (s, v) in acc.iter_mut().zip(c) {
            *s += v.abs();
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}
