//! The one error of the front-end layer: every way a problem description
//! or a request can fail, with [`From`] over the stages' own errors
//! (diffsol's pattern). Messages name no front-end option: [`Error::help`]
//! gives the hint in a front end's own terms ([`Dialect`]), and
//! [`Error::origin`] the place in a file, where there is one.

use crate::constraints::Origin;
use crate::front::dialect::{Dialect, Entry, Opt};
use crate::front::response::ResponseProblem;
use crate::front::sweep::SweepProblem;
use crate::model::blade::BladeError;
use crate::study::StudyError;
use crate::sweep::{MAX_AXES, MAX_POINTS};
use std::path::PathBuf;

/// A place in a file: 1-based line and column (0 when there is none).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub line: usize,
    pub col: usize,
}

/// What is wrong with a parameter override.
#[derive(Debug, Clone, PartialEq)]
pub enum OverrideProblem {
    /// A unit is written on a parameter declared without one (at `line`).
    UnitOnUnitless { line: usize },
    /// The rotor speed is negative or not finite.
    BadRotorSpeed,
    /// A rotor speed other than 0 on a tower, which does not rotate.
    TowerRotorSpeed,
    /// The value is not finite.
    NonFinite,
}

/// What is wrong with a request, before anything is solved.
#[derive(Debug, Clone, PartialEq)]
pub enum RequestProblem {
    /// Automatic coordinates need the count of modes to converge.
    AutoNeedsCount,
    /// A tolerance without automatic coordinates.
    TolWithoutAuto,
    /// Coordinates per series outside 1 to the cap.
    CoordinatesRange { given: usize, max: usize },
    /// A listed mode that does not exist (1-based).
    NoSuchMode { given: usize, listed: usize },
    /// An ElastoDyn shape whose mode is not among the listed modes: `shape`
    /// needs mode `nth` (1-based) of `family`, and the `listed` modes hold
    /// `found` of that family.
    ElastoDynModeMissing { shape: &'static str, family: crate::modal::Family, nth: usize, found: usize, listed: usize },
    /// An ElastoDyn shape that has no polynomial.
    ElastoDynFit { shape: &'static str, error: crate::elastodyn::FitError },
}

/// Why a problem could not be loaded or a request answered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("cannot read `{}`: {message}", path.display())]
    Read { path: PathBuf, message: String },
    /// A blade file is malformed or holds what is not modelled.
    #[error("{}: {}", path.display(), error.message)]
    Blade { path: PathBuf, error: Box<BladeError> },
    /// The conditions do not compile; `diagnostics` are located in `text`.
    #[error("{name}: {} error(s) in the conditions", diagnostics.0.len())]
    Conditions { name: String, text: String, diagnostics: auxblade_grammar::Diagnostics },
    /// Conditions given as text to a library built without its `text`
    /// feature (the parser).
    #[error("{name}: conditions as text need auxblade's `text` feature (the parser); sets built by `constraint!` need none")]
    NoParser { name: String },
    /// No conditions were given and the blade implies none.
    #[error("no conditions: the blade file implies no root conditions (examples/constraints/cantilever.aux holds a cantilever root)")]
    NoConditions,
    /// A condition or load is nonlinear in field quantities where a linear
    /// system is solved; `count` of them in all.
    #[error("{name}:{}:{}: `{}` is nonlinear in field quantities, and this command solves a linear system", origin.line, origin.col, origin.text.trim())]
    Nonlinear { name: String, origin: Origin, count: usize },
    /// A parameter override that cannot be used; `text` is the override as
    /// the user wrote it (`d3=45deg`).
    #[error("`{text}`: {}", override_message(name, problem))]
    Override { name: String, text: String, problem: OverrideProblem },
    /// The study could not be built or solved; `name` and `text` are the
    /// conditions', `dependent` the origins of dependent rows, `at` the
    /// sweep point it happened at (`point 3 (d3 = 90 deg, k = 1e4)`).
    #[error("{name}: {}{error}", at.as_ref().map_or(String::new(), |a| format!("{a}: ")))]
    Study { name: String, text: String, error: Box<StudyError>, dependent: Vec<Origin>, at: Option<String> },
    /// A request that cannot be answered as given.
    #[error("{}", request_message(problem))]
    Request { problem: RequestProblem },
    /// A sweep that cannot be set up as asked.
    #[error("{}", sweep_message(problem, &NAMES))]
    Sweep { problem: SweepProblem },
    /// A time, frequency or periodic response that cannot be run as asked.
    #[error("{}", response_message(problem, &NAMES))]
    Response { problem: ResponseProblem },
    /// A probe that cannot be read; `text` is the probe as written.
    #[error("{error}")]
    Probe { text: String, error: crate::response::ProbeError },
    /// A rotor that cannot be built or solved; `origin` is the rotor row or
    /// declaration of `name` (text `text`) it is about, when one.
    /// `at` is the sweep point it happened at.
    #[error("{name}:{}{}{error}", origin.as_ref().map_or(String::new(), |o| format!("{}:{}: ", o.line, o.col)), at.as_ref().map_or(String::new(), |a| format!("{a}: ")))]
    Rotor { name: String, text: String, error: Box<crate::rotor::RotorError>, origin: Option<Box<Origin>>, at: Option<String> },
    /// The conditions declare a rotor (on `line`) and the request solves
    /// one blade.
    #[error("{name}:{line}: the conditions declare a rotor; a rotor is solved for its modes, swept, simulated and checked, not yet by this request")]
    RotorNotSolved { name: String, line: usize },
    /// An ElastoDyn file's mode-shape lines that cannot be read or patched.
    #[error("{}{}: {}", path.display(), if error.line > 0 { format!(":{}", error.line) } else { String::new() }, error.message)]
    Deck { path: PathBuf, error: crate::elastodyn::DeckError },
}

fn response_message(p: &ResponseProblem, d: &dyn Dialect) -> String {
    use crate::response::{HarmonicError, ResponseError};
    match p {
        ResponseProblem::NeedsOmega { set } => {
            format!("{set}: a load uses the forcing frequency `omega`: give it with {} (rad/s)", d.option(Opt::Omega, Some("W")))
        }
        ResponseProblem::NoSuchStartMode { given, listed } => format!(
            "{}: there are {listed} modes, numbered 1 to {listed} as `modes` lists them",
            d.option(Opt::Initial, Some(&format!("mode={given}")))
        ),
        ResponseProblem::BadOmega => "forcing frequencies must be finite and ≥ 0 rad/s".into(),
        ResponseProblem::AutoWithState => format!(
            "{} cannot start from a given state: q(0) is in the coordinates of one basis; give {}",
            d.option(Opt::Coordinates, Some("auto")),
            d.option(Opt::Coordinates, Some("N"))
        ),
        ResponseProblem::ProbeTwice { text } => format!("{} is given twice", d.option(Opt::Probe, Some(text))),
        ResponseProblem::UndampedNonlinear { set } => format!(
            "{set}: {} is refused with conditions nonlinear in field quantities: without numerical dissipation Newton's iteration fails (the natural conditions' multipliers ripple with period 2h, and no step converges on the hydraulic-damper example); give {} or less",
            d.option(Opt::RhoInf, Some("1")),
            d.option(Opt::RhoInf, Some("0.9"))
        ),
        ResponseProblem::NoRotorSpeed => format!(
            "{}: the rotor speed is 0, so the loads have no period in Ωt (set rotor_speed_rpm, or use {})",
            d.option(Opt::Harmonics, None),
            d.option(Opt::Omega, None)
        ),
        ResponseProblem::Solve { set, error } => match error {
            ResponseError::TooManySteps { steps } => format!(
                "{set}: {steps:.2e} steps ({} / {}): at most 1e8 are taken; shorten the run or lengthen the step",
                d.option(Opt::TEnd, None),
                d.option(Opt::Dt, None)
            ),
            ResponseError::TooMuchHistory { kept, width, max } => format!(
                "{set}: keeping {kept} steps of {width} values each would hold {:.1e} numbers (at most {max:.0e}): keep every N-th step ({}) or shorten the run",
                *kept as f64 * *width as f64,
                d.option(Opt::Every, None)
            ),
            ResponseError::Harmonic(HarmonicError::NotHarmonic { omega, residual }) => format!(
                "{set}: the loads or right-hand sides are not a single harmonic at ω = {omega} rad/s ({residual:.1e} of their size is at other frequencies): a frequency response needs loads in cos(omega*t) and sin(omega*t) only; use {} for loads periodic in Omega*t, or {}",
                d.option(Opt::Harmonics, None),
                d.entry(Entry::Simulate)
            ),
            e => format!("{set}: {e}"),
        },
    }
}

/// The option names of [`Error`]'s `Display`, for messages read without a
/// front end (logs, `?` in a program): the option's own name, bare.
struct Names;

const NAMES: Names = Names;

impl Dialect for Names {
    fn option(&self, o: Opt, value: Option<&str>) -> String {
        let name = format!("{o:?}").to_lowercase();
        match value {
            Some(v) => format!("{name} {v}"),
            None => name,
        }
    }

