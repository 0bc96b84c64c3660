//! Golden outputs of the binary, compared byte for byte: `modes` in every
//! format for every example, a sweep CSV of each kind (undamped, damped,
//! tracked and untracked, a Campbell diagram, JSON), `shapes`, `check`,
//! `codegen` and the `paper` report's numbers (its Markdown and CSV files).
//!
//! Rewrite them with `BLESS=1` only when an output changes on purpose, and
//! name the change in the commit message.

use std::path::{Path, PathBuf};
use std::process::Command;

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/outputs")
}

fn run(args: &[&str]) -> (i32, Vec<u8>, Vec<u8>) {
    let out = Command::new(env!("CARGO_BIN_EXE_auxblade")).current_dir(crate::root()).args(args).output().expect("run auxblade");
    (out.status.code().unwrap_or(-1), out.stdout, out.stderr)
}

/// Compare (or, with `BLESS=1`, record) one golden file; returns a
/// description of the difference instead of panicking, so that one run
/// lists every differing output.
fn compare(name: &str, actual: &[u8]) -> Option<String> {
    let path = dir().join(name);
    if std::env::var_os("BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, actual).unwrap();
        return None;
    }
    let want = match std::fs::read(&path) {
        Ok(w) => w,
        Err(_) => return Some(format!("{name}: missing golden file (run with BLESS=1)")),
    };
    if want == actual {
        return None;
    }
    let (w, a) = (String::from_utf8_lossy(&want), String::from_utf8_lossy(actual));
    let line = w.lines().zip(a.lines()).position(|(x, y)| x != y).unwrap_or(w.lines().count().min(a.lines().count()));
    Some(format!(
        "{name}: differs from line {}:\n  want: {}\n  got:  {}",
        line + 1,
        w.lines().nth(line).unwrap_or("<end>"),
        a.lines().nth(line).unwrap_or("<end>")
    ))
}

const EXAMPLES: [(&str, &str, Option<&str>); 4] = [
    ("delta3_hinge", "examples/constraints/delta3_hinge.aux", None),
    ("delta3_sincos", "examples/constraints/delta3_sincos.aux", None),
    ("articulated", "examples/constraints/articulated.aux", None),
    ("table1", "examples/constraints/table1.aux", Some("examples/blades/paper_0rpm.toml")),
];

/// The command lines whose stdout and stderr are golden, by name.
fn cases() -> Vec<(String, Vec<String>)> {
    let mut cases = Vec::new();
    let s = |v: &[&str]| v.iter().map(ToString::to_string).collect::<Vec<_>>();
    for (name, aux, blade) in EXAMPLES {
        let mut base = s(&["--aux", aux]);
        if let Some(b) = blade {
            base.extend(s(&["--blade", b]));
        }
        for format in ["table", "json", "csv"] {
            let mut a = s(&["modes"]);
            a.extend(base.clone());
            a.extend(s(&["--format", format]));
            cases.push((format!("modes_{name}.{format}"), a));
        }
    }
    let d = "examples/constraints/delta3_hinge.aux";
    let art = "examples/constraints/articulated.aux";
    let t1 = "examples/constraints/table1.aux";
    let b0 = "examples/blades/paper_0rpm.toml";
    let tab = "examples/blades/tabulated.toml";
    cases.extend([
        (
            "modes_damped_articulated.table".into(),
            s(&["modes", "--aux", art, "--set", "c_beta=200", "--set", "c_zeta=500", "--set", "c_theta=10"]),
        ),
        ("modes_table1_c100.json".into(), s(&["modes", "--aux", t1, "--blade", b0, "--set", "c_theta=100", "--format", "json"])),
        ("modes_tabulated.json".into(), s(&["modes", "--aux", d, "--blade", tab, "--format", "json"])),
        ("modes_pencil.table".into(), s(&["modes", "--aux", d, "--method", "pencil"])),
        ("sweep_undamped_tracked.csv".into(), s(&["sweep", "--aux", d, "--vary", "d3=lin:0:80deg:9", "--threads", "1"])),
        ("sweep_undamped_untracked.csv".into(), s(&["sweep", "--aux", d, "--vary", "d3=lin:0:80deg:9", "--no-track", "--threads", "2"])),
        ("sweep_damped_tracked.csv".into(), s(&["sweep", "--aux", t1, "--blade", b0, "--vary", "c_theta=log:0.1:1e3:9", "--threads", "2"])),
        (
            "sweep_damped_untracked.csv".into(),
            s(&["sweep", "--aux", art, "--set", "c_beta=100", "--vary", "k_beta=log:1:1e9:7", "--no-track", "--count", "6"]),
        ),
        ("sweep_campbell.csv".into(), s(&["sweep", "--aux", d, "--vary", "rotor_speed_rpm=lin:0:400:5"])),
        (
            "sweep_two_axes.json".into(),
            s(&[
                "sweep",
                "--aux",
                art,
                "--vary",
                "k_beta=list:0,1e4",
                "--vary",
                "k_theta=log:1e3:1e6:3",
                "--format",
                "json",
                "--count",
                "5",
            ]),
        ),
        ("shapes_mode1.csv".into(), s(&["shapes", "--aux", d, "--mode", "1", "--points", "11"])),
        // Joints: the expansion, a mechanism at rest, joint loads
        // in JSON, a shape across a pitch joint, a hinge-placement sweep.
        ("check_free_tip".into(), s(&["check", "examples/constraints/free_tip.aux"])),
        (
            "modes_hinge_at_rest.table".into(),
            s(&["modes", "--aux", "examples/constraints/outboard_hinge.aux", "--set", "rotor_speed_rpm=0"]),
        ),
        (
            "modes_hinge_spring.json".into(),
            s(&["modes", "--aux", "examples/constraints/outboard_hinge.aux", "--set", "k_h=1000", "--format", "json", "--count", "4"]),
        ),
        (
            "shapes_free_tip.csv".into(),
            s(&["shapes", "--aux", "examples/constraints/free_tip.aux", "--set", "k_p=20", "--mode", "2", "--points", "11"]),
        ),
        (
            "sweep_hinge_station.csv".into(),
            s(&[
                "sweep",
                "--aux",
                "examples/constraints/outboard_hinge.aux",
                "--vary",
                "a=lin:0.1:0.9:9",
                "--count",
                "4",
                "--threads",
                "2",
            ]),
        ),
        ("shapes_mode4.json".into(), s(&["shapes", "--aux", d, "--mode", "4", "--points", "6", "--format", "json"])),
        ("shapes_damped.csv".into(), s(&["shapes", "--aux", t1, "--blade", b0, "--set", "c_theta=100", "--mode", "1", "--points", "6"])),
        (
            "check_examples.txt".into(),
            s(&["check", "examples/constraints/delta3_hinge.aux", "examples/constraints/delta3_sincos.aux", art, t1]),
        ),
        ("codegen_articulated.rs".into(), s(&["codegen", art])),
        // Response: static and frequency response, harmonics, a free decay
        // in time, the response examples checked, a bad probe.
        (
            "respond_tip_force.csv".into(),
            s(&[
                "respond",
                "--aux",
                "examples/constraints/tip_force.aux",
                "--blade",
                b0,
                "--omega",
                "list:0,2,10,40",
                "--probe",
                "w@x=L",
                "--probe",
                "M_eta@x=0",
            ]),
        ),
        (
            "respond_one_p.csv".into(),
            s(&["respond", "--aux", "examples/constraints/one_p_load.aux", "--harmonics", "0..2", "--probe", "w@x=L"]),
        ),
        (
            "simulate_table1_decay.csv".into(),
            s(&[
                "simulate",
                "--aux",
                t1,
                "--blade",
                b0,
                "--set",
                "c_theta=100",
                "--t-end",
                "0.02",
                "--dt",
                "0.001",
                "--every",
                "5",
                "--initial",
                "mode=1,amplitude=0.01",
                "--probe",
                "phi@x=L",
                "--probe",
                "M_x@x=0",
            ]),
        ),
        (
            "check_response_examples.txt".into(),
            s(&[
                "check",
                "examples/constraints/pitch_input.aux",
                "examples/constraints/tip_force.aux",
                "examples/constraints/one_p_load.aux",
                "examples/constraints/hydraulic_damper.aux",
            ]),
        ),
    ]);
    cases
}

