//! BModes' certification case Test01 (a non-uniform blade at 60 rpm, twist,
//! cg offset, shear-centre offset up to 0.098 m, tension-centre offset 0):
//! read as BModes defines its offsets (the edgewise stiffness referred to
//! the tension centre, docs/blade.md, "Offsets as BModes defines them"),
//! against converged pyBmodes on the same files.
//!
//! The input files are old-NWTC/BModes' `CertTest/Test01_nonunif_blade.bmi`
//! and `CertTest/blade_sec_props.dat` (commit c8a0b485439863b1943d4c76959206658b16347f).
//! They are not in this repository: that repository carries no licence (its
//! licence file was removed in 22fccb1: "removed liceinse because I'm not
//! sure that is is Apache").
//! The tests are ignored by default and run with `--ignored` where the pair
//! is found: in `$AUXBLADE_BMODES_CERTTEST`, then `tests/data/bmodes_certtest/`,
//! then `../shared/data/bmodes-certtest/`. Run so, they fail when none has it
//! (tests/data/bmodes_certtest/README.md).
//!
//! Recorded with the numbers below: the shear-centre offset moves converged
//! pyBmodes' lag 2 by 0.99 % (6.5982318 Hz as given, 6.6642187 Hz with
//! `sc_offst` zeroed).

use crate::common::*;
use auxblade::modal::Family;
use auxblade::model::blade::{Coordinates, Sections};
use auxblade::model::io::{read_blade, BladeInput, ReadNote, ReadOptions};
use auxblade::Blade;
use std::path::{Path, PathBuf};

const BMI: &str = "Test01_nonunif_blade.bmi";

/// Why the tests are ignored by default.
const NEEDS: &str = "needs BModes CertTest Test01 (not shipped: no licence); set AUXBLADE_BMODES_CERTTEST=DIR and run with --ignored";

/// The directory holding Test01's two files; a test run without them fails.
fn certtest_dir() -> PathBuf {
    let mut dirs: Vec<PathBuf> = std::env::var_os("AUXBLADE_BMODES_CERTTEST").map(PathBuf::from).into_iter().collect();
    dirs.push(PathBuf::from("tests/data/bmodes_certtest"));
    dirs.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/bmodes-certtest"));
    let found = dirs.into_iter().find(|d| d.join(BMI).is_file() && d.join("blade_sec_props.dat").is_file());
    found.unwrap_or_else(|| panic!("no {BMI}: {NEEDS} (tests/data/bmodes_certtest/README.md)"))
}

fn read(dir: &Path) -> BladeInput {
    read_blade(&dir.join(BMI), &ReadOptions::default()).unwrap()
}

/// pyBmodes 1.19.1 (`python3 -m venv /tmp/pyb && /tmp/pyb/bin/pip install
/// pybmodes==1.19.1`; numpy 2.4.6, scipy 1.17.1, OPENBLAS_NUM_THREADS=1), run
/// on 2026-12-23 by `tests/data/bmodes_certtest/pybmodes_certtest.py DIR` on
/// Test01 (rot_rpm 60, hub_conn 1, precone 0). Hz, first ten modes.
///
/// `A`: the files as given. `B`: the same with `sc_offst` set to 0 on every
/// row. Both on element boundaries at every one of the 21 section stations,
/// each interval split into k = 8, 16, 32, 64 elements; pyBmodes takes
/// midpoint properties, so h²: the ratios of successive changes are 3.2–4.2
/// from k = 16 on, and the value is R = f32 + (f32 − f16)/3. R from k = 8,
/// 16 differs by ≤ 4.5e-6 and f64 by ≤ 3.1e-6 (the torsion modes 6 and 9
/// are the slowest): pyBmodes is converged to a few 1e-6.
///
/// On the deck's own 12 elements pyBmodes gives 1.75165, 1.94437, 4.19119,
/// 6.34915, 8.29126, 10.24977, 14.02093, 14.53619, 18.85474, 21.60675, BModes'
/// own `CertTest/TestFiles/Test01_nonunif_blade.out` (v3.00.00, 2008) prints
/// 1.7517, 1.9444, 4.1912, 6.3492, 8.2913, 10.250, 14.021, 14.536, 18.855,
/// 21.607: the same to every printed digit, so pyBmodes is BModes here.
const PYBMODES_A: [f64; 10] =
    [1.7791571, 2.0005508, 4.3344688, 6.5982318, 8.6594161, 10.2339002, 14.7066789, 15.3004256, 19.0812382, 22.7939686];
