//! File input and output shared by the layers: TOML files read with errors that name the file
//! and field, and output written whole or not at all.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use crate::limits::Limit;

/// The first entry of `map` that `T` cannot take, each entry tried alone over `T::default()`
/// (so the error names the key, not only the type): its name, the value as found, and what the
/// deserialiser expected. Keys `T` does not have are skipped (the caller reports them).
pub fn first_bad_entry<T>(map: &serde_json::Map<String, serde_json::Value>) -> Option<(String, String, String)>
where
    T: serde::Serialize + serde::de::DeserializeOwned + Default,
{
    let base = serde_json::to_value(T::default()).ok()?;
    let known = base.as_object()?;
    for (k, v) in map {
        if !known.contains_key(k) {
            continue;
        }
        let mut trial = base.clone();
        trial[k] = v.clone();
        if let Err(e) = serde_json::from_value::<T>(trial) {
            let expected = match &known[k] {
                serde_json::Value::Bool(_) => "true or false".to_string(),
                serde_json::Value::Number(n) if n.is_u64() => {
                    // The field's width, probed rather than read from the message.
                    let fits = |x: u64| {
                        let mut t = base.clone();
                        t[k] = x.into();
                        serde_json::from_value::<T>(t).is_ok()
                    };
                    if fits(255) && !fits(256) {
                        "a whole number from 0 to 255".to_string()
                    } else {
                        "a whole number >= 0".to_string()
                    }
                }
                serde_json::Value::Number(_) => "a number".to_string(),
                _ => e.to_string(),
            };
            let found = if v.is_null() {
                "NaN, an infinity or null".to_string()
            } else {
                v.to_string()
            };
            return Some((k.clone(), found, expected));
        }
    }
    None
}

/// A number as an error message shows it: plain in [1e-4, 1e15), else in scientific notation
/// (`1e-300`, not three hundred zeros).
pub fn show(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

/// Reads a whole regular file of at most `limit`'s bytes. A FIFO, a device (`/dev/zero`), a folder
/// or a larger file is refused at once with an error that says which and names the limit, so that
/// no input can block the reader or make it read without bound.
pub fn read_bounded(path: &Path, which: Limit) -> std::io::Result<Vec<u8>> {
    use std::io::{Error, ErrorKind};
    let limit = which.get();
    let not_regular = || {
        Error::new(
            ErrorKind::InvalidInput,
            "not a regular file (a FIFO, device or folder cannot be read as input)",
        )
    };
    let too_large = |n: u64| {
        Error::new(
            ErrorKind::InvalidInput,
            format!("{n} bytes or more, above the input limit ({})", which.hint()),
        )
    };
    // Checked before opening: opening a FIFO for reading blocks until a writer appears.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(not_regular());
    }
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path)?;
    if !file.metadata()?.is_file() {
        return Err(not_regular());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// [`read_bounded`] at [`Limit::TextBytes`], as UTF-8 text.
pub fn read_text_bounded(path: &Path) -> std::io::Result<String> {
    let bytes = read_bounded(path, Limit::TextBytes)?;
    String::from_utf8(bytes).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

/// An output file or folder that could not be written, naming it.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The operating system refused.
    #[error("{}: cannot write: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A value could not be serialised.
    #[error("{}: cannot serialise: {source}", path.display())]
    Json {
        /// The file it was for.
        path: PathBuf,
        /// Why.
        source: serde_json::Error,
    },
}

/// [`write_atomic`] with an error that names the file.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic(path, bytes).map_err(|source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// `value` as pretty JSON with a final newline into `path`, whole or not at all.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), WriteError> {
    let text = serde_json::to_string_pretty(value).map_err(|source| WriteError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    write_file(path, (text + "\n").as_bytes())
}

/// Creates `dir` and its parents, naming it on failure.
pub fn create_dir(dir: &Path) -> Result<(), WriteError> {
    std::fs::create_dir_all(dir).map_err(|source| WriteError::Io {
        path: dir.to_path_buf(),
        source,
    })
}

/// `name` as a single file name that stays inside its folder: letters, digits, `-`, `_` and `.`
/// kept, anything else (separators, control characters, spaces) replaced by `_`, no leading dot
/// (so no `..`), at most 100 bytes; an empty result is `unnamed`.
pub fn safe_file_name(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    while out.starts_with('.') {
        out.replace_range(..1, "_");
    }
    out.truncate(100);
    if out.is_empty() {
        out.push_str("unnamed");
    }
    out
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so that a
/// reader never sees a half-written file and a failed write leaves no file behind. A `path` that
/// exists and is not a regular file (a device such as `/dev/zero`, a FIFO, a socket, a folder) is
/// refused, not replaced.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Ok(meta) = std::fs::symlink_metadata(path) {
        let t = meta.file_type();
        if !(t.is_file() || t.is_symlink()) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "exists and is not a regular file (a device, FIFO, socket or folder is not replaced by an output)",
            ));
        }
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Why a TOML input file is unusable; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// Malformed TOML, an unknown or missing field, or a value of the wrong type.
    #[error("{path}: {msg}")]
    Toml {
        /// The file.
        path: PathBuf,
        /// The parser's message (names the field, line and column).
        msg: String,
    },
    /// A value outside its domain.
    #[error("{path}: field `{field}`: expected {expected}")]
    Field {
        /// The file.
        path: PathBuf,
        /// The field.
        field: String,
        /// Its domain.
        expected: String,
    },
}

impl FileError {
    /// A field error for `path`.
    pub fn field(path: &Path, field: impl Into<String>, expected: impl Into<String>) -> Self {
        Self::Field {
            path: path.to_path_buf(),
            field: field.into(),
            expected: expected.into(),
        }
    }
}

/// Reads a file's text, naming it in the error.
pub fn read_text(path: &Path) -> Result<String, FileError> {
    read_text_bounded(path).map_err(|source| FileError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Parses TOML `text`; `path` names it in the error.
pub fn parse_toml<T: serde::de::DeserializeOwned>(path: &Path, text: &str) -> Result<T, FileError> {
    toml::from_str(text).map_err(|e| FileError::Toml {
        path: path.to_path_buf(),
        msg: e.to_string(),
    })
}

/// The value named `s` in `all` (name, value), or a message listing the names.
pub fn parse_named<T: Copy>(all: &[(&str, T)], s: &str) -> Result<T, String> {
    all.iter().find(|(n, _)| *n == s).map(|(_, v)| *v).ok_or_else(|| {
        let names: Vec<&str> = all.iter().map(|(n, _)| *n).collect();
        format!("expected one of {}, found {s:?}", names.join(", "))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("navband-fsio-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.txt");
        write_atomic(&p, b"hello").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"hello");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(left.len(), 1);
        assert!(write_atomic(&dir.join("missing/b.txt"), b"x").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_output_path_that_is_a_device_or_folder_is_refused_not_replaced() {
        let dir = std::env::temp_dir().join(format!("navband-fsio-dev-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        // A socket stands in for a device (`/dev/zero` once was replaced by a PNG this way).
        let sock = dir.join("sock");
        let _listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
        for p in [&sock, &dir.join("sub")] {
            let e = write_atomic(p, b"x").unwrap_err();
            assert!(e.to_string().contains("not a regular file"), "{}: {e}", p.display());
        }
        assert!(dir.join("sub").is_dir());
        assert!(
            !std::fs::metadata(&sock).unwrap().is_file(),
            "the socket is still a socket"
        );
        // No temporary left beside them.
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
