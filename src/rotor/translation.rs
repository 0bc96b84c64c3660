//! The hub's in-plane translations and their root-motion coupling with the
//! blades (Eqs. 16–17 for a moving root), in the frame that turns with the
//! rotor (docs/rotor.md, "Hub translations").
//!
//! The hub is at h = R(Ωt)(ξ, η) in the fixed frame: ξ, η are its
//! translations along the axes that turn with the rotor, blade k's radial
//! axis at θ_k = 2πk/N from ξ. Blade k's point at x moves with its lag
//! displacement v along e_ζk = (−sin θ_k, cos θ_k) (in ξ, η components) and
//! with the hub. Its fixed-frame acceleration, in the turning frame, is
//!
//! ```text
//! a = [ξ̈ − 2Ωη̇ − Ω²ξ, η̈ + 2Ωξ̇ − Ω²η] + (v̈ − Ω²v) e_ζk − 2Ω v̇ e_rk − Ω²(e + x) e_rk,
//! ```
//!
//! so that, with s = ∫ m g_v dx + M_tip g_v(L) (g_v the basis row of v,
//! the lag participation of the blade's coordinates) and M_t = M_hub + N m_b
//! (m_b the blade's mass), the rotor's equations gain
//!
//! ```text
//! blade k:  s·(a_hub · e_ζk)                                  (the hub's inertial load on the blade)
//! hub:      M_t (ξ̈ − 2Ωη̇ − Ω²ξ) + c(ξ̇ − Ωη) + kξ + Σ_k sᵀ[(q̈_k − Ω²q_k)(−sin θ_k) − 2Ω q̇_k cos θ_k] = 0
//!           M_t (η̈ + 2Ωξ̇ − Ω²η) + c(η̇ + Ωξ) + kη + Σ_k sᵀ[(q̈_k − Ω²q_k) cos θ_k − 2Ω q̇_k sin θ_k] = 0
//! ```
//!
//! (the blades' loads on the hub; their centrifugal pulls Ω²(e + x) e_rk
//! cancel over N ≥ 2 blades). Ã gains the symmetric mass coupling, B̃ the
//! skew gyroscopic one, C̃ the symmetric centripetal one and the support
//! damper's circulatory term. On an isotropic support (equal masses,
//! springs and dampers in x and y) every coefficient is constant in this
//! frame, for any N ≥ 2. An anisotropic one, mass, damper and spring
//! diag(x, y) in the fixed frame, is R(Ωt)ᵀ diag(x, y) R(Ωt) =
//! x̄·I + Δ·P(2Ωt) in this one (x̄ = (x + y)/2, Δ = (x − y)/2,
//! P(2ψ) = [cos 2ψ, −sin 2ψ; −sin 2ψ, −cos 2ψ]): the means enter Ã, B̃, C̃
//! as above and the rest, periodic with period π/Ω, is `Periodic`
//! (Floquet analysis, [`super::floquet`]). A whirl of the hub at
//! fixed-frame frequency ω shows here at ω ∓ Ω; damping and stability do
//! not depend on the frame.
//!
//! In-plane hub motion reaches the blade through its lag displacement at
//! the elastic axis (a tip body's at its centre, v(L) + d v′(L)): a blade
//! with a chordwise mass-centre offset, a tip body off its axis or point
//! masses from its conditions would need their own terms, and is refused
//! ([`RotorError::TranslationBlade`]).

use super::floquet::Periodic;
use super::{Rotor, RotorError};
use crate::constraints::ConditionKind;
use crate::model::basis::Field;
use faer::Mat;

/// The hub's translations: their names (x, y of the fixed frame) and the
/// support's mass, damper and spring in each.
#[derive(Debug, Clone, PartialEq)]
pub struct HubTranslation {
    pub names: [String; 2],
    /// The hub's own mass in x and y (kg), without the blades'.
    pub mass: [f64; 2],
    pub damper: [f64; 2],
    pub spring: [f64; 2],
}

impl HubTranslation {
    /// Whether the support is the same in x and y (constant coefficients).
    pub fn isotropic(&self) -> bool {
        self.mass[0] == self.mass[1] && self.damper[0] == self.damper[1] && self.spring[0] == self.spring[1]
    }
}

