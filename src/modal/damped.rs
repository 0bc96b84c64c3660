//! Allocation-free kernel for the damped constrained eigenproblem (R2 ≠ 0
//! or B̃ ≠ 0): the structured reduction of the Eq. (28) pencil to a
//! standard eigenproblem of order 2(N − N_g) before any dense QR.
//!
//! In Laplace form the constrained equations (Eqs. 7 and 28, R3 = R1ᵀ,
//! R4 = R2ᵀ) read
//!
//! ```text
//! (s²Ã + sB̃ + C̃) q + (R1 + sR2)ᵀ λ = 0,     (R1 + sR2) q = 0.
//! ```
//!
//! Scaling as in [`crate::modal`]'s pencil path (σ = s/ω_ref, rows of
//! [R1 | ω_ref R2] normalised) makes every block O(1). Then:
//!
//! 1. Ã = L Lᵀ (Cholesky) and p = Lᵀ q make the mass the identity.
//! 2. The N_g rows with R2 = 0 (geometric) and the N_d damped rows are
//!    split. One Householder QR of [Ĝ_gᵀ | Ĥ_dᵀ] (Ĝ = R1 L⁻ᵀ,
//!    Ĥ = ω_ref R2 L⁻ᵀ) gives p = Q ζ̃ with ζ̃ = (0, ζ1, ζ2): the geometric
//!    rows vanish identically, and the damped rows read
//!    (Ga + σ R) ζ1 + Gb ζ2 = 0 with R (N_d × N_d) lower triangular.
//! 3. So ζ1 is a first-order coordinate, σ ζ1 = J ζ with
//!    J = −R⁻¹[Ga Gb], and the generalised momentum
//!    π = σ ζ1 + D̄₁ ζ + Rᵀ λ obeys σ π = −K̄₁ ζ − Gaᵀ λ, with
//!    λ = R⁻ᵀ(π − (J + D̄₁) ζ).
//! 4. The state x = (ζ1, ζ2, σ ζ2, π) of order 2(N − N_g) then satisfies
//!    σ x = A x, a real standard eigenproblem solved by the hand-written
//!    balanced Hessenberg QR of [`auxblade_dense::real_eigen`]. Its eigenvalues are all
//!    finite: the infinite eigenvalues of the pencil never arise.
//!
//! The only inverse is of R, the damped rows' velocity part in the mass
//! metric. When a damper is so weak that R is nearly singular (the pencil
//! then has eigenvalues ~ 1/c that approach infinity), when Ã is not
//! positive definite, or when the damped rows' velocity parts are
//! dependent, the kernel returns [`DampedError::NeedsPencil`] and callers
//! use the full-pencil QZ, which handles those cases.
//!
//! Coordinates that no entry of Ã, B̃, C̃ or of a row couples form separate
//! blocks ([`DampedWorkspace`]), each reduced and solved on its own. A block
//! whose inputs are bit-for-bit those of its last successful solve keeps
//! that solve (compared, not assumed): a sweep over one root spring
//! (k_beta) solves the flap block only, and the lag and torsion blocks'
//! eigenpairs carry over. Callers
//! then polish each eigenvalue with [`rayleigh_polish`], which removes the
//! ε·max|σ|² loss for the blade's own modes when the system is symmetric.
//!
//! Hand-written rather than built from faer calls for the same reason as
//! [`crate::modal::undamped`]: at N ≈ 15 the per-call setup of general routines costs
//! more than the arithmetic, and sweeps want tens of µs per point with no
//! allocation.

pub use super::error::DampedError;
use crate::constraints::assemble::SystemView;
use crate::modal::blocks::{BlockCache, Blocks};
use auxblade_dense::real_eigen::SchurWorkspace;
use faer::c64;

/// Smallest |R_ii| (damped rows' velocity parts in the mass metric, on the
/// normalised pencil) for which the reduction is attempted at all.
const R_MIN: f64 = 1e-7;

/// Largest |σ| = |s|/ω_ref accepted from the reduction. A weak damper on a
/// natural condition gives eigenvalues σ ~ 1/c, and with them entries
/// ~ 1/c² in the reduced matrix (λ = R⁻ᵀ(π − Jζ) cancels terms ~ 1/c), so
/// the other eigenvalues carry errors ≈ ε·max|σ|². Measured on the paper
/// blade's articulated root against QZ, without the Rayleigh polish:
/// max|σ| = 1.3e3 → relative error 4e-11; 2.6e3 → 1.5e-10; 2.6e4 → 2e-9.
/// Above this bound the pencil's QZ, which never forms R⁻¹, is used.
const SIGMA_MAX: f64 = 2e3;

/// The reduction of one uncoupled block of coordinates.
#[derive(Debug, Clone)]
struct Block {
    nmax: usize,
    // Problem of the last solve.
    n: usize,
    nl: usize,
    m1: usize,
    m2: usize,
    w: f64,
    cn: f64,
    /// Row order: geometric rows first, then damped rows (original indices).
    order: Vec<usize>,
    rho: Vec<f64>,
    l: Vec<f64>,
    /// L⁻¹ K L⁻ᵀ then Qᵀ(·)Q; likewise for D.
    k: Vec<f64>,
    d: Vec<f64>,
    /// QR columns (stored as rows): after the QR, row j holds R[0..=j][j].
    cols: Vec<f64>,
    /// Ĝ_d rows, transformed to Qᵀ ĝ.
    gd: Vec<f64>,
    v: Vec<f64>,
    beta: Vec<f64>,
    /// J (N_d × n'), Λζ (N_d × n'), Λπ (N_d × N_d).
    j: Vec<f64>,
    lz: Vec<f64>,
    lp: Vec<f64>,
    amat: Vec<f64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    xre: Vec<f64>,
    xim: Vec<f64>,
    sre: Vec<f64>,
    sim: Vec<f64>,
    cz: Vec<c64>,
    cl: Vec<c64>,
    cg: Vec<c64>,
    schur: SchurWorkspace,
    /// Ã, B̃, C̃, R1 and R2 of the last solve, whether it succeeded on
    /// them, and its stamp (see [`DampedWorkspace::origin`]): a point that
    /// leaves the block's inputs bit-for-bit the same keeps the last
    /// solve's eigenvalues and Schur vectors, which the same inputs would
    /// give again (a spring's axis changes its own block only).
    cache: BlockCache,
}

