//! Output formats of `modes` and `shapes`: a table for people, JSON and CSV
//! for programs. The JSON field names are part of the interface.

use crate::args::Format;
use crate::error::CliError;
use auxblade::modal::shapes::{Column, Shape, ShapeForm};
use auxblade::modal::Mode;
use auxblade::response::{self, Harmonic, Probe, SimulateOptions, TimeHistory};
use auxblade::Study;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Coordinates per family: `lag`, `flap`, `torsion` (a tower's
/// `fore_aft`, `side_side`, `torsion`), `axial` for a beam that stretches,
/// and `total`.
struct Coordinates {
    lag: usize,
    flap: usize,
    torsion: usize,
    axial: Option<usize>,
    total: usize,
    tower: bool,
}

/// Per-family values, named as [`Coordinates`] names them.
struct Fractions {
    lag: f64,
    flap: f64,
    torsion: f64,
    axial: Option<f64>,
    tower: bool,
}

/// The JSON keys of the v and w families.
fn vw_keys(tower: bool) -> [&'static str; 2] {
    if tower {
        ["fore_aft", "side_side"]
    } else {
        ["lag", "flap"]
    }
}

/// `{v, w, torsion[, axial][, total]}` with the v and w keys of
/// [`vw_keys`]: the one layout of [`Coordinates`] and [`Fractions`].
fn per_family<S: serde::Serializer, T: Serialize>(
    s: S,
    tower: bool,
    [v, w, t]: [&T; 3],
    axial: Option<&T>,
    total: Option<&T>,
) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeMap;
    let [kv, kw] = vw_keys(tower);
    let mut m = s.serialize_map(None)?;
    m.serialize_entry(kv, v)?;
    m.serialize_entry(kw, w)?;
    m.serialize_entry("torsion", t)?;
    if let Some(a) = axial {
        m.serialize_entry("axial", a)?;
    }
    if let Some(n) = total {
        m.serialize_entry("total", n)?;
    }
    m.end()
}

impl Serialize for Coordinates {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        per_family(s, self.tower, [&self.lag, &self.flap, &self.torsion], self.axial.as_ref(), Some(&self.total))
    }
}

impl Serialize for Fractions {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        per_family(s, self.tower, [&self.lag, &self.flap, &self.torsion], self.axial.as_ref(), None)
    }
}

#[derive(Serialize)]
struct Reaction {
    condition: String,
    value: [f64; 2],
}

/// What a joint carries in one mode.
#[derive(Serialize)]
struct JointOut {
    /// `line:col: text` of the joint statement.
    joint: String,
    x_m: f64,
    /// jump(w'), jump(v') or jump(phi) (rad), in the eigenvector's scaling.
    jump: [f64; 2],
    /// The moment the joint carries (N m): M_eta, M_zeta or M_x there.
    moment: [f64; 2],
    /// The shear force at the joint, inboard side (N); 0 for a pitch joint.
    force: [f64; 2],
}

#[derive(Serialize)]
struct ModeOut<'a> {
    index: usize,
    eigenvalue: [f64; 2],
    frequency_rad_s: f64,
    frequency_hz: f64,
    per_rev: Option<f64>,
    damping_ratio: f64,
    dominant: &'a str,
    /// `blade`, or `artefact` for a root of a damped natural condition.
    kind: &'a str,
    /// false when Re s > 0 (divergence or flutter).
    stable: bool,
    fractions: Fractions,
    residual: f64,
    /// Estimated discretisation error |Δs|/|s| (see `error_estimate` at the
    /// top); null where it could not be estimated.
    error_estimate: Option<f64>,
    /// The eigenvector's q (generalized coordinates, ordered v, w, phi as in
    /// Eq. 10), normalised to a unit largest component.
    eigenvector_q: Vec<[f64; 2]>,
    /// Lagrange multipliers: the constraint reactions, per condition.
    reactions: Vec<Reaction>,
    /// Per joint: its jump, internal moment and force (absent without joints).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    joints: Vec<JointOut>,
    /// s = 0 exactly, a motion nothing restrains (absent when false).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    mechanism: bool,
    /// A rotor's mode: how its blades and hub share it (absent for a blade).
    #[serde(skip_serializing_if = "Option::is_none")]
    rotor: Option<RotorModeOut>,
}

/// A rotor's mode: the hub's share of the kinetic energy, each component's
/// (`blade 1` … and the hub coordinates), the blades' multiblade pattern
/// and the share of each harmonic n = 0 … N−1 of their energy.
#[derive(Serialize)]
struct RotorModeOut {
    hub: f64,
    components: Vec<(String, f64)>,
    pattern: Option<auxblade::rotor::PatternShare>,
    harmonics: Option<Vec<f64>>,
}

/// The JSON's rotor: its blade count and hub coordinates.
#[derive(Serialize)]
struct RotorOut {
    blades: usize,
    hub: Vec<HubOut>,
    /// Blades with their own parameter values (from 1), absent when none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    differ: Vec<DifferOut>,
    /// The rows between blades and hub (conditions) and the springs,
    /// dampers and masses on combinations (loads).
    conditions: usize,
    loads: usize,
}

#[derive(Serialize)]
struct DifferOut {
    blade: usize,
    values: BTreeMap<String, f64>,
}

#[derive(Serialize)]
struct HubOut {
    name: String,
    inertia: f64,
    damper: f64,
    spring: f64,
}

