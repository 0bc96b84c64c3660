//! Uncoupled blocks of a constrained system: the connected components of
//! its coupling graph, shared by the undamped ([`crate::modal::undamped`])
//! and damped ([`crate::modal::damped`]) kernels.
//!
//! Coordinates i and j are coupled when an entry (i, j) or (j, i) of Ã, B̃
//! or C̃ is nonzero, or when one condition row reads both. With a
//! permutation P that groups each component's coordinates (and each row
//! with the component it reads),
//!
//! ```text
//! Pᵀ Ã P = diag(Ã₁, …, Ã_b),  Pᵀ C̃ P = diag(C̃₁, …),  R1 P = diag(R1₁, …),
//! ```
//!
//! so the finite eigenvalues of the pencil of Eq. (28) are the union of
//! the blocks' eigenvalues, and an eigenvector of block k, scattered back
//! with zeros elsewhere, is an eigenvector of the whole. A straight blade
//! falls into lag, flap and torsion (flap and torsion together under a δ3
//! hinge); the dense eigen solve's O(n³) cost then drops to the sum over
//! the blocks. Coupling is tested on exact zeros, so nothing is neglected:
//! a twisted blade, whose sections couple lag and flap, is one block.
//!
//! Both kernels keep each block's last solve the same way (`BlockCache`): a
//! block whose inputs are bit-for-bit those of its last successful solve
//! keeps that solve, since the same inputs give the same bits, and each
//! solve carries a stamp, so that (block, index, stamp) names one eigenpair
//! of one set of inputs (`origin(j)` of both kernels).

/// The blocks found by the last [`Blocks::find`]: block k owns the
/// coordinates [`Blocks::coords`]`(k)` and the rows [`Blocks::rows`]`(k)`,
/// each in ascending order.
#[derive(Debug, Clone, Default)]
pub struct Blocks {
    nb: usize,
    parent: Vec<usize>,
    comp: Vec<usize>,
    row_comp: Vec<usize>,
    perm: Vec<usize>,
    cstart: Vec<usize>,
    rperm: Vec<usize>,
    rstart: Vec<usize>,
    /// The nonzero patterns of the last inputs: the blocks depend on
    /// nothing else, and a sweep changes values (of the rows under δ3, of
    /// C̃ under a spring), seldom which entries are zero.
    memo: Option<(usize, usize, usize)>,
    memo_mats: Vec<bool>,
    memo_rows: Vec<bool>,
    /// How many times the blocks were partitioned anew.
    generation: u64,
}

/// The two slices hold the same bits, element for element: the test of
/// every memo of the kernels and sweeps (the same inputs give the same
/// bits, where `==` would take −0 for +0). Compared as u64 words
/// (`bytemuck::cast_slice`, safe), which is one `memcmp`: a slice `==` on
/// f64 compares one element at a time, and a hand-written XOR-OR over
/// chunks took four times the instructions.
pub(crate) fn same_bits(a: &[f64], b: &[f64]) -> bool {
    bytemuck::cast_slice::<f64, u64>(a) == bytemuck::cast_slice::<f64, u64>(b)
}

/// The most input slices a [`BlockCache`] compares (Ã, B̃, C̃, R1, R2).
const MAX_PARTS: usize = 5;

/// One block's last solve, as both kernels keep it: the inputs it was
/// computed from, whether it succeeded (and with vectors), whether the
/// last call kept it, and the stamp that names it.
///
/// A solve whose inputs are bit-for-bit those of the block's last
/// successful solve (compared with [`same_bits`], not assumed), asked for
/// vectors only if that solve had them, is kept: the kernel returns that
/// solve's results, which the same inputs would give again. Every solve
/// that is not kept takes a new stamp from its workspace's counter, a
/// failed one the stamp 0 (which names no solve), so two eigenvalues with
/// the same block, index and stamp are the same eigenpair of the same
/// inputs.
#[derive(Debug, Clone, Default)]
pub(crate) struct BlockCache {
    /// The input slices of the last solve, one after the other, and their
    /// lengths.
    inputs: Vec<f64>,
    lens: [usize; MAX_PARTS],
    parts: usize,
    /// `Some(vectors)` when the last solve succeeded on `inputs`.
    solved: Option<bool>,
    /// The last call kept the solve before it.
    kept: bool,
    stamp: u64,
}

