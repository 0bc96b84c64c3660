//! Independent finite-element model of the rotating blade (the role of the
//! paper's transfer-matrix reference model).
//!
//! Nothing here uses the generalized-coordinate / Lagrange-multiplier method
//! (`basis`, `structural`, `recovery`, the grammar): root conditions are built
//! in kinematically, by dropping or linking degrees of freedom.
//!
//! # Model
//!
//! Linear free vibration about the undeformed rotating state of a straight,
//! untwisted blade whose centre of mass lies on the elastic axis (paper Sec.
//! IV.A). With `x ∈ [0, L]` from the blade root, hub radius `e`, rotor speed
//! `Ω`, mass per length `m`, `I_c = MI_yy` (chordwise), `I_f = MI_zz`
//! (flapwise), the energies are
//!
//! ```text
//! flap    T = ½∫ m ẇ²                 V = ½∫ EI_flap w''² + ½∫ T(x) w'²
//! lag     T = ½∫ m v̇²                 V = ½∫ EI_lag v''² + ½∫ T(x) v'² − ½∫ m Ω² v²
//! torsion T = ½∫ (I_c + I_f) φ̇²       V = ½∫ GJ φ'² + ½∫ Ω² (I_c − I_f) φ²
//! T(x) = Ω² ∫_x^L m(ξ) (e + ξ) dξ     (centrifugal tension)
//! ```
//!
//! A tip mass `M` ([`FeOptions::tip_mass`]) adds `½ M (v̇(L)² + ẇ(L)²)` to T,
//! `Ω² M (e + L)` to the tension `T(x)` at every x (its centrifugal force,
//! carried by the whole span) and `−½ M Ω² v(L)²` to V (the in-plane
//! softening, as the distributed `−½∫ m Ω² v²`). The blade's own tip body
//! ([`auxblade::model::blade::TipMass`], with offsets and rotary inertias)
//! pulls with `Ω² M R_t` and adds its mass and stiffness over the tip node's
//! `(v, v', w, w', φ)` ([`auxblade::model::blade::TipMass::matrices`]): the
//! slopes and the twist are nodal DOFs here, so the tip moment and torque it
//! needs are in the mesh.
//!
//! A precone β ([`Blade::precone`]) takes the tension as
//! `Ω² ∫ m (e + ξ cos β) cos β dξ`, adds `−½∫ m Ω² sin²β w²` (and the tip
//! mass's share) and scales the propeller term by cos²β.
//!
//! A twisted section with a cg offset adds the same energies as the modal
//! model ([`auxblade::model::structural`]; docs/blade.md): the rotated bending
//! stiffness with its v''–w'' coupling, `∫ m e_g (−s v̇ + c ẇ) φ̇` to T and
//! `Ω² ∫ m e_g (s (v − r v') + c r w') φ` to V, `cos 2θ_i` on the
//! propeller term, and for a tension centre off the shear centre
//! `−∫ T ẽ_t φ (c w'' − s v'')` to V; all families are then solved as one
//! block.
//!
//! plus root springs `½ k θ²` and root dampers (Rayleigh function `½ c θ̇²`)
//! on the root slopes / root pitch.
//!
//! # Joints (double nodes)
//!
//! A joint ([`FeJoint`], [`FeOptions::joints`]) at station `a` puts a node
//! at `a` and gives the element outboard of it its own copy of the released
//! DOF: its own slope `w'(a⁺)` (flap hinge) or `v'(a⁺)` (lag hinge), or its
//! own twist `φ(a⁺)` (pitch joint). The displacement stays shared. A joint
//! spring and damper act on the jump, `½ k (θ⁺ − θ⁻)²` and `½ c (θ̇⁺ − θ̇⁻)²`.
//! The mesh is uniform between the joints (element counts proportional to
//! the segment lengths).
//!
//! # Discretization
//!
//! `n` equal elements. Flap `w` and lag `v` use Hermite cubic elements (nodal
//! DOFs `w, w'` resp. `v, v'`); torsion uses quadratic Lagrange elements
//! (nodal `φ` plus one mid-element node), so torsion frequencies converge as
//! `O(h⁴)`, like the bending ones. Element integrals use 5-point
//! Gauss–Legendre quadrature on `blade.props_at(x)`, split at the blade's
//! tabulation stations (`Blade::breakpoints`) so piecewise-linear tabulated
//! properties are integrated exactly. `T(x)` is integrated with the same rule.
//!
//! # Root conditions (kinematic, never by multipliers)
//!
//! `v(0) = w(0) = 0` always. Per family a [`RootSlope`] acts on the root slope
//! `v'(0)` (lag), `w'(0)` (flap) or the root pitch `φ(0)` (torsion):
//! `Clamped` removes the DOF; `Hinge { k, c }` keeps it with `k` added to the
//! stiffness diagonal and `c` to the damping diagonal. A δ3 hinge at zero
//! offset ([`FeRoot::delta3`] = `Some(δ3)`, radians) links the root flap slope
//! and the root pitch, `w'(0) sin δ3 = φ(0) cos δ3` (paper Eq. 21b,
//! `φ = w' tan δ3`), by master–slave elimination:
//! `(w'(0), φ(0)) = t (cos δ3, sin δ3)` with one master DOF `t`; exact at
//! `δ3 = 90°` (`w'(0) = 0`, `φ(0) = t` free). With a δ3 hinge the `flap` and
//! `torsion` options are ignored; the `lag` option still applies (the paper's
//! Eq. 21a case is `lag: Clamped`, see [`FeRoot::delta3_hinge`]). The moment
//! condition Eq. (21c) is the natural boundary condition of this energy and is
//! satisfied weakly.
//!
//! # Solution
//!
//! Families that are not coupled (lag always; flap and torsion unless a δ3
//! hinge couples them) are solved as separate blocks.
//!
//! * Undamped block: `K x = ω² M x`, solved by shift-invert with a Cholesky
//!   factor of `K + σM = LLᵀ` and a symmetric eigen solve of `L⁻¹ M L⁻ᵀ`
//!   (eigenvalues `ν = 1/(ω² + σ)`); this keeps the lowest eigenvalues accurate
//!   to near machine precision even though `ω²_max/ω²_1 ~ 10¹¹`. Each kept
//!   undamped eigenvalue is then refined by the Rayleigh quotient of its
//!   eigenvector with the energies integrated point-wise (`∫EI w''²` from the
//!   interpolated `w''`), which removes the `(L/h)⁴` round-off of `xᵀKx`.
//!   `ω² < 0`
//!   (divergence) is reported as the real root `s = +sqrt(−ω²)` with
//!   `unstable = true`.
//! * Damped block (some `c > 0`): with the M-orthonormal undamped modes `Φ`,
//!   `x = Φη`, `η̈ + D η̇ + Λ η = 0`, `D = Φᵀ C Φ`, and the balanced first-order
//!   state `(W η, η̇)`, `W = |Λ|^{1/2}`: `ẏ = [[0, W], [−sgn(Λ) W, −D]] y`,
//!   solved by a dense real eigen decomposition. Eigenvalues with `Im s > 0`
//!   are oscillatory modes ([`FeSolution::modes`]); real eigenvalues are
//!   overdamped/relaxation roots ([`FeSolution::real_modes`]); `Im s < 0` are
//!   the conjugates and dropped.
//!
//! # Moments (sign convention)
//!
//! Right-hand resultant moments on the outboard-facing cross section:
//! `M_η = −EI_flap w''`, `M_ζ = EI_lag v''`, `M_x = GJ φ'`, evaluated
//! element-wise from the Hermite (resp. quadratic) interpolant.

use auxblade::model::blade::{Blade, SectionProps, Sections, TipMass};
use faer::linalg::solvers::Solve;
use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
use faer::{c64, Mat, Par, Side};
use thiserror::Error;

/// Root condition of one family: lag slope `v'(0)`, flap slope `w'(0)` or
/// root pitch `φ(0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RootSlope {
    /// The root DOF is fixed.
    Clamped,
    /// The root DOF is free, restrained by a spring `k` (N m/rad) and a viscous
    /// damper `c` (N m s/rad); both ≥ 0.
    Hinge { k: f64, c: f64 },
}

