//! Physical mode shapes along the span: v, w, φ and the moments M_eta,
//! M_zeta, M_x of a mode, recovered from q with the same rows the
//! conditions use (Eqs. 9, 11–14).
//!
//! # Normalisation and complex shapes
//!
//! A mode is the eigenpair `(s, q)` of the constrained system, scaled by
//! [`crate::modal::Mode::q`]'s rule: the largest `|q_i|` is real and equal to 1.
//! Each field is the complex row product `u(x) = r(x)ᵀ q` (`r` the field or
//! resultant row of Eq. 9 or Eq. 14), and the blade moves as
//!
//! ```text
//! u(x, t) = Re[ u(x) e^{s t} ] = Re[(u_re + i u_im) e^{s t}]
//! ```
//!
//! An undamped mode has `u_im = 0` to rounding and `u_re` is its shape. A damped
//! mode has a phase that varies along the span; it is given as real and
//! imaginary parts ([`ShapeForm::ReIm`]) or as amplitude `|u|` and phase
//! `arg u` in degrees ([`ShapeForm::AmpPhase`]). Values are in m (v, w), rad (φ)
//! and N m (moments) for the mode so scaled: the largest generalized coordinate
//! is 1 rad for a rigid rotation or 1 m for a cantilever-mode amplitude.
//!
//! [`normalize`] rescales a shape ([`Normalize`]: the dominant family's tip
//! or largest displacement 1, or unit modal mass conj(q)ᵀ A q,
//! [`modal_mass`]), and [`participation`] gives each family's participation
//! factor and effective mass. Besides v, w, φ and the moments, a shape has the slopes
//! v′, w′, curvatures v″, w″ and twist rate φ′, from the same rows (Eq. 9)
//! at derivative orders 1 and 2.
//!
//! [`Shape::columns`] is the one list of column names and units; the CLI's CSV
//! header and JSON keys both come from it.

use crate::modal::Mode;
use crate::model::basis::{Field, Side};
use crate::model::recovery::Resultant;
use crate::model::structural::StructuralModel;
use faer::c64;

/// Complex values of the fields at each station: displacements,
/// resultants, slopes and curvatures.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Fields {
    pub v: Vec<c64>,
    pub w: Vec<c64>,
    pub phi: Vec<c64>,
    pub m_eta: Vec<c64>,
    pub m_zeta: Vec<c64>,
    pub m_x: Vec<c64>,
    /// v′, w′ (rad), v″, w″ (1/m), φ′ (rad/m).
    pub dv_dx: Vec<c64>,
    pub dw_dx: Vec<c64>,
    pub d2v_dx2: Vec<c64>,
    pub d2w_dx2: Vec<c64>,
    pub dphi_dx: Vec<c64>,
}

/// How a shape is scaled (`--normalize`): the eigenvector's own rule (the
/// largest generalized coordinate real and 1), the dominant family's
/// displacement at the tip 1, its largest displacement along the span 1,
/// or the modal mass q̄ᵀ A q 1 (kg for a displacement, kg m² for a
/// rotation, in q's units).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Normalize {
    #[default]
    Coordinate,
    Tip,
    Max,
    Mass,
}

/// Shape of one mode at evenly spaced stations from root to tip.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Stations (m).
    pub x: Vec<f64>,
    /// The side of a joint each station is taken on: `Some` at a joint's
    /// station (inboard, then outboard, at the same x), `None` elsewhere.
    pub side: Vec<Option<Side>>,
    /// The complex fields `r(x)ᵀ q` (see the module docs for the scaling).
    pub fields: Fields,
}

/// How [`Shape::columns`] splits each complex field into two real columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShapeForm {
    /// `NAME_re_UNIT`, `NAME_im_UNIT`.
    #[default]
    ReIm,
    /// `NAME_amp_UNIT` (|u|) and `NAME_phase_deg` (arg u in (−180°, 180°];
    /// 0 where |u| is below 1e-12 of the field's largest value).
    AmpPhase,
}

