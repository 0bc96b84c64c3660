//! A whole problem: a blade, a condition set and parameter overrides,
//! assembled once (Eqs. 1, 2, 16–18) and solved for its modes (Eq. 28).
//! Front ends (the command line, the Python bindings) build a [`Study`]
//! and render what it returns; it never prints. Its warnings are values
//! ([`Study::warnings`], [`Solution::warnings`]) and its errors are typed
//! ([`StudyError`]), each naming the conditions involved by index into
//! [`ConstraintSet::conditions`].

use crate::constraints::assemble::{DroppedRow, NegativeRate};
use crate::constraints::{assemble, AssembleError, BindError, ConstraintSet, System};
use crate::modal::{self, EigenError, Options, Solution};
use crate::model::blade::Coordinates;
use crate::model::{Blade, DofMap, StructuralModel};

/// Everything a solve needs, built once.
#[derive(Debug, Clone)]
pub struct Study {
    pub blade: Blade,
    pub model: StructuralModel,
    pub set: ConstraintSet,
    /// Parameter values, in the order of [`ConstraintSet::params`].
    pub params: Vec<f64>,
    pub system: System,
    pub options: Options,
}

/// A warning of the assembly, about one condition or load.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyWarning {
    /// A condition whose row vanished and was left out.
    Dropped(DroppedRow),
    /// A spring, damper or mass load with a negative rate.
    NegativeRate(NegativeRate),
    /// Families whose root motion (the rigid coordinate of the series: the
    /// root slope of v and w, the root pitch of phi) no condition, spring,
    /// damper or mass touches: the conditions imply a free hinge there.
    /// An empty set is free in all three, not a cantilever.
    FreeRoot(Vec<modal::Family>),
}

impl StudyWarning {
    /// The warning as one line, located at its condition
    /// (`NAME:LINE:COL: …`), as every front end shows it (the command line
    /// prefixes `warning: `).
    pub fn describe(&self, set: &ConstraintSet) -> String {
        self.describe_named(&set.name, self.on_joint(set))
    }

    /// Whether the warning is a negative rate on a joint's jump.
    pub fn on_joint(&self, set: &ConstraintSet) -> bool {
        match self {
            StudyWarning::NegativeRate(r) => matches!(
                set.conditions[r.condition].kind,
                crate::constraints::ConditionKind::Load { target } if target.side == crate::constraints::Side::Jump
            ),
            _ => false,
        }
    }

    /// [`Self::describe`] for the set named `name`, with `on_joint` from
    /// [`Self::on_joint`].
    pub fn describe_named(&self, name: &str, on_joint: bool) -> String {
        match self {
            StudyWarning::Dropped(d) => {
                let o = &d.origin;
                let why = if d.coefficients_vanish {
                    "has all coefficients zero at these parameter values"
                } else {
                    "is satisfied by the basis (its row of [R1 R2] is zero)"
                };
                format!("{name}:{}:{}: `{}` {why} and was dropped", o.line, o.col, o.text)
            }
            StudyWarning::NegativeRate(r) => {
                let o = &r.origin;
                // On a joint, the natural condition of the sugar holds the
                // jump to the moment, which in a truncated series can hide
                // the divergence a negative spring causes (docs/joints.md).
                format!(
                    "{name}:{}:{}: `{}`: negative {} rate ({}) may destabilise the blade{}",
                    o.line,
                    o.col,
                    o.text,
                    r.what,
                    auxblade_grammar::diag::fmt_g(r.rate),
                    if on_joint {
                        "; on a joint, its natural condition can hide a divergence in a truncated series: compare with the bare `release` form and more coordinates"
                    } else {
                        ""
                    }
                )
            }
            StudyWarning::FreeRoot(free) => {
                let names: Vec<&str> = free.iter().map(|f| if *f == modal::Family::Torsion { "pitch" } else { f.name() }).collect();
                let list = match names.as_slice() {
                    [a] => a.to_string(),
                    [a, b] => format!("{a} and {b}"),
                    _ => format!("{} and {}", names[..names.len() - 1].join(", "), names[names.len() - 1]),
                };
                let hinges = if names.len() == 1 { "hinge" } else { "hinges" };
                format!(
                    "{name}: nothing restrains {list} at the root, so the conditions imply free {list} {hinges} there (x = 0); a hingeless (cantilever) blade needs `v' = 0`, `w' = 0` and `phi = 0` at x = 0 (examples/constraints/cantilever.aux)"
                )
            }
        }
    }
}

