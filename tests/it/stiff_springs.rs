//! Root springs from 1e-6 to 1e300 on every family:
//! against the in-project FE reference up to 1e12, and above it against the
//! limit of the same blade with the spring's quantity constrained to zero.
//! Three forms: the spring as a load only, the spring in both places (load
//! and natural condition, as Table 1 needs), and a spring whose quantity is
//! coupled to another by a constraint row (a δ3 hinge with a flap spring).

use crate::common::*;
use auxblade::constraints::assemble::assemble;
use auxblade::modal::{self, Method, Options, SolveWarning};
use auxblade::sweep::{Axis, Grid, RunOptions, Spec, Sweep, Target};
use auxblade::{Blade, ConstraintSet};
use auxblade_reference::fe::{self, FeRoot, RootSlope};

/// (quantity, moment in the natural condition with its sign, the other
/// two root slopes clamped).
const FAMILIES: [(&str, &str, &str); 3] = [
    ("phi", "M_x - k*phi = 0", "v' = 0\n  w' = 0"),
    ("w'", "M_eta + k*w' = 0", "v' = 0\n  phi = 0"),
    ("v'", "M_zeta - k*v' = 0", "w' = 0\n  phi = 0"),
];

fn set(src: &str) -> ConstraintSet {
    ConstraintSet::from_text("stiff.aux", src).unwrap()
}

/// The spring as a load only, and in both places.
fn sources(q: &str, natural: &str, others: &str) -> [String; 2] {
    [
        format!("param k = 1\nat x = 0:\n  spring k on {q}\n  {others}\n"),
        format!("param k = 1\nat x = 0:\n  spring k on {q}\n  {natural}\n  {others}\n"),
    ]
}

fn freqs(sol: &modal::Solution) -> Vec<f64> {
    sol.modes.iter().map(|m| m.frequency_rad_s).collect()
}

fn max_rel(got: &[f64], want: &[f64]) -> f64 {
    got.iter().zip(want).map(|(g, w)| ((g - w) / w).abs()).fold(0.0, f64::max)
}

#[test]
fn stiff_springs_converge_to_the_constrained_limit_on_every_family() {
    let m = model(&Blade::paper_sample());
    for (q, natural, others) in FAMILIES {
        let limit = freqs(&solve(&m, &set(&format!("at x = 0:\n  {q} = 0\n  {others}\n")), &[]));
        for (form, src) in sources(q, natural, others).iter().enumerate() {
            let s = set(src);
            for k in [1e15, 1e20, 1e50, 1e100, 1e200, 1e300, 1e308] {
                let sol = solve(&m, &s, &[("k", k)]);
                assert!(sol.modes.iter().all(|m| m.residual <= 1e-10), "{q} form {form} k = {k:e}: residuals");
                let got = freqs(&sol);
                // The load-only form keeps the spring's own (stiff) mode on top.
                assert!(got.len() == limit.len() || got.len() == limit.len() + 1, "{q} form {form} k = {k:e}: {} modes", got.len());
                let err = max_rel(&got[..limit.len()], &limit);
                // The physical approach to the limit is O(1/k) (1e-5 at 1e9
                // on this blade); the numerical floor is what the kernel resolves.
                assert!(
                    err <= 1e6 / k + 1e-11,
                    "{q} form {form} k = {k:e}: {err:e} from the constrained limit\n got {got:?}\nwant {limit:?}"
                );
                assert!(got.iter().all(|f| *f > 1.0), "{q} form {form} k = {k:e}: a mode printed as zero: {got:?}");
            }
        }
    }
}

#[test]
fn springs_up_to_1e12_agree_with_the_fe_reference() {
    let blade = Blade::paper_sample();
    let m = model(&blade);
    for (q, natural, others) in FAMILIES {
        let s = set(&sources(q, natural, others)[1]);
        for k in [1e-6, 1.0, 1e3, 1e6, 1e9, 1e12] {
            let sol = solve(&m, &s, &[("k", k)]);
            let hinge = RootSlope::Hinge { k, c: 0.0 };
            let root = match q {
                "phi" => FeRoot::new(RootSlope::Clamped, RootSlope::Clamped, hinge),
                "w'" => FeRoot::new(RootSlope::Clamped, hinge, RootSlope::Clamped),
                _ => FeRoot::new(hinge, RootSlope::Clamped, RootSlope::Clamped),
            };
            let fe = fe::fe_modes(&blade, &root, 200).unwrap();
            let family = match q {
                "phi" => (modal::Family::Torsion, fe::Family::Torsion),
                "w'" => (modal::Family::Flap, fe::Family::Flap),
                _ => (modal::Family::Lag, fe::Family::Lag),
            };
            // Above 1 rad/s: a nearly free hinge (k = 1e-6) has a mode near
            // zero that neither model resolves as a frequency.
            let ours: Vec<f64> = family_modes(&sol, family.0).iter().map(|m| m.frequency_rad_s).filter(|&f| f > 1.0).collect();
            let theirs: Vec<f64> = fe.family_modes(family.1).iter().map(|m| m.omega).filter(|&f| f > 1.0).collect();
            // Five coordinates per series: the lowest mode of the family to
            // the discretisation error of Fig. 3 (≤ 0.5 %).
            assert_rel(&format!("{q}, k = {k:e}, first mode vs FE"), &ours[..1], &theirs[..1], 5e-3);
        }
    }
}

