//! The three solution paths of the constrained eigenproblem give the same
//! finite spectrum: the allocation-free kernel (Auto, undamped), faer's
//! null-space reduction, and the full Eq. (28) pencil by QZ. Each is also
//! checked by its residual on the unscaled pencil.

use crate::common::*;
use auxblade::modal::{Method, Options};
use auxblade::Blade;

fn freqs(sol: &auxblade::modal::Solution, count: usize) -> Vec<f64> {
    sol.modes.iter().filter(|m| m.frequency_rad_s > 1e-3).take(count).map(|m| m.frequency_rad_s).collect()
}

#[test]
fn methods_agree_on_the_paper_cases() {
    let m = model(&Blade::paper_sample());
    for (file, sets) in [
        ("examples/constraints/delta3_hinge.aux", vec![("d3", 0.3)]),
        ("examples/constraints/delta3_sincos.aux", vec![("d3", 1.5)]),
        ("examples/constraints/articulated.aux", vec![("k_beta", 3e3)]),
    ] {
        let set = text(file);
        let mut all = Vec::new();
        for method in [Method::Auto, Method::NullSpace, Method::Pencil] {
            let sol = solve_with(&m, &set, &sets, &Options { method, ..Options::default() });
            for mode in &sol.modes {
                assert!(mode.residual <= 1e-10, "{file} {method:?}: residual {}", mode.residual);
            }
            all.push(freqs(&sol, 10));
        }
        assert_rel(&format!("{file}: kernel vs faer null space"), &all[0], &all[1], 1e-10);
        assert_rel(&format!("{file}: kernel vs pencil QZ"), &all[0], &all[2], 1e-9);
    }
}

#[test]
fn damped_root_loads_agree_between_companion_and_pencil() {
    // Dampers as root loads only (R2 = 0, B̃ ≠ 0): the null-space companion
    // form and the full pencil must agree, real and imaginary parts.
    let m = model(&Blade::paper_sample());
    let src = "param c = 300\nat x = 0:\n  v' = 0\n  damper c on w'\n  damper c on phi; spring 5e4 on phi\n";
    let set = auxblade::ConstraintSet::from_text("damped", src).unwrap();
    let a = solve_with(&m, &set, &[], &Options { method: Method::NullSpace, ..Options::default() });
    let b = solve_with(&m, &set, &[], &Options { method: Method::Pencil, ..Options::default() });
    let pick = |s: &auxblade::modal::Solution| -> Vec<[f64; 2]> {
        s.modes.iter().filter(|m| m.eigenvalue[1] > 1.0).take(8).map(|m| m.eigenvalue).collect()
    };
    let (pa, pb) = (pick(&a), pick(&b));
    assert!(pa.iter().any(|e| e[0] < -1e-3), "damping must show: {pa:?}");
    for (x, y) in pa.iter().zip(&pb) {
        let d = ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)).sqrt();
        assert!(d <= 1e-8 * (x[0].hypot(x[1])), "{x:?} vs {y:?}");
    }
}

/// Finite eigenvalues of a solution, both of each pair, sorted (Im, Re).
fn spectrum(sol: &auxblade::modal::Solution) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = sol.modes.iter().map(|m| m.eigenvalue).collect();
    v.sort_by(|a, b| a[1].total_cmp(&b[1]).then(a[0].total_cmp(&b[0])));
    v
}

/// Every eigenvalue of `got` within `tol`·|s| of its counterpart in `want`.
fn assert_spectra(label: &str, got: &[[f64; 2]], want: &[[f64; 2]], tol: f64) {
    assert_eq!(got.len(), want.len(), "{label}: {} vs {} modes\n{got:?}\n{want:?}", got.len(), want.len());
    for (i, (x, y)) in got.iter().zip(want).enumerate() {
        let d = (x[0] - y[0]).hypot(x[1] - y[1]);
        assert!(d <= tol * y[0].hypot(y[1]).max(1.0), "{label}: mode {i}: {x:?} vs {y:?} (|Δ| = {d:.2e})");
    }
}

