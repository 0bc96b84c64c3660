//! Tilts of the fixed frame (`hub tilt`) and rows in a blade's azimuth
//! `psi`, against exact identities. A massless swashplate or gimbal on
//! springs splits an isotropic rotor by multiblade harmonic: the
//! collective modes are the blade's with the collective spring shared by N
//! blades, the cyclic ones (each twice) the blade's with the cyclic
//! spring shared as Σ cos²ψ_k = N/2, and the rest the blade's with the
//! pitch (or flap slope) held. Each reference is a blade text, solved
//! without the rotor code.

use auxblade::modal::{Options, Solution};
use auxblade::rotor::{Rotor, RotorError};
use auxblade::{Blade, ConstraintSet, Study};

fn study(rpm: f64, aux: &str) -> Study {
    study_at(rpm, aux, None)
}

fn study_at(rpm: f64, aux: &str, per_series: Option<usize>) -> Study {
    let set = ConstraintSet::from_text("blade.aux", aux).unwrap();
    let mut blade = Blade::paper_sample().with_rpm(rpm);
    if let Some(n) = per_series {
        blade.coordinates = auxblade::model::blade::Coordinates::uniform(n);
    }
    Study::new(blade, set, &[], Options::default()).unwrap()
}

fn roots(sol: &Solution) -> Vec<f64> {
    let mut f: Vec<f64> = sol.modes.iter().map(|m| m.eigenvalue[0].hypot(m.eigenvalue[1])).collect();
    f.sort_by(f64::total_cmp);
    f
}

/// The rotor's roots against the union of `parts` (each with its count),
/// relative, to `tol`.
fn assert_union(label: &str, rotor: &Solution, parts: &[(&Solution, usize)], tol: f64) {
    let got = roots(rotor);
    let mut want: Vec<f64> = parts.iter().flat_map(|(s, n)| std::iter::repeat_n(roots(s), *n).flatten()).collect();
    want.sort_by(f64::total_cmp);
    assert_eq!(got.len(), want.len(), "{label}: {got:?} vs {want:?}");
    let worst = got.iter().zip(&want).map(|(g, w)| (g - w).abs() / w).fold(0.0, f64::max);
    assert!(worst <= tol, "{label}: worst {worst:e}\n{got:?}\n{want:?}");
}

/// The blade, flap and lag slopes held, its pitch on a root spring `k` in
/// both places (Eq. 29).
fn pitch_spring(rpm: f64, k: f64) -> Solution {
    study(rpm, &format!("at x = 0:\n  v' = 0\n  w' = 0\n  spring {k:e} on phi\n  M_x - {k:e}*phi = 0\n")).solve().unwrap()
}

/// A four- and a three-bladed rotor whose pitch links are rigid: blade k's
/// root pitch is the swashplate's command θ₀ + θ_1c cos ψ_k + θ_1s sin ψ_k,
/// the actuators' springs k_0 and k_1 hold the swashplate, and its
/// natural conditions balance the blades' root torsion moments against
/// them (the cyclic pair in cos ψ_k and sin ψ_k, a set constant in the
/// turning frame).
#[test]
fn a_swashplate_on_rigid_links_is_the_blade_on_its_share_of_the_actuators() {
    let (k0, k1) = (4e4, 6e4);
    for (n, rpm) in [(4usize, 0.0), (4, 286.0), (3, 286.0)] {
        let sum = |f: &str| (1..=n).map(|k| format!("M_x[{k}]{f}")).collect::<Vec<_>>().join(" + ");
        let text = format!(
            "rotor: {n} blades\nhub coordinate theta_0: spring {k0:e}\nhub tilt theta_1c, theta_1s: spring {k1:e}\nat x = 0:\n  v' = 0\n  w' = 0\n  \
             phi[k] = theta_0 + theta_1c*cos(psi[k]) + theta_1s*sin(psi[k])\n  {} - {k0:e}*theta_0 = 0\n  {} - {k1:e}*theta_1c = 0\n  {} - {k1:e}*theta_1s = 0\n",
            sum(""),
            (1..=n).map(|k| format!("M_x[{k}]*cos(psi[{k}])")).collect::<Vec<_>>().join(" + "),
            (1..=n).map(|k| format!("M_x[{k}]*sin(psi[{k}])")).collect::<Vec<_>>().join(" + "),
        );
        let rotor = Rotor::from_study(study(rpm, &text)).unwrap();
        assert_eq!((rotor.hub.len(), rotor.tilts.len(), rotor.conditions.len()), (3, 1, n + 3));
        let sol = rotor.solve().unwrap();
        let collective = pitch_spring(rpm, k0 / n as f64);
        let cyclic = pitch_spring(rpm, 2.0 * k1 / n as f64);
        let label = format!("{n} blades, {rpm} rpm");
        if n == 4 {
            let held = study(rpm, "at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n").solve().unwrap();
            assert_union(&label, &sol, &[(&collective, 1), (&cyclic, 2), (&held, 1)], 1e-9);
        } else {
            assert_union(&label, &sol, &[(&collective, 1), (&cyclic, 2)], 1e-9);
        }
    }
}

