//! Rendering diagnostics with ariadne, and as JSON.
//!
//! Both forms clamp spans to the source text, so a diagnostic whose span
//! runs past the end of `src` (or into the middle of a UTF-8 character)
//! still renders, pointing at the nearest valid position.

use crate::ast::Span;
use crate::diag::{Diagnostic, Severity};
use ariadne::{Config, IndexType, Label, Report, ReportKind, Source};
use serde_json::json;
use std::ops::Range;

/// The 1-based line and column of byte `offset` in `src`; the column counts
/// characters, not bytes. An offset past the end is taken as the end, and an
/// offset inside a UTF-8 character as that character's start.
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = floor_boundary(src, offset);
    let before = &src[..offset];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// The largest char boundary of `src` at or before `offset`.
fn floor_boundary(src: &str, offset: usize) -> usize {
    let mut i = offset.min(src.len());
    while !src.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The smallest char boundary of `src` at or after `offset` (at most its length).
fn ceil_boundary(src: &str, offset: usize) -> usize {
    let mut i = offset.min(src.len());
    while !src.is_char_boundary(i) {
        i += 1;
    }
    i
}

/// `span` made valid for `src`: inside it, on char boundaries, start <= end.
fn clamp(src: &str, span: Span) -> Range<usize> {
    let start = floor_boundary(src, span.start);
    let end = ceil_boundary(src, span.end.max(start));
    start..end
}

fn severity_word(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

impl Diagnostic {
    /// Renders the diagnostic for a terminal, without colour.
    ///
    /// The first line is `file:line:col: severity[code]: message`; then comes
    /// ariadne's view of the source (byte spans) with the offending line, a
    /// label on the primary span, the secondary labels and the help line.
    pub fn render(&self, file_name: &str, src: &str) -> String {
        let primary = clamp(src, self.span);
        let (line, col) = line_col(src, primary.start);
        let mut out = format!(
            "{file_name}:{line}:{col}: {}[{}]: {}\n",
            severity_word(self.severity),
            self.kind.code(),
            self.message
        );
        let kind = match self.severity {
            Severity::Error => ReportKind::Error,
            Severity::Warning => ReportKind::Warning,
        };
        let config = Config::default()
            .with_color(false)
            .with_index_type(IndexType::Byte);
        let mut report = Report::build(kind, (file_name, primary.clone()))
            .with_config(config)
            .with_code(self.kind.code())
            .with_message(&self.message)
            .with_label(Label::new((file_name, primary)).with_message(&self.message));
        for (span, note) in &self.labels {
            report =
                report.with_label(Label::new((file_name, clamp(src, *span))).with_message(note));
        }
        if let Some(help) = &self.help {
            report = report.with_help(help);
        }
        let mut buf = Vec::new();
        if report
            .finish()
            .write((file_name, Source::from(src)), &mut buf)
            .is_ok()
        {
            let text = String::from_utf8_lossy(&buf);
            // Why: ariadne's own header repeats the message without the
            // location; our first line replaces it.
            let body = text.split_once('\n').map_or("", |(_, rest)| rest);
            out.push_str(body);
        }
        out
    }

    /// The diagnostic as JSON, as printed by `ferret check --json`:
    /// `{"file", "line", "column", "end_line", "end_column", "severity",
    /// "code", "message", "labels": [{"line", "column", "message"}], "help"}`.
    /// Lines and columns are 1-based, columns in characters; `help` is
    /// `null` when there is none.
    pub fn to_json(&self, file_name: &str, src: &str) -> serde_json::Value {
        let primary = clamp(src, self.span);
        let (line, column) = line_col(src, primary.start);
        let (end_line, end_column) = line_col(src, primary.end);
        let labels: Vec<serde_json::Value> = self
            .labels
            .iter()
            .map(|(span, note)| {
                let (line, column) = line_col(src, clamp(src, *span).start);
                json!({ "line": line, "column": column, "message": note })
            })
            .collect();
        json!({
            "file": file_name,
            "line": line,
            "column": column,
            "end_line": end_line,
            "end_column": end_column,
            "severity": severity_word(self.severity),
            "code": self.kind.code(),
            "message": self.message,
            "labels": labels,
            "help": self.help,
        })
    }
}
