//! Tests of the independent reference solvers (`auxblade_reference`) against
//! analytic values only: the exact torsion-bar roots (paper Table 1, "exact"
//! column) and the FE blade model.

use auxblade::model::blade::{Blade, SectionProps, Sections, Station};
use auxblade_reference::fe::{fe_modes, fe_modes_with, Family, FeError, FeOptions, FeRoot, FeSolution, RootSlope};
use auxblade_reference::torsion_exact::{torsion_bar_eigenvalues, ExactError, TorsionRoot};
use faer::c64;
use std::f64::consts::PI;

// Paper sample blade (Sec. IV.A).
const GJ: f64 = 7.1746e4;
const IC: f64 = 0.17682;
const IF: f64 = 0.00842;
const IP: f64 = IC + IF;
const L: f64 = 7.4676;
const K_THETA: f64 = 67787.0;

/// Independent bisection for the n-th root (n ≥ 1) of `θ tan θ = β`, β > 0,
/// on `((n−1)π, (n−½)π)`, written as `f(θ) = θ sin θ − β cos θ`.
fn bisect_theta_tan(beta: f64, n: usize) -> f64 {
    let f = |t: f64| t * t.sin() - beta * t.cos();
    let (mut a, mut b) = ((n as f64 - 1.0) * PI, (n as f64 - 0.5) * PI);
    let fa = f(a);
    assert!(fa * f(b) < 0.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (f(m) > 0.0) == (fa > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Undamped torsion frequency `θ/L sqrt(GJ/I_p)` of the n-th spring-restrained mode.
fn spring_bar_omega(n: usize) -> f64 {
    bisect_theta_tan(K_THETA * L / GJ, n) / L * (GJ / IP).sqrt()
}

fn exact(c: f64, n: usize) -> Vec<TorsionRoot> {
    torsion_bar_eigenvalues(GJ, IP, L, K_THETA, c, n).expect("exact torsion roots")
}

/// Deviation of `value` from a printed number in units of its last digit.
fn ulp_deviation(value: f64, printed: &str) -> f64 {
    let p: f64 = printed.parse().unwrap();
    let mantissa = printed.split(['E', 'e']).next().unwrap();
    let exp: i32 = printed.split(['E', 'e']).nth(1).map(|e| e.parse().unwrap()).unwrap_or(0);
    let decimals = mantissa.split('.').nth(1).map_or(0, str::len) as i32;
    let unit = 10f64.powi(exp - decimals);
    (value - p).abs() / unit
}

// ---------------------------------------------------------------------------
// A. Exact torsion bar
// ---------------------------------------------------------------------------

#[test]
fn table1_exact_column() {
    // C, mode-1 (re, im), mode-2 (re, im), as printed in Table 1.
    let table: [(f64, [&str; 4]); 6] = [
        (0.01, ["-0.234E-03", "114.8", "-0.169E-2", "348.1"]),
        (0.1, ["-0.234E-02", "114.8", "-0.169E-1", "348.1"]),
        (1.0, ["-0.234E-01", "114.8", "-0.169", "348.1"]),
        (1e2, ["-2.307", "115.1", "-15.77", "353.2"]),
        (1e3, ["-7.616", "126.7", "-9.399", "391.0"]),
        (1e4, ["-0.9585", "130.9", "-0.9605", "392.7"]),
    ];
    let mut worst: (f64, String) = (0.0, String::new());
    for (c, printed) in table {
        let r = exact(c, 2);
        let vals = [r[0].s.re, r[0].s.im, r[1].s.re, r[1].s.im];
        for (k, (&v, p)) in vals.iter().zip(printed.iter()).enumerate() {
            let dev = ulp_deviation(v, p);
            println!("C = {c:>8}: entry {k}: computed {v:>14.7e}, printed {p:>10}, {dev:.2} units");
            if dev > worst.0 {
                worst = (dev, format!("C = {c}, entry {k}"));
            }
            assert!(dev <= 2.0, "C = {c}, entry {k}: {v} vs {p}: {dev} units");
        }
        for root in &r {
            assert!(root.residual <= 1e-12, "residual {}", root.residual);
        }
    }
    println!("worst deviation: {:.2} units at {}", worst.0, worst.1);
}

#[test]
fn exact_undamped_matches_bisection() {
    let r = exact(0.0, 4);
    for (n, root) in r.iter().enumerate() {
        let w = spring_bar_omega(n + 1);
        assert!(root.s.re.abs() <= 1e-12 * w, "real part {}", root.s.re);
        assert!(((root.s.im - w) / w).abs() <= 1e-12, "{} vs {w}", root.s.im);
        assert!(root.residual <= 1e-12);
    }
}

#[test]
fn exact_heavy_damping_is_clamped_free() {
    let r = exact(1e12, 4);
    for (n, root) in r.iter().enumerate() {
        let w = (2.0 * (n + 1) as f64 - 1.0) * PI / (2.0 * L) * (GJ / IP).sqrt();
        assert!(((root.s.im - w) / w).abs() <= 1e-9, "{} vs {w}", root.s.im);
        assert!(root.s.re < 0.0 && root.s.re.abs() <= 1e-6 * w);
        assert!(root.residual <= 1e-12);
    }
    // c = +inf is the clamped bar itself.
    let r = exact(f64::INFINITY, 2);
    let w1 = PI / (2.0 * L) * (GJ / IP).sqrt();
    assert!(((r[0].s.im - w1) / w1).abs() <= 1e-14);
}

#[test]
fn exact_damping_sweep_is_robust() {
    let mut c = 1e-3;
    while c <= 1e8 {
        let r = exact(c, 3);
        for w in r.windows(2) {
            assert!(w[0].s.im < w[1].s.im);
        }
        for root in &r {
            assert!(root.s.re < 0.0 && root.s.im > 0.0, "c = {c}: {:?}", root.s);
            assert!(root.residual <= 1e-12, "c = {c}: {}", root.residual);
            // Residual checked independently on the dimensional form.
            let kappa = c64::new(0.0, -1.0) * root.s * (IP / GJ).sqrt();
            let kl = kappa * L;
            let f = kappa * GJ * kl.sin() - (root.s * c + K_THETA) * kl.cos();
            // Term sizes before cancellation: |sin|, |cos| <= cosh(Im kappa L).
            let scale = ((kappa * GJ).norm() + (root.s * c + K_THETA).norm()) * kl.im.cosh();
            assert!(f.norm() <= 1e-11 * scale, "c = {c}: {}", f.norm() / scale);
        }
        c *= 1.5;
    }
}

#[test]
fn exact_other_parameters() {
    // Soft to very stiff springs, many modes, full damping range.
    for beta in [1e-3, 0.3, 7.0, 50.0, 1e4] {
        let k = beta * GJ / L;
        for c in [0.0, 1e-2, 10.0, 100.0, 115.28, 130.0, 1e3, 1e5, 1e8] {
            let r = torsion_bar_eigenvalues(GJ, IP, L, k, c, 8).unwrap();
            for root in &r {
                assert!(root.residual <= 1e-12, "beta {beta} c {c}");
                assert!(root.s.re <= 0.0 && root.s.im >= 0.0);
            }
            // Soft springs: the first mode is a near-rigid spring-damper
            // oscillator, overdamped (a real root is returned) above
            // c ~ 2 sqrt(k I_p L) (~7 for beta = 1e-3, ~126 for beta = 0.3).
            let crit = 2.0 * (k * IP * L).sqrt();
            if beta < 1.0 && c > 0.5 * crit {
                continue;
            }
            for w in r.windows(2) {
                assert!(w[1].s.im - w[0].s.im > 1.0, "beta {beta} c {c}");
            }
            for root in &r {
                assert!(root.s.im > 0.0, "beta {beta} c {c} {:?}", root.s);
                if c == 0.0 {
                    assert_eq!(root.s.re, 0.0);
                }
            }
        }
    }
}

#[test]
fn exact_rejects_bad_input() {
    assert!(matches!(torsion_bar_eigenvalues(f64::NAN, IP, L, K_THETA, 1.0, 2), Err(ExactError::InvalidInput { .. })));
    assert!(torsion_bar_eigenvalues(GJ, -1.0, L, K_THETA, 1.0, 2).is_err());
    assert!(torsion_bar_eigenvalues(GJ, IP, L, -5.0, 1.0, 2).is_err());
    assert!(torsion_bar_eigenvalues(GJ, IP, L, K_THETA, f64::NAN, 2).is_err());
    assert!(torsion_bar_eigenvalues(GJ, IP, L, K_THETA, -1.0, 2).is_err());
    assert!(torsion_bar_eigenvalues(GJ, IP, 0.0, K_THETA, 1.0, 2).is_err());
    assert!(matches!(torsion_bar_eigenvalues(GJ, IP, L, K_THETA, 1.0, 0), Err(ExactError::NoModes)));
    // Free bar: the rigid root s = 0 is returned first.
    let r = torsion_bar_eigenvalues(GJ, IP, L, 0.0, 10.0, 2).unwrap();
    assert_eq!(r[0].s, c64::new(0.0, 0.0));
    assert!(r[1].s.im > 0.0 && r[1].s.re < 0.0);
}

// ---------------------------------------------------------------------------
// B. Finite-element model
// ---------------------------------------------------------------------------

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn omegas(sol: &FeSolution, fam: Family, n: usize) -> Vec<f64> {
    let v: Vec<f64> = sol.family_modes(fam).iter().take(n).map(|m| m.omega).collect();
    assert_eq!(v.len(), n, "not enough {fam:?} modes");
    v
}

/// Cantilever roots of `cos βL cosh βL = −1`. The 8-digit values
/// 1.8751041, 4.6940911, 7.8547574 are themselves off by up to 3.3e-8 in
/// `(βL)²`, so full precision is used to show the FE accuracy.
const BETA_L: [f64; 3] = [1.875_104_068_711_961, 4.694_091_132_974_175, 7.854_757_438_237_613];

#[test]
fn fe_nonrotating_clamped_free() {
    let blade = Blade::paper_sample().with_rpm(0.0);
    let p = blade.props_at(0.0);
    let sol = fe_modes(&blade, &FeRoot::clamped(), 200).unwrap();
    let beam = |ei: f64, b: f64| b * b * (ei / (p.mass * L.powi(4))).sqrt();
    for (fam, ei) in [(Family::Flap, p.flap_stiffness), (Family::Lag, p.lag_stiffness)] {
        for (n, w) in omegas(&sol, fam, 3).iter().enumerate() {
            let exact = beam(ei, BETA_L[n]);
            let e = rel(*w, exact);
            println!("{fam:?} {n}: fe {w:.9} exact {exact:.9} rel {e:.2e}");
            assert!(e <= 1e-7);
            // Also against the 8-digit roots, at the brief's 1e-5.
            let b8 = [1.875_104_1, 4.694_091_1, 7.854_757_4][n];
            assert!(rel(*w, beam(ei, b8)) <= 1e-5);
        }
    }
    for (n, w) in omegas(&sol, Family::Torsion, 3).iter().enumerate() {
        let exact = (2.0 * n as f64 + 1.0) * PI / (2.0 * L) * (GJ / IP).sqrt();
        let e = rel(*w, exact);
        println!("Torsion {n}: fe {w:.9} exact {exact:.9} rel {e:.2e}");
        assert!(e <= 1e-8);
    }
    // Pure families: no coupling without δ3.
    for m in &sol.modes {
        assert!(m.fractions.iter().any(|&f| f > 1.0 - 1e-12));
        assert!(!m.unstable && m.s.0 == 0.0);
    }
}

#[test]
fn fe_flap_moment_matches_cantilever_mode() {
    let blade = Blade::paper_sample().with_rpm(0.0);
    let sol = fe_modes(&blade, &FeRoot::clamped(), 100).unwrap();
    let mode = sol.family_modes(Family::Flap)[1];
    let b = BETA_L[1] / L;
    let sigma = ((BETA_L[1]).cosh() + (BETA_L[1]).cos()) / ((BETA_L[1]).sinh() + (BETA_L[1]).sin());
    let w = |x: f64| (b * x).cosh() - (b * x).cos() - sigma * ((b * x).sinh() - (b * x).sin());
    let wxx = |x: f64| b * b * ((b * x).cosh() + (b * x).cos() - sigma * ((b * x).sinh() + (b * x).sin()));
    // Scale the analytic shape to the FE one at the tip.
    let scale = mode.shape.w_at(L).re / w(L);
    let ei = blade.props_at(0.0).flap_stiffness;
    let dist = sol.flap_moment_distribution(mode, 2);
    let max = dist.iter().map(|(_, m)| m.norm()).fold(0.0, f64::max);
    for (x, m) in dist {
        let analytic = -ei * scale * wxx(x);
        assert!(m.im == 0.0);
        assert!((m.re - analytic).abs() <= 1e-3 * max, "x = {x}: {} vs {analytic}", m.re);
    }
    // Nodal values against the analytic shape.
    for (x, wn) in mode.shape.nodes.iter().zip(&mode.shape.w) {
        assert!((wn.re - scale * w(*x)).abs() <= 1e-6 * scale.abs() * w(L).abs());
    }
    // Free tip: zero moment.
    assert!(sol.flap_moment(mode, L).norm() <= 1e-3 * max);
}

#[test]
fn fe_rotating_hinged_flap_is_once_per_rev() {
    let blade = Blade::paper_sample();
    assert_eq!(blade.hub_radius, 0.0);
    let root = FeRoot::new(RootSlope::Clamped, RootSlope::Hinge { k: 0.0, c: 0.0 }, RootSlope::Clamped);
    let sol = fe_modes(&blade, &root, 100).unwrap();
    let w = sol.family_modes(Family::Flap)[0].omega;
    let e = rel(w, blade.omega());
    println!("hinged flap: {w} vs Omega {} rel {e:.2e}", blade.omega());
    assert!(e <= 1e-6);
}

#[test]
fn fe_delta3_90_rigid_torsion() {
    let blade = Blade::paper_sample();
    let sol = fe_modes(&blade, &FeRoot::delta3_hinge(PI / 2.0), 100).unwrap();
    // Lowest flap/torsion mode (the uncoupled lag family is not affected).
    let m = sol.modes.iter().find(|m| m.dominant() != Family::Lag).unwrap();
    let exact = blade.omega() * ((IC - IF) / (IC + IF)).sqrt();
    let e = rel(m.omega, exact);
    println!("delta3 = 90: {} vs {exact} rel {e:.2e}, fractions {:?}", m.omega, m.fractions);
    assert!(e <= 1e-6);
    assert_eq!(m.dominant(), Family::Torsion);
    assert!(m.fractions[2] > 1.0 - 1e-9);
    // The next two flap-family modes are the clamped flap modes: w'(0) = 0.
    for f in sol.family_modes(Family::Flap).iter().take(2) {
        assert_eq!(f.shape.w_x[0], c64::new(0.0, 0.0));
    }
}

#[test]
fn fe_delta3_90_divergence_is_reported_unstable() {
    // Swapped inertias: the propeller moment destabilizes the free pitch.
    let mut blade = Blade::paper_sample();
    if let Sections::Uniform(p) = &mut blade.sections {
        std::mem::swap(&mut p.chordwise_inertia, &mut p.flapwise_inertia);
    }
    let sol = fe_modes(&blade, &FeRoot::delta3_hinge(PI / 2.0), 40).unwrap();
    let m = &sol.modes[0];
    assert!(m.unstable && m.omega == 0.0 && m.s.1 == 0.0);
    let exact = blade.omega() * ((IC - IF) / (IC + IF)).sqrt();
    assert!(rel(m.s.0, exact) <= 1e-10);
    assert_eq!(m.dominant(), Family::Torsion);
}

#[test]
fn fe_torsion_spring_and_damper_match_exact() {
    let blade = Blade::paper_sample().with_rpm(0.0);
    let tors = |c: f64| {
        let root = FeRoot::new(RootSlope::Clamped, RootSlope::Clamped, RootSlope::Hinge { k: K_THETA, c });
        fe_modes(&blade, &root, 100).unwrap()
    };
    // Undamped: x tan x = kL/GJ.
    let sol = tors(0.0);
    for (n, w) in omegas(&sol, Family::Torsion, 3).iter().enumerate() {
        let exact = spring_bar_omega(n + 1);
        let e = rel(*w, exact);
        println!("spring torsion {n}: fe {w:.9} exact {exact:.9} rel {e:.2e}");
        assert!(e <= 1e-7);
    }
    // Damped: against the exact complex roots.
    for c in [1.0, 1e2, 1e3, 1e4] {
        let sol = tors(c);
        let fe: Vec<c64> = sol.family_modes(Family::Torsion).iter().take(2).map(|m| m.s_c64()).collect();
        let ex = exact(c, 2);
        for (n, (a, b)) in fe.iter().zip(ex.iter()).enumerate() {
            let e = (a - b.s).norm() / b.s.norm();
            let ere = ((a.re - b.s.re) / b.s.re).abs();
            println!("c = {c}: mode {n}: fe {a:.7} exact {:.7} |rel| {e:.2e} re rel {ere:.2e}", b.s);
            assert!(e <= 1e-4);
            assert!(ere <= 1e-4);
        }
        // The damper's relaxation root exists for c > sqrt(GJ I_p).
        if c > (GJ * IP).sqrt() {
            assert!(!sol.real_modes.is_empty());
            assert!(sol.real_modes.iter().all(|m| m.s.0 < 0.0));
        }
    }
}

fn lowest_by_family(sol: &FeSolution, n: usize) -> Vec<f64> {
    let mut v = Vec::new();
    for fam in [Family::Lag, Family::Flap, Family::Torsion] {
        v.extend(omegas(sol, fam, n));
    }
    v
}

#[test]
fn fe_convergence_delta3_30() {
    let blade = Blade::paper_sample();
    let root = FeRoot::delta3_hinge(30f64.to_radians());
    let a = lowest_by_family(&fe_modes(&blade, &root, 100).unwrap(), 3);
    let b = lowest_by_family(&fe_modes(&blade, &root, 200).unwrap(), 3);
    for (x, y) in a.iter().zip(&b) {
        let e = rel(*x, *y);
        println!("delta3 = 30: n=100 {x:.9} n=200 {y:.9} rel {e:.2e}");
        assert!(e <= 1e-5);
    }
}

#[test]
fn fe_convergence_articulated_damped() {
    // Hinges with springs and dampers on all three families, rotating.
    let blade = Blade::paper_sample();
    let root =
        FeRoot::new(RootSlope::Hinge { k: 1e5, c: 50.0 }, RootSlope::Hinge { k: 1e3, c: 10.0 }, RootSlope::Hinge { k: K_THETA, c: 100.0 });
    let sa = fe_modes(&blade, &root, 60).unwrap();
    let sb = fe_modes(&blade, &root, 120).unwrap();
    for fam in [Family::Lag, Family::Flap, Family::Torsion] {
        let a = sa.family_modes(fam);
        let b = sb.family_modes(fam);
        for (x, y) in a.iter().zip(&b).take(3) {
            let e = (x.s_c64() - y.s_c64()).norm() / y.s_c64().norm();
            println!("{fam:?}: {:?} vs {:?} rel {e:.2e}", x.s, y.s);
            assert!(e <= 1e-5);
            assert!(x.s.0 < 0.0);
        }
    }
}

#[test]
fn fe_tabulated_uniform_equals_uniform() {
    let blade = Blade::paper_sample();
    let p = blade.props_at(0.0);
    let tab = Blade {
        sections: Sections::Tabulated(vec![Station { x: 0.0, props: p }, Station { x: 1.234, props: p }, Station { x: L, props: p }]),
        ..blade.clone()
    };
    let root = FeRoot::delta3_hinge(0.5);
    let a = fe_modes(&blade, &root, 37).unwrap();
    let b = fe_modes(&tab, &root, 37).unwrap();
    for (x, y) in a.modes.iter().zip(&b.modes).take(10) {
        assert!(rel(x.omega, y.omega) <= 1e-11);
    }
    // A tapered blade converges as well.
    let tip = SectionProps { mass: 0.5 * p.mass, flap_stiffness: 0.5 * p.flap_stiffness, ..p };
    let taper = Blade {
        sections: Sections::Tabulated(vec![Station { x: 0.0, props: p }, Station { x: 3.0, props: p }, Station { x: L, props: tip }]),
        ..blade
    };
    let a = fe_modes(&taper, &FeRoot::clamped(), 50).unwrap();
    let b = fe_modes(&taper, &FeRoot::clamped(), 100).unwrap();
    for (x, y) in a.modes.iter().zip(&b.modes).take(6) {
        assert!(rel(x.omega, y.omega) <= 1e-5);
    }
}

#[test]
fn fe_rejects_bad_input() {
    let blade = Blade::paper_sample();
    let root = FeRoot::clamped();
    assert!(matches!(fe_modes(&blade, &root, 0), Err(FeError::ElementCount { .. })));
    let mut bad = blade.clone();
    bad.length = f64::NAN;
    assert!(fe_modes(&bad, &root, 10).is_err());
    let mut bad = blade.clone();
    bad.rotor_speed_rpm = -1.0;
    assert!(fe_modes(&bad, &root, 10).is_err());
    let mut bad = blade.clone();
    if let Sections::Uniform(p) = &mut bad.sections {
        p.mass = -1.0;
    }
    assert!(matches!(fe_modes(&bad, &root, 10), Err(FeError::InvalidSection { .. })));
    let bad = Blade { sections: Sections::Tabulated(vec![]), ..blade.clone() };
    assert!(fe_modes(&bad, &root, 10).is_err());
    let hinge = FeRoot::new(RootSlope::Hinge { k: f64::NAN, c: 0.0 }, RootSlope::Clamped, RootSlope::Clamped);
    assert!(fe_modes(&blade, &hinge, 10).is_err());
    let hinge = FeRoot::new(RootSlope::Clamped, RootSlope::Hinge { k: 0.0, c: -1.0 }, RootSlope::Clamped);
    assert!(fe_modes(&blade, &hinge, 10).is_err());
    assert!(fe_modes(&blade, &FeRoot::delta3_hinge(f64::INFINITY), 10).is_err());
    let opts = FeOptions { max_modes: 5, ..FeOptions::new(20) };
    assert_eq!(fe_modes_with(&blade, &root, &opts).unwrap().modes.len(), 5);
}
