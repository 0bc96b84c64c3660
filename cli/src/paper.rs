//! `auxblade paper --out DIR`: every comparison of the paper's Sec. IV in one
//! run — Table 1, Figs. 2, 3a–c and 4, and a Campbell diagram of the δ3 = 30°
//! blade — as Markdown, CSV, SVG and PNG files, with a `report.md` that states
//! the largest error of every comparison.
//!
//! Set-ups are those of `tests/it/paper_table1.rs` and `tests/it/paper_figures.rs`:
//! the paper's sample blade ([`Blade::paper_sample`], 286 rpm; 0 rpm for
//! Table 1), five generalized coordinates per series, the `.aux` files of
//! `src/paper/cases/` (compiled into the binary, so the command runs from any
//! directory; byte for byte the files of the same names in the workspace's
//! `examples/constraints/`, which a test checks), and the in-project
//! finite-element model ([`auxblade_reference::fe`], 120 elements) as the
//! reference for the figures.

use crate::error::CliError;
use crate::output::{write_output, Inputs};
use crate::plot::{self, LinePlot, NamedSeries, OverlaySeries, PlotTrack, SeriesStyle, SweepPlot};
use auxblade::constraints::assemble::{assemble, jointed};
use auxblade::constraints::ConstraintSet;
use auxblade::modal::{self, Family, Kind, Mode, Options, Solution};
use auxblade::model::blade::{Blade, Coordinates};
use auxblade::model::structural::StructuralModel;
use auxblade::sweep::{track, PointResult};
use auxblade_reference::fe::{self, FeRoot, RootSlope};
use auxblade_reference::torsion_exact::torsion_bar_eigenvalues;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

const DELTA3_HINGE: &str = include_str!("paper/cases/delta3_hinge.aux");
const DELTA3_SINCOS: &str = include_str!("paper/cases/delta3_sincos.aux");
const ARTICULATED: &str = include_str!("paper/cases/articulated.aux");
const TABLE1: &str = include_str!("paper/cases/table1.aux");
const OUTBOARD_HINGE: &str = include_str!("paper/cases/outboard_hinge.aux");

/// Elements of the FE reference.
pub const FE_ELEMENTS: usize = 120;

/// Every file [`paper`] writes into its output directory.
pub const FILES: &[&str] = &[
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

/// Grid density of the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Fidelity {
    /// The report's grids: δ3 every 2.5° (FE every 10°), 4 spring values per
    /// decade (FE every decade), 41 rotor speeds.
    #[default]
    Full,
    /// Coarse grids for tests (δ3 every 10°, FE every 30°; one spring value
    /// per decade, FE every third decade; 11 rotor speeds). Same files, same
    /// set-ups, same FE element count.
    Quick,
}

struct Grids {
    d3_step: f64,
    d3_fe_step: f64,
    k_per_decade: usize,
    fe_decade_step: usize,
    campbell_points: usize,
}

impl Fidelity {
    fn grids(self) -> Grids {
        match self {
            Fidelity::Full => Grids { d3_step: 2.5, d3_fe_step: 10.0, k_per_decade: 4, fe_decade_step: 1, campbell_points: 41 },
            Fidelity::Quick => Grids { d3_step: 10.0, d3_fe_step: 30.0, k_per_decade: 1, fe_decade_step: 3, campbell_points: 11 },
        }
    }
}

fn internal(what: &str, e: impl std::fmt::Display) -> CliError {
    CliError::Internal(format!("{what}: {e}"))
}

fn load(name: &str, src: &str) -> Result<ConstraintSet, CliError> {
    ConstraintSet::from_text(name, src).map_err(|d| internal(name, format!("{d:?}")))
}

/// Solve `set` on `model` at rotor speed `omega` (rad/s) with overrides.
fn solve(model: &StructuralModel, set: &ConstraintSet, overrides: &[(&str, f64)], omega: f64) -> Result<Solution, CliError> {
    let o: Vec<(String, f64)> = overrides.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let p = set.bind(&o).map_err(|e| internal(&set.name, e))?;
    let model = jointed(model, set, &p).map_err(|e| internal(&set.name, e))?;
    let sys = assemble(&model, omega, set, &p).map_err(|e| internal(&set.name, e))?;
    modal::solve(&sys, &model.dofs(), &Options::default()).map_err(|e| internal(&set.name, e))
}

fn param_default(set: &ConstraintSet, name: &str) -> Result<f64, CliError> {
    set.param_index(name)
        .and_then(|i| set.params[i].default)
        .ok_or_else(|| internal(&set.name, format!("parameter `{name}` has no default")))
}

/// Frequencies (Im s, rad/s) of the oscillatory modes dominated by `family`,
/// plus one 0 for a rigid zero-frequency mode (s = 0) of that family.
fn family_freqs(sol: &Solution, family: Family) -> Vec<f64> {
    let mut out = Vec::new();
    let mut zero = false;
    for m in sol.modes.iter().filter(|m| m.dominant == family) {
        let [re, im] = m.eigenvalue;
        if im > 1e-6 {
            out.push(im);
        } else if re.hypot(im) < 1e-6 && !zero {
            zero = true;
            out.push(0.0);
        }
    }
    out.sort_by(f64::total_cmp);
    out
}

/// The FE counterpart of [`family_freqs`].
fn fe_family_freqs(sol: &fe::FeSolution, family: fe::Family) -> Vec<f64> {
    let mut out = Vec::new();
    let mut zero = false;
    for m in sol.modes.iter().chain(&sol.real_modes).filter(|m| m.dominant() == family) {
        if m.s.1 > 1e-6 {
            out.push(m.s.1);
        } else if m.s.0.hypot(m.s.1) < 1e-6 && !zero {
            zero = true;
            out.push(0.0);
        }
    }
    out.sort_by(f64::total_cmp);
    out
}

