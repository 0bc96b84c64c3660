//! `auxblade convert FILE --out blade.toml`: a BModes or ElastoDyn blade
//! as a commented auxblade TOML file, and the root conditions its format
//! implies as an `.aux` file.

use crate::error::CliError;
use crate::load::{load_blade, user};
use crate::output::{write_output, Inputs};
use std::path::Path;

/// `auxblade convert FILE --out blade.toml`: the blade as TOML with
/// comments, and its root conditions (if the format implies any) as `.aux`:
/// at `--aux`, else beside `--out` (`blade.aux`) when no file is there.
pub fn run(file: &Path, out: &Path, aux: Option<&Path>, read: &auxblade::model::io::ReadOptions) -> Result<String, CliError> {
    let input = load_blade(Some(file), read)?;
    let inputs = Inputs::of(&input.inputs);
    let mut source = format!("{} ({})", file.display(), input.format.map_or("auxblade TOML", |f| f.name()));
    for n in input.notes.iter().filter(|n| n.is_warning()) {
        source.push_str(&format!("\n# warning: {n}"));
    }
    for n in input.notes.iter().filter(|n| !n.is_warning()) {
        source.push_str(&format!("\n# note: {n}"));
    }
    let toml = auxblade::model::io::to_toml(&input.blade, &source);
    let mut wrote = vec![out.display().to_string()];
    let aux_path = aux.map(Path::to_path_buf).unwrap_or_else(|| out.with_extension("aux"));
    if input.root_conditions.is_some() && aux_path == out {
        return Err(user(format!("error: --aux {} is the same file as --out", aux_path.display())));
    }
    // A path derived from --out is written only when nothing is there: the
    // user named the TOML, not this file (as `init` never overwrites).
    if input.root_conditions.is_some() && aux.is_none() && aux_path.exists() {
        return Err(user(format!(
            "error: `{}` exists: convert writes the root conditions the file implies beside --out only when nothing is there; name their file with --aux FILE",
            aux_path.display()
        )));
    }
    // Both or neither: a directory that is not there fails before either
    // file is written.
    for p in [Some(out), input.root_conditions.as_ref().map(|_| aux_path.as_path())].into_iter().flatten() {
        inputs.check(p)?;
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        if !dir.is_dir() {
            return Err(CliError::Io {
                path: p.display().to_string(),
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "its directory does not exist"),
            });
        }
    }
    write_output(Some(out), toml.as_bytes(), &inputs)?;
    if let Some(text) = &input.root_conditions {
        write_output(Some(&aux_path), format!("# root conditions of {}\n{text}", file.display()).as_bytes(), &inputs)?;
        wrote.push(aux_path.display().to_string());
    }
    Ok(format!("wrote {}\n", wrote.join(" and ")))
}