/// One output column: its name (unit as the suffix, as in `frequency_rad_s`),
/// its unit and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub unit: &'static str,
    pub values: Vec<f64>,
}

impl Shape {
    /// The `side` column of a shape with joints: `inboard` or `outboard`
    /// at a joint's two rows, empty elsewhere; `None` without joints (the
    /// column is then left out).
    pub fn side_names(&self) -> Option<Vec<&'static str>> {
        self.side.iter().any(Option::is_some).then(|| {
            self.side
                .iter()
                .map(|s| match s {
                    Some(Side::Inboard) => "inboard",
                    Some(Side::Outboard) => "outboard",
                    None => "",
                })
                .collect()
        })
    }

    /// The fields with their output names and units, in output order.
    pub fn named_fields(&self) -> [(&'static str, &'static str, &[c64]); 11] {
        let f = &self.fields;
        [
            ("v", "m", &f.v),
            ("w", "m", &f.w),
            ("phi", "rad", &f.phi),
            ("M_eta", "N_m", &f.m_eta),
            ("M_zeta", "N_m", &f.m_zeta),
            ("M_x", "N_m", &f.m_x),
            ("dv_dx", "rad", &f.dv_dx),
            ("dw_dx", "rad", &f.dw_dx),
            ("d2v_dx2", "1_per_m", &f.d2v_dx2),
            ("d2w_dx2", "1_per_m", &f.d2w_dx2),
            ("dphi_dx", "rad_per_m", &f.dphi_dx),
        ]
    }

    /// Every field times `c`.
    pub(crate) fn scaled(mut self, c: c64) -> Shape {
        let f = &mut self.fields;
        for v in [
            &mut f.v,
            &mut f.w,
            &mut f.phi,
            &mut f.m_eta,
            &mut f.m_zeta,
            &mut f.m_x,
            &mut f.dv_dx,
            &mut f.dw_dx,
            &mut f.d2v_dx2,
            &mut f.d2w_dx2,
            &mut f.dphi_dx,
        ] {
            v.iter_mut().for_each(|z| *z *= c);
        }
        self
    }

    /// `x_m`, then two columns per field in `form`. The names are those of the
    /// CSV header and the JSON keys.
    pub fn columns(&self, form: ShapeForm) -> Vec<Column> {
        let mut out = vec![Column { name: "x_m".into(), unit: "m", values: self.x.clone() }];
        for (name, unit, vals) in self.named_fields() {
            match form {
                ShapeForm::ReIm => {
                    out.push(Column { name: format!("{name}_re_{unit}"), unit, values: vals.iter().map(|z| z.re).collect() });
                    out.push(Column { name: format!("{name}_im_{unit}"), unit, values: vals.iter().map(|z| z.im).collect() });
                }
                ShapeForm::AmpPhase => {
                    // A phase of a value at rounding level (1e-12 of the field's
                    // largest) is noise: written as 0.
                    let floor = 1e-12 * vals.iter().map(|z| z.norm()).fold(0.0, f64::max);
                    out.push(Column { name: format!("{name}_amp_{unit}"), unit, values: vals.iter().map(|z| z.norm()).collect() });
                    out.push(Column {
                        name: format!("{name}_phase_deg"),
                        unit: "deg",
                        values: vals.iter().map(|z| if z.norm() <= floor { 0.0 } else { z.im.atan2(z.re).to_degrees() }).collect(),
                    });
                }
            }
        }
        out
    }

    /// Largest `|Im u| / max |u|` over the fields: 0 for an undamped mode
    /// (to rounding), O(1) for a mode whose phase varies along the span.
    pub fn imaginary_share(&self) -> f64 {
        self.named_fields()
            .iter()
            .map(|(_, _, v)| {
                let amp = v.iter().map(|z| z.norm()).fold(0.0, f64::max);
                let im = v.iter().map(|z| z.im.abs()).fold(0.0, f64::max);
                if amp > 0.0 {
                    im / amp
                } else {
                    0.0
                }
            })
            .fold(0.0, f64::max)
    }
}

