//! Time, frequency and periodic response (docs/response.md),
//! against exact solutions (Euler–Bernoulli receptance and static
//! deflection, the exact torsion bar, the free decay of an eigenvalue), an
//! independent integration (coordinate elimination through the null space
//! of R1, classical Runge–Kutta on the reduced ODE) and the FE reference.

use auxblade::modal::{Family, Options};
use auxblade::response::{self, Alpha, Initial, Probe, SimulateOptions};
use auxblade::{Blade, ConstraintSet, Study};

fn set(src: &str) -> ConstraintSet {
    ConstraintSet::from_text("test.aux", src).unwrap_or_else(|e| panic!("{e:?}"))
}

fn study(blade: Blade, src: &str, sets: &[(&str, f64)]) -> Study {
    let sets: Vec<(String, f64)> = sets.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    Study::new(blade, set(src), &sets, Options::default()).expect("study")
}

fn paper(rpm: f64, per_series: usize) -> Blade {
    let b = Blade::paper_sample().with_rpm(rpm);
    let c = auxblade::model::blade::Coordinates { lag: per_series, flap: per_series, torsion: per_series, ..b.coordinates };
    b.with_coordinates(c)
}

fn table1() -> String {
    std::fs::read_to_string("examples/constraints/table1.aux").unwrap()
}

/// Upward zero crossings (linear interpolation) and peaks (parabolic
/// interpolation) of a sampled signal.
fn crossings_and_peaks(t: &[f64], y: &[f64]) -> (Vec<f64>, Vec<(f64, f64)>) {
    let mut up = Vec::new();
    let mut peaks = Vec::new();
    for i in 1..y.len() {
        if y[i - 1] < 0.0 && y[i] >= 0.0 {
            up.push(t[i - 1] + (t[i] - t[i - 1]) * (-y[i - 1]) / (y[i] - y[i - 1]));
        }
        if i + 1 < y.len() && y[i] > y[i - 1] && y[i] >= y[i + 1] && y[i] > 0.0 {
            let (a, b, c) = (y[i - 1], y[i], y[i + 1]);
            let d = a - 2.0 * b + c;
            let off = if d != 0.0 { 0.5 * (a - c) / d } else { 0.0 };
            let h = t[i] - t[i - 1];
            peaks.push((t[i] + off * h, b - 0.25 * (a - c) * off));
        }
    }
    (up, peaks)
}

/// Frequency (rad/s) and decay rate (1/s, negative when decaying) measured
/// from a free decay: periods between the first and last upward crossing,
/// log decrement between the first and last peak.
fn measured(t: &[f64], y: &[f64]) -> (f64, f64) {
    let (up, peaks) = crossings_and_peaks(t, y);
    assert!(up.len() >= 3 && peaks.len() >= 3, "too few cycles: {} crossings, {} peaks", up.len(), peaks.len());
    let period = (up[up.len() - 1] - up[0]) / (up.len() - 1) as f64;
    let (p0, p1) = (peaks[0], peaks[peaks.len() - 1]);
    (2.0 * std::f64::consts::PI / period, (p1.1 / p0.1).ln() / (p1.0 - p0.0))
}

/// A free decay from mode `m` of `st`, probed at `probe`: (ω, σ) measured
/// against the eigenvalue, and the largest condition residual.
fn free_decay(st: &Study, m: usize, probe: &str, periods: f64, per_period: f64) -> ((f64, f64), (f64, f64), f64) {
    let sol = st.solve().unwrap();
    let s = sol.modes[m].eigenvalue;
    let period = 2.0 * std::f64::consts::PI / s[1];
    let p = Probe::new(st, probe).unwrap();
    let opts = SimulateOptions {
        t_end: periods * period,
        dt: period / per_period,
        rho_inf: 1.0,
        initial: Initial::Mode { index: m, amplitude: 0.01 },
        ..Default::default()
    };
    let h = response::simulate(st, &[p], &opts).unwrap();
    (measured(&h.t, &h.probes[0]), (s[1], s[0]), h.max_residual)
}

#[test]
fn free_decay_matches_the_eigenvalue_table1_torsion_damped() {
    // Table 1 torsion with C = 100 N m s/rad: a velocity row (Eq. 29d).
    let st = study(paper(0.0, 5), &table1(), &[("c_theta", 100.0)]);
    let sol = st.solve().unwrap();
    let m = sol.modes.iter().position(|m| m.dominant == Family::Torsion && m.eigenvalue[1] > 0.0).unwrap();
    let ((w, sigma), (w0, sigma0), res) = free_decay(&st, m, "phi@x=L", 12.0, 400.0);
    assert!(((w - w0) / w0).abs() < 5e-3, "frequency {w} vs eigenvalue {w0}");
    assert!(((sigma - sigma0) / sigma0).abs() < 5e-3, "decay rate {sigma} vs eigenvalue {sigma0}");
    assert!(res <= 1e-9, "condition residual {res:e}");
}

#[test]
fn free_decay_matches_the_eigenvalue_articulated_with_three_dampers() {
    // The articulated blade at 286 rpm with all three root dampers: three
    // velocity rows (Eqs. 29b–d) and B̃ ≠ 0.
    let src = std::fs::read_to_string("examples/constraints/articulated.aux").unwrap();
    let st = study(paper(286.0, 5), &src, &[("c_zeta", 2000.0), ("c_beta", 300.0), ("c_theta", 100.0)]);
    let sol = st.solve().unwrap();
    for (family, probe) in [(Family::Lag, "v@x=L"), (Family::Flap, "w@x=L"), (Family::Torsion, "phi@x=L")] {
        let m = sol.modes.iter().position(|m| m.dominant == family && m.eigenvalue[1] > 0.0).unwrap();
        let ((w, sigma), (w0, sigma0), res) = free_decay(&st, m, probe, 10.0, 400.0);
        assert!(((w - w0) / w0).abs() < 5e-3, "{family:?}: frequency {w} vs eigenvalue {w0}");
        assert!(((sigma - sigma0) / sigma0).abs() < 5e-3, "{family:?}: decay rate {sigma} vs eigenvalue {sigma0}");
        assert!(res <= 1e-9, "{family:?}: condition residual {res:e}");
    }
}

