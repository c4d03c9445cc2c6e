//! Errors of the map layer; each names the file and what was expected.

use std::path::PathBuf;

/// Why a map could not be read or built.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// The file could not be opened or read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The YAML could not be parsed.
    #[error("{path}: invalid YAML: {msg}")]
    Yaml {
        /// The file.
        path: PathBuf,
        /// The parser's message (with line and column).
        msg: String,
    },
    /// A field has a value outside its domain.
    #[error("{path}: field `{field}`: expected {expected}, found {found}")]
    Field {
        /// The file.
        path: PathBuf,
        /// The field's name.
        field: String,
        /// What the field must hold.
        expected: String,
        /// What it held.
        found: String,
    },
    /// An image is malformed or truncated.
    #[error("{path}: {msg}")]
    Image {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the byte offset where known.
        msg: String,
    },
    /// A MovingAI file is malformed.
    #[error("{path}:{line}: {msg}")]
    MovingAi {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        msg: String,
    },
    /// The file kind is not supported.
    #[error("{path}: unsupported file, expected {what}")]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// What is supported.
        what: String,
    },
}
