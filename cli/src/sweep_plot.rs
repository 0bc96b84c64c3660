//! Turn sweep results into the plot of [`crate::plot::sweep_plot`]:
//! frequency (and damping) against the first varied axis, one curve per
//! track (numbered from 1, as everywhere), per-rev lines for rotor-speed
//! sweeps, a title naming the file and what is held fixed.
//!
//! Several axes: with two, and at most [`MAX_FAMILIES`] values on the
//! second, one curve family per value of the second (same colour per track,
//! one dash pattern per value); otherwise the slice where the other axes
//! take their first values, said in the title and in a note on stderr.

use crate::plot::{PlotTrack, SweepPlot};
use auxblade::constraints::ConstraintSet;
use auxblade::sweep::{Axis, AxisUnit, Grid, PointResult, Target};
use std::collections::BTreeMap;

/// The most values of a second axis drawn as curve families (one dash
/// pattern each).
pub const MAX_FAMILIES: usize = 6;

/// An axis name with its unit: declared (`deg`), given (`rpm`), or implied by
/// the parameter's use as a spring, damper or mass rate (`N m/rad`).
pub fn axis_label(ax: &Axis, set: &ConstraintSet) -> String {
    match (ax.target, ax.unit) {
        (Target::RotorSpeedRpm, _) => "rotor speed (rpm)".to_string(),
        (Target::Param(_), AxisUnit::Degrees) => format!("{} (deg)", ax.name),
        (Target::Param(i), _) => match set.param_rate_unit(i) {
            Some(u) => format!("{} ({u})", ax.name),
            None => format!("{} (SI)", ax.name),
        },
    }
}

/// `name = value unit` for a title or legend.
fn value_label(ax: &Axis, v: f64) -> String {
    let shown = ax.unit.show(v);
    // Shortest round-trip digits: `1e4`, `2.5e5`, `30`, `0.25`.
    let shown: f64 = format!("{shown:.9e}").parse().unwrap_or(shown);
    let num = if shown != 0.0 && !(1e-3..1e4).contains(&shown.abs()) { format!("{shown:e}") } else { format!("{shown}") };
    match (ax.target, ax.unit) {
        (Target::RotorSpeedRpm, _) => format!("{num} rpm"),
        (_, AxisUnit::Degrees) => format!("{} = {num} deg", ax.name),
        _ => format!("{} = {num}", ax.name),
    }
}

/// Draw the plot; returns a note for stderr when the plot shows only part
/// of the grid.
pub fn draw(
    path: &std::path::Path,
    grid: &Grid,
    points: &[PointResult],
    set: &ConstraintSet,
    levels: Option<&(Vec<crate::plot::Level>, String)>,
    inputs: &crate::output::Inputs,
) -> Result<Option<String>, Box<dyn std::error::Error>> {
    let ax = &grid.axes[0];
    let x_label = axis_label(ax, set);
    let families = grid.axes.len() == 2 && grid.axes[1].values.len() <= MAX_FAMILIES;
    let mut idx = vec![0usize; grid.axes.len()];
    // (family, track id) → curve.
    let mut tracks: BTreeMap<(usize, usize), PlotTrack> = BTreeMap::new();
    for r in points {
        grid.indices(r.point, &mut idx);
        let family = if families { idx[1] } else { 0 };
        if !families && idx[1..].iter().any(|&i| i != 0) {
            continue;
        }
        let x = ax.unit.show(r.values[0]);
        for (k, m) in r.modes.iter().enumerate() {
            if m.frequency_rad_s <= 0.0 {
                continue;
            }
            let id = m.track.unwrap_or(k) + 1;
            let t = tracks.entry((family, id)).or_insert_with(|| PlotTrack {
                id,
                family: m.dominant.name().to_string(),
                style: family,
                points: Vec::new(),
            });
            t.points.push((x, m.frequency_hz(), m.damping_ratio));
        }
    }
    let what = match ax.target {
        Target::RotorSpeedRpm => "Campbell diagram".to_string(),
        Target::Param(_) => format!("frequencies against {}", ax.name),
    };
    let mut title = format!("{}: {what}", set.name.rsplit('/').next().unwrap_or(&set.name));
    let mut note = None;
    let mut family_labels = Vec::new();
    if families {
        let second = &grid.axes[1];
        family_labels = second.values.iter().map(|&v| value_label(second, v)).collect();
        title.push_str(&format!(
            ", one line style per {}",
            if second.target == Target::RotorSpeedRpm { "rotor speed" } else { &second.name }
        ));
    } else if grid.axes.len() > 1 {
        let fixed: Vec<String> = grid.axes[1..].iter().map(|a| value_label(a, a.values[0])).collect();
        title.push_str(&format!(" at {}", fixed.join(", ")));
        note = Some(format!(
            "note: the plot shows the slice {} of the {}-axis grid (curve families are drawn for two axes with at most {MAX_FAMILIES} values on the second); the data output holds every point",
            fixed.join(", "),
            grid.axes.len()
        ));
    }
    let p = SweepPlot {
        x_label,
        log_x: ax.spec.is_log(),
        campbell_rpm: ax.target == Target::RotorSpeedRpm,
        unit_hz: true,
        tracks: tracks.into_values().collect(),
        overlay: Vec::new(),
        levels: levels.map(|l| l.0.clone()).unwrap_or_default(),
        levels_label: levels.map(|l| l.1.clone()).unwrap_or_default(),
        families: family_labels,
        unstable: unstable_spans(grid, points),
    };
    crate::plot::sweep_plot_titled(path, &p, Some(&title), inputs)?;
    Ok(note)
}

