//! The paper's condition rows, written in the language, lower to exactly the
//! rows of Eqs. (22)–(24) and (30)–(37), up to each row's overall factor.
//! The expected rows are built here by hand from basis values at x = 0
//! (`Basis::eval`), not through the lowering or the recovery under test.
//!
//! Eq. (24) agrees with Eq. (21c) only with M_eta = −EI_flap·w_e,xx (the
//! paper's Eq. 11b prints the other sign): ⟨M6⟩ D1⁻¹D2 = ⟨EI FW''(0), tan δ3·GJ
//! Fφ'(0)⟩ is −1 × the row of `M_eta - M_x*tan(d3)`. With the cantilever
//! curvature shape functions, D1⁻¹D2 selects the cantilever coordinates.

use crate::common::*;
use auxblade::constraints::assemble::assemble;
use auxblade::model::basis::Field;
use auxblade::model::structural::StructuralModel;
use auxblade::Blade;

/// Row over q with `vals` (one per entry of series `f`) placed at its offset.
fn row(model: &StructuralModel, f: Field, vals: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; model.n()];
    let off = model.basis.offset(f);
    r[off..off + vals.len()].copy_from_slice(vals);
    r
}

fn eval(model: &StructuralModel, f: Field, order: usize) -> Vec<f64> {
    let mut v = vec![0.0; model.basis.len(f)];
    model.basis.eval(f, order, 0.0, &mut v).unwrap();
    v
}

fn add(a: &[f64], b: &[f64], kb: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + kb * y).collect()
}

/// `got` = c·`want` for some c ≠ 0, to 1e-12 relative.
#[track_caller]
fn assert_parallel(label: &str, got: &[f64], want: &[f64]) {
    let gw: f64 = got.iter().zip(want).map(|(a, b)| a * b).sum();
    let ww: f64 = want.iter().map(|b| b * b).sum();
    let c = gw / ww;
    assert!(c.abs() > 0.0, "{label}: zero row");
    let scale = got.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - c * w).abs() <= 1e-12 * scale, "{label}[{i}]: got {g}, want {} (factor {c})", c * w);
    }
}

