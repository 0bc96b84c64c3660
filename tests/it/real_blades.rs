//! Real blades: the BModes and ElastoDyn readers
//! on the NREL 5MW, IEA-3.4-130 and IEA-15-240 blades of tests/data/,
//! against pyBmodes 1.19.1 results recorded once (provenance below) and
//! against the in-project FE reference.

use crate::common::*;
use auxblade::model::blade::{BladeErrorKind, Coordinates, Sections};
use auxblade::model::io::{read_blade, to_toml, BladeFormat, ReadNote, ReadOptions};
use auxblade::Blade;
use std::path::Path;

/// The blade of `path` with its precone set to 0, as pyBmodes (which does
/// not model precone) sees it.
fn unconed(path: &str) -> auxblade::model::io::BladeInput {
    let mut input = read_blade(Path::new(path), &ReadOptions::default()).unwrap();
    input.blade.precone = 0.0;
    input
}

/// A scratch directory for files a test writes (removed first).
fn scratch(name: &str) -> std::path::PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-readers-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The NREL 5MW BModes pair copied into `dir`, with `edit` applied to the
/// main file and `edit_sp` to the section-property file.
fn nrel_copy(dir: &Path, edit: impl Fn(&str) -> String, edit_sp: impl Fn(&str) -> String) -> std::path::PathBuf {
    let main = std::fs::read_to_string("tests/data/nrel5mw/01_nrel5mw_land_blade.bmi").unwrap();
    let sp = std::fs::read_to_string("tests/data/nrel5mw/01_nrel5mw_land_blade_sec_props.dat").unwrap();
    std::fs::write(dir.join("01_nrel5mw_land_blade_sec_props.dat"), edit_sp(&sp)).unwrap();
    let p = dir.join("blade.toml"); // the extension is not trusted: detected by content
    std::fs::write(&p, edit(&main)).unwrap();
    p
}

