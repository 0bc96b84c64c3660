//! WindIO yaml and BeamDyn files: 6×6 sections reduced to the model's beam
//! (`model::io::section6`), on the IEA-15-240-RWT blade as both formats
//! publish it (tests/data/iea15_windio/), and on uniform beams written as
//! BeamDyn files whose exact cantilever frequencies are known.

use crate::common::*;
use auxblade::model::blade::{BladeErrorKind, Coordinates, SectionProps, Sections};
use auxblade::model::io::{detect, read_blade, to_toml, BladeFormat, BladeInput, ReadNote, ReadOptions};
use std::path::{Path, PathBuf};

const YAML: &str = "tests/data/iea15_windio/IEA-15-240-RWT.yaml";
const BEAMDYN: &str = "tests/data/iea15_windio/IEA-15-240-RWT_BeamDyn.dat";
/// The same turbine in windIO 2's named-entry form, as windIO's own
/// converter wrote it from the windIO 1 file (tests/data/README.md).
const YAML2: &str = "tests/data/iea15_windio/IEA-15-240-RWT_windIO2.yaml";

fn ignoring(keys: &[&str]) -> ReadOptions {
    ReadOptions { ignore: keys.iter().map(|k| k.to_string()).collect(), ..Default::default() }
}

/// The first `n` oscillatory modes (Hz) of `input` under its root
/// conditions, with `k` coordinates per series (and the axial series).
fn hz(input: &BladeInput, k: usize, n: usize) -> Vec<f64> {
    let blade = input.blade.with_coordinates(Coordinates { lag: k, flap: k, torsion: k, ..input.blade.coordinates });
    let set = auxblade::ConstraintSet::from_text("root.aux", input.root_conditions.as_deref().unwrap()).unwrap();
    let sol = solve(&model(&blade), &set, &[]);
    sol.modes.iter().filter(|m| m.eigenvalue[1] > 1e-6).take(n).map(|m| m.frequency_hz).collect()
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-windio-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_iea15_blade_from_windio_and_from_beamdyn_has_the_same_modes_to_1e_4() {
    let w = read_blade(Path::new(YAML), &ReadOptions::default()).unwrap();
    let b = read_blade(Path::new(BEAMDYN), &ignoring(&["mu"])).unwrap();
    assert_eq!((w.format, b.format), (BladeFormat::WindIo, BladeFormat::BeamDyn));
    assert_eq!(w.blade.length, 117.0);
    assert_eq!(b.blade.length, 117.0);
    assert_eq!(w.blade.hub_radius, 3.97);
    let (fw, fb) = (hz(&w, 20, 8), hz(&b, 20, 8));
    assert_rel("BeamDyn vs WindIO, 0 rpm", &fb, &fw, 1e-4);
    // Spinning at the rated 7.55 rpm on the same hub (BeamDyn has none).
    let mut b = b;
    b.blade.hub_radius = w.blade.hub_radius;
    let (w, b) = (BladeInput { blade: w.blade.with_rpm(7.55), ..w }, BladeInput { blade: b.blade.with_rpm(7.55), ..b });
    assert_rel("BeamDyn vs WindIO, 7.55 rpm", &hz(&b, 20, 8), &hz(&w, 20, 8), 1e-4);
    // The first modes are the ones the ElastoDyn deck of the same turbine
    // implies to a few per cent (its FlpStff and EdgStff are WISDEM's, with
    // no offsets or torsion): not a reference, a guard against a swapped
    // flap and edge or a wrong twist.
    assert!((fw[0] / 0.5388 - 1.0).abs() < 0.06 && (fw[1] / 0.7280 - 1.0).abs() < 0.03, "{fw:?}");
}

#[test]
fn the_reduction_is_said_and_what_it_drops_is_measured() {
    let w = read_blade(Path::new(YAML), &ReadOptions::default()).unwrap();
    let Some(ReadNote::SectionsReduced { stations, flapwise_offset, bend_twist, extension_twist }) = w.notes.first().cloned() else {
        panic!("{:?}", w.notes);
    };
    // The union of the 6×6 grid (26) and the twist grid (50), 2 shared.
    assert_eq!(stations, 74);
    assert!(flapwise_offset > 0.01 && flapwise_offset < 0.5, "{flapwise_offset}");
    // IEA-15's matrices have no bend–twist or extension–twist terms.
    assert_eq!((bend_twist, extension_twist), (0.0, 0.0));
    assert!(w.notes.contains(&ReadNote::Straightened { prebend: 4.0, sweep: 0.0 }), "{:?}", w.notes);
    let text: Vec<String> = w.notes.iter().map(|n| n.to_string()).collect();
    assert!(text.iter().any(|t| t.contains("0 rpm")) && text.iter().any(|t| t.contains("cone angle 4.0000 deg")), "{text:?}");
}

/// A BeamDyn pair for a uniform beam of length `l`: 6×6 stiffness `k` and
/// mass `m` (row-major, about the reference axis) at eta 0 and 1, twist
/// `twist_deg` at both key points.
fn uniform_beamdyn(dir: &Path, name: &str, l: f64, k: [[f64; 6]; 6], m: [[f64; 6]; 6], twist_deg: f64) -> PathBuf {
    let mat = |a: &[[f64; 6]; 6]| a.iter().map(|r| r.iter().map(|x| format!(" {x:e}")).collect::<String>() + "\n").collect::<String>();
    let station = |eta: f64| format!("{eta}\n{}\n{}\n", mat(&k), mat(&m));
    let blade = format!(
        "------- BEAMDYN V1.00.* INDIVIDUAL BLADE INPUT FILE --------------------------\nuniform\n---------------------- BLADE PARAMETERS --------------------------------------\n2   station_total    - Number of blade input stations (-)\n0   damp_type        - Damping type\n  ---------------------- DAMPING COEFFICIENT------------------------------------\n   mu1        mu2        mu3        mu4        mu5        mu6\n   (-)        (-)        (-)        (-)        (-)        (-)\n 0 0 0 0 0 0\n ---------------------- DISTRIBUTED PROPERTIES---------------------------------\n{}{}",
        station(0.0),
        station(1.0)
    );
    std::fs::write(dir.join(format!("{name}_blade.dat")), blade).unwrap();
    let primary = format!(
        "--------- BEAMDYN with OpenFAST INPUT FILE -------------------------------------------\nuniform\n---------------------- GEOMETRY PARAMETER --------------------------------------\n          1   member_total    - Total number of members (-)\n          3   kp_total        - Total number of key points (-)\n     1     3                 - Member number; Number of key points in this member\n kp_xr kp_yr kp_zr initial_twist\n (m) (m) (m) (deg)\n 0 0 0 {twist_deg}\n 0 0 {} {twist_deg}\n 0 0 {l} {twist_deg}\n---------------------- MATERIAL PARAMETER --------------------------------------\n\"{name}_blade.dat\"    BldFile - Name of file containing properties for blade (quoted string)\n",
        l / 2.0
    );
    let p = dir.join(format!("{name}.dat"));
    std::fs::write(&p, primary).unwrap();
    p
}

/// The 6×6 pair of a uniform section (EA, edgewise EI about axis 1,
/// flapwise EI about axis 2, GJ, shear stiffness GA; mass m, rotary
/// inertias j1 about axis 1 and j2 about axis 2) with its principal axes
/// at `beta` from axis 1 and its tension, shear and mass centres all at
/// `d`, written about the reference axis in BeamDyn's frame: built from
/// the section's strain and kinetic energies at points, not by the
/// reduction.
#[allow(clippy::too_many_arguments)]
fn section(
    ea: f64,
    ei1: f64,
    ei2: f64,
    gj: f64,
    ga: f64,
    m: f64,
    j1: f64,
    j2: f64,
    beta: f64,
    d: [f64; 2],
) -> ([[f64; 6]; 6], [[f64; 6]; 6]) {
    let (sb, cb) = beta.sin_cos();
    // Stiffness: U(e) for reference strains e = (γ₁, γ₂, ε, κ₁, κ₂, κ₃);
    // the centre's axial strain is ε + d₂κ₁ − d₁κ₂ and its shear strains
    // γ + θ₃-rate × d: (γ₁ − d₂κ₃, γ₂ + d₁κ₃).
    let u = |e: [f64; 6]| {
        let eps = e[2] + d[1] * e[3] - d[0] * e[4];
        let (p1, p2) = (cb * e[3] + sb * e[4], -sb * e[3] + cb * e[4]);
        let (q1, q2) = (e[0] - d[1] * e[5], e[1] + d[0] * e[5]);
        0.5 * (ea * eps * eps + ei1 * p1 * p1 + ei2 * p2 * p2 + gj * e[5] * e[5] + ga * (q1 * q1 + q2 * q2))
    };
    // Mass: T(v) for reference velocities v = (u̇₁, u̇₂, u̇₃, θ̇₁, θ̇₂, θ̇₃)
    // of a section whose mass centre is at d: its velocity and spin.
    let t = |v: [f64; 6]| {
        let c = [v[0] - d[1] * v[5], v[1] + d[0] * v[5], v[2] + d[1] * v[3] - d[0] * v[4]];
        let (p1, p2) = (cb * v[3] + sb * v[4], -sb * v[3] + cb * v[4]);
        0.5 * (m * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) + j1 * p1 * p1 + j2 * p2 * p2 + (j1 + j2) * v[5] * v[5])
    };
    let hessian = |f: &dyn Fn([f64; 6]) -> f64| {
        let mut h = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                let at = |si: f64, sj: f64| {
                    let mut e = [0.0; 6];
                    e[i] += si;
                    e[j] += sj;
                    f(e)
                };
                h[i][j] = (at(1.0, 1.0) - at(1.0, -1.0) - at(-1.0, 1.0) + at(-1.0, -1.0)) / 4.0;
            }
        }
        h
    };
    (hessian(&u), hessian(&t))
}

