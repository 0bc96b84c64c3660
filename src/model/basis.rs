//! Shape functions of the generalized-coordinate series (paper Eqs. 9, 19).
//!
//! The displacement fields are expanded as (Eq. 9)
//!
//! ```text
//! v(x,t) = Σ_j q_v(j) FV_(j)(x),  w(x,t) = Σ_k q_w(k) FW_(k)(x),  φ(x,t) = Σ_l q_φ(l) Fφ_(l)(x)
//! ```
//!
//! with the "unified" choice of Eq. (19):
//!
//! * v and w: `1` (root translation, only if [`Coordinates::root_translation`]),
//!   `x` (rigid rotation about the root, Eq. 19b), then clamped-free uniform-beam
//!   eigenfunctions `F_n` (Eqs. 19c, 19d: `F(0) = F'(0) = 0`);
//! * φ: `1` (rigid pitch, Eq. 19a), then the clamped-free torsion modes
//!   `sin((2l−1)πx/2L)` (Eq. 19e).
//!
//! The ordering inside q follows Eq. (10): the v series, then w, then φ.
//!
//! # The axial field
//!
//! A blade that stretches ([`crate::model::blade::Blade::has_axial_field`])
//! carries a fourth series after φ, the axial motion u of its beam line:
//! `1` (root translation, only with [`Coordinates::root_translation`]),
//! `x/L`, then the fixed–free rod modes `sin((2l−1)πx/2L)`, l = 1..lag−1
//! ([`Basis::with_axial`]). Every sine has u′(L) = 0; `x/L` lets the series
//! carry the tip strain that a tip body's inertia or a tip curvature
//! (u′ = d κ_c) needs. Where EA steps, x is replaced by the compliance
//! coordinate s = ∫ EA*/EA ([`Basis::with_axial_flexibility`],
//! [`crate::model::axial_flex`]). It is [`Field::U`] of the conditions
//! (`u`, `u'`: a platform's heave, a locked axial root).
//!
//! # Tip functions
//!
//! Every cantilever function has `F''(L) = F'''(L) = 0` and every torsion
//! sine `cos` of an odd multiple of π/2 at the tip, so the series carry no
//! moment and no torque at the free tip: a tip body with rotary inertia or
//! an offset centre of mass (which needs both) converges only as ~1/N in
//! them. [`Basis::with_tip_functions`] appends one function per series,
//! after the cantilever functions and before any release: the static shape
//! of the blade under a tip moment (v, w) or a tip torque (φ),
//!
//! ```text
//! v, w:  P'' = (2/L) E(L)/E(x),  and  P'' = (2/L²) (L − x) E(L)/E(x),   P(0) = P'(0) = 0
//! φ:     P'  = (1/L) GJ(L)/GJ(x),                                       P(0) = 0
//! ```
//!
//! (E = EI_vv, EI_ww) with the stiffness linear between the blade's stations
//! ([`TipShapes`]), integrated in closed form. On a uniform blade these are
//! `x²/L`, the cubic `x²(3L − x)/3L²` and `x/L`. On a
//! tapered blade the curvature under a tip moment gathers where the blade
//! is soft, near the tip, which `x²` (constant curvature) cannot follow: on
//! the NREL 5MW blade, whose last 0.3 m is 20 times softer in flap than the
//! metre before it, a tip flap inertia rocks on that piece. They
//! lie in the closure of the series (they have the clamped root
//! conditions), so they change no converged result, only the rate: with them
//! a rotary tip inertia converges as fast as a translational tip mass
//! (docs/blade.md, "Point masses in rotation").
//!
//! # Numerically stable cantilever functions
//!
//! The textbook form `cosh βx − cos βx − σ (sinh βx − sin βx)` subtracts two
//! numbers of size `e^{βL}` and loses every digit past about twelve modes. With
//! `z = βL` it is rewritten exactly as
//!
//! ```text
//! F(x) = A e^{−β(L−x)} + ½(1+σ) e^{−βx} − cos βx + σ sin βx,
//! A    = (sin z − cos z − e^{−z}) / (1 − e^{−2z} + 2 e^{−z} sin z),   1 − σ = 2 A e^{−z},
//! ```
//!
//! in which every term is bounded by a small constant on `[0, L]`, so values and
//! all derivatives are accurate to a few ulps (relative to `β^k`) for any mode
//! number. With this σ, `∫₀ᴸ F² dx = L`.

use crate::model::blade::Coordinates;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One of the three displacement fields of Eq. (9): the one `Field` of the
/// project, shared with the condition language's IR.
pub use auxblade_grammar::ir::Field;

/// Highest x-derivative order the basis provides for `f`: 4 for bending
/// (v, w), 3 for torsion.
pub fn max_order(f: Field) -> usize {
    match f {
        Field::V | Field::W => 4,
        Field::Phi => 3,
        Field::U => 2,
    }
}

/// The rigid-body (root) terms of Eq. (19a, b).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum RigidTerm {
    /// The constant `1` (root translation for v, w; rigid pitch for φ).
    Constant,
    /// The linear `x` (rigid rotation about the root; v and w only).
    Linear,
}

/// Errors of the fallible evaluation routines.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BasisError {
    /// The requested x-derivative is not provided (above 4 for bending, 3 for
    /// torsion).
    #[error("derivative order {order} of the {field} series is not available (max {max})")]
    OrderTooHigh { field: Field, order: usize, max: usize },
    /// The output slice has the wrong length.
    #[error("output slice has length {got}, expected {expected}")]
    LengthMismatch { expected: usize, got: usize },
}

/// One clamped-free bending eigenfunction in the stable form (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cantilever {
    /// β (1/m).
    beta: f64,
    /// A (see module docs).
    a: f64,
    /// σ.
    sigma: f64,
    /// ½ (1 + σ).
    half_1ps: f64,
}

