//! The lints of a conditions file: the two-places lint ([`two_places`])
//! and bare angles ([`bare_angles`]).
//!
//! The two-places lint. A root spring or damper must
//! act twice to reproduce Table 1: in the energy (`spring k on Q`, C̃ = C +
//! k s sᵀ) and through its natural condition (`M_x - k*phi = 0`, Eq. 29) as a
//! constraint. Written only in the natural condition it gives wrong physics
//! (93 rad/s instead of 114.8 in Table 1's case) that drifts as coordinates
//! are added; written only as a load it converges, but more slowly.

use super::{blade_values, station_values, Coef, CompiledCondition, ConditionKind, ConstraintSet, Origin, Quantity, QuantityKind};
use crate::model::Blade;

/// What the lint found.
#[derive(Debug, Clone, PartialEq)]
pub enum Lint {
    /// A natural condition holds `rate·Q` (or `rate·dot(Q)`) but no spring
    /// (or damper) on Q acts at its station. A warning.
    NaturalOnly { constraint: Origin, quantity: Quantity, rate: f64, station: f64 },
    /// A spring or damper on Q whose rate differs from the one its natural
    /// condition holds. A warning naming both.
    RatesDiffer { constraint: Origin, load: Origin, quantity: Quantity, in_constraint: f64, in_load: f64 },
    /// A spring or damper that acts only as a load. A note.
    LoadOnly { load: Origin, quantity: Quantity, station: f64 },
    /// A natural condition at the root or the tip whose spring or damper
    /// term has the sign of one that pushes rather than resists, against
    /// the right-hand resultants (M_x = GJ·φ′, M_zeta = EI·v″,
    /// M_eta = −EI·w″). `expected` is the condition as Eq. (29) writes it
    /// for the load's rate (`M_x - k*phi = 0` at the root). A warning.
    SignsDisagree { constraint: Origin, load: Origin, quantity: Quantity, resultant: QuantityKind, station: f64, expected: String },
}

/// The resultant whose natural condition a spring on `q` enters, and the
/// sign s of its definition by the field (R = s·EI·q′: +1 for M_x = GJ·φ′
/// and M_zeta = EI·v″, −1 for M_eta = −EI·w″).
fn partner(q: &Quantity) -> Option<(QuantityKind, f64)> {
    use auxblade_grammar::ir::Field;
    match (q.kind, q.x_order) {
        (QuantityKind::Field(Field::Phi), 0) => Some((QuantityKind::MX, 1.0)),
        (QuantityKind::Field(Field::V), 1) => Some((QuantityKind::MZeta, 1.0)),
        (QuantityKind::Field(Field::W), 1) => Some((QuantityKind::MEta, -1.0)),
        _ => None,
    }
}

fn resultant_name(r: QuantityKind) -> &'static str {
    match r {
        QuantityKind::MX => "M_x",
        QuantityKind::MZeta => "M_zeta",
        _ => "M_eta",
    }
}

/// The sign the term `rate`·Q must have against its resultant R (the
/// ratio of their coefficients in the condition) at the root (`at_root`)
/// or the tip. At the root the blade's section balances the spring:
/// EI·q′(0) = k·q(0), so R = s·k·Q and the condition is R − s·k·Q = 0; at
/// the tip the outward normal turns: R + s·k·Q = 0 (Eq. 29).
fn expected_ratio(s: f64, rate: f64, at_root: bool) -> f64 {
    if at_root {
        -s * rate
    } else {
        s * rate
    }
}

/// The marker that silences [`Lint::NaturalOnly`] on a line where a
/// natural-condition-only term is intended.
pub const ALLOW_NATURAL_ONLY: &str = "allow(natural-only)";

fn is_resultant(q: &Quantity) -> bool {
    matches!(q.kind, QuantityKind::MEta | QuantityKind::MZeta | QuantityKind::MX)
}

/// The rate of a spring/damper-like load on its own quantity: `spring k on
/// Q` is a load −k·Q on Q (and `damper c on Q` −c·dot(Q)).
fn load_rate(c: &CompiledCondition, k: &[f64]) -> Option<(Quantity, f64)> {
    let ConditionKind::Load { target } = c.kind else { return None };
    match c.terms.as_slice() {
        [(q, _)] if q.kind == target.kind && q.x_order == target.x_order && q.t_order <= 1 => Some((*q, -k[0])),
        _ => None,
    }
}

