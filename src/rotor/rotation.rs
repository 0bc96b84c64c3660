//! The hub's rotation about the shaft (shaft torsion, `hub rotation`),
//! and its coupling with the blades' lag (docs/rotor.md, "Shaft torsion").
//!
//! The hub turns at Ω + φ̇, φ its rotation away from Ωt; the blades' lag v
//! is measured in the hub's frame, as its root hinges and dampers are. A
//! point of a blade at distance r = e + x cos β from the shaft (β the
//! precone) moves in the fixed frame with velocity ṙ + (Ω + φ̇) ẑ × r, so
//! that its kinetic energy gains, to second order,
//!
//! ```text
//! m (r φ̇ v̇ + ½ r² φ̇²)    (+ m Ω φ̇ |r|², a time derivative, and terms of third order),
//! ```
//!
//! a symmetric mass coupling only: the centrifugal field of a rotation
//! about the shaft is unchanged by it, so no Ω² or Coriolis term couples
//! φ with the lag (a rigid rotation of the whole rotor is neutral). Ã
//! gains, with s and μ the blade's lag participation and mass moment
//! under the weight r ([`super::translation::lag_participation`]),
//!
//! ```text
//! Ã[q_k, φ] = Ã[φ, q_k] = s   (each blade k),    Ã[φ, φ] += N μ,
//! ```
//!
//! beside the hub's own inertia I, damper and spring on φ (I φ̈ + c φ̇ + k
//! φ, the drive train's). Collective lag couples with it; cyclic and
//! differential lag, whose Σ_k s·q_k vanishes, do not.

use super::{Rotor, RotorError};
use faer::Mat;

/// Add the hub's rotation at coordinate `at` of the rotor and its coupling
/// with every blade's lag to Ã (see the module docs).
pub(super) fn couple(rotor: &Rotor, at: usize, a: &mut Mat<f64>) -> Result<(), RotorError> {
    let blade = &rotor.blade.blade;
    let (e, cb) = (blade.hub_radius, blade.precone.cos());
    let refuse = |why: &str| RotorError::RotationBlade { why: why.to_string() };
    let (s, mu) = super::translation::lag_participation(rotor, |x| (e + x * cb, cb), refuse)?;
    let nb = rotor.blade.system.n();
    for k in 0..rotor.blades {
        for (j, &sj) in s.iter().enumerate() {
            a[(k * nb + j, at)] += sj;
            a[(at, k * nb + j)] += sj;
        }
        a[(at, at)] += mu;
    }
    Ok(())
}
