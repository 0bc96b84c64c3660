//! The axial field of a blade that stretches (`src/model/axial.rs`) against
//! the exact modes of a fixed–free rod, with and without a tip mass, at
//! rest and in rotation. The blade is the paper's with an axial stiffness
//! and a tension centre 1 µm off its shear centre: enough to give it the
//! axial field, too little to couple it with bending (EA d² = 1e-3 of
//! EI_lag · 1e-9), so its axial modes are the rod's:
//!
//! ```text
//! EA u″ + m (ω² + Ω²) u = 0,  u(0) = 0,  EA u′(L) = M (ω² + Ω²) u(L)
//! ```
//!
//! (Ω² from the centrifugal softening of radial motion), so with
//! k² = m (ω² + Ω²)/EA: cos kL = 0 without the mass, and
//! `cot kL = (M/mL)·kL` with it, solved here by bisection.

use crate::common::*;
use auxblade::modal::{Family, Kind};
use auxblade::model::blade::{Coordinates, SectionProps, Sections, TipMass};
use auxblade::{Blade, ConstraintSet};

const EA: f64 = 2.0e8;

fn stretching(rpm: f64, tip: f64) -> Blade {
    let mut b = Blade::paper_sample().with_rpm(rpm).with_coordinates(Coordinates::uniform(20));
    let Sections::Uniform(p) = b.sections else { unreachable!() };
    b.sections = Sections::Uniform(SectionProps { axial_stiffness: EA, tension_centre_offset: 1e-6, ..p });
    b.tip_mass = TipMass { mass: tip, ..TipMass::default() };
    b
}

/// The first `count` axial-dominated frequencies (rad/s).
fn axial(blade: &Blade, count: usize) -> Vec<f64> {
    let sol = solve(&model(blade), &text("examples/constraints/cantilever.aux"), &[]);
    let modes: Vec<f64> =
        sol.modes.iter().filter(|m| m.kind == Kind::Blade && m.dominant == Family::Axial).map(|m| m.frequency_rad_s).take(count).collect();
    assert_eq!(modes.len(), count, "{} axial modes", modes.len());
    modes
}

/// The exact rod frequencies (module docs).
fn exact(blade: &Blade, count: usize) -> Vec<f64> {
    let (l, m, w) = (blade.length, 14.341, blade.omega());
    let ratio = blade.tip_mass.mass / (m * l);
    (0..count)
        .map(|n| {
            // The root of cot z − ratio·z in ((n)π, (n + ½)π], z = kL.
            let z = if ratio == 0.0 {
                (2 * n + 1) as f64 * std::f64::consts::FRAC_PI_2
            } else {
                bisect(|z| z.cos() - ratio * z * z.sin(), n as f64 * std::f64::consts::PI + 1e-12, (n as f64 + 0.5) * std::f64::consts::PI)
            };
            let k = z / l;
            (EA / m * k * k - w * w).sqrt()
        })
        .collect()
}

#[test]
fn the_axial_modes_of_a_blade_that_stretches_are_the_rods() {
    for (rpm, tip) in [(0.0, 0.0), (286.0, 0.0), (0.0, 20.0), (286.0, 20.0)] {
        let b = stretching(rpm, tip);
        assert!(b.has_axial_field());
        let label = format!("{rpm} rpm, tip mass {tip} kg");
        assert_rel(&label, &axial(&b, 3), &exact(&b, 3), 2e-7);
    }
}

#[test]
fn a_micrometre_offset_leaves_the_bending_modes_where_they_were() {
    // The coupling is EA d² (u′ − d κ_c): at d = 1 µm the bending modes are
    // the inextensional blade's to round-off.
    let b = stretching(286.0, 0.0);
    let plain = Blade::paper_sample().with_coordinates(Coordinates::uniform(20));
    let bending = |b: &Blade| -> Vec<f64> {
        let sol = solve(&model(b), &text("examples/constraints/cantilever.aux"), &[]);
        sol.modes
            .iter()
            .filter(|m| m.kind == Kind::Blade && m.dominant != Family::Axial && m.eigenvalue[1] > 0.0)
            .take(8)
            .map(|m| m.frequency_rad_s)
            .collect()
    };
    assert_rel("bending", &bending(&b), &bending(&plain), 1e-9);
}

/// `u` in the language: a rod free at the top on a spring k and a mass M
/// at its base (`spring k on u`, `mass M on u` at x = 0, root translation
/// on), whose base balances M ü(0) = EA u′(0) − k u(0). With u = cos κ(L −
/// x), κ² = m ω²/EA: `EA κ sin κL = (k − M ω²) cos κL`. And `u = 0` at the
/// base is the fixed–free rod again, cos κL = 0.
#[test]
fn u_names_the_axial_field_in_conditions_and_loads() {
    let mut blade = stretching(0.0, 0.0);
    blade.coordinates = Coordinates { root_translation: true, ..Coordinates::uniform(40) };
    let (l, m) = (blade.length, 14.341);
    let (k, mass) = (0.7 * EA / l, 0.3 * m * l);
    let clamp = "at x = 0:\n  v = 0; w = 0; v' = 0; w' = 0; phi = 0\n";
    let axial_of = |aux: &str| -> Vec<f64> {
        let set = ConstraintSet::from_text("u.aux", aux).unwrap();
        let sol = solve(&model(&blade), &set, &[]);
        sol.modes.iter().filter(|m| m.kind == Kind::Blade && m.dominant == Family::Axial).map(|m| m.frequency_rad_s).take(3).collect()
    };
    let got = axial_of(&format!("{clamp}  spring {k:?} on u\n  mass {mass:?} on u\n"));
    let f = |z: f64| {
        // z = κL; ω² = EA κ²/m.
        let w2 = EA / m * (z / l).powi(2);
        EA * (z / l) * z.sin() - (k - mass * w2) * z.cos()
    };
    let want: Vec<f64> = (0..3)
        .map(|n| {
            let pi = std::f64::consts::PI;
            // One root of f in each (nπ − π/2, nπ + π/2) past the first.
            let z = bisect(f, (n as f64 * pi - 0.5 * pi).max(1e-9), n as f64 * pi + 0.5 * pi - 1e-9);
            (EA / m).sqrt() * z / l
        })
        .collect();
    assert_rel("spring and mass on u", &got, &want, 1e-6);
    let fixed = axial_of(&format!("{clamp}  u = 0\n"));
    assert_rel("u = 0", &fixed, &exact(&blade, 3), 1e-6);
    // A blade with no axial field has no u: a located error, not a
    // silently empty row.
    let plain = Blade::paper_sample();
    let set = ConstraintSet::from_text("u.aux", "at x = 0:\n  v' = 0; w' = 0; phi = 0\n  u = 0\n").unwrap();
    let e = auxblade::constraints::assemble::assemble(&model(&plain), plain.omega(), &set, &set.bind(&[]).unwrap()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.starts_with("3:3:") && msg.contains("axial"), "{msg}");
}
