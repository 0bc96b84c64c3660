//! Table 1 of the paper: torsion eigenvalues of the nonrotating blade with a
//! root pitch spring k_θ = 67787 N m/rad and damper C_θ, 5 torsion
//! coordinates, against the paper's "present method" column.
//!
//! The spring and damper act twice (see DEVELOPERS.md): as root loads
//! (`spring`/`damper on phi`) and through the natural condition Eq. (29d).

use crate::common::*;
use auxblade::modal::{Family, Method, Options};
use auxblade::Blade;

/// (C_θ, [re1, im1, re2, im2]) and the significant digits printed for each.
const PRESENT: [(f64, [f64; 4], [i32; 4]); 6] = [
    (0.01, [-0.234e-3, 114.8, -0.168e-2, 348.6], [3, 4, 3, 4]),
    (0.1, [-0.234e-2, 114.8, -0.168e-1, 348.6], [3, 4, 3, 4]),
    (1.0, [-0.234e-1, 114.8, -0.168, 348.6], [3, 4, 3, 4]),
    (1e2, [-2.308, 115.1, -15.55, 353.6], [4, 4, 4, 4]),
    (1e3, [-7.616, 126.7, -9.399, 391.1], [4, 4, 4, 4]),
    (1e4, [-0.9586, 130.9, -0.9605, 392.7], [4, 4, 4, 4]),
];

fn torsion_pair(method: Method, c: f64) -> [f64; 4] {
    let m = model(&Blade::paper_sample().with_rpm(0.0));
    let set = text("examples/constraints/table1.aux");
    let sol = solve_with(&m, &set, &[("c_theta", c)], &Options { method, ..Options::default() });
    let t = family_modes(&sol, Family::Torsion);
    for mode in &t {
        assert!(mode.residual <= 1e-10, "residual {} at C = {c}", mode.residual);
    }
    [t[0].eigenvalue[0], t[0].eigenvalue[1], t[1].eigenvalue[0], t[1].eigenvalue[1]]
}

#[test]
fn present_method_column_to_one_unit_in_the_last_digit() {
    for (c, want, sig) in PRESENT {
        let got = torsion_pair(Method::Auto, c);
        for k in 0..4 {
            assert_printed(&format!("C = {c}, entry {k}"), got[k], want[k], sig[k], 1.0);
        }
    }
}

#[test]
fn constraint_only_gives_the_wrong_frequency() {
    // Without the root load the natural condition alone gives ≈ 93 rad/s,
    // not 114.8 (the measured fact recorded in DEVELOPERS.md).
    let m = model(&Blade::paper_sample().with_rpm(0.0));
    let src = "param k_theta = 67787\nparam c_theta = 1\nat x = 0:\n  v' = 0; w' = 0\n  M_x - k_theta*phi - c_theta*dot(phi) = 0\n";
    let set = auxblade::ConstraintSet::from_text("t", src).unwrap();
    let sol = solve(&m, &set, &[]);
    let f = family_modes(&sol, Family::Torsion)[0].eigenvalue[1];
    assert!((f - 93.0).abs() < 1.0, "constraint-only first torsion frequency {f}");
}
