//! A rotor mode's shapes (docs/rotor.md, "Shapes"): each blade's v, w, φ,
//! slopes, curvatures and moments along the span, from its own
//! coordinates q_k of the mode with the blade's rows (Eqs. 9, 11–14, the
//! one path of [`crate::modal::shapes::shape`]), and the hub coordinates'
//! values. The blades are scaled together, by one factor, so that their
//! amplitudes and phases compare: `tip` and `max` take it on the blade
//! whose dominant field is largest, `mass` from the rotor's modal mass
//! q̄ᵀ Ã q (the averaged system's for a periodic rotor).

use super::{Rotor, RotorError};
use crate::modal::shapes::{self, Normalize, Shape};
use crate::modal::Mode;
use crate::model::dofs::Family;
use faer::c64;

/// The shapes of one rotor mode.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorShape {
    /// Blade k's shape (k from 0), as scaled.
    pub blades: Vec<Shape>,
    /// Each hub coordinate's value as scaled, in the order of
    /// [`Rotor::hub_names`] (rad, or m for a translation; a translation's
    /// and a tilt's components are those of the turning frame).
    pub hub: Vec<(String, c64)>,
    /// The factor that scaled the mode's q.
    pub scale: c64,
    /// The blade whose dominant field is largest (from 0), on which `tip`
    /// and `max` are taken.
    pub reference: usize,
    /// The blades' dominant family: the largest of their lag, flap and
    /// torsion energy.
    pub family: Family,
    /// q̄ᵀ Ã q of the mode as scaled (the rotor's Ã).
    pub modal_mass: f64,
}

impl Rotor {
    /// Each blade's shape in `mode` (a mode of this rotor) at `points`
    /// stations, scaled together as `how` asks (see the module docs).
    pub fn shapes(&self, mode: &Mode, points: usize, how: Normalize) -> Result<RotorShape, RotorError> {
        let (nb, nk) = (self.blade.system.n(), self.blades);
        if mode.q.len() != self.n() {
            return Err(RotorError::Shape { why: format!("the mode has {} coordinates, the rotor {}", mode.q.len(), self.n()) });
        }
        let model = &self.blade.model;
        let raw: Vec<Shape> = (0..nk)
            .map(|k| {
                let m = Mode { q: mode.q[k * nb..(k + 1) * nb].to_vec(), lambda: Vec::new(), ..mode.clone() };
                shapes::shape(model, &m, points)
            })
            .collect();
        let [lag, flap, torsion] = mode.fractions.blade();
        let family = if lag >= flap && lag >= torsion {
            Family::Lag
        } else if flap >= torsion {
            Family::Flap
        } else {
            Family::Torsion
        };
        let peak = |s: &Shape| shapes::dominant_field(s, family).iter().fold(0.0f64, |m, z| m.max(z.norm()));
        let reference = (0..nk).max_by(|&a, &b| peak(&raw[a]).total_cmp(&peak(&raw[b]))).unwrap_or(0);
        let system = if self.periodic() { self.averaged().system()? } else { self.system()? };
        let mass = |q: &[c64]| {
            let mut m = 0.0;
            for (i, qi) in q.iter().enumerate() {
                for (j, qj) in q.iter().enumerate() {
                    m += system.a[(i, j)] * (qi.conj() * qj).re;
                }
            }
            m
        };
        let scale = shapes::factor(shapes::dominant_field(&raw[reference], family), how, || mass(&mode.q));
        let hub = self.hub_names().into_iter().enumerate().map(|(j, n)| (n, mode.q[nk * nb + j] * scale)).collect();
        Ok(RotorShape {
            blades: raw.into_iter().map(|s| s.scaled(scale)).collect(),
            hub,
            scale,
            reference,
            family,
            modal_mass: mass(&mode.q) * scale.norm_sqr(),
        })
    }
}
