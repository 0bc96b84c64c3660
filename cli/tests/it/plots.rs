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
        ..SweepPlot::default()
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
            NamedSeries {
                label: "with".into(),
                points: x.iter().map(|&x| (x, x.sin())).collect(),
                style: SeriesStyle::Line,
                marks: Vec::new(),
                colour: None,
            },
            NamedSeries {
                label: "without".into(),
                points: x.iter().map(|&x| (x, x.sin() + 0.05)).collect(),
                style: SeriesStyle::Dashed,
                marks: Vec::new(),
                colour: None,
            },
            NamedSeries {
                label: "reference".into(),
                points: x.iter().step_by(5).map(|&x| (x, x.sin())).collect(),
                style: SeriesStyle::Markers,
                marks: Vec::new(),
                colour: None,
            },
        ],
        log_x: false,
        x_range: None,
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

/// Whether `svg` has a text element reading exactly `t` (plotters writes
/// the text on its own line).
fn has_text(svg: &str, t: &str) -> bool {
    svg.contains(&format!("\n{t}\n")) || svg.contains(&format!(">{t}<"))
}

/// The CLI's response and shape plots, as SVG text: what each axis says.
fn cli_svg(args: &[&str], name: &str) -> String {
    let path = dir(name).join(format!("{name}.svg"));
    let mut a = args.to_vec();
    a.extend(["--plot", path.to_str().unwrap()]);
    let (code, _, err) = crate::cli::run(&a);
    assert_eq!(code, 0, "{err}");
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn bode_plots_take_a_log_axis_one_panel_per_unit_and_mark_the_driven_modes() {
    let svg = cli_svg(
        &[
            "respond",
            "--aux",
            "examples/constraints/tip_force.aux",
            "--blade",
            "examples/blades/paper_0rpm.toml",
            "--omega",
            "log:1:300:60",
            "--probe",
            "w@x=L",
            "--probe",
            "M_eta@x=0",
        ],
        "bode",
    );
    // Decades on the ω axis; the amplitude is the response to the loads, in
    // each probe's own unit, one panel each.
    for s in ["10", "100", "amplitude (dB re 1 m)", "amplitude (dB re 1 N m)", "phase (deg)"] {
        assert!(has_text(&svg, s), "Bode SVG lacks `{s}`");
    }
    assert!(svg.contains("response to the loads as written"));
    assert!(!svg.contains("SI unit"));
    // The modes marked are the flap modes in the band, numbered as `modes`
    // lists them (a tip flap force drives no lag or torsion mode of the
    // uncoupled blade): the labels of the first panel, grey text.
    assert!(has_text(&svg, "natural frequency (mode)"));
    let lines: Vec<&str> = svg.lines().collect();
    let labels: Vec<usize> = lines.windows(2).filter(|w| w[0].contains("fill=\"#5A5A5A\"")).map(|w| w[1].trim().parse().unwrap()).collect();
    let (_, out, _) = crate::cli::run(&[
        "modes",
        "--aux",
        "examples/constraints/tip_force.aux",
        "--blade",
        "examples/blades/paper_0rpm.toml",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let flap: Vec<usize> = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(_, m)| m["dominant"] == "flap" && (1.0..=300.0).contains(&m["frequency_rad_s"].as_f64().unwrap()))
        .map(|(i, _)| i + 1)
        .collect();
    assert!(
        flap.len() >= 4 && labels.len() == 2 * flap.len() && labels[..flap.len()] == flap[..],
        "marked {labels:?}, flap modes {flap:?}"
    );
}

#[test]
fn time_histories_put_each_unit_on_its_own_axis() {
    let svg = cli_svg(
        &["simulate", "--aux", "examples/constraints/pitch_input.aux", "--t-end", "0.05", "--probe", "phi@x=0", "--probe", "M_x@x=0"],
        "history",
    );
    assert!(svg.contains("probe (rad)") && svg.contains("probe (N m)") && !svg.contains("SI units"));
}

#[test]
fn shape_plots_mark_joints_name_zero_fields_and_take_amplitude_and_phase() {
    let svg = cli_svg(&["shapes", "--aux", "examples/constraints/outboard_hinge.aux", "--mode", "2"], "hinge");
    assert!(has_text(&svg, "joint") && svg.contains("v (lag) ≡ 0") && svg.contains("phi (torsion) ≡ 0"), "hinge shape");
    let svg = cli_svg(
        &[
            "shapes",
            "--aux",
            "examples/constraints/table1.aux",
            "--blade",
            "examples/blades/paper_0rpm.toml",
            "--set",
            "c_theta=100",
            "--mode",
            "5",
            "--complex",
            "amp-phase",
        ],
        "amp_phase",
    );
    assert!(svg.contains("amplitude (m, rad)") && svg.contains("phase (deg)") && !svg.contains(", Re"), "amp-phase shape");
}

/// A nearly flat curve is drawn with fractional pixel coordinates, not as a
/// staircase of whole-pixel steps (plotters rounds every vertex it writes).
#[test]
fn curves_keep_sub_pixel_coordinates() {
    let d = dir("fine");
    let xs: Vec<f64> = (0..=200).map(|i| i as f64).collect();
    let mut p = sweep("x (1)", &xs, 0.0);
    // 10 → 10.2 over 200 points: a rise of about one pixel in all.
    p.tracks[0].points = xs.iter().map(|&x| (x, 10.0 + 1e-3 * x, 0.0)).collect();
    let svg = both(&d, &p);
    let curve = svg.split("<polyline").find(|e| e.contains("clip-path=\"url(#fine0)\"")).expect("a full-precision curve");
    let pts = &curve[curve.find("points=\"").unwrap() + 8..];
    let ys: Vec<f64> = pts[..pts.find('"').unwrap()].split(' ').map(|q| q.split_once(',').unwrap().1.parse().unwrap()).collect();
    assert_eq!(ys.len(), 201);
    let distinct: std::collections::BTreeSet<i64> = ys.iter().map(|y| (y * 100.0).round() as i64).collect();
    assert!(distinct.len() > 100, "{} distinct heights: a staircase", distinct.len());
    assert!(ys.windows(2).all(|w| w[1] <= w[0]), "a rising frequency goes up the page monotonically");
}
