//! Towers (`beam_type = 2`): the BModes reader's tower, its top body and
//! tension wires, against converged pyBmodes 1.19.1 on the towers pyBmodes
//! ships, against the FE reference with the body's offsets as labelled,
//! and against the exact uniform tower with a top mass.

use crate::common::*;
use auxblade::modal::Family;
use auxblade::model::blade::{BladeErrorKind, Coordinates, SectionProps, Sections, TipMass};
use auxblade::model::io::{read_blade, BladeInput, ReadNote, ReadOptions};
use auxblade::model::ComponentKind;
use auxblade::Blade;
use std::path::Path;

fn read(path: &str, bmodes_compat: bool) -> BladeInput {
    read_blade(Path::new(path), &ReadOptions { bmodes_compat, ..Default::default() }).unwrap()
}

/// The first `n` oscillatory modes of `input` under the root conditions
/// its file implies, with `k` coordinates per series: (Hz, dominant).
fn modes(input: &BladeInput, k: usize, n: usize) -> Vec<(f64, Family)> {
    let blade = input.blade.with_coordinates(Coordinates { lag: k, flap: k, torsion: k, ..input.blade.coordinates });
    let set = auxblade::ConstraintSet::from_text("root.aux", input.root_conditions.as_deref().unwrap()).unwrap();
    let sol = solve(&model(&blade), &set, &[]);
    sol.modes.iter().filter(|m| m.eigenvalue[1] > 1e-6).take(n).map(|m| (m.frequency_hz, m.dominant.family)).collect()
}

/// pyBmodes 1.19.1 (`python3 -m venv /tmp/pyb && /tmp/pyb/bin/pip install
/// pybmodes==1.19.1`; numpy 2.4.6, OPENBLAS_NUM_THREADS=1), run on
/// 2026-12-24 by `tests/data/towers/pybmodes_towers.py` on each deck: element
/// boundaries on every station and wire attachment, each interval split
/// into k = 8, 16, 32 elements, R = f32 + (f32 − f16)/3 (midpoint
/// properties, h²); R from k = 8, 16 differs by ≤ 1.3e-7. Hz, first eight
/// modes (bending, with Test03's axial mode). pyBmodes reads a `hub_conn =
/// 1` tower's tip mass as BModes does, so these compare with the BModes
/// reading ([`ReadOptions::bmodes_compat`]).
const PYB_NREL5MW_LAND: [f64; 8] = [0.3305194, 0.3335543, 1.8777717, 2.2460881, 4.6383399, 5.0114668, 11.2908583, 11.4313682];
/// See [`PYB_NREL5MW_LAND`]: `nrel5mw_land_tower_wires.bmi`, the same tower
/// with two sets of wires.
const PYB_NREL5MW_WIRES: [f64; 8] = [0.3987138, 0.4031849, 1.9322506, 2.3131836, 4.6708403, 5.0328945, 11.3335536, 11.4731963];
/// See [`PYB_NREL5MW_LAND`]: `03_iea34_land_tower.bmi`.
const PYB_IEA34_LAND: [f64; 8] = [0.4182014, 0.4205148, 1.8791151, 2.0675182, 3.7967326, 4.3839778, 8.0171884, 8.2895424];
/// See [`PYB_NREL5MW_LAND`]: `05_iea15_monopile_tower.bmi`, the IEA-15
/// monopile and tower clamped at the seabed (BModes 3's platform block
/// empty, its wall steps as pairs of stations 6e-6 apart, each pair one
/// element boundary at its midpoint).
const PYB_IEA15_MONOPILE: [f64; 8] = [0.1882747, 0.1887011, 1.1735011, 1.2291894, 2.6199563, 2.8822986, 4.5519572, 5.3458441];
/// See [`PYB_NREL5MW_LAND`]: `02_nrel5mw_oc3monopile_tower.bmi`, the NREL
/// 5MW tower on the OC3 monopile, clamped at the seabed (its 7th mode is
/// torsion).
const PYB_NREL5MW_OC3_MONOPILE: [f64; 8] = [0.2872424, 0.2895812, 1.5925880, 1.8780007, 3.5283145, 3.8566182, 4.8924685, 7.8744218];

fn worst(got: &[(f64, Family)], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    got.iter().zip(want).map(|(g, w)| (g.0 - w).abs() / w).fold(0.0, f64::max)
}

