//! OpenFAST ElastoDyn input: the main file (`TipRad`, `HubRad`,
//! `PreCone(1)`, `RotSpeed`, `TipMass(1)`, `BlPitch(1)`, `BldFile(1)`) and
//! the blade file it names.
//!
//! The facts of the format encoded here: values are found by the label
//! beside them, in any order; the blade length is `TipRad − HubRad`; the
//! blade file gives `NBlInpSt` stations of a table with a header line
//! holding `BlFract` (0…1 of the length), a units line and the rows, and
//! the adjustment factors `AdjBlMs`, `AdjFlSt`, `AdjEdSt` of mass and
//! bending stiffness; structural damping, modal stiffness tuners other than
//! 1, prebend, sweep, bend–twist coupling and flapwise offsets are refused
//! when nonzero. ElastoDyn has no torsion: GJ and the rotary inertias are
//! pyBmodes' placeholders unless the old `GJStff`, `FlpIner`, `EdgIner`
//! columns give them. `BlPitch(1)` turns the whole section. The blade is
//! cantilevered at the root.

use super::geometry::{self, Positions, Value};
use super::tokens::{Lines, Token};
use super::ReadNote;
use super::{not_modelled, read_text, refusals, BladeFormat, BladeInput, ReadOptions, DEFAULT_COORDINATES};
use crate::model::blade::*;
use std::path::Path;