#[test]
fn a_uniform_beamdyn_beam_has_the_exact_cantilever_frequencies() {
    let d = scratch("uniform");
    // Rotary inertias small enough (j/m = 2e-4 m²) that the Euler–Bernoulli
    // frequencies are exact to 1e-6: ω = (βL)² √(EI/(m L⁴)).
    let (l, ei1, ei2, gj, m, j1, j2): (f64, f64, f64, f64, f64, f64, f64) = (30.0, 4e9, 1e9, 5e8, 200.0, 0.04, 0.01);
    let bl = [1.875_104_068_711_961, 4.694_091_132_974_175, 7.854_757_438_237_613];
    let bend = |ei: f64, b: f64| b * b * (ei / (m * l.powi(4))).sqrt() / (2.0 * std::f64::consts::PI);
    let mut want: Vec<f64> = bl.iter().flat_map(|&b| [bend(ei2, b), bend(ei1, b)]).collect();
    want.sort_by(f64::total_cmp);
    want.truncate(5);
    // Centred and aligned; then with every centre 0.4 m off the reference
    // axis; then with principal axes turned 20° in a frame twisted −20°
    // (the same beam, straight and untwisted).
    for (name, beta, twist, off) in
        [("plain", 0.0, 0.0, [0.0, 0.0]), ("offset", 0.0, 0.0, [0.1, -0.4]), ("turned", 20f64.to_radians(), -20.0, [0.0, 0.0])]
    {
        let (k, mm) = section(2e10, ei1, ei2, gj, 3e9, m, j1, j2, beta, off);
        let p = uniform_beamdyn(&d, name, l, k, mm, twist);
        let input = read_blade(&p, &ReadOptions::default()).unwrap();
        assert_rel(name, &hz(&input, 16, 5), &want, 1e-5);
        // The reduced section itself is the beam's, whatever the frame.
        let s = first_section(&input);
        assert!((s.lag_stiffness / ei1 - 1.0).abs() < 1e-12 && (s.flap_stiffness / ei2 - 1.0).abs() < 1e-12, "{name}: {s:?}");
        assert!(s.structural_twist.abs() < 1e-12 && s.cg_offset.abs() < 1e-12 && (s.tension_centre_offset).abs() < 1e-12, "{name}: {s:?}");
        assert!((s.torsion_stiffness / gj - 1.0).abs() < 1e-12 && (s.chordwise_inertia / j1 - 1.0).abs() < 1e-12, "{name}: {s:?}");
    }
}