#[test]
fn reference_towers_match_converged_pybmodes_to_1e_4() {
    for (path, want) in [
        ("tests/data/towers/01_nrel5mw_land_tower.bmi", PYB_NREL5MW_LAND),
        ("tests/data/towers/nrel5mw_land_tower_wires.bmi", PYB_NREL5MW_WIRES),
        ("tests/data/towers/03_iea34_land_tower.bmi", PYB_IEA34_LAND),
        ("tests/data/towers/02_nrel5mw_oc3monopile_tower.bmi", PYB_NREL5MW_OC3_MONOPILE),
    ] {
        let input = read(path, true);
        assert_eq!(input.blade.kind, ComponentKind::Tower);
        assert!(input.notes.iter().any(|n| matches!(n, ReadNote::TipOffsets { bmodes: true, .. })), "{path}: the reading is said");
        let got = modes(&input, 30, 8);
        let err = worst(&got, &want);
        assert!(err < 1e-4, "{path}: worst relative difference {err:.2e}: {got:?}");
        // Fore-aft and side-side alternate: the pairs of a round tower.
        assert!(got[..6].iter().all(|(_, f)| matches!(f, Family::Lag | Family::Flap)), "{path}: {got:?}");
    }
}

#[test]
fn wires_are_springs_at_their_nodes_and_stiffen_the_tower() {
    let input = read("tests/data/towers/nrel5mw_land_tower_wires.bmi", true);
    let Some(ReadNote::TowerWires { at }) = input.notes.iter().find(|n| matches!(n, ReadNote::TowerWires { .. })) else {
        panic!("no wires note: {:?}", input.notes)
    };
    // node_attach 6 and 15 of el_loc 0, 0.05, …, 1 on 87.6 m; 3 wires of
    // 2e6 N/m at 45° and of 1.5e6 N/m at 30°: n k cos² θ.
    assert_eq!(at.len(), 2);
    assert!((at[0].0 - 0.25 * 87.6).abs() < 1e-12 && (at[1].0 - 0.70 * 87.6).abs() < 1e-12, "{at:?}");
    assert!((at[0].1 - 3.0 * 2e6 * 0.5).abs() < 1e-6 && (at[1].1 - 3.0 * 1.5e6 * 0.75).abs() < 1e-6, "{at:?}");
    let plain = modes(&read("tests/data/towers/01_nrel5mw_land_tower.bmi", true), 20, 2);
    let wired = modes(&input, 20, 2);
    assert!(wired[0].0 > 1.15 * plain[0].0, "{plain:?} {wired:?}");
}

#[test]
fn labelled_tower_top_body_matches_the_fe_reference() {
    use auxblade_reference::fe::{fe_modes, FeRoot};
    // As labelled: cm_loc −0.41378 m fore-aft, cm_axial 1.96256 m, the
    // inertias and izx of the RNA. The deck's EA is a placeholder (1e6 EI),
    // so the FE's inextensional beam is its limit. Its rotary inertias are
    // placeholders too (1.6e-5 m); those of a thin tube of 3 m radius
    // (4.5 m² · m each) keep its torsion modes within the FE's range.
    let mut input = read("tests/data/towers/01_nrel5mw_land_tower.bmi", false);
    if let Sections::Tabulated(st) = &mut input.blade.sections {
        for s in st {
            (s.props.chordwise_inertia, s.props.flapwise_inertia) = (4.5 * s.props.mass, 4.5 * s.props.mass);
        }
    }
    let t = input.blade.tip_mass;
    assert_eq!((t.cm_offset, t.cm_axial), (-0.413780, 1.962560));
    assert_eq!((t.lag_inertia, t.flap_inertia, t.pitch_inertia), (2.3530e7, 4.3700e7, 2.5420e7));
    assert_eq!(t.products, [0.0, 0.0, -1.1690e6]);
    let got = modes(&input, 30, 6);
    let fe = fe_modes(&input.blade, &FeRoot::clamped(), 400).unwrap();
    let want: Vec<f64> =
        fe.modes.iter().filter(|m| m.s_c64().im > 1e-6).take(6).map(|m| m.s_c64().im / (2.0 * std::f64::consts::PI)).collect();
    let err = worst(&got, &want);
    assert!(err < 1e-5, "worst {err:.2e}: {got:?} against {want:?}");
    // The labelled reading is another tower than BModes': 3 % lower first
    // modes (the published 0.32 Hz first fore-aft mode, not pyBmodes' 0.33).
    assert!(got[0].0 < 0.97 * PYB_NREL5MW_LAND[0], "{got:?}");
}