impl Block {
    fn new(nmax: usize) -> Block {
        let z = |m: usize| vec![0.0; m];
        Block {
            nmax,
            n: 0,
            nl: 0,
            m1: 0,
            m2: 0,
            w: 1.0,
            cn: 1.0,
            order: vec![0; nmax],
            rho: z(nmax),
            l: z(nmax * nmax),
            k: z(nmax * nmax),
            d: z(nmax * nmax),
            cols: z(nmax * nmax),
            gd: z(nmax * nmax),
            v: z(nmax * nmax),
            beta: z(nmax),
            j: z(nmax * nmax),
            lz: z(nmax * nmax),
            lp: z(nmax * nmax),
            amat: z(4 * nmax * nmax),
            tmp: z(2 * nmax),
            tmp2: z(2 * nmax),
            xre: z(2 * nmax),
            xim: z(2 * nmax),
            sre: z(2 * nmax),
            sim: z(2 * nmax),
            cz: vec![c64::new(0.0, 0.0); nmax],
            cl: vec![c64::new(0.0, 0.0); nmax],
            cg: vec![c64::new(0.0, 0.0); nmax],
            schur: SchurWorkspace::new(2 * nmax),
            cache: BlockCache::with_capacity(3 * nmax * nmax + 2 * nmax * nmax),
        }
    }

