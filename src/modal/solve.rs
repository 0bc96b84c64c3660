//! Eigen solution of the constrained blade (paper Eq. 28).
//!
//! With X = (q̇, q, λ) the augmented first-order system (Eq. 7) gives the
//! pencil
//!
//! ```text
//! (s E + F) X = 0,   E = | Ã  0  R2ᵀ |     F = | B̃  C̃  R1ᵀ |
//!                        | 0  I  0   |         | −I  0  0  |
//!                        | 0  0  0   |         | R2  R1 0  |
//! ```
//!
//! of order 2N + Nλ, with R3 = R1ᵀ and R4 = R2ᵀ (the linear case, Eq. 25).
//! E is singular, so the pencil has infinite eigenvalues; the finite ones are
//! the blade's modes.
//!
//! Three methods give the same finite spectrum:
//! - [`Method::Pencil`] ([`crate::modal::pencil`]): the whole pencil by faer's real QZ, after a scaling
//!   that makes the blocks O(1) (so that very large or very small spring and
//!   damper rates do not blur finite and infinite eigenvalues), infinite
//!   eigenvalues filtered by |α/β|.
//! - [`Method::NullSpace`] (R2 = 0 only; [`crate::modal::null_space`]): q = Z y with Z an orthonormal basis
//!   of the null space of R1 (from an SVD, which also reveals dependent rows).
//!   Then (s² ZᵀÃZ + s ZᵀB̃Z + ZᵀC̃Z) y = 0: a symmetric-definite problem of
//!   order N − Nλ when B̃ = 0, otherwise its companion form. No infinite
//!   eigenvalues arise, and λ follows from R1ᵀλ = −(s²Ã + sB̃ + C̃)q.
//! - [`Method::Reduced`] (R2 ≠ 0 or B̃ ≠ 0): the structured reduction of
//!   [`crate::modal::damped`] to a real standard eigenproblem of order 2(N − N_g),
//!   split into uncoupled blocks, each eigenvalue polished by a Rayleigh
//!   step. [`Method::Auto`] takes it for damped problems and falls back to
//!   the pencil where it declines (a vanishingly weak damper) or leaves a
//!   residual above 1e-10.
//!
//! Every reported pair is checked on the unscaled pencil by the relative
//! residual ‖(sE+F)X‖ / ((|s|‖E‖ + ‖F‖)‖X‖).

use super::common::{fro, scaled_rows, Raw};
use super::error::DampedError;
pub use super::error::EigenError;
use super::null_space::{fast_undamped, named_mass_error, null_space};
pub use super::pencil::pencil_eigenvalues;
use super::pencil::{pencil, singular_family};
use crate::constraints::assemble::System;
use crate::modal::describe::{self, block_energies};
pub use crate::modal::describe::{Family, FamilyRef, Kind, PerFamily};
use crate::modal::SolveWarning;
use crate::model::DofMap;
use faer::{c64, Mat};
use serde::Serialize;

/// How to solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Null-space reduction when R2 = 0 and B̃ = 0; otherwise the damped
    /// reduction, falling back to the full pencil where the reduction does
    /// not apply or leaves a residual above 1e-10.
    #[default]
    Auto,
    /// The full pencil of Eq. (28) by QZ.
    Pencil,
    /// Null-space reduction (requires R2 = 0).
    NullSpace,
    /// The damped reduction of [`crate::modal::damped`]: a standard eigenproblem
    /// of order 2(N − N_g), N_g the rows with R2 = 0.
    Reduced,
}

impl Method {
    /// Every method, in the order listed to users.
    pub const ALL: [Method; 4] = [Method::Auto, Method::Pencil, Method::NullSpace, Method::Reduced];

    /// The method named `name` ([`Method::name`], with `_` accepted for
    /// `-`: `null_space`).
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name.replace('_', "-"))
    }

    /// The name used on the command line and in JSON output.
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Pencil => "pencil",
            Method::NullSpace => "null-space",
            Method::Reduced => "reduced",
        }
    }

    /// What the method does, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            Method::Auto => "the automatic choice",
            Method::Pencil => "QZ on the full pencil of Eq. (28)",
            Method::NullSpace => "the null-space reduction (R2 = 0)",
            Method::Reduced => "the damped reduction to a standard eigenproblem",
        }
    }
}

/// Largest residual accepted from the damped reduction under
/// [`Method::Auto`] before the full pencil is used instead.
const REDUCED_RESIDUAL_MAX: f64 = 1e-10;

/// Options of [`solve`].
#[derive(Debug, Clone, Copy)]
pub struct Options {
    pub method: Method,
    /// Rank tolerance for dependent condition rows, relative to the largest
    /// singular value of the scaled [R1 R2].
    pub rank_tol: f64,
    /// Residual above which a mode is flagged.
    pub residual_warn: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options { method: Method::Auto, rank_tol: 1e-10, residual_warn: 1e-8 }
    }
}

/// One mode: an eigenvalue with Im ≥ 0 (one per conjugate pair) or a real
/// eigenvalue.
#[derive(Debug, Clone, Serialize)]
pub struct Mode {
    /// s = Re + i·Im (1/s).
    pub eigenvalue: [f64; 2],
    /// |Im s| (rad/s); 0 for a real eigenvalue.
    pub frequency_rad_s: f64,
    pub frequency_hz: f64,
    /// frequency / Ω; `None` when Ω = 0.
    pub per_rev: Option<f64>,
    /// −Re s / |s| (1 for a real negative eigenvalue, 0 for s = 0).
    pub damping_ratio: f64,
    /// Kinetic-energy fractions per family of each component, in the
    /// order of the solve's [`DofMap`] (sum 1); [`Mode::blade_fractions`]
    /// gives a one-blade map's lag, flap and torsion.
    pub fractions: PerFamily,
    /// The family with the largest fraction, through its component.
    pub dominant: FamilyRef,
    /// Relative residual on the unscaled pencil.
    pub residual: f64,
    /// A blade mode, or an artefact of a damped natural condition.
    pub kind: Kind,
    /// Re s ≤ 1e-9 |s|: false for a divergence (real s > 0) or flutter
    /// (a growing oscillation).
    pub stable: bool,
    /// A zero root in the coordinates nothing restrains ([`is_mechanism`]):
    /// a free rigid motion (an unrestrained joint at rest, a free root),
    /// exactly 0 rad/s, not an unresolved small root.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub mechanism: bool,
    /// q of the eigenvector, normalised to unit largest component.
    #[serde(skip)]
    pub q: Vec<c64>,
    /// Lagrange multipliers λ (the constraint reactions), same scaling.
    #[serde(skip)]
    pub lambda: Vec<c64>,
}

