//! The front-end layer: what to solve and what to report, decided once
//! for every caller. The command line and the Python bindings turn their
//! arguments into a [`Problem`] and a request, and render what comes back:
//! a report, its [`Notice`]s (each with [`Notice::describe`]) and, on
//! failure, one [`crate::Error`]. Hints name options through a front end's
//! [`Dialect`], never a flag.
//!
//! - [`problem`]: the problem description and its loading into a
//!   [`crate::Study`];
//! - [`modes`]: the modes request (count, automatic coordinates, error
//!   estimates) and its report;
//! - [`elastodyn`]: ElastoDyn's blade mode shapes, fitted;
//! - [`sweep`]: the sweep request (axes, shard, count) and its checks;
//! - [`response`]: time, frequency and periodic response requests, their
//!   checks and defaults;
//! - `check` (with the `text` feature): what a conditions file lowers to,
//!   as `check` prints it;
//! - [`notice`]: every warning and note, typed;
//! - [`dialect`]: how a front end names its options.

#[cfg(feature = "text")]
pub mod check;
pub mod dialect;
pub mod elastodyn;
pub mod modes;
pub mod notice;
pub mod problem;
pub mod response;
pub mod sweep;

pub use dialect::{Dialect, Entry, Opt};
pub use elastodyn::{ElastoDynReport, ElastoDynRequest};
pub use modes::{ModesReport, ModesRequest};
pub use notice::{Level, Notice};
pub use problem::{BladeSource, Conditions, Loaded, Override, Problem, ValueUnit};
pub use response::{RespondRequest, SimulateRequest, Start};
pub use sweep::{AxisRequest, PreparedSweep, SweepAccuracy, SweepRequest};
