//! Sets built by `constraint!` need no text front end at run time: this file
//! uses no `from_text`. CI runs it with default features (the macro path is
//! the same code either way: only `from_text` and `Probe::new` are behind
//! `text`); without them, by hand, as scripts/test explains:
//! `cargo test -p auxblade --no-default-features --test it`.
//!
//! Expected rows are built independently from the basis rows
//! (`model.field_row`) and closed-form coefficients.

use auxblade::constraints::assemble::assemble;
use auxblade::model::basis::Field;
use auxblade::model::structural::StructuralModel;
use auxblade::Blade;
use std::sync::LazyLock;

static MODEL: LazyLock<StructuralModel> = LazyLock::new(|| StructuralModel::new(&Blade::paper_sample()));

fn row(f: Field, x_order: usize, x: f64) -> Vec<f64> {
    let mut r = vec![0.0; MODEL.n()];
    MODEL.field_row(f, x_order, x, &mut r).unwrap();
    assert!(r.iter().any(|&v| v != 0.0), "{f:?}^({x_order}) row at x = {x} is zero");
    r
}

fn assert_close(what: &str, got: f64, want: f64, scale: f64) {
    assert!((got - want).abs() <= 1e-13 * scale, "{what}: got {got:e}, want {want:e} (scale {scale:e})");
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

#[test]
fn delta3_row_is_tan_d3_times_w_prime_minus_phi() {
    let set = auxblade::constraint!(
        r#"param d3 = 30 deg
at x = 0: w' * tan(d3) - phi = 0"#
    );
    assert_eq!(set.n_constraints(), 1);
    let model = &*MODEL;
    let n = model.n();
    let wp = row(Field::W, 1, 0.0);
    let phi = row(Field::Phi, 0, 0.0);
    // tan 30° = 1/√3, tan 60° = √3.
    for (params, t) in [(set.bind(&[]).unwrap(), 1.0 / 3f64.sqrt()), (set.bind(&[("d3".into(), 60f64.to_radians())]).unwrap(), 3f64.sqrt())]
    {
        let s = assemble(model, model.omega(), &set, &params).unwrap();
        assert_eq!((s.r1.nrows(), s.r1.ncols()), (1, n));
        let scale = max_abs(&wp) * t + max_abs(&phi);
        for j in 0..n {
            assert_close(&format!("R1[0,{j}]"), s.r1[(0, j)], t * wp[j] - phi[j], scale);
        }
        assert!(s.r2_is_zero());
        assert_eq!(s.r, [0.0]);
        // A constraint leaves the structural matrices alone.
        let c = model.c(model.omega());
        for i in 0..n {
            for j in 0..n {
                assert_eq!(s.a[(i, j)], model.a[(i, j)]);
                assert_eq!(s.b[(i, j)], model.b[(i, j)]);
                assert_eq!(s.c[(i, j)], c[(i, j)]);
            }
        }
        assert!(s.f.iter().all(|&f| f == 0.0));
    }
}

#[test]
fn velocity_terms_constants_stations_and_loads() {
    // 7.4676 m is the sample blade's length.
    let set = auxblade::constraint!(
        r#"param k = 5e3
param mm = 2
at x = 3.7338:
  v + 2*dot(w) = 3
at x = 7.4676:
  spring k on phi'
  mass mm on w
  load on v' = 7
"#
    );
    assert_eq!(set.n_constraints(), 1);
    let model = &*MODEL;
    let n = model.n();
    let l = Blade::paper_sample().length;
    let params = set.bind(&[]).unwrap();
    let s = assemble(model, model.omega(), &set, &params).unwrap();

    // v + 2·v̇... : R1 = row of v at L/2, R2 = 2·row of w at L/2, r = 3.
    let v_mid = row(Field::V, 0, 0.5 * l);
    let w_mid = row(Field::W, 0, 0.5 * l);
    for j in 0..n {
        assert_close("R1", s.r1[(0, j)], v_mid[j], max_abs(&v_mid));
        assert_close("R2", s.r2[(0, j)], 2.0 * w_mid[j], 2.0 * max_abs(&w_mid));
    }
    assert_eq!(s.r, [3.0]);

    // spring k on phi' at L: C~ = C + k s sᵀ; mass mm on w at L: A~ = A + mm g gᵀ
    // and, a point mass in rotation, C~ += Ω² mm (e + L) G_w(L) (its tension
    // inboard; G_w is checked against Bir's table and the FE model in
    // point_mass.rs); load on v' = 7: f~ = 7 · (row of v' at L).
    let sp = row(Field::Phi, 1, l);
    let g = row(Field::W, 0, l);
    let h = row(Field::V, 1, l);
    let mut c = model.c(model.omega());
    let gram = model.slope_gram(Field::W, l);
    let pull = model.omega().powi(2) * 2.0 * (model.blade().hub_radius + l);
    for i in 0..n {
        for j in 0..n {
            c[(i, j)] += pull * gram[i * n + j];
        }
    }
    let (cs, as_) = (max_abs(&sp).powi(2) * 5e3, max_abs(&g).powi(2) * 2.0);
    for i in 0..n {
        for j in 0..n {
            let cscale = c[(i, j)].abs() + cs;
            assert_close(&format!("C~[{i},{j}]"), s.c[(i, j)], c[(i, j)] + 5e3 * sp[i] * sp[j], cscale);
            let ascale = model.a[(i, j)].abs() + as_;
            assert_close(&format!("A~[{i},{j}]"), s.a[(i, j)], model.a[(i, j)] + 2.0 * g[i] * g[j], ascale);
            assert_eq!(s.b[(i, j)], model.b[(i, j)]);
        }
        assert_close(&format!("f~[{i}]"), s.f[i], 7.0 * h[i], 7.0 * max_abs(&h));
    }
    assert!(cs > 0.0 && as_ > 0.0);
}

#[test]
fn station_written_with_blade_length() {
    let set = auxblade::constraint!(
        r#"param a = 0.25
at x = 0.5*L: w' = 0
at x = a*L: phi = 0"#
    );
    let model = &*MODEL;
    let l = Blade::paper_sample().length;
    let s = assemble(model, model.omega(), &set, &set.bind(&[]).unwrap()).unwrap();
    let (wp, phi) = (row(Field::W, 1, 0.5 * l), row(Field::Phi, 0, 0.25 * l));
    for j in 0..model.n() {
        assert_close("R1[0]", s.r1[(0, j)], wp[j], max_abs(&wp));
        assert_close("R1[1]", s.r1[(1, j)], phi[j], max_abs(&phi));
    }
}