impl Mode {
    /// Lag, flap and torsion fractions of the blade of a one-blade map (of
    /// every blade of a rotor together).
    pub fn blade_fractions(&self) -> [f64; 3] {
        self.fractions.blade()
    }

    /// The axial family's fraction of the first component, when its map
    /// has one (a blade that stretches).
    pub fn axial_fraction(&self) -> Option<f64> {
        self.fractions.get(FamilyRef::first(Family::Axial))
    }
}

/// All modes of one solve, sorted by frequency.
#[derive(Debug, Clone)]
pub struct Solution {
    pub modes: Vec<Mode>,
    /// Finite eigenvalues found (counting both of a pair).
    pub n_finite: usize,
    pub method: Method,
    /// What the solve warns of ([`SolveWarning`]).
    pub warnings: Vec<SolveWarning>,
}

/// Solve the constrained eigenproblem of `sys`; `dofs` gives the q ranges of
/// every family of every component for the energy fractions.
pub fn solve(sys: &System, dofs: &DofMap, opts: &Options) -> Result<Solution, EigenError> {
    let mut warnings = Vec::new();
    // Stiff springs kept out of C̃ are split off by the undamped kernel
    // only; every other path gets them back in C̃, with what that costs.
    let folded;
    let sys = if sys.stiff.is_empty() || (opts.method == Method::Auto && undamped_problem(sys)) {
        sys
    } else {
        folded = sys.folded();
        warnings.push(folded_warning(sys, &folded));
        &folded
    };
    for m in [&sys.a, &sys.b, &sys.c, &sys.r1, &sys.r2] {
        if !m.is_all_finite() {
            return Err(EigenError::NonFinite);
        }
    }
    let r2_zero = sys.r2_is_zero();
    let undamped = undamped_problem(sys);
    let method = match opts.method {
        Method::Auto if undamped => Method::NullSpace,
        Method::NullSpace if !r2_zero => return Err(EigenError::NeedsR2Zero),
        m => m,
    };
    check_rank(sys, opts)?;
    let norms = PencilNorms::of(sys);
    let symmetric = is_symmetric(&sys.a) && is_symmetric(&sys.b) && is_symmetric(&sys.c);
    let full_pencil = || {
        pencil(sys).map_err(|e| match e {
            EigenError::SingularPencil { sigma_min, .. } => EigenError::SingularPencil { sigma_min, family: singular_family(sys, dofs) },
            e => e,
        })
    };
    // Per raw root, the scale the undamped kernel resolved it against
    // (its block's, or the soft modes' with stiff springs split off).
    let mut kernel_scale: Option<Vec<f64>> = None;
    // The damped reduction's workspace, kept for the artefact test's second
    // solve.
    let mut reduction: Option<Reduction> = None;
    // The damped reduction's roots come normalised, with the residual that
    // accepted them: each kept mode's own ([`describe_normalised`]).
    let mut residuals: Option<Vec<f64>> = None;
    let (raw, method) = match method {
        Method::NullSpace if opts.method == Method::Auto && undamped => match fast_undamped(sys) {
            Ok((raw, scales)) => {
                kernel_scale = Some(scales);
                (raw, Method::NullSpace)
            }
            // The kernel factors Ã itself; a coordinate with no inertia that
            // the rows determine (a rotor's free teeter) leaves Ã singular
            // and ZᵀÃZ definite: the reduction of Z's basis solves it.
            Err(EigenError::MassNotDefinite) => (null_space(sys).map_err(|e| named_mass_error(sys, dofs, e))?, Method::NullSpace),
            Err(e) => return Err(named_mass_error(sys, dofs, e)),
        },
        Method::NullSpace => (null_space(sys).map_err(|e| named_mass_error(sys, dofs, e))?, Method::NullSpace),
        Method::Auto => match reduced(sys, symmetric) {
            Ok((raw, red)) => match accepted(sys, &norms, &raw) {
                Some(r) => {
                    (reduction, residuals) = (Some(red), Some(r));
                    (raw, Method::Reduced)
                }
                None => (full_pencil()?, Method::Pencil),
            },
            _ => (full_pencil()?, Method::Pencil),
        },
        Method::Reduced => {
            let (raw, red) = reduced(sys, symmetric).map_err(EigenError::from_damped)?;
            (reduction, residuals) = (Some(red), Some(residuals_of(sys, &norms, &raw)));
            (raw, Method::Reduced)
        }
        _ => (full_pencil()?, Method::Pencil),
    };
    let n_finite = raw.len();
    // Roots that exist only through velocity rows (R2 ≠ 0): artefacts.
    let artefact = if r2_zero {
        vec![false; raw.len()]
    } else if symmetric {
        // Closed form from (q, λ), as the sweep's damped kernel does.
        let rm = sys.row_major();
        raw.iter()
            .map(|(s, q, l)| {
                let l = &l[..sys.n_lambda().min(l.len())];
                crate::modal::damped::polish_and_sensitivity(&rm.view(), *s, q, l).1.re < describe::ARTEFACT_THRESHOLD
            })
            .collect()
    } else {
        let roots: Vec<c64> = raw.iter().map(|r| r.0).collect();
        // R2 → (1 + 1e-3)·R2, each root judged by where it goes
        // (`describe::stays`): at 1e-6 a root solved to 1e-7 moves by
        // rounding as far as by the step, and nearest-root matching in a
        // cluster of equal roots (a rotor's blades) pairs a root with
        // another's image.
        let wide = match reduction.as_mut() {
            Some(red) if method == Method::Reduced => red.perturbed(describe::ARTEFACT_CONFIRM_STEP)?,
            _ => perturbed_roots(sys, method, describe::ARTEFACT_CONFIRM_STEP)?,
        };
        roots.iter().map(|&s| s.norm() > 0.0 && !describe::stays(s, &wide, describe::ARTEFACT_CONFIRM_STEP)).collect()
    };
    let per_root = kernel_scale.is_some();
    let scales = kernel_scale.unwrap_or_else(|| vec![0.0; raw.len()]);
    let (mut modes, scales): (Vec<Mode>, Vec<f64>) = raw
        .into_iter()
        .enumerate()
        .zip(artefact)
        .zip(scales)
        .filter(|(((_, (s, _, _)), _), _)| s.im >= -1e-9 * s.norm().max(1e-300))
        .filter_map(|(((i, (s, q, l)), artefact), scale)| {
            // Keep one of each conjugate pair: real ones and those with Im > 0.
            let is_real = describe::is_real(s);
            if !is_real && s.im < 0.0 {
                return None;
            }
            let root = s;
            let s = if is_real { c64::new(s.re, 0.0) } else { s };
            let mut m = match &residuals {
                // (A real root's imaginary rounding set to 0 changes s, and
                // its residual is taken again at the s it is given.)
                Some(r) => {
                    let residual = if s == root { r[i] } else { residual_with(sys, &norms, s, &q, &l) };
                    describe_normalised(sys, dofs, s, q, l, residual)
                }
                None => describe(sys, dofs, &norms, s, q, l),
            };
            if artefact {
                m.kind = Kind::Artefact;
            }
            Some((m, scale))
        })
        .unzip();
    // Eigenvalues far below the largest blade root are not resolved: the
    // undamped paths snap |s|² ≤ 1e-12 max|s|² to 0, and the damped and
    // pencil paths leave rounding there (+4.4e-8 for the zero root of a
    // free damped root hinge, which would read as a divergence). Those are
    // read as s = 0 on every path, and judged alike below.
    let s_abs = |m: &Mode| m.eigenvalue[0].hypot(m.eigenvalue[1]);
    // Judged against the scale the undamped kernel resolved each root
    // against (its uncoupled block's, the soft modes' when stiff springs
    // were split off); otherwise against the largest root of the mode's
    // own uncoupled block (the damped kernel solves each block on its own,
    // so a block of soft modes keeps its digits beside a block of stiff
    // ones: a twisted blade with placeholder torsion 1e7 rad/s up).
    let resolutions: Vec<f64> = if per_root {
        scales.iter().map(|k| 1e-6 * k.sqrt()).collect()
    } else {
        block_maxima(&modes, sys.n(), |m| if m.kind == Kind::Blade { s_abs(m) } else { 0.0 }).into_iter().map(|x| 1e-6 * x).collect()
    };
    let resolution = resolutions.iter().copied().fold(0.0, f64::max);
    for (m, &res) in modes.iter_mut().zip(&resolutions) {
        if m.kind == Kind::Blade && s_abs(m) > 0.0 && s_abs(m) <= res {
            *m = describe(sys, dofs, &norms, c64::new(0.0, 0.0), std::mem::take(&mut m.q), std::mem::take(&mut m.lambda));
        }
        // A real part is not resolved below 1e-9 of the largest root it was
        // solved beside (1e-3 of the resolution): an undamped mode of a
        // damped tower reads Re s = +7.8e-6 at 2630 rad/s, beside roots of
        // 1.7e4 rad/s, and is not a flutter. Only a real part above that
        // (and above 1e-9 |s|) is an instability.
        if m.stable || m.eigenvalue[0] <= 1e-3 * res || m.eigenvalue[0] <= real_part_resolution(sys, m) {
            m.stable = true;
        }
    }
    one_mode_per_rigid_motion(&mut modes);
    // By frequency, then Re s, ties kept in order (a stable sort of the
    // indices, not of the modes: no buffer of half the modes to allocate).
    let mut order: Vec<usize> = (0..modes.len()).collect();
    order.sort_by(|&a, &b| {
        let (a, b) = (&modes[a], &modes[b]);
        a.frequency_rad_s.total_cmp(&b.frequency_rad_s).then(a.eigenvalue[0].total_cmp(&b.eigenvalue[0]))
    });
    // modes[i] ← modes[order[i]] in place: an earlier slot's mode has
    // been swapped on to where the chain of `order` leads.
    for i in 0..order.len() {
        let mut j = order[i];
        while j < i {
            j = order[j];
        }
        modes.swap(i, j);
    }
    for m in &modes {
        if m.residual > opts.residual_warn {
            warnings.push(SolveWarning::Residual { frequency_rad_s: m.frequency_rad_s, residual: m.residual });
        }
    }
    let unstable: Vec<[f64; 2]> = modes.iter().filter(|m| !m.stable && m.kind == Kind::Blade).map(|m| m.eigenvalue).collect();
    if !unstable.is_empty() {
        warnings.push(SolveWarning::Unstable { eigenvalues: unstable });
    }
    // Roots read as 0 (the graded solve may keep modes below the standard
    // resolution, resolved): a mechanism, or a nearly free motion that
    // must not pass for a free one.
    let free = free_coordinates(sys);
    for m in modes.iter_mut().filter(|m| s_abs(m) == 0.0) {
        m.mechanism = is_mechanism(sys, &free, &m.q);
    }
    let mechanisms: Vec<usize> = modes.iter().enumerate().filter(|(_, m)| m.mechanism).map(|(i, _)| i + 1).collect();
    if !mechanisms.is_empty() {
        warnings.push(SolveWarning::Mechanisms { modes: mechanisms });
    }
    let tiny = modes.iter().filter(|m| s_abs(m) <= resolution && s_abs(m) == 0.0 && !m.mechanism).count();
    if tiny > 0 {
        warnings.push(SolveWarning::BelowResolution { count: tiny, resolution, pencil_may_resolve: method != Method::Pencil });
    }
    Ok(Solution { modes, n_finite, method, warnings })
}

