//! Blade description: geometry, rotor speed, section properties and the
//! generalized-coordinate counts (paper Sec. IV.A).
//!
//! Units are SI throughout. Section properties may be uniform (`[section]`) or
//! tabulated at stations and interpolated piecewise-linearly.

use serde::{Deserialize, Serialize};

/// Cross-section properties at one spanwise station (SI units).
///
/// The last five fields describe a twisted section with offsets (all zero on
/// a straight, untwisted blade with the centre of mass on the elastic axis;
/// see docs/blade.md, "Pretwist and offsets"). Angles are in radians here
/// (the blade file takes degrees), measured about +x in the sense of φ, from
/// the v (lag, in-plane) axis towards w (flap). Offsets are in metres along
/// the chord, positive towards the leading edge (+v at zero twist).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SectionProps {
    /// EI flap, bending about the chord line, `w''` (N m^2).
    pub flap_stiffness: f64,
    /// EI lead-lag, `v''` (N m^2), about the tension centre: the axis the
    /// inextensional section bends about edgewise. (The BModes reader
    /// refers `edge_stff`, given about the shear centre, to it.)
    pub lag_stiffness: f64,
    /// GJ (N m^2).
    pub torsion_stiffness: f64,
    /// Mass per unit length (kg/m).
    pub mass: f64,
    /// MI_yy, chordwise mass moment of inertia per unit length (kg m).
    pub chordwise_inertia: f64,
    /// MI_zz, flapwise mass moment of inertia per unit length (kg m).
    pub flapwise_inertia: f64,
    /// θ_s, structural twist (rad): the angle of the principal bending axis
    /// of `lag_stiffness` from the v axis. `lag_stiffness` and
    /// `flap_stiffness` are the principal values.
    #[serde(default)]
    pub structural_twist: f64,
    /// θ_i, inertial twist (rad): the angle of the principal axis of
    /// `chordwise_inertia` from the v axis.
    #[serde(default)]
    pub inertial_twist: f64,
    /// e_g, centre-of-mass offset from the elastic axis along the chord (m).
    /// The inertias are about the elastic axis (they include m e_g²), as in
    /// BModes.
    #[serde(default)]
    pub cg_offset: f64,
    /// e_t, tension-centre offset along the chord (m), from the reference
    /// axis as BModes gives it. The centrifugal tension couples torsion with
    /// bending through `e_t − e_s` (docs/blade.md, "Pretwist and offsets").
    #[serde(default)]
    pub tension_centre_offset: f64,
    /// e_s, shear-centre offset along the chord (m), from the reference
    /// axis: it enters only through `e_t − e_s`, as in BModes (whose other
    /// use of it, the edgewise stiffness about the tension centre, the
    /// reader folds into `lag_stiffness`; docs/blade.md, "Offsets as BModes
    /// defines them").
    #[serde(default)]
    pub shear_centre_offset: f64,
    /// EA, axial stiffness (N), acting at the tension centre; 0 (the
    /// default) for an inextensional blade. Where the tension centre is off
    /// the shear centre, a positive EA gives the blade its axial field u
    /// (docs/blade.md, "Offsets as BModes defines them"); elsewhere it is
    /// not used.
    #[serde(default)]
    pub axial_stiffness: f64,
}

impl SectionProps {
    /// True when the section is straight, untwisted and has no offsets.
    pub fn is_plain(&self) -> bool {
        self.structural_twist == 0.0
            && self.inertial_twist == 0.0
            && self.cg_offset == 0.0
            && self.tension_centre_offset == 0.0
            && self.shear_centre_offset == 0.0
    }

    /// Bending stiffnesses in the blade's (v, w) axes, the principal values
    /// rotated by θ_s:
    /// `(EI_vv, EI_ww, EI_vw) = (EI_lag c² + EI_flap s², EI_lag s² + EI_flap c², (EI_lag − EI_flap) s c)`.
    pub fn bending_stiffness(&self) -> (f64, f64, f64) {
        let (s, c) = self.structural_twist.sin_cos();
        let (el, ef) = (self.lag_stiffness, self.flap_stiffness);
        (el * c * c + ef * s * s, el * s * s + ef * c * c, (el - ef) * s * c)
    }

