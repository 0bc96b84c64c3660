//! Structural damping as ElastoDyn applies it (`src/model/damping.rs`):
//! modal damping of the blade's own cantilever modes. On the cantilever at
//! rest the damped modes decouple exactly, so each damped mode's ratio is
//! the one given and its frequency √(1 − ζ²) times the undamped one; every
//! other mode stays undamped.

use crate::common::*;
use auxblade::modal::{Family, Kind, Mode};
use auxblade::model::blade::{Coordinates, StructuralDamping};
use auxblade::model::io::{read_blade, ReadOptions};
use auxblade::Blade;
use std::path::Path;

const CLAMPED: &str = "at x = 0:\n  v' = 0; w' = 0; phi = 0\n";

fn modes(blade: &Blade) -> Vec<Mode> {
    let set = auxblade::ConstraintSet::from_text("root.aux", CLAMPED).unwrap();
    solve(&model(blade), &set, &[]).modes.into_iter().filter(|m| m.kind == Kind::Blade && m.eigenvalue[1] > 0.0).collect()
}

fn nth(ms: &[Mode], family: Family, n: usize) -> &Mode {
    ms.iter().filter(|m| m.dominant == family).nth(n - 1).unwrap()
}

#[test]
fn a_damped_cantilever_has_exactly_the_given_ratios() {
    let plain = Blade::paper_sample().with_rpm(0.0).with_coordinates(Coordinates::uniform(12));
    let damped = Blade { structural_damping: StructuralDamping { flap: vec![0.02, 0.01], edge: vec![0.03] }, ..plain.clone() };
    let (u, d) = (modes(&plain), modes(&damped));
    for (family, n, zeta) in
        [(Family::Flap, 1, 0.02), (Family::Flap, 2, 0.01), (Family::Lag, 1, 0.03), (Family::Flap, 3, 0.0), (Family::Lag, 2, 0.0)]
    {
        let (a, b) = (nth(&u, family, n), nth(&d, family, n));
        assert!((b.damping_ratio - zeta).abs() <= 1e-6 * zeta.max(1e-3), "{family:?} {n}: ζ = {:e}", b.damping_ratio);
        // |s| is the undamped frequency; Im s is √(1 − ζ²) of it.
        let s = b.eigenvalue[0].hypot(b.eigenvalue[1]);
        assert_rel(&format!("{family:?} {n} |s|"), &[s], &[a.frequency_rad_s], 1e-9);
        assert_rel(&format!("{family:?} {n} Im s"), &[b.eigenvalue[1]], &[a.frequency_rad_s * (1.0 - zeta * zeta).sqrt()], 1e-9);
    }
    // The torsion modes are not damped.
    assert!(d.iter().filter(|m| m.dominant == Family::Torsion).all(|m| m.damping_ratio.abs() < 1e-12));
}

#[test]
fn the_nrel5mw_elastodyn_blade_has_its_damping() {
    // Read without --ignore: BldFlDmp(1), BldFlDmp(2), BldEdDmp(1) =
    // 0.477465 % on flap 1, flap 2 and edge 1 of the clamped blade at rest.
    // The deck's made-up torsion runs to 1e7 rad/s, 2e6 times its first
    // flap mode: the damped solve reads each uncoupled block's roots
    // against that block's own scale.
    let ed = read_blade(Path::new("tests/data/nrel5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"), &ReadOptions::default()).unwrap();
    let b = ed.blade.with_rpm(0.0);
    let ms = modes(&b);
    let z = 0.00477465;
    for (family, n) in [(Family::Flap, 1), (Family::Lag, 1), (Family::Flap, 2)] {
        let m = nth(&ms, family, n);
        assert!((m.damping_ratio / z - 1.0).abs() < 1e-6, "{family:?} {n}: ζ = {:e}", m.damping_ratio);
    }
    for (family, n) in [(Family::Lag, 2), (Family::Flap, 3)] {
        assert!(nth(&ms, family, n).damping_ratio.abs() < 1e-9, "{family:?} {n}");
    }
    // Flap 1 is where the undamped blade has it.
    let undamped = Blade { structural_damping: StructuralDamping::default(), ..b.clone() };
    let f = nth(&modes(&undamped), Family::Flap, 1).frequency_rad_s;
    let m = nth(&ms, Family::Flap, 1);
    assert_rel("flap 1 |s|", &[m.eigenvalue[0].hypot(m.eigenvalue[1])], &[f], 1e-8);
}

#[test]
fn a_damped_tower_under_its_top_body_has_exactly_the_given_ratios() {
    // A tower's `[structural_damping]` names its families: fore_aft damps
    // v, side_side w; with the top body (mass, offset, inertia) in the
    // modes. Clamped at rest the damped modes decouple exactly.
    let text = "[tower]\nheight = 80.0\n[section]\nfore_aft_stiffness = 5e10\nside_side_stiffness = 4e10\ntorsion_stiffness = 1e11\nmass = 5000\nfore_aft_inertia = 1e3\nside_side_inertia = 1e3\n[top_mass]\nmass = 4e5\nfore_aft_inertia = 1e8\nside_side_inertia = 2e8\ncm_axial = 2.0\n[coordinates]\nfore_aft = 16\nside_side = 16\ntorsion = 6\n";
    let plain = Blade::from_toml_str(text).unwrap();
    let damped = Blade::from_toml_str(&format!("{text}[structural_damping]\nfore_aft = [0.01, 0.005]\nside_side = [0.02]\n")).unwrap();
    assert_eq!(damped.structural_damping, StructuralDamping { flap: vec![0.02], edge: vec![0.01, 0.005] });
    let (u, d) = (modes(&plain), modes(&damped));
    for (family, n, zeta) in [(Family::Lag, 1, 0.01), (Family::Lag, 2, 0.005), (Family::Flap, 1, 0.02), (Family::Flap, 2, 0.0)] {
        let (a, b) = (nth(&u, family, n), nth(&d, family, n));
        assert!((b.damping_ratio - zeta).abs() <= 1e-6 * zeta.max(1e-3), "{} {n}: ζ = {:e}", b.dominant.name(), b.damping_ratio);
        let s = b.eigenvalue[0].hypot(b.eigenvalue[1]);
        assert_rel(&format!("{} {n} |s|", b.dominant.name()), &[s], &[a.frequency_rad_s], 1e-9);
    }
}
