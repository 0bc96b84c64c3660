//! Complex mode shapes of damped modes against the FE
//! reference (`auxblade_reference::fe`, Hermite beam elements with root
//! springs and dampers, no shared code with the modal path). Both shapes have
//! an arbitrary complex scale, so each is divided by its own tip value; what
//! remains, u(x)/u(L), is a property of the mode, with a phase that varies
//! along the span for a damped mode.

use crate::common::*;
use auxblade::modal::shapes::{shape, ShapeForm};
use auxblade::modal::{Family, Kind, Mode};
use auxblade::model::blade::Coordinates;
use auxblade::Blade;
use auxblade_reference::fe::{fe_modes, Family as FeFamily, FeMode, FeRoot, FeSolution, RootSlope};
use faer::c64;

const K_BETA: f64 = 1e4;
const K_ZETA: f64 = 1e5;
const K_THETA: f64 = 67787.0;

fn nearest(fe: &FeSolution, family: FeFamily, s: c64) -> &FeMode {
    fe.family_modes(family).into_iter().min_by(|a, b| (a.s_c64() - s).norm().total_cmp(&(b.s_c64() - s).norm())).unwrap()
}

#[test]
fn damped_shapes_match_the_fe_reference_in_amplitude_and_phase() {
    let (cz, cb, ct) = (3e4, 3e3, 30.0);
    let blade = Blade::paper_sample().with_coordinates(Coordinates::uniform(14));
    let m = model(&blade);
    let set = text("examples/constraints/articulated.aux");
    let sol = solve(&m, &set, &[("c_zeta", cz), ("c_beta", cb), ("c_theta", ct)]);
    let root =
        FeRoot::new(RootSlope::Hinge { k: K_ZETA, c: cz }, RootSlope::Hinge { k: K_BETA, c: cb }, RootSlope::Hinge { k: K_THETA, c: ct });
    let fe = fe_modes(&blade, &root, 120).unwrap();
    let mut checked = 0;
    for (family, fe_family) in [(Family::Lag, FeFamily::Lag), (Family::Flap, FeFamily::Flap)] {
        let ours: Vec<&Mode> =
            sol.modes.iter().filter(|md| md.kind == Kind::Blade && md.dominant == family && md.eigenvalue[1] > 1e-6).take(2).collect();
        for md in ours {
            let s = c64::new(md.eigenvalue[0], md.eigenvalue[1]);
            let fm = nearest(&fe, fe_family, s);
            assert!((fm.s_c64() - s).norm() <= 1e-3 * s.norm(), "{family:?}: eigenvalue {s} vs FE {}", fm.s_c64());
            let sh = shape(&m, md, 21);
            let (ours_f, fe_f): (Vec<c64>, Vec<c64>) = match family {
                Family::Lag => (sh.fields.v.clone(), sh.x.iter().map(|&x| fm.shape.v_at(x)).collect()),
                _ => (sh.fields.w.clone(), sh.x.iter().map(|&x| fm.shape.w_at(x)).collect()),
            };
            let (ot, ft) = (*ours_f.last().unwrap(), *fe_f.last().unwrap());
            let mut phase_spread: f64 = 0.0;
            let biggest = fe_f.iter().map(|b| (b / ft).norm()).fold(0.0, f64::max);
            for (i, (&a, &b)) in ours_f.iter().zip(&fe_f).enumerate().skip(1) {
                let (ra, rb) = (a / ot, b / ft);
                assert!((ra - rb).norm() <= 1e-3 * biggest, "{family:?} s = {s:.4}, x = {}: {ra:.6} vs FE {rb:.6}", sh.x[i]);
                phase_spread = phase_spread.max(rb.im.atan2(rb.re).abs());
            }
            // The moment along the span, relative to the tip displacement: modal
            // series converge slowly in moments near the root (Fig. 4), so 3 % of
            // the peak (2.6 % is the worst, at x = 0.37 m of the first flap mode).
            for (i, &x) in sh.x.iter().enumerate().take(sh.x.len() - 2) {
                let (a, b) = match family {
                    Family::Lag => (sh.fields.m_zeta[i] / ot, fe.lag_moment(fm, x) / ft),
                    _ => (sh.fields.m_eta[i] / ot, fe.flap_moment(fm, x) / ft),
                };
                let along = match family {
                    Family::Lag => &sh.fields.m_zeta,
                    _ => &sh.fields.m_eta,
                };
                let scale = along.iter().map(|z| z.norm()).fold(0.0, f64::max) / ot.norm();
                assert!((a - b).norm() <= 3e-2 * scale, "{family:?} s = {s:.4}, moment at x = {x}: {a:.3} vs FE {b:.3} (scale {scale:.3})");
            }
            eprintln!("{family:?} s = {s:.4}: phase of u(x)/u(L) spans {:.3} deg", phase_spread.to_degrees());
            checked += 1;
        }
    }
    assert_eq!(checked, 4);
}

