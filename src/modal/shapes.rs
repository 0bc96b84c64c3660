//! Physical mode shapes along the span: v, w, φ and the moments M_eta,
//! M_zeta, M_x of a mode, recovered from q with the same rows the
//! conditions use (Eqs. 9, 11–14).

use crate::modal::Mode;
use crate::model::basis::Field;
use crate::model::recovery::Resultant;
use crate::model::structural::StructuralModel;
use serde::Serialize;

/// Shape of one mode at `points` stations from root to tip. Complex values
/// are given as their real part after the mode's normalisation (largest q
/// component real and 1), which is the physical shape of an undamped mode.
#[derive(Debug, Clone, Serialize)]
pub struct Shape {
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    pub w: Vec<f64>,
    pub phi: Vec<f64>,
    pub m_eta: Vec<f64>,
    pub m_zeta: Vec<f64>,
    pub m_x: Vec<f64>,
}

/// Sample `mode` at `points` (≥ 2) evenly spaced stations.
pub fn shape(model: &StructuralModel, mode: &Mode, points: usize) -> Shape {
    let points = points.max(2);
    let n = model.n();
    let l = model.blade().length;
    let mut row = vec![0.0; n];
    let dot = |row: &[f64]| -> f64 { row.iter().zip(&mode.q).map(|(r, q)| r * q.re).sum() };
    let mut s = Shape { x: Vec::with_capacity(points), v: vec![], w: vec![], phi: vec![], m_eta: vec![], m_zeta: vec![], m_x: vec![] };
    for i in 0..points {
        let x = l * i as f64 / (points - 1) as f64;
        s.x.push(x);
        for (f, out) in [(Field::V, &mut s.v), (Field::W, &mut s.w), (Field::Phi, &mut s.phi)] {
            model.field_row(f, 0, x, &mut row).expect("order 0 exists");
            out.push(dot(&row));
        }
        for (r, out) in [(Resultant::MEta, &mut s.m_eta), (Resultant::MZeta, &mut s.m_zeta), (Resultant::MX, &mut s.m_x)] {
            model.resultant_row(r, x, &mut row);
            out.push(dot(&row));
        }
    }
    s
}