/// The root section's properties.
fn first_section(input: &BladeInput) -> SectionProps {
    match &input.blade.sections {
        Sections::Tabulated(s) => s[0].props,
        Sections::Uniform(p) => *p,
    }
}

#[test]
fn formats_are_told_by_content() {
    for (file, want) in [
        (YAML, BladeFormat::WindIo),
        (BEAMDYN, BladeFormat::BeamDyn),
        ("tests/data/iea15_windio/IEA-15-240-RWT_BeamDyn_blade.dat", BladeFormat::BeamDynBlade),
        ("tests/data/iea15_windio/IEA-15-240-RWT_ElastoDyn_blade.dat", BladeFormat::ElastoDynBlade),
    ] {
        assert_eq!(detect(&std::fs::read_to_string(file).unwrap()), want, "{file}");
    }
}

#[test]
fn windio_and_beamdyn_errors_are_located() {
    let d = scratch("errors");
    // BeamDyn's stiffness-proportional damping is refused at its value.
    let e = read_blade(Path::new(BEAMDYN), &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::NotModelled, "mu", 9), "{e}");
    assert!(e.file.as_deref().is_some_and(|f| f.ends_with("IEA-15-240-RWT_BeamDyn_blade.dat")), "{e:?}");
    // A blade file alone has no length.
    let e = read_blade(Path::new("tests/data/iea15_windio/IEA-15-240-RWT_BeamDyn_blade.dat"), &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str(), e.line), (BladeErrorKind::MissingKey, "station_total", 4), "{e}");
    // A syntax error at the end of the input is on its last line.
    let p = d.join("cut.yaml");
    std::fs::write(&p, "components:\n  blade: [1, 2\n").unwrap();
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.line), (BladeErrorKind::Syntax, 3), "{e}");
    // A yaml syntax error, a missing block and a bad row, each at its line.
    let yaml = std::fs::read_to_string(YAML).unwrap();
    for (edit, kind, key, line) in [
        (yaml.replacen("    rated_power: 15.e+6", "    rated_power: [15.e+6", 1), BladeErrorKind::Syntax, "", 11),
        (
            yaml.replacen("        elastic_properties_mb:", "        elastic_properties_xx:", 1),
            BladeErrorKind::MissingKey,
            "components.blade.elastic_properties_mb.six_x_six",
            14,
        ),
        (yaml.replacen("[6740375994.200792,", "[-6740375994.200792,", 1), BladeErrorKind::OutOfRange, "stiff_matrix.values", 341),
        (yaml.replacen("values: [0.27217629557079365,", "values: [15.59,", 1), BladeErrorKind::OutOfRange, "twist.values", 23),
    ] {
        let p = d.join("t.yaml");
        std::fs::write(&p, edit).unwrap();
        let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
        assert_eq!((e.kind, e.key.as_str()), (kind, key), "{e}");
        assert!(e.line.abs_diff(line) <= 1, "{key}: line {} (want about {line}): {e}", e.line);
    }
}