#[test]
fn bmodes_fields_that_are_not_modelled_are_refused_with_their_location() {
    let d = scratch("refuse");
    // The precone is modelled; axial stiffness gets a note.
    let p = nrel_copy(&d, |s| s.to_string(), |s| s.to_string());
    let ok = read_blade(&p, &ReadOptions::default()).unwrap();
    assert_eq!(ok.format, BladeFormat::BModes);
    assert!((ok.blade.precone - (-2.5f64).to_radians()).abs() < 1e-15);
    assert_eq!(ok.notes, [ReadNote::AxialUnused]);
    assert_eq!(ok.sources.len(), 2);
    // A precone with a cg offset is not: their joint terms are not derived.
    let cg = std::fs::read_to_string("tests/data/cg_twist/cg_blade.bmi").unwrap();
    std::fs::copy("tests/data/cg_twist/cg_sec_props.dat", d.join("cg_sec_props.dat")).unwrap();
    let p = d.join("coned.bmi");
    std::fs::write(&p, cg.replacen("0.0        precone", "-2.5        precone", 1)).unwrap();
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::NotModelled, "precone", 11), "{e}");
    // A tip-mass rotary inertia is read (as iyy_tip, the flap inertia) but,
    // with this file's precone, refused: their joint terms are not derived.
    let p = nrel_copy(&d, |s| s.replacen("0.        iyy_tip", "2.5       iyy_tip", 1), |s| s.to_string());
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::NotModelled, "precone", 11), "{e}");
    assert!(e.message.contains("tip body"), "{e}");
    let p = nrel_copy(
        &d,
        |s| s.replacen("0.        iyy_tip", "2.5       iyy_tip", 1).replacen("-2.5        precone", "0.0         precone", 1),
        |s| s.to_string(),
    );
    let ok = read_blade(&p, &ReadOptions::default()).unwrap();
    assert_eq!(ok.blade.tip_mass.flap_inertia, 2.5);
    // A product of inertia is refused, and passes when it is ignored.
    let p = nrel_copy(&d, |s| s.replacen("0.        ixy_tip", "0.3       ixy_tip", 1), |s| s.to_string());
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::NotModelled, "ixy_tip", 25), "{e}");
    assert_eq!(e.ignorable(), ["ixy_tip"], "{e}");
    assert_eq!(e.hint.as_deref(), Some("give 0"), "{e}");
    let ok = read_blade(&p, &ReadOptions { ignore: vec!["ixy_tip".into()], ..Default::default() }).unwrap();
    let ignored: Vec<_> = ok.notes.iter().filter(|n| n.is_warning()).collect();
    assert!(
        matches!(ignored[..], [ReadNote::Ignored { key, group, value: 0.3, at, .. }] if key == "ixy_tip" && group == "ixy_tip" && at.ends_with("25")),
        "{ignored:?}"
    );
    assert_eq!(ok.notes.iter().filter_map(ReadNote::ignored).collect::<Vec<_>>(), ["ixy_tip"]);
    // Tension- and shear-centre offsets, as BModes defines them.
    let offsets = |sc: &'static str, tc: &'static str| {
        nrel_copy(
            &d,
            |s| s.to_string(),
            move |s| {
                let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
                let row = &mut lines[9];
                let mut cols: Vec<&str> = row.split_whitespace().collect();
                cols[11] = sc;
                cols[12] = tc;
                *row = cols.join("  ");
                lines.join("\n") + "\n"
            },
        )
    };
    // The tension centre off the shear centre refers the edgewise stiffness
    // to it: edge_stff − axial_stff·d². This deck's EA is pyBmodes'
    // placeholder 1e6·EI, so any d above 1 mm leaves none: refused, where
    // BModes' solve returns frequencies of 0.
    let e = read_blade(&offsets("0", "0.25"), &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::OutOfRange, "axial_stff", 10), "{e}");
    assert!(e.message.contains("is not positive"), "{e}");
    let e = read_blade(&offsets("0.05", "0.25"), &ReadOptions::default()).unwrap_err();
    assert_eq!(e.key, "axial_stff", "{e}");
    let ok = read_blade(&offsets("0.05", "0.05"), &ReadOptions::default()).unwrap();
    let Sections::Tabulated(st) = &ok.blade.sections else { panic!() };
    assert_eq!((st[4].props.shear_centre_offset, st[4].props.tension_centre_offset), (0.05, 0.05));
    assert!(!ok.notes.iter().any(|n| matches!(n, ReadNote::EdgeAboutTensionCentre { .. })));
    let ok = read_blade(&offsets("1e-4", "0"), &ReadOptions::default()).unwrap();
    let Sections::Tabulated(st) = &ok.blade.sections else { panic!() };
    let row: Vec<f64> = std::fs::read_to_string("tests/data/nrel5mw/01_nrel5mw_land_blade_sec_props.dat")
        .unwrap()
        .lines()
        .nth(9)
        .unwrap()
        .split_whitespace()
        .map(|c| c.parse().unwrap())
        .collect();
    let (edge, ea) = (row[7], row[9]);
    assert!(((st[4].props.lag_stiffness - (edge - ea * 1e-8)) / edge).abs() < 1e-12, "{} vs {edge} − {ea}·1e-8", st[4].props.lag_stiffness);
    assert_eq!((st[4].props.shear_centre_offset, st[4].props.tension_centre_offset), (1e-4, 0.0));
    assert!(ok.notes.iter().any(|n| matches!(n, ReadNote::EdgeAboutTensionCentre { rows: 1, .. })), "{:?}", ok.notes);
    // The blade stretches: every row keeps its EA, and needs one.
    assert!(ok.blade.has_axial_field());
    assert_eq!(st[4].props.axial_stiffness, ea);
    assert!(st.iter().all(|s| s.props.axial_stiffness > 0.0));
    let p = nrel_copy(
        &d,
        |s| s.to_string(),
        |s| {
            let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
            for (row, col, value) in [(9, 11, "1e-4"), (12, 9, "0")] {
                let mut cols: Vec<&str> = lines[row].split_whitespace().collect();
                cols[col] = value;
                lines[row] = cols.join("  ");
            }
            lines.join("\n") + "\n"
        },
    );
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::OutOfRange, "axial_stff", 13), "{e}");
    assert!(e.message.contains("on every row"), "{e}");
}

#[test]
fn malformed_bmodes_files_name_the_file_line_and_field() {
    let d = scratch("malformed");
    // A row with a column missing.
    let p = nrel_copy(
        &d,
        |s| s.to_string(),
        |s| {
            let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
            let cols: Vec<&str> = lines[6].split_whitespace().collect();
            lines[6] = cols[..12].join("  ");
            lines.join("\n") + "\n"
        },
    );
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.line), (BladeErrorKind::Syntax, 7), "{e}");
    assert!(e.message.contains("12 columns"), "{e}");
    // A word where a number belongs, in the main file.
    let p = nrel_copy(&d, |s| s.replacen("12.1       rot_rpm", "fast       rot_rpm", 1), |s| s.to_string());
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line, e.col), (BladeErrorKind::WrongType, "rot_rpm", 7, 1), "{e}");
    // n_secs larger than the table.
    let p = nrel_copy(&d, |s| s.to_string(), |s| s.replacen("49         n_secs", "60         n_secs", 1));
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str()), (BladeErrorKind::Stations, "n_secs"), "{e}");
    // The section file missing: the error points at sec_props_file.
    let p = nrel_copy(&d, |s| s.replace("01_nrel5mw_land_blade_sec_props.dat", "gone.dat"), |s| s.to_string());
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::Io, "sec_props_file", 31), "{e}");
}

