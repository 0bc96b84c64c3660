//! `plot::sweep_plot` and `plot::line_plot`: valid SVG and PNG, log axes,
//! Campbell per-rev lines, the damping panel only when there is damping.

use auxblade_cli::output::Inputs;
use auxblade_cli::plot::{line_plot, sweep_plot, LinePlot, NamedSeries, OverlaySeries, PlotTrack, SeriesStyle, SweepPlot};
use std::path::PathBuf;

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("plots-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Tracks over `xs`: frequency = (i+1)·(10 + x-dependent), damping `zeta`.
fn tracks(xs: &[f64], zeta: f64) -> Vec<PlotTrack> {
    (0..3)
        .map(|i| PlotTrack {
            id: i + 1,
            family: ["flap", "lag", "torsion"][i].to_string(),
            style: 0,
            points: xs.iter().map(|&x| (x, (i + 1) as f64 * (10.0 + (1.0 + x.abs()).ln()), zeta)).collect(),
        })
        .collect()
}

fn sweep(x_label: &str, xs: &[f64], zeta: f64) -> SweepPlot {
    SweepPlot {
        x_label: x_label.into(),
        log_x: false,
        campbell_rpm: false,
        unit_hz: false,
        tracks: tracks(xs, zeta),
        overlay: vec![OverlaySeries {
            label: "FE reference".into(),
            points: xs.iter().step_by(3).map(|&x| (x, 10.0 + (1.0 + x.abs()).ln())).collect(),
        }],
        families: vec![],
    }
}

/// Write `p` as SVG and PNG into `d`; return the SVG text.
fn both(d: &std::path::Path, p: &SweepPlot) -> String {
    let svg = d.join("p.svg");
    let png = d.join("p.png");
    sweep_plot(&svg, p, &Inputs::none()).unwrap();
    sweep_plot(&png, p, &Inputs::none()).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.len() > 1000 && bytes[..8] == PNG_SIGNATURE, "PNG signature");
    // Atomic writes leave no temporary files behind.
    let names: Vec<String> = std::fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names.len(), 2, "only the two plots: {names:?}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "SVG starts with <svg");
    assert!(text.trim_end().ends_with("</svg>"));
    text
}

#[test]
fn linear_sweep_svg_and_png_with_legend_and_axis_labels() {
    let d = dir("linear");
    let xs: Vec<f64> = (0..=18).map(|i| 5.0 * i as f64).collect();
    let svg = both(&d, &sweep("delta3 (deg)", &xs, 0.0));
    for s in ["delta3 (deg)", "frequency (rad/s)", "track 1 (flap)", "track 2 (lag)", "track 3 (torsion)", "FE reference"] {
        assert!(svg.contains(s), "SVG lacks `{s}`");
    }
    assert!(!svg.contains("damping ratio"), "no damping panel without damping");
    assert!(!svg.contains("1P"), "no per-rev lines unless Campbell");
}

#[test]
fn log_axis_drops_nonpositive_x_and_labels_decades() {
    let d = dir("log");
    let mut xs = vec![0.0];
    xs.extend((0..=24).map(|i| 10f64.powf(i as f64 / 4.0)));
    let mut p = sweep("k_beta (N m/rad)", &xs, 0.0);
    p.log_x = true;
    let svg = both(&d, &p);
    assert!(svg.contains("k_beta (N m/rad)"));
    for decade in ["1e3", "1e4", "1e5", "1e6"] {
        assert!(svg.contains(&format!("\n{decade}\n")) || svg.contains(&format!(">{decade}<")), "log tick {decade}");
    }
    // A linear axis over the same range would not label 1e3 and 1e4 both.
    p.log_x = false;
    let lin = both(&dir("log-as-linear"), &p);
    assert!(!(lin.contains("\n1e3\n") && lin.contains("\n1e4\n")));
}

#[test]
fn campbell_has_per_rev_lines_in_hz() {
    let d = dir("campbell");
    let rpm: Vec<f64> = (0..=40).map(|i| 10.0 * i as f64).collect();
    let mut p = sweep("rotor speed (rpm)", &rpm, 0.0);
    p.campbell_rpm = true;
    p.unit_hz = true;
    let svg = both(&d, &p);
    for n in 1..=6 {
        assert!(svg.contains(&format!("\n{n}P\n")), "per-rev label {n}P");
    }
    assert!(svg.contains("frequency (Hz)") && svg.contains("rotor speed (rpm)"));
    assert!(
        svg.contains("stroke-dasharray") || svg.matches("<polyline").count() > 6 || svg.matches("<line").count() > 50,
        "dashed per-rev lines"
    );
}

#[test]
fn damping_panel_only_with_damping() {
    let xs: Vec<f64> = (0..=10).map(f64::from).collect();
    let svg = both(&dir("damped"), &sweep("c_theta (N m s/rad)", &xs, 0.02));
    assert!(svg.contains("damping ratio"), "damping panel");
    let svg = both(&dir("tiny-damping"), &sweep("c_theta (N m s/rad)", &xs, 1e-12));
    assert!(!svg.contains("damping ratio"), "|damping| ≤ 1e-9 is no damping");
}

#[test]
fn empty_and_degenerate_sweeps_still_render() {
    let d = dir("empty");
    let p = SweepPlot { x_label: "x".into(), log_x: true, ..SweepPlot::default() };
    sweep_plot(&d.join("e.svg"), &p, &Inputs::none()).unwrap();
    let one = SweepPlot {
        x_label: "x".into(),
        tracks: vec![PlotTrack { id: 1, family: "flap".into(), style: 0, points: vec![(1.0, 5.0, 0.0), (2.0, f64::NAN, 0.0)] }],
        ..SweepPlot::default()
    };
    sweep_plot(&d.join("one.png"), &one, &Inputs::none()).unwrap();
}

#[test]
fn line_plot_svg_and_png() {
    let d = dir("line");
    let x: Vec<f64> = (0..=50).map(|i| i as f64 * 0.1).collect();
    let p = LinePlot {
        title: Some("moments".into()),
        x_label: "x (m)".into(),
        y_label: "M_eta (N m)".into(),
        series: vec![
            NamedSeries { label: "with".into(), points: x.iter().map(|&x| (x, x.sin())).collect(), style: SeriesStyle::Line },
            NamedSeries { label: "without".into(), points: x.iter().map(|&x| (x, x.sin() + 0.05)).collect(), style: SeriesStyle::Dashed },
            NamedSeries {
                label: "reference".into(),
                points: x.iter().step_by(5).map(|&x| (x, x.sin())).collect(),
                style: SeriesStyle::Markers,
            },
        ],
    };
    line_plot(&d.join("l.svg"), &p, &Inputs::none()).unwrap();
    line_plot(&d.join("l.png"), &p, &Inputs::none()).unwrap();
    let svg = std::fs::read_to_string(d.join("l.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    for s in ["moments", "x (m)", "M_eta (N m)", "with", "without", "reference"] {
        assert!(svg.contains(s), "SVG lacks `{s}`");
    }
    assert_eq!(std::fs::read(d.join("l.png")).unwrap()[..8], PNG_SIGNATURE);
}
