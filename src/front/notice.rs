//! Every warning and note a front end shows, as a typed value. Loading a
//! problem ([`crate::front::Problem::load`]) and answering a request
//! ([`crate::front::ModesRequest::run`]) return them in the order they are
//! to be shown; [`Notice::describe`] gives the one line each front end
//! prints, in its own terms ([`Dialect`]).

use crate::constraints::lint::{Lint, ALLOW_NATURAL_ONLY};
use crate::constraints::{Origin, Quantity, QuantityKind};
use crate::front::dialect::{Dialect, Opt};
use crate::front::response::{StepFor, BAND_FACTOR, MIN_STEPS_PER_PERIOD};
use crate::modal::SolveWarning;
use crate::model::io::ReadNote;
use crate::response::ResponseWarning;
use crate::study::StudyWarning;
use auxblade_grammar::diag::fmt_g;
use std::path::PathBuf;

/// How loud a notice is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// Something that may make a result wrong or misleading.
    Warning,
    /// A fact about what was done.
    Note,
}

impl Level {
    /// `warning` or `note`, as the command line prefixes a line.
    pub fn name(self) -> &'static str {
        match self {
            Level::Warning => "warning",
            Level::Note => "note",
        }
    }
}

/// How many lints of one kind are given before the rest are counted
/// ([`Notice::LintsMore`]): a generated file with thousands of load-only
/// springs would otherwise give as many notes.
pub const LINTS_SHOWN: usize = 5;

