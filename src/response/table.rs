//! One definition of each response table: its columns, each with a name,
//! a unit and what it is read from ([`Source`]). The command line's CSV
//! and JSON and Python's dictionaries of `simulate` and `respond` are all
//! derived from these lists, so a column is named, ordered and labelled in
//! one place.
//!
//! - a time history ([`history`]): t, the probes, q, λ, of a blade or a
//!   rotor ([`Names`]);
//! - a harmonic response ([`harmonic`]): the probes, then λ, complex
//!   amplitudes per forcing frequency or harmonic ([`amplitudes`]).
//!
//! Units: t in s, a probe in its quantity's unit ([`Quantity::unit`](auxblade_grammar::ir::Quantity::unit)),
//! q in the units of its basis function's coefficient ([`Q_UNIT`]), λ the
//! reaction work-conjugate to its condition ([`LAMBDA_UNIT`]).

use crate::response::{Harmonic, Probe, TimeHistory};
use crate::study::Study;
use faer::c64;

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The time of the kept step (s).
    Time,
    /// Probe `i`, in the order given.
    Probe(usize),
    /// Generalized coordinate `i` of q (Eq. 10's order).
    Coordinate(usize),
    /// Multiplier `i` of λ (the reactions, in row order).
    Multiplier(usize),
}

/// One column of a response table.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Its name: `t`, the probe as written (`w@x=L`), `q_w1`,
    /// `lambda@3:1`.
    pub name: String,
    /// Its SI unit.
    pub unit: String,
    pub source: Source,
}

/// The unit of a generalized coordinate: the coefficient of its basis
/// function (Eq. 19: x for the slope coordinate, cantilever modes and
/// torsion sines normalised as docs/blade.md gives them).
pub const Q_UNIT: &str = "generalized";

/// The unit of a multiplier: the reaction work-conjugate to its
/// condition, J per unit of the condition (N for a condition on w, N m for
/// one on w' or φ).
pub const LAMBDA_UNIT: &str = "J per unit of its condition";

/// The names of what a response's q and λ columns hold: a blade study's
/// ([`Study::coordinate_names`], [`Study::multiplier_names`]) or a
/// rotor's ([`crate::rotor::Rotor::coordinate_names`],
/// [`crate::rotor::Rotor::multiplier_names`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Names {
    pub coordinates: Vec<String>,
    pub multipliers: Vec<String>,
}

impl Names {
    /// A blade study's.
    pub fn of(study: &Study) -> Names {
        Names { coordinates: study.coordinate_names(), multipliers: study.multiplier_names() }
    }

    /// A rotor's.
    pub fn of_rotor(rotor: &crate::rotor::Rotor) -> Result<Names, crate::rotor::RotorError> {
        Ok(Names { coordinates: rotor.coordinate_names()?, multipliers: rotor.multiplier_names() })
    }
}

fn coordinates_and_multipliers(names: &Names, with_q: bool) -> Vec<Column> {
    let q_names = if with_q { names.coordinates.clone() } else { Vec::new() };
    let q = q_names.into_iter().enumerate().map(|(i, name)| Column { name, unit: Q_UNIT.into(), source: Source::Coordinate(i) });
    let lambda = names.multipliers.iter().cloned().enumerate().map(|(i, name)| Column {
        name,
        unit: LAMBDA_UNIT.into(),
        source: Source::Multiplier(i),
    });
    q.chain(lambda).collect()
}

fn probe_columns(probes: &[Probe]) -> impl Iterator<Item = Column> + '_ {
    probes.iter().enumerate().map(|(i, p)| Column { name: p.name.clone(), unit: p.unit.clone(), source: Source::Probe(i) })
}

/// The columns of a time history: t, the probes, q, then λ, of what
/// `names` names.
pub fn history(names: &Names, probes: &[Probe]) -> Vec<Column> {
    let t = Column { name: "t".into(), unit: "s".into(), source: Source::Time };
    std::iter::once(t).chain(probe_columns(probes)).chain(coordinates_and_multipliers(names, true)).collect()
}

impl Column {
    /// Its value at kept step `k` of `h`.
    pub fn at(&self, h: &TimeHistory, k: usize) -> f64 {
        match self.source {
            Source::Time => h.t[k],
            Source::Probe(i) => h.probes[i][k],
            Source::Coordinate(i) => h.q[k][i],
            Source::Multiplier(i) => h.lambda[k][i],
        }
    }

    /// Its complex amplitude in `h` (q(t) = Re(X e^{iωt})); `probes` are
    /// those the columns were made from. Time has none (0).
    pub fn amplitude(&self, probes: &[Probe], h: &Harmonic) -> c64 {
        match self.source {
            Source::Time => c64::new(0.0, 0.0),
            Source::Probe(i) => probes[i].amplitude(&h.q, h.omega),
            Source::Coordinate(i) => h.q[i],
            Source::Multiplier(i) => h.lambda[i],
        }
    }
}

/// The columns of a harmonic response: the probes, then λ.
pub fn harmonic(study: &Study, probes: &[Probe]) -> Vec<Column> {
    probe_columns(probes).chain(coordinates_and_multipliers(&Names::of(study), false)).collect()
}

/// The harmonic response's columns with their amplitudes over `results`.
pub fn harmonic_table(study: &Study, probes: &[Probe], results: &[Harmonic]) -> Vec<(Column, Vec<c64>)> {
    let columns = harmonic(study, probes);
    let values = amplitudes(&columns, probes, results);
    columns.into_iter().zip(values).collect()
}

/// Each column's amplitudes over `results`, [`clean`](crate::response::harmonic::clean)ed.
pub fn amplitudes(columns: &[Column], probes: &[Probe], results: &[Harmonic]) -> Vec<Vec<c64>> {
    columns.iter().map(|c| crate::response::harmonic::clean(&results.iter().map(|h| c.amplitude(probes, h)).collect::<Vec<_>>())).collect()
}
