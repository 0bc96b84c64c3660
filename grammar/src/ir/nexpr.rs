//! The expression tree of nonlinear conditions and loads (paper Sec. II.B;
//! docs/response.md, "Nonlinear conditions and loads").
//!
//! A nonlinear condition C(Q_1, …, Q_m, t) = 0, or a nonlinear load
//! `load on Q = g(Q_1, …, Q_m, t)`, is an [`NExpr`] over the field
//! quantities Q_k at its station (each a row of the basis times q, q̇ or
//! q̈): numbers, parameters, blade symbols, the Q_k and functions of them.
//! This module holds the tree, its construction with the constant folding
//! of [`Scalar`], its evaluation, its rendering in the language's syntax,
//! and its value at Q = 0, the linearization point (the right-hand side
//! −C(0, t) of the linearized row). [`Nonlinear`] holds a residual with its
//! Jacobian ∂C/∂Q_k, which `crate::jacobian` derives. The code the macro
//! emits evaluates the same trees.

use super::{binop, fmt_num, fold_bin, BinOp, BladeSym, Func, Quantity, Scalar};
use std::fmt;

/// An expression over numbers, parameters, blade symbols and field
/// quantities (by index into [`Nonlinear::quantities`]).
#[derive(Debug, Clone, PartialEq)]
pub enum NExpr {
    Num(f64),
    Param(usize),
    Blade(BladeSym),
    /// The k-th quantity's value.
    Q(usize),
    Neg(Box<NExpr>),
    Bin(BinOp, Box<NExpr>, Box<NExpr>),
    Call(Func, Box<NExpr>),
    /// `table(arg, x_1, y_1, …)` ([`super::table`]); its argument holds no
    /// field quantity (the lowering refuses one).
    Table(Box<NExpr>, Vec<(f64, f64)>),
    /// A blade's azimuth, as [`Scalar::Azimuth`].
    Azimuth {
        blade: u32,
        offset: f64,
    },
}

/// A nonlinear body: the residual (a condition's LHS − RHS, or a load's
/// value) and its Jacobian, one entry per quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Nonlinear {
    pub quantities: Vec<Quantity>,
    pub residual: NExpr,
    /// ∂residual/∂Q_k, k in the order of `quantities`.
    pub jacobian: Vec<NExpr>,
}

impl NExpr {
    /// The same tree, node for node (no folding): for rendering and code
    /// generation of a [`Scalar`].
    pub fn of_scalar(s: &Scalar) -> NExpr {
        match s {
            Scalar::Num(v) => NExpr::Num(*v),
            Scalar::Param(i) => NExpr::Param(*i),
            Scalar::Blade(b) => NExpr::Blade(*b),
            Scalar::Neg(a) => NExpr::Neg(Box::new(NExpr::of_scalar(a))),
            Scalar::Bin(op, a, b) => NExpr::Bin(*op, Box::new(NExpr::of_scalar(a)), Box::new(NExpr::of_scalar(b))),
            Scalar::Call(f, a) => NExpr::Call(*f, Box::new(NExpr::of_scalar(a))),
            Scalar::Table(a, p) => NExpr::Table(Box::new(NExpr::of_scalar(a)), p.clone()),
            Scalar::Azimuth { blade, offset } => NExpr::Azimuth { blade: *blade, offset: *offset },
        }
    }

    /// The same tree with the smart constructors' folding.
    pub fn from_scalar(s: &Scalar) -> NExpr {
        match s {
            Scalar::Num(v) => NExpr::Num(*v),
            Scalar::Param(i) => NExpr::Param(*i),
            Scalar::Blade(b) => NExpr::Blade(*b),
            Scalar::Neg(a) => NExpr::negate(NExpr::from_scalar(a)),
            Scalar::Bin(op, a, b) => NExpr::bin(*op, NExpr::from_scalar(a), NExpr::from_scalar(b)),
            Scalar::Call(f, a) => NExpr::call(*f, NExpr::from_scalar(a)),
            Scalar::Table(a, p) => NExpr::Table(Box::new(NExpr::from_scalar(a)), p.clone()),
            Scalar::Azimuth { blade, offset } => NExpr::Azimuth { blade: *blade, offset: *offset },
        }
    }

    /// Evaluate with parameters, blade symbols and quantity values.
    pub fn eval(&self, params: &[f64], blade: &[f64; BladeSym::COUNT], q: &[f64]) -> f64 {
        match self {
            NExpr::Num(v) => *v,
            NExpr::Param(i) => params[*i],
            NExpr::Blade(b) => blade[b.index()],
            NExpr::Q(k) => q[*k],
            NExpr::Neg(a) => -a.eval(params, blade, q),
            NExpr::Bin(op, a, b) => binop(*op, a.eval(params, blade, q), b.eval(params, blade, q)),
            NExpr::Call(f, a) => f.apply(a.eval(params, blade, q)),
            NExpr::Table(a, p) => super::table(p, a.eval(params, blade, q)),
            NExpr::Azimuth { offset, .. } => blade[BladeSym::Azimuth.index()] + offset,
        }
    }

    /// True when the expression reads a quantity.
    pub fn uses_quantity(&self) -> bool {
        match self {
            NExpr::Q(_) => true,
            NExpr::Num(_) | NExpr::Param(_) | NExpr::Blade(_) | NExpr::Azimuth { .. } => false,
            NExpr::Neg(a) | NExpr::Call(_, a) | NExpr::Table(a, _) => a.uses_quantity(),
            NExpr::Bin(_, a, b) => a.uses_quantity() || b.uses_quantity(),
        }
    }

