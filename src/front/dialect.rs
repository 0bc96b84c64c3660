//! How a front end names its options and commands, so that a hint in a
//! library message reads in the caller's terms: `--coordinates 60` on the
//! command line, `coordinates=60` in Python. The library's messages name
//! an [`Opt`] and never a flag; each front end implements [`Dialect`].

/// An option a hint may point the user to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Opt {
    /// The conditions file or text.
    Aux,
    /// A parameter override (`NAME=VALUE`).
    Set,
    /// A blade-file field to drop with a warning.
    Ignore,
    /// Solve a nonlinear set's linearization about rest.
    Linearize,
    /// Coordinates per series (`N` or `auto`).
    Coordinates,
    /// The tolerance of automatic coordinates.
    Tol,
    /// How many modes to list or keep.
    Count,
    /// List the artefact roots of damped natural conditions.
    ShowArtefacts,
    /// The eigen method.
    Method,
    /// A mode, as listed (from 1).
    Mode,
    /// A varied parameter of a sweep.
    Vary,
    /// A shard of a sweep's grid.
    Shard,
    /// Forcing frequencies (rad/s).
    Omega,
    /// Harmonics of the rotor speed.
    Harmonics,
    /// The end time of a time response.
    TEnd,
    /// The time step.
    Dt,
    /// Keep every N-th step.
    Every,
    /// Where a time response starts.
    Initial,
    /// The generalized-α scheme's spectral radius at infinity.
    RhoInf,
    /// A quantity to record or report (`Q@x=X`).
    Probe,
}

/// A command or entry point a hint may name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Entry {
    /// The time response (`auxblade simulate`, `Model.simulate`).
    Simulate,
}

/// A front end's names for options and entry points.
pub trait Dialect {
    /// Option `o` as the user writes it, with `value` when given:
    /// `--coordinates 60` / `coordinates=60`; alone, the option itself:
    /// `--show-artefacts` / `show_artefacts=True`.
    fn option(&self, o: Opt, value: Option<&str>) -> String;
    /// Option `o` given once for each of `values`: `--ignore a --ignore b`
    /// (the options, one after another, unless the front end has a list).
    fn options(&self, o: Opt, values: &[&str]) -> String {
        values.iter().map(|v| self.option(o, Some(v))).collect::<Vec<_>>().join(" ")
    }
    /// An entry point as the user calls it: `` `auxblade simulate` ``.
    fn entry(&self, e: Entry) -> String;
}
