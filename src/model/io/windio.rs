//! A WindIO turbine yaml's blade: `components.blade.elastic_properties_mb.six_x_six`,
//! its `stiff_matrix` and `inertia_matrix` (rows of the 21 upper-triangle
//! entries of each station's 6×6, on their own `grid`; or windIO 2's named
//! entries, `stiffness_matrix` K11 … K66 and `inertia_matrix` mass, cm_x,
//! cm_y, i_edge, i_flap, i_plr, i_cp, with the twist in degrees:
//! `named_matrix`; or windIO 1's per-quantity HAWC2 form,
//! `timoschenko_hawc`, built into the same 6×6: `per_quantity`), its reference axis
//! (`z` gives the length, `x` and `y` the prebend and sweep, which are not
//! modelled) and its `twist` (radians, towards feather); the hub radius is
//! half `components.hub.diameter`. The 6×6 sections are reduced by
//! [`super::section6`]. The yaml is read by saphyr, whose node spans
//! locate every error; anchors and aliases (`*id001`) resolve as YAML says.
//!
//! The tower (`components.tower`, asked for by [`ReadOptions::component`])
//! is a steel tube: `outer_shape_bem.outer_diameter` and the summed wall
//! thickness of `internal_structure_2d_fem.layers` (one material, found in
//! `materials` by name: `E`, `G` or else E/2(1+ν), `rho`), its height the
//! span of `reference_axis.z` and its base the first z. Each station's
//! properties are the exact tube's, A = π(D² − d²)/4, I = π(D⁴ − d⁴)/64,
//! J = 2I: EI = E·I fore-aft and side-side, GJ = G·J, EA = E·A, mass
//! ρ·A times `outfitting_factor`, rotary inertias ρ·I (the outfitting
//! mass is taken as carrying none, as pyBmodes takes it). Stations are the
//! yaml's grid with each interval split until the diameter and the wall
//! change by at most 0.35 % across a part ([`TOWER_STEP`]), so the linear
//! interpolation between stations follows the tube's EI ∝ D³t to about
//! 1e-5. The yaml's wall steps (two stations 1 mm apart) are kept as they
//! are. A WindIO tower has no lumped rotor-nacelle
//! body (IEA-15's yaml gives none): it is read bare, and a note says so.
//!
//! WindIO gives no operating speed for the structure: the blade is read at
//! 0 rpm (override `rotor_speed_rpm` to spin it), and the hub's cone angle
//! is not applied (the model takes no precone together with section
//! offsets, and a 6×6 section always has them). Both are said in a note.

use super::section6::{self, Bad, Table};
use super::{BladeFormat, BladeInput, ReadNote, ReadOptions, DEFAULT_COORDINATES};
use crate::model::blade::*;
use crate::model::ComponentKind;
use saphyr::{LoadableYamlNode, MarkedYaml, Marker};
use std::path::Path;

/// The source, for locating nodes.
struct Doc<'a> {
    src: &'a str,
    path: &'a Path,
}

impl Doc<'_> {
    /// An error at a yaml marker (line 1-based, column 0-based).
    fn error(&self, kind: BladeErrorKind, key: &str, at: Option<Marker>, message: impl Into<String>) -> BladeError {
        let e = BladeError::new(kind, key, message);
        match at {
            Some(m) => {
                // A marker past the end (a syntax error at end of input)
                // is put on the last line.
                let last = self.src.split('\n').count().max(1);
                let (line, col) = if m.line() > last { (last, 0) } else { (m.line().max(1), m.col()) };
                let start: usize = self.src.split_inclusive('\n').take(line - 1).map(str::len).sum();
                let rest = self.src.get(start..).unwrap_or("");
                let off: usize = rest.chars().take_while(|c| *c != '\n').take(col).map(char::len_utf8).sum();
                e.at(line, col + 1, start + off..start + off)
            }
            None => e,
        }
    }

    fn missing(&self, key: &str, parent: &MarkedYaml) -> BladeError {
        self.error(BladeErrorKind::MissingKey, key, Some(parent.span.start), format!("missing `{key}` in the WindIO file"))
    }
}

/// The node at a key path below `n`.
fn get<'a, 'b>(n: &'a MarkedYaml<'b>, path: &[&str]) -> Option<&'a MarkedYaml<'b>> {
    path.iter().try_fold(n, |n, k| n.data.as_mapping_get(k))
}

