//! The roots that damped natural conditions add to Eq. (28): identified by
//! their sensitivity to R2, not by their size;
//! labelled, and kept out of sweeps by default. References: the exact
//! torsion bar with a root spring and damper (Table 1's case) and the
//! artefacts' own scaling with c.

use crate::common::*;
use auxblade::modal::{Family, Kind, Mode, Options};
use auxblade::sweep::{parse_vary, Axis, Grid, RunOptions, Sweep, Target};
use auxblade::Blade;
use auxblade_reference::torsion_exact::torsion_bar_eigenvalues;

fn blade_0rpm() -> Blade {
    Blade::from_toml_str(&std::fs::read_to_string("examples/blades/paper_0rpm.toml").unwrap()).unwrap()
}

fn artefacts(modes: &[Mode]) -> Vec<[f64; 2]> {
    modes.iter().filter(|m| m.kind == Kind::Artefact).map(|m| m.eigenvalue).collect()
}

#[test]
fn table1_has_exactly_one_artefact_per_damped_row_at_every_damping() {
    let blade = blade_0rpm();
    let m = model(&blade);
    let set = text("examples/constraints/table1.aux");
    let p = blade.props_at(0.0);
    let (gj, ip) = (p.torsion_stiffness, p.chordwise_inertia + p.flapwise_inertia);
    let k = set.params[set.param_index("k_theta").unwrap()].default.unwrap();
    for c in [0.01, 1.0, 100.0, 300.0, 1e3, 1e4, 1e6] {
        let sol = solve(&m, &set, &[("c_theta", c)]);
        let a = artefacts(&sol.modes);
        // One listed root: the complex pair below c_split, the real root the
        // pair leaves behind above it.
        assert_eq!(a.len(), 1, "c = {c}: artefacts {a:?}");
        // The exact bar has no such root; every blade torsion mode is one of
        // the bar's (the lowest two to the discretisation error of Table 1).
        let exact = torsion_bar_eigenvalues(gj, ip, blade.length, k, c, 2).unwrap();
        let ours: Vec<&Mode> =
            sol.modes.iter().filter(|m| m.kind == Kind::Blade && m.dominant == Family::Torsion && m.eigenvalue[1] > 1e-6).collect();
        for (i, e) in exact.iter().enumerate() {
            let got = faer::c64::new(ours[i].eigenvalue[0], ours[i].eigenvalue[1]);
            assert!((got - e.s).norm() <= 2e-2 * e.s.norm(), "c = {c}, torsion mode {}: {got} vs exact {}", i + 1, e.s);
        }
    }
    // −1370.8 ± 411.7i at c = 100, and 1/c scaling.
    let at = |c: f64| artefacts(&solve(&m, &set, &[("c_theta", c)]).modes)[0];
    let a100 = at(100.0);
    assert!((a100[0] + 1370.8).abs() < 0.1 && (a100[1] - 411.74).abs() < 0.01, "{a100:?}");
    let (a1, a001) = (at(1.0), at(0.01));
    assert_rel("artefact × c is constant (c = 1 vs 0.01)", &[a1[0], a1[1]], &[a001[0] * 0.01, a001[1] * 0.01], 1e-4);
}

#[test]
fn the_articulated_root_with_three_dampers_has_one_artefact_per_row() {
    let m = model(&Blade::paper_sample());
    let set = text("examples/constraints/articulated.aux");
    for (cb, ct, cz, want) in [
        (300.0, 10.0, 100.0, vec![[-621.45, 156.43], [-14456.4, 4389.8], [-38505.6, 9290.7]]),
        (1e4, 1e4, 1e4, vec![[-351.963, 0.0], [-14.4577, 0.0], [-14.4633, 5.6223]]),
    ] {
        let sol = solve(&m, &set, &[("c_beta", cb), ("c_theta", ct), ("c_zeta", cz)]);
        let mut got = artefacts(&sol.modes);
        got.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let mut want: Vec<[f64; 2]> = want;
        want.sort_by(|a, b| a[0].total_cmp(&b[0]));
        assert_eq!(got.len(), want.len(), "c = {cb}/{ct}/{cz}: {got:?}");
        for (g, w) in got.iter().zip(&want) {
            assert!((g[0] - w[0]).abs() <= 1e-4 * w[0].abs() && (g[1] - w[1]).abs() <= 1e-4 * w[0].abs(), "{g:?} vs {w:?}");
        }
        // The genuine overdamped roots are not flagged.
        assert!(sol.modes.iter().any(|m| m.kind == Kind::Blade && m.eigenvalue[1] == 0.0) || cb < 1e3);
    }
    // Without dampers nothing is flagged.
    assert!(artefacts(&solve(&m, &set, &[]).modes).is_empty());
}