/// Why a study could not be built or solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// A parameter override names no parameter, or a parameter has no value.
    #[error(transparent)]
    Bind(#[from] BindError),
    /// A condition cannot be assembled against this blade.
    #[error(transparent)]
    Assemble(#[from] AssembleError),
    /// The eigen solve failed. For dependent rows, `dependent` lists the
    /// conditions involved (indices into [`ConstraintSet::conditions`]).
    #[error("{error}")]
    Eigen { error: EigenError, dependent: Vec<usize> },
}

/// The estimated discretisation error of each mode of a solve, relative
/// (|Δs|/|s|), from the same problem solved again with
/// [`refined`](Self::refined) coordinates and, where the cap allows, with
/// [`finer`](Self::finer) ones (each [`Study::refined`] of the last):
///
/// ```text
/// e₀ ≈ F·(d₁ + d₂ / (1 − (N₁/N₂)^p)),   d₁ = |s₀ − s₁|/|s₁|,  d₂ = |s₁ − s₂|/|s₂|,
/// ```
///
/// sᵢ the matching mode at Nᵢ per series. d₁ is the change to the finer
/// basis; the rest is the finer basis's own error, Richardson's estimate of
/// it from d₂ with the rate p that d₁/d₂ shows for errors ∝ N^−p:
/// (N₀^−p − N₁^−p)/(N₁^−p − N₂^−p) = d₁/d₂, p in [[`SLOWEST_RATE`], 60]
/// (the slowest where d₁/d₂ shows no convergence, where the series has not
/// settled). F = [`ESTIMATE_SAFETY`]. With two solves only (the finer at the
/// cap), e₀ ≈ F·d₁/(1 − (N₀/N₁)^p) at the slowest rate.
///
/// The change alone, d₁, bounds the error from below (the frequencies of
/// an undamped blade converge from above in a Ritz basis) and flatters it,
/// most where the series stalls; this estimate is 1.3–4.6 times the error
/// on the 246 modes of docs/verification.md ("Error estimates").
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorEstimates {
    /// The coordinate counts of the first finer solve.
    pub refined: Coordinates,
    /// The coordinate counts of the second, None at the cap.
    pub finer: Option<Coordinates>,
    /// Per mode of the solution, in its order; None where no mode of the
    /// same kind and family was left to match.
    pub per_mode: Vec<Option<f64>>,
}

/// True when mode `m` is reported unstable (Re s > 0 beyond rounding,
/// [`modal::Mode::stable`] false) but its real part is within its estimated
/// discretisation error `estimate` (|Δs|/|s|, [`ErrorEstimates`]): Re s ≤
/// estimate·|s|. Its instability is then not resolved at these coordinate
/// counts: a damped natural condition in a coarse series can put a lightly
/// damped mode on either side of the axis (docs/joints.md). Front ends say
/// so rather than let the verdict stand.
pub fn instability_unresolved(m: &modal::Mode, estimate: f64) -> bool {
    let re = m.eigenvalue[0];
    !m.stable && m.kind == modal::Kind::Blade && re > 0.0 && re <= estimate * re.hypot(m.eigenvalue[1])
}

impl Study {
    /// The same problem with other coordinate counts: A, B, C and the rows
    /// rebuilt (Eqs. 1, 2), the parameters and rotor speed kept.
    pub fn with_coordinates(&self, c: Coordinates) -> Result<Study, StudyError> {
        self.with_blade(self.blade.with_coordinates(c))
    }

    /// The same conditions, parameters and rotor speed on another blade:
    /// A, B, C and the rows rebuilt (Eqs. 1, 2).
    pub fn with_blade(&self, blade: Blade) -> Result<Study, StudyError> {
        let model = assemble::jointed(&StructuralModel::new(&blade), &self.set, &self.params)?.into_owned();
        let system = assemble(&model, self.system.omega, &self.set, &self.params)?;
        Ok(Study { blade, model, set: self.set.clone(), params: self.params.clone(), system, options: self.options })
    }

    /// The counts of the reference solve of [`Self::error_estimates`]: each
    /// series grows by half, by at least 3, up to
    /// [`Coordinates::MAX_PER_SERIES`]. None when every series is at the cap.
    pub fn refined(c: Coordinates) -> Option<Coordinates> {
        let up = |n: usize| (n + (n / 2).max(3)).min(Coordinates::MAX_PER_SERIES);
        let r = Coordinates { lag: up(c.lag), flap: up(c.flap), torsion: up(c.torsion), ..c };
        (r != c).then_some(r)
    }

    /// Estimate each mode's discretisation error ([`ErrorEstimates`]) by
    /// solves with [`Self::refined`] coordinates and with the refinement of
    /// those. Modes are matched in order, each to the nearest unmatched mode
    /// of the same kind and family. None when the series are already at the
    /// cap; the second solve's failure leaves the estimate of two.
    pub fn error_estimates(&self, sol: &Solution) -> Result<Option<ErrorEstimates>, StudyError> {
        Rungs::new(self.clone(), sol.clone()).estimates()
    }
}

/// What an estimate solves at growing coordinate counts: a blade's study,
/// or a rotor of such blades.
pub trait Rung: Sized {
    type Error;
    /// Its coordinate counts.
    fn coordinates(&self) -> Coordinates;
    /// Its modes.
    fn solve_modes(&self) -> Result<Solution, Self::Error>;
    /// The same problem with counts `c` (its model built again).
    fn with_counts(&self, c: Coordinates) -> Result<Self, Self::Error>;
    /// Its modes' estimates from the solves of `ladder`.
    fn pair(sol: &Solution, ladder: &Ladder<'_>) -> ErrorEstimates;
}

impl Rung for Study {
    type Error = StudyError;
    fn coordinates(&self) -> Coordinates {
        self.blade.coordinates
    }
    fn solve_modes(&self) -> Result<Solution, StudyError> {
        self.solve()
    }
    fn with_counts(&self, c: Coordinates) -> Result<Study, StudyError> {
        self.with_coordinates(c)
    }
    fn pair(sol: &Solution, ladder: &Ladder<'_>) -> ErrorEstimates {
        ErrorEstimates::against(sol, ladder)
    }
}

/// A problem solved at its own counts and, as an estimate needs them, at
/// each [`Study::refined`] step above ([`ErrorEstimates`]): each count's
/// problem built and solved once, so that growing the series to the next
/// step ([`Self::climb`]) reuses the two solves above it and adds one.
pub struct Rungs<S: Rung> {
    /// The problem at its counts, then each step up as far as built, with
    /// its solve (None until solved).
    rungs: Vec<(S, Option<Solution>)>,
}

impl<S: Rung> Rungs<S> {
    /// The problem `at` and its solve `sol`.
    pub fn new(at: S, sol: Solution) -> Rungs<S> {
        Rungs { rungs: vec![(at, Some(sol))] }
    }

    /// The problem at its counts and its modes.
    pub fn current(&self) -> (&S, &Solution) {
        let (s, sol) = &self.rungs[0];
        (s, sol.as_ref().expect("the current problem is solved"))
    }

    /// Step `k` above the problem (0: the problem itself) and its solve,
    /// where it has been built and solved.
    pub fn at(&self, k: usize) -> Option<(&S, &Solution)> {
        self.rungs.get(k).and_then(|(s, sol)| sol.as_ref().map(|sol| (s, sol)))
    }

    /// Build and solve step `k` above the problem (1 or 2) if it has not
    /// been: Ok(false) at the cap.
    fn step(&mut self, k: usize) -> Result<bool, S::Error> {
        while self.rungs.len() <= k {
            let last = &self.rungs[self.rungs.len() - 1].0;
            let Some(c) = Study::refined(last.coordinates()) else { return Ok(false) };
            let next = last.with_counts(c)?;
            self.rungs.push((next, None));
        }
        if self.rungs[k].1.is_none() {
            let sol = self.rungs[k].0.solve_modes();
            match sol {
                Ok(sol) => self.rungs[k].1 = Some(sol),
                Err(e) => {
                    self.rungs.truncate(k);
                    return Err(e);
                }
            }
        }
        Ok(true)
    }

    /// The current modes' estimates ([`ErrorEstimates`]): None at the cap,
    /// the first finer solve's error where it fails; the second's failure
    /// leaves the estimate of two solves.
    pub fn estimates(&mut self) -> Result<Option<ErrorEstimates>, S::Error> {
        if !self.step(1)? {
            return Ok(None);
        }
        let two = matches!(self.step(2), Ok(true));
        let solved = |k: usize| self.rungs[k].1.as_ref().map(|sol| (sol, self.rungs[k].0.coordinates()));
        let fine = solved(1).expect("step 1 is solved");
        let ladder = Ladder { at: self.rungs[0].0.coordinates(), fine, finer: if two { solved(2) } else { None } };
        Ok(Some(S::pair(self.current().1, &ladder)))
    }

    /// Grow the series one step: the problem at the next counts becomes the
    /// current one, solved (its model and solve kept from the last
    /// estimate, or made now). False at the cap.
    pub fn climb(&mut self) -> Result<bool, S::Error> {
        let Some(c) = Study::refined(self.rungs[0].0.coordinates()) else { return Ok(false) };
        if self.rungs.len() < 2 {
            let next = self.rungs[0].0.with_counts(c)?;
            self.rungs.push((next, None));
        }
        self.rungs.remove(0);
        if self.rungs[0].1.is_none() {
            let sol = self.rungs[0].0.solve_modes()?;
            self.rungs[0].1 = Some(sol);
        }
        Ok(true)
    }

    /// The problem at its counts, and its modes.
    pub fn into_current(mut self) -> (S, Solution) {
        let (s, sol) = self.rungs.swap_remove(0);
        (s, sol.expect("the current problem is solved"))
    }
}

/// The factor F on the estimate of [`ErrorEstimates`] (the measured ratio
/// to the error without it: 0.65–2.3).
pub const ESTIMATE_SAFETY: f64 = 2.0;

/// The slowest convergence [`ErrorEstimates`] assumes, errors ∝ N^−p with
/// p = 1: the rate where the solves show none.
pub const SLOWEST_RATE: f64 = 1.0;

/// The fastest rate fitted (beyond it the finer basis's error is nil).
const FASTEST_RATE: f64 = 60.0;

/// The solves an estimate is taken against: the problem's own coordinate
/// counts, the first finer solve and its counts, and the second, where the
/// cap allows one.
#[derive(Debug, Clone, Copy)]
pub struct Ladder<'a> {
    pub at: Coordinates,
    pub fine: (&'a Solution, Coordinates),
    pub finer: Option<(&'a Solution, Coordinates)>,
}

/// The count per series that sets a basis's resolution: its largest.
pub(crate) fn per_series(c: Coordinates) -> f64 {
    c.lag.max(c.flap).max(c.torsion) as f64
}

/// e₀ of [`ErrorEstimates`] from d₁ and, with a second finer solve, d₂
/// (`n`: the three counts per series; the third unused without d₂).
pub(crate) fn estimate(d1: f64, d2: Option<f64>, n: [f64; 3]) -> f64 {
    let [n0, n1, n2] = n;
    let Some(d2) = d2 else {
        return ESTIMATE_SAFETY * d1 / (1.0 - (n0 / n1).powf(SLOWEST_RATE));
    };
    // (N₀^−p − N₁^−p)/(N₁^−p − N₂^−p) grows with p: bisection for the
    // rate d₁/d₂ shows, within [SLOWEST_RATE, FASTEST_RATE].
    let g = |p: f64| (n0.powf(-p) - n1.powf(-p)) / (n1.powf(-p) - n2.powf(-p));
    let p = if d2 == 0.0 || d1 >= d2 * g(FASTEST_RATE) {
        FASTEST_RATE
    } else if d1 <= d2 * g(SLOWEST_RATE) {
        SLOWEST_RATE
    } else {
        let (mut lo, mut hi) = (SLOWEST_RATE, FASTEST_RATE);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if d2 * g(mid) < d1 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    ESTIMATE_SAFETY * (d1 + d2 / (1.0 - (n1 / n2).powf(p)))
}

impl ErrorEstimates {
    /// The estimates of `sol`'s modes from the solves of `ladder`, each mode
    /// paired with the finer solve's nearest unpaired mode of its kind and
    /// dominant family.
    pub fn against(sol: &Solution, ladder: &Ladder<'_>) -> ErrorEstimates {
        Self::against_by(sol, ladder, |m, f| f.dominant == m.dominant)
    }

    /// [`Self::against`], pairing a mode only with finer modes of its kind
    /// that `same` accepts (a rotor's: of the same family on any blade,
    /// since equal blades trade the dominant component between solves).
    pub fn against_by(sol: &Solution, ladder: &Ladder<'_>, same: impl Fn(&modal::Mode, &modal::Mode) -> bool) -> ErrorEstimates {
        let (fine, refined) = ladder.fine;
        let first = pairs(sol, fine, &same);
        let second = ladder.finer.map(|(finer, _)| pairs(fine, finer, &same));
        let n = [per_series(ladder.at), per_series(refined), ladder.finer.map_or(f64::NAN, |(_, c)| per_series(c))];
        let per_mode = first
            .iter()
            .map(|p| {
                let (j, d1) = (*p)?;
                let d2 = second.as_ref().and_then(|s| s[j].map(|(_, d)| d));
                Some(estimate(d1, d2, n))
            })
            .collect();
        ErrorEstimates { refined, finer: ladder.finer.map(|(_, c)| c), per_mode }
    }
}

/// Each mode of `sol` paired in order with the nearest unpaired mode of
/// `fine` of its kind that `same` accepts: its index there and |Δs|/|s_fine|.
fn pairs(sol: &Solution, fine: &Solution, same: &impl Fn(&modal::Mode, &modal::Mode) -> bool) -> Vec<Option<(usize, f64)>> {
    let mut used = vec![false; fine.modes.len()];
    sol.modes
        .iter()
        .map(|m| {
            let s = faer::c64::new(m.eigenvalue[0], m.eigenvalue[1]);
            let best = fine
                .modes
                .iter()
                .enumerate()
                .filter(|(j, f)| !used[*j] && f.kind == m.kind && same(m, f))
                .map(|(j, f)| (j, faer::c64::new(f.eigenvalue[0], f.eigenvalue[1])))
                .min_by(|a, b| (a.1 - s).norm().total_cmp(&(b.1 - s).norm()))?;
            used[best.0] = true;
            let scale = best.1.norm();
            Some((best.0, if scale > 0.0 { (best.1 - s).norm() / scale } else { (best.1 - s).norm() }))
        })
        .collect()
}

impl Study {
    /// The loads that put a rotary inertia (`mass J on phi`, `on v'`, `on
    /// w'`) at the free tip, x = L, as indices into
    /// [`ConstraintSet::conditions`]. The basis has zero twist rate and
    /// curvature there, so the tip moment such an inertia needs converges
    /// only as ~1/N (a tip disk J = I_p L: 1.9e-2 at 10, 6e-3 at 30
    /// coordinates per series) and [`Self::error_estimates`] underestimates
    /// it several times: front ends say so. A basis with tip functions
    /// (a blade file's tip body with an offset or rotary inertia,
    /// [`crate::model::basis::Basis::with_tip_functions`]) carries the tip
    /// moment and torque: none is slow there.
    pub fn slow_tip_inertias(&self) -> Vec<usize> {
        use crate::constraints::{ConditionKind, Field, QuantityKind};
        let l = self.blade.length;
        let basis = &self.model.basis;
        let tip = |f: Field| basis.tip_count(f) > 0;
        self.set
            .conditions
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                let ConditionKind::Load { target } = c.kind else { return false };
                let rotary = match (target.kind, target.x_order) {
                    (QuantityKind::Field(f @ Field::Phi), 0) | (QuantityKind::Field(f @ (Field::V | Field::W)), 1) => !tip(f),
                    _ => false,
                };
                let x = c.station.eval(&self.params, &crate::constraints::station_values(&self.blade, self.system.omega));
                let mass = c.terms.iter().any(|(q, coef)| {
                    q.t_order == 2 && coef.eval(&self.params, &crate::constraints::blade_values(&self.blade, self.system.omega, x)) != 0.0
                });
                rotary && mass && (x - l).abs() <= 1e-9 * l
            })
            .map(|(i, _)| i)
            .collect()
    }

    /// Bind `overrides` (name, SI value) over the set's defaults, build A, B
    /// and C for `blade` and assemble the constrained system at the blade's
    /// rotor speed.
    pub fn new(blade: Blade, set: ConstraintSet, overrides: &[(String, f64)], options: Options) -> Result<Study, StudyError> {
        let params = set.bind(overrides)?;
        // The smooth blade once (Eq. 1), then the joints' border.
        let model = assemble::jointed(&StructuralModel::new(&blade), &set, &params)?.into_owned();
        let system = assemble(&model, model.omega(), &set, &params)?;
        Ok(Study { blade, model, set, params, system, options })
    }

    /// The same blade and conditions with `overrides` bound over the set's
    /// defaults (not over this study's values) and, with `rpm`, another
    /// rotor speed: the rows refilled (Eqs. 2, 16–18), A, B and C of Eq. (1)
    /// kept unless a joint changes them (a rotor speed moves the model
    /// there, [`StructuralModel::at_speed`]).
    pub fn rebind(&self, overrides: &[(String, f64)], rpm: Option<f64>) -> Result<Study, StudyError> {
        let params = self.set.bind(overrides)?;
        let blade = match rpm {
            Some(r) => self.blade.with_rpm(r),
            None => self.blade.clone(),
        };
        let model = if self.set.joints.is_empty() {
            match rpm {
                Some(_) => self.model.at_speed(&blade),
                None => self.model.clone(),
            }
        } else {
            assemble::jointed(&StructuralModel::new(&blade), &self.set, &params)?.into_owned()
        };
        let system = assemble(&model, model.omega(), &self.set, &params)?;
        Ok(Study { blade, model, set: self.set.clone(), params, system, options: self.options })
    }

    /// The study's parameter values as overrides, each by its name: what
    /// [`Self::rebind`] takes to keep them while something else changes.
    pub fn overrides(&self) -> Vec<(String, f64)> {
        self.set.params.iter().zip(&self.params).map(|(p, &v)| (p.name.clone(), v)).collect()
    }

    /// Names of the multipliers (output columns and keys): `lambda@LINE:COL` of each row's
    /// condition (`#2`, `#3` for further rows of the same statement).
    pub fn multiplier_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for &c in &self.system.row_condition {
            let o = &self.set.conditions[c].origin;
            let base = format!("lambda@{}:{}", o.line, o.col);
            let k = names.iter().filter(|n| n.split('#').next() == Some(base.as_str())).count();
            names.push(if k == 0 { base } else { format!("{base}#{}", k + 1) });
        }
        names
    }

    /// Column names of q: `q_v1 …`, `q_w1 …`, `q_phi1 …` in the order of Eq.
    /// (10) (joint coordinates last in their series), as
    /// [`DofMap::coordinate_names`] gives them.
    pub fn coordinate_names(&self) -> Vec<String> {
        self.dofs().coordinate_names()
    }

    /// The components of q, their families and each family's q range.
    pub fn dofs(&self) -> DofMap {
        self.model.dofs()
    }

    /// The assembly's warnings, in set order: dropped rows first, then
    /// negative rates.
    pub fn warnings(&self) -> Vec<StudyWarning> {
        let dropped = self.system.warnings.iter().cloned().map(StudyWarning::Dropped);
        let mut out: Vec<StudyWarning> =
            dropped.chain(self.system.negative_rates.iter().cloned().map(StudyWarning::NegativeRate)).collect();
        let free = self.free_root();
        if !free.is_empty() {
            out.push(StudyWarning::FreeRoot(free));
        }
        out
    }

    /// The families left free at the root (see [`StudyWarning::FreeRoot`]):
    /// no constraint row has an entry at the family's rigid coordinate, and
    /// no load changed Ã, B̃ or C̃ there.
    pub fn free_root(&self) -> Vec<modal::Family> {
        let sys = &self.system;
        let c0 = self.model.c(sys.omega);
        let dofs = self.dofs();
        modal::Family::BLADE
            .into_iter()
            .zip(dofs.ranges())
            .filter(|(_, r)| {
                let k = r.start;
                let rows = (0..sys.n_lambda()).any(|i| sys.r1[(i, k)] != 0.0 || sys.r2[(i, k)] != 0.0);
                let loads = sys.a[(k, k)] != self.model.a[(k, k)] || sys.b[(k, k)] != self.model.b[(k, k)] || sys.c[(k, k)] != c0[(k, k)];
                let stiff = sys.stiff.iter().any(|sp| sp.s[k] != 0.0);
                !(rows || loads || stiff)
            })
            .map(|(f, _)| f)
            .collect()
    }

    /// The modes (Eq. 28), sorted by frequency.
    pub fn solve(&self) -> Result<Solution, StudyError> {
        modal::solve(&self.system, &self.dofs(), &self.options).map_err(|error| {
            let dependent = match &error {
                EigenError::DependentRows { dependent, .. } => dependent.iter().map(|&r| self.system.row_condition[r]).collect(),
                _ => Vec::new(),
            };
            StudyError::Eigen { error, dependent }
        })
    }
}