fn r_rows(sys: &auxblade::constraints::assemble::System, which: usize) -> Vec<Vec<f64>> {
    let m = if which == 1 { &sys.r1 } else { &sys.r2 };
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

#[test]
fn delta3_hinge_rows_are_eqs_23_and_24() {
    let model = StructuralModel::new(&Blade::paper_sample());
    let set = text("examples/constraints/delta3_hinge.aux");
    let p0 = model.blade().props_at(0.0);
    for deg in [5.0f64, 30.0, 45.0, 60.0, 80.0] {
        let t = deg.to_radians().tan();
        let p = set.bind(&[("d3".into(), deg.to_radians())]).unwrap();
        let sys = assemble(&model, model.omega(), &set, &p).unwrap();
        let r1 = r_rows(&sys, 1);
        // Eq. (23c): v'(0) = 0.
        assert_parallel("Eq. 23c", &r1[0], &row(&model, Field::V, &eval(&model, Field::V, 1)));
        // Eq. (23d): w'(0) tan δ3 − φ(0) = 0.
        let want = add(
            &row(&model, Field::W, &eval(&model, Field::W, 1).iter().map(|v| v * t).collect::<Vec<_>>()),
            &row(&model, Field::Phi, &eval(&model, Field::Phi, 0)),
            -1.0,
        );
        assert_parallel(&format!("Eq. 23d at {deg}°"), &r1[1], &want);
        // Eq. (23e)/(24): ⟨M6⟩ D1⁻¹D2 = ⟨EI_flap FW''(0) ; tan δ3 GJ Fφ'(0)⟩.
        let m6 = add(
            &row(&model, Field::W, &eval(&model, Field::W, 2).iter().map(|v| p0.flap_stiffness * v).collect::<Vec<_>>()),
            &row(&model, Field::Phi, &eval(&model, Field::Phi, 1).iter().map(|v| t * p0.torsion_stiffness * v).collect::<Vec<_>>()),
            1.0,
        );
        assert_parallel(&format!("Eq. 24 at {deg}°"), &r1[2], &m6);
        assert!(r_rows(&sys, 2).iter().flatten().all(|&v| v == 0.0), "Eq. (26): R2 = 0");
    }
}

#[test]
fn articulated_rows_are_eqs_30_to_37() {
    let model = StructuralModel::new(&Blade::paper_sample());
    let set = text("examples/constraints/articulated.aux");
    let p0 = model.blade().props_at(0.0);
    for (kz, kb, kt, cz, cb, ct) in [(1e5, 1e4, 67787.0, 0.0, 0.0, 0.0), (0.0, 3e2, 1e6, 10.0, 250.0, 1.0), (1e9, 0.0, 1.0, 1e3, 0.0, 1e4)]
    {
        let sets: Vec<(String, f64)> = [("k_zeta", kz), ("k_beta", kb), ("k_theta", kt), ("c_zeta", cz), ("c_beta", cb), ("c_theta", ct)]
            .iter()
            .map(|(n, v)| (n.to_string(), *v))
            .collect();
        let p = set.bind(&sets).unwrap();
        let sys = assemble(&model, model.omega(), &set, &p).unwrap();
        let (r1, r2) = (r_rows(&sys, 1), r_rows(&sys, 2));
        let slope = |f: Field| row(&model, f, &eval(&model, f, 1)); // ⟨0, 1, 0…⟩ of Eq. (35)
        let phi0 = row(&model, Field::Phi, &eval(&model, Field::Phi, 0)); // ⟨1, 0…⟩
                                                                          // Eq. (31): ⟨M7..M9⟩ = G1 D1⁻¹D2 − G2, and Eq. (36)–(37) for R2.
        let g1v = row(&model, Field::V, &eval(&model, Field::V, 2).iter().map(|v| p0.lag_stiffness * v).collect::<Vec<_>>());
        let g1w = row(&model, Field::W, &eval(&model, Field::W, 2).iter().map(|v| p0.flap_stiffness * v).collect::<Vec<_>>());
        let g1p = row(&model, Field::Phi, &eval(&model, Field::Phi, 1).iter().map(|v| p0.torsion_stiffness * v).collect::<Vec<_>>());
        let cases = [(g1v, slope(Field::V), kz, cz), (g1w, slope(Field::W), kb, cb), (g1p, phi0.clone(), kt, ct)];
        for (i, (g1, s, k, c)) in cases.iter().enumerate() {
            // R1 row and R2 row of one condition share the overall factor.
            let want1 = add(g1, s, -k);
            let want2: Vec<f64> = s.iter().map(|v| -c * v).collect();
            let full_got: Vec<f64> = r1[i].iter().chain(&r2[i]).copied().collect();
            let full_want: Vec<f64> = want1.iter().chain(&want2).copied().collect();
            assert_parallel(&format!("Eq. 29{} row (k = {k}, c = {c})", ['b', 'c', 'd'][i]), &full_got, &full_want);
        }
        // Root loads (Eq. 16): C̃ = C + k s sᵀ, B̃ = B + c s sᵀ.
        let c = model.c(model.omega());
        for (s, k, cc) in [(slope(Field::V), kz, cz), (slope(Field::W), kb, cb), (phi0, kt, ct)] {
            let i = s.iter().position(|&v| v != 0.0).unwrap();
            assert!((sys.c[(i, i)] - c[(i, i)] - k * s[i] * s[i]).abs() <= 1e-9 * (1.0 + k), "C̃ rank-one at {i}");
            assert!((sys.b[(i, i)] - cc * s[i] * s[i]).abs() <= 1e-9 * (1.0 + cc), "B̃ rank-one at {i}");
        }
    }
}

#[test]
fn a_condition_times_a_constant_is_the_same_condition() {
    let model = StructuralModel::new(&Blade::paper_sample());
    let a = auxblade::ConstraintSet::from_text("a", "param d3 = 40 deg\nat x = 0:\n  w'*sin(d3) - phi*cos(d3) = 0\n").unwrap();
    let b = auxblade::ConstraintSet::from_text("b", "param d3 = 40 deg\nat x = 0:\n  -3.5*(w'*tan(d3) - phi) = 0\n").unwrap();
    let (pa, pb) = (a.bind(&[]).unwrap(), b.bind(&[]).unwrap());
    let ra = r_rows(&assemble(&model, model.omega(), &a, &pa).unwrap(), 1);
    let rb = r_rows(&assemble(&model, model.omega(), &b, &pb).unwrap(), 1);
    assert_parallel("scaled condition", &ra[0], &rb[0]);
    let sa = solve(&model, &a, &[]);
    let sb = solve(&model, &b, &[]);
    let f =
        |s: &auxblade::modal::Solution| -> Vec<f64> { s.modes.iter().map(|m| m.frequency_rad_s).filter(|&f| f > 0.0).take(6).collect() };
    assert_rel("same modes", &f(&sa), &f(&sb), 1e-10);
}