#[test]
fn energy_is_kept_with_rho_one_and_lost_at_the_documented_rate_below() {
    // The rotating cantilever (286 rpm), undamped, constant conditions: the
    // Jacobi energy ½q̇ᵀÃq̇ + ½qᵀC̃q is invariant. Start from a mix of the
    // first flap and first torsion modes.
    let src = std::fs::read_to_string("examples/constraints/cantilever.aux").unwrap();
    let st = study(paper(286.0, 5), &src, &[]);
    let sol = st.solve().unwrap();
    let flap = sol.modes.iter().position(|m| m.dominant == Family::Flap && m.eigenvalue[1] > 0.0).unwrap();
    let w = sol.modes[flap].eigenvalue[1];
    let period = 2.0 * std::f64::consts::PI / w;
    let opts = SimulateOptions {
        t_end: 100.0 * period,
        dt: period / 50.0,
        rho_inf: 1.0,
        initial: Initial::Mode { index: flap, amplitude: 0.05 },
        every: 50,
        ..Default::default()
    };
    let h = response::simulate(&st, &[], &opts).unwrap();
    let e0 = h.energy[0];
    let drift = h.energy.iter().map(|e| ((e - e0) / e0).abs()).fold(0.0, f64::max);
    assert!(drift <= 1e-6, "energy drift {drift:e} over 100 periods");
    // ρ∞ = 0.6: a single mode loses energy by the square of the scheme's
    // spectral radius at hω per step.
    let alpha = Alpha::new(0.6);
    let per_period = 20.0;
    let opts = SimulateOptions { rho_inf: 0.6, dt: period / per_period, t_end: 10.0 * period, every: 1, ..opts };
    let h = response::simulate(&st, &[], &opts).unwrap();
    let steps = (h.t.len() - 1) as f64;
    let got = (h.energy[h.energy.len() - 1] / h.energy[0]).ln() / steps;
    let want = 2.0 * alpha.spectral_radius(w * h.dt).ln();
    assert!(want < -1e-4, "the scheme dissipates at this step: {want}");
    assert!(((got - want) / want).abs() < 2e-2, "energy loss per step {got:e}, scheme's rate {want:e}");
}

#[test]
fn order_two_in_the_step_against_the_exact_modal_solution() {
    // A damped mode of the articulated blade evolves as Re(X e^{st}); the
    // error at t_end falls by 4 when the step halves.
    let src = std::fs::read_to_string("examples/constraints/articulated.aux").unwrap();
    let st = study(paper(286.0, 5), &src, &[("c_beta", 300.0)]);
    let sol = st.solve().unwrap();
    let m = sol.modes.iter().position(|m| m.dominant == Family::Flap && m.eigenvalue[1] > 0.0).unwrap();
    let s = faer::c64::new(sol.modes[m].eigenvalue[0], sol.modes[m].eigenvalue[1]);
    let q = &sol.modes[m].q;
    let big = q.iter().copied().max_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap();
    let period = 2.0 * std::f64::consts::PI / s.im;
    let t_end = 2.0 * period;
    let exact: Vec<f64> = q.iter().map(|x| (x / big * 0.01 * (s * t_end).exp()).re).collect();
    let err = |per_period: f64| {
        let opts = SimulateOptions {
            t_end,
            dt: period / per_period,
            rho_inf: 0.8,
            initial: Initial::Mode { index: m, amplitude: 0.01 },
            ..Default::default()
        };
        let h = response::simulate(&st, &[], &opts).unwrap();
        let last = h.q.last().unwrap();
        last.iter().zip(&exact).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt() / exact.iter().map(|b| b * b).sum::<f64>().sqrt()
    };
    let (e1, e2, e3) = (err(50.0), err(100.0), err(200.0));
    let (p1, p2) = ((e1 / e2).log2(), (e2 / e3).log2());
    assert!((1.8..2.3).contains(&p1) && (1.8..2.3).contains(&p2), "orders {p1:.3}, {p2:.3} (errors {e1:e}, {e2:e}, {e3:e})");
}

/// The exact Euler–Bernoulli tip receptance w(L)/F of a uniform clamped–
/// free beam under a tip force F cos ωt: (sin βL cosh βL − cos βL sinh βL)
/// / (EI β³ (1 + cos βL cosh βL)), β⁴ = mω²/EI; L³/(3EI) at ω = 0.
fn eb_tip_receptance(ei: f64, m: f64, l: f64, w: f64) -> f64 {
    if w == 0.0 {
        return l.powi(3) / (3.0 * ei);
    }
    let b = (m * w * w / ei).powf(0.25);
    let bl = b * l;
    (bl.sin() * bl.cosh() - bl.cos() * bl.sinh()) / (ei * b.powi(3) * (1.0 + bl.cos() * bl.cosh()))
}

const TIP_FORCE: &str = "param F0 = 100
at x = 0:
  v' = 0; w' = 0; phi = 0
at x = L:
  load on w = F0*cos(omega*t)
";

#[test]
fn static_tip_deflection_is_fl3_over_3ei() {
    // The cantilever modes have no tip shear, so a tip force converges
    // algebraically (5.6e-5 at 10 per series): the error must fall fast.
    let tip = |per: usize| {
        let st = study(paper(0.0, per), TIP_FORCE, &[]);
        let forcing = response::Forcing::new(&st).unwrap();
        let p = Probe::new(&st, "w@x=L").unwrap();
        let out = response::frequency_response(&st.system, &forcing, &[0.0]).unwrap();
        let ei = st.blade.props_at(0.0).flap_stiffness;
        (p.amplitude(&out[0].q, 0.0), 100.0 * st.blade.length.powi(3) / (3.0 * ei), st, out)
    };
    let (got10, want, _, _) = tip(10);
    let (got20, _, st, out) = tip(20);
    let (e10, e20) = (((got10.re - want) / want).abs(), ((got20.re - want) / want).abs());
    assert!(got10.im == 0.0 && e10 < 1e-4 && e20 < e10 / 4.0, "static tip deflection {got10} (10), {got20} (20) vs FL³/3EI = {want}");
    // The root reaction of the slope condition is the root bending moment
    // F·L (λ = M_eta(0) sign by R3 = R1ᵀ: the condition's force is −R1ᵀλ).
    let row = st.system.row_condition.iter().position(|&c| st.set.conditions[c].origin.text.trim() == "w' = 0").unwrap();
    let moment = out[0].lambda[row].re;
    assert!(((moment.abs() - 100.0 * st.blade.length) / (100.0 * st.blade.length)).abs() < 1e-3, "root moment {moment}");
}

#[test]
fn distributed_static_load_gives_pl4_over_8ei() {
    let src = "param p0 = 50
at x = 0:
  v' = 0; w' = 0; phi = 0
along span:
  load on w = p0
";
    let st = study(paper(0.0, 10), src, &[]);
    let forcing = response::Forcing::new(&st).unwrap();
    let p = Probe::new(&st, "w@x=L").unwrap();
    let out = response::frequency_response(&st.system, &forcing, &[0.0]).unwrap();
    let got = p.amplitude(&out[0].q, 0.0).re;
    let ei = st.blade.props_at(0.0).flap_stiffness;
    let want = 50.0 * st.blade.length.powi(4) / (8.0 * ei);
    assert!(((got - want) / want).abs() < 1e-6, "uniform load tip deflection {got} vs pL⁴/8EI = {want}");
}

