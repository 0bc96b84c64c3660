//! Blade model against analytic references.
//!
//! Every expected value here is computed independently of the code under
//! test (closed-form beam/rod theory, published coefficients), never a
//! snapshot of the model's own output.

use auxblade::model::basis::{clamped_free_roots, Basis, Field, RigidTerm};
use auxblade::model::blade::{Blade, BladeError, BladeErrorKind, Coordinates, SectionProps, Sections, Station};
use auxblade::model::recovery::{Resultant, Strain};
use auxblade::model::structural::{gauss_legendre, StructuralModel};
use faer::{Mat, Side};
use std::f64::consts::PI;

// ---------------------------------------------------------------- helpers

/// Asserts `got[i] ≈ want[i]` with `|got − want| ≤ rel·max(|want|, floor)`,
/// naming the first mismatching index. Returns the worst relative error.
fn assert_close(what: &str, got: &[f64], want: &[f64], rel: f64, floor: f64) -> f64 {
    assert_eq!(got.len(), want.len(), "{what}: length mismatch");
    let mut worst: f64 = 0.0;
    for (i, (&g, &w)) in got.iter().zip(want).enumerate() {
        let scale = w.abs().max(floor);
        let err = (g - w).abs() / scale;
        assert!(err <= rel, "{what}: index {i}: got {g:.15e}, want {w:.15e}, rel err {err:.3e} > {rel:.1e}");
        worst = worst.max(err);
    }
    worst
}

fn sub(m: &Mat<f64>, idx: &[usize]) -> Mat<f64> {
    Mat::from_fn(idx.len(), idx.len(), |i, j| m[(idx[i], idx[j])])
}

/// Natural frequencies (rad/s, ascending) of `A q̈ + C q = 0` restricted to
/// `idx`: Cholesky `A = L Lᵀ`, then the eigenvalues of `L⁻¹ C L⁻ᵀ`.
fn frequencies(a: &Mat<f64>, c: &Mat<f64>, idx: &[usize]) -> Vec<f64> {
    let (a, c) = (sub(a, idx), sub(c, idx));
    let llt = a.llt(Side::Lower).expect("A must be positive definite");
    let l = llt.L();
    let mut x = c.clone();
    l.solve_lower_triangular_in_place(x.as_mut()); // L⁻¹ C
    let mut y = x.transpose().to_owned(); // C L⁻ᵀ
    l.solve_lower_triangular_in_place(y.as_mut()); // L⁻¹ C L⁻ᵀ
    let n = idx.len();
    let s = Mat::from_fn(n, n, |i, j| 0.5 * (y[(i, j)] + y[(j, i)]));
    let mut ev = s.self_adjoint_eigenvalues(Side::Lower).unwrap();
    ev.sort_by(|a, b| a.partial_cmp(b).unwrap());
    ev.into_iter().map(|l| l.max(0.0).sqrt()).collect()
}

/// β_nL by plain bisection on `cos z cosh z + 1` (independent of the crate).
fn roots_by_bisection(n: usize) -> Vec<f64> {
    (1..=n).map(|k| crate::common::bisect(|z: f64| z.cos() * z.cosh() + 1.0, (k as f64 - 1.0) * PI, k as f64 * PI)).collect()
}

fn paper_props() -> SectionProps {
    match Blade::paper_sample().sections {
        Sections::Uniform(p) => p,
        _ => unreachable!(),
    }
}

fn rpm_of(omega: f64) -> f64 {
    omega * 30.0 / PI
}

fn cantilever(basis: &Basis, f: Field) -> Vec<usize> {
    basis.cantilever_range(f).collect()
}

fn max_abs(m: &Mat<f64>) -> f64 {
    let mut s: f64 = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s = s.max(m[(i, j)].abs());
        }
    }
    s
}

// ---------------------------------------------------------------- basis

#[test]
fn clamped_free_roots_match_tables_and_equation() {
    let r = clamped_free_roots(5);
    let table = [1.875104, 4.694091, 7.854757, 10.995541, 14.137168];
    for (i, (&z, &t)) in r.iter().zip(&table).enumerate() {
        assert!((z - t).abs() < 1e-6, "root {i}: {z} vs {t}");
    }
    let indep = roots_by_bisection(30);
    let all = clamped_free_roots(30);
    assert_close("roots vs bisection", &all, &indep, 1e-13, 1.0);
    for (i, &z) in all.iter().enumerate() {
        // cos z cosh z = −1, in the scaled form (cosh grows like e^z).
        let resid = z.cos() + 1.0 / z.cosh();
        assert!(resid.abs() < 1e-13, "root {i}: residual {resid:e}");
    }
}

