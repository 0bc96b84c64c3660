//! `auxblade sweep`: the library's [`SweepRequest`] from `--vary`, the run
//! streamed to CSV or JSON, the plot, and a shard's sidecar.

use crate::args::{Format, ProblemArgs};
use crate::error::CliError;
use crate::load::{render, user};
use crate::output::Inputs;
use auxblade::front::{AxisRequest, PreparedSweep, SweepRequest};
use auxblade::sweep::{parse_vary, AxisUnit, Grid, PointResult, RunOptions, Sweep, Written};
use std::io::IsTerminal;
use std::path::Path;

/// The axes of `--vary` arguments, as the library's requests: each parsed
/// here (the command line's syntax), and resolved against the conditions
/// by the library ([`auxblade::front::SweepRequest::prepare`]).
pub fn axes(vary: &[String]) -> Result<Vec<AxisRequest>, CliError> {
    vary.iter()
        .map(|v| {
            let (name, spec) = parse_vary(v).map_err(|e| user(format!("error: --vary {e}")))?;
            // Units: a bare value is in the parameter's declared unit
            // (degrees for `param d3 = 30 deg`); a unit on a parameter
            // declared without one, or an angle on the rotor speed, is an
            // error.
            let text = v.split_once('=').map_or("", |(_, s)| s);
            let values_text: Vec<&str> = text.split_once(':').map_or("", |(_, r)| r).split([':', ',']).map(str::trim).collect();
            let has = |u: &str| values_text.iter().any(|x| x.ends_with(u));
            let written = Written { angle: has("deg") || has("rad"), degrees: has("deg"), rpm: has("rpm") };
            Ok(AxisRequest { name, spec, written, text: v.clone() })
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
pub fn run(
    a: &ProblemArgs,
    vary: &[String],
    format: Format,
    out: Option<&Path>,
    plot: Option<&Path>,
    track: bool,
    threads: usize,
    count: Option<usize>,
    shard: Option<(usize, usize)>,
) -> Result<String, CliError> {
    // Everything is checked before the first solve.
    if let Some(path) = plot {
        crate::plot::check_path(path)?;
    }
    let name_of = |s: &String| s.split_once('=').map_or(s.as_str(), |(n, _)| n).trim().to_string();
    let sets: Vec<(String, String)> = a.set.iter().map(|s| (name_of(s), s.clone())).collect();
    let varied: Vec<(String, String)> = vary.iter().map(|v| (name_of(v), v.clone())).collect();
    auxblade::front::sweep::check_set_and_varied(&sets, &varied).map_err(render)?;
    let csv = matches!(format, Format::Csv);
    let loaded = crate::load::load(a, false)?;
    let inputs = Inputs::of(&loaded.inputs);
    let p = loaded.study;
    if shard.is_some() {
        if !csv {
            return Err(user("error: --shard writes CSV (merge concatenates CSV shards): drop --format json"));
        }
        if out.is_none_or(|o| o.as_os_str() == "-") {
            return Err(user("error: --shard needs --out FILE: the shard's sidecar FILE.json goes beside it"));
        }
    }
    let request = SweepRequest { axes: axes(vary)?, count, shard };
    let prepared = request.prepare(&p).map_err(render)?;
    crate::load::print_notices(&prepared.notices);
    let PreparedSweep { full, grid, first_point, count, .. } = prepared;
    // More workers than points only costs start-up time.
    let threads = if threads == 0 { 0 } else { threads.min(grid.len().max(1)) };
    let header = crate::sweep::csv_header(&grid.axes, a.show_artefacts);
    let units: Vec<AxisUnit> = grid.axes.iter().map(|ax| ax.unit).collect();
    let mut sweep =
        Sweep::new(&p.model, &p.set, p.params.clone(), grid, p.options).map_err(|e| user(format!("error: {}: {e}", p.set.name)))?;
    sweep.show_artefacts = a.show_artefacts;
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
    let keep = plot.is_some();
    let mut kept: Vec<PointResult> = Vec::new();
    // Both formats stream to the file or stdout a whole point at a time
    // (see crate::output::Stream): CSV straight into the file, so a killed
    // sweep keeps its complete rows; JSON into a temporary file renamed at
    // the end, as a JSON document is only valid whole. Memory stays flat.
    // An existing file is never clobbered by a sweep that then fails: CSV
    // over an existing file goes through a temporary file renamed at the
    // end, like JSON. A new CSV file is streamed into directly (a killed
    // sweep keeps its complete rows) and removed if the sweep fails.
    let fresh = out.filter(|p| p.as_os_str() != "-" && !p.exists());
    let mut stream =
        if csv && fresh.is_some() { crate::output::Stream::open(out, &inputs)? } else { crate::output::Stream::open_atomic(out, &inputs)? };
    let discard = |fresh: Option<&Path>| {
        if let Some(p) = fresh {
            let _ = std::fs::remove_file(p);
        }
    };
    // Into the empty buffer: this cannot write, so it cannot fail.
    let _ = stream.record(if csv { header.as_bytes() } else { b"{\n  \"points\": [\n" });
    // The CSV's digest, for a shard's sidecar only: FNV-1a reads every byte
    // (about a tenth of an undamped point's cost), so plain sweeps skip it.
    let mut digest = shard.map(|_| crate::shard::Digest::default());
    if let Some(d) = digest.as_mut() {
        d.add(header.as_bytes(), 0);
    }
    let mut first = true;
    let res = sweep.run(
        opts,
        |r, s| {
            if csv {
                crate::sweep::csv_rows(r, s, a.show_artefacts, &units, first_point);
            }
        },
        |r, rows| {
            if csv {
                if let Some(d) = digest.as_mut() {
                    d.add(rows.as_bytes(), r.modes.len());
                }
                stream.record(rows.as_bytes())?;
            } else {
                let text = crate::sweep::json_point(&sweep.grid, r, first);
                first = false;
                stream.record(text.as_bytes())?;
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
    let flushed = if csv || res.is_err() {
        stream.flush_records()
    } else {
        let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
        let text = crate::sweep::json_trailer(&sweep.grid, &p.set, &blade);
        stream.record(text.as_bytes()).and_then(|()| stream.flush_records())
    };
    let res = res.and_then(|()| flushed.map_err(auxblade::sweep::RunError::Io));
    match res {
        Ok(()) => {}
        Err(auxblade::sweep::RunError::Point(auxblade::sweep::SweepError::Assemble { point, source })) => {
            drop(stream);
            discard(fresh);
            let at = point_label(&full, first_point + point);
            return Err(crate::load::assemble_error_at(&p.set.name, &p.set.source, source, Some(&at)));
        }
        Err(auxblade::sweep::RunError::Point(auxblade::sweep::SweepError::Eigen { point, source })) => {
            drop(stream);
            discard(fresh);
            return Err(user(format!("error: {}: {}: {source}", p.set.name, point_label(&full, first_point + point))));
        }
        Err(auxblade::sweep::RunError::Io(e)) => {
            // A closed pipe (`| head`) is a normal end of output.
            if let Some(err) = stream.error(e) {
                return Err(err);
            }
        }
        Err(other) => {
            drop(stream);
            discard(fresh);
            return Err(CliError::Internal(other.to_string()));
        }
    }
    if let Some(path) = plot {
        if let Some(note) =
            crate::sweep_plot::draw(path, &sweep.grid, &kept, &p.set, &inputs).map_err(|e| crate::plot::plot_error(path, e))?
        {
            eprintln!("{note}");
        }
    }
    stream.finish()?;
    if let (Some((index, n_shards)), Some(out), Some(digest)) = (shard, out, digest) {
        let spec = crate::shard::Spec::of(a, vary, track, count, &header, &inputs);
        crate::shard::write_sidecar(out, &spec, &full, &sweep.grid, index, n_shards, first_point, &digest, &inputs)?;
    }
    Ok(String::new())
}

/// `point 3 (d3 = 90 deg, k = 1e4)`: a sweep point (numbered as the CSV's
/// `point` column) and its axis values, in the units the axes were given in.
fn point_label(grid: &Grid, point: usize) -> String {
    let mut idx = vec![0usize; grid.axes.len()];
    grid.indices(point, &mut idx);
    let values: Vec<String> = grid
        .axes
        .iter()
        .zip(&idx)
        .map(|(a, &i)| {
            // 12 significant digits: 90 deg, not 90.00000000000001.
            let v: f64 = format!("{:.11e}", a.unit.show(a.values[i])).parse().unwrap_or(f64::NAN);
            match a.unit {
                AxisUnit::Degrees => format!("{} = {v} deg", a.name),
                AxisUnit::Rpm => format!("{} = {v} rpm", a.name),
                AxisUnit::Si => format!("{} = {v}", a.name),
            }
        })
        .collect();
    format!("point {point} ({})", values.join(", "))
}