#[test]
fn damped_reduction_matches_the_full_pencil_over_five_decades_of_damping() {
    // Velocity rows (R2 ≠ 0) and damper loads on all three root motions of
    // the articulated root; the reduction of crate::damped against QZ on
    // the full Eq. (28) pencil, which shares none of its code.
    let m = model(&Blade::paper_sample());
    let set = text("examples/constraints/articulated.aux");
    for c in [30.0, 1e2, 1e3, 1e4, 1e5, 1e6] {
        let p = [("c_beta", 3.0 * c), ("c_theta", 0.1 * c), ("c_zeta", c)];
        let red = solve_with(&m, &set, &p, &Options { method: Method::Reduced, ..Options::default() });
        let qz = solve_with(&m, &set, &p, &Options { method: Method::Pencil, ..Options::default() });
        assert_eq!(red.method, Method::Reduced);
        for mode in &red.modes {
            // Errors grow as ε·max|σ|² (crate::damped::SIGMA_MAX): ≤ 1e-11 here.
            assert!(mode.residual <= 1e-11, "c = {c}: residual {:.1e} at s = {:?}", mode.residual, mode.eigenvalue);
        }
        assert_spectra(&format!("articulated, c = {c}"), &spectrum(&red), &spectrum(&qz), 1e-11);
        let auto = solve_with(&m, &set, &p, &Options::default());
        assert_eq!(auto.method, Method::Reduced, "c = {c}: Auto uses the reduction");
    }
}

#[test]
fn damped_reduction_handles_mixed_geometric_and_velocity_rows() {
    // Table 1's rows (v' = w' = 0 geometric, the pitch damper's natural
    // condition with R2 ≠ 0) and a δ3 hinge with a flap damper.
    let m0 = model(&Blade::from_path(std::path::Path::new("examples/blades/paper_0rpm.toml")).unwrap());
    let m = model(&Blade::paper_sample());
    // δ3 hinge (Eq. 21) with a hinge damper acting twice: as a root load
    // and in the hinge's natural condition (Eq. 21c plus c·ẇ').
    let delta3 = "param d3 = 40 deg\nparam c = 250\nat x = 0:\n  v' = 0\n  w' * tan(d3) - phi = 0\n  damper c on w'\n  M_eta - M_x * tan(d3) + c*dot(w') = 0\n";
    let cases = [
        (&m0, text("examples/constraints/table1.aux"), vec![("c_theta", 1.0)]),
        (&m0, text("examples/constraints/table1.aux"), vec![("c_theta", 500.0)]),
        (&m, auxblade::ConstraintSet::from_text("delta3", delta3).unwrap(), vec![]),
    ];
    for (k, (model, set, p)) in cases.iter().enumerate() {
        let red = solve_with(model, set, p, &Options { method: Method::Reduced, ..Options::default() });
        let qz = solve_with(model, set, p, &Options { method: Method::Pencil, ..Options::default() });
        for mode in &red.modes {
            assert!(mode.residual <= 1e-12, "case {k}: residual {:.1e}", mode.residual);
            // λ is recovered too: the residual includes the reaction rows.
            assert!(mode.lambda.iter().all(|l| l.re.is_finite() && l.im.is_finite()));
        }
        assert_spectra(&format!("case {k}"), &spectrum(&red), &spectrum(&qz), 1e-11);
    }
}