/// Run the lint on `set` with parameter values `params` on `blade` at rotor
/// speed `omega`.
pub fn two_places(set: &ConstraintSet, params: &[f64], blade: &Blade, omega: f64) -> Vec<Lint> {
    let sv = station_values(blade, omega);
    let eval = |c: &CompiledCondition| {
        let x = c.station.eval(params, &sv).clamp(0.0, blade.length);
        let bv = blade_values(blade, omega, x);
        let k: Vec<f64> = c.terms.iter().map(|(_, coef)| coef.eval(params, &bv)).collect();
        (x, k)
    };
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * blade.length.max(1.0);
    let loads: Vec<(Quantity, f64, f64, &Origin)> = set
        .conditions
        .iter()
        .filter_map(|c| {
            let (x, k) = eval(c);
            // A zero rate (a damper at its default 0) acts nowhere.
            load_rate(c, &k).filter(|(_, r)| *r != 0.0).map(|(q, r)| (q, r, x, &c.origin))
        })
        .collect();
    let line_allows = |o: &Origin| set.source.lines().nth(o.line.saturating_sub(1)).is_some_and(|l| l.contains(ALLOW_NATURAL_ONLY));
    let mut out = Vec::new();
    let mut matched = vec![false; loads.len()];
    for c in set.conditions.iter().filter(|c| c.kind == ConditionKind::Constraint) {
        if !c.terms.iter().any(|(q, _)| is_resultant(q)) {
            continue;
        }
        let (x, k) = eval(c);
        for ((q, _), &kq) in c.terms.iter().zip(&k) {
            if is_resultant(q) || kq == 0.0 || q.t_order > 1 || !c.terms.iter().any(|(p, _)| p.t_order == 0 && is_resultant(p)) {
                continue;
            }
            let found = loads.iter().enumerate().find(|(_, (lq, _, lx, _))| lq == q && same(*lx, x));
            match found {
                Some((i, (_, rate, _, load))) => {
                    matched[i] = true;
                    let ends = (same(x, 0.0), same(x, blade.length));
                    let resultant = partner(q).and_then(|(r, s)| {
                        let a = c.terms.iter().zip(&k).find(|((p, _), _)| p.kind == r && p.t_order == 0 && p.side == q.side)?;
                        Some((r, *a.1, s))
                    });
                    if let (Some((r, a, s)), true) = (resultant, ends.0 || ends.1) {
                        let want = expected_ratio(s, *rate, ends.0);
                        if a != 0.0 && (kq / a).signum() != want.signum() {
                            let sym = if q.t_order == 1 { "c" } else { "k" };
                            let sign = if want < 0.0 { '-' } else { '+' };
                            out.push(Lint::SignsDisagree {
                                constraint: c.origin.clone(),
                                load: (*load).clone(),
                                quantity: *q,
                                resultant: r,
                                station: x,
                                expected: format!("{} {sign} {sym}*{q} = 0", resultant_name(r)),
                            });
                            continue;
                        }
                    }
                    if (rate.abs() - kq.abs()).abs() > 1e-9 * rate.abs().max(kq.abs()) {
                        out.push(Lint::RatesDiffer {
                            constraint: c.origin.clone(),
                            load: (*load).clone(),
                            quantity: *q,
                            in_constraint: kq.abs(),
                            in_load: *rate,
                        });
                    }
                }
                None if !line_allows(&c.origin) => {
                    out.push(Lint::NaturalOnly { constraint: c.origin.clone(), quantity: *q, rate: kq.abs(), station: x });
                }
                None => {}
            }
        }
    }
    for (i, (q, _, x, load)) in loads.iter().enumerate() {
        if !matched[i] {
            out.push(Lint::LoadOnly { load: (*load).clone(), quantity: *q, station: *x });
        }
    }
    out
}

/// A parameter declared without a unit whose value, more than a full turn
/// (|v| > 2π), is the argument of `sin`, `cos` or `tan`: read as radians,
/// `param d3 = 30` in `sin(d3)` is 30 rad, where 30° was likely meant.
#[derive(Debug, Clone, PartialEq)]
pub struct BareAngle {
    /// The parameter (index into [`ConstraintSet::params`]) and its value.
    pub param: usize,
    pub value: f64,
    /// The first condition or load that takes it in a trigonometric
    /// function.
    pub origin: Origin,
}

/// The parameters of [`BareAngle`] in `set` at values `params`, each once.
pub fn bare_angles(set: &ConstraintSet, params: &[f64]) -> Vec<BareAngle> {
    use auxblade_grammar::ir::{Func, Scalar};
    use std::f64::consts::TAU;
    fn in_trig(s: &Scalar, inside: bool, out: &mut Vec<usize>) {
        match s {
            Scalar::Param(i) if inside => out.push(*i),
            Scalar::Num(_) | Scalar::Param(_) | Scalar::Blade(_) | Scalar::Azimuth { .. } => {}
            Scalar::Neg(a) | Scalar::Table(a, _) => in_trig(a, inside, out),
            Scalar::Bin(_, a, b) => {
                in_trig(a, inside, out);
                in_trig(b, inside, out);
            }
            Scalar::Call(f, a) => in_trig(a, inside || matches!(f, Func::Sin | Func::Cos | Func::Tan), out),
        }
    }
    let mut out: Vec<BareAngle> = Vec::new();
    let coefs =
        set.conditions.iter().flat_map(|c| c.terms.iter().map(|(_, k)| k).chain([&c.rest, &c.station]).map(move |k| (k, &c.origin)));
    for (coef, origin) in coefs.chain(set.distributed.iter().map(|d| (&d.value, &d.origin))) {
        let Coef::Ir(s) = coef else { continue };
        let mut found = Vec::new();
        in_trig(s, false, &mut found);
        for i in found {
            let v = params.get(i).copied().unwrap_or(f64::NAN);
            if set.params[i].unit.is_none() && v.abs() > TAU && !out.iter().any(|b| b.param == i) {
                out.push(BareAngle { param: i, value: v, origin: origin.clone() });
            }
        }
    }
    out
}
