//! Numerical extremes against the finite-element reference: each gives
//! results within the FE tolerance, or an explicit warning with the
//! estimated accuracy — never silent garbage.
//!
//! Root springs 1e-6 … 1e12 and dampers 1e-6 … 1e8 on every family, δ3 at
//! and next to 90°, 20 coordinates per series, Ω = 0 and 1000 rpm.

use crate::common::*;
use auxblade::modal::{Family, Method, Options, Solution, SolveWarning};
use auxblade::model::blade::Coordinates;
use auxblade::Blade;
use auxblade_reference::fe::{self, FeRoot, RootSlope};

const FE_ELEMENTS: usize = 120;
const TOL: f64 = 0.005;

fn fe_fam(f: Family) -> fe::Family {
    match f {
        Family::Lag => fe::Family::Lag,
        Family::Flap => fe::Family::Flap,
        Family::Torsion => fe::Family::Torsion,
        Family::Axial | Family::Hub => unreachable!("the paper's blade does not stretch and has no hub"),
    }
}

/// Solve `set` with overrides; `Err` only for a solve that fails.
fn solve_checked(blade: &Blade, set: &auxblade::ConstraintSet, sets: &[(&str, f64)]) -> Solution {
    let m = model(blade);
    let sets: Vec<(String, f64)> = sets.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let p = set.bind(&sets).expect("bind");
    let sys = auxblade::constraints::assemble::assemble(&m, m.omega(), set, &p).expect("assemble");
    auxblade::modal::solve(&sys, &blocks(&m), &Options::default()).unwrap_or_else(|e| panic!("solve {sets:?}: {e}"))
}

/// Every mode's residual is ≤ 1e-8 or the solution carries a warning.
#[track_caller]
fn residuals_or_warning(label: &str, sol: &Solution) {
    let worst = sol.modes.iter().map(|m| m.residual).fold(0.0, f64::max);
    assert!(worst <= 1e-8 || !sol.warnings.is_empty(), "{label}: residual {worst:e} without a warning");
}

/// Compare the first `count` oscillatory modes of `family` (complex s) with
/// the FE reference; a miss is acceptable only with a warning. Returns the
/// largest relative error.
#[track_caller]
fn compare(label: &str, sol: &Solution, fe: &fe::FeSolution, family: Family, count: usize) -> f64 {
    residuals_or_warning(label, sol);
    let ours: Vec<[f64; 2]> = family_modes(sol, family).iter().map(|m| m.eigenvalue).collect();
    let all: Vec<(f64, f64)> = fe.family_modes(fe_fam(family)).iter().filter(|m| m.s.1 > 1e-6).map(|m| m.s).collect();
    // FE modes below the solve's resolution (1e-6 of the largest |s|) read
    // as s ≈ 0 in ours, which must then say so.
    // (Only the undamped null-space path snaps small |s| to 0.)
    let resolution = match sol.method {
        Method::NullSpace => 1e-6 * sol.modes.iter().map(|m| m.eigenvalue[0].hypot(m.eigenvalue[1])).fold(0.0, f64::max),
        _ => 0.0,
    };
    type Modes = Vec<(f64, f64)>;
    // The graded solve (modal::undamped::GRADED_SPREAD) may resolve such a
    // mode after all: then it must match FE to 1e-2.
    let matched = |s: &(f64, f64)| ours.iter().any(|g| (g[0] - s.0).hypot(g[1] - s.1) <= 1e-2 * s.0.hypot(s.1));
    let (unresolved, want): (Modes, Modes) = all.into_iter().partition(|s| s.0.hypot(s.1) <= resolution && !matched(s));
    if !unresolved.is_empty() {
        assert!(
            sol.warnings.iter().any(|w| matches!(w, SolveWarning::BelowResolution { .. })),
            "{label}: FE modes {unresolved:?} are below the resolution {resolution:e} but no warning: {:?}",
            sol.warnings
        );
        eprintln!("{label}: FE modes {unresolved:?} below the resolution {resolution:.1e} rad/s, warned");
    }
    let warned = sol.warnings.iter().any(|w| matches!(w, SolveWarning::Residual { .. }));
    assert!(ours.len() >= count && want.len() >= count, "{label}: {} modes vs FE {}", ours.len(), want.len());
    let mut worst = 0.0f64;
    for i in 0..count {
        let (g, w) = (ours[i], want[i]);
        let err = (g[0] - w.0).hypot(g[1] - w.1) / w.0.hypot(w.1);
        worst = worst.max(err);
        assert!(err <= TOL || warned, "{label}, mode {}: got {:?}, FE {:?}, relative error {err:.2e} > {TOL} and no warning", i + 1, g, w);
    }
    worst
}

fn param_names(f: Family) -> (&'static str, &'static str) {
    match f {
        Family::Lag => ("k_zeta", "c_zeta"),
        Family::Flap => ("k_beta", "c_beta"),
        Family::Torsion => ("k_theta", "c_theta"),
        Family::Axial | Family::Hub => unreachable!("the paper's blade does not stretch and has no hub"),
    }
}

/// The FE root for articulated.aux with one family's spring and damper
/// replaced.
fn fe_root(set: &auxblade::ConstraintSet, family: Family, k: Option<f64>, c: f64) -> FeRoot {
    let default = |n: &str| set.params[set.param_index(n).unwrap()].default.unwrap();
    let hinge = |f: Family| {
        let (kn, _) = param_names(f);
        if f == family {
            RootSlope::Hinge { k: k.unwrap_or_else(|| default(kn)), c }
        } else {
            RootSlope::Hinge { k: default(kn), c: 0.0 }
        }
    };
    FeRoot::new(hinge(Family::Lag), hinge(Family::Flap), hinge(Family::Torsion))
}

