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
//! A design sweep over a condition parameter (δ3, a hinge angle) changes R1
//! only: L and Ĉ are then reused from the previous point. Reuse is decided
//! by comparing Ã and C̃ with the copies they were computed from, so it
//! gives the same bits as a fresh factorisation; it saves about a quarter
//! of an undamped point (docs/performance.md).
//!
//! A system that falls into uncoupled blocks ([`crate::modal::blocks`]) is
//! reduced and solved block by block: with Pᵀ Ã P = diag(Ã_k), and so on,
//! the eigenvalues are the union of the blocks' and each eigenvector is
//! its block's, zero elsewhere. A straight blade under a δ3 hinge is two
//! blocks (lag; flap with torsion), and its sweep point costs about a fifth
//! less (docs/performance.md).
//!
//! A block whose Ã, C̃ and rows are bit-for-bit those of its last
//! successful solve keeps that solve's eigenpairs (compared, not assumed:
//! the same inputs give the same bits). A sweep axis touches the blocks its
//! parameter enters, so δ3 leaves the lag block alone and solves only the
//! flap–torsion block at each point; an axis that changes every block (Ω)
//! gains nothing.
//!
//! The Cholesky factor, the triangular solves and the Householder QR are
//! written out on fixed workspaces: at N ≈ 15 the per-call setup of a
//! general library routine (allocation, dispatch, parallelism checks) costs
//! more than their arithmetic. The reduced symmetric eigenproblem is solved
//! by nalgebra through [`auxblade_dense::symmetric_eigen`] (a hand-written
//! tred2/tql2 was not 1.5× faster with eigenvectors; see that module). Its
//! matrices above order 10 are the only allocations of a solve. Tests check every result
//! against faer.

pub use super::error::FastError;
use crate::constraints::assemble::SystemView;
use crate::modal::blocks::{same_bits, BlockCache, Blocks};
use auxblade_dense::symmetric_eigen::SymmetricEigen;

/// Reusable work arrays for problems up to `n` coordinates.
///
/// A system that falls into uncoupled blocks ([`crate::modal::blocks`]: a
/// straight blade's lag apart from its flap and torsion) is solved block by
/// block, each with its own cached factorisation, and the eigenvalues
/// merged in ascending order: the eigen solve's cost drops from m³ to the
/// sum of the blocks' cubes (4³ + 8³ against 12³ for the δ3 hinge of the
/// paper's blade). The whole system is solved as one block instead when
/// stiff springs are split off ([`crate::modal::stiff`]), when a block
/// would need the graded solve ([`GRADED_SPREAD`]) or when the merged
/// spectrum is that wide (so that [`Workspace::scale`] means what it means
/// for one solve), when a block has no free coordinate left, or when a
/// block fails (the whole system then reports its own error).
#[derive(Debug, Clone)]
pub struct Workspace {
    nmax: usize,
    whole: Block,
    parts: Blocks,
    blocks: Vec<Block>,
    /// Whether the last solve went block by block.
    blocked: bool,
    sa: Vec<f64>,
    sc: Vec<f64>,
    sr1: Vec<f64>,
    /// The merged eigenvalues (ascending) and their (block, index), and
    /// the pairs they are sorted from.
    values: Vec<f64>,
    owner: Vec<(usize, usize)>,
    /// Per block of the last blocked solve: its scale and resolution
    /// scale ([`Self::scale_of`], [`Self::resolution_scale_of`]).
    block_scales: Vec<(f64, f64)>,
    merged: Vec<(f64, (usize, usize))>,
    qb: Vec<f64>,
    /// The last stamp given to a solve (of a block or of the whole).
    stamps: u64,
    /// Ã and C̃ of the last blocked solve, and a count of their changes:
    /// while they and the blocks stay, each block's Ã and C̃ are those it
    /// was factored from, and are neither gathered nor compared again.
    whole_a: Vec<f64>,
    whole_c: Vec<f64>,
    mats_generation: u64,
}

impl Workspace {
    pub fn new(n: usize) -> Workspace {
        Workspace {
            nmax: n,
            whole: Block::new(n),
            parts: Blocks::new(),
            blocks: Vec::new(),
            blocked: false,
            sa: vec![0.0; n * n],
            sc: vec![0.0; n * n],
            sr1: vec![0.0; n * n],
            values: Vec::with_capacity(n),
            owner: Vec::with_capacity(n),
            block_scales: Vec::with_capacity(n),
            merged: Vec::with_capacity(n),
            qb: vec![0.0; n],
            stamps: 0,
            whole_a: Vec::with_capacity(n * n),
            whole_c: Vec::with_capacity(n * n),
            mats_generation: 0,
        }
    }

    /// Eigenvalues μ = ω² (ascending) of the undamped constrained problem of
    /// `sys` (Ã, C̃ symmetric; R2 and B̃ are not read).
    /// With `vectors`, [`Workspace::vector`] then gives the q of each.
    pub fn solve(&mut self, sys: &SystemView<'_>, vectors: bool) -> Result<&[f64], FastError> {
        let (n, nl) = (sys.n, sys.n_lambda);
        self.blocked = false;
        if sys.stiff.is_empty() && nl < n && n <= self.nmax {
            let rows = &sys.r1[..nl * n];
            let (a, c) = (&sys.a[..n * n], &sys.c[..n * n]);
            let unchanged = same_bits(&self.whole_a, a) && same_bits(&self.whole_c, c);
            if !unchanged {
                self.whole_a.clear();
                self.whole_a.extend_from_slice(a);
                self.whole_c.clear();
                self.whole_c.extend_from_slice(c);
                self.mats_generation += 1;
            }
            if let Ok(nb) = self.parts.find_with(n, nl, &[a, c], &[rows], unchanged) {
                if nb > 1 && self.solve_blocks(sys, vectors) {
                    self.blocked = true;
                    return Ok(&self.values);
                }
            }
        }
        stamped(&mut self.whole, &mut self.stamps, sys, false, vectors)
    }