/// The roots λ = βL of `1 + cos λ cosh λ − μ λ (sin λ cosh λ − cos λ sinh λ) = 0`,
/// a cantilever with a point mass μ m L at its free end (Blevins, Table
/// 8-1), by bisection.
fn top_mass_roots(mu: f64, n: usize) -> Vec<f64> {
    let f = |l: f64| 1.0 + l.cos() * l.cosh() - mu * l * (l.sin() * l.cosh() - l.cos() * l.sinh());
    let mut roots = Vec::new();
    let mut a = 0.1;
    while roots.len() < n {
        let b = a + 0.01;
        if f(a) * f(b) < 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(lo) * f(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        a = b;
    }
    roots
}

#[test]
fn uniform_tower_with_a_top_mass_is_exact() {
    let (l, m, ei) = (80.0, 5000.0, 5e10);
    let section = SectionProps {
        flap_stiffness: ei,
        lag_stiffness: ei,
        torsion_stiffness: 1e11,
        mass: m,
        chordwise_inertia: 1e-6,
        flapwise_inertia: 1e-6,
        ..SectionProps::default()
    };
    let tower = Blade {
        length: l,
        rotor_speed_rpm: 0.0,
        hub_radius: 0.0,
        sections: Sections::Uniform(section),
        coordinates: Coordinates::uniform(60),
        tip_mass: TipMass { mass: m * l, ..TipMass::default() },
        precone: 0.0,
        structural_damping: Default::default(),
        kind: ComponentKind::Tower,
        bmodes_linear: false,
        inertia_per_mass: false,
    };
    let set = auxblade::ConstraintSet::from_text("clamped.aux", "at x = 0:\n  v' = 0; w' = 0; phi = 0\n").unwrap();
    let sol = solve(&model(&tower), &set, &[]);
    let exact: Vec<f64> = top_mass_roots(1.0, 3).iter().map(|b| (b / l).powi(2) * (ei / m).sqrt()).collect();
    assert!((top_mass_roots(1.0, 1)[0] - 1.24792).abs() < 1e-5);
    // A round tower: each root twice, one fore-aft and one side-side mode
    // (any combination of the two, so the pair is named by either). The
    // rotary inertias are 1e-6 kg m, so torsion is 1e8 times faster than
    // bending: each block is resolved on its own. A point mass converges
    // as about N⁻³ on this basis (1.6e-8, 5.6e-7, 2.1e-6 estimated at 60).
    let bending: Vec<_> = sol.modes.iter().filter(|m| m.eigenvalue[1] > 0.0 && m.dominant != Family::Torsion).take(6).collect();
    for (pair, w) in bending.chunks(2).zip(&exact) {
        for g in pair {
            assert!(["fore-aft", "side-side"].contains(&g.dominant.name()), "{}", g.dominant.name());
            assert!((g.frequency_rad_s - w).abs() < 1e-5 * w, "{} against {w}", g.frequency_rad_s);
        }
    }
}

/// The path of a main file to write in a fresh scratch directory `tag`
/// that holds a copy of `sec_props` from tests/data/towers.
fn scratch_deck(tag: &str, sec_props: &str) -> std::path::PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::copy(Path::new("tests/data/towers").join(sec_props), d.join(sec_props)).unwrap();
    d.join(format!("{tag}.bmi"))
}

/// A copy of the NREL 5MW tower deck with `edit` applied, in a scratch
/// directory.
fn edited(name: &str, edit: impl Fn(&str) -> String) -> std::path::PathBuf {
    let p = scratch_deck(&format!("tower-{name}"), "01_nrel5mw_land_tower_sec_props.dat");
    let main = std::fs::read_to_string("tests/data/towers/nrel5mw_land_tower_wires.bmi").unwrap();
    std::fs::write(&p, edit(&main)).unwrap();
    p
}

