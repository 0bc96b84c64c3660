//! Point masses on a rotating blade: `mass M on w` (and
//! on v) carries its centrifugal tension inboard and, in the plane of
//! rotation, its softening. References: Bir (2010), Table 5 (uniform
//! cantilever with a tip mass, nondimensional), and the in-project FE model
//! with a tip mass (`FeOptions::tip_mass`), which shares no code with the
//! modal path.

use crate::common::*;
use auxblade::modal::{Family, Kind};
use auxblade::model::blade::{Coordinates, SectionProps, Sections};
use auxblade::{Blade, ConstraintSet};
use auxblade_reference::fe::{fe_modes_with, Family as FeFamily, FeOptions, FeRoot};

/// The nondimensional uniform beam: L = 1, EI = 1, m = 1, so ω and
/// λ = Ω √(m L⁴ / EI) are in units of √(EI / m L⁴).
pub(crate) fn unit_blade(lambda: f64, per_series: usize) -> Blade {
    let mut b = Blade::paper_sample().with_coordinates(Coordinates::uniform(per_series));
    b.length = 1.0;
    b.hub_radius = 0.0;
    b.sections = Sections::Uniform(SectionProps {
        flap_stiffness: 1.0,
        lag_stiffness: 3.0,
        torsion_stiffness: 1.0,
        mass: 1.0,
        chordwise_inertia: 1e-3,
        flapwise_inertia: 1e-4,
        ..SectionProps::default()
    });
    b.with_rpm(lambda * 30.0 / std::f64::consts::PI)
}

fn tip_mass_set() -> ConstraintSet {
    ConstraintSet::from_text("tip.aux", "param mt = 1\nat x = 0:\n  v' = 0; w' = 0; phi = 0\nat x = L:\n  mass mt on v; mass mt on w\n")
        .unwrap()
}

fn family_freqs(blade: &Blade, mu: f64, family: Family, count: usize) -> Vec<f64> {
    let m = model(blade);
    let sol = solve(&m, &tip_mass_set(), &[("mt", mu)]);
    sol.modes.iter().filter(|md| md.kind == Kind::Blade && md.dominant == family).take(count).map(|md| md.frequency_rad_s).collect()
}

#[test]
fn tip_mass_flap_frequencies_match_bir_2010_table_5() {
    // Bir (2010), Table 5, tip-mass ratio M/(mL) = 1: λ = 0 and λ = 12, first
    // two flap frequencies, printed to 4 digits. Before the centrifugal terms
    // auxblade gave 5.84 and 26.5 at λ = 12 (53 % low) without a warning.
    for (lambda, want) in [(0.0, [1.557, 16.25]), (12.0, [12.48, 50.86])] {
        let got = family_freqs(&unit_blade(lambda, 14), 1.0, Family::Flap, 2);
        for (g, w) in got.iter().zip(want) {
            eprintln!("lambda {lambda}: flap {g:.5} vs Bir {w}");
            assert_printed(&format!("λ = {lambda} flap"), *g, w, 4, 1.0);
        }
    }
}

#[test]
fn point_masses_match_the_fe_reference_with_a_tip_mass() {
    for (lambda, mu) in [(6.0, 0.5), (12.0, 1.0), (30.0, 0.2)] {
        let blade = unit_blade(lambda, 16);
        let fe = fe_modes_with(&blade, &FeRoot::clamped(), &FeOptions { tip_mass: mu, ..FeOptions::new(200) }).unwrap();
        for (family, fe_family) in [(Family::Flap, FeFamily::Flap), (Family::Lag, FeFamily::Lag)] {
            let ours = family_freqs(&blade, mu, family, 3);
            let theirs: Vec<f64> = fe.family_modes(fe_family).iter().take(3).map(|m| m.omega).collect();
            for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
                let e = (a - b).abs() / b;
                eprintln!("λ = {lambda}, μ = {mu}, {family:?} {}: {a:.6} vs FE {b:.6} ({e:.1e})", k + 1);
                assert!(e < 1e-3, "λ = {lambda}, μ = {mu}, {family:?} mode {}: {a} vs FE {b}", k + 1);
            }
        }
    }
}

#[test]
fn the_fe_tip_mass_matches_bir_2010_table_5() {
    // The reference checked on its own against the published table.
    for (lambda, want) in [(0.0, [1.557, 16.25]), (12.0, [12.48, 50.86])] {
        let fe = fe_modes_with(&unit_blade(lambda, 5), &FeRoot::clamped(), &FeOptions { tip_mass: 1.0, ..FeOptions::new(200) }).unwrap();
        for (m, w) in fe.family_modes(FeFamily::Flap).iter().zip(want) {
            assert_printed(&format!("FE λ = {lambda} flap"), m.omega, w, 4, 1.0);
        }
    }
}

