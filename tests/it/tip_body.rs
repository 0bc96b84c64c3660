//! The tip body of a blade file (BModes' tip-mass block): a mass with
//! chordwise, flapwise and axial offsets and its own pitch, flap and lag
//! inertias, and the tension-centre offset. References:
//!
//! * the exact clamped–free beam and shaft with the body at the tip (a
//!   transcendental frequency equation solved here by bisection, sharing
//!   nothing with the model);
//! * the in-project FE model (`auxblade_reference::fe`), which has the tip slopes and
//!   twist as nodal DOFs and so carries a tip moment without tip functions;
//! * the FE model of a blade whose body is part of the span: a near-rigid
//!   heavy last segment with a distributed cg offset (the terms checked
//!   against pyBmodes in `twist.rs` / `real_blades.rs`).

use crate::common::*;
use auxblade::modal::Kind;
use auxblade::model::blade::{Coordinates, SectionProps, Sections, Station, TipMass};
use auxblade::Blade;
use auxblade_reference::fe::{fe_modes, FeRoot};

fn cantilever() -> auxblade::ConstraintSet {
    text("examples/constraints/cantilever.aux")
}

/// Frequencies (rad/s) of the first `count` oscillatory blade modes.
fn freqs(blade: &Blade, count: usize) -> Vec<f64> {
    model_freqs(&model(blade), count)
}

fn model_freqs(m: &auxblade::model::StructuralModel, count: usize) -> Vec<f64> {
    let sol = solve(m, &cantilever(), &[]);
    sol.modes.iter().filter(|m| m.kind == Kind::Blade && m.eigenvalue[1] > 0.0).take(count).map(|m| m.frequency_rad_s).collect()
}

fn fe_freqs(blade: &Blade, elements: usize, count: usize) -> Vec<f64> {
    fe_modes(blade, &FeRoot::clamped(), elements).unwrap().modes.iter().take(count).map(|m| m.omega).collect()
}

/// L = 1, m = 1, EI_flap = 1, EI_lag = 3, GJ = 1, I_p = 1.1e-3 (the unit
/// blade of point_mass.rs) with a tip body.
fn unit_blade(rpm: f64, per_series: usize, tip: TipMass) -> Blade {
    let mut b = crate::point_mass::unit_blade(0.0, per_series).with_rpm(rpm);
    b.tip_mass = tip;
    b
}

fn body() -> TipMass {
    TipMass {
        mass: 0.5,
        cm_offset: 0.05,
        cm_flap_offset: 0.0,
        cm_axial: 0.1,
        pitch_inertia: 5e-4,
        flap_inertia: 0.02,
        lag_inertia: 0.03,
        products: [0.0; 3],
        inertia_only: false,
    }
}

