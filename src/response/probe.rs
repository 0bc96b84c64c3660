//! Probes of a response: one field quantity or resultant at one station
//! (`phi@x=L`, `dot(w)@x=0.5*L`, `M_eta@x=0`), read off q, q̇ and q̈ by its
//! basis row (Eqs. 9, 11–14), the same row a condition on it would have.
//! On a rotor ([`Probe::on_rotor`]) a probe is blade k's (`w[2]@x=L`, its
//! row in blade k's block of the rotor's q) or a hub coordinate's (`x_h`,
//! `dot(teeter)`: that coordinate itself).

use crate::constraints::assemble::{quantity_row, snap_to_joint};
use crate::constraints::{Member, Quantity, QuantityKind, Side};
use crate::study::Study;
use faer::c64;

/// A compiled probe against a study's model.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// The name it was written with (`phi@x=L`): its column name.
    pub name: String,
    pub quantity: Quantity,
    /// The station (m); 0 for a hub coordinate.
    pub x: f64,
    /// Whose quantity: the blade's ([`Member::Every`]), blade k of a rotor,
    /// or hub coordinate k of a rotor.
    pub member: Member,
    /// Its SI unit (a hub translation's in m, another hub coordinate's as
    /// declared: `(hub)`).
    pub unit: String,
    /// The basis row of the quantity at x (time order 0), over the q of
    /// what it probes (a blade's, or a rotor's).
    row: Vec<f64>,
}

/// Why a probe cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProbeError {
    /// The text is not a probe (located diagnostics).
    #[error("probe `{name}`: {}", .diagnostics.0.first().map(|d| d.message.as_str()).unwrap_or("not a probe"))]
    Syntax { name: String, diagnostics: auxblade_grammar::Diagnostics },
    /// The station is not on the blade or not finite.
    #[error("probe `{name}`: station x = {x} is outside the blade [0, {length}]")]
    Station { name: String, x: f64, length: f64 },
    /// A plain quantity at a joint that releases it.
    #[error("probe `{name}`: `{quantity}` jumps at the joint at x = {x}: write inboard(...), outboard(...) or jump(...)")]
    Ambiguous { name: String, quantity: String, x: f64 },
    /// A side of a joint (`jump`, `inboard`, `outboard`) where no joint
    /// releases the quantity.
    #[error("probe `{name}`: no joint releases {quantity} at x = {x}, so it has no sides: write it plainly, or put the probe at the joint's station")]
    NoJoint { name: String, quantity: String, x: f64 },
    /// The basis cannot give the quantity.
    #[error("probe `{name}`: {message}")]
    Basis { name: String, message: String },
}

impl ProbeError {
    /// The probe's name.
    pub fn name(&self) -> &str {
        match self {
            ProbeError::Syntax { name, .. }
            | ProbeError::Station { name, .. }
            | ProbeError::Ambiguous { name, .. }
            | ProbeError::NoJoint { name, .. }
            | ProbeError::Basis { name, .. } => name,
        }
    }
}

impl Probe {
    /// Compile `text` (`Q@x=X`) against `study`: X may use L and the set's
    /// parameters, at their bound values.
    #[cfg(feature = "text")]
    pub fn new(study: &Study, text: &str) -> Result<Probe, ProbeError> {
        let name = text.trim().to_string();
        let names: Vec<String> = study.set.params.iter().map(|p| p.name.clone()).collect();
        let p =
            auxblade_grammar::compile_probe(text, &names).map_err(|diagnostics| ProbeError::Syntax { name: name.clone(), diagnostics })?;
        let x = p.station.eval(&study.params, &crate::constraints::station_values(study.model.blade(), study.system.omega));
        Probe::at(study, &name, p.quantity, x)
    }

