//! Errors of the modal solve: [`EigenError`], the error of
//! [`solve`](fn@crate::modal::solve::solve) and of every path to the
//! finite eigenvalues of the pencil (s E + F) X = 0 of Eq. (28), and the
//! two kernels' own, [`FastError`] ([`crate::modal::undamped`]: the
//! Cholesky Ã = L Lᵀ, the QR of R̂ᵀ = (R1 L⁻ᵀ)ᵀ and the symmetric solve of
//! Zᵀ Ĉ Z) and [`DampedError`] ([`crate::modal::damped`]: the reduction
//! to σ x = A x), with the mapping of each kernel's error to
//! [`EigenError`].
//!
//! This module depends on no other part of [`crate::modal`].

use crate::model::dofs::FamilyRef;
use auxblade_dense::real_eigen::SchurError;

/// Errors of the eigen solve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EigenError {
    #[error("the eigen decomposition did not converge")]
    NoConvergence,
    #[error("the null-space method needs R2 = 0 (no velocity terms in the conditions)")]
    NeedsR2Zero,
    #[error("the reduced mass matrix ZᵀÃZ is not positive definite: the conditions and mass loads leave a massless motion")]
    MassNotDefinite,
    #[error("condition rows are linearly dependent (rank {rank} of {rows}); rows {dependent:?} depend on the others")]
    DependentRows { rank: usize, rows: usize, dependent: Vec<usize> },
    #[error("non-finite entries in the system matrices")]
    NonFinite,
    #[error("the damped reduction does not apply: {0}; use the pencil method")]
    ReductionNotApplicable(&'static str),
    /// det(sE + F) vanishes for every s (checked at three sample values of
    /// s on the scaled pencil): the eigenvalues are indeterminate.
    #[error("the pencil sE + F of Eq. (28) is singular for every s (smallest relative singular value {sigma_min:.1e} at three sample s), so it determines no eigenvalues — {}", match family { Some(f) => format!("the conditions and loads leave a {} motion with no mass, stiffness or constraint (check mass loads and velocity (dot) conditions)", f.name()), None => "the constraint reactions (Lagrange multipliers) are indeterminate: a velocity condition repeats the time derivative of a position condition (e.g. `dot(phi) = 0` beside `phi = 0`); remove one of them".into() })]
    SingularPencil { sigma_min: f64, family: Option<FamilyRef> },
    /// ZᵀÃZ is not positive definite, with the offending motion's family.
    #[error("the reduced mass matrix ZᵀÃZ is not positive definite: the conditions and mass loads leave a {} motion, mostly {} (smallest eigenvalue of ZᵀÃZ {min_eig:.1e} × the largest in magnitude); {}", if *.min_eig < 0.0 { "negative-mass" } else { "massless" }, .family.name(), massless_advice(*.min_eig, .family))]
    MasslessMotion { family: FamilyRef, min_eig: f64 },
}

/// What to check for a massless motion: a `mass` load, or, where the
/// smallest eigenvalue is at the rounding of the largest (|λ| ≤ 1e-12 of
/// it), a family whose own inertia is that far below the others' — a
/// blade file's placeholder rotary inertias, whose series the solve can no
/// longer tell apart at this many coordinates.
fn massless_advice(min_eig: f64, family: &FamilyRef) -> String {
    let sym = family.family.symbol();
    if min_eig.abs() <= 1e-12 {
        format!(
            "that is at the rounding of the matrix: the {} inertia may be far below the rest (a placeholder rotary inertia in the blade file) for this many coordinates; fewer coordinates, or the section's real inertia, resolve it; else check `mass` loads on {sym}",
            family.name()
        )
    } else {
        format!("check `mass` loads on {sym}")
    }
}

impl EigenError {
    /// The damped kernel's failure in this module's terms.
    pub fn from_damped(e: DampedError) -> EigenError {
        match e {
            DampedError::NeedsPencil(why) => EigenError::ReductionNotApplicable(why),
            DampedError::Dependent => EigenError::from_kernel(FastError::Dependent, 0),
            DampedError::NoConvergence => EigenError::NoConvergence,
        }
    }

    /// The kernel's failure in this module's terms (`nl` condition rows; the
    /// kernel does not say which rows depend on which, so all are named).
    pub fn from_kernel(e: FastError, nl: usize) -> EigenError {
        match e {
            FastError::MassNotDefinite => EigenError::MassNotDefinite,
            FastError::Dependent => EigenError::DependentRows { rank: nl.saturating_sub(1), rows: nl, dependent: (0..nl).collect() },
            FastError::NoConvergence => EigenError::NoConvergence,
        }
    }
}

/// Why the undamped kernel ([`crate::modal::undamped`]) could not solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum FastError {
    #[error("Ã is not positive definite")]
    MassNotDefinite,
    #[error("condition rows are linearly dependent")]
    Dependent,
    #[error("the QL iteration did not converge")]
    NoConvergence,
}

/// Why the damped kernel ([`crate::modal::damped`]) did not solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum DampedError {
    /// The reduction does not apply or would be ill-conditioned; use the
    /// full pencil.
    #[error("the damped reduction does not apply ({0}); use the full pencil")]
    NeedsPencil(&'static str),
    #[error("condition rows are linearly dependent")]
    Dependent,
    #[error("the QR iteration did not converge")]
    NoConvergence,
}

impl From<SchurError> for DampedError {
    fn from(e: SchurError) -> DampedError {
        match e {
            SchurError::NoConvergence => DampedError::NoConvergence,
            SchurError::NonFinite => DampedError::NeedsPencil("non-finite reduced matrix"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dofs::Family;

    /// A massless motion at the matrix's rounding names the placeholder
    /// inertia; a clearly negative one, the `mass` loads.
    #[test]
    fn a_massless_motion_at_the_rounding_points_at_placeholder_inertias() {
        let phi = FamilyRef::first(Family::Torsion);
        let e = EigenError::MasslessMotion { family: phi, min_eig: 3.8e-19 }.to_string();
        assert!(
            e.contains("at the rounding of the matrix") && e.contains("placeholder rotary inertia") && e.contains("fewer coordinates"),
            "{e}"
        );
        let e = EigenError::MasslessMotion { family: FamilyRef::first(Family::Flap), min_eig: -0.3 }.to_string();
        assert!(e.contains("negative-mass") && e.contains("check `mass` loads on w") && !e.contains("rounding"), "{e}");
    }
}