/// The stations a shape is sampled at unless asked otherwise, root and
/// tip included (every 2 % of the span): the CLI's and Python's default.
pub const DEFAULT_POINTS: usize = 51;

/// The most stations a shape is sampled at: a mode shape is smooth, and
/// 100 001 stations (about 30 MB of columns) resolve any basis this model
/// builds; more only exhausts memory.
pub const MAX_POINTS: usize = 100_001;

/// Sample `mode` at `points` (2 to [`MAX_POINTS`]) evenly spaced stations, plus both sides
/// of every joint (the same x twice, inboard then outboard: a jump of phi at
/// a pitch joint shows as two values at one x).
pub fn shape(model: &StructuralModel, mode: &Mode, points: usize) -> Shape {
    let points = points.clamp(2, MAX_POINTS);
    let n = model.n();
    let l = model.blade().length;
    let mut row = vec![0.0; n];
    let dot = |row: &[f64]| -> c64 { row.iter().zip(&mode.q).fold(c64::new(0.0, 0.0), |acc, (r, q)| acc + *q * *r) };
    // Uniform samples, and both sides of every joint: at a pitch joint phi
    // takes two values at one x, so a plotted curve shows the jump.
    let mut at: Vec<(f64, Side)> = (0..points).map(|i| (l * i as f64 / (points - 1) as f64, Side::Inboard)).collect();
    for r in model.basis.releases() {
        at.retain(|&(x, _)| x != r.station);
        at.push((r.station, Side::Inboard));
        at.push((r.station, Side::Outboard));
    }
    at.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1 == Side::Outboard).cmp(&(b.1 == Side::Outboard))));
    at.dedup();
    let joints: Vec<f64> = model.basis.releases().iter().map(|r| r.station).collect();
    let mut s = Shape { x: Vec::with_capacity(at.len()), side: Vec::with_capacity(at.len()), fields: Fields::default() };
    for &(x, side) in &at {
        s.x.push(x);
        s.side.push(joints.contains(&x).then_some(side));
        let f = &mut s.fields;
        for (field, out) in [(Field::V, &mut f.v), (Field::W, &mut f.w), (Field::Phi, &mut f.phi)] {
            model.basis.field_row_sided(field, 0, x, side, &mut row).expect("order 0 exists");
            out.push(dot(&row));
        }
        for (r, out) in [(Resultant::MEta, &mut f.m_eta), (Resultant::MZeta, &mut f.m_zeta), (Resultant::MX, &mut f.m_x)] {
            model.resultant_row(r, x, &mut row);
            out.push(dot(&row));
        }
        for (field, k, out) in [
            (Field::V, 1, &mut f.dv_dx),
            (Field::W, 1, &mut f.dw_dx),
            (Field::V, 2, &mut f.d2v_dx2),
            (Field::W, 2, &mut f.d2w_dx2),
            (Field::Phi, 1, &mut f.dphi_dx),
        ] {
            model.basis.field_row_sided(field, k, x, side, &mut row).expect("orders 1 and 2 exist");
            out.push(dot(&row));
        }
    }
    s
}

/// The modal mass q̄ᵀ A q of `q` (real for a real mode; the Hermitian
/// form, so positive, for a complex one).
pub fn modal_mass(model: &StructuralModel, q: &[c64]) -> f64 {
    let n = model.n();
    let mut m = 0.0;
    for j in 0..n {
        for i in 0..n {
            m += model.a[(i, j)] * (q[i].conj() * q[j]).re;
        }
    }
    m
}

impl Normalize {
    /// What the scaling is, in words (the JSON's `normalisation`).
    pub fn describe(self) -> &'static str {
        match self {
            Normalize::Coordinate => "eigenvector q scaled so that its largest component is real and 1 (1 rad for a rigid rotation, 1 m for a cantilever-mode amplitude); each field u(x) is complex and the blade moves as Re[u(x) e^(s t)]",
            Normalize::Tip => "scaled so that the dominant family's displacement at the tip (v or w in m, phi in rad) is real and 1; each field u(x) is complex and the blade moves as Re[u(x) e^(s t)]",
            Normalize::Max => "scaled so that the dominant family's largest displacement along the span (v or w in m, phi in rad) is real and 1; each field u(x) is complex and the blade moves as Re[u(x) e^(s t)]",
            Normalize::Mass => "scaled so that the modal mass conj(q)ᵀ A q is 1; each field u(x) is complex and the blade moves as Re[u(x) e^(s t)]",
        }
    }
}