/// `A` at 0 rpm (`rot_rpm` 0; the same script, k = 16, 32, run on
/// 2026-12-23).
const PYBMODES_A_AT_REST: [f64; 10] =
    [1.2293099, 1.8682248, 3.6604463, 6.2890359, 7.9759777, 10.2067222, 14.2676807, 14.7759850, 19.0680272, 22.1774811];
/// See [`PYBMODES_A`].
const PYBMODES_B: [f64; 10] =
    [1.7792533, 2.0034951, 4.3345098, 6.6642187, 8.6599800, 10.2339680, 14.8668006, 15.3761268, 19.0817493, 22.7975139];
/// `B` with its table resampled onto 32 equal sub-intervals of every station
/// interval, every column linearly (the same script; k = 1, 2 elements per
/// sub-interval, R = f2 + (f2 − f1)/3; 16 sub-intervals differ by ≤ 1.1e-5).
/// pyBmodes, like BModes, interpolates a rotary inertia as I/m between
/// stations, auxblade interpolates I: the same table is two blades to them.
/// Resampled, pyBmodes' I is auxblade's. Only the two torsion modes (6, 9)
/// move, by −2.2e-3 and −3.4e-3; with I ∝ m in the table (and cg offset 0,
/// 0 rpm; not recorded here) the two codes agree on them to 6e-5 unresampled.
const PYBMODES_B_LINEAR_I: [f64; 10] =
    [1.7792534, 2.0034944, 4.3344943, 6.6642170, 8.6599255, 10.2112843, 14.8666293, 15.3759068, 19.0159789, 22.7947466];

