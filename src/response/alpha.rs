//! Time integration of the constrained blade (Eqs. 5a, 5b and 7 with
//! R3 = R1ᵀ, R4 = R2ᵀ, Eq. 25):
//!
//! ```text
//! Ã q̈ + B̃ q̇ + C̃ q + R1ᵀ λ + R2ᵀ λ̇ = f̃(t),     R1 q + R2 q̇ = r(t)
//! ```
//!
//! by the index-3 generalized-α method of Arnold and Brüls (2007), the
//! Chung–Hulbert family written with the equation of motion and the
//! conditions at t_{n+1}:
//!
//! ```text
//! (1−α_m) a_{n+1} + α_m a_n = (1−α_f) q̈_{n+1} + α_f q̈_n
//! q_{n+1} = q_n + h q̇_n + h²(½−β) a_n + h² β a_{n+1}
//! q̇_{n+1} = q̇_n + h(1−γ) a_n + h γ a_{n+1}
//! α_m = (2ρ∞−1)/(ρ∞+1),  α_f = ρ∞/(ρ∞+1),  γ = ½ + α_f − α_m,  β = ¼(γ+½)²
//! ```
//!
//! a is the pseudo-acceleration. The multipliers of velocity rows (R2 ≠ 0)
//! enter through λ̇ (R4 = R2ᵀ); λ is given the first-order form of the same
//! scheme, λ_{n+1} = λ_n + h[(1−γ) l_n + γ l_{n+1}] with the same α
//! recursion between its pseudo-rate l and λ̇. Position rows are imposed on
//! q_{n+1} and velocity rows on (q_{n+1}, q̇_{n+1}), each at its own level.
//!
//! **Order and dissipation.** Second order in h for q and q̇ (and for λ from
//! consistent initial values), unconditionally stable for linear systems,
//! with spectral radius ρ∞ at h·ω → ∞. ρ∞ = 1 is the trapezoidal rule
//! (average acceleration): no numerical dissipation, and for a linear
//! undamped system with constant conditions it keeps the energy
//! ½q̇ᵀÃq̇ + ½qᵀC̃q exactly (C̃ symmetric; docs/response.md). For ρ∞ < 1 a
//! mode of period T loses, per period, the amplitude fraction of the
//! scheme's spectral radius at h·ω = 2πh/T (docs/response.md gives the
//! rate; tests/it/response.rs measures it).
//!
//! **One factorization per step size.** Ã, B̃, C̃, R1 and R2 are constant, so
//! the step is linear: with x = q_{n+1} and y = λ_{n+1},
//!
//! ```text
//! | S          (R1 + c_l R2)ᵀ | |x|   |f̃_{n+1} − Ã u − B̃ w − R2ᵀ z|
//! | R1 + c_v R2      0        | |y| = |r_{n+1} − R2 w'           |
//! ```
//!
//! with S = c_a Ã + c_v B̃ + C̃, c_a = (1−α_m)/((1−α_f)βh²), c_v = γ/(βh),
//! c_l = (1−α_m)/((1−α_f)γh) and u, w, z, w' known from step n. The matrix
//! is factored once (partial-pivoting LU, nalgebra) after scaling each row
//! and each multiplier by |S|/|row| (the constraint scaling of Bottasso et
//! al., which keeps the index-3 system's condition number independent of
//! h); each step is then two matrix-vector products and one triangular
//! solve.
//!
//! **A periodic rotor** (`Stepper::with_periodic`): an anisotropic
//! support adds P(2Ωt)[Δm ζ̈ + (2ΩΔmJ + Δc) ζ̇ + (ΩΔcJ + Δk − Ω²Δm) ζ] to
//! the hub's two translation rows (docs/rotor.md, "Floquet analysis"),
//! taken at t_{n+1} like the rest. The step matrix is then K(t) = K₀ +
//! E W(t) Eᵀ, E the hub's two columns and W = c_a M_p + c_v B_p + C_p, a
//! rank-2 change solved by the Woodbury identity, x = y − Z (I + W Eᵀ Z)⁻¹
//! W Eᵀ y with y = K₀⁻¹ b and Z = K₀⁻¹ E factored once: the step stays one
//! triangular solve plus a 2×2 one.

