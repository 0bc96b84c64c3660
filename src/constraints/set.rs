//! Compiled auxiliary-condition sets: what both front ends produce.
//!
//! A [`ConstraintSet`] holds, for every condition of Eq. (2) and every load
//! of Eq. (16), its station and the coefficients of its linear form
//! Σ coef_k·Quantity_k + rest as callable coefficient functions. Text files
//! ([`ConstraintSet::from_text`], feature `text`) evaluate the grammar's IR;
//! `constraint!` emits native Rust functions ([`Coef::Native`]). Evaluating
//! rows for new parameter values never parses or lowers again.

use auxblade_grammar::diag::did_you_mean;
pub use auxblade_grammar::ir::Unit;
pub use auxblade_grammar::ir::{
    checked_tan, sign, table, BladeSym, ConditionKind, Field, JointKind, Member, Quantity, QuantityKind, Rate, Scalar, Side,
};
use std::sync::Arc;

use crate::model::blade::Blade;

/// Blade symbols at a station, indexed by [`BladeSym::index`].
pub type BladeValues = [f64; BladeSym::COUNT];

/// A coefficient function emitted by `constraint!`: parameter values and
/// blade symbols at the station → value.
pub type CoefFn = fn(&[f64], &BladeValues) -> f64;

/// A function of a nonlinear condition emitted by `constraint!`: parameter
/// values, blade symbols at the station and quantity values → value.
pub type NonlinearFn = fn(&[f64], &BladeValues, &[f64]) -> f64;

/// The residual or one Jacobian entry of a nonlinear condition.
#[derive(Debug, Clone)]
pub enum NCoef {
    /// Compiled Rust code (the macro path).
    Native(NonlinearFn),
    /// The expression tree (the text path).
    Ir(auxblade_grammar::ir::NExpr),
}

impl NCoef {
    #[inline]
    pub fn eval(&self, params: &[f64], blade: &BladeValues, q: &[f64]) -> f64 {
        match self {
            NCoef::Native(f) => f(params, blade, q),
            NCoef::Ir(e) => e.eval(params, blade, q),
        }
    }
}

/// A condition or load that is nonlinear in field quantities:
/// C(Q_1, …, Q_m, t) with its exact Jacobian ∂C/∂Q_k
/// ([`auxblade_grammar::ir::Nonlinear`]). Its `terms` and `rest` hold the
/// linearization about Q = 0.
#[derive(Debug, Clone)]
pub struct CompiledNonlinear {
    pub quantities: Vec<Quantity>,
    pub residual: NCoef,
    pub jacobian: Vec<NCoef>,
}

/// A coefficient of a linear form.
#[derive(Debug, Clone)]
pub enum Coef {
    /// Compiled Rust code (the macro path). No interpreter involved.
    Native(CoefFn),
    /// The IR expression, evaluated directly (the text path).
    Ir(Scalar),
}

impl Coef {
    /// Whether the coefficient reads a blade's azimuth (`psi`); a compiled
    /// one does not (the macro refuses a rotor).
    pub fn uses_azimuth(&self) -> bool {
        matches!(self, Coef::Ir(s) if s.uses_azimuth())
    }
    #[inline]
    pub fn eval(&self, params: &[f64], blade: &BladeValues) -> f64 {
        match self {
            Coef::Native(f) => f(params, blade),
            Coef::Ir(s) => s.eval(params, blade),
        }
    }
}

/// Blade symbols of `blade` at station `x`, with rotor speed `omega` (rad/s),
/// and `x` itself; time `t` and the forcing frequency are 0.
pub fn blade_values(blade: &Blade, omega: f64, x: f64) -> BladeValues {
    let p = blade.props_at(x);
    let mut b = [0.0; BladeSym::COUNT];
    b[BladeSym::L.index()] = blade.length;
    b[BladeSym::Omega.index()] = omega;
    b[BladeSym::EiFlap.index()] = p.flap_stiffness;
    b[BladeSym::EiLag.index()] = p.lag_stiffness;
    b[BladeSym::Gj.index()] = p.torsion_stiffness;
    b[BladeSym::M.index()] = p.mass;
    b[BladeSym::IChord.index()] = p.chordwise_inertia;
    b[BladeSym::IFlap.index()] = p.flapwise_inertia;
    b[BladeSym::X.index()] = x;
    // The static state at t = 0; a response sets both (crate::response).
    b[BladeSym::T.index()] = 0.0;
    b[BladeSym::Forcing.index()] = 0.0;
    b
}

