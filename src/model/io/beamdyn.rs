//! OpenFAST BeamDyn input: the primary file (its key points `kp_xr kp_yr
//! kp_zr initial_twist` and `BldFile`) and the blade file it names
//! (`station_total` stations, each an `eta` line, the 6×6 stiffness and the
//! 6×6 mass matrix, after the `DISTRIBUTED PROPERTIES` line).
//!
//! The facts of the format encoded here: the blade length is the span of
//! `kp_zr` (the key points' `kp_xr`, `kp_yr`, the prebend and sweep, are
//! not modelled: the blade is taken straight, as ElastoDyn takes it); the
//! twist is the key points' `initial_twist` in degrees at their `kp_zr`;
//! `eta` is the station's fraction of the length; `damp_type = 1` with
//! nonzero `mu` (stiffness-proportional damping) is refused when nonzero,
//! for it is not modelled. BeamDyn has no hub radius or rotor speed (both
//! come from ElastoDyn): they are 0, and a note says so. The 6×6 sections
//! are reduced by [`super::section6`].

use super::geometry::Positions;
use super::section6::{self, Bad, Table};
use super::tokens::{Lines, Token};
use super::{named_file, not_modelled, refusals, windio::CANTILEVER, BladeFormat, BladeInput, ReadNote, ReadOptions, DEFAULT_COORDINATES};
use crate::model::blade::*;
use std::path::Path;

/// The first line at or after `from` that has a token equal to `word`.
fn line_with(lines: &Lines, from: usize, word: &str) -> Option<usize> {
    (from..lines.len()).find(|&i| lines.tokens(i).iter().any(|t| t.text.eq_ignore_ascii_case(word)))
}

/// The primary file and the blade file it names.
pub(super) fn read(path: &Path, src: &str, options: &ReadOptions) -> Result<BladeInput, BladeError> {
    let lines = Lines::new(src, None);
    let count = |key: &str| -> Result<(usize, Token), BladeError> {
        let t = lines
            .find(key)
            .ok_or_else(|| lines.error(BladeErrorKind::MissingKey, key, None, format!("missing `{key}` in the BeamDyn primary file")))?;
        let n = lines.number(key, &t)?;
        if n < 1.0 || n.fract() != 0.0 {
            return Err(lines.error(BladeErrorKind::OutOfRange, key, Some(&t), format!("{key} must be a whole number ≥ 1, found {n}")));
        }
        Ok((n as usize, t))
    };
    let (nkp, kt) = count("kp_total")?;
    if nkp < 2 {
        return Err(lines.error(BladeErrorKind::Stations, "kp_total", Some(&kt), "need at least two key points"));
    }
    let head = line_with(&lines, 0, "kp_zr").ok_or_else(|| {
        lines.error(BladeErrorKind::MissingKey, "kp_zr", None, "missing the key-point table (kp_xr kp_yr kp_zr initial_twist)")
    })?;
    // The header, its units line, then the rows.
    let mut kp: Vec<([f64; 4], Token)> = Vec::with_capacity(nkp);
    let mut i = head + 2;
    while kp.len() < nkp {
        if i >= lines.len() {
            return Err(lines.error(
                BladeErrorKind::Stations,
                "kp_total",
                Some(&kt),
                format!("kp_total = {nkp}, but the table has {} rows", kp.len()),
            ));
        }
        if !lines.is_blank(i) {
            let t = lines.tokens(i);
            if t.len() < 4 {
                return Err(lines.error(
                    BladeErrorKind::WrongType,
                    "kp_zr",
                    t.first(),
                    "a key point is four numbers: kp_xr kp_yr kp_zr initial_twist",
                ));
            }
            let mut v = [0.0; 4];
            for (j, x) in v.iter_mut().enumerate() {
                *x = lines.number(["kp_xr", "kp_yr", "kp_zr", "initial_twist"][j], &t[j])?;
            }
            kp.push((v, t[2].clone()));
        }
        i += 1;
    }
    let (z0, z1) = (kp[0].0[2], kp[nkp - 1].0[2]);
    let length = z1 - z0;
    if !(length > 0.0 && length < super::PHYSICAL_RANGE.1) {
        return Err(lines.error(
            BladeErrorKind::OutOfRange,
            "kp_zr",
            Some(&kp[nkp - 1].1),
            format!("the blade length, the last kp_zr less the first, must be positive, found {length}"),
        ));
    }
    let mut twist = Vec::with_capacity(nkp);
    for (k, (v, t)) in kp.iter().enumerate() {
        let f = (v[2] - z0) / length;
        if k > 0 && f <= twist.last().map_or(0.0, |(g, _): &(f64, f64)| *g) {
            return Err(lines.error(
                BladeErrorKind::Stations,
                "kp_zr",
                Some(t),
                format!("kp_zr must increase: {} after {}", v[2], kp[k - 1].0[2]),
            ));
        }
        twist.push((f, v[3].to_radians()));
    }
    let prebend = kp.iter().fold(0.0f64, |a, (v, _)| a.max((v[0] - kp[0].0[0]).abs()));
    let sweep = kp.iter().fold(0.0f64, |a, (v, _)| a.max((v[1] - kp[0].0[1]).abs()));
    let bt = lines
        .find("BldFile")
        .ok_or_else(|| lines.error(BladeErrorKind::MissingKey, "BldFile", None, "missing `BldFile` in the BeamDyn primary file"))?;
    let (bpath, bsrc) = named_file(&lines, path, "BldFile", &bt)?;
    let b = Lines::new(&bsrc, Some(bpath.clone()));
    let mut notes = Vec::new();
    let mut refused = Vec::new();
    let (stiffness, inertia, etas) = blade_file(&b, length, options, &mut notes, &mut refused)?;
    let (stations, dropped) = section6::stations(length, &stiffness, &inertia, &twist).map_err(|bad| {
        let (i, what, m) = match bad {
            Bad::Stiffness(i, m) => (i, "stiffness", m),
            Bad::Inertia(i, m) => (i, "mass", m),
        };
        b.error(BladeErrorKind::OutOfRange, "eta", Some(&etas[i]), format!("station {} ({what} matrix): {m}", i + 1))
    })?;
    refusals(refused)?;
    notes.insert(0, dropped.note(stations.len()));
    if prebend > 0.0 || sweep > 0.0 {
        notes.push(ReadNote::Straightened { prebend, sweep });
    }
    notes.push(ReadNote::Assumed(
        "BeamDyn gives no hub radius or rotor speed (ElastoDyn does): the hub radius is 0 and the blade is read at 0 rpm (set rotor_speed_rpm to spin it)".into(),
    ));
    Ok(BladeInput {
        blade: Blade {
            length,
            rotor_speed_rpm: 0.0,
            hub_radius: 0.0,
            sections: Sections::Tabulated(stations),
            coordinates: Coordinates::uniform(DEFAULT_COORDINATES),
            tip_mass: TipMass::default(),
            precone: 0.0,
            structural_damping: StructuralDamping::default(),
            kind: crate::model::ComponentKind::Blade,
            bmodes_linear: false,
            inertia_per_mass: false,
        },
        format: BladeFormat::BeamDyn,
        notes,
        root_conditions: Some(CANTILEVER.into()),
        sources: vec![path.to_path_buf(), bpath],
    })
}

