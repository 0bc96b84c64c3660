//! A sweep's output: the CSV header and rows of [`auxblade::sweep::table`]
//! (with the row-tail memo), the JSON of a point, and the [`Sink`] that
//! streams them as the points are solved. The command is
//! [`crate::commands::sweep`].

use crate::error::CliError;
use crate::load::render;
use crate::output::{Inputs, Stream};
use crate::shard::Digest;
use auxblade::front::sweep::point_error;
use auxblade::sweep::{Axis, AxisUnit, Grid, PointResult, RunError, RunOptions, Sweep};
use std::path::Path;

/// The CSV header: varied names as given, then the table's columns
/// ([`auxblade::sweep::table::columns`]; a rotor's adds its hub share,
/// pattern and whirl; with `kinds`, `--show-artefacts`, a last column
/// `kind` says which rows are blade modes and which artefact roots).
pub fn csv_header(axes: &[Axis], kinds: bool, rotor: bool) -> String {
    let mut h: Vec<String> = axes.iter().map(Axis::column).collect();
    h.extend(auxblade::sweep::table::columns(kinds, rotor).map(|c| c.name.to_string()));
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
        // A rotor's row carries its pattern too: formatted afresh (a
        // rotor's point costs milliseconds, its text microseconds).
        if slot.0 == Some(key) && m.rotor.is_none() {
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
        if let Some(c) = m.rotor {
            let maybe = |out: &mut String, v: Option<f64>| {
                out.push(',');
                if let Some(v) = v {
                    num(out, v);
                }
            };
            out.push(',');
            num(out, c.hub);
            out.push(',');
            out.push_str(c.pattern.map_or("-", |p| p.label()));
            maybe(out, c.pattern.map(|p| p.share));
            let whirl = c.pattern.and_then(|p| p.whirl);
            out.push(',');
            out.push_str(auxblade::rotor::Whirl::name(whirl.as_ref()));
            maybe(out, whirl.map(|w| w.frequency_rad_s));
            maybe(out, whirl.map(|w| w.damping_ratio));
        }
        if kinds {
            out.push(',');
            out.push_str(m.kind.name());
        }
        out.push('\n');
        if m.rotor.is_some() {
            continue;
        }
        slot.0 = Some(key);
        slot.1.clear();
        slot.1.push_str(&out[tail..]);
    }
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
        "modes": r.modes.iter().enumerate().map(|(k, m)| {
            let mut o = json!({
            "mode": k + 1,
            "track": m.track.map(|t| t + 1),
            "eigenvalue": [m.s.re, m.s.im],
            "frequency_rad_s": m.frequency_rad_s,
            "frequency_hz": m.frequency_hz(),
            "per_rev": r.per_rev(m),
            "damping_ratio": m.damping_ratio,
            "dominant": m.dominant.name(),
            "kind": m.kind.name(),
            });
            // A rotor's mode: its hub share, pattern and whirl.
            if let Some(c) = m.rotor {
                o["rotor"] = json!({
                    "fraction_hub": c.hub,
                    "pattern": c.pattern.map(|p| p.label()),
                    "pattern_share": c.pattern.map(|p| p.share),
                    "whirl": c.pattern.and_then(|p| p.whirl),
                });
            }
            o
        }).collect::<Vec<_>>(),
    })
}

/// One point of the JSON sweep as it is streamed: its object, indented
/// in the `points` array, after a comma unless it is the `first`.
pub fn json_point(grid: &Grid, r: &PointResult, first: bool) -> String {
    let mut text = if first { String::new() } else { ",\n".to_string() };
    indent(&mut text, &serde_json::to_string_pretty(&point_json(grid, r)).unwrap_or_default(), "    ", true);
    text
}

