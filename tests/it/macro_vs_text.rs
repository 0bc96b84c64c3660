//! The two front ends agree: a set built at compile time by `constraint!`
//! (native coefficient functions) and one read at run time by
//! `ConstraintSet::from_text` (IR evaluation) from the same text assemble to
//! the same R1, R2, r, Ã, B̃, C̃ and f̃ for any parameter values.

#![cfg(feature = "text")]

use auxblade::constraints::assemble::{assemble, System};
use auxblade::model::structural::StructuralModel;
use auxblade::{Blade, ConstraintSet};
use faer::Mat;
use proptest::prelude::*;
use std::sync::LazyLock;

static MODEL: LazyLock<StructuralModel> = LazyLock::new(|| StructuralModel::new(&Blade::paper_sample()));

/// Both sets from one literal: `(macro, text)`.
macro_rules! both {
    ($text:tt) => {
        (auxblade::constraint!($text), ConstraintSet::from_text("text", $text).unwrap_or_else(|e| panic!("{e:?}")))
    };
}

fn delta3() -> (ConstraintSet, ConstraintSet) {
    both!(
        r#"# delta-3 hinge, Eq. (21)
param d3 = 30 deg
at x = 0:
  v' = 0
  w' * tan(d3) - phi = 0
  M_eta - M_x * tan(d3) = 0
"#
    )
}

fn articulated() -> (ConstraintSet, ConstraintSet) {
    both!(
        r#"param k_zeta = 1.0e5
param k_beta = 1.0e4
param k_theta = 67787
param c_zeta = 0
param c_beta = 0
param c_theta = 0
at x = 0:
  spring k_zeta on v'; damper c_zeta on v'
  spring k_beta on w'; damper c_beta on w'
  spring k_theta on phi; damper c_theta on phi
  M_zeta - k_zeta*v' - c_zeta*dot(v') = 0
  M_eta + k_beta*w' + c_beta*dot(w') = 0
  M_x - k_theta*phi - c_theta*dot(phi) = 0
"#
    )
}

/// Loads, masses, constants and velocity terms at numeric stations
/// (7.4676 m is the sample blade's length L).
fn loads() -> (ConstraintSet, ConstraintSet) {
    both!(
        r#"param k = 1e4
param c = 10
param mm = 2
param d3 = 30 deg
param a = 0.3
at x = 0:
  v' = 0
at x = 3.7338:
  load on w = -k*w - c*dot(w) + 3*cos(d3)
  mass mm on phi
  mass mm*L^2/12 on w'
  w'' + dot(v) * c / k = 0.001 * sqrt(k)
at x = a*7.4676:
  load on phi' = -k/GJ*phi' + M_x*sin(d3) - 5*EI_flap/L^2
  damper c*Omega on v
at x = 7.4676:
  M_eta - EI_flap*k/1e4 * w' = exp(-c/1e4) - 1
along span:
  load on w = -table(x, 0, 2e4, 3.7338, 1e4, 7.4676, 0)*w - mm*ddot(w) + 2*x
  load on v = -c*x/L*dot(v) - table(Omega, 0, 1, 100, 3)*k*v
"#
    )
}

/// The same kinds of statements at stations written with the blade length.
fn stations_in_l() -> (ConstraintSet, ConstraintSet) {
    both!(
        r#"param k = 1e4
param c = 10
param mm = 2
param a = 0.3
at x = 0.5*L:
  load on w = -k*w - c*dot(w) + 3
  mass mm on phi
  w'' + dot(v) * c / k = 0.001
at x = a*L:
  spring k on phi'
at x = L:
  M_eta - k * w' = 0
"#
    )
}

/// Joints: the sugar, the plain forms and sided quantities, at a
/// station that is a parameter.
fn joints() -> (ConstraintSet, ConstraintSet) {
    both!(
        r#"param a = 0.3
param kh = 1e3
at x = 0:
  v' = 0; w' = 0; phi = 0
at x = a*L:
  flap hinge, spring kh, damper 5
  M_eta + kh*jump(w') = 0
at x = 0.8*L:
  pitch joint, moment 20
  load on outboard(phi) = -3*jump(phi)
at x = 0.9*L:
  release v'
  spring 2e4 on jump(v')
"#
    )
}

// ---------------------------------------------------------------- compare

fn rel_close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-14 * a.abs().max(b.abs())
}

fn assert_mat(what: &str, a: &Mat<f64>, b: &Mat<f64>) -> Result<(), TestCaseError> {
    prop_assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()), "{} shape", what);
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            let (x, y) = (a[(i, j)], b[(i, j)]);
            prop_assert!(rel_close(x, y), "{}[{},{}]: macro {:e} vs text {:e}", what, i, j, x, y);
        }
    }
    Ok(())
}

