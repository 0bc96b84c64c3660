//! The rotor a conditions text declares (`rotor: N blades`,
//! [`crate::constraints::RotorSpec`]), evaluated at the blade study's
//! parameter values and rotor speed: its hub coordinates and the rows
//! between its blades and the hub, as a [`Rotor`].

use super::{Condition, Differ, HubCoordinate, HubTranslation, Load, Rate, Rotor, RotorError, Term};
use crate::constraints::{blade_values, station_values, ConditionKind, Member, Origin, QuantityKind, RotorRow};
use crate::Study;

impl Rotor {
    /// The rotor `study`'s conditions declare ([`crate::constraints::ConstraintSet::rotor`]):
    /// N copies of the study's blade, the declared hub coordinates, and
    /// each rotor row at its station, its coefficients evaluated at the
    /// study's parameter values and rotor speed. A set that declares no
    /// rotor is [`RotorError::NoRotor`].
    pub fn from_study(study: Study) -> Result<Rotor, RotorError> {
        let spec = study.set.rotor.clone().ok_or(RotorError::NoRotor)?;
        let (params, omega) = (&study.params, study.system.omega);
        let at = station_values(&study.blade, omega);
        let translation = spec.translation.as_ref().map(|t| {
            let v = |c: &[crate::constraints::Coef; 2]| [c[0].eval(params, &at), c[1].eval(params, &at)];
            HubTranslation { names: t.names.clone(), mass: v(&t.mass), damper: v(&t.damper), spring: v(&t.spring) }
        });
        let hub = spec
            .hub
            .iter()
            .map(|h| {
                let v = |c: &crate::constraints::Coef| c.eval(params, &at);
                let hc = HubCoordinate { name: h.name.clone(), inertia: v(&h.inertia), damper: v(&h.damper), spring: v(&h.spring) };
                if [hc.inertia, hc.damper, hc.spring].iter().all(|v| v.is_finite() && *v >= 0.0) {
                    Ok(hc)
                } else {
                    Err(RotorError::HubProperty { name: hc.name })
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        let (mut conditions, mut loads) = (Vec::new(), Vec::new());
        for row in &spec.rows {
            let located = |why: String| RotorError::Row { origin: row.origin.clone(), why };
            let (terms, rest) = terms(&study, row).map_err(located)?;
            match row.kind {
                ConditionKind::Combination { rate } => {
                    let rate = match rate {
                        crate::constraints::Rate::Spring => Rate::Spring,
                        crate::constraints::Rate::Damper => Rate::Damper,
                        crate::constraints::Rate::Mass => Rate::Mass,
                    };
                    if !(rest.is_finite() && rest >= 0.0) {
                        return Err(located(format!("its rate must be finite and ≥ 0, found {rest}")));
                    }
                    loads.push(Load { rate, value: rest, terms });
                }
                ConditionKind::Constraint => {
                    if rest != 0.0 {
                        return Err(located(format!(
                            "its right-hand side is {rest}: a rotor's condition between blades and the hub is homogeneous (= 0)"
                        )));
                    }
                    conditions.push(Condition { terms });
                }
                ConditionKind::Load { .. } => return Err(located("a load on a rotor's quantity".into())),
            }
        }
        let mut differ: Vec<Differ> = Vec::new();
        for d in &spec.differ {
            let value = d.value.eval(params, &at);
            let name = study.set.params[d.param].name.clone();
            if !value.is_finite() {
                return Err(RotorError::Row {
                    origin: d.origin.clone(),
                    why: format!("blade {}'s `{name}` is not finite ({value})", d.blade + 1),
                });
            }
            match differ.iter_mut().find(|x| x.blade == d.blade) {
                Some(x) => x.values.push((name, value)),
                None => differ.push(Differ { blade: d.blade, values: vec![(name, value)] }),
            }
        }
        Ok(Rotor { blade: study, blades: spec.blades, hub, translation, conditions, loads, differ })
    }
}

/// The terms of `row` at its station, and its rest (its right-hand side
/// moved over, or a combination's rate).
fn terms(study: &Study, row: &RotorRow) -> Result<(Vec<(f64, Term)>, f64), String> {
    let (params, omega, blade) = (&study.params, study.system.omega, &study.blade);
    let x = row.station.eval(params, &station_values(blade, omega));
    if !(x.is_finite() && (0.0..=blade.length).contains(&x)) {
        return Err(format!("its station x = {x} is outside the blade [0, {}]", blade.length));
    }
    let symbols = blade_values(blade, omega, x);
    let mut out = Vec::with_capacity(row.terms.len());
    for (member, quantity, coef) in &row.terms {
        let c = coef.eval(params, &symbols);
        if !c.is_finite() {
            return Err(format!("the coefficient of `{quantity}` is not finite ({c})"));
        }
        let term = match (*member, quantity.kind) {
            (Member::Hub(k), QuantityKind::Hub) => Term::Hub { coordinate: k as usize, t_order: quantity.t_order },
            (Member::Blade(k), _) => Term::Blade { blade: k as usize, quantity: *quantity, x },
            _ => return Err(format!("`{quantity}` names neither a blade nor a hub coordinate")),
        };
        out.push((c, term));
    }
    let rest = row.rest.eval(params, &symbols);
    Ok((out, rest))
}

impl crate::constraints::RotorSpec {
    /// Where rotor condition `i` ([`Rotor::conditions`]) of the rotor built
    /// from this spec came from.
    pub fn condition_origin(&self, i: usize) -> Option<&Origin> {
        self.rows.iter().filter(|r| r.kind == ConditionKind::Constraint).nth(i).map(|r| &r.origin)
    }
    /// Where rotor load `i` ([`Rotor::loads`]) came from.
    pub fn load_origin(&self, i: usize) -> Option<&Origin> {
        self.rows.iter().filter(|r| matches!(r.kind, ConditionKind::Combination { .. })).nth(i).map(|r| &r.origin)
    }
}
