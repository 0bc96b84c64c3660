//! The description of a mode, shared by single solves and sweeps: from an
//! eigenvalue s and its eigenvector q, the frequency |Im s|, the damping
//! ratio −Re s/|s|, the kinetic-energy fractions qᴴÃ_ff q / qᴴÃq over the
//! family blocks of Ã (one per family of each component of the
//! [`DofMap`], [`PerFamily`]), the dominant family named through its
//! component ([`FamilyRef`]), and whether the root is an artefact of a
//! damped natural condition ([`artefact_flags`]). A new component (a tower,
//! a hub, more blades) adds its families to the [`DofMap`]; the energies,
//! fractions and dominant family follow from the map with no change here.

use serde::Serialize;

pub use crate::model::dofs::{Family, FamilyRef, MAX_FAMILIES};
use crate::model::DofMap;

/// One value per family of a [`DofMap`], in its order ([`DofMap::families`]),
/// each with the family it belongs to: the kinetic energies or energy
/// fractions of a mode. Inline (at most [`MAX_FAMILIES`]), so that the sweep
/// kernels describe a mode with no heap allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerFamily {
    len: u8,
    of: [FamilyRef; MAX_FAMILIES],
    value: [f64; MAX_FAMILIES],
}

impl PerFamily {
    /// Zero for every family of `dofs`.
    pub fn zeros(dofs: &DofMap) -> PerFamily {
        let mut p = PerFamily { len: 0, of: [FamilyRef::first(Family::Lag); MAX_FAMILIES], value: [0.0; MAX_FAMILIES] };
        // A DofMap holds at most MAX_FAMILIES families.
        for (slot, d) in p.of.iter_mut().zip(dofs.families()) {
            *slot = d.family;
            p.len += 1;
        }
        p
    }

    /// How many families.
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// True with no family.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The values in map order.
    pub fn values(&self) -> &[f64] {
        &self.value[..self.len()]
    }

    /// The families in map order.
    pub fn families(&self) -> &[FamilyRef] {
        &self.of[..self.len()]
    }

    /// Each family with its value, in map order.
    pub fn iter(&self) -> impl Iterator<Item = (FamilyRef, f64)> + '_ {
        self.families().iter().copied().zip(self.values().iter().copied())
    }

    /// The value of family `f`, if it is one of these.
    pub fn get(&self, f: FamilyRef) -> Option<f64> {
        self.iter().find(|(g, _)| *g == f).map(|(_, v)| v)
    }

    /// The family with the largest value (the last of equal ones, as
    /// `Iterator::max_by` picks).
    ///
    /// # Panics
    /// With no family (no [`DofMap`] gives that).
    pub fn dominant(&self) -> FamilyRef {
        let v = self.values();
        let k = (0..v.len()).max_by(|&a, &b| v[a].total_cmp(&v[b])).expect("a PerFamily of no family");
        self.of[k]
    }

    /// The values divided by their sum (all 0 when the sum is not
    /// positive): energies to energy fractions.
    pub fn normalised(&self) -> PerFamily {
        let tot: f64 = self.values().iter().sum();
        let mut p = *self;
        for v in &mut p.value[..self.len()] {
            *v = if tot > 0.0 { *v / tot } else { 0.0 };
        }
        p
    }

    /// The sum over the families of component `c`: its share of a mode's
    /// energy.
    pub fn component(&self, c: u8) -> f64 {
        self.iter().filter(|(f, _)| f.component == c).map(|(_, v)| v).sum()
    }

    /// Lag, flap and torsion, each summed over the components that have
    /// it (the blade of a one-blade map; every blade of a rotor), 0 for a
    /// family none has.
    pub fn blade(&self) -> [f64; 3] {
        Family::BLADE.map(|fam| self.iter().filter(|(f, _)| f.family == fam).fold(0.0, |a, (_, v)| a + v))
    }

    /// The hub coordinates' share (the [`Family::Hub`] components').
    pub fn hub(&self) -> f64 {
        self.iter().filter(|(f, _)| f.family == Family::Hub).fold(0.0, |a, (_, v)| a + v)
    }
}

impl Serialize for PerFamily {
    /// A list of `{component, family, value}`.
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Entry {
            component: u8,
            family: &'static str,
            value: f64,
        }
        ser.collect_seq(self.iter().map(|(f, value)| Entry { component: f.component, family: f.name(), value }))
    }
}

