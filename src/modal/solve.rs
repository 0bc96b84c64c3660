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
//! - [`Method::Pencil`]: the whole pencil by faer's real QZ, after a scaling
//!   that makes the blocks O(1) (so that very large or very small spring and
//!   damper rates do not blur finite and infinite eigenvalues), infinite
//!   eigenvalues filtered by |α/β|.
//! - [`Method::NullSpace`] (R2 = 0 only): q = Z y with Z an orthonormal basis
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

use crate::constraints::assemble::System;
pub use crate::modal::describe::Family;
use crate::modal::describe::{self, block_energies, roots_of};
use crate::model::DofMap;
use faer::{c64, Mat, Side};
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
    /// Kinetic-energy fractions over lag, flap, torsion (sum 1).
    pub fractions: [f64; 3],
    pub dominant: Family,
    /// Relative residual on the unscaled pencil.
    pub residual: f64,
    /// q of the eigenvector, normalised to unit largest component.
    #[serde(skip)]
    pub q: Vec<c64>,
    /// Lagrange multipliers λ (the constraint reactions), same scaling.
    #[serde(skip)]
    pub lambda: Vec<c64>,
}

/// All modes of one solve, sorted by frequency.
#[derive(Debug, Clone)]
pub struct Solution {
    pub modes: Vec<Mode>,
    /// Finite eigenvalues found (counting both of a pair).
    pub n_finite: usize,
    pub method: Method,
    pub warnings: Vec<String>,
}

/// Errors of the eigen solve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EigenError {
    #[error("the eigen decomposition did not converge")]
    NoConvergence,
    #[error("the null-space method needs R2 = 0 (no velocity terms in the conditions)")]
    NeedsR2Zero,
    #[error("the reduced mass matrix ZᵀÃZ is not positive definite: the conditions and mass loads leave a massless motion")]
    MassNotDefinite,
    #[error("condition rows are linearly dependent (rank {rank} of {rows}); rows {dependent:?} depend on the others")]
    DependentRows { rank: usize, rows: usize, dependent: Vec<usize> },
    #[error("non-finite entries in the system matrices")]
    NonFinite,
    #[error("the damped reduction does not apply: {0}; use the pencil method")]
    ReductionNotApplicable(&'static str),
    /// det(sE + F) vanishes for every s (checked at three sample values of
    /// s on the scaled pencil): the eigenvalues are indeterminate.
    #[error("the pencil sE + F of Eq. (28) is singular for every s (smallest relative singular value {sigma_min:.1e} at three sample s), so it determines no eigenvalues — {}", match family { Some(f) => format!("the conditions and loads leave a {} motion with no mass, stiffness or constraint (check mass loads and velocity (dot) conditions)", f.name()), None => "the constraint reactions (Lagrange multipliers) are indeterminate: a velocity condition repeats the time derivative of a position condition (e.g. `dot(phi) = 0` beside `phi = 0`); remove one of them".into() })]
    SingularPencil { sigma_min: f64, family: Option<Family> },
    /// ZᵀÃZ is not positive definite, with the offending motion's family.
    #[error("the reduced mass matrix ZᵀÃZ is not positive definite: the conditions and mass loads leave a {} motion, mostly {} (smallest eigenvalue of ZᵀÃZ {min_eig:.1e} × the largest in magnitude); check `mass` loads on {}", if *.min_eig < 0.0 { "negative-mass" } else { "massless" }, .family.name(), match .family { Family::Lag => "v", Family::Flap => "w", Family::Torsion => "phi" })]
    MasslessMotion { family: Family, min_eig: f64 },
}

impl EigenError {
    /// The damped kernel's failure in this module's terms.
    pub fn from_damped(e: crate::modal::damped::DampedError) -> EigenError {
        match e {
            crate::modal::damped::DampedError::NeedsPencil(why) => EigenError::ReductionNotApplicable(why),
            crate::modal::damped::DampedError::Dependent => EigenError::from_kernel(crate::modal::undamped::FastError::Dependent, 0),
            crate::modal::damped::DampedError::NoConvergence => EigenError::NoConvergence,
        }
    }