impl BlockCache {
    /// An empty cache whose inputs take `capacity` values without
    /// allocating.
    pub(crate) fn with_capacity(capacity: usize) -> BlockCache {
        BlockCache { inputs: Vec::with_capacity(capacity), ..BlockCache::default() }
    }

    /// Whether the solve about to run on `parts` (at most five slices) keeps
    /// the last one: that one succeeded, with vectors if `vectors`, `also`
    /// holds (the kernel's own test of the inputs it compares itself), and
    /// `parts` hold its inputs' bits. When not, the last solve is dropped
    /// and `parts` are recorded as the inputs of the one about to run.
    #[inline]
    pub(crate) fn keep<const N: usize>(&mut self, also: bool, parts: [&[f64]; N], vectors: bool) -> bool {
        const { assert!(N <= MAX_PARTS, "too many inputs") };
        self.kept = also && self.solved.is_some_and(|had_vectors| had_vectors || !vectors) && self.same(parts);
        if !self.kept {
            self.solved = None;
            self.inputs.clear();
            for (len, p) in self.lens.iter_mut().zip(&parts) {
                *len = p.len();
                self.inputs.extend_from_slice(p);
            }
            self.parts = N;
        }
        self.kept
    }

    /// `parts` are, slice for slice, the recorded inputs.
    #[inline]
    fn same<const N: usize>(&self, parts: [&[f64]; N]) -> bool {
        if N != self.parts || self.lens.iter().zip(&parts).any(|(&len, p)| len != p.len()) {
            return false;
        }
        let mut rest = self.inputs.as_slice();
        parts.iter().all(|p| match rest.split_at_checked(p.len()) {
            Some((head, tail)) => {
                rest = tail;
                same_bits(head, p)
            }
            None => false,
        })
    }

    /// The solve that [`BlockCache::keep`] did not keep succeeded on the
    /// recorded inputs, with vectors or not.
    pub(crate) fn solved(&mut self, vectors: bool) {
        self.solved = Some(vectors);
    }

    /// Drop the kept solve, so that the next one runs whatever its inputs.
    pub(crate) fn forget(&mut self) {
        self.solved = None;
    }

    /// After a solve (`ok` when it succeeded): a new stamp from the
    /// workspace's counter `stamps` unless the solve was kept, 0 if it
    /// failed.
    pub(crate) fn stamp_after(&mut self, ok: bool, stamps: &mut u64) {
        if !ok {
            self.stamp = 0;
        } else if !self.kept {
            *stamps += 1;
            self.stamp = *stamps;
        }
    }

    /// The last solve succeeded, with vectors if `vectors`, on inputs that
    /// are `parts` bit for bit: its results are those `parts` give.
    #[inline]
    pub(crate) fn holds<const N: usize>(&self, parts: [&[f64]; N], vectors: bool) -> bool {
        self.solved.is_some_and(|had_vectors| had_vectors || !vectors) && self.same(parts)
    }

    /// The last call kept the solve before it.
    pub(crate) fn kept(&self) -> bool {
        self.kept
    }

    /// The stamp of the solve the block holds (0 after a failed one).
    pub(crate) fn stamp(&self) -> u64 {
        self.stamp
    }
}

/// `m`'s nonzero entries are where `pattern` says (chunks of 8, as
/// [`same_bits`]).
fn same_pattern(m: &[f64], pattern: &[bool]) -> bool {
    let (cm, cp) = (m.chunks_exact(8), pattern.chunks_exact(8));
    let tail = cm.remainder().iter().zip(cp.remainder()).all(|(&v, &p)| (v != 0.0) == p);
    tail && cm.zip(cp).all(|(x, y)| !x.iter().zip(y).fold(false, |d, (&v, &p)| d | ((v != 0.0) != p)))
}

/// A condition row reads no coordinate (all its entries are zero).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EmptyRow;