#[test]
fn bmodes_and_elastodyn_files_are_held_to_the_toml_formats_geometry_rules() {
    let d = scratch("geometry");
    // A value in a column times its multiplier, outside the magnitudes the
    // model resolves: refused at the column, as in a TOML file.
    let row = |s: &str, col: usize, value: &str| {
        let mut lines: Vec<String> = s.lines().map(str::to_string).collect();
        let mut cols: Vec<&str> = lines[5].split_whitespace().collect();
        cols[col] = value;
        lines[5] = cols.join("  ");
        lines.join("\n") + "\n"
    };
    let p = nrel_copy(&d, |s| s.to_string(), |s| row(s, 3, "1e-300"));
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line, e.col), (BladeErrorKind::OutOfRange, "mass_den", 6, 29), "{e}");
    assert!(
        e.message.starts_with("mass_den (× multiplier 1) = 1e-300 is outside the range auxblade resolves (1e-20 … 1e20 in SI units)"),
        "{e}"
    );
    // The first station within 1e-9 of the root is at the root.
    let p = nrel_copy(&d, |s| s.to_string(), |s| row(s, 0, "1e-10"));
    let Sections::Tabulated(st) = read_blade(&p, &ReadOptions::default()).unwrap().blade.sections else { panic!() };
    assert_eq!(st[0].x, 0.0);
    // A station count no file can hold is an error, not an allocation.
    let p = nrel_copy(&d, |s| s.to_string(), |s| s.replacen("49         n_secs", "1e300      n_secs", 1));
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str()), (BladeErrorKind::Stations, "n_secs"), "{e}");
    // ElastoDyn: the same rule at the column, after the adjustment factor.
    let main = std::fs::read_to_string("tests/data/nrel5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat").unwrap();
    let blade = std::fs::read_to_string("tests/data/nrel5mw/NRELOffshrBsline5MW_Blade.dat").unwrap();
    std::fs::write(d.join("ed.dat"), main).unwrap();
    std::fs::write(d.join("NRELOffshrBsline5MW_Blade.dat"), blade.replacen("1.811000000000000E+10", "1.811000000000000E+25", 1)).unwrap();
    let all = ReadOptions::default();
    let e = read_blade(&d.join("ed.dat"), &all).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::OutOfRange, "FlpStff", 17), "{e}");
    assert!(e.message.starts_with("FlpStff = 1.811e25 is outside the range"), "{e}");
}

#[test]
fn hub_conn_maps_to_root_conditions() {
    let d = scratch("hubconn");
    for (hc, translation, rows) in [(1, false, 3), (2, true, 0), (3, true, 1), (4, false, 1)] {
        let p = nrel_copy(&d, |s| s.replacen("1         hub_conn", &format!("{hc}         hub_conn"), 1), |s| s.to_string());
        let input = read_blade(&p, &ReadOptions::default()).unwrap();
        assert_eq!(input.blade.coordinates.root_translation, translation, "hub_conn {hc}");
        let text = input.root_conditions.unwrap();
        let set = auxblade::ConstraintSet::from_text("hub.aux", &text).unwrap_or_else(|e| panic!("hub_conn {hc}: {e:?}\n{text}"));
        assert_eq!(set.conditions.len(), rows, "hub_conn {hc}:\n{text}");
    }
    let p = nrel_copy(&d, |s| s.replacen("1         hub_conn", "7         hub_conn", 1), |s| s.to_string());
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str()), (BladeErrorKind::OutOfRange, "hub_conn"), "{e}");
}

