//! Structural matrices \[A\], \[B\], \[C\] of Eq. (1) for the linear free vibration
//! of an untwisted blade (c.g. on the elastic axis) about its undeformed
//! rotating state.
//!
//! Energies per series (x from the blade root, e = hub radius, Ω = rotor speed):
//!
//! * flap w: `T = ½∫ m ẇ²`, `U = ½∫ EI_flap w''² + ½∫ T(x) w'²`;
//! * lag v: `T = ½∫ m v̇²`, `U = ½∫ EI_lag v''² + ½∫ T(x) v'² − ½∫ m Ω² v²`;
//! * torsion φ: `T = ½∫ (I_chord + I_flap) φ̇²`,
//!   `U = ½∫ GJ φ'² + ½∫ Ω² (I_chord − I_flap) φ²` (propeller moment);
//!
//! with the centrifugal tension `T(x) = Ω² T̂(x)`, `T̂(x) = ∫ₓᴸ m(ξ)(e + ξ) dξ`.
//! Substituting Eq. (9) gives `A q̈ + B q̇ + C q = 0` with `C = C0 + Ω² C2`;
//! `C2` collects `∫ T̂ F'F'ᵀ`, `−∫ m FV FVᵀ` and `∫ (I_c − I_f) Fφ Fφᵀ`. \[B\] is
//! zero in this linear model (kept for gyroscopic terms).
//!
//! A twisted section with a cg offset ([`crate::model::blade::SectionProps`]:
//! θ_s, θ_i, e_g; docs/blade.md, "Pretwist and offsets") adds, with
//! s = sin θ_s, c = cos θ_s and r = e + x:
//!
//! * C0: the bending energy in the blade's axes,
//!   `½∫ EI_vv v''² + 2 EI_vw v''w'' + EI_ww w''²` (rotated principal values);
//! * A: `∫ m e_g (−s v̇ + c ẇ) φ̇` (the offset cg moves as the section turns);
//! * C2: `∫ m e_g (s (v − r v') + c r w') φ` (its centrifugal potential), and
//!   the propeller term scaled by `cos 2θ_i`.
//!
//! # Quadrature
//!
//! Gauss–Legendre with [`quadrature_order`]`(coords) = 3·n_max + 20` nodes per
//! smoothness interval ([`Blade::breakpoints`]), `n_max` the largest series
//! count. The most oscillatory integrand, `F''_n²` of the highest cantilever
//! mode, behaves like `cos(2βx)` with `2β_nL ≈ (2n−1)π`; a `p`-point rule is
//! exact to degree `2p − 1 = 6 n_max + 39`, well past the `≈ e·β_nL/2` degree at
//! which the Chebyshev coefficients of that integrand start their super-
//! exponential decay, so 20–30 mode matrices are integrated to ~1e-14
//! relative. Section properties are linear on each interval, so the
//! integrands stay entire there. `T̂(x)` is evaluated exactly (2-point Gauss on
//! the quadratic `m(ξ)(e+ξ)` of each interval).

use crate::model::basis::{Basis, BasisError, Field};
use crate::model::blade::{Blade, BladeSymbols};
use crate::model::recovery::Recovery;
use faer::Mat;

use crate::model::quadrature::blade_quadrature;
pub use crate::model::quadrature::{gauss_legendre, quadrature_order};

/// Exact `T̂(x) = ∫ₓᴸ m(ξ)(e + ξ cos β) cos β dξ` for piecewise-linear `m`
/// (β the precone; the centrifugal force per length along the blade axis).
#[derive(Debug, Clone)]
struct Tension {
    bp: Vec<f64>,
    mass: Vec<f64>,
    /// `tail[i] = T̂(bp[i])`.
    tail: Vec<f64>,
    e: f64,
    /// cos β_p.
    cb: f64,
}

impl Tension {
    fn new(blade: &Blade) -> Tension {
        let bp = blade.breakpoints();
        let mass: Vec<f64> = bp.iter().map(|&x| blade.props_at(x).mass).collect();
        let e = blade.hub_radius;
        let cb = blade.precone.cos();
        let mut t = Tension { tail: vec![0.0; bp.len()], bp, mass, e, cb };
        for i in (0..t.bp.len().saturating_sub(1)).rev() {
            t.tail[i] = t.tail[i + 1] + t.partial(i, t.bp[i]);
        }
        t
    }

