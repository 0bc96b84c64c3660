//! The commands, one file each: each turns its arguments into the
//! library's problem and request ([`crate::load`]), and renders what comes
//! back ([`crate::formats`], [`crate::sweep`], [`crate::plot`],
//! [`crate::output`]). `paper` is [`crate::paper`].

pub mod check;
pub mod codegen;
pub mod convert;
pub mod elastodyn;
pub mod init;
pub mod merge;
pub mod modes;
pub mod respond;
pub mod shapes;
pub mod simulate;
pub mod sweep;

use crate::args::{Cli, Command};
use crate::error::CliError;
use crate::load::user;
use auxblade::model::io::ReadOptions;

/// Run a parsed command line, returning what goes to stdout.
pub fn run(cli: Cli) -> Result<String, CliError> {
    match cli.command {
        Command::Check { files, blade, ignore, bmodes_compat, component } => {
            check::run(&files, blade.as_deref(), &ReadOptions { ignore, bmodes_compat, component: component.map(Into::into) })
        }
        Command::Convert { file, out, aux, ignore, bmodes_compat, component } => {
            convert::run(&file, &out, aux.as_deref(), &ReadOptions { ignore, bmodes_compat, component: component.map(Into::into) })
        }
        Command::Codegen { file } => codegen::run(&file),
        Command::Modes { problem, count, format, coordinates, tol } => modes::run(&problem, count, format, coordinates, tol),
        Command::Elastodyn { problem, format, coordinates, tol, check, patch } => {
            elastodyn::run(&problem, format, (coordinates, tol), check.as_deref(), patch.as_deref())
        }
        Command::Sweep { problem, vary, format, out, plot, levels, no_track, threads, count, shard, coordinates, tol } => sweep::run(
            &problem,
            &vary,
            format,
            out.as_deref(),
            (plot.as_deref(), levels.as_deref()),
            !no_track,
            threads.unwrap_or(0),
            (count, shard),
            (coordinates, tol),
        ),
        Command::Merge { files, out } => merge::run(&files, out.as_deref()),
        Command::Paper { out } => crate::paper::paper(&out),
        Command::Init { dir } => init::run(&dir),
        Command::Shapes { problem, mode, points, format, complex, normalize, plot, coordinates, tol } => {
            shapes::run(&problem, mode, points, format, (complex.into(), normalize.into()), plot.as_deref(), (coordinates, tol))
        }
        Command::Simulate {
            problem,
            t_end,
            dt,
            rho_inf,
            omega,
            initial,
            initial_file,
            probe,
            every,
            format,
            out,
            plot,
            coordinates,
            tol,
        } => {
            let args = simulate::SimulateArgs {
                t_end,
                dt,
                rho_inf,
                omega,
                initial: initial.as_deref(),
                initial_file: initial_file.as_deref(),
                probes: &probe,
                every,
                format,
                out: out.as_deref(),
                plot: plot.as_deref(),
                coordinates,
                tol,
            };
            simulate::run(&problem, &args)
        }
        Command::Respond { problem, omega, harmonics, probe, format, out, plot, coordinates, tol } => {
            let mode = match (&omega, &harmonics) {
                (Some(o), None) => respond::RespondMode::Omega(o),
                (None, Some(h)) => respond::RespondMode::Harmonics(h),
                _ => {
                    return Err(user(
                        "error: respond needs one of --omega SPEC (lin:A:B:N, log:A:B:N, list:a,b; rad/s) or --harmonics K1..K2",
                    ))
                }
            };
            let band = respond::Band { coordinates, tol };
            respond::run(&problem, mode, &probe, format, out.as_deref(), plot.as_deref(), band)
        }
    }
}
