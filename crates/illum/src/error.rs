//! Errors as data: every error names where it comes from (file, line,
//! column and field for scene files), so the command can print it as is.

use std::path::PathBuf;

/// Everything that can go wrong in the library. All of them are caused by
/// input (a scene, a mesh, an argument, an output path), never by a bug.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A problem at a place in a scene file.
    #[error("{}:{line}:{column}: {field}: {message}", file.display())]
    Scene {
        file: PathBuf,
        line: usize,
        column: usize,
        /// The key path, e.g. `camera.fov` or `shape[2].transform.scale`.
        field: String,
        message: String,
    },
    /// A file that cannot be read (the message includes the reason, which
    /// is therefore not also a `source`, or error chains would print it
    /// twice).
    #[error("{}: {reason}", path.display())]
    Io {
        path: PathBuf,
        reason: std::io::Error,
    },
    /// An image that cannot be written or read.
    #[error("{}: {message}", path.display())]
    Image { path: PathBuf, message: String },
    /// An invalid value given to the library directly (not from a file).
    #[error("{field}: {message}")]
    Invalid { field: String, message: String },
}

impl Error {
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