/// windIO 2 names the entries of the 6×6 matrices (K11 … K66; mass, cm_x,
/// cm_y, i_edge, i_flap, i_plr, i_cp) and gives the twist in degrees.
/// windIO's converter (IEAWindTask37/windIO `v1p0_v2p0.py`, its output
/// for IEA-15-240-RWT at 783ba3b) wrote that form from the six_x_six file
/// read above: read each way, the blade is the same to rounding, so the
/// named form's axes and signs are six_x_six's by windIO's own definition.
#[test]
fn windio2_named_entries_are_the_six_x_six_blade() {
    let v1 = read_blade(Path::new(YAML), &ReadOptions::default()).unwrap();
    let v2 = read_blade(Path::new(YAML2), &ReadOptions::default()).unwrap();
    assert_eq!(v2.format, BladeFormat::WindIo);
    assert_eq!((v2.blade.length, v2.blade.hub_radius), (v1.blade.length, v1.blade.hub_radius));
    let (Sections::Tabulated(a), Sections::Tabulated(b)) = (&v1.blade.sections, &v2.blade.sections) else { panic!() };
    assert_eq!(a.len(), b.len());
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1e-12);
    for (sa, sb) in a.iter().zip(b) {
        let (p, q) = (&sa.props, &sb.props);
        let pairs = [
            (p.flap_stiffness, q.flap_stiffness),
            (p.lag_stiffness, q.lag_stiffness),
            (p.torsion_stiffness, q.torsion_stiffness),
            (p.mass, q.mass),
            (p.chordwise_inertia, q.chordwise_inertia),
            (p.flapwise_inertia, q.flapwise_inertia),
            (p.structural_twist, q.structural_twist),
            (p.inertial_twist, q.inertial_twist),
            (p.cg_offset, q.cg_offset),
            (p.tension_centre_offset, q.tension_centre_offset),
            (p.shear_centre_offset, q.shear_centre_offset),
            (p.axial_stiffness, q.axial_stiffness),
        ];
        assert!(sa.x == sb.x && pairs.iter().all(|&(x, y)| close(x, y)), "at x = {}: {p:?} vs {q:?}", sa.x);
    }
    assert_rel("windIO 2 vs windIO 1", &hz(&v2, 20, 8), &hz(&v1, 20, 8), 1e-9);
    // windIO 2 gives the hub's cone angle in degrees, windIO 1 in radians:
    // both files' 4° read as 4°.
    for input in [&v1, &v2] {
        assert!(input.notes.iter().any(|n| n.to_string().contains("cone angle 4.0000 deg")), "{:?}", input.notes);
    }
    // A missing diagonal entry and a twist in radians where degrees are due
    // are refused, located.
    let d = scratch("named");
    let yaml = std::fs::read_to_string(YAML2).unwrap();
    let p = d.join("k.yaml");
    std::fs::write(&p, yaml.replacen("                K44:", "                K4x:", 1)).unwrap();
    let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
    assert_eq!((e.kind, e.key.as_str()), (BladeErrorKind::MissingKey, "stiffness_matrix.K44"), "{e}");
    assert!(e.line > 1, "{e}");
}

