//! Structural damping as ElastoDyn applies it: modal damping of the
//! blade's own cantilever modes (docs/blade.md, "Structural damping").
//!
//! ElastoDyn damps each of its blade modes by `c = 2ζ m ω₀` in that mode's
//! generalized coordinate (`CBF = 0.01·BldFDamp·KBF/(π·FreqBF)`, ω₀ the
//! non-rotating frequency), whatever the rotor speed. Here the same modes
//! are the non-rotating cantilever's (Ω = 0; v′ = w′ = φ = 0 at the root,
//! and v = w = u = 0 there with root translation): with Z a basis of the
//! coordinates that meet those root conditions,
//!
//! ```text
//! Zᵀ C0 Z y = ω² Zᵀ A Z y,   φ = Z y,   φᵀ A φ = 1,
//! [B] = Σₖ 2 ζₖ ωₖ (A φₖ)(A φₖ)ᵀ
//! ```
//!
//! over the lowest flap modes (ζ from [`StructuralDamping::flap`]) and the
//! lowest edge modes ([`StructuralDamping::edge`]), each mode's family the
//! one with most of its kinetic energy. On the cantilever at rest the
//! damped system then decouples exactly: those modes have s = −ζω ± iω√(1 −
//! ζ²), ζ as given, and every other mode is undamped. B depends on the
//! blade alone, so it is computed once with A and C (Eq. 1), not per rotor
//! speed. nalgebra's Cholesky and symmetric eigensolver (a one-off
//! N ≤ 480 problem per blade).

use crate::model::basis::Field;
use crate::model::blade::StructuralDamping;
use crate::model::dofs::Family;
use crate::model::structural::StructuralModel;
use faer::Mat;
use nalgebra::{DMatrix, SymmetricEigen};

/// The damping matrix \[B\] of `model`'s blade (module docs); zero when
/// the blade has no structural damping, or when the cantilever's matrices
/// cannot be factored (a blade file cannot give such a blade).
pub(crate) fn matrix(model: &StructuralModel, spec: &StructuralDamping) -> Mat<f64> {
    let n = model.n();
    let mut b = Mat::<f64>::zeros(n, n);
    if spec.is_none() {
        return b;
    }
    let basis = &model.basis;
    // The root conditions of the cantilever, as rows over q.
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut push = |f: Field, k: usize| {
        let mut r = vec![0.0; n];
        if basis.field_row(f, k, 0.0, &mut r).is_ok() && r.iter().any(|&x| x != 0.0) {
            rows.push(r);
        }
    };
    push(Field::V, 1);
    push(Field::W, 1);
    push(Field::Phi, 0);
    if basis.coordinates().root_translation {
        push(Field::V, 0);
        push(Field::W, 0);
        if let Some(i) = basis.axial_range().next() {
            let mut r = vec![0.0; n];
            r[i] = 1.0;
            rows.push(r);
        }
    }
    // Z: the trailing columns of the full Q of Rᵀ = Q R̂ span the rows'
    // null space (faer's QR: nalgebra's is thin). The rows are
    // independent: each picks a different series' root value or slope.
    let k = rows.len();
    let rt = Mat::<f64>::from_fn(n, k, |i, j| rows[j][i]);
    let q = rt.qr().compute_Q();
    let m = n - k;
    let z = DMatrix::from_fn(n, m, |i, j| q[(i, k + j)]);
    let a = DMatrix::from_fn(n, n, |i, j| model.a[(i, j)]);
    let c0 = DMatrix::from_fn(n, n, |i, j| model.c0[(i, j)]);
    let (ma, kc) = (z.transpose() * &a * &z, z.transpose() * &c0 * &z);
    let Some(chol) = ma.cholesky() else { return b };
    let l = chol.l();
    let Some(linv) = l.clone().try_inverse() else { return b };
    let h = &linv * kc * linv.transpose();
    let eig = SymmetricEigen::new(0.5 * (&h + h.transpose()));
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let dofs = model.dofs();
    let (v, w) = (dofs.range(Field::V), dofs.range(Field::W));
    let (mut flap, mut edge) = (0usize, 0usize);
    for i in order {
        let lam = eig.eigenvalues[i];
        if lam.is_nan() || lam <= 0.0 {
            continue;
        }
        // φ = Z L⁻ᵀ y, mass-normalised (φᵀAφ = yᵀy = 1).
        let phi = &z * (linv.transpose() * eig.eigenvectors.column(i));
        let aphi = &a * &phi;
        let share = |r: &std::ops::Range<usize>| -> f64 { r.clone().map(|k| phi[k] * aphi[k]).sum() };
        let family = if share(&w) >= share(&v) { Family::Flap } else { Family::Lag };
        let zeta = match family {
            Family::Flap => {
                flap += 1;
                spec.flap.get(flap - 1)
            }
            _ => {
                edge += 1;
                spec.edge.get(edge - 1)
            }
        };
        if let Some(&zeta) = zeta.filter(|&&z| z != 0.0) {
            let c = 2.0 * zeta * lam.sqrt();
            for jj in 0..n {
                for ii in 0..n {
                    b[(ii, jj)] += c * aphi[ii] * aphi[jj];
                }
            }
        }
        if flap >= spec.flap.len() && edge >= spec.edge.len() {
            break;
        }
    }
    b
}
