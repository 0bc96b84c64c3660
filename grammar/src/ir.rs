//! The intermediate representation both front ends consume.
//!
//! Every condition is a linear form (paper Eq. 2 for constraints, Eq. 16 for
//! loads) at one station x:
//!
//! Σ_k coef_k(params, blade) · Quantity_k  +  rest(params, blade)
//!
//! where Quantity_k = (field, x-derivative order, time-derivative order).
//! Coefficients are [`Scalar`] expressions: numbers, parameters, blade symbols
//! evaluated at the station, and functions of those, never field quantities.
//! The runtime fills R1 (time order 0), R2 (time order 1) and r = −rest for
//! constraints; A_r, B_r, C_r and d for loads.
//!
//! A nonlinear condition keeps its linearization about Q = 0 in [`Body`] and
//! beside it (`Condition::nonlinear`) a [`Nonlinear`]: its residual, an
//! expression tree [`NExpr`] over the field quantities (paper Sec. II.B),
//! and the exact symbolic Jacobian that `crate::jacobian` derives from it.

use crate::span::Span;
use std::fmt;

mod nexpr;
pub use nexpr::{NExpr, NExprDisplay, Nonlinear};

/// Binary operators of the language.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

impl BinOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
        }
    }
}

/// The three displacement fields (paper Eq. 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Field {
    /// Lead-lag displacement v (along y).
    V,
    /// Flap displacement w (along z).
    W,
    /// Elastic torsion φ about x.
    Phi,
    /// Axial displacement u along x, of a beam that stretches (a tower,
    /// or a blade with a tension-centre offset): no joint releases it and
    /// it is not in [`Field::ALL`].
    U,
}

impl Field {
    /// The bending and torsion fields in q order (Eq. 10); the axial field
    /// [`Field::U`], which a beam has only when it stretches, follows them.
    pub const ALL: [Field; 3] = [Field::V, Field::W, Field::Phi];

    /// Highest x-derivative the basis recovers for this field.
    pub fn max_x_order(self) -> u8 {
        match self {
            Field::V | Field::W => 3,
            Field::Phi => 2,
            Field::U => 1,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Field::V => "v",
            Field::W => "w",
            Field::Phi => "phi",
            Field::U => "u",
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a term measures at the station.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum QuantityKind {
    /// A field or one of its x-derivatives.
    Field(Field),
    /// M_eta = −EI_flap·w_e,xx (right-hand flap bending moment).
    MEta,
    /// M_zeta = EI_lag·v_e,xx (right-hand lead-lag bending moment).
    MZeta,
    /// M_x = GJ·φ_e,x (torsion moment).
    MX,
    /// A hub coordinate of a rotor (`hub coordinate teeter`): which one is
    /// the term's [`Member::Hub`]. Never in a blade's conditions.
    Hub,
}

/// Whose quantity a term is. A blade's conditions hold every blade's
/// ([`Member::Every`]); a rotor's may name one blade (`w'[1]`) or a hub
/// coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum Member {
    /// The blade's own (on a rotor: every blade's).
    #[default]
    Every,
    /// Blade k of a rotor, counted from 0 (the text's `[1]` is 0).
    Blade(u32),
    /// Hub coordinate k (from 0, in declaration order).
    Hub(u32),
}

/// Which side of a joint station a quantity is taken on (docs/dsl.md,
/// "Joints"): `inboard(w')`, `outboard(w')`, `jump(w')`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum Side {
    /// No side: the quantity must be continuous at the station.
    #[default]
    Plain,
    /// The limit from the root side.
    Inboard,
    /// The limit from the tip side.
    Outboard,
    /// Outboard minus inboard.
    Jump,
}

impl Side {
    /// The function that writes it (`None` for a plain quantity).
    pub fn function(self) -> Option<&'static str> {
        match self {
            Side::Plain => None,
            Side::Inboard => Some("inboard"),
            Side::Outboard => Some("outboard"),
            Side::Jump => Some("jump"),
        }
    }
    pub fn from_function(s: &str) -> Option<Side> {
        match s {
            "inboard" => Some(Side::Inboard),
            "outboard" => Some(Side::Outboard),
            "jump" => Some(Side::Jump),
            _ => None,
        }
    }
}

