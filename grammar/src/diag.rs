//! Diagnostics: what went wrong, where, and what to do about it.
//!
//! The grammar crate only describes problems (message, primary span, label,
//! hint); rendering with underlined source is the front end's job (the runtime
//! uses miette, the macro emits `compile_error!` at the span).

use crate::span::{LineIndex, Span};
use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warning,
}

/// Stable identifiers for every kind of diagnostic of the condition
/// language, `aux::…` (used in tests and docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Code {
    Syntax,
    NestingLimit,
    UnknownName,
    DuplicateParam,
    ReservedName,
    PrimesOnNonField,
    DerivativeOrder,
    NonLinear,
    DdotInConstraint,
    TimeDerivativeOrder,
    NoFieldQuantity,
    StatementOutsideBlock,
    BadStation,
    BadLoadTarget,
    BadCall,
    BadParamDefault,
    NonFinite,
    /// A malformed joint (`flap hinge`, `pitch joint`, `release Q`).
    BadJoint,
    /// A quantity that jumps at a joint, written without a side.
    AmbiguousAtJoint,
    /// A coefficient of a field quantity, a rate or a station that depends
    /// on `t` or `omega` (time enters only as a load or a right-hand side).
    TimeCoefficient,
    /// A statement an `along span:` block cannot hold, or a malformed one.
    AlongSpan,
    /// A malformed probe (`Q@x=X`).
    BadProbe,
    /// `u` on a beam that has no axial field.
    NoAxialField,
    /// A malformed rotor declaration, hub coordinate or blade index, or a
    /// rotor statement where no rotor is declared.
    Rotor,
}

impl Code {
    pub fn as_str(self) -> &'static str {
        match self {
            Code::Syntax => "aux::syntax",
            Code::NestingLimit => "aux::nesting_limit",
            Code::UnknownName => "aux::unknown_name",
            Code::DuplicateParam => "aux::duplicate_param",
            Code::ReservedName => "aux::reserved_name",
            Code::PrimesOnNonField => "aux::primes",
            Code::DerivativeOrder => "aux::derivative_order",
            Code::NonLinear => "aux::nonlinear",
            Code::DdotInConstraint => "aux::ddot_in_constraint",
            Code::TimeDerivativeOrder => "aux::time_derivative_order",
            Code::NoFieldQuantity => "aux::no_field_quantity",
            Code::StatementOutsideBlock => "aux::outside_block",
            Code::BadStation => "aux::station",
            Code::BadLoadTarget => "aux::load_target",
            Code::BadCall => "aux::call",
            Code::BadParamDefault => "aux::param_default",
            Code::NonFinite => "aux::non_finite",
            Code::BadJoint => "aux::joint",
            Code::AmbiguousAtJoint => "aux::joint_side",
            Code::TimeCoefficient => "aux::time_coefficient",
            Code::AlongSpan => "aux::along_span",
            Code::BadProbe => "aux::probe",
            Code::NoAxialField => "aux::no_axial_field",
            Code::Rotor => "aux::rotor",
        }
    }
}

/// One problem in a source text.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    pub code: Code,
    pub message: String,
    pub span: Span,
    /// Text shown under the underlined span.
    pub label: String,
    pub help: Option<String>,
}

impl Diagnostic {
    pub fn error(code: Code, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic { severity: Severity::Error, code, message: message.into(), span, label: String::new(), help: None }
    }
    pub fn with_label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = label.into();
        self
    }
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }
    /// `line:col: message` for plain-text contexts (the macro, logs).
    pub fn plain(&self, src: &str) -> String {
        let (l, c) = LineIndex::new(src).line_col(src, self.span.start);
        let mut s = format!("{l}:{c}: {}", self.message);
        if let Some(h) = &self.help {
            s.push_str(&format!(" (hint: {h})"));
        }
        s
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// All diagnostics of one compilation (errors are collected, not just the
/// first).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{} error(s) in auxiliary conditions", .0.len())]
pub struct Diagnostics(pub Vec<Diagnostic>);

impl Diagnostics {
    /// The same diagnostics with their spans moved on by `by` bytes (for a
    /// piece parsed out of a longer text).
    pub fn shifted(mut self, by: usize) -> Diagnostics {
        for d in &mut self.0 {
            d.span = Span::new(d.span.start + by, d.span.end + by);
        }
        self
    }
}

/// Edit distance, for "did you mean" hints.
pub fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The closest candidate to `name`, if close enough to be a plausible typo:
/// within a third of the name's length (at least 1), and not a
/// replacement of every character (`k` is not a typo of `v`, but `kk` may
/// be one of `k`).
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let len = name.chars().count();
    let limit = (len / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (levenshtein(&name.to_lowercase(), &c.to_lowercase()), c))
        .filter(|(d, c)| *d <= limit && *d < len.max(c.chars().count()))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// A name or token as messages quote it: control characters escaped, and
/// cut to 40 characters with its length when longer (a 3 MB identifier
/// made 19.5 MB of diagnostics).
pub fn excerpt(text: &str) -> String {
    let n = text.chars().count();
    let escaped = escape_controls;
    if n <= 60 {
        escaped(text)
    } else {
        let head: String = text.chars().take(40).collect();
        format!("{}… ({n} characters)", escaped(&head))
    }
}

/// `text` with control characters (NUL, escapes; not tab) written as
/// escapes (`\0`, `\u{1b}`), everything else as it is.
pub fn escape_controls(text: &str) -> String {
    text.chars().map(|c| if c.is_control() && c != '\t' { c.escape_debug().to_string() } else { c.to_string() }).collect()
}

/// A compact, round-trippable-enough number for tables: `6.7787e4`, `0.5236`.
pub fn fmt_g(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let s = format!("{v:.6e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            None => s,
        }
    }
}
