//! A rotor of N identical blades on a hub whose coordinates the problem
//! declares, solved as one system (docs/rotor.md).
//!
//! The blades are copies of one [`Study`]: its Ã, B̃, C̃ (Eqs. 1, 16–18,
//! with the blade's own loads) and its condition rows R1, R2, r (Eq. 2),
//! assembled once and placed on the diagonal, blade k's coordinates after
//! blade k − 1's (a blade with its own parameter values, [`Differ`], is
//! the study rebound there: its own rows and loads on the same A, B, C):
//!
//! ```text
//! q = [q₁ … q_N  h],   Ã = diag(Ã_b, …, Ã_b, I_h),   B̃ = diag(B̃_b, …, c_h),
//! C̃ = diag(C̃_b, …, k_h),   R1 = [diag(R1_b, …, R1_b)  0 ; G1],   R2 alike,
//! ```
//!
//! where h holds the hub coordinates, each with its own inertia I, damper c
//! and spring k (I ḧ + c ḣ + k h on its diagonal), and the rows G of the
//! rotor's conditions join them: Σ c_t·(term) = 0, a term being a quantity
//! of one blade at a station (its basis row, [`quantity_row`], in that
//! blade's block; a rate in G2) or a hub coordinate (its rate in G2).
//! Rotor loads ([`Load`]) put a spring, damper or mass on such a
//! combination s·q: C̃, B̃ or Ã gains rate·s sᵀ (an interblade damper). The
//! augmented pencil of Eq. (28) is then solved as a blade's is
//! ([`modal::solve()`]), over the rotor's [`DofMap`]: components `blade 1` …
//! `blade N` with the blade's families, then one component per hub
//! coordinate ([`ComponentKind::Hub`]), so that every mode's energy
//! fractions and dominant family name the blade or hub coordinate they
//! belong to.
//!
//! A hub coordinate reaches the blades only through the conditions: the
//! blades' coordinates stay measured in the rotating frame of the shaft,
//! and no hub coordinate moves that frame. That is exact for a teeter (or
//! flap) hinge on the shaft axis with no undersling, whose angle is the
//! root slope it imposes (`w'[1] − teeter = 0`), and for a gimbal's or a
//! swashplate's tilts ([`HubTilt`], held in the turning frame, `tilt`
//! module). Hub translations carry the blades' frame and add the
//! root-motion coupling of Eqs. (16)–(17) (`translation` module); a
//! tilting shaft, which turns it, is not held.

pub mod floquet;
mod multiblade;
mod pattern;
mod rotation;
mod shapes;
mod simulate;
mod spec;
mod tilt;
mod translation;

pub use floquet::{Exponent, Floquet, FloquetOptions};
pub use pattern::{Pattern, PatternShare, Whirl, PATTERN_NAMED, ROTOR_COLUMNS, WHIRL_SHARE};
pub use shapes::RotorShape;
pub use tilt::HubTilt;
pub use translation::HubTranslation;

use crate::constraints::assemble::{quantity_row, row_is_negligible};
use crate::constraints::Origin;
use crate::constraints::{Quantity, System};
use crate::modal::{self, EigenError, Solution};
use crate::model::blade::Coordinates;
use crate::model::dofs::{ComponentKind, Family, MAX_FAMILIES};
use crate::model::DofMap;
use crate::study::{ErrorEstimates, Ladder, Rung, Rungs, StudyError};
use crate::Study;
use faer::Mat;

/// A coordinate of the hub: its name and its own inertia, damper and
/// spring (I ḧ + c ḣ + k h = the conditions' reactions), each finite and
/// ≥ 0; all zero for a coordinate the conditions alone determine (a free
/// teeter with no teeter inertia).
#[derive(Debug, Clone, PartialEq)]
pub struct HubCoordinate {
    pub name: String,
    pub inertia: f64,
    pub damper: f64,
    pub spring: f64,
}

impl HubCoordinate {
    /// A coordinate with no inertia, damper or spring of its own.
    pub fn free(name: impl Into<String>) -> HubCoordinate {
        HubCoordinate { name: name.into(), inertia: 0.0, damper: 0.0, spring: 0.0 }
    }
}

/// One term of a rotor condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Term {
    /// Quantity `quantity` of blade `blade` (an index from 0: the text's
    /// `w'[1]` is blade 0) at station `x` (m from the blade's root):
    /// a field or its x-derivative, or a resultant (M_eta, M_zeta, M_x);
    /// its time order 0 or 1.
    Blade { blade: usize, quantity: Quantity, x: f64 },
    /// Hub coordinate `coordinate` (its index), or its rate (`t_order` 1).
    Hub { coordinate: usize, t_order: u8 },
}

/// A rotor condition: Σ coefficient·term = 0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Condition {
    pub terms: Vec<(f64, Term)>,
}

/// What a rotor load's rate multiplies: its quantity, its rate or its
/// acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rate {
    Spring,
    Damper,
    Mass,
}