    /// As [`DampedWorkspace::solve`], for one block.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &mut self,
        n: usize,
        a: &[f64],
        b: &[f64],
        c: &[f64],
        nl: usize,
        r1: &[f64],
        r2: &[f64],
        vectors: bool,
    ) -> Result<(&[f64], &[f64]), DampedError> {
        assert!(n <= self.nmax, "workspace too small");
        if nl > n {
            return Err(DampedError::Dependent);
        }
        let parts = [&a[..n * n], &b[..n * n], &c[..n * n], &r1[..nl * n], &r2[..nl * n]];
        if self.cache.keep(true, parts, vectors) {
            // The state order 2(n − N_g) of that solve.
            let nn = 2 * (n - self.m1);
            return Ok((&self.sre[..nn], &self.sim[..nn]));
        }
        self.n = n;
        self.nl = nl;
        let fro = |m: &[f64]| m.iter().map(|v| v * v).sum::<f64>().sqrt();
        let (an, cn) = (fro(&a[..n * n]), fro(&c[..n * n]));
        let w = if an > 0.0 && cn > 0.0 { (cn / an).sqrt() } else { 1.0 };
        let cn = cn.max(1e-300);
        let an = an.max(1e-300);
        self.w = w;
        self.cn = cn;

        // Rows: ρ_i = ‖[R1_i | ω R2_i]‖; geometric rows from the front of
        // `order`, damped ones from the back (then put back in row order).
        let (mut m1, mut back) = (0, nl);
        for i in 0..nl {
            let s1: f64 = (0..n).map(|j| r1[i * n + j].powi(2)).sum();
            let s2: f64 = (0..n).map(|j| (w * r2[i * n + j]).powi(2)).sum();
            let rho = (s1 + s2).sqrt();
            if rho == 0.0 || !rho.is_finite() {
                return Err(DampedError::Dependent);
            }
            self.rho[i] = rho;
            if s2.sqrt() <= 1e-15 * rho {
                self.order[m1] = i;
                m1 += 1;
            } else {
                back -= 1;
                self.order[back] = i;
            }
        }
        self.order[m1..nl].reverse();
        let m2 = nl - m1;
        self.m1 = m1;
        self.m2 = m2;

        // Cholesky of M = Ã/‖Ã‖.
        let l = &mut self.l;
        for i in 0..n {
            for j in 0..=i {
                let mut s = a[i * n + j] / an;
                for k in 0..j {
                    s -= l[i * n + k] * l[j * n + k];
                }
                if i == j {
                    if s <= 0.0 || !s.is_finite() {
                        return Err(DampedError::NeedsPencil("Ã is not positive definite"));
                    }
                    l[i * n + i] = s.sqrt();
                } else {
                    l[i * n + j] = s / l[j * n + j];
                }
            }
        }
        // K̂ = L⁻¹ (C̃/‖C̃‖) L⁻ᵀ and D̂ = L⁻¹ (ω B̃/‖C̃‖) L⁻ᵀ (general).
        congruence(n, l, c, 1.0 / cn, &mut self.k, &mut self.tmp2);
        congruence(n, l, b, w / cn, &mut self.d, &mut self.tmp2);

        // QR columns: ĝ of the geometric rows, then ĥ of the damped rows;
        // and ĝ of the damped rows (transformed below with the reflectors).
        for (jj, &row) in self.order[..nl].iter().enumerate() {
            let s = 1.0 / self.rho[row];
            let (src, f) = if jj < m1 { (r1, s) } else { (r2, w * s) };
            forward(n, l, |i| f * src[row * n + i], &mut self.cols[jj * n..(jj + 1) * n]);
            if jj >= m1 {
                let g = &mut self.gd[(jj - m1) * n..(jj - m1 + 1) * n];
                forward(n, l, |i| s * r1[row * n + i], g);
            }
        }
        // Householder QR; each reflector also goes to K̂, D̂ (both sides) and
        // to the damped rows' ĝ.
        let (cols, v, beta, tmp) = (&mut self.cols, &mut self.v, &mut self.beta, &mut self.tmp);
        for kk in 0..nl {
            let alpha = (kk..n).map(|i| cols[kk * n + i].powi(2)).sum::<f64>().sqrt();
            let scale = (0..n).map(|i| cols[kk * n + i].powi(2)).sum::<f64>().sqrt().max(1e-300);
            if kk < m1 && alpha < 1e-10 {
                return Err(DampedError::Dependent);
            }
            if kk >= m1 && (alpha < R_MIN || alpha < 1e-8 * scale) {
                return Err(DampedError::NeedsPencil("the damped rows' velocity parts are nearly dependent or tiny"));
            }
            let x0 = cols[kk * n + kk];
            let sgn = if x0 >= 0.0 { 1.0 } else { -1.0 };
            for i in 0..n {
                v[kk * n + i] = if i < kk { 0.0 } else { cols[kk * n + i] };
            }
            v[kk * n + kk] += sgn * alpha;
            let vv: f64 = (kk..n).map(|i| v[kk * n + i].powi(2)).sum();
            beta[kk] = 2.0 / vv;
            let bk = beta[kk];
            let vk = &v[kk * n..(kk + 1) * n];
            cols[kk * n + kk] = -sgn * alpha;
            for i in kk + 1..n {
                cols[kk * n + i] = 0.0;
            }
            for jj in kk + 1..nl {
                reflect_vec(kk, n, vk, bk, &mut cols[jj * n..(jj + 1) * n]);
            }
            for jj in 0..m2 {
                reflect_vec(kk, n, vk, bk, &mut self.gd[jj * n..(jj + 1) * n]);
            }
            reflect_both(kk, n, vk, bk, &mut self.k, tmp);
            reflect_both(kk, n, vk, bk, &mut self.d, tmp);
        }

        // Reduced coordinates ζ = ζ̃[m1..n]: n' = n − m1 = m2 + r.
        let np = n - m1;
        let r = np - m2;
        let o = m1;
        // R (lower triangular, N_d × N_d): R[i][j] = cols[m1+i][m1+j], j ≤ i.
        let cols = &self.cols;
        let rc = |i: usize, j: usize| cols[(m1 + i) * n + m1 + j];
        let (jm, lz, lp, gd, dd) = (&mut self.j, &mut self.lz, &mut self.lp, &self.gd, &self.d);
        // J = −R⁻¹ [Ga Gb] by forward substitution, column by column.
        for col in 0..np {
            for i in 0..m2 {
                let mut s = -gd[i * n + o + col];
                for kx in 0..i {
                    s -= rc(i, kx) * jm[kx * np + col];
                }
                jm[i * np + col] = s / rc(i, i);
            }
        }
        // Λζ = −R⁻ᵀ (J + D̄₁), Λπ = R⁻ᵀ (back substitution; Rᵀ upper).
        for col in 0..np {
            for i in (0..m2).rev() {
                let mut s = -(jm[i * np + col] + dd[(o + i) * n + o + col]);
                for kx in i + 1..m2 {
                    s -= rc(kx, i) * lz[kx * np + col];
                }
                lz[i * np + col] = s / rc(i, i);
            }
        }
        for col in 0..m2 {
            for i in (0..m2).rev() {
                let mut s = if i == col { 1.0 } else { 0.0 };
                for kx in i + 1..m2 {
                    s -= rc(kx, i) * lp[kx * m2 + col];
                }
                lp[i * m2 + col] = s / rc(i, i);
            }
        }
        // The state matrix A (order 2n'): x = (ζ1, ζ2, u2 = σζ2, π).
        let nn = 2 * np;
        let am = &mut self.amat[..nn * nn];
        am.fill(0.0);
        let (iu, ip) = (m2 + r, m2 + 2 * r);
        let (dd, kk_, gd, jm, lz, lp) = (&self.d, &self.k, &self.gd, &self.j, &self.lz, &self.lp);
        for i in 0..m2 {
            am[i * nn..i * nn + np].copy_from_slice(&jm[i * np..(i + 1) * np]);
        }
        for t in 0..r {
            am[(m2 + t) * nn + iu + t] = 1.0;
        }
        for t in 0..r {
            let ct = m2 + t;
            let row = (iu + t) * nn;
            for col in 0..np {
                let mut s = -kk_[(o + ct) * n + o + col];
                for l2 in 0..m2 {
                    s -= dd[(o + ct) * n + o + l2] * jm[l2 * np + col];
                    s -= gd[l2 * n + o + ct] * lz[l2 * np + col];
                }
                am[row + col] = s;
            }
            for t2 in 0..r {
                am[row + iu + t2] = -dd[(o + ct) * n + o + m2 + t2];
            }
            for col in 0..m2 {
                let s: f64 = (0..m2).map(|l2| gd[l2 * n + o + ct] * lp[l2 * m2 + col]).sum();
                am[row + ip + col] = -s;
            }
        }
        for i in 0..m2 {
            let row = (ip + i) * nn;
            for col in 0..np {
                let mut s = -kk_[(o + i) * n + o + col];
                for l2 in 0..m2 {
                    s -= gd[l2 * n + o + i] * lz[l2 * np + col];
                }
                am[row + col] = s;
            }
            for col in 0..m2 {
                let s: f64 = (0..m2).map(|l2| gd[l2 * n + o + i] * lp[l2 * m2 + col]).sum();
                am[row + ip + col] = -s;
            }
        }
        let (wr, wi) = if vectors { self.schur.eigen(nn, am)? } else { self.schur.eigenvalues(nn, am)? };
        // |s| > SIGMA_MAX, with hypot only where |r| + |i| ≥ |s| does not
        // already settle it (the margin keeps the answer that of hypot
        // itself; a NaN goes to hypot, as before).
        let far = |r: f64, i: f64| {
            let sum = r.abs() + i.abs();
            (sum > 0.5 * SIGMA_MAX || sum.is_nan()) && r.hypot(i) > SIGMA_MAX
        };
        if wr.iter().zip(wi).any(|(&r, &i)| far(r, i)) {
            return Err(DampedError::NeedsPencil("a weak damper leaves eigenvalues far beyond the blade's (|s| > 2e3 ω_ref)"));
        }
        for i in 0..nn {
            self.sre[i] = wr[i] * w;
            self.sim[i] = wi[i] * w;
        }
        self.cache.solved(vectors);
        Ok((&self.sre[..nn], &self.sim[..nn]))
    }

    /// As [`DampedWorkspace::vector`], for one block.
    #[allow(clippy::needless_range_loop)] // triangular solves, as written in the maths
    fn vector(&mut self, idx: usize, q: &mut [c64], lambda: &mut [c64]) {
        let (n, m1, m2) = (self.n, self.m1, self.m2);
        let np = n - m1;
        let nn = 2 * np;
        self.schur.vector(idx, &mut self.xre[..nn], &mut self.xim[..nn]);
        let sigma = c64::new(self.sre[idx], self.sim[idx]) / self.w;
        let zero = c64::new(0.0, 0.0);
        let x = |i: usize| c64::new(self.xre[i], self.xim[i]);
        // ζ̃ = (0, ζ1, ζ2); λ'_d = Λζ ζ + Λπ π.
        let zt = &mut self.cz[..n];
        zt[..m1].fill(zero);
        for (i, z) in zt[m1..].iter_mut().enumerate() {
            *z = x(i);
        }
        let ip = nn - m2;
        let ld = &mut self.cl[..m2];
        for (i, li) in ld.iter_mut().enumerate() {
            let mut acc = zero;
            for col in 0..np {
                acc += self.lz[i * np + col] * x(col);
            }
            for col in 0..m2 {
                acc += self.lp[i * m2 + col] * x(ip + col);
            }
            *li = acc;
        }
        // λ'_g from the first m1 rows of Qᵀ(p-equation): R11 λ'_g = −f̃,
        // with Qᵀĝ_d and Qᵀĥ_d = R[:, m1+jd] (their first m1 entries).
        let lg = &mut self.cg[..m1];
        for i in (0..m1).rev() {
            let mut acc = zero;
            for j in m1..n {
                acc += (sigma * self.d[i * n + j] + self.k[i * n + j]) * zt[j];
            }
            for (jd, l) in ld.iter().enumerate() {
                acc += (self.gd[jd * n + i] + sigma * self.cols[(m1 + jd) * n + i]) * l;
            }
            let mut s = -acc;
            for kx in i + 1..m1 {
                s -= self.cols[kx * n + i] * lg[kx];
            }
            lg[i] = s / self.cols[i * n + i];
        }
        // p = Q ζ̃, q = L⁻ᵀ p.
        for kk in (0..self.nl).rev() {
            let vk = &self.v[kk * n..(kk + 1) * n];
            let mut dot = zero;
            for i in kk..n {
                dot += vk[i] * zt[i];
            }
            for i in kk..n {
                zt[i] -= self.beta[kk] * dot * vk[i];
            }
        }
        for i in (0..n).rev() {
            let mut s = zt[i];
            for kx in i + 1..n {
                s -= self.l[kx * n + i] * q[kx];
            }
            q[i] = s / self.l[i * n + i];
        }
        // λ_true = ‖C̃‖ λ' / ρ.
        for (jj, &row) in self.order[..self.nl].iter().enumerate() {
            let lv = if jj < m1 { lg[jj] } else { ld[jj - m1] };
            lambda[row] = lv * (self.cn / self.rho[row]);
        }
    }
}