    /// Piecewise-linear interpolation between two stations' properties.
    pub fn lerp(&self, other: &SectionProps, t: f64) -> SectionProps {
        let l = |a: f64, b: f64| a + (b - a) * t;
        SectionProps {
            flap_stiffness: l(self.flap_stiffness, other.flap_stiffness),
            lag_stiffness: l(self.lag_stiffness, other.lag_stiffness),
            torsion_stiffness: l(self.torsion_stiffness, other.torsion_stiffness),
            mass: l(self.mass, other.mass),
            chordwise_inertia: l(self.chordwise_inertia, other.chordwise_inertia),
            flapwise_inertia: l(self.flapwise_inertia, other.flapwise_inertia),
            structural_twist: l(self.structural_twist, other.structural_twist),
            inertial_twist: l(self.inertial_twist, other.inertial_twist),
            cg_offset: l(self.cg_offset, other.cg_offset),
            tension_centre_offset: l(self.tension_centre_offset, other.tension_centre_offset),
            shear_centre_offset: l(self.shear_centre_offset, other.shear_centre_offset),
            axial_stiffness: l(self.axial_stiffness, other.axial_stiffness),
        }
    }
}

/// One tabulated station: spanwise position `x` (m from the blade root) and
/// its properties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Station {
    pub x: f64,
    pub props: SectionProps,
}

/// Section properties along the span.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Sections {
    Uniform(SectionProps),
    /// Increasing stations covering `[0, L]`, piecewise-linear in between.
    Tabulated(Vec<Station>),
}

/// Generalized-coordinate counts per series (Eqs. 9, 19).
///
/// `lag` and `flap` count `x` plus the cantilever modes; the root translation
/// (the constant term) is not counted and is added only when
/// `root_translation` is true. `torsion` counts the rigid `1` plus the
/// cantilever torsion modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Coordinates {
    pub lag: usize,
    pub flap: usize,
    pub torsion: usize,
    pub root_translation: bool,
}

impl Coordinates {
    /// Largest count accepted per series.
    pub const MAX_PER_SERIES: usize = 120;

    /// Five coordinates in each series, as in the paper's examples.
    pub fn paper() -> Self {
        Coordinates { lag: 5, flap: 5, torsion: 5, root_translation: false }
    }

    /// Same count `n` in every series.
    pub fn uniform(n: usize) -> Self {
        Coordinates { lag: n, flap: n, torsion: n, root_translation: false }
    }

    /// Number of entries of the v series in q (Eq. 10).
    pub fn n_v(&self) -> usize {
        self.lag + usize::from(self.root_translation)
    }
    /// Number of entries of the w series in q.
    pub fn n_w(&self) -> usize {
        self.flap + usize::from(self.root_translation)
    }
    /// Number of entries of the phi series in q.
    pub fn n_phi(&self) -> usize {
        self.torsion
    }
    /// N, the order of q.
    pub fn total(&self) -> usize {
        self.n_v() + self.n_w() + self.n_phi()
    }
}

