//! Assembly of the constrained system from a blade model and a compiled
//! condition set.
//!
//! Constraints give the rows of \[R1\], \[R2\] and {r} (Eq. 2): each term
//! coef·Quantity at station x contributes coef·(row of Quantity at x) to R1
//! (time order 0) or R2 (time order 1), and r = −rest.
//!
//! Loads give A_r, B_r, C_r and d (Eq. 16) by virtual work: `load on Q = E`
//! with E = Σ coef_k·Quantity_k + rest does work E·δQ, so with s the row of Q
//! and g_k the row of Quantity_k, f_r = Σ coef_k s g_kᵀ (q, q̇ or q̈) + rest·s.
//! Then Ã = A − A_r, B̃ = B − B_r, C̃ = C − C_r and f̃ = f + d (Eq. 18); a spring
//! `spring k on Q` is the rank-one update C̃ = C + k s sᵀ. A, B and C are never
//! modified: they are copied once and updated in place per point.

use crate::constraints::{blade_values, CompiledCondition, ConditionKind, ConstraintSet, Field, Origin, Quantity, QuantityKind, Side};
pub use crate::modal::stiff::StiffSpring;
use crate::model::basis::Release;
use crate::model::recovery::Resultant;
use crate::model::structural::StructuralModel;
use faer::Mat;

/// Errors assembling a condition set against a blade.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AssembleError {
    #[error("{line}:{col}: station x = {x} of `{text}` is outside the blade [0, {length}]", line = .origin.line, col = .origin.col, text = .origin.text)]
    StationOutside { origin: Origin, x: f64, length: f64 },
    #[error("{line}:{col}: {what} of `{text}` is not finite ({value}){hint}", line = .origin.line, col = .origin.col, text = .origin.text)]
    NonFinite { origin: Origin, what: String, value: f64, hint: String },
    #[error("{line}:{col}: {message}", line = .origin.line, col = .origin.col)]
    Basis { origin: Origin, message: String },
    #[error("{count} constraints for {n} generalized coordinates: there must be fewer conditions than coordinates (Nλ < N)")]
    TooManyConstraints { count: usize, n: usize },
    /// A joint's station is not strictly inside the blade.
    #[error("{line}:{col}: the joint `{text}` at x = {} is not inside the blade (0, {length})", show_x(*.x), line = .origin.line, col = .origin.col, text = .origin.text)]
    JointStation { origin: Origin, x: f64, length: f64 },
    /// Two joints release the same quantity at the same station.
    #[error("{line}:{col}: `{text}` releases the same quantity at x = {x} as the joint of line {other}", line = .origin.line, col = .origin.col, text = .origin.text)]
    JointTwice { origin: Origin, x: f64, other: usize },
    /// A quantity that jumps at a joint is written without a side.
    #[error("{line}:{col}: `{quantity}` jumps at the joint of line {joint} (x = {x}): write inboard({quantity}), outboard({quantity}) or jump({quantity})", line = .origin.line, col = .origin.col)]
    Ambiguous { origin: Origin, quantity: String, x: f64, joint: usize },
    /// A sided quantity (`jump(w')`) at a station with no joint of its field.
    #[error("{line}:{col}: {detail}", line = .origin.line, col = .origin.col)]
    NoJoint {
        origin: Origin,
        x: f64,
        /// `` `jump(v')` at x = …: no joint releases v' there (…)``.
        detail: String,
    },
    /// A condition names `u` on a beam without an axial field.
    #[error("{line}:{col}: `{text}` names u, the axial displacement, but this beam has no axial field", line = .origin.line, col = .origin.col, text = .origin.text)]
    NoAxialField { origin: Origin },
    /// A rotor's row (a hub coordinate, a combination) in a blade's set: it
    /// belongs to [`crate::rotor::Rotor`].
    #[error("{line}:{col}: `{text}` is a rotor's row, not a blade's", line = .origin.line, col = .origin.col, text = .origin.text)]
    RotorRow { origin: Origin },
    /// The model's joints are not the set's ([`jointed`] builds the model).
    #[error("the structural model has {model} joint(s) where the conditions have {set}: build it with `constraints::assemble::jointed`")]
    JointsNotInModel { model: usize, set: usize },
}

impl AssembleError {
    /// The condition the error belongs to, if one.
    pub fn origin(&self) -> Option<&Origin> {
        match self {
            AssembleError::StationOutside { origin, .. }
            | AssembleError::NonFinite { origin, .. }
            | AssembleError::Basis { origin, .. }
            | AssembleError::JointStation { origin, .. }
            | AssembleError::JointTwice { origin, .. }
            | AssembleError::Ambiguous { origin, .. }
            | AssembleError::NoJoint { origin, .. }
            | AssembleError::NoAxialField { origin }
            | AssembleError::RotorRow { origin } => Some(origin),
            AssembleError::TooManyConstraints { .. } | AssembleError::JointsNotInModel { .. } => None,
        }
    }

    /// The message without its position and help, for front ends that show
    /// those themselves.
    pub fn message(&self) -> String {
        match self {
            AssembleError::StationOutside { origin, x, length } => {
                format!("station x = {x} of `{}` is outside the blade [0, {length}]", origin.text)
            }
            AssembleError::NonFinite { origin, what, value, .. } => format!("{what} of `{}` is not finite ({value})", origin.text),
            AssembleError::Basis { message, .. } => message.clone(),
            AssembleError::JointStation { origin, x, length } => {
                format!("the joint `{}` at x = {} is not inside the blade (0, {length})", origin.text, show_x(*x))
            }
            AssembleError::JointTwice { origin, x, other } => {
                format!("`{}` releases the same quantity at x = {x} as the joint of line {other}", origin.text)
            }
            AssembleError::Ambiguous { quantity, x, joint, .. } => format!("`{quantity}` jumps at the joint of line {joint} (x = {x})"),
            AssembleError::NoJoint { detail, .. } => detail.clone(),
            AssembleError::NoAxialField { origin } => {
                format!("`{}` names u, the axial displacement, but this beam has no axial field", origin.text)
            }
            AssembleError::RotorRow { origin } => format!("`{}` is a rotor's row, not a blade's", origin.text),
            e @ (AssembleError::TooManyConstraints { .. } | AssembleError::JointsNotInModel { .. }) => e.to_string(),
        }
    }

