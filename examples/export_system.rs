//! Write the assembled system of an `.aux` file on the built-in paper blade
//! as JSON (Ã, B̃, C̃, R1, R2, and the structural A, B, C before any load),
//! for numerical experiments outside Rust.
//!
//! `cargo run --release --example export_system -- FILE.aux [name=value ...] > system.json`

use auxblade::constraints::assemble::{assemble, row_major};
use auxblade::model::structural::StructuralModel;
use auxblade::{Blade, ConstraintSet};

fn main() {
    let mut args = std::env::args().skip(1);
    let file = args.next().expect("usage: export_system FILE.aux [name=value ...]");
    let sets: Vec<(String, f64)> = args
        .map(|a| {
            let (k, v) = a.split_once('=').expect("name=value");
            (k.to_string(), v.parse().expect("a number"))
        })
        .collect();
    let src = std::fs::read_to_string(&file).expect("a readable file");
    let set = ConstraintSet::from_text(&file, &src).expect("a valid file");
    let model = StructuralModel::new(&Blade::paper_sample());
    let p = set.bind(&sets).expect("known parameters");
    let sys = assemble(&model, model.omega(), &set, &p).expect("rows");
    let (n, nl) = (sys.n(), sys.n_lambda());
    let rows = |v: Vec<f64>, r: usize, c: usize| -> Vec<Vec<f64>> { (0..r).map(|i| v[i * c..(i + 1) * c].to_vec()).collect() };
    println!(
        "{}",
        serde_json::json!({
            "file": file, "n": n, "n_lambda": nl, "omega": sys.omega,
            "A": rows(row_major(&sys.a), n, n), "B": rows(row_major(&sys.b), n, n), "C": rows(row_major(&sys.c), n, n),
            "R1": rows(row_major(&sys.r1), nl, n), "R2": rows(row_major(&sys.r2), nl, n),
            "A0": rows(row_major(&model.a), n, n), "B0": rows(row_major(&model.b), n, n), "C0": rows(row_major(&model.c(model.omega())), n, n),
        })
    );
}
