//! Assembly of the constrained system from a blade model and a compiled
//! condition set.
//!
//! Constraints give the rows of \[R1\], \[R2\] and {r} (Eq. 2): each term
//! coef·Quantity at station x contributes coef·(row of Quantity at x) to R1
//! (time order 0) or R2 (time order 1), and r = −rest.
//!
//! Loads give A_r, B_r, C_r and d (Eq. 16) by virtual work: `load on Q = E`
//! with E = Σ coef_k·Quantity_k + rest does work E·δQ, so with s the row of Q
//! and g_k the row of Quantity_k, f_r = Σ coef_k s g_kᵀ (q, q̇ or q̈) + rest·s.
//! Then Ã = A − A_r, B̃ = B − B_r, C̃ = C − C_r and f̃ = f + d (Eq. 18); a spring
//! `spring k on Q` is the rank-one update C̃ = C + k s sᵀ. A, B and C are never
//! modified: they are copied once and updated in place per point.

use crate::constraints::{blade_values, ConditionKind, ConstraintSet, Origin, Quantity, QuantityKind};
use crate::model::recovery::Resultant;
use crate::model::structural::StructuralModel;
use faer::Mat;

/// Errors assembling a condition set against a blade.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AssembleError {
    #[error("{line}:{col}: station x = {x} of `{text}` is outside the blade [0, {length}]", line = .origin.line, col = .origin.col, text = .origin.text)]
    StationOutside { origin: Origin, x: f64, length: f64 },
    #[error("{line}:{col}: {what} of `{text}` is not finite ({value}){hint}", line = .origin.line, col = .origin.col, text = .origin.text)]
    NonFinite { origin: Origin, what: String, value: f64, hint: String },
    #[error("{line}:{col}: {message}", line = .origin.line, col = .origin.col)]
    Basis { origin: Origin, message: String },
    #[error("{count} constraints for {n} generalized coordinates: there must be fewer conditions than coordinates (Nλ < N)")]
    TooManyConstraints { count: usize, n: usize },
}

fn non_finite_hint(text: &str) -> String {
    if text.contains("tan(") {
        " — multiply the condition through by the cosine so no coefficient is infinite, e.g. `w'*sin(d3) - phi*cos(d3) = 0` instead of `w'*tan(d3) - phi = 0`".into()
    } else {
        " — check divisions, sqrt and ln of the parameters at these values".into()
    }
}

/// Row over q of `quantity` at `x` (time order ignored): the field and its
/// x-derivatives through the basis (Eq. 9), resultants through the curvature
/// and twist recovery (Eqs. 11–14).
pub fn quantity_row(model: &StructuralModel, q: Quantity, x: f64, row: &mut [f64]) -> Result<(), String> {
    let r = match q.kind {
        QuantityKind::Field(f) => {
            return model.field_row(f, q.x_order as usize, x, row).map_err(|e| e.to_string());
        }
        QuantityKind::MEta => Resultant::MEta,
        QuantityKind::MZeta => Resultant::MZeta,
        QuantityKind::MX => Resultant::MX,
    };
    model.resultant_row(r, x, row);
    Ok(())
}

/// A condition whose row in [R1 R2] vanished, so it was left out of the
/// system: the basis already satisfies it (e.g. `w = 0` at x = 0 when the
/// basis has no root translation), or all its coefficients are zero at these
/// parameter values. Keeping it would make [R1 R2] rank-deficient.
#[derive(Debug, Clone, PartialEq)]
pub struct DroppedRow {
    /// Index of the condition in the set.
    pub condition: usize,
    pub origin: Origin,
    /// True when every coefficient of the condition is zero (rather than
    /// the basis rows of its quantities).
    pub coefficients_vanish: bool,
}

/// A spring, damper or mass load with a negative rate (allowed: it can model
/// an aerodynamic or a centrifugal softening, but it may destabilise).
#[derive(Debug, Clone, PartialEq)]
pub struct NegativeRate {
    /// Index of the load in the set.
    pub condition: usize,
    pub origin: Origin,
    /// `spring`, `damper` or `mass`.
    pub what: &'static str,
    /// The rate (< 0).
    pub rate: f64,
}

