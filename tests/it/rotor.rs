//! Rotors of identical blades on a hub (`auxblade::rotor`), against exact
//! identities: a two-bladed teetering rotor splits into the blade's
//! symmetric modes, clamped at the root, and its antisymmetric modes,
//! hinged there (or sprung, with half the teeter spring per blade).

use auxblade::constraints::{Field, Quantity, QuantityKind};
use auxblade::modal::{Family, Options, Solution};
use auxblade::model::dofs::ComponentKind;
use auxblade::rotor::{Condition, HubCoordinate, Load, Rate, Rotor, RotorError, Term};
use auxblade::{Blade, ConstraintSet, Study};

/// The paper's blade (Sec. IV.A) at `rpm`, with `aux` at its root.
fn study(rpm: f64, aux: &str) -> Study {
    let set = ConstraintSet::from_text("blade.aux", aux).unwrap();
    Study::new(Blade::paper_sample().with_rpm(rpm), set, &[], Options::default()).unwrap()
}

fn frequencies(sol: &Solution) -> Vec<f64> {
    let mut f: Vec<f64> = sol.modes.iter().map(|m| m.eigenvalue[0].hypot(m.eigenvalue[1])).collect();
    f.sort_by(f64::total_cmp);
    f
}

fn teeter_term() -> Term {
    Term::Hub { coordinate: 0, t_order: 0 }
}

fn blade(k: usize, quantity: Quantity) -> Term {
    Term::Blade { blade: k, quantity, x: 0.0 }
}

/// A two-bladed teetering rotor: each blade's lag slope and pitch held at
/// the root, its flap slope the teeter angle (blade 2 opposite), and the
/// teeter's natural condition M_eta[1] − M_eta[2] + k·teeter = 0 with the
/// teeter spring k.
fn teetering(rpm: f64, spring: f64) -> Rotor {
    let slope = Quantity::field(Field::W, 1);
    let m_eta = Quantity::resultant(QuantityKind::MEta);
    let teeter = Term::Hub { coordinate: 0, t_order: 0 };
    Rotor {
        blade: study(rpm, "at x = 0:\n  v' = 0\n  phi = 0\n"),
        blades: 2,
        hub: vec![HubCoordinate { spring, ..HubCoordinate::free("teeter") }],
        translation: None,
        conditions: vec![
            Condition { terms: vec![(1.0, blade(0, slope)), (-1.0, teeter)] },
            Condition { terms: vec![(1.0, blade(1, slope)), (1.0, teeter)] },
            Condition { terms: vec![(1.0, blade(0, m_eta)), (-1.0, blade(1, m_eta)), (spring, teeter)] },
        ],
        loads: Vec::new(),
        tilts: Vec::new(),
        rotation: None,
        differ: Vec::new(),
    }
}

/// The rotor's modes against the union of `a`'s and `b`'s, to `tol`.
fn assert_union(label: &str, rotor: &Solution, a: &Solution, b: &Solution, tol: f64) {
    let got = frequencies(rotor);
    let mut want = [frequencies(a), frequencies(b)].concat();
    want.sort_by(f64::total_cmp);
    assert_eq!(got.len(), want.len(), "{label}: {got:?} vs {want:?}");
    // Relative, and against the largest root for a zero one (the rigid
    // teeter at rest).
    let top = want.last().copied().unwrap_or(1.0);
    let worst = got.iter().zip(&want).map(|(g, w)| (g - w).abs() / w.max(top * 1e-9)).fold(0.0, f64::max);
    assert!(worst.is_finite() && want.iter().all(|w| w.is_finite()), "{label}: {got:?}");
    assert!(worst <= tol, "{label}: worst {worst:e}\n{got:?}\n{want:?}");
}

/// Issue #32's teetering identity: zero undersling, no teeter inertia.
#[test]
fn a_free_teetering_pair_is_the_clamped_and_the_hinged_blade() {
    for rpm in [0.0, 286.0] {
        let rotor = teetering(rpm, 0.0).solve().unwrap();
        let clamped = study(rpm, "at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n").solve().unwrap();
        let hinged = study(rpm, "at x = 0:\n  v' = 0\n  phi = 0\n  M_eta = 0\n").solve().unwrap();
        assert_union(&format!("{rpm} rpm"), &rotor, &clamped, &hinged, 1e-9);
        // The rigid flap of the hinged blade is the teeter mode: at 286 rpm
        // its frequency is Ω (the hinge is at the shaft), and it is among
        // the rotor's.
        if rpm > 0.0 {
            let omega = rpm * std::f64::consts::PI / 30.0;
            assert!(frequencies(&rotor).iter().any(|f| (f / omega - 1.0).abs() < 1e-6), "{:?}", frequencies(&rotor));
        }
    }
}

/// A teeter spring k is, on each blade of the antisymmetric modes, a root
/// flap spring k/2 (in the energy and in its natural condition, Eq. 29c).
#[test]
fn a_sprung_teeter_is_half_its_spring_on_each_blade() {
    let k = 2.0e4;
    let rotor = teetering(286.0, k).solve().unwrap();
    let clamped = study(286.0, "at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n").solve().unwrap();
    let sprung =
        study(286.0, &format!("at x = 0:\n  v' = 0\n  phi = 0\n  spring {h} on w'\n  M_eta + {h}*w' = 0\n", h = k / 2.0)).solve().unwrap();
    assert_union("sprung teeter", &rotor, &clamped, &sprung, 1e-9);
}

#[test]
fn the_rotor_names_each_blade_and_its_hub_coordinates() {
    let rotor = teetering(286.0, 0.0);
    let dofs = rotor.dofs().unwrap();
    let names: Vec<(&str, ComponentKind)> = dofs.components().iter().map(|c| (c.name(), c.kind())).collect();
    assert_eq!(names, [("blade 1", ComponentKind::Blade), ("blade 2", ComponentKind::Blade), ("teeter", ComponentKind::Hub)]);
    let n = rotor.blade.system.n();
    assert_eq!(dofs.n(), 2 * n + 1);
    let sol = rotor.solve().unwrap();
    for m in &sol.modes {
        // Each mode is symmetric or antisymmetric: both blades carry half
        // its kinetic energy (the teeter coordinate has no inertia). A pair
        // of modes at one frequency (lag and torsion are clamped alike in
        // both) may mix, so only the sum is checked there.
        let (one, two) = (m.fractions.component(0), m.fractions.component(1));
        assert!((one + two - 1.0).abs() < 1e-9 && m.fractions.component(2).abs() < 1e-12, "{:?}", m.fractions);
        assert_ne!(m.dominant.family, Family::Hub);
    }
    // The error estimate pairs modes through a finer blade basis.
    let est = rotor.error_estimates(&sol).unwrap().unwrap();
    assert_eq!(est.per_mode.len(), sol.modes.len());
    assert!(est.per_mode.iter().take(4).all(|e| e.is_some_and(|e| e < 1e-2)), "{:?}", est.per_mode);
}

