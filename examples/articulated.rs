//! Paper Sec. IV.C / Figs. 3–4: fully articulated root with springs and
//! dampers (Eq. 29), from the example `.aux` file compiled into the program
//! with `include_constraints!`. Prints the first flap frequencies against the
//! flap spring rate, and the flap bending moment of the second flap mode at
//! k_β = 0 with and without the natural condition (29c) (Fig. 4).
//!
//! `cargo run --example articulated`

use auxblade::constraints::assemble::assemble;
use auxblade::modal::{solve, Family, Options};
use auxblade::model::structural::StructuralModel;
use auxblade::{include_constraints, Blade, ConstraintSet};

fn flap_modes(model: &StructuralModel, set: &ConstraintSet, k_beta: f64) -> Vec<auxblade::modal::Mode> {
    let b = &model.basis;
    let blocks = auxblade::model::DofMap::new(b);
    let p = set.bind(&[("k_beta".into(), k_beta)]).expect("k_beta is declared");
    let sys = assemble(model, model.omega(), set, &p).expect("finite rows");
    let sol = solve(&sys, &blocks, &Options::default()).expect("solve");
    sol.modes.into_iter().filter(|m| m.dominant == Family::Flap && m.frequency_rad_s > 0.0).collect()
}

fn main() {
    let set = include_constraints!("examples/constraints/articulated.aux");
    let model = StructuralModel::new(&Blade::paper_sample());
    println!("Fig. 3a: flap frequencies (rad/s) against k_beta (N m/rad)");
    for k in [0.0, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e9] {
        let f: Vec<String> = flap_modes(&model, &set, k).iter().take(3).map(|m| format!("{:9.3}", m.frequency_rad_s)).collect();
        println!("  {k:8.1e}  {}", f.join(" "));
    }

    // Fig. 4: the same set without Eq. (29c), built by dropping that
    // condition from the compiled set (no re-parsing).
    let mut without = set.clone();
    without.conditions.retain(|c| !c.origin.text.starts_with("M_eta"));
    println!("\nFig. 4: flap bending moment M_eta (N m, per unit generalized amplitude) of the second flap mode, k_beta = 0");
    println!("  {:>6}  {:>14}  {:>14}", "x/L", "with (29c)", "without (29c)");
    let with_m = &flap_modes(&model, &set, 0.0)[1];
    let without_m = &flap_modes(&model, &without, 0.0)[1];
    let a = auxblade::modal::shapes::shape(&model, with_m, 11);
    let b = auxblade::modal::shapes::shape(&model, without_m, 11);
    // Undamped modes: the shapes are real (their Im is rounding).
    let re = |v: &[faer::c64]| -> Vec<f64> { v.iter().map(|z| z.re).collect() };
    let (aw, bw, am, bm) = (re(&a.fields.w), re(&b.fields.w), re(&a.fields.m_eta), re(&b.fields.m_eta));
    // Same sign convention for both curves.
    let sign = if aw.iter().zip(&bw).map(|(x, y)| x * y).sum::<f64>() < 0.0 { -1.0 } else { 1.0 };
    for i in 0..a.x.len() {
        println!("  {:6.2}  {:14.4}  {:14.4}", a.x[i] / model.blade().length, am[i], sign * bm[i]);
    }
    let max = am.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!("  root moment / max: with {:.1e}, without {:.1e}", am[0].abs() / max, bm[0].abs() / max);
}