/// Blade modes by frequency: (Hz, torsion-dominated).
fn modes(blade: &Blade, root: &str, n: usize) -> Vec<(f64, bool)> {
    let set = auxblade::ConstraintSet::from_text("root.aux", root).unwrap();
    let sol = solve(&model(blade), &set, &[]);
    sol.modes
        .iter()
        .filter(|m| m.kind == auxblade::modal::Kind::Blade && m.eigenvalue[1] > 0.0)
        .take(n)
        .map(|m| (m.frequency_hz, m.dominant == Family::Torsion))
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
#[ignore = "needs BModes CertTest Test01 (not shipped: no licence); set AUXBLADE_BMODES_CERTTEST=DIR"]
fn test01_reads_its_offsets_as_bmodes_defines_them() {
    let input = read(&certtest_dir());
    // 19 of the 21 rows have sc_offst ≠ tc_offst = 0.
    assert!(input.notes.iter().any(|n| matches!(n, ReadNote::EdgeAboutTensionCentre { rows: 19, .. })), "{:?}", input.notes);
    let Sections::Tabulated(st) = &input.blade.sections else { panic!() };
    assert_eq!(st.len(), 21);
    assert!(st.iter().any(|s| s.props.shear_centre_offset != 0.0) && st.iter().all(|s| s.props.tension_centre_offset == 0.0));
    assert!(st.iter().any(|s| s.props.cg_offset > 0.2), "cg offset kept");
    assert_eq!((input.blade.rotor_speed_rpm, input.blade.length, input.blade.hub_radius), (60.0, 33.25, 1.75));
}

#[test]
#[ignore = "needs BModes CertTest Test01 (not shipped: no licence); set AUXBLADE_BMODES_CERTTEST=DIR"]
fn test01_matches_converged_pybmodes_at_rest_and_at_60_rpm() {
    let input = read(&certtest_dir());
    let root = input.root_conditions.as_deref().unwrap();
    // Read as labelled, 40 per series (the series weighted by the
    // flexibility, model::bending_flex: the smooth series needed 120 to
    // come within 1.5e-4 on this blade's steep root and tip tables).
    let got = modes(&input.blade.with_rpm(0.0).with_coordinates(Coordinates::uniform(40)), root, 10);
    eprintln!("Test01 at rest, 40 per series: {got:?}");
    let hz: Vec<f64> = got.iter().map(|m| m.0).collect();
    let torsion: Vec<usize> = (0..10).filter(|&i| got[i].1).collect();
    assert_eq!(torsion, [5, 8], "torsion-dominated modes");
    for i in (0..10).filter(|i| !torsion.contains(i)) {
        // (Mode 10 is −1.2e-4: it shares the torsion modes' difference of
        // interpolated inertia.)
        assert!(rel(hz[i], PYBMODES_A_AT_REST[i]) < 3e-4, "mode {} at rest: {} vs {}", i + 1, hz[i], PYBMODES_A_AT_REST[i]);
    }
    // The torsion modes differ by the interpolation of I alone (measured
    // on the zeroed deck, resampled: PYBMODES_B_LINEAR_I).
    for i in [5, 8] {
        let (d, want) = (hz[i] / PYBMODES_A_AT_REST[i] - 1.0, PYBMODES_B_LINEAR_I[i] / PYBMODES_B[i] - 1.0);
        assert!((d - want).abs() < 3e-4, "mode {}: {d:.2e} from pyBmodes, {want:.2e} by the interpolation", i + 1);
    }
    // At 60 rpm the lag modes stay as close; the flap modes move by up to
    // −1.9e-3 through the Hodges–Dowell T·e_A coupling of the tension
    // centre off the shear centre, which BModes' linear model leaves out.
    let got = modes(&input.blade.with_coordinates(Coordinates::uniform(40)), root, 10);
    eprintln!("Test01 at 60 rpm, 40 per series: {got:?}");
    let hz: Vec<f64> = got.iter().map(|m| m.0).collect();
    for (i, lag) in [(1, true), (3, true), (0, false), (2, false), (4, false)] {
        let d = rel(hz[i], PYBMODES_A[i]);
        assert!(if lag { d < 3e-4 } else { d < 2.5e-3 }, "mode {} at 60 rpm: {} vs {} ({d:.1e})", i + 1, hz[i], PYBMODES_A[i]);
    }
    // Read as BModes reads it (`--bmodes-compat`: its linear beam, no
    // T·e_A, and its inertias interpolated as m·(I/m)), every mode at rest
    // and at 60 rpm, torsion included, within 1e-4 of converged pyBmodes
    // (≤ 4.6e-5 seen at 40 per series, the lag modes −2.1e-5 to +4.5e-5 from
    // 20 per series on; the torsion modes 1.6e-7).
    let input = read_bmodes_way(BMI);
    assert!(input.blade.bmodes_linear && input.notes.contains(&ReadNote::BModesLinear));
    assert!(input.blade.inertia_per_mass && input.notes.contains(&ReadNote::InertiaPerMass));
    for (rpm, want) in [(0.0, PYBMODES_A_AT_REST), (60.0, PYBMODES_A)] {
        let got = modes(&input.blade.with_rpm(rpm).with_coordinates(Coordinates::uniform(40)), root, 10);
        eprintln!("Test01 at {rpm} rpm, BModes' reading, 40 per series: {got:?}");
        for i in 0..10 {
            let d = rel(got[i].0, want[i]);
            assert!(d < 1e-4, "mode {} at {rpm} rpm, BModes' reading: {} vs {} ({d:.1e})", i + 1, got[i].0, want[i]);
        }
    }
}

/// pyBmodes 1.19.1 on CertTest Test02–Test04 (the same venv, 2026-12-24,
/// `tests/data/towers/pybmodes_towers.py DIR/Test0N_….bmi`): element
/// boundaries on every station (and wire attachment), k = 8, 16, 32 per
/// interval, R = f32 + (f32 − f16)/3; R from k = 8, 16 differs by ≤ 4.3e-6
/// (Test02), ≤ 1e-7 (Test03, Test04). Hz, first eight modes. pyBmodes reads
/// the tip masses as BModes does ([`ReadOptions::bmodes_compat`]).
const PYB_TEST02: [f64; 8] = [1.6479809, 1.8788677, 3.7089691, 5.8390849, 7.5517391, 9.9851170, 13.0135489, 13.4205711];
/// Test02 with `romg` 0 (the same script).
const PYB_TEST02_AT_REST: [f64; 8] = [1.1269118, 1.7517234, 3.1736384, 5.5827294, 7.0215864, 9.9154950, 12.6420642, 13.0106770];
/// See [`PYB_TEST02`]: Test03, the tower with a top mass (its 8th mode is
/// axial: the top body's offset couples it with fore-aft bending).
const PYB_TEST03: [f64; 8] = [0.4218115, 0.4220591, 1.9512922, 2.4718545, 2.5405359, 5.0888023, 5.2416150, 10.0041223];
/// See [`PYB_TEST02`]: Test04, the tower on two sets of wires.
const PYB_TEST04: [f64; 8] = [1.1475174, 1.1546484, 1.9559342, 5.0925797, 5.2975439, 9.9238879, 19.2863833, 19.2920768];

/// `name` of the CertTest directory, read as BModes reads it.
fn read_bmodes_way(name: &str) -> BladeInput {
    let dir = certtest_dir();
    let p = dir.join(name);
    assert!(p.is_file(), "no {name} beside {BMI}: {NEEDS}");
    read_blade(&p, &ReadOptions { bmodes_compat: true, ..ReadOptions::default() }).unwrap()
}

#[test]
#[ignore = "needs BModes CertTest Test02 (not shipped: no licence); set AUXBLADE_BMODES_CERTTEST=DIR"]
fn test02_blade_with_tip_mass_matches_converged_pybmodes() {
    let input = read_bmodes_way("Test02_blade_with_tip_mass.bmi");
    assert!(input.blade.tip_mass.inertia_only && input.notes.contains(&ReadNote::TipInertiaOnly { tower: false }));
    assert!(input.blade.bmodes_linear && input.blade.inertia_per_mass);
    let root = input.root_conditions.as_deref().unwrap();
    // Read as BModes reads it, every mode at rest and at 60 rpm, the
    // torsion mode (6) included, within 1e-4 (40 per series).
    for (rpm, want) in [(0.0, PYB_TEST02_AT_REST), (60.0, PYB_TEST02)] {
        let got = modes(&input.blade.with_rpm(rpm).with_coordinates(Coordinates::uniform(40)), root, 8);
        eprintln!("Test02 at {rpm} rpm, 40 per series: {got:?}");
        for (i, (hz, _)) in got.iter().enumerate() {
            let d = rel(*hz, want[i]);
            assert!(d < 1e-4, "mode {} at {rpm} rpm: {hz} vs {} ({d:.1e})", i + 1, want[i]);
        }
    }
    // Modelled in full (the tip mass's tension and softening), the first flap
    // mode is 4 % higher than BModes'.
    let full = Blade { tip_mass: auxblade::model::blade::TipMass { inertia_only: false, ..input.blade.tip_mass }, ..input.blade.clone() };
    let got = modes(&full.with_coordinates(Coordinates::uniform(30)), root, 1);
    assert!(got[0].0 > 1.03 * PYB_TEST02[0], "{got:?}");
}

#[test]
#[ignore = "needs BModes CertTest Test03 and Test04 (not shipped: no licence); set AUXBLADE_BMODES_CERTTEST=DIR"]
fn test03_and_test04_towers_match_converged_pybmodes_to_1e_4() {
    for (name, want) in [("Test03_tower.bmi", PYB_TEST03), ("Test04_wires_supported_tower.bmi", PYB_TEST04)] {
        let input = read_bmodes_way(name);
        let root = input.root_conditions.as_deref().unwrap();
        let got = modes(&input.blade.with_coordinates(Coordinates::uniform(30)), root, 8);
        for (i, (hz, _)) in got.iter().enumerate() {
            let d = rel(*hz, want[i]);
            assert!(d < 1e-4, "{name} mode {}: {hz} vs {} ({d:.1e})", i + 1, want[i]);
        }
    }
}