#[test]
fn a_rotor_refuses_what_it_cannot_hold() {
    let mut r = teetering(0.0, 0.0);
    r.conditions[0].terms[0].1 = blade(2, Quantity::field(Field::W, 1));
    assert_eq!(r.system().unwrap_err(), RotorError::NoSuchBlade { condition: 0, blade: 2, blades: 2 });
    let mut r = teetering(0.0, 0.0);
    r.conditions[1].terms[1].1 = Term::Hub { coordinate: 1, t_order: 0 };
    assert!(matches!(r.system(), Err(RotorError::NoSuchHubCoordinate { condition: 1, .. })));
    let mut r = teetering(0.0, 0.0);
    r.hub[0].inertia = -1.0;
    assert!(matches!(r.system(), Err(RotorError::HubProperty { .. })));
    // v(0) = 0 holds in the basis already: the row vanishes.
    let mut r = teetering(0.0, 0.0);
    r.conditions.push(Condition { terms: vec![(1.0, blade(0, Quantity::field(Field::V, 0)))] });
    assert_eq!(r.system().unwrap_err(), RotorError::EmptyRow { condition: 3 });
    let mut r = teetering(0.0, 0.0);
    r.conditions[2].terms[0].0 = f64::NAN;
    assert!(matches!(r.system(), Err(RotorError::Coefficient { condition: 2, .. })));
    let mut r = teetering(0.0, 0.0);
    r.loads.push(Load { rate: Rate::Damper, value: -1.0, terms: vec![(1.0, teeter_term())] });
    assert!(matches!(r.system(), Err(RotorError::LoadRate { load: 0, .. })));
    let r = Rotor { blades: 0, ..teetering(0.0, 0.0) };
    assert_eq!(r.system().unwrap_err(), RotorError::NoBlades);
}

/// An interblade damper c on v'[1] − v'[2] between two blades with free lag
/// hinges at the root (zero offset), with its natural conditions
/// M_zeta[1] − c·(v̇'[1] − v̇'[2]) = 0 and M_zeta[2] + c·(v̇'[1] − v̇'[2]) = 0:
/// the symmetric modes do not stretch it (the free-hinged blade), the
/// antisymmetric ones stretch it twice over (v'[1] − v'[2] = 2v'), so
/// each blade carries a root lag damper 2c, in the energy and its natural
/// condition (Eq. 29b). Damped, complex modes.
#[test]
fn an_interblade_damper_is_twice_its_rate_on_each_blade_of_the_antisymmetric_modes() {
    let c = 300.0;
    let rpm = 286.0;
    let lag = Quantity::field(Field::V, 1);
    let lag_rate = Quantity { t_order: 1, ..lag };
    let m_zeta = Quantity::resultant(QuantityKind::MZeta);
    let rotor = Rotor {
        blade: study(rpm, "at x = 0:\n  w' = 0\n  phi = 0\n"),
        blades: 2,
        hub: Vec::new(),
        translation: None,
        conditions: vec![
            Condition { terms: vec![(1.0, blade(0, m_zeta)), (-c, blade(0, lag_rate)), (c, blade(1, lag_rate))] },
            Condition { terms: vec![(1.0, blade(1, m_zeta)), (c, blade(0, lag_rate)), (-c, blade(1, lag_rate))] },
        ],
        loads: vec![Load { rate: Rate::Damper, value: c, terms: vec![(1.0, blade(0, lag)), (-1.0, blade(1, lag))] }],
        tilts: Vec::new(),
        rotation: None,
        differ: Vec::new(),
    };
    let sol = rotor.solve().unwrap();
    let free = study(rpm, "at x = 0:\n  w' = 0\n  phi = 0\n  M_zeta = 0\n").solve().unwrap();
    let damped = study(rpm, &format!("at x = 0:\n  w' = 0\n  phi = 0\n  damper {d} on v'\n  M_zeta - {d}*dot(v') = 0\n", d = 2.0 * c))
        .solve()
        .unwrap();
    // Compare the roots themselves (Re and Im), sorted by |s| then Im.
    let roots = |s: &Solution| {
        let mut r: Vec<(f64, f64)> = s.modes.iter().map(|m| (m.eigenvalue[0], m.eigenvalue[1])).collect();
        r.sort_by(|a, b| a.0.hypot(a.1).total_cmp(&b.0.hypot(b.1)).then(a.1.total_cmp(&b.1)));
        r
    };
    let got = roots(&sol);
    let mut want = [roots(&free), roots(&damped)].concat();
    want.sort_by(|a, b| a.0.hypot(a.1).total_cmp(&b.0.hypot(b.1)).then(a.1.total_cmp(&b.1)));
    assert_eq!(got.len(), want.len(), "{got:?}\n{want:?}");
    let top = want.iter().map(|w| w.0.hypot(w.1)).fold(0.0, f64::max);
    let worst = got.iter().zip(&want).map(|(g, w)| (g.0 - w.0).hypot(g.1 - w.1) / w.0.hypot(w.1).max(1e-9 * top)).fold(0.0, f64::max);
    assert!(worst <= 1e-9, "worst {worst:e}\n{got:?}\n{want:?}");
    // The damper damps: some root has Re s < 0 well beyond rounding.
    assert!(got.iter().any(|g| g.0 < -1e-3 * g.1.abs()), "{got:?}");
}

/// Over rotor speeds (a fan plot), the free teeter's rigid mode stays at
/// exactly Ω (a flap hinge on the shaft axis), and the rotor at each speed
/// is the rotor built there.
#[test]
fn the_rigid_teeter_follows_the_rotor_speed() {
    let base = teetering(0.0, 0.0);
    for rpm in [50.0, 150.0, 286.0, 400.0] {
        let moved = base.at_rpm(rpm).unwrap().solve().unwrap();
        let built = teetering(rpm, 0.0).solve().unwrap();
        assert_eq!(frequencies(&moved), frequencies(&built), "{rpm} rpm");
        let omega = rpm * std::f64::consts::PI / 30.0;
        let nearest = frequencies(&moved).into_iter().map(|f| (f / omega - 1.0).abs()).fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-9, "{rpm} rpm: nearest root to Ω is {nearest:e} off");
    }
}