#[test]
fn tip_receptance_matches_euler_bernoulli_away_from_resonance() {
    let st = study(paper(0.0, 10), TIP_FORCE, &[]);
    let forcing = response::Forcing::new(&st).unwrap();
    let p = Probe::new(&st, "w@x=L").unwrap();
    let props = st.blade.props_at(0.0);
    let (ei, m, l) = (props.flap_stiffness, props.mass, st.blade.length);
    // Undamped natural frequencies (β_n L = 1.875, 4.694, 7.855, 10.996, 14.137).
    let wn: Vec<f64> = [1.8751f64, 4.6941, 7.8548, 10.9955, 14.1372].iter().map(|b| (b / l).powi(2) * (ei / m).sqrt()).collect();
    let omegas: Vec<f64> = (1..400).map(|k| k as f64 * 0.5).filter(|w| wn.iter().all(|n| ((w - n) / n).abs() > 0.1)).collect();
    let out = response::frequency_response(&st.system, &forcing, &omegas).unwrap();
    let mut checked = 0;
    for h in &out {
        let got = p.amplitude(&h.q, h.omega) / 100.0;
        let want = eb_tip_receptance(ei, m, l, h.omega);
        assert!(got.im.abs() <= 1e-12 * got.norm(), "undamped receptance is real: {got}");
        // Near an antiresonance the receptance is small and the same
        // absolute error (the truncated modes' static share, 1e-4 of the
        // static receptance) is a large relative one: there, the absolute.
        let h0 = eb_tip_receptance(ei, m, l, 0.0);
        if want.abs() < 0.02 * h0 {
            assert!((got.re - want).abs() < 1e-4 * h0, "ω = {}: receptance {} vs Euler–Bernoulli {want}", h.omega, got.re);
            continue;
        }
        assert!(((got.re - want) / want).abs() < 5e-3, "ω = {}: receptance {} vs Euler–Bernoulli {want}", h.omega, got.re);
        checked += 1;
    }
    assert!(checked > 60, "only {checked} frequencies checked");
}

#[test]
fn prescribed_root_pitch_reaction_is_the_exact_torsion_moment() {
    // φ(0, t) = θ0 sin ωt on a free torsion bar: φ = θ0 sin ωt
    // cos(κ(L−x))/cos κL, κ = ω√(I_p/GJ); the root moment
    // M_x(0) = GJ φ'(0) = GJ κ tan(κL) θ0 sin ωt is the row's λ.
    let src = "param theta0 = 0.02
param Om = 40
at x = 0:
  v' = 0; w' = 0
  phi = theta0*sin(Om*t)
";
    let st = study(paper(0.0, 10), src, &[]);
    let props = st.blade.props_at(0.0);
    let (gj, ip, l) = (props.torsion_stiffness, props.chordwise_inertia + props.flapwise_inertia, st.blade.length);
    let w = 40.0;
    let kappa = w * (ip / gj).sqrt();
    let amp = gj * kappa * (kappa * l).tan() * 0.02;
    let row = st.system.row_condition.iter().position(|&c| st.set.conditions[c].rest_uses_time).unwrap();
    // Periodic response in Ωt with Ω = ω: harmonic 1 (sin ωt = Re(−i e^{iωt})).
    let forcing = response::Forcing::new(&st).unwrap();
    let (h, above) = response::periodic_response(&st.system, &forcing, w, &[1]).unwrap();
    assert!(above < 1e-12, "a pure harmonic: {above:e}");
    let lam = h[0].lambda[row];
    assert!((lam.re.abs()) < 1e-9 * amp.abs() && ((-lam.im - amp) / amp).abs() < 1e-4, "λ̂ = {lam}, exact −i·{amp}");
    // In time, from the steady state at t = 0: λ(t) follows the exact
    // moment at every step.
    let q0: Vec<f64> = h[0].q.iter().map(|x| x.re).collect();
    let v0: Vec<f64> = h[0].q.iter().map(|x| (x * faer::c64::new(0.0, w)).re).collect();
    let period = 2.0 * std::f64::consts::PI / w;
    // ρ∞ < 1 damps the start-up oscillation of period 2h that the
    // multipliers of a driven position row carry (docs/response.md).
    let opts = SimulateOptions {
        t_end: 3.0 * period,
        dt: period / 400.0,
        rho_inf: 0.9,
        initial: Initial::State { q: q0, v: v0 },
        ..Default::default()
    };
    let hist = response::simulate(&st, &[], &opts).unwrap();
    assert!(hist.warnings.is_empty(), "a consistent start: {:?}", hist.warnings);
    let err =
        |skip: usize| hist.t.iter().zip(&hist.lambda).skip(skip).map(|(t, l)| (l[row] - amp * (w * t).sin()).abs()).fold(0.0, f64::max);
    let (all, late) = (err(0), err(hist.t.len() / 2));
    assert!(all < 2e-3 * amp.abs() && late < 2e-4 * amp.abs(), "λ(t) off the exact moment by {all} (after 1.5 periods {late}) of {amp}");
    assert!(hist.max_residual <= 1e-9, "residual {:e}", hist.max_residual);
}

/// q(t) of `st` by the paper's coordinate elimination (Sec. II.D): q = Z y
/// with Z an orthonormal basis of the null space of R1 (R2 = 0, r = 0), the
/// plain ODE ZᵀÃZ ÿ + ZᵀB̃Z ẏ + ZᵀC̃Z y = Zᵀf̃(t) integrated by classical
/// Runge–Kutta (a different method, sharing only Ã, B̃, C̃, R1 and f̃(t)).
fn reduced_rk4(st: &Study, forcing_omega: f64, t_end: f64, steps: usize) -> Vec<f64> {
    use nalgebra::{DMatrix, DVector};
    let sys = &st.system;
    assert!(sys.r2_is_zero() && sys.stiff.is_empty());
    let (n, nl) = (sys.n(), sys.n_lambda());
    let dm = |m: &faer::Mat<f64>| DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
    let (a, b, c, r1) = (dm(&sys.a), dm(&sys.b), dm(&sys.c), dm(&sys.r1));
    let svd = r1.clone().svd(false, true);
    let vt = svd.v_t.unwrap();
    // Full V from the SVD of R1ᵀR1 padded: use the eigenvectors of R1ᵀR1.
    let g = r1.transpose() * &r1;
    let eig = nalgebra::SymmetricEigen::new(g);
    let tol = 1e-10 * eig.eigenvalues.max();
    let cols: Vec<usize> = (0..n).filter(|&i| eig.eigenvalues[i] <= tol).collect();
    assert_eq!(cols.len(), n - nl, "rank of R1 ({} rows from the SVD)", vt.nrows());
    let z = DMatrix::from_fn(n, cols.len(), |i, j| eig.eigenvectors[(i, cols[j])]);
    let (ar, br, cr) = (z.transpose() * &a * &z, z.transpose() * &b * &z, z.transpose() * &c * &z);
    let ainv = ar.try_inverse().unwrap();
    let forcing = response::Forcing::new(st).unwrap();
    let m = z.ncols();
    let rhs = |t: f64, y: &DVector<f64>, yd: &DVector<f64>| {
        let (mut f, mut r) = (vec![0.0; n], vec![0.0; nl]);
        forcing.eval(t, forcing_omega, &mut f, &mut r);
        let fr = z.transpose() * DVector::from_column_slice(&f);
        &ainv * (fr - &br * yd - &cr * y)
    };
    let (mut y, mut yd) = (DVector::zeros(m), DVector::zeros(m));
    let h = t_end / steps as f64;
    for k in 0..steps {
        let t = k as f64 * h;
        let k1v = rhs(t, &y, &yd);
        let k1x = yd.clone();
        let k2v = rhs(t + h / 2.0, &(&y + &k1x * (h / 2.0)), &(&yd + &k1v * (h / 2.0)));
        let k2x = &yd + &k1v * (h / 2.0);
        let k3v = rhs(t + h / 2.0, &(&y + &k2x * (h / 2.0)), &(&yd + &k2v * (h / 2.0)));
        let k3x = &yd + &k2v * (h / 2.0);
        let k4v = rhs(t + h, &(&y + &k3x * h), &(&yd + &k3v * h));
        let k4x = &yd + &k3v * h;
        y += (k1x + k2x * 2.0 + k3x * 2.0 + k4x) * (h / 6.0);
        yd += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
    }
    (z * y).iter().copied().collect()
}

