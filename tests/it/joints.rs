//! Joints anywhere on the blade: outboard hinges and pitch
//! joints, written as text, against exact solutions and against the FE
//! reference with released DOFs (double nodes, `FeOptions::joints`), which
//! shares no code with the enriched basis.

use crate::common::*;
use auxblade::modal::{Family, Options, Solution, SolveWarning};
use auxblade::model::blade::Coordinates;
use auxblade::sweep::{parse_vary, Axis, Grid, Sweep, Target};
use auxblade::{Blade, ConstraintSet, Study};
use auxblade_reference::fe::{fe_modes_with, Family as FeF, FeJoint, FeOptions, FeRoot, FeSolution};

const CLAMPED: &str = "at x = 0: v' = 0; w' = 0; phi = 0\n";

fn set(src: &str) -> ConstraintSet {
    ConstraintSet::from_text("joints.aux", src).unwrap_or_else(|e| panic!("{src}: {e:?}"))
}

fn blade(rpm: f64, per_series: usize) -> Blade {
    Blade::paper_sample().with_rpm(rpm).with_coordinates(Coordinates::uniform(per_series))
}

fn study(b: &Blade, src: &str, sets: &[(&str, f64)]) -> Study {
    let sets: Vec<(String, f64)> = sets.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    Study::new(b.clone(), set(src), &sets, Options::default()).unwrap_or_else(|e| panic!("{src}: {e}"))
}

fn solve_text(b: &Blade, src: &str, sets: &[(&str, f64)]) -> Solution {
    study(b, src, sets).solve().unwrap()
}

/// Frequencies (rad/s) of the modes of `family`, zero modes included.
fn freqs(sol: &Solution, family: Family, count: usize) -> Vec<f64> {
    sol.modes.iter().filter(|m| m.dominant == family).take(count).map(|m| m.frequency_rad_s).collect()
}

fn fe(b: &Blade, joints: Vec<FeJoint>) -> FeSolution {
    fe_modes_with(b, &FeRoot::clamped(), &FeOptions { joints, ..FeOptions::new(200) }).unwrap()
}

fn fe_freqs(s: &FeSolution, family: FeF, count: usize) -> Vec<f64> {
    s.family_modes(family).iter().take(count).map(|m| m.omega).collect()
}

fn max_rel(got: &[f64], want: &[f64]) -> f64 {
    got.iter().zip(want).map(|(g, w)| if *w == 0.0 { g.abs() } else { (g - w).abs() / w }).fold(0.0, f64::max)
}

#[test]
fn outboard_flap_hinge_against_fe_and_converging() {
    let src = format!("{CLAMPED}at x = 0.3*L: flap hinge\n");
    for rpm in [0.0, 286.0] {
        let reference = fe(&blade(rpm, 5), vec![FeJoint { family: FeF::Flap, x: 0.3 * 7.4676, k: 0.0, c: 0.0 }]);
        // Elastic flap modes: the FE's mechanism at 0 rpm is a round-off
        // 1e-9 rad/s, ours is exactly 0 (below).
        let skip = usize::from(rpm == 0.0);
        let want: Vec<f64> = fe_freqs(&reference, FeF::Flap, 4 + skip)[skip..].to_vec();
        let mut last = f64::INFINITY;
        for n in [10, 20, 40] {
            let sol = solve_text(&blade(rpm, n), &src, &[]);
            let got: Vec<f64> = freqs(&sol, Family::Flap, 4 + skip)[skip..].to_vec();
            let err = max_rel(&got, &want);
            if n == 10 {
                assert!(err < 5e-3, "{rpm} rpm, 10 per series: {got:?} vs FE {want:?} ({err:.2e})");
            }
            assert!(err < last, "{rpm} rpm: error {err:.2e} at {n} per series did not shrink from {last:.2e}");
            last = err;
        }
        // At rest the error decays fast; in rotation the shear jumps at the
        // hinge (the tension turns with the outer part), which the smooth
        // series resolves algebraically.
        let floor = if rpm == 0.0 { 1e-6 } else { 5e-5 };
        assert!(last < floor, "{rpm} rpm at 40 per series: {last:.2e}");
    }
}