impl Cantilever {
    pub(crate) fn new(z: f64, length: f64) -> Self {
        let ez = (-z).exp();
        let (s, c) = z.sin_cos();
        let a = (s - c - ez) / (1.0 - ez * ez + 2.0 * ez * s);
        let one_minus_sigma = 2.0 * a * ez;
        let sigma = 1.0 - one_minus_sigma;
        Cantilever { beta: z / length, a, sigma, half_1ps: 0.5 * (2.0 - one_minus_sigma) }
    }

    /// The bounded pieces of F at x (module docs): `A e^{−β(L−x)}`,
    /// `½(1+σ) e^{−βx}`, sin βx, cos βx.
    #[inline]
    fn parts(&self, x: f64, length: f64) -> (f64, f64, f64, f64) {
        let b = self.beta;
        let bx = b * x;
        let grow = self.a * (-(b * (length - x))).exp();
        let decay = self.half_1ps * (-bx).exp();
        let (s, c) = bx.sin_cos();
        (grow, decay, s, c)
    }

    /// β (1/m).
    pub(crate) fn beta(&self) -> f64 {
        self.beta
    }

    /// d^k F / dx^k at x, k ≤ 4 (caller checks).
    #[inline]
    pub(crate) fn eval(&self, k: usize, x: f64, length: f64) -> f64 {
        if k <= 2 {
            return self.eval012(x, length)[k];
        }
        let (grow, decay, s, c) = self.parts(x, length);
        let (b, sg) = (self.beta, self.sigma);
        // d^k/dξ^k of (−cos ξ + σ sin ξ), ξ = βx: the decaying term
        // alternates in sign with k.
        let val = if k == 3 { grow - decay + (-s - sg * c) } else { grow + decay + (-c + sg * s) };
        val * b.powi(k as i32)
    }

    /// F, F', F'' at x with one exponential pair and one sin_cos.
    #[inline]
    fn eval012(&self, x: f64, length: f64) -> [f64; 3] {
        let (grow, decay, s, c) = self.parts(x, length);
        let (b, sg) = (self.beta, self.sigma);
        [grow + decay + (-c + sg * s), (grow - decay + (s + sg * c)) * b, (grow + decay + (c - sg * s)) * b.powi(2)]
    }
}

/// β_n L, n = 1..=count, the roots of `cos z cosh z = −1` (clamped-free
/// uniform beam, Eq. 19c/d shape functions).
///
/// Solved as `cos z + 1/cosh z = 0` (bounded, no overflow) by Newton's method
/// safeguarded with bisection on the bracket `[(n−1)π, nπ]`, which contains
/// exactly one root. Converges to full double precision for every n.
pub fn clamped_free_roots(count: usize) -> Vec<f64> {
    (1..=count).map(clamped_free_root).collect()
}

fn clamped_free_root(n: usize) -> f64 {
    let f = |z: f64| z.cos() + 1.0 / z.cosh();
    let df = |z: f64| -z.sin() - z.tanh() / z.cosh();
    let (mut lo, mut hi) = ((n as f64 - 1.0) * PI, n as f64 * PI);
    let flo = f(lo);
    let mut z = (n as f64 - 0.5) * PI;
    for _ in 0..100 {
        let fz = f(z);
        if fz == 0.0 {
            return z;
        }
        if (fz > 0.0) == (flo > 0.0) {
            lo = z;
        } else {
            hi = z;
        }
        let mut next = z - fz / df(z);
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - z).abs() <= 4.0 * f64::EPSILON * z {
            return next;
        }
        z = next;
    }
    z
}

/// A quantity released at a joint station (docs/joints.md): the
/// series of `field` gains one discontinuous function that is zero inboard
/// of `station`,
///
/// ```text
/// v, w:  R(x) = (x − a)₊      (a slope jump: flap or lag hinge; R' = H(x − a), R'' = 0)
/// φ:     S(x) = H(x − a)      (a twist jump: pitch joint; S' = 0)
/// ```
///
/// Its coordinate is the jump itself: `jump(w')` for a ramp, `jump(phi)` for
/// a step. The derivatives are the regular parts (the Dirac term at `a` is
/// the joint's rotation, which strains nothing), so bending and torsion
/// energies see only the smooth series and the free joint carries no
/// moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Release {
    /// v (lag hinge), w (flap hinge) or φ (pitch joint).
    pub field: Field,
    /// Joint station a (m from the root), 0 < a < L.
    pub station: f64,
}

impl Release {
    /// The x-derivative order that jumps: 1 (slope) for v and w, 0 for φ.
    pub fn order(&self) -> usize {
        match self.field {
            Field::V | Field::W => 1,
            Field::Phi | Field::U => 0,
        }
    }

    /// d^k/dx^k of the release function at `x`; at `x == a` the inboard
    /// value unless `outboard`.
    #[inline]
    fn eval(&self, k: usize, x: f64, outboard: bool) -> f64 {
        let a = self.station;
        let out = x > a || (outboard && x == a);
        if !out {
            return 0.0;
        }
        match (self.field, k) {
            (Field::Phi, 0) => 1.0,
            (Field::Phi, _) => 0.0,
            (_, 0) => x - a,
            (_, 1) => 1.0,
            _ => 0.0,
        }
    }
}

/// The tip functions of a blade (module docs, "Tip functions"): the static
/// shapes of the blade under a tip moment and a tip force (v, w) and a tip
/// torque (φ), for stiffnesses linear between its stations, integrated in
/// closed form.
#[derive(Debug, Clone, PartialEq)]
pub struct TipShapes {
    x: Vec<f64>,
    /// Per field: the stiffness at each station (EI_vv, EI_ww, GJ).
    stiffness: [Vec<f64>; 3],
    /// Per function: its field, its kind, and at each station the lower
    /// derivatives (P', P for bending; P for φ) accumulated from the root.
    shapes: Vec<(Field, Load, Vec<[f64; 2]>)>,
}

/// The tip load a tip function is the static shape of.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Load {
    /// P'' = C/E(x) (v, w) or P' = C/GJ(x) (φ).
    Moment,
    /// P'' = C (L − x)/E(x).
    Force,
}

