//! A problem description, as every front end gives it, and its loading:
//! the blade source, the conditions, the parameter overrides (in their
//! declared units) and rotor speed, the linearization, the method and the
//! coordinates → a [`Study`] with the notices of loading, in the order they
//! are shown, and the files read. Nothing is printed and no global state
//! is kept: the files read are returned ([`Loaded::inputs`]).

use crate::constraints::ConstraintSet;
use crate::error::{Error, OverrideProblem, RequestProblem};
use crate::front::notice::{Level, Notice, LINTS_SHOWN};
use crate::modal::{Method, Options};
use crate::model::blade::Coordinates;
use crate::model::io::{read_blade, BladeFormat, ReadNote, ReadOptions};
use crate::model::Blade;
use crate::study::{Study, StudyError, StudyWarning};
use std::path::{Path, PathBuf};

/// Where the blade comes from.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum BladeSource {
    /// The paper's sample blade, built in.
    #[default]
    PaperSample,
    /// A blade file of any supported format, told apart by content.
    File(PathBuf),
    /// The TOML blade format as text, under a name for messages.
    Toml { name: String, text: String },
}

/// Where the conditions come from.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Conditions {
    /// The root conditions the blade file implies (BModes `hub_conn`).
    #[default]
    Implied,
    /// An `.aux` file.
    File(PathBuf),
    /// The text of the conditions, under a name for messages.
    Text { name: String, text: String },
}

/// The unit a parameter override's value is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueUnit {
    /// The parameter's declared unit (degrees for `param d3 = 30 deg`): a
    /// bare value. The rotor speed is in rpm.
    Declared,
    /// SI, converted from a unit written with the value (`45deg`).
    Si,
}

/// One parameter override; `rotor_speed_rpm` sets the blade's rotor speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    pub name: String,
    pub value: f64,
    pub unit: ValueUnit,
    /// The override as the user wrote it (`d3=45deg`), for messages.
    pub text: String,
}

impl Override {
    /// A value in the parameter's declared unit.
    pub fn declared(name: impl Into<String>, value: f64) -> Override {
        let name = name.into();
        let text = format!("{name}={}", auxblade_grammar::diag::fmt_g(value));
        Override { name, value, unit: ValueUnit::Declared, text }
    }
}

/// The name under which an override sets the rotor speed (rpm).
pub const ROTOR_SPEED: &str = "rotor_speed_rpm";

/// What to solve: everything a front end gathers before the first solve.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Problem {
    pub blade: BladeSource,
    /// Blade-file fields given but not modelled, to drop with a warning.
    pub ignore: Vec<String>,
    /// Read a BModes tip-mass block as BModes reads it
    /// ([`ReadOptions::bmodes_compat`]).
    pub bmodes_compat: bool,
    /// The component of a file that holds several
    /// ([`ReadOptions::component`]).
    pub component: Option<crate::model::ComponentKind>,
    pub conditions: Conditions,
    pub overrides: Vec<Override>,
    /// Replace nonlinear conditions and loads by their linearization about
    /// the undeformed state.
    pub linearize: bool,
    /// The request solves nonlinear conditions as written (the time
    /// response); every other request solves a linear system and refuses
    /// them unless [`Self::linearize`].
    pub solves_nonlinear: bool,
    pub method: Method,
    /// Coordinates per series for every family (None: the blade file's).
    pub coordinates: Option<usize>,
    /// The request solves a rotor that the conditions declare (`modes`);
    /// every other request refuses one ([`Error::RotorNotSolved`]).
    pub solves_rotor: bool,
}

/// A loaded problem.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub study: Study,
    /// The notices of loading, in the order they are shown: those of
    /// [`Self::reading`], then those of the assembled study
    /// ([`study_notices`]).
    pub notices: Vec<Notice>,
    /// The notices of reading the inputs (the blade reader's, the implied
    /// root conditions, the linearization): what a solve of the same
    /// inputs with other parameter values shows again before its own
    /// [`study_notices`].
    pub reading: Vec<Notice>,
    /// Every file read (blade, section-property and conditions files).
    pub inputs: Vec<PathBuf>,
    /// The blade file's format, when the blade came from a file.
    pub blade_format: Option<BladeFormat>,
    /// The rotor the conditions declare, on [`Self::study`]'s blade (with
    /// [`Problem::solves_rotor`]).
    pub rotor: Option<crate::rotor::Rotor>,
}

/// A blade read from its source, with the reader's notices.
#[derive(Debug, Clone)]
pub struct LoadedBlade {
    pub blade: Blade,
    pub format: Option<BladeFormat>,
    /// The reader's warnings and notes.
    pub notices: Vec<Notice>,
    /// The reader's warnings and notes as it gave them (a converted file
    /// keeps them as comments).
    pub notes: Vec<ReadNote>,
    /// Root conditions the file implies, as `.aux` text.
    pub root_conditions: Option<String>,
    pub inputs: Vec<PathBuf>,
}