/// Reusable work arrays for problems up to `nmax` coordinates.
///
/// Coordinates that no entry of Ã, B̃, C̃ and no condition row couples fall
/// into separate blocks ([`crate::modal::blocks`]; e.g. lag, flap and
/// torsion of a straight blade with an articulated root), each reduced and
/// solved on its own: the eigenvalues of a block-diagonal problem are those
/// of its blocks, and the dense QR's cost drops from (2N′)³ to the sum over
/// blocks. Coupling is tested on exact zeros, so nothing is neglected.
#[derive(Debug, Clone)]
pub struct DampedWorkspace {
    nmax: usize,
    n: usize,
    nl: usize,
    blocks: Vec<Block>,
    /// The coordinates and rows of each block.
    parts: Blocks,
    sa: Vec<f64>,
    sb: Vec<f64>,
    sc: Vec<f64>,
    sr1: Vec<f64>,
    sr2: Vec<f64>,
    sre: Vec<f64>,
    sim: Vec<f64>,
    owner: Vec<(usize, usize)>,
    /// Per block of the last solve, the earlier block whose solve it took
    /// (the same inputs bit for bit), if any.
    twin: Vec<Option<usize>>,
    qb: Vec<c64>,
    lb: Vec<c64>,
    /// The last stamp given to a block's solve.
    stamps: u64,
}

impl DampedWorkspace {
    pub fn new(nmax: usize) -> DampedWorkspace {
        let z = |m: usize| vec![0.0; m];
        let zc = |m: usize| vec![c64::new(0.0, 0.0); m];
        DampedWorkspace {
            nmax,
            n: 0,
            nl: 0,
            blocks: Vec::new(),
            parts: Blocks::new(),
            sa: z(nmax * nmax),
            sb: z(nmax * nmax),
            sc: z(nmax * nmax),
            sr1: z(nmax * nmax),
            sr2: z(nmax * nmax),
            sre: z(2 * nmax),
            sim: z(2 * nmax),
            owner: vec![(0, 0); 2 * nmax],
            twin: Vec::new(),
            qb: zc(nmax),
            lb: zc(nmax),
            stamps: 0,
        }
    }

    /// Finite eigenvalues s of the pencil of Eq. (28) for the system `sys`
    /// (Ã symmetric positive definite). Returns (Re s, Im s), conjugate pairs adjacent;
    /// 2(N − N_g) of them, N_g the rows with R2 = 0. With `vectors`,
    /// [`DampedWorkspace::vector`] then gives q and λ of each eigenvalue.
    pub fn solve(&mut self, sys: &SystemView<'_>, vectors: bool) -> Result<(&[f64], &[f64]), DampedError> {
        let (n, nl, a, b, c) = (sys.n, sys.n_lambda, sys.a, sys.b, sys.c);
        let (r1, r2) = (&sys.r1[..nl * n], &sys.r2[..nl * n]);
        assert!(n <= self.nmax, "workspace too small");
        if nl > n {
            return Err(DampedError::Dependent);
        }
        self.n = n;
        self.nl = nl;
        // Blocks: connected components of the coupling graph.
        let nb = self.parts.find(n, nl, &[a, b, c], &[r1, r2]).map_err(|_| DampedError::Dependent)?;
        // Each block's work arrays fit its own order (a rotor's many small
        // blocks would otherwise each zero arrays of the whole system's);
        // a block that outgrows its arrays gets new ones, and its cache.
        for k in 0..nb {
            let nc = self.parts.coords(k).len();
            match self.blocks.get_mut(k) {
                Some(block) if block.nmax >= nc => {}
                Some(block) => *block = Block::new(nc),
                None => self.blocks.push(Block::new(nc)),
            }
        }
        // Solve each block on gathered copies.
        let mut total = 0;
        self.twin.clear();
        self.twin.resize(nb, None);
        for k in 0..nb {
            let (nc, nlc) = (self.parts.coords(k).len(), self.parts.rows(k).len());
            self.parts.gather(k, n, a, &mut self.sa);
            self.parts.gather(k, n, b, &mut self.sb);
            self.parts.gather(k, n, c, &mut self.sc);
            self.parts.gather_rows(k, n, r1, &mut self.sr1);
            self.parts.gather_rows(k, n, r2, &mut self.sr2);
            // A block whose inputs are an earlier block's of this solve bit
            // for bit (a rotor's blades in multiblade coordinates) takes
            // that block's solve: the results the same inputs give.
            let parts = [&self.sa[..nc * nc], &self.sb[..nc * nc], &self.sc[..nc * nc], &self.sr1[..nlc * nc], &self.sr2[..nlc * nc]];
            let twin = (0..k).find(|&t| {
                self.twin[t].is_none()
                    && self.parts.coords(t).len() == nc
                    && self.parts.rows(t).len() == nlc
                    && self.blocks[t].cache.holds(parts, vectors)
            });
            if let Some(t) = twin {
                self.twin[k] = Some(t);
                let count = 2 * (nc - self.blocks[t].m1);
                for j in 0..count {
                    self.sre[total] = self.blocks[t].sre[j];
                    self.sim[total] = self.blocks[t].sim[j];
                    self.owner[total] = (k, j);
                    total += 1;
                }
                continue;
            }
            let block = &mut self.blocks[k];
            let solved = block
                .solve(
                    nc,
                    &self.sa[..nc * nc],
                    &self.sb[..nc * nc],
                    &self.sc[..nc * nc],
                    nlc,
                    &self.sr1[..nlc * nc],
                    &self.sr2[..nlc * nc],
                    vectors,
                )
                .map(|(re, _)| re.len());
            // A new solve gets a new stamp; a kept one keeps its own.
            block.cache.stamp_after(solved.is_ok(), &mut self.stamps);
            let count = solved?;
            for j in 0..count {
                self.sre[total] = block.sre[j];
                self.sim[total] = block.sim[j];
                self.owner[total] = (k, j);
                total += 1;
            }
        }
        Ok((&self.sre[..total], &self.sim[..total]))
    }