    /// What to do about it, if there is advice.
    pub fn help(&self) -> Option<&str> {
        match self {
            AssembleError::NonFinite { hint, .. } => hint.strip_prefix(" — ").filter(|h| !h.is_empty()),
            AssembleError::Ambiguous { .. } => Some("at a joint the released quantity has two values: name the side, inboard(Q), outboard(Q), or the jump, jump(Q)"),
            AssembleError::NoJoint { .. } => Some("inboard, outboard and jump are defined at a joint's station: put the condition in the joint's `at` block"),
            AssembleError::NoAxialField { .. } => Some("u is a coordinate of a beam that stretches: a tower with a positive axial stiffness on every station, or a blade whose tension centre is off its shear centre"),
            AssembleError::JointStation { .. } => Some("a joint sits strictly between the root and the tip; a root hinge is a root condition (a free root slope with `spring K on w'`)"),
            _ => None,
        }
    }
}

/// A station for a message: plain decimals, or an exponent for tiny and
/// huge values (`1e-300`, not three hundred zeros).
fn show_x(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e7).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

pub(crate) fn non_finite_hint(text: &str) -> String {
    if text.contains("tan(") {
        " — multiply the condition through by the cosine so no coefficient is infinite, e.g. `w'*sin(d3) - phi*cos(d3) = 0` instead of `w'*tan(d3) - phi = 0`".into()
    } else {
        " — check divisions, sqrt and ln of the parameters at these values".into()
    }
}

/// Row over q of `quantity` at `x` (time order ignored): the field and its
/// x-derivatives through the basis (Eq. 9), resultants through the curvature
/// and twist recovery (Eqs. 11–14).
///
/// At a joint the side picks the limit ([`crate::model::basis::Side`]);
/// `jump(Q)` is outboard minus inboard, zero for every quantity but the one
/// the joint releases. Moments are continuous across a joint (the release
/// functions strain nothing), so their sides are the plain row and their
/// jump is zero.
pub fn quantity_row(model: &StructuralModel, q: Quantity, x: f64, row: &mut [f64]) -> Result<(), String> {
    use crate::model::basis::Side as B;
    let r = match q.kind {
        QuantityKind::Field(f) => {
            if f == Field::U && model.basis.len(Field::U) == 0 {
                return Err("u, the axial displacement, is not a coordinate of this beam: it has no axial field".into());
            }
            let o = q.x_order as usize;
            let err = |e: crate::model::basis::BasisError| e.to_string();
            return match q.side {
                Side::Plain | Side::Inboard => model.basis.field_row_sided(f, o, x, B::Inboard, row).map_err(err),
                Side::Outboard => model.basis.field_row_sided(f, o, x, B::Outboard, row).map_err(err),
                Side::Jump => {
                    model.basis.field_row_sided(f, o, x, B::Outboard, row).map_err(err)?;
                    let mut inb = vec![0.0; row.len()];
                    model.basis.field_row_sided(f, o, x, B::Inboard, &mut inb).map_err(err)?;
                    // Only the joint's own release differs between the sides:
                    // the smooth entries are computed alike and cancel exactly.
                    for (r, i) in row.iter_mut().zip(&inb) {
                        *r -= *i;
                    }
                    Ok(())
                }
            };
        }
        QuantityKind::MEta => Resultant::MEta,
        QuantityKind::MZeta => Resultant::MZeta,
        QuantityKind::MX => Resultant::MX,
        QuantityKind::Hub => return Err("a hub coordinate is a rotor's coordinate, not a blade quantity".into()),
    };
    if q.side == Side::Jump {
        row.fill(0.0);
        return Ok(());
    }
    model.resultant_row(r, x, row);
    Ok(())
}

/// The joints of `set` at parameter values `params`, as releases of the
/// basis ([`crate::model::basis::Release`]), in set order; each station is
/// checked to lie strictly inside the blade and to be released once.
pub fn releases(set: &ConstraintSet, blade: &crate::model::Blade, omega: f64, params: &[f64]) -> Result<Vec<Release>, AssembleError> {
    let mut out: Vec<Release> = Vec::with_capacity(set.joints.len());
    for j in &set.joints {
        let x = j.station.eval(params, &crate::constraints::station_values(blade, omega));
        if !x.is_finite() {
            return Err(AssembleError::NonFinite {
                origin: j.origin.clone(),
                what: "the station x".into(),
                value: x,
                hint: non_finite_hint(&j.origin.text),
            });
        }
        // Within rounding of the root or the tip is at the root or the tip:
        // a condition there would be taken as at the joint.
        let tol = 1e-12 * blade.length;
        if !(x > tol && x < blade.length - tol) {
            return Err(AssembleError::JointStation { origin: j.origin.clone(), x, length: blade.length });
        }
        if let Some(k) = out.iter().position(|r| r.field == j.field && (r.station - x).abs() <= 1e-12 * blade.length) {
            return Err(AssembleError::JointTwice { origin: j.origin.clone(), x, other: set.joints[k].origin.line });
        }
        out.push(Release { field: j.field, station: x });
    }
    Ok(out)
}

