//! `auxblade init DIR`: a commented blade file and a cantilever root to
//! start from.

use crate::error::CliError;
use crate::load::user;
use crate::output::{write_output, Inputs};
use std::path::Path;

/// The files `init` writes: a commented copy of the paper's sample blade
/// (the blade file format, every key explained) and a cantilever root.
const INIT_BLADE: &str = include_str!("../init/blade.toml");
const INIT_AUX: &str = include_str!("../init/root.aux");

/// `auxblade init DIR`: write `blade.toml` and `root.aux` to start from.
/// Nothing that exists is overwritten: all are checked before any is written.
pub fn run(dir: &Path) -> Result<String, CliError> {
    let files = [("blade.toml", INIT_BLADE), ("root.aux", INIT_AUX)];
    for (name, _) in files {
        let p = dir.join(name);
        if std::fs::symlink_metadata(&p).is_ok() {
            return Err(user(format!("error: `{}` exists: init never overwrites a file (choose another directory)", p.display())));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| CliError::Io { path: dir.display().to_string(), source: e })?;
    for (name, text) in files {
        write_output(Some(&dir.join(name)), text.as_bytes(), &Inputs::none())?;
    }
    Ok(format!("wrote {0}/blade.toml and {0}/root.aux; next:\n  auxblade modes --blade {0}/blade.toml --aux {0}/root.aux\n", dir.display()))
}
