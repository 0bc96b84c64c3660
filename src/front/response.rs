//! Time, frequency and periodic response requests: their checks, their
//! defaults (the time step when none is given) and their notices, decided
//! once for every front end, over [`crate::response`].

use crate::error::Error;
use crate::front::modes::{hidden_artefacts, listed_index, solve};
use crate::front::notice::Notice;
use crate::front::problem::rotor_error;
use crate::modal::Kind;
use crate::response::{self, Forcing, Harmonic, Initial, ResponseError, ResponseWarning, SimulateOptions};
use crate::rotor::Rotor;
use crate::study::{Rungs, Study};
use faer::c64;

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
    /// ρ∞ = 1 (no numerical dissipation) with conditions nonlinear in field
    /// quantities: Newton's iteration does not converge there, the
    /// multipliers of natural conditions carrying a period-2h ripple.
    UndampedNonlinear { set: String },
    /// The response itself failed.
    Solve { set: String, error: ResponseError },
    /// A probe given twice (its name is its column's).
    ProbeTwice { text: String },
    /// Automatic coordinates with a start given as a state: q(0) is in the
    /// coordinates of one basis.
    AutoWithState,
}

impl From<ResponseProblem> for Error {
    fn from(problem: ResponseProblem) -> Error {
        Error::Response { problem }
    }
}

/// The probes `texts` (`Q@x=X`) compiled against `study`, in order; each
/// name once (it is a column's).
#[cfg(feature = "text")]
pub fn probes(study: &Study, texts: &[String]) -> Result<Vec<response::Probe>, Error> {
    let mut out: Vec<response::Probe> = Vec::new();
    for t in texts {
        let p = response::Probe::new(study, t).map_err(|error| Error::Probe { text: t.clone(), error })?;
        if out.iter().any(|q| q.name == p.name) {
            return Err(ResponseProblem::ProbeTwice { text: t.clone() }.into());
        }
        out.push(p);
    }
    Ok(out)
}

/// The probes `texts` compiled against `rotor` ([`response::Probe::on_rotor`]:
/// blade k's `Q[k]@x=X`, every blade's `Q@x=X` as one probe per blade, a
/// hub coordinate alone), in order; each name once.
#[cfg(feature = "text")]
pub fn rotor_probes(rotor: &Rotor, texts: &[String]) -> Result<Vec<response::Probe>, Error> {
    let mut out: Vec<response::Probe> = Vec::new();
    for t in texts {
        let ps = response::Probe::on_rotor(rotor, t).map_err(|error| Error::Probe { text: t.clone(), error })?;
        for p in ps {
            if out.iter().any(|q| q.name == p.name) {
                return Err(ResponseProblem::ProbeTwice { text: p.name.clone() }.into());
            }
            out.push(p);
        }
    }
    Ok(out)
}

/// Where a time response starts, as a front end names it: a mode by its
/// number in the listing (from 1, artefact roots hidden or shown as
/// asked). [`SimulateRequest::prepare`] resolves it to the solver's
/// [`Initial`], whose mode is an index into the solution; the two differ
/// exactly by that listing.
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
    Ok(step_of(&solve(study)?, t_end))
}

/// [`default_step`] from the modes `sol` (a blade's or a rotor's).
fn step_of(sol: &crate::modal::Solution, t_end: f64) -> f64 {
    let w = sol
        .modes
        .iter()
        .filter(|m| m.kind == Kind::Blade && m.eigenvalue[1] > 0.0)
        .take(DEFAULT_STEP_MODES)
        .map(|m| m.eigenvalue[1])
        .fold(0.0, f64::max);
    let dt = if w > 0.0 { 2.0 * std::f64::consts::PI / w / DEFAULT_STEPS_PER_PERIOD } else { t_end / 1000.0 };
    dt.min(t_end)
}

/// What has the period a time step must resolve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepFor {
    /// The listed mode (from 1) the run starts from.
    Mode { k: usize },
    /// The forcing frequency (rad/s) of loads in `omega`.
    Forcing { omega: f64 },
    /// A periodic rotor's coefficients, of period π/Ω at rotor speed
    /// `omega` (rad/s).
    Support { omega: f64 },
}

