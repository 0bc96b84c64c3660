//! Write the Eq. (28) pencil (E, F) of a paper case as JSON, for
//! `benches/compare/scipy_pencil.py`.
//!
//! `cargo run --release --example export_pencil -- damped > pencil.json`
//! (`undamped`: the δ3 = 30° hinge; `damped`: the articulated root with
//! dampers).

use auxblade::constraints::assemble::assemble;
use auxblade::model::structural::StructuralModel;
use auxblade::{Blade, ConstraintSet};

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "damped".into());
    let (file, sets): (&str, Vec<(String, f64)>) = match which.as_str() {
        "undamped" => ("examples/constraints/delta3_hinge.aux", vec![]),
        _ => ("examples/constraints/articulated.aux", vec![("c_beta".into(), 300.0), ("c_theta".into(), 10.0), ("c_zeta".into(), 100.0)]),
    };
    let src = std::fs::read_to_string(file).expect("run from the repository root");
    let set = ConstraintSet::from_text(file, &src).expect("valid file");
    let model = StructuralModel::new(&Blade::paper_sample());
    let p = set.bind(&sets).expect("params");
    let sys = assemble(&model, model.omega(), &set, &p).expect("rows");
    let (n, nl) = (sys.n(), sys.n_lambda());
    let m = 2 * n + nl;
    let mut e = vec![vec![0.0; m]; m];
    let mut f = vec![vec![0.0; m]; m];
    for i in 0..n {
        for j in 0..n {
            e[i][j] = sys.a[(i, j)];
            f[i][j] = sys.b[(i, j)];
            f[i][n + j] = sys.c[(i, j)];
        }
        e[n + i][n + i] = 1.0;
        f[n + i][i] = -1.0;
        for k in 0..nl {
            e[i][2 * n + k] = sys.r2[(k, i)];
            f[i][2 * n + k] = sys.r1[(k, i)];
            f[2 * n + k][i] = sys.r2[(k, i)];
            f[2 * n + k][n + i] = sys.r1[(k, i)];
        }
    }
    println!("{}", serde_json::json!({ "case": which, "n": n, "n_lambda": nl, "E": e, "F": f }));
}
