//! `auxblade paper`: every file is written, plots are valid and labelled,
//! CSVs have the documented shape, and the report states Table 1 within one
//! unit of the paper's last printed digit.

use auxblade_cli::paper::{paper_with, Fidelity, FILES};
use std::path::{Path, PathBuf};
use std::sync::LazyLock;

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

/// The quick report, written once for all tests.
static OUT: LazyLock<PathBuf> = LazyLock::new(|| {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("paper-quick-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let summary = paper_with(&d.join("nested"), Fidelity::Quick).expect("paper report");
    assert!(summary.contains("Table 1"), "summary: {summary}");
    d.join("nested")
});

fn read(name: &str) -> String {
    std::fs::read_to_string(OUT.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn every_file_exists_and_is_nonempty() {
    let expected = [
        "report.md",
        "table1.md",
        "table1.csv",
        "fig2.svg",
        "fig2.png",
        "fig2.csv",
        "fig3a.svg",
        "fig3a.png",
        "fig3a.csv",
        "fig3b.svg",
        "fig3b.png",
        "fig3b.csv",
        "fig3c.svg",
        "fig3c.png",
        "fig3c.csv",
        "fig4.svg",
        "fig4.png",
        "fig4.csv",
        "hinge.svg",
        "hinge.png",
        "hinge.csv",
        "campbell.svg",
        "campbell.png",
        "campbell.csv",
    ];
    let mut listed: Vec<&str> = FILES.to_vec();
    listed.sort();
    let mut want = expected.to_vec();
    want.sort();
    assert_eq!(listed, want, "FILES");
    for f in expected {
        let len = std::fs::metadata(OUT.join(f)).unwrap_or_else(|e| panic!("{f}: {e}")).len();
        assert!(len > 0, "{f} is empty");
    }
    // Atomic writes leave no temporary files.
    let n = std::fs::read_dir(&*OUT).unwrap().count();
    assert_eq!(n, expected.len(), "extra files in the output directory");
}

#[test]
fn plots_are_valid_and_labelled() {
    let labels: [(&str, &[&str]); 6] = [
        ("fig2", &["delta3 (deg)", "frequency (rad/s)", "FE, 120 elements", "track 3"]),
        ("fig3a", &["k_beta (N m/rad)", "frequency (rad/s)", "track 3 (flap)"]),
        ("fig3b", &["k_zeta (N m/rad)", "frequency (rad/s)", "track 2 (lag)"]),
        ("fig3c", &["k_theta (N m/rad)", "frequency (rad/s)", "track 2 (torsion)"]),
        ("fig4", &["x (m)", "M_eta / max |M_eta|", "with Eq. (29c)", "without Eq. (29c)"]),
        ("campbell", &["rotor speed (rpm)", "frequency (Hz)", "1P", "2P", "3P", "4P", "5P", "6P"]),
    ];
    for (stem, want) in labels {
        let svg = read(&format!("{stem}.svg"));
        assert!(svg.starts_with("<svg"), "{stem}.svg");
        for s in want {
            assert!(svg.contains(s), "{stem}.svg lacks `{s}`");
        }
        assert!(!svg.contains("damping ratio"), "{stem}: undamped, no damping panel");
        let png = std::fs::read(OUT.join(format!("{stem}.png"))).unwrap();
        assert_eq!(png[..8], PNG_SIGNATURE, "{stem}.png");
    }
}

/// Header fields and data rows; every field a number or empty.
fn csv(name: &str) -> (Vec<String>, Vec<Vec<Option<f64>>>) {
    let text = read(name);
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows: Vec<Vec<Option<f64>>> = lines
        .map(|l| {
            let f: Vec<Option<f64>> = l
                .split(',')
                .map(|v| if v.is_empty() { None } else { Some(v.parse::<f64>().unwrap_or_else(|e| panic!("{name}: `{v}`: {e}"))) })
                .collect();
            assert_eq!(f.len(), header.len(), "{name}: row `{l}`");
            f
        })
        .collect();
    (header, rows)
}

#[test]
fn csvs_have_the_documented_shape() {
    // Quick grids: δ3 every 10°, k = 0 and one value per decade 1..1e9,
    // 101 stations, 11 rotor speeds, 6 damping values × 2 modes.
    let cases: [(&str, &str, usize); 7] = [
        ("fig2.csv", "delta3_deg,ours_1_rad_s,ours_2_rad_s,ours_3_rad_s,fe_1_rad_s,fe_2_rad_s,fe_3_rad_s", 10),
        ("fig3a.csv", "k_beta,ours_1_rad_s,ours_2_rad_s,ours_3_rad_s,fe_1_rad_s,fe_2_rad_s,fe_3_rad_s", 11),
        ("fig3b.csv", "k_zeta,ours_1_rad_s,ours_2_rad_s,fe_1_rad_s,fe_2_rad_s", 11),
        ("fig3c.csv", "k_theta,ours_1_rad_s,ours_2_rad_s,fe_1_rad_s,fe_2_rad_s", 11),
        ("fig4.csv", "x_m,m_eta_with_29c,m_eta_without_29c,m_eta_fe", 101),
        (
            "table1.csv",
            "c_theta,mode,paper_present_re,paper_present_im,ours_re,ours_im,paper_exact_re,paper_exact_im,exact_re,exact_im,ours_dev_units,exact_dev_units",
            12,
        ),
        ("campbell.csv", "", 11),
    ];
    for (name, header, rows) in cases {
        let (h, r) = csv(name);
        if header.is_empty() {
            assert_eq!(h[0], "rpm");
            assert_eq!(h.len(), 7, "{name}: rpm and six tracks: {h:?}");
            assert!(h[1..].iter().all(|c| c.starts_with("track_") && c.ends_with("_hz")), "{h:?}");
        } else {
            assert_eq!(h.join(","), header, "{name} header");
        }
        assert_eq!(r.len(), rows, "{name} rows");
        // The x column and ours are always present.
        assert!(r.iter().all(|row| row[0].is_some() && row[1].is_some()), "{name}: missing values");
    }
    // FE columns are filled at the FE points (δ3 = 0, 30, 60, 90 in the quick grid).
    let (_, r) = csv("fig2.csv");
    assert_eq!(r.iter().filter(|row| row[4].is_some()).count(), 4);
    // Fig. 4 is normalised: largest |M| is 1; the root moment vanishes with (29c).
    let (_, r) = csv("fig4.csv");
    let max = r.iter().map(|row| row[1].unwrap().abs()).fold(0.0, f64::max);
    assert!((max - 1.0).abs() < 1e-12);
    assert!(r[0][1].unwrap().abs() < 1e-8 && r[0][2].unwrap().abs() > 1e-3);
}

/// The number after `marker` in report.md.
fn number_after(report: &str, marker: &str) -> f64 {
    let i = report.find(marker).unwrap_or_else(|| panic!("report.md lacks `{marker}`"));
    let rest = &report[i + marker.len()..];
    let end = rest.find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-')).unwrap_or(rest.len());
    rest[..end].parse().unwrap_or_else(|e| panic!("`{}`: {e}", &rest[..end]))
}

#[test]
fn report_states_every_comparison() {
    let r = read("report.md");
    let t1 = number_after(&r, "Table 1 (ours vs paper, present method): max deviation ");
    assert!(t1 <= 1.0, "Table 1 within one unit of the last printed digit: {t1}");
    let ex = number_after(&r, "Table 1 (exact solver vs paper, exact): max deviation ");
    assert!(ex < 2.0, "exact solver vs the paper's exact column: {ex}");
    for (fig, tol5, tol10) in [("Fig. 2", 0.025, 0.002), ("Fig. 3a", 0.015, 0.002), ("Fig. 3b", 0.005, 0.002), ("Fig. 3c", 0.015, 0.002)] {
        let e5 = number_after(&r, &format!("{fig} (5 coordinates) vs FE: max relative difference "));
        let e10 = number_after(&r, &format!("{fig} (10 coordinates) vs FE: max relative difference "));
        assert!(e5 <= tol5 && e10 <= tol10, "{fig}: {e5} (5), {e10} (10)");
    }
    // The outboard hinge: 10 coordinates within 0.5 % of FE.
    let h10 = number_after(&r, "Outboard hinge (10 coordinates) vs FE: max relative difference ");
    assert!(h10 <= 5e-3, "outboard hinge at 10 coordinates: {h10}");
    let root_with = number_after(&r, "root moment / max |M_eta|: ");
    assert!(root_with < 1e-8, "root moment with (29c): {root_with}");
    for link in ["(table1.md)", "(table1.csv)", "(fig2.png)", "(fig3a.svg)", "(fig3c.csv)", "(fig4.png)", "(campbell.png)"] {
        assert!(r.contains(link), "report.md lacks link {link}");
    }
    // Table 1 markdown has a row per (C, mode).
    let t = read("table1.md");
    assert_eq!(t.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| C_θ")).count(), 12);
}

#[test]
fn cli_paper_writes_the_report() {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("paper-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_auxblade"))
        .current_dir(crate::root())
        .args(["paper", "--out"])
        .arg(&d)
        .output()
        .unwrap();
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("wrote 24 files"));
    for f in FILES {
        assert!(d.join(f).metadata().map(|m| m.len() > 0).unwrap_or(false), "{f}");
    }
    // The full grids: δ3 every 2.5° (37 rows), 41 rotor speeds.
    assert_eq!(std::fs::read_to_string(d.join("fig2.csv")).unwrap().lines().count(), 38);
    assert_eq!(std::fs::read_to_string(d.join("campbell.csv")).unwrap().lines().count(), 42);
}