fn assert_vec(what: &str, a: &[f64], b: &[f64]) -> Result<(), TestCaseError> {
    prop_assert_eq!(a.len(), b.len(), "{} length", what);
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        prop_assert!(rel_close(*x, *y), "{}[{}]: macro {:e} vs text {:e}", what, i, x, y);
    }
    Ok(())
}

fn assert_systems(m: &System, t: &System) -> Result<(), TestCaseError> {
    assert_mat("R1", &m.r1, &t.r1)?;
    assert_mat("R2", &m.r2, &t.r2)?;
    assert_vec("r", &m.r, &t.r)?;
    assert_mat("A~", &m.a, &t.a)?;
    assert_mat("B~", &m.b, &t.b)?;
    assert_mat("C~", &m.c, &t.c)?;
    assert_vec("f~", &m.f, &t.f)?;
    prop_assert_eq!(&m.row_condition, &t.row_condition);
    Ok(())
}

/// Same parameters and same condition structure (kinds, quantities, origins).
fn assert_same_structure(m: &ConstraintSet, t: &ConstraintSet) {
    assert_eq!(m.name, "constraint!");
    assert_eq!(m.params, t.params);
    assert_eq!(&*m.source, &*t.source);
    assert_eq!(m.joints.len(), t.joints.len());
    for (a, b) in m.joints.iter().zip(&t.joints) {
        assert_eq!((a.kind, a.field, &a.origin, a.station_uses_params), (b.kind, b.field, &b.origin, b.station_uses_params));
    }
    assert_eq!(m.conditions.len(), t.conditions.len());
    for (a, b) in m.conditions.iter().zip(&t.conditions) {
        assert_eq!(a.kind, b.kind);
        assert_eq!(a.origin, b.origin);
        assert_eq!(a.station_uses_params, b.station_uses_params);
        let qa: Vec<_> = a.terms.iter().map(|(q, _)| *q).collect();
        let qb: Vec<_> = b.terms.iter().map(|(q, _)| *q).collect();
        assert_eq!(qa, qb, "{}", a.origin.text);
    }
}

/// Assembles both sets with `overrides` and compares every output.
fn check(sets: &(ConstraintSet, ConstraintSet), overrides: &[(&str, f64)]) -> Result<System, TestCaseError> {
    let (m, t) = sets;
    let ov: Vec<(String, f64)> = overrides.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let pm = m.bind(&ov).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let pt = t.bind(&ov).map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(&pm, &pt);
    let model = auxblade::constraints::assemble::jointed(&MODEL, t, &pt).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let sm = assemble(&model, model.omega(), m, &pm).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let st = assemble(&model, model.omega(), t, &pt).map_err(|e| TestCaseError::fail(e.to_string()))?;
    assert_systems(&sm, &st)?;
    Ok(sm)
}

fn max_abs_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let mut d: f64 = 0.0;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            d = d.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    d
}

fn row_is_nonzero(m: &Mat<f64>, i: usize) -> bool {
    (0..m.ncols()).any(|j| m[(i, j)] != 0.0)
}

// ------------------------------------------------------------------ tests

#[test]
fn structures_agree() {
    for (m, t) in [delta3(), articulated(), loads(), stations_in_l(), joints()] {
        assert_same_structure(&m, &t);
    }
}

#[test]
fn joints_agree_and_move_with_their_parameter() {
    let j = joints();
    assert_eq!(j.1.joints.len(), 3);
    let a = check(&j, &[]).unwrap();
    let b = check(&j, &[("a", 0.55), ("kh", 40.0)]).unwrap();
    assert_eq!(a.n(), MODEL.n() + 3, "one coordinate per joint");
    assert!(max_abs_diff(&a.a, &b.a) > 0.0, "moving the hinge changes the border of A");
    // The moment M_c = 20 of the pitch joint is the constant load on jump(phi).
    assert!(a.f.contains(&20.0), "{:?}", a.f);
}