/// A number (an integer or a float).
fn number(n: &MarkedYaml) -> Option<f64> {
    n.data.as_floating_point().or_else(|| n.data.as_integer().map(|i| i as f64))
}

/// A sequence of numbers at `key` of `n`.
fn numbers(doc: &Doc, n: &MarkedYaml, key: &str, name: &str) -> Result<Vec<f64>, BladeError> {
    let s = get(n, &[key]).ok_or_else(|| doc.missing(&format!("{name}.{key}"), n))?;
    let seq = s
        .data
        .as_sequence()
        .ok_or_else(|| doc.error(BladeErrorKind::WrongType, &format!("{name}.{key}"), Some(s.span.start), "expected a list of numbers"))?;
    seq.iter()
        .map(|x| {
            number(x).filter(|v| v.is_finite()).ok_or_else(|| {
                doc.error(BladeErrorKind::WrongType, &format!("{name}.{key}"), Some(x.span.start), "expected a finite number")
            })
        })
        .collect()
}

/// A `{grid, values}` table of numbers: grids from 0 to 1, increasing.
fn table(doc: &Doc, n: &MarkedYaml, name: &str) -> Result<Vec<(f64, f64)>, BladeError> {
    let grid = grid(doc, n, name)?;
    let values = numbers(doc, n, "values", name)?;
    if values.len() != grid.len() {
        return Err(doc.error(
            BladeErrorKind::Stations,
            &format!("{name}.values"),
            Some(n.span.start),
            format!("{} values for a grid of {}", values.len(), grid.len()),
        ));
    }
    Ok(grid.into_iter().zip(values).collect())
}

/// A grid: increasing, from 0 to 1 (ends within 1e-9).
fn grid(doc: &Doc, n: &MarkedYaml, name: &str) -> Result<Vec<f64>, BladeError> {
    let g = numbers(doc, n, "grid", name)?;
    let at = get(n, &["grid"]).map(|g| g.span.start);
    let bad = |m: String| doc.error(BladeErrorKind::Stations, &format!("{name}.grid"), at, m);
    if g.len() < 2 || g[0].abs() > 1e-9 || (g[g.len() - 1] - 1.0).abs() > 1e-9 {
        return Err(bad(format!("a grid must run from 0 to 1 in at least two points, found {g:?}")));
    }
    if let Some(w) = g.windows(2).find(|w| w[1] <= w[0]) {
        return Err(bad(format!("a grid must increase: {} after {}", w[1], w[0])));
    }
    Ok(g)
}

/// A `{grid, values}` table of 6×6 matrices (21 upper-triangle entries a row).
fn matrices(doc: &Doc, n: &MarkedYaml, name: &str) -> Result<(Table, Vec<Marker>), BladeError> {
    let g = grid(doc, n, name)?;
    let v = get(n, &["values"]).ok_or_else(|| doc.missing(&format!("{name}.values"), n))?;
    let rows = v.data.as_sequence().ok_or_else(|| {
        doc.error(BladeErrorKind::WrongType, &format!("{name}.values"), Some(v.span.start), "expected a list of rows of 21 numbers")
    })?;
    if rows.len() != g.len() {
        return Err(doc.error(
            BladeErrorKind::Stations,
            &format!("{name}.values"),
            Some(v.span.start),
            format!("{} rows for a grid of {}", rows.len(), g.len()),
        ));
    }
    let mut out = Vec::with_capacity(rows.len());
    for (f, r) in g.into_iter().zip(rows) {
        let vals: Option<Vec<f64>> = r.data.as_sequence().and_then(|s| s.iter().map(|x| number(x).filter(|v| v.is_finite())).collect());
        let m = vals.as_deref().and_then(section6::from_upper).ok_or_else(|| {
            doc.error(
                BladeErrorKind::WrongType,
                &format!("{name}.values"),
                Some(r.span.start),
                "expected a row of the 21 upper-triangle entries of a 6×6 matrix (K11, K12, …, K16, K22, …, K66), finite numbers",
            )
        })?;
        out.push((f, m));
    }
    Ok((out, rows.iter().map(|r| r.span.start).collect()))
}

/// Which named-entry matrix (windIO 2).
#[derive(Clone, Copy, PartialEq)]
enum Named {
    Stiffness,
    Inertia,
}

/// The 21 names of windIO 2's stiffness entries, in the order of a six_x_six
/// row (the upper triangle, row by row).
const K_NAMES: [&str; 21] = [
    "K11", "K12", "K13", "K14", "K15", "K16", "K22", "K23", "K24", "K25", "K26", "K33", "K34", "K35", "K36", "K44", "K45", "K46", "K55",
    "K56", "K66",
];

