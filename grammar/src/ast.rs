//! Typed syntax tree. Every node carries the [`Span`] of its source text.

use crate::span::Span;

/// A parsed `.aux` file: its lines, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct File {
    pub items: Vec<Item>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// `param NAME [= EXPR]`
    Param(ParamDecl),
    /// `at x = EXPR:`, opening a block.
    At(AtHeader),
    /// `along span:`, opening a block of distributed loads.
    Along(Span),
    /// A condition or load statement.
    Statement(Statement),
    /// `rotor: N blades`: the file is a rotor of N copies of the blade.
    Rotor(RotorDecl),
    /// `hub coordinate NAME[: inertia I, spring K, damper C]`.
    Hub(HubDecl),
    /// `hub translation X, Y[: mass MX, MY; spring KX, KY; damper CX, CY]`.
    Translation(TranslationDecl),
    /// `hub tilt C, S[: inertia I, spring K, damper C]`.
    Tilt(TiltDecl),
    /// `blade K: NAME = VALUE, …`: blade K's own parameter values.
    Blade(BladeDecl),
}

/// `blade K: NAME = VALUE[, NAME = VALUE]`.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeDecl {
    /// K as written (from 1; overflow is reported when lowering).
    pub blade: Option<u32>,
    /// The span of K.
    pub count: Span,
    /// Each parameter with its value and the span of `NAME = VALUE`.
    pub values: Vec<(Ident, Expr, Span)>,
    pub span: Span,
}

/// `rotor: N blades`.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorDecl {
    /// N as written (0 and overflow are reported when lowering).
    pub blades: Option<u32>,
    /// The span of N.
    pub count: Span,
    pub span: Span,
}

/// A property of a hub coordinate: `inertia I`, `spring K`, `damper C`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HubOption {
    Inertia,
    Spring,
    Damper,
}

impl HubOption {
    pub fn name(self) -> &'static str {
        match self {
            HubOption::Inertia => "inertia",
            HubOption::Spring => "spring",
            HubOption::Damper => "damper",
        }
    }
}

/// `hub coordinate NAME[: OPTION VALUE, …]`, or `hub rotation NAME[: …]`.
#[derive(Debug, Clone, PartialEq)]
pub struct HubDecl {
    pub name: Ident,
    /// `hub rotation`: the hub's rotation about the shaft (shaft torsion).
    pub rotation: bool,
    pub options: Vec<(HubOption, Expr, Span)>,
    pub span: Span,
}

/// A property of the hub's translations, one value per direction:
/// `mass MX, MY`, `spring KX, KY`, `damper CX, CY`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairOption {
    Mass,
    Spring,
    Damper,
}

impl PairOption {
    pub fn name(self) -> &'static str {
        match self {
            PairOption::Mass => "mass",
            PairOption::Spring => "spring",
            PairOption::Damper => "damper",
        }
    }
}

/// `hub translation X, Y[: OPTION VX, VY; …]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TranslationDecl {
    pub names: [Ident; 2],
    pub options: Vec<(PairOption, Expr, Expr, Span)>,
    pub span: Span,
}

/// `hub tilt C, S[: OPTION VALUE, …]`: a tilt of the fixed frame by its
/// cosine and sine components, one value of each option for both.
#[derive(Debug, Clone, PartialEq)]
pub struct TiltDecl {
    pub names: [Ident; 2],
    pub options: Vec<(HubOption, Expr, Span)>,
    pub span: Span,
}

/// `[k]` after a quantity: of blade k (from 1), with its span.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BladeIndex {
    /// k as written; None when it overflows (reported when lowering) or
    /// is the letter `k` ([`Self::every`]).
    pub k: Option<u32>,
    /// `[k]` with the letter k: every blade's, as a quantity without an
    /// index.
    pub every: bool,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ParamDecl {
    pub name: Ident,
    pub default: Option<Expr>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct AtHeader {
    pub station: Expr,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Statement {
    pub kind: StatementKind,
    pub span: Span,
}

/// The field quantity a load acts on: `v`, `w''`, `phi`, `jump(w')`, ...
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    pub name: Ident,
    pub primes: u32,
    /// `jump(...)`, `inboard(...)` or `outboard(...)` around it.
    pub side: crate::ir::Side,
    /// `[k]`: of blade k of a rotor.
    pub blade: Option<BladeIndex>,
    pub span: Span,
}

/// An option of a joint statement: `spring K`, `damper C`, `moment M`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointOption {
    Spring,
    Damper,
    Moment,
}

#[derive(Debug, Clone, PartialEq)]
pub enum StatementKind {
    /// `EXPR = EXPR`
    Constraint { lhs: Expr, rhs: Expr },
    /// `spring K on Q` ≡ `load on Q = -K*Q`
    Spring { rate: Expr, target: Target },
    /// `damper C on Q` ≡ `load on Q = -C*dot(Q)`
    Damper { rate: Expr, target: Target },
    /// `mass M on Q` ≡ `load on Q = -M*ddot(Q)`
    Mass { rate: Expr, target: Target },
    /// `spring K on S`, `damper C on S`, `mass M on S` with S a linear
    /// combination of quantities (`v'[1] - v'[2]`): the energy ½K·S²
    /// (of S's rate for a damper, kinetic for a mass). Rotors only.
    OnCombination { word: crate::ir::Rate, rate: Expr, on: Expr },
    /// `load on Q = EXPR`: virtual work EXPR·δQ.
    Load { target: Target, value: Expr },
    /// `flap hinge`, `lag hinge`, `pitch joint`, with options.
    Joint { kind: crate::ir::JointKind, options: Vec<(JointOption, Expr, Span)> },
    /// `release Q`: the plain form of a joint.
    Release { target: Target },
}

pub use crate::ir::BinOp;

/// The unit of a literal (defined in the IR, which builds without the
/// parser).
pub use crate::ir::Unit;

#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A literal, with its optional unit (already converted: `deg` → radians).
    Number {
        value: f64,
        unit: Option<Unit>,
    },
    /// A name with optional x-derivative primes: `d3`, `w''`.
    Name {
        ident: Ident,
        primes: u32,
        /// `[k]`: of blade k of a rotor.
        blade: Option<BladeIndex>,
    },
    Neg(Box<Expr>),
    Binary {
        op: BinOp,
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    /// `f(args)`, including `dot(E)` and `ddot(E)`.
    Call {
        func: Ident,
        args: Vec<Expr>,
    },
    /// `( E )`, kept so printing round-trips.
    Paren(Box<Expr>),
}