    /// The blocks of the last [`Blocks::find`] solved one by one and merged;
    /// false when the whole system is to be solved instead.
    fn solve_blocks(&mut self, sys: &SystemView<'_>, vectors: bool) -> bool {
        let n = sys.n;
        let nb = self.parts.count();
        while self.blocks.len() < nb {
            self.blocks.push(Block::new(self.nmax));
        }
        self.merged.clear();
        for k in 0..nb {
            let (nc, nlc) = (self.parts.coords(k).len(), self.parts.rows(k).len());
            if nlc >= nc {
                return false;
            }
            let generation = (self.mats_generation, self.parts.generation());
            let block = &mut self.blocks[k];
            // The block's Ã and C̃ are those of its factorisation when the
            // whole matrices and the blocks are those it was gathered under.
            let known = block.gathered == Some(generation) && block.cached_a.len() == nc * nc;
            if !known {
                self.parts.gather(k, n, sys.a, &mut self.sa);
                self.parts.gather(k, n, sys.c, &mut self.sc);
            }
            self.parts.gather_rows(k, n, sys.r1, &mut self.sr1);
            // B̃ and R2 are not read by the kernel.
            let (a, c) = if known { (&[][..], &[][..]) } else { (&self.sa[..nc * nc], &self.sc[..nc * nc]) };
            let view = SystemView { n: nc, n_lambda: nlc, a, b: &[], c, r1: &self.sr1[..nlc * nc], r2: &[], stiff: &[] };
            block.gathered = None;
            let Ok(values) = stamped(block, &mut self.stamps, &view, known, vectors) else {
                return false;
            };
            self.merged.extend(values.iter().enumerate().map(|(j, &v)| (v, (k, j))));
            block.gathered = Some(generation);
        }
        // Ascending; a stable sort keeps equal values in block order.
        self.merged.sort_by(|x, y| x.0.total_cmp(&y.0));
        self.values.clear();
        self.values.extend(self.merged.iter().map(|p| p.0));
        self.owner.clear();
        self.owner.extend(self.merged.iter().map(|p| p.1));
        // A wide spectrum, or a block that needed the graded solve, is
        // solved whole by the graded solve (measured more accurate on the
        // low modes: 5e-7 against 3.6e-4 on a flap hinge beside flap 1e9
        // times stiffer, whose block forms K with the stiff rows' rounding),
        // unless the whole spectrum is wider than its inverse resolves
        // ([`WHOLE_SPREAD_MAX`]). Each block is then resolved against its own
        // scale ([`Self::scale_of`]): a block of soft modes keeps its digits
        // beside a block of stiff ones (a tower's bending beside placeholder
        // torsion 1e8 times faster).
        let (lo, hi) = (self.values.first().copied().unwrap_or(0.0), self.values.last().copied().unwrap_or(0.0));
        let graded = self.blocks[..nb].iter().any(|b| b.graded.is_some());
        let wide = lo > 0.0 && hi > GRADED_SPREAD * lo;
        // The spread of the resolved values: a root below 1e-12 of its own
        // block's largest (a free hinge at rest) widens no spectrum.
        // (`block_scales` holds each block's largest |μ| meanwhile.)
        self.block_scales.clear();
        self.block_scales.resize(nb, (0.0, 0.0));
        for (v, (k, _)) in &self.merged {
            self.block_scales[*k].0 = self.block_scales[*k].0.max(v.abs());
        }
        let tops = &self.block_scales;
        let resolved = self.merged.iter().filter(|(v, (k, _))| *v > 1e-12 * tops[*k].0).map(|p| p.0).next();
        let unresolvable = resolved.is_some_and(|r| hi > WHOLE_SPREAD_MAX * r);
        if (graded || wide) && !unresolvable {
            return false;
        }
        self.block_scales.clear();
        self.block_scales.extend(self.blocks[..nb].iter().map(|b| (b.scale(), b.resolution_scale())));
        true
    }

    /// The scale eigenvalue `j` of the last [`Workspace::solve`] is
    /// resolved against ([`describe::roots_of`](crate::modal::describe::roots_of)
    /// reads |μ| ≤ 1e-12 of it as 0): its block's largest |μ| (or the
    /// graded or split solve's scale), the whole system's when it was
    /// solved whole.
    pub fn scale_of(&self, j: usize) -> f64 {
        if self.blocked {
            self.block_scales[self.owner[j].0].0
        } else {
            self.whole.scale()
        }
    }

    /// The scale eigenvalue `j`'s resolution is reported against (|s| below
    /// 1e-6·√scale is not told from 0): [`Self::resolution_scale`] of its
    /// block.
    pub fn resolution_scale_of(&self, j: usize) -> f64 {
        if self.blocked {
            self.block_scales[self.owner[j].0].1
        } else {
            self.whole.resolution_scale()
        }
    }

    /// The scale the last solve's eigenvalues are resolved against: the
    /// largest |μ|, or with stiff springs split off the largest |μ| of the
    /// soft modes.
    pub fn scale(&self) -> f64 {
        if self.blocked {
            self.values.iter().fold(0.0f64, |a, v| a.max(v.abs()))
        } else {
            self.whole.scale()
        }
    }

    /// The scale the last solve's resolution is reported against (|s| below
    /// 1e-6·√scale is not told from 0): [`Self::scale`], or with the graded
    /// solve 1e12 × the largest bound under which it read a mode as 0, so
    /// that the bound named is √ of it.
    pub fn resolution_scale(&self) -> f64 {
        if self.blocked {
            self.scale()
        } else {
            self.whole.resolution_scale()
        }
    }

    /// The stiff springs' forces fᵢ = kᵢ sᵢᵀq of eigenvalue `j` of the last
    /// solve (empty when no spring was split off).
    pub fn forces(&self, j: usize) -> &[f64] {
        if self.blocked {
            &[]
        } else {
            self.whole.forces(j)
        }
    }

    /// Drop the cached factorisations, so that the next solve factors Ã
    /// again (what a point whose Ã or C̃ changed costs; benchmarks use it).
    pub fn forget(&mut self) {
        self.whole.forget();
        self.blocks.iter_mut().for_each(Block::forget);
        self.whole_a.clear();
        self.whole_c.clear();
    }

    /// Drop the kept eigenpairs but not the factorisations, so that the next
    /// solve reduces and solves every block again (what a point costs whose
    /// rows changed in every block; benchmarks use it).
    pub fn forget_solutions(&mut self) {
        self.whole.forget_solution();
        self.blocks.iter_mut().for_each(Block::forget_solution);
    }

    /// Uncoupled blocks the last [`Workspace::solve`] went through (1 when
    /// it solved the whole system at once).
    pub fn blocks(&self) -> usize {
        if self.blocked {
            self.parts.count()
        } else {
            1
        }
    }

    /// Where eigenvalue `j` of the last [`Workspace::solve`] comes from: its
    /// block (0 for the whole system), its index in the block, and a stamp
    /// naming that block's solve. Every solve that is not kept gets a new
    /// stamp, so two eigenvalues with the same block, index and stamp are
    /// the same eigenpair of the same block inputs (the same bits).
    pub fn origin(&self, j: usize) -> (usize, usize, u64) {
        if self.blocked {
            let (k, jj) = self.owner[j];
            (k, jj, self.blocks[k].cache.stamp())
        } else {
            (0, j, self.whole.cache.stamp())
        }
    }

