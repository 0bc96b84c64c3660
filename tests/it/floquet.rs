//! Floquet analysis of rotors whose coefficients are periodic in the
//! turning frame (`Rotor::floquet`, docs/rotor.md): against the rotor's
//! own constant-coefficient solve where nothing is periodic, against
//! Coleman's fixed-frame equations of four rigid lag blades on an
//! anisotropic support (constant there for N ≥ 3), and against a
//! fixed-frame monodromy of two rigid lag blades, integrated here.

use super::rotor::{coleman_support, on_support, uniform};
use auxblade::rotor::{FloquetOptions, Rotor};

const L: f64 = 5.5 - 0.3048;
const E: f64 = 0.3048;
const MB: f64 = 94.9;

/// N rigid-lag blades (lag stiffness 1e10 N m², 5 per series) with lag
/// damper `cz` on the support of Hammond's rotor (issue #32), or the
/// isotropic one of its x values.
fn hammond(blades: usize, rpm: f64, cz: f64, anisotropic: bool) -> Rotor {
    hammond_with(blades, rpm, cz, anisotropic, 1e10)
}

fn hammond_with(blades: usize, rpm: f64, cz: f64, anisotropic: bool, ei_lag: f64) -> Rotor {
    let blade = uniform(L, E, MB, ei_lag, rpm, &format!("at x = 0:\n  lag hinge, damper {cz}\n  w' = 0\n  phi = 0\n"));
    let y = |a: f64, b: f64| if anisotropic { [a, b] } else { [a, a] };
    Rotor { blades, ..on_support(blade, y(8026.6, 3283.6), y(51078.7, 25539.3), [1.2405e6; 2]) }
}

/// Where nothing is periodic the exponents are the rotor's roots, from
/// its reduced ODE: every root of the pencil's solve (modes and
/// artefacts, each with its conjugate) is an exponent to 1e-8, and there
/// are as many.
#[test]
fn a_constant_rotors_exponents_are_its_roots() {
    for rpm in [100.0, 250.0] {
        let rotor = hammond_with(4, rpm, 4067.5, false, 1e8);
        assert!(!rotor.periodic());
        let sol = rotor.solve().unwrap();
        let fl = rotor.floquet(&FloquetOptions::default()).unwrap();
        assert_eq!(fl.loop_size, 0);
        assert_eq!(fl.exponents.len(), sol.n_finite, "{rpm} rpm");
        for m in &sol.modes {
            for im in [m.eigenvalue[1], -m.eigenvalue[1]] {
                let scale = m.eigenvalue[0].hypot(im).max(1.0);
                let d = fl.exponents.iter().map(|e| (e.s.re - m.eigenvalue[0]).hypot(e.s.im - im)).fold(f64::INFINITY, f64::min);
                assert!(d <= 1e-8 * scale, "{rpm} rpm: root {:?} is {d:e} from every exponent", m.eigenvalue);
            }
        }
    }
}

/// Hammond's rotor (four blades, the support of issue #32, x and y
/// different): its fixed-frame multiblade equations are constant, and
/// each of their roots r is an exponent as r − iΩ or r + iΩ seen from the
/// turning frame (an elliptic whirl holds both, 2Ω apart: the
/// ambiguity the harmonic content resolves), to 1e-4; without the lag
/// damper the rotor is unstable exactly where Coleman's equations are.
#[test]
fn hammonds_rotor_on_its_anisotropic_support_is_colemans() {
    let (i, s) = (MB * L * L / 3.0, MB * L / 2.0);
    for (rpm, cz) in [(100.0, 4067.5), (165.0, 4067.5), (250.0, 4067.5), (165.0, 0.0), (250.0, 0.0), (400.0, 0.0)] {
        let om = rpm * std::f64::consts::PI / 30.0;
        let rotor = hammond(4, rpm, cz, true);
        assert!(rotor.periodic());
        let fl = rotor.floquet(&FloquetOptions::default()).unwrap();
        assert!(fl.converged, "{rpm} rpm: worst {:e} at {} steps", fl.worst, fl.steps);
        assert!(fl.loop_size > 0);
        let mt = [8026.6 + 4.0 * MB, 3283.6 + 4.0 * MB];
        let reference = coleman_support(4.0, i, s, E * s * om * om, cz, mt, [1.2405e6; 2], [51078.7, 25539.3], om);
        let mut worst: f64 = 0.0;
        for &(re, im) in &reference {
            let scale = re.hypot(im).max(om);
            let d = fl
                .exponents
                .iter()
                .map(|e| (e.s.re - re).hypot(e.s.im - (im - om)).min((e.s.re - re).hypot(e.s.im - (im + om))))
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(d / scale);
        }
        assert!(worst <= 1e-4, "{rpm} rpm, c = {cz}: worst {worst:e}\nreference {reference:?}");
        let coleman_unstable = reference.iter().any(|r| r.0 > 1e-6);
        let unstable = fl.exponents.iter().any(|e| e.s.re > 1e-9 * e.s.norm());
        assert_eq!(unstable, coleman_unstable, "{rpm} rpm, c = {cz}: {reference:?}");
        if cz > 0.0 {
            assert!(!unstable, "{rpm} rpm");
        }
    }
}