/// Read the blade of `source` as `read` says (dropping the fields of its
/// `ignore` with a warning).
pub fn load_blade(source: &BladeSource, read: &ReadOptions) -> Result<LoadedBlade, Error> {
    let ignore = &read.ignore;
    match source {
        BladeSource::PaperSample => Ok(LoadedBlade {
            blade: Blade::paper_sample(),
            format: None,
            notices: Vec::new(),
            notes: Vec::new(),
            root_conditions: None,
            inputs: Vec::new(),
        }),
        BladeSource::Toml { name, text } => {
            let blade = Blade::from_toml_str(text).map_err(|error| Error::Blade { path: PathBuf::from(name), error: Box::new(error) })?;
            Ok(LoadedBlade {
                blade,
                format: Some(BladeFormat::Toml),
                notices: Vec::new(),
                notes: Vec::new(),
                root_conditions: None,
                inputs: Vec::new(),
            })
        }
        BladeSource::File(p) => {
            let input = read_blade(p, read).map_err(|error| Error::Blade { path: p.clone(), error: Box::new(error) })?;
            // Warnings first, then notes, each in the order read.
            let (warnings, notes): (Vec<&ReadNote>, Vec<&ReadNote>) = input.notes.iter().partition(|n| n.is_warning());
            let mut notices: Vec<Notice> =
                warnings.into_iter().chain(notes).map(|n| Notice::Reader { path: p.clone(), note: n.clone() }).collect();
            // A field to ignore that matched nothing is a typo or a field of
            // another format: say so rather than accept it without a word.
            for name in ignore {
                let alias = match name.as_str() {
                    "tc_offst" => "tension_centre_offset",
                    "sc_offst" => "shear_centre_offset",
                    n => n,
                };
                let dropped = |k: &str| input.notes.iter().any(|n| n.ignored() == Some(k));
                if !dropped(name) && !dropped(alias) {
                    notices.push(Notice::IgnoreUnmatched { path: p.clone(), name: name.clone() });
                }
            }
            Ok(LoadedBlade {
                blade: input.blade,
                format: Some(input.format),
                notices,
                notes: input.notes,
                root_conditions: input.root_conditions,
                inputs: input.sources,
            })
        }
    }
}

/// The hint of a blade-file error in the terms of `d`: the reader's own
/// (`give 0`), and how to drop the refused fields with a warning.
pub fn blade_hint(e: &crate::model::blade::BladeError, d: &dyn crate::front::Dialect) -> Option<String> {
    use crate::front::Opt;
    let hint = e.hint.clone();
    match e.ignorable() {
        [] => hint,
        [k] => Some(format!(
            "{}, or run with `{}` to go on without it (with a warning)",
            hint.unwrap_or_else(|| "leave it out".into()),
            d.option(Opt::Ignore, Some(k))
        )),
        keys => {
            let keys: Vec<&str> = keys.iter().map(String::as_str).collect();
            Some(format!(
                "{}; `{}` goes on without all of them (with warnings)",
                hint.unwrap_or_else(|| "leave them out".into()),
                d.options(Opt::Ignore, &keys)
            ))
        }
    }
}

/// Compile conditions text under `name`.
#[cfg(feature = "text")]
pub fn compile(name: &str, text: &str) -> Result<ConstraintSet, Error> {
    ConstraintSet::from_text(name, text).map_err(|diagnostics| Error::Conditions {
        name: name.to_string(),
        text: text.to_string(),
        diagnostics,
    })
}

/// Conditions as text need the parser: without the `text` feature only
/// sets built by `constraint!` are used.
#[cfg(not(feature = "text"))]
pub fn compile(name: &str, _text: &str) -> Result<ConstraintSet, Error> {
    Err(Error::NoParser { name: name.to_string() })
}

/// Read and compile an `.aux` file.
pub fn load_conditions(path: &Path) -> Result<ConstraintSet, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Read { path: path.to_path_buf(), message: e.to_string() })?;
    compile(&path.display().to_string(), &text)
}

/// Refuse a set with conditions or loads nonlinear in field quantities
/// for a request that solves a linear system.
pub fn require_linear(set: &ConstraintSet) -> Result<(), Error> {
    let nonlinear = set.nonlinear();
    match nonlinear.first() {
        Some(&i) => Err(Error::Nonlinear { name: set.name.clone(), origin: set.conditions[i].origin.clone(), count: nonlinear.len() }),
        None => Ok(()),
    }
}

/// A [`StudyError`] of `set`, with the origins of dependent rows.
pub fn study_error(set: &ConstraintSet, error: StudyError) -> Error {
    let dependent = match &error {
        StudyError::Eigen { dependent, .. } => dependent.iter().map(|&c| set.conditions[c].origin.clone()).collect(),
        _ => Vec::new(),
    };
    Error::Study { name: set.name.clone(), text: set.source.to_string(), error: Box::new(error), dependent, at: None }
}