    /// The coordinates of block `k` of [`Workspace::origin`] (empty, for
    /// every coordinate, when the last solve was of the whole system).
    pub fn coords(&self, k: usize) -> &[usize] {
        if self.blocked {
            self.parts.coords(k)
        } else {
            &[]
        }
    }

    /// Blocks of the last [`Workspace::solve`] that kept the eigenpairs of
    /// their previous solve (their Ã, C̃ and rows had not changed).
    pub fn kept_blocks(&self) -> usize {
        if self.blocked {
            self.blocks[..self.parts.count()].iter().filter(|b| b.cache.kept()).count()
        } else {
            usize::from(self.whole.cache.kept())
        }
    }

    /// q (length n) of eigenvalue `j` of the last [`Workspace::solve`] with
    /// `vectors`: q = L⁻ᵀ Q [0; y_j], of its block and zero elsewhere.
    pub fn vector(&mut self, n: usize, nl: usize, j: usize, q: &mut [f64]) {
        if !self.blocked {
            return self.whole.vector(n, nl, j, q);
        }
        let (k, jj) = self.owner[j];
        let (cs, nlc) = (self.parts.coords(k), self.parts.rows(k).len());
        let nc = cs.len();
        self.blocks[k].vector(nc, nlc, jj, &mut self.qb[..nc]);
        q[..n].fill(0.0);
        for (t, &i) in cs.iter().enumerate() {
            q[i] = self.qb[t];
        }
    }
}

/// Solve `block`; a solve that is not kept gets a new stamp from `stamps`,
/// a failed one the stamp 0 (which names no solve).
fn stamped<'b>(block: &'b mut Block, stamps: &mut u64, sys: &SystemView<'_>, known: bool, vectors: bool) -> Result<&'b [f64], FastError> {
    let solved = block.solve(sys, known, vectors).map(|_| ());
    block.cache.stamp_after(solved.is_ok(), stamps);
    solved.map(|()| block.values())
}

/// The kernel on one block of coordinates (the whole system when it is
/// one block): the reduction, the eigen solve and the vectors.
#[derive(Debug, Clone)]
struct Block {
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
    /// Ã and C̃ of the last factorisation and Ĉ = L⁻¹ C̃ L⁻ᵀ from them:
    /// a design sweep over condition parameters (δ3, a hinge angle) changes
    /// only R1, so L and Ĉ are reused while Ã and C̃ are bit-for-bit the
    /// same (compared, not assumed; the result is identical either way).
    cached_a: Vec<f64>,
    cached_c: Vec<f64>,
    chat: Vec<f64>,
    /// R1 of the last solve, whether it succeeded on `cached_a`,
    /// `cached_c` and these rows with no stiff spring, and its stamp
    /// ([`Workspace::origin`]): a point that leaves the block's Ã, C̃ and
    /// rows bit-for-bit the same (the lag block of a δ3 sweep) then keeps
    /// the last solve's eigenpairs, which the same inputs would give again.
    cache: BlockCache,
    /// The generations of the whole Ã, C̃ and of the blocks that
    /// `cached_a` and `cached_c` were gathered under (blocked solves).
    gathered: Option<(u64, u64)>,
    /// The eigenvectors q of the last solve, n × m (see `back_transform`).
    qs: Vec<f64>,
    /// The last solve's eigenpairs when stiff springs were split off.
    split: Option<crate::modal::stiff::Split>,
    /// The last solve's eigenpairs when its spectrum was too wide for one
    /// standard solve (see [`GRADED_SPREAD`]).
    graded: Option<Graded>,
}

/// [`BlockCache::keep`] on a block's rows, out of line: inlined into
/// [`Block::solve`] it changes the code generated for the reduction's
/// loops, which then cost about 0.4 % more instructions per δ3 sweep point
/// (callgrind).
#[inline(never)]
fn keep_rows(cache: &mut BlockCache, also: bool, r1: &[f64], vectors: bool) -> bool {
    cache.keep(also, [r1], vectors)
}

/// Above this ratio `μ_max / μ_min` of the reduced eigenvalues (μ = ω²),
/// the standard solve's absolute error `ε μ_max` is more than 1e-10 of the
/// lowest mode, and the lower modes are taken from a solve of the inverse.
///
/// A symmetric eigensolver resolves every eigenvalue to about `ε ‖K‖`, so
/// the lowest ones lose `log10(μ_max/μ_min)` digits: on a blade whose
/// torsion is 100× stiffer than its bending (BModes' and pyBmodes'
/// convention for ElastoDyn blades) `μ_max/μ_min ≈ 1e13`, and one solve
/// reads the first flap and lag modes as s = 0. The inverse `K⁻¹` (by Cholesky, when K
/// is positive definite) resolves `ν = 1/μ` to `ε/μ_min`, i.e. each low mode
/// to `ε μ/μ_min` of itself. Mode j is taken from the solve with the smaller
/// bound: the inverse for `μ_j < √(μ_min μ_max)`, so no mode is worse than
/// `ε √(μ_max/μ_min)` (2e-10 at a spread of 1e13). A mode whose two values
/// from the inverse disagree (cond(K) near 1/ε, or a free motion) keeps
/// the standard solve's value and its floor: never worse than before.
pub const GRADED_SPREAD: f64 = 1e6;

/// Above this spread `μ_max / μ_min` of uncoupled blocks merged, the whole
/// system's inverse is not resolved (cond(K) ε ≈ 0.2 at 1e15, where the
/// graded solve's two values must agree to 1e-2), so the blocks are kept,
/// each resolved against its own scale ([`Workspace::scale_of`]): a tower
/// whose placeholder torsion is 1e8 times faster than its bending (a
/// spread of 1e16) keeps its bending modes.
pub const WHOLE_SPREAD_MAX: f64 = 1e15;

/// Eigenpairs merged from the standard and the inverted solve.
#[derive(Debug, Clone)]
struct Graded {
    values: Vec<f64>,
    vectors: Vec<Vec<f64>>,
    /// The scale for [`Block::scale`]: 1e12 × the smallest rounding
    /// estimate of the modes kept from the inverse, so that `roots_of`
    /// snaps none of them.
    scale: f64,
    /// The largest μ-bound under which a mode was read as 0 (0 if none):
    /// [`Block::resolution_scale`].
    zero_bound: f64,
}

