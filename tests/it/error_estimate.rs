//! Per-mode discretisation error estimates (`ErrorEstimates`: three
//! solves, the change and Richardson's estimate of the finer basis's own
//! error), measured here against the error itself: the distance to a
//! converged reference that shares no code with the estimate (the
//! 120-per-series solve of the paper's cases, checked against the FE model
//! elsewhere; converged pyBmodes on real blades; the FE model at 400
//! elements with released DOFs on joints). Conservative means the estimate
//! is at least the error and at most 10 times it.

use crate::common::*;
use auxblade::model::blade::Coordinates;
use auxblade::{Blade, Study};
use auxblade_reference::fe::{fe_modes_with, Family as FeF, FeJoint, FeOptions, FeRoot, RootSlope};

fn study(file: &str, per_series: usize, sets: &[(&str, f64)]) -> Study {
    let overrides: Vec<(String, f64)> = sets.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    Study::new(
        Blade::paper_sample().with_coordinates(Coordinates::uniform(per_series)),
        text(file),
        &overrides,
        auxblade::modal::Options::default(),
    )
    .unwrap()
}

#[test]
fn estimates_track_the_error_against_a_converged_solve() {
    let mut ratios = Vec::new();
    for (file, sets) in [
        ("examples/constraints/articulated.aux", vec![]),
        ("examples/constraints/delta3_hinge.aux", vec![]),
        ("examples/constraints/cantilever.aux", vec![]),
        ("examples/constraints/articulated.aux", vec![("c_zeta", 3e3), ("c_beta", 300.0), ("c_theta", 30.0)]),
    ] {
        let converged = study(file, Coordinates::MAX_PER_SERIES, &sets).solve().unwrap();
        for n in [5, 8] {
            let s = study(file, n, &sets);
            let sol = s.solve().unwrap();
            let est = s.error_estimates(&sol).unwrap().expect("below the cap");
            assert_eq!(est.per_mode.len(), sol.modes.len());
            for (k, (m, e)) in sol.modes.iter().zip(&est.per_mode).take(6).enumerate() {
                let e = e.expect("every mode has a partner");
                let sm = faer::c64::new(m.eigenvalue[0], m.eigenvalue[1]);
                let truth = converged
                    .modes
                    .iter()
                    .filter(|c| c.kind == m.kind && c.dominant == m.dominant)
                    .map(|c| (faer::c64::new(c.eigenvalue[0], c.eigenvalue[1]) - sm).norm() / sm.norm())
                    .fold(f64::INFINITY, f64::min);
                eprintln!("{file} {sets:?} n = {n}, mode {}: estimate {e:.2e}, error {truth:.2e}", k + 1);
                if truth > 1e-9 {
                    ratios.push(e / truth);
                    assert!(e >= truth && e <= truth * 10.0, "{file} n = {n}, mode {}: estimate {e:e} for an error {truth:e}", k + 1);
                } else {
                    assert!(e <= 1e-8, "{file} n = {n}, mode {}: estimate {e:e} for an exact mode", k + 1);
                }
            }
        }
    }
    let range = ratios.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(*r), hi.max(*r)));
    eprintln!("paper cases: {} modes, estimate / error in [{:.2}, {:.2}]", ratios.len(), range.0, range.1);
    assert!(ratios.len() > 20, "{} modes with a measurable error", ratios.len());
}

#[test]
fn the_cap_gives_no_estimate_and_refinement_grows_by_half() {
    let c = |n| Coordinates::uniform(n);
    assert_eq!(Study::refined(c(5)), Some(c(8)));
    assert_eq!(Study::refined(c(12)), Some(c(18)));
    assert_eq!(Study::refined(c(30)), Some(c(45)));
    assert_eq!(Study::refined(c(45)), Some(c(67)));
    assert_eq!(Study::refined(c(90)), Some(c(120)));
    assert_eq!(Study::refined(c(120)), None);
    let s = study("examples/constraints/articulated.aux", 120, &[]);
    assert_eq!(s.error_estimates(&s.solve().unwrap()).unwrap(), None);
}