#[test]
fn generalized_alpha_agrees_with_elimination_and_runge_kutta() {
    // The rotating articulated blade with root springs (no dampers), a 1P
    // tip flap load and a distributed lag load: forced from rest.
    let src = std::fs::read_to_string("examples/constraints/articulated.aux").unwrap()
        + "at x = L:\n  load on w = 200*sin(omega*t)\nalong span:\n  load on v = 10*(x/L)^2*cos(Omega*t)\n";
    let st = study(paper(286.0, 5), &src, &[]);
    let w = st.system.omega;
    let t_end = 0.3;
    let q_rk = reduced_rk4(&st, w, t_end, 60_000);
    let opts = SimulateOptions { t_end, dt: 2e-5, rho_inf: 1.0, forcing_omega: w, ..Default::default() };
    let h = response::simulate(&st, &[], &opts).unwrap();
    assert!(h.warnings.is_empty(), "{:?}", h.warnings);
    let q = h.q.last().unwrap();
    let err = q.iter().zip(&q_rk).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt() / q_rk.iter().map(|b| b * b).sum::<f64>().sqrt();
    assert!(err < 1e-5, "generalized-α vs elimination + RK4: {err:e}");
    assert!(h.max_residual <= 1e-9, "{:e}", h.max_residual);
}

#[test]
fn harmonic_response_is_the_steady_state_of_a_long_integration() {
    // Table 1 torsion with a heavy damper and a tip torque M0 sin(ωt): the
    // transient dies, the steady amplitude is the harmonic one.
    let src = table1() + "param M0 = 50\nparam W = 150\nat x = L:\n  load on phi = M0*sin(W*t)\n";
    let st = study(paper(0.0, 5), &src, &[("c_theta", 400.0)]);
    let p = Probe::new(&st, "phi@x=L").unwrap();
    let w = 150.0;
    let forcing = response::Forcing::new(&st).unwrap();
    let (hm, _) = response::periodic_response(&st.system, &forcing, w, &[1]).unwrap();
    let amp = p.amplitude(&hm[0].q, w);
    let sol = st.solve().unwrap();
    let slowest = sol.modes.iter().map(|m| -m.eigenvalue[0]).filter(|s| *s > 0.0).fold(f64::INFINITY, f64::min);
    let period = 2.0 * std::f64::consts::PI / w;
    let t_end = (12.0 / slowest / period).ceil() * period;
    let opts = SimulateOptions { t_end, dt: period / 200.0, rho_inf: 0.9, ..Default::default() };
    let h = response::simulate(&st, &[p], &opts).unwrap();
    // The last period: fit a cos + b sin.
    let k0 = h.t.len() - 201;
    let (mut a, mut b) = (0.0, 0.0);
    for k in k0..h.t.len() - 1 {
        let th = w * h.t[k];
        a += h.probes[0][k] * th.cos() * 2.0 / 200.0;
        b += h.probes[0][k] * th.sin() * 2.0 / 200.0;
    }
    // q = Re(X e^{iωt}) = Re X cos − Im X sin.
    let (ra, rb) = (amp.re, -amp.im);
    let e = ((a - ra).powi(2) + (b - rb).powi(2)).sqrt() / amp.norm();
    assert!(e < 5e-3, "steady state ({a}, {b}) vs harmonic ({ra}, {rb}): {e:e}");
}

#[test]
fn free_tip_static_pitch_is_mc_over_kp_at_zero_rpm() {
    // The controller moment acts between the tip and the blade, the spring
    // restrains it: at 0 rpm the inboard blade carries no torque and the
    // tip pitches by exactly M_c/k_p, stiff or soft.
    let src = std::fs::read_to_string("examples/constraints/free_tip.aux").unwrap();
    for gj_scale in [1.0, 100.0] {
        let mut blade = paper(0.0, 8);
        blade = scale_gj(blade, gj_scale);
        let st = study(blade, &src, &[("k_p", 5000.0), ("M_c", 30.0)]);
        let forcing = response::Forcing::new(&st).unwrap();
        let out = response::frequency_response(&st.system, &forcing, &[0.0]).unwrap();
        let tip = Probe::new(&st, "phi@x=L").unwrap().amplitude(&out[0].q, 0.0).re;
        let jump = Probe::new(&st, "jump(phi)@x=0.9*L").unwrap().amplitude(&out[0].q, 0.0).re;
        let want = 30.0 / 5000.0;
        assert!(
            ((tip - want) / want).abs() < 1e-6 && ((jump - want) / want).abs() < 1e-6,
            "GJ×{gj_scale}: tip {tip}, jump {jump}, M_c/k_p = {want}"
        );
    }
}

fn scale_gj(blade: Blade, k: f64) -> Blade {
    let mut src = std::fs::read_to_string("examples/blades/paper_0rpm.toml").unwrap();
    let gj = blade.props_at(0.0).torsion_stiffness;
    src = src.replace("torsion_stiffness = 7.1746e4", &format!("torsion_stiffness = {}", gj * k));
    src = src.replace("lag = 5 ", "lag = 8 ").replace("flap = 5\n", "flap = 8\n").replace("torsion = 5 ", "torsion = 8 ");
    Blade::from_toml_str(&src).unwrap()
}

#[test]
fn the_scheme_dissipates_rho_inf_at_infinite_frequency() {
    for rho in [0.0, 0.5, 0.9, 1.0] {
        let a = Alpha::new(rho);
        let far = a.spectral_radius(1e6);
        assert!((far - rho).abs() < 1e-3, "ρ∞ = {rho}: spectral radius at hω = 1e6 is {far}");
        // Second order: 1 − ρ(hω) = O((hω)⁴) ... dissipation is small at small hω.
        assert!(1.0 - a.spectral_radius(0.01) < 1e-6, "ρ∞ = {rho}: {}", a.spectral_radius(0.01));
    }
}

#[test]
fn time_enters_only_loads_and_right_hand_sides() {
    use auxblade_grammar::Code;
    for (src, code) in [
        ("at x = 0:\n  phi - sin(t)*w' = 0", Code::TimeCoefficient),
        ("at x = 0:\n  spring 1 + t on phi", Code::TimeCoefficient),
        ("at x = t:\n  phi = 0", Code::BadStation),
        ("at x = 0:\n  dot(phi) = dot(sin(t))", Code::BadCall),
        ("along span:\n  phi = 0", Code::AlongSpan),
        ("along span:\n  load on w = -jump(w)", Code::AlongSpan),
        ("along span:\n  load on w = -sin(t)*w", Code::TimeCoefficient),
        ("param t = 1", Code::ReservedName),
    ] {
        let e = auxblade_grammar::compile(src).expect_err(src);
        assert_eq!(e.0[0].code, code, "{src}: {:?}", e.0[0]);
    }
    let p = auxblade_grammar::compile(
        "param th = 0.1\nat x = 0:\n  phi = th*sin(Omega*t)\n  load on w = 3*cos(omega*t) - 2*w\nalong span:\n  load on w = x^2*sin(t)",
    )
    .unwrap();
    assert!(p.conditions.iter().all(|c| c.rest().uses_time()) && p.distributed.len() == 1);
}

