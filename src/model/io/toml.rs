//! auxblade's TOML blade format (docs/blade.md, `examples/blades/`): the
//! top-level keys (`length`, `rotor_speed_rpm`, `hub_radius`,
//! `precone_deg`), a uniform `[section]` or `[[station]]` tables at `x` in
//! metres, `[coordinates]` per series and a `[tip_mass]` body; twists in
//! degrees, everything else in SI units, optional section columns 0 when
//! absent. Parsed into a span-preserving value tree, then validated by
//! hand, so that every error names its key path and source location and no
//! input panics.

use super::geometry::{self, Fault, InertiaNames, Positions, Value};
use crate::model::blade::*;
use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

const PROP_KEYS: [&str; 6] = ["flap_stiffness", "lag_stiffness", "torsion_stiffness", "mass", "chordwise_inertia", "flapwise_inertia"];

/// Optional section columns (default 0): twists in degrees, offsets in m.
const OPTIONAL_KEYS: [&str; 5] =
    ["structural_twist_deg", "inertial_twist_deg", "cg_offset", "tension_centre_offset", "shear_centre_offset"];

/// A TOML value with spans on every key and value.
enum Node {
    Float(f64),
    Int(i64),
    Bool(bool),
    Str,
    Datetime,
    Table(Vec<(Spanned<String>, Spanned<Node>)>),
    Array(Vec<Spanned<Node>>),
}

impl Node {
    fn type_name(&self) -> &'static str {
        match self {
            Node::Float(_) => "a float",
            Node::Int(_) => "an integer",
            Node::Bool(_) => "a boolean",
            Node::Str => "a string",
            Node::Datetime => "a datetime",
            Node::Table(_) => "a table",
            Node::Array(_) => "an array",
        }
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Node, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Node;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a TOML value")
            }
            fn visit_bool<E>(self, v: bool) -> Result<Node, E> {
                Ok(Node::Bool(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Node, E> {
                Ok(Node::Int(v))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Node, E> {
                Ok(i64::try_from(v).map_or(Node::Float(v as f64), Node::Int))
            }
            fn visit_f64<E>(self, v: f64) -> Result<Node, E> {
                Ok(Node::Float(v))
            }
            fn visit_str<E>(self, _: &str) -> Result<Node, E> {
                Ok(Node::Str)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut a: A) -> Result<Node, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = a.next_element::<Spanned<Node>>()? {
                    v.push(x);
                }
                Ok(Node::Array(v))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Node, A::Error> {
                let mut v = Vec::new();
                while let Some(k) = a.next_key::<Spanned<String>>()? {
                    if k.get_ref().starts_with("$__toml_private") {
                        // Datetimes are encoded as a one-entry map.
                        let _ = a.next_value::<de::IgnoredAny>()?;
                        while a.next_key::<de::IgnoredAny>()?.is_some() {
                            let _ = a.next_value::<de::IgnoredAny>()?;
                        }
                        return Ok(Node::Datetime);
                    }
                    let val = a.next_value::<Spanned<Node>>()?;
                    v.push((k, val));
                }
                Ok(Node::Table(v))
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Clone, Copy)]
struct Ctx<'a> {
    src: &'a str,
}

impl Ctx<'_> {
    fn err(&self, kind: BladeErrorKind, key: &str, span: Option<Range<usize>>, message: impl Into<String>) -> BladeError {
        let (line, col) = match &span {
            Some(s) => line_col(self.src, s.start),
            None => (1, 1),
        };
        BladeError::new(kind, key, message).at(line, col, span.unwrap_or(0..0))
    }

    /// A broken rule of [`geometry`] as an error at `span`.
    fn fault(&self, key: &str, span: Option<Range<usize>>, f: Fault) -> BladeError {
        self.err(f.kind, key, span, f.message).with_hint(f.hint)
    }
}

/// 1-based line and column (characters) of byte offset `pos`.
fn line_col(src: &str, pos: usize) -> (usize, usize) {
    let pos = pos.min(src.len());
    let mut pos = pos;
    while !src.is_char_boundary(pos) {
        pos -= 1;
    }
    let before = &src[..pos];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = src[line_start..pos].chars().count() + 1;
    (line, col)
}

type Entries = Vec<(Spanned<String>, Spanned<Node>)>;

/// A table being validated: its entries, its path and a span to blame for
/// missing keys.
struct Table<'n> {
    entries: &'n Entries,
    path: String,
    span: Option<Range<usize>>,
}