/// A field quantity at the condition's station.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Quantity {
    pub kind: QuantityKind,
    /// Number of x-derivatives (primes); 0 for resultants.
    pub x_order: u8,
    /// 0: q, 1: q', 2: q'' (time derivatives).
    pub t_order: u8,
    /// The side of a joint it is taken on.
    pub side: Side,
}

impl Quantity {
    pub fn field(f: Field, x_order: u8) -> Quantity {
        Quantity { kind: QuantityKind::Field(f), x_order, t_order: 0, side: Side::Plain }
    }
    pub fn resultant(kind: QuantityKind) -> Quantity {
        Quantity { kind, x_order: 0, t_order: 0, side: Side::Plain }
    }
    pub fn with_side(self, side: Side) -> Quantity {
        Quantity { side, ..self }
    }
    pub fn with_t_order(self, t_order: u8) -> Quantity {
        Quantity { t_order, ..self }
    }
}

impl Quantity {
    /// The SI unit of the quantity: v, w in m, their slopes and φ in rad,
    /// each further x-derivative per m, the moments in N m, each time
    /// derivative per s (`dot(w')` is rad/s, `w''` rad/m, `ddot(phi')`
    /// rad/(m s^2)).
    pub fn unit(&self) -> String {
        let (num, per_m) = match self.kind {
            QuantityKind::Field(Field::V | Field::W | Field::U) if self.x_order == 0 => ("m", 0),
            QuantityKind::Field(Field::U) => ("1", 0),
            QuantityKind::Field(Field::V | Field::W) => ("rad", self.x_order - 1),
            QuantityKind::Field(Field::Phi) => ("rad", self.x_order),
            QuantityKind::MEta | QuantityKind::MZeta | QuantityKind::MX => ("N m", 0),
            QuantityKind::Hub => ("(hub)", 0),
        };
        let power = |u: &str, k: u8| match k {
            0 => None,
            1 => Some(u.to_string()),
            k => Some(format!("{u}^{k}")),
        };
        let den: Vec<String> = [power("m", per_m), power("s", self.t_order)].into_iter().flatten().collect();
        match den.len() {
            0 => num.to_string(),
            1 => format!("{num}/{}", den[0]),
            _ => format!("{num}/({})", den.join(" ")),
        }
    }
}

impl Quantity {
    /// The quantity as the text writes it for `member`: `w'[1]` for blade
    /// 1's (from 0 in `Member::Blade(0)`), a hub coordinate by its name in
    /// `hub` (declaration order), with its side and time derivatives.
    pub fn name_of(&self, member: Member, hub: &[String]) -> String {
        let base = match (self.kind, member) {
            (QuantityKind::Hub, Member::Hub(k)) => hub.get(k as usize).cloned().unwrap_or_else(|| format!("hub#{k}")),
            (QuantityKind::Field(fl), _) => format!("{}{}", fl.name(), "'".repeat(self.x_order as usize)),
            (QuantityKind::MEta, _) => "M_eta".into(),
            (QuantityKind::MZeta, _) => "M_zeta".into(),
            (QuantityKind::MX, _) => "M_x".into(),
            (QuantityKind::Hub, _) => "hub".into(),
        };
        let base = match member {
            Member::Blade(k) => format!("{base}[{}]", k + 1),
            _ => base,
        };
        let base = match self.side.function() {
            Some(f) => format!("{f}({base})"),
            None => base,
        };
        match self.t_order {
            0 => base,
            1 => format!("dot({base})"),
            _ => format!("ddot({base})"),
        }
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name_of(Member::Every, &[]))
    }
}

/// Blade symbols, evaluated at the station, and the symbols of place and
/// time: `x` (the station, or the span coordinate of an `along span:` load),
/// `t` (time, s) and `omega` (the forcing frequency of `respond`, rad/s).
/// `index()` is the position in the `[f64; BladeSym::COUNT]` array the
/// coefficient functions receive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BladeSym {
    L,
    Omega,
    EiFlap,
    EiLag,
    Gj,
    M,
    IChord,
    IFlap,
    /// The span coordinate x (m).
    X,
    /// Time t (s): only in loads and in the right-hand side of constraints.
    T,
    /// The forcing frequency ω (rad/s) of a frequency response, likewise.
    Forcing,
    /// The hub's azimuth Ωt (rad), blade 1's ψ, at which a rotor's row is
    /// evaluated: only through [`Scalar::Azimuth`] (`psi`, `psi[k]`), in
    /// a rotor's conditions.
    Azimuth,
}