/// Blade symbols available to a station expression: `L` (and `Omega`);
/// section properties are NaN there, since a station is "numbers,
/// parameters and L".
pub fn station_values(blade: &Blade, omega: f64) -> BladeValues {
    let mut b = [f64::NAN; BladeSym::COUNT];
    b[BladeSym::L.index()] = blade.length;
    b[BladeSym::Omega.index()] = omega;
    b
}

/// A declared parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    pub name: String,
    /// Default in SI units, if declared with one.
    pub default: Option<f64>,
    /// The unit the default was written in (`param d3 = 30 deg`): bare
    /// values on the command line are in it, and it is shown with them.
    pub unit: Option<Unit>,
    pub line: usize,
}

impl ParamSpec {
    /// A value given in the declared unit, in SI: degrees to radians for
    /// `param d3 = 30 deg` (a bare `--set d3=45`, a Python `d3=45`).
    pub fn from_declared(&self, v: f64) -> f64 {
        if self.unit == Some(Unit::Deg) {
            v.to_radians()
        } else {
            v
        }
    }

    /// A value held in SI (radians) in the declared unit. Degrees are
    /// rounded to 15 significant digits, so that `30 deg` shows as 30 and
    /// not as the 29.999999999999996 that the round trip through radians
    /// gives (a change of at most 5e-16 relative).
    pub fn show(&self, si: f64) -> f64 {
        if self.unit == Some(Unit::Deg) {
            let d = si.to_degrees();
            format!("{d:.14e}").parse().unwrap_or(d)
        } else {
            si
        }
    }

    /// The declared unit's symbol.
    pub fn unit_symbol(&self) -> Option<&'static str> {
        match self.unit {
            Some(Unit::Deg) => Some("deg"),
            Some(Unit::Rad) => Some("rad"),
            None => None,
        }
    }
}

/// Where a condition came from, for messages: `file:line:col` and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct Origin {
    pub line: usize,
    pub col: usize,
    /// Byte range of the statement in the source.
    pub span: (usize, usize),
    pub text: String,
}

/// One compiled condition or load.
#[derive(Debug, Clone)]
pub struct CompiledCondition {
    pub kind: ConditionKind,
    pub station: Coef,
    /// Whether the station depends on parameters (else rows can be cached).
    pub station_uses_params: bool,
    pub terms: Vec<(Quantity, Coef)>,
    pub rest: Coef,
    /// Whether `rest` depends on time (`t` or `omega`): a
    /// time-dependent load or right-hand side, re-evaluated per time step
    /// and per forcing frequency.
    pub rest_uses_time: bool,
    /// For a condition or load nonlinear in field quantities, its residual
    /// and Jacobian; `terms` and `rest` are then its linearization about
    /// the undeformed state.
    pub nonlinear: Option<CompiledNonlinear>,
    pub origin: Origin,
}

/// One compiled distributed load (`along span: load on Q = EXPR`): the
/// generalized force ∫₀ᴸ EXPR(x, t)·(row of Q at x) dx (Eq. 15).
#[derive(Debug, Clone)]
pub struct CompiledDistributed {
    /// The quantity it does work on.
    pub target: Quantity,
    /// The field quantities at x with their coefficients per unit span
    /// (blade symbols those at x): a distributed stiffness, damping or mass.
    pub terms: Vec<(Quantity, Coef)>,
    /// The stations (m) of its tables of x (`table(x, …)`), where the
    /// integrand has a kink: the quadrature splits there.
    pub knots: Vec<f64>,
    /// The load per unit span; blade symbols are those at x.
    pub value: Coef,
    /// Whether it depends on `t` or `omega`.
    pub uses_time: bool,
    pub origin: Origin,
}

/// One compiled joint: `field` (v' for a lag hinge, w' for a
/// flap hinge, phi for a pitch joint) may jump at the station. Its springs,
/// dampers and moment are loads on `jump(Q)` in
/// [`ConstraintSet::conditions`].
#[derive(Debug, Clone)]
pub struct CompiledJoint {
    pub kind: JointKind,
    pub field: Field,
    pub station: Coef,
    /// Whether the station depends on parameters (the model is rebuilt per
    /// point then).
    pub station_uses_params: bool,
    pub origin: Origin,
}