/// The exact frequencies of the non-rotating unit blade with the body at
/// the tip (no flapwise offset, so lag decouples from flap and torsion).
/// Span: w = A(ch − c) + B(sh − s) with β⁴ = ω² m/EI, φ = C sin kx with
/// k² = ω² I_p/GJ; at the tip, with c_t = w + d w' + e φ the body's flap
/// displacement, the natural conditions
///
/// ```text
/// −EI w″ + ω² (M d c_t + J_f w′) = 0,   EI w‴ + ω² M c_t = 0,
/// −GJ φ′ + ω² (M e c_t + J_p φ) = 0
/// ```
///
/// and for lag (c_v = v + d v′, the slope also moving the body axially by
/// −e v′): `−EI_l v″ + ω² (M d c_v + (M e² + J_l) v′) = 0`, `EI_l v‴ + ω² M c_v = 0`.
fn exact(t: &TipMass, count: usize) -> Vec<f64> {
    let (m_t, e, d) = (t.mass, t.cm_offset, t.cm_axial);
    let (ei_f, ei_l, gj, ip): (f64, f64, f64, f64) = (1.0, 3.0, 1.0, 1.1e-3);
    // w, w', w'', w''' per unit A and B at x = 1.
    let beam = |beta: f64| {
        let (ch, sh, c, s) = (beta.cosh(), beta.sinh(), beta.cos(), beta.sin());
        [
            [ch - c, sh - s],
            [beta * (sh + s), beta * (ch - c)],
            [beta * beta * (ch + c), beta * beta * (sh + s)],
            [beta.powi(3) * (sh - s), beta.powi(3) * (ch + c)],
        ]
    };
    let flap_torsion = |om: f64| -> f64 {
        let b = beam((om * om / ei_f).powf(0.25));
        let k = om * (ip / gj).sqrt();
        let (phi, dphi) = (k.sin(), k * k.cos());
        // Columns A, B, C; c_t per column.
        let ct = [b[0][0] + d * b[1][0], b[0][1] + d * b[1][1], e * phi];
        let w1 = [b[1][0], b[1][1], 0.0];
        let w2 = [b[2][0], b[2][1], 0.0];
        let w3 = [b[3][0], b[3][1], 0.0];
        let o2 = om * om;
        let r: [[f64; 3]; 3] = std::array::from_fn(|j| {
            [
                -ei_f * w2[j] + o2 * (m_t * d * ct[j] + t.flap_inertia * w1[j]),
                ei_f * w3[j] + o2 * m_t * ct[j],
                if j == 2 { -gj * dphi + o2 * (m_t * e * ct[j] + t.pitch_inertia * phi) } else { o2 * m_t * e * ct[j] },
            ]
        });
        // det of the 3×3 (rows r[j] are columns j).
        let m = |i: usize, j: usize| r[j][i];
        m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
            + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0))
    };
    let lag = |om: f64| -> f64 {
        let b = beam((om * om / ei_l).powf(0.25));
        let o2 = om * om;
        let col = |j: usize| {
            let cv = b[0][j] + d * b[1][j];
            [-ei_l * b[2][j] + o2 * (m_t * d * cv + (m_t * e * e + t.lag_inertia) * b[1][j]), ei_l * b[3][j] + o2 * m_t * cv]
        };
        let (a, bb) = (col(0), col(1));
        a[0] * bb[1] - a[1] * bb[0]
    };
    let mut roots = Vec::new();
    for f in [&flap_torsion as &dyn Fn(f64) -> f64, &lag] {
        let mut lo = 0.05;
        while lo < 400.0 {
            let hi = lo * 1.002;
            if f(lo).signum() != f(hi).signum() {
                roots.push(bisect(f, lo, hi));
            }
            lo = hi;
        }
    }
    roots.sort_by(f64::total_cmp);
    roots.truncate(count);
    roots
}

#[test]
fn the_tip_body_matches_the_exact_clamped_free_beam_and_shaft() {
    let want = exact(&body(), 8);
    eprintln!("exact {want:?}");
    for (n, tol) in [(12, 5e-8), (30, 1e-10)] {
        let got = freqs(&unit_blade(0.0, n, body()), 8);
        eprintln!("{n} per series: {got:?}");
        assert_rel(&format!("{n} per series"), &got, &want, tol);
    }
    // The FE model, with the slopes and twist as tip DOFs.
    assert_rel("FE 200", &fe_freqs(&unit_blade(0.0, 5, body()), 200, 8), &want, 1e-7);
}

#[test]
fn without_tip_functions_the_same_body_converges_only_as_one_over_n() {
    // The measurement behind the tip functions: the same tip disk written
    // as `mass j on phi` in the conditions (no tip functions) against the
    // blade file's `pitch_inertia` (tip functions), on the exact
    // β tan β = I_p L / J of a clamped bar with a tip disk.
    let ip: f64 = 1.1e-3;
    let exact2 = bisect(|b| b * b.sin() - b.cos(), std::f64::consts::PI + 1e-12, 1.5 * std::f64::consts::PI) / ip.sqrt();
    let second_torsion = |blade: &Blade, set: &auxblade::ConstraintSet, params: &[(&str, f64)]| {
        let sol = solve(&model(blade), set, params);
        let w = sol.modes.iter().filter(|m| m.dominant == auxblade::modal::Family::Torsion).nth(1).unwrap().frequency_rad_s;
        (w - exact2).abs() / exact2
    };
    let set =
        auxblade::ConstraintSet::from_text("disk.aux", "param j = 1\nat x = 0:\n  v' = 0; w' = 0; phi = 0\nat x = L:\n  mass j on phi\n")
            .unwrap();
    let by_aux = second_torsion(&unit_blade(0.0, 30, TipMass::default()), &set, &[("j", ip)]);
    let disk = TipMass { pitch_inertia: ip, ..TipMass::default() };
    let by_file = second_torsion(&unit_blade(0.0, 30, disk), &cantilever(), &[]);
    eprintln!("tip disk J = I_p L, second torsion mode at 30 per series: {by_aux:.1e} (conditions), {by_file:.1e} (blade file)");
    assert!(by_aux > 3e-3, "{by_aux}");
    assert!(by_file < 1e-8, "{by_file}");
}

