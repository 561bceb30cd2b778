//! Reading a domain file, bounded by [`ferret_lang::MAX_SOURCE_BYTES`]: a
//! file past it (or an endless one such as `/dev/zero`) is refused after
//! reading just past the limit, instead of growing memory until the machine
//! gives out.

use std::path::Path;

use anyhow::Result;

/// The text of the domain file at `path`; an error naming the file (shown
/// escaped) when it cannot be opened, is past the limit or is not UTF-8.
pub fn read(path: &Path) -> Result<String> {
    ferret_lang::read_source(path).map_err(|e| {
        let name = crate::shown::shown_path(path);
        let why = match e {
            ferret_lang::SourceError::Io { source, .. } => source.to_string(),
            ferret_lang::SourceError::TooLarge { limit, name, .. } => {
                format!("it is larger than the limit {name} = {limit} bytes for a domain file")
            }
            ferret_lang::SourceError::NotUtf8 {
                line,
                column,
                offset,
                ..
            } => format!("line {line}, column {column} (byte {offset}) is not UTF-8 text"),
        };
        anyhow::anyhow!("cannot read {name}: {why}")
    })
}
