//! Exact complex eigenvalues of a uniform torsion bar with a root spring and
//! a root viscous damper (the "exact" column of the paper's Table 1).
//!
//! # Problem
//!
//! A uniform, nonrotating bar of length `L`, torsional stiffness `GJ` and polar
//! mass moment of inertia per unit length `I_p` (= `MI_yy + MI_zz`) obeys
//!
//! ```text
//! I_p φ_tt = GJ φ_xx,            0 < x < L,
//! GJ φ_x(0) = k φ(0) + c φ_t(0)  (root spring k, root damper c),
//! GJ φ_x(L) = 0                  (free tip).
//! ```
//!
//! With `φ = cos(κ(L − x)) e^{st}` and `κ² = −s² I_p / GJ` the tip condition
//! holds identically and the root condition gives the characteristic equation
//! `GJ κ tan(κL) = k + c s`, written without poles as
//! `GJ κ sin(κL) − (k + c s) cos(κL) = 0`.
//!
//! Substituting `κ = −i s a`, `a = sqrt(I_p/GJ)`, and the dimensionless
//! eigenvalue `u = s a L` turns this into the entire function
//!
//! ```text
//! g(u) = u sinh u + (β + γ u) cosh u = 0,   β = k L / GJ,   γ = c / sqrt(GJ I_p),
//! ```
//!
//! (`g = −(L/GJ)·[GJ κ sin κL − (k + c s) cos κL]`), and `s = u / (a L)`.
//! `γ` is the damper's impedance relative to the bar's characteristic
//! impedance `Z = sqrt(GJ I_p)`.
//!
//! # Method
//!
//! For `c = 0` the roots are `u = i θ_n` with `θ_n tan θ_n = β`,
//! `θ_n ∈ ((n−1)π, (n−½)π)`, found by bisection. The damped roots are then
//! followed by Newton continuation in `μ = γ/(1+γ) ∈ [0, 1]` on the homotopy
//!
//! ```text
//! g_μ(u) = (1 − μ)(u sinh u + β cosh u) + μ u cosh u  (= g(u)/(1+γ)),
//! ```
//!
//! which joins the undamped bar (`μ = 0`) to the clamped–free bar (`μ = 1`,
//! `cosh u = 0`, `s = i (2n−1)π/(2L) sqrt(GJ/I_p)`), so any `c ∈ [0, ∞]` is
//! reached in a bounded number of steps. Each step uses a linear predictor
//! from the previous two points and halves itself if Newton does not converge
//! or the root jumps. Only the oscillatory branches issuing from the undamped
//! modes are returned; for `γ > 1` the equation also has a purely real
//! (overdamped relaxation) root, which is not one of these branches.
//!
//! With `k = 0` the first undamped root is the rigid rotation `s = 0`; it stays
//! an exact root for every `c` and is returned as such. If a branch becomes
//! overdamped (only for a very soft spring, `β ≪ 1`, whose first mode is a
//! near-rigid spring–damper oscillator with critical damping near
//! `2 sqrt(k I_p L)`), it reaches the real axis and the returned root is real
//! (`Im s = 0`). For the paper's blade (`β ≈ 7.06`) all branches stay complex
//! for every `c`.

use faer::c64;
use thiserror::Error;

/// Errors of the exact torsion-bar solver.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ExactError {
    /// A parameter is NaN, infinite (where not allowed), negative or zero.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidInput { name: &'static str, value: f64, reason: &'static str },
    /// `n_modes` was zero.
    #[error("n_modes must be at least 1")]
    NoModes,
    /// Newton continuation failed to follow a branch.
    #[error("continuation of torsion mode {mode} failed at gamma = {gamma}")]
    NoConvergence { mode: usize, gamma: f64 },
    /// The final root did not reach the residual tolerance.
    #[error("torsion mode {mode}: relative residual {residual:e} above {tolerance:e}")]
    Residual { mode: usize, residual: f64, tolerance: f64 },
}

/// One complex eigenvalue of the damped torsion bar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionRoot {
    /// Eigenvalue `s` (1/s), `Re s ≤ 0`, `Im s ≥ 0`; motion `∝ e^{st}`.
    pub s: c64,
    /// Relative residual (see [`TorsionBar::relative_residual`]) at the
    /// returned root (`0` for the exact rigid root of a free bar).
    pub residual: f64,
    /// Newton iterations spent at the final parameter value.
    pub iterations: usize,
    /// Continuation steps taken from the undamped root.
    pub continuation_steps: usize,
}

/// Uniform torsion bar with root spring and damper (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionBar {
    /// GJ (N m²), > 0.
    pub gj: f64,
    /// Polar mass moment of inertia per unit length I_p (kg m), > 0.
    pub ip: f64,
    /// Length L (m), > 0.
    pub length: f64,
    /// Root torsional spring k (N m/rad), ≥ 0.
    pub k: f64,
    /// Root viscous damper c (N m s/rad), ≥ 0; `+∞` means clamped.
    pub c: f64,
}