    /// ∫ from x to bp[i+1] of m(ξ)(e+ξ cos β) cos β, m linear on interval i: 2-point
    /// Gauss, exact for the quadratic integrand.
    fn partial(&self, i: usize, x: f64) -> f64 {
        let (a, b) = (self.bp[i], self.bp[i + 1]);
        let (ma, mb) = (self.mass[i], self.mass[i + 1]);
        let m = |xi: f64| {
            if b > a {
                ma + (mb - ma) * (xi - a) / (b - a)
            } else {
                ma
            }
        };
        let (h, c) = (0.5 * (b - x), 0.5 * (b + x));
        let g = 1.0 / 3f64.sqrt();
        let f = |xi: f64| m(xi) * (self.e + xi * self.cb) * self.cb;
        h * (f(c - h * g) + f(c + h * g))
    }

    fn at(&self, x: f64) -> f64 {
        let n = self.bp.len();
        if n < 2 || x >= self.bp[n - 1] {
            return 0.0;
        }
        // Interval containing x, by bisection (linear in the stations overall).
        let i = self.bp[1..].partition_point(|&b| b <= x).min(n - 2);
        self.tail[i + 1] + self.partial(i, x.max(self.bp[0]))
    }
}

/// The blade's structural model: basis and the matrices of Eq. (1),
/// `A q̈ + B q̇ + (C0 + Ω² C2) q = 0`, plus the curvature recovery of Eq. (14).
#[derive(Debug, Clone)]
pub struct StructuralModel {
    /// Shape functions (Eqs. 9, 19).
    pub basis: Basis,
    /// Mass matrix \[A\] (N × N, symmetric positive definite).
    pub a: Mat<f64>,
    /// Gyroscopic/damping matrix \[B\]; zero in this linear untwisted model.
    pub b: Mat<f64>,
    /// Ω-independent stiffness (EI, GJ terms).
    pub c0: Mat<f64>,
    /// Stiffness per Ω² (centrifugal tension, −m for lag, propeller moment).
    pub c2: Mat<f64>,
    /// Curvature/twist recovery D1⁻¹D2 (Eq. 14).
    pub recovery: Recovery,
    /// Gauss points per interval used.
    pub quadrature_order: usize,
    blade: Blade,
    omega: f64,
}

impl StructuralModel {
    /// Assembles \[A\], \[B\], C0, C2 and the recovery matrices for `blade`.
    ///
    /// # Panics
    /// For blades that TOML input would reject: coordinate counts above
    /// [`crate::model::blade::Coordinates::MAX_PER_SERIES`], non-positive length, or fewer than
    /// two stations.
    pub fn new(blade: &Blade) -> StructuralModel {
        let basis = Basis::new(blade.coordinates, blade.length);
        let n = basis.n();
        let order = quadrature_order(&blade.coordinates);
        let quad = blade_quadrature(blade, order);
        let tension = Tension::new(blade);

        let mut a = Mat::<f64>::zeros(n, n);
        let mut c0 = Mat::<f64>::zeros(n, n);
        let mut c2 = Mat::<f64>::zeros(n, n);

        // ev[field][order][function]: F, F', F'' of each series at x.
        let mut ev = [[[0.0; Basis::MAX_SERIES_LEN]; 3]; 3];
        let (v, w, ph) = (Field::V as usize, Field::W as usize, Field::Phi as usize);
        let r0 = blade.hub_radius;
        // Precone β: the flap direction leans towards the shaft by β, so w
        // moves a point radially by −w sin β (softening −m Ω² sin²β w²), and
        // the propeller moment acts about the leaning axis (cos²β).
        let (sb, cb) = blade.precone.sin_cos();

        for &(x, wq) in &quad {
            let p = blade.props_at(x);
            let th = tension.at(x);
            for f in Field::ALL {
                let len = basis.len(f);
                let e = &mut ev[f as usize];
                let ok: Result<(), BasisError> = (|| {
                    for (k, buf) in e.iter_mut().enumerate().take(if f == Field::Phi { 2 } else { 3 }) {
                        basis.eval(f, k, x, &mut buf[..len])?;
                    }
                    Ok(())
                })();
                ok.expect("basis orders 0..=2 are always available");
            }
            let (ei_vv, ei_ww, ei_vw) = p.bending_stiffness();
            let (s_s, c_s) = p.structural_twist.sin_cos();
            let cos2i = (2.0 * p.inertial_twist).cos();
            // Diagonal blocks: (mass, derivative order and coefficient of
            // the elastic term, tension, Ω² zeroth-order coefficient).
            for f in Field::ALL {
                let (len, off) = (basis.len(f), basis.offset(f));
                let e = &ev[f as usize];
                let (mass, kd, kcoef, tcoef, z2) = match f {
                    Field::V => (p.mass, 2, ei_vv, th, -p.mass),
                    Field::W => (p.mass, 2, ei_ww, th, -p.mass * sb * sb),
                    Field::Phi => (
                        p.chordwise_inertia + p.flapwise_inertia,
                        1,
                        p.torsion_stiffness,
                        0.0,
                        (p.chordwise_inertia - p.flapwise_inertia) * cos2i * cb * cb,
                    ),
                };
                let (f0, f1, fk) = (&e[0], &e[1], &e[kd]);
                for j in 0..len {
                    for i in j..len {
                        a[(off + i, off + j)] += wq * mass * f0[i] * f0[j];
                        c0[(off + i, off + j)] += wq * kcoef * fk[i] * fk[j];
                        c2[(off + i, off + j)] += wq * (tcoef * f1[i] * f1[j] + z2 * f0[i] * f0[j]);
                    }
                }
            }
            if p.is_plain() {
                continue;
            }
            // Off-diagonal blocks of a twisted section with a cg offset
            // (docs/blade.md, "Pretwist and offsets"), stored in the lower
            // triangle (row field after column field in q: w after v, φ
            // after both).
            let (ov, ow, op) = (basis.offset(Field::V), basis.offset(Field::W), basis.offset(Field::Phi));
            let (nv, nw, np) = (basis.len(Field::V), basis.len(Field::W), basis.len(Field::Phi));
            let r = r0 + x * cb;
            let meg = p.mass * p.cg_offset;
            for j in 0..nv {
                for i in 0..nw {
                    // ∫ EI_vw v'' w''.
                    c0[(ow + i, ov + j)] += wq * ei_vw * ev[w][2][i] * ev[v][2][j];
                }
                for i in 0..np {
                    let fp = ev[ph][0][i];
                    // T: −m e_g sinθ_s v̇ φ̇;  U/Ω²: m e_g sinθ_s (v − r v') φ.
                    a[(op + i, ov + j)] -= wq * meg * s_s * ev[v][0][j] * fp;
                    c2[(op + i, ov + j)] += wq * meg * s_s * (ev[v][0][j] - r * ev[v][1][j]) * fp;
                }
            }
            for j in 0..nw {
                for i in 0..np {
                    let fp = ev[ph][0][i];
                    // T: +m e_g cosθ_s ẇ φ̇;  U/Ω²: m e_g cosθ_s r w' φ.
                    a[(op + i, ow + j)] += wq * meg * c_s * ev[w][0][j] * fp;
                    c2[(op + i, ow + j)] += wq * meg * c_s * r * ev[w][1][j] * fp;
                }
            }
        }
        for m in [&mut a, &mut c0, &mut c2] {
            for j in 0..n {
                for i in 0..j {
                    m[(i, j)] = m[(j, i)];
                }
            }
        }
        let recovery = Recovery::new(&basis, &quad);
        let mut model = StructuralModel {
            a,
            b: Mat::zeros(n, n),
            c0,
            c2,
            recovery,
            quadrature_order: order,
            omega: blade.omega(),
            blade: blade.clone(),
            basis,
        };
        model.add_tip_mass();
        model
    }