/// windIO 1's per-quantity HAWC2 form, written from the IEA-15 HAWC2 model's
/// st file and c2_def (tests/data/iea15_hawc2/, make_timoschenko_hawc.py).
const HAWC: &str = "tests/data/iea15_hawc2/IEA-15-240-RWT_timoschenko_hawc.yaml";

/// A tabulated blade's section properties at `x` (linear between stations).
fn props_at(input: &BladeInput, x: f64) -> SectionProps {
    let Sections::Tabulated(st) = &input.blade.sections else { panic!("not tabulated") };
    let i = st.partition_point(|s| s.x <= x).clamp(1, st.len() - 1);
    let (a, b) = (&st[i - 1], &st[i]);
    let t = (x - a.x) / (b.x - a.x);
    let l = |p: f64, q: f64| p + (q - p) * t;
    let (p, q) = (&a.props, &b.props);
    SectionProps {
        flap_stiffness: l(p.flap_stiffness, q.flap_stiffness),
        lag_stiffness: l(p.lag_stiffness, q.lag_stiffness),
        torsion_stiffness: l(p.torsion_stiffness, q.torsion_stiffness),
        mass: l(p.mass, q.mass),
        chordwise_inertia: l(p.chordwise_inertia, q.chordwise_inertia),
        flapwise_inertia: l(p.flapwise_inertia, q.flapwise_inertia),
        structural_twist: l(p.structural_twist, q.structural_twist),
        inertial_twist: l(p.inertial_twist, q.inertial_twist),
        cg_offset: l(p.cg_offset, q.cg_offset),
        tension_centre_offset: l(p.tension_centre_offset, q.tension_centre_offset),
        shear_centre_offset: l(p.shear_centre_offset, q.shear_centre_offset),
        axial_stiffness: l(p.axial_stiffness, q.axial_stiffness),
    }
}