/// Rigid lag blades (inertia I, first moment S about the hinge at e), one
/// per entry of `dampers` (blade k's lag damper), on a support of masses
/// `mass`, dampers `damper` and Hammond's spring, in the fixed frame:
/// blade k at ψ_k = Ωt + 2πk/N obeys I ζ̈ + c_k ζ̇ + eSΩ² ζ + S(ÿ cos ψ_k −
/// ẍ sin ψ_k) = 0 and the hub (M_x + N m_b) ẍ + c_x ẋ + k x + S Σ_k
/// d²/dt²(−ζ_k sin ψ_k) = 0 (y alike with cos): coefficients of period
/// 2π/Ω. The monodromy over a revolution, by classical Runge–Kutta in 4000
/// steps (nalgebra, no rotor code), gives the multipliers μ and s = ln μ /
/// T modulo iΩ.
fn fixed_frame(rpm: f64, dampers: &[f64], mass: [f64; 2], damper: [f64; 2]) -> Vec<(f64, f64)> {
    use nalgebra::{DMatrix, DVector};
    let om = rpm * std::f64::consts::PI / 30.0;
    let (i, s) = (MB * L * L / 3.0, MB * L / 2.0);
    let kz = E * s * om * om;
    let nb = dampers.len();
    let (mx, my) = (mass[0] + nb as f64 * MB, mass[1] + nb as f64 * MB);
    let kh = 1.2405e6;
    let (nq, (hx, hy)) = (nb + 2, (nb, nb + 1));
    // q = [ζ_1 … ζ_N, x, y].
    let f = |t: f64, y: &DMatrix<f64>| -> DMatrix<f64> {
        let (mut m, mut d, mut k) = (DMatrix::zeros(nq, nq), DMatrix::zeros(nq, nq), DMatrix::zeros(nq, nq));
        m[(hx, hx)] = mx;
        m[(hy, hy)] = my;
        d[(hx, hx)] = damper[0];
        d[(hy, hy)] = damper[1];
        k[(hx, hx)] = kh;
        k[(hy, hy)] = kh;
        for (b, &cz) in dampers.iter().enumerate() {
            let psi = om * t + 2.0 * std::f64::consts::PI * b as f64 / nb as f64;
            let (sn, cs) = psi.sin_cos();
            m[(b, b)] = i;
            d[(b, b)] = cz;
            k[(b, b)] = kz;
            m[(b, hx)] = -s * sn;
            m[(b, hy)] = s * cs;
            m[(hx, b)] = -s * sn;
            m[(hy, b)] = s * cs;
            d[(hx, b)] = -2.0 * om * s * cs;
            d[(hy, b)] = -2.0 * om * s * sn;
            k[(hx, b)] = om * om * s * sn;
            k[(hy, b)] = -om * om * s * cs;
        }
        let minv = m.try_inverse().unwrap();
        let mut out = DMatrix::zeros(2 * nq, y.ncols());
        for c in 0..y.ncols() {
            let q = DVector::from_fn(nq, |r, _| y[(r, c)]);
            let v = DVector::from_fn(nq, |r, _| y[(nq + r, c)]);
            let a = -(&minv * (&d * &v + &k * &q));
            for r in 0..nq {
                out[(r, c)] = v[r];
                out[(nq + r, c)] = a[r];
            }
        }
        out
    };
    let period = 2.0 * std::f64::consts::PI / om;
    let steps = 4000;
    let h = period / steps as f64;
    let mut y = DMatrix::<f64>::identity(2 * nq, 2 * nq);
    for n in 0..steps {
        let t = n as f64 * h;
        let k1 = f(t, &y);
        let k2 = f(t + h / 2.0, &(&y + &k1 * (h / 2.0)));
        let k3 = f(t + h / 2.0, &(&y + &k2 * (h / 2.0)));
        let k4 = f(t + h, &(&y + &k3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    y.complex_eigenvalues().iter().map(|mu| (mu.norm().ln() / period, mu.im.atan2(mu.re) / period)).collect()
}

/// The worst distance of a `reference` root from every one of `roots`,
/// the frequency taken modulo Ω (a fixed-frame root seen from the turning
/// frame), relative to max(|s|, Ω).
fn worst_modulo(reference: &[(f64, f64)], roots: &[(f64, f64)], om: f64) -> f64 {
    let circular = |a: f64| {
        let r = a.rem_euclid(om);
        r.min(om - r)
    };
    reference.iter().fold(0.0, |worst: f64, &(re, im)| {
        let d = roots.iter().map(|&(r, i)| (r - re).hypot(circular(i - im))).fold(f64::INFINITY, f64::min);
        worst.max(d / re.hypot(im).max(om))
    })
}

/// Two blades on Hammond's anisotropic support ([`fixed_frame`]).
fn two_blades_fixed_frame(rpm: f64, cz: f64) -> Vec<(f64, f64)> {
    fixed_frame(rpm, &[cz, cz], [8026.6, 3283.6], [51078.7, 25539.3])
}

/// Two blades on a translating anisotropic support, the periodic case
/// Coleman's transformation cannot make constant: every fixed-frame
/// multiplier's exponent (decay rate, and frequency modulo Ω) is one of
/// the rotor's, to 1e-4 of max(|s|, Ω), stable with the lag damper and
/// unstable where the fixed-frame monodromy is without it.
#[test]
fn two_blades_on_an_anisotropic_support_match_the_fixed_frame_monodromy() {
    for (rpm, cz) in [(120.0, 4067.5), (250.0, 4067.5), (200.0, 0.0), (300.0, 0.0)] {
        let om = rpm * std::f64::consts::PI / 30.0;
        let rotor = hammond(2, rpm, cz, true);
        let fl = rotor.floquet(&FloquetOptions::default()).unwrap();
        assert!(fl.converged, "{rpm} rpm");
        let reference = two_blades_fixed_frame(rpm, cz);
        let worst = worst_modulo(&reference, &fl.exponents.iter().map(|e| (e.s.re, e.s.im)).collect::<Vec<_>>(), om);
        assert!(worst <= 1e-4, "{rpm} rpm, c = {cz}: worst {worst:e}\nreference {reference:?}");
        let reference_unstable = reference.iter().any(|r| r.0 > 1e-6);
        let unstable = fl.exponents.iter().any(|e| e.s.re > 1e-9 * e.s.norm());
        assert_eq!(unstable, reference_unstable, "{rpm} rpm, c = {cz}: {reference:?}");
        // The blades' own flap and torsion modes are out of the loop, exact.
        assert!(fl.exponents.iter().filter(|e| !e.periodic).count() > fl.loop_size, "{rpm} rpm");
    }
}

/// Issue #32's rigid-hub limit: on a hub 1e9 times heavier than its
/// blades (its spring and damper scaled with it, so that its own
/// frequency and damping ratio stay Hammond's), the hub does not move and
/// every mode of the single blade on its lag hinge appears N times among
/// the rotor's, to 1e-8 of max(|s|, 1). (At rest the hinge's free lag,
/// s = 0, is left out: the hub's spring lends the cyclic pair a stiffness
/// of the order of √(m_b/M) of its own, which moves a zero root by that.)
#[test]
fn on_a_hub_a_billion_times_heavier_every_blade_mode_appears_n_times() {
    for (rpm, anisotropic) in [(0.0, false), (0.0, true), (250.0, false), (250.0, true)] {
        let mut rotor = hammond_with(4, rpm, 4067.5, anisotropic, 1e8);
        let scale = 1e9 * 4.0 * MB / 8026.6;
        let t = rotor.translation.as_mut().unwrap();
        for v in t.mass.iter_mut().chain(t.spring.iter_mut()).chain(t.damper.iter_mut()) {
            *v *= scale;
        }
        let sol = rotor.solve().unwrap();
        let single = rotor.blade.solve().unwrap();
        let roots: Vec<(f64, f64)> = sol.modes.iter().map(|m| (m.eigenvalue[0], m.eigenvalue[1])).collect();
        let mut checked = 0;
        for m in single.modes.iter().filter(|m| m.kind == auxblade::modal::Kind::Blade && m.frequency_rad_s < 2000.0 && !m.mechanism) {
            let (re, im) = (m.eigenvalue[0], m.eigenvalue[1]);
            let tol = 1e-8 * re.hypot(im).max(1.0);
            let hits = roots.iter().filter(|&&(r, i)| (r - re).hypot(i - im) <= tol).count();
            assert_eq!(hits, 4, "{rpm} rpm, anisotropic {anisotropic}: the blade's root {re} {im} appears {hits} times\n{roots:?}");
            checked += 1;
        }
        assert!(checked >= 8, "{rpm} rpm: {checked}");
    }
}

/// Issue #32's Coleman–Feingold boundary: with neither lag nor hub
/// damping, a four-bladed rotor on an isotropic support is unstable
/// exactly over the band of rotor speed where the regressive lag mode
/// meets the hub's mode; its two ends, found by bisection on the rotor's
/// own stability, are Coleman's (found alike on the closed form) to 1e-4.
/// Deutsch's criterion follows: over that band the damping of either
/// alone does not stabilise the rotor (the rotor with hub damping only is
/// unstable at the band's centre, as is the one with lag damping only),
/// while both together do, as they do in Coleman's equations.
#[test]
fn the_undamped_instability_band_is_coleman_and_feingolds() {
    let (i, s) = (MB * L * L / 3.0, MB * L / 2.0);
    let (mh, k) = (8026.6, 1.2405e6);
    let rotor_at = |rpm: f64, cz: f64, ch: f64| {
        let mut r = hammond(4, rpm, cz, false);
        let t = r.translation.as_mut().unwrap();
        t.damper = [ch; 2];
        r
    };
    let unstable = |rpm: f64, cz: f64, ch: f64| {
        rotor_at(rpm, cz, ch).solve().unwrap().modes.iter().any(|m| m.kind == auxblade::modal::Kind::Blade && !m.stable)
    };
    let coleman_unstable = |rpm: f64, cz: f64, ch: f64| {
        let om = rpm * std::f64::consts::PI / 30.0;
        coleman_support(4.0, i, s, E * s * om * om, cz, [mh + 4.0 * MB; 2], [k; 2], [ch; 2], om).iter().any(|r| r.0 > 1e-6 * r.0.hypot(r.1))
    };
    let bisect = |f: &dyn Fn(f64) -> bool, mut lo: f64, mut hi: f64| {
        let at_lo = f(lo);
        while hi - lo > 1e-6 * hi {
            let mid = 0.5 * (lo + hi);
            if f(mid) == at_lo {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    // Coleman's band, scanned then bisected.
    let scan: Vec<f64> = (0..=80).map(|j| 50.0 + 5.0 * j as f64).collect();
    let flags: Vec<bool> = scan.iter().map(|&r| coleman_unstable(r, 0.0, 0.0)).collect();
    let first = flags.iter().position(|&u| u).expect("Coleman's equations have a band");
    let last = flags.iter().rposition(|&u| u).unwrap();
    assert!(first > 0 && last < scan.len() - 1, "the band lies inside the scan: {first} {last}");
    let coleman_band = [
        bisect(&|r| coleman_unstable(r, 0.0, 0.0), scan[first - 1], scan[first]),
        bisect(&|r| coleman_unstable(r, 0.0, 0.0), scan[last], scan[last + 1]),
    ];
    let band =
        [bisect(&|r| unstable(r, 0.0, 0.0), scan[first - 1], scan[first]), bisect(&|r| unstable(r, 0.0, 0.0), scan[last], scan[last + 1])];
    for (a, b) in band.iter().zip(&coleman_band) {
        assert!((a - b).abs() <= 1e-4 * b, "band {band:?}, Coleman's {coleman_band:?}");
    }
    // Outside the band the undamped rotor is stable, inside unstable.
    assert!(!unstable(0.5 * (scan[first - 1] + 50.0).max(50.0), 0.0, 0.0) || first == 1);
    let centre = 0.5 * (band[0] + band[1]);
    assert!(unstable(centre, 0.0, 0.0));
    // Deutsch: hub damping alone, lag damping alone, both.
    let (cz, ch) = (4067.5, 51078.7);
    for (c1, c2, expect) in [(0.0, ch, true), (cz, 0.0, true), (cz, ch, false)] {
        assert_eq!(unstable(centre, c1, c2), expect, "lag damper {c1}, hub damper {c2} at {centre} rpm");
        assert_eq!(coleman_unstable(centre, c1, c2), expect, "Coleman: lag damper {c1}, hub damper {c2} at {centre} rpm");
    }
}

/// The decay rates of a stroboscopic sequence x_k = x(kT): x_{k+1} = Φ x_k
/// for a system of period T, so the eigenvalues μ of Φ on the span the
/// data reach are the multipliers. Fitted by dynamic mode decomposition
/// (the SVD of X = [x_0 … x_{K−1}] truncated at 1e-10, the operator
/// Uᵀ Y V Σ⁻¹ on Y = [x_1 … x_K]); each μ with its amplitude |b| in x_0,
/// the largest first. Written here on nalgebra alone: no rotor code.
fn stroboscopic_multipliers(x: &[Vec<f64>]) -> Vec<(nalgebra::Complex<f64>, f64)> {
    use nalgebra::{Complex, DMatrix};
    let (n, k) = (x[0].len(), x.len() - 1);
    let xm = DMatrix::from_fn(n, k, |i, j| x[j][i]);
    let ym = DMatrix::from_fn(n, k, |i, j| x[j + 1][i]);
    let svd = xm.clone().svd(true, true);
    let (u, vt, sv) = (svd.u.unwrap(), svd.v_t.unwrap(), svd.singular_values);
    let r = sv.iter().filter(|&&s| s > 1e-10 * sv[0]).count();
    let (u, vt) = (u.columns(0, r).into_owned(), vt.rows(0, r).into_owned());
    let sinv = DMatrix::from_diagonal(&sv.rows(0, r).map(|s| 1.0 / s));
    let op = u.transpose() * &ym * vt.transpose() * sinv;
    let eig = op.clone().complex_eigenvalues();
    // Amplitudes: x_0's coordinates u^T x_0 in the operator's eigenvectors,
    // by a least-squares solve against each eigenvalue's null vector.
    let x0 = u.transpose() * DMatrix::from_column_slice(n, 1, &x[0]);
    let opc = op.map(|v| Complex::new(v, 0.0));
    let mut vecs = DMatrix::<Complex<f64>>::zeros(r, r);
    for (j, mu) in eig.iter().enumerate() {
        let shifted = &opc - DMatrix::<Complex<f64>>::identity(r, r) * *mu;
        let svd = shifted.svd(false, true);
        let v = svd.v_t.unwrap().row(r - 1).adjoint();
        vecs.set_column(j, &v);
    }
    let b = vecs.svd(true, true).solve(&x0.map(|v| Complex::new(v, 0.0)), 1e-14).unwrap();
    let mut out: Vec<(Complex<f64>, f64)> = eig.iter().zip(b.iter()).map(|(m, a)| (*m, a.norm())).collect();
    out.sort_by(|a, b| b.1.total_cmp(&a.1));
    out
}

/// Issue #32: the Floquet exponents of Hammond's rotor agree with the
/// decay rates fitted from long `simulate` runs (the rotor's generalized-α
/// integration with the support's periodic terms at every step, ρ∞ = 1,
/// 256 steps per period π/Ω) to 1e-3. Each of the lowest six listed modes
/// is started from its vector; the run's state sampled once a period
/// gives the multipliers (`stroboscopic_multipliers`), each a decay rate
/// ln|μ|/T and a frequency arg μ/T modulo 2Ω. Both ways: the started
/// mode's exponent is among the fitted ones, and every fitted one of
/// amplitude above 1e-2 of the largest and rate above −10 1/s is an
/// exponent of the rotor, to 1e-3 of its rate (and of max(|Im s|, Ω) in
/// frequency). With the lag damper (stable) and without it (the
/// regressive lag mode grows), and on the isotropic support (constant
/// coefficients: the rotor's roots). Without the periodic terms in the run (the
/// averaged rotor integrated) the regressive lag mode's rate is −1.60
/// 1/s, not −0.765: this fails.
#[test]
fn hammonds_floquet_exponents_are_the_decay_rates_of_its_time_response() {
    use auxblade::response::{Initial, SimulateOptions};
    for (rpm, cz, anisotropic) in [(250.0, 4067.5, true), (250.0, 0.0, true), (250.0, 4067.5, false)] {
        let om = rpm * std::f64::consts::PI / 30.0;
        let period = std::f64::consts::PI / om;
        let rotor = hammond_with(4, rpm, cz, anisotropic, 1e8);
        assert_eq!(rotor.periodic(), anisotropic);
        let sol = rotor.solve().unwrap();
        let circular = |a: f64| {
            let r = a.rem_euclid(2.0 * om);
            r.min(2.0 * om - r)
        };
        // Whether the fitted (rate, frequency) is exponent s, to 1e-3 (of
        // the rate, or 1e-6 of |s| for a mode with none).
        let matches = |rate: f64, freq: f64, s: [f64; 2]| {
            let floor = 1e-3 * s[0].hypot(s[1]);
            (rate - s[0]).abs() <= 1e-3 * s[0].abs().max(floor)
                && circular(freq - s[1]).min(circular(freq + s[1])) <= 1e-3 * s[1].abs().max(om)
        };
        let listed: Vec<usize> = (0..sol.modes.len()).filter(|&i| sol.modes[i].kind == auxblade::modal::Kind::Blade).take(6).collect();
        let mut grows = false;
        for &i in &listed {
            let s = sol.modes[i].eigenvalue;
            let periods = 24.0;
            let opts = SimulateOptions {
                t_end: periods * period,
                dt: period / 256.0,
                rho_inf: 1.0,
                forcing_omega: 0.0,
                initial: Initial::Mode { index: i, amplitude: 1e-2 },
                every: 256,
            };
            let hist = rotor.simulate(&[], &opts).unwrap();
            assert_eq!(hist.t.len(), periods as usize + 1);
            let x: Vec<Vec<f64>> = hist.q.iter().zip(&hist.v).map(|(q, v)| q.iter().chain(v.iter()).copied().collect()).collect();
            // From the third sample: a part that dies within a period
            // (the blades' second lag modes, the dampers' artefact roots)
            // is then below the fit's truncation. A multiplier counts when
            // the fits over the first and the last two thirds of the run
            // find it too (to 1e-4): one the truncated data leave
            // unresolved moves between windows.
            let k = x.len() - 2;
            let (whole, early, late) = (
                stroboscopic_multipliers(&x[2..]),
                stroboscopic_multipliers(&x[2..2 + 2 * k / 3]),
                stroboscopic_multipliers(&x[2 + k / 3..]),
            );
            let found = |mu: nalgebra::Complex<f64>, other: &[(nalgebra::Complex<f64>, f64)]| {
                other.iter().any(|(m, _)| (m - mu).norm() <= 1e-4 * mu.norm().max(1e-3))
            };
            let top = whole[0].1;
            let fitted: Vec<(f64, f64, f64)> = whole
                .iter()
                .filter(|(mu, b)| *b >= 1e-2 * top && found(*mu, &early) && found(*mu, &late))
                .map(|(mu, b)| (mu.norm().ln() / period, mu.arg() / period, *b))
                .collect();
            assert!(
                fitted.iter().any(|&(rate, freq, _)| matches(rate, freq, s)),
                "{rpm} rpm, c = {cz}, mode {i}: Floquet {s:?} is not among the fitted {fitted:?}"
            );
            for &(rate, freq, b) in fitted.iter().filter(|f| f.0 > -10.0) {
                assert!(
                    sol.modes.iter().any(|m| matches(rate, freq, m.eigenvalue)),
                    "{rpm} rpm, c = {cz}, mode {i}: fitted {rate:e} {freq} (amplitude {b:e}) is no exponent"
                );
                // An undamped mode (a flap mode beside lag dampers) fits a
                // rate of rounding, either sign: growth is a rate above
                // 1e-6 of its frequency.
                grows |= rate > 1e-6 * freq.abs().max(om);
            }
        }
        assert_eq!(grows, cz == 0.0, "{rpm} rpm, c = {cz}");
    }
}

/// Issue #32's dissimilar blades: four blades on Hammond's support, blade
/// 3's lag damper failed (`Rotor::differ`, the blade rebound at c = 0). In
/// the fixed frame this is periodic whatever the support; in the turning
/// frame it is constant on the isotropic support (solved directly) and
/// periodic with the support's 2Ω on the anisotropic one (Floquet). Every
/// exponent of the fixed-frame monodromy ([`fixed_frame`], blade 3
/// undamped) is one of the rotor's, modulo iΩ, to 1e-4 of max(|s|, Ω), at
/// 120 and 250 rpm (isotropic) and 250 rpm (anisotropic); the intact
/// rotor's roots are not all among them.
#[test]
fn one_failed_lag_damper_is_the_fixed_frame_monodromy() {
    use auxblade::rotor::Differ;
    for (rpm, anisotropic) in [(120.0, false), (250.0, false), (250.0, true)] {
        let om = rpm * std::f64::consts::PI / 30.0;
        let cz = 4067.5;
        let mut rotor = hammond(4, rpm, cz, anisotropic);
        // The blade's damper is the text's literal: rebind a copy with the
        // damper as a parameter so that one blade can differ.
        let blade = uniform(L, E, MB, 1e10, rpm, "param c_lag = 4067.5\nat x = 0:\n  lag hinge, damper c_lag\n  w' = 0\n  phi = 0\n");
        rotor.blade = blade;
        let intact = rotor.solve().unwrap();
        rotor.differ = vec![Differ { blade: 2, values: vec![("c_lag".into(), 0.0)] }];
        assert_eq!(rotor.periodic(), anisotropic);
        let sol = rotor.solve().unwrap();
        let support = if anisotropic { ([8026.6, 3283.6], [51078.7, 25539.3]) } else { ([8026.6; 2], [51078.7; 2]) };
        let reference = fixed_frame(rpm, &[cz, cz, 0.0, cz], support.0, support.1);
        let roots: Vec<(f64, f64)> =
            sol.modes.iter().flat_map(|m| [(m.eigenvalue[0], m.eigenvalue[1]), (m.eigenvalue[0], -m.eigenvalue[1])]).collect();
        let worst = worst_modulo(&reference, &roots, om);
        assert!(worst <= 1e-4, "{rpm} rpm, anisotropic {anisotropic}: worst {worst:e}\nreference {reference:?}");
        // The failed damper moves the lag and hub roots: the intact rotor
        // is not the reference's.
        let moved = intact.modes.iter().any(|m| {
            sol.modes
                .iter()
                .map(|n| (n.eigenvalue[0] - m.eigenvalue[0]).hypot(n.eigenvalue[1] - m.eigenvalue[1]))
                .fold(f64::INFINITY, f64::min)
                > 1e-2
        });
        assert!(moved, "{rpm} rpm: the failed damper changed nothing");
    }
}

/// Each exponent's stated accuracy (its Richardson estimate from the last
/// two doublings) covers its distance from the same exponent integrated
/// to 1e-12 (with that reference's own accuracy and rounding), on
/// Hammond's rotor (elastic lag blades with dampers, the anisotropic
/// support) at three speeds.
#[test]
fn a_stated_floquet_accuracy_covers_the_error() {
    for rpm in [120.0, 250.0, 380.0] {
        let rotor = hammond_with(4, rpm, 4067.5, true, 2.0e7);
        // A loose tolerance, so that the stated accuracies lie far above
        // the rounding, and a tight one.
        let fl = rotor.floquet(&FloquetOptions { tol: 1e-6, ..FloquetOptions::default() }).unwrap();
        let fine = rotor.floquet(&FloquetOptions { tol: 1e-12, ..FloquetOptions::default() }).unwrap();
        assert!(fl.converged && fine.steps > fl.steps, "{rpm} rpm: {} and {} steps", fl.steps, fine.steps);
        let (mut checked, mut worst) = (0, 0.0f64);
        for (e, f) in fl.exponents.iter().zip(&fine.exponents).filter(|(e, _)| e.periodic && e.purity.is_finite()) {
            // The reference carries its own stated accuracy and the
            // monodromy's rounding (a few 1e-13 of |s| here).
            let d = (e.s - f.s).norm();
            let allowed = e.accuracy + f.accuracy + 1e-12 * e.s.norm().max(fl.omega);
            assert!(d <= allowed, "{rpm} rpm: {} is {d:e} from {} (stated {:e}, the reference's {:e})", e.s, f.s, e.accuracy, f.accuracy);
            worst = worst.max(d / e.accuracy);
            checked += 1;
        }
        assert!(checked > 0, "{rpm} rpm");
        eprintln!("{rpm} rpm: {checked} exponents, {} steps, worst distance {worst:.2} of the stated accuracy", fl.steps);
    }
}