impl<'n> Table<'n> {
    fn key_path(&self, k: &str) -> String {
        if self.path.is_empty() {
            k.to_string()
        } else {
            format!("{}.{k}", self.path)
        }
    }

    fn check_keys(&self, cx: &Ctx, allowed: &[&str]) -> Result<(), BladeError> {
        for (k, _) in self.entries {
            if !allowed.contains(&k.get_ref().as_str()) {
                let mut e = cx.err(
                    BladeErrorKind::UnknownKey,
                    &self.key_path(k.get_ref()),
                    Some(k.span()),
                    format!("unknown key `{}`", k.get_ref()),
                );
                e.hint = Some(format!("expected one of: {}", allowed.join(", ")));
                return Err(e);
            }
        }
        Ok(())
    }

    fn get(&self, k: &str) -> Option<&'n Spanned<Node>> {
        self.entries.iter().find(|(key, _)| key.get_ref() == k).map(|(_, v)| v)
    }

    fn missing(&self, cx: &Ctx, k: &str) -> BladeError {
        let what = if self.path.is_empty() { "the top level".to_string() } else { format!("`{}`", self.path) };
        cx.err(BladeErrorKind::MissingKey, &self.key_path(k), self.span.clone(), format!("missing key `{k}` in {what}"))
    }

    fn number(&self, cx: &Ctx, k: &str) -> Result<Option<(f64, Range<usize>)>, BladeError> {
        let Some(v) = self.get(k) else {
            return Ok(None);
        };
        let x = match v.get_ref() {
            Node::Float(x) => *x,
            Node::Int(i) => *i as f64,
            other => {
                return Err(cx.err(
                    BladeErrorKind::WrongType,
                    &self.key_path(k),
                    Some(v.span()),
                    format!("expected a number, found {}", other.type_name()),
                ))
            }
        };
        let x = geometry::finite(Value::key(x)).map_err(|f| cx.fault(&self.key_path(k), Some(v.span()), f))?;
        Ok(Some((x, v.span())))
    }

    fn required(&self, cx: &Ctx, k: &str) -> Result<(f64, Range<usize>), BladeError> {
        self.number(cx, k)?.ok_or_else(|| self.missing(cx, k))
    }

    /// Required and [`geometry::positive`].
    fn positive(&self, cx: &Ctx, k: &str) -> Result<(f64, Range<usize>), BladeError> {
        let (x, s) = self.required(cx, k)?;
        let x = geometry::positive(Value::key(x)).map_err(|f| cx.fault(&self.key_path(k), Some(s.clone()), f))?;
        Ok((x, s))
    }

    /// Optional (default 0) and a [`geometry::magnitude`].
    fn magnitude(&self, cx: &Ctx, k: &str) -> Result<f64, BladeError> {
        match self.number(cx, k)? {
            None => Ok(0.0),
            Some((x, s)) => geometry::magnitude(Value::key(x)).map_err(|f| cx.fault(&self.key_path(k), Some(s), f)),
        }
    }

    fn sub_table(&self, cx: &Ctx, k: &str, v: &'n Spanned<Node>, key_span: Range<usize>, path: String) -> Result<Table<'n>, BladeError> {
        match v.get_ref() {
            Node::Table(entries) => Ok(Table { entries, path, span: Some(key_span) }),
            other => Err(cx.err(
                BladeErrorKind::WrongType,
                &self.key_path(k),
                Some(v.span()),
                format!("expected a table, found {}", other.type_name()),
            )),
        }
    }

    fn key_span(&self, k: &str) -> Option<Range<usize>> {
        self.entries.iter().find(|(key, _)| key.get_ref() == k).map(|(key, _)| key.span())
    }
}