#[test]
fn tower_support_errors_are_located() {
    for (edit, kind, key, line) in [
        (("1         tow_support", "2         tow_support"), BladeErrorKind::NotModelled, "tow_support", 51),
        (("1         tow_support", "7         tow_support"), BladeErrorKind::OutOfRange, "tow_support", 51),
        (("6 15      node_attach", "6 23      node_attach"), BladeErrorKind::OutOfRange, "node_attach", 55),
        (("6 15      node_attach", "1 15      node_attach"), BladeErrorKind::OutOfRange, "node_attach", 55),
        (("3 3       n_wires", "3 2       n_wires"), BladeErrorKind::OutOfRange, "n_wires", 54),
        (("45. 30.   th_wire", "45. 95.   th_wire"), BladeErrorKind::OutOfRange, "th_wire", 57),
        (("2.e6 1.5e6 wire_stfness", "2.e6 -1.5e6 wire_stfness"), BladeErrorKind::OutOfRange, "wire_stfness", 56),
        (("6 15      node_attach", "6         node_attach"), BladeErrorKind::WrongType, "node_attach", 55),
        (("2         beam_type", "3         beam_type"), BladeErrorKind::OutOfRange, "beam_type", 6),
    ] {
        let p = edited(key, |s| {
            assert!(s.contains(edit.0), "{}", edit.0);
            s.replace(edit.0, edit.1)
        });
        let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
        assert_eq!((e.kind, e.key.as_str(), e.line as usize), (kind, key, line), "{}: {e}", edit.1);
    }
}

#[test]
fn a_tower_does_not_rotate() {
    use auxblade::front::problem::{BladeSource, Conditions, Override, Problem};
    let p = Problem {
        blade: BladeSource::File("tests/data/towers/01_nrel5mw_land_tower.bmi".into()),
        conditions: Conditions::Implied,
        overrides: vec![Override::declared("rotor_speed_rpm", 10.0)],
        ..Problem::default()
    };
    let e = p.load().unwrap_err();
    assert!(e.to_string().contains("tower, which does not rotate"), "{e}");
}

#[test]
fn a_tower_converts_to_the_tower_form_and_reads_back_the_same() {
    use auxblade::model::io::to_toml;
    for bmodes_compat in [false, true] {
        let input = read("tests/data/towers/nrel5mw_land_tower_wires.bmi", bmodes_compat);
        let text = to_toml(&input.blade, "test");
        assert!(text.contains("[tower]") && text.contains("side_side_yaw_product = -1169000.0"), "{text}");
        assert_eq!(Blade::from_toml_str(&text).unwrap(), input.blade);
    }
    // A floating tower: free base, axial field and all; its platform is in
    // the root conditions, which `convert` writes beside.
    let input = read("tests/data/towers/07_nrel5mw_oc3hywind_spar_tower.bmi", false);
    assert_eq!(Blade::from_toml_str(&to_toml(&input.blade, "test")).unwrap(), input.blade);
}

#[test]
fn tower_form_errors_use_the_tower_names() {
    let good = "[tower]\nheight = 80.0\n[section]\nfore_aft_stiffness = 5e10\nside_side_stiffness = 5e10\ntorsion_stiffness = 1e11\nmass = 5000\nfore_aft_inertia = 1e3\nside_side_inertia = 1e3\n[top_mass]\nmass = 4e5\nyaw_inertia = 1e6\nfore_aft_yaw_product = 1e4\n";
    let t = Blade::from_toml_str(good).unwrap();
    assert_eq!((t.kind, t.length, t.rotor_speed_rpm, t.tip_mass.products), (ComponentKind::Tower, 80.0, 0.0, [0.0, 1e4, 0.0]));
    for (edit, key, kind) in [
        (("fore_aft_stiffness = 5e10", "fore_aft_stiffness = -5e10"), "section.fore_aft_stiffness", BladeErrorKind::OutOfRange),
        (("fore_aft_stiffness = 5e10", "lag_stiffness = 5e10"), "section.lag_stiffness", BladeErrorKind::UnknownKey),
        (("height = 80.0", "heigth = 80.0"), "tower.heigth", BladeErrorKind::UnknownKey),
        (("height = 80.0", "height = 0.0"), "tower.height", BladeErrorKind::OutOfRange),
        (("[tower]", "rotor_speed_rpm = 10\n[tower]"), "rotor_speed_rpm", BladeErrorKind::UnknownKey),
        (("yaw_inertia = 1e6", "yaw_inertia = -1e6"), "top_mass.yaw_inertia", BladeErrorKind::OutOfRange),
    ] {
        let e = Blade::from_toml_str(&good.replace(edit.0, edit.1)).unwrap_err();
        assert_eq!((e.key.as_str(), e.kind), (key, kind), "{}: {e}", edit.1);
        assert!(!e.to_string().contains("lag_stiffness") || key.contains("lag_stiffness"), "{e}");
    }
}