/// The tip body at x = L: the data of BModes' tip-mass block (docs/blade.md,
/// "Point masses in rotation"). Part of the blade: it enters \[A\] and C2 of
/// Eq. (1) (see [`crate::model::structural`]).
///
/// The body is rigid and fixed to the tip section. Its centre of mass sits
/// at `(d, e_v, e_w)` from the tip of the elastic axis, in the blade's
/// (x, v, w) axes at rest (`cm_axial`, `cm_offset`, `cm_flap_offset`); its
/// own inertias about that centre are about the same axes. A body with any
/// offset or rotary inertia needs a moment and a torque at the free tip, so
/// the basis then gets its tip functions
/// ([`crate::model::basis::Basis::with_tip_functions`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TipMass {
    /// M (kg): inertia in v and w, centrifugal tension Ω² M (e + L + d) along
    /// the span, in-plane softening.
    pub mass: f64,
    /// e_v (m): centre of mass ahead of the elastic axis along v (the chord
    /// at zero twist).
    #[serde(default)]
    pub cm_offset: f64,
    /// e_w (m): centre of mass off the elastic axis along w (flapwise).
    #[serde(default)]
    pub cm_flap_offset: f64,
    /// d (m): centre of mass beyond the tip along the blade axis.
    #[serde(default)]
    pub cm_axial: f64,
    /// J_p (kg m²): about the x axis through the centre of mass (turns with φ).
    #[serde(default)]
    pub pitch_inertia: f64,
    /// J_f (kg m²): about the v axis (turns with the flap slope w′).
    #[serde(default)]
    pub flap_inertia: f64,
    /// J_l (kg m²): about the w axis (turns with the lag slope v′).
    #[serde(default)]
    pub lag_inertia: f64,
    /// The products of inertia as the cross terms of the body's rotary
    /// kinetic energy `T ⊃ P_lf v̇′ẇ′ + P_lp v̇′φ̇ + P_fp ẇ′φ̇` (kg m²): the
    /// entries (v′, w′), (v′, φ), (w′, φ) of [`TipMass::matrices`]' M_t.
    /// Only a body that does not rotate (a tower's top, [`Blade::kind`])
    /// has them: their centrifugal terms are not modelled.
    #[serde(default)]
    pub products: [f64; 3],
    /// BModes' tip mass: it enters only \[A\] (no centrifugal tension on the
    /// span, in-plane softening or propeller moment), as BModes' and
    /// pyBmodes' element has it; what [`crate::model::io::ReadOptions::bmodes_compat`]
    /// reads, to reproduce an old deck's numbers. Off by default: the body
    /// in rotation is modelled in full.
    #[serde(default)]
    pub inertia_only: bool,
}

/// Index of v, v′, w, w′, φ at the tip in [`TipMass::matrices`].
pub const TIP_DOFS: usize = 5;

impl TipMass {
    /// True for a point mass on the elastic axis (no offset, no rotary
    /// inertia): no tip moment, no tip functions.
    pub fn is_point(&self) -> bool {
        self.cm_offset == 0.0
            && self.cm_flap_offset == 0.0
            && self.cm_axial == 0.0
            && self.pitch_inertia == 0.0
            && self.flap_inertia == 0.0
            && self.lag_inertia == 0.0
            && self.products == [0.0; 3]
    }

    /// `R_t cos β`: the radius of the body's centre of mass from the shaft
    /// times the cosine of the precone β, with `R_t = e + (L + d) cos β`. The
    /// body pulls on the whole span with `Ω² M R_t cos β` (the axial share of
    /// its centrifugal force).
    pub fn pull_radius(&self, blade: &Blade) -> f64 {
        let cb = blade.precone.cos();
        (blade.hub_radius + (blade.length + self.cm_axial) * cb) * cb
    }