/// A compiled set of auxiliary conditions and root loads.
#[derive(Debug, Clone)]
pub struct ConstraintSet {
    /// File name, or `constraint!` for sets built by the macro.
    pub name: String,
    /// The source text (for diagnostics).
    pub source: Arc<str>,
    pub params: Vec<ParamSpec>,
    /// Joints, in source order.
    pub joints: Vec<CompiledJoint>,
    pub conditions: Vec<CompiledCondition>,
    /// Distributed loads, in source order.
    pub distributed: Vec<CompiledDistributed>,
    /// The rotor the text declares (`rotor: N blades`): its hub and the
    /// rows between its blades and the hub. The set's own conditions,
    /// joints and loads are then every blade's.
    pub rotor: Option<RotorSpec>,
}

/// A rotor's declaration and rows, as compiled (docs/rotor.md, "The
/// language").
#[derive(Debug, Clone)]
pub struct RotorSpec {
    pub blades: usize,
    pub hub: Vec<HubSpec>,
    /// The hub's in-plane translations, when declared.
    pub translation: Option<TranslationSpec>,
    /// Tilts of the fixed frame (`hub tilt`), their components among
    /// [`Self::hub`].
    pub tilts: Vec<TiltSpec>,
    /// The hub coordinate that is the hub's rotation about the shaft
    /// (`hub rotation`), an index into [`Self::hub`].
    pub rotation: Option<usize>,
    /// Blades' own parameter values (`blade 3: c_lag = 0`), in source order.
    pub differ: Vec<DifferSpec>,
    /// The rows of the rotor, in source order (a row over plain quantities
    /// and a hub coordinate once per blade): conditions (Eq. 2) and
    /// springs, dampers and masses on combinations.
    pub rows: Vec<RotorRow>,
    /// The `rotor:` line.
    pub line: usize,
}

/// A hub coordinate: `hub coordinate NAME[: inertia I, spring K, damper C]`.
#[derive(Debug, Clone)]
pub struct HubSpec {
    pub name: String,
    pub inertia: Coef,
    pub spring: Coef,
    pub damper: Coef,
    pub origin: Origin,
}

/// The hub's translations: `hub translation X, Y: mass …; spring …; damper …`.
#[derive(Debug, Clone)]
pub struct TranslationSpec {
    pub names: [String; 2],
    pub mass: [Coef; 2],
    pub spring: [Coef; 2],
    pub damper: [Coef; 2],
    pub origin: Origin,
}

/// A tilt of the fixed frame: `hub tilt C, S: inertia …, spring …, damper …`,
/// its components hub coordinates `coordinates` (indices into
/// [`RotorSpec::hub`]).
#[derive(Debug, Clone)]
pub struct TiltSpec {
    pub coordinates: [usize; 2],
    pub inertia: Coef,
    pub spring: Coef,
    pub damper: Coef,
    pub origin: Origin,
}

/// One blade's own value of a parameter: `blade K: NAME = VALUE`.
#[derive(Debug, Clone)]
pub struct DifferSpec {
    /// The blade, from 0.
    pub blade: usize,
    /// The parameter (index into [`ConstraintSet::params`]).
    pub param: usize,
    pub value: Coef,
    pub origin: Origin,
}

/// One row of a rotor: Σ coef·(quantity of member) + rest = 0 for a
/// [`ConditionKind::Constraint`]; for a [`ConditionKind::Combination`] the
/// terms are the combination S and `rest` its rate.
#[derive(Debug, Clone)]
pub struct RotorRow {
    pub kind: ConditionKind,
    pub station: Coef,
    pub terms: Vec<(Member, Quantity, Coef)>,
    pub rest: Coef,
    pub origin: Origin,
}

impl RotorSpec {
    /// The names of the hub coordinates, then of the translations, in the
    /// order of [`Member::Hub`].
    pub fn hub_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.hub.iter().map(|h| h.name.clone()).collect();
        v.extend(self.translation.iter().flat_map(|t| t.names.clone()));
        v
    }
}

/// Errors binding parameter values. The messages name no front end: the
/// command line adds `--set`, the Python bindings their keyword.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BindError {
    /// An override names no declared parameter.
    #[error("no parameter `{name}` is declared{}", hint(.suggestion))]
    UnknownParam { name: String, suggestion: Option<String> },
    /// A parameter has neither a default nor an override.
    #[error("parameter `{name}` (line {line}) has no value: give it a default or a value")]
    Missing { name: String, line: usize },
    /// An override or default is not finite.
    #[error("parameter `{name}` = {value} is not finite")]
    NonFinite { name: String, value: f64 },
}

fn hint(s: &Option<String>) -> String {
    match s {
        Some(s) => format!(" (did you mean `{s}`?)"),
        None => String::new(),
    }
}