/// True when the n×n matrix with entries `at(i, j)` is symmetric to
/// 1e-13 of its Frobenius norm (the test that selects the symmetric
/// undamped kernel and the Rayleigh polish).
pub fn is_symmetric(n: usize, at: impl Fn(usize, usize) -> f64) -> bool {
    // Exactly symmetric and finite (the usual case: C̃ = C + k s sᵀ) meets
    // any tolerance; the norm is then not needed.
    if (0..n).all(|i| at(i, i).is_finite() && (0..i).all(|j| at(i, j) == at(j, i) && at(i, j).is_finite())) {
        return true;
    }
    // Four running sums (independent additions pipeline), no index
    // division: this runs twice per sweep point.
    let mut s2 = [0.0f64; 4];
    for i in 0..n {
        for j in 0..n {
            s2[j & 3] += at(i, j) * at(i, j);
        }
    }
    let s = (s2[0] + s2[1] + s2[2] + s2[3]).sqrt().max(1e-300);
    (0..n).all(|i| (0..i).all(|j| (at(i, j) - at(j, i)).abs() <= 1e-13 * s))
}

/// True when the root s is real to rounding: |Im s| ≤ 1e-9·max(|s|, 1e-12)
/// (then reported with Im s = 0, one per conjugate pair otherwise).
///
/// The same answer as evaluating that test with |s| = hypot(Re s, Im s),
/// with hypot only where its bounds do not already settle it: with
/// m = max(|Re s|, |Im s|), m ≤ |s| ≤ 2m holds for hypot's result too
/// (m and 2m are doubles on either side of the exact value), and
/// x ↦ 1e-9·max(x, 1e-12) is non-decreasing in floating point, so the test
/// on m passing, or the one on 2m failing, decides it. A complex mode
/// fails on 2m and a real root passes on m; hypot is left for the band
/// between, and for a NaN Im s, which fails both comparisons (`max`
/// passes over a NaN Re s, and the bounds then give hypot's answer too;
/// the unit test covers both).
pub fn is_real(s: faer::c64) -> bool {
    let (a, b) = (s.re.abs(), s.im.abs());
    let m = a.max(b);
    if b <= 1e-9 * m.max(1e-12) {
        return true;
    }
    if b > 1e-9 * (2.0 * m).max(1e-12) {
        return false;
    }
    b <= 1e-9 * s.norm().max(1e-12)
}

/// The eigenvalues s of one reduced undamped eigenvalue μ = ω² (s² = −μ):
/// s = iω for μ > 0 (one per conjugate pair), s = ±√(−μ) for μ < 0, and
/// s = 0 for |μ| ≤ 1e-12·max|μ|, below what the reduction resolves.
pub fn roots_of(mu: f64, mu_max: f64) -> [Option<faer::c64>; 2] {
    use faer::c64;
    if mu.abs() <= 1e-12 * mu_max {
        [Some(c64::new(0.0, 0.0)), None]
    } else if mu > 0.0 {
        [Some(c64::new(0.0, mu.sqrt())), None]
    } else {
        [Some(c64::new(-(-mu).sqrt(), 0.0)), Some(c64::new((-mu).sqrt(), 0.0))]
    }
}

/// A component of an eigenvector: real (undamped modes) or complex.
pub trait Amplitude: Copy {
    /// Re(ā · m · b), one term of the quadratic form aᴴ M b.
    fn quad(self, m: f64, b: Self) -> f64;
    /// Exactly zero (every term of its row of a quadratic form is ±0).
    fn is_zero(self) -> bool;
}

impl Amplitude for f64 {
    fn quad(self, m: f64, b: f64) -> f64 {
        self * m * b
    }
    fn is_zero(self) -> bool {
        self == 0.0
    }
}

impl Amplitude for faer::c64 {
    fn quad(self, m: f64, b: faer::c64) -> f64 {
        (self.conj() * m * b).re
    }
    fn is_zero(self) -> bool {
        self.re == 0.0 && self.im == 0.0
    }
}

