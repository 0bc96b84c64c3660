//! `auxblade sweep`: grid set-up, streaming CSV / JSON output and the plot.

use crate::cli::{load_study, CliError, ProblemArgs, ShapeFormat};
use crate::load::{render, user};
use auxblade::front::{AxisRequest, PreparedSweep, SweepRequest};
use auxblade::sweep::{parse_vary, Axis, AxisUnit, Grid, PointResult, RunOptions, Sweep, Target, Written};
use std::io::IsTerminal;
use std::path::Path;

/// The CSV header: varied names as given, then the table's columns
/// ([`auxblade::sweep::table::columns`]; with `kinds`, `--show-artefacts`,
/// a last column `kind` says which rows are blade modes and which artefact
/// roots).
pub fn csv_header(axes: &[Axis], kinds: bool) -> String {
    let mut h: Vec<String> = axes.iter().map(Axis::column).collect();
    h.extend(auxblade::sweep::table::columns(kinds).map(|c| c.name.to_string()));
    h.join(",") + "\n"
}

/// The text of recently written row tails (from Re s to the end of the
/// row), by what it is made of: a mode that a sweep point keeps from the
/// one before (a block its axis does not enter, [`auxblade::modal`]'s kept
/// solves) has the same s, ω, ζ, family and kind bit for bit, and so the
/// same text, which is copied rather than formatted again. The key holds
/// every input of the tail (Ω for the per-rev column), so a copy is the
/// text a fresh format gives; the slots are direct-mapped, and a slot
/// whose key differs is overwritten.
///
/// Under a δ3 axis a third of each point's rows (the lag block's modes),
/// under a k_β axis two thirds (lag and torsion) are copies; formatting is
/// about a sixth of an undamped sweep point (docs/performance.md).
struct Tails {
    slots: Vec<(Option<TailKey>, String)>,
}

/// What a row tail is formatted from (bits, so that −0 and +0 differ).
#[derive(Clone, Copy, PartialEq, Eq)]
struct TailKey {
    bits: [u64; 5],
    dominant: auxblade::modal::FamilyRef,
    kind: Option<auxblade::modal::Kind>,
}

const TAIL_SLOTS: usize = 64;

impl Default for Tails {
    fn default() -> Tails {
        Tails { slots: vec![(None, String::new()); TAIL_SLOTS] }
    }
}

impl Tails {
    fn slot(key: &TailKey) -> usize {
        // Multiplicative hashing of the five words, then a finaliser
        // (MurmurHash3's) so that the top bits depend on every word.
        let h = key.bits.iter().fold(0u64, |h, &b| (h.rotate_left(5) ^ b).wrapping_mul(0x517c_c1b7_2722_0a95));
        let h = (h ^ (h >> 33)).wrapping_mul(0xff51_afd7_ed55_8ccd);
        ((h ^ (h >> 33)) >> 58) as usize % TAIL_SLOTS
    }
}

thread_local! {
    /// One per worker: [`csv_rows`] runs on the sweep's pool.
    static TAILS: std::cell::RefCell<Tails> = std::cell::RefCell::new(Tails::default());
}

/// CSV rows of one point, numbers in the one CSV format
/// ([`crate::formats::push_num`]); axis values in the axes' `units`.
pub fn csv_rows(r: &PointResult, out: &mut String, kinds: bool, units: &[AxisUnit], first_point: usize) {
    TAILS.with(|t| csv_rows_with(r, out, kinds, units, first_point, &mut t.borrow_mut()));
}

/// [`csv_rows`] with the row tails of `tails`.
fn csv_rows_with(r: &PointResult, out: &mut String, kinds: bool, units: &[AxisUnit], first_point: usize, tails: &mut Tails) {
    let num = crate::formats::push_num;
    let mut ibuf = itoa::Buffer::new();
    // The varied values and the point index are the same on every row.
    let start = out.len();
    for (v, u) in r.values.iter().zip(units) {
        num(out, u.show(*v));
        out.push(',');
    }
    out.push_str(ibuf.format(first_point + r.point));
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
        // Tracks are numbered from 1, as modes are (the library counts from 0).
        if let Some(t) = m.track {
            out.push_str(ibuf.format(t + 1));
        }
        out.push(',');
        let key = TailKey {
            bits: [m.s.re.to_bits(), m.s.im.to_bits(), m.frequency_rad_s.to_bits(), m.damping_ratio.to_bits(), r.omega.to_bits()],
            dominant: m.dominant,
            kind: kinds.then_some(m.kind),
        };
        let slot = &mut tails.slots[Tails::slot(&key)];
        if slot.0 == Some(key) {
            out.push_str(&slot.1);
            continue;
        }
        let tail = out.len();
        num(out, m.s.re);
        out.push(',');
        let im = out.len();
        num(out, m.s.im);
        // Undamped, ω is Im s: the same bits, so the same text.
        if m.frequency_rad_s.to_bits() == m.s.im.to_bits() {
            let text = im..out.len();
            out.push(',');
            out.extend_from_within(text);
        } else {
            out.push(',');
            num(out, m.frequency_rad_s);
        }
        out.push(',');
        num(out, m.frequency_hz());
        out.push(',');
        if let Some(p) = r.per_rev(m) {
            num(out, p);
        }
        out.push(',');
        num(out, m.damping_ratio);
        out.push(',');
        out.push_str(m.dominant.name());
        if kinds {
            out.push(',');
            out.push_str(m.kind.name());
        }
        out.push('\n');
        slot.0 = Some(key);
        slot.1.clear();
        slot.1.push_str(&out[tail..]);
    }
}