/// The condition of each multiplier, in row order: a blade's (`blade k:
/// LINE:COL: TEXT`, each blade's rows in turn; a blade that differs may
/// have dropped some), then the rotor's rows. Made once per output.
fn reaction_labels(p: &Study, rotor: Option<&auxblade::rotor::Rotor>) -> Vec<String> {
    let label = |o: &auxblade::constraints::Origin| format!("{}:{}: {}", o.line, o.col, o.text);
    let Some(r) = rotor else {
        return p.system.row_condition.iter().map(|&c| label(&p.set.conditions[c].origin)).collect();
    };
    let studies = r.blade_studies().unwrap_or_else(|_| (0..r.blades).map(|_| std::borrow::Cow::Borrowed(p)).collect());
    let mut rows: Vec<String> = Vec::new();
    for (k, st) in studies.iter().enumerate() {
        rows.extend(st.system.row_condition.iter().map(|&c| format!("blade {}: {}", k + 1, label(&st.set.conditions[c].origin))));
    }
    let spec = p.set.rotor.as_ref();
    rows.extend(
        (0..r.conditions.len())
            .map(|j| spec.and_then(|s| s.condition_origin(j)).map_or_else(|| format!("rotor condition {}", j + 1), label)),
    );
    rows
}

/// Each multiplier of mode `m` with its condition (`labels`, from
/// [`reaction_labels`]).
fn reactions(labels: &[String], m: &Mode) -> Vec<Reaction> {
    m.lambda.iter().zip(labels).map(|(l, condition)| Reaction { condition: condition.clone(), value: [l.re, l.im] }).collect()
}

/// Each joint's jump, moment and force in mode `m` (a rotor's per blade,
/// `blade k: …`).
fn joints(p: &Study, rotor: Option<&auxblade::rotor::Rotor>, m: &Mode) -> Vec<JointOut> {
    let nb = p.system.n();
    let blades = rotor.map_or(1, |r| r.blades);
    let mut out = Vec::new();
    for k in 0..blades {
        let mk = Mode { q: m.q.get(k * nb..(k + 1) * nb).map(<[_]>::to_vec).unwrap_or_default(), ..m.clone() };
        for j in auxblade::modal::shapes::joint_loads(&p.model, &p.set, &p.params, &mk).unwrap_or_default() {
            let o = &p.set.joints[j.joint].origin;
            let at = if rotor.is_some() { format!("blade {}: ", k + 1) } else { String::new() };
            out.push(JointOut {
                joint: format!("{at}{}:{}: {}", o.line, o.col, o.text),
                x_m: j.x,
                jump: [j.jump.re, j.jump.im],
                moment: [j.moment.re, j.moment.im],
                force: [j.force.re, j.force.im],
            });
        }
    }
    out
}

/// The units of the JSON fields (SI; parameters carry their own).
#[derive(Serialize)]
struct Units {
    eigenvalue: &'static str,
    frequency_rad_s: &'static str,
    frequency_hz: &'static str,
    per_rev: &'static str,
    damping_ratio: &'static str,
    fractions: &'static str,
    rotor_speed_rad_s: &'static str,
    rotor_speed_rpm: &'static str,
}

impl Default for Units {
    /// The units of the modes table's columns
    /// ([`auxblade::front::modes::MODES_TABLE`]), and the rotor speed's.
    fn default() -> Units {
        let unit = |name: &str| auxblade::front::modes::MODES_TABLE.iter().find(|c| c.name == name).map_or("", |c| c.unit);
        Units {
            eigenvalue: unit("eigenvalue_re"),
            frequency_rad_s: unit("frequency_rad_s"),
            frequency_hz: unit("frequency_hz"),
            per_rev: unit("per_rev"),
            damping_ratio: unit("damping_ratio"),
            fractions: unit("fraction_lag"),
            rotor_speed_rad_s: "rad/s",
            rotor_speed_rpm: "rpm",
        }
    }
}

/// The text table's header and rows, from the modes table's text columns
/// ([`auxblade::front::modes::TextColumn`]); a row of a mode with Re s > 0
/// is marked at its end.
fn modes_text(
    s: &mut String,
    modes: &[Mode],
    estimate: impl Fn(usize) -> Option<f64>,
    pattern: impl Fn(usize) -> Option<auxblade::rotor::PatternShare>,
) {
    use auxblade::front::modes::{mode_columns, ModeRow, TextForm};
    use auxblade::sweep::table::Cell;
    let cols: Vec<_> = mode_columns(false, modes).filter_map(|c| c.text.map(|t| (c, t))).collect();
    let pad = |s: &mut String, t: &auxblade::front::modes::TextColumn, text: &str| {
        s.push_str(&" ".repeat(t.gap));
        let fill = " ".repeat(t.width.saturating_sub(text.chars().count()));
        if t.left {
            s.push_str(text);
            s.push_str(&fill);
        } else {
            s.push_str(&fill);
            s.push_str(text);
        }
    };
    for (_, t) in &cols {
        pad(s, t, t.header);
    }
    s.push('\n');
    for (k, m) in modes.iter().enumerate() {
        let row = ModeRow { mode: m, k, estimate: estimate(k), pattern: pattern(k) };
        for (c, t) in &cols {
            let text = match ((c.cell)(&row), t.form) {
                (Cell::Index(i), _) => i.to_string(),
                (_, TextForm::Family) if m.kind == auxblade::modal::Kind::Artefact => "artefact".into(),
                (Cell::Name(n), _) => n.to_string(),
                (Cell::Num(x) | Cell::Maybe(Some(x)), TextForm::Sci(d)) => format!("{x:.d$e}"),
                (Cell::Num(x) | Cell::Maybe(Some(x)), TextForm::FixedOrExp(d)) => fixed_or_exp(x, d),
                (Cell::Num(x) | Cell::Maybe(Some(x)), TextForm::Percent) => format!("{:.1}", 100.0 * x),
                _ => "-".into(),
            };
            pad(s, t, &text);
        }
        if !m.stable {
            s.push_str("  UNSTABLE (Re s > 0)");
        }
        s.push('\n');
    }
}