/// A motion free of stiffness and damping is one mode, s = 0, on every
/// path. The undamped kernel gives its μ = 0 once; the damped reduction
/// and the pencil give its double root s = 0 twice, a Jordan pair whose two
/// eigenvectors are the same motion, and rounding decides whether they
/// come as two real roots (both kept) or as ±iε (one kept). Of the blade
/// modes read as s = 0, each whose q lies in the span of those kept before
/// it (to 1e-6 of its norm, Gram–Schmidt) is dropped: two free motions
/// stay two modes.
fn one_mode_per_rigid_motion(modes: &mut Vec<Mode>) {
    let zero = |m: &Mode| m.kind == Kind::Blade && m.eigenvalue == [0.0, 0.0];
    if modes.iter().filter(|m| zero(m)).count() < 2 {
        return;
    }
    let mut basis: Vec<Vec<c64>> = Vec::new();
    modes.retain(|m| {
        if !zero(m) {
            return true;
        }
        let norm = m.q.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        let mut r = m.q.clone();
        for b in &basis {
            let dot: c64 = b.iter().zip(&r).map(|(x, y)| x.conj() * y).sum();
            r.iter_mut().zip(b).for_each(|(y, x)| *y -= dot * x);
        }
        let rest = r.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        if rest.is_nan() || rest <= 1e-6 * norm {
            return false;
        }
        r.iter_mut().for_each(|v| *v /= rest);
        basis.push(r);
        true
    });
}