/// `log1p(r)/r`, `((1+r) log1p(r) − r)/r²`, `(1 − L1)/r` and `(½ − L2)/r`:
/// the integrals of `1/(1 + rτ/t)` against 1, `(t − τ)`, `τ` and
/// `(t − τ)τ` over `[0, t]`, divided by `t`, `t²`, `t²` and `t³`. Series
/// below |r| = 1e-2, where the closed forms cancel.
fn kernels(r: f64) -> [f64; 4] {
    if r.abs() < 1e-2 {
        // Σ (−r)^n times 1/(n+1), 1/((n+1)(n+2)), 1/(n+2), 1/((n+2)(n+3)).
        let mut out = [0.0; 4];
        let mut p = 1.0;
        for n in 0..10 {
            let m = n as f64;
            out[0] += p / (m + 1.0);
            out[1] += p / ((m + 1.0) * (m + 2.0));
            out[2] += p / (m + 2.0);
            out[3] += p / ((m + 2.0) * (m + 3.0));
            p *= -r;
        }
        return out;
    }
    let l = r.ln_1p();
    let l1 = l / r;
    let l2 = ((1.0 + r) * l - r) / (r * r);
    [l1, l2, (1.0 - l1) / r, (0.5 - l2) / r]
}

impl TipShapes {
    /// From the stations `x` (increasing, from 0 to L) and the stiffnesses
    /// there, `[EI_vv, EI_ww, GJ]` per station (positive).
    pub fn new(x: Vec<f64>, stiffness: &[[f64; 3]]) -> TipShapes {
        assert!(x.len() >= 2 && x.len() == stiffness.len(), "two or more stations, one stiffness each");
        let stiffness: [Vec<f64>; 3] = std::array::from_fn(|f| stiffness.iter().map(|s| s[f]).collect());
        let mut t = TipShapes { x, stiffness, shapes: Vec::new() };
        for f in Field::ALL {
            let loads: &[Load] = if f == Field::Phi { &[Load::Moment] } else { &[Load::Moment, Load::Force] };
            for &load in loads {
                let mut at = vec![[0.0; 2]; t.x.len()];
                for i in 1..t.x.len() {
                    let d = t.interval(f, load, &at[i - 1], i - 1, t.x[i] - t.x[i - 1]);
                    at[i] = if f == Field::Phi { [d[0], 0.0] } else { [d[1], d[0]] };
                }
                t.shapes.push((f, load, at));
            }
        }
        t
    }

    /// Number of tip functions of field `f`.
    pub fn count(&self, f: Field) -> usize {
        self.shapes.iter().filter(|s| s.0 == f).count()
    }

    /// `[P, P', P'', P''']` (φ: `[P, P', P'', 0]`) at `t` into interval `i`
    /// of one function, from its values `lower` = (P', P) (φ: (P, ·)) at
    /// the interval's start.
    fn interval(&self, f: Field, load: Load, lower: &[f64; 2], i: usize, t: f64) -> [f64; 4] {
        let (x, e) = (&self.x, &self.stiffness[f as usize]);
        let (l, h) = (x[x.len() - 1], x[i + 1] - x[i]);
        let (e0, e1) = (e[i], e[i + 1]);
        // E(τ) = e0 (1 + ρ τ) on the interval.
        let rho = if h > 0.0 { (e1 / e0 - 1.0) / h } else { 0.0 };
        let u = 1.0 + rho * t;
        let tip = e[e.len() - 1];
        let [f0, f1, g0, g1] = kernels(rho * t);
        let (f0, f1, g0, g1) = (t * f0, t * t * f1, t * t * g0, t * t * t * g1);
        match (f, load) {
            (Field::Phi, _) => {
                let c = tip / (l * e0);
                [lower[0] + c * f0, c / u, -c * rho / (u * u), 0.0]
            }
            (_, Load::Moment) => {
                let c = 2.0 * tip / (l * e0);
                [lower[1] + lower[0] * t + c * f1, lower[0] + c * f0, c / u, -c * rho / (u * u)]
            }
            (_, Load::Force) => {
                let c = 2.0 * tip / (l * l * e0);
                let a = l - x[i];
                [lower[1] + lower[0] * t + c * (a * f1 - g1), lower[0] + c * (a * f0 - g0), c * (a - t) / u, -c * (1.0 + rho * a) / (u * u)]
            }
        }
    }

    /// `[P, P', P'', P''']` of each tip function of field `f` at `x`, in
    /// order, passed to `out(j, derivatives)` (φ: `[P, P', P'', 0]`, its
    /// leading derivative being P').
    #[inline]
    fn eval(&self, f: Field, x: f64, mut out: impl FnMut(usize, [f64; 4])) {
        let n = self.x.len();
        let i = self.x[1..n - 1].partition_point(|&b| b <= x);
        for (j, (_, load, at)) in self.shapes.iter().filter(|s| s.0 == f).enumerate() {
            out(j, self.interval(f, *load, &at[i], i, x - self.x[i]));
        }
    }
}

/// Which side of a joint station a row is taken on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The limit from the root side (also the value of a plain row).
    Inboard,
    /// The limit from the tip side.
    Outboard,
}

/// The shape functions of q (Eqs. 9, 10, 19) for one set of coordinate counts
/// and a blade length.
#[derive(Debug, Clone, PartialEq)]
pub struct Basis {
    coords: Coordinates,
    length: f64,
    /// Cantilever modes of the v series.
    lag: Vec<Cantilever>,
    /// Cantilever modes of the w series.
    flap: Vec<Cantilever>,
    /// Wavenumbers (2l−1)π/2L of the torsion sines.
    torsion: Vec<f64>,
    /// Released quantities, sorted by field then station; each series ends
    /// with the functions of its releases.
    releases: Vec<Release>,
    /// One tip function per series ([`Basis::with_tip_functions`]).
    tip: Option<TipShapes>,
    n_v: usize,
    n_w: usize,
    n_phi: usize,
    /// Wavenumbers (2l−1)π/2L of the axial sines ([`Basis::with_axial`]).
    axial: Vec<f64>,
    /// The axial series' length (constant included).
    n_u: usize,
    /// The axial functions in the compliance coordinate, where EA varies
    /// ([`Basis::with_axial_flexibility`]); shared, as it is built once.
    axial_flex: Option<std::sync::Arc<crate::model::axial_flex::AxialFlex>>,
    /// The v and w cantilever functions weighted by the flexibility, where
    /// EI varies ([`Basis::with_bending_flexibility`]).
    bending_flex: [Option<std::sync::Arc<crate::model::bending_flex::BendingFlex>>; 2],
    /// The torsion sines weighted by the flexibility, where GJ varies
    /// ([`Basis::with_torsion_flexibility`]).
    torsion_flex: Option<std::sync::Arc<crate::model::bending_flex::BendingFlex>>,
    /// The axial series weighted by the flexibility where EA varies but
    /// does not step ([`Basis::with_axial_flexibility`]).
    axial_weighted: Option<std::sync::Arc<crate::model::bending_flex::BendingFlex>>,
}