/// The names of windIO 2's inertia entries.
const I_NAMES: [&str; 7] = ["mass", "cm_x", "cm_y", "i_edge", "i_flap", "i_plr", "i_cp"];

/// A windIO 2 named-entry matrix (`{grid, K11, …, K66}` or `{grid, mass,
/// cm_x, cm_y, i_edge, i_flap, i_plr, i_cp}`) as the six_x_six rows it
/// names. The stiffness entries are the upper triangle by name; the inertia
/// matrix is windIO's converter's (v1p0_v2p0.py, the inverse of its
/// `cm_x = M₂₆/m`, `cm_y = −M₁₆/m`, `i_cp = −M₄₅`): M₁₁ = M₂₂ = M₃₃ = m,
/// M₁₆ = −m cm_y, M₂₆ = m cm_x, M₃₄ = m cm_y, M₃₅ = −m cm_x, M₄₄ = i_edge,
/// M₄₅ = −i_cp, M₅₅ = i_flap, M₆₆ = i_plr. Entries left out are 0 (the
/// stiffness's couplings; an inertia entry other than `mass` and the three
/// inertias), as the schema allows. Each row is located at its grid value.
fn named_matrix(doc: &Doc, n: &MarkedYaml, name: &str, kind: Named) -> Result<(Table, Vec<Marker>), BladeError> {
    let g = grid(doc, n, name)?;
    let at: Vec<Marker> =
        get(n, &["grid"]).and_then(|s| s.data.as_sequence()).map(|s| s.iter().map(|x| x.span.start).collect()).unwrap_or_default();
    let names: &[&str] = if kind == Named::Stiffness { &K_NAMES } else { &I_NAMES };
    let required: &[&str] =
        if kind == Named::Stiffness { &["K11", "K22", "K33", "K44", "K55", "K66"] } else { &["mass", "i_edge", "i_flap", "i_plr"] };
    let mut cols = Vec::with_capacity(names.len());
    for &k in names {
        let col = match get(n, &[k]) {
            Some(_) => numbers(doc, n, k, name)?,
            None if required.contains(&k) => return Err(doc.missing(&format!("{name}.{k}"), n)),
            None => vec![0.0; g.len()],
        };
        if col.len() != g.len() {
            return Err(doc.error(
                BladeErrorKind::Stations,
                &format!("{name}.{k}"),
                get(n, &[k]).map(|v| v.span.start),
                format!("{} values for a grid of {}", col.len(), g.len()),
            ));
        }
        cols.push(col);
    }
    let mut out = Vec::with_capacity(g.len());
    for (i, &f) in g.iter().enumerate() {
        let row: Vec<f64> = if kind == Named::Stiffness {
            cols.iter().map(|c| c[i]).collect()
        } else {
            let [m, cx, cy, ie, ifl, ip, icp] = std::array::from_fn(|j| cols[j][i]);
            let mut r = vec![0.0; 21];
            (r[0], r[6], r[11]) = (m, m, m);
            (r[5], r[10], r[12], r[13]) = (-m * cy, m * cx, m * cy, -m * cx);
            (r[15], r[16], r[18], r[20]) = (ie, -icp, ifl, ip);
            r
        };
        let m = section6::from_upper(&row).ok_or_else(|| {
            doc.error(BladeErrorKind::WrongType, &format!("{name}.{}", names[0]), at.get(i).copied(), "expected finite numbers")
        })?;
        out.push((f, m));
    }
    let markers = if at.len() == g.len() { at } else { vec![n.span.start; g.len()] };
    Ok((out, markers))
}

/// The form a blade's sections are given in.
#[derive(Clone, Copy, PartialEq)]
enum Form {
    /// windIO 1's `six_x_six`: rows of 21 upper-triangle entries.
    SixBySix,
    /// windIO 2's named entries (K11 … K66; mass, cm_x, …).
    Named,
    /// windIO 1's `timoschenko_hawc`: HAWC2's st-file quantities.
    PerQuantity,
}

