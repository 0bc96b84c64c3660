//! Rust code generation from the IR: what `constraint!` emits.
//!
//! Every coefficient, station and constant term becomes a plain Rust `fn`
//! over the parameter values `p` and the blade symbols `b`, so the emitted
//! code has no parser and no expression interpreter. Kept here, beside the
//! IR, so that the proc-macro (`auxblade-macros`) and `auxblade codegen`
//! print the same code, as pest keeps its generator apart from its derive.

use crate::ir::{BinOp, BladeSym, Body, ConditionKind, Field, Func, JointKind, NExpr, Program, Quantity, QuantityKind, Scalar, Side};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// Why a rotor's text (`rotor: N blades`) has no generated code: the code
/// is one blade's [`ConstraintSet`](../../auxblade/constraints/struct.ConstraintSet.html).
pub const ROTOR_TEXT_ONLY: &str = "a rotor (`rotor: N blades`) is read from its text at run time (ConstraintSet::from_text, then auxblade::rotor::Rotor::from_study); generated code holds one blade's conditions";

pub fn float(v: f64) -> TokenStream {
    if v.is_nan() {
        quote!(::core::f64::NAN)
    } else if v == f64::INFINITY {
        quote!(::core::f64::INFINITY)
    } else if v == f64::NEG_INFINITY {
        quote!(::core::f64::NEG_INFINITY)
    } else {
        let l = Literal::f64_suffixed(v);
        quote!(#l)
    }
}

/// A [`Scalar`] as a Rust expression over `p: &[f64]` and `b: &BladeValues`
/// (the code of the same tree as an expression without quantities).
pub fn scalar_tokens(s: &Scalar) -> TokenStream {
    nexpr_tokens(&NExpr::of_scalar(s))
}

/// A [`NExpr`] as a Rust expression over `p`, `b` and the quantity values
/// `q`.
pub fn nexpr_tokens(e: &NExpr) -> TokenStream {
    match e {
        NExpr::Num(v) => float(*v),
        NExpr::Param(i) => quote!(p[#i]),
        NExpr::Blade(bs) => {
            let i = bs.index();
            quote!(b[#i])
        }
        NExpr::Q(k) => quote!(q[#k]),
        NExpr::Azimuth { offset, .. } => {
            let (i, o) = (BladeSym::Azimuth.index(), float(*offset));
            quote!((b[#i] + #o))
        }
        NExpr::Neg(a) => {
            let a = nexpr_tokens(a);
            quote!((-(#a)))
        }
        NExpr::Bin(op, a, b) => {
            let (a, b) = (nexpr_tokens(a), nexpr_tokens(b));
            match op {
                BinOp::Add => quote!((#a + #b)),
                BinOp::Sub => quote!((#a - #b)),
                BinOp::Mul => quote!((#a * #b)),
                BinOp::Div => quote!((#a / #b)),
                BinOp::Pow => quote!(f64::powf(#a, #b)),
            }
        }
        NExpr::Call(f, a) => {
            let a = nexpr_tokens(a);
            func_tokens(*f, a)
        }
        NExpr::Table(a, p) => {
            let a = nexpr_tokens(a);
            let pts = p.iter().map(|(x, y)| {
                let (x, y) = (float(*x), float(*y));
                quote!((#x, #y))
            });
            quote!(::auxblade::constraints::table(&[#(#pts),*], #a))
        }
    }
}

fn func_tokens(f: Func, a: TokenStream) -> TokenStream {
    match f {
        Func::Sin => quote!(f64::sin(#a)),
        Func::Cos => quote!(f64::cos(#a)),
        Func::Tan => quote!(::auxblade::constraints::checked_tan(#a)),
        Func::Sqrt => quote!(f64::sqrt(#a)),
        Func::Exp => quote!(f64::exp(#a)),
        Func::Ln => quote!(f64::ln(#a)),
        Func::Abs => quote!(f64::abs(#a)),
        Func::Sign => quote!(::auxblade::constraints::sign(#a)),
    }
}

fn field_tokens(f: Field) -> TokenStream {
    let f = match f {
        Field::V => quote!(V),
        Field::W => quote!(W),
        Field::Phi => quote!(Phi),
        Field::U => quote!(U),
    };
    quote!(::auxblade::constraints::Field::#f)
}

fn quantity_tokens(q: &Quantity) -> TokenStream {
    let kind = match q.kind {
        QuantityKind::Field(f) => {
            let f = field_tokens(f);
            quote!(::auxblade::constraints::QuantityKind::Field(#f))
        }
        QuantityKind::MEta => quote!(::auxblade::constraints::QuantityKind::MEta),
        QuantityKind::MZeta => quote!(::auxblade::constraints::QuantityKind::MZeta),
        QuantityKind::MX => quote!(::auxblade::constraints::QuantityKind::MX),
        QuantityKind::Hub => quote!(::auxblade::constraints::QuantityKind::Hub),
    };
    let (x, t) = (q.x_order, q.t_order);
    let side = match q.side {
        Side::Plain => quote!(Plain),
        Side::Inboard => quote!(Inboard),
        Side::Outboard => quote!(Outboard),
        Side::Jump => quote!(Jump),
    };
    quote!(::auxblade::constraints::Quantity { kind: #kind, x_order: #x, t_order: #t, side: ::auxblade::constraints::Side::#side })
}

/// `(quantity, coefficient)` pairs of `terms`, each coefficient a function
/// `coef` emits.
fn term_tokens(
    terms: &[crate::ir::Term],
    coef: &mut impl FnMut(&Scalar, &mut Vec<TokenStream>) -> TokenStream,
    fns: &mut Vec<TokenStream>,
) -> Vec<TokenStream> {
    terms
        .iter()
        .map(|t| {
            let q = quantity_tokens(&t.quantity);
            let f = coef(&t.coef, fns);
            quote!((#q, #f))
        })
        .collect()
}

/// The Rust code building the `ConstraintSet` for `program`.
pub fn emit(program: &Program, src: &str, name: &str) -> TokenStream {
    let mut fns = Vec::new();
    let mut n_fn = 0usize;
    let mut coef = |s: &Scalar, fns: &mut Vec<TokenStream>| -> TokenStream {
        let id = format_ident!("__aux_coef_{}", n_fn);
        n_fn += 1;
        let e = scalar_tokens(s);
        fns.push(quote! {
            #[allow(unused_variables, clippy::all)]
            fn #id(p: &[f64], b: &::auxblade::constraints::BladeValues) -> f64 { #e }
        });
        quote!(::auxblade::constraints::Coef::Native(#id))
    };
    let index = crate::LineIndex::new(src);
    let params = program.params.iter().map(|p| {
        let n = &p.name;
        let d = match p.default {
            Some(v) => {
                let v = float(v);
                quote!(::core::option::Option::Some(#v))
            }
            None => quote!(::core::option::Option::None),
        };
        let line = index.line(p.span.start);
        let unit = match p.unit {
            Some(crate::ir::Unit::Deg) => quote!(::core::option::Option::Some(::auxblade::constraints::Unit::Deg)),
            Some(crate::ir::Unit::Rad) => quote!(::core::option::Option::Some(::auxblade::constraints::Unit::Rad)),
            None => quote!(::core::option::Option::None),
        };
        quote!(::auxblade::constraints::ParamSpec { name: ::std::string::String::from(#n), default: #d, unit: #unit, line: #line })
    });
    let params: Vec<_> = params.collect();
    let mut conds = Vec::new();
    for c in &program.conditions {
        let kind = match c.kind {
            ConditionKind::Constraint => quote!(::auxblade::constraints::ConditionKind::Constraint),
            ConditionKind::Load { target } => {
                let t = quantity_tokens(&target);
                quote!(::auxblade::constraints::ConditionKind::Load { target: #t })
            }
            ConditionKind::Combination { rate } => {
                let r = format_ident!("{}", format!("{rate:?}"));
                quote!(::auxblade::constraints::ConditionKind::Combination { rate: ::auxblade::constraints::Rate::#r })
            }
        };
        let station_uses = c.station.uses_params();
        let station = coef(&c.station, &mut fns);
        let Body::Linear { terms, rest } = &c.body;
        let terms = term_tokens(terms, &mut coef, &mut fns);
        let rest_uses_time = rest.uses_time() || c.nonlinear.as_ref().is_some_and(|n| n.residual.uses_time());
        let rest = coef(rest, &mut fns);
        let nonlinear = match &c.nonlinear {
            None => quote!(::core::option::Option::None),
            Some(n) => {
                let nl_fn = |e: &NExpr, fns: &mut Vec<TokenStream>| -> TokenStream {
                    let id = format_ident!("__aux_nl_{}", fns.len());
                    let body = nexpr_tokens(e);
                    fns.push(quote! {
                        #[allow(unused_variables, clippy::all)]
                        fn #id(p: &[f64], b: &::auxblade::constraints::BladeValues, q: &[f64]) -> f64 { #body }
                    });
                    quote!(::auxblade::constraints::NCoef::Native(#id))
                };
                let qs: Vec<_> = n.quantities.iter().map(quantity_tokens).collect();
                let residual = nl_fn(&n.residual, &mut fns);
                let jac: Vec<_> = n.jacobian.iter().map(|j| nl_fn(j, &mut fns)).collect();
                quote!(::core::option::Option::Some(::auxblade::constraints::CompiledNonlinear {
                    quantities: ::std::vec![#(#qs),*],
                    residual: #residual,
                    jacobian: ::std::vec![#(#jac),*],
                }))
            }
        };
        let (line, col, s0, s1, text) = (c.line, c.col, c.span.start, c.span.end, &c.text);
        conds.push(quote! {
            ::auxblade::constraints::CompiledCondition {
                kind: #kind,
                station: #station,
                station_uses_params: #station_uses,
                terms: ::std::vec![#(#terms),*],
                rest: #rest,
                rest_uses_time: #rest_uses_time,
                nonlinear: #nonlinear,
                origin: ::auxblade::constraints::Origin {
                    line: #line, col: #col, span: (#s0, #s1), text: ::std::string::String::from(#text),
                },
            }
        });
    }
    let mut joints = Vec::new();
    for j in &program.joints {
        let station_uses = j.station.uses_params();
        let station = coef(&j.station, &mut fns);
        let kind = match j.kind {
            JointKind::FlapHinge => quote!(FlapHinge),
            JointKind::LagHinge => quote!(LagHinge),
            JointKind::PitchJoint => quote!(PitchJoint),
            JointKind::Release => quote!(Release),
        };
        let field = field_tokens(j.field);
        let (line, col, s0, s1, text) = (j.line, j.col, j.span.start, j.span.end, &j.text);
        joints.push(quote! {
            ::auxblade::constraints::CompiledJoint {
                kind: ::auxblade::constraints::JointKind::#kind,
                field: #field,
                station: #station,
                station_uses_params: #station_uses,
                origin: ::auxblade::constraints::Origin {
                    line: #line, col: #col, span: (#s0, #s1), text: ::std::string::String::from(#text),
                },
            }
        });
    }
    let mut distributed = Vec::new();
    for d in &program.distributed {
        let t = quantity_tokens(&d.target);
        let uses_time = d.value.uses_time();
        let value = coef(&d.value, &mut fns);
        let terms = term_tokens(&d.terms, &mut coef, &mut fns);
        let knots = d.knots().into_iter().map(float);
        let (line, col, s0, s1, text) = (d.line, d.col, d.span.start, d.span.end, &d.text);
        distributed.push(quote! {
            ::auxblade::constraints::CompiledDistributed {
                target: #t,
                terms: ::std::vec![#(#terms),*],
                knots: ::std::vec![#(#knots),*],
                value: #value,
                uses_time: #uses_time,
                origin: ::auxblade::constraints::Origin {
                    line: #line, col: #col, span: (#s0, #s1), text: ::std::string::String::from(#text),
                },
            }
        });
    }
    quote! {
        #(#fns)*
        ::auxblade::constraints::ConstraintSet {
            name: ::std::string::String::from(#name),
            source: ::std::sync::Arc::from(#src),
            params: ::std::vec![#(#params),*],
            joints: ::std::vec![#(#joints),*],
            conditions: ::std::vec![#(#conds),*],
            distributed: ::std::vec![#(#distributed),*],
            rotor: ::core::option::Option::None,
        }
    }
}