impl Basis {
    /// Most releases (joints) one field may have.
    pub const MAX_RELEASES: usize = 8;

    /// Largest series length (rigid terms and releases included) of any
    /// field.
    pub const MAX_SERIES_LEN: usize = Coordinates::MAX_PER_SERIES + 3 + Self::MAX_RELEASES;

    /// Builds the basis.
    ///
    /// # Panics
    /// If `length` is not positive and finite, or a count exceeds
    /// [`Coordinates::MAX_PER_SERIES`] (TOML input is validated before this).
    pub fn new(coords: Coordinates, length: f64) -> Basis {
        assert!(length.is_finite() && length > 0.0, "blade length must be positive");
        let max = Coordinates::MAX_PER_SERIES;
        assert!(coords.lag <= max && coords.flap <= max && coords.torsion <= max, "at most {max} coordinates per series");
        let mk = |count: usize| -> Vec<Cantilever> {
            clamped_free_roots(count.saturating_sub(1)).into_iter().map(|z| Cantilever::new(z, length)).collect()
        };
        let torsion = (1..coords.torsion).map(|l| (2 * l - 1) as f64 * PI / (2.0 * length)).collect();
        let rt = usize::from(coords.root_translation);
        Basis {
            coords,
            length,
            lag: mk(coords.lag),
            flap: mk(coords.flap),
            torsion,
            releases: Vec::new(),
            tip: None,
            n_v: rt + coords.lag,
            n_w: rt + coords.flap,
            n_phi: coords.torsion,
            axial: Vec::new(),
            n_u: 0,
            axial_flex: None,
            bending_flex: [None, None],
            torsion_flex: None,
            axial_weighted: None,
        }
    }

    /// The same basis with an axial series of `count` functions after φ,
    /// `x/L` and `count − 1` sines `sin((2l−1)πx/2L)`, headed by `1` when the
    /// root translates (module docs, "The axial field"); `count = 0`
    /// removes it.
    pub fn with_axial(&self, count: usize) -> Basis {
        let axial: Vec<f64> = (1..count).map(|l| (2 * l - 1) as f64 * PI / (2.0 * self.length)).collect();
        let n_u = if count == 0 { 0 } else { count + usize::from(self.coords.root_translation) };
        Basis { axial, n_u, axial_flex: None, axial_weighted: None, ..self.clone() }
    }

    /// The same basis with its axial series (after [`Self::with_axial`]) in
    /// the compliance coordinate s = ∫ EA*/EA of EA given at `stations` as
    /// (x, EA) and linear between them ([`crate::model::axial_flex`]):
    /// `x/L` becomes s/L and each sine sin κ s. A constant EA leaves the
    /// basis as it is.
    pub fn with_axial_flexibility(&self, stations: &[(f64, f64)]) -> Basis {
        let (x, ea): (Vec<f64>, Vec<f64>) = stations.iter().copied().unzip();
        use crate::model::bending_flex::{wanted, BendingFlex, Family};
        let weighted = (self.n_u > 0 && wanted(&x, &ea))
            .then(|| std::sync::Arc::new(BendingFlex::new(self.length, &x, &ea, Family::Axial(self.axial.clone()))));
        let flex = crate::model::axial_flex::AxialFlex::new(self.length, x, ea, self.axial.clone()).map(std::sync::Arc::new);
        let weighted = weighted.filter(|_| flex.is_none());
        Basis { axial_flex: flex, axial_weighted: weighted, ..self.clone() }
    }

    /// The same basis with the cantilever functions of v and w weighted by
    /// the flexibility ([`crate::model::bending_flex`]): `G_n″ = F_n″ E*/E`
    /// with E = EI_vv, EI_ww given at `stations` as (x, [EI_vv, EI_ww]) and
    /// linear between them, for each field whose E varies
    /// ([`crate::model::bending_flex::wanted`]); the others keep F_n.
    pub fn with_bending_flexibility(&self, stations: &[(f64, [f64; 2])]) -> Basis {
        use crate::model::bending_flex::{wanted, BendingFlex, Family};
        let x: Vec<f64> = stations.iter().map(|s| s.0).collect();
        let flex = |j: usize, modes: &[Cantilever]| {
            let e: Vec<f64> = stations.iter().map(|s| s.1[j]).collect();
            (!modes.is_empty() && wanted(&x, &e))
                .then(|| std::sync::Arc::new(BendingFlex::new(self.length, &x, &e, Family::Bending(modes.to_vec()))))
        };
        Basis { bending_flex: [flex(0, &self.lag), flex(1, &self.flap)], ..self.clone() }
    }

    /// The same basis with its torsion sines weighted by the flexibility,
    /// `G_l′ = κ_l cos(κ_l x) GJ*/GJ(x)`, `G_l(0) = 0`, of GJ given at
    /// `stations` as (x, GJ) and linear between them, when GJ varies
    /// ([`crate::model::bending_flex`]): the torque `GJ G_l′` is smooth and
    /// vanishes at the tip.
    pub fn with_torsion_flexibility(&self, stations: &[(f64, f64)]) -> Basis {
        use crate::model::bending_flex::{wanted, BendingFlex, Family};
        let (x, gj): (Vec<f64>, Vec<f64>) = stations.iter().copied().unzip();
        let flex = (!self.torsion.is_empty() && wanted(&x, &gj))
            .then(|| std::sync::Arc::new(BendingFlex::new(self.length, &x, &gj, Family::Torsion(self.torsion.clone()))));
        Basis { torsion_flex: flex, ..self.clone() }
    }