/// The quantities of windIO 1's `timoschenko_hawc` (HAWC2's st-file
/// columns, r aside), and whether each must be positive.
const PER_QUANTITY: [(&str, bool); 18] = [
    ("A", true),
    ("E", true),
    ("G", true),
    ("I_x", true),
    ("I_y", true),
    ("K", true),
    ("dm", true),
    ("k_x", true),
    ("k_y", true),
    ("ri_x", true),
    ("ri_y", true),
    ("pitch", false),
    ("x_cg", false),
    ("x_e", false),
    ("x_sh", false),
    ("y_cg", false),
    ("y_e", false),
    ("y_sh", false),
];

/// windIO 1's per-quantity HAWC2 form (`timoschenko_hawc`) as the stiffness
/// and inertia 6×6 tables of [`section6`], at every point of any
/// quantity's grid (each quantity interpolated linearly there), located at
/// the form's key; and the largest fraction by which the polar inertia
/// would fall if the radii of gyration were about the elastic centre.
///
/// HAWC2's quantities are in its c2 frame (x along the chord towards the
/// leading edge, y normal to it, z along the span), turned by the twist;
/// this module's frame has axis 1 = y and axis 2 = −x, so a point (x, y)
/// is (y, −x) here, and the structural pitch, a turn about z, is β. The
/// stiffnesses: EA = E·A, lag = E·I_y (about the principal axis y_e, nearest
/// axis 1), flap = E·I_x, GJ = G·K (at the shear centre), shear k_y·G·A
/// along y_e and k_x·G·A along x_e; the elastic centre (x_e, y_e) is the
/// tension centre. The inertia: the mass dm at (x_cg, y_cg), rotary
/// dm·ri_y² about y_e and dm·ri_x² about x_e through the mass centre.
/// That last reading is measured, not assumed: the IEA-15-240-RWT HAWC2
/// st file gives rotary inertias that match its BeamDyn 6×6 sections to
/// 0.1 % about the mass centre and are 9 % off about the elastic centre
/// (docs/blade.md, "6×6 sections"). The pitch is in radians, as windIO 1
/// gives every angle.
#[allow(clippy::type_complexity)]
fn per_quantity(doc: &Doc, t: &MarkedYaml) -> Result<(Table, Table, Vec<Marker>, f64), BladeError> {
    let mut tables = Vec::with_capacity(PER_QUANTITY.len());
    for (name, positive) in PER_QUANTITY {
        let n = get(t, &[name]).ok_or_else(|| doc.missing(&format!("timoschenko_hawc.{name}"), t))?;
        let tab = table(doc, n, &format!("timoschenko_hawc.{name}"))?;
        let limit = if name == "pitch" { std::f64::consts::FRAC_PI_2 } else { f64::INFINITY };
        if let Some(i) = tab.iter().position(|(_, v)| (positive && *v <= 0.0) || v.abs() > limit) {
            let at = get(n, &["values"]).and_then(|v| v.data.as_sequence_get(i)).map_or(n.span.start, |v| v.span.start);
            let (message, hint) = if positive {
                (format!("{name} must be positive, found {}", tab[i].1), None)
            } else {
                (format!("a structural pitch of {} rad is beyond ±90°", tab[i].1), Some("windIO 1 gives angles in radians".to_string()))
            };
            return Err(doc
                .error(BladeErrorKind::OutOfRange, &format!("timoschenko_hawc.{name}.values"), Some(at), message)
                .with_hint(hint));
        }
        tables.push(tab);
    }
    let mut points: Vec<f64> = tables.iter().flatten().map(|(f, _)| *f).collect();
    points.sort_by(f64::total_cmp);
    points.dedup_by(|a, b| (*a - *b).abs() <= 1e-12);
    let (mut stiff, mut inertia, mut polar) = (Vec::with_capacity(points.len()), Vec::with_capacity(points.len()), 0.0f64);
    for &f in &points {
        let [a, e, g, ix, iy, k, dm, kx, ky, rix, riy, pitch, xcg, xe, xsh, ycg, ye, ysh]: [f64; 18] =
            std::array::from_fn(|i| value_at(&tables[i], f));
        let p = section6::PerQuantity {
            ea: e * a,
            lag: e * iy,
            flap: e * ix,
            gj: g * k,
            shear_stiffness: [ky * g * a, kx * g * a],
            beta: pitch,
            tension: [ye, -xe],
            shear: [ysh, -xsh],
            mass: dm,
            centre: [ycg, -xcg],
            rotary: [dm * riy * riy, dm * rix * rix],
        };
        polar = polar.max(((xcg - xe).powi(2) + (ycg - ye).powi(2)) / (rix * rix + riy * riy));
        let (km, mm) = section6::per_quantity_matrices(&p);
        stiff.push((f, km));
        inertia.push((f, mm));
    }
    Ok((stiff, inertia, vec![t.span.start; points.len()], polar))
}