    /// The body's mass matrix and its stiffness per Ω² over the tip
    /// kinematics `t = (v, v′, w, w′, φ)` at x = L, without the tension it
    /// puts on the span (the `Ω² M R_t G(L)` of
    /// [`crate::model::structural::StructuralModel::pull_stiffness`]):
    /// `T = ½ ṫᵀ M_t ṫ`, `U = ½ Ω² tᵀ K_t t`.
    ///
    /// The centre of mass of a body fixed to the tip section moves by
    /// `(−e_v v′ − e_w w′, v + d v′ − e_w φ, w + d w′ + e_v φ)` to first order
    /// (the section turns by φ about x, then by the slopes), so
    ///
    /// ```text
    /// M_t = M (a aᵀ + b bᵀ + c cᵀ) + diag(0, J_l, 0, J_f, J_p),
    ///       a = (0, e_v, 0, e_w, 0), b = (1, d, 0, 0, −e_w), c = (0, 0, 1, d, e_v)
    /// ```
    ///
    /// and its centrifugal potential `−½ Ω² M (X² + Y²)`, to second order,
    /// with `R_t = e + L + d`, plus the propeller moment of its inertias
    /// `−½ Ω² ẑᵀ R J Rᵀ ẑ` (ẑ the shaft axis), gives
    ///
    /// ```text
    /// tᵀK_t t = −M (bᵀt)² − M sin²β w²
    ///          + M R_t d (v′² + w′²) + 2 M R_t (e_v w′ − e_w v′) φ − M e_v e_w v′w′
    ///          − M e_w² w′² + M e_v² φ² + (J_l − J_p) w′² + (J_l − J_f) φ²
    /// ```
    ///
    /// (the e_v² v′² terms of X² and Y² cancel). A point mass keeps
    /// only `−M (v² + sin²β w²)`. Offsets and rotary inertias with a precone
    /// are refused on input, so the terms beyond the point mass are those of
    /// β = 0 (docs/blade.md, "Point masses in rotation").
    pub fn matrices(&self, blade: &Blade) -> ([[f64; TIP_DOFS]; TIP_DOFS], [[f64; TIP_DOFS]; TIP_DOFS]) {
        let m = self.mass;
        let (ev, ew, d) = (self.cm_offset, self.cm_flap_offset, self.cm_axial);
        let a = [0.0, ev, 0.0, ew, 0.0];
        let b = [1.0, d, 0.0, 0.0, -ew];
        let c = [0.0, 0.0, 1.0, d, ev];
        let mut mt = [[0.0; TIP_DOFS]; TIP_DOFS];
        let mut kt = [[0.0; TIP_DOFS]; TIP_DOFS];
        let sin2 = blade.precone.sin().powi(2);
        for i in 0..TIP_DOFS {
            for j in 0..TIP_DOFS {
                mt[i][j] = m * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j]);
                kt[i][j] = -m * b[i] * b[j];
            }
        }
        mt[1][1] += self.lag_inertia;
        mt[3][3] += self.flap_inertia;
        mt[4][4] += self.pitch_inertia;
        for ((i, j), p) in [(1, 3), (1, 4), (3, 4)].into_iter().zip(self.products) {
            mt[i][j] += p;
            mt[j][i] += p;
        }
        kt[2][2] -= m * sin2;
        if !self.is_point() {
            let rt = blade.hub_radius + blade.length + d;
            let (vp, wp, phi) = (1, 3, 4);
            let mut add = |i: usize, j: usize, x: f64| {
                kt[i][j] += x;
                if i != j {
                    kt[j][i] += x;
                }
            };
            add(vp, vp, m * rt * d);
            add(wp, wp, m * rt * d - m * ew * ew + self.lag_inertia - self.pitch_inertia);
            add(wp, phi, m * rt * ev);
            add(vp, phi, -m * rt * ew);
            add(vp, wp, -0.5 * m * ev * ew);
            add(phi, phi, m * ev * ev + self.lag_inertia - self.flap_inertia);
        }
        (mt, kt)
    }
}

/// A rotor blade: the data behind Eq. (1)'s \[A\], \[B\], \[C\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Blade {
    /// L (m).
    pub length: f64,
    /// Rotor speed (rpm).
    pub rotor_speed_rpm: f64,
    /// Radius of the blade's x = 0 from the shaft, e (m).
    pub hub_radius: f64,
    pub sections: Sections,
    pub coordinates: Coordinates,
    /// The tip body (zero by default): a tower's top body.
    #[serde(default)]
    pub tip_mass: TipMass,
    /// A blade, or a tower: a beam that does not rotate, whose v is
    /// fore-aft and w side-side, named so in every output
    /// ([`crate::model::ComponentKind::family_name`]). A tower's rotor speed
    /// and precone are 0.
    #[serde(default)]
    pub kind: crate::model::ComponentKind,
    /// β_p, the precone (rad): the blade axis leans out of the plane of
    /// rotation by β_p, so a point at x is at radius `e + x cos β_p` from the
    /// shaft ([`Blade::radius`]). See docs/blade.md, "Precone".
    #[serde(default)]
    pub precone: f64,
    /// Structural damping of the blade's own cantilever modes, as ElastoDyn
    /// applies it ([`StructuralDamping`]; none by default).
    #[serde(default)]
    pub structural_damping: StructuralDamping,
    /// BModes' linear beam: without the Hodges–Dowell T·e_A coupling of a
    /// tension centre off the shear centre (C2's `−∫ T̂ ẽ_t φ (c w″ − s v″)`
    /// and a point mass's share of it, [`crate::model::structural`]), which
    /// BModes' model leaves out. Set by the BModes reader's compat reading
    /// ([`crate::model::io::ReadOptions::bmodes_compat`]); off by default.
    #[serde(default)]
    pub bmodes_linear: bool,
    /// Rotary inertias interpolated per unit mass between stations, as BModes
    /// and pyBmodes do: `I(x) = m(x) · lerp(I/m)` (BModes interpolates the
    /// squared radii of gyration `sq_km = I/m` and the mass, each linearly),
    /// not `lerp(I)`. The two readings of one table are two blades: on
    /// CertTest Test01 they differ by 2–3e-3 in the torsion modes. Set by the
    /// BModes reader's compat reading; off by default.
    #[serde(default)]
    pub inertia_per_mass: bool,
}

