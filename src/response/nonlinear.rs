//! Conditions and loads nonlinear in field quantities in the time response
//! (docs/response.md, "Nonlinear conditions").
//!
//! The assembled [`System`](crate::constraints::System) holds their
//! linearization about Q = 0 (∂C/∂Q_k at 0 in the rows, or in Ã, B̃, C̃
//! for a load; C at Q = 0 in r or f̃). Each step of
//! [`Stepper`](super::Stepper) adds what the linearization leaves out:
//!
//! - a load `load on Q = g(Q_1..Q_m, t)` adds the force
//!   [g(Q) − g(0) − Σ ∂g/∂Q_k(0) Q_k]·s, s the row of its target;
//! - a condition C(Q, t) = 0 replaces its row's residual by C(Q, t) and its
//!   rows by the Jacobian rows J1 = Σ ∂C/∂Q_k g_k (time order 0) and
//!   J2 = Σ ∂C/∂Q_k g_k (time order 1) at the current state;
//! - its multiplier acts through λ·C in the Lagrangian (Eqs. 3–5): the
//!   force J1ᵀλ + d/dt(J2ᵀλ) = J1ᵀλ + J2ᵀλ̇ + R5 λ with R5 = J̇2ᵀ, the
//!   term that appears when R2 depends on the state (taken here as
//!   (J2(t_{n+1}) − J2(t_n))ᵀ/h).
//!
//! Each step is solved by Newton's method on (q_{n+1}, λ_{n+1}) with the
//! exact Jacobian of the loads and of the conditions, started from the
//! linear step. The derivative of the multiplier terms J1ᵀλ, J2ᵀλ̇ with
//! respect to q is left out of the iteration matrix (their second
//! derivatives times λ): the iteration is then a quasi-Newton one, which
//! converges to the same solution.

use crate::constraints::assemble::{quantity_row, snap_to_joint};
use crate::constraints::{blade_values, station_values, BladeSym, BladeValues, CompiledNonlinear, ConditionKind, Quantity};
use crate::study::Study;

/// Where a nonlinear term acts.
#[derive(Debug, Clone)]
pub(crate) enum Acts {
    /// A load: its target row s.
    Load(Vec<f64>),
    /// A condition: its row index in R1, R2 and its divisor.
    Row(usize, f64),
}

/// One nonlinear condition or load at its station.
#[derive(Debug, Clone)]
pub(crate) struct NlTerm {
    pub(crate) nl: CompiledNonlinear,
    pub(crate) symbols: BladeValues,
    /// The basis row of each quantity (time order ignored).
    pub(crate) rows: Vec<Vec<f64>>,
    /// ∂C/∂Q_k at Q = 0 (what the system holds).
    pub(crate) jac0: Vec<f64>,
    pub(crate) acts: Acts,
}

impl NlTerm {
    /// Quantity values Q_k from (q, q̇).
    pub(crate) fn values(&self, q: &[f64], v: &[f64], out: &mut Vec<f64>) {
        out.clear();
        for (qk, g) in self.nl.quantities.iter().zip(&self.rows) {
            let by = if qk.t_order == 0 { q } else { v };
            out.push(g.iter().zip(by).map(|(a, b)| a * b).sum());
        }
    }

    /// The residual C(Q, t) (the load value g for a load), C at Q = 0, and
    /// ∂C/∂Q_k at Q.
    pub(crate) fn eval(&self, params: &[f64], t: f64, forcing: f64, qv: &[f64], jac: &mut Vec<f64>) -> (f64, f64) {
        let mut bv = self.symbols;
        bv[BladeSym::T.index()] = t;
        bv[BladeSym::Forcing.index()] = forcing;
        let zero = vec![0.0; qv.len()];
        jac.clear();
        jac.extend(self.nl.jacobian.iter().map(|j| j.eval(params, &bv, qv)));
        (self.nl.residual.eval(params, &bv, qv), self.nl.residual.eval(params, &bv, &zero))
    }

    /// The quantity's time order.
    pub(crate) fn order(&self, k: usize) -> u8 {
        self.nl.quantities[k].t_order
    }
}

/// The nonlinear terms of `study`, at their stations.
pub(crate) fn terms(study: &Study) -> Result<Vec<NlTerm>, String> {
    let (model, set, sys, params) = (&study.model, &study.set, &study.system, &study.params);
    let blade = model.blade();
    let mut out = Vec::new();
    for (ci, c) in set.conditions.iter().enumerate() {
        let Some(nl) = &c.nonlinear else { continue };
        let x = c.station.eval(params, &station_values(blade, sys.omega));
        let x = snap_to_joint(model, x.clamp(0.0, blade.length));
        let symbols = blade_values(blade, sys.omega, x);
        let rows = nl
            .quantities
            .iter()
            .map(|q| {
                let mut r = vec![0.0; model.n()];
                quantity_row(model, Quantity { t_order: 0, ..*q }, x, &mut r).map(|()| r)
            })
            .collect::<Result<Vec<_>, String>>()?;
        let zero = vec![0.0; nl.quantities.len()];
        let jac0 = nl.jacobian.iter().map(|j| j.eval(params, &symbols, &zero)).collect();
        let acts = match c.kind {
            ConditionKind::Load { target } => {
                let mut s = vec![0.0; model.n()];
                quantity_row(model, target, x, &mut s)?;
                Acts::Load(s)
            }
            ConditionKind::Constraint => match sys.row_condition.iter().position(|&k| k == ci) {
                Some(row) => Acts::Row(row, sys.row_divisor[row]),
                // The linearization's row vanished (C has no linear part at
                // rest, e.g. `dot(phi)*abs(dot(phi)) = 0`): such a condition
                // cannot be imposed by its multiplier at rest.
                None => return Err(format!("{}:{}: `{}`: its linearization at rest is zero, so its multiplier is undetermined at rest; add a linear part or write it as a load", c.origin.line, c.origin.col, c.origin.text.trim())),
            },
            ConditionKind::Combination { .. } => return Err(format!("{}:{}: `{}` is a rotor's row, not a blade's", c.origin.line, c.origin.col, c.origin.text.trim())),
        };
        out.push(NlTerm { nl: nl.clone(), symbols, rows, jac0, acts });
    }
    Ok(out)
}