#[test]
fn free_hinge_at_rest_is_a_mechanism_reported_as_zero() {
    let sol = solve_text(&blade(0.0, 10), &format!("{CLAMPED}at x = 0.3*L: flap hinge\n"), &[]);
    let first = &sol.modes[0];
    assert_eq!(first.dominant, Family::Flap);
    assert!(first.mechanism, "reported as a mechanism");
    assert!(sol.warnings.contains(&SolveWarning::Mechanisms { modes: vec![1] }), "{:?}", sol.warnings);
    // A hinge spring, however soft, is not a mechanism.
    let soft = solve_text(&blade(0.0, 10), &format!("{CLAMPED}at x = 0.3*L: flap hinge, spring 1e-3\n"), &[]);
    assert!(soft.modes.iter().all(|m| !m.mechanism));
    assert_eq!(first.frequency_rad_s, 0.0, "the hinge's rigid rotation is a zero root, not noise");
    assert!(sol.modes[1].frequency_rad_s > 1.0);
    // One zero root only: the hinge mechanism.
    assert_eq!(sol.modes.iter().filter(|m| m.frequency_rad_s == 0.0).count(), 1);
}

/// A rigid outer part of a uniform blade (no hub offset) hinged at radius
/// a = e·L: ν² = ∫ₐᴸ T/Ω² / ∫ₐᴸ m (x − a)² = 1 + 1.5 e/(1 − e), exactly
/// (the hinge-offset formula). Here the blade is 1e9 times stiffer in flap
/// than the paper's, so that the inboard part barely bends (the change is
/// ~(Ω/ω_inboard)², 1e-5 at 1e6 times).
#[test]
fn hinge_offset_formula() {
    let mut b = blade(286.0, 10);
    if let auxblade::model::blade::Sections::Uniform(p) = &mut b.sections {
        p.flap_stiffness *= 1e9;
    }
    for e in [0.05, 0.2, 0.5, 0.8] {
        let sol = solve_text(&b, &format!("{CLAMPED}param e = 0.1\nat x = e*L: flap hinge\n"), &[("e", e)]);
        let nu = freqs(&sol, Family::Flap, 1)[0] / b.omega();
        let want = (1.0 + 1.5 * e / (1.0 - e)).sqrt();
        assert_rel(&format!("hinge mode at e = {e}"), &[nu], &[want], 5e-7);
    }
}

#[test]
fn free_pitching_tip_rigid_mode_and_fe() {
    let b = blade(286.0, 20);
    let sol = solve_text(&b, &format!("{CLAMPED}at x = 0.9*L: pitch joint\n"), &[]);
    let p = b.props_at(0.0);
    let (ic, ifl) = (p.chordwise_inertia, p.flapwise_inertia);
    let exact = b.omega() * ((ic - ifl) / (ic + ifl)).sqrt();
    assert!((exact - 28.556).abs() < 5e-4, "{exact}");
    let got = freqs(&sol, Family::Torsion, 4);
    assert_rel("rigid pitch of the free tip", &got[..1], &[exact], 1e-10);
    let reference = fe(&b, vec![FeJoint { family: FeF::Torsion, x: 0.9 * b.length, k: 0.0, c: 0.0 }]);
    assert_rel("torsion modes after it, against FE", &got[1..], &fe_freqs(&reference, FeF::Torsion, 4)[1..], 5e-3);
    // The flap and lag families do not see the joint.
    let plain = solve_text(&b, CLAMPED, &[]);
    assert_rel("flap", &freqs(&sol, Family::Flap, 3), &freqs(&plain, Family::Flap, 3), 1e-12);
}