fn check_basis(n_modes: usize) {
    let l = 7.4676;
    let basis = Basis::new(Coordinates::uniform(n_modes + 1), l);
    let k = basis.cantilever_count(Field::W);
    assert_eq!(k, n_modes);
    let betas: Vec<f64> = roots_by_bisection(k).iter().map(|z| z / l).collect();
    let len = basis.len(Field::W);
    let rig = basis.rigid_count(Field::W);
    // Orthogonality ∫F_m F_n = L δ_mn, with 400 Gauss points.
    let (gx, gw) = gauss_legendre(400);
    let mut gram = vec![0.0; k * k];
    let mut buf = vec![0.0; len];
    for (&t, &w) in gx.iter().zip(&gw) {
        let x = 0.5 * l * (t + 1.0);
        basis.eval(Field::W, 0, x, &mut buf).unwrap();
        for m in 0..k {
            for n in 0..k {
                gram[m * k + n] += 0.5 * l * w * buf[rig + m] * buf[rig + n];
            }
        }
    }
    let want: Vec<f64> = (0..k * k).map(|i| if i / k == i % k { l } else { 0.0 }).collect();
    let worst = assert_close(&format!("gram {n_modes}"), &gram, &want, 1e-10, l);
    eprintln!("{n_modes} modes: worst orthogonality error {worst:.2e}");

    // F'''' = β⁴ F at interior points; boundary conditions.
    let mut d = [vec![0.0; len], vec![0.0; len], vec![0.0; len], vec![0.0; len], vec![0.0; len]];
    let mut worst: f64 = 0.0;
    for i in 0..=50 {
        let x = l * i as f64 / 50.0;
        for (o, di) in d.iter_mut().enumerate() {
            basis.eval(Field::W, o, x, di).unwrap();
        }
        let got: Vec<f64> = d[4][rig..].to_vec();
        let want: Vec<f64> = (0..k).map(|m| betas[m].powi(4) * d[0][rig + m]).collect();
        // Scale: β⁴ times the O(1) amplitude of F.
        for m in 0..k {
            let err = (got[m] - want[m]).abs() / (betas[m].powi(4) * 2.0);
            assert!(err < 1e-10, "F'''' mode {m} at x={x}: {} vs {}", got[m], want[m]);
            worst = worst.max(err);
        }
    }
    eprintln!("{n_modes} modes: worst F''''-β⁴F error {worst:.2e}");
    for (o, di) in d.iter_mut().enumerate().take(4) {
        basis.eval(Field::W, o, 0.0, di).unwrap();
    }
    for m in 0..k {
        assert!(d[0][rig + m].abs() < 1e-10, "F(0) mode {m}");
        assert!(d[1][rig + m].abs() < 1e-10 * betas[m], "F'(0) mode {m}");
    }
    for (o, di) in d.iter_mut().enumerate().take(4) {
        basis.eval(Field::W, o, l, di).unwrap();
    }
    for m in 0..k {
        assert!(d[2][rig + m].abs() < 1e-10 * betas[m].powi(2), "F''(L) mode {m}");
        assert!(d[3][rig + m].abs() < 1e-10 * betas[m].powi(3), "F'''(L) mode {m}");
        // Tip value of the normalised clamped-free mode is ±2.
        assert!((d[0][rig + m].abs() - 2.0).abs() < 1e-10, "|F(L)| mode {m}");
    }
}

#[test]
fn basis_20_modes() {
    check_basis(20);
}

#[test]
fn basis_30_modes() {
    check_basis(Coordinates::MAX_PER_SERIES - 1);
}

#[test]
fn torsion_and_rigid_shape_functions() {
    let l = 3.0;
    let c = Coordinates { lag: 3, flap: 3, torsion: 4, root_translation: true };
    let b = Basis::new(c, l);
    let mut row = vec![0.0; b.n()];
    let x = 1.1;
    b.field_row(Field::Phi, 1, x, &mut row).unwrap();
    let o = b.offset(Field::Phi);
    assert_eq!(row[o], 0.0);
    for lidx in 1..4 {
        let k = (2 * lidx - 1) as f64 * PI / (2.0 * l);
        assert!((row[o + lidx] - k * (k * x).cos()).abs() < 1e-14);
    }
    assert!(row[..o].iter().all(|&v| v == 0.0));
    b.field_row(Field::V, 0, x, &mut row).unwrap();
    assert_eq!(row[b.index_of_rigid(Field::V, RigidTerm::Constant).unwrap()], 1.0);
    assert_eq!(row[b.index_of_rigid(Field::V, RigidTerm::Linear).unwrap()], x);
    assert!(b.field_row(Field::Phi, 4, x, &mut row).is_err());
    assert!(b.field_row(Field::V, 5, x, &mut row).is_err());
}

// ---------------------------------------------------------------- matrices

#[test]
fn matrices_symmetric_and_mass_positive_definite() {
    for blade in [Blade::paper_sample(), Blade::from_path(std::path::Path::new("examples/blades/tabulated.toml")).unwrap()] {
        let m = StructuralModel::new(&blade);
        let c = m.c(m.omega());
        let n = m.n();
        for mat in [&m.a, &c, &m.c0, &m.c2] {
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(mat[(i, j)], mat[(j, i)], "asymmetric at ({i},{j})");
                }
            }
        }
        assert!(m.a.llt(Side::Lower).is_ok(), "A not positive definite");
        assert_eq!(max_abs(&m.b), 0.0);
        let mut out = Mat::zeros(n, n);
        m.c_into(m.omega(), &mut out);
        assert_eq!(out, c);
    }
}