/// Root conditions of the FE model (root translations are always zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeRoot {
    pub lag: RootSlope,
    pub flap: RootSlope,
    pub torsion: RootSlope,
    /// δ3 hinge angle (radians) at zero offset. When set, `flap` and `torsion`
    /// are ignored and `(w'(0), φ(0)) = t (cos δ3, sin δ3)`.
    pub delta3: Option<f64>,
}

impl FeRoot {
    /// Hingeless (cantilevered) blade.
    pub fn clamped() -> Self {
        FeRoot { lag: RootSlope::Clamped, flap: RootSlope::Clamped, torsion: RootSlope::Clamped, delta3: None }
    }

    /// Fully articulated root with the given hinges and no δ3 coupling.
    pub fn new(lag: RootSlope, flap: RootSlope, torsion: RootSlope) -> Self {
        FeRoot { lag, flap, torsion, delta3: None }
    }

    /// The paper's Sec. IV.B root: `v = w = v' = 0`, δ3 hinge (radians).
    pub fn delta3_hinge(delta3: f64) -> Self {
        FeRoot { delta3: Some(delta3), ..FeRoot::clamped() }
    }
}

/// Errors of the FE reference model.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FeError {
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidInput { name: &'static str, value: f64, reason: &'static str },
    #[error("invalid section property {field} = {value} at x = {x}")]
    InvalidSection { x: f64, field: &'static str, value: f64 },
    #[error("tabulated sections: {0}")]
    InvalidTable(&'static str),
    #[error("element count {elements} outside [{min}, {max}]")]
    ElementCount { elements: usize, min: usize, max: usize },
    #[error("Cholesky factorization of K + sigma M failed (system unbounded below?)")]
    Factorization,
    #[error("eigen solver did not converge")]
    Eigen,
    #[error("numerical breakdown: {0}")]
    Breakdown(&'static str),
}

/// Displacement family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Family {
    Lag = 0,
    Flap = 1,
    Torsion = 2,
}

/// A joint of the FE model: a released DOF at a node (module docs, "Joints").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeJoint {
    /// Lag (v' released), Flap (w' released) or Torsion (φ released).
    pub family: Family,
    /// Station (m), strictly inside the blade.
    pub x: f64,
    /// Spring on the jump (N m/rad), ≥ 0.
    pub k: f64,
    /// Damper on the jump (N m s/rad), ≥ 0.
    pub c: f64,
}

/// Options of [`fe_modes_with`].
#[derive(Debug, Clone, PartialEq)]
pub struct FeOptions {
    /// Number of elements (1..=[`MAX_ELEMENTS`]); 100–200 recommended.
    pub elements: usize,
    /// Keep at most this many oscillatory modes (the lowest).
    pub max_modes: usize,
    /// A point mass M (kg) at the tip, x = L: nodal mass in v and w, the
    /// centrifugal tension Ω² M (e + L) it adds along the whole span, and
    /// its in-plane softening −Ω² M v(L)² (see the module docs).
    pub tip_mass: f64,
    /// Joints with released DOFs (module docs, "Joints").
    pub joints: Vec<FeJoint>,
}

/// Largest accepted element count (dense matrices).
pub const MAX_ELEMENTS: usize = 1000;

impl FeOptions {
    pub fn new(elements: usize) -> Self {
        FeOptions { elements, max_modes: 40, tip_mass: 0.0, joints: Vec::new() }
    }
}

/// Mode shape at the nodes (complex; real for undamped modes). Normalized to
/// unit generalized mass `x^H M x = 1` with the largest nodal displacement of
/// the dominant family real and positive.
#[derive(Debug, Clone, PartialEq)]
pub struct FeShape {
    /// Node positions `x_i = i L / n`, `i = 0..=n`.
    pub nodes: Vec<f64>,
    pub v: Vec<c64>,
    pub v_x: Vec<c64>,
    pub w: Vec<c64>,
    pub w_x: Vec<c64>,
    /// `φ` at the nodes.
    pub phi: Vec<c64>,
    /// `φ` at the element midpoints (interior node of the quadratic element).
    pub phi_mid: Vec<c64>,
    /// At each joint node, the released DOF of the element outboard of it:
    /// (family, node index, value of `v'`, `w'` or `φ` on the tip side).
    pub released: Vec<(Family, usize, c64)>,
}

/// One eigenmode.
#[derive(Debug, Clone, PartialEq)]
pub struct FeMode {
    /// Eigenvalue `s = (Re, Im)`; motion `∝ e^{st}`.
    pub s: (f64, f64),
    /// `|Im s|` (= undamped ω); 0 for real roots.
    pub omega: f64,
    /// `Re s > 0`.
    pub unstable: bool,
    /// Kinetic-energy fractions `[lag, flap, torsion]` (sum 1).
    pub fractions: [f64; 3],
    pub shape: FeShape,
}

impl FeMode {
    /// Family with the largest kinetic-energy fraction.
    pub fn dominant(&self) -> Family {
        let f = self.fractions;
        if f[0] >= f[1] && f[0] >= f[2] {
            Family::Lag
        } else if f[1] >= f[2] {
            Family::Flap
        } else {
            Family::Torsion
        }
    }

    /// `s` as a complex number.
    pub fn s_c64(&self) -> c64 {
        c64::new(self.s.0, self.s.1)
    }
}

/// Result of [`fe_modes`].
#[derive(Debug, Clone, PartialEq)]
pub struct FeSolution {
    /// The blade as solved (rotor speed included).
    pub blade: Blade,
    pub root: FeRoot,
    pub elements: usize,
    /// Oscillatory (and undamped) modes sorted by `omega`, at most
    /// `max_modes`.
    pub modes: Vec<FeMode>,
    /// Real eigenvalues of damped blocks (overdamped roots), sorted by `|s|`.
    pub real_modes: Vec<FeMode>,
}

impl FeSolution {
    /// Modes whose dominant family is `family`, in frequency order.
    pub fn family_modes(&self, family: Family) -> Vec<&FeMode> {
        self.modes.iter().filter(|m| m.dominant() == family).collect()
    }

    /// Flap bending moment `M_η(x) = −EI_flap(x) w''(x)` of a mode; on a
    /// twisted section `−(EI_vw v'' + EI_ww w'')`.
    pub fn flap_moment(&self, mode: &FeMode, x: f64) -> c64 {
        let (_, ww, vw) = self.blade.props_at(x).bending_stiffness();
        -(mode.shape.w_xx(x) * ww + mode.shape.v_xx(x) * vw)
    }

    /// Lag bending moment `M_ζ(x) = EI_lag(x) v''(x)`; on a twisted
    /// section `EI_vv v'' + EI_vw w''`.
    pub fn lag_moment(&self, mode: &FeMode, x: f64) -> c64 {
        let (vv, _, vw) = self.blade.props_at(x).bending_stiffness();
        mode.shape.v_xx(x) * vv + mode.shape.w_xx(x) * vw
    }

    /// Torsion moment `M_x(x) = GJ(x) φ'(x)`.
    pub fn torsion_moment(&self, mode: &FeMode, x: f64) -> c64 {
        mode.shape.phi_x(x) * self.blade.props_at(x).torsion_stiffness
    }

    /// `M_η` sampled at `samples_per_element` interior points of every
    /// element, `ξ = (j + ½)/samples`; returns `(x, M_η)` pairs.
    pub fn flap_moment_distribution(&self, mode: &FeMode, samples_per_element: usize) -> Vec<(f64, c64)> {
        let s = samples_per_element.max(1);
        let nodes = &mode.shape.nodes;
        let mut out = Vec::with_capacity(s * nodes.len());
        for e in 0..nodes.len().saturating_sub(1) {
            let (a, b) = (nodes[e], nodes[e + 1]);
            for j in 0..s {
                let x = a + (b - a) * (j as f64 + 0.5) / s as f64;
                out.push((x, self.flap_moment(mode, x)));
            }
        }
        out
    }
}