#[test]
fn hinge_spring_and_damper_against_fe() {
    // A lag hinge with a spring and damper, a flap hinge with a spring:
    // complex roots against the FE model's damped solve.
    let src = format!("{CLAMPED}at x = 0.4*L: lag hinge, spring 2e4, damper 300\nat x = 0.6*L: flap hinge, spring 5e3\n");
    let b = blade(286.0, 30);
    let sol = solve_text(&b, &src, &[]);
    let l = b.length;
    let reference =
        fe(&b, vec![FeJoint { family: FeF::Lag, x: 0.4 * l, k: 2e4, c: 300.0 }, FeJoint { family: FeF::Flap, x: 0.6 * l, k: 5e3, c: 0.0 }]);
    let ours = |f: Family| -> Vec<[f64; 2]> { family_modes(&sol, f).iter().take(3).map(|m| m.eigenvalue).collect() };
    for (f, ff) in [(Family::Lag, FeF::Lag), (Family::Flap, FeF::Flap)] {
        let got = ours(f);
        let want: Vec<(f64, f64)> = reference.family_modes(ff).iter().take(3).map(|m| m.s).collect();
        for (g, w) in got.iter().zip(&want) {
            let d = ((g[0] - w.0).powi(2) + (g[1] - w.1).powi(2)).sqrt() / w.0.hypot(w.1);
            assert!(d < 1e-4, "{f:?}: {g:?} vs FE {w:?} ({d:.2e})");
        }
    }
}

#[test]
fn a_rigid_joint_is_the_blade_without_it() {
    let b = blade(286.0, 10);
    let plain = solve_text(&b, CLAMPED, &[]);
    for joint in ["flap hinge, spring 1e12", "lag hinge, spring 1e12", "pitch joint, spring 1e12"] {
        let sol = solve_text(&b, &format!("{CLAMPED}at x = 0.5*L: {joint}\n"), &[]);
        for f in [Family::Lag, Family::Flap, Family::Torsion] {
            assert_rel(&format!("{joint}, {f:?}"), &freqs(&sol, f, 4), &freqs(&plain, f, 4), 1e-6);
        }
    }
}

#[test]
fn hinge_placement_sweep_equals_single_solves() {
    let src = format!("{CLAMPED}param a = 0.3\nat x = a*L: flap hinge, spring 1e3\n");
    let b = blade(286.0, 8);
    let st = study(&b, &src, &[]);
    let (name, spec) = parse_vary("a=lin:0.1:0.9:81").unwrap();
    let values = spec.values();
    assert_eq!(values.len(), 81);
    let axis =
        Axis { target: Target::Param(st.set.param_index(&name).unwrap()), values: values.clone(), name, spec, unit: Default::default() };
    let sw = Sweep::new(&st.model, &st.set, st.params.clone(), Grid { axes: vec![axis] }, Options::default()).unwrap();
    let mut s = sw.scratch();
    let dofs = st.dofs();
    for (p, &a) in values.iter().enumerate() {
        let point = sw.solve_point(p, &mut s, &dofs).unwrap();
        let single = solve_text(&b, &src, &[("a", a)]);
        let got: Vec<f64> = point.modes.iter().take(8).map(|m| m.frequency_rad_s).collect();
        let want: Vec<f64> = single.modes.iter().take(8).map(|m| m.frequency_rad_s).collect();
        assert_rel(&format!("a = {a}"), &got, &want, 1e-12);
    }
}