    /// Range of q occupied by the axial series (empty without it).
    pub fn axial_range(&self) -> std::ops::Range<usize> {
        let o = self.n_v + self.n_w + self.n_phi;
        o..o + self.n_u
    }

    /// d^k u/dx^k of every axial function at `x` into `out[..n_u]`: `1`
    /// (with root translation), `x/L`, then `sin κ_l x`.
    fn axial_derivative(&self, k: usize, x: f64, out: &mut [f64]) {
        if self.n_u == 0 {
            return;
        }
        let mut i = 0;
        if self.coords.root_translation {
            out[0] = if k == 0 { 1.0 } else { 0.0 };
            i = 1;
        }
        if let Some(f) = &self.axial_flex {
            f.eval(k, x, &mut out[i..i + f.len()]);
            return;
        }
        if let Some(f) = &self.axial_weighted {
            f.eval(k, x, &mut out[i..i + f.len()]);
            return;
        }
        out[i] = match k {
            0 => x / self.length,
            1 => 1.0 / self.length,
            _ => 0.0,
        };
        for (o, &kw) in out[i + 1..].iter_mut().zip(&self.axial) {
            let (s, c) = (kw * x).sin_cos();
            *o = kw.powi(k as i32) * [s, c, -s, -c][k % 4];
        }
    }

    /// u and u′ of every axial function at `x` into `out[0..2][..n_u]`.
    pub fn eval_axial(&self, x: f64, out: &mut [[f64; Self::MAX_SERIES_LEN]; 2]) {
        if self.n_u == 0 {
            return;
        }
        if self.axial_flex.is_some() || self.axial_weighted.is_some() {
            for (k, o) in out.iter_mut().enumerate() {
                self.axial_derivative(k, x, &mut o[..self.n_u]);
            }
            return;
        }
        let mut i = 0;
        if self.coords.root_translation {
            (out[0][0], out[1][0]) = (1.0, 0.0);
            i = 1;
        }
        (out[0][i], out[1][i]) = (x / self.length, 1.0 / self.length);
        i += 1;
        for (j, &kw) in self.axial.iter().enumerate() {
            let (s, c) = (kw * x).sin_cos();
            (out[0][i + j], out[1][i + j]) = (s, kw * c);
        }
    }

    /// The same basis with `releases` appended to their series:
    /// the smooth functions keep their order within each series, and each
    /// series ends with its releases sorted by station. Releases the basis
    /// had already are replaced.
    ///
    /// # Panics
    /// If a field gets more than [`Self::MAX_RELEASES`] releases (the
    /// condition set is validated before this).
    pub fn with_releases(&self, releases: &[Release]) -> Basis {
        let mut rel: Vec<Release> = releases.to_vec();
        rel.sort_by(|a, b| a.field.cmp(&b.field).then(a.station.total_cmp(&b.station)));
        let count = |f: Field| rel.iter().filter(|r| r.field == f).count();
        for f in Field::ALL {
            assert!(count(f) <= Self::MAX_RELEASES, "at most {} releases per field", Self::MAX_RELEASES);
        }
        let smooth = |f: Field| self.len(f) - self.release_count(f);
        Basis {
            n_v: smooth(Field::V) + count(Field::V),
            n_w: smooth(Field::W) + count(Field::W),
            n_phi: smooth(Field::Phi) + count(Field::Phi),
            releases: rel,
            ..self.clone()
        }
    }

    /// The same basis with one tip function per series (module docs, "Tip
    /// functions"): `x²/L` for v and w, `x/L` for φ, placed after the
    /// cantilever functions. A basis that has them already is returned as is.
    pub fn with_tip_functions(&self, shapes: TipShapes) -> Basis {
        let n = |f: Field, len: usize| len - self.tip_count(f) + shapes.count(f);
        Basis {
            n_v: n(Field::V, self.n_v),
            n_w: n(Field::W, self.n_w),
            n_phi: n(Field::Phi, self.n_phi),
            tip: Some(shapes),
            ..self.clone()
        }
    }

    /// Number of tip functions in the series of `f`.
    pub fn tip_count(&self, f: Field) -> usize {
        self.tip.as_ref().map_or(0, |t| t.count(f))
    }

    /// Range of q occupied by the tip functions of `f` (empty without them).
    pub fn tip_range(&self, f: Field) -> std::ops::Range<usize> {
        let end = self.release_range(f).start;
        end - self.tip_count(f)..end
    }

    /// The released quantities, sorted by field then station.
    pub fn releases(&self) -> &[Release] {
        &self.releases
    }

    /// Number of release functions ending the series of `f`.
    pub fn release_count(&self, f: Field) -> usize {
        self.releases.iter().filter(|r| r.field == f).count()
    }

    /// Range of q occupied by the release functions of `f`.
    pub fn release_range(&self, f: Field) -> std::ops::Range<usize> {
        let r = self.range(f);
        r.end - self.release_count(f)..r.end
    }

    /// Index in q of the coordinate of each release, in [`Self::releases`]
    /// order.
    pub fn release_indices(&self) -> Vec<usize> {
        let mut out = Vec::with_capacity(self.releases.len());
        for f in Field::ALL {
            out.extend(self.release_range(f));
        }
        out
    }

    /// True when q index `i` is the coordinate of a release.
    pub fn is_release(&self, i: usize) -> bool {
        Field::ALL.iter().any(|&f| self.release_range(f).contains(&i))
    }

    /// N, the order of q (Eq. 10, and the axial series when there is one).
    pub fn n(&self) -> usize {
        self.n_v + self.n_w + self.n_phi + self.n_u
    }

    /// Number of shape functions of the series of `f`.
    pub fn len(&self, f: Field) -> usize {
        match f {
            Field::V => self.n_v,
            Field::W => self.n_w,
            Field::Phi => self.n_phi,
            Field::U => self.n_u,
        }
    }