/// Every parameter's value in its declared unit, by name.
fn parameters(p: &Study) -> BTreeMap<&str, Param> {
    p.set.params.iter().zip(&p.params).map(|(q, &v)| (q.name.as_str(), Param { value: q.show(v), unit: q.unit_symbol() })).collect()
}

/// A parameter's value in its declared unit (`unit` null: SI, as declared).
#[derive(Serialize)]
struct Param {
    value: f64,
    unit: Option<&'static str>,
}

#[derive(Serialize)]
struct ModesOut<'a> {
    coordinates: Coordinates,
    constraints: usize,
    parameters: BTreeMap<&'a str, Param>,
    rotor_speed_rad_s: f64,
    rotor_speed_rpm: f64,
    /// The blade file, or `built-in paper blade`.
    blade: &'a str,
    /// The units of the fields above and of every mode's fields.
    units: Units,
    /// `auxblade` and its version.
    program: String,
    /// The solution path taken (`null-space`, `reduced` or `pencil`).
    method: &'static str,
    /// How each mode's `error_estimate` was obtained; null at the cap.
    error_estimate: Option<EstimateOut>,
    /// The rotor, when the conditions declare one (`coordinates` and
    /// `constraints` are then one blade's).
    #[serde(skip_serializing_if = "Option::is_none")]
    rotor: Option<RotorOut>,
    modes: Vec<ModeOut<'a>>,
}

#[derive(Serialize)]
struct EstimateOut {
    method: &'static str,
    refined_coordinates: Coordinates,
    #[serde(skip_serializing_if = "Option::is_none")]
    finer_coordinates: Option<Coordinates>,
}

/// What the error estimates are, in the table header and the JSON.
const ESTIMATE_METHOD: &str =
    "2 (d1 + d2 / (1 - (N1/N2)^p)), d1 = |s - s1|/|s1|, d2 = |s1 - s2|/|s2| from the same problem solved with the refined and the finer coordinates, p the rate d1/d2 shows (docs/verification.md, Error estimates)";

/// What `modes` prints: the modes and how they were solved.
#[derive(Clone, Copy)]
pub struct ModesView<'a> {
    pub modes: &'a [Mode],
    pub method: auxblade::modal::Method,
    /// With `--show-artefacts`: say each row's kind.
    pub kinds: bool,
    /// The blade file, or `built-in paper blade`.
    pub blade: &'a str,
    /// Per mode, its estimated discretisation error.
    pub estimates: &'a [Option<f64>],
    /// The coordinate counts the estimates were measured against (None: at
    /// the cap, or the finer solve failed), and the second finer solve's.
    pub refined: Option<auxblade::model::blade::Coordinates>,
    pub finer: Option<auxblade::model::blade::Coordinates>,
    /// Why the finer solve failed, when it did.
    pub estimate_failed: Option<&'a str>,
    /// The rotor solved, when the conditions declare one.
    pub rotor: Option<&'a auxblade::rotor::Rotor>,
    /// A rotor's modes' multiblade patterns (empty for a blade).
    pub patterns: &'a [Option<auxblade::rotor::PatternShare>],
}