    /// q (length N) and λ (length Nλ, in the rows' original order and
    /// units) of eigenvalue `idx` of the last [`DampedWorkspace::solve`]
    /// with `vectors`.
    pub fn vector(&mut self, idx: usize, q: &mut [c64], lambda: &mut [c64]) {
        let (k, j) = self.owner[idx];
        let (cs, rsl) = (self.parts.coords(k), self.parts.rows(k));
        let (nc, nlc) = (cs.len(), rsl.len());
        let solved_by = self.twin[k].unwrap_or(k);
        self.blocks[solved_by].vector(j, &mut self.qb[..nc], &mut self.lb[..nlc]);
        let zero = c64::new(0.0, 0.0);
        q[..self.n].fill(zero);
        lambda[..self.nl].fill(zero);
        for (t, &i) in cs.iter().enumerate() {
            q[i] = self.qb[t];
        }
        for (t, &r) in rsl.iter().enumerate() {
            lambda[r] = self.lb[t];
        }
    }

    /// Drop the blocks' kept solutions, so that the next solve reduces and
    /// solves every block again (what a point costs whose inputs changed in
    /// every block; benchmarks use it).
    pub fn forget(&mut self) {
        self.blocks.iter_mut().for_each(|b| b.cache.forget());
    }

    /// Where eigenvalue `idx` of the last [`DampedWorkspace::solve`] comes
    /// from: its block, its index in the block, and a stamp naming the
    /// block's solve. Every solve that is not kept gets a new stamp, so two
    /// eigenvalues with the same block, index and stamp are the same
    /// eigenpair of the same block inputs (the same bits).
    pub fn origin(&self, idx: usize) -> (usize, usize, u64) {
        let (k, j) = self.owner[idx];
        (k, j, self.blocks[self.twin[k].unwrap_or(k)].cache.stamp())
    }

    /// The coordinates of block `k` of the last [`DampedWorkspace::solve`].
    pub fn coords(&self, k: usize) -> &[usize] {
        self.parts.coords(k)
    }

    /// Eigenvalue `idx` of the last [`DampedWorkspace::solve`].
    pub fn eigenvalue(&self, idx: usize) -> c64 {
        c64::new(self.sre[idx], self.sim[idx])
    }

    /// Uncoupled blocks found by the last [`DampedWorkspace::solve`].
    pub fn blocks(&self) -> usize {
        self.parts.count()
    }

    /// Blocks of the last [`DampedWorkspace::solve`] that kept their
    /// previous solve (their inputs had not changed).
    pub fn kept_blocks(&self) -> usize {
        self.blocks[..self.parts.count()].iter().zip(&self.twin).filter(|(b, twin)| twin.is_none() && b.cache.kept()).count()
    }
}

/// out = L⁻¹ (f X) L⁻ᵀ for a general X (N×N row-major); `tmp` ≥ N.
fn congruence(n: usize, l: &[f64], x: &[f64], f: f64, out: &mut [f64], tmp: &mut [f64]) {
    // Y = L⁻¹ (f X), column by column, into out.
    for col in 0..n {
        forward(n, l, |i| f * x[i * n + col], &mut tmp[..n]);
        for i in 0..n {
            out[i * n + col] = tmp[i];
        }
    }
    // out = Y L⁻ᵀ: each row y of Y solves L zᵀ = yᵀ.
    for row in 0..n {
        forward(n, l, |i| out[row * n + i], &mut tmp[..n]);
        out[row * n..(row + 1) * n].copy_from_slice(&tmp[..n]);
    }
}

/// Solve L x = b (L lower triangular, row-major) with b given by index.
fn forward(n: usize, l: &[f64], b: impl Fn(usize) -> f64, x: &mut [f64]) {
    for i in 0..n {
        let mut s = b(i);
        for k in 0..i {
            s -= l[i * n + k] * x[k];
        }
        x[i] = s / l[i * n + i];
    }
}

/// x ← (I − β v vᵀ) x, v zero before index k.
fn reflect_vec(k: usize, n: usize, v: &[f64], beta: f64, x: &mut [f64]) {
    let dot: f64 = (k..n).map(|i| v[i] * x[i]).sum();
    let t = beta * dot;
    for i in k..n {
        x[i] -= t * v[i];
    }
}

/// X ← H X H with H = I − β v vᵀ (X general N×N row-major).
fn reflect_both(k: usize, n: usize, v: &[f64], beta: f64, x: &mut [f64], tmp: &mut [f64]) {
    for col in 0..n {
        let dot: f64 = (k..n).map(|i| v[i] * x[i * n + col]).sum();
        tmp[col] = beta * dot;
    }
    for i in k..n {
        for col in 0..n {
            x[i * n + col] -= v[i] * tmp[col];
        }
    }
    for row in 0..n {
        let dot: f64 = (k..n).map(|i| x[row * n + i] * v[i]).sum();
        let t = beta * dot;
        for i in k..n {
            x[row * n + i] -= t * v[i];
        }
    }
}

