//! Floquet analysis of a rotor whose coefficients are periodic in the
//! turning frame: a translating hub on an anisotropic support
//! (docs/rotor.md, "Floquet analysis").
//!
//! **The periodic system.** The support's means give the averaged rotor,
//! Ã₀, B̃₀, C̃₀ with the rows R1, R2 of Eq. (2); the rest acts in the hub's
//! rows ζ = (ξ, η) only (`Periodic`):
//!
//! ```text
//! Ã₀q̈ + B̃₀q̇ + C̃₀q + R1ᵀλ + R2ᵀλ̇ = U u(t),   R1 q + R2 q̇ = 0,
//! u = −P(2Ωt)·[Δm ζ̈ + (2ΩΔm J + Δc) ζ̇ + (ΩΔc J + Δk − Ω²Δm) ζ],
//! ```
//!
//! U the hub's two columns of the identity, J = [0 −1; 1 0].
//!
//! **The averaged system as an ODE.** Rows with R2 = 0 (position rows, P)
//! hold twice differentiated, the others (V) once, so that with the state
//! y = (q, q̇, λ_V) the accelerations and λ̇_V, λ_P solve
//!
//! ```text
//! | Ã₀   R2_Vᵀ R1_Pᵀ | | q̈  |   | −B̃₀q̇ − C̃₀q − R1_Vᵀλ_V + U u |
//! | R2_V  0     0    | | λ̇_V | = | −R1_V q̇                      |
//! | R1_P  0     0    | | λ_P |   | 0                            |
//! ```
//!
//! ẏ = J₀ y + E u, on the manifold R1_P q = 0, R1_P q̇ = 0,
//! R1_V q + R2_V q̇ = 0, which J₀ and E keep (checked). Its basis T
//! (orthonormal, in the scaled state of `scales`) reduces J₀ to
//! A₀ = Tᵀ J₀ T of order 2(N − N_P): the finite roots of the pencil of
//! Eq. (28), which the isotropic case checks against `modal::solve`. With
//! A₀ = X Λ X⁻¹ (`modal_basis`: unit columns, equal roots given an
//! orthonormal basis of their subspace; each mode weighed by the Ã₀-norm
//! of its q), modal coordinates c (y = S T X c) obey
//!
//! ```text
//! ċ = Λ c + G u,   u = W(t) c = −(I + Δm P H)⁻¹ P L̂ c,
//! ```
//!
//! G = X⁻¹TᵀE (the averaged modes' response to a hub force), H the hub's
//! acceleration per unit hub force in the averaged system, L̂ the bracket
//! of u on c, with ζ̈ from J₀ (the Woodbury form of the periodic mass, so
//! that (I + Δm P H) is the only matrix inverted in time, 2 × 2).
//!
//! **The loop.** A mode with G_j = 0 (no hub force reaches it) or L̂_j = 0
//! (it moves no hub) keeps its exponent Λ_j exactly: the system is block
//! triangular. Only the modes with both, ‖G_j‖‖L̂_j‖ > 1e-10 of the
//! largest (the cyclic lag and the hub for N ≥ 3), are integrated; the
//! rest keep the averaged rotor's roots as its own solve gives them.
//! Within the loop, a mode above 100 harmonics of the coefficients
//! (|Λ_j| > 200Ω) rings too fast to integrate at any useful step and is
//! quasi-static, c_j = −G_j u/Λ_j: it enters the gain as
//! u = (I + W D_f)⁻¹ W L̂c, D_f = Σ L̂_j G_jᵀ/Λ_j (the static correction of
//! the hub's high modes; the next term is of order (ω/Λ_j)² of theirs),
//! and its own exponent is Λ_j moved by the mean of its self-coupling
//! (first-order averaging), with the amplitude of the rest as its stated
//! accuracy. A mode that decays by e¹⁸ more than the slowest over a period
//! has a multiplier below the monodromy's rounding and gets the same.
//!
//! **The monodromy.** Over the coefficients' period T_p = π/Ω (half a
//! revolution; the revolution's monodromy is its square) the loop's
//! fundamental matrix is integrated by the fourth-order exponential
//! Runge–Kutta method of Cox and Matthews (ETDRK4): Λ is integrated
//! exactly, so the blade's stiff modes set no step and no exponent is
//! damped by the method; φ-functions by their series for |z| < ½ and
//! their recurrence beyond. The multipliers μ are the monodromy's
//! eigenvalues, and s = ln μ / T_p + i·2Ωk.
//!
//! **The frequency ambiguity.** k is resolved from each eigenvector's
//! harmonic content: the solution is e^{st}p(t) with p periodic, and k is
//! the harmonic of p, in the averaged modal coordinates, that holds the
//! most of its mean square (`purity` its share), accumulated over a second
//! pass of the same integration. So an exponent continues the averaged
//! mode it is mostly made of, which is the averaged mode it is reported
//! with (a greedy assignment, largest share first).
//!
//! **Accuracy.** The step count per period starts at
//! [`FloquetOptions::steps`] and doubles until every exponent's stated
//! accuracy is at most `tol`·max(|s|, Ω). Where an exponent's last two
//! moves d_before, d show the method's order (r = d_before/d in 8 … 32),
//! it is extrapolated, s + δ/(r − 1) with δ its last move and r at most
//! 16 (Richardson), and its stated accuracy is d/(r − 1), the estimated
//! error of s before the extrapolation, which bounds the extrapolated
//! value's; otherwise it is s, with its move d. The blade's basis error is
//! the averaged rotor's, estimated as a rotor's modes are.

use crate::constraints::System;
use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{c64, Mat};

/// The periodic part of an anisotropic support's terms in the hub's rows
/// ξ, η (at `at`, `at + 1`): half the differences x − y of its mass,
/// damper and spring (the module docs' u).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Periodic {
    pub at: usize,
    pub dm: f64,
    pub dc: f64,
    pub dk: f64,
}

/// P(2Ωt) = [cos 2Ωt, −sin 2Ωt; −sin 2Ωt, −cos 2Ωt].
fn p_of(t: f64, om: f64) -> [[f64; 2]; 2] {
    let (s, c) = (2.0 * om * t).sin_cos();
    [[c, -s], [-s, -c]]
}

fn mul2(a: [[f64; 2]; 2], b: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    let mut o = [[0.0; 2]; 2];
    for (r, row) in o.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = a[r][0] * b[0][c] + a[r][1] * b[1][c];
        }
    }
    o
}

impl Periodic {
    /// The periodic terms' matrices on ζ̈, ζ̇ and ζ at time t:
    /// P·Δm, P·(2ΩΔm J + Δc), P·(ΩΔc J + Δk − Ω²Δm).
    pub(crate) fn blocks(&self, t: f64, om: f64) -> [[[f64; 2]; 2]; 3] {
        let p = p_of(t, om);
        let (bv, cv) = self.brackets(om);
        [mul2(p, [[self.dm, 0.0], [0.0, self.dm]]), mul2(p, bv), mul2(p, cv)]
    }

    /// The constant brackets on ζ̇ and ζ.
    fn brackets(&self, om: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        let (m, c, k) = (self.dm, self.dc, self.dk);
        let bv = [[c, -2.0 * om * m], [2.0 * om * m, c]];
        let kk = k - om * om * m;
        let cv = [[kk, -om * c], [om * c, kk]];
        (bv, cv)
    }
}