/// ElastoDyn main file (TipRad, HubRad, PreCone(1), RotSpeed, TipMass(1),
/// BlPitch(1), BldFile(1)) and the blade file it names; its tower when
/// asked ([`ReadOptions::component`], `elastodyn_tower`).
pub(super) fn read(path: &Path, src: &str, options: &ReadOptions) -> Result<BladeInput, BladeError> {
    if options.component == Some(crate::model::ComponentKind::Tower) {
        // The tower's top body needs the rotor's blades.
        let blade = read(path, src, &ReadOptions { component: None, ..options.clone() })?.blade;
        return super::elastodyn_tower::read(path, src, options, &blade);
    }
    let lines = Lines::new(src, None);
    let mut refused = Vec::new();
    let mut notes = Vec::new();
    let get = |key: &str| -> Result<(f64, Token), BladeError> {
        let t = lines
            .find(key)
            .ok_or_else(|| lines.error(BladeErrorKind::MissingKey, key, None, format!("missing `{key}` in the ElastoDyn main file")))?;
        Ok((lines.number(key, &t)?, t))
    };
    let (tip_rad, tt) = get("TipRad")?;
    let (hub_rad, ht) = get("HubRad")?;
    let (rpm, rt) = get("RotSpeed")?;
    let (precone, pc) = get("PreCone(1)")?;
    let (tip, tmt) = get("TipMass(1)")?;
    let (pitch, _) = get("BlPitch(1)")?;
    let rpm = geometry::not_negative(Value::key(rpm)).map_err(|f| lines.fault("RotSpeed", Some(&rt), f))?;
    let hub_rad = geometry::magnitude(Value::key(hub_rad)).map_err(|f| lines.fault("HubRad", Some(&ht), f))?;
    let tip = geometry::magnitude(Value::key(tip)).map_err(|f| lines.fault("TipMass(1)", Some(&tmt), f))?;
    let length = geometry::positive(Value::derived("the blade length TipRad − HubRad", tip_rad - hub_rad))
        .map_err(|f| lines.fault("TipRad", Some(&tt), f))?;
    let precone = geometry::precone(precone).map_err(|f| lines.fault("PreCone(1)", Some(&pc), f))?;
    if pitch != 0.0 {
        notes.push(ReadNote::PitchInTwist { key: "BlPitch(1)", degrees: pitch, inertial: false });
    }
    let bt = lines
        .find("BldFile(1)")
        .or_else(|| lines.find("BldFile1"))
        .ok_or_else(|| lines.error(BladeErrorKind::MissingKey, "BldFile(1)", None, "missing `BldFile(1)`"))?;
    let name = bt.text.trim_matches(['\'', '"']).replace('\\', "/");
    let bpath = path.parent().unwrap_or(Path::new(".")).join(&name);
    let bsrc = read_text(&bpath).map_err(|mut e| {
        e.message = format!("BldFile(1) `{name}`: {}", e.message).into();
        (e.line, e.col, e.span, e.key, e.file) = (bt.line as u32, bt.col as u32, Some(bt.span.clone()), "BldFile(1)".into(), None);
        e
    })?;
    let b = Lines::new(&bsrc, Some(bpath.clone()));
    let bget = |key: &str, default: Option<f64>| -> Result<(f64, Option<Token>), BladeError> {
        match b.find(key) {
            Some(t) => Ok((b.number(key, &t)?, Some(t))),
            None => default
                .map(|d| (d, None))
                .ok_or_else(|| b.error(BladeErrorKind::MissingKey, key, None, format!("missing `{key}` in the ElastoDyn blade file"))),
        }
    };
    let (n, nt) = bget("NBlInpSt", None)?;
    let nt = nt.expect("found");
    let positions = Positions::Fraction { length, column: "BlFract", row: "station", root: "", tip: "" };
    let n = positions.count(n).map_err(|f| b.fault("NBlInpSt", Some(&nt), f))?;
    // Structural damping (percent of critical) of ElastoDyn's blade modes:
    // modal damping of the cantilever's own modes (crate::model::damping).
    let mut damping = StructuralDamping::default();
    for (base, out) in [("BldFlDmp", &mut damping.flap), ("BldEdDmp", &mut damping.edge)] {
        for key in [format!("{base}(1)"), format!("{base}(2)")] {
            if let (x, Some(t)) = bget(&key, Some(0.0))? {
                if !(0.0..100.0).contains(&x) {
                    return Err(b.error(
                        BladeErrorKind::OutOfRange,
                        &key,
                        Some(&t),
                        format!("{key} = {x}: a damping ratio in percent of critical is from 0 to below 100"),
                    ));
                }
                out.push(x / 100.0);
            }
        }
    }
    if !damping.is_none() {
        notes.push(ReadNote::StructuralDamping { flap: damping.flap.clone(), edge: damping.edge.clone() });
    }
    for key in ["FlStTunr(1)", "FlStTunr(2)"] {
        if let (x, Some(t)) = bget(key, Some(1.0))? {
            if x == 1.0 {
                continue;
            }
            let why =
                "modal stiffness tuners other than 1 are not modelled (they scale ElastoDyn's assumed modes, which auxblade does not use)";
            if options.ignore.iter().any(|g| g == "FlStTunr") {
                notes.push(ReadNote::Ignored { key: key.into(), group: "FlStTunr".into(), value: x, at: format!("line {}", t.line), why });
            } else {
                let mut e = b.error(BladeErrorKind::NotModelled, "FlStTunr", Some(&t), format!("{key} = {x}: {why}"));
                e.hint = Some("give 1".into());
                e.ignore = Some(Box::new(vec!["FlStTunr".into()]));
                refused.push(e);
            }
        }
    }
    // Required by ElastoDyn, and never defaulted here: a missing line would
    // change the blade without a word.
    let adj = |key: &str| -> Result<f64, BladeError> {
        let (x, t) = bget(key, None)?;
        geometry::factor(Value::field(key, x)).map_err(|f| b.fault(key, t.as_ref(), f))
    };
    let (adj_ms, adj_fl, adj_ed) = (adj("AdjBlMs")?, adj("AdjFlSt")?, adj("AdjEdSt")?);
    // The table: the header line holding BlFract, a units line, n rows.
    let head = (0..b.len()).find(|&i| b.tokens(i).iter().any(|t| t.text == "BlFract")).ok_or_else(|| {
        b.error(BladeErrorKind::MissingKey, "BlFract", None, "missing the distributed-properties table (a header line with BlFract)")
    })?;
    let cols: Vec<String> = b.tokens(head).iter().map(|t| t.text.to_string()).collect();
    let col = |name: &str| cols.iter().position(|c| c == name);
    for need in ["BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff"] {
        if col(need).is_none() {
            let t = b.tokens(head);
            return Err(b.error(
                BladeErrorKind::MissingKey,
                need,
                t.first(),
                format!("the distributed-properties table has no `{need}` column"),
            ));
        }
    }
    const KNOWN: [&str; 17] = [
        "BlFract",
        "PitchAxis",
        "AeroCent",
        "StrcTwst",
        "BMassDen",
        "FlpStff",
        "EdgStff",
        "GJStff",
        "EAStff",
        "Alpha",
        "FlpIner",
        "EdgIner",
        "PrecrvRef",
        "PreswpRef",
        "FlpcgOf",
        "EdgcgOf",
        "FlpEAOf",
    ];
    for (j, c) in cols.iter().enumerate() {
        if !KNOWN.contains(&c.as_str()) && c != "EdgEAOf" {
            let t = &b.tokens(head)[j];
            return Err(b.error(
                BladeErrorKind::UnknownKey,
                c,
                Some(t),
                format!("unknown column `{c}` in the distributed-properties table"),
            ));
        }
    }
    // No more rows than lines, whatever NBlInpSt says.
    let mut rows = Vec::with_capacity(n.min(b.len()));
    let mut i = head + 2;
    while rows.len() < n {
        if i >= b.len() {
            return Err(b.error(
                BladeErrorKind::Stations,
                "NBlInpSt",
                Some(&nt),
                format!("NBlInpSt = {n}, but the table has only {} rows", rows.len()),
            ));
        }
        let t = b.tokens(i);
        i += 1;
        if t.is_empty() {
            continue;
        }
        if t.len() != cols.len() {
            return Err(b.error(
                BladeErrorKind::Syntax,
                &cols[t.len().min(cols.len() - 1)],
                t.get(cols.len()).or(t.last()),
                format!("this row has {} columns, the header {}", t.len(), cols.len()),
            ));
        }
        let v = cols.iter().zip(&t).map(|(c, tok)| b.number(c, tok)).collect::<Result<Vec<f64>, _>>()?;
        rows.push((v, t));
    }
    while i < b.len() && b.is_blank(i) {
        i += 1;
    }
    if i < b.len() && b.is_number_row(i, cols.len()) {
        return Err(b.error(
            BladeErrorKind::Stations,
            "NBlInpSt",
            Some(&nt),
            format!("NBlInpSt = {n}, but the table has more rows (line {} is one)", i + 1),
        ));
    }
    let fract = col("BlFract").expect("checked");
    let mut axial = false;
    let mut stations = Vec::with_capacity(n);
    for (k, (v, t)) in rows.iter().enumerate() {
        let val = |name: &str| col(name).map(|j| (v[j], &t[j]));
        let (frac, ft) = val("BlFract").expect("checked");
        let prev = k.checked_sub(1).map(|p| rows[p].0[fract]);
        let x = positions.station(k, n, frac, prev).map_err(|f| b.fault("BlFract", Some(ft), f))?;
        // Column `name` times its adjustment factor (not shown: the factor
        // is checked positive on its own line).
        let positive = |name: &str, adj: f64| -> Result<f64, BladeError> {
            let (x, tok) = val(name).expect("checked");
            geometry::positive(Value::field(name, x).times(adj)).map_err(|f| b.fault(name, Some(tok), f))
        };
        let mass = positive("BMassDen", adj_ms)?;
        let flap = positive("FlpStff", adj_fl)?;
        let edge = positive("EdgStff", adj_ed)?;
        for name in ["PrecrvRef", "PreswpRef", "FlpcgOf", "FlpEAOf", "EdgEAOf", "Alpha"] {
            if let Some((x, tok)) = val(name) {
                let why = match name {
                    "PrecrvRef" | "PreswpRef" => "prebend and sweep are not modelled (the blade is straight)",
                    "Alpha" => "bend–twist coupling is not modelled",
                    _ => "flapwise cg and elastic-axis offsets are not modelled (only the chordwise cg offset is)",
                };
                not_modelled(&b, options, &mut notes, &mut refused, name, x, tok, why);
            }
        }
        axial |= val("EAStff").is_some_and(|(x, _)| x != 0.0);
        let twist = geometry::twist(val("StrcTwst").expect("checked").0, pitch);
        // ElastoDyn has no torsion: pyBmodes' convention (GJ = 100·max EI,
        // rotary inertias 1e-6·(4 m)²·m) unless the old columns give them.
        let gj = val("GJStff").map(|(x, _)| x).filter(|&x| x > 0.0).unwrap_or(100.0 * flap.max(edge));
        let floor = 1.6e-5 * mass;
        let i_flap = val("FlpIner").map(|(x, _)| x).filter(|&x| x > 0.0).unwrap_or(floor);
        let i_edge = val("EdgIner").map(|(x, _)| x).filter(|&x| x > 0.0).unwrap_or(floor).max(i_flap);
        stations.push(Station {
            x,
            props: SectionProps {
                mass,
                flap_stiffness: flap,
                lag_stiffness: edge,
                torsion_stiffness: gj,
                chordwise_inertia: i_edge,
                flapwise_inertia: i_flap,
                structural_twist: twist,
                inertial_twist: twist,
                cg_offset: val("EdgcgOf").map_or(0.0, |(x, _)| x),
                ..SectionProps::default()
            },
        });
    }
    if col("GJStff").is_none() {
        notes.push(ReadNote::InventedTorsion);
    }
    if axial {
        notes.push(ReadNote::AxialUnused);
    }
    let blade = Blade {
        length,
        rotor_speed_rpm: rpm,
        hub_radius: hub_rad,
        sections: Sections::Tabulated(stations),
        coordinates: Coordinates::uniform(DEFAULT_COORDINATES),
        tip_mass: TipMass { mass: tip, ..TipMass::default() },
        precone,
        structural_damping: damping,
        kind: crate::model::ComponentKind::Blade,
    };
    geometry::precone_with_offset(&blade).map_err(|f| lines.fault("PreCone(1)", Some(&pc), f))?;
    refusals(refused)?;
    Ok(BladeInput {
        blade,
        format: BladeFormat::ElastoDyn,
        notes,
        root_conditions: Some("# ElastoDyn blades are cantilevered at the root\nat x = 0:\n  v' = 0; w' = 0; phi = 0\n".into()),
        sources: vec![path.to_path_buf(), bpath],
    })
}

/// An ElastoDyn blade file given alone: refused, at its `NBlInpSt`, for it
/// has no blade length, hub radius or rotor speed.
pub(super) fn blade_file_alone(src: &str) -> BladeError {
    let lines = Lines::new(src, None);
    let (line, col, span) = lines.find("NBlInpSt").map_or((1, 1, 0..0), |t| (t.line, t.col, t.span));
    BladeError::new(BladeErrorKind::MissingKey, "NBlInpSt", "an ElastoDyn blade file has no blade length, hub radius or rotor speed")
        .at(line, col, span)
        .with_hint(Some("give the ElastoDyn main file (with TipRad, HubRad, RotSpeed and BldFile(1)) instead".into()))
}
