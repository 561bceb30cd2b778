//! Reading an input file with a cap on its size, so that a runaway input
//! (`/dev/zero`, a multi-gigabyte file) is refused after at most the cap
//! plus one byte instead of filling memory.

use std::io::Read;
use std::path::Path;

/// Why [`read_capped`] gave no text.
#[derive(Debug)]
pub(crate) enum ReadFailure {
    /// Opening or reading failed.
    Io(std::io::Error),
    /// The file holds more than the cap.
    TooLarge,
    /// The bytes are not UTF-8.
    NotUtf8,
}

impl std::fmt::Display for ReadFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadFailure::Io(e) => write!(f, "{e}"),
            ReadFailure::TooLarge => f.write_str("too large"),
            ReadFailure::NotUtf8 => f.write_str("not UTF-8 text"),
        }
    }
}

/// The text of `path`, when it holds at most `max_bytes` bytes of UTF-8.
pub(crate) fn read_capped(path: &Path, max_bytes: usize) -> Result<String, ReadFailure> {
    let file = std::fs::File::open(path).map_err(ReadFailure::Io)?;
    let mut bytes = Vec::new();
    let cap = u64::try_from(max_bytes)
        .unwrap_or(u64::MAX)
        .saturating_add(1);
    file.take(cap)
        .read_to_end(&mut bytes)
        .map_err(ReadFailure::Io)?;
    if bytes.len() > max_bytes {
        return Err(ReadFailure::TooLarge);
    }
    String::from_utf8(bytes).map_err(|_| ReadFailure::NotUtf8)
}