    fn entry(&self, e: Entry) -> String {
        format!("{e:?}").to_lowercase()
    }
}

fn sweep_message(p: &SweepProblem, d: &dyn Dialect) -> String {
    match p {
        SweepProblem::AxesCount { given: 0 } => format!("a sweep needs at least one {} axis", d.option(Opt::Vary, None)),
        SweepProblem::AxesCount { given } => format!("at most {MAX_AXES} {} axes, got {given}", d.option(Opt::Vary, None)),
        SweepProblem::AxisTwice { name } => format!("{} given twice", d.option(Opt::Vary, Some(name))),
        SweepProblem::SetAndVaried { name, set, vary } => {
            format!("{} and {} both give `{name}`: drop one", d.option(Opt::Set, Some(set)), d.option(Opt::Vary, Some(vary)))
        }
        SweepProblem::Axis { text, error } => format!("{}: {error}", d.option(Opt::Vary, Some(text))),
        SweepProblem::Shard { index, count, error } => format!("{}: {error}", d.option(Opt::Shard, Some(&format!("{index}/{count}")))),
        SweepProblem::TowerRotorSpeed => "the beam is a tower, which does not rotate: `rotor_speed_rpm` cannot be varied on it".into(),
        SweepProblem::TooManyPoints { points } => format!(
            "the grid has {points} points, more than the {MAX_POINTS} one run takes: split it (a coarser grid, or several runs over parts of an axis)"
        ),
    }
}

fn override_message(name: &str, p: &OverrideProblem) -> String {
    match p {
        OverrideProblem::UnitOnUnitless { line } => format!("`{name}` is declared without a unit (line {line}), so its values take none"),
        OverrideProblem::BadRotorSpeed => "the rotor speed must be a finite value ≥ 0 rpm".into(),
        OverrideProblem::TowerRotorSpeed => "the beam is a tower, which does not rotate: its rotor speed is 0 rpm".into(),
        OverrideProblem::NonFinite => "values must be finite".into(),
    }
}

fn request_message(p: &RequestProblem) -> String {
    match p {
        RequestProblem::AutoNeedsCount => {
            "automatic coordinates need the count of modes to converge: the top modes of a series never do".into()
        }
        RequestProblem::TolWithoutAuto => "a tolerance is the target of automatic coordinates".into(),
        RequestProblem::CoordinatesRange { given, max } => format!("{given} coordinates per series: from 1 to {max}"),
        RequestProblem::NoSuchMode { given, listed } => format!("mode {given}: there are {listed} modes (1..={listed})"),
        RequestProblem::ElastoDynModeMissing { shape, family, nth, found, listed } => format!(
            "{shape} is fitted to {family} mode {nth}, and the lowest {listed} modes hold {found} {family} mode(s)",
            family = family.name()
        ),
        RequestProblem::ElastoDynFit { shape, error } => format!("{shape}: {error}"),
    }
}

impl Error {
    /// Where in a file the error is, when it has a place.
    pub fn origin(&self) -> Option<Location> {
        match self {
            Error::Blade { path, error } if error.line > 0 => Some(Location {
                file: error.file.as_deref().unwrap_or(path).display().to_string(),
                line: error.line as usize,
                col: error.col as usize,
            }),
            Error::Nonlinear { name, origin, .. } => Some(Location { file: name.clone(), line: origin.line, col: origin.col }),
            Error::Rotor { name, origin: Some(o), .. } => Some(Location { file: name.clone(), line: o.line, col: o.col }),
            Error::RotorNotSolved { name, line } => Some(Location { file: name.clone(), line: *line, col: 1 }),
            Error::Deck { path, error } if error.line > 0 => Some(Location { file: path.display().to_string(), line: error.line, col: 1 }),
            Error::Study { name, error, .. } => match &**error {
                StudyError::Assemble(a) => a.origin().map(|o| Location { file: name.clone(), line: o.line, col: o.col }),
                _ => None,
            },
            // A probe is one line of text: its column is the byte's, from 1.
            Error::Probe { text, error: crate::response::ProbeError::Syntax { diagnostics, .. } } => diagnostics
                .0
                .first()
                .map(|d| Location { file: text.clone(), line: 1, col: text[..d.span.start.min(text.len())].chars().count() + 1 }),
            _ => None,
        }
    }