const ED_MAIN: &str = "tests/data/nrel5mw_ed/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat";

fn ed_tower(path: &Path) -> Result<BladeInput, auxblade::model::blade::BladeError> {
    read_blade(path, &ReadOptions { component: Some(ComponentKind::Tower), ..Default::default() })
}

/// ∫ f over a piecewise-linear table by Simpson's rule per interval (exact
/// for the products of two linear functions the moments are).
fn simpson(x: &[f64], f: impl Fn(usize, f64) -> f64) -> f64 {
    (0..x.len() - 1)
        .map(|i| {
            let (a, b) = (x[i], x[i + 1]);
            (b - a) / 6.0 * (f(i, 0.0) + 4.0 * f(i, 0.5) + f(i, 1.0))
        })
        .sum()
}

#[test]
fn an_elastodyn_tower_carries_its_rotor_nacelle_assembly_and_damping() {
    let input = ed_tower(Path::new(ED_MAIN)).unwrap();
    assert_eq!((input.blade.kind, input.blade.length, input.blade.hub_radius), (ComponentKind::Tower, 87.6, 0.0));
    // The assembly, summed here from the files' numbers: the blade's mass
    // and first moment about the apex from its table (AdjBlMs = 1.04536,
    // r = HubRad + BlFract·(TipRad − HubRad)).
    let bl = std::fs::read_to_string("tests/data/nrel5mw_ed/NRELOffshrBsline5MW_Blade.dat").unwrap();
    let rows: Vec<Vec<f64>> = bl
        .lines()
        .map(|l| l.split_whitespace().filter_map(|t| t.parse::<f64>().ok()).collect::<Vec<_>>())
        .filter(|v| v.len() == 5)
        .collect();
    assert_eq!(rows.len(), 49);
    let (x, m): (Vec<f64>, Vec<f64>) = rows.iter().map(|r| (1.5 + r[0] * 61.5, r[2] * 1.04536)).unzip();
    let lin = |v: &[f64], i: usize, t: f64| v[i] + (v[i + 1] - v[i]) * t;
    let m_b = simpson(&x, |i, t| lin(&m, i, t));
    let s1 = simpson(&x, |i, t| lin(&m, i, t) * lin(&x, i, t));
    let (tilt, beta) = ((-5f64).to_radians(), (-2.5f64).to_radians());
    let apex = [-5.0191 * tilt.cos(), 1.96256 - 5.0191 * tilt.sin()];
    let rotor = [apex[0] + s1 * beta.sin() / m_b * tilt.cos(), apex[1] + s1 * beta.sin() / m_b * tilt.sin()];
    let total = 240000.0 + 56780.0 + 3.0 * m_b;
    let cm = [
        (240000.0 * 1.9 + 56780.0 * apex[0] + 3.0 * m_b * rotor[0]) / total,
        (240000.0 * 1.75 + 56780.0 * apex[1] + 3.0 * m_b * rotor[1]) / total,
    ];
    let t = input.blade.tip_mass;
    assert!((t.mass / total - 1.0).abs() < 1e-12, "{} vs {total}", t.mass);
    assert!((t.cm_offset - cm[0]).abs() < 1e-9 && (t.cm_axial - cm[1]).abs() < 1e-9 && t.cm_flap_offset == 0.0, "{t:?} vs {cm:?}");
    // The published rotor mass (Jonkman et al. 2009, Table 1-1: 110,000 kg)
    // and, from pyBmodes' BModes deck of the same tower, the tilt and yaw
    // inertias of the assembly.
    assert!(((56780.0 + 3.0 * m_b) / 110_000.0 - 1.0).abs() < 5e-3, "rotor {}", 56780.0 + 3.0 * m_b);
    assert!((t.lag_inertia / 2.353e7 - 1.0).abs() < 0.02 && (t.pitch_inertia / 2.542e7 - 1.0).abs() < 0.02, "{t:?}");
    // TwrFADmp and TwrSSDmp (1 %) on the first two modes of each, exactly.
    let set = auxblade::ConstraintSet::from_text("root.aux", input.root_conditions.as_deref().unwrap()).unwrap();
    let sol =
        solve(&model(&input.blade.with_coordinates(Coordinates { lag: 24, flap: 24, torsion: 20, ..input.blade.coordinates })), &set, &[]);
    let osc: Vec<_> = sol.modes.iter().filter(|m| m.eigenvalue[1] > 1e-6).take(4).collect();
    for m in &osc {
        assert!((m.damping_ratio - 0.01).abs() < 1e-6, "{} Hz: ζ = {}", m.frequency_hz, m.damping_ratio);
    }
    // FAST's full-system first tower modes (Jonkman et al. 2009, Table 9-1:
    // 0.3240 Hz fore-aft, 0.3120 side-side, with the rotor's and the
    // drivetrain's flexibility, which this tower has not): within 3 %.
    let (ss, fa) = (osc[0].frequency_hz, osc[1].frequency_hz);
    assert_eq!((osc[0].dominant.family, osc[1].dominant.family), (Family::Flap, Family::Lag));
    assert!((fa / 0.3240 - 1.0).abs() < 0.03 && (ss / 0.3120 - 1.0).abs() < 0.03, "{fa} {ss}");
}

