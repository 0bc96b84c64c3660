//! End-to-end tests of the `auxblade` binary: exit codes, golden stderr,
//! output formats. Golden files are rewritten with `BLESS=1`.

use std::process::Command;

/// Run the binary from the workspace root: (exit code, stdout, stderr).
pub(crate) fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_auxblade")).current_dir(crate::root()).args(args).output().expect("run auxblade");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn golden(name: &str, actual: &str) {
    let path = format!("tests/golden/{name}");
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(&path, actual).unwrap();
    }
    let want = std::fs::read_to_string(&path).unwrap_or_else(|_| panic!("missing {path}; run with BLESS=1"));
    assert_eq!(actual, want, "golden {path} differs");
}

#[test]
fn check_passes_on_the_paper_cases() {
    let (code, out, err) = run(&[
        "check",
        "examples/constraints/delta3_hinge.aux",
        "examples/constraints/delta3_sincos.aux",
        "examples/constraints/articulated.aux",
        "examples/constraints/table1.aux",
    ]);
    assert_eq!(code, 0, "{err}");
    // Eq. (21b): w'·tan(d3) − phi with d3 = 30°.
    assert!(out.contains("w'           × tan(d3)  = 0.57735"), "{out}");
    // Eq. (29d) and its root load.
    assert!(out.contains("load on phi at x = 0: spring k_theta on phi"), "{out}");
    assert!(out.contains("dot(phi)     × -c_theta"), "{out}");
    assert!(out.contains("examples/constraints/articulated.aux: 6 parameter(s), 3 constraint(s), 6 load(s)"), "{out}");
}

#[test]
fn check_reports_all_errors_with_positions_and_exit_1() {
    let (code, out, err) = run(&["check", "cli/tests/golden/bad.aux"]);
    assert_eq!(code, 1);
    assert!(out.is_empty());
    assert!(err.contains("cli/tests/golden/bad.aux:4:7: non-linear use of a field quantity"), "{err}");
    golden("check_bad.stderr", &err);
}

