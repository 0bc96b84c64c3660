//! Structural matrices \[A\], \[B\], \[C\] of Eq. (1) for the linear free vibration
//! of a blade about its undeformed rotating state (untwisted, c.g. on the
//! elastic axis first; twist, offsets and the tip body below).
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
//! the blade's structural damping ([`crate::model::damping`]), zero without
//! it; there are no gyroscopic terms in this linear model.
//!
//! A twisted section with a cg offset ([`crate::model::blade::SectionProps`]:
//! θ_s, θ_i, e_g; docs/blade.md, "Pretwist and offsets") adds, with
//! s = sin θ_s, c = cos θ_s and r = e + x:
//!
//! * C0: the bending energy in the blade's axes,
//!   `½∫ EI_vv v''² + 2 EI_vw v''w'' + EI_ww w''²` (rotated principal values);
//! * A: `∫ m e_g (−s v̇ + c ẇ) φ̇` (the offset cg moves as the section turns);
//! * C2: `∫ m e_g (s (v − r v') + c r w') φ` (its centrifugal potential), and
//!   the propeller term scaled by `cos 2θ_i`;
//! * C2, the tension centre at ẽ_t = e_t − e_s from the shear centre along
//!   the chord: `−∫ T̂ ẽ_t φ (c w'' − s v'')` (the inextensional tension
//!   centre makes the elastic axis stretch as the section turns; the
//!   Hodges–Dowell `T e_A` coupling).
//!
//! The tip body ([`crate::model::blade::TipMass`]) adds its mass matrix and
//! centrifugal stiffness over (v, v', w, w', φ) at x = L and its pull on the
//! span ([`StructuralModel::pull_stiffness`]); with an offset or rotary
//! inertia the basis gets tip functions
//! ([`crate::model::basis::Basis::with_tip_functions`]).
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

use crate::model::axial;
use crate::model::basis::{Basis, BasisError, Field, Release, TipShapes};
use crate::model::blade::{Blade, BladeSymbols, SectionProps};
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
    /// Damping matrix \[B\]: the blade's structural damping
    /// ([`crate::model::damping`]), zero without it.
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
    /// The smooth model a model with joints was built from
    /// ([`Self::with_joints`]); None for the smooth model itself.
    smooth: Option<std::sync::Arc<StructuralModel>>,
}