/// The model `set`'s joints need at `params`: `model` itself when its
/// releases are those joints (always for a set without joints), else the
/// smooth model with them ([`StructuralModel::with_joints`]: only the
/// joints' border of A and C is integrated).
pub fn jointed<'m>(
    model: &'m StructuralModel,
    set: &ConstraintSet,
    params: &[f64],
) -> Result<std::borrow::Cow<'m, StructuralModel>, AssembleError> {
    let rel = releases(set, model.blade(), model.omega(), params)?;
    if same_releases(model, &rel) {
        Ok(std::borrow::Cow::Borrowed(model))
    } else {
        Ok(std::borrow::Cow::Owned(model.with_joints(&rel)))
    }
}

/// True when the model's releases are `rel` (in any order).
fn same_releases(model: &StructuralModel, rel: &[Release]) -> bool {
    let have = model.basis.releases();
    let tol = 1e-12 * model.blade().length;
    have.len() == rel.len() && rel.iter().all(|r| have.iter().any(|h| h.field == r.field && (h.station - r.station).abs() <= tol))
}

/// `Err` when a plain quantity of condition `c` at `x` jumps at a joint
/// there, or a sided one has no joint there.
/// A condition's station `x`, moved onto a joint's station when it is
/// within rounding of it (1e-12 L): `0.3*L` and `a*L` with a = 0.3 may
/// differ in the last bit, and a side or a jump is only defined at the
/// joint's own x (a hair outboard, both sides of the step are 1 and the
/// jump vanishes).
pub fn snap_to_joint(model: &StructuralModel, x: f64) -> f64 {
    let tol = 1e-12 * model.blade().length;
    model.basis.releases().iter().map(|r| r.station).find(|a| (a - x).abs() <= tol).unwrap_or(x)
}

/// [`AssembleError::NoJoint`], naming the joints that are at `x`.
fn no_joint(set: &ConstraintSet, c: &CompiledCondition, q: Quantity, x: f64, field: &str, here: &[(usize, &Release)]) -> AssembleError {
    let others = if here.is_empty() {
        String::new()
    } else {
        let list: Vec<String> = here
            .iter()
            .map(|(k, r)| {
                format!(
                    "the {} of line {} releases {}",
                    set.joints[*k].kind.name(),
                    set.joints[*k].origin.line,
                    auxblade_grammar::ir::Joint::order_name(r.field)
                )
            })
            .collect();
        format!(" ({})", list.join("; "))
    };
    AssembleError::NoJoint { origin: c.origin.clone(), x, detail: format!("`{q}` at x = {x}: no joint releases {field} there{others}") }
}

/// `rel` are the set's joints in set order ([`releases`]).
fn check_sides(model: &StructuralModel, set: &ConstraintSet, rel: &[Release], c: &CompiledCondition, x: f64) -> Result<(), AssembleError> {
    let tol = 1e-12 * model.blade().length;
    let target = match c.kind {
        ConditionKind::Load { target } => Some(target),
        ConditionKind::Constraint | ConditionKind::Combination { .. } => None,
    };
    let here: Vec<(usize, &Release)> = rel.iter().enumerate().filter(|(_, r)| (r.station - x).abs() <= tol).collect();
    for q in c.terms.iter().map(|(q, _)| *q).chain(target) {
        let base = Quantity { t_order: 0, ..q };
        match (q.kind, q.side) {
            (QuantityKind::Field(f), Side::Plain) => {
                if let Some((k, _)) = here.iter().find(|(_, r)| r.field == f && r.order() == q.x_order as usize) {
                    let joint = set.joints[*k].origin.line;
                    return Err(AssembleError::Ambiguous { origin: c.origin.clone(), quantity: base.to_string(), x, joint });
                }
            }
            (QuantityKind::Field(f), _) if !here.iter().any(|(_, r)| r.field == f) => {
                return Err(no_joint(set, c, base, x, auxblade_grammar::ir::Joint::order_name(f), &here));
            }
            (_, Side::Plain) => {}
            (_, _) if here.is_empty() => {
                return Err(no_joint(set, c, base, x, "anything", &here));
            }
            _ => {}
        }
    }
    Ok(())
}

/// A condition whose row in [R1 R2] vanished, so it was left out of the
/// system: the basis already satisfies it (e.g. `w = 0` at x = 0 when the
/// basis has no root translation), or all its coefficients are zero at these
/// parameter values. Keeping it would make [R1 R2] rank-deficient.
#[derive(Debug, Clone, PartialEq)]
pub struct DroppedRow {
    /// Index of the condition in the set.
    pub condition: usize,
    pub origin: Origin,
    /// True when every coefficient of the condition is zero (rather than
    /// the basis rows of its quantities).
    pub coefficients_vanish: bool,
}

/// A spring, damper or mass load with a negative rate (allowed: it can model
/// an aerodynamic or a centrifugal softening, but it may destabilise).
#[derive(Debug, Clone, PartialEq)]
pub struct NegativeRate {
    /// Index of the load in the set.
    pub condition: usize,
    pub origin: Origin,
    /// `spring`, `damper` or `mass`.
    pub what: &'static str,
    /// The rate (< 0).
    pub rate: f64,
}

/// Size of the basis row of `q` along the blade (the largest of its norm
/// at x = L/4, L/2, 3L/4, L and of `at_station`, its row at the station):
/// the scale against which a condition row counts as zero, since at the
/// station itself a row may vanish only to rounding (w at the root).
pub fn row_size(model: &StructuralModel, q: Quantity, at_station: &[f64], buf: &mut [f64]) -> f64 {
    let norm = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut size = norm(at_station);
    for t in [0.25, 0.5, 0.75, 1.0] {
        if quantity_row(model, q, t * model.blade().length, buf).is_ok() {
            size = size.max(norm(buf));
        }
    }
    size
}

