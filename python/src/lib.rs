//! # auxblade-python
//!
//! The native module `auxblade._auxblade` behind `import auxblade`: thin
//! pyo3 bindings over the library's front-end layer ([`auxblade::front`]),
//! so Python runs the very code the command line runs (one assembly path,
//! one mode description, one sweep pipeline; no second implementation).
//! The pure Python package (`python/auxblade/`) adds argument
//! normalisation, `run_case`, `shard`, `merge` and the result types.
//!
//! - `model`: `Model`, blade + conditions built once
//!   ([`auxblade::front::Problem::load`]); `modes(**params)` refills the
//!   rows ([`auxblade::Study::rebind`], Eqs. 2, 16–18) and solves Eq. (28).
//! - `modes`: `Modes`, the solution, its numpy arrays made on first
//!   access (a solve from Python costs the Rust solve plus one object).
//! - `sweep`: `Model.sweep` over [`auxblade::sweep::Sweep::run`], and the
//!   shard helpers.
//! - `response`: `Model.simulate` and `Model.respond` over
//!   [`auxblade::response`].
//! - `error`: `InputError`, located diagnostics `(file, line, col,
//!   message)`, the same the command line renders; Python's
//!   [`auxblade::front::Dialect`] and the one conversion of
//!   [`auxblade::Error`].
//! - `arrays`: numpy arrays of rows and table columns.
//!
//! Every solve releases the GIL (`Python::detach`).

mod arrays;
mod error;
mod io;
mod model;
mod modes;
mod response;
mod sweep;

use pyo3::prelude::*;

/// The CLI's allocator, for the same per-point allocation cost in sweeps
/// (Rust allocations of this module only; Python's own are untouched).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[pymodule]
fn _auxblade(m: &Bound<'_, PyModule>) -> PyResult<()> {
    use auxblade::modal::Family;
    m.add_class::<model::Model>()?;
    m.add_class::<modes::Modes>()?;
    m.add("InputError", m.py().get_type::<error::InputError>())?;
    m.add_function(wrap_pyfunction!(sweep::shard_range, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::renumber_tracks, m)?)?;
    m.add("FAMILIES", (Family::Lag.name(), Family::Flap.name(), Family::Torsion.name(), Family::Axial.name()))?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