/// Structural damping as ElastoDyn applies it: ratios of critical damping
/// of the blade's own non-rotating cantilever modes, flap modes 1, 2, …
/// and edge (lag) modes 1, 2, … (docs/blade.md, "Structural damping";
/// [`crate::model::damping`]). ElastoDyn's `BldFlDmp(k)` and `BldEdDmp(k)`
/// are these in percent.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StructuralDamping {
    pub flap: Vec<f64>,
    pub edge: Vec<f64>,
}

impl StructuralDamping {
    /// True when no mode is damped.
    pub fn is_none(&self) -> bool {
        self.flap.iter().chain(&self.edge).all(|&z| z == 0.0)
    }
}

impl Blade {
    /// The paper's sample blade (Sec. IV.A): uniform, 286 rpm, five coordinates
    /// in each series, no root translation.
    pub fn paper_sample() -> Blade {
        Blade {
            length: 7.4676,
            rotor_speed_rpm: 286.0,
            hub_radius: 0.0,
            sections: Sections::Uniform(SectionProps {
                flap_stiffness: 8.3225e4,
                lag_stiffness: 1.7506e6,
                torsion_stiffness: 7.1746e4,
                mass: 14.341,
                chordwise_inertia: 0.17682,
                flapwise_inertia: 0.00842,
                ..SectionProps::default()
            }),
            coordinates: Coordinates::paper(),
            tip_mass: TipMass::default(),
            precone: 0.0,
            structural_damping: StructuralDamping::default(),
            kind: crate::model::ComponentKind::Blade,
            bmodes_linear: false,
            inertia_per_mass: false,
        }
    }

    /// Radius from the shaft of the blade axis at x: `e + x cos β_p`.
    pub fn radius(&self, x: f64) -> f64 {
        self.hub_radius + x * self.precone.cos()
    }

    /// Rotor speed Omega in rad/s.
    pub fn omega(&self) -> f64 {
        self.rotor_speed_rpm * std::f64::consts::PI / 30.0
    }

    /// Section properties at `x` (clamped to `[0, L]`).
    pub fn props_at(&self, x: f64) -> SectionProps {
        match &self.sections {
            Sections::Uniform(p) => *p,
            Sections::Tabulated(st) => {
                let x = x.clamp(st[0].x, st[st.len() - 1].x);
                // First station with s.x >= x, by bisection: a linear scan here
                // made model assembly quadratic in the station count (one call
                // per quadrature point, and the points grow with the stations).
                let i = match st.partition_point(|s| s.x < x) {
                    0 => return st[0].props,
                    i if i == st.len() => return st[0].props,
                    i => i,
                };
                let (a, b) = (&st[i - 1], &st[i]);
                let t = if b.x > a.x { (x - a.x) / (b.x - a.x) } else { 1.0 };
                let mut p = a.props.lerp(&b.props, t);
                if self.inertia_per_mass && a.props.mass > 0.0 && b.props.mass > 0.0 {
                    // I(x) = m(x) · lerp(I/m) ([`Blade::inertia_per_mass`]).
                    let per_mass = |f: fn(&SectionProps) -> f64| {
                        p.mass * (f(&a.props) / a.props.mass + (f(&b.props) / b.props.mass - f(&a.props) / a.props.mass) * t)
                    };
                    p.chordwise_inertia = per_mass(|s| s.chordwise_inertia);
                    p.flapwise_inertia = per_mass(|s| s.flapwise_inertia);
                }
                p
            }
        }
    }