/// How the monodromy is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloquetOptions {
    /// Steps per period π/Ω of the first level (≥ 8).
    pub steps: usize,
    /// Accuracy asked of every exponent: its move between two levels at
    /// most `tol`·max(|s|, Ω).
    pub tol: f64,
    /// The most steps per period tried.
    pub max_steps: usize,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        FloquetOptions { steps: 64, tol: 1e-8, max_steps: 1 << 14 }
    }
}

/// One characteristic exponent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exponent {
    /// s (1/s) in the turning frame, e^{st}p(t) with p of period π/Ω; its
    /// frequency Im s resolved from p's harmonic content.
    pub s: c64,
    /// Its stated accuracy (rad/s), from its moves at the last two
    /// doublings (module docs); 0 for an exponent the periodic terms do not
    /// reach.
    pub accuracy: f64,
    /// The share of p's mean square in its leading harmonic (1 where the
    /// periodic terms do not reach).
    pub purity: f64,
    /// Whether the periodic terms reach it (the module docs' loop).
    pub periodic: bool,
}

impl Exponent {
    /// An averaged root the periodic terms do not reach: an exponent as it
    /// stands.
    fn unreached(s: c64) -> Exponent {
        Exponent { s, accuracy: 0.0, purity: 1.0, periodic: false }
    }
}

/// The rotor's characteristic exponents, one per finite root of the
/// averaged rotor (`exponents[j]` continues `averaged[j]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Floquet {
    pub exponents: Vec<Exponent>,
    /// The averaged rotor's roots (1/s), from the reduced ODE.
    pub averaged: Vec<c64>,
    /// Ω (rad/s).
    pub omega: f64,
    /// The coefficients' period π/Ω (s).
    pub period: f64,
    /// Steps per period of the level reported.
    pub steps: usize,
    /// Whether every exponent reached `tol`.
    pub converged: bool,
    /// The largest accuracy over the exponents, relative to max(|s|, Ω).
    pub worst: f64,
    /// How many modes the periodic terms reach.
    pub loop_size: usize,
}

/// Modes reached by the periodic terms above this many harmonics of
/// their period (|Λ| > 2Ω·FAST_HARMONICS) are quasi-static in the loop.
const FAST_HARMONICS: f64 = 100.0;

fn fail(why: impl Into<String>) -> super::RotorError {
    super::RotorError::Floquet { why: why.into() }
}

fn fro(m: &Mat<f64>) -> f64 {
    m.norm_l2()
}

/// The averaged system as an ODE on its manifold (module docs).
struct Reduced {
    /// A₀ = Tᵀ Ĵ₀ T.
    a0: Mat<f64>,
    /// Ĵ-scaled T: y = S T ŷ.
    t: Mat<f64>,
    /// S, the state's scales.
    s: Vec<f64>,
    /// J₀ (physical).
    j0: Mat<f64>,
    /// E (physical, ny × 2), when a periodic part acts.
    e: Option<Mat<f64>>,
}

/// The scales of y = (q, q̇, λ_V): 1, 1/ω_ref and ‖C̃‖/(ω_ref‖R2_i‖), ω_ref = √(‖C̃‖/‖Ã‖).
fn scales(sys: &System, vel: &[usize]) -> Vec<f64> {
    let n = sys.n();
    let (na, nc) = (fro(&sys.a).max(1e-300), fro(&sys.c).max(1e-300));
    let w = (nc / na).sqrt();
    let mut s = vec![1.0; 2 * n + vel.len()];
    for v in &mut s[n..2 * n] {
        *v = w;
    }
    for (r, &i) in vel.iter().enumerate() {
        let nr = (0..n).map(|j| sys.r2[(i, j)].powi(2)).sum::<f64>().sqrt().max(1e-300);
        s[2 * n + r] = nc / (w * nr);
    }
    s
}

fn reduce(sys: &System, periodic: Option<&Periodic>) -> Result<Reduced, super::RotorError> {
    let (n, nl) = (sys.n(), sys.n_lambda());
    let (mut pos, mut vel) = (Vec::new(), Vec::new());
    for i in 0..nl {
        if (0..n).all(|j| sys.r2[(i, j)] == 0.0) {
            pos.push(i);
        } else {
            vel.push(i);
        }
    }
    let (np, nv) = (pos.len(), vel.len());
    let (ny, nk) = (2 * n + nv, n + nv + np);
    // Row scales for the KKT matrix: each condition row to ‖Ã‖.
    let na = fro(&sys.a).max(1e-300);
    let row_scale = |m: &Mat<f64>, i: usize| na / (0..n).map(|j| m[(i, j)].powi(2)).sum::<f64>().sqrt().max(1e-300);
    let mut k = Mat::<f64>::zeros(nk, nk);
    for i in 0..n {
        for j in 0..n {
            k[(i, j)] = sys.a[(i, j)];
        }
    }
    let mut rv = Vec::with_capacity(nv);
    for (r, &i) in vel.iter().enumerate() {
        let g = row_scale(&sys.r2, i);
        rv.push(g);
        for j in 0..n {
            k[(n + r, j)] = g * sys.r2[(i, j)];
            k[(j, n + r)] = g * sys.r2[(i, j)];
        }
    }
    for (r, &i) in pos.iter().enumerate() {
        let g = row_scale(&sys.r1, i);
        for j in 0..n {
            k[(n + nv + r, j)] = g * sys.r1[(i, j)];
            k[(j, n + nv + r)] = g * sys.r1[(i, j)];
        }
    }
    // Right-hand sides: the unit states, then the two hub forces.
    let mut rhs = Mat::<f64>::zeros(nk, ny + 2);
    for j in 0..n {
        for i in 0..n {
            rhs[(i, j)] = -sys.c[(i, j)];
            rhs[(i, n + j)] = -sys.b[(i, j)];
        }
        for (r, &vi) in vel.iter().enumerate() {
            rhs[(n + r, n + j)] = -rv[r] * sys.r1[(vi, j)];
        }
    }
    for (r, &vi) in vel.iter().enumerate() {
        for i in 0..n {
            rhs[(i, 2 * n + r)] = -sys.r1[(vi, i)];
        }
    }
    if let Some(p) = periodic {
        rhs[(p.at, ny)] = 1.0;
        rhs[(p.at + 1, ny + 1)] = 1.0;
    }
    let lu = k.full_piv_lu();
    let z = lu.solve(&rhs);
    let res = &k * &z - &rhs;
    if !z.is_all_finite() || fro(&res) > 1e-8 * (fro(&k) * fro(&z) + fro(&rhs)) {
        return Err(fail(
            "the averaged rotor has motions without mass that no condition fixes (its mass matrix is singular on the conditions), which a periodic system cannot integrate",
        ));
    }
    // λ̇_V came out scaled by 1/g (its column was scaled by g).
    let mut j0 = Mat::<f64>::zeros(ny, ny);
    for i in 0..n {
        j0[(i, n + i)] = 1.0;
    }
    for c in 0..ny {
        for i in 0..n {
            j0[(n + i, c)] = z[(i, c)];
        }
        for r in 0..nv {
            j0[(2 * n + r, c)] = rv[r] * z[(n + r, c)];
        }
    }
    let e = periodic.map(|_| {
        let mut e = Mat::<f64>::zeros(ny, 2);
        for c in 0..2 {
            for i in 0..n {
                e[(n + i, c)] = z[(i, ny + c)];
            }
            for r in 0..nv {
                e[(2 * n + r, c)] = rv[r] * z[(n + r, ny + c)];
            }
        }
        e
    });
    // The manifold's rows, on the scaled state.
    let s = scales(sys, &vel);
    let ng = 2 * np + nv;
    let mut g = Mat::<f64>::zeros(ng, ny);
    for (r, &i) in pos.iter().enumerate() {
        for j in 0..n {
            g[(r, j)] = sys.r1[(i, j)] * s[j];
            g[(np + r, n + j)] = sys.r1[(i, j)] * s[n + j];
        }
    }
    for (r, &i) in vel.iter().enumerate() {
        for j in 0..n {
            g[(2 * np + r, j)] = sys.r1[(i, j)] * s[j];
            g[(2 * np + r, n + j)] = sys.r2[(i, j)] * s[n + j];
        }
    }
    for r in 0..ng {
        let nr = (0..ny).map(|j| g[(r, j)].powi(2)).sum::<f64>().sqrt();
        if nr == 0.0 {
            return Err(fail("a condition row vanishes"));
        }
        for j in 0..ny {
            g[(r, j)] /= nr;
        }
    }
    let t = if ng == 0 {
        Mat::<f64>::identity(ny, ny)
    } else {
        let svd = g.svd().map_err(|_| fail("the conditions' basis did not converge"))?;
        let sv = svd.S().column_vector();
        let smax = (0..ng).map(|i| sv[i]).fold(0.0, f64::max);
        if (0..ng).any(|i| sv[i] <= 1e-10 * smax) {
            return Err(fail("the conditions are linearly dependent"));
        }
        let v = svd.V();
        Mat::from_fn(ny, ny - ng, |i, j| v[(i, ng + j)])
    };
    // Ĵ = S⁻¹ J S, A₀ = Tᵀ Ĵ T, and the manifold kept: ‖ĴT − TA₀‖ small.
    let jh = Mat::from_fn(ny, ny, |i, j| j0[(i, j)] * s[j] / s[i]);
    let jt = &jh * &t;
    let a0 = t.transpose() * &jt;
    let off = &jt - &t * &a0;
    if fro(&off) > 1e-8 * fro(&jt).max(1e-300) {
        return Err(fail(format!(
            "the averaged rotor's motion leaves its conditions (relative {:.1e}): a condition's rate is not held",
            fro(&off) / fro(&jt).max(1e-300)
        )));
    }
    Ok(Reduced { a0, t, s, j0, e })
}