/// Size of the basis row of `q` along the blade (the largest of its norm
/// at x = L/4, L/2, 3L/4, L and of `at_station`, its row at the station):
/// the scale against which a condition row counts as zero, since at the
/// station itself a row may vanish only to rounding (w at the root).
pub fn row_size(model: &StructuralModel, q: Quantity, at_station: &[f64], buf: &mut [f64]) -> f64 {
    let norm = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut size = norm(at_station);
    for t in [0.25, 0.5, 0.75, 1.0] {
        if quantity_row(model, q, t * model.blade().length, buf).is_ok() {
            size = size.max(norm(buf));
        }
    }
    size
}

/// A condition row [R1_i R2_i] the basis already satisfies: its norm is at
/// most 1e-14 × `scale` = Σ |coef_k|·row_size_k. Such rows are dropped, with
/// a warning, rather than kept as (noise) constraints.
pub fn row_is_negligible(r1: &[f64], r2: &[f64], scale: f64) -> bool {
    let norm = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
    let tol = 1e-14 * scale;
    norm(r1) <= tol && norm(r2) <= tol
}

/// The constrained system of Eq. (17) with the condition rows of Eq. (2).
#[derive(Debug, Clone)]
pub struct System {
    /// Ã (N × N).
    pub a: Mat<f64>,
    /// B̃.
    pub b: Mat<f64>,
    /// C̃ (at the rotor speed `omega`).
    pub c: Mat<f64>,
    /// f̃ (here: d, the constant part of the loads).
    pub f: Vec<f64>,
    /// R1 (Nλ × N).
    pub r1: Mat<f64>,
    /// R2 (Nλ × N).
    pub r2: Mat<f64>,
    /// r (Nλ).
    pub r: Vec<f64>,
    /// For each constraint row, the index of its condition in the set.
    pub row_condition: Vec<usize>,
    /// Rotor speed Ω (rad/s) the system was assembled at.
    pub omega: f64,
    /// Conditions left out because their row vanished (in set order).
    pub warnings: Vec<DroppedRow>,
    /// Loads with a negative spring, damper or mass rate (in set order).
    pub negative_rates: Vec<NegativeRate>,
}

impl System {
    pub fn n(&self) -> usize {
        self.a.nrows()
    }
    pub fn n_lambda(&self) -> usize {
        self.r1.nrows()
    }
    /// True when no constraint involves velocities (R2 = 0).
    pub fn r2_is_zero(&self) -> bool {
        (0..self.r2.nrows()).all(|i| (0..self.r2.ncols()).all(|j| self.r2[(i, j)] == 0.0))
    }
}