/// For each mode, the largest `value` over the modes of its uncoupled
/// block: modes whose eigenvectors share a nonzero coordinate are joined
/// (union–find over the coordinates), which for exactly decoupled blocks
/// ([`crate::modal::blocks`]) groups each block's modes and for a coupled
/// system puts all in one.
fn block_maxima(modes: &[Mode], n: usize, value: impl Fn(&Mode) -> f64) -> Vec<f64> {
    use crate::modal::blocks::{find as root, union};
    let mut parent: Vec<usize> = (0..n).collect();
    let first: Vec<Option<usize>> = modes.iter().map(|m| m.q.iter().position(|z| z.re != 0.0 || z.im != 0.0)).collect();
    for (m, f) in modes.iter().zip(&first) {
        let Some(f) = *f else { continue };
        for (k, z) in m.q.iter().enumerate().skip(f + 1) {
            if z.re != 0.0 || z.im != 0.0 {
                union(&mut parent, f, k);
            }
        }
    }
    let mut best = vec![0.0f64; n];
    let comps: Vec<Option<usize>> = first.iter().map(|f| f.map(|f| root(&mut parent, f))).collect();
    for (m, c) in modes.iter().zip(&comps) {
        if let Some(c) = *c {
            best[c] = best[c].max(value(m));
        }
    }
    let global = best.iter().copied().fold(0.0, f64::max);
    comps.iter().map(|c| c.map_or(global, |c| best[c])).collect()
}

/// The coordinates that nothing restrains: their row of C̃ is exactly zero,
/// no condition row and no stiff spring touches them. A unit motion of one
/// is an exact zero root (Eq. 28 with s = 0): the ramp of a joint with no
/// spring at rest, the root slope of a free root at rest.
pub fn free_coordinates(sys: &System) -> Vec<usize> {
    let n = sys.n();
    // At s = 0 the velocity terms vanish (B̃ s q, R2 s q): a damper does not
    // restrain a constant displacement, so only C̃, R1 and stiff springs
    // count.
    (0..n)
        .filter(|&k| {
            (0..n).all(|j| sys.c[(k, j)] == 0.0)
                && (0..sys.n_lambda()).all(|i| sys.r1[(i, k)] == 0.0)
                && sys.stiff.iter().all(|sp| sp.s[k] == 0.0)
        })
        .collect()
}

/// True when the zero root with vector `q` is a mechanism: all but 1e-8 of
/// its kinetic energy qᴴÃq lies in [`free_coordinates`] (`free`), so it is
/// the exact zero root of those coordinates, not an unresolved small one.
pub fn is_mechanism(sys: &System, free: &[usize], q: &[c64]) -> bool {
    if free.is_empty() || q.len() < sys.n() {
        return false;
    }
    let n = sys.n();
    let energy = |idx: &dyn Fn(usize) -> bool| -> f64 {
        let mut e = 0.0;
        for i in (0..n).filter(|&i| idx(i)) {
            for j in (0..n).filter(|&j| idx(j)) {
                e += (q[i].conj() * q[j] * sys.a[(i, j)]).re;
            }
        }
        e
    };
    let total = energy(&|_| true);
    total > 0.0 && energy(&|i| free.contains(&i)) >= (1.0 - 1e-8) * total
}

fn is_symmetric(m: &Mat<f64>) -> bool {
    describe::is_symmetric(m.nrows(), |i, j| m[(i, j)])
}

/// R2 = 0, B̃ = 0 and Ã, C̃ symmetric: the undamped kernel's problem.
fn undamped_problem(sys: &System) -> bool {
    sys.r2_is_zero() && fro(&sys.b) == 0.0 && is_symmetric(&sys.a) && is_symmetric(&sys.c)
}

/// What folding stiff springs back into C̃ costs: the eigenvalues s² of
/// the folded system carry absolute errors of about 1e3·u·max C̃ᵢᵢ/Ãᵢᵢ
/// (the bound measured for these kernels, docs/verification.md).
fn folded_warning(sys: &System, folded: &System) -> SolveWarning {
    let n = sys.n();
    let scale = (0..n).filter(|&i| folded.a[(i, i)] > 0.0).map(|i| folded.c[(i, i)] / folded.a[(i, i)]).fold(0.0f64, f64::max);
    let bound = 1e3 * f64::EPSILON / 2.0 * n as f64 * scale;
    SolveWarning::StiffSprings { springs: sys.stiff.iter().map(|sp| (sp.condition + 1, sp.k)).collect(), bound }
}

/// The damped reduction's workspace and the row-major system it solved.
struct Reduction {
    ws: crate::modal::damped::DampedWorkspace,
    rm: crate::constraints::assemble::RowMajor,
}

impl Reduction {
    /// The roots with every velocity row scaled R2 → (1 + `step`)·R2, as
    /// [`perturbed_roots`] gives them by the reduction: on the same
    /// workspace, so that a block without velocity rows, whose inputs stay
    /// the same bits, keeps its solve (the roots a fresh solve gives).
    fn perturbed(&mut self, step: f64) -> Result<Vec<c64>, EigenError> {
        let step = 1.0 + step;
        let nl = self.rm.n_lambda;
        self.rm.r2[..nl * self.rm.n].iter_mut().for_each(|v| *v *= step);
        let (re, im) = self.ws.solve(&self.rm.view(), false).map_err(EigenError::from_damped)?;
        Ok(re.iter().zip(im).map(|(&r, &i)| c64::new(r, i)).collect())
    }
}

/// Each root's residual ([`residual_with`]). A root that is the exact
/// conjugate of the one before it (s, q and λ conjugated bit for bit, as
/// the reduction gives a pair) has its partner's residual to the bit, and
/// is not taken again.
fn residuals_of(sys: &System, norms: &PencilNorms, raw: &Raw) -> Vec<f64> {
    let conj = |a: &[c64], b: &[c64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.re == y.re && x.im == -y.im);
    let mut out: Vec<f64> = Vec::with_capacity(raw.len());
    for (i, (s, q, l)) in raw.iter().enumerate() {
        let partner = i.checked_sub(1).map(|p| &raw[p]);
        let res = match partner {
            Some((sp, qp, lp)) if s.re == sp.re && s.im == -sp.im && s.im != 0.0 && conj(q, qp) && conj(l, lp) => out[i - 1],
            _ => residual_with(sys, norms, *s, q, l),
        };
        out.push(res);
    }
    out
}

