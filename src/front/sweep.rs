//! A sweep request: its axes, checked and resolved against the conditions,
//! the shard of the grid to solve, the count of modes kept per point and
//! the notes that go with them, decided once for every front end. The
//! front end then runs [`crate::sweep::Sweep::run`] on the prepared grid
//! and writes the rows ([`crate::sweep::table`]).

use crate::constraints::ConstraintSet;
use crate::error::Error;
use crate::error::RequestProblem;
use crate::front::modes::{is_listed, DEFAULT_TOL};
use crate::front::notice::Notice;
use crate::front::problem::study_error;
use crate::model::blade::Coordinates;
use crate::study::{Ladder, Study, StudyError};
use crate::sweep::{Axis, AxisError, Grid, ShardError, Spec, SweepError, Written, DEFAULT_COUNT, MAX_AXES, MAX_POINTS};

/// One varied parameter (or `rotor_speed_rpm`), as the user gave it.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisRequest {
    pub name: String,
    pub spec: Spec,
    pub written: Written,
    /// The axis as the user wrote it (`d3=lin:0:90:91`), for messages.
    pub text: String,
}

/// What is wrong with a sweep request.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepProblem {
    /// More axes than [`MAX_AXES`], or none.
    AxesCount { given: usize },
    /// The same name varied twice.
    AxisTwice { name: String },
    /// A name both varied and set: `set` and `vary` as written.
    SetAndVaried { name: String, set: String, vary: String },
    /// An axis that cannot be resolved against the conditions.
    Axis { text: String, error: AxisError },
    /// A shard that does not exist.
    Shard { index: usize, count: usize, error: ShardError },
    /// More points than one run takes.
    TooManyPoints { points: usize },
    /// `rotor_speed_rpm` varied on a tower.
    TowerRotorSpeed,
}

/// A sweep as asked.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SweepRequest {
    pub axes: Vec<AxisRequest>,
    /// Keep the lowest `count` modes per point (None: [`DEFAULT_COUNT`]
    /// when the problem has more, with a note).
    pub count: Option<usize>,
    /// Shard `index` of `count` of the grid (from 0).
    pub shard: Option<(usize, usize)>,
    /// Grow the series until the kept modes meet [`Self::tol`] at the
    /// checked points ([`SweepRequest::resolve`]).
    pub auto: bool,
    /// The tolerance of [`Self::auto`] ([`DEFAULT_TOL`] when None).
    pub tol: Option<f64>,
}

/// How far a sweep's kept modes are resolved at the points it checked
/// ([`SweepRequest::resolve`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepAccuracy {
    /// Coordinates per series of the sweep.
    pub per_series: usize,
    /// How many points were checked: the grid's corners and its centre.
    pub points: usize,
    /// The worst error estimate of the kept modes over those points (None:
    /// no finer solve at the cap, or a mode with no partner in it).
    pub worst: Option<f64>,
    /// The point of the worst estimate, labelled as the table numbers it.
    pub at: String,
    /// The mode of the worst estimate there: its number among the kept
    /// modes (from 1) and its frequency (Hz).
    pub mode: Option<(usize, f64)>,
    /// The series are at the cap: there is no finer solve to estimate
    /// against.
    pub capped: bool,
    /// The tolerance asked ([`SweepRequest::auto`]), if any.
    pub tol: Option<f64>,
}

/// A sweep ready to run.
#[derive(Debug, Clone)]
pub struct PreparedSweep {
    /// The whole grid.
    pub full: Grid,
    /// The grid this run solves (the shard's, or the whole).
    pub grid: Grid,
    /// The global number of the grid's first point.
    pub first_point: usize,
    /// The modes kept per point.
    pub count: Option<usize>,
    /// The notes of the request, in the order they are shown.
    pub notices: Vec<Notice>,
}

/// Refuse a name that is both set (`sets`: name and the override as
/// written) and varied (`axes`: name and the axis as written).
pub fn check_set_and_varied(sets: &[(String, String)], axes: &[(String, String)]) -> Result<(), Error> {
    for (name, vary) in axes {
        if let Some((_, set)) = sets.iter().find(|(n, _)| n == name) {
            return Err(SweepProblem::SetAndVaried { name: name.clone(), set: set.clone(), vary: vary.clone() }.into());
        }
    }
    Ok(())
}