impl BladeSym {
    pub const COUNT: usize = 12;
    pub const ALL: [BladeSym; 12] = [
        BladeSym::L,
        BladeSym::Omega,
        BladeSym::EiFlap,
        BladeSym::EiLag,
        BladeSym::Gj,
        BladeSym::M,
        BladeSym::IChord,
        BladeSym::IFlap,
        BladeSym::X,
        BladeSym::T,
        BladeSym::Forcing,
        BladeSym::Azimuth,
    ];
    /// True for `t` and `omega`, the symbols of a response.
    pub fn is_time(self) -> bool {
        matches!(self, BladeSym::T | BladeSym::Forcing)
    }
    pub fn index(self) -> usize {
        self as usize
    }
    pub fn name(self) -> &'static str {
        match self {
            BladeSym::L => "L",
            BladeSym::Omega => "Omega",
            BladeSym::EiFlap => "EI_flap",
            BladeSym::EiLag => "EI_lag",
            BladeSym::Gj => "GJ",
            BladeSym::M => "m",
            BladeSym::IChord => "I_chord",
            BladeSym::IFlap => "I_flap",
            BladeSym::X => "x",
            BladeSym::T => "t",
            BladeSym::Forcing => "omega",
            BladeSym::Azimuth => "psi",
        }
    }
    /// The symbol a name reads (not `psi`, which is a blade's azimuth,
    /// [`Scalar::Azimuth`]).
    pub fn from_name(s: &str) -> Option<BladeSym> {
        BladeSym::ALL.into_iter().filter(|b| *b != BladeSym::Azimuth).find(|b| b.name() == s)
    }
}

/// Functions of the language.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Sqrt,
    Exp,
    Ln,
    Abs,
    /// sign(x): −1, 0 or 1 (the derivative of `abs`).
    Sign,
}

impl Func {
    pub const ALL: [Func; 8] = [Func::Sin, Func::Cos, Func::Tan, Func::Sqrt, Func::Exp, Func::Ln, Func::Abs, Func::Sign];
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Sqrt => "sqrt",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Abs => "abs",
            Func::Sign => "sign",
        }
    }
    pub fn from_name(s: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == s)
    }
    /// The function's value. `tan` is infinite where |cos x| < 1e-12, so that
    /// tan(90 deg) is reported as non-finite instead of as 1.6e16. Both the
    /// text path and the code the macro emits call this.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => checked_tan(x),
            Func::Sqrt => x.sqrt(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Abs => x.abs(),
            Func::Sign => sign(x),
        }
    }
}

/// sign(x): 1 for x > 0, −1 for x < 0, 0 at ±0 (and NaN for NaN).
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0
    }
}

/// `table(x, x_1, y_1, …, x_n, y_n)`: y linear between the stations
/// x_1 < … < x_n, and 0 outside [x_1, x_n] (a foundation or added mass
/// over part of the span is zero elsewhere). Both the text path and the
/// code the macro emits call this.
pub fn table(points: &[(f64, f64)], x: f64) -> f64 {
    let (Some(first), Some(last)) = (points.first(), points.last()) else { return 0.0 };
    if !(x >= first.0 && x <= last.0) {
        return if x.is_nan() { x } else { 0.0 };
    }
    let i = points.partition_point(|p| p.0 <= x).clamp(1, points.len().max(2) - 1);
    if points.len() == 1 {
        return first.1;
    }
    let (a, b) = (points[i - 1], points[i]);
    a.1 + (x - a.0) / (b.0 - a.0) * (b.1 - a.1)
}

/// tan x, or ±∞ where cos x vanishes to rounding (|cos x| < 1e-12).
pub fn checked_tan(x: f64) -> f64 {
    let (s, c) = x.sin_cos();
    if c.abs() < 1e-12 {
        f64::INFINITY.copysign(s)
    } else {
        s / c
    }
}

/// A coefficient expression: numbers, parameters (by index), blade symbols
/// and functions — no field quantities.
#[derive(Debug, Clone, PartialEq)]
pub enum Scalar {
    Num(f64),
    Param(usize),
    Blade(BladeSym),
    Neg(Box<Scalar>),
    Bin(BinOp, Box<Scalar>, Box<Scalar>),
    Call(Func, Box<Scalar>),
    /// `table(arg, x_1, y_1, …)`: [`table`] of the points at arg.
    Table(Box<Scalar>, Vec<(f64, f64)>),
    /// Blade k's azimuth ψ_k = Ωt + 2πk/N (`psi[k+1]`), k from 0: the
    /// hub's azimuth [`BladeSym::Azimuth`] plus `offset` = 2πk/N. `blade`
    /// is [`Azimuth::EVERY`] for a plain `psi`, each blade's own, until a
    /// row per blade replaces it ([`Scalar::on_blade`]).
    Azimuth {
        blade: u32,
        offset: f64,
    },
}