/// Render `modes` in `format`.
pub fn modes(p: &Study, view: &ModesView<'_>, format: Format) -> Result<String, CliError> {
    let ModesView { modes, method, kinds, blade, estimates, refined, finer, estimate_failed, rotor, patterns } = *view;
    let estimate = |i: usize| estimates.get(i).copied().flatten();
    let pattern = |i: usize| patterns.get(i).copied().flatten();
    let tower = p.blade.kind == auxblade::model::ComponentKind::Tower;
    let refined_counts = |c: auxblade::model::blade::Coordinates| Coordinates {
        lag: c.lag + usize::from(c.root_translation),
        flap: c.flap + usize::from(c.root_translation),
        torsion: c.torsion,
        axial: None,
        total: 0,
        tower,
    };
    use auxblade::model::basis::Field;
    let b = &p.model.basis;
    let [vn, wn] = [auxblade::modal::Family::Lag, auxblade::modal::Family::Flap].map(|f| p.blade.kind.family_name(f));
    match format {
        Format::Json => {
            let labels = reaction_labels(p, rotor);
            let out = ModesOut {
                coordinates: Coordinates {
                    lag: b.len(Field::V),
                    flap: b.len(Field::W),
                    torsion: b.len(Field::Phi),
                    axial: Some(b.axial_range().len()).filter(|&n| n > 0),
                    total: b.n(),
                    tower,
                },
                constraints: p.system.n_lambda(),
                parameters: parameters(p),
                rotor_speed_rad_s: p.system.omega,
                rotor_speed_rpm: p.system.omega * 30.0 / std::f64::consts::PI,
                blade,
                units: Units::default(),
                program: format!("auxblade {}", env!("CARGO_PKG_VERSION")),
                method: method.name(),
                error_estimate: refined.map(|c| {
                    let counts = |c| {
                        let mut k = refined_counts(c);
                        k.total = k.lag + k.flap + k.torsion;
                        k
                    };
                    EstimateOut { method: ESTIMATE_METHOD, refined_coordinates: counts(c), finer_coordinates: finer.map(counts) }
                }),
                rotor: rotor.map(|r| RotorOut {
                    blades: r.blades,
                    hub: r
                        .hub
                        .iter()
                        .map(|h| HubOut { name: h.name.clone(), inertia: h.inertia, damper: h.damper, spring: h.spring })
                        .collect(),
                    differ: r.differ.iter().map(|d| DifferOut { blade: d.blade + 1, values: d.values.iter().cloned().collect() }).collect(),
                    conditions: r.conditions.len(),
                    loads: r.loads.len(),
                }),
                modes: modes
                    .iter()
                    .enumerate()
                    .map(|(i, m)| ModeOut {
                        index: i + 1,
                        eigenvalue: m.eigenvalue,
                        frequency_rad_s: m.frequency_rad_s,
                        frequency_hz: m.frequency_hz,
                        per_rev: m.per_rev,
                        damping_ratio: m.damping_ratio,
                        dominant: m.dominant.name(),
                        kind: m.kind.name(),
                        stable: m.stable,
                        fractions: {
                            let [lag, flap, torsion] = m.blade_fractions();
                            Fractions { lag, flap, torsion, axial: m.axial_fraction(), tower }
                        },
                        residual: m.residual,
                        error_estimate: estimate(i),
                        eigenvector_q: m.q.iter().map(|v| [v.re, v.im]).collect(),
                        reactions: reactions(&labels, m),
                        joints: joints(p, rotor, m),
                        mechanism: m.mechanism,
                        rotor: rotor.map(|r| RotorModeOut {
                            hub: m.fractions.hub(),
                            components: r
                                .dofs()
                                .map(|d| {
                                    d.components()
                                        .iter()
                                        .enumerate()
                                        .map(|(c, k)| (k.name().to_string(), m.fractions.component(c as u8)))
                                        .collect()
                                })
                                .unwrap_or_default(),
                            pattern: pattern(i),
                            harmonics: r.harmonics(m),
                        }),
                    })
                    .collect(),
            };
            serde_json::to_string_pretty(&out).map(|s| s + "\n").map_err(|e| CliError::Internal(e.to_string()))
        }
        Format::Csv => {
            use auxblade::front::modes::{mode_columns, ModeRow};
            use auxblade::sweep::table::Cell;
            // The columns of the one modes table (with --show-artefacts,
            // `kind` says which rows are blade modes).
            let mut s = mode_columns(kinds, modes).map(|c| c.name).collect::<Vec<_>>().join(",");
            s.push('\n');
            for (k, m) in modes.iter().enumerate() {
                let row = ModeRow { mode: m, k, estimate: estimate(k), pattern: pattern(k) };
                for (j, c) in mode_columns(kinds, modes).enumerate() {
                    if j > 0 {
                        s.push(',');
                    }
                    match (c.cell)(&row) {
                        Cell::Index(i) | Cell::Track(Some(i)) => s.push_str(itoa::Buffer::new().format(i)),
                        Cell::Num(x) | Cell::Maybe(Some(x)) => push_num(&mut s, x),
                        Cell::Track(None) | Cell::Maybe(None) => {}
                        Cell::Name(n) => s.push_str(n),
                        Cell::Flag(b) => s.push_str(if b { "true" } else { "false" }),
                    }
                }
                s.push('\n');
            }
            Ok(s)
        }
        Format::Table => {
            let mut s = String::new();
            let params: Vec<String> = p
                .set
                .params
                .iter()
                .zip(&p.params)
                .map(|(q, v)| {
                    let unit = q.unit_symbol().map(|u| format!(" {u}")).unwrap_or_default();
                    format!("{} = {}{unit}", q.name, auxblade_grammar::print::fmt_g(q.show(*v)))
                })
                .collect();
            let _ = writeln!(
                s,
                "auxblade {}; {}: {blade}; rotor speed {} rpm (Ω = {:.4} rad/s)",
                env!("CARGO_PKG_VERSION"),
                p.blade.kind.name(),
                auxblade_grammar::print::fmt_g(p.system.omega * 30.0 / std::f64::consts::PI),
                p.system.omega
            );
            let _ = writeln!(
                s,
                "{}: N = {} coordinates ({} {vn}, {} {wn}, {} torsion{}), {} constraints, Ω = {:.4} rad/s{}{}; solved by {}",
                p.set.name,
                b.n(),
                b.len(Field::V),
                b.len(Field::W),
                b.len(Field::Phi),
                match b.axial_range().len() {
                    0 => String::new(),
                    n => format!(", {n} axial"),
                },
                p.system.n_lambda(),
                p.system.omega,
                if params.is_empty() { "" } else { "; " },
                params.join(", "),
                method.describe()
            );
            match refined {
                Some(c) => {
                    let k = refined_counts(c);
                    let finer =
                        finer.map(refined_counts).map(|f| format!(" and with {}, {}, {}", f.lag, f.flap, f.torsion)).unwrap_or_default();
                    let _ = writeln!(
                        s,
                        "error estimate: |Δs|/|s| from solves with {} {vn}, {} {wn}, {} torsion coordinates{finer} (docs/verification.md, \"Error estimates\"; --coordinates auto --tol T grows the series)",
                        k.lag, k.flap, k.torsion
                    );
                }
                None => match estimate_failed {
                    Some(why) => {
                        let _ = writeln!(s, "error estimate: none (the solve with more coordinates failed: {why})");
                    }
                    None => {
                        let _ = writeln!(
                            s,
                            "error estimate: none (the series are at the cap of {} coordinates)",
                            auxblade::model::blade::Coordinates::MAX_PER_SERIES
                        );
                    }
                },
            }
            if let Some(r) = rotor {
                let g = auxblade_grammar::print::fmt_g;
                let in_tilt = |k: usize| r.tilts.iter().any(|t| t.coordinates.contains(&k));
                let hub: Vec<String> = r
                    .hub
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| !in_tilt(*k))
                    .map(|(k, h)| {
                        let what = if r.rotation == Some(k) { "rotation about the shaft; own " } else { "" };
                        format!("{} ({what}inertia {}, spring {}, damper {})", h.name, g(h.inertia), g(h.spring), g(h.damper))
                    })
                    .chain(r.tilts.iter().map(|t| {
                        let [c, s] = t.coordinates.map(|k| r.hub[k].name.as_str());
                        format!(
                            "tilt {c}, {s} (inertia {}, spring {}, damper {}; in the turning frame)",
                            g(t.inertia),
                            g(t.spring),
                            g(t.damper)
                        )
                    }))
                    .chain(r.translation.iter().map(|t| format!("translations {}, {} on the support", t.names[0], t.names[1])))
                    .collect();
                let differ: Vec<String> = r
                    .differ
                    .iter()
                    .map(|d| {
                        let v: Vec<String> =
                            d.values.iter().map(|(n, v)| format!("{n} = {}", auxblade_grammar::print::fmt_g(*v))).collect();
                        format!("blade {}: {}", d.blade + 1, v.join(", "))
                    })
                    .collect();
                let _ = writeln!(
                    s,
                    "rotor: {} blades, each as above{}; hub: {}; {} rotor condition(s), {} rotor load(s); N = {} coordinates in all; blades: the dominant multiblade pattern and its share of the blades' energy",
                    r.blades,
                    if differ.is_empty() { String::new() } else { format!(" except {}", differ.join("; ")) },
                    if hub.is_empty() { "no coordinates".to_string() } else { hub.join(", ") },
                    r.conditions.len(),
                    r.loads.len(),
                    r.n()
                );
            }
            modes_text(&mut s, modes, estimate, pattern);
            Ok(s)
        }
    }
}