/// A [`crate::rotor::RotorError`] of the rotor `set` declares, located at
/// its row.
pub fn rotor_error(set: &ConstraintSet, error: crate::rotor::RotorError) -> Error {
    use crate::rotor::RotorError;
    match error {
        RotorError::Study(e) => return study_error(set, e),
        RotorError::Dependent { rank, rows, conditions } => {
            // A blade's row names its condition in the set, a rotor row its
            // own after them.
            let n = set.conditions.len();
            let dependent = conditions
                .iter()
                .filter_map(|&c| match c.checked_sub(n) {
                    None => set.conditions.get(c).map(|k| k.origin.clone()),
                    Some(i) => set.rotor.as_ref().and_then(|r| r.condition_origin(i)).cloned(),
                })
                .collect();
            let error = crate::modal::EigenError::DependentRows { rank, rows, dependent: Vec::new() };
            return Error::Study {
                name: set.name.clone(),
                text: set.source.to_string(),
                error: Box::new(StudyError::Eigen { error, dependent: Vec::new() }),
                dependent,
                at: None,
            };
        }
        _ => {}
    }
    let origin = set.rotor.as_ref().and_then(|spec| error.origin(spec)).cloned().map(Box::new);
    Error::Rotor { name: set.name.clone(), text: set.source.to_string(), error: Box::new(error), origin, at: None }
}

/// SI parameter values by name, and the rotor speed (rpm) if given.
pub type Resolved = (Vec<(String, f64)>, Option<f64>);

/// The SI overrides of `set` and the rotor speed (rpm) of `overrides`: a
/// bare value is in the parameter's declared unit; a unit written on a
/// parameter declared without one is an error, and so is a rotor speed
/// that is negative or not finite. A name that is no parameter is left to
/// binding ([`crate::constraints::BindError::UnknownParam`]).
pub fn resolve_overrides(set: &ConstraintSet, overrides: &[Override]) -> Result<Resolved, Error> {
    let mut out = Vec::new();
    let mut rpm = None;
    for o in overrides {
        let bad = |problem| Error::Override { name: o.name.clone(), text: o.text.clone(), problem };
        if o.name == ROTOR_SPEED {
            if !o.value.is_finite() || o.value < 0.0 {
                return Err(bad(OverrideProblem::BadRotorSpeed));
            }
            rpm = Some(o.value);
            continue;
        }
        if !o.value.is_finite() {
            return Err(bad(OverrideProblem::NonFinite));
        }
        let si = match (set.param_index(&o.name).map(|i| &set.params[i]), o.unit) {
            (Some(p), ValueUnit::Declared) => p.from_declared(o.value),
            (Some(p), ValueUnit::Si) if p.unit.is_none() => return Err(bad(OverrideProblem::UnitOnUnitless { line: p.line })),
            _ => o.value,
        };
        out.push((o.name.clone(), si));
    }
    Ok((out, rpm))
}

impl Problem {
    /// Load the problem: read the blade and the conditions, resolve the
    /// overrides, assemble the study (Eqs. 1, 2, 16–18), and gather the
    /// notices of loading.
    pub fn load(&self) -> Result<Loaded, Error> {
        let lb = load_blade(
            &self.blade,
            &ReadOptions { ignore: self.ignore.clone(), bmodes_compat: self.bmodes_compat, component: self.component },
        )?;
        let mut notices = lb.notices;
        let mut inputs = lb.inputs;
        let mut set = match (&self.conditions, &lb.root_conditions, &self.blade) {
            (Conditions::File(p), _, _) => {
                inputs.push(p.clone());
                load_conditions(p)?
            }
            (Conditions::Text { name, text }, _, _) => compile(name, text)?,
            (Conditions::Implied, Some(text), BladeSource::File(bp)) => {
                let name = format!("{} (root conditions)", bp.display());
                let summary = text.lines().next().unwrap_or("").trim_start_matches("# ").to_string();
                notices.push(Notice::ImpliedRoot { path: bp.clone(), summary });
                compile(&name, text)?
            }
            _ => return Err(Error::NoConditions),
        };
        let nonlinear = set.nonlinear();
        if self.linearize {
            for &i in &nonlinear {
                set.conditions[i].nonlinear = None;
            }
            if !nonlinear.is_empty() {
                notices.push(Notice::Linearized { set: set.name.clone(), count: nonlinear.len() });
            }
        } else if !self.solves_nonlinear {
            require_linear(&set)?;
        }
        let (overrides, rpm) = resolve_overrides(&set, &self.overrides)?;
        let mut blade = lb.blade;
        if let (Some(r), crate::model::ComponentKind::Tower) = (rpm, blade.kind) {
            if r != 0.0 {
                let o = self.overrides.iter().rev().find(|o| o.name == ROTOR_SPEED).expect("a rotor speed comes from an override");
                return Err(Error::Override { name: o.name.clone(), text: o.text.clone(), problem: OverrideProblem::TowerRotorSpeed });
            }
        }
        if let Some(r) = rpm {
            blade = blade.with_rpm(r);
        }
        if let Some(k) = self.coordinates {
            if !(1..=Coordinates::MAX_PER_SERIES).contains(&k) {
                return Err(RequestProblem::CoordinatesRange { given: k, max: Coordinates::MAX_PER_SERIES }.into());
            }
            blade = blade.with_coordinates(Coordinates { lag: k, flap: k, torsion: k, ..blade.coordinates });
        }
        if let (Some(r), false) = (&set.rotor, self.solves_rotor) {
            return Err(Error::RotorNotSolved { name: set.name.clone(), line: r.line });
        }
        let options = Options { method: self.method, ..Options::default() };
        let study = Study::new(blade, set.clone(), &overrides, options).map_err(|e| study_error(&set, e))?;
        let reading = notices.clone();
        notices.extend(study_notices(&study));
        let rotor = match &set.rotor {
            Some(_) => Some(crate::rotor::Rotor::from_study(study.clone()).map_err(|e| rotor_error(&set, e))?),
            None => None,
        };
        Ok(Loaded { study, notices, reading, inputs, blade_format: lb.format, rotor })
    }
}