/// Markers of [`Scalar::Azimuth`].
pub struct Azimuth;

impl Azimuth {
    /// A plain `psi`: the azimuth of the blade whose row it is.
    pub const EVERY: u32 = u32::MAX;
}

impl Scalar {
    pub fn zero() -> Scalar {
        Scalar::Num(0.0)
    }
    pub fn is_zero(&self) -> bool {
        matches!(self, Scalar::Num(v) if *v == 0.0)
    }
    /// Evaluate with parameter values and blade symbols (indexed by
    /// [`BladeSym::index`]).
    pub fn eval(&self, params: &[f64], blade: &[f64; BladeSym::COUNT]) -> f64 {
        match self {
            Scalar::Num(v) => *v,
            Scalar::Param(i) => params[*i],
            Scalar::Blade(b) => blade[b.index()],
            Scalar::Neg(a) => -a.eval(params, blade),
            Scalar::Bin(op, a, b) => binop(*op, a.eval(params, blade), b.eval(params, blade)),
            Scalar::Call(f, a) => f.apply(a.eval(params, blade)),
            Scalar::Table(a, p) => table(p, a.eval(params, blade)),
            Scalar::Azimuth { offset, .. } => blade[BladeSym::Azimuth.index()] + offset,
        }
    }
    /// True when the value depends on a blade's azimuth (`psi`).
    pub fn uses_azimuth(&self) -> bool {
        self.any_azimuth(&|_| true)
    }
    /// True when it holds a plain `psi` ([`Azimuth::EVERY`]).
    pub fn uses_plain_azimuth(&self) -> bool {
        self.any_azimuth(&|b| b == Azimuth::EVERY)
    }
    fn any_azimuth(&self, f: &impl Fn(u32) -> bool) -> bool {
        match self {
            Scalar::Azimuth { blade, .. } => f(*blade),
            Scalar::Num(_) | Scalar::Param(_) | Scalar::Blade(_) => false,
            Scalar::Neg(a) | Scalar::Call(_, a) | Scalar::Table(a, _) => a.any_azimuth(f),
            Scalar::Bin(_, a, b) => a.any_azimuth(f) || b.any_azimuth(f),
        }
    }
    /// The same value on blade `k` (from 0) of `blades`: a plain `psi` made
    /// `psi[k+1]`.
    pub fn on_blade(&self, k: u32, blades: u32) -> Scalar {
        match self {
            Scalar::Azimuth { blade, .. } if *blade == Azimuth::EVERY => {
                Scalar::Azimuth { blade: k, offset: 2.0 * std::f64::consts::PI * k as f64 / blades as f64 }
            }
            Scalar::Num(_) | Scalar::Param(_) | Scalar::Blade(_) | Scalar::Azimuth { .. } => self.clone(),
            Scalar::Neg(a) => Scalar::Neg(Box::new(a.on_blade(k, blades))),
            Scalar::Call(f, a) => Scalar::Call(*f, Box::new(a.on_blade(k, blades))),
            Scalar::Table(a, p) => Scalar::Table(Box::new(a.on_blade(k, blades)), p.clone()),
            Scalar::Bin(op, a, b) => Scalar::Bin(*op, Box::new(a.on_blade(k, blades)), Box::new(b.on_blade(k, blades))),
        }
    }
    /// True when the value depends on a blade symbol.
    pub fn uses_blade(&self) -> bool {
        match self {
            Scalar::Blade(_) | Scalar::Azimuth { .. } => true,
            Scalar::Num(_) | Scalar::Param(_) => false,
            Scalar::Neg(a) | Scalar::Call(_, a) | Scalar::Table(a, _) => a.uses_blade(),
            Scalar::Bin(_, a, b) => a.uses_blade() || b.uses_blade(),
        }
    }
    /// True when the value depends on time: on `t` or on the forcing
    /// frequency `omega`.
    pub fn uses_time(&self) -> bool {
        match self {
            Scalar::Blade(b) => b.is_time(),
            Scalar::Num(_) | Scalar::Param(_) | Scalar::Azimuth { .. } => false,
            Scalar::Neg(a) | Scalar::Call(_, a) | Scalar::Table(a, _) => a.uses_time(),
            Scalar::Bin(_, a, b) => a.uses_time() || b.uses_time(),
        }
    }
    /// True when the value depends on the span coordinate `x`.
    pub fn uses_x(&self) -> bool {
        match self {
            Scalar::Blade(b) => *b == BladeSym::X,
            Scalar::Num(_) | Scalar::Param(_) | Scalar::Azimuth { .. } => false,
            Scalar::Neg(a) | Scalar::Call(_, a) | Scalar::Table(a, _) => a.uses_x(),
            Scalar::Bin(_, a, b) => a.uses_x() || b.uses_x(),
        }
    }
    /// True when the value depends on a parameter (a station that does is
    /// re-evaluated per point, and a joint there moves).
    pub fn uses_params(&self) -> bool {
        let mut used = Vec::new();
        self.params_used(&mut used);
        !used.is_empty()
    }
    /// Parameter indices this expression reads.
    pub fn params_used(&self, out: &mut Vec<usize>) {
        match self {
            Scalar::Param(i) => {
                if !out.contains(i) {
                    out.push(*i);
                }
            }
            Scalar::Num(_) | Scalar::Blade(_) | Scalar::Azimuth { .. } => {}
            Scalar::Neg(a) | Scalar::Call(_, a) | Scalar::Table(a, _) => a.params_used(out),
            Scalar::Bin(_, a, b) => {
                a.params_used(out);
                b.params_used(out);
            }
        }
    }