impl FeShape {
    /// Element index, local coordinate `ξ ∈ [0,1]` and length for `x`
    /// (clamped to the blade).
    /// Element index, local coordinate `ξ ∈ [0,1]` and length for `x`
    /// (clamped to the blade); at a node, the element outboard of it.
    fn locate(&self, x: f64) -> (usize, f64, f64) {
        let n = self.nodes.len() - 1;
        let l = self.nodes[n];
        let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, l) };
        let e = self.nodes[1..].partition_point(|&b| b <= x).min(n - 1);
        let h = self.nodes[e + 1] - self.nodes[e];
        let xi = ((x - self.nodes[e]) / h).clamp(0.0, 1.0);
        (e, xi, h)
    }

    /// The value of the released DOF of `family` on the tip side of node
    /// `node`, if a joint is there.
    fn released_at(&self, family: Family, node: usize) -> Option<c64> {
        self.released.iter().find(|r| r.0 == family && r.1 == node).map(|r| r.2)
    }

    fn hermite(&self, family: Family, x: f64, d: usize) -> c64 {
        let (vals, slopes) = if family == Family::Lag { (&self.v, &self.v_x) } else { (&self.w, &self.w_x) };
        let (e, xi, h) = self.locate(x);
        let n = hermite_basis(xi, h, d);
        let scale = h.powi(-(d as i32));
        let left = self.released_at(family, e).unwrap_or(slopes[e]);
        (vals[e] * n[0] + left * n[1] + vals[e + 1] * n[2] + slopes[e + 1] * n[3]) * scale
    }

    /// `w(x)`.
    pub fn w_at(&self, x: f64) -> c64 {
        self.hermite(Family::Flap, x, 0)
    }
    /// `w'(x)`; at a flap hinge, the tip side.
    pub fn w_x_at(&self, x: f64) -> c64 {
        self.hermite(Family::Flap, x, 1)
    }
    /// `w''(x)` (element-wise second derivative of the Hermite cubic).
    pub fn w_xx(&self, x: f64) -> c64 {
        self.hermite(Family::Flap, x, 2)
    }
    /// `v(x)`.
    pub fn v_at(&self, x: f64) -> c64 {
        self.hermite(Family::Lag, x, 0)
    }
    /// `v''(x)`.
    pub fn v_xx(&self, x: f64) -> c64 {
        self.hermite(Family::Lag, x, 2)
    }
    fn phi_nodes(&self, e: usize) -> (c64, c64, c64) {
        (self.released_at(Family::Torsion, e).unwrap_or(self.phi[e]), self.phi_mid[e], self.phi[e + 1])
    }
    /// `φ(x)` (quadratic interpolant); at a pitch joint, the tip side.
    pub fn phi_at(&self, x: f64) -> c64 {
        let (e, xi, _) = self.locate(x);
        let n = quad_basis(xi);
        let (a, m, b) = self.phi_nodes(e);
        a * n[0] + m * n[1] + b * n[2]
    }
    /// `φ'(x)`.
    pub fn phi_x(&self, x: f64) -> c64 {
        let (e, xi, h) = self.locate(x);
        let d = quad_basis_d(xi);
        let (a, m, b) = self.phi_nodes(e);
        (a * d[0] + m * d[1] + b * d[2]) * (1.0 / h)
    }
}

/// Hermite cubic shape functions on `ξ ∈ [0,1]` (element length `h`) and
/// their `d`-th ξ-derivative (d = 0, 1, 2); order `(w_a, w'_a, w_b, w'_b)`.
/// Physical derivatives are these divided by `h^d`.
fn hermite_basis(xi: f64, h: f64, d: usize) -> [f64; 4] {
    let (x, x2, x3) = (xi, xi * xi, xi * xi * xi);
    match d {
        0 => [1.0 - 3.0 * x2 + 2.0 * x3, h * (x - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, h * (-x2 + x3)],
        1 => [-6.0 * x + 6.0 * x2, h * (1.0 - 4.0 * x + 3.0 * x2), 6.0 * x - 6.0 * x2, h * (-2.0 * x + 3.0 * x2)],
        _ => [-6.0 + 12.0 * x, h * (-4.0 + 6.0 * x), 6.0 - 12.0 * x, h * (-2.0 + 6.0 * x)],
    }
}

/// Quadratic Lagrange shape functions, nodes `ξ = 0, ½, 1`.
fn quad_basis(xi: f64) -> [f64; 3] {
    [(2.0 * xi - 1.0) * (xi - 1.0), 4.0 * xi * (1.0 - xi), xi * (2.0 * xi - 1.0)]
}

/// ξ-derivatives of [`quad_basis`].
fn quad_basis_d(xi: f64) -> [f64; 3] {
    [4.0 * xi - 3.0, 4.0 - 8.0 * xi, 4.0 * xi - 1.0]
}

const GAUSS_X: [f64; 5] = [-0.906_179_845_938_664, -0.538_469_310_105_683_1, 0.0, 0.538_469_310_105_683_1, 0.906_179_845_938_664];
const GAUSS_W: [f64; 5] =
    [0.236_926_885_056_189_1, 0.478_628_670_499_366_5, 0.568_888_888_888_888_9, 0.478_628_670_499_366_5, 0.236_926_885_056_189_1];

/// Gauss points `(x, weight)` on `[a, b]`, split at interior breakpoints.
fn quadrature(a: f64, b: f64, breaks: &[f64]) -> Vec<(f64, f64)> {
    let mut cuts = vec![a];
    cuts.extend(breaks.iter().copied().filter(|&p| p > a && p < b));
    cuts.push(b);
    let mut pts = Vec::with_capacity(5 * (cuts.len() - 1));
    for w in cuts.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        for (gx, gw) in GAUSS_X.iter().zip(GAUSS_W.iter()) {
            pts.push((mid + half * gx, half * gw));
        }
    }
    pts
}

fn check_props(x: f64, p: &SectionProps) -> Result<(), FeError> {
    let positive = [
        ("flap_stiffness", p.flap_stiffness),
        ("lag_stiffness", p.lag_stiffness),
        ("torsion_stiffness", p.torsion_stiffness),
        ("mass", p.mass),
    ];
    for (field, value) in positive {
        if !(value.is_finite() && value > 0.0) {
            return Err(FeError::InvalidSection { x, field, value });
        }
    }
    for (field, value) in [("chordwise_inertia", p.chordwise_inertia), ("flapwise_inertia", p.flapwise_inertia)] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(FeError::InvalidSection { x, field, value });
        }
    }
    let ip = p.chordwise_inertia + p.flapwise_inertia;
    if ip <= 0.0 {
        return Err(FeError::InvalidSection { x, field: "chordwise_inertia + flapwise_inertia", value: ip });
    }
    Ok(())
}

fn check_slope(name: &'static str, r: &RootSlope) -> Result<(), FeError> {
    if let RootSlope::Hinge { k, c } = *r {
        for (value, what) in [(k, "k"), (c, "c")] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(FeError::InvalidInput {
                    name,
                    value,
                    reason: if what == "k" { "hinge spring k must be finite and >= 0" } else { "hinge damper c must be finite and >= 0" },
                });
            }
        }
    }
    Ok(())
}

fn validate(blade: &Blade, root: &FeRoot, elements: usize) -> Result<(), FeError> {
    if !(1..=MAX_ELEMENTS).contains(&elements) {
        return Err(FeError::ElementCount { elements, min: 1, max: MAX_ELEMENTS });
    }
    let finite_nonneg = |name, value: f64| {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(FeError::InvalidInput { name, value, reason: "must be finite and >= 0" })
        }
    };
    if !(blade.length.is_finite() && blade.length > 0.0) {
        return Err(FeError::InvalidInput { name: "length", value: blade.length, reason: "must be finite and > 0" });
    }
    finite_nonneg("rotor_speed_rpm", blade.rotor_speed_rpm)?;
    finite_nonneg("hub_radius", blade.hub_radius)?;
    match &blade.sections {
        Sections::Uniform(p) => check_props(0.0, p)?,
        Sections::Tabulated(st) => {
            if st.is_empty() {
                return Err(FeError::InvalidTable("no stations"));
            }
            for s in st {
                if !s.x.is_finite() {
                    return Err(FeError::InvalidTable("non-finite station position"));
                }
                check_props(s.x, &s.props)?;
            }
            if st.windows(2).any(|w| w[1].x < w[0].x) {
                return Err(FeError::InvalidTable("stations not increasing"));
            }
        }
    }
    check_slope("lag", &root.lag)?;
    check_slope("flap", &root.flap)?;
    check_slope("torsion", &root.torsion)?;
    if let Some(d) = root.delta3 {
        if !d.is_finite() {
            return Err(FeError::InvalidInput { name: "delta3", value: d, reason: "must be finite (radians)" });
        }
    }
    Ok(())
}