#[test]
fn undamped_shapes_are_real_and_both_forms_describe_the_same_field() {
    let m = model(&Blade::paper_sample());
    let set = text("examples/constraints/articulated.aux");
    let undamped = solve(&m, &set, &[]);
    for md in undamped.modes.iter().take(6) {
        let sh = shape(&m, md, 11);
        assert!(sh.imaginary_share() < 1e-9, "undamped mode at {:?}: imaginary share {}", md.eigenvalue, sh.imaginary_share());
    }
    let damped = solve(&m, &set, &[("c_zeta", 3e4)]);
    let md = damped.modes.iter().find(|md| md.dominant == Family::Lag && md.damping_ratio > 0.01 && md.eigenvalue[1] > 1e-6).unwrap();
    let sh = shape(&m, md, 11);
    assert!(sh.imaginary_share() > 1e-3, "a damped lag mode has a complex shape: {}", sh.imaginary_share());
    let (ri, ap) = (sh.columns(ShapeForm::ReIm), sh.columns(ShapeForm::AmpPhase));
    let names: Vec<&str> = ri.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "x_m",
            "v_re_m",
            "v_im_m",
            "w_re_m",
            "w_im_m",
            "phi_re_rad",
            "phi_im_rad",
            "M_eta_re_N_m",
            "M_eta_im_N_m",
            "M_zeta_re_N_m",
            "M_zeta_im_N_m",
            "M_x_re_N_m",
            "M_x_im_N_m",
            "dv_dx_re_rad",
            "dv_dx_im_rad",
            "dw_dx_re_rad",
            "dw_dx_im_rad",
            "d2v_dx2_re_1_per_m",
            "d2v_dx2_im_1_per_m",
            "d2w_dx2_re_1_per_m",
            "d2w_dx2_im_1_per_m",
            "dphi_dx_re_rad_per_m",
            "dphi_dx_im_rad_per_m"
        ]
    );
    assert_eq!(ap[2].name, "v_phase_deg");
    for k in 0..11 {
        // Phases of values below 1e-12 of the field's largest are written as 0.
        let floor = 1e-12 * ap[1 + 2 * k].values.iter().copied().fold(0.0, f64::max);
        for i in 0..sh.x.len() {
            let (re, im) = (ri[1 + 2 * k].values[i], ri[2 + 2 * k].values[i]);
            let (amp, ph) = (ap[1 + 2 * k].values[i], ap[2 + 2 * k].values[i].to_radians());
            if amp <= floor {
                assert_eq!(ph, 0.0, "k {k} i {i} amp {amp:e} floor {floor:e} re {re:e} im {im:e}");
                continue;
            }
            assert!((amp * ph.cos() - re).abs() <= 1e-12 * amp && (amp * ph.sin() - im).abs() <= 1e-12 * amp);
        }
    }
}

/// The uniform clamped–free beam's mode n (from 1) over its tip value and
/// its first two derivatives (per m), in closed form.
fn cantilever_mode(n: usize, l: f64, x: f64) -> [f64; 3] {
    let z: f64 = [1.875104068711961, 4.694091132974175][n - 1];
    let s = (z.cosh() + z.cos()) / (z.sinh() + z.sin());
    let b = z / l;
    let f = |t: f64| {
        [
            (b * t).cosh() - (b * t).cos() - s * ((b * t).sinh() - (b * t).sin()),
            b * ((b * t).sinh() + (b * t).sin() - s * ((b * t).cosh() - (b * t).cos())),
            b * b * ((b * t).cosh() + (b * t).cos() - s * ((b * t).sinh() + (b * t).sin())),
        ]
    };
    let (v, tip) = (f(x), f(l)[0]);
    v.map(|y| y / tip)
}

