//! Turn sweep results into the plot of [`crate::plot::sweep_plot`]:
//! frequency (and damping) against the first varied axis, one curve per
//! track, per-rev lines for rotor-speed sweeps.

use crate::plot::{PlotTrack, SweepPlot};
use auxblade::sweep::{Grid, PointResult, Target};
use std::collections::BTreeMap;

pub fn draw(path: &std::path::Path, grid: &Grid, points: &[PointResult]) -> Result<(), Box<dyn std::error::Error>> {
    let ax = &grid.axes[0];
    let x_label = match (ax.target, ax.unit.symbol()) {
        (Target::RotorSpeedRpm, _) => "rotor speed (rpm)".to_string(),
        (Target::Param(_), Some(u)) => format!("{} ({u})", ax.name),
        (Target::Param(_), None) => ax.name.clone(),
    };
    // With several axes, plot the line where the other axes are at their
    // first value.
    let mut idx = vec![0usize; grid.axes.len()];
    let mut tracks: BTreeMap<usize, PlotTrack> = BTreeMap::new();
    for r in points {
        grid.indices(r.point, &mut idx);
        if idx[1..].iter().any(|&i| i != 0) {
            continue;
        }
        let x = ax.unit.show(r.values[0]);
        for (k, m) in r.modes.iter().enumerate() {
            if m.frequency_rad_s <= 0.0 {
                continue;
            }
            let id = m.track.unwrap_or(k);
            let t = tracks.entry(id).or_insert_with(|| PlotTrack { id, family: m.dominant.name().to_string(), points: Vec::new() });
            t.points.push((x, m.frequency_rad_s / (2.0 * std::f64::consts::PI), m.damping_ratio));
        }
    }
    let p = SweepPlot {
        x_label,
        log_x: ax.spec.is_log(),
        campbell_rpm: ax.target == Target::RotorSpeedRpm,
        unit_hz: true,
        tracks: tracks.into_values().collect(),
        overlay: Vec::new(),
    };
    crate::plot::sweep_plot(path, &p)
}
