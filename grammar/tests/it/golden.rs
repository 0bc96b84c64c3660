//! Golden diagnostics: the exact wording users read. For each bad input the
//! `line:col: message (hint: ...)` lines must equal `tests/golden/NAME.txt`.
//!
//! After an intended wording change, regenerate with
//! `BLESS=1 cargo test -p auxblade-grammar --test golden` and review the diff.

use auxblade_grammar::compile;
use std::path::PathBuf;

const CASES: &[(&str, &str)] = &[
    // Joints.
    ("joint_side", "at x = 0: v' = 0; w' = 0; phi = 0\nat x = 0.3*L: flap hinge\n  w' = 0\n  load on phi = -3*phi\n"),
    (
        "rotor",
        "\
hub coordinate early
rotor: 2 blades
rotor: 3 blades
hub coordinate teeter: inertia -1, spring 2, spring 3
hub coordinate teeter
at x = 0:
  w'[3] - teeter = 0
  w'[1] - w' = 0
  M_eta[1]*M_eta[2] = 0
  jump(teeter) = 0
  load on v[1] = 2
  spring 4 on v'[1] - 1
  w'[1] - teeterr = 0
hub coordinate late
",
    ),
    ("joint_option_twice", "at x = 0.5*L: lag hinge, spring 1, damper 2, spring 3\n"),
    ("joint_release_bad", "at x = 0.5*L: release w''\n"),
    ("joint_release_moment", "at x = 0.5*L: release M_eta\n"),
    ("joint_side_nested", "at x = 0.5*L: flap hinge; jump(inboard(w')) = 0\n"),
    (
        "syntax_missing_rhs",
        "\
param d3 = 30 deg
at x = 0:
  w' * tan(d3) - phi =
",
    ),
    (
        "syntax_missing_colon",
        "\
at x = 0.5*L
  w = 0
",
    ),
    (
        "unknown_names",
        "\
param k_flap = 1e4
at x = 0:
  EI_flapp * w'' = M_eta
  spring k_flp on w'
  sine(0.1) * phi = zork
",
    ),
    (
        "params",
        "\
param k = 1
param GJ = 2
param k = 3
param a
param b = a + 1
param c = L
",
    ),
    (
        "nonlinear",
        "\
at x = 0:
  dot(w' * phi) = 0
  jump(sin(phi)) = 0
  ddot(1 / w) = 0
  w^2 = sin(t)*phi
  spring 3*w on w
  load on w = ddot(w)*w
",
    ),
    (
        "derivative_orders",
        "\
param k = 1
at x = 0:
  w'''' = 0
  phi''' = 0
  w + ddot(w') = 0
  load on w = dot(dot(ddot(w)))
  k' * w = 0
",
    ),
    (
        "blocks_and_targets",
        "\
w = 0
at x = -1:
  v = 0
at x = 0:
  spring 3 on M_x
  2 = 3
",
    ),
];

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden")
}

fn render(src: &str) -> String {
    match compile(src) {
        Ok(_) => panic!("golden input compiled:\n{src}"),
        Err(ds) => ds.0.iter().map(|d| d.plain(src) + "\n").collect(),
    }
}

#[test]
fn golden_diagnostics() {
    let bless = std::env::var_os("BLESS").is_some();
    let mut mismatches = Vec::new();
    for (name, src) in CASES {
        let got = render(src);
        let path = golden_dir().join(format!("{name}.txt"));
        if bless {
            std::fs::create_dir_all(golden_dir()).unwrap();
            std::fs::write(&path, &got).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e} (run with BLESS=1 to create it)", path.display()));
        if got != want {
            mismatches.push(format!("--- {name}: want\n{want}--- got\n{got}"));
        }
    }
    assert!(mismatches.is_empty(), "golden mismatches (BLESS=1 to update):\n{}", mismatches.join("\n"));
}

#[test]
fn every_golden_file_has_a_case() {
    let Ok(dir) = std::fs::read_dir(golden_dir()) else {
        return;
    };
    for entry in dir {
        let name = entry.unwrap().file_name().into_string().unwrap();
        let stem = name.strip_suffix(".txt").unwrap_or(&name);
        assert!(CASES.iter().any(|(n, _)| *n == stem), "stale golden file {name}");
    }
}