    /// True when every section is straight, untwisted and without offsets
    /// ([`SectionProps::is_plain`]): lag, flap and torsion then decouple.
    pub fn is_plain(&self) -> bool {
        match &self.sections {
            Sections::Uniform(p) => p.is_plain(),
            Sections::Tabulated(st) => st.iter().all(|s| s.props.is_plain()),
        }
    }

    /// The largest |value| of a section property over the stations (of the
    /// one section of a uniform blade).
    pub fn largest(&self, get: impl Fn(&SectionProps) -> f64) -> f64 {
        match &self.sections {
            Sections::Uniform(p) => get(p).abs(),
            Sections::Tabulated(st) => st.iter().map(|s| get(&s.props).abs()).fold(0.0, f64::max),
        }
    }

    /// True when some section has its tension centre off its shear centre
    /// (e_t ≠ e_s): the centrifugal tension then couples torsion with
    /// bending (docs/blade.md, "Pretwist and offsets").
    pub fn has_tension_centre_offset(&self) -> bool {
        self.largest(|p| p.tension_centre_offset - p.shear_centre_offset) != 0.0
    }

    /// True when the blade stretches: it has an axial stiffness
    /// ([`SectionProps::axial_stiffness`]) and some section has its tension
    /// centre off its shear centre, so the axial motion u couples with
    /// edgewise bending, or it is a tower, whose axial motion couples with
    /// bending through its top body's offset and has modes of its own (as in
    /// BModes' tower element); the model then carries u as a family of
    /// coordinates ([`crate::model::basis::Basis::with_axial`]).
    pub fn has_axial_field(&self) -> bool {
        (self.has_tension_centre_offset() || self.kind == crate::model::ComponentKind::Tower) && self.largest(|p| p.axial_stiffness) > 0.0
    }

    /// Interval end points over which properties are smooth (for per-interval
    /// quadrature): `[0, L]` for a uniform blade, the stations otherwise.
    pub fn breakpoints(&self) -> Vec<f64> {
        match &self.sections {
            Sections::Uniform(_) => vec![0.0, self.length],
            Sections::Tabulated(st) => st.iter().map(|s| s.x).collect(),
        }
    }

    /// The same blade with other coordinate counts.
    pub fn with_coordinates(&self, c: Coordinates) -> Blade {
        Blade { coordinates: c, ..self.clone() }
    }

    /// The same blade at another rotor speed (rpm).
    pub fn with_rpm(&self, rpm: f64) -> Blade {
        Blade { rotor_speed_rpm: rpm, ..self.clone() }
    }
}

/// Section and rotor symbols at one spanwise position, as used in constraint
/// expressions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BladeSymbols {
    /// Blade length L (m).
    pub l: f64,
    /// Rotor speed Ω (rad/s).
    pub omega: f64,
    /// EI flap (N m^2).
    pub ei_flap: f64,
    /// EI lag (N m^2).
    pub ei_lag: f64,
    /// GJ (N m^2).
    pub gj: f64,
    /// Mass per unit length m (kg/m).
    pub m: f64,
    /// I_chord = MI_yy, chordwise mass moment of inertia (kg m).
    pub i_chord: f64,
    /// I_flap = MI_zz, flapwise mass moment of inertia (kg m).
    pub i_flap: f64,
}

impl Blade {
    /// Symbols (L, Ω and the section properties) at `x`.
    pub fn symbols_at(&self, x: f64) -> BladeSymbols {
        let p = self.props_at(x);
        BladeSymbols {
            l: self.length,
            omega: self.omega(),
            ei_flap: p.flap_stiffness,
            ei_lag: p.lag_stiffness,
            gj: p.torsion_stiffness,
            m: p.mass,
            i_chord: p.chordwise_inertia,
            i_flap: p.flapwise_inertia,
        }
    }

    /// Parses a blade description (TOML; format in the crate docs and
    /// `examples/blades/`). Every error carries the key path and a source
    /// location; input never panics.
    pub fn from_toml_str(src: &str) -> Result<Blade, BladeError> {
        crate::model::io::parse_toml(src)
    }