/// One warning or note.
#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// What a blade-file reader says of a file (a field dropped on request,
    /// a fact such as the torsion it invents for ElastoDyn).
    Reader { path: PathBuf, note: ReadNote },
    /// A field asked to be ignored that no refusal of the file names.
    IgnoreUnmatched { path: PathBuf, name: String },
    /// No conditions were given: the blade file's implied root conditions
    /// (BModes `hub_conn`) are used; `summary` is their first line.
    ImpliedRoot { path: PathBuf, summary: String },
    /// Nonlinear conditions or loads replaced by their linearization about
    /// the undeformed state.
    Linearized { set: String, count: usize },
    /// A warning of the assembly ([`StudyWarning`]); `on_joint` for a
    /// negative rate on a joint's jump.
    Assembly { set: String, warning: StudyWarning, on_joint: bool },
    /// A spring or damper that does not act in both its places (Eq. 29).
    Lint { set: String, lint: Lint },
    /// A parameter without a unit, more than a full turn, taken by a
    /// trigonometric function ([`crate::constraints::lint::bare_angles`]).
    BareAngle { set: String, name: String, value: f64, origin: Origin },
    /// Lints of one kind beyond the [`LINTS_SHOWN`] given.
    LintsMore { set: String, level: Level, more: usize },
    /// A rotary inertia at the free tip, where the basis carries no tip
    /// moment ([`crate::Study::slow_tip_inertias`]).
    SlowTipInertia { set: String, origin: Origin },
    /// A sweep of a set with joints at a coarse series, whose error
    /// estimates understate the error.
    JointsCoarse { set: String, per_series: usize },
    /// A sweep keeps only the lowest modes per point.
    DefaultCount { kept: usize, of: usize },
    /// How far a sweep's kept modes are resolved at its checked points
    /// ([`crate::front::SweepRequest::resolve`]); `resolved` when the worst
    /// estimate meets the tolerance asked (or [`crate::front::modes::DEFAULT_TOL`]).
    SweepAccuracy { set: String, accuracy: crate::front::sweep::SweepAccuracy, resolved: bool },
    /// A sweep's points where a listed blade mode is unstable (Re s > 0):
    /// `unstable` of `points`, and along a one-axis grid their ranges
    /// ([`crate::front::sweep::instability`]).
    Unstable { axis: String, unit: &'static str, unstable: usize, points: usize, ranges: Vec<crate::front::sweep::UnstableRange> },
    /// Automatic coordinates stopped at the cap before the listed modes met
    /// the tolerance; `last` is the finest (per series, worst estimate)
    /// with any estimate.
    AutoNotConverged { listed: usize, tol: f64, cap: usize, last: Option<(usize, f64)> },
    /// A warning of the eigen solve ([`crate::modal::Solution::warnings`]).
    Solve(SolveWarning),
    /// Artefact roots of damped natural conditions that are not listed
    /// (`s` of each).
    HiddenArtefacts { roots: Vec<[f64; 2]> },
    /// Modes reported unstable whose Re s is within their estimated error
    /// ([`crate::study::instability_unresolved`]): listed numbers (from 1),
    /// the first one's Re s and absolute error, and the series size.
    UnresolvedInstability { modes: Vec<usize>, first: (usize, f64, f64), per_series: usize },
    /// The finer solve of the error estimate failed: the modes stand, their
    /// estimate is missing.
    EstimateFailed(String),
    /// The time step chosen when none was given: `dt` (s), `steps` of it;
    /// `support` when a periodic rotor's coefficients set it.
    DefaultStep { dt: f64, steps: f64, support: bool },
    /// A time step given that whole steps do not reach the end: the run
    /// uses `dt` (s), `steps` of it.
    StepShortened { given: f64, dt: f64, steps: f64 },
    /// A time step (s) with fewer than
    /// [`crate::front::response::MIN_STEPS_PER_PERIOD`] steps per `period`
    /// (s) of a started mode or of the forcing.
    StepCoarse { dt: f64, period: f64, what: StepFor },
    /// A mode (at `mode` rad/s) within [`crate::front::response::BAND_FACTOR`]
    /// of the highest forcing frequency asked is not resolved to `tol` at
    /// `per_series` (its `estimate`, None: no partner in the finer solve);
    /// `capped` when automatic coordinates stopped at the cap.
    BandUnresolved { set: String, omega_max: f64, mode: f64, estimate: Option<f64>, tol: f64, per_series: usize, capped: bool },
    /// The response changes by up to `change` (relative, away from
    /// resonances) against a finer basis, more than `tol`, at
    /// `per_series`; `capped` at the cap of automatic coordinates.
    ResponseUnresolved { set: String, change: f64, tol: f64, per_series: usize, capped: bool },
    /// No load or right-hand side depends on t or omega.
    ConstantForcing { set: String },
    /// A warning or note of a response ([`ResponseWarning`]).
    Response { set: String, warning: ResponseWarning },
    /// ElastoDyn's shapes are computed on the blade of Jonkman's recipe
    /// ([`mod@crate::elastodyn::recipe`]) at `rpm`; `dropped` is what it took
    /// out.
    ElastoDynRecipe { rpm: f64, dropped: crate::elastodyn::Dropped, tower: bool },
    /// The blade has section offsets, which ElastoDyn's blade cannot carry.
    ElastoDynOffsets { dropped: crate::elastodyn::Dropped },
    /// On the blade as given (twisted), the mode an ElastoDyn shape stands
    /// for is only `share` of its family: the twist (up to `twist`, rad)
    /// couples flap and lag more than ElastoDyn's separate shapes carry.
    ElastoDynTwistCoupling { shape: &'static str, share: f64, twist: f64 },
    /// An ElastoDyn shape fitted to a mode whose family holds only `share`
    /// of its kinetic energy (listed mode number `mode`).
    ElastoDynMixed { shape: &'static str, mode: usize, share: f64 },
}

impl Notice {
    /// The notice's level.
    pub fn level(&self) -> Level {
        match self {
            Notice::Reader { note, .. } => {
                if note.is_warning() {
                    Level::Warning
                } else {
                    Level::Note
                }
            }
            Notice::LintsMore { level, .. } => *level,
            Notice::Response { set, warning } => {
                if warning.describe(set).0 == "note" {
                    Level::Note
                } else {
                    Level::Warning
                }
            }
            Notice::Lint { lint: Lint::LoadOnly { .. }, .. } => Level::Note,
            Notice::Solve(SolveWarning::Floquet { converged: true, .. }) => Level::Note,
            Notice::SweepAccuracy { resolved, .. } => {
                if *resolved {
                    Level::Note
                } else {
                    Level::Warning
                }
            }
            Notice::ImpliedRoot { .. }
            | Notice::Linearized { .. }
            | Notice::JointsCoarse { .. }
            | Notice::DefaultCount { .. }
            | Notice::ElastoDynRecipe { .. }
            | Notice::HiddenArtefacts { .. }
            | Notice::DefaultStep { .. }
            | Notice::StepShortened { .. }
            | Notice::ConstantForcing { .. } => Level::Note,
            _ => Level::Warning,
        }
    }

    /// The notice as one line (without its level), located where it has a
    /// place (`FILE:LINE:COL: …`), hints in the terms of `d`.
    pub fn describe(&self, d: &dyn Dialect) -> String {
        match self {
            Notice::Reader { path, note } => format!("{}: {note}", path.display()),
            Notice::IgnoreUnmatched { path, name } => format!(
                "{}: `{}` matched no refused field of this file (the names are those the refusals give, e.g. `precone`, `ixy_tip`, `FlStTunr`)",
                path.display(),
                d.option(Opt::Ignore, Some(name))
            ),
            Notice::ImpliedRoot { path, summary } => {
                format!("no {}: using the root conditions {} implies ({summary})", d.option(Opt::Aux, None), path.display())
            }
            Notice::Linearized { set, count } => format!(
                "{set}: {count} nonlinear condition(s) or load(s) replaced by their linearization about the undeformed state ({})",
                d.option(Opt::Linearize, None)
            ),
            Notice::Assembly { set, warning, on_joint } => warning.describe_named(set, *on_joint),
            Notice::BareAngle { set, name, value, origin } => format!(
                "{set}:{}:{}: `{}`: `{name}` = {} has no unit and is the argument of a trigonometric function, so it is read as {} rad ({}°); declare it `param {name} = {} deg` if degrees are meant",
                origin.line,
                origin.col,
                origin.text,
                fmt_g(*value),
                fmt_g(*value),
                fmt_g(value.to_degrees()),
                fmt_g(*value)
            ),
            Notice::Lint { set, lint } => lint_text(set, lint),
            Notice::LintsMore { set, more, .. } => format!("{set}: … and {more} more like the {LINTS_SHOWN} above"),
            Notice::SlowTipInertia { set, origin: o } => format!(
                "{set}:{}:{}: `{}` puts a rotary inertia at the free tip, where the basis carries no tip moment (zero curvature of v and w, zero twist rate of phi there): the modes it moves converge only as ~1/N (a flap-slope inertia is 2 % off, a tip disk 0.6 %, at 30 coordinates per series) and their error estimate is several times too small; give it as the blade file's [tip_mass] (pitch_inertia, flap_inertia, lag_inertia), whose basis gets tip functions (docs/blade.md, \"Point masses in rotation\"), or compare {}",
                o.line,
                o.col,
                o.text,
                d.option(Opt::Coordinates, Some("60"))
            ),
            Notice::JointsCoarse { set, per_series } => format!(
                "{set}: joints converge slowly at {per_series} coordinates per series (up to 6 % off the FE reference at 5 in rotation, within 0.5 % at 10; docs/joints.md), \
                 and their error estimates understate it: give {} or more",
                d.option(Opt::Coordinates, Some("10"))
            ),
            Notice::ElastoDynRecipe { tower: true, .. } => {
                "the tower's shapes are those of the tower carrying its top body as given (the rotor-nacelle assembly ElastoDyn puts on the tower top), without its axial motion or structural damping".to_string()
            }
            Notice::ElastoDynRecipe { rpm, dropped, tower: false } => format!(
                "the shapes are computed as ElastoDyn expects them (Jonkman's recipe, OpenFAST issue 631), at {} rpm: no structural twist (ElastoDyn twists the shapes itself by StrcTwst{}), no section offsets, no precone{}, and the tip body as a point mass",
                fmt_g(*rpm),
                if dropped.structural_twist > 0.0 { format!("; this blade's is up to {:.3} deg", dropped.structural_twist.to_degrees()) } else { String::new() },
                if dropped.precone != 0.0 { format!(" (this blade's {:.3} deg: ElastoDyn cones the blade itself)", dropped.precone.to_degrees()) } else { String::new() },
            ),
            Notice::ElastoDynOffsets { dropped } => format!(
                "this blade has section offsets (cg up to {} m, tension centre off the shear centre up to {} m), which ElastoDyn's blade has not: the shapes are fitted without them, and ElastoDyn's frequencies will differ from this blade's (compare with `modes`)",
                fmt_g(dropped.cg_offset),
                fmt_g(dropped.tension_centre_offset)
            ),
            Notice::ElastoDynTwistCoupling { shape, share, twist } => format!(
                "{shape}: on the blade as given, with its twist (up to {:.3} deg), that mode is only {:.1} % of its family: the twist couples flap and lag more than ElastoDyn's separate flap and edge shapes carry",
                twist.to_degrees(),
                100.0 * share
            ),
            Notice::ElastoDynMixed { shape, mode, share } => format!(
                "{shape}: mode {mode} is only {:.1} % of its family; the polynomial stands for that part of it alone",
                100.0 * share
            ),
            Notice::DefaultCount { kept, of } => {
                format!("keeping the lowest {kept} of {of} modes per point ({} for more or fewer)", d.option(Opt::Count, Some("N")))
            }
            Notice::Unstable { axis, unit, unstable, points, ranges } => {
                let v = |x: f64| if unit.is_empty() { fmt_g(x) } else { format!("{} {unit}", fmt_g(x)) };
                let spans: Vec<String> = ranges
                    .iter()
                    .map(|r| {
                        let span = if r.first == r.last { format!("at {}", v(r.first)) } else { format!("from {} to {}", v(r.first), v(r.last)) };
                        let bounds = match (r.below, r.above) {
                            (Some(b), Some(a)) => format!(" (stable at {} and {})", v(b), v(a)),
                            (Some(b), None) => format!(" (stable at {}; unstable to the grid's end)", v(b)),
                            (None, Some(a)) => format!(" (unstable from the grid's start; stable at {})", v(a)),
                            (None, None) => " (over the whole grid)".to_string(),
                        };
                        format!("{axis} {span}{bounds}")
                    })
                    .collect();
                let at = if spans.is_empty() { String::new() } else { format!(": {}", spans.join("; ")) };
                format!("unstable (a listed mode with Re s > 0) at {unstable} of {points} points{at}")
            }
            Notice::SweepAccuracy { set, accuracy: a, resolved } => {
                let cap = crate::model::blade::Coordinates::MAX_PER_SERIES;
                let which = a.mode.map_or_else(String::new, |(k, f)| format!("mode {k} ({f:.4} Hz) "));
                let worst = match a.worst {
                    Some(w) => format!("worst error estimate {w:.1e}, {which}at {}", a.at),
                    None if a.capped => format!("no error estimate: there is no finer solve at the cap of {cap} per series"),
                    None => format!("{which}at {} has no error estimate (no partner in the finer solve)", a.at),
                };
                let tol = a.tol.unwrap_or(crate::front::modes::DEFAULT_TOL);
                let verdict = match (resolved, a.tol.is_some(), a.capped) {
                    (true, true, _) => format!("within {} as asked", fmt_g(tol)),
                    (true, false, _) => format!("within {}", fmt_g(tol)),
                    (false, _, true) => "the series are at the cap".to_string(),
                    (false, true, false) => format!("not within {}", fmt_g(tol)),
                    (false, false, false) => format!(
                        "above {}: give {} to grow the series until the estimate is below it",
                        fmt_g(tol),
                        d.option(Opt::Coordinates, Some("auto"))
                    ),
                };
                let points = if a.points == 1 { "1 point".to_string() } else { format!("{} points", a.points) };
                format!(
                    "{set}: the kept modes at {} coordinates per series, checked at the grid's corners and centre ({points}): {worst}; {verdict}",
                    a.per_series
                )
            }
            Notice::AutoNotConverged { listed, tol, cap, last } => {
                let at = match last {
                    Some((n, w)) if w.is_finite() => format!("; the worst error estimate was {w:.1e} at {n} per series"),
                    _ => "; some listed modes had no partner in the finer solve (their count or order changed)".to_string(),
                };
                format!(
                    "{}: the first {listed} modes did not reach {} by the cap of {cap} coordinates per series{at}",
                    d.option(Opt::Coordinates, Some("auto")),
                    d.option(Opt::Tol, Some(&format!("{tol:e}")))
                )
            }
            Notice::Solve(w) => w.to_string(),
            Notice::HiddenArtefacts { roots } => {
                let roots: Vec<String> = roots
                    .iter()
                    .map(|s| if s[1] == 0.0 { format!("{:.4}", s[0]) } else { format!("{:.4} ± {:.4}i", s[0], s[1].abs()) })
                    .collect();
                format!(
                    "{} root(s) that the damped natural conditions add to Eq. (28) are not blade modes and are not listed ({}); {} lists them (docs/verification.md)",
                    roots.len(),
                    roots.join(", "),
                    d.option(Opt::ShowArtefacts, None)
                )
            }
            Notice::UnresolvedInstability { modes, first: (k, re, err), per_series } => format!(
                "mode(s) {} are reported unstable, but Re s is within the estimated discretisation error (mode {k}: Re s = {re:.2e}, error ≈ {err:.2e}): \
                 the sign of their damping, and so the instability, is not resolved at {per_series} coordinates per series; \
                 solve with more ({}, or {} {})",
                modes.iter().map(ToString::to_string).collect::<Vec<_>>().join(", "),
                d.option(Opt::Coordinates, Some("N")),
                d.option(Opt::Coordinates, Some("auto")),
                d.option(Opt::Tol, Some("T"))
            ),
            Notice::EstimateFailed(why) => format!("no error estimate: the solve with more coordinates failed: {why}"),
            Notice::StepShortened { given, dt, steps } => format!(
                "time step {} s shortened to {} s, so that {steps} whole step{} reach {}",
                num(*given),
                num(*dt),
                if *steps == 1.0 { "" } else { "s" },
                d.option(Opt::TEnd, None)
            ),
            Notice::StepCoarse { dt, period, what } => {
                let of = match what {
                    StepFor::Mode { k } => format!("mode {k}, which the run starts from"),
                    StepFor::Forcing { omega } => format!("the forcing at omega = {} rad/s", fmt_g(*omega)),
                    StepFor::Support { omega } => {
                        format!("the anisotropic support's terms, periodic over half a revolution at {} rad/s", fmt_g(*omega))
                    }
                };
                let ratio = if dt < period {
                    format!("{:.1} steps per period", period / dt)
                } else {
                    format!("{:.1} periods", dt / period)
                };
                // Two significant digits, rounded down: 20 steps or more.
                let suggest = {
                    let x = period / 20.0;
                    let scale = 10f64.powi(x.log10().floor() as i32 - 1);
                    fmt_g((x / scale).floor() * scale)
                };
                format!(
                    "time step {} s is {ratio} of {of} (period {} s): fewer than {} steps per period do not resolve it (the motion is damped and shifted, and may flip sign each step); give {} or shorter",
                    num(*dt),
                    fmt_g(*period),
                    MIN_STEPS_PER_PERIOD,
                    d.option(Opt::Dt, Some(&suggest))
                )
            }
            Notice::BandUnresolved { set, omega_max, mode, estimate, tol, per_series, capped } => {
                let est = estimate.map_or_else(|| "a finer basis has it, this one does not".to_string(), |e| format!("estimated error {e:.1e}"));
                let fix = grow_hint(*capped, d);
                format!(
                    "{set}: the response reaches {} rad/s, but the mode at {} rad/s, within {BAND_FACTOR}× of it, is not resolved to {} at {per_series} coordinates per series ({est}), so amplitudes near and above it are not to be trusted; {fix}",
                    fmt_g(*omega_max),
                    fmt_g(*mode),
                    fmt_g(*tol)
                )
            }
            Notice::ResponseUnresolved { set, change, tol, per_series, capped } => {
                let fix = grow_hint(*capped, d);
                format!(
                    "{set}: the response at {per_series} coordinates per series has an estimated error of up to {change:.1e} (relative, away from resonances, from two finer bases), more than {}: it is not resolved; {fix}",
                    fmt_g(*tol)
                )
            }
            Notice::DefaultStep { dt, steps, support } => format!(
                "time step {} s ({steps} steps; about 1/50 of the shortest period of {}, shortened so that whole steps reach {})",
                num(*dt),
                if *support { "the anisotropic support's terms (half a revolution)" } else { "the lowest six modes" },
                d.option(Opt::TEnd, None)
            ),
            Notice::ConstantForcing { set } => format!(
                "{set}: no load or right-hand side depends on t or omega: the response at ω > 0 is zero (write e.g. `load on w = F0*cos(omega*t)`)"
            ),
            Notice::Response { set, warning } => warning.describe(set).1,
        }
    }
}

/// The shortest decimal that reads back as `v` (ryu), as every output
/// file writes numbers.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        return if v.is_sign_negative() { "-0.0" } else { "0.0" }.into();
    }
    if v.is_finite() {
        return ryu::Buffer::new().format_finite(v).to_string();
    }
    if v.is_nan() {
        "NaN"
    } else if v > 0.0 {
        "inf"
    } else {
        "-inf"
    }
    .into()
}