    /// The kernel's failure in this module's terms (`nl` condition rows; the
    /// kernel does not say which rows depend on which, so all are named).
    pub fn from_kernel(e: crate::modal::undamped::FastError, nl: usize) -> EigenError {
        match e {
            crate::modal::undamped::FastError::MassNotDefinite => EigenError::MassNotDefinite,
            crate::modal::undamped::FastError::Dependent => {
                EigenError::DependentRows { rank: nl.saturating_sub(1), rows: nl, dependent: (0..nl).collect() }
            }
            crate::modal::undamped::FastError::NoConvergence => EigenError::NoConvergence,
        }
    }
}

fn fro(m: &Mat<f64>) -> f64 {
    m.norm_l2()
}

/// Solve the constrained eigenproblem of `sys`; `dofs` gives the q ranges of
/// lag, flap and torsion for the energy fractions.
pub fn solve(sys: &System, dofs: &DofMap, opts: &Options) -> Result<Solution, EigenError> {
    let blocks = dofs.ranges();
    for m in [&sys.a, &sys.b, &sys.c, &sys.r1, &sys.r2] {
        if !m.is_all_finite() {
            return Err(EigenError::NonFinite);
        }
    }
    let r2_zero = sys.r2_is_zero();
    let undamped = r2_zero && fro(&sys.b) == 0.0 && is_symmetric(&sys.a) && is_symmetric(&sys.c);
    let method = match opts.method {
        Method::Auto if undamped => Method::NullSpace,
        Method::NullSpace if !r2_zero => return Err(EigenError::NeedsR2Zero),
        m => m,
    };
    check_rank(sys, opts)?;
    let full_pencil = || {
        pencil(sys).map_err(|e| match e {
            EigenError::SingularPencil { sigma_min, .. } => EigenError::SingularPencil { sigma_min, family: singular_family(sys, blocks) },
            e => e,
        })
    };
    let (raw, method) = match method {
        Method::NullSpace if opts.method == Method::Auto && undamped => {
            (fast_undamped(sys).map_err(|e| named_mass_error(sys, blocks, e))?, Method::NullSpace)
        }
        Method::NullSpace => (null_space(sys, opts).map_err(|e| named_mass_error(sys, blocks, e))?, Method::NullSpace),
        Method::Auto => match reduced(sys) {
            Ok(raw) if raw.iter().all(|(s, q, l)| residual(sys, *s, q, l) <= REDUCED_RESIDUAL_MAX) => (raw, Method::Reduced),
            _ => (full_pencil()?, Method::Pencil),
        },
        Method::Reduced => (reduced(sys).map_err(EigenError::from_damped)?, Method::Reduced),
        _ => (full_pencil()?, Method::Pencil),
    };
    let mut warnings = Vec::new();
    let n_finite = raw.len();
    let mut modes: Vec<Mode> = raw
        .into_iter()
        .filter(|(s, _, _)| s.im >= -1e-9 * s.norm().max(1e-300))
        .filter_map(|(s, q, l)| {
            // Keep one of each conjugate pair: real ones and those with Im > 0.
            let is_real = s.im.abs() <= 1e-9 * s.norm().max(1e-12);
            if !is_real && s.im < 0.0 {
                return None;
            }
            let s = if is_real { c64::new(s.re, 0.0) } else { s };
            Some(describe(sys, dofs, s, q, l))
        })
        .collect();
    modes.sort_by(|a, b| a.frequency_rad_s.total_cmp(&b.frequency_rad_s).then(a.eigenvalue[0].total_cmp(&b.eigenvalue[0])));
    for m in &modes {
        if m.residual > opts.residual_warn {
            warnings.push(format!(
                "mode at {:.6} rad/s has a relative residual {:.1e}: do not trust it beyond {} digits",
                m.frequency_rad_s,
                m.residual,
                (-m.residual.log10()).floor().max(0.0)
            ));
        }
    }
    // Eigenvalues far below the largest are not resolved by the undamped
    // paths (they snap |s|² ≤ 1e-12 max|s|² to 0): say so rather than let a
    // nearly free motion pass for a free one.
    let s_abs = |m: &Mode| m.eigenvalue[0].hypot(m.eigenvalue[1]);
    let resolution = 1e-6 * modes.iter().map(s_abs).fold(0.0, f64::max);
    let tiny = modes.iter().filter(|m| s_abs(m) <= resolution).count();
    if tiny > 0 && method == Method::NullSpace && undamped {
        warnings.push(format!(
            "{tiny} mode(s) with |s| ≤ {resolution:.1e} rad/s (1e-6 of the largest |s|) are below what the solve resolves and read as s ≈ 0: a rigid or free-hinge motion, or a nearly free one (e.g. a very soft spring) whose frequency is not known to better than {resolution:.1e} rad/s"
        ));
    }
    Ok(Solution { modes, n_finite, method, warnings })
}

