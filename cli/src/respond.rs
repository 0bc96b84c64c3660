//! `auxblade simulate` and `auxblade respond`: the time response and the
//! frequency or periodic response of a [`Study`] (issue 15,
//! docs/response.md), with probes, CSV or JSON histories and plots.

use crate::args::{ProblemArgs, ShapeFormat};
use crate::cli::{load_study, load_study_for, solve};
use crate::error::CliError;
use crate::formats::push_num;
use crate::load::{print_notices, render, user};
use crate::plot::{LinePlot, NamedSeries, SeriesStyle};
use auxblade::front::response::ResponseProblem;
use auxblade::front::{Notice, RespondRequest, SimulateRequest, Start};
use auxblade::response::{self, Harmonic, Probe, ProbeError, ResponseError, SimulateOptions, TimeHistory};
use auxblade::Study;
use std::fmt::Write as _;
use std::path::Path;

/// Compile every `--probe`, rendering a malformed one with miette.
fn probes(study: &Study, texts: &[String]) -> Result<Vec<Probe>, CliError> {
    let mut out: Vec<Probe> = Vec::new();
    for t in texts {
        let p = Probe::new(study, t).map_err(|e| probe_error(t, e))?;
        if out.iter().any(|q| q.name == p.name) {
            return Err(user(format!("error: --probe {t} is given twice")));
        }
        out.push(p);
    }
    Ok(out)
}

fn probe_error(text: &str, e: ProbeError) -> CliError {
    match e {
        ProbeError::Syntax { diagnostics, .. } => {
            let name = "--probe".to_string();
            let rendered: String = diagnostics.0.iter().map(|d| crate::diagnostics::render(&name, text, d)).collect();
            user(rendered)
        }
        e => user(format!("error: {e}")),
    }
}

fn response_error(study: &Study, error: ResponseError) -> CliError {
    render(ResponseProblem::Solve { set: study.set.name.clone(), error }.into())
}

/// `--initial mode=K,amplitude=A`.
fn parse_initial_mode(s: &str) -> Result<(usize, f64), CliError> {
    let bad = || {
        user(format!(
            "error: --initial {s}: expected mode=K,amplitude=A (K as printed by `modes`, A the largest generalized coordinate at t = 0)"
        ))
    };
    let mut k = None;
    let mut a = None;
    for part in s.split(',') {
        let (name, v) = part.split_once('=').ok_or_else(bad)?;
        match name.trim() {
            "mode" => k = Some(v.trim().parse::<usize>().map_err(|_| bad())?),
            "amplitude" => a = Some(v.trim().parse::<f64>().map_err(|_| bad())?),
            _ => return Err(bad()),
        }
    }
    match (k, a) {
        (Some(k), Some(a)) if k >= 1 && a.is_finite() => Ok((k, a)),
        (Some(k), None) if k >= 1 => Ok((k, auxblade::front::response::DEFAULT_AMPLITUDE)),
        _ => Err(bad()),
    }
}

/// q(0) (and q̇(0)) from a file: N or 2N numbers, separated by commas,
/// spaces or newlines (`#` comments and a header line of names allowed).
fn read_initial(path: &Path, n: usize) -> Result<(Vec<f64>, Vec<f64>), CliError> {
    crate::output::register_input(path);
    let text = std::fs::read_to_string(path).map_err(|e| user(format!("error: cannot read `{}`: {e}", path.display())))?;
    let mut vals = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for tok in line.split([',', ' ', '\t', ';']).map(str::trim).filter(|t| !t.is_empty()) {
            match tok.parse::<f64>() {
                Ok(v) if v.is_finite() => vals.push(v),
                Ok(_) => return Err(user(format!("error: {}:{}: `{tok}` is not finite", path.display(), ln + 1))),
                Err(_) if ln == 0 && vals.is_empty() => {} // a header of names
                Err(_) => return Err(user(format!("error: {}:{}: `{tok}` is not a number", path.display(), ln + 1))),
            }
        }
    }
    match vals.len() {
        m if m == n => Ok((vals, vec![0.0; n])),
        m if m == 2 * n => Ok((vals[..n].to_vec(), vals[n..].to_vec())),
        m => Err(user(format!(
            "error: {}: {m} values; this problem has N = {n} coordinates: give q (N values) or q then q̇ (2N)",
            path.display()
        ))),
    }
}