/// What to do about an unresolved response: grow the series (`auto`), or
/// nothing more at the cap.
fn grow_hint(capped: bool, d: &dyn Dialect) -> String {
    if capped {
        format!("even at the cap of {} per series", crate::model::blade::Coordinates::MAX_PER_SERIES)
    } else {
        format!("give {} to grow the series until it is", d.option(Opt::Coordinates, Some("auto")))
    }
}

/// One line for a [`Lint`].
fn lint_text(name: &str, l: &Lint) -> String {
    let what = |q: &Quantity| if q.t_order == 1 { "damper" } else { "spring" };
    match l {
        Lint::NaturalOnly { constraint: o, quantity: q, rate, station } => {
            let kind = what(q);
            let q0 = Quantity { t_order: 0, ..*q };
            format!(
                "{name}:{}:{}: `{}` holds a {kind} term on {q0} (rate {}) but no `{kind} … on {q0}` acts at x = {}: a {kind} only in its natural condition gives wrong physics (Table 1: 93 rad/s instead of 114.8) that drifts as coordinates are added; add `{kind} RATE on {q0}` at that station, or end the line with `# {ALLOW_NATURAL_ONLY}` where this is intended",
                o.line,
                o.col,
                o.text,
                fmt_g(*rate),
                fmt_g(*station)
            )
        }
        Lint::RatesDiffer { constraint, load, quantity: q, in_constraint, in_load } => {
            let kind = what(q);
            format!(
                "{name}:{}:{}: `{}` holds a {kind} rate {} on {q}, but `{}` ({name}:{}:{}) has rate {}: a {kind} must act with the same rate in both places",
                constraint.line,
                constraint.col,
                constraint.text,
                fmt_g(*in_constraint),
                load.text,
                load.line,
                load.col,
                fmt_g(*in_load)
            )
        }
        Lint::SignsDisagree { constraint, load, quantity: q, resultant, station, expected } => {
            let definition = match resultant {
                QuantityKind::MX => "M_x = GJ·phi′",
                QuantityKind::MZeta => "M_zeta = EI_lag·v″",
                _ => "M_eta = −EI_flap·w″",
            };
            format!(
                "{name}:{}:{}: `{}`: the sign of {q} disagrees with `{}` ({name}:{}:{}): with the right-hand resultants ({definition}) a {} at x = {} resists only as `{expected}` (Eq. 29); with this sign it pushes, and the frequencies are wrong",
                constraint.line,
                constraint.col,
                constraint.text,
                load.text,
                load.line,
                load.col,
                what(q),
                fmt_g(*station)
            )
        }
        Lint::LoadOnly { load: o, quantity: q, station } => {
            let kind = what(q);
            format!(
                "{name}:{}:{}: `{}` acts only as a load (no natural condition holds {q} at x = {}): it converges, but more slowly than with its natural condition beside it (Table 1's form, e.g. `M_x - k*phi = 0` for a {kind} on phi)",
                o.line,
                o.col,
                o.text,
                fmt_g(*station)
            )
        }
    }
}