/// Oscillatory flap/torsion frequencies (lag excluded), as in Fig. 2.
fn flap_torsion(sol: &Solution) -> Vec<f64> {
    sol.modes.iter().filter(|m| m.dominant != Family::Lag && m.eigenvalue[1] > 1e-6).map(|m| m.eigenvalue[1]).collect()
}

fn fe_flap_torsion(sol: &fe::FeSolution) -> Vec<f64> {
    let mut v: Vec<f64> = sol.modes.iter().filter(|m| m.dominant() != fe::Family::Lag && m.s.1 > 1e-6).map(|m| m.s.1).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// The first `n` entries, padded with NaN.
fn first(v: &[f64], n: usize) -> Vec<f64> {
    (0..n).map(|i| v.get(i).copied().unwrap_or(f64::NAN)).collect()
}

/// A CSV cell: the one CSV number format, empty where there is no value.
fn csv_num(v: f64) -> String {
    if v.is_finite() {
        crate::formats::num(v)
    } else {
        String::new()
    }
}

/// `v` to `n` significant digits, plainly written when reasonable.
fn sig(v: f64, n: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&e) {
        return format!("{:.*e}", n.saturating_sub(1), v);
    }
    let decimals = (n as i32 - 1 - e).max(0) as usize;
    format!("{v:.decimals$}")
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-300)
}

/// Largest relative error of one comparison and where it occurs.
#[derive(Debug, Clone, Default)]
struct MaxErr {
    value: f64,
    at: String,
}

impl MaxErr {
    fn add(&mut self, err: f64, at: impl FnOnce() -> String) {
        if err.is_finite() && err >= self.value {
            self.value = err;
            self.at = at();
        }
    }
}

fn rel(got: f64, want: f64) -> f64 {
    if want.abs() < 1e-6 {
        // A zero-frequency (rigid) mode: compare absolutely (rad/s).
        (got - want).abs()
    } else {
        (got - want).abs() / want.abs()
    }
}

fn plot_both(stem: &str, out: &Path, draw: impl Fn(&Path) -> Result<(), Box<dyn std::error::Error>>) -> Result<(), CliError> {
    for ext in ["svg", "png"] {
        let path = out.join(format!("{stem}.{ext}"));
        draw(&path).map_err(|e| plot::plot_error(&path, e))?;
    }
    Ok(())
}

fn write(out: &Path, name: &str, text: &str) -> Result<(), CliError> {
    let path = out.join(name);
    write_output(Some(&path), text.as_bytes(), &Inputs::none())
}

// ---------------------------------------------------------------------------
// Table 1

/// (C_θ, present method [re1, im1, re2, im2], "exact" [same]) as printed.
const TABLE1_PAPER: [(f64, [f64; 4], [f64; 4]); 6] = [
    (0.01, [-0.234e-3, 114.8, -0.168e-2, 348.6], [-0.234e-3, 114.8, -0.169e-2, 348.1]),
    (0.1, [-0.234e-2, 114.8, -0.168e-1, 348.6], [-0.234e-2, 114.8, -0.169e-1, 348.1]),
    (1.0, [-0.234e-1, 114.8, -0.168, 348.6], [-0.234e-1, 114.8, -0.169, 348.1]),
    (1e2, [-2.308, 115.1, -15.55, 353.6], [-2.307, 115.1, -15.77, 353.2]),
    (1e3, [-7.616, 126.7, -9.399, 391.1], [-7.616, 126.7, -9.399, 391.0]),
    (1e4, [-0.9586, 130.9, -0.9605, 392.7], [-0.9585, 130.9, -0.9605, 392.7]),
];

/// Significant digits printed for each entry of a row (both columns).
fn table1_sig(c: f64) -> [i32; 4] {
    if c < 10.0 {
        [3, 4, 3, 4]
    } else {
        [4, 4, 4, 4]
    }
}

/// |got − printed| in units of the last printed digit.
fn units(got: f64, printed: f64, sig: i32) -> f64 {
    let ulp = 10f64.powi(printed.abs().log10().floor() as i32 - (sig - 1));
    (got - printed).abs() / ulp
}

struct Table1 {
    md: String,
    csv: String,
    /// Largest deviation of ours from the paper's present column (units).
    ours_units: MaxErr,
    /// Largest deviation of our exact solver from the paper's exact column.
    exact_units: MaxErr,
    /// Largest relative |ours − exact| / |exact| over all eigenvalues.
    ours_vs_exact: MaxErr,
}