#[test]
fn a_sweep_over_the_mass_and_the_rotor_speed_equals_single_solves() {
    // The centrifugal terms go through the one row path (ConditionRows and
    // add_condition), cached by the sweep: refilled per point, they must
    // give the single solves' numbers.
    use auxblade::sweep::{parse_vary, Axis, Grid, RunOptions, Sweep, Target};
    let blade = unit_blade(0.0, 10);
    let m = model(&blade);
    let set = tip_mass_set();
    let axis = |arg: &str| {
        let (name, spec) = parse_vary(arg).unwrap();
        let target = if name == "rotor_speed_rpm" { Target::RotorSpeedRpm } else { Target::Param(set.param_index(&name).unwrap()) };
        Axis { name, target, values: spec.values(), spec, unit: Default::default() }
    };
    let grid = Grid { axes: vec![axis("mt=list:0,0.5,2"), axis("rotor_speed_rpm=list:0,57.3,114.6")] };
    let sw = Sweep::new(&m, &set, set.bind(&[]).unwrap(), grid, auxblade::modal::Options::default()).unwrap();
    let mut points = Vec::new();
    sw.run(
        RunOptions { threads: 1, track: false, count: None, progress: None },
        |_, _| {},
        |r, _| {
            points.push(r.clone());
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(points.len(), 9);
    for r in &points {
        let (mt, rpm) = (r.values[0], r.values[1]);
        let single = solve(&model(&blade.with_rpm(rpm)), &set, &[("mt", mt)]);
        for (a, b) in r.modes.iter().zip(&single.modes) {
            assert!(
                (a.frequency_rad_s - b.frequency_rad_s).abs() <= 1e-10 * b.frequency_rad_s.max(1.0),
                "mt = {mt}, {rpm} rpm: {} vs {}",
                a.frequency_rad_s,
                b.frequency_rad_s
            );
        }
    }
}

/// A blade with a `[tip_mass]` of `mass` kg.
fn with_tip(blade: &Blade, mass: f64) -> Blade {
    Blade { tip_mass: auxblade::model::blade::TipMass { mass, ..Default::default() }, ..blade.clone() }
}

#[test]
fn a_blade_file_tip_mass_is_the_point_mass_of_the_conditions_and_matches_fe() {
    let blade = unit_blade(12.0, 12);
    let cantilever = ConstraintSet::from_text("c.aux", "at x = 0:\n  v' = 0; w' = 0; phi = 0\n").unwrap();
    let by_file = with_tip(&blade, 1.0);
    let a = solve(&model(&by_file), &cantilever, &[]);
    let b = solve(&model(&blade), &tip_mass_set(), &[("mt", 1.0)]);
    for (x, y) in a.modes.iter().zip(&b.modes).take(8) {
        assert!(
            (x.frequency_rad_s - y.frequency_rad_s).abs() <= 1e-9 * y.frequency_rad_s,
            "{} vs {}",
            x.frequency_rad_s,
            y.frequency_rad_s
        );
    }
    // The FE model reads the blade's tip mass too.
    let fe = fe_modes_with(&by_file, &FeRoot::clamped(), &FeOptions::new(200)).unwrap();
    for (family, fe_family) in [(Family::Flap, FeFamily::Flap), (Family::Lag, FeFamily::Lag)] {
        let ours: Vec<f64> = a.modes.iter().filter(|m| m.dominant == family).take(2).map(|m| m.frequency_rad_s).collect();
        let theirs: Vec<f64> = fe.family_modes(fe_family).iter().take(2).map(|m| m.omega).collect();
        for (x, y) in ours.iter().zip(&theirs) {
            assert!((x - y).abs() <= 3e-4 * y, "{family:?}: {x} vs FE {y}");
        }
    }
}

#[test]
fn blade_file_tip_mass_parses_and_refuses_what_it_does_not_model() {
    let base = std::fs::read_to_string("examples/blades/paper.toml").unwrap();
    let b = Blade::from_toml_str(&format!("{base}\n[tip_mass]\nmass = 12.5\n")).unwrap();
    assert_eq!(b.tip_mass.mass, 12.5);
    // The body's offsets and inertias are modelled (tests/it/tip_body.rs).
    let b = Blade::from_toml_str(&format!(
        "{base}\n[tip_mass]\nmass = 12.5\ncm_offset = 0.1\ncm_flap_offset = -0.02\ncm_axial = 0.3\npitch_inertia = 0.5\nflap_inertia = 2\nlag_inertia = 3\n"
    ))
    .unwrap();
    let t = b.tip_mass;
    assert_eq!(
        [t.cm_offset, t.cm_flap_offset, t.cm_axial, t.pitch_inertia, t.flap_inertia, t.lag_inertia],
        [0.1, -0.02, 0.3, 0.5, 2.0, 3.0]
    );
    // Products of inertia are not: refused, named, with the value.
    for key in ["ixy", "izx", "iyz"] {
        let e = Blade::from_toml_str(&format!("{base}\n[tip_mass]\nmass = 12.5\n{key} = 0.05\n")).unwrap_err();
        let text = e.to_string();
        assert!(text.contains(&format!("tip_mass.{key}")) && text.contains("0.05"), "{text}");
        assert_eq!(e.kind, auxblade::model::blade::BladeErrorKind::NotModelled);
    }
    let e = Blade::from_toml_str(&format!("{base}\n[tip_mass]\nmass = 1\nflap_inertia = -2\n")).unwrap_err();
    assert!(e.to_string().contains("tip_mass.flap_inertia") && e.to_string().contains("negative"), "{e}");
    // A precone with a body that is more than a point is refused.
    let e = Blade::from_toml_str(&format!("precone_deg = 2.5\n{base}\n[tip_mass]\nmass = 1\ncm_axial = 0.2\n")).unwrap_err();
    assert!(e.to_string().contains("tip body"), "{e}");
}
