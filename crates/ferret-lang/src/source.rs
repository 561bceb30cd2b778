//! Reading a text file with a bound on its size, so that a wrong path
//! (`/dev/zero`, a log file) is refused instead of filling memory. Every
//! file ferret reads (domains, scenarios, instances, shards) goes through
//! [`read_bounded`], each with its own limit.

use std::io::Read;
use std::path::Path;

use crate::limits::MAX_SOURCE_BYTES;

/// Why a file could not be read as text.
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
    /// The file is larger than the limit; reading stopped just past it.
    #[error("{path} is larger than the limit {name} = {limit} bytes")]
    TooLarge {
        /// The file.
        path: String,
        /// The limit, in bytes.
        limit: u64,
        /// The limit's name, e.g. `MAX_SOURCE_BYTES`.
        name: &'static str,
    },
    /// The file is not UTF-8 text.
    #[error(
        "{path} is not UTF-8 text: byte 0x{byte:02X} at line {line}, column {column} (offset {offset})"
    )]
    NotUtf8 {
        /// The file.
        path: String,
        /// The first invalid byte.
        byte: u8,
        /// The byte offset of the first invalid byte.
        offset: usize,
        /// Its line, from 1.
        line: usize,
        /// Its column in bytes, from 1.
        column: usize,
    },
}

/// Reads the domain file at `path`, at most [`MAX_SOURCE_BYTES`] bytes of
/// it: a file (or device) with more is refused without reading the rest.
///
/// ```
/// let err = ferret_lang::read_source("/dev/zero").unwrap_err();
/// assert!(err.to_string().contains("larger than the limit MAX_SOURCE_BYTES = 1048576 bytes"));
/// ```
pub fn read_source(path: impl AsRef<Path>) -> Result<String, SourceError> {
    read_bounded(path, MAX_SOURCE_BYTES, "MAX_SOURCE_BYTES")
}

/// Reads the text file at `path` when it holds at most `limit` bytes of
/// UTF-8 (a limit called `name`, for the error); reads at most one byte
/// past the limit to tell.
pub fn read_bounded(
    path: impl AsRef<Path>,
    limit: u64,
    name: &'static str,
) -> Result<String, SourceError> {
    let path = path.as_ref();
    let shown = path.display().to_string();
    let io = |source| SourceError::Io {
        path: shown.clone(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    // One byte past the limit tells "larger" from "exactly at the limit".
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(SourceError::TooLarge {
            path: shown,
            limit,
            name,
        });
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let before = &e.as_bytes()[..offset];
        let line_start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |i| i + 1);
        SourceError::NotUtf8 {
            path: shown,
            byte: e.as_bytes()[offset],
            offset,
            line: 1 + before.iter().filter(|&&b| b == b'\n').count(),
            column: 1 + offset - line_start,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (contents, limit, the error's words or None when it is read whole);
    /// positions counted by hand.
    #[test]
    fn reads_up_to_the_limit_and_says_where_text_is_bad() {
        let dir = std::env::temp_dir().join(format!("ferret-source-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cases: [(&[u8], u64, Option<&str>); 6] = [
            (b"domain d;\n", 10, None),
            (
                b"domain d;\n",
                9,
                Some("larger than the limit TEST = 9 bytes"),
            ),
            (b"", 0, None),
            (
                b"a\nb\n\xff\n",
                100,
                Some("byte 0xFF at line 3, column 1 (offset 4)"),
            ),
            (
                b"ab\ncd\xfe",
                100,
                Some("byte 0xFE at line 2, column 3 (offset 5)"),
            ),
            ("é\n".as_bytes(), 3, None),
        ];
        for (i, (bytes, limit, error)) in cases.into_iter().enumerate() {
            let path = dir.join(format!("case-{i}.txt"));
            std::fs::write(&path, bytes).unwrap();
            match (read_bounded(&path, limit, "TEST"), error) {
                (Ok(text), None) => assert_eq!(text.as_bytes(), bytes, "case {i}"),
                (Err(e), Some(words)) => {
                    let e = e.to_string();
                    assert!(e.contains(words), "case {i}: {e}");
                    assert!(e.contains(&path.display().to_string()), "case {i}: {e}");
                }
                (got, want) => panic!("case {i}: got {got:?}, want error {want:?}"),
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
