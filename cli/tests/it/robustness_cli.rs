//! Bad input and degenerate condition sets through the `auxblade` binary:
//! exit codes (0 success, 1 user input, 2 internal), messages that name the
//! conditions by file:line:col, warnings for what is accepted but suspect,
//! and never a Rust panic message or backtrace.

use std::path::PathBuf;
use std::process::Command;

/// Run the binary with a backtrace requested, so that a panic would show one.
fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_auxblade"))
        .current_dir(crate::root())
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("run auxblade");
    let (code, stdout, stderr) = (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    );
    assert!([0, 1, 2, 3].contains(&code), "exit code {code}: {stderr}");
    for bad in ["panicked", "stack backtrace", "RUST_BACKTRACE", "overflowed its stack", "thread 'main'"] {
        assert!(!stderr.contains(bad) && !stdout.contains(bad), "`{bad}` reached the user: {stderr}");
    }
    (code, stdout, stderr)
}

fn dir() -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-robust-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Write `text` to a fresh file named `name` and return its path.
fn file(name: &str, text: &str) -> String {
    let p = dir().join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn modes(aux: &str, extra: &[&str]) -> (i32, String, String) {
    let mut a = vec!["modes", "--aux", aux];
    a.extend_from_slice(extra);
    run(&a)
}

// ------------------------------------------------------------ exit codes

#[test]
fn success_is_0_and_user_errors_are_1() {
    let (code, out, _) = modes("examples/constraints/articulated.aux", &["--count", "2"]);
    assert_eq!(code, 0);
    assert_eq!(out.lines().count(), 6, "{out}");
    // Syntax error, unknown file, bad option value, bad `--set`.
    let bad = file("syntax.aux", "at x = 0:\n  w' = = 0\n");
    assert_eq!(modes(&bad, &[]).0, 1);
    assert_eq!(modes("no/such.aux", &[]).0, 1);
    assert_eq!(modes("examples/constraints/articulated.aux", &["--set", "k_beta"]).0, 1);
    assert_eq!(run(&["modes", "--aux"]).0, 1, "usage errors are user-input errors");
}

#[test]
fn deep_nesting_and_huge_input_through_the_binary() {
    let deep = file("deep.aux", &format!("at x = 0:\n  w = {}1\n", "(".repeat(200_000)));
    let (code, _, err) = run(&["check", &deep]);
    assert_eq!(code, 1);
    assert!(err.contains("deep.aux:2:207: expression nested more than 200 levels deep"), "{err}");
    assert!(err.contains("aux::nesting_limit"), "{err}");
    let plus = file("plus.aux", &format!("at x = 0:\n  w = {}1\n", "+".repeat(200_000)));
    let (code, _, err) = run(&["check", &plus]);
    assert_eq!(code, 1);
    assert!(err.contains("nested more than 200 levels"), "{err}");
    // Binary junk.
    let junk = dir().join("junk.aux");
    std::fs::write(&junk, [0xffu8, 0xfe, 0, 1, 2, b'(', 0x80, b'\n']).unwrap();
    let (code, _, err) = run(&["check", junk.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("junk.aux"), "{err}");
}

#[test]
fn twenty_thousand_errors_are_summarised_not_all_rendered() {
    let mut s = String::new();
    for i in 0..5_000 {
        s.push_str(&format!("param alpha{i} = 1\n"));
    }
    s.push_str("at x = 0:\n");
    for i in 0..20_000 {
        s.push_str(&format!("  w' * beta{i} = 0\n"));
    }
    let f = file("manyerr.aux", &s);
    let (code, _, err) = run(&["check", &f]);
    assert_eq!(code, 1);
    assert!(err.contains("manyerr.aux:5002:8: unknown name `beta0`"), "{}", &err[..err.len().min(2000)]);
    assert!(err.contains("manyerr.aux: 19950 more error(s) not shown (20000 in all)"), "{}", &err[err.len().saturating_sub(500)..]);
    assert_eq!(err.matches("unknown name `beta").count(), 50);
}

// -------------------------------------------------- degenerate condition sets

#[test]
fn the_same_condition_twice_names_both_lines() {
    let f = file("twice.aux", "at x = 0:\n  v' = 0\n  w' = 0\n  w' = 0   # again\n");
    let (code, _, err) = modes(&f, &[]);
    assert_eq!(code, 1);
    assert!(err.contains("the conditions are linearly dependent (rank 2 of 3 rows, tolerance 1e-10 relative)"), "{err}");
    assert!(err.contains("twice.aux:3:3: w' = 0"), "{err}");
    assert!(err.contains("twice.aux:4:3: w' = 0"), "{err}");
    assert!(!err.contains("twice.aux:2:3"), "v' = 0 is independent: {err}");
}

#[test]
fn delta3_zero_with_phi_zero_names_the_two_dependent_conditions() {
    let f = file("dep.aux", "param d3 = 0 deg\nat x = 0:\n  w' = 0\n  w'*sin(d3) - phi*cos(d3) = 0\n  phi = 0\n");
    let (code, _, err) = modes(&f, &[]);
    assert_eq!(code, 1);
    assert!(err.contains("dep.aux:4:3: w'*sin(d3) - phi*cos(d3) = 0"), "{err}");
    assert!(err.contains("dep.aux:5:3: phi = 0"), "{err}");
    assert!(!err.contains("dep.aux:3:3"), "w' = 0 is not involved: {err}");
    // Without `phi = 0` the δ3 hinge is fine at δ3 = 0.
    let g = file("dep_ok.aux", "param d3 = 0 deg\nat x = 0:\n  v' = 0\n  w'*sin(d3) - phi*cos(d3) = 0\n");
    assert_eq!(modes(&g, &[]).0, 0);
}

#[test]
fn rows_the_basis_satisfies_are_dropped_with_a_warning() {
    let f = file("basis.aux", "at x = 0:\n  w = 0\n  v = 0\n  phi = 0\n");
    let (code, out, err) = modes(&f, &["--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: ")
            && err.contains("basis.aux:2:3: `w = 0` is satisfied by the basis (its row of [R1 R2] is zero) and was dropped"),
        "{err}"
    );
    assert!(err.contains("basis.aux:3:3: `v = 0` is satisfied by the basis"), "{err}");
    assert!(!err.contains("basis.aux:4:3"), "phi(0) = 0 is a real condition: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["constraints"], 1, "only phi = 0 remains");
    // A condition whose coefficients vanish at the bound parameters.
    let g = file("zero.aux", "param a = 0\nat x = 0:\n  v' = 0\n  a*w' = 0\n");
    let (code, _, err) = modes(&g, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("zero.aux:4:3: `a*w' = 0` has all coefficients zero at these parameter values and was dropped"), "{err}");
}

#[test]
fn too_many_conditions_is_an_error() {
    let mut s = String::new();
    for i in 0..15 {
        s.push_str(&format!("at x = {}:\n  w = 0\n", 0.5 + 0.4 * i as f64));
    }
    let f = file("many.aux", &s);
    let (code, _, err) = modes(&f, &[]);
    assert_eq!(code, 1);
    assert!(
        err.contains("15 constraints for 15 generalized coordinates: there must be fewer conditions than coordinates (Nλ < N)"),
        "{err}"
    );
}

#[test]
fn singular_pencil_is_detected_and_explained() {
    // φ(0) = 0 and its time derivative: the two multipliers are indeterminate.
    let f = file("sing.aux", "at x = 0:\n  phi = 0\n  dot(phi) = 0\n");
    let (code, out, err) = modes(&f, &[]);
    assert_eq!(code, 1, "{out}");
    assert!(err.contains("the pencil sE + F of Eq. (28) is singular for every s"), "{err}");
    assert!(err.contains("constraint reactions (Lagrange multipliers) are indeterminate"), "{err}");
    let (code, _, err) = modes(&f, &["--method", "pencil"]);
    assert_eq!(code, 1);
    assert!(err.contains("singular for every s"), "{err}");
}

#[test]
fn negative_mass_names_the_family() {
    let f = file("negm.aux", "at x = 7.4676:\n  mass -1e6 on w\n");
    let (code, _, err) = modes(&f, &[]);
    assert_eq!(code, 1);
    assert!(err.contains("negm.aux:2:3: `mass -1e6 on w`: negative mass rate (-1e6) may destabilise the blade"), "{err}");
    assert!(err.contains("not positive definite") && err.contains("negative-mass motion, mostly flap"), "{err}");
    assert!(err.contains("check `mass` loads on w"), "{err}");
}

// ------------------------------------------------------------ non-finite

#[test]
fn non_finite_coefficient_station_and_parameter_are_errors_naming_the_condition() {
    // Coefficient: ln(0) = -inf.
    let f = file("coef.aux", "param a = 1\nat x = 0:\n  v' = 0\n  w' * ln(a - 1) = 0\n");
    let (code, _, err) = modes(&f, &[]);
    assert_eq!(code, 1);
    // (miette wraps the heading at 100 columns.)
    assert!(err.contains("coef.aux:4:3: the coefficient of w'") && err.contains("not finite (-inf)"), "{err}");
    // Station: sqrt of a negative number.
    let f = file("station.aux", "param a = 1\nat x = sqrt(a - 2):\n  w' = 0\n");
    let (code, _, err) = modes(&f, &[]);
    assert_eq!(code, 1);
    assert!(err.contains("station.aux:3:3: the station x of `w' = 0`") && err.contains("not finite (NaN)"), "{err}");
    let f = file("outside.aux", "at x = 2*L:\n  w' = 0\n");
    let (code, _, err) = modes(&f, &[]);
    assert_eq!(code, 1);
    assert!(err.contains("outside.aux:2:3: station x = 14.9352 of `w' = 0`") && err.contains("blade [0, 7.4676]"), "{err}");
    // Parameter: a value that overflows, NaN from an expression.
    let (code, _, err) = modes("examples/constraints/articulated.aux", &["--set", "k_beta=1e400"]);
    assert_eq!(code, 1);
    assert!(err.contains("`--set k_beta=1e400`") && err.contains("overflows a 64-bit float"), "{err}");
    let (code, _, err) = modes("examples/constraints/articulated.aux", &["--set", "k_beta=sqrt(0-1)"]);
    assert_eq!(code, 1);
    assert!(err.contains("`--set k_beta=sqrt(0-1)`") && err.contains("not finite"), "{err}");
    // Division by zero in a condition.
    let f = file("div.aux", "param a = 0\nat x = 0:\n  w' / a = 0\n");
    let (code, _, err) = modes(&f, &[]);
    assert_eq!(code, 1);
    assert!(err.contains("div.aux:3:3:") && err.contains("finite (inf)"), "{err}");
}

// ------------------------------------------------------ files and options

#[test]
fn negative_springs_are_allowed_but_warned_about() {
    let (code, out, err) = modes("examples/constraints/articulated.aux", &["--set", "k_beta=-5", "--count", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.is_empty());
    assert!(err.contains("articulated.aux:15:3: `spring k_beta on w'`: negative spring rate (-5) may destabilise the blade"), "{err}");
    let f = file("negk.aux", "at x = 0:\n  v' = 0\n  spring -1e3 on w'; damper -2 on phi\n  M_eta - 1e3*w' = 0\n  M_x = 0\n");
    let (code, _, err) = modes(&f, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("negk.aux:3:3: `spring -1e3 on w'`: negative spring rate (-1000) may destabilise the blade"), "{err}");
    assert!(err.contains("`damper -2 on phi`: negative damper rate (-2) may destabilise the blade"), "{err}");
    // Positive rates are not warned about.
    let (_, _, err) = modes("examples/constraints/articulated.aux", &["--count", "1"]);
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn set_with_an_unknown_unit_or_name_is_an_error() {
    let (code, _, err) = modes("examples/constraints/delta3_hinge.aux", &["--set", "d3=45grad"]);
    assert_eq!(code, 1);
    assert!(err.contains("`--set d3=45grad`: `45grad` is not a value") && err.contains("(units: deg, rad)"), "{err}");
    let (code, _, err) = modes("examples/constraints/delta3_hinge.aux", &["--set", "delta3=45deg"]);
    assert_eq!(code, 1);
    assert!(err.contains("no parameter `delta3` is declared"), "{err}");
}

#[test]
fn blade_toml_errors_carry_line_col_and_key_path() {
    let base = std::fs::read_to_string(crate::root().join("examples/blades/paper.toml")).unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        ("nan.toml", base.replace("mass = 14.341", "mass = nan"), "key `section.mass`"),
        ("inf.toml", base.replace("length = 7.4676", "length = inf"), "key `length`"),
        ("negative.toml", base.replace("flap_stiffness = 8.3225e4", "flap_stiffness = -8.3225e4"), "key `section.flap_stiffness`"),
        ("count.toml", base.replace("flap = 5", "flap = -5"), "key `coordinates.flap`"),
        ("syntax.toml", base.replace("mass = 14.341", "mass = = 14.341"), ".toml:"),
        ("unknown.toml", base.replace("mass = 14.341", "mass = 14.341\nmas = 1"), "key `section.mas`"),
    ];
    for (name, text, want) in cases {
        let f = file(name, &text);
        let (code, _, err) = modes("examples/constraints/articulated.aux", &["--blade", &f]);
        assert_eq!(code, 1, "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
        // `FILE:LINE:COL:` in the heading.
        let head = err.lines().find(|l| l.contains(name)).unwrap_or_else(|| panic!("{name}: {err}"));
        let after = &head[head.find(name).unwrap() + name.len()..];
        let mut it = after.trim_start_matches(':').split(':');
        let (l, c) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
        assert!(l.parse::<usize>().is_ok() && c.parse::<usize>().is_ok(), "{name}: no line:col in {head}");
    }
}

#[test]
fn plots_are_written_atomically() {
    let d = dir().join("plots");
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let svg = d.join("mode.svg");
    let (code, _, err) =
        run(&["shapes", "--aux", "examples/constraints/articulated.aux", "--mode", "1", "--points", "5", "--plot", svg.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names, vec!["mode.svg".to_string()], "temporary files left behind");
    // Into a directory that does not exist: an output error (exit 3) that
    // names the path, nothing written.
    let bad = d.join("missing").join("mode.svg");
    let (code, _, err) = run(&["shapes", "--aux", "examples/constraints/articulated.aux", "--mode", "1", "--plot", bad.to_str().unwrap()]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains(&format!("cannot write `{}`", bad.display())), "{err}");
    let names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names, vec!["mode.svg".to_string()]);
}

/// Run with stdout sent to `stdout` (a file or a device).
fn run_to(args: &[&str], stdout: std::fs::File) -> (i32, String) {
    let out =
        Command::new(env!("CARGO_BIN_EXE_auxblade")).current_dir(crate::root()).args(args).stdout(stdout).output().expect("run auxblade");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_full_disk_is_an_output_error_with_exit_code_3() {
    if !std::path::Path::new("/dev/full").exists() {
        eprintln!("no /dev/full on this machine: skipped");
        return;
    }
    let d3 = "examples/constraints/delta3_hinge.aux";
    // Stdout on a full disk: modes, shapes and check fail loudly.
    for args in [
        vec!["modes", "--aux", d3],
        vec!["shapes", "--aux", d3, "--mode", "1"],
        vec!["check", d3],
        vec!["sweep", "--aux", d3, "--vary", "d3=lin:0:1:3"],
    ] {
        let (code, err) = run_to(&args, std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap());
        assert_eq!(code, 3, "{args:?}: {err}");
        assert!(err.contains("cannot write `standard output`: No space left on device"), "{args:?}: {err}");
    }
    // --out and --plot on a device are written, never replaced.
    for args in [
        vec!["sweep", "--aux", d3, "--vary", "d3=lin:0:1:3", "--out", "/dev/full"],
        vec!["sweep", "--aux", d3, "--vary", "d3=lin:0:1:3", "--format", "json", "--out", "/dev/full"],
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 3, "{args:?}: {err}");
        assert!(err.contains("cannot write `/dev/full`: No space left on device"), "{args:?}: {err}");
    }
    // A plot path without a plot extension is refused before any work.
    let (code, _, err) = run(&["shapes", "--aux", d3, "--mode", "1", "--plot", "/dev/full"]);
    assert_eq!(code, 1, "{err}");
    assert!(!std::fs::metadata("/dev/full").unwrap().is_file(), "/dev/full was replaced by a file");
}

#[cfg(unix)]
#[test]
fn outputs_write_through_symlinks_keep_permissions_and_accept_dash() {
    use std::os::unix::fs::{symlink, PermissionsExt};
    let d = dir().join("links");
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let d3 = "examples/constraints/delta3_hinge.aux";
    for (format, name) in [("csv", "s.csv"), ("json", "s.json")] {
        let target = d.join(name);
        std::fs::write(&target, "old").unwrap();
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o600)).unwrap();
        let link = d.join(format!("link-{name}"));
        symlink(&target, &link).unwrap();
        let (code, _, err) = run(&["sweep", "--aux", d3, "--vary", "d3=lin:0:1:2", "--format", format, "--out", link.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "{format}: the link was replaced");
        let text = std::fs::read_to_string(&target).unwrap();
        assert!(text.starts_with(if format == "csv" { "d3_deg," } else { "{" }), "{format}: the target was not written: {text}");
        assert_eq!(std::fs::metadata(&target).unwrap().permissions().mode() & 0o777, 0o600, "{format}: permissions changed");
    }
    // `-` is standard output.
    let (code, out, err) = run(&["sweep", "--aux", d3, "--vary", "d3=lin:0:1:2", "--out", "-"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("d3_deg,point,mode"), "{out}");
    let names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names.len(), 4, "temporary files left behind: {names:?}");
}

#[test]
fn sweeps_check_everything_before_the_first_solve() {
    let d3 = "examples/constraints/delta3_hinge.aux";
    let d = dir().join("prechecks");
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let pdf = d.join("f.pdf");
    for (args, needle) in [
        (vec!["--vary", "d3=lin:0:1:3", "--plot", pdf.to_str().unwrap()], "the plot format comes from the extension, `.svg` or `.png`"),
        (vec!["--vary", "d3=lin:0:1:3", "--set", "d3=0.2"], "--set d3=0.2 and --vary d3=lin:0:1:3 both give `d3`"),
        (vec!["--vary", "d3=lin:0:1:1e3.5"], "the point count N must be a whole number"),
        (vec!["--vary", "d3=list:0,1", "--count", "0"], "0 is less than 1"),
        (vec!["--vary", "d3=list:0,1", "--threads", "0"], "0 is less than 1"),
    ] {
        let mut all = vec!["sweep", "--aux", d3];
        all.extend(&args);
        let (code, out, err) = run(&all);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(out.is_empty() && err.contains(needle), "{args:?}: {err}");
    }
    assert!(std::fs::read_dir(&d).unwrap().next().is_none(), "a refused sweep wrote a file");
    // `1e3` is a whole number; 10000 threads on 3 points start 3.
    let (code, out, err) = run(&["sweep", "--aux", d3, "--vary", "d3=lin:0:1:1e3", "--count", "1", "--threads", "10000", "--no-track"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 1001);
    let (code, _, err) = run(&["shapes", "--aux", d3, "--mode", "1", "--points", "0"]);
    assert_eq!(code, 1);
    assert!(err.contains("0 is less than 2"), "{err}");
}

#[test]
fn a_rotary_inertia_at_the_free_tip_is_warned_about() {
    // The basis cannot carry a tip moment, so these modes converge
    // as ~1/N and their error estimate is too small: say so.
    let aux = file("disk.aux", "param j = 1.1e-3\nat x = 0:\n  v' = 0; w' = 0; phi = 0\nat x = L:\n  mass j on phi\n  mass 2 on w\n");
    let (code, _, err) = run(&["modes", "--aux", &aux, "--count", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("disk.aux:5:3: `mass j on phi` puts a rotary inertia at the free tip"), "{err}");
    assert_eq!(err.matches("rotary inertia at the free tip").count(), 1, "a mass on w is not a rotary inertia: {err}");
    // Not at the tip, or zero: no warning.
    let aux =
        file("mid.aux", "param j = 0\nat x = 0:\n  v' = 0; w' = 0; phi = 0\nat x = L:\n  mass j on phi\nat x = L/2:\n  mass 1e-3 on phi\n");
    let (code, _, err) = run(&["modes", "--aux", &aux, "--count", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("rotary inertia"), "{err}");
}

#[test]
fn repeated_lints_are_shown_five_times_then_counted() {
    // 12 springs that act only as loads: five notes, then a count (a
    // generated file with 8000 such springs printed 8000 notes).
    let mut text = String::from("at x = 0:\n  v' = 0; w' = 0; phi = 0\n");
    for i in 1..=12 {
        text.push_str(&format!("at x = {}:\n  spring 10 on w\n", 0.5 * i as f64));
    }
    let aux = file("many_lints.aux", &text);
    let (code, _, err) = run(&["modes", "--aux", &aux, "--count", "1"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(err.matches("acts only as a load").count(), 5, "{err}");
    assert!(err.contains("note: ") && err.contains("… and 7 more like the 5 above"), "{err}");
}

#[test]
fn sweep_errors_are_located_like_modes_errors_and_name_the_point() {
    // A sweep point that cannot be assembled gets the same
    // underlined, located diagnostic as `modes`, plus the point and its values.
    let aux = file("tan90.aux", "param d3 = 30 deg\nat x = 0:\n  v' = 0\n  w'*tan(d3) - phi = 0\n");
    let (code, modes_out, modes_err) = run(&["modes", "--aux", &aux, "--set", "d3=90deg"]);
    assert_eq!(code, 1, "{modes_err}");
    assert!(modes_out.is_empty());
    let (code, out, err) = run(&["sweep", "--aux", &aux, "--vary", "d3=list:0deg,45deg,90deg", "--no-track"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("tan90.aux:4:3: point 2 (d3 = 90 deg): the coefficient of w' of `w'*tan(d3) - phi = 0` is not finite"), "{err}");
    // The same snippet and help as `modes` shows.
    for line in ["4 │   w'*tan(d3) - phi = 0", "╰── this condition", "help: multiply the condition through by the cosine"] {
        assert!(err.contains(line) && modes_err.contains(line), "`{line}` in both:\nsweep: {err}\nmodes: {modes_err}");
    }
    // The points before it were written (CSV streams), whole.
    assert!(out.starts_with("d3_deg,point,"), "{out}");
    assert!(out.lines().skip(1).all(|l| l.starts_with("0.0,0,") || l.starts_with("45.0,1,")), "{out}");
}

#[test]
fn extreme_blade_values_and_stations_get_located_errors_with_their_own_codes() {
    let blade = std::fs::read_to_string(crate::root().join("examples/blades/paper_0rpm.toml")).unwrap();
    for (key, line_start, value) in
        [("length", "length =", "1e-300"), ("section.mass", "mass =", "1e-300"), ("length", "length =", "1e300")]
    {
        let text: String = blade
            .lines()
            .map(|l| if l.trim_start().starts_with(line_start) { format!("{line_start} {value}") } else { l.to_string() })
            .collect::<Vec<_>>()
            .join("\n");
        let path = file(&format!("extreme-{}-{value}.toml", key.replace('.', "_")), &text);
        let (code, _, err) = run(&["modes", "--aux", "examples/constraints/delta3_hinge.aux", "--blade", &path]);
        assert_eq!(code, 1, "{key} = {value}: {err}");
        assert!(err.contains("blade::file"), "{key}: {err}");
        assert!(err.contains(&format!("key `{key}`: {value}")), "{key}: {err}");
        assert!(err.contains("is outside the range auxblade resolves (1e-20 … 1e20 in SI units)"), "{key}: {err}");
    }
    let outside = file("outside.aux", "at x = 2*L:\n  w' = 0\n");
    let (code, _, err) = run(&["modes", "--aux", &outside]);
    assert_eq!(code, 1);
    assert!(err.contains("aux::station") && err.contains("is outside the blade"), "{err}");
}

#[test]
fn a_bom_is_accepted_and_nul_bytes_and_huge_identifiers_get_short_escaped_messages() {
    let bom = file("bom.aux", "\u{feff}at x = 0:\n  v' = 0\n");
    let (code, _, err) = run(&["check", &bom]);
    assert_eq!(code, 0, "{err}");
    let nul = file("nul.aux", "at x = 0:\n  v' = 0\0\n");
    let (code, _, err) = run(&["check", &nul]);
    assert_eq!(code, 1);
    assert!(err.contains("nul.aux:2:9: syntax error") && err.contains("found `\\0`") && !err.contains('\0'), "{err}");
    let big = file("big.aux", &format!("at x = 0:\n  {} = 0\n", "a".repeat(3_000_000)));
    let (code, _, err) = run(&["check", &big]);
    assert_eq!(code, 1);
    assert!(err.len() < 4000, "{} bytes of stderr", err.len());
    assert!(err.contains("unknown name `aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa… (3000000 characters)`"), "{err}");
}

#[test]
fn a_spring_in_only_one_place_is_linted() {
    let nat = file("nat.aux", "param k_theta = 67787\nat x = 0:\n  v' = 0\n  w' = 0\n  M_x - k_theta*phi = 0\n");
    let (code, _, err) = run(&["modes", "--aux", &nat, "--count", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("nat.aux:5:3: `M_x - k_theta*phi = 0` holds a spring term on phi (rate 67787) but no `spring … on phi` acts at x = 0: a spring only in its natural condition gives wrong physics"),
        "{err}"
    );
    assert!(err.contains("end the line with `# allow(natural-only)`"), "{err}");
    let allowed =
        file("nat_ok.aux", "param k_theta = 67787\nat x = 0:\n  v' = 0\n  w' = 0\n  M_x - k_theta*phi = 0  # allow(natural-only)\n");
    let (_, _, err) = run(&["modes", "--aux", &allowed, "--count", "1"]);
    assert!(!err.contains("natural condition"), "{err}");
    let rates = file("rates.aux", "param k = 67787\nat x = 0:\n  spring 2*k on phi\n  M_x - k*phi = 0\n  v' = 0\n  w' = 0\n");
    let (_, _, err) = run(&["modes", "--aux", &rates, "--count", "1"]);
    assert!(
        err.contains("rates.aux:4:3: `M_x - k*phi = 0` holds a spring rate 67787 on phi, but `spring 2*k on phi`")
            && err.contains("rates.aux:3:3) has rate 1.35574e5"),
        "{err}"
    );
    let load = file("load.aux", "at x = 0:\n  spring 1e4 on phi\n  v' = 0\n  w' = 0\n");
    let (_, _, err) = run(&["modes", "--aux", &load, "--count", "1"]);
    assert!(err.contains("note: ") && err.contains("load.aux:2:3: `spring 1e4 on phi` acts only as a load"), "{err}");
    // Table 1's form (both places) and the δ3 hinge: no lint.
    for f in ["examples/constraints/table1.aux", "examples/constraints/articulated.aux", "examples/constraints/delta3_hinge.aux"] {
        let (_, _, err) =
            run(&["modes", "--aux", f, "--set", if f.contains("delta3") { "d3=30" } else { "k_theta=67787" }, "--count", "1"]);
        assert!(!err.contains("natural condition gives") && !err.contains("acts only as a load") && !err.contains("rates"), "{f}: {err}");
    }
}

/// A natural condition whose spring term has the wrong sign against the
/// right-hand resultants (M_x = GJ·phi′, M_eta = −EI·w″) gives wrong
/// frequencies with exit 0: `check` and `modes` warn. The numbers are
/// Table 1's (114.8 rad/s, published) against what the slip gives.
#[test]
fn a_sign_slip_in_a_natural_condition_is_linted() {
    let blade = "examples/blades/paper_0rpm.toml";
    let phi = |sign: &str| format!("param k = 67787\nat x = 0:\n  v' = 0\n  w' = 0\n  spring k on phi\n  M_x {sign} k*phi = 0\n");
    let torsion_1 = |out: &str| -> f64 {
        let row = out
            .lines()
            .find(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit()) && l.contains("torsion"))
            .expect("a torsion mode");
        row.split_whitespace().nth(3).unwrap().parse().unwrap()
    };
    let slip = file("slip_phi.aux", &phi("+"));
    let (code, out, err) = run(&["modes", "--aux", &slip, "--blade", blade]);
    assert_eq!(code, 0, "{err}");
    assert!((torsion_1(&out) - 149.51).abs() < 0.01, "{out}");
    let said = "slip_phi.aux:6:3: `M_x + k*phi = 0`: the sign of phi disagrees with `spring k on phi`";
    assert!(err.contains(said) && err.contains("resists only as `M_x - k*phi = 0`"), "{err}");
    let (code, _, err) = run(&["check", &slip, "--blade", blade]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains(said), "check: {err}");
    // Written as Eq. (29d): Table 1's 114.8 rad/s, and no lint.
    let right = file("right_phi.aux", &phi("-"));
    let (_, out, err) = run(&["modes", "--aux", &right, "--blade", blade]);
    assert!((torsion_1(&out) - 114.8).abs() < 0.05, "{out}");
    assert!(!err.contains("disagrees"), "{err}");
    // The flap slope: M_eta + k*w' = 0 at the root (flap 1 at 2.0354 rad/s
    // for k = 1e4), its slip M_eta - k*w' = 0 (2.2407) warned. A root
    // spring is softer than a clamp (Rayleigh): at k = 67787 the right form
    // stays below the clamped blade's flap 1, the slip passes it.
    let w = |k: &str, sign: &str| format!("param k = {k}\nat x = 0:\n  v' = 0\n  phi = 0\n  spring k on w'\n  M_eta {sign} k*w' = 0\n");
    let flap_1 = |out: &str| -> f64 {
        let row =
            out.lines().find(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit()) && l.contains("flap")).expect("a flap mode");
        row.split_whitespace().nth(3).unwrap().parse().unwrap()
    };
    let clamped = file("clamped.aux", "at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n");
    let (_, out_clamped, _) = run(&["modes", "--aux", &clamped, "--blade", blade]);
    let (_, out, err) = run(&["modes", "--aux", &file("slip_w.aux", &w("1e4", "-")), "--blade", blade]);
    assert!((flap_1(&out) - 2.2407).abs() < 1e-3, "{out}");
    assert!(err.contains("the sign of w' disagrees") && err.contains("resists only as `M_eta + k*w' = 0`"), "{err}");
    let (_, out, err) = run(&["modes", "--aux", &file("right_w.aux", &w("1e4", "+")), "--blade", blade]);
    assert!((flap_1(&out) - 2.0354).abs() < 1e-3, "{out}");
    assert!(!err.contains("disagrees"), "{err}");
    let (_, right, _) = run(&["modes", "--aux", &file("right_w_stiff.aux", &w("67787", "+")), "--blade", blade]);
    let (_, slip, _) = run(&["modes", "--aux", &file("slip_w_stiff.aux", &w("67787", "-")), "--blade", blade]);
    assert!(flap_1(&right) < flap_1(&out_clamped) && flap_1(&slip) > flap_1(&out_clamped), "{right}\n{slip}\n{out_clamped}");
    // At the tip the outward normal turns: M_eta - k*w' = 0 is the right
    // form there, and a resisting spring can only raise flap 1 above the
    // free tip's (Rayleigh).
    let tip = |sign: &str| {
        format!("param k = 1e5\nat x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\nat x = L:\n  spring k on w'\n  M_eta {sign} k*w' = 0\n")
    };
    let out_free = out_clamped;
    let (_, out, err) = run(&["modes", "--aux", &file("tip_right.aux", &tip("-")), "--blade", blade]);
    assert!(!err.contains("disagrees"), "{err}");
    assert!(flap_1(&out) > flap_1(&out_free), "{out}\n{out_free}");
    let (_, _, err) = run(&["modes", "--aux", &file("tip_slip.aux", &tip("+")), "--blade", blade]);
    assert!(err.contains("the sign of w' disagrees") && err.contains("resists only as `M_eta - k*w' = 0`"), "{err}");
    // No example file of the project trips it.
    for f in std::fs::read_dir(crate::root().join("examples/constraints")).unwrap() {
        let f = f.unwrap().path();
        if f.extension().is_some_and(|e| e == "aux") {
            let (_, _, err) = run(&["check", f.to_str().unwrap()]);
            assert!(!err.contains("disagrees"), "{}: {err}", f.display());
        }
    }
}

/// A parameter without a unit used as an angle beyond a full turn is
/// almost surely degrees read as radians: `modes` and `check` warn; `check`
/// prints a parameter in its declared unit.
#[test]
fn a_bare_angle_over_a_turn_is_warned() {
    let sincos = std::fs::read_to_string(crate::root().join("examples/constraints/delta3_sincos.aux")).unwrap();
    assert!(sincos.contains("param d3 = 30 deg"), "{sincos}");
    let bare = file("bare_d3.aux", &sincos.replace("param d3 = 30 deg", "param d3 = 30"));
    let (code, _, err) = run(&["modes", "--aux", &bare, "--count", "3"]);
    assert_eq!(code, 0, "{err}");
    let said = "`d3` = 30 has no unit and is the argument of a trigonometric function, so it is read as 30 rad";
    assert!(err.contains(said) && err.contains("declare it `param d3 = 30 deg`"), "{err}");
    assert_eq!(err.matches(said).count(), 1, "once per parameter: {err}");
    let (_, out, err) = run(&["check", &bare]);
    assert!(err.contains(said), "{err}");
    assert!(out.contains("  param d3 = 30\n"), "{out}");
    // Declared in degrees, or a bare value within a turn: no warning; the
    // declared unit is what `check` prints.
    let (_, out, err) = run(&["check", "examples/constraints/delta3_sincos.aux"]);
    assert!(!err.contains("no unit") && out.contains("  param d3 = 30 deg\n"), "{out}{err}");
    let radians = file("rad_d3.aux", &sincos.replace("param d3 = 30 deg", "param d3 = 0.5"));
    let (_, _, err) = run(&["modes", "--aux", &radians, "--count", "3"]);
    assert!(!err.contains("no unit"), "{err}");
    // A value set on the command line is what is judged.
    let (_, _, err) = run(&["modes", "--aux", &radians, "--count", "3", "--set", "d3=45"]);
    assert!(err.contains("`d3` = 45 has no unit"), "{err}");
}

/// A step the user gave is not changed silently, and a step too coarse for
/// the mode a run starts from is warned (4.6 periods of it per step here).
#[test]
fn a_changed_or_coarse_time_step_is_said() {
    let base = [
        "simulate",
        "--aux",
        "examples/constraints/table1.aux",
        "--blade",
        "examples/blades/paper_0rpm.toml",
        "--set",
        "c_theta=100",
        "--t-end",
        "1",
        "--initial",
        "mode=5,amplitude=0.01",
    ];
    let with = |dt: &str| {
        let mut a = base.to_vec();
        a.extend(["--dt", dt]);
        run(&a)
    };
    let (code, _, err) = with("0.3");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("note: time step 0.3 s shortened to 0.25 s, so that 4 whole steps reach --t-end"), "{err}");
    assert!(
        err.contains("warning: time step 0.25 s is 4.6 periods of mode 5, which the run starts from (period 0.054566 s)")
            && err.contains("give --dt 0.0027 or shorter"),
        "{err}"
    );
    let (_, _, err) = with("0.01");
    assert!(!err.contains("shortened") && err.contains("time step 0.01 s is 5.5 steps per period of mode 5"), "{err}");
    // 25 steps a period, dividing t_end: nothing to say.
    let (_, _, err) = with("0.002");
    assert!(!err.contains("time step"), "{err}");
    // The forcing's period too.
    let forced = ["simulate", "--aux", "examples/constraints/tip_force.aux", "--omega", "100", "--t-end", "0.2", "--dt"];
    let (_, _, err) = run(&[&forced[..], &["0.02"]].concat());
    assert!(
        err.contains("time step 0.02 s is 3.1 steps per period of the forcing at omega = 100 rad/s (period 0.062832 s)")
            && err.contains("give --dt 0.0031 or shorter"),
        "{err}"
    );
    let (_, _, err) = run(&[&forced[..], &["0.002"]].concat());
    assert!(!err.contains("steps per period"), "{err}");
}

/// A read-only output file is not replaced (as `cp` would not), by any
/// command, whoever runs it; its content and mode stay.
#[test]
#[cfg(unix)]
fn a_read_only_output_is_not_replaced() {
    use std::os::unix::fs::PermissionsExt;
    let ro = dir().join("ro.csv");
    std::fs::write(&ro, "keep\n").unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o444)).unwrap();
    let out = ro.to_str().unwrap();
    for args in [
        vec!["sweep", "--aux", "examples/constraints/articulated.aux", "--vary", "k_beta=list:1,2", "--out", out],
        vec!["sweep", "--aux", "examples/constraints/articulated.aux", "--vary", "k_beta=list:1,2", "--format", "json", "--out", out],
        vec!["respond", "--aux", "examples/constraints/tip_force.aux", "--omega", "list:0", "--out", out],
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 3, "{args:?}: {err}");
        assert!(err.contains("ro.csv`: the file is read-only: not replaced"), "{args:?}: {err}");
        assert_eq!(std::fs::read_to_string(&ro).unwrap(), "keep\n");
        assert_eq!(std::fs::metadata(&ro).unwrap().permissions().mode() & 0o777, 0o444);
    }
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o644)).unwrap();
}

/// Ctrl-C (SIGINT) on a sweep into an existing file: exit 130, "interrupted",
/// the file keeps its old content, and no temporary file is left beside it.
#[test]
#[cfg(unix)]
fn an_interrupted_sweep_leaves_no_temporary_file() {
    let d = dir().join("interrupt");
    std::fs::create_dir_all(&d).unwrap();
    let keep = d.join("keep.csv");
    std::fs::write(&keep, "old\n").unwrap();
    let aux = crate::root().join("examples/constraints/articulated.aux");
    let child = Command::new(env!("CARGO_BIN_EXE_auxblade"))
        .args(["sweep", "--aux", aux.to_str().unwrap(), "--vary", "k_beta=log:1:1e9:2000000", "--out", keep.to_str().unwrap()])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let temporary = || std::fs::read_dir(&d).unwrap().flatten().any(|e| e.file_name().to_string_lossy().starts_with(".keep.csv.tmp"));
    // Signalled once its temporary file exists.
    let start = std::time::Instant::now();
    while !temporary() && start.elapsed() < std::time::Duration::from_secs(60) {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(temporary(), "the sweep never started writing");
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130));
    assert!(String::from_utf8_lossy(&out.stderr).contains("error: interrupted"));
    assert!(!temporary(), "a temporary file is left");
    assert_eq!(std::fs::read_to_string(&keep).unwrap(), "old\n");
}

/// Sizes that would exhaust memory are refused up front, with the bound.
#[test]
fn shapes_points_are_bounded() {
    let (code, _, err) = run(&["shapes", "--aux", "examples/constraints/table1.aux", "--mode", "1", "--points", "100000000"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("invalid value '100000000' for '--points <POINTS>': 100000000 is more than 100001"), "{err}");
    let (code, out, err) = run(&["shapes", "--aux", "examples/constraints/table1.aux", "--mode", "1", "--points", "3"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 4, "{out}");
}

/// A free joint at rest is a mechanism with or without a damper on it (a
/// damper does not restrain a constant rotation), and the rounding the
/// damped solve leaves in a zero root never reads as an instability.
#[test]
fn a_zero_root_reads_alike_with_and_without_damping() {
    let hinge =
        ["modes", "--aux", "examples/constraints/outboard_hinge.aux", "--set", "rotor_speed_rpm=0", "--set", "k_h=0", "--count", "3"];
    for (c, k) in [("c_h=0", 1), ("c_h=50", 2)] {
        let (code, out, err) = run(&[&hinge[..], &["--set", c]].concat());
        assert_eq!(code, 0, "{err}");
        assert!(err.contains(&format!("warning: mode(s) {k} are mechanisms: s = 0 exactly")), "{c}: {err}");
        let row = out.lines().find(|l| l.trim_start().starts_with(&format!("{k} "))).unwrap();
        assert!(row.contains(" 0.000000e0        0.0000 "), "{c}: {row}");
    }
    // The damped decay of the hinged part beside it: s = -c/J, real.
    let (_, out, _) = run(&[&hinge[..], &["--set", "c_h=50"]].concat());
    assert!(out.lines().any(|l| l.trim_start().starts_with("1 ") && l.contains("1.000e0  flap")), "{out}");
    // A free damped root hinge at zero offset, rotating: its zero root is
    // not resolved apart from 0 (the undamped solve says so too), and is
    // never a divergence.
    let lag = |damper: &str| file(&format!("lag{}.aux", damper.len()), &format!("at x = 0:\n{damper}  w' = 0\n  phi = 0\n"));
    for aux in [lag("  damper 100 on v'\n  M_zeta - 100*dot(v') = 0\n"), lag("  M_zeta = 0\n")] {
        let (code, out, err) = run(&["modes", "--aux", &aux, "--count", "3"]);
        assert_eq!(code, 0, "{err}");
        assert!(!out.contains("UNSTABLE") && !err.contains("Re s > 0"), "{out}{err}");
        assert!(err.contains("1 mode(s) with |s| ≤ 9.2e-4 rad/s are below what the solve resolves"), "{err}");
    }
}

/// ρ∞ = 1 with a nonlinear set: refused with a reason and the remedy, not
/// a Newton failure at t ≈ 0.52 s whatever the step; ρ∞ < 1 runs.
#[test]
fn undamped_scheme_with_nonlinear_conditions_is_refused() {
    let base = ["simulate", "--aux", "examples/constraints/hydraulic_damper.aux", "--t-end", "0.05", "--initial", "mode=1,amplitude=0.01"];
    let (code, _, err) = run(&[&base[..], &["--rho-inf", "1"]].concat());
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("hydraulic_damper.aux: --rho-inf 1 is refused with conditions nonlinear in field quantities"), "{err}");
    assert!(err.contains("give --rho-inf 0.9 or less"), "{err}");
    let (code, out, err) = run(&[&base[..], &["--rho-inf", "0.9"]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().count() > 10, "{out}");
    // A linear set runs at ρ∞ = 1.
    let (code, _, err) =
        run(&["simulate", "--aux", "examples/constraints/table1.aux", "--t-end", "0.01", "--rho-inf", "1", "--initial", "mode=1"]);
    assert_eq!(code, 0, "{err}");
}

/// `simulate --coordinates`: the band of a run forced at 200 rad/s holds
/// the fifth flap mode (273 rad/s), which 5 per series lack; `auto` grows
/// the series until it is resolved; a state from a file is refused with
/// `auto` (it is in one basis's coordinates).
#[test]
fn simulate_takes_coordinates_and_warns_of_an_unresolved_band() {
    let base = [
        "simulate",
        "--aux",
        "examples/constraints/tip_force.aux",
        "--blade",
        "examples/blades/paper_0rpm.toml",
        "--t-end",
        "0.01",
        "--dt",
        "1e-4",
        "--omega",
        "200",
        "--probe",
        "w@x=L",
    ];
    let (code, out, err) = run(&base);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: examples/constraints/tip_force.aux: the response reaches 200 rad/s")
            && err.contains("a finer basis has it, this one does not"),
        "{err}"
    );
    let q_w = |csv: &str| csv.lines().next().unwrap().split(',').filter(|c| c.starts_with("q_w")).count();
    assert_eq!(q_w(&out), 5);
    let mut auto = base.to_vec();
    auto.extend(["--coordinates", "auto"]);
    let (code, out, err) = run(&auto);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("not resolved"), "{err}");
    assert!(q_w(&out) > 5, "{}", out.lines().next().unwrap());
    let mut fixed = base.to_vec();
    fixed.extend(["--coordinates", "8"]);
    let (_, out, _) = run(&fixed);
    assert_eq!(q_w(&out), 8);
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade_sim_coordinates_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let q0 = dir.join("q0.csv");
    std::fs::write(&q0, "0\n".repeat(15)).unwrap();
    let mut state = auto.clone();
    state.extend(["--initial-file", q0.to_str().unwrap()]);
    let (code, _, err) = run(&state);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("error: --coordinates auto cannot start from a given state") && err.contains("give --coordinates N"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `shapes --coordinates auto` takes the basis that resolves modes 1 to
/// --mode: Table 1's torsion mode at its published 114.8 rad/s.
#[test]
fn shapes_take_coordinates_auto() {
    let args = [
        "shapes",
        "--aux",
        "examples/constraints/table1.aux",
        "--blade",
        "examples/blades/paper_0rpm.toml",
        "--mode",
        "5",
        "--format",
        "json",
        "--coordinates",
        "auto",
    ];
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let w = v["mode"]["frequency_rad_s"].as_f64().unwrap();
    assert!((w - 114.8).abs() < 0.05 && v["mode"]["dominant"] == "torsion", "{w}");
    let (code, _, err) = run(&["shapes", "--mode", "1", "--tol", "1e-3"]);
    assert!(code != 0 && err.contains("required arguments were not provided") && err.contains("--coordinates"), "{code}: {err}");
}

/// A two-axis sweep tracks along the first axis within each value of the
/// second: at 286 rpm every one of the 6 modes is one track over the 30
/// values of k_beta (tracked along the rotor speed, the 1P flap mode below
/// k_beta = 4.5e4 was cut into 15 one-point tracks).
#[test]
fn two_axis_sweeps_track_along_the_first_axis() {
    let (code, out, err) = run(&[
        "sweep",
        "--aux",
        "examples/constraints/articulated.aux",
        "--vary",
        "k_beta=log:1:1e9:30",
        "--vary",
        "rotor_speed_rpm=list:0,150,286",
        "--count",
        "6",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (rpm, track, f) = (col("rotor_speed_rpm"), col("track"), col("frequency_rad_s"));
    let mut tracks: std::collections::BTreeMap<(String, String), Vec<f64>> = Default::default();
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        tracks.entry((c[rpm].to_string(), c[track].to_string())).or_default().push(c[f].parse().unwrap());
    }
    for speed in ["0.0", "150.0", "286.0"] {
        let lens: Vec<usize> = tracks.iter().filter(|((s, _), _)| s == speed).map(|(_, v)| v.len()).collect();
        assert_eq!(lens, vec![30; 6], "at {speed} rpm: track lengths {lens:?}");
    }
    // The 1P flap mode of the hinged blade at 286 rpm (k_beta → 0: the
    // rotating flap frequency of a zero-offset hinge is Ω) is one track,
    // rising with the spring.
    let one_p: Vec<f64> = tracks.iter().filter(|((s, _), _)| s == "286.0").map(|(_, v)| v[0]).collect();
    let omega = 286.0 * std::f64::consts::PI / 30.0;
    assert!(one_p.iter().any(|w| (w - omega).abs() < 1e-2 * omega), "{one_p:?} vs Ω = {omega}");
}
