//! Principal curvature / twist recovery and resultant moments (Eqs. 11–14).
//!
//! The curvature and twist distributions are expanded in their own series
//! (Eq. 12): `v_e,xx = Σ q_ve FV''_e`, `w_e,xx = Σ q_we FW''_e`,
//! `φ_e,x = Σ q_φe Fφ'_e`. Here the curvature shape functions are the second
//! derivatives of the cantilever bending functions of the v and w series
//! (`N_ve = lag − 1`, `N_we = flap − 1`) and the twist shape functions the first
//! derivatives of the torsion sines (`N_φe = torsion − 1`), each family with
//! one more function, the constant derivative of the tip function, when the
//! basis has tip functions ([`crate::model::basis::Basis::with_tip_functions`]).
//!
//! Equivalent strain energy gives Eq. (14), `q_e = D1⁻¹ (D2 + D3) q`, with
//! `D1 = ∫ F_e F_eᵀ dx` and `D2 = ∫ F_e (∂ᵏ F_q)ᵀ dx` (k = 2 for bending, 1 for
//! torsion). `D3 = 0` in the linear case. The moments follow Eq. (11) with the
//! project's right-hand-rule signs (the flap sign corrected):
//!
//! ```text
//! M_x = GJ φ_e,x,    M_ζ = EI_lag v_e,xx,    M_η = −EI_flap w_e,xx.
//! ```

use crate::model::basis::{Basis, Field};
use crate::model::structural::StructuralModel;
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use serde::{Deserialize, Serialize};

/// Cross-sectional resultant moments of Eq. (11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Resultant {
    /// Flap bending moment `M_η = −EI_flap w_e,xx` (Eq. 11b, sign corrected).
    MEta,
    /// Lead-lag bending moment `M_ζ = EI_lag v_e,xx` (Eq. 11a).
    MZeta,
    /// Torsion moment `M_x = GJ φ_e,x` (Eq. 11c).
    MX,
}

/// Principal curvature and twist components of Eq. (12).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Strain {
    /// `v_e,xx` (Eq. 12a).
    VCurvature,
    /// `w_e,xx` (Eq. 12b).
    WCurvature,
    /// `φ_e,x` (Eq. 12c).
    Twist,
}

impl Strain {
    /// The displacement field and the derivative order of its shape functions
    /// that form this family's curvature shape functions.
    pub fn field_and_order(self) -> (Field, usize) {
        match self {
            Strain::VCurvature => (Field::V, 2),
            Strain::WCurvature => (Field::W, 2),
            Strain::Twist => (Field::Phi, 1),
        }
    }
}

impl Resultant {
    /// The strain this moment is proportional to.
    pub fn strain(self) -> Strain {
        match self {
            Resultant::MEta => Strain::WCurvature,
            Resultant::MZeta => Strain::VCurvature,
            Resultant::MX => Strain::Twist,
        }
    }
}

/// `D1⁻¹ D2` of Eq. (14) per family, each `N_e × N` (columns over all of q).
#[derive(Debug, Clone)]
pub struct Recovery {
    /// v curvature family (`N_ve × N`).
    pub v: Mat<f64>,
    /// w curvature family (`N_we × N`).
    pub w: Mat<f64>,
    /// Twist family (`N_φe × N`).
    pub phi: Mat<f64>,
}

impl Recovery {
    /// Builds `D1` and `D2` by the quadrature `quad` (nodes, weights on
    /// `[0, L]`) and solves `D1 X = D2` by Cholesky.
    pub(crate) fn new(basis: &Basis, quad: &[(f64, f64)]) -> Recovery {
        let fam = |s: Strain| -> Mat<f64> {
            let (f, k) = s.field_and_order();
            let n = basis.n();
            let len = basis.len(f);
            let rig = basis.rigid_count(f);
            // The curvature (twist) functions: those of the cantilever
            // functions and of the tip function, if any.
            let ne = basis.cantilever_count(f) + basis.tip_count(f);
            let off = basis.offset(f);
            if ne == 0 {
                return Mat::zeros(0, n);
            }
            let mut d1 = Mat::<f64>::zeros(ne, ne);
            let mut d2 = Mat::<f64>::zeros(ne, n);
            let mut buf = [0.0; Basis::MAX_SERIES_LEN];
            let mut wfe = [0.0; Basis::MAX_SERIES_LEN];
            for &(x, w) in quad {
                basis.eval(f, k, x, &mut buf[..len]).expect("orders 1, 2 always available");
                let fe = &buf[rig..rig + ne];
                // (w·feₐ)·f_b, column by column: each entry's sum over the
                // points in the same order and its terms the same products.
                for (v, &fa) in wfe[..ne].iter_mut().zip(fe) {
                    *v = w * fa;
                }
                for (b, &fb) in fe.iter().enumerate() {
                    for (v, &wa) in d1.col_as_slice_mut(b).iter_mut().zip(&wfe[..ne]) {
                        *v += wa * fb;
                    }
                }
                for (j, &fq) in buf[..len].iter().enumerate() {
                    for (v, &wa) in d2.col_as_slice_mut(off + j).iter_mut().zip(&wfe[..ne]) {
                        *v += wa * fq;
                    }
                }
            }
            for a in 0..ne {
                for b in 0..a {
                    let s = 0.5 * (d1[(a, b)] + d1[(b, a)]);
                    d1[(a, b)] = s;
                    d1[(b, a)] = s;
                }
            }
            match d1.llt(Side::Lower) {
                Ok(llt) => llt.solve(&d2),
                // D1 is a Gram matrix of linearly independent functions
                // (diagonal, β⁴L δ for bending); fall back to LU just in case.
                Err(_) => d1.partial_piv_lu().solve(&d2),
            }
        };
        Recovery { v: fam(Strain::VCurvature), w: fam(Strain::WCurvature), phi: fam(Strain::Twist) }
    }