#[test]
fn ambiguity_at_a_joint_is_an_error() {
    // Written in the joint's block: the compiler sees it.
    let e = ConstraintSet::from_text("t", &format!("{CLAMPED}at x = 0.3*L: flap hinge\nat x = 0.3*L: w' = 0\n")).unwrap_err();
    let d = &e.0[0];
    assert_eq!(d.code.as_str(), "aux::joint_side");
    assert!(d.help.as_deref().unwrap().contains("inboard(w')"), "{d:?}");
    // The same station written differently: the assembly compares values.
    let s = set(&format!("{CLAMPED}param a = 0.3\nat x = a*L: flap hinge\nat x = 0.3*L: w' = 0\n"));
    let err = Study::new(blade(0.0, 8), s, &[], Options::default()).unwrap_err();
    assert!(err.to_string().contains("jumps at the joint of line 3"), "{err}");
    // A joint within rounding of the root or the tip is at the root or the
    // tip, not a joint (a root condition would be taken as at the joint).
    for at in ["1e-300", "L*(1-1e-15)", "L"] {
        let s = set(&format!("{CLAMPED}at x = {at}: flap hinge\n"));
        let err = Study::new(blade(0.0, 8), s, &[], Options::default()).unwrap_err();
        assert!(err.to_string().contains("is not inside the blade"), "{at}: {err}");
    }
    // A side where no joint is.
    let s = set(&format!("{CLAMPED}at x = 0.5*L: jump(w') = 0\n"));
    let err = Study::new(blade(0.0, 8), s, &[], Options::default()).unwrap_err();
    assert!(err.to_string().contains("no joint releases w' there"), "{err}");
    // Sided forms are fine, and continuous quantities need no side.
    let pinned = solve_text(&blade(0.0, 8), &format!("{CLAMPED}at x = 0.3*L: flap hinge; w = 0\n"), &[]);
    assert_eq!(pinned.modes[0].frequency_rad_s, 0.0, "the outer part still turns about the pin");
    let locked = solve_text(&blade(0.0, 8), &format!("{CLAMPED}at x = 0.3*L: flap hinge; w = 0; outboard(w') = 0\n"), &[]);
    assert!(locked.modes[0].frequency_rad_s > 1.0, "a locked outer slope leaves no mechanism");
}

#[test]
fn plain_forms_equal_the_sugar() {
    let b = blade(286.0, 10);
    let sugar = solve_text(&b, &format!("{CLAMPED}at x = 0.6*L: flap hinge, spring 4e3, damper 50\n"), &[]);
    let plain = solve_text(
        &b,
        &format!("{CLAMPED}at x = 0.6*L:\n  release w'\n  spring 4e3 on jump(w')\n  damper 50 on jump(w')\n  M_eta + 4e3*jump(w') + 50*dot(jump(w')) = 0\n"),
        &[],
    );
    assert_eq!(sugar.modes.len(), plain.modes.len());
    for (a, p) in sugar.modes.iter().zip(&plain.modes) {
        assert_eq!(a.eigenvalue, p.eigenvalue);
    }
    // A spring on jump(w') is the load −k·jump(w') on jump(w').
    let load = solve_text(
        &b,
        &format!("{CLAMPED}at x = 0.6*L: release w'; load on jump(w') = -4e3*jump(w') - 50*dot(jump(w')); M_eta = -4e3*jump(w') - 50*dot(jump(w'))\n"),
        &[],
    );
    for (a, p) in sugar.modes.iter().zip(&load.modes) {
        assert_eq!(a.eigenvalue, p.eigenvalue);
    }
}

#[test]
fn several_joints_and_a_root_hinge() {
    // An articulated root (flap spring) with an outboard flap hinge and a
    // free-pitching tip, against FE.
    let src = "at x = 0: v' = 0; phi = 0; spring 2e4 on w'\nat x = 0.4*L: flap hinge, spring 1e3\nat x = 0.85*L: pitch joint, spring 50\n";
    let b = blade(286.0, 30);
    let sol = solve_text(&b, src, &[]);
    let l = b.length;
    let root = FeRoot::new(
        auxblade_reference::fe::RootSlope::Clamped,
        auxblade_reference::fe::RootSlope::Hinge { k: 2e4, c: 0.0 },
        auxblade_reference::fe::RootSlope::Clamped,
    );
    let opts = FeOptions {
        joints: vec![
            FeJoint { family: FeF::Flap, x: 0.4 * l, k: 1e3, c: 0.0 },
            FeJoint { family: FeF::Torsion, x: 0.85 * l, k: 50.0, c: 0.0 },
        ],
        ..FeOptions::new(200)
    };
    let reference = fe_modes_with(&b, &root, &opts).unwrap();
    for (f, ff) in [(Family::Flap, FeF::Flap), (Family::Torsion, FeF::Torsion)] {
        assert_rel(&format!("{f:?}"), &freqs(&sol, f, 4), &fe_freqs(&reference, ff, 4), 1e-4);
    }
}