    /// Index in q of the first entry of the series of `f` (Eq. 10).
    pub fn offset(&self, f: Field) -> usize {
        match f {
            Field::V => 0,
            Field::W => self.n_v,
            Field::Phi => self.n_v + self.n_w,
            Field::U => self.n_v + self.n_w + self.n_phi,
        }
    }

    /// Range of q occupied by the series of `f`.
    pub fn range(&self, f: Field) -> std::ops::Range<usize> {
        let o = self.offset(f);
        o..o + self.len(f)
    }

    /// The coordinate counts.
    pub fn coordinates(&self) -> Coordinates {
        self.coords
    }

    /// Blade length L (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Number of rigid terms (`1`, `x`) heading the series of `f`.
    pub fn rigid_count(&self, f: Field) -> usize {
        self.len(f) - self.cantilever_count(f) - self.tip_count(f) - self.release_count(f)
    }

    /// Number of cantilever (Eq. 19c–e) shape functions of `f`.
    pub fn cantilever_count(&self, f: Field) -> usize {
        match f {
            Field::V => self.lag.len(),
            Field::W => self.flap.len(),
            Field::Phi => self.torsion.len(),
            Field::U => self.axial.len(),
        }
    }

    /// Range of q occupied by the cantilever functions of `f`.
    pub fn cantilever_range(&self, f: Field) -> std::ops::Range<usize> {
        let end = self.release_range(f).start - self.tip_count(f);
        end - self.cantilever_count(f)..end
    }

    /// Index in q of the `k`-th (0-based) cantilever function of `f`.
    pub fn index_of_cantilever(&self, f: Field, k: usize) -> Option<usize> {
        (k < self.cantilever_count(f)).then(|| self.cantilever_range(f).start + k)
    }

    /// Index in q of a rigid term, if present in the series (`Linear` exists
    /// only for v and w; `Constant` for v and w only with root translation).
    pub fn index_of_rigid(&self, f: Field, t: RigidTerm) -> Option<usize> {
        let off = self.offset(f);
        let rt = self.coords.root_translation;
        match (f, t) {
            (Field::Phi, RigidTerm::Constant) => (self.n_phi >= 1).then_some(off),
            (Field::Phi, RigidTerm::Linear) => None,
            (Field::U, RigidTerm::Linear) => (self.n_u >= 1).then_some(off + usize::from(rt)),
            (_, RigidTerm::Constant) => rt.then_some(off),
            (Field::V | Field::W, RigidTerm::Linear) => {
                let count = if f == Field::V { self.coords.lag } else { self.coords.flap };
                (count >= 1).then_some(off + usize::from(rt))
            }
        }
    }

    /// β_n (1/m) of the cantilever bending functions of v or w (empty for φ,
    /// whose wavenumbers are [`Basis::torsion_wavenumbers`]).
    pub fn bending_betas(&self, f: Field) -> Vec<f64> {
        match f {
            Field::V => self.lag.iter().map(|c| c.beta).collect(),
            Field::W => self.flap.iter().map(|c| c.beta).collect(),
            Field::Phi | Field::U => Vec::new(),
        }
    }

    /// (2l−1)π/2L, l = 1..torsion−1.
    pub fn torsion_wavenumbers(&self) -> &[f64] {
        &self.torsion
    }

    /// Writes `d^k/dx^k` (k = `x_order`) of every shape function of the series
    /// `f` at `x` into `out` (`out.len() == self.len(f)`). Allocation-free.
    /// At a joint station a release function takes its inboard value (see
    /// [`Self::eval_sided`]).
    pub fn eval(&self, f: Field, x_order: usize, x: f64, out: &mut [f64]) -> Result<(), BasisError> {
        self.eval_sided(f, x_order, x, Side::Inboard, out)
    }

    /// The x-derivatives of orders 0, 1 and 2 (0 and 1 for φ) of every
    /// shape function of `f` at `x` into `out[k][..self.len(f)]`: the values
    /// of [`Self::eval`] (bit for bit), with the exponentials and the sine
    /// and cosine of each function computed once. Allocation-free.
    pub fn eval_012(&self, f: Field, x: f64, out: &mut [[f64; Self::MAX_SERIES_LEN]; 3]) {
        let n = self.len(f);
        match f {
            Field::V | Field::W => {
                let (count, modes) = if f == Field::V { (self.coords.lag, &self.lag) } else { (self.coords.flap, &self.flap) };
                let mut i = 0;
                if self.coords.root_translation {
                    (out[0][i], out[1][i], out[2][i]) = (1.0, 0.0, 0.0);
                    i += 1;
                }
                if count >= 1 {
                    (out[0][i], out[1][i], out[2][i]) = (x, 1.0, 0.0);
                    i += 1;
                }
                if let Some(flex) = &self.bending_flex[f as usize] {
                    flex.eval012(x, out, i);
                } else {
                    for (j, m) in modes.iter().enumerate() {
                        let v = m.eval012(x, self.length);
                        for (k, o) in out.iter_mut().enumerate() {
                            o[i + j] = v[k];
                        }
                    }
                }
                if let Some(t) = &self.tip {
                    let j0 = i + modes.len();
                    t.eval(f, x, |j, p| (out[0][j0 + j], out[1][j0 + j], out[2][j0 + j]) = (p[0], p[1], p[2]));
                }
            }
            Field::U => {
                for (k, o) in out.iter_mut().enumerate() {
                    self.axial_derivative(k, x, &mut o[..n]);
                }
                return;
            }
            Field::Phi => {
                if n == 0 {
                    return;
                }
                (out[0][0], out[1][0]) = (1.0, 0.0);
                if let Some(flex) = &self.torsion_flex {
                    flex.eval012(x, out, 1);
                } else {
                    for (j, &kw) in self.torsion.iter().enumerate() {
                        let (s, c) = (kw * x).sin_cos();
                        out[0][1 + j] = kw.powi(0) * s;
                        out[1][1 + j] = kw.powi(1) * c;
                    }
                }
                if let Some(t) = &self.tip {
                    let j0 = 1 + self.torsion.len();
                    t.eval(f, x, |j, p| (out[0][j0 + j], out[1][j0 + j]) = (p[0], p[1]));
                }
            }
        }
        let nr = self.release_count(f);
        let orders = if f == Field::Phi { 2 } else { 3 };
        for (j, r) in self.releases.iter().filter(|r| r.field == f).enumerate() {
            for (k, o) in out.iter_mut().enumerate().take(orders) {
                o[n - nr + j] = r.eval(k, x, false);
            }
        }
    }