fn table1() -> Result<Table1, CliError> {
    let blade = Blade::paper_sample().with_rpm(0.0);
    let model = StructuralModel::new(&blade);
    let set = load("table1.aux", TABLE1)?;
    let k = param_default(&set, "k_theta")?;
    let p = blade.props_at(0.0);
    let (gj, ip) = (p.torsion_stiffness, p.chordwise_inertia + p.flapwise_inertia);
    let rows: Vec<([f64; 4], [f64; 4])> = TABLE1_PAPER
        .par_iter()
        .map(|&(c, _, _)| {
            let sol = solve(&model, &set, &[("c_theta", c)], 0.0)?;
            let t: Vec<&Mode> =
                sol.modes.iter().filter(|m| m.kind == Kind::Blade && m.dominant == Family::Torsion && m.eigenvalue[1] > 1e-6).collect();
            if t.len() < 2 {
                return Err(internal("Table 1", format!("fewer than two torsion modes at C = {c}")));
            }
            let ours = [t[0].eigenvalue[0], t[0].eigenvalue[1], t[1].eigenvalue[0], t[1].eigenvalue[1]];
            let ex = torsion_bar_eigenvalues(gj, ip, blade.length, k, c, 2).map_err(|e| internal("exact torsion solver", e))?;
            let exact = [ex[0].s.re, ex[0].s.im, ex[1].s.re, ex[1].s.im];
            Ok((ours, exact))
        })
        .collect::<Result<_, _>>()?;
    let mut t = Table1 {
        md: String::new(),
        csv: String::from("c_theta,mode,paper_present_re,paper_present_im,ours_re,ours_im,paper_exact_re,paper_exact_im,exact_re,exact_im,ours_dev_units,exact_dev_units\n"),
        ours_units: MaxErr::default(),
        exact_units: MaxErr::default(),
        ours_vs_exact: MaxErr::default(),
    };
    let _ = writeln!(
        t.md,
        "# Table 1: torsion eigenvalues s (1/s) of the nonrotating blade, k_θ = {k} N m/rad\n\n\
         Ours: 5 torsion coordinates, `table1.aux`. Exact: `torsion_bar_eigenvalues` (uniform bar, root spring and damper).\n\
         Δ: deviation from the paper's printed value in units of its last printed digit (largest of Re and Im).\n\n\
         | C_θ (N m s/rad) | mode | paper, present method | ours | Δ ours | paper, exact | our exact solver | Δ exact |\n\
         |---:|---:|---|---|---:|---|---|---:|"
    );
    let cplx = |re: f64, im: f64, n: usize| format!("{} + {}i", sig(re, n), sig(im, n));
    for ((c, present, exact_p), (ours, exact)) in TABLE1_PAPER.iter().zip(&rows) {
        let sg = table1_sig(*c);
        for mode in 0..2 {
            let (r, i) = (2 * mode, 2 * mode + 1);
            let du = units(ours[r], present[r], sg[r]).max(units(ours[i], present[i], sg[i]));
            let de = units(exact[r], exact_p[r], sg[r]).max(units(exact[i], exact_p[i], sg[i]));
            let part = |k: usize| if k == r { "Re" } else { "Im" };
            for k in [r, i] {
                t.ours_units.add(units(ours[k], present[k], sg[k]), || format!("C = {c}, mode {}, {}", mode + 1, part(k)));
                t.exact_units.add(units(exact[k], exact_p[k], sg[k]), || format!("C = {c}, mode {}, {}", mode + 1, part(k)));
            }
            let (so, se) = (faer::c64::new(ours[r], ours[i]), faer::c64::new(exact[r], exact[i]));
            t.ours_vs_exact.add((so - se).norm() / se.norm(), || format!("C = {c}, mode {}", mode + 1));
            let _ = writeln!(
                t.md,
                "| {c} | {} | {} | {} | {du:.2} | {} | {} | {de:.2} |",
                mode + 1,
                cplx(present[r], present[i], sg[r].max(sg[i]) as usize),
                cplx(ours[r], ours[i], 6),
                cplx(exact_p[r], exact_p[i], sg[r].max(sg[i]) as usize),
                cplx(exact[r], exact[i], 6),
            );
            let _ = writeln!(
                t.csv,
                "{c},{},{},{},{},{},{},{},{},{},{du:.4},{de:.4}",
                mode + 1,
                present[r],
                present[i],
                csv_num(ours[r]),
                csv_num(ours[i]),
                exact_p[r],
                exact_p[i],
                csv_num(exact[r]),
                csv_num(exact[i])
            );
        }
    }
    Ok(t)
}

// ---------------------------------------------------------------------------
// Sweeps against FE (Figs. 2, 3a–c)

/// A sweep compared with the FE reference.
struct Compared {
    /// Largest relative difference vs FE, per coordinate count (5, 10).
    err: [MaxErr; 2],
}

const COUNTS: [usize; 2] = [5, 10];