/// The IEA-15 HAWC2 st file and the BeamDyn 6×6 file come from the same
/// section analysis (their masses and stiffnesses agree to 0.3 % inboard of
/// the last station), so the HAWC2 quantities read through the per-quantity
/// form must give the BeamDyn blade: this checks the frame map (x → −x₂,
/// y → x₁), the pitch's sense and the radii of gyration's point, each of
/// which, taken the other way, moves a checked quantity by far more than
/// its tolerance (the offsets change sign; the twist moves by twice the
/// pitch, up to 8°; about the elastic centre the chordwise inertia is 9 %
/// low at mid-span).
#[test]
fn the_iea15_hawc2_blade_in_windio_per_quantity_form_is_its_beamdyn_blade() {
    let h = read_blade(Path::new(HAWC), &ReadOptions::default()).unwrap();
    let b = read_blade(Path::new(BEAMDYN), &ignoring(&["mu"])).unwrap();
    assert_eq!(h.format, BladeFormat::WindIo);
    assert!((h.blade.length - 117.0).abs() < 1e-3, "{}", h.blade.length);
    assert!(h.notes.iter().any(|n| n.to_string().contains("about the mass centre")), "{:?}", h.notes);
    let (Sections::Tabulated(st), Sections::Tabulated(sb)) = (&h.blade.sections, &b.blade.sections) else { panic!() };
    // At the stations the two files share (the st file's; the reading adds
    // the twist's, where each file interpolates its own way).
    let shared: Vec<_> = st.iter().filter(|s| s.x >= 8.0 && s.x <= 112.0 && sb.iter().any(|t| (t.x - s.x).abs() < 1e-3)).collect();
    assert!(shared.len() >= 15, "{}", shared.len());
    let mut worst = [0.0f64; 6];
    for s in shared {
        let (p, q) = (&s.props, props_at(&b, s.x));
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        for (w, v) in worst.iter_mut().zip([
            rel(p.flap_stiffness, q.flap_stiffness).max(rel(p.lag_stiffness, q.lag_stiffness)),
            rel(p.torsion_stiffness, q.torsion_stiffness).max(rel(p.mass, q.mass)),
            rel(p.chordwise_inertia, q.chordwise_inertia),
            (p.cg_offset - q.cg_offset).abs(),
            (p.tension_centre_offset - q.tension_centre_offset).abs(),
            (p.structural_twist - q.structural_twist).abs().to_degrees(),
        ]) {
            *w = w.max(v);
        }
    }
    // Measured: 3.2e-3, 1.9e-3, 1.4e-2 (the root transition), 6 mm, 6 mm, 0.09°.
    let limits = [1e-2, 1e-2, 3e-2, 0.015, 0.015, 0.3];
    assert!(worst.iter().zip(limits).all(|(w, l)| *w < l), "{worst:?} against {limits:?}");
    // Mid-span, where the HAWC2 reading matters most: the mass centre is
    // 1 m ahead of the shear centre and both files agree on it.
    let (p, q) = (props_at(&h, 35.0), props_at(&b, 35.0));
    assert!(p.cg_offset < -0.8 && (p.cg_offset - q.cg_offset).abs() < 0.01, "{p:?} vs {q:?}");
    // The first eight modes at 0 rpm within 0.3 % of the BeamDyn blade's
    // (measured: 9.8e-4, torsion 1; with the radii about the elastic centre
    // torsion 1 is 4.7 % higher).
    assert_rel("HAWC2 per quantity vs BeamDyn", &hz(&h, 20, 8), &hz(&b, 20, 8), 3e-3);
}

#[test]
fn per_quantity_errors_are_located() {
    let d = scratch("hawc");
    let yaml = std::fs::read_to_string(HAWC).unwrap();
    let p = d.join("h.yaml");
    let cases = [
        // A quantity left out.
        (yaml.replacen("        K:\n", "        Kt:\n", 1), BladeErrorKind::MissingKey, "timoschenko_hawc.K", false),
        // A negative modulus.
        (
            yaml.replacen("values: [18877163007.3", "values: [-18877163007.3", 1),
            BladeErrorKind::OutOfRange,
            "timoschenko_hawc.E.values",
            false,
        ),
        // A pitch in degrees.
        (
            yaml.replacen("values: [-0.10472127463675579", "values: [-6.0000870619165", 1),
            BladeErrorKind::OutOfRange,
            "timoschenko_hawc.pitch.values",
            true,
        ),
    ];
    let huge = yaml.replacen("values: [18877163007.3", "values: [1.88771630073e30", 1);
    let cases = [cases[0].clone(), cases[1].clone(), cases[2].clone(), (huge, BladeErrorKind::OutOfRange, "timoschenko_hawc", false)];
    for (text, kind, key, hint) in cases {
        assert_ne!(text, yaml, "{key}: the case did not change the file");
        std::fs::write(&p, text).unwrap();
        let e = read_blade(&p, &ReadOptions::default()).unwrap_err();
        assert_eq!((e.kind, e.key.as_str()), (kind, key), "{e}");
        assert!(e.line > 5 && e.hint.is_some() == hint, "{e}");
    }
}

