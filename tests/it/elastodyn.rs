//! ElastoDyn's blade mode shapes (`front::elastodyn`): the fit of an exact
//! cantilever mode, the frequency its polynomial implies, and the NREL 5MW
//! blade against pyBmodes' own fit.

use crate::common::*;
use auxblade::front::{ElastoDynRequest, Notice};
use auxblade::model::blade::{Coordinates, Sections};
use auxblade::model::io::{read_blade, ReadOptions};
use auxblade::{Blade, Study};
use std::path::Path;

fn study(blade: Blade, root: &str) -> Study {
    let set = auxblade::ConstraintSet::from_text("root.aux", root).unwrap();
    Study::new(blade, set, &[], Default::default()).unwrap()
}

/// The clamped–free uniform beam's mode n (from 1) at ξ = x/L over its tip
/// value, in closed form: cosh − cos − σ (sinh − sin), σ = (cosh z + cos z)/(sinh z + sin z).
fn cantilever(n: usize, xi: f64) -> f64 {
    let z: f64 = [1.875104068711961, 4.694091132974175][n - 1];
    let s = (z.cosh() + z.cos()) / (z.sinh() + z.sin());
    let f = |t: f64| (z * t).cosh() - (z * t).cos() - s * ((z * t).sinh() - (z * t).sin());
    f(xi) / f(1.0)
}

fn poly(c: &[f64; 5], x: f64) -> f64 {
    c.iter().enumerate().map(|(k, ci)| ci * x.powi(k as i32 + 2)).sum()
}

