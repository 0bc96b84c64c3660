//! Distributed loads that are field quantities (`along span: load on w =
//! -k*w - m_a*ddot(w)`): a Winkler foundation and distributed added mass
//! against the exact modes of a uniform cantilever. With no rotary inertia
//! and no offsets, a uniform foundation k leaves every mode shape as it is
//! and moves ω² by k/m, and a uniform added mass m_a scales ω² by m/(m +
//! m_a):
//!
//! ```text
//! EI w'''' + (m + m_a) ẅ + k w = 0  ⇒  ω² = (EI β⁴ + k)/(m + m_a)
//! ```
//!
//! so each is checked against the same solve without it, at the same
//! coordinates (the shapes, hence the basis error, are the same).

use crate::common::*;
use auxblade::modal::Family;
use auxblade::model::blade::{Coordinates, SectionProps, Sections};
use auxblade::{Blade, ConstraintSet};

/// The paper's blade at rest, with rotary inertias a millionth of its own
/// (a foundation leaves shapes alone only without them).
fn plain() -> Blade {
    let mut b = Blade::paper_sample().with_rpm(0.0).with_coordinates(Coordinates::uniform(20));
    let Sections::Uniform(p) = b.sections else { unreachable!() };
    b.sections = Sections::Uniform(SectionProps { chordwise_inertia: 1.7682e-7, flapwise_inertia: 8.42e-9, ..p });
    b
}

fn family(blade: &Blade, aux: &str, f: Family, count: usize) -> Vec<f64> {
    let set = ConstraintSet::from_text("foundation.aux", aux).unwrap();
    family_modes(&solve(&model(blade), &set, &[]), f).iter().map(|m| m.frequency_rad_s).take(count).collect()
}

const CLAMP: &str = "at x = 0:\n  v' = 0; w' = 0; phi = 0\n";

#[test]
fn a_uniform_foundation_adds_k_over_m_to_every_square_frequency() {
    let b = plain();
    let m = 14.341;
    let k = 3.0e5;
    let bare = family(&b, CLAMP, Family::Flap, 4);
    let on = family(&b, &format!("{CLAMP}along span:\n  load on w = -{k:?}*w\n"), Family::Flap, 4);
    let want: Vec<f64> = bare.iter().map(|w| (w * w + k / m).sqrt()).collect();
    assert_rel("flap on a foundation", &on, &want, 1e-8);
    // The lag family does not feel a foundation on w.
    assert_rel(
        "lag",
        &family(&b, &format!("{CLAMP}along span:\n  load on w = -{k:?}*w\n"), Family::Lag, 3),
        &family(&b, CLAMP, Family::Lag, 3),
        1e-8,
    );
}

#[test]
fn a_uniform_added_mass_scales_every_square_frequency() {
    let b = plain();
    let m: f64 = 14.341;
    let ma = 0.6 * m;
    let bare = family(&b, CLAMP, Family::Lag, 4);
    // With the blade's own m in the coefficient: m_a = 0.6 m.
    let on = family(&b, &format!("{CLAMP}along span:\n  load on v = -0.6*m*ddot(v)\n"), Family::Lag, 4);
    let want: Vec<f64> = bare.iter().map(|w| w * (m / (m + ma)).sqrt()).collect();
    assert_rel("lag with added mass", &on, &want, 1e-8);
}

#[test]
fn distributed_terms_are_checked_where_they_are_written() {
    for (aux, code) in [
        ("along span:\n  load on w = -sin(t)*w\n", "the coefficient of `w` depends on time"),
        ("along span:\n  load on w = -w*w\n", "non-linear"),
        ("along span:\n  load on w = -jump(w)\n", "cannot depend on"),
    ] {
        let e = ConstraintSet::from_text("bad.aux", &format!("{CLAMP}{aux}")).unwrap_err();
        assert!(format!("{e:?}").contains(code), "{aux}: {e:?}");
    }
}