#[test]
fn a_side_missing_at_a_joint_is_a_located_error() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade_joint_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Written in the joint's block: the compiler finds it.
    let same = dir.join("same.aux");
    std::fs::write(&same, "at x = 0: v' = 0; w' = 0; phi = 0\nat x = 0.3*L:\n  flap hinge\n  w' = 0\n").unwrap();
    let (code, out, err) = run(&["check", same.to_str().unwrap()]);
    assert_eq!(code, 1, "{out}");
    assert!(err.contains("aux::joint_side"), "{err}");
    assert!(err.contains(":4:3:"), "{err}");
    assert!(err.contains("inboard(w')"), "{err}");
    // Written with another expression of the same station: the assembly.
    let other = dir.join("other.aux");
    std::fs::write(&other, "param a = 0.3\nat x = 0: v' = 0; w' = 0; phi = 0\nat x = a*L: flap hinge\nat x = 0.3*L: w' = 0\n").unwrap();
    let (code, _, err) = run(&["modes", "--aux", other.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("aux::joint_side") && err.contains(":4:15:") && err.contains("jumps at the joint of line 3"), "{err}");
    // Only values show a joint at the tip: `check` assembles at the defaults.
    let tip = dir.join("tip.aux");
    std::fs::write(&tip, "at x = 0: v' = 0; w' = 0; phi = 0\nat x = L: flap hinge\n").unwrap();
    let (code, _, err) = run(&["check", tip.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("aux::joint") && err.contains("is not inside the blade"), "{err}");
    // A side at a joint of another field names the joint that is there.
    let other_field = dir.join("other_field.aux");
    std::fs::write(&other_field, "at x = 0: v' = 0; w' = 0; phi = 0\nat x = 0.3*L: flap hinge; jump(v') = 0\n").unwrap();
    let (code, _, err) = run(&["check", other_field.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("no joint releases v' there (the flap hinge of line 2 releases w')"), "{err}");
    // A joint at the root is a root hinge: its natural condition (Eq. 29c)
    // and its spring as a root load, no joint coordinate.
    let root = dir.join("root.aux");
    std::fs::write(&root, "at x = 0: flap hinge, spring 3e4; v' = 0; phi = 0\n").unwrap();
    let (code, out, err) = run(&["check", root.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("joint at x") && out.contains("M_eta + (30000)*w' = 0") && out.contains("load on w'"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_unresolved_damping_sign_is_said() {
    // A damped hinge at 5 per series: Re s of three flap modes is positive
    // but within the error estimate (docs/joints.md).
    let (code, _, err) =
        run(&["modes", "--aux", "examples/constraints/outboard_hinge.aux", "--set", "k_h=5e4", "--set", "c_h=200", "--count", "6"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("mode(s) 2, 3, 5 are reported unstable, but Re s is within the estimated discretisation error"), "{err}");
    assert!(err.contains("is not resolved at 5 coordinates per series"), "{err}");
    // An undamped problem never gets it.
    let (_, _, err) = run(&["modes", "--aux", "examples/constraints/outboard_hinge.aux", "--set", "k_h=5e4"]);
    assert!(!err.contains("not resolved"), "{err}");
}

#[test]
fn a_failed_sweep_clobbers_no_file() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade_failed_sweep_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The hinge leaves the blade at a = 1: the sweep fails part-way.
    let args = |out: &std::path::Path| {
        vec![
            "sweep".to_string(),
            "--aux".into(),
            "examples/constraints/outboard_hinge.aux".into(),
            "--vary".into(),
            "a=lin:0.5:1.2:8".into(),
            "--threads".into(),
            "1".into(),
            "--out".into(),
            out.display().to_string(),
        ]
    };
    let existing = dir.join("existing.csv");
    std::fs::write(&existing, "keep me\n").unwrap();
    let a = args(&existing);
    let (code, _, err) = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("not inside the blade"), "{err}");
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "keep me\n", "an existing output is left as it was");
    let fresh = dir.join("fresh.csv");
    let a = args(&fresh);
    let (code, _, _) = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 1);
    assert!(!fresh.exists(), "a failed sweep leaves no half-written file");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "no temporary files are left");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn modes_json_has_the_documented_shape_and_physics() {
    let (code, out, err) = run(&["modes", "--aux", "examples/constraints/delta3_hinge.aux", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["coordinates"]["total"], 15);
    assert_eq!(v["constraints"], 3);
    // In its declared unit, with the unit.
    assert_eq!(v["parameters"]["d3"]["value"].as_f64(), Some(30.0));
    assert_eq!(v["parameters"]["d3"]["unit"], "deg");
    let modes = v["modes"].as_array().unwrap();
    let flap: Vec<&serde_json::Value> = modes.iter().filter(|m| m["dominant"] == "flap").collect();
    // First flap mode of the δ3 = 30° hinge: essentially rigid flapping at 1/rev.
    let f = flap[0]["frequency_rad_s"].as_f64().unwrap();
    assert!((f - 29.9498).abs() < 0.01, "{f}");
    assert!((flap[0]["per_rev"].as_f64().unwrap() - 1.0).abs() < 1e-3);
    for m in modes {
        assert!(m["residual"].as_f64().unwrap() <= 1e-10);
        let fr = &m["fractions"];
        let sum = fr["lag"].as_f64().unwrap() + fr["flap"].as_f64().unwrap() + fr["torsion"].as_f64().unwrap();
        assert!((sum - 1.0).abs() < 1e-12);
        assert!(m["frequency_hz"].as_f64().unwrap() * 2.0 * std::f64::consts::PI - m["frequency_rad_s"].as_f64().unwrap() < 1e-9);
    }
    // Sorted by frequency.
    let fs: Vec<f64> = modes.iter().map(|m| m["frequency_rad_s"].as_f64().unwrap()).collect();
    assert!(fs.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn modes_table_prints_the_delta3_30_modes() {
    let (code, out, _) = run(&["modes", "--aux", "examples/constraints/delta3_hinge.aux", "--count", "4"]);
    assert_eq!(code, 0);
    assert!(out.contains("freq (rad/s)") && out.contains("torsion"), "{out}");
    // The program line, the problem line, the error-estimate line, the
    // column header, four modes.
    assert_eq!(out.lines().count(), 4 + 4);
}

#[test]
fn set_binds_parameters_with_units() {
    // `param d3 = 30 deg`: a bare value is in degrees, and any unit may be
    // written explicitly.
    let d3 = "examples/constraints/delta3_hinge.aux";
    let csv = |v: &str| run(&["modes", "--aux", d3, "--format", "csv", "--set", v]).1;
    let a = csv("d3=45deg");
    assert_eq!(a, csv("d3=45"));
    assert_eq!(a, csv(&format!("d3={}rad", 45f64.to_radians())));
    // Mode 4 is 126.6 rad/s at 45°, not 118.8 (45 rad).
    let (code, out, err) = run(&["modes", "--aux", d3, "--set", "d3=45", "--count", "4"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().last().unwrap().contains("126.5636"), "{out}");
    assert!(out.lines().nth(1).unwrap().contains("d3 = 45 deg"), "{out}");
    // A unit on a parameter declared without one is an error.
    let (code, _, err) = run(&["modes", "--aux", "examples/constraints/articulated.aux", "--set", "k_beta=1deg"]);
    assert_eq!(code, 1);
    assert!(err.contains("`k_beta` is declared without a unit (line 7), so its values take none"), "{err}");
    for (aux, vary, needle) in [
        ("examples/constraints/articulated.aux", "k_beta=list:1deg", "`k_beta` is declared without a unit"),
        (d3, "rotor_speed_rpm=list:10deg", "the rotor speed takes rpm"),
        (d3, "d3=list:1rpm", "`d3` takes no rpm"),
    ] {
        let (code, _, err) = run(&["sweep", "--aux", aux, "--vary", vary]);
        assert_eq!(code, 1, "{vary}");
        assert!(err.contains(needle), "{vary}: {err}");
    }
    // A bare sweep value is in the declared unit too.
    let (_, bare, _) = run(&["sweep", "--aux", d3, "--vary", "d3=list:45", "--count", "4"]);
    let (_, deg, _) = run(&["sweep", "--aux", d3, "--vary", "d3=list:45deg", "--count", "4"]);
    assert_eq!(bare, deg);
}

#[test]
fn set_of_an_undeclared_name_is_an_error() {
    let (code, _, err) = run(&["modes", "--aux", "examples/constraints/delta3_hinge.aux", "--set", "d4=1"]);
    assert_eq!(code, 1);
    assert!(err.contains("no parameter `d4` is declared (did you mean `d3`?)"), "{err}");
}

#[test]
fn tan_of_90_degrees_is_reported_with_the_multiplied_through_form() {
    let (code, _, err) = run(&["modes", "--aux", "examples/constraints/delta3_hinge.aux", "--set", "d3=90deg"]);
    assert_eq!(code, 1);
    assert!(err.contains("delta3_hinge.aux:8:3"), "{err}");
    assert!(err.contains("w'*sin(d3) - phi*cos(d3) = 0"), "{err}");
    let (code, _, err) = run(&["modes", "--aux", "examples/constraints/delta3_sincos.aux", "--set", "d3=90deg"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn missing_param_value_is_an_error() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("nodefault.aux");
    std::fs::write(&f, "param c_beta\nat x = 0:\n  damper c_beta on w'\n  v' = 0\n").unwrap();
    let (code, _, err) = run(&["modes", "--aux", f.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("parameter `c_beta` (line 1) has no value"), "{err}");
}

#[test]
fn shape_plot_ticks_have_no_float_noise() {
    // The δ3 hinge's third mode: a zero tick on the twist axis must not
    // print as `-0.0`, nor moments as `-2000.0`.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-ticks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("m3.svg");
    let (code, _, err) = run(&["shapes", "--aux", "examples/constraints/delta3_hinge.aux", "--mode", "3", "--plot", svg.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    let ticks: Vec<&str> = text.lines().filter(|l| l.parse::<f64>().is_ok()).collect();
    assert!(ticks.contains(&"0") && ticks.contains(&"-2000"), "{ticks:?}");
    assert!(ticks.iter().all(|t| *t != "-0" && *t != "-0.0" && !t.ends_with(".0")), "{ticks:?}");
}

#[test]
fn shapes_csv_and_plot() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-shapes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("m2.svg");
    let (code, out, err) = run(&[
        "shapes",
        "--aux",
        "examples/constraints/articulated.aux",
        "--set",
        "k_beta=0",
        "--mode",
        "2",
        "--points",
        "11",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "x_m,v_re_m,v_im_m,w_re_m,w_im_m,phi_re_rad,phi_im_rad,M_eta_re_N_m,M_eta_im_N_m,M_zeta_re_N_m,M_zeta_im_N_m,M_x_re_N_m,M_x_im_N_m,\
         dv_dx_re_rad,dv_dx_im_rad,dw_dx_re_rad,dw_dx_im_rad,d2v_dx2_re_1_per_m,d2v_dx2_im_1_per_m,d2w_dx2_re_1_per_m,d2w_dx2_im_1_per_m,\
         dphi_dx_re_rad_per_m,dphi_dx_im_rad_per_m"
    );
    assert_eq!(lines.len(), 12);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("x (m)") && text.contains("moment (N m)"));
    let png = dir.join("m2.png");
    let (code, _, err) = run(&["shapes", "--aux", "examples/constraints/articulated.aux", "--mode", "2", "--plot", png.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let (code, _, err) = run(&["shapes", "--aux", "examples/constraints/articulated.aux", "--mode", "999"]);
    assert_eq!(code, 1, "{err}");
}

#[test]
fn damped_shapes_give_the_same_columns_in_csv_and_json_with_units() {
    // A damped mode's shape is complex; CSV header and JSON
    // keys are the same names, with the unit as the suffix.
    let base = ["shapes", "--aux", "examples/constraints/articulated.aux", "--set", "c_zeta=3000", "--mode", "1", "--points", "5"];
    for form in ["re-im", "amp-phase"] {
        let (code, csv, err) = run(&[&base[..], &["--complex", form]].concat());
        assert_eq!(code, 0, "{err}");
        let (code, json, err) = run(&[&base[..], &["--complex", form, "--format", "json"]].concat());
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        // serde_json::Value sorts keys: compare as sets, then the written order.
        let mut sorted = header.clone();
        sorted.sort_unstable();
        let keys: Vec<&str> = v["columns"].as_object().unwrap().keys().map(|k| k.as_str()).collect();
        let units: Vec<&str> = v["units"].as_object().unwrap().keys().map(|k| k.as_str()).collect();
        assert_eq!(sorted, keys, "{form}");
        assert_eq!(sorted, units, "{form}");
        let columns_at = json.find("\"columns\"").unwrap();
        let pos: Vec<usize> = header.iter().map(|h| columns_at + json[columns_at..].find(&format!("\"{h}\":")).unwrap()).collect();
        assert!(pos.windows(2).all(|w| w[0] < w[1]), "{form}: JSON columns in CSV order");
        assert_eq!(v["form"], form);
        assert!(v["normalisation"].as_str().unwrap().contains("largest component is real and 1"));
        assert!(v["mode"]["damping_ratio"].as_f64().unwrap() > 0.01);
        // The CSV rows are the JSON columns, number for number.
        for (i, row) in csv.lines().skip(1).enumerate() {
            for (name, cell) in header.iter().zip(row.split(',')) {
                assert_eq!(cell.parse::<f64>().unwrap(), v["columns"][*name][i].as_f64().unwrap(), "{form} {name} row {i}");
            }
        }
        if form == "re-im" {
            // The lag mode's tip deflection has an imaginary part: its phase varies along the span.
            let im = v["columns"]["v_im_m"][4].as_f64().unwrap();
            let re = v["columns"]["v_re_m"][4].as_f64().unwrap();
            assert!(im.abs() > 1e-3 * re.abs(), "tip v = {re} + {im}i");
        } else {
            assert_eq!(header[2], "v_phase_deg");
            assert_eq!(v["units"]["v_phase_deg"], "deg");
        }
    }
}

#[test]
fn codegen_prints_rust_functions() {
    let (code, out, _) = run(&["codegen", "examples/constraints/delta3_hinge.aux"]);
    assert_eq!(code, 0);
    assert!(out.contains("pub fn constraints() -> ::auxblade::constraints::ConstraintSet"), "{out}");
    assert!(out.contains("fn __aux_coef_"));
    assert!(out.contains("checked_tan(p[0usize])"), "{out}");
}

#[test]
fn unreadable_file_is_a_user_error() {
    let (code, _, err) = run(&["check", "no/such/file.aux"]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read `no/such/file.aux`"));
}

#[test]
fn an_internal_panic_is_exit_2_without_rust_panic_text() {
    let out = Command::new(env!("CARGO_BIN_EXE_auxblade"))
        .current_dir(crate::root())
        .args(["check", "examples/constraints/delta3_hinge.aux"])
        .env("AUXBLADE_TEST_INTERNAL_PANIC", "1")
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("internal error") && !err.contains("panicked at") && !err.contains("stack backtrace"), "{err}");
}

#[test]
fn modes_json_carries_eigenvectors_and_reactions() {
    let (code, out, _) = run(&["modes", "--aux", "examples/constraints/delta3_hinge.aux", "--format", "json", "--count", "3"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for m in v["modes"].as_array().unwrap() {
        let q = m["eigenvector_q"].as_array().unwrap();
        assert_eq!(q.len(), 15);
        let max = q.iter().map(|c| c[0].as_f64().unwrap().hypot(c[1].as_f64().unwrap())).fold(0.0, f64::max);
        assert!((max - 1.0).abs() < 1e-12);
        assert_eq!(m["reactions"].as_array().unwrap().len(), 3);
    }
}

#[test]
fn usage_errors_are_exit_1_and_help_is_exit_0() {
    let (code, _, err) = run(&["modes", "--no-such-option"]);
    assert_eq!(code, 1, "{err}");
    let (code, out, _) = run(&["--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("sweep") && out.contains("paper"));
}

#[test]
fn vary_specs_are_checked() {
    let sweep = |v: &[&str]| {
        let mut args = vec!["sweep", "--aux", "examples/constraints/articulated.aux"];
        for x in v {
            args.extend(["--vary", x]);
        }
        run(&args)
    };
    for (spec, needle) in [
        ("k_beta=lin:0:1:0", "the point count N must be a whole number of at least 1"),
        ("k_beta=lin:0:1:2.5", "the point count N must be a whole number of at least 1"),
        ("k_beta=lin:0:1:99999999999999", "more than 10000000 points on one axis"),
        ("k_beta=log:0:1e9:5", "log bounds must be positive"),
        ("k_bta=log:1:1e9:5", "(did you mean `k_beta`?)"),
        ("k_beta=lin:0:1x:3", "`1x` is not a number (units: deg, rad, rpm)"),
    ] {
        let (code, out, err) = sweep(&[spec]);
        assert_eq!(code, 1, "{spec}: {err}");
        assert!(out.is_empty() && err.contains(needle), "{spec}: {err}");
    }
    let (code, _, err) = sweep(&[
        "k_beta=lin:1:2:2",
        "k_zeta=lin:1:2:2",
        "k_theta=lin:1:2:2",
        "c_beta=lin:0:1:2",
        "c_zeta=lin:0:1:2",
        "c_theta=lin:0:1:2",
        "rotor_speed_rpm=lin:0:1:2",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("at most 6 --vary axes, got 7"), "{err}");
    // Four axes are a grid like any other (the command line once took three).
    let (code, out, err) = sweep(&["k_beta=lin:1e3:1e4:2", "k_zeta=lin:1e4:1e5:2", "k_theta=list:7e4", "rotor_speed_rpm=lin:0:300:2"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 1 + 8 * 12, "{out}");
    assert!(out.starts_with("k_beta,k_zeta,k_theta,rotor_speed_rpm,point,mode,track,"));
}

#[test]
fn sweep_json_holds_the_same_content_as_csv() {
    let (c1, csv, _) = run(&["sweep", "--aux", "examples/constraints/delta3_hinge.aux", "--vary", "d3=list:10deg,40deg", "--count", "3"]);
    let (c2, json, _) = run(&[
        "sweep",
        "--aux",
        "examples/constraints/delta3_hinge.aux",
        "--vary",
        "d3=list:10deg,40deg",
        "--count",
        "3",
        "--format",
        "json",
    ]);
    assert_eq!((c1, c2), (0, 0));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6);
    let mut k = 0;
    for p in v["points"].as_array().unwrap() {
        for m in p["modes"].as_array().unwrap() {
            let r = &rows[k];
            assert_eq!(r[1], p["point"].to_string());
            assert_eq!(r[3], m["track"].to_string());
            let f: f64 = r[6].parse().unwrap();
            assert_eq!(f, m["frequency_rad_s"].as_f64().unwrap());
            assert_eq!(r[10], m["dominant"].as_str().unwrap());
            k += 1;
        }
    }
    assert_eq!(k, 6);
}

#[test]
fn modes_say_which_solution_path_was_taken() {
    // Undamped: the null-space kernel; dampers in the natural conditions:
    // the damped reduction; a vanishingly weak damper: the full pencil.
    let art = "examples/constraints/articulated.aux";
    for (sets, table, json) in [
        (vec![], "solved by the null-space reduction (R2 = 0)", "\"method\": \"null-space\""),
        (vec!["--set", "c_zeta=100", "--set", "c_beta=300"], "solved by the damped reduction", "\"method\": \"reduced\""),
        (vec!["--set", "c_zeta=1e-9"], "solved by QZ on the full pencil", "\"method\": \"pencil\""),
    ] {
        let mut args = vec!["modes", "--aux", art, "--count", "2"];
        args.extend(&sets);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        assert!(out.lines().nth(1).unwrap().contains(table), "{out}");
        args.extend(["--format", "json"]);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(json), "{out}");
    }
}

#[test]
fn interrupted_sweep_leaves_a_parsable_csv() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("big.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_auxblade"))
        .current_dir(crate::root())
        .args(["sweep", "--aux", "examples/constraints/articulated.aux", "--vary", "k_beta=log:1:1e9:200000", "--threads", "1", "--out"])
        .arg(&out)
        .spawn()
        .unwrap();
    // Wait until some rows are there, then kill.
    let t0 = std::time::Instant::now();
    loop {
        std::thread::sleep(std::time::Duration::from_millis(50));
        let len = std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0);
        if len > 50_000 || t0.elapsed().as_secs() > 60 {
            break;
        }
    }
    child.kill().unwrap();
    let _ = child.wait();
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert_eq!(header, "k_beta,point,mode,track,eigenvalue_re,eigenvalue_im,frequency_rad_s,frequency_hz,per_rev,damping_ratio,dominant");
    let mut rows: Vec<&str> = lines.collect();
    assert!(rows.len() > 100, "{} rows", rows.len());
    // Each point goes out in whole-record writes, but a SIGKILL that lands
    // inside a write(2) can stop it between pages (Linux checks for fatal
    // signals per page), so only the last line may be cut short: it is
    // then a prefix of a row, and every line before it is whole.
    if !text.ends_with('\n') {
        let last: Vec<&str> = rows.pop().unwrap().split(',').collect();
        assert!(last.len() <= 11, "{last:?}");
        if last.len() > 1 {
            last[0].parse::<f64>().unwrap();
        }
    }
    for r in rows {
        let f: Vec<&str> = r.split(',').collect();
        assert_eq!(f.len(), 11, "{r}");
        f[0].parse::<f64>().unwrap();
        f[6].parse::<f64>().unwrap();
    }
}

#[test]
fn sweep_plot_axes_are_labelled_in_the_unit_given() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-axis-unit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (aux, vary, label, not) in [
        ("examples/constraints/delta3_hinge.aux", "d3=lin:0:80deg:3", "d3 (deg)", "(rad)"),
        ("examples/constraints/delta3_hinge.aux", "d3=lin:0:80:3", "d3 (deg)", "(rad)"),
        ("examples/constraints/delta3_hinge.aux", "d3=lin:0rad:1.4rad:3", "d3", "(deg)"),
        ("examples/constraints/articulated.aux", "k_beta=log:1:1e3:3", "k_beta", "(deg)"),
    ] {
        let svg = dir.join("p.svg");
        let (code, _, err) = run(&["sweep", "--aux", aux, "--vary", vary, "--plot", svg.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains(label) && !text.contains(not), "{vary}: want {label}, not {not}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn artefact_roots_are_named_not_listed_and_shown_on_request() {
    let base = ["--aux", "examples/constraints/table1.aux", "--blade", "examples/blades/paper_0rpm.toml", "--set", "c_theta=100"];
    let with = |extra: &[&str]| {
        let mut a = vec!["modes"];
        a.extend(base);
        a.extend(extra);
        run(&a)
    };
    let (code, out, err) = with(&[]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("artefact"), "{out}");
    assert!(err.contains("note: 1 root(s) that the damped natural conditions add to Eq. (28) are not blade modes and are not listed (-1370.7761 ± 411.7403i)"), "{err}");
    let (code, out, err) = with(&["--show-artefacts"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().any(|l| l.contains("-1.370776e3") && l.contains("artefact")), "{out}");
    let (_, out, _) = with(&["--show-artefacts", "--format", "json"]);
    assert_eq!(out.matches("\"kind\": \"artefact\"").count(), 1, "{out}");
    let (_, out, _) = with(&["--show-artefacts", "--format", "csv"]);
    assert!(out.starts_with("mode,") && out.lines().next().unwrap().ends_with(",kind"), "{out}");
    // A sweep keeps them out of its rows and plot unless asked.
    let mut sweep = vec!["sweep"];
    sweep.extend(&base[..4]);
    sweep.extend(["--vary", "c_theta=log:0.01:1e4:5"]);
    let (code, out, err) = run(&sweep);
    assert_eq!(code, 0, "{err}");
    assert!(!out.lines().any(|l| l.contains("-1446")), "{out}");
    sweep.push("--show-artefacts");
    let (_, out, _) = run(&sweep);
    assert!(out.lines().next().unwrap().ends_with(",kind"));
    assert_eq!(out.lines().filter(|l| l.ends_with(",artefact")).count(), 5, "{out}");
}

#[test]
fn instability_is_flagged_in_the_table_in_json_and_by_a_warning() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-unstable-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let aux = dir.join("neg.aux");
    std::fs::write(&aux, "param k_zeta = -1e8\nat x = 0:\n  spring k_zeta on v'\n  w' = 0\n  phi = 0\n").unwrap();
    let aux = aux.to_str().unwrap();
    let (code, out, err) = run(&["modes", "--aux", aux, "--count", "3"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(
            "1 mode(s) with Re s > 0: the blade is unstable at these parameters (divergence if s is real, flutter if not): s = 8.807928e3"
        ),
        "{err}"
    );
    let marked: Vec<&str> = out.lines().filter(|l| l.ends_with("UNSTABLE (Re s > 0)")).collect();
    assert_eq!(marked.len(), 1, "{out}");
    assert!(marked[0].contains("8.807928e3"), "{out}");
    let (_, out, _) = run(&["modes", "--aux", aux, "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let unstable: Vec<&serde_json::Value> = v["modes"].as_array().unwrap().iter().filter(|m| m["stable"] == false).collect();
    assert_eq!(unstable.len(), 1);
    assert!(unstable[0]["eigenvalue"][0].as_f64().unwrap() > 8.8e3);
    // And the CSV says it in its `stable` column.
    let (_, out, _) = run(&["modes", "--aux", aux, "--format", "csv"]);
    let rows: Vec<&str> = out.lines().skip(1).filter(|l| l.ends_with(",false")).collect();
    assert_eq!(rows.len(), 1, "{out}");
    assert!(rows[0].starts_with("2,8807.9"), "{out}");
    assert!(out.lines().next().unwrap().ends_with(",error_estimate,stable"), "{out}");
    // A stable blade has no mark and no warning.
    let (_, out, err) = run(&["modes", "--aux", "examples/constraints/delta3_hinge.aux"]);
    assert!(!out.contains("UNSTABLE") && !err.contains("unstable"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_empty_set_is_named_free_hinges_not_a_cantilever() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-free-root-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (text, needle) in [
        ("# nothing\n", "nothing restrains lag, flap and pitch at the root, so the conditions imply free lag, flap and pitch hinges there (x = 0); a hingeless (cantilever) blade needs `v' = 0`, `w' = 0` and `phi = 0`"),
        ("at x = 0:\n  v' = 0\n  w' = 0\n", "nothing restrains pitch at the root, so the conditions imply free pitch hinge there"),
    ] {
        let p = dir.join("s.aux");
        std::fs::write(&p, text).unwrap();
        let (code, _, err) = run(&["modes", "--aux", p.to_str().unwrap(), "--count", "1"]);
        assert_eq!(code, 0, "{err}");
        assert!(err.contains(needle), "{err}");
    }
    // The shipped cantilever, and every example: no such warning; the
    // cantilever's first modes are the clamped blade's.
    for f in ["cantilever", "articulated", "delta3_hinge", "delta3_sincos", "table1"] {
        let (code, out, err) = run(&["modes", "--aux", &format!("examples/constraints/{f}.aux")]);
        assert_eq!(code, 0, "{f}: {err}");
        assert!(!err.contains("nothing restrains"), "{f}: {err}");
        if f == "cantilever" {
            assert!(out.lines().nth(4).unwrap().contains("25.2771"), "{out}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_subcommand_has_a_purpose_and_a_worked_example() {
    for cmd in ["check", "codegen", "modes", "sweep", "paper", "init", "shapes"] {
        let (code, out, err) = run(&[cmd, "--help"]);
        assert_eq!(code, 0, "{cmd}: {err}");
        let first = out.lines().next().unwrap_or_default();
        assert!(!first.trim().is_empty() && !first.starts_with("Usage"), "{cmd}: no one-line purpose: {out}");
        assert!(out.contains("Example") && out.contains(&format!("auxblade {cmd}")), "{cmd}: no worked example: {out}");
        // Every option has help text in the short help: something beside
        // the flag, its value name and clap's [default: …] notes.
        let (_, short, _) = run(&[cmd, "-h"]);
        for line in short.lines().map(str::trim).filter(|l| l.starts_with("--") || l.starts_with('-')) {
            let text: String =
                line.split_whitespace().skip_while(|w| w.starts_with('-') || w.starts_with('<')).collect::<Vec<_>>().join(" ");
            let text = text.split('[').next().unwrap_or_default().trim().to_string();
            assert!(!text.is_empty(), "{cmd}: option without help text: `{line}`");
        }
    }
}

#[test]
fn init_writes_a_blade_and_a_cantilever_that_solve_and_never_overwrites() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-init-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let (code, out, err) = run(&["init", d]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("blade.toml") && out.contains("root.aux"), "{out}");
    let (blade, aux) = (dir.join("blade.toml"), dir.join("root.aux"));
    let (code, out, err) = run(&["modes", "--blade", blade.to_str().unwrap(), "--aux", aux.to_str().unwrap(), "--count", "2"]);
    assert_eq!(code, 0, "{err}");
    // The sample blade, clamped: the cantilever's first lag mode.
    assert!(out.lines().nth(4).unwrap().contains("25.2771"), "{out}");
    assert!(!err.contains("nothing restrains"), "{err}");
    std::fs::write(&aux, "# mine\n").unwrap();
    let (code, _, err) = run(&["init", d]);
    assert_eq!(code, 1);
    assert!(err.contains("exists: init never overwrites a file"), "{err}");
    assert_eq!(std::fs::read_to_string(&aux).unwrap(), "# mine\n");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_header_and_json_say_what_was_solved_and_rotor_speed_is_a_set() {
    let d3 = "examples/constraints/delta3_hinge.aux";
    let (code, out, err) = run(&["modes", "--aux", d3, "--count", "1"]);
    assert_eq!(code, 0, "{err}");
    let first = out.lines().next().unwrap();
    assert!(
        first.starts_with(&format!("auxblade {}; blade: built-in paper blade; rotor speed 286 rpm", env!("CARGO_PKG_VERSION"))),
        "{first}"
    );
    let (_, out, _) = run(&["modes", "--aux", d3, "--format", "json", "--blade", "examples/blades/paper_0rpm.toml"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["blade"], "examples/blades/paper_0rpm.toml");
    assert_eq!(v["rotor_speed_rpm"].as_f64(), Some(0.0));
    assert_eq!(v["units"]["frequency_hz"], "Hz");
    assert!(v["program"].as_str().unwrap().starts_with("auxblade "));
    // --set rotor_speed_rpm equals a blade file at that speed.
    let csv = |extra: &[&str]| {
        let mut a = vec!["modes", "--aux", d3, "--format", "csv"];
        a.extend(extra);
        run(&a)
    };
    let (code, a, err) = csv(&["--set", "rotor_speed_rpm=0"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(a, csv(&["--blade", "examples/blades/paper_0rpm.toml"]).1);
    assert_eq!(a, csv(&["--set", "rotor_speed_rpm=0rpm"]).1);
    let (code, _, err) = csv(&["--set", "rotor_speed_rpm=10deg"]);
    assert_eq!(code, 1);
    assert!(err.contains("the rotor speed takes rpm"), "{err}");
}

// ------------------------------------------------------------ sweep plots

/// `(x, y, text)` of every `<text>` element of a plotters SVG.
fn svg_texts(svg: &str) -> Vec<(f64, f64, String)> {
    let attr = |tag: &str, name: &str| -> f64 {
        let tag = format!(" {tag}");
        let k = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        tag[k..k + tag[k..].find('"').unwrap()].parse().unwrap()
    };
    svg.split("<text ")
        .skip(1)
        .map(|t| {
            let (tag, rest) = t.split_once('>').unwrap();
            let body = rest.split("</text>").next().unwrap().trim().to_string();
            (attr(tag, "x"), attr(tag, "y"), body)
        })
        .collect()
}

/// The ends of the mesh lines (`<line>` elements in the mesh's greys).
fn mesh_vertices(svg: &str) -> Vec<(f64, f64)> {
    let attr = |t: &str, k: &str| -> f64 {
        let i = t.find(&format!(" {k}=\"")).unwrap() + k.len() + 3;
        t[i..i + t[i..].find('"').unwrap()].parse().unwrap()
    };
    svg.split("<line ")
        .skip(1)
        .map(|t| &t[..t.find("/>").unwrap()])
        .filter(|t| t.contains("stroke=\"#F6F6F6\"") || t.contains("stroke=\"#DCDCDC\""))
        .flat_map(|t| [(attr(t, "x1"), attr(t, "y1")), (attr(t, "x2"), attr(t, "y2"))])
        .collect()
}

#[test]
fn sweep_plots_number_tracks_from_1_with_title_units_and_every_decade() {
    // Track numbers, titles, axis units and every decade's tick.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-plot13-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (svg, csv) = (dir.join("kb.svg"), dir.join("kb.csv"));
    let (code, _, err) = run(&[
        "sweep",
        "--aux",
        "examples/constraints/articulated.aux",
        "--vary",
        "k_beta=log:1:1e9:10",
        "--count",
        "3",
        "--plot",
        svg.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(&csv).unwrap();
    let tracks: Vec<usize> = csv.lines().skip(1).map(|l| l.split(',').nth(3).unwrap().parse().unwrap()).collect();
    assert_eq!((tracks.iter().min(), tracks.iter().max()), (Some(&1), Some(&3)), "tracks numbered 1..=3 in the CSV");
    let texts: Vec<String> = svg_texts(&std::fs::read_to_string(&svg).unwrap()).into_iter().map(|t| t.2).collect();
    for want in ["articulated.aux: frequencies against k_beta", "k_beta (N m/rad)", "track 1 (lag)", "1", "1e3", "1e8", "1e9"] {
        assert!(texts.iter().any(|t| t == want), "no `{want}` in the plot: {texts:?}");
    }
    assert!(!texts.iter().any(|t| t.starts_with("track 0")), "{texts:?}");
    // The JSON numbers tracks from 1 too.
    let (code, json, err) =
        run(&["sweep", "--aux", "examples/constraints/articulated.aux", "--vary", "k_beta=list:1,10", "--count", "2", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert!(json.contains("\"track\": 1") && !json.contains("\"track\": 0"), "{json}");
    // And says what was solved, as `modes` JSON does.
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["units"]["axes"]["k_beta"], "N m/rad");
    assert_eq!(v["units"]["frequency_hz"], "Hz");
    assert!(v["program"].as_str().unwrap().starts_with("auxblade ") && v["blade"] == "built-in paper blade", "{json}");
}

#[test]
fn per_rev_labels_sit_outside_the_data_and_apart() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-perrev-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // At 1500 rpm the steep per-rev lines leave through the top and the
    // shallow ones end at the right edge.
    // At 100 rpm all six crowd near the bottom: stacked upwards, above the x axis.
    for (rpm, both_sides, count) in [("lin:0:1500:16", true, "6"), ("lin:0:400:9", false, "6"), ("lin:0:100:11", false, "12")] {
        let svg = dir.join("c.svg");
        let (code, _, err) = run(&[
            "sweep",
            "--aux",
            "examples/constraints/delta3_hinge.aux",
            "--vary",
            &format!("rotor_speed_rpm={rpm}"),
            "--count",
            count,
            "--plot",
            svg.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        let text = std::fs::read_to_string(&svg).unwrap();
        // The plotting area: the extent of its mesh lines.
        let v = mesh_vertices(&text);
        let right = v.iter().map(|p| p.0).fold(f64::MIN, f64::max);
        let top = v.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        let bottom = v.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let labels: Vec<(f64, f64)> =
            svg_texts(&text).into_iter().filter(|t| t.2.len() == 2 && t.2.ends_with('P')).map(|t| (t.0, t.1)).collect();
        assert_eq!(labels.len(), 6, "{rpm}: six labels");
        let beside = labels.iter().filter(|l| l.0 > right).count();
        let above = labels.iter().filter(|l| l.1 < top).count();
        assert_eq!(beside + above, 6, "{rpm}: every label beside or above the plot: {labels:?}, plot right {right} top {top}");
        assert!(labels.iter().all(|l| l.1 < bottom), "{rpm}: a label below the x axis (y {bottom}): {labels:?}");
        if both_sides {
            assert!(above >= 1 && beside >= 1, "{rpm}: labels on both sides expected: {labels:?}");
        }
        for (i, a) in labels.iter().enumerate() {
            for b in &labels[i + 1..] {
                assert!((a.0 - b.0).abs() >= 16.0 || (a.1 - b.1).abs() >= 16.0, "{rpm}: labels {a:?} and {b:?} overlap");
            }
        }
    }
}

#[test]
fn two_parameter_sweeps_draw_curve_families_or_say_what_they_drew() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-families-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("f.svg");
    let (code, _, err) = run(&[
        "sweep",
        "--aux",
        "examples/constraints/articulated.aux",
        "--vary",
        "k_beta=log:1:1e6:4",
        "--vary",
        "k_zeta=list:1e4,1e5,1e6",
        "--count",
        "3",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("the plot shows"), "{err}");
    let texts: Vec<String> = svg_texts(&std::fs::read_to_string(&svg).unwrap()).into_iter().map(|t| t.2).collect();
    for want in ["k_zeta = 1e4", "k_zeta = 1e5", "k_zeta = 1e6", "articulated.aux: frequencies against k_beta, one line style per k_zeta"] {
        assert!(texts.iter().any(|t| t == want), "no `{want}`: {texts:?}");
    }
    // Seven values on the second axis: the slice, said in the title and on stderr.
    let (code, _, err) = run(&[
        "sweep",
        "--aux",
        "examples/constraints/delta3_hinge.aux",
        "--vary",
        "d3=lin:0:60:4",
        "--vary",
        "rotor_speed_rpm=lin:0:300:7",
        "--count",
        "3",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("note: the plot shows the slice 0 rpm of the 2-axis grid"), "{err}");
    let texts: Vec<String> = svg_texts(&std::fs::read_to_string(&svg).unwrap()).into_iter().map(|t| t.2).collect();
    assert!(texts.iter().any(|t| t == "delta3_hinge.aux: frequencies against d3 at 0 rpm"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "d3 (deg)"), "{texts:?}");
}

#[test]
fn png_plots_are_the_svg_rasterised_with_anti_aliasing() {
    // The PNG is the SVG rasterised by resvg (anti-aliased lines and text);
    // plotters' bitmap backend drew 1-px lines (per-rev lines, grid) without
    // anti-aliasing. The PNG must be exactly that rasterisation of the SVG of
    // the same plot, and its track lines' edges must blend into the white.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-aa-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plot = |ext: &str| {
        let path = dir.join(format!("c.{ext}"));
        let args = [
            "sweep",
            "--aux",
            "examples/constraints/delta3_hinge.aux",
            "--vary",
            "rotor_speed_rpm=lin:0:1500:16",
            "--count",
            "4",
            "--plot",
        ];
        let (code, _, err) = run(&[&args[..], &[path.to_str().unwrap()]].concat());
        assert_eq!(code, 0, "{err}");
        path
    };
    let (svg, png) = (plot("svg"), plot("png"));
    let want =
        resvg::tiny_skia::Pixmap::decode_png(&auxblade_cli::plot::rasterise(&std::fs::read_to_string(&svg).unwrap()).unwrap()).unwrap();
    let got = resvg::tiny_skia::Pixmap::load_png(&png).unwrap();
    assert_eq!((got.width(), got.height()), (want.width(), want.height()));
    assert!(got.data() == want.data(), "the PNG is not the SVG's rasterisation");
    // Edge pixels: blends a·C + (1 − a)·white of track 1's colour C.
    let c = [31.0, 119.0, 180.0];
    let blends = got
        .pixels()
        .iter()
        .filter(|p| {
            let a = (255.0 - p.red() as f64) / (255.0 - c[0]);
            (0.1..=0.9).contains(&a)
                && [p.red(), p.green(), p.blue()].iter().zip(c).all(|(&v, ci)| (v as f64 - (a * ci + (1.0 - a) * 255.0)).abs() <= 3.0)
        })
        .count();
    assert!(blends > 100, "{blends} anti-aliased edge pixels of track 1");
}

#[test]
fn modes_report_an_error_estimate_and_auto_coordinates_meet_the_tolerance() {
    // Every mode carries its estimated discretisation error.
    let d = "examples/constraints/articulated.aux";
    let (code, json, err) = run(&["modes", "--aux", d, "--count", "6", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["error_estimate"]["refined_coordinates"]["flap"], 8);
    assert_eq!(v["error_estimate"]["finer_coordinates"]["flap"], 12);
    let est: Vec<f64> = v["modes"].as_array().unwrap().iter().map(|m| m["error_estimate"].as_f64().unwrap()).collect();
    assert_eq!(est.len(), 6);
    // The sixth mode (second elastic flap) is the worst at 5 per series:
    // 6e-3, about twice its error (tests/it/error_estimate.rs).
    assert!(est[5] > 3e-3 && est.iter().take(5).all(|&e| e < 5e-4), "{est:?}");
    let (code, csv, _) = run(&["modes", "--aux", d, "--count", "1", "--format", "csv"]);
    assert_eq!(code, 0);
    assert!(csv.lines().next().unwrap().ends_with(",residual,error_estimate,stable"), "{csv}");
    // auto: the series grow until all six listed modes are below 1e-5.
    let (code, json, err) = run(&["modes", "--aux", d, "--count", "6", "--format", "json", "--coordinates", "auto", "--tol", "1e-5"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v["coordinates"]["flap"].as_u64().unwrap() > 5, "{}", v["coordinates"]);
    assert!(v["modes"].as_array().unwrap().iter().all(|m| m["error_estimate"].as_f64().unwrap() <= 1e-5), "{json}");
    // At the cap there is no estimate, and the table says so; a count above it is refused.
    let (code, out, _) = run(&["modes", "--aux", d, "--count", "1", "--coordinates", "120"]);
    assert_eq!(code, 0);
    assert!(out.contains("error estimate: none (the series are at the cap of 120 coordinates)"), "{out}");
    let (code, _, err) = run(&["modes", "--aux", d, "--coordinates", "121"]);
    assert_eq!(code, 1);
    assert!(err.contains("give a count per series from 1 to 120, or `auto`"), "{err}");
    // auto needs the modes to converge; --tol means nothing without auto.
    let (code, _, err) = run(&["modes", "--aux", d, "--coordinates", "auto"]);
    assert_eq!(code, 1);
    assert!(err.contains("--coordinates auto needs --count N"), "{err}");
    let (code, _, err) = run(&["modes", "--aux", d, "--tol", "1e-3"]);
    assert_eq!(code, 1);
    assert!(err.contains("--tol is the target of --coordinates auto"), "{err}");
    // When the finer solve fails, the table says why (not "at the cap").
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-est-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let neg = dir.join("neg.aux");
    std::fs::write(&neg, "at x = 0:\n  v' = 0; w' = 0; phi = 0\nat x = L:\n  mass -5 on w\n").unwrap();
    let (code, out, err) = run(&["modes", "--aux", neg.to_str().unwrap(), "--count", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("error estimate: none (the solve with more coordinates failed: the reduced mass matrix"), "{out}");
    assert!(err.contains("warning: no error estimate"), "{err}");
}

#[test]
fn real_blade_files_through_the_binary() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-readers-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let bmi = dir.join("b.bmi");
    let data = crate::root().join("tests/data/nrel5mw");
    std::fs::copy(data.join("01_nrel5mw_land_blade.bmi"), &bmi).unwrap();
    std::fs::copy(data.join("01_nrel5mw_land_blade_sec_props.dat"), dir.join("01_nrel5mw_land_blade_sec_props.dat")).unwrap();
    let b = bmi.to_str().unwrap();
    // No --aux: hub_conn's cantilever; the first flap mode at 12.1 rpm.
    let (code, out, err) = run(&["modes", "--blade", b, "--count", "1", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("hub_conn = 1: cantilever"), "{err}");
    let hz: f64 = out.lines().nth(1).unwrap().split(',').nth(4).unwrap().parse().unwrap();
    assert!((hz - 0.7436).abs() < 2e-4, "{out}");
    // An --ignore that matches nothing is named.
    let (code, _, err) = run(&["modes", "--blade", b, "--count", "1", "--ignore", "bogus"]);
    assert_eq!(code, 0);
    assert!(err.contains("`--ignore bogus` matched no refused field"), "{err}");
    // Outputs never replace inputs: the blade, its section file, the .aux.
    let before = std::fs::read(&bmi).unwrap();
    for args in [
        vec!["convert", b, "--out", b],
        vec![
            "convert",
            b,
            "--out",
            dir.join("c.toml").to_str().unwrap(),
            "--aux",
            dir.join("01_nrel5mw_land_blade_sec_props.dat").to_str().unwrap(),
        ],
        vec!["sweep", "--blade", b, "--vary", "rotor_speed_rpm=list:0,5", "--out", b],
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(err.contains("is an input of this run"), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read(&bmi).unwrap(), before);
    assert!(!dir.join("c.toml").exists(), "nothing written when one output is refused");
    // convert writes both files or neither.
    let (code, _, _) =
        run(&["convert", b, "--out", dir.join("ok.toml").to_str().unwrap(), "--aux", dir.join("nodir/c.aux").to_str().unwrap()]);
    assert_eq!(code, 3);
    assert!(!dir.join("ok.toml").exists());
    let (code, out, err) = run(&["convert", b, "--out", dir.join("n.toml").to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("n.toml") && dir.join("n.aux").exists());
    // The derived .aux is never written over a file there: --aux names it.
    std::fs::write(dir.join("keep.aux"), "at x = 0:\n  phi = 0\n").unwrap();
    let (code, _, err) = run(&["convert", b, "--out", dir.join("keep.toml").to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("keep.aux` exists") && err.contains("--aux FILE"), "{err}");
    assert_eq!(std::fs::read_to_string(dir.join("keep.aux")).unwrap(), "at x = 0:\n  phi = 0\n");
    assert!(!dir.join("keep.toml").exists(), "nothing written");
    let named = dir.join("named.aux");
    let (code, _, err) = run(&["convert", b, "--out", dir.join("keep.toml").to_str().unwrap(), "--aux", named.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(named.exists() && dir.join("keep.toml").exists());
    // And what it wrote reads back to the same first mode.
    let (code, out, err) = run(&[
        "modes",
        "--blade",
        dir.join("n.toml").to_str().unwrap(),
        "--aux",
        dir.join("n.aux").to_str().unwrap(),
        "--count",
        "1",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let back: f64 = out.lines().nth(1).unwrap().split(',').nth(4).unwrap().parse().unwrap();
    // Twist and precone go through degrees and back (1e-16), which the
    // solve of this blade turns into ~4e-10.
    assert!((back - hz).abs() <= 1e-8 * hz, "{back} vs {hz}");
    // A sweep of a real blade keeps the lowest 12 modes unless told.
    let (code, out, err) = run(&["sweep", "--blade", b, "--vary", "rotor_speed_rpm=list:0,5"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("keeping the lowest 12 of 57 modes"), "{err}");
    assert_eq!(out.lines().count(), 1 + 2 * 12);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A fresh scratch directory for one test.
fn scratch(tag: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade_{tag}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn response_errors_are_located_with_exit_1() {
    let tip = "examples/constraints/tip_force.aux";
    let (code, out, err) = run(&["respond", "--aux", tip, "--omega", "list:1", "--probe", "phi@y=L"]);
    assert_eq!(code, 1, "{out}");
    golden("respond_bad_probe.stderr", &err);
    let (code, _, err) = run(&["respond", "--aux", tip, "--omega", "list:1", "--probe", "phi+w@x=L"]);
    assert_eq!(code, 1);
    assert!(err.contains("aux::probe") && err.contains("is not one field quantity"), "{err}");
    let (code, _, err) = run(&["respond", "--aux", tip, "--omega", "list:1", "--probe", "phi@x=2*L"]);
    assert_eq!(code, 1);
    assert!(err.contains("outside the blade"), "{err}");
    // Neither --omega nor --harmonics; harmonics at 0 rpm; a load not harmonic at omega.
    let (code, _, err) = run(&["respond", "--aux", tip, "--probe", "w@x=L"]);
    assert!(code == 1 && err.contains("--omega SPEC"), "{err}");
    let (code, _, err) = run(&["respond", "--aux", tip, "--blade", "examples/blades/paper_0rpm.toml", "--harmonics", "1..3"]);
    assert!(code == 1 && err.contains("rotor speed is 0"), "{err}");
    let (code, _, err) = run(&["respond", "--aux", "examples/constraints/one_p_load.aux", "--omega", "list:7", "--probe", "w@x=L"]);
    assert!(code == 1 && err.contains("not a single harmonic at ω = 7"), "{err}");
    // Units on forcing frequencies, a bare number, --out over --plot, a
    // side where no joint is.
    let (code, _, err) = run(&["respond", "--aux", tip, "--omega", "list:10rpm", "--probe", "w@x=L"]);
    assert!(code == 1 && err.contains("in rad/s, written without a unit"), "{err}");
    let (code, _, err) = run(&["respond", "--aux", tip, "--omega", "5", "--probe", "w@x=L"]);
    assert!(code == 1 && err.contains("expected lin:A:B:N"), "{err}");
    let same = scratch("same").join("x.svg");
    let (code, _, err) =
        run(&["respond", "--aux", tip, "--omega", "list:1", "--out", same.to_str().unwrap(), "--plot", same.to_str().unwrap()]);
    assert!(code == 1 && err.contains("the same file"), "{err}");
    assert!(!same.exists());
    let (code, _, err) =
        run(&["respond", "--aux", "examples/constraints/outboard_hinge.aux", "--omega", "list:0", "--probe", "jump(w')@x=0.5*L"]);
    assert!(code == 1 && err.contains("no joint releases w'"), "{err}");
    // simulate: omega needed, bad initial, bad rho.
    let (code, _, err) = run(&["simulate", "--aux", tip, "--t-end", "0.1"]);
    assert!(code == 1 && err.contains("--omega W"), "{err}");
    let (code, _, err) = run(&["simulate", "--aux", tip, "--t-end", "0.1", "--omega", "3", "--initial", "mode=99"]);
    assert!(code == 1 && err.contains("there are"), "{err}");
    let (code, _, err) = run(&["simulate", "--aux", tip, "--t-end", "1e3", "--dt", "1e-5", "--omega", "3"]);
    assert!(code == 1 && err.contains("--every"), "{err}");
    let (code, _, err) = run(&["simulate", "--aux", tip, "--t-end", "0.1", "--rho-inf", "2"]);
    assert!(code == 2 || code == 1, "{err}");
    assert!(err.contains("from 0 to 1"), "{err}");
}

#[test]
fn simulate_writes_csv_json_and_plots_and_never_clobbers_on_failure() {
    let dir = scratch("simulate");
    let csv = dir.join("h.csv");
    let svg = dir.join("h.svg");
    let args = [
        "simulate",
        "--aux",
        "examples/constraints/pitch_input.aux",
        "--t-end",
        "0.1",
        "--dt",
        "0.001",
        "--probe",
        "phi@x=0",
        "--probe",
        "M_x@x=0",
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ];
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.is_empty());
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("t,phi@x=0,M_x@x=0,q_v1,"), "{header}");
    assert!(header.ends_with(",lambda@13:3,lambda@15:3,lambda@16:3"), "{header}");
    assert_eq!(text.lines().count(), 102, "t = 0 and 100 steps");
    // The probe phi(0) is the prescribed pitch minus the delta-3 coupling:
    // at t = 0 it is 0.
    let first: Vec<f64> = text.lines().nth(1).unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(first[0], 0.0);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // A failing run (a bad probe) leaves the existing output untouched.
    let mut bad = args.to_vec();
    bad[9] = "phi@x=-1";
    let (code, _, _) = run(&bad);
    assert_eq!(code, 1);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), text);
    // JSON names the scheme.
    let (code, out, err) =
        run(&["simulate", "--aux", "examples/constraints/pitch_input.aux", "--t-end", "0.01", "--dt", "0.001", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["scheme"]["rho_inf"], 0.9);
    assert_eq!(v["t_s"].as_array().unwrap().len(), 11);
    assert!(v["max_condition_residual"].as_f64().unwrap() <= 1e-9);
}

#[test]
fn respond_static_is_fl3_over_3ei_and_bode_plot_is_drawn() {
    let dir = scratch("respond");
    let png = dir.join("bode.png");
    let (code, out, err) = run(&[
        "respond",
        "--aux",
        "examples/constraints/tip_force.aux",
        "--blade",
        "examples/blades/paper_0rpm.toml",
        "--omega",
        "list:0",
        "--probe",
        "w@x=L",
    ]);
    assert_eq!(code, 0, "{err}");
    let row: Vec<f64> = out.lines().nth(1).unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    let want = 100.0 * 7.4676f64.powi(3) / (3.0 * 8.3225e4);
    assert!(((row[1] - want) / want).abs() < 1e-3, "static tip deflection {} vs FL³/3EI {want}", row[1]);
    let (code, _, err) = run(&[
        "respond",
        "--aux",
        "examples/constraints/tip_force.aux",
        "--omega",
        "log:1:200:50",
        "--probe",
        "w@x=L",
        "--plot",
        png.to_str().unwrap(),
        "--out",
        dir.join("frf.csv").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    assert_eq!(std::fs::read_to_string(dir.join("frf.csv")).unwrap().lines().count(), 51);
}

#[test]
fn nonlinear_files_need_linearize_for_linear_solves_and_simulate_solves_them() {
    let aux = "examples/constraints/hydraulic_damper.aux";
    let b0 = "examples/blades/paper_0rpm.toml";
    let (code, out, err) = run(&["modes", "--aux", aux, "--blade", b0, "--count", "3"]);
    assert_eq!(code, 1, "{out}");
    assert!(
        err.contains("hydraulic_damper.aux:14:3: `load on phi = -c2*dot(phi)*abs(dot(phi))` is nonlinear in field quantities"),
        "{err}"
    );
    assert!(err.contains("--linearize"), "{err}");
    for cmd in [&["sweep", "--vary", "c2=list:1,2"][..], &["respond", "--omega", "list:0"], &["shapes", "--mode", "1"]] {
        let mut a = vec![cmd[0], "--aux", aux, "--blade", b0];
        a.extend(&cmd[1..]);
        let (code, _, err) = run(&a);
        assert!(code == 1 && err.contains("nonlinear in field quantities"), "{cmd:?}: {err}");
    }
    let (code, out, err) = run(&["modes", "--aux", aux, "--blade", b0, "--count", "3", "--linearize"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("replaced by their linearization"), "{err}");
    assert!(out.contains("flap"), "{out}");
    // simulate solves it as written, the conditions holding.
    let (code, out, err) = run(&[
        "simulate",
        "--aux",
        aux,
        "--blade",
        b0,
        "--t-end",
        "0.05",
        "--dt",
        "5e-4",
        "--initial-file",
        "/dev/null",
        "--format",
        "json",
    ]);
    assert_eq!(code, 1, "an empty initial file is an error: {out}");
    assert!(err.contains("0 values"), "{err}");
    let dir = scratch("nonlinear");
    let q0 = dir.join("q0.csv");
    let mut q = vec!["0"; 15];
    q[10] = "0.05";
    std::fs::write(&q0, q.join(",")).unwrap();
    let (code, out, err) = run(&[
        "simulate",
        "--aux",
        aux,
        "--blade",
        b0,
        "--t-end",
        "0.05",
        "--dt",
        "5e-4",
        "--initial-file",
        q0.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["max_condition_residual"].as_f64().unwrap() <= 1e-9, "{}", v["max_condition_residual"]);
    assert!(err.contains("projected"), "a torsion-only q(0) is moved onto M_x = k phi at the root: {err}");
}

/// `sweep --shard I/N` and `merge`: the merged shards are the whole sweep
/// point for point (only track ids differ, past the first shard), and
/// merge refuses shards that are missing, repeated, cut short, changed or
/// of another sweep.
#[test]
fn shards_merge_into_the_whole_sweep_and_bad_sets_are_refused() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-shards-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = [
        "sweep",
        "--aux",
        "examples/constraints/delta3_hinge.aux",
        "--vary",
        "d3=lin:0:60:5",
        "--vary",
        "rotor_speed_rpm=list:0,286",
        "--count",
        "4",
    ];
    let shard = |i: usize, n: usize, name: &str| {
        let out = dir.join(name);
        let spec = format!("{i}/{n}");
        let mut args: Vec<&str> = base.to_vec();
        let o = out.to_str().unwrap().to_string();
        args.extend(["--shard", &spec, "--out", &o]);
        let (code, _, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        out
    };
    let files: Vec<std::path::PathBuf> = (0..3).map(|i| shard(i, 3, &format!("s{i}.csv"))).collect();
    assert!(files.iter().all(|f| auxblade_cli::shard::sidecar_path(f).exists()));
    let paths: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    let merge = |extra: &[&str]| {
        let mut args = vec!["merge"];
        args.extend(extra.iter().copied());
        run(&args)
    };
    // Given out of order: merge puts them in grid order.
    let (code, merged, err) = merge(&[&paths[2], &paths[0], &paths[1]]);
    assert_eq!(code, 0, "{err}");
    let (_, whole, _) = run(&base);
    let drop_track = |t: &str| {
        t.lines()
            .map(|l| l.split(',').enumerate().filter(|(i, _)| *i != 4).map(|(_, f)| f).collect::<Vec<_>>().join(","))
            .collect::<Vec<_>>()
    };
    assert_eq!(drop_track(&merged), drop_track(&whole));
    assert_eq!(merged.lines().count(), 1 + 10 * 4);
    // Tracks: the first shard's are the whole sweep's; later shards' ids
    // are past every earlier id.
    let tracks = |t: &str, pts: std::ops::Range<usize>| -> Vec<usize> {
        t.lines()
            .skip(1)
            .filter(|l| pts.contains(&l.split(',').nth(2).unwrap().parse::<usize>().unwrap()))
            .map(|l| l.split(',').nth(4).unwrap().parse().unwrap())
            .collect()
    };
    assert_eq!(tracks(&merged, 0..4), tracks(&whole, 0..4));
    let first_max = tracks(&merged, 0..4).into_iter().max().unwrap();
    assert!(tracks(&merged, 4..6).iter().all(|&t| t > first_max));
    // A missing shard, a repeated one.
    let (code, _, err) = merge(&[&paths[0], &paths[2]]);
    assert_eq!(code, 1);
    assert!(err.contains("shard(s) 1/3 of this sweep are missing"), "{err}");
    let (code, _, err) = merge(&[&paths[0], &paths[1], &paths[1], &paths[2]]);
    assert_eq!(code, 1);
    assert!(err.contains("are both shard 1/3"), "{err}");
    // Another sweep's shard.
    let other = {
        let mut args: Vec<&str> = base.to_vec();
        let o = dir.join("o.csv").display().to_string();
        args[4] = "d3=lin:0:50:5";
        args.extend(["--shard", "1/3", "--out", &o]);
        assert_eq!(run(&args).0, 0);
        o
    };
    let (code, _, err) = merge(&[&paths[0], &other, &paths[2]]);
    assert_eq!(code, 1);
    assert!(err.contains("are shards of different sweeps (`vary`"), "{err}");
    // A shard cut short, and one with no sidecar.
    let text = std::fs::read_to_string(&files[1]).unwrap();
    std::fs::write(&files[1], &text[..text.len() - 10]).unwrap();
    let (code, _, err) = merge(&[&paths[0], &paths[1], &paths[2]]);
    assert_eq!(code, 1);
    assert!(err.contains("does not match its sidecar") && err.contains("run shard 1/3 again"), "{err}");
    std::fs::remove_file(auxblade_cli::shard::sidecar_path(&files[1])).unwrap();
    let (code, _, err) = merge(&[&paths[0], &paths[1], &paths[2]]);
    assert_eq!(code, 1);
    assert!(err.contains("no sidecar") && err.contains("did not finish"), "{err}");
    // --shard needs a file and CSV, and an index below the count.
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--shard", "0/2"]);
    let (code, _, err) = run(&args);
    assert_eq!(code, 1);
    assert!(err.contains("--shard needs --out FILE"), "{err}");
    let o = dir.join("j.json").display().to_string();
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--shard", "0/2", "--format", "json", "--out", &o]);
    assert!(run(&args).2.contains("--shard writes CSV"));
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--shard", "2/2", "--out", &o]);
    let (code, _, err) = run(&args);
    assert_eq!(code, 1);
    assert!(err.contains("the index runs from 0 to N − 1 = 1"), "{err}");
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--shard", "0/6", "--out", &o]);
    let (code, _, err) = run(&args);
    assert_eq!(code, 1);
    assert!(err.contains("6 shards of an outermost axis (`d3`) of 5 values"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_blade_that_stretches_lists_its_axial_family_in_every_format() {
    // tests/data/offsets: a shear-centre offset of 0.3 m, EA given, so the
    // blade has its axial field (docs/blade.md, "Offsets as BModes defines
    // them"); its first axial mode is the 7th (about 40 Hz; the reader's
    // Rayleigh estimate is 40.7 Hz).
    let deck = "tests/data/offsets/offsets_sc.bmi";
    let (code, out, err) = run(&["modes", "--blade", deck, "--count", "7"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("the blade stretches"), "{err}");
    assert!(out.contains("(20 lag, 20 flap, 20 torsion, 20 axial)"), "{out}");
    let header = out.lines().find(|l| l.starts_with("mode ")).unwrap();
    assert!(header.contains("tor%   ax%"), "{header}");
    let seventh = out.lines().find(|l| l.trim_start().starts_with("7 ")).unwrap();
    assert!(seventh.contains(" axial "), "{seventh}");
    let (code, csv, err) = run(&["modes", "--blade", deck, "--count", "7", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let names: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = names.iter().position(|&n| n == "fraction_axial").expect("fraction_axial");
    assert_eq!(names[col - 1], "fraction_torsion");
    let row: Vec<&str> = csv.lines().nth(7).unwrap().split(',').collect();
    let share: f64 = row[col].parse().unwrap();
    assert!(row[7] == "axial" && share > 0.9, "{row:?}");
    let (code, json, err) = run(&["modes", "--blade", deck, "--count", "1", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["coordinates"]["axial"], 20);
    assert!(v["modes"][0]["fractions"]["axial"].as_f64().unwrap() < 1e-3, "{json}");
    // A blade that does not stretch has no axial column.
    let (_, out, _) = run(&["modes", "--count", "1", "--format", "csv"]);
    assert!(!out.contains("fraction_axial"), "{out}");
}

#[test]
fn elastodyn_prints_the_shapes_and_the_file_lines() {
    let deck = "tests/data/nrel5mw/01_nrel5mw_land_blade.bmi";
    let (code, out, err) = run(&["elastodyn", "--blade", deck]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("Jonkman's recipe") && err.contains("no structural twist"), "{err}");
    for name in ["BldFl1Sh", "BldFl2Sh", "BldEdgSh"] {
        assert!(out.lines().any(|l| l.starts_with(name)), "{out}");
        for k in 2..=6 {
            let line = out.lines().find(|l| l.contains(&format!("{name}({k}) -"))).unwrap_or_else(|| panic!("{name}({k}) in {out}"));
            // The deck's form: a coefficient with a two-digit exponent.
            let c = line.split_whitespace().next().unwrap();
            assert!(c.parse::<f64>().is_ok() && c.rsplit_once('E').is_some_and(|(m, e)| m.len() >= 9 && e.len() == 3), "{line}");
        }
    }
    let (code, json, err) = run(&["elastodyn", "--blade", deck, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let shapes = v["shapes"].as_array().unwrap();
    assert_eq!(shapes.len(), 3);
    for s in shapes {
        let c: Vec<f64> = s["fit"]["coefficients"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert!((c.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{s}");
        assert!(s["fit"]["rms"].as_f64().unwrap() < 1e-2 && s["fit"]["condition"].as_f64().unwrap() > 1.0, "{s}");
        assert!(s["mode"].as_u64().unwrap() >= 1 && s["frequency_hz"].as_f64().unwrap() > 0.0, "{s}");
    }
    assert_eq!(shapes[0]["name"], "BldFl1Sh");
    assert_eq!(shapes[2]["family"], "lag");
    // A format it does not write is refused by the parser.
    let (code, _, err) = run(&["elastodyn", "--blade", deck, "--format", "csv"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("expected `table` or `json`"), "{err}");
}

/// The NREL 5MW ElastoDyn deck (main and blade file) in a scratch
/// directory, its blade file's shapes replaced by the stock OpenFAST
/// coefficients (NRELOffshrBsline5MW_Blade.dat as distributed with
/// OpenFAST; tests/data holds pyBmodes' patched copy).
fn stock_nrel5mw_deck(tag: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-ed-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let data = crate::root().join("tests/data/nrel5mw");
    std::fs::copy(data.join("NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"), dir.join("main.dat")).unwrap();
    let stock = [
        ("BldFl1Sh", ["0.0622", "1.7254", "-3.2452", "4.7131", "-2.2555"]),
        ("BldFl2Sh", ["-0.5809", "1.2067", "-15.5349", "29.7347", "-13.8255"]),
        ("BldEdgSh", ["0.3627", "2.5337", "-3.5772", "2.376", "-0.6952"]),
    ];
    let text = std::fs::read_to_string(data.join("NRELOffshrBsline5MW_Blade.dat")).unwrap();
    let lines: Vec<String> = text
        .lines()
        .map(|l| {
            for (name, c) in &stock {
                for (k, v) in c.iter().enumerate() {
                    if l.contains(&format!("{name}({}) -", k + 2)) {
                        return format!("    {v}   {}", l.trim_start().split_once(' ').unwrap().1.trim_start());
                    }
                }
            }
            l.to_string()
        })
        .collect();
    std::fs::write(dir.join("NRELOffshrBsline5MW_Blade.dat"), lines.join("\n") + "\n").unwrap();
    (dir.join("main.dat"), dir.join("NRELOffshrBsline5MW_Blade.dat"))
}

#[test]
fn elastodyn_checks_and_patches_a_deck() {
    let (main, blade) = stock_nrel5mw_deck("check");
    let (m, b) = (main.to_str().unwrap(), blade.to_str().unwrap());
    let ignore: [&str; 0] = [];
    let args =
        |extra: &[&str]| -> Vec<String> { ["elastodyn", "--blade", m].iter().chain(&ignore).chain(extra).map(|s| s.to_string()).collect() };
    let run_s = |v: Vec<String>| run(&v.iter().map(String::as_str).collect::<Vec<_>>());
    let (code, json, err) = run_s(args(&["--check", b, "--format", "json"]));
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let check = v["check"].as_array().unwrap();
    // pyBmodes 1.19.1's validator on the stock deck
    // (`pybmodes/_examples/reference_decks/nrel5mw_land/before_patch.txt`)
    // gives file RMS 0.0018, 0.0087, 0.0006 at its FE nodes; this RMS is
    // over the span (module docs of elastodyn::fit), on the untwisted
    // blade: the same figures within 35 %, each well above the fit's own.
    for (c, pyb) in check.iter().zip([0.0018, 0.0087, 0.0006]) {
        let (rms, fit) = (c["rms"].as_f64().unwrap(), c["fit_rms"].as_f64().unwrap());
        assert!((rms / pyb - 1.0).abs() < 0.35 && rms > 2.0 * fit, "{c}");
    }
    assert!((check[1]["sum"].as_f64().unwrap() - 1.0001).abs() < 1e-9, "{}", check[1]);
    // Patch the deck's own blade file: only the 15 values change.
    let before = std::fs::read_to_string(&blade).unwrap();
    let main_before = std::fs::read(&main).unwrap();
    let (code, _, err) = run_s(args(&["--patch", b]));
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("patched") && err.contains("15 coefficient lines"), "{err}");
    let after = std::fs::read_to_string(&blade).unwrap();
    assert_eq!(std::fs::read(&main).unwrap(), main_before, "the main file is not written");
    let (la, lb): (Vec<&str>, Vec<&str>) = (before.lines().collect(), after.lines().collect());
    assert_eq!(la.len(), lb.len());
    let changed: Vec<usize> = (0..la.len()).filter(|&i| la[i] != lb[i]).collect();
    assert_eq!(changed.len(), 15, "{changed:?}");
    for &i in &changed {
        assert_eq!(la[i].split_whitespace().skip(1).collect::<Vec<_>>(), lb[i].split_whitespace().skip(1).collect::<Vec<_>>());
    }
    // Checked again, the file's polynomials are the fit's (to its 8
    // significant digits).
    let (_, json, _) = run_s(args(&["--check", b, "--format", "json"]));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    for (c, s) in v["check"].as_array().unwrap().iter().zip(v["shapes"].as_array().unwrap()) {
        assert!((c["rms"].as_f64().unwrap() - s["fit"]["rms"].as_f64().unwrap()).abs() < 1e-7, "{c} {s}");
        // Σc = 1 to the rounding of 8 significant digits per coefficient.
        let rounding: f64 =
            c["coefficients"].as_array().unwrap().iter().map(|x| 0.5 * 10f64.powf(x.as_f64().unwrap().abs().log10().floor() - 7.0)).sum();
        assert!((c["sum"].as_f64().unwrap() - 1.0).abs() <= rounding, "{c}");
    }
    // A file without the lines is refused, located, and left as it was.
    std::fs::write(&blade, before.replace("BldEdgSh(4)", "BldEdgSh(7)")).unwrap();
    let broken = std::fs::read(&blade).unwrap();
    let (code, _, err) = run_s(args(&["--patch", b]));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains(&format!("{b}:79: `BldEdgSh(7)`")), "{err}");
    assert_eq!(std::fs::read(&blade).unwrap(), broken);
}

#[test]
fn shapes_normalize_and_report_the_modal_mass() {
    // The paper's blade at rest, clamped: flap mode 1 at unit tip has the
    // uniform beam's modal mass m L / 4.
    let base = [
        "shapes",
        "--blade",
        "examples/blades/paper_0rpm.toml",
        "--aux",
        "examples/constraints/cantilever.aux",
        "--mode",
        "1",
        "--format",
        "json",
    ];
    let get = |how: &str| -> serde_json::Value {
        let (code, out, err) = run(&[&base[..], &["--normalize", how]].concat());
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let tip = get("tip");
    assert_eq!(tip["mode"]["dominant"], "flap");
    let w = tip["columns"]["w_re_m"].as_array().unwrap();
    assert!((w.last().unwrap().as_f64().unwrap() - 1.0).abs() < 1e-14, "{w:?}");
    let mm = tip["modal_mass"].as_f64().unwrap();
    assert!((mm / (14.341 * 7.4676 / 4.0) - 1.0).abs() < 1e-6, "{mm}");
    assert!(tip["normalisation"].as_str().unwrap().contains("at the tip"));
    assert!((get("mass")["modal_mass"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    // The first cantilever mode carries 61.31 % of the mass (the uniform
    // beam's textbook figure), whatever the scaling.
    let total = 14.341 * 7.4676;
    for t in [&tip, &get("mass")] {
        let e = t["participation"]["effective_mass"]["flap"].as_f64().unwrap();
        assert!((e / total - 0.6131).abs() < 1e-4, "{e}");
    }
    let (code, _, err) = run(&[&base[..], &["--normalize", "bogus"]].concat());
    assert_eq!(code, 1, "{err}");
}

#[test]
fn shapes_at_a_joint_name_the_side_of_each_row() {
    // The outboard flap hinge at 0.3 L: its station twice, inboard then
    // outboard, named in a `side` column after x (CSV) and a `side` list
    // (JSON); w is continuous across the hinge and its slope jumps.
    let args = ["shapes", "--aux", "examples/constraints/outboard_hinge.aux", "--set", "k_h=1000", "--mode", "2", "--points", "5"];
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    let head: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(&head[..3], ["x_m", "side", "v_re_m"]);
    let (iw, islope) = (head.iter().position(|h| *h == "w_re_m").unwrap(), head.iter().position(|h| *h == "dw_dx_re_rad").unwrap());
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect()).collect();
    let at: Vec<&Vec<&str>> = rows.iter().filter(|r| !r[1].is_empty()).collect();
    assert_eq!(at.iter().map(|r| r[1]).collect::<Vec<_>>(), ["inboard", "outboard"]);
    assert_eq!(at[0][0], at[1][0]);
    assert!((at[0][0].parse::<f64>().unwrap() - 0.3 * 7.4676).abs() < 1e-9, "{}", at[0][0]);
    let num = |r: &Vec<&str>, i: usize| r[i].parse::<f64>().unwrap();
    assert!((num(at[0], iw) - num(at[1], iw)).abs() <= 1e-12 * num(at[0], iw).abs().max(1e-12), "w is continuous");
    assert!((num(at[0], islope) - num(at[1], islope)).abs() > 1e-3 * num(at[0], islope).abs(), "the slope jumps");
    assert_eq!(rows.len(), 7);
    let (code, out, err) = run(&[&args[..], &["--format", "json"]].concat());
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let side: Vec<&str> = j["side"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(side, rows.iter().map(|r| r[1]).collect::<Vec<_>>());
    // No joint, no column.
    let (_, out, _) = run(&["shapes", "--aux", "examples/constraints/cantilever.aux", "--mode", "1", "--points", "3"]);
    assert!(out.starts_with("x_m,v_re_m,"), "{out}");
}

#[test]
fn sweep_levels_draw_a_towers_modes_on_a_campbell_diagram() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-levels-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (code, json, err) = run(&["modes", "--blade", "tests/data/towers/01_nrel5mw_land_tower.bmi", "--count", "3", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let levels = dir.join("tower.json");
    std::fs::write(&levels, json).unwrap();
    let svg = dir.join("campbell.svg");
    let campbell = |levels: &std::path::Path| {
        let (svg, levels) = (svg.to_str().unwrap(), levels.to_str().unwrap());
        run(&[
            "sweep",
            "--aux",
            "examples/constraints/delta3_hinge.aux",
            "--vary",
            "rotor_speed_rpm=lin:0:400:3",
            "--plot",
            svg,
            "--levels",
            levels,
        ])
    };
    let (code, _, err) = campbell(&levels);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    // The round tower's first pair shares one label; its legend entry.
    assert!(text.contains("tower side-side 1, fore-aft 1 (") || text.contains("tower fore-aft 1, side-side 1 ("), "{text}");
    assert!(text.contains("tower modes"), "no legend entry");
    // Not such a JSON: refused before anything is solved, exit 1.
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"points\": []}").unwrap();
    let (code, _, err) = campbell(&bad);
    assert_eq!(code, 1);
    assert!(err.contains("--levels") && err.contains("no `modes` list"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sweep_reports_its_accuracy_and_takes_coordinates() {
    let d = "examples/constraints/cantilever.aux";
    let vary = "rotor_speed_rpm=lin:0:286:5";
    // The default five per series: the estimate at the checked points, a
    // warning above 1e-4.
    let (code, _, err) = run(&["sweep", "--aux", d, "--vary", vary, "--count", "6"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: ") && err.contains("at 5 coordinates per series, checked at the grid's corners and centre (3 points)"),
        "{err}"
    );
    // A fixed count is used as given; auto grows it to the tolerance.
    let (code, csv, err) = run(&["sweep", "--aux", d, "--vary", vary, "--count", "6", "--coordinates", "12"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("at 12 coordinates per series") && csv.lines().count() == 1 + 5 * 6, "{err}");
    let (code, _, err) = run(&["sweep", "--aux", d, "--vary", vary, "--count", "6", "--coordinates", "auto", "--tol", "1e-6"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("note: ") && err.contains("within 1e-6 as asked") && !err.contains("warning"), "{err}");
    let (code, _, err) = run(&["sweep", "--aux", d, "--vary", vary, "--tol", "1e-6"]);
    assert_eq!(code, 1);
    assert!(err.contains("--tol is the target of --coordinates auto"), "{err}");
    // Without --count, auto keeps the default 12 modes of the grown series
    // (not all of them), and says which mode is the worst.
    let (code, csv, err) =
        run(&["sweep", "--aux", "examples/constraints/delta3_hinge.aux", "--vary", "rotor_speed_rpm=lin:0:400:5", "--coordinates", "auto"]);
    assert_eq!(code, 0, "{err}");
    assert!(csv.lines().count() == 1 + 5 * 12 && err.contains("keeping the lowest 12") && err.contains("within 1e-4"), "{err}");
    assert!(err.contains(", mode 4 (21.55"), "{err}");
    // Shards run at different series are not one sweep: merge names it.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-sweep-coords-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    for (shard, k, out) in [("0/2", "10", &a), ("1/2", "12", &b)] {
        let (code, _, err) =
            run(&["sweep", "--aux", d, "--vary", vary, "--coordinates", k, "--shard", shard, "--out", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) = run(&["merge", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("`coordinates`: 10 against 12"), "{err}");
}
