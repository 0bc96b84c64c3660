//! Structural twist, inertial twist and the centre-of-mass offset against
//! the in-project FE reference extended with the same
//! energies (`auxblade_reference::fe`, which shares no code with the modal path).

use crate::common::*;
use auxblade::modal::Kind;
use auxblade::model::blade::{Coordinates, SectionProps, Sections, Station};
use auxblade::Blade;
use auxblade_reference::fe::{fe_modes, FeRoot};

/// A tapered blade with twist from 20° at the root to 0° at the tip, an
/// inertial twist of its own and a cg offset that grows outboard.
pub(crate) fn twisted_blade(rpm: f64, per_series: usize, cg: f64) -> Blade {
    let p = |t: f64| SectionProps {
        flap_stiffness: 1.0e5 * (1.0 - 0.6 * t),
        lag_stiffness: 2.0e6 * (1.0 - 0.6 * t),
        torsion_stiffness: 1.0e5 * (1.0 - 0.5 * t),
        mass: 20.0 * (1.0 - 0.5 * t),
        chordwise_inertia: 0.5 * (1.0 - 0.6 * t),
        flapwise_inertia: 0.05 * (1.0 - 0.6 * t),
        structural_twist: (20.0 * (1.0 - t)).to_radians(),
        inertial_twist: (18.0 - 16.0 * t).to_radians(),
        cg_offset: cg * (0.03 + 0.05 * t),
        ..SectionProps::default()
    };
    let l = 10.0;
    Blade {
        length: l,
        rotor_speed_rpm: rpm,
        hub_radius: 0.5,
        sections: Sections::Tabulated([0.0, 0.3, 1.0].iter().map(|&t| Station { x: t * l, props: p(t) }).collect()),
        coordinates: Coordinates::uniform(per_series),
        tip_mass: Default::default(),
        precone: 0.0,
        structural_damping: Default::default(),
        kind: Default::default(),
        bmodes_linear: false,
        inertia_per_mass: false,
    }
}

fn model_freqs(blade: &Blade, count: usize) -> Vec<f64> {
    let sol = solve(&model(blade), &text("examples/constraints/cantilever.aux"), &[]);
    sol.modes.iter().filter(|m| m.kind == Kind::Blade && m.eigenvalue[1] > 0.0).take(count).map(|m| m.frequency_rad_s).collect()
}

fn fe_freqs(blade: &Blade, elements: usize, count: usize) -> Vec<f64> {
    fe_modes(blade, &FeRoot::clamped(), elements).unwrap().modes.iter().take(count).map(|m| m.omega).collect()
}

#[test]
fn twisted_blade_with_cg_offset_matches_fe() {
    for (rpm, cg) in [(0.0, 1.0), (300.0, 0.0), (300.0, 1.0), (300.0, -1.0)] {
        // 60 per series: at 300 rpm the first flap mode is 6.5× its 0-rpm
        // value and the basis converges slowly (24 per series: 2e-5). The
        // centrifugal cg coupling Ω² m e_g r w' φ is a distributed moment,
        // which the cantilever functions (zero tip shear) meet only as
        // ~N^-3.5: mode 3 is 2.8e-5 off at 30, 1.1e-5 at 40, 2.7e-6 at 60,
        // while the FE changes by 3e-8 from 120 to 240 elements.
        let got = model_freqs(&twisted_blade(rpm, 60, cg), 8);
        let want = fe_freqs(&twisted_blade(rpm, 24, cg), 240, 8);
        eprintln!("rpm {rpm} cg {cg}:\n  model {got:?}\n  fe    {want:?}");
        let tol = if rpm > 0.0 && cg != 0.0 { 4e-6 } else { 1e-6 };
        assert_rel(&format!("rpm {rpm}, cg sign {cg}"), &got, &want, tol);
    }
}

