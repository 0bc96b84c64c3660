//! Time, frequency and periodic response requests: their checks, their
//! defaults (the time step when none is given) and their notices, decided
//! once for every front end, over [`crate::response`].

use crate::error::Error;
use crate::front::modes::{hidden_artefacts, listed_index, solve};
use crate::front::notice::Notice;
use crate::modal::Kind;
use crate::response::{self, Forcing, Harmonic, Initial, ResponseError, ResponseWarning, SimulateOptions};
use crate::study::Study;

/// What is wrong with a response request.
#[derive(Debug, Clone, PartialEq)]
pub enum ResponseProblem {
    /// A load uses the forcing frequency `omega` and none was given.
    NeedsOmega { set: String },
    /// A listed mode to start from that does not exist (from 1).
    NoSuchStartMode { given: usize, listed: usize },
    /// Forcing frequencies that are negative or not finite.
    BadOmega,
    /// Harmonics of the rotor speed at rest.
    NoRotorSpeed,
    /// The response itself failed.
    Solve { set: String, error: ResponseError },
}

impl From<ResponseProblem> for Error {
    fn from(problem: ResponseProblem) -> Error {
        Error::Response { problem }
    }
}

/// Where a time response starts.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Start {
    /// At rest.
    #[default]
    Rest,
    /// In listed mode `k` (from 1, as `modes` lists them), its largest
    /// generalized coordinate `amplitude`.
    Mode { k: usize, amplitude: f64 },
    /// At q (and q̇).
    State { q: Vec<f64>, v: Vec<f64> },
}

/// A time response as asked.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateRequest {
    pub t_end: f64,
    /// The time step (None: [`default_step`]).
    pub dt: Option<f64>,
    pub rho_inf: f64,
    /// The forcing frequency of loads in `omega` (rad/s).
    pub omega: Option<f64>,
    pub start: Start,
    /// Keep every `every`-th step.
    pub every: usize,
    /// Number modes as listed with the artefact roots.
    pub show_artefacts: bool,
}

/// The largest generalized coordinate of a start from a mode, when none
/// is given.
pub const DEFAULT_AMPLITUDE: f64 = 1e-2;

/// The fraction of the shortest period among the lowest
/// [`DEFAULT_STEP_MODES`] blade modes that the default step is.
pub const DEFAULT_STEPS_PER_PERIOD: f64 = 50.0;

/// Fewer steps than this per period of a started mode or of the forcing
/// warn: the generalized-α scheme damps and shifts such a motion beyond
/// use (at 4.6 steps per period φ flips sign each step).
pub const MIN_STEPS_PER_PERIOD: f64 = 10.0;

/// How many of the lowest blade modes the default step resolves.
pub const DEFAULT_STEP_MODES: usize = 6;

/// The default time step of a run to `t_end`: 1/[`DEFAULT_STEPS_PER_PERIOD`]
/// of the shortest period among the lowest [`DEFAULT_STEP_MODES`] blade
/// modes (t_end/1000 without an oscillating mode), at most `t_end`.
pub fn default_step(study: &Study, t_end: f64) -> Result<f64, Error> {
    let sol = solve(study)?;
    let w = sol
        .modes
        .iter()
        .filter(|m| m.kind == Kind::Blade && m.eigenvalue[1] > 0.0)
        .take(DEFAULT_STEP_MODES)
        .map(|m| m.eigenvalue[1])
        .fold(0.0, f64::max);
    let dt = if w > 0.0 { 2.0 * std::f64::consts::PI / w / DEFAULT_STEPS_PER_PERIOD } else { t_end / 1000.0 };
    Ok(dt.min(t_end))
}

/// What has the period a time step must resolve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepFor {
    /// The listed mode (from 1) the run starts from.
    Mode { k: usize },
    /// The forcing frequency (rad/s) of loads in `omega`.
    Forcing { omega: f64 },
}

/// Whether a load or right-hand side depends on time or the forcing
/// frequency.
fn uses_time(study: &Study) -> bool {
    study.set.uses_time()
}

/// Whether a condition's right-hand side or a distributed load uses the
/// forcing frequency `omega`.
fn uses_forcing(study: &Study) -> bool {
    use crate::constraints::{BladeSym, Coef, Scalar};
    fn walk(s: &Scalar) -> bool {
        match s {
            Scalar::Blade(b) => *b == BladeSym::Forcing,
            Scalar::Num(_) | Scalar::Param(_) => false,
            Scalar::Neg(a) | Scalar::Call(_, a) => walk(a),
            Scalar::Bin(_, a, b) => walk(a) || walk(b),
        }
    }
    study.set.conditions.iter().any(|c| matches!(&c.rest, Coef::Ir(e) if walk(e)))
        || study.set.distributed.iter().any(|d| matches!(&d.value, Coef::Ir(e) if walk(e)))
}