    /// The blade's [`crate::model::blade::TipMass`] at x = L, as a point mass
    /// of the conditions enters (see [`Self::slope_gram`]):
    ///
    /// ```text
    /// A  += M (s_v s_vᵀ + s_w s_wᵀ)
    /// C2 += M (e + L) (G_v(L) + G_w(L)) − M s_v s_vᵀ
    /// ```
    ///
    /// with s the rows of v and w at the tip (Eq. 9).
    fn add_tip_mass(&mut self) {
        let m = self.blade.tip_mass.mass;
        if m == 0.0 {
            return;
        }
        let (n, l) = (self.n(), self.blade.length);
        let mut row = vec![0.0; n];
        for f in [Field::V, Field::W] {
            if self.basis.field_row(f, 0, l, &mut row).is_err() {
                continue;
            }
            let k = self.point_mass_stiffness(f, l);
            for i in 0..n {
                for j in 0..n {
                    self.a[(i, j)] += m * row[i] * row[j];
                    self.c2[(i, j)] += m * k[i * n + j];
                }
            }
        }
    }

    /// N, the order of q.
    pub fn n(&self) -> usize {
        self.basis.n()
    }

    /// The blade's own rotor speed Ω (rad/s).
    /// The index range of every field in q.
    pub fn dofs(&self) -> crate::model::DofMap {
        crate::model::DofMap::new(&self.basis)
    }

    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The blade this model was built from.
    pub fn blade(&self) -> &Blade {
        &self.blade
    }

    /// Section symbols at `x` (for constraint expressions).
    pub fn symbols_at(&self, x: f64) -> BladeSymbols {
        self.blade.symbols_at(x)
    }

    /// `[C](Ω) = C0 + Ω² C2`.
    pub fn c(&self, omega: f64) -> Mat<f64> {
        let mut out = Mat::zeros(self.n(), self.n());
        self.c_into(omega, &mut out);
        out
    }