#[test]
fn a_windio_blade_converts_to_toml_and_reads_back() {
    let d = scratch("convert");
    let input = read_blade(Path::new(YAML), &ReadOptions::default()).unwrap();
    let p = d.join("iea15.toml");
    std::fs::write(&p, to_toml(&input.blade, "IEA-15-240-RWT.yaml (WindIO yaml)")).unwrap();
    let back = BladeInput { root_conditions: input.root_conditions.clone(), ..read_blade(&p, &ReadOptions::default()).unwrap() };
    // Every property reads back to 1e-12 (real_blades::converted_blades_read_back_to_1e_12).
    assert_rel("converted", &hz(&back, 12, 6), &hz(&input, 12, 6), 1e-9);
}

/// pyBmodes 1.19.1 (`python3 -m venv /tmp/pyb && /tmp/pyb/bin/pip install
/// pybmodes==1.19.1 pyyaml`; numpy 2.4.6, OPENBLAS_NUM_THREADS=1), run on
/// 2026-12-24 by `tests/data/iea15_windio/pybmodes_windio_tower.py` on the
/// IEA-15-240-RWT yaml: its own WindIO tube reader and exact tube
/// properties, bare and clamped, every grid interval split into k = 8, 16,
/// 32 elements (h², ratio 4.0), R = f32 + (f32 − f16)/3; R from k = 8, 16
/// differs by ≤ 2e-7. Hz, the first six (bending) modes.
const PYB_IEA15_WINDIO_TOWER: [f64; 6] = [0.7741861, 0.7741861, 3.2527801, 3.2527802, 8.3781827, 8.3781828];

#[test]
fn the_iea15_windio_tower_matches_converged_pybmodes() {
    use auxblade::model::ComponentKind;
    use auxblade_reference::fe::{fe_modes, FeRoot};
    let options = ReadOptions { component: Some(ComponentKind::Tower), ..Default::default() };
    let input = read_blade(Path::new(YAML), &options).unwrap();
    assert_eq!((input.blade.kind, input.blade.length, input.blade.hub_radius), (ComponentKind::Tower, 129.386, 15.0));
    // The reading: the FE reference on the tube auxblade reads, against
    // pyBmodes' own reading of the yaml (its torsion takes G = E/2(1+ν),
    // auxblade the yaml's G, so the bending modes compare).
    let fe = fe_modes(&input.blade, &FeRoot::clamped(), 800).unwrap();
    let want: Vec<f64> =
        fe.modes.iter().filter(|m| m.s_c64().im > 1e-6).take(6).map(|m| m.s_c64().im / (2.0 * std::f64::consts::PI)).collect();
    assert_rel("FE on the WindIO tower vs pyBmodes", &want, &PYB_IEA15_WINDIO_TOWER, 1e-5);
    // The modal solve: the wall's steps slow the basis (a smooth series
    // across a jump in EI), 1e-4 at 60 per series.
    assert_rel("auxblade vs pyBmodes", &hz(&input, 60, 6), &PYB_IEA15_WINDIO_TOWER, 1.5e-4);
    // A one-component file asked for a tower is refused; a tower converts
    // to the [tower] form and reads back.
    let e = read_blade(Path::new("tests/data/nrel5mw/01_nrel5mw_land_blade.bmi"), &options).unwrap_err();
    assert_eq!((e.kind, e.key.as_str()), (BladeErrorKind::MissingKey, "component"), "{e}");
    let d = scratch("tower");
    let p = d.join("tower.toml");
    std::fs::write(&p, to_toml(&input.blade, "IEA-15-240-RWT.yaml (WindIO yaml)")).unwrap();
    let back = read_blade(&p, &ReadOptions::default()).unwrap();
    assert_eq!(back.blade.kind, ComponentKind::Tower);
    let back = BladeInput { root_conditions: input.root_conditions.clone(), ..back };
    assert_rel("converted tower", &hz(&back, 12, 6), &hz(&input, 12, 6), 1e-9);
}