    // Smart constructors with constant folding, so printed coefficients stay
    // readable (`-1`, not `-(1*1)`).
    pub fn negate(a: Scalar) -> Scalar {
        match a {
            Scalar::Num(v) => Scalar::Num(-v),
            Scalar::Neg(x) => *x,
            a => Scalar::Neg(Box::new(a)),
        }
    }
    pub fn bin(op: BinOp, a: Scalar, b: Scalar) -> Scalar {
        fold_bin(
            op,
            a,
            b,
            Scalar::Num,
            Scalar::negate,
            |a| if let Scalar::Num(v) = a { Some(*v) } else { None },
            |op, a, b| Scalar::Bin(op, Box::new(a), Box::new(b)),
        )
    }
    pub fn call(f: Func, a: Scalar) -> Scalar {
        match a {
            Scalar::Num(v) => Scalar::Num(f.apply(v)),
            a => Scalar::Call(f, Box::new(a)),
        }
    }
    pub fn table(a: Scalar, points: Vec<(f64, f64)>) -> Scalar {
        match a {
            Scalar::Num(v) => Scalar::Num(table(&points, v)),
            a => Scalar::Table(Box::new(a), points),
        }
    }
    /// The stations of the tables of `x` in this expression (where the
    /// integrand of a distributed load has a kink, so that the quadrature
    /// splits there), into `out`.
    pub fn x_knots(&self, out: &mut Vec<f64>) {
        match self {
            Scalar::Table(a, p) => {
                if a.uses_x() {
                    out.extend(p.iter().map(|p| p.0));
                }
                a.x_knots(out);
            }
            Scalar::Num(_) | Scalar::Param(_) | Scalar::Blade(_) | Scalar::Azimuth { .. } => {}
            Scalar::Neg(a) | Scalar::Call(_, a) => a.x_knots(out),
            Scalar::Bin(_, a, b) => {
                a.x_knots(out);
                b.x_knots(out);
            }
        }
    }

    /// Render with parameter names, in the language's own syntax.
    pub fn display<'a>(&'a self, names: &'a [String]) -> ScalarDisplay<'a> {
        ScalarDisplay { s: self, names }
    }
}

