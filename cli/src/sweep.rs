//! `auxblade sweep`: grid set-up, streaming CSV / JSON output and the plot.

use crate::cli::{load_study, CliError, ProblemArgs, ShapeFormat};
use auxblade::sweep::{parse_vary, Axis, AxisUnit, Grid, PointResult, RunOptions, Sweep, Target};
use auxblade::Study;
use std::io::{IsTerminal, Write};
use std::path::Path;

fn user(s: impl Into<String>) -> CliError {
    CliError::User(s.into())
}

/// The CSV header: varied names as given, then the fixed columns.
pub fn csv_header(axes: &[Axis]) -> String {
    let mut h: Vec<String> = axes.iter().map(|a| a.name.clone()).collect();
    h.extend(
        [
            "point",
            "mode",
            "track",
            "eigenvalue_re",
            "eigenvalue_im",
            "frequency_rad_s",
            "frequency_hz",
            "per_rev",
            "damping_ratio",
            "dominant",
        ]
        .map(String::from),
    );
    h.join(",") + "\n"
}

/// CSV rows of one point, numbers in the one CSV format
/// ([`crate::formats::push_num`]).
pub fn csv_rows(r: &PointResult, out: &mut String) {
    let num = crate::formats::push_num;
    let mut ibuf = itoa::Buffer::new();
    // The varied values and the point index are the same on every row.
    let start = out.len();
    for v in &r.values {
        num(out, *v);
        out.push(',');
    }
    out.push_str(ibuf.format(r.point));
    out.push(',');
    let prefix = start..out.len();
    if r.modes.is_empty() {
        out.truncate(start);
    }
    for (k, m) in r.modes.iter().enumerate() {
        if k > 0 {
            out.extend_from_within(prefix.clone());
        }
        out.push_str(ibuf.format(k + 1));
        out.push(',');
        if let Some(t) = m.track {
            out.push_str(ibuf.format(t));
        }
        out.push(',');
        num(out, m.s.re);
        out.push(',');
        num(out, m.s.im);
        out.push(',');
        num(out, m.frequency_rad_s);
        out.push(',');
        num(out, m.frequency_rad_s / (2.0 * std::f64::consts::PI));
        out.push(',');
        if r.omega > 0.0 {
            num(out, m.frequency_rad_s / r.omega);
        }
        out.push(',');
        num(out, m.damping_ratio);
        out.push(',');
        out.push_str(m.dominant.name());
        out.push('\n');
    }
}

/// Build the grid from `--vary` arguments.
pub fn grid(p: &Study, vary: &[String]) -> Result<Grid, CliError> {
    if vary.len() > 3 {
        return Err(user(format!("error: at most three --vary axes, got {}", vary.len())));
    }
    let mut axes = Vec::new();
    for v in vary {
        let (name, spec) = parse_vary(v).map_err(|e| user(format!("error: --vary {e}")))?;
        let target = if name == "rotor_speed_rpm" {
            Target::RotorSpeedRpm
        } else {
            match p.set.param_index(&name) {
                Some(i) => Target::Param(i),
                None => {
                    let names: Vec<&str> = p.set.params.iter().map(|q| q.name.as_str()).chain(["rotor_speed_rpm"]).collect();
                    let hint = auxblade_grammar::diag::did_you_mean(&name, names.iter().copied())
                        .map(|s| format!(" (did you mean `{s}`?)"))
                        .unwrap_or_default();
                    return Err(user(format!(
                        "error: --vary {v}: `{name}` is neither a parameter of {} nor `rotor_speed_rpm`{hint}",
                        p.set.name
                    )));
                }
            }
        };
        if axes.iter().any(|a: &Axis| a.name == name) {
            return Err(user(format!("error: --vary {name} given twice")));
        }
        if target == Target::RotorSpeedRpm && spec.values().iter().any(|&x| x < 0.0) {
            return Err(user(format!("error: --vary {v}: rotor speeds must be ≥ 0 rpm")));
        }
        let values = spec.values();
        let unit = AxisUnit::of(v.split_once('=').map_or("", |(_, s)| s), target);
        axes.push(Axis { name, target, spec, values, unit });
    }
    Ok(Grid { axes })
}