/// The inertias by their keys, with their symbols.
const INERTIA_NAMES: InertiaNames = InertiaNames {
    chordwise: "chordwise_inertia",
    flapwise: "flapwise_inertia",
    symbols: true,
    hint: "a real airfoil section has MI_yy (chordwise) >= MI_zz (flapwise); the \
           propeller-moment stiffness Omega^2 (I_chord - I_flap) of torsion would be \
           negative and soften torsion, which can go unstable at high rotor speed; \
           check whether the two values are swapped (a Blade built in code is not checked)",
};

/// A section's properties; a tower's (`tower`) rotary inertias may be in
/// either order.
fn props(cx: &Ctx, t: &Table, tower: bool) -> Result<SectionProps, BladeError> {
    let mut v = [0.0; 6];
    for (slot, k) in v.iter_mut().zip(PROP_KEYS) {
        *slot = t.positive(cx, k)?.0;
    }
    let mut o = [0.0; 5];
    for (slot, k) in o.iter_mut().zip(OPTIONAL_KEYS) {
        *slot = t.number(cx, k)?.map_or(0.0, |(x, _)| x);
    }
    let p = SectionProps {
        flap_stiffness: v[0],
        lag_stiffness: v[1],
        torsion_stiffness: v[2],
        mass: v[3],
        chordwise_inertia: v[4],
        flapwise_inertia: v[5],
        structural_twist: o[0].to_radians(),
        inertial_twist: o[1].to_radians(),
        cg_offset: o[2],
        tension_centre_offset: o[3],
        shear_centre_offset: o[4],
        axial_stiffness: t.magnitude(cx, "axial_stiffness")?,
    };
    if !tower {
        geometry::inertia_order(p.chordwise_inertia, p.flapwise_inertia, &INERTIA_NAMES)
            .map_err(|f| cx.fault(&t.key_path("chordwise_inertia"), t.get("chordwise_inertia").map(|s| s.span()), f))?;
    }
    Ok(p)
}

/// A list of damping ratios (`[structural_damping]`): numbers in [0, 1),
/// at most [`MAX_DAMPED_MODES`].
fn ratios(cx: &Ctx, t: &Table, k: &str) -> Result<Vec<f64>, BladeError> {
    let Some(v) = t.get(k) else { return Ok(Vec::new()) };
    let path = t.key_path(k);
    let Node::Array(items) = v.get_ref() else {
        return Err(cx.err(
            BladeErrorKind::WrongType,
            &path,
            Some(v.span()),
            format!("expected an array of damping ratios, found {}", v.get_ref().type_name()),
        ));
    };
    if items.len() > MAX_DAMPED_MODES {
        return Err(cx.err(
            BladeErrorKind::OutOfRange,
            &path,
            Some(v.span()),
            format!("{} ratios: at most {MAX_DAMPED_MODES} modes are damped", items.len()),
        ));
    }
    items
        .iter()
        .map(|it| {
            let x = match it.get_ref() {
                Node::Float(x) => *x,
                Node::Int(i) => *i as f64,
                other => {
                    return Err(cx.err(
                        BladeErrorKind::WrongType,
                        &path,
                        Some(it.span()),
                        format!("expected a number, found {}", other.type_name()),
                    ))
                }
            };
            if !(0.0..1.0).contains(&x) {
                return Err(cx.err(
                    BladeErrorKind::OutOfRange,
                    &path,
                    Some(it.span()),
                    format!("{x}: a damping ratio (of critical, not percent) is from 0 to below 1"),
                ));
            }
            Ok(x)
        })
        .collect()
}

/// The most modes of one family `[structural_damping]` damps.
const MAX_DAMPED_MODES: usize = 8;

fn count(cx: &Ctx, t: &Table, k: &str, default: usize) -> Result<usize, BladeError> {
    let Some(v) = t.get(k) else {
        return Ok(default);
    };
    let max = Coordinates::MAX_PER_SERIES;
    match v.get_ref() {
        Node::Int(i) if *i >= 1 && *i as u64 <= max as u64 => Ok(*i as usize),
        Node::Int(i) => Err(cx.err(
            BladeErrorKind::OutOfRange,
            &t.key_path(k),
            Some(v.span()),
            format!("coordinate count must be between 1 and {max}, found {i}"),
        )),
        other => Err(cx.err(
            BladeErrorKind::WrongType,
            &t.key_path(k),
            Some(v.span()),
            format!("expected an integer, found {}", other.type_name()),
        )),
    }
}