impl StructuralModel {
    /// Assembles \[A\], \[B\], C0, C2 and the recovery matrices for `blade`.
    ///
    /// # Panics
    /// For blades that TOML input would reject: coordinate counts above
    /// [`crate::model::blade::Coordinates::MAX_PER_SERIES`], non-positive length, or fewer than
    /// two stations.
    pub fn new(blade: &Blade) -> StructuralModel {
        let mut basis = Basis::new(blade.coordinates, blade.length);
        if !blade.tip_mass.is_point() {
            // A tip body with a moment arm or rotary inertia: the tip needs
            // functions with a tip moment and torque (basis docs).
            basis = basis.with_tip_functions(tip_shapes(blade));
        }
        if let crate::model::blade::Sections::Tabulated(st) = &blade.sections {
            // Where the stiffness kinks or steps steeply, the series weighted
            // by the flexibility (bending_flex).
            let mut x: Vec<f64> = st.iter().map(|s| s.x).collect();
            if x[0] > 0.0 {
                x.insert(0, 0.0);
            }
            if x[x.len() - 1] < blade.length {
                x.push(blade.length);
            }
            let props: Vec<SectionProps> = x.iter().map(|&x| blade.props_at(x)).collect();
            let bending: Vec<(f64, [f64; 2])> = x
                .iter()
                .zip(&props)
                .map(|(&x, p)| {
                    let (vv, ww, _) = p.bending_stiffness();
                    (x, [vv, ww])
                })
                .collect();
            let torsion: Vec<(f64, f64)> = x.iter().zip(&props).map(|(&x, p)| (x, p.torsion_stiffness)).collect();
            basis = basis.with_bending_flexibility(&bending).with_torsion_flexibility(&torsion);
        }
        if blade.has_axial_field() {
            // A blade that stretches: the axial series, as many as lag's,
            // in the compliance coordinate where EA varies (axial_flex).
            basis = basis.with_axial(blade.coordinates.lag);
            if let crate::model::blade::Sections::Tabulated(st) = &blade.sections {
                // Over [0, L], EA held past the end stations as props_at holds it.
                let mut stations: Vec<(f64, f64)> = st.iter().map(|s| (s.x, s.props.axial_stiffness)).collect();
                if stations[0].0 > 0.0 {
                    stations.insert(0, (0.0, stations[0].1));
                }
                if let Some(&(_, ea)) = stations.last().filter(|s| s.0 < blade.length) {
                    stations.push((blade.length, ea));
                }
                basis = basis.with_axial_flexibility(&stations);
            }
        }
        let n = basis.n();
        let order = quadrature_order(&blade.coordinates);
        let quad = blade_quadrature(blade, order);
        let tension = Tension::new(blade);

        let mut a = Mat::<f64>::zeros(n, n);
        let mut c0 = Mat::<f64>::zeros(n, n);
        let mut c2 = Mat::<f64>::zeros(n, n);

        // ev[point][field][order][function]: F, F', F'' of each series at
        // the points of one block of the quadrature. Each entry of A, C0, C2
        // gains one term per point, in the points' order; the points are
        // taken in blocks, each field pair's block of the matrices for all
        // of them in turn, so that it stays in cache across the points (a
        // pass over all three matrices per point streams 24n² bytes). The
        // sums are the same, term by term and in order.
        const POINTS: usize = 16;
        let mut ev = vec![[[[0.0; Basis::MAX_SERIES_LEN]; 3]; 3]; POINTS.min(quad.len())];
        let mut dens = Vec::with_capacity(POINTS);
        let mut scratch = Box::new([[0.0; Basis::MAX_SERIES_LEN]; 4]);
        let ranges = Field::ALL.map(|f| basis.range(f));
        for chunk in quad.chunks(POINTS) {
            dens.clear();
            for (k, &(x, _)) in chunk.iter().enumerate() {
                dens.push(Density::at(blade, &tension, x));
                eval_point(&basis, x, &mut ev[k]);
            }
            for (fi, ri) in Field::ALL.into_iter().zip(&ranges) {
                for (fj, rj) in Field::ALL.into_iter().zip(&ranges).take(fi as usize + 1) {
                    for (k, (d, &(_, wq))) in dens.iter().zip(chunk).enumerate() {
                        if fi != fj && d.plain {
                            continue;
                        }
                        let (ei, ej) = (&ev[k][fi as usize], &ev[k][fj as usize]);
                        d.add_block(wq, (fi, ei, ri.clone()), (fj, ej, rj.clone()), [&mut a, &mut c0, &mut c2], &mut scratch);
                    }
                }
            }
        }
        for m in [&mut a, &mut c0, &mut c2] {
            symmetrize_lower(m);
        }
        if !basis.axial_range().is_empty() {
            axial::add(&basis, blade, &quad, &mut a, &mut c0, &mut c2);
            axial::add_tip(&basis, blade, &mut a, &mut c2);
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
            smooth: None,
        };
        model.add_tip_mass(false);
        model.b = crate::model::damping::matrix(&model, &blade.structural_damping);
        model
    }

    /// The model with joints: `releases` appended to the basis
    /// ([`Basis::with_releases`]). The smooth blocks of A, C0, C2 and the
    /// recovery are copied, never recomputed; only the border of the
    /// release functions is integrated, over `[a, L]` where they live (split
    /// at the blade's stations and at the other joints), plus their share of
    /// the tip mass. Its cost is O(N · releases) per quadrature point.
    ///
    /// On a model that has joints already, the joints are replaced: the
    /// result is always the smooth model plus `releases`.
    pub fn with_joints(&self, releases: &[Release]) -> StructuralModel {
        let arc = match &self.smooth {
            Some(s) => s.clone(),
            None => std::sync::Arc::new(self.clone()),
        };
        let smooth: &StructuralModel = &arc;
        if releases.is_empty() {
            return smooth.clone();
        }
        smooth.enrich(releases, arc.clone())
    }

    /// The smooth model (no joints) this one was built from, or itself.
    pub fn smooth(&self) -> &StructuralModel {
        self.smooth.as_deref().unwrap_or(self)
    }