/// The rotor of a conditions text (`rotor: 2 blades`, issue #32's exact
/// syntax), built by `Rotor::from_study`.
fn text_rotor(rpm: f64, aux: &str) -> Result<Rotor, RotorError> {
    Rotor::from_study(study(rpm, aux))
}

const TEETER: &str = "rotor: 2 blades
hub coordinate teeter                 # rad; a rigid rotation of the hub about the teeter axis
at x = 0:
  v' = 0
  phi = 0
  w'[1] - teeter = 0                  # Q[k] is quantity Q of blade k; Q alone means every blade
  w'[2] + teeter = 0
  M_eta[1] - M_eta[2] = 0             # the free teeter's natural condition
";

/// The teetering text has the union of the clamped and the
/// zero-offset hinged blade (both as blade texts, solved without the rotor
/// code) at 0 and 286 rpm, to 1e-9.
#[test]
fn the_teetering_text_is_the_clamped_and_the_hinged_blade() {
    for rpm in [0.0, 286.0] {
        let rotor = text_rotor(rpm, TEETER).unwrap();
        assert_eq!((rotor.blades, rotor.hub.len(), rotor.conditions.len()), (2, 1, 3));
        let sol = rotor.solve().unwrap();
        let clamped = study(rpm, "at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n").solve().unwrap();
        let hinged = study(rpm, "at x = 0:\n  v' = 0\n  phi = 0\n  M_eta = 0\n").solve().unwrap();
        assert_union(&format!("text, {rpm} rpm"), &sol, &clamped, &hinged, 1e-9);
        // The same text at another speed, moved there.
        let moved = text_rotor(0.0, TEETER).unwrap().at_rpm(rpm).unwrap().solve().unwrap();
        assert_eq!(frequencies(&moved), frequencies(&sol));
    }
}

/// A hub coordinate's own spring, with parameters (`hub coordinate teeter:
/// spring k_t`), and a per-blade expansion (`w' - s*teeter = 0` is each
/// blade's, s = ±1 written through blade-indexed rows): the sprung teeter
/// is the clamped blade and the blade with a root flap spring k/2.
#[test]
fn a_sprung_teeter_text_is_half_its_spring_on_each_blade() {
    let k = 2.0e4;
    let text = "param k_t = 2e4
rotor: 2 blades
hub coordinate teeter: spring k_t
at x = 0:
  v' = 0; phi = 0
  w'[1] - teeter = 0
  w'[2] + teeter = 0
  M_eta[1] - M_eta[2] + k_t*teeter = 0
";
    let rotor = text_rotor(286.0, text).unwrap();
    assert_eq!(rotor.hub[0].spring, k);
    let sol = rotor.solve().unwrap();
    let clamped = study(286.0, "at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n").solve().unwrap();
    let sprung =
        study(286.0, &format!("at x = 0:\n  v' = 0\n  phi = 0\n  spring {h} on w'\n  M_eta + {h}*w' = 0\n", h = k / 2.0)).solve().unwrap();
    assert_union("sprung text", &sol, &clamped, &sprung, 1e-9);
}

/// The interblade damper as text: `damper c on v'[1] - v'[2]` with root
/// lag hinges written per blade: the free hinged blade and the blade with
/// a root lag damper 2c.
#[test]
fn an_interblade_damper_text_is_twice_its_rate_on_each_blade() {
    let c = 300.0;
    let text = format!(
        "rotor: 2 blades
at x = 0:
  w' = 0
  phi = 0
  damper {c} on v'[1] - v'[2]
  M_zeta[1] - {c}*(dot(v'[1]) - dot(v'[2])) = 0
  M_zeta[2] + {c}*(dot(v'[1]) - dot(v'[2])) = 0
"
    );
    let rotor = text_rotor(286.0, &text).unwrap();
    assert_eq!((rotor.conditions.len(), rotor.loads.len()), (2, 1));
    let sol = rotor.solve().unwrap();
    let free = study(286.0, "at x = 0:\n  w' = 0\n  phi = 0\n  M_zeta = 0\n").solve().unwrap();
    let damped = study(286.0, &format!("at x = 0:\n  w' = 0\n  phi = 0\n  damper {d} on v'\n  M_zeta - {d}*dot(v') = 0\n", d = 2.0 * c))
        .solve()
        .unwrap();
    let f = |s: &Solution| frequencies(s);
    let mut want = [f(&free), f(&damped)].concat();
    want.sort_by(f64::total_cmp);
    let got = f(&sol);
    assert_eq!(got.len(), want.len());
    let worst = got.iter().zip(&want).map(|(g, w)| (g - w).abs() / w).fold(0.0, f64::max);
    assert!(worst <= 1e-9, "worst {worst:e}");
}

/// A root `lag hinge, damper C` (the second example's root) is
/// the blade's root lag damper in both places (Eq. 29b), on every blade.
#[test]
fn a_root_lag_hinge_with_a_damper_is_the_root_damper_in_both_places() {
    let hinge = study(286.0, "at x = 0:\n  lag hinge, damper 4067.5\n  w' = 0\n  phi = 0\n").solve().unwrap();
    let written = study(286.0, "at x = 0:\n  damper 4067.5 on v'\n  M_zeta - 4067.5*dot(v') = 0\n  w' = 0\n  phi = 0\n").solve().unwrap();
    let roots = |s: &Solution| s.modes.iter().map(|m| m.eigenvalue).collect::<Vec<_>>();
    assert_eq!(roots(&hinge), roots(&written));
}