/// The tower form's names (a file with a `[tower]` table): each table's
/// tower key and the blade key it is read as. A tower's v is fore-aft and
/// its w side-side ([`crate::model::ComponentKind::Tower`]).
const TOWER_NAMES: [(&str, &[(&str, &str)]); 5] = [
    (
        "section",
        &[
            ("fore_aft_stiffness", "lag_stiffness"),
            ("side_side_stiffness", "flap_stiffness"),
            ("fore_aft_inertia", "chordwise_inertia"),
            ("side_side_inertia", "flapwise_inertia"),
            ("torsion_stiffness", "torsion_stiffness"),
            ("mass", "mass"),
            ("axial_stiffness", "axial_stiffness"),
        ],
    ),
    (
        "top_mass",
        &[
            ("mass", "mass"),
            ("cm_fore_aft", "cm_offset"),
            ("cm_side_side", "cm_flap_offset"),
            ("cm_axial", "cm_axial"),
            ("fore_aft_inertia", "lag_inertia"),
            ("side_side_inertia", "flap_inertia"),
            ("yaw_inertia", "pitch_inertia"),
            ("fore_aft_side_side_product", "fore_aft_side_side_product"),
            ("fore_aft_yaw_product", "fore_aft_yaw_product"),
            ("side_side_yaw_product", "side_side_yaw_product"),
            ("inertia_only", "inertia_only"),
        ],
    ),
    ("coordinates", &[("fore_aft", "lag"), ("side_side", "flap"), ("torsion", "torsion"), ("base_translation", "root_translation")]),
    ("structural_damping", &[("fore_aft", "edge"), ("side_side", "flap")]),
    ("tower", &[("height", "length"), ("base_height", "hub_radius"), ("inertia_per_mass", "inertia_per_mass")]),
];

/// The products of inertia of a tower's top body, by key: the cross terms
/// of [`TipMass::products`].
const TOWER_PRODUCTS: [&str; 3] = ["fore_aft_side_side_product", "fore_aft_yaw_product", "side_side_yaw_product"];

/// The tower form read as the blade form: checks each table's keys under
/// their tower names, renames them, lifts `[tower]`'s keys to the top
/// (with `rotor_speed_rpm = 0`) and `[top_mass]` to `tip_mass`.
fn tower_as_blade(cx: &Ctx, entries: &mut Entries) -> Result<(), BladeError> {
    let top_keys = ["tower", "section", "station", "coordinates", "top_mass", "structural_damping"];
    Table { entries, path: String::new(), span: Some(0..0) }.check_keys(cx, &top_keys)?;
    let tower_span = entries.iter().find(|(k, _)| k.get_ref() == "tower").map(|(k, _)| k.span()).unwrap_or(0..0);
    let mut lifted = Vec::new();
    for (key, value) in entries.iter_mut() {
        let table = if key.get_ref() == "station" { "section" } else { key.get_ref().as_str() };
        let Some((_, names)) = TOWER_NAMES.iter().find(|(t, _)| *t == table) else { continue };
        let mut items: Vec<(String, &mut Spanned<Node>)> = Vec::new();
        if matches!(value.get_ref(), Node::Array(_)) {
            if let Node::Array(a) = value.get_mut() {
                items.extend(a.iter_mut().enumerate().map(|(i, v)| (format!("station[{i}]"), v)));
            }
        } else {
            items.push((key.get_ref().clone(), &mut *value));
        }
        for (path, item) in items {
            let span = item.span();
            let Node::Table(t) = item.get_mut() else {
                return Err(cx.err(BladeErrorKind::WrongType, &path, Some(span), "expected a table"));
            };
            let mut allowed: Vec<&str> = names.iter().map(|n| n.0).collect();
            if table == "section" {
                allowed.push("x");
            }
            Table { entries: t, path: path.clone(), span: Some(span) }.check_keys(cx, &allowed)?;
            for (k, _) in t.iter_mut() {
                if let Some((_, blade)) = names.iter().find(|(tw, _)| tw == k.get_ref()) {
                    *k = Spanned::new(k.span(), blade.to_string());
                }
            }
        }
        if key.get_ref() == "tower" {
            if let Node::Table(t) = value.get_mut() {
                lifted.append(t);
            }
        } else if key.get_ref() == "top_mass" {
            *key = Spanned::new(key.span(), "tip_mass".to_string());
        }
    }
    entries.retain(|(k, _)| k.get_ref() != "tower");
    if !lifted.iter().any(|(k, _)| k.get_ref() == "length") {
        return Err(cx.err(BladeErrorKind::MissingKey, "tower.height", Some(tower_span), "missing key `height` in `tower`"));
    }
    entries.extend(lifted);
    entries.push((Spanned::new(tower_span.clone(), "rotor_speed_rpm".into()), Spanned::new(tower_span, Node::Int(0))));
    Ok(())
}

