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