/// Row-major copy of `m`, the layout of the allocation-free kernels.
pub(crate) fn flat(m: &Mat<f64>) -> Vec<f64> {
    (0..m.nrows() * m.ncols()).map(|k| m[(k / m.ncols(), k % m.ncols())]).collect()
}

fn is_symmetric(m: &Mat<f64>) -> bool {
    describe::is_symmetric(m.nrows(), |i, j| m[(i, j)])
}

/// The undamped case through the allocation-free kernel of [`crate::modal::undamped`].
fn fast_undamped(sys: &System) -> Result<Raw, EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let mut ws = crate::modal::undamped::Workspace::new(n);
    let rm = sys.row_major();
    let mu = ws.solve(&rm.view(), true).map_err(|e| EigenError::from_kernel(e, nl))?.to_vec();
    let mu_max = mu.iter().fold(0.0f64, |a, m| a.max(m.abs()));
    let mut out = Vec::new();
    let mut q = vec![0.0; n];
    for (j, &m) in mu.iter().enumerate() {
        ws.vector(n, nl, j, &mut q);
        for s in roots_of(m, mu_max).into_iter().flatten() {
            let qc: Vec<c64> = q.iter().map(|&v| c64::new(v, 0.0)).collect();
            let l = multipliers(sys, s, &qc);
            out.push((s, qc, l));
        }
    }
    Ok(out)
}

/// The damped reduction of [`crate::modal::damped`], with q and λ of every
/// eigenvalue.
fn reduced(sys: &System) -> Result<Raw, crate::modal::damped::DampedError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let mut ws = crate::modal::damped::DampedWorkspace::new(n);
    let rm = sys.row_major();
    let (re, im) = ws.solve(&rm.view(), true)?;
    let (re, im) = (re.to_vec(), im.to_vec());
    let s: Vec<c64> = re.iter().zip(&im).map(|(&r, &i)| c64::new(r, i)).collect();
    let symmetric = is_symmetric(&sys.a) && is_symmetric(&sys.b) && is_symmetric(&sys.c);
    let mut out = Vec::with_capacity(s.len());
    for (k, &sk) in s.iter().enumerate() {
        let mut q = vec![c64::new(0.0, 0.0); n];
        let mut l = vec![c64::new(0.0, 0.0); nl];
        ws.vector(k, &mut q, &mut l);
        let sk = if symmetric { crate::modal::damped::rayleigh_polish(&rm.view(), sk, &q, &l) } else { sk };
        out.push((sk, q, l));
    }
    Ok(out)
}

/// Row-normalised [R1 | ω_ref R2]; ω_ref = sqrt(‖C̃‖/‖Ã‖).
fn scaled_rows(sys: &System) -> (Mat<f64>, Mat<f64>, Vec<f64>, f64) {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let w = omega_ref(sys);
    let mut r1 = sys.r1.clone();
    let mut r2 = Mat::zeros(nl, n);
    let mut rho = vec![1.0; nl];
    for i in 0..nl {
        let mut s2 = 0.0;
        for j in 0..n {
            r2[(i, j)] = w * sys.r2[(i, j)];
            s2 += r1[(i, j)].powi(2) + r2[(i, j)].powi(2);
        }
        let s = s2.sqrt();
        if s > 0.0 {
            rho[i] = s;
            for j in 0..n {
                r1[(i, j)] /= s;
                r2[(i, j)] /= s;
            }
        }
    }
    (r1, r2, rho, w)
}

