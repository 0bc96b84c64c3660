//! The geometry and section rules every blade format shares; it reads no
//! file itself, the TOML, BModes and ElastoDyn readers call it on the
//! values they read. A blade has stations from the root to the tip in
//! increasing order, a positive length, positive stiffnesses, masses and
//! inertias within the magnitudes the model resolves ([`PHYSICAL_RANGE`]),
//! finite values, a chordwise inertia not below the flapwise one, a
//! precone between −90° and 90° and never together with offsets, and a
//! pitch setting that turns the whole section.
//!
//! Each reader applies a rule where it reads the value and places the
//! [`Fault`] at it (a TOML key, a token of a fixed-format line). The
//! messages name a value as its format does: by the error's key alone
//! (TOML), by its column or field (BModes, ElastoDyn), with the multiplier
//! BModes applies to it, or as a quantity derived from fields
//! (`radius − hub_rad`); see [`Value`] and [`Positions`].

use crate::model::blade::{Blade, BladeErrorKind};

/// The magnitudes a positive blade quantity may take (SI units): far
/// outside any blade, and inside what the model's double-precision
/// matrices carry (a length of 1e-300 m makes the stiffness matrix
/// non-finite, a mass of 1e-300 kg/m makes the constraint rows look
/// dependent).
pub const PHYSICAL_RANGE: (f64, f64) = (1e-20, 1e20);

/// The note for a file that gives axial stiffness.
/// A rule a value breaks: the reader turns it into a located
/// [`BladeError`](crate::model::blade::BladeError) at that value.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Fault {
    pub(super) kind: BladeErrorKind,
    pub(super) message: String,
    pub(super) hint: Option<String>,
}

impl Fault {
    fn new(kind: BladeErrorKind, message: String) -> Fault {
        Fault { kind, message, hint: None }
    }
}

/// How a message names a value.
#[derive(Debug, Clone, Copy)]
enum Name<'a> {
    /// By the error's key, which the reader gives (`must be positive,
    /// found -1`).
    Key,
    /// By its column or field (`FlpStff must be positive, found -1`).
    Field(&'a str),
    /// As a quantity derived from fields (`the blade length radius −
    /// hub_rad = -1 must be positive`).
    Derived(&'a str),
}

/// A value read from a file, as the rules check it and the messages name
/// it: the number given, times the factor the format applies to it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Value<'a> {
    name: Name<'a>,
    given: f64,
    factor: f64,
    /// The message shows the factor (BModes' multipliers: `(× multiplier
    /// 2)`); ElastoDyn's adjustment factors are checked positive on their
    /// own and not shown.
    shows_factor: bool,
}

impl<'a> Value<'a> {
    /// A value the error's key names.
    pub(super) fn key(given: f64) -> Value<'a> {
        Value { name: Name::Key, given, factor: 1.0, shows_factor: false }
    }

    /// A value its message names (a column or field).
    pub(super) fn field(name: &'a str, given: f64) -> Value<'a> {
        Value { name: Name::Field(name), given, factor: 1.0, shows_factor: false }
    }

    /// A quantity derived from fields: `what` names it and its formula
    /// (`the blade length radius − hub_rad`), `value` is the result.
    pub(super) fn derived(what: &'a str, value: f64) -> Value<'a> {
        Value { name: Name::Derived(what), given: value, factor: 1.0, shows_factor: false }
    }

    /// Times a factor the message does not show.
    pub(super) fn times(self, factor: f64) -> Value<'a> {
        Value { factor, ..self }
    }

    /// Times a multiplier the message shows.
    pub(super) fn times_multiplier(self, factor: f64) -> Value<'a> {
        Value { factor, shows_factor: true, ..self }
    }

    /// The value the blade gets.
    pub(super) fn value(&self) -> f64 {
        self.given * self.factor
    }

    /// `rule` (`must be positive`) said of this value.
    fn broken(&self, rule: &str) -> String {
        match self.name {
            Name::Key => format!("{rule}, found {}", self.given),
            Name::Field(n) => format!("{n} {rule}, found {}{}", self.given, self.factor_shown()),
            Name::Derived(d) => format!("{d} = {} {rule}", self.value()),
        }
    }

    /// The value in `{:e}` form, named as the message names it.
    fn named_exp(&self) -> String {
        match self.name {
            Name::Key => format!("{:e}", self.value()),
            Name::Field(n) => format!("{n}{} = {:e}", self.factor_shown(), self.value()),
            Name::Derived(d) => format!("{d} = {:e}", self.value()),
        }
    }

    fn factor_shown(&self) -> String {
        if self.shows_factor {
            format!(" (× multiplier {})", self.factor)
        } else {
            String::new()
        }
    }

    fn outside(&self) -> String {
        format!("{} is outside the range auxblade resolves ({:e} … {:e} in SI units)", self.named_exp(), PHYSICAL_RANGE.0, PHYSICAL_RANGE.1)
    }
}

