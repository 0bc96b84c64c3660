//! Time, periodic and frequency response of the constrained blade
//! (paper Sec. II.D; docs/response.md).
//!
//! - [`forcing`]: f̃(t) and r(t) of loads and conditions in `t` and `omega`,
//!   and of distributed loads (Eq. 15);
//! - [`alpha`]: the index-3 generalized-α integrator of Eq. (7), one
//!   factorization per step size;
//! - [`harmonic`]: the steady response per forcing frequency, (iωE + F)X = G,
//!   for frequency response functions, the static response and periodic
//!   response harmonic by harmonic;
//! - [`probe`]: field quantities and resultants at stations, read off q;
//! - [`table`]: the columns of each response table, named, with units.
//!
//! [`simulate`] runs a time response of a [`Study`] from consistent
//! initial values. The library never prints: the projection of initial
//! values and any loss of accuracy come back as [`ResponseWarning`]s.

pub mod alpha;
pub mod forcing;
pub mod harmonic;
pub mod nonlinear;
pub mod probe;
pub mod table;

pub use alpha::{Alpha, State, StepError, Stepper};
pub use forcing::Forcing;
pub use harmonic::{frequency_response, periodic_response, Harmonic, HarmonicError};
pub use probe::{Probe, ProbeError};

use crate::study::Study;
use nalgebra::{DMatrix, DVector};

/// Where a time response starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Initial {
    /// At rest: q = 0, q̇ = 0, projected onto the conditions at t = 0 (a
    /// driven condition starts the blade on its r(0) and ṙ(0); this is
    /// not reported as a projection).
    Rest,
    /// Mode `index` (0-based, in the order of [`Study::solve`]) with its
    /// largest generalized coordinate `amplitude` at t = 0: q(0) = Re(X̂),
    /// q̇(0) = Re(s X̂), λ(0) = Re(Λ̂), λ̇(0) = Re(s Λ̂), X̂ the eigenvector
    /// scaled so that its largest entry is `amplitude` and real.
    Mode { index: usize, amplitude: f64 },
    /// Given q(0) and q̇(0), projected onto the conditions at t = 0.
    State { q: Vec<f64>, v: Vec<f64> },
}

/// How to run a time response.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateOptions {
    /// End time (s); the run starts at t = 0.
    pub t_end: f64,
    /// Step (s); shortened so that a whole number of steps reaches `t_end`.
    pub dt: f64,
    /// Spectral radius at infinite frequency, ρ∞ ∈ [0, 1] (numerical
    /// dissipation; 1 = none).
    pub rho_inf: f64,
    /// The forcing frequency `omega` (rad/s) for loads written in it.
    pub forcing_omega: f64,
    pub initial: Initial,
    /// Keep every `every`-th step (≥ 1) in the history; t = 0 and the end
    /// are always kept.
    pub every: usize,
}

impl Default for SimulateOptions {
    fn default() -> Self {
        SimulateOptions { t_end: 1.0, dt: 1e-3, rho_inf: 0.9, forcing_omega: 0.0, initial: Initial::Rest, every: 1 }
    }
}

/// A finding of a response, returned as a value.
#[derive(Debug, Clone, PartialEq)]
pub enum ResponseWarning {
    /// The initial values were moved onto the conditions at t = 0 by more
    /// than 1e-10 of the state's size: the changes ‖Δq‖ and ‖Δq̇‖/ω_ref in
    /// the mass metric, relative to the largest of ‖q‖ and ‖q̇‖/ω_ref given
    /// or projected (ω_ref = √(‖C̃‖/‖Ã‖); absolute when all are 0).
    Projected { q: f64, v: f64 },
    /// A condition residual above 1e-9 of its terms' scale at some step.
    Residual { max: f64, t: f64 },
    /// The loads hold harmonics above the largest one asked (relative size).
    HarmonicsAbove { residual: f64 },
    /// The initial state does not satisfy a nonlinear condition (relative
    /// residual; the projection holds the linearization only, and a mode
    /// is one of the linearization): the first step's Newton iteration
    /// moves it onto the condition.
    InitialNonlinear { residual: f64 },
}

