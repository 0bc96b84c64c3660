//! `auxblade sweep`: the library's [`SweepRequest`] from `--vary`, the run
//! streamed to CSV or JSON ([`crate::sweep::Sink`]), the plot, and a
//! shard's sidecar.

use crate::args::CoordinatesArg;
use crate::args::{Format, ProblemArgs};
use crate::error::CliError;
use crate::load::{render, user};
use crate::output::Inputs;
use auxblade::front::{PreparedSweep, SweepRequest};
use auxblade::sweep::{RunOptions, Sweep};
use std::path::Path;

#[allow(clippy::too_many_arguments)]
pub fn run(
    a: &ProblemArgs,
    vary: &[String],
    format: Format,
    out: Option<&Path>,
    (plot, levels): (Option<&Path>, Option<&Path>),
    track: bool,
    threads: usize,
    (count, shard): (Option<usize>, Option<(usize, usize)>),
    (coordinates, tol): (Option<CoordinatesArg>, Option<f64>),
) -> Result<String, CliError> {
    // Everything is checked before the first solve.
    if let Some(path) = plot {
        crate::plot::check_path(path)?;
    }
    let levels = levels.map(crate::sweep_plot::read_levels).transpose()?;
    let name_of = |s: &String| s.split_once('=').map_or(s.as_str(), |(n, _)| n).trim().to_string();
    let sets: Vec<(String, String)> = a.set.iter().map(|s| (name_of(s), s.clone())).collect();
    let varied: Vec<(String, String)> = vary.iter().map(|v| (name_of(v), v.clone())).collect();
    auxblade::front::sweep::check_set_and_varied(&sets, &varied).map_err(render)?;
    let csv = matches!(format, Format::Csv);
    if shard.is_some() && !csv {
        return Err(user("error: --shard writes CSV (merge concatenates CSV shards): drop --format json"));
    }
    if shard.is_some() && out.is_none_or(|o| o.as_os_str() == "-") {
        return Err(user("error: --shard needs --out FILE: the shard's sidecar FILE.json goes beside it"));
    }
    let request =
        SweepRequest { axes: crate::args::values::parse_axes(vary)?, count, shard, auto: coordinates == Some(CoordinatesArg::Auto), tol };
    if tol.is_some() && !request.auto {
        return Err(render(auxblade::error::RequestProblem::TolWithoutAuto.into()));
    }
    let mut problem = crate::load::problem(a, false)?;
    if let Some(CoordinatesArg::PerSeries(k)) = coordinates {
        problem.coordinates = Some(k);
    }
    problem.solves_rotor = true;
    let loaded = crate::load::load_problem(&problem)?;
    let inputs = Inputs::of(&loaded.inputs);
    let mut prepared = request.prepare(&loaded.study).map_err(render)?;
    // A rotor's points solve the rotor; its blade's study gives the grid's
    // parameters and the sweep's rows.
    let (p, rotor, accuracy) = match loaded.rotor {
        Some(r) => {
            let (r, _, accuracy) = request.resolve(r, &mut prepared).map_err(render)?;
            (r.blade.clone(), Some(r), accuracy)
        }
        None => {
            let (p, _, accuracy) = request.resolve(loaded.study, &mut prepared).map_err(render)?;
            (p, None, accuracy)
        }
    };
    crate::load::print_notices(&prepared.notices);
    crate::load::print_notices(std::slice::from_ref(&accuracy));
    let PreparedSweep { full, grid, first_point, count, .. } = prepared;
    // More workers than points only costs start-up time.
    let threads = if threads == 0 { 0 } else { threads.min(grid.len().max(1)) };
    let header = crate::sweep::csv_header(&grid.axes, a.show_artefacts, rotor.is_some());
    let mut sweep =
        Sweep::new(&p.model, &p.set, p.params.clone(), grid, p.options).map_err(|e| user(format!("error: {}: {e}", p.set.name)))?;
    sweep.show_artefacts = a.show_artefacts;
    sweep.rotor = rotor.as_ref();
    let sink = crate::sweep::Sink::open(csv, out, &header, shard.is_some(), plot.is_some(), a.show_artefacts, &inputs)?;
    let bar = crate::sweep::progress_bar();
    let report = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
    let written = sink.run(&sweep, RunOptions { threads, track, count, progress: Some(&report) }, &full, first_point, &blade);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let written = written?;
    crate::load::print_notices(&auxblade::front::sweep::instability(&sweep.grid, &written.unstable).into_iter().collect::<Vec<_>>());
    if let Some(path) = plot {
        let note = crate::sweep_plot::draw(path, &sweep.grid, &written.kept, &p.set, levels.as_ref(), &inputs)
            .map_err(|e| crate::plot::plot_error(path, e))?;
        if let Some(note) = note {
            eprintln!("{note}");
        }
    }
    written.stream.finish()?;
    if let (Some((index, n_shards)), Some(out), Some(digest)) = (shard, out, written.digest) {
        let spec = crate::shard::Spec::of(a, vary, (track, p.blade.coordinates.flap, count), &header, &inputs);
        crate::shard::write_sidecar(out, &spec, &full, &sweep.grid, index, n_shards, first_point, &digest, &inputs)?;
    }
    Ok(String::new())
}
