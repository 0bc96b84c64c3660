//! A rotor through the `auxblade` binary: `modes` on the teetering pair of
//! `examples/rotor/teetering.aux` against the union of two blade runs of
//! the same binary (the clamped blade and the zero-offset flap-hinged
//! blade, no rotor code on their path), each mode's multiblade pattern,
//! the JSON's rotor block, `check`, and the requests that refuse a rotor.

use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_auxblade")).current_dir(crate::root()).args(args).output().expect("run auxblade");
    let s = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code().unwrap_or(-1), s(&out.stdout), s(&out.stderr))
}

/// (frequency, pattern) per row of a `modes --format csv`.
fn csv_modes(out: &str) -> Vec<(f64, String)> {
    let mut lines = out.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n);
    let (f, p) = (col("frequency_rad_s").unwrap(), col("pattern"));
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[f].parse().unwrap(), p.map_or(String::new(), |p| c[p].to_string()))
        })
        .collect()
}

fn blade(aux: &str) -> Vec<f64> {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-rotor-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("b{}.aux", aux.len()));
    std::fs::write(&path, aux).unwrap();
    let (code, out, err) = run(&["modes", "--aux", path.to_str().unwrap(), "--set", "rotor_speed_rpm=286", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    csv_modes(&out).into_iter().map(|(f, _)| f).collect()
}

#[test]
fn the_teetering_example_is_the_clamped_and_the_hinged_blade_by_pattern() {
    let (code, out, err) = run(&["modes", "--aux", "examples/rotor/teetering.aux", "--set", "rotor_speed_rpm=286", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("free"), "no free-root warning: the rotor's rows hold w': {err}");
    let rotor = csv_modes(&out);
    let clamped = blade("at x = 0:\n  v' = 0\n  w' = 0\n  phi = 0\n");
    let hinged = blade("at x = 0:\n  v' = 0\n  phi = 0\n  M_eta = 0\n");
    assert_eq!(rotor.len(), clamped.len() + hinged.len());
    // Each flap mode of the clamped blade is a collective mode of the
    // rotor, each of the hinged blade a differential one (the lag and
    // torsion modes, equal in both, come in equal pairs).
    let near = |f: f64, set: &[f64]| set.iter().any(|g| (f - g).abs() <= 1e-9 * g.max(1.0));
    for (f, p) in &rotor {
        assert!(near(*f, &clamped) || near(*f, &hinged), "{f} is in neither blade");
        match (near(*f, &clamped), near(*f, &hinged)) {
            (true, false) => assert_eq!(p, "collective", "{f}"),
            (false, true) => assert_eq!(p, "differential", "{f}"),
            _ => {}
        }
    }
    // The rigid teeter at Ω = 286 rpm, differential.
    let omega = 286.0 * std::f64::consts::PI / 30.0;
    assert!(rotor.iter().any(|(f, p)| (f / omega - 1.0).abs() < 1e-9 && p == "differential"), "{rotor:?}");
}

#[test]
fn the_rotor_json_and_check_say_what_the_rotor_is() {
    let (code, out, err) = run(&[
        "modes",
        "--aux",
        "examples/rotor/interblade_damper.aux",
        "--set",
        "rotor_speed_rpm=286",
        "--format",
        "json",
        "--count",
        "4",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["rotor"]["blades"], 2);
    assert_eq!(v["rotor"]["loads"], 1);
    let m = &v["modes"][0];
    assert!(m["rotor"]["harmonics"].as_array().is_some_and(|h| h.len() == 2), "{m}");
    // Reactions name the blade of each blade row and the rotor rows' lines.
    let reactions: Vec<String> = m["reactions"].as_array().unwrap().iter().map(|r| r["condition"].as_str().unwrap().to_string()).collect();
    assert!(
        reactions.iter().any(|r| r.starts_with("blade 2: ")) && reactions.iter().any(|r| r.starts_with("13:3: M_zeta[1]")),
        "{reactions:?}"
    );
    let (code, out, err) = run(&["check", "examples/rotor/teetering.aux"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("rotor: 2 blades") && out.contains("w'[2]") && out.contains("teeter       × 1"), "{out}");
}

#[test]
fn a_rotor_is_refused_where_it_is_not_solved_and_located_where_it_cannot_be() {
    for args in [
        &["respond", "--aux", "examples/rotor/teetering.aux", "--omega", "lin:1:10:3", "--probe", "w@x=L"][..],
        &["codegen", "examples/rotor/teetering.aux"][..],
    ] {
        let (code, _, err) = run(args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(err.contains("examples/rotor/teetering.aux:8"), "{args:?}: {err}");
    }
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-rotor-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("rhs.aux");
    std::fs::write(&bad, "rotor: 2 blades\nat x = 0:\n  v' = 0; phi = 0\n  w'[1] + w'[2] = 0.1\n").unwrap();
    let (code, _, err) = run(&["modes", "--aux", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("aux::rotor") && err.contains("rhs.aux:4:3") && err.contains("homogeneous"), "{err}");
    // Dependent rows name their lines, a rotor row's too.
    let dep = dir.join("dep.aux");
    let teeter = std::fs::read_to_string(crate::root().join("examples/rotor/teetering.aux")).unwrap();
    std::fs::write(&dep, format!("{teeter}  w'[1] + w'[2] = 0\n")).unwrap();
    let (code, _, err) = run(&["modes", "--aux", dep.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("linearly dependent") && err.contains("dep.aux:16:3: w'[1] + w'[2] = 0") && err.contains("dep.aux:13:3"), "{err}");
}

/// `sweep --vary rotor_speed_rpm` over a rotor (the fan and damping plot of
/// ground resonance, `examples/rotor/ground_resonance.aux`): each point is
/// the rotor's `modes` at that speed, and without its lag dampers the
/// rotor is unstable where Coleman's equations say (the library's test
/// checks them root by root); with them it is stable over 50–400 rpm.
#[test]
fn a_rotor_sweep_is_its_modes_point_by_point_and_finds_ground_resonance() {
    let base = ["--blade", "examples/rotor/ground_resonance_blade.toml", "--aux", "examples/rotor/ground_resonance.aux"];
    let sweep = |c: &str| {
        let mut args = vec!["sweep"];
        args.extend(base);
        args.extend(["--vary", "rotor_speed_rpm=lin:50:400:8", "--count", "5", "--set", c]);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        out.lines()
            .skip(1)
            .map(|l| {
                let c: Vec<&str> = l.split(',').collect();
                (c[0].parse::<f64>().unwrap(), c[4].parse::<f64>().unwrap(), c[5].parse::<f64>().unwrap())
            })
            .collect::<Vec<_>>()
    };
    let damped = sweep("c_lag=4067.5");
    assert_eq!(damped.len(), 8 * 5);
    assert!(damped.iter().all(|p| p.1 < 0.0), "{damped:?}");
    // The point at 250 rpm is `modes` there.
    let mut args = vec!["modes"];
    args.extend(base);
    args.extend(["--set", "rotor_speed_rpm=250", "--count", "5", "--format", "csv"]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let modes: Vec<(f64, f64)> = out
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[1].parse().unwrap(), c[2].parse().unwrap())
        })
        .collect();
    let at: Vec<(f64, f64)> = damped.iter().filter(|p| p.0 == 250.0).map(|p| (p.1, p.2)).collect();
    assert_eq!(at, modes);
    let free = sweep("c_lag=0");
    let unstable: Vec<f64> = free.iter().filter(|p| p.1 > 0.0).map(|p| p.0).collect();
    assert!(!unstable.is_empty(), "{free:?}");
}

/// Hammond's rotor (`examples/rotor/hammond.aux`, its support different in
/// x and y): `modes` gives its Floquet exponents and says so, every one
/// stable with the lag damper; a sweep's notice of unstable points names
/// exactly the points whose rows have Re s > 0, and along the Coleman–
/// Feingold band of an undamped rotor it gives that band's ends.
#[test]
fn hammonds_rotor_is_floquets_and_a_sweep_says_where_a_rotor_is_unstable() {
    let base = ["--blade", "examples/rotor/hammond_blade.toml", "--aux", "examples/rotor/hammond.aux"];
    let mut args = vec!["modes"];
    args.extend(base);
    args.extend(["--set", "rotor_speed_rpm=250", "--count", "8", "--format", "csv"]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("Floquet exponents") && !err.contains("warning"), "{err}");
    let re: Vec<f64> = out.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert_eq!(re.len(), 8);
    assert!(re.iter().all(|&r| r <= 0.0), "{re:?}");
    // Undamped hub and hinge: unstable only in the band.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-rotor-band-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let aux = dir.join("band.aux");
    std::fs::write(
        &aux,
        "rotor: 4 blades\nhub translation x_h, y_h: mass 8026.6, 8026.6; spring 1.2405e6, 1.2405e6; damper 0, 0\nat x = 0:\n  lag hinge\n  w' = 0\n  phi = 0\n",
    )
    .unwrap();
    let args = [
        "sweep",
        "--blade",
        "examples/rotor/hammond_blade.toml",
        "--aux",
        aux.to_str().unwrap(),
        "--vary",
        "rotor_speed_rpm=lin:100:400:31",
        "--count",
        "8",
    ];
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let mut unstable: Vec<f64> = Vec::new();
    for l in out.lines().skip(1) {
        let c: Vec<&str> = l.split(',').collect();
        let (rpm, re, im): (f64, f64, f64) = (c[0].parse().unwrap(), c[4].parse().unwrap(), c[5].parse().unwrap());
        if re > 1e-9 * re.hypot(im) && unstable.last() != Some(&rpm) {
            unstable.push(rpm);
        }
    }
    assert!(unstable.len() >= 2 && unstable[0] > 100.0 && *unstable.last().unwrap() < 400.0, "{unstable:?}\n{err}");
    // One contiguous band, named with its neighbours.
    for w in unstable.windows(2) {
        assert!((w[1] - w[0] - 10.0).abs() < 1e-9, "{unstable:?}");
    }
    let (first, last) = (unstable[0], *unstable.last().unwrap());
    let line = format!(
        "warning: unstable (a listed mode with Re s > 0) at {} of 31 points: rotor_speed_rpm from {first} rpm to {last} rpm (stable at {} rpm and {} rpm)",
        unstable.len(),
        first - 10.0,
        last + 10.0
    );
    assert!(err.contains(&line), "{line}\n{err}");
}

/// `simulate` of a rotor: the teetering pair of
/// `examples/rotor/teetering.aux` started in its differential flap mode
/// (the teeter, exactly 1/rev for a zero-offset teeter) swings as
/// teeter(0)·cos Ωt, the exact solution, to 1e-4 of its amplitude; each
/// blade's root slope is the teeter (blade 2 opposite) at every kept step
/// to 1e-9; a plain probe is one column per blade. Hammond's rotor on its
/// anisotropic support runs with the hub's translation as a probe. A hub
/// coordinate with a station, a blade beyond the rotor's, and automatic
/// coordinates are refused with exit 1.
#[test]
fn a_rotor_simulates_and_its_teeter_swings_at_one_per_rev() {
    let om = 286.0 * std::f64::consts::PI / 30.0;
    let (code, out, err) = run(&[
        "simulate",
        "--aux",
        "examples/rotor/teetering.aux",
        "--set",
        "rotor_speed_rpm=286",
        "--t-end",
        "0.5",
        "--dt",
        "1e-4",
        "--initial",
        "mode=3,amplitude=0.01",
        "--probe",
        "teeter",
        "--probe",
        "w'@x=0",
        "--every",
        "10",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(head[..4], ["t", "teeter", "w'[1]@x=0", "w'[2]@x=0"]);
    assert!(head.contains(&"q_blade2_w1") && head.iter().any(|h| h.starts_with("q_teeter")), "{head:?}");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').take(4).map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 501);
    let a0 = rows[0][1];
    assert!(a0.abs() > 1e-4, "{a0}");
    for r in &rows {
        let (t, teeter) = (r[0], r[1]);
        assert!((teeter - a0 * (om * t).cos()).abs() <= 1e-4 * a0.abs(), "t = {t}: teeter {teeter}, exact {}", a0 * (om * t).cos());
        assert!((r[2] - teeter).abs() <= 1e-9 * a0.abs() && (r[3] + teeter).abs() <= 1e-9 * a0.abs(), "t = {t}: {r:?}");
    }
    let (code, out, err) = run(&[
        "simulate",
        "--aux",
        "examples/rotor/hammond.aux",
        "--blade",
        "examples/rotor/hammond_blade.toml",
        "--set",
        "rotor_speed_rpm=250",
        "--t-end",
        "0.5",
        "--initial",
        "mode=3",
        "--probe",
        "x_h",
        "--probe",
        "dot(y_h)",
        "--probe",
        "v[2]@x=L",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let names: Vec<&str> = v["probes"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["x_h", "dot(y_h)", "v[2]@x=L"]);
    assert_eq!(v["probes"][0]["unit"], "m");
    assert_eq!(v["probes"][1]["unit"], "m/s");
    assert_eq!(v["coordinates"].as_array().unwrap().len(), v["q"][0].as_array().unwrap().len());
    let x_h: Vec<f64> = v["probes"][0]["values"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(x_h.iter().any(|x| x.abs() > 1e-6), "the hub moves in a cyclic mode");
    for (probe, needle) in [("teeter@x=0", "has no station"), ("w[3]@x=0", "blades are 1 to 2"), ("w[1]", "no `@x=` station")] {
        let (code, _, err) = run(&["simulate", "--aux", "examples/rotor/teetering.aux", "--t-end", "0.1", "--probe", probe]);
        assert_eq!(code, 1, "{probe}: {err}");
        assert!(err.contains(needle) && err.contains("--probe:1:"), "{probe}: {err}");
    }
    let (code, _, err) = run(&["simulate", "--aux", "examples/rotor/teetering.aux", "--t-end", "0.1", "--coordinates", "auto"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--coordinates N"), "{err}");
}

/// `examples/rotor/failed_damper.aux` (Hammond's rotor, blade 3's lag
/// damper failed): `check` names the blade's own value, `modes` JSON
/// carries it and labels blade 3's reactions, and at 250 rpm, where the
/// intact rotor is stable (`examples/rotor/hammond.aux`), a listed mode
/// grows; the library checks the failed rotor's exponents against a
/// fixed-frame monodromy (`tests/it/floquet.rs`).
#[test]
fn one_failed_damper_is_a_blade_of_its_own_and_destabilises_hammonds_rotor() {
    let (code, out, err) = run(&["check", "examples/rotor/failed_damper.aux"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("blade 3 (line 12): c_lag = 0 on this blade only"), "{out}");
    let base = ["--blade", "examples/rotor/hammond_blade.toml", "--set", "rotor_speed_rpm=250", "--count", "8"];
    let json = |aux: &str| {
        let mut args = vec!["modes", "--aux", aux, "--format", "json"];
        args.extend(base);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let failed = json("examples/rotor/failed_damper.aux");
    assert_eq!(failed["rotor"]["differ"][0]["blade"], 3);
    assert_eq!(failed["rotor"]["differ"][0]["values"]["c_lag"], 0.0);
    let re =
        |v: &serde_json::Value| v["modes"].as_array().unwrap().iter().map(|m| m["eigenvalue"][0].as_f64().unwrap()).collect::<Vec<f64>>();
    assert!(re(&failed).iter().any(|&r| r > 0.0), "{:?}", re(&failed));
    assert!(re(&json("examples/rotor/hammond.aux")).iter().all(|&r| r <= 0.0));
    let labels: Vec<String> =
        failed["modes"][0]["reactions"].as_array().unwrap().iter().map(|r| r["condition"].as_str().unwrap().to_string()).collect();
    assert!(labels.iter().any(|l| l.starts_with("blade 3: ")) && labels.iter().any(|l| l.starts_with("blade 4: ")), "{labels:?}");
}

/// `examples/rotor/swashplate.aux` through the binary: `check` prints each
/// blade's pitch-link row in its own azimuth and the swashplate's tilt,
/// and `modes` names the torsion modes by pattern, each at the blade's
/// root-spring frequency (a blade run of the same binary) of the links in
/// series with the actuators' share: k_0/4 collective, k_1/2 cyclic, none
/// differential, to the discretisation's difference (5e-5 at the blade
/// file's 5 per series on the lowest of each; tests/it/swashplate.rs).
#[test]
fn the_swashplate_example_checks_per_blade_and_its_torsion_modes_are_the_links_in_series() {
    let (code, out, err) = run(&["check", "examples/rotor/swashplate.aux"]);
    assert_eq!(code, 0, "{err}");
    for k in 1..=4 {
        assert!(out.contains(&format!("theta_1s     × -sin(psi[{k}])")), "blade {k}'s row: {out}");
    }
    assert!(out.contains("tilt theta_1c, theta_1s of the fixed frame") && out.contains("psi[k] is blade k's azimuth"), "{out}");
    let (code, out, err) = run(&["modes", "--aux", "examples/rotor/swashplate.aux", "--format", "csv", "--count", "64"]);
    assert_eq!(code, 0, "{err}");
    // (frequency, pattern) of the torsion rows.
    let torsion = |out: &str| -> Vec<(f64, String)> {
        let mut lines = out.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| head.iter().position(|h| *h == n);
        let (f, p, fam) = (col("frequency_rad_s").unwrap(), col("pattern"), col("dominant").unwrap());
        lines
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|c| c[fam] == "torsion")
            .map(|c| (c[f].parse().unwrap(), p.map_or(String::new(), |p| c[p].to_string())))
            .collect()
    };
    let rotor = torsion(&out);
    let series = |a: f64, b: f64| a * b / (a + b);
    for (pattern, k) in [("collective", series(2e4, 1e4)), ("cyclic 1", series(2e4, 3e4)), ("differential", 2e4)] {
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-swash-{}-{k}.aux", std::process::id()));
        std::fs::write(&path, format!("at x = 0:\n  v' = 0\n  w' = 0\n  spring {k:e} on phi\n  M_x - {k:e}*phi = 0\n")).unwrap();
        let (code, out, err) = run(&["modes", "--aux", path.to_str().unwrap(), "--format", "csv", "--count", "64"]);
        assert_eq!(code, 0, "{err}");
        let want = torsion(&out)[0].0;
        let got =
            rotor.iter().find(|(_, p)| p == pattern).map(|(f, _)| *f).unwrap_or_else(|| panic!("no {pattern} torsion mode: {rotor:?}"));
        assert!((got - want).abs() <= 5e-5 * want, "{pattern}: {got} vs the blade's {want}");
    }
}

/// The columns of a CSV, by name.
fn csv_columns(out: &str) -> std::collections::HashMap<String, Vec<String>> {
    let mut lines = out.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let mut cols: std::collections::HashMap<String, Vec<String>> = head.iter().map(|h| (h.clone(), Vec::new())).collect();
    for l in lines {
        for (h, v) in head.iter().zip(l.split(',')) {
            cols.get_mut(h).unwrap().push(v.to_string());
        }
    }
    cols
}

/// `shapes` of a rotor mode: each blade's shape from its own coordinates,
/// the blades scaled together. On the teetering pair at 286 rpm a
/// differential flap mode moves the blades opposite, each as the
/// zero-offset hinged blade's mode of that frequency (the blade's own
/// `shapes`, the blade path alone), and the teeter is blade 1's root flap
/// slope; the rigid teeter is the hinged blade's rigid flapping.
#[test]
fn a_rotor_modes_shapes_are_each_blades_and_the_differential_ones_are_the_hinged_blades() {
    let (code, out, err) = run(&["modes", "--aux", "examples/rotor/teetering.aux", "--set", "rotor_speed_rpm=286", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let rotor = csv_modes(&out);
    let hinged_aux = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-hinged-{}.aux", std::process::id()));
    std::fs::write(&hinged_aux, "at x = 0:\n  v' = 0\n  phi = 0\n  M_eta = 0\n").unwrap();
    let hinged_aux = hinged_aux.to_str().unwrap();
    let (_, hout, _) = run(&["modes", "--aux", hinged_aux, "--set", "rotor_speed_rpm=286", "--format", "csv"]);
    let hinged = csv_modes(&hout);
    let omega = 286.0 * std::f64::consts::PI / 30.0;
    // The differential flap modes: lag and torsion are held alike in both
    // halves, so theirs come as a differential and a collective mode at
    // one frequency.
    let paired = |f: f64| rotor.iter().any(|(g, p)| p == "collective" && (g - f).abs() <= 1e-9 * f);
    let differential: Vec<(usize, f64)> =
        rotor.iter().enumerate().filter(|(_, (f, p))| p == "differential" && !paired(*f)).map(|(i, (f, _))| (i + 1, *f)).take(2).collect();
    assert_eq!(differential.len(), 2, "{rotor:?}");
    assert!((differential[0].1 / omega - 1.0).abs() < 1e-9, "the rigid teeter first: {differential:?}");
    for (k, f) in differential {
        let args =
            ["shapes", "--aux", "examples/rotor/teetering.aux", "--set", "rotor_speed_rpm=286", "--normalize", "tip", "--points", "11"];
        let (code, out, err) = run(&[&args[..], &["--mode", &k.to_string()]].concat());
        assert_eq!(code, 0, "{err}");
        let c = csv_columns(&out);
        let num = |name: &str, blade: &str| -> Vec<f64> {
            c[name].iter().zip(&c["blade"]).filter(|(_, b)| *b == blade).map(|(v, _)| v.parse().unwrap()).collect()
        };
        let (w1, w2) = (num("w_re_m", "1"), num("w_re_m", "2"));
        assert_eq!(w1.len(), 11);
        let tip = w1.last().unwrap().abs().max(w2.last().unwrap().abs());
        assert!((tip - 1.0).abs() < 1e-12, "tip normalised: {w1:?} {w2:?}");
        for (a, b) in w1.iter().zip(&w2) {
            assert!((a + b).abs() <= 1e-9, "opposite blades: {w1:?} vs {w2:?}");
        }
        // The blade path's hinged mode of this frequency, tip-normalised.
        let j = hinged.iter().position(|(g, _)| (g - f).abs() <= 1e-9 * f).expect("the hinged blade has it") + 1;
        let (code, hs, err) = run(&[
            "shapes",
            "--aux",
            hinged_aux,
            "--set",
            "rotor_speed_rpm=286",
            "--normalize",
            "tip",
            "--points",
            "11",
            "--mode",
            &j.to_string(),
        ]);
        assert_eq!(code, 0, "{err}");
        let h: Vec<f64> = csv_columns(&hs)["w_re_m"].iter().map(|v| v.parse().unwrap()).collect();
        let sign = w1.last().unwrap().signum();
        for (a, b) in w1.iter().zip(&h) {
            assert!((a - sign * b).abs() <= 1e-8, "mode {k}: {w1:?} vs the hinged blade's {h:?}");
        }
        // The teeter is blade 1's root slope (JSON's hub values).
        let (code, js, err) = run(&[&args[..], &["--mode", &k.to_string(), "--format", "json"]].concat());
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&js).unwrap();
        let teeter = v["hub"]["teeter"][0].as_f64().unwrap();
        let slope = v["blades"][0]["columns"]["dw_dx_re_rad"][0].as_f64().unwrap();
        assert!((teeter - slope).abs() <= 1e-9 * slope.abs().max(1e-12), "teeter {teeter} vs w'[1](0) {slope}");
    }
}

/// `hub rotation` through the binary: `check` says it is the hub's
/// rotation about the shaft, and `modes` solves the rotor with it.
#[test]
fn the_hubs_rotation_is_checked_and_solved() {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-shaft-{}.aux", std::process::id()));
    std::fs::write(
        &path,
        "rotor: 3 blades\nhub rotation psi_s: inertia 60, spring 4e6\nat x = 0:\n  lag hinge, spring 3e5\n  w' = 0\n  phi = 0\n",
    )
    .unwrap();
    let p = path.to_str().unwrap();
    let (code, out, err) = run(&["check", p]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("psi_s (the hub's rotation about the shaft; own inertia 60, spring 4e6"), "{out}");
    let (code, out, err) = run(&["modes", "--aux", p, "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let rows = csv_modes(&out);
    assert!(rows.iter().any(|(_, pattern)| pattern == "collective"), "{rows:?}");
}

/// The fan plot of a rotor with one failed damper (Hammond's, unstable from
/// 220 to 300 rpm) shades the unstable speeds and names the shade in its
/// legend; the intact rotor's plot, stable throughout, has neither.
#[test]
fn a_fan_plot_shades_and_names_its_unstable_speeds() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-fan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (aux, unstable) in [("examples/rotor/failed_damper.aux", true), ("examples/rotor/hammond.aux", false)] {
        let svg = dir.join(format!("{unstable}.svg"));
        let args = [
            "sweep",
            "--blade",
            "examples/rotor/hammond_blade.toml",
            "--aux",
            aux,
            "--vary",
            "rotor_speed_rpm=lin:200:320:7",
            "--count",
            "6",
        ];
        let (code, _, err) = run(&[&args[..], &["--plot", svg.to_str().unwrap()]].concat());
        assert_eq!(code, 0, "{err}");
        let s = std::fs::read_to_string(&svg).unwrap();
        // The shade's colour, RGB(250, 215, 215), and its legend entry.
        let shaded = s.contains("#FAD7D7") || s.contains("#fad7d7");
        assert_eq!((shaded, s.contains("unstable (Re s &gt; 0)") || s.contains("unstable (Re s > 0)")), (unstable, unstable), "{aux}");
    }
}

/// A rotor sweep's CSV carries the rotor's columns of `modes` (hub share,
/// pattern, whirl with its fixed-frame frequency and damping), named and
/// valued as `modes --format csv` gives them at the same speed, and its
/// JSON the same per mode.
#[test]
fn a_rotor_sweeps_rows_carry_the_modes_rotor_columns() {
    let base = ["--blade", "examples/rotor/ground_resonance_blade.toml", "--aux", "examples/rotor/ground_resonance.aux", "--count", "6"];
    let (code, sweep, err) = run(&[&["sweep", "--vary", "rotor_speed_rpm=list:120,250"][..], &base[..]].concat());
    assert_eq!(code, 0, "{err}");
    let (code, modes, err) = run(&[&["modes", "--set", "rotor_speed_rpm=250", "--format", "csv"][..], &base[..]].concat());
    assert_eq!(code, 0, "{err}");
    let s = csv_columns(&sweep);
    let m = csv_columns(&modes);
    let rows: Vec<usize> = (0..s["rotor_speed_rpm"].len()).filter(|&i| s["rotor_speed_rpm"][i] == "250.0").collect();
    assert_eq!(rows.len(), m["mode"].len());
    for name in ["fraction_hub", "pattern", "pattern_share", "whirl", "fixed_frequency_rad_s", "fixed_damping_ratio", "eigenvalue_re"] {
        let got: Vec<&String> = rows.iter().map(|&i| &s[name][i]).collect();
        let want: Vec<&String> = m[name].iter().collect();
        assert_eq!(got, want, "{name}");
    }
    assert!(s["whirl"].iter().any(|w| w == "regressive"), "{:?}", s["whirl"]);
    let (code, json, err) = run(&[&["sweep", "--vary", "rotor_speed_rpm=list:250", "--format", "json"][..], &base[..]].concat());
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let first = &v["points"][0]["modes"];
    for (k, i) in rows.iter().enumerate() {
        assert_eq!(first[k]["rotor"]["pattern"].as_str().unwrap(), s["pattern"][*i]);
    }
}