/// φ₀ … φ₃ at z (φ_k = Σ_j z^j/(j+k)!).
fn phis(z: c64) -> [c64; 4] {
    if z.norm() < 0.5 {
        let mut out = [c64::new(0.0, 0.0); 4];
        for (k, o) in out.iter_mut().enumerate() {
            let (mut term, mut sum) = (c64::new(1.0 / (1..=k).map(|v| v as f64).product::<f64>(), 0.0), c64::new(0.0, 0.0));
            for j in 0..30 {
                sum += term;
                term = term * z / ((j + k + 1) as f64);
            }
            *o = sum;
        }
        out
    } else {
        let p0 = z.exp();
        let p1 = (p0 - 1.0) / z;
        let p2 = (p1 - 1.0) / z;
        let p3 = (p2 - 0.5) / z;
        [p0, p1, p2, p3]
    }
}

/// A level's principal exponents and the monodromy's eigenvectors they
/// belong to.
struct Principal {
    s0: Vec<c64>,
    vectors: Vec<Vec<c64>>,
}

/// The loop in modal coordinates: ċ = Λc + G·A(t)·(L̂c).
struct Loop {
    lam: Vec<c64>,
    /// m × 2.
    g: Vec<[c64; 2]>,
    /// 2 × m.
    l: [Vec<c64>; 2],
    /// Each mode's Ã-norm of q, weighing the harmonic content.
    weight: Vec<f64>,
    /// D_f = Σ L̂_i G_iᵀ / Λ_i over the quasi-static fast modes (2 × 2).
    d_fast: [[c64; 2]; 2],
    /// H, the averaged hub acceleration per unit hub force.
    h: [[f64; 2]; 2],
    dm: f64,
    om: f64,
    /// Each mode's conjugate partner when the loop is closed under
    /// conjugation ([`Loop::pair_conjugates`]).
    partner: Option<Vec<usize>>,
}

impl Loop {
    /// The gain u = W(t)·(L̂c) of the modes integrated: A(t) =
    /// −(I + Δm P H)⁻¹ P, with the quasi-static fast modes
    /// (I + A D_f)⁻¹ A.
    fn gain(&self, t: f64) -> [[c64; 2]; 2] {
        let p = p_of(t, self.om);
        let ph = mul2(p, self.h);
        let m = [[1.0 + self.dm * ph[0][0], self.dm * ph[0][1]], [self.dm * ph[1][0], 1.0 + self.dm * ph[1][1]]];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let inv = [[m[1][1] / det, -m[0][1] / det], [-m[1][0] / det, m[0][0] / det]];
        let a = mul2(inv, p);
        let a = [[c64::new(-a[0][0], 0.0), c64::new(-a[0][1], 0.0)], [c64::new(-a[1][0], 0.0), c64::new(-a[1][1], 0.0)]];
        let d = self.d_fast;
        let mut k = [[c64::new(0.0, 0.0); 2]; 2];
        for r in 0..2 {
            for c in 0..2 {
                k[r][c] = a[r][0] * d[0][c] + a[r][1] * d[1][c] + if r == c { 1.0 } else { 0.0 };
            }
        }
        let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
        let ki = [[k[1][1] / det, -k[0][1] / det], [-k[1][0] / det, k[0][0] / det]];
        let mut out = [[c64::new(0.0, 0.0); 2]; 2];
        for r in 0..2 {
            for c in 0..2 {
                out[r][c] = ki[r][0] * a[0][c] + ki[r][1] * a[1][c];
            }
        }
        out
    }

    /// N(u, t) for the columns of u (m rows, column-major).
    fn rate(&self, u: &[c64], t: f64, out: &mut [c64]) {
        let m = self.lam.len();
        let a = self.gain(t);
        for col in 0..u.len() / m {
            let uc = &u[col * m..(col + 1) * m];
            let mut w = [c64::new(0.0, 0.0); 2];
            for (r, wr) in w.iter_mut().enumerate() {
                *wr = self.l[r].iter().zip(uc).map(|(l, v)| l * v).sum();
            }
            let f = [w[0] * a[0][0] + w[1] * a[0][1], w[0] * a[1][0] + w[1] * a[1][1]];
            for (i, o) in out[col * m..(col + 1) * m].iter_mut().enumerate() {
                *o = self.g[i][0] * f[0] + self.g[i][1] * f[1];
            }
        }
    }