    fn enrich(&self, releases: &[Release], arc: std::sync::Arc<StructuralModel>) -> StructuralModel {
        let basis = self.basis.with_releases(releases);
        let n = basis.n();
        // Smooth index (position in self's q) → index in the enriched q.
        let mut map = Vec::with_capacity(self.n());
        for f in Field::ALL {
            let eo = basis.offset(f);
            map.extend((0..self.basis.len(f)).map(|k| eo + k));
        }
        map.extend(basis.axial_range());
        let embed = |m: &Mat<f64>| {
            let mut out = Mat::<f64>::zeros(n, n);
            for (sj, &ej) in map.iter().enumerate() {
                for (si, &ei) in map.iter().enumerate() {
                    out[(ei, ej)] = m[(si, sj)];
                }
            }
            out
        };
        let (mut a, mut c0, mut c2) = (embed(&self.a), embed(&self.c0), embed(&self.c2));
        let blade = &self.blade;
        let tension = Tension::new(blade);
        let mut ev = [[[0.0; Basis::MAX_SERIES_LEN]; 3]; 3];
        // Per index of q: its series and its place in the series; the
        // release indices.
        let at: Vec<(Field, usize, bool)> = Field::ALL
            .into_iter()
            .flat_map(|f| {
                let (r, rr) = (basis.range(f), basis.release_range(f));
                r.clone().map(move |i| (f, i - r.start, rr.contains(&i)))
            })
            .collect();
        let rel_idx = basis.release_indices();
        // Breakpoints of the border integrals: the blade's stations and the
        // joints, from the innermost joint out.
        let a0 = basis.releases().iter().map(|r| r.station).fold(blade.length, f64::min);
        let mut bp: Vec<f64> =
            blade.breakpoints().into_iter().chain(basis.releases().iter().map(|r| r.station)).filter(|&x| x >= a0).collect();
        bp.push(a0);
        bp.sort_by(f64::total_cmp);
        bp.dedup();
        for (x, wq) in crate::model::quadrature::piecewise_gauss(&bp, self.quadrature_order) {
            let d = Density::at(blade, &tension, x);
            eval_point(&basis, x, &mut ev);
            for &p in &rel_idx {
                let (fp, kp, _) = at[p];
                let ep = &ev[fp as usize];
                let dp = [ep[0][kp], ep[1][kp], ep[2][kp]];
                if dp == [0.0; 3] {
                    continue;
                }
                for (i, &(fi, ki, is_rel)) in at.iter().enumerate() {
                    // Each release–release pair once.
                    if is_rel && i > p {
                        continue;
                    }
                    if fi != fp && d.plain {
                        continue;
                    }
                    let e = &ev[fi as usize];
                    let [da, d0, d2] = d.pair(wq, fp, dp, fi, [e[0][ki], e[1][ki], e[2][ki]]);
                    for (m, v) in [(&mut a, da), (&mut c0, d0), (&mut c2, d2)] {
                        m[(p, i)] += v;
                        if i != p {
                            m[(i, p)] += v;
                        }
                    }
                }
            }
        }
        // The axial field adds no border: a release function has no
        // curvature off its station (its kink is a point, which the axial
        // coupling, like the bending energy, does not see) and no axial
        // motion.
        let mut model = StructuralModel {
            a,
            b: embed(&self.b),
            c0,
            c2,
            recovery: self.recovery.embed(&map, n),
            quadrature_order: self.quadrature_order,
            omega: self.omega,
            blade: self.blade.clone(),
            basis,
            smooth: Some(arc),
        };
        model.add_tip_mass(true);
        model
    }