/// Full (unconstrained) family matrices.
struct FamilyMatrices {
    m: Mat<f64>,
    k: Mat<f64>,
}

/// Couplings between families on a twisted section with a cg offset (zero
/// otherwise): `k_vw` (bending DOFs × bending DOFs), and mass and stiffness
/// of v–φ and w–φ (bending DOFs × torsion DOFs).
struct Cross {
    k_vw: Mat<f64>,
    /// v–w mass (a tip body with both offsets).
    m_vw: Mat<f64>,
    m_vp: Mat<f64>,
    k_vp: Mat<f64>,
    m_wp: Mat<f64>,
    k_wp: Mat<f64>,
}

impl Cross {
    /// Entry `(fa, ia), (fb, ib)` of the coupled mass or stiffness between
    /// two different families.
    fn get(&self, fa: Family, ia: usize, fb: Family, ib: usize, stiffness: bool) -> f64 {
        use Family::*;
        let pick = |k: &Mat<f64>, m: &Mat<f64>, i: usize, j: usize| if stiffness { k[(i, j)] } else { m[(i, j)] };
        match (fa, fb) {
            (Lag, Flap) => pick(&self.k_vw, &self.m_vw, ia, ib),
            (Flap, Lag) => pick(&self.k_vw, &self.m_vw, ib, ia),
            (Lag, Torsion) => pick(&self.k_vp, &self.m_vp, ia, ib),
            (Torsion, Lag) => pick(&self.k_vp, &self.m_vp, ib, ia),
            (Flap, Torsion) => pick(&self.k_wp, &self.m_wp, ia, ib),
            (Torsion, Flap) => pick(&self.k_wp, &self.m_wp, ib, ia),
            _ => 0.0,
        }
    }
}

/// One quadrature point of an element with the data evaluated there.
struct QPoint {
    /// Local coordinate `ξ ∈ [0, 1]`.
    xi: f64,
    /// Weight (physical length).
    w: f64,
    props: SectionProps,
    /// Centrifugal tension `T(x)`.
    tension: f64,
    /// Radius from the shaft, `e + x`.
    r: f64,
}

/// A tip body's mass and stiffness per Ω² over (v, v', w, w', φ) at the tip
/// ([`TipMass::matrices`]).
type TipMatrices = ([[f64; 5]; 5], [[f64; 5]; 5]);

/// Mesh and quadrature data shared by assembly and the energy evaluation.
struct Mesh {
    nodes: Vec<f64>,
    omega2: f64,
    /// Quadrature points per element.
    points: Vec<Vec<QPoint>>,
    /// The tip bodies at the tip node: the blade's own and a point mass of
    /// the options.
    tips: [TipMatrices; 2],
    /// sin²β of the precone β: the radial softening share of w.
    sin2: f64,
    /// Joints: (family, node, index of the extra DOF in its family).
    released: Vec<(Family, usize, usize)>,
    /// DOFs per family with the joints' extra DOFs: [lag, flap, torsion].
    sizes: [usize; 3],
}

impl Mesh {
    fn new(blade: &Blade, n: usize, tip_mass: f64, joints: &[FeJoint]) -> Result<Mesh, FeError> {
        let tips = [blade.tip_mass, TipMass { mass: tip_mass, ..TipMass::default() }];
        let l = blade.length;
        let omega2 = blade.omega().powi(2);
        let e_hub = blade.hub_radius;
        let cb = blade.precone.cos();
        let breaks: Vec<f64> = match &blade.sections {
            Sections::Uniform(_) => Vec::new(),
            Sections::Tabulated(_) => blade.breakpoints(),
        };
        // Uniform between the joints, with a node at each joint.
        let mut cuts: Vec<f64> = joints.iter().map(|j| j.x).collect();
        cuts.push(0.0);
        cuts.push(l);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut nodes = vec![0.0];
        for w in cuts.windows(2) {
            let k = ((n as f64 * (w[1] - w[0]) / l).round() as usize).max(1);
            nodes.extend((1..=k).map(|i| if i == k { w[1] } else { w[0] + i as f64 * (w[1] - w[0]) / k as f64 }));
        }
        let n = nodes.len() - 1;
        let mut sizes = [2 * (n + 1), 2 * (n + 1), 2 * n + 1];
        let mut released = Vec::new();
        for j in joints {
            let node = nodes.iter().position(|&x| x == j.x).expect("a node at every joint");
            released.push((j.family, node, sizes[j.family as usize]));
            sizes[j.family as usize] += 1;
        }
        // ∫_a^b m(ξ)(e + ξ) dξ.
        let cf = |a: f64, b: f64| -> f64 {
            quadrature(a, b, &breaks).iter().map(|&(x, w)| w * blade.props_at(x).mass * (e_hub + x * cb) * cb).sum::<f64>()
        };
        // Centrifugal tension at the nodes, tip to root; a tip mass pulls on
        // the whole span.
        let mut t_node = vec![omega2 * tips.iter().filter(|t| !t.inertia_only).map(|t| t.mass * t.pull_radius(blade)).sum::<f64>(); n + 1];
        for e in (0..n).rev() {
            t_node[e] = t_node[e + 1] + omega2 * cf(nodes[e], nodes[e + 1]);
        }
        let mut points = Vec::with_capacity(n);
        for e in 0..n {
            let (a, b) = (nodes[e], nodes[e + 1]);
            let mut pts = Vec::new();
            for (x, w) in quadrature(a, b, &breaks) {
                let props = blade.props_at(x);
                check_props(x, &props)?;
                pts.push(QPoint { xi: (x - a) / (b - a), w, props, tension: t_node[e + 1] + omega2 * cf(x, b), r: e_hub + x * cb });
            }
            points.push(pts);
        }
        // BModes' tip mass (`inertia_only`) has no centrifugal terms.
        let tips = tips.map(|t| {
            let (mt, kt) = t.matrices(blade);
            (mt, if t.inertia_only { [[0.0; 5]; 5] } else { kt })
        });
        Ok(Mesh { nodes, omega2, points, tips, sin2: blade.precone.sin().powi(2), released, sizes })
    }

    /// Global DOFs of element `e` in a bending family (`v, v'` resp. `w, w'`
    /// at both nodes), the left slope replaced by a joint's extra DOF.
    fn bend_dofs(&self, fam: Family, e: usize) -> [usize; 4] {
        let mut d = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
        if let Some(r) = self.released.iter().find(|r| r.0 == fam && r.1 == e) {
            d[1] = r.2;
        }
        d
    }

    /// Global torsion DOFs of element `e` (left node, midpoint, right node),
    /// the left node replaced by a pitch joint's extra DOF.
    fn tors_dofs(&self, e: usize) -> [usize; 3] {
        let mut d = [2 * e, 2 * e + 1, 2 * e + 2];
        if let Some(r) = self.released.iter().find(|r| r.0 == Family::Torsion && r.1 == e) {
            d[0] = r.2;
        }
        d
    }

    /// The propeller-moment stiffness per Ω²: `(I_c − I_f) cos 2θ_i cos²β`.
    fn propeller(&self, p: &SectionProps) -> f64 {
        (p.chordwise_inertia - p.flapwise_inertia) * (2.0 * p.inertial_twist).cos() * (1.0 - self.sin2)
    }