/// What the language refuses, located at its line.
#[test]
fn rotor_texts_that_cannot_be_are_located_errors() {
    let err = |text: &str| match ConstraintSet::from_text("r.aux", text) {
        Ok(_) => panic!("accepted: {text}"),
        Err(d) => d.0.iter().map(|d| format!("{}..{} {}", d.span.start, d.span.end, d.message)).collect::<Vec<_>>().join("; "),
    };
    let e = err("at x = 0:\n  w'[1] = 0\n");
    assert!(e.contains("declares no rotor"), "{e}");
    let e = err("rotor: 2 blades\nat x = 0:\n  w'[3] = 0\n");
    assert!(e.contains("blades are 1 to 2") && e.starts_with("30..33"), "{e}");
    let e = err("rotor: 2 blades\nhub coordinate teeter\nat x = 0:\n  w'[1] - w' = 0\n");
    assert!(e.contains("with and without an index"), "{e}");
    let e = err("rotor: 0 blades\n");
    assert!(e.contains("1 to 64 blades"), "{e}");
    let e = err("hub coordinate teeter\n");
    assert!(e.contains("needs a rotor"), "{e}");
    let e = err("rotor: 2 blades\nhub coordinate phi\n");
    assert!(e.contains("reserved"), "{e}");
    let e = err("rotor: 2 blades\nhub coordinate t1: inertia -1\n");
    assert!(e.contains("negative"), "{e}");
    let e = err("at x = 0:\n  damper 3 on v' - w'\n");
    assert!(e.contains("needs a rotor"), "{e}");
    let e = err("rotor: 2 blades\nhub coordinate teeter\nat x = 0:\n  w'[1] - teeter' = 0\n");
    assert!(e.contains("x-derivatives"), "{e}");
    let e = err("rotor: 2 blades\nat x = 0:\n  load on w[1] = 3\n");
    assert!(e.contains("one blade"), "{e}");
    let e = err("rotor: 2 blades\nat x = 0:\n  w'[1]*w'[2] = 0\n");
    assert!(e.contains("not linear"), "{e}");
    // A right-hand side, and an anisotropic support, are refused when the rotor is built.
    let r = text_rotor(0.0, "rotor: 2 blades\nat x = 0:\n  v' = 0; phi = 0\n  w'[1] - w'[2] = 0.1\n").unwrap_err();
    assert!(
        matches!(&r, RotorError::Row { origin, .. } if origin.line == 4 && origin.col == 3) && r.to_string().contains("homogeneous"),
        "{r}"
    );
    // An anisotropic support has no one system while the rotor turns (its
    // modes are Floquet's); at rest its coefficients are constant, the
    // hub's masses those of x and y with the blades'.
    let anisotropic = "rotor: 4 blades\nhub translation x_h, y_h: mass 8026.6, 3283.6; spring 1.2405e6, 1.2405e6; damper 51078.7, 25539.3\nat x = 0:\n  lag hinge, damper 4067.5\n  w' = 0\n  phi = 0\n";
    let r = text_rotor(250.0, anisotropic).and_then(|r| r.system()).unwrap_err();
    assert!(matches!(&r, RotorError::AnisotropicSupport) && r.to_string().contains("Floquet"), "{r}");
    let rotor = text_rotor(0.0, anisotropic).unwrap();
    assert!(!rotor.periodic());
    let sys = rotor.system().unwrap();
    let x = sys.n() - 2;
    let dm = sys.a[(x, x)] - sys.a[(x + 1, x + 1)];
    assert!((dm - (8026.6 - 3283.6)).abs() <= 1e-9 * sys.a[(x, x)], "{dm}");
    assert!((sys.b[(x, x)] - 51078.7).abs() <= 1e-9 * 51078.7 && (sys.b[(x + 1, x + 1)] - 25539.3).abs() <= 1e-9 * 51078.7);
}

/// A uniform blade of `mass` kg on length `l` m, hinge offset (hub radius)
/// `e`, lag stiffness `ei_lag`, at `rpm`, with `aux` at its root.
pub(super) fn uniform(l: f64, e: f64, mass: f64, ei_lag: f64, rpm: f64, aux: &str) -> Study {
    let toml = format!(
        "length = {l}\nrotor_speed_rpm = {rpm}\nhub_radius = {e}\n[section]\nflap_stiffness = 2e5\nlag_stiffness = {ei_lag}\ntorsion_stiffness = 1e5\nmass = {m}\nchordwise_inertia = 0.1\nflapwise_inertia = 0.01\n[coordinates]\nlag = 5\nflap = 5\ntorsion = 5\nroot_translation = false\n",
        m = mass / l
    );
    let set = ConstraintSet::from_text("hinge.aux", aux).unwrap();
    Study::new(Blade::from_toml_str(&toml).unwrap(), set, &[], Options::default()).unwrap()
}

/// Four of `blade` on a translating hub with the support's mass, damper
/// and spring in x and y.
pub(super) fn on_support(blade: Study, mass: [f64; 2], damper: [f64; 2], spring: [f64; 2]) -> Rotor {
    Rotor {
        blade,
        blades: 4,
        hub: Vec::new(),
        translation: Some(auxblade::rotor::HubTranslation { names: ["x_h".into(), "y_h".into()], mass, damper, spring }),
        conditions: Vec::new(),
        loads: Vec::new(),
        tilts: Vec::new(),
        rotation: None,
        differ: Vec::new(),
    }
}

/// The listed roots of `sol` with their conjugates (artefacts of the damped
/// natural conditions are not listed).
fn listed_roots(sol: &Solution) -> Vec<(f64, f64)> {
    sol.modes
        .iter()
        .filter(|m| m.kind == auxblade::modal::Kind::Blade)
        .flat_map(|m| [(m.eigenvalue[0], m.eigenvalue[1]), (m.eigenvalue[0], -m.eigenvalue[1])])
        .collect()
}

/// The worst distance of Coleman's fixed-frame roots `reference` from the
/// rotor's turning-frame `roots` (each root r as r − iΩ or r + iΩ),
/// relative to max(|r|, Ω).
fn worst_from_coleman(reference: &[(f64, f64)], roots: &[(f64, f64)], om: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for &(re, im) in reference {
        let scale = re.hypot(im).max(om);
        let d =
            roots.iter().map(|&(r, j)| ((r - re).hypot(j - (im - om))).min((r - re).hypot(j - (im + om)))).fold(f64::INFINITY, f64::min);
        worst = worst.max(d / scale);
    }
    worst
}

/// Coleman's multiblade equations of N ≥ 3 rigid lag blades (inertia I,
/// first moment S about the hinge, lag spring K_ζ = e S Ω² at offset e,
/// lag damper c) on an isotropic support (mass M_t with the blades', spring
/// k, damper c_h), in the fixed frame over [ζ_1c, ζ_1s, x, y]. They are
/// written out here from the rotating-frame blade equation
/// I ζ̈ + c ζ̇ + K ζ + S·(ÿ cos ψ − ẍ sin ψ) = 0 and the hub's balance, and
/// their eigenvalues come from the first-order form (nalgebra's Schur
/// decomposition), with no rotor code involved.
#[allow(clippy::too_many_arguments)]
fn coleman(nb: f64, i: f64, s: f64, kz: f64, c: f64, mt: f64, k: f64, ch: f64, om: f64) -> Vec<(f64, f64)> {
    coleman_support(nb, i, s, kz, c, [mt; 2], [k; 2], [ch; 2], om)
}

