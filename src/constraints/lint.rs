//! The two-places lint. A root spring or damper must
//! act twice to reproduce Table 1: in the energy (`spring k on Q`, C̃ = C +
//! k s sᵀ) and through its natural condition (`M_x - k*phi = 0`, Eq. 29) as a
//! constraint. Written only in the natural condition it gives wrong physics
//! (93 rad/s instead of 114.8 in Table 1's case) that drifts as coordinates
//! are added; written only as a load it converges, but more slowly.

use super::{blade_values, station_values, CompiledCondition, ConditionKind, ConstraintSet, Origin, Quantity, QuantityKind};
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
