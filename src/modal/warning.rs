//! What an eigen solve ([`crate::modal::solve()`]) warns of, typed: the
//! loss of accuracy it detects and the modes a user should not read as
//! ordinary ones.

use std::fmt;

/// A warning of one eigen solve.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveWarning {
    /// Stiff springs (condition number from 1, k) kept in C̃ by a path that
    /// does not split them off: |s|² is resolved only to about `bound`
    /// ((rad/s)²), as 1e3·ε/2·n·max(C̃ᵢᵢ/Ãᵢᵢ).
    StiffSprings { springs: Vec<(usize, f64)>, bound: f64 },
    /// A mode (at `frequency_rad_s`) whose relative residual of Eq. (28)
    /// exceeds the warning level.
    Residual { frequency_rad_s: f64, residual: f64 },
    /// Blade modes with Re s > 0 (each `[Re s, Im s]`).
    Unstable { eigenvalues: Vec<[f64; 2]> },
    /// Modes (listed numbers, from 1) with s = 0 exactly that move
    /// coordinates nothing restrains.
    Mechanisms { modes: Vec<usize> },
    /// Modes read as s ≈ 0 below what the solve resolves (`resolution`,
    /// rad/s); `pencil_may_resolve` when another path than the pencil
    /// solved them.
    BelowResolution { count: usize, resolution: f64, pencil_may_resolve: bool },
    /// A periodic rotor's modes are Floquet exponents
    /// ([`crate::rotor::floquet`]): integrated in `steps` per period π/Ω,
    /// the largest stated accuracy `worst` (relative to max(|s|, Ω));
    /// `converged` when that met `tol`.
    Floquet { steps: usize, worst: f64, tol: f64, converged: bool, loop_size: usize },
}

impl fmt::Display for SolveWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveWarning::StiffSprings { springs, bound } => {
                let names: Vec<String> = springs.iter().map(|(c, k)| format!("condition {c} (k = {k:e})")).collect();
                write!(
                    f,
                    "stiff spring(s) {}: far stiffer than the blade; with damping (or with this method) they stay in C̃, so |s|² is resolved only to about ±{bound:.1e} (rad/s)²: frequencies below {:.1e} rad/s are unreliable. The undamped solve splits stiff springs off exactly; a rigid connection is best written as a constraint (e.g. `phi = 0`)",
                    names.join(", "),
                    bound.sqrt() * 1e3
                )
            }
            SolveWarning::Residual { frequency_rad_s, residual } => write!(
                f,
                "mode at {frequency_rad_s:.6} rad/s has a relative residual {residual:.1e}: do not trust it beyond {} digits",
                (-residual.log10()).floor().max(0.0)
            ),
            SolveWarning::Unstable { eigenvalues } => {
                let list: Vec<String> = eigenvalues
                    .iter()
                    .map(|[re, im]| format!("s = {re:.6e} {} {:.6e}i", if *im < 0.0 { '-' } else { '+' }, im.abs()))
                    .map(|t| t.replace(" + 0.000000e0i", ""))
                    .collect();
                write!(
                    f,
                    "{} mode(s) with Re s > 0: the blade is unstable at these parameters (divergence if s is real, flutter if not): {}",
                    list.len(),
                    list.join(", ")
                )
            }
            SolveWarning::Mechanisms { modes } => {
                let list: Vec<String> = modes.iter().map(usize::to_string).collect();
                write!(
                    f,
                    "mode(s) {} are mechanisms: s = 0 exactly, a motion of coordinates that no stiffness, spring or condition restrains: a free rigid motion of the blade or of a part of it, such as a joint with no spring at rest",
                    list.join(", ")
                )
            }
            SolveWarning::BelowResolution { count, resolution, pencil_may_resolve } => write!(
                f,
                "{count} mode(s) with |s| ≤ {resolution:.1e} rad/s are below what the solve resolves and read as s ≈ 0: a rigid or free-hinge motion, or a nearly free one (e.g. a very soft spring, or a hinge held only by centrifugal force) whose frequency is not known to better than {resolution:.1e} rad/s{}",
                if *pencil_may_resolve { "; the pencil method works in the original coordinates and may resolve it" } else { "" }
            ),
            SolveWarning::Floquet { steps, worst, tol, converged, loop_size } => {
                if *converged {
                    write!(
                        f,
                        "the support differs in x and y: the modes are Floquet exponents in the turning frame (the monodromy over half a revolution in {steps} steps, {loop_size} modes reached by the periodic terms), each within {worst:.1e} of max(|s|, Ω) of its integration; energy shares, patterns and whirl are those of the averaged support's mode it continues"
                    )
                } else {
                    write!(
                        f,
                        "the Floquet exponents reached only {worst:.1e} of max(|s|, Ω) at {steps} steps per half revolution, not the {tol:.0e} asked: their last digits are not resolved"
                    )
                }
            }
        }
    }
}