impl ConstraintSet {
    /// Build from the grammar's IR (the text path).
    pub fn from_program(name: &str, source: &str, p: &auxblade_grammar::Program) -> ConstraintSet {
        let origin = |line, col, span: auxblade_grammar::Span, text: &str| Origin {
            line,
            col,
            span: (span.start, span.end),
            text: text.to_string(),
        };
        let of_rotor = |c: &auxblade_grammar::ir::Condition| {
            matches!(c.kind, ConditionKind::Combination { .. }) || c.terms().iter().any(|t| t.member != Member::Every)
        };
        let rotor = p.rotor.as_ref().map(|r| RotorSpec {
            blades: r.blades as usize,
            hub: r
                .hub
                .iter()
                .map(|h| HubSpec {
                    name: h.name.clone(),
                    inertia: Coef::Ir(h.inertia.clone()),
                    spring: Coef::Ir(h.spring.clone()),
                    damper: Coef::Ir(h.damper.clone()),
                    origin: origin(h.line, h.col, h.span, &h.text),
                })
                .collect(),
            translation: r.translation.as_ref().map(|t| TranslationSpec {
                names: t.names.clone(),
                mass: t.mass.clone().map(Coef::Ir),
                spring: t.spring.clone().map(Coef::Ir),
                damper: t.damper.clone().map(Coef::Ir),
                origin: origin(t.line, t.col, t.span, &t.text),
            }),
            rotation: r.rotation.map(|k| k as usize),
            tilts: r
                .tilts
                .iter()
                .map(|t| TiltSpec {
                    coordinates: t.coordinates.map(|c| c as usize),
                    inertia: Coef::Ir(t.inertia.clone()),
                    spring: Coef::Ir(t.spring.clone()),
                    damper: Coef::Ir(t.damper.clone()),
                    origin: origin(t.line, t.col, t.span, &t.text),
                })
                .collect(),
            differ: r
                .differ
                .iter()
                .map(|d| DifferSpec {
                    blade: d.blade as usize,
                    param: d.param,
                    value: Coef::Ir(d.value.clone()),
                    origin: origin(d.line, d.col, d.span, &d.text),
                })
                .collect(),
            rows: p
                .conditions
                .iter()
                .filter(|c| of_rotor(c))
                .map(|c| RotorRow {
                    kind: c.kind,
                    station: Coef::Ir(c.station.clone()),
                    terms: c.terms().iter().map(|t| (t.member, t.quantity, Coef::Ir(t.coef.clone()))).collect(),
                    rest: Coef::Ir(c.rest().clone()),
                    origin: origin(c.line, c.col, c.span, &c.text),
                })
                .collect(),
            line: r.line,
        });
        let conditions = p
            .conditions
            .iter()
            .filter(|c| !of_rotor(c))
            .map(|c| CompiledCondition {
                kind: c.kind,
                station: Coef::Ir(c.station.clone()),
                station_uses_params: c.station.uses_params(),
                terms: c.terms().iter().map(|t| (t.quantity, Coef::Ir(t.coef.clone()))).collect(),
                rest: Coef::Ir(c.rest().clone()),
                rest_uses_time: c.rest().uses_time() || c.nonlinear.as_ref().is_some_and(|n| n.residual.uses_time()),
                nonlinear: c.nonlinear.as_ref().map(|n| CompiledNonlinear {
                    quantities: n.quantities.clone(),
                    residual: NCoef::Ir(n.residual.clone()),
                    jacobian: n.jacobian.iter().cloned().map(NCoef::Ir).collect(),
                }),
                origin: Origin { line: c.line, col: c.col, span: (c.span.start, c.span.end), text: c.text.clone() },
            })
            .collect();
        let joints = p
            .joints
            .iter()
            .map(|j| CompiledJoint {
                kind: j.kind,
                field: j.field,
                station: Coef::Ir(j.station.clone()),
                station_uses_params: j.station.uses_params(),
                origin: Origin { line: j.line, col: j.col, span: (j.span.start, j.span.end), text: j.text.clone() },
            })
            .collect();
        let distributed = p
            .distributed
            .iter()
            .map(|d| CompiledDistributed {
                target: d.target,
                terms: d.terms.iter().map(|t| (t.quantity, Coef::Ir(t.coef.clone()))).collect(),
                knots: d.knots(),
                value: Coef::Ir(d.value.clone()),
                uses_time: d.value.uses_time(),
                origin: Origin { line: d.line, col: d.col, span: (d.span.start, d.span.end), text: d.text.clone() },
            })
            .collect();
        let index = auxblade_grammar::LineIndex::new(source);
        ConstraintSet {
            distributed,
            name: name.to_string(),
            source: Arc::from(source),
            joints,
            params: p
                .params
                .iter()
                .map(|q| ParamSpec { name: q.name.clone(), default: q.default, unit: q.unit, line: index.line(q.span.start) })
                .collect(),
            conditions,
            rotor,
        }
    }