#[test]
fn elastodyn_tower_errors_are_located() {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-edtower-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for f in ["NRELOffshrBsline5MW_Onshore_ElastoDyn.dat", "NRELOffshrBsline5MW_Blade.dat", "NRELOffshrBsline5MW_Tower.dat"] {
        std::fs::copy(Path::new("tests/data/nrel5mw_ed").join(f), d.join(f)).unwrap();
    }
    let main = std::fs::read_to_string(d.join("NRELOffshrBsline5MW_Onshore_ElastoDyn.dat")).unwrap();
    let tower = std::fs::read_to_string(d.join("NRELOffshrBsline5MW_Tower.dat")).unwrap();
    let p = d.join("NRELOffshrBsline5MW_Onshore_ElastoDyn.dat");
    std::fs::write(&p, main.replacen("       87.6   TowerHt", "        0.0   TowerHt", 1)).unwrap();
    let e = ed_tower(&p).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::OutOfRange, "TowerHt", 65), "{e}");
    std::fs::write(&p, &main).unwrap();
    std::fs::write(d.join("NRELOffshrBsline5MW_Tower.dat"), tower.replacen("          1   FAStTunr(1)", "        1.1   FAStTunr(1)", 1))
        .unwrap();
    let e = ed_tower(&p).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::NotModelled, "FAStTunr", 10), "{e}");
    assert!(e.file.as_deref().is_some_and(|f| f.ends_with("NRELOffshrBsline5MW_Tower.dat")), "{e:?}");
    // The blade is still the default.
    assert_eq!(read_blade(&p, &ReadOptions::default()).unwrap().blade.kind, ComponentKind::Blade);
}

#[test]
fn the_iea15_monopile_matches_converged_pybmodes() {
    // The pile's real EA steps up by 1e7 to the tower's placeholder (1e6
    // EI) and along the wall; the axial field couples with fore-aft
    // bending through the top body's 4.35 m lever (BModes' reading of
    // cm_axial); the axial series is in the compliance coordinate
    // (model::axial_flex: the smooth sines gave 8e-4 at 30 on the third
    // fore-aft mode, 2.5e-4 at 90).
    let input = read("tests/data/towers/05_iea15_monopile_tower.bmi", true);
    assert!(input.notes.iter().any(|n| n.to_string().contains("a step in the properties")), "{:?}", input.notes);
    // With the bending and torsion series weighted by the flexibility
    // (model::bending_flex), which carries the wall's steps in EI, all
    // eight are within 8.3e-7 at 15 and at 30 per series (the smooth series
    // left 5e-4 on the eighth at 15, 1.2e-4 at 60).
    for n in [15, 30] {
        let got = modes(&input, n, 8);
        for (i, ((g, _), w)) in got.iter().zip(PYB_IEA15_MONOPILE).enumerate() {
            assert!((g - w).abs() < 2e-6 * w, "{n} per series, mode {}: {g} against {w}", i + 1);
        }
    }
    // A platform under a clamped base (hub_conn 1) would do nothing: it is
    // refused at hub_conn, not silently dropped.
    let bmi = std::fs::read_to_string("tests/data/towers/05_iea15_monopile_tower.bmi").unwrap();
    let p = scratch_deck("float", "05_iea15_monopile_tower_sec_props.dat");
    std::fs::write(&p, bmi.replacen("0.0        mass_pform", "7.466e6    mass_pform", 1)).unwrap();
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::OutOfRange, "hub_conn", 13), "{e}");
    // A count of soil stations over the deck's placeholder rows of zeros
    // is refused at the stations, which do not increase.
    std::fs::write(&p, bmi.replacen("0           n_secs_k_distr", "2           n_secs_k_distr", 1)).unwrap();
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str()), (BladeErrorKind::Stations, "z_distr_k"), "{e}");
}