/// The WindIO blade, or its tower when asked ([`ReadOptions::component`]).
pub(super) fn read(path: &Path, src: &str, options: &ReadOptions) -> Result<BladeInput, BladeError> {
    let doc = Doc { src, path };
    let docs = MarkedYaml::load_from_str(src).map_err(|e| {
        doc.error(BladeErrorKind::Syntax, "", Some(*e.marker()), format!("YAML: {}", e.info())).in_file(Some(path.to_path_buf()))
    })?;
    let root = docs.first().ok_or_else(|| doc.error(BladeErrorKind::Syntax, "", None, "the WindIO file is empty"))?;
    if options.component == Some(ComponentKind::Tower) {
        return tower(&doc, root);
    }
    let blade = get(root, &["components", "blade"]).ok_or_else(|| doc.missing("components.blade", root))?;
    // windIO 1.x: `elastic_properties_mb.six_x_six` with rows of 21 numbers
    // and the twist in radians; windIO 2.x: named entries (K11 … K66; mass,
    // cm_x, …) under `elastic_properties_mb` or `elastic_properties`, angles
    // in degrees.
    let named = [&["elastic_properties_mb"][..], &["elastic_properties"], &["structure", "elastic_properties"]]
        .into_iter()
        .filter_map(|p| get(blade, p))
        .find(|n| get(n, &["stiffness_matrix", "K11"]).is_some() || get(n, &["inertia_matrix", "mass"]).is_some());
    let (s6, form) = match (get(blade, &["elastic_properties_mb", "six_x_six"]), named) {
        (Some(s), _) => (s, Form::SixBySix),
        (None, Some(n)) => (n, Form::Named),
        (None, None) => match get(blade, &["elastic_properties_mb", "timoschenko_hawc"]) {
            Some(t) => (t, Form::PerQuantity),
            None => {
                return Err(doc.missing("components.blade.elastic_properties_mb.six_x_six", blade).with_hint(Some(
                    "a blade's sections: windIO 1's elastic_properties_mb.six_x_six (stiff_matrix, inertia_matrix) or timoschenko_hawc (E, G, A, I_x, …), or windIO 2's elastic_properties(_mb) with stiffness_matrix (K11 … K66) and inertia_matrix (mass, cm_x, …)".into(),
                )));
            }
        },
    };
    let named = form == Form::Named;
    let axis = get(s6, &["reference_axis"])
        .or_else(|| get(blade, &["reference_axis"]))
        .or_else(|| get(blade, &["outer_shape_bem", "reference_axis"]))
        .or_else(|| get(blade, &["outer_shape", "reference_axis"]))
        .ok_or_else(|| doc.missing("six_x_six.reference_axis", s6))?;
    let zn = get(axis, &["z"]).ok_or_else(|| doc.missing("reference_axis.z", axis))?;
    let z = table(&doc, zn, "reference_axis.z")?;
    let length = z[z.len() - 1].1 - z[0].1;
    if !(length > 0.0 && length < super::PHYSICAL_RANGE.1) {
        return Err(doc.error(
            BladeErrorKind::OutOfRange,
            "reference_axis.z",
            Some(zn.span.start),
            format!("the blade length, the last z less the first, must be positive, found {length}"),
        ));
    }
    let mut off_axis = [0.0f64; 2];
    for (i, k) in ["x", "y"].into_iter().enumerate() {
        if let Some(n) = get(axis, &[k]) {
            off_axis[i] = table(&doc, n, &format!("reference_axis.{k}"))?.iter().fold(0.0, |a, (_, v)| a.max(v.abs()));
        }
    }
    let tn = get(s6, &["twist"])
        .or_else(|| get(blade, &["outer_shape_bem", "twist"]))
        .or_else(|| get(blade, &["outer_shape", "twist"]))
        .ok_or_else(|| doc.missing("six_x_six.twist", s6))?;
    let mut twist = table(&doc, tn, "twist")?;
    let (unit, limit) = if named { ("deg", 90.0) } else { ("rad", std::f64::consts::FRAC_PI_2) };
    if let Some(i) = twist.iter().position(|(_, t)| t.abs() > limit) {
        let at = get(tn, &["values"]).and_then(|v| v.data.as_sequence_get(i)).map_or(tn.span.start, |v| v.span.start);
        let hint = if named { "windIO 2 gives the twist in degrees" } else { "windIO 1 gives the twist in radians" };
        return Err(doc
            .error(BladeErrorKind::OutOfRange, "twist.values", Some(at), format!("a twist of {} {unit} is beyond ±90°", twist[i].1))
            .with_hint(Some(hint.into())));
    }
    if named {
        twist.iter_mut().for_each(|t| t.1 = t.1.to_radians());
    }
    let mut notes = Vec::new();
    let (kname, mname) = match form {
        Form::Named => ("stiffness_matrix", "inertia_matrix"),
        Form::SixBySix => ("stiff_matrix", "inertia_matrix"),
        Form::PerQuantity => ("timoschenko_hawc", "timoschenko_hawc"),
    };
    let ((stiff, krows), (inertia, mrows)) = match form {
        Form::PerQuantity => {
            let (k, m, rows, polar) = per_quantity(&doc, s6)?;
            notes.push(ReadNote::Assumed(format!(
                "timoschenko_hawc's ri_x, ri_y are read as radii of gyration about the mass centre in the principal bending axes (the IEA-15-240-RWT HAWC2 st file agrees so with its BeamDyn 6×6 sections); taken about the elastic centre, as HAWC2's manual words them, the polar inertia would be up to {:.1} % lower",
                100.0 * polar
            )));
            ((k, rows.clone()), (m, rows))
        }
        _ => {
            let kn = get(s6, &[kname]).ok_or_else(|| doc.missing(&format!("elastic_properties.{kname}"), s6))?;
            let mn = get(s6, &[mname]).ok_or_else(|| doc.missing(&format!("elastic_properties.{mname}"), s6))?;
            if named {
                (named_matrix(&doc, kn, kname, Named::Stiffness)?, named_matrix(&doc, mn, mname, Named::Inertia)?)
            } else {
                (matrices(&doc, kn, kname)?, matrices(&doc, mn, mname)?)
            }
        }
    };
    let (stations, dropped) = section6::stations(length, &stiff, &inertia, &twist).map_err(|b| match b {
        // The per-quantity form's sections are built at the union of its
        // grids: a station, not a row of one table.
        Bad::Stiffness(i, m) | Bad::Inertia(i, m) if form == Form::PerQuantity => {
            doc.error(BladeErrorKind::OutOfRange, kname, krows.get(i).copied(), format!("station {} (x/L = {}): {m}", i + 1, stiff[i].0))
        }
        Bad::Stiffness(i, m) => {
            doc.error(BladeErrorKind::OutOfRange, &format!("{kname}.values"), krows.get(i).copied(), format!("row {}: {m}", i + 1))
        }
        Bad::Inertia(i, m) => {
            doc.error(BladeErrorKind::OutOfRange, &format!("{mname}.values"), mrows.get(i).copied(), format!("row {}: {m}", i + 1))
        }
    })?;
    let mut hub_radius = 0.0;
    notes.insert(0, dropped.note(stations.len()));
    if off_axis.iter().any(|&d| d > 0.0) {
        notes.push(ReadNote::Straightened { prebend: off_axis[0], sweep: off_axis[1] });
    }
    match get(root, &["components", "hub", "diameter"]) {
        Some(d) => {
            let r = number(d).map(|d| d / 2.0).filter(|r| (0.0..super::PHYSICAL_RANGE.1).contains(r)).ok_or_else(|| {
                doc.error(BladeErrorKind::OutOfRange, "components.hub.diameter", Some(d.span.start), "expected a diameter ≥ 0 (m)")
            })?;
            hub_radius = r;
        }
        None => notes.push(ReadNote::Assumed("no components.hub.diameter: the hub radius is 0".into())),
    }
    notes.push(ReadNote::Assumed(
        "WindIO gives no rotor speed for the structure: the blade is read at 0 rpm (set rotor_speed_rpm to spin it)".into(),
    ));
    if let Some(c) = get(root, &["components", "hub", "cone_angle"]).and_then(number).filter(|c| *c != 0.0) {
        // windIO 1 gives it in radians, windIO 2 in degrees.
        let deg = if named { c } else { c.to_degrees() };
        notes.push(ReadNote::Assumed(format!(
            "the hub's cone angle {deg:.4} deg is not applied: the model takes no precone together with section offsets"
        )));
    }
    Ok(BladeInput {
        blade: Blade {
            length,
            rotor_speed_rpm: 0.0,
            hub_radius,
            sections: Sections::Tabulated(stations),
            coordinates: Coordinates::uniform(DEFAULT_COORDINATES),
            tip_mass: TipMass::default(),
            precone: 0.0,
            structural_damping: StructuralDamping::default(),
            kind: ComponentKind::Blade,
            bmodes_linear: false,
            inertia_per_mass: false,
        },
        format: BladeFormat::WindIo,
        notes,
        root_conditions: Some(CANTILEVER.into()),
        sources: vec![doc.path.to_path_buf()],
    })
}

