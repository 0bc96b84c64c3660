//! A two-bladed teetering rotor of the paper's blade (Sec. IV.A) at
//! 286 rpm, built with the library's rotor (docs/rotor.md): each blade's
//! lag slope and pitch held at the root, its flap slope the teeter angle
//! (blade 2 opposite), the teeter free (its natural condition M_eta[1] −
//! M_eta[2] = 0). Prints the rotor's modes with each blade's share of the
//! kinetic energy and the teeter angle per unit tip deflection, beside the
//! clamped and the flap-hinged blade they split into (the symmetric and
//! antisymmetric modes). Lag and torsion are clamped alike in both
//! halves, so they come in pairs at one frequency, and any mix of a pair
//! (its blades' shares) is a mode.
//!
//! `cargo run --release --example teetering_rotor`

use auxblade::constraints::{Field, Quantity, QuantityKind};
use auxblade::modal::Options;
use auxblade::rotor::{Condition, HubCoordinate, Rotor, Term};
use auxblade::{Blade, ConstraintSet, Study};

fn study(aux: &str) -> Study {
    let set = ConstraintSet::from_text("root.aux", aux).expect("the root conditions parse");
    Study::new(Blade::paper_sample(), set, &[], Options::default()).expect("the blade assembles")
}

fn frequencies(aux: &str) -> Vec<f64> {
    study(aux).solve().expect("the blade solves").modes.iter().map(|m| m.frequency_rad_s).collect()
}

fn main() {
    let slope = Quantity::field(Field::W, 1);
    let m_eta = Quantity::resultant(QuantityKind::MEta);
    let blade = |k, q| Term::Blade { blade: k, quantity: q, x: 0.0 };
    let teeter = Term::Hub { coordinate: 0, t_order: 0 };
    let rotor = Rotor {
        blade: study("at x = 0:\n  v' = 0\n  phi = 0\n"),
        blades: 2,
        hub: vec![HubCoordinate::free("teeter")],
        translation: None,
        conditions: vec![
            Condition { terms: vec![(1.0, blade(0, slope)), (-1.0, teeter)] },
            Condition { terms: vec![(1.0, blade(1, slope)), (1.0, teeter)] },
            Condition { terms: vec![(1.0, blade(0, m_eta)), (-1.0, blade(1, m_eta))] },
        ],
        loads: Vec::new(),
        tilts: Vec::new(),
        rotation: None,
        differ: Vec::new(),
    };
    let sol = rotor.solve().expect("the rotor solves");
    let est = rotor.error_estimates(&sol).expect("the finer rotor solves");
    let n = rotor.blade.system.n();
    let mut tip_w = vec![0.0; n];
    rotor.blade.model.basis.field_row(Field::W, 0, rotor.blade.blade.length, &mut tip_w).expect("w at the tip");
    println!("Two-bladed teetering rotor, paper blade, 286 rpm (Ω = {:.3} rad/s)", rotor.blade.blade.omega());
    println!(
        "{:>4} {:>12} {:>9} {:>8} {:>8} {:>12} {:>9}",
        "mode", "freq (rad/s)", "family", "blade 1", "blade 2", "teeter/tip w", "err est"
    );
    for (k, m) in sol.modes.iter().enumerate() {
        // The teeter angle per unit tip flap deflection of blade 1.
        let w1: f64 = (0..n).map(|j| tip_w[j] * m.q[j].re).sum();
        let teeter = m.q[2 * n].re;
        let ratio = if w1.abs() > 1e-12 * m.q.iter().map(|z| z.norm()).fold(0.0, f64::max) {
            format!("{:12.4}", teeter / w1)
        } else {
            format!("{:>12}", "-")
        };
        let e = est.as_ref().and_then(|e| e.per_mode[k]).map_or("-".to_string(), |e| format!("{e:.1e}"));
        println!(
            "{:4} {:12.4} {:>9} {:8.3} {:8.3} {ratio} {e:>9}",
            k + 1,
            m.frequency_rad_s,
            m.dominant.name(),
            m.fractions.component(0),
            m.fractions.component(1)
        );
    }
    println!("(lag and torsion come in pairs at one frequency: any mix of the two blades is a mode)");
    let clamped = frequencies("at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n");
    let hinged = frequencies("at x = 0:\n  v' = 0\n  phi = 0\n  M_eta = 0\n");
    let show = |f: &[f64]| f.iter().map(|f| format!("{f:.4}")).collect::<Vec<_>>().join(", ");
    println!("\nclamped blade (the symmetric modes): {}", show(&clamped));
    println!("flap-hinged blade (the antisymmetric modes): {}", show(&hinged));
}