/// Coleman's equations on a support that may differ in x and y (masses
/// `mt` with the blades', springs `k`, dampers `ch`): for N ≥ 3 still
/// constant in the fixed frame (Coleman and Feingold; Hammond 1974).
#[allow(clippy::too_many_arguments)]
pub(super) fn coleman_support(
    nb: f64,
    i: f64,
    s: f64,
    kz: f64,
    c: f64,
    mt: [f64; 2],
    k: [f64; 2],
    ch: [f64; 2],
    om: f64,
) -> Vec<(f64, f64)> {
    use nalgebra::{DMatrix, Matrix4};
    // M q'' + D q' + K q = 0, q = [ζc, ζs, x, y].
    let m = Matrix4::new(i, 0.0, 0.0, s, 0.0, i, -s, 0.0, 0.0, -nb / 2.0 * s, mt[0], 0.0, nb / 2.0 * s, 0.0, 0.0, mt[1]);
    let d = Matrix4::new(c, 2.0 * om * i, 0.0, 0.0, -2.0 * om * i, c, 0.0, 0.0, 0.0, 0.0, ch[0], 0.0, 0.0, 0.0, 0.0, ch[1]);
    let kk =
        Matrix4::new(kz - i * om * om, c * om, 0.0, 0.0, -c * om, kz - i * om * om, 0.0, 0.0, 0.0, 0.0, k[0], 0.0, 0.0, 0.0, 0.0, k[1]);
    let minv = m.try_inverse().unwrap();
    let (mk, md) = (minv * kk, minv * d);
    // [0 I; −M⁻¹K −M⁻¹D].
    let a = DMatrix::from_fn(8, 8, |r, cc| match (r < 4, cc < 4) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(cc - 4 == r)),
        (false, true) => -mk[(r - 4, cc)],
        (false, false) => -md[(r - 4, cc - 4)],
    });
    a.complex_eigenvalues().iter().map(|z| (z.re, z.im)).collect()
}

/// Issue #32's ground-resonance check: a 4-bladed rotor of rigid lag blades
/// (lag stiffness 1e10 N m², 1e5 times a 1e5 N m² blade's: the first
/// elastic lag mode some 600 times the rigid one) on lag hinges at offset
/// e, with a lag damper, on an isotropic translating support, solved in the
/// turning frame, against Coleman's fixed-frame equations: every Coleman
/// root s has s − iΩ or s + iΩ among the rotor's (the whirl seen from the
/// turning frame), to 1e-4; the collective and differential lag roots are
/// the isolated hinged blade's.
#[test]
fn a_four_bladed_rotor_on_an_isotropic_support_is_colemans() {
    let (l, e, mb) = (5.5 - 0.3048, 0.3048, 94.9);
    let (mh, k, ch, cz) = (8026.6, 1.2405e6, 51078.7, 4067.5);
    // At 8 per series too: there the lag roots are solved to ~1e-7, and a
    // forward difference of R2 at 1e-6 alone took two of them for
    // artefacts of the damped natural conditions.
    // Without the lag damper at 165 and 250 rpm: ground resonance, where
    // Coleman's equations have a root with Re s > 0.
    for (rpm, per_series, cz) in [(100.0, 5, cz), (165.0, 5, cz), (250.0, 5, cz), (250.0, 8, cz), (165.0, 5, 0.0), (250.0, 5, 0.0)] {
        let om = rpm * std::f64::consts::PI / 30.0;
        let blade = uniform(l, e, mb, 1e10, rpm, &format!("at x = 0:\n  lag hinge, damper {cz}\n  w' = 0\n  phi = 0\n"));
        let c = blade.blade.coordinates;
        let blade = blade
            .with_coordinates(auxblade::model::blade::Coordinates { lag: per_series, flap: per_series, torsion: per_series, ..c })
            .unwrap();
        let rotor = on_support(blade, [mh; 2], [ch; 2], [k; 2]);
        let sol = rotor.solve().unwrap();
        let roots = listed_roots(&sol);
        let (i, s) = (mb * l * l / 3.0, mb * l / 2.0);
        let reference = coleman(4.0, i, s, e * s * om * om, cz, mh + 4.0 * mb, k, ch, om);
        let worst = worst_from_coleman(&reference, &roots, om);
        assert!(worst <= 1e-4, "{rpm} rpm, {per_series} per series, c = {cz}: worst {worst:e}\nreference {reference:?}");
        // Each whirling mode of the rigid lag and the hub's range (the
        // elastic lag modes, beyond Coleman's, whirl too) has a Coleman
        // root's fixed-frame frequency (`Rotor::whirl`).
        let mut whirls = 0;
        for m in sol.modes.iter().filter(|m| m.kind == auxblade::modal::Kind::Blade && m.frequency_rad_s < 10.0 * om) {
            let Some(w) = rotor.whirl(m) else { continue };
            whirls += 1;
            let (re, f) = (m.eigenvalue[0], w.frequency_rad_s);
            let d = reference.iter().map(|&(cr, ci)| (cr - re).hypot(ci.abs() - f) / cr.hypot(ci).max(om)).fold(f64::INFINITY, f64::min);
            assert!(d <= 1e-4, "{rpm} rpm, c = {cz}: whirl at {f} rad/s, Re s {re}, is {d:e} from Coleman's roots {reference:?}");
            let zeta = -re / re.hypot(f);
            assert!((w.damping_ratio - zeta).abs() <= 1e-12, "{rpm} rpm");
        }
        assert!(whirls >= 4, "{rpm} rpm: {whirls} modes whirl");
        // Unstable exactly where Coleman's are, and said so.
        let coleman_unstable = reference.iter().any(|r| r.0 > 1e-6);
        let rotor_unstable = sol.modes.iter().any(|m| m.kind == auxblade::modal::Kind::Blade && !m.stable);
        assert_eq!(rotor_unstable, coleman_unstable, "{rpm} rpm, c = {cz}");
        assert_eq!(coleman_unstable, cz == 0.0, "{rpm} rpm, c = {cz}: {reference:?}");
        // Collective and differential lag: the hinged blade alone.
        let isolated = [cz * cz - 4.0 * i * e * s * om * om].map(|disc| {
            let re = -cz / (2.0 * i);
            if disc < 0.0 {
                (re, (-disc).sqrt() / (2.0 * i))
            } else {
                (re + disc.sqrt() / (2.0 * i), 0.0)
            }
        });
        for (re, im) in isolated {
            let hits = roots.iter().filter(|&&(r, j)| (r - re).hypot(j - im) <= 1e-4 * re.hypot(im).max(1e-3 * om)).count();
            assert!(hits >= 2, "{rpm} rpm: the isolated lag root {re} {im} appears {hits} times\n{roots:?}");
        }
    }
}

