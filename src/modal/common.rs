//! Pieces shared by the solve paths of [`crate::modal`] (the dispatch in
//! [`solve`](mod@crate::modal::solve), [`crate::modal::pencil`] and
//! [`crate::modal::null_space`]): the eigenpairs they return, the
//! Frobenius norm, the scaled condition rows and the dominant family.
//!
//! The rows are scaled as the pencil of Eq. (28) is: with the reference
//! frequency ω_ref = √(‖C̃‖/‖Ã‖) (1 when either norm is 0), row i of
//! [R1 | ω_ref R2] is divided by its norm
//!
//! ```text
//! ρᵢ = ‖[R1ᵢ | ω_ref R2ᵢ]‖,   R1ᵢ′ = R1ᵢ / ρᵢ,   R2ᵢ′ = ω_ref R2ᵢ / ρᵢ
//! ```
//!
//! (a row of zeros is left as it is), so that every row is O(1) whatever
//! the units of its condition: the rank check, the null-space basis of R1
//! and the scaled pencil all read these rows.
//!
//! This module depends on no other part of [`crate::modal`].

use crate::constraints::assemble::System;
use crate::model::dofs::FamilyRef;
use crate::model::DofMap;
use faer::{c64, Mat};

/// Eigenpairs (s, q, λ) of one solve path, before they are described;
/// λ may carry the stiff springs' forces after the Nλ multipliers.
pub(crate) type Raw = Vec<(c64, Vec<c64>, Vec<c64>)>;

/// The Frobenius norm ‖m‖.
pub(crate) fn fro(m: &Mat<f64>) -> f64 {
    m.norm_l2()
}

/// ω_ref = √(‖C̃‖/‖Ã‖), or 1 when either norm is 0.
fn omega_ref(sys: &System) -> f64 {
    let (c, a) = (fro(&sys.c), fro(&sys.a));
    if c > 0.0 && a > 0.0 {
        (c / a).sqrt()
    } else {
        1.0
    }
}

/// Row-normalised [R1 | ω_ref R2]: (R1′, R2′, ρ, ω_ref).
pub(crate) fn scaled_rows(sys: &System) -> (Mat<f64>, Mat<f64>, Vec<f64>, f64) {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let w = omega_ref(sys);
    let mut r1 = sys.r1.clone();
    let mut r2 = Mat::zeros(nl, n);
    let mut rho = vec![1.0; nl];
    for i in 0..nl {
        let mut s2 = 0.0;
        for j in 0..n {
            r2[(i, j)] = w * sys.r2[(i, j)];
            s2 += r1[(i, j)].powi(2) + r2[(i, j)].powi(2);
        }
        let s = s2.sqrt();
        if s > 0.0 {
            rho[i] = s;
            for j in 0..n {
                r1[(i, j)] /= s;
                r2[(i, j)] /= s;
            }
        }
    }
    (r1, r2, rho, w)
}

/// The family holding most of Σ weight(i) over its q range; none when
/// that sum is not positive.
pub(crate) fn dominant_family(dofs: &DofMap, weight: impl Fn(usize) -> f64) -> Option<FamilyRef> {
    // The last of equal sums, as `Iterator::max_by` picks.
    let sums = dofs.families().iter().map(|d| (d.family, d.range.clone().map(&weight).sum::<f64>()));
    let (f, sum) = sums.max_by(|a, b| a.1.total_cmp(&b.1))?;
    (sum > 0.0).then_some(f)
}
