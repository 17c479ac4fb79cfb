//! Typed errors with the context a user needs to fix the input: file, key, value, expected unit.
//! An error about an argument names it by its [`Param`] (`wording.rs`), and each front end
//! spells it for its users ([`VbiError::worded`]).

use std::fmt;
use std::path::PathBuf;

mod wording;
pub(crate) use wording::msg;
pub use wording::{Library, Message, Param, Piece, Value, Wording, LIBRARY};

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
    /// An argument is out of range (usage error); the message names it by [`Param`].
    Usage(Message),
    /// An input file could not be read (exit code 2: the path is the user's to fix).
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// An output could not be written: disk full, device error, a rename that failed (exit 3).
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A run refused before it starts because its estimated steps, memory, output or time is
    /// beyond a limit (exit code 2; the message names the estimate and [`Param::AllowLarge`]).
    TooLarge(Message),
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

    /// A usage error: an argument out of range, or arguments that do not go together.
    pub fn usage(message: impl Into<Message>) -> Self {
        VbiError::Usage(message.into())
    }

    /// A run refused as too large.
    pub fn too_large(message: impl Into<Message>) -> Self {
        VbiError::TooLarge(message.into())
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        VbiError::Io {
            path: path.into(),
            source,
        }
    }

    /// An output that could not be written.
    pub fn write(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        VbiError::Write {
            path: path.into(),
            source,
        }
    }

    /// Process exit code (README, "Errors and exit codes"): 1 for a failed validation or a
    /// numerical fault, 2 for bad input or usage (unreadable inputs, refused outputs, runs too
    /// large), 3 for an output that could not be written.
    pub fn exit_code(&self) -> i32 {
        match self {
            VbiError::Input { .. }
            | VbiError::Usage(_)
            | VbiError::Io { .. }
            | VbiError::TooLarge(_) => 2,
            VbiError::Numerical(_) | VbiError::ValidationFailed(_) => 1,
            VbiError::Write { .. } => EXIT_WRITE,
        }
    }

    /// The message with the parameters spelled by `w`: the command line's flags, Python's
    /// keywords. `Display` spells them with the library's names.
    pub fn worded<'a>(&'a self, w: &'a dyn Wording) -> Worded<'a> {
        Worded(self, w)
    }

    /// The parameters the message names.
    pub fn params(&self) -> Vec<Param> {
        match self {
            VbiError::Usage(m) | VbiError::TooLarge(m) => m.params(),
            _ => Vec::new(),
        }
    }

    /// The whole message (as `Display` shows it), its parameters kept for a front end to spell.
    pub fn message(&self) -> Message {
        match self {
            VbiError::Usage(m) => Message::from("usage: ").then(m.clone()),
            VbiError::TooLarge(m) => Message::from("run too large: ").then(m.clone()),
            other => Message::from(other.to_string()),
        }
    }
}

/// A [`VbiError`] with its parameters spelled by a front end's [`Wording`].
pub struct Worded<'a>(&'a VbiError, &'a dyn Wording);

impl fmt::Display for VbiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.worded(&LIBRARY).fmt(f)
    }
}

impl fmt::Display for Worded<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Worded(e, w) = self;
        match e {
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
            VbiError::Usage(_) | VbiError::TooLarge(_) => f.write_str(&e.message().worded(*w)),
            VbiError::Io { path, source } => write!(f, "cannot read {}: {source}", path.display()),
            VbiError::Write { path, source } => {
                write!(f, "I/O error: cannot write {}: {source}", path.display())
            }
            VbiError::Numerical(m) => write!(f, "numerical failure: {m}"),
            VbiError::ValidationFailed(m) => write!(f, "validation failed: {m}"),
        }
    }
}

impl std::error::Error for VbiError {}

/// Exit code of an output that could not be written.
pub const EXIT_WRITE: i32 = 3;
/// Exit code after SIGINT or SIGTERM (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: i32 = 130;

pub type Result<T> = std::result::Result<T, VbiError>;