#[test]
fn outputs_match_the_recorded_golden_set() {
    let mut diffs = Vec::new();
    for (name, args) in cases() {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{name}: exit {code}: {}", String::from_utf8_lossy(&err));
        diffs.extend(compare(&format!("{name}.stdout"), &out));
        diffs.extend(compare(&format!("{name}.stderr"), &err));
    }
    assert!(diffs.is_empty(), "{} golden output(s) differ:\n{}", diffs.len(), diffs.join("\n"));
}

/// The `paper` report's numbers: its Markdown and CSV files (the plots are
/// checked elsewhere; their bytes depend on the font rasteriser).
#[test]
fn paper_report_numbers_match_the_recorded_golden_set() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("auxblade-golden-paper-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let (code, stdout, err) = run(&["paper", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&err));
    // Its stdout names the directory and the run time: not golden.
    assert!(String::from_utf8_lossy(&stdout).starts_with("wrote "), "{}", String::from_utf8_lossy(&stdout));
    let mut diffs = Vec::new();
    let mut files: Vec<PathBuf> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("md" | "csv")))
        .collect();
    files.sort();
    assert!(files.len() >= 3, "paper wrote {files:?}");
    for f in files {
        let name = format!("paper/{}", f.file_name().unwrap().to_str().unwrap());
        let bytes = std::fs::read(&f).unwrap();
        // The report names the output directory and its own run time, which
        // differ per run.
        let text = mask_run_time(&String::from_utf8_lossy(&bytes).replace(out.to_str().unwrap(), "OUT"));
        diffs.extend(compare(&name, text.as_bytes()));
    }
    let _ = std::fs::remove_dir_all(&out);
    assert!(diffs.is_empty(), "{} golden output(s) differ:\n{}", diffs.len(), diffs.join("\n"));
}

/// `… in 1.6 s on 2 thread(s).` → `… in T s on P thread(s).`
fn mask_run_time(text: &str) -> String {
    text.lines()
        .map(|l| match (l.find(" in "), l.find(" s on "), l.find(" thread(s)")) {
            (Some(a), Some(b), Some(c)) if l.starts_with("Generated by") && a < b && b < c => format!("{} in T s on P{}", &l[..a], &l[c..]),
            _ => l.to_string(),
        })
        .map(|l| l + "\n")
        .collect()
}