#[test]
fn probes_compile_with_sides_rates_and_parameters() {
    use auxblade_grammar::compile_probe;
    let names = vec!["a".to_string()];
    let p = compile_probe("dot(jump(w'))@x=a*L", &names).unwrap();
    assert_eq!(p.quantity.to_string(), "dot(jump(w'))");
    assert_eq!(compile_probe("M_eta@x=0", &names).unwrap().quantity.to_string(), "M_eta");
    for bad in ["phi", "phi@L", "2*phi@x=L", "phi+w@x=0", "phi@x=b", "phi@x=EI_flap"] {
        assert!(compile_probe(bad, &names).is_err(), "{bad} accepted");
    }
}

// ---------------------------------------------------------------------
// Nonlinear conditions and loads.

/// The decay law of ẍ + ω²x + c|ẋ|ẋ = 0 by equivalent linearization:
/// A(t) = A0 / (1 + (4/3π) c ω A0 t).
#[test]
fn quadratic_damper_on_one_torsion_mode_follows_the_decay_law() {
    let mut blade = paper(0.0, 1);
    blade = blade.with_coordinates(auxblade::model::blade::Coordinates { lag: 1, flap: 1, torsion: 1, ..blade.coordinates });
    let p = blade.props_at(0.0);
    let inertia = (p.chordwise_inertia + p.flapwise_inertia) * blade.length;
    let (w, c, a0) = (20.0, 0.4, 0.05);
    let src = "param k\nparam c2\nat x = 0:\n  v' = 0; w' = 0\n  spring k on phi\n  load on phi = -c2*dot(phi)*abs(dot(phi))\n";
    let st = study(blade, src, &[("k", w * w * inertia), ("c2", c * inertia)]);
    assert_eq!(st.set.nonlinear(), vec![3]);
    let n = st.system.n();
    let mut q = vec![0.0; n];
    q[n - 1] = a0;
    let period = 2.0 * std::f64::consts::PI / w;
    let opts = SimulateOptions {
        t_end: 40.0 * period,
        dt: period / 200.0,
        rho_inf: 1.0,
        initial: Initial::State { q, v: vec![0.0; n] },
        ..Default::default()
    };
    let probe = Probe::new(&st, "phi@x=L").unwrap();
    let h = response::simulate(&st, &[probe], &opts).unwrap();
    let (_, peaks) = crossings_and_peaks(&h.t, &h.probes[0]);
    assert!(peaks.len() > 35, "{} peaks", peaks.len());
    let law = |t: f64| a0 / (1.0 + 4.0 / (3.0 * std::f64::consts::PI) * c * w * a0 * t);
    for &(t, a) in &peaks {
        assert!(((a - law(t)) / law(t)).abs() < 0.02, "t = {t}: amplitude {a} vs the decay law {}", law(t));
    }
    // It did decay: by a factor of about 2 over the run.
    assert!(peaks.last().unwrap().1 < 0.6 * a0);
}

const HYDRAULIC: &str = "param k_theta = 67787
param c2 = 20
at x = 0:
  v' = 0; w' = 0
  spring k_theta on phi
  load on phi = -c2*dot(phi)*abs(dot(phi))
  M_x - k_theta*phi - c2*dot(phi)*abs(dot(phi)) = 0
";

#[test]
fn hydraulic_damper_on_the_full_blade_converges_in_the_step_and_holds_its_condition() {
    // Table 1's blade with a quadratic root damper acting in two places:
    // a nonlinear load and a nonlinear natural condition (Eq. 29d).
    let st = study(paper(0.0, 5), HYDRAULIC, &[]);
    assert_eq!(st.set.nonlinear().len(), 2);
    let sol = st.solve().unwrap();
    let m = sol.modes.iter().position(|m| m.dominant == Family::Torsion && m.eigenvalue[1] > 0.0).unwrap();
    let period = 2.0 * std::f64::consts::PI / sol.modes[m].eigenvalue[1];
    let run = |per: f64| {
        let opts = SimulateOptions {
            t_end: 5.0 * period,
            dt: period / per,
            rho_inf: 0.9,
            initial: Initial::Mode { index: m, amplitude: 0.05 },
            ..Default::default()
        };
        let p = Probe::new(&st, "phi@x=L").unwrap();
        let h = response::simulate(&st, &[p], &opts).unwrap();
        assert!(h.max_residual <= 1e-9, "condition residual {:e}", h.max_residual);
        (*h.probes[0].last().unwrap(), h.probes[0][0])
    };
    // Second order in the step asymptotically (the kink of |φ̇| at each
    // turn of the motion slows it at coarse steps: ratios 2.7, 3.5 from
    // 100 per period): converging.
    let (a, start) = run(200.0);
    let (b, _) = run(400.0);
    let (c, _) = run(800.0);
    let (d1, d2) = ((a - b).abs(), (b - c).abs());
    assert!(d2 < d1 / 3.0 && d2 < 1e-3 * start.abs(), "tip pitch at 5 periods: {a}, {b}, {c}");
    // The damper took energy: the tip pitch amplitude fell.
    let (_, peaks) = {
        let opts = SimulateOptions {
            t_end: 5.0 * period,
            dt: period / 200.0,
            rho_inf: 0.9,
            initial: Initial::Mode { index: m, amplitude: 0.05 },
            ..Default::default()
        };
        let h = response::simulate(&st, &[Probe::new(&st, "phi@x=L").unwrap()], &opts).unwrap();
        crossings_and_peaks(&h.t, &h.probes[0])
    };
    assert!(peaks.last().unwrap().1 < 0.95 * peaks[0].1, "{peaks:?}");
}