fn omega_ref(sys: &System) -> f64 {
    let (c, a) = (fro(&sys.c), fro(&sys.a));
    if c > 0.0 && a > 0.0 {
        (c / a).sqrt()
    } else {
        1.0
    }
}

/// Rank-revealing check of the scaled [R1 R2] (SVD).
fn check_rank(sys: &System, opts: &Options) -> Result<(), EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    if nl == 0 {
        return Ok(());
    }
    let (r1, r2, _, _) = scaled_rows(sys);
    let mut g = Mat::zeros(nl, 2 * n);
    for i in 0..nl {
        for j in 0..n {
            g[(i, j)] = r1[(i, j)];
            g[(i, n + j)] = r2[(i, j)];
        }
    }
    let svd = g.svd().map_err(|_| EigenError::NoConvergence)?;
    let s = svd.S().column_vector();
    let smax = (0..nl).map(|i| s[i]).fold(0.0, f64::max);
    let rank = (0..nl).filter(|&i| s[i] > opts.rank_tol * smax.max(1e-300)).count();
    if rank < nl {
        // Rows involved in the dependency: the left singular vectors of the
        // vanishing singular values.
        let u = svd.U();
        let mut dependent = Vec::new();
        for k in 0..nl {
            if s[k] <= opts.rank_tol * smax {
                for i in 0..nl {
                    if u[(i, k)].abs() > 1e-6 && !dependent.contains(&i) {
                        dependent.push(i);
                    }
                }
            }
        }
        dependent.sort_unstable();
        return Err(EigenError::DependentRows { rank, rows: nl, dependent });
    }
    Ok(())
}

type Raw = Vec<(c64, Vec<c64>, Vec<c64>)>;

/// Full pencil (Eq. 28) by QZ, in scaled variables: u = q̇/ω_ref,
/// λ = ‖C̃‖·diag(1/ρ)·λ', σ = s/ω_ref, block rows divided by ‖C̃‖.
/// The scaled pencil: (E', F') with u = q̇/ω_ref, λ = ‖C̃‖·diag(1/ρ)·λ',
/// σ = s/ω_ref, block rows divided by ‖C̃‖; also returns ρ, ω_ref, ‖C̃‖.
fn scaled_pencil(sys: &System) -> (Mat<f64>, Mat<f64>, Vec<f64>, f64, f64) {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let (r1, r2, rho, w) = scaled_rows(sys);
    let cn = fro(&sys.c).max(1e-300);
    let an = fro(&sys.a).max(1e-300);
    let m = 2 * n + nl;
    let mut e = Mat::<f64>::zeros(m, m);
    let mut f = Mat::<f64>::zeros(m, m);
    for i in 0..n {
        for j in 0..n {
            e[(i, j)] = sys.a[(i, j)] / an;
            f[(i, j)] = w * sys.b[(i, j)] / cn;
            f[(i, n + j)] = sys.c[(i, j)] / cn;
        }
        e[(n + i, n + i)] = 1.0;
        f[(n + i, i)] = -1.0;
        for k in 0..nl {
            e[(i, 2 * n + k)] = r2[(k, i)];
            f[(i, 2 * n + k)] = r1[(k, i)];
            f[(2 * n + k, i)] = r2[(k, i)];
            f[(2 * n + k, n + i)] = r1[(k, i)];
        }
    }
    (e, f, rho, w, cn)
}