/// Eigenpairs of the symmetric positive-definite `k` (m × m, row-major)
/// from its inverse, ascending in μ, each with an estimate of its own
/// rounding; `None` if `k` is not definite.
///
/// Each value is the Rayleigh quotient `yᵀ K y` of its unit vector, which
/// carries the rounding of the mode's own entries of K rather than that of
/// K⁻¹ (whose computed entries are only cond(K)·ε accurate). The rounding
/// estimate is the largest of its distance to the other value the solve
/// gives, `1/ν` (two computations that agree for a resolved mode and not
/// for one at the rounding level), the quotient's own rounding
/// `ε |y|ᵀ|K||y|`, and the rounding K was formed with on the rows the mode
/// lives on, `ε Σ |y_i| Σ_j |K_ij|` (a free hinge, μ = 0, is computed alike
/// both ways, at that level); with it, whether the two values agree
/// to 1e-2 (when they do not, the inverse did not resolve the mode). On the
/// NREL 5MW blade at 60 per series the estimate is 1e-4 to 9e-4 of the
/// value while the value is within 2e-5 of pyBmodes: a bound, not an error.
#[allow(clippy::type_complexity)]
fn inverted(m: usize, k: &[f64]) -> Option<(Vec<f64>, Vec<Vec<f64>>, Vec<(f64, bool)>)> {
    let km = nalgebra::DMatrix::from_fn(m, m, |i, j| if i >= j { k[i * m + j] } else { k[j * m + i] });
    let inv = km.cholesky()?.inverse();
    let flat: Vec<f64> = (0..m * m).map(|x| 0.5 * (inv[(x / m, x % m)] + inv[(x % m, x / m)])).collect();
    let mut se = SymmetricEigen::new();
    let nu = se.solve(m, &flat, true).ok()?.to_vec();
    if nu.iter().any(|&v| v.is_nan() || v <= 0.0) {
        return None;
    }
    // ν ascending is μ descending.
    let vecs: Vec<Vec<f64>> = (0..m).rev().map(|j| se.vector(j).to_vec()).collect();
    let mut values = Vec::with_capacity(m);
    let mut spread = Vec::with_capacity(m);
    // Row sums of |K|: K was formed (L⁻¹ C̃ L⁻ᵀ, the reflectors) with
    // rounding ε of its rows' size, which no later solve removes.
    let rows: Vec<f64> = (0..m).map(|i| (0..m).map(|j| k[i * m + j].abs()).sum()).collect();
    for (y, &v) in vecs.iter().zip(nu.iter().rev()) {
        let (mut q, mut a) = (0.0, 0.0);
        for i in 0..m {
            let (mut row, mut abs) = (0.0, 0.0);
            for j in 0..m {
                row += k[i * m + j] * y[j];
                abs += (k[i * m + j] * y[j]).abs();
            }
            q += y[i] * row;
            a += y[i].abs() * abs;
        }
        values.push(q);
        // The largest of three estimates: the two values' disagreement, the
        // rounding of the quotient (ε |y|ᵀ|K||y|) and that of forming K on
        // the rows the mode lives on (ε Σ |y_i| Σ_j |K_ij|). A free hinge
        // is computed alike both ways, and its value is the formation's.
        let formed: f64 = f64::EPSILON * (0..m).map(|i| y[i].abs() * rows[i]).sum::<f64>();
        let apart = (q - 1.0 / v).abs();
        spread.push((apart.max(f64::EPSILON * a).max(formed), apart <= 1e-2 * q.abs()));
    }
    Some((values, vecs, spread))
}

impl Block {
    fn new(n: usize) -> Block {
        let z = |m: usize| vec![0.0; m];
        Block {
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
            cached_a: Vec::new(),
            cached_c: Vec::new(),
            chat: z(n * n),
            cache: BlockCache::default(),
            gathered: None,
            qs: z(n * n),
            split: None,
            graded: None,
        }
    }