    /// Integrate the columns of u (m rows, column-major) over one period in
    /// `steps` ETDRK4 steps; `each(t, u)` sees u at every step's start.
    fn integrate(&self, u: &mut [c64], steps: usize, mut each: impl FnMut(f64, &[c64])) {
        let m = self.lam.len();
        let h = std::f64::consts::PI / self.om / steps as f64;
        let coef: Vec<[c64; 6]> = self
            .lam
            .iter()
            .map(|&l| {
                let z = l * h;
                let [e, p1, p2, p3] = phis(z);
                let [e2, q1, _, _] = phis(z * 0.5);
                [e, e2, q1 * (h / 2.0), (p1 - p2 * 3.0 + p3 * 4.0) * h, (p2 - p3 * 2.0) * h, (p3 * 4.0 - p2) * h]
            })
            .collect();
        let len = u.len();
        let z0 = c64::new(0.0, 0.0);
        let (mut nu, mut na, mut nb, mut nc) = (vec![z0; len], vec![z0; len], vec![z0; len], vec![z0; len]);
        let (mut a, mut b, mut c) = (vec![z0; len], vec![z0; len], vec![z0; len]);
        for step in 0..steps {
            let t = step as f64 * h;
            each(t, u);
            self.rate(u, t, &mut nu);
            for k in 0..len {
                let cf = &coef[k % m];
                a[k] = cf[1] * u[k] + cf[2] * nu[k];
            }
            self.rate(&a, t + h / 2.0, &mut na);
            for k in 0..len {
                let cf = &coef[k % m];
                b[k] = cf[1] * u[k] + cf[2] * na[k];
            }
            self.rate(&b, t + h / 2.0, &mut nb);
            for k in 0..len {
                let cf = &coef[k % m];
                c[k] = cf[1] * a[k] + cf[2] * (nb[k] * 2.0 - nu[k]);
            }
            self.rate(&c, t + h, &mut nc);
            for k in 0..len {
                let cf = &coef[k % m];
                u[k] = cf[0] * u[k] + cf[3] * nu[k] + cf[4] * (na[k] + nb[k]) * 2.0 + cf[5] * nc[k];
            }
        }
    }

    /// The principal exponents ln μ / T_p of the monodromy at `steps` per
    /// period but for the `decaying` smallest multipliers, and their
    /// eigenvectors; [`Self::resolve`] resolves their frequencies. Each
    /// coordinate i's content is
    /// taken about its own averaged frequency: the harmonics K + k,
    /// K = round((Im Λ_i − Im s₀)/2Ω), |k| ≤ 3, so that a blade's high
    /// mode, which the hub barely moves, is not read at a harmonic of Ω
    /// thousands away from where it rings.
    fn principal(&self, steps: usize, decaying: usize) -> Result<Principal, super::RotorError> {
        let m = self.lam.len();
        let tp = std::f64::consts::PI / self.om;
        // One column of each conjugate pair integrated (`pair_conjugates`), the
        // other its image.
        let partner = &self.partner;
        let starts: Vec<usize> = (0..m).filter(|&i| partner.as_ref().is_none_or(|p| p[i] >= i)).collect();
        let mut u = vec![c64::new(0.0, 0.0); m * starts.len()];
        for (c, &i) in starts.iter().enumerate() {
            u[c * m + i] = c64::new(1.0, 0.0);
        }
        self.integrate(&mut u, steps, |_, _| {});
        if u.iter().any(|v| !v.is_finite()) {
            return Err(fail("the monodromy matrix overflowed"));
        }
        let mut phi = Mat::<c64>::zeros(m, m);
        for (c, &j) in starts.iter().enumerate() {
            let col = &u[c * m..(c + 1) * m];
            for i in 0..m {
                phi[(i, j)] = col[i];
            }
            if let Some(p) = &partner {
                if p[j] != j {
                    for i in 0..m {
                        phi[(p[i], p[j])] = col[i].conj();
                    }
                }
            }
        }
        let ev = phi.eigen().map_err(|_| fail("the monodromy's eigenvalues did not converge"))?;
        let mut order: Vec<usize> = (0..m).collect();
        let mu: Vec<c64> = (0..m).map(|j| ev.S().column_vector()[j]).collect();
        order.sort_by(|&a, &b| mu[b].norm().total_cmp(&mu[a].norm()));
        order.truncate(m - decaying);
        let v = ev.U();
        Ok(Principal {
            s0: order.iter().map(|&j| c64::new(mu[j].norm().max(f64::MIN_POSITIVE).ln(), mu[j].arg()) / tp).collect(),
            vectors: order.iter().map(|&j| (0..m).map(|i| v[(i, j)]).collect()).collect(),
        })
    }

    /// Pair each loop mode with its conjugate ([`Self::partner`]), where
    /// the loop is closed under conjugation: Λ of the partner the exact
    /// conjugate, its G and L̂ the conjugates to 1e-9 (the two are solved
    /// separately: 1e-12 apart on Hammond's rotor), which are then set to
    /// their mean and its conjugate; a real mode with real G and L̂ is its
    /// own partner; D_f real. Then c(t) from e_j gives the solution from
    /// e_{p(j)} as P c̄(t), P the permutation of the partners, and the
    /// monodromy needs one column of each pair (half the integration).
    /// Otherwise nothing changes, and every column is integrated.
    fn pair_conjugates(&mut self) {
        let m = self.lam.len();
        if self.d_fast.iter().flatten().any(|v| v.im != 0.0) {
            return;
        }
        let close = |a: c64, b: c64| (a - b).norm() <= 1e-9 * a.norm().max(b.norm());
        let mut partner = vec![usize::MAX; m];
        for i in 0..m {
            if partner[i] != usize::MAX {
                continue;
            }
            if self.lam[i].im == 0.0 {
                let real = |v: c64| v.im == 0.0;
                if !(real(self.g[i][0]) && real(self.g[i][1]) && real(self.l[0][i]) && real(self.l[1][i])) {
                    return;
                }
                partner[i] = i;
                continue;
            }
            let pairs = |j: usize| {
                partner[j] == usize::MAX
                    && self.lam[j] == self.lam[i].conj()
                    && (0..2).all(|r| close(self.g[j][r], self.g[i][r].conj()) && close(self.l[r][j], self.l[r][i].conj()))
            };
            let Some(j) = (i + 1..m).find(|&j| pairs(j)) else { return };
            (partner[i], partner[j]) = (j, i);
        }
        for (i, &j) in partner.iter().enumerate() {
            if j > i {
                for r in 0..2 {
                    let g = (self.g[i][r] + self.g[j][r].conj()) * 0.5;
                    (self.g[i][r], self.g[j][r]) = (g, g.conj());
                    let l = (self.l[r][i] + self.l[r][j].conj()) * 0.5;
                    (self.l[r][i], self.l[r][j]) = (l, l.conj());
                }
            }
        }
        self.partner = Some(partner);
    }