    /// The blade's [`crate::model::blade::TipMass`] at x = L: its mass
    /// matrix and stiffness over the tip kinematics t = (v, v′, w, w′, φ)(L)
    /// ([`crate::model::blade::TipMass::matrices`]) and the pull on the span
    /// ([`Self::pull_stiffness`]):
    ///
    /// ```text
    /// A  += Sᵀ M_t S
    /// C2 += M R_t cos β (P_v(L) + P_w(L)) + Sᵀ K_t S
    /// ```
    ///
    /// with S the 5 × N rows of t (Eq. 9). A point mass on the elastic axis
    /// is `mass M on v; mass M on w` at x = L exactly. With `releases_only`,
    /// only the entries of release coordinates (the smooth ones are in place
    /// already, see [`Self::with_joints`]).
    fn add_tip_mass(&mut self, releases_only: bool) {
        let tip = self.blade.tip_mass;
        if tip.mass == 0.0 && tip.is_point() {
            return;
        }
        let (n, l) = (self.n(), self.blade.length);
        let rel: Vec<bool> = (0..n).map(|i| self.basis.is_release(i)).collect();
        let keep = |i: usize, j: usize| !releases_only || rel[i] || rel[j];
        // The rows of (v, v′, w, w′, φ) at the tip.
        let mut rows = vec![vec![0.0; n]; crate::model::blade::TIP_DOFS];
        for (r, (f, k)) in rows.iter_mut().zip([(Field::V, 0), (Field::V, 1), (Field::W, 0), (Field::W, 1), (Field::Phi, 0)]) {
            if self.basis.field_row(f, k, l, r).is_err() {
                r.fill(0.0);
            }
        }
        let (mt, mut kt) = tip.matrices(&self.blade);
        let radius = tip.pull_radius(&self.blade);
        // BModes' tip mass is inertia only: no pull, no softening.
        let pull_scale = if tip.inertia_only {
            kt = [[0.0; crate::model::blade::TIP_DOFS]; crate::model::blade::TIP_DOFS];
            0.0
        } else {
            tip.mass
        };
        let pull: Vec<Vec<f64>> = [Field::V, Field::W].map(|f| self.pull_stiffness(f, l, radius)).into();
        for i in 0..n {
            for j in 0..n {
                if !keep(i, j) {
                    continue;
                }
                let (mut da, mut dc) = (0.0, 0.0);
                for (a, ra) in rows.iter().enumerate() {
                    if ra[i] == 0.0 {
                        continue;
                    }
                    for (b, rb) in rows.iter().enumerate() {
                        da += ra[i] * mt[a][b] * rb[j];
                        dc += ra[i] * kt[a][b] * rb[j];
                    }
                }
                self.a[(i, j)] += da;
                self.c2[(i, j)] += pull_scale * (pull[0][i * n + j] + pull[1][i * n + j]) + dc;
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
        crate::model::DofMap::of_kind(&self.basis, self.blade.kind)
    }

    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The same model at the rotor speed of `blade`, which is this model's
    /// blade but for `rotor_speed_rpm`: A, B, C0, C2 and the recovery do not
    /// depend on Ω (C = C0 + Ω²C2, Eq. 1), so only Ω changes, as a sweep
    /// over the rotor speed refills its rows. [`Self::new`] of that blade
    /// gives the same matrices, bit for bit.
    pub fn at_speed(&self, blade: &Blade) -> StructuralModel {
        StructuralModel { blade: blade.clone(), omega: blade.omega(), ..self.clone() }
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

    /// The stiffness per unit mass and per Ω² of a point mass at `x_m` moving
    /// in field `f` (v or w), N × N row-major: `P_f(x_m)` of
    /// [`Self::pull_stiffness`] at the radius `(e + x_m cos β) cos β`, minus
    /// `s sᵀ` (s the row of v at x_m) in the plane of rotation, or
    /// `sin²β s sᵀ` for w (β the precone). The one formula behind
    /// `mass M on v|w` ([`crate::constraints::assemble::add_condition`]);
    /// the blade's tip body adds the same pull (the `add_tip_mass` of [`Self::new`]).
    pub fn point_mass_stiffness(&self, f: Field, x_m: f64) -> Vec<f64> {
        let n = self.n();
        let (sb, cb) = self.blade.precone.sin_cos();
        // Its pull along the (preconed) blade axis, and its radial softening:
        // v moves it radially in full, w by −w sin β.
        let soft = match f {
            Field::V => 1.0,
            Field::W => sb * sb,
            Field::Phi | Field::U => 0.0,
        };
        let mut k = self.pull_stiffness(f, x_m, self.blade.radius(x_m) * cb);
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

    /// The pull of a point mass at `x_m` on the span inboard of it, per unit
    /// mass and per Ω², in field `f` (v or w): N × N row-major,
    /// `radius · P_f(x_m)` with
    ///
    /// ```text
    /// P_w(x_m) = ∫₀^{x_m} [ F_w′F_w′ᵀ − ẽ_t c (F_w″F_φᵀ + F_φF_w″ᵀ) ] dx
    /// P_v(x_m) = ∫₀^{x_m} [ F_v′F_v′ᵀ + ẽ_t s (F_v″F_φᵀ + F_φF_v″ᵀ) ] dx
    /// ```
    ///
    /// (ẽ_t = e_t − e_s, s, c = sin, cos θ_s at x). A point mass M at radius
    /// R pulls with `Ω² M R` on the span inboard of it; its energy
    /// `½ Ω² M R ∫₀^{x_m} w′² dx` is the point-mass analogue of the C2
    /// tension term `∫ T̂ F'F'ᵀ` (Eq. 1), and the second term is its share of
    /// the tension-centre coupling `−Ω² ∫ T̂ ẽ_t φ (c w″ − s v″)` (module docs).
    /// Gauss–Legendre of [`Self::quadrature_order`] points per interval: the
    /// basis is smooth, so this is converged as the model's own matrices are.
    pub fn pull_stiffness(&self, f: Field, x_m: f64, radius: f64) -> Vec<f64> {
        let n = self.n();
        let mut k = self.slope_gram(f, x_m);
        let coupled = f != Field::Phi && self.blade.has_tension_centre_offset() && !self.blade.bmodes_linear;
        if coupled {
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            self.gauss_to(x_m, true, |x, w| {
                let p = self.blade.props_at(x);
                let et = p.tension_centre_offset - p.shear_centre_offset;
                let (s_t, c_t) = p.structural_twist.sin_cos();
                let g = if f == Field::W { -et * c_t } else { et * s_t };
                if g == 0.0 || self.basis.field_row(f, 2, x, &mut a).is_err() || self.basis.field_row(Field::Phi, 0, x, &mut b).is_err() {
                    return;
                }
                for i in 0..n {
                    for j in 0..n {
                        k[i * n + j] += w * g * (a[i] * b[j] + b[i] * a[j]);
                    }
                }
            });
        }
        k.iter_mut().for_each(|v| *v *= radius);
        k
    }

    /// Gauss–Legendre nodes and weights of [`Self::quadrature_order`] points
    /// on `[0, x_m]`, split at the joints inboard of x_m (a slope jump is a
    /// kink there) and, when the integrand holds section properties
    /// (`with_stations`), at the blade's stations (their kinks), passed to
    /// `each(x, weight)`.
    fn gauss_to(&self, x_m: f64, with_stations: bool, mut each: impl FnMut(f64, f64)) {
        if x_m <= 0.0 {
            return;
        }
        let (gx, gw) = gauss_legendre(self.quadrature_order);
        let stations = if with_stations { self.blade.breakpoints() } else { Vec::new() };
        let mut bp: Vec<f64> = self.basis.releases().iter().map(|r| r.station).chain(stations).filter(|&a| a > 0.0 && a < x_m).collect();
        bp.push(0.0);
        bp.push(x_m);
        bp.sort_by(f64::total_cmp);
        bp.dedup();
        for win in bp.windows(2) {
            let (lo, hi) = (win[0], win[1]);
            let h = 0.5 * (hi - lo);
            for (&t, &wt) in gx.iter().zip(&gw) {
                each(lo + h * (t + 1.0), h * wt);
            }
        }
    }

    /// The slope Gram matrix `G_f(x_m) = ∫₀^{x_m} F_f′ F_f′ᵀ dx` of field
    /// `f` (N × N, row-major; zero outside f's block).
    pub fn slope_gram(&self, f: Field, x_m: f64) -> Vec<f64> {
        let n = self.n();
        let mut g = vec![0.0; n * n];
        let mut row = vec![0.0; n];
        self.gauss_to(x_m, false, |x, w| {
            if self.basis.field_row(f, 1, x, &mut row).is_err() {
                return;
            }
            for i in 0..n {
                if row[i] != 0.0 {
                    for j in 0..n {
                        g[i * n + j] += w * row[i] * row[j];
                    }
                }
            }
        });
        g
    }
}

/// The blade's tip functions ([`TipShapes`]): its stiffnesses
/// `EI_vv, EI_ww, GJ` at its stations.
fn tip_shapes(blade: &Blade) -> TipShapes {
    let x = blade.breakpoints();
    let e: Vec<[f64; 3]> = x
        .iter()
        .map(|&x| {
            let p = blade.props_at(x);
            let (vv, ww, _) = p.bending_stiffness();
            [vv, ww, p.torsion_stiffness]
        })
        .collect();
    TipShapes::new(x, &e)
}

/// F, F', F'' of every series at `x` into `ev[field][order][function]`.
fn eval_point(basis: &Basis, x: f64, ev: &mut [[[f64; Basis::MAX_SERIES_LEN]; 3]; 3]) {
    for f in Field::ALL {
        basis.eval_012(f, x, &mut ev[f as usize]);
    }
}

/// Copies the lower triangle of `m` onto the upper.
fn symmetrize_lower(m: &mut Mat<f64>) {
    for j in 0..m.ncols() {
        for i in 0..j {
            m[(i, j)] = m[(j, i)];
        }
    }
}

/// The energy densities of the blade at one point x (module docs): the one
/// formula behind the smooth matrices and a joint's border
/// ([`StructuralModel::with_joints`]).
struct Density {
    mass: f64,
    /// I_c + I_f.
    ip: f64,
    ei_vv: f64,
    ei_ww: f64,
    ei_vw: f64,
    gj: f64,
    /// T̂(x).
    tension: f64,
    /// Ω² zeroth-order coefficients of v, w and φ: −m, −m sin²β,
    /// (I_c − I_f) cos 2θ_i cos²β.
    z2: [f64; 3],
    /// m e_g sin θ_s, m e_g cos θ_s.
    meg_s: f64,
    meg_c: f64,
    /// T̂ ẽ_t sin θ_s, T̂ ẽ_t cos θ_s (ẽ_t = e_t − e_s).
    tet_s: f64,
    tet_c: f64,
    /// Radius e + x cos β.
    r: f64,
    /// No twist and no offset: the families do not couple.
    plain: bool,
}

impl Density {
    fn at(blade: &Blade, tension: &Tension, x: f64) -> Density {
        let p = blade.props_at(x);
        let (ei_vv, ei_ww, ei_vw) = p.bending_stiffness();
        let (s_s, c_s) = p.structural_twist.sin_cos();
        // Precone β: the flap direction leans towards the shaft by β, so w
        // moves a point radially by −w sin β (softening −m Ω² sin²β w²), and
        // the propeller moment acts about the leaning axis (cos²β).
        let (sb, cb) = blade.precone.sin_cos();
        let cos2i = (2.0 * p.inertial_twist).cos();
        let meg = p.mass * p.cg_offset;
        let t_hat = tension.at(x);
        let tet = if blade.bmodes_linear { 0.0 } else { t_hat * (p.tension_centre_offset - p.shear_centre_offset) };
        Density {
            mass: p.mass,
            ip: p.chordwise_inertia + p.flapwise_inertia,
            ei_vv,
            ei_ww,
            ei_vw,
            gj: p.torsion_stiffness,
            tension: t_hat,
            z2: [-p.mass, -p.mass * sb * sb, (p.chordwise_inertia - p.flapwise_inertia) * cos2i * cb * cb],
            meg_s: meg * s_s,
            meg_c: meg * c_s,
            tet_s: tet * s_s,
            tet_c: tet * c_s,
            r: blade.hub_radius + x * cb,
            plain: p.is_plain(),
        }
    }

    /// [`Self::pair`] for every pair of a function i of series `fi` (values
    /// `ei`: F, F′, F″, coordinates `ri`) and j of `fj` (`ej`, `rj`), fi
    /// after fj in [`Field::ALL`], added into `m` = [A, C0, C2]: all of the
    /// block for fi ≠ fj, its lower triangle (i ≥ j) for fi = fj. Each
    /// product keeps [`Self::pair`]'s order of operations, with the factors
    /// of one function taken once rather than once per pair, and the terms
    /// [`Self::pair`] gives as 0 not added (an entry they reach gets nothing
    /// else): the same sums, bit for bit, in loops the compiler vectorises
    /// (a 120-per-series build of the NREL 5MW blade: 6.4 s before).
    fn add_block(
        &self,
        wq: f64,
        (fi, ei, ri): (Field, &[[f64; Basis::MAX_SERIES_LEN]; 3], std::ops::Range<usize>),
        (fj, ej, rj): (Field, &[[f64; Basis::MAX_SERIES_LEN]; 3], std::ops::Range<usize>),
        m: [&mut Mat<f64>; 3],
        scratch: &mut [[f64; Basis::MAX_SERIES_LEN]; 4],
    ) {
        use Field::*;
        let [a, c0, c2] = m;
        let (ni, oi) = (ri.len(), ri.start);
        let (e0, e1, e2) = (&ei[0][..ni], &ei[1][..ni], &ei[2][..ni]);
        match (fi, fj) {
            (V, V) | (W, W) | (Phi, Phi) => {
                // pair(): A = ((wq·k_a)·Fᵢ)·Fⱼ, C0 = ((wq·k_0)·Fᵢ⁽ᵏ⁾)·Fⱼ⁽ᵏ⁾,
                // C2 = wq·((T·F′ᵢ)·F′ⱼ + (z·Fᵢ)·Fⱼ) (bending, k = 2), or
                // A, C0 with k = 1 and C2 = wq·((z·Fᵢ)·Fⱼ) (torsion).
                let bending = fi != Phi;
                let (k_a, k_0) = match fi {
                    V => (self.mass, self.ei_vv),
                    W => (self.mass, self.ei_ww),
                    _ => (self.ip, self.gj),
                };
                let (wa, w0, t, z) = (wq * k_a, wq * k_0, self.tension, self.z2[fi as usize]);
                let ek = if bending { e2 } else { e1 };
                let f = scratch;
                for i in 0..ni {
                    f[0][i] = wa * e0[i];
                    f[1][i] = w0 * ek[i];
                    f[2][i] = t * e1[i];
                    f[3][i] = z * e0[i];
                }
                for jj in 0..ni {
                    let (j0, j1, jk) = (ej[0][jj], ej[1][jj], if bending { ej[2][jj] } else { ej[1][jj] });
                    let j = oi + jj;
                    let rows = j..oi + ni;
                    let (fa, f0, ft, fz) = (&f[0][jj..ni], &f[1][jj..ni], &f[2][jj..ni], &f[3][jj..ni]);
                    for (v, x) in a.col_as_slice_mut(j)[rows.clone()].iter_mut().zip(fa) {
                        *v += x * j0;
                    }
                    for (v, x) in c0.col_as_slice_mut(j)[rows.clone()].iter_mut().zip(f0) {
                        *v += x * jk;
                    }
                    let col = &mut c2.col_as_slice_mut(j)[rows];
                    if bending {
                        for ((v, xt), xz) in col.iter_mut().zip(ft).zip(fz) {
                            *v += wq * (xt * j1 + xz * j0);
                        }
                    } else {
                        for (v, xz) in col.iter_mut().zip(fz) {
                            *v += wq * (xz * j0);
                        }
                    }
                }
            }
            // pair(W, V): C0 = ((wq·EI_vw)·w″ᵢ)·v″ⱼ.
            (W, V) => {
                let w = wq * self.ei_vw;
                let f = &mut scratch[0];
                for i in 0..ni {
                    f[i] = w * e2[i];
                }
                for (jj, j) in rj.enumerate() {
                    let j2 = ej[2][jj];
                    for (v, x) in c0.col_as_slice_mut(j)[ri.clone()].iter_mut().zip(&f[..ni]) {
                        *v += x * j2;
                    }
                }
            }
            // pair(Phi, V): A = −(((wq·m e_g s)·vⱼ)·φᵢ),
            // C2 = (wq·(m e_g s·(vⱼ − r v′ⱼ) + T̂ẽ_t s·v″ⱼ))·φᵢ.
            (Phi, V) => {
                for (jj, j) in rj.enumerate() {
                    let (j0, j1, j2) = (ej[0][jj], ej[1][jj], ej[2][jj]);
                    let sa = wq * self.meg_s * j0;
                    let s2 = wq * (self.meg_s * (j0 - self.r * j1) + self.tet_s * j2);
                    for (v, x) in a.col_as_slice_mut(j)[ri.clone()].iter_mut().zip(e0) {
                        *v += -(sa * x);
                    }
                    for (v, x) in c2.col_as_slice_mut(j)[ri.clone()].iter_mut().zip(e0) {
                        *v += s2 * x;
                    }
                }
            }
            // pair(Phi, W): A = ((wq·m e_g c)·wⱼ)·φᵢ,
            // C2 = (wq·((m e_g c·r)·w′ⱼ − T̂ẽ_t c·w″ⱼ))·φᵢ.
            (Phi, W) => {
                for (jj, j) in rj.enumerate() {
                    let (j0, j1, j2) = (ej[0][jj], ej[1][jj], ej[2][jj]);
                    let sa = wq * self.meg_c * j0;
                    let s2 = wq * (self.meg_c * self.r * j1 - self.tet_c * j2);
                    for (v, x) in a.col_as_slice_mut(j)[ri.clone()].iter_mut().zip(e0) {
                        *v += sa * x;
                    }
                    for (v, x) in c2.col_as_slice_mut(j)[ri.clone()].iter_mut().zip(e0) {
                        *v += s2 * x;
                    }
                }
            }
            _ => {
                // Any other order: pair() itself, entry by entry.
                for (jj, j) in rj.enumerate() {
                    let lo = if fi == fj { jj } else { 0 };
                    for (ii, i) in ri.clone().enumerate().skip(lo) {
                        let [da, d0, d2] = self.pair(wq, fi, [ei[0][ii], ei[1][ii], ei[2][ii]], fj, [ej[0][jj], ej[1][jj], ej[2][jj]]);
                        a[(i, j)] += da;
                        c0[(i, j)] += d0;
                        c2[(i, j)] += d2;
                    }
                }
            }
        }
    }

    /// (A, C0, C2) densities of the pair of shape functions `i` (series
    /// `fi`, values `[F, F', F'']`) and `j`, times the weight `wq`.
    #[inline]
    fn pair(&self, wq: f64, fi: Field, i: [f64; 3], fj: Field, j: [f64; 3]) -> [f64; 3] {
        use Field::*;
        match (fi, fj) {
            (V, V) | (W, W) => {
                let ei = if fi == V { self.ei_vv } else { self.ei_ww };
                [
                    wq * self.mass * i[0] * j[0],
                    wq * ei * i[2] * j[2],
                    wq * (self.tension * i[1] * j[1] + self.z2[fi as usize] * i[0] * j[0]),
                ]
            }
            (Phi, Phi) => [wq * self.ip * i[0] * j[0], wq * self.gj * i[1] * j[1], wq * (self.z2[2] * i[0] * j[0])],
            // ∫ EI_vw v'' w''.
            (W, V) => [0.0, wq * self.ei_vw * i[2] * j[2], 0.0],
            (V, W) => self.pair(wq, W, j, V, i),
            // T: −m e_g sinθ_s v̇ φ̇;  U/Ω²: m e_g sinθ_s (v − r v') φ + T̂ ẽ_t sinθ_s v'' φ.
            (Phi, V) => [-(wq * self.meg_s * j[0] * i[0]), 0.0, wq * (self.meg_s * (j[0] - self.r * j[1]) + self.tet_s * j[2]) * i[0]],
            (V, Phi) => self.pair(wq, Phi, j, V, i),
            // T: +m e_g cosθ_s ẇ φ̇;  U/Ω²: m e_g cosθ_s r w' φ − T̂ ẽ_t cosθ_s w'' φ.
            (Phi, W) => [wq * self.meg_c * j[0] * i[0], 0.0, wq * (self.meg_c * self.r * j[1] - self.tet_c * j[2]) * i[0]],
            (W, Phi) => self.pair(wq, Phi, j, W, i),
            // The axial field is not in Field::ALL: its energies are
            // crate::model::axial's.
            (U, _) | (_, U) => [0.0; 3],
        }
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