    /// The probe of `quantity` at station `x` (m), named `name`.
    pub fn at(study: &Study, name: &str, quantity: Quantity, x: f64) -> Result<Probe, ProbeError> {
        let (name, p) = (
            name.to_string(),
            auxblade_grammar::ir::Probe { quantity, station: auxblade_grammar::ir::Scalar::Num(x), member: Member::Every },
        );
        let model = &study.model;
        let blade = model.blade();
        let length = blade.length;
        if !x.is_finite() || x < -1e-12 * length || x > length * (1.0 + 1e-12) {
            return Err(ProbeError::Station { name, x, length });
        }
        let x = snap_to_joint(model, x.clamp(0.0, length));
        let tol = 1e-12 * length;
        let here: Vec<_> = model.basis.releases().iter().filter(|r| (r.station - x).abs() <= tol).collect();
        let base = Quantity { t_order: 0, side: Side::Plain, ..p.quantity };
        match (p.quantity.kind, p.quantity.side) {
            (QuantityKind::Field(f), Side::Plain) if here.iter().any(|r| r.field == f && r.order() == p.quantity.x_order as usize) => {
                return Err(ProbeError::Ambiguous { name, quantity: base.to_string(), x });
            }
            (_, Side::Plain) => {}
            // A field's sides need a joint of that field there (the joint's
            // function reaches its derivatives too); a resultant's, any joint.
            (QuantityKind::Field(f), _) if !here.iter().any(|r| r.field == f) => {
                return Err(ProbeError::NoJoint { name, quantity: base.to_string(), x });
            }
            (_, _) if here.is_empty() => return Err(ProbeError::NoJoint { name, quantity: base.to_string(), x }),
            _ => {}
        }
        let mut row = vec![0.0; model.n()];
        quantity_row(model, Quantity { t_order: 0, ..p.quantity }, x, &mut row)
            .map_err(|message| ProbeError::Basis { name: name.clone(), message })?;
        Ok(Probe { name, quantity: p.quantity, x, member: Member::Every, unit: p.quantity.unit(), row })
    }

    /// Compile `text` against `rotor`: `Q[k]@x=X` is blade k's, `Q@x=X`
    /// every blade's (one probe per blade, named `Q[k]@x=X`), and a hub
    /// coordinate stands alone (`x_h`, `dot(teeter)`).
    #[cfg(feature = "text")]
    pub fn on_rotor(rotor: &crate::rotor::Rotor, text: &str) -> Result<Vec<Probe>, ProbeError> {
        let study = &rotor.blade;
        let name = text.trim().to_string();
        let names: Vec<String> = study.set.params.iter().map(|p| p.name.clone()).collect();
        let hub = rotor.hub_names();
        let p = auxblade_grammar::compile_probe_on(text, &names, Some((rotor.blades as u32, &hub)))
            .map_err(|diagnostics| ProbeError::Syntax { name: name.clone(), diagnostics })?;
        let (nb, n) = (study.system.n(), rotor.n());
        match p.member {
            Member::Hub(k) => {
                let mut row = vec![0.0; n];
                row[rotor.blades * nb + k as usize] = 1.0;
                let translation = k as usize >= rotor.hub.len();
                let unit = if translation {
                    Quantity { kind: QuantityKind::Field(crate::constraints::Field::W), x_order: 0, ..p.quantity }.unit()
                } else {
                    p.quantity.unit()
                };
                Ok(vec![Probe { name, quantity: p.quantity, x: 0.0, member: p.member, unit, row }])
            }
            member => {
                let x = p.station.eval(&study.params, &crate::constraints::station_values(study.model.blade(), study.system.omega));
                let blades: Vec<usize> = match member {
                    Member::Blade(k) => vec![k as usize],
                    _ => (0..rotor.blades).collect(),
                };
                let at = text.split_once('@').map_or("", |(_, at)| at.trim());
                blades
                    .into_iter()
                    .map(|k| {
                        let name = match member {
                            Member::Blade(_) => name.clone(),
                            _ => format!("{}@{at}", p.quantity.name_of(Member::Blade(k as u32), &hub)),
                        };
                        let mut probe = Probe::at(study, &name, p.quantity, x)?;
                        let mut row = vec![0.0; n];
                        row[k * nb..(k + 1) * nb].copy_from_slice(&probe.row);
                        probe.row = row;
                        probe.member = Member::Blade(k as u32);
                        Ok(probe)
                    })
                    .collect()
            }
        }
    }

    /// Its value in the time domain: the row times q, q̇ or q̈ by its time
    /// order.
    pub fn value(&self, q: &[f64], v: &[f64], acc: &[f64]) -> f64 {
        let by = match self.quantity.t_order {
            0 => q,
            1 => v,
            _ => acc,
        };
        self.row.iter().zip(by).map(|(a, b)| a * b).sum()
    }

    /// Its complex amplitude at forcing frequency ω from the amplitude X of
    /// q: (iω)^k · row·X, k its time order.
    pub fn amplitude(&self, x: &[c64], omega: f64) -> c64 {
        let base: c64 = self.row.iter().zip(x).map(|(a, b)| b * *a).sum();
        (0..self.quantity.t_order).fold(base, |acc, _| acc * c64::new(0.0, omega))
    }
}