/// An error of the tower form read as the blade form, in the tower's names.
fn in_tower_names(mut e: BladeError) -> BladeError {
    let swap = |s: &str| -> String {
        let mut out = s.to_string();
        for (_, names) in TOWER_NAMES {
            for (tower, blade) in names.iter() {
                if tower != blade {
                    out = out.replace(&format!("`{blade}`"), &format!("`{tower}`")).replace(&format!(".{blade}"), &format!(".{tower}"));
                }
            }
        }
        out.replace("tip_mass", "top_mass")
    };
    let key = if e.key == "length" {
        "tower.height".to_string()
    } else if e.key == "hub_radius" {
        "tower.base_height".to_string()
    } else {
        swap(&format!(".{}", e.key))[1..].to_string()
    };
    e.key = key;
    e.message = swap(&e.message).into();
    e.hint = e.hint.map(|h| swap(&h));
    e
}

pub(super) fn parse(src: &str) -> Result<Blade, BladeError> {
    let cx = Ctx { src };
    let mut root: Node = toml::from_str(src).map_err(|e| {
        let mut err = cx.err(BladeErrorKind::Syntax, "", e.span(), e.message().trim().replace('\n', "; "));
        if e.span().is_none() {
            err.span = None;
        }
        err
    })?;
    let Node::Table(entries) = &mut root else {
        return Err(cx.err(BladeErrorKind::Syntax, "", None, "expected a TOML table"));
    };
    let tower = entries.iter().any(|(k, _)| k.get_ref() == "tower");
    if tower {
        tower_as_blade(&cx, entries)?;
    }
    parse_tree(&cx, entries, tower).map_err(|e| if tower { in_tower_names(e) } else { e })
}