impl ResponseWarning {
    /// Its level (`note` or `warning`) and its text about the conditions
    /// `name`, as every front end shows it.
    pub fn describe(&self, name: &str) -> (&'static str, String) {
        match self {
            ResponseWarning::Projected { q, v } => (
                "note",
                format!("{name}: the initial state was projected onto the conditions at t = 0 (‖Δq‖ {q:.2e}, ‖Δq̇‖/ω_ref {v:.2e} of the state's size, mass-weighted)"),
            ),
            ResponseWarning::Residual { max, t } => (
                "warning",
                format!("{name}: a condition's residual reached {max:.1e} of its terms at t = {t} s (above 1e-9): the step matrix is ill-conditioned; check for nearly dependent conditions"),
            ),
            ResponseWarning::InitialNonlinear { residual } => (
                "note",
                format!("{name}: the initial state leaves a nonlinear condition's residual at {residual:.1e} of its terms (initial values satisfy the linearization); the first step moves the blade onto it"),
            ),
            ResponseWarning::HarmonicsAbove { residual } => (
                "warning",
                format!("{name}: the loads hold harmonics above the largest asked ({residual:.1e} of their size is left out)"),
            ),
        }
    }
}

/// Why a response failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResponseError {
    #[error(transparent)]
    Step(#[from] StepError),
    #[error(transparent)]
    Harmonic(#[from] HarmonicError),
    #[error(transparent)]
    Probe(#[from] ProbeError),
    /// The options are out of range.
    #[error("{0}")]
    Options(String),
    /// More steps than a run takes.
    #[error("{steps:.2e} steps (the end time over the time step): at most 1e8 are taken; shorten the run or lengthen the step")]
    TooManySteps { steps: f64 },
    /// A history that would not fit in memory: `kept` steps of `width`
    /// values, at most `max` values.
    #[error("keeping {kept} steps of {width} values each would hold {:.1e} numbers (at most {max:.0e}): keep every N-th step or shorten the run", *kept as f64 * *width as f64)]
    TooMuchHistory { kept: usize, width: usize, max: usize },
    /// A load, a right-hand side or the response became non-finite.
    #[error("the response is not finite at t = {t} s ({what})")]
    NonFinite { t: f64, what: String },
    /// The initial-value file has the wrong length.
    #[error("the initial state has {got} values; this problem has N = {n} coordinates (give q, or q then q̇)")]
    InitialLength { got: usize, n: usize },
    /// The mode asked for does not exist.
    #[error("mode {index} does not exist: the solve gave {count} modes")]
    NoMode { index: usize, count: usize },
    /// The forcing could not be split (a basis row failed).
    #[error("{0}")]
    Forcing(String),
}

/// A time history: every kept step.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeHistory {
    /// Times (s).
    pub t: Vec<f64>,
    /// q per kept step.
    pub q: Vec<Vec<f64>>,
    /// q̇ per kept step.
    pub v: Vec<Vec<f64>>,
    /// λ per kept step (the reactions, R3 = R1ᵀ).
    pub lambda: Vec<Vec<f64>>,
    /// Per probe, its value per kept step.
    pub probes: Vec<Vec<f64>>,
    /// The step used (s).
    pub dt: f64,
    /// The largest relative condition residual over all steps (a nonlinear
    /// condition at t = 0 is reported apart, as
    /// [`ResponseWarning::InitialNonlinear`]).
    pub max_residual: f64,
    /// The energy ½q̇ᵀÃq̇ + ½qᵀC̃q per kept step (C̃ symmetrised): the
    /// rotating-frame (Jacobi) energy, conserved by an undamped blade with
    /// constant conditions.
    pub energy: Vec<f64>,
    pub warnings: Vec<ResponseWarning>,
}

/// The most numbers a [`TimeHistory`] holds (q, q̇, λ, probes and energy
/// per kept step): 5e7, 400 MB.
pub const MAX_HISTORY_VALUES: usize = 50_000_000;

/// The residual above which a step's conditions are reported (relative to
/// the terms' scale).
pub const RESIDUAL_TOL: f64 = 1e-9;

/// Solve the small dense system `m x = b` by SVD (minimum-norm where it is
/// rank-deficient).
fn lstsq(m: DMatrix<f64>, b: DVector<f64>) -> DVector<f64> {
    let svd = m.svd(true, true);
    let tol = 1e-13 * svd.singular_values.max();
    svd.solve(&b, tol).unwrap_or_else(|_| DVector::zeros(b.len()))
}

fn dm(m: &faer::Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// The mass-weighted minimum change of `x0` that satisfies `g x = rhs`:
/// x = argmin ½(x−x0)ᵀÃ(x−x0) subject to g x = rhs.
fn project(a: &DMatrix<f64>, g: &DMatrix<f64>, x0: &[f64], rhs: &[f64]) -> Vec<f64> {
    let (n, m) = (a.nrows(), g.nrows());
    let mut k = DMatrix::zeros(n + m, n + m);
    k.view_mut((0, 0), (n, n)).copy_from(a);
    k.view_mut((0, n), (n, m)).copy_from(&g.transpose());
    k.view_mut((n, 0), (m, n)).copy_from(g);
    let mut b = DVector::zeros(n + m);
    let ax = a * DVector::from_column_slice(x0);
    for i in 0..n {
        b[i] = ax[i];
    }
    for i in 0..m {
        b[n + i] = rhs[i];
    }
    let x = lstsq(k, b);
    x.rows(0, n).iter().copied().collect()
}

fn a_norm(a: &DMatrix<f64>, x: &[f64]) -> f64 {
    let v = DVector::from_column_slice(x);
    v.dot(&(a * &v)).max(0.0).sqrt()
}

/// A consistent state at t = 0 from `initial`: (q, q̇) projected onto the
/// conditions (position rows on q and on q̇ by their derivative, velocity
/// rows on q̇), then q̈ and λ from the equation of motion and the
/// conditions' time derivative (Eq. 5a with λ̇(0) given: Re(sΛ̂) from a
/// mode, else 0).
///
/// `sys` is the folded system; `frozen` a periodic rotor's hub-row terms
/// at t = 0 (their first row's index and [M_p, B_p, C_p]), added to Ã, B̃,
/// C̃ there; `solve` gives the modes a start from a mode is taken from.
fn initial_state(
    sys: &crate::constraints::System,
    frozen: Option<(usize, [[[f64; 2]; 2]; 3])>,
    solve: &dyn Fn() -> Result<crate::modal::Solution, String>,
    forcing: &Forcing,
    opts: &SimulateOptions,
    warnings: &mut Vec<ResponseWarning>,
) -> Result<State, ResponseError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let (q0, v0, lambda_rate) = match &opts.initial {
        Initial::Rest => (vec![0.0; n], vec![0.0; n], vec![0.0; nl]),
        Initial::State { q, v } => {
            if q.len() != n || v.len() != n {
                return Err(ResponseError::InitialLength { got: q.len() + v.len(), n });
            }
            (q.clone(), v.clone(), vec![0.0; nl])
        }
        Initial::Mode { index, amplitude } => {
            let sol = solve().map_err(ResponseError::Options)?;
            let m = sol.modes.get(*index).ok_or(ResponseError::NoMode { index: *index, count: sol.modes.len() })?;
            let big = m.q.iter().copied().max_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap_or(faer::c64::new(1.0, 0.0));
            let scale = faer::c64::new(*amplitude, 0.0) / big;
            let s = faer::c64::new(m.eigenvalue[0], m.eigenvalue[1]);
            let q: Vec<f64> = m.q.iter().map(|x| (x * scale).re).collect();
            let v: Vec<f64> = m.q.iter().map(|x| (x * scale * s).re).collect();
            let ld: Vec<f64> = m.lambda.iter().map(|x| (x * scale * s).re).collect();
            (q, v, ld)
        }
    };
    let (mut f, mut r) = (vec![0.0; n], vec![0.0; nl]);
    // r, ṙ, r̈ at t = 0 (central differences of the prescribed functions).
    let d = 1e-2 * opts.dt;
    let (mut rp, mut rm) = (vec![0.0; nl], vec![0.0; nl]);
    let mut scratch = vec![0.0; n];
    forcing.eval(d, opts.forcing_omega, &mut scratch, &mut rp);
    forcing.eval(-d, opts.forcing_omega, &mut scratch, &mut rm);
    forcing.eval(0.0, opts.forcing_omega, &mut f, &mut r);
    if f.iter().chain(&r).chain(&rp).chain(&rm).any(|v| !v.is_finite()) {
        return Err(ResponseError::NonFinite { t: 0.0, what: "a load or a right-hand side".into() });
    }
    let r_dot: Vec<f64> = (0..nl).map(|i| (rp[i] - rm[i]) / (2.0 * d)).collect();
    let r_ddot: Vec<f64> = (0..nl).map(|i| (rp[i] - 2.0 * r[i] + rm[i]) / (d * d)).collect();
    let (mut a, mut b, mut c, r1, r2) = (dm(&sys.a), dm(&sys.b), dm(&sys.c), dm(&sys.r1), dm(&sys.r2));
    if let Some((at, blocks)) = frozen {
        for (m, blk) in [&mut a, &mut b, &mut c].into_iter().zip(blocks) {
            for (r, row) in blk.iter().enumerate() {
                for (k, v) in row.iter().enumerate() {
                    m[(at + r, at + k)] += v;
                }
            }
        }
    }
    let velocity: Vec<bool> = (0..nl).map(|i| r2.row(i).iter().any(|&v| v != 0.0)).collect();
    let geo: Vec<usize> = (0..nl).filter(|&i| !velocity[i]).collect();
    let vel: Vec<usize> = (0..nl).filter(|&i| velocity[i]).collect();
    let rows = |m: &DMatrix<f64>, idx: &[usize]| DMatrix::from_fn(idx.len(), n, |i, j| m[(idx[i], j)]);
    // q: position rows R1_g q = r_g.
    let g = rows(&r1, &geo);
    let q = project(&a, &g, &q0, &geo.iter().map(|&i| r[i]).collect::<Vec<_>>());
    // q̇: R1_g q̇ = ṙ_g and, for velocity rows, R2_d q̇ = r_d − R1_d q.
    let mut gv = DMatrix::zeros(nl, n);
    let mut rhs_v = vec![0.0; nl];
    for (k, &i) in geo.iter().chain(&vel).enumerate() {
        let qv = DVector::from_column_slice(&q);
        if velocity[i] {
            gv.row_mut(k).copy_from(&r2.row(i));
            rhs_v[k] = r[i] - (r1.row(i) * &qv)[0];
        } else {
            gv.row_mut(k).copy_from(&r1.row(i));
            rhs_v[k] = r_dot[i];
        }
    }
    let v = project(&a, &gv, &v0, &rhs_v);
    // Changes relative to the size of the whole state (q, q̇/ω_ref) in the
    // mass metric, so that a component that is itself ~0 is not measured
    // against rounding.
    let w_ref = (c.norm() / a.norm().max(1e-300)).sqrt().max(1e-300);
    let size = [a_norm(&a, &q0), a_norm(&a, &v0) / w_ref, a_norm(&a, &q), a_norm(&a, &v) / w_ref].into_iter().fold(0.0, f64::max);
    let rel = |x: &[f64], x0: &[f64], unit: f64| {
        let dx: Vec<f64> = x.iter().zip(x0).map(|(a, b)| a - b).collect();
        let d = a_norm(&a, &dx) / unit;
        if size > 0.0 {
            d / size
        } else {
            d
        }
    };
    let (dq, dv) = (rel(&q, &q0, 1.0), rel(&v, &v0, w_ref));
    // From rest the projection is the start itself (a driven condition
    // sets q(0) and q̇(0)): nothing to report.
    if (dq > 1e-8 || dv > 1e-8) && opts.initial != Initial::Rest {
        warnings.push(ResponseWarning::Projected { q: dq, v: dv });
    }
    // q̈, λ: Ã q̈ + R1ᵀλ = f − B̃ q̇ − C̃ q − R2ᵀλ̇, with R1_g q̈ = r̈_g and
    // R1_d q̇ + R2_d q̈ = ṙ_d.
    let (qv, vv) = (DVector::from_column_slice(&q), DVector::from_column_slice(&v));
    let ldv = DVector::from_column_slice(&lambda_rate);
    let top = DVector::from_column_slice(&f) - &b * &vv - &c * &qv - r2.transpose() * &ldv;
    let mut k = DMatrix::zeros(n + nl, n + nl);
    k.view_mut((0, 0), (n, n)).copy_from(&a);
    k.view_mut((0, n), (n, nl)).copy_from(&r1.transpose());
    let mut rhs = DVector::zeros(n + nl);
    rhs.rows_mut(0, n).copy_from(&top);
    for i in 0..nl {
        if velocity[i] {
            k.view_mut((n + i, 0), (1, n)).copy_from(&r2.row(i));
            rhs[n + i] = r_dot[i] - (r1.row(i) * &vv)[0];
        } else {
            k.view_mut((n + i, 0), (1, n)).copy_from(&r1.row(i));
            rhs[n + i] = r_ddot[i];
        }
    }
    let x = lstsq(k, rhs);
    let acc: Vec<f64> = x.rows(0, n).iter().copied().collect();
    let lambda: Vec<f64> = x.rows(n, nl).iter().copied().collect();
    Ok(State::new(0.0, q, v, acc, lambda, lambda_rate))
}

/// The energy ½q̇ᵀÃq̇ + ½qᵀC̃q with C̃ symmetrised.
fn energy(a: &DMatrix<f64>, c: &DMatrix<f64>, q: &[f64], v: &[f64]) -> f64 {
    let (qv, vv) = (DVector::from_column_slice(q), DVector::from_column_slice(v));
    0.5 * vv.dot(&(a * &vv)) + 0.5 * qv.dot(&(c * &qv))
}

/// The step a run to `t_end` takes for a step `dt` asked, and how many:
/// whole steps reach `t_end`, so the step is t_end / ceil(t_end / dt).
pub fn whole_steps(t_end: f64, dt: f64) -> (f64, f64) {
    let steps = (t_end / dt - 1e-9).ceil().max(1.0);
    (t_end / steps, steps)
}

/// Run a time response of `study` (Eq. 7 by [`alpha`]) with `probes`.
pub fn simulate(study: &Study, probes: &[Probe], opts: &SimulateOptions) -> Result<TimeHistory, ResponseError> {
    let (h, steps) = run_length(opts, study.system.n(), study.system.n_lambda(), probes.len())?;
    let forcing = Forcing::new(study).map_err(ResponseError::Forcing)?;
    let stepper = Stepper::for_study(study, h, Alpha::new(opts.rho_inf), opts.forcing_omega)?;
    let solve = || study.solve().map_err(|e| e.to_string());
    run(&study.system.folded(), None, &solve, &forcing, stepper, probes, opts, steps)
}

/// The step and the number of steps of a run, checked: positive times,
/// ρ∞ in [0, 1], at most 1e8 steps and a history that fits in memory, for a
/// system of `n` coordinates and `nl` multipliers with `probes` probes.
pub(crate) fn run_length(opts: &SimulateOptions, n: usize, nl: usize, probes: usize) -> Result<(f64, usize), ResponseError> {
    if !(opts.t_end > 0.0 && opts.t_end.is_finite()) {
        return Err(ResponseError::Options(format!("the end time {} s is not positive", opts.t_end)));
    }
    if !(opts.dt > 0.0 && opts.dt.is_finite()) {
        return Err(ResponseError::Options(format!("the time step {} s is not positive", opts.dt)));
    }
    if !(0.0..=1.0).contains(&opts.rho_inf) {
        return Err(ResponseError::Options(format!("rho_inf = {} is outside [0, 1]", opts.rho_inf)));
    }
    let (h, steps) = whole_steps(opts.t_end, opts.dt);
    if steps > 1e8 {
        return Err(ResponseError::TooManySteps { steps });
    }
    let steps = steps as usize;
    // The history holds q, q̇ and λ (and the probes) of every kept step:
    // refuse a run whose history would not fit in memory, before any work.
    let kept = steps / opts.every.max(1) + 2;
    let width = 2 * n + nl + probes + 2;
    if (kept as f64) * (width as f64) > MAX_HISTORY_VALUES as f64 {
        return Err(ResponseError::TooMuchHistory { kept, width, max: MAX_HISTORY_VALUES });
    }
    Ok((h, steps))
}

/// Integrate `sys` (folded) with `stepper` from the start `opts` gives;
/// `frozen` and `solve` as [`initial_state`]'s.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run(
    sys: &crate::constraints::System,
    frozen: Option<(usize, [[[f64; 2]; 2]; 3])>,
    solve: &dyn Fn() -> Result<crate::modal::Solution, String>,
    forcing: &Forcing,
    mut stepper: Stepper,
    probes: &[Probe],
    opts: &SimulateOptions,
    steps: usize,
) -> Result<TimeHistory, ResponseError> {
    let h = stepper.h();
    let mut warnings = Vec::new();
    let opts_h = SimulateOptions { dt: h, ..opts.clone() };
    let mut s = initial_state(sys, frozen, solve, forcing, &opts_h, &mut warnings)?;
    let (a, c) = (dm(&sys.a), dm(&sys.c));
    let c_sym = (&c + c.transpose()) * 0.5;
    let (n, nl) = (sys.n(), sys.n_lambda());
    let (mut f, mut r) = (vec![0.0; n], vec![0.0; nl]);
    let every = opts.every.max(1);
    let mut hist = TimeHistory {
        t: Vec::new(),
        q: Vec::new(),
        v: Vec::new(),
        lambda: Vec::new(),
        probes: vec![Vec::new(); probes.len()],
        dt: h,
        max_residual: 0.0,
        energy: Vec::new(),
        warnings: Vec::new(),
    };
    let keep = |hist: &mut TimeHistory, s: &State| {
        hist.t.push(s.t);
        hist.q.push(s.q.clone());
        hist.v.push(s.v.clone());
        hist.lambda.push(s.lambda.clone());
        for (p, out) in probes.iter().zip(hist.probes.iter_mut()) {
            out.push(p.value(&s.q, &s.v, &s.acc));
        }
        hist.energy.push(energy(&a, &c_sym, &s.q, &s.v));
    };
    forcing.eval(0.0, opts.forcing_omega, &mut f, &mut r);
    hist.max_residual = stepper.constraint_residual(&s, &r);
    let initial_nl = stepper.nonlinear_residual(&s, 0.0);
    if initial_nl > RESIDUAL_TOL {
        warnings.push(ResponseWarning::InitialNonlinear { residual: initial_nl });
    }
    let mut worst_t = 0.0;
    keep(&mut hist, &s);
    for k in 1..=steps {
        let t = k as f64 * h;
        forcing.eval(t, opts.forcing_omega, &mut f, &mut r);
        if f.iter().chain(&r).any(|v| !v.is_finite()) {
            return Err(ResponseError::NonFinite { t, what: "a load or a right-hand side".into() });
        }
        stepper.step(&mut s, &f, &r)?;
        s.t = t;
        if s.q.iter().chain(&s.lambda).any(|v| !v.is_finite()) {
            return Err(ResponseError::NonFinite { t, what: "the coordinates".into() });
        }
        let res = stepper.constraint_residual(&s, &r).max(stepper.nonlinear_residual(&s, t));
        if res > hist.max_residual {
            hist.max_residual = res;
            worst_t = t;
        }
        if k % every == 0 || k == steps {
            keep(&mut hist, &s);
        }
    }
    if hist.max_residual > RESIDUAL_TOL {
        warnings.push(ResponseWarning::Residual { max: hist.max_residual, t: worst_t });
    }
    hist.warnings = warnings;
    Ok(hist)
}