/// A mode's participation in rigid motion of the root, per family: the
/// factor `Γ_f = L_f / m` and the effective mass `L_f² / m`, with the modal
/// mass m = conj(q)ᵀ A q and
///
/// ```text
/// L_v = ∫ m v dx + M v(L),   L_w = ∫ m w dx + M w(L),   L_φ = ∫ (I_c + I_f) φ dx + I_p φ(L)
/// ```
///
/// (M the tip mass, I_p its pitch inertia): the load a unit acceleration
/// of the root in v or w, or about x, puts into the mode. The effective
/// masses of all modes of a cantilever sum to the blade's mass (its
/// torsional inertia for φ); the factors scale with the mode, the
/// effective masses do not.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Participation {
    /// Γ for lag (v), flap (w) and torsion (φ).
    pub factor: [f64; 3],
    /// L²/m for lag (kg), flap (kg) and torsion (kg m²).
    pub effective_mass: [f64; 3],
}

/// The [`Participation`] of the mode with eigenvector `q` as scaled (the
/// factor's real part: the in-phase share of a damped mode).
pub fn participation(model: &StructuralModel, q: &[c64]) -> Participation {
    let blade = model.blade();
    let n = model.n();
    let mut row = vec![0.0; n];
    let dot = |row: &[f64]| -> c64 { row.iter().zip(q).fold(c64::new(0.0, 0.0), |acc, (r, q)| acc + *q * *r) };
    let mut l = [c64::new(0.0, 0.0); 3];
    for (x, w) in crate::model::quadrature::blade_quadrature(blade, model.quadrature_order) {
        let p = blade.props_at(x);
        for (k, (f, density)) in
            [(Field::V, p.mass), (Field::W, p.mass), (Field::Phi, p.chordwise_inertia + p.flapwise_inertia)].into_iter().enumerate()
        {
            if model.basis.field_row(f, 0, x, &mut row).is_ok() {
                l[k] += dot(&row) * (w * density);
            }
        }
    }
    let tip = blade.tip_mass;
    for (k, (f, m)) in [(Field::V, tip.mass), (Field::W, tip.mass), (Field::Phi, tip.pitch_inertia)].into_iter().enumerate() {
        if m != 0.0 && model.basis.field_row(f, 0, blade.length, &mut row).is_ok() {
            l[k] += dot(&row) * m;
        }
    }
    let mm = modal_mass(model, q);
    let factor = l.map(|z| if mm > 0.0 { z.re / mm } else { 0.0 });
    let effective_mass = l.map(|z| if mm > 0.0 { z.norm_sqr() / mm } else { 0.0 });
    Participation { factor, effective_mass }
}

/// `shape` of `mode` scaled as `how` asks (see [`Normalize`]), and the
/// factor it was multiplied by.
pub fn normalize(model: &StructuralModel, mode: &Mode, shape: Shape, how: Normalize) -> (Shape, c64) {
    let c = factor(dominant_field(&shape, mode.dominant.family), how, || modal_mass(model, &mode.q));
    (shape.scaled(c), c)
}

/// The displacement field of family `family` in `shape`: v for lag, w for
/// flap, φ otherwise.
pub(crate) fn dominant_field(shape: &Shape, family: crate::model::dofs::Family) -> &[c64] {
    match family {
        crate::model::dofs::Family::Lag => &shape.fields.v,
        crate::model::dofs::Family::Flap => &shape.fields.w,
        _ => &shape.fields.phi,
    }
}