/// The levels of `sweep --levels FILE`: each mode of FILE, the JSON of
/// `auxblade modes --format json`, as a horizontal line (Hz) labelled with
/// its component, family and number within the family (`tower fore-aft
/// 1`); modes within 2 % of each other (a round tower's pairs) share one
/// label; the legend names the component. A file that is not such a JSON is a
/// located error.
pub fn read_levels(path: &std::path::Path) -> Result<(Vec<crate::plot::Level>, String), crate::error::CliError> {
    let bad = |why: String| crate::load::user(format!("error: --levels {}: {why}", path.display()));
    let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| bad(format!("line {}, column {}: {e}: expected the JSON of `auxblade modes --format json`", e.line(), e.column())))?;
    let modes = v
        .get("modes")
        .and_then(|m| m.as_array())
        .ok_or_else(|| bad("no `modes` list: expected the JSON of `auxblade modes --format json`".into()))?;
    let tower = v.get("coordinates").is_some_and(|c| c.get("fore_aft").is_some());
    let component = if tower { "tower" } else { "blade" };
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut out = Vec::new();
    for (i, m) in modes.iter().enumerate() {
        let hz = m.get("frequency_hz").and_then(|f| f.as_f64()).ok_or_else(|| bad(format!("mode {}: no `frequency_hz` number", i + 1)))?;
        if m.get("kind").and_then(|k| k.as_str()).is_some_and(|k| k != "blade") || hz <= 0.0 {
            continue;
        }
        let family = m.get("dominant").and_then(|d| d.as_str()).unwrap_or("mode").to_string();
        let k = counts.entry(family.clone()).or_insert(0);
        *k += 1;
        out.push((format!("{family} {k}"), hz));
    }
    let mut grouped: Vec<(Vec<String>, Vec<f64>)> = Vec::new();
    for (name, hz) in out {
        match grouped.last_mut() {
            Some((names, values)) if (hz - values[0]).abs() <= 2e-2 * values[0] => {
                names.push(name);
                values.push(hz);
            }
            _ => grouped.push((vec![name], vec![hz])),
        }
    }
    let out: Vec<crate::plot::Level> = grouped
        .into_iter()
        .flat_map(|(names, values)| {
            let shown: Vec<String> = values.iter().map(|v| format!("{v:.3}")).collect();
            let label = format!("{component} {} ({} Hz)", names.join(", "), shown.join(", "));
            values
                .into_iter()
                .enumerate()
                .map(move |(i, value)| crate::plot::Level { label: if i == 0 { label.clone() } else { String::new() }, value })
        })
        .collect();
    if out.is_empty() {
        return Err(bad("no mode with a positive frequency".into()));
    }
    Ok((out, format!("{component} modes")))
}

/// The x spans a one-axis sweep's unstable ranges shade
/// ([`auxblade::front::sweep::unstable_ranges`]): each from halfway to its
/// stable neighbour below to halfway to the one above (to the grid's end
/// where there is none).
fn unstable_spans(grid: &Grid, points: &[PointResult]) -> Vec<(f64, f64)> {
    let flags: Vec<(usize, bool)> = points.iter().map(|r| (r.point, r.unstable())).collect();
    auxblade::front::sweep::unstable_ranges(grid, &flags)
        .into_iter()
        .map(|r| (r.below.map_or(r.first, |b| 0.5 * (b + r.first)), r.above.map_or(r.last, |a| 0.5 * (r.last + a))))
        .collect()
}
