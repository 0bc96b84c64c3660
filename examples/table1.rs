//! Paper Sec. IV.D / Table 1: torsion eigenvalues of the nonrotating blade
//! with a root pitch spring and damper, beside the exact torsion-bar
//! solution (an independent reference, `auxblade_reference::torsion_exact`).
//!
//! `cargo run --example table1`

use auxblade::constraints::assemble::assemble;
use auxblade::modal::{solve, Family, Options};
use auxblade::model::structural::StructuralModel;
use auxblade::{constraint, Blade};
use auxblade_reference::torsion_exact::torsion_bar_eigenvalues;

fn main() {
    // The spring and damper act twice: as root loads and through the natural
    // condition Eq. (29d).
    let set = constraint!(
        r#"
        param k_theta = 67787
        param c_theta = 1.0
        at x = 0:
          v' = 0; w' = 0
          spring k_theta on phi; damper c_theta on phi
          M_x - k_theta*phi - c_theta*dot(phi) = 0
        "#
    );
    let blade = Blade::paper_sample().with_rpm(0.0);
    let model = StructuralModel::new(&blade);
    let b = &model.basis;
    let blocks = auxblade::model::DofMap::new(b);
    let p0 = blade.props_at(0.0);
    println!("{:>8} | {:>22} {:>22} | {:>22} {:>22}", "C_theta", "present: mode 1", "mode 2", "exact: mode 1", "mode 2");
    for c in [0.01, 0.1, 1.0, 1e2, 1e3, 1e4] {
        let p = set.bind(&[("c_theta".into(), c)]).expect("declared");
        let sys = assemble(&model, 0.0, &set, &p).expect("rows");
        let sol = solve(&sys, &blocks, &Options::default()).expect("solve");
        let t: Vec<_> = sol.modes.iter().filter(|m| m.dominant == Family::Torsion && m.eigenvalue[1] > 0.0).take(2).collect();
        let exact = torsion_bar_eigenvalues(p0.torsion_stiffness, p0.chordwise_inertia + p0.flapwise_inertia, blade.length, 67787.0, c, 2)
            .expect("exact roots");
        let fmt = |re: f64, im: f64| format!("{re:>11.4e} {im:>9.4}i");
        println!(
            "{c:>8} | {} {} | {} {}",
            fmt(t[0].eigenvalue[0], t[0].eigenvalue[1]),
            fmt(t[1].eigenvalue[0], t[1].eigenvalue[1]),
            fmt(exact[0].s.re, exact[0].s.im),
            fmt(exact[1].s.re, exact[1].s.im)
        );
    }
}