/// One Newton step on the two-sided Rayleigh functional of the bordered
/// quadratic T(s) = [s²Ã + sB̃ + C̃, (R1 + sR2)ᵀ; R1 + sR2, 0], which is
/// complex symmetric when Ã, B̃ and C̃ are symmetric, so that x = (q, λ) is
/// its left eigenvector too: with f(s) = xᵀT(s)x,
///
/// ```text
/// s ← s − f(s)/f′(s),   f′(s) = qᵀ(2sÃ + B̃)q + 2λᵀR2 q.
/// ```
///
/// The eigenvalue error after the step is of the order of the square of
/// the eigenvector's, which removes the ε·max|σ|² loss of the reduction
/// (see `SIGMA_MAX`) for the blade's own modes. Only for symmetric Ã, B̃,
/// C̃ (the caller checks); returns `s` unchanged when f′ vanishes.
pub fn rayleigh_polish(sys: &SystemView<'_>, s: c64, q: &[c64], l: &[c64]) -> c64 {
    polish_and_sensitivity(sys, s, q, l).0
}

/// [`rayleigh_polish`] and, from the same quadratic forms, the sensitivity
/// S = d ln s / d ln ε of the root to R2 → εR2 (the artefact test of
/// [`crate::modal::describe::artefact_flags`]). For symmetric Ã, B̃, C̃ the
/// bordered matrix M(s) = [s²Ã + sB̃ + C̃, (R1 + sR2)ᵀ; R1 + sR2, 0] is
/// symmetric, so x = (q, λ) is also its left null vector and
/// ds/dε = −xᵀ(∂M/∂ε)x / xᵀ(∂M/∂s)x, i.e.
/// S = −2λᵀR2q / (qᵀ(2sÃ + B̃)q + 2λᵀR2q): no extra solve.
pub fn polish_and_sensitivity(sys: &SystemView<'_>, s: c64, q: &[c64], l: &[c64]) -> (c64, c64) {
    let (n, nl, a, b, c, r1, r2) = (sys.n, sys.n_lambda, sys.a, sys.b, sys.c, sys.r1, sys.r2);
    let zero = c64::new(0.0, 0.0);
    // Only the entries where q ≠ 0 contribute (a block's vector is zero
    // off its block, crate::modal::blocks): the same sums in the same
    // order, less the exact zeros.
    let mut buf = [0usize; 64];
    let long: Vec<usize>;
    let on: &[usize] = if n <= buf.len() {
        let mut k = 0;
        for (j, v) in q[..n].iter().enumerate() {
            if *v != zero {
                buf[k] = j;
                k += 1;
            }
        }
        &buf[..k]
    } else {
        long = (0..n).filter(|&j| q[j] != zero).collect();
        &long
    };
    let (mut qaq, mut qbq, mut qcq) = (zero, zero, zero);
    for &i in on {
        let (mut ai, mut bi, mut ci) = (zero, zero, zero);
        for &j in on {
            ai += a[i * n + j] * q[j];
            bi += b[i * n + j] * q[j];
            ci += c[i * n + j] * q[j];
        }
        qaq += q[i] * ai;
        qbq += q[i] * bi;
        qcq += q[i] * ci;
    }
    let (mut l1, mut l2) = (zero, zero);
    for k in 0..nl {
        let (mut g, mut h) = (zero, zero);
        for &j in on {
            g += r1[k * n + j] * q[j];
            h += r2[k * n + j] * q[j];
        }
        l1 += l[k] * g;
        l2 += l[k] * h;
    }
    let f = s * s * qaq + s * qbq + qcq + 2.0 * (l1 + s * l2);
    let fp = 2.0 * s * qaq + qbq + 2.0 * l2;
    // |s| and |f'| once each (the same values as computing them where used).
    let (sn, fpn) = (s.norm(), fp.norm());
    let scale = (sn * sn * qaq.norm() + sn * qbq.norm() + qcq.norm()).max(1e-300);
    let sensitivity = if fpn > 0.0 { -2.0 * l2 / fp } else { c64::new(0.0, 0.0) };
    if fpn * (sn + 1e-300) <= 1e-8 * scale {
        return (s, sensitivity);
    }
    let ds = f / fp;
    // A step is a correction: never let it move s by more than 1e-6 |s|.
    if ds.norm() <= 1e-6 * sn.max(1e-300) {
        (s - ds, sensitivity)
    } else {
        (s, sensitivity)
    }
}