/// A condition row [R1_i R2_i] the basis already satisfies: its norm is at
/// most 1e-14 × `scale` = Σ |coef_k|·row_size_k. Such rows are dropped, with
/// a warning, rather than kept as (noise) constraints.
pub fn row_is_negligible(r1: &[f64], r2: &[f64], scale: f64) -> bool {
    let norm = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
    let tol = 1e-14 * scale;
    norm(r1) <= tol && norm(r2) <= tol
}

/// The constrained system of Eq. (17) with the condition rows of Eq. (2).
#[derive(Debug, Clone)]
pub struct System {
    /// Ã (N × N).
    pub a: Mat<f64>,
    /// B̃.
    pub b: Mat<f64>,
    /// C̃ (at the rotor speed `omega`).
    pub c: Mat<f64>,
    /// f̃ (here: d, the constant part of the loads, with the distributed
    /// loads of Eq. 15), at t = 0 and forcing frequency 0.
    pub f: Vec<f64>,
    /// R1 (Nλ × N).
    pub r1: Mat<f64>,
    /// R2 (Nλ × N).
    pub r2: Mat<f64>,
    /// r (Nλ), at t = 0 and forcing frequency 0.
    pub r: Vec<f64>,
    /// For each constraint row, the index of its condition in the set.
    pub row_condition: Vec<usize>,
    /// For each constraint row, what its condition was divided by (1 unless
    /// the row holds a stiff spring's quantity, see [`add_condition`]):
    /// r = −rest/divisor, also for a right-hand side that depends on time.
    pub row_divisor: Vec<f64>,
    /// Rotor speed Ω (rad/s) the system was assembled at.
    pub omega: f64,
    /// Conditions left out because their row vanished (in set order).
    pub warnings: Vec<DroppedRow>,
    /// Loads with a negative spring, damper or mass rate (in set order).
    pub negative_rates: Vec<NegativeRate>,
    /// Springs far stiffer than the blade, kept out of C̃ (see
    /// [`crate::modal::stiff`]): C̃ holds the blade without them.
    pub stiff: Vec<StiffSpring>,
}

impl System {
    pub fn n(&self) -> usize {
        self.a.nrows()
    }
    pub fn n_lambda(&self) -> usize {
        self.r1.nrows()
    }
    /// Row-major copies of Ã, B̃, C̃, R1 and R2, for the kernels.
    pub fn row_major(&self) -> RowMajor {
        RowMajor {
            n: self.n(),
            n_lambda: self.n_lambda(),
            a: row_major(&self.a),
            b: row_major(&self.b),
            c: row_major(&self.c),
            r1: row_major(&self.r1),
            r2: row_major(&self.r2),
            stiff: self.stiff.clone(),
        }
    }

    /// The system with its stiff springs added to C̃ (C̃ + Σ k s sᵀ), for
    /// the paths that do not split them off; it loses the soft modes'
    /// accuracy that [`crate::modal::stiff`] keeps (u·k absolute).
    pub fn folded(&self) -> System {
        let mut out = self.clone();
        for sp in std::mem::take(&mut out.stiff) {
            let n = self.n();
            for i in 0..n {
                for j in 0..n {
                    out.c[(i, j)] += sp.k * sp.s[i] * sp.s[j];
                }
            }
        }
        out
    }

    /// True when no constraint involves velocities (R2 = 0).
    pub fn r2_is_zero(&self) -> bool {
        (0..self.r2.nrows()).all(|i| (0..self.r2.ncols()).all(|j| self.r2[(i, j)] == 0.0))
    }
}

/// A row-major, mutable view of the constrained system being assembled
/// (Ã, B̃, C̃ of Eq. 18 and the rows R1, R2 of Eq. 2): the one place where
/// condition rows and load updates are written, by [`assemble`] and by a
/// sweep's refill ([`crate::sweep::Sweep::refill`]).
#[derive(Debug)]
pub struct SystemMut<'a> {
    pub n: usize,
    pub a: &'a mut [f64],
    pub b: &'a mut [f64],
    pub c: &'a mut [f64],
    /// At least Nλ rows of N.
    pub r1: &'a mut [f64],
    pub r2: &'a mut [f64],
    /// Springs kept out of C̃ because they are far stiffer than the blade.
    pub stiff: &'a mut Vec<StiffSpring>,
    /// Ω², for the centrifugal terms of point masses.
    pub omega2: f64,
}

/// A borrowed, row-major view of an assembled system: what every kernel
/// reads ([`crate::modal::undamped`], [`crate::modal::damped`] and its
/// Rayleigh polish), whether the system came from [`assemble`] or from a
/// sweep's refilled scratch.
#[derive(Debug, Clone, Copy)]
pub struct SystemView<'a> {
    /// N, the number of generalized coordinates.
    pub n: usize,
    /// Nλ, the number of constraint rows.
    pub n_lambda: usize,
    /// Ã (N × N).
    pub a: &'a [f64],
    /// B̃ (N × N).
    pub b: &'a [f64],
    /// C̃ (N × N).
    pub c: &'a [f64],
    /// R1 (Nλ × N).
    pub r1: &'a [f64],
    /// R2 (Nλ × N).
    pub r2: &'a [f64],
    /// Springs kept out of C̃ (see [`crate::modal::stiff`]).
    pub stiff: &'a [StiffSpring],
}

/// Row-major copy of `m`: the layout of [`SystemView`], [`SystemMut`] and
/// the kernels.
pub fn row_major(m: &Mat<f64>) -> Vec<f64> {
    (0..m.nrows() * m.ncols()).map(|k| m[(k / m.ncols(), k % m.ncols())]).collect()
}