#[test]
fn nonrotating_cantilever_frequencies() {
    let p = paper_props();
    let l = 7.4676f64;
    for count in [5, 20] {
        let blade = Blade::paper_sample().with_rpm(0.0).with_coordinates(Coordinates::uniform(count));
        let m = StructuralModel::new(&blade);
        let z = roots_by_bisection(count - 1);
        for (f, ei) in [(Field::W, p.flap_stiffness), (Field::V, p.lag_stiffness)] {
            let got = frequencies(&m.a, &m.c0, &cantilever(&m.basis, f));
            let want: Vec<f64> = z.iter().map(|z| z * z * (ei / (p.mass * l.powi(4))).sqrt()).collect();
            let w = assert_close(&format!("{f:?} cantilever, {count} coords"), &got, &want, 1e-6, 0.0);
            eprintln!("{f:?} {count} coords: worst rel err {w:.2e}");
        }
        let ip = p.chordwise_inertia + p.flapwise_inertia;
        let got = frequencies(&m.a, &m.c0, &cantilever(&m.basis, Field::Phi));
        let want: Vec<f64> = (1..count).map(|k| (2 * k - 1) as f64 * PI / (2.0 * l) * (p.torsion_stiffness / ip).sqrt()).collect();
        let w = assert_close(&format!("torsion, {count} coords"), &got, &want, 1e-6, 0.0);
        eprintln!("torsion {count} coords: worst rel err {w:.2e}");
    }
}

#[test]
fn rotating_hinged_flap_is_once_per_rev() {
    // Uniform blade, e = 0, flap hinge at the root: w = x is an exact mode
    // with ω = Ω (−(T w')' = mΩ²x balances the inertia at ω = Ω).
    let blade = Blade::paper_sample();
    let m = StructuralModel::new(&blade);
    let omega = m.omega();
    let mut idx = vec![m.basis.index_of_rigid(Field::W, RigidTerm::Linear).unwrap()];
    idx.extend(cantilever(&m.basis, Field::W));
    let got = frequencies(&m.a, &m.c(omega), &idx);
    let err = (got[0] - omega).abs() / omega;
    eprintln!("hinged flap: ω/Ω = {}, rel err {err:.2e}", got[0] / omega);
    assert!(err < 1e-8, "{} vs Ω = {omega}", got[0]);
}

#[test]
fn free_rigid_torsion_tennis_racquet() {
    // Rigid pitch of a free rod: ω = Ω √((I_c − I_f)/(I_c + I_f)).
    let p = paper_props();
    let blade = Blade::paper_sample();
    let m = StructuralModel::new(&blade);
    let omega = m.omega();
    let want = omega * ((p.chordwise_inertia - p.flapwise_inertia) / (p.chordwise_inertia + p.flapwise_inertia)).sqrt();
    let c = m.c(omega);
    let rigid = [m.basis.index_of_rigid(Field::Phi, RigidTerm::Constant).unwrap()];
    let got = frequencies(&m.a, &c, &rigid);
    assert_close("rigid torsion only", &got[..1], &[want], 1e-12, 0.0);
    let whole: Vec<usize> = m.basis.range(Field::Phi).collect();
    let got = frequencies(&m.a, &c, &whole);
    assert_close("whole free torsion series", &got[..1], &[want], 1e-10, 0.0);
}

/// Southwell coefficient of the first flap bending mode of a uniform
/// cantilever with zero hub offset: ω² = ω₀² + K Ω², K = 1.193 (Bramwell,
/// *Helicopter Dynamics*, 1976, table of Southwell coefficients; also quoted
/// in W. Johnson, *Helicopter Theory*, 1980, Ch. 9). Derivation: K is
/// dω²/d(Ω²) at Ω = 0, which first-order perturbation theory gives exactly as
/// ∫ (L² − x²)/2 · F₁'² dx / ∫ F₁² dx with the nonrotating mode F₁; a separate
/// trapezoid evaluation (200 000 panels, textbook cosh/cos form) gives
/// 1.19334. The linear law holds only for modest Ω/ω₀, so it is checked at
/// λ = Ω/√(EI/mL⁴) = 1 and 2, where the exact values of Hodges & Rutkowski
/// (AIAA J. 19(11), 1981, Table 1 — λ=1: 3.6816, λ=2: 4.1373, in units of
/// √(EI/mL⁴)) agree with it to better than 0.1%; those are asserted to 1e-3
/// as well. Lag: the −mΩ²v term shifts the same operator by −Ω², so
/// ω_lag² = ω₀² + (K − 1) Ω².
#[test]
fn rotating_cantilever_southwell() {
    const K: f64 = 1.193;
    let p = paper_props();
    let l = 7.4676f64;
    let z1 = roots_by_bisection(1)[0];
    for (f, ei, k) in [(Field::W, p.flap_stiffness, K), (Field::V, p.lag_stiffness, K - 1.0)] {
        let unit = (ei / (p.mass * l.powi(4))).sqrt();
        let w0 = z1 * z1 * unit;
        for (lambda, exact) in [(1.0, 3.6816), (2.0, 4.1373)] {
            let omega = lambda * unit;
            let blade = Blade::paper_sample().with_rpm(rpm_of(omega)).with_coordinates(Coordinates::uniform(10));
            let m = StructuralModel::new(&blade);
            let got = frequencies(&m.a, &m.c(omega), &cantilever(&m.basis, f))[0];
            let want = (w0 * w0 + k * omega * omega).sqrt();
            let err = (got - want).abs() / want;
            eprintln!("{f:?} λ={lambda}: ω = {got:.6}, Southwell {want:.6}, rel {err:.2e}");
            assert!(err < 5e-3, "{f:?} λ={lambda}: {got} vs Southwell {want}");
            if f == Field::W {
                let e2 = (got / unit - exact).abs() / exact;
                eprintln!("  vs Hodges-Rutkowski {exact}: rel {e2:.2e}");
                assert!(e2 < 1e-3);
            }
        }
    }
}

