//! The one error type of the command line and its exit codes: 0 success,
//! 1 bad input (the message is already rendered, with miette for located
//! diagnostics), 2 an internal error, 3 an output that could not be
//! written (a full disk, a missing directory, no permission).

/// A failed command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: exit code 1. The message is already rendered.
    #[error("{0}")]
    User(String),
    /// A bug or an environment failure: exit code 2.
    #[error("internal error: {0}")]
    Internal(String),
    /// Output could not be written: exit code 3.
    #[error("error: cannot write `{path}`: {source}")]
    Io { path: String, source: std::io::Error },
}

impl CliError {
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::User(_) => 1,
            CliError::Internal(_) => 2,
            CliError::Io { .. } => 3,
        }
    }
}