use crate::constraints::System;
use nalgebra::{DMatrix, DVector};

/// The generalized-α coefficients for spectral radius ρ∞ ∈ [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alpha {
    pub rho_inf: f64,
    pub alpha_m: f64,
    pub alpha_f: f64,
    pub gamma: f64,
    pub beta: f64,
}

impl Alpha {
    /// Chung–Hulbert's optimal coefficients for ρ∞ (clamped to [0, 1]).
    pub fn new(rho_inf: f64) -> Alpha {
        let r = rho_inf.clamp(0.0, 1.0);
        let alpha_m = (2.0 * r - 1.0) / (r + 1.0);
        let alpha_f = r / (r + 1.0);
        let gamma = 0.5 + alpha_f - alpha_m;
        let beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
        Alpha { rho_inf: r, alpha_m, alpha_f, gamma, beta }
    }

    /// The spectral radius of the scheme for an undamped oscillator of
    /// frequency ω at step h (the largest |eigenvalue| of its
    /// amplification matrix): the amplitude ratio per step of a free
    /// mode. 1 for ρ∞ = 1; → ρ∞ as hω → ∞.
    pub fn spectral_radius(&self, h_omega: f64) -> f64 {
        // One step maps (q, h q̇, h² a) linearly; its matrix for
        // q̈ = −ω² q, from the scheme's three relations.
        let Alpha { alpha_m: am, alpha_f: af, gamma: g, beta: b, .. } = *self;
        let w2 = h_omega * h_omega;
        // Unknowns at n+1: (Q, V, Aa, Acc) with Acc = −w2 Q (h-scaled).
        // Q = q + v + (½−β) a + β A;  V = v + (1−γ) a + γ A;
        // (1−αm) A + αm a = (1−αf) Acc + αf acc,  acc = −w2 q.
        // Solve for A: (1−αm) A = (1−αf)(−w2)(q + v + (½−β)a + βA) − αf w2 q − αm a.
        let d = (1.0 - am) + (1.0 - af) * w2 * b;
        let aq = (-(1.0 - af) * w2 - af * w2) / d;
        let av = (-(1.0 - af) * w2) / d;
        let aa = (-(1.0 - af) * w2 * (0.5 - b) - am) / d;
        let m =
            nalgebra::Matrix3::new(1.0 + b * aq, 1.0 + b * av, (0.5 - b) + b * aa, g * aq, 1.0 + g * av, (1.0 - g) + g * aa, aq, av, aa);
        m.complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0, f64::max)
    }
}

/// The state of the integration at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub t: f64,
    pub q: Vec<f64>,
    /// q̇.
    pub v: Vec<f64>,
    /// q̈.
    pub acc: Vec<f64>,
    /// λ, the constraint reactions (R3 = R1ᵀ).
    pub lambda: Vec<f64>,
    /// λ̇ (enters through velocity rows, R4 = R2ᵀ).
    pub lambda_rate: Vec<f64>,
    /// The pseudo-acceleration a of generalized-α.
    pub(crate) a: Vec<f64>,
    /// The pseudo-rate of λ.
    pub(crate) l: Vec<f64>,
}

impl State {
    /// A state whose pseudo-acceleration and pseudo-rate start at q̈ and λ̇
    /// (consistent start, Arnold and Brüls).
    pub fn new(t: f64, q: Vec<f64>, v: Vec<f64>, acc: Vec<f64>, lambda: Vec<f64>, lambda_rate: Vec<f64>) -> State {
        let (a, l) = (acc.clone(), lambda_rate.clone());
        State { t, q, v, acc, lambda, lambda_rate, a, l }
    }
}