/// A row-major copy of a [`System`]'s matrices, for the kernels
/// ([`RowMajor::view`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RowMajor {
    pub n: usize,
    pub n_lambda: usize,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub r1: Vec<f64>,
    pub r2: Vec<f64>,
    pub stiff: Vec<StiffSpring>,
}

impl RowMajor {
    /// The borrowed view every kernel reads (R1 and R2 cut to Nλ rows).
    pub fn view(&self) -> SystemView<'_> {
        let rows = self.n_lambda * self.n;
        SystemView {
            n: self.n,
            n_lambda: self.n_lambda,
            a: &self.a,
            b: &self.b,
            c: &self.c,
            r1: &self.r1[..rows],
            r2: &self.r2[..rows],
            stiff: &self.stiff,
        }
    }
}

/// The basis rows one condition needs at its station x: the row of every
/// term's quantity with its [`row_size`], and for a load the row of its
/// target. They depend on the station only, so a sweep computes them once.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionRows {
    /// The row of a load's target quantity (empty for a constraint).
    pub target: Vec<f64>,
    /// Per term, the row of its quantity.
    pub terms: Vec<Vec<f64>>,
    /// Per term, [`row_size`]: the scale for dropping rows.
    pub sizes: Vec<f64>,
    /// For a load on v or w (a point mass's translation): its stiffness per
    /// unit mass and Ω², [`StructuralModel::point_mass_stiffness`], N × N
    /// row-major; empty otherwise.
    pub tension: Vec<f64>,
}

impl ConditionRows {
    /// The rows of condition `c` at station `x`; the error is the basis's
    /// message (a derivative order the basis does not have).
    pub fn at(model: &StructuralModel, c: &CompiledCondition, x: f64) -> Result<ConditionRows, String> {
        let n = model.n();
        let target = match c.kind {
            ConditionKind::Load { target } => {
                let mut t = vec![0.0; n];
                quantity_row(model, target, x, &mut t)?;
                t
            }
            ConditionKind::Constraint => Vec::new(),
            ConditionKind::Combination { .. } => return Err("a combination is a rotor's row, not a blade's".into()),
        };
        // A mass on a displacement v or w is a point mass at radius e + x:
        // it carries centrifugal tension on the span inboard of it.
        let tension = match c.kind {
            ConditionKind::Load { target: Quantity { kind: QuantityKind::Field(f @ (Field::V | Field::W)), x_order: 0, .. } }
                if c.terms.iter().any(|(q, _)| q.t_order == 2) =>
            {
                model.point_mass_stiffness(f, x)
            }
            _ => Vec::new(),
        };
        let mut buf = vec![0.0; n];
        let (mut terms, mut sizes) = (Vec::with_capacity(c.terms.len()), Vec::with_capacity(c.terms.len()));
        for (q, _) in &c.terms {
            let mut r = vec![0.0; n];
            quantity_row(model, *q, x, &mut r)?;
            sizes.push(row_size(model, *q, &r, &mut buf));
            terms.push(r);
        }
        Ok(ConditionRows { target, terms, sizes, tension })
    }
}

/// What [`add_condition`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Added {
    /// A constraint row was written at the given row; `velocity` when a
    /// nonzero coefficient multiplies a rate (R2 ≠ 0). The row was divided
    /// by `divisor` (1 unless it held a stiff spring's quantity, see
    /// [`add_condition`]): its right-hand side must be too.
    Row { velocity: bool, divisor: f64 },
    /// The constraint's row vanished (see [`row_is_negligible`]) and was
    /// left out: its row is zero again. `coefficients_vanish` when every
    /// coefficient is zero.
    Dropped { coefficients_vanish: bool },
    /// A load updated Ã, B̃ or C̃; `damping` when it wrote a nonzero
    /// rate term into B̃.
    Load { damping: bool },
}

