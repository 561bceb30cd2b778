//! A text being loaded: maps byte offsets to lines and builds the errors
//! that name them.

use std::ops::Range;
use std::path::Path;

use ferret_lang::SourceError;

use crate::error::{ScenarioError, ScenarioErrorKind as Kind};

/// Converts file offsets to lines and builds errors for one file.
pub(crate) struct Source<'a> {
    /// The file name as given, for errors.
    pub file: &'a str,
    /// Its text.
    pub text: &'a str,
}

impl Source<'_> {
    /// The 1-based line of byte `offset`.
    pub fn line(&self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    /// An error at `span` (no line when `None`).
    pub fn err(
        &self,
        span: Option<Range<usize>>,
        kind: Kind,
        message: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError {
            file: self.file.to_owned(),
            line: span.map_or(0, |s| self.line(s.start)),
            kind,
            message: message.into(),
        }
    }

    /// The line on which the content of a string literal starts (a
    /// multi-line literal's content starts after its opening newline).
    pub fn content_line(&self, span: &Range<usize>) -> usize {
        let lit = self.text.get(span.start..).unwrap_or_default();
        let opens_block = (lit.starts_with("\"\"\"") || lit.starts_with("'''"))
            && matches!(lit.as_bytes().get(3), Some(b'\n') | Some(b'\r'));
        self.line(span.start) + usize::from(opens_block)
    }
}

/// The largest scenario or domain file the simulator reads, bytes: only
/// this much is read, so an endless file (`/dev/zero`) stops at it.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Reads the UTF-8 text file at `path` (`file` names it in errors): at most
/// [`MAX_FILE_BYTES`] bytes, refused past them or when not UTF-8 (at the
/// line of the first bad byte). `what` names the file in the messages.
pub(crate) fn read_text(path: &Path, file: &str, what: &str) -> Result<String, ScenarioError> {
    let error = |line, kind, message| ScenarioError {
        file: file.to_owned(),
        line,
        kind,
        message,
    };
    ferret_lang::read_bounded(path, MAX_FILE_BYTES, "MAX_FILE_BYTES").map_err(|e| match e {
        SourceError::Io { source, .. } => {
            error(0, Kind::Io, format!("cannot read {what} `{file}`: {source}"))
        }
        SourceError::TooLarge { limit, name, .. } => error(
            0,
            Kind::Limit,
            format!("the {what} is larger than the limit {name} = {limit} bytes"),
        ),
        SourceError::NotUtf8 {
            byte, line, column, ..
        } => error(
            line,
            Kind::Encoding,
            format!(
                "the {what} is not UTF-8 text: byte 0x{byte:02X} at column {column} (save it as UTF-8)"
            ),
        ),
    })
}