/// `a op b` with the constant folding both expression types share
/// ([`Scalar`] and [`NExpr`]), so that printed
/// coefficients and derivatives stay readable (`-1`, not `-(1*1)`):
/// numbers fold, and 0, 1 and −1 drop out of sums, products and powers.
#[allow(clippy::redundant_guards)] // `z == 0.0` reads as arithmetic, and matches −0 too
fn fold_bin<T>(
    op: BinOp,
    a: T,
    b: T,
    num: impl Fn(f64) -> T,
    neg: impl Fn(T) -> T,
    value: impl Fn(&T) -> Option<f64>,
    node: impl Fn(BinOp, T, T) -> T,
) -> T {
    match (op, value(&a), value(&b)) {
        (_, Some(x), Some(y)) => num(binop(op, x, y)),
        (BinOp::Mul, Some(z), _) | (BinOp::Mul, _, Some(z)) if z == 0.0 => num(0.0),
        (BinOp::Div, Some(z), _) if z == 0.0 => num(0.0),
        (BinOp::Add, Some(z), _) if z == 0.0 => b,
        (BinOp::Add | BinOp::Sub, _, Some(z)) if z == 0.0 => a,
        (BinOp::Sub, Some(z), _) if z == 0.0 => neg(b),
        (BinOp::Mul, Some(o), _) if o == 1.0 => b,
        (BinOp::Mul | BinOp::Div | BinOp::Pow, _, Some(o)) if o == 1.0 => a,
        (BinOp::Pow, _, Some(z)) if z == 0.0 => num(1.0),
        (BinOp::Mul, Some(m), _) if m == -1.0 => neg(b),
        (BinOp::Mul, _, Some(m)) if m == -1.0 => neg(a),
        _ => node(op, a, b),
    }
}

/// `a op b` on values.
pub fn binop(op: BinOp, a: f64, b: f64) -> f64 {
    match op {
        BinOp::Add => a + b,
        BinOp::Sub => a - b,
        BinOp::Mul => a * b,
        BinOp::Div => a / b,
        BinOp::Pow => a.powf(b),
    }
}

/// Shortest decimal that reads back as the same f64, in the language's number
/// syntax.
pub fn fmt_num(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains("inf") || s.contains("NaN") {
        return s;
    }
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

pub struct ScalarDisplay<'a> {
    s: &'a Scalar,
    names: &'a [String],
}

impl fmt::Display for ScalarDisplay<'_> {
    /// One renderer for both expression types: a [`Scalar`] is shown as
    /// the [`NExpr`] of the same shape.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", NExpr::of_scalar(self.s).display(self.names, &[]))
    }
}

/// An angle unit written on a number: `deg` or `rad`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    Deg,
    Rad,
}

impl Unit {
    /// `deg` or `rad`, as written.
    pub fn name(self) -> &'static str {
        match self {
            Unit::Deg => "deg",
            Unit::Rad => "rad",
        }
    }
}

/// A declared parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub name: String,
    /// Default value in SI units (degrees already converted), if any.
    pub default: Option<f64>,
    /// The unit its default was written in (`param d3 = 30 deg`): values
    /// given without a unit (`--set d3=45`) are in this unit.
    pub unit: Option<Unit>,
    pub span: Span,
}

/// One term coef · quantity of a linear form.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    pub quantity: Quantity,
    pub coef: Scalar,
    /// Where the quantity first appears in the source.
    pub span: Span,
    /// Whose quantity it is (a rotor's blade or hub coordinate).
    pub member: Member,
}

impl Term {
    /// coef · quantity of the blade's own (every blade's).
    pub fn new(quantity: Quantity, coef: Scalar, span: Span) -> Term {
        Term { quantity, coef, span, member: Member::Every }
    }
}

/// What a `spring`, `damper` or `mass` multiplies: the quantity, its rate
/// or its acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Rate {
    Spring,
    Damper,
    Mass,
}

impl Rate {
    pub fn name(self) -> &'static str {
        match self {
            Rate::Spring => "spring",
            Rate::Damper => "damper",
            Rate::Mass => "mass",
        }
    }
}