/// Below this many coordinates per series a set with joints gets a note:
/// joints converge slowly, and sweeps carry no error estimate.
pub const JOINTS_PER_SERIES: usize = 10;

impl SweepRequest {
    /// Resolve the axes against `study`'s conditions, cut the shard, and
    /// decide the count of modes kept.
    pub fn prepare(&self, study: &Study) -> Result<PreparedSweep, Error> {
        let mut notices = Vec::new();
        let c = study.blade.coordinates;
        let per_series = c.lag.min(c.flap).min(c.torsion);
        if !study.set.joints.is_empty() && per_series < JOINTS_PER_SERIES {
            notices.push(Notice::JointsCoarse { set: study.set.name.clone(), per_series });
        }
        if self.axes.is_empty() || self.axes.len() > MAX_AXES {
            return Err(SweepProblem::AxesCount { given: self.axes.len() }.into());
        }
        let mut axes: Vec<Axis> = Vec::new();
        for a in &self.axes {
            if axes.iter().any(|x| x.name == a.name) {
                return Err(SweepProblem::AxisTwice { name: a.name.clone() }.into());
            }
            let axis = Axis::resolve(&study.set, &a.name, a.spec.clone(), a.written)
                .map_err(|error| SweepProblem::Axis { text: a.text.clone(), error })?;
            if axis.target == crate::sweep::Target::RotorSpeedRpm && study.blade.kind == crate::model::ComponentKind::Tower {
                return Err(SweepProblem::TowerRotorSpeed.into());
            }
            axes.push(axis);
        }
        let full = Grid { axes };
        let (grid, first_point) = match self.shard {
            None => (full.clone(), 0),
            Some((index, count)) => {
                let s = full.shard(index, count).map_err(|error| SweepProblem::Shard { index, count, error })?;
                (s.grid, s.first_point)
            }
        };
        if grid.len() > MAX_POINTS {
            return Err(SweepProblem::TooManyPoints { points: grid.len() }.into());
        }
        let (count, note) = self.kept(study);
        notices.extend(note);
        Ok(PreparedSweep { full, grid, first_point, count, notices })
    }

    /// The modes kept per point on `study`: [`Self::count`], else
    /// [`DEFAULT_COUNT`] when it has more (with the note that says so), else
    /// all.
    fn kept(&self, study: &Study) -> (Option<usize>, Option<Notice>) {
        let n_modes = study.model.n() - study.system.n_lambda();
        match self.count {
            Some(c) => (Some(c), None),
            None if n_modes > DEFAULT_COUNT => (Some(DEFAULT_COUNT), Some(Notice::DefaultCount { kept: DEFAULT_COUNT, of: n_modes })),
            None => (None, None),
        }
    }
}

/// The points of `grid` a sweep's accuracy is checked at: every corner
/// (each axis at its first and last value) and the centre (each axis at its
/// middle value), in grid order without repeats.
pub fn checked_points(grid: &Grid) -> Vec<usize> {
    let lens: Vec<usize> = grid.axes.iter().map(|a| a.values.len()).collect();
    let index = |pick: &dyn Fn(usize, usize) -> usize| lens.iter().enumerate().fold(0, |p, (k, &n)| p * n + pick(k, n));
    let mut points: Vec<usize> = (0..1usize << lens.len()).map(|c| index(&|k, n| if c >> k & 1 == 1 { n - 1 } else { 0 })).collect();
    points.push(index(&|_, n| n / 2));
    points.sort_unstable();
    points.dedup();
    points
}