/// Finite eigenvalues s of the full pencil (Eq. 28) by QZ without
/// eigenvectors: the damped path of a sweep when tracking is off.
pub fn pencil_eigenvalues(sys: &System) -> Result<Vec<c64>, EigenError> {
    let (e, f, _, w, _) = scaled_pencil(sys);
    let m = e.nrows();
    let par = faer::Par::Seq;
    let mut a = Mat::from_fn(m, m, |i, j| -f[(i, j)]);
    let e_norm = e.norm_l2();
    let mut b = e;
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
    .map_err(|_| EigenError::NoConvergence)?;
    let (sre, sim, beta) = (sre.column_vector(), sim.column_vector(), beta.column_vector());
    let (en, fnm) = (e_norm, f.norm_l2());
    if (0..m).any(|k| sre[k].hypot(sim[k]) <= 1e-10 * fnm && beta[k].abs() <= 1e-10 * en) {
        // (b was overwritten by QZ: rebuild E for the check; rare path.)
        let (e, f, _, _, _) = scaled_pencil(sys);
        if let Some(sigma_min) = singular_pencil(&e, &f)? {
            return Err(EigenError::SingularPencil { sigma_min, family: None });
        }
    }
    Ok((0..m)
        .filter_map(|k| {
            let alpha = c64::new(sre[k], sim[k]);
            (beta[k].abs() > 1e-9 * alpha.norm()).then(|| alpha / beta[k] * w)
        })
        .collect())
}

fn pencil(sys: &System) -> Result<Raw, EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let (e, f, rho, w, cn) = scaled_pencil(sys);
    let m = 2 * n + nl;
    // (σE + F)X = 0  ⇔  (−F) X = σ E X.
    let neg_f = Mat::from_fn(m, m, |i, j| -f[(i, j)]);
    let ge = neg_f.generalized_eigen(&e).map_err(|_| EigenError::NoConvergence)?;
    let (sa, sb, u) = (ge.S_a().column_vector(), ge.S_b().column_vector(), ge.U());
    // A singular pencil shows as a pair with α ≈ β ≈ 0; confirm it by the
    // smallest singular value of σE + F at three sample σ (on this O(1)
    // pencil a regular one is far from singular at a generic σ).
    let (en, fnm) = (e.norm_l2(), f.norm_l2());
    if (0..m).any(|k| sa[k].norm() <= 1e-10 * fnm && sb[k].norm() <= 1e-10 * en) {
        if let Some(sigma_min) = singular_pencil(&e, &f)? {
            return Err(EigenError::SingularPencil { sigma_min, family: None });
        }
    }
    let mut out = Vec::new();
    for k in 0..m {
        let (alpha, beta) = (sa[k], sb[k]);
        // Infinite eigenvalues: |β| negligible against |α| on the O(1) pencil.
        if beta.norm() <= 1e-9 * alpha.norm() || beta.norm() == 0.0 {
            continue;
        }
        let sigma = alpha / beta;
        if !sigma.re.is_finite() || !sigma.im.is_finite() {
            continue;
        }
        let s = sigma * w;
        let mut x: Vec<c64> = (0..m).map(|i| u[(i, k)]).collect();
        let xn: f64 = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        if !xn.is_finite() || xn == 0.0 {
            // QZ's back-substitution breaks down on defective eigenvalues
            // (e.g. the double s = 0 of a free rigid mode at Ω = 0): take the
            // null vector of σE + F from a complex SVD instead.
            x = null_vector(&e, &f, sigma)?;
        }
        let q: Vec<c64> = (0..n).map(|i| x[n + i]).collect();
        let l: Vec<c64> = (0..nl).map(|i| x[2 * n + i] * (cn / rho[i])).collect();
        out.push((s, q, l));
    }
    Ok(out)
}

/// Sample points for the singular-pencil test (scaled σ, O(1), generic).
const SIGMA_SAMPLES: [(f64, f64); 3] = [(0.618_034, 0.681_292), (-0.414_214, 1.324_718), (1.732_051, -0.267_949)];

/// `Some(largest relative smallest singular value)` when σE + F is
/// numerically singular (≤ 1e-12 relative) at every sample σ.
fn singular_pencil(e: &Mat<f64>, f: &Mat<f64>) -> Result<Option<f64>, EigenError> {
    let m = e.nrows();
    let mut worst = 0.0f64;
    for (re, im) in SIGMA_SAMPLES {
        let sigma = c64::new(re, im);
        let p = Mat::<c64>::from_fn(m, m, |i, j| sigma * e[(i, j)] + c64::new(f[(i, j)], 0.0));
        let sv = p.singular_values().map_err(|_| EigenError::NoConvergence)?;
        let smax = sv.iter().copied().fold(0.0, f64::max);
        let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
        let rel = smin / smax.max(1e-300);
        if rel > 1e-12 {
            return Ok(None);
        }
        worst = worst.max(rel);
    }
    Ok(Some(worst))
}