/// A three-bladed gimbal: the hub tilts freely but for a spring k_g, the
/// blades cantilevered to it (their root flap slopes its tilt at their
/// azimuth), its natural conditions balancing the blades' root flap
/// moments. The collective modes are the clamped blade's, the cyclic
/// ones the blade's with a root flap spring 2k_g/3.
#[test]
fn a_gimbal_is_the_blade_on_a_root_flap_spring_in_its_cyclic_modes() {
    let kg = 3e5;
    let text = format!(
        "rotor: 3 blades\nhub tilt g_c, g_s: spring {kg:e}\nat x = 0:\n  v' = 0\n  phi = 0\n  w' = g_c*cos(psi) + g_s*sin(psi)\n  \
         M_eta[1]*cos(psi[1]) + M_eta[2]*cos(psi[2]) + M_eta[3]*cos(psi[3]) + {kg:e}*g_c = 0\n  \
         M_eta[1]*sin(psi[1]) + M_eta[2]*sin(psi[2]) + M_eta[3]*sin(psi[3]) + {kg:e}*g_s = 0\n"
    );
    for rpm in [0.0, 286.0] {
        let sol = Rotor::from_study(study(rpm, &text)).unwrap().solve().unwrap();
        let clamped = study(rpm, "at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n").solve().unwrap();
        let k = 2.0 * kg / 3.0;
        let sprung =
            study(rpm, &format!("at x = 0:\n  v' = 0\n  phi = 0\n  spring {k:e} on w'\n  M_eta + {k:e}*w' = 0\n")).solve().unwrap();
        assert_union(&format!("gimbal, {rpm} rpm"), &sol, &[(&clamped, 1), (&sprung, 2)], 1e-9);
    }
}

/// A tilt's own inertia, damper and spring, coupled to nothing (a spring
/// of rate 0 names it): an isotropic oscillator of the fixed frame, whose
/// roots s_f = (−c ± √(c² − 4Ik))/2I appear in the turning frame at
/// s_f − iΩ and s_f + iΩ (its whirls against and with the rotation).
#[test]
fn a_tilts_own_terms_are_its_fixed_frame_oscillator_seen_from_the_turning_frame() {
    let (i, c, k, rpm): (f64, f64, f64, f64) = (40.0, 300.0, 2e5, 286.0);
    let om = rpm * std::f64::consts::PI / 30.0;
    let text = format!(
        "rotor: 3 blades\nhub tilt g_c, g_s: inertia {i:e}, spring {k:e}, damper {c:e}\nat x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n  spring 0 on w' - g_c*cos(psi) - g_s*sin(psi)\n"
    );
    let rotor = Rotor::from_study(study(rpm, &text)).unwrap();
    let sol = rotor.solve().unwrap();
    let (re, im) = (-c / (2.0 * i), (4.0 * i * k - c * c).sqrt() / (2.0 * i));
    for want in [im - om, im + om] {
        // The pencil's roots come with Im s ≥ 0: |im ∓ Ω| and Re s.
        let got = sol
            .modes
            .iter()
            .map(|m| (m.eigenvalue[0], m.eigenvalue[1]))
            .min_by(|a, b| ((a.1 - want.abs()).abs()).total_cmp(&(b.1 - want.abs()).abs()))
            .unwrap();
        assert!((got.0 - re).abs() <= 1e-9 * re.abs() && (got.1 - want.abs()).abs() <= 1e-9 * want.abs(), "{got:?} vs ({re}, {want})");
        let m = sol.modes.iter().find(|m| m.eigenvalue == [got.0, got.1]).unwrap();
        assert!(m.fractions.hub() > 0.999, "the tilt's own mode: hub share {}", m.fractions.hub());
    }
}

/// The swashplate example's pitch links (`examples/rotor/swashplate.aux`):
/// a spring k_pl between each blade's pitch and the swashplate's command,
/// in the energy and in its natural condition on the blade's root moment.
/// Its collective, cyclic and differential torsion modes are the blade's
/// with k_pl in series with k_0/4, with k_1/2, and alone. The natural
/// condition's multiplier moves the swashplate too, so at a finite series
/// the rotor and the blade differ by their discretisation (3.6e-4 on the
/// second collective torsion mode at 5 per series; at 12 per series
/// 3.2e-5 on the third, where the blade's own distance from its value at
/// 40 per series is 7.6e-4, and the rotor's is smaller). The three lowest
/// of each pattern agree to 5e-5 at 12 per series.
#[test]
fn the_swashplate_examples_pitch_links_are_the_blade_on_the_links_in_series() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/rotor/swashplate.aux")).unwrap();
    let (kpl, k0, k1) = (2e4, 4e4, 6e4);
    let series = |a: f64, b: f64| a * b / (a + b);
    let rotor = Rotor::from_study(study_at(286.0, &text, Some(12))).unwrap();
    let sol = rotor.solve().unwrap();
    let torsion = |s: &Solution, pattern: Option<&str>| -> Vec<f64> {
        let mut f: Vec<f64> = s
            .modes
            .iter()
            .filter(|m| m.dominant.family == auxblade::modal::Family::Torsion)
            .filter(|m| pattern.is_none_or(|p| rotor.pattern(m).is_some_and(|x| x.label() == p)))
            .map(|m| m.eigenvalue[1])
            .collect();
        f.sort_by(f64::total_cmp);
        f.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs());
        f.truncate(3);
        f
    };
    let blade = |k: f64| {
        let s = study_at(286.0, &format!("at x = 0:\n  v' = 0\n  w' = 0\n  spring {k:e} on phi\n  M_x - {k:e}*phi = 0\n"), Some(12));
        torsion(&s.solve().unwrap(), None)
    };
    for (pattern, k) in [("collective", series(kpl, k0 / 4.0)), ("cyclic 1", series(kpl, k1 / 2.0)), ("differential", kpl)] {
        let (got, want) = (torsion(&sol, Some(pattern)), blade(k));
        assert_eq!(got.len(), 3, "{pattern}: {got:?}");
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() <= 5e-5 * w, "{pattern}: {got:?} vs {want:?}");
        }
    }
}