/// The blade's lag participation under a weight w(x) along the span, one
/// entry per blade coordinate, and the weight's mass moment:
///
/// ```text
/// s = ∫₀ᴸ m w g_v dx + M w(L + d)·(g_v(L) + d g_v′(L)) + J_l w′ g_v′(L),
/// μ = ∫₀ᴸ m w² dx + M w(L + d)² + J_l w′²,
/// ```
///
/// g_v the basis row of v, M, d and J_l the tip body's mass, its centre's
/// distance beyond the tip and its inertia about the w axis (it moves in
/// lag by v(L) + d v′(L) and turns with v′(L)). w = 1 is a translation's
/// (s the lag participation, μ the blade's mass), w = e + x cos β a
/// rotation's about the shaft (`rotation`). `why` names the motion in a
/// refusal: a blade whose lag motion carries more than this (a chordwise
/// mass-centre offset, a tip body off its axis, an axial field, point
/// masses from its conditions) is refused ([`RotorError::TranslationBlade`]
/// for a translation).
pub(super) fn lag_participation(
    rotor: &Rotor,
    weight: impl Fn(f64) -> (f64, f64),
    refuse: impl Fn(&str) -> RotorError,
) -> Result<(Vec<f64>, f64), RotorError> {
    let study = &rotor.blade;
    let (model, blade) = (&study.model, &study.blade);
    let tip = blade.tip_mass;
    if tip.mass != 0.0 && (tip.cm_offset != 0.0 || tip.cm_flap_offset != 0.0) {
        return Err(refuse("its tip body's centre of mass is off the elastic axis"));
    }
    if model.basis.len(Field::U) > 0 {
        return Err(refuse("it stretches (an axial field)"));
    }
    if study.set.conditions.iter().any(|c| matches!(c.kind, ConditionKind::Load { .. }) && c.terms.iter().any(|(q, _)| q.t_order == 2)) {
        return Err(refuse("its conditions put a mass on it"));
    }
    let n = model.n();
    let (mut s, mut mu) = (vec![0.0; n], 0.0);
    let mut row = vec![0.0; n];
    for (x, wq) in crate::model::quadrature::blade_quadrature(blade, model.quadrature_order) {
        let p = blade.props_at(x);
        if p.cg_offset != 0.0 {
            return Err(refuse("its mass centre is off the elastic axis along the chord"));
        }
        let (w, _) = weight(x);
        model.basis.field_row(Field::V, 0, x, &mut row).map_err(|e| refuse(&e.to_string()))?;
        for (si, r) in s.iter_mut().zip(&row) {
            *si += wq * p.mass * w * r;
        }
        mu += wq * p.mass * w * w;
    }
    let (l, d) = (blade.length, tip.cm_axial);
    if tip.mass != 0.0 || tip.lag_inertia != 0.0 {
        let (w, _) = weight(l + d);
        let (_, dw) = weight(l);
        let mut slope = vec![0.0; n];
        model.basis.field_row(Field::V, 0, l, &mut row).map_err(|e| refuse(&e.to_string()))?;
        model.basis.field_row(Field::V, 1, l, &mut slope).map_err(|e| refuse(&e.to_string()))?;
        for ((si, r), g) in s.iter_mut().zip(&row).zip(&slope) {
            *si += tip.mass * w * (r + d * g) + tip.lag_inertia * dw * g;
        }
        mu += tip.mass * w * w + tip.lag_inertia * dw * dw;
    }
    Ok((s, mu))
}

/// Add the hub's translations ξ, η (at `at`, `at + 1`) and their coupling
/// to the rotor's Ã, B̃, C̃ with the support's means (see the module
/// docs); the periodic rest of an anisotropic support comes back, except
/// at Ω = 0, where P(0) = diag(1, −1) is constant and enters Ã, B̃, C̃ too.
pub(super) fn couple(rotor: &Rotor, t: &HubTranslation, at: usize, [a, b, c]: [&mut Mat<f64>; 3]) -> Result<Option<Periodic>, RotorError> {
    if rotor.blades < 2 {
        return Err(RotorError::TranslationBlade {
            why: "a translating hub needs two or more blades (one blade's centrifugal pull does not cancel)".into(),
        });
    }
    for (axis, name) in t.names.iter().enumerate() {
        if ![t.mass[axis], t.damper[axis], t.spring[axis]].iter().all(|v| v.is_finite() && *v >= 0.0) {
            return Err(RotorError::HubProperty { name: name.clone() });
        }
    }
    let refuse = |why: &str| RotorError::TranslationBlade { why: why.to_string() };
    let (s, mb) = lag_participation(rotor, |_| (1.0, 0.0), refuse)?;
    let (nb, nk) = (rotor.blade.system.n(), rotor.blades);
    let om = rotor.blade.system.omega;
    let (xi, eta) = (at, at + 1);
    let mean = |v: [f64; 2]| 0.5 * (v[0] + v[1]);
    let half = |v: [f64; 2]| 0.5 * (v[0] - v[1]);
    let mt = mean(t.mass) + nk as f64 * mb;
    let (ch, kh) = (mean(t.damper), mean(t.spring));
    for h in [xi, eta] {
        a[(h, h)] += mt;
        b[(h, h)] += ch;
        c[(h, h)] += kh - mt * om * om;
    }
    b[(xi, eta)] += -2.0 * om * mt;
    b[(eta, xi)] += 2.0 * om * mt;
    c[(xi, eta)] += -ch * om;
    c[(eta, xi)] += ch * om;
    for k in 0..nk {
        let th = 2.0 * std::f64::consts::PI * k as f64 / nk as f64;
        let (sn, cs) = th.sin_cos();
        for (j, &sj) in s.iter().enumerate() {
            if sj == 0.0 {
                continue;
            }
            let q = k * nb + j;
            a[(q, xi)] += -sn * sj;
            a[(xi, q)] += -sn * sj;
            a[(q, eta)] += cs * sj;
            a[(eta, q)] += cs * sj;
            b[(q, xi)] += 2.0 * om * cs * sj;
            b[(xi, q)] += -2.0 * om * cs * sj;
            b[(q, eta)] += 2.0 * om * sn * sj;
            b[(eta, q)] += -2.0 * om * sn * sj;
            c[(q, xi)] += om * om * sn * sj;
            c[(xi, q)] += om * om * sn * sj;
            c[(q, eta)] += -om * om * cs * sj;
            c[(eta, q)] += -om * om * cs * sj;
        }
    }
    if t.isotropic() {
        return Ok(None);
    }
    let periodic = Periodic { at, dm: half(t.mass), dc: half(t.damper), dk: half(t.spring) };
    if om != 0.0 {
        return Ok(Some(periodic));
    }
    let [ma, mb, mc] = periodic.blocks(0.0, 0.0);
    for r in 0..2 {
        for s in 0..2 {
            a[(at + r, at + s)] += ma[r][s];
            b[(at + r, at + s)] += mb[r][s];
            c[(at + r, at + s)] += mc[r][s];
        }
    }
    Ok(None)
}