/// The body of a condition.
#[derive(Debug, Clone, PartialEq)]
pub enum Body {
    /// Σ coef_k · Quantity_k + rest.
    Linear { terms: Vec<Term>, rest: Scalar },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConditionKind {
    /// `lhs = rhs`, lowered as lhs − rhs = 0: rows of R1, R2 and r (Eq. 2).
    Constraint,
    /// A generalized force `load on Q = EXPR`, virtual work EXPR·δQ: rows of
    /// A_r, B_r, C_r and d (Eq. 16). `spring`, `damper` and `mass` are
    /// shorthands.
    Load { target: Quantity },
    /// A rotor's `spring K on S` (`damper`, `mass`) with S = Σ terms a
    /// combination of quantities of its blades and hub coordinates (time
    /// order 0): the energy ½K·S² (½C·Ṡ² dissipated, ½M·Ṡ² kinetic). The
    /// condition's terms are S's; its rest is K.
    Combination { rate: Rate },
}

/// One lowered condition or load.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    pub kind: ConditionKind,
    /// The station x, an expression of numbers, parameters and L.
    pub station: Scalar,
    /// For a nonlinear condition or load, its linearization about the
    /// undeformed state (Q = 0): the Jacobian and residual at Q = 0.
    pub body: Body,
    /// A condition or load that is nonlinear in field quantities: its
    /// residual and exact Jacobian.
    pub nonlinear: Option<Nonlinear>,
    /// The statement's source text and position.
    pub span: Span,
    pub line: usize,
    pub col: usize,
    pub text: String,
}

impl Condition {
    pub fn terms(&self) -> &[Term] {
        match &self.body {
            Body::Linear { terms, .. } => terms,
        }
    }
    pub fn rest(&self) -> &Scalar {
        match &self.body {
            Body::Linear { rest, .. } => rest,
        }
    }
}

/// What a joint statement was written as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// `flap hinge`: w' may jump.
    FlapHinge,
    /// `lag hinge`: v' may jump.
    LagHinge,
    /// `pitch joint`: phi may jump.
    PitchJoint,
    /// `release Q`, the plain form.
    Release,
}

impl JointKind {
    pub fn name(self) -> &'static str {
        match self {
            JointKind::FlapHinge => "flap hinge",
            JointKind::LagHinge => "lag hinge",
            JointKind::PitchJoint => "pitch joint",
            JointKind::Release => "release",
        }
    }
}

/// A joint: the quantity `field` (of x-derivative order 1 for v and w, 0
/// for phi) may jump at the station. Its springs, dampers and moment are
/// ordinary loads on `jump(Q)` in [`Program::conditions`].
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub kind: JointKind,
    pub field: Field,
    /// The station, an expression of numbers, parameters and L.
    pub station: Scalar,
    pub span: Span,
    pub line: usize,
    pub col: usize,
    pub text: String,
}

impl Joint {
    /// The quantity released: v', w' or phi.
    pub fn quantity(&self) -> Quantity {
        Quantity::field(self.field, Self::order(self.field))
    }
    /// `v'`, `w'` or `phi`: what a joint of `field` releases (no joint
    /// releases u; its slot is u itself).
    pub fn order_name(field: Field) -> &'static str {
        match field {
            Field::V => "v'",
            Field::W => "w'",
            Field::Phi => "phi",
            Field::U => "u",
        }
    }
    /// The x-derivative order a joint of `field` releases.
    pub fn order(field: Field) -> u8 {
        match field {
            Field::V | Field::W => 1,
            Field::Phi | Field::U => 0,
        }
    }
}

/// A distributed load `along span: load on Q = EXPR`: the
/// generalized force ∫₀ᴸ EXPR(x, t)·δQ(x) dx (Eq. 15), EXPR linear in the
/// field quantities at x: Σ_k c_k(x)·Q_k(x) + value(x, t) (a foundation,
/// `load on w = -k*w`, or distributed added mass, `-m_a*ddot(w)`).
#[derive(Debug, Clone, PartialEq)]
pub struct Distributed {
    /// The quantity the load does work on (v, w, phi, u or an x-derivative).
    pub target: Quantity,
    /// The field quantities at x and their coefficients (in x, parameters
    /// and blade symbols, not time): stiffness, damping and mass per unit
    /// span.
    pub terms: Vec<Term>,
    /// The prescribed load per unit span, in x, t, omega, parameters and
    /// blade symbols.
    pub value: Scalar,
    pub span: Span,
    pub line: usize,
    pub col: usize,
    pub text: String,
}

impl Distributed {
    /// The stations of its tables of x ([`Scalar::x_knots`]), sorted.
    pub fn knots(&self) -> Vec<f64> {
        let mut k = Vec::new();
        self.value.x_knots(&mut k);
        for t in &self.terms {
            t.coef.x_knots(&mut k);
        }
        k.sort_by(f64::total_cmp);
        k.dedup();
        k
    }
}