/// Whether a condition's right-hand side or a distributed load uses the
/// forcing frequency `omega`.
fn uses_forcing(study: &Study) -> bool {
    use crate::constraints::{BladeSym, Coef, Scalar};
    fn walk(s: &Scalar) -> bool {
        match s {
            Scalar::Blade(b) => *b == BladeSym::Forcing,
            Scalar::Num(_) | Scalar::Param(_) | Scalar::Azimuth { .. } => false,
            Scalar::Neg(a) | Scalar::Call(_, a) | Scalar::Table(a, _) => walk(a),
            Scalar::Bin(_, a, b) => walk(a) || walk(b),
        }
    }
    study.set.conditions.iter().any(|c| matches!(&c.rest, Coef::Ir(e) if walk(e)))
        || study.set.distributed.iter().any(|d| matches!(&d.value, Coef::Ir(e) if walk(e)))
}

impl SimulateRequest {
    /// The highest frequency the run must carry (rad/s): the forcing
    /// frequency of loads in t, and the started mode's |s|; from rest or a
    /// given state with neither, the highest of the lowest
    /// [`DEFAULT_STEP_MODES`] blade modes (those the default step
    /// resolves).
    pub fn omega_max(&self, study: &Study) -> Result<f64, Error> {
        let sol = solve(study)?;
        let mut top: f64 = self.omega.filter(|w| *w > 0.0 && study.set.uses_time()).unwrap_or(0.0);
        if let Start::Mode { k, .. } = &self.start {
            if let Ok(i) = listed_index(&sol, *k, self.show_artefacts) {
                let s = sol.modes[i].eigenvalue;
                top = top.max(s[0].hypot(s[1]));
            }
        }
        if top == 0.0 {
            top =
                sol.modes.iter().filter(|m| m.kind == Kind::Blade).take(DEFAULT_STEP_MODES).map(|m| m.frequency_rad_s).fold(0.0, f64::max);
        }
        Ok(top)
    }

    /// The study to run, with every blade mode up to [`BAND_FACTOR`] ×
    /// [`Self::omega_max`] resolved to `tol` ([`resolve_band`]; the
    /// series grown with `auto`, a warning otherwise when they are not).
    pub fn resolve(&self, study: Study, auto: bool, tol: Option<f64>) -> Result<(Study, Vec<Notice>), Error> {
        let omega_max = self.omega_max(&study)?;
        let tol = tol.unwrap_or(crate::front::modes::DEFAULT_TOL);
        let (study, _, notice) = resolve_band(study, omega_max, auto, tol)?;
        Ok((study, notice.into_iter().collect()))
    }

    /// The integrator's options for `study`, and the notices that go with
    /// them (the default step, hidden artefact roots when starting from a
    /// mode).
    pub fn prepare(&self, study: &Study) -> Result<(SimulateOptions, Vec<Notice>), Error> {
        self.prepare_on(study, &|| solve(study), None)
    }

    /// [`Self::prepare`] for a rotor: its modes ([`Rotor::solve`]) number
    /// a start from a mode and set the default step; a periodic rotor's
    /// coefficients (period π/Ω) are a period the step resolves too, as a
    /// mode's is.
    pub fn prepare_rotor(&self, rotor: &Rotor) -> Result<(SimulateOptions, Vec<Notice>), Error> {
        let om = rotor.blade.system.omega;
        let support = rotor.periodic().then(|| (std::f64::consts::PI / om, StepFor::Support { omega: om }));
        self.prepare_on(&rotor.blade, &|| rotor.solve().map_err(|e| rotor_error(&rotor.blade.set, e)), support)
    }