#[test]
fn elastodyn_main_file_reads_the_blade_it_names() {
    let main = Path::new("tests/data/nrel5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat");
    let all = ReadOptions::default();
    let ed = read_blade(main, &all).unwrap();
    assert_eq!(ed.format, BladeFormat::ElastoDyn);
    assert!(ed.notes.contains(&ReadNote::InventedTorsion), "{:?}", ed.notes);
    // Its structural damping is read, in percent, as ratios.
    let z = 0.477465 / 100.0;
    assert_eq!(
        (ed.blade.structural_damping.flap.as_slice(), ed.blade.structural_damping.edge.as_slice()),
        ([z, z].as_slice(), [z].as_slice())
    );
    assert!(ed.notes.iter().any(|n| matches!(n, ReadNote::StructuralDamping { .. })), "{:?}", ed.notes);
    // The same blade as the BModes file pyBmodes derived from it, except
    // AdjBlMs = 1.04536, which the BModes file leaves out; 5 printed digits.
    let bm = read_blade(Path::new("tests/data/nrel5mw/01_nrel5mw_land_blade.bmi"), &ReadOptions::default()).unwrap().blade;
    assert_eq!((ed.blade.length, ed.blade.hub_radius, ed.blade.rotor_speed_rpm), (61.5, 1.5, 12.1));
    assert!((ed.blade.precone - (-2.5f64).to_radians()).abs() < 1e-15);
    let (Sections::Tabulated(a), Sections::Tabulated(b)) = (&ed.blade.sections, &bm.sections) else { panic!() };
    assert_eq!(a.len(), b.len());
    for (s, t) in a.iter().zip(b) {
        let close = |x: f64, y: f64| (x - y).abs() <= 6e-5 * y.abs().max(1e-30);
        assert!((s.x - t.x).abs() < 1e-9 * 61.5);
        assert!(close(s.props.mass / 1.04536, t.props.mass), "mass at {}", s.x);
        assert!(close(s.props.flap_stiffness, t.props.flap_stiffness) && close(s.props.lag_stiffness, t.props.lag_stiffness));
        assert!(close(s.props.torsion_stiffness, t.props.torsion_stiffness), "GJ at {}", s.x);
        assert!((s.props.structural_twist - t.props.structural_twist).abs() < 1e-6);
    }
    // An ElastoDyn blade file alone has no length or speed.
    let e = read_blade(Path::new("tests/data/nrel5mw/NRELOffshrBsline5MW_Blade.dat"), &all).unwrap_err();
    assert_eq!((e.kind, e.key.as_str()), (BladeErrorKind::MissingKey, "NBlInpSt"), "{e}");
}

#[test]
fn convert_writes_toml_that_reads_back_as_the_same_blade() {
    for path in ["tests/data/nrel5mw/01_nrel5mw_land_blade.bmi", "tests/data/iea15/05_iea15_monopile_blade.bmi"] {
        let b = read_blade(Path::new(path), &ReadOptions::default()).unwrap().blade;
        let text = to_toml(&b, path);
        let back = Blade::from_toml_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!(
            (back.length, back.hub_radius, back.rotor_speed_rpm, back.coordinates),
            (b.length, b.hub_radius, b.rotor_speed_rpm, b.coordinates)
        );
        let (Sections::Tabulated(a), Sections::Tabulated(c)) = (&b.sections, &back.sections) else { panic!() };
        for (s, t) in a.iter().zip(c) {
            assert_eq!(
                (s.x, s.props.mass, s.props.flap_stiffness, s.props.cg_offset),
                (t.x, t.props.mass, t.props.flap_stiffness, t.props.cg_offset)
            );
            // Twist goes through degrees and back.
            assert!((s.props.structural_twist - t.props.structural_twist).abs() <= 1e-15, "{path}");
        }
    }
}

#[test]
fn toml_twist_and_offset_columns_are_read() {
    let base = std::fs::read_to_string("examples/blades/tabulated.toml").unwrap();
    let twisted = base.replacen("[[station]]\n", "[[station]]\nstructural_twist_deg = 10\ncg_offset = 0.02\n", 1);
    let b = Blade::from_toml_str(&twisted).unwrap();
    let Sections::Tabulated(st) = &b.sections else { panic!() };
    assert!((st[0].props.structural_twist - 10f64.to_radians()).abs() < 1e-15 && st[0].props.cg_offset == 0.02);
    assert!(!b.is_plain());
    // The tension-centre and shear-centre offsets are modelled (tip_body.rs).
    let tc = base.replacen("[[station]]\n", "[[station]]\ntension_centre_offset = 0.1\nshear_centre_offset = 0.02\n", 1);
    let b = Blade::from_toml_str(&tc).unwrap();
    let Sections::Tabulated(st) = &b.sections else { panic!() };
    assert_eq!((st[0].props.tension_centre_offset, st[0].props.shear_centre_offset), (0.1, 0.02));
}