/// Why the step matrix could not be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The step size is not positive and finite.
    #[error("the time step {0} s is not positive")]
    BadStep(f64),
    /// The iteration matrix is singular: dependent rows, or a motion with
    /// neither mass nor stiffness.
    #[error("the iteration matrix of the time step is singular (dependent conditions, or a motion with no mass)")]
    Singular,
    /// Newton's method on a nonlinear step did not converge.
    #[error("Newton's method did not converge at t = {t} s (a nonlinear condition or load): shorten the step")]
    Newton { t: f64 },
    /// A nonlinear term cannot be set up.
    #[error("{0}")]
    Nonlinear(String),
}

/// One step size's factored iteration matrix and the constant matrices.
#[derive(Debug, Clone)]
pub struct Stepper {
    n: usize,
    nl: usize,
    h: f64,
    p: Alpha,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    r1: DMatrix<f64>,
    r2: DMatrix<f64>,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    /// The scaled step matrix (kept for Newton's method).
    k: DMatrix<f64>,
    /// Nonlinear conditions and loads, with the parameters and forcing
    /// frequency they are evaluated at.
    nonlinear: Vec<super::nonlinear::NlTerm>,
    params: Vec<f64>,
    forcing: f64,
    /// A periodic rotor's terms in two hub rows, when it has them.
    periodic: Option<PeriodicRows>,
    /// Row scale σ_i (constraint equation i multiplied by it).
    sigma: Vec<f64>,
    /// Multiplier scale τ_i (λ_i = τ_i ŷ_i).
    tau: Vec<f64>,
    ca: f64,
    cv: f64,
    cl: f64,
    rhs: DVector<f64>,
    // Scratch of length N / Nλ.
    u: Vec<f64>,
    w: Vec<f64>,
    z: Vec<f64>,
    qp: Vec<f64>,
    vp: Vec<f64>,
    lp: Vec<f64>,
    accp: Vec<f64>,
    ldp: Vec<f64>,
}

/// The periodic part of a rotor in the step ([`Stepper::with_periodic`]):
/// its terms, the rotor speed, and Z = K₀⁻¹E with EᵀZ.
#[derive(Debug, Clone)]
struct PeriodicRows {
    part: crate::rotor::floquet::Periodic,
    omega: f64,
    z: DMatrix<f64>,
    ez: [[f64; 2]; 2],
}