impl SimulateRequest {
    /// The integrator's options for `study`, and the notices that go with
    /// them (the default step, hidden artefact roots when starting from a
    /// mode).
    pub fn prepare(&self, study: &Study) -> Result<(SimulateOptions, Vec<Notice>), Error> {
        let mut notices = Vec::new();
        if uses_forcing(study) && self.omega.is_none() {
            return Err(ResponseProblem::NeedsOmega { set: study.set.name.clone() }.into());
        }
        // The period a step must resolve, and what has it.
        let mut periods: Vec<(f64, StepFor)> = Vec::new();
        if let Some(w) = self.omega.filter(|w| *w > 0.0 && uses_time(study)) {
            periods.push((2.0 * std::f64::consts::PI / w, StepFor::Forcing { omega: w }));
        }
        let initial = match &self.start {
            Start::Rest => Initial::Rest,
            Start::State { q, v } => Initial::State { q: q.clone(), v: v.clone() },
            Start::Mode { k, amplitude } => {
                let sol = solve(study)?;
                notices.extend(hidden_artefacts(&sol.modes, self.show_artefacts));
                let index = listed_index(&sol, *k, self.show_artefacts).map_err(|e| match e {
                    Error::Request { problem: crate::error::RequestProblem::NoSuchMode { given, listed } } => {
                        ResponseProblem::NoSuchStartMode { given, listed }.into()
                    }
                    e => e,
                })?;
                let s = sol.modes[index].eigenvalue;
                let w = s[0].hypot(s[1]);
                if w > 0.0 {
                    periods.push((2.0 * std::f64::consts::PI / w, StepFor::Mode { k: *k }));
                }
                Initial::Mode { index, amplitude: *amplitude }
            }
        };
        // Whole steps reach t_end: the step run is t_end / ceil(t_end / dt)
        // (response::simulate).
        let run_step = |dt: f64| {
            let steps = (self.t_end / dt - 1e-9).ceil().max(1.0);
            (self.t_end / steps, steps)
        };
        let dt = match self.dt {
            Some(dt) => {
                let (run, steps) = run_step(dt);
                if (run - dt).abs() > 1e-12 * dt {
                    notices.push(Notice::StepShortened { given: dt, dt: run, steps });
                }
                dt
            }
            None => {
                let dt = default_step(study, self.t_end)?;
                let (run, steps) = run_step(dt);
                notices.push(Notice::DefaultStep { dt: run, steps });
                dt
            }
        };
        let run = run_step(dt).0;
        if let Some((period, what)) = periods.into_iter().min_by(|a, b| a.0.total_cmp(&b.0)) {
            if period / run < MIN_STEPS_PER_PERIOD {
                notices.push(Notice::StepCoarse { dt: run, period, what });
            }
        }
        let options = SimulateOptions {
            t_end: self.t_end,
            dt,
            rho_inf: self.rho_inf,
            forcing_omega: self.omega.unwrap_or(0.0),
            initial,
            every: self.every,
        };
        Ok((options, notices))
    }
}

/// A frequency or periodic response as asked.
#[derive(Debug, Clone, PartialEq)]
pub enum RespondRequest {
    /// At forcing frequencies (rad/s); `[0]` is the static response.
    Omega(Vec<f64>),
    /// At harmonics k of the rotor speed, for loads periodic in Ωt.
    Harmonics(Vec<usize>),
}

/// The part of the loads above the largest harmonic asked, relative,
/// above which a periodic response warns.
pub const HARMONICS_ABOVE: f64 = 1e-9;

impl RespondRequest {
    /// Solve the response of `study` ((iωE + F)X = G per frequency, or per
    /// harmonic), with its notices.
    pub fn run(&self, study: &Study) -> Result<(Vec<Harmonic>, Vec<Notice>), Error> {
        let set = study.set.name.clone();
        let fail = |error: ResponseError| Error::from(ResponseProblem::Solve { set: set.clone(), error });
        let forcing = Forcing::new(study).map_err(|e| fail(ResponseError::Forcing(e)))?;
        let mut notices = Vec::new();
        if forcing.is_constant() && !matches!(self, RespondRequest::Omega(w) if w.as_slice() == [0.0]) {
            notices.push(Notice::ConstantForcing { set: set.clone() });
        }
        let results = match self {
            RespondRequest::Omega(w) => {
                if w.iter().any(|&x| x.is_nan() || x < 0.0 || !x.is_finite()) {
                    return Err(ResponseProblem::BadOmega.into());
                }
                response::frequency_response(&study.system, &forcing, w).map_err(|e| fail(e.into()))?
            }
            RespondRequest::Harmonics(ks) => {
                let rotor = study.system.omega;
                if rotor <= 0.0 {
                    return Err(ResponseProblem::NoRotorSpeed.into());
                }
                let (h, above) = response::periodic_response(&study.system, &forcing, rotor, ks).map_err(|e| fail(e.into()))?;
                if above > HARMONICS_ABOVE {
                    notices.push(Notice::Response { set: set.clone(), warning: ResponseWarning::HarmonicsAbove { residual: above } });
                }
                h
            }
        };
        Ok((results, notices))
    }
}
