//! The hinge-placement study. A clamped blade with an outboard
//! flap hinge at x = a·L (written inline with `constraint!`); for each a
//! the first flap frequencies per rev, and the root flap moment of the
//! first flap mode per metre of tip deflection. The smooth blade's A and C
//! are built once; each a only integrates the hinge's border.
//!
//! `cargo run --release --example outboard_hinge`

use auxblade::modal::shapes::shape;
use auxblade::modal::{Family, Options};
use auxblade::model::blade::Coordinates;
use auxblade::{constraint, Blade, Study};

fn main() {
    let set = constraint!(
        r#"
        param a = 0.3
        param k_h = 0
        at x = 0:
          v' = 0
          w' = 0
          phi = 0
        at x = a*L:
          flap hinge, spring k_h
        "#
    );
    let blade = Blade::paper_sample().with_coordinates(Coordinates::uniform(12));
    println!("a/L    flap 1, 2, 3 (per rev)      root M_eta of flap 1 per m of tip w (N m/m)");
    for i in 0..=8 {
        let a = 0.1 + 0.1 * i as f64;
        let study = Study::new(blade.clone(), set.clone(), &[("a".into(), a)], Options::default()).expect("valid set");
        let sol = study.solve().expect("solve");
        let flap: Vec<_> = sol.modes.iter().filter(|m| m.dominant == Family::Flap).take(3).collect();
        let per_rev: Vec<String> = flap.iter().map(|m| format!("{:6.3}", m.per_rev.unwrap_or(f64::NAN))).collect();
        let s = shape(&study.model, flap[0], 41);
        let tip = s.fields.w.last().expect("samples").norm();
        println!("{a:4.1}   {}       {:10.1}", per_rev.join(" "), s.fields.m_eta[0].norm() / tip);
    }
}
