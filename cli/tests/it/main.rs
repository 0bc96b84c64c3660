//! The command line's integration tests, one binary: end-to-end runs of the
//! `auxblade` binary (exit codes, golden stderr, the golden output set) and
//! the plots and paper report through the library.

mod cli;
mod golden_outputs;
mod paper;
mod paper_cases;
mod plots;
mod robustness_cli;
mod rotor_cli;

/// The workspace root: the binary runs there, so that the example paths it
/// prints are the ones users type (`examples/constraints/...`).
pub(crate) fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}