/// The common part of Figs. 2 and 3: ours (5 coordinates) over `xs`, FE at
/// `fe_xs` (where ours with 5 and 10 coordinates are compared), CSV and plot.
#[allow(clippy::too_many_arguments)]
fn sweep_vs_fe(
    out: &Path,
    stem: &str,
    title: &str,
    x_name: &str,
    x_label: &str,
    log_x: bool,
    modes: usize,
    family: &str,
    xs: &[f64],
    fe_xs: &[f64],
    ours: impl Fn(&StructuralModel, f64) -> Result<Vec<f64>, CliError> + Sync,
    reference: impl Fn(&Blade, f64) -> Result<Vec<f64>, CliError> + Sync,
) -> Result<Compared, CliError> {
    let blades: Vec<Blade> = COUNTS.iter().map(|&n| Blade::paper_sample().with_coordinates(Coordinates::uniform(n))).collect();
    let models: Vec<StructuralModel> = blades.iter().map(StructuralModel::new).collect();
    let sweep: Vec<Vec<f64>> = xs.par_iter().map(|&x| ours(&models[0], x).map(|v| first(&v, modes))).collect::<Result<_, _>>()?;
    // FE points with ours at both coordinate counts.
    let at_fe: Vec<(Vec<f64>, [Vec<f64>; 2])> = fe_xs
        .par_iter()
        .map(|&x| {
            let r = first(&reference(&blades[0], x)?, modes);
            let a = first(&ours(&models[0], x)?, modes);
            let b = first(&ours(&models[1], x)?, modes);
            Ok((r, [a, b]))
        })
        .collect::<Result<_, CliError>>()?;
    let mut err = [MaxErr::default(), MaxErr::default()];
    for (&x, (r, o)) in fe_xs.iter().zip(&at_fe) {
        for (c, e) in err.iter_mut().enumerate() {
            for i in 0..modes {
                e.add(rel(o[c][i], r[i]), || format!("{x_name} = {}, mode {}", sig(x, 4), i + 1));
            }
        }
    }
    // CSV: one row per sweep value (FE columns filled where computed), then
    // FE values that are not on the sweep grid.
    let mut csv = String::from(x_name);
    for i in 1..=modes {
        let _ = write!(csv, ",ours_{i}_rad_s");
    }
    for i in 1..=modes {
        let _ = write!(csv, ",fe_{i}_rad_s");
    }
    csv.push('\n');
    let mut rows: Vec<(f64, Vec<f64>, Vec<f64>)> = xs
        .iter()
        .zip(&sweep)
        .map(|(&x, o)| {
            let fe = fe_xs.iter().position(|&f| same(f, x)).map(|j| at_fe[j].0.clone()).unwrap_or_else(|| vec![f64::NAN; modes]);
            (x, o.clone(), fe)
        })
        .collect();
    for (&x, (r, o)) in fe_xs.iter().zip(&at_fe) {
        if !xs.iter().any(|&s| same(s, x)) {
            rows.push((x, o[0].clone(), r.clone()));
        }
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (x, o, f) in &rows {
        let _ = write!(csv, "{}", csv_num(*x));
        for v in o.iter().chain(f) {
            let _ = write!(csv, ",{}", csv_num(*v));
        }
        csv.push('\n');
    }
    write(out, &format!("{stem}.csv"), &csv)?;
    let p = SweepPlot {
        x_label: x_label.to_string(),
        log_x,
        campbell_rpm: false,
        unit_hz: false,
        tracks: (0..modes)
            .map(|i| PlotTrack {
                id: i + 1,
                family: family.to_string(),
                style: 0,
                points: xs.iter().zip(&sweep).map(|(&x, o)| (x, o[i], 0.0)).collect(),
            })
            .collect(),
        overlay: vec![OverlaySeries {
            label: format!("FE, {FE_ELEMENTS} elements"),
            points: fe_xs.iter().zip(&at_fe).flat_map(|(&x, (r, _))| r.iter().map(move |&f| (x, f))).collect(),
        }],
        families: vec![],
        ..SweepPlot::default()
    };
    plot_both(stem, out, |path| plot::sweep_plot_titled(path, &p, Some(title), &Inputs::none()))?;
    Ok(Compared { err })
}

fn fig2(out: &Path, g: &Grids) -> Result<Compared, CliError> {
    let set = load("delta3_sincos.aux", DELTA3_SINCOS)?;
    let n = (90.0 / g.d3_step).round() as usize;
    let xs: Vec<f64> = (0..=n).map(|i| i as f64 * g.d3_step).collect();
    let nf = (90.0 / g.d3_fe_step).round() as usize;
    let fe_xs: Vec<f64> = (0..=nf).map(|i| i as f64 * g.d3_fe_step).collect();
    sweep_vs_fe(
        out,
        "fig2",
        "Fig. 2: first three flap/torsion frequencies vs delta3 (286 rpm)",
        "delta3_deg",
        "delta3 (deg)",
        false,
        3,
        "flap/torsion",
        &xs,
        &fe_xs,
        |m, deg| Ok(flap_torsion(&solve(m, &set, &[("d3", deg.to_radians())], m.omega())?)),
        |b, deg| {
            let s = fe::fe_modes(b, &FeRoot::delta3_hinge(deg.to_radians()), FE_ELEMENTS).map_err(|e| internal("FE", e))?;
            Ok(fe_flap_torsion(&s))
        },
    )
}

/// The paper's outboard hinge (its conclusions: conditions anywhere on the
/// blade): the first three flap frequencies of a clamped blade with a free
/// flap hinge at x = a·L (`outboard_hinge.aux`, 286 rpm), against a, with
/// FE markers (a double node at the hinge, `FeOptions::joints`).
fn hinge(out: &Path, g: &Grids) -> Result<Compared, CliError> {
    let set = load("outboard_hinge.aux", OUTBOARD_HINGE)?;
    let n = (0.8 / (g.d3_step / 90.0)).round() as usize;
    let xs: Vec<f64> = (0..=n).map(|i| 0.1 + 0.8 * i as f64 / n as f64).collect();
    let fe_xs: Vec<f64> = (1..=9).step_by(if g.d3_fe_step > 10.0 { 4 } else { 1 }).map(|i| i as f64 / 10.0).collect();
    sweep_vs_fe(
        out,
        "hinge",
        "Outboard flap hinge: first three flap frequencies vs hinge station (286 rpm)",
        "a",
        "hinge station a = x/L",
        false,
        3,
        "flap",
        &xs,
        &fe_xs,
        |m, a| Ok(family_freqs(&solve(m, &set, &[("a", a)], m.omega())?, Family::Flap)),
        |b, a| {
            let joints = vec![fe::FeJoint { family: fe::Family::Flap, x: a * b.length, k: 0.0, c: 0.0 }];
            let s = fe::fe_modes_with(b, &FeRoot::clamped(), &fe::FeOptions { joints, ..fe::FeOptions::new(FE_ELEMENTS) })
                .map_err(|e| internal("FE", e))?;
            Ok(fe_family_freqs(&s, fe::Family::Flap))
        },
    )
}

fn fig3(out: &Path, g: &Grids, fe_fam: fe::Family) -> Result<Compared, CliError> {
    let set = load("articulated.aux", ARTICULATED)?;
    let (stem, name, family, modes, what) = match fe_fam {
        fe::Family::Flap => ("fig3a", "k_beta", Family::Flap, 3, "first three flap"),
        fe::Family::Lag => ("fig3b", "k_zeta", Family::Lag, 2, "first two lag"),
        fe::Family::Torsion => ("fig3c", "k_theta", Family::Torsion, 2, "first two torsion"),
    };
    let pd = g.k_per_decade;
    let mut xs = vec![0.0];
    xs.extend((0..=9 * pd).map(|i| if i.is_multiple_of(pd) { 10f64.powi((i / pd) as i32) } else { 10f64.powf(i as f64 / pd as f64) }));
    let mut fe_xs = vec![0.0];
    fe_xs.extend((0..=9).step_by(g.fe_decade_step).map(|e| 10f64.powi(e)));
    let defaults = [param_default(&set, "k_zeta")?, param_default(&set, "k_beta")?, param_default(&set, "k_theta")?];
    let slot = fe_fam as usize;
    sweep_vs_fe(
        out,
        stem,
        &format!("Fig. 3{}: {what} frequencies vs {name} (286 rpm)", &stem[4..]),
        name,
        &format!("{name} (N m/rad)"),
        true,
        modes,
        family.name(),
        &xs,
        &fe_xs,
        |m, k| Ok(family_freqs(&solve(m, &set, &[(name, k)], m.omega())?, family)),
        |b, k| {
            let h = |i: usize| RootSlope::Hinge { k: if i == slot { k } else { defaults[i] }, c: 0.0 };
            let s = fe::fe_modes(b, &FeRoot::new(h(0), h(1), h(2)), FE_ELEMENTS).map_err(|e| internal("FE", e))?;
            Ok(fe_family_freqs(&s, fe_fam))
        },
    )
}

// ---------------------------------------------------------------------------
// Fig. 4

struct Fig4 {
    /// |M_eta(0)| / max |M_eta| with and without Eq. (29c), and FE.
    root_with: f64,
    root_without: f64,
    root_fe: f64,
    /// max over the span of |ours − FE| after normalisation (max |M| = 1),
    /// with and without (29c); and without (29c) beyond 10 % of the span.
    diff_with: f64,
    diff_without: f64,
    diff_without_outer: f64,
    /// The same as `diff_with` with 10 coordinates per series.
    diff_with_10: f64,
    freq_with: f64,
    freq_without: f64,
    freq_fe: f64,
}

/// `v / v[argmax |v|]`, and |v(0)| / max |v|.
fn normalise(v: &[f64]) -> (Vec<f64>, f64) {
    let (i, max) = v.iter().enumerate().fold((0, 0.0f64), |(bi, bm), (i, x)| if x.abs() > bm { (i, x.abs()) } else { (bi, bm) });
    if max == 0.0 {
        return (v.to_vec(), 0.0);
    }
    let s = v[i];
    (v.iter().map(|x| x / s).collect(), v[0].abs() / max)
}

fn fig4(out: &Path) -> Result<Fig4, CliError> {
    let set = load("articulated.aux", ARTICULATED)?;
    let mut without = set.clone();
    without.conditions.retain(|c| !c.origin.text.trim_start().starts_with("M_eta"));
    if without.conditions.len() + 1 != set.conditions.len() {
        return Err(internal("Fig. 4", "articulated.aux should have exactly one condition starting with M_eta"));
    }
    let blade = Blade::paper_sample();
    let model = StructuralModel::new(&blade);
    let points = 101;
    let second_flap = |model: &StructuralModel, s: &ConstraintSet| -> Result<(Vec<f64>, Vec<f64>, f64), CliError> {
        let sol = solve(model, s, &[("k_beta", 0.0)], model.omega())?;
        let flap: Vec<&Mode> = sol.modes.iter().filter(|m| m.dominant == Family::Flap && m.eigenvalue[1] > 1e-6).collect();
        let m = flap.get(1).ok_or_else(|| internal("Fig. 4", "no second flap mode"))?;
        let sh = modal::shapes::shape(model, m, points);
        Ok((sh.x, sh.fields.m_eta.iter().map(|z| z.re).collect(), m.eigenvalue[1]))
    };
    let (x, with, freq_with) = second_flap(&model, &set)?;
    let (_, wo, freq_without) = second_flap(&model, &without)?;
    let model10 = StructuralModel::new(&blade.with_coordinates(Coordinates::uniform(10)));
    let (_, with10, _) = second_flap(&model10, &set)?;
    let root = FeRoot::new(
        RootSlope::Hinge { k: param_default(&set, "k_zeta")?, c: 0.0 },
        RootSlope::Hinge { k: 0.0, c: 0.0 },
        RootSlope::Hinge { k: param_default(&set, "k_theta")?, c: 0.0 },
    );
    let fes = fe::fe_modes(&blade, &root, FE_ELEMENTS).map_err(|e| internal("FE", e))?;
    let fe_flap: Vec<&fe::FeMode> = fes.family_modes(fe::Family::Flap).into_iter().filter(|m| m.s.1 > 1e-6).collect();
    let fm = fe_flap.get(1).ok_or_else(|| internal("Fig. 4", "no second FE flap mode"))?;
    let fe_m: Vec<f64> = x.iter().map(|&xi| fes.flap_moment(fm, xi).re).collect();
    let (with_n, root_with) = normalise(&with);
    let (wo_n, root_without) = normalise(&wo);
    let (fe_n, root_fe) = normalise(&fe_m);
    let (with10_n, _) = normalise(&with10);
    let maxdiff = |a: &[f64], from: f64| {
        a.iter().zip(&fe_n).zip(&x).filter(|(_, &xi)| xi >= from).map(|((p, q), _)| (p - q).abs()).fold(0.0f64, f64::max)
    };
    let l = blade.length;
    let r = Fig4 {
        root_with,
        root_without,
        root_fe,
        diff_with: maxdiff(&with_n, 0.0),
        diff_without: maxdiff(&wo_n, 0.0),
        diff_without_outer: maxdiff(&wo_n, 0.1 * l),
        diff_with_10: maxdiff(&with10_n, 0.0),
        freq_with,
        freq_without,
        freq_fe: fm.s.1,
    };
    let mut csv = String::from("x_m,m_eta_with_29c,m_eta_without_29c,m_eta_fe\n");
    for i in 0..x.len() {
        let _ = writeln!(csv, "{},{},{},{}", csv_num(x[i]), csv_num(with_n[i]), csv_num(wo_n[i]), csv_num(fe_n[i]));
    }
    write(out, "fig4.csv", &csv)?;
    let zip = |v: &[f64]| x.iter().copied().zip(v.iter().copied()).collect::<Vec<_>>();
    let p = LinePlot {
        title: Some("Fig. 4: flap bending moment of the second flap mode, k_beta = 0 (286 rpm)".into()),
        x_label: "x (m)".into(),
        y_label: "M_eta / max |M_eta|".into(),
        series: vec![
            NamedSeries { label: "with Eq. (29c)".into(), points: zip(&with_n), style: SeriesStyle::Line, marks: Vec::new(), colour: None },
            NamedSeries {
                label: "without Eq. (29c)".into(),
                points: zip(&wo_n),
                style: SeriesStyle::Dashed,
                marks: Vec::new(),
                colour: None,
            },
            NamedSeries {
                label: format!("FE, {FE_ELEMENTS} elements"),
                points: zip(&fe_n).into_iter().step_by(4).collect(),
                style: SeriesStyle::Markers,
                marks: Vec::new(),
                colour: None,
            },
        ],
        log_x: false,
        x_range: None,
    };
    plot_both("fig4", out, |path| plot::line_plot(path, &p, &Inputs::none()))?;
    Ok(r)
}

// ---------------------------------------------------------------------------
// Campbell diagram

/// Follow the first `tracks` modes of the first point through `points`
/// with the library's tracker (the same Hungarian assignment on MAC and
/// eigenvalue continuity as `auxblade sweep`). Returns, per track, the index
/// of its mode at every point (`None` where the track has ended), and the
/// smallest MAC between neighbouring points along the tracks.
pub fn follow_tracks(points: &mut [PointResult], tracks: usize) -> (Vec<Vec<Option<usize>>>, f64) {
    let mut next_id = 0;
    if let Some(first) = points.first_mut() {
        track::start(&mut first.modes, &mut next_id);
    }
    for j in 1..points.len() {
        let (done, rest) = points.split_at_mut(j);
        track::link(&done[j - 1], &mut rest[0], &mut next_id);
    }
    let ids: Vec<usize> = points.first().map(|p| p.modes.iter().take(tracks).filter_map(|m| m.track).collect()).unwrap_or_default();
    let idx: Vec<Vec<Option<usize>>> =
        ids.iter().map(|&id| points.iter().map(|p| p.modes.iter().position(|m| m.track == Some(id))).collect()).collect();
    let mut min_mac = 1.0f64;
    for path in &idx {
        for j in 1..points.len() {
            if let (Some(a), Some(b)) = (path[j - 1], path[j]) {
                min_mac = min_mac.min(track::mac(points[j - 1].q(a), points[j].q(b)));
            }
        }
    }
    (idx, min_mac)
}

struct Campbell {
    min_mac: f64,
    tracks: usize,
}

fn campbell(out: &Path, g: &Grids) -> Result<Campbell, CliError> {
    let set = load("delta3_hinge.aux", DELTA3_HINGE)?;
    let model = StructuralModel::new(&Blade::paper_sample());
    let n = g.campbell_points.max(2);
    let rpms: Vec<f64> = (0..n).map(|i| 400.0 * i as f64 / (n - 1) as f64).collect();
    let sols: Vec<Solution> =
        rpms.par_iter().map(|&rpm| solve(&model, &set, &[], rpm * std::f64::consts::PI / 30.0)).collect::<Result<_, _>>()?;
    const TRACKS: usize = 6;
    // Candidates: the lowest TRACKS + 4 modes, so that a mode can move up
    // through the cut without being lost.
    let mut points: Vec<PointResult> = sols
        .iter()
        .zip(&rpms)
        .enumerate()
        .map(|(j, (s, &rpm))| {
            let k = s.modes.len().min(TRACKS + 4);
            PointResult::from_modes(j, vec![rpm], rpm * std::f64::consts::PI / 30.0, &s.modes[..k])
        })
        .collect();
    let (idx, min_mac) = follow_tracks(&mut points, TRACKS);
    let steps: Vec<&[Mode]> = sols.iter().map(|s| &s.modes[..s.modes.len().min(TRACKS + 4)]).collect();
    let family_of = |path: &[Option<usize>]| -> &'static str {
        let mut count = [0usize; 3];
        for (j, c) in path.iter().enumerate() {
            if let Some(c) = c {
                count[steps[j][*c].dominant.family as usize] += 1;
            }
        }
        let best = (0..3).max_by_key(|&i| count[i]).unwrap_or(0);
        [Family::Lag, Family::Flap, Family::Torsion][best].name()
    };
    let tracks: Vec<PlotTrack> = idx
        .iter()
        .enumerate()
        .map(|(t, path)| PlotTrack {
            id: t + 1,
            family: family_of(path).to_string(),
            style: 0,
            points: path
                .iter()
                .enumerate()
                .map(|(j, c)| match c {
                    Some(c) => (rpms[j], steps[j][*c].frequency_hz, steps[j][*c].damping_ratio),
                    None => (rpms[j], f64::NAN, f64::NAN),
                })
                .collect(),
        })
        .collect();
    let mut csv = String::from("rpm");
    for t in &tracks {
        let _ = write!(csv, ",track_{}_{}_hz", t.id, t.family);
    }
    csv.push('\n');
    for (j, rpm) in rpms.iter().enumerate() {
        let _ = write!(csv, "{}", csv_num(*rpm));
        for t in &tracks {
            let _ = write!(csv, ",{}", csv_num(t.points[j].1));
        }
        csv.push('\n');
    }
    write(out, "campbell.csv", &csv)?;
    let p =
        SweepPlot { x_label: "rotor speed (rpm)".into(), log_x: false, campbell_rpm: true, unit_hz: true, tracks, ..SweepPlot::default() };
    let k = p.tracks.len();
    plot_both("campbell", out, |path| {
        plot::sweep_plot_titled(path, &p, Some("Campbell diagram, delta3 = 30 deg hinge (tracks by eigenvector MAC)"), &Inputs::none())
    })?;
    Ok(Campbell { min_mac, tracks: k })
}

