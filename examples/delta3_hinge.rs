//! Paper Sec. IV.B / Fig. 2: the δ3 hinge at zero offset, conditions of
//! Eq. (21) written inline with `constraint!`, swept over δ3.
//!
//! `cargo run --example delta3_hinge`

use auxblade::constraints::assemble::assemble;
use auxblade::modal::{solve, Family, Options};
use auxblade::model::structural::StructuralModel;
use auxblade::{constraint, Blade};

fn main() {
    // Multiplied through by cos(d3) so that d3 = 90 deg works too.
    let set = constraint!(
        r#"
        param d3 = 30 deg
        at x = 0:
          v' = 0
          w' * sin(d3) - phi * cos(d3) = 0
          M_eta * cos(d3) - M_x * sin(d3) = 0
        "#
    );
    let blade = Blade::paper_sample();
    let model = StructuralModel::new(&blade); // A, B, C built once
    let b = &model.basis;
    let blocks = auxblade::model::DofMap::new(b);
    println!("δ3 (deg)   first three flap/torsion modes (rad/s)");
    for deg in [0.0f64, 15.0, 30.0, 45.0, 60.0, 70.0, 80.0, 85.0, 90.0] {
        let p = set.bind(&[("d3".into(), deg.to_radians())]).expect("d3 is declared");
        let sys = assemble(&model, model.omega(), &set, &p).expect("finite rows");
        let sol = solve(&sys, &blocks, &Options::default()).expect("solve");
        let f: Vec<String> = sol
            .modes
            .iter()
            .filter(|m| m.dominant != Family::Lag && m.frequency_rad_s > 0.0)
            .take(3)
            .map(|m| format!("{:9.3} ({})", m.frequency_rad_s, m.dominant.name()))
            .collect();
        println!("{deg:8.1}   {}", f.join("  "));
    }
}