    fn h(&self, e: usize) -> f64 {
        self.nodes[e + 1] - self.nodes[e]
    }

    /// Assemble lag, flap and torsion matrices with all root DOFs present.
    /// Lag/flap DOF order: `(v_0, v'_0, v_1, v'_1, …)`; torsion: node `i` at
    /// `2i`, the midpoint of element `e` at `2e + 1`.
    fn assemble(&self) -> ([FamilyMatrices; 3], Cross) {
        let n = self.points.len();
        let omega2 = self.omega2;
        let [nv, nw, nt] = self.sizes;
        let zeros = |k| FamilyMatrices { m: Mat::zeros(k, k), k: Mat::zeros(k, k) };
        let (mut lag, mut flap, mut tor) = (zeros(nv), zeros(nw), zeros(nt));
        let mut cross = Cross {
            k_vw: Mat::zeros(nv, nw),
            m_vw: Mat::zeros(nv, nw),
            m_vp: Mat::zeros(nv, nt),
            k_vp: Mat::zeros(nv, nt),
            m_wp: Mat::zeros(nw, nt),
            k_wp: Mat::zeros(nw, nt),
        };
        for (e, pts) in self.points.iter().enumerate() {
            let he = self.h(e);
            let mut mb = [[0.0; 4]; 4];
            let mut kf = [[0.0; 4]; 4];
            let mut kl = [[0.0; 4]; 4];
            let mut kvw = [[0.0; 4]; 4];
            let mut mt = [[0.0; 3]; 3];
            let mut kt = [[0.0; 3]; 3];
            let (mut mvp, mut kvp, mut mwp, mut kwp) = ([[0.0; 3]; 4], [[0.0; 3]; 4], [[0.0; 3]; 4], [[0.0; 3]; 4]);
            for q in pts {
                let (p, w) = (&q.props, q.w);
                let n0 = hermite_basis(q.xi, he, 0);
                let n1 = hermite_basis(q.xi, he, 1).map(|v| v / he);
                let n2 = hermite_basis(q.xi, he, 2).map(|v| v / (he * he));
                let ip = p.chordwise_inertia + p.flapwise_inertia;
                let dip = self.propeller(p);
                let (ei_vv, ei_ww, ei_vw) = p.bending_stiffness();
                for i in 0..4 {
                    for j in 0..4 {
                        let nn = n0[i] * n0[j];
                        let tt = q.tension * n1[i] * n1[j];
                        mb[i][j] += w * p.mass * nn;
                        kf[i][j] += w * (ei_ww * n2[i] * n2[j] + tt - omega2 * self.sin2 * p.mass * nn);
                        kl[i][j] += w * (ei_vv * n2[i] * n2[j] + tt - omega2 * p.mass * nn);
                        kvw[i][j] += w * ei_vw * n2[i] * n2[j];
                    }
                }
                let q0 = quad_basis(q.xi);
                let q1 = quad_basis_d(q.xi).map(|v| v / he);
                for i in 0..3 {
                    for j in 0..3 {
                        mt[i][j] += w * ip * q0[i] * q0[j];
                        kt[i][j] += w * (p.torsion_stiffness * q1[i] * q1[j] + omega2 * dip * q0[i] * q0[j]);
                    }
                }
                // cg offset along the chord at θ_s: T ⊃ m e_g (−s v̇ + c ẇ) φ̇,
                // V ⊃ Ω² m e_g (s (v − r v') + c r w') φ.
                let meg = p.mass * p.cg_offset;
                // The tension off the shear centre: V ⊃ −T ẽ_t φ (c w'' − s v'').
                let tet = q.tension * (p.tension_centre_offset - p.shear_centre_offset);
                if meg != 0.0 || tet != 0.0 {
                    let (s_t, c_t) = p.structural_twist.sin_cos();
                    for i in 0..4 {
                        for j in 0..3 {
                            mvp[i][j] -= w * meg * s_t * n0[i] * q0[j];
                            mwp[i][j] += w * meg * c_t * n0[i] * q0[j];
                            kvp[i][j] += w * (omega2 * meg * s_t * (n0[i] - q.r * n1[i]) + tet * s_t * n2[i]) * q0[j];
                            kwp[i][j] += w * (omega2 * meg * c_t * q.r * n1[i] - tet * c_t * n2[i]) * q0[j];
                        }
                    }
                }
            }
            let (dv, dw, dt) = (self.bend_dofs(Family::Lag, e), self.bend_dofs(Family::Flap, e), self.tors_dofs(e));
            for i in 0..4 {
                for j in 0..4 {
                    lag.m[(dv[i], dv[j])] += mb[i][j];
                    flap.m[(dw[i], dw[j])] += mb[i][j];
                    flap.k[(dw[i], dw[j])] += kf[i][j];
                    lag.k[(dv[i], dv[j])] += kl[i][j];
                    cross.k_vw[(dv[i], dw[j])] += kvw[i][j];
                }
                for j in 0..3 {
                    cross.m_vp[(dv[i], dt[j])] += mvp[i][j];
                    cross.k_vp[(dv[i], dt[j])] += kvp[i][j];
                    cross.m_wp[(dw[i], dt[j])] += mwp[i][j];
                    cross.k_wp[(dw[i], dt[j])] += kwp[i][j];
                }
            }
            for i in 0..3 {
                for j in 0..3 {
                    tor.m[(dt[i], dt[j])] += mt[i][j];
                    tor.k[(dt[i], dt[j])] += kt[i][j];
                }
            }
        }
        // The tip bodies on (v, v', w, w', φ) at the tip: DOFs 2n, 2n + 1 of
        // lag and flap, 2n of torsion.
        let tip = 2 * n;
        let at = [(Family::Lag, tip), (Family::Lag, tip + 1), (Family::Flap, tip), (Family::Flap, tip + 1), (Family::Torsion, tip)];
        let mut fams = [lag, flap, tor];
        for (mt, kt) in &self.tips {
            for (a, &(fa, ia)) in at.iter().enumerate() {
                for (b, &(fb, ib)) in at.iter().enumerate() {
                    let (dm, dk) = (mt[a][b], omega2 * kt[a][b]);
                    let (m, k) = match (fa, fb) {
                        _ if fa == fb => (&mut fams[fa as usize].m, &mut fams[fa as usize].k),
                        (Family::Lag, Family::Flap) => (&mut cross.m_vw, &mut cross.k_vw),
                        (Family::Lag, Family::Torsion) => (&mut cross.m_vp, &mut cross.k_vp),
                        (Family::Flap, Family::Torsion) => (&mut cross.m_wp, &mut cross.k_wp),
                        // The other triangle: Cross holds each pair once.
                        _ => continue,
                    };
                    m[(ia, ib)] += dm;
                    k[(ia, ib)] += dk;
                }
            }
        }
        (fams, cross)
    }

