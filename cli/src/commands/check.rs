//! `auxblade check FILE.aux...`: the library's report of each file
//! ([`auxblade::front::check::describe`]), and every error of the files.

use crate::error::CliError;
use crate::load::{load_blade, print_notices, read, render, user, Flags};
use std::path::{Path, PathBuf};

/// `auxblade check FILE...`: every lowered condition and load, its
/// coefficients as expressions and as values at the defaults, and every
/// error of the files (all of them, then exit 1); the warnings `modes`
/// would give at the defaults go to stderr.
pub fn run(files: &[PathBuf], blade: Option<&Path>, options: &auxblade::model::io::ReadOptions) -> Result<String, CliError> {
    let blade = load_blade(blade, options)?.blade;
    let mut out = String::new();
    let mut errors = String::new();
    for f in files {
        let src = read(f)?;
        match auxblade::front::check::describe(&f.display().to_string(), &src, &blade, &Flags) {
            Ok((text, notices)) => {
                out.push_str(&text);
                print_notices(&notices);
            }
            Err(e) => match render(e) {
                CliError::User(text) => errors.push_str(&text),
                other => return Err(other),
            },
        }
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(user(errors))
    }
}