/// Add one condition with coefficient values `k` (one per term) and basis
/// rows `rows` into `m`: a constraint becomes row `row` of R1 (time order
/// 0) and R2 (order 1), Σ k_i g_i (Eq. 2); a load `load on Q` with target
/// row s updates C̃, B̃ or Ã by −k_i s g_iᵀ (Eqs. 16–18; a spring k on Q is
/// C̃ = C + k s sᵀ).
pub fn add_condition(m: &mut SystemMut<'_>, row: usize, ci: usize, c: &CompiledCondition, k: &[f64], rows: &ConditionRows) -> Added {
    let n = m.n;
    match c.kind {
        ConditionKind::Constraint => {
            let velocity = c.terms.iter().zip(k).any(|((q, _), &k)| q.t_order > 0 && k != 0.0);
            // A position row that holds a stiff spring's quantity (its
            // natural condition, `M_x - k*phi = 0` beside `spring k on phi`):
            // written as G/c + s = 0 with the spring's energy k (sᵀq)² =
            // (k/c²)(Gq)² on the rows' null space, exact and well scaled at
            // any k (c the coefficient of the spring's quantity, G the rest).
            // Only where the rewritten energy (k/c²)(Gq)² is itself soft: a
            // natural condition, whose c is the spring's k. A geometric row
            // that merely couples the quantity (`w'*tan(d3) - phi = 0`)
            // would move the stiffness onto G; its spring stays split off.
            let spring = (!velocity)
                .then(|| {
                    c.terms.iter().zip(k).zip(&rows.terms).enumerate().find_map(|(t, (((q, _), &kt), g))| {
                        (q.t_order == 0 && kt != 0.0).then(|| m.stiff.iter().position(|sp| sp.s == *g).map(|i| (t, i, kt))).flatten()
                    })
                })
                .flatten()
                .filter(|&(p, i, kt)| {
                    let g = rest_of_row(n, k, &rows.terms, p);
                    !is_stiff(m, m.stiff[i].k / (kt * kt), &g)
                });
            let (mut scale, mut coef_max) = (0.0f64, 0.0f64);
            let divisor = spring.map_or(1.0, |(_, _, kt)| kt);
            for (t, ((((q, _), &kt), g), size)) in c.terms.iter().zip(k).zip(&rows.terms).zip(&rows.sizes).enumerate() {
                let r = if q.t_order == 0 { &mut *m.r1 } else { &mut *m.r2 };
                // Divided first: k·size may overflow where k/c·size does not.
                scale += (kt / divisor).abs() * size;
                coef_max = coef_max.max(kt.abs());
                if spring.is_some_and(|(p, _, _)| p == t) {
                    for j in 0..n {
                        r[row * n + j] += g[j];
                    }
                } else {
                    let kt = kt / divisor;
                    for j in 0..n {
                        r[row * n + j] += kt * g[j];
                    }
                }
            }
            if let Some((p, i, kt)) = spring {
                // C̃ += (k/c²) G Gᵀ, G = Σ_{t≠p} k_t g_t.
                let sp = m.stiff.remove(i);
                let g = rest_of_row(n, k, &rows.terms, p);
                let w = sp.k / (kt * kt);
                for i in 0..n {
                    for j in 0..n {
                        m.c[i * n + j] += w * g[i] * g[j];
                    }
                }
            }
            let span = row * n..(row + 1) * n;
            if row_is_negligible(&m.r1[span.clone()], &m.r2[span.clone()], scale) {
                // Nothing to impose: leave the row out (it would only be a
                // zero row of [R1 R2]).
                m.r1[span.clone()].fill(0.0);
                m.r2[span].fill(0.0);
                Added::Dropped { coefficients_vanish: coef_max == 0.0 }
            } else {
                Added::Row { velocity, divisor }
            }
        }
        ConditionKind::Load { target } => {
            // A spring (a load −k·Q on Q itself, k > 0) far stiffer than the
            // blade is kept out of C̃ (see crate::modal::stiff).
            if let [(q, _)] = c.terms.as_slice() {
                if *q == target && k[0] < 0.0 && rows.terms[0] == rows.target && is_stiff(m, -k[0], &rows.target) {
                    m.stiff.push(StiffSpring { k: -k[0], s: rows.target.clone(), condition: ci });
                    return Added::Load { damping: false };
                }
            }
            let mut damping = false;
            for (((q, _), &k), g) in c.terms.iter().zip(k).zip(&rows.terms) {
                // A point mass M = −k on its own displacement v or w (`mass M
                // on w`): besides its inertia, Ω² M K in C̃, K the tension it
                // adds inboard and, on v, its in-plane softening
                // ([`StructuralModel::point_mass_stiffness`]).
                if q.t_order == 2 && q.kind == target.kind && q.x_order == target.x_order && !rows.tension.is_empty() && k != 0.0 {
                    let w = -m.omega2 * k;
                    for (ci, ti) in m.c.iter_mut().zip(&rows.tension) {
                        *ci += w * ti;
                    }
                }
                let target = match q.t_order {
                    0 => &mut *m.c,
                    1 => {
                        damping |= k != 0.0;
                        &mut *m.b
                    }
                    _ => &mut *m.a,
                };
                for (i, &si) in rows.target.iter().enumerate() {
                    if si != 0.0 {
                        let ks = k * si;
                        for j in 0..n {
                            target[i * n + j] -= ks * g[j];
                        }
                    }
                }
            }
            Added::Load { damping }
        }
        // A rotor's row, refused by `assemble` before any row is written.
        ConditionKind::Combination { .. } => Added::Load { damping: false },
    }
}

/// G = Σ_{t≠p} k_t g_t: a row without its term `p`.
fn rest_of_row(n: usize, k: &[f64], terms: &[Vec<f64>], p: usize) -> Vec<f64> {
    let mut g = vec![0.0; n];
    for (t, (&kt, gt)) in k.iter().zip(terms).enumerate() {
        if t != p {
            for j in 0..n {
                g[j] += kt * gt[j];
            }
        }
    }
    g
}

/// Stiffness ratio above which a spring is kept out of C̃: the spring's
/// own k·sᵀdiag(Ã)⁻¹s against the blade's largest C̃ᵢᵢ/Ãᵢᵢ (a cheap,
/// scale-free proxy for k‖L⁻¹s‖² / ‖L⁻¹C̃L⁻ᵀ‖). Below it the direct
/// formation loses at most about 1e-12 of the lowest mode (measured on the
/// paper blade, docs/verification.md).
pub const STIFF_RATIO: f64 = 100.0;

fn is_stiff(m: &SystemMut<'_>, k: f64, s: &[f64]) -> bool {
    let n = m.n;
    let diag = |v: &[f64], i: usize| v[i * n + i];
    let blade = (0..n).filter(|&i| diag(m.a, i) > 0.0).map(|i| diag(m.c, i) / diag(m.a, i)).fold(0.0f64, f64::max);
    // The terms of zero sᵢ are +0 and change no sum (which starts at −0, and
    // −0 + +0 = +0 reads as 0 below): skipped, with their divisions.
    let own: f64 = (0..n).filter(|&i| s[i] != 0.0 && diag(m.a, i) > 0.0).map(|i| s[i] * s[i] / diag(m.a, i)).sum();
    blade > 0.0 && k * own > STIFF_RATIO * blade
}