#[test]
fn sweeps_drop_artefacts_unless_asked_and_label_them_as_modes_does() {
    let blade = blade_0rpm();
    let m = model(&blade);
    let set = text("examples/constraints/table1.aux");
    let (name, spec) = parse_vary("c_theta=log:0.01:1e4:7").unwrap();
    let axis = Axis { target: Target::Param(set.param_index(&name).unwrap()), name, values: spec.values(), spec, unit: Default::default() };
    for show in [false, true] {
        let mut sw = Sweep::new(&m, &set, set.bind(&[]).unwrap(), Grid { axes: vec![axis.clone()] }, Options::default()).unwrap();
        sw.show_artefacts = show;
        let mut pts = Vec::new();
        sw.run(
            RunOptions { threads: 2, track: true, count: None, progress: None },
            |_, _| {},
            |r, _| {
                pts.push(r.clone());
                Ok(())
            },
        )
        .unwrap();
        for (p, &c) in pts.iter().zip(&axis.values) {
            let single = solve(&m, &set, &[("c_theta", c)]);
            let want: Vec<&Mode> = single.modes.iter().filter(|m| show || m.kind == Kind::Blade).collect();
            assert_eq!(p.modes.len(), want.len(), "c = {c}, show = {show}");
            for (a, b) in p.modes.iter().zip(&want) {
                assert_eq!(a.kind, b.kind, "c = {c}");
                assert!((a.s.re - b.eigenvalue[0]).abs() + (a.s.im - b.eigenvalue[1]).abs() <= 1e-9 * a.s.norm().max(1.0), "c = {c}");
            }
        }
    }
}

#[test]
fn the_forward_difference_and_the_closed_form_agree() {
    // The closed form (symmetric systems) against the forward difference
    // that non-symmetric ones use, on Table 1 and the articulated root.
    use auxblade::constraints::assemble::assemble;
    use auxblade::modal::describe::{artefact_flags, ARTEFACT_STEP};
    for (blade, file, sets) in [
        (blade_0rpm(), "examples/constraints/table1.aux", vec![("c_theta", 100.0)]),
        (blade_0rpm(), "examples/constraints/table1.aux", vec![("c_theta", 1e4)]),
        (Blade::paper_sample(), "examples/constraints/articulated.aux", vec![("c_beta", 300.0), ("c_theta", 10.0), ("c_zeta", 100.0)]),
    ] {
        let m = model(&blade);
        let set = text(file);
        let p = set.bind(&sets.iter().map(|(n, v)| (n.to_string(), *v)).collect::<Vec<_>>()).unwrap();
        let sys = assemble(&m, m.omega(), &set, &p).unwrap();
        let sol = auxblade::modal::solve(&sys, &blocks(&m), &Options::default()).unwrap();
        let mut pert = sys.clone();
        for i in 0..pert.r2.nrows() {
            for j in 0..pert.r2.ncols() {
                pert.r2[(i, j)] *= 1.0 + ARTEFACT_STEP;
            }
        }
        let moved = auxblade::modal::solve(&pert, &blocks(&m), &Options::default()).unwrap();
        let mut roots: Vec<faer::c64> = moved.modes.iter().map(|m| faer::c64::new(m.eigenvalue[0], m.eigenvalue[1])).collect();
        roots.extend(roots.clone().iter().map(|r| r.conj()));
        let ours: Vec<faer::c64> = sol.modes.iter().map(|m| faer::c64::new(m.eigenvalue[0], m.eigenvalue[1])).collect();
        let fd = artefact_flags(&ours, &roots);
        let closed: Vec<bool> = sol.modes.iter().map(|m| m.kind == Kind::Artefact).collect();
        assert_eq!(fd, closed, "{file} {sets:?}");
        assert!(closed.iter().any(|&a| a), "{file}: no artefact to compare");
    }
}