/// pyBmodes 1.19.1 (`pip install pybmodes==1.19.1`, numpy 2.4.6,
/// OPENBLAS_NUM_THREADS=1), run on 2026-12-15 by
/// `benches/compare/pybmodes_compare.py` on these files with precone set to
/// 0: element boundaries on every section station, each interval split into
/// k = 8 and 16 elements, and the Richardson value f16 + (f16 − f8)/3 (its
/// elements take midpoint properties, so it converges as h²). Hz, first six
/// modes. (k = 32 moves NREL 5MW the other way by up to 3e-5, pyBmodes'
/// round-off; the FE model below agrees with these values to 5e-7.)
const PYBMODES: [(&str, f64, [f64; 6]); 6] = [
    ("tests/data/nrel5mw/01_nrel5mw_land_blade.bmi", 12.1, [0.7435745, 1.1193516, 2.0562124, 4.1209985, 4.7112100, 8.3118570]),
    ("tests/data/nrel5mw/01_nrel5mw_land_blade.bmi", 0.0, [0.6928988, 1.1108061, 1.9981573, 4.0989806, 4.6579418, 8.2577642]),
    ("tests/data/iea34/03_iea34_land_blade.bmi", 5.0, [0.7999957, 1.0341051, 2.3946776, 3.2230660, 5.3066096, 7.5571351]),
    ("tests/data/iea34/03_iea34_land_blade.bmi", 0.0, [0.7931088, 1.0323424, 2.3864118, 3.2182322, 5.2992174, 7.5524314]),
    ("tests/data/iea15/05_iea15_monopile_blade.bmi", 7.55, [0.5628533, 0.7336376, 1.6293254, 2.2950543, 3.2909120, 4.6241306]),
    ("tests/data/iea15/05_iea15_monopile_blade.bmi", 0.0, [0.5387624, 0.7279556, 1.6034831, 2.2806565, 3.2653448, 4.6088897]),
];

fn hz(blade: &Blade, root: &str) -> Vec<f64> {
    let set = auxblade::ConstraintSet::from_text("root.aux", root).unwrap();
    let sol = solve(&model(blade), &set, &[]);
    sol.modes.iter().filter(|m| m.kind == auxblade::modal::Kind::Blade && m.eigenvalue[1] > 0.0).take(6).map(|m| m.frequency_hz).collect()
}

#[test]
fn reference_blades_match_converged_pybmodes_within_1e_4() {
    // Within 1e-5 of converged pyBmodes on the first six modes, at rated
    // speed and at 0 rpm, twist on, precone 0 on both sides (≤ 2.5e-6 seen:
    // the series weighted by the flexibility; the smooth series left
    // IEA-3.4's fifth mode 8.7e-5 off at 60 and 4.2e-5 at 80).
    for (path, rpm, want) in PYBMODES {
        let input = unconed(path);
        let n = if path.contains("iea34") { 80 } else { 60 };
        let blade = input.blade.with_rpm(rpm).with_coordinates(Coordinates::uniform(n));
        let got = hz(&blade, input.root_conditions.as_deref().unwrap());
        eprintln!("{path} at {rpm} rpm: {got:?}");
        assert_rel(&format!("{path} at {rpm} rpm"), &got, &want, 1e-5);
    }
}

#[test]
fn fe_reference_matches_pybmodes_on_the_twisted_nrel_5mw_blade() {
    // The twisted-blade FE model against pyBmodes: an independent check of
    // the rotated bending stiffness (with 200 elements it agrees to 5e-7).
    for (path, rpm, want) in &PYBMODES[..2] {
        let blade = unconed(path).blade.with_rpm(*rpm);
        let fe = auxblade_reference::fe::fe_modes(&blade, &auxblade_reference::fe::FeRoot::clamped(), 60).unwrap();
        let got: Vec<f64> = fe.modes.iter().take(6).map(|m| m.omega / (2.0 * std::f64::consts::PI)).collect();
        assert_rel(&format!("FE, {rpm} rpm"), &got, want, 2e-5);
    }
}

/// pyBmodes 1.19.1 on tests/data/cg_twist (made by its make.py), the same
/// way as [`PYBMODES`] (Richardson from k = 8, 16; k = 32 changes it by
/// ≤ 2e-7). Hz, first six modes, at 200 and 0 rpm.
const PYBMODES_CG: [(f64, [f64; 6]); 2] = [
    (200.0, [2.5605330, 3.7494364, 8.3008624, 12.9451171, 13.6334370, 15.3723129]),
    (0.0, [0.4801687, 2.0033912, 2.7513556, 6.7311371, 11.6615227, 13.1446610]),
];