/// Columns as one JSON object, in output order (serde_json's map sorts).
struct Ordered<'a>(&'a [Column]);

impl Serialize for Ordered<'_> {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(self.0.len()))?;
        for c in self.0 {
            m.serialize_entry(&c.name, &c.values)?;
        }
        m.end()
    }
}

/// Column units as one JSON object, in output order.
struct OrderedUnits<'a>(&'a [Column]);

impl Serialize for OrderedUnits<'_> {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(self.0.len()))?;
        for c in self.0 {
            m.serialize_entry(&c.name, c.unit.replace('_', " ").as_str())?;
        }
        m.end()
    }
}

/// `re-im` or `amp-phase`: a shape's form as its JSON names it.
fn form_name(form: ShapeForm) -> &'static str {
    match form {
        ShapeForm::ReIm => "re-im",
        ShapeForm::AmpPhase => "amp-phase",
    }
}

#[derive(Serialize)]
struct ShapeMode<'a> {
    index: usize,
    eigenvalue: [f64; 2],
    frequency_rad_s: f64,
    frequency_hz: f64,
    damping_ratio: f64,
    dominant: &'a str,
    kind: &'a str,
    stable: bool,
}

impl ShapeMode<'_> {
    /// Listed mode `index` (from 1), `m`.
    fn of(index: usize, m: &Mode) -> ShapeMode<'static> {
        ShapeMode {
            index,
            eigenvalue: m.eigenvalue,
            frequency_rad_s: m.frequency_rad_s,
            frequency_hz: m.frequency_hz,
            damping_ratio: m.damping_ratio,
            dominant: m.dominant.name(),
            kind: m.kind.name(),
            stable: m.stable,
        }
    }
}

#[derive(Serialize)]
struct ShapeOut<'a> {
    program: String,
    blade: &'a str,
    rotor_speed_rpm: f64,
    parameters: BTreeMap<&'a str, Param>,
    mode: ShapeMode<'a>,
    normalisation: &'static str,
    /// conj(q)ᵀ A q of the mode as scaled.
    modal_mass: f64,
    /// Participation factors and effective masses per family (lag, flap,
    /// torsion) of the mode as scaled.
    participation: ParticipationOut,
    /// `re-im` or `amp-phase`.
    form: &'static str,
    /// Unit of each column (the names carry it as a suffix too).
    units: OrderedUnits<'a>,
    /// The columns, named as in the CSV header.
    columns: Ordered<'a>,
    /// With joints: the side of the joint each row is on (`inboard`,
    /// `outboard`, empty elsewhere), as the CSV's `side` column.
    #[serde(skip_serializing_if = "Option::is_none")]
    side: Option<Vec<&'static str>>,
}

#[derive(Serialize)]
struct ParticipationOut {
    factor: Fractions,
    effective_mass: Fractions,
    units: ParticipationUnits,
}

#[derive(Serialize)]
struct ParticipationUnits {
    factor: &'static str,
    effective_mass: &'static str,
}

/// What `shapes` writes: mode `k` of `p` sampled along the span.
pub struct ShapeView<'a> {
    pub shape: &'a Shape,
    pub k: usize,
    pub mode: &'a Mode,
    pub blade: &'a str,
    pub form: ShapeForm,
    pub normalize: auxblade::modal::shapes::Normalize,
    pub modal_mass: f64,
    pub participation: auxblade::modal::shapes::Participation,
}

