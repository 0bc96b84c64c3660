//! `auxblade`: parse arguments, call the library, map errors to exit codes
//! (0 success, 1 user-input error, 2 internal error).

use clap::Parser;
use std::io::Write;

fn main() {
    // A panic is a bug: report it as an internal error, without a Rust
    // backtrace or panic message reaching the user.
    std::panic::set_hook(Box::new(|info| {
        let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        eprintln!("error: internal error{at}; please report it with the input that caused it");
    }));
    let cli = auxblade::cli::Cli::parse();
    let code = match std::panic::catch_unwind(|| auxblade::cli::run(cli)) {
        Ok(Ok(out)) => {
            let _ = std::io::stdout().write_all(out.as_bytes());
            0
        }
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