/// The largest relative change of diameter or wall across the interval
/// between two tower stations: the model interpolates EI linearly between
/// stations, and the tube's EI goes as D³t, so its interpolation error is
/// about (6/8)·r² (here 1e-5).
const TOWER_STEP: f64 = 3.5e-3;

/// A `{grid, values}` table's value at `f` (linear).
fn value_at(t: &[(f64, f64)], f: f64) -> f64 {
    section6::at(t, f, |a, b, s| a + (b - a) * s)
}

/// The WindIO tower (see the module docs).
fn tower(doc: &Doc, root: &MarkedYaml) -> Result<BladeInput, BladeError> {
    let comp = get(root, &["components", "tower"]).ok_or_else(|| doc.missing("components.tower", root))?;
    let shape = get(comp, &["outer_shape_bem"])
        .or_else(|| get(comp, &["outer_shape"]))
        .ok_or_else(|| doc.missing("tower.outer_shape_bem", comp))?;
    let structure = get(comp, &["internal_structure_2d_fem"])
        .or_else(|| get(comp, &["structure"]))
        .ok_or_else(|| doc.missing("tower.internal_structure_2d_fem", comp))?;
    let zn = get(shape, &["reference_axis", "z"])
        .or_else(|| get(structure, &["reference_axis", "z"]))
        .ok_or_else(|| doc.missing("tower.reference_axis.z", shape))?;
    let z = table(doc, zn, "reference_axis.z")?;
    let (base, height) = (z[0].1, z[z.len() - 1].1 - z[0].1);
    if !(height > 0.0 && height < super::PHYSICAL_RANGE.1) || base < 0.0 {
        return Err(doc.error(
            BladeErrorKind::OutOfRange,
            "reference_axis.z",
            Some(zn.span.start),
            format!("the tower runs from z = {base} m to {} m: it must rise, from a base at or above 0", z[z.len() - 1].1),
        ));
    }
    let dn = get(shape, &["outer_diameter"]).ok_or_else(|| doc.missing("tower.outer_diameter", shape))?;
    let diameter = table(doc, dn, "outer_diameter")?;
    let ln = get(structure, &["layers"]).ok_or_else(|| doc.missing("tower.layers", structure))?;
    let layers = ln
        .data
        .as_sequence()
        .filter(|l| !l.is_empty())
        .ok_or_else(|| doc.error(BladeErrorKind::WrongType, "tower.layers", Some(ln.span.start), "expected a list of wall layers"))?;
    let mut material: Option<(&str, Marker)> = None;
    let mut walls = Vec::new();
    for l in layers {
        let mn = get(l, &["material"]).ok_or_else(|| doc.missing("layers.material", l))?;
        let name = mn
            .data
            .as_str()
            .ok_or_else(|| doc.error(BladeErrorKind::WrongType, "layers.material", Some(mn.span.start), "expected a material name"))?;
        match material {
            Some((m, _)) if m != name => {
                return Err(doc.error(
                    BladeErrorKind::NotModelled,
                    "layers.material",
                    Some(mn.span.start),
                    format!("a tower wall of `{m}` and `{name}`: only a wall of one material is modelled"),
                ))
            }
            _ => material = Some((name, mn.span.start)),
        }
        let tn = get(l, &["thickness"]).ok_or_else(|| doc.missing("layers.thickness", l))?;
        walls.push(table(doc, tn, "layers.thickness")?);
    }
    let (name, at) = material.expect("at least one layer");
    let mats = get(root, &["materials"]).and_then(|m| m.data.as_sequence());
    let mat = mats.and_then(|ms| ms.iter().find(|m| get(m, &["name"]).and_then(|n| n.data.as_str()) == Some(name))).ok_or_else(|| {
        doc.error(BladeErrorKind::MissingKey, "materials", Some(at), format!("no material named `{name}` in `materials`"))
    })?;
    let scalar = |key: &str| -> Result<Option<f64>, BladeError> {
        match get(mat, &[key]) {
            None => Ok(None),
            Some(n) => number(n).filter(|v| v.is_finite() && *v > 0.0).map(Some).ok_or_else(|| {
                doc.error(
                    BladeErrorKind::OutOfRange,
                    &format!("materials.{key}"),
                    Some(n.span.start),
                    format!("`{name}`.{key}: expected one positive number (an isotropic wall)"),
                )
            }),
        }
    };
    let e = scalar("E")?.ok_or_else(|| doc.missing("materials.E", mat))?;
    let rho = scalar("rho")?.ok_or_else(|| doc.missing("materials.rho", mat))?;
    let g = match scalar("G")? {
        Some(g) => g,
        None => e / (2.0 * (1.0 + get(mat, &["nu"]).and_then(number).unwrap_or(0.3))),
    };
    let outfit = match get(structure, &["outfitting_factor"]) {
        None => 1.0,
        Some(n) => number(n)
            .filter(|v| v.is_finite() && *v > 0.0)
            .ok_or_else(|| doc.error(BladeErrorKind::OutOfRange, "outfitting_factor", Some(n.span.start), "expected a positive factor"))?,
    };
    // Stations: every grid point, every interval split (see the module docs).
    let mut grid: Vec<f64> = diameter.iter().chain(walls.iter().flatten()).map(|(f, _)| *f).collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup_by(|a, b| (*a - *b).abs() <= 1e-12);
    let mut points = vec![grid[0]];
    let wall = |f: f64| -> f64 { walls.iter().map(|w| value_at(w, f)).sum() };
    for w in grid.windows(2) {
        // Just inside the interval: a step (two stations 1 mm apart) is
        // not a change across it.
        let (a, b) = (w[0] + 1e-9 * (w[1] - w[0]), w[1] - 1e-9 * (w[1] - w[0]));
        let (da, db, ta, tb) = (value_at(&diameter, a), value_at(&diameter, b), wall(a), wall(b));
        let r = ((da - db).abs() / da.min(db).max(1e-300)).max((ta - tb).abs() / ta.min(tb).max(1e-300));
        let n = ((r / TOWER_STEP).ceil() as usize).clamp(1, 64);
        points.extend((1..=n).map(|i| w[0] + (w[1] - w[0]) * i as f64 / n as f64));
    }
    let mut stations = Vec::with_capacity(points.len());
    for f in points {
        let d = value_at(&diameter, f);
        let t = wall(f);
        if !(d > 0.0 && t > 0.0 && 2.0 * t <= d) {
            return Err(doc.error(
                BladeErrorKind::OutOfRange,
                "outer_diameter",
                Some(dn.span.start),
                format!("at {f} of the height the diameter is {d} m and the wall {t} m: a tube needs 0 < 2t ≤ D"),
            ));
        }
        let di = d - 2.0 * t;
        let area = std::f64::consts::PI * (d * d - di * di) / 4.0;
        let i = std::f64::consts::PI * (d.powi(4) - di.powi(4)) / 64.0;
        stations.push(Station {
            x: f * height,
            props: SectionProps {
                flap_stiffness: e * i,
                lag_stiffness: e * i,
                torsion_stiffness: g * 2.0 * i,
                mass: rho * area * outfit,
                chordwise_inertia: rho * i,
                flapwise_inertia: rho * i,
                axial_stiffness: e * area,
                ..SectionProps::default()
            },
        });
    }
    let notes = vec![ReadNote::Assumed(format!(
        "a WindIO tower of `{name}` (E = {e:e} Pa, G = {g:e} Pa, ρ = {rho} kg/m³, outfitting factor {outfit} on the mass), {height} m from its base at z = {base} m, at {} stations; the yaml gives no lumped rotor-nacelle body, so the tower is read bare (a [top_mass] in TOML gives it one)",
        stations.len()
    ))];
    Ok(BladeInput {
        blade: super::tower(height, base, stations, TipMass::default(), StructuralDamping::default()),
        format: BladeFormat::WindIo,
        notes,
        root_conditions: Some(super::clamped_base("a WindIO tower")),
        sources: vec![doc.path.to_path_buf()],
    })
}

/// The root conditions of a WindIO or BeamDyn blade.
pub(super) const CANTILEVER: &str = "# a 6×6-section blade, cantilevered at the root\nat x = 0:\n  v' = 0; w' = 0; phi = 0\n";