/// Render a mode shape. CSV and JSON share [`Shape::columns`]' names
/// (`x_m`, `v_re_m`, …, `M_x_im_N_m`, units as the suffix).
pub fn shape(p: &Study, view: &ShapeView<'_>, format: Format) -> Result<String, CliError> {
    let cols = view.shape.columns(view.form);
    let tower = p.blade.kind == auxblade::model::ComponentKind::Tower;
    match format {
        Format::Json => {
            let m = view.mode;
            let out = ShapeOut {
                program: format!("auxblade {}", env!("CARGO_PKG_VERSION")),
                blade: view.blade,
                rotor_speed_rpm: p.system.omega * 30.0 / std::f64::consts::PI,
                parameters: parameters(p),
                mode: ShapeMode::of(view.k, m),
                normalisation: view.normalize.describe(),
                modal_mass: view.modal_mass,
                participation: {
                    let (f, e) = (view.participation.factor, view.participation.effective_mass);
                    ParticipationOut {
                        factor: Fractions { lag: f[0], flap: f[1], torsion: f[2], axial: None, tower },
                        effective_mass: Fractions { lag: e[0], flap: e[1], torsion: e[2], axial: None, tower },
                        units: ParticipationUnits {
                            factor: "L/m of the mode as scaled (L = ∫ m u dx, m the modal mass)",
                            effective_mass: "kg for lag and flap, kg m^2 for torsion",
                        },
                    }
                },
                form: form_name(view.form),
                units: OrderedUnits(&cols),
                columns: Ordered(&cols),
                side: view.shape.side_names(),
            };
            serde_json::to_string_pretty(&out).map(|s| s + "\n").map_err(|e| CliError::Internal(e.to_string()))
        }
        // `--format` of a data file is csv or json (args::data_format).
        Format::Csv | Format::Table => {
            // With joints, `side` after x: which side of a joint a row is on.
            let sides = view.shape.side_names();
            let mut names: Vec<&str> = cols.iter().map(|c| c.name.as_str()).collect();
            if sides.is_some() {
                names.insert(1, "side");
            }
            let mut o = names.join(",");
            o.push('\n');
            for i in 0..view.shape.x.len() {
                for (k, c) in cols.iter().enumerate() {
                    if k > 0 {
                        o.push(',');
                    }
                    push_num(&mut o, c.values[i]);
                    if let (0, Some(s)) = (k, &sides) {
                        o.push(',');
                        o.push_str(s[i]);
                    }
                }
                o.push('\n');
            }
            Ok(o)
        }
    }
}

/// What `shapes` writes of a rotor mode: every blade's shape, blade by
/// blade, and the hub coordinates' values.
#[derive(Serialize)]
struct RotorShapeOut<'a> {
    program: String,
    blade: &'a str,
    rotor_speed_rpm: f64,
    parameters: BTreeMap<&'a str, Param>,
    mode: ShapeMode<'a>,
    normalisation: &'static str,
    /// The blade the scale is taken on (from 1) and the blades' dominant
    /// family.
    reference_blade: usize,
    family: &'static str,
    /// conj(q)ᵀ Ã q of the rotor's mode as scaled.
    modal_mass: f64,
    form: &'static str,
    units: OrderedUnits<'a>,
    blades: Vec<RotorBladeOut<'a>>,
    /// Each hub coordinate's value as scaled, [re, im] (rad, or m for a
    /// translation; a translation's and a tilt's in the turning frame).
    hub: BTreeMap<&'a str, [f64; 2]>,
}

#[derive(Serialize)]
struct RotorBladeOut<'a> {
    blade: usize,
    columns: Ordered<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    side: Option<Vec<&'static str>>,
}

/// What `shapes` writes of a rotor: mode `k`'s shapes.
pub struct RotorShapeView<'a> {
    pub shapes: &'a auxblade::rotor::RotorShape,
    pub k: usize,
    pub mode: &'a Mode,
    pub blade: &'a str,
    pub form: ShapeForm,
    pub normalize: auxblade::modal::shapes::Normalize,
}

/// Render a rotor mode's shapes: CSV with a `blade` column (from 1) before
/// [`Shape::columns`]' (the hub's values are in the JSON), or JSON with
/// each blade's columns and the hub's values.
pub fn rotor_shape(p: &Study, view: &RotorShapeView<'_>, format: Format) -> Result<String, CliError> {
    let r = view.shapes;
    let cols: Vec<Vec<Column>> = r.blades.iter().map(|s| s.columns(view.form)).collect();
    let m = view.mode;
    match format {
        Format::Json => {
            let out = RotorShapeOut {
                program: format!("auxblade {}", env!("CARGO_PKG_VERSION")),
                blade: view.blade,
                rotor_speed_rpm: p.system.omega * 30.0 / std::f64::consts::PI,
                parameters: parameters(p),
                mode: ShapeMode::of(view.k, m),
                normalisation: view.normalize.describe(),
                reference_blade: r.reference + 1,
                family: r.family.name(),
                modal_mass: r.modal_mass,
                form: form_name(view.form),
                units: OrderedUnits(cols.first().map_or(&[][..], |c| &c[..])),
                blades: cols
                    .iter()
                    .zip(&r.blades)
                    .enumerate()
                    .map(|(k, (c, s))| RotorBladeOut { blade: k + 1, columns: Ordered(c), side: s.side_names() })
                    .collect(),
                hub: r.hub.iter().map(|(n, z)| (n.as_str(), [z.re, z.im])).collect(),
            };
            serde_json::to_string_pretty(&out).map(|s| s + "\n").map_err(|e| CliError::Internal(e.to_string()))
        }
        Format::Csv | Format::Table => {
            let sides = r.blades.first().and_then(|s| s.side_names());
            let mut names: Vec<&str> = cols.first().map_or(Vec::new(), |c| c.iter().map(|c| c.name.as_str()).collect());
            if sides.is_some() {
                names.insert(1, "side");
            }
            let mut o = format!("blade,{}\n", names.join(","));
            for (b, (c, s)) in cols.iter().zip(&r.blades).enumerate() {
                let sides = s.side_names();
                for i in 0..s.x.len() {
                    o.push_str(&(b + 1).to_string());
                    for (k, col) in c.iter().enumerate() {
                        o.push(',');
                        push_num(&mut o, col.values[i]);
                        if let (0, Some(s)) = (k, &sides) {
                            o.push(',');
                            o.push_str(s[i]);
                        }
                    }
                    o.push('\n');
                }
            }
            Ok(o)
        }
    }
}