    /// Eigenvalues μ = ω² (ascending) of the undamped constrained problem of
    /// `sys` (Ã, C̃ symmetric; R2 and B̃ are not read).
    /// With `vectors`, [`Block::vector`] then gives the q of each. With
    /// `known`, Ã and C̃ are those of the cached factorisation and `sys.a`,
    /// `sys.c` are not read.
    fn solve(&mut self, sys: &SystemView<'_>, known: bool, vectors: bool) -> Result<&[f64], FastError> {
        let (n, nl, a, c) = (sys.n, sys.n_lambda, sys.a, sys.c);
        let r1 = &sys.r1[..nl * n];
        assert!(n <= self.n && nl < n, "workspace too small");
        let m = n - nl;
        let reuse = known || same_bits(&self.cached_a, &a[..n * n]) && same_bits(&self.cached_c, &c[..n * n]);
        // Ã and C̃ are compared with the factorisation's copies; the rows
        // by the cache.
        if keep_rows(&mut self.cache, reuse && sys.stiff.is_empty(), r1, vectors) {
            return Ok(self.values());
        }
        if reuse {
            self.c[..n * n].copy_from_slice(&self.chat[..n * n]);
        } else {
            self.cached_a.clear();
            self.cached_c.clear();
            self.factor(n, a, c)?;
            self.cached_a.extend_from_slice(&a[..n * n]);
            self.cached_c.extend_from_slice(&c[..n * n]);
            self.chat[..n * n].copy_from_slice(&self.c[..n * n]);
        }
        let (l, cw) = (&self.l, &mut self.c);
        // R̂ = R1 L⁻ᵀ: each row solves L x = r, stored as rows of `r`.
        // (Loops over slices: the same operations in the same order as
        // indexed loops, without a bounds check per term.)
        let rw = &mut self.r;
        for (row, rr) in rw[..nl * n].chunks_exact_mut(n).enumerate() {
            let mut norm = 0.0;
            for i in 0..n {
                let mut s = r1[row * n + i];
                for (lik, x) in l[i * n..i * n + i].iter().zip(&rr[..i]) {
                    s -= lik * x;
                }
                let x = s / l[i * n + i];
                rr[i] = x;
                norm += x * x;
            }
            let norm = norm.sqrt();
            if norm == 0.0 || !norm.is_finite() {
                return Err(FastError::Dependent);
            }
            rr.iter_mut().for_each(|x| *x /= norm);
        }
        // Householder QR of R̂ᵀ; apply each reflector to Ĉ from both sides.
        // Reflector k: H = I − β v vᵀ, v stored in row k of `v`.
        let (v, beta, tmp) = (&mut self.v, &mut self.beta, &mut self.tmp);
        for k in 0..nl {
            let rk = &rw[k * n..(k + 1) * n];
            let alpha = rk[k..].iter().fold(0.0, |a, x| a + x * x).sqrt();
            if alpha < 1e-10 {
                return Err(FastError::Dependent);
            }
            let sgn = if rk[k] >= 0.0 { 1.0 } else { -1.0 };
            let vk = &mut v[k * n..(k + 1) * n];
            vk[..k].fill(0.0);
            vk[k..].copy_from_slice(&rk[k..]);
            vk[k] += sgn * alpha;
            let vv: f64 = vk[k..].iter().map(|x| x * x).sum();
            beta[k] = 2.0 / vv;
            let b = beta[k];
            let vk = &vk[k..];
            // Later constraint rows (columns of R̂ᵀ): x ← H x.
            for j in k + 1..nl {
                let rj = &mut rw[j * n + k..(j + 1) * n];
                let dot: f64 = vk.iter().zip(rj.iter()).map(|(a, x)| a * x).sum();
                for (x, a) in rj.iter_mut().zip(vk) {
                    *x -= b * dot * a;
                }
            }
            // Ĉ ← H Ĉ H.
            // tmp = β vᵀĈ, accumulated row by row (contiguous, vectorisable),
            // in the same order and from the same −0.0 as `Iterator::sum`.
            tmp[..n].fill(-0.0);
            for (vi, ci) in vk.iter().zip(cw[k * n..n * n].chunks_exact(n)) {
                for (t, &x) in tmp[..n].iter_mut().zip(ci) {
                    *t += vi * x;
                }
            }
            tmp[..n].iter_mut().for_each(|t| *t *= b);
            for (vi, ci) in vk.iter().zip(cw[k * n..n * n].chunks_exact_mut(n)) {
                for (x, t) in ci.iter_mut().zip(&tmp[..n]) {
                    *x -= vi * t;
                }
            }
            for crow in cw[..n * n].chunks_exact_mut(n) {
                let tail = &mut crow[k..];
                let dot: f64 = tail.iter().zip(vk).map(|(x, a)| x * a).sum();
                let t = b * dot;
                for (x, a) in tail.iter_mut().zip(vk) {
                    *x -= t * a;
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
        self.split = None;
        if !sys.stiff.is_empty() {
            // Springs far stiffer than the blade (crate::modal::stiff): their
            // directions tᵢ = (Q̂ᵀ L⁻¹ sᵢ)[Nλ..] in the reduced coordinates.
            let t: Vec<Vec<f64>> = sys.stiff.iter().map(|sp| self.reduced_direction(n, nl, &sp.s)).collect();
            let ks: Vec<f64> = sys.stiff.iter().map(|sp| sp.k).collect();
            let h0 = nalgebra::DMatrix::from_fn(m, m, |i, j| self.k[i * m + j]);
            match crate::modal::stiff::split(&h0, &t, &ks) {
                Some(sp) => self.split = Some(sp),
                None => {
                    // Not stiff enough to split: add them as usual (accurate
                    // at this separation).
                    for (ti, &k) in t.iter().zip(&ks) {
                        for i in 0..m {
                            for j in 0..m {
                                self.k[i * m + j] += k * ti[i] * ti[j];
                            }
                        }
                    }
                }
            }
        }
        self.graded = None;
        if self.split.is_none() {
            self.sym.solve(m, &self.k[..m * m], vectors).map_err(|_| FastError::NoConvergence)?;
            let vals = self.sym.values();
            let (lo, hi) = (vals.first().copied().unwrap_or(0.0), vals.last().copied().unwrap_or(0.0));
            // A wide spectrum (positive definite, else there is a free
            // motion the inverse cannot take): the low modes from K⁻¹.
            if lo > 0.0 && hi > GRADED_SPREAD * lo {
                if let Some((inv_values, inv_vectors, spread)) = inverted(m, &self.k[..m * m]) {
                    // The crossover between the two solves' error bounds, from
                    // the standard solve's own (positive) lowest value.
                    let cross = (lo * hi).sqrt();
                    let mut values = Vec::with_capacity(m);
                    let mut vecs = Vec::with_capacity(if vectors { m } else { 0 });
                    // Per low mode: the inverse's Rayleigh quotient when its
                    // two values agree (to 1e-2), read as 0 within its
                    // rounding bound; otherwise the inverse did not resolve it and
                    // the standard solve's value stands, read as 0 below
                    // 1e-12 of the largest μ as before. `kept` is the
                    // smallest rounding estimate of the modes taken from the
                    // inverse, `snapped` the largest bound a 0 was read under.
                    let floor = 1e-12 * hi;
                    let (mut kept, mut snapped) = (f64::INFINITY, 0.0f64);
                    for j in 0..m {
                        let (q, (est, agree)) = (inv_values[j], spread[j]);
                        let inverse = q < cross && agree;
                        let (v, bound) = if inverse { (q, est) } else { (vals[j], floor) };
                        let zero = v.abs() <= bound;
                        if zero {
                            snapped = snapped.max(bound);
                        } else if inverse {
                            kept = kept.min(est);
                        }
                        values.push(if zero { 0.0 } else { v });
                        if vectors {
                            vecs.push(if inverse { inv_vectors[j].clone() } else { self.sym.vector(j).to_vec() });
                        }
                    }
                    let scale = if kept.is_finite() { (1e12 * kept).min(hi) } else { hi };
                    self.graded = Some(Graded { values, vectors: vecs, scale, zero_bound: snapped });
                }
            }
        }
        if vectors {
            self.back_transform(n, nl);
        }
        if sys.stiff.is_empty() {
            self.cache.solved(vectors);
        }
        Ok(self.values())
    }

    /// The eigenvalues of the last successful solve.
    fn values(&self) -> &[f64] {
        match (&self.split, &self.graded) {
            (Some(sp), _) => &sp.values,
            (None, Some(g)) => &g.values,
            (None, None) => self.sym.values(),
        }
    }

    /// (Q̂ᵀ L⁻¹ s)[Nλ..]: a row s of C̃'s space in the reduced coordinates
    /// of the last solve.
    fn reduced_direction(&self, n: usize, nl: usize, s: &[f64]) -> Vec<f64> {
        let l = &self.l;
        let mut x = vec![0.0; n];
        for i in 0..n {
            let mut acc = s[i];
            for k in 0..i {
                acc -= l[i * n + k] * x[k];
            }
            x[i] = acc / l[i * n + i];
        }
        for k in 0..nl {
            let v = &self.v[k * n..(k + 1) * n];
            let d: f64 = (k..n).map(|i| v[i] * x[i]).sum();
            for i in k..n {
                x[i] -= self.beta[k] * d * v[i];
            }
        }
        x[nl..n].to_vec()
    }

    /// The scale the last solve's eigenvalues are resolved against: the
    /// largest |μ|, or with stiff springs split off the largest |μ| of the
    /// soft modes.
    fn scale(&self) -> f64 {
        match (&self.split, &self.graded) {
            (Some(sp), _) => sp.soft_scale,
            (None, Some(g)) => g.scale,
            (None, None) => self.sym.values().iter().fold(0.0f64, |a, v| a.max(v.abs())),
        }
    }

    /// The scale the last solve's resolution is reported against (|s| below
    /// 1e-6·√scale is not told from 0): [`Self::scale`], or with the graded
    /// solve 1e12 × the largest bound under which it read a mode as 0, so
    /// that the bound named is √ of it.
    fn resolution_scale(&self) -> f64 {
        match &self.graded {
            Some(g) if self.split.is_none() && g.zero_bound > 0.0 => self.scale().max(1e12 * g.zero_bound),
            _ => self.scale(),
        }
    }

    /// The stiff springs' forces fᵢ = kᵢ sᵢᵀq of eigenvalue `j` of the last
    /// solve (empty when no spring was split off).
    fn forces(&self, j: usize) -> &[f64] {
        self.split.as_ref().map_or(&[], |sp| &sp.forces[j])
    }

    /// Every q_j = L⁻ᵀ Q [0; y_j] at once, into `qs` (n × m, row i holding
    /// component i of every vector): the reflectors and the back
    /// substitution run along rows, contiguous and vectorisable, and each
    /// vector sees the operations of a one-vector substitution in the same
    /// order (the same bits).
    fn back_transform(&mut self, n: usize, nl: usize) {
        let m = n - nl;
        let (v, beta, l, qs, dot) = (&self.v, &self.beta, &self.l, &mut self.qs, &mut self.tmp);
        qs[..n * m].fill(0.0);
        // A split may return fewer than m pairs: a stiff spring's own mode
        // beyond the range of f64 is left out (crate::modal::stiff).
        let count = self.split.as_ref().map_or(m, |sp| sp.vectors.len());
        for j in 0..count {
            let y = match (&self.split, &self.graded) {
                (Some(sp), _) => sp.vectors[j].as_slice(),
                (None, Some(g)) => g.vectors[j].as_slice(),
                (None, None) => self.sym.vector(j),
            };
            for i in nl..n {
                qs[i * m + j] = y[i - nl];
            }
        }
        for k in (0..nl).rev() {
            dot[..m].fill(-0.0);
            for i in k..n {
                let vi = v[k * n + i];
                for (d, &x) in dot[..m].iter_mut().zip(&qs[i * m..i * m + m]) {
                    *d += vi * x;
                }
            }
            // (β d_j) v_i, as the product β·d_j·v_i reads: β d_j once per column.
            dot[..m].iter_mut().for_each(|d| *d *= beta[k]);
            for i in k..n {
                let vi = v[k * n + i];
                for (x, &bd) in qs[i * m..i * m + m].iter_mut().zip(&dot[..m]) {
                    *x -= bd * vi;
                }
            }
        }
        // Lᵀ q = p (back substitution), row i from rows k > i.
        for i in (0..n).rev() {
            let (head, done) = qs.split_at_mut((i + 1) * m);
            let row = &mut head[i * m..];
            for k in i + 1..n {
                let lki = l[k * n + i];
                for (x, &y) in row.iter_mut().zip(&done[(k - i - 1) * m..(k - i) * m]) {
                    *x -= lki * y;
                }
            }
            let d = l[i * n + i];
            row.iter_mut().for_each(|x| *x /= d);
        }
    }

    /// Cholesky Ã = L Lᵀ and Ĉ = L⁻¹ C̃ L⁻ᵀ (into `l` and `c`).
    fn factor(&mut self, n: usize, a: &[f64], c: &[f64]) -> Result<(), FastError> {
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
        // Y = L⁻¹ C̃ by forward substitution, all columns of a row at once
        // (row i of Y from rows k < i: contiguous and vectorisable; each
        // entry sees the same operations in the same order as a column-wise
        // substitution).
        let (cw, hv) = (&mut self.c, &mut self.hv);
        for i in 0..n {
            let (done, rest) = hv.split_at_mut(i * n);
            let row = &mut rest[..n];
            row.copy_from_slice(&c[i * n..i * n + n]);
            for k in 0..i {
                let lik = l[i * n + k];
                for (x, &y) in row.iter_mut().zip(&done[k * n..k * n + n]) {
                    *x -= lik * y;
                }
            }
            let d = l[i * n + i];
            row.iter_mut().for_each(|x| *x /= d);
        }
        // Ĉ = L⁻¹ Yᵀ, the same way.
        for i in 0..n {
            let (done, rest) = cw.split_at_mut(i * n);
            let row = &mut rest[..n];
            for (col, x) in row.iter_mut().enumerate() {
                *x = hv[col * n + i];
            }
            for k in 0..i {
                let lik = l[i * n + k];
                for (x, &y) in row.iter_mut().zip(&done[k * n..k * n + n]) {
                    *x -= lik * y;
                }
            }
            let d = l[i * n + i];
            row.iter_mut().for_each(|x| *x /= d);
        }
        Ok(())
    }

    /// Drop the cached factorisation, so that the next solve factors Ã
    /// again (what a point whose Ã or C̃ changed costs; benchmarks use it).
    fn forget(&mut self) {
        self.cached_a.clear();
        self.cached_c.clear();
        self.cache.forget();
    }

    /// Drop the last solve's eigenpairs but keep the factorisation: the
    /// next solve reduces and solves again (what a point whose rows changed
    /// costs; benchmarks use it).
    fn forget_solution(&mut self) {
        self.cache.forget();
    }

    /// q (length n) of eigenvalue `j` of the last [`Block::solve`] with
    /// `vectors`: q = L⁻ᵀ Q [0; y_j].
    fn vector(&self, n: usize, nl: usize, j: usize, q: &mut [f64]) {
        let m = n - nl;
        for (i, qi) in q.iter_mut().enumerate().take(n) {
            *qi = self.qs[i * m + j];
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
        let sys = SystemView { n, n_lambda: nl, a: &fa, b: &zero, c: &fc, r1: &fr1, r2: &zero, stiff: &[] };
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

    #[test]
    fn the_reused_factorisation_gives_the_same_bits_as_a_fresh_one() {
        // One workspace through a sequence that changes R1 only (reuse), then
        // C̃, then Ã (both invalidate): every result equals a fresh workspace's
        // bit for bit.
        let mut seed = 5;
        let (n, nl) = (12usize, 3usize);
        let g = Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
        let a0 = &g * g.transpose() + Mat::<f64>::identity(n, n);
        let h = Mat::<f64>::from_fn(n, n, |_, _| lcg(&mut seed));
        let c0 = &h + h.transpose();
        let flat = crate::constraints::assemble::row_major;
        let zero = vec![0.0; n * n];
        let mut reused = Workspace::new(n);
        for step in 0..6 {
            let r1 = Mat::<f64>::from_fn(nl, n, |_, _| lcg(&mut seed));
            let c = if step >= 3 { &c0 * 2.0 } else { c0.clone() };
            let a = if step >= 5 { &a0 * 3.0 } else { a0.clone() };
            let (fa, fc, fr1) = (flat(&a), flat(&c), flat(&r1));
            let sys = SystemView { n, n_lambda: nl, a: &fa, b: &zero, c: &fc, r1: &fr1, r2: &zero, stiff: &[] };
            let got = reused.solve(&sys, true).unwrap().to_vec();
            let mut fresh = Workspace::new(n);
            let want = fresh.solve(&sys, true).unwrap().to_vec();
            assert_eq!(
                got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                want.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                "step {step}"
            );
            let (mut qg, mut qw) = (vec![0.0; n], vec![0.0; n]);
            for j in 0..n - nl {
                reused.vector(n, nl, j, &mut qg);
                fresh.vector(n, nl, j, &mut qw);
                assert_eq!(qg, qw, "step {step}, vector {j}");
            }
        }
    }

    #[test]
    fn a_wide_spectrum_keeps_its_low_modes_and_does_not_snap_them_to_zero() {
        // Ã = I and C̃ = diag(Q₁ diag(μ_low) Q₁ᵀ, Q₂ diag(μ_high) Q₂ᵀ): a
        // blade whose torsion is 1e13 stiffer (in μ = ω²) than its bending,
        // as BModes' and pyBmodes' ElastoDyn convention GJ = 100·EI gives.
        // The exact eigenvalues are the μ. With the largest μ as the only
        // scale, `roots_of` would read every μ below 1e-12 of it (here
        // 1 … 3.2) as s = 0, as one solve puts the NREL 5MW blade's first
        // flap and lag modes at 0 Hz.
        let mut seed = 7;
        let n = 14usize;
        let mu: Vec<f64> = (0..n).map(|i| if i < 7 { 1.0 + i as f64 * 0.37 } else { 1e13 * (1.0 + i as f64) }).collect();
        let mut c = Mat::<f64>::zeros(n, n);
        for (lo, hi) in [(0usize, 7usize), (7, n)] {
            let h = Mat::<f64>::from_fn(hi - lo, hi - lo, |_, _| lcg(&mut seed));
            let q = h.qr().compute_Q();
            for i in 0..hi - lo {
                for j in 0..hi - lo {
                    c[(lo + i, lo + j)] = (0..hi - lo).map(|k| q[(i, k)] * mu[lo + k] * q[(j, k)]).sum();
                }
            }
        }
        let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
        let flat = crate::constraints::assemble::row_major;
        let (fa, fc, zero) = (flat(&Mat::<f64>::identity(n, n)), flat(&c), vec![0.0; n * n]);
        let sys = SystemView { n, n_lambda: 0, a: &fa, b: &zero, c: &fc, r1: &[], r2: &zero, stiff: &[] };
        let mut ws = Workspace::new(n);
        let got = ws.solve(&sys, true).unwrap().to_vec();
        // Two uncoupled blocks, but merged their spectrum is that wide: the
        // whole system is solved at once, by the graded solve.
        assert_eq!(ws.blocks(), 1);
        for i in 0..n {
            let err = (got[i] - mu[i]).abs() / mu[i];
            assert!(err < 1e-12, "mode {i}: {} vs {}, error {err:.1e}", got[i], mu[i]);
        }
        for (j, &m) in mu[..7].iter().enumerate() {
            let [s, _] = crate::modal::describe::roots_of(m, ws.scale_of(j));
            let s = s.expect("an oscillatory root");
            assert!((s.im - m.sqrt()).abs() <= 1e-12 * m.sqrt(), "μ = {m} read as s = {s}");
        }
        // Each vector satisfies C̃ q = μ Ã q to its own scale.
        let mut q = vec![0.0; n];
        for (j, &m) in got.iter().enumerate() {
            ws.vector(n, 0, j, &mut q);
            let r: f64 = (0..n).map(|i| ((0..n).map(|k| c[(i, k)] * q[k]).sum::<f64>() - m * q[i]).powi(2)).sum::<f64>().sqrt();
            assert!(r <= 1e-10 * m, "vector {j}: residual {r:.1e}");
        }
    }
    /// The constrained eigenvalues by faer, independently of the kernel:
    /// Z from a QR of R1ᵀ, then (Zᵀ C Z) y = μ (Zᵀ A Z) y by Cholesky.
    fn faer_reference(a: &Mat<f64>, c: &Mat<f64>, r1: &Mat<f64>) -> Vec<f64> {
        let (n, nl) = (a.nrows(), r1.nrows());
        let q = r1.transpose().to_owned().qr().compute_Q();
        let z = Mat::<f64>::from_fn(n, n - nl, |i, j| q[(i, nl + j)]);
        let (k, m) = (z.transpose() * c * &z, z.transpose() * a * &z);
        let l = m.llt(faer::Side::Lower).unwrap().L().to_owned();
        let li = faer::linalg::solvers::DenseSolveCore::inverse(&l.as_ref().partial_piv_lu());
        let s = &li * k * li.transpose();
        let s = Mat::<f64>::from_fn(n - nl, n - nl, |i, j| 0.5 * (s[(i, j)] + s[(j, i)]));
        s.self_adjoint_eigenvalues(faer::Side::Lower).unwrap()
    }

    /// Three blocks on interleaved coordinates (i mod 3) of an n-coordinate
    /// system, each with its own random SPD Ã, symmetric C̃ and rows (2, 1
    /// and 0 of them).
    fn three_blocks(n: usize) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
        let mut seed = 23;
        let block = |i: usize| i % 3;
        let g = Mat::<f64>::from_fn(n, n, |i, j| if block(i) == block(j) { lcg(&mut seed) } else { 0.0 });
        let a = &g * g.transpose() + Mat::<f64>::identity(n, n) * 0.5;
        let h = Mat::<f64>::from_fn(n, n, |i, j| if block(i) == block(j) { lcg(&mut seed) } else { 0.0 });
        let c = &h + h.transpose() + Mat::<f64>::identity(n, n) * 4.0;
        let owner = [0usize, 0, 1];
        let r1 = Mat::<f64>::from_fn(3, n, |k, j| if block(j) == owner[k] { lcg(&mut seed) } else { 0.0 });
        (a, c, r1)
    }

    #[test]
    fn an_unchanged_block_keeps_its_solve_and_gives_the_bits_of_a_fresh_one() {
        let (a, c, r1) = three_blocks(15);
        let (n, nl) = (15, 3);
        let flat = crate::constraints::assemble::row_major;
        let (fa, fc, mut fr1, zero) = (flat(&a), flat(&c), flat(&r1), vec![0.0; n * n]);
        let mut ws = Workspace::new(n);
        {
            let sys = SystemView { n, n_lambda: nl, a: &fa, b: &zero, c: &fc, r1: &fr1, r2: &zero, stiff: &[] };
            let mut kept = |vectors| {
                ws.solve(&sys, vectors).unwrap();
                ws.kept_blocks()
            };
            // Eigenvalues only, then again (kept); vectors need a solve,
            // after which eigenvalues alone are kept.
            assert_eq!([kept(false), kept(false), kept(true), kept(false), kept(true)], [0, 3, 0, 3, 3]);
        }
        // Row 2 reads block 1 (coordinates 1, 4, …): only that block moves.
        fr1[2 * n + 4] += 0.25;
        let sys = SystemView { n, n_lambda: nl, a: &fa, b: &zero, c: &fc, r1: &fr1, r2: &zero, stiff: &[] };
        let mu = ws.solve(&sys, true).unwrap().to_vec();
        assert_eq!((ws.blocks(), ws.kept_blocks()), (3, 2));
        let mut fresh = Workspace::new(n);
        let want = fresh.solve(&sys, true).unwrap().to_vec();
        assert_eq!(mu.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), want.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        let (mut q, mut qf) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..mu.len() {
            ws.vector(n, nl, j, &mut q);
            fresh.vector(n, nl, j, &mut qf);
            assert!(q.iter().zip(&qf).all(|(x, y)| x.to_bits() == y.to_bits()), "mode {j}");
        }
        ws.forget_solutions();
        ws.solve(&sys, true).unwrap();
        assert_eq!(ws.kept_blocks(), 0);
        // A C̃ entry of block 2 changes (the whole matrices are gathered
        // again), then a new coupling merges blocks 0 and 1: each time the
        // bits of a fresh workspace.
        let mut fc = fc.clone();
        fc[2 * n + 5] += 0.5;
        fc[5 * n + 2] += 0.5;
        for (merge, blocks, kept) in [(false, 3, 2), (true, 2, 0)] {
            if merge {
                fc[1] = 0.125;
                fc[n] = 0.125;
            }
            let sys = SystemView { n, n_lambda: nl, a: &fa, b: &zero, c: &fc, r1: &fr1, r2: &zero, stiff: &[] };
            let mu = ws.solve(&sys, true).unwrap().to_vec();
            assert_eq!((ws.blocks(), ws.kept_blocks()), (blocks, kept), "merge {merge}");
            let mut fresh = Workspace::new(n);
            let want = fresh.solve(&sys, true).unwrap().to_vec();
            assert!(mu.iter().zip(&want).all(|(x, y)| x.to_bits() == y.to_bits()), "merge {merge}");
            for j in 0..mu.len() {
                ws.vector(n, nl, j, &mut q);
                fresh.vector(n, nl, j, &mut qf);
                assert!(q.iter().zip(&qf).all(|(x, y)| x.to_bits() == y.to_bits()), "merge {merge}: mode {j}");
            }
        }
    }

    #[test]
    fn uncoupled_blocks_are_solved_one_by_one_with_the_whole_systems_results() {
        // Three blocks on interleaved coordinates (i mod 3), each with its
        // own random SPD Ã, symmetric C̃ and rows (2, 1 and 0 of them): the
        // eigenvalues are those of the whole system (faer), the vectors
        // satisfy the constrained equations, and each vector lives on its
        // block's coordinates.
        let (a, c, r1) = three_blocks(15);
        let (n, block) = (15, |i: usize| i % 3);
        let flat = crate::constraints::assemble::row_major;
        let (fa, fc, fr1, zero) = (flat(&a), flat(&c), flat(&r1), vec![0.0; n * n]);
        let nl = 3;
        let sys = SystemView { n, n_lambda: nl, a: &fa, b: &zero, c: &fc, r1: &fr1, r2: &zero, stiff: &[] };
        let mut ws = Workspace::new(n);
        let mu = ws.solve(&sys, true).unwrap().to_vec();
        assert_eq!(ws.blocks(), 3);
        let want = faer_reference(&a, &c, &r1);
        assert_eq!(mu.len(), want.len());
        for (j, (&m, &w)) in mu.iter().zip(&want).enumerate() {
            assert!((m - w).abs() <= 1e-12 * w.abs().max(1.0), "mode {j}: {m} vs {w}");
        }
        let qfull = r1.transpose().to_owned().qr().compute_Q();
        let mut q = vec![0.0; n];
        for (j, &m) in mu.iter().enumerate() {
            ws.vector(n, nl, j, &mut q);
            let on: Vec<usize> = (0..n).filter(|&i| q[i] != 0.0).map(block).collect();
            assert!(!on.is_empty() && on.iter().all(|&b| b == on[0]), "mode {j} spans blocks {on:?}");
            let qm = Mat::from_fn(n, 1, |i, _| q[i]);
            let aq = (qm.transpose() * &a * &qm)[(0, 0)];
            assert!((aq - 1.0).abs() < 1e-12, "mode {j}: qᵀÃq = {aq}");
            let proj = qfull.transpose() * (&c * &qm - &a * &qm * m);
            for i in nl..n {
                assert!(proj[(i, 0)].abs() < 1e-10 * (1.0 + m.abs()), "mode {j}: residual {}", proj[(i, 0)]);
            }
            let rq = &r1 * &qm;
            for i in 0..nl {
                assert!(rq[(i, 0)].abs() < 1e-12, "mode {j}: constraint {i} violated");
            }
        }
        // One coupling entry makes it one block, with the same checks.
        let mut c2 = c.clone();
        c2[(0, 1)] = 0.3;
        c2[(1, 0)] = 0.3;
        let fc2 = flat(&c2);
        let sys = SystemView { c: &fc2, ..sys };
        let mu = ws.solve(&sys, true).unwrap().to_vec();
        assert_eq!(ws.blocks(), 2);
        let want = faer_reference(&a, &c2, &r1);
        for (j, (&m, &w)) in mu.iter().zip(&want).enumerate() {
            assert!((m - w).abs() <= 1e-12 * w.abs().max(1.0), "coupled, mode {j}: {m} vs {w}");
        }
    }
}