/// Finite (not NaN or infinite).
pub(super) fn finite(v: Value) -> Result<f64, Fault> {
    let x = v.value();
    if x.is_finite() {
        return Ok(x);
    }
    let message = match v.name {
        Name::Key => format!("value must be finite, found {x}"),
        _ => v.broken("must be finite"),
    };
    Err(Fault::new(BladeErrorKind::NonFinite, message))
}

/// A dimensionless factor: > 0.
pub(super) fn factor(v: Value) -> Result<f64, Fault> {
    let x = v.value();
    if x > 0.0 {
        Ok(x)
    } else {
        Err(Fault::new(BladeErrorKind::OutOfRange, v.broken("must be positive")))
    }
}

/// A length, stiffness, mass or inertia: > 0 and within
/// [`PHYSICAL_RANGE`].
pub(super) fn positive(v: Value) -> Result<f64, Fault> {
    let x = factor(v)?;
    if !(PHYSICAL_RANGE.0..=PHYSICAL_RANGE.1).contains(&x) {
        return Err(Fault::new(
            BladeErrorKind::OutOfRange,
            format!("{}: the model's matrices would underflow, overflow or lose every digit", v.outside()),
        ));
    }
    Ok(x)
}

/// A quantity that may be 0 but not negative (the rotor speed).
pub(super) fn not_negative(v: Value) -> Result<f64, Fault> {
    let x = v.value();
    if x < 0.0 {
        Err(Fault::new(BladeErrorKind::OutOfRange, v.broken("must not be negative")))
    } else {
        Ok(x)
    }
}

/// A hub radius, a tip mass or a tip inertia: ≥ 0, and within
/// [`PHYSICAL_RANGE`] when > 0.
pub(super) fn magnitude(v: Value) -> Result<f64, Fault> {
    let x = not_negative(v)?;
    if x > PHYSICAL_RANGE.1 || (x > 0.0 && x < PHYSICAL_RANGE.0) {
        return Err(Fault::new(BladeErrorKind::OutOfRange, v.outside()));
    }
    Ok(x)
}

/// A precone in degrees, as radians: |β| < 90°.
pub(super) fn precone(deg: f64) -> Result<f64, Fault> {
    if deg.abs() >= 90.0 {
        return Err(Fault::new(BladeErrorKind::OutOfRange, format!("the precone must be between -90 and 90 deg, found {deg}")));
    }
    Ok(deg.to_radians())
}

/// A twist in degrees with the pitch setting added (the section turns as a
/// whole), as radians.
pub(super) fn twist(deg: f64, pitch_deg: f64) -> f64 {
    (deg + pitch_deg).to_radians()
}

/// A precone together with a cg offset or a tip body with offsets or
/// rotary inertia is refused: their joint centrifugal terms are not derived
/// (docs/blade.md, "Precone"). The tension-centre coupling needs only the
/// (coned) tension, so it is not refused.
pub(super) fn precone_with_offset(blade: &Blade) -> Result<(), Fault> {
    if blade.precone == 0.0 {
        return Ok(());
    }
    let deg = blade.precone.to_degrees();
    let cg = blade.largest(|p| p.cg_offset);
    let what = if cg != 0.0 {
        format!("a cg offset (largest {cg} m)")
    } else if !blade.tip_mass.is_point() {
        "a tip body with an offset or a rotary inertia".to_string()
    } else {
        return Ok(());
    };
    Err(Fault::new(
        BladeErrorKind::NotModelled,
        format!("a precone ({deg} deg) together with {what} is not modelled: their joint centrifugal terms are not derived"),
    ))
}