#[test]
fn an_exact_cantilever_mode_is_fitted_and_implies_its_frequency() {
    // The paper's uniform blade at rest: the shapes are the uniform beam's,
    // whose frequencies are (z/L)² √(EI/m).
    let b = Blade::paper_sample().with_rpm(0.0).with_coordinates(Coordinates::uniform(20));
    let Sections::Uniform(p) = b.sections else { unreachable!() };
    let exact_hz = |z: f64, ei: f64| (z / b.length).powi(2) * (ei / p.mass).sqrt() / (2.0 * std::f64::consts::PI);
    let r = ElastoDynRequest::default().run(study(b.clone(), "at x = 0:\n  v' = 0; w' = 0; phi = 0\n")).unwrap();
    assert!(matches!(r.notices[0], Notice::ElastoDynRecipe { rpm: 0.0, .. }), "{:?}", r.notices);
    let names: Vec<_> = r.shapes.iter().map(|s| (s.name, s.family.name(), s.mode)).collect();
    assert_eq!(names, [("BldFl1Sh", "flap", 1), ("BldFl2Sh", "flap", 3), ("BldEdgSh", "lag", 2)]);
    for (s, n, ei) in [(&r.shapes[0], 1, p.flap_stiffness), (&r.shapes[1], 2, p.flap_stiffness), (&r.shapes[2], 1, p.lag_stiffness)] {
        let c = s.fit.coefficients;
        assert!((c.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{}: Σc = {}", s.name, c.iter().sum::<f64>());
        let worst = (0..=200).map(|i| i as f64 / 200.0).map(|x| (poly(&c, x) - cantilever(n, x)).abs()).fold(0.0, f64::max);
        let z = [1.875104068711961, 4.694091132974175][n - 1];
        let want = exact_hz(z, ei);
        assert_rel(&format!("{} mode frequency", s.name), &[s.frequency_hz], &[want], 1e-6);
        eprintln!(
            "{}: shape within {worst:.1e} of the exact mode, rms {:.1e}, implies {:.6} Hz for {want:.6}",
            s.name, s.fit.rms, s.implied_hz
        );
        if n == 1 {
            // The first modes: the polynomial is the mode to 1e-5 of its
            // tip value and implies its frequency to 1e-5 (the issue asks
            // 1e-3).
            assert!(worst < 1e-5, "{}: {worst:.1e}", s.name);
            assert_rel(&format!("{} implied", s.name), &[s.implied_hz], &[want], 1e-5);
        } else {
            // A sextic holds the second mode to 6e-4; Rayleigh's quotient
            // is an upper bound, here 3.7e-5 above.
            assert!(worst < 1e-3, "{}: {worst:.1e}", s.name);
            assert!(s.implied_hz > want && s.implied_hz < (1.0 + 1e-4) * want, "{}: {} vs {want}", s.name, s.implied_hz);
        }
    }
}

/// pyBmodes 1.19.1 (numpy 2.4.6, OPENBLAS_NUM_THREADS=1) run on
/// 2026-12-24 by `tests/data/nrel5mw/pybmodes_elastodyn.py`: its
/// `compute_blade_params` on the NREL 5MW BModes deck with the twist and
/// precone taken out (Jonkman's recipe), elements on every station and
/// each interval split in 4, at the deck's 12.1 rpm. c₂…c₆.
const PYBMODES_FITS: [(&str, [f64; 5]); 3] = [
    ("BldFl1Sh", [-0.03495519417123245, 2.6014180093276926, -5.864291679993254, 7.784552163645483, -3.4867232988086885]),
    ("BldFl2Sh", [-1.698722455265551, 10.422912500123998, -40.20586601895556, 56.374347155215894, -23.89267118111878]),
    ("BldEdgSh", [0.31985078184464766, 2.955194774411705, -4.72903850590403, 3.6059899270541442, -1.151996977406467]),
];

#[test]
fn the_nrel5mw_blade_shapes_match_pybmodes_fit() {
    // pyBmodes fits its FE shapes at its nodes, this fit the modes over the
    // span: the coefficients differ (the fit's condition number is 1.7e3),
    // the shapes agree to 2e-3 of the tip value (the bound: 2e-2).
    let input = read_blade(Path::new("tests/data/nrel5mw/01_nrel5mw_land_blade.bmi"), &ReadOptions::default()).unwrap();
    let r = ElastoDynRequest::default().run(study(input.blade, input.root_conditions.as_deref().unwrap())).unwrap();
    assert!(r.notices.iter().any(|n| matches!(n, Notice::ElastoDynRecipe { .. })));
    assert!(
        !r.notices.iter().any(|n| matches!(n, Notice::ElastoDynOffsets { .. } | Notice::ElastoDynTwistCoupling { .. })),
        "{:?}",
        r.notices
    );
    for ((name, want), s) in PYBMODES_FITS.iter().zip(&r.shapes) {
        assert_eq!(*name, s.name);
        let worst = (0..=200).map(|i| i as f64 / 200.0).map(|x| (poly(&s.fit.coefficients, x) - poly(want, x)).abs()).fold(0.0, f64::max);
        eprintln!("{name}: within {worst:.1e} of pyBmodes' fit; rms {:.1e}, cond {:.1e}", s.fit.rms, s.fit.condition);
        assert!(worst < 3e-3, "{name}: {worst:.1e}");
        assert!((s.fit.coefficients.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn offsets_are_dropped_with_a_warning() {
    // The cg and tension-centre offsets of tests/data/offsets: ElastoDyn's
    // blade has none, so the shapes are fitted without them, and said so.
    let input = read_blade(Path::new("tests/data/offsets/offsets_cg.bmi"), &ReadOptions::default()).unwrap();
    let root = input.root_conditions.clone().unwrap();
    let r = ElastoDynRequest::default().run(study(input.blade.clone(), &root)).unwrap();
    assert!(r.notices.iter().any(|n| matches!(n, Notice::ElastoDynOffsets { dropped } if dropped.cg_offset == 0.2)), "{:?}", r.notices);
    // The shapes are those of the blade without twist and offsets.
    let (plain, _) = auxblade::elastodyn::recipe(&input.blade);
    let direct = ElastoDynRequest::default().run(study(plain, &root)).unwrap();
    for (a, b) in r.shapes.iter().zip(&direct.shapes) {
        assert_eq!(a.fit.coefficients, b.fit.coefficients);
    }
}

/// The uniform tower of `tower::uniform_tower_with_a_top_mass_is_exact`'s
/// kind with a top body of mass μ m L, μ = 1, and rotary inertia J.
fn uniform_tower(j: f64) -> Blade {
    let text = format!(
        "[tower]\nheight = 80.0\n[section]\nfore_aft_stiffness = 5e10\nside_side_stiffness = 4e10\ntorsion_stiffness = 1e11\nmass = 5000\nfore_aft_inertia = 1e3\nside_side_inertia = 1e3\n[top_mass]\nmass = 4e5\nfore_aft_inertia = {j}\nside_side_inertia = {j}\ncm_axial = 2.0\n[coordinates]\nfore_aft = 30\nside_side = 30\ntorsion = 10\n"
    );
    Blade::from_toml_str(&text).unwrap()
}

#[test]
fn a_towers_four_shapes_are_its_fore_aft_and_side_side_modes_and_imply_their_frequencies() {
    // A uniform tower under a heavy top body with rotary inertia and an
    // axial offset: the first modes' polynomials imply their frequencies
    // by Rayleigh's quotient with the body's kinetic energy, to 1e-3 (an
    // upper bound); the second modes' to 2e-2.
    let r = ElastoDynRequest::default().run(study(uniform_tower(1e9), "at x = 0:\n  v' = 0; w' = 0; phi = 0\n")).unwrap();
    assert!(matches!(r.notices[0], Notice::ElastoDynRecipe { tower: true, .. }), "{:?}", r.notices);
    let names: Vec<_> = r.shapes.iter().map(|s| (s.name, s.family_name)).collect();
    assert_eq!(names, [("TwFAM1Sh", "fore-aft"), ("TwFAM2Sh", "fore-aft"), ("TwSSM1Sh", "side-side"), ("TwSSM2Sh", "side-side")]);
    for s in &r.shapes {
        assert!((s.fit.coefficients.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{}", s.name);
        assert!(
            s.implied_hz >= s.frequency_hz * (1.0 - 1e-9),
            "{}: Rayleigh is an upper bound: {} < {}",
            s.name,
            s.implied_hz,
            s.frequency_hz
        );
        let tol = if s.name.contains("M1") { 1e-3 } else { 2e-2 };
        assert!(s.implied_hz < s.frequency_hz * (1.0 + tol), "{}: implied {} for {}", s.name, s.implied_hz, s.frequency_hz);
    }
    // The body's inertia (1e9 kg m², 1/2.6 of M L²) lowers the first
    // fore-aft mode by more than 1 %: the quotient above carries it.
    let bare = ElastoDynRequest::default().run(study(uniform_tower(0.0), "at x = 0:\n  v' = 0; w' = 0; phi = 0\n")).unwrap();
    assert!(bare.shapes[0].frequency_hz > 1.01 * r.shapes[0].frequency_hz, "{} {}", bare.shapes[0].frequency_hz, r.shapes[0].frequency_hz);
}

/// OpenFAST's stock NREL 5MW onshore tower file (old-NWTC/FAST 0badc8d,
/// tests/data/nrel5mw_stock/): TwFAM2Sh(2) = −70.5319 …
const STOCK_TOWER: &str = "tests/data/nrel5mw_stock/NRELOffshrBsline5MW_Onshore_ElastoDyn_Tower.dat";

/// pyBmodes 1.19.1's validator (`pybmodes validate`) on the NREL 5MW
/// onshore deck with the stock tower file, and its tower model converged
/// (`tests/data/nrel5mw_stock/pybmodes_validate.py`, run on 2026-12-24).
/// The validator prints (as its `reference_decks/nrel5mw_land/
/// before_patch.txt` does) the RMS of TwFAM1Sh, TwFAM2Sh, TwSSM1Sh,
/// TwSSM2Sh over its FE nodes, the 11 HtFract stations of its 10-element
/// mesh of midpoint properties: 0.0081, 5.0784, 0.0075, 5.9007, its modes
/// there 0.3356073, 2.9656969, 0.3348269, 2.7834742 Hz (FA1, FA2, SS1,
/// SS2). The same model refined (`Tower.from_elastodyn(…, n_nodes)`, 161
/// and 321 nodes, h², R = f₃₂₁ + (f₃₂₁ − f₁₆₁)/3) converges to the values
/// below, the RMS taken at the same 11 stations.
const PYB_CONVERGED_HZ: [f64; 4] = [0.33617547, 2.97213767, 0.33539167, 2.78816393];
const PYB_CONVERGED_RMS: [f64; 4] = [0.007729, 5.075312, 0.007273, 5.893578];
/// The validator's printed figures (its own 10-element mesh).
const PYB_VALIDATOR_RMS: [f64; 4] = [0.0081, 5.0784, 0.0075, 5.9007];

fn tower_check(bmodes_compat: bool) -> (auxblade::front::ElastoDynReport, Vec<auxblade::front::elastodyn::DeckCheck>) {
    use auxblade::elastodyn::deck;
    let options = ReadOptions { component: Some(auxblade::model::ComponentKind::Tower), bmodes_compat, ..Default::default() };
    let input = read_blade(Path::new("tests/data/nrel5mw_ed/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"), &options).unwrap();
    let st = study(input.blade, input.root_conditions.as_deref().unwrap());
    let r = ElastoDynRequest::default().run(st).unwrap();
    let names: Vec<&'static str> = auxblade::front::elastodyn::TOWER_SHAPES.iter().map(|s| s.0).collect();
    let checks = r.check(&deck::read(&std::fs::read_to_string(STOCK_TOWER).unwrap(), &names).unwrap());
    (r, checks)
}

#[test]
fn the_stock_nrel_5mw_tower_second_modes_are_inconsistent() {
    // On the deck's own tower and assembly (parked and rigid, its rotor's
    // inertia included) the stock second-mode polynomials are far from the
    // modes, the first close, as pyBmodes' validator finds on its model.
    let (r, checks) = tower_check(false);
    let rms: Vec<f64> = checks.iter().map(|c| c.rms_stations).collect();
    eprintln!(
        "stock NREL 5MW tower, the deck's assembly: {rms:?}; modes {:?}",
        r.shapes.iter().map(|s| s.frequency_hz).collect::<Vec<_>>()
    );
    assert!(rms[0] < 2e-2 && rms[2] < 2e-2, "{rms:?}");
    assert!(rms[1] > 1.0 && rms[3] > 1.0, "{rms:?}");
    for s in &r.shapes {
        assert!(s.fit.rms < 1e-2, "{}: own fit {}", s.name, s.fit.rms);
    }
}

#[test]
fn read_as_pybmodes_reads_it_the_stock_tower_check_is_pybmodes_validator() {
    // `--bmodes-compat` on an ElastoDyn tower builds the top body as
    // pyBmodes builds it from the deck (model::io::elastodyn_tower): the
    // modes are then its tower's, converged, to 5e-7, and the RMS at the
    // stations its validator's figure on that converged tower to 5e-6. Its
    // printed figures are on its 10-element mesh, whose first modes are
    // 1.7e-3 low: 4 % on TwFAM1Sh's small RMS, 0.1 % on the second modes'.
    let (r, checks) = tower_check(true);
    let hz: Vec<f64> = r.shapes.iter().map(|s| s.frequency_hz).collect();
    let rms: Vec<f64> = checks.iter().map(|c| c.rms_stations).collect();
    eprintln!("pyBmodes' reading: modes {hz:?}, rms at stations {rms:?}");
    for i in 0..4 {
        let name = r.shapes[i].name;
        assert_eq!(name, checks[i].name);
        assert!((hz[i] / PYB_CONVERGED_HZ[i] - 1.0).abs() < 2e-6, "{name}: {} vs pyBmodes {}", hz[i], PYB_CONVERGED_HZ[i]);
        // (the converged figures to their 6 printed decimals)
        assert!(
            (rms[i] - PYB_CONVERGED_RMS[i]).abs() < 1e-6 + 5e-6 * PYB_CONVERGED_RMS[i],
            "{name}: rms {} vs pyBmodes {}",
            rms[i],
            PYB_CONVERGED_RMS[i]
        );
        assert!((rms[i] / PYB_VALIDATOR_RMS[i] - 1.0).abs() < 5e-2, "{name}: rms {} vs the validator's {}", rms[i], PYB_VALIDATOR_RMS[i]);
    }
}