/// The root of `i` in the union–find forest `parent` (paths halved).
pub(crate) fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Join the sets of `i` and `j` in `parent`.
pub(crate) fn union(parent: &mut [usize], i: usize, j: usize) {
    let (a, b) = (find(parent, i), find(parent, j));
    if a != b {
        parent[a.max(b)] = a.min(b);
    }
}

impl Blocks {
    pub fn new() -> Blocks {
        Blocks::default()
    }

    /// Group `n` coordinates and `nl` rows into blocks. `mats` are the
    /// n × n row-major matrices whose nonzero entries couple coordinates,
    /// `rows` the nl × n row-major row matrices (R1, and R2 where it is
    /// read) whose nonzero entries tie a row to its coordinates. Block ids
    /// follow their first coordinate. Returns the number of blocks.
    pub fn find(&mut self, n: usize, nl: usize, mats: &[&[f64]], rows: &[&[f64]]) -> Result<usize, EmptyRow> {
        self.find_with(n, nl, mats, rows, false)
    }

    /// [`Blocks::find`], told by the caller that `mats` hold the bits of
    /// the last call's (their patterns are then not compared again).
    pub fn find_with(&mut self, n: usize, nl: usize, mats: &[&[f64]], rows: &[&[f64]], mats_unchanged: bool) -> Result<usize, EmptyRow> {
        let same = self.memo == Some((n, nl, mats.len()))
            && (mats_unchanged || mats.iter().zip(self.memo_mats.chunks_exact(n * n)).all(|(m, old)| same_pattern(&m[..n * n], old)))
            && (0..nl * n).all(|x| rows.iter().any(|r| r[x] != 0.0) == self.memo_rows[x]);
        if same {
            return Ok(self.nb);
        }
        self.memo = None;
        self.generation += 1;
        let nb = self.partition(n, nl, mats, rows)?;
        self.memo_mats.clear();
        for m in mats {
            self.memo_mats.extend(m[..n * n].iter().map(|&v| v != 0.0));
        }
        self.memo_rows.clear();
        self.memo_rows.extend((0..nl * n).map(|x| rows.iter().any(|r| r[x] != 0.0)));
        self.memo = Some((n, nl, mats.len()));
        Ok(nb)
    }

    fn partition(&mut self, n: usize, nl: usize, mats: &[&[f64]], rows: &[&[f64]]) -> Result<usize, EmptyRow> {
        for v in [&mut self.parent, &mut self.comp, &mut self.perm, &mut self.cstart, &mut self.rperm, &mut self.row_comp, &mut self.rstart]
        {
            v.resize(n.max(nl) + 1, 0);
        }
        let parent = &mut self.parent[..n];
        for (i, p) in parent.iter_mut().enumerate() {
            *p = i;
        }
        for m in mats {
            let m = &m[..n * n];
            for i in 0..n {
                for j in i + 1..n {
                    if m[i * n + j] != 0.0 || m[j * n + i] != 0.0 {
                        union(parent, i, j);
                    }
                }
            }
        }
        let nz = |k: usize, j: usize| rows.iter().any(|r| r[k * n + j] != 0.0);
        for k in 0..nl {
            let first = (0..n).find(|&j| nz(k, j)).ok_or(EmptyRow)?;
            self.row_comp[k] = first;
            for j in first + 1..n {
                if nz(k, j) {
                    union(parent, first, j);
                }
            }
        }
        // Dense block ids in order of first coordinate.
        let mut nb = 0;
        for i in 0..n {
            let r = find(parent, i);
            self.comp[i] = if r == i {
                nb += 1;
                nb - 1
            } else {
                self.comp[r]
            };
        }
        self.nb = nb;
        for k in 0..nl {
            self.row_comp[k] = self.comp[self.row_comp[k]];
        }
        group(&self.comp[..n], nb, &mut self.cstart, &mut self.perm);
        group(&self.row_comp[..nl], nb, &mut self.rstart, &mut self.rperm);
        Ok(nb)
    }

