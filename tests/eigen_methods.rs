//! The three solution paths of the constrained eigenproblem give the same
//! finite spectrum: the allocation-free kernel (Auto, undamped), faer's
//! null-space reduction, and the full Eq. (28) pencil by QZ. Each is also
//! checked by its residual on the unscaled pencil.

mod common;
use auxblade::eigen::{Method, Options};
use auxblade::Blade;
use common::*;

fn freqs(sol: &auxblade::eigen::Solution, count: usize) -> Vec<f64> {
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
    let pick = |s: &auxblade::eigen::Solution| -> Vec<[f64; 2]> {
        s.modes.iter().filter(|m| m.eigenvalue[1] > 1.0).take(8).map(|m| m.eigenvalue).collect()
    };
    let (pa, pb) = (pick(&a), pick(&b));
    assert!(pa.iter().any(|e| e[0] < -1e-3), "damping must show: {pa:?}");
    for (x, y) in pa.iter().zip(&pb) {
        let d = ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)).sqrt();
        assert!(d <= 1e-8 * (x[0].hypot(x[1])), "{x:?} vs {y:?}");
    }
}