fn mat(m: &faer::Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

impl Stepper {
    /// Factor the step matrix of `sys` (its stiff springs folded into C̃)
    /// for step `h` and spectral radius ρ∞.
    pub fn new(sys: &System, h: f64, p: Alpha) -> Result<Stepper, StepError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(StepError::BadStep(h));
        }
        let sys = if sys.stiff.is_empty() { std::borrow::Cow::Borrowed(sys) } else { std::borrow::Cow::Owned(sys.folded()) };
        let (n, nl) = (sys.n(), sys.n_lambda());
        let (a, b, c, r1, r2) = (mat(&sys.a), mat(&sys.b), mat(&sys.c), mat(&sys.r1), mat(&sys.r2));
        let ca = (1.0 - p.alpha_m) / ((1.0 - p.alpha_f) * p.beta * h * h);
        let cv = p.gamma / (p.beta * h);
        let cl = (1.0 - p.alpha_m) / ((1.0 - p.alpha_f) * p.gamma * h);
        let s = &a * ca + &b * cv + &c;
        let s_scale = (0..n).map(|i| s[(i, i)].abs()).fold(0.0, f64::max).max(1e-300);
        let gv = &r1 + &r2 * cv;
        let gl = &r1 + &r2 * cl;
        let norm = |m: &DMatrix<f64>, i: usize| m.row(i).norm().max(1e-300);
        let sigma: Vec<f64> = (0..nl).map(|i| s_scale / norm(&gv, i)).collect();
        let tau: Vec<f64> = (0..nl).map(|i| s_scale / norm(&gl, i)).collect();
        let mut k = DMatrix::zeros(n + nl, n + nl);
        k.view_mut((0, 0), (n, n)).copy_from(&s);
        for i in 0..nl {
            for j in 0..n {
                k[(j, n + i)] = gl[(i, j)] * tau[i];
                k[(n + i, j)] = gv[(i, j)] * sigma[i];
            }
        }
        let lu = k.clone().lu();
        // Reject a singular matrix: a pivot below rounding of its scale.
        let u = lu.u();
        let pivot_min = (0..n + nl).map(|i| u[(i, i)].abs()).fold(f64::INFINITY, f64::min);
        if pivot_min.is_nan() || pivot_min <= 1e-13 * s_scale {
            return Err(StepError::Singular);
        }
        Ok(Stepper {
            n,
            nl,
            h,
            p,
            a,
            b,
            r1,
            r2,
            lu,
            k,
            nonlinear: Vec::new(),
            params: Vec::new(),
            forcing: 0.0,
            periodic: None,
            sigma,
            tau,
            ca,
            cv,
            cl,
            rhs: DVector::zeros(n + nl),
            u: vec![0.0; n],
            w: vec![0.0; n],
            z: vec![0.0; nl],
            qp: vec![0.0; n],
            vp: vec![0.0; n],
            lp: vec![0.0; nl],
            accp: vec![0.0; n],
            ldp: vec![0.0; nl],
        })
    }

    /// The stepper of a whole study: [`Stepper::new`] on its system, plus
    /// its nonlinear conditions and loads ([`super::nonlinear`]), solved by
    /// Newton's method at each step; `forcing` is the value of `omega`.
    pub fn for_study(study: &crate::Study, h: f64, p: Alpha, forcing: f64) -> Result<Stepper, StepError> {
        let mut st = Stepper::new(&study.system, h, p)?;
        st.nonlinear = super::nonlinear::terms(study).map_err(StepError::Nonlinear)?;
        st.params = study.params.clone();
        st.forcing = forcing;
        Ok(st)
    }

    /// The stepper of a periodic rotor: [`Stepper::new`] on its averaged
    /// system `sys`, plus the periodic terms `part` of its hub rows at
    /// rotor speed `omega` (module docs).
    pub(crate) fn with_periodic(
        sys: &System,
        h: f64,
        p: Alpha,
        part: crate::rotor::floquet::Periodic,
        omega: f64,
    ) -> Result<Stepper, StepError> {
        let mut st = Stepper::new(sys, h, p)?;
        let m = st.n + st.nl;
        let mut z = DMatrix::zeros(m, 2);
        z[(part.at, 0)] = 1.0;
        z[(part.at + 1, 1)] = 1.0;
        if !st.lu.solve_mut(&mut z) {
            return Err(StepError::Singular);
        }
        let ez = [[z[(part.at, 0)], z[(part.at, 1)]], [z[(part.at + 1, 0)], z[(part.at + 1, 1)]]];
        st.periodic = Some(PeriodicRows { part, omega, z, ez });
        Ok(st)
    }

    /// Solve K(t) x = rhs in place: K₀'s factors, and for a periodic rotor
    /// the Woodbury correction of its hub rows at time `t` (module docs).
    fn solve_step(&mut self, t: f64) {
        self.lu.solve_mut(&mut self.rhs);
        let Some(pr) = &self.periodic else { return };
        let [m, b, c] = pr.part.blocks(t, pr.omega);
        let w: [[f64; 2]; 2] = std::array::from_fn(|r| std::array::from_fn(|k| self.ca * m[r][k] + self.cv * b[r][k] + c[r][k]));
        let at = pr.part.at;
        let ey = [self.rhs[at], self.rhs[at + 1]];
        // (I + W EᵀZ) c = W Eᵀy.
        let mut g = [[0.0; 2]; 2];
        for (r, row) in g.iter_mut().enumerate() {
            for (k, v) in row.iter_mut().enumerate() {
                *v = if r == k { 1.0 } else { 0.0 } + w[r][0] * pr.ez[0][k] + w[r][1] * pr.ez[1][k];
            }
        }
        let rhs = [w[0][0] * ey[0] + w[0][1] * ey[1], w[1][0] * ey[0] + w[1][1] * ey[1]];
        let det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
        let c0 = (rhs[0] * g[1][1] - g[0][1] * rhs[1]) / det;
        let c1 = (g[0][0] * rhs[1] - g[1][0] * rhs[0]) / det;
        for i in 0..self.rhs.len() {
            self.rhs[i] -= pr.z[(i, 0)] * c0 + pr.z[(i, 1)] * c1;
        }
    }

    /// True when a step needs Newton's method.
    pub fn is_nonlinear(&self) -> bool {
        !self.nonlinear.is_empty()
    }

    /// The step size h.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The scheme's coefficients.
    pub fn alpha(&self) -> Alpha {
        self.p
    }

    /// Advance `s` by one step, with f̃ and r at t_{n+1} in `f` and `r`.
    /// Fails only for a nonlinear step whose Newton iteration does not
    /// converge.
    #[allow(clippy::needless_range_loop)] // dense index arithmetic over several arrays
    pub fn step(&mut self, s: &mut State, f: &[f64], r: &[f64]) -> Result<(), StepError> {
        let (n, nl, h) = (self.n, self.nl, self.h);
        let Alpha { alpha_m: am, alpha_f: af, gamma: g, beta: b, .. } = self.p;
        for i in 0..n {
            self.qp[i] = s.q[i] + h * s.v[i] + h * h * (0.5 - b) * s.a[i];
            self.vp[i] = s.v[i] + h * (1.0 - g) * s.a[i];
            self.accp[i] = (am * s.a[i] - af * s.acc[i]) / (1.0 - af);
            // q̈_{n+1} = c_a x + u, q̇_{n+1} = c_v x + w.
            self.u[i] = self.accp[i] - self.ca * self.qp[i];
            self.w[i] = self.vp[i] - self.cv * self.qp[i];
        }
        for i in 0..nl {
            self.lp[i] = s.lambda[i] + h * (1.0 - g) * s.l[i];
            self.ldp[i] = (am * s.l[i] - af * s.lambda_rate[i]) / (1.0 - af);
            // λ̇_{n+1} = c_l y + z.
            self.z[i] = self.ldp[i] - self.cl * self.lp[i];
        }
        // rhs = [f − Ã u − B̃ w − R2ᵀ z; σ(r − R2 w)].
        for i in 0..n {
            let mut v = f[i];
            for j in 0..n {
                v -= self.a[(i, j)] * self.u[j] + self.b[(i, j)] * self.w[j];
            }
            for k in 0..nl {
                v -= self.r2[(k, i)] * self.z[k];
            }
            self.rhs[i] = v;
        }
        for k in 0..nl {
            let mut v = r[k];
            for j in 0..n {
                v -= self.r2[(k, j)] * self.w[j];
            }
            self.rhs[n + k] = self.sigma[k] * v;
        }
        if let Some(pr) = &self.periodic {
            // The hub rows' periodic terms on u and w: − M_p u_h − B_p w_h.
            let [m, b, _] = pr.part.blocks(s.t + h, pr.omega);
            let at = pr.part.at;
            for r in 0..2 {
                for k in 0..2 {
                    self.rhs[at + r] -= m[r][k] * self.u[at + k] + b[r][k] * self.w[at + k];
                }
            }
        }
        if self.nonlinear.is_empty() {
            self.solve_step(s.t + h);
        } else {
            self.newton(s)?;
        }
        s.t += h;
        for i in 0..n {
            let x = self.rhs[i];
            let a_new = (x - self.qp[i]) / (b * h * h);
            s.acc[i] = self.ca * x + self.u[i];
            s.v[i] = self.cv * x + self.w[i];
            s.q[i] = x;
            s.a[i] = a_new;
        }
        for k in 0..nl {
            let y = self.tau[k] * self.rhs[n + k];
            s.lambda_rate[k] = self.cl * y + self.z[k];
            s.l[k] = (y - self.lp[k]) / (g * h);
            s.lambda[k] = y;
        }
        Ok(())
    }

    /// Newton's method for a step with nonlinear terms (module docs of
    /// [`super::nonlinear`]): on entry `rhs` holds the linear step's
    /// right-hand side; on exit the solution (x, ŷ), as the linear path.
    #[allow(clippy::needless_range_loop)]
    fn newton(&mut self, s: &State) -> Result<(), StepError> {
        use super::nonlinear::Acts;
        let (n, h) = (self.n, self.h);
        let t = s.t + h;
        let b = self.rhs.clone();
        // The linear step is the first iterate.
        let mut zv = b.clone();
        self.lu.solve_mut(&mut zv);
        // J2 at the start of the step, per nonlinear row (for R5 = J̇2ᵀ).
        let (mut qv, mut jac) = (Vec::new(), Vec::new());
        let mut j2_start: Vec<Vec<f64>> = Vec::new();
        for term in &self.nonlinear {
            let mut j2 = vec![0.0; n];
            if let Acts::Row(_, div) = term.acts {
                term.values(&s.q, &s.v, &mut qv);
                term.eval(&self.params, s.t, self.forcing, &qv, &mut jac);
                for (k, g) in term.rows.iter().enumerate() {
                    if term.order(k) == 1 {
                        for j in 0..n {
                            j2[j] += jac[k] * g[j] / div;
                        }
                    }
                }
            }
            j2_start.push(j2);
        }
        let (mut x, mut v) = (vec![0.0; n], vec![0.0; n]);
        let scale = |z: &DVector<f64>| z.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for _ in 0..30 {
            for i in 0..n {
                x[i] = zv[i];
                v[i] = self.cv * x[i] + self.w[i];
            }
            let mut fres = &self.k * &zv - &b;
            let mut jm = self.k.clone();
            for (term, j2n) in self.nonlinear.iter().zip(&j2_start) {
                term.values(&x, &v, &mut qv);
                let (c, c0) = term.eval(&self.params, t, self.forcing, &qv, &mut jac);
                let lin: f64 = term.jac0.iter().zip(&qv).map(|(a, b)| a * b).sum();
                let extra = c - c0 - lin;
                match &term.acts {
                    Acts::Load(sv) => {
                        for i in 0..n {
                            fres[i] -= extra * sv[i];
                        }
                        for (k, g) in term.rows.iter().enumerate() {
                            let d = (jac[k] - term.jac0[k]) * if term.order(k) == 0 { 1.0 } else { self.cv };
                            if d != 0.0 {
                                for i in 0..n {
                                    if sv[i] != 0.0 {
                                        for j in 0..n {
                                            jm[(i, j)] -= sv[i] * d * g[j];
                                        }
                                    }
                                }
                            }
                        }
                    }
                    Acts::Row(row, div) => {
                        let (row, div) = (*row, *div);
                        let sig = self.sigma[row];
                        fres[n + row] += sig * extra / div;
                        let (mut dj1, mut dj2, mut j2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                        for (k, g) in term.rows.iter().enumerate() {
                            let d = (jac[k] - term.jac0[k]) / div;
                            let c_k = if term.order(k) == 0 { 1.0 } else { self.cv };
                            for j in 0..n {
                                jm[(n + row, j)] += sig * d * c_k * g[j];
                                if term.order(k) == 0 {
                                    dj1[j] += d * g[j];
                                } else {
                                    dj2[j] += d * g[j];
                                    j2[j] += jac[k] * g[j] / div;
                                }
                            }
                        }
                        // The multiplier's force J1ᵀλ + J2ᵀλ̇ + J̇2ᵀλ beyond
                        // the linear rows' R1ᵀλ + R2ᵀλ̇.
                        let tau = self.tau[row];
                        let y = tau * zv[n + row];
                        let yd = self.cl * y + self.z[row];
                        for j in 0..n {
                            let r5 = (j2[j] - j2n[j]) / h;
                            fres[j] += dj1[j] * y + dj2[j] * yd + r5 * y;
                            jm[(j, n + row)] += tau * (dj1[j] + self.cl * dj2[j] + r5);
                        }
                    }
                }
            }
            let lu = jm.lu();
            let Some(dz) = lu.solve(&(-&fres)) else {
                return Err(StepError::Newton { t });
            };
            zv += &dz;
            if !zv.iter().all(|v| v.is_finite()) {
                return Err(StepError::Newton { t });
            }
            if scale(&dz) <= 1e-12 * scale(&zv).max(1e-300) {
                self.rhs.copy_from(&zv);
                return Ok(());
            }
        }
        Err(StepError::Newton { t })
    }

    /// The largest relative residual of the nonlinear conditions at state
    /// `s` and time `t`: |C(Q, t)| against |C(0, t)| + Σ_k |∂C/∂Q_k Q_k|
    /// (0 when there are none).
    pub fn nonlinear_residual(&self, s: &State, t: f64) -> f64 {
        let (mut qv, mut jac) = (Vec::new(), Vec::new());
        let mut worst = 0.0f64;
        for term in &self.nonlinear {
            if let super::nonlinear::Acts::Row(..) = term.acts {
                term.values(&s.q, &s.v, &mut qv);
                let (c, c0) = term.eval(&self.params, t, self.forcing, &qv, &mut jac);
                let scale = c0.abs() + jac.iter().zip(&qv).map(|(a, b)| (a * b).abs()).sum::<f64>();
                if scale > 0.0 {
                    worst = worst.max(c.abs() / scale);
                }
            }
        }
        worst
    }

    /// The rows that belong to nonlinear conditions (their residual is
    /// [`Self::nonlinear_residual`]'s).
    fn nonlinear_rows(&self) -> Vec<usize> {
        self.nonlinear
            .iter()
            .filter_map(|t| match t.acts {
                super::nonlinear::Acts::Row(r, _) => Some(r),
                super::nonlinear::Acts::Load(_) => None,
            })
            .collect()
    }

    /// The largest relative residual of the conditions at state `s`:
    /// |R1 q + R2 q̇ − r|_i / (‖R1_i‖·‖q‖ + ‖R2_i‖·‖q̇‖ + |r_i|) over the rows
    /// (the denominator bounds the terms' size, so that a row whose
    /// quantities all vanish is not measured against rounding).
    #[allow(clippy::needless_range_loop)]
    pub fn constraint_residual(&self, s: &State, r: &[f64]) -> f64 {
        let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let (nq, nv) = (norm(&s.q), norm(&s.v));
        let mut worst = 0.0f64;
        let skip = self.nonlinear_rows();
        for k in (0..self.nl).filter(|k| !skip.contains(k)) {
            let (mut v, mut n1, mut n2) = (-r[k], 0.0, 0.0);
            for j in 0..self.n {
                v += self.r1[(k, j)] * s.q[j] + self.r2[(k, j)] * s.v[j];
                n1 += self.r1[(k, j)] * self.r1[(k, j)];
                n2 += self.r2[(k, j)] * self.r2[(k, j)];
            }
            let scale = n1.sqrt() * nq + n2.sqrt() * nv + r[k].abs();
            if scale > 0.0 {
                worst = worst.max(v.abs() / scale);
            }
        }
        worst
    }
}