#[test]
fn tabulated_uniform_equals_uniform() {
    let uni = Blade::paper_sample().with_coordinates(Coordinates { lag: 8, flap: 7, torsion: 6, root_translation: true });
    let p = paper_props();
    let l = uni.length;
    let mut tab = uni.clone();
    tab.hub_radius = 0.4;
    let mut uni = uni;
    uni.hub_radius = 0.4;
    tab.sections = Sections::Tabulated([0.0, 0.3 * l, 0.55 * l, l].iter().map(|&x| Station { x, props: p }).collect());
    let (mu, mt) = (StructuralModel::new(&uni), StructuralModel::new(&tab));
    for (name, a, b) in [("A", &mu.a, &mt.a), ("C0", &mu.c0, &mt.c0), ("C2", &mu.c2, &mt.c2)] {
        let scale = max_abs(a);
        let n = a.nrows();
        let mut worst: f64 = 0.0;
        for i in 0..n {
            for j in 0..n {
                let e = (a[(i, j)] - b[(i, j)]).abs() / scale;
                assert!(e <= 1e-12, "{name}[{i},{j}]: {} vs {}", a[(i, j)], b[(i, j)]);
                worst = worst.max(e);
            }
        }
        eprintln!("tabulated vs uniform {name}: worst {worst:.2e}");
    }
}

/// A linear taper `p(x) = p0 + (p1 − p0) x / L`, exact at every station.
fn taper(p0: SectionProps, x: f64, l: f64) -> SectionProps {
    let t = x / l;
    SectionProps {
        flap_stiffness: p0.flap_stiffness * (1.0 - 0.5 * t),
        lag_stiffness: p0.lag_stiffness * (1.0 - 0.4 * t),
        torsion_stiffness: p0.torsion_stiffness * (1.0 - 0.3 * t),
        mass: p0.mass * (1.0 - 0.35 * t),
        chordwise_inertia: p0.chordwise_inertia * (1.0 - 0.25 * t),
        flapwise_inertia: p0.flapwise_inertia * (1.0 - 0.2 * t),
        ..p0
    }
}

#[test]
fn many_stations_describe_the_same_taper_as_three() {
    // Model assembly bisects for each quadrature point's interval (a linear
    // scan is quadratic in the station count: 5 s at 16 000 stations against
    // 0.8 s, measured by hand with the release binary, not asserted here). A
    // linear taper given by 3 stations or by 4 001 is the same function, so the
    // interpolated properties agree at arbitrary points and the matrices agree
    // to quadrature accuracy.
    let base = Blade::paper_sample().with_coordinates(Coordinates { lag: 6, flap: 6, torsion: 5, root_translation: false });
    let (l, p0) = (base.length, paper_props());
    let tabulated = |n: usize| {
        let mut b = base.clone();
        b.sections = Sections::Tabulated(
            (0..n)
                .map(|i| {
                    let x = if i + 1 == n { l } else { l * i as f64 / (n - 1) as f64 };
                    Station { x, props: taper(p0, x, l) }
                })
                .collect(),
        );
        b
    };
    let (few, many) = (tabulated(3), tabulated(4001));
    for k in 0..=997 {
        let x = l * (k as f64 * 0.618_033_988_749).fract();
        let (got, want) = (many.props_at(x), taper(p0, x, l));
        for (g, w, name) in [
            (got.flap_stiffness, want.flap_stiffness, "EI_flap"),
            (got.lag_stiffness, want.lag_stiffness, "EI_lag"),
            (got.torsion_stiffness, want.torsion_stiffness, "GJ"),
            (got.mass, want.mass, "m"),
            (got.chordwise_inertia, want.chordwise_inertia, "MI_yy"),
            (got.flapwise_inertia, want.flapwise_inertia, "MI_zz"),
        ] {
            assert!((g - w).abs() <= 1e-12 * w.abs(), "{name} at x = {x}: {g} vs {w}");
        }
    }
    let (mf, mm) = (StructuralModel::new(&few), StructuralModel::new(&many));
    for (name, a, b) in [("A", &mf.a, &mm.a), ("C0", &mf.c0, &mm.c0), ("C2", &mf.c2, &mm.c2)] {
        // Entries that cancel to ~0 (the rigid-lag C2 term) against a fraction of the scale.
        let floor = 1e-4 * max_abs(a);
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                let s = (a[(i, i)].abs() * a[(j, j)].abs()).sqrt().max(floor);
                let e = (a[(i, j)] - b[(i, j)]).abs() / s;
                assert!(e < 1e-9, "{name}[{i},{j}]: 3 stations {} vs 4001 stations {} (rel {e:e})", a[(i, j)], b[(i, j)]);
            }
        }
    }
}