/// Family of the indeterminate motion of a singular pencil, from the null
/// vector of the scaled σE + F at a sample σ (as built in [`pencil`]);
/// `None` when the null vector lies mostly in the multipliers λ (the
/// constraint reactions are what is indeterminate).
fn singular_family(sys: &System, blocks: &[std::ops::Range<usize>; 3]) -> Option<Family> {
    let n = sys.n();
    let (e, f, _, _, _) = scaled_pencil(sys);
    let (re, im) = SIGMA_SAMPLES[0];
    let x = null_vector(&e, &f, c64::new(re, im)).ok()?;
    let motion: f64 = x[..2 * n].iter().map(|v| v.norm_sqr()).sum();
    let total: f64 = x.iter().map(|v| v.norm_sqr()).sum();
    if motion < 0.5 * total {
        return None;
    }
    dominant_family(blocks, |i| x[i].norm_sqr() + x[n + i].norm_sqr())
}

/// The family holding most of Σ weight(i) over its q range.
fn dominant_family(blocks: &[std::ops::Range<usize>; 3], weight: impl Fn(usize) -> f64) -> Option<Family> {
    let e = blocks.clone().map(|r| r.map(&weight).sum());
    let f = Family::dominant(&e);
    (e[f as usize] > 0.0).then_some(f)
}

/// `MassNotDefinite` with the family of the least massive motion, when it
/// can be found.
fn named_mass_error(sys: &System, blocks: &[std::ops::Range<usize>; 3], e: EigenError) -> EigenError {
    match e {
        EigenError::MassNotDefinite => massless_motion(sys, blocks).unwrap_or(e),
        e => e,
    }
}

/// For a reduced mass matrix that is not positive definite: the family of
/// its lowest eigenvector (mapped back to q).
fn massless_motion(sys: &System, blocks: &[std::ops::Range<usize>; 3]) -> Option<EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let z = if nl == 0 {
        Mat::<f64>::identity(n, n)
    } else {
        let (r1, _, _, _) = scaled_rows(sys);
        let v = r1.svd().ok()?.V().to_owned();
        Mat::from_fn(n, n - nl, |i, j| v[(i, nl + j)])
    };
    let mr = z.transpose() * &sys.a * &z;
    let nr = mr.nrows();
    let mr = Mat::from_fn(nr, nr, |i, j| 0.5 * (mr[(i, j)] + mr[(j, i)]));
    let ev = mr.self_adjoint_eigen(Side::Lower).ok()?;
    let (mu, y) = (ev.S().column_vector(), ev.U());
    let mu_max = (0..nr).map(|i| mu[i].abs()).fold(0.0, f64::max).max(1e-300);
    // Eigenvalues ascend: the first is the least massive motion.
    let q = &z * y.col(0);
    let family = dominant_family(blocks, |i| q[i] * q[i])?;
    Some(EigenError::MasslessMotion { family, min_eig: mu[0] / mu_max })
}

/// Right singular vector of the smallest singular value of σE + F.
fn null_vector(e: &Mat<f64>, f: &Mat<f64>, sigma: c64) -> Result<Vec<c64>, EigenError> {
    let m = e.nrows();
    let p = Mat::<c64>::from_fn(m, m, |i, j| sigma * e[(i, j)] + c64::new(f[(i, j)], 0.0));
    let svd = p.svd().map_err(|_| EigenError::NoConvergence)?;
    let v = svd.V();
    Ok((0..m).map(|i| v[(i, m - 1)]).collect())
}

/// Null-space reduction (R2 = 0).
fn null_space(sys: &System, _opts: &Options) -> Result<Raw, EigenError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let z = if nl == 0 {
        Mat::<f64>::identity(n, n)
    } else {
        let (r1, _, _, _) = scaled_rows(sys);
        let svd = r1.svd().map_err(|_| EigenError::NoConvergence)?;
        let v = svd.V();
        // Rank was checked: the last N − Nλ right singular vectors span null(R1).
        Mat::from_fn(n, n - nl, |i, j| v[(i, nl + j)])
    };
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