pub use auxblade::sweep::MAX_POINTS;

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
pub fn sweep(
    a: &ProblemArgs,
    vary: &[String],
    format: ShapeFormat,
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
    let csv = matches!(format, ShapeFormat::Csv);
    let p = load_study(a)?;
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
    let header = csv_header(&grid.axes, a.show_artefacts);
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
    let mut stream = if csv && fresh.is_some() { crate::output::Stream::open(out)? } else { crate::output::Stream::open_atomic(out)? };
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
                csv_rows(r, s, a.show_artefacts, &units, first_point);
            }
        },
        |r, rows| {
            if csv {
                if let Some(d) = digest.as_mut() {
                    d.add(rows.as_bytes(), r.modes.len());
                }
                stream.record(rows.as_bytes())?;
            } else {
                let mut text = if first { String::new() } else { ",\n".to_string() };
                first = false;
                indent(&mut text, &serde_json::to_string_pretty(&point_json(&sweep.grid, r)).unwrap_or_default(), "    ", true);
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
        let varied: Vec<String> = sweep.grid.axes.iter().map(Axis::column).collect();
        let mut text = String::from("\n  ],\n  \"varied\": ");
        indent(&mut text, &serde_json::to_string_pretty(&varied).unwrap_or_default(), "  ", false);
        // What was solved, as `modes` JSON says it.
        let about = serde_json::json!({
            "program": format!("auxblade {}", env!("CARGO_PKG_VERSION")),
            "blade": a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string()),
            "conditions": p.set.name,
            "units": {
                "eigenvalue": "1/s",
                "frequency_rad_s": "rad/s",
                "frequency_hz": "Hz",
                "per_rev": "1 (frequency / rotor speed)",
                "damping_ratio": "1",
                "axes": sweep.grid.axes.iter().map(|ax| {
                    let unit = match (ax.unit, ax.target) {
                        (AxisUnit::Degrees, _) => "deg",
                        (AxisUnit::Rpm, _) | (_, Target::RotorSpeedRpm) => "rpm",
                        (AxisUnit::Si, Target::Param(i)) => p.set.param_rate_unit(i).unwrap_or("SI"),
                    };
                    (ax.column(), serde_json::Value::from(unit))
                }).collect::<serde_json::Map<String, serde_json::Value>>(),
            },
        });
        for key in ["program", "blade", "conditions", "units"] {
            text.push_str(&format!(",\n  \"{key}\": "));
            indent(&mut text, &serde_json::to_string_pretty(&about[key]).unwrap_or_default(), "  ", false);
        }
        text.push_str("\n}\n");
        stream.record(text.as_bytes()).and_then(|()| stream.flush_records())
    };
    let res = res.and_then(|()| flushed.map_err(auxblade::sweep::RunError::Io));
    match res {
        Ok(()) => {}
        Err(auxblade::sweep::RunError::Point(auxblade::sweep::SweepError::Assemble { point, source })) => {
            drop(stream);
            discard(fresh);
            let at = point_label(&full, first_point + point);
            return Err(crate::cli::assemble_error_at(&p.set.name, &p.set.source, source, Some(&at)));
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
        if let Some(note) = crate::sweep_plot::draw(path, &sweep.grid, &kept, &p.set).map_err(|e| crate::plot::plot_error(path, e))? {
            eprintln!("{note}");
        }
    }
    stream.finish()?;
    if let (Some((index, n_shards)), Some(out), Some(digest)) = (shard, out, digest) {
        let spec = crate::shard::Spec::of(a, vary, track, count, &header);
        crate::shard::write_sidecar(out, &spec, &full, &sweep.grid, index, n_shards, first_point, &digest)?;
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

/// Append `text` to `out` with every line but the first (or every line,
/// with `first`) indented by `pad`: a pretty-printed value nested in the
/// document being streamed.
fn indent(out: &mut String, text: &str, pad: &str, first: bool) {
    for (i, line) in text.lines().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        if i > 0 || first {
            out.push_str(pad);
        }
        out.push_str(line);
    }
}

/// One point of the JSON sweep: the same content as its CSV rows.
pub fn point_json(grid: &Grid, r: &PointResult) -> serde_json::Value {
    use serde_json::json;
    let values: serde_json::Map<String, serde_json::Value> =
        grid.axes.iter().zip(&r.values).map(|(a, v)| (a.column(), json!(a.unit.show(*v)))).collect();
    json!({
        "point": r.point,
        "values": values,
        "modes": r.modes.iter().enumerate().map(|(k, m)| json!({
            "mode": k + 1,
            "track": m.track.map(|t| t + 1),
            "eigenvalue": [m.s.re, m.s.im],
            "frequency_rad_s": m.frequency_rad_s,
            "frequency_hz": m.frequency_hz(),
            "per_rev": r.per_rev(m),
            "damping_ratio": m.damping_ratio,
            "dominant": m.dominant.name(),
            "kind": m.kind.name(),
        })).collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use auxblade::modal::{Family, Kind};
    use auxblade::sweep::PointMode;
    use faer::c64;

    fn lcg(seed: &mut u64) -> u64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        *seed >> 33
    }

    /// A mode from a small pool, so that points share modes bit for bit,
    /// with the cases a copy must tell apart: −0 and +0, another family,
    /// another kind, the same s with another ζ.
    fn mode(seed: &mut u64) -> PointMode {
        let k = lcg(seed) % 40;
        let re = match k % 5 {
            0 => 0.0,
            1 => -0.0,
            _ => -(k as f64) * 0.013,
        };
        let im = 3.0 + (k / 5) as f64 * 1.7;
        // Drawn apart from s, so that one s comes with each of them.
        let dominant = auxblade::modal::FamilyRef::first([Family::Lag, Family::Flap, Family::Torsion][(lcg(seed) % 3) as usize]);
        let kind = if lcg(seed).is_multiple_of(4) { Kind::Artefact } else { Kind::Blade };
        let damping_ratio = if lcg(seed).is_multiple_of(4) { 0.25 } else { -re / im.hypot(re) };
        let track = (lcg(seed).is_multiple_of(4)).then_some(k as usize);
        PointMode { s: c64::new(re, im), frequency_rad_s: im, damping_ratio, dominant, kind, track }
    }

    /// The rows as the table defines them, cell by cell, in the CSV's
    /// number format.
    fn table_rows(r: &PointResult, kinds: bool, units: &[AxisUnit], first_point: usize) -> String {
        use auxblade::sweep::table::{columns, Cell, Row};
        let mut out = String::new();
        for k in 0..r.modes.len() {
            let mut cells: Vec<String> = r.values.iter().zip(units).map(|(v, u)| crate::formats::num(u.show(*v))).collect();
            let row = Row { result: r, k, first_point };
            cells.extend(columns(kinds).map(|c| match (c.cell)(&row) {
                Cell::Index(i) | Cell::Track(Some(i)) => i.to_string(),
                Cell::Track(None) | Cell::Maybe(None) => String::new(),
                Cell::Num(x) | Cell::Maybe(Some(x)) => crate::formats::num(x),
                Cell::Name(n) => n.to_string(),
            }));
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    #[test]
    fn csv_rows_are_the_table_cell_for_cell() {
        let mut seed = 5;
        for kinds in [false, true] {
            let mut tails = Tails::default();
            for p in 0..300 {
                let omega = [0.0, 30.0][p % 2];
                let modes = (0..1 + p % 7).map(|_| mode(&mut seed)).collect();
                let r = PointResult { point: p, values: vec![p as f64 * 0.25, 1.5], omega, modes, q: Vec::new() };
                let units = [AxisUnit::Degrees, AxisUnit::Si];
                let mut fast = String::new();
                csv_rows_with(&r, &mut fast, kinds, &units, 7, &mut tails);
                assert_eq!(fast, table_rows(&r, kinds, &units, 7), "point {p}, kinds {kinds}");
            }
        }
    }

    #[test]
    fn copied_row_tails_are_the_text_a_fresh_format_gives() {
        let mut seed = 11;
        for kinds in [false, true] {
            let mut tails = Tails::default();
            for p in 0..400 {
                let omega = [0.0, 30.0, 31.5][p % 3];
                let modes = (0..1 + p % 12).map(|_| mode(&mut seed)).collect();
                let r = PointResult { point: p, values: vec![p as f64 * 0.5], omega, modes, q: Vec::new() };
                let (mut shared, mut fresh) = (String::new(), String::new());
                csv_rows_with(&r, &mut shared, kinds, &[AxisUnit::Si], 3, &mut tails);
                csv_rows_with(&r, &mut fresh, kinds, &[AxisUnit::Si], 3, &mut Tails::default());
                assert_eq!(shared, fresh, "point {p}, kinds {kinds}");
                assert_eq!(shared.lines().count(), r.modes.len());
            }
            // The rows came from a pool of 40 values of s: every slot was
            // filled, and copies were made and slots overwritten.
            let filled = tails.slots.iter().filter(|(k, _)| k.is_some()).count();
            assert_eq!(filled, TAIL_SLOTS, "{filled} slots filled");
        }
    }
}