/// The blade form, validated (a tower's already renamed, `tower`).
fn parse_tree(cx: &Ctx, entries: &Entries, tower: bool) -> Result<Blade, BladeError> {
    let cx = *cx;
    let top = Table { entries, path: String::new(), span: Some(0..0) };
    top.check_keys(
        &cx,
        &[
            "length",
            "rotor_speed_rpm",
            "hub_radius",
            "precone_deg",
            "bmodes_linear",
            "inertia_per_mass",
            "section",
            "station",
            "coordinates",
            "tip_mass",
            "structural_damping",
        ],
    )?;
    let flag = |key: &str| match top.get(key).map(|v| v.get_ref()) {
        None => Ok(false),
        Some(Node::Bool(b)) => Ok(*b),
        Some(other) => Err(cx.err(
            BladeErrorKind::WrongType,
            key,
            top.get(key).map(|v| v.span()),
            format!("expected a boolean, found {}", other.type_name()),
        )),
    };
    let bmodes_linear = flag("bmodes_linear")?;
    let inertia_per_mass = flag("inertia_per_mass")?;
    let (length, _) = top.positive(&cx, "length")?;
    let (rpm, rpm_span) = top.required(&cx, "rotor_speed_rpm")?;
    let rpm = geometry::not_negative(Value::key(rpm)).map_err(|f| cx.fault("rotor_speed_rpm", Some(rpm_span), f))?;
    let hub_radius = top.magnitude(&cx, "hub_radius")?;
    let precone = match top.number(&cx, "precone_deg")? {
        None => 0.0,
        Some((x, span)) => geometry::precone(x).map_err(|f| cx.fault("precone_deg", Some(span), f))?,
    };

    let sections = match (top.get("section"), top.get("station")) {
        (Some(_), Some(_)) => {
            return Err(cx.err(
                BladeErrorKind::UnknownKey,
                "station",
                top.key_span("station"),
                "give either `[section]` (uniform) or `[[station]]` tables, not both",
            ))
        }
        (None, None) => {
            let mut e = top.missing(&cx, "section");
            e.hint = Some("add a `[section]` table or `[[station]]` tables".into());
            return Err(e);
        }
        (Some(v), None) => {
            let ks = top.key_span("section").unwrap_or(0..0);
            let t = top.sub_table(&cx, "section", v, ks, "section".into())?;
            let keys: Vec<&str> = PROP_KEYS.iter().chain(&OPTIONAL_KEYS).copied().collect();
            t.check_keys(&cx, &keys)?;
            Sections::Uniform(props(&cx, &t, tower)?)
        }
        (None, Some(v)) => Sections::Tabulated(stations(&cx, &top, v, length, tower)?),
    };

    let coordinates = match top.get("coordinates") {
        None => Coordinates::paper(),
        Some(v) => {
            let ks = top.key_span("coordinates").unwrap_or(0..0);
            let t = top.sub_table(&cx, "coordinates", v, ks, "coordinates".into())?;
            t.check_keys(&cx, &["lag", "flap", "torsion", "root_translation"])?;
            let d = Coordinates::paper();
            let root_translation = match t.get("root_translation") {
                None => d.root_translation,
                Some(b) => match b.get_ref() {
                    Node::Bool(b) => *b,
                    other => {
                        return Err(cx.err(
                            BladeErrorKind::WrongType,
                            "coordinates.root_translation",
                            Some(b.span()),
                            format!("expected a boolean, found {}", other.type_name()),
                        ))
                    }
                },
            };
            Coordinates {
                lag: count(&cx, &t, "lag", d.lag)?,
                flap: count(&cx, &t, "flap", d.flap)?,
                torsion: count(&cx, &t, "torsion", d.torsion)?,
                root_translation,
            }
        }
    };
    let tip_mass = match top.get("tip_mass") {
        None => TipMass::default(),
        Some(v) => {
            let ks = top.key_span("tip_mass").unwrap_or(0..0);
            let t = top.sub_table(&cx, "tip_mass", v, ks, "tip_mass".into())?;
            let mut keys =
                vec!["mass", "lag_inertia", "flap_inertia", "pitch_inertia", "cm_offset", "cm_flap_offset", "cm_axial", "inertia_only"];
            keys.extend(if tower { TOWER_PRODUCTS } else { ["ixy", "izx", "iyz"] });
            t.check_keys(&cx, &keys)?;
            // Given but not modelled: never ignored without a word.
            for k in if tower { [].as_slice() } else { ["ixy", "izx", "iyz"].as_slice() } {
                if let Some((x, span)) = t.number(&cx, k)? {
                    if x != 0.0 {
                        let mut e = cx.err(
                            BladeErrorKind::NotModelled,
                            &t.key_path(k),
                            Some(span),
                            format!("{x}: products of inertia are not modelled"),
                        );
                        e.hint = Some(
                            "give 0 (or remove the key): the tip body's inertias are taken about axes along the blade's x, v and w".into(),
                        );
                        return Err(e);
                    }
                }
            }
            let offset = |k: &str| -> Result<f64, BladeError> { Ok(t.number(&cx, k)?.map_or(0.0, |(x, _)| x)) };
            TipMass {
                mass: t.magnitude(&cx, "mass")?,
                cm_offset: offset("cm_offset")?,
                cm_flap_offset: offset("cm_flap_offset")?,
                cm_axial: offset("cm_axial")?,
                pitch_inertia: t.magnitude(&cx, "pitch_inertia")?,
                flap_inertia: t.magnitude(&cx, "flap_inertia")?,
                lag_inertia: t.magnitude(&cx, "lag_inertia")?,
                inertia_only: match t.get("inertia_only").map(|v| v.get_ref()) {
                    None => false,
                    Some(Node::Bool(b)) => *b,
                    Some(other) => {
                        return Err(cx.err(
                            BladeErrorKind::WrongType,
                            &t.key_path("inertia_only"),
                            t.get("inertia_only").map(|v| v.span()),
                            format!("expected a boolean, found {}", other.type_name()),
                        ))
                    }
                },
                products: if tower {
                    [offset(TOWER_PRODUCTS[0])?, offset(TOWER_PRODUCTS[1])?, offset(TOWER_PRODUCTS[2])?]
                } else {
                    [0.0; 3]
                },
            }
        }
    };
    let structural_damping = match top.get("structural_damping") {
        None => StructuralDamping::default(),
        Some(v) => {
            let ks = top.key_span("structural_damping").unwrap_or(0..0);
            let t = top.sub_table(&cx, "structural_damping", v, ks, "structural_damping".into())?;
            t.check_keys(&cx, &["flap", "edge"])?;
            StructuralDamping { flap: ratios(&cx, &t, "flap")?, edge: ratios(&cx, &t, "edge")? }
        }
    };
    let blade = Blade {
        length,
        rotor_speed_rpm: rpm,
        hub_radius,
        sections,
        coordinates,
        tip_mass,
        precone,
        structural_damping,
        kind: if tower { crate::model::ComponentKind::Tower } else { crate::model::ComponentKind::Blade },
        bmodes_linear,
        inertia_per_mass,
    };
    geometry::precone_with_offset(&blade).map_err(|f| cx.fault("precone_deg", top.get("precone_deg").map(|v| v.span()), f))?;
    Ok(blade)
}