#[test]
fn quadrature_converged_at_30_modes() {
    // Doubling the points must not change the 30-mode matrices: compare the
    // 1-interval model with a 5-interval tabulated copy (5× the points).
    let c = Coordinates::uniform(Coordinates::MAX_PER_SERIES);
    let uni = Blade::paper_sample().with_coordinates(c);
    let p = paper_props();
    let mut tab = uni.clone();
    tab.sections = Sections::Tabulated((0..=5).map(|i| Station { x: uni.length * i as f64 / 5.0, props: p }).collect());
    let (mu, mt) = (StructuralModel::new(&uni), StructuralModel::new(&tab));
    for (name, a, b) in [("A", &mu.a, &mt.a), ("C0", &mu.c0, &mt.c0), ("C2", &mu.c2, &mt.c2)] {
        let n = a.nrows();
        // Entries that cancel to ~0 (e.g. the rigid-lag C2 term ∫T̂ − ∫m x² = 0)
        // are measured against a fraction of the matrix scale instead.
        let floor = 1e-4 * max_abs(a);
        let mut worst: f64 = 0.0;
        for i in 0..n {
            for j in 0..n {
                // Entry-wise, relative to the diagonal scale of that entry.
                let s = (a[(i, i)].abs() * a[(j, j)].abs()).sqrt().max(floor);
                let e = (a[(i, j)] - b[(i, j)]).abs() / s;
                assert!(e < 1e-11, "{name}[{i},{j}] rel {e:e}");
                worst = worst.max(e);
            }
        }
        eprintln!("30 modes, 1 vs 5 intervals {name}: worst {worst:.2e}");
    }
}

// ---------------------------------------------------------------- recovery

#[test]
fn root_flap_moment_row() {
    // M_η(0) = −EI_flap w_e,xx(0); for the cantilever function F_k the root
    // curvature is F''_k(0) = 2 (β_kL)²/L² (from cosh − cos − σ(sinh − sin)
    // with ∫F² = L: F'' = β²(cosh + cos − σ(sinh + sin)), at 0: 2β²).
    let p = paper_props();
    let m = StructuralModel::new(&Blade::paper_sample());
    let l = m.blade().length;
    let mut row = vec![0.0; m.n()];
    m.resultant_row(Resultant::MEta, 0.0, &mut row);
    let z = roots_by_bisection(m.basis.cantilever_count(Field::W));
    let mut want = vec![0.0; m.n()];
    for (k, i) in m.basis.cantilever_range(Field::W).enumerate() {
        want[i] = -p.flap_stiffness * 2.0 * z[k] * z[k] / (l * l);
    }
    let scale = p.flap_stiffness * z[z.len() - 1].powi(2) / (l * l);
    assert_close("M_eta(0) row", &row, &want, 1e-9, scale);

    // M_ζ and M_x rows at mid-span against v'' and GJ φ'.
    let x = 0.37 * l;
    m.resultant_row(Resultant::MZeta, x, &mut row);
    let mut d = vec![0.0; m.n()];
    m.field_row(Field::V, 2, x, &mut d).unwrap();
    let want: Vec<f64> = d.iter().map(|v| p.lag_stiffness * v).collect();
    let s = max_abs(&Mat::from_fn(1, want.len(), |_, j| want[j]));
    assert_close("M_zeta row", &row, &want, 1e-9, s);
    m.resultant_row(Resultant::MX, x, &mut row);
    m.field_row(Field::Phi, 1, x, &mut d).unwrap();
    let want: Vec<f64> = d.iter().map(|v| p.torsion_stiffness * v).collect();
    let s = max_abs(&Mat::from_fn(1, want.len(), |_, j| want[j]));
    assert_close("M_x row", &row, &want, 1e-9, s);
    // Strains ignore the rigid terms.
    m.strain_row(Strain::WCurvature, x, &mut row);
    let lin = m.basis.index_of_rigid(Field::W, RigidTerm::Linear).unwrap();
    assert_eq!(row[lin], 0.0);
}

// ---------------------------------------------------------------- TOML

const PAPER: &str = include_str!("../../examples/blades/paper.toml");

