//! `auxblade`: parse arguments, call the library, map errors to exit codes
//! (0 success, 1 user-input error, 2 internal error, 3 output not written).

use clap::Parser;

// mimalloc, not glibc's malloc: a parallel sweep frees results on other
// threads than the ones that allocated them, which under glibc costs arena
// lock contention and heap grow/shrink `mprotect` calls (each a TLB
// shootdown across cores). See docs/performance.md for the measurements.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    // A panic is a bug: report it as an internal error, without a Rust
    // backtrace or panic message reaching the user.
    std::panic::set_hook(Box::new(|info| {
        let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        eprintln!("error: internal error{at}; please report it with the input that caused it");
    }));
    // Ctrl-C or SIGTERM: no temporary file left behind, and said (exit 130,
    // the shell's code for SIGINT).
    let _ = ctrlc::set_handler(|| {
        auxblade_cli::output::on_interrupt();
        eprintln!("error: interrupted");
        std::process::exit(130);
    });
    // Usage errors are user-input errors (exit 1); --help/--version exit 0.
    let cli = match auxblade_cli::args::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            std::process::exit(if e.use_stderr() { 1 } else { 0 });
        }
    };
    let code = match std::panic::catch_unwind(|| {
        // Lets the test suite check that a panic becomes exit code 2 with no
        // Rust panic text (nothing else in the CLI can be made to panic).
        assert!(std::env::var_os("AUXBLADE_TEST_INTERNAL_PANIC").is_none(), "deliberate panic for the exit-code test");
        auxblade_cli::commands::run(cli)
    }) {
        Ok(Ok(out)) => match auxblade_cli::output::write_output(None, out.as_bytes(), &auxblade_cli::output::Inputs::none()) {
            Ok(()) => 0,
            Err(e) => {
                eprintln!("{e}");
                e.exit_code()
            }
        },
        Ok(Err(e)) => {
            eprint!("{e}");
            if !e.to_string().ends_with('\n') {
                eprintln!();
            }
            e.exit_code()
        }
        Err(_) => 2,
    };
    std::process::exit(code);
}