/// Assemble the system for `set` with parameter values `params` at rotor
/// speed `omega` (rad/s; pass `model.omega()` for the blade's own speed).
pub fn assemble(model: &StructuralModel, omega: f64, set: &ConstraintSet, params: &[f64]) -> Result<System, AssembleError> {
    let n = model.n();
    let n_lambda = set.n_constraints();
    if n_lambda >= n {
        return Err(AssembleError::TooManyConstraints { count: n_lambda, n });
    }
    if let Some(c) = set
        .conditions
        .iter()
        .find(|c| matches!(c.kind, ConditionKind::Combination { .. }) || c.terms.iter().any(|(q, _)| q.kind == QuantityKind::Hub))
    {
        return Err(AssembleError::RotorRow { origin: c.origin.clone() });
    }
    let blade = model.blade();
    let rel = releases(set, blade, omega, params)?;
    if !same_releases(model, &rel) {
        return Err(AssembleError::JointsNotInModel { model: model.basis.releases().len(), set: rel.len() });
    }
    let (mut a, mut b, mut c) = (row_major(&model.a), row_major(&model.b), row_major(&model.c(omega)));
    add_distributed_terms(model, set, params, omega, [&mut a, &mut b, &mut c])?;
    let (mut r1, mut r2) = (vec![0.0; n_lambda * n], vec![0.0; n_lambda * n]);
    let mut f = vec![0.0; n];
    let mut r = vec![0.0; n_lambda];
    let mut row_condition = Vec::with_capacity(n_lambda);
    let mut row_divisor = Vec::with_capacity(n_lambda);
    let (mut warnings, mut negative_rates) = (Vec::new(), Vec::new());
    let mut stiff = Vec::new();
    let mut sys = SystemMut { n, a: &mut a, b: &mut b, c: &mut c, r1: &mut r1, r2: &mut r2, stiff: &mut stiff, omega2: omega * omega };
    let mut row = 0;
    let mut k = Vec::new();
    // Loads first, then the constraint rows in set order: a row that holds
    // a stiff spring's quantity is written with the spring known (see
    // add_condition). Loads only touch Ã, B̃, C̃ and rows only R1, R2, so
    // the order between the two kinds changes nothing else.
    let mut pending: Vec<(usize, f64, Vec<f64>, ConditionRows)> = Vec::new();
    for (ci, cond) in set.conditions.iter().enumerate() {
        let origin = &cond.origin;
        // A station may use L (and nothing else of the blade).
        let x = cond.station.eval(params, &crate::constraints::station_values(blade, omega));
        if !x.is_finite() {
            return Err(AssembleError::NonFinite {
                origin: origin.clone(),
                what: "the station x".into(),
                value: x,
                hint: non_finite_hint(&origin.text),
            });
        }
        if x < -1e-12 * blade.length || x > blade.length * (1.0 + 1e-12) {
            return Err(AssembleError::StationOutside { origin: origin.clone(), x, length: blade.length });
        }
        let x = snap_to_joint(model, x.clamp(0.0, blade.length));
        check_sides(model, set, &rel, cond, x)?;
        let bv = blade_values(blade, omega, x);
        let rest = cond.rest.eval(params, &bv);
        coefficient_values(cond, "the constant term", [rest])?;
        k.clear();
        k.extend(cond.terms.iter().map(|(_, coef)| coef.eval(params, &bv)));
        coefficient_values(cond, "", k.iter().copied())?;
        let names_u = |q: &Quantity| q.kind == QuantityKind::Field(Field::U);
        if model.basis.len(Field::U) == 0
            && (cond.terms.iter().any(|(q, _)| names_u(q)) || matches!(&cond.kind, ConditionKind::Load { target } if names_u(target)))
        {
            return Err(AssembleError::NoAxialField { origin: origin.clone() });
        }
        let rows = ConditionRows::at(model, cond, x).map_err(|message| AssembleError::Basis { origin: origin.clone(), message })?;
        let ConditionKind::Load { target } = cond.kind else {
            pending.push((ci, rest, k.clone(), rows));
            continue;
        };
        // A load on Q proportional to Q itself (or its rate or
        // acceleration) with k > 0 is a negative spring, damper or
        // mass: allowed, but worth a warning.
        for ((q, _), &kq) in cond.terms.iter().zip(&k) {
            if kq > 0.0 && q.kind == target.kind && q.x_order == target.x_order {
                negative_rates.push(NegativeRate {
                    condition: ci,
                    origin: origin.clone(),
                    what: ["spring", "damper", "mass"][usize::from(q.t_order.min(2))],
                    rate: -kq,
                });
            }
        }
        add_condition(&mut sys, row, ci, cond, &k, &rows);
        for (fi, si) in f.iter_mut().zip(&rows.target) {
            *fi += rest * si;
        }
    }
    for (ci, rest, k, rows) in pending {
        let cond = &set.conditions[ci];
        match add_condition(&mut sys, row, ci, cond, &k, &rows) {
            Added::Row { divisor, .. } => {
                r[row] = -rest / divisor;
                row_condition.push(ci);
                row_divisor.push(divisor);
                row += 1;
            }
            Added::Dropped { coefficients_vanish } => {
                warnings.push(DroppedRow { condition: ci, origin: cond.origin.clone(), coefficients_vanish });
            }
            Added::Load { .. } => {}
        }
    }
    for (di, d) in set.distributed.iter().enumerate() {
        if d.target.kind == QuantityKind::Field(Field::U) && model.basis.len(Field::U) == 0 {
            return Err(AssembleError::NoAxialField { origin: d.origin.clone() });
        }
        let g = distributed_force(model, d, params, omega, 0.0, 0.0)
            .map_err(|message| AssembleError::Basis { origin: d.origin.clone(), message })?;
        if let Some(v) = g.iter().find(|v| !v.is_finite()) {
            return Err(AssembleError::NonFinite {
                origin: set.distributed[di].origin.clone(),
                what: "the distributed load".into(),
                value: *v,
                hint: non_finite_hint(&d.origin.text),
            });
        }
        for (fi, gi) in f.iter_mut().zip(&g) {
            *fi += gi;
        }
    }
    let mat = |v: &[f64], rows: usize| Mat::from_fn(rows, n, |i, j| v[i * n + j]);
    r.truncate(row);
    Ok(System {
        a: mat(&a, n),
        b: mat(&b, n),
        c: mat(&c, n),
        f,
        r1: mat(&r1, row),
        r2: mat(&r2, row),
        r,
        row_condition,
        row_divisor,
        omega,
        warnings,
        negative_rates,
        stiff,
    })
}