/// The end of the JSON sweep after its points: the varied columns, what
/// was solved (as `modes` JSON says it) and the units, those of the
/// columns from [`auxblade::sweep::table::TABLE`].
pub fn json_trailer(grid: &Grid, set: &auxblade::ConstraintSet, blade: &str) -> String {
    use auxblade::sweep::table::TABLE;
    use auxblade::sweep::Target;
    let varied: Vec<String> = grid.axes.iter().map(Axis::column).collect();
    let mut text = String::from("\n  ],\n  \"varied\": ");
    indent(&mut text, &serde_json::to_string_pretty(&varied).unwrap_or_default(), "  ", false);
    let unit = |name: &str| TABLE.iter().find(|c| c.name == name).map_or("", |c| c.unit);
    let mut units = serde_json::Map::new();
    units.insert("eigenvalue".into(), unit("eigenvalue_re").into());
    for name in ["frequency_rad_s", "frequency_hz", "per_rev", "damping_ratio"] {
        units.insert(name.into(), unit(name).into());
    }
    let axes: serde_json::Map<String, serde_json::Value> = grid
        .axes
        .iter()
        .map(|ax| {
            let unit = match (ax.unit, ax.target) {
                (AxisUnit::Degrees, _) => "deg",
                (AxisUnit::Rpm, _) | (_, Target::RotorSpeedRpm) => "rpm",
                (AxisUnit::Si, Target::Param(i)) => set.param_rate_unit(i).unwrap_or("SI"),
            };
            (ax.column(), serde_json::Value::from(unit))
        })
        .collect();
    units.insert("axes".into(), axes.into());
    let about = serde_json::json!({
        "program": format!("auxblade {}", env!("CARGO_PKG_VERSION")),
        "blade": blade,
        "conditions": set.name,
        "units": units,
    });
    for key in ["program", "blade", "conditions", "units"] {
        text.push_str(&format!(",\n  \"{key}\": "));
        indent(&mut text, &serde_json::to_string_pretty(&about[key]).unwrap_or_default(), "  ", false);
    }
    text.push_str("\n}\n");
    text
}

/// Where a sweep's points go as they are solved: CSV rows or JSON points
/// streamed a whole point at a time into the file or standard output
/// ([`Stream`]), the CSV's digest for a shard's sidecar, and a compact copy
/// of the results for the plot. Memory stays flat.
///
/// - CSV into a new file is streamed directly, so a killed sweep keeps its
///   complete rows; the file is removed if the sweep fails.
/// - CSV over an existing file, and JSON (valid only whole), go through a
///   temporary file renamed at the end: an existing file is never
///   clobbered by a sweep that then fails.
pub struct Sink<'a> {
    stream: Stream,
    /// The new CSV file streamed into directly, removed on failure.
    fresh: Option<&'a Path>,
    csv: bool,
    kinds: bool,
    /// FNV-1a over every byte (about a tenth of an undamped point's
    /// cost), so only a shard computes it.
    digest: Option<Digest>,
    first: bool,
    kept: Option<Vec<PointResult>>,
    unstable: Vec<(usize, bool)>,
}

/// What a finished [`Sink`] leaves: the stream to finish, the kept
/// results and the CSV's digest.
pub struct Finished {
    pub stream: Stream,
    pub kept: Vec<PointResult>,
    pub digest: Option<Digest>,
    /// Each point's index and whether a kept blade mode is unstable there.
    pub unstable: Vec<(usize, bool)>,
}