fn refused(text: &str) -> String {
    match ConstraintSet::from_text("r.aux", text) {
        Ok(set) => {
            let study = Study::new(Blade::paper_sample().with_rpm(286.0), set, &[], Options::default()).unwrap();
            let err: RotorError = Rotor::from_study(study).and_then(|r| r.solve()).err().unwrap_or_else(|| panic!("accepted: {text}"));
            format!("rotor: {err}")
        }
        Err(d) => {
            d.0.iter().map(|d| format!("{}..{} {} {}", d.span.start, d.span.end, d.message, d.help.clone().unwrap_or_default())).collect()
        }
    }
}

/// What a tilt or `psi` cannot be is a located error, never a periodic
/// system solved as a constant one.
#[test]
fn rows_that_turn_with_the_rotor_and_misplaced_azimuths_are_refused() {
    let head = "rotor: 4 blades\nhub tilt a, b: spring 1e4\nat x = 0:\n  v' = 0\n  w' = 0\n";
    // One component alone turns with the rotor in the turning frame.
    let e = refused(&format!("{head}  phi = a*cos(psi)\n"));
    assert!(e.contains("turn with the rotor") && e.contains("theta_1c*cos(psi) + theta_1s*sin(psi)"), "{e}");
    // A sum over the blades' azimuths without its sine partner.
    let e = refused(&format!("{head}  phi = a*cos(psi) + b*sin(psi)\n  M_x[1]*cos(psi[1]) + M_x[3]*cos(psi[3]) - 1e4*a = 0\n"));
    assert!(e.contains("turn with the rotor"), "{e}");
    // A blade's own azimuth on one blade, and outside a rotor's rows.
    let e = refused("at x = 0:\n  phi = 0.1*cos(psi)\n");
    assert!(e.contains("no rotor"), "{e}");
    let e = refused(&format!("{head}  phi = 0.1*cos(psi)\n"));
    assert!(e.contains("`psi` in a blade's own condition"), "{e}");
    let e = refused(&format!("{head}  phi[2] = a*cos(psi) + b*sin(psi)\n"));
    assert!(e.contains("`psi` without a blade") && e.contains("psi[2]"), "{e}");
    let e = refused(&format!("{head}  phi[2] = a*cos(psi[5]) + b*sin(psi[5])\n"));
    assert!(e.contains("blades are 1 to 4"), "{e}");
    let e = refused(&format!("{head}  spring 1e3*cos(psi) on phi - a*cos(psi) - b*sin(psi)\n"));
    assert!(e.contains("`psi` cannot appear here"), "{e}");
    // Declarations.
    let e = refused("hub tilt a, b\n");
    assert!(e.contains("needs a rotor"), "{e}");
    let e = refused("rotor: 2 blades\nhub tilt a, a\nat x = 0:\n  phi = a\n");
    assert!(e.contains("one name"), "{e}");
    let e = refused("rotor: 2 blades\nhub tilt a, b: spring -1\nat x = 0:\n  phi = a\n");
    assert!(e.contains("negative"), "{e}");
    // A two-bladed rotor's η component: no blade's azimuth reaches it, and
    // with no inertia of its own it stays at zero; the rotor solves, sprung
    // or free.
    let mut sol = None;
    for opts in [": spring 1e4", ""] {
        let text = format!("rotor: 2 blades\nhub tilt a, b{opts}\nat x = 0:\n  v' = 0\n  w' = 0\n  phi = a*cos(psi) + b*sin(psi)\n");
        let rotor = Rotor::from_study(study(286.0, &text)).unwrap();
        assert_eq!(rotor.conditions.len(), 3, "{opts}: each blade's row and η = 0");
        sol = Some(rotor.solve().unwrap());
    }
    let sol = sol.unwrap();
    assert!(sol.modes.iter().all(|m| m.eigenvalue[0].abs() <= 1e-9 * m.eigenvalue[1].abs().max(1.0)), "undamped");
}