    /// Rayleigh quotient `2V / (2T/ω²)` of a real displacement field given by
    /// full family DOF vectors, with the energies integrated point-wise from
    /// the interpolated derivatives (`∫EI w''² …`) rather than through the
    /// assembled matrices. For smooth low modes this avoids the cancellation
    /// in `xᵀKx` (whose round-off grows like `(L/h)⁴`), so undamped low
    /// eigenvalues come out near machine precision. `spring` is the root
    /// spring energy `Σ k θ²`.
    fn rayleigh(&self, full: &[Vec<f64>; 3], spring: f64) -> Option<f64> {
        let omega2 = self.omega2;
        let (mut num, mut den) = (spring, 0.0);
        for (e, pts) in self.points.iter().enumerate() {
            let he = self.h(e);
            let gather4 = |f: Family| self.bend_dofs(f, e).map(|i| full[f as usize][i]);
            let (lv, fw) = (gather4(Family::Lag), gather4(Family::Flap));
            let tp = self.tors_dofs(e).map(|i| full[2][i]);
            let (lv, fw, tp) = (&lv[..], &fw[..], &tp[..]);
            for q in pts {
                let p = &q.props;
                let dot4 = |c: [f64; 4], v: &[f64]| -> f64 { c.iter().zip(v).map(|(a, b)| a * b).sum() };
                let dot3 = |c: [f64; 3], v: &[f64]| -> f64 { c.iter().zip(v).map(|(a, b)| a * b).sum() };
                let h0 = hermite_basis(q.xi, he, 0);
                let h1 = hermite_basis(q.xi, he, 1);
                let h2 = hermite_basis(q.xi, he, 2);
                let (v, v1, v2) = (dot4(h0, lv), dot4(h1, lv) / he, dot4(h2, lv) / (he * he));
                let (w, w1, w2) = (dot4(h0, fw), dot4(h1, fw) / he, dot4(h2, fw) / (he * he));
                let phi = dot3(quad_basis(q.xi), tp);
                let phi1 = dot3(quad_basis_d(q.xi), tp) / he;
                let ip = p.chordwise_inertia + p.flapwise_inertia;
                let dip = self.propeller(p);
                let (ei_vv, ei_ww, ei_vw) = p.bending_stiffness();
                let (s_t, c_t) = p.structural_twist.sin_cos();
                let meg = p.mass * p.cg_offset;
                let tet = q.tension * (p.tension_centre_offset - p.shear_centre_offset);
                num += q.w
                    * (ei_ww * w2 * w2 + ei_vv * v2 * v2 + 2.0 * ei_vw * v2 * w2 + q.tension * (w1 * w1 + v1 * v1)
                        - omega2 * p.mass * (v * v + self.sin2 * w * w)
                        + p.torsion_stiffness * phi1 * phi1
                        + omega2 * dip * phi * phi
                        + 2.0 * omega2 * meg * (s_t * (v - q.r * v1) + c_t * q.r * w1) * phi
                        - 2.0 * tet * (c_t * w2 - s_t * v2) * phi);
                den += q.w * (p.mass * (v * v + w * w) + ip * phi * phi + 2.0 * meg * (c_t * w - s_t * v) * phi);
            }
        }
        // The tip bodies (their pull is in q.tension already).
        let tip = 2 * self.points.len();
        let t = [full[0][tip], full[0][tip + 1], full[1][tip], full[1][tip + 1], full[2][tip]];
        for (mt, kt) in &self.tips {
            for a in 0..5 {
                for b in 0..5 {
                    num += omega2 * t[a] * kt[a][b] * t[b];
                    den += t[a] * mt[a][b] * t[b];
                }
            }
        }
        (den > 0.0 && num.is_finite()).then(|| num / den)
    }
}

/// A reduced DOF: a combination of full DOFs `(family, index, coefficient)`.
type Combo = Vec<(Family, usize, f64)>;

/// A spring `k` and damper `c` on the combination `Σ coef · x_r` of reduced
/// DOFs (a root slope, or the jump across a joint).
type Spring = (Vec<(usize, f64)>, f64, f64);

/// One independently solvable block of reduced DOFs.
struct Block {
    dofs: Vec<Combo>,
    springs: Vec<Spring>,
}

impl Block {
    /// Reduced index of the plain full DOF `(fam, i)`.
    fn index_of(&self, fam: Family, i: usize) -> Option<usize> {
        self.dofs.iter().position(|d| d.len() == 1 && d[0].0 == fam && d[0].1 == i)
    }
}

fn build_blocks(root: &FeRoot, mesh: &Mesh, joints: &[FeJoint]) -> Vec<Block> {
    let [nv, nw, nt] = mesh.sizes;
    // Bending family: drop the root translation (index 0); slope (index 1)
    // per option.
    let bending = |fam: Family, opt: &RootSlope| -> Block {
        let mut dofs: Combo = Vec::new();
        let mut block = Block { dofs: Vec::new(), springs: Vec::new() };
        if let RootSlope::Hinge { k, c } = *opt {
            block.springs.push((vec![(0, 1.0)], k, c));
            block.dofs.push(vec![(fam, 1, 1.0)]);
        }
        let nb = if fam == Family::Lag { nv } else { nw };
        for i in 2..nb {
            dofs.push((fam, i, 1.0));
        }
        block.dofs.extend(dofs.into_iter().map(|d| vec![d]));
        block
    };
    let mut blocks = vec![bending(Family::Lag, &root.lag)];
    match root.delta3 {
        None => {
            blocks.push(bending(Family::Flap, &root.flap));
            let mut tb = Block { dofs: Vec::new(), springs: Vec::new() };
            if let RootSlope::Hinge { k, c } = root.torsion {
                tb.springs.push((vec![(0, 1.0)], k, c));
                tb.dofs.push(vec![(Family::Torsion, 0, 1.0)]);
            }
            tb.dofs.extend((1..nt).map(|i| vec![(Family::Torsion, i, 1.0)]));
            blocks.push(tb);
        }
        Some(d) => {
            let (mut sn, mut cs) = d.sin_cos();
            // Snap the round-off of cos(π/2) etc. so δ3 = 90° is exact.
            if cs.abs() < 1e-15 {
                cs = 0.0;
            }
            if sn.abs() < 1e-15 {
                sn = 0.0;
            }
            let mut master: Combo = Vec::new();
            if cs != 0.0 {
                master.push((Family::Flap, 1, cs));
            }
            if sn != 0.0 {
                master.push((Family::Torsion, 0, sn));
            }
            let mut dofs = vec![master];
            dofs.extend((2..nw).map(|i| vec![(Family::Flap, i, 1.0)]));
            dofs.extend((1..nt).map(|i| vec![(Family::Torsion, i, 1.0)]));
            blocks.push(Block { dofs, springs: Vec::new() });
        }
    }
    // Joint springs and dampers on the jump: the extra DOF minus the
    // inboard one (the node's slope, or its twist).
    for (j, &(fam, node, extra)) in joints.iter().zip(&mesh.released) {
        let inboard = if fam == Family::Torsion { 2 * node } else { 2 * node + 1 };
        for b in blocks.iter_mut() {
            if let (Some(p), Some(m)) = (b.index_of(fam, extra), b.index_of(fam, inboard)) {
                b.springs.push((vec![(p, 1.0), (m, -1.0)], j.k, j.c));
            }
        }
    }
    blocks
}

/// Reduced matrix `Tᵀ A T` of a block for the family matrices `pick`.
fn reduce(block: &Block, fam: &[FamilyMatrices; 3], cross: &Cross, stiffness: bool) -> Mat<f64> {
    let nr = block.dofs.len();
    let mut out = Mat::zeros(nr, nr);
    for a in 0..nr {
        for b in 0..nr {
            let mut s = 0.0;
            for &(fa, ia, ca) in &block.dofs[a] {
                for &(fb, ib, cb) in &block.dofs[b] {
                    if fa == fb {
                        let m = &fam[fa as usize];
                        let mat = if stiffness { &m.k } else { &m.m };
                        s += ca * cb * mat[(ia, ib)];
                    } else {
                        s += ca * cb * cross.get(fa, ia, fb, ib, stiffness);
                    }
                }
            }
            out[(a, b)] = s;
        }
    }
    if stiffness {
        for (s, k, _) in &block.springs {
            for &(a, ca) in s {
                for &(b, cb) in s {
                    out[(a, b)] += k * ca * cb;
                }
            }
        }
    }
    out
}

/// A block eigenpair: eigenvalue and reduced (complex) eigenvector.
struct RawMode {
    s: c64,
    unstable: bool,
    real: bool,
    /// From the undamped (symmetric) path: real shape, `s = iω` or real.
    undamped: bool,
    x: Vec<c64>,
}