    /// True when it depends on `t` or `omega`.
    pub fn uses_time(&self) -> bool {
        match self {
            NExpr::Blade(b) => b.is_time(),
            NExpr::Num(_) | NExpr::Param(_) | NExpr::Q(_) | NExpr::Azimuth { .. } => false,
            NExpr::Neg(a) | NExpr::Call(_, a) | NExpr::Table(a, _) => a.uses_time(),
            NExpr::Bin(_, a, b) => a.uses_time() || b.uses_time(),
        }
    }

    /// The expression with every quantity set to 0, as a [`Scalar`]
    /// (constant-folded): the linearization point of `--linearize`.
    pub fn at_zero(&self) -> Scalar {
        match self {
            NExpr::Num(v) => Scalar::Num(*v),
            NExpr::Param(i) => Scalar::Param(*i),
            NExpr::Blade(b) => Scalar::Blade(*b),
            NExpr::Q(_) => Scalar::Num(0.0),
            NExpr::Neg(a) => Scalar::negate(a.at_zero()),
            NExpr::Bin(op, a, b) => Scalar::bin(*op, a.at_zero(), b.at_zero()),
            NExpr::Call(f, a) => Scalar::call(*f, a.at_zero()),
            NExpr::Table(a, p) => Scalar::table(a.at_zero(), p.clone()),
            NExpr::Azimuth { blade, offset } => Scalar::Azimuth { blade: *blade, offset: *offset },
        }
    }

    // Smart constructors with constant folding (as Scalar's).
    pub fn negate(a: NExpr) -> NExpr {
        match a {
            NExpr::Num(v) => NExpr::Num(-v),
            NExpr::Neg(x) => *x,
            a => NExpr::Neg(Box::new(a)),
        }
    }
    pub fn bin(op: BinOp, a: NExpr, b: NExpr) -> NExpr {
        fold_bin(
            op,
            a,
            b,
            NExpr::Num,
            NExpr::negate,
            |a| if let NExpr::Num(v) = a { Some(*v) } else { None },
            |op, a, b| NExpr::Bin(op, Box::new(a), Box::new(b)),
        )
    }
    pub fn call(f: Func, a: NExpr) -> NExpr {
        match a {
            NExpr::Num(v) => NExpr::Num(f.apply(v)),
            a => NExpr::Call(f, Box::new(a)),
        }
    }

    fn prec(&self) -> u8 {
        match self {
            NExpr::Bin(BinOp::Add | BinOp::Sub, ..) => 1,
            NExpr::Bin(BinOp::Mul | BinOp::Div, ..) => 2,
            NExpr::Neg(_) => 3,
            NExpr::Num(v) if *v < 0.0 => 3,
            NExpr::Bin(BinOp::Pow, ..) => 4,
            _ => 5,
        }
    }

    /// Render with parameter and quantity names, in the language's syntax.
    pub fn display<'a>(&'a self, names: &'a [String], quantities: &'a [Quantity]) -> NExprDisplay<'a> {
        NExprDisplay { e: self, names, quantities }
    }
}

pub struct NExprDisplay<'a> {
    e: &'a NExpr,
    names: &'a [String],
    quantities: &'a [Quantity],
}

impl fmt::Display for NExprDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (names, quantities) = (self.names, self.quantities);
        let sub = |e: &NExpr| -> String { NExprDisplay { e, names, quantities }.to_string() };
        let child = |f: &mut fmt::Formatter<'_>, c: &NExpr, min: u8| -> fmt::Result {
            if c.prec() < min {
                write!(f, "({})", sub(c))
            } else {
                write!(f, "{}", sub(c))
            }
        };
        match self.e {
            NExpr::Num(v) => f.write_str(&fmt_num(*v)),
            NExpr::Param(i) => f.write_str(self.names.get(*i).map(String::as_str).unwrap_or("?")),
            NExpr::Blade(b) => f.write_str(b.name()),
            NExpr::Azimuth { blade, .. } if *blade == super::Azimuth::EVERY => f.write_str("psi"),
            NExpr::Azimuth { blade, .. } => write!(f, "psi[{}]", blade + 1),
            NExpr::Q(k) => match self.quantities.get(*k) {
                Some(q) => write!(f, "{q}"),
                None => f.write_str("?"),
            },
            NExpr::Neg(a) => {
                f.write_str("-")?;
                child(f, a, 4)
            }
            // a + -b reads a - b.
            NExpr::Bin(BinOp::Add, a, b) if matches!(**b, NExpr::Neg(_)) => {
                let NExpr::Neg(inner) = &**b else { unreachable!() };
                child(f, a, 1)?;
                f.write_str(" - ")?;
                child(f, inner, 2)
            }
            NExpr::Bin(op, a, b) => {
                let p = self.e.prec();
                let (lmin, rmin) = match op {
                    BinOp::Pow => (5, 4),
                    _ => (p, p + 1),
                };
                child(f, a, lmin)?;
                match op {
                    BinOp::Pow => f.write_str("^")?,
                    op => write!(f, " {} ", op.symbol())?,
                }
                child(f, b, rmin)
            }
            NExpr::Call(func, a) => write!(f, "{}({})", func.name(), sub(a)),
            NExpr::Table(a, p) => {
                write!(f, "table({}", sub(a))?;
                for (x, y) in p {
                    write!(f, ", {}, {}", fmt_num(*x), fmt_num(*y))?;
                }
                f.write_str(")")
            }
        }
    }
}