    /// Changes whenever the blocks were partitioned anew (a memo hit keeps
    /// it): coordinates gathered under one generation are gathered alike
    /// under it.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The number of blocks of the last [`Blocks::find`].
    pub fn count(&self) -> usize {
        self.nb
    }

    /// The coordinates of block `k`, ascending.
    pub fn coords(&self, k: usize) -> &[usize] {
        &self.perm[self.cstart[k]..self.cstart[k + 1]]
    }

    /// The rows of block `k`, ascending.
    pub fn rows(&self, k: usize) -> &[usize] {
        &self.rperm[self.rstart[k]..self.rstart[k + 1]]
    }

    /// Block `k` of the n × n row-major `src` into `dst` (nc × nc).
    pub fn gather(&self, k: usize, n: usize, src: &[f64], dst: &mut [f64]) {
        let cs = self.coords(k);
        let nc = cs.len();
        for (ii, &i) in cs.iter().enumerate() {
            for (jj, &j) in cs.iter().enumerate() {
                dst[ii * nc + jj] = src[i * n + j];
            }
        }
    }

    /// Block `k`'s rows of the nl × n row-major `src` into `dst` (nlc × nc).
    pub fn gather_rows(&self, k: usize, n: usize, src: &[f64], dst: &mut [f64]) {
        let (cs, rs) = (self.coords(k), self.rows(k));
        let nc = cs.len();
        for (kk, &row) in rs.iter().enumerate() {
            for (jj, &j) in cs.iter().enumerate() {
                dst[kk * nc + jj] = src[row * n + j];
            }
        }
    }
}