/// Tolerance on the relative residual of every returned root.
pub const RESIDUAL_TOLERANCE: f64 = 1e-12;

impl TorsionBar {
    fn validate(&self) -> Result<(), ExactError> {
        let positive = |name, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(ExactError::InvalidInput { name, value, reason: "must be finite and positive" })
            }
        };
        positive("gj", self.gj)?;
        positive("ip", self.ip)?;
        positive("length", self.length)?;
        if !(self.k.is_finite() && self.k >= 0.0) {
            return Err(ExactError::InvalidInput { name: "k", value: self.k, reason: "must be finite and non-negative" });
        }
        if self.c.is_nan() || self.c < 0.0 {
            return Err(ExactError::InvalidInput { name: "c", value: self.c, reason: "must be non-negative (+inf allowed)" });
        }
        Ok(())
    }

    /// `β = k L / GJ`.
    pub fn beta(&self) -> f64 {
        self.k * self.length / self.gj
    }

    /// `γ = c / sqrt(GJ I_p)` (infinite for a clamped root).
    pub fn gamma(&self) -> f64 {
        self.c / (self.gj * self.ip).sqrt()
    }

    /// `a L = L sqrt(I_p/GJ)`: `u = s a L`.
    pub fn a_l(&self) -> f64 {
        self.length * (self.ip / self.gj).sqrt()
    }

    /// The dimensional characteristic function
    /// `GJ κ sin(κL) − (k + c s) cos(κL)` at `s` (finite `c` only).
    pub fn characteristic(&self, s: c64) -> c64 {
        let a = (self.ip / self.gj).sqrt();
        let kappa = c64::new(0.0, -1.0) * s * a;
        let kl = kappa * self.length;
        kappa * self.gj * kl.sin() - (s * self.c + self.k) * kl.cos()
    }

    /// Relative residual of the dimensionless equation `g(u) = 0` at `s`:
    /// `|g(u)| / (cosh(Re u) · (|u| + β + γ|u|))`, i.e. `|g|` relative to the
    /// size of its terms before cancellation (`cosh(Re u)` bounds `|sinh u|`,
    /// `|cosh u|` and their rounding errors; near a zero of `cosh u`, as for
    /// heavy damping, `|cosh u|` itself would be below its own rounding error).
    /// For `c = ∞` the residual of `u cosh u` is used.
    pub fn relative_residual(&self, s: c64) -> f64 {
        let u = s * self.a_l();
        let gamma = self.gamma();
        let (w0, w1) = if gamma.is_infinite() { (0.0, 1.0) } else { (1.0, gamma) };
        let (g, _, scale) = homotopy(u, self.beta(), w0, w1);
        if scale == 0.0 {
            g.norm()
        } else {
            g.norm() / scale
        }
    }

    /// The first `n_modes` oscillatory eigenvalues, ordered by `Im s`.
    pub fn eigenvalues(&self, n_modes: usize) -> Result<Vec<TorsionRoot>, ExactError> {
        self.validate()?;
        if n_modes == 0 {
            return Err(ExactError::NoModes);
        }
        let beta = self.beta();
        let gamma = self.gamma();
        // Final homotopy weights computed directly (no 1 − μ cancellation).
        let (w0, w1) = if gamma.is_infinite() { (0.0, 1.0) } else { (1.0 / (1.0 + gamma), gamma / (1.0 + gamma)) };
        let thetas = undamped_roots(beta, n_modes);
        let scale = 1.0 / self.a_l();
        let mut roots = Vec::with_capacity(n_modes);
        for (idx, &theta) in thetas.iter().enumerate() {
            let mode = idx + 1;
            if theta == 0.0 {
                // Free bar (k = 0): rigid rotation, g(0) = 0 for every γ.
                roots.push(TorsionRoot { s: c64::new(0.0, 0.0), residual: 0.0, iterations: 0, continuation_steps: 0 });
                continue;
            }
            let (u, iterations, steps) = follow_branch(beta, theta, w0, w1, mode)?;
            let s = u * scale;
            let residual = self.relative_residual(s);
            if residual > RESIDUAL_TOLERANCE {
                return Err(ExactError::Residual { mode, residual, tolerance: RESIDUAL_TOLERANCE });
            }
            roots.push(TorsionRoot { s, residual, iterations, continuation_steps: steps });
        }
        roots.sort_by(|a, b| a.s.im.total_cmp(&b.s.im));
        Ok(roots)
    }
}

/// First `n_modes` complex eigenvalues `s` (Re < 0, Im > 0 for `0 < c < ∞`)
/// of a uniform torsion bar with root spring `k` and root damper `c`, free
/// tip; see the module documentation for the equations. `c = +∞` gives the
/// clamped–free bar.
pub fn torsion_bar_eigenvalues(gj: f64, ip: f64, length: f64, k: f64, c: f64, n_modes: usize) -> Result<Vec<TorsionRoot>, ExactError> {
    TorsionBar { gj, ip, length, k, c }.eigenvalues(n_modes)
}