#[test]
fn twist_and_cg_offset_match_pybmodes() {
    // The independent check of the coupled terms (docs/blade.md, "Pretwist
    // and offsets"): the cg offset's inertia and centrifugal couplings with
    // torsion, the rotated bending stiffness and the propeller moment at
    // cos 2θ_i. Inertias ∝ m, since pyBmodes interpolates I/m, not I: with
    // I tapered apart from m the two codes model different blades (1.3e-4
    // apart on the torsion-coupled modes at 200 rpm, FE siding with auxblade).
    let input = read_blade(Path::new("tests/data/cg_twist/cg_blade.bmi"), &ReadOptions::default()).unwrap();
    assert!(!input.blade.is_plain());
    for (rpm, want) in PYBMODES_CG {
        let blade = input.blade.with_rpm(rpm).with_coordinates(Coordinates::uniform(60));
        let got = hz(&blade, input.root_conditions.as_deref().unwrap());
        assert_rel(&format!("cg blade at {rpm} rpm"), &got, &want, 2e-6);
        let fe = auxblade_reference::fe::fe_modes(&blade, &auxblade_reference::fe::FeRoot::clamped(), 60).unwrap();
        let fe: Vec<f64> = fe.modes.iter().take(6).map(|m| m.omega / (2.0 * std::f64::consts::PI)).collect();
        assert_rel(&format!("FE, cg blade at {rpm} rpm"), &fe, &want, 2e-6);
    }
}

/// pyBmodes 1.19.1 (as [`PYBMODES`]) run on 2026-12-20 by
/// `benches/compare/pybmodes_tip_body.py`: the NREL 5MW blade with precone
/// 0, 0 rpm and a tip body of 2000 kg, its centre 0.5 m along the chord,
/// lag, flap and torsion inertias 3000, 2500 and 800 kg m² (pyBmodes given
/// the 0.5 m as `cm_axial`, which it takes as the transverse lever arm of a
/// blade). Hz, first six modes, k = 32 and 64 elements per station
/// interval: mode 4 (the flap inertia rocking on the blade's soft last
/// 0.3 m) still converges there (2.26947, 2.26446 at k = 8, 16), the others
/// move by round-off (≤ 5e-5).
const PYBMODES_TIP_BODY: [[f64; 6]; 2] = [
    [0.35116714, 0.67800842, 1.35362674, 2.26276327, 2.69309915, 3.70150893],
    [0.35117035, 0.67796072, 1.35361363, 2.26228107, 2.69311884, 3.70141748],
];

#[test]
fn a_tip_body_with_offset_and_rotary_inertias_matches_pybmodes() {
    // BModes has no centrifugal terms for its tip mass, so this is 0 rpm:
    // the body's mass matrix and the tip functions on a real blade, whose
    // last 0.3 m is 20 times softer in flap than the metre before it.
    let d = scratch("tip_body");
    let p = nrel_copy(
        &d,
        |s| {
            let mut t = s.replacen("-2.5        precone", "0.0         precone", 1).replacen("12.1       rot_rpm", "0.0        rot_rpm", 1);
            for (k, v) in [("tip_mass", "2000."), ("cm_loc", "0.5"), ("ixx_tip", "3000."), ("iyy_tip", "2500."), ("izz_tip", "800.")] {
                t = t.replacen(&format!("0.        {k}"), &format!("{v:<10}{k}"), 1);
            }
            t
        },
        |s| s.to_string(),
    );
    let input = read_blade(&p, &ReadOptions::default()).unwrap();
    let t = input.blade.tip_mass;
    assert_eq!([t.mass, t.cm_offset, t.lag_inertia, t.flap_inertia, t.pitch_inertia], [2000.0, 0.5, 3000.0, 2500.0, 800.0]);
    assert!(input.notes.contains(&ReadNote::TipOffsets { transverse: 0.5, axial: 0.0, bmodes: false }), "{:?}", input.notes);
    let got = hz(&input.blade.with_coordinates(Coordinates::uniform(60)), input.root_conditions.as_deref().unwrap());
    eprintln!("tip body: {got:?}\n pyBmodes k=64: {:?}", PYBMODES_TIP_BODY[1]);
    assert_rel("tip body vs pyBmodes k = 64", &got, &PYBMODES_TIP_BODY[1], 8e-5);
    // On the converging mode auxblade is past pyBmodes' finest mesh, on the
    // side its refinement goes.
    assert!(got[3] < PYBMODES_TIP_BODY[1][3] && PYBMODES_TIP_BODY[1][3] < PYBMODES_TIP_BODY[0][3]);
}

