//! The exact symbolic Jacobian of nonlinear conditions and loads
//! (docs/response.md, "Residual and exact Jacobian").
//!
//! For a residual C(Q_1, …, Q_m, t), an IR tree [`NExpr`] over the field
//! quantities Q_k at its station, this module derives every ∂C/∂Q_k by the
//! chain rule with the tree's constant folding, once, at compile time. The
//! runtime forms the rows J1 = ∂C/∂q = Σ_k ∂C/∂Q_k g_k over the Q_k of q
//! and J2 = ∂C/∂q̇ likewise over those of q̇, g_k the basis row of Q_k. At
//! Q = 0 the derivatives are the coefficients of the linearization: the
//! rows R1 and R2 of a condition (Eq. 2), the rate terms of a load
//! (Eq. 16). This module has no parser and no linear algebra.

use crate::ir::{BinOp, Func, NExpr, Nonlinear, Quantity};

/// A nonlinear body from its residual: every ∂residual/∂Q_k, k in the
/// order of `quantities`.
pub fn nonlinear(quantities: Vec<Quantity>, residual: NExpr) -> Nonlinear {
    let jacobian = (0..quantities.len()).map(|k| derivative(&residual, k)).collect();
    Nonlinear { quantities, residual, jacobian }
}

fn mul(a: NExpr, b: NExpr) -> NExpr {
    NExpr::bin(BinOp::Mul, a, b)
}

/// ∂e/∂Q_k by the chain rule. d|u| = sign(u) du (0 at u = 0, the
/// subgradient the linearization about rest uses); d(u^v) = v u^(v−1)
/// du + u^v ln(u) dv (the second term only where v reads Q_k).
pub fn derivative(e: &NExpr, k: usize) -> NExpr {
    use NExpr::*;
    match e {
        // A table's argument holds no field quantity (the lowering refuses one).
        Num(_) | Param(_) | Blade(_) | Azimuth { .. } | Table(..) => Num(0.0),
        Q(j) => Num(if *j == k { 1.0 } else { 0.0 }),
        Neg(a) => NExpr::negate(derivative(a, k)),
        Bin(op, a, b) => {
            let (da, db) = (derivative(a, k), derivative(b, k));
            let (a, b) = ((**a).clone(), (**b).clone());
            match op {
                BinOp::Add => NExpr::bin(BinOp::Add, da, db),
                BinOp::Sub => NExpr::bin(BinOp::Sub, da, db),
                BinOp::Mul => NExpr::bin(BinOp::Add, mul(da, b), mul(a, db)),
                BinOp::Div => {
                    // (a/b)' = a'/b − a b'/b²
                    let first = NExpr::bin(BinOp::Div, da, b.clone());
                    let second = NExpr::bin(BinOp::Div, mul(a, db), NExpr::bin(BinOp::Pow, b, Num(2.0)));
                    NExpr::bin(BinOp::Sub, first, second)
                }
                BinOp::Pow => {
                    let power = mul(mul(b.clone(), NExpr::bin(BinOp::Pow, a.clone(), NExpr::bin(BinOp::Sub, b.clone(), Num(1.0)))), da);
                    if b.uses_quantity() {
                        let exp = mul(mul(NExpr::bin(BinOp::Pow, a.clone(), b), NExpr::call(Func::Ln, a)), db);
                        NExpr::bin(BinOp::Add, power, exp)
                    } else {
                        power
                    }
                }
            }
        }
        Call(f, a) => {
            let da = derivative(a, k);
            if da == Num(0.0) {
                return Num(0.0);
            }
            let u = (**a).clone();
            let outer = match f {
                Func::Sin => NExpr::call(Func::Cos, u),
                Func::Cos => NExpr::negate(NExpr::call(Func::Sin, u)),
                Func::Tan => NExpr::bin(BinOp::Add, Num(1.0), NExpr::bin(BinOp::Pow, NExpr::call(Func::Tan, u), Num(2.0))),
                Func::Sqrt => NExpr::bin(BinOp::Div, Num(0.5), NExpr::call(Func::Sqrt, u)),
                Func::Exp => NExpr::call(Func::Exp, u),
                Func::Ln => NExpr::bin(BinOp::Div, Num(1.0), u),
                Func::Abs => NExpr::call(Func::Sign, u),
                Func::Sign => Num(0.0),
            };
            mul(outer, da)
        }
    }
}