/// The factor that scales a shape as `how` asks, from its dominant
/// `field` and its modal mass (`mass`, asked only for [`Normalize::Mass`]);
/// 1 where the field or the mass is zero.
pub(crate) fn factor(field: &[c64], how: Normalize, mass: impl FnOnce() -> f64) -> c64 {
    let one = c64::new(1.0, 0.0);
    match how {
        Normalize::Coordinate => one,
        Normalize::Tip => field.last().copied().filter(|z| z.norm() > 0.0).map_or(one, |z| one / z),
        Normalize::Max => {
            field.iter().copied().max_by(|a, b| a.norm().total_cmp(&b.norm())).filter(|z| z.norm() > 0.0).map_or(one, |z| one / z)
        }
        Normalize::Mass => {
            let m = mass();
            c64::new(if m > 0.0 { 1.0 / m.sqrt() } else { 1.0 }, 0.0)
        }
    }
}

/// What one joint carries in a mode: its jump, and the internal
/// moment and force at the joint, in the mode's scaling (q as in
/// [`Mode::q`]).
#[derive(Debug, Clone, PartialEq)]
pub struct JointLoad {
    /// Index of the joint in [`crate::constraints::ConstraintSet::joints`].
    pub joint: usize,
    /// Its station (m).
    pub x: f64,
    /// The jump of the released quantity: jump(w'), jump(v') (rad) or
    /// jump(phi) (rad).
    pub jump: c64,
    /// The moment the joint carries: M_eta (flap hinge), M_zeta (lag hinge)
    /// or M_x (pitch joint) at the station (N m), continuous across it.
    pub moment: c64,
    /// The transverse shear force at the station on the inboard side (N):
    /// −d/dx(EI_flap w'') for a flap hinge, −d/dx(EI_lag v'') for a lag
    /// hinge (EI taken at the station, w''' from the series); zero for a
    /// pitch joint.
    pub force: c64,
}

/// The loads of every joint of `set` (at parameter values `params`) in
/// `mode` of `model` (a model built for those joints,
/// [`crate::constraints::assemble::jointed`]). The joint rows' Lagrange
/// multipliers are reported with the other reactions; these are the
/// physical internal moment and force at the joint.
pub fn joint_loads(
    model: &StructuralModel,
    set: &crate::constraints::ConstraintSet,
    params: &[f64],
    mode: &Mode,
) -> Result<Vec<JointLoad>, crate::constraints::AssembleError> {
    use crate::constraints::{Quantity, Side as QSide};
    let rel = crate::constraints::assemble::releases(set, model.blade(), model.omega(), params)?;
    let n = model.n();
    let mut row = vec![0.0; n];
    let dot = |row: &[f64]| -> c64 { row.iter().zip(&mode.q).fold(c64::new(0.0, 0.0), |acc, (r, q)| acc + *q * *r) };
    let mut out = Vec::with_capacity(rel.len());
    for (i, r) in rel.iter().enumerate() {
        let q = Quantity::field(r.field, r.order() as u8).with_side(QSide::Jump);
        crate::constraints::assemble::quantity_row(model, q, r.station, &mut row)
            .map_err(|message| crate::constraints::AssembleError::Basis { origin: set.joints[i].origin.clone(), message })?;
        let jump = dot(&row);
        let (res, ei) = match r.field {
            Field::W => (Resultant::MEta, model.blade().props_at(r.station).flap_stiffness),
            Field::V => (Resultant::MZeta, model.blade().props_at(r.station).lag_stiffness),
            // No joint is on u.
            Field::Phi | Field::U => (Resultant::MX, 0.0),
        };
        model.resultant_row(res, r.station, &mut row);
        let moment = dot(&row);
        let force = if r.field == Field::Phi {
            c64::new(0.0, 0.0)
        } else {
            model.basis.field_row_sided(r.field, 3, r.station, Side::Inboard, &mut row).expect("order 3 exists for v, w");
            dot(&row) * (-ei)
        };
        out.push(JointLoad { joint: i, x: r.station, jump, moment, force });
    }
    Ok(out)
}