impl SweepRequest {
    /// How far the kept modes (the lowest `prepared.count`, artefacts
    /// aside) are resolved: at each [`checked_points`] of the full grid,
    /// `study` bound to the point's values ([`Study::rebind`]) is solved and
    /// each mode's error estimated against the [`Study::refined`] series
    /// ([`Study::error_estimates`]); the worst of them all is the sweep's.
    /// With [`Self::auto`] the series grow until that worst meets the
    /// tolerance or the cap is reached. Returns the study the sweep runs
    /// on, its accuracy, and the notice that says it (a warning where the
    /// worst estimate is above the tolerance, or above [`DEFAULT_TOL`]
    /// without one).
    ///
    /// `prepared` keeps the count of modes it decided for the study it was
    /// prepared on; the series grown, the default count is decided again
    /// on the study returned (and its note with it).
    pub fn resolve<S: Swept>(&self, subject: S, prepared: &mut PreparedSweep) -> Result<(S, SweepAccuracy, Notice), Error> {
        if self.tol.is_some() && !self.auto {
            return Err(RequestProblem::TolWithoutAuto.into());
        }
        let tol = self.tol.unwrap_or(DEFAULT_TOL);
        let points = checked_points(&prepared.full);
        let mut s = subject;
        // The finer subjects of the estimate, each built once: a step up
        // makes the first of them the subject.
        let mut above: Vec<(Coordinates, Option<S>)> = Vec::new();
        loop {
            let p = s.study();
            let kept = self.kept(p).0;
            let (worst, at, mode) = self.worst_at(&s, &mut above, &prepared.full, kept, &points);
            let done = worst.is_some_and(|w| w <= tol);
            let next = if self.auto && !done { Study::refined(p.blade.coordinates) } else { None };
            match next {
                Some(c) => {
                    s = match above.first_mut() {
                        Some((k, f)) if *k == c && f.is_some() => f.take().expect("built"),
                        _ => s.refine(c)?,
                    };
                    if !above.is_empty() {
                        above.remove(0);
                    }
                }
                None => {
                    let p = s.study();
                    let (count, note) = self.kept(p);
                    prepared.count = count;
                    prepared.notices.retain(|n| !matches!(n, Notice::DefaultCount { .. }));
                    prepared.notices.extend(note);
                    let accuracy = SweepAccuracy {
                        per_series: p.blade.coordinates.flap,
                        points: points.len(),
                        worst,
                        at: prepared.full.point_label(at),
                        mode,
                        capped: Study::refined(p.blade.coordinates).is_none(),
                        tol: self.auto.then_some(tol),
                    };
                    let notice = Notice::SweepAccuracy { set: p.set.name.clone(), accuracy: accuracy.clone(), resolved: done };
                    return Ok((s, accuracy, notice));
                }
            }
        }
    }