    /// Reads and parses a blade file. I/O errors have no location (`line = 0`).
    pub fn from_path(p: &std::path::Path) -> Result<Blade, BladeError> {
        let src = std::fs::read_to_string(p).map_err(|e| BladeError::io(p, &e))?;
        Blade::from_toml_str(&src)
    }
}

/// Category of a [`BladeError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BladeErrorKind {
    /// The file could not be read.
    Io,
    /// TOML syntax error.
    Syntax,
    /// A key the format does not know.
    UnknownKey,
    /// A required key is absent.
    MissingKey,
    /// A value of the wrong TOML type.
    WrongType,
    /// NaN or infinity.
    NonFinite,
    /// A value outside its allowed range (non-positive stiffness, …).
    OutOfRange,
    /// `chordwise_inertia < flapwise_inertia`.
    InertiaOrder,
    /// Stations not increasing or not covering `[0, L]`.
    Stations,
    /// A property auxblade does not model, given nonzero.
    NotModelled,
}

/// An error in a blade description, located in the source.
///
/// `Display` is `LINE:COL: key `path`: message` (the CLI prefixes the file
/// name), followed by `; hint: …` when there is a hint.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct BladeError {
    pub kind: BladeErrorKind,
    pub message: Box<str>,
    /// Key path, e.g. `section.mass`, `station[2].x`; empty for syntax errors.
    pub key: String,
    /// 1-based line (0 when there is no location, e.g. I/O errors).
    pub line: u32,
    /// 1-based column (in characters).
    pub col: u32,
    /// Byte range into the source.
    pub span: Option<std::ops::Range<usize>>,
    /// Extra explanation, if any.
    pub hint: Option<String>,
    /// Fields that, dropped on request ([`crate::model::io::ReadOptions::ignore`]),
    /// would let the file through with warnings: the front end names the
    /// way to ask ([`crate::front::problem::blade_hint`]). Boxed: most
    /// errors have none, and the error stays small.
    pub ignore: Option<Box<Vec<String>>>,
    /// The file the location refers to, when it is not the file that was
    /// read (a BModes section-property file, an ElastoDyn blade file).
    pub file: Option<Box<std::path::PathBuf>>,
}

impl BladeError {
    /// The fields of [`Self::ignore`] (none for most errors).
    pub fn ignorable(&self) -> &[String] {
        self.ignore.as_deref().map_or(&[], Vec::as_slice)
    }

    /// An error of `kind` on `key` (empty for a syntax error), with no
    /// place yet ([`Self::at`]), hint or file: the one constructor every
    /// reader uses.
    pub fn new(kind: BladeErrorKind, key: impl Into<String>, message: impl Into<String>) -> BladeError {
        BladeError {
            kind,
            message: message.into().into_boxed_str(),
            key: key.into(),
            line: 0,
            col: 0,
            span: None,
            hint: None,
            ignore: None,
            file: None,
        }
    }

    /// The error at 1-based `line` and `col` (in characters), byte range `span`.
    pub fn at(self, line: usize, col: usize, span: std::ops::Range<usize>) -> BladeError {
        BladeError { line: line as u32, col: col as u32, span: Some(span), ..self }
    }

    /// The error with a hint.
    pub fn with_hint(self, hint: Option<String>) -> BladeError {
        BladeError { hint, ..self }
    }

    /// The error located in `file`, a file other than the one read (None:
    /// the file read).
    pub fn in_file(self, file: Option<std::path::PathBuf>) -> BladeError {
        BladeError { file: file.map(Box::new), ..self }
    }

    /// A file that could not be read: no location (`line = 0`), the file named.
    pub fn io(p: &std::path::Path, e: &std::io::Error) -> BladeError {
        BladeError::new(BladeErrorKind::Io, "", format!("cannot read {}: {e}", p.display())).in_file(Some(p.to_path_buf()))
    }
}

impl std::fmt::Display for BladeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(f, "{}:{}: ", self.line, self.col)?;
        }
        if !self.key.is_empty() {
            write!(f, "key `{}`: ", self.key)?;
        }
        f.write_str(&self.message)?;
        if let Some(h) = &self.hint {
            write!(f, "; hint: {h}")?;
        }
        Ok(())
    }
}