#[test]
fn paper_toml_is_paper_sample() {
    assert_eq!(Blade::from_toml_str(PAPER).unwrap(), Blade::paper_sample());
    let t = Blade::from_path(std::path::Path::new("examples/blades/tabulated.toml")).unwrap();
    match &t.sections {
        Sections::Tabulated(st) => {
            assert_eq!(st.len(), 3);
            assert_eq!(st[2].x, t.length);
        }
        _ => panic!("expected stations"),
    }
    let s = t.symbols_at(1.0);
    assert!((s.m - 16.5).abs() < 1e-12 && s.l == t.length);
}

#[test]
fn defaults() {
    let src = "length = 2\nrotor_speed_rpm = 0\n[section]\nflap_stiffness = 1\nlag_stiffness = 1\ntorsion_stiffness = 1\nmass = 1\nchordwise_inertia = 1\nflapwise_inertia = 1\n";
    let b = Blade::from_toml_str(src).unwrap();
    assert_eq!(b.coordinates, Coordinates::paper());
    assert_eq!(b.hub_radius, 0.0);
}

/// 1-based line of the first occurrence of `needle` in `src`.
fn line_of(src: &str, needle: &str) -> usize {
    let pos = src.find(needle).unwrap_or_else(|| panic!("needle {needle:?} not in source"));
    src[..pos].matches('\n').count() + 1
}

fn expect_err(src: &str, kind: BladeErrorKind, key: &str, needle: &str) -> BladeError {
    let e = Blade::from_toml_str(src).expect_err("should fail");
    assert_eq!(e.kind, kind, "{e}");
    assert_eq!(e.key, key, "{e}");
    let line = line_of(src, needle);
    assert_eq!(e.line as usize, line, "{e}");
    assert!(e.to_string().starts_with(&format!("{line}:")), "{e}");
    let span = e.span.clone().expect("span");
    assert!(span.start <= src.len());
    e
}

#[test]
fn toml_errors_are_located() {
    let sub = |from: &str, to: &str| {
        assert!(PAPER.contains(from), "{from}");
        PAPER.replacen(from, to, 1)
    };
    // Syntax.
    let s = sub("rotor_speed_rpm = 286", "rotor_speed_rpm = = 286");
    expect_err(&s, BladeErrorKind::Syntax, "", "rotor_speed_rpm = =");
    // Unknown keys.
    let s = sub("mass = 14.341", "mass = 14.341\nmasss = 1.0");
    let e = expect_err(&s, BladeErrorKind::UnknownKey, "section.masss", "masss");
    assert!(e.message.contains("masss"));
    let s = sub("hub_radius = 0.0", "hub_radius = 0.0\ntwist = 3");
    expect_err(&s, BladeErrorKind::UnknownKey, "twist", "twist = 3");
    let s = sub("torsion = 5", "torsion = 5\nextension = 1");
    expect_err(&s, BladeErrorKind::UnknownKey, "coordinates.extension", "extension");
    // Missing keys.
    let s = sub("mass = 14.341", "");
    expect_err(&s, BladeErrorKind::MissingKey, "section.mass", "[section]");
    let s = sub("length = 7.4676", "");
    let e = Blade::from_toml_str(&s).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::MissingKey, "length", 1));
    // Non-finite.
    let s = sub("mass = 14.341", "mass = nan");
    expect_err(&s, BladeErrorKind::NonFinite, "section.mass", "mass = nan");
    let s = sub("length = 7.4676", "length = inf");
    expect_err(&s, BladeErrorKind::NonFinite, "length", "length = inf");
    // Ranges.
    let s = sub("lag_stiffness = 1.7506e6", "lag_stiffness = -1.0");
    expect_err(&s, BladeErrorKind::OutOfRange, "section.lag_stiffness", "lag_stiffness = -1");
    let s = sub("flapwise_inertia = 0.00842", "flapwise_inertia = 0");
    expect_err(&s, BladeErrorKind::OutOfRange, "section.flapwise_inertia", "flapwise_inertia = 0");
    let s = sub("length = 7.4676", "length = 0.0");
    expect_err(&s, BladeErrorKind::OutOfRange, "length", "length = 0.0");
    let s = sub("rotor_speed_rpm = 286", "rotor_speed_rpm = -1");
    expect_err(&s, BladeErrorKind::OutOfRange, "rotor_speed_rpm", "rotor_speed_rpm = -1");
    let s = sub("hub_radius = 0.0", "hub_radius = -0.5");
    expect_err(&s, BladeErrorKind::OutOfRange, "hub_radius", "hub_radius = -0.5");
    let s = sub("mass = 14.341", "mass = \"heavy\"");
    expect_err(&s, BladeErrorKind::WrongType, "section.mass", "mass = \"heavy\"");
    // Inertia order: rejected, with a hint.
    let s = sub("chordwise_inertia = 0.17682", "chordwise_inertia = 0.001");
    let e = expect_err(&s, BladeErrorKind::InertiaOrder, "section.chordwise_inertia", "chordwise_inertia = 0.001");
    assert!(e.hint.as_deref().unwrap().contains("propeller"));
    // Coordinate counts.
    let s = sub("lag = 5", "lag = 0");
    expect_err(&s, BladeErrorKind::OutOfRange, "coordinates.lag", "lag = 0");
    let s = sub("flap = 5", "flap = 121");
    expect_err(&s, BladeErrorKind::OutOfRange, "coordinates.flap", "flap = 121");
    let s = sub("root_translation = false", "root_translation = 1");
    expect_err(&s, BladeErrorKind::WrongType, "coordinates.root_translation", "root_translation = 1");
    // Structural damping: ratios of critical, not percent.
    let damped = format!("{PAPER}\n[structural_damping]\nflap = [0.01, 0.005]\nedge = [0.02]\n");
    let b = Blade::from_toml_str(&damped).unwrap();
    assert_eq!((b.structural_damping.flap.as_slice(), b.structural_damping.edge.as_slice()), ([0.01, 0.005].as_slice(), [0.02].as_slice()));
    let back = Blade::from_toml_str(&auxblade::model::io::to_toml(&b, "paper")).unwrap();
    assert_eq!(back.structural_damping, b.structural_damping);
    let e = expect_err(&damped.replace("[0.02]", "[2.0]"), BladeErrorKind::OutOfRange, "structural_damping.edge", "2.0");
    assert!(e.message.contains("not percent"), "{e}");
    expect_err(&damped.replace("[0.02]", "0.02"), BladeErrorKind::WrongType, "structural_damping.edge", "edge = 0.02");
    expect_err(&damped.replace("edge =", "lag ="), BladeErrorKind::UnknownKey, "structural_damping.lag", "lag = [0.02]");
}