#[allow(clippy::too_many_arguments)]
pub fn sweep(
    a: &ProblemArgs,
    vary: &[String],
    format: ShapeFormat,
    out: Option<&Path>,
    plot: Option<&Path>,
    track: bool,
    threads: usize,
    count: Option<usize>,
) -> Result<String, CliError> {
    let p = load_study(a)?;
    let grid = grid(&p, vary)?;
    let header = csv_header(&grid.axes);
    let sweep = Sweep::new(&p.model, &p.set, p.params.clone(), grid, p.options).map_err(|e| user(format!("error: {}: {e}", p.set.name)))?;
    // A progress bar on a terminal; the library only reports counts.
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points, {per_sec}, eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let report = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    let opts = RunOptions { threads, track, count, progress: Some(&report) };
    // Compact copy of the results for JSON and the plot.
    let keep = plot.is_some() || matches!(format, ShapeFormat::Json);
    let mut kept: Vec<PointResult> = Vec::new();
    let mut stdout_buf = String::new();
    let mut file = match (out, format) {
        (Some(path), ShapeFormat::Csv) => {
            // Replace an existing regular file by a new one rather than
            // truncating it: ext4 flushes a truncated-and-rewritten file to
            // disk on close (its auto_da_alloc heuristic), which cost a
            // serial 50 ms at the end of a 37 MB sweep. (Only regular files:
            // never /dev/null or a pipe.)
            if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file()) {
                let _ = std::fs::remove_file(path);
            }
            let mut f = std::fs::File::create(path).map_err(|e| user(format!("error: cannot create `{}`: {e}", path.display())))?;
            f.write_all(header.as_bytes()).map_err(|e| CliError::Internal(e.to_string()))?;
            // Whole points go into a 256 KiB buffer and reach the file in
            // whole-point writes (BufWriter flushes before a point that does
            // not fit), so a killed sweep still ends on a complete row and
            // loses at most the last 256 KiB; 20 000 per-point write calls
            // cost more than the formatting.
            Some(std::io::BufWriter::with_capacity(256 * 1024, f))
        }
        _ => None,
    };
    if out.is_none() && matches!(format, ShapeFormat::Csv) {
        stdout_buf.push_str(&header);
    }
    // Stdout is line-buffered: without this buffer every point would be a
    // write call. (A handle, not a lock: the sink runs on the sweep's pool.)
    let mut stdout = std::io::BufWriter::with_capacity(256 * 1024, std::io::stdout());
    let csv = matches!(format, ShapeFormat::Csv);
    let res = sweep.run(
        opts,
        |r, s| {
            if csv {
                csv_rows(r, s);
            }
        },
        |r, rows| {
            if csv {
                match file.as_mut() {
                    Some(f) => f.write_all(rows.as_bytes())?,
                    None => {
                        if !stdout_buf.is_empty() {
                            stdout.write_all(stdout_buf.as_bytes())?;
                            stdout_buf.clear();
                        }
                        stdout.write_all(rows.as_bytes())?;
                    }
                }
            }
            if keep {
                let mut c = r.clone();
                c.q = Vec::new();
                kept.push(c);
            }
            Ok(())
        },
    );
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if let Some(f) = file.as_mut() {
        let _ = f.flush();
    }
    let _ = stdout.flush();
    res.or_else(|e| match e {
        // A closed pipe (`| head`) is a normal end of output.
        auxblade::sweep::RunError::Io(ref io) if io.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        e => Err(e),
    })
    .map_err(|e| match e {
        auxblade::sweep::RunError::Point(pe) => user(format!("error: {}: {pe}", p.set.name)),
        other => CliError::Internal(other.to_string()),
    })?;
    if let Some(path) = plot {
        crate::sweep_plot::draw(path, &sweep.grid, &kept)
            .map_err(|e| user(format!("error: cannot write plot `{}`: {e}", path.display())))?;
    }
    match format {
        ShapeFormat::Csv => Ok(String::new()),
        ShapeFormat::Json => {
            let text = json(&sweep.grid, &kept);
            match out {
                Some(path) => {
                    crate::formats::write_atomic(path, text.as_bytes())
                        .map_err(|e| user(format!("error: cannot write `{}`: {e}", path.display())))?;
                    Ok(String::new())
                }
                None => Ok(text),
            }
        }
    }
}

/// The sweep as JSON: the same content as the CSV, nested by point.
pub fn json(grid: &Grid, points: &[PointResult]) -> String {
    use serde_json::json;
    let pts: Vec<serde_json::Value> = points
        .iter()
        .map(|r| {
            let values: serde_json::Map<String, serde_json::Value> =
                grid.axes.iter().zip(&r.values).map(|(a, v)| (a.name.clone(), json!(v))).collect();
            json!({
                "point": r.point,
                "values": values,
                "modes": r.modes.iter().enumerate().map(|(k, m)| json!({
                    "mode": k + 1,
                    "track": m.track,
                    "eigenvalue": [m.s.re, m.s.im],
                    "frequency_rad_s": m.frequency_rad_s,
                    "frequency_hz": m.frequency_rad_s / (2.0 * std::f64::consts::PI),
                    "per_rev": if r.omega > 0.0 { Some(m.frequency_rad_s / r.omega) } else { None },
                    "damping_ratio": m.damping_ratio,
                    "dominant": m.dominant.name(),
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    let doc = json!({
        "varied": grid.axes.iter().map(|a| a.name.clone()).collect::<Vec<_>>(),
        "points": pts,
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
}