    /// The worst estimate of the kept modes over the points of `points`
    /// that solve (None where one is missing), and the point it is at.
    #[allow(clippy::type_complexity)]
    fn worst_at<S: Swept>(
        &self,
        subject: &S,
        above: &mut Vec<(Coordinates, Option<S>)>,
        grid: &Grid,
        kept: Option<usize>,
        points: &[usize],
    ) -> (Option<f64>, usize, Option<(usize, f64)>) {
        let study = subject.study();
        let mut idx = vec![0usize; grid.axes.len()];
        // The finer studies are built once (`above`, kept across steps up)
        // and bound to each point as the study is ([`Study::rebind`] keeps
        // A, B and C across points); one that cannot be built is None.
        let mut c = study.blade.coordinates;
        for k in 0..2 {
            let Some(next) = Study::refined(c) else { break };
            if above.get(k).is_none_or(|(kc, _)| *kc != next) {
                above.truncate(k);
                let built = above.last().and_then(|(_, f)| f.as_ref()).unwrap_or(subject).refine(next).ok();
                above.push((next, built));
            }
            c = next;
        }
        let level = |k: usize| above.get(k).and_then(|(c, f)| f.as_ref().map(|f| (*c, f)));
        let (fine, finer) = (level(0), level(1));
        let (mut worst, mut at, mut mode) = (Some(0.0f64), points[0], None);
        let mut solved = false;
        for &pt in points {
            grid.indices(pt, &mut idx);
            let mut overrides = study.overrides();
            let mut rpm = None;
            for (axis, &i) in grid.axes.iter().zip(&idx) {
                match axis.target {
                    crate::sweep::Target::Param(k) => overrides[k].1 = axis.values[i],
                    crate::sweep::Target::RotorSpeedRpm => rpm = Some(axis.values[i]),
                }
            }
            // A point that cannot be solved is left to the sweep, which
            // reports it located and labelled after the points before it.
            let Some(sol) = subject.solve_at(&overrides, rpm) else { continue };
            solved = true;
            let est = fine.as_ref().and_then(|(c, f)| {
                let fine = f.solve_at(&overrides, rpm)?;
                let finer = finer.as_ref().and_then(|(c, f)| Some((f.solve_at(&overrides, rpm)?, *c)));
                let ladder = Ladder { at: study.blade.coordinates, fine: (&fine, *c), finer: finer.as_ref().map(|(f, c)| (f, *c)) };
                Some(S::estimates(&sol, &ladder))
            });
            // The kept modes' estimates here, with each one's number and
            // frequency; None for a mode with no estimate.
            let here: Vec<(Option<f64>, usize, f64)> = sol
                .modes
                .iter()
                .enumerate()
                .filter(|(_, m)| is_listed(m, false))
                .take(kept.unwrap_or(usize::MAX))
                .enumerate()
                .map(|(k, (i, m))| (est.as_ref().and_then(|e| e.per_mode.get(i).copied().flatten()), k + 1, m.frequency_hz))
                .collect();
            let missing = here.iter().find(|h| h.0.is_none());
            let top = here.iter().filter_map(|h| h.0.map(|e| (e, h.1, h.2))).max_by(|a, b| a.0.total_cmp(&b.0));
            match (missing, top, worst) {
                (Some(&(_, k, f)), _, Some(_)) => (worst, at, mode) = (None, pt, Some((k, f))),
                (None, Some((e, k, f)), Some(w)) if e > w => (worst, at, mode) = (Some(e), pt, Some((k, f))),
                _ => {}
            }
        }
        // No checked point solved: nothing is known of the accuracy (the
        // sweep reports the point that fails).
        if !solved {
            return (None, points[0], None);
        }
        (worst, at, mode)
    }
}

