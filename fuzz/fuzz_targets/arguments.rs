//! `cargo fuzz run arguments`: the arguments of `simulate` and `respond`.
//! The input is split at NUL bytes into arguments after the command (the
//! first byte chooses it). The problem is fixed (the paper's blade with a
//! tip force) so that no file the input names is read; `--set`, the
//! probes, `--initial`, `--omega`, `--harmonics`, the step and the
//! coordinates go through the CLI's parsers and the library's requests, and
//! small runs are solved. Any panic is a bug.
#![no_main]

use auxblade::front::{RespondRequest, SimulateRequest};
use auxblade::response::Probe;
use auxblade_cli::args::values::{parse_harmonics, parse_omega};
use auxblade_cli::args::{Cli, Command, CoordinatesArg, ProblemArgs};
use clap::Parser;
use libfuzzer_sys::fuzz_target;

/// The fixed problem: the paper's blade, a tip force, the arguments'
/// overrides and switches.
fn fixed(a: &ProblemArgs) -> ProblemArgs {
    ProblemArgs {
        blade: None,
        aux: Some(auxblade_fuzz::example("constraints/tip_force.aux")),
        ignore: Vec::new(),
        set: a.set.clone(),
        method: a.method,
        linearize: a.linearize,
        show_artefacts: a.show_artefacts,
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&first, rest)) = data.split_first() else { return };
    let command = if first % 2 == 0 { "simulate" } else { "respond" };
    let mut argv = vec!["auxblade".to_string(), command.to_string()];
    argv.extend(rest.split(|&b| b == 0).map(|a| String::from_utf8_lossy(a).into_owned()));
    let Ok(cli) = Cli::try_parse_from(&argv) else { return };
    match cli.command {
        Command::Simulate { problem, t_end, dt, rho_inf, omega, initial, probe, every, .. } => {
            let Ok(p) = auxblade_cli::load::problem(&fixed(&problem), true) else { return };
            let Ok(loaded) = p.load() else { return };
            let study = loaded.study;
            let Ok(probes) = probe.iter().map(|t| Probe::new(&study, t)).collect::<Result<Vec<_>, _>>() else { return };
            let start = match initial.as_deref().map(auxblade_cli::args::values::parse_initial_mode) {
                None => auxblade::front::Start::Rest,
                Some(Ok((k, amplitude))) => auxblade::front::Start::Mode { k, amplitude },
                Some(Err(_)) => return,
            };
            let request = SimulateRequest { t_end, dt, rho_inf, omega, start, every, show_artefacts: problem.show_artefacts };
            let Ok((opts, _)) = request.prepare(&study) else { return };
            if opts.t_end / opts.dt <= 200.0 {
                let _ = auxblade::response::simulate(&study, &probes, &opts);
            }
        }
        Command::Respond { problem, omega, harmonics, probe, coordinates, tol, .. } => {
            let Ok(mut p) = auxblade_cli::load::problem(&fixed(&problem), false) else { return };
            if let Some(CoordinatesArg::PerSeries(k)) = coordinates {
                p.coordinates = Some(k.min(8));
            }
            let Ok(loaded) = p.load() else { return };
            let request = match (omega.as_deref(), harmonics.as_deref()) {
                (Some(text), _) => match parse_omega(text) {
                    Ok(w) => RespondRequest::Omega(w),
                    Err(_) => return,
                },
                (None, Some(text)) => match parse_harmonics(text) {
                    Ok(k) => RespondRequest::Harmonics(k),
                    Err(_) => return,
                },
                (None, None) => return,
            };
            let small = match &request {
                RespondRequest::Omega(w) => w.len() <= 4,
                RespondRequest::Harmonics(k) => k.len() <= 4,
            };
            let auto = coordinates == Some(CoordinatesArg::Auto);
            if !small || auto && tol.is_some_and(|t| t < 1e-6) {
                return;
            }
            let Ok((study, _)) = request.resolve(loaded.study, &probe, false, tol) else { return };
            if probe.iter().all(|t| Probe::new(&study, t).is_ok()) {
                let _ = request.run(&study);
            }
        }
        _ => {}
    }
});