/// See [`PYB_NREL5MW_LAND`] (here twelve modes, `PYB_MODES=12`):
/// `07_nrel5mw_oc3hywind_spar_tower.bmi`, the NREL 5MW tower on the OC3
/// Hywind spar (Jonkman 2010's platform, hydrodynamic and mooring
/// matrices; `hub_conn = 2`, free-free), with its real EA and GJ: surge,
/// sway, heave, roll, pitch, yaw, then the tower. pyBmodes reads a `hub_conn
/// = 2` tower's tip mass as labelled, as auxblade does by default. R from k
/// = 8, 16 differs from R by ≤ 2.8e-6 (surge and sway) and ≤ 3e-8 else.
const PYB_OC3_HYWIND: [f64; 12] =
    [0.008119059, 0.008119069, 0.03243356, 0.03936147, 0.03937708, 0.1205100, 0.4825941, 0.4918394, 1.569287, 2.052179, 2.553761, 6.002474];

#[test]
fn the_oc3_hywind_spar_matches_converged_pybmodes() {
    let input = read("tests/data/towers/07_nrel5mw_oc3hywind_spar_tower.bmi", false);
    let aux = input.root_conditions.as_deref().unwrap();
    // The platform is loads at the base, written out: heave on u, and the
    // rigid arm's surge–pitch term on v (−M_b(v, v′) = m d + …).
    assert!(aux.contains("load on u = ") && aux.contains("load on v' = ") && aux.contains("load on phi = "), "{aux}");
    assert!(input.notes.iter().any(|n| matches!(n, ReadNote::Platform { heave: true, .. })), "{:?}", input.notes);
    // The tower is radius + draft = 87.6 − 10 m long.
    assert!((input.blade.length - 77.6).abs() < 1e-12);
    for k in [10, 20] {
        let got = modes(&input, k, 12);
        let err = worst(&got, &PYB_OC3_HYWIND);
        assert!(err < 2e-5, "{k} per series: worst relative difference {err:.2e}: {got:?}");
        // Heave is the axial family, yaw torsion; then the tower's pair.
        let fam: Vec<Family> = got.iter().map(|g| g.1).collect();
        assert_eq!((fam[2], fam[5]), (Family::Axial, Family::Torsion), "{got:?}");
        assert!(matches!(fam[6], Family::Lag | Family::Flap) && matches!(fam[7], Family::Lag | Family::Flap), "{got:?}");
    }
}

/// See [`PYB_OC3_HYWIND`]: the semisubmersibles pyBmodes ships,
/// `08_nrel5mw_oc4semi_tower.bmi` (the OC4 DeepCwind semi, its centre of
/// mass 2e-6 m off the axis in pyBmodes' `cm_pform x y` form) and
/// `09_iea15_umainesemi_tower.bmi` (the IEA-15 on the VolturnUS-S). Here R
/// is from k = 8, 16: pyBmodes' own round-off on the finer meshes moves
/// the rigid-body modes by up to 2.3e-4 (R from 16, 32 against it), while
/// at k = 8 they agree with auxblade to 2e-6.
const PYB_OC4_SEMI: [f64; 12] =
    [0.008841805, 0.00884208, 0.01245802, 0.03901563, 0.03903942, 0.05785025, 0.429014, 0.4354044, 1.459058, 2.012196, 2.50965, 5.922988];
/// See [`PYB_OC4_SEMI`].
const PYB_IEA15_VOLTURNUS: [f64; 12] = [
    0.007400943,
    0.007401036,
    0.01138612,
    0.03596568,
    0.03598272,
    0.04924254,
    0.5272249,
    0.5315139,
    1.992426,
    2.138143,
    2.414804,
    4.378983,
];

#[test]
fn the_semisubmersibles_match_converged_pybmodes() {
    for (path, want) in [
        ("tests/data/towers/08_nrel5mw_oc4semi_tower.bmi", PYB_OC4_SEMI),
        ("tests/data/towers/09_iea15_umainesemi_tower.bmi", PYB_IEA15_VOLTURNUS),
    ] {
        let input = read(path, false);
        let got = modes(&input, 20, 12);
        let err = worst(&got, &want);
        assert!(err < 1e-4, "{path}: worst relative difference {err:.2e}: {got:?}");
    }
}