/// What a sweep solves at each point: a blade's study, or a rotor of such
/// blades ([`crate::rotor::Rotor`]); its accuracy is checked alike.
pub trait Swept: Sized {
    /// The blade's study.
    fn study(&self) -> &Study;
    /// The modes at parameter values `overrides` and rotor speed `rpm`
    /// (None where they cannot be solved: the sweep reports that point).
    fn solve_at(&self, overrides: &[(String, f64)], rpm: Option<f64>) -> Option<crate::modal::Solution>;
    /// The same on blades with `c` coordinates per series.
    fn refine(&self, c: Coordinates) -> Result<Self, Error>;
    /// Each mode's estimate against the finer solves.
    fn estimates(sol: &crate::modal::Solution, ladder: &Ladder<'_>) -> crate::study::ErrorEstimates;
}

impl Swept for Study {
    fn study(&self) -> &Study {
        self
    }
    fn solve_at(&self, overrides: &[(String, f64)], rpm: Option<f64>) -> Option<crate::modal::Solution> {
        self.rebind(overrides, rpm).and_then(|s| s.solve()).ok()
    }
    fn refine(&self, c: Coordinates) -> Result<Study, Error> {
        self.with_coordinates(c).map_err(|e| study_error(&self.set, e))
    }
    fn estimates(sol: &crate::modal::Solution, ladder: &Ladder<'_>) -> crate::study::ErrorEstimates {
        crate::study::ErrorEstimates::against(sol, ladder)
    }
}

impl Swept for crate::rotor::Rotor {
    fn study(&self) -> &Study {
        &self.blade
    }
    fn solve_at(&self, overrides: &[(String, f64)], rpm: Option<f64>) -> Option<crate::modal::Solution> {
        self.bound(overrides, rpm).and_then(|r| r.solve()).ok()
    }
    fn refine(&self, c: Coordinates) -> Result<Self, Error> {
        self.with_coordinates(c).map_err(|e| crate::front::problem::rotor_error(&self.blade.set, e))
    }
    fn estimates(sol: &crate::modal::Solution, ladder: &Ladder<'_>) -> crate::study::ErrorEstimates {
        crate::rotor::Rotor::pair(sol, ladder)
    }
}

/// The error of a failed sweep point of `set`: `point` is the shard's
/// (from 0), `first_point` the shard's first in the `full` grid, so the
/// label numbers it as the table does.
pub fn point_error(set: &ConstraintSet, full: &Grid, first_point: usize, e: SweepError) -> Error {
    let (point, error) = match e {
        SweepError::Assemble { point, source } => (point, StudyError::Assemble(source)),
        SweepError::Eigen { point, source } => (point, StudyError::Eigen { error: source, dependent: Vec::new() }),
        SweepError::Rotor { point, source } => match *source {
            crate::rotor::RotorError::Study(e) => (point, e),
            crate::rotor::RotorError::Eigen(e) => (point, StudyError::Eigen { error: e, dependent: Vec::new() }),
            e => {
                return match crate::front::problem::rotor_error(set, e) {
                    Error::Rotor { name, text, error, origin, .. } => {
                        Error::Rotor { name, text, error, origin, at: Some(full.point_label(first_point + point)) }
                    }
                    Error::Study { name, text, error, dependent, .. } => {
                        Error::Study { name, text, error, dependent, at: Some(full.point_label(first_point + point)) }
                    }
                    other => other,
                }
            }
        },
    };
    match study_error(set, error) {
        Error::Study { name, text, error, dependent, .. } => {
            Error::Study { name, text, error, dependent, at: Some(full.point_label(first_point + point)) }
        }
        other => other,
    }
}

impl From<SweepProblem> for Error {
    fn from(problem: SweepProblem) -> Error {
        Error::Sweep { problem }
    }
}

/// A run of unstable points along a one-axis grid: the first and last
/// unstable values and the stable values either side (None at the grid's
/// ends), in the axis's unit as shown.
#[derive(Debug, Clone, PartialEq)]
pub struct UnstableRange {
    pub first: f64,
    pub last: f64,
    pub below: Option<f64>,
    pub above: Option<f64>,
}

/// The notice of a sweep's unstable points ([`Notice::Unstable`]), from
/// each point's index and whether a listed blade mode is unstable there
/// ([`crate::sweep::PointResult::unstable`]); None when none is. Along a
/// one-axis grid the unstable points' runs become ranges.
pub fn instability(grid: &Grid, flags: &[(usize, bool)]) -> Option<Notice> {
    let unstable = flags.iter().filter(|f| f.1).count();
    if unstable == 0 {
        return None;
    }
    let (axis, unit) = match grid.axes.as_slice() {
        [a] => (
            a.name.clone(),
            match a.unit {
                crate::sweep::AxisUnit::Rpm => "rpm",
                crate::sweep::AxisUnit::Degrees => "deg",
                crate::sweep::AxisUnit::Si => "",
            },
        ),
        _ => (String::new(), ""),
    };
    Some(Notice::Unstable { axis, unit, unstable, points: flags.len(), ranges: unstable_ranges(grid, flags) })
}

/// The runs of unstable points along a one-axis grid (none for more
/// axes), from each point's index and whether it is unstable.
pub fn unstable_ranges(grid: &Grid, flags: &[(usize, bool)]) -> Vec<UnstableRange> {
    let mut ranges = Vec::new();
    if let [a] = grid.axes.as_slice() {
        let mut by_point: Vec<Option<bool>> = vec![None; a.values.len()];
        for &(p, u) in flags {
            if let Some(slot) = by_point.get_mut(p) {
                *slot = Some(u);
            }
        }
        let show = |i: usize| a.unit.show(a.values[i]);
        let mut i = 0;
        while i < by_point.len() {
            if by_point[i] != Some(true) {
                i += 1;
                continue;
            }
            let start = i;
            while i + 1 < by_point.len() && by_point[i + 1] == Some(true) {
                i += 1;
            }
            let below = start.checked_sub(1).filter(|&b| by_point[b] == Some(false)).map(show);
            let above = (i + 1 < by_point.len() && by_point[i + 1] == Some(false)).then(|| show(i + 1));
            ranges.push(UnstableRange { first: show(start), last: show(i), below, above });
            i += 1;
        }
    }
    ranges
}
