//! A WindIO turbine yaml's blade: `components.blade.elastic_properties_mb.six_x_six`,
//! its `stiff_matrix` and `inertia_matrix` (rows of the 21 upper-triangle
//! entries of each station's 6×6, on their own `grid`), its reference axis
//! (`z` gives the length, `x` and `y` the prebend and sweep, which are not
//! modelled) and its `twist` (radians, towards feather); the hub radius is
//! half `components.hub.diameter`. The 6×6 sections are reduced by
//! [`super::section6`]. The yaml is read by saphyr, whose node spans
//! locate every error; anchors and aliases (`*id001`) resolve as YAML says.
//!
//! WindIO gives no operating speed for the structure: the blade is read at
//! 0 rpm (override `rotor_speed_rpm` to spin it), and the hub's cone angle
//! is not applied (the model takes no precone together with section
//! offsets, and a 6×6 section always has them). Both are said in a note.

use super::section6::{self, Bad, Table};
use super::{BladeFormat, BladeInput, ReadNote, ReadOptions, DEFAULT_COORDINATES};
use crate::model::blade::*;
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
                let line = m.line().max(1);
                let start: usize = self.src.split_inclusive('\n').take(line - 1).map(str::len).sum();
                let rest = self.src.get(start..).unwrap_or("");
                let off: usize = rest.chars().take(m.col()).map(char::len_utf8).sum();
                e.at(line, m.col() + 1, start + off..start + off)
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

/// The WindIO blade.
/// (WindIO has no field this model refuses, so `_options` has nothing to
/// ignore.)
pub(super) fn read(path: &Path, src: &str, _options: &ReadOptions) -> Result<BladeInput, BladeError> {
    let doc = Doc { src, path };
    let docs = MarkedYaml::load_from_str(src).map_err(|e| {
        doc.error(BladeErrorKind::Syntax, "", Some(*e.marker()), format!("YAML: {}", e.info())).in_file(Some(path.to_path_buf()))
    })?;
    let root = docs.first().ok_or_else(|| doc.error(BladeErrorKind::Syntax, "", None, "the WindIO file is empty"))?;
    let blade = get(root, &["components", "blade"]).ok_or_else(|| doc.missing("components.blade", root))?;
    let s6 = match get(blade, &["elastic_properties_mb", "six_x_six"]) {
        Some(s) => s,
        None => {
            let other = get(blade, &["structure", "elastic_properties"]).or_else(|| get(blade, &["elastic_properties"]));
            return Err(match other {
                Some(o) => doc
                    .error(
                        BladeErrorKind::NotModelled,
                        "components.blade.elastic_properties",
                        Some(o.span.start),
                        "the named-entry form of a blade's elastic properties (K11 … K66, mass, cm_x, i_flap, …) is not read: its axes are not those of six_x_six",
                    )
                    .with_hint(Some("give components.blade.elastic_properties_mb.six_x_six (stiff_matrix, inertia_matrix)".into())),
                None => doc.missing("components.blade.elastic_properties_mb.six_x_six", blade),
            });
        }
    };
    let axis = get(s6, &["reference_axis"])
        .or_else(|| get(blade, &["outer_shape_bem", "reference_axis"]))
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
    let tn = get(s6, &["twist"]).or_else(|| get(blade, &["outer_shape_bem", "twist"])).ok_or_else(|| doc.missing("six_x_six.twist", s6))?;
    let twist = table(&doc, tn, "twist")?;
    if let Some(i) = twist.iter().position(|(_, t)| t.abs() > std::f64::consts::FRAC_PI_2) {
        let at = get(tn, &["values"]).and_then(|v| v.data.as_sequence_get(i)).map_or(tn.span.start, |v| v.span.start);
        return Err(doc
            .error(BladeErrorKind::OutOfRange, "twist.values", Some(at), format!("a twist of {} rad is beyond ±90°", twist[i].1))
            .with_hint(Some("WindIO gives the twist in radians".into())));
    }
    let kn = get(s6, &["stiff_matrix"]).ok_or_else(|| doc.missing("six_x_six.stiff_matrix", s6))?;
    let mn = get(s6, &["inertia_matrix"]).ok_or_else(|| doc.missing("six_x_six.inertia_matrix", s6))?;
    let (stiff, krows) = matrices(&doc, kn, "stiff_matrix")?;
    let (inertia, mrows) = matrices(&doc, mn, "inertia_matrix")?;
    let (stations, dropped) = section6::stations(length, &stiff, &inertia, &twist).map_err(|b| match b {
        Bad::Stiffness(i, m) => doc.error(BladeErrorKind::OutOfRange, "stiff_matrix.values", Some(krows[i]), format!("row {}: {m}", i + 1)),
        Bad::Inertia(i, m) => doc.error(BladeErrorKind::OutOfRange, "inertia_matrix.values", Some(mrows[i]), format!("row {}: {m}", i + 1)),
    })?;
    let mut hub_radius = 0.0;
    let mut notes = vec![ReadNote::SectionsReduced {
        stations: stations.len(),
        flapwise_offset: dropped.flapwise_offset,
        bend_twist: dropped.bend_twist,
        extension_twist: dropped.extension_twist,
    }];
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
        notes.push(ReadNote::Assumed(format!(
            "the hub's cone angle {:.4} deg is not applied: the model takes no precone together with section offsets",
            c.to_degrees()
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
            kind: crate::model::ComponentKind::Blade,
        },
        format: BladeFormat::WindIo,
        notes,
        root_conditions: Some(CANTILEVER.into()),
        sources: vec![doc.path.to_path_buf()],
    })
}

/// The root conditions of a WindIO or BeamDyn blade.
pub(super) const CANTILEVER: &str = "# a 6×6-section blade, cantilevered at the root\nat x = 0:\n  v' = 0; w' = 0; phi = 0\n";
