//! Shared test helpers: problem set-up and tolerance checks that print the
//! mismatching index.
#![allow(dead_code)]

use auxblade::constraints::assemble::assemble;
use auxblade::modal::{self, Family, Mode, Options, Solution};
use auxblade::model::structural::StructuralModel;
use auxblade::{Blade, ConstraintSet};

pub(crate) fn blocks(model: &StructuralModel) -> auxblade::model::DofMap {
    model.dofs()
}

/// Solve `set` on `model` with parameter overrides.
pub(crate) fn solve_with(model: &StructuralModel, set: &ConstraintSet, sets: &[(&str, f64)], opts: &Options) -> Solution {
    let sets: Vec<(String, f64)> = sets.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let p = set.bind(&sets).expect("bind");
    let sys = assemble(model, model.omega(), set, &p).expect("assemble");
    modal::solve(&sys, &blocks(model), opts).expect("solve")
}

pub(crate) fn solve(model: &StructuralModel, set: &ConstraintSet, sets: &[(&str, f64)]) -> Solution {
    solve_with(model, set, sets, &Options::default())
}

/// Oscillatory modes (Im s > 0) dominated by `family`, by frequency.
pub(crate) fn family_modes(sol: &Solution, family: Family) -> Vec<&Mode> {
    sol.modes.iter().filter(|m| m.dominant == family && m.eigenvalue[1] > 1e-6).collect()
}

pub(crate) fn text(path: &str) -> ConstraintSet {
    let src = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    ConstraintSet::from_text(path, &src).unwrap_or_else(|e| panic!("{path}: {e:?}"))
}

pub(crate) fn model(blade: &Blade) -> StructuralModel {
    StructuralModel::new(blade)
}

/// Assert |got[i] − want[i]| ≤ tol·|want[i]| for every i, naming the first
/// index that fails.
#[track_caller]
pub(crate) fn assert_rel(label: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{label}: length {} vs {}", got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        let err = (g - w).abs() / w.abs().max(1e-300);
        assert!(err <= tol, "{label}[{i}]: got {g}, want {w}, relative error {err:.3e} > {tol:.1e}");
    }
}

/// Within `units` of the last printed digit of a value printed with `sig`
/// significant digits.
#[track_caller]
pub(crate) fn assert_printed(label: &str, got: f64, printed: f64, sig: i32, units: f64) {
    let ulp = 10f64.powi(printed.abs().log10().floor() as i32 - (sig - 1));
    let err = (got - printed).abs();
    assert!(err <= units * ulp + 1e-15, "{label}: got {got}, paper prints {printed} ({sig} digits): off by {:.2} units", err / ulp);
}

/// The root of `f` in `(lo, hi)` by plain bisection (200 halvings; f must
/// change sign): independent of the crate's solvers.
pub(crate) fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (f(lo) > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