    /// Parse, check and lower `source` (the text path).
    #[cfg(feature = "text")]
    pub fn from_text(name: &str, source: &str) -> Result<ConstraintSet, auxblade_grammar::Diagnostics> {
        let p = auxblade_grammar::compile(source)?;
        Ok(ConstraintSet::from_program(name, source, &p))
    }

    /// True when a load or a right-hand side depends on time (`t` or
    /// `omega`): the set describes a forced response.
    pub fn uses_time(&self) -> bool {
        self.conditions.iter().any(|c| c.rest_uses_time) || self.distributed.iter().any(|d| d.uses_time)
    }

    /// The conditions and loads that are nonlinear in field quantities
    /// (indices into `conditions`). `modes` and `sweep` solve their
    /// linearization about the undeformed state, and only when asked.
    pub fn nonlinear(&self) -> Vec<usize> {
        self.conditions.iter().enumerate().filter(|(_, c)| c.nonlinear.is_some()).map(|(i, _)| i).collect()
    }

    /// Number of constraint rows Nλ (loads excluded).
    pub fn n_constraints(&self) -> usize {
        self.conditions.iter().filter(|c| c.kind == ConditionKind::Constraint).count()
    }

    /// Parameter values: defaults overridden by `overrides` (SI units).
    pub fn bind(&self, overrides: &[(String, f64)]) -> Result<Vec<f64>, BindError> {
        let mut vals: Vec<Option<f64>> = self.params.iter().map(|p| p.default).collect();
        for (name, v) in overrides {
            let Some(i) = self.params.iter().position(|p| &p.name == name) else {
                return Err(BindError::UnknownParam {
                    name: name.clone(),
                    suggestion: did_you_mean(name, self.params.iter().map(|p| p.name.as_str())).map(str::to_string),
                });
            };
            if !v.is_finite() {
                return Err(BindError::NonFinite { name: name.clone(), value: *v });
            }
            vals[i] = Some(*v);
        }
        self.params.iter().zip(vals).map(|(p, v)| v.ok_or_else(|| BindError::Missing { name: p.name.clone(), line: p.line })).collect()
    }

    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// The SI unit parameter `i` carries by its use, for labels: a parameter
    /// that is (up to a numeric factor) the whole rate of a `spring`, `damper`
    /// or `mass` load (Eq. 16) has the unit of that rate, e.g. `N m/rad` for
    /// `spring k on w'` and `N s/m` for `damper c on v`. None when no load
    /// uses it alone, when loads disagree, or for the macro path (compiled
    /// coefficients cannot be inspected).
    pub fn param_rate_unit(&self, i: usize) -> Option<&'static str> {
        use auxblade_grammar::ir::{QuantityKind, Scalar};
        fn lone_param(s: &Scalar) -> Option<usize> {
            match s {
                Scalar::Param(i) => Some(*i),
                Scalar::Neg(a) => lone_param(a),
                Scalar::Bin(auxblade_grammar::ir::BinOp::Mul, a, b) => match (a.as_ref(), b.as_ref()) {
                    (Scalar::Num(_), x) | (x, Scalar::Num(_)) => lone_param(x),
                    _ => None,
                },
                _ => None,
            }
        }
        let mut found: Option<&'static str> = None;
        for c in &self.conditions {
            let ConditionKind::Load { target } = c.kind else { continue };
            let QuantityKind::Field(f) = target.kind else { continue };
            // Rotational for slopes and for the twist; translational otherwise.
            let rotational = f == Field::Phi || (f != Field::U && target.x_order == 1);
            if target.x_order > 1 {
                continue;
            }
            for (q, coef) in &c.terms {
                let Coef::Ir(s) = coef else { continue };
                if q.kind != target.kind || q.x_order != target.x_order || lone_param(s) != Some(i) {
                    continue;
                }
                let unit = match (q.t_order, rotational) {
                    (0, true) => "N m/rad",
                    (0, false) => "N/m",
                    (1, true) => "N m s/rad",
                    (1, false) => "N s/m",
                    (2, true) => "kg m^2",
                    (_, false) => "kg",
                    (_, true) => continue,
                };
                match found {
                    None => found = Some(unit),
                    Some(u) if u == unit => {}
                    Some(_) => return None,
                }
            }
        }
        found
    }
}