#[test]
fn symbolic_jacobians_match_central_differences() {
    use proptest::prelude::*;
    let src = "param a = 2
param b = 0.7
at x = 0.3*L:
  M_x - a*phi - b*dot(phi)*abs(dot(phi)) + sin(w')*v^2 - exp(b*dot(w))/(2 + phi^2) + sqrt(1 + w'^2)*ln(3 + v) = 0
";
    let set = set(src);
    let c = &set.conditions[0];
    let nl = c.nonlinear.as_ref().expect("nonlinear");
    let params = set.bind(&[]).unwrap();
    let blade = Blade::paper_sample();
    let bv = auxblade::constraints::blade_values(&blade, 30.0, 0.3 * blade.length);
    let m = nl.quantities.len();
    let mut runner = proptest::test_runner::TestRunner::new(proptest::test_runner::Config { cases: 256, ..Default::default() });
    runner
        .run(&proptest::collection::vec(-2.0f64..2.0, m), |q| {
            for k in 0..m {
                let h = 1e-6 * (1.0 + q[k].abs());
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[k] += h;
                qm[k] -= h;
                let fd = (nl.residual.eval(&params, &bv, &qp) - nl.residual.eval(&params, &bv, &qm)) / (2.0 * h);
                let exact = nl.jacobian[k].eval(&params, &bv, &q);
                // abs(dot(phi)) has a kink at 0: skip states within the step of it.
                if nl.quantities[k].t_order == 1 && q[k].abs() < 1e-5 {
                    continue;
                }
                let scale = exact.abs().max(1.0);
                prop_assert!((fd - exact).abs() <= 1e-7 * scale, "∂/∂{}: symbolic {exact}, central difference {fd}", nl.quantities[k]);
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn macro_and_text_nonlinear_sets_agree() {
    let text = set(HYDRAULIC);
    let mac = auxblade::constraint!(
        "param k_theta = 67787
param c2 = 20
at x = 0:
  v' = 0; w' = 0
  spring k_theta on phi
  load on phi = -c2*dot(phi)*abs(dot(phi))
  M_x - k_theta*phi - c2*dot(phi)*abs(dot(phi)) = 0
"
    );
    let params = text.bind(&[]).unwrap();
    let blade = Blade::paper_sample();
    let bv = auxblade::constraints::blade_values(&blade, 30.0, 0.0);
    for (a, b) in text.conditions.iter().zip(&mac.conditions) {
        match (&a.nonlinear, &b.nonlinear) {
            (None, None) => {}
            (Some(x), Some(y)) => {
                assert_eq!(x.quantities, y.quantities);
                for q in [[0.1, -0.3, 2.0], [-1.0, 0.5, -0.25], [0.0, 0.0, 0.0]] {
                    let q = &q[..x.quantities.len()];
                    assert_eq!(x.residual.eval(&params, &bv, q), y.residual.eval(&params, &bv, q));
                    for (j1, j2) in x.jacobian.iter().zip(&y.jacobian) {
                        assert_eq!(j1.eval(&params, &bv, q), j2.eval(&params, &bv, q));
                    }
                }
            }
            _ => panic!("one is nonlinear, the other not: {}", a.origin.text),
        }
    }
    // And the same time response.
    let opts =
        SimulateOptions { t_end: 0.05, dt: 5e-4, rho_inf: 0.9, initial: Initial::Mode { index: 0, amplitude: 0.02 }, ..Default::default() };
    let s1 = Study::new(paper(0.0, 5), text, &[], Options::default()).unwrap();
    let s2 = Study::new(paper(0.0, 5), mac, &[], Options::default()).unwrap();
    let h1 = response::simulate(&s1, &[], &opts).unwrap();
    let h2 = response::simulate(&s2, &[], &opts).unwrap();
    assert_eq!(h1.q.last(), h2.q.last());
}

#[test]
fn free_tip_static_pitch_matches_the_fe_reference_when_rotating() {
    // At 286 rpm the propeller moment stiffens the tip: the static pitch
    // under M_c falls below M_c/k_p, and the inboard blade carries torque.
    // The FE reference's own static solve (double node, K u = F with the
    // moment pair across the joint) shares no code with the basis.
    use auxblade_reference::fe::{fe_static_joint_moments, Family as FeFamily, FeJoint, FeOptions, FeRoot};
    let src = std::fs::read_to_string("examples/constraints/free_tip.aux").unwrap();
    let blade = paper(286.0, 12);
    let (k_p, m_c) = (500.0, 30.0);
    let st = study(blade.clone(), &src, &[("k_p", k_p), ("M_c", m_c)]);
    let forcing = response::Forcing::new(&st).unwrap();
    let out = response::frequency_response(&st.system, &forcing, &[0.0]).unwrap();
    let tip = Probe::new(&st, "phi@x=L").unwrap().amplitude(&out[0].q, 0.0).re;
    let jump = Probe::new(&st, "jump(phi)@x=0.9*L").unwrap().amplitude(&out[0].q, 0.0).re;
    let inboard = Probe::new(&st, "inboard(phi)@x=0.9*L").unwrap().amplitude(&out[0].q, 0.0).re;
    let mut opts = FeOptions::new(200);
    opts.joints.push(FeJoint { family: FeFamily::Torsion, x: 0.9 * blade.length, k: k_p, c: 0.0 });
    let fe = fe_static_joint_moments(&blade, &FeRoot::clamped(), &opts, &[m_c]).unwrap();
    let fe_tip = fe.phi_at(blade.length).re;
    let fe_inboard = fe.phi[180].re;
    assert!(tip < 0.99 * m_c / k_p, "the propeller moment carries part of M_c: {tip} vs M_c/k_p {}", m_c / k_p);
    assert!(((tip - fe_tip) / fe_tip).abs() < 1e-3, "tip pitch {tip} vs FE {fe_tip}");
    assert!(((inboard - fe_inboard) / fe_inboard).abs() < 1e-2, "inboard pitch at the joint {inboard} vs FE {fe_inboard}");
    assert!(((jump - (fe_tip - fe_inboard)) / jump).abs() < 2e-3, "jump {jump}");
}

#[test]
fn loads_the_samples_cannot_resolve_are_refused_not_folded() {
    // cos(9ωt) agrees with cos(ωt) on 8 samples per period and sin(65Ωt)
    // with sin(Ωt) on 64; between the samples they do not, and both solves
    // say so instead of reporting a 1P response.
    let st = study(paper(286.0, 5), "at x = 0:\n  v' = 0; w' = 0; phi = 0\nat x = L:\n  load on w = 100*cos(9*omega*t)\n", &[]);
    let forcing = response::Forcing::new(&st).unwrap();
    let e = response::frequency_response(&st.system, &forcing, &[3.0]).unwrap_err();
    assert!(matches!(e, response::HarmonicError::NotHarmonic { .. }), "{e}");
    let st = study(paper(286.0, 5), "at x = 0:\n  v' = 0; w' = 0; phi = 0\nat x = L:\n  load on w = 100*sin(65*Omega*t)\n", &[]);
    let forcing = response::Forcing::new(&st).unwrap();
    let e = response::periodic_response(&st.system, &forcing, st.system.omega, &[0, 1, 2]).unwrap_err();
    assert!(matches!(e, response::HarmonicError::Aliased { .. }), "{e}");
    // Asked up to its harmonic, it is resolved: all of it at k = 65.
    let ks: Vec<usize> = (0..=65).collect();
    let (h, above) = response::periodic_response(&st.system, &forcing, st.system.omega, &ks).unwrap();
    assert!(above < 1e-9);
    let tip = Probe::new(&st, "w@x=L").unwrap();
    let amp: Vec<f64> = h.iter().map(|x| tip.amplitude(&x.q, x.omega).norm()).collect();
    assert!(amp[..65].iter().all(|a| *a < 1e-10 * amp[65]), "{amp:?}");
}

/// `respond`'s band resolution (`front::RespondRequest::resolve`) on the
/// README's example, a tip force on the 0 rpm paper blade from 1 to 300
/// rad/s: at 5 per series the fifth flap mode (273 rad/s) is missing and
/// the tip receptance is 3 % off away from resonances (42 % near the
/// antiresonance at 201 rad/s), which it warns of; `auto`
/// grows the series until the Euler–Bernoulli receptance is met across the
/// band (away from resonances and antiresonances, as above).
#[test]
fn respond_auto_resolves_the_band_against_euler_bernoulli() {
    use auxblade::front::{Notice, RespondRequest};
    let omegas: Vec<f64> = (0..100).map(|k| 300f64.powf(k as f64 / 99.0)).collect();
    let request = RespondRequest::Omega(omegas.clone());
    let base = study(paper(0.0, 5), TIP_FORCE, &[]);
    let props = base.blade.props_at(0.0);
    let (ei, m, l) = (props.flap_stiffness, props.mass, base.blade.length);
    let wn: Vec<f64> = [1.8751f64, 4.6941, 7.8548, 10.9955, 14.1372].iter().map(|b| (b / l).powi(2) * (ei / m).sqrt()).collect();
    let h0 = eb_tip_receptance(ei, m, l, 0.0);
    let worst = |st: &Study| {
        let (out, _) = request.run(st).unwrap();
        let p = Probe::new(st, "w@x=L").unwrap();
        out.iter()
            .filter(|h| wn.iter().all(|n| ((h.omega - n) / n).abs() > 0.1))
            .map(|h| (h.omega, p.amplitude(&h.q, h.omega).re / 100.0, eb_tip_receptance(ei, m, l, h.omega)))
            .filter(|(_, _, want)| want.abs() >= 0.02 * h0)
            .map(|(_, got, want)| ((got - want) / want).abs())
            .fold(0.0f64, f64::max)
    };
    let probes = ["w@x=L".to_string()];
    let (kept, notices) = request.resolve(base.clone(), &probes, false, None).unwrap();
    assert_eq!(kept.blade.coordinates.flap, 5);
    assert!(matches!(notices[..], [Notice::BandUnresolved { mode, estimate: None, .. }] if (mode - 273.02).abs() < 0.1), "{notices:?}");
    assert!(worst(&kept) > 2e-2, "5 per series: {:.2e}", worst(&kept));
    // At 1e-4 the estimate reaches the cap (1.1e-4 at 90 per series, with
    // one finer basis left); at 2e-4 it stops at 60.
    let (auto, notices) = request.resolve(base, &probes, true, Some(2e-4)).unwrap();
    assert!(notices.is_empty(), "{notices:?}");
    let e = worst(&auto);
    eprintln!("respond auto: {} per series, worst relative error {e:.2e} against Euler–Bernoulli", auto.blade.coordinates.flap);
    assert!(e < 5e-3, "auto ({} per series): {e:.2e}", auto.blade.coordinates.flap);
}

#[test]
fn response_tables_name_each_column_with_its_unit_and_source() {
    use auxblade::response::table::{self, Source};
    let st = study(paper(0.0, 6), TIP_FORCE, &[]);
    let texts: Vec<String> = ["w@x=L", "dot(w')@x=0", "M_eta@x=0", "ddot(phi')@x=L", "w''@x=0.5*L"].map(String::from).to_vec();
    let probes = auxblade::front::response::probes(&st, &texts).unwrap();
    // The units of docs/response.md, "Units": each written out by hand.
    let units: Vec<String> = probes.iter().map(|p| p.quantity.unit()).collect();
    assert_eq!(units, ["m", "rad/s", "N m", "rad/(m s^2)", "rad/m"]);
    // The harmonic table: the probes, then λ; the static response's `w' = 0`
    // reaction is the root moment F·L, its probe F L³/3EI.
    let forcing = response::Forcing::new(&st).unwrap();
    let out = response::frequency_response(&st.system, &forcing, &[0.0]).unwrap();
    let t = table::harmonic_table(&st, &probes, &out);
    assert_eq!(t.len(), probes.len() + st.system.n_lambda());
    let row = st.system.row_condition.iter().position(|&c| st.set.conditions[c].origin.text.trim() == "w' = 0").unwrap();
    let (c, v) = &t[probes.len() + row];
    assert_eq!((c.source, c.unit.as_str()), (Source::Multiplier(row), table::LAMBDA_UNIT));
    let fl = 100.0 * st.blade.length;
    assert!((v[0].re.abs() - fl).abs() < 1e-3 * fl, "{c:?}: {} vs F L = {fl}", v[0]);
    let ei = st.blade.props_at(0.0).flap_stiffness;
    let want = 100.0 * st.blade.length.powi(3) / (3.0 * ei);
    assert!((t[0].1[0].re - want).abs() < 1e-3 * want && t[0].0.unit == "m", "{:?}", t[0]);
    // The time table: t, probes, q, λ, each read from its own place.
    let opts = SimulateOptions { t_end: 0.02, dt: 0.002, forcing_omega: 10.0, ..SimulateOptions::default() };
    let h = response::simulate(&st, &probes, &opts).unwrap();
    let cols = table::history(&table::Names::of(&st), &probes);
    assert_eq!(cols.len(), 1 + probes.len() + st.model.n() + st.system.n_lambda());
    assert_eq!((cols[0].name.as_str(), cols[0].unit.as_str()), ("t", "s"));
    let k = h.t.len() - 1;
    assert_eq!(cols[0].at(&h, k), h.t[k]);
    assert_eq!(cols[1].at(&h, k), h.probes[0][k]);
    assert_eq!(cols[1 + probes.len()].at(&h, k), h.q[k][0]);
    assert_eq!(cols.last().unwrap().at(&h, k), *h.lambda[k].last().unwrap());
    assert_eq!(cols[1 + probes.len()].name, st.coordinate_names()[0]);
}

#[test]
fn a_probe_error_is_one_of_the_library_errors_located_in_its_text() {
    let st = study(paper(0.0, 5), TIP_FORCE, &[]);
    let e = auxblade::front::response::probes(&st, &["w@y=L".to_string()]).unwrap_err();
    let at = e.origin().expect("a syntax error has a place");
    assert_eq!((at.file.as_str(), at.line, at.col), ("w@y=L", 1, 2), "{e}"); // at `@`, as the CLI underlines it
    let twice = ["w@x=L".to_string(), "w@x=L".to_string()];
    let e = auxblade::front::response::probes(&st, &twice).unwrap_err();
    assert_eq!(e.to_string(), "probe w@x=L is given twice");
    let e = auxblade::front::response::probes(&st, &["phi@x=2*L".to_string()]).unwrap_err();
    assert!(e.to_string().contains("outside the blade"), "{e}");
}

/// The roots βL of 1 + cos βL cosh βL = 0 (the clamped-free beam), by
/// bisection between the asymptotes (2n − 1)π/2 ± 1.
fn cantilever_beta_l(count: usize) -> Vec<f64> {
    let f = |x: f64| 1.0 + x.cos() * x.cosh();
    (1..=count)
        .map(|n| {
            let c = (2 * n - 1) as f64 * std::f64::consts::FRAC_PI_2;
            let (mut a, mut b) = (c - 1.0 + 0.5 * (n == 1) as u8 as f64, c + 1.0);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if f(a) * f(m) <= 0.0 {
                    b = m;
                } else {
                    a = m;
                }
            }
            0.5 * (a + b)
        })
        .collect()
}

#[test]
fn simulate_resolves_the_band_of_its_forcing_or_warns() {
    use auxblade::front::{Notice, SimulateRequest};
    // Forcing at 200 rad/s on the uniform 0 rpm blade: the band (1.5 × 200
    // = 300 rad/s) holds the fifth flap mode (273 rad/s), which 5 per
    // series lack.
    let st = study(paper(0.0, 5), TIP_FORCE, &[]);
    let request = SimulateRequest {
        t_end: 0.05,
        dt: Some(1e-4),
        rho_inf: 0.9,
        omega: Some(200.0),
        start: Default::default(),
        every: 1,
        show_artefacts: false,
    };
    assert!((request.omega_max(&st).unwrap() - 200.0).abs() < 1e-12);
    let (_, notices) = request.resolve(st.clone(), false, None).unwrap();
    assert!(matches!(notices.as_slice(), [Notice::BandUnresolved { estimate: None, per_series: 5, capped: false, .. }]), "{notices:?}");
    // Grown, every flap mode in the band is the Euler–Bernoulli cantilever's
    // (the exact roots of 1 + cos βL cosh βL = 0).
    let (fine, notices) = request.resolve(st.clone(), true, Some(1e-4)).unwrap();
    assert!(notices.is_empty(), "{notices:?}");
    assert!(fine.blade.coordinates.flap > 5);
    let p = fine.blade.props_at(0.0);
    let l = fine.blade.length;
    let exact: Vec<f64> = cantilever_beta_l(6).iter().map(|bl| bl * bl * (p.flap_stiffness / (p.mass * l.powi(4))).sqrt()).collect();
    let sol = fine.solve().unwrap();
    let flap: Vec<f64> =
        sol.modes.iter().filter(|m| m.dominant == Family::Flap && m.frequency_rad_s <= 300.0).map(|m| m.frequency_rad_s).collect();
    assert_eq!(flap.len(), exact.iter().filter(|w| **w <= 300.0).count(), "{flap:?} vs {exact:?}");
    for (got, want) in flap.iter().zip(&exact) {
        assert!(((got - want) / want).abs() < 1e-4, "flap {got} vs exact {want}");
    }
}

#[test]
fn a_flap_force_drives_exactly_the_flap_modes_of_an_uncoupled_blade() {
    // At 0 rpm with no offsets or twist the paper blade's families are
    // uncoupled: a tip flap force has no share in a lag or torsion mode, and
    // a tip-deflection probe sees none of them either.
    let st = study(paper(0.0, 6), TIP_FORCE, &[]);
    let probes = auxblade::front::response::probes(&st, &["w@x=L".to_string()]).unwrap();
    let sol = st.solve().unwrap();
    let seen = response::harmonic::excited_modes(&st, &probes, &sol.modes);
    for (m, s) in sol.modes.iter().zip(&seen) {
        assert_eq!(*s, m.dominant == Family::Flap, "mode at {} rad/s ({:?})", m.frequency_rad_s, m.dominant);
    }
    assert!(seen.iter().filter(|s| **s).count() >= 5);
    // A torsion probe sees no flap mode: nothing is both driven and seen.
    let twist = auxblade::front::response::probes(&st, &["phi@x=L".to_string()]).unwrap();
    assert!(response::harmonic::excited_modes(&st, &twist, &sol.modes).iter().all(|s| !s));
}

/// A static response's own check (`front::RespondRequest::resolve`, the
/// modes' three-solve estimate on each probe): at the tolerance `auto`
/// reaches, the tip deflection is within it of F L³/3EI, which the change
/// against one finer basis alone did not ensure (it accepted 1.2e-4 for
/// 1e-4), and at every coarser basis the estimate is at least the error.
#[test]
fn a_static_response_resolved_to_tol_is_within_tol_of_fl3_over_3ei() {
    use auxblade::front::RespondRequest;
    let request = RespondRequest::Omega(vec![0.0]);
    let probes = ["w@x=L".to_string()];
    let error = |st: &Study| {
        let forcing = response::Forcing::new(st).unwrap();
        let out = response::frequency_response(&st.system, &forcing, &[0.0]).unwrap();
        let w = Probe::new(st, "w@x=L").unwrap().amplitude(&out[0].q, 0.0).re;
        let want = 100.0 * st.blade.length.powi(3) / (3.0 * st.blade.props_at(0.0).flap_stiffness);
        ((w - want) / want).abs()
    };
    for tol in [1e-4, 1e-5] {
        let (auto, notices) = request.resolve(study(paper(0.0, 5), TIP_FORCE, &[]), &probes, true, Some(tol)).unwrap();
        assert!(notices.is_empty(), "{notices:?}");
        let e = error(&auto);
        eprintln!("static tip deflection, tol {tol:e}: {} per series, error {e:.2e}", auto.blade.coordinates.flap);
        assert!(e <= tol, "tol {tol:e}: {} per series, error {e:.2e}", auto.blade.coordinates.flap);
    }
}

/// The response's own estimate (`front::RespondRequest::resolve`, the
/// modes' three-solve estimate per entry) on the README's tip receptance,
/// 100 frequencies from 1 to 300 rad/s on the 0 rpm paper blade, against
/// the Euler–Bernoulli receptance at the same frequencies and by the same
/// rules (1 % from the modes and 2 % of the median amplitude left out): the
/// worst estimate is at least the worst error and at most 10 times it.
#[test]
fn the_response_estimate_is_conservative_against_euler_bernoulli() {
    use auxblade::front::{Notice, RespondRequest};
    let omegas: Vec<f64> = (0..100).map(|k| 300f64.powf(k as f64 / 99.0)).collect();
    let request = RespondRequest::Omega(omegas.clone());
    for n in [27usize, 40, 60, 90] {
        let st = study(paper(0.0, n), TIP_FORCE, &[]);
        let props = st.blade.props_at(0.0);
        let (ei, m, l) = (props.flap_stiffness, props.mass, st.blade.length);
        let modes: Vec<f64> = st.solve().unwrap().modes.iter().map(|m| m.frequency_rad_s).collect();
        let (out, _) = request.run(&st).unwrap();
        let p = Probe::new(&st, "w@x=L").unwrap();
        let vals: Vec<(f64, f64, f64)> =
            out.iter().map(|h| (h.omega, p.amplitude(&h.q, h.omega).re / 100.0, eb_tip_receptance(ei, m, l, h.omega))).collect();
        let mut amps: Vec<f64> = vals.iter().map(|v| v.1.abs()).collect();
        amps.sort_by(f64::total_cmp);
        let floor = 2e-2 * amps[amps.len() / 2];
        let error = vals
            .iter()
            .filter(|(w, got, _)| modes.iter().all(|f| (w - f).abs() > 1e-2 * f) && got.abs() > floor)
            .map(|(_, got, want)| ((got - want) / want).abs())
            .fold(0.0f64, f64::max);
        let (_, notices) = request.resolve(st, &["w@x=L".to_string()], false, None).unwrap();
        let estimate = match notices[..] {
            [Notice::ResponseUnresolved { change, .. }] => change,
            _ => panic!("{n} per series: {notices:?}"),
        };
        eprintln!("tip receptance at {n} per series: estimate {estimate:.2e}, error {error:.2e}");
        assert!(estimate >= error && estimate <= 10.0 * error, "{n} per series: estimate {estimate:.2e} for an error {error:.2e}");
    }
}