    /// The exponents of `p` with their frequencies resolved, each with its
    /// purity and its share per loop coordinate in its leading harmonic:
    /// a second pass of the integration from the monodromy's eigenvectors,
    /// in `steps` per period (p's: a strongly damped exponent's content
    /// weighs c(t) by e^{−s₀t}, up to e^{10} over a period on Hammond's
    /// rotor, and at a quarter of the steps the integration's error, so
    /// amplified, moved two exponents to another harmonic).
    fn resolve(&self, p: &Principal, steps: usize) -> Vec<(c64, f64, Vec<f64>)> {
        let (m, r, s0) = (self.lam.len(), p.s0.len(), &p.s0);
        // Second pass: the harmonic content of p_j(t) = e^{−s0 t} c_j(t).
        let om2 = 2.0 * self.om;
        const KMAX: i64 = 3;
        let nh = (2 * KMAX + 1) as usize;
        let base_k: Vec<i64> =
            (0..r).flat_map(|j| (0..m).map(move |i| (j, i))).map(|(j, i)| ((self.lam[i].im - s0[j].im) / om2).round() as i64).collect();
        let mut content = vec![c64::new(0.0, 0.0); nh * m * r];
        let mut w = vec![c64::new(0.0, 0.0); m * r];
        for (jj, vj) in p.vectors.iter().enumerate() {
            w[jj * m..(jj + 1) * m].copy_from_slice(vj);
        }
        // e^{−i K 2Ω t} for each K the coordinates use, taken once per step.
        let (kmin, kmax) = base_k.iter().fold((0, 0), |(a, b), &k| (a.min(k), b.max(k)));
        let mut shift = vec![c64::new(0.0, 0.0); (kmax - kmin + 1) as usize];
        let used: Vec<i64> = {
            let mut u = base_k.clone();
            u.sort_unstable();
            u.dedup();
            u
        };
        let mut turn = vec![c64::new(0.0, 0.0); nh];
        self.integrate(&mut w, steps, |t, u| {
            for (k, f) in (-KMAX..=KMAX).zip(turn.iter_mut()) {
                *f = c64::new(0.0, -(k as f64) * om2 * t).exp();
            }
            for &k in &used {
                shift[(k - kmin) as usize] = c64::new(0.0, -(k as f64) * om2 * t).exp();
            }
            for (j, s) in s0.iter().enumerate() {
                let damp = (-s * t).exp();
                for i in 0..m {
                    let x = damp * u[j * m + i] * shift[(base_k[j * m + i] - kmin) as usize];
                    for (ki, f) in turn.iter().enumerate() {
                        content[(ki * r + j) * m + i] += f * x;
                    }
                }
            }
        });
        let mut out = Vec::with_capacity(r);
        for (j, s) in s0.iter().enumerate() {
            let mut power: std::collections::BTreeMap<i64, f64> = std::collections::BTreeMap::new();
            for i in 0..m {
                for (ki, k) in (-KMAX..=KMAX).enumerate() {
                    *power.entry(base_k[j * m + i] + k).or_default() += self.weight[i].powi(2) * content[(ki * r + j) * m + i].norm_sqr();
                }
            }
            let total: f64 = power.values().sum();
            let (&best, &top) = power.iter().max_by(|a, b| a.1.total_cmp(b.1)).unwrap_or((&0, &0.0));
            let shares: Vec<f64> = (0..m)
                .map(|i| {
                    let k = best - base_k[j * m + i];
                    if k.abs() > KMAX {
                        return 0.0;
                    }
                    self.weight[i].powi(2) * content[(((k + KMAX) as usize) * r + j) * m + i].norm_sqr()
                })
                .collect();
            out.push((s + c64::new(0.0, best as f64 * om2), top / total.max(1e-300), shares));
        }
        out
    }

    /// For a loop mode i whose multiplier is too small to resolve: its
    /// root moved by the mean of its own coupling, Λ_i + G_i W̄ L̂_i
    /// (first-order averaging), and the amplitude of the rest of that
    /// coupling, max_t |G_i (W(t) − W̄) L̂_i|, a bound on what averaging
    /// leaves out while it is below the root's distance to its neighbours.
    fn averaged_exponent(&self, lam: c64, g: [c64; 2], l: [c64; 2]) -> (c64, f64) {
        const SAMPLES: usize = 64;
        let tp = std::f64::consts::PI / self.om;
        let gains: Vec<[[c64; 2]; 2]> = (0..SAMPLES).map(|k| self.gain(k as f64 * tp / SAMPLES as f64)).collect();
        let mut mean = [[c64::new(0.0, 0.0); 2]; 2];
        for gk in &gains {
            for r in 0..2 {
                for c in 0..2 {
                    mean[r][c] += gk[r][c] / SAMPLES as f64;
                }
            }
        }
        let coupling = |a: &[[c64; 2]; 2]| {
            let mut z = c64::new(0.0, 0.0);
            for r in 0..2 {
                for c in 0..2 {
                    z += g[r] * a[r][c] * l[c];
                }
            }
            z
        };
        let shift = coupling(&mean);
        let amplitude = gains.iter().map(|g| (coupling(g) - shift).norm()).fold(0.0, f64::max);
        (lam + shift, amplitude)
    }
}

/// A₀'s roots and a basis of eigenvectors (columns of unit norm) that
/// stays independent where roots are equal: the blades' uncoupled modes
/// (flap of every blade alike) are equal to rounding, and the eigenvector
/// solve returns nearly parallel vectors for them. Each cluster of roots
/// within 1e-8 of max(|λ|, 1) of one another gets instead an orthonormal
/// basis of its invariant subspace, by two steps of inverse iteration
/// from its computed vectors at a shift 1e-10 off the cluster's mean and
/// Gram–Schmidt; its roots are the diagonal of A₀ there (the rest is of
/// the order of the cluster's spread).
fn modal_basis(a0: &Mat<f64>) -> Result<(Vec<c64>, Mat<c64>), super::RotorError> {
    let m = a0.nrows();
    let (mut lam, mut x) = real_eigen(a0, true)?;
    let normalise = |x: &mut Mat<c64>, j: usize| {
        let norm = (0..m).map(|i| x[(i, j)].norm_sqr()).sum::<f64>().sqrt();
        for i in 0..m {
            x[(i, j)] /= norm;
        }
    };
    for j in 0..m {
        normalise(&mut x, j);
    }
    let mut cluster_of: Vec<usize> = (0..m).collect();
    for i in 0..m {
        for j in 0..i {
            if (lam[i] - lam[j]).norm() <= 1e-8 * lam[i].norm().max(1.0) {
                cluster_of[i] = cluster_of[j];
                break;
            }
        }
    }
    let ac = Mat::from_fn(m, m, |i, j| c64::new(a0[(i, j)], 0.0));
    for c in 0..m {
        let members: Vec<usize> = (0..m).filter(|&j| cluster_of[j] == c).collect();
        if members.len() < 2 {
            continue;
        }
        let mean = members.iter().map(|&j| lam[j]).sum::<c64>() / members.len() as f64;
        let shift = mean + c64::new(1e-10, 1e-10) * mean.norm().max(1.0);
        let shifted = Mat::from_fn(m, m, |i, j| ac[(i, j)] - if i == j { shift } else { c64::new(0.0, 0.0) });
        let lu = shifted.partial_piv_lu();
        let mut v = Mat::from_fn(m, members.len(), |i, k| x[(i, members[k])]);
        for _ in 0..2 {
            v = lu.solve(&v);
            for k in 0..v.ncols() {
                for _ in 0..2 {
                    for p in 0..k {
                        let d: c64 = (0..m).map(|i| v[(i, p)].conj() * v[(i, k)]).sum();
                        for i in 0..m {
                            let vp = v[(i, p)];
                            v[(i, k)] -= d * vp;
                        }
                    }
                }
                let norm = (0..m).map(|i| v[(i, k)].norm_sqr()).sum::<f64>().sqrt();
                if !(norm > 0.0 && norm.is_finite()) {
                    return Err(fail("an invariant subspace of equal roots could not be formed"));
                }
                for i in 0..m {
                    v[(i, k)] /= norm;
                }
            }
        }
        let av = &ac * &v;
        for (k, &j) in members.iter().enumerate() {
            lam[j] = (0..m).map(|i| v[(i, k)].conj() * av[(i, k)]).sum();
            for i in 0..m {
                x[(i, j)] = v[(i, k)];
            }
        }
    }
    Ok((lam, x))
}