/// A hub coordinate with inertia takes no natural condition (its balance
/// holds I·ḧ, which Eq. 2 cannot): refused at the condition's line. A hub
/// coordinate that nothing names is refused at its declaration.
#[test]
fn a_heavy_hub_natural_condition_and_an_unused_hub_coordinate_are_refused() {
    let text = "rotor: 3 blades
hub coordinate cone: inertia 3000, spring 2e4
at x = 0:
  v' = 0; phi = 0
  w' - cone = 0
  M_eta[1] + M_eta[2] + M_eta[3] + 2e4*cone = 0
";
    let r = text_rotor(286.0, text).and_then(|r| r.system()).unwrap_err();
    assert!(matches!(&r, RotorError::NaturalWithInertia { condition: 3, name } if name == "cone"), "{r}");
    let origin = study(286.0, text).set.rotor.as_ref().unwrap().condition_origin(3).unwrap().clone();
    assert_eq!((origin.line, origin.col), (6, 3));
    // Without it the rotor solves.
    let without = text.replace("  M_eta[1] + M_eta[2] + M_eta[3] + 2e4*cone = 0\n", "");
    text_rotor(286.0, &without).unwrap().solve().unwrap();
    let unused = "rotor: 2 blades\nhub coordinate foo\nat x = 0:\n  v' = 0; w' = 0; phi = 0\n";
    let r = text_rotor(0.0, unused).and_then(|r| r.system()).unwrap_err();
    assert!(matches!(&r, RotorError::UnusedHub { name } if name == "foo"), "{r}");
}

/// Each blade's damped root lag hinge adds one artefact pair (its
/// natural condition's, docs/verification.md), and no more: on the
/// ground-resonance rotor of stiff blades, at rotor speeds where the
/// blades' equal roots cluster, the four pairs are artefacts and every
/// rigid lag root is listed (the collective and differential ones the
/// hinged blade's).
#[test]
fn each_blade_of_a_rotor_adds_one_artefact_pair_and_no_more() {
    let (l, e, mb) = (5.5 - 0.3048, 0.3048, 94.9);
    for rpm in [100.0, 165.0, 250.0] {
        let blade = uniform(l, e, mb, 1e8, rpm, "at x = 0:\n  lag hinge, damper 4067.5\n  w' = 0\n  phi = 0\n");
        let rotor = on_support(blade, [8026.6; 2], [51078.7; 2], [1.2405e6; 2]);
        let sol = rotor.solve().unwrap();
        let artefacts = sol.modes.iter().filter(|m| m.kind == auxblade::modal::Kind::Artefact).count();
        assert_eq!(artefacts, 4, "{rpm} rpm");
        let lag_below = sol
            .modes
            .iter()
            .filter(|m| m.kind == auxblade::modal::Kind::Blade && m.dominant.family == Family::Lag && m.frequency_rad_s < 20.0)
            .count();
        assert!(lag_below >= 4, "{rpm} rpm: {lag_below} rigid lag modes listed");
    }
}

/// `blade K: NAME = VALUE` (issue #32's dissimilar blades): the text's
/// rotor equals the one built with `Rotor::differ`, root for root; the
/// value may use parameters, and `--set` moves every blade's but blade K's
/// own; what cannot be is located.
#[test]
fn a_blades_own_value_in_text_is_a_dissimilar_blade() {
    use auxblade::rotor::Differ;
    let support = "hub translation x_h, y_h: mass 8026.6, 8026.6; spring 1.2405e6, 1.2405e6; damper 51078.7, 51078.7\n";
    let root = "at x = 0:\n  lag hinge, damper c_lag\n  w' = 0\n  phi = 0\n";
    let text = format!("param c_lag = 4067.5\nrotor: 4 blades\n{support}blade 3: c_lag = 0.25*c_lag\n{root}");
    let l = 5.5 - 0.3048;
    let from_text = Rotor::from_study(uniform(l, 0.3048, 94.9, 1e10, 250.0, &text)).unwrap();
    assert_eq!(from_text.differ, vec![Differ { blade: 2, values: vec![("c_lag".into(), 0.25 * 4067.5)] }]);
    let mut built =
        Rotor::from_study(uniform(l, 0.3048, 94.9, 1e10, 250.0, &format!("param c_lag = 4067.5\nrotor: 4 blades\n{support}{root}")))
            .unwrap();
    let intact = built.solve().unwrap();
    built.differ = vec![Differ { blade: 2, values: vec![("c_lag".into(), 0.25 * 4067.5)] }];
    let roots = |s: &Solution| s.modes.iter().map(|m| (m.eigenvalue[0], m.eigenvalue[1])).collect::<Vec<_>>();
    let (a, b) = (from_text.solve().unwrap(), built.solve().unwrap());
    assert_eq!(roots(&a), roots(&b));
    assert_ne!(roots(&a), roots(&intact));
    // Blade 3's multipliers carry its own rows' names.
    let names = from_text.multiplier_names();
    assert_eq!(names.len(), from_text.system().unwrap().n_lambda());
    assert!(names.iter().any(|n| n.ends_with("[3]")), "{names:?}");
    // Rebinding keeps blade 3's value tied to its expression.
    let moved = from_text.bound(&[("c_lag".into(), 1000.0)], None).unwrap();
    assert_eq!(moved.differ[0].values, vec![("c_lag".into(), 250.0)]);
    let err = |text: &str| match ConstraintSet::from_text("r.aux", text) {
        Ok(_) => panic!("accepted: {text}"),
        Err(d) => {
            d.0.iter()
                .map(|d| format!("{}..{} {}{}", d.span.start, d.span.end, d.message, d.help.clone().unwrap_or_default()))
                .collect::<Vec<_>>()
                .join("; ")
        }
    };
    let e = err("param c = 1\nrotor: 2 blades\nblade 3: c = 0\n");
    assert!(e.starts_with("34..35") && e.contains("blades are 1 to 2"), "{e}");
    let e = err("param c_lag = 1\nrotor: 2 blades\nblade 1: c_lagg = 0\n");
    assert!(e.contains("not a declared parameter") && e.contains("did you mean `c_lag`"), "{e}");
    let e = err("param c = 1\nblade 1: c = 0\n");
    assert!(e.contains("needs a rotor"), "{e}");
    let e = err("param c = 1\nrotor: 2 blades\nblade 1: c = 0, c = 2\n");
    assert!(e.contains("given twice"), "{e}");
    let e = err("param c = 1\nrotor: 2 blades\nat x = 0:\n  w' = 0\nblade 1: c = 0\n");
    assert!(e.contains("after a block"), "{e}");
}