/// Roots `θ_n ∈ [(n−1)π, (n−½)π)` of `θ tan θ = β` (β ≥ 0), by bisection on
/// the pole-free form `θ sin θ − β cos θ`. For `β = 0` the first root is `0`.
pub fn undamped_roots(beta: f64, n_modes: usize) -> Vec<f64> {
    use std::f64::consts::PI;
    let h = |t: f64| t * t.sin() - beta * t.cos();
    (1..=n_modes)
        .map(|n| {
            let mut lo = (n as f64 - 1.0) * PI;
            let mut hi = (n as f64 - 0.5) * PI;
            let h_lo = h(lo);
            if beta == 0.0 {
                return lo;
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                let hm = h(mid);
                if hm == 0.0 {
                    return mid;
                }
                if (hm < 0.0) == (h_lo < 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        })
        .collect()
}

/// `g_μ(u)` and its derivative with weights `w0 = 1 − μ`, `w1 = μ`.
fn homotopy(u: c64, beta: f64, w0: f64, w1: f64) -> (c64, c64, f64) {
    let (sh, ch) = (u.sinh(), u.cosh());
    let ush = u * sh;
    let uch = u * ch;
    let g = (ush + ch * beta) * w0 + uch * w1;
    let dg = (sh + uch + sh * beta) * w0 + (ch + ush) * w1;
    // Size of the terms before cancellation: cosh(Re u) ≥ |sinh u|, |cosh u|.
    let bound = u.re.abs().cosh();
    let scale = bound * (w0 * (u.norm() + beta) + w1 * u.norm());
    (g, dg, scale)
}

/// Newton iteration on `g_μ`; returns the root and iteration count if it
/// converges to a relative residual of a few ulps.
fn newton(mut u: c64, beta: f64, w0: f64, w1: f64) -> Option<(c64, usize)> {
    let mut converged_at = None;
    for it in 1..=60 {
        let (g, dg, scale) = homotopy(u, beta, w0, w1);
        if !(g.re.is_finite() && g.im.is_finite()) || dg.norm() == 0.0 {
            return None;
        }
        let du = g / dg;
        u -= du;
        let small = du.norm() <= 4.0 * f64::EPSILON * u.norm().max(1e-300);
        let resid_ok = scale > 0.0 && g.norm() <= 1e-14 * scale;
        if small || resid_ok {
            // Two polishing steps after first meeting the criterion.
            let done = converged_at.get_or_insert(it);
            if it >= *done + 2 {
                return Some((u, it));
            }
        }
    }
    let (g, _, scale) = homotopy(u, beta, w0, w1);
    if converged_at.is_some() || g.norm() <= 1e-13 * scale {
        Some((u, 60))
    } else {
        None
    }
}

/// Follow the branch issuing from `u = iθ` (μ = 0) to the final weights.
fn follow_branch(beta: f64, theta: f64, w0_final: f64, w1_final: f64, mode: usize) -> Result<(c64, usize, usize), ExactError> {
    let mu_final = w1_final;
    let fail = || ExactError::NoConvergence { mode, gamma: if w0_final == 0.0 { f64::INFINITY } else { w1_final / w0_final } };
    let mut u = c64::new(0.0, theta);
    let mut u_prev = u;
    let mut mu = 0.0_f64;
    let mut mu_prev = 0.0_f64;
    let mut step = 0.02_f64.min(mu_final.max(1e-300));
    let mut steps = 0usize;
    let mut last_iters = 0usize;
    if mu_final == 0.0 {
        // Undamped: the bisection root is already exact (and purely imaginary).
        return Ok((u, 0, 0));
    }
    while mu < mu_final {
        if steps > 100_000 || step < 1e-14 {
            return Err(fail());
        }
        let target_is_final = mu + step >= mu_final * (1.0 - 1e-15);
        let mu_next = if target_is_final { mu_final } else { mu + step };
        let (w0, w1) = if target_is_final { (w0_final, w1_final) } else { (1.0 - mu_next, mu_next) };
        // Linear predictor from the last two accepted points.
        let guess = if mu > mu_prev { u + (u - u_prev) * ((mu_next - mu) / (mu - mu_prev)) } else { u };
        match newton(guess, beta, w0, w1) {
            Some((r, it)) if (r - guess).norm() <= 0.25 + 0.05 * guess.norm() => {
                u_prev = u;
                mu_prev = mu;
                u = r;
                mu = mu_next;
                last_iters = it;
                steps += 1;
                if it <= 6 {
                    step = (step * 1.5).min(0.02);
                }
            }
            _ => {
                step *= 0.5;
            }
        }
    }
    Ok((u, last_iters, steps))
}