fn roots_of(a: &Mat<f64>) -> Result<Vec<c64>, super::RotorError> {
    Ok(real_eigen(a, false)?.0)
}

/// Eigenvalues (and with `vectors` eigenvectors, unit norm) of a real
/// matrix by the balanced EISPACK path of `auxblade_dense::real_eigen`:
/// faer's real Schur form was measured to take minutes on these matrices
/// (its deflation swaps on the blades' clusters of equal roots, at 10
/// per series), and balancing keeps the rounding of a stiff blade's
/// roots to ‖D⁻¹A₀D‖ rather than ‖A₀‖.
fn real_eigen(a: &Mat<f64>, vectors: bool) -> Result<(Vec<c64>, Mat<c64>), super::RotorError> {
    let m = a.nrows();
    if m == 0 {
        return Ok((Vec::new(), Mat::zeros(0, 0)));
    }
    let mut ws = auxblade_dense::real_eigen::SchurWorkspace::new(m);
    let mut rows: Vec<f64> = (0..m).flat_map(|i| (0..m).map(move |j| (i, j))).map(|(i, j)| a[(i, j)]).collect();
    let (wr, wi) = if vectors { ws.eigen(m, &mut rows) } else { ws.eigenvalues(m, &mut rows) }
        .map_err(|e| fail(format!("the averaged rotor's roots: {e}")))?;
    let lam: Vec<c64> = wr.iter().zip(wi).map(|(&r, &i)| c64::new(r, i)).collect();
    let mut x = Mat::<c64>::zeros(if vectors { m } else { 0 }, if vectors { m } else { 0 });
    if vectors {
        let (mut re, mut im) = (vec![0.0; m], vec![0.0; m]);
        for j in 0..m {
            ws.vector(j, &mut re, &mut im);
            for i in 0..m {
                x[(i, j)] = c64::new(re[i], im[i]);
            }
        }
    }
    Ok((lam, x))
}

