//! A sweep request: its axes, checked and resolved against the conditions,
//! the shard of the grid to solve, the count of modes kept per point and
//! the notes that go with them, decided once for every front end. The
//! front end then runs [`crate::sweep::Sweep::run`] on the prepared grid
//! and writes the rows ([`crate::sweep::table`]).

use crate::constraints::ConstraintSet;
use crate::error::Error;
use crate::front::notice::Notice;
use crate::front::problem::study_error;
use crate::study::{Study, StudyError};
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
        let n_modes = study.model.n() - study.system.n_lambda();
        let count = match self.count {
            Some(c) => Some(c),
            None if n_modes > DEFAULT_COUNT => {
                notices.push(Notice::DefaultCount { kept: DEFAULT_COUNT, of: n_modes });
                Some(DEFAULT_COUNT)
            }
            None => None,
        };
        Ok(PreparedSweep { full, grid, first_point, count, notices })
    }
}

/// The error of a failed sweep point of `set`: `point` is the shard's
/// (from 0), `first_point` the shard's first in the `full` grid, so the
/// label numbers it as the table does.
pub fn point_error(set: &ConstraintSet, full: &Grid, first_point: usize, e: SweepError) -> Error {
    let (point, error) = match e {
        SweepError::Assemble { point, source } => (point, StudyError::Assemble(source)),
        SweepError::Eigen { point, source } => (point, StudyError::Eigen { error: source, dependent: Vec::new() }),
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
