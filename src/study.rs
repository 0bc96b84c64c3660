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

impl Study {
    /// Bind `overrides` (name, SI value) over the set's defaults, build A, B
    /// and C for `blade` and assemble the constrained system at the blade's
    /// rotor speed.
    pub fn new(blade: Blade, set: ConstraintSet, overrides: &[(String, f64)], options: Options) -> Result<Study, StudyError> {
        let params = set.bind(overrides)?;
        let model = StructuralModel::new(&blade);
        let system = assemble(&model, model.omega(), &set, &params)?;
        Ok(Study { blade, model, set, params, system, options })
    }

    /// The index range of every field in q.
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
        [modal::Family::Lag, modal::Family::Flap, modal::Family::Torsion]
            .into_iter()
            .zip(self.dofs().ranges().iter())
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