#[test]
fn toml_station_errors() {
    let tab = include_str!("../../examples/blades/tabulated.toml");
    let sub = |from: &str, to: &str| {
        assert!(tab.contains(from), "{from}");
        tab.replacen(from, to, 1)
    };
    // Not increasing.
    let s = sub("x = 2.0", "x = 0.0");
    expect_err(&s, BladeErrorKind::Stations, "station[1].x", "x = 0.0\nflap_stiffness = 9.0e4");
    // Not covering [0, L].
    let s = sub("x = 7.4676", "x = 7.0");
    expect_err(&s, BladeErrorKind::Stations, "station[2].x", "x = 7.0");
    let s = sub("x = 0.0", "x = 0.1");
    expect_err(&s, BladeErrorKind::Stations, "station[0].x", "x = 0.1");
    // Within 1e-9 L is accepted and snapped.
    let s = sub("x = 7.4676", "x = 7.46760000001");
    let b = Blade::from_toml_str(&s).unwrap();
    let Sections::Tabulated(st) = &b.sections else { panic!() };
    assert_eq!(st[2].x, b.length);
    // Unknown and missing keys inside a station.
    let s = sub("mass = 15.0", "mass = 15.0\ndensity = 3");
    expect_err(&s, BladeErrorKind::UnknownKey, "station[1].density", "density");
    let s = sub("x = 2.0\n", "");
    let e = Blade::from_toml_str(&s).unwrap_err();
    assert_eq!((e.kind, e.key.as_str()), (BladeErrorKind::MissingKey, "station[1].x"), "{e}");
    // Blamed on the second `[[station]]` header.
    let second = s.match_indices("[[station]]").nth(1).unwrap().0;
    assert_eq!(e.line as usize, s[..second].matches('\n').count() + 1, "{e}");
    let s = sub("mass = 15.0", "mass = -15.0");
    expect_err(&s, BladeErrorKind::OutOfRange, "station[1].mass", "mass = -15.0");
    // An axial stiffness with the tension centre off the shear centre: the
    // blade stretches, and every station needs it.
    let stretch =
        |s: &str| s.replace("flapwise_inertia = 0.011", "flapwise_inertia = 0.011\ntension_centre_offset = 0.02\naxial_stiffness = 3e8");
    let s = stretch(&sub("mass = 15.0", "mass = 15.0\naxial_stiffness = 2e8"));
    let e = expect_err(&s, BladeErrorKind::Stations, "station[2].axial_stiffness", "[[station]]\nx = 7.4676");
    assert!(e.message.contains("every station"), "{e}");
    let s = stretch(&sub("mass = 15.0", "mass = 15.0\naxial_stiffness = -2e8"));
    expect_err(&s, BladeErrorKind::OutOfRange, "station[1].axial_stiffness", "axial_stiffness = -2e8");
    // Given everywhere, it is read and the model gets the axial family.
    let s = stretch(&sub("mass = 15.0", "mass = 15.0\naxial_stiffness = 2e8").replace("mass = 12.0", "mass = 12.0\naxial_stiffness = 1e8"));
    let b = Blade::from_toml_str(&s).unwrap();
    assert!(b.has_axial_field());
    let m = StructuralModel::new(&b);
    let dofs = m.dofs();
    let axial = dofs.families().iter().find(|d| d.family == auxblade::modal::Family::Axial).expect("an axial family");
    assert_eq!(axial.range.len(), b.coordinates.lag);
    assert_eq!(dofs.coordinate_names()[axial.range.start], "q_u1");
    // Without the offset the axial stiffness is not used.
    let s = sub("mass = 15.0", "mass = 15.0\naxial_stiffness = 2e8");
    assert!(!Blade::from_toml_str(&s).unwrap().has_axial_field());
}