/// The estimate of each of the first modes of `study` at `n` per series
/// against `truth` (rad/s), with the errors below `floor` (the reference's
/// own accuracy) left out; returns (estimate / error) per mode kept. The
/// truth is the oscillating blade modes in order, or with a family, the
/// k-th of that family against this solve's k-th of it.
fn ratios(label: &str, study: &Study, n: usize, truth: &[(Option<auxblade::modal::Family>, f64)], floor: f64) -> Vec<f64> {
    let s = study.with_coordinates(Coordinates::uniform(n)).unwrap();
    let sol = s.solve().unwrap();
    let est = s.error_estimates(&sol).unwrap().expect("below the cap");
    let modes: Vec<(&auxblade::modal::Mode, f64)> = sol
        .modes
        .iter()
        .zip(&est.per_mode)
        .filter(|(m, _)| m.kind == auxblade::modal::Kind::Blade && m.eigenvalue[1] > 1e-3)
        .map(|(m, e)| (m, e.expect("every mode has a partner")))
        .collect();
    let mut out = Vec::new();
    for (k, &(family, t)) in truth.iter().enumerate() {
        // (A coarse series may not reach a family's higher modes: a mode it
        // does not have has no estimate to judge.)
        let found = match family {
            None => modes.get(k),
            Some(f) => {
                let nth = truth[..k].iter().filter(|(g, _)| *g == Some(f)).count();
                modes.iter().filter(|(m, _)| m.dominant == f).nth(nth)
            }
        };
        let Some(&(m, e)) = found else { continue };
        let err = (m.frequency_rad_s - t).abs() / t;
        eprintln!("{label} n = {n}, mode {}: estimate {e:.2e}, error {err:.2e}", k + 1);
        if err > floor {
            assert!(e >= err && e <= 10.0 * err, "{label} at {n} per series, mode {}: estimate {e:.2e} for an error {err:.2e}", k + 1);
            out.push(e / err);
        }
    }
    out
}

#[test]
fn estimates_are_conservative_on_real_blades_against_converged_pybmodes() {
    // pyBmodes 1.19.1 converged (tests/it/real_blades.rs, PYBMODES, Hz):
    // at rated speed, precone 0. It agrees with this model to about 1e-6,
    // so errors below 3e-6 are not measured against it.
    let tp = 2.0 * std::f64::consts::PI;
    let mut all = Vec::new();
    for (path, rpm, hz) in [
        ("tests/data/nrel5mw/01_nrel5mw_land_blade.bmi", 12.1, [0.7435745, 1.1193516, 2.0562124, 4.1209985, 4.7112100, 8.3118570]),
        ("tests/data/iea34/03_iea34_land_blade.bmi", 5.0, [0.7999957, 1.0341051, 2.3946776, 3.2230660, 5.3066096, 7.5571351]),
        ("tests/data/iea15/05_iea15_monopile_blade.bmi", 7.55, [0.5628533, 0.7336376, 1.6293254, 2.2950543, 3.2909120, 4.6241306]),
    ] {
        let mut input = auxblade::model::io::read_blade(std::path::Path::new(path), &Default::default()).unwrap();
        input.blade.precone = 0.0;
        let set = auxblade::ConstraintSet::from_text("root.aux", input.root_conditions.as_deref().unwrap()).unwrap();
        let study = Study::new(input.blade.with_rpm(rpm), set, &[], auxblade::modal::Options::default()).unwrap();
        let truth: Vec<_> = hz.iter().map(|h| (None, h * tp)).collect();
        for n in [5, 8, 10, 15, 20] {
            all.extend(ratios(path, &study, n, &truth, 3e-6));
        }
    }
    let range = all.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(*r), hi.max(*r)));
    eprintln!("real blades: {} modes, estimate / error in [{:.2}, {:.2}]", all.len(), range.0, range.1);
    assert!(all.len() >= 70, "{} modes measured", all.len());
}