/// The Floquet analysis of the averaged system `sys` with periodic part
/// `periodic` (none: the averaged roots themselves), in the modal
/// coordinates of `modal_basis`.
pub(crate) fn analyse(sys: &System, periodic: Option<Periodic>, opts: &FloquetOptions) -> Result<Floquet, super::RotorError> {
    let om = sys.omega;
    if periodic.is_some() && om <= 0.0 {
        return Err(fail("a periodic system needs a rotor speed above 0"));
    }
    let red = reduce(sys, periodic.as_ref())?;
    let m = red.a0.nrows();
    let period = if om > 0.0 { std::f64::consts::PI / om } else { f64::INFINITY };
    let constant = |lam: Vec<c64>| Floquet {
        exponents: lam.iter().map(|&s| Exponent::unreached(s)).collect(),
        averaged: lam,
        omega: om,
        period,
        steps: 0,
        converged: true,
        worst: 0.0,
        loop_size: 0,
    };
    let (Some(p), Some(e)) = (periodic, red.e.as_ref()) else { return Ok(constant(roots_of(&red.a0)?)) };
    let n = sys.n();
    // Ê in the manifold's coordinates; modal coordinates of A₀.
    let eh = Mat::from_fn(e.nrows(), 2, |i, c| e[(i, c)] / red.s[i]);
    let et = red.t.transpose() * &eh;
    let nc = m;
    let (lam, x0) = modal_basis(&red.a0)?;
    // X with columns of unit norm, and each mode's weight, the Ã-norm of
    // its q (y = S T X c).
    let x = x0;
    let stp = Mat::from_fn(red.t.nrows(), nc, |i, j| c64::new(red.s[i] * red.t[(i, j)], 0.0));
    let y = &stp * &x;
    let weight: Vec<f64> = (0..nc)
        .map(|j| {
            let mut norm = 0.0;
            for a in 0..n {
                for b in 0..n {
                    let v = sys.a[(a, b)];
                    if v != 0.0 {
                        norm += (y[(a, j)].conj() * y[(b, j)] * v).re;
                    }
                }
            }
            norm.max(0.0).sqrt()
        })
        .collect();
    let xinv = x.partial_piv_lu().inverse();
    let cond = x.norm_l2() * xinv.norm_l2();
    if !cond.is_finite() || cond > 1e10 {
        return Err(fail(format!("the modes the hub reaches are nearly dependent (condition {cond:.1e})")));
    }
    // G = X⁻¹ Tᵀ S⁻¹ E.
    let etc = Mat::from_fn(nc, 2, |i, c| c64::new(et[(i, c)], 0.0));
    let g = &xinv * &etc;
    // L (2 × ny): Δm·ζ̈ rows of J₀ + brackets on ζ̇ and ζ; L̂ = L S T X.
    let ny = red.j0.nrows();
    let (bv, cv) = p.brackets(om);
    let mut l = Mat::<f64>::zeros(2, ny);
    for r in 0..2 {
        for c in 0..ny {
            l[(r, c)] = p.dm * red.j0[(n + p.at + r, c)];
        }
        for c in 0..2 {
            l[(r, n + p.at + c)] += bv[r][c];
            l[(r, p.at + c)] += cv[r][c];
        }
    }
    let lc = Mat::from_fn(2, ny, |i, j| c64::new(l[(i, j)], 0.0));
    let lh = &lc * &y;
    let h = [[e[(n + p.at, 0)], e[(n + p.at, 1)]], [e[(n + p.at + 1, 0)], e[(n + p.at + 1, 1)]]];
    // The loop: modes both reached and seen.
    let strength: Vec<f64> = (0..nc)
        .map(|j| (g[(j, 0)].norm_sqr() + g[(j, 1)].norm_sqr()).sqrt() * (lh[(0, j)].norm_sqr() + lh[(1, j)].norm_sqr()).sqrt())
        .collect();
    let top = strength.iter().copied().fold(0.0, f64::max);
    let inside: Vec<usize> = (0..nc).filter(|&j| top > 0.0 && strength[j] > 1e-10 * top).collect();
    let averaged = lam.clone();
    if inside.is_empty() {
        return Ok(constant(averaged));
    }
    // Modes above FAST_HARMONICS harmonics of the coefficients ring too
    // fast to integrate: quasi-static, c_i = −G_i u/Λ_i, in the gain.
    let (quasi, inside): (Vec<usize>, Vec<usize>) = inside.into_iter().partition(|&j| lam[j].norm() > FAST_HARMONICS * 2.0 * om);
    let mut d_fast = [[c64::new(0.0, 0.0); 2]; 2];
    let mut d_terms = [[0.0f64; 2]; 2];
    for &j in &quasi {
        for r in 0..2 {
            for c in 0..2 {
                let term = lh[(r, j)] * g[(j, c)] / lam[j];
                d_fast[r][c] += term;
                d_terms[r][c] += term.norm();
            }
        }
    }
    // D_f is real: its quasi-static modes come in conjugate pairs (equal
    // |Λ|) whose terms are conjugates; the imaginary part their sum leaves
    // is rounding, and set to 0 keeps the loop closed under conjugation
    // ([`Loop::pair_conjugates`]).
    for r in 0..2 {
        for c in 0..2 {
            if d_fast[r][c].im.abs() <= 8.0 * (quasi.len() + 1) as f64 * f64::EPSILON * d_terms[r][c] {
                d_fast[r][c].im = 0.0;
            }
        }
    }
    let mut lp = Loop {
        lam: inside.iter().map(|&j| lam[j]).collect(),
        g: inside.iter().map(|&j| [g[(j, 0)], g[(j, 1)]]).collect(),
        l: [inside.iter().map(|&j| lh[(0, j)]).collect(), inside.iter().map(|&j| lh[(1, j)]).collect()],
        weight: inside.iter().map(|&j| weight[j]).collect(),
        d_fast,
        h,
        dm: p.dm,
        om,
        partner: None,
    };
    lp.pair_conjugates();
    // Loop modes that decay by more than e^18 more than the slowest over
    // a period: their multipliers are below the monodromy's rounding.
    let slowest = lp.lam.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    let decaying: Vec<usize> = (0..lp.lam.len()).filter(|&i| (lp.lam[i].re - slowest) * period < -18.0).collect();
    let mut exponents: Vec<Exponent> = averaged.iter().map(|&s| Exponent::unreached(s)).collect();
    for &j in &quasi {
        let (s, accuracy) = lp.averaged_exponent(lam[j], [g[(j, 0)], g[(j, 1)]], [lh[(0, j)], lh[(1, j)]]);
        exponents[j] = Exponent { s, accuracy, purity: f64::NAN, periodic: true };
    }
    if lp.lam.is_empty() {
        let worst = exponents.iter().map(|e| e.accuracy / e.s.norm().max(om)).fold(0.0, f64::max);
        return Ok(Floquet { exponents, averaged, omega: om, period, steps: 0, converged: true, worst, loop_size: quasi.len() });
    }
    // Levels compared on the principal exponents, Im s modulo 2Ω.
    let apart = |a: c64, b: c64| {
        let d = (a.im - b.im).rem_euclid(2.0 * om);
        (a.re - b.re).hypot(d.min(2.0 * om - d))
    };
    let mut steps = opts.steps.max(8);
    let mut previous = lp.principal(steps, decaying.len())?;
    // The moves at the doubling before, per exponent of `previous`.
    let mut moves_before: Option<Vec<f64>> = None;
    let (last, accuracy, converged, shift) = loop {
        let next = steps * 2;
        let current = lp.principal(next, decaying.len())?;
        let nearest = |s: c64| {
            let d = previous.s0.iter().map(|q| apart(s, *q));
            d.enumerate().fold((0, f64::INFINITY), |best, (j, d)| if d < best.1 { (j, d) } else { best })
        };
        let moved: Vec<(usize, f64)> = current.s0.iter().map(|s| nearest(*s)).collect();
        // Each exponent where its last two moves d_before, d show the
        // method's order (r = d_before/d in 8 … 32, order 3 to 5): its
        // Richardson extrapolation s + δ/(r − 1), δ its move (Im modulo
        // 2Ω), r at most 16; its stated accuracy d/(r − 1), the estimated
        // error of s itself, which bounds the extrapolated value's. Else
        // s and the move d.
        let (acc, shift): (Vec<f64>, Vec<c64>) = moved
            .iter()
            .zip(&current.s0)
            .map(|(&(j, d), &s)| match moves_before.as_ref().map(|b| b[j] / d) {
                Some(r) if (8.0..=32.0).contains(&r) => {
                    let mut delta = s - previous.s0[j];
                    delta.im -= 2.0 * om * (delta.im / (2.0 * om)).round();
                    let k = r.min(16.0) - 1.0;
                    (d / k, delta / k)
                }
                _ => (d, c64::new(0.0, 0.0)),
            })
            .unzip();
        steps = next;
        // Each against the size of the averaged root it is nearest modulo 2Ω.
        let size = |s: c64| lp.lam.iter().min_by(|a, b| apart(s, **a).total_cmp(&apart(s, **b))).map_or(s.norm(), |l| l.norm());
        let ok = current.s0.iter().zip(&acc).all(|(s, a)| *a <= opts.tol * size(*s).max(om));
        if ok || steps * 2 > opts.max_steps {
            break (current, acc, ok, shift);
        }
        moves_before = Some(moved.iter().map(|m| m.1).collect());
        previous = current;
    };
    // The content is read about the level's own exponents, then each
    // extrapolated.
    let level: Vec<(c64, f64, Vec<f64>)> =
        lp.resolve(&last, steps).into_iter().zip(&shift).map(|((s, purity, shares), d)| (s + d, purity, shares)).collect();
    // Each loop exponent to the loop's averaged mode it holds most of.
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (k, (_, _, shares)) in level.iter().enumerate() {
        let total: f64 = shares.iter().sum::<f64>().max(1e-300);
        for (i, sh) in shares.iter().enumerate() {
            pairs.push((sh / total, k, i));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let (mut taken_k, mut taken_i) = (vec![false; level.len()], vec![false; inside.len()]);
    for &i in &decaying {
        taken_i[i] = true;
        let (s, accuracy) = lp.averaged_exponent(lp.lam[i], lp.g[i], [lp.l[0][i], lp.l[1][i]]);
        exponents[inside[i]] = Exponent { s, accuracy, purity: f64::NAN, periodic: true };
    }
    for (_, k, i) in pairs {
        if taken_k[k] || taken_i[i] {
            continue;
        }
        (taken_k[k], taken_i[i]) = (true, true);
        let (s, purity, _) = level[k];
        exponents[inside[i]] = Exponent { s, accuracy: accuracy[k], purity, periodic: true };
    }
    let worst = exponents.iter().map(|e| e.accuracy / e.s.norm().max(om)).fold(0.0, f64::max);
    Ok(Floquet { exponents, averaged, omega: om, period, steps, converged, worst, loop_size: inside.len() + quasi.len() })
}

impl super::Rotor {
    /// The rotor's characteristic exponents (module docs): for a periodic
    /// rotor ([`Self::periodic`]) from the monodromy over π/Ω, for a
    /// constant one the roots of its reduced ODE. Exponents the periodic
    /// terms do not reach are the averaged rotor's roots as its own solve
    /// gives them ([`Self::solve`] of [`Self::averaged`]), which holds an
    /// undamped root on the imaginary axis where the reduced ODE's
    /// nonsymmetric eigen solve has rounding of its stiffest roots.
    pub fn floquet(&self, opts: &FloquetOptions) -> Result<Floquet, super::RotorError> {
        let averaged = self.averaged().solve_with(&self.blade.options)?;
        self.floquet_on(opts, &averaged)
    }

    pub(super) fn floquet_on(&self, opts: &FloquetOptions, averaged: &crate::modal::Solution) -> Result<Floquet, super::RotorError> {
        let (sys, periodic) = self.assemble()?;
        let sys = if sys.stiff.is_empty() { sys } else { sys.folded() };
        // A hub far heavier than its blades: in coordinates of unit mass,
        // as `Rotor::solve_plain`; the hub's two share one scale d (the
        // averaged support is isotropic), so its periodic terms scale by d².
        let (sys, periodic) = match super::unit_mass_if_heavy(&sys) {
            Some((scaled, d)) => {
                let periodic = periodic.map(|p| {
                    let dd = d[p.at] * d[p.at + 1];
                    Periodic { dm: p.dm * dd, dc: p.dc * dd, dk: p.dk * dd, ..p }
                });
                (scaled, periodic)
            }
            None => (sys, periodic),
        };
        let mut fl = analyse(&sys, periodic, opts)?;
        snap(&mut fl, averaged);
        Ok(fl)
    }
}

/// Each exponent the periodic terms do not reach, and its averaged root,
/// to the averaged solve's nearest root (or its conjugate) when within
/// 1e-4 of max(|s|, 1).
fn snap(fl: &mut Floquet, sol: &crate::modal::Solution) {
    let roots: Vec<c64> =
        sol.modes.iter().flat_map(|m| [c64::new(m.eigenvalue[0], m.eigenvalue[1]), c64::new(m.eigenvalue[0], -m.eigenvalue[1])]).collect();
    for (e, a) in fl.exponents.iter_mut().zip(fl.averaged.iter_mut()) {
        if e.periodic {
            continue;
        }
        let Some(&r) = roots.iter().min_by(|x, y| (*x - e.s).norm().total_cmp(&(*y - e.s).norm())) else { continue };
        if (r - e.s).norm() <= 1e-4 * e.s.norm().max(1.0) {
            e.s = r;
            *a = r;
        }
    }
}

/// Put each exponent in place of the averaged root it continues, in
/// `sol` (the averaged rotor's solve): every mode takes the exponent of
/// the nearest unused averaged root (its conjugate where the exponent's
/// Im s < 0, a listed mode having Im s ≥ 0), its frequency, damping and
/// stability follow, the modes are sorted by frequency again and the
/// warnings of instability replaced.
pub(crate) fn carry(sol: &mut crate::modal::Solution, fl: &Floquet, tol: f64) {
    use crate::modal::{Kind, SolveWarning};
    let mut used = vec![false; fl.averaged.len()];
    let om = fl.omega;
    for m in &mut sol.modes {
        let root = c64::new(m.eigenvalue[0], m.eigenvalue[1]);
        let Some(j) = (0..fl.averaged.len())
            .filter(|&j| !used[j])
            .min_by(|&a, &b| (fl.averaged[a] - root).norm().total_cmp(&(fl.averaged[b] - root).norm()))
        else {
            continue;
        };
        used[j] = true;
        let s = fl.exponents[j].s;
        let s = if s.im < 0.0 { s.conj() } else { s };
        let abs = s.norm();
        m.eigenvalue = [s.re, s.im];
        m.frequency_rad_s = s.im.abs();
        m.frequency_hz = m.frequency_rad_s / (2.0 * std::f64::consts::PI);
        m.per_rev = (om > 0.0).then(|| m.frequency_rad_s / om);
        m.damping_ratio = if abs > 0.0 { -s.re / abs } else { 0.0 };
        m.stable = s.re <= 1e-9 * abs;
    }
    sol.modes.sort_by(|a, b| a.frequency_rad_s.total_cmp(&b.frequency_rad_s).then(a.eigenvalue[0].total_cmp(&b.eigenvalue[0])));
    sol.warnings.retain(|w| !matches!(w, SolveWarning::Unstable { .. }));
    let unstable: Vec<[f64; 2]> = sol.modes.iter().filter(|m| !m.stable && m.kind == Kind::Blade).map(|m| m.eigenvalue).collect();
    if !unstable.is_empty() {
        sol.warnings.push(SolveWarning::Unstable { eigenvalues: unstable });
    }
    sol.warnings.push(SolveWarning::Floquet { steps: fl.steps, worst: fl.worst, tol, converged: fl.converged, loop_size: fl.loop_size });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loop of two conjugate pairs and a real mode, coupled through a
    /// periodic hub: the monodromy from one column of each pair and its
    /// conjugate images has the exponents of the monodromy integrated
    /// column by column.
    #[test]
    fn a_conjugate_pair_is_integrated_once() {
        let z = |re: f64, im: f64| c64::new(re, im);
        let (l1, l2) = (z(-0.3, 14.0), z(-1.1, 37.0));
        let (g1, g2) = ([z(0.4, 0.1), z(-0.2, 0.3)], [z(0.1, -0.5), z(0.3, 0.2)]);
        let (k1, k2) = ([z(0.7, -0.2), z(0.1, 0.6)], [z(-0.4, 0.3), z(0.5, 0.1)]);
        let conj2 = |v: [c64; 2]| [v[0].conj(), v[1].conj()];
        let lam = vec![l1, l1.conj(), z(-2.0, 0.0), l2, l2.conj()];
        let g = vec![g1, conj2(g1), [z(0.3, 0.0), z(-0.1, 0.0)], g2, conj2(g2)];
        let ls = [k1, conj2(k1), [z(0.2, 0.0), z(0.4, 0.0)], k2, conj2(k2)];
        let lp = |paired: bool| {
            let mut lp = Loop {
                lam: lam.clone(),
                g: g.clone(),
                l: [ls.iter().map(|v| v[0]).collect(), ls.iter().map(|v| v[1]).collect()],
                weight: vec![1.0; 5],
                d_fast: [[c64::new(0.0, 0.0); 2]; 2],
                h: [[0.8, 0.1], [0.1, 0.6]],
                dm: 0.3,
                om: 5.0,
                partner: None,
            };
            if paired {
                lp.pair_conjugates();
                assert_eq!(lp.partner, Some(vec![1, 0, 2, 4, 3]));
            }
            lp
        };
        let mut full = lp(false).principal(512, 0).unwrap().s0;
        let mut half = lp(true).principal(512, 0).unwrap().s0;
        let key = |a: &c64, b: &c64| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re));
        full.sort_by(key);
        half.sort_by(key);
        assert_eq!(full.len(), 5);
        for (a, b) in full.iter().zip(&half) {
            assert!((a - b).norm() <= 1e-12 * a.norm().max(1.0), "{a} {b}");
        }
        // Not closed under conjugation: every column integrated.
        let mut open = lp(false);
        open.g[1][0] += c64::new(1e-3, 0.0);
        open.pair_conjugates();
        assert_eq!(open.partner, None);
    }
}