/// A field quantity sampled at a station: a probe of `simulate` and
/// `respond` (`phi@x=L`, `dot(w)@x=0.5*L`, `M_eta@x=0`).
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    pub quantity: Quantity,
    /// The station, an expression of numbers, parameters and L (0 for a
    /// hub coordinate).
    pub station: Scalar,
    /// Whose quantity: the blade's own ([`Member::Every`]), a rotor's blade
    /// k, or a hub coordinate.
    pub member: Member,
}

/// A hub coordinate of a rotor: `hub coordinate NAME[: inertia I, spring
/// K, damper C]`, each a constant (0 when not given).
#[derive(Debug, Clone, PartialEq)]
pub struct HubCoordinate {
    pub name: String,
    pub inertia: Scalar,
    pub spring: Scalar,
    pub damper: Scalar,
    pub span: Span,
    pub line: usize,
    pub col: usize,
    pub text: String,
}

/// The hub's in-plane translations: `hub translation X, Y[: mass MX, MY;
/// spring KX, KY; damper CX, CY]`, the hub's own mass, springs and dampers
/// in the fixed frame.
#[derive(Debug, Clone, PartialEq)]
pub struct HubTranslation {
    pub names: [String; 2],
    pub mass: [Scalar; 2],
    pub spring: [Scalar; 2],
    pub damper: [Scalar; 2],
    pub span: Span,
    pub line: usize,
    pub col: usize,
    pub text: String,
}

/// A tilt of the fixed frame, `hub tilt C, S[: inertia I, spring K, damper
/// C]`: its cosine and sine components are the hub coordinates
/// `coordinates` (indices into [`Rotor::hub`], whose own inertia, spring and
/// damper are zero); `inertia`, `spring` and `damper` are the tilt's, the
/// same about both axes of the fixed frame.
#[derive(Debug, Clone, PartialEq)]
pub struct HubTilt {
    pub coordinates: [u32; 2],
    pub inertia: Scalar,
    pub spring: Scalar,
    pub damper: Scalar,
    pub span: Span,
    pub line: usize,
    pub col: usize,
    pub text: String,
}

/// `rotor: N blades` and the hub: the file is a rotor of N copies of the
/// blade. Its conditions of [`Member::Every`] terms hold on every blade;
/// a condition that names a blade (`w'[1]`) or a hub coordinate is one
/// row of the rotor (one per blade when its blade quantities carry no
/// index: `w' - teeter = 0` is each blade's).
#[derive(Debug, Clone, PartialEq)]
pub struct Rotor {
    pub blades: u32,
    pub hub: Vec<HubCoordinate>,
    pub translation: Option<HubTranslation>,
    /// Tilts of the fixed frame (`hub tilt`), whose two components are hub
    /// coordinates.
    pub tilts: Vec<HubTilt>,
    /// The hub coordinate that is the hub's rotation about the shaft
    /// (`hub rotation`), if any (index into [`Self::hub`]).
    pub rotation: Option<u32>,
    /// Blades' own parameter values (`blade 3: c_lag = 0`), in source order.
    pub differ: Vec<BladeValue>,
    pub span: Span,
    pub line: usize,
}

/// One blade's own value of a parameter: `blade K: NAME = VALUE`. The
/// blade's conditions and loads take `value` for parameter `param` there;
/// the other blades keep the parameter's.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeValue {
    /// The blade, from 0 (the text's `blade 3` is 2).
    pub blade: u32,
    /// The parameter (index into [`Program::params`]).
    pub param: usize,
    /// Its value there: numbers and parameters.
    pub value: Scalar,
    pub span: Span,
    pub line: usize,
    pub col: usize,
    pub text: String,
}

/// A compiled `.aux` text.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// The rotor it declares, if any.
    pub rotor: Option<Rotor>,
    pub params: Vec<Param>,
    /// Joints, in source order.
    pub joints: Vec<Joint>,
    pub conditions: Vec<Condition>,
    /// Distributed loads (`along span:`), in source order.
    pub distributed: Vec<Distributed>,
    /// Non-fatal findings.
    pub warnings: Vec<crate::Diagnostic>,
}

impl Rotor {
    /// The names of its hub coordinates, then of its translations, in the
    /// order of [`Member::Hub`].
    pub fn hub_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.hub.iter().map(|h| h.name.clone()).collect();
        v.extend(self.translation.iter().flat_map(|t| t.names.clone()));
        v
    }
}

impl Program {
    pub fn param_names(&self) -> Vec<String> {
        self.params.iter().map(|p| p.name.clone()).collect()
    }
    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }
}