    /// The message with the hint in the terms of `d`, as one text (no
    /// level prefix): what a front end without located rendering shows.
    pub fn describe(&self, d: &dyn Dialect) -> String {
        let head = match self {
            Error::NoConditions => format!(
                "{} is required: the blade file implies no root conditions (examples/constraints/cantilever.aux holds a cantilever root)",
                d.option(Opt::Aux, Some("FILE"))
            ),
            Error::Override { name, text, problem } => {
                let head = format!("`{}`: {}", d.option(Opt::Set, Some(text)), override_message(name, problem));
                match problem {
                    OverrideProblem::UnitOnUnitless { .. } => {
                        let value = text.split_once('=').map_or("", |(_, v)| v);
                        let bare = value.trim().trim_end_matches("deg").trim_end_matches("rad").trim();
                        format!("{head}: write `{}`", d.option(Opt::Set, Some(&format!("{name}={bare}"))))
                    }
                    _ => head,
                }
            }
            Error::Request { problem } => match problem {
                RequestProblem::AutoNeedsCount => format!(
                    "{} needs {}, the modes to converge: the top modes of a series never do",
                    d.option(Opt::Coordinates, Some("auto")),
                    d.option(Opt::Count, Some("N"))
                ),
                RequestProblem::TolWithoutAuto => {
                    format!(
                        "{} is the target of {}; give it with that, or drop it",
                        d.option(Opt::Tol, None),
                        d.option(Opt::Coordinates, Some("auto"))
                    )
                }
                RequestProblem::NoSuchMode { given, listed } => {
                    format!("{}: there are {listed} modes (1..={listed})", d.option(Opt::Mode, Some(&given.to_string())))
                }
                p => request_message(p),
            },
            Error::Sweep { problem } => sweep_message(problem, d),
            Error::Response { problem } => response_message(problem, d),
            e => e.to_string(),
        };
        match self.help(d) {
            Some(h) => format!("{head}\nhelp: {h}"),
            None => head,
        }
    }

    /// A hint, in the terms of `d`.
    pub fn help(&self, d: &dyn Dialect) -> Option<String> {
        match self {
            Error::Nonlinear { count, .. } => Some(format!(
                "give {} to use its linearization about the undeformed state (Q = 0), or run {}, which solves it as written{}",
                d.option(Opt::Linearize, None),
                d.entry(Entry::Simulate),
                if *count > 1 { format!(" ({count} nonlinear statements in all)") } else { String::new() }
            )),
            Error::Blade { error, .. } => crate::front::problem::blade_hint(error, d),
            _ => None,
        }
    }
}

impl From<RequestProblem> for Error {
    fn from(problem: RequestProblem) -> Error {
        Error::Request { problem }
    }
}