#[test]
fn normalised_shapes_slopes_curvatures_and_modal_mass_of_the_exact_cantilever() {
    use auxblade::modal::shapes::{modal_mass, normalize, Normalize};
    // The paper's uniform blade at rest, clamped: its flap modes are the
    // uniform beam's, whose tip-normalised modal mass is m L / 4 for every
    // mode (∫ F² = L/4 when F(L) = 1).
    let blade = Blade::paper_sample().with_rpm(0.0).with_coordinates(Coordinates::uniform(14));
    let m = model(&blade);
    let sol = solve(&m, &text("examples/constraints/cantilever.aux"), &[]);
    let (mass, l) = (14.341, blade.length);
    for n in [1, 2] {
        let mode = sol.modes.iter().filter(|x| x.kind == Kind::Blade && x.dominant == Family::Flap).nth(n - 1).unwrap();
        let (s, c) = normalize(&m, mode, shape(&m, mode, 41), Normalize::Tip);
        assert!((s.fields.w.last().unwrap() - c64::new(1.0, 0.0)).norm() < 1e-14);
        assert_rel(&format!("flap {n} modal mass at unit tip"), &[modal_mass(&m, &mode.q) * c.norm_sqr()], &[mass * l / 4.0], 1e-8);
        let ei = 8.3225e4;
        for (i, &x) in s.x.iter().enumerate() {
            let [w, w1, w2] = cantilever_mode(n, l, x);
            assert!((s.fields.w[i].re - w).abs() < 1e-8, "w at {x}");
            assert!((s.fields.dw_dx[i].re - w1).abs() < 1e-7 / l, "w' at {x}: {} vs {w1}", s.fields.dw_dx[i].re);
            assert!((s.fields.d2w_dx2[i].re - w2).abs() < 2e-5 / (l * l), "w'' at {x}: {} vs {w2}", s.fields.d2w_dx2[i].re);
            // M_eta = −EI w″ (right-hand moments), through the recovery of
            // Eq. 14: the curvature column and the moment column agree.
            assert!((s.fields.m_eta[i].re + ei * s.fields.d2w_dx2[i].re).abs() < 1e-6 * ei * w2.abs().max(1.0 / (l * l)), "M_eta at {x}");
        }
        let (mx, _) = normalize(&m, mode, shape(&m, mode, 41), Normalize::Max);
        assert!((mx.fields.w.iter().map(|z| z.norm()).fold(0.0, f64::max) - 1.0).abs() < 1e-14);
        // The effective mass (∫ m φ)² / ∫ m φ² of the closed-form mode, by
        // Simpson's rule on 2000 intervals: 61.3 % and 18.8 % of the mass.
        let k = 2000;
        let (mut lsum, mut msum) = (0.0, 0.0);
        for i in 0..=k {
            let x = l * i as f64 / k as f64;
            let wgt = if i == 0 || i == k {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            } * l
                / (3.0 * k as f64);
            let phi = cantilever_mode(n, l, x)[0];
            lsum += wgt * mass * phi;
            msum += wgt * mass * phi * phi;
        }
        let p = auxblade::modal::shapes::participation(&m, &mode.q);
        assert_rel(&format!("flap {n} effective mass"), &[p.effective_mass[1]], &[lsum * lsum / msum], 1e-7);
        assert!(p.effective_mass[0] < 1e-20 && p.effective_mass[2] < 1e-20, "{p:?}");
        eprintln!("flap {n}: effective mass {:.4} of the blade's", p.effective_mass[1] / (mass * l));
        let (ms, c) = normalize(&m, mode, shape(&m, mode, 41), Normalize::Mass);
        assert!((modal_mass(&m, &mode.q) * c.norm_sqr() - 1.0).abs() < 1e-12);
        assert_rel("mass-normalised tip", &[ms.fields.w.last().unwrap().norm()], &[(4.0 / (mass * l)).sqrt()], 1e-8);
    }
}