/// The damped reduction's roots are accepted when every residual is at
/// most [`REDUCED_RESIDUAL_MAX`]; then their residuals.
fn accepted(sys: &System, norms: &PencilNorms, raw: &Raw) -> Option<Vec<f64>> {
    let r = residuals_of(sys, norms, raw);
    r.iter().all(|&v| v <= REDUCED_RESIDUAL_MAX).then_some(r)
}

/// The damped reduction of [`crate::modal::damped`], with q and λ of every
/// eigenvalue, each pair normalised as [`describe`] normalises it, and
/// its workspace for a second solve; `symmetric`: Ã, B̃ and C̃ are, and
/// each root is polished ([`crate::modal::damped::rayleigh_polish`]).
fn reduced(sys: &System, symmetric: bool) -> Result<(Raw, Reduction), DampedError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let mut ws = crate::modal::damped::DampedWorkspace::new(n);
    let rm = sys.row_major();
    let (re, im) = ws.solve(&rm.view(), true)?;
    let (re, im) = (re.to_vec(), im.to_vec());
    let s: Vec<c64> = re.iter().zip(&im).map(|(&r, &i)| c64::new(r, i)).collect();
    let mut out = Vec::with_capacity(s.len());
    for (k, &sk) in s.iter().enumerate() {
        let mut q = vec![c64::new(0.0, 0.0); n];
        let mut l = vec![c64::new(0.0, 0.0); nl];
        ws.vector(k, &mut q, &mut l);
        let sk = if symmetric { crate::modal::damped::rayleigh_polish(&rm.view(), sk, &q, &l) } else { sk };
        normalise(&mut q, &mut l);
        out.push((sk, q, l));
    }
    Ok((out, Reduction { ws, rm }))
}