#[cfg(test)]
mod tests {
    //! The reduction's defining identities on random systems: every pair
    //! (s, q, λ) satisfies Eq. (28), (s²Ã + sB̃ + C̃) q + (R1 + sR2)ᵀλ = 0 and
    //! (R1 + sR2) q = 0; there are 2(N − N_g) eigenvalues, all finite; and
    //! they are the finite eigenvalues of the full pencil (faer's QZ, the
    //! oracle).
    use super::*;
    use faer::Mat;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    }

    struct Random {
        n: usize,
        nl: usize,
        a: Vec<f64>,
        b: Vec<f64>,
        c: Vec<f64>,
        r1: Vec<f64>,
        r2: Vec<f64>,
    }

    impl Random {
        /// SPD Ã, symmetric PSD B̃ and C̃ + shift, `ng` geometric rows
        /// (R2 = 0) and `nd` damped rows.
        fn new(n: usize, ng: usize, nd: usize, seed: &mut u64) -> Random {
            let m = |s: &mut u64| Mat::<f64>::from_fn(n, n, |_, _| lcg(s));
            let g = m(seed);
            let a = &g * g.transpose() + Mat::<f64>::identity(n, n) * (0.5 * n as f64);
            let h = m(seed);
            let b = &h * h.transpose() * 0.1;
            let k = m(seed);
            let c = &k * k.transpose() + Mat::<f64>::identity(n, n) * 2.0;
            let nl = ng + nd;
            let r1 = Mat::<f64>::from_fn(nl, n, |_, _| lcg(seed));
            let r2 = Mat::<f64>::from_fn(nl, n, |i, _| if i < ng { 0.0 } else { lcg(seed) });
            let flat = crate::constraints::assemble::row_major;
            Random { n, nl, a: flat(&a), b: flat(&b), c: flat(&c), r1: flat(&r1), r2: flat(&r2) }
        }

        fn view(&self) -> SystemView<'_> {
            SystemView { n: self.n, n_lambda: self.nl, a: &self.a, b: &self.b, c: &self.c, r1: &self.r1, r2: &self.r2, stiff: &[] }
        }

        /// Relative residual of Eq. (28) for (s, q, λ).
        fn residual(&self, s: c64, q: &[c64], l: &[c64]) -> f64 {
            let (n, nl) = (self.n, self.nl);
            let mut res = 0.0;
            for i in 0..n {
                let mut acc = c64::new(0.0, 0.0);
                for (j, qj) in q.iter().enumerate() {
                    let k = i * n + j;
                    acc += (s * s * self.a[k] + s * self.b[k] + self.c[k]) * qj;
                }
                for (r, lr) in l.iter().enumerate() {
                    acc += (self.r1[r * n + i] + s * self.r2[r * n + i]) * lr;
                }
                res += acc.norm_sqr();
            }
            for r in 0..nl {
                let mut acc = c64::new(0.0, 0.0);
                for (j, qj) in q.iter().enumerate() {
                    acc += (self.r1[r * n + j] + s * self.r2[r * n + j]) * qj;
                }
                res += acc.norm_sqr();
            }
            let qn: f64 = q.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            let ln: f64 = l.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            res.sqrt() / ((1.0 + s.norm()).powi(2) * (qn + ln) * n as f64)
        }

        /// Finite eigenvalues of the full pencil (Eq. 28) by faer's QZ.
        fn pencil_eigenvalues(&self) -> Vec<c64> {
            let (n, nl) = (self.n, self.nl);
            let m = 2 * n + nl;
            let mut e = Mat::<f64>::zeros(m, m);
            let mut f = Mat::<f64>::zeros(m, m);
            for i in 0..n {
                for j in 0..n {
                    e[(i, j)] = self.a[i * n + j];
                    f[(i, j)] = self.b[i * n + j];
                    f[(i, n + j)] = self.c[i * n + j];
                }
                e[(n + i, n + i)] = 1.0;
                f[(n + i, i)] = -1.0;
                for r in 0..nl {
                    e[(i, 2 * n + r)] = self.r2[r * n + i];
                    f[(i, 2 * n + r)] = self.r1[r * n + i];
                    f[(2 * n + r, i)] = self.r2[r * n + i];
                    f[(2 * n + r, n + i)] = self.r1[r * n + i];
                }
            }
            let neg_f = Mat::from_fn(m, m, |i, j| -f[(i, j)]);
            let ge = auxblade_dense::qz::generalized_eigen(neg_f.as_ref(), e.as_ref()).unwrap();
            let (sa, sb) = (&ge.alpha, &ge.beta);
            (0..m).filter(|&k| sb[k].norm() > 1e-9 * sa[k].norm()).map(|k| sa[k] / sb[k]).collect()
        }
    }

    /// Two systems side by side: coordinates and rows of `y` after `x`'s.
    fn side_by_side(x: &Random, y: &Random) -> Random {
        let (n, nl) = (x.n + y.n, x.nl + y.nl);
        let square = |p: &[f64], q: &[f64]| {
            let mut m = vec![0.0; n * n];
            (0..x.n).for_each(|i| m[i * n..i * n + x.n].copy_from_slice(&p[i * x.n..(i + 1) * x.n]));
            (0..y.n).for_each(|i| m[(x.n + i) * n + x.n..(x.n + i + 1) * n].copy_from_slice(&q[i * y.n..(i + 1) * y.n]));
            m
        };
        let rows = |p: &[f64], q: &[f64]| {
            let mut m = vec![0.0; nl * n];
            (0..x.nl).for_each(|i| m[i * n..i * n + x.n].copy_from_slice(&p[i * x.n..(i + 1) * x.n]));
            (0..y.nl).for_each(|i| m[(x.nl + i) * n + x.n..(x.nl + i + 1) * n].copy_from_slice(&q[i * y.n..(i + 1) * y.n]));
            m
        };
        Random {
            n,
            nl,
            a: square(&x.a, &y.a),
            b: square(&x.b, &y.b),
            c: square(&x.c, &y.c),
            r1: rows(&x.r1, &y.r1),
            r2: rows(&x.r2, &y.r2),
        }
    }

    /// Two blocks with the same inputs (a rotor's blades in multiblade
    /// coordinates): the second takes the first's solve. Its eigenvalues
    /// are the first's bits, its vectors the first's on its own
    /// coordinates, each an eigenpair of the whole system; beside a third,
    /// different block the same holds, and the third is solved.
    #[test]
    fn a_block_with_an_earlier_blocks_inputs_takes_its_solve() {
        let mut seed = 29;
        let (x, y) = (Random::new(5, 1, 1, &mut seed), Random::new(4, 0, 1, &mut seed));
        let sys = side_by_side(&side_by_side(&x, &x), &y);
        let mut ws = DampedWorkspace::new(sys.n);
        let m = ws.solve(&sys.view(), true).unwrap().0.len();
        assert_eq!(ws.blocks(), 3);
        let owned = |k: usize| (0..m).filter(|&j| ws.origin(j).0 == k).collect::<Vec<_>>();
        let (first, second, third) = (owned(0), owned(1), owned(2));
        assert_eq!(first.len(), second.len());
        assert!(!third.is_empty());
        let z = c64::new(0.0, 0.0);
        let (mut q1, mut l1, mut q2, mut l2) = (vec![z; sys.n], vec![z; sys.nl], vec![z; sys.n], vec![z; sys.nl]);
        for (&i, &j) in first.iter().zip(&second) {
            let (s1, s2) = (ws.eigenvalue(i), ws.eigenvalue(j));
            assert_eq!((s1.re.to_bits(), s1.im.to_bits()), (s2.re.to_bits(), s2.im.to_bits()));
            ws.vector(i, &mut q1, &mut l1);
            ws.vector(j, &mut q2, &mut l2);
            assert_eq!(q1[..x.n], q2[x.n..2 * x.n], "q of {j}");
            assert_eq!(l1[..x.nl], l2[x.nl..2 * x.nl], "λ of {j}");
            assert!(sys.residual(s2, &q2, &l2) < 1e-12, "eigenpair {j}");
        }
        for &j in &third {
            ws.vector(j, &mut q1, &mut l1);
            assert!(sys.residual(ws.eigenvalue(j), &q1, &l1) < 1e-12, "eigenpair {j}");
        }
        // The same roots as a solve of the first block alone.
        let mut alone = DampedWorkspace::new(x.n);
        let (re, im) = alone.solve(&x.view(), false).unwrap();
        let roots: Vec<_> = re.iter().zip(im).map(|(r, i)| (r.to_bits(), i.to_bits())).collect();
        let got: Vec<_> = second.iter().map(|&j| ws.eigenvalue(j)).map(|s| (s.re.to_bits(), s.im.to_bits())).collect();
        assert_eq!(roots, got);
    }

    #[test]
    fn an_unchanged_block_keeps_its_solve_and_gives_the_bits_of_a_fresh_one() {
        let mut seed = 17;
        let (x, y) = (Random::new(6, 1, 1, &mut seed), Random::new(5, 0, 1, &mut seed));
        let mut sys = side_by_side(&x, &y);
        let mut ws = DampedWorkspace::new(sys.n);
        let mut kept = |sys: &Random, vectors| {
            ws.solve(&sys.view(), vectors).unwrap();
            (ws.blocks(), ws.kept_blocks())
        };
        assert_eq!([kept(&sys, false), kept(&sys, false), kept(&sys, true), kept(&sys, false)], [(2, 0), (2, 2), (2, 0), (2, 2)]);
        // A damping entry of the second block changes: the first keeps.
        let k = (x.n + 1) * sys.n + x.n + 2;
        sys.b[k] += 0.05;
        assert_eq!(kept(&sys, true), (2, 1));
        let mut fresh = DampedWorkspace::new(sys.n);
        let bits =
            |ws: &DampedWorkspace, m: usize| (0..m).map(|j| ws.eigenvalue(j)).map(|s| (s.re.to_bits(), s.im.to_bits())).collect::<Vec<_>>();
        let m = fresh.solve(&sys.view(), true).unwrap().0.len();
        assert_eq!(bits(&ws, m), bits(&fresh, m));
        let z = c64::new(0.0, 0.0);
        let (mut q, mut l, mut qf, mut lf) = (vec![z; sys.n], vec![z; sys.nl], vec![z; sys.n], vec![z; sys.nl]);
        for j in 0..m {
            ws.vector(j, &mut q, &mut l);
            fresh.vector(j, &mut qf, &mut lf);
            assert_eq!(q, qf, "q of {j}");
            assert_eq!(l, lf, "λ of {j}");
            assert!(sys.residual(ws.eigenvalue(j), &q, &l) < 1e-12, "eigenpair {j}");
        }
        ws.forget();
        ws.solve(&sys.view(), true).unwrap();
        assert_eq!(ws.kept_blocks(), 0);
    }

    #[test]
    fn eigenpairs_satisfy_the_constrained_equations_of_eq_28() {
        let mut seed = 5;
        for (n, ng, nd) in [(6, 1, 1), (10, 2, 2), (15, 1, 3), (12, 0, 2)] {
            let sys = Random::new(n, ng, nd, &mut seed);
            let mut ws = DampedWorkspace::new(n);
            let count = ws.solve(&sys.view(), true).unwrap().0.len();
            assert_eq!(count, 2 * (n - ng), "n={n} ng={ng} nd={nd}: 2(N − N_g) eigenvalues");
            let (mut q, mut l) = (vec![c64::new(0.0, 0.0); n], vec![c64::new(0.0, 0.0); ng + nd]);
            for k in 0..count {
                let s = ws.eigenvalue(k);
                assert!(s.re.is_finite() && s.im.is_finite());
                ws.vector(k, &mut q, &mut l);
                let r = sys.residual(s, &q, &l);
                assert!(r < 1e-10, "n={n} ng={ng} nd={nd} eigenvalue {k} = {s}: residual {r:e}");
            }
        }
    }

    #[test]
    fn eigenvalues_are_the_finite_eigenvalues_of_the_full_pencil() {
        let mut seed = 17;
        for (n, ng, nd) in [(6, 1, 1), (10, 2, 2), (14, 1, 3)] {
            let sys = Random::new(n, ng, nd, &mut seed);
            let mut ws = DampedWorkspace::new(n);
            let (re, im) = ws.solve(&sys.view(), false).unwrap();
            let mut got: Vec<c64> = re.iter().zip(im).map(|(&r, &i)| c64::new(r, i)).collect();
            let mut want = sys.pencil_eigenvalues();
            assert_eq!(got.len(), want.len(), "n={n}: eigenvalue count against QZ");
            let key = |s: &c64| (s.im, s.re);
            got.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap());
            want.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap());
            let scale = want.iter().map(|s| s.norm()).fold(0.0, f64::max);
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).norm() <= 1e-9 * scale, "n={n}: {g} vs QZ {w}");
            }
        }
    }

    #[test]
    fn rayleigh_polish_keeps_an_exact_eigenvalue_and_does_not_worsen_the_residual() {
        let mut seed = 29;
        let sys = Random::new(10, 2, 2, &mut seed);
        let mut ws = DampedWorkspace::new(10);
        let count = ws.solve(&sys.view(), true).unwrap().0.len();
        let (mut q, mut l) = (vec![c64::new(0.0, 0.0); 10], vec![c64::new(0.0, 0.0); 4]);
        for k in 0..count {
            let s = ws.eigenvalue(k);
            ws.vector(k, &mut q, &mut l);
            let p = rayleigh_polish(&sys.view(), s, &q, &l);
            assert!((p - s).norm() <= 1e-9 * (1.0 + s.norm()), "eigenvalue {k}: polish moved {s} to {p}");
            assert!(sys.residual(p, &q, &l) <= 10.0 * sys.residual(s, &q, &l) + 1e-15, "eigenvalue {k}");
        }
    }

    #[test]
    fn a_vanishing_damper_asks_for_the_pencil() {
        // R2 rows far below R1's scale make R nearly singular: eigenvalues
        // ~1/c escape to infinity, and the kernel must decline.
        let mut seed = 41;
        let mut sys = Random::new(8, 1, 1, &mut seed);
        for v in sys.r2.iter_mut() {
            *v *= 1e-14;
        }
        let mut ws = DampedWorkspace::new(8);
        assert!(matches!(ws.solve(&sys.view(), false), Err(DampedError::NeedsPencil(_))));
    }
}
