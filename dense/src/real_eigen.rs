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
//! Measured again with both in one process, alternating (paired medians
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
/// point (docs/performance.md, "Sixth pass").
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

/// xᵀy with four independent partial sums, so that the loop vectorises.
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (xc, yc) = (x.chunks_exact(4), y.chunks_exact(4));
    let rest: f64 = xc.remainder().iter().zip(yc.remainder()).map(|(a, b)| a * b).sum();
    for (a, b) in xc.zip(yc) {
        for k in 0..4 {
            acc[k] += a[k] * b[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}

/// EISPACK `balanc` without permutations: A ← D⁻¹ A D with D = diag(d) of
/// powers of two, until no row/column pair's off-diagonal 1-norm sum drops
/// by 5 % or more. The off-diagonal column and row norms (`c`, `r`) are
/// computed in one row-wise pass and then updated as rows and columns are
/// scaled; convergence is only accepted on freshly computed norms.
fn balance(n: impl Order, a: &mut [f64], d: &mut [f64], c: &mut [f64], r: &mut [f64]) {
    let n = n.get();
    const RADIX: f64 = 2.0;
    d.fill(1.0);
    if n == 0 {
        return;
    }
    let mut fresh = false;
    let mut stale = true;
    // Every accepted step lowers the off-diagonal 1-norm by ≥ 5 % of a
    // row+column sum, so this terminates; the cap is only a safeguard.
    for _sweep in 0..100 {
        if stale {
            c.fill(0.0);
            for (i, row) in a.chunks_exact_mut(n).enumerate() {
                let diag = std::mem::replace(&mut row[i], 0.0);
                for (cj, x) in c.iter_mut().zip(row.iter()) {
                    *cj += x.abs();
                }
                r[i] = sum_abs(row);
                row[i] = diag;
            }
            fresh = true;
            stale = false;
        }
        let mut converged = true;
        for i in 0..n {
            let (c0, r0) = (c[i], r[i]);
            // (Updated norms may have drifted to ≤ 0 by cancellation.)
            if !(c0 > 0.0 && r0 > 0.0) {
                continue;
            }
            let s = c0 + r0;
            if !s.is_finite() {
                continue;
            }
            let mut cc = c0;
            let mut f = 1.0;
            let g = r0 / RADIX;
            while cc < g {
                f *= RADIX;
                cc *= RADIX * RADIX;
            }
            let g = r0 * RADIX;
            while cc >= g {
                f /= RADIX;
                cc /= RADIX * RADIX;
            }
            if (cc + r0) / f < 0.95 * s {
                converged = false;
                fresh = false;
                d[i] *= f;
                let g = 1.0 / f;
                let (gm1, fm1) = (g - 1.0, f - 1.0);
                for (x, cj) in a[i * n..(i + 1) * n].iter_mut().zip(c.iter_mut()) {
                    *cj += x.abs() * gm1;
                    *x *= g;
                }
                for (row, rj) in a.chunks_exact_mut(n).zip(r.iter_mut()) {
                    *rj += row[i].abs() * fm1;
                    row[i] *= f;
                }
                // (Exact: the diagonal entry is unchanged.)
                c[i] = c0 * f;
                r[i] = r0 * g;
            }
        }
        if converged {
            if fresh {
                break;
            }
            // Check on exact norms before stopping.
            stale = true;
        }
    }
}

/// Reduction to upper Hessenberg form by stabilised elementary similarity
/// transformations, Gaussian elimination with partial pivoting (EISPACK
/// `elmhes`): half the flops of a Householder reduction. The multipliers of step m
/// are left below the subdiagonal of column m − 1 and the pivot row in
/// `perm[m]`, for [`accumulate_elimination`].
fn eliminate(n: impl Order, a: &mut [f64], perm: &mut [usize], y: &mut [f64]) {
    let n = n.get();
    for m in 1..n.saturating_sub(1) {
        // Pivot: the first entry of largest magnitude of column m − 1 on or
        // below row m (two interleaved searches, for a shorter chain).
        let (mut p0, mut p1) = (m, m + 1);
        let (mut x0, mut x1) = (a[m * n + m - 1].abs(), a[(m + 1) * n + m - 1].abs());
        let mut j = m + 2;
        while j + 1 < n {
            let (t0, t1) = (a[j * n + m - 1].abs(), a[(j + 1) * n + m - 1].abs());
            if t0 > x0 {
                (x0, p0) = (t0, j);
            }
            if t1 > x1 {
                (x1, p1) = (t1, j + 1);
            }
            j += 2;
        }
        if j < n && a[j * n + m - 1].abs() > x0 {
            (x0, p0) = (a[j * n + m - 1].abs(), j);
        }
        let piv = if x1 > x0 || (x1 == x0 && p1 < p0) { p1 } else { p0 };
        let x = a[piv * n + m - 1];
        perm[m] = piv;
        if piv != m {
            // Swap rows piv and m (columns m − 1..), then columns piv and m.
            let (top, bottom) = a.split_at_mut(piv * n);
            top[m * n + m - 1..(m + 1) * n].swap_with_slice(&mut bottom[m - 1..n]);
            for row in a.chunks_exact_mut(n) {
                row.swap(m, piv);
            }
        }
        if x == 0.0 {
            continue;
        }
        let inv = 1.0 / x;
        for i in m + 1..n {
            let t = a[i * n + m - 1] * inv;
            a[i * n + m - 1] = t;
            y[i] = t;
        }
        let ys = &y[m + 1..n];
        // A ← (L⁻¹ A) L with L = I + y e_mᵀ: row i −= yᵢ row m (i > m,
        // columns m..), then column m += Σᵢ yᵢ column i, fused row by row.
        let (top, rest) = a.split_at_mut((m + 1) * n);
        let pivot_row = &top[m * n + m..];
        // (Four rows at a time, sharing the loads of the pivot row and y.)
        let mut blocks = rest.chunks_exact_mut(4 * n);
        let mut yb = ys.chunks_exact(4);
        for (block, yb) in (&mut blocks).zip(&mut yb) {
            let mut it = block.chunks_exact_mut(n);
            let mut rows = [(); 4].map(|_| &mut it.next().unwrap()[m..]);
            for (row, &yi) in rows.iter_mut().zip(yb) {
                row[0] -= yi * pivot_row[0];
            }
            let d = axpy_dot4(&mut rows, yb, &pivot_row[1..], ys);
            for (row, d) in rows.iter_mut().zip(d) {
                row[0] += d;
            }
        }
        for (row, &yi) in blocks.into_remainder().chunks_exact_mut(n).zip(yb.remainder()) {
            let row = &mut row[m..];
            row[0] -= yi * pivot_row[0];
            row[0] += axpy_dot(&mut row[1..], yi, &pivot_row[1..], ys);
        }
        let mut blocks = top.chunks_exact_mut(4 * n);
        for block in &mut blocks {
            let mut it = block.chunks_exact_mut(n);
            let mut rows = [(); 4].map(|_| &mut it.next().unwrap()[m..]);
            let d = dot4(&rows, ys);
            for (row, d) in rows.iter_mut().zip(d) {
                row[0] += d;
            }
        }
        for row in blocks.into_remainder().chunks_exact_mut(n) {
            let (head, tail) = row.split_at_mut(m + 1);
            head[m] += dot(tail, ys);
        }
    }
}

/// rᵀy for four rows r (each `row[1..]`), two partial sums per row.
#[inline(always)]
fn dot4(rows: &[&mut [f64]; 4], y: &[f64]) -> [f64; 4] {
    let len = y.len();
    let rows = [&rows[0][1..=len], &rows[1][1..=len], &rows[2][1..=len], &rows[3][1..=len]];
    let mut acc = [[0.0; 2]; 4];
    let mut j = 0;
    while j + 2 <= len {
        for (a, row) in acc.iter_mut().zip(rows) {
            a[0] += row[j] * y[j];
            a[1] += row[j + 1] * y[j + 1];
        }
        j += 2;
    }
    if j < len {
        for (a, row) in acc.iter_mut().zip(rows) {
            a[0] += row[j] * y[j];
        }
    }
    acc.map(|a| a[0] + a[1])
}

/// For four rows r (each `row[1..]`): r ← r − aᵣ p, then rᵀy.
#[inline(always)]
fn axpy_dot4(rows: &mut [&mut [f64]; 4], a: &[f64], p: &[f64], y: &[f64]) -> [f64; 4] {
    let len = y.len();
    let p = &p[..len];
    let [r0, r1, r2, r3] = rows;
    let mut rows = [&mut r0[1..=len], &mut r1[1..=len], &mut r2[1..=len], &mut r3[1..=len]];
    let mut acc = [[0.0; 2]; 4];
    let mut j = 0;
    while j + 2 <= len {
        for ((s, row), &ar) in acc.iter_mut().zip(rows.iter_mut()).zip(a) {
            let u = row[j] - ar * p[j];
            let v = row[j + 1] - ar * p[j + 1];
            row[j] = u;
            row[j + 1] = v;
            s[0] += u * y[j];
            s[1] += v * y[j + 1];
        }
        j += 2;
    }
    if j < len {
        for ((s, row), &ar) in acc.iter_mut().zip(rows.iter_mut()).zip(a) {
            let u = row[j] - ar * p[j];
            row[j] = u;
            s[0] += u * y[j];
        }
    }
    acc.map(|s| s[0] + s[1])
}

/// x ← x − a p, then returns xᵀy (four partial sums, so that it vectorises).
fn axpy_dot(x: &mut [f64], a: f64, p: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let xc = x.chunks_exact_mut(4);
    let (pc, yc) = (p.chunks_exact(4), y.chunks_exact(4));
    let mut rest = 0.0;
    for ((x, &p), &y) in xc.into_remainder().iter_mut().zip(pc.remainder()).zip(yc.remainder()) {
        *x -= a * p;
        rest += *x * y;
    }
    for ((x, p), y) in x.chunks_exact_mut(4).zip(pc).zip(yc) {
        for k in 0..4 {
            x[k] -= a * p[k];
            acc[k] += x[k] * y[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}

/// Forms the transformation of [`eliminate`] in `v` (column-major),
/// EISPACK `eltran`.
fn accumulate_elimination(n: impl Order, a: &[f64], perm: &[usize], v: &mut [f64]) {
    let n = n.get();
    v.fill(0.0);
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    for mp in (1..n.saturating_sub(1)).rev() {
        for i in mp + 1..n {
            v[mp * n + i] = a[i * n + mp - 1];
        }
        let i = perm[mp];
        if i != mp {
            for j in mp..n {
                v[j * n + mp] = v[j * n + i];
                v[j * n + i] = 0.0;
            }
            v[mp * n + i] = 1.0;
        }
    }
}

/// Range of p² + q² + r² in which the reflector of a QR step needs no
/// scaling: its largest component squared is then a normal number.
const SAFE_MIN: f64 = 1e-280;
const SAFE_MAX: f64 = 1e280;

/// Francis double-shift QR iteration on the Hessenberg `h` (EISPACK
/// `hqr` / `hqr2`, as in JAMA). With `VECTORS` the whole matrix is updated
/// (leaving the real Schur form, with the eigenvalue shifts added back on
/// the diagonal) and the transformations accumulate into `v`; without, each
/// sweep touches only the active unreduced block.
fn francis<const VECTORS: bool>(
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

/// Complex division (xr + i xi) / (yr + i yi) without needless overflow.
fn cdiv(xr: f64, xi: f64, yr: f64, yi: f64) -> (f64, f64) {
    if yr.abs() > yi.abs() {
        let r = yi / yr;
        let d = yr + r * yi;
        ((xr + r * xi) / d, (xi - r * xr) / d)
    } else {
        let r = yr / yi;
        let d = yi + r * yr;
        ((r * xr + xi) / d, (r * xi - xr) / d)
    }
}

/// Σⱼ h[i, j] h[j, c] over j = l..=en for each column c of `cols`, with
/// four partial sums each (the sums of back-substitution are otherwise
/// bound by the latency of their additions).
#[inline(always)]
fn dot_columns<const C: usize>(h: &[f64], n: usize, i: usize, l: usize, en: usize, cols: [usize; C]) -> [f64; C] {
    let row = &h[i * n + l..=i * n + en];
    let mut acc = [[0.0; 4]; C];
    let mut chunks = row.chunks_exact(4);
    let mut j = l;
    for ch in &mut chunks {
        for (a, &c) in acc.iter_mut().zip(&cols) {
            for t in 0..4 {
                a[t] += ch[t] * h[(j + t) * n + c];
            }
        }
        j += 4;
    }
    let mut out = [0.0; C];
    for ((o, a), &c) in out.iter_mut().zip(&acc).zip(&cols) {
        let mut rest = 0.0;
        for (t, &x) in chunks.remainder().iter().enumerate() {
            rest += x * h[(j + t) * n + c];
        }
        *o = (a[0] + a[1]) + (a[2] + a[3]) + rest;
    }
    out
}

/// Eigenvectors of the real Schur form `h` by back-substitution (the second
/// half of EISPACK `hqr2`), overwriting its upper triangle: column j holds
/// the vector of a real eigenvalue j, columns j, j+1 the real and imaginary
/// parts of the vector of the pair member with positive imaginary part.
fn back_substitute(n: impl Order, h: &mut [f64], wr: &[f64], wi: &[f64], norm: f64) {
    let n = n.get();
    let eps = f64::EPSILON;
    let (mut z, mut s, mut r) = (0.0, 0.0, 0.0);
    for en in (0..n).rev() {
        let p = wr[en];
        let q = wi[en];
        if q == 0.0 {
            // Real vector.
            let mut l = en;
            h[en * n + en] = 1.0;
            for i in (0..en).rev() {
                let w = h[i * n + i] - p;
                let ra = dot_columns::<1>(h, n, i, l, en, [en])[0];
                if wi[i] < 0.0 {
                    z = w;
                    s = ra;
                    continue;
                }
                l = i;
                if wi[i] == 0.0 {
                    h[i * n + en] = if w != 0.0 { -ra / w } else { -ra / (eps * norm) };
                } else {
                    // Solve the real 2×2 system of a pair block.
                    let x = h[i * n + i + 1];
                    let y = h[(i + 1) * n + i];
                    let q = (wr[i] - p) * (wr[i] - p) + wi[i] * wi[i];
                    let t = (x * s - z * ra) / q;
                    h[i * n + en] = t;
                    h[(i + 1) * n + en] = if x.abs() > z.abs() { (-ra - w * t) / x } else { (-s - y * t) / z };
                }
                // Overflow control.
                let t = h[i * n + en].abs();
                if (eps * t) * t > 1.0 {
                    for j in i..=en {
                        h[j * n + en] /= t;
                    }
                }
            }
        } else if q < 0.0 {
            // Complex vector of the pair (na, en); its last component is
            // imaginary, so the block is triangular.
            let na = en - 1;
            let mut l = na;
            if h[en * n + na].abs() > h[na * n + en].abs() {
                h[na * n + na] = q / h[en * n + na];
                h[na * n + en] = -(h[en * n + en] - p) / h[en * n + na];
            } else {
                let (cr, ci) = cdiv(0.0, -h[na * n + en], h[na * n + na] - p, q);
                h[na * n + na] = cr;
                h[na * n + en] = ci;
            }
            h[en * n + na] = 0.0;
            h[en * n + en] = 1.0;
            for i in (0..na).rev() {
                let [ra, sa] = dot_columns::<2>(h, n, i, l, en, [na, en]);
                let w = h[i * n + i] - p;
                if wi[i] < 0.0 {
                    z = w;
                    r = ra;
                    s = sa;
                    continue;
                }
                l = i;
                if wi[i] == 0.0 {
                    let (cr, ci) = cdiv(-ra, -sa, w, q);
                    h[i * n + na] = cr;
                    h[i * n + en] = ci;
                } else {
                    // Solve the complex 2×2 system of a pair block.
                    let x = h[i * n + i + 1];
                    let y = h[(i + 1) * n + i];
                    let mut vr = (wr[i] - p) * (wr[i] - p) + wi[i] * wi[i] - q * q;
                    let vi = (wr[i] - p) * 2.0 * q;
                    if vr == 0.0 && vi == 0.0 {
                        vr = eps * norm * (w.abs() + q.abs() + x.abs() + y.abs() + z.abs());
                    }
                    let (cr, ci) = cdiv(x * r - z * ra + q * sa, x * s - z * sa - q * ra, vr, vi);
                    h[i * n + na] = cr;
                    h[i * n + en] = ci;
                    if x.abs() > z.abs() + q.abs() {
                        h[(i + 1) * n + na] = (-ra - w * cr + q * ci) / x;
                        h[(i + 1) * n + en] = (-sa - w * ci - q * cr) / x;
                    } else {
                        let (cr, ci) = cdiv(-r - y * cr, -s - y * ci, z, q);
                        h[(i + 1) * n + na] = cr;
                        h[(i + 1) * n + en] = ci;
                    }
                }
                // Overflow control.
                let t = h[i * n + na].abs().max(h[i * n + en].abs());
                if (eps * t) * t > 1.0 {
                    for j in i..=en {
                        h[j * n + na] /= t;
                        h[j * n + en] /= t;
                    }
                }
            }
        }
    }
}

/// V ← V X with X the upper triangle of `h` left by [`back_substitute`]
/// (`v` column-major; columns are done last to first so each reads only
/// columns not yet overwritten).
fn back_transform(n: impl Order, h: &[f64], v: &mut [f64]) {
    let n = n.get();
    for j in (0..n).rev() {
        let (left, right) = v.split_at_mut(j * n);
        let col = &mut right[..n];
        let d = h[j * n + j];
        col.iter_mut().for_each(|x| *x *= d);
        // Four columns at a time (one load and store of `col` for four
        // updates; the sums are still formed in order).
        let mut blocks = left.chunks_exact(4 * n);
        for (b, block) in (&mut blocks).enumerate() {
            let k = 4 * b;
            let t = [h[k * n + j], h[(k + 1) * n + j], h[(k + 2) * n + j], h[(k + 3) * n + j]];
            let (c0, rest) = block.split_at(n);
            let (c1, rest) = rest.split_at(n);
            let (c2, c3) = rest.split_at(n);
            for ((((x, &a), &b), &c), &e) in col.iter_mut().zip(c0).zip(c1).zip(c2).zip(c3) {
                *x = *x + t[0] * a + t[1] * b + t[2] * c + t[3] * e;
            }
        }
        let k0 = j - j % 4;
        for (k, y) in blocks.remainder().chunks_exact(n).enumerate().map(|(i, y)| (k0 + i, y)) {
            let t = h[k * n + j];
            if t != 0.0 {
                for (x, &y) in col.iter_mut().zip(y) {
                    *x += t * y;
                }
            }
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

    fn random(n: usize, seed: &mut u64) -> Vec<f64> {
        (0..n * n).map(|_| lcg(seed)).collect()
    }

    fn frobenius(a: &[f64]) -> f64 {
        a.iter().map(|x| x * x).sum::<f64>().sqrt()
    }

    /// An orthogonal matrix (row-major): the product of two random
    /// Householder reflectors.
    fn orthogonal(n: usize, seed: &mut u64) -> Vec<f64> {
        let mut q: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
        for _ in 0..2 {
            let u: Vec<f64> = (0..n).map(|_| lcg(seed)).collect();
            let uu: f64 = u.iter().map(|x| x * x).sum();
            // q ← q (I − 2 u uᵀ / uᵀu)
            for i in 0..n {
                let f = 2.0 * (0..n).map(|j| q[i * n + j] * u[j]).sum::<f64>() / uu;
                for j in 0..n {
                    q[i * n + j] -= f * u[j];
                }
            }
        }
        q
    }

    /// Q B Qᵀ.
    fn similar(n: usize, q: &[f64], b: &[f64]) -> Vec<f64> {
        let mut qb = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                qb[i * n + j] = (0..n).map(|k| q[i * n + k] * b[k * n + j]).sum();
            }
        }
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).map(|k| qb[i * n + k] * q[j * n + k]).sum();
            }
        }
        a
    }

    /// Pairs every eigenvalue of ours with the nearest unused one of
    /// `want` and returns the largest distance.
    fn spectrum_distance(wr: &[f64], wi: &[f64], want: &[(f64, f64)]) -> f64 {
        assert_eq!(wr.len(), want.len());
        let mut used = vec![false; want.len()];
        let mut worst: f64 = 0.0;
        for (&re, &im) in wr.iter().zip(wi) {
            let (k, d) = want
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, &(a, b))| (k, (re - a).hypot(im - b)))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap();
            used[k] = true;
            worst = worst.max(d);
        }
        worst
    }

    fn faer_eigenvalues(n: usize, a: &[f64]) -> Vec<(f64, f64)> {
        let m = Mat::<f64>::from_fn(n, n, |i, j| a[i * n + j]);
        m.eigenvalues().unwrap().iter().map(|c| (c.re, c.im)).collect()
    }

    /// Conjugate pairs adjacent, positive imaginary part first.
    fn assert_pair_layout(wr: &[f64], wi: &[f64]) {
        let mut j = 0;
        while j < wr.len() {
            if wi[j] == 0.0 {
                j += 1;
            } else {
                assert!(wi[j] > 0.0 && wi[j + 1] == -wi[j] && wr[j + 1] == wr[j], "pair at {j}: {wr:?} {wi:?}");
                j += 2;
            }
        }
    }

    /// max over j of ‖A x − λ x‖ / (‖A‖_F ‖x‖) for every pair from `eigen`.
    fn max_residual(ws: &mut SchurWorkspace, n: usize, a: &[f64]) -> f64 {
        let mut h = a.to_vec();
        let (wr, wi) = ws.eigen(n, &mut h).unwrap();
        let (wr, wi) = (wr.to_vec(), wi.to_vec());
        assert_pair_layout(&wr, &wi);
        let norm = frobenius(a).max(f64::MIN_POSITIVE);
        let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
        let mut worst: f64 = 0.0;
        for j in 0..n {
            ws.vector(j, &mut re, &mut im);
            let xnorm = re.iter().chain(&im).map(|x| x * x).sum::<f64>().sqrt();
            assert!((xnorm - 1.0).abs() < 1e-12, "vector {j} not normalised: {xnorm}");
            let mut res = 0.0;
            for i in 0..n {
                let ar: f64 = (0..n).map(|k| a[i * n + k] * re[k]).sum();
                let ai: f64 = (0..n).map(|k| a[i * n + k] * im[k]).sum();
                let dr = ar - (wr[j] * re[i] - wi[j] * im[i]);
                let di = ai - (wr[j] * im[i] + wi[j] * re[i]);
                res += dr * dr + di * di;
            }
            worst = worst.max(res.sqrt() / (norm * xnorm));
        }
        worst
    }

    #[test]
    fn eigenvalues_match_faer_on_random_matrices() {
        let mut ws = SchurWorkspace::new(33);
        let mut seed = 11;
        for n in [1usize, 2, 3, 7, 24, 33] {
            for _ in 0..4 {
                let a = random(n, &mut seed);
                let want = faer_eigenvalues(n, &a);
                let norm = frobenius(&a);
                for vectors in [false, true] {
                    let mut h = a.clone();
                    let (wr, wi) = if vectors { ws.eigen(n, &mut h) } else { ws.eigenvalues(n, &mut h) }.unwrap();
                    assert_pair_layout(wr, wi);
                    let d = spectrum_distance(wr, wi, &want);
                    assert!(d <= 1e-10 * norm, "n = {n}, vectors = {vectors}: eigenvalues off by {d:e}");
                }
            }
        }
    }

    #[test]
    fn eigenpairs_satisfy_the_defining_identity() {
        let mut ws = SchurWorkspace::new(40);
        let mut seed = 5;
        for n in [1usize, 2, 3, 7, 24, 33, 40] {
            for _ in 0..4 {
                let a = random(n, &mut seed);
                let res = max_residual(&mut ws, n, &a);
                assert!(res <= 1e-12, "n = {n}: residual {res:e}");
            }
        }
    }

    #[test]
    fn balancing_handles_badly_scaled_matrices() {
        let mut ws = SchurWorkspace::new(24);
        let mut seed = 3;
        for n in [7usize, 24] {
            let a = random(n, &mut seed);
            // D A D⁻¹ with D spanning 1e-4..1e4: entries from ≈1e-9 to ≈1e8.
            let d: Vec<f64> = (0..n).map(|i| 10f64.powf(-4.0 + 8.0 * i as f64 / (n - 1) as f64)).collect();
            let s: Vec<f64> = (0..n * n).map(|k| d[k / n] * a[k] / d[k % n]).collect();
            // Same spectrum as the well-scaled A, to the accuracy of A.
            let want = faer_eigenvalues(n, &a);
            let mut h = s.clone();
            let (wr, wi) = ws.eigenvalues(n, &mut h).unwrap();
            let dist = spectrum_distance(wr, wi, &want);
            assert!(dist <= 1e-10 * frobenius(&a), "n = {n}: eigenvalues off by {dist:e}");
            let res = max_residual(&mut ws, n, &s);
            assert!(res <= 1e-12, "n = {n}: residual {res:e}");
            // Stronger: y = D⁻¹ x is an eigenvector of A to A's accuracy.
            let (wr, wi) = ws.eigen(n, &mut s.clone()).unwrap();
            let (wr, wi) = (wr.to_vec(), wi.to_vec());
            let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
            for j in 0..n {
                ws.vector(j, &mut re, &mut im);
                let yr: Vec<f64> = (0..n).map(|i| re[i] / d[i]).collect();
                let yi: Vec<f64> = (0..n).map(|i| im[i] / d[i]).collect();
                let (mut res, mut ynorm) = (0.0, 0.0);
                for i in 0..n {
                    let ar: f64 = (0..n).map(|k| a[i * n + k] * yr[k]).sum();
                    let ai: f64 = (0..n).map(|k| a[i * n + k] * yi[k]).sum();
                    let dr = ar - (wr[j] * yr[i] - wi[j] * yi[i]);
                    let di = ai - (wr[j] * yi[i] + wi[j] * yr[i]);
                    res += dr * dr + di * di;
                    ynorm += yr[i] * yr[i] + yi[i] * yi[i];
                }
                let rel = res.sqrt() / (frobenius(&a) * ynorm.sqrt());
                assert!(rel <= 1e-10, "n = {n}, vector {j}: unscaled residual {rel:e}");
            }
        }
    }

    #[test]
    fn known_spectrum_of_rotated_block_diagonal_matrix() {
        // Blocks [[a, b], [−b, a]] (eigenvalues a ± ib) and real diagonal
        // entries, hidden by an orthogonal similarity.
        let pairs = [(0.5, 2.0), (-1.0, 0.25), (3.0, 1.0), (0.5, 0.5)];
        let reals = [1.5, -2.0, 0.0, 4.0, -0.75];
        let n = 2 * pairs.len() + reals.len();
        let mut b = vec![0.0; n * n];
        let mut want = Vec::new();
        for (k, &(re, im)) in pairs.iter().enumerate() {
            let i = 2 * k;
            b[i * n + i] = re;
            b[(i + 1) * n + i + 1] = re;
            b[i * n + i + 1] = im;
            b[(i + 1) * n + i] = -im;
            want.push((re, im));
            want.push((re, -im));
        }
        for (k, &re) in reals.iter().enumerate() {
            let i = 2 * pairs.len() + k;
            b[i * n + i] = re;
            want.push((re, 0.0));
        }
        let mut seed = 99;
        let q = orthogonal(n, &mut seed);
        let a = similar(n, &q, &b);
        let mut ws = SchurWorkspace::new(n);
        for vectors in [false, true] {
            let mut h = a.clone();
            let (wr, wi) = if vectors { ws.eigen(n, &mut h) } else { ws.eigenvalues(n, &mut h) }.unwrap();
            assert_pair_layout(wr, wi);
            assert_eq!(wi.iter().filter(|&&x| x != 0.0).count(), 2 * pairs.len());
            let d = spectrum_distance(wr, wi, &want);
            assert!(d <= 1e-12 * frobenius(&a), "eigenvalues off by {d:e}");
        }
        assert!(max_residual(&mut ws, n, &a) <= 1e-12);
    }

    #[test]
    fn cyclic_permutations_need_exceptional_shifts() {
        // The cyclic shift has all its eigenvalues (the n-th roots of
        // unity) on the unit circle: the standard Francis shifts are 0 and
        // the plain iteration stagnates.
        let mut ws = SchurWorkspace::new(8);
        for n in [3usize, 4, 5, 8] {
            let mut a = vec![0.0; n * n];
            for i in 0..n {
                a[((i + 1) % n) * n + i] = 1.0;
            }
            let want: Vec<(f64, f64)> =
                (0..n).map(|k| (std::f64::consts::TAU * k as f64 / n as f64).sin_cos()).map(|(s, c)| (c, s)).collect();
            for vectors in [false, true] {
                let mut h = a.clone();
                let (wr, wi) = if vectors { ws.eigen(n, &mut h) } else { ws.eigenvalues(n, &mut h) }.unwrap();
                assert_pair_layout(wr, wi);
                let d = spectrum_distance(wr, wi, &want);
                assert!(d <= 1e-12, "n = {n}: eigenvalues off by {d:e}");
            }
            assert!(max_residual(&mut ws, n, &a) <= 1e-12);
        }
    }

    #[test]
    fn fixed_orders_give_the_bits_of_the_general_code() {
        // `solve` runs the even orders up to 16 through code compiled for
        // that order; the general code (`solve_at` with a run-time order)
        // must give the same bits: eigenvalues, the Schur form left in the
        // matrix, and every eigenvector. Random, badly scaled (balancing at
        // work) and cyclic (exceptional shifts) matrices, every order from
        // 1 to 18, with and without vectors.
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let mut seed = 11;
        for n in 1usize..=18 {
            let d: Vec<f64> = (0..n).map(|i| 10f64.powf(-3.0 + 6.0 * i as f64 / n as f64)).collect();
            let graded: Vec<f64> = random(n, &mut seed).iter().enumerate().map(|(k, x)| d[k / n] * x / d[k % n]).collect();
            let mut cyclic = vec![0.0; n * n];
            for i in 0..n {
                cyclic[((i + 1) % n) * n + i] = 1.0;
            }
            for a in [random(n, &mut seed), graded, cyclic] {
                for vectors in [false, true] {
                    let (mut fixed, mut general) = (SchurWorkspace::new(n), SchurWorkspace::new(n));
                    let (mut hf, mut hg) = (a.clone(), a.clone());
                    fixed.solve(n, &mut hf, vectors).unwrap();
                    general.solve_at(n, &mut hg, vectors).unwrap();
                    assert_eq!(bits(&fixed.wr[..n]), bits(&general.wr[..n]), "n = {n}: real parts");
                    assert_eq!(bits(&fixed.wi[..n]), bits(&general.wi[..n]), "n = {n}: imaginary parts");
                    assert_eq!(bits(&hf), bits(&hg), "n = {n}, vectors = {vectors}: the matrix left behind");
                    if vectors {
                        assert_eq!(bits(&fixed.v[..n * n]), bits(&general.v[..n * n]), "n = {n}: eigenvectors");
                    }
                }
            }
        }
    }

    #[test]
    fn extreme_entries_do_not_panic() {
        // Outcome unspecified (Ok or Err) but it must return.
        let mut ws = SchurWorkspace::new(6);
        let mut seed = 31;
        for big in [1e150, 1e300, f64::MAX] {
            for tiny in [1e-150, 1e-300, f64::MIN_POSITIVE * 0.5] {
                let mut a = random(6, &mut seed);
                a[3] *= big;
                a[17] *= big;
                a[20] *= tiny;
                a[35] = tiny;
                let _ = ws.eigenvalues(6, &mut a.clone());
                let _ = ws.eigen(6, &mut a.clone());
            }
        }
    }

    #[test]
    fn two_by_two_complex_pair() {
        let mut ws = SchurWorkspace::new(2);
        // [[1, −2], [3, 1]]: 1 ± i√6.
        let a = [1.0, -2.0, 3.0, 1.0];
        let (wr, wi) = ws.eigenvalues(2, &mut a.clone()).unwrap();
        assert!((wr[0] - 1.0).abs() < 1e-15 && (wr[1] - 1.0).abs() < 1e-15);
        assert!((wi[0] - 6f64.sqrt()).abs() < 1e-15 && wi[1] == -wi[0]);
        assert!(max_residual(&mut ws, 2, &a) <= 1e-15);
        // A rotation: ±i.
        let a = [0.0, 1.0, -1.0, 0.0];
        let (wr, wi) = ws.eigen(2, &mut a.clone()).unwrap();
        assert_eq!((wr[0], wr[1], wi[0], wi[1]), (0.0, 0.0, 1.0, -1.0));
        let (mut re, mut im) = ([0.0; 2], [0.0; 2]);
        ws.vector(1, &mut re, &mut im);
        // A x = −i x: x₂ = −i x₁.
        assert!((re[1] - im[0]).abs() < 1e-15 && (im[1] + re[0]).abs() < 1e-15, "{re:?} {im:?}");
        assert!(max_residual(&mut ws, 2, &a) <= 1e-15);
    }

    #[test]
    fn repeated_eigenvalues() {
        let mut ws = SchurWorkspace::new(6);
        let n = 5;
        let eye: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
        let (wr, wi) = ws.eigenvalues(n, &mut eye.clone()).unwrap();
        assert!(wr.iter().all(|&x| x == 1.0) && wi.iter().all(|&x| x == 0.0));
        assert_eq!(max_residual(&mut ws, n, &eye), 0.0);
        // Jordan block J₄(2), as is and hidden by an orthogonal similarity
        // (then the eigenvalues move by ≈ ε^¼).
        let n = 4;
        let mut j = vec![0.0; n * n];
        for i in 0..n {
            j[i * n + i] = 2.0;
            if i + 1 < n {
                j[i * n + i + 1] = 1.0;
            }
        }
        let (wr, wi) = ws.eigenvalues(n, &mut j.clone()).unwrap();
        assert!(wr.iter().all(|&x| x == 2.0) && wi.iter().all(|&x| x == 0.0));
        let mut seed = 17;
        let a = similar(n, &orthogonal(n, &mut seed), &j);
        for vectors in [false, true] {
            let mut h = a.clone();
            let (wr, wi) = if vectors { ws.eigen(n, &mut h) } else { ws.eigenvalues(n, &mut h) }.unwrap();
            for (&re, &im) in wr.iter().zip(wi) {
                assert!((re - 2.0).hypot(im) < 1e-3, "{re} + {im}i");
            }
        }
        assert!(max_residual(&mut ws, n, &a) <= 1e-12);
        assert!(max_residual(&mut ws, n, &j) <= 1e-12);
    }

    #[test]
    fn zero_and_empty_matrices() {
        let mut ws = SchurWorkspace::new(6);
        let n = 6;
        let (wr, wi) = ws.eigenvalues(n, &mut [0.0; 36]).unwrap();
        assert!(wr.iter().chain(wi).all(|&x| x == 0.0));
        let (wr, wi) = ws.eigen(n, &mut [0.0; 36]).unwrap();
        assert!(wr.iter().chain(wi).all(|&x| x == 0.0));
        assert_eq!(max_residual(&mut ws, n, &[0.0; 36]), 0.0);
        let (wr, _) = ws.eigen(0, &mut []).unwrap();
        assert!(wr.is_empty());
    }

    #[test]
    fn non_finite_input_is_an_error() {
        let mut ws = SchurWorkspace::new(7);
        let mut seed = 23;
        let n = 7;
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for at in [0, 24, n * n - 1] {
                let mut a = random(n, &mut seed);
                a[at] = bad;
                assert_eq!(ws.eigenvalues(n, &mut a.clone()), Err(SchurError::NonFinite));
                assert_eq!(ws.eigen(n, &mut a.clone()).map(|_| ()), Err(SchurError::NonFinite));
            }
        }
        // The workspace stays usable.
        let a = random(n, &mut seed);
        assert!(max_residual(&mut ws, n, &a) <= 1e-12);
    }
}