/// λ from R1ᵀλ = −(s²Ã + sB̃ + C̃)q (least squares; R1 has full row rank).
fn multipliers(sys: &System, s: c64, q: &[c64]) -> Vec<c64> {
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
        rhs_re[(i, 0)] = -acc.re;
        rhs_re[(i, 1)] = -acc.im;
    }
    let r1t = sys.r1.transpose().to_owned();
    let qr = r1t.qr();
    let sol = qr.solve_lstsq(&rhs_re);
    (0..nl).map(|i| c64::new(sol[(i, 0)], sol[(i, 1)])).collect()
}

use faer::linalg::solvers::{Solve, SolveLstsq};

/// Residual, fractions and labels of one eigenpair.
fn describe(sys: &System, dofs: &DofMap, s: c64, mut q: Vec<c64>, mut l: Vec<c64>) -> Mode {
    // Normalise: largest |q_i| = 1, real there.
    let (imax, qmax) = q.iter().enumerate().fold((0, 0.0), |acc, (i, v)| if v.norm() > acc.1 { (i, v.norm()) } else { acc });
    if qmax > 0.0 {
        let ph = q[imax].conj() / (qmax * qmax);
        q.iter_mut().for_each(|v| *v *= ph);
        l.iter_mut().for_each(|v| *v *= ph);
    }
    let residual = residual(sys, s, &q, &l);
    // Kinetic-energy fractions from the diagonal family blocks of Ã.
    let e = block_energies(dofs, &q, |i, j| sys.a[(i, j)]);
    let tot: f64 = e.iter().sum();
    let fractions = if tot > 0.0 { e.map(|v| v / tot) } else { [0.0; 3] };
    let dominant = Family::dominant(&fractions);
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
        q,
        lambda: l,
    }
}

/// ‖(sE+F)X‖ / ((|s|‖E‖ + ‖F‖)‖X‖) on the unscaled pencil of Eq. (28),
/// X = (s q, q, λ).
pub fn residual(sys: &System, s: c64, q: &[c64], l: &[c64]) -> f64 {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let qd: Vec<c64> = q.iter().map(|v| s * *v).collect();
    let mut r2sum = 0.0;
    // Block 1: s(Ã q̇ + R2ᵀλ) + B̃ q̇ + C̃ q + R1ᵀ λ.
    for i in 0..n {
        let mut acc = c64::new(0.0, 0.0);
        for j in 0..n {
            acc += s * sys.a[(i, j)] * qd[j] + sys.b[(i, j)] * qd[j] + sys.c[(i, j)] * q[j];
        }
        for (k, lk) in l.iter().enumerate() {
            acc += s * sys.r2[(k, i)] * lk + sys.r1[(k, i)] * lk;
        }
        r2sum += acc.norm_sqr();
    }
    // Block 2: s q − q̇ = 0 holds by construction of X.
    // Block 3: R2 q̇ + R1 q.
    for k in 0..nl {
        let mut acc = c64::new(0.0, 0.0);
        for j in 0..n {
            acc += sys.r2[(k, j)] * qd[j] + sys.r1[(k, j)] * q[j];
        }
        r2sum += acc.norm_sqr();
    }
    // Frobenius norms of E and F.
    let (a, b, c, r1, r2) = (fro(&sys.a), fro(&sys.b), fro(&sys.c), fro(&sys.r1), fro(&sys.r2));
    let en = (a * a + n as f64 + r2 * r2).sqrt();
    let fnn = (b * b + c * c + n as f64 + 2.0 * r1 * r1 + r2 * r2).sqrt();
    let xn = (qd.iter().chain(q).chain(l).map(|v| v.norm_sqr()).sum::<f64>()).sqrt();
    r2sum.sqrt() / ((s.norm() * en + fnn) * xn).max(1e-300)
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
            omega: 0.0,
            warnings: Vec::new(),
            negative_rates: Vec::new(),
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