#[test]
fn natural_conditions_hold_the_joint_moment() {
    // The controller moment enters r through the joint's natural condition
    // M_x − k·jump(phi) = −M_c, and f as the load on jump(phi).
    let st = study(&blade(286.0, 10), &format!("{CLAMPED}at x = 0.9*L: pitch joint, spring 40, moment 12.5\n"), &[]);
    assert!(st.system.r.contains(&-12.5), "{:?}", st.system.r);
    assert!(st.system.f.contains(&12.5), "{:?}", st.system.f);
    // A free flap hinge carries no moment: M_eta = 0 on both sides in every
    // mode shape, and the outer slope jumps.
    let b = blade(286.0, 10);
    let st = study(&b, &format!("{CLAMPED}at x = 0.3*L: flap hinge\n"), &[]);
    let sol = st.solve().unwrap();
    for m in sol.modes.iter().filter(|m| m.dominant == Family::Flap).take(3) {
        let sh = auxblade::modal::shapes::shape(&st.model, m, 11);
        let big = sh.fields.m_eta.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let a = 0.3 * b.length;
        let at: Vec<usize> = (0..sh.x.len()).filter(|&i| sh.x[i] == a).collect();
        assert_eq!(at.len(), 2, "both sides of the joint are sampled");
        for i in at {
            assert!(sh.fields.m_eta[i].norm() <= 1e-9 * big, "M_eta at the hinge: {} of {big}", sh.fields.m_eta[i]);
        }
    }
}

/// The border's coupling terms: a twisted blade with a cg offset (flap, lag
/// and torsion coupled in A and C2, docs/blade.md) with a flap hinge and a
/// pitch joint, against FE, whose double nodes carry the same couplings.
#[test]
fn joints_on_a_twisted_blade_with_a_cg_offset_match_fe() {
    let src = "at x = 0: v' = 0; w' = 0; phi = 0\nat x = 0.35*L: flap hinge, spring 2e4\nat x = 0.8*L: pitch joint, spring 3e3\n";
    let b = crate::twist::twisted_blade(300.0, 30, 1.0);
    let l = b.length;
    let joints =
        vec![FeJoint { family: FeF::Flap, x: 0.35 * l, k: 2e4, c: 0.0 }, FeJoint { family: FeF::Torsion, x: 0.8 * l, k: 3e3, c: 0.0 }];
    let reference = fe_modes_with(&b, &FeRoot::clamped(), &FeOptions { joints, ..FeOptions::new(240) }).unwrap();
    let want: Vec<f64> = reference.modes.iter().take(8).map(|m| m.omega).collect();
    // The natural conditions in rotation converge algebraically (30, 60, 90
    // per series: 3.7e-4, 4.3e-5, 1.2e-5 on the first eight modes).
    let mut last = f64::INFINITY;
    for (n, tol) in [(30, 5e-4), (60, 6e-5)] {
        let sol = solve_text(&crate::twist::twisted_blade(300.0, n, 1.0), src, &[]);
        let got: Vec<f64> = sol.modes.iter().filter(|m| m.eigenvalue[1] > 0.0).take(8).map(|m| m.frequency_rad_s).collect();
        let err = max_rel(&got, &want);
        assert!(err < tol && err < last, "{n} per series: {got:?} vs FE {want:?} ({err:.2e})");
        last = err;
    }
}