/// The one number format of every CSV file: the shortest decimal that reads
/// back as the same f64 (ryu), `NaN`, `inf` or `-inf` otherwise. std's
/// float formatting was most of a sweep's run time; ryu is not.
pub fn push_num(out: &mut String, v: f64) {
    if v == 0.0 {
        // ryu's text for ±0, without the call (an undamped mode's Re s and ζ).
        out.push_str(if v.is_sign_negative() { "-0.0" } else { "0.0" });
    } else if v.is_finite() {
        out.push_str(ryu::Buffer::new().format_finite(v));
    } else {
        out.push_str(if v.is_nan() {
            "NaN"
        } else if v > 0.0 {
            "inf"
        } else {
            "-inf"
        });
    }
}

/// [`push_num`] into a new string.
pub fn num(v: f64) -> String {
    let mut s = String::new();
    push_num(&mut s, v);
    s
}

/// `v` with `digits` decimals, or in exponent form from 1e7 up (a stiff
/// spring's own mode would otherwise print a hundred digits).
fn fixed_or_exp(v: f64, digits: usize) -> String {
    if v.abs() >= 1e7 {
        format!("{v:.digits$e}")
    } else {
        format!("{v:.digits$}")
    }
}

/// A time history as CSV: t, the probes, q and λ per kept step.
pub fn history_csv(names: &response::table::Names, probes: &[Probe], h: &TimeHistory) -> String {
    let columns = response::table::history(names, probes);
    let mut out = columns.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(",");
    out.push('\n');
    for k in 0..h.t.len() {
        for (i, c) in columns.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            push_num(&mut out, c.at(h, k));
        }
        out.push('\n');
    }
    out
}

/// A time history as JSON, with the scheme's constants; `aux` names the
/// conditions file, `names` the q and λ of what ran (a blade or a rotor).
pub fn history_json(
    aux: &str,
    names: &response::table::Names,
    probes: &[Probe],
    h: &TimeHistory,
    o: &SimulateOptions,
) -> Result<String, CliError> {
    let alpha = response::Alpha::new(o.rho_inf);
    let v = serde_json::json!({
        "aux": aux,
        "scheme": {
            "method": "index-3 generalized-alpha (Arnold-Bruls), second order",
            "rho_inf": alpha.rho_inf, "alpha_m": alpha.alpha_m, "alpha_f": alpha.alpha_f,
            "gamma": alpha.gamma, "beta": alpha.beta, "dt_s": h.dt,
        },
        "max_condition_residual": h.max_residual,
        "t_s": h.t,
        "probes": probes.iter().zip(&h.probes).map(|(p, ys)| serde_json::json!({"name": p.name, "x_m": p.x, "unit": p.unit, "values": ys})).collect::<Vec<_>>(),
        "units": {"t": "s", "q": response::table::Q_UNIT, "lambda": response::table::LAMBDA_UNIT},
        "coordinates": names.coordinates,
        "q": h.q,
        "multipliers": names.multipliers,
        "lambda": h.lambda,
        "energy_j": h.energy,
    });
    serde_json::to_string_pretty(&v).map(|s| s + "\n").map_err(|e| CliError::Internal(e.to_string()))
}
/// A frequency or periodic response as CSV: amplitude, phase, real and
/// imaginary parts per probe and reaction.
pub fn frf_csv(study: &Study, probes: &[Probe], results: &[Harmonic]) -> String {
    let harmonics = results.first().is_some_and(|h| h.k.is_some());
    let cols = response::table::harmonic_table(study, probes, results);
    let mut out = String::new();
    if harmonics {
        out.push_str("harmonic,");
    }
    out.push_str("omega_rad_s");
    for (c, _) in &cols {
        let n = &c.name;
        let _ = write!(out, ",{n}_amp,{n}_phase_deg,{n}_re,{n}_im");
    }
    out.push('\n');
    for (k, h) in results.iter().enumerate() {
        if let Some(kk) = h.k {
            let _ = write!(out, "{kk},");
        }
        push_num(&mut out, h.omega);
        for (_, v) in &cols {
            let z = v[k];
            for x in [z.norm(), z.im.atan2(z.re).to_degrees(), z.re, z.im] {
                out.push(',');
                push_num(&mut out, x);
            }
        }
        out.push('\n');
    }
    out
}