    /// [`Self::eval`] with the release functions of a joint at exactly `x`
    /// taken on `side`.
    pub fn eval_sided(&self, f: Field, x_order: usize, x: f64, side: Side, out: &mut [f64]) -> Result<(), BasisError> {
        let max = max_order(f);
        if x_order > max {
            return Err(BasisError::OrderTooHigh { field: f, order: x_order, max });
        }
        let n = self.len(f);
        if out.len() != n {
            return Err(BasisError::LengthMismatch { expected: n, got: out.len() });
        }
        let k = x_order;
        match f {
            Field::U => {
                self.axial_derivative(k, x, out);
                return Ok(());
            }
            Field::V | Field::W => {
                let (count, modes) = if f == Field::V { (self.coords.lag, &self.lag) } else { (self.coords.flap, &self.flap) };
                let mut i = 0;
                if self.coords.root_translation {
                    out[i] = if k == 0 { 1.0 } else { 0.0 };
                    i += 1;
                }
                if count >= 1 {
                    out[i] = match k {
                        0 => x,
                        1 => 1.0,
                        _ => 0.0,
                    };
                    i += 1;
                }
                if let Some(flex) = &self.bending_flex[f as usize] {
                    flex.eval(k, x, &mut out[i..i + modes.len()]);
                } else {
                    for (o, m) in out[i..].iter_mut().zip(modes) {
                        *o = m.eval(k, x, self.length);
                    }
                }
                if let Some(t) = &self.tip {
                    let j0 = i + modes.len();
                    t.eval(f, x, |j, p| out[j0 + j] = p.get(k).copied().unwrap_or(0.0));
                }
            }
            Field::Phi => {
                if n == 0 {
                    return Ok(());
                }
                out[0] = if k == 0 { 1.0 } else { 0.0 };
                if let Some(flex) = &self.torsion_flex {
                    flex.eval(k, x, &mut out[1..1 + flex.len()]);
                }
                for (o, &kw) in out[1..].iter_mut().zip(&self.torsion).filter(|_| self.torsion_flex.is_none()) {
                    let (s, c) = (kw * x).sin_cos();
                    let p = kw.powi(k as i32);
                    *o = p * match k {
                        0 => s,
                        1 => c,
                        2 => -s,
                        _ => -c,
                    };
                }
                if let Some(t) = &self.tip {
                    let j0 = 1 + self.torsion.len();
                    t.eval(f, x, |j, p| out[j0 + j] = p.get(k).copied().unwrap_or(0.0));
                }
            }
        }
        let nr = self.release_count(f);
        if nr > 0 {
            let outboard = side == Side::Outboard;
            for (o, r) in out[n - nr..].iter_mut().zip(self.releases.iter().filter(|r| r.field == f)) {
                *o = r.eval(k, x, outboard);
            }
        }
        Ok(())
    }

    /// Full-length row over q (`row.len() == self.n()`): the `x_order`-th
    /// derivative of field `f` at `x` is `row · q` (Eq. 9). Entries outside the
    /// series of `f` are zero. Allocation-free.
    pub fn field_row(&self, f: Field, x_order: usize, x: f64, row: &mut [f64]) -> Result<(), BasisError> {
        self.field_row_sided(f, x_order, x, Side::Inboard, row)
    }

