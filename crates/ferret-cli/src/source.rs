//! Reading a domain file, bounded: a file past [`MAX_SOURCE_BYTES`] (or an
//! endless one such as `/dev/zero`) is refused after reading just past the
//! limit, instead of growing memory until the machine gives out.

use std::io::Read;
use std::path::Path;

use anyhow::{Context, Result, bail};

/// The largest domain file `ferret` reads, in bytes (1 MiB). Domain files
/// are written by hand: the paper's is about 8 KB.
pub const MAX_SOURCE_BYTES: u64 = 1 << 20;

/// The text of the domain file at `path`; an error naming the file when it
/// cannot be opened, is past [`MAX_SOURCE_BYTES`] or is not UTF-8.
pub fn read(path: &Path) -> Result<String> {
    read_limited(path, MAX_SOURCE_BYTES)
}

/// [`read`] with the limit `max` bytes.
fn read_limited(path: &Path, max: u64) -> Result<String> {
    let name = crate::shown::shown_path(path);
    let file = std::fs::File::open(path).with_context(|| format!("cannot read {name}"))?;
    let mut bytes = Vec::new();
    file.take(max + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("cannot read {name}"))?;
    if bytes.len() as u64 > max {
        bail!("cannot read {name}: it is larger than the limit of {max} bytes for a domain file");
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..at].iter().filter(|b| **b == b'\n').count();
        anyhow::anyhow!("cannot read {name}: line {line} (byte {at}) is not UTF-8 text")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (file contents, limit, the error's words, or None when it is read)
    #[test]
    fn reads_up_to_the_limit_and_names_what_is_wrong() {
        let dir = std::env::temp_dir().join(format!("ferret-source-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cases: [(&[u8], u64, Option<&str>); 5] = [
            (b"domain d;\n", 10, None),
            (b"domain d;\n", 9, Some("larger than the limit of 9 bytes")),
            (b"", 0, None),
            (b"a\nb\n\xff\n", 100, Some("line 3 (byte 4) is not UTF-8")),
            // A multi-byte character cut by nothing is fine.
            ("é\n".as_bytes(), 3, None),
        ];
        for (i, (bytes, max, error)) in cases.into_iter().enumerate() {
            let path = dir.join(format!("case-{i}.fer"));
            std::fs::write(&path, bytes).unwrap();
            match (read_limited(&path, max), error) {
                (Ok(text), None) => assert_eq!(text.as_bytes(), bytes, "case {i}"),
                (Err(e), Some(words)) => {
                    let e = format!("{e:#}");
                    assert!(e.contains(words), "case {i}: {e}");
                    assert!(e.contains(&path.display().to_string()), "case {i}: {e}");
                }
                (got, want) => panic!("case {i}: got {got:?}, want error {want:?}"),
            }
        }
        let e = read(&dir.join("missing.fer")).unwrap_err();
        assert!(format!("{e:#}").starts_with("cannot read "), "{e:#}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