#[test]
fn estimates_are_conservative_on_joints_against_fe() {
    // A flap hinge at 0.5 L on a flap-hinged root, a sprung pitch joint at
    // 0.5 L and a sprung lag hinge at 0.3 L on the paper's blade, at 0 and
    // 286 rpm; the FE model with the DOF released at a double node, 400
    // elements (its first eight oscillating modes).
    let l = 7.4676;
    let mut all = Vec::new();
    for rpm in [0.0, 286.0] {
        let b = Blade::paper_sample().with_rpm(rpm);
        for (label, text, family, x, k, root) in [
            (
                "flap hinge at 0.5 L, hinged root",
                "at x = 0: v' = 0; w = 0; M_eta = 0; phi = 0\nat x = 0.5*L: flap hinge\n",
                FeF::Flap,
                0.5,
                0.0,
                FeRoot::new(RootSlope::Clamped, RootSlope::Hinge { k: 0.0, c: 0.0 }, RootSlope::Clamped),
            ),
            (
                "pitch joint at 0.5 L, spring 2e3",
                "at x = 0: v' = 0; w' = 0; phi = 0\nat x = 0.5*L: pitch joint, spring 2e3\n",
                FeF::Torsion,
                0.5,
                2e3,
                FeRoot::clamped(),
            ),
            (
                "lag hinge at 0.3 L, spring 5e4",
                "at x = 0: v' = 0; w' = 0; phi = 0\nat x = 0.3*L: lag hinge, spring 5e4\n",
                FeF::Lag,
                0.3,
                5e4,
                FeRoot::clamped(),
            ),
        ] {
            let joint = FeJoint { family, x: x * l, k, c: 0.0 };
            let fe = fe_modes_with(&b, &root, &FeOptions { joints: vec![joint], ..FeOptions::new(400) }).unwrap();
            let family = |f: FeF| match f {
                FeF::Lag => auxblade::modal::Family::Lag,
                FeF::Flap => auxblade::modal::Family::Flap,
                FeF::Torsion => auxblade::modal::Family::Torsion,
            };
            let truth: Vec<_> = fe.modes.iter().filter(|m| m.omega > 1e-3).take(8).map(|m| (Some(family(m.dominant())), m.omega)).collect();
            let set = auxblade::ConstraintSet::from_text("joint.aux", text).unwrap();
            let study = Study::new(b.clone(), set, &[], auxblade::modal::Options::default()).unwrap();
            for n in [5, 8, 10, 15, 20] {
                all.extend(ratios(&format!("{label} at {rpm} rpm"), &study, n, &truth, 3e-7));
            }
        }
    }
    let range = all.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(*r), hi.max(*r)));
    eprintln!("joints: {} modes, estimate / error in [{:.2}, {:.2}]", all.len(), range.0, range.1);
    assert!(all.len() >= 100, "{} modes measured", all.len());
}

#[test]
fn climbing_the_rungs_gives_the_estimates_of_a_fresh_solve() {
    // `study::Rungs` keeps each count's problem and solve: a step up reuses
    // the estimate's finer solves, and must give what solving there anew
    // gives, to the bit.
    use auxblade::study::Rungs;
    let s = study("examples/constraints/articulated.aux", 5, &[("c_beta", 300.0)]);
    let mut rungs = Rungs::new(s.clone(), s.solve().unwrap());
    let first = rungs.estimates().unwrap().unwrap();
    assert_eq!((first.refined.flap, first.finer.map(|c| c.flap)), (8, Some(12)));
    for want in [8, 12, 18] {
        assert!(rungs.climb().unwrap());
        let fresh = s.with_coordinates(Coordinates::uniform(want)).unwrap();
        let (at, sol) = rungs.current();
        assert_eq!(at.blade.coordinates.flap, want);
        let fresh_sol = fresh.solve().unwrap();
        let e = |m: &auxblade::modal::Mode| m.eigenvalue;
        assert_eq!(sol.modes.iter().map(e).collect::<Vec<_>>(), fresh_sol.modes.iter().map(e).collect::<Vec<_>>());
        assert_eq!(rungs.estimates().unwrap(), fresh.error_estimates(&fresh_sol).unwrap());
    }
    // At the cap there is no step up.
    let top = study("examples/constraints/articulated.aux", 120, &[]);
    let mut rungs = Rungs::new(top.clone(), top.solve().unwrap());
    assert_eq!(rungs.estimates().unwrap(), None);
    assert!(!rungs.climb().unwrap());
}
