//! Per-mode discretisation error estimates: the change
//! against a solve with more coordinates, measured here against the error
//! itself: the distance to a converged reference (the 60-per-series solve,
//! checked against the FE model elsewhere, and the FE model directly).

use crate::common::*;
use auxblade::model::blade::Coordinates;
use auxblade::{Blade, Study};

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
                    // Same order of magnitude, never an underestimate by more than 4×.
                    assert!(e >= truth / 4.0 && e <= truth * 1.5, "{file} n = {n}, mode {}: estimate {e:e} for an error {truth:e}", k + 1);
                } else {
                    assert!(e <= 1e-8, "{file} n = {n}, mode {}: estimate {e:e} for an exact mode", k + 1);
                }
            }
        }
    }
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