/// The kinetic energy of q in each family block of Ã, in the order of
/// `dofs` ([`DofMap::families`]): e_f = Re Σ_{i,j ∈ f} q̄_i Ã_ij q_j,
/// clamped at 0. [`PerFamily::normalised`] gives the energy fractions and
/// [`PerFamily::dominant`] names the largest. `row(i, r)` gives the entries
/// Ã_ij for j in r, in order (a slice of a row-major matrix, so the sum runs
/// without an index check per term).
pub fn block_energies<T: Amplitude, I: Iterator<Item = f64>>(
    dofs: &DofMap,
    q: &[T],
    row: impl Fn(usize, std::ops::Range<usize>) -> I,
) -> PerFamily {
    // The sums start at +0, so the ±0 terms of a row with q_i = 0 (a mode
    // of another uncoupled block, crate::modal::blocks) change nothing:
    // skipping them gives the same bits. The families' sums are independent
    // chains of additions, so their rows are taken in turn (row k of each
    // family, then row k + 1): the CPU overlaps the chains, and each sum
    // still adds its own terms in the same order (the same bits).
    let families = dofs.families();
    let mut e = PerFamily::zeros(dofs);
    let rows = families.iter().map(|d| d.range.len()).max().unwrap_or(0);
    for k in 0..rows {
        for (acc, d) in e.value.iter_mut().zip(families) {
            let r = &d.range;
            let i = r.start + k;
            if i >= r.end || q[i].is_zero() {
                continue;
            }
            let mut sum = *acc;
            for (aij, &qj) in row(i, r.clone()).zip(&q[r.clone()]) {
                sum += q[i].quad(aij, qj);
            }
            *acc = sum;
        }
    }
    for v in &mut e.value[..families.len()] {
        *v = v.max(0.0);
    }
    e
}

/// What a root of Eq. (28) is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// A mode of the blade.
    #[default]
    Blade,
    /// A root that exists only through the velocity terms R2 of damped
    /// natural conditions (see [`artefact_flags`]).
    Artefact,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Blade => "blade",
            Kind::Artefact => "artefact",
        }
    }
}

/// The relative step of R2 for [`artefact_flags`]: R2 → (1 + H)·R2.
pub const ARTEFACT_STEP: f64 = 1e-6;

/// A root is an artefact when Re S is below this (see [`artefact_flags`]).
pub const ARTEFACT_THRESHOLD: f64 = -0.5;

/// Which roots `s` are artefacts of the damped natural conditions, from the
/// roots `perturbed` of the same system with every velocity row scaled
/// R2 → (1 + [`ARTEFACT_STEP`])·R2 and the loads unchanged.
///
/// A velocity row (R1 + sR2)q = 0 makes its multiplier a state (it enters
/// Eq. 7 as R2ᵀλ̇), so each such row adds two finite roots that the
/// continuous blade does not have (docs/verification.md). They exist only
/// through R2 and scale with it: the sensitivity S = d ln s / d ln ε of a
/// root to R2 → εR2 is −1 for the complex pair (s ∝ 1/ε) and −2 for the real
/// root it leaves behind once overdamped, while a blade mode's S is
/// proportional to the reaction of a natural condition the loads already
/// satisfy, and tends to 0 (measured ≥ −0.003 for c = 0.01 … 1e6 and 5 … 40
/// coordinates per series). A root is an artefact when Re S < −1/2; S is a
/// logarithmic derivative, so the test does not depend on the root's size.
/// Here S is taken by a forward difference, each root matched to the
/// nearest perturbed one; s = 0 is never an artefact. For symmetric Ã, B̃, C̃
/// [`crate::modal::damped::polish_and_sensitivity`] gives S in closed form
/// from (q, λ) instead, with no extra solve.
pub fn artefact_flags(s: &[faer::c64], perturbed: &[faer::c64]) -> Vec<bool> {
    s.iter().map(|&si| is_artefact(si, perturbed)).collect()
}

/// The step `modal::solve` perturbs R2 by, R2 → (1 + H)·R2, to tell
/// artefacts from blade modes where Ã, B̃, C̃ are not symmetric: a root
/// that [`stays`] is a blade mode. At [`ARTEFACT_STEP`] (the sweep's
/// kernel) a root solved to 1e-7 (a rotor of stiff blades on a gyroscopic
/// hub) moves by rounding as far as an artefact moves by the step, and
/// equal roots of a rotor's blades lend each other their matches; at 1e-3
/// rounding moves S by 1e-4 and each root is judged by where it goes.
pub const ARTEFACT_CONFIRM_STEP: f64 = 1e-3;

/// Whether root `si` stays put under R2 → (1 + `step`)·R2, as a blade
/// mode does, rather than moving to si/(1 + step) or si/(1 + step)², as an
/// artefact does (S = −1, −2): the perturbed root nearest to its own place
/// is nearer than those nearest to the artefact's two places. Clusters of
/// equal roots (the blades of a rotor) then cannot lend a blade mode's
/// match to an artefact, as nearest-root matching alone can.
///
/// The distances are compared squared (no square roots: a rotor's 200
/// roots take 10⁵ of them), and as norms where a square overflows.
pub fn stays(si: faer::c64, perturbed: &[faer::c64], step: f64) -> bool {
    let k = 1.0 + step;
    let squared = |t: faer::c64| perturbed.iter().map(|p| (*p - t).norm_sqr()).fold(f64::INFINITY, f64::min);
    let (here, there) = (squared(si), squared(si / k).min(squared(si / (k * k))));
    if here.is_finite() && there.is_finite() {
        return here < there;
    }
    let nearest = |t: faer::c64| perturbed.iter().map(|p| (*p - t).norm()).fold(f64::INFINITY, f64::min);
    nearest(si) < nearest(si / k).min(nearest(si / (k * k)))
}