    /// `[C](Ω)` written into `out` (N × N) without allocating.
    ///
    /// # Panics
    /// If `out` is not N × N.
    pub fn c_into(&self, omega: f64, out: &mut Mat<f64>) {
        let n = self.n();
        assert!(out.nrows() == n && out.ncols() == n, "c_into: out must be {n}x{n}");
        let w2 = omega * omega;
        for j in 0..n {
            for i in 0..n {
                out[(i, j)] = self.c0[(i, j)] + w2 * self.c2[(i, j)];
            }
        }
    }

    /// Row over q of the `x_order`-th x-derivative of field `f` at `x`
    /// (Eq. 9); see [`Basis::field_row`].
    pub fn field_row(&self, f: Field, x_order: usize, x: f64, row: &mut [f64]) -> Result<(), BasisError> {
        self.basis.field_row(f, x_order, x, row)
    }

    /// The slope Gram matrix `G(x_m) = ∫₀^{x_m} F_f'(x) F_f'(x)ᵀ dx` of field
    /// `f` (N × N, row-major; zero outside f's block), by Gauss–Legendre of
    /// [`Self::quadrature_order`] points: the basis is smooth, so this is
    /// converged as the model's own matrices are.
    ///
    /// A point mass M at radius `e + x_m` pulls with `Ω² M (e + x_m)` on the
    /// span inboard of it; its energy `½ Ω² M (e + x_m) ∫₀^{x_m} w'² dx` is
    /// `½ qᵀ [Ω² M (e + x_m) G] q`, the point-mass analogue of the C2 tension
    /// term `∫ T̂ F'F'ᵀ` (Eq. 1).
    /// The stiffness per unit mass and per Ω² of a point mass at `x_m` moving
    /// in field `f` (v or w), N × N row-major: `(e + x_m cos β) cos β G_f(x_m)`,
    /// minus `s sᵀ` (s the row of v at x_m) in the plane of rotation, or
    /// `sin²β s sᵀ` for w (β the precone). The one
    /// formula behind `mass M on v|w` ([`crate::constraints::assemble::add_condition`]) and
    /// the blade's tip mass.
    pub fn point_mass_stiffness(&self, f: Field, x_m: f64) -> Vec<f64> {
        let n = self.n();
        let (sb, cb) = self.blade.precone.sin_cos();
        // Its pull along the (preconed) blade axis, and its radial softening:
        // v moves it radially in full, w by −w sin β.
        let r = self.blade.radius(x_m) * cb;
        let soft = match f {
            Field::V => 1.0,
            Field::W => sb * sb,
            Field::Phi => 0.0,
        };
        let mut k = self.slope_gram(f, x_m);
        k.iter_mut().for_each(|v| *v *= r);
        let mut s = vec![0.0; n];
        if soft != 0.0 && self.basis.field_row(f, 0, x_m, &mut s).is_ok() {
            for i in 0..n {
                for j in 0..n {
                    k[i * n + j] -= soft * s[i] * s[j];
                }
            }
        }
        k
    }

    pub fn slope_gram(&self, f: Field, x_m: f64) -> Vec<f64> {
        let n = self.n();
        let mut g = vec![0.0; n * n];
        if x_m <= 0.0 {
            return g;
        }
        let (gx, gw) = gauss_legendre(self.quadrature_order);
        let mut row = vec![0.0; n];
        for (&t, &wt) in gx.iter().zip(&gw) {
            let x = 0.5 * x_m * (t + 1.0);
            if self.basis.field_row(f, 1, x, &mut row).is_err() {
                continue;
            }
            let w = 0.5 * x_m * wt;
            for i in 0..n {
                if row[i] != 0.0 {
                    for j in 0..n {
                        g[i * n + j] += w * row[i] * row[j];
                    }
                }
            }
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        for n in [1, 2, 5, 40, 110, 200] {
            let (x, w) = gauss_legendre(n);
            for deg in 0..(2 * n).min(60) {
                let s: f64 = x.iter().zip(&w).map(|(&x, &w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 { 0.0 } else { 2.0 / (deg as f64 + 1.0) };
                assert!((s - exact).abs() < 1e-13, "n={n} deg={deg}: {s} vs {exact}");
            }
        }
    }

    #[test]
    fn tension_uniform_closed_form() {
        let mut b = Blade::paper_sample();
        b.hub_radius = 0.7;
        let t = Tension::new(&b);
        let (m, l, e) = (14.341, b.length, 0.7);
        for x in [0.0, 1.3, 5.0, l] {
            let exact = m * (e * (l - x) + 0.5 * (l * l - x * x));
            assert!((t.at(x) - exact).abs() <= 1e-12 * m * l * l, "{x}");
        }
    }
}