/// A spring, damper or mass on a combination s·q = Σ c_t·term_t of blade
/// quantities and hub coordinates (time order 0): the energy ½k(s·q)²
/// (½c(s·q̇)² dissipated, ½m(s·q̇)² kinetic), so C̃ (B̃, Ã) gains k s sᵀ
/// (Eq. 16 with a combination for its target). `damper c on v'[1] − v'[2]`
/// is an interblade damper. Like a blade's, it acts in the energy only: a
/// free root's natural condition that it loads is a rotor condition of its
/// own (the two places of Eq. 29).
#[derive(Debug, Clone, PartialEq)]
pub struct Load {
    pub rate: Rate,
    /// k, c or m, finite and ≥ 0.
    pub value: f64,
    pub terms: Vec<(f64, Term)>,
}

/// One blade's own parameter values, over the blade's: a dissimilar
/// blade (`blade 3: c_lag = 0`, a failed damper). Its conditions and loads
/// are the blade's, rebound there ([`Study::rebind`]); its A, B, C are the
/// blade's.
#[derive(Debug, Clone, PartialEq)]
pub struct Differ {
    /// The blade, from 0.
    pub blade: usize,
    /// Parameter names and values (SI), as overrides.
    pub values: Vec<(String, f64)>,
}

/// N copies of a blade on a hub.
#[derive(Debug, Clone)]
pub struct Rotor {
    /// The blade, its own conditions and parameter values: every blade's.
    pub blade: Study,
    /// How many blades.
    pub blades: usize,
    pub hub: Vec<HubCoordinate>,
    /// The hub's in-plane translations on their support, if any: two
    /// coordinates after [`Self::hub`]'s (`translation` module).
    pub translation: Option<HubTranslation>,
    /// Tilts of the fixed frame (a swashplate's cyclic, a gimbal), whose
    /// components are hub coordinates of [`Self::hub`] held in the turning
    /// frame (`tilt` module).
    pub tilts: Vec<HubTilt>,
    /// The hub coordinate of [`Self::hub`] that is the hub's rotation about
    /// the shaft (shaft torsion, `rotation` module): the blades' lag is
    /// measured in the hub's frame, and the coordinate carries their
    /// inertia beside its own.
    pub rotation: Option<usize>,
    pub conditions: Vec<Condition>,
    pub loads: Vec<Load>,
    /// Blades whose parameter values differ from the blade's (none: N
    /// identical blades).
    pub differ: Vec<Differ>,
}