    /// [`Self::prepare`] with the modes from `modes` (solved once, when a
    /// start from a mode or the default step asks for them), the loads and
    /// conditions of `study`'s set, and `coefficients`, the period of
    /// periodic coefficients (and what has it), which the default step
    /// resolves as it does a mode's.
    fn prepare_on(
        &self,
        study: &Study,
        modes: &dyn Fn() -> Result<crate::modal::Solution, Error>,
        coefficients: Option<(f64, StepFor)>,
    ) -> Result<(SimulateOptions, Vec<Notice>), Error> {
        let mut notices = Vec::new();
        if self.rho_inf >= 1.0 && !study.set.nonlinear().is_empty() {
            return Err(ResponseProblem::UndampedNonlinear { set: study.set.name.clone() }.into());
        }
        if uses_forcing(study) && self.omega.is_none() {
            return Err(ResponseProblem::NeedsOmega { set: study.set.name.clone() }.into());
        }
        let solved = std::cell::OnceCell::new();
        let sol = || -> Result<&crate::modal::Solution, Error> {
            if solved.get().is_none() {
                let _ = solved.set(modes()?);
            }
            Ok(solved.get().expect("set above"))
        };
        // The period a step must resolve, and what has it.
        let mut periods: Vec<(f64, StepFor)> = coefficients.into_iter().collect();
        if let Some(w) = self.omega.filter(|w| *w > 0.0 && study.set.uses_time()) {
            periods.push((2.0 * std::f64::consts::PI / w, StepFor::Forcing { omega: w }));
        }
        let initial = match &self.start {
            Start::Rest => Initial::Rest,
            Start::State { q, v } => Initial::State { q: q.clone(), v: v.clone() },
            Start::Mode { k, amplitude } => {
                let sol = sol()?;
                notices.extend(hidden_artefacts(&sol.modes, self.show_artefacts));
                let index = listed_index(sol, *k, self.show_artefacts).map_err(|e| match e {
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
        // The step run is response::whole_steps's.
        let mut support_step = false;
        let dt = match self.dt {
            Some(dt) => dt,
            None => {
                let of_modes = step_of(sol()?, self.t_end);
                let of_support = coefficients.map_or(f64::INFINITY, |(p, _)| p / DEFAULT_STEPS_PER_PERIOD);
                support_step = of_support < of_modes;
                of_modes.min(of_support)
            }
        };
        let (run, steps) = response::whole_steps(self.t_end, dt);
        match self.dt {
            Some(given) if (run - given).abs() > 1e-12 * given => notices.push(Notice::StepShortened { given, dt: run, steps }),
            Some(_) => {}
            None => notices.push(Notice::DefaultStep { dt: run, steps, support: support_step }),
        }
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

/// The frequencies [`RespondRequest::resolve`] compares bases at, at most.
const CHECKED: usize = 100;

/// A response's columns at one basis ([`RespondRequest::resolve`]).
struct Columns {
    coordinates: crate::model::blade::Coordinates,
    omegas: Vec<f64>,
    columns: Vec<(response::table::Column, Vec<c64>)>,
}

/// A frequency response must resolve every mode up to this many times the
/// highest frequency asked: the modes just above the band shape it too.
pub const BAND_FACTOR: f64 = 1.5;

/// `study` with every blade mode up to [`BAND_FACTOR`] × `omega_max`
/// resolved to `tol`: each has an error estimate within `tol` against the
/// [`Study::refined`] basis, and that basis has no mode there that this one
/// lacks (the fifth flap mode of a 5-per-series blade). With `auto` the
/// series grow until it holds, to the cap; otherwise, or at the cap, the
/// notice says which mode is not resolved. Also the blade modes'
/// frequencies of the study returned (rad/s).
pub fn resolve_band(study: Study, omega_max: f64, auto: bool, tol: f64) -> Result<(Study, Vec<f64>, Option<Notice>), Error> {
    let sol = solve(&study)?;
    let (rungs, modes, notice) = band_on(Rungs::new(study, sol), omega_max, auto, tol)?;
    Ok((rungs.into_current().0, modes, notice))
}

/// What [`band_on`] gives: the solves stepped up as far as it went, the
/// blade modes' frequencies there, and the notice of an unresolved band.
type Banded = (Rungs<Study>, Vec<f64>, Option<Notice>);

/// [`resolve_band`] on the solves of `rungs` (each count built and solved
/// once).
fn band_on(mut rungs: Rungs<Study>, omega_max: f64, auto: bool, tol: f64) -> Result<Banded, Error> {
    let top = BAND_FACTOR * omega_max;
    // A root is in the band by |s|: an overdamped root (a hinge damper's,
    // s = −127 1/s) shapes the response as much as an oscillating one.
    let size = |m: &crate::modal::Mode| m.eigenvalue[0].hypot(m.eigenvalue[1]);
    let band = |sol: &crate::modal::Solution| -> Vec<f64> {
        sol.modes.iter().filter(|m| m.kind == Kind::Blade && size(m) <= top).map(size).collect()
    };
    // The unresolved mode of the last basis that had a finer one: what is
    // reported at the cap, where there is none to estimate against.
    let mut last: Option<(f64, Option<f64>, usize)> = None;
    loop {
        // The first finer solve serves both the estimates and the band's
        // count. A first finer solve that fails leaves the modes without
        // estimates.
        let est = rungs.estimates().ok().flatten();
        let ((p, sol), fine) = (rungs.current(), rungs.at(1).map(|(_, f)| f));
        let mut first_unresolved = sol
            .modes
            .iter()
            .enumerate()
            .filter(|(_, m)| m.kind == Kind::Blade && size(m) <= top)
            .map(|(i, m)| (size(m), est.as_ref().and_then(|e| e.per_mode.get(i).copied().flatten())))
            .find(|(_, e)| e.is_none_or(|e| e > tol));
        let capped = Study::refined(p.blade.coordinates).is_none();
        if capped {
            // At the cap there is no finer basis: the last estimate stands,
            // or nothing is known to be unresolved.
            first_unresolved = last.map(|(m, e, _)| (m, e));
        }
        if first_unresolved.is_none() {
            if let Some(fine) = fine {
                let (coarse, fine) = (band(sol), band(fine));
                if fine.len() > coarse.len() {
                    let missing = fine.iter().copied().find(|f| !coarse.iter().any(|g| (g - f).abs() <= 1e-2 * f.abs()));
                    first_unresolved = Some((missing.unwrap_or(fine[coarse.len()]), None));
                }
            }
        }
        let Some((mode, estimate)) = first_unresolved else {
            let modes = sol.modes.iter().filter(|m| m.kind == Kind::Blade).map(|m| m.frequency_rad_s).collect();
            return Ok((rungs, modes, None));
        };
        let per_series = match (capped, last) {
            (true, Some((_, _, per))) => per,
            _ => p.blade.coordinates.flap,
        };
        if !capped {
            last = Some((mode, estimate, per_series));
        }
        if !(auto && climb(&mut rungs)?) {
            let set = rungs.current().0.set.name.clone();
            let notice = Notice::BandUnresolved { set, omega_max, mode, estimate, tol, per_series, capped: auto };
            return Ok((rungs, Vec::new(), Some(notice)));
        }
    }
}

/// [`Rungs::climb`] with the study's error rendered with its conditions.
fn climb(rungs: &mut Rungs<Study>) -> Result<bool, Error> {
    rungs.climb().map_err(|e| crate::front::problem::study_error(&rungs.current().0.set, e))
}

impl RespondRequest {
    /// The highest forcing frequency asked (rad/s): the largest ω, or the
    /// largest harmonic times the rotor speed.
    pub fn omega_max(&self, study: &Study) -> f64 {
        match self {
            RespondRequest::Omega(w) => w.iter().copied().fold(0.0, f64::max),
            RespondRequest::Harmonics(ks) => ks.iter().copied().max().unwrap_or(0) as f64 * study.system.omega,
        }
    }

    /// The study to respond with, resolved to `tol`
    /// ([`crate::front::modes::DEFAULT_TOL`] when None) in two ways:
    ///
    /// - every blade mode up to [`BAND_FACTOR`] times [`Self::omega_max`]
    ///   has an error estimate within `tol`, and a finer basis has no mode
    ///   there that this one lacks;
    /// - the response itself (every probe of `probes` and every multiplier)
    ///   has an estimated error of at most `tol`, relative (the modes'
    ///   estimate from two finer bases, entry by entry), at
    ///   every frequency asked except within 1 % of a mode (where the
    ///   modes' estimates govern) and at near-zeros of the column (below 2 %
    ///   of its median amplitude): it converges more slowly than the modes,
    ///   since no basis function carries the load's shear.
    ///
    /// With `auto` the series grow until both hold (to the cap); otherwise,
    /// or at the cap, a warning says which does not.
    pub fn resolve(&self, study: Study, probes: &[String], auto: bool, tol: Option<f64>) -> Result<(Study, Vec<Notice>), Error> {
        let tol = tol.unwrap_or(crate::front::modes::DEFAULT_TOL);
        let omega_max = self.omega_max(&study);
        // A static response (ω = 0) has no band of modes; its own change is
        // still checked.
        // Each count's study built and solved once, for the band's check and
        // the response's.
        let sol = solve(&study)?;
        let mut rungs = Rungs::new(study, sol);
        // The finer bases' responses of the last check: the next check's
        // own when the series grow to them.
        let mut fine_columns: Vec<Columns> = Vec::new();
        // The change of the last basis that had a finer one: what is
        // reported at the cap.
        let mut last: Option<(f64, usize)> = None;
        loop {
            let (r, modes, band) = band_on(rungs, omega_max, auto, tol)?;
            rungs = r;
            if let Some(notice) = band {
                return Ok((rungs.into_current().0, vec![notice]));
            }
            let per_series = rungs.current().0.blade.coordinates.flap;
            let (change, per_series) = match (self.response_change(&rungs, probes, &modes, &mut fine_columns)?, last) {
                (Some(c), _) => (c, per_series),
                (None, Some(l)) => l,
                (None, None) => return Ok((rungs.into_current().0, Vec::new())),
            };
            if change <= tol {
                return Ok((rungs.into_current().0, Vec::new()));
            }
            last = Some((change, per_series));
            if !(auto && climb(&mut rungs)?) {
                let p = rungs.into_current().0;
                let notice = Notice::ResponseUnresolved { set: p.set.name.clone(), change, tol, per_series, capped: auto };
                return Ok((p, vec![notice]));
            }
        }
    }

    /// The largest estimated relative error of the response of `study`
    /// (probes of `probes` that parse, and multipliers), away from the
    /// `modes` (rad/s) and from each column's near-zeros ([`Self::resolve`]):
    /// per entry, the estimate of the modes' [`ErrorEstimates`] from its
    /// value at the [`Study::refined`] basis and at the refinement of that
    /// (the change alone where only one fits under the cap); None at the
    /// cap. `cache` keeps the finer bases' columns for the next check.
    ///
    /// [`ErrorEstimates`]: crate::study::ErrorEstimates
    fn response_change(
        &self,
        rungs: &Rungs<Study>,
        probes: &[String],
        modes: &[f64],
        cache: &mut Vec<Columns>,
    ) -> Result<Option<f64>, Error> {
        let study = rungs.current().0;
        let Some(c) = Study::refined(study.blade.coordinates) else { return Ok(None) };
        let c2 = Study::refined(c);
        // The finer studies: those the band's check built (each count once).
        let built: Vec<&Study> = (1..=2).filter_map(|k| rungs.at(k).map(|(s, _)| s)).collect();
        // At most CHECKED frequencies, spread over those asked (the last
        // among them): the change varies smoothly between them.
        let checked = match self {
            RespondRequest::Omega(w) if w.len() > CHECKED => {
                RespondRequest::Omega((0..CHECKED).map(|i| w[i * (w.len() - 1) / (CHECKED - 1)]).collect())
            }
            r => r.clone(),
        };
        let columns = |s: &Study| -> Result<Columns, Error> {
            // Probes are text: without the parser only the multipliers count.
            #[cfg(feature = "text")]
            let probes: Vec<response::Probe> = probes.iter().filter_map(|t| response::Probe::new(s, t).ok()).collect();
            #[cfg(not(feature = "text"))]
            let probes: Vec<response::Probe> = {
                let _ = probes;
                Vec::new()
            };
            let (results, _) = checked.run(s)?;
            let omegas = results.iter().map(|h| h.omega).collect();
            Ok(Columns { coordinates: s.blade.coordinates, omegas, columns: response::table::harmonic_table(s, &probes, &results) })
        };
        let mut at = |c: crate::model::blade::Coordinates| -> Result<Columns, Error> {
            match cache.iter().position(|k| k.coordinates == c) {
                Some(i) => Ok(cache.swap_remove(i)),
                None if c == study.blade.coordinates => columns(study),
                None => match built.iter().find(|s| s.blade.coordinates == c) {
                    Some(s) => columns(s),
                    None => columns(&study.with_coordinates(c).map_err(|e| crate::front::problem::study_error(&study.set, e))?),
                },
            }
        };
        let coarse = at(study.blade.coordinates)?;
        let fine = at(c)?;
        let finer = match c2 {
            Some(c2) => Some(at(c2)?),
            None => None,
        };
        let n = [study.blade.coordinates, c, c2.unwrap_or(c)].map(crate::study::per_series);
        let (omegas, a, b) = (&coarse.omegas, &coarse.columns, &fine.columns);
        let away = |w: f64| modes.iter().all(|f| (w - f).abs() > 1e-2 * f);
        let mut worst = 0.0f64;
        for (k, ((_, x), (_, y))) in a.iter().zip(b).enumerate() {
            let mut amps: Vec<f64> = y.iter().map(|z| z.norm()).collect();
            amps.sort_by(f64::total_cmp);
            let floor = 2e-2 * amps.get(amps.len() / 2).copied().unwrap_or(0.0);
            let z = finer.as_ref().map(|f| &f.columns[k].1);
            for (i, ((p, q), &w)) in x.iter().zip(y).zip(omegas).enumerate() {
                if away(w) && q.norm() > floor && q.norm() > 0.0 {
                    let d1 = (p - q).norm() / q.norm();
                    let d2 = z.map(|z| if z[i].norm() > 0.0 { (q - z[i]).norm() / z[i].norm() } else { (q - z[i]).norm() });
                    worst = worst.max(crate::study::estimate(d1, d2, n));
                }
            }
        }
        cache.clear();
        cache.push(fine);
        cache.extend(finer);
        Ok(Some(worst))
    }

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
