//! The axial field u of a blade that stretches: its energies in \[A\], C0
//! and C2 of Eq. (1) (docs/blade.md, "Offsets as BModes defines them").
//!
//! BModes measures the offsets from a reference axis, takes its beam line
//! through the shear centre and lets EA act at the tension centre, d = e_t −
//! e_s from it along the chord. The fibre at the tension centre strains by
//! u′ − d κ_c, with κ_c = c v″ + s w″ the edgewise curvature (c, s = cos,
//! sin θ_s), so the section adds
//!
//! ```text
//! T = ½∫ m u̇²,     U = ½∫ EA (u′ − d κ_c)²,     U/Ω² = −½∫ m cos²β u²
//! ```
//!
//! to the energies of [`crate::model::structural`], whose `lag_stiffness` is
//! about the tension centre (EI_edge − EA d²): the sum is BModes' strain
//! energy `½∫ EA u′² − 2 EA d u′ κ_c + EI_edge κ_c²` (pyBmodes 1.19.1,
//! `fem/element.py`: the axial–lag and axial–flap blocks −EA d c, −EA d s),
//! and with u left static (u′ = d κ_c) it is the inextensional model again.
//! The last term is the centrifugal softening of radial motion (β the
//! precone), which BModes leaves out; it moves the bending modes by about
//! (Ω/ω_u)² of the axial effect, ω_u the first axial frequency. The Coriolis
//! coupling of u̇ with v is left out, as it is for v̇ with w: \[B\] stays zero.
//! The tip body moves with u(L) too (`T = ½ M u̇(L)²`).
//!
//! With g the row over q of `u′ − d κ_c` at x and h the row of u,
//! `C0 += ∫ EA g gᵀ`, `A += ∫ m h hᵀ`, `C2 −= ∫ m cos²β h hᵀ`: one
//! rank-one update per quadrature point, over the v, w and u entries only.

use crate::model::basis::{Basis, Field};
use crate::model::blade::Blade;
use faer::Mat;

/// The rows g (of u′ − d κ_c) and h (of u) of one point, sparse: (index in
/// q, value), nonzero entries only.
struct AxialRows {
    g: Vec<(usize, f64)>,
    h: Vec<(usize, f64)>,
    /// EA at the point.
    ea: f64,
    /// m at the point.
    mass: f64,
}

impl AxialRows {
    /// The rows at `x` of `basis` on `blade`.
    fn at(basis: &Basis, blade: &Blade, x: f64) -> AxialRows {
        let p = blade.props_at(x);
        let d = p.tension_centre_offset - p.shear_centre_offset;
        let (s, c) = p.structural_twist.sin_cos();
        let mut out = AxialRows {
            g: Vec::with_capacity(basis.n()),
            h: Vec::with_capacity(basis.axial_range().len()),
            ea: p.axial_stiffness,
            mass: p.mass,
        };
        let mut buf = [0.0; Basis::MAX_SERIES_LEN];
        for (f, k) in [(Field::V, c), (Field::W, s)] {
            let r = basis.range(f);
            let k = -d * k;
            if k == 0.0 || basis.eval(f, 2, x, &mut buf[..r.len()]).is_err() {
                continue;
            }
            out.g.extend(r.zip(&buf).filter(|(_, &v)| v != 0.0).map(|(i, &v)| (i, k * v)));
        }
        let mut uu = [[0.0; Basis::MAX_SERIES_LEN]; 2];
        basis.eval_axial(x, &mut uu);
        for (j, i) in basis.axial_range().enumerate() {
            if uu[1][j] != 0.0 {
                out.g.push((i, uu[1][j]));
            }
            if uu[0][j] != 0.0 {
                out.h.push((i, uu[0][j]));
            }
        }
        out
    }
}

/// Adds the axial energies of every quadrature point `quad` (x, weight) to
/// `a`, `c0` and `c2` (module docs). A joint's release functions need no
/// border here: off its station they have no curvature.
pub(crate) fn add(basis: &Basis, blade: &Blade, quad: &[(f64, f64)], a: &mut Mat<f64>, c0: &mut Mat<f64>, c2: &mut Mat<f64>) {
    let cb2 = blade.precone.cos().powi(2);
    for &(x, wq) in quad {
        let r = AxialRows::at(basis, blade, x);
        let k = wq * r.ea;
        for &(i, gi) in &r.g {
            for &(j, gj) in &r.g {
                c0[(i, j)] += k * gi * gj;
            }
        }
        let m = wq * r.mass;
        for &(i, hi) in &r.h {
            for &(j, hj) in &r.h {
                a[(i, j)] += m * hi * hj;
                c2[(i, j)] -= m * cb2 * hi * hj;
            }
        }
    }
}

/// The tip body's axial share: its centre of mass moves axially by
/// `u(L) − e_v v′(L) − e_w w′(L)` (the slopes' part is in
/// [`crate::model::blade::TipMass::matrices`]), so
/// `A += M h hᵀ − M (h aᵀ + a hᵀ)` with a the row of `e_v v′ + e_w w′` at
/// L (BModes' tip-mass block: axial–v′ entry −M cm_loc), and
/// `C2 −= M cos²β h hᵀ`. The centrifugal cross term of u with the slopes
/// is not modelled: it matters only on a rotating blade that stretches and
/// carries an offset tip body.
pub(crate) fn add_tip(basis: &Basis, blade: &Blade, a: &mut Mat<f64>, c2: &mut Mat<f64>) {
    let tip = &blade.tip_mass;
    let m = tip.mass;
    if m == 0.0 || basis.axial_range().is_empty() {
        return;
    }
    let cb2 = if tip.inertia_only { 0.0 } else { blade.precone.cos().powi(2) };
    let r = AxialRows::at(basis, blade, blade.length);
    for &(i, hi) in &r.h {
        for &(j, hj) in &r.h {
            a[(i, j)] += m * hi * hj;
            c2[(i, j)] -= m * cb2 * hi * hj;
        }
    }
    let mut slopes = vec![0.0; basis.n()];
    let mut row = vec![0.0; basis.n()];
    for (f, e) in [(Field::V, tip.cm_offset), (Field::W, tip.cm_flap_offset)] {
        if e != 0.0 && basis.field_row(f, 1, blade.length, &mut row).is_ok() {
            slopes.iter_mut().zip(&row).for_each(|(s, r)| *s += e * r);
        }
    }
    for &(i, hi) in &r.h {
        for (j, &sj) in slopes.iter().enumerate().filter(|(_, s)| **s != 0.0) {
            a[(i, j)] -= m * hi * sj;
            a[(j, i)] -= m * hi * sj;
        }
    }
}
