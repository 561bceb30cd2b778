//! A text being loaded: maps byte offsets to lines and builds the errors
//! that name them.

use std::ops::Range;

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