fn stations(cx: &Ctx, top: &Table, v: &Spanned<Node>, length: f64, tower: bool) -> Result<Vec<Station>, BladeError> {
    let Node::Array(items) = v.get_ref() else {
        return Err(cx.err(
            BladeErrorKind::WrongType,
            "station",
            Some(v.span()),
            format!("expected an array of tables (`[[station]]`), found {}", v.get_ref().type_name()),
        ));
    };
    let positions = Positions::Length(length);
    positions.count(items.len() as f64).map_err(|f| cx.fault("station", top.key_span("station"), f))?;
    let mut out: Vec<Station> = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let path = format!("station[{i}]");
        let Node::Table(entries) = item.get_ref() else {
            return Err(cx.err(
                BladeErrorKind::WrongType,
                &path,
                Some(item.span()),
                format!("expected a table, found {}", item.get_ref().type_name()),
            ));
        };
        let t = Table { entries, path: path.clone(), span: Some(item.span()) };
        let mut keys = vec!["x"];
        keys.extend(PROP_KEYS);
        keys.extend(OPTIONAL_KEYS);
        keys.push("axial_stiffness");
        t.check_keys(cx, &keys)?;
        let (x, xs) = t.required(cx, "x")?;
        let x = positions.station(i, items.len(), x, out.last().map(|s| s.x)).map_err(|f| cx.fault(&format!("{path}.x"), Some(xs), f))?;
        let props = props(cx, &t, tower)?;
        out.push(Station { x, props });
    }
    // An axial stiffness gives the blade its axial field, which needs it
    // on the whole span.
    let offset = out.iter().any(|s| s.props.tension_centre_offset != s.props.shear_centre_offset);
    if offset && out.iter().any(|s| s.props.axial_stiffness > 0.0) {
        if let Some(i) = out.iter().position(|s| s.props.axial_stiffness == 0.0) {
            return Err(cx.err(
                BladeErrorKind::Stations,
                &format!("station[{i}].axial_stiffness"),
                Some(items[i].span()),
                "other stations give axial_stiffness and the tension centre is off the shear centre, so the blade stretches (an axial field u) and needs a positive axial_stiffness at every station",
            ));
        }
    }
    Ok(out)
}