/// Every number of two blades, in the order serialized, with its path.
fn numbers(b: &Blade) -> Vec<(String, f64)> {
    fn walk(v: &toml::Value, at: String, out: &mut Vec<(String, f64)>) {
        match v {
            toml::Value::Float(x) => out.push((at, *x)),
            toml::Value::Integer(i) => out.push((at, *i as f64)),
            toml::Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| walk(x, format!("{at}[{i}]"), out)),
            toml::Value::Table(t) => t.iter().for_each(|(k, x)| walk(x, format!("{at}.{k}"), out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(&toml::Value::try_from(b).unwrap(), String::new(), &mut out);
    out
}

/// `convert`'s TOML reads back as the blade it was written from, for both
/// file formats, every property to 1e-12; detection goes by structure, not
/// by the source format that the TOML's comments name.
#[test]
fn converted_blades_read_back_to_1e_12() {
    let d = scratch("round_trip");
    let ed = ReadOptions::default();
    for (file, options) in [
        ("tests/data/nrel5mw/01_nrel5mw_land_blade.bmi", ReadOptions::default()),
        ("tests/data/nrel5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat", ed),
        ("tests/data/iea15/05_iea15_monopile_blade.bmi", ReadOptions::default()),
        ("tests/data/iea15_windio/IEA-15-240-RWT.yaml", ReadOptions::default()),
    ] {
        let input = read_blade(Path::new(file), &options).unwrap();
        let text = to_toml(&input.blade, &format!("{file} ({})", input.format.name()));
        assert!(text.lines().next().unwrap().contains(input.format.name()), "the comment names the source format");
        let p = d.join("back.toml");
        std::fs::write(&p, &text).unwrap();
        let back = read_blade(&p, &ReadOptions::default()).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(back.format, BladeFormat::Toml, "{file}");
        let (a, b) = (numbers(&input.blade), numbers(&back.blade));
        assert_eq!(a.len(), b.len(), "{file}");
        assert!(a.len() > 100, "{file}: {} numbers", a.len());
        for ((pa, x), (pb, y)) in a.iter().zip(&b) {
            assert_eq!(pa, pb, "{file}");
            assert!((x - y).abs() <= 1e-12 * x.abs().max(y.abs()), "{file}: {pa}: {x} read back as {y}");
        }
    }
}

/// pyBmodes 1.19.1 (numpy 2.4.6, OPENBLAS_NUM_THREADS=1) run on 2026-12-23
/// by `tests/data/offsets/pybmodes_offsets.py` on the offsets decks: one
/// tapered, twisted blade with no offset, a shear-centre offset of 0.3 m
/// alone, a tension-centre offset of 0.3 m alone, and a cg offset of 0.2 m
/// alone, at 0 and 20 rpm. Elements on every station, each interval split
/// into k = 16, 32, 64 (ratios of successive changes 3.99–4.00: h²); the
/// value is R = f64 + (f64 − f32)/3, f64 within 1.1e-5 of it. Hz, first six
/// modes. BModes' `sc` and `tc` decks give the same frequencies: only
/// tc_offst − sc_offst enters, squared, through its axial coupling.
const PYBMODES_OFFSETS: [(&str, f64, [f64; 6]); 8] = [
    ("none", 0.0, [2.1207034, 3.6631805, 10.1993227, 17.5316827, 26.0880100, 27.9587080]),
    ("none", 20.0, [2.1533553, 3.6683912, 10.2294368, 17.5463242, 26.1172408, 27.9601009]),
    ("sc", 0.0, [2.1206467, 3.5181957, 10.1961475, 16.7754974, 26.0662856, 27.9587080]),
    ("sc", 20.0, [2.1532970, 3.5236229, 10.2262714, 16.7906871, 26.0955664, 27.9601009]),
    ("tc", 0.0, [2.1206467, 3.5181957, 10.1961475, 16.7754974, 26.0662856, 27.9587080]),
    ("tc", 20.0, [2.1532970, 3.5236229, 10.2262714, 16.7906871, 26.0955664, 27.9601009]),
    ("cg", 0.0, [2.1187546, 3.6629837, 10.1483140, 17.5286216, 25.7681527, 34.5630122]),
    ("cg", 20.0, [2.1514823, 3.6681946, 10.1778269, 17.5432836, 25.7967422, 34.5638291]),
];

#[test]
fn each_section_offset_alone_matches_converged_pybmodes() {
    // docs/blade.md, "Offsets as BModes defines them". With no offset and
    // with the cg offset alone the two models are one: within 1e-6. A
    // tension centre off the shear centre (either offset alone) makes the
    // blade stretch: its axial field couples with edgewise bending through
    // EA (u′ − d κ_c), which moves lag 1 by −4.0 % and lag 2 by −4.3 % at
    // rest. That effect agrees with pyBmodes to 2e-5 of itself, and every
    // mode to 3e-6: at 20 rpm this model softens the axial motion by
    // −m Ω² u², which BModes leaves out (−2.8e-6 on lag 1, (Ω/ω_u)² of the
    // offset's effect, the first axial frequency ω_u about 41 Hz).
    let at = |name: &str, rpm: f64| PYBMODES_OFFSETS.iter().find(|p| p.0 == name && p.1 == rpm).unwrap().2;
    for (name, rpm, want) in PYBMODES_OFFSETS {
        let input = read_blade(Path::new(&format!("tests/data/offsets/offsets_{name}.bmi")), &ReadOptions::default()).unwrap();
        let referred = input.notes.iter().any(|n| matches!(n, ReadNote::EdgeAboutTensionCentre { rows: 5, .. }));
        assert_eq!(referred, name == "sc" || name == "tc", "{name}: {:?}", input.notes);
        let blade = input.blade.with_rpm(rpm).with_coordinates(Coordinates::uniform(30));
        let got = hz(&blade, input.root_conditions.as_deref().unwrap());
        eprintln!("offsets {name} at {rpm} rpm: {got:?}");
        if referred {
            // The offset's whole effect, as pyBmodes has it, to 2e-5 of
            // itself (and 3e-6 of the frequency, for the modes it barely
            // moves); every mode within 3e-6.
            let none = at("none", rpm);
            for i in 0..6 {
                let (ours, theirs) = (got[i] - none[i], want[i] - none[i]);
                assert!(
                    (ours - theirs).abs() <= 2e-5 * theirs.abs() + 3e-6 * none[i],
                    "{name} at {rpm} rpm, mode {}: moved {ours:.7} Hz, pyBmodes {theirs:.7}",
                    i + 1
                );
            }
            assert_rel(&format!("{name} at {rpm} rpm"), &got, &want, 3e-6);
        } else {
            assert_rel(&format!("{name} at {rpm} rpm"), &got, &want, 1e-6);
        }
    }
}

#[test]
fn bmodes_compat_leaves_out_the_tension_centre_coupling_as_bmodes_does() {
    // docs/blade.md, "Which reading": `--bmodes-compat` models a blade whose
    // tension centre is off its shear centre as BModes' linear beam, without
    // the Hodges–Dowell T·e_A coupling. At 20 rpm the flap modes (1, 3, 5)
    // then agree with converged pyBmodes to 1e-7 (with the coupling,
    // 7e-7 to 1.2e-6); the lag modes keep this model's −m Ω² u², which
    // BModes also leaves out (−2.8e-6 on lag 1).
    for name in ["sc", "tc"] {
        let p = format!("tests/data/offsets/offsets_{name}.bmi");
        let full = read_blade(Path::new(&p), &ReadOptions::default()).unwrap();
        let compat = read_blade(Path::new(&p), &ReadOptions { bmodes_compat: true, ..ReadOptions::default() }).unwrap();
        assert!(!full.blade.bmodes_linear && compat.blade.bmodes_linear);
        assert!(compat.notes.contains(&ReadNote::BModesLinear) && compat.notes.iter().any(|n| n.is_warning()), "{:?}", compat.notes);
        let want = PYBMODES_OFFSETS.iter().find(|p| p.0 == name && p.1 == 20.0).unwrap().2;
        let root = compat.root_conditions.as_deref().unwrap();
        let with = hz(&full.blade.with_rpm(20.0).with_coordinates(Coordinates::uniform(30)), root);
        let without = hz(&compat.blade.with_rpm(20.0).with_coordinates(Coordinates::uniform(30)), root);
        for i in [0, 2, 4] {
            assert!((without[i] / want[i] - 1.0).abs() < 1e-7, "{name} mode {}: {} against {}", i + 1, without[i], want[i]);
            assert!((with[i] / want[i] - 1.0).abs() > 5e-7, "{name} mode {}: the coupling moves it", i + 1);
        }
        // The TOML keeps it.
        let text = to_toml(&compat.blade, "test");
        assert!(text.contains("bmodes_linear = true"), "{text}");
        assert_eq!(Blade::from_toml_str(&text).unwrap(), compat.blade);
    }
}