/// See [`PYB_NREL5MW_LAND`] (ten modes, `PYB_MODES=10`; element
/// boundaries also at the soil's stations):
/// `02_nrel5mw_oc3monopile_soil_tower.bmi`, an auxblade test deck: pyBmodes'
/// OC3 monopile tower with `hub_conn = 3` (axial and torsion locked, the
/// base free to translate and rock), held by distributed soil springs
/// `distr_k` = 6e7, 3e7, 1.5e7, 0 N/m² at 0, 5, 10, 15 m, and steel-tube
/// rotary inertias in place of the deck's placeholders. R from k = 8, 16
/// differs by ≤ 3.9e-6.
const PYB_OC3_MONOPILE_SOIL: [f64; 10] =
    [0.1381227, 0.1385641, 1.156183, 1.275275, 2.733435, 3.188242, 4.715317, 6.084752, 6.276219, 9.501829];

#[test]
fn a_monopile_on_soil_springs_matches_converged_pybmodes() {
    let input = read("tests/data/towers/02_nrel5mw_oc3monopile_soil_tower.bmi", false);
    let aux = input.root_conditions.as_deref().unwrap();
    // The soil is a distributed load on v and w, a table of x, and hub_conn
    // 3 locks u and phi at the base.
    assert!(
        aux.contains("along span:\n  load on v = -table(x, 0.0, 60000000.0, 5.0, 30000000.0, 10.0, 15000000.0, 15.0, 0.0)*v\n"),
        "{aux}"
    );
    assert!(aux.contains("  u = 0\n") && aux.contains("  phi = 0\n"), "{aux}");
    let got = modes(&input, 20, 10);
    let err = worst(&got, &PYB_OC3_MONOPILE_SOIL);
    assert!(err < 1e-4, "worst relative difference {err:.2e}: {got:?}");
    // A bad soil table is refused on its line.
    let bmi = std::fs::read_to_string("tests/data/towers/02_nrel5mw_oc3monopile_soil_tower.bmi").unwrap();
    let p = scratch_deck("soil", "02_nrel5mw_oc3monopile_soil_tower_sec_props.dat");
    for (from, to, key, kind) in [
        ("0.  5.  10.  15.    : z_distr_k", "0.  5.  5.  15.    : z_distr_k", "z_distr_k", BladeErrorKind::Stations),
        ("6.e7  3.e7  1.5e7  0.    : distr_k", "6.e7  -3.e7  1.5e7  0.    : distr_k", "distr_k", BladeErrorKind::OutOfRange),
        ("0.  5.  10.  15.    : z_distr_k", "0.  5.  10.  150.    : z_distr_k", "z_distr_k", BladeErrorKind::Stations),
        ("4           n_secs_k_distr", "1           n_secs_k_distr", "n_secs_k_distr", BladeErrorKind::OutOfRange),
    ] {
        assert!(bmi.contains(from), "{from}");
        std::fs::write(&p, bmi.replacen(from, to, 1)).unwrap();
        let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
        assert_eq!((e.kind, e.key.as_str()), (kind, key), "{to}: {e}");
        assert!(e.line > 80, "{to}: located on its line, {e}");
    }
}

#[test]
fn a_damped_towers_undamped_high_modes_are_not_called_unstable() {
    // The IEA-15 monopile ElastoDyn tower: TwrFADmp/TwrSSDmp damp its first
    // two modes per direction; the rest are undamped, their Re s rounding
    // (+7.8e-6 at 2630 rad/s beside roots of 1.7e4 rad/s) — not a flutter.
    let input = ed_tower(Path::new("tests/data/iea15_windio/IEA-15-240-RWT-Monopile_ElastoDyn.dat")).unwrap();
    let set = auxblade::ConstraintSet::from_text("root.aux", input.root_conditions.as_deref().unwrap()).unwrap();
    let sol = solve(&model(&input.blade), &set, &[]);
    assert!(sol.modes.iter().all(|m| m.stable), "{:?}", sol.modes.iter().filter(|m| !m.stable).map(|m| m.eigenvalue).collect::<Vec<_>>());
    assert!(!sol.warnings.iter().any(|w| matches!(w, auxblade::modal::SolveWarning::Unstable { .. })), "{:?}", sol.warnings);
    // Its damped modes keep their ratio.
    assert!((sol.modes[0].damping_ratio - 0.01).abs() < 1e-6, "{}", sol.modes[0].damping_ratio);
}