#[test]
fn auto_falls_back_to_the_pencil_when_a_damper_is_vanishingly_weak() {
    // A natural condition with c → 0 nearly loses its velocity part: the
    // reduction's R is nearly singular (eigenvalues ~ 1/c head to
    // infinity), and Auto must still give QZ-quality results.
    let m = model(&Blade::paper_sample());
    let set = text("examples/constraints/articulated.aux");
    for c in [1e-9, 1e-3, 0.1] {
        let p = [("c_beta", 0.0), ("c_theta", 0.0), ("c_zeta", c)];
        let auto = solve_with(&m, &set, &p, &Options::default());
        assert_eq!(auto.method, Method::Pencil, "c = {c}");
        assert!(auto.modes.iter().all(|m| m.residual <= 1e-12), "c = {c}");
    }
    let p = [("c_beta", 1e-9), ("c_theta", 0.0), ("c_zeta", 0.0)];
    let err = auxblade::modal::solve(
        &auxblade::constraints::assemble::assemble(&m, m.omega(), &set, &set.bind(&p.map(|(k, v)| (k.to_string(), v))).unwrap()).unwrap(),
        &blocks(&m),
        &Options { method: Method::Reduced, ..Options::default() },
    )
    .unwrap_err();
    assert!(err.to_string().contains("use the pencil method"), "{err}");
}

#[test]
fn damped_reduction_splits_uncoupled_families_and_agrees_when_coupled() {
    // The articulated root leaves lag, flap and torsion uncoupled (three
    // blocks); a row that couples lag to flap and a δ3 hinge that couples
    // flap to torsion make one block. Both against QZ on the full pencil.
    let m = model(&Blade::paper_sample());
    let coupled = "param c = 200\nat x = 0:\n  spring 1e4 on v'; damper c on v'\n  M_zeta - 1e4*v' - c*dot(v') + 0.3*M_eta = 0\n  w' * tan(30 deg) - phi = 0\n  damper 80 on w'\n  M_eta - M_x * tan(30 deg) + 80*dot(w') = 0\n";
    for (set, p, blocks_want, order) in [
        (text("examples/constraints/articulated.aux"), vec![("c_beta", 300.0), ("c_theta", 10.0), ("c_zeta", 100.0)], 3, 30),
        (auxblade::ConstraintSet::from_text("coupled", coupled).unwrap(), vec![], 1, 28),
    ] {
        let sets: Vec<(String, f64)> = p.iter().map(|(k, v)| (k.to_string(), *v)).collect();
        let sys = auxblade::constraints::assemble::assemble(&m, m.omega(), &set, &set.bind(&sets).unwrap()).unwrap();
        let mut ws = auxblade::modal::damped::DampedWorkspace::new(sys.n());
        let count = ws.solve(&sys.row_major().view(), false).map(|(re, _)| re.len()).unwrap();
        assert_eq!((ws.blocks(), count), (blocks_want, order), "{}", set.name);
        let red = solve_with(&m, &set, &p, &Options { method: Method::Reduced, ..Options::default() });
        let qz = solve_with(&m, &set, &p, &Options { method: Method::Pencil, ..Options::default() });
        assert!(red.modes.iter().all(|m| m.residual <= 1e-11), "{}", set.name);
        assert_spectra(&set.name, &spectrum(&red), &spectrum(&qz), 1e-11);
    }
}

/// A lag hinge at the root with no offset, spring or damper, at 286 rpm:
/// a free rigid lag, one mode at s = 0 on every path. The undamped kernel
/// gives its μ = 0 once; the damped reduction and the pencil give the
/// Jordan pair s = 0, s = 0, the same motion twice, and report it once.
/// Every path lists the same modes.
#[test]
fn a_free_motion_is_one_mode_on_every_path() {
    let m = model(&Blade::paper_sample().with_rpm(286.0));
    let set = auxblade::ConstraintSet::from_text("free_lag.aux", "at x = 0:\n  w' = 0\n  phi = 0\n  M_zeta = 0\n").unwrap();
    let mut counts = Vec::new();
    for method in [Method::Auto, Method::NullSpace, Method::Reduced, Method::Pencil] {
        let sol = solve_with(&m, &set, &[], &Options { method, ..Options::default() });
        let zero = sol.modes.iter().filter(|m| m.eigenvalue == [0.0, 0.0]).count();
        assert_eq!(zero, 1, "{method:?}: {:?}", sol.modes.iter().map(|m| m.eigenvalue).collect::<Vec<_>>());
        counts.push(sol.modes.len());
    }
    assert!(counts.iter().all(|&c| c == counts[0]), "{counts:?}");
}