/// The options of `simulate`, as parsed.
pub struct SimulateArgs<'a> {
    pub t_end: f64,
    pub dt: Option<f64>,
    pub rho_inf: f64,
    pub omega: Option<f64>,
    pub initial: Option<&'a str>,
    pub initial_file: Option<&'a Path>,
    pub probes: &'a [String],
    pub every: usize,
    pub format: ShapeFormat,
    pub out: Option<&'a Path>,
    pub plot: Option<&'a Path>,
}

/// `auxblade simulate`.
/// `--out` and `--plot` naming one file would write one over the other.
fn distinct(out: Option<&Path>, plot: Option<&Path>) -> Result<(), CliError> {
    if let (Some(o), Some(p)) = (out, plot) {
        let canon = |x: &Path| std::fs::canonicalize(x).unwrap_or_else(|_| x.to_path_buf());
        if o == p || canon(o) == canon(p) {
            return Err(user(format!("error: --out and --plot are the same file `{}`: give the plot its own name", o.display())));
        }
    }
    Ok(())
}

pub fn simulate(a: &ProblemArgs, s: &SimulateArgs<'_>) -> Result<String, CliError> {
    distinct(s.out, s.plot)?;
    if let Some(path) = s.plot {
        crate::plot::check_path(path)?;
    }
    if let Some(out) = s.out {
        crate::output::check_not_input(out)?;
    }
    let study = load_study_for(a, true)?;
    let probes = probes(&study, s.probes)?;
    let start = match (s.initial, s.initial_file) {
        (Some(_), Some(_)) => return Err(user("error: give --initial or --initial-file, not both")),
        (Some(text), None) => {
            let (k, amplitude) = parse_initial_mode(text)?;
            Start::Mode { k, amplitude }
        }
        (None, Some(path)) => {
            let (q, v) = read_initial(path, study.system.n())?;
            Start::State { q, v }
        }
        (None, None) => Start::Rest,
    };
    let request = SimulateRequest {
        t_end: s.t_end,
        dt: s.dt,
        rho_inf: s.rho_inf,
        omega: s.omega,
        start,
        every: s.every,
        show_artefacts: a.show_artefacts,
    };
    let (opts, notices) = request.prepare(&study).map_err(render)?;
    print_notices(&notices);
    let hist = response::simulate(&study, &probes, &opts).map_err(|e| response_error(&study, e))?;
    print_notices(&hist.warnings.iter().map(|w| Notice::Response { set: study.set.name.clone(), warning: w.clone() }).collect::<Vec<_>>());
    let body = match s.format {
        ShapeFormat::Csv => history_csv(&study, &probes, &hist),
        ShapeFormat::Json => history_json(&study, &probes, &hist, &opts)?,
    };
    if let Some(path) = s.plot {
        let series = probes
            .iter()
            .zip(&hist.probes)
            .map(|(p, ys)| NamedSeries {
                label: p.name.clone(),
                points: hist.t.iter().copied().zip(ys.iter().copied()).collect(),
                style: SeriesStyle::Line,
            })
            .collect();
        let plot = LinePlot {
            title: Some(format!("{}: time response", study.set.name)),
            x_label: "t (s)".into(),
            y_label: "probe (SI units)".into(),
            series,
        };
        if probes.is_empty() {
            eprintln!("note: --plot draws the probes; none were given (--probe Q@x=X)");
        }
        crate::plot::line_plot(path, &plot).map_err(|e| crate::plot::plot_error(path, e))?;
    }
    emit(s.out, body)
}

fn emit(out: Option<&Path>, body: String) -> Result<String, CliError> {
    match out {
        Some(path) => {
            crate::output::write_output(Some(path), body.as_bytes())?;
            Ok(String::new())
        }
        None => Ok(body),
    }
}

fn history_csv(study: &Study, probes: &[Probe], h: &TimeHistory) -> String {
    let mut out = String::from("t");
    for p in probes {
        let _ = write!(out, ",{}", p.name);
    }
    for n in study.coordinate_names().iter().chain(&study.multiplier_names()) {
        let _ = write!(out, ",{n}");
    }
    out.push('\n');
    for k in 0..h.t.len() {
        push_num(&mut out, h.t[k]);
        for p in &h.probes {
            out.push(',');
            push_num(&mut out, p[k]);
        }
        for v in h.q[k].iter().chain(&h.lambda[k]) {
            out.push(',');
            push_num(&mut out, *v);
        }
        out.push('\n');
    }
    out
}