/// The roots ω² of det(K − ω² M) = 0 for 2 × 2 symmetric M and diagonal K.
fn two_dof(m: [[f64; 2]; 2], k: [f64; 2]) -> [f64; 2] {
    let a = m[0][0] * m[1][1] - m[0][1] * m[0][1];
    let b = -(k[0] * m[1][1] + k[1] * m[0][0]);
    let c = k[0] * k[1];
    let d = (b * b - 4.0 * a * c).sqrt();
    [(-b - d) / (2.0 * a), (-b + d) / (2.0 * a)]
}

/// Shaft torsion (`hub rotation psi_s: inertia I_h, spring k_s`), three
/// rigid lag blades on sprung lag hinges at e. In the hub's frame the
/// collective lag ζ and the hub's rotation φ are two degrees of freedom,
/// written out here from the energies
///
/// T = ½ I_h φ̇² + N·½ ∫ m ((e + x) φ̇ + x ζ̇)² dx,  V = ½ k_s φ² + N·½ (k_ζ + e S Ω²) ζ²
///
/// (S, I the blade's first and second moments about its hinge): M = [I_h +
/// N J, N P; N P, N I] with P = I + e S and J = I + 2 e S + e² m_b. The
/// rotor's two collective lag roots are these, on the uniform blade and on it
/// with a tip body beyond its tip (its mass, the distance of its centre
/// and its lag inertia in the moments), both stiff enough in lag (EI_lag
/// 1e12) to be rigid to 1e-6; its
/// cyclic lag roots are the single hinged blade's, each twice, which the
/// hub's rotation does not reach.
#[test]
fn shaft_torsion_is_the_collective_lag_on_the_turning_hub() {
    let (e, rpm, ih, ks, kz) = (0.3048, 250.0, 60.0, 4e6, 3e5);
    let om = rpm * std::f64::consts::PI / 30.0;
    let root = format!("at x = 0:\n  lag hinge, spring {kz:e}\n  w' = 0\n  phi = 0\n");
    let text = format!("rotor: 3 blades\nhub rotation psi_s: inertia {ih:e}, spring {ks:e}\n{root}");
    let l = 5.5 - e;
    // The uniform blade with a tip body beyond its tip (mass M, centre d
    // beyond it, inertia J_l about the flap axis): its moments about the
    // hinge are m l + M, m l²/2 + M (l + d) and m l³/3 + M (l + d)² + J_l.
    let (tm, d, jl) = (8.0, 0.2, 3.0);
    let with_tip = |aux: &str| {
        let base = uniform(l, e, 94.9, 1e12, rpm, "at x = 0:\n  phi = 0\n").blade;
        let mut b = base.clone();
        b.tip_mass.mass = tm;
        b.tip_mass.cm_axial = d;
        b.tip_mass.lag_inertia = jl;
        Study::new(b, ConstraintSet::from_text("t.aux", aux).unwrap(), &[], Options::default()).unwrap()
    };
    let m = 94.9 / l;
    let uniform_moments = (94.9, m * l * l / 2.0, m * l * l * l / 3.0);
    let tip_moments = (94.9 + tm, m * l * l / 2.0 + tm * (l + d), m * l * l * l / 3.0 + tm * (l + d) * (l + d) + jl);
    for (label, study, blade, (mb, s, i), tol) in [
        ("uniform", uniform(l, e, 94.9, 1e12, rpm, &text), uniform(l, e, 94.9, 1e12, rpm, &root), uniform_moments, 1e-6),
        ("with a tip body", with_tip(&text), with_tip(&root), tip_moments, 1e-6),
    ] {
        let rotor = Rotor::from_study(study).unwrap();
        assert_eq!(rotor.rotation, Some(0));
        let sol = rotor.solve().unwrap();
        let (p, j) = (i + e * s, i + 2.0 * e * s + e * e * mb);
        let w2 = two_dof([[ih + 3.0 * j, 3.0 * p], [3.0 * p, 3.0 * i]], [ks, 3.0 * (kz + e * s * om * om)]);
        let f = frequencies(&sol);
        for w in w2.map(f64::sqrt) {
            let near = f.iter().map(|g| (g - w).abs() / w).fold(f64::INFINITY, f64::min);
            assert!(near <= tol, "{label}: collective root {w} rad/s: nearest {near:e} off\n{f:?}");
        }
        // The hinged blade alone: its lag root is the rotor's twice (cyclic),
        // and not the collective one (the hub's rotation moves it).
        let single = blade.solve().unwrap();
        let lag = single.modes.iter().find(|m| m.dominant.family == Family::Lag).unwrap();
        let fl = lag.eigenvalue[1];
        // (To 1e-6: the uniform blade's EI_lag of 1e12, stiff enough for
        // the rigid closed form, rounds its roots there.)
        let twice = f.iter().filter(|g| (*g - fl).abs() <= 1e-6 * fl).count();
        assert_eq!(twice, 2, "{label}: the cyclic lag roots at {fl}: {f:?}");
        assert!(w2.iter().all(|w| (w.sqrt() - fl).abs() > 1e-3 * fl), "{label}: the collective root moved");
    }
    // Declared twice is refused.
    let e2 = ConstraintSet::from_text("r.aux", "rotor: 2 blades\nhub rotation a\nhub rotation b\nat x = 0:\n  phi = 0\n").err().unwrap();
    assert!(format!("{e2:?}").contains("declared twice"), "{e2:?}");
}