/// [`artefact_flags`] for one root `si` (no allocation).
pub fn is_artefact(si: faer::c64, perturbed: &[faer::c64]) -> bool {
    sensitivity(si, perturbed, ARTEFACT_STEP).is_some_and(|s| s < ARTEFACT_THRESHOLD)
}

/// Re S of root `si` from the roots perturbed by R2 → (1 + `step`)·R2,
/// each root matched to the nearest perturbed one; None for s = 0.
pub fn sensitivity(si: faer::c64, perturbed: &[faer::c64], step: f64) -> Option<f64> {
    let h = (1.0 + step).ln();
    if si.norm() == 0.0 {
        return None;
    }
    let &sp = perturbed.iter().min_by(|a, b| (**a - si).norm().total_cmp(&(**b - si).norm()))?;
    if sp.norm() == 0.0 {
        return None;
    }
    // Re ln(sp/si) = ln|sp/si|: the real part of S.
    Some((sp.norm() / si.norm()).ln() / h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_real_answers_as_the_test_with_hypot() {
        use faer::c64;
        // The test as written before, with hypot every time.
        let plain = |s: c64| s.im.abs() <= 1e-9 * s.re.hypot(s.im).max(1e-12);
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            seed
        };
        let mut cases = vec![];
        // Around the threshold |Im s| = 1e-9 |s| (a few ulps either side),
        // and around the 1e-12 floor, at many magnitudes.
        for e in -330..=300 {
            let re = 10f64.powi(e / 2) * (1.0 + (next() >> 11) as f64 / (1u64 << 53) as f64);
            let edge = 1e-9 * re;
            for k in -4i64..=4 {
                let im = f64::from_bits((edge.to_bits() as i64 + k).max(0) as u64);
                cases.extend([c64::new(re, im), c64::new(-re, -im), c64::new(im, re)]);
            }
            cases.push(c64::new(re, 0.0));
            cases.push(c64::new(0.0, re));
            cases.push(c64::new(re, re * 1e-3));
        }
        for k in -4i64..=4 {
            let im = f64::from_bits((1e-21f64.to_bits() as i64 + k) as u64);
            cases.extend([c64::new(0.0, im), c64::new(1e-13, im), c64::new(f64::NAN, im)]);
        }
        // Random bit patterns: every exponent, NaN and infinities included.
        for _ in 0..20_000 {
            cases.push(c64::new(f64::from_bits(next()), f64::from_bits(next())));
        }
        let specials = [0.0, -0.0, f64::NAN, f64::INFINITY, -f64::INFINITY, f64::MAX, f64::MIN_POSITIVE, 5e-324, 1.0];
        for &re in &specials {
            for &im in &specials {
                cases.push(c64::new(re, im));
            }
        }
        let band = cases.iter().filter(|s| is_real(**s) != plain(**s)).count();
        assert_eq!(band, 0, "is_real differs from the hypot test on {band} of {} roots", cases.len());
        // The band where hypot decides is reached (the cases are not all
        // settled by the bounds).
        let hypot_decides = |s: &c64| {
            let (a, b) = (s.re.abs(), s.im.abs());
            let m = a.max(b);
            let settled = b <= 1e-9 * m.max(1e-12) || b > 1e-9 * (2.0 * m).max(1e-12);
            !settled
        };
        assert!(cases.iter().filter(|s| hypot_decides(s)).count() > 100);
    }

    #[test]
    fn symmetric_means_to_1e_13_of_the_norm_and_finite() {
        let n = 3;
        let base = [4.0, 1.0, -2.0, 1.0, 5.0, 0.5, -2.0, 0.5, 6.0];
        let sym = |m: &[f64]| is_symmetric(n, |i, j| m[i * n + j]);
        assert!(sym(&base));
        // Within the tolerance (‖·‖_F ≈ 8.9): 1e-13 of it passes, 1e-12 fails.
        let mut m = base;
        m[1] += 5e-13;
        assert!(sym(&m));
        m[1] = 1.0 + 1e-11;
        assert!(!sym(&m));
        // A non-finite mirrored pair is not symmetric; a diagonal entry has
        // no pair, and the pairs still compare equal.
        for bad in [f64::INFINITY, f64::NAN] {
            let mut m = base;
            m[2] = bad;
            m[6] = bad;
            assert!(!sym(&m), "{bad} off the diagonal");
            let mut m = base;
            m[4] = bad;
            assert!(sym(&m), "{bad} on the diagonal");
        }
        assert!(is_symmetric(0, |_, _| 0.0));
    }

    #[test]
    fn fractions_and_the_dominant_family_name_their_component() {
        use crate::model::dofs::ComponentKind;
        // Two blades on a diagonal Ã = diag(1, …, 8): blade 1 has q 0..4,
        // blade 2 q 4..8, each lag 1, flap 2, torsion 1 coordinates.
        let blade = |name: &'static str, at: usize| {
            (name, ComponentKind::Blade, Family::BLADE.into_iter().zip([at..at + 1, at + 1..at + 3, at + 3..at + 4]))
        };
        let dofs = DofMap::from_components([blade("blade 1", 0), blade("blade 2", 4)]);
        let n = 8;
        let a: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { (k / n + 1) as f64 } else { 0.0 }).collect();
        let row = |i: usize, r: std::ops::Range<usize>| a[i * n + r.start..i * n + r.end].iter().copied();
        // Energies: q_i² Ã_ii, summed per family.
        let q = [1.0, 0.0, 1.0, 0.0, 0.0, 2.0, 0.0, 1.0];
        let e = block_energies(&dofs, &q, row);
        assert_eq!(e.values(), [1.0, 3.0, 0.0, 0.0, 24.0, 8.0]);
        assert_eq!(e.families()[4], FamilyRef { component: 1, family: Family::Flap, kind: ComponentKind::Blade });
        let f = e.normalised();
        assert!((f.values().iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert_eq!(f.dominant(), FamilyRef { component: 1, family: Family::Flap, kind: ComponentKind::Blade });
        assert_eq!(f.get(FamilyRef { component: 1, family: Family::Torsion, kind: ComponentKind::Blade }), Some(8.0 / 36.0));
        assert!((f.component(0) - 4.0 / 36.0).abs() < 1e-15 && (f.component(1) - 32.0 / 36.0).abs() < 1e-15);
        // Each family summed over the blades (a rotor's lag, flap, torsion).
        assert_eq!(f.blade(), [1.0 / 36.0, 27.0 / 36.0, 8.0 / 36.0]);
        assert_eq!(f.hub(), 0.0);
        // Equal values: the last of them, as `Iterator::max_by` picks.
        let tie = block_energies(&dofs, &[1.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0], row);
        assert_eq!(tie.dominant(), FamilyRef::first(Family::Torsion));
        // No energy at all: every fraction 0.
        assert!(block_energies(&dofs, &[0.0; 8], row).normalised().values().iter().all(|&v| v == 0.0));
    }

    #[test]
    fn energies_are_each_familys_sum_in_order_bit_for_bit() {
        // Families of unequal length (2, 5, 3), exact zeros in q, real and
        // complex amplitudes: each energy equals its own sum taken row by
        // row, left to right, bit for bit, whatever order the families' rows
        // are interleaved in.
        let mut seed = 3u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
        };
        let dofs = DofMap::from_ranges([0..2, 2..7, 7..10]);
        let n = 10;
        for trial in 0..50 {
            let a: Vec<f64> = (0..n * n).map(|_| next()).collect();
            let mut q: Vec<faer::c64> = (0..n).map(|_| faer::c64::new(next(), next())).collect();
            q[trial % n] = faer::c64::new(0.0, 0.0);
            let row = |i: usize, r: std::ops::Range<usize>| a[i * n + r.start..i * n + r.end].iter().copied();
            let want = |qs: &dyn Fn(usize) -> faer::c64, real: bool| -> Vec<f64> {
                dofs.families()
                    .iter()
                    .map(|d| {
                        let r = d.range.clone();
                        let mut acc = 0.0f64;
                        for i in r.clone() {
                            let qi = qs(i);
                            if qi.re == 0.0 && (real || qi.im == 0.0) {
                                continue;
                            }
                            for j in r.clone() {
                                acc += if real { qi.re * a[i * n + j] * qs(j).re } else { (qi.conj() * a[i * n + j] * qs(j)).re };
                            }
                        }
                        acc.max(0.0)
                    })
                    .collect()
            };
            let bits = |e: &[f64]| e.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(block_energies(&dofs, &q, row).values()), bits(&want(&|i| q[i], false)), "complex, trial {trial}");
            let re: Vec<f64> = q.iter().map(|z| z.re).collect();
            assert_eq!(bits(block_energies(&dofs, &re, row).values()), bits(&want(&|i| q[i], true)), "real, trial {trial}");
        }
    }
}
