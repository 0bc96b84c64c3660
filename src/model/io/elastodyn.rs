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
use super::{named_file, not_modelled, refusals, BladeFormat, BladeInput, ReadOptions, DEFAULT_COORDINATES};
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
    let (bpath, bsrc) = named_file(&lines, path, "BldFile(1)", &bt)?;
    let b = Lines::new(&bsrc, Some(bpath.clone()));
    let bget = |key: &str, default: Option<f64>| value(&b, key, default, "blade");
    let (n, nt) = bget("NBlInpSt", None)?;
    let nt = nt.expect("found");
    let positions = Positions::Fraction { length, column: "BlFract", row: "station", root: "", tip: "" };
    let n = positions.count(n).map_err(|f| b.fault("NBlInpSt", Some(&nt), f))?;
    let mut damping = StructuralDamping::default();
    damping_ratios(&b, "blade", [("BldFlDmp", &mut damping.flap), ("BldEdDmp", &mut damping.edge)])?;
    if !damping.is_none() {
        notes.push(ReadNote::StructuralDamping { flap: damping.flap.clone(), edge: damping.edge.clone(), tower: false });
    }
    tuners(&b, "blade", &["FlStTunr(1)", "FlStTunr(2)"], options, &mut notes, &mut refused)?;
    // Required by ElastoDyn, and never defaulted here: a missing line would
    // change the blade without a word.
    let adj = |key: &str| -> Result<f64, BladeError> {
        let (x, t) = bget(key, None)?;
        geometry::factor(Value::field(key, x)).map_err(|f| b.fault(key, t.as_ref(), f))
    };
    let (adj_ms, adj_fl, adj_ed) = (adj("AdjBlMs")?, adj("AdjFlSt")?, adj("AdjEdSt")?);
    // The table: the header line holding BlFract, a units line, n rows.
    const KNOWN: [&str; 18] = [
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
        "EdgEAOf",
    ];
    let table = b.table("BlFract", &["BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff"], &KNOWN, n, "NBlInpSt", &nt)?;
    let rows = &table.rows;
    let col = |name: &str| table.col(name);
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
        bmodes_linear: false,
        inertia_per_mass: false,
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

/// The value labelled `key` in a blade or tower file (`which` names it in
/// the message), or `default` when the line is absent (`None`: required).
pub(super) fn value<'a>(b: &Lines<'a>, key: &str, default: Option<f64>, which: &str) -> Result<(f64, Option<Token<'a>>), BladeError> {
    match b.find(key) {
        Some(t) => Ok((b.number(key, &t)?, Some(t))),
        None => default
            .map(|d| (d, None))
            .ok_or_else(|| b.error(BladeErrorKind::MissingKey, key, None, format!("missing `{key}` in the ElastoDyn {which} file"))),
    }
}

/// ElastoDyn's structural damping `{base}(1)`, `{base}(2)` (percent of
/// critical) of each family, as ratios into its list: modal damping of
/// the beam's own cantilever modes (crate::model::damping).
pub(super) fn damping_ratios(b: &Lines, which: &str, families: [(&str, &mut Vec<f64>); 2]) -> Result<(), BladeError> {
    for (base, out) in families {
        for key in [format!("{base}(1)"), format!("{base}(2)")] {
            if let (x, Some(t)) = value(b, &key, Some(0.0), which)? {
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
    Ok(())
}

/// ElastoDyn's modal stiffness tuners `keys` (`FlStTunr(1)`, …): 1, or
/// refused (dropped with a warning when their group, the key less its
/// index, is ignored).
pub(super) fn tuners(
    b: &Lines,
    which: &str,
    keys: &[&str],
    options: &ReadOptions,
    notes: &mut Vec<ReadNote>,
    refused: &mut Vec<BladeError>,
) -> Result<(), BladeError> {
    for key in keys {
        if let (x, Some(t)) = value(b, key, Some(1.0), which)? {
            if x == 1.0 {
                continue;
            }
            let group = key.split('(').next().unwrap_or(key);
            let why =
                "modal stiffness tuners other than 1 are not modelled (they scale ElastoDyn's assumed modes, which auxblade does not use)";
            if options.ignore.iter().any(|g| g == group) {
                notes.push(ReadNote::Ignored { key: key.to_string(), group: group.into(), value: x, at: format!("line {}", t.line), why });
            } else {
                let mut e = b.error(BladeErrorKind::NotModelled, group, Some(&t), format!("{key} = {x}: {why}"));
                e.hint = Some("give 1".into());
                e.ignore = Some(Box::new(vec![group.to_string()]));
                refused.push(e);
            }
        }
    }
    Ok(())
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