/// The field terms of the distributed loads (`along span: load on Q =
/// Σ c_k(x) Q_k + …`), Eq. (15) with EXPR linear in q: the generalized
/// force ∫ c_k(x) s(x) g_k(x)ᵀ q^(t_k) dx, s the row of Q and g_k of Q_k,
/// moves to the left-hand side as `[A, B, C][t_k] −= Σ_g w_g c_k s g_kᵀ`
/// over [`span_points`] (a foundation `-k*w` stiffens C̃, an added mass
/// `-m_a*ddot(w)` adds to Ã). Returns whether any term is a damping (t_k =
/// 1, nonzero). `abc` are row-major N × N.
pub(crate) fn add_distributed_terms(
    model: &StructuralModel,
    set: &ConstraintSet,
    params: &[f64],
    omega: f64,
    abc: [&mut [f64]; 3],
) -> Result<bool, AssembleError> {
    if set.distributed.iter().all(|d| d.terms.is_empty()) {
        return Ok(false);
    }
    let n = model.n();
    let [a, b, c] = abc;
    let mut damping = false;
    let mut g = vec![0.0; n];
    for d in set.distributed.iter().filter(|d| !d.terms.is_empty()) {
        let names_u = |q: &Quantity| q.kind == QuantityKind::Field(Field::U);
        if model.basis.len(Field::U) == 0 && (names_u(&d.target) || d.terms.iter().any(|(q, _)| names_u(q))) {
            return Err(AssembleError::NoAxialField { origin: d.origin.clone() });
        }
        let basis_error = |message| AssembleError::Basis { origin: d.origin.clone(), message };
        for (x, w, s) in span_points(model, d).map_err(basis_error)? {
            let bv = blade_values(model.blade(), omega, x);
            for (q, coef) in &d.terms {
                let k = coef.eval(params, &bv);
                if !k.is_finite() {
                    return Err(AssembleError::NonFinite {
                        origin: d.origin.clone(),
                        what: format!("the coefficient of {q} at x = {x}"),
                        value: k,
                        hint: non_finite_hint(&d.origin.text),
                    });
                }
                if k == 0.0 {
                    continue;
                }
                quantity_row(model, q.with_t_order(0), x, &mut g).map_err(basis_error)?;
                let m = match q.t_order {
                    0 => &mut *c,
                    1 => {
                        damping = true;
                        &mut *b
                    }
                    _ => &mut *a,
                };
                for (i, &si) in s.iter().enumerate() {
                    if si != 0.0 {
                        let ks = w * k * si;
                        for (mij, gj) in m[i * n..(i + 1) * n].iter_mut().zip(&g) {
                            *mij -= ks * gj;
                        }
                    }
                }
            }
        }
    }
    Ok(damping)
}

/// The quadrature points of distributed load `d`: `(x, weight, row of its
/// target at x)` on [0, L], split at the blade's stations, at the joints
/// (where a release function has a kink or a step) and at the stations of
/// the load's tables of x (its kinks).
pub fn span_points(model: &StructuralModel, d: &crate::constraints::CompiledDistributed) -> Result<Vec<(f64, f64, Vec<f64>)>, String> {
    let blade = model.blade();
    let target = d.target;
    let mut bp = blade.breakpoints();
    bp.extend(model.basis.releases().iter().map(|r| r.station));
    bp.extend(d.knots.iter().filter(|&&x| x > 0.0 && x < blade.length));
    bp.sort_by(f64::total_cmp);
    bp.dedup();
    let n = model.n();
    crate::model::quadrature::piecewise_gauss(&bp, model.quadrature_order)
        .into_iter()
        .map(|(x, w)| {
            let mut row = vec![0.0; n];
            quantity_row(model, target, x, &mut row).map(|()| (x, w, row))
        })
        .collect()
}

/// The generalized force of distributed load `d` (Eq. 15) at time `t` and
/// forcing frequency `forcing`: Σ_g w_g·EXPR(x_g, t)·s(x_g), s the row of
/// its target, over [`span_points`].
pub fn distributed_force(
    model: &StructuralModel,
    d: &crate::constraints::CompiledDistributed,
    params: &[f64],
    omega: f64,
    t: f64,
    forcing: f64,
) -> Result<Vec<f64>, String> {
    let mut g = vec![0.0; model.n()];
    for (x, w, row) in span_points(model, d)? {
        let mut bv = blade_values(model.blade(), omega, x);
        bv[crate::constraints::BladeSym::T.index()] = t;
        bv[crate::constraints::BladeSym::Forcing.index()] = forcing;
        let p = w * d.value.eval(params, &bv);
        for (gi, si) in g.iter_mut().zip(&row) {
            *gi += p * si;
        }
    }
    Ok(g)
}

/// `Err(NonFinite)` naming the first non-finite value of `values`: the
/// coefficient of the term it belongs to, or `what` when given.
fn coefficient_values(c: &CompiledCondition, what: &str, values: impl IntoIterator<Item = f64>) -> Result<(), AssembleError> {
    for (i, v) in values.into_iter().enumerate() {
        if !v.is_finite() {
            let what = if what.is_empty() { format!("the coefficient of {}", c.terms[i].0) } else { what.to_string() };
            return Err(AssembleError::NonFinite { origin: c.origin.clone(), what, value: v, hint: non_finite_hint(&c.origin.text) });
        }
    }
    Ok(())
}