#[test]
fn a_stiff_spring_coupled_through_a_delta3_row_is_split_exactly() {
    // `spring k on w'` beside `w'*tan(d3) - phi = 0`: the row holds w' with
    // an O(1) coefficient, so the spring is not folded into the row.
    let m = model(&Blade::paper_sample());
    let d3 = std::fs::read_to_string("examples/constraints/delta3_hinge.aux").unwrap();
    let with_spring = set(&format!("param k = 1\n{d3}\n  spring k on w'\n"));
    let limit = freqs(&solve(&m, &set(&format!("{d3}\n  w' = 0\n")), &[]));
    for k in [1e12, 1e15, 1e20, 1e300] {
        let got = freqs(&solve(&m, &with_spring, &[("k", k)]));
        let err = max_rel(&got[..limit.len()], &limit);
        assert!(err <= 1e6 / k + 1e-11, "k = {k:e}: {err:e}\n got {got:?}\nwant {limit:?}");
    }
}

#[test]
fn sweeps_split_stiff_springs_as_single_solves_do() {
    let m = model(&Blade::paper_sample());
    let s = set(&sources("phi", "M_x - k*phi = 0", "v' = 0\n  w' = 0")[0]);
    let values = vec![1e3, 1e9, 1e15, 1e20, 1e300, 1e308];
    let axis = Axis {
        name: "k".into(),
        target: Target::Param(0),
        spec: Spec::List(values.clone()),
        values: values.clone(),
        unit: Default::default(),
    };
    let sw = Sweep::new(&m, &s, s.bind(&[]).unwrap(), Grid { axes: vec![axis] }, Options::default()).unwrap();
    let mut pts = Vec::new();
    sw.run(
        RunOptions { threads: 1, track: false, count: None, progress: None },
        |_, _| {},
        |r, _| {
            pts.push(r.clone());
            Ok(())
        },
    )
    .unwrap();
    for (p, &k) in pts.iter().zip(&values) {
        let single = freqs(&solve(&m, &s, &[("k", k)]));
        let swept: Vec<f64> = p.modes.iter().map(|m| m.frequency_rad_s).collect();
        assert_eq!(swept.len(), single.len(), "k = {k:e}");
        assert!(max_rel(&swept, &single) <= 1e-12, "k = {k:e}: sweep {swept:?} vs modes {single:?}");
    }
}

#[test]
fn damped_paths_keep_stiff_springs_in_c_and_say_so() {
    // With a damper the stiff spring goes back into C̃ (the damped paths do
    // not split it off): the solve warns and names the spring.
    let m = model(&Blade::paper_sample());
    let s = set("param k = 1e15\nat x = 0:\n  spring k on phi\n  damper 10 on w'\n  v' = 0\n");
    let sys = assemble(&m, m.omega(), &s, &s.bind(&[]).unwrap()).unwrap();
    assert_eq!(sys.stiff.len(), 1);
    let sol = modal::solve(&sys, &blocks(&m), &Options::default()).unwrap();
    assert!(
        sol.warnings.iter().any(|w| matches!(w, SolveWarning::StiffSprings { springs, .. } if springs[..] == [(1, 1e15)])),
        "{:?}",
        sol.warnings
    );
    assert!(sol.warnings.iter().any(|w| w.to_string().contains("stiff spring(s) condition 1 (k = 1e15)")), "{:?}", sol.warnings);
    // And --method pencil on an undamped file says so too.
    let s = set("at x = 0:\n  spring 1e15 on phi\n  v' = 0\n  w' = 0\n");
    let sys = assemble(&m, m.omega(), &s, &[]).unwrap();
    let sol = modal::solve(&sys, &blocks(&m), &Options { method: Method::Pencil, ..Options::default() }).unwrap();
    assert!(sol.warnings.iter().any(|w| matches!(w, SolveWarning::StiffSprings { .. })), "{:?}", sol.warnings);
}