/// The stiffness and mass tables of a BeamDyn blade file, each station at
/// its `eta`, and the `eta` tokens.
fn blade_file<'a>(
    b: &Lines<'a>,
    length: f64,
    options: &ReadOptions,
    notes: &mut Vec<ReadNote>,
    refused: &mut Vec<BladeError>,
) -> Result<(Table, Table, Vec<Token<'a>>), BladeError> {
    let nt = b
        .find("station_total")
        .ok_or_else(|| b.error(BladeErrorKind::MissingKey, "station_total", None, "missing `station_total` in the BeamDyn blade file"))?;
    let positions = Positions::Fraction { length, column: "eta", row: "station", root: "", tip: "" };
    let n = positions.count(b.number("station_total", &nt)?).map_err(|f| b.fault("station_total", Some(&nt), f))?;
    if let Some(dt) = b.find("damp_type") {
        if b.number("damp_type", &dt)? != 0.0 {
            if let Some(h) = line_with(b, 0, "mu1") {
                // The header, its units line, then the six coefficients.
                let row = ((h + 1)..b.len()).filter(|&i| !b.is_blank(i)).nth(1);
                if let Some(t) = row.map(|i| b.tokens(i)).filter(|t| t.len() >= 6) {
                    let mut largest: (f64, Option<Token>) = (0.0, None);
                    for x in &t[..6] {
                        let v = b.number("mu", x)?;
                        if v.abs() > largest.0.abs() {
                            largest = (v, Some(x.clone()));
                        }
                    }
                    if let (v, Some(x)) = largest {
                        not_modelled(b, options, notes, refused, "mu", v, &x, "BeamDyn's stiffness-proportional damping is not modelled");
                    }
                }
            }
        }
    }
    let start = line_with(b, 0, "DISTRIBUTED")
        .ok_or_else(|| b.error(BladeErrorKind::MissingKey, "DISTRIBUTED", None, "missing the DISTRIBUTED PROPERTIES section"))?;
    // Every number after the section line, in order: per station, eta and
    // two 6×6 matrices.
    let mut toks: Vec<Token> = Vec::new();
    for i in (start + 1)..b.len() {
        toks.extend(b.tokens(i));
    }
    let per = 1 + 36 + 36;
    if toks.len() < n * per {
        let at = toks.last().cloned();
        return Err(b.error(
            BladeErrorKind::Stations,
            "station_total",
            at.as_ref().or(Some(&nt)),
            format!("station_total = {n} needs {} numbers (eta and two 6×6 matrices a station), found {}", n * per, toks.len()),
        ));
    }
    let (mut stiff, mut mass, mut etas): (Table, Table, Vec<Token>) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        let t = &toks[k * per..(k + 1) * per];
        let eta = b.number("eta", &t[0])?;
        let prev = k.checked_sub(1).map(|p: usize| stiff[p].0);
        positions.station(k, n, eta, prev).map_err(|f| b.fault("eta", Some(&t[0]), f))?;
        let mut mats = [[[0.0; 6]; 6]; 2];
        for (q, m) in mats.iter_mut().enumerate() {
            for (r, row) in m.iter_mut().enumerate() {
                for (c, x) in row.iter_mut().enumerate() {
                    *x = b.number(if q == 0 { "stiffness" } else { "mass" }, &t[1 + 36 * q + 6 * r + c])?;
                }
            }
        }
        stiff.push((eta, mats[0]));
        mass.push((eta, mats[1]));
        etas.push(t[0].clone());
    }
    Ok((stiff, mass, etas))
}

/// A BeamDyn blade file given alone: refused, at its `station_total`, for
/// it has no blade length.
pub(super) fn blade_file_alone(src: &str) -> BladeError {
    let lines = Lines::new(src, None);
    let (line, col, span) = lines.find("station_total").map_or((1, 1, 0..0), |t| (t.line, t.col, t.span));
    BladeError::new(
        BladeErrorKind::MissingKey,
        "station_total",
        "a BeamDyn blade file has no blade length (its key points are in the primary file)",
    )
    .at(line, col, span)
    .with_hint(Some("give the BeamDyn primary file (with kp_total, the key points and BldFile) instead".into()))
}
