//! Figs. 2–4 of the paper against the in-project finite-element reference
//! (`auxblade_reference::fe`, an independent code path with the root
//! conditions built in kinematically).

use crate::common::*;
use auxblade::modal::{Family, Mode};
use auxblade::model::blade::Coordinates;
use auxblade::Blade;
use auxblade_reference::fe::{self, FeRoot, RootSlope};

const FE_ELEMENTS: usize = 120;

fn fe_family(sol: &fe::FeSolution, fam: fe::Family) -> Vec<f64> {
    sol.family_modes(fam).iter().filter(|m| m.s.1 > 1e-6).map(|m| m.s.1).collect()
}

fn ours(modes: &[&Mode]) -> Vec<f64> {
    modes.iter().map(|m| m.eigenvalue[1]).collect()
}

fn flap_torsion(sol: &auxblade::modal::Solution) -> Vec<f64> {
    sol.modes.iter().filter(|m| m.dominant != Family::Lag && m.eigenvalue[1] > 1e-6).map(|m| m.eigenvalue[1]).collect()
}

fn fe_flap_torsion(sol: &fe::FeSolution) -> Vec<f64> {
    let mut v: Vec<f64> = sol.modes.iter().filter(|m| m.dominant() != fe::Family::Lag && m.s.1 > 1e-6).map(|m| m.s.1).collect();
    v.sort_by(f64::total_cmp);
    v
}

#[test]
fn fig2_delta3_hinge_against_fe() {
    let tan_set = text("examples/constraints/delta3_hinge.aux");
    let sincos = text("examples/constraints/delta3_sincos.aux");
    for (n, tol) in [(5usize, 0.025), (10, 0.002)] {
        let blade = Blade::paper_sample().with_coordinates(Coordinates::uniform(n));
        let m = model(&blade);
        for deg in [0.0f64, 20.0, 45.0, 60.0, 75.0, 85.0, 90.0] {
            let d3 = deg.to_radians();
            let set = if deg < 90.0 { &tan_set } else { &sincos };
            let sol = solve(&m, set, &[("d3", d3)]);
            assert!(sol.modes.iter().all(|m| m.residual <= 1e-10), "residuals at {deg} deg");
            let fe = fe::fe_modes(&blade, &FeRoot::delta3_hinge(d3), FE_ELEMENTS).unwrap();
            let got = flap_torsion(&sol);
            let want = fe_flap_torsion(&fe);
            assert_rel(&format!("Fig. 2, {n} coordinates, δ3 = {deg}°"), &got[..3], &want[..3], tol);
        }
    }
}

#[test]
fn fig2_delta3_90_gives_rigid_torsion_at_tennis_racquet_frequency() {
    let blade = Blade::paper_sample();
    let m = model(&blade);
    let set = text("examples/constraints/delta3_sincos.aux");
    let sol = solve(&m, &set, &[("d3", std::f64::consts::FRAC_PI_2)]);
    let first = flap_torsion(&sol)[0];
    let p = blade.props_at(0.0);
    let (ic, it) = (p.chordwise_inertia, p.flapwise_inertia);
    let want = blade.omega() * ((ic - it) / (ic + it)).sqrt();
    assert_rel("rigid torsion at δ3 = 90°", &[first], &[want], 1e-9);
}

fn articulated_case(blade: &Blade, family: Family, k: f64) -> (Vec<f64>, Vec<f64>) {
    let set = text("examples/constraints/articulated.aux");
    let m = model(blade);
    let (name, fe_fam) = match family {
        Family::Lag => ("k_zeta", fe::Family::Lag),
        Family::Flap => ("k_beta", fe::Family::Flap),
        Family::Torsion => ("k_theta", fe::Family::Torsion),
        Family::Axial | Family::Hub => unreachable!("the paper's blade does not stretch and has no hub"),
    };
    let sol = solve(&m, &set, &[(name, k)]);
    assert!(sol.modes.iter().all(|m| m.residual <= 1e-10), "residuals, {name} = {k}");
    let defaults = |n: &str| set.params[set.param_index(n).unwrap()].default.unwrap();
    let hinge = |n: &str| RootSlope::Hinge { k: if n == name { k } else { defaults(n) }, c: 0.0 };
    let root = FeRoot::new(hinge("k_zeta"), hinge("k_beta"), hinge("k_theta"));
    let fe = fe::fe_modes(blade, &root, FE_ELEMENTS).unwrap();
    (ours(&family_modes(&sol, family)), fe_family(&fe, fe_fam))
}

#[test]
fn fig3_root_springs_against_fe() {
    for (n, tols) in [(5usize, [0.005, 0.005, 0.015]), (10, [0.002, 0.002, 0.002])] {
        let blade = Blade::paper_sample().with_coordinates(Coordinates::uniform(n));
        for (family, count) in [(Family::Flap, 3usize), (Family::Lag, 2), (Family::Torsion, 2)] {
            for k in [0.0, 1e2, 1e4, 1e6, 1e9] {
                let (got, want) = articulated_case(&blade, family, k);
                for i in 0..count {
                    assert_rel(
                        &format!("Fig. 3 {family:?}, {n} coordinates, k = {k:e}, mode {}", i + 1),
                        &got[i..=i],
                        &want[i..=i],
                        tols[i],
                    );
                }
            }
        }
    }
}

#[test]
fn fig3b_free_lag_hinge_has_zero_first_lag_frequency() {
    let set = text("examples/constraints/articulated.aux");
    let m = model(&Blade::paper_sample());
    let sol = solve(&m, &set, &[("k_zeta", 0.0)]);
    let lag: Vec<&Mode> = sol.modes.iter().filter(|m| m.dominant == Family::Lag).collect();
    assert!(lag[0].frequency_rad_s.abs() < 1e-6 && lag[0].eigenvalue[0].abs() < 1e-6, "first lag mode {:?}", lag[0].eigenvalue);
    assert!(lag[1].frequency_rad_s > 10.0);
}

/// Flap bending moment along the span of the second flap mode at k_β = 0.
fn fig4_moments(with_29c: bool) -> (f64, f64) {
    let base = std::fs::read_to_string("examples/constraints/articulated.aux").unwrap();
    let src = if with_29c { base } else { base.lines().filter(|l| !l.contains("Eq. (29c)")).collect::<Vec<_>>().join("\n") };
    let set = auxblade::ConstraintSet::from_text("fig4", &src).unwrap();
    let m = model(&Blade::paper_sample());
    let sol = solve(&m, &set, &[("k_beta", 0.0)]);
    let flap = family_modes(&sol, Family::Flap);
    let shape = auxblade::modal::shapes::shape(&m, flap[1], 101);
    let m_eta: Vec<f64> = shape.fields.m_eta.iter().map(|z| z.re).collect();
    let max = m_eta.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    (m_eta[0].abs(), max)
}

#[test]
fn fig4_natural_condition_zeroes_the_root_moment() {
    let (root, max) = fig4_moments(true);
    assert!(root <= 1e-8 * max, "with Eq. (29c): root moment {root:e}, max {max:e}");
    let (root, max) = fig4_moments(false);
    assert!(root >= 1e-3 * max, "without Eq. (29c) the root moment should be visibly nonzero: {root:e} of max {max:e}");
}
