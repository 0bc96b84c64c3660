//! The right-hand sides of a response: f̃(t) of Eq. (17) and r(t) of Eq. (2)
//! for loads and conditions whose constant part depends on time `t` or on
//! the forcing frequency `omega` (docs/response.md).
//!
//! [`assemble`](fn@crate::constraints::assemble) writes f̃ and r at t = 0 and ω = 0. A
//! [`Forcing`] keeps, for every time-dependent load, its target row s at
//! its station (f̃(t) = f̃_const + Σ rest(t)·s, Eq. 16), for every
//! time-dependent condition its row index and divisor (r_i(t) =
//! −rest(t)/divisor), and for every distributed load its quadrature points
//! (Eq. 15). Evaluating it at a new t never assembles again: its cost is
//! one coefficient evaluation per time-dependent term, plus one per
//! quadrature point of a distributed load that depends on time.

use crate::constraints::assemble::{snap_to_joint, span_points, ConditionRows};
use crate::constraints::{blade_values, station_values, BladeSym, BladeValues, Coef, ConditionKind};
use crate::study::Study;

/// A time-dependent load: rest(t) times its target row.
#[derive(Debug, Clone)]
struct TimeLoad {
    rest: Coef,
    symbols: BladeValues,
    target: Vec<f64>,
}

/// A time-dependent right-hand side of constraint row `row`.
#[derive(Debug, Clone)]
struct TimeRow {
    rest: Coef,
    symbols: BladeValues,
    row: usize,
    divisor: f64,
}

/// A time-dependent distributed load: its points (symbols at x, weight,
/// target row at x).
#[derive(Debug, Clone)]
struct TimeDistributed {
    value: Coef,
    points: Vec<(BladeValues, f64, Vec<f64>)>,
}

/// f̃(t) and r(t) of a study.
#[derive(Debug, Clone)]
pub struct Forcing {
    /// The time-independent part of f̃.
    f_const: Vec<f64>,
    /// The time-independent part of r.
    r_const: Vec<f64>,
    loads: Vec<TimeLoad>,
    rows: Vec<TimeRow>,
    distributed: Vec<TimeDistributed>,
    params: Vec<f64>,
}

impl Forcing {
    /// The forcing of `study`: f̃ and r of its system with their
    /// time-dependent parts split off.
    pub fn new(study: &Study) -> Result<Forcing, String> {
        let (model, set, sys, params) = (&study.model, &study.set, &study.system, &study.params);
        let blade = model.blade();
        let omega = sys.omega;
        let mut f_const = sys.f.clone();
        let mut r_const = sys.r.clone();
        let mut loads = Vec::new();
        let mut rows = Vec::new();
        for (ci, c) in set.conditions.iter().enumerate() {
            if !c.rest_uses_time {
                continue;
            }
            let x = c.station.eval(params, &station_values(blade, omega));
            let x = snap_to_joint(model, x.clamp(0.0, blade.length));
            let symbols = blade_values(blade, omega, x);
            let rest0 = c.rest.eval(params, &symbols);
            match c.kind {
                ConditionKind::Load { .. } => {
                    let target = ConditionRows::at(model, c, x)?.target;
                    for (f, s) in f_const.iter_mut().zip(&target) {
                        *f -= rest0 * s;
                    }
                    loads.push(TimeLoad { rest: c.rest.clone(), symbols, target });
                }
                ConditionKind::Constraint => {
                    // A dropped row has no index: nothing to drive.
                    if let Some(row) = sys.row_condition.iter().position(|&k| k == ci) {
                        let divisor = sys.row_divisor[row];
                        r_const[row] = 0.0;
                        rows.push(TimeRow { rest: c.rest.clone(), symbols, row, divisor });
                    }
                }
                // A rotor's row never reaches a blade's system.
                ConditionKind::Combination { .. } => {}
            }
        }
        let mut distributed = Vec::new();
        for d in set.distributed.iter().filter(|d| d.uses_time) {
            let points: Vec<_> = span_points(model, d)?.into_iter().map(|(x, w, row)| (blade_values(blade, omega, x), w, row)).collect();
            for (bv, w, row) in &points {
                let p = w * d.value.eval(params, bv);
                for (f, s) in f_const.iter_mut().zip(row) {
                    *f -= p * s;
                }
            }
            distributed.push(TimeDistributed { value: d.value.clone(), points });
        }
        Ok(Forcing { f_const, r_const, loads, rows, distributed, params: params.clone() })
    }

    /// The constant forcing of `sys`: its f̃ and r, nothing in time (a
    /// rotor's, whose blades' loads are constant).
    pub fn constant(sys: &crate::constraints::System) -> Forcing {
        Forcing {
            f_const: sys.f.clone(),
            r_const: sys.r.clone(),
            loads: Vec::new(),
            rows: Vec::new(),
            distributed: Vec::new(),
            params: Vec::new(),
        }
    }

    /// True when nothing depends on time: f̃ and r are constant.
    pub fn is_constant(&self) -> bool {
        self.loads.is_empty() && self.rows.is_empty() && self.distributed.is_empty()
    }

    /// N and Nλ.
    pub fn sizes(&self) -> (usize, usize) {
        (self.f_const.len(), self.r_const.len())
    }

    /// f̃(t) and r(t) at time `t` (s) and forcing frequency `forcing`
    /// (rad/s), written into `f` (N) and `r` (Nλ).
    pub fn eval(&self, t: f64, forcing: f64, f: &mut [f64], r: &mut [f64]) {
        f.copy_from_slice(&self.f_const);
        r.copy_from_slice(&self.r_const);
        let set_time = |bv: &BladeValues| {
            let mut bv = *bv;
            bv[BladeSym::T.index()] = t;
            bv[BladeSym::Forcing.index()] = forcing;
            bv
        };
        for l in &self.loads {
            let v = l.rest.eval(&self.params, &set_time(&l.symbols));
            for (fi, si) in f.iter_mut().zip(&l.target) {
                *fi += v * si;
            }
        }
        for row in &self.rows {
            r[row.row] = -row.rest.eval(&self.params, &set_time(&row.symbols)) / row.divisor;
        }
        for d in &self.distributed {
            for (bv, w, s) in &d.points {
                let v = w * d.value.eval(&self.params, &set_time(bv));
                for (fi, si) in f.iter_mut().zip(s) {
                    *fi += v * si;
                }
            }
        }
    }

    /// The rows whose right-hand side depends on time (indices into r).
    pub fn driven_rows(&self) -> Vec<usize> {
        self.rows.iter().map(|r| r.row).collect()
    }
}