/// Counting sort of the items by block id: `start[k]..start[k + 1]` of
/// `order` lists block k's items in ascending order.
fn group(ids: &[usize], nb: usize, start: &mut Vec<usize>, order: &mut Vec<usize>) {
    start.clear();
    start.resize(nb + 1, 0);
    for &b in ids {
        start[b + 1] += 1;
    }
    for k in 0..nb {
        start[k + 1] += start[k];
    }
    order.resize(ids.len().max(order.len()), 0);
    // start[b] as the next free slot of block b; afterwards it holds the
    // block's end, shifted back into place.
    for (i, &b) in ids.iter().enumerate() {
        order[start[b]] = i;
        start[b] += 1;
    }
    for k in (1..=nb).rev() {
        start[k] = start[k - 1];
    }
    start[0] = 0;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_bits_tells_every_element_and_the_sign_of_zero() {
        let a: Vec<f64> = (0..19).map(|i| i as f64 * 0.1).collect();
        assert!(same_bits(&a, &a.clone()));
        assert!(!same_bits(&a, &a[..18]));
        // One differing element anywhere: in a chunk of 8, in the tail.
        for at in [0, 7, 8, 15, 16, 18] {
            let mut b = a.clone();
            b[at] = f64::from_bits(b[at].to_bits() ^ 1);
            assert!(!same_bits(&a, &b), "element {at}");
        }
        // −0 is not +0 (1/x tells them apart); a NaN equals its own bits.
        assert!(!same_bits(&[0.0], &[-0.0]));
        assert!(same_bits(&[f64::NAN], &[f64::NAN]));
        assert!(same_bits(&[], &[]));
    }

    /// A solve through `cache` on (`parts`, `vectors`) that succeeds:
    /// whether it was kept, and its stamp.
    fn run<const N: usize>(cache: &mut BlockCache, stamps: &mut u64, also: bool, parts: [&[f64]; N], vectors: bool) -> (bool, u64) {
        let kept = cache.keep(also, parts, vectors);
        if !kept {
            cache.solved(vectors);
        }
        cache.stamp_after(true, stamps);
        assert_eq!(cache.kept(), kept);
        (kept, cache.stamp())
    }

    #[test]
    fn a_block_cache_keeps_a_solve_of_the_same_bits_and_stamps_every_new_one() {
        let (a, r) = ([1.0, 2.0, 3.0, 4.0], [0.5, -0.0]);
        let (c, s) = (&mut BlockCache::default(), &mut 0);
        assert_eq!(run(c, s, true, [&a, &r], false), (false, 1));
        assert_eq!(run(c, s, true, [&a, &r], false), (true, 1));
        // Vectors need a solve that had them; after it, values alone keep it.
        assert_eq!(run(c, s, true, [&a, &r], true), (false, 2));
        assert_eq!(run(c, s, true, [&a, &r], false), (true, 2));
        // The kernel's own test, +0 for −0, the same values split into other
        // slices, one slice fewer: each a new solve.
        assert_eq!(run(c, s, false, [&a, &r], false), (false, 3));
        assert_eq!(run(c, s, true, [&a, &[0.5, 0.0]], false), (false, 4));
        assert_eq!(run(c, s, true, [&a[..3], &[4.0, 0.5, 0.0]], false), (false, 5));
        assert_eq!(run(c, s, true, [&a], false), (false, 6));
        assert_eq!(run(c, s, true, [&a], false), (true, 6));
        // Forgotten, then failed: the stamp 0, and nothing kept.
        c.forget();
        assert!(!c.keep(true, [&a], false));
        c.stamp_after(false, s);
        assert_eq!(c.stamp(), 0);
        assert!(!c.keep(true, [&a], false));
    }

    #[test]
    fn components_of_matrices_and_rows() {
        // 6 coordinates: a couples 0–2, c couples 3–4, a row reads 1 and 5;
        // another row reads 3 only.
        let n = 6;
        let mut a = vec![0.0; n * n];
        let mut c = vec![0.0; n * n];
        for i in 0..n {
            a[i * n + i] = 1.0;
        }
        a[2 * n] = 0.5; // (2, 0)
        c[3 * n + 4] = -1.0; // (3, 4)
        let mut r = vec![0.0; 2 * n];
        r[1] = 1.0;
        r[5] = 2.0;
        r[n + 3] = 1.0;
        let mut b = Blocks::new();
        assert_eq!(b.find(n, 2, &[&a, &c], &[&r]), Ok(3));
        assert_eq!(b.coords(0), &[0, 2]);
        assert_eq!(b.coords(1), &[1, 5]);
        assert_eq!(b.coords(2), &[3, 4]);
        assert_eq!(b.rows(0), &[] as &[usize]);
        assert_eq!(b.rows(1), &[0]);
        assert_eq!(b.rows(2), &[1]);
        let mut g = vec![0.0; 4];
        b.gather(0, n, &a, &mut g);
        assert_eq!(g, [1.0, 0.0, 0.5, 1.0]);
        let mut gr = vec![0.0; 2];
        b.gather_rows(1, n, &r, &mut gr);
        assert_eq!(gr, [1.0, 2.0]);
        // New row values with the same pattern: the same blocks (from the
        // memo); a new coupling entry merges two of them.
        r[5] = -7.0;
        assert_eq!(b.find(n, 2, &[&a, &c], &[&r]), Ok(3));
        assert_eq!(b.coords(1), &[1, 5]);
        c[n + 3] = 0.25; // (1, 3)
        assert_eq!(b.find(n, 2, &[&a, &c], &[&r]), Ok(2));
        assert_eq!(b.coords(1), &[1, 3, 4, 5]);
        assert_eq!(b.rows(1), &[0, 1]);
        // A new value where an entry was nonzero already: the same blocks;
        // an entry back to zero splits them again.
        a[0] = 3.0;
        assert_eq!(b.find(n, 2, &[&a, &c], &[&r]), Ok(2));
        assert_eq!(b.coords(1), &[1, 3, 4, 5]);
        c[n + 3] = 0.0;
        assert_eq!(b.find(n, 2, &[&a, &c], &[&r]), Ok(3));
        assert_eq!(b.coords(2), &[3, 4]);
        c[n + 3] = 0.25;
        assert_eq!(b.find(n, 2, &[&a, &c], &[&r]), Ok(2));
        // A row of zeros reads nothing.
        r[n + 3] = 0.0;
        assert_eq!(b.find(n, 2, &[&a, &c], &[&r]), Err(EmptyRow));
        assert_eq!(b.find(n, 2, &[&a, &c], &[&r]), Err(EmptyRow));
    }
}