#[test]
fn defaults_agree_and_are_not_vacuous() {
    let model = &*MODEL;
    let s = check(&delta3(), &[]).unwrap();
    assert_eq!(s.n_lambda(), 3);
    assert!((0..3).all(|i| row_is_nonzero(&s.r1, i)), "delta-3 rows are all non-trivial");

    let s = check(&articulated(), &[("c_theta", 3.0)]).unwrap();
    assert_eq!(s.n_lambda(), 3);
    assert!(max_abs_diff(&s.c, &model.c(model.omega())) > 0.0, "springs change C~");
    assert!(max_abs_diff(&s.b, &model.b) > 0.0, "the pitch damper changes B~");
    assert!(!s.r2_is_zero(), "c_theta*dot(phi) is an R2 term");

    let s = check(&loads(), &[]).unwrap();
    assert_eq!(s.n_lambda(), 3);
    assert!(max_abs_diff(&s.a, &model.a) > 0.0, "masses change A~");
    assert!(max_abs_diff(&s.b, &model.b) > 0.0, "dampers change B~");
    assert!(s.f.iter().any(|&f| f != 0.0), "constant loads give f~");
    assert!(s.r.iter().any(|&r| r != 0.0), "constants give r");
    assert!(!s.r2_is_zero());
}

#[test]
fn include_constraints_equals_from_text_of_the_file() {
    let m = auxblade::include_constraints!("examples/constraints/delta3_hinge.aux");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/constraints/delta3_hinge.aux");
    let src = std::fs::read_to_string(path).unwrap();
    let t = ConstraintSet::from_text("delta3_hinge.aux", &src).unwrap();
    assert_eq!(m.params, t.params);
    assert_eq!(m.n_constraints(), t.n_constraints());
    let sets = (m, t);
    for d3 in [1.0f64, 30.0, 45.0, 75.0] {
        check(&sets, &[("d3", d3.to_radians())]).unwrap();
    }
    check(&sets, &[]).unwrap();
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.log10()..hi.log10()).prop_map(|e| 10f64.powf(e))
}

fn angle() -> impl Strategy<Value = f64> {
    (1e-6f64..80.0).prop_map(f64::to_radians)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn delta3_rows_agree(d3 in angle()) {
        check(&delta3(), &[("d3", d3)])?;
    }

    #[test]
    fn articulated_rows_agree(
        kz in log_uniform(1.0, 1e8), kb in log_uniform(1.0, 1e8), kt in log_uniform(1.0, 1e8),
        cz in 0.0f64..1e4, cb in 0.0f64..1e4, ct in 0.0f64..1e4,
    ) {
        check(&articulated(), &[
            ("k_zeta", kz), ("k_beta", kb), ("k_theta", kt),
            ("c_zeta", cz), ("c_beta", cb), ("c_theta", ct),
        ])?;
    }

    #[test]
    fn load_mass_and_station_rows_agree(
        k in log_uniform(1.0, 1e8), c in 0.0f64..1e4, mm in 0.0f64..50.0, d3 in angle(), a in 0.0f64..1.0,
    ) {
        check(&loads(), &[("k", k), ("c", c), ("mm", mm), ("d3", d3), ("a", a)])?;
    }
}

/// Stations may use L (`at x = 0.5*L:`); the rows must be those of the same
/// conditions at the numeric station.
#[test]
fn stations_in_blade_length_agree_and_match_numeric_stations() {
    let sl = check(&stations_in_l(), &[("a", 0.25)]).unwrap();
    let num = both!(
        r#"param k = 1e4
param c = 10
param mm = 2
param a = 0.3
at x = 3.7338:
  load on w = -k*w - c*dot(w) + 3
  mass mm on phi
  w'' + dot(v) * c / k = 0.001
at x = a*7.4676:
  spring k on phi'
at x = 7.4676:
  M_eta - k * w' = 0
"#
    );
    let sn = check(&num, &[("a", 0.25)]).unwrap();
    assert_systems(&sl, &sn).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn stations_in_blade_length_rows_agree(k in log_uniform(1.0, 1e8), c in 0.0f64..1e4, mm in 0.0f64..50.0, a in 0.0f64..1.0) {
        check(&stations_in_l(), &[("k", k), ("c", c), ("mm", mm), ("a", a)])?;
    }
}