#[test]
fn twist_and_offset_move_the_frequencies() {
    // The same blade without twist and offset differs by far more than the
    // tolerance above: the coupled terms are exercised, not inert.
    let plain = {
        let mut b = twisted_blade(300.0, 24, 0.0);
        if let Sections::Tabulated(st) = &mut b.sections {
            for s in st {
                s.props.structural_twist = 0.0;
                s.props.inertial_twist = 0.0;
            }
        }
        b
    };
    let a = model_freqs(&plain, 8);
    let b = model_freqs(&twisted_blade(300.0, 24, 0.0), 8);
    let c = model_freqs(&twisted_blade(300.0, 24, 1.0), 8);
    let moved = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| ((p - q) / q).abs()).fold(0.0, f64::max);
    eprintln!("twist moves by {:.2e}, the cg offset by {:.2e}", moved(&a, &b), moved(&b, &c));
    assert!(moved(&a, &b) > 1e-3 && moved(&b, &c) > 1e-3);
}

/// Frequencies (rad/s) of the first `count` blade modes of each family.
fn by_family(blade: &Blade, count: usize) -> Vec<f64> {
    let sol = solve(&model(blade), &text("examples/constraints/cantilever.aux"), &[]);
    let mut out = Vec::new();
    for fam in [auxblade::modal::Family::Lag, auxblade::modal::Family::Flap, auxblade::modal::Family::Torsion] {
        out.extend(
            sol.modes
                .iter()
                .filter(|m| m.kind == Kind::Blade && m.dominant == fam && m.eigenvalue[1] > 0.0)
                .take(count)
                .map(|m| m.frequency_rad_s),
        );
    }
    out
}

#[test]
fn precone_is_a_slower_rotor_with_a_radial_softening() {
    // With precone β the tension is Ω² cos β ∫ m (e + ξ cos β), which is the
    // tension of an unconed blade at Ω' = Ω cos β with hub e' = e / cos β;
    // the flap direction leans by β, so w moves a point radially by −w sin β
    // and softens by −m Ω² sin²β, and lag's −m Ω² becomes −m Ω'² − m Ω² sin²β.
    // Bending: ω²(β, Ω, e) = ω₀²(Ω cos β, e / cos β) − Ω² sin²β; torsion
    // (propeller moment about the leaning axis, × cos²β): ω² = ω₀²(Ω cos β).
    // Exact for a straight, untwisted blade; checked on the modal model and
    // on the FE model, each against itself unconed.
    let (beta, rpm, e) = (20f64.to_radians(), 300.0, 0.4);
    let mut coned = Blade::paper_sample().with_coordinates(Coordinates::uniform(24)).with_rpm(rpm);
    coned.hub_radius = e;
    coned.precone = beta;
    let mut slow = coned.with_rpm(rpm * beta.cos());
    slow.precone = 0.0;
    slow.hub_radius = e / beta.cos();
    let omega2_s2 = (rpm * std::f64::consts::PI / 30.0).powi(2) * beta.sin().powi(2);
    let shifted = |w: &[f64], torsion_from: usize| -> Vec<f64> {
        w.iter().enumerate().map(|(i, &x)| if i < torsion_from { (x * x - omega2_s2).sqrt() } else { x }).collect()
    };
    let got = by_family(&coned, 3);
    let want = shifted(&by_family(&slow, 3), 6);
    assert_rel("modal model", &got, &want, 1e-9);
    let fe = |b: &Blade| -> Vec<f64> {
        let s = fe_modes(b, &FeRoot::clamped(), 120).unwrap();
        let mut out = Vec::new();
        for fam in [auxblade_reference::fe::Family::Lag, auxblade_reference::fe::Family::Flap, auxblade_reference::fe::Family::Torsion] {
            out.extend(s.family_modes(fam).iter().take(3).map(|m| m.omega));
        }
        out
    };
    assert_rel("FE model", &fe(&coned), &shifted(&fe(&slow), 6), 1e-9);
    // And the two models agree on the coned blade.
    assert_rel("modal vs FE, coned", &got, &fe(&coned), 1e-5);
}