// ---------------------------------------------------------------------------
// The report

/// Write the whole paper report into `out` (created if missing); returns a
/// short summary for stdout.
pub fn paper(out: &Path) -> Result<String, CliError> {
    paper_with(out, Fidelity::Full)
}

/// [`paper`] with a choice of grid density; both write every file of
/// [`FILES`].
pub fn paper_with(out: &Path, fidelity: Fidelity) -> Result<String, CliError> {
    let start = Instant::now();
    std::fs::create_dir_all(out).map_err(|e| CliError::User(format!("error: cannot create `{}`: {e}", out.display())))?;
    let g = fidelity.grids();
    // The figures are independent: run them side by side (each also
    // parallelises its own sweep).
    let ((t1, f2), ((f3a, f3b), ((f3c, hg), (f4, cb)))) = rayon::join(
        || rayon::join(table1, || fig2(out, &g)),
        || {
            rayon::join(
                || rayon::join(|| fig3(out, &g, fe::Family::Flap), || fig3(out, &g, fe::Family::Lag)),
                || {
                    rayon::join(
                        || rayon::join(|| fig3(out, &g, fe::Family::Torsion), || hinge(out, &g)),
                        || rayon::join(|| fig4(out), || campbell(out, &g)),
                    )
                },
            )
        },
    );
    let (t1, f2, f3a, f3b, f3c, hg, f4, cb) = (t1?, f2?, f3a?, f3b?, f3c?, hg?, f4?, cb?);
    write(out, "table1.md", &t1.md)?;
    write(out, "table1.csv", &t1.csv)?;
    let secs = start.elapsed().as_secs_f64();

    let mut r = String::new();
    let _ = writeln!(
        r,
        "# auxblade: the paper's Sec. IV, reproduced\n\n\
         Generated by `auxblade paper` ({} grids) in {secs:.1} s on {} thread(s).\n\
         Our method: the paper's sample blade, 5 generalized coordinates per series unless stated;\n\
         reference for the figures: the in-project finite-element model with {FE_ELEMENTS} elements.\n",
        match fidelity {
            Fidelity::Full => "full",
            Fidelity::Quick => "quick",
        },
        rayon::current_num_threads()
    );
    let _ = writeln!(r, "## Largest errors\n");
    let _ = writeln!(
        r,
        "- Table 1 (ours vs paper, present method): max deviation {:.2} units of the last printed digit ({}).",
        t1.ours_units.value, t1.ours_units.at
    );
    let _ = writeln!(
        r,
        "- Table 1 (exact solver vs paper, exact): max deviation {:.2} units of the last printed digit ({}).",
        t1.exact_units.value, t1.exact_units.at
    );
    let _ =
        writeln!(r, "- Table 1 (ours vs exact solver): max relative difference {:.2e} ({}).", t1.ours_vs_exact.value, t1.ours_vs_exact.at);
    for (name, c) in [("Fig. 2", &f2), ("Fig. 3a", &f3a), ("Fig. 3b", &f3b), ("Fig. 3c", &f3c), ("Outboard hinge", &hg)] {
        for (k, n) in COUNTS.iter().enumerate() {
            let _ = writeln!(r, "- {name} ({n} coordinates) vs FE: max relative difference {:.2e} ({}).", c.err[k].value, c.err[k].at);
        }
    }
    let _ = writeln!(
        r,
        "- Fig. 4: root moment / max |M_eta|: {:.1e} with Eq. (29c), {:.3} without (FE: {:.1e}).",
        f4.root_with, f4.root_without, f4.root_fe
    );
    let _ = writeln!(
        r,
        "- Fig. 4 vs FE (normalised to max |M_eta| = 1): max difference {:.3} with Eq. (29c), {:.3} without ({:.3} beyond 10 % of the span); {:.3} with (29c) and 10 coordinates.",
        f4.diff_with, f4.diff_without, f4.diff_without_outer, f4.diff_with_10
    );
    let _ = writeln!(r, "- Campbell diagram: {} tracks, smallest MAC between neighbouring speeds {:.3}.\n", cb.tracks, cb.min_mac);

    let _ = writeln!(r, "## Table 1\n\n[table1.md](table1.md), [table1.csv](table1.csv)\n");
    let _ = writeln!(r, "{}", t1.md.split_once("\n\n").map(|(_, b)| b).unwrap_or(&t1.md));
    let fig = |r: &mut String, stem: &str, head: &str, text: &str| {
        let _ = writeln!(r, "## {head}\n\n{text}\n\n![{head}]({stem}.png)\n\n[{stem}.svg]({stem}.svg), [{stem}.png]({stem}.png), [{stem}.csv]({stem}.csv)\n");
    };
    fig(
        &mut r,
        "fig2",
        "Fig. 2: δ3 sweep",
        &format!(
            "First three flap/torsion frequencies against δ3 at 286 rpm (`delta3_sincos.aux`, so 90° is included), FE markers (`FeRoot::delta3_hinge`). \
             Max relative difference vs FE: {:.2e} with 5 coordinates ({}), {:.2e} with 10 ({}).",
            f2.err[0].value, f2.err[0].at, f2.err[1].value, f2.err[1].at
        ),
    );
    for (stem, head, c, what, note) in [
        ("fig3a", "Fig. 3a: flap root spring", &f3a, "first three flap frequencies against k_beta", ""),
        (
            "fig3b",
            "Fig. 3b: lag root spring",
            &f3b,
            "first two lag frequencies against k_zeta",
            " At k_zeta = 0 the rigid lag rotation has zero frequency and counts as the first lag mode (in ours and in the FE).",
        ),
        ("fig3c", "Fig. 3c: pitch root spring", &f3c, "first two torsion frequencies against k_theta", ""),
    ] {
        fig(
            &mut r,
            stem,
            head,
            &format!(
                "The {what} (`articulated.aux`, the other springs at their defaults, no damping), log axis; k = 0 is in the CSV only.{note} \
                 Max relative difference vs FE: {:.2e} with 5 coordinates ({}), {:.2e} with 10 ({}).",
                c.err[0].value, c.err[0].at, c.err[1].value, c.err[1].at
            ),
        );
    }
    fig(
        &mut r,
        "fig4",
        "Fig. 4: flap bending moment",
        &format!(
            "M_eta along the span of the second flap mode at k_beta = 0, with and without the natural condition Eq. (29c), \
             and the FE moment of the corresponding FE mode; each curve divided by its value at its largest |M_eta|. \
             Frequencies: {:.4} rad/s with (29c), {:.4} without, FE {:.4}. \
             Root moment / max: {:.1e} with (29c), {:.3} without; max difference from FE {:.3} with, {:.3} without ({:.3} beyond x = 0.1 L); \
             with (29c) and 10 coordinates per series the difference from FE is {:.3} (the 5-coordinate moment is a truncated series).",
            f4.freq_with,
            f4.freq_without,
            f4.freq_fe,
            f4.root_with,
            f4.root_without,
            f4.diff_with,
            f4.diff_without,
            f4.diff_without_outer,
            f4.diff_with_10
        ),
    );
    fig(
        &mut r,
        "hinge",
        "Outboard flap hinge",
        &format!(
            "The paper's conclusions claim conditions anywhere on the blade. A clamped blade with a free flap hinge at x = a·L \
             (`outboard_hinge.aux`: the enriched basis of docs/joints.md), first three flap frequencies against a at 286 rpm, \
             FE markers with a double node at the hinge. Max relative difference vs FE: {:.2e} with 5 coordinates ({}), {:.2e} with 10 ({}).",
            hg.err[0].value, hg.err[0].at, hg.err[1].value, hg.err[1].at
        ),
    );
    let _ = writeln!(
        r,
        "## Campbell diagram\n\nThe δ3 = 30° blade (`delta3_hinge.aux`) from 0 to 400 rpm ({} speeds), frequencies in Hz, per-rev lines 1P–6P. \
         Modes are followed between neighbouring speeds by the largest eigenvector MAC (greedy); the smallest MAC accepted is {:.3}.\n\n\
         ![Campbell diagram](campbell.png)\n\n[campbell.svg](campbell.svg), [campbell.png](campbell.png), [campbell.csv](campbell.csv)",
        g.campbell_points, cb.min_mac
    );
    write(out, "report.md", &r)?;

    let mut s = format!("wrote {} files to {} in {secs:.1} s\n", FILES.len(), out.display());
    let _ = writeln!(
        s,
        "Table 1: ours vs paper max {:.2} units of the last digit; exact solver vs paper max {:.2}",
        t1.ours_units.value, t1.exact_units.value
    );
    for (name, c) in [("Fig. 2", &f2), ("Fig. 3a", &f3a), ("Fig. 3b", &f3b), ("Fig. 3c", &f3c), ("Outboard hinge", &hg)] {
        let _ = writeln!(s, "{name}: max relative difference vs FE {:.2e} (5 coordinates), {:.2e} (10)", c.err[0].value, c.err[1].value);
    }
    let _ = writeln!(s, "Fig. 4: root/max {:.1e} with (29c), {:.3} without", f4.root_with, f4.root_without);
    Ok(s)
}