/// Undamped modal basis of a block by shift-invert: returns `λ = ω²`
/// (ascending) and the M-orthonormal modes as columns.
fn modal_basis(m: &Mat<f64>, k: &Mat<f64>, omega2: f64) -> Result<(Vec<f64>, Mat<f64>), FeError> {
    let nr = m.nrows();
    // Shift: well inside the spectrum's low end; >= 2Ω² + 1 so that K + σM
    // is positive definite for this physics (−mΩ²v² is bounded by Ω² M).
    let mut r_min = f64::INFINITY;
    for i in 0..nr {
        if m[(i, i)] > 0.0 && k[(i, i)] > 0.0 {
            r_min = r_min.min(k[(i, i)] / m[(i, i)]);
        }
    }
    let mut sigma = (1.0 + 2.0 * omega2).max(if r_min.is_finite() { 1e-6 * r_min } else { 0.0 });
    let mut attempt = 0;
    let llt = loop {
        let mut ks = k.clone();
        for i in 0..nr {
            for j in 0..nr {
                ks[(i, j)] += sigma * m[(i, j)];
            }
        }
        match ks.llt(Side::Lower) {
            Ok(f) => break f,
            Err(_) if attempt < 8 => {
                attempt += 1;
                sigma *= 100.0;
            }
            Err(_) => return Err(FeError::Factorization),
        }
    };
    let lf = llt.L();
    // B = L⁻¹ M L⁻ᵀ.
    let mut x = m.clone();
    solve_lower_triangular_in_place(lf, x.as_mut(), Par::Seq);
    let mut bt = x.transpose().to_owned();
    solve_lower_triangular_in_place(lf, bt.as_mut(), Par::Seq);
    let mut b = Mat::<f64>::zeros(nr, nr);
    for i in 0..nr {
        for j in 0..nr {
            b[(i, j)] = 0.5 * (bt[(i, j)] + bt[(j, i)]);
        }
    }
    let evd = b.self_adjoint_eigen(Side::Lower).map_err(|_| FeError::Eigen)?;
    let nu = evd.S().column_vector();
    let y = evd.U();
    // Φ = L⁻ᵀ Y diag(ν^{-1/2}); order by λ ascending = ν descending.
    let mut phi = y.to_owned();
    solve_upper_triangular_in_place(lf.transpose(), phi.as_mut(), Par::Seq);
    let mut lambdas = Vec::with_capacity(nr);
    let mut basis = Mat::<f64>::zeros(nr, nr);
    for (col, j) in (0..nr).rev().enumerate() {
        let nu_j = nu[j];
        if !(nu_j.is_finite() && nu_j > 0.0) {
            return Err(FeError::Breakdown("non-positive shifted eigenvalue"));
        }
        lambdas.push(1.0 / nu_j - sigma);
        let scale = 1.0 / nu_j.sqrt();
        for i in 0..nr {
            basis[(i, col)] = phi[(i, j)] * scale;
        }
    }
    Ok((lambdas, basis))
}

fn solve_block(m: &Mat<f64>, k: &Mat<f64>, springs: &[Spring], omega2: f64) -> Result<Vec<RawMode>, FeError> {
    let nr = m.nrows();
    let (lambdas, phi) = modal_basis(m, k, omega2)?;
    let damped: Vec<(&[(usize, f64)], f64)> = springs.iter().filter(|s| s.2 > 0.0).map(|s| (&s.0[..], s.2)).collect();
    if damped.is_empty() {
        return Ok(lambdas
            .iter()
            .enumerate()
            .map(|(j, &lam)| {
                let (s, unstable) = if lam >= 0.0 { (c64::new(0.0, lam.sqrt()), false) } else { (c64::new((-lam).sqrt(), 0.0), true) };
                RawMode { s, unstable, real: false, undamped: true, x: (0..nr).map(|i| c64::new(phi[(i, j)], 0.0)).collect() }
            })
            .collect());
    }
    // D = Φᵀ C Φ with C = Σ c s sᵀ over the dampers.
    let mut d = Mat::<f64>::zeros(nr, nr);
    for &(s, c) in &damped {
        let g: Vec<f64> = (0..nr).map(|i| s.iter().map(|&(r, cr)| cr * phi[(r, i)]).sum()).collect();
        for i in 0..nr {
            for j in 0..nr {
                d[(i, j)] += c * g[i] * g[j];
            }
        }
    }
    let w: Vec<f64> = lambdas.iter().map(|l| l.abs().sqrt()).collect();
    let mut a = Mat::<f64>::zeros(2 * nr, 2 * nr);
    for j in 0..nr {
        a[(j, nr + j)] = w[j];
        a[(nr + j, j)] = -lambdas[j].signum() * w[j];
        for i in 0..nr {
            a[(nr + i, nr + j)] = -d[(i, j)];
        }
    }
    let evd = a.eigen().map_err(|_| FeError::Eigen)?;
    let sv = evd.S().column_vector();
    let u = evd.U();
    let mut out = Vec::new();
    for q in 0..2 * nr {
        let s = sv[q];
        if !(s.re.is_finite() && s.im.is_finite()) {
            return Err(FeError::Breakdown("non-finite eigenvalue"));
        }
        let real = s.im.abs() <= 1e-12 * s.norm();
        if !real && s.im < 0.0 {
            continue;
        }
        let s = if real { c64::new(s.re, 0.0) } else { s };
        // η_j from (p_j, r_j) = (W_j η_j, s η_j) in least squares.
        let eta: Vec<c64> = (0..nr)
            .map(|j| {
                let (p, r) = (u[(j, q)], u[(nr + j, q)]);
                let den = w[j] * w[j] + s.norm_sqr();
                if den > 0.0 {
                    (p * w[j] + r * s.conj()) * (1.0 / den)
                } else {
                    p
                }
            })
            .collect();
        let x: Vec<c64> = (0..nr)
            .map(|i| {
                let mut acc = c64::new(0.0, 0.0);
                for (j, e) in eta.iter().enumerate() {
                    acc += *e * phi[(i, j)];
                }
                acc
            })
            .collect();
        out.push(RawMode { s, unstable: s.re > 0.0, real, undamped: false, x });
    }
    Ok(out)
}

/// FE eigenmodes of `blade` (at `blade.omega()`; use [`Blade::with_rpm`] to
/// change the speed) with `root` conditions and `elements` elements; keeps
/// the lowest 40 modes. See the module documentation for the model.
pub fn fe_modes(blade: &Blade, root: &FeRoot, elements: usize) -> Result<FeSolution, FeError> {
    fe_modes_with(blade, root, &FeOptions::new(elements))
}

/// [`fe_modes`] with options.
pub fn fe_modes_with(blade: &Blade, root: &FeRoot, options: &FeOptions) -> Result<FeSolution, FeError> {
    let n = options.elements;
    validate(blade, root, n)?;
    if !(options.tip_mass.is_finite() && options.tip_mass >= 0.0) {
        return Err(FeError::InvalidInput { name: "tip_mass", value: options.tip_mass, reason: "must be finite and non-negative (kg)" });
    }
    for j in &options.joints {
        if !(j.x.is_finite() && j.x > 0.0 && j.x < blade.length) {
            return Err(FeError::InvalidInput { name: "joint x", value: j.x, reason: "must be strictly inside the blade" });
        }
        if !(j.k.is_finite() && j.k >= 0.0 && j.c.is_finite() && j.c >= 0.0) {
            return Err(FeError::InvalidInput { name: "joint k, c", value: j.k, reason: "must be finite and >= 0" });
        }
    }
    let mesh = Mesh::new(blade, n, options.tip_mass, &options.joints)?;
    let (fam, cross) = mesh.assemble();
    let omega2 = mesh.omega2;
    let mut modes = Vec::new();
    let mut real_modes = Vec::new();
    let blocks = model_blocks(blade, root, &mesh, &options.joints);
    for block in blocks {
        let m = reduce(&block, &fam, &cross, false);
        let k = reduce(&block, &fam, &cross, true);
        let mut raws = solve_block(&m, &k, &block.springs, omega2)?;
        // Only the lowest `max_modes` oscillatory modes of a block can survive
        // the final truncation; skip expanding the rest.
        raws.sort_by(|a, b| a.s.im.abs().total_cmp(&b.s.im.abs()));
        let mut kept = 0;
        for raw in &raws {
            if raw.real {
                real_modes.push(finish_mode(raw, &block, &fam, &mesh)?);
            } else if kept < options.max_modes {
                kept += 1;
                modes.push(finish_mode(raw, &block, &fam, &mesh)?);
            }
        }
    }
    modes.sort_by(|a, b| a.omega.total_cmp(&b.omega).then(a.s.0.total_cmp(&b.s.0)));
    modes.truncate(options.max_modes);
    real_modes.sort_by(|a, b| {
        let (x, y) = (a.s.0.hypot(a.s.1), b.s.0.hypot(b.s.1));
        x.total_cmp(&y)
    });
    Ok(FeSolution { blade: blade.clone(), root: *root, elements: mesh.points.len(), modes, real_modes })
}