/// How a format names a section's two mass moments of inertia, and what it
/// suggests when they are the wrong way round.
pub(super) struct InertiaNames<'a> {
    pub(super) chordwise: &'a str,
    pub(super) flapwise: &'a str,
    /// The message adds the symbols (`MI_yy = …`).
    pub(super) symbols: bool,
    pub(super) hint: &'a str,
}

/// The chordwise inertia (MI_yy) is not below the flapwise one (MI_zz),
/// as in every real section: otherwise the propeller-moment stiffness
/// Ω²(I_chord − I_flap) of torsion is negative.
pub(super) fn inertia_order(chordwise: f64, flapwise: f64, names: &InertiaNames) -> Result<(), Fault> {
    if chordwise >= flapwise {
        return Ok(());
    }
    let (c, f) = if names.symbols { ("MI_yy = ", "MI_zz = ") } else { ("", "") };
    let mut e = Fault::new(
        BladeErrorKind::InertiaOrder,
        format!("{} ({c}{chordwise}) is smaller than {} ({f}{flapwise})", names.chordwise, names.flapwise),
    );
    e.hint = Some(names.hint.to_string());
    Err(e)
}

/// How a format places its stations along the span.
pub(super) enum Positions<'a> {
    /// In metres from the root, 0 to L (auxblade TOML's `x`): an interior
    /// station may not reach L, and the order is checked before the tip.
    Length(f64),
    /// As fractions of the length, 0 to 1 (BModes `sec_loc`, ElastoDyn
    /// `BlFract`): the ends are checked before the order. `column` names
    /// the position, `row` a station, `root` and `tip` are added after
    /// the ends' values in the messages.
    Fraction { length: f64, column: &'a str, row: &'a str, root: &'a str, tip: &'a str },
}

impl Positions<'_> {
    /// The number of stations: whole, and at least two (the root and the
    /// tip).
    pub(super) fn count(&self, n: f64) -> Result<usize, Fault> {
        if n >= 2.0 && n.fract() == 0.0 {
            return Ok(n as usize);
        }
        let message = match self {
            Positions::Length(_) => format!("need at least two stations (x = 0 and x = L), found {n}"),
            Positions::Fraction { row, .. } => format!("need a whole number of at least 2 {row}s, found {n}"),
        };
        Err(Fault::new(BladeErrorKind::Stations, message))
    }

    /// The position in metres of station `i` of `n`, given as `given` in
    /// the format's terms; `prev` is the previous station's (the kept x in
    /// metres, or the fraction as given). The first station within 1e-9 of
    /// the root is put at 0, the last within 1e-9 of the tip at L.
    pub(super) fn station(&self, i: usize, n: usize, given: f64, prev: Option<f64>) -> Result<f64, Fault> {
        let bad = |message: String| Err(Fault::new(BladeErrorKind::Stations, message));
        let last = i + 1 == n;
        match *self {
            Positions::Length(length) => {
                let tol = 1e-9 * length;
                let x = given;
                if i == 0 {
                    if x.abs() > tol {
                        return bad(format!("the first station must be at x = 0, found {x}"));
                    }
                } else if let Some(p) = prev.filter(|&p| x <= p) {
                    return bad(format!("stations must be strictly increasing: x = {x} after x = {p}"));
                }
                if last {
                    if (x - length).abs() > tol {
                        return bad(format!("the last station must be at x = L = {length}, found {x}"));
                    }
                } else if i > 0 && x >= length - tol {
                    return bad(format!("station x = {x} reaches x = L = {length} before the last station"));
                }
                Ok(if i == 0 {
                    0.0
                } else if last {
                    length
                } else {
                    x
                })
            }
            Positions::Fraction { length, column, row, root, tip } => {
                let f = given;
                if i == 0 && f.abs() > 1e-9 {
                    return bad(format!("the first {row} must be at {column} = 0{root}, found {f}"));
                }
                if last && (f - 1.0).abs() > 1e-9 {
                    return bad(format!("the last {row} must be at {column} = 1{tip}, found {f}"));
                }
                if let Some(p) = prev.filter(|&p| i > 0 && f <= p) {
                    return bad(format!("{column} must increase: {f} after {p}"));
                }
                Ok(if i == 0 {
                    0.0
                } else if last {
                    length
                } else {
                    f * length
                })
            }
        }
    }
}