/// Assemble the system for `set` with parameter values `params` at rotor
/// speed `omega` (rad/s; pass `model.omega()` for the blade's own speed).
pub fn assemble(model: &StructuralModel, omega: f64, set: &ConstraintSet, params: &[f64]) -> Result<System, AssembleError> {
    let n = model.n();
    let n_lambda = set.n_constraints();
    if n_lambda >= n {
        return Err(AssembleError::TooManyConstraints { count: n_lambda, n });
    }
    let blade = model.blade();
    let mut sys = System {
        a: model.a.clone(),
        b: model.b.clone(),
        c: model.c(omega),
        f: vec![0.0; n],
        r1: Mat::zeros(n_lambda, n),
        r2: Mat::zeros(n_lambda, n),
        r: vec![0.0; n_lambda],
        row_condition: Vec::with_capacity(n_lambda),
        omega,
        warnings: Vec::new(),
        negative_rates: Vec::new(),
    };
    let mut g = vec![0.0; n];
    let mut s = vec![0.0; n];
    let mut row = 0;
    for (ci, c) in set.conditions.iter().enumerate() {
        let origin = &c.origin;
        // A station may use L (and nothing else of the blade).
        let x = c.station.eval(params, &crate::constraints::station_values(blade, omega));
        if !x.is_finite() {
            return Err(AssembleError::NonFinite {
                origin: origin.clone(),
                what: "the station x".into(),
                value: x,
                hint: non_finite_hint(&origin.text),
            });
        }
        if x < -1e-12 * blade.length || x > blade.length * (1.0 + 1e-12) {
            return Err(AssembleError::StationOutside { origin: origin.clone(), x, length: blade.length });
        }
        let x = x.clamp(0.0, blade.length);
        let bv = blade_values(blade, omega, x);
        let check = |what: &str, v: f64| -> Result<f64, AssembleError> {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(AssembleError::NonFinite {
                    origin: origin.clone(),
                    what: what.to_string(),
                    value: v,
                    hint: non_finite_hint(&origin.text),
                })
            }
        };
        let rest = check("the constant term", c.rest.eval(params, &bv))?;
        match c.kind {
            ConditionKind::Constraint => {
                // Scale of the row's contributions: Σ |coef|·‖basis row‖.
                let (mut scale, mut coef_max) = (0.0f64, 0.0f64);
                for (q, coef) in &c.terms {
                    let k = check(&format!("the coefficient of {q}"), coef.eval(params, &bv))?;
                    quantity_row(model, *q, x, &mut g).map_err(|message| AssembleError::Basis { origin: origin.clone(), message })?;
                    let target = if q.t_order == 0 { &mut sys.r1 } else { &mut sys.r2 };
                    for j in 0..n {
                        target[(row, j)] += k * g[j];
                    }
                    scale += k.abs() * row_size(model, *q, &g, &mut s);
                    coef_max = coef_max.max(k.abs());
                }
                let row1: Vec<f64> = (0..n).map(|j| sys.r1[(row, j)]).collect();
                let row2: Vec<f64> = (0..n).map(|j| sys.r2[(row, j)]).collect();
                if row_is_negligible(&row1, &row2, scale) {
                    // Nothing to impose: leave the row out (it would only be
                    // a zero row of [R1 R2]) and say so.
                    for j in 0..n {
                        sys.r1[(row, j)] = 0.0;
                        sys.r2[(row, j)] = 0.0;
                    }
                    sys.warnings.push(DroppedRow { condition: ci, origin: origin.clone(), coefficients_vanish: coef_max == 0.0 });
                    continue;
                }
                sys.r[row] = -rest;
                sys.row_condition.push(ci);
                row += 1;
            }
            ConditionKind::Load { target } => {
                quantity_row(model, target, x, &mut s).map_err(|message| AssembleError::Basis { origin: origin.clone(), message })?;
                for (q, coef) in &c.terms {
                    let k = check(&format!("the coefficient of {q}"), coef.eval(params, &bv))?;
                    quantity_row(model, *q, x, &mut g).map_err(|message| AssembleError::Basis { origin: origin.clone(), message })?;
                    // A load on Q proportional to Q itself (or its rate or
                    // acceleration) with k > 0 is a negative spring, damper
                    // or mass: allowed, but worth a warning.
                    if k > 0.0 && q.kind == target.kind && q.x_order == target.x_order {
                        sys.negative_rates.push(NegativeRate {
                            condition: ci,
                            origin: origin.clone(),
                            what: ["spring", "damper", "mass"][usize::from(q.t_order.min(2))],
                            rate: -k,
                        });
                    }
                    // f_r = k s gᵀ (·) → Ã, B̃ or C̃ −= k s gᵀ (Eq. 18).
                    let m = match q.t_order {
                        0 => &mut sys.c,
                        1 => &mut sys.b,
                        _ => &mut sys.a,
                    };
                    for i in 0..n {
                        if s[i] != 0.0 {
                            for j in 0..n {
                                m[(i, j)] -= k * s[i] * g[j];
                            }
                        }
                    }
                }
                for (fi, si) in sys.f.iter_mut().zip(&s) {
                    *fi += rest * si;
                }
            }
        }
    }
    if row < n_lambda {
        sys.r1 = sys.r1.subrows(0, row).to_owned();
        sys.r2 = sys.r2.subrows(0, row).to_owned();
        sys.r.truncate(row);
    }
    Ok(sys)
}