/// The blocks of `mesh`: one per family (or the δ3 pair), or one for all
/// when twist or a cg offset couple every family.
fn model_blocks(blade: &Blade, root: &FeRoot, mesh: &Mesh, joints: &[FeJoint]) -> Vec<Block> {
    let mut blocks = build_blocks(root, mesh, joints);
    if !blade.is_plain() || !blade.tip_mass.is_point() {
        let mut one = Block { dofs: Vec::new(), springs: Vec::new() };
        for b in blocks.drain(..) {
            let shift = one.dofs.len();
            one.springs.extend(b.springs.iter().map(|(s, k, c)| (s.iter().map(|&(r, cr)| (r + shift, cr)).collect(), *k, *c)));
            one.dofs.extend(b.dofs);
        }
        blocks.push(one);
    }
    blocks
}

/// The static deflection of the FE model under a moment pair across each
/// joint: `moments[j]` does the virtual work M_j·δ(jump) at joint
/// `j` of `options.joints` (+M_j on the outboard copy of the released DOF,
/// −M_j on the inboard one), as a controller moment between a free-pitching
/// tip and the blade does. Solves K u = F per block, K with the joints'
/// springs and, on a rotating blade, the centrifugal terms. The shape is
/// the deflection itself (not normalized).
pub fn fe_static_joint_moments(blade: &Blade, root: &FeRoot, options: &FeOptions, moments: &[f64]) -> Result<FeShape, FeError> {
    let n = options.elements;
    validate(blade, root, n)?;
    if moments.len() != options.joints.len() {
        return Err(FeError::InvalidInput { name: "moments", value: moments.len() as f64, reason: "one per joint" });
    }
    let mesh = Mesh::new(blade, n, options.tip_mass, &options.joints)?;
    let (fam, cross) = mesh.assemble();
    let sizes = [fam[0].m.nrows(), fam[1].m.nrows(), fam[2].m.nrows()];
    let mut full: [Vec<c64>; 3] = sizes.map(|s| vec![c64::new(0.0, 0.0); s]);
    for block in model_blocks(blade, root, &mesh, &options.joints) {
        let nr = block.dofs.len();
        let mut f = Mat::<f64>::zeros(nr, 1);
        for (&(fj, node, extra), &m) in mesh.released.iter().zip(moments) {
            let inboard = if fj == Family::Torsion { 2 * node } else { 2 * node + 1 };
            if let (Some(p), Some(q)) = (block.index_of(fj, extra), block.index_of(fj, inboard)) {
                f[(p, 0)] += m;
                f[(q, 0)] -= m;
            }
        }
        if (0..nr).all(|i| f[(i, 0)] == 0.0) {
            continue;
        }
        let k = reduce(&block, &fam, &cross, true);
        let x = k.partial_piv_lu().solve(&f);
        if !(0..nr).all(|i| x[(i, 0)].is_finite()) {
            return Err(FeError::Breakdown("singular stiffness under a joint moment (a free mechanism)"));
        }
        for (r, combo) in block.dofs.iter().enumerate() {
            for &(fa, i, c) in combo {
                full[fa as usize][i] += c64::new(x[(r, 0)] * c, 0.0);
            }
        }
    }
    Ok(shape_of(full, &mesh))
}

/// The nodal shape of full family vectors.
fn shape_of(full: [Vec<c64>; 3], mesh: &Mesh) -> FeShape {
    let released = mesh.released.iter().map(|&(f, node, i)| (f, node, full[f as usize][i])).collect();
    let [lag, flap, tor] = full;
    let (nb, nt) = (2 * (mesh.points.len() + 1), 2 * mesh.points.len() + 1);
    FeShape {
        nodes: mesh.nodes.clone(),
        v: lag[..nb].iter().step_by(2).copied().collect(),
        v_x: lag[..nb].iter().skip(1).step_by(2).copied().collect(),
        w: flap[..nb].iter().step_by(2).copied().collect(),
        w_x: flap[..nb].iter().skip(1).step_by(2).copied().collect(),
        phi: tor[..nt].iter().step_by(2).copied().collect(),
        phi_mid: tor[..nt].iter().skip(1).step_by(2).copied().collect(),
        released,
    }
}

/// Expand a reduced eigenvector to the full family DOFs, normalize, and
/// compute kinetic-energy fractions.
fn finish_mode(raw: &RawMode, block: &Block, fam: &[FamilyMatrices; 3], mesh: &Mesh) -> Result<FeMode, FeError> {
    let sizes = [fam[0].m.nrows(), fam[1].m.nrows(), fam[2].m.nrows()];
    let mut full: [Vec<c64>; 3] = sizes.map(|s| vec![c64::new(0.0, 0.0); s]);
    for (r, combo) in block.dofs.iter().enumerate() {
        for &(f, i, c) in combo {
            full[f as usize][i] += raw.x[r] * c;
        }
    }
    let mut energy = [0.0; 3];
    for f in 0..3 {
        let (v, m) = (&full[f], &fam[f].m);
        let mut e = 0.0;
        for i in 0..v.len() {
            if v[i] == c64::new(0.0, 0.0) {
                continue;
            }
            let mut row = c64::new(0.0, 0.0);
            // The element band, plus the joints' extra DOFs at the end.
            let band = i.saturating_sub(3)..(i + 4).min(v.len());
            let extra = (mesh.sizes[f] - mesh.released.iter().filter(|r| r.0 as usize == f).count()).max(band.end)..v.len();
            for j in band.chain(extra) {
                row += v[j] * m[(i, j)];
            }
            e += (v[i].conj() * row).re;
        }
        energy[f] = e.max(0.0);
    }
    let total: f64 = energy.iter().sum();
    if !(total.is_finite() && total > 0.0) {
        return Err(FeError::Breakdown("mode with zero kinetic energy"));
    }
    let fractions = energy.map(|e| e / total);
    // Phase: largest nodal displacement of the dominant family real > 0.
    let dom = (0..3).max_by(|&a, &b| fractions[a].total_cmp(&fractions[b])).unwrap_or(0);
    let step = if dom == 2 { 1 } else { 2 };
    let nodal = if dom == 2 { 2 * mesh.points.len() + 1 } else { 2 * (mesh.points.len() + 1) };
    let pivot = full[dom][..nodal].iter().step_by(step).copied().max_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap_or(c64::new(1.0, 0.0));
    let phase = if pivot.norm() > 0.0 { pivot.conj() * (1.0 / pivot.norm()) } else { c64::new(1.0, 0.0) };
    let scale = phase * (1.0 / total.sqrt());
    for v in full.iter_mut() {
        for z in v.iter_mut() {
            *z *= scale;
        }
    }
    // Undamped modes: refine ω² by the point-wise Rayleigh quotient.
    let (mut s, mut unstable) = (raw.s, raw.unstable);
    if raw.undamped {
        let re = |v: &Vec<c64>| v.iter().map(|z| z.re).collect::<Vec<f64>>();
        let real = [re(&full[0]), re(&full[1]), re(&full[2])];
        let spring: f64 =
            block.springs.iter().map(|(s, k, _)| k * s.iter().map(|&(r, cr)| cr * (raw.x[r] * scale).re).sum::<f64>().powi(2)).sum();
        if let Some(lam) = mesh.rayleigh(&real, spring) {
            (s, unstable) = if lam >= 0.0 { (c64::new(0.0, lam.sqrt()), false) } else { (c64::new((-lam).sqrt(), 0.0), true) };
        }
    }
    let shape = shape_of(full, mesh);
    Ok(FeMode { s: (s.re, s.im), omega: if raw.real { 0.0 } else { s.im.abs() }, unstable, fractions, shape })
}