/// The blade families that the rows of the rotor `set` declares name (a
/// field of that family, or its moment).
fn rotor_families(set: &ConstraintSet) -> Vec<crate::modal::Family> {
    use crate::constraints::{Member, QuantityKind};
    use crate::modal::Family;
    let Some(r) = &set.rotor else { return Vec::new() };
    let mut out = Vec::new();
    for (m, q, _) in r.rows.iter().flat_map(|row| &row.terms) {
        let f = match (m, q.kind) {
            (Member::Blade(_), QuantityKind::Field(f)) => Family::of_field(f),
            (Member::Blade(_), QuantityKind::MEta) => Family::Flap,
            (Member::Blade(_), QuantityKind::MZeta) => Family::Lag,
            (Member::Blade(_), QuantityKind::MX) => Family::Torsion,
            _ => continue,
        };
        if !out.contains(&f) {
            out.push(f);
        }
    }
    out
}

/// The notices of an assembled study, in the order they are shown: the
/// assembly's warnings (dropped rows, negative rates), the two-places
/// lints (at most [`LINTS_SHOWN`] of a kind, then a count), rotary
/// inertias at the free tip, and a free root last.
pub fn study_notices(study: &Study) -> Vec<Notice> {
    let set = &study.set;
    let mut out = Vec::new();
    let mut free = None;
    for w in study.warnings() {
        if let StudyWarning::FreeRoot(families) = &w {
            // On a rotor, a family that a rotor row names is held there.
            let held = rotor_families(set);
            let left: Vec<_> = families.iter().copied().filter(|f| !held.contains(f)).collect();
            free = (!left.is_empty()).then_some(StudyWarning::FreeRoot(left));
            continue;
        }
        out.push(Notice::Assembly { set: set.name.clone(), on_joint: w.on_joint(set), warning: w });
    }
    let mut shown = [0usize; 3];
    for lint in crate::constraints::lint::two_places(set, &study.params, &study.blade, study.system.omega) {
        let kind = match lint {
            crate::constraints::lint::Lint::NaturalOnly { .. } => 0,
            crate::constraints::lint::Lint::RatesDiffer { .. } | crate::constraints::lint::Lint::SignsDisagree { .. } => 1,
            crate::constraints::lint::Lint::LoadOnly { .. } => 2,
        };
        shown[kind] += 1;
        if shown[kind] <= LINTS_SHOWN {
            out.push(Notice::Lint { set: set.name.clone(), lint });
        }
    }
    for (kind, &n) in shown.iter().enumerate() {
        if n > LINTS_SHOWN {
            let level = if kind == 2 { Level::Note } else { Level::Warning };
            out.push(Notice::LintsMore { set: set.name.clone(), level, more: n - LINTS_SHOWN });
        }
    }
    for b in crate::constraints::lint::bare_angles(set, &study.params) {
        let name = set.params[b.param].name.clone();
        out.push(Notice::BareAngle { set: set.name.clone(), name, value: b.value, origin: b.origin });
    }
    for ci in study.slow_tip_inertias() {
        out.push(Notice::SlowTipInertia { set: set.name.clone(), origin: set.conditions[ci].origin.clone() });
    }
    if let Some(w) = free {
        out.push(Notice::Assembly { set: set.name.clone(), warning: w, on_joint: false });
    }
    out
}
