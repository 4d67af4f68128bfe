//! The one error type of the command line, with the exit code it maps to.

use std::fmt;
use std::path::Path;

/// Exit code for bad input: an unreadable or malformed file, a bad flag value.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code for a failed check (a soak violation) or a missing capability (no GPU adapter).
pub const EXIT_FAILURE: u8 = 1;

/// A command-line failure: a one-line message and the process exit code.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CliError {
    /// One line, naming the file (and line and column) where there is one.
    pub message: String,
    /// The process exit code: [`EXIT_BAD_INPUT`] or [`EXIT_FAILURE`].
    pub exit_code: u8,
}

impl CliError {
    /// Bad input (exit code 2).
    pub fn bad_input(message: impl Into<String>) -> Self {
        Self {
            message: one_line(message.into()),
            exit_code: EXIT_BAD_INPUT,
        }
    }

    /// A failure that is not the user's input (exit code 1).
    pub fn failure(message: impl Into<String>) -> Self {
        Self {
            message: one_line(message.into()),
            exit_code: EXIT_FAILURE,
        }
    }

    /// An I/O error on a file the user named: bad input, naming the file.
    pub fn file(path: &Path, action: &str, error: &std::io::Error) -> Self {
        Self::bad_input(format!("{}: cannot {action}: {error}", path.display()))
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {}

impl From<super::maps::MapError> for CliError {
    fn from(error: super::maps::MapError) -> Self {
        Self::bad_input(error.to_string())
    }
}

/// Errors must stay on one line: fold any line breaks a library put in.
fn one_line(message: String) -> String {
    if !message.contains('\n') {
        return message;
    }
    message
        .lines()
        .map(str::trim)
        .filter(|line| !line.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}