fn blade10() -> Blade {
    Blade::paper_sample().with_coordinates(Coordinates::uniform(10))
}

#[test]
fn root_springs_from_1e_minus_6_to_1e12() {
    let set = text("examples/constraints/articulated.aux");
    let blade = blade10();
    for family in [Family::Flap, Family::Lag, Family::Torsion] {
        let (kn, _) = param_names(family);
        for k in [1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9, 1e12] {
            let sol = solve_checked(&blade, &set, &[(kn, k)]);
            let fe = fe::fe_modes(&blade, &fe_root(&set, family, Some(k), 0.0), FE_ELEMENTS).unwrap();
            let e = compare(&format!("{kn} = {k:e}"), &sol, &fe, family, 2);
            eprintln!("{kn} = {k:e}: worst relative error {e:.2e}, warnings {}", sol.warnings.len());
        }
    }
}

#[test]
fn root_dampers_from_1e_minus_6_to_1e8() {
    let set = text("examples/constraints/articulated.aux");
    let blade = blade10();
    for family in [Family::Flap, Family::Lag, Family::Torsion] {
        let (_, cn) = param_names(family);
        for c in [1e-6, 1e-2, 1e2, 1e4, 1e6, 1e8] {
            let sol = solve_checked(&blade, &set, &[(cn, c)]);
            // Dampers give R2 ≠ 0: the damped reduction, except where a weak
            // damper leaves eigenvalues ~ 1/c far beyond the blade's (then
            // the full pencil; crate::damped::SIGMA_MAX).
            let want = if c >= 1e4 {
                Method::Reduced
            } else if c <= 1e-2 {
                Method::Pencil
            } else {
                sol.method
            };
            assert_eq!(sol.method, want, "{cn} = {c:e}");
            let fe = fe::fe_modes(&blade, &fe_root(&set, family, None, c), FE_ELEMENTS).unwrap();
            let e = compare(&format!("{cn} = {c:e}"), &sol, &fe, family, 2);
            eprintln!("{cn} = {c:e}: worst relative error {e:.2e}, warnings {}", sol.warnings.len());
        }
    }
}

fn flap_torsion(sol: &Solution) -> Vec<f64> {
    sol.modes.iter().filter(|m| m.dominant != Family::Lag && m.eigenvalue[1] > 1e-6).map(|m| m.eigenvalue[1]).collect()
}

#[test]
fn delta3_at_and_next_to_90_degrees() {
    let set = text("examples/constraints/delta3_sincos.aux");
    let blade = blade10();
    for deg in [89.999f64, 90.0] {
        let d3 = deg.to_radians();
        let sol = solve_checked(&blade, &set, &[("d3", d3)]);
        residuals_or_warning(&format!("δ3 = {deg}°"), &sol);
        let fe = fe::fe_modes(&blade, &FeRoot::delta3_hinge(d3), FE_ELEMENTS).unwrap();
        let mut want: Vec<f64> = fe.modes.iter().filter(|m| m.dominant() != fe::Family::Lag && m.s.1 > 1e-6).map(|m| m.s.1).collect();
        want.sort_by(f64::total_cmp);
        let got = flap_torsion(&sol);
        assert_rel(&format!("δ3 = {deg}°"), &got[..3], &want[..3], TOL);
    }
}

#[test]
fn twenty_coordinates_per_series() {
    let set = text("examples/constraints/articulated.aux");
    let blade = Blade::paper_sample().with_coordinates(Coordinates::uniform(20));
    let sol = solve_checked(&blade, &set, &[]);
    for family in [Family::Flap, Family::Lag, Family::Torsion] {
        let fe = fe::fe_modes(&blade, &fe_root(&set, family, None, 0.0), FE_ELEMENTS).unwrap();
        let e = compare(&format!("20 coordinates, {family:?}"), &sol, &fe, family, 3);
        eprintln!("20 coordinates, {family:?}: worst relative error {e:.2e}, warnings {:?}", sol.warnings);
    }
    // Damped, through the pencil.
    let sol = solve_checked(&blade, &set, &[("c_beta", 100.0)]);
    let fe = fe::fe_modes(&blade, &fe_root(&set, Family::Flap, None, 100.0), FE_ELEMENTS).unwrap();
    compare("20 coordinates, c_beta = 100", &sol, &fe, Family::Flap, 3);
}

#[test]
fn rotor_speed_zero_and_1000_rpm() {
    let set = text("examples/constraints/articulated.aux");
    for rpm in [0.0, 1000.0] {
        let blade = blade10().with_rpm(rpm);
        let sol = solve_checked(&blade, &set, &[]);
        for family in [Family::Flap, Family::Lag, Family::Torsion] {
            let fe = fe::fe_modes(&blade, &fe_root(&set, family, None, 0.0), FE_ELEMENTS).unwrap();
            let e = compare(&format!("{rpm} rpm, {family:?}"), &sol, &fe, family, 2);
            eprintln!("{rpm} rpm, {family:?}: worst relative error {e:.2e}");
        }
        // Per-rev is undefined at Ω = 0.
        assert_eq!(sol.modes[0].per_rev.is_none(), rpm == 0.0);
    }
}