/// Why a rotor cannot be built or solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RotorError {
    #[error("a rotor needs at least one blade")]
    NoBlades,
    #[error("the conditions declare no rotor (`rotor: N blades`)")]
    NoRotor,
    /// Located at `origin` (the `hub translation` line).
    #[error("the support's mass, spring or damper differ in x and y: the rotor's coefficients are periodic in the turning frame, and its modes are Floquet exponents (Rotor::floquet), not the eigenvalues of one system")]
    AnisotropicSupport,
    /// The Floquet analysis cannot be done.
    #[error("Floquet analysis: {why}")]
    Floquet { why: String },
    #[error("a translating hub: the blade cannot be coupled, since {why}")]
    TranslationBlade { why: String },
    /// Located at the `hub rotation` line.
    #[error("the hub's rotation about the shaft: the blade cannot be coupled, since {why}")]
    RotationBlade { why: String },
    #[error("rotor condition {condition}: a hub translation is a coordinate of the turning frame; a condition on it is not held")]
    TranslationTerm { condition: usize },
    /// A condition on moments and a hub coordinate with inertia: the hub's
    /// balance then holds I·ḧ, which a condition of Eq. 2 cannot.
    #[error("rotor condition {condition} reads as the natural condition of hub coordinate `{name}`, which has inertia: its balance holds the inertia's acceleration, which a condition cannot (Eq. 2 has q and q̇ only); leave it out, the hub's equation of motion holds it")]
    NaturalWithInertia { condition: usize, name: String },
    /// A hub coordinate that no condition or load names.
    #[error("hub coordinate `{name}` is in no rotor condition or load: it moves nothing and nothing moves it")]
    UnusedHub { name: String },
    /// The rows of the rotor are linearly dependent; `conditions` are
    /// their conditions (the blade's set's indices, then the rotor's after
    /// them, as [`Rotor::system`]'s `row_condition`).
    #[error("the rotor's condition rows are linearly dependent (rank {rank} of {rows})")]
    Dependent { rank: usize, rows: usize, conditions: Vec<usize> },
    /// Rotor row `origin` of a text cannot be built.
    #[error("`{text}`: {why}", text = .origin.text)]
    Row { origin: Origin, why: String },
    #[error("the rotor has {families} families of coordinates (blades × families, plus hub coordinates), more than {MAX_FAMILIES}")]
    TooManyFamilies { families: usize },
    #[error("hub coordinate `{name}`: its inertia, damper and spring must be finite and ≥ 0")]
    HubProperty { name: String },
    /// A tilt whose components are not two distinct hub coordinates
    /// without properties of their own, or whose properties are not
    /// finite and ≥ 0.
    #[error("hub tilt {tilt} (from 0): {why}")]
    Tilt { tilt: usize, why: String },
    /// A blade's own values that name no blade of the rotor, or cannot be
    /// bound there.
    #[error("blade {blade} (from 0): its own parameter values: {why}")]
    Differ { blade: usize, why: String },
    #[error("rotor condition {condition} (from 0): blade index {blade} (from 0) is not below the rotor's {blades} blades")]
    NoSuchBlade { condition: usize, blade: usize, blades: usize },
    #[error("rotor condition {condition} (from 0): hub coordinate index {coordinate} (from 0) is not below the hub's {count}")]
    NoSuchHubCoordinate { condition: usize, coordinate: usize, count: usize },
    #[error("rotor condition {condition}: a condition holds displacements and rates (time order 0 or 1), found order {t_order}")]
    TimeOrder { condition: usize, t_order: u8 },
    #[error("rotor condition {condition}: {message}")]
    Quantity { condition: usize, message: String },
    #[error("rotor condition {condition}: a coefficient must be finite, found {value}")]
    Coefficient { condition: usize, value: f64 },
    #[error("rotor condition {condition}: its row vanishes (every coefficient is zero, or the basis already satisfies it)")]
    EmptyRow { condition: usize },
    #[error("rotor load {load}: its rate must be finite and ≥ 0, found {value}")]
    LoadRate { load: usize, value: f64 },
    #[error("rotor load {load}: {why}")]
    LoadTerm { load: usize, why: String },
    /// A mode's shapes cannot be taken.
    #[error("a rotor mode's shapes: {why}")]
    Shape { why: String },
    /// A time response the rotor cannot run.
    #[error("a rotor's time response: {why}")]
    Simulate { why: String },
    #[error(transparent)]
    Response(#[from] crate::response::ResponseError),
    #[error(transparent)]
    Eigen(#[from] EigenError),
    #[error(transparent)]
    Study(#[from] StudyError),
}

impl RotorError {
    /// The origin in the text of the rotor row or declaration the error is
    /// about, when the rotor came from `spec`.
    pub fn origin<'a>(&'a self, spec: &'a crate::constraints::RotorSpec) -> Option<&'a Origin> {
        match self {
            RotorError::Row { origin, .. } => Some(origin),
            RotorError::AnisotropicSupport | RotorError::TranslationBlade { .. } => spec.translation.as_ref().map(|t| &t.origin),
            RotorError::TranslationTerm { condition } => spec.condition_origin(*condition),
            RotorError::NoSuchBlade { condition, .. }
            | RotorError::NoSuchHubCoordinate { condition, .. }
            | RotorError::TimeOrder { condition, .. }
            | RotorError::Quantity { condition, .. }
            | RotorError::Coefficient { condition, .. }
            | RotorError::EmptyRow { condition } => spec.condition_origin(*condition),
            RotorError::LoadRate { load, .. } | RotorError::LoadTerm { load, .. } => spec.load_origin(*load),
            RotorError::RotationBlade { .. } => spec.rotation.and_then(|k| spec.hub.get(k)).map(|h| &h.origin),
            RotorError::HubProperty { name } | RotorError::UnusedHub { name } => {
                spec.hub.iter().find(|h| &h.name == name).map(|h| &h.origin)
            }
            RotorError::Tilt { tilt, .. } => spec.tilts.get(*tilt).map(|t| &t.origin),
            RotorError::NaturalWithInertia { condition, .. } => spec.condition_origin(*condition),
            RotorError::Differ { blade, .. } => spec.differ.iter().find(|d| d.blade == *blade).map(|d| &d.origin),
            _ => None,
        }
    }
}

impl Rotor {
    /// The hub's coordinates: [`Self::hub`]'s, then the two translations.
    pub fn n_hub(&self) -> usize {
        self.hub.len() + if self.translation.is_some() { 2 } else { 0 }
    }

    /// The rotor's number of coordinates: the blades', then the hub's.
    pub fn n(&self) -> usize {
        self.blades * self.blade.system.n() + self.n_hub()
    }

    /// The hub coordinates' names: [`Self::hub`]'s, then the translations'.
    pub fn hub_names(&self) -> Vec<String> {
        self.hub.iter().map(|h| h.name.clone()).chain(self.translation.iter().flat_map(|t| t.names.clone())).collect()
    }

    /// Column names of the rotor's q ([`DofMap::coordinate_names`] of
    /// [`Self::dofs`]: `q_blade1_v1` …, a hub coordinate's `q_NAME_…`).
    pub fn coordinate_names(&self) -> Result<Vec<String>, RotorError> {
        Ok(self.dofs()?.coordinate_names())
    }

    /// Column names of the rotor's λ, in row order: blade k's rows as the
    /// blade's ([`Study::multiplier_names`]) with `[k]` after them, then
    /// the rotor's own rows at their lines (`lambda@LINE:COL`, or
    /// `lambda@rotor#i` for a rotor built in code).
    pub fn multiplier_names(&self) -> Vec<String> {
        let studies = self.blade_studies().unwrap_or_else(|_| (0..self.blades).map(|_| std::borrow::Cow::Borrowed(&self.blade)).collect());
        let mut names: Vec<String> = studies
            .iter()
            .enumerate()
            .flat_map(|(k, s)| s.multiplier_names().into_iter().map(move |n| format!("{n}[{}]", k + 1)))
            .collect();
        let spec = self.blade.set.rotor.as_ref();
        for i in 0..self.conditions.len() {
            let base = match spec.and_then(|s| s.condition_origin(i)) {
                Some(o) => format!("lambda@{}:{}", o.line, o.col),
                None => format!("lambda@rotor#{}", i + 1),
            };
            let k = names.iter().filter(|n| n.split('#').next() == Some(base.as_str())).count();
            names.push(if k == 0 { base } else { format!("{base}#{}", k + 1) });
        }
        names
    }

    /// The rotor's coordinates: `blade 1` … `blade N`, each with the
    /// blade's families, then one component per hub coordinate.
    pub fn dofs(&self) -> Result<DofMap, RotorError> {
        let blade = self.blade.dofs();
        let nb = self.blade.system.n();
        let families = self.blades * blade.families().len() + self.n_hub();
        if families > MAX_FAMILIES {
            return Err(RotorError::TooManyFamilies { families });
        }
        let blades = (0..self.blades).map(|k| {
            let shifted: Vec<_> =
                blade.families().iter().map(|f| (f.family.family, f.range.start + k * nb..f.range.end + k * nb)).collect();
            (format!("blade {}", k + 1), ComponentKind::Blade, shifted)
        });
        let hub = self.hub_names().into_iter().enumerate().map(|(j, name)| {
            let at = self.blades * nb + j;
            (name, ComponentKind::Hub, vec![(Family::Hub, at..at + 1)])
        });
        Ok(DofMap::from_components(blades.chain(hub)))
    }

    /// Whether the rotor's coefficients are periodic in the turning frame
    /// (a translating hub on an anisotropic support, Ω ≠ 0): its stability
    /// is then [`Self::floquet`]'s.
    pub fn periodic(&self) -> bool {
        self.translation.as_ref().is_some_and(|t| !t.isotropic()) && self.blade.system.omega != 0.0
    }

    /// The same rotor on the support's means in x and y: the constant part
    /// of a periodic rotor's coefficients ([`floquet`]'s averaged system).
    pub fn averaged(&self) -> Rotor {
        let mean = |v: [f64; 2]| [0.5 * (v[0] + v[1]); 2];
        let translation = self.translation.as_ref().map(|t| HubTranslation {
            names: t.names.clone(),
            mass: mean(t.mass),
            damper: mean(t.damper),
            spring: mean(t.spring),
        });
        Rotor { translation, ..self.clone() }
    }

    /// The rotor's constrained system (see the module docs). Its
    /// `row_condition` gives a blade row its condition in the blade's set
    /// and rotor condition i the index `blade.set.conditions.len() + i`.
    /// A periodic rotor ([`Self::periodic`]) has no one system and is
    /// refused ([`RotorError::AnisotropicSupport`]).
    pub fn system(&self) -> Result<System, RotorError> {
        match self.assemble()? {
            (_, Some(_)) => Err(RotorError::AnisotropicSupport),
            (sys, None) => Ok(sys),
        }
    }

    /// Each blade's study, in order: the blade's, or for a blade that
    /// differs ([`Self::differ`]) the blade rebound at its own values over
    /// the blade's ([`Study::rebind`]; same model, so same A, B, C and the
    /// same coordinates).
    pub fn blade_studies(&self) -> Result<Vec<std::borrow::Cow<'_, Study>>, RotorError> {
        let mut out: Vec<std::borrow::Cow<'_, Study>> = (0..self.blades).map(|_| std::borrow::Cow::Borrowed(&self.blade)).collect();
        for d in &self.differ {
            let slot = out.get_mut(d.blade).ok_or_else(|| RotorError::Differ {
                blade: d.blade,
                why: format!("the rotor has {} blades (0 to {})", self.blades, self.blades.saturating_sub(1)),
            })?;
            if matches!(slot, std::borrow::Cow::Owned(_)) {
                return Err(RotorError::Differ { blade: d.blade, why: "given twice".into() });
            }
            let mut values = self.blade.overrides();
            for (name, v) in &d.values {
                match values.iter_mut().find(|(n, _)| n == name) {
                    Some(slot) => slot.1 = *v,
                    None => values.push((name.clone(), *v)),
                }
            }
            let study = self.blade.rebind(&values, None).map_err(|e| RotorError::Differ { blade: d.blade, why: e.to_string() })?;
            if study.system.n() != self.blade.system.n() {
                return Err(RotorError::Differ { blade: d.blade, why: "its coordinates differ from the blade's".into() });
            }
            *slot = std::borrow::Cow::Owned(study);
        }
        Ok(out)
    }

    /// The system with the support's means, and the periodic rest of an
    /// anisotropic one.
    fn assemble(&self) -> Result<(System, Option<floquet::Periodic>), RotorError> {
        if self.blades == 0 {
            return Err(RotorError::NoBlades);
        }
        for h in &self.hub {
            if ![h.inertia, h.damper, h.spring].iter().all(|v| v.is_finite() && *v >= 0.0) {
                return Err(RotorError::HubProperty { name: h.name.clone() });
            }
        }
        let studies = self.blade_studies()?;
        let b = &self.blade.system;
        let (nb, nh, nk) = (b.n(), self.n_hub(), self.blades);
        let blade_rows: usize = studies.iter().map(|s| s.system.n_lambda()).sum();
        let (n, nl) = (nb * nk + nh, blade_rows + self.conditions.len());
        let (mut a, mut bm, mut c) = (Mat::<f64>::zeros(n, n), Mat::<f64>::zeros(n, n), Mat::<f64>::zeros(n, n));
        let (mut r1, mut r2) = (Mat::<f64>::zeros(nl, n), Mat::<f64>::zeros(nl, n));
        let (mut f, mut r) = (vec![0.0; n], vec![0.0; nl]);
        let (mut row_condition, mut row_divisor) = (Vec::with_capacity(nl), Vec::with_capacity(nl));
        let mut stiff = Vec::new();
        let (mut warnings, mut negative_rates) = (b.warnings.clone(), b.negative_rates.clone());
        let mut p = 0;
        for (k, study) in studies.iter().enumerate() {
            let b = &study.system;
            let (o, lb) = (k * nb, b.n_lambda());
            // A blade that differs may drop rows or carry negative rates of
            // its own: its findings join the blade's, once each.
            if matches!(study, std::borrow::Cow::Owned(_)) {
                warnings.extend(b.warnings.iter().filter(|w| !warnings.contains(w)).cloned().collect::<Vec<_>>());
                negative_rates.extend(b.negative_rates.iter().filter(|w| !negative_rates.contains(w)).cloned().collect::<Vec<_>>());
            }
            for i in 0..nb {
                for j in 0..nb {
                    a[(o + i, o + j)] = b.a[(i, j)];
                    bm[(o + i, o + j)] = b.b[(i, j)];
                    c[(o + i, o + j)] = b.c[(i, j)];
                }
                f[o + i] = b.f[i];
            }
            for i in 0..lb {
                for j in 0..nb {
                    r1[(p + i, o + j)] = b.r1[(i, j)];
                    r2[(p + i, o + j)] = b.r2[(i, j)];
                }
                r[p + i] = b.r[i];
            }
            row_condition.extend_from_slice(&b.row_condition);
            row_divisor.extend_from_slice(&b.row_divisor);
            for sp in &b.stiff {
                let mut s = vec![0.0; n];
                s[o..o + nb].copy_from_slice(&sp.s);
                stiff.push(modal::stiff::StiffSpring { k: sp.k, s, condition: sp.condition });
            }
            p += lb;
        }
        let named = |j: usize| {
            let on = |terms: &[(f64, Term)]| terms.iter().any(|(_, t)| matches!(t, Term::Hub { coordinate, .. } if *coordinate == j));
            self.conditions.iter().any(|c| on(&c.terms)) || self.loads.iter().any(|l| on(&l.terms))
        };
        for (j, h) in self.hub.iter().enumerate() {
            let i = nk * nb + j;
            (a[(i, i)], bm[(i, i)], c[(i, i)]) = (h.inertia, h.damper, h.spring);
            // A tilt's component that no row names moves on its own
            // inertia, if it has one (η of a two-bladed rotor's, which no
            // blade's azimuth reaches; the text makes a massless one zero).
            let tilt = self.tilts.iter().find(|t| t.coordinates.contains(&j));
            let unused = match tilt {
                Some(t) => !t.coordinates.iter().any(|&k| named(k)) || (!named(j) && t.inertia == 0.0),
                // The hub's rotation carries the blades' lag inertia.
                None => !named(j) && self.rotation != Some(j),
            };
            if unused {
                return Err(RotorError::UnusedHub { name: h.name.clone() });
            }
        }
        for (ti, t) in self.tilts.iter().enumerate() {
            let why = |why: &str| Err(RotorError::Tilt { tilt: ti, why: why.into() });
            if ![t.inertia, t.damper, t.spring].iter().all(|v| v.is_finite() && *v >= 0.0) {
                return why("its inertia, damper and spring must be finite and ≥ 0");
            }
            let [x, y] = t.coordinates;
            if x == y || x >= self.hub.len() || y >= self.hub.len() {
                return why("its components are two distinct hub coordinates");
            }
            if [x, y].iter().any(|&k| [self.hub[k].inertia, self.hub[k].damper, self.hub[k].spring] != [0.0; 3]) {
                return why("its components' inertia, damper and spring are the tilt's, not their own");
            }
            if self.tilts[..ti].iter().any(|u| u.coordinates.iter().any(|k| t.coordinates.contains(k))) {
                return why("a hub coordinate is a component of one tilt only");
            }
            tilt::add(t, [nk * nb + x, nk * nb + y], b.omega, [&mut a, &mut bm, &mut c]);
        }
        for (ci, cond) in self.conditions.iter().enumerate() {
            use crate::constraints::QuantityKind;
            let moment = cond.terms.iter().any(|(_, t)| {
                matches!(t, Term::Blade { quantity, .. } if matches!(quantity.kind, QuantityKind::MEta | QuantityKind::MZeta | QuantityKind::MX))
            });
            let heavy = cond.terms.iter().find_map(|(_, t)| match t {
                Term::Hub { coordinate, .. } => self.hub.get(*coordinate).filter(|h| {
                    h.inertia > 0.0
                        || self.rotation == Some(*coordinate)
                        || self.tilts.iter().any(|t| t.inertia > 0.0 && t.coordinates.contains(coordinate))
                }),
                _ => None,
            });
            if let (true, Some(h)) = (moment, heavy) {
                return Err(RotorError::NaturalWithInertia { condition: ci, name: h.name.clone() });
            }
        }
        if let Some(j) = self.rotation {
            if j >= self.hub.len() || self.tilts.iter().any(|t| t.coordinates.contains(&j)) {
                return Err(RotorError::RotationBlade { why: format!("its coordinate {j} is not a hub coordinate of its own") });
            }
            rotation::couple(self, nk * nb + j, &mut a)?;
        }
        let periodic = match &self.translation {
            Some(t) => translation::couple(self, t, nk * nb + self.hub.len(), [&mut a, &mut bm, &mut c])?,
            None => None,
        };
        for (ci, cond) in self.conditions.iter().enumerate() {
            let at = blade_rows + ci;
            let [g1, g2] = self.combination(ci, &cond.terms)?;
            for j in 0..n {
                r1[(at, j)] = g1[j];
                r2[(at, j)] = g2[j];
            }
            // The rule a blade's rows are dropped by, here refused.
            let scale: f64 = cond.terms.iter().map(|(k, _)| k.abs()).sum();
            if row_is_negligible(&g1, &g2, scale) || g1.iter().chain(&g2).any(|v| v.is_nan()) {
                return Err(RotorError::EmptyRow { condition: ci });
            }
            row_condition.push(self.blade.set.conditions.len() + ci);
            row_divisor.push(1.0);
        }
        for (li, load) in self.loads.iter().enumerate() {
            if !(load.value.is_finite() && load.value >= 0.0) {
                return Err(RotorError::LoadRate { load: li, value: load.value });
            }
            let why = |e: RotorError| RotorError::LoadTerm { load: li, why: e.to_string() };
            let [g, rates] = self.combination(li, &load.terms).map_err(why)?;
            if rates.iter().any(|v| *v != 0.0) {
                return Err(RotorError::LoadTerm {
                    load: li,
                    why: "a load's terms are displacements (time order 0); its rate says what it multiplies".into(),
                });
            }
            let m = match load.rate {
                Rate::Spring => &mut c,
                Rate::Damper => &mut bm,
                Rate::Mass => &mut a,
            };
            for i in 0..n {
                for j in 0..n {
                    m[(i, j)] += load.value * g[i] * g[j];
                }
            }
        }
        let sys = System { a, b: bm, c, f, r1, r2, r, row_condition, row_divisor, omega: b.omega, warnings, negative_rates, stiff };
        Ok((sys, periodic))
    }

    /// The rows [g1, g2] (length N) of Σ c_t·term_t: displacements in g1,
    /// rates in g2; `at` is the condition's or load's index, for errors.
    fn combination(&self, at: usize, terms: &[(f64, Term)]) -> Result<[Vec<f64>; 2], RotorError> {
        let (nb, nk, nh) = (self.blade.system.n(), self.blades, self.n_hub());
        let n = nb * nk + nh;
        let (mut g1, mut g2, mut row) = (vec![0.0; n], vec![0.0; n], vec![0.0; nb]);
        for &(coef, term) in terms {
            if !coef.is_finite() {
                return Err(RotorError::Coefficient { condition: at, value: coef });
            }
            match term {
                Term::Blade { blade, quantity, x } => {
                    if blade >= nk {
                        return Err(RotorError::NoSuchBlade { condition: at, blade, blades: nk });
                    }
                    if quantity.t_order > 1 {
                        return Err(RotorError::TimeOrder { condition: at, t_order: quantity.t_order });
                    }
                    row.fill(0.0);
                    quantity_row(&self.blade.model, quantity, x, &mut row)
                        .map_err(|message| RotorError::Quantity { condition: at, message })?;
                    let g = if quantity.t_order == 0 { &mut g1 } else { &mut g2 };
                    for (j, v) in row.iter().enumerate() {
                        g[blade * nb + j] += coef * v;
                    }
                }
                Term::Hub { coordinate, t_order } => {
                    if coordinate >= nh {
                        return Err(RotorError::NoSuchHubCoordinate { condition: at, coordinate, count: nh });
                    }
                    if coordinate >= self.hub.len() {
                        return Err(RotorError::TranslationTerm { condition: at });
                    }
                    if t_order > 1 {
                        return Err(RotorError::TimeOrder { condition: at, t_order });
                    }
                    let g = if t_order == 0 { &mut g1 } else { &mut g2 };
                    g[nk * nb + coordinate] += coef;
                }
            }
        }
        Ok([g1, g2])
    }

    /// The rotor's modes (Eq. 28), described over [`Self::dofs`]; a
    /// periodic rotor's are [`Self::solve_periodic`]'s.
    pub fn solve(&self) -> Result<Solution, RotorError> {
        if self.periodic() {
            return self.solve_periodic(&self.blade.options, &FloquetOptions::default()).map(|(sol, _)| sol);
        }
        self.solve_with(&self.blade.options)
    }

    /// A periodic rotor's modes: the averaged rotor's ([`Self::averaged`]),
    /// each with the characteristic exponent that continues it in place of
    /// its root ([`Self::floquet`]; its energy shares, pattern and vector
    /// stay the averaged mode's), sorted by frequency again, with the
    /// Floquet analysis's accuracy among the warnings
    /// ([`modal::SolveWarning::Floquet`]).
    pub fn solve_periodic(&self, modal: &modal::Options, opts: &FloquetOptions) -> Result<(Solution, Floquet), RotorError> {
        let mut sol = self.averaged().solve_with(modal)?;
        let fl = self.floquet_on(opts, &sol)?;
        floquet::carry(&mut sol, &fl, opts.tol);
        Ok((sol, fl))
    }

    fn solve_with(&self, options: &modal::Options) -> Result<Solution, RotorError> {
        self.solve_system(&self.system()?, &self.dofs()?, options)
    }

    /// [`Self::solve_plain`] of the rotor's system `sys` in multiblade
    /// coordinates (`multiblade` module), where its blocks are the blade
    /// harmonics', each mode mapped back to the blades' coordinates and
    /// described there (its energy fractions and dominant family over
    /// `dofs`; its residual, invariant under the orthogonal change of
    /// variables, the solve's). Blades that differ, and springs kept out of
    /// C̃, are solved as they stand, and so is a system whose multiblade
    /// solve fails (its error then named in the blades' coordinates).
    pub(crate) fn solve_system(&self, sys: &System, dofs: &DofMap, options: &modal::Options) -> Result<Solution, RotorError> {
        let lay = multiblade::Layout { blades: self.blades, nb: self.blade.system.n(), lb: self.blade.system.n_lambda() };
        if self.differ.is_empty() {
            if let Some((mb, t)) = multiblade::transform(sys, lay) {
                if let Ok(mut sol) = Self::solve_plain(&mb, dofs, options) {
                    for m in &mut sol.modes {
                        let (q, l) = multiblade::back(&m.q, &m.lambda, &t, lay);
                        (m.q, m.lambda) = (q, l);
                        modal::solve::redescribe(sys, dofs, m);
                    }
                    return Ok(sol);
                }
            }
        }
        Self::solve_plain(sys, dofs, options)
    }

    /// [`modal::solve`] of a rotor's system; where the diagonal of Ã spans
    /// more than [`MASS_SPAN`], in coordinates of unit mass: q = D q̂,
    /// D = diag(1/√Ã_ii) (1 where Ã_ii = 0), so that Ã, B̃, C̃ become DÃD,
    /// DB̃D, DC̃D and R1, R2 become R1 D, R2 D (λ unchanged). A hub far
    /// heavier than its blades would otherwise set the solve's scale, and
    /// the blades' roots would carry errors of ε times that ratio (real
    /// parts 1e-3 off on a hub 1e9 times heavier, measured). Each mode's q
    /// is mapped back and normalised as [`modal::solve`] normalises it.
    /// (Below the span the system is solved as it stands: the scaling
    /// changes which rounding a solve has, and rotors of ordinary hubs
    /// keep the blade's.)
    pub(crate) fn solve_plain(sys: &System, dofs: &DofMap, options: &modal::Options) -> Result<Solution, RotorError> {
        let (scaled, d) = unit_mass_if_heavy(sys).unwrap_or_else(|| (sys.clone(), vec![1.0; sys.n()]));
        let mut sol = modal::solve(&scaled, dofs, options).map_err(|e| match e {
            EigenError::DependentRows { rank, rows, dependent } => {
                let mut conditions: Vec<usize> = dependent.iter().filter_map(|&r| sys.row_condition.get(r).copied()).collect();
                conditions.sort_unstable();
                conditions.dedup();
                RotorError::Dependent { rank, rows, conditions }
            }
            e => RotorError::Eigen(e),
        })?;
        for m in sol.modes.iter_mut().filter(|_| d.iter().any(|&v| v != 1.0)) {
            for (v, di) in m.q.iter_mut().zip(&d) {
                *v *= *di;
            }
            let (imax, qmax) = m.q.iter().enumerate().fold((0, 0.0), |acc, (i, v)| if v.norm() > acc.1 { (i, v.norm()) } else { acc });
            if qmax > 0.0 {
                let ph = m.q[imax].conj() / (qmax * qmax);
                m.q.iter_mut().for_each(|v| *v *= ph);
                m.lambda.iter_mut().for_each(|v| *v *= ph);
            }
        }
        Ok(sol)
    }

    /// The same rotor at another rotor speed (rpm): the blade's parameters
    /// kept, its rows refilled and its model moved there
    /// ([`Study::rebind`]); a fan plot is this over a grid of speeds.
    pub fn at_rpm(&self, rpm: f64) -> Result<Rotor, RotorError> {
        self.on(self.blade.rebind(&self.blade.overrides(), Some(rpm))?)
    }

    /// The same rotor at parameter values `overrides` and rotor speed
    /// `rpm` (None: the blade's), the blade rebound there
    /// ([`Study::rebind`]): a sweep's point.
    pub fn bound(&self, overrides: &[(String, f64)], rpm: Option<f64>) -> Result<Rotor, RotorError> {
        self.on(self.blade.rebind(overrides, rpm)?)
    }

    /// A rotor's error estimates ([`ErrorEstimates`]), each mode paired with
    /// the finer solves' modes of its kind and family on any blade (equal
    /// blades trade the dominant component between solves).
    pub fn pair(sol: &Solution, ladder: &Ladder<'_>) -> ErrorEstimates {
        ErrorEstimates::against_by(sol, ladder, |m, f| f.dominant.family == m.dominant.family)
    }

    /// The same rotor on blades with `c` coordinates per series.
    pub fn with_coordinates(&self, c: Coordinates) -> Result<Rotor, RotorError> {
        self.on(self.blade.with_coordinates(c)?)
    }

    /// The same rotor on the blade `study`: a rotor its text declares is
    /// evaluated again there ([`Rotor::from_study`]), so that coefficients
    /// in Ω follow the speed; one built in code keeps its rows.
    fn on(&self, study: Study) -> Result<Rotor, RotorError> {
        if study.set.rotor.is_some() {
            Rotor::from_study(study)
        } else {
            Ok(Rotor { blade: study, ..self.clone() })
        }
    }

    /// Each mode's error estimate against solves on blades with the
    /// [`Study::refined`] series and the refinement of those, as a blade's
    /// ([`Study::error_estimates`]); None at the cap.
    pub fn error_estimates(&self, sol: &Solution) -> Result<Option<ErrorEstimates>, RotorError> {
        Rungs::new(self.clone(), sol.clone()).estimates()
    }
}

impl Rung for Rotor {
    type Error = RotorError;
    fn coordinates(&self) -> Coordinates {
        self.blade.blade.coordinates
    }
    fn solve_modes(&self) -> Result<Solution, RotorError> {
        self.solve()
    }
    fn with_counts(&self, c: Coordinates) -> Result<Rotor, RotorError> {
        self.with_coordinates(c)
    }
    fn pair(sol: &Solution, ladder: &Ladder<'_>) -> ErrorEstimates {
        Rotor::pair(sol, ladder)
    }
}

/// The span of Ã's diagonal above which a rotor is solved in coordinates
/// of unit mass (`Rotor::solve_plain`).
pub const MASS_SPAN: f64 = 1e6;

/// [`unit_mass`] where Ã's diagonal spans more than [`MASS_SPAN`] (a hub
/// far heavier than its blades); None otherwise.
pub(crate) fn unit_mass_if_heavy(sys: &System) -> Option<(System, Vec<f64>)> {
    let diag = (0..sys.n()).map(|i| sys.a[(i, i)]).filter(|&v| v > 0.0);
    let (lo, hi) = diag.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    (hi > MASS_SPAN * lo).then(|| unit_mass(sys))
}

/// `sys` in coordinates of unit mass, q = D q̂ with D = diag(1/√Ã_ii) (1
/// where Ã_ii = 0): DÃD, DB̃D, DC̃D, D f̃, R1 D, R2 D, the stiff springs'
/// rows D s; and D.
pub(crate) fn unit_mass(sys: &System) -> (System, Vec<f64>) {
    let n = sys.n();
    let d: Vec<f64> = (0..n).map(|i| if sys.a[(i, i)] > 0.0 { 1.0 / sys.a[(i, i)].sqrt() } else { 1.0 }).collect();
    let mut scaled = sys.clone();
    for i in 0..n {
        for j in 0..n {
            let dd = d[i] * d[j];
            scaled.a[(i, j)] *= dd;
            scaled.b[(i, j)] *= dd;
            scaled.c[(i, j)] *= dd;
        }
        scaled.f[i] *= d[i];
    }
    for r in 0..sys.n_lambda() {
        for (j, dj) in d.iter().enumerate() {
            scaled.r1[(r, j)] *= dj;
            scaled.r2[(r, j)] *= dj;
        }
    }
    for sp in &mut scaled.stiff {
        for (v, di) in sp.s.iter_mut().zip(&d) {
            *v *= di;
        }
    }
    (scaled, d)
}