    /// The recovery of a model with joints ([`StructuralModel::with_joints`]):
    /// column `j` of q moves to `map[j]` of the enriched q (N = `n`). The
    /// release functions have no regular curvature or twist rate (R'' = 0,
    /// S' = 0), so their columns of D2 are zero: a free joint strains
    /// nothing.
    pub(crate) fn embed(&self, map: &[usize], n: usize) -> Recovery {
        let e = |m: &Mat<f64>| {
            let mut out = Mat::<f64>::zeros(m.nrows(), n);
            for (s, &t) in map.iter().enumerate() {
                for a in 0..m.nrows() {
                    out[(a, t)] = m[(a, s)];
                }
            }
            out
        };
        Recovery { v: e(&self.v), w: e(&self.w), phi: e(&self.phi) }
    }

    /// The `N_e × N` matrix `D1⁻¹D2` of one family.
    pub fn matrix(&self, s: Strain) -> &Mat<f64> {
        match s {
            Strain::VCurvature => &self.v,
            Strain::WCurvature => &self.w,
            Strain::Twist => &self.phi,
        }
    }
}

impl StructuralModel {
    /// Row over q (`row.len() == N`) with `strain(x) = row · q`:
    /// `F_e(x)ᵀ D1⁻¹ D2` (Eqs. 12, 14). Allocation-free.
    ///
    /// # Panics
    /// If `row.len() != N`.
    pub fn strain_row(&self, s: Strain, x: f64, row: &mut [f64]) {
        let n = self.n();
        assert_eq!(row.len(), n, "strain_row: row must have length N = {n}");
        row.fill(0.0);
        self.strain_row_add(s, x, 1.0, row);
    }

    /// Row over q (`row.len() == N`) with `moment(x) = row · q` (Eq. 11, with
    /// `M_η = −EI_flap w_e,xx`), section properties taken at `x`. On a
    /// twisted section (θ_s ≠ 0) the bending moments are about the blade's
    /// fixed axes: `M_ζ = EI_vv v_e,xx + EI_vw w_e,xx`,
    /// `M_η = −(EI_vw v_e,xx + EI_ww w_e,xx)` ([`crate::model::blade::SectionProps::bending_stiffness`]).
    /// Allocation-free.
    ///
    /// # Panics
    /// If `row.len() != N`.
    pub fn resultant_row(&self, r: Resultant, x: f64, row: &mut [f64]) {
        let p = self.blade().props_at(x);
        let (ei_vv, ei_ww, ei_vw) = p.bending_stiffness();
        // The moments about the blade's fixed y (lag) and z (flap) axes; on
        // a twisted section each takes both curvatures.
        let (first, second) = match r {
            Resultant::MEta => ((Strain::WCurvature, -ei_ww), Some((Strain::VCurvature, -ei_vw))),
            Resultant::MZeta => ((Strain::VCurvature, ei_vv), Some((Strain::WCurvature, ei_vw))),
            Resultant::MX => ((Strain::Twist, p.torsion_stiffness), None),
        };
        let n = self.n();
        assert_eq!(row.len(), n, "resultant_row: row must have length N = {n}");
        row.fill(0.0);
        self.strain_row_add(first.0, x, first.1, row);
        if let Some((s, k)) = second.filter(|&(_, k)| k != 0.0) {
            self.strain_row_add(s, x, k, row);
        }
    }

    /// `row += scale · (strain row of s at x)`, allocation-free: the one
    /// evaluation behind [`Self::strain_row`] and [`Self::resultant_row`].
    fn strain_row_add(&self, s: Strain, x: f64, scale: f64, row: &mut [f64]) {
        let (f, k) = s.field_and_order();
        let len = self.basis.len(f);
        let rig = self.basis.rigid_count(f);
        let ne = self.basis.cantilever_count(f) + self.basis.tip_count(f);
        let mut buf = [0.0; Basis::MAX_SERIES_LEN];
        self.basis.eval(f, k, x, &mut buf[..len]).expect("orders 1, 2 always available");
        let fe = &buf[rig..rig + ne];
        let r = self.recovery.matrix(s);
        for (j, out) in row.iter_mut().enumerate() {
            *out += scale * fe.iter().enumerate().map(|(a, &fa)| fa * r[(a, j)]).sum::<f64>();
        }
    }
}
