//! The rotor a conditions text declares (`rotor: N blades`,
//! [`crate::constraints::RotorSpec`]), evaluated at the blade study's
//! parameter values and rotor speed: its hub coordinates and the rows
//! between its blades and the hub, as a [`Rotor`].

use super::tilt::{self, Sampled};
use super::{Condition, Differ, HubCoordinate, HubTilt, HubTranslation, Load, Rate, Rotor, RotorError, Term};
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
        let tilts: Vec<HubTilt> = spec
            .tilts
            .iter()
            .map(|t| {
                let v = |c: &crate::constraints::Coef| c.eval(params, &at);
                HubTilt { coordinates: t.coordinates, inertia: v(&t.inertia), damper: v(&t.damper), spring: v(&t.spring) }
            })
            .collect();
        let (mut conditions, mut loads) = (Vec::new(), Vec::new());
        // Constraint rows whose coefficients turn with the rotor, by their
        // place among `conditions`, held as a set (`tilt::span`).
        let mut turning: Vec<(usize, &Origin, Sampled)> = Vec::new();
        for row in &spec.rows {
            let located = |why: String| RotorError::Row { origin: row.origin.clone(), why };
            let azimuth = row.terms.iter().any(|(_, _, c)| c.uses_azimuth()) || row.rest.uses_azimuth();
            let (terms, rest, sampled) = if azimuth || row.terms.iter().any(|(m, _, _)| tilt_term(&tilts, *m)) {
                let mut s = Sampled::new();
                let mut rests = Vec::with_capacity(tilt::SAMPLES);
                for j in 0..tilt::SAMPLES {
                    let (t, r) = terms(&study, row, tilt::sample(j)).map_err(located)?;
                    s.push(&tilts, omega, &t, tilt::sample(j));
                    rests.push(r);
                }
                let r0 = rests[0];
                if rests.iter().any(|r| (r - r0).abs() > 1e-9 * r0.abs().max(1.0)) {
                    return Err(located(
                        "its right-hand side turns with the rotor: a rotor's condition between blades and the hub is homogeneous (= 0)"
                            .into(),
                    ));
                }
                match tilt::derotate(&s) {
                    Some(t) => (t, r0, None),
                    None => (Vec::new(), r0, Some(s)),
                }
            } else {
                let (t, r) = terms(&study, row, 0.0).map_err(located)?;
                (t, r, None)
            };
            match row.kind {
                ConditionKind::Combination { rate } => {
                    if sampled.is_some() {
                        return Err(located(TURNS.into()));
                    }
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
                    if let Some(s) = sampled {
                        turning.push((conditions.len(), &row.origin, s));
                    }
                    conditions.push(Condition { terms });
                }
                ConditionKind::Load { .. } => return Err(located("a load on a rotor's quantity".into())),
            }
        }
        if !turning.is_empty() {
            let rows: Vec<Sampled> = turning.iter_mut().map(|(_, _, s)| std::mem::replace(s, Sampled::new())).collect();
            let Some(basis) = tilt::span(&rows) else {
                let origin = turning[0].1.clone();
                return Err(RotorError::Row { origin, why: TURNS.into() });
            };
            for ((at, _, _), terms) in turning.iter().zip(basis) {
                conditions[*at] = Condition { terms };
            }
        }
        // A massless, undamped tilt component that no row reaches (η of a
        // two-bladed rotor's, whose blades sit at azimuths 0 and π) is
        // held at zero by its spring: a row says so, since a coordinate
        // with neither mass nor a row has no motion of its own.
        let named = |j: usize, conditions: &[Condition]| {
            let on = |terms: &[(f64, Term)]| terms.iter().any(|(_, t)| matches!(t, Term::Hub { coordinate, .. } if *coordinate == j));
            conditions.iter().any(|c| on(&c.terms)) || loads.iter().any(|l: &Load| on(&l.terms))
        };
        for t in tilts.iter().filter(|t| t.inertia == 0.0 && t.damper == 0.0) {
            let [a, b] = t.coordinates;
            for (j, other) in [(a, b), (b, a)] {
                if !named(j, &conditions) && named(other, &conditions) {
                    conditions.push(Condition { terms: vec![(1.0, Term::Hub { coordinate: j, t_order: 0 })] });
                }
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
        Ok(Rotor { blade: study, blades: spec.blades, hub, translation, tilts, rotation: spec.rotation, conditions, loads, differ })
    }
}

/// Why a row in `psi` is refused.
const TURNS: &str = "its coefficients turn with the rotor: in the turning frame it is periodic in time, which one constant system cannot hold. A tilt's components enter together, as `theta_1c*cos(psi) + theta_1s*sin(psi)`; a condition over several blades' azimuths comes with its partner (one in cos, one in sin), as a set that is constant in the turning frame";

/// Whether member `m` is a tilt's component.
fn tilt_term(tilts: &[HubTilt], m: Member) -> bool {
    matches!(m, Member::Hub(k) if tilts.iter().any(|t| t.coordinates.contains(&(k as usize))))
}

/// The terms of `row` at its station and at hub azimuth `alpha` (rad;
/// `psi[k]` is α + 2πk/N), and its rest (its right-hand side moved over,
/// or a combination's rate).
fn terms(study: &Study, row: &RotorRow, alpha: f64) -> Result<(Vec<(f64, Term)>, f64), String> {
    let (params, omega, blade) = (&study.params, study.system.omega, &study.blade);
    let x = row.station.eval(params, &station_values(blade, omega));
    if !(x.is_finite() && (0.0..=blade.length).contains(&x)) {
        return Err(format!("its station x = {x} is outside the blade [0, {}]", blade.length));
    }
    let mut symbols = blade_values(blade, omega, x);
    symbols[crate::constraints::BladeSym::Azimuth.index()] = alpha;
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