    /// [`Self::field_row`] with a joint at exactly `x` taken on `side`.
    pub fn field_row_sided(&self, f: Field, x_order: usize, x: f64, side: Side, row: &mut [f64]) -> Result<(), BasisError> {
        if row.len() != self.n() {
            return Err(BasisError::LengthMismatch { expected: self.n(), got: row.len() });
        }
        let r = self.range(f);
        // Check the order before touching `row`.
        if x_order > max_order(f) {
            return Err(BasisError::OrderTooHigh { field: f, order: x_order, max: max_order(f) });
        }
        row[..r.start].fill(0.0);
        row[r.end..].fill(0.0);
        self.eval_sided(f, x_order, x, side, &mut row[r])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_satisfy_frequency_equation() {
        for (n, z) in clamped_free_roots(30).into_iter().enumerate() {
            // cos z cosh z + 1 = 0, scaled form; |f'| ≈ 1, so the residual is
            // the rounding of z itself.
            assert!((z.cos() + 1.0 / z.cosh()).abs() < 8.0 * f64::EPSILON * z, "root {n}");
        }
    }

    #[test]
    fn order_errors() {
        let b = Basis::new(Coordinates::paper(), 2.0);
        let mut row = vec![0.0; b.n()];
        assert!(b.field_row(Field::Phi, 4, 0.3, &mut row).is_err());
        assert!(b.field_row(Field::W, 5, 0.3, &mut row).is_err());
        assert!(b.field_row(Field::W, 4, 0.3, &mut row).is_ok());
        let mut short = vec![0.0; 2];
        assert!(b.eval(Field::V, 0, 0.3, &mut short).is_err());
    }

    #[test]
    fn eval_012_is_eval_bit_for_bit() {
        let c = Coordinates { lag: 12, flap: 30, torsion: 9, root_translation: true };
        let shapes = TipShapes::new(vec![0.0, 3.0, 7.3], &[[1.0, 2.0, 3.0], [2.0, 2.5, 1.0], [4.0, 1.0, 2.0]]);
        let b = Basis::new(c, 7.3)
            .with_tip_functions(shapes)
            .with_releases(&[Release { field: Field::W, station: 2.0 }, Release { field: Field::Phi, station: 5.0 }]);
        let mut all = [[0.0; Basis::MAX_SERIES_LEN]; 3];
        for x in [0.0, 0.31, 2.0, 3.3, 5.0, 7.3] {
            for f in Field::ALL {
                b.eval_012(f, x, &mut all);
                for (k, got) in all.iter().enumerate().take(if f == Field::Phi { 2 } else { 3 }) {
                    let mut one = vec![0.0; b.len(f)];
                    b.eval(f, k, x, &mut one).unwrap();
                    assert_eq!(&got[..b.len(f)], &one[..], "{f:?} order {k} at {x}");
                }
            }
        }
    }

    #[test]
    fn indices() {
        let c = Coordinates { lag: 3, flap: 4, torsion: 2, root_translation: true };
        let b = Basis::new(c, 1.0);
        assert_eq!(b.n(), 4 + 5 + 2);
        assert_eq!(b.index_of_rigid(Field::V, RigidTerm::Constant), Some(0));
        assert_eq!(b.index_of_rigid(Field::W, RigidTerm::Linear), Some(5));
        assert_eq!(b.index_of_rigid(Field::Phi, RigidTerm::Constant), Some(9));
        assert_eq!(b.index_of_rigid(Field::Phi, RigidTerm::Linear), None);
        assert_eq!(b.cantilever_range(Field::W), 6..9);
        assert_eq!(b.index_of_cantilever(Field::Phi, 0), Some(10));
        // Tip functions sit after the cantilever functions, before releases.
        let uniform = TipShapes::new(vec![0.0, 1.0], &[[1.0; 3], [1.0; 3]]);
        let t = b.with_tip_functions(uniform).with_releases(&[Release { field: Field::W, station: 0.5 }]);
        assert_eq!(t.n(), 6 + 8 + 3);
        assert_eq!(t.cantilever_range(Field::W), 8..11);
        assert_eq!(t.tip_range(Field::W), 11..13);
        assert_eq!(t.release_range(Field::W), 13..14);
        assert_eq!(t.tip_range(Field::Phi), 16..17);
        assert_eq!(t.rigid_count(Field::W), 2);
        // On a uniform blade (L = 1) the tip functions are x², the static
        // shape x²(3 − x)/3 of a tip force, and x.
        let mut row = vec![0.0; t.n()];
        for x in [0.0, 0.3, 1.0] {
            for (k, m, f) in [(0, x * x, x * x * (3.0 - x) / 3.0), (1, 2.0 * x, 2.0 * x - x * x), (2, 2.0, 2.0 - 2.0 * x), (3, 0.0, -2.0)] {
                t.field_row(Field::W, k, x, &mut row).unwrap();
                assert!((row[11] - m).abs() < 1e-15 && (row[12] - f).abs() < 1e-15, "{k} {x}: {} {}", row[11], row[12]);
            }
            t.field_row(Field::Phi, 0, x, &mut row).unwrap();
            assert!((row[16] - x).abs() < 1e-15);
        }
    }

    #[test]
    fn tip_shapes_integrate_their_leading_derivative() {
        // Stiffness linear between stations (one interval nearly 20× softer
        // at its end, as the NREL 5MW tip); P', P the integrals of P'',
        // checked by Gauss–Legendre on [0, x], and P'' E(x) (φ: P' GJ) the
        // tip load's moment: constant for a tip moment, ∝ (L − x) for a
        // tip force.
        let st = [[1.0, 3.0, 2.0], [2.0, 1.0, 1.0], [5.0, 4.0, 3.0], [0.25, 0.2, 1.5]];
        let xs = [0.0, 1.0, 2.5, 4.0];
        let s = TipShapes::new(xs.to_vec(), &st);
        let (gx, gw) = crate::model::quadrature::gauss_legendre(60);
        let all = |f: Field, x: f64| {
            let mut v = Vec::new();
            s.eval(f, x, |_, p| v.push(p));
            v
        };
        let stiff = |f: Field, x: f64| {
            let i = if x < 1.0 {
                0
            } else if x < 2.5 {
                1
            } else {
                2
            };
            let t = (x - xs[i]) / (xs[i + 1] - xs[i]);
            st[i][f as usize] * (1.0 - t) + st[i + 1][f as usize] * t
        };
        for f in Field::ALL {
            let lead = if f == Field::Phi { 1 } else { 2 };
            for x in [0.4, 1.0, 1.7, 3.2, 3.9, 4.0] {
                for (j, p) in all(f, x).into_iter().enumerate() {
                    let moment = p[lead] * stiff(f, x) * if j == 1 { 1.0 / (4.0 - x) } else { 1.0 };
                    let e_tip = st[3][f as usize];
                    let want = if lead == 2 { 2.0 * e_tip / 4.0 / if j == 1 { 4.0 } else { 1.0 } } else { e_tip / 4.0 };
                    if j == 0 || x < 4.0 {
                        assert!((moment - want).abs() < 1e-13, "{f:?} {j} load at {x}: {moment} vs {want}");
                    }
                    for order in (0..lead).rev() {
                        let mut bp: Vec<f64> = [0.0, 1.0, 2.5].into_iter().filter(|&b| b < x).collect();
                        bp.push(x);
                        let mut sum = 0.0;
                        for w in bp.windows(2) {
                            let h = 0.5 * (w[1] - w[0]);
                            sum += gx.iter().zip(&gw).map(|(&t, &wt)| h * wt * all(f, w[0] + h * (t + 1.0))[j][order + 1]).sum::<f64>();
                        }
                        assert!((p[order] - sum).abs() < 1e-12, "{f:?} {j} order {order} at {x}: {} vs {sum}", p[order]);
                    }
                }
            }
        }
        // Near-uniform intervals take the series: the same values.
        for r in [-1e-2 + 1e-12, 1e-2 - 1e-12] {
            let (a, b) = (kernels(r), kernels(r * (1.0 + 1e-9)));
            for k in 0..4 {
                assert!((a[k] - b[k]).abs() < 1e-9, "{k}");
            }
        }
    }
}