/// The hub translations' coupling of a blade whose tip body sits beyond
/// the tip (8 kg, its centre 0.2 m out, 3 kg m² about the flap axis): it
/// moves in lag by v(L) + d v′(L), so Coleman's equations hold with the
/// blade's moments about the hinge that include it, S = m l²/2 + M (l + d)
/// and I = m l³/3 + M (l + d)² + J_l, and the hub's mass with the body's.
/// Four rigid lag blades on Hammond's isotropic x support at 250 rpm, with
/// and without the lag damper: every Coleman root is one of the rotor's,
/// seen from the turning frame, to 1e-4. Leaving d out of the coupling
/// (as it once was) misses the check.
#[test]
fn a_tip_body_beyond_the_tip_moves_with_the_hub_as_colemans_equations_say() {
    let (l, e, mb) = (5.5 - 0.3048, 0.3048, 94.9);
    let (mh, k, ch) = (8026.6, 1.2405e6, 51078.7);
    let (tm, d, jl) = (8.0, 0.2, 3.0);
    for (rpm, cz) in [(250.0, 4067.5), (250.0, 0.0)] {
        let om = rpm * std::f64::consts::PI / 30.0;
        let base = uniform(l, e, mb, 1e12, rpm, "at x = 0:\n  phi = 0\n");
        let mut b = base.blade.clone();
        b.tip_mass.mass = tm;
        b.tip_mass.cm_axial = d;
        b.tip_mass.lag_inertia = jl;
        let aux = format!("at x = 0:\n  lag hinge, damper {cz}\n  w' = 0\n  phi = 0\n");
        let blade = Study::new(b, ConstraintSet::from_text("t.aux", &aux).unwrap(), &[], Options::default()).unwrap();
        let sol = on_support(blade, [mh; 2], [ch; 2], [k; 2]).solve().unwrap();
        let roots = listed_roots(&sol);
        let m = mb / l;
        let s = m * l * l / 2.0 + tm * (l + d);
        let i = m * l * l * l / 3.0 + tm * (l + d) * (l + d) + jl;
        let reference = coleman(4.0, i, s, e * s * om * om, cz, mh + 4.0 * (mb + tm), k, ch, om);
        let worst = worst_from_coleman(&reference, &roots, om);
        assert!(worst <= 1e-4, "{rpm} rpm, c = {cz}: worst {worst:e}\nreference {reference:?}");
    }
}

/// The isotropic rotor is solved in multiblade coordinates (docs/rotor.md,
/// "Multiblade coordinates"), each mode mapped back to the blades'. On
/// Hammond's four blades at 3, 5 and 7 blades' worth of a support, 250
/// rpm: every root is one of the rotating-frame pencil's (QZ of the
/// unreduced Eq. 28, `Method::Pencil`, another algorithm on the
/// untransformed system) to 1e-9; every mapped-back eigenpair satisfies
/// the rotating-frame equations (its residual there, `modal::residual`,
/// below 1e-12); and each mode of a family the hub does not reach (flap,
/// torsion, lag collective and differential), although N blades share its
/// root, is one pure harmonic: its pattern holds all its energy.
#[test]
fn the_multiblade_solve_is_the_rotating_frames_with_pure_harmonics() {
    let (l, e, mb) = (5.5 - 0.3048, 0.3048, 94.9);
    for blades in [3, 4, 5] {
        let blade = uniform(l, e, mb, 1e8, 250.0, "at x = 0:\n  lag hinge, damper 4067.5\n  w' = 0\n  phi = 0\n");
        let rotor = Rotor { blades, ..on_support(blade, [8026.6; 2], [51078.7; 2], [1.2405e6; 2]) };
        let sol = rotor.solve().unwrap();
        let sys = rotor.system().unwrap();
        let opts = Options { method: auxblade::modal::Method::Pencil, ..Options::default() };
        let pencil: Vec<faer::c64> = auxblade::modal::solve(&sys, &rotor.dofs().unwrap(), &opts)
            .unwrap()
            .modes
            .iter()
            .map(|m| faer::c64::new(m.eigenvalue[0], m.eigenvalue[1]))
            .collect();
        for m in &sol.modes {
            let s = faer::c64::new(m.eigenvalue[0], m.eigenvalue[1]);
            let r = auxblade::modal::residual(&sys, s, &m.q, &m.lambda);
            assert!(r <= 1e-12, "{blades} blades: root {s}: rotating-frame residual {r:e}");
            let d = pencil.iter().map(|p| (*p - s).norm()).fold(f64::INFINITY, f64::min);
            assert!(d <= 1e-9 * s.norm().max(1.0), "{blades} blades: root {s} is {d:e} from the pencil's");
            let hub = m.fractions.hub();
            let p = rotor.pattern(m).expect("a rotor mode has a pattern");
            if m.kind == auxblade::modal::Kind::Blade && hub == 0.0 {
                assert!(p.share >= 1.0 - 1e-9, "{blades} blades: root {s}: {} {:.6}", p.pattern.name(), p.share);
            }
        }
    }
}

/// `modal::pencil_eigenvalues` (QZ of the full pencil, no vectors returned)
/// gives every finite root: those of the damped reduction (`modal::solve`,
/// another algorithm), each with its conjugate, to 1e-9, and as many, on
/// a blade with a lag damper (26 roots) and on four of it on Hammond's
/// isotropic support (108). faer's eigenvalue-only QZ returned 3 and 1 of
/// them.
#[test]
fn the_pencils_eigenvalues_are_every_finite_root() {
    let (l, e, mb) = (5.5 - 0.3048, 0.3048, 94.9);
    let blade = uniform(l, e, mb, 1e8, 250.0, "at x = 0:\n  lag hinge, damper 4067.5\n  w' = 0\n  phi = 0\n");
    let rotor = Rotor { blades: 4, ..on_support(blade.clone(), [8026.6; 2], [51078.7; 2], [1.2405e6; 2]) };
    for (label, sys, sol) in
        [("blade", blade.system.clone(), blade.solve().unwrap()), ("rotor", rotor.system().unwrap(), rotor.solve().unwrap())]
    {
        let got = auxblade::modal::pencil_eigenvalues(&sys).unwrap();
        assert_eq!(got.len(), sol.n_finite, "{label}");
        for m in &sol.modes {
            for im in [m.eigenvalue[1], -m.eigenvalue[1]] {
                let s = faer::c64::new(m.eigenvalue[0], im);
                let d = got.iter().map(|p| (*p - s).norm()).fold(f64::INFINITY, f64::min);
                assert!(d <= 1e-9 * s.norm().max(1.0), "{label}: root {s} is {d:e} from the pencil's");
            }
        }
    }
}
