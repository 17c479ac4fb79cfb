//! Typed errors with the context a user needs to fix the input: file, key, value, expected unit.

use std::fmt;
use std::path::PathBuf;

/// Everything that can go wrong in vbi. Each variant maps to a process exit code.
#[derive(Debug)]
pub enum VbiError {
    /// A case or mesh file is malformed or holds a non-physical value.
    Input {
        file: String,
        line: Option<usize>,
        key: String,
        message: String,
    },
    /// A command-line argument is out of range (usage error).
    Usage(String),
    /// A file could not be read or written.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A numerical failure: singular matrix, non-finite state, no convergence.
    Numerical(String),
    /// A validation comparison failed (exit code 1).
    ValidationFailed(String),
}

impl VbiError {
    /// Convenience constructor for an input error without a line number.
    pub fn input(file: &str, key: &str, message: impl Into<String>) -> Self {
        VbiError::Input {
            file: file.to_string(),
            line: None,
            key: key.to_string(),
            message: message.into(),
        }
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        VbiError::Io {
            path: path.into(),
            source,
        }
    }

    /// Process exit code: 2 for bad input or usage, 1 for a failed validation or a numerical fault.
    pub fn exit_code(&self) -> i32 {
        match self {
            VbiError::Input { .. } | VbiError::Usage(_) | VbiError::Io { .. } => 2,
            VbiError::Numerical(_) | VbiError::ValidationFailed(_) => 1,
        }
    }
}

impl fmt::Display for VbiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VbiError::Input {
                file,
                line,
                key,
                message,
            } => {
                if !file.is_empty() {
                    write!(f, "{file}")?;
                    if let Some(l) = line {
                        write!(f, ":{l}")?;
                    }
                    write!(f, ": ")?;
                }
                if key.is_empty() {
                    write!(f, "{message}")
                } else {
                    write!(f, "`{key}`: {message}")
                }
            }
            VbiError::Usage(m) => write!(f, "usage: {m}"),
            VbiError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            VbiError::Numerical(m) => write!(f, "numerical failure: {m}"),
            VbiError::ValidationFailed(m) => write!(f, "validation failed: {m}"),
        }
    }
}

impl std::error::Error for VbiError {}

pub type Result<T> = std::result::Result<T, VbiError>;