/// A tapered, twisted blade with cg and tension-centre offsets and a tip
/// body with every offset and inertia.
fn real_ish(rpm: f64, per_series: usize, tc: f64, tip: TipMass) -> Blade {
    let mut b = crate::twist::twisted_blade(rpm, per_series, 1.0);
    if let Sections::Tabulated(st) = &mut b.sections {
        for s in st.iter_mut() {
            s.props.tension_centre_offset = tc * (0.06 - 0.03 * s.x / 10.0);
            s.props.shear_centre_offset = tc * 0.01;
        }
    }
    b.tip_mass = tip;
    b
}

fn heavy_body() -> TipMass {
    TipMass {
        mass: 8.0,
        cm_offset: 0.15,
        cm_flap_offset: -0.04,
        cm_axial: 0.3,
        pitch_inertia: 0.4,
        flap_inertia: 1.5,
        lag_inertia: 2.0,
        products: [0.0; 3],
        inertia_only: false,
    }
}

#[test]
fn a_rotating_twisted_blade_with_a_tip_body_and_tension_centre_offset_matches_fe() {
    for (rpm, tc, tip) in
        [(0.0, 0.0, heavy_body()), (300.0, 0.0, heavy_body()), (300.0, 1.0, TipMass::default()), (300.0, 1.0, heavy_body())]
    {
        let got = freqs(&real_ish(rpm, 60, tc, tip), 8);
        let want = fe_freqs(&real_ish(rpm, 5, tc, tip), 240, 8);
        eprintln!("rpm {rpm} tc {tc} body {}:\n  model {got:?}\n  fe    {want:?}", tip.mass);
        assert_rel(&format!("rpm {rpm}, tc {tc}, body {}", tip.mass), &got, &want, 5e-6);
    }
    // Each part moves the frequencies by far more than the tolerance.
    let moved = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| ((p - q) / q).abs()).fold(0.0, f64::max);
    let base = fe_freqs(&real_ish(300.0, 5, 0.0, TipMass::default()), 120, 8);
    let with_tc = fe_freqs(&real_ish(300.0, 5, 1.0, TipMass::default()), 120, 8);
    let point = fe_freqs(&real_ish(300.0, 5, 0.0, TipMass { mass: 8.0, ..TipMass::default() }), 120, 8);
    let with_body = fe_freqs(&real_ish(300.0, 5, 0.0, heavy_body()), 120, 8);
    eprintln!(
        "the tension-centre offset moves by {:.1e}, the body's offsets and inertias by {:.1e}",
        moved(&base, &with_tc),
        moved(&point, &with_body)
    );
    assert!(moved(&base, &with_tc) > 1e-4 && moved(&point, &with_body) > 1e-2);
}

#[test]
fn the_tension_centre_offset_with_a_precone_matches_fe() {
    // The coupling needs only the tension, which the precone cones: allowed
    // with a precone (a cg offset is not), and checked here.
    for beta in [0.0f64, 6.0] {
        let mk = |n: usize| {
            let mut b = crate::twist::twisted_blade(300.0, n, 0.0);
            if let Sections::Tabulated(st) = &mut b.sections {
                for s in st.iter_mut() {
                    s.props.tension_centre_offset = 0.06 - 0.003 * s.x;
                }
            }
            b.precone = beta.to_radians();
            b
        };
        let got = freqs(&mk(60), 8);
        let want = fe_freqs(&mk(5), 240, 8);
        eprintln!("precone {beta}: model {got:?}\n  fe {want:?}");
        assert_rel(&format!("precone {beta} deg"), &got, &want, 5e-6);
    }
}

/// The unit blade flexible over `[0, 1 − eps]`, with a near-rigid last
/// `eps` of density `mass / eps` whose centre is `offset` along the chord at
/// the twist `theta`: the body as part of the span, in the distributed
/// terms.
fn smeared(rpm: f64, mass: f64, offset: f64, theta: f64, eps: f64) -> Blade {
    // Isotropic bending and I_c = I_f, so the blade itself is indifferent to
    // the twist that points the segment's offset along w.
    let base = SectionProps {
        flap_stiffness: 1.0,
        lag_stiffness: 1.0,
        torsion_stiffness: 1.0,
        mass: 1.0,
        chordwise_inertia: 5e-4,
        flapwise_inertia: 5e-4,
        structural_twist: theta,
        inertial_twist: theta,
        ..SectionProps::default()
    };
    let segment = SectionProps {
        flap_stiffness: 1e3,
        lag_stiffness: 1e3,
        torsion_stiffness: 1e3,
        mass: mass / eps,
        cg_offset: offset,
        chordwise_inertia: mass / eps * offset * offset + 5e-4,
        flapwise_inertia: 5e-4,
        ..base
    };
    let (a, b) = (1.0 - eps, 1.0 - eps + 1e-7);
    let st = [(0.0, base), (a, base), (b, segment), (1.0, segment)];
    Blade {
        length: 1.0,
        rotor_speed_rpm: rpm,
        hub_radius: 0.1,
        sections: Sections::Tabulated(st.iter().map(|&(x, props)| Station { x, props }).collect()),
        coordinates: Coordinates::uniform(5),
        tip_mass: TipMass::default(),
        precone: 0.0,
        structural_damping: Default::default(),
        kind: Default::default(),
        bmodes_linear: false,
        inertia_per_mass: false,
    }
}