#[test]
fn odd_toml_never_panics() {
    let head = "length = 2\nrotor_speed_rpm = 10\n";
    for tail in [
        "section = 3\n",
        "station = [1, 2]\n",
        "station = []\n",
        "[[section]]\nmass = 1\n",
        "when = 1979-05-27T07:32:00Z\n",
        "[section]\nmass = 1979-05-27\n",
        "[section]\nmass = [1]\n",
        "[coordinates]\nlag = 99999999999999999\n",
        "[coordinates]\nlag = -3\n",
        "[[station]]\nx = 0\n",
        "",
    ] {
        let src = format!("{head}{tail}");
        let e = Blade::from_toml_str(&src).expect_err(&src);
        assert!(e.line >= 1, "{src}: {e}");
        assert!(e.span.as_ref().is_some_and(|s| s.end <= src.len()), "{src}: {e}");
    }
    let e = Blade::from_path(std::path::Path::new("no/such/blade.toml")).unwrap_err();
    assert_eq!(e.kind, BladeErrorKind::Io);
}

#[test]
fn the_basis_keeps_converging_past_30_on_a_tapered_blade() {
    // The basis keeps converging past 30 functions per series. On the tapered
    // example blade, against the FE model at 400 elements, the first three
    // flap modes are 1.1e-6 off at 30 and 3.5e-8 at 60 (the series weighted
    // by the flexibility; the smooth series: 5e-7 and 2e-8).
    use auxblade_reference::fe::{fe_modes, Family as FeFamily, FeRoot};
    let tab = Blade::from_path(std::path::Path::new("examples/blades/tabulated.toml")).unwrap();
    let fe = fe_modes(&tab, &FeRoot::clamped(), 400).unwrap();
    let fe_flap: Vec<f64> = fe.family_modes(FeFamily::Flap).iter().take(3).map(|x| x.omega).collect();
    let set = auxblade::ConstraintSet::from_text("c.aux", "at x = 0:\n  v' = 0; w' = 0; phi = 0\n").unwrap();
    let worst = |n: usize| {
        let m = StructuralModel::new(&tab.with_coordinates(Coordinates::uniform(n)));
        let sys = auxblade::constraints::assemble::assemble(&m, m.omega(), &set, &set.bind(&[]).unwrap()).unwrap();
        let sol = auxblade::modal::solve(&sys, &m.dofs(), &auxblade::modal::Options::default()).unwrap();
        let ours: Vec<f64> =
            sol.modes.iter().filter(|x| x.dominant == auxblade::modal::Family::Flap).take(3).map(|x| x.frequency_rad_s).collect();
        ours.iter().zip(&fe_flap).map(|(a, b)| (a - b).abs() / b).fold(0.0, f64::max)
    };
    let (e30, e60) = (worst(30), worst(60));
    eprintln!("tapered blade, worst of flap 1-3 against FE: {e30:.1e} at 30, {e60:.1e} at 60 per series");
    assert_eq!(Coordinates::MAX_PER_SERIES, 120);
    assert!(e30 < 2e-6 && e60 < 5e-8 && e60 < e30 / 10.0, "{e30:e} → {e60:e}");
}

/// A model moved to another rotor speed (`StructuralModel::at_speed`, what
/// `Study::rebind` and the sweep's accuracy check use) is the model built at
/// that speed, bit for bit: A, B, C0, C2 and the recovery do not depend on Ω.
#[test]
fn a_model_at_another_speed_is_the_model_built_there() {
    use auxblade::model::io::{read_blade, ReadOptions};
    let nrel = read_blade(std::path::Path::new("tests/data/nrel5mw/01_nrel5mw_land_blade.bmi"), &ReadOptions::default()).unwrap().blade;
    for (blade, rpm) in [(Blade::paper_sample(), 120.0), (nrel, 7.0)] {
        let there = blade.with_rpm(rpm);
        let (moved, built) = (StructuralModel::new(&blade).at_speed(&there), StructuralModel::new(&there));
        assert_eq!(moved.omega().to_bits(), built.omega().to_bits());
        for (m, b) in [(&moved.a, &built.a), (&moved.b, &built.b), (&moved.c0, &built.c0), (&moved.c2, &built.c2)] {
            assert!(m.nrows() == b.nrows() && (0..m.nrows()).all(|i| (0..m.ncols()).all(|j| m[(i, j)].to_bits() == b[(i, j)].to_bits())));
        }
        assert_eq!(moved.c(moved.omega()), built.c(built.omega()));
    }
}