/// A frequency or periodic response as JSON.
pub fn frf_json(study: &Study, probes: &[Probe], results: &[Harmonic]) -> Result<String, CliError> {
    let cols = response::table::harmonic_table(study, probes, results);
    let v = serde_json::json!({
        "aux": study.set.name,
        "convention": "q(t) = Re(X exp(i omega t)); amp = |X|, phase_deg = arg X",
        "omega_rad_s": results.iter().map(|h| h.omega).collect::<Vec<_>>(),
        "harmonic": results.iter().map(|h| h.k).collect::<Vec<_>>(),
        "columns": cols.iter().map(|(c, v)| serde_json::json!({"name": c.name, "unit": c.unit, "re": v.iter().map(|z| z.re).collect::<Vec<_>>(), "im": v.iter().map(|z| z.im).collect::<Vec<_>>()})).collect::<Vec<_>>(),
    });
    serde_json::to_string_pretty(&v).map(|s| s + "\n").map_err(|e| CliError::Internal(e.to_string()))
}

/// Render ElastoDyn's blade shapes: a table per shape (the mode used, the
/// coefficients, the misfit) and the ElastoDyn blade file's lines, or JSON.
pub fn elastodyn(
    report: &auxblade::front::ElastoDynReport,
    blade: &str,
    format: Format,
    checks: Option<(&[auxblade::front::elastodyn::DeckCheck], &std::path::Path)>,
) -> Result<String, CliError> {
    let p = &report.study;
    let rpm = p.blade.rotor_speed_rpm;
    let b = &p.model.basis;
    let kind = p.blade.kind;
    let [vn, wn] = [auxblade::modal::Family::Lag, auxblade::modal::Family::Flap].map(|f| kind.family_name(f));
    use auxblade::model::basis::Field;
    if format == Format::Json {
        #[derive(Serialize)]
        struct Out<'a> {
            blade: &'a str,
            rotor_speed_rpm: f64,
            coordinates: Coordinates,
            shapes: &'a [auxblade::front::elastodyn::FittedShape],
            #[serde(skip_serializing_if = "Option::is_none")]
            check: Option<&'a [auxblade::front::elastodyn::DeckCheck]>,
        }
        let out = Out {
            blade,
            rotor_speed_rpm: rpm,
            coordinates: Coordinates {
                lag: b.len(Field::V),
                flap: b.len(Field::W),
                torsion: b.len(Field::Phi),
                axial: None,
                total: b.n(),
                tower: kind == auxblade::model::ComponentKind::Tower,
            },
            shapes: &report.shapes,
            check: checks.map(|c| c.0),
        };
        return serde_json::to_string_pretty(&out).map(|s| s + "\n").map_err(|e| CliError::Internal(e.to_string()));
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "ElastoDyn {} mode shapes of {blade} at {} rpm ({} {vn}, {} {wn} coordinates); p(x) = c2 x^2 + … + c6 x^6, x = r/L, p(1) = 1",
        kind.name(),
        auxblade_grammar::print::fmt_g(rpm),
        b.len(Field::V),
        b.len(Field::W)
    );
    let _ = writeln!(
        s,
        "shape     mode  family  share%   freq (Hz)  implied (Hz)              c2              c3              c4              c5              c6       rms     cond"
    );
    for f in &report.shapes {
        let c = f.fit.coefficients;
        let _ = writeln!(
            s,
            "{:<8} {:>5}  {:<7} {:>6.1} {:>11.6} {:>13.6} {:>15} {:>15} {:>15} {:>15} {:>15} {:>9.1e} {:>8.1e}",
            f.name,
            f.mode,
            kind.family_name(f.family),
            100.0 * f.share,
            f.frequency_hz,
            f.implied_hz,
            auxblade::elastodyn::deck::fortran_e(c[0]),
            auxblade::elastodyn::deck::fortran_e(c[1]),
            auxblade::elastodyn::deck::fortran_e(c[2]),
            auxblade::elastodyn::deck::fortran_e(c[3]),
            auxblade::elastodyn::deck::fortran_e(c[4]),
            f.fit.rms,
            f.fit.condition
        );
    }
    if let Some((checks, path)) = checks {
        let _ =
            writeln!(s, "\nthe shapes of {} against these modes (rms of the file's polynomial less the mode, tip value 1)", path.display());
        let _ =
            writeln!(s, "(rms over the span; rms at stations: over the beam's stations, root included, as pyBmodes' validator takes it)");
        let _ = writeln!(s, "shape        rms  rms at stations   fit rms   implied (Hz)   mode (Hz)     sum c");
        for c in checks {
            let _ = writeln!(
                s,
                "{:<8} {:>8.1e} {:>16.4e} {:>9.1e} {:>14.6} {:>11.6} {:>9.6}",
                c.name, c.rms, c.rms_stations, c.fit_rms, c.implied_hz, c.frequency_hz, c.sum
            );
        }
    }
    let _ = writeln!(s, "\n# the ElastoDyn {} file's lines", kind.name());
    for f in &report.shapes {
        let what = match f.name {
            "BldFl1Sh" => "Flap mode 1",
            "BldFl2Sh" => "Flap mode 2",
            "TwFAM1Sh" => "Mode 1",
            "TwFAM2Sh" => "Mode 2",
            "TwSSM1Sh" => "Mode 1",
            "TwSSM2Sh" => "Mode 2",
            _ => "Edge mode 1",
        };
        for (k, c) in f.fit.coefficients.iter().enumerate() {
            let label = if k == 0 { what } else { "           " };
            let _ = writeln!(s, "{:>19}   {}({}) - {label}, coeff of x^{}", auxblade::elastodyn::deck::fortran_e(*c), f.name, k + 2, k + 2);
        }
    }
    Ok(s)
}