fn history_json(study: &Study, probes: &[Probe], h: &TimeHistory, o: &SimulateOptions) -> Result<String, CliError> {
    let alpha = response::Alpha::new(o.rho_inf);
    let v = serde_json::json!({
        "aux": study.set.name,
        "scheme": {
            "method": "index-3 generalized-alpha (Arnold-Bruls), second order",
            "rho_inf": alpha.rho_inf, "alpha_m": alpha.alpha_m, "alpha_f": alpha.alpha_f,
            "gamma": alpha.gamma, "beta": alpha.beta, "dt_s": h.dt,
        },
        "max_condition_residual": h.max_residual,
        "t_s": h.t,
        "probes": probes.iter().zip(&h.probes).map(|(p, ys)| serde_json::json!({"name": p.name, "x_m": p.x, "values": ys})).collect::<Vec<_>>(),
        "coordinates": study.coordinate_names(),
        "q": h.q,
        "multipliers": study.multiplier_names(),
        "lambda": h.lambda,
        "energy_j": h.energy,
    });
    serde_json::to_string_pretty(&v).map(|s| s + "\n").map_err(|e| CliError::Internal(e.to_string()))
}

/// What `respond` computes.
pub enum RespondMode<'a> {
    /// `--omega SPEC` (rad/s).
    Omega(&'a str),
    /// `--harmonics A..B` or `--harmonics 1,2,4`.
    Harmonics(&'a str),
}

/// Parse `A..B` or a list `a,b,c` of harmonic numbers.
fn parse_harmonics(s: &str) -> Result<Vec<usize>, CliError> {
    let bad = || user(format!("error: --harmonics {s}: expected K1..K2 or a list K1,K2,… of whole numbers ≥ 0 (at most 256)"));
    let ks: Vec<usize> = if let Some((a, b)) = s.split_once("..") {
        let (a, b) = (a.trim().parse::<usize>().map_err(|_| bad())?, b.trim().parse::<usize>().map_err(|_| bad())?);
        if b < a {
            return Err(bad());
        }
        (a..=b).collect()
    } else {
        s.split(',').map(|k| k.trim().parse::<usize>().map_err(|_| bad())).collect::<Result<_, _>>()?
    };
    if ks.is_empty() || ks.iter().any(|&k| k > 256) {
        return Err(bad());
    }
    Ok(ks)
}

/// `auxblade respond`.
pub fn respond(
    a: &ProblemArgs,
    mode: RespondMode<'_>,
    probe_texts: &[String],
    format: ShapeFormat,
    out: Option<&Path>,
    plot: Option<&Path>,
) -> Result<String, CliError> {
    distinct(out, plot)?;
    if let Some(path) = plot {
        crate::plot::check_path(path)?;
    }
    if let Some(o) = out {
        crate::output::check_not_input(o)?;
    }
    let study = load_study(a)?;
    let probes = probes(&study, probe_texts)?;
    let request = match mode {
        RespondMode::Omega(text) => {
            let form = || user(format!("error: --omega {text}: expected lin:A:B:N, log:A:B:N or list:a,b,c, in rad/s"));
            if ["deg", "rad", "rpm"].iter().any(|u| text.contains(u)) {
                return Err(user(format!("error: --omega {text}: forcing frequencies are in rad/s, written without a unit")));
            }
            if !text.contains(':') {
                return Err(form());
            }
            let (_, spec) = auxblade::sweep::grid::parse_vary(&format!("omega={text}")).map_err(|_| form())?;
            let omegas = spec.values();
            if omegas.iter().any(|&w| w < 0.0) {
                return Err(user(format!("error: --omega {text}: forcing frequencies must be ≥ 0 rad/s")));
            }
            RespondRequest::Omega(omegas)
        }
        RespondMode::Harmonics(text) => RespondRequest::Harmonics(parse_harmonics(text)?),
    };
    let (results, notices) = request.run(&study).map_err(render)?;
    print_notices(&notices);
    let body = match format {
        ShapeFormat::Csv => frf_csv(&study, &probes, &results),
        ShapeFormat::Json => frf_json(&study, &probes, &results)?,
    };
    if let Some(path) = plot {
        bode(&study, &probes, &results, path)?;
    }
    emit(out, body)
}

fn frf_csv(study: &Study, probes: &[Probe], results: &[Harmonic]) -> String {
    let harmonics = results.first().is_some_and(|h| h.k.is_some());
    let cols = response::harmonic::columns(study, probes, results);
    let mut out = String::new();
    if harmonics {
        out.push_str("harmonic,");
    }
    out.push_str("omega_rad_s");
    for (n, _) in &cols {
        let _ = write!(out, ",{n}_amp,{n}_phase_deg,{n}_re,{n}_im");
    }
    out.push('\n');
    for (k, h) in results.iter().enumerate() {
        if let Some(kk) = h.k {
            let _ = write!(out, "{kk},");
        }
        push_num(&mut out, h.omega);
        for (_, v) in &cols {
            let z = v[k];
            for x in [z.norm(), z.im.atan2(z.re).to_degrees(), z.re, z.im] {
                out.push(',');
                push_num(&mut out, x);
            }
        }
        out.push('\n');
    }
    out
}

fn frf_json(study: &Study, probes: &[Probe], results: &[Harmonic]) -> Result<String, CliError> {
    let cols = response::harmonic::columns(study, probes, results);
    let v = serde_json::json!({
        "aux": study.set.name,
        "convention": "q(t) = Re(X exp(i omega t)); amp = |X|, phase_deg = arg X",
        "omega_rad_s": results.iter().map(|h| h.omega).collect::<Vec<_>>(),
        "harmonic": results.iter().map(|h| h.k).collect::<Vec<_>>(),
        "columns": cols.iter().map(|(n, v)| serde_json::json!({"name": n, "re": v.iter().map(|z| z.re).collect::<Vec<_>>(), "im": v.iter().map(|z| z.im).collect::<Vec<_>>()})).collect::<Vec<_>>(),
    });
    serde_json::to_string_pretty(&v).map(|s| s + "\n").map_err(|e| CliError::Internal(e.to_string()))
}

/// Amplitude (dB re 1 SI unit) and phase of every probe against ω, the
/// natural frequencies |s| of the blade's modes marked.
fn bode(study: &Study, probes: &[Probe], results: &[Harmonic], path: &Path) -> Result<(), CliError> {
    if probes.is_empty() {
        eprintln!("note: --plot draws the probes; none were given (--probe Q@x=X)");
    }
    let sol = solve(study)?;
    let (lo, hi) = results.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), h| (a.min(h.omega), b.max(h.omega)));
    let natural: Vec<(f64, f64)> = sol
        .modes
        .iter()
        .filter(|m| m.kind == auxblade::modal::Kind::Blade && m.eigenvalue[1] > 0.0)
        .map(|m| (m.frequency_rad_s, 0.0))
        .filter(|(w, _)| *w >= lo && *w <= hi)
        .collect();
    let mut amp = Vec::new();
    let mut phase = Vec::new();
    for p in probes {
        let zs = response::harmonic::clean(&results.iter().map(|h| p.amplitude(&h.q, h.omega)).collect::<Vec<_>>());
        let z: Vec<(f64, faer::c64)> = results.iter().map(|h| h.omega).zip(zs).collect();
        amp.push(NamedSeries {
            label: p.name.clone(),
            points: z.iter().map(|(w, z)| (*w, 20.0 * z.norm().log10())).collect(),
            style: SeriesStyle::Line,
        });
        phase.push(NamedSeries {
            label: p.name.clone(),
            points: z.iter().map(|(w, z)| (*w, z.im.atan2(z.re).to_degrees())).collect(),
            style: SeriesStyle::Line,
        });
    }
    for s in [&mut amp, &mut phase] {
        s.push(NamedSeries { label: "natural frequency".into(), points: natural.clone(), style: SeriesStyle::Vertical });
    }
    let upper = LinePlot {
        title: Some(format!("{}: frequency response", study.set.name)),
        x_label: "ω (rad/s)".into(),
        y_label: "amplitude (dB re 1 SI unit)".into(),
        series: amp,
    };
    let lower = LinePlot { title: None, x_label: "ω (rad/s)".into(), y_label: "phase (deg)".into(), series: phase };
    crate::plot::stacked_plot(path, &upper, &lower).map_err(|e| crate::plot::plot_error(path, e))
}