#[test]
fn the_body_is_a_rigid_heavy_offset_tip_segment() {
    // The centrifugal cross terms of the body (2 M R_t (e_v w′ − e_w v′) φ,
    // M e_v² φ², −M (v + d v′ − e_w φ)², the pull at R_t) against the
    // distributed cg terms (checked against pyBmodes in twist.rs) of the
    // same mass as a rigid last eps of the span, solved by FE: the body, at
    // d = eps/2 beyond the flexible span with inertias M eps²/12, is that
    // segment exactly, but for two terms the Euler–Bernoulli section leaves
    // out and the body keeps: the kinetic energy of the cg's axial motion,
    // ½ M (e_v v̇′ + e_w ẇ′)², and the centrifugal −½ Ω² M e_w² w′² of a
    // flapwise offset (the chordwise e_v² v′² terms cancel), and the
    // propeller term −½ Ω² J_p w′² of the section's own pitch inertia. They
    // are taken out of the body for this comparison.
    let (mass, offset, eps) = (0.4, 0.08, 0.1);
    for (theta, along_w) in [(0.0, false), (std::f64::consts::FRAC_PI_2, true)] {
        let blade = smeared(60.0, mass, offset, theta, eps);
        let mut lumped = blade.clone();
        lumped.length = 1.0 - eps;
        lumped.sections = match &blade.sections {
            Sections::Tabulated(st) => Sections::Uniform(st[0].props),
            s => s.clone(),
        };
        let j = mass * eps * eps / 12.0;
        let (ev, ew) = if along_w { (0.0, offset) } else { (offset, 0.0) };
        // The segment's own section inertia, 1e-3 per length, is the body's
        // pitch inertia.
        let jp = 1e-3 * eps;
        lumped.tip_mass = TipMass {
            mass,
            cm_offset: ev,
            cm_flap_offset: ew,
            cm_axial: eps / 2.0,
            pitch_inertia: jp,
            flap_inertia: j,
            lag_inertia: j,
            products: [0.0; 3],
            inertia_only: false,
        };
        lumped.coordinates = Coordinates::uniform(40);
        let mut m = model(&lumped);
        let n = m.n();
        let (mut rv, mut rw) = (vec![0.0; n], vec![0.0; n]);
        let l = lumped.length;
        m.field_row(auxblade::model::basis::Field::V, 1, l, &mut rv).unwrap();
        m.field_row(auxblade::model::basis::Field::W, 1, l, &mut rw).unwrap();
        for i in 0..n {
            for k in 0..n {
                m.a[(i, k)] -= mass * (ev * rv[i] + ew * rw[i]) * (ev * rv[k] + ew * rw[k]);
                m.c2[(i, k)] += (mass * ew * ew + jp) * rw[i] * rw[k];
            }
        }
        // 100 elements: with 200 the segment's stiffest modes pass the
        // FE's shift-invert resolution.
        let want = fe_freqs(&blade, 100, 8);
        let got = model_freqs(&m, 8);
        eprintln!("offset along {}: body {got:?}\n  segment {want:?}", if along_w { "w" } else { "v" });
        assert_rel(if along_w { "offset along w" } else { "offset along v" }, &got, &want, 5e-5);
    }
}

#[test]
fn convert_writes_the_tip_body_and_the_offsets_and_reads_them_back() {
    let blade = real_ish(300.0, 12, 1.0, heavy_body());
    let text = auxblade::model::io::to_toml(&blade, "a test");
    let back = Blade::from_toml_str(&text).unwrap();
    assert_eq!(back.tip_mass, blade.tip_mass, "{text}");
    let (Sections::Tabulated(a), Sections::Tabulated(b)) = (&blade.sections, &back.sections) else { panic!() };
    for (x, y) in a.iter().zip(b) {
        assert_eq!(
            (x.props.tension_centre_offset, x.props.shear_centre_offset),
            (y.props.tension_centre_offset, y.props.shear_centre_offset)
        );
    }
    assert!(text.contains("cm_flap_offset = -0.04") && text.contains("lag_inertia = 2"), "{text}");
}
