//! Reading a domain file with a bound on its size, so that a wrong path
//! (`/dev/zero`, a log file) is refused instead of filling memory.

use std::io::Read;
use std::path::Path;

use crate::limits::MAX_SOURCE_BYTES;

/// Why a domain file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SourceError {
    /// The file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The file is larger than [`MAX_SOURCE_BYTES`]; reading stopped there.
    #[error(
        "{path} is larger than {MAX_SOURCE_BYTES} bytes (MAX_SOURCE_BYTES): not a domain file?"
    )]
    TooLarge {
        /// The file.
        path: String,
    },
    /// The file is not UTF-8 text.
    #[error("{path} is not UTF-8 text (first bad byte at offset {offset})")]
    NotUtf8 {
        /// The file.
        path: String,
        /// The byte offset of the first invalid byte.
        offset: usize,
    },
}

/// Reads the domain file at `path`, at most [`MAX_SOURCE_BYTES`] bytes of
/// it: a file (or device) with more is refused without reading the rest.
///
/// ```
/// let err = ferret_lang::read_source("/dev/zero").unwrap_err();
/// assert!(err.to_string().contains("MAX_SOURCE_BYTES"));
/// ```
pub fn read_source(path: impl AsRef<Path>) -> Result<String, SourceError> {
    let path = path.as_ref();
    let shown = path.display().to_string();
    let io = |source| SourceError::Io {
        path: shown.clone(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    // One byte past the limit tells "larger" from "exactly at the limit".
    file.take(MAX_SOURCE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_SOURCE_BYTES {
        return Err(SourceError::TooLarge { path: shown });
    }
    String::from_utf8(bytes).map_err(|e| SourceError::NotUtf8 {
        path: shown,
        offset: e.utf8_error().valid_up_to(),
    })
}