impl<'a> Sink<'a> {
    /// Open `out` for CSV (with `header`) or JSON. `shard` computes the
    /// digest; `keep` keeps the results for a plot.
    pub fn open(
        csv: bool,
        out: Option<&'a Path>,
        header: &str,
        shard: bool,
        keep: bool,
        kinds: bool,
        inputs: &Inputs,
    ) -> Result<Sink<'a>, CliError> {
        let fresh = out.filter(|p| csv && p.as_os_str() != "-" && !p.exists());
        let mut stream = if fresh.is_some() { Stream::open(out, inputs)? } else { Stream::open_atomic(out, inputs)? };
        // Into the empty buffer: this cannot write, so it cannot fail.
        let _ = stream.record(if csv { header.as_bytes() } else { b"{\n  \"points\": [\n" });
        let mut digest = shard.then(Digest::default);
        if let Some(d) = digest.as_mut() {
            d.add(header.as_bytes(), 0);
        }
        Ok(Sink { stream, fresh, csv, kinds, digest, first: true, kept: keep.then(Vec::new), unstable: Vec::new() })
    }

    /// Run `sweep` into the sink; `first_point` numbers the rows (a shard's
    /// are global), `full` labels a failed point. The JSON trailer names
    /// `blade`.
    pub fn run(mut self, sweep: &Sweep, opts: RunOptions, full: &Grid, first_point: usize, blade: &str) -> Result<Finished, CliError> {
        let units: Vec<AxisUnit> = sweep.grid.axes.iter().map(|ax| ax.unit).collect();
        let (csv, kinds) = (self.csv, self.kinds);
        let res = sweep.run(
            opts,
            |r, s| {
                if csv {
                    csv_rows(r, s, kinds, &units, first_point);
                }
            },
            |r, rows| self.point(&sweep.grid, r, rows),
        );
        let flushed = if csv || res.is_err() {
            self.stream.flush_records()
        } else {
            let text = json_trailer(&sweep.grid, sweep.set, blade);
            self.stream.record(text.as_bytes()).and_then(|()| self.stream.flush_records())
        };
        let fail = |sink: Sink, e: CliError| {
            drop(sink.stream);
            if let Some(p) = sink.fresh {
                let _ = std::fs::remove_file(p);
            }
            Err(e)
        };
        match res.and_then(|()| flushed.map_err(RunError::Io)) {
            Ok(()) => {}
            Err(RunError::Point(e)) => return fail(self, render(point_error(sweep.set, full, first_point, e))),
            // A closed pipe (`| head`) is a normal end of output.
            Err(RunError::Io(e)) => {
                if let Some(err) = self.stream.error(e) {
                    return Err(err);
                }
            }
            Err(other) => return fail(self, CliError::Internal(other.to_string())),
        }
        Ok(Finished { stream: self.stream, kept: self.kept.unwrap_or_default(), digest: self.digest, unstable: self.unstable })
    }

    /// Write one point's rows (CSV, formatted by the workers) or its JSON.
    fn point(&mut self, grid: &Grid, r: &PointResult, rows: &str) -> std::io::Result<()> {
        if self.csv {
            if let Some(d) = self.digest.as_mut() {
                d.add(rows.as_bytes(), r.modes.len());
            }
            self.stream.record(rows.as_bytes())?;
        } else {
            let text = json_point(grid, r, self.first);
            self.first = false;
            self.stream.record(text.as_bytes())?;
        }
        self.unstable.push((r.point, r.unstable()));
        if let Some(kept) = self.kept.as_mut() {
            let mut c = r.clone();
            c.q = Vec::new();
            kept.push(c);
        }
        Ok(())
    }
}

/// A progress bar on standard error when it is a terminal (the library
/// only reports counts).
pub fn progress_bar() -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points, {per_sec}, eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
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
    fn mode(seed: &mut u64, rotor: bool) -> PointMode {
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
        // A rotor's cells: a pattern (cyclic with a whirl, collective
        // without, or none: the hub alone).
        let rotor = rotor.then(|| {
            use auxblade::rotor::{Pattern, PatternShare, Whirl};
            let whirl = Whirl { frequency_rad_s: 12.5, damping_ratio: 0.01, progressive: k.is_multiple_of(2), share: 0.9 };
            let pattern = match k % 3 {
                0 => Some(PatternShare { pattern: Pattern::Cyclic(1), share: 0.97, whirl: Some(whirl) }),
                1 => Some(PatternShare { pattern: Pattern::Collective, share: 0.5, whirl: None }),
                _ => None,
            };
            auxblade::sweep::RotorCells { hub: k as f64 * 0.01, pattern }
        });
        PointMode { s: c64::new(re, im), frequency_rad_s: im, damping_ratio, dominant, kind, track, stable: true, rotor }
    }

    /// The rows as the table defines them, cell by cell, in the CSV's
    /// number format.
    fn table_rows(r: &PointResult, kinds: bool, units: &[AxisUnit], first_point: usize) -> String {
        use auxblade::sweep::table::{columns, Cell, Row};
        let mut out = String::new();
        for k in 0..r.modes.len() {
            let mut cells: Vec<String> = r.values.iter().zip(units).map(|(v, u)| crate::formats::num(u.show(*v))).collect();
            let row = Row { result: r, k, first_point };
            let rotor = r.modes.first().is_some_and(|m| m.rotor.is_some());
            cells.extend(columns(kinds, rotor).map(|c| match (c.cell)(&row) {
                Cell::Index(i) | Cell::Track(Some(i)) => i.to_string(),
                Cell::Track(None) | Cell::Maybe(None) => String::new(),
                Cell::Num(x) | Cell::Maybe(Some(x)) => crate::formats::num(x),
                Cell::Name(n) => n.to_string(),
                Cell::Flag(b) => b.to_string(),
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
                let modes = (0..1 + p % 7).map(|_| mode(&mut seed, p.is_multiple_of(3))).collect();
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
                let modes = (0..1 + p % 12).map(|_| mode(&mut seed, p.is_multiple_of(5))).collect();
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