/// Rank-revealing check of the scaled [R1 R2] (SVD). Rows that share no
/// column are independent blocks of it (G Gᵀ is block-diagonal), so its
/// singular values and left singular vectors are their blocks': each
/// group of rows joined through their columns is decomposed on its own
/// (a row alone: its norm), against the largest singular value of all. A
/// rotor's rows in multiblade coordinates fall into one group per blade
/// harmonic and condition, where the whole SVD took a tenth of a point.
fn check_rank(sys: &System, opts: &Options) -> Result<(), EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    if nl == 0 {
        return Ok(());
    }
    let (r1, r2, _, _) = scaled_rows(sys);
    let at = |i: usize, j: usize| if j < n { r1[(i, j)] } else { r2[(i, j - n)] };
    // Union–find of the rows over the columns they share.
    use crate::modal::blocks::{find as root, union};
    let mut parent: Vec<usize> = (0..nl).collect();
    for j in 0..2 * n {
        let mut first = None;
        for i in (0..nl).filter(|&i| at(i, j) != 0.0) {
            match first {
                None => first = Some(i),
                Some(f) => union(&mut parent, f, i),
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of = vec![usize::MAX; nl];
    for i in 0..nl {
        let r = root(&mut parent, i);
        if group_of[r] == usize::MAX {
            group_of[r] = groups.len();
            groups.push(Vec::new());
        }
        groups[group_of[r]].push(i);
    }
    // Each group's singular values with their left singular vectors over
    // the group's rows.
    let mut values: Vec<(f64, Vec<(usize, f64)>)> = Vec::with_capacity(nl);
    for rows in &groups {
        if let [i] = rows[..] {
            let norm = (0..2 * n).map(|j| at(i, j).powi(2)).sum::<f64>().sqrt();
            values.push((norm, vec![(i, 1.0)]));
            continue;
        }
        let cols: Vec<usize> = (0..2 * n).filter(|&j| rows.iter().any(|&i| at(i, j) != 0.0)).collect();
        // At least as wide as tall, so that there is one singular value per row.
        let g = Mat::from_fn(rows.len(), cols.len().max(rows.len()), |a, b| cols.get(b).map_or(0.0, |&j| at(rows[a], j)));
        let svd = g.svd().map_err(|_| EigenError::NoConvergence)?;
        let (sv, u) = (svd.S().column_vector(), svd.U());
        for k in 0..rows.len() {
            values.push((sv[k], rows.iter().enumerate().map(|(a, &i)| (i, u[(a, k)])).collect()));
        }
    }
    let smax = values.iter().map(|v| v.0).fold(0.0, f64::max);
    let rank = values.iter().filter(|v| v.0 > opts.rank_tol * smax.max(1e-300)).count();
    if rank < nl {
        // Rows involved in the dependency: the left singular vectors of the
        // vanishing singular values.
        let mut dependent: Vec<usize> = values
            .iter()
            .filter(|v| v.0 <= opts.rank_tol * smax)
            .flat_map(|v| v.1.iter().filter(|(_, u)| u.abs() > 1e-6).map(|(i, _)| *i))
            .collect();
        dependent.sort_unstable();
        dependent.dedup();
        return Err(EigenError::DependentRows { rank, rows: nl, dependent });
    }
    Ok(())
}

/// Mode `m` described again over `dofs` after its q and λ were mapped
/// into other coordinates of the same pencil (an orthogonal change of
/// variables, as a rotor's multiblade coordinates): q normalised as
/// [`solve`] normalises it, the kinetic-energy fractions from `sys`'s Ã
/// and the dominant family taken again; the eigenvalue, residual, kind
/// and flags stay.
pub(crate) fn redescribe(sys: &System, dofs: &DofMap, m: &mut Mode) {
    normalise(&mut m.q, &mut m.lambda);
    m.fractions = block_energies(dofs, &m.q, |i, r| r.map(move |j| sys.a[(i, j)])).normalised();
    m.dominant = m.fractions.dominant();
}

/// Largest |q_i| = 1, real there; λ by the same factor.
fn normalise(q: &mut [c64], l: &mut [c64]) {
    // The first largest |q_i| (hypot), taken only where |q_i|² can exceed
    // the largest so far: |q_i|² is within 2ε of hypot's square, so the
    // margin never skips a larger one, and the choice is hypot's (squares
    // near underflow, which lose that precision, are not used).
    let (mut imax, mut qmax, mut bound) = (0, 0.0, 0.0);
    for (i, v) in q.iter().enumerate() {
        if v.norm_sqr() >= bound {
            let h = v.norm();
            if h > qmax {
                let b = h * h * (1.0 - 1e-12);
                (imax, qmax, bound) = (i, h, if b > 1e-290 { b } else { 0.0 });
            }
        }
    }
    if qmax > 0.0 {
        let ph = q[imax].conj() / (qmax * qmax);
        q.iter_mut().for_each(|v| *v *= ph);
        l.iter_mut().for_each(|v| *v *= ph);
    }
}

/// Residual, fractions and labels of one eigenpair.
fn describe(sys: &System, dofs: &DofMap, norms: &PencilNorms, s: c64, mut q: Vec<c64>, mut l: Vec<c64>) -> Mode {
    normalise(&mut q, &mut l);
    let residual = residual_with(sys, norms, s, &q, &l);
    describe_normalised(sys, dofs, s, q, l, residual)
}

/// [`describe`] of a pair already normalised, its residual given.
fn describe_normalised(sys: &System, dofs: &DofMap, s: c64, q: Vec<c64>, l: Vec<c64>, residual: f64) -> Mode {
    // Kinetic-energy fractions from the diagonal family blocks of Ã.
    let fractions = block_energies(dofs, &q, |i, r| r.map(move |j| sys.a[(i, j)])).normalised();
    let dominant = fractions.dominant();
    let freq = s.im.abs();
    Mode {
        eigenvalue: [s.re, s.im],
        frequency_rad_s: freq,
        frequency_hz: freq / (2.0 * std::f64::consts::PI),
        per_rev: if sys.omega > 0.0 { Some(freq / sys.omega) } else { None },
        damping_ratio: if s.norm() > 0.0 { -s.re / s.norm() + 0.0 } else { 0.0 },
        fractions,
        dominant,
        residual,
        kind: Kind::Blade,
        mechanism: false,
        stable: s.re <= 1e-9 * s.norm(),
        q,
        lambda: l,
    }
}

/// The roots of `sys` with every velocity row scaled R2 → (1 + h)R2, by
/// `method` (eigenvalues only), for [`describe::artefact_flags`].
fn perturbed_roots(sys: &System, method: Method, step: f64) -> Result<Vec<c64>, EigenError> {
    let mut p = sys.clone();
    let step = 1.0 + step;
    for i in 0..p.r2.nrows() {
        for j in 0..p.r2.ncols() {
            p.r2[(i, j)] *= step;
        }
    }
    match method {
        Method::Reduced => {
            let mut ws = crate::modal::damped::DampedWorkspace::new(p.n());
            let rm = p.row_major();
            let (re, im) = ws.solve(&rm.view(), false).map_err(EigenError::from_damped)?;
            Ok(re.iter().zip(im).map(|(&r, &i)| c64::new(r, i)).collect())
        }
        // (The pencil path's own QZ, so that its roots are those of the
        // unperturbed solve's arithmetic.)
        _ => Ok(pencil(&p)?.into_iter().map(|r| r.0).collect()),
    }
}

/// ‖(sE+F)X‖ / ((|s|‖E‖ + ‖F‖)‖X‖) on the unscaled pencil of Eq. (28),
/// X = (s q, q, λ).
pub fn residual(sys: &System, s: c64, q: &[c64], l: &[c64]) -> f64 {
    residual_with(sys, &PencilNorms::of(sys), s, q, l)
}

/// The Frobenius norms of Ã, B̃, C̃, R1 and R2 that [`residual`] divides
/// by, and where the matrices are nonzero: taken once per system, not
/// once per mode (a rotor's 216 roots would each take them again).
#[derive(Debug, Clone)]
pub(crate) struct PencilNorms {
    a: f64,
    b: f64,
    c: f64,
    r1: f64,
    r2: f64,
    /// For each column j, the rows i where Ã, B̃ or C̃ is nonzero.
    col_rows: Vec<Vec<u32>>,
    /// For each row k of R1 and R2, the columns where either is nonzero.
    row_cols: Vec<Vec<u32>>,
}

impl PencilNorms {
    pub(crate) fn of(sys: &System) -> PencilNorms {
        let (n, nl) = (sys.n(), sys.n_lambda());
        let col_rows = (0..n)
            .map(|j| {
                let (ca, cb, cc) = (sys.a.col_as_slice(j), sys.b.col_as_slice(j), sys.c.col_as_slice(j));
                (0..n).filter(|&i| ca[i] != 0.0 || cb[i] != 0.0 || cc[i] != 0.0).map(|i| i as u32).collect()
            })
            .collect();
        let row_cols =
            (0..nl).map(|k| (0..n).filter(|&i| sys.r1[(k, i)] != 0.0 || sys.r2[(k, i)] != 0.0).map(|i| i as u32).collect()).collect();
        PencilNorms { a: fro(&sys.a), b: fro(&sys.b), c: fro(&sys.c), r1: fro(&sys.r1), r2: fro(&sys.r2), col_rows, row_cols }
    }
}

/// [`residual`] with the system's norms given.
pub(crate) fn residual_with(sys: &System, norms: &PencilNorms, s: c64, q: &[c64], l: &[c64]) -> f64 {
    // The residual is homogeneous in X: X is scaled by a power of two
    // (exact), and the sums of squares are taken plainly or, where they
    // would overflow (a stiff spring's own mode near 1e154 rad/s), scaled.
    let plain = residual_scaled(sys, norms, s, q, l, 2.0, false);
    if plain.is_finite() {
        plain
    } else {
        residual_scaled(sys, norms, s, q, l, 1.0, true)
    }
}

/// Σ|vᵢ|² as (scale, ssq) with the sum = scale²·ssq (LAPACK's dnrm2), or
/// plainly.
struct SumSq {
    scaled: bool,
    scale: f64,
    ssq: f64,
}

impl SumSq {
    fn new(scaled: bool) -> SumSq {
        SumSq { scaled, scale: 0.0, ssq: if scaled { 1.0 } else { 0.0 } }
    }
    fn add(&mut self, v: f64) {
        if !self.scaled {
            self.ssq += v * v;
            return;
        }
        let a = v.abs();
        if a == 0.0 {
            return;
        }
        if self.scale < a {
            self.ssq = 1.0 + self.ssq * (self.scale / a) * (self.scale / a);
            self.scale = a;
        } else {
            self.ssq += (a / self.scale) * (a / self.scale);
        }
    }
    fn add_c(&mut self, v: c64) {
        if self.scaled {
            self.add(v.re);
            self.add(v.im);
        } else {
            self.ssq += v.norm_sqr();
        }
    }
    fn norm(&self) -> f64 {
        if self.scaled {
            self.scale * self.ssq.sqrt()
        } else {
            self.ssq.sqrt()
        }
    }
}

fn residual_scaled(sys: &System, norms: &PencilNorms, s: c64, q: &[c64], l: &[c64], power: f64, scaled: bool) -> f64 {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let e = s.norm().max(1.0).log2().ceil();
    let sc = (-power * e).exp2();
    let times_sc = |v: &[c64]| -> Vec<c64> { v.iter().map(|x| *x * sc).collect() };
    let (q, l) = (&times_sc(q)[..], times_sc(l));
    let (l, forces) = l.split_at(nl.min(l.len()));
    let qd: Vec<c64> = q.iter().map(|v| s * *v).collect();
    // Only the entries where q or λ ≠ 0 contribute (a block's vector is
    // zero off its block, crate::modal::blocks): the same sums in the same
    // order, less the exact zeros.
    let zero = c64::new(0.0, 0.0);
    let on: Vec<usize> = (0..n).filter(|&j| q[j] != zero).collect();
    let l_on: Vec<usize> = (0..l.len()).filter(|&k| l[k] != zero).collect();
    let mut r2sum = SumSq::new(scaled);
    // Block 1: s(Ã q̇ + R2ᵀλ) + B̃ q̇ + C̃ q + R1ᵀ λ (+ Σ sᵢ fᵢ, the stiff
    // springs kept out of C̃, with their forces after λ).
    // Column by column (each row's sum still taken in the order j, then k,
    // then the springs).
    // Rows where a column's Ã, B̃ and C̃ all vanish add exact zeros to a
    // sum that starts at +0 and so change nothing: only the nonzero rows
    // are visited (the same bits), unless s, q or λ is not finite (where
    // 0·∞ would count).
    let finite = s.re.is_finite() && s.im.is_finite() && q.iter().chain(l).all(|v| v.re.is_finite() && v.im.is_finite());
    let mut acc = vec![zero; n];
    for &j in &on {
        let (ca, cb, cc, qdj, qj) = (sys.a.col_as_slice(j), sys.b.col_as_slice(j), sys.c.col_as_slice(j), qd[j], q[j]);
        if finite {
            for &i in &norms.col_rows[j] {
                let i = i as usize;
                acc[i] += s * ca[i] * qdj + cb[i] * qdj + cc[i] * qj;
            }
        } else {
            for (i, v) in acc.iter_mut().enumerate() {
                *v += s * ca[i] * qdj + cb[i] * qdj + cc[i] * qj;
            }
        }
    }
    for &k in &l_on {
        let lk = l[k];
        if finite {
            for &i in &norms.row_cols[k] {
                let i = i as usize;
                acc[i] += s * sys.r2[(k, i)] * lk + sys.r1[(k, i)] * lk;
            }
        } else {
            for (i, v) in acc.iter_mut().enumerate() {
                *v += s * sys.r2[(k, i)] * lk + sys.r1[(k, i)] * lk;
            }
        }
    }
    for (sp, f) in sys.stiff.iter().zip(forces) {
        for (v, si) in acc.iter_mut().zip(&sp.s) {
            *v += *si * f;
        }
    }
    acc.iter().for_each(|v| r2sum.add_c(*v));
    // The springs' compliance rows sᵢᵀq − fᵢ/kᵢ = 0, scaled like block 1
    // (‖C̃‖ per unit of q).
    let cn = norms.c.max(1e-300);
    for (sp, f) in sys.stiff.iter().zip(forces) {
        let sq: c64 = sp.s.iter().zip(q).map(|(a, b)| *a * b).sum();
        r2sum.add_c(cn * (sq - f / sp.k));
    }
    // Block 2: s q − q̇ = 0 holds by construction of X.
    // Block 3: R2 q̇ + R1 q.
    for k in 0..nl {
        let mut acc = zero;
        for &j in &on {
            acc += sys.r2[(k, j)] * qd[j] + sys.r1[(k, j)] * q[j];
        }
        r2sum.add_c(acc);
    }
    // Frobenius norms of E and F.
    let PencilNorms { a, b, c, r1, r2, .. } = *norms;
    let en = (a * a + n as f64 + r2 * r2).sqrt();
    let fnn = (b * b + c * c + n as f64 + 2.0 * r1 * r1 + r2 * r2).sqrt();
    let mut xs = SumSq::new(scaled);
    if scaled {
        qd.iter().chain(q).chain(l).for_each(|v| xs.add_c(*v));
        forces.iter().for_each(|f| xs.add_c(*f / cn));
    } else {
        let fsum: f64 = forces.iter().map(|f| f.norm_sqr()).sum::<f64>() / (cn * cn);
        xs.ssq = qd.iter().chain(q).chain(l).map(|v| v.norm_sqr()).sum::<f64>() + fsum;
    }
    r2sum.norm() / ((s.norm() * en + fnn) * xs.norm()).max(1e-300)
}

/// How far rounding can move the real part of a mode's root: the
/// first-order perturbation of a simple root s of `(s²A + sB + C) q = 0`
/// (A, B, C symmetric, so the left vector is q itself) by a backward error
/// of `n ε` in each matrix,
///
/// ```text
/// |δs| ≤ n ε (|s|² ‖A‖ + |s| ‖B‖ + ‖C‖) ‖q‖² / |qᵀ (2sA + B) q|
/// ```
///
/// (Frobenius norms), times 10. A mode whose Re s is within it is not
/// called unstable: on a basis whose functions are far from orthogonal in
/// A (the flexibility-weighted series beside a tower's tip functions) the
/// undamped modes of a modally damped tower read Re s ≈ 1e-8 |s| > 0,
/// inside this bound and far outside the blade-scale one above.
fn real_part_resolution(sys: &System, m: &Mode) -> f64 {
    let q = &m.q;
    let n = sys.a.nrows();
    // The bound takes qᵀ for the left eigenvector, which it is only when
    // Ã, B̃, C̃ are symmetric; a gyroscopic B̃ (a rotor on a translating
    // hub) has other left vectors, and qᵀ(2sÃ + B̃)q vanishes near a
    // coalescence, where ground resonance starts: no bound then.
    if q.len() != n || m.eigenvalue[0] <= 0.0 || !(is_symmetric(&sys.a) && is_symmetric(&sys.b) && is_symmetric(&sys.c)) {
        return 0.0;
    }
    let s = c64::new(m.eigenvalue[0], m.eigenvalue[1]);
    let mut d = c64::new(0.0, 0.0);
    for (j, &qj) in q.iter().enumerate() {
        let mut y = c64::new(0.0, 0.0);
        for (i, &qi) in q.iter().enumerate() {
            y += qi * (s * (2.0 * sys.a[(i, j)]) + sys.b[(i, j)]);
        }
        d += y * qj;
    }
    let x2: f64 = q.iter().map(|z| z.norm_sqr()).sum();
    let scale = s.norm_sqr() * sys.a.norm_l2() + s.norm() * sys.b.norm_l2() + sys.c.norm_l2();
    if d.norm() == 0.0 {
        return f64::INFINITY;
    }
    10.0 * n as f64 * f64::EPSILON * scale * x2 / d.norm()
}

#[cfg(test)]
mod tests {
    //! Every method on small systems with exact eigenvalues (diffsol's
    //! pattern: one analytic model, every method).
    use super::*;

    /// Ã = I, B̃ = diag(b), C̃ = diag(k), and the rows R1 (R2 = 0).
    fn system(b: &[f64], k: &[f64], r1: &[&[f64]]) -> System {
        let n = k.len();
        let diag = |v: &[f64]| Mat::from_fn(n, n, |i, j| if i == j { v[i] } else { 0.0 });
        System {
            a: Mat::identity(n, n),
            b: diag(b),
            c: diag(k),
            f: vec![0.0; n],
            r1: Mat::from_fn(r1.len(), n, |i, j| r1[i][j]),
            r2: Mat::zeros(r1.len(), n),
            r: vec![0.0; r1.len()],
            row_condition: (0..r1.len()).collect(),
            row_divisor: vec![1.0; r1.len()],
            omega: 0.0,
            warnings: Vec::new(),
            negative_rates: Vec::new(),
            stiff: Vec::new(),
        }
    }

    fn dofs(n: usize) -> DofMap {
        DofMap::from_ranges([0..1, 1..2, 2..n])
    }

    fn eigenvalues(sol: &Solution) -> Vec<(f64, f64)> {
        sol.modes.iter().map(|m| (m.eigenvalue[0], m.eigenvalue[1])).collect()
    }

    #[test]
    fn undamped_oscillators_with_one_coordinate_held_by_every_method() {
        // q3 = 0 leaves ω² = 1 and 4: s = i and 2i, each by every method.
        let sys = system(&[0.0; 3], &[1.0, 4.0, 9.0], &[&[0.0, 0.0, 1.0]]);
        for method in [Method::Auto, Method::NullSpace, Method::Pencil, Method::Reduced] {
            let sol = solve(&sys, &dofs(3), &Options { method, ..Options::default() }).unwrap();
            let s = eigenvalues(&sol);
            assert_eq!(s.len(), 2, "{method:?}: {s:?}");
            for ((re, im), w) in s.iter().zip([1.0, 2.0]) {
                assert!(re.abs() < 1e-12 && (im - w).abs() < 1e-12, "{method:?}: {re} + {im}i, want {w}i");
            }
            assert!(sol.modes.iter().all(|m| m.residual < 1e-12), "{method:?}");
            // The held coordinate carries no energy: lag then flap.
            assert_eq!(sol.modes[0].dominant, Family::Lag);
            assert_eq!(sol.modes[1].dominant, Family::Flap);
        }
    }

    #[test]
    fn damped_oscillator_by_every_damped_method() {
        // q2 = q3 = 0; q1: s² + 0.2 s + 1 = 0, s = −0.1 ± i√0.99.
        let sys = system(&[0.2, 0.4, 0.0], &[1.0, 4.0, 9.0], &[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0]]);
        for method in [Method::Auto, Method::Pencil, Method::Reduced] {
            let sol = solve(&sys, &dofs(3), &Options { method, ..Options::default() }).unwrap();
            let s = eigenvalues(&sol);
            assert_eq!(s.len(), 1, "{method:?}: {s:?}");
            let (re, im) = s[0];
            assert!((re + 0.1).abs() < 1e-12 && (im - 0.99f64.sqrt()).abs() < 1e-12, "{method:?}: {re} + {im}i");
            let m = &sol.modes[0];
            assert!((m.damping_ratio - 0.1).abs() < 1e-12, "{method:?}: ζ = {}", m.damping_ratio);
            assert!((m.frequency_hz * 2.0 * std::f64::consts::PI - m.frequency_rad_s).abs() < 1e-12);
        }
    }

    #[test]
    fn the_multipliers_are_the_constraint_reactions() {
        // Coupled pair k [[2, −1], [−1, 2]] with q2 = 0: the reaction λ on
        // the held coordinate balances the coupling, R1ᵀλ = −(s²Ã + C̃)q,
        // so λ = q1 (the spring force −(−1)·q1 on q2).
        let mut sys = system(&[0.0; 3], &[2.0, 2.0, 5.0], &[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0]]);
        sys.c[(0, 1)] = -1.0;
        sys.c[(1, 0)] = -1.0;
        let sol = solve(&sys, &dofs(3), &Options::default()).unwrap();
        assert_eq!(sol.modes.len(), 1);
        let m = &sol.modes[0];
        assert!((m.eigenvalue[1] - 2f64.sqrt()).abs() < 1e-12);
        let (q1, l1) = (m.q[0], m.lambda[0]);
        assert!((l1 - q1).norm() < 1e-12, "λ = {l1}, q1 = {q1}");
    }

    #[test]
    fn dependent_rows_are_named() {
        let sys = system(&[0.0; 3], &[1.0, 4.0, 9.0], &[&[0.0, 0.0, 1.0], &[0.0, 0.0, 2.0]]);
        match solve(&sys, &dofs(3), &Options::default()) {
            Err(EigenError::DependentRows { rank, rows, dependent }) => assert_eq!((rank, rows, dependent), (1, 2, vec![0, 1])),
            other => panic!("{other:?}"),
        }
    }
}
